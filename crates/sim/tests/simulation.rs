//! A simulation stepped by hand: the same run as `run()` bit for bit, its state readable
//! between steps, stoppable, recording into any sink (the in-memory record, CSV, columns, one
//! of the test's own), with a controller of one's own, and allocation-free per step.

use std::cell::RefCell;

use faer::MatRef;
use rbd_control::{ControlError, Controller, Trajectory};
use rbd_core::{Data, Model};
use rbd_resolve::Strategy;
use rbd_sim::alloc_count::{CountingAllocator, allocations_in};
use rbd_sim::{
    Columns, CsvSink, Layout, Prepared, Scenario, SimError, Simulation, Sink, Status, StepValues,
    run,
};

#[global_allocator]
static GLOBAL: CountingAllocator = CountingAllocator;

fn scenario(name: &str) -> Prepared {
    let path = format!("{}/../../scenarios/{name}.json", env!("CARGO_MANIFEST_DIR"));
    let scenario = Scenario::from_file(&path).unwrap();
    Prepared::new(scenario, &path).unwrap()
}

/// Counts the steps it is given and keeps their times.
#[derive(Default)]
struct Times(Vec<f64>);

impl Sink for Times {
    fn record(&mut self, step: &StepValues<'_>) -> Result<(), SimError> {
        self.0.push(step.time);
        Ok(())
    }
}

#[test]
fn stepping_to_the_end_is_run_bit_for_bit() {
    let paper = scenario("paper");
    for strategy in [Strategy::StabilitySwitching, Strategy::HollerbachSuh] {
        let whole = run(&paper, strategy, None, None).unwrap();
        let mut sim = Simulation::new(&paper, strategy).unwrap();
        let mut periods = 0;
        while sim.step(None).unwrap() {
            periods += 1;
            assert_eq!(sim.step_index(), periods);
            assert!((sim.time() - periods as f64 * 0.002).abs() < 1e-12);
        }
        assert!(
            sim.is_finished() && !sim.step(None).unwrap(),
            "a finished run stays finished"
        );
        let stepped = sim.finish();
        assert_eq!(stepped.summary, whole.summary, "{strategy}");
        assert_eq!(stepped.record.tau, whole.record.tau);
        assert_eq!(stepped.record.q, whole.record.q);
    }
}

#[test]
fn the_state_between_steps_is_the_arms_and_a_stop_ends_the_run() {
    let paper = scenario("paper");
    let mut sim = Simulation::new(&paper, Strategy::MinimumNorm).unwrap();
    assert_eq!((sim.q(), sim.tau()), (&paper.q0[..], &[0.0; 3][..]));
    let q0 = sim.q().to_vec();
    for _ in 0..100 {
        assert!(sim.step(None).unwrap());
    }
    assert!(
        sim.q().iter().zip(&q0).any(|(a, b)| a != b),
        "the arm moved"
    );
    assert!(sim.tau().iter().any(|t| *t != 0.0));
    // the record up to here is the first 101 steps of the whole run
    sim.stop("enough");
    assert!(!sim.step(None).unwrap());
    let result = sim.finish();
    let s = &result.summary;
    assert_eq!(s.status, Status::Stopped);
    assert_eq!(s.stop_reason.as_deref(), Some("enough"));
    assert_eq!(s.steps, 100);
    assert!((s.diverged_at.unwrap() - 0.2).abs() < 1e-12);
    let whole = run(&paper, Strategy::MinimumNorm, None, None).unwrap();
    assert_eq!(
        result.record.tau[..],
        whole.record.tau[..result.record.tau.len()]
    );
}

#[test]
fn sinks_get_every_record_every_th_step_and_the_last() {
    let path = format!("{}/../../scenarios/paper.json", env!("CARGO_MANIFEST_DIR"));
    let mut scenario = Scenario::from_file(&path).unwrap();
    scenario.record_every = 7;
    let prepared = Prepared::new(scenario, &path).unwrap();
    let mut times = Times::default();
    run(&prepared, Strategy::MinimumNorm, Some(&mut times), None).unwrap();
    let steps = prepared.steps;
    let expected: Vec<usize> = (0..=steps).filter(|k| k % 7 == 0 || *k == steps).collect();
    assert_eq!(times.0.len(), expected.len());
    for (t, k) in times.0.iter().zip(&expected) {
        assert!((t - *k as f64 * 0.002).abs() < 1e-12, "{t} vs step {k}");
    }
}

#[test]
fn columns_hold_the_csv_numbers_exactly() {
    let paper = scenario("paper");
    let names: Vec<String> = paper.model.joint_names().map(str::to_owned).collect();
    let layout = Layout::task(&names, &paper.scenario.row_names(), &paper.minor_names());
    let mut columns = Columns::new(layout);
    run(
        &paper,
        Strategy::StabilitySwitching,
        Some(&mut columns),
        None,
    )
    .unwrap();
    let mut text = Vec::new();
    {
        let mut csv = CsvSink::new(
            &mut text,
            &names,
            &paper.scenario.row_names(),
            &paper.minor_names(),
        )
        .unwrap();
        run(&paper, Strategy::StabilitySwitching, Some(&mut csv), None).unwrap();
    }
    let mut reader = csv::Reader::from_reader(&text[..]);
    let header: Vec<String> = reader
        .headers()
        .unwrap()
        .iter()
        .map(str::to_owned)
        .collect();
    assert_eq!(header, columns.names());
    let mut rows = 0;
    for (i, record) in reader.records().enumerate() {
        for (column, field) in columns.values().iter().zip(record.unwrap().iter()) {
            assert_eq!(column[i].to_bits(), field.parse::<f64>().unwrap().to_bits());
        }
        rows += 1;
    }
    assert_eq!(rows, paper.steps + 1);
    assert!(columns.values().iter().all(|c| c.len() == rows));
}

/// Zero torque, counting its calls: a controller of the test's own.
struct Limp {
    tau: Vec<f64>,
    error: Vec<f64>,
    calls: RefCell<usize>,
}

impl Controller for Limp {
    fn torque(
        &mut self,
        _model: &Model,
        _data: &mut Data,
        _trajectory: &dyn Trajectory,
        _t: f64,
        _q: &[f64],
        _v: &[f64],
    ) -> Result<&[f64], ControlError> {
        *self.calls.borrow_mut() += 1;
        Ok(&self.tau)
    }
    fn error(&self) -> &[f64] {
        &self.error
    }
    fn acceleration(&self) -> &[f64] {
        &self.tau
    }
    fn task_jacobian(&self) -> Option<MatRef<'_, f64>> {
        None
    }
}

#[test]
fn a_controller_of_ones_own_runs_on_the_same_plant() {
    let paper = scenario("paper");
    let limp = Limp {
        tau: vec![0.0; 3],
        error: vec![0.0; 2],
        calls: RefCell::new(0),
    };
    let tip = paper.model.frame_index("tip").unwrap();
    let mut sim = Simulation::with_controller(&paper, Box::new(limp), "limp", "limp", tip).unwrap();
    while sim.step(None).unwrap() {}
    let result = sim.finish();
    // at rest with no gravity in the plane and no torque, the arm does not move
    assert_eq!(result.summary.method, "limp");
    assert_eq!(result.summary.status, Status::Completed);
    assert_eq!(result.summary.peak_torque, 0.0);
    assert!(result.record.q.chunks(3).all(|q| q == &paper.q0[..]));
}

#[test]
fn a_step_allocates_nothing() {
    let paper = scenario("paper");
    let mut sim = Simulation::new(&paper, Strategy::StabilitySwitching).unwrap();
    sim.keep_record(false);
    assert!(sim.step(None).unwrap());
    let (count, _) = allocations_in(|| {
        for _ in 0..200 {
            sim.step(None).unwrap();
        }
    });
    assert_eq!(count, 0, "allocations in 200 control periods");
}

#[test]
fn a_joint_space_scenario_needs_joint_space() {
    let goals = scenario("iiwa-joint-goals");
    assert!(matches!(
        Simulation::new(&goals, Strategy::MinimumNorm),
        Err(SimError::Setup { .. })
    ));
    let mut sim = Simulation::joint_space(&goals).unwrap();
    for _ in 0..10 {
        sim.step(None).unwrap();
    }
    assert_eq!(sim.step_index(), 10);
    assert!(Simulation::joint_space(&scenario("paper")).is_err());
}
