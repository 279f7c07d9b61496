//! Fits the Panda's default sphere model (at most 64 spheres, ε at most 1 cm where the shapes allow),
//! prints each body's sphere count and certified ε and the fitting time, and writes the picture.
//!
//! `cargo run --release -p kin-collision --example panda_spheres -- docs/images/spheres-panda.svg`

use std::path::PathBuf;

use kin_collision::{FitOptions, PairOptions, RobotGeometry, SphereModel, fit_spheres, spheres_svg};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let data = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data"));
    let urdf = data.join("example-robot-data/robots/panda_description/urdf/panda.urdf");
    let (base, tip) = ("panda_link0", "panda_hand");
    let geometry = RobotGeometry::from_urdf_file(&urdf, base, tip, std::slice::from_ref(&data))?;
    let chain = kin_urdf::load_dyn_chain::<f64>(&std::fs::read_to_string(&urdf)?, Some(base), Some(tip))?;
    let start = std::time::Instant::now();
    let fit = fit_spheres(&geometry, &FitOptions::default())?;
    let seconds = start.elapsed().as_secs_f64();
    for (body, eps) in fit.bodies.iter().zip(&fit.body_overshoot) {
        println!("{:<12} {:>3} spheres  ε {:.1} mm", body.name, body.spheres.len(), eps * 1000.0);
    }
    let total: usize = fit.bodies.iter().map(|b| b.spheres.len()).sum();
    println!("total {total} spheres, ε {:.1} mm, fitted in {seconds:.3} s", fit.overshoot * 1000.0);
    let model = SphereModel::build(&geometry, &chain, &FitOptions::default(), &PairOptions::default())?;
    println!("{} pairs checked, {} excluded", model.checked_pairs().len(), model.excluded_pairs().len());
    if let Some(path) = std::env::args().nth(1) {
        let q = [0.3, -0.6, 0.2, -2.2, 0.3, 1.9, 0.8];
        std::fs::write(&path, spheres_svg(&model, &geometry, &chain, &q, "Franka Panda, kin-collision sphere model")?)?;
        println!("wrote {path}");
    }
    Ok(())
}
