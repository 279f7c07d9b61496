//! The lab report's excavator, retold with kin: its DH table and its forward kinematics.
//!
//! `cargo run --release --example excavator`

use std::f64::consts::FRAC_PI_4;

use kin::core::JointKind;
use kin::nalgebra::Vector4;

fn main() {
    let arm = kin::robots::excavator::<f64>();

    println!("1. Modified DH table of the excavator");
    println!("{:>3} {:>6} {:>10} {:>12} {:>8} {:>10}", "i", "kind", "a_{i-1}", "alpha_{i-1}", "d_i", "theta_i");
    for (i, j) in arm.joints().iter().enumerate() {
        let kind = match j.kind() {
            JointKind::Revolute => "R",
            JointKind::Prismatic => "P",
        };
        println!("{:>3} {:>6} {:>10.4} {:>12.4} {:>8.4} {:>10}", i + 1, kind, j.a(), j.alpha(), j.d(), "q");
    }
    let tool = arm.tool().translation.vector;
    println!("tool (bucket tip) in frame {{4}}: ({}, {}, {})", tool.x, tool.y, tool.z);

    let q = Vector4::new(0.0, -FRAC_PI_4, FRAC_PI_4, 0.0);
    let p = arm.fk(&q).translation.vector;
    println!();
    println!("Forward kinematics at q = (0, -pi/4, pi/4, 0):");
    println!("  bucket tip = ({:.4}, {:.4}, {:.4})", p.x, p.y, p.z);
}
