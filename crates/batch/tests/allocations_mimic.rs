//! The mimic batch functions (`rbd_batch::mimic`) allocate nothing once each worker holds its
//! copy of the reduction (the first call makes it), on one thread; and a batch equals the loop
//! of one-state calls bit for bit at 1, 2 and 3 threads. One test in this binary, so that no
//! other test thread's allocations are counted.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use rbd_batch::{BatchData, ReferenceFrame, mimic};
use rbd_core::{MimicReduction, Model};
use rbd_test_support::fixtures::robot;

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

/// Every mimic batch function once on (q, v, a), results concatenated into `out` (sized
/// before); returns the allocations counted meanwhile.
fn run(
    model: &Model,
    r: &MimicReduction,
    data: &mut BatchData,
    (q, v, a): (&[f64], &[f64], &[f64]),
    out: &mut [f64],
) -> usize {
    let (b, n) = (v.len() / r.nv(), r.nv());
    let tip = model.frames().len() - 1;
    let before = ALLOCATIONS.load(Ordering::SeqCst);
    let (o, rest) = out.split_at_mut(b * n);
    mimic::rnea(model, r, data, q, v, a, o).unwrap();
    let (o, rest) = rest.split_at_mut(b * n);
    mimic::nonlinear_effects(model, r, data, q, v, o).unwrap();
    let (o, rest) = rest.split_at_mut(b * n);
    mimic::gravity_torque(model, r, data, q, o).unwrap();
    let (o, rest) = rest.split_at_mut(b * n * n);
    mimic::crba(model, r, data, q, o).unwrap();
    let (o, rest) = rest.split_at_mut(b * n);
    mimic::forward_dynamics(model, r, data, q, v, a, o).unwrap();
    let (o, rest) = rest.split_at_mut(b);
    mimic::kinetic_energy(model, r, data, q, v, o).unwrap();
    let (o, rest) = rest.split_at_mut(b);
    mimic::potential_energy(model, r, data, q, o).unwrap();
    let (t, rest) = rest.split_at_mut(3 * b);
    let (rot, mut rest) = rest.split_at_mut(9 * b);
    mimic::frame_placement(model, r, data, q, tip, t, rot).unwrap();
    for reference in [
        ReferenceFrame::LocalWorldAligned,
        ReferenceFrame::World,
        ReferenceFrame::Local,
    ] {
        let (o, more) = rest.split_at_mut(b * 6 * n);
        mimic::frame_jacobian(model, r, data, q, tip, reference, o).unwrap();
        let (o, more) = more.split_at_mut(b * 6);
        mimic::frame_jdot_qdot(model, r, data, q, v, tip, reference, o).unwrap();
        rest = more;
    }
    ALLOCATIONS.load(Ordering::SeqCst) - before
}

#[test]
fn mimic_batches_allocate_nothing_and_equal_the_loop() {
    let model = robot("panda.urdf");
    let r = MimicReduction::new(&model).unwrap();
    let n = r.nv();
    assert_eq!(
        n,
        model.nv() - 1,
        "the Panda's second finger follows the first"
    );
    let b = 9;
    // a deterministic spread of states in the fingers' range and the arm's
    let q: Vec<f64> = (0..b * n)
        .map(|k| {
            let x = ((k * 37 % 101) as f64) / 101.0;
            if k % n == n - 1 {
                0.04 * x
            } else {
                3.0 * x - 1.5
            }
        })
        .collect();
    let v: Vec<f64> = (0..b * n)
        .map(|k| ((k * 53 % 97) as f64) / 30.0 - 1.6)
        .collect();
    let a: Vec<f64> = (0..b * n)
        .map(|k| ((k * 29 % 89) as f64) / 25.0 - 1.8)
        .collect();
    let size = b * (6 * n + n * n + 14) + 3 * b * (6 * n + 6);
    let mut loop_out = vec![0.0; size];
    // the loop: one state at a time, concatenated by function as the batch writes them
    let mut one = vec![0.0; size / b];
    let mut data = BatchData::new(&model);
    let mut per_state = Vec::with_capacity(b);
    for s in 0..b {
        let rows = |x: &[f64]| x[s * n..(s + 1) * n].to_vec();
        run(
            &model,
            &r,
            &mut data,
            (&rows(&q), &rows(&v), &rows(&a)),
            &mut one,
        );
        per_state.push(one.clone());
    }
    // interleave: each function's block holds its B rows in state order
    let widths = [n, n, n, n * n, n, 1, 1, 3, 9, 6 * n, 6, 6 * n, 6, 6 * n, 6];
    let (mut at_loop, mut at_one) = (0, 0);
    for w in widths {
        for (s, state) in per_state.iter().enumerate() {
            loop_out[at_loop + s * w..at_loop + (s + 1) * w]
                .copy_from_slice(&state[at_one..at_one + w]);
        }
        at_loop += b * w;
        at_one += w;
    }
    let mut batch_out = vec![0.0; size];
    for threads in [1, 2, 3] {
        let mut data = BatchData::new(&model).with_threads(threads).unwrap();
        run(&model, &r, &mut data, (&q, &v, &a), &mut batch_out);
        assert_eq!(
            batch_out, loop_out,
            "{threads} threads: batch = loop bit for bit"
        );
        let again = run(&model, &r, &mut data, (&q, &v, &a), &mut batch_out);
        if threads == 1 || cfg!(not(feature = "parallel")) {
            assert_eq!(
                again, 0,
                "{threads} threads: allocations after the first call"
            );
        }
    }
}
