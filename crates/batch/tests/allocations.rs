//! A batch call allocates nothing per state: once the workers' buffers exist, a call on one
//! thread allocates nothing at all, and a call split over rayon's pool (`parallel`) no more
//! for 1000 states than for 4. One test in this binary, so that no other test thread's
//! allocations are counted.

mod common;

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use rbd_batch::{BatchData, ReferenceFrame, SimdLevel};
use rbd_core::Model;

/// The system allocator, counting every allocation and reallocation of every thread (the
/// approach of `rbd_sim::alloc_count`, counted globally so that rayon's workers count too).
struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

// SAFETY: every call is forwarded unchanged to `System`; counting touches no allocated memory.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Every batch function on the first `b` states, with output buffers sized for them.
struct Call {
    q: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    fext: Vec<f64>,
    out: Vec<f64>,
    rotation: Vec<f64>,
    /// The regressor's (B, nv, 10 n) and the CoM's velocity and acceleration.
    regressor: Vec<f64>,
    com_rates: Vec<f64>,
    /// The rollouts' torques (B, 2, nv), references (B, 2, nq), gains and trajectories.
    rollout: Vec<f64>,
    q_ref: Vec<f64>,
    gains: Vec<f64>,
    trajectories: Vec<f64>,
}

impl Call {
    fn new(model: &Model, b: usize) -> Self {
        let (q, v, a) = common::states(model, b, 7);
        let nv = model.nv();
        let fext = (0..b * 6 * model.joints().len())
            .map(|k| (k % 11) as f64 - 5.0)
            .collect();
        // each state's reference at both steps: its own start
        let nq = model.nq();
        let q_ref = (0..2 * b)
            .flat_map(|s| q[(s / 2) * nq..][..nq].to_vec())
            .collect();
        Call {
            q,
            v,
            a,
            fext,
            out: vec![0.0; b * (6 * nv + nv * nv + 12)],
            rotation: vec![0.0; 9 * b],
            regressor: vec![0.0; b * nv * 10 * (model.nbodies() - 1)],
            com_rates: vec![0.0; 6 * b],
            rollout: (0..2 * b * nv).map(|k| 0.1 * (k % 5) as f64).collect(),
            q_ref,
            gains: (0..nv * nv)
                .map(|k| if k % (nv + 1) == 0 { 0.1 } else { 0.0 })
                .collect(),
            trajectories: vec![0.0; b * 3 * (model.nq() + 2 * nv)],
        }
    }

    /// Each function once; returns the allocations counted meanwhile.
    fn run(&mut self, model: &Model, data: &mut BatchData) -> usize {
        let b = self.q.len() / model.nq();
        let nv = model.nv();
        let (q, v, a) = (&self.q[..], &self.v[..], &self.a[..]);
        let out = &mut self.out;
        let tip = model.frames().len() - 1;
        let before = ALLOCATIONS.load(Ordering::SeqCst);
        rbd_batch::rnea(model, data, q, v, a, &mut out[..b * nv]).unwrap();
        rbd_batch::nonlinear_effects(model, data, q, v, &mut out[..b * nv]).unwrap();
        rbd_batch::gravity_torque(model, data, q, &mut out[..b * nv]).unwrap();
        rbd_batch::crba(model, data, q, &mut out[..b * nv * nv]).unwrap();
        rbd_batch::aba(model, data, q, v, a, &mut out[..b * nv]).unwrap();
        rbd_batch::minverse(model, data, q, &mut out[..b * nv * nv]).unwrap();
        let fext = &self.fext[..];
        rbd_batch::rnea_with_forces(model, data, q, v, a, fext, &mut out[..b * nv]).unwrap();
        rbd_batch::nonlinear_effects_with_forces(model, data, q, v, fext, &mut out[..b * nv])
            .unwrap();
        rbd_batch::aba_with_forces(model, data, q, v, a, fext, &mut out[..b * nv]).unwrap();
        rbd_batch::coriolis_matrix(model, data, q, v, &mut out[..b * nv * nv]).unwrap();
        rbd_batch::kinetic_energy(model, data, q, v, &mut out[..b]).unwrap();
        rbd_batch::potential_energy(model, data, q, &mut out[..b]).unwrap();
        let (translation, rotation) = (&mut out[..3 * b], &mut self.rotation[..]);
        rbd_batch::frame_placement(model, data, q, tip, translation, rotation).unwrap();
        for reference in [
            ReferenceFrame::LocalWorldAligned,
            ReferenceFrame::World,
            ReferenceFrame::Local,
        ] {
            rbd_batch::frame_jacobian(model, data, q, tip, reference, &mut out[..b * 6 * nv])
                .unwrap();
            rbd_batch::frame_jdot_qdot(model, data, q, v, tip, reference, &mut out[..b * 6])
                .unwrap();
        }
        rbd_batch::center_of_mass(model, data, q, &mut out[..3 * b]).unwrap();
        let (vc, ac) = self.com_rates.split_at_mut(3 * b);
        rbd_batch::center_of_mass_motion(model, data, q, v, a, &mut out[..3 * b], vc, ac).unwrap();
        rbd_batch::center_of_mass_jacobian(model, data, q, &mut out[..b * 3 * nv]).unwrap();
        rbd_batch::centroidal_momentum(model, data, q, v, &mut out[..b * 6]).unwrap();
        rbd_batch::centroidal_momentum_matrix(model, data, q, &mut out[..b * 6 * nv]).unwrap();
        rbd_batch::centroidal_momentum_matrix_dot(model, data, q, v, &mut out[..b * 6 * nv])
            .unwrap();
        rbd_batch::joint_torque_regressor(model, data, q, v, a, &mut self.regressor).unwrap();
        // rollouts of 2 steps: torques a (B, 1, nv) twice over, references q and v
        let (nq, steps) = (model.nq(), 2);
        let tau: &[f64] = &self.rollout[..b * steps * nv];
        let (traj, rest) = self.trajectories.split_at_mut(b * (steps + 1) * nq);
        let (vel, applied) = rest.split_at_mut(b * (steps + 1) * nv);
        rbd_batch::rollout(model, data, q, v, tau, 1e-3, traj, vel).unwrap();
        let law = rbd_batch::Feedback {
            q_ref: &self.q_ref,
            v_ref: tau,
            kp: &self.gains,
            kd: &self.gains,
        };
        let applied = &mut applied[..b * steps * nv];
        rbd_batch::rollout_feedback(model, data, q, v, tau, &law, 1e-3, traj, vel, applied)
            .unwrap();
        ALLOCATIONS.load(Ordering::SeqCst) - before
    }
}

#[test]
fn a_batch_allocates_nothing_per_state() {
    for model in common::models() {
        let (mut small, mut big) = (Call::new(&model, 4), Call::new(&model, 1000));
        // every SIMD level this machine runs: the lane kernels (RNEA, N, g, ABA, CRBA, frame
        // placement and Jacobian, rollouts) and the scalar path
        let levels = SimdLevel::ALL.into_iter().filter(|l| l.is_available());
        for (level, threads) in levels.flat_map(|l| [1, 2, 3].map(|t| (l, t))) {
            let mut data = BatchData::new(&model)
                .with_threads(threads)
                .and_then(|d| d.with_simd(level))
                .unwrap();
            // the first calls create the workers' buffers (and, with rayon, its pool)
            small.run(&model, &mut data);
            big.run(&model, &mut data);
            let (few, many) = (small.run(&model, &mut data), big.run(&model, &mut data));
            if threads == 1 || cfg!(not(feature = "parallel")) {
                assert_eq!(
                    (few, many),
                    (0, 0),
                    "'{}', {threads} threads, {}",
                    model.name(),
                    level.name()
                );
            } else {
                // rayon may allocate per call (a block of its injector queue now and then),
                // never per state
                assert!(
                    many <= few + 1,
                    "'{}', {threads} threads, {}: {few} then {many} allocations",
                    model.name(),
                    level.name()
                );
            }
        }
    }
}
