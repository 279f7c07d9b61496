//! The command line's grammar (clap derive).

use clap::{Args, Parser, Subcommand, ValueEnum};
use kin::ik::SolverKind;

/// Robot-arm kinematics: forward kinematics, Jacobians and inverse kinematics of modified-DH chains.
///
/// ROBOT is a built-in robot (excavator, panda, ur5, puma560, stanford), a robot file (.toml, .json)
/// or a URDF (.urdf, .xml; with --base LINK --tip LINK, or neither for a single unbranched chain).
/// Metres and radians; poses are 4x4 row-major matrices in the robot's world frame.
#[derive(Debug, Parser)]
#[command(name = "kin", version, about, long_about = None)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// One verb per job.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Print the modified-DH table, limits, base and tool.
    Inspect {
        /// The robot and its output format.
        #[command(flatten)]
        robot: RobotArgs,
    },
    /// Print the tool pose at a configuration.
    Fk {
        /// The robot and its output format.
        #[command(flatten)]
        robot: RobotArgs,
        /// The joint values, comma-separated (radians, metres).
        #[arg(long, value_name = "Q1,Q2,...", allow_hyphen_values = true)]
        q: String,
    },
    /// Print the 6xN world-frame geometric Jacobian, rows (vx, vy, vz, wx, wy, wz).
    Jacobian {
        /// The robot and its output format.
        #[command(flatten)]
        robot: RobotArgs,
        /// The joint values, comma-separated (radians, metres).
        #[arg(long, value_name = "Q1,Q2,...", allow_hyphen_values = true)]
        q: String,
    },
    /// Solve inverse kinematics for a tool position, or a pose with --quaternion.
    Ik(IkArgs),
    /// Write the chain as a robot file (toml, json) or a URDF.
    Convert {
        /// The robot.
        #[command(flatten)]
        robot: RobotArgs,
        /// The output format.
        #[arg(long, value_enum)]
        to: Format,
        /// The file to write (standard output without it).
        #[arg(short, long, value_name = "FILE")]
        output: Option<String>,
    },
}

/// The robot every command starts from.
#[derive(Debug, Args)]
pub struct RobotArgs {
    /// A built-in name, a robot file or a URDF.
    #[arg(value_name = "ROBOT")]
    pub robot: String,
    /// The URDF link the chain starts at (default: the root).
    #[arg(long, value_name = "LINK")]
    pub base: Option<String>,
    /// The URDF link the chain ends at (default: the only leaf).
    #[arg(long, value_name = "LINK")]
    pub tip: Option<String>,
    /// Print JSON instead of text.
    #[arg(long)]
    pub json: bool,
}

/// `kin ik`'s arguments.
#[derive(Debug, Args)]
pub struct IkArgs {
    /// The robot and its output format.
    #[command(flatten)]
    pub robot: RobotArgs,
    /// The target tool position, metres.
    #[arg(long, value_name = "X,Y,Z", allow_hyphen_values = true)]
    pub position: String,
    /// The target tool orientation as a unit quaternion, scalar last (as in ROS messages).
    #[arg(long, value_name = "QX,QY,QZ,QW", allow_hyphen_values = true)]
    pub quaternion: Option<String>,
    /// The configuration to start from (default: the centres of the joint ranges).
    #[arg(long, value_name = "Q1,Q2,...", allow_hyphen_values = true)]
    pub seed: Option<String>,
    /// The solver: dls (damped least squares), pinv (the pseudo-inverse) or transpose (the Jacobian
    /// transpose).
    #[arg(long, value_name = "SOLVER", default_value = "dls")]
    pub solver: SolverKind,
    /// Attempts from random configurations after the first, if it does not converge.
    #[arg(long, value_name = "K", default_value_t = 100)]
    pub restarts: usize,
}

/// `--to`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Format {
    /// A kin robot file in TOML.
    Toml,
    /// A kin robot file in JSON.
    Json,
    /// A URDF document.
    Urdf,
}
