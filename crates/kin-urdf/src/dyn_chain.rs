//! URDF paths into chains sized at run time.

use kin_core::{DynChain, KinError, with_dof};
use nalgebra::RealField;

use crate::{DhTable, Urdf, UrdfError, UrdfPath};

impl Urdf {
    /// The path from `base` to `tip`, with either end left out taken from the tree: the root for
    /// `base`, the only leaf for `tip`; both out, the whole robot when it is one unbranched chain.
    ///
    /// # Errors
    /// [`UrdfError::NotSerial`] if an end is left out and the tree has more than one root (for `base`)
    /// or leaf (for `tip`); then the errors of [`Urdf::path`].
    ///
    /// ```
    /// let xml = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../tests/data/urdf/panda.urdf"))?;
    /// let urdf = kin_urdf::Urdf::parse(&xml)?;
    /// let path = urdf.path_or_serial(None, Some("panda_link8"))?;
    /// assert_eq!((path.base_link(), path.dof()), ("panda_link0", 7));
    /// assert!(urdf.path_or_serial(None, None).is_err()); // the hand has fingers: which tip?
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn path_or_serial(&self, base: Option<&str>, tip: Option<&str>) -> Result<UrdfPath, UrdfError> {
        let not_serial = || UrdfError::NotSerial {
            roots: self.roots().iter().map(|s| s.to_string()).collect(),
            leaves: self.leaves().iter().map(|s| s.to_string()).collect(),
        };
        let roots = self.roots();
        let leaves = self.leaves();
        let base = match (base, roots.as_slice()) {
            (Some(b), _) => b,
            (None, [root]) => root,
            (None, _) => return Err(not_serial()),
        };
        let tip = match (tip, leaves.as_slice()) {
            (Some(t), _) => t,
            (None, [leaf]) => leaf,
            (None, _) => return Err(not_serial()),
        };
        self.path(base, tip)
    }
}

impl DhTable {
    /// The table as a chain sized at run time, in the scalar type `T`: [`DhTable::to_chain`] with
    /// `N` the table's length.
    ///
    /// # Errors
    /// [`UrdfError::Chain`] with [`KinError::UnsupportedDof`] for no joints or more than
    /// [`kin_core::MAX_DOF`], and the errors of [`DhTable::to_chain`] ([`UrdfError::MimicJoint`] for a
    /// mimic joint on the path: [`DhTable::to_mimic_chain`] takes those).
    ///
    /// ```
    /// let xml = r#"<robot name="r"><link name="a"/><link name="b"/>
    ///   <joint name="j" type="continuous"><parent link="a"/><child link="b"/></joint></robot>"#;
    /// let chain = kin_urdf::load_table(xml, "a", "b")?.to_dyn_chain::<f64>()?;
    /// assert_eq!(chain.dof(), 1);
    /// # Ok::<(), kin_urdf::UrdfError>(())
    /// ```
    pub fn to_dyn_chain<T: RealField + Copy>(&self) -> Result<DynChain<T>, UrdfError> {
        with_dof!(self.dof(), N => self.to_chain::<T, N>().map(DynChain::from),
            _ => Err(UrdfError::Chain(KinError::UnsupportedDof { found: self.dof() })))
    }

    /// The rows as a chain of independent joints, mimic rows included (for [`crate::MimicChain`]).
    pub(crate) fn to_row_chain(&self) -> Result<DynChain<f64>, UrdfError> {
        with_dof!(self.dof(), N => self.rows_chain::<f64, N>().map(DynChain::from),
            _ => Err(UrdfError::Chain(KinError::UnsupportedDof { found: self.dof() })))
    }
}
