//! Classical fourth-order Runge–Kutta for the second-order system q̈ = f(t, q, q̇), fixed step,
//! on a vector space ([`Rk4::step`]) or on a robot's configuration manifold
//! ([`Rk4::step_on`]: a floating base's position and quaternion). Buffers are sized once; a
//! step allocates nothing.
//!
//! On the manifold the step is Runge–Kutta–Munthe-Kaas of order 4 (Munthe-Kaas 1999; Hairer,
//! Lubich & Wanner, *Geometric Numerical Integration*, §IV.8): each stage's configuration is
//! `q ⊕ ξ`, the local coordinates ξ are integrated as a vector with rate `dexp⁻¹_ξ v`
//! ([`rbd_core::local_rate`]), and the step ends at `q ⊕ ξ₁`. The quaternion never leaves the
//! unit sphere. On one-DOF joints `q ⊕ ξ = q + ξ` and the rate is v, so the step is the
//! classical one, bit for bit.

use rbd_core::Model;

/// RK4 integrator for a state (q, v): nq position and nv velocity coordinates.
#[derive(Clone, Debug)]
pub struct Rk4 {
    q_stage: Vec<f64>,
    v_stage: Vec<f64>,
    xi: Vec<f64>,
    k_q: [Vec<f64>; 4],
    k_v: [Vec<f64>; 4],
}

impl Rk4 {
    /// An integrator for `n` coordinates on a vector space (nq = nv = n).
    pub fn new(n: usize) -> Self {
        Self::sized(n, n)
    }

    /// An integrator for `model`'s configuration space (nq, nv) for [`Rk4::step_on`].
    pub fn for_model(model: &Model) -> Self {
        Self::sized(model.nq(), model.nv())
    }

    fn sized(nq: usize, nv: usize) -> Self {
        let z = || vec![0.0; nv];
        Self {
            q_stage: vec![0.0; nq],
            v_stage: z(),
            xi: z(),
            k_q: [z(), z(), z(), z()],
            k_v: [z(), z(), z(), z()],
        }
    }

    /// Advances (q, v) of `model` (lengths nq and nv) from t by `dt` on the configuration
    /// manifold, with `accel(t, q, v, out)` writing the nv accelerations into `out`. Stages at
    /// t, t + dt/2, t + dt/2, t + dt; weights 1/6, 1/3, 1/3, 1/6 (see the module documentation).
    // one index over the stage vectors reads like the textbook's formulas
    #[allow(clippy::needless_range_loop)]
    pub fn step_on<F>(
        &mut self,
        model: &Model,
        t: f64,
        dt: f64,
        q: &mut [f64],
        v: &mut [f64],
        mut accel: F,
    ) where
        F: FnMut(f64, &[f64], &[f64], &mut [f64]),
    {
        let n = v.len();
        let offsets = [0.0, 0.5 * dt, 0.5 * dt, dt];
        for (stage, &h) in offsets.iter().enumerate() {
            if stage == 0 {
                self.q_stage.copy_from_slice(q);
                self.v_stage.copy_from_slice(v);
                self.xi.fill(0.0);
            } else {
                for i in 0..n {
                    self.xi[i] = h * self.k_q[stage - 1][i];
                    self.v_stage[i] = v[i] + h * self.k_v[stage - 1][i];
                }
                rbd_core::integrate(model, q, &self.xi, 1.0, &mut self.q_stage);
            }
            rbd_core::local_rate(model, &self.xi, &self.v_stage, &mut self.k_q[stage]);
            accel(
                t + offsets[stage],
                &self.q_stage,
                &self.v_stage,
                &mut self.k_v[stage],
            );
        }
        let w = dt / 6.0;
        for i in 0..n {
            self.xi[i] =
                w * (self.k_q[0][i] + 2.0 * (self.k_q[1][i] + self.k_q[2][i]) + self.k_q[3][i]);
            v[i] += w * (self.k_v[0][i] + 2.0 * (self.k_v[1][i] + self.k_v[2][i]) + self.k_v[3][i]);
        }
        self.q_stage.copy_from_slice(q);
        rbd_core::integrate(model, &self.q_stage, &self.xi, 1.0, q);
    }

    /// [`Rk4::step_on`] on `model`'s manifold, or [`Rk4::step`] on a vector space when
    /// `model` is `None` (the reduced state of a model with mimic joints, whose independent
    /// joints all have one coordinate).
    pub fn step_in<F>(
        &mut self,
        model: Option<&Model>,
        t: f64,
        dt: f64,
        q: &mut [f64],
        v: &mut [f64],
        accel: F,
    ) where
        F: FnMut(f64, &[f64], &[f64], &mut [f64]),
    {
        match model {
            Some(model) => self.step_on(model, t, dt, q, v, accel),
            None => self.step(t, dt, q, v, accel),
        }
    }

    /// Advances (q, v) from t by `dt`, with `accel(t, q, v, out)` writing q̈ into `out`.
    /// Stages at t, t + dt/2, t + dt/2, t + dt; weights 1/6, 1/3, 1/3, 1/6.
    pub fn step<F>(&mut self, t: f64, dt: f64, q: &mut [f64], v: &mut [f64], mut accel: F)
    where
        F: FnMut(f64, &[f64], &[f64], &mut [f64]),
    {
        let n = q.len();
        let offsets = [0.0, 0.5 * dt, 0.5 * dt, dt];
        for (stage, &h) in offsets.iter().enumerate() {
            if stage == 0 {
                self.q_stage.copy_from_slice(q);
                self.v_stage.copy_from_slice(v);
            } else {
                for i in 0..n {
                    self.q_stage[i] = q[i] + h * self.k_q[stage - 1][i];
                    self.v_stage[i] = v[i] + h * self.k_v[stage - 1][i];
                }
            }
            self.k_q[stage].copy_from_slice(&self.v_stage);
            accel(
                t + offsets[stage],
                &self.q_stage,
                &self.v_stage,
                &mut self.k_v[stage],
            );
        }
        let w = dt / 6.0;
        for i in 0..n {
            q[i] += w * (self.k_q[0][i] + 2.0 * (self.k_q[1][i] + self.k_q[2][i]) + self.k_q[3][i]);
            v[i] += w * (self.k_v[0][i] + 2.0 * (self.k_v[1][i] + self.k_v[2][i]) + self.k_v[3][i]);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// q̈ = −q from (1, 0): q(t) = cos t. Error after t = 1 with `steps` steps.
    fn oscillator_error(steps: usize) -> f64 {
        let mut rk = Rk4::new(1);
        let (mut q, mut v) = ([1.0], [0.0]);
        let dt = 1.0 / steps as f64;
        for k in 0..steps {
            rk.step(k as f64 * dt, dt, &mut q, &mut v, |_, q, _, a| a[0] = -q[0]);
        }
        (q[0] - 1.0f64.cos()).abs()
    }

    #[test]
    fn converges_with_order_four() {
        let (e1, e2) = (oscillator_error(20), oscillator_error(40));
        let order = (e1 / e2).log2();
        assert!((order - 4.0).abs() < 0.1, "observed order {order}");
    }

    #[test]
    fn stages_see_time() {
        // q̈ = t from rest: q(1) = 1/6 exactly (RK4 is exact for cubics in t)
        let mut rk = Rk4::new(1);
        let (mut q, mut v) = ([0.0], [0.0]);
        rk.step(0.0, 1.0, &mut q, &mut v, |t, _, _, a| a[0] = t);
        assert!((q[0] - 1.0 / 6.0).abs() < 1e-15 && (v[0] - 0.5).abs() < 1e-15);
    }
}
