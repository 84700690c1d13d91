//! What can go wrong when a scenario is set up or a run is written.

use rbd_jacobian::JacobianError;

/// A scenario that cannot be set up, or a run whose output could not be written.
#[derive(Debug, thiserror::Error)]
pub enum SimError {
    /// The robot did not load.
    #[error(transparent)]
    Urdf(#[from] rbd_core::UrdfError),
    /// The scenario does not fit the robot (sizes, frame, limits).
    #[error("{file}: {message}")]
    Setup {
        /// Scenario (or URDF) file.
        file: String,
        /// What does not fit, naming the key.
        message: String,
    },
    /// The scenario's secondary objectives do not fit the robot or the task.
    #[error("{file}: {source}")]
    Secondary {
        /// Scenario file.
        file: String,
        /// What does not fit, naming the `secondary` key.
        source: rbd_control::SecondaryError,
    },
    /// The task could not be evaluated.
    #[error(transparent)]
    Task(#[from] JacobianError),
    /// Writing the CSV stream failed (the caller knows the file's name).
    #[error("cannot write the CSV: {0}")]
    Csv(#[from] csv::Error),
    /// Flushing the CSV stream failed.
    #[error("cannot write the CSV: {0}")]
    Io(#[from] std::io::Error),
    /// A sink of one's own failed ([`crate::recorder::Sink`]).
    #[error("cannot record the step: {0}")]
    Sink(Box<dyn std::error::Error + Send + Sync>),
}
