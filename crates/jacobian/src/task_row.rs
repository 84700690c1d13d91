//! The six rows a task can select, `[vx, vy, vz, ωx, ωy, ωz]` of a
//! [`ReferenceFrame::LocalWorldAligned`](crate::ReferenceFrame::LocalWorldAligned) twist: a
//! small type that the task, its errors and its users share.

/// One row of a 6D local-world-aligned quantity: the linear rows are the frame origin's
/// x, y, z (m, m/s, m/s²), the angular rows the rotation about the world x, y, z axes (rad/s,
/// rad/s²).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum TaskRow {
    /// Frame origin along world x.
    LinearX,
    /// Frame origin along world y.
    LinearY,
    /// Frame origin along world z.
    LinearZ,
    /// Rotation about world x.
    AngularX,
    /// Rotation about world y.
    AngularY,
    /// Rotation about world z.
    AngularZ,
}

impl TaskRow {
    /// The six rows in `[linear; angular]` order.
    pub const ALL: [TaskRow; 6] = [
        TaskRow::LinearX,
        TaskRow::LinearY,
        TaskRow::LinearZ,
        TaskRow::AngularX,
        TaskRow::AngularY,
        TaskRow::AngularZ,
    ];

    /// Row index 0…5 in a `[linear; angular]` 6-vector or 6×n Jacobian.
    pub const fn index(self) -> usize {
        self as usize
    }

    /// Whether this is one of the three angular rows.
    pub const fn is_angular(self) -> bool {
        self.index() >= 3
    }
}
