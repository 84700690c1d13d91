//! The robot's joint-space inertia as an [`InertiaOperator`] of the resolution crate, on the
//! articulated-body factorisation of rbd-core: `M⁻¹x` and `Mx` in O(n) each, M never formed.
//!
//! rbd-resolve knows nothing of robot models and rbd-core nothing of redundancy resolution; this
//! adapter, where both are known, joins them.

use rbd_core::{ArticulatedSolver, Model};
use rbd_resolve::InertiaOperator;

/// A model and its [`ArticulatedSolver`] factored at the current configuration, viewed as the
/// operator M(q). Build it for one resolve step: `ArticulatedInertia::new(&model, &mut solver)`
/// after `solver.factor(&model, &mut data, q)`.
pub struct ArticulatedInertia<'a> {
    model: &'a Model,
    solver: &'a mut ArticulatedSolver,
}

impl<'a> ArticulatedInertia<'a> {
    /// The operator of `solver`, which must have been built for `model` and factored
    /// ([`ArticulatedSolver::factor`]); solves and products panic otherwise.
    pub fn new(model: &'a Model, solver: &'a mut ArticulatedSolver) -> Self {
        Self { model, solver }
    }
}

impl InertiaOperator for ArticulatedInertia<'_> {
    fn dof(&self) -> usize {
        self.solver.dof()
    }

    fn solve_in_place(&mut self, x: &mut [f64]) {
        self.solver.solve_in_place(self.model, x);
    }

    fn apply(&mut self, x: &[f64], out: &mut [f64]) {
        self.solver.apply(self.model, x, out);
    }
}
