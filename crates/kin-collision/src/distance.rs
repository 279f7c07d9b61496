//! Signed distances from a ball to each kind of obstacle, and their gradients.
//!
//! Each function takes the ball's centre `c` and radius `r` in the scalar `T` of the chain (so that
//! dual numbers carry derivatives through them) and the obstacle in `f64`, and returns
//! `(distance, direction)`: the signed distance between the two solids (positive: the gap between
//! them; negative: the depth of penetration, the least distance the ball must move to be free), and
//! the unit vector along which moving `c` increases the distance fastest (the gradient of the
//! distance with respect to `c`, where it exists; at the few points where it does not, such as a
//! ball centred on a box's centre, one of the directions of steepest increase). All are exact (closed
//! forms); none allocates. A non-finite input gives a non-finite distance.

use nalgebra::{Point3, RealField, Vector3};

use crate::{Capsule, Cuboid, Cylinder, HalfSpace, Sphere};

#[inline(always)]
fn t<T: RealField + Copy>(x: f64) -> T {
    T::from_subset(&x)
}

#[inline(always)]
fn tp<T: RealField + Copy>(p: &Point3<f64>) -> Vector3<T> {
    Vector3::new(t(p.x), t(p.y), t(p.z))
}

/// `v / |v|`, or `fallback` when `v` is zero.
#[inline(always)]
fn unit_or<T: RealField + Copy>(v: Vector3<T>, fallback: Vector3<T>) -> (T, Vector3<T>) {
    let n = v.norm();
    if n > T::zero() { (n, v / n) } else { (n, fallback) }
}

/// Between two balls: `|c - s.center| - r - s.radius`.
pub fn to_sphere<T: RealField + Copy>(c: &Vector3<T>, r: T, s: &Sphere) -> (T, Vector3<T>) {
    let (n, u) = unit_or(c - tp(&s.center), Vector3::z());
    (n - r - t(s.radius), u)
}

/// Between a ball and a box (the box's signed distance function at `c`, less `r`).
pub fn to_box<T: RealField + Copy>(c: &Vector3<T>, r: T, b: &Cuboid) -> (T, Vector3<T>) {
    let rot = b.rotation.to_rotation_matrix();
    let m = rot.matrix();
    let d = c - tp(&b.center);
    // The centre in the box's frame: R^T d.
    let local = Vector3::new(
        t::<T>(m[(0, 0)]) * d.x + t::<T>(m[(1, 0)]) * d.y + t::<T>(m[(2, 0)]) * d.z,
        t::<T>(m[(0, 1)]) * d.x + t::<T>(m[(1, 1)]) * d.y + t::<T>(m[(2, 1)]) * d.z,
        t::<T>(m[(0, 2)]) * d.x + t::<T>(m[(1, 2)]) * d.y + t::<T>(m[(2, 2)]) * d.z,
    );
    let h = Vector3::new(t::<T>(b.half_extents.x), t(b.half_extents.y), t(b.half_extents.z));
    // Per axis: how far beyond the face (positive outside), and the face's outward sign.
    let mut q = Vector3::zeros();
    let mut sign = Vector3::zeros();
    for k in 0..3 {
        let s = if local[k] < T::zero() { -T::one() } else { T::one() };
        q[k] = local[k] * s - h[k];
        sign[k] = s;
    }
    let outside = Vector3::new(q.x.max(T::zero()), q.y.max(T::zero()), q.z.max(T::zero()));
    let (dist, grad_local) = if outside.iter().any(|v| *v > T::zero()) {
        let n = outside.norm();
        (n, outside.component_mul(&sign) / n)
    } else {
        // Inside: the nearest face, the largest of q.
        let k = if q.x >= q.y && q.x >= q.z {
            0
        } else if q.y >= q.z {
            1
        } else {
            2
        };
        let mut g = Vector3::zeros();
        g[k] = sign[k];
        (q[k], g)
    };
    let grad = Vector3::new(
        t::<T>(m[(0, 0)]) * grad_local.x + t::<T>(m[(0, 1)]) * grad_local.y + t::<T>(m[(0, 2)]) * grad_local.z,
        t::<T>(m[(1, 0)]) * grad_local.x + t::<T>(m[(1, 1)]) * grad_local.y + t::<T>(m[(1, 2)]) * grad_local.z,
        t::<T>(m[(2, 0)]) * grad_local.x + t::<T>(m[(2, 1)]) * grad_local.y + t::<T>(m[(2, 2)]) * grad_local.z,
    );
    (dist - r, grad)
}

/// Between a ball and a capsule: the distance from `c` to the segment, less both radii.
pub fn to_capsule<T: RealField + Copy>(c: &Vector3<T>, r: T, k: &Capsule) -> (T, Vector3<T>) {
    let (a, b) = (tp::<T>(&k.a), tp::<T>(&k.b));
    let ab = b - a;
    let len2 = ab.norm_squared();
    let s = if len2 > T::zero() { ((c - a).dot(&ab) / len2).clamp(T::zero(), T::one()) } else { T::zero() };
    let fallback = if len2 > T::zero() { ab.cross(&Vector3::x()).try_normalize(T::zero()) } else { None };
    let (n, u) = unit_or(c - (a + ab * s), fallback.unwrap_or(Vector3::z()));
    (n - r - t(k.radius), u)
}

/// Between a ball and a solid cylinder with flat ends.
pub fn to_cylinder<T: RealField + Copy>(c: &Vector3<T>, r: T, k: &Cylinder) -> (T, Vector3<T>) {
    let (a, b) = (tp::<T>(&k.a), tp::<T>(&k.b));
    let axis = b - a;
    let len = axis.norm();
    let u = axis / len;
    let half = len / t::<T>(2.0);
    let rel: Vector3<T> = c - (a + b) / t::<T>(2.0);
    // Axial coordinate from the middle, and the radial part.
    let z = rel.dot(&u);
    let radial = rel - u * z;
    let rho = radial.norm();
    let side = if rho > T::zero() {
        radial / rho
    } else {
        // On the axis: any direction normal to it.
        let trial = if u.x.abs() < t(0.9) { Vector3::x() } else { Vector3::y() };
        let n = trial - u * u.dot(&trial);
        n / n.norm()
    };
    let sz = if z < T::zero() { -T::one() } else { T::one() };
    let dr = rho - t(k.radius);
    let dz = z * sz - half;
    let (dist, grad) = if dr > T::zero() && dz > T::zero() {
        // Beyond the rim: the distance to the circle.
        let n = (dr * dr + dz * dz).sqrt();
        (n, (side * dr + u * (sz * dz)) / n)
    } else if dr > T::zero() {
        (dr, side)
    } else if dz > T::zero() || dz > dr {
        (dz, u * sz)
    } else {
        (dr, side)
    };
    (dist - r, grad)
}

/// Between a ball and a half-space: `normal · c - offset - r`.
pub fn to_half_space<T: RealField + Copy>(c: &Vector3<T>, r: T, h: &HalfSpace) -> (T, Vector3<T>) {
    let n = Vector3::new(t::<T>(h.normal.x), t(h.normal.y), t(h.normal.z));
    (n.dot(c) - t(h.offset) - r, n)
}

/// Between a ball and the ball of radius `pr` at the point `p` (a point of a cloud).
pub fn to_point<T: RealField + Copy>(c: &Vector3<T>, r: T, p: &Point3<f64>, pr: f64) -> (T, Vector3<T>) {
    to_sphere(c, r, &Sphere { center: *p, radius: pr })
}
