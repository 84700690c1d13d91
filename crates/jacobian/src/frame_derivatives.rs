//! The derivatives of a frame's velocity and acceleration with respect to q, v and a, in the
//! three reference frames: Pinocchio's `computeForwardKinematicsDerivatives` followed by
//! `getFrameVelocityDerivatives` / `getFrameAccelerationDerivatives` (which differentiate the
//! *spatial* acceleration), and the classical acceleration's by the product rule. What a
//! task-space optimiser linearises.
//!
//! Derivatives with respect to q are taken on the tangent space (`q ⊕ δq`, δq ∈ ℝ^nv in each
//! joint's body frame, docs/conventions.md). In world coordinates at the world origin, with
//! `V_i`, `A_i` the spatial velocity and acceleration of body i and `s` a column of the world
//! motion subspace of a joint k supporting it (λ(k) its parent body), moving joint k turns the
//! whole subtree below it by the world twist `s δ`:
//!
//! - `∂V_i/∂q_k = s × (V_i − V_λ)` and `∂V_i/∂v_k = s` (the World Jacobian's column);
//! - `A_i = Σ_j (ˢS_j a_j + (V_j × ˢS_j) v_j)`, so `∂A_i/∂a_k = s`,
//!   `∂A_i/∂v_k = V_k × s + s × (V_i − V_λ)` and
//!   `∂A_i/∂q_k = s × (D − V_λ × W) + V_λ × (s × W)`, with `W = V_i − V_λ`, `D = A_i − A_λ`
//!   (the part of the subtree that turns with `s δ` is `W` and `D` without the cross terms of
//!   the parent's velocity `V_λ`, which does not turn).
//!
//! A frame's Local quantity is `ᶠX₀ V`, and the frame turns too: `∂(ᶠX₀ V)/∂q_k =
//! ᶠX₀ (∂V/∂q_k − s × V)`. LocalWorldAligned moves the linear part to the frame origin p, which
//! moves at `dp = s_lin + s_ang × p` per unit δ: `∂/∂q_k` adds `ω × dp` (ω the angular part of
//! the quantity) to the linear rows. The classical acceleration `a_c = (a_lin + ω × v_lin,
//! a_ang)` of the frame in the chosen coordinates then follows by the product rule.
//!
//! [`FrameDerivatives::compute`] runs the forward kinematics to accelerations once and keeps the
//! world placements, velocities and accelerations of every body *in the workspace* (not in
//! `Data`), so the frame queries that follow always read the state `compute` was given, never a
//! later forward kinematics'. Allocation-free after [`FrameDerivatives::new`].

use faer::{Mat, MatRef};
use rbd_core::spatial::{Motion, Pose};
use rbd_core::{Data, Model, forward_kinematics_acceleration};

use crate::error::JacobianError;
use crate::jacobian::{ReferenceFrame, express, write_column};

/// The workspace and results of the frame-derivative queries: the bodies' world quantities at
/// the state of the last [`compute`](Self::compute), and the six 6 × nv derivatives of the
/// last [`frame`](Self::frame) query (rows `[linear; angular]`, column j = derivative with
/// respect to velocity coordinate j).
#[derive(Clone, Debug)]
pub struct FrameDerivatives {
    nv: usize,
    /// `⁰M_i` of every body (index 0 the base).
    placements: Vec<Pose>,
    /// `V_i`, world coordinates at the world origin (m/s, rad/s).
    velocities: Vec<Motion>,
    /// `A_i`, the spatial acceleration, world coordinates at the world origin, gravity not
    /// included (m/s², rad/s²).
    accelerations: Vec<Motion>,
    computed: bool,
    dv_dq: Mat<f64>,
    dv_dv: Mat<f64>,
    da_dq: Mat<f64>,
    da_dv: Mat<f64>,
    da_da: Mat<f64>,
    dac_dq: Mat<f64>,
    dac_dv: Mat<f64>,
}

impl FrameDerivatives {
    /// A workspace sized for `model`.
    pub fn new(model: &Model) -> FrameDerivatives {
        let (nb, nv) = (model.nbodies(), model.nv());
        let zero = || Mat::zeros(6, nv);
        FrameDerivatives {
            nv,
            placements: vec![Pose::IDENTITY; nb],
            velocities: vec![Motion::ZERO; nb],
            accelerations: vec![Motion::ZERO; nb],
            computed: false,
            dv_dq: zero(),
            dv_dv: zero(),
            da_dq: zero(),
            da_dv: zero(),
            da_da: zero(),
            dac_dq: zero(),
            dac_dv: zero(),
        }
    }

    /// The kinematics of state (q, v, a) (lengths nq, nv, nv; a without gravity): runs
    /// [`forward_kinematics_acceleration`] on `data` and keeps every body's world placement,
    /// velocity and spatial acceleration. Panics if `data` or an input does not fit `model`.
    pub fn compute(&mut self, model: &Model, data: &mut Data, q: &[f64], v: &[f64], a: &[f64]) {
        assert!(
            self.placements.len() == model.nbodies() && self.nv == model.nv(),
            "FrameDerivatives::compute: the workspace was built for another model than '{}'",
            model.name()
        );
        forward_kinematics_acceleration(model, data, q, v, a);
        for i in model.bodies() {
            let pose = data.placements[i];
            self.placements[i] = pose;
            self.velocities[i] = pose.act_motion(&data.velocities[i]);
            self.accelerations[i] = pose.act_motion(&data.accelerations[i]);
        }
        self.computed = true;
    }

    /// Fills the derivatives of frame `frame`'s (index into `model.frames()`) velocity,
    /// spatial acceleration and classical acceleration in `reference`, at the state of the last
    /// [`compute`](Self::compute). Columns of joints that do not support the frame are zero.
    /// Errors if `frame` is out of range or nothing was computed yet.
    pub fn frame(
        &mut self,
        model: &Model,
        frame: usize,
        reference: ReferenceFrame,
    ) -> Result<(), JacobianError> {
        let f = model.frames().get(frame).ok_or(JacobianError::FrameIndex {
            index: frame,
            count: model.frames().len(),
        })?;
        if !self.computed || self.placements.len() != model.nbodies() || self.nv != model.nv() {
            return Err(JacobianError::DataMismatch {
                model: model.name().to_owned(),
            });
        }
        for m in [
            &mut self.dv_dq,
            &mut self.dv_dv,
            &mut self.da_dq,
            &mut self.da_dv,
            &mut self.da_da,
            &mut self.dac_dq,
            &mut self.dac_dv,
        ] {
            m.fill(0.0);
        }
        let body = f.body;
        let world_m_frame = self.placements[body].compose(&f.placement);
        let (v_i, a_i) = (self.velocities[body], self.accelerations[body]);
        // the frame's own velocity in `reference`, for the classical acceleration
        let frame_v = express(&v_i, reference, &world_m_frame);
        // backward over the joints that support the frame
        let mut k = body;
        while k > 0 {
            let parent = model.parent(k);
            let (v_parent, a_parent) = (self.velocities[parent], self.accelerations[parent]);
            let w = v_i - v_parent;
            let d = a_i - a_parent;
            let kind = model.joint_kind(k);
            for c in 0..kind.nv() {
                let col = model.idx_v(k) + c;
                let s = kind.world_subspace_column(&self.placements[k], c);
                // world coordinates at the world origin (module documentation)
                let dv_dq = s.cross_motion(&w);
                let da_dq = s.cross_motion(&(d - v_parent.cross_motion(&w)))
                    + v_parent.cross_motion(&s.cross_motion(&w));
                let da_dv = self.velocities[k].cross_motion(&s) + s.cross_motion(&w);
                // in `reference`, with the frame's own motion under joint k
                let (dv_dq, da_dq) = match reference {
                    ReferenceFrame::World => (dv_dq, da_dq),
                    ReferenceFrame::Local => (
                        world_m_frame.inv_act_motion(&(dv_dq - s.cross_motion(&v_i))),
                        world_m_frame.inv_act_motion(&(da_dq - s.cross_motion(&a_i))),
                    ),
                    ReferenceFrame::LocalWorldAligned => {
                        let p = world_m_frame.translation;
                        let dp = s.linear + s.angular.cross(&p);
                        let mut dv = express(&dv_dq, reference, &world_m_frame);
                        let mut da = express(&da_dq, reference, &world_m_frame);
                        dv.linear += v_i.angular.cross(&dp);
                        da.linear += a_i.angular.cross(&dp);
                        (dv, da)
                    }
                };
                let dv_dv = express(&s, reference, &world_m_frame);
                let da_dv = express(&da_dv, reference, &world_m_frame);
                // a_c = (a_lin + ω × v_lin, a_ang): the product rule, with ∂a/∂v and ∂v/∂v
                let classical = |da: &Motion, dv: &Motion| {
                    Motion::new(
                        da.linear
                            + dv.angular.cross(&frame_v.linear)
                            + frame_v.angular.cross(&dv.linear),
                        da.angular,
                    )
                };
                let dac_dq = classical(&da_dq, &dv_dq);
                let dac_dv = classical(&da_dv, &dv_dv);
                write_column(&mut self.dv_dq.as_mut(), col, &dv_dq);
                write_column(&mut self.dv_dv.as_mut(), col, &dv_dv);
                write_column(&mut self.da_dq.as_mut(), col, &da_dq);
                write_column(&mut self.da_dv.as_mut(), col, &da_dv);
                write_column(&mut self.da_da.as_mut(), col, &dv_dv);
                write_column(&mut self.dac_dq.as_mut(), col, &dac_dq);
                write_column(&mut self.dac_dv.as_mut(), col, &dac_dv);
            }
            k = parent;
        }
        Ok(())
    }

    /// ∂v/∂q of the last [`frame`](Self::frame) query (6 × nv; Pinocchio's `v_partial_dq`).
    pub fn velocity_dq(&self) -> MatRef<'_, f64> {
        self.dv_dq.as_ref()
    }

    /// ∂v/∂v: the frame's Jacobian in the query's reference frame (6 × nv; `v_partial_dv`).
    pub fn velocity_dv(&self) -> MatRef<'_, f64> {
        self.dv_dv.as_ref()
    }

    /// ∂a/∂q of the spatial acceleration (6 × nv; `a_partial_dq`).
    pub fn acceleration_dq(&self) -> MatRef<'_, f64> {
        self.da_dq.as_ref()
    }

    /// ∂a/∂v of the spatial acceleration (6 × nv; `a_partial_dv`).
    pub fn acceleration_dv(&self) -> MatRef<'_, f64> {
        self.da_dv.as_ref()
    }

    /// ∂a/∂a: the frame's Jacobian again (6 × nv; `a_partial_da`).
    pub fn acceleration_da(&self) -> MatRef<'_, f64> {
        self.da_da.as_ref()
    }

    /// ∂a_c/∂q of the classical acceleration `(a_lin + ω × v_lin, a_ang)` in the query's
    /// reference frame (6 × nv); its ∂/∂a is [`acceleration_da`](Self::acceleration_da).
    pub fn classical_acceleration_dq(&self) -> MatRef<'_, f64> {
        self.dac_dq.as_ref()
    }

    /// ∂a_c/∂v of the classical acceleration (6 × nv).
    pub fn classical_acceleration_dv(&self) -> MatRef<'_, f64> {
        self.dac_dv.as_ref()
    }
}
