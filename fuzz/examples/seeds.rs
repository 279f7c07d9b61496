//! Writes the hand-made seeds of the corpus: `cargo run --release --example seeds` in `fuzz/`.
//!
//! - `urdf_load`: the real URDFs of `tests/data/urdf/` (copied), and URDF exports of the five
//!   kin-robots chains (compact files without meshes, which mutate well).
//! - `robot_file`: the robot files of `crates/kin-robots/robots/` (copied) and their JSON versions.
//!
//! Seeds for `chain_build` and `ik_solve` are byte strings that libFuzzer grows itself.

use std::fs;
use std::path::Path;

use kin_core::robot_file::RobotFile;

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
    Ok(())
}
