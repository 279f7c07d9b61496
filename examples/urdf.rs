//! Loads a serial chain from a URDF, whatever its number of joints, prints its modified-DH table and its
//! FK at zero, and solves one IK target (a reachable pose) with damped least squares and restarts.
//!
//! ```text
//! cargo run --release --example urdf -- [FILE [BASE TIP]]
//! ```
//! Without arguments: the bundled Franka Panda, `panda_link0` -> `panda_hand_tcp`. With a file and no
//! links, the whole robot, if it is one unbranched chain.

use std::process::ExitCode;

use kin::Robot;
use kin::core::Limits;
use kin::ik::{SolverConfig, SolverKind, Target};

fn run(file: &str, base: Option<&str>, tip: Option<&str>) -> Result<(), Box<dyn std::error::Error>> {
    let xml = std::fs::read_to_string(file).map_err(|e| format!("{file}: {e}"))?;
    // The chain is sized at run time: no `N` to name.
    let robot = Robot::from_urdf_str(&xml, base, tip)?;
    let chain = robot.chain();
    println!("{file}: {} movable joints\n", chain.dof());
    print!("{robot}");
    let zero = vec![0.0; chain.dof()];
    // Rounding noise shown as 0, not -0.000000.
    let t = chain.fk(&zero)?.translation.vector.map(|x| if x.abs() < 5e-7 { 0.0 } else { x });
    println!("\nFK at q = 0: tip at ({:.6}, {:.6}, {:.6}) m", t.x, t.y, t.z);

    // One IK target: the pose at a configuration a quarter of the way from each range's centre to its
    // upper limit (continuous joints: 0.5 rad), solved from the centres.
    let centres = chain.limit_centres();
    let goal_q: Vec<f64> = chain
        .joints()
        .iter()
        .zip(&centres)
        .map(|(j, &c)| match j.limits() {
            Limits::Bounded { upper, .. } => c + 0.25 * (upper - c),
            Limits::Continuous => 0.5,
        })
        .collect();
    let goal = chain.fk(&goal_q)?;
    let solver = SolverConfig::new(SolverKind::DampedLeastSquares, 20).build();
    let sol = solver.solve_dyn(chain, &Target::Pose(goal), &centres)?;
    println!(
        "IK to the pose at q = [{}]: solved in {} iterations ({} restarts), position error {:.1e} m, \
         orientation error {:.1e} rad",
        goal_q.iter().map(|x| format!("{x:.4}")).collect::<Vec<_>>().join(", "),
        sol.total_iterations,
        sol.restarts,
        sol.position_error,
        sol.orientation_error
    );
    let q: Vec<String> = sol.q().iter().map(|x| format!("{x:.4}")).collect();
    println!("q = [{}]", q.join(", "));
    Ok(())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let panda = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/urdf/panda.urdf");
    let result = match args.as_slice() {
        [] => run(panda, Some("panda_link0"), Some("panda_hand_tcp")),
        [file] => run(file, None, None),
        [file, base, tip] => run(file, Some(base), Some(tip)),
        _ => {
            eprintln!("usage: urdf [FILE [BASE TIP]]");
            return ExitCode::from(2);
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
