//! Order statistics of timings.

/// The `p`-quantile (`0 <= p <= 1`) of `sorted` (ascending), by the nearest-rank rule; `NaN` if empty.
///
/// ```
/// let xs = [1.0, 2.0, 3.0, 4.0, 100.0];
/// assert_eq!(kin_bench::stats::quantile(&xs, 0.5), 3.0);
/// assert_eq!(kin_bench::stats::quantile(&xs, 0.99), 100.0);
/// ```
pub fn quantile(sorted: &[f64], p: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let rank = (p * sorted.len() as f64).ceil() as usize;
    sorted[rank.clamp(1, sorted.len()) - 1]
}

/// The arithmetic mean; `NaN` if empty.
///
/// ```
/// assert_eq!(kin_bench::stats::mean(&[1.0, 2.0, 6.0]), 3.0);
/// ```
pub fn mean(xs: &[f64]) -> f64 {
    xs.iter().sum::<f64>() / xs.len() as f64
}

/// The median of unsorted values; `NaN` if empty.
///
/// ```
/// assert_eq!(kin_bench::stats::median(vec![5.0, 1.0, 3.0]), 3.0);
/// ```
pub fn median(mut xs: Vec<f64>) -> f64 {
    xs.sort_by(f64::total_cmp);
    quantile(&xs, 0.5)
}
