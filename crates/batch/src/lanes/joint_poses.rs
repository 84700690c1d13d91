//! Every joint's pose at N configurations at once: the lane form of `rbd_core`'s joint-pose
//! pass (`sincos.rs`, then `JointKind::pose` per joint), for the one-coordinate kinds.

use rbd_core::{JointKind, Model};

use super::LaneData;
use super::algebra::{L, LPose, M3};

/// |x| above which the scalar reduction hands over to `f64::sin_cos` (`rbd_core::sincos`).
const REDUCTION_LIMIT: f64 = 1e5;

// The constants of `rbd_core::sincos`, digit for digit (Cephes `sin.c`).
#[allow(clippy::excessive_precision)]
const P1: f64 = 1.570_796_251_296_997_070_31;
#[allow(clippy::excessive_precision)]
const P2: f64 = 7.549_789_415_861_596_353_35e-8;
#[allow(clippy::excessive_precision)]
const P3: f64 = 5.390_302_858_158_119_052_90e-15;
const ROUNDER: f64 = 6_755_399_441_055_744.0;

/// The constants of [`sin_cos`], in the order it reads them: 2/π, the rounder, the three
/// parts of π/2, the six sine and six cosine coefficients (the sign of each Horner step folded
/// in as the scalar code does: subtract where it subtracts), 1 and ½.
#[allow(clippy::excessive_precision)]
pub(crate) const SIN_COS: [f64; 19] = [
    std::f64::consts::FRAC_2_PI,
    ROUNDER,
    P1,
    P2,
    P3,
    1.589_623_015_765_465_680_60e-10,
    2.505_074_776_285_780_728_66e-8,
    2.755_731_362_138_572_452_13e-6,
    1.984_126_982_958_953_859_96e-4,
    8.333_333_333_322_118_588_78e-3,
    1.666_666_666_666_663_072_95e-1,
    -1.135_853_652_138_768_173_00e-11,
    2.087_570_084_197_473_167_78e-9,
    2.755_731_417_929_673_881_12e-7,
    2.480_158_728_885_170_453_48e-5,
    1.388_888_888_887_305_641_16e-3,
    4.166_666_666_666_659_292_18e-2,
    1.0,
    0.5,
];

/// sin and cos of every lane of `x`, as `rbd_core::sincos::sin_cos_into` computes them for
/// each state: the branch-free Cephes reduction and polynomials, then `f64::sin_cos` for a
/// lane that is NaN or beyond ±1e5 rad (per lane, as the scalar pass does per angle). `k` is
/// [`SIN_COS`] in every lane (`LaneData::sin_cos`): read from memory, each is an operand of
/// the instruction that uses it, where a constant of the code cost a broadcast per use.
#[inline(always)]
pub fn sin_cos<const N: usize>(x: L<N>, k: &[L<N>; 19]) -> (L<N>, L<N>) {
    let shifted = x * k[0] + k[1];
    let quadrant = bits(shifted);
    let j = shifted - k[1];
    let r = ((x - j * k[2]) - j * k[3]) - j * k[4];
    let z = r * r;
    let sin_poly = k[5];
    let sin_poly = sin_poly * z - k[6];
    let sin_poly = sin_poly * z + k[7];
    let sin_poly = sin_poly * z - k[8];
    let sin_poly = sin_poly * z + k[9];
    let sin_poly = sin_poly * z - k[10];
    let sin_r = r + r * z * sin_poly;
    let cos_poly = k[11];
    let cos_poly = cos_poly * z + k[12];
    let cos_poly = cos_poly * z - k[13];
    let cos_poly = cos_poly * z + k[14];
    let cos_poly = cos_poly * z - k[15];
    let cos_poly = cos_poly * z + k[16];
    let cos_r = k[17] - k[18] * z + z * z * cos_poly;
    // quadrant j mod 4: (sin, cos) = (s, c), (c, −s), (−s, −c), (−c, s): on the bits, with
    // masks instead of branches so that the compiler keeps every lane in one vector register
    // (a per-lane `if` made it spill the vectors and read them back lane by lane)
    let (sin_bits, cos_bits) = (bits(sin_r), bits(cos_r));
    let (mut sin, mut cos) = ([0.0; N], [0.0; N]);
    for k in 0..N {
        let odd = 0u64.wrapping_sub(quadrant[k] & 1);
        let s = (cos_bits[k] & odd) | (sin_bits[k] & !odd);
        let c = (sin_bits[k] & odd) | (cos_bits[k] & !odd);
        let sin_sign = (quadrant[k] & 2) << 62;
        let cos_sign = (quadrant[k].wrapping_add(1) & 2) << 62;
        sin[k] = f64::from_bits(s ^ sin_sign);
        cos[k] = f64::from_bits(c ^ cos_sign);
    }
    // rare: large or non-finite angles, lane by lane (`!(|x| ≤ limit)` is true for NaN; one
    // vector compare for the group, where a test per lane cost a branch each)
    let mut rare = false;
    #[allow(clippy::neg_cmp_op_on_partial_ord)] // the negation is what makes NaN count
    for k in 0..N {
        rare |= !(x.0[k].abs() <= REDUCTION_LIMIT);
    }
    if rare {
        for k in 0..N {
            if x.0[k].is_nan() || x.0[k].abs() > REDUCTION_LIMIT {
                (sin[k], cos[k]) = x.0[k].sin_cos();
            }
        }
    }
    (L(sin), L(cos))
}

/// The bits of every lane.
#[inline(always)]
fn bits<const N: usize>(x: L<N>) -> [u64; N] {
    let mut out = [0; N];
    for k in 0..N {
        out[k] = x.0[k].to_bits();
    }
    out
}

/// `parent_M_body` of every body at the lane configurations `lanes.q`, into `lanes.poses`
/// (`JointKind::pose` of the one-coordinate kinds, lane by lane).
#[inline(always)]
pub fn update<const N: usize>(model: &Model, lanes: &mut LaneData<N>) {
    for i in model.bodies() {
        let q = lanes.q[model.idx_q(i)];
        lanes.poses[i] = pose(model.joint_kind(i), q, &lanes.tree[i], &lanes.sin_cos);
    }
}

/// `parent_M_body` of a one-coordinate joint of kind `kind` at `q`, placed at `tree` in its
/// parent at q = 0 (the joint placement, broadcast once per call by `LaneData::load_model`).
#[inline(always)]
pub fn pose<const N: usize>(
    kind: JointKind,
    q: L<N>,
    tree: &LPose<N>,
    sin_cos_constants: &[L<N>; 19],
) -> LPose<N> {
    match kind {
        JointKind::Prismatic => {
            // X_T Tz(q): the rotation stays, the origin moves along the third column
            let r = tree.rotation;
            LPose {
                rotation: r,
                translation: tree.translation + r.column(2).scale(q),
            }
        }
        _ => {
            // R Rz(q): the first two columns turn, the third (the axis) stays
            let (s, c) = sin_cos(q, sin_cos_constants);
            let r = &tree.rotation.m;
            let row = |k: usize| {
                [
                    r[k][0] * c + r[k][1] * s,
                    r[k][1] * c - r[k][0] * s,
                    r[k][2],
                ]
            };
            LPose {
                rotation: M3 {
                    m: [row(0), row(1), row(2)],
                },
                translation: tree.translation,
            }
        }
    }
}
