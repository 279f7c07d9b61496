//! The batch functions never touch the heap: a counting global allocator (the same as in
//! `allocations.rs`; a test binary has one global allocator, so the file carries its own copy) sees
//! zero allocations in `fk_batch`, `jacobian_batch` and `fk_and_jacobian_batch`, f64 and f32, for
//! lengths with and without a partial last chunk, including the first call (the run-time CPU
//! dispatch).

#![allow(unsafe_code)]

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use kin_core::Chain;
use nalgebra::{IsometryMatrix3, RealField, SMatrix};

struct Counting;

thread_local! {
    /// Allocations made by this thread (each test thread counts its own).
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

// SAFETY: every call is forwarded unchanged to `System`, which upholds the `GlobalAlloc` contract;
// the counter is a const-initialised thread-local `Cell`, whose access never allocates.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
        // SAFETY: forwarded with the caller's layout.
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: `ptr` came from `System.alloc` with this layout.
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let _ = ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
        // SAFETY: forwarded unchanged.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// The number of allocations `f` makes on this thread.
fn allocations<R>(f: impl FnOnce() -> R) -> (usize, R) {
    let before = ALLOCATIONS.with(Cell::get);
    let r = std::hint::black_box(f());
    (ALLOCATIONS.with(Cell::get) - before, r)
}

fn batch<T: RealField + Copy, const N: usize>(name: &str, chain: &Chain<T, N>) {
    for len in [0, 1, 7, 17, 100] {
        let qs = kin_bench::configurations(chain, len);
        let mut poses = vec![IsometryMatrix3::identity(); len];
        let mut js = vec![SMatrix::<T, 6, N>::zeros(); len];
        assert_eq!(allocations(|| chain.fk_batch(&qs, &mut poses)).0, 0, "{name} fk_batch, {len}");
        assert_eq!(allocations(|| chain.jacobian_batch(&qs, &mut js)).0, 0, "{name} jacobian_batch, {len}");
        assert_eq!(allocations(|| chain.fk_and_jacobian_batch(&qs, &mut poses, &mut js)).0, 0, "{name} both, {len}");
        // A refused call does not allocate either.
        assert_eq!(allocations(|| chain.fk_batch(&qs, &mut poses[..len / 2]).is_err()), (0, len > 0), "{name} error");
    }
}

#[test]
fn batch_functions_do_not_allocate() {
    // The counter sees allocations (so a zero below means none).
    assert_eq!(allocations(|| vec![1u8; 3]).0, 1);
    batch("panda f64", &kin_robots::panda::<f64>());
    batch("panda f32", &kin_robots::panda::<f32>());
    batch("ur5 f64", &kin_robots::ur5::<f64>());
    batch("excavator f32", &kin_robots::excavator::<f32>());
}
