//! Batch evaluation in SIMD lanes: N states side by side, every number of the recursion an
//! `[f64; N]` ([`algebra::L`]), every operation one vector instruction (4 lanes with AVX2, 8
//! with AVX-512, chosen at run time; 2 portable lanes otherwise).
//!
//! The lane recursions ([`rnea`], [`aba`], [`crba`], [`kinematics`]: FK, a frame's placement
//! and its Jacobian) mirror `rbd_core`'s and `rbd_jacobian`'s scalar ones operation for
//! operation — same products, same association of sums, nalgebra's product order, no fused
//! multiply-add — so **a lane result equals the one-state call bit for bit** and a batch
//! keeps the contract of the crate (identical to the loop of one-state calls at any thread
//! count and any SIMD level). They cover the models whose joints all have one coordinate
//! (revolute, continuous, prismatic; fixed joints are merged by the model build); a model with
//! a planar or floating joint runs state by state on the scalar path, as do external forces.
//!
//! A worker's chunk of B states runs in groups of N: the model's constants are broadcast into
//! the lane buffers ([`LaneData`]) once per call, then for each group the rows are transposed
//! into lanes, the lane recursion runs, the results are transposed back; the
//! last `B mod N` states run on the scalar path (equal bit for bit). A group in which some
//! state fails (an ABA pivot at or below the singular threshold) is evaluated again state by
//! state, so that the error names the state and the joint as the scalar call does.
//!
//! Why lanes of plain arrays inside `pulp`'s target-feature context, and not `pulp`'s (or
//! `wide`'s) vector types: the code is generic over the lane count with one set of operator
//! impls, LLVM turns each `[f64; N]` element loop into one vector instruction once the
//! function is compiled for AVX2 ([`pulp::x86::V3::vectorize`]) or AVX-512 (a
//! `#[target_feature]` function), and the same source compiled without target features is the
//! portable level that tests run anywhere. `docs/performance.md` has the measurements.

// one index over several lane arrays reads like the scalar code it mirrors
#![allow(clippy::needless_range_loop)]

pub(crate) mod aba;
pub(crate) mod algebra;
pub(crate) mod crba;
pub(crate) mod joint_poses;
pub(crate) mod kernels;
pub(crate) mod kinematics;
pub(crate) mod rnea;

use rbd_core::Model;

use crate::Workspace;
use crate::error::StateFailure;
use algebra::{L, LForce, LInertia, LMotion, LPose, M6, V3, V6};

/// The SIMD level batch calls evaluate states at (see [`crate::BatchData::set_simd`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SimdLevel {
    /// One state at a time on the scalar path (the one-state functions of `rbd-core`).
    Scalar,
    /// Two states per lane group, compiled for the baseline target (SSE2 on x86-64, NEON on
    /// AArch64): available everywhere.
    Portable,
    /// Four states per lane group in AVX2 registers (x86-64 with AVX2 and FMA, pulp's `V3`;
    /// the lanes use no FMA).
    Avx2,
    /// Eight states per lane group in AVX-512 registers (x86-64 with AVX-512F).
    Avx512,
}

impl SimdLevel {
    /// Every level, lowest first.
    pub const ALL: [SimdLevel; 4] = [
        SimdLevel::Scalar,
        SimdLevel::Portable,
        SimdLevel::Avx2,
        SimdLevel::Avx512,
    ];

    /// The highest level this CPU runs: AVX-512, else AVX2, else portable lanes.
    pub fn detect() -> SimdLevel {
        if SimdLevel::Avx512.is_available() {
            SimdLevel::Avx512
        } else if SimdLevel::Avx2.is_available() {
            SimdLevel::Avx2
        } else {
            SimdLevel::Portable
        }
    }

    /// Whether this CPU runs the level (checked at run time).
    pub fn is_available(self) -> bool {
        match self {
            SimdLevel::Scalar | SimdLevel::Portable => true,
            #[cfg(target_arch = "x86_64")]
            SimdLevel::Avx2 => pulp::x86::V3::is_available(),
            #[cfg(target_arch = "x86_64")]
            SimdLevel::Avx512 => std::arch::is_x86_feature_detected!("avx512f"),
            #[cfg(not(target_arch = "x86_64"))]
            SimdLevel::Avx2 | SimdLevel::Avx512 => false,
        }
    }

    /// States per lane group: 1, 2, 4 or 8.
    pub fn lanes(self) -> usize {
        match self {
            SimdLevel::Scalar => 1,
            SimdLevel::Portable => 2,
            SimdLevel::Avx2 => 4,
            SimdLevel::Avx512 => 8,
        }
    }

    /// The level's name: `scalar`, `portable`, `avx2`, `avx512`.
    pub fn name(self) -> &'static str {
        match self {
            SimdLevel::Scalar => "scalar",
            SimdLevel::Portable => "portable",
            SimdLevel::Avx2 => "avx2",
            SimdLevel::Avx512 => "avx512",
        }
    }

    /// The level named `name` (see [`SimdLevel::name`]).
    pub fn from_name(name: &str) -> Option<SimdLevel> {
        SimdLevel::ALL.into_iter().find(|l| l.name() == name)
    }
}

/// Whether the lane recursions cover `model`: every joint has one coordinate.
pub(crate) fn covers(model: &Model) -> bool {
    !model.has_multi_dof_joints()
}

/// The lane buffers of one worker for N states: the group's inputs and outputs (joint space,
/// one `L<N>` per coordinate) and the recursions' per-body quantities (body frames).
#[derive(Clone, Debug)]
pub(crate) struct LaneData<const N: usize> {
    pub(crate) q: Vec<L<N>>,
    pub(crate) v: Vec<L<N>>,
    pub(crate) a: Vec<L<N>>,
    pub(crate) tau: Vec<L<N>>,
    pub(crate) ddq: Vec<L<N>>,
    pub(crate) poses: Vec<LPose<N>>,
    pub(crate) velocities: Vec<LMotion<N>>,
    pub(crate) accelerations: Vec<LMotion<N>>,
    pub(crate) forces: Vec<LForce<N>>,
    pub(crate) bias_accelerations: Vec<LMotion<N>>,
    pub(crate) articulated: Vec<M6<N>>,
    /// The model's constants in every lane ([`LaneData::load_model`]): each body's spatial
    /// inertia (body frame),
    pub(crate) inertias: Vec<LInertia<N>>,
    /// each joint's placement in its parent body at q = 0 (`Model::joint_placement`),
    pub(crate) tree: Vec<LPose<N>>,
    /// each frame's placement in its body (`Frame::placement`),
    pub(crate) frames: Vec<LPose<N>>,
    /// each coordinate's rotor inertia (`Model::armature`), kg·m² or kg,
    pub(crate) armature: Vec<L<N>>,
    /// the lane sin/cos's constants (`joint_poses::SIN_COS`),
    pub(crate) sin_cos: [L<N>; 19],
    /// and the base's acceleration −g (world frame, m/s²), which makes gravity act on every
    /// body.
    pub(crate) minus_gravity: V3<N>,
    pub(crate) bias_forces: Vec<V6<N>>,
    pub(crate) aba_u: Vec<V6<N>>,
    pub(crate) aba_d: Vec<L<N>>,
    pub(crate) aba_torque: Vec<L<N>>,
    /// CRBA's composite inertias (body frames) and M (nv × nv, row-major).
    pub(crate) composite: Vec<LInertia<N>>,
    pub(crate) mass: Vec<L<N>>,
    /// Every body's world placement (FK; the base's stays the identity) and a frame's
    /// Jacobian (6 × nv, row-major).
    pub(crate) placements: Vec<LPose<N>>,
    pub(crate) jacobian: Vec<L<N>>,
    /// The rollouts' RK4 stages ([`crate::rollout`]), created by the first rollout.
    pub(crate) rk4: Option<Box<crate::rollout::LaneRk4<N>>>,
}

impl<const N: usize> LaneData<N> {
    fn new(model: &Model) -> Self {
        let (nb, nq, nv) = (model.nbodies(), model.nq(), model.nv());
        let pose = LPose::splat(&rbd_core::Pose::IDENTITY);
        LaneData {
            q: vec![L::zero(); nq],
            v: vec![L::zero(); nv],
            a: vec![L::zero(); nv],
            tau: vec![L::zero(); nv],
            ddq: vec![L::zero(); nv],
            poses: vec![pose; nb],
            velocities: vec![LMotion::zero(); nb],
            accelerations: vec![LMotion::zero(); nb],
            forces: vec![LForce::zero(); nb],
            bias_accelerations: vec![LMotion::zero(); nb],
            articulated: vec![M6::zero(); nb],
            inertias: vec![LInertia::splat(&rbd_core::Inertia::ZERO); nb],
            tree: vec![pose; nb],
            frames: vec![pose; model.frames().len()],
            armature: vec![L::zero(); nv],
            minus_gravity: V3::zero(),
            sin_cos: joint_poses::SIN_COS.map(L::splat),
            bias_forces: vec![V6::zero(); nb],
            aba_u: vec![V6::zero(); nb],
            aba_d: vec![L::zero(); nb],
            aba_torque: vec![L::zero(); nb],
            composite: vec![LInertia::splat(&rbd_core::Inertia::ZERO); nb],
            mass: vec![L::zero(); nv * nv],
            placements: vec![pose; nb],
            jacobian: vec![L::zero(); 6 * nv],
            rk4: None,
        }
    }

    fn fits(&self, model: &Model) -> bool {
        self.q.len() == model.nq()
            && self.v.len() == model.nv()
            && self.poses.len() == model.nbodies()
            && self.frames.len() == model.frames().len()
    }

    /// Broadcasts `model`'s constants (inertias, joint and frame placements, rotor inertias,
    /// gravity) into every lane, in place. Run once per batch call and worker, before its
    /// first group: the lane recursions then read each constant as a vector, where a
    /// broadcast per group and use costs an instruction each; and the buffers, which only know
    /// the model's sizes, never hold another model's (or an earlier gravity's) constants.
    fn load_model(&mut self, model: &Model) {
        for i in 0..model.nbodies() {
            self.inertias[i] = LInertia::splat(model.inertia(i));
            self.tree[i] = LPose::splat(model.joint_placement(i));
        }
        for (lane, frame) in self.frames.iter_mut().zip(model.frames()) {
            *lane = LPose::splat(&frame.placement);
        }
        for (lane, armature) in self.armature.iter_mut().zip(model.armature()) {
            *lane = L::splat(*armature);
        }
        self.minus_gravity = -V3::splat(&model.gravity());
    }
}

/// One worker's lane buffers for each lane count, created by the first call at that count.
#[derive(Clone, Debug, Default)]
pub(crate) struct LaneSlots {
    one: Option<Box<LaneData<1>>>,
    two: Option<Box<LaneData<2>>>,
    four: Option<Box<LaneData<4>>>,
    eight: Option<Box<LaneData<8>>>,
}

/// The slot of [`LaneSlots`] for N lanes.
pub(crate) trait Slot<const N: usize> {
    fn slot(&mut self) -> &mut Option<Box<LaneData<N>>>;
}

impl Slot<1> for LaneSlots {
    fn slot(&mut self) -> &mut Option<Box<LaneData<1>>> {
        &mut self.one
    }
}
impl Slot<2> for LaneSlots {
    fn slot(&mut self) -> &mut Option<Box<LaneData<2>>> {
        &mut self.two
    }
}
impl Slot<4> for LaneSlots {
    fn slot(&mut self) -> &mut Option<Box<LaneData<4>>> {
        &mut self.four
    }
}
impl Slot<8> for LaneSlots {
    fn slot(&mut self) -> &mut Option<Box<LaneData<8>>> {
        &mut self.eight
    }
}

impl LaneSlots {
    /// The buffers for N lanes, created for `model` when missing or made for another model's
    /// sizes, with `model`'s constants loaded ([`LaneData::load_model`]).
    pub(crate) fn load<const N: usize>(&mut self, model: &Model) -> &mut LaneData<N>
    where
        LaneSlots: Slot<N>,
    {
        let slot = self.slot();
        if !slot.as_ref().is_some_and(|l| l.fits(model)) {
            *slot = Some(Box::new(LaneData::new(model)));
        }
        let lanes = slot.as_mut().expect("just created");
        lanes.load_model(model);
        lanes
    }

    /// The buffers [`LaneSlots::load`] prepared for N lanes in this call.
    #[inline(always)]
    pub(crate) fn get<const N: usize>(&mut self) -> &mut LaneData<N>
    where
        LaneSlots: Slot<N>,
    {
        self.slot().as_mut().expect("loaded by LaneSlots::load")
    }
}

/// Rows `l·width..(l + 1)·width` of `rows` (N states) into lane `l` of `dst[0..width]`.
///
/// By blocks of N coordinates: N contiguous loads (one vector each), then an N × N transpose
/// the compiler keeps in registers (unpacks and permutes); the last `width mod N`
/// coordinates one by one. Element by element throughout, the compiler had vectorised the
/// strided copy behind run-time overlap checks: 20 % of RNEA's instructions on a 7-DOF arm.
#[inline(always)]
pub(crate) fn gather<const N: usize>(rows: &[f64], width: usize, dst: &mut [L<N>]) {
    let (rows, dst) = (&rows[..N * width], &mut dst[..width]);
    let mut k = 0;
    while k + N <= width {
        let mut block = [[0.0; N]; N];
        for (l, b) in block.iter_mut().enumerate() {
            b.copy_from_slice(&rows[l * width + k..][..N]);
        }
        for (c, d) in dst[k..k + N].iter_mut().enumerate() {
            for l in 0..N {
                d.0[l] = block[l][c];
            }
        }
        k += N;
    }
    for (c, d) in dst[k..].iter_mut().enumerate() {
        for l in 0..N {
            d.0[l] = rows[l * width + k + c];
        }
    }
}

/// Lane `l` of `src[0..width]` into row `l` of `rows` (N states, row-major): [`gather`]'s
/// transpose the other way.
#[inline(always)]
pub(crate) fn scatter<const N: usize>(src: &[L<N>], width: usize, rows: &mut [f64]) {
    let (rows, src) = (&mut rows[..N * width], &src[..width]);
    let mut k = 0;
    while k + N <= width {
        let mut block = [[0.0; N]; N];
        for (l, b) in block.iter_mut().enumerate() {
            for c in 0..N {
                b[c] = src[k + c].0[l];
            }
        }
        for (l, b) in block.iter().enumerate() {
            rows[l * width + k..][..N].copy_from_slice(b);
        }
        k += N;
    }
    for (c, s) in src[k..].iter().enumerate() {
        for l in 0..N {
            rows[l * width + k + c] = s.0[l];
        }
    }
}

/// An algorithm evaluated on K input and M output rows per state, on the scalar path (one
/// state) or in lanes (N states).
pub(crate) trait Kernel<const K: usize, const M: usize>: Sync {
    /// The row widths of the inputs and the outputs.
    fn widths(&self) -> ([usize; K], [usize; M]);

    /// One state on the scalar path, with a worker's buffers.
    fn state(
        &self,
        worker: &mut Workspace,
        x: [&[f64]; K],
        y: [&mut [f64]; M],
    ) -> Result<(), StateFailure>;

    /// N states (`x`, `y`: N rows each) in lanes; `Err(())` when some state fails (then they
    /// are evaluated again by [`Kernel::state`], which names the failure).
    fn lanes<const N: usize>(
        &self,
        lanes: &mut LaneData<N>,
        x: [&[f64]; K],
        y: [&mut [f64]; M],
    ) -> Result<(), ()>;
}

#[allow(clippy::too_many_arguments)]
/// States `first..first + states` of the batch (`x`, `y`: their rows) with `worker`'s buffers,
/// at SIMD level `level`: groups of `level.lanes()` states in lanes, the rest state by state.
pub(crate) fn rows<const K: usize, const M: usize, R: Kernel<K, M>>(
    level: SimdLevel,
    model: &Model,
    kernel: &R,
    worker: &mut Workspace,
    first: usize,
    states: usize,
    x: [&[f64]; K],
    y: [&mut [f64]; M],
) -> Result<(), (usize, StateFailure)> {
    let job = Rows {
        model,
        kernel,
        worker,
        first,
        states,
        x,
        y,
    };
    if states < level.lanes() {
        // no whole group: every state on the scalar path, without entering a SIMD context
        // (a one-state call from Python pays for nothing it does not use)
        return job.run::<1>();
    }
    match level {
        SimdLevel::Scalar => job.run::<1>(),
        SimdLevel::Portable => job.run::<2>(),
        #[cfg(target_arch = "x86_64")]
        SimdLevel::Avx2 => match pulp::x86::V3::try_new() {
            Some(simd) => simd.vectorize(job),
            None => job.run::<1>(),
        },
        #[cfg(target_arch = "x86_64")]
        SimdLevel::Avx512 => {
            if std::arch::is_x86_feature_detected!("avx512f") {
                // SAFETY: the CPU has AVX-512F (checked on the line above).
                unsafe { job.avx512() }
            } else {
                job.run::<1>()
            }
        }
        #[cfg(not(target_arch = "x86_64"))]
        SimdLevel::Avx2 | SimdLevel::Avx512 => job.run::<1>(),
    }
}

/// The arguments of [`rows`], run by [`Rows::run`] at one lane count.
struct Rows<'a, 'w, const K: usize, const M: usize, R> {
    model: &'a Model,
    kernel: &'a R,
    worker: &'w mut Workspace,
    first: usize,
    states: usize,
    x: [&'a [f64]; K],
    y: [&'a mut [f64]; M],
}

impl<const K: usize, const M: usize, R: Kernel<K, M>> Rows<'_, '_, K, M, R> {
    /// Groups of N states in lanes, then the remainder state by state (N = 1: every state).
    #[inline(always)]
    fn run<const N: usize>(self) -> Result<(), (usize, StateFailure)>
    where
        LaneSlots: Slot<N>,
    {
        let Rows {
            model,
            kernel,
            worker,
            first,
            states,
            x,
            mut y,
        } = self;
        let (in_w, out_w) = kernel.widths();
        let mut s = 0;
        if N > 1 && states >= N {
            // once per call: this call's model's constants into the lanes
            worker.lanes.load::<N>(model);
            while s + N <= states {
                let xs = std::array::from_fn(|k| &x[k][s * in_w[k]..(s + N) * in_w[k]]);
                let ys = sub_rows(&mut y, &out_w, s, N);
                let lanes = worker.lanes.get::<N>();
                if kernel.lanes::<N>(lanes, xs, ys).is_err() {
                    // a state of the group fails: the scalar call names it
                    for t in s..s + N {
                        one(kernel, worker, &x, &mut y, &in_w, &out_w, t)
                            .map_err(|e| (first + t, e))?;
                    }
                }
                s += N;
            }
        }
        for t in s..states {
            one(kernel, worker, &x, &mut y, &in_w, &out_w, t).map_err(|e| (first + t, e))?;
        }
        Ok(())
    }

    /// [`Rows::run`] with 8 lanes, compiled for AVX-512F.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx512f")]
    unsafe fn avx512(self) -> Result<(), (usize, StateFailure)> {
        self.run::<8>()
    }
}

impl<const K: usize, const M: usize, R: Kernel<K, M>> pulp::NullaryFnOnce
    for Rows<'_, '_, K, M, R>
{
    type Output = Result<(), (usize, StateFailure)>;

    /// Four lanes, inside pulp's AVX2 context.
    #[inline(always)]
    fn call(self) -> Self::Output {
        self.run::<4>()
    }
}

/// State `t` (of the chunk) on the scalar path.
#[inline(always)]
fn one<const K: usize, const M: usize, R: Kernel<K, M>>(
    kernel: &R,
    worker: &mut Workspace,
    x: &[&[f64]; K],
    y: &mut [&mut [f64]; M],
    in_w: &[usize; K],
    out_w: &[usize; M],
    t: usize,
) -> Result<(), StateFailure> {
    let xs = std::array::from_fn(|k| &x[k][t * in_w[k]..(t + 1) * in_w[k]]);
    kernel.state(worker, xs, sub_rows(y, out_w, t, 1))
}

/// Rows `first..first + count` of every output.
#[inline(always)]
fn sub_rows<'y, const M: usize>(
    y: &'y mut [&mut [f64]; M],
    widths: &[usize; M],
    first: usize,
    count: usize,
) -> [&'y mut [f64]; M] {
    let mut it = y.iter_mut().zip(widths);
    std::array::from_fn(|_| {
        let (row, w) = it.next().expect("M outputs");
        &mut row[first * w..(first + count) * w]
    })
}
