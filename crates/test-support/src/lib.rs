//! # rbd-test-support
//!
//! What the workspace's tests share, in one place (a `publish = false` crate used only as a
//! dev-dependency):
//!
//! - [`fixtures`]: the Pinocchio 4.1 reference files under `tests/fixtures/` read with serde,
//!   the models they were computed on, and the paths of the shipped robots;
//! - [`random_robot`]: one random-URDF generator (chains and trees of revolute, continuous,
//!   prismatic and fixed joints), drawn either by proptest or from a seed;
//! - [`Rng`]: one seeded SplitMix64 for tests that draw their own data;
//! - [`compare`]: maximum-norm comparisons of slices and faer matrices.
//!
//! The counting allocator that proves the zero-allocation contract is not here: `rbd-sim
//! bench` reports allocations at run time, so it lives in `rbd_sim::alloc_count`, and the
//! allocation tests sit in the workspace's root `tests/` (docs/testing.md says why).

pub mod compare;
pub mod fixtures;
pub mod random_robot;
mod rng;

pub use rng::Rng;
