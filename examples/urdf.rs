//! Loads a serial chain from a URDF, prints its modified-DH table and its FK at zero, and solves one IK
//! target (a reachable pose) with damped least squares and restarts.
//!
//! ```text
//! cargo run --release --example urdf -- [FILE BASE TIP]
//! ```
//! Without arguments: the bundled Franka Panda, `panda_link0` -> `panda_hand_tcp`.

use std::process::ExitCode;

use kin::core::{Chain, JointKind, Limits};
use kin::ik::{DampedLeastSquares, IkSolver, Restarts, Target};
use kin::nalgebra::{Isometry3, SVector};
use kin::urdf::DhTable;

/// `x` with rounding noise below the printed precision shown as 0 (not -0.000000).
fn clean(x: f64) -> f64 {
    if x.abs() < 5e-7 { 0.0 } else { x }
}

fn print_pose(label: &str, pose: &Isometry3<f64>) {
    let t = pose.translation.vector;
    let (r, p, y) = pose.rotation.euler_angles();
    println!(
        "{label}: xyz = ({:.6}, {:.6}, {:.6}) m, rpy = ({:.6}, {:.6}, {:.6}) rad",
        clean(t.x),
        clean(t.y),
        clean(t.z),
        clean(r),
        clean(p),
        clean(y)
    );
}

fn print_table(table: &DhTable) {
    println!(
        "{:>2}  {:<28} {:>4} {:>10} {:>10} {:>10} {:>10}  limits",
        "i", "joint", "kind", "a_{i-1}", "alpha_{i-1}", "d_i", "theta_i"
    );
    for (i, (j, name)) in table.joints.iter().zip(&table.names).enumerate() {
        let kind = match j.kind() {
            JointKind::Revolute => "R",
            JointKind::Prismatic => "P",
        };
        let limits = match j.limits() {
            Limits::Continuous => "continuous".to_owned(),
            Limits::Bounded { lower, upper } => format!("[{lower:.4}, {upper:.4}]"),
        };
        println!(
            "{:>2}  {:<28} {:>4} {:>10.6} {:>10.6} {:>10.6} {:>10.6}  {limits}",
            i + 1,
            name,
            kind,
            clean(j.a()),
            clean(j.alpha()),
            clean(j.d()),
            clean(j.theta())
        );
    }
    print_pose("base (DH frame {0} in the base link)", &table.base);
    print_pose("tool (tip link in DH frame {N})", &table.tool);
}

/// What the example does once `N` is known.
fn run<const N: usize>(table: &DhTable) -> Result<(), Box<dyn std::error::Error>> {
    let chain: Chain<f64, N> = table.to_chain()?;
    print_pose("FK at q = 0 (tip link in the base link)", &chain.fk(&SVector::zeros()));

    // One IK target: the pose at a configuration a quarter of the way from each range's centre to its
    // upper limit (continuous joints: 0.5 rad), solved from the centres.
    let goal_q = SVector::<f64, N>::from_fn(|i, _| match chain.joints()[i].limits() {
        Limits::Bounded { lower, upper } => 0.5 * (lower + upper) + 0.25 * (upper - lower) * 0.5,
        Limits::Continuous => 0.5,
    });
    let goal = chain.fk(&goal_q);
    print_pose("\nIK target", &goal);
    let solver = Restarts::new(DampedLeastSquares::default());
    let sol = solver.solve(&chain, &Target::Pose(goal), &chain.limit_centres())?;
    println!(
        "solved in {} iterations ({} restarts): position error {:.1e} m, orientation error {:.1e} rad",
        sol.total_iterations, sol.restarts, sol.position_error, sol.orientation_error
    );
    let q: Vec<String> = sol.q.iter().map(|x| format!("{x:.4}")).collect();
    println!("q = [{}]", q.join(", "));
    Ok(())
}

/// Calls `run::<N>` for the table's run-time joint count.
macro_rules! dispatch {
    ($table:expr, $($n:literal)*) => {
        match $table.dof() {
            $($n => run::<$n>($table),)*
            n => Err(format!("{n} joints: this example handles 0 to 8").into()),
        }
    };
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (file, base, tip) = match args.as_slice() {
        [] => (
            concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/urdf/panda.urdf").to_owned(),
            "panda_link0".to_owned(),
            "panda_hand_tcp".to_owned(),
        ),
        [f, b, t] => (f.clone(), b.clone(), t.clone()),
        _ => {
            eprintln!("usage: urdf [FILE BASE TIP]");
            return ExitCode::FAILURE;
        }
    };
    let result = (|| -> Result<(), Box<dyn std::error::Error>> {
        let xml = std::fs::read_to_string(&file).map_err(|e| format!("{file}: {e}"))?;
        let table = kin::urdf::load_table(&xml, &base, &tip)?;
        println!("{file}: {base} -> {tip}, {} movable joints\n", table.dof());
        print_table(&table);
        dispatch!(&table, 0 1 2 3 4 5 6 7 8)
    })();
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
