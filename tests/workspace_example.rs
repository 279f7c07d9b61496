//! The workspace example, run as a library on fewer samples: its manipulability agrees with
//! `Chain::manipulability`, its counts add up, and it writes a well-formed SVG for every robot.

#[path = "../examples/workspace.rs"]
#[allow(dead_code)]
mod workspace;

use kin::nalgebra::SVector;

#[test]
fn manipulability_from_the_batch_jacobian_matches_the_chain() {
    let panda = kin::robots::panda::<f64>();
    let excavator = kin::robots::excavator::<f64>();
    for k in 0..50 {
        let q = SVector::<f64, 7>::from_fn(|i, _| ((k * 7 + i * 3) % 11) as f64 * 0.4 - 2.0);
        let (a, b) = (workspace::manipulability(&panda.jacobian(&q)), panda.manipulability(&q));
        assert!((a * a - b * b).abs() < 1e-12 * (1.0 + b * b), "panda {a} vs {b}");
        let q4 = q.fixed_rows::<4>(0).into_owned();
        let (a, b) = (workspace::manipulability(&excavator.jacobian(&q4)), excavator.manipulability(&q4));
        assert!((a * a - b * b).abs() < 1e-10 * (1.0 + b * b), "excavator {a} vs {b}");
    }
}

#[test]
fn every_robot_maps_and_draws() {
    let dir = std::env::temp_dir().join(format!("kin-workspace-test-{}", std::process::id()));
    for robot in ["panda", "ur5", "puma560", "stanford", "excavator"] {
        let mut text = Vec::new();
        let (map, file) = workspace::run(robot, 20_000, &dir, &mut text).unwrap();
        assert_eq!(map.counts.iter().sum::<u64>(), map.in_slab);
        assert!(map.in_slab > 0 && map.in_slab < 20_000, "{robot}: {} in the slab", map.in_slab);
        assert!(map.max_manipulability > 0.0);
        let text = String::from_utf8(text).unwrap();
        assert!(text.contains("20000 configurations in"), "{text}");
        let svg = std::fs::read_to_string(&file).unwrap();
        let doc = roxmltree::Document::parse(&svg).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
        assert_eq!(doc.root_element().tag_name().name(), "svg");
        assert!(svg.contains("robot at its zero pose"));
    }
    assert!(workspace::run("r2d2", 10, &dir, &mut Vec::new()).is_err());
    let _ = std::fs::remove_dir_all(&dir);
}
