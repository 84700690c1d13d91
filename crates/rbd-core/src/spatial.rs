//! Spatial algebra on fixed-size nalgebra types: rigid transforms, motion and force vectors,
//! spatial inertias.
//!
//! Conventions (Featherstone's RBDA, Pinocchio's storage):
//! - A [`Pose`] `a_M_b` is the placement of frame *b* in frame *a*: `rotation` maps *b*
//!   coordinates to *a* coordinates and `translation` is *b*'s origin in *a* coordinates.
//!   [`Pose::act_motion`] maps a motion vector from *b* to *a* coordinates, the inverse maps back.
//! - A [`Motion`] (twist, spatial velocity or acceleration) has a `linear` part, the velocity of
//!   the body point at the frame origin, and an `angular` part. A [`Force`] (wrench) has a
//!   `linear` part (force) and an `angular` part (moment about the frame origin).
//! - A [`Inertia`] stores mass `m`, first moment `h = m c` (c: centre of mass) and the
//!   rotational inertia about the frame origin, so that summing two inertias in the same frame
//!   is a plain sum of fields.
//!
//! Operations on poses, motions, forces and inertias are written out on 3-vectors and 3×3
//! blocks. The one place general 6×6 products remain is ABA's articulated inertias, which are
//! not rigid-body inertias and are kept as `Matrix6` ([`Inertia::to_matrix`],
//! [`Pose::force_matrix`]); `docs/performance.md` says why that is fast enough.

use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

/// Skew-symmetric cross-product matrix: `skew(a) * b = a × b`.
#[inline]
pub fn skew(a: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -a.z, a.y, a.z, 0.0, -a.x, -a.y, a.x, 0.0)
}

/// Rigid transform `a_M_b`: placement of frame *b* relative to frame *a* (rotation, then
/// translation in metres).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pose {
    /// Rotation matrix mapping *b* coordinates to *a* coordinates.
    pub rotation: Matrix3<f64>,
    /// Origin of *b* expressed in *a* coordinates, metres.
    pub translation: Vector3<f64>,
}

impl Default for Pose {
    fn default() -> Self {
        Self::IDENTITY
    }
}

impl Pose {
    /// The identity transform.
    pub const IDENTITY: Pose = Pose {
        rotation: Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0),
        translation: Vector3::new(0.0, 0.0, 0.0),
    };

    /// A transform from its rotation matrix and translation (metres).
    pub fn new(rotation: Matrix3<f64>, translation: Vector3<f64>) -> Self {
        Self {
            rotation,
            translation,
        }
    }

    /// URDF `<origin xyz rpy>`: rotation `Rz(yaw) Ry(pitch) Rx(roll)` (fixed axes), then translation.
    pub fn from_xyz_rpy(xyz: [f64; 3], rpy: [f64; 3]) -> Self {
        let rotation = *nalgebra::Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]).matrix();
        Self::new(rotation, Vector3::from(xyz))
    }

    /// Composition `a_M_c = a_M_b * b_M_c`.
    #[inline]
    pub fn compose(&self, b_m_c: &Pose) -> Pose {
        Pose {
            rotation: self.rotation * b_m_c.rotation,
            translation: self.translation + self.rotation * b_m_c.translation,
        }
    }

    /// The inverse transform `b_M_a`.
    #[inline]
    pub fn inverse(&self) -> Pose {
        let rt = self.rotation.transpose();
        Pose {
            rotation: rt,
            translation: -(rt * self.translation),
        }
    }

    /// The 6×6 matrix mapping `[linear; angular]` force vectors from *b* to *a* coordinates;
    /// its transpose maps motion vectors from *a* to *b*.
    pub fn force_matrix(&self) -> Matrix6<f64> {
        let mut x = Matrix6::zeros();
        x.fixed_view_mut::<3, 3>(0, 0).copy_from(&self.rotation);
        x.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.rotation);
        x.fixed_view_mut::<3, 3>(3, 0)
            .copy_from(&(skew(&self.translation) * self.rotation));
        x
    }

    /// `X I Xᵀ` with `X` = [`force_matrix`](Self::force_matrix): a spatial inertia
    /// (motion → force, `[linear; angular]`, symmetric; an articulated-body inertia or a rigid
    /// one) from *b* coordinates to *a* coordinates, by its 3×3 blocks instead of two dense
    /// 6×6 products (≈ 280 flops against 864). With `I = [[A, B], [Bᵀ, C]]`,
    /// `X = [[I₃, 0], [p̂, I₃]] diag(R, R)`: rotate each block (`A' = R A Rᵀ`, likewise B', C'),
    /// then move the origin by p, `[[A', B' − A'p̂], [·ᵀ, C' + p̂B' − B'ᵀp̂ − p̂A'p̂]]`, every
    /// product with p̂ a cross product per column or row.
    pub fn act_inertia_matrix(&self, inertia: &Matrix6<f64>) -> Matrix6<f64> {
        let r = &self.rotation;
        let rotated = |row: usize, col: usize| {
            let block: Matrix3<f64> = inertia.fixed_view::<3, 3>(row, col).into_owned();
            r * (block * r.transpose())
        };
        let (a, b, c) = (rotated(0, 0), rotated(0, 3), rotated(3, 3));
        let p = &self.translation;
        // p̂ M: p × each column; M p̂: each row × p (row_i(M p̂) = −(p̂ row_iᵀ)ᵀ)
        let skew_times = |m: &Matrix3<f64>| {
            Matrix3::from_columns(&[
                p.cross(&m.column(0)),
                p.cross(&m.column(1)),
                p.cross(&m.column(2)),
            ])
        };
        let times_skew = |m: &Matrix3<f64>| {
            let rows = [0, 1, 2].map(|i| m.row(i).transpose().cross(p).transpose());
            Matrix3::from_rows(&rows)
        };
        let a_p = times_skew(&a);
        let b_moved = b - a_p;
        // C' + p̂B' − B'ᵀp̂ − p̂A'p̂ = C' + p̂(B' − A'p̂) + (p̂B')ᵀ
        let c_moved = c + skew_times(&b_moved) + skew_times(&b).transpose();
        let mut out = Matrix6::zeros();
        out.fixed_view_mut::<3, 3>(0, 0).copy_from(&a);
        out.fixed_view_mut::<3, 3>(0, 3).copy_from(&b_moved);
        out.fixed_view_mut::<3, 3>(3, 0)
            .copy_from(&b_moved.transpose());
        out.fixed_view_mut::<3, 3>(3, 3).copy_from(&c_moved);
        out
    }

    /// Maps a point from *b* coordinates to *a* coordinates.
    #[inline]
    pub fn act_point(&self, p: &Vector3<f64>) -> Vector3<f64> {
        self.rotation * p + self.translation
    }

    /// Maps a motion vector from *b* coordinates to *a* coordinates.
    #[inline]
    pub fn act_motion(&self, m: &Motion) -> Motion {
        let angular = self.rotation * m.angular;
        let linear = self.rotation * m.linear + self.translation.cross(&angular);
        Motion { linear, angular }
    }

    /// Maps a motion vector from *a* coordinates to *b* coordinates.
    #[inline]
    pub fn inv_act_motion(&self, m: &Motion) -> Motion {
        let rt = self.rotation.transpose();
        Motion {
            linear: rt * (m.linear - self.translation.cross(&m.angular)),
            angular: rt * m.angular,
        }
    }

    /// Maps a force vector from *b* coordinates to *a* coordinates.
    #[inline]
    pub fn act_force(&self, f: &Force) -> Force {
        let linear = self.rotation * f.linear;
        let angular = self.rotation * f.angular + self.translation.cross(&linear);
        Force { linear, angular }
    }

    /// Maps a force vector from *a* coordinates to *b* coordinates.
    #[inline]
    pub fn inv_act_force(&self, f: &Force) -> Force {
        let rt = self.rotation.transpose();
        Force {
            linear: rt * f.linear,
            angular: rt * (f.angular - self.translation.cross(&f.linear)),
        }
    }
}

/// The vector-space part of a spatial vector type with `linear` and `angular` parts: `ZERO`,
/// `new`, `scale`, the `[linear; angular]` 6-vector conversions, `+`, `-` and `+=`.
macro_rules! spatial_vector {
    ($name:ident, $what:literal) => {
        impl $name {
            #[doc = concat!("The zero ", $what, ".")]
            pub const ZERO: $name = $name {
                linear: Vector3::new(0.0, 0.0, 0.0),
                angular: Vector3::new(0.0, 0.0, 0.0),
            };

            #[doc = concat!("A ", $what, " from its linear and angular parts.")]
            pub fn new(linear: Vector3<f64>, angular: Vector3<f64>) -> Self {
                Self { linear, angular }
            }

            /// `self * s` for a scalar `s`.
            #[inline]
            pub fn scale(&self, s: f64) -> $name {
                $name {
                    linear: self.linear * s,
                    angular: self.angular * s,
                }
            }

            /// `[linear; angular]` as a 6-vector.
            #[inline]
            pub fn to_vector6(&self) -> Vector6<f64> {
                Vector6::new(
                    self.linear.x,
                    self.linear.y,
                    self.linear.z,
                    self.angular.x,
                    self.angular.y,
                    self.angular.z,
                )
            }

            /// From a `[linear; angular]` 6-vector.
            #[inline]
            pub fn from_vector6(v: &Vector6<f64>) -> $name {
                $name {
                    linear: v.fixed_rows::<3>(0).into_owned(),
                    angular: v.fixed_rows::<3>(3).into_owned(),
                }
            }
        }

        impl std::ops::Add for $name {
            type Output = $name;
            #[inline]
            fn add(self, o: $name) -> $name {
                $name {
                    linear: self.linear + o.linear,
                    angular: self.angular + o.angular,
                }
            }
        }

        impl std::ops::Sub for $name {
            type Output = $name;
            #[inline]
            fn sub(self, o: $name) -> $name {
                $name {
                    linear: self.linear - o.linear,
                    angular: self.angular - o.angular,
                }
            }
        }

        impl std::ops::AddAssign for $name {
            #[inline]
            fn add_assign(&mut self, o: $name) {
                self.linear += o.linear;
                self.angular += o.angular;
            }
        }
    };
}

/// Spatial motion vector: `linear` (m/s or m/s², velocity of the point at the frame origin) and
/// `angular` (rad/s or rad/s²).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Motion {
    /// Linear part.
    pub linear: Vector3<f64>,
    /// Angular part.
    pub angular: Vector3<f64>,
}

spatial_vector!(Motion, "motion");

impl Motion {
    /// Motion cross product `self ×ₘ m` (the derivative of `m` moving with velocity `self`).
    #[inline]
    pub fn cross_motion(&self, m: &Motion) -> Motion {
        Motion {
            linear: self.angular.cross(&m.linear) + self.linear.cross(&m.angular),
            angular: self.angular.cross(&m.angular),
        }
    }

    /// Force cross product `self ×* f`.
    #[inline]
    pub fn cross_force(&self, f: &Force) -> Force {
        Force {
            linear: self.angular.cross(&f.linear),
            angular: self.angular.cross(&f.angular) + self.linear.cross(&f.linear),
        }
    }

    /// Power pairing `self · f` (W when `self` is a velocity and `f` a wrench).
    #[inline]
    pub fn dot(&self, f: &Force) -> f64 {
        self.linear.dot(&f.linear) + self.angular.dot(&f.angular)
    }

    /// `[linear; angular]` as an array.
    pub fn to_array(&self) -> [f64; 6] {
        [
            self.linear.x,
            self.linear.y,
            self.linear.z,
            self.angular.x,
            self.angular.y,
            self.angular.z,
        ]
    }
}

/// Spatial force vector (wrench): `linear` force in N and `angular` moment about the frame
/// origin in N·m.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Force {
    /// Force, N.
    pub linear: Vector3<f64>,
    /// Moment about the frame origin, N·m.
    pub angular: Vector3<f64>,
}

spatial_vector!(Force, "force");

/// Spatial inertia of a rigid body in some frame: mass (kg), first moment `h = m c` (kg·m) and
/// rotational inertia about the frame origin (kg·m²).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Inertia {
    /// Mass, kg.
    pub mass: f64,
    /// First mass moment `m c`, kg·m, with `c` the centre of mass in this frame.
    pub first_moment: Vector3<f64>,
    /// Rotational inertia about the frame origin (not the centre of mass), kg·m².
    pub rotational: Matrix3<f64>,
}

impl Default for Inertia {
    fn default() -> Self {
        Self::ZERO
    }
}

impl Inertia {
    /// A massless body.
    pub const ZERO: Inertia = Inertia {
        mass: 0.0,
        first_moment: Vector3::new(0.0, 0.0, 0.0),
        rotational: Matrix3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    };

    /// Inertia from mass `m`, centre of mass `com` and the rotational inertia `inertia_com` about
    /// the centre of mass, all in this frame's axes.
    pub fn from_com(mass: f64, com: Vector3<f64>, inertia_com: Matrix3<f64>) -> Self {
        let c = skew(&com);
        Self {
            mass,
            first_moment: com * mass,
            rotational: inertia_com - c * c * mass,
        }
    }

    /// Centre of mass in this frame, metres (origin for a massless body).
    pub fn com(&self) -> Vector3<f64> {
        if self.mass > 0.0 {
            self.first_moment / self.mass
        } else {
            Vector3::zeros()
        }
    }

    /// Rotational inertia about the centre of mass, kg·m².
    pub fn inertia_about_com(&self) -> Matrix3<f64> {
        let c = skew(&self.com());
        self.rotational + c * c * self.mass
    }

    /// Momentum `I v` of a body moving with spatial velocity `v` (or the force `I a`).
    #[inline]
    pub fn mul_motion(&self, v: &Motion) -> Force {
        Force {
            linear: v.linear * self.mass - self.first_moment.cross(&v.angular),
            angular: self.rotational * v.angular + self.first_moment.cross(&v.linear),
        }
    }

    /// This inertia expressed in frame *a*, given `a_M_b` with `self` in frame *b*.
    ///
    /// With `h' = R h` and `[a]×[b]× = b aᵀ − (a·b) I`, the rotational inertia about the new
    /// origin is `R I Rᵀ − m [p]×² − [p]×[h']× − [h']×[p]×`
    /// `= R I Rᵀ − m (p pᵀ − |p|² I) − (h' pᵀ + p h'ᵀ − 2 (p·h') I)`.
    #[inline(always)]
    pub fn transformed_by(&self, a_m_b: &Pose) -> Inertia {
        let r = &*a_m_b.rotation;
        let p = &a_m_b.translation;
        let m = self.mass;
        let h = a_m_b.rotation * self.first_moment;
        // R I Rᵀ written out on the six independent entries of the symmetric I: A = R I (27
        // products), then the upper triangle of A Rᵀ (18 products)
        let i = &*self.rotational;
        let (i11, i12, i13, i22, i23, i33) = (i.m11, i.m12, i.m13, i.m22, i.m23, i.m33);
        let a = |r1: f64, r2: f64, r3: f64| {
            (
                r1 * i11 + r2 * i12 + r3 * i13,
                r1 * i12 + r2 * i22 + r3 * i23,
                r1 * i13 + r2 * i23 + r3 * i33,
            )
        };
        let (a11, a12, a13) = a(r.m11, r.m12, r.m13);
        let (a21, a22, a23) = a(r.m21, r.m22, r.m23);
        let (a31, a32, a33) = a(r.m31, r.m32, r.m33);
        // With g = h' + m p (the new first moment), m pᵢpⱼ + h'ᵢpⱼ + pᵢh'ⱼ = gᵢpⱼ + pᵢh'ⱼ and
        // m |p|² + 2 p·h' = p·(g + h'): the shift of origin in 12 products instead of 24.
        let g = h + p * m;
        let diagonal = p.dot(&(g + h));
        let shift = |pi: f64, pj: f64, gi: f64, hj: f64| gi * pj + pi * hj;
        let (px, py, pz) = (p.x, p.y, p.z);
        let (gx, gy, gz) = (g.x, g.y, g.z);
        let (hx, hy, hz) = (h.x, h.y, h.z);
        let xx = a11 * r.m11 + a12 * r.m12 + a13 * r.m13 - shift(px, px, gx, hx) + diagonal;
        let yy = a21 * r.m21 + a22 * r.m22 + a23 * r.m23 - shift(py, py, gy, hy) + diagonal;
        let zz = a31 * r.m31 + a32 * r.m32 + a33 * r.m33 - shift(pz, pz, gz, hz) + diagonal;
        let xy = a11 * r.m21 + a12 * r.m22 + a13 * r.m23 - shift(px, py, gx, hy);
        let xz = a11 * r.m31 + a12 * r.m32 + a13 * r.m33 - shift(px, pz, gx, hz);
        let yz = a21 * r.m31 + a22 * r.m32 + a23 * r.m33 - shift(py, pz, gy, hz);
        Inertia {
            mass: m,
            first_moment: g,
            rotational: Matrix3::new(xx, xy, xz, xy, yy, yz, xz, yz, zz),
        }
    }

    /// The 10 inertial parameters of this inertia, in Pinocchio's `toDynamicParameters` order:
    /// `[m, m cx, m cy, m cz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz]` (kg, kg·m, kg·m²), the rotational
    /// inertia about this frame's origin, everything in this frame's axes. Linear in the
    /// inertia: the joint-torque regressor is linear in these ([`crate::regressor`]).
    pub fn to_dynamic_parameters(&self) -> [f64; 10] {
        let (h, i) = (&self.first_moment, &self.rotational);
        [
            self.mass, h.x, h.y, h.z, i.m11, i.m12, i.m22, i.m13, i.m23, i.m33,
        ]
    }

    /// The inertia of 10 parameters in the order of
    /// [`to_dynamic_parameters`](Self::to_dynamic_parameters) (Pinocchio's
    /// `Inertia::FromDynamicParameters`); the rotational inertia is about this frame's origin.
    pub fn from_dynamic_parameters(p: &[f64; 10]) -> Inertia {
        Inertia {
            mass: p[0],
            first_moment: Vector3::new(p[1], p[2], p[3]),
            rotational: Matrix3::new(p[4], p[5], p[7], p[5], p[6], p[8], p[7], p[8], p[9]),
        }
    }

    /// The 6×6 matrix of this inertia in `[linear; angular]` order: `f = I v`.
    pub fn to_matrix(&self) -> Matrix6<f64> {
        let mut m = Matrix6::zeros();
        let h = skew(&self.first_moment);
        m.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(Matrix3::identity() * self.mass));
        m.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-h));
        m.fixed_view_mut::<3, 3>(3, 0).copy_from(&h);
        m.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.rotational);
        m
    }
}

impl std::ops::Add for Inertia {
    type Output = Inertia;
    #[inline]
    fn add(self, o: Inertia) -> Inertia {
        Inertia {
            mass: self.mass + o.mass,
            first_moment: self.first_moment + o.first_moment,
            rotational: self.rotational + o.rotational,
        }
    }
}

impl std::ops::AddAssign for Inertia {
    #[inline]
    fn add_assign(&mut self, o: Inertia) {
        self.mass += o.mass;
        self.first_moment += o.first_moment;
        self.rotational += o.rotational;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn pose() -> Pose {
        Pose::from_xyz_rpy([0.3, -0.2, 0.5], [0.4, -1.1, 2.0])
    }

    #[test]
    fn inertia_matrix_by_blocks_equals_the_dense_product() {
        // a symmetric articulated-like inertia (not rigid: no structure beyond symmetry)
        let m = Matrix6::from_fn(|r, c| ((r * 7 + c * 3) % 11) as f64 * 0.1 - 0.4);
        let inertia = m * m.transpose() + Matrix6::identity();
        for p in [
            pose(),
            Pose::from_xyz_rpy([-1.5, 0.7, 2.2], [-2.9, 0.3, -0.8]),
        ] {
            let x = p.force_matrix();
            let dense = x * inertia * x.transpose();
            let blocks = p.act_inertia_matrix(&inertia);
            assert!(
                (blocks - dense).amax() < 1e-13 * dense.amax(),
                "{blocks} vs {dense}"
            );
            assert!((blocks - blocks.transpose()).amax() < 1e-13 * dense.amax());
        }
    }

    #[test]
    fn inverse_undoes_compose() {
        let p = pose();
        let id = p.compose(&p.inverse());
        assert!((id.rotation - Matrix3::identity()).norm() < 1e-14);
        assert!(id.translation.norm() < 1e-14);
    }

    #[test]
    fn power_is_frame_invariant() {
        let p = pose();
        let v = Motion::new(Vector3::new(1.0, 2.0, 3.0), Vector3::new(-0.5, 0.1, 0.7));
        let f = Force::new(Vector3::new(0.2, -1.0, 0.4), Vector3::new(3.0, 0.0, -2.0));
        let before = v.dot(&f);
        let after = p.act_motion(&v).dot(&p.act_force(&f));
        assert!((before - after).abs() < 1e-12);
        let back = p.inv_act_motion(&p.act_motion(&v));
        assert!((back - v).linear.norm() + (back - v).angular.norm() < 1e-14);
        let back = p.inv_act_force(&p.act_force(&f));
        assert!((back - f).linear.norm() + (back - f).angular.norm() < 1e-14);
    }

    #[test]
    fn transformed_inertia_gives_transformed_momentum() {
        let p = pose();
        let i = Inertia::from_com(
            2.5,
            Vector3::new(0.1, 0.2, -0.3),
            Matrix3::new(0.3, 0.01, 0.02, 0.01, 0.4, 0.03, 0.02, 0.03, 0.5),
        );
        let v = Motion::new(Vector3::new(1.0, 2.0, 3.0), Vector3::new(-0.5, 0.1, 0.7));
        let direct = p.act_force(&i.mul_motion(&v));
        let via = i.transformed_by(&p).mul_motion(&p.act_motion(&v));
        assert!((direct - via).linear.norm() + (direct - via).angular.norm() < 1e-12);
        let back = i.transformed_by(&p).transformed_by(&p.inverse());
        assert!((back.rotational - i.rotational).norm() < 1e-12);
        assert!((back.inertia_about_com() - i.inertia_about_com()).norm() < 1e-12);
    }

    #[test]
    fn cross_products_are_dual() {
        // (v ×ₘ m) · f = −m · (v ×* f)
        let v = Motion::new(Vector3::new(1.0, 2.0, 3.0), Vector3::new(-0.5, 0.1, 0.7));
        let m = Motion::new(Vector3::new(0.3, -0.2, 0.9), Vector3::new(1.5, -0.4, 0.2));
        let f = Force::new(Vector3::new(0.2, -1.0, 0.4), Vector3::new(3.0, 0.0, -2.0));
        let lhs = v.cross_motion(&m).dot(&f);
        let rhs = -m.dot(&v.cross_force(&f));
        assert!((lhs - rhs).abs() < 1e-12);
    }
}
