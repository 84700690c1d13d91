//! Joint blocks: the nv×nv pivot of a joint with several velocity coordinates (a planar joint,
//! a free flyer) in the articulated-body recursions — ABA, the O(n) solvers — in fixed-size
//! 6×6 storage (nv ≤ 6), allocation-free.
//!
//! S selects rows of I₆ ([`JointKind::subspace_rows`]), so with the articulated inertia `Iᴬ`
//! (6×6, body frame, `[linear; angular]`):
//!
//! - `U = Iᴬ S` is the columns of `Iᴬ` at those rows: [`columns`], in columns `0..nv`,
//! - `D = Sᵀ Iᴬ S + diag(armature)` the nv×nv sub-block at those rows and columns, plus the
//!   rotors', inverted by Cholesky: [`inverse`], in rows and columns `0..nv`,
//! - `Sᵀ f` the entries at those rows ([`select`]) and `S x` the scatter back ([`expand`]).
//!
//! Everything outside the first nv rows (columns) is zero, so the 6×6 products
//! `U D⁻¹ Uᵀ`, `U D⁻¹ u` and `D⁻¹ (u − Uᵀ a)` are the nv-sized ones. The one-coordinate kinds
//! keep their scalar pivots in the algorithms (`U` one column, `D` a number).

use nalgebra::{Matrix6, Vector6};

use crate::joint::JointKind;

/// `U = Iᴬ S` (6 × nv, in columns `0..nv` of the result, the others zero) for the articulated
/// inertia `ia` (body frame): the columns of `ia` at the kind's subspace rows.
#[inline]
pub fn columns(kind: JointKind, ia: &Matrix6<f64>) -> Matrix6<f64> {
    let mut u = Matrix6::zeros();
    for k in 0..kind.nv() {
        u.set_column(k, &ia.column(kind.subspace_row(k)));
    }
    u
}

/// `D⁻¹ = (Sᵀ Iᴬ S + diag(armature))⁻¹` (nv × nv, in rows and columns `0..nv` of the result,
/// the others zero) by Cholesky, for the articulated inertia `ia` (body frame) and the rotor
/// inertia of each of the joint's velocity coordinates (`armature`, length nv).
///
/// `Err(pivot)` with the smallest squared Cholesky pivot (kg or kg·m²) when `D` is not
/// positive definite or that pivot is at or below `singular` (round-off, not inertia: see
/// [`crate::Data::aba_singular_pivot`]).
#[inline]
pub fn inverse(
    kind: JointKind,
    ia: &Matrix6<f64>,
    armature: &[f64],
    singular: f64,
) -> Result<Matrix6<f64>, f64> {
    let nv = kind.nv();
    // D in the leading nv×nv block, the identity below it so that the 6×6 factorisation is
    // that of D alone
    let mut d = Matrix6::identity();
    for a in 0..nv {
        for b in 0..nv {
            d[(a, b)] = ia[(kind.subspace_row(a), kind.subspace_row(b))];
        }
        d[(a, a)] += armature[a];
    }
    invert(d, nv, singular)
}

/// The inverse of an nv×nv pivot `d` held in the leading block of a 6×6 whose other entries
/// are the identity's (so that the 6×6 Cholesky factorisation is that of the block alone), in
/// rows and columns `0..nv` of the result (the others zero); the errors of [`inverse`]. Also
/// the pivot of M⁻¹'s recursion ([`crate::minverse()`]), whose D is formed in world
/// coordinates.
#[inline]
pub fn invert(d: Matrix6<f64>, nv: usize, singular: f64) -> Result<Matrix6<f64>, f64> {
    let smallest = |d: &Matrix6<f64>| (0..nv).map(|k| d[(k, k)]).fold(f64::INFINITY, f64::min);
    let Some(cholesky) = d.cholesky() else {
        return Err(smallest(&d));
    };
    let pivot = smallest(cholesky.l_dirty());
    if pivot * pivot <= singular {
        return Err(pivot * pivot);
    }
    let mut d_inv = cholesky.inverse();
    for k in nv..6 {
        d_inv.set_column(k, &Vector6::zeros());
        d_inv.set_row(k, &Vector6::zeros().transpose());
    }
    Ok(d_inv)
}

/// `Sᵀ f`: the entries of the body-frame 6-vector `f` at the kind's subspace rows, in entries
/// `0..nv` of the result (the others zero).
#[inline]
pub fn select(kind: JointKind, f: &Vector6<f64>) -> Vector6<f64> {
    let mut out = Vector6::zeros();
    for k in 0..kind.nv() {
        out[k] = f[kind.subspace_row(k)];
    }
    out
}

/// `S x`: entries `0..nv` of `x` scattered to the kind's subspace rows (a body-frame 6-vector).
#[inline]
pub fn expand(kind: JointKind, x: &Vector6<f64>) -> Vector6<f64> {
    let mut out = Vector6::zeros();
    for k in 0..kind.nv() {
        out[kind.subspace_row(k)] = x[k];
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The padded 6×6 products equal the nv-sized ones built from S explicitly.
    #[test]
    fn padded_block_matches_explicit_subspace() {
        let a = Matrix6::from_fn(|r, c| ((r * 7 + c * 3) % 11) as f64 / 11.0 - 0.4);
        let ia = a * a.transpose() + Matrix6::identity();
        for kind in [JointKind::Planar, JointKind::FreeFlyer] {
            let nv = kind.nv();
            let s = nalgebra::DMatrix::from_fn(6, nv, |r, c| {
                if kind.subspace_row(c) == r { 1.0 } else { 0.0 }
            });
            let ia_d = nalgebra::DMatrix::from_fn(6, 6, |r, c| ia[(r, c)]);
            let armature: Vec<f64> = (0..nv).map(|k| 0.1 * k as f64).collect();
            let d = s.transpose() * &ia_d * &s
                + nalgebra::DMatrix::from_diagonal(&nalgebra::DVector::from_column_slice(
                    &armature,
                ));
            let d_inv = d.try_inverse().unwrap();
            let got = inverse(kind, &ia, &armature, 0.0).unwrap();
            let u = columns(kind, &ia);
            for r in 0..6 {
                for c in 0..6 {
                    let want = if r < nv && c < nv { d_inv[(r, c)] } else { 0.0 };
                    assert!((got[(r, c)] - want).abs() < 1e-12);
                }
            }
            let reduced = ia - u * got * u.transpose();
            let want = &ia_d - &ia_d * &s * &d_inv * s.transpose() * &ia_d;
            assert!(
                (nalgebra::DMatrix::from_fn(6, 6, |r, c| reduced[(r, c)]) - want).norm() < 1e-12
            );
            let f = Vector6::new(1.0, -2.0, 3.0, 0.5, -0.25, 4.0);
            let sel = select(kind, &f);
            let want = s.transpose() * nalgebra::DVector::from_column_slice(f.as_slice());
            assert!((0..nv).all(|k| sel[k] == want[k]) && (nv..6).all(|k| sel[k] == 0.0));
            let back = expand(kind, &sel);
            let want = &s * s.transpose() * nalgebra::DVector::from_column_slice(f.as_slice());
            assert!((0..6).all(|r| back[r] == want[r]));
        }
    }

    /// A block without inertia along the joint's motion is refused with its pivot.
    #[test]
    fn singular_block_is_refused() {
        let ia = Matrix6::from_diagonal(&Vector6::new(1.0, 1.0, 1.0, 0.0, 1.0, 1.0));
        assert!(inverse(JointKind::FreeFlyer, &ia, &[0.0; 6], 1e-12).is_err());
        // the planar rows [0, 1, 5] miss the zero entry
        assert!(inverse(JointKind::Planar, &ia, &[0.0; 3], 1e-12).is_ok());
    }
}
