//! Secondary objectives in the null space of J (Liégeois' gradient projection at the
//! acceleration level): a joint acceleration φ (n, rad/s²) chosen for something other than
//! the task — usually `φ = Σ kᵢ ∇Hᵢ − k_d q̇` from [`crate::objectives`] — is added to the
//! strategy's θ̈ through the null-space projector:
//!
//! ```text
//! θ̈ ← θ̈ + (I − J⁺J) φ
//! ```
//!
//! `J(I − J⁺J) = 0`, so `Jθ̈ = r` is kept exactly (to round-off): the task does not see φ.
//! The projector is the one of the strategy's own SVD of J (`x − V(Vᵀx)`, V the right singular
//! vectors at the rank found), O(mn) and never formed: the dense and the operator resolvers
//! share it, and on the operator path it needs nothing of M.
//!
//! Every strategy takes φ the same way, on top of its own θ̈: the damping part `−k_d θ̇_h`
//! only takes energy out of the self-motion, and applying φ only where Eq. 20 switches the
//! homogeneous term off (s = 1 − w) was measured no better — the same peaks and limit counts,
//! and up to twice the torque variation, since φ then switches with the term
//! (`docs/methods.md`, "Secondary objectives").

use crate::error::{ResolveError, check_vector};
use crate::resolution::Resolution;

impl<P> Resolution<P> {
    /// Adds the secondary acceleration `phi` (n, rad/s²) to the θ̈ of the last `resolve`
    /// through the null space of that call's J: `θ̈ ← θ̈ + (I − J⁺J)φ`, whatever the strategy
    /// and the path (the projector comes from the same SVD of J and needs no product with M).
    /// `phi` is overwritten with `(I − J⁺J)φ`; returns the new θ̈, which `torque` then uses.
    /// The [`crate::Diagnostics`] of the call stay those of the strategy's own θ̈. Allocates
    /// nothing.
    pub fn add_null_space_acceleration(&mut self, phi: &mut [f64]) -> Result<&[f64], ResolveError> {
        check_vector("secondary acceleration", phi, self.dof())?;
        let work = &mut self.work;
        work.jpinv.project_null_in_place(phi);
        for (q, p) in work.qdd.iter_mut().zip(phi.iter()) {
            *q += p;
        }
        Ok(&work.qdd)
    }
}
