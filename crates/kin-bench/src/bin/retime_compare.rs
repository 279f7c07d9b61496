//! kin's row of the retiming comparison against toppra (scripts/retime_vs_toppra.py runs both).
//!
//! `retime-compare WAYPOINTS.csv GRIDPOINTS REPEATS DT` reads waypoints (one row of 7 joint values a
//! line, comma-separated, `#` comments), retimes the not-a-knot spline through them under the Panda's
//! published limits (kin_robots::panda_velocity_limits / panda_acceleration_limits) on GRIDPOINTS
//! evenly spaced gridpoints, REPEATS times, and prints one JSON line: the duration, the median time of
//! one retiming (spline construction included, sampling not), and the largest |qd|/vmax and
//! |qdd|/amax over samples every DT seconds and over dense samples (20 per grid interval).

use std::process::ExitCode;
use std::time::Instant;

use kin_motion::{CubicSpline, JointLimits, RetimeOptions, Trajectory, retime};

fn main() -> ExitCode {
    match run() {
        Ok(line) => {
            println!("{line}");
            ExitCode::SUCCESS
        }
        Err(message) => {
            eprintln!("retime-compare: {message}");
            ExitCode::from(2)
        }
    }
}

fn run() -> Result<String, String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let [file, gridpoints, repeats, dt] = args.as_slice() else {
        return Err("usage: retime-compare WAYPOINTS.csv GRIDPOINTS REPEATS DT".into());
    };
    let gridpoints: usize = gridpoints.parse().map_err(|e| format!("GRIDPOINTS: {e}"))?;
    let repeats: usize = repeats.parse().map_err(|e| format!("REPEATS: {e}"))?;
    let dt: f64 = dt.parse().map_err(|e| format!("DT: {e}"))?;
    let text = std::fs::read_to_string(file).map_err(|e| format!("{file}: {e}"))?;
    let mut waypoints: Vec<Vec<f64>> = Vec::new();
    for line in text.lines().map(str::trim).filter(|l| !l.is_empty() && !l.starts_with('#')) {
        let row: Result<Vec<f64>, _> = line.split(',').map(|v| v.trim().parse::<f64>()).collect();
        waypoints.push(row.map_err(|e| format!("{file}: {e}"))?);
    }
    let (vmax, amax) = (kin_robots::panda_velocity_limits(), kin_robots::panda_acceleration_limits());
    let limits = JointLimits::new(&vmax, &amax).map_err(|e| e.to_string())?;
    let options = RetimeOptions::new().gridpoints(gridpoints);
    let mut times = Vec::with_capacity(repeats);
    let mut result = None;
    for _ in 0..repeats.max(1) {
        let start = Instant::now();
        let path = CubicSpline::from_waypoints(std::hint::black_box(&waypoints)).map_err(|e| e.to_string())?;
        let retimed = retime(&path, &limits, &options).map_err(|e| e.to_string())?;
        times.push(start.elapsed().as_secs_f64());
        result = Some((path, retimed));
    }
    let Some((path, retimed)) = result else { return Err("no run".into()) };
    times.sort_by(f64::total_cmp);
    let median = times[times.len() / 2];
    let worst = |m: &Trajectory| {
        let (mut v, mut a) = (0.0f64, 0.0f64);
        for k in 0..m.len() {
            for j in 0..7 {
                v = v.max(m.qd()[k * 7 + j].abs() / vmax[j]);
                a = a.max(m.qdd()[k * 7 + j].abs() / amax[j]);
            }
        }
        (v, a)
    };
    let sampled = retimed.sample(&path, dt).map_err(|e| e.to_string())?;
    let dense = retimed.sample(&path, retimed.duration() / (20.0 * gridpoints as f64)).map_err(|e| e.to_string())?;
    let ((v, a), (dv, da)) = (worst(&sampled), worst(&dense));
    Ok(format!(
        "{{\"duration\": {}, \"median_s\": {median:e}, \"max_v_ratio\": {v}, \"max_a_ratio\": {a}, \
         \"dense_max_v_ratio\": {dv}, \"dense_max_a_ratio\": {da}, \"samples\": {}}}",
        retimed.duration(),
        sampled.len()
    ))
}
