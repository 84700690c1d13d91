//! Frame Jacobians (work in progress).
