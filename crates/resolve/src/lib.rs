//! Redundancy resolution (work in progress).
