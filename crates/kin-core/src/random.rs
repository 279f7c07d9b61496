//! The one deterministic generator kin draws configurations with.

/// SplitMix64 (G. L. Steele, D. Lea and C. H. Flood, *Fast splittable pseudorandom number generators*,
/// OOPSLA 2014): a 64-bit state advanced by a constant and mixed by two multiply-xorshift rounds. Small,
/// fast, `no_std`, and plenty for drawing seeds and sample configurations; not for cryptography.
///
/// The same seed gives the same sequence on every platform, so whatever is drawn with it
/// ([`Chain::random_configuration`](crate::Chain::random_configuration), the restarts of `kin_ik`, the
/// benchmark sets) is reproducible.
///
/// ```
/// use kin_core::SplitMix64;
///
/// let (mut a, mut b) = (SplitMix64::new(7), SplitMix64::new(7));
/// let x = a.next_f64();
/// assert!((0.0..1.0).contains(&x) && x == b.next_f64());
/// // The first output for seed 0.
/// assert_eq!(SplitMix64::new(0).next_u64(), 0xE220_A839_7B1D_CDAF);
/// ```
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// A generator started from `seed`.
    pub const fn new(seed: u64) -> Self {
        SplitMix64(seed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// A uniform number in `[0, 1)`: the top 53 bits of [`SplitMix64::next_u64`] over `2^53`.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
}
