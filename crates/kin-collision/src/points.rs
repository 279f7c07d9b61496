//! Point clouds and their broadphase: a uniform grid of cells, each listing its points.
//!
//! The points are sorted by cell (a counting sort), so a cell's points lie side by side and a query
//! reads a few short runs of memory. A ball query visits the cells that its bounding box overlaps,
//! skips those whose box lies farther than the query radius, answers at once from a non-empty cell
//! that lies wholly inside the ball, and tests every point of the other cells exactly: no point
//! within the radius is ever missed. The nearest-point query visits shells of cells around the query
//! point, nearest first, and stops when the next shell cannot hold a nearer point.

use nalgebra::Point3;

/// A point cloud: a ball of one `radius` at every point (world frame, metres), with its grid.
#[derive(Debug, Clone)]
pub struct PointCloud {
    /// The points in the caller's order.
    points: Vec<Point3<f64>>,
    radius: f64,
    /// The points sorted by cell, each with its index in `points`.
    sorted: Vec<([f64; 3], u32)>,
    /// `sorted[start[c]..start[c + 1]]` are the points of cell `c`.
    start: Vec<u32>,
    /// The grid's lowest corner, its cell size and its cells along x, y, z.
    lo: [f64; 3],
    hi: [f64; 3],
    cell: f64,
    dims: [usize; 3],
}

impl PartialEq for PointCloud {
    /// Clouds are equal when their points and radius are (the grid follows from them).
    fn eq(&self, other: &Self) -> bool {
        self.points == other.points && self.radius == other.radius
    }
}

impl PointCloud {
    /// A cloud over finite `points` (the caller checks), with its grid: cubic cells, about one cell per
    /// four points, at most 2^24 cells.
    pub(crate) fn new(points: Vec<Point3<f64>>, radius: f64) -> Self {
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        for p in &points {
            for k in 0..3 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
        }
        if points.is_empty() {
            (lo, hi) = ([0.0; 3], [0.0; 3]);
        }
        let n = points.len().max(1) as f64;
        let ext: Vec<f64> = (0..3).map(|k| hi[k] - lo[k]).collect();
        let span = ext.iter().cloned().fold(0.0, f64::max).max(1e-9);
        // Volume of the box with flat sides thickened to a 1/1000 of the largest side.
        let vol: f64 = ext.iter().map(|e| e.max(span * 1e-3)).product();
        let mut cell = (vol / n).cbrt().max(span / 256.0);
        let cells = |c: f64| ext.iter().map(|e| (e / c).floor() as usize + 1).product::<usize>();
        while cells(cell) as f64 > (n / 4.0).clamp(1.0, 16_777_216.0) {
            cell *= 1.25;
        }
        let dims = [0, 1, 2].map(|k| (ext[k] / cell).floor() as usize + 1);
        let index = |p: &Point3<f64>| -> usize {
            let c = [0, 1, 2].map(|k| (((p[k] - lo[k]) / cell) as usize).min(dims[k] - 1));
            (c[2] * dims[1] + c[1]) * dims[0] + c[0]
        };
        let total = dims[0] * dims[1] * dims[2];
        let mut start = vec![0u32; total + 1];
        for p in &points {
            start[index(p) + 1] += 1;
        }
        for c in 0..total {
            start[c + 1] += start[c];
        }
        let mut fill = start.clone();
        let mut sorted = vec![([0.0; 3], 0u32); points.len()];
        for (i, p) in points.iter().enumerate() {
            let c = index(p);
            sorted[fill[c] as usize] = ([p.x, p.y, p.z], i as u32);
            fill[c] += 1;
        }
        PointCloud { points, radius, sorted, start, lo, hi, cell, dims }
    }

    /// The points, in the order they were given.
    pub fn points(&self) -> &[Point3<f64>] {
        &self.points
    }

    /// The radius of the ball at every point, metres.
    pub fn radius(&self) -> f64 {
        self.radius
    }

    /// The range of cells along axis `k` that the interval `[c - r, c + r]` overlaps, or `None` if
    /// none.
    #[inline]
    fn range(&self, k: usize, c: f64, r: f64) -> Option<(usize, usize)> {
        if c + r < self.lo[k] || c - r > self.hi[k] {
            return None;
        }
        let last = self.dims[k] - 1;
        let a = (((c - r - self.lo[k]) / self.cell).max(0.0) as usize).min(last);
        let b = (((c + r - self.lo[k]) / self.cell).max(0.0) as usize).min(last);
        Some((a, b))
    }

    /// Whether some point lies within `reach` of `c`, closed (`|p - c| <= reach`). Exact: every cell
    /// that could hold such a point is visited. Allocates nothing. A non-finite `c` or `reach` gives
    /// `false`.
    pub fn any_within(&self, c: [f64; 3], reach: f64) -> bool {
        if self.points.is_empty() || reach.is_nan() || reach < 0.0 {
            return false;
        }
        let (Some((x0, x1)), Some((y0, y1)), Some((z0, z1))) =
            (self.range(0, c[0], reach), self.range(1, c[1], reach), self.range(2, c[2], reach))
        else {
            return false;
        };
        let r2 = reach * reach;
        let h = self.cell;
        for z in z0..=z1 {
            let (bz0, bz1) = (self.lo[2] + z as f64 * h, self.lo[2] + (z + 1) as f64 * h);
            for y in y0..=y1 {
                let (by0, by1) = (self.lo[1] + y as f64 * h, self.lo[1] + (y + 1) as f64 * h);
                let row = (z * self.dims[1] + y) * self.dims[0];
                for x in x0..=x1 {
                    let (a, b) = (self.start[row + x] as usize, self.start[row + x + 1] as usize);
                    if a == b {
                        continue;
                    }
                    let (bx0, bx1) = (self.lo[0] + x as f64 * h, self.lo[0] + (x + 1) as f64 * h);
                    let near = [gap(c[0], bx0, bx1), gap(c[1], by0, by1), gap(c[2], bz0, bz1)];
                    if near[0] * near[0] + near[1] * near[1] + near[2] * near[2] > r2 {
                        continue;
                    }
                    let far = [far(c[0], bx0, bx1), far(c[1], by0, by1), far(c[2], bz0, bz1)];
                    if far[0] * far[0] + far[1] * far[1] + far[2] * far[2] <= r2 {
                        return true;
                    }
                    for (p, _) in &self.sorted[a..b] {
                        let d = [p[0] - c[0], p[1] - c[1], p[2] - c[2]];
                        if d[0] * d[0] + d[1] * d[1] + d[2] * d[2] <= r2 {
                            return true;
                        }
                    }
                }
            }
        }
        false
    }

    /// The point nearest to `c` and its distance from `c` (not subtracting the radius), or `None` for
    /// an empty cloud or a non-finite `c`. Exact; allocates nothing. Ties go to one of the nearest.
    pub fn nearest(&self, c: [f64; 3]) -> Option<(usize, f64)> {
        if self.points.is_empty() || !c.iter().all(|v| v.is_finite()) {
            return None;
        }
        let h = self.cell;
        // The cell of c, clamped into the grid (as signed, since c may lie outside).
        let home = [0, 1, 2].map(|k| ((c[k] - self.lo[k]) / h).floor().clamp(-1.0e9, 1.0e9) as i64);
        // Chebyshev distance (in cells) beyond which nothing lies: the grid's far corner.
        let reach = (0..3)
            .map(|k| {
                home[k].max(self.dims[k] as i64 - 1 - home[k]).max(-home[k]).max(home[k] - (self.dims[k] as i64 - 1))
            })
            .max()
            .unwrap_or(0);
        // The first ring that meets the grid (when c lies outside it).
        let first = (0..3).map(|k| (-home[k]).max(home[k] - (self.dims[k] as i64 - 1)).max(0)).max().unwrap_or(0);
        let mut best: Option<(usize, f64)> = None;
        let mut best2 = f64::INFINITY;
        for ring in first..=reach {
            // Every point in a cell at Chebyshev ring `ring` lies at least (ring - 1) * h from c.
            let lower = (ring - 1).max(0) as f64 * h;
            if lower * lower > best2 {
                break;
            }
            self.visit_ring(home, ring, |p, i| {
                let d = [p[0] - c[0], p[1] - c[1], p[2] - c[2]];
                let d2 = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
                if d2 < best2 {
                    best2 = d2;
                    best = Some((i as usize, 0.0));
                }
            });
        }
        best.map(|(i, _)| (i, best2.sqrt()))
    }

    /// Calls `f` on every point of the cells at Chebyshev distance `ring` from cell `home` that lie
    /// in the grid.
    fn visit_ring(&self, home: [i64; 3], ring: i64, mut f: impl FnMut(&[f64; 3], u32)) {
        let clamp = |k: usize, v: i64| v.clamp(0, self.dims[k] as i64 - 1);
        let (z0, z1) = (clamp(2, home[2] - ring), clamp(2, home[2] + ring));
        let (y0, y1) = (clamp(1, home[1] - ring), clamp(1, home[1] + ring));
        let (x0, x1) = (clamp(0, home[0] - ring), clamp(0, home[0] + ring));
        if home.iter().zip(self.dims).any(|(&h, d)| h + ring < 0 || h - ring > d as i64 - 1) {
            return;
        }
        for z in z0..=z1 {
            for y in y0..=y1 {
                let on_shell_zy = (z - home[2]).abs() == ring || (y - home[1]).abs() == ring;
                let row = ((z as usize) * self.dims[1] + y as usize) * self.dims[0];
                for x in x0..=x1 {
                    if !on_shell_zy && (x - home[0]).abs() != ring {
                        continue;
                    }
                    let (a, b) = (self.start[row + x as usize] as usize, self.start[row + x as usize + 1] as usize);
                    for (p, i) in &self.sorted[a..b] {
                        f(p, *i);
                    }
                }
            }
        }
    }
}

/// The distance from `c` to the interval `[a, b]` (0 inside).
#[inline(always)]
fn gap(c: f64, a: f64, b: f64) -> f64 {
    (a - c).max(c - b).max(0.0)
}

/// The distance from `c` to the farther end of `[a, b]`.
#[inline(always)]
fn far(c: f64, a: f64, b: f64) -> f64 {
    (c - a).abs().max((b - c).abs())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cloud(n: usize, flat: bool) -> Vec<Point3<f64>> {
        let mut rng = kin_core::SplitMix64::new(7);
        (0..n)
            .map(|_| {
                let z = if flat { 0.3 } else { rng.next_f64() };
                Point3::new(rng.next_f64() * 2.0 - 1.0, rng.next_f64(), z)
            })
            .collect()
    }

    /// Against brute force on random queries, inside, beside and far from clouds in 3-D and flat.
    #[test]
    fn queries_match_brute_force() {
        let mut rng = kin_core::SplitMix64::new(3);
        for (n, flat) in [(0, false), (1, false), (7, true), (500, false), (2000, true)] {
            let pts = cloud(n, flat);
            let pc = PointCloud::new(pts.clone(), 0.01);
            for _ in 0..300 {
                let c = [rng.next_f64() * 3.0 - 1.5, rng.next_f64() * 2.0 - 0.5, rng.next_f64() * 2.0 - 0.5];
                let reach = rng.next_f64() * 0.3;
                let dists: Vec<f64> = pts.iter().map(|p| (p - Point3::from(c)).norm()).collect();
                let brute = dists.iter().any(|&d| d <= reach);
                assert_eq!(pc.any_within(c, reach), brute, "n {n}, c {c:?}, reach {reach}");
                let best = dists.iter().cloned().fold(f64::INFINITY, f64::min);
                match pc.nearest(c) {
                    Some((i, d)) => {
                        assert!((d - best).abs() < 1e-15 && (dists[i] - best).abs() < 1e-15, "n {n}");
                    }
                    None => assert_eq!(n, 0),
                }
            }
        }
    }
}
