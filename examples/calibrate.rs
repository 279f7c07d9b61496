//! A simulated calibration campaign for a UR5: a "real" arm whose table is off by up to 1 mm and
//! 0.1° (base 2 mm and 0.05°, tool point 3 mm), 1000 configurations within the limits measured with
//! 0.05 mm of noise per axis, 700 to fit and 300 to test. Prints the report, the test errors and the
//! fit's time, and writes an SVG of every test pose's error before and after calibration, the data
//! as CSV and the calibrated arm as a robot file and URDF.
//!
//! `cargo run --release --example calibrate [-- --out DIR] [--runs K]` (default `target/calibrate/`,
//! 5 timed runs). `crates/kin-bench/scripts/calibration_vs_pybotics.py` runs pybotics on the files it
//! writes.

use std::error::Error;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::time::Instant;

use kin::core::robot_file::RobotFile;
use kin_calib::synthetic::{Perturbation, configurations, measure, perturb};
use kin_calib::{Calibration, Measurement, Options, calibrate, to_csv};
use plotters::prelude::*;

const NAMES: [&str; 6] =
    ["shoulder_pan_joint", "shoulder_lift_joint", "elbow_joint", "wrist_1_joint", "wrist_2_joint", "wrist_3_joint"];

fn main() -> Result<(), Box<dyn Error>> {
    let mut args = std::env::args().skip(1);
    let mut out = PathBuf::from("target/calibrate");
    let mut runs = 5usize;
    while let Some(arg) = args.next() {
        match arg.as_str() {
            "--out" => out = PathBuf::from(args.next().ok_or("--out needs a folder")?),
            "--runs" => runs = args.next().ok_or("--runs needs a number")?.parse()?,
            other => return Err(format!("unknown argument {other:?}; usage: calibrate [--out DIR] [--runs K]").into()),
        }
    }
    let svg = run(&out, runs, &mut std::io::stdout().lock())?;
    println!("wrote {} and the campaign's files in {}", svg.display(), out.display());
    Ok(())
}

/// Runs the campaign, prints the report and the figures to `w`, writes the files into `out` and
/// returns the SVG's path; the fits are timed `runs` times.
pub fn run(out: &Path, runs: usize, w: &mut impl std::io::Write) -> Result<PathBuf, Box<dyn Error>> {
    std::fs::create_dir_all(out)?;

    // The campaign.
    let nominal = kin::robots::ur5::<f64>();
    let truth = perturb(&nominal, &Perturbation::default(), 2026);
    let qs = configurations(&nominal, 1000, 7);
    let (train_q, test_q) = qs.split_at(700);
    let train = measure(&truth, train_q, 0.05e-3, 11);
    let test = measure(&truth, test_q, 0.0, 0);
    std::fs::write(out.join("train.csv"), to_csv(&train))?;
    std::fs::write(out.join("test.csv"), to_csv(&test))?;
    std::fs::write(out.join("truth.toml"), RobotFile::from_chain(&truth, "ur5-true", NAMES).to_toml()?)?;

    // The fit, with Hayati's twist on the parallel axes (the default) and in plain modified DH.
    let hayati = Options::default();
    let plain = Options { parallel_tolerance: 0.0, ..Options::default() };
    let (fit, hayati_time) = timed(&nominal, &train, &hayati, runs)?;
    let (plain_fit, plain_time) = timed(&nominal, &train, &plain, runs)?;
    writeln!(w, "{}", fit.report())?;
    let test_before = kin_calib::residuals(&nominal, &test);
    let test_after = fit.evaluate(&test);
    let test_plain = plain_fit.evaluate(&test);
    writeln!(
        w,
        "test set ({} poses, exact positions of the true arm): nominal rms {:.4} mm, max {:.4} mm; calibrated rms {:.5} mm, max {:.5} mm",
        test.len(),
        test_before.rms * 1e3,
        test_before.max * 1e3,
        test_after.rms * 1e3,
        test_after.max * 1e3
    )?;
    writeln!(
        w,
        "fit time, median of {runs}: {:.1} ms with Hayati's twist ({} parameters), {:.1} ms in plain modified DH \
         ({} parameters, test rms {:.5} mm)",
        hayati_time * 1e3,
        fit.free().len(),
        plain_time * 1e3,
        plain_fit.free().len(),
        test_plain.rms * 1e3
    )?;

    std::fs::write(out.join("ur5-calibrated.toml"), fit.to_robot_file("ur5-calibrated", NAMES).to_toml()?)?;
    std::fs::write(out.join("ur5-calibrated.urdf"), fit.to_urdf())?;
    std::fs::write(out.join("kin.json"), summary(&fit, &plain_fit, &test, hayati_time, plain_time, runs))?;
    let svg = out.join("errors.svg");
    draw(&svg, &nominal, &fit, &test)?;
    Ok(svg)
}

/// The calibration and the median time of `runs` calibrations.
fn timed(
    nominal: &kin::core::Chain<f64, 6>,
    train: &[Measurement<6>],
    options: &Options,
    runs: usize,
) -> Result<(Calibration<6>, f64), Box<dyn Error>> {
    let mut times = Vec::new();
    let mut fit = None;
    for _ in 0..runs.max(1) {
        let start = Instant::now();
        let f = calibrate(nominal, train, options)?;
        times.push(start.elapsed().as_secs_f64());
        fit = Some(f);
    }
    times.sort_by(f64::total_cmp);
    Ok((fit.ok_or("no run")?, times[times.len() / 2]))
}

/// The numbers the pybotics comparison prints beside its own, as JSON.
fn summary(
    fit: &Calibration<6>,
    plain: &Calibration<6>,
    test: &[Measurement<6>],
    hayati_time: f64,
    plain_time: f64,
    runs: usize,
) -> String {
    let mut s = String::from("{\n");
    for (name, f, t) in [("hayati", fit, hayati_time), ("mdh", plain, plain_time)] {
        let r = f.evaluate(test);
        let free: Vec<String> = f.free().iter().map(|p| format!("\"{p}\"")).collect();
        let _ = writeln!(
            s,
            "  \"{name}\": {{\"seconds\": {t:?}, \"runs\": {runs}, \"train_rms\": {:?}, \"test_rms\": {:?}, \"test_max\": {:?}, \"free\": [{}]}},",
            f.after().rms,
            r.rms,
            r.max,
            free.join(", ")
        );
    }
    let before = kin_calib::residuals(fit.nominal(), test);
    let _ = writeln!(s, "  \"test_rms_before\": {:?}\n}}", before.rms);
    s
}

/// Every test pose's position error, before (nominal table) and after calibration, as bars.
fn draw(
    path: &Path,
    nominal: &kin::core::Chain<f64, 6>,
    fit: &Calibration<6>,
    test: &[Measurement<6>],
) -> Result<(), Box<dyn Error>> {
    let error = |chain: &kin::core::Chain<f64, 6>, m: &Measurement<6>| {
        (chain.fk(&m.q).translation.vector - m.position.coords).norm()
    };
    let before: Vec<f64> = test.iter().map(|m| error(nominal, m) * 1e3).collect();
    let after: Vec<f64> = test.iter().map(|m| error(fit.chain(), m) * 1e3).collect();
    let root = SVGBackend::new(path, (1000, 760)).into_drawing_area();
    root.fill(&WHITE)?;
    let root = root.titled("UR5 calibration: position error of each test pose", ("sans-serif", 24))?;
    let panels = root.split_evenly((2, 1));
    for (panel, (values, caption, color)) in panels.iter().zip([
        (&before, "before: the nominal table", RED),
        (&after, "after: the calibrated table (0.05 mm noise per axis in the training data)", BLUE),
    ]) {
        let top = values.iter().copied().fold(0.0, f64::max) * 1.1;
        let rms = (values.iter().map(|x| x * x).sum::<f64>() / values.len() as f64).sqrt();
        let mut chart = ChartBuilder::on(panel)
            .caption(format!("{caption}; rms {rms:.4} mm"), ("sans-serif", 17))
            .margin(12)
            // Room for the last pose number, centred on the right edge of the plot.
            .margin_right(28)
            .x_label_area_size(35)
            .y_label_area_size(60)
            .build_cartesian_2d(0.0..values.len() as f64, 0.0..top)?;
        chart
            .configure_mesh()
            .x_desc("test pose")
            .y_desc("error (mm)")
            .x_label_formatter(&|x| format!("{x:.0}"))
            .disable_x_mesh()
            .draw()?;
        chart.draw_series(
            values
                .iter()
                .enumerate()
                .map(|(i, &v)| Rectangle::new([(i as f64 + 0.1, 0.0), (i as f64 + 0.9, v)], color.filled())),
        )?;
    }
    root.present()?;
    Ok(())
}
