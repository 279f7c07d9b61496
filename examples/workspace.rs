//! A workspace map: ten million configurations drawn uniformly within a robot's joint limits, their
//! tool positions and manipulability computed with `Chain::fk_and_jacobian_batch` (SIMD lanes, on
//! every core), and a picture of where the tool can go: the density of tool positions in the vertical
//! plane through the base (a thin slab about the base frame's x-z plane), each cell coloured by the
//! mean manipulability of the configurations that reach it (a colour bar beside it), with the robot
//! drawn at the middle of its joint ranges.
//!
//! `cargo run --release --example workspace -- [ROBOT] [--samples N] [--out DIR]`
//!
//! ROBOT is one of kin-robots' built-in chains: `panda` (the default), `ur5`, `puma560`, `stanford`,
//! `excavator`. The picture is written to `DIR/workspace-ROBOT.svg` (default `target/workspace/`).

use std::error::Error;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use kin::core::{Chain, JointKind, Limits};
use kin::nalgebra::{IsometryMatrix3, SMatrix, SVector};
use plotters::prelude::*;

/// Cells of the picture's grid along each axis.
const GRID: usize = 110;
/// Configurations per batch call (and per unit of work handed to a thread).
const BLOCK: usize = 4096;

/// SplitMix64 (Steele, Lea and Flood, 2014): a small, fast generator; block `b` of the samples is drawn
/// from seed `b`, so the map does not depend on the number of threads.
struct SplitMix64(u64);

impl SplitMix64 {
    fn next_f64(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// What the map of one robot found.
#[derive(Debug, Clone)]
pub struct Map {
    /// The robot's name.
    pub robot: String,
    /// Configurations sampled.
    pub samples: usize,
    /// Tool positions that fell into the slab about the vertical plane.
    pub in_slab: u64,
    /// The picture's extent: horizontal coordinate (base x) and height (base z), metres.
    pub x_range: (f64, f64),
    /// See `x_range`.
    pub z_range: (f64, f64),
    /// Half the slab's thickness, metres.
    pub half_thickness: f64,
    /// Tool positions per cell, row-major from the top-left cell.
    pub counts: Vec<u64>,
    /// Mean manipulability per cell (0 where no position fell).
    pub mean_manipulability: Vec<f64>,
    /// The largest manipulability seen.
    pub max_manipulability: f64,
    /// Wall time of the sampling, kinematics and binning (not the drawing).
    pub elapsed: Duration,
    /// The lanes' instruction set.
    pub instruction_set: &'static str,
    /// Threads used.
    pub threads: usize,
}

/// Jacobians whose manipulabilities [`manipulabilities`] factorises side by side.
const LANES: usize = 8;

/// Yoshikawa's manipulability from a Jacobian: `sqrt(det(J J^T))` for `N >= 6`, `sqrt(det(J^T J))`
/// below (the definition of `Chain::manipulability`). See [`manipulabilities`].
pub fn manipulability<const N: usize>(j: &SMatrix<f64, 6, N>) -> f64 {
    let mut w = [0.0];
    manipulabilities(std::slice::from_ref(j), &mut w);
    w[0]
}

/// [`manipulability`] of every Jacobian in `js`, written to `out` (of the same length).
///
/// The determinant comes from an `L D L^T` factorisation of the symmetric positive semi-definite
/// Gram matrix (a pivot that is not positive means a singular matrix: 0). [`LANES`] Jacobians are
/// transposed side by side, lane by lane (`jt[r][i][l]` is entry `(r, i)` of Jacobian `l`), so that
/// every step below is the same arithmetic on all of them: the loops over `l` vectorise, and the
/// factorisations' chains of dependent divisions overlap.
#[allow(clippy::needless_range_loop)] // the triangular factorisation reads best with indices
pub fn manipulabilities<const N: usize>(js: &[SMatrix<f64, 6, N>], out: &mut [f64]) {
    let m = N.min(6);
    // Lanes past the end of the last chunk keep the previous chunk's values; their results are
    // not written.
    let mut jt = [[[0.0f64; LANES]; N]; 6];
    for (js, out) in js.chunks(LANES).zip(out.chunks_mut(LANES)) {
        for (l, j) in js.iter().enumerate() {
            for i in 0..N {
                for r in 0..6 {
                    jt[r][i][l] = j[(r, i)];
                }
            }
        }
        // g[r][c][l]: entry (r, c) of lane l's Gram matrix, J J^T (N >= 6) or J^T J.
        let mut g = [[[0.0f64; LANES]; 6]; 6];
        for r in 0..m {
            for c in 0..=r {
                let mut s = [0.0f64; LANES];
                if N >= 6 {
                    for i in 0..N {
                        for l in 0..LANES {
                            s[l] += jt[r][i][l] * jt[c][i][l];
                        }
                    }
                } else {
                    for k in 0..6 {
                        for l in 0..LANES {
                            s[l] += jt[k][r][l] * jt[k][c][l];
                        }
                    }
                }
                g[r][c] = s;
            }
        }
        let mut det = [1.0f64; LANES];
        let mut singular = [false; LANES];
        for k in 0..m {
            let mut inv = [0.0; LANES];
            for l in 0..LANES {
                let d = g[k][k][l];
                singular[l] |= d <= 0.0;
                det[l] *= d;
                // A singular lane goes on with a unit pivot; its result is 0 all the same.
                inv[l] = if d > 0.0 { 1.0 / d } else { 1.0 };
            }
            for r in k + 1..m {
                let mut f = [0.0; LANES];
                for l in 0..LANES {
                    f[l] = g[r][k][l] * inv[l];
                }
                for c in k + 1..=r {
                    for l in 0..LANES {
                        g[r][c][l] -= f[l] * g[c][k][l];
                    }
                }
            }
        }
        for (l, o) in out.iter_mut().enumerate() {
            *o = if singular[l] { 0.0 } else { det[l].sqrt() };
        }
    }
}

fn sample<const N: usize>(chain: &Chain<f64, N>, rng: &mut SplitMix64) -> SVector<f64, N> {
    SVector::from_fn(|i, _| {
        let (lo, hi) = match (chain.joints()[i].limits(), chain.joints()[i].kind()) {
            (Limits::Bounded { lower, upper }, _) => (lower, upper),
            (Limits::Continuous, JointKind::Revolute) => (-std::f64::consts::PI, std::f64::consts::PI),
            (Limits::Continuous, JointKind::Prismatic) => (-1.0, 1.0),
        };
        (lo + (hi - lo) * rng.next_f64()).min(hi)
    })
}

/// Per-thread accumulators.
struct Bins {
    counts: Vec<u64>,
    sums: Vec<f64>,
    max: f64,
    in_slab: u64,
}

/// Samples `samples` configurations of `chain` and bins their tool positions.
#[allow(clippy::useless_vec)] // the per-thread buffers (up to 1.4 MB) belong on the heap, not on a thread's stack
pub fn map<const N: usize>(robot: &str, chain: &Chain<f64, N>, samples: usize) -> Map {
    let reach = chain.reach_bound().unwrap_or(2.0);
    let base = chain.base().translation.vector;
    let (x_range, z_range) = ((base.x - reach, base.x + reach), (base.z - reach, base.z + reach));
    let half_thickness = reach / 100.0;
    let cell = 2.0 * reach / GRID as f64;
    let blocks = samples.div_ceil(BLOCK);
    let threads = std::thread::available_parallelism().map_or(1, |n| n.get()).min(blocks.max(1));
    let start = Instant::now();
    let parts: Vec<Bins> = std::thread::scope(|s| {
        let handles: Vec<_> = (0..threads)
            .map(|t| {
                s.spawn(move || {
                    let mut bins =
                        Bins { counts: vec![0; GRID * GRID], sums: vec![0.0; GRID * GRID], max: 0.0, in_slab: 0 };
                    let mut qs = vec![SVector::<f64, N>::zeros(); BLOCK];
                    let mut poses = vec![IsometryMatrix3::identity(); BLOCK];
                    let mut js = vec![SMatrix::<f64, 6, N>::zeros(); BLOCK];
                    let mut ws = vec![0.0; BLOCK];
                    for b in (t..blocks).step_by(threads) {
                        let n = BLOCK.min(samples - b * BLOCK);
                        let mut rng = SplitMix64(b as u64);
                        for q in &mut qs[..n] {
                            *q = sample(chain, &mut rng);
                        }
                        if chain.fk_and_jacobian_batch(&qs[..n], &mut poses[..n], &mut js[..n]).is_err() {
                            unreachable!("the slices have the same length");
                        }
                        manipulabilities(&js[..n], &mut ws[..n]);
                        for (pose, &w) in poses[..n].iter().zip(&ws[..n]) {
                            bins.max = bins.max.max(w);
                            let p = pose.translation.vector - base;
                            if p.y.abs() > half_thickness {
                                continue;
                            }
                            let col = ((p.x + reach) / cell).floor();
                            let row = ((reach - p.z) / cell).floor();
                            if (0.0..GRID as f64).contains(&col) && (0.0..GRID as f64).contains(&row) {
                                let k = row as usize * GRID + col as usize;
                                bins.counts[k] += 1;
                                bins.sums[k] += w;
                                bins.in_slab += 1;
                            }
                        }
                    }
                    bins
                })
            })
            .collect();
        handles.into_iter().map(|h| h.join().unwrap_or_else(|e| std::panic::resume_unwind(e))).collect()
    });
    let mut counts = vec![0u64; GRID * GRID];
    let mut sums = vec![0.0; GRID * GRID];
    let (mut max, mut in_slab) = (0.0f64, 0);
    for part in parts {
        for k in 0..GRID * GRID {
            counts[k] += part.counts[k];
            sums[k] += part.sums[k];
        }
        max = max.max(part.max);
        in_slab += part.in_slab;
    }
    let elapsed = start.elapsed();
    let mean_manipulability = counts.iter().zip(&sums).map(|(&c, &s)| if c > 0 { s / c as f64 } else { 0.0 }).collect();
    Map {
        robot: robot.to_string(),
        samples,
        in_slab,
        x_range,
        z_range,
        half_thickness,
        counts,
        mean_manipulability,
        max_manipulability: max,
        elapsed,
        instruction_set: kin::core::batch_instruction_set(),
        threads,
    }
}

/// A perceptually ordered colour ramp (dark blue, teal, green, yellow) at `t` in [0, 1].
fn ramp(t: f64) -> RGBColor {
    const STOPS: [(f64, [f64; 3]); 5] = [
        (0.0, [48.0, 18.0, 59.0]),
        (0.25, [40.0, 110.0, 180.0]),
        (0.5, [30.0, 170.0, 140.0]),
        (0.75, [150.0, 205.0, 60.0]),
        (1.0, [250.0, 230.0, 35.0]),
    ];
    let t = t.clamp(0.0, 1.0);
    let i = STOPS.iter().rposition(|s| s.0 <= t).unwrap_or(0).min(STOPS.len() - 2);
    let (a, b) = (STOPS[i], STOPS[i + 1]);
    let f = (t - a.0) / (b.0 - a.0);
    let c = |k: usize| (a.1[k] + f * (b.1[k] - a.1[k])).round() as u8;
    RGBColor(c(0), c(1), c(2))
}

/// The configuration the robot is drawn at: the middle of each joint's range (0 for a continuous
/// joint), within the limits (the Panda's joint 4 must be bent: its zero is outside them).
pub fn drawn_pose<const N: usize>(chain: &Chain<f64, N>) -> SVector<f64, N> {
    SVector::from_fn(|i, _| chain.joints()[i].limits().centre().unwrap_or(0.0))
}

/// Pixels of the plot's longer side (the map is drawn to scale: one metre is as long across as up).
const PLOT: f64 = 640.0;
/// Widths and heights (pixels) of the picture's parts around the plot.
const MARGIN: u32 = 12;
const CAPTION: u32 = 36;
const Y_LABELS: u32 = 60;
const X_LABELS: u32 = 50;
const KEY: u32 = 130;
/// Pixels above the map and the robot kept clear for the legend (three rows).
const LEGEND: f64 = 76.0;

/// The part of the map to draw: the occupied cells and the drawn robot, with a margin of 4 %.
fn extent(map: &Map, robot: &[(f64, f64)]) -> ((f64, f64), (f64, f64)) {
    let cell_x = (map.x_range.1 - map.x_range.0) / GRID as f64;
    let cell_z = (map.z_range.1 - map.z_range.0) / GRID as f64;
    let (mut x, mut z) = ((f64::INFINITY, f64::NEG_INFINITY), (f64::INFINITY, f64::NEG_INFINITY));
    let mut cover = |px: f64, pz: f64| {
        x = (x.0.min(px), x.1.max(px));
        z = (z.0.min(pz), z.1.max(pz));
    };
    for (k, _) in map.counts.iter().enumerate().filter(|(_, c)| **c > 0) {
        let (row, col) = (k / GRID, k % GRID);
        let x0 = map.x_range.0 + col as f64 * cell_x;
        let z1 = map.z_range.1 - row as f64 * cell_z;
        cover(x0, z1 - cell_z);
        cover(x0 + cell_x, z1);
    }
    for &(px, pz) in robot {
        cover(px, pz);
    }
    if !(x.0 < x.1 && z.0 < z.1) {
        return (map.x_range, map.z_range);
    }
    let pad = 0.04 * (x.1 - x.0).max(z.1 - z.0);
    ((x.0 - pad, x.1 + pad), (z.0 - pad, z.1 + pad))
}

/// Draws the map, a colour bar of mean manipulability, and the robot at [`drawn_pose`] (link
/// origins projected onto the plane). The plot is cropped to where the tool goes and drawn to scale.
pub fn draw<const N: usize>(path: &Path, map: &Map, chain: &Chain<f64, N>) -> Result<(), Box<dyn Error>> {
    let q = drawn_pose(chain);
    let base = chain.base().translation.vector;
    let mut points = vec![(base.x, base.z)];
    points.extend(chain.link_frames_matrix(&q).iter().map(|f| (f.translation.vector.x, f.translation.vector.z)));
    let tool = chain.fk_matrix(&q).translation.vector;
    points.push((tool.x, tool.z));
    let (x_range, mut z_range) = extent(map, &points);
    let scale = PLOT / (x_range.1 - x_range.0).max(z_range.1 - z_range.0);
    // Headroom above everything drawn, for the legend.
    z_range.1 += LEGEND / scale;
    let (plot_w, plot_h) = (((x_range.1 - x_range.0) * scale) as u32, ((z_range.1 - z_range.0) * scale) as u32);
    let chart_w = MARGIN + Y_LABELS + plot_w + MARGIN;
    let size = (chart_w + KEY, CAPTION + MARGIN + plot_h + X_LABELS + MARGIN);
    let root = SVGBackend::new(path, size).into_drawing_area();
    root.fill(&WHITE)?;
    let caption = format!(
        "{}: {} configurations, {} within {:.0} mm of the plane y = 0",
        map.robot,
        map.samples,
        map.in_slab,
        map.half_thickness * 1e3
    );
    let body = root.titled(&caption, ("sans-serif", 18))?;
    let (left, right) = body.split_horizontally(chart_w);
    let mut chart = ChartBuilder::on(&left)
        .margin(MARGIN)
        .x_label_area_size(X_LABELS)
        .y_label_area_size(Y_LABELS)
        .build_cartesian_2d(x_range.0..x_range.1, z_range.0..z_range.1)?;
    // Ticks at whole tenths print "-0.0" for a rounding error below zero: print 0.
    let metres = |v: &f64| format!("{:.1}", if v.abs() < 1e-9 { 0.0 } else { *v });
    chart
        .configure_mesh()
        .x_desc("x (m), base frame")
        .y_desc("z (m)")
        .x_label_formatter(&metres)
        .y_label_formatter(&metres)
        .label_style(("sans-serif", 13))
        .axis_desc_style(("sans-serif", 15))
        .disable_mesh()
        .draw()?;
    let cell_x = (map.x_range.1 - map.x_range.0) / GRID as f64;
    let cell_z = (map.z_range.1 - map.z_range.0) / GRID as f64;
    let most = map.counts.iter().copied().max().unwrap_or(1).max(1) as f64;
    let max_w = if map.max_manipulability > 0.0 { map.max_manipulability } else { 1.0 };
    let opacity = |c: f64| 0.15 + 0.85 * (c.ln_1p() / most.ln_1p());
    chart.draw_series(map.counts.iter().enumerate().filter(|(_, c)| **c > 0).map(|(k, &c)| {
        let (row, col) = (k / GRID, k % GRID);
        let x0 = map.x_range.0 + col as f64 * cell_x;
        let z1 = map.z_range.1 - row as f64 * cell_z;
        // Opacity by density (log scale, so sparse edges stay visible), colour by manipulability.
        let colour = ramp(map.mean_manipulability[k] / max_w).mix(opacity(c as f64));
        Rectangle::new([(x0, z1 - cell_z), (x0 + cell_x, z1)], colour.filled())
    }))?;
    chart
        .draw_series(LineSeries::new(points.clone(), BLACK.stroke_width(3)))?
        .label("robot, mid-range joints")
        .legend(|(x, y)| PathElement::new([(x, y), (x + 20, y)], BLACK.stroke_width(3)));
    chart.draw_series(points.iter().map(|&p| Circle::new(p, 4, BLACK.filled())))?;
    // The opacity's key: a faint and a solid cell.
    for (label, alpha) in [("few positions", opacity(1.0)), ("many (log scale)", opacity(most))] {
        chart
            .draw_series(std::iter::empty::<Circle<(f64, f64), i32>>())?
            .label(label)
            .legend(move |(x, y)| Rectangle::new([(x + 4, y - 6), (x + 16, y + 6)], ramp(0.5).mix(alpha).filled()));
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .label_font(("sans-serif", 13))
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .draw()?;
    // The colour bar, beside the plot and as tall as it.
    let mut bar = ChartBuilder::on(&right)
        .margin_top(MARGIN)
        .margin_bottom(MARGIN + X_LABELS)
        .margin_right(MARGIN)
        .y_label_area_size(Y_LABELS + 10)
        .build_cartesian_2d(0.0..1.0, 0.0..max_w)?;
    bar.configure_mesh()
        .disable_x_axis()
        .disable_mesh()
        .y_desc("mean manipulability")
        .y_label_formatter(&|w| format!("{w:.2}"))
        .label_style(("sans-serif", 13))
        .axis_desc_style(("sans-serif", 15))
        .draw()?;
    const STEPS: usize = 100;
    bar.draw_series((0..STEPS).map(|i| {
        let (a, b) = (i as f64 / STEPS as f64, (i + 1) as f64 / STEPS as f64);
        Rectangle::new([(0.0, a * max_w), (1.0, b * max_w)], ramp((a + b) / 2.0).filled())
    }))?;
    root.present()?;
    Ok(())
}

/// Maps `robot` with `samples` configurations, writes `out/workspace-ROBOT.svg`, prints a summary.
pub fn run(robot: &str, samples: usize, out: &Path, text: &mut impl Write) -> Result<(Map, PathBuf), Box<dyn Error>> {
    std::fs::create_dir_all(out)?;
    let file = out.join(format!("workspace-{robot}.svg"));
    let map = match robot {
        "panda" => report(robot, &kin::robots::panda::<f64>(), samples, &file, text)?,
        "ur5" => report(robot, &kin::robots::ur5::<f64>(), samples, &file, text)?,
        "puma560" => report(robot, &kin::robots::puma560::<f64>(), samples, &file, text)?,
        "stanford" => report(robot, &kin::robots::stanford::<f64>(), samples, &file, text)?,
        "excavator" => report(robot, &kin::robots::excavator::<f64>(), samples, &file, text)?,
        other => {
            return Err(format!("unknown robot {other:?}: use panda, ur5, puma560, stanford or excavator").into());
        }
    };
    Ok((map, file))
}

fn report<const N: usize>(
    robot: &str,
    chain: &Chain<f64, N>,
    samples: usize,
    file: &Path,
    text: &mut impl Write,
) -> Result<Map, Box<dyn Error>> {
    let map = map(robot, chain, samples);
    let secs = map.elapsed.as_secs_f64();
    writeln!(
        text,
        "{robot}: {} configurations in {:.3} s ({:.1} ns each, {:.1} million per second) on {} thread(s), lanes: {}",
        map.samples,
        secs,
        secs * 1e9 / map.samples.max(1) as f64,
        map.samples as f64 / secs / 1e6,
        map.threads,
        map.instruction_set
    )?;
    writeln!(
        text,
        "{} tool positions within {:.1} mm of the vertical plane through the base; largest manipulability {:.4}",
        map.in_slab,
        map.half_thickness * 1e3,
        map.max_manipulability
    )?;
    draw(file, &map, chain)?;
    writeln!(text, "wrote {}", file.display())?;
    Ok(map)
}

fn main() -> Result<(), Box<dyn Error>> {
    let mut args = std::env::args().skip(1);
    let (mut robot, mut samples, mut out) = ("panda".to_string(), 10_000_000usize, PathBuf::from("target/workspace"));
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--samples" => samples = args.next().ok_or("--samples needs a number")?.parse()?,
            "--out" => out = PathBuf::from(args.next().ok_or("--out needs a folder")?),
            name if !name.starts_with('-') => robot = name.to_string(),
            other => {
                return Err(
                    format!("unknown argument {other:?}; usage: workspace [ROBOT] [--samples N] [--out DIR]").into()
                );
            }
        }
    }
    run(&robot, samples, &out, &mut std::io::stdout())?;
    Ok(())
}
