//! Helpers shared by the integration tests: the workspace's test support (fixture loading,
//! random robots, comparisons: the `rbd-test-support` crate) and the URDF-reader oracle and
//! dynamics identities these tests add to it.
#![allow(dead_code, unused_imports)]

pub mod identities;
pub mod oracle;
pub mod physics;

pub use rbd_test_support::compare::{assert_close, mat_rows, max_abs_diff, nested};
pub use rbd_test_support::fixtures::{
    REFERENCES, Reference, Sample, fixture_path, json_rows, json_vector, load_reference,
    reference_model, robot_path,
};
pub use rbd_test_support::random_robot;
