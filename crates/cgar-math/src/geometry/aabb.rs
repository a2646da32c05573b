use glam::Vec3;

use super::line::Ray;
use crate::error::{MathError, Result};
use crate::real::{Real, Vector};

/// An axis-aligned bounding box [min, max], the basic bounding volume (Skript 7).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Aabb<V: Vector> {
    /// The minimum corner.
    pub min: V,
    /// The maximum corner.
    pub max: V,
}

impl<V: Vector> Aabb<V> {
    /// The box with corners `min` and `max`; fails unless min ≤ max component-wise and both
    /// are finite.
    pub fn new(min: V, max: V) -> Result<Self> {
        if !(min.is_finite() && max.is_finite()) {
            return Err(MathError::NonFinite { what: "box corner" });
        }
        if min.max_components(max) != max {
            return Err(MathError::Degenerate("box minimum exceeds its maximum"));
        }
        Ok(Self { min, max })
    }

    /// The smallest box around `points`; fails for an empty set or a non-finite point.
    pub fn from_points(points: impl IntoIterator<Item = V>) -> Result<Self> {
        let mut it = points.into_iter();
        let first = it.next().ok_or(MathError::Degenerate(
            "a bounding box needs at least one point",
        ))?;
        if !first.is_finite() {
            return Err(MathError::NonFinite { what: "point" });
        }
        let mut b = Self {
            min: first,
            max: first,
        };
        for p in it {
            if !p.is_finite() {
                return Err(MathError::NonFinite { what: "point" });
            }
            b = b.grow(p);
        }
        Ok(b)
    }

    /// The box grown to include `p`.
    pub fn grow(self, p: V) -> Self {
        Self {
            min: self.min.min_components(p),
            max: self.max.max_components(p),
        }
    }

    /// The union of two boxes.
    pub fn union(self, other: Self) -> Self {
        Self {
            min: self.min.min_components(other.min),
            max: self.max.max_components(other.max),
        }
    }

    /// True when `p` lies inside or on the box.
    pub fn contains(&self, p: V) -> bool {
        self.min.max_components(p) == p && self.max.min_components(p) == p
    }

    /// The centre (min + max) / 2.
    pub fn center(&self) -> V {
        (self.min + self.max) * V::Scalar::from_f64(0.5)
    }

    /// The size max − min.
    pub fn extent(&self) -> V {
        self.max - self.min
    }
}

impl Aabb<Vec3> {
    /// Ray–box intersection by the slab method: the entry and exit distances (t_enter ≤
    /// t_exit, t_enter clamped to 0 when the origin is inside), `None` on a miss and for a
    /// ray with a non-finite origin or direction (whose NaNs would read as "inside the slab").
    pub fn intersect_ray(&self, ray: &Ray<Vec3>) -> Option<(f32, f32)> {
        if !(ray.origin.is_finite() && ray.direction.is_finite()) {
            return None;
        }
        let inv = ray.direction.recip();
        let t0 = (self.min - ray.origin) * inv;
        let t1 = (self.max - ray.origin) * inv;
        let mut tmin = 0.0f32;
        let mut tmax = f32::INFINITY;
        for i in 0..3 {
            let (a, b) = (t0[i], t1[i]);
            // 0 · ∞ = NaN when the origin lies on a slab plane of a parallel axis: treat as
            // inside that slab.
            let (lo, hi) = if a.is_nan() || b.is_nan() {
                (f32::NEG_INFINITY, f32::INFINITY)
            } else {
                (a.min(b), a.max(b))
            };
            tmin = tmin.max(lo);
            tmax = tmax.min(hi);
        }
        (tmin <= tmax).then_some((tmin, tmax))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec2;

    #[test]
    fn centre_and_extent_by_hand() {
        let b = Aabb::new(Vec2::new(1.0, 2.0), Vec2::new(4.0, 6.0)).unwrap();
        assert_eq!(b.extent(), Vec2::new(3.0, 4.0));
        assert_eq!(b.center(), Vec2::new(2.5, 4.0));
    }

    /// Bad input is an error, never a box: NaN or infinite corners and points, an empty
    /// point set, min above max; a ray with a NaN origin misses rather than hitting.
    #[test]
    fn non_finite_input_is_rejected() {
        assert!(Aabb::new(Vec2::new(f32::NAN, 0.0), Vec2::ONE).is_err());
        assert!(Aabb::new(Vec2::ZERO, Vec2::new(f32::INFINITY, 1.0)).is_err());
        assert!(Aabb::new(Vec2::ONE, Vec2::ZERO).is_err());
        assert!(Aabb::<Vec2>::from_points([]).is_err());
        assert!(Aabb::from_points([Vec2::ZERO, Vec2::new(1.0, f32::NAN)]).is_err());
        let b = Aabb::new(Vec3::ZERO, Vec3::ONE).unwrap();
        assert!(!b.contains(Vec3::NAN));
        let ray = crate::geometry::Ray {
            origin: Vec3::new(f32::NAN, 0.5, -1.0),
            direction: Vec3::Z,
        };
        assert!(b.intersect_ray(&ray).is_none());
    }

    #[test]
    fn boxes() {
        let b = Aabb::from_points([
            Vec2::new(1.0, 2.0),
            Vec2::new(-1.0, 0.5),
            Vec2::new(0.0, 3.0),
        ])
        .unwrap();
        assert_eq!((b.min, b.max), (Vec2::new(-1.0, 0.5), Vec2::new(1.0, 3.0)));
        assert!(b.contains(Vec2::new(0.0, 1.0)) && !b.contains(Vec2::new(2.0, 1.0)));
        assert!(Aabb::<Vec2>::from_points([]).is_err());
        assert!(Aabb::new(Vec2::ONE, Vec2::ZERO).is_err());
        assert_eq!(b.center(), Vec2::new(0.0, 1.75));
    }

    #[test]
    fn ray_box() {
        let b = Aabb::new(Vec3::splat(-1.0), Vec3::splat(1.0)).unwrap();
        let r = Ray::new(Vec3::new(-5.0, 0.0, 0.0), Vec3::X).unwrap();
        assert_eq!(b.intersect_ray(&r), Some((4.0, 6.0)));
        let miss = Ray::new(Vec3::new(-5.0, 2.0, 0.0), Vec3::X).unwrap();
        assert_eq!(b.intersect_ray(&miss), None);
        let inside = Ray::new(Vec3::ZERO, Vec3::Y).unwrap();
        assert_eq!(b.intersect_ray(&inside), Some((0.0, 1.0)));
        let away = Ray::new(Vec3::new(-5.0, 0.0, 0.0), Vec3::NEG_X).unwrap();
        assert_eq!(b.intersect_ray(&away), None);
        let edge = Ray::new(Vec3::new(-5.0, 1.0, 0.0), Vec3::X).unwrap();
        assert_eq!(b.intersect_ray(&edge), Some((4.0, 6.0)));
    }

    proptest::proptest! {
        /// The slab test against brute force: sample the ray densely from its origin; where
        /// the samples find the box inside (with a margin that keeps grazing rays out), the
        /// slab test reports a hit whose interval contains those samples, and where no sample
        /// is inside and the ray stays clear of the box, it reports a miss.
        #[test]
        fn slab_test_agrees_with_marching_the_ray(
            o in proptest::array::uniform3(-3f32..3.0),
            d in proptest::array::uniform3(-1f32..1.0),
        ) {
            let dir = Vec3::from(d);
            proptest::prop_assume!(dir.length() > 0.1);
            let ray = Ray::new(Vec3::from(o), dir).unwrap();
            let b = Aabb::new(Vec3::new(-0.5, -0.25, -1.0), Vec3::new(0.75, 0.5, 0.25)).unwrap();
            let inner = Aabb::new(b.min + 0.01, b.max - 0.01).unwrap();
            let outer = Aabb::new(b.min - 0.01, b.max + 0.01).unwrap();
            let hit = b.intersect_ray(&ray);
            let (mut inside, mut near) = (Vec::new(), false);
            for k in 0..4000 {
                let t = k as f32 * 0.002;
                let p = ray.at(t);
                if inner.contains(p) {
                    inside.push(t);
                }
                near |= outer.contains(p);
            }
            if let Some(&first) = inside.first() {
                let (t0, t1) = hit.expect("the marched ray enters the box");
                let last = *inside.last().unwrap_or(&first);
                proptest::prop_assert!(t0 <= first + 1e-4 && last <= t1 + 1e-4, "{t0}..{t1} vs {first}..{last}");
            } else if !near {
                // the whole marched segment (length 8) misses: any hit must lie beyond it
                proptest::prop_assert!(hit.is_none_or(|(t0, _)| t0 > 7.9), "{hit:?}");
            }
        }
    }
}
