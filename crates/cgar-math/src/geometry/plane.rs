use glam::{DVec3, Vec3};

use crate::error::{MathError, Result};
use crate::real::{Real, Vector};
use crate::vector::{checked_length, cross, cross_f64};

/// A plane (a line in 2D) in Hesse normal form E: x·n⃗ − d = 0 with ‖n⃗‖ = 1 (Skript 7.1.2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Plane<V: Vector> {
    /// The unit normal n⃗.
    pub normal: V,
    /// The distance d = n⃗·p of the plane from the origin along n⃗.
    pub d: V::Scalar,
}

impl<V: Vector> Plane<V> {
    /// The plane x·n − d = 0 for any non-zero `n`: n and d are both divided by ‖n‖, which
    /// describes the same set (Übung 7.2 gives n = (1, 1), d = 1).
    pub fn new(n: V, d: V::Scalar) -> Result<Self> {
        let l = checked_length(n, "plane normal")?;
        if !d.is_finite() {
            return Err(MathError::NonFinite {
                what: "plane offset",
            });
        }
        Ok(Self {
            normal: n * (V::Scalar::ONE / l),
            d: d / l,
        })
    }

    /// The plane through `p` with normal `n`: d = n̂·p.
    pub fn from_point_normal(p: V, n: V) -> Result<Self> {
        if !p.is_finite() {
            return Err(MathError::NonFinite {
                what: "plane point",
            });
        }
        let l = checked_length(n, "plane normal")?;
        let n = n * (V::Scalar::ONE / l);
        Ok(Self {
            normal: n,
            d: n.dot(p),
        })
    }

    /// dist(E, p) = p·n⃗ − d: positive on the side the normal points to (Skript 7.1.2).
    pub fn signed_distance(&self, p: V) -> V::Scalar {
        p.dot(self.normal) - self.d
    }

    /// The foot of the perpendicular from `p` onto the plane.
    pub fn project(&self, p: V) -> V {
        p - self.normal * self.signed_distance(p)
    }
}

impl Plane<Vec3> {
    /// The plane through three points, n⃗ = normalize((b − a) × (c − a)) (Skript 7.1.2);
    /// fails for collinear points.
    pub fn from_points(a: Vec3, b: Vec3, c: Vec3) -> Result<Self> {
        let n = cross(b - a, c - a);
        let scale = (b - a).length() * (c - a).length();
        if !n.is_finite() || n.length() <= 1e-6 * scale || scale == 0.0 {
            return Err(MathError::Degenerate(
                "three collinear points span no plane",
            ));
        }
        Self::from_point_normal(a, n)
    }
}

impl Plane<DVec3> {
    /// [`Plane::<Vec3>::from_points`] in `f64`.
    pub fn from_points_f64(a: DVec3, b: DVec3, c: DVec3) -> Result<Self> {
        let n = cross_f64(b - a, c - a);
        let scale = (b - a).length() * (c - a).length();
        if !n.is_finite() || n.length() <= 1e-12 * scale || scale == 0.0 {
            return Err(MathError::Degenerate(
                "three collinear points span no plane",
            ));
        }
        Self::from_point_normal(a, n)
    }
}

/// A plane in parametric form E: x = a + s u⃗ + t v⃗ with u⃗ = b − a, v⃗ = c − a (Skript 7.1.2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParametricPlane {
    /// The support point a.
    pub a: Vec3,
    /// The first spanning vector u⃗.
    pub u: Vec3,
    /// The second spanning vector v⃗.
    pub v: Vec3,
}

impl ParametricPlane {
    /// The plane through three non-collinear points.
    pub fn from_points(a: Vec3, b: Vec3, c: Vec3) -> Result<Self> {
        Plane::from_points(a, b, c)?;
        Ok(Self {
            a,
            u: b - a,
            v: c - a,
        })
    }

    /// The point a + s u⃗ + t v⃗.
    pub fn at(&self, s: f32, t: f32) -> Vec3 {
        self.a + self.u * s + self.v * t
    }

    /// The parameters (s, t) of the point of the plane nearest `x` (for a point of the plane,
    /// x = a + s u⃗ + t v⃗ itself): the 2×2 normal equations of u⃗, v⃗. Fails when u⃗ ∥ v⃗.
    pub fn parameters(&self, x: Vec3) -> Result<(f32, f32)> {
        let r = x - self.a;
        let (uu, uv, vv) = (self.u.dot(self.u), self.u.dot(self.v), self.v.dot(self.v));
        let det = uu * vv - uv * uv;
        if !(det.is_finite() && det > 1e-12 * uu * vv) {
            return Err(MathError::Degenerate("u and v are parallel: no plane"));
        }
        let (ru, rv) = (r.dot(self.u), r.dot(self.v));
        Ok(((ru * vv - rv * uv) / det, (rv * uu - ru * uv) / det))
    }

    /// The same plane in Hesse normal form.
    pub fn to_hesse(&self) -> Result<Plane<Vec3>> {
        Plane::from_points(self.a, self.a + self.u, self.a + self.v)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec2;

    #[test]
    fn hesse_and_parametric_agree() {
        let (a, b, c) = (
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(0.0, 1.0, 0.0),
            Vec3::new(0.0, 0.0, 1.0),
        );
        let e = Plane::from_points(a, b, c).unwrap();
        let p = ParametricPlane::from_points(a, b, c).unwrap();
        for (s, t) in [(0.0, 0.0), (0.3, -2.0), (5.0, 1.5)] {
            assert!(e.signed_distance(p.at(s, t)).abs() < 1e-5);
        }
        assert!((e.signed_distance(Vec3::ZERO) + 1.0 / 3f32.sqrt()).abs() < 1e-6);
        assert!(e.signed_distance(Vec3::ONE) > 0.0);
        assert!(Plane::from_points(a, a * 2.0, a * 3.0).is_err());
        assert!(Plane::new(Vec2::ZERO, 1.0).is_err());
        for (s, t) in [(0.0, 0.0), (0.25, -2.0), (5.0, 1.5)] {
            let (s2, t2) = p.parameters(p.at(s, t)).unwrap();
            assert!((s2 - s).abs() < 1e-5 && (t2 - t).abs() < 1e-5, "{s2}, {t2}");
        }
        // a point off the plane gets its foot point's parameters: by hand the foot of (1, 1, 1)
        // on x + y + z = 1 is (⅓, ⅓, ⅓) = a + ⅓u⃗ + ⅓v⃗
        let (s2, t2) = p.parameters(Vec3::ONE).unwrap();
        assert!((s2 - 1.0 / 3.0).abs() < 1e-5 && (t2 - 1.0 / 3.0).abs() < 1e-5);
        let flat = ParametricPlane {
            a,
            u: Vec3::X,
            v: Vec3::X * 2.0,
        };
        assert!(flat.parameters(Vec3::ONE).is_err());
        let h = p.to_hesse().unwrap();
        assert!((h.normal - e.normal).length() < 1e-6);
    }

    /// Three points by hand: a = (1, 2, 3), u⃗ = b − a = (1, 0, 1), v⃗ = c − a = (0, 1, 2),
    /// u⃗ × v⃗ = (−1, −2, 1), so n̂ = (−1, −2, 1)/√6 and d = n̂·a = −2/√6, in f32 and f64; the
    /// foot of (1, 2, 10) on z = 3 is (1, 2, 3).
    #[test]
    fn a_plane_through_three_points_by_hand() {
        let s6 = 6f64.sqrt();
        let want_n = DVec3::new(-1.0, -2.0, 1.0) / s6;
        let (a, b, c) = (
            DVec3::new(1.0, 2.0, 3.0),
            DVec3::new(2.0, 2.0, 4.0),
            DVec3::new(1.0, 3.0, 5.0),
        );
        let p = Plane::from_points_f64(a, b, c).unwrap();
        assert!((p.normal - want_n).length() < 1e-15 && (p.d + 2.0 / s6).abs() < 1e-15);
        let q = Plane::from_points(a.as_vec3(), b.as_vec3(), c.as_vec3()).unwrap();
        assert!((q.normal.as_dvec3() - want_n).length() < 1e-6);
        assert!((f64::from(q.d) + 2.0 / s6).abs() < 1e-6);
        let floor = Plane::new(Vec3::Z, 3.0).unwrap();
        assert_eq!(
            floor.project(Vec3::new(1.0, 2.0, 10.0)),
            Vec3::new(1.0, 2.0, 3.0)
        );
    }

    /// Collinear, coincident and nearly collinear points (relative to the edges' lengths:
    /// 1000 and 2000 long, 10⁻⁴ off the line) span no plane, in f32 and f64 alike.
    #[test]
    fn collinear_points_span_no_plane() {
        let degenerate = |a: DVec3, b: DVec3, c: DVec3| {
            let f32s = Plane::from_points(a.as_vec3(), b.as_vec3(), c.as_vec3());
            matches!(
                Plane::from_points_f64(a, b, c),
                Err(MathError::Degenerate(_))
            ) && matches!(f32s, Err(MathError::Degenerate(_)))
        };
        let (a, b) = (DVec3::new(1.0, 2.0, 3.0), DVec3::new(2.0, 4.0, 7.0));
        assert!(degenerate(a, b, a + 2.0 * (b - a)));
        assert!(degenerate(a, a, a));
        assert!(degenerate(
            DVec3::ZERO,
            DVec3::new(1000.0, 0.0, 0.0),
            DVec3::new(2000.0, 1e-10, 0.0)
        ));
        assert!(matches!(
            Plane::from_points(
                Vec3::ZERO,
                Vec3::new(1000.0, 0.0, 0.0),
                Vec3::new(2000.0, 1e-4, 0.0)
            ),
            Err(MathError::Degenerate(_))
        ));
        // a triangle 1 wide and 1 high is a plane, also where b = −a or c = −a (the edge
        // lengths are of b − a and c − a, never of b + a)
        let plane = |a: DVec3, b: DVec3, c: DVec3| {
            Plane::from_points_f64(a, b, c).is_ok()
                && Plane::from_points(a.as_vec3(), b.as_vec3(), c.as_vec3()).is_ok()
        };
        assert!(plane(DVec3::ZERO, DVec3::X, DVec3::Y));
        let half = DVec3::new(0.5, 0.0, 0.0);
        assert!(plane(-half, half, DVec3::new(-0.5, 1.0, 0.0)));
        let half = DVec3::new(0.0, 0.5, 0.0);
        assert!(plane(-half, DVec3::new(1.0, -0.5, 0.0), half));
    }

    /// The normal equations by hand: u⃗ = (2, 0, 0), v⃗ = (1, 3, 0), x = ½u⃗ + 2v⃗ = (3, 6, 0):
    /// uu = 4, uv = 2, vv = 10, det = 36, (s, t) = ((6·10 − 21·2)/36, (21·4 − 6·2)/36) = (½, 2),
    /// also for x lifted off the plane. Small and nearly parallel edge vectors still span a
    /// plane (the test is relative to |u⃗|²|v⃗|²); a zero edge does not.
    #[test]
    fn plane_parameters_by_hand() {
        let p = ParametricPlane {
            a: Vec3::ZERO,
            u: Vec3::new(2.0, 0.0, 0.0),
            v: Vec3::new(1.0, 3.0, 0.0),
        };
        assert_eq!(p.parameters(Vec3::new(3.0, 6.0, 0.0)).unwrap(), (0.5, 2.0));
        assert_eq!(p.parameters(Vec3::new(3.0, 6.0, 5.0)).unwrap(), (0.5, 2.0));
        let small = ParametricPlane {
            a: Vec3::ZERO,
            u: Vec3::new(0.1, 0.0, 0.0),
            v: Vec3::new(0.0, 0.1, 0.0),
        };
        let (s, t) = small.parameters(Vec3::new(0.05, 0.02, 0.0)).unwrap();
        assert!((s - 0.5).abs() < 1e-5 && (t - 0.2).abs() < 1e-5);
        // 5·10⁻³ rad apart, 1 cm long: det ≈ 2.5·10⁻¹³, far above 10⁻¹² |u⃗|²|v⃗|²
        let thin = ParametricPlane {
            a: Vec3::ZERO,
            u: Vec3::new(0.01, 0.0, 0.0),
            v: Vec3::new(0.01, 5e-5, 0.0),
        };
        let (s, t) = thin.parameters(Vec3::new(0.02, 5e-5, 0.0)).unwrap();
        assert!((s - 1.0).abs() < 0.02 && (t - 1.0).abs() < 0.02, "{s} {t}");
        let flat = ParametricPlane {
            a: Vec3::ZERO,
            u: Vec3::ZERO,
            v: Vec3::Y,
        };
        assert!(flat.parameters(Vec3::Y).is_err());
    }
}
