//! Writes the hand-made seeds of the corpus: `cargo run --release --example seeds` in `fuzz/`.
//!
//! - `urdf_load`: the real URDFs of `tests/data/urdf/` (copied), and URDF exports of the five
//!   kin-robots chains (compact files without meshes, which mutate well).
//! - `robot_file`: the robot files of `crates/kin-robots/robots/` (copied) and their JSON versions.
//! - `calib_csv`: measurement CSVs written by `kin_calib::to_csv` from the excavator's FK (positions,
//!   first byte 3: four joints) and the Panda's (poses, first byte 6: seven joints).
//!
//! Seeds for `chain_build` and `ik_solve` are byte strings that libFuzzer grows itself.

use std::fs;
use std::path::Path;

use kin_calib::{Measurement, to_csv};
use kin_core::robot_file::RobotFile;
use nalgebra::{Point3, SVector};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let fuzz = Path::new(env!("CARGO_MANIFEST_DIR"));
    let root = fuzz.parent().ok_or("no repository root")?;
    let urdf = fuzz.join("corpus/urdf_load");
    let robots = fuzz.join("corpus/robot_file");
    fs::create_dir_all(&urdf)?;
    fs::create_dir_all(&robots)?;
    for entry in fs::read_dir(root.join("tests/data/urdf"))? {
        let path = entry?.path();
        if path.extension().is_some_and(|e| e == "urdf") {
            let name = path.file_name().ok_or("no file name")?;
            fs::copy(&path, urdf.join(format!("seed-{}", name.to_string_lossy())))?;
        }
    }
    let exports = [
        ("excavator", kin_urdf::to_urdf(&kin_robots::excavator::<f64>())),
        ("panda", kin_urdf::to_urdf(&kin_robots::panda::<f64>())),
        ("ur5", kin_urdf::to_urdf(&kin_robots::ur5::<f64>())),
        ("puma560", kin_urdf::to_urdf(&kin_robots::puma560::<f64>())),
        ("stanford", kin_urdf::to_urdf(&kin_robots::stanford::<f64>())),
    ];
    for (name, xml) in exports {
        fs::write(urdf.join(format!("seed-export-{name}.urdf")), xml)?;
    }
    for entry in fs::read_dir(root.join("crates/kin-robots/robots"))? {
        let path = entry?.path();
        if path.extension().is_some_and(|e| e == "toml") {
            let stem = path.file_stem().ok_or("no file name")?.to_string_lossy().into_owned();
            let text = fs::read_to_string(&path)?;
            fs::write(robots.join(format!("seed-{stem}.toml")), &text)?;
            fs::write(robots.join(format!("seed-{stem}.json")), RobotFile::from_toml(&text)?.to_json()?)?;
        }
    }
    let csv = fuzz.join("corpus/calib_csv");
    fs::create_dir_all(&csv)?;
    let excavator = kin_robots::excavator::<f64>();
    let positions: Vec<Measurement<4>> = (0..3)
        .map(|k| {
            let q = SVector::<f64, 4>::from_fn(|i, _| 0.1 * (k + i) as f64 - 0.4);
            Measurement::position(q, Point3::from(excavator.fk(&q).translation.vector))
        })
        .collect();
    fs::write(csv.join("seed-excavator-positions.csv"), [&[3u8][..], to_csv(&positions).as_bytes()].concat())?;
    let panda = kin_robots::panda::<f64>();
    let poses: Vec<Measurement<7>> = (0..3)
        .map(|k| {
            let q = SVector::<f64, 7>::from_fn(|i, _| 0.05 * (k + i) as f64 - 0.2) + panda.limit_centres();
            Measurement::pose(q, &panda.fk(&q))
        })
        .collect();
    fs::write(csv.join("seed-panda-poses.csv"), [&[6u8][..], to_csv(&poses).as_bytes()].concat())?;
    Ok(())
}
