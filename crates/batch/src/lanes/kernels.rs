//! The batch functions that have a lane form, as [`Kernel`]s: the scalar call for one state
//! and the lane recursion for N, on the same rows.

use rbd_core::Model;

use super::{Kernel, LaneData, gather, scatter};
use crate::Workspace;
use crate::error::StateFailure;

/// RNEA τ(q, v, a), or with `VEL` / `ACC` false the nonlinear effects (a = 0) or the gravity
/// torques (v = a = 0); the inputs are q, then v and a when present.
pub(crate) struct NewtonEuler<'m, const VEL: bool, const ACC: bool> {
    pub(crate) model: &'m Model,
}

macro_rules! newton_euler_kernel {
    ($vel:literal, $acc:literal, $k:literal, $scalar:expr) => {
        impl Kernel<$k, 1> for NewtonEuler<'_, $vel, $acc> {
            fn widths(&self) -> ([usize; $k], [usize; 1]) {
                let (nq, nv) = (self.model.nq(), self.model.nv());
                (std::array::from_fn(|k| if k == 0 { nq } else { nv }), [nv])
            }

            fn state(
                &self,
                worker: &mut Workspace,
                x: [&[f64]; $k],
                [out]: [&mut [f64]; 1],
            ) -> Result<(), StateFailure> {
                let call: for<'d> fn(&Model, &'d mut rbd_core::Data, [&[f64]; $k]) -> &'d [f64] =
                    $scalar;
                out.copy_from_slice(call(self.model, &mut worker.data, x));
                Ok(())
            }

            #[inline(always)]
            fn lanes<const N: usize>(
                &self,
                lanes: &mut LaneData<N>,
                x: [&[f64]; $k],
                [out]: [&mut [f64]; 1],
            ) -> Result<(), ()> {
                let (nq, nv) = (self.model.nq(), self.model.nv());
                gather(x[0], nq, &mut lanes.q);
                if $vel {
                    gather(x[$k.min(2) - 1], nv, &mut lanes.v);
                }
                if $acc {
                    gather(x[$k - 1], nv, &mut lanes.a);
                }
                super::rnea::rnea::<N, $vel, $acc>(self.model, lanes);
                scatter(&lanes.tau, nv, out);
                Ok(())
            }
        }
    };
}

newton_euler_kernel!(true, true, 3, |m, d, [q, v, a]| rbd_core::rnea(
    m, d, q, v, a
));
newton_euler_kernel!(true, false, 2, |m, d, [q, v]| rbd_core::nonlinear_effects(
    m, d, q, v
));
newton_euler_kernel!(false, false, 1, |m, d, [q]| rbd_core::gravity_torque(
    m, d, q
));

/// ABA q̈(q, v, τ).
pub(crate) struct ArticulatedBody<'m> {
    pub(crate) model: &'m Model,
    /// `Data::aba_singular_pivot` of the model: a pivot at or below it fails.
    pub(crate) singular: f64,
}

impl Kernel<3, 1> for ArticulatedBody<'_> {
    fn widths(&self) -> ([usize; 3], [usize; 1]) {
        let (nq, nv) = (self.model.nq(), self.model.nv());
        ([nq, nv, nv], [nv])
    }

    fn state(
        &self,
        worker: &mut Workspace,
        [q, v, tau]: [&[f64]; 3],
        [out]: [&mut [f64]; 1],
    ) -> Result<(), StateFailure> {
        out.copy_from_slice(rbd_core::aba(self.model, &mut worker.data, q, v, tau)?);
        Ok(())
    }

    #[inline(always)]
    fn lanes<const N: usize>(
        &self,
        lanes: &mut LaneData<N>,
        [q, v, tau]: [&[f64]; 3],
        [out]: [&mut [f64]; 1],
    ) -> Result<(), ()> {
        let (nq, nv) = (self.model.nq(), self.model.nv());
        gather(q, nq, &mut lanes.q);
        gather(v, nv, &mut lanes.v);
        gather(tau, nv, &mut lanes.tau);
        super::aba::aba(self.model, lanes, self.singular)?;
        scatter(&lanes.ddq, nv, out);
        Ok(())
    }
}

/// CRBA M(q), full and row-major (the scalar M is exactly symmetric: its columns are its rows).
pub(crate) struct CompositeRigidBody<'m> {
    pub(crate) model: &'m Model,
}

impl Kernel<1, 1> for CompositeRigidBody<'_> {
    fn widths(&self) -> ([usize; 1], [usize; 1]) {
        let nv = self.model.nv();
        ([self.model.nq()], [nv * nv])
    }

    fn state(
        &self,
        worker: &mut Workspace,
        [q]: [&[f64]; 1],
        [out]: [&mut [f64]; 1],
    ) -> Result<(), StateFailure> {
        let nv = self.model.nv();
        let mass = rbd_core::crba(self.model, &mut worker.data, q);
        for (c, row) in out.chunks_exact_mut(nv).enumerate() {
            row.copy_from_slice(mass.col_as_slice(c));
        }
        Ok(())
    }

    #[inline(always)]
    fn lanes<const N: usize>(
        &self,
        lanes: &mut LaneData<N>,
        [q]: [&[f64]; 1],
        [out]: [&mut [f64]; 1],
    ) -> Result<(), ()> {
        let (nq, nv) = (self.model.nq(), self.model.nv());
        gather(q, nq, &mut lanes.q);
        super::crba::crba(self.model, lanes);
        scatter(&lanes.mass, nv * nv, out);
        Ok(())
    }
}

/// The world placement of a frame (index into `Model::frames`, checked by the caller): its
/// origin (3) and its rotation (3 × 3, row-major).
pub(crate) struct FramePlacement<'m> {
    pub(crate) model: &'m Model,
    pub(crate) frame: usize,
}

impl Kernel<1, 2> for FramePlacement<'_> {
    fn widths(&self) -> ([usize; 1], [usize; 2]) {
        ([self.model.nq()], [3, 9])
    }

    fn state(
        &self,
        worker: &mut Workspace,
        [q]: [&[f64]; 1],
        [translation, rotation]: [&mut [f64]; 2],
    ) -> Result<(), StateFailure> {
        rbd_core::forward_kinematics(self.model, &mut worker.data, q);
        let pose = rbd_core::frame_placement(self.model, &worker.data, self.frame);
        translation.copy_from_slice(pose.translation.as_slice());
        for (r, row) in rotation.chunks_exact_mut(3).enumerate() {
            for (c, x) in row.iter_mut().enumerate() {
                *x = pose.rotation[(r, c)];
            }
        }
        Ok(())
    }

    #[inline(always)]
    fn lanes<const N: usize>(
        &self,
        lanes: &mut LaneData<N>,
        [q]: [&[f64]; 1],
        [translation, rotation]: [&mut [f64]; 2],
    ) -> Result<(), ()> {
        gather(q, self.model.nq(), &mut lanes.q);
        super::kinematics::forward_kinematics(self.model, lanes);
        let pose = super::kinematics::frame_placement(self.model, lanes, self.frame);
        let t = &pose.translation;
        scatter(&[t.x, t.y, t.z], 3, translation);
        let r = &pose.rotation.m;
        let rows = [
            r[0][0], r[0][1], r[0][2], r[1][0], r[1][1], r[1][2], r[2][0], r[2][1], r[2][2],
        ];
        scatter(&rows, 9, rotation);
        Ok(())
    }
}

/// The Jacobian of a frame (checked by the caller) in a reference frame: 6 × nv, row-major.
pub(crate) struct FrameJacobian<'m> {
    pub(crate) model: &'m Model,
    pub(crate) frame: usize,
    pub(crate) reference: rbd_jacobian::ReferenceFrame,
}

impl Kernel<1, 1> for FrameJacobian<'_> {
    fn widths(&self) -> ([usize; 1], [usize; 1]) {
        ([self.model.nq()], [6 * self.model.nv()])
    }

    fn state(
        &self,
        worker: &mut Workspace,
        [q]: [&[f64]; 1],
        [out]: [&mut [f64]; 1],
    ) -> Result<(), StateFailure> {
        rbd_core::forward_kinematics(self.model, &mut worker.data, q);
        let j = faer::MatMut::from_row_major_slice_mut(out, 6, self.model.nv());
        Ok(rbd_jacobian::frame_jacobian(
            self.model,
            &worker.data,
            self.frame,
            self.reference,
            j,
        )?)
    }

    #[inline(always)]
    fn lanes<const N: usize>(
        &self,
        lanes: &mut LaneData<N>,
        [q]: [&[f64]; 1],
        [out]: [&mut [f64]; 1],
    ) -> Result<(), ()> {
        gather(q, self.model.nq(), &mut lanes.q);
        super::kinematics::forward_kinematics(self.model, lanes);
        super::kinematics::frame_jacobian(self.model, lanes, self.frame, self.reference);
        scatter(&lanes.jacobian, 6 * self.model.nv(), out);
        Ok(())
    }
}
