//! Per-joint velocity and acceleration limits.

use crate::RetimeError;

/// Per-joint limits: `|qd_j| <= vmax[j]` and `|qdd_j| <= amax[j]`, in rad/s and rad/s² (m/s and m/s²
/// for prismatic joints). Validated when built: finite and not negative. A zero limit is allowed for a
/// joint that does not move along the path; retiming refuses it for one that does.
///
/// ```
/// use kin_motion::{JointLimits, RetimeError};
///
/// let limits = JointLimits::new(&[2.0, 2.0], &[10.0, 5.0])?;
/// assert_eq!(limits.dof(), 2);
/// assert_eq!(
///     JointLimits::new(&[2.0, -1.0], &[10.0, 5.0]),
///     Err(RetimeError::InvalidLimit { what: "vmax", joint: 1, value: -1.0 })
/// );
/// # Ok::<(), RetimeError>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct JointLimits {
    vmax: Vec<f64>,
    amax: Vec<f64>,
}

impl JointLimits {
    /// Limits from one velocity and one acceleration bound per joint.
    ///
    /// Errors: [`RetimeError::LimitsLength`] when `amax` is not as long as `vmax`,
    /// [`RetimeError::InvalidLimit`] for a NaN, infinite or negative value.
    pub fn new(vmax: &[f64], amax: &[f64]) -> Result<Self, RetimeError> {
        if amax.len() != vmax.len() {
            return Err(RetimeError::LimitsLength { what: "amax", expected: vmax.len(), found: amax.len() });
        }
        for (what, values) in [("vmax", vmax), ("amax", amax)] {
            if let Some((joint, &value)) = values.iter().enumerate().find(|(_, v)| !(v.is_finite() && **v >= 0.0)) {
                return Err(RetimeError::InvalidLimit { what, joint, value });
            }
        }
        Ok(Self { vmax: vmax.to_vec(), amax: amax.to_vec() })
    }

    /// The number of joints.
    pub fn dof(&self) -> usize {
        self.vmax.len()
    }

    /// The velocity limits.
    pub fn vmax(&self) -> &[f64] {
        &self.vmax
    }

    /// The acceleration limits.
    pub fn amax(&self) -> &[f64] {
        &self.amax
    }
}
