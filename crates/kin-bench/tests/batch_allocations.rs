//! The batch functions never touch the heap: the counting global allocator of
//! `counting/mod.rs` sees
//! zero allocations in `fk_batch`, `jacobian_batch` and `fk_and_jacobian_batch`, f64 and f32, for
//! lengths with and without a partial last chunk, including the first call (the run-time CPU
//! dispatch).

mod counting;

use counting::allocations;
use kin_core::Chain;
use nalgebra::{IsometryMatrix3, RealField, SMatrix};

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
