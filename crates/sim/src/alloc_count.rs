//! A counting global allocator: how the zero-allocation contract of every hot path is proved.
//! `rbd-sim bench` installs it to report the allocations inside its timed loops, and the
//! allocation tests (the workspace's root `tests/allocations*.rs`, `crates/sim/tests/`) install
//! it to assert zero. It lives here, in the application crate that reports allocations at run
//! time, rather than in the library crates whose contract it checks: a library's public API
//! has no business exporting a global allocator. Install it in a binary or a test target and
//! read the calling thread's count around the code under test:
//!
//! ```
//! use rbd_sim::alloc_count::{CountingAllocator, allocations_in};
//!
//! #[global_allocator]
//! static GLOBAL: CountingAllocator = CountingAllocator;
//!
//! let (count, v) = allocations_in(|| vec![1.0_f64; 8]);
//! assert_eq!((count, v.len()), (1, 8));
//! ```
//!
//! Counts are per thread, so a test harness allocating on its other threads does not disturb
//! them. Without the allocator installed every count stays 0.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

/// The system allocator, counting each allocation and reallocation of the calling thread.
#[derive(Clone, Copy, Debug, Default)]
pub struct CountingAllocator;

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn count() {
    // `try_with`: the thread-local may be gone while a thread exits
    let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
}

// SAFETY: every call is forwarded unchanged to `System`; counting touches no allocated memory.
unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        unsafe { System.alloc(layout) }
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        count();
        unsafe { System.alloc_zeroed(layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
}

/// Allocations the calling thread has made so far (0 unless [`CountingAllocator`] is the
/// global allocator).
pub fn allocations() -> usize {
    ALLOCATIONS.with(Cell::get)
}

/// Runs `f` and returns the allocations it made on the calling thread, with its result.
pub fn allocations_in<R>(f: impl FnOnce() -> R) -> (usize, R) {
    let before = allocations();
    let result = f();
    (allocations() - before, result)
}
