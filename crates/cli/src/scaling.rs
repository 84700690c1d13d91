//! `rbd-sim bench --scaling`: how the dynamics and the resolution step grow with the number of
//! joints, on generated spatial chains of 7, 25, 100 and 400 joints (or any sizes given).
//!
//! Per chain: `rnea`, `aba`, `jacobian` (with FK) and `crba`, then the whole control step
//! (`resolve_step`: FK with velocities, the 6-row full-pose task's J, J̇q̇ and error, N, the
//! strategy's θ̈ and τ = Mθ̈ + N) for every strategy on the dense path (M from the CRBA) and,
//! where the strategy has one, on the recursive path (the articulated-body operator). The
//! paths of one chain are timed in the same run, one after the other. Batches are sized to
//! about [`BATCH_NS`] of work so that the 400-joint dense steps stay affordable; the median
//! of [`SCALING_REPEATS`] batches is reported, with the allocations counted inside them.

use std::hint::black_box;
use std::time::Instant;

use rbd_core::{Data, aba, crba, forward_kinematics, frame_placement, rnea};
use rbd_jacobian::{ReferenceFrame, Task, frame_jacobian};
use rbd_resolve::{OperatorResolver, Strategy};
use serde::Serialize;

use rbd_control::{QuinticLine, ResolvePath, ResolvedAcceleration};
use rbd_sim::workload::{random_states, scaling_chain};

use crate::bench::time_batches;

/// The chain sizes of the table.
pub const DEFAULT_SIZES: [usize; 4] = [7, 25, 100, 400];
/// Work per timed batch, ns (the batch is at least one call and at most 2000).
pub const BATCH_NS: f64 = 4e6;
/// Timed batches per figure; the median is reported.
pub const SCALING_REPEATS: usize = 9;
/// States prepared per chain.
pub const SCALING_STATES: usize = 200;

/// One timing: median ns per call and the allocations counted while timing.
#[derive(Clone, Copy, Debug, Serialize)]
pub struct Timing {
    /// Median ns per call.
    pub ns: f64,
    /// Heap allocations inside the timed batches (must be 0).
    pub allocations: usize,
}

/// The resolution step of one strategy on one chain.
#[derive(Clone, Debug, Serialize)]
pub struct StepTimings {
    /// Strategy in its canonical form (`Strategy`'s `Display`).
    pub strategy: String,
    /// M from the CRBA, the dense resolver.
    pub dense: Timing,
    /// The articulated-body operator; `None` when the strategy needs M itself.
    pub recursive: Option<Timing>,
}

/// Every timing of one chain.
#[derive(Clone, Debug, Serialize)]
pub struct ChainTimings {
    /// Joints n.
    pub dof: usize,
    /// RNEA, ns.
    pub rnea: Timing,
    /// ABA, ns.
    pub aba: Timing,
    /// FK + the 6×n frame Jacobian of the tip, ns.
    pub jacobian: Timing,
    /// CRBA, ns.
    pub crba: Timing,
    /// The control step per strategy, in [`Strategy::all_default`] order.
    pub steps: Vec<StepTimings>,
}

/// Times `f` in batches of about [`BATCH_NS`]: one untimed call sizes the batch.
fn time(allocations: &dyn Fn() -> usize, mut f: impl FnMut(usize)) -> Timing {
    let start = Instant::now();
    f(0);
    let once = start.elapsed().as_secs_f64() * 1e9;
    let calls = ((BATCH_NS / once.max(1.0)) as usize).clamp(1, 2000);
    let (ns, allocations) = time_batches(allocations, calls, SCALING_REPEATS, SCALING_STATES, f);
    Timing { ns, allocations }
}

/// Runs the scaling bench on chains of `sizes` joints; `allocations` reads the binary's
/// allocation counter. Every timed call is made once outside the timing first: one that fails
/// is an error, not a time.
pub fn scaling(
    sizes: &[usize],
    allocations: &dyn Fn() -> usize,
) -> Result<Vec<ChainTimings>, String> {
    sizes
        .iter()
        .map(|&n| chain_timings(n, allocations))
        .collect()
}

fn chain_timings(n: usize, allocations: &dyn Fn() -> usize) -> Result<ChainTimings, String> {
    let model = scaling_chain(n).map_err(|e| format!("scaling chain of {n} joints: {e}"))?;
    let states = random_states(&model, SCALING_STATES, 0x5CA1E);
    let mut data = Data::new(&model);
    let frame = model.frames().len() - 1;
    let frame_name = model.frames()[frame].name.clone();

    let rnea_t = time(allocations, |k| {
        let [q, v, a] = &states[k];
        black_box(rnea(
            &model,
            &mut data,
            black_box(q),
            black_box(v),
            black_box(a),
        ));
    });
    let [q0, v0, a0] = &states[0];
    aba(&model, &mut data, q0, v0, a0).map_err(|e| format!("aba: {e}"))?;
    let aba_t = time(allocations, |k| {
        let [q, v, a] = &states[k];
        let _ = black_box(aba(
            &model,
            &mut data,
            black_box(q),
            black_box(v),
            black_box(a),
        ));
    });
    let mut jacobian = faer::Mat::<f64>::zeros(6, n);
    let jacobian_t = time(allocations, |k| {
        forward_kinematics(&model, &mut data, black_box(&states[k][0]));
        let _ = frame_jacobian(
            &model,
            &data,
            frame,
            ReferenceFrame::LocalWorldAligned,
            jacobian.as_mut(),
        );
        black_box(&jacobian);
    });
    let crba_t = time(allocations, |k| {
        black_box(crba(&model, &mut data, black_box(&states[k][0])));
    });

    forward_kinematics(&model, &mut data, q0);
    let start = frame_placement(&model, &data, frame);
    let lin: Vec<f64> = (0..3).map(|i| start.translation[i]).collect();
    let end: Vec<f64> = lin.iter().map(|x| x + 0.1).collect();
    let trajectory = QuinticLine::new(lin, end, 1.0);
    let mut steps = Vec::new();
    for strategy in Strategy::all_default() {
        let mut step = |path: ResolvePath| -> Result<Timing, String> {
            let task = Task::full_pose(&model, &frame_name).map_err(|e| format!("task: {e}"))?;
            let mut controller = ResolvedAcceleration::new(
                &model,
                task,
                strategy,
                vec![256.0; 6],
                vec![32.0; 6],
                start,
            );
            controller.path = path;
            controller
                .torque(&model, &mut data, &trajectory, 0.0, q0, v0)
                .map_err(|e| format!("resolve_step ({strategy}, {n} joints): {e}"))?;
            Ok(time(allocations, |k| {
                let [q, v, _] = &states[k];
                let t = 0.5 * k as f64 / SCALING_STATES as f64;
                let _ = black_box(controller.torque(
                    &model,
                    &mut data,
                    &trajectory,
                    t,
                    black_box(q),
                    black_box(v),
                ));
            }))
        };
        let dense = step(ResolvePath::Dense)?;
        let recursive = if OperatorResolver::supports(strategy) {
            Some(step(ResolvePath::Recursive)?)
        } else {
            None
        };
        steps.push(StepTimings {
            strategy: strategy.to_string(),
            dense,
            recursive,
        });
    }
    Ok(ChainTimings {
        dof: n,
        rnea: rnea_t,
        aba: aba_t,
        jacobian: jacobian_t,
        crba: crba_t,
        steps,
    })
}

/// The report as Markdown tables: the dynamics and the stability-switching step per chain,
/// then every strategy's step per path, with its growth over the last two sizes and its ratio
/// to RNEA at the largest.
pub fn markdown(chains: &[ChainTimings]) -> String {
    use std::fmt::Write;
    let mut s = String::new();
    let int = |x: f64| {
        let v = x.round() as u64;
        let digits = v.to_string();
        let mut out = String::new();
        for (i, c) in digits.chars().enumerate() {
            if i > 0 && (digits.len() - i).is_multiple_of(3) {
                out.push(',');
            }
            out.push(c);
        }
        out
    };
    let _ = writeln!(
        s,
        "| DOF | rnea | aba | jacobian | crba | resolve_step (stability-switching, dense) | resolve_step (stability-switching, recursive) |"
    );
    let _ = writeln!(s, "|---:|---:|---:|---:|---:|---:|---:|");
    let switching = Strategy::StabilitySwitching.to_string();
    for c in chains {
        let step = c.steps.iter().find(|t| t.strategy == switching);
        let (dense, recursive) = match step {
            Some(t) => (
                int(t.dense.ns),
                t.recursive.map_or("—".to_owned(), |r| int(r.ns)),
            ),
            None => ("—".to_owned(), "—".to_owned()),
        };
        let _ = writeln!(
            s,
            "| {} | {} | {} | {} | {} | {dense} | {recursive} |",
            c.dof,
            int(c.rnea.ns),
            int(c.aba.ns),
            int(c.jacobian.ns),
            int(c.crba.ns)
        );
    }
    let _ = writeln!(s);
    let mut header = String::from("| resolve_step, ns | path |");
    let mut rule = String::from("|---|---|");
    for c in chains {
        let _ = write!(header, " {} |", c.dof);
        rule.push_str("---:|");
    }
    let growth = chains.len() >= 2;
    if growth {
        let (a, b) = (chains[chains.len() - 2].dof, chains[chains.len() - 1].dof);
        let _ = write!(header, " {a}→{b} |");
        rule.push_str("---:|");
    }
    if let Some(last) = chains.last() {
        let _ = write!(header, " / rnea at {} |", last.dof);
        rule.push_str("---:|");
    }
    let _ = writeln!(s, "{header}\n{rule}");
    let Some(first) = chains.first() else {
        return s;
    };
    for (i, step) in first.steps.iter().enumerate() {
        for recursive in [false, true] {
            let pick = |c: &ChainTimings| {
                let t = &c.steps[i];
                if recursive {
                    t.recursive
                } else {
                    Some(t.dense)
                }
            };
            if pick(first).is_none() {
                continue;
            }
            let path = if recursive { "recursive" } else { "dense" };
            let mut row = format!("| {} | {path} |", step.strategy);
            for c in chains {
                let _ = write!(row, " {} |", pick(c).map_or("—".to_owned(), |t| int(t.ns)));
            }
            let n = chains.len();
            if growth && let (Some(a), Some(b)) = (pick(&chains[n - 2]), pick(&chains[n - 1])) {
                let _ = write!(row, " {:.1}× |", b.ns / a.ns);
            }
            let last = &chains[n - 1];
            if let Some(t) = pick(last) {
                let _ = write!(row, " {:.1}× |", t.ns / last.rnea.ns);
            }
            let _ = writeln!(s, "{row}");
        }
    }
    let allocated: usize = chains
        .iter()
        .flat_map(|c| {
            [c.rnea, c.aba, c.jacobian, c.crba].into_iter().chain(
                c.steps
                    .iter()
                    .flat_map(|t| std::iter::once(t.dense).chain(t.recursive)),
            )
        })
        .map(|t| t.allocations)
        .sum();
    let _ = writeln!(
        s,
        "\nallocations inside the timed batches: {allocated}; median of {SCALING_REPEATS} batches of ≈ {} ms each",
        BATCH_NS / 1e6
    );
    s
}
