//! Vectors (Skript 1.1): length, normalisation, scaling, dot product, angle, projection,
//! orthogonal vectors, cross product, areas, and points versus directions.
//!
//! The functions are generic over [`Vector`], so they work for `Vec2`/`Vec3`/`Vec4` (`f32`) and
//! `DVec2`/`DVec3`/`DVec4` (`f64`) alike. Each returns a [`Result`] where the lecture's formula
//! divides by a length: a zero-length or non-finite input is an error, never NaN.

use glam::{DVec2, DVec3, DVec4, Vec2, Vec3, Vec4};

use crate::error::{MathError, Result};
use crate::real::{Real, Vector};

fn check_finite<V: Vector>(v: V, what: &'static str) -> Result<()> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(MathError::NonFinite { what })
    }
}

/// Euclidean length ‖v‖ = √(Σ vᵢ²) (Skript 1.1.2).
///
/// ```
/// use cgar_math::vector::length;
/// assert_eq!(length(glam::Vec2::new(3.0, 4.0)), 5.0);
/// ```
pub fn length<V: Vector>(v: V) -> V::Scalar {
    v.dot(v).sqrt()
}

/// The length of `v`, failing on a zero-length (below [`Real::TOLERANCE`]) or non-finite vector.
pub fn checked_length<V: Vector>(v: V, what: &'static str) -> Result<V::Scalar> {
    check_finite(v, what)?;
    let l = length(v);
    // An absolute threshold: the lecture's vectors carry units, but a direction shorter than
    // ~1e-5 (f32) is numerically meaningless.
    if l <= V::Scalar::TOLERANCE {
        return Err(MathError::ZeroLength {
            what,
            length: l.to_f64(),
        });
    }
    Ok(l)
}

/// Normalisation v / ‖v‖ (Skript 1.1.2): the unit vector with the direction of `v`.
///
/// Fails with [`MathError::ZeroLength`] for a zero vector and [`MathError::NonFinite`] for
/// NaN/infinite input.
///
/// ```
/// use cgar_math::vector::normalize;
/// let n = normalize(glam::Vec2::new(1.0, 1.0))?;
/// assert!((n.x - 0.5f32.sqrt()).abs() < 1e-6);
/// assert!(normalize(glam::Vec2::ZERO).is_err());
/// # Ok::<(), cgar_math::MathError>(())
/// ```
pub fn normalize<V: Vector>(v: V) -> Result<V> {
    let l = checked_length(v, "vector")?;
    Ok(v * (V::Scalar::ONE / l))
}

/// Scaling λ·v (Skript 1.1.3).
pub fn scale<V: Vector>(v: V, lambda: V::Scalar) -> V {
    v * lambda
}

/// Dot product v · w = Σ vᵢ wᵢ (Skript 1.1.4).
pub fn dot<V: Vector>(v: V, w: V) -> V::Scalar {
    v.dot(w)
}

/// The angle φ = arccos(v·w / (‖v‖ ‖w‖)) between two vectors, in radians (Skript 1.1.4).
///
/// The cosine is clamped to [−1, 1] so rounding cannot produce NaN; zero-length inputs are
/// errors because the angle is undefined.
pub fn angle<V: Vector>(v: V, w: V) -> Result<V::Scalar> {
    let lv = checked_length(v, "first vector of the angle")?;
    let lw = checked_length(w, "second vector of the angle")?;
    let c = (v.dot(w) / (lv * lw))
        .max(-V::Scalar::ONE)
        .min(V::Scalar::ONE);
    Ok(c.acos())
}

/// The projection of `v` onto `w` (Skript 1.1.4).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Projection<V: Vector> {
    /// The signed length s = v·w / ‖w‖ of the projected vector along `w`.
    pub length: V::Scalar,
    /// The projected vector s⃗ = (v·w / ‖w‖) · w / ‖w‖.
    pub vector: V,
}

/// Projects `v` onto `w`: s⃗ = (v·w / ‖w‖)(w / ‖w‖) (Skript 1.1.4). Fails when `w` has zero
/// length.
pub fn project<V: Vector>(v: V, w: V) -> Result<Projection<V>> {
    check_finite(v, "projected vector")?;
    let lw = checked_length(w, "vector projected onto")?;
    let s = v.dot(w) / lw;
    Ok(Projection {
        length: s,
        vector: w * (s / lw),
    })
}

/// A vector orthogonal to `v` in 2D: (−v_y, v_x), `v` turned 90° counter-clockwise
/// (Skript 1.1.5).
pub fn orthogonal_2d(v: Vec2) -> Vec2 {
    Vec2::new(-v.y, v.x)
}

/// [`orthogonal_2d`] in `f64`.
pub fn orthogonal_2d_f64(v: DVec2) -> DVec2 {
    DVec2::new(-v.y, v.x)
}

/// Cross product v × w = (v_y w_z − v_z w_y, v_z w_x − v_x w_z, v_x w_y − v_y w_x)
/// (Skript 1.1.6), written out as in the lecture.
pub fn cross(v: Vec3, w: Vec3) -> Vec3 {
    Vec3::new(
        v.y * w.z - v.z * w.y,
        v.z * w.x - v.x * w.z,
        v.x * w.y - v.y * w.x,
    )
}

/// [`cross`] in `f64`.
pub fn cross_f64(v: DVec3, w: DVec3) -> DVec3 {
    DVec3::new(
        v.y * w.z - v.z * w.y,
        v.z * w.x - v.x * w.z,
        v.x * w.y - v.y * w.x,
    )
}

/// Area A = ‖v × w‖ of the parallelogram spanned by `v` and `w` (Skript 1.1.6).
pub fn parallelogram_area(v: Vec3, w: Vec3) -> f32 {
    cross(v, w).length()
}

/// Area of the triangle spanned by `v` and `w`: half the parallelogram (Übung 1.9).
pub fn triangle_area(v: Vec3, w: Vec3) -> f32 {
    0.5 * parallelogram_area(v, w)
}

/// Area of the triangle with corners `a`, `b`, `c`.
pub fn triangle_area_of_points(a: Vec3, b: Vec3, c: Vec3) -> f32 {
    triangle_area(b - a, c - a)
}

/// The signed area of the parallelogram spanned by two 2D vectors, v_x w_y − v_y w_x: the z
/// component of the cross product of the vectors embedded in 3D. Positive when `w` lies
/// counter-clockwise of `v`.
pub fn cross_2d(v: Vec2, w: Vec2) -> f32 {
    v.x * w.y - v.y * w.x
}

/// A point (Ortsvektor) in homogeneous coordinates: w = 1 (Skript 1.1.2, 3.1.1).
pub fn point_h(p: Vec3) -> Vec4 {
    p.extend(1.0)
}

/// A direction (Richtungsvektor) in homogeneous coordinates: w = 0, so translations do not
/// move it.
pub fn direction_h(d: Vec3) -> Vec4 {
    d.extend(0.0)
}

/// A homogeneous 2D point (x, y, 1).
pub fn point_h_2d(p: Vec2) -> Vec3 {
    p.extend(1.0)
}

/// A homogeneous 2D direction (x, y, 0).
pub fn direction_h_2d(d: Vec2) -> Vec3 {
    d.extend(0.0)
}

/// Back from homogeneous to Cartesian coordinates: (x/w, y/w, z/w) (Skript 3.1.1).
///
/// Fails with [`MathError::PointAtInfinity`] when |w| is below [`Real::TOLERANCE`] relative to
/// the other components (a direction, or a point at infinity).
pub fn from_homogeneous(p: Vec4) -> Result<Vec3> {
    check_finite(p, "homogeneous point")?;
    let scale = p.truncate().abs().max_element().max(1.0);
    if p.w.abs() <= f32::TOLERANCE * scale {
        return Err(MathError::PointAtInfinity { w: p.w as f64 });
    }
    Ok(p.truncate() / p.w)
}

/// [`from_homogeneous`] for 2D: (x/w, y/w).
pub fn from_homogeneous_2d(p: Vec3) -> Result<Vec2> {
    check_finite(p, "homogeneous point")?;
    let scale = p.truncate().abs().max_element().max(1.0);
    if p.z.abs() <= f32::TOLERANCE * scale {
        return Err(MathError::PointAtInfinity { w: p.z as f64 });
    }
    Ok(p.truncate() / p.z)
}

/// [`from_homogeneous`] in `f64`.
pub fn from_homogeneous_f64(p: DVec4) -> Result<DVec3> {
    check_finite(p, "homogeneous point")?;
    let scale = p.truncate().abs().max_element().max(1.0);
    if p.w.abs() <= f64::TOLERANCE * scale {
        return Err(MathError::PointAtInfinity { w: p.w });
    }
    Ok(p.truncate() / p.w)
}

/// A unit-length 3D direction. The invariant ‖d‖ = 1 is established by [`Dir3::new`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dir3(Vec3);

impl Dir3 {
    /// +x.
    pub const X: Self = Self(Vec3::X);
    /// +y.
    pub const Y: Self = Self(Vec3::Y);
    /// +z.
    pub const Z: Self = Self(Vec3::Z);

    /// Normalises `v`; fails on zero-length or non-finite input.
    pub fn new(v: Vec3) -> Result<Self> {
        normalize(v).map(Self)
    }

    /// The unit vector.
    pub fn get(self) -> Vec3 {
        self.0
    }
}

impl From<Dir3> for Vec3 {
    fn from(d: Dir3) -> Self {
        d.0
    }
}

/// A unit-length 2D direction, established by [`Dir2::new`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dir2(Vec2);

impl Dir2 {
    /// Normalises `v`; fails on zero-length or non-finite input.
    pub fn new(v: Vec2) -> Result<Self> {
        normalize(v).map(Self)
    }

    /// The unit vector.
    pub fn get(self) -> Vec2 {
        self.0
    }
}

impl From<Dir2> for Vec2 {
    fn from(d: Dir2) -> Self {
        d.0
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    #[test]
    fn normalize_fails_on_zero_and_nan() {
        assert!(matches!(
            normalize(Vec3::ZERO),
            Err(MathError::ZeroLength { .. })
        ));
        assert!(matches!(
            normalize(Vec3::new(f32::NAN, 0.0, 1.0)),
            Err(MathError::NonFinite { .. })
        ));
        assert!(matches!(
            normalize(DVec2::new(f64::INFINITY, 0.0)),
            Err(MathError::NonFinite { .. })
        ));
        assert!(Dir3::new(Vec3::ZERO).is_err());
        assert!(Dir2::new(glam::Vec2::new(0.0, f32::NAN)).is_err());
    }

    /// A direction is its input scaled to length 1, by hand: (3, 0, 4)/5 and (0, −2)/2.
    #[test]
    fn directions_are_their_unit_vectors() {
        let d = Dir3::new(Vec3::new(3.0, 0.0, 4.0)).unwrap();
        assert_eq!(d.get(), Vec3::new(0.6, 0.0, 0.8));
        assert_eq!(Vec3::from(d), Vec3::new(0.6, 0.0, 0.8));
        let e = Dir2::new(glam::Vec2::new(0.0, -2.0)).unwrap();
        assert_eq!(e.get(), glam::Vec2::new(0.0, -1.0));
        assert_eq!(glam::Vec2::from(e), glam::Vec2::new(0.0, -1.0));
    }

    #[test]
    fn angle_is_clamped_and_checked() {
        let a = angle(Vec2::new(2.0, 0.0), Vec2::new(0.0, 1.0)).unwrap();
        assert!((a - core::f32::consts::FRAC_PI_2).abs() < 1e-6);
        // parallel vectors: rounding would push the cosine above 1 without the clamp
        let v = Vec3::new(0.1, 0.2, 0.3);
        // parallel: 0; antiparallel: π (f32: acos near ±1 resolves to about 1e-3 rad)
        assert!(angle(v, v * 3.0).unwrap().abs() < 1e-3);
        assert!((angle(v, v * -2.0).unwrap() - core::f32::consts::PI).abs() < 1e-3);
        let w = DVec3::new(0.1, 0.2, 0.3);
        assert!(angle(w, w * 3.0).unwrap().abs() < 1e-7);
        // 60° by hand: (1, 0)·(1, √3) = 1 = 1·2·cos φ
        let a60 = angle(DVec2::new(1.0, 0.0), DVec2::new(1.0, 3f64.sqrt())).unwrap();
        assert!((a60 - core::f64::consts::FRAC_PI_3).abs() < 1e-12);
        assert!(angle(Vec3::ZERO, v).is_err());
        assert!(angle(Vec3::new(f32::NAN, 0.0, 0.0), v).is_err());
    }

    #[test]
    fn projection_matches_lecture_formula() {
        let p = project(DVec2::new(1.0, 3.0), DVec2::new(4.0, 1.0)).unwrap();
        assert!((p.length - 7.0 / 17f64.sqrt()).abs() < 1e-12);
        assert!((p.vector - DVec2::new(28.0, 7.0) / 17.0).length() < 1e-12);
        assert!(project(DVec2::new(1.0, 3.0), DVec2::ZERO).is_err());
    }

    #[test]
    fn cross_matches_glam_and_right_hand_rule() {
        assert_eq!(cross(Vec3::X, Vec3::Y), Vec3::Z);
        assert_eq!(cross(Vec3::Y, Vec3::Z), Vec3::X);
        assert_eq!(
            parallelogram_area(Vec3::new(1.0, 2.0, 3.0), Vec3::new(2.0, 4.0, 6.0)),
            0.0
        );
        assert_eq!(triangle_area(Vec3::X * 2.0, Vec3::Y * 3.0), 3.0);
    }

    #[test]
    fn homogeneous_points_and_directions() {
        let t = glam::Mat4::from_translation(Vec3::new(1.0, 2.0, 3.0));
        assert_eq!(t * point_h(Vec3::ZERO), Vec4::new(1.0, 2.0, 3.0, 1.0));
        assert_eq!(t * direction_h(Vec3::X), Vec4::new(1.0, 0.0, 0.0, 0.0));
        assert_eq!(
            from_homogeneous(Vec4::new(2.0, 4.0, 6.0, 2.0)).unwrap(),
            Vec3::new(1.0, 2.0, 3.0)
        );
        assert!(matches!(
            from_homogeneous(direction_h(Vec3::X)),
            Err(MathError::PointAtInfinity { .. })
        ));
    }

    /// Every small formula by hand, with inputs whose components all differ so that a swapped
    /// index or sign shows.
    #[test]
    fn small_formulas_by_hand() {
        // (3, 4) turned 90° counter-clockwise is (−4, 3); the turn is positive (cross_2d > 0)
        assert_eq!(orthogonal_2d(Vec2::new(3.0, 4.0)), Vec2::new(-4.0, 3.0));
        assert_eq!(
            orthogonal_2d_f64(DVec2::new(3.0, 4.0)),
            DVec2::new(-4.0, 3.0)
        );
        assert!(cross_2d(Vec2::new(3.0, 4.0), orthogonal_2d(Vec2::new(3.0, 4.0))) > 0.0);
        // (1, 2, 3) × (4, 5, 6) = (2·6 − 3·5, 3·4 − 1·6, 1·5 − 2·4) = (−3, 6, −3)
        let (v, w) = (Vec3::new(1.0, 2.0, 3.0), Vec3::new(4.0, 5.0, 6.0));
        assert_eq!(cross(v, w), Vec3::new(-3.0, 6.0, -3.0));
        assert_eq!(
            cross_f64(v.as_dvec3(), w.as_dvec3()),
            DVec3::new(-3.0, 6.0, -3.0)
        );
        // ‖(−3, 6, −3)‖ = √54; the triangle is half of it
        assert!((parallelogram_area(v, w) - 54f32.sqrt()).abs() < 1e-6);
        assert!((triangle_area(v, w) - 0.5 * 54f32.sqrt()).abs() < 1e-6);
        // a right triangle with legs 2 and 3 away from the origin: area 3
        let a = Vec3::new(1.0, 1.0, 1.0);
        assert_eq!(
            triangle_area_of_points(
                a,
                a + Vec3::new(2.0, 0.0, 0.0),
                a + Vec3::new(0.0, 3.0, 0.0)
            ),
            3.0
        );
        // 2·3 − 1·1 = 5, and the sign flips with the order
        assert_eq!(cross_2d(Vec2::new(2.0, 1.0), Vec2::new(1.0, 3.0)), 5.0);
        assert_eq!(cross_2d(Vec2::new(1.0, 3.0), Vec2::new(2.0, 1.0)), -5.0);
        assert_eq!(point_h_2d(Vec2::new(2.0, 3.0)), Vec3::new(2.0, 3.0, 1.0));
        assert_eq!(
            direction_h_2d(Vec2::new(2.0, 3.0)),
            Vec3::new(2.0, 3.0, 0.0)
        );
        assert_eq!(scale(Vec2::new(2.0, -3.0), 1.5), Vec2::new(3.0, -4.5));
        assert_eq!(
            dot(Vec3::new(1.0, 2.0, 3.0), Vec3::new(4.0, -5.0, 6.0)),
            12.0
        );
        assert_eq!(length(DVec3::new(2.0, 3.0, 6.0)), 7.0);
        assert_eq!(checked_length(DVec2::new(-5.0, 12.0), "v").unwrap(), 13.0);
    }

    /// The zero-length threshold is 64 ε inclusive (f32: 7.63e-6): a vector of exactly that
    /// length fails, one twice as long passes, and the error carries the length.
    #[test]
    fn zero_length_threshold_by_its_value() {
        let tol = f32::TOLERANCE;
        match checked_length(Vec2::new(tol, 0.0), "tiny") {
            Err(MathError::ZeroLength { what, length }) => {
                assert_eq!(what, "tiny");
                assert_eq!(length, f64::from(tol));
            }
            other => panic!("expected ZeroLength, got {other:?}"),
        }
        assert_eq!(
            checked_length(Vec2::new(2.0 * tol, 0.0), "v").unwrap(),
            2.0 * tol
        );
        assert!(matches!(
            checked_length(Vec3::new(0.0, f32::INFINITY, 0.0), "inf"),
            Err(MathError::NonFinite { what: "inf" })
        ));
    }

    /// w is compared with the tolerance times the largest other component (at least 1): with
    /// x = 1000 the limit is 7.63e-3, so w = 5e-3 is at infinity and w = 1e-2 is a point
    /// (x/w = 1e5); with x ≤ 1 the limit is the tolerance itself. The same for 2D and f64.
    #[test]
    fn from_homogeneous_scales_its_threshold() {
        assert!(matches!(
            from_homogeneous(Vec4::new(1000.0, 0.0, 0.0, 5e-3)),
            Err(MathError::PointAtInfinity { w }) if w == f64::from(5e-3f32)
        ));
        let p = from_homogeneous(Vec4::new(1000.0, 0.0, 0.0, 1e-2)).unwrap();
        assert!((p.x - 1e5).abs() < 1.0 && p.y == 0.0 && p.z == 0.0);
        assert!(from_homogeneous(Vec4::new(0.5, 0.0, 0.0, 2.0 * f32::TOLERANCE)).is_ok());
        assert!(from_homogeneous(Vec4::new(0.5, 0.0, 0.0, f32::TOLERANCE)).is_err());
        assert!(from_homogeneous(Vec4::new(0.0, f32::NAN, 0.0, 1.0)).is_err());

        assert_eq!(
            from_homogeneous_2d(Vec3::new(6.0, -3.0, 3.0)).unwrap(),
            Vec2::new(2.0, -1.0)
        );
        assert!(matches!(
            from_homogeneous_2d(Vec3::new(0.0, 1000.0, 5e-3)),
            Err(MathError::PointAtInfinity { .. })
        ));
        assert!(from_homogeneous_2d(Vec3::new(0.0, 1000.0, 1e-2)).is_ok());
        assert!(from_homogeneous_2d(Vec3::new(0.5, 0.0, f32::TOLERANCE)).is_err());
        assert!(from_homogeneous_2d(Vec3::new(f32::INFINITY, 0.0, 1.0)).is_err());

        assert_eq!(
            from_homogeneous_f64(DVec4::new(2.0, 4.0, -6.0, 2.0)).unwrap(),
            DVec3::new(1.0, 2.0, -3.0)
        );
        // f64: 64 ε · 1000 = 1.42e-11
        assert!(matches!(
            from_homogeneous_f64(DVec4::new(0.0, 0.0, 1000.0, 1e-11)),
            Err(MathError::PointAtInfinity { w }) if w == 1e-11
        ));
        assert!(from_homogeneous_f64(DVec4::new(0.0, 0.0, 1000.0, 2e-11)).is_ok());
        assert!(from_homogeneous_f64(DVec4::new(0.5, 0.0, 0.0, f64::TOLERANCE)).is_err());
        assert!(from_homogeneous_f64(DVec4::new(0.0, 0.0, f64::NAN, 1.0)).is_err());
    }

    /// The projection of (2, 3, 6) onto (0, 0, 5) is its z part: length 6, vector (0, 0, 6);
    /// a non-finite input is an error, not NaN.
    #[test]
    fn projection_by_hand_in_3d() {
        let p = project(Vec3::new(2.0, 3.0, 6.0), Vec3::new(0.0, 0.0, 5.0)).unwrap();
        assert_eq!(p.length, 6.0);
        assert_eq!(p.vector, Vec3::new(0.0, 0.0, 6.0));
        assert!(matches!(
            project(Vec3::new(f32::NAN, 0.0, 0.0), Vec3::Z),
            Err(MathError::NonFinite { .. })
        ));
    }

    proptest! {
        #[test]
        fn orthogonal_2d_is_orthogonal(x in -1e3f32..1e3, y in -1e3f32..1e3) {
            let v = Vec2::new(x, y);
            prop_assert!(v.dot(orthogonal_2d(v)).abs() <= 1e-6 * v.length_squared().max(1.0));
        }

        #[test]
        fn cross_is_orthogonal_and_matches_glam(a in prop::array::uniform3(-10f32..10.0),
                                                b in prop::array::uniform3(-10f32..10.0)) {
            let (v, w) = (Vec3::from(a), Vec3::from(b));
            let c = cross(v, w);
            prop_assert!((c - v.cross(w)).length() <= 1e-4);
            prop_assert!(c.dot(v).abs() <= 1e-2 && c.dot(w).abs() <= 1e-2);
        }

        #[test]
        fn normalized_has_unit_length(a in prop::array::uniform4(-1e3f64..1e3)) {
            let v = DVec4::from(a);
            prop_assume!(v.length() > 1e-6);
            prop_assert!((normalize(v).unwrap().length() - 1.0).abs() < 1e-12);
        }
    }
}
