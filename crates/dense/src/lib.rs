//! # rbd-dense
//!
//! The small dense kernels the workspace writes by hand, in one place: joint-space matrices
//! are n×n with n the number of joints (7 for an arm, 25–40 for a humanoid), task matrices
//! m×n with m ≤ 6, and at those sizes these loops beat faer's general routines (measured:
//! `docs/performance.md`, "Dense kernels"; reproduce with
//! `cargo run --release -p rbd-dense --example kernels`). Larger or less regular problems — the
//! SVD of the pseudoinverses beyond 12 columns, anything blocked — go to faer.
//!
//! - [`cholesky`]: `M = L Lᵀ` in place, `L Lᵀ x = b`, and the two triangular solves;
//! - [`qr`]: Householder QR of a tall matrix and the minimum-norm solve `Aᵀ⁺ b` it gives;
//! - [`determinant`]: LU determinants of m×m blocks (m ≤ [`determinant::MAX_SIZE`]) on the
//!   stack;
//! - [`products`]: dot products, norms, `y = A x + b`, the lower triangle of `AᵀA`;
//! - [`qp`]: a dense convex quadratic program with equalities and inequalities, by the dual
//!   active-set method of Goldfarb and Idnani.
//!
//! Every function works in caller-owned storage and allocates nothing. The crate depends on
//! faer alone, so `rbd-resolve` uses it without pulling in the URDF reader.

#![warn(missing_docs)]

pub mod cholesky;
pub mod determinant;
pub mod products;
pub mod qp;
pub mod qr;

pub use cholesky::NotPositiveDefinite;
