use glam::Vec3;

use super::line::{Line, Ray};
use super::plane::Plane;
use crate::error::{MathError, Result};
use crate::real::{Real, Vector, Vector2};

/// The intersection of two 2D lines p₁ + s v⃗₁ = p₂ + t v⃗₂.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LineIntersection<V: Vector2> {
    /// The intersection point.
    pub point: V,
    /// Parameter on the first line.
    pub s: V::Scalar,
    /// Parameter on the second line.
    pub t: V::Scalar,
}

/// Intersects two lines in 2D (Übung 7.1) by solving s v⃗₁ − t v⃗₂ = p₂ − p₁ with Cramer's
/// rule. Parallel lines give [`MathError::Parallel`], identical ones [`MathError::Coincident`],
/// a non-finite line [`MathError::NonFinite`].
pub fn intersect_lines_2d<V: Vector2>(g1: &Line<V>, g2: &Line<V>) -> Result<LineIntersection<V>> {
    // the fields are public: a line built by hand may carry a NaN the constructor refuses
    if ![g1.point, g1.direction, g2.point, g2.direction]
        .iter()
        .all(|v| v.is_finite())
    {
        return Err(MathError::NonFinite { what: "line" });
    }
    let (v1, v2) = (g1.direction, g2.direction);
    let d = g2.point - g1.point;
    let den = v1.perp_dot(v2);
    let len = |v: V| v.dot(v).sqrt();
    let tol = V::Scalar::from_f64(1e-6);
    if den.abs() <= tol * len(v1) * len(v2) {
        let off = d.perp_dot(v1).abs();
        return if off <= tol * len(v1) * len(d).max(V::Scalar::ONE) {
            Err(MathError::Coincident("the two lines"))
        } else {
            Err(MathError::Parallel("the two lines"))
        };
    }
    let s = d.perp_dot(v2) / den;
    let t = d.perp_dot(v1) / den;
    Ok(LineIntersection {
        point: g1.at(s),
        s,
        t,
    })
}

/// Intersects a line p + λ v⃗ with a plane x·n⃗ − d = 0: λ = (d − p·n⃗) / (v⃗·n⃗) (Übung 7.2).
/// Returns λ and the point; a parallel line is [`MathError::Parallel`], one lying in the plane
/// [`MathError::Coincident`].
pub fn intersect_line_plane<V: Vector>(line: &Line<V>, plane: &Plane<V>) -> Result<(V::Scalar, V)> {
    if !(line.point.is_finite()
        && line.direction.is_finite()
        && plane.normal.is_finite()
        && plane.d.is_finite())
    {
        return Err(MathError::NonFinite {
            what: "line or plane",
        });
    }
    let den = line.direction.dot(plane.normal);
    let vl = line.direction.dot(line.direction).sqrt();
    let tol = V::Scalar::from_f64(1e-6);
    let dist = plane.signed_distance(line.point);
    if den.abs() <= tol * vl {
        return if dist.abs() <= tol * plane.d.abs().max(V::Scalar::ONE) {
            Err(MathError::Coincident("the line and the plane"))
        } else {
            Err(MathError::Parallel("the line and the plane"))
        };
    }
    let lambda = -dist / den;
    Ok((lambda, line.at(lambda)))
}

/// Intersects a ray with a plane: `Ok(Some((t, point)))` for t ≥ 0, `Ok(None)` when the ray
/// is parallel or points away, [`MathError::Coincident`] when it lies in the plane.
pub fn intersect_ray_plane<V: Vector>(
    ray: &Ray<V>,
    plane: &Plane<V>,
) -> Result<Option<(V::Scalar, V)>> {
    let line = Line {
        point: ray.origin,
        direction: ray.direction,
    };
    match intersect_line_plane(&line, plane) {
        Ok((t, p)) if t >= V::Scalar::ZERO => Ok(Some((t, p))),
        Ok(_) | Err(MathError::Parallel(_)) => Ok(None),
        Err(e) => Err(e),
    }
}

/// A ray hitting a triangle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TriangleHit {
    /// Distance along the (unit) ray direction.
    pub t: f32,
    /// Barycentric weight of corner b (a has 1 − u − v).
    pub u: f32,
    /// Barycentric weight of corner c.
    pub v: f32,
    /// The hit point.
    pub point: Vec3,
}

/// Ray–triangle intersection (Möller–Trumbore 1997), two-sided: `None` for a miss, a hit
/// behind the origin or a degenerate (zero-area) triangle.
pub fn intersect_ray_triangle(ray: &Ray<Vec3>, a: Vec3, b: Vec3, c: Vec3) -> Option<TriangleHit> {
    let e1 = b - a;
    let e2 = c - a;
    let pvec = ray.direction.cross(e2);
    let det = e1.dot(pvec);
    // |det| ≤ 1e-9 |e1| |e2|, squared to avoid two square roots per test
    if det * det <= 1e-18 * e1.length_squared() * e2.length_squared() || !det.is_finite() {
        return None;
    }
    let inv = 1.0 / det;
    let tvec = ray.origin - a;
    let u = tvec.dot(pvec) * inv;
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let qvec = tvec.cross(e1);
    let v = ray.direction.dot(qvec) * inv;
    if v < 0.0 || u + v > 1.0 {
        return None;
    }
    let t = e2.dot(qvec) * inv;
    (t >= 0.0).then(|| TriangleHit {
        t,
        u,
        v,
        point: ray.at(t),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec2;
    use proptest::prelude::*;

    #[test]
    fn lecture_exercise_7_1() {
        let g1 = Line::new(Vec2::new(1.0, 2.0), Vec2::new(1.0, 0.0)).unwrap();
        let g2 = Line::new(Vec2::new(-1.0, -1.0), Vec2::new(1.0, 1.0)).unwrap();
        let i = intersect_lines_2d(&g1, &g2).unwrap();
        assert!((i.point - Vec2::new(2.0, 2.0)).length() < 1e-6);
        assert!((i.s - 1.0).abs() < 1e-6 && (i.t - 3.0).abs() < 1e-6);
    }

    #[test]
    fn parallel_and_coincident_lines() {
        let g1 = Line::new(Vec2::ZERO, Vec2::X).unwrap();
        let g2 = Line::new(Vec2::Y, Vec2::X * 3.0).unwrap();
        let g3 = Line::new(Vec2::X * 5.0, -Vec2::X).unwrap();
        assert!(matches!(
            intersect_lines_2d(&g1, &g2),
            Err(MathError::Parallel(_))
        ));
        assert!(matches!(
            intersect_lines_2d(&g1, &g3),
            Err(MathError::Coincident(_))
        ));
    }

    #[test]
    fn lecture_exercise_7_2() {
        let e = Plane::new(Vec2::new(1.0, 1.0), 1.0).unwrap();
        let g = Line::new(Vec2::new(1.0, 2.0), Vec2::X).unwrap();
        let (s, p) = intersect_line_plane(&g, &e).unwrap();
        assert!((s + 2.0).abs() < 1e-6);
        assert!((p - Vec2::new(-1.0, 2.0)).length() < 1e-6);
        let parallel = Line::new(Vec2::new(0.0, 5.0), Vec2::new(1.0, -1.0)).unwrap();
        assert!(matches!(
            intersect_line_plane(&parallel, &e),
            Err(MathError::Parallel(_))
        ));
        let inside = Line::new(Vec2::new(0.0, 1.0), Vec2::new(1.0, -1.0)).unwrap();
        assert!(matches!(
            intersect_line_plane(&inside, &e),
            Err(MathError::Coincident(_))
        ));
    }

    #[test]
    fn ray_plane_only_forward() {
        let e = Plane::from_point_normal(Vec3::ZERO, Vec3::Y).unwrap();
        let down = Ray::new(Vec3::Y * 2.0, Vec3::NEG_Y).unwrap();
        assert_eq!(
            intersect_ray_plane(&down, &e).unwrap().map(|h| h.0),
            Some(2.0)
        );
        let up = Ray::new(Vec3::Y * 2.0, Vec3::Y).unwrap();
        assert_eq!(intersect_ray_plane(&up, &e).unwrap(), None);
    }

    fn brute_force(ray: &Ray<Vec3>, a: Vec3, b: Vec3, c: Vec3) -> Option<(f32, f32, f32)> {
        // Hit the triangle's plane, then test barycentric coordinates by sub-areas — in f64,
        // written out here, so that the reference is more accurate than the f32 code it judges
        // (in f32 a grazing ray's plane hit was off by 1e-3 in barycentric terms).
        let (a, b, c) = (a.as_dvec3(), b.as_dvec3(), c.as_dvec3());
        let (o, d) = (ray.origin.as_dvec3(), ray.direction.as_dvec3());
        let n = (b - a).cross(c - a);
        let denom = d.dot(n);
        if denom == 0.0 {
            return None;
        }
        let t = (a - o).dot(n) / denom;
        if t < 0.0 {
            return None;
        }
        let p = o + d * t;
        let area2 = n.length_squared();
        let wa = (b - p).cross(c - p).dot(n) / area2;
        let wb = (c - p).cross(a - p).dot(n) / area2;
        let wc = (a - p).cross(b - p).dot(n) / area2;
        (wa >= 0.0 && wb >= 0.0 && wc >= 0.0).then_some((t as f32, wb as f32, wc as f32))
    }

    proptest! {
        #[test]
        fn ray_triangle_agrees_with_barycentric_brute_force(
            a in prop::array::uniform3(-1f32..1.0),
            b in prop::array::uniform3(-1f32..1.0),
            c in prop::array::uniform3(-1f32..1.0),
            o in prop::array::uniform3(-3f32..3.0),
            target in prop::array::uniform2(-0.2f32..1.2),
        ) {
            let (a, b, c) = (Vec3::from(a), Vec3::from(b), Vec3::from(c));
            prop_assume!((b - a).cross(c - a).length() > 0.05);
            // aim at a point given by barycentric-ish coordinates, sometimes outside
            let aim = a + (b - a) * target[0] * 0.7 + (c - a) * target[1] * 0.7;
            let origin = Vec3::from(o);
            prop_assume!((aim - origin).length() > 0.1);
            let ray = Ray::through(origin, aim).unwrap();
            // not grazing: within ~3° of the plane the hit moves by 1/sin(angle) times any
            // rounding of the f32 direction, and no f32 method can agree with a reference
            let normal = (b - a).cross(c - a).normalize();
            prop_assume!(ray.direction.dot(normal).abs() > 0.05);
            let mt = intersect_ray_triangle(&ray, a, b, c);
            let bf = brute_force(&ray, a, b, c);
            match (mt, bf) {
                (Some(h), Some((t, u, v))) => {
                    prop_assert!((h.t - t).abs() < 1e-3 * t.max(1.0), "t {} vs {}, u {} v {} vs {} {}", h.t, t, h.u, h.v, u, v);
                    prop_assert!((h.u - u).abs() < 1e-3 && (h.v - v).abs() < 1e-3);
                }
                (None, None) => {}
                (Some(h), None) => {
                    // only allowed right on an edge
                    prop_assert!(h.u.min(h.v).min(1.0 - h.u - h.v) < 1e-3, "{:?}", h);
                }
                (None, Some((_, u, v))) => {
                    prop_assert!(u.min(v).min(1.0 - u - v) < 1e-3, "{} {}", u, v);
                }
            }
        }
    }

    /// Cramer's rule by hand with a determinant that is not ±1: x-axis line p = 0, v⃗₁ = (2, 0)
    /// and the vertical line through (1, 1), v⃗₂ = (0, −4) meet at (1, 0) with s = ½ and t = ¼
    /// (den = 2·(−4) = −8, s = −4/−8, t = −2/−8).
    #[test]
    fn lines_meet_by_cramers_rule_by_hand() {
        let g1 = Line::new(Vec2::ZERO, Vec2::new(2.0, 0.0)).unwrap();
        let g2 = Line::new(Vec2::new(1.0, 1.0), Vec2::new(0.0, -4.0)).unwrap();
        let hit = intersect_lines_2d(&g1, &g2).unwrap();
        assert_eq!((hit.s, hit.t), (0.5, 0.25));
        assert_eq!(hit.point, Vec2::new(1.0, 0.0));
    }

    /// The tolerances are relative: directions 1000 long at 5·10⁻⁷ rad are parallel as unit
    /// ones would be, lines 5·10⁻⁷ apart along a 1000-long direction are one line, and 10⁻³
    /// apart they are two.
    #[test]
    fn near_parallel_lines_are_judged_by_angle_and_distance_not_length() {
        use glam::DVec2;
        let line = |p: DVec2, v: DVec2| Line {
            point: p,
            direction: v,
        };
        let long = DVec2::new(1000.0, 0.0);
        let tilted = DVec2::new(1000.0, 5e-4);
        let far = line(DVec2::new(0.0, 1.0), tilted);
        assert!(matches!(
            intersect_lines_2d(&line(DVec2::ZERO, long), &far),
            Err(MathError::Parallel(_))
        ));
        let near = line(DVec2::new(3.0, 5e-7), long);
        assert!(matches!(
            intersect_lines_2d(&line(DVec2::ZERO, long), &near),
            Err(MathError::Coincident(_))
        ));
        let apart = line(DVec2::new(3.0, 1e-3), long);
        assert!(matches!(
            intersect_lines_2d(&line(DVec2::ZERO, long), &apart),
            Err(MathError::Parallel(_))
        ));
        // 2·10⁻⁶ rad is no longer parallel, whatever the lengths
        let crossing = line(DVec2::new(0.0, 1.0), DVec2::new(1000.0, 2e-3));
        assert!(intersect_lines_2d(&line(DVec2::ZERO, long), &crossing).is_ok());
    }

    /// The line–plane tolerances are relative too: a 1000-long direction 5·10⁻⁷ rad off the
    /// plane z = 0 is parallel; parallel lines 0.5 from it are not in it; a line 10⁻⁴ off the
    /// plane z = 1000 is in it (10⁻⁶ of the plane's distance), 0.5 off it is not.
    #[test]
    fn near_parallel_line_and_plane_by_relative_tolerance() {
        use glam::DVec3;
        let line = |p: DVec3, v: DVec3| Line {
            point: p,
            direction: v,
        };
        let ground = Plane::new(DVec3::Z, 0.0).unwrap();
        let skim = line(DVec3::new(0.0, 0.0, 5.0), DVec3::new(1000.0, 0.0, 5e-4));
        assert!(matches!(
            intersect_line_plane(&skim, &ground),
            Err(MathError::Parallel(_))
        ));
        let above = line(DVec3::new(0.0, 0.0, 0.5), DVec3::X);
        assert!(matches!(
            intersect_line_plane(&above, &ground),
            Err(MathError::Parallel(_))
        ));
        let high = Plane::new(DVec3::Z, 1000.0).unwrap();
        let on = line(DVec3::new(0.0, 0.0, 1000.0001), DVec3::X);
        assert!(matches!(
            intersect_line_plane(&on, &high),
            Err(MathError::Coincident(_))
        ));
        let off = line(DVec3::new(0.0, 0.0, 1000.5), DVec3::X);
        assert!(matches!(
            intersect_line_plane(&off, &high),
            Err(MathError::Parallel(_))
        ));
    }

    /// Inside both edges but beyond the third (u = v = 0.8, u + v = 1.6): a miss.
    #[test]
    fn a_ray_beyond_the_hypotenuse_misses() {
        let ray = Ray::new(Vec3::new(0.8, 0.8, 1.0), Vec3::NEG_Z).unwrap();
        let (a, b, c) = (Vec3::ZERO, Vec3::X, Vec3::Y);
        assert!(intersect_ray_triangle(&ray, a, b, c).is_none());
        let inside = Ray::new(Vec3::new(0.3, 0.4, 1.0), Vec3::NEG_Z).unwrap();
        let hit = intersect_ray_triangle(&inside, a, b, c).unwrap();
        assert!((hit.u - 0.3).abs() < 1e-6 && (hit.v - 0.4).abs() < 1e-6);
        // beside the edge ac (v < 0) a miss; on the edges (v = 0, u + v = 1: exact in f32
        // here) a hit, the triangle being closed
        let down = |x: f32, y: f32| Ray::new(Vec3::new(x, y, 1.0), Vec3::NEG_Z).unwrap();
        assert!(intersect_ray_triangle(&down(0.3, -0.2), a, b, c).is_none());
        let edge = intersect_ray_triangle(&down(0.5, 0.0), a, b, c).unwrap();
        assert_eq!((edge.u, edge.v), (0.5, 0.0));
        let edge = intersect_ray_triangle(&down(0.5, 0.5), a, b, c).unwrap();
        assert_eq!((edge.u, edge.v), (0.5, 0.5));
    }

    /// The degeneracy test is relative to the edges: a triangle 10⁻⁵ across and one 10⁵
    /// across are hit head-on like the unit one (|det| = |e⃗₁ × e⃗₂|, far above 10⁻⁹ |e⃗₁||e⃗₂|).
    #[test]
    fn tiny_and_huge_triangles_are_hit() {
        for k in [1e-5f32, 1e5] {
            let ray = Ray::new(Vec3::new(0.25 * k, 0.25 * k, 1.0), Vec3::NEG_Z).unwrap();
            let hit = intersect_ray_triangle(&ray, Vec3::ZERO, k * Vec3::X, k * Vec3::Y)
                .unwrap_or_else(|| panic!("edges {k}: no hit"));
            assert!((hit.u - 0.25).abs() < 1e-5 && (hit.v - 0.25).abs() < 1e-5);
            assert!((hit.t - 1.0).abs() < 1e-5);
        }
    }
}

#[cfg(test)]
mod non_finite_tests {
    use super::*;
    use glam::{DVec2, DVec3, Vec3};

    /// NaN and infinite input: the constructors refuse it, and the intersections of lines and
    /// planes built field by field with a NaN answer with an error, never with a NaN point.
    #[test]
    fn nan_input_is_an_error_not_a_nan_answer() {
        assert!(Line::new(DVec2::new(f64::NAN, 0.0), DVec2::X).is_err());
        assert!(Line::new(DVec2::ZERO, DVec2::new(0.0, f64::INFINITY)).is_err());
        assert!(Plane::new(DVec2::new(f64::NAN, 1.0), 1.0).is_err());
        assert!(Plane::new(DVec2::ONE, f64::NAN).is_err());
        assert!(Ray::new(Vec3::ZERO, Vec3::new(f32::NAN, 0.0, 1.0)).is_err());
        let good = Line::new(DVec2::ZERO, DVec2::X).unwrap();
        let bad = Line {
            point: DVec2::new(f64::NAN, 1.0),
            direction: DVec2::Y,
        };
        for r in [
            intersect_lines_2d(&good, &bad),
            intersect_lines_2d(&bad, &good),
        ] {
            assert!(r.is_err(), "{r:?}");
        }
        let plane = Plane::new(DVec3::Z, 1.0).unwrap();
        let line = Line {
            point: DVec3::new(0.0, f64::NAN, 0.0),
            direction: DVec3::Z,
        };
        assert!(intersect_line_plane(&line, &plane).is_err());
        let tri = intersect_ray_triangle(
            &Ray {
                origin: Vec3::new(f32::NAN, 0.2, -1.0),
                direction: Vec3::Z,
            },
            Vec3::ZERO,
            Vec3::X,
            Vec3::Y,
        );
        assert!(tri.is_none());
    }
}
