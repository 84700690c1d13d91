//! The robot's joint-space inertia as an [`InertiaOperator`] of the resolution crate, on the
//! articulated-body factorisation of rbd-core: `M⁻¹x` and `Mx` in O(n) each, M never formed;
//! with a [`ShiftedSolver`], also the inverse of the damped squared-torque weight
//! `(1 − β)I + βMᵀM = β(M² + μ²I)`, `μ² = (1 − β)/β`, in O(n).
//!
//! rbd-resolve knows nothing of robot models and rbd-core nothing of redundancy resolution; this
//! adapter, where both are known, joins them.

use rbd_core::{ArticulatedSolver, Model, ShiftedSolver};
use rbd_resolve::{InertiaOperator, ResolveError};

/// What `x ← W⁻¹x` does for the β of the last `factor_damped_weight`.
#[derive(Clone, Copy, Debug)]
enum Weight {
    /// Not factored.
    None,
    /// β = 0: W = I.
    Identity,
    /// β = 1: W = M², two solves.
    Squared,
    /// 0 < β < 1: `(1/β)(M² + μ²I)⁻¹` by the shifted solver.
    Shifted { beta: f64 },
}

/// A model and its [`ArticulatedSolver`] factored at the current configuration, viewed as the
/// operator M(q). Build it for one resolve step: `ArticulatedInertia::new(&model, &mut solver)`
/// after `solver.factor(&model, &mut data, q)`.
pub struct ArticulatedInertia<'a> {
    model: &'a Model,
    solver: &'a mut ArticulatedSolver,
    shifted: Option<&'a mut ShiftedSolver>,
    weight: Weight,
}

impl<'a> ArticulatedInertia<'a> {
    /// The operator of `solver`, which must have been built for `model` and factored
    /// ([`ArticulatedSolver::factor`]); solves and products panic otherwise. Without a
    /// [`ShiftedSolver`] it refuses the damped-torque weight for 0 < β < 1
    /// ([`ResolveError::NeedsInertiaMatrix`]); see [`with_weight`](Self::with_weight).
    pub fn new(model: &'a Model, solver: &'a mut ArticulatedSolver) -> Self {
        Self {
            model,
            solver,
            shifted: None,
            weight: Weight::None,
        }
    }

    /// As [`new`](Self::new), with `shifted` (built for `model`) for the damped-torque weight.
    pub fn with_weight(
        model: &'a Model,
        solver: &'a mut ArticulatedSolver,
        shifted: &'a mut ShiftedSolver,
    ) -> Self {
        Self {
            model,
            solver,
            shifted: Some(shifted),
            weight: Weight::None,
        }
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

    fn factor_damped_weight(&mut self, beta: f64) -> Result<(), ResolveError> {
        self.weight = if beta == 0.0 {
            Weight::Identity
        } else if beta == 1.0 {
            Weight::Squared
        } else {
            let Some(shifted) = self.shifted.as_deref_mut() else {
                return Err(ResolveError::NeedsInertiaMatrix {
                    strategy: "damped-torque",
                });
            };
            shifted.factor(self.model, self.solver, ((1.0 - beta) / beta).sqrt());
            Weight::Shifted { beta }
        };
        Ok(())
    }

    fn solve_damped_weight_in_place(&mut self, x: &mut [f64]) {
        match self.weight {
            Weight::None => panic!("ArticulatedInertia: factor_damped_weight first"),
            Weight::Identity => {}
            Weight::Squared => {
                self.solver.solve_in_place(self.model, x);
                self.solver.solve_in_place(self.model, x);
            }
            Weight::Shifted { beta } => {
                let shifted = self.shifted.as_deref_mut().expect("set with the weight");
                shifted.solve_squared_in_place(self.model, x);
                x.iter_mut().for_each(|v| *v /= beta);
            }
        }
    }
}
