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
//! - **external forces** ([`Plant::set_external_forces`], the scenario key `external_force`):
//!   wrenches in world axes on named frames, each over a time window, turned into the joint
//!   frames at the stage's configuration and given to ABA (`rbd_core::aba_with_forces`).
//!
//! - **mimic joints** ([`Plant::with_mimic`], the scenario key `"mimic": true`): the state is
//!   the reduced one (independent joints only) and `q̈ = M_r⁻¹ (τ + Gᵀ τ_f(G q̇) − N_r)` by
//!   [`MimicReduction::forward_dynamics`]; the friction is the full model's, of every joint,
//!   at the expanded velocity, and saturation clamps each independent joint at its own
//!   effort limit (the motor that drives it and its mimics).
//!
//! Friction and external forces are forces of the plant's state (and time), so they are
//! evaluated in every RK4 stage; the commanded torque is what the controller holds. The plant
//! owns its [`Data`]; nothing here allocates after [`Plant::new`] and
//! [`Plant::set_external_forces`].

use rbd_core::nalgebra::Vector3;
use rbd_core::{
    ApplicationPoint, Data, DynamicsError, Force, MimicReduction, Model, UrdfErrorKind,
    add_world_wrench, forward_kinematics,
};

use crate::coordinates::Coordinates;

/// A wrench on a frame of the plant over a time window: a force (N) and a moment (N·m), both
/// in world axes, applied at `point` of frame `frame`, while `start ≤ t < end` (s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExternalWrench {
    /// The frame (an index into the model's frames) whose body takes the wrench.
    pub frame: usize,
    /// Force, world axes, N.
    pub force: Vector3<f64>,
    /// Moment, world axes, N·m (about the point of application).
    pub torque: Vector3<f64>,
    /// Where the force acts.
    pub point: ApplicationPoint,
    /// Start of the window, s (inclusive).
    pub start: f64,
    /// End of the window, s (exclusive; ∞ for a force that stays).
    pub end: f64,
}

impl ExternalWrench {
    /// Whether the wrench acts at time `t` (s).
    pub fn is_active(&self, t: f64) -> bool {
        self.start <= t && t < self.end
    }
}

/// Adds the wrenches of `wrenches` active at `t` to `fext` (one force per joint, zeroed
/// first), after forward kinematics at `q` into `data`; returns whether any was active (`fext`
/// is all zero otherwise). Allocates nothing.
pub fn external_forces_at(
    model: &Model,
    data: &mut Data,
    wrenches: &[ExternalWrench],
    t: f64,
    q: &[f64],
    fext: &mut [Force],
) -> bool {
    fext.fill(Force::ZERO);
    if !wrenches.iter().any(|w| w.is_active(t)) {
        return false;
    }
    forward_kinematics(model, data, q);
    for w in wrenches.iter().filter(|w| w.is_active(t)) {
        add_world_wrench(model, data, fext, w.frame, &w.force, &w.torque, w.point);
    }
    true
}

/// Why the plant's friction could not be read from its URDF.
#[derive(Debug, thiserror::Error)]
pub enum PlantError {
    /// The URDF text does not parse (the error names the element at fault).
    #[error(transparent)]
    Urdf(#[from] UrdfErrorKind),
}

/// Default Coulomb smoothing speed v_s, rad/s (or m/s).
pub const DEFAULT_COULOMB_SMOOTHING: f64 = 0.01;

/// Joint friction of the plant, one entry per velocity coordinate of the model (a planar
/// joint's `<dynamics>` applies to each of its three).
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
    /// The external wrenches on the plant ([`Plant::set_external_forces`]).
    wrenches: Vec<ExternalWrench>,
    /// Their joint-frame forces at the current stage.
    fext: Vec<Force>,
    /// The effort limit of each coordinate of the state (N·m or N; ∞ for a planar joint's).
    effort: Vec<f64>,
    /// The reduction of the mimic joints, when the state is the reduced one.
    mimic: Option<MimicReduction>,
    /// The full velocity `G v` and the reduced friction torque (mimic only).
    v_full: Vec<f64>,
    applied_reduced: Vec<f64>,
}

impl Plant {
    /// A plant on `model` with `friction` (one entry per velocity coordinate of `model`).
    pub fn new(model: Model, friction: Friction) -> Self {
        let n = model.nv();
        debug_assert_eq!(friction.viscous.len(), n);
        debug_assert_eq!(friction.coulomb.len(), n);
        let effort = Coordinates::new(&model, None)
            .limits()
            .iter()
            .map(|l| l.effort)
            .collect();
        Self {
            data: Data::new(&model),
            has_friction: !friction.is_none(),
            friction,
            applied: vec![0.0; n],
            wrenches: Vec::new(),
            fext: vec![Force::ZERO; model.joints().len()],
            effort,
            mimic: None,
            v_full: Vec::new(),
            applied_reduced: Vec::new(),
            model,
        }
    }

    /// The same plant on the reduced state of `mimic` (built from this plant's model): q, v
    /// and τ have one entry per independent joint, forward dynamics is
    /// [`MimicReduction::forward_dynamics`] (see the module documentation). The friction
    /// stays one entry per velocity coordinate of the full model. External forces are not
    /// applied to a mimic plant (the scenario refuses them).
    pub fn with_mimic(mut self, mimic: MimicReduction) -> Self {
        self.effort = Coordinates::new(&self.model, Some(&mimic))
            .limits()
            .iter()
            .map(|l| l.effort)
            .collect();
        self.v_full = vec![0.0; self.model.nv()];
        self.applied_reduced = vec![0.0; mimic.nv()];
        self.mimic = Some(mimic);
        self
    }

    /// The reduction of the mimic joints, when the plant runs on the reduced state.
    pub fn mimic(&self) -> Option<&MimicReduction> {
        self.mimic.as_ref()
    }

    /// The external wrenches [`Plant::acceleration_at`] applies (frames of the plant's model).
    pub fn set_external_forces(&mut self, wrenches: Vec<ExternalWrench>) {
        self.wrenches = wrenches;
    }

    /// The external wrenches on the plant.
    pub fn external_forces(&self) -> &[ExternalWrench] {
        &self.wrenches
    }

    /// The plant's model.
    pub fn model(&self) -> &Model {
        &self.model
    }

    /// The plant's friction.
    pub fn friction(&self) -> &Friction {
        &self.friction
    }

    /// Clamps `tau` to ±effort of the plant's coordinates; returns the first one clamped.
    pub fn saturate(&self, tau: &mut [f64]) -> Option<usize> {
        let mut first = None;
        for (j, (t, &limit)) in tau.iter_mut().zip(&self.effort).enumerate() {
            if t.abs() > limit {
                *t = t.clamp(-limit, limit);
                first.get_or_insert(j);
            }
        }
        first
    }

    /// `q̈ = ABA(q, q̇, τ + τ_f(q̇))` into `out` (rad/s²) for the applied torque `tau` (N·m),
    /// without the external wrenches (see [`Plant::acceleration_at`]).
    pub fn acceleration(
        &mut self,
        q: &[f64],
        v: &[f64],
        tau: &[f64],
        out: &mut [f64],
    ) -> Result<(), DynamicsError> {
        self.acceleration_with(None, q, v, tau, out)
    }

    /// [`Plant::acceleration`] at time `t` (s), with the external wrenches active then.
    pub fn acceleration_at(
        &mut self,
        t: f64,
        q: &[f64],
        v: &[f64],
        tau: &[f64],
        out: &mut [f64],
    ) -> Result<(), DynamicsError> {
        self.acceleration_with(Some(t), q, v, tau, out)
    }

    /// The plant's dynamics, with the external wrenches at `t` when given.
    fn acceleration_with(
        &mut self,
        t: Option<f64>,
        q: &[f64],
        v: &[f64],
        tau: &[f64],
        out: &mut [f64],
    ) -> Result<(), DynamicsError> {
        if let Some(mimic) = self.mimic.as_mut() {
            // τ + Gᵀ τ_f(G v): the friction of every joint, mimics included, on the reduced
            // motion
            let torque = if self.has_friction {
                mimic.expand_velocity(v, &mut self.v_full);
                self.friction.torque_into(&self.v_full, &mut self.applied);
                mimic.reduce_torque(&self.applied, &mut self.applied_reduced);
                for (a, t) in self.applied_reduced.iter_mut().zip(tau) {
                    *a += t;
                }
                &self.applied_reduced[..]
            } else {
                tau
            };
            let qdd = mimic.forward_dynamics(&self.model, &mut self.data, q, v, torque)?;
            out.copy_from_slice(qdd);
            return Ok(());
        }
        let torque = if self.has_friction {
            self.friction.torque_into(v, &mut self.applied);
            for (a, t) in self.applied.iter_mut().zip(tau) {
                *a += t;
            }
            &self.applied[..]
        } else {
            tau
        };
        let (model, data) = (&self.model, &mut self.data);
        let forced = match t {
            Some(t) => external_forces_at(model, data, &self.wrenches, t, q, &mut self.fext),
            None => false,
        };
        let qdd = if forced {
            rbd_core::aba_with_forces(model, data, q, v, torque, &self.fext)?
        } else {
            rbd_core::aba(model, data, q, v, torque)?
        };
        out.copy_from_slice(qdd);
        Ok(())
    }
}

/// Friction from the URDF's `<dynamics damping friction>` of each joint of `model` (0 where a
/// joint has none; a joint with several coordinates, a planar one, gives its values to each
/// of them); `text` is the URDF the model was built from.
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
            let dofs = model.idx_v(j + 1)..model.idx_v(j + 1) + joint.kind.nv();
            friction.viscous[dofs.clone()].fill(dynamics.damping);
            friction.coulomb[dofs].fill(dynamics.friction);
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

    /// A planar joint's `<dynamics>` applies to each of its three velocity coordinates, and
    /// it has no effort limit (its `<limit>` is not read): saturation clamps only the others.
    #[test]
    fn a_planar_joint_has_friction_per_coordinate_and_no_effort_limit() {
        let urdf = r#"<robot name="p">
          <link name="world"/>
          <link name="base"><inertial><mass value="5"/>
            <inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
          <link name="arm"><inertial><origin xyz="0.2 0 0"/><mass value="1"/>
            <inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial></link>
          <joint name="base" type="planar"><parent link="world"/><child link="base"/>
            <axis xyz="0 0 1"/><limit effort="1" velocity="1"/>
            <dynamics damping="0.5" friction="0.25"/></joint>
          <joint name="j" type="revolute"><parent link="base"/><child link="arm"/>
            <axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="2" velocity="3"/>
            <dynamics damping="0.1"/></joint>
        </robot>"#;
        let model = Model::from_urdf_str(urdf).unwrap();
        assert_eq!((model.nq(), model.nv()), (5, 4));
        let friction = urdf_friction(urdf, &model).unwrap();
        assert_eq!(friction.viscous, [0.5, 0.5, 0.5, 0.1]);
        assert_eq!(friction.coulomb, [0.25, 0.25, 0.25, 0.0]);
        let plant = Plant::new(model, friction);
        let mut tau = [10.0, -10.0, 10.0, -10.0];
        assert_eq!(plant.saturate(&mut tau), Some(3));
        assert_eq!(tau, [10.0, -10.0, 10.0, -2.0]);
    }
}
