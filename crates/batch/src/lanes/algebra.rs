//! Spatial algebra on lanes: N states' values side by side in each number, mirroring
//! `rbd_core::spatial` (and the nalgebra products it calls) operation for operation.
//!
//! Every function here performs, in every lane, exactly the IEEE operations of its scalar
//! counterpart in the same order: a nalgebra product `A x` is `y = A[.,0] x₀`, then
//! `y += A[.,j] x_j` for j = 1, 2, … (nalgebra's `gemv`, no leading zero); a 6-vector `dot`
//! starts from `+0` and adds the products in order (nalgebra's `dotx` for vectors longer
//! than 4); structural zeros of a matrix (the zero blocks of a force transform, the diagonal
//! of a skew matrix) are multiplied and added as the scalar code does, because a sum of zeros
//! keeps the sign the scalar code gives it. Nothing is fused: the lanes use separate
//! multiplies and adds as the scalar build (no FMA) does. That is what makes a lane result
//! equal the one-state call bit for bit.

use std::ops::{Add, AddAssign, Div, Mul, Neg, Sub};

use rbd_core::nalgebra::{Matrix3, Vector3};
use rbd_core::{Inertia, Pose};

/// `[e(0), e(1), e(2)]` for an expression `e` of the index, written out (no `array::from_fn`, whose loop the compiler may keep
/// out of line, compiled without the caller's target features).
macro_rules! three {
    ($k:ident => $e:expr) => {
        [
            {
                let $k = 0;
                $e
            },
            {
                let $k = 1;
                $e
            },
            {
                let $k = 2;
                $e
            },
        ]
    };
}

/// `[e(0), …, e(5)]`, written out (see [`three!`]).
macro_rules! six {
    ($k:ident => $e:expr) => {
        [
            {
                let $k = 0;
                $e
            },
            {
                let $k = 1;
                $e
            },
            {
                let $k = 2;
                $e
            },
            {
                let $k = 3;
                $e
            },
            {
                let $k = 4;
                $e
            },
            {
                let $k = 5;
                $e
            },
        ]
    };
}

/// N values, one per state (lane), operated on element by element; inside a function compiled
/// for AVX2 (AVX-512) a group of 4 (8) is one register and each operator one instruction.
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(transparent)]
pub struct L<const N: usize>(pub [f64; N]);

impl<const N: usize> L<N> {
    /// Every lane `x`.
    #[inline(always)]
    pub fn splat(x: f64) -> Self {
        L([x; N])
    }

    /// Every lane zero (`+0`).
    #[inline(always)]
    pub fn zero() -> Self {
        L([0.0; N])
    }
}

macro_rules! lane_op {
    ($trait:ident, $method:ident, $op:tt) => {
        impl<const N: usize> $trait for L<N> {
            type Output = L<N>;
            #[inline(always)]
            fn $method(self, o: L<N>) -> L<N> {
                let mut out = [0.0; N];
                for k in 0..N {
                    out[k] = self.0[k] $op o.0[k];
                }
                L(out)
            }
        }
    };
}

lane_op!(Add, add, +);
lane_op!(Sub, sub, -);
lane_op!(Mul, mul, *);
lane_op!(Div, div, /);

impl<const N: usize> Neg for L<N> {
    type Output = L<N>;
    #[inline(always)]
    fn neg(self) -> L<N> {
        let mut out = [0.0; N];
        for k in 0..N {
            out[k] = -self.0[k];
        }
        L(out)
    }
}

impl<const N: usize> AddAssign for L<N> {
    #[inline(always)]
    fn add_assign(&mut self, o: L<N>) {
        *self = *self + o;
    }
}

/// A 3-vector of lanes (nalgebra's `Vector3<f64>` in every lane).
#[derive(Clone, Copy, Debug)]
pub struct V3<const N: usize> {
    pub x: L<N>,
    pub y: L<N>,
    pub z: L<N>,
}

impl<const N: usize> V3<N> {
    #[inline(always)]
    pub fn new(x: L<N>, y: L<N>, z: L<N>) -> Self {
        V3 { x, y, z }
    }

    #[inline(always)]
    pub fn zero() -> Self {
        Self::splat(&Vector3::zeros())
    }

    /// The same vector in every lane.
    #[inline(always)]
    pub fn splat(v: &Vector3<f64>) -> Self {
        V3::new(L::splat(v.x), L::splat(v.y), L::splat(v.z))
    }

    /// Component `i` (0 = x, 1 = y, 2 = z).
    #[inline(always)]
    pub fn component(&self, i: usize) -> L<N> {
        match i {
            0 => self.x,
            1 => self.y,
            _ => self.z,
        }
    }

    /// `self × b` as nalgebra's `cross`: `(a_y b_z − a_z b_y, a_z b_x − a_x b_z, a_x b_y − a_y b_x)`.
    #[inline(always)]
    pub fn cross(&self, b: &V3<N>) -> V3<N> {
        V3::new(
            self.y * b.z - self.z * b.y,
            self.z * b.x - self.x * b.z,
            self.x * b.y - self.y * b.x,
        )
    }

    /// `self * s` (nalgebra: each component times `s`).
    #[inline(always)]
    pub fn scale(&self, s: L<N>) -> V3<N> {
        V3::new(self.x * s, self.y * s, self.z * s)
    }
}

impl<const N: usize> Add for V3<N> {
    type Output = V3<N>;
    #[inline(always)]
    fn add(self, o: V3<N>) -> V3<N> {
        V3::new(self.x + o.x, self.y + o.y, self.z + o.z)
    }
}

impl<const N: usize> Sub for V3<N> {
    type Output = V3<N>;
    #[inline(always)]
    fn sub(self, o: V3<N>) -> V3<N> {
        V3::new(self.x - o.x, self.y - o.y, self.z - o.z)
    }
}

impl<const N: usize> Neg for V3<N> {
    type Output = V3<N>;
    #[inline(always)]
    fn neg(self) -> V3<N> {
        V3::new(-self.x, -self.y, -self.z)
    }
}

impl<const N: usize> AddAssign for V3<N> {
    #[inline(always)]
    fn add_assign(&mut self, o: V3<N>) {
        *self = *self + o;
    }
}

/// A 3×3 matrix of lanes, `m[row][column]`.
#[derive(Clone, Copy, Debug)]
pub struct M3<const N: usize> {
    pub m: [[L<N>; 3]; 3],
}

impl<const N: usize> M3<N> {
    /// The same matrix in every lane.
    #[inline(always)]
    pub fn splat(a: &Matrix3<f64>) -> Self {
        M3 {
            m: three!(r => three!(c => L::splat(a[(r, c)]))),
        }
    }

    /// `A x` as nalgebra's `gemv`: `y_r = (A_r0 x₀ + A_r1 x₁) + A_r2 x₂`.
    #[inline(always)]
    pub fn mul_vec(&self, x: &V3<N>) -> V3<N> {
        let row = |r: usize| self.m[r][0] * x.x + self.m[r][1] * x.y + self.m[r][2] * x.z;
        V3::new(row(0), row(1), row(2))
    }

    /// `Aᵀ x` (nalgebra's `a.transpose() * x`): `y_r = (A_0r x₀ + A_1r x₁) + A_2r x₂`.
    #[inline(always)]
    pub fn tr_mul_vec(&self, x: &V3<N>) -> V3<N> {
        let col = |c: usize| self.m[0][c] * x.x + self.m[1][c] * x.y + self.m[2][c] * x.z;
        V3::new(col(0), col(1), col(2))
    }

    /// `A B` as nalgebra's `gemm`: `C_rc = (A_r0 B_0c + A_r1 B_1c) + A_r2 B_2c`.
    #[inline(always)]
    pub fn mul(&self, b: &M3<N>) -> M3<N> {
        M3 {
            m: three!(r => three!(c => self.m[r][0] * b.m[0][c]
                + self.m[r][1] * b.m[1][c]
                + self.m[r][2] * b.m[2][c])),
        }
    }

    /// Column `c`.
    #[inline(always)]
    pub fn column(&self, c: usize) -> V3<N> {
        V3::new(self.m[0][c], self.m[1][c], self.m[2][c])
    }
}

/// A spatial motion of lanes (`rbd_core::Motion` in every lane).
#[derive(Clone, Copy, Debug)]
pub struct LMotion<const N: usize> {
    pub linear: V3<N>,
    pub angular: V3<N>,
}

/// A spatial force of lanes (`rbd_core::Force` in every lane).
#[derive(Clone, Copy, Debug)]
pub struct LForce<const N: usize> {
    pub linear: V3<N>,
    pub angular: V3<N>,
}

macro_rules! lane_spatial_vector {
    ($name:ident) => {
        impl<const N: usize> $name<N> {
            #[inline(always)]
            pub fn new(linear: V3<N>, angular: V3<N>) -> Self {
                $name { linear, angular }
            }

            #[inline(always)]
            pub fn zero() -> Self {
                $name::new(V3::zero(), V3::zero())
            }

            /// `[linear; angular]` as a 6-vector.
            #[inline(always)]
            pub fn to_v6(self) -> V6<N> {
                V6([
                    self.linear.x,
                    self.linear.y,
                    self.linear.z,
                    self.angular.x,
                    self.angular.y,
                    self.angular.z,
                ])
            }
        }

        impl<const N: usize> Add for $name<N> {
            type Output = $name<N>;
            #[inline(always)]
            fn add(self, o: $name<N>) -> $name<N> {
                $name::new(self.linear + o.linear, self.angular + o.angular)
            }
        }

        impl<const N: usize> Sub for $name<N> {
            type Output = $name<N>;
            #[inline(always)]
            fn sub(self, o: $name<N>) -> $name<N> {
                $name::new(self.linear - o.linear, self.angular - o.angular)
            }
        }

        impl<const N: usize> AddAssign for $name<N> {
            #[inline(always)]
            fn add_assign(&mut self, o: $name<N>) {
                self.linear += o.linear;
                self.angular += o.angular;
            }
        }
    };
}

lane_spatial_vector!(LMotion);
lane_spatial_vector!(LForce);

impl<const N: usize> LForce<N> {
    /// `Force::from_vector6`: from `[linear; angular]`.
    #[inline(always)]
    pub fn from_v6(v: &V6<N>) -> Self {
        LForce::new(
            V3::new(v.0[0], v.0[1], v.0[2]),
            V3::new(v.0[3], v.0[4], v.0[5]),
        )
    }
}

impl<const N: usize> LMotion<N> {
    /// `self ×* f` (`Motion::cross_force`).
    #[inline(always)]
    pub fn cross_force(&self, f: &LForce<N>) -> LForce<N> {
        LForce::new(
            self.angular.cross(&f.linear),
            self.angular.cross(&f.angular) + self.linear.cross(&f.linear),
        )
    }
}

/// A rigid transform of lanes (`rbd_core::Pose` in every lane).
#[derive(Clone, Copy, Debug)]
pub struct LPose<const N: usize> {
    pub rotation: M3<N>,
    pub translation: V3<N>,
}

impl<const N: usize> LPose<N> {
    /// The same pose in every lane.
    #[inline(always)]
    pub fn splat(p: &Pose) -> Self {
        LPose {
            rotation: M3::splat(&p.rotation),
            translation: V3::splat(&p.translation),
        }
    }

    /// `Pose::compose`: `a_M_c = a_M_b b_M_c`, the rotation `R_ab R_bc` (nalgebra's `gemm`) and
    /// the origin `t_ab + R_ab t_bc`.
    #[inline(always)]
    pub fn compose(&self, b_m_c: &LPose<N>) -> LPose<N> {
        LPose {
            rotation: self.rotation.mul(&b_m_c.rotation),
            translation: self.translation + self.rotation.mul_vec(&b_m_c.translation),
        }
    }

    /// `Pose::inv_act_motion`.
    #[inline(always)]
    pub fn inv_act_motion(&self, m: &LMotion<N>) -> LMotion<N> {
        LMotion::new(
            self.rotation
                .tr_mul_vec(&(m.linear - self.translation.cross(&m.angular))),
            self.rotation.tr_mul_vec(&m.angular),
        )
    }

    /// `Pose::act_force`.
    #[inline(always)]
    pub fn act_force(&self, f: &LForce<N>) -> LForce<N> {
        let linear = self.rotation.mul_vec(&f.linear);
        let angular = self.rotation.mul_vec(&f.angular) + self.translation.cross(&linear);
        LForce::new(linear, angular)
    }

    /// `Pose::act_inertia_matrix`: `X I Xᵀ` by 3×3 blocks, the same operations in the same
    /// order (each block `R (B Rᵀ)`, then the origin moved by cross products per column or
    /// row), added to `acc` entry by entry as nalgebra's `+=`.
    #[inline(always)]
    pub fn add_act_inertia_matrix(&self, inertia: &M6<N>, acc: &mut M6<N>) {
        // Helpers are `#[inline(always)]` functions, not closures, and arrays are written out,
        // not `[0, 1, 2].map`: a closure or `map` the compiler keeps out of line runs without
        // the caller's AVX2 features (it did: 48 % of lane ABA's instructions, in SSE2).
        let r = &self.rotation;
        let r_t = M3 {
            m: three!(i => three!(j => r.m[j][i])),
        };
        let (a, b, c) = (
            rotated_block(r, &r_t, inertia, 0, 0),
            rotated_block(r, &r_t, inertia, 0, 3),
            rotated_block(r, &r_t, inertia, 3, 3),
        );
        let p = &self.translation;
        let skew_times = |m: &M3<N>| skew_times(p, m);
        let times_skew = |m: &M3<N>| times_skew(m, p);
        let a_p = times_skew(&a);
        let b_moved = M3 {
            m: three!(i => three!(j => b.m[i][j] - a_p.m[i][j])),
        };
        let (pb_moved, pb) = (skew_times(&b_moved), skew_times(&b));
        for i in 0..3 {
            for j in 0..3 {
                let c_moved = c.m[i][j] + pb_moved.m[i][j] + pb.m[j][i];
                acc.0[i][j] += a.m[i][j];
                acc.0[i][j + 3] += b_moved.m[i][j];
                acc.0[i + 3][j] += b_moved.m[j][i];
                acc.0[i + 3][j + 3] += c_moved;
            }
        }
    }
}

/// `R B Rᵀ` of the 3×3 block of `inertia` at (`row`, `col`), as `r * (block * r.transpose())`.
#[inline(always)]
fn rotated_block<const N: usize>(
    r: &M3<N>,
    r_t: &M3<N>,
    inertia: &M6<N>,
    row: usize,
    col: usize,
) -> M3<N> {
    let block = M3 {
        m: three!(i => three!(j => inertia.0[row + i][col + j])),
    };
    r.mul(&block.mul(r_t))
}

/// `p̂ M`: p × each column of M, as columns.
#[inline(always)]
fn skew_times<const N: usize>(p: &V3<N>, m: &M3<N>) -> M3<N> {
    let cols = three!(j => p.cross(&m.column(j)));
    M3 {
        m: three!(i => three!(j => cols[j].component(i))),
    }
}

/// `M p̂`: each row of M × p, as rows.
#[inline(always)]
fn times_skew<const N: usize>(m: &M3<N>, p: &V3<N>) -> M3<N> {
    let rows = three!(i => V3::new(m.m[i][0], m.m[i][1], m.m[i][2]).cross(p));
    M3 {
        m: three!(i => three!(j => rows[i].component(j))),
    }
}

/// A body's spatial inertia, the same in every lane (the model's constants): `mul_motion` of a
/// lane motion, as `Inertia::mul_motion`.
#[derive(Clone, Copy, Debug)]
pub struct LInertia<const N: usize> {
    pub mass: L<N>,
    pub first_moment: V3<N>,
    pub rotational: M3<N>,
}

impl<const N: usize> LInertia<N> {
    #[inline(always)]
    pub fn splat(i: &Inertia) -> Self {
        LInertia {
            mass: L::splat(i.mass),
            first_moment: V3::splat(&i.first_moment),
            rotational: M3::splat(&i.rotational),
        }
    }

    /// `Inertia::transformed_by`: this inertia (frame b) in frame a, given `a_M_b`, with the
    /// scalar code's grouping: `A = R I` on the six entries of the symmetric I, the upper
    /// triangle of `A Rᵀ`, and the shift of origin through `g = h' + m p` and `p·(g + h')`.
    #[inline(always)]
    pub fn transformed_by(&self, a_m_b: &LPose<N>) -> LInertia<N> {
        let r = &a_m_b.rotation.m;
        let p = &a_m_b.translation;
        let m = self.mass;
        let h = a_m_b.rotation.mul_vec(&self.first_moment);
        let i = &self.rotational.m;
        let (i11, i12, i13, i22, i23, i33) = (i[0][0], i[0][1], i[0][2], i[1][1], i[1][2], i[2][2]);
        let a = |k: usize| {
            let (r1, r2, r3) = (r[k][0], r[k][1], r[k][2]);
            [
                r1 * i11 + r2 * i12 + r3 * i13,
                r1 * i12 + r2 * i22 + r3 * i23,
                r1 * i13 + r2 * i23 + r3 * i33,
            ]
        };
        let (a1, a2, a3) = (a(0), a(1), a(2));
        let g = h + p.scale(m);
        let gh = g + h;
        // nalgebra's dot of 3-vectors: (x + y) + z
        let diagonal = p.x * gh.x + p.y * gh.y + p.z * gh.z;
        let shift = |pi: L<N>, pj: L<N>, gi: L<N>, hj: L<N>| gi * pj + pi * hj;
        // row k of A times row l of R: entry (k, l) of A Rᵀ
        let ar = |a: &[L<N>; 3], l: usize| a[0] * r[l][0] + a[1] * r[l][1] + a[2] * r[l][2];
        let xx = ar(&a1, 0) - shift(p.x, p.x, g.x, h.x) + diagonal;
        let yy = ar(&a2, 1) - shift(p.y, p.y, g.y, h.y) + diagonal;
        let zz = ar(&a3, 2) - shift(p.z, p.z, g.z, h.z) + diagonal;
        let xy = ar(&a1, 1) - shift(p.x, p.y, g.x, h.y);
        let xz = ar(&a1, 2) - shift(p.x, p.z, g.x, h.z);
        let yz = ar(&a2, 2) - shift(p.y, p.z, g.y, h.z);
        LInertia {
            mass: m,
            first_moment: g,
            rotational: M3 {
                m: [[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]],
            },
        }
    }

    /// `Inertia += Inertia`: mass, first moment and rotational inertia entry by entry.
    #[inline(always)]
    pub fn add_assign(&mut self, o: &LInertia<N>) {
        self.mass += o.mass;
        self.first_moment += o.first_moment;
        for r in 0..3 {
            for c in 0..3 {
                self.rotational.m[r][c] += o.rotational.m[r][c];
            }
        }
    }

    /// `Inertia::mul_motion`: `[m v − h × ω; I ω + h × v]`.
    #[inline(always)]
    pub fn mul_motion(&self, v: &LMotion<N>) -> LForce<N> {
        LForce::new(
            v.linear.scale(self.mass) - self.first_moment.cross(&v.angular),
            self.rotational.mul_vec(&v.angular) + self.first_moment.cross(&v.linear),
        )
    }
}

/// A 6-vector of lanes.
#[derive(Clone, Copy, Debug)]
pub struct V6<const N: usize>(pub [L<N>; 6]);

impl<const N: usize> V6<N> {
    #[inline(always)]
    pub fn zero() -> Self {
        V6([L::zero(); 6])
    }

    /// nalgebra's `dot` of 6-vectors: from `+0`, the six products added in order.
    #[inline(always)]
    pub fn dot(&self, b: &V6<N>) -> L<N> {
        let mut res = L::zero();
        for k in 0..6 {
            res += self.0[k] * b.0[k];
        }
        res
    }

    /// `self * s`, each entry.
    #[inline(always)]
    pub fn scale(&self, s: L<N>) -> V6<N> {
        V6(six!(k => self.0[k] * s))
    }
}

impl<const N: usize> Add for V6<N> {
    type Output = V6<N>;
    #[inline(always)]
    fn add(self, o: V6<N>) -> V6<N> {
        V6(six!(k => self.0[k] + o.0[k]))
    }
}

impl<const N: usize> AddAssign for V6<N> {
    #[inline(always)]
    fn add_assign(&mut self, o: V6<N>) {
        for k in 0..6 {
            self.0[k] += o.0[k];
        }
    }
}

/// A 6×6 matrix of lanes, `m[row][column]` (ABA's articulated inertias).
#[derive(Clone, Copy, Debug)]
pub struct M6<const N: usize>(pub [[L<N>; 6]; 6]);

impl<const N: usize> M6<N> {
    #[inline(always)]
    pub fn zero() -> Self {
        M6([[L::zero(); 6]; 6])
    }

    /// `Inertia::to_matrix` in every lane, with its operations: `I₃ · m` (the zeros of I₃
    /// times m), `−ĥ` (the negated zeros of ĥ are −0), `ĥ`, the rotational inertia, zeros
    /// elsewhere.
    #[inline(always)]
    pub fn from_inertia(inertia: &LInertia<N>) -> Self {
        let (m, h) = (inertia.mass, &inertia.first_moment);
        let (zero, one) = (L::zero(), L::splat(1.0));
        let skew = [[zero, -h.z, h.y], [h.z, zero, -h.x], [-h.y, h.x, zero]];
        let mut out = M6::zero();
        for r in 0..3 {
            for c in 0..3 {
                out.0[r][c] = if r == c { one } else { zero } * m;
                out.0[r][c + 3] = -skew[r][c];
                out.0[r + 3][c] = skew[r][c];
                out.0[r + 3][c + 3] = inertia.rotational.m[r][c];
            }
        }
        out
    }

    /// Column `c`.
    #[inline(always)]
    pub fn column(&self, c: usize) -> V6<N> {
        V6(six!(r => self.0[r][c]))
    }

    /// `A x` as nalgebra's `gemv`: `y_r = A_r0 x₀`, then `+ A_rj x_j` for j = 1..6.
    #[inline(always)]
    pub fn mul_vec(&self, x: &V6<N>) -> V6<N> {
        V6(six!(r => row_dot(&self.0[r], &x.0)))
    }
}

/// `a₀ b₀`, then `+ a_j b_j` for j = 1..6 (a row of nalgebra's `gemv`; no leading zero).
#[inline(always)]
fn row_dot<const N: usize>(a: &[L<N>; 6], b: &[L<N>; 6]) -> L<N> {
    let mut y = a[0] * b[0];
    for j in 1..6 {
        y = a[j] * b[j] + y;
    }
    y
}

impl<const N: usize> AddAssign for M6<N> {
    #[inline(always)]
    fn add_assign(&mut self, o: M6<N>) {
        for r in 0..6 {
            for c in 0..6 {
                self.0[r][c] += o.0[r][c];
            }
        }
    }
}
