//! Errors of the Jacobian, task, minor and aspect functions. Every variant says what was
//! expected and what was found, naming the frame, matrix or vector at fault.
//!
//! Building an error allocates (names are `String`s); the success paths never do.

use crate::task_row::TaskRow;

/// Something handed to this crate that does not fit the model or the operation.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum JacobianError {
    /// A frame name that the model does not know.
    #[error("no frame called '{0}' in the model (every URDF link is a frame)")]
    UnknownFrame(String),
    /// A frame index past the end of `model.frames()`.
    #[error("frame index {index} out of range: the model has {count} frames")]
    FrameIndex {
        /// Index given.
        index: usize,
        /// `model.frames().len()`.
        count: usize,
    },
    /// A `Data` built for another model (see `rbd_core::Data::fits`).
    #[error("this Data was not built for model '{model}': create it with Data::new(&model)")]
    DataMismatch {
        /// Name of the model given.
        model: String,
    },
    /// An output or input matrix of the wrong size.
    #[error(
        "{what}: expected a {expected_rows}×{expected_cols} matrix, found {found_rows}×{found_cols}"
    )]
    Shape {
        /// Which matrix (`jacobian`, `jacobian derivative`, `minor`, …).
        what: &'static str,
        /// Rows required.
        expected_rows: usize,
        /// Columns required.
        expected_cols: usize,
        /// Rows found.
        found_rows: usize,
        /// Columns found.
        found_cols: usize,
    },
    /// A slice of the wrong length.
    #[error("{what}: expected {expected} values, found {found}")]
    Length {
        /// Which slice.
        what: &'static str,
        /// Length required.
        expected: usize,
        /// Length found.
        found: usize,
    },
    /// A NaN or infinite number where a finite one is required.
    #[error("{what}: value {value} is not finite")]
    NonFinite {
        /// Which input.
        what: &'static str,
        /// The value found.
        value: f64,
    },
    /// A task that selects no row.
    #[error("frame '{frame}': a task needs at least one of the six rows")]
    EmptyTask {
        /// Frame of the task.
        frame: String,
    },
    /// A task that selects the same row twice.
    #[error("frame '{frame}': task row {row:?} selected twice")]
    DuplicateTaskRow {
        /// Frame of the task.
        frame: String,
        /// The repeated row.
        row: TaskRow,
    },
    /// [`crate::Task::position`] on a task with an orientation row: an orientation has no
    /// coordinates to subtract; use [`crate::Task::pose_error`] instead.
    #[error(
        "frame '{frame}': task row {row:?} is an orientation row, which has no position coordinate; use pose_error"
    )]
    OrientationHasNoPosition {
        /// Frame of the task.
        frame: String,
        /// The first orientation row of the task.
        row: TaskRow,
    },
    /// [`crate::Task::pose_error`] on one or two orientation rows about axes the frame can
    /// also leave: such a row has no position-level error whose rate is the row's ω component.
    #[error(
        "frame '{frame}': orientation rows {rows:?} control the orientation only partly, and the frame can also turn about other axes, so no orientation error exists whose rate is the controlled ω (a component of log(R_target Rᵀ) would drift instead of converging); use all three orientation rows (rx, ry, rz) or none, or a single row about the axis all joints moving the frame share (a planar arm's rz)"
    )]
    PartialOrientation {
        /// Frame of the task.
        frame: String,
        /// The task's orientation rows.
        rows: Vec<TaskRow>,
    },
    /// [`crate::Task::with_pointing`] given an orientation row.
    #[error(
        "frame '{frame}': task row {row:?} is an orientation row; a pointing task takes position rows (x, y, z) only, since orientation rows would control the same rotation as the pointing rows"
    )]
    PointingWithOrientationRows {
        /// Frame of the task.
        frame: String,
        /// The first orientation row given.
        row: TaskRow,
    },
    /// A pointing axis or direction of (near) zero length.
    #[error("frame '{frame}': the {what} has zero length; give a non-zero vector")]
    ZeroPointingVector {
        /// Frame of the task.
        frame: String,
        /// `pointing axis` or `pointing direction`.
        what: &'static str,
    },
    /// Minors or a determinant asked of a matrix with more than [`crate::MAX_MINOR_SIZE`] rows.
    #[error("{rows} rows: minors and determinants are computed for at most {max} rows")]
    TooManyRows {
        /// Rows found.
        rows: usize,
        /// [`crate::MAX_MINOR_SIZE`].
        max: usize,
    },
    /// Full-row-rank minors asked of an m×n matrix with m = 0 or m > n.
    #[error("full-row-rank minors need 1 ≤ m ≤ n, found an {rows}×{cols} matrix")]
    NotWide {
        /// m.
        rows: usize,
        /// n.
        cols: usize,
    },
    /// More minors than the crate agrees to enumerate (C(n, m) too large).
    #[error("C({cols}, {rows}) minors exceed the limit of {limit}")]
    TooManyMinors {
        /// m.
        rows: usize,
        /// n.
        cols: usize,
        /// [`crate::MAX_MINOR_COUNT`].
        limit: usize,
    },
    /// Cyclic minor ordering asked for a matrix that is not m × (m + 1).
    #[error(
        "cyclic minor ordering needs n = m + 1 columns (one redundant joint), found {rows}×{cols}"
    )]
    CyclicNeedsOneRedundantColumn {
        /// m.
        rows: usize,
        /// n.
        cols: usize,
    },
    /// An aspect tracker fed a time earlier than the previous sample's.
    #[error("aspect tracker: time {time} s is before the previous sample at {previous} s")]
    TimeWentBack {
        /// Time given, s.
        time: f64,
        /// Time of the previous sample, s.
        previous: f64,
    },
}
