//! Secondary objectives in the null space of J (Liégeois' gradient projection at the
//! acceleration level): a joint acceleration φ (n, rad/s²) chosen for something other than
//! the task — usually `φ = Σ kᵢ ∇Hᵢ − k_d q̇` from [`crate::objectives`] — is added to the
//! strategy's θ̈ through the null-space projector:
//!
//! ```text
//! θ̈ ← θ̈ + s (I − J⁺J) φ,        s ∈ [0, 1] from the strategy (secondary_scale)
//! ```
//!
//! `J(I − J⁺J) = 0`, so `Jθ̈ = r` is kept exactly (to round-off): the task does not see φ.
//! The projector is the one of the strategy's own SVD of J (`x − V(Vᵀx)`, V the right singular
//! vectors at the rank found), O(mn) and never formed: the dense and the operator resolvers
//! share it, and on the operator path it needs nothing of M.
//!
//! Which strategies take φ and how ([`secondary_scale`], measured in `docs/methods.md`):
//! every strategy adds it on top of its own θ̈ (s = 1), but the stability-switching family
//! (`stability-switching`, `hysteresis-switching`, `blended-switching`), which adds it where
//! Eq. 20 leaves the null space free: `s = 1 − w`, w the weight of the homogeneous term
//! θ̈_h. When the term is on, the null space goes to the torque and the index of Eq. 16
//! is the one the switch was decided on.

use crate::error::{ResolveError, check_vector};
use crate::operator_resolver::OperatorResolver;
use crate::pinv::Pinv;
use crate::resolver::Resolver;
use crate::strategy::Strategy;

/// The factor s on the projected secondary acceleration `(I − J⁺J)φ` for `strategy` when its
/// homogeneous term carried the weight `homogeneous_weight` (0…1, as
/// [`Resolver::homogeneous_weight`] reports it): `1 − w` for the stability-switching family,
/// 1 for every other strategy (see the module docs and `docs/methods.md`).
pub fn secondary_scale(strategy: Strategy, homogeneous_weight: f64) -> f64 {
    match strategy {
        Strategy::StabilitySwitching
        | Strategy::HysteresisSwitching { .. }
        | Strategy::BlendedSwitching { .. } => (1.0 - homogeneous_weight).clamp(0.0, 1.0),
        Strategy::MinimumNorm
        | Strategy::HollerbachSuh
        | Strategy::InertiaWeighted
        | Strategy::NormSwitching { .. }
        | Strategy::DampedTorque { .. }
        | Strategy::DampedNullSpace { .. }
        | Strategy::UnweightedNullSpace => 1.0,
    }
}

/// `phi ← (I − J⁺J) phi`, then `qdd ← qdd + scale · phi`, with the J factored in `jpinv`.
fn add_projected(jpinv: &mut Pinv, qdd: &mut [f64], phi: &mut [f64], scale: f64) {
    jpinv.project_null_in_place(phi);
    for (q, p) in qdd.iter_mut().zip(phi.iter()) {
        *q += scale * p;
    }
}

impl Resolver {
    /// Adds the secondary acceleration `phi` (n, rad/s²) to the θ̈ of the last
    /// [`resolve`](Self::resolve) through the null space of that call's J:
    /// `θ̈ ← θ̈ + s(I − J⁺J)φ`, s = [`secondary_scale`]`(strategy, homogeneous_weight)`.
    /// `phi` is overwritten with `(I − J⁺J)φ`; returns the new θ̈, which
    /// [`torque`](Self::torque) then uses. The [`crate::Diagnostics`] of the call stay those of
    /// the strategy's own θ̈. Allocates nothing.
    pub fn add_null_space_acceleration(
        &mut self,
        strategy: Strategy,
        phi: &mut [f64],
    ) -> Result<&[f64], ResolveError> {
        check_vector("secondary acceleration", phi, self.dof())?;
        let scale = secondary_scale(strategy, self.homogeneous_weight());
        let (jpinv, qdd) = self.null_space_parts();
        add_projected(jpinv, qdd, phi, scale);
        Ok(self.acceleration())
    }
}

impl OperatorResolver {
    /// As [`Resolver::add_null_space_acceleration`], for the θ̈ of the last
    /// [`resolve`](Self::resolve): the projector comes from the same SVD of J and needs no
    /// product with M. Allocates nothing.
    pub fn add_null_space_acceleration(
        &mut self,
        strategy: Strategy,
        phi: &mut [f64],
    ) -> Result<&[f64], ResolveError> {
        check_vector("secondary acceleration", phi, self.dof())?;
        let scale = secondary_scale(strategy, self.homogeneous_weight());
        let (jpinv, qdd) = self.null_space_parts();
        add_projected(jpinv, qdd, phi, scale);
        Ok(self.acceleration())
    }
}
