//! The joint model: what every algorithm asks of a joint, per joint kind, in one place — the
//! equivalent of Pinocchio's `JointModel::calc` and spatial_v2's `jcalc`.
//!
//! Each body carries one joint, whose kind answers the same short list (RBDA §4.4, Table 4.1):
//!
//! | question | method | revolute / continuous | prismatic | planar | free flyer |
//! |---|---|---|---|---|---|
//! | position and velocity coordinates | [`JointKind::nq`], [`JointKind::nv`] | 1, 1 | 1, 1 | 4, 3 | 7, 6 |
//! | joint pose `parent_M_body(q)` | [`JointKind::pose`] | `X_T Rz(q)` | `X_T Tz(q)` | `X_T (Rz(θ), (x, y, 0))` | `X_T (R(quat), p)` |
//! | motion subspace S (body frame): rows of I₆ | [`JointKind::subspace_rows`], [`JointKind::subspace_column`] | `[5]` | `[2]` | `[0, 1, 5]` | `[0..6]` |
//! | joint velocity `v_J = S q̇` | [`JointKind::motion`] | | | | `v` |
//! | projection `Sᵀ f` | [`JointKind::project`], [`JointKind::project_moved_row`] | `n_z` | `f_z` | `(f_x, f_y, n_z)` | `f` |
//! | `I S` (CRBA, ABA) | [`JointKind::inertia_column`] | | | | `I` |
//! | velocity product `v × v_J` (bias; `c_J = Ṡ q̇ = 0`) | [`JointKind::velocity_product`] | | | | |
//! | S in world coordinates (Jacobians) | [`JointKind::world_subspace_column`] | `(p × z, z)` | `(z, 0)` | `⁰X_i e_rows` | `⁰X_i` |
//! | `q̇ = G(q) v`, `q ⊕ v dt`, `q₁ ⊖ q₀` | [`JointKind::position_rate`], [`JointKind::integrate`], [`JointKind::difference`] | identity | identity | SE(2) exp / log | SE(3) exp / log |
//!
//! The body frame of a joint is its URDF joint frame turned so that the joint axis is local z
//! (see [`crate::Model::joint_placement`]): S is then a selection of rows of the 6×6 identity
//! (`[linear; angular]` order), constant in the body frame (so `c_J = 0`), and every product
//! with it reads or writes single components. The methods are written out per kind for that
//! reason; an algorithm calls them through one `match` per joint (no dynamic dispatch).
//!
//! Joint-space vectors are indexed through [`crate::Model::idx_q`] and
//! [`crate::Model::idx_v`]: the joint of body `i` owns `q[idx_q(i)..idx_q(i) + nq]` and
//! `v[idx_v(i)..idx_v(i) + nv]`. Every slice argument below is that joint's own slice.
//!
//! A joint with several velocity coordinates (a planar joint, a free flyer: Pinocchio's
//! conventions, v the body twist in the body frame) is a *joint block* of size nv: its S is
//! still a constant selection of rows of I₆, so the recursions need nothing but
//! [`subspace_rows`](JointKind::subspace_rows); ABA and the O(n) solvers factor an nv×nv pivot
//! block `Sᵀ Iᴬ S + diag(armature)` ([`crate::joint_block`]), CRBA writes an nv×nv block per
//! pair of joints, FK, RNEA, the Coriolis matrix and the Jacobians loop over each joint's
//! velocity coordinates through the model's index tables. The products with S of every
//! multi-coordinate kind are written once from its rows (the `block` module below), so adding
//! a kind (a spherical joint: nq = 4, nv = 3, rows `[3, 4, 5]`) is its arm in `nq`, `nv`,
//! `subspace_rows`, `subspace_row`, `pose` and the configuration maps (`position_rate`,
//! `integrate`, `difference`, `local_rate`, `neutral`), here and nowhere else
//! (docs/architecture.md, "Adding a joint kind").

use nalgebra::{Matrix3, Matrix6, Quaternion, UnitQuaternion, Vector3};

use crate::spatial::{Force, Inertia, Motion, Pose};

/// Kind of a joint that carries degrees of freedom.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    /// Rotation about the joint axis, with position limits (rad).
    Revolute,
    /// Rotation about the joint axis without position limits (rad).
    Continuous,
    /// Translation along the joint axis (m).
    Prismatic,
    /// Six degrees of freedom (a floating base), Pinocchio's `JointModelFreeFlyer`: q is the
    /// position of the body in its parent (m) then a unit quaternion `x, y, z, w` (nq = 7); v
    /// the linear velocity of the body origin and the angular velocity, both in the body frame
    /// (nv = 6, S = I₆). The root joint of a floating base, or a URDF `floating` joint
    /// anywhere in the tree.
    FreeFlyer,
    /// Motion in the x-y plane of the joint frame, Pinocchio's `JointModelPlanar`: q is the
    /// position `x, y` of the body origin in the joint frame (m) then `cos θ, sin θ` of the
    /// rotation about the joint frame's z axis (nq = 4); v the linear velocity of the body
    /// origin along the body's x and y axes (m/s) and the angular velocity about z (rad/s), in
    /// the body frame (nv = 3, S = rows `[0, 1, 5]` of I₆).
    Planar,
}

impl JointKind {
    /// The URDF `type` attribute of this kind.
    pub fn urdf_name(self) -> &'static str {
        match self {
            JointKind::Revolute => "revolute",
            JointKind::Continuous => "continuous",
            JointKind::Prismatic => "prismatic",
            JointKind::FreeFlyer => "floating",
            JointKind::Planar => "planar",
        }
    }

    /// Whether the joint rotates (revolute, continuous, planar or free flyer: every kind but
    /// prismatic).
    #[inline]
    pub fn is_rotational(self) -> bool {
        !matches!(self, JointKind::Prismatic)
    }

    /// Number of position coordinates (entries of q) of this kind.
    #[inline(always)]
    pub const fn nq(self) -> usize {
        match self {
            JointKind::Revolute | JointKind::Continuous | JointKind::Prismatic => 1,
            JointKind::FreeFlyer => 7,
            JointKind::Planar => 4,
        }
    }

    /// Number of velocity coordinates (entries of v, q̈ and τ; columns of S) of this kind.
    #[inline(always)]
    pub const fn nv(self) -> usize {
        match self {
            JointKind::Revolute | JointKind::Continuous | JointKind::Prismatic => 1,
            JointKind::FreeFlyer => 6,
            JointKind::Planar => 3,
        }
    }

    /// Whether the kind has one position and one velocity coordinate (revolute, continuous,
    /// prismatic): the kinds of the scalar fast path (see [`crate::Model::idx_v_as`]).
    #[inline(always)]
    pub const fn is_unit(self) -> bool {
        matches!(
            self,
            JointKind::Revolute | JointKind::Continuous | JointKind::Prismatic
        )
    }

    /// [`nv`](Self::nv) with the model's shape fixed at compile time: 1 when `MULTI` is false
    /// (every joint of the model has one coordinate, see [`crate::Model::idx_v_as`]).
    #[inline(always)]
    pub const fn nv_as<const MULTI: bool>(self) -> usize {
        if MULTI { self.nv() } else { 1 }
    }

    /// The kind itself, with the multi-coordinate kinds ruled out at compile time when `MULTI`
    /// is false (a model whose joints all have one coordinate, see
    /// [`crate::Model::idx_v_as`]). Matching on the result then compiles to the one-DOF arms
    /// alone: without it every per-kind method keeps its block arms, calls out of line around
    /// which the compiler gives up branchless selects and keeps more values in memory (on the
    /// iiwa, 50 instructions more per RNEA).
    #[inline(always)]
    pub const fn as_shape<const MULTI: bool>(self) -> JointKind {
        match self {
            JointKind::FreeFlyer | JointKind::Planar if !MULTI => {
                debug_assert!(false, "a joint block in a model of one-coordinate joints");
                JointKind::Revolute
            }
            kind => kind,
        }
    }

    /// [`nq`](Self::nq) with the model's shape fixed at compile time (see
    /// [`nv_as`](Self::nv_as)).
    #[inline(always)]
    pub const fn nq_as<const MULTI: bool>(self) -> usize {
        if MULTI { self.nq() } else { 1 }
    }

    /// The rows of a body-frame spatial vector (`[linear; angular]`, 0..6) that S selects:
    /// column `k` of S is the unit vector `e_rows[k]`. Length [`nv`](Self::nv).
    #[inline(always)]
    pub const fn subspace_rows(self) -> &'static [usize] {
        match self {
            JointKind::Revolute | JointKind::Continuous => &[5],
            JointKind::Prismatic => &[2],
            JointKind::FreeFlyer => &[0, 1, 2, 3, 4, 5],
            JointKind::Planar => &[0, 1, 5],
        }
    }

    /// Row `subspace_rows()[k]`, as an immediate the compiler can see is below 6.
    #[inline(always)]
    pub const fn subspace_row(self, k: usize) -> usize {
        match self {
            JointKind::Revolute | JointKind::Continuous => 5,
            JointKind::Prismatic => 2,
            JointKind::FreeFlyer => k,
            JointKind::Planar => {
                if k < 2 {
                    k
                } else {
                    5
                }
            }
        }
    }

    /// The joint's position coordinates in order, for messages: `q` for the one-coordinate
    /// kinds, `x, y, z, quaternion qx, qy, qz, qw` for a free flyer, `x, y, cos θ, sin θ` for a planar joint.
    pub fn q_layout(self) -> &'static str {
        match self {
            JointKind::Revolute | JointKind::Continuous | JointKind::Prismatic => "q",
            JointKind::FreeFlyer => "x, y, z, quaternion qx, qy, qz, qw",
            JointKind::Planar => "x, y, cos θ, sin θ",
        }
    }

    /// The position coordinates (a range within the joint's nq) that form a unit vector, read
    /// normalised — a free flyer's quaternion `3..7`, a planar joint's `(cos θ, sin θ)` `2..4` —
    /// with their name for messages; `None` for the kinds whose q is free.
    #[inline]
    pub fn unit_coordinates(self) -> Option<(std::ops::Range<usize>, &'static str)> {
        match self {
            JointKind::Revolute | JointKind::Continuous | JointKind::Prismatic => None,
            JointKind::FreeFlyer => Some((3..7, "quaternion (qx, qy, qz, qw)")),
            JointKind::Planar => Some((2..4, "(cos θ, sin θ)")),
        }
    }

    /// Placement `parent_M_body` of the joint at position `q` (its `nq` coordinates, rad or
    /// m), given the zero-position placement `tree` and `sin q`, `cos q` (computed for the
    /// whole model in one vectorised pass): `tree` composed with the turn about (or travel
    /// along) the body's z axis.
    #[inline(always)]
    pub fn pose(self, tree: &Pose, q: &[f64], sin: &[f64], cos: &[f64]) -> Pose {
        let r = &tree.rotation;
        match self {
            JointKind::Revolute | JointKind::Continuous => {
                let (s, c) = (sin[0], cos[0]);
                // R Rz(q): the first two columns turn, the third (the axis) stays
                let r = &**r;
                let rotation = Matrix3::new(
                    r.m11 * c + r.m12 * s,
                    r.m12 * c - r.m11 * s,
                    r.m13,
                    r.m21 * c + r.m22 * s,
                    r.m22 * c - r.m21 * s,
                    r.m23,
                    r.m31 * c + r.m32 * s,
                    r.m32 * c - r.m31 * s,
                    r.m33,
                );
                Pose::new(rotation, tree.translation)
            }
            JointKind::Prismatic => Pose::new(*r, tree.translation + r.column(2) * q[0]),
            JointKind::FreeFlyer => tree.compose(&free_flyer_pose(q)),
            JointKind::Planar => tree.compose(&planar_pose(q)),
        }
    }

    /// Column `k` (< [`nv`](Self::nv)) of the motion subspace S, body frame: the spatial
    /// velocity of a unit speed of the joint's `k`-th velocity coordinate.
    #[inline]
    pub fn subspace_column(self, k: usize) -> Motion {
        debug_assert!(k < self.nv());
        match self {
            JointKind::Revolute | JointKind::Continuous => {
                Motion::new(Vector3::zeros(), Vector3::z())
            }
            JointKind::Prismatic => Motion::new(Vector3::z(), Vector3::zeros()),
            JointKind::FreeFlyer | JointKind::Planar => block::unit_motion(self.subspace_row(k)),
        }
    }

    /// Joint velocity `v_J = S v` (body frame) for the joint's velocity coordinates `v` (or
    /// any joint-space quantity mapped through S, such as `S q̈`).
    #[inline(always)]
    pub fn motion(self, v: &[f64]) -> Motion {
        match self {
            JointKind::Revolute | JointKind::Continuous => {
                Motion::new(Vector3::zeros(), Vector3::new(0.0, 0.0, v[0]))
            }
            JointKind::Prismatic => Motion::new(Vector3::new(0.0, 0.0, v[0]), Vector3::zeros()),
            JointKind::FreeFlyer | JointKind::Planar => block::motion(self, v),
        }
    }

    /// `m += S v` ([`motion`](Self::motion) added to `m`), touching only the entries S can make
    /// non-zero: `x + 0.0` is not `x` when `x` is `-0.0`, so the compiler keeps every addition
    /// of a zero (five of the six for a one-coordinate joint, in every body of every pass).
    #[inline(always)]
    pub fn add_motion(self, m: &mut Motion, v: &[f64]) {
        match self {
            JointKind::Revolute | JointKind::Continuous => m.angular.z += v[0],
            JointKind::Prismatic => m.linear.z += v[0],
            JointKind::FreeFlyer | JointKind::Planar => *m += block::motion(self, v),
        }
    }

    /// `out = Sᵀ f`: the joint torques (or forces) that wrench `f` (body frame) exerts on the
    /// joint's velocity coordinates.
    #[inline(always)]
    pub fn project(self, f: &Force, out: &mut [f64]) {
        for (k, x) in out[..self.nv()].iter_mut().enumerate() {
            *x = self.project_row(f, k);
        }
    }

    /// Entry `k` of `Sᵀ f` (see [`project`](Self::project)).
    #[inline(always)]
    pub fn project_row(self, f: &Force, k: usize) -> f64 {
        debug_assert!(k < self.nv());
        match self {
            JointKind::Revolute | JointKind::Continuous => f.angular.z,
            JointKind::Prismatic => f.linear.z,
            JointKind::FreeFlyer | JointKind::Planar => block::force_row(f, self.subspace_row(k)),
        }
    }

    /// Entry `k` of `Sᵀ (X f)` with `X = pose.act_force`: [`project_row`](Self::project_row)
    /// of the moved force without computing the components it does not read (11 products
    /// instead of 24 for a revolute joint, 3 for a prismatic one).
    #[inline(always)]
    pub fn project_moved_row(self, pose: &Pose, f: &Force, k: usize) -> f64 {
        debug_assert!(k < self.nv());
        let r = &*pose.rotation;
        let (l, a) = (&f.linear, &f.angular);
        match self {
            JointKind::Revolute | JointKind::Continuous => {
                // (R a + p × R l)_z
                let rl_x = r.m11 * l.x + r.m12 * l.y + r.m13 * l.z;
                let rl_y = r.m21 * l.x + r.m22 * l.y + r.m23 * l.z;
                let p = &pose.translation;
                (r.m31 * a.x + r.m32 * a.y + r.m33 * a.z) + (p.x * rl_y - p.y * rl_x)
            }
            // (R l)_z
            JointKind::Prismatic => r.m31 * l.x + r.m32 * l.y + r.m33 * l.z,
            JointKind::FreeFlyer | JointKind::Planar => {
                block::moved_force_row(pose, f, self.subspace_row(k))
            }
        }
    }

    /// `I S_k`: the spatial inertia `inertia` (body frame) times column `k` of S, as a force.
    /// For a unit S this is one column of the 6×6 inertia: with `f = [m v − h × ω; I ω + h × v]`
    /// and `h × e_z = (h_y, −h_x, 0)`.
    #[inline(always)]
    pub fn inertia_column(self, inertia: &Inertia, k: usize) -> Force {
        debug_assert!(k < self.nv());
        let h = &inertia.first_moment;
        match self {
            JointKind::Revolute | JointKind::Continuous => Force::new(
                Vector3::new(-h.y, h.x, 0.0),
                inertia.rotational.column(2).into_owned(),
            ),
            JointKind::Prismatic => Force::new(
                Vector3::new(0.0, 0.0, inertia.mass),
                Vector3::new(h.y, -h.x, 0.0),
            ),
            JointKind::FreeFlyer | JointKind::Planar => {
                block::inertia_column(inertia, self.subspace_row(k))
            }
        }
    }

    /// `v × S q̇`: the velocity-product acceleration of a body moving with velocity `v` (body
    /// frame) while its joint moves at speeds `qd`. With S constant in the body frame this is
    /// the whole bias acceleration of the joint (`c_J = Ṡ q̇ = 0`). Written out: S has a single
    /// unit entry, `a × (0, 0, w) = (a.y w, −a.x w, 0)`.
    #[inline(always)]
    pub fn velocity_product(self, v: &Motion, qd: &[f64]) -> Motion {
        let w = qd[0];
        let cross_z = |a: &Vector3<f64>| Vector3::new(a.y * w, -a.x * w, 0.0);
        match self {
            JointKind::Revolute | JointKind::Continuous => {
                Motion::new(cross_z(&v.linear), cross_z(&v.angular))
            }
            JointKind::Prismatic => Motion::new(cross_z(&v.angular), Vector3::zeros()),
            JointKind::FreeFlyer | JointKind::Planar => block::velocity_product(self, v, qd),
        }
    }

    /// Column `k` of S in world coordinates (spatial velocity at the world origin) for a body
    /// placed at `world_m_body`: `(p × z, z)` for a revolute joint and `(z, 0)` for a prismatic
    /// one, with `z` the joint axis (the body's z axis) and `p` the body origin, in world
    /// coordinates. It is the column of the World Jacobian of any frame the joint supports.
    #[inline(always)]
    pub fn world_subspace_column(self, world_m_body: &Pose, k: usize) -> Motion {
        debug_assert!(k < self.nv());
        let z = world_m_body.rotation.column(2).into_owned();
        match self {
            JointKind::Revolute | JointKind::Continuous => {
                Motion::new(world_m_body.translation.cross(&z), z)
            }
            JointKind::Prismatic => Motion::new(z, Vector3::zeros()),
            JointKind::FreeFlyer | JointKind::Planar => {
                block::world_subspace_column(world_m_body, self.subspace_row(k))
            }
        }
    }

    /// The motion axis of a one-coordinate joint as the velocity of a point `point` (world
    /// coordinates) and the angular velocity, in world axes: the `LocalWorldAligned` column
    /// (rbd-jacobian's `ReferenceFrame`) of a frame at `point`. `(z × (point − p), z)` for a
    /// revolute joint with `z` the body's third axis and `p` its origin, `(z, 0)` for a
    /// prismatic one.
    #[inline]
    pub fn frame_subspace_column(self, world_m_body: &Pose, point: &Vector3<f64>) -> Motion {
        debug_assert!(self.is_unit());
        let z = world_m_body.rotation.column(2).into_owned();
        match self {
            JointKind::Prismatic => Motion::new(z, Vector3::zeros()),
            _ => Motion::new(z.cross(&(point - world_m_body.translation)), z),
        }
    }

    /// `qdot = G(q) v`: the rate of the joint's position coordinates for velocity `v`
    /// (identity for every one-DOF kind; for a free flyer `ṗ = R v_lin` and the quaternion
    /// rate `½ q ⊗ (ω, 0)`; for a planar joint `(ẋ, ẏ) = R(θ) (v_x, v_y)` and
    /// `(cos θ, sin θ)˙ = ω (−sin θ, cos θ)`).
    #[inline]
    pub fn position_rate(self, q: &[f64], v: &[f64], qdot: &mut [f64]) {
        match self {
            JointKind::Revolute | JointKind::Continuous | JointKind::Prismatic => qdot[0] = v[0],
            JointKind::FreeFlyer => {
                let rotation = free_flyer_rotation(q);
                let p_dot = rotation * Vector3::new(v[0], v[1], v[2]);
                let omega = Quaternion::new(0.0, v[3], v[4], v[5]);
                let quat_dot = Quaternion::new(q[6], q[3], q[4], q[5]) * omega * 0.5;
                qdot[..3].copy_from_slice(p_dot.as_slice());
                qdot[3..7].copy_from_slice(&[quat_dot.i, quat_dot.j, quat_dot.k, quat_dot.w]);
            }
            JointKind::Planar => {
                let (c, s) = planar_cos_sin(q);
                qdot[..4].copy_from_slice(&[
                    c * v[0] - s * v[1],
                    s * v[0] + c * v[1],
                    -s * v[2],
                    c * v[2],
                ]);
            }
        }
    }

    /// `out = q ⊕ v dt`: the position reached from `q` moving at constant velocity `v` for `dt`
    /// seconds (`q + v dt` for every one-DOF kind; for a free flyer `M(q) exp(v dt)` on SE(3),
    /// as Pinocchio's `integrate`, the quaternion renormalised; for a planar joint `M(q) exp(v dt)`
    /// on SE(2), the planar twist's exponential on SE(3)).
    #[inline]
    pub fn integrate(self, q: &[f64], v: &[f64], dt: f64, out: &mut [f64]) {
        match self {
            JointKind::Revolute | JointKind::Continuous | JointKind::Prismatic => {
                out[0] = q[0] + v[0] * dt;
            }
            JointKind::FreeFlyer => {
                let (rotation, translation) = crate::se3::exp6(&self.motion(v).scale(dt));
                let start = free_flyer_quaternion(q);
                let p = Vector3::new(q[0], q[1], q[2]) + start * translation;
                write_free_flyer(&(start * rotation), &p, out);
            }
            JointKind::Planar => {
                // a planar twist's exponential stays in the plane: a turn about z and an x-y shift
                // (the turn of exp is Rz(ω dt), its translation V(ω dt) (v_x, v_y) dt)
                let (_, translation) = crate::se3::exp6(&self.motion(v).scale(dt));
                let (c0, s0) = planar_cos_sin(q);
                let (s1, c1) = (v[2] * dt).sin_cos();
                out[..4].copy_from_slice(&[
                    q[0] + c0 * translation.x - s0 * translation.y,
                    q[1] + s0 * translation.x + c0 * translation.y,
                    c0 * c1 - s0 * s1,
                    s0 * c1 + c0 * s1,
                ]);
            }
        }
    }

    /// `out = q1 ⊖ q0`: the constant velocity that goes from `q0` to `q1` in one second (the
    /// inverse of [`integrate`](Self::integrate): `q1 − q0` for every one-DOF kind, for a free
    /// flyer `log(M(q0)⁻¹ M(q1))` with a rotation angle in [0, π], as Pinocchio's
    /// `difference`; for a planar joint the SE(2) log, θ in [−π, π]). Length nv.
    #[inline]
    pub fn difference(self, q0: &[f64], q1: &[f64], out: &mut [f64]) {
        match self {
            JointKind::Revolute | JointKind::Continuous | JointKind::Prismatic => {
                out[0] = q1[0] - q0[0];
            }
            JointKind::FreeFlyer => {
                let (r0, r1) = (free_flyer_quaternion(q0), free_flyer_quaternion(q1));
                let dp = Vector3::new(q1[0] - q0[0], q1[1] - q0[1], q1[2] - q0[2]);
                let twist = crate::se3::log6(&(r0.inverse() * r1), &(r0.inverse() * dp));
                out[..6].copy_from_slice(&twist.to_array());
            }
            JointKind::Planar => {
                let (c0, s0) = planar_cos_sin(q0);
                let (c1, s1) = planar_cos_sin(q1);
                // M(q0)⁻¹ M(q1): the turn θ1 − θ0 and the shift in q0's body axes
                let (dx, dy) = (q1[0] - q0[0], q1[1] - q0[1]);
                let turn = (c0 * s1 - s0 * c1).atan2(c0 * c1 + s0 * s1);
                let rotation = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), turn);
                let shift = Vector3::new(c0 * dx + s0 * dy, -s0 * dx + c0 * dy, 0.0);
                let twist = crate::se3::log6(&rotation, &shift);
                out[..3].copy_from_slice(&[twist.linear.x, twist.linear.y, twist.angular.z]);
            }
        }
    }

    /// `out = ξ̇`: the rate of the local coordinates ξ of `q = q₀ ⊕ ξ` (length nv) when the joint
    /// moves at velocity `v`, to the order a fourth-order Runge–Kutta–Munthe-Kaas step needs
    /// (`v` itself for every one-DOF kind; `dexp⁻¹_ξ v` on SE(3) for a free flyer, on SE(2) —
    /// the same map restricted to planar twists — for a planar joint).
    #[inline]
    pub fn local_rate(self, xi: &[f64], v: &[f64], out: &mut [f64]) {
        match self {
            JointKind::Revolute | JointKind::Continuous | JointKind::Prismatic => out[0] = v[0],
            JointKind::FreeFlyer => {
                let rate = crate::se3::dexp_inv(&self.motion(xi), &self.motion(v));
                out[..6].copy_from_slice(&rate.to_array());
            }
            JointKind::Planar => {
                let rate = crate::se3::dexp_inv(&self.motion(xi), &self.motion(v));
                out[..3].copy_from_slice(&[rate.linear.x, rate.linear.y, rate.angular.z]);
            }
        }
    }

    /// The Jacobians of `q ⊕ v dt` ([`integrate`](Self::integrate)) on the tangent spaces,
    /// Pinocchio's `dIntegrate` (ARG0, ARG1) at the displacement `v dt`: `(J_q, J_v)` with, to
    /// first order, `(q ⊕ δq) ⊕ v dt = (q ⊕ v dt) ⊕ J_q δq` and
    /// `q ⊕ (v + δv) dt = (q ⊕ v dt) ⊕ J_v δv` (perturbations in the body frame, as v). Each is
    /// nv × nv, in the top-left corner of the 6×6 (the rest zero): `1` and `dt` for every one-DOF
    /// kind; `Ad(exp(−ξ))` and `dt J_r(ξ)` at `ξ = S v dt` for a free flyer (`J_r` the right
    /// Jacobian of exp, Pinocchio's `Jexp6`), their rows and columns of S for a planar joint (SE(2)
    /// is a subgroup of SE(3): both matrices map planar twists to planar twists). `q` is the
    /// joint's configuration, on which no current kind's Jacobians depend.
    pub fn integrate_jacobians(
        self,
        _q: &[f64],
        v: &[f64],
        dt: f64,
    ) -> (Matrix6<f64>, Matrix6<f64>) {
        match self {
            JointKind::Revolute | JointKind::Continuous | JointKind::Prismatic => {
                (unit_block(1.0), unit_block(dt))
            }
            JointKind::FreeFlyer | JointKind::Planar => block::integrate_jacobians(self, v, dt),
        }
    }

    /// The Jacobians of `q1 ⊖ q0` ([`difference`](Self::difference)) with respect to `q0` and
    /// `q1` on their tangent spaces, Pinocchio's `dDifference` (ARG0, ARG1): `(J_0, J_1)` with
    /// `(q1 ⊖ (q0 ⊕ δ0)) = (q1 ⊖ q0) + J_0 δ0` and `((q1 ⊕ δ1) ⊖ q0) = (q1 ⊖ q0) + J_1 δ1` to
    /// first order. Each nv × nv in the top-left corner of the 6×6: `−1` and `1` for every
    /// one-DOF kind; with `d = q1 ⊖ q0` (rotation angle below π), `−J_r(d)⁻¹ Ad(exp(−d))` and
    /// `J_r(d)⁻¹` for a free flyer (Pinocchio's `Jlog6`), their rows and columns of S for a
    /// planar joint.
    pub fn difference_jacobians(self, q0: &[f64], q1: &[f64]) -> (Matrix6<f64>, Matrix6<f64>) {
        match self {
            JointKind::Revolute | JointKind::Continuous | JointKind::Prismatic => {
                (unit_block(-1.0), unit_block(1.0))
            }
            JointKind::FreeFlyer | JointKind::Planar => block::difference_jacobians(self, q0, q1),
        }
    }

    /// The joint's zero configuration (its `nq` coordinates): 0 for every one-DOF kind, the
    /// origin and the identity quaternion `(0, 0, 0, 1)` for a free flyer (Pinocchio's
    /// `neutral`), `(0, 0, 1, 0)` for a planar joint (θ = 0).
    #[inline]
    pub fn neutral(self, out: &mut [f64]) {
        match self {
            JointKind::Revolute | JointKind::Continuous | JointKind::Prismatic => out[0] = 0.0,
            JointKind::FreeFlyer => out[..7].copy_from_slice(&[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]),
            JointKind::Planar => out[..4].copy_from_slice(&[0.0, 0.0, 1.0, 0.0]),
        }
    }
}

/// The arms of the per-kind methods for every kind with several velocity coordinates (a
/// joint block), written once from the rows of I₆ its S selects
/// ([`JointKind::subspace_row`]); out of line, so that the one-DOF arms that most bodies take
/// stay small in the hot loops.
mod block {
    use nalgebra::{Matrix6, Vector6};

    use super::JointKind;
    use crate::spatial::{Force, Inertia, Motion, Pose};

    /// Unit vector `row` (< 6) of a body-frame spatial vector, as a motion (`[linear; angular]`).
    #[inline]
    pub(super) fn unit_motion(row: usize) -> Motion {
        let mut e = Vector6::zeros();
        e[row] = 1.0;
        Motion::from_vector6(&e)
    }

    /// `S v`: entry `k` of `v` at row `subspace_row(k)`.
    #[inline(never)]
    pub(super) fn motion(kind: JointKind, v: &[f64]) -> Motion {
        let mut m = Vector6::zeros();
        for (k, vk) in v[..kind.nv()].iter().enumerate() {
            m[kind.subspace_row(k)] = *vk;
        }
        Motion::from_vector6(&m)
    }

    /// Component `row` of a force in `[linear; angular]` order.
    #[inline(never)]
    pub(super) fn force_row(f: &Force, row: usize) -> f64 {
        if row < 3 {
            f.linear[row]
        } else {
            f.angular[row - 3]
        }
    }

    #[inline(never)]
    pub(super) fn moved_force_row(pose: &Pose, f: &Force, row: usize) -> f64 {
        force_row(&pose.act_force(f), row)
    }

    #[inline(never)]
    pub(super) fn inertia_column(inertia: &Inertia, row: usize) -> Force {
        inertia.mul_motion(&unit_motion(row))
    }

    #[inline(never)]
    pub(super) fn velocity_product(kind: JointKind, v: &Motion, qd: &[f64]) -> Motion {
        v.cross_motion(&motion(kind, qd))
    }

    #[inline(never)]
    pub(super) fn world_subspace_column(world_m_body: &Pose, row: usize) -> Motion {
        world_m_body.act_motion(&unit_motion(row))
    }

    /// The rows and columns of S of a 6×6 matrix on body-frame twists, in the top-left corner.
    fn select(kind: JointKind, m: &Matrix6<f64>) -> Matrix6<f64> {
        let rows = kind.subspace_rows();
        Matrix6::from_fn(|a, b| {
            if a < rows.len() && b < rows.len() {
                m[(rows[a], rows[b])]
            } else {
                0.0
            }
        })
    }

    /// `Ad(exp(ξ)⁻¹)`: body-frame twists of `exp(ξ)`'s origin frame into its end frame.
    fn inverse_exp_action(xi: &Motion) -> Matrix6<f64> {
        let (rotation, translation) = crate::se3::exp6(xi);
        // the transpose of a pose's force matrix maps motions from its parent to its child
        Pose::new(*rotation.to_rotation_matrix().matrix(), translation)
            .force_matrix()
            .transpose()
    }

    pub(super) fn integrate_jacobians(
        kind: JointKind,
        v: &[f64],
        dt: f64,
    ) -> (Matrix6<f64>, Matrix6<f64>) {
        let xi = motion(kind, v).scale(dt);
        let dv = crate::se3::right_jacobian(&xi) * dt;
        (select(kind, &inverse_exp_action(&xi)), select(kind, &dv))
    }

    pub(super) fn difference_jacobians(
        kind: JointKind,
        q0: &[f64],
        q1: &[f64],
    ) -> (Matrix6<f64>, Matrix6<f64>) {
        let mut d = [0.0; 6];
        kind.difference(q0, q1, &mut d);
        // exp(d) is M(q0)⁻¹ M(q1) to round-off
        let xi = motion(kind, &d);
        let log_jacobian = crate::se3::right_jacobian_inverse(&xi);
        let d0 = -(log_jacobian * inverse_exp_action(&xi));
        (select(kind, &d0), select(kind, &log_jacobian))
    }
}

/// A 6×6 with `x` at (0, 0) and zeros elsewhere: the 1×1 Jacobian block of a one-DOF kind.
#[inline]
fn unit_block(x: f64) -> Matrix6<f64> {
    let mut m = Matrix6::zeros();
    m[(0, 0)] = x;
    m
}

/// `(cos θ, sin θ)` of a planar configuration `[x, y, cos θ, sin θ]`, normalised (a q whose
/// pair drifted off the unit circle still gives a rotation); `(1, 0)` for a zero pair.
#[inline]
fn planar_cos_sin(q: &[f64]) -> (f64, f64) {
    let norm = q[2].hypot(q[3]);
    if norm > 0.0 {
        (q[2] / norm, q[3] / norm)
    } else {
        (1.0, 0.0)
    }
}

/// The placement `parent_M_body` of a planar configuration: the turn θ about z, the origin at
/// `(x, y, 0)`.
#[inline]
fn planar_pose(q: &[f64]) -> Pose {
    let (c, s) = planar_cos_sin(q);
    let rotation = Matrix3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0);
    Pose::new(rotation, Vector3::new(q[0], q[1], 0.0))
}

/// The unit quaternion of a free-flyer configuration `[p; x, y, z, w]`, normalised (a q whose
/// quaternion drifted off the unit sphere still gives a rotation).
#[inline]
fn free_flyer_quaternion(q: &[f64]) -> UnitQuaternion<f64> {
    UnitQuaternion::from_quaternion(Quaternion::new(q[6], q[3], q[4], q[5]))
}

/// The rotation matrix of a free-flyer configuration.
#[inline]
fn free_flyer_rotation(q: &[f64]) -> Matrix3<f64> {
    free_flyer_quaternion(q).to_rotation_matrix().into_inner()
}

/// The placement `parent_M_body` of a free-flyer configuration.
#[inline]
fn free_flyer_pose(q: &[f64]) -> Pose {
    Pose::new(free_flyer_rotation(q), Vector3::new(q[0], q[1], q[2]))
}

/// Writes a free-flyer configuration `[p; x, y, z, w]`.
#[inline]
fn write_free_flyer(rotation: &UnitQuaternion<f64>, p: &Vector3<f64>, out: &mut [f64]) {
    let r = rotation.quaternion();
    out[..7].copy_from_slice(&[p.x, p.y, p.z, r.i, r.j, r.k, r.w]);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Model;

    const KINDS: [JointKind; 3] = [
        JointKind::Revolute,
        JointKind::Continuous,
        JointKind::Prismatic,
    ];

    fn inertia() -> Inertia {
        Inertia::from_com(
            2.5,
            Vector3::new(0.1, -0.2, 0.3),
            Matrix3::new(0.3, 0.01, -0.02, 0.01, 0.2, 0.03, -0.02, 0.03, 0.25),
        )
    }

    fn force() -> Force {
        Force::new(Vector3::new(1.0, -2.0, 3.0), Vector3::new(-0.5, 0.25, 4.0))
    }

    fn pose() -> Pose {
        Pose::from_xyz_rpy([0.3, -0.1, 0.7], [0.4, -1.1, 2.0])
    }

    /// Every written-out product equals the general spatial operation on S, for every kind
    /// (the joint blocks' products are written once from their rows).
    #[test]
    fn written_out_products_match_the_general_operations() {
        let (f, x, i) = (force(), pose(), inertia());
        let v = Motion::new(Vector3::new(0.2, -0.7, 1.1), Vector3::new(-0.3, 0.9, 0.4));
        let all = [
            JointKind::Revolute,
            JointKind::Continuous,
            JointKind::Prismatic,
            JointKind::Planar,
            JointKind::FreeFlyer,
        ];
        for kind in all {
            assert_eq!(kind.subspace_rows().len(), kind.nv());
            assert_eq!(kind.is_unit(), kind.nv() == 1 && kind.nq() == 1);
            let speeds: Vec<f64> = (0..kind.nv()).map(|k| 0.7 - 0.3 * k as f64).collect();
            let mut projected = vec![0.0; kind.nv()];
            kind.project(&f, &mut projected);
            let mut sum = Motion::ZERO;
            for k in 0..kind.nv() {
                let s = kind.subspace_column(k);
                let row = kind.subspace_rows()[k];
                assert_eq!(kind.subspace_row(k), row);
                assert_eq!(s.to_vector6()[row], 1.0);
                assert_eq!(s.to_vector6().norm(), 1.0);
                assert_eq!(projected[k], s.dot(&f));
                assert_eq!(kind.project_row(&f, k), projected[k]);
                let moved = kind.project_moved_row(&x, &f, k);
                assert!((moved - s.dot(&x.act_force(&f))).abs() < 1e-14);
                let is = kind.inertia_column(&i, k);
                assert!((is.to_vector6() - i.mul_motion(&s).to_vector6()).norm() < 1e-15);
                let world = kind.world_subspace_column(&x, k);
                assert!((world.to_vector6() - x.act_motion(&s).to_vector6()).norm() < 1e-15);
                sum += s.scale(speeds[k]);
            }
            assert_eq!(kind.motion(&speeds).to_vector6(), sum.to_vector6());
            let vp = kind.velocity_product(&v, &speeds);
            assert!((vp.to_vector6() - v.cross_motion(&sum).to_vector6()).norm() < 1e-15);
        }
    }

    /// A planar joint: its pose turns about z and shifts in x-y; `position_rate` is the
    /// derivative of `integrate`; `difference` inverts `integrate`; a (cos, sin) pair off the
    /// unit circle reads as its direction.
    #[test]
    fn planar_pose_and_configuration_maps() {
        let kind = JointKind::Planar;
        let theta: f64 = 2.3;
        let q = [0.4, -0.7, theta.cos(), theta.sin()];
        let moved = kind.pose(&Pose::IDENTITY, &q, &[0.0; 4], &[0.0; 4]);
        let want = nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), theta);
        assert!((moved.rotation - want.matrix()).norm() < 1e-15);
        assert_eq!(moved.translation, Vector3::new(0.4, -0.7, 0.0));
        let scaled = [0.4, -0.7, 3.0 * theta.cos(), 3.0 * theta.sin()];
        let same = kind.pose(&Pose::IDENTITY, &scaled, &[0.0; 4], &[0.0; 4]);
        assert!((same.rotation - moved.rotation).norm() < 1e-15);
        let v = [0.3, -1.2, 0.8];
        let (mut rate, mut plus, mut minus) = ([0.0; 4], [0.0; 4], [0.0; 4]);
        kind.position_rate(&q, &v, &mut rate);
        let h = 1e-6;
        kind.integrate(&q, &v, h, &mut plus);
        kind.integrate(&q, &v, -h, &mut minus);
        for k in 0..4 {
            assert!(((plus[k] - minus[k]) / (2.0 * h) - rate[k]).abs() < 1e-9);
        }
        let mut q1 = [0.0; 4];
        kind.integrate(&q, &v, 1.7, &mut q1);
        let mut back = [0.0; 3];
        kind.difference(&q, &q1, &mut back);
        for k in 0..3 {
            assert!((back[k] - 1.7 * v[k]).abs() < 1e-13);
        }
        let mut neutral = [9.0; 4];
        kind.neutral(&mut neutral);
        assert_eq!(neutral, [0.0, 0.0, 1.0, 0.0]);
        assert_eq!(kind.unit_coordinates().map(|(r, _)| r), Some(2..4));
    }

    /// Each joint's coordinates are one contiguous block, in body order, covering q and v
    /// exactly once; `dof_body` inverts `idx_v` (a tree with prismatic fingers).
    #[test]
    fn index_tables_cover_q_and_v_once() {
        let model =
            Model::from_urdf_str(include_str!("../../../tests/fixtures/urdf/panda.urdf")).unwrap();
        let (mut q_end, mut v_end) = (0, 0);
        for i in model.bodies() {
            let kind = model.joint_kind(i);
            assert_eq!((model.idx_q(i), model.idx_v(i)), (q_end, v_end));
            for k in 0..kind.nv() {
                assert_eq!(model.dof_body(model.idx_v(i) + k), i);
            }
            q_end += kind.nq();
            v_end += kind.nv();
        }
        assert_eq!((q_end, v_end), (model.nq(), model.nv()));
        assert_eq!(model.nv(), model.joints().len());
        assert!(
            model
                .joints()
                .iter()
                .any(|j| j.kind == JointKind::Prismatic)
        );
    }

    /// The pose turns about (or slides along) the body z axis, and the rate and integration
    /// maps are the identity for one-DOF kinds.
    #[test]
    fn pose_and_position_maps() {
        let tree = pose();
        let q: f64 = 0.8;
        let (s, c) = q.sin_cos();
        for kind in KINDS {
            let moved = kind.pose(&tree, &[q], &[s], &[c]);
            let motion = if kind.is_rotational() {
                Pose::new(
                    *nalgebra::Rotation3::from_axis_angle(&Vector3::z_axis(), q).matrix(),
                    Vector3::zeros(),
                )
            } else {
                Pose::new(Matrix3::identity(), Vector3::new(0.0, 0.0, q))
            };
            let want = tree.compose(&motion);
            assert!((moved.rotation - want.rotation).norm() < 1e-15);
            assert!((moved.translation - want.translation).norm() < 1e-15);
            let mut out = [0.0];
            kind.position_rate(&[q], &[1.5], &mut out);
            assert_eq!(out[0], 1.5);
            kind.integrate(&[q], &[1.5], 0.1, &mut out);
            assert_eq!(out[0], q + 0.15);
            assert_eq!((kind.nq(), kind.nv()), (1, 1));
        }
    }
}
