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
