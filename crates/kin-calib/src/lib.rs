//! Kinematic calibration of kin chains: identify a real arm's modified-DH table, base and tool from
//! measured tool positions or poses.
//!
//! The entry is [`calibrate`]: a nominal [`Chain<f64, N>`](kin_core::Chain), the [`Measurement`]s
//! (built in code, or read from CSV by [`read_csv`] for a number of joints known at run time) and the
//! [`Options`]; it returns a [`Calibration`] with the calibrated chain, the statistics and a
//! [`Report`] that prints as text and serialises to JSON.
//!
//! Conventions: metres and radians; the measured position is the tool point's in the world (the
//! chain's base and tool included); joint indices in code are zero-based, parameter names one-based
//! (`d1` is row 1's `d`).
//!
//! ```
//! use kin_calib::{calibrate, read_csv, Options};
//!
//! // A one-joint arm whose link is 1 mm longer than its drawing, measured at four angles.
//! let drawing: kin_core::Chain<f64, 1> = kin_core::Chain::new([kin_core::Joint::revolute(0.0, 0.0, 0.0, 0.0)])?
//!     .with_tool(nalgebra::Translation3::new(0.5, 0.0, 0.0).into());
//! let csv = "q1,x,y,z\n0,0.501,0.0,0\n1.5,0.03543933803551916,0.4997449882886313,0\n\
//!     3.0,-0.49598624079682313,0.07070112403799347,0\n-1,0.27069145523993804,-0.42157696338875617,0\n\
//!     -2.5,-0.4013729513890138,-0.29983454419608224,0\n2.2,-0.29483905974492824,0.4050566983136146,0\n";
//! let measurements = read_csv(csv, 1)?.to_measurements::<1>()?;
//! let fit = calibrate(&drawing, &measurements, &Options::default())?;
//! assert!(fit.after().max < 1e-12);
//! assert!((fit.chain().tool().translation.vector.norm() - 0.501).abs() < 1e-12);
//! println!("{}", fit.report());
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! # For a command line: `N` known at run time
//!
//! [`calibrate`] is generic over `N` with no further bounds, so a command matches the robot file's
//! number of joints once and runs the sized code; [`read_csv`] checks the file's columns against that
//! run-time number.
//!
//! ```
//! use kin_core::robot_file::RobotFile;
//!
//! /// Calibrated robot file (TOML) and report (text or JSON) for a robot file and a CSV.
//! fn calibrate_file(robot: &RobotFile, csv: &str, json: bool) -> Result<(String, String), Box<dyn std::error::Error>> {
//!     fn run<const N: usize>(robot: &RobotFile, csv: &str, json: bool) -> Result<(String, String), Box<dyn std::error::Error>> {
//!         let nominal: kin_core::Chain<f64, N> = robot.to_chain()?;
//!         let measurements = kin_calib::read_csv(csv, N)?.to_measurements::<N>()?;
//!         let fit = kin_calib::calibrate(&nominal, &measurements, &kin_calib::Options::default())?;
//!         let report = if json { fit.report().to_json() } else { fit.report().to_string() };
//!         Ok((fit.to_robot_file_like(robot).to_toml()?, report))
//!     }
//!     match robot.dof() {
//!         6 => run::<6>(robot, csv, json),
//!         7 => run::<7>(robot, csv, json),
//!         n => Err(format!("{n} joints are not supported").into()),
//!     }
//! }
//!
//! // A simulated campaign for the UR5's robot file.
//! use kin_calib::synthetic::{configurations, measure, perturb, Perturbation};
//! let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../kin-robots/robots/ur5.toml"))?;
//! let robot = RobotFile::from_toml(&text)?;
//! let ur5: kin_core::Chain<f64, 6> = robot.to_chain()?;
//! let truth = perturb(&ur5, &Perturbation::default(), 1);
//! let csv = kin_calib::to_csv(&measure(&truth, &configurations(&ur5, 100, 2), 0.0, 3));
//! let (toml, json) = calibrate_file(&robot, &csv, true)?;
//! let report: serde_json::Value = serde_json::from_str(&json)?;
//! assert!(report["rms_before"].as_f64().unwrap() > 1e-3);
//! assert!(report["rms_after"].as_f64().unwrap() < 1e-9);
//! let calibrated: kin_core::Chain<f64, 6> = RobotFile::from_toml(&toml)?.to_chain()?;
//! let q = nalgebra::SVector::<f64, 6>::from_fn(|i, _| 0.2 * i as f64);
//! assert!((calibrated.fk(&q).translation.vector - truth.fk(&q).translation.vector).norm() < 1e-9);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#![forbid(unsafe_code)]
#![cfg_attr(not(test), deny(clippy::unwrap_used, clippy::expect_used))]

mod error;
mod fit;
mod measurement;
mod model;
mod result;
pub mod synthetic;

pub use error::CalibError;
pub use fit::{Loss, Options, calibrate};
pub use measurement::{Measurement, MeasurementTable, read_csv, to_csv};
pub use model::{Axis, Parameter};
pub use result::{Calibration, FixReason, Fixed, ParameterReport, Report, Residuals, residuals};
