use crate::error::{MathError, Result};
use crate::real::{Real, Vector};
use crate::vector::{checked_length, normalize};

/// A line g: x = p + λ v⃗ for all real λ (Skript 7.1.1). The direction is kept as given (not
/// normalised), so λ means what it means in the lecture's formulas.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Line<V: Vector> {
    /// A point p on the line.
    pub point: V,
    /// The direction v⃗ (non-zero).
    pub direction: V,
}

impl<V: Vector> Line<V> {
    /// The line through `point` with `direction`; fails for a zero or non-finite direction.
    pub fn new(point: V, direction: V) -> Result<Self> {
        if !point.is_finite() {
            return Err(MathError::NonFinite { what: "line point" });
        }
        checked_length(direction, "line direction")?;
        Ok(Self { point, direction })
    }

    /// The line through two distinct points p and q, v⃗ = q − p (Skript 7.1.1).
    pub fn through(p: V, q: V) -> Result<Self> {
        Self::new(p, q - p).map_err(|e| match e {
            MathError::ZeroLength { .. } => {
                MathError::Degenerate("a line needs two distinct points")
            }
            e => e,
        })
    }

    /// The point p + λ v⃗.
    pub fn at(&self, lambda: V::Scalar) -> V {
        self.point + self.direction * lambda
    }

    /// The parameter λ' of the foot of the perpendicular from `x`: (x − p)·v⃗ / (v⃗·v⃗)
    /// (Skript 6.2.2, for a non-normalised direction).
    pub fn closest_parameter(&self, x: V) -> V::Scalar {
        (x - self.point).dot(self.direction) / self.direction.dot(self.direction)
    }

    /// The foot of the perpendicular x' from `x` onto the line.
    pub fn closest_point(&self, x: V) -> V {
        self.at(self.closest_parameter(x))
    }

    /// The distance d = ‖x − x'‖ of `x` from the line.
    pub fn distance(&self, x: V) -> V::Scalar {
        let d = x - self.closest_point(x);
        d.dot(d).sqrt()
    }
}

/// The distance of `x` from the line p + λ v⃗ (Skript 6.2.2): λ' = (x − p)·v̂, x' = p + λ' v̂,
/// d = ‖x − x'‖ with v̂ = v⃗/‖v⃗‖. Fails for a zero direction.
pub fn distance_point_line<V: Vector>(x: V, p: V, v: V) -> Result<V::Scalar> {
    let v = normalize(v)?;
    let lambda = (x - p).dot(v);
    let foot = p + v * lambda;
    let d = x - foot;
    Ok(d.dot(d).sqrt())
}

/// A ray: the points origin + t·direction with t ≥ 0 (Skript 7.1.1). The direction is unit
/// length, so t is the distance from the origin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Ray<V: Vector> {
    /// The start point.
    pub origin: V,
    /// The unit direction.
    pub direction: V,
}

impl<V: Vector> Ray<V> {
    /// A ray from `origin` along `direction` (normalised here); fails for a zero direction.
    pub fn new(origin: V, direction: V) -> Result<Self> {
        if !origin.is_finite() {
            return Err(MathError::NonFinite { what: "ray origin" });
        }
        Ok(Self {
            origin,
            direction: normalize(direction)?,
        })
    }

    /// The ray from `a` through `b`.
    pub fn through(a: V, b: V) -> Result<Self> {
        Self::new(a, b - a)
    }

    /// The point at distance `t` along the ray.
    pub fn at(&self, t: V::Scalar) -> V {
        self.origin + self.direction * t
    }
}

/// A segment between `start` and `end`: p + λ (q − p) with λ ∈ [0, 1] (Skript 6.2.1).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Segment<V: Vector> {
    /// Start point p.
    pub start: V,
    /// End point q.
    pub end: V,
}

/// The point of a segment closest to a query point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SegmentClosest<V: Vector> {
    /// λ ∈ [0, 1] on p + λ (q − p), clamped as in Skript 6.2.1.
    pub lambda: V::Scalar,
    /// The same position as arc length in [0, ‖q − p‖] (the lecture's normalised form).
    pub arc_length: V::Scalar,
    /// The closest point.
    pub point: V,
    /// Its distance from the query point.
    pub distance: V::Scalar,
}

impl<V: Vector> Segment<V> {
    /// The segment from `start` to `end`.
    pub fn new(start: V, end: V) -> Self {
        Self { start, end }
    }

    /// Its length ‖q − p‖.
    pub fn length(&self) -> V::Scalar {
        let d = self.end - self.start;
        d.dot(d).sqrt()
    }

    /// The closest point to `x` (Skript 6.2.1): the foot of the perpendicular on the line,
    /// with λ clamped to the segment. A zero-length segment is its start point.
    pub fn closest(&self, x: V) -> SegmentClosest<V> {
        let v = self.end - self.start;
        let vv = v.dot(v);
        let len = vv.sqrt();
        let lambda = if vv > V::Scalar::ZERO {
            ((x - self.start).dot(v) / vv)
                .max(V::Scalar::ZERO)
                .min(V::Scalar::ONE)
        } else {
            V::Scalar::ZERO
        };
        let point = self.start + v * lambda;
        let d = x - point;
        SegmentClosest {
            lambda,
            arc_length: lambda * len,
            point,
            distance: d.dot(d).sqrt(),
        }
    }

    /// The distance of `x` from the segment.
    pub fn distance(&self, x: V) -> V::Scalar {
        self.closest(x).distance
    }
}

/// The distance of `x` from the segment p–q (λ clamped, Skript 6.2.1), as used by skinning's
/// nearest bone.
pub fn distance_point_segment<V: Vector>(x: V, p: V, q: V) -> V::Scalar {
    Segment::new(p, q).distance(x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{DVec2, Vec3};

    /// A segment away from the origin, from (1, 1) to (4, 5) (a 3-4-5 triangle): length 5;
    /// (1, 1) + λ(3, 4) is closest to x = (5, 0) at λ = ((4, −1)·(3, 4))/25 = 8/25, the point
    /// (1.96, 2.28), at distance |(3.04, −2.28)| = 3.8; beyond the end λ clamps to 1. (A
    /// zero-length segment's λ is 0 either way: `>` against `>=` there is no difference, as
    /// NaN.max(0) is 0.)
    #[test]
    fn segment_length_and_closest_point_by_hand() {
        let s = Segment::new(DVec2::new(1.0, 1.0), DVec2::new(4.0, 5.0));
        assert!((s.length() - 5.0).abs() < 1e-12);
        let c = s.closest(DVec2::new(5.0, 0.0));
        assert!((c.lambda - 0.32).abs() < 1e-12);
        assert!((c.point - DVec2::new(1.96, 2.28)).length() < 1e-12);
        assert!((c.distance - 3.8).abs() < 1e-12);
        assert!((c.arc_length - 1.6).abs() < 1e-12);
        let end = s.closest(DVec2::new(10.0, 13.0));
        assert_eq!(end.lambda, 1.0);
        assert!((end.point - DVec2::new(4.0, 5.0)).length() < 1e-12);
    }

    #[test]
    fn lecture_exercise_1_6() {
        let (p, q, v) = (
            DVec2::new(1.0, 1.0),
            DVec2::new(2.0, 4.0),
            DVec2::new(4.0, 1.0),
        );
        let g = Line::new(p, v).unwrap();
        let foot = g.closest_point(q);
        assert!((foot - DVec2::new(45.0 / 17.0, 24.0 / 17.0)).length() < 1e-12);
        let d = distance_point_line(q, p, v).unwrap();
        assert!((d - g.distance(q)).abs() < 1e-12);
        assert!((d - 11.0 / 17f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn segment_clamps() {
        let s = Segment::new(Vec3::ZERO, Vec3::X * 2.0);
        let c = s.closest(Vec3::new(-1.0, 1.0, 0.0));
        assert_eq!(c.lambda, 0.0);
        assert!((c.distance - 2f32.sqrt()).abs() < 1e-6);
        let c = s.closest(Vec3::new(3.0, 0.0, 0.0));
        assert_eq!((c.lambda, c.arc_length, c.distance), (1.0, 2.0, 1.0));
        let c = s.closest(Vec3::new(0.5, 2.0, 0.0));
        assert_eq!((c.lambda, c.arc_length, c.distance), (0.25, 0.5, 2.0));
        // a degenerate segment is a point
        assert_eq!(
            Segment::new(Vec3::ONE, Vec3::ONE).distance(Vec3::ZERO),
            3f32.sqrt()
        );
    }

    #[test]
    fn degenerate_lines_are_errors() {
        assert!(Line::through(Vec3::ONE, Vec3::ONE).is_err());
        assert!(Line::new(Vec3::ZERO, Vec3::NAN).is_err());
        assert!(Ray::new(Vec3::ZERO, Vec3::ZERO).is_err());
        assert!(distance_point_line(Vec3::ONE, Vec3::ZERO, Vec3::ZERO).is_err());
    }
}
