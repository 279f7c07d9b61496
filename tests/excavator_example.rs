//! The main example, run as a library: it prints the report's sections and writes two well-formed SVG
//! pictures.

#[path = "../examples/excavator.rs"]
#[allow(dead_code)]
mod excavator;

use std::time::Duration;

#[test]
fn example_prints_the_report_and_writes_its_pictures() {
    let dir = std::env::temp_dir().join(format!("kin-excavator-test-{}", std::process::id()));
    let mut text = Vec::new();
    let [pose, paths] = excavator::run(&dir, &mut text, Duration::from_millis(20)).unwrap();
    let text = String::from_utf8(text).unwrap();
    for heading in ["1. Forward kinematics", "2. Inverse kinematics", "3. Straight-line motion", "4. Timing"] {
        assert!(text.contains(heading), "missing section {heading:?}");
    }
    // The report's figures, as printed.
    assert!(text.contains("bucket tip at (-4.9213, 0.0000, 3.1213)"));
    assert!(text.contains("-2.1483"), "first guess's final joints");
    for row in ["-4.35789", "3.26999", "-4.43006", "3.33006", "-3.93880", "3.53880"] {
        assert!(text.contains(row), "trajectory table lacks {row}");
    }
    for solver in ["DampedLeastSquares", "JacobianTranspose"] {
        assert!(text.contains(solver));
    }
    assert!(text.contains("IK iterations per second"));

    for file in [&pose, &paths] {
        let svg = std::fs::read_to_string(file).unwrap();
        let doc = roxmltree::Document::parse(&svg).unwrap_or_else(|e| panic!("{}: {e}", file.display()));
        assert_eq!(doc.root_element().tag_name().name(), "svg");
        let texts: Vec<&str> = doc.descendants().filter(|n| n.has_tag_name("text")).filter_map(|n| n.text()).collect();
        assert!(!texts.is_empty(), "{} has no text", file.display());
    }
    let pose_svg = std::fs::read_to_string(&pose).unwrap();
    assert!(pose_svg.contains("bucket tip (-4.9213, 0.0000, 3.1213)"));
    let paths_svg = std::fs::read_to_string(&paths).unwrap();
    assert!(paths_svg.contains("ideal straight line") && paths_svg.contains("direct IK iterates"));
    std::fs::remove_dir_all(&dir).unwrap();
}
