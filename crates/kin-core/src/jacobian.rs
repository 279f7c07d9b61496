//! Geometric Jacobians and manipulability, from the same one-pass walk as forward kinematics.

use nalgebra::{IsometryMatrix3, Point3, RealField, SMatrix, SVector, Vector3};

use crate::kinematics::Frame;
use crate::{Chain, JointKind};

impl<T: RealField + Copy, const N: usize> Chain<T, N> {
    /// Walks the chain once and returns the joint axes, their origins (world) and the frame {N}.
    #[inline(always)]
    fn axes(&self, q: &SVector<T, N>) -> ([Vector3<T>; N], [Vector3<T>; N], Frame<T>) {
        let mut z = [Vector3::zeros(); N];
        let mut p = [Vector3::zeros(); N];
        let last = self.walk(q, |i, f| {
            z[i] = f.z;
            p[i] = f.p;
        });
        (z, p, last)
    }

    /// The geometric Jacobian of the world point `point` (moving with the last link), world frame.
    #[inline(always)]
    fn jacobian_of(&self, z: &[Vector3<T>; N], p: &[Vector3<T>; N], point: &Vector3<T>) -> SMatrix<T, 6, N> {
        let mut j = SMatrix::<T, 6, N>::zeros();
        for i in 0..N {
            let (v, w) = match self.joints[i].kind() {
                JointKind::Revolute => (z[i].cross(&(point - p[i])), z[i]),
                JointKind::Prismatic => (z[i], Vector3::zeros()),
            };
            j.fixed_view_mut::<3, 1>(0, i).copy_from(&v);
            j.fixed_view_mut::<3, 1>(3, i).copy_from(&w);
        }
        j
    }

    /// The geometric Jacobian of the tool frame's origin, expressed in the world frame.
    ///
    /// Rows `(v_x, v_y, v_z, w_x, w_y, w_z)`: `[v; w] = J(q) * q_dot` is the linear velocity of the tool
    /// origin and the angular velocity of the tool, both in world coordinates. Column i belongs to joint i:
    /// `[z_i x (p_tool - p_i); z_i]` for a revolute joint, `[z_i; 0]` for a prismatic one, with `z_i`
    /// and `p_i` the axis and origin of frame {i}. Computed in one pass with the forward kinematics;
    /// allocates nothing. A non-finite joint value gives non-finite entries.
    ///
    /// ```
    /// use kin_core::{Chain, Joint};
    /// use nalgebra::Vector1;
    ///
    /// // One link of length 2 turning about z: the tip moves along +y at 2 m/rad.
    /// let c: Chain<f64, 1> = Chain::new([Joint::revolute(0.0, 0.0, 0.0, 0.0)])?
    ///     .with_tool(nalgebra::Translation3::new(2.0, 0.0, 0.0).into());
    /// let j = c.jacobian(&Vector1::new(0.0));
    /// assert_eq!(j.column(0).as_slice(), &[0.0, 2.0, 0.0, 0.0, 0.0, 1.0]);
    /// # Ok::<(), kin_core::KinError>(())
    /// ```
    pub fn jacobian(&self, q: &SVector<T, N>) -> SMatrix<T, 6, N> {
        self.fk_and_jacobian(q).1
    }

    /// The tool pose ([`Chain::fk_matrix`]) and the world-frame Jacobian ([`Chain::jacobian`]) from one pass.
    pub fn fk_and_jacobian(&self, q: &SVector<T, N>) -> (IsometryMatrix3<T>, SMatrix<T, 6, N>) {
        let (z, p, last) = self.axes(q);
        let tool = self.tool_frame(&last);
        (tool.to_isometry_matrix(), self.jacobian_of(&z, &p, &tool.p))
    }

    /// The geometric Jacobian of the tool origin expressed in the tool frame (the body Jacobian at the
    /// tool): the world-frame Jacobian with both blocks rotated by `R_tool^T`.
    ///
    /// ```
    /// use kin_core::{Chain, Joint};
    /// use nalgebra::Vector1;
    ///
    /// let c: Chain<f64, 1> = Chain::new([Joint::revolute(0.0, 0.0, 0.0, 0.0)])?
    ///     .with_tool(nalgebra::Translation3::new(2.0, 0.0, 0.0).into());
    /// let q = Vector1::new(1.0);
    /// // In the tool frame the tip always moves along its own y axis.
    /// let j = c.jacobian_in_tool_frame(&q);
    /// assert!((j[(1, 0)] - 2.0).abs() < 1e-15 && j[(0, 0)].abs() < 1e-15);
    /// # Ok::<(), kin_core::KinError>(())
    /// ```
    pub fn jacobian_in_tool_frame(&self, q: &SVector<T, N>) -> SMatrix<T, 6, N> {
        let (z, p, last) = self.axes(q);
        let tool = self.tool_frame(&last);
        let rt = tool.rotation().transpose();
        let mut j = self.jacobian_of(&z, &p, &tool.p);
        for i in 0..N {
            let v = rt * j.fixed_view::<3, 1>(0, i);
            let w = rt * j.fixed_view::<3, 1>(3, i);
            j.fixed_view_mut::<3, 1>(0, i).copy_from(&v);
            j.fixed_view_mut::<3, 1>(3, i).copy_from(&w);
        }
        j
    }

    /// The world-frame geometric Jacobian of a point fixed on the last link, given in frame {N}
    /// (the same convention as [`Chain::transform_point`]); rows as in [`Chain::jacobian`].
    ///
    /// ```
    /// use kin_core::{Chain, Joint};
    /// use nalgebra::{Point3, Vector1};
    ///
    /// let c: Chain<f64, 1> = Chain::new([Joint::revolute(0.0, 0.0, 0.0, 0.0)])?
    ///     .with_tool(nalgebra::Translation3::new(2.0, 0.0, 0.0).into());
    /// let q = Vector1::new(0.2);
    /// // The tool origin is the point (2, 0, 0) of frame {1}.
    /// assert_eq!(c.jacobian_at(&q, &Point3::new(2.0, 0.0, 0.0)), c.jacobian(&q));
    /// # Ok::<(), kin_core::KinError>(())
    /// ```
    pub fn jacobian_at(&self, q: &SVector<T, N>, point: &Point3<T>) -> SMatrix<T, 6, N> {
        let (z, p, last) = self.axes(q);
        self.jacobian_of(&z, &p, &last.apply(&point.coords))
    }

    /// The 3xN position Jacobian of the tool origin (the linear rows of [`Chain::jacobian`]).
    pub fn position_jacobian(&self, q: &SVector<T, N>) -> SMatrix<T, 3, N> {
        self.jacobian(q).fixed_rows::<3>(0).into_owned()
    }

    /// Yoshikawa's manipulability of the tool, `sqrt(det(J J^T))` for `N >= 6`, and in general the
    /// product of the `min(N, 6)` singular values of the world-frame Jacobian (for `N < 6`,
    /// `det(J J^T)` is always 0, and the product equals `sqrt(det(J^T J))`). Zero at a singularity;
    /// computed from the determinant of the smaller Gram matrix (`J^T J` or `J J^T`) by pivoted
    /// elimination, so it is finite for any finite `q`.
    ///
    /// ```
    /// use kin_core::{Chain, Joint};
    /// use nalgebra::Vector2;
    ///
    /// // A planar two-link arm with unit links: w = |sin q2| for its (v_x, v_y) part, and the
    /// // 6x2 Jacobian adds the two unit z rotations.
    /// let c: Chain<f64, 2> =
    ///     Chain::new([Joint::revolute(0.0, 0.0, 0.0, 0.0), Joint::revolute(1.0, 0.0, 0.0, 0.0)])?
    ///         .with_tool(nalgebra::Translation3::new(1.0, 0.0, 0.0).into());
    /// assert!(c.manipulability(&Vector2::new(0.3, 0.0)) > 0.0); // rotations keep rank 2
    /// # Ok::<(), kin_core::KinError>(())
    /// ```
    pub fn manipulability(&self, q: &SVector<T, N>) -> T {
        let j = self.jacobian(q);
        // The smaller Gram matrix: its determinant is the product of the squared singular values.
        let det = if N <= 6 { determinant(j.transpose() * j) } else { determinant(j * j.transpose()) };
        det.max(T::zero()).sqrt()
    }
}

/// The determinant of a small square matrix by Gaussian elimination with partial pivoting: the product
/// of the pivots (0 as soon as a column has no non-zero pivot left). Needs no dimension traits, so it
/// works for any `D`, and never divides by zero.
fn determinant<T: RealField + Copy, const D: usize>(mut a: SMatrix<T, D, D>) -> T {
    let mut det = T::one();
    for k in 0..D {
        let mut pivot = k;
        for r in k + 1..D {
            if a[(r, k)].abs() > a[(pivot, k)].abs() {
                pivot = r;
            }
        }
        let p = a[(pivot, k)];
        if p == T::zero() {
            return T::zero();
        }
        if pivot != k {
            a.swap_rows(k, pivot);
            det = -det;
        }
        det *= p;
        for r in k + 1..D {
            let f = a[(r, k)] / p;
            for c in k..D {
                let v = a[(k, c)];
                a[(r, c)] -= f * v;
            }
        }
    }
    det
}
