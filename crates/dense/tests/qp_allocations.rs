//! A counting global allocator proves that `DualActiveSet::solve` allocates nothing once the
//! solver is built, whatever the outcome.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

use faer::Mat;
use rbd_dense::qp::{DualActiveSet, QpProblem, QpStatus};

struct Counting;

static ALLOCATIONS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        ALLOCATIONS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

#[test]
fn solving_allocates_nothing() {
    assert!({
        let before = ALLOCATIONS.load(Ordering::SeqCst);
        drop(std::hint::black_box(vec![0u8; 16]));
        ALLOCATIONS.load(Ordering::SeqCst) > before
    });
    let n = 7;
    let h = Mat::from_fn(n, n, |i, j| if i == j { 2.0 + i as f64 } else { 0.1 });
    let g: Vec<f64> = (0..n).map(|i| (i as f64 - 3.0) * 2.0).collect();
    let a = Mat::from_fn(2, n, |i, j| ((i + 2 * j) % 3) as f64 - 1.0);
    let b = vec![0.3, -0.2];
    // box bounds |x| ≤ 0.2 as 14 rows, and one infeasible pair in a second problem
    let c = Mat::from_fn(2 * n, n, |i, j| {
        if i % n == j {
            if i < n { 1.0 } else { -1.0 }
        } else {
            0.0
        }
    });
    let d = vec![0.2; 2 * n];
    let mut d_infeasible = d.clone();
    d_infeasible[0] = -0.5;
    let mut solver = DualActiveSet::new(n, 2, 2 * n);
    let mut count = |d: &[f64]| {
        let problem = QpProblem {
            hessian: h.as_ref(),
            gradient: &g,
            eq_matrix: a.as_ref(),
            eq_rhs: &b,
            ineq_matrix: c.as_ref(),
            ineq_rhs: d,
        };
        let before = ALLOCATIONS.load(Ordering::SeqCst);
        let status = solver.solve(&problem);
        (status, ALLOCATIONS.load(Ordering::SeqCst) - before)
    };
    assert_eq!(count(&d), (QpStatus::Solved, 0));
    assert_eq!(count(&d_infeasible), (QpStatus::Infeasible, 0));
}
