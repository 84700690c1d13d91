//! Why a batch call did not run, or which state failed. Every variant names the argument (or
//! the state's row) at fault; building one allocates, a call that succeeds never does.

use rbd_core::DynamicsError;
use rbd_jacobian::JacobianError;

/// A batch call's arguments do not fit the model, or a state could not be evaluated.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BatchError {
    /// The first row-major argument's length is not a whole number of rows.
    #[error(
        "{argument}: expected B rows of {width} values (row-major (B, {width})), found {found} values, not a multiple of {width}"
    )]
    Rows {
        /// Which argument (`q`, `v`, `a`, `tau`, `out`, …).
        argument: &'static str,
        /// Values per state.
        width: usize,
        /// Values found.
        found: usize,
    },
    /// An argument's length does not match the batch size the first argument gave.
    #[error(
        "{argument}: expected {expected} values ({states} states of {width}, row-major), found {found}"
    )]
    Length {
        /// Which argument.
        argument: &'static str,
        /// States in the batch.
        states: usize,
        /// Values per state.
        width: usize,
        /// `states × width`.
        expected: usize,
        /// Values found.
        found: usize,
    },
    /// The [`crate::BatchData`] was created for another model.
    #[error(
        "data: these buffers were created for a model with {found} DOF, not for model '{model}' ({expected} DOF); create them with BatchData::new(&model)"
    )]
    DataMismatch {
        /// The model given.
        model: String,
        /// Its nv.
        expected: usize,
        /// nv of the buffers.
        found: usize,
    },
    /// A thread count of 0.
    #[error("threads: must be at least 1")]
    Threads,
    /// A SIMD level this CPU does not run ([`crate::BatchData::set_simd`]).
    #[error(
        "simd: this CPU does not run level '{level}' (available: {})",
        crate::SimdLevel::ALL.iter().filter(|l| l.is_available()).map(|l| l.name()).collect::<Vec<_>>().join(", ")
    )]
    Simd {
        /// The level asked for.
        level: &'static str,
    },
    /// A frame the model does not have (checked before any state is evaluated).
    #[error("frame: {0}")]
    Frame(#[source] JacobianError),
    /// Forward dynamics is undefined at one state (ABA: a joint whose bodies have no inertia
    /// along its motion). States before it in its worker's chunk are written.
    #[error("state {state}: {source}")]
    Dynamics {
        /// Row of the state in the batch (the first failing one).
        state: usize,
        /// The engine's error, naming the joint.
        #[source]
        source: DynamicsError,
    },
    /// A Jacobian function refused one state.
    #[error("state {state}: {source}")]
    Jacobian {
        /// Row of the state in the batch.
        state: usize,
        /// The Jacobian function's error.
        #[source]
        source: JacobianError,
    },
}

/// Why one state failed, before the driver adds its row.
#[derive(Debug)]
pub(crate) enum StateFailure {
    Dynamics(DynamicsError),
    Jacobian(JacobianError),
}

impl StateFailure {
    pub(crate) fn at(self, state: usize) -> BatchError {
        match self {
            StateFailure::Dynamics(source) => BatchError::Dynamics { state, source },
            StateFailure::Jacobian(source) => BatchError::Jacobian { state, source },
        }
    }
}

impl From<DynamicsError> for StateFailure {
    fn from(e: DynamicsError) -> Self {
        StateFailure::Dynamics(e)
    }
}

impl From<JacobianError> for StateFailure {
    fn from(e: JacobianError) -> Self {
        StateFailure::Jacobian(e)
    }
}
