//! Whole runs of a prepared scenario: a [`Simulation`] stepped to its end, its steps streamed
//! to an optional [`Sink`] (the CLI's CSV file), the progress reported to an optional callback.

use rbd_resolve::Strategy;

use crate::error::SimError;
use crate::prepared::Prepared;
use crate::recorder::{Sink, Summary};
pub use crate::simulation::{RunResult, Simulation};

/// Called after each control period with the periods done so far and the run's total.
pub type Progress<'a> = &'a mut dyn FnMut(usize, usize);

/// Runs `strategy` on a prepared task scenario. `sink` receives every `record_every`-th step
/// as it is computed (and the last scheduled one) and is flushed at the end; a sink error ends
/// the run as an error. `progress` is called after each control period.
pub fn run(
    prepared: &Prepared,
    strategy: Strategy,
    sink: Option<&mut dyn Sink>,
    progress: Option<Progress<'_>>,
) -> Result<RunResult, SimError> {
    to_end(Simulation::new(prepared, strategy)?, sink, progress)
}

/// Runs a joint-space scenario ([`crate::Scenario::is_joint_space`]): every joint tracks the
/// joint path by joint computed torque, on the same plant, limits, noise, control period and
/// recorder as [`run`]. Its summary's method is [`crate::prepared::JOINT_COMPUTED_TORQUE`]; the
/// CSV sink should be [`crate::CsvSink::joint_space`]. A task scenario is refused.
pub fn run_joint_space(
    prepared: &Prepared,
    sink: Option<&mut dyn Sink>,
    progress: Option<Progress<'_>>,
) -> Result<RunResult, SimError> {
    to_end(Simulation::joint_space(prepared)?, sink, progress)
}

/// Runs `strategy` on a prepared scenario for its summary alone: the same run and the same
/// summary as [`run`], without the in-memory record and the tip position that only the record
/// and the CSV read (what a sweep row needs, at less cost per step).
pub fn run_summary(prepared: &Prepared, strategy: Strategy) -> Result<Summary, SimError> {
    let mut simulation = Simulation::new(prepared, strategy)?;
    simulation.keep_record(false);
    Ok(to_end(simulation, None, None)?.summary)
}

/// Steps `simulation` to its end.
fn to_end(
    mut simulation: Simulation<'_>,
    mut sink: Option<&mut dyn Sink>,
    mut progress: Option<Progress<'_>>,
) -> Result<RunResult, SimError> {
    let steps = simulation.steps();
    // a reborrow of the sink for each step (`&mut **s` shortens the trait object's lifetime)
    while simulation.step(match sink {
        Some(ref mut s) => Some(&mut **s),
        None => None,
    })? {
        if let Some(progress) = progress.as_deref_mut() {
            progress(simulation.step_index(), steps);
        }
    }
    if let Some(sink) = sink {
        sink.flush()?;
    }
    Ok(simulation.finish())
}
