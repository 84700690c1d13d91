//! Acceleration-level redundancy resolution for redundant arms (Chung, Chung & Youm, "Dynamic
//! control of redundant manipulators based on stability condition", and the methods it
//! compares), on faer SVD pseudoinverses. Pure linear algebra: M, N, J, J̇q̇, ẍ_cmd and q̇ in,
//! θ̈ and diagnostics out; no URDF, no time.
//!
//! Notation (n joints, m task rows, m < n for a redundant arm): M n×n SPD inertia, N = Cq̇ + g
//! (n), J m×n, `r = ẍ_cmd − J̇q̇` (m), `P = I − J⁺J` (n×n, projector onto null J),
//! `τ̃ = M J⁺ r + N` (Eq. 4), `J_W⁺ = W⁻¹Jᵀ(JW⁻¹Jᵀ)⁻¹`.
//!
//! | [`Strategy`] | name | equation | θ̈ |
//! |---|---|---|---|
//! | `MinimumNorm` | `minimum-norm` | 18 | `J⁺ r` |
//! | `HollerbachSuh` | `hollerbach-suh` | 7 | `J⁺ r − [M P]⁺ τ̃` |
//! | `InertiaWeighted` | `inertia-weighted` | 9–10 | `J_B⁺ r − (I − J_B⁺J) M⁻¹N`, `B = MᵀM` |
//! | `NormSwitching { alpha, fallback }` | `norm-switching` | 11 | Eq. 9 if `‖θ̈₉‖ < α`, else `J_B⁺ r` (or `J⁺ r`) |
//! | `DampedTorque { beta }` | `damped-torque` | 12–14 | `J_W⁺ r − β(I − J_W⁺J) M⁻¹N`, `W = (1−β)I + βMᵀM` |
//! | `DampedNullSpace { gamma }` | `damped-null-space` | 15 | `J⁺ r − γ[M P]⁺ τ̃` |
//! | `UnweightedNullSpace` | `unweighted-null-space` | 17 | `J⁺ r − P M⁻¹N` |
//! | `StabilitySwitching` | `stability-switching` | 16, 19–21 | `θ̈_m + θ̈_h` if `θ̇_h·θ̈_h ≤ 0`, else `θ̈_m` |
//! | `HysteresisSwitching { band, dwell }` | `hysteresis-switching` | 20 with hysteresis | Eq. 20 with a band on `θ̇_h·θ̈_h/(‖θ̇_h‖‖θ̈_h‖)` and a minimum dwell |
//! | `BlendedSwitching { horizon }` | `blended-switching` | 20, continuous | `θ̈_m + w θ̈_h`, `w = clamp(−θ̇_h·θ̈_h/(horizon‖θ̈_h‖²), 0, 1)` |
//!
//! with `θ̈_m = J⁺ r`, `θ̈_h = −P M⁻¹N`, `θ̇_h = P q̇`. The torque is `τ = Mθ̈ + N` (Eq. 3,
//! [`torque_into`]). See `docs/methods.md` (workspace root) for what each optimises, when it goes unstable, and the
//! paper's ambiguities.
//!
//! Usage: size a [`Resolver`] once for (m, n), then call [`Resolver::resolve`] every step; it
//! allocates nothing. [`OperatorResolver`] resolves the same instant from an [`InertiaOperator`]
//! (`M⁻¹x`, `Mx`) instead of M — O(n) per step with an articulated-body operator. Both are one
//! [`Resolution`]: the strategies are written once over an [`InertiaOperator`] (the dense path's
//! is [`DenseInertia`], M's Cholesky factor), and each path supplies its own forms of
//! `[M(I − J⁺J)]⁺` and of damped torque's `J_W⁺`. [`Pinv`] (SVD pseudoinverse with a relative rank tolerance, default
//! [`DEFAULT_RELATIVE_TOLERANCE`] = 1e-12, and optional damped least squares) and
//! [`WeightedPinv`] are usable on their own.
//!
//! Secondary objectives: after a resolve, `add_null_space_acceleration` adds a joint
//! acceleration φ through the null space of J (`θ̈ ← θ̈ + (I − J⁺J)φ`, [`null_space`]), with
//! the joint-limit and posture costs of [`objectives`] to build φ from.

#![warn(missing_docs)]

mod error;
pub mod jacobi;
pub mod null_space;
pub mod objectives;
mod operator;
mod operator_resolver;
pub mod pinv;
mod resolution;
mod resolver;
mod strategy;
pub mod switching;
pub mod weighted;

pub use error::{ParameterError, ResolveError};
pub use operator::{DenseInertia, InertiaOperator};
pub use operator_resolver::{OperatorPath, OperatorResolver};
pub use pinv::{DEFAULT_RELATIVE_TOLERANCE, Pinv, PinvSettings};
pub use resolution::{Diagnostics, OperatorInputs, Resolution};
pub use resolver::{DensePath, Inputs, Resolver, torque_into};
pub use strategy::{NormFallback, Strategy};
pub use weighted::{Weight, WeightedPinv};
