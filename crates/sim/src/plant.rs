//! The plant: the arm the controller drives, which need not be the controller's model.
//!
//! `q̈ = ABA(q, q̇, sat(τ_cmd) + τ_f)` on the plant's own [`Model`] (a URDF that may differ from
//! the controller's: a payload, ±10 % masses), with
//!
//! - **saturation** `sat(τ)ᵢ = clamp(τᵢ, −effortᵢ, effortᵢ)` at the plant's URDF effort limits
//!   (scenario `joint_limits: "saturate"`): an actuator delivers no more than its rating;
//! - **friction** `τ_f,i = −bᵢ q̇ᵢ − f_c,i tanh(q̇ᵢ / v_s)`: viscous `b` (N·m·s/rad) and Coulomb
//!   `f_c` (N·m), from the URDF's `<dynamics damping friction>` or given in the scenario. The
//!   Coulomb term's sign function is smoothed over `v_s` (rad/s, default
//!   [`DEFAULT_COULOMB_SMOOTHING`]) because a discontinuous right-hand side makes a fixed-step
//!   RK4 chatter around q̇ = 0 at the step rate; below v_s the friction acts as a stiff viscous
//!   term `f_c / v_s`, which the step must resolve (f_c/v_s ≪ M/h).
//!
//! Friction is a force of the plant's state, so it is evaluated in every RK4 stage; the
//! commanded torque is what the controller holds. The plant owns its [`Data`]; nothing here
//! allocates after [`Plant::new`].

use rbd_core::{Data, DynamicsError, Model, UrdfErrorKind};

/// Why the plant's friction could not be read from its URDF.
#[derive(Debug, thiserror::Error)]
pub enum PlantError {
    /// The URDF text does not parse (the error names the element at fault).
    #[error(transparent)]
    Urdf(#[from] UrdfErrorKind),
}

/// Default Coulomb smoothing speed v_s, rad/s (or m/s).
pub const DEFAULT_COULOMB_SMOOTHING: f64 = 0.01;

/// Joint friction of the plant, one entry per joint.
#[derive(Clone, Debug, PartialEq)]
pub struct Friction {
    /// Viscous coefficients b, N·m·s/rad (N·s/m).
    pub viscous: Vec<f64>,
    /// Coulomb levels f_c, N·m (N).
    pub coulomb: Vec<f64>,
    /// Smoothing speed v_s of the Coulomb term, rad/s (> 0).
    pub smoothing: f64,
}

impl Friction {
    /// No friction on `n` joints.
    pub fn none(n: usize) -> Self {
        Self {
            viscous: vec![0.0; n],
            coulomb: vec![0.0; n],
            smoothing: DEFAULT_COULOMB_SMOOTHING,
        }
    }

    /// Whether every coefficient is zero (the plant then adds nothing to τ).
    pub fn is_none(&self) -> bool {
        self.viscous.iter().chain(&self.coulomb).all(|c| *c == 0.0)
    }

    /// `τ_f = −b q̇ − f_c tanh(q̇ / v_s)` into `out` (N·m), velocities `v` in rad/s.
    pub fn torque_into(&self, v: &[f64], out: &mut [f64]) {
        for (((t, qd), b), fc) in out.iter_mut().zip(v).zip(&self.viscous).zip(&self.coulomb) {
            *t = -b * qd - fc * (qd / self.smoothing).tanh();
        }
    }
}

/// The simulated arm: its model, friction and workspace.
pub struct Plant {
    model: Model,
    data: Data,
    friction: Friction,
    has_friction: bool,
    applied: Vec<f64>,
}

impl Plant {
    /// A plant on `model` with `friction` (one entry per joint of `model`).
    pub fn new(model: Model, friction: Friction) -> Self {
        let n = model.nv();
        debug_assert_eq!(friction.viscous.len(), n);
        debug_assert_eq!(friction.coulomb.len(), n);
        Self {
            data: Data::new(&model),
            has_friction: !friction.is_none(),
            friction,
            applied: vec![0.0; n],
            model,
        }
    }

    /// The plant's model.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The plant's friction.
    pub fn friction(&self) -> &Friction {
        &self.friction
    }

    /// Clamps `tau` to ±effort of the plant's joints; returns the first joint clamped.
    pub fn saturate(&self, tau: &mut [f64]) -> Option<usize> {
        let mut first = None;
        for (j, (t, joint)) in tau.iter_mut().zip(self.model.joints()).enumerate() {
            let limit = joint.limits.effort;
            if t.abs() > limit {
                *t = t.clamp(-limit, limit);
                first.get_or_insert(j);
            }
        }
        first
    }

    /// `q̈ = ABA(q, q̇, τ + τ_f(q̇))` into `out` (rad/s²) for the applied torque `tau` (N·m).
    pub fn acceleration(
        &mut self,
        q: &[f64],
        v: &[f64],
        tau: &[f64],
        out: &mut [f64],
    ) -> Result<(), DynamicsError> {
        let torque = if self.has_friction {
            self.friction.torque_into(v, &mut self.applied);
            for (a, t) in self.applied.iter_mut().zip(tau) {
                *a += t;
            }
            &self.applied[..]
        } else {
            tau
        };
        let qdd = rbd_core::aba(&self.model, &mut self.data, q, v, torque)?;
        out.copy_from_slice(qdd);
        Ok(())
    }
}

/// Friction from the URDF's `<dynamics damping friction>` of each joint of `model` (0 where a
/// joint has none); `text` is the URDF the model was built from.
pub fn urdf_friction(text: &str, model: &Model) -> Result<Friction, PlantError> {
    let robot = rbd_core::urdf::read_robot(text)?;
    let mut friction = Friction::none(model.nv());
    for (j, joint) in model.joints().iter().enumerate() {
        if let Some(dynamics) = robot
            .joints
            .iter()
            .find(|u| u.name == joint.name)
            .and_then(|u| u.dynamics.as_ref())
        {
            friction.viscous[j] = dynamics.damping;
            friction.coulomb[j] = dynamics.friction;
        }
    }
    Ok(friction)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn friction_opposes_motion_and_is_odd() {
        let f = Friction {
            viscous: vec![0.5, 0.0],
            coulomb: vec![0.0, 2.0],
            smoothing: 0.01,
        };
        let mut plus = [0.0; 2];
        let mut minus = [0.0; 2];
        f.torque_into(&[1.0, 1.0], &mut plus);
        f.torque_into(&[-1.0, -1.0], &mut minus);
        assert_eq!(plus[0], -0.5);
        assert!(
            (plus[1] + 2.0).abs() < 1e-12,
            "saturated Coulomb {}",
            plus[1]
        );
        assert_eq!(plus, minus.map(|x| -x));
        f.torque_into(&[0.0, 0.0], &mut plus);
        assert_eq!(plus, [0.0, 0.0]);
    }
}
