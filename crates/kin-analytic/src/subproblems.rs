//! Paden–Kahan subproblems on unit axes through the origin (Paden 1985; Kahan's unpublished notes, as
//! collected by Murray, Li and Sastry, *A Mathematical Introduction to Robotic Manipulation*, 1994, §3.2;
//! the formulation of Elias and Wen, "IK-Geo", 2022). Every function here is total: a degenerate case
//! answers `Degenerate`, an impossible one `None`; nothing divides by zero and nothing returns NaN for
//! finite input. Non-finite input gives no roots (comparisons with NaN are false).

use nalgebra::{Matrix3, RealField, Vector3};

/// Up to two angles.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Roots<T> {
    pub n: usize,
    pub v: [T; 2],
    /// Near a double root (a cosine within 1e-6 of ±1, a discriminant nearly 0), where the roots keep
    /// only about `sqrt(eps / distance)` of their digits.
    pub tight: bool,
}

impl<T: RealField + Copy> Roots<T> {
    pub fn none() -> Self {
        Roots { n: 0, v: [T::zero(); 2], tight: false }
    }
    pub fn one(a: T) -> Self {
        Roots { n: 1, v: [a, a], tight: false }
    }
    /// The same roots, marked near a double root.
    pub fn tight(self) -> Self {
        Roots { tight: true, ..self }
    }
    pub fn as_slice(&self) -> &[T] {
        &self.v[..self.n]
    }
}

/// What a one-angle subproblem found.
#[derive(Debug, Clone, Copy)]
pub(crate) enum Angles<T> {
    /// Zero, one or two isolated angles.
    Isolated(Roots<T>),
    /// Every angle solves it (a singular configuration).
    Any,
}

fn cv<T: RealField + Copy>(x: f64) -> T {
    nalgebra::convert(x)
}

fn c<T: RealField + Copy>(x: f64) -> T {
    nalgebra::convert(x)
}

/// Relative slack for "on the boundary" on an exact chain: `|cos| <= 1 + slack` counts as a (double)
/// root.
pub(crate) fn rounding_slack<T: RealField + Copy>() -> T {
    T::default_epsilon() * c(256.0)
}

/// Below this a projected length counts as zero (relative to the lengths involved).
fn tiny<T: RealField + Copy>() -> T {
    T::default_epsilon().sqrt() * c(1e-2)
}

/// `R(k, theta) v` (Rodrigues), from `theta`'s sine and cosine.
#[inline(always)]
pub(crate) fn rotate<T: RealField + Copy>(k: &Vector3<T>, (s, co): (T, T), v: &Vector3<T>) -> Vector3<T> {
    v * co + k.cross(v) * s + k * (k.dot(v) * (T::one() - co))
}

/// The rotation matrix `R(k, theta)` from `theta`'s sine and cosine.
#[inline(always)]
pub(crate) fn rotation<T: RealField + Copy>(k: &Vector3<T>, (s, co): (T, T)) -> Matrix3<T> {
    let t = T::one() - co;
    let (x, y, z) = (k.x, k.y, k.z);
    Matrix3::new(
        co + x * x * t,
        x * y * t - z * s,
        x * z * t + y * s,
        y * x * t + z * s,
        co + y * y * t,
        y * z * t - x * s,
        z * x * t - y * s,
        z * y * t + x * s,
        co + z * z * t,
    )
}

/// Subproblem 1: the angle `theta` with `R(k, theta) u` pointing like `v` in the plane normal to `k`.
/// `None` when `u` or `v` has (almost) no component normal to `k`: every angle is as good.
#[inline(always)]
pub(crate) fn sp1<T: RealField + Copy>(k: &Vector3<T>, u: &Vector3<T>, v: &Vector3<T>) -> Option<T> {
    let up = u - k * k.dot(u);
    let vp = v - k * k.dot(v);
    let scale = u.norm().max(v.norm());
    if up.norm() <= tiny::<T>() * scale || vp.norm() <= tiny::<T>() * scale {
        return None;
    }
    Some(k.dot(&up.cross(&vp)).atan2(up.dot(&vp)))
}

/// Subproblem 4: every `theta` with `h . R(k, theta) u = d`.
#[inline(always)]
pub(crate) fn sp4<T: RealField + Copy>(h: &Vector3<T>, k: &Vector3<T>, u: &Vector3<T>, d: T, slack: T) -> Angles<T> {
    let ku = k.dot(u);
    let up = u - k * ku;
    let a = h.dot(&up);
    let b = h.dot(&k.cross(u));
    let rhs = d - h.dot(k) * ku;
    let r = (a * a + b * b).sqrt();
    let scale = h.norm() * u.norm() + d.abs();
    if r <= tiny::<T>() * scale {
        return if rhs.abs() <= tiny::<T>() * scale { Angles::Any } else { Angles::Isolated(Roots::none()) };
    }
    let phi = b.atan2(a);
    let x = rhs / r;
    let one = T::one();
    if !x.is_finite() || x.abs() > one + slack {
        return Angles::Isolated(Roots::none());
    }
    let x = if slack > rounding_slack() {
        // A snapped chain: its boundary is not quite the true chain's, whose two roots near it may
        // both exist. Reflect a root past the boundary to the inside, so that both sides are seeded.
        if x > one {
            one + one - x
        } else if x < -one {
            -one - one - x
        } else {
            x
        }
    } else if x >= one {
        return Angles::Isolated(Roots::one(phi).tight());
    } else if x <= -one {
        return Angles::Isolated(Roots::one(phi + T::pi()).tight());
    } else {
        x
    };
    let w = x.acos();
    Angles::Isolated(Roots { n: 2, v: [phi + w, phi - w], tight: one - x.abs() < near::<T>() })
}

/// Subproblem 3: every `theta` with `|R(k, theta) u - w| = delta`.
#[inline(always)]
pub(crate) fn sp3<T: RealField + Copy>(
    k: &Vector3<T>,
    u: &Vector3<T>,
    w: &Vector3<T>,
    delta: T,
    slack: T,
) -> Angles<T> {
    let d = (u.norm_squared() + w.norm_squared() - delta * delta) * c(0.5);
    sp4(w, k, u, d, slack)
}

/// The angles of `a`, or `fallback` for a continuum: the representative a singular case returns.
/// Notes in `tight` whether they are near a double root.
pub(crate) fn or_seed<T: RealField + Copy>(a: Angles<T>, fallback: T, tight: &mut bool) -> Roots<T> {
    let r = match a {
        Angles::Isolated(r) => r,
        Angles::Any => Roots::one(fallback),
    };
    *tight |= r.tight;
    r
}

/// `r`, noting in `tight` whether it is near a double root.
pub(crate) fn note<T: RealField + Copy>(r: Roots<T>, tight: &mut bool) -> Roots<T> {
    *tight |= r.tight;
    r
}

/// "Near a double root": a cosine within this of ±1 (relative, for a discriminant).
fn near<T: RealField + Copy>() -> T {
    cv(1e-6)
}

/// Real roots of `t^2 + 2 b t + c = 0` (a prismatic joint's distance equation).
pub(crate) fn quadratic<T: RealField + Copy>(b: T, cc: T, slack: T) -> Roots<T> {
    let disc = b * b - cc;
    let scale = b * b + cc.abs();
    if !disc.is_finite() || disc < -slack * scale {
        return Roots::none();
    }
    // On a snapped chain, a root pair just past the boundary is seeded on both sides (see `sp4`).
    let disc = if disc < T::zero() && slack > rounding_slack() { -disc } else { disc };
    if disc <= T::zero() {
        return Roots::one(-b).tight();
    }
    let s = disc.sqrt();
    // The larger-magnitude root first, the other from the product of the roots (no cancellation).
    let big = if b >= T::zero() { -b - s } else { -b + s };
    if big == T::zero() {
        return Roots::one(T::zero());
    }
    Roots { n: 2, v: [big, cc / big], tight: disc < near::<T>() * scale }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Rotation3, Unit};
    use proptest::prelude::*;

    fn unit() -> impl Strategy<Value = Vector3<f64>> {
        (-1.0..1.0f64, -1.0..1.0f64, -1.0..1.0f64)
            .prop_filter("not tiny", |(x, y, z)| x * x + y * y + z * z > 0.05)
            .prop_map(|(x, y, z)| Vector3::new(x, y, z).normalize())
    }

    fn vec3() -> impl Strategy<Value = Vector3<f64>> {
        (-2.0..2.0f64, -2.0..2.0f64, -2.0..2.0f64).prop_map(|(x, y, z)| Vector3::new(x, y, z))
    }

    /// nalgebra's own axis-angle rotation: an independent implementation to check against.
    fn reference(k: &Vector3<f64>, theta: f64) -> Rotation3<f64> {
        Rotation3::from_axis_angle(&Unit::new_normalize(*k), theta)
    }

    proptest! {
        #[test]
        fn rodrigues_matches_nalgebra(k in unit(), theta in -4.0..4.0f64, v in vec3()) {
            let r = reference(&k, theta);
            prop_assert!((rotate(&k, theta.sin_cos(), &v) - r * v).norm() < 1e-12);
            prop_assert!((rotation(&k, theta.sin_cos()) - r.matrix()).abs().max() < 1e-12);
        }

        #[test]
        fn sp1_recovers_the_angle(k in unit(), theta in -3.1..3.1f64, u in vec3()) {
            prop_assume!((u - k * k.dot(&u)).norm() > 1e-3);
            let v = reference(&k, theta) * u;
            let found = sp1(&k, &u, &v).unwrap();
            prop_assert!((found - theta).abs() < 1e-9, "{found} vs {theta}");
        }

        #[test]
        fn sp4_contains_the_angle_and_every_root_solves(h in unit(), k in unit(), u in vec3(), theta in -3.1..3.1f64) {
            let d = h.dot(&(reference(&k, theta) * u));
            let Angles::Isolated(r) = sp4(&h, &k, &u, d, rounding_slack()) else { return Ok(()) };
            prop_assert!(r.n >= 1);
            for &x in r.as_slice() {
                prop_assert!((h.dot(&(reference(&k, x) * u)) - d).abs() < 1e-9);
            }
            let near = r.as_slice().iter().any(|&x| (reference(&k, x) * u - reference(&k, theta) * u).norm() < 1e-6);
            prop_assert!(near);
        }

        #[test]
        fn sp3_every_root_meets_the_distance(k in unit(), u in vec3(), w in vec3(), theta in -3.1..3.1f64) {
            let delta = (reference(&k, theta) * u - w).norm();
            if let Angles::Isolated(r) = sp3(&k, &u, &w, delta, rounding_slack()) {
                prop_assert!(r.n >= 1);
                for &x in r.as_slice() {
                    prop_assert!(((reference(&k, x) * u - w).norm() - delta).abs() < 1e-9);
                }
            }
        }

        #[test]
        fn quadratic_roots_solve(r1 in -3.0..3.0f64, r2 in -3.0..3.0f64) {
            // (t - r1)(t - r2) = t^2 - (r1 + r2) t + r1 r2.
            let roots = quadratic(-(r1 + r2) / 2.0, r1 * r2, rounding_slack());
            prop_assert!(roots.n >= 1);
            for &t in roots.as_slice() {
                prop_assert!((t - r1).abs() < 1e-6 || (t - r2).abs() < 1e-6);
            }
        }
    }

    #[test]
    fn sp4_impossible_and_degenerate_cases() {
        let z = Vector3::z();
        let x = Vector3::x();
        // z . R(z, t) x = 0 for every t: a continuum; asking for 1 is impossible.
        assert!(matches!(sp4(&z, &z, &x, 0.0, rounding_slack()), Angles::Any));
        assert!(matches!(sp4(&z, &z, &x, 1.0, rounding_slack()), Angles::Isolated(Roots { n: 0, .. })));
        // x . R(z, t) x = cos t = 2: no root.
        assert!(matches!(sp4(&x, &z, &x, 2.0, rounding_slack()), Angles::Isolated(Roots { n: 0, .. })));
        // cos t = 1: one (double) root at 0.
        let Angles::Isolated(r) = sp4::<f64>(&x, &z, &x, 1.0, rounding_slack()) else { panic!() };
        assert_eq!(r.n, 1);
        assert!(r.v[0].abs() < 1e-15);
        assert!(sp1(&z, &z, &x).is_none());
        assert!(matches!(sp4(&x, &z, &x, f64::NAN, rounding_slack()), Angles::Isolated(Roots { n: 0, .. })));
        // A snapped chain's slack: cos t = 1.01 is past the boundary but within 0.05; both sides are
        // seeded, mirrored to cos t = 0.99.
        let Angles::Isolated(r) = sp4::<f64>(&x, &z, &x, 1.01, 0.05) else { panic!() };
        assert_eq!(r.n, 2);
        assert!((r.v[0] - 0.99f64.acos()).abs() < 1e-12 && (r.v[1] + 0.99f64.acos()).abs() < 1e-12);
        assert!(matches!(sp4(&x, &z, &x, 1.1, 0.05), Angles::Isolated(Roots { n: 0, .. })));
    }
}
