//! The IK success-rate protocol: every robot of the workload, every solver configuration, k as the peer.
//!
//! `cargo run --release -p kin-bench --bin ik-protocol [-- --workload DIR] [--robot NAME] [--no-peer]`
//!
//! Each problem is solved once from its seed; the wall time of the whole solve (restarts included) is
//! measured, and the answer is judged by the protocol's own check (`kin_bench::check`), not by the
//! solver's flag: within 1e-5 m, within 1e-4 rad (full-pose robots) and within the limits.

use std::path::PathBuf;
use std::time::Instant;

use kin_bench::check::judge;
use kin_bench::peer::{KPeer, k_chain, k_default, k_pose, k_strict};
use kin_bench::stats::{mean, quantile};
use kin_bench::workload::{self, Problem};
use kin_core::Chain;
use kin_ik::{IkError, IkSolver, Target};
use nalgebra::{Point3, SVector};

/// One configuration's figures over a target set.
struct Row {
    label: String,
    success: usize,
    count: usize,
    times_us: Vec<f64>,
    iterations: Vec<f64>,
    restarts: Vec<f64>,
    outside: usize,
}

impl Row {
    fn new(label: &str) -> Self {
        Row {
            label: label.to_string(),
            success: 0,
            count: 0,
            times_us: Vec::new(),
            iterations: Vec::new(),
            restarts: Vec::new(),
            outside: 0,
        }
    }

    fn print(&mut self) {
        self.times_us.sort_by(f64::total_cmp);
        let iterations =
            if self.iterations.is_empty() { "-".to_string() } else { format!("{:.1}", mean(&self.iterations)) };
        println!(
            "| {} | {:.1} % | {:.2} | {:.2} | {:.2} | {} | {:.2} | {:.1} % |",
            self.label,
            100.0 * self.success as f64 / self.count as f64,
            quantile(&self.times_us, 0.5),
            quantile(&self.times_us, 0.99),
            mean(&self.times_us),
            iterations,
            mean(&self.restarts),
            100.0 * self.outside as f64 / self.count as f64,
        );
    }
}

fn header(robot: &str, n: usize, count: usize, full_pose: bool) {
    println!();
    println!("### {robot} ({n} joints, {count} targets, {})", if full_pose { "full pose" } else { "position" });
    println!();
    println!("| solver | success | median µs | p99 µs | mean µs | mean iterations | mean restarts | outside limits |");
    println!("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |");
}

fn kin_rows<const N: usize>(
    chain: &Chain<f64, N>,
    problems: &[Problem<N>],
    full_pose: bool,
    solvers: &[(&str, Box<dyn IkSolver<f64, N>>)],
    only: Option<&str>,
    passes: usize,
) {
    let target_of = |p: &Problem<N>| {
        if full_pose { Target::Pose(p.target) } else { Target::Position(Point3::from(p.target.translation.vector)) }
    };
    for (label, solver) in solvers {
        if only.is_some_and(|o| !label.contains(o)) {
            continue;
        }
        // Warm caches and branch predictors on a few problems before timing.
        for p in problems.iter().take(50) {
            let _ = solver.solve(chain, &target_of(p), &p.seed);
        }
        let mut row = Row::new(label);
        // Each pass solves every problem once, in order; a problem's time is its fastest pass (the
        // solves are deterministic, so only the machine's noise differs between passes).
        let mut best_us = vec![f64::INFINITY; problems.len()];
        for _ in 0..passes {
            for (p, best) in problems.iter().zip(best_us.iter_mut()) {
                let target = target_of(p);
                let t0 = Instant::now();
                let result = solver.solve(chain, &target, &p.seed);
                *best = best.min(t0.elapsed().as_secs_f64() * 1e6);
                std::hint::black_box(&result);
            }
        }
        for (p, us) in problems.iter().zip(best_us) {
            let result = solver.solve(chain, &target_of(p), &p.seed);
            let (q, iterations, restarts): (SVector<f64, N>, usize, usize) = match &result {
                Ok(s) => (s.q, s.total_iterations, s.restarts),
                Err(IkError::NotConverged { best }) => (best.q, best.total_iterations, best.restarts),
                Err(_) => (p.seed, 0, 0),
            };
            let verdict = judge(chain, &q, &p.target, full_pose);
            row.count += 1;
            row.success += usize::from(verdict.success());
            row.outside += usize::from(!verdict.within_limits);
            row.times_us.push(us);
            row.iterations.push(iterations as f64);
            row.restarts.push(restarts as f64);
        }
        row.print();
    }
}

fn k_rows<const N: usize>(chain: &Chain<f64, N>, problems: &[Problem<N>], full_pose: bool, restarts: usize) {
    let arm = k_chain::<f64, N>(chain);
    let peers = [
        (
            "k JacobianIkSolver, defaults".to_string(),
            KPeer { solver: k_default(), restarts: 0, position_only: !full_pose },
        ),
        (
            format!("k JacobianIkSolver (1e-5 m, 1e-4 rad, 100 iterations) + {restarts} restarts"),
            KPeer { solver: k_strict(100), restarts, position_only: !full_pose },
        ),
    ];
    for (label, peer) in &peers {
        let mut rng = kin_bench::SplitMix64::new(0);
        let mut row = Row::new(label);
        for p in problems {
            let target = k_pose(&p.target);
            let t0 = Instant::now();
            let out = peer.solve(&arm, chain, &target, &p.seed, &mut rng);
            let dt = t0.elapsed();
            let verdict = judge(chain, &out.q, &p.target, full_pose);
            row.count += 1;
            row.success += usize::from(verdict.success());
            row.outside += usize::from(!verdict.within_limits);
            row.times_us.push(dt.as_secs_f64() * 1e6);
            row.restarts.push(out.restarts as f64);
        }
        row.print();
    }
}

struct Options {
    dir: PathBuf,
    robot: Option<String>,
    solver: Option<String>,
    peer: bool,
    restarts: usize,
    passes: usize,
}

fn options() -> Result<Options, String> {
    let mut o =
        Options { dir: workload::default_dir(), robot: None, solver: None, peer: true, restarts: 100, passes: 3 };
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--workload" => o.dir = PathBuf::from(args.next().ok_or("--workload needs a directory")?),
            "--robot" => o.robot = Some(args.next().ok_or("--robot needs a name")?),
            "--restarts" => {
                o.restarts =
                    args.next().ok_or("--restarts needs a number")?.parse().map_err(|e| format!("--restarts: {e}"))?
            }
            "--solver" => o.solver = Some(args.next().ok_or("--solver needs a label fragment")?),
            "--passes" => {
                o.passes =
                    args.next().ok_or("--passes needs a number")?.parse().map_err(|e| format!("--passes: {e}"))?
            }
            "--no-peer" => o.peer = false,
            "-h" | "--help" => {
                return Err("usage: ik-protocol [--workload DIR] [--robot excavator|ur5|panda] [--restarts N] [--solver LABEL-FRAGMENT] [--passes N] [--no-peer]"
                    .to_string());
            }
            other => return Err(format!("unknown argument {other}; try --help")),
        }
    }
    Ok(o)
}

fn robot<const N: usize>(o: &Options, name: &str, chain: &Chain<f64, N>, full_pose: bool) -> Result<(), String> {
    if o.robot.as_deref().is_some_and(|r| r != name) {
        return Ok(());
    }
    let problems = workload::load::<N>(&o.dir, name)?;
    header(name, N, problems.len(), full_pose);
    let mut solvers = kin_bench::solvers::kin_solvers::<f64, N>(o.restarts, None);
    // The closed form, where the chain has one (`--solver analytic` selects it alone).
    if let Ok(analytic) = kin_analytic::Analytic::new(chain) {
        solvers.push(("kin analytic (closed form, nearest solution)", Box::new(analytic)));
    }
    kin_rows(chain, &problems, full_pose, &solvers, o.solver.as_deref(), o.passes);
    if o.peer && o.solver.is_none() {
        k_rows(chain, &problems, full_pose, o.restarts);
    }
    Ok(())
}

fn main() {
    let run = || -> Result<(), String> {
        let o = options()?;
        println!("IK protocol on {}: success = within 1e-5 m, 1e-4 rad (full pose) and the limits.", o.dir.display());
        println!(
            "kin restarts: up to {}, each attempt abandoned once its error has not quartered in 4 steps; k restarts: the same count, uniform draws within the limits.",
            o.restarts
        );
        println!("kin times: the fastest of {} passes over the set; k: one pass.", o.passes);
        robot(&o, "excavator", &kin_robots::excavator::<f64>(), false)?;
        robot(&o, "ur5", &kin_robots::ur5::<f64>(), true)?;
        robot(&o, "panda", &kin_robots::panda::<f64>(), true)?;
        Ok(())
    };
    if let Err(e) = run() {
        eprintln!("ik-protocol: {e}");
        std::process::exit(2);
    }
}
