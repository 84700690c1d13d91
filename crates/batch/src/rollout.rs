//! Batch rollouts: B independent copies of a robot integrated forward T steps of `dt` by
//! classical RK4 on the configuration manifold (`rbd_sim::Rk4::step_on`'s stages, ABA as the
//! dynamics), under given torques held over each step ([`rollout`]) or a linear feedback law
//! evaluated at the start of each step ([`rollout_feedback`]).
//!
//! Shapes are row-major: q0 (B, nq), v0 (B, nv), torques (B, T, nv), references q_ref
//! (B, T, nq) and v_ref (B, T, nv), gains K_p and K_d (nv, nv) shared by every state; the
//! trajectories q (B, T + 1, nq) and v (B, T + 1, nv) start with q0, v0; the applied torques
//! (B, T, nv). On a model whose joints all have one coordinate the states run in SIMD lanes
//! ([`crate::BatchData::set_simd`]) and equal the state-by-state rollout bit for bit; each step
//! allocates nothing.

// one index over the stage vectors reads like the textbook's formulas (as `rbd_sim::Rk4`)
#![allow(clippy::needless_range_loop)]

use rbd_core::Model;

use crate::driver::{rows, rows_mut, run_lanes};
use crate::error::StateFailure;
use crate::lanes::algebra::L;
use crate::lanes::{Kernel, LaneData, gather};
use crate::{BatchData, BatchError, Workspace};

/// The feedback law of [`rollout_feedback`]: `τ_t = τ_ff,t + K_p (q_ref,t ⊖ q_t) +
/// K_d (v_ref,t − v_t)`, evaluated at the state that starts step t and held over the step.
#[derive(Clone, Copy, Debug)]
pub struct Feedback<'a> {
    /// Reference configurations, (B, T, nq) row-major.
    pub q_ref: &'a [f64],
    /// Reference velocities, (B, T, nv) row-major.
    pub v_ref: &'a [f64],
    /// Position gain K_p, (nv, nv) row-major, N·m/rad (N/m for prismatic rows).
    pub kp: &'a [f64],
    /// Velocity gain K_d, (nv, nv) row-major, N·m·s/rad (N·s/m).
    pub kd: &'a [f64],
}

/// Integrates every state of the batch T steps forward under the torques `tau` (B, T, nv; row
/// t of a state held over step t): q0 (B, nq) and v0 (B, nv) in, the trajectories q
/// (B, T + 1, nq) and v (B, T + 1, nv) out (entry 0 is the start). T is `tau`'s length over
/// B · nv. RK4 on the configuration manifold with step `dt` (s), ABA as the dynamics.
///
/// [`BatchError::Dynamics`] names the first state (row) at which ABA fails at some stage;
/// the states before it are written, that state's trajectory only up to the failing step.
#[allow(clippy::too_many_arguments)]
pub fn rollout(
    model: &Model,
    data: &mut BatchData,
    q0: &[f64],
    v0: &[f64],
    tau: &[f64],
    dt: f64,
    q: &mut [f64],
    v: &mut [f64],
) -> Result<(), BatchError> {
    run(model, data, q0, v0, tau, None, dt, q, v, &mut [])
}

/// [`rollout`] under the feedback law of `feedback` on top of the feed-forward torques `tau_ff`
/// (B, T, nv), writing the torques it applied at each step into `applied` (B, T, nv).
#[allow(clippy::too_many_arguments)]
pub fn rollout_feedback(
    model: &Model,
    data: &mut BatchData,
    q0: &[f64],
    v0: &[f64],
    tau_ff: &[f64],
    feedback: &Feedback<'_>,
    dt: f64,
    q: &mut [f64],
    v: &mut [f64],
    applied: &mut [f64],
) -> Result<(), BatchError> {
    let nv = model.nv();
    for (argument, gain) in [("kp", feedback.kp), ("kd", feedback.kd)] {
        if gain.len() != nv * nv {
            return Err(BatchError::Length {
                argument,
                states: nv,
                width: nv,
                expected: nv * nv,
                found: gain.len(),
            });
        }
    }
    run(
        model,
        data,
        q0,
        v0,
        tau_ff,
        Some(feedback),
        dt,
        q,
        v,
        applied,
    )
}

#[allow(clippy::too_many_arguments)]
fn run(
    model: &Model,
    data: &mut BatchData,
    q0: &[f64],
    v0: &[f64],
    tau: &[f64],
    feedback: Option<&Feedback<'_>>,
    dt: f64,
    q: &mut [f64],
    v: &mut [f64],
    applied: &mut [f64],
) -> Result<(), BatchError> {
    let (nq, nv) = (model.nq(), model.nv());
    // T from τ's length: B from q0 (checked again, with every other length, by the driver)
    let states = q0.len().checked_div(nq).unwrap_or(0);
    let steps = tau.len().checked_div(states * nv).unwrap_or(0);
    let singular = data.singular_pivot();
    let kernel = Rollout {
        model,
        dt,
        steps,
        singular,
        gains: feedback.map(|f| (f.kp, f.kd)),
    };
    let (q_ref, v_ref) = feedback.map_or((&[][..], &[][..]), |f| (f.q_ref, f.v_ref));
    let feedback_width = |w: usize| if feedback.is_some() { steps * w } else { 0 };
    run_lanes(
        model,
        data,
        [
            rows("q0", q0, nq),
            rows("v0", v0, nv),
            rows("tau", tau, steps * nv),
            rows("q_ref", q_ref, feedback_width(nq)),
            rows("v_ref", v_ref, feedback_width(nv)),
        ],
        [
            rows_mut("q", q, (steps + 1) * nq),
            rows_mut("v", v, (steps + 1) * nv),
            rows_mut("applied", applied, feedback_width(nv)),
        ],
        &kernel,
    )
}

/// The RK4 buffers of one state on the scalar path (one worker's, sized once).
#[derive(Clone, Debug)]
pub(crate) struct Rk4Buffers {
    q: Vec<f64>,
    v: Vec<f64>,
    tau: Vec<f64>,
    q_stage: Vec<f64>,
    v_stage: Vec<f64>,
    xi: Vec<f64>,
    error: Vec<f64>,
    k_q: [Vec<f64>; 4],
    k_v: [Vec<f64>; 4],
}

impl Rk4Buffers {
    pub(crate) fn new(model: &Model) -> Self {
        let (nq, nv) = (model.nq(), model.nv());
        let z = || vec![0.0; nv];
        Rk4Buffers {
            q: vec![0.0; nq],
            v: z(),
            tau: z(),
            q_stage: vec![0.0; nq],
            v_stage: z(),
            xi: z(),
            error: z(),
            k_q: [z(), z(), z(), z()],
            k_v: [z(), z(), z(), z()],
        }
    }

    fn fits(&self, model: &Model) -> bool {
        self.q.len() == model.nq() && self.v.len() == model.nv()
    }
}

/// The lane RK4 buffers (N states).
#[derive(Clone, Debug)]
pub(crate) struct LaneRk4<const N: usize> {
    q: Vec<L<N>>,
    v: Vec<L<N>>,
    k_q: [Vec<L<N>>; 4],
    k_v: [Vec<L<N>>; 4],
}

impl<const N: usize> LaneRk4<N> {
    pub(crate) fn new(model: &Model) -> Self {
        let (nq, nv) = (model.nq(), model.nv());
        let z = || vec![L::zero(); nv];
        LaneRk4 {
            q: vec![L::zero(); nq],
            v: z(),
            k_q: [z(), z(), z(), z()],
            k_v: [z(), z(), z(), z()],
        }
    }
}

/// One rollout per state: RK4 steps of ABA, torques given or from the feedback law.
struct Rollout<'m> {
    model: &'m Model,
    dt: f64,
    steps: usize,
    singular: f64,
    /// K_p and K_d, (nv, nv) row-major, for the feedback form.
    gains: Option<(&'m [f64], &'m [f64])>,
}

impl Rollout<'_> {
    /// The RK4 stage offsets of `rbd_sim::Rk4` and the final weight.
    fn offsets(&self) -> ([f64; 4], f64) {
        let dt = self.dt;
        ([0.0, 0.5 * dt, 0.5 * dt, dt], dt / 6.0)
    }
}

impl Kernel<5, 3> for Rollout<'_> {
    fn widths(&self) -> ([usize; 5], [usize; 3]) {
        let (nq, nv, t) = (self.model.nq(), self.model.nv(), self.steps);
        let fb = |w: usize| if self.gains.is_some() { t * w } else { 0 };
        (
            [nq, nv, t * nv, fb(nq), fb(nv)],
            [(t + 1) * nq, (t + 1) * nv, fb(nv)],
        )
    }

    /// `rbd_sim::Rk4::step_on` with `rbd_core::aba`, step after step.
    fn state(
        &self,
        worker: &mut Workspace,
        [q0, v0, tau, q_ref, v_ref]: [&[f64]; 5],
        [q_out, v_out, applied]: [&mut [f64]; 3],
    ) -> Result<(), StateFailure> {
        let model = self.model;
        let (nq, nv) = (model.nq(), model.nv());
        if !worker.rk4.as_ref().is_some_and(|b| b.fits(model)) {
            worker.rk4 = Some(Box::new(Rk4Buffers::new(model)));
        }
        let buffers = worker.rk4.as_mut().expect("just created");
        let data = &mut worker.data;
        let Rk4Buffers {
            q,
            v,
            tau: tau_t,
            q_stage,
            v_stage,
            xi,
            error,
            k_q,
            k_v,
        } = &mut **buffers;
        q.copy_from_slice(q0);
        v.copy_from_slice(v0);
        q_out[..nq].copy_from_slice(q);
        v_out[..nv].copy_from_slice(v);
        let (offsets, w) = self.offsets();
        for t in 0..self.steps {
            // the torque of this step, held over its four stages
            tau_t.copy_from_slice(&tau[t * nv..(t + 1) * nv]);
            if let Some((kp, kd)) = self.gains {
                rbd_core::difference(model, q, &q_ref[t * nq..(t + 1) * nq], error);
                let v_ref = &v_ref[t * nv..(t + 1) * nv];
                feedback(tau_t, kp, kd, error, v_ref, v);
                applied[t * nv..(t + 1) * nv].copy_from_slice(tau_t);
            }
            for (stage, &h) in offsets.iter().enumerate() {
                if stage == 0 {
                    q_stage.copy_from_slice(q);
                    v_stage.copy_from_slice(v);
                    xi.fill(0.0);
                } else {
                    for i in 0..nv {
                        xi[i] = h * k_q[stage - 1][i];
                        v_stage[i] = v[i] + h * k_v[stage - 1][i];
                    }
                    rbd_core::integrate(model, q, xi, 1.0, q_stage);
                }
                rbd_core::local_rate(model, xi, v_stage, &mut k_q[stage]);
                let ddq = rbd_core::aba(model, data, q_stage, v_stage, tau_t)?;
                k_v[stage].copy_from_slice(ddq);
            }
            for i in 0..nv {
                xi[i] = w * (k_q[0][i] + 2.0 * (k_q[1][i] + k_q[2][i]) + k_q[3][i]);
                v[i] += w * (k_v[0][i] + 2.0 * (k_v[1][i] + k_v[2][i]) + k_v[3][i]);
            }
            q_stage.copy_from_slice(q);
            rbd_core::integrate(model, q_stage, xi, 1.0, q);
            q_out[(t + 1) * nq..(t + 2) * nq].copy_from_slice(q);
            v_out[(t + 1) * nv..(t + 2) * nv].copy_from_slice(v);
        }
        Ok(())
    }

    /// The same in lanes, for one-coordinate joints: `q ⊕ ξ = q + ξ · 1` and the rate of ξ is
    /// v, as `rbd_core::integrate` and `local_rate` give them for those kinds.
    #[inline(always)]
    fn lanes<const N: usize>(
        &self,
        lanes: &mut LaneData<N>,
        [q0, v0, tau, q_ref, v_ref]: [&[f64]; 5],
        [q_out, v_out, applied]: [&mut [f64]; 3],
    ) -> Result<(), ()> {
        let model = self.model;
        let (nq, nv, steps) = (model.nq(), model.nv(), self.steps);
        let mut rk = lanes
            .rk4
            .take()
            .unwrap_or_else(|| Box::new(LaneRk4::new(model)));
        gather(q0, nq, &mut rk.q);
        gather(v0, nv, &mut rk.v);
        // rows of state l of the group: trajectory entry t at l·(T + 1)·n + t·n
        let write = |x: &[L<N>], n: usize, t: usize, out: &mut [f64]| {
            for (l, row) in out.chunks_exact_mut((steps + 1) * n).enumerate() {
                for (y, s) in row[t * n..(t + 1) * n].iter_mut().zip(x) {
                    *y = s.0[l];
                }
            }
        };
        let read = |rows: &[f64], per_state: usize, n: usize, t: usize, dst: &mut [L<N>]| {
            for (l, row) in rows.chunks_exact(per_state).enumerate() {
                for (d, x) in dst.iter_mut().zip(&row[t * n..(t + 1) * n]) {
                    d.0[l] = *x;
                }
            }
        };
        write(&rk.q, nq, 0, q_out);
        write(&rk.v, nv, 0, v_out);
        let (offsets, w) = self.offsets();
        let (two, one) = (L::<N>::splat(2.0), L::<N>::splat(1.0));
        let mut result = Ok(());
        'steps: for t in 0..steps {
            read(tau, steps * nv, nv, t, &mut lanes.tau);
            if let Some((kp, kd)) = self.gains {
                // e = q_ref − q (one-coordinate `difference`), ė = v_ref − v
                read(q_ref, steps * nq, nq, t, &mut lanes.q);
                read(v_ref, steps * nv, nv, t, &mut lanes.a);
                for i in 0..nv {
                    lanes.q[i] = lanes.q[i] - rk.q[i];
                    lanes.a[i] = lanes.a[i] - rk.v[i];
                }
                for i in 0..nv {
                    let mut tau_i = lanes.tau[i];
                    for j in 0..nv {
                        tau_i += L::splat(kp[i * nv + j]) * lanes.q[j];
                    }
                    for j in 0..nv {
                        tau_i += L::splat(kd[i * nv + j]) * lanes.a[j];
                    }
                    lanes.tau[i] = tau_i;
                }
                for (l, row) in applied.chunks_exact_mut(steps * nv).enumerate() {
                    for (y, s) in row[t * nv..(t + 1) * nv].iter_mut().zip(&lanes.tau) {
                        *y = s.0[l];
                    }
                }
            }
            for (stage, &h) in offsets.iter().enumerate() {
                let h = L::<N>::splat(h);
                if stage == 0 {
                    lanes.q[..nq].copy_from_slice(&rk.q);
                    lanes.v[..nv].copy_from_slice(&rk.v);
                } else {
                    for i in 0..nv {
                        let xi = h * rk.k_q[stage - 1][i];
                        lanes.v[i] = rk.v[i] + h * rk.k_v[stage - 1][i];
                        lanes.q[i] = rk.q[i] + xi * one;
                    }
                }
                rk.k_q[stage][..nv].copy_from_slice(&lanes.v[..nv]);
                if crate::lanes::aba::aba(model, lanes, self.singular).is_err() {
                    result = Err(());
                    break 'steps;
                }
                rk.k_v[stage][..nv].copy_from_slice(&lanes.ddq[..nv]);
            }
            let w = L::<N>::splat(w);
            for i in 0..nv {
                let k = &rk.k_q;
                let xi = w * (k[0][i] + two * (k[1][i] + k[2][i]) + k[3][i]);
                let k = &rk.k_v;
                rk.v[i] += w * (k[0][i] + two * (k[1][i] + k[2][i]) + k[3][i]);
                rk.q[i] += xi * one;
            }
            write(&rk.q, nq, t + 1, q_out);
            write(&rk.v, nv, t + 1, v_out);
        }
        lanes.rk4 = Some(rk);
        result
    }
}

/// `τ += K_p e + K_d (v_ref − v)`, entry i: `τ_i + Σ_j K_p,ij e_j` then `+ Σ_j K_d,ij ė_j`,
/// each sum in order of j (the order of the lane form).
fn feedback(tau: &mut [f64], kp: &[f64], kd: &[f64], e: &[f64], v_ref: &[f64], v: &[f64]) {
    let nv = tau.len();
    for i in 0..nv {
        let mut t = tau[i];
        for j in 0..nv {
            t += kp[i * nv + j] * e[j];
        }
        for j in 0..nv {
            t += kd[i * nv + j] * (v_ref[j] - v[j]);
        }
        tau[i] = t;
    }
}
