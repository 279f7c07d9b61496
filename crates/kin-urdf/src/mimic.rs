//! Mimic joints: movable joints whose value follows another joint's.
//!
//! A URDF `<mimic joint="m" multiplier="k" offset="c"/>` makes a joint's value `k * q_m + c`. On a
//! path, the converted table keeps one modified-DH row per movable joint, mimic joints included, and a
//! [`Coupling`] says how the rows follow the path's *coordinates*: the movable joints that mimic no
//! other, and the joints the mimic joints follow (which may lie off the path, as the Panda's second
//! finger follows the first). This is Pinocchio's model since 3.x (`buildModelFromUrdf(.., mimic=True)`):
//! a mimic joint has no coordinate of its own, and its Jacobian column adds into its master's, times the
//! multiplier.

use kin_core::{DynChain, JointKind, KinError, Limits, MAX_DOF};
use nalgebra::{DMatrix, Dyn, Isometry3, IsometryMatrix3, Matrix, MatrixViewMut, StorageMut};

/// What a mimic joint follows: its value is `multiplier * q[master] + offset` (radians or metres).
///
/// A mimic of a mimic is followed to the joint that mimics none, and the factors are composed.
#[derive(Debug, Clone, PartialEq)]
pub struct Mimic {
    /// The joint whose value the mimic joint follows (one that mimics no other).
    pub master: String,
    /// The factor on the master's value.
    pub multiplier: f64,
    /// The value added (radians or metres).
    pub offset: f64,
}

/// Where one row of a table gets its value: `multiplier * q[coordinate] + offset`.
#[derive(Debug, Clone, PartialEq)]
pub struct RowSource {
    /// The URDF joint of the row.
    pub joint: String,
    /// The index of the coordinate it follows, in [`Coupling::names`].
    pub coordinate: usize,
    /// The factor on the coordinate (1 for a joint that mimics none).
    pub multiplier: f64,
    /// The value added (0 for a joint that mimics none).
    pub offset: f64,
}

/// How the rows of a converted path (one per movable joint) follow the path's coordinates.
///
/// The coordinates are the movable joints that mimic no other and the masters of the mimic joints,
/// each once, in the order they first appear from the base (a mimic joint appears as its master). For a
/// path without mimic joints every row is its own coordinate and the coupling is the identity
/// ([`Coupling::is_identity`]).
///
/// The coordinates' limits are the URDF limits of their joints (a master's, for a master off the path).
/// A mimic joint's own limits are not checked, as in Pinocchio, whose model keeps no coordinate for it.
///
/// ```
/// let xml = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/data/urdf/panda.urdf"))?;
/// let path = kin_urdf::Urdf::parse(&xml)?.path("panda_link0", "panda_rightfinger")?;
/// let coupling = path.coupling();
/// assert_eq!((path.dof(), coupling.dof()), (8, 8));
/// // The right finger's joint follows the left finger's, which is off the path.
/// assert_eq!(coupling.names[7], "panda_finger_joint1");
/// assert_eq!(coupling.rows[7].joint, "panda_finger_joint2");
/// assert!(!coupling.is_identity());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Coupling {
    /// The coordinates' names (URDF joint names), in the order of `q`.
    pub names: Vec<String>,
    /// The coordinates' kinds (continuous joints are revolute).
    pub kinds: Vec<JointKind>,
    /// The coordinates' limits, as their joints' in the URDF.
    pub limits: Vec<Limits<f64>>,
    /// One entry per row of the table, in chain order.
    pub rows: Vec<RowSource>,
}

fn length(what: &'static str, expected: usize, found: usize) -> Result<(), KinError> {
    if expected == found { Ok(()) } else { Err(KinError::LengthMismatch { what, expected, found }) }
}

impl Coupling {
    /// The number of coordinates: the length of `q`.
    pub fn dof(&self) -> usize {
        self.names.len()
    }

    /// Whether every row is its own coordinate (no mimic joint on the path).
    pub fn is_identity(&self) -> bool {
        self.rows.len() == self.names.len()
            && self.rows.iter().enumerate().all(|(i, r)| r.coordinate == i && r.joint == self.names[i])
    }

    /// The mimic rows: `(row joint, master, multiplier, offset)`, in chain order.
    pub fn mimics(&self) -> impl Iterator<Item = (&str, &str, f64, f64)> {
        self.rows
            .iter()
            .filter(|r| self.names.get(r.coordinate) != Some(&r.joint))
            .map(|r| (r.joint.as_str(), self.names[r.coordinate].as_str(), r.multiplier, r.offset))
    }

    /// Writes each row's joint value for the coordinates `q` into `out`:
    /// `out[r] = multiplier_r * q[coordinate_r] + offset_r`. Allocates nothing. Non-finite values pass
    /// through.
    ///
    /// # Errors
    /// [`KinError::LengthMismatch`] (`"q"`, `"out"`) unless `q` has [`Coupling::dof`] values and `out`
    /// one per row.
    pub fn joint_values_into(&self, q: &[f64], out: &mut [f64]) -> Result<(), KinError> {
        length("q", self.dof(), q.len())?;
        length("out", self.rows.len(), out.len())?;
        for (o, r) in out.iter_mut().zip(&self.rows) {
            *o = r.multiplier * q[r.coordinate] + r.offset;
        }
        Ok(())
    }

    /// Each row's joint value for the coordinates `q` (see [`Coupling::joint_values_into`]).
    ///
    /// # Errors
    /// [`KinError::LengthMismatch`] unless `q` has [`Coupling::dof`] values.
    pub fn joint_values(&self, q: &[f64]) -> Result<Vec<f64>, KinError> {
        let mut out = vec![0.0; self.rows.len()];
        self.joint_values_into(q, &mut out)?;
        Ok(out)
    }

    /// The rows' joint values on the stack, for the chain's kinematics.
    fn stack_values(&self, chain: &DynChain<f64>, q: &[f64]) -> Result<([f64; MAX_DOF], usize), KinError> {
        length("rows", chain.dof(), self.rows.len())?;
        let mut values = [0.0; MAX_DOF];
        self.joint_values_into(q, &mut values[..self.rows.len()])?;
        Ok((values, self.rows.len()))
    }

    /// The tool pose of `chain` (the table's rows) at the coordinates `q`. Allocates nothing; a
    /// non-finite coordinate gives a non-finite pose, as [`DynChain::fk`].
    ///
    /// # Errors
    /// [`KinError::LengthMismatch`] for a `q` of the wrong length or a chain of another row count.
    pub fn fk(&self, chain: &DynChain<f64>, q: &[f64]) -> Result<Isometry3<f64>, KinError> {
        let (values, n) = self.stack_values(chain, q)?;
        chain.fk(&values[..n])
    }

    /// [`Coupling::fk`] with the rotation as a matrix.
    ///
    /// # Errors
    /// As [`Coupling::fk`].
    pub fn fk_matrix(&self, chain: &DynChain<f64>, q: &[f64]) -> Result<IsometryMatrix3<f64>, KinError> {
        let (values, n) = self.stack_values(chain, q)?;
        chain.fk_matrix(&values[..n])
    }

    /// Every row's frame of `chain` at the coordinates `q`, in chain order (the tool not applied):
    /// the URDF's mimic joints move their links as the URDF says.
    ///
    /// # Errors
    /// As [`Coupling::fk`].
    pub fn link_frames(&self, chain: &DynChain<f64>, q: &[f64]) -> Result<Vec<Isometry3<f64>>, KinError> {
        let (values, n) = self.stack_values(chain, q)?;
        chain.link_frames(&values[..n])
    }

    /// The geometric Jacobian of `chain`'s tool origin in its world (base) frame, rows
    /// `(vx, vy, vz, wx, wy, wz)`, one column per coordinate: the rows' columns, each times its
    /// multiplier, summed into its coordinate's. Writes into `out` (6 x [`Coupling::dof`]) and allocates
    /// nothing.
    ///
    /// # Errors
    /// [`KinError::LengthMismatch`] (`"out"`) for an `out` of another shape, and as [`Coupling::fk`].
    pub fn jacobian_into<S: StorageMut<f64, Dyn, Dyn>>(
        &self,
        chain: &DynChain<f64>,
        q: &[f64],
        out: &mut Matrix<f64, Dyn, Dyn, S>,
    ) -> Result<(), KinError> {
        length("out", 6 * self.dof(), out.nrows() * out.ncols())?;
        length("out", self.dof(), out.ncols())?;
        let (values, n) = self.stack_values(chain, q)?;
        let mut buf = [0.0; 6 * MAX_DOF];
        let mut rows = MatrixViewMut::from_slice_generic(&mut buf[..6 * n], Dyn(6), Dyn(n));
        chain.jacobian_into(&values[..n], &mut rows)?;
        out.fill(0.0);
        for (r, source) in self.rows.iter().enumerate() {
            let mut column = out.column_mut(source.coordinate);
            column.axpy(source.multiplier, &rows.column(r), 1.0);
        }
        Ok(())
    }

    /// [`Coupling::jacobian_into`] into a new 6 x [`Coupling::dof`] matrix.
    ///
    /// # Errors
    /// As [`Coupling::fk`].
    pub fn jacobian(&self, chain: &DynChain<f64>, q: &[f64]) -> Result<DMatrix<f64>, KinError> {
        let mut out = DMatrix::zeros(6, self.dof());
        self.jacobian_into(chain, q, &mut out)?;
        Ok(out)
    }

    /// Whether every coordinate is within its limits, as [`Limits::contains`] decides.
    ///
    /// # Errors
    /// [`KinError::LengthMismatch`] unless `q` has [`Coupling::dof`] values.
    pub fn within_limits(&self, q: &[f64]) -> Result<bool, KinError> {
        length("q", self.dof(), q.len())?;
        Ok(self.limits.iter().zip(q).all(|(l, &x)| l.contains(x)))
    }

    /// The middle of every coordinate's range (0 for a continuous one).
    pub fn limit_centres(&self) -> Vec<f64> {
        self.limits.iter().map(|l| l.centre().unwrap_or(0.0)).collect()
    }
}

/// A path's chain with its coupling: kinematics in the path's coordinates, mimic joints following
/// their masters. For a path without mimic joints it is the chain itself.
///
/// ```
/// let xml = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/data/urdf/panda.urdf"))?;
/// let urdf = kin_urdf::Urdf::parse(&xml)?;
/// let right = urdf.path("panda_link0", "panda_rightfinger")?.table()?.to_mimic_chain()?;
/// let left = urdf.path("panda_link0", "panda_leftfinger")?.table()?.to_mimic_chain()?;
/// let q = [0.1, -0.3, 0.2, -2.0, 0.1, 1.9, 0.7, 0.03]; // the last: the left finger's joint
/// // The fingers open symmetrically: 2 x 0.03 m apart, along the hand's y axis.
/// let (l, r) = (left.fk(&q)?, right.fk(&q)?);
/// let gap = l.inverse() * r;
/// assert!((gap.translation.vector.norm() - 0.06).abs() < 1e-12);
/// assert_eq!(right.jacobian(&q)?.ncols(), 8);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct MimicChain {
    chain: DynChain<f64>,
    coupling: Coupling,
}

impl MimicChain {
    /// The chain of the table's rows, one per movable joint (its `q` is the rows' joint values).
    pub fn chain(&self) -> &DynChain<f64> {
        &self.chain
    }

    /// How the rows follow the coordinates.
    pub fn coupling(&self) -> &Coupling {
        &self.coupling
    }

    /// The chain and the coupling.
    pub fn into_parts(self) -> (DynChain<f64>, Coupling) {
        (self.chain, self.coupling)
    }

    /// The number of coordinates: the length of `q`.
    pub fn dof(&self) -> usize {
        self.coupling.dof()
    }

    /// The coordinates' names, in the order of `q`.
    pub fn names(&self) -> &[String] {
        &self.coupling.names
    }

    /// The tip link's pose in the base link's frame at the coordinates `q` ([`Coupling::fk`]).
    ///
    /// # Errors
    /// As [`Coupling::fk`].
    pub fn fk(&self, q: &[f64]) -> Result<Isometry3<f64>, KinError> {
        self.coupling.fk(&self.chain, q)
    }

    /// Every row's frame at the coordinates `q` ([`Coupling::link_frames`]).
    ///
    /// # Errors
    /// As [`Coupling::fk`].
    pub fn link_frames(&self, q: &[f64]) -> Result<Vec<Isometry3<f64>>, KinError> {
        self.coupling.link_frames(&self.chain, q)
    }

    /// The 6 x [`MimicChain::dof`] geometric Jacobian in the coordinates ([`Coupling::jacobian`]).
    ///
    /// # Errors
    /// As [`Coupling::fk`].
    pub fn jacobian(&self, q: &[f64]) -> Result<DMatrix<f64>, KinError> {
        self.coupling.jacobian(&self.chain, q)
    }

    /// The rows' joint values at the coordinates `q` ([`Coupling::joint_values`]).
    ///
    /// # Errors
    /// As [`Coupling::joint_values`].
    pub fn joint_values(&self, q: &[f64]) -> Result<Vec<f64>, KinError> {
        self.coupling.joint_values(q)
    }

    /// Whether every coordinate is within its limits ([`Coupling::within_limits`]).
    ///
    /// # Errors
    /// As [`Coupling::within_limits`].
    pub fn within_limits(&self, q: &[f64]) -> Result<bool, KinError> {
        self.coupling.within_limits(q)
    }

    /// The middle of every coordinate's range.
    pub fn limit_centres(&self) -> Vec<f64> {
        self.coupling.limit_centres()
    }
}

impl crate::DhTable {
    /// The table as a chain with its coupling, sized at run time: kinematics in the path's
    /// coordinates (see [`Coupling`]). Works for every table; for one without mimic joints
    /// [`DhTable::to_dyn_chain`](crate::DhTable::to_dyn_chain) gives the same kinematics directly.
    ///
    /// # Errors
    /// As [`DhTable::to_dyn_chain`](crate::DhTable::to_dyn_chain).
    pub fn to_mimic_chain(&self) -> Result<MimicChain, crate::UrdfError> {
        Ok(MimicChain { chain: self.to_row_chain()?, coupling: self.coupling.clone() })
    }
}
