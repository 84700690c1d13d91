//! Classical fourth-order Runge–Kutta for the second-order system q̈ = f(t, q, q̇), fixed step.
//! Buffers are sized once; a step allocates nothing.

/// RK4 integrator for a state (q, v) of `n` coordinates.
#[derive(Clone, Debug)]
pub struct Rk4 {
    q_stage: Vec<f64>,
    v_stage: Vec<f64>,
    k_q: [Vec<f64>; 4],
    k_v: [Vec<f64>; 4],
}

impl Rk4 {
    /// An integrator for `n` coordinates.
    pub fn new(n: usize) -> Self {
        let z = || vec![0.0; n];
        Self {
            q_stage: z(),
            v_stage: z(),
            k_q: [z(), z(), z(), z()],
            k_v: [z(), z(), z(), z()],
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
