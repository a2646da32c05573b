//! 2D rigid bodies (Skript 8.2, after Witkin & Baraff 1997): state (p, v, φ, ω), mass and
//! moment of inertia, forces at world points giving the torque τ = r_x F_y − r_y F_x, and the
//! state derivative (v, F/m, ω, τ/I) integrated with the shared [`crate::integrator`]s.
//!
//! Beyond the lecture, [`World2d`] adds contacts: separating-axis collision between convex
//! polygons, contact manifolds by clipping, and sequential impulses with restitution, Coulomb
//! friction, warm starting and Baumgarte stabilisation by split impulses (the scheme of Catto's
//! Box2D), so a stack of boxes comes to rest and stays there.

mod collision;
mod mass;
mod world;

pub use collision::{Contact, Manifold, collide};
pub use mass::{MassProperties, point_masses};
pub use world::{World2d, WorldParams};

use glam::DVec2;

use crate::error::{Result, SimError, positive};
use crate::integrator::SecondOrderSystem;

/// A convex polygon in body coordinates, counter-clockwise, with its centroid at the origin.
#[derive(Debug, Clone, PartialEq)]
pub struct ConvexPolygon {
    vertices: Vec<DVec2>,
    normals: Vec<DVec2>,
    area: f64,
    /// ∫ r² dA / A about the centroid: I = m · this.
    inertia_per_mass: f64,
}

impl ConvexPolygon {
    /// A polygon from its corners (either orientation). Fails for fewer than three points,
    /// non-finite points, zero area or a non-convex outline. The vertices are shifted so the
    /// centroid is the origin; the centroid of the input is returned alongside.
    pub fn new(points: &[DVec2]) -> Result<(Self, DVec2)> {
        if points.len() < 3 {
            return Err(SimError::InvalidParameter {
                name: "polygon vertices",
                value: points.len() as f64,
                reason: "a polygon needs at least 3 vertices",
            });
        }
        if points.iter().any(|p| !p.is_finite()) {
            return Err(SimError::InvalidParameter {
                name: "polygon vertices",
                value: f64::NAN,
                reason: "must be finite",
            });
        }
        let mut pts = points.to_vec();
        let signed: f64 = (0..pts.len())
            .map(|i| pts[i].perp_dot(pts[(i + 1) % pts.len()]))
            .sum::<f64>()
            * 0.5;
        if signed < 0.0 {
            pts.reverse();
        }
        let area = signed.abs();
        let scale = pts.iter().map(|p| p.length_squared()).fold(0.0, f64::max);
        if area <= 1e-12 * scale.max(1e-300) {
            return Err(SimError::InvalidParameter {
                name: "polygon area",
                value: area,
                reason: "the polygon has zero area",
            });
        }
        // centroid
        let mut c = DVec2::ZERO;
        for i in 0..pts.len() {
            let (a, b) = (pts[i], pts[(i + 1) % pts.len()]);
            c += (a + b) * a.perp_dot(b);
        }
        c /= 6.0 * area;
        for p in &mut pts {
            *p -= c;
        }
        let n = pts.len();
        let mut normals = Vec::with_capacity(n);
        for i in 0..n {
            let (a, b, next) = (pts[i], pts[(i + 1) % n], pts[(i + 2) % n]);
            let e = b - a;
            if (b - a).perp_dot(next - b) < -1e-12 * scale {
                return Err(SimError::InvalidParameter {
                    name: "polygon",
                    value: i as f64,
                    reason: "the polygon is not convex",
                });
            }
            let len = e.length();
            if len <= 0.0 {
                return Err(SimError::InvalidParameter {
                    name: "polygon",
                    value: i as f64,
                    reason: "two consecutive vertices coincide",
                });
            }
            normals.push(DVec2::new(e.y, -e.x) / len);
        }
        // second moment about the centroid (triangle fan from the origin)
        let mut num = 0.0;
        let mut den = 0.0;
        for i in 0..n {
            let (a, b) = (pts[i], pts[(i + 1) % n]);
            let cr = a.perp_dot(b);
            num += cr * (a.dot(a) + a.dot(b) + b.dot(b));
            den += cr;
        }
        Ok((
            Self {
                vertices: pts,
                normals,
                area,
                inertia_per_mass: num / (6.0 * den),
            },
            c,
        ))
    }

    /// The vertices (counter-clockwise, body frame).
    pub fn vertices(&self) -> &[DVec2] {
        &self.vertices
    }

    /// The outward unit normal of edge i (from vertex i to i + 1).
    pub fn normals(&self) -> &[DVec2] {
        &self.normals
    }

    /// The area.
    pub fn area(&self) -> f64 {
        self.area
    }
}

/// A body's shape.
#[derive(Debug, Clone, PartialEq)]
pub enum Shape {
    /// A b × h rectangle centred on the body: I = m (b² + h²) / 12 (Skript 8.2).
    Rectangle {
        /// Width b in m.
        width: f64,
        /// Height h in m.
        height: f64,
    },
    /// A disc: I = m r² / 2. (Discs take part in forces and inertia, not in contacts.)
    Disc {
        /// Radius in m.
        radius: f64,
    },
    /// A convex polygon: I from the polygon's second moment of area.
    Polygon(ConvexPolygon),
}

impl Shape {
    /// The moment of inertia about the centroid for mass m.
    pub fn inertia(&self, mass: f64) -> f64 {
        match self {
            Shape::Rectangle { width, height } => mass * (width * width + height * height) / 12.0,
            Shape::Disc { radius } => 0.5 * mass * radius * radius,
            Shape::Polygon(p) => mass * p.inertia_per_mass,
        }
    }

    /// The outline as a polygon (rectangles and polygons), for collision.
    pub fn polygon(&self) -> Option<ConvexPolygon> {
        match self {
            Shape::Rectangle { width, height } => {
                let (w, h) = (width * 0.5, height * 0.5);
                ConvexPolygon::new(&[
                    DVec2::new(-w, -h),
                    DVec2::new(w, -h),
                    DVec2::new(w, h),
                    DVec2::new(-w, h),
                ])
                .ok()
                .map(|(p, _)| p)
            }
            Shape::Polygon(p) => Some(p.clone()),
            Shape::Disc { .. } => None,
        }
    }

    fn validate(&self) -> Result<()> {
        match self {
            Shape::Rectangle { width, height } => {
                positive("width", *width)?;
                positive("height", *height)
            }
            Shape::Disc { radius } => positive("radius", *radius),
            Shape::Polygon(_) => Ok(()),
        }
    }
}

/// A 2D rigid body: the lecture's state x = (p, v_lin, φ, v_ang).
#[derive(Debug, Clone, PartialEq)]
pub struct RigidBody2d {
    /// Centre of mass p in m.
    pub position: DVec2,
    /// Linear velocity v in m/s.
    pub velocity: DVec2,
    /// Orientation φ in rad (counter-clockwise).
    pub angle: f64,
    /// Angular velocity ω in rad/s.
    pub angular_velocity: f64,
    /// Shape.
    pub shape: Shape,
    mass: f64,
    inertia: f64,
    /// Coefficient of restitution e in [0, 1] for contacts. Default 0.
    pub restitution: f64,
    /// Coulomb friction coefficient μ ≥ 0 for contacts. Default 0.6.
    pub friction: f64,
    force: DVec2,
    torque: f64,
}

impl RigidBody2d {
    /// A dynamic body of mass `mass` (kg) at rest at the origin; I follows from the shape.
    pub fn new(shape: Shape, mass: f64) -> Result<Self> {
        shape.validate()?;
        positive("mass", mass)?;
        let inertia = shape.inertia(mass);
        Ok(Self {
            position: DVec2::ZERO,
            velocity: DVec2::ZERO,
            angle: 0.0,
            angular_velocity: 0.0,
            shape,
            mass,
            inertia,
            restitution: 0.0,
            friction: 0.6,
            force: DVec2::ZERO,
            torque: 0.0,
        })
    }

    /// A static (immovable, infinite-mass) body such as the ground.
    pub fn fixed(shape: Shape, position: DVec2) -> Result<Self> {
        shape.validate()?;
        if !position.is_finite() {
            return Err(SimError::InvalidParameter {
                name: "position",
                value: f64::NAN,
                reason: "must be finite",
            });
        }
        Ok(Self {
            position,
            velocity: DVec2::ZERO,
            angle: 0.0,
            angular_velocity: 0.0,
            shape,
            mass: f64::INFINITY,
            inertia: f64::INFINITY,
            restitution: 0.0,
            friction: 0.6,
            force: DVec2::ZERO,
            torque: 0.0,
        })
    }

    /// Builder-style position.
    pub fn at(mut self, position: DVec2, angle: f64) -> Self {
        self.position = position;
        self.angle = angle;
        self
    }

    /// Mass m (∞ for static bodies).
    pub fn mass(&self) -> f64 {
        self.mass
    }

    /// Moment of inertia I (∞ for static bodies).
    pub fn inertia(&self) -> f64 {
        self.inertia
    }

    /// 1/m (0 for static bodies).
    pub fn inv_mass(&self) -> f64 {
        if self.mass.is_finite() {
            1.0 / self.mass
        } else {
            0.0
        }
    }

    /// 1/I (0 for static bodies).
    pub fn inv_inertia(&self) -> f64 {
        if self.inertia.is_finite() {
            1.0 / self.inertia
        } else {
            0.0
        }
    }

    /// True for static bodies.
    pub fn is_static(&self) -> bool {
        !self.mass.is_finite()
    }

    /// A body-frame point in world coordinates: p + R(φ) r.
    pub fn world_point(&self, r_in_body: DVec2) -> DVec2 {
        self.position + DVec2::from_angle(self.angle).rotate(r_in_body)
    }

    /// Whether the world point lies inside (or on) the body's shape: the point is taken into
    /// the body frame, r = R(−φ)(q − p), and tested against the rectangle, disc or convex
    /// polygon. A non-finite point is outside.
    pub fn contains(&self, world_point: DVec2) -> bool {
        if !world_point.is_finite() {
            return false;
        }
        let r = DVec2::from_angle(-self.angle).rotate(world_point - self.position);
        match &self.shape {
            Shape::Rectangle { width, height } => {
                r.x.abs() <= 0.5 * width && r.y.abs() <= 0.5 * height
            }
            Shape::Disc { radius } => r.length_squared() <= radius * radius,
            Shape::Polygon(poly) => poly
                .vertices()
                .iter()
                .zip(poly.normals())
                .all(|(v, n)| n.dot(r - *v) <= 0.0),
        }
    }

    /// The velocity of the body at a world point: v + ω × r.
    pub fn velocity_at(&self, world_point: DVec2) -> DVec2 {
        let r = world_point - self.position;
        self.velocity + DVec2::new(-r.y, r.x) * self.angular_velocity
    }

    /// Accumulates a force at a world point: F adds to the net force, r × F (r from the centre
    /// of mass) to the torque.
    pub fn apply_force_at(&mut self, force: DVec2, world_point: DVec2) -> Result<()> {
        if !(force.is_finite() && world_point.is_finite()) {
            return Err(SimError::InvalidParameter {
                name: "force",
                value: f64::NAN,
                reason: "force and point must be finite",
            });
        }
        self.force += force;
        self.torque += torque(world_point - self.position, force);
        Ok(())
    }

    /// The accumulated force and torque (cleared by each world step).
    pub fn accumulated(&self) -> (DVec2, f64) {
        (self.force, self.torque)
    }

    pub(crate) fn clear_forces(&mut self) {
        self.force = DVec2::ZERO;
        self.torque = 0.0;
    }

    /// The state derivative ẋ = (v, F/m, ω, τ/I) (Skript 8.2) for a force and torque.
    pub fn derivative(&self, force: DVec2, torque: f64) -> (DVec2, DVec2, f64, f64) {
        (
            self.velocity,
            force * self.inv_mass(),
            self.angular_velocity,
            torque * self.inv_inertia(),
        )
    }
}

/// The 2D torque τ = r × F = r_x F_y − r_y F_x (Skript 8.2).
pub fn torque(r: DVec2, force: DVec2) -> f64 {
    r.x * force.y - r.y * force.x
}

/// A constant world-space force applied at a point fixed in the body, which turns with it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BodyFixedForce {
    /// The force in world coordinates, N.
    pub force: DVec2,
    /// Where it acts, in body coordinates (relative to the centre of mass), m.
    pub point_in_body: DVec2,
}

/// One body under a [`BodyFixedForce`] as a [`SecondOrderSystem`] over q = (x, y, φ),
/// v = (v_x, v_y, ω), so any of the shared integrators can advance it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ForcedBody {
    /// 1/m.
    pub inv_mass: f64,
    /// 1/I.
    pub inv_inertia: f64,
    /// The applied force.
    pub load: BodyFixedForce,
}

impl SecondOrderSystem<f64> for ForcedBody {
    fn dof(&self) -> usize {
        3
    }
    fn acceleration(&self, _t: f64, q: &[f64], _v: &[f64], a: &mut [f64]) {
        let r = DVec2::from_angle(q[2]).rotate(self.load.point_in_body);
        let f = self.load.force;
        a[0] = f.x * self.inv_mass;
        a[1] = f.y * self.inv_mass;
        a[2] = torque(r, f) * self.inv_inertia;
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrator::{Integrator, Scratch, step};
    use crate::rigid::{World2d, WorldParams};

    #[test]
    fn inertia_formulas() {
        let r = Shape::Rectangle {
            width: 2.0,
            height: 1.0,
        };
        assert!((r.inertia(3.0) - 1.25).abs() < 1e-12);
        // the polygon formula agrees with the rectangle's
        let p = r.polygon().unwrap();
        assert!((Shape::Polygon(p).inertia(3.0) - 1.25).abs() < 1e-12);
        assert!((Shape::Disc { radius: 2.0 }.inertia(1.0) - 2.0).abs() < 1e-12);
        // a right triangle, legs 3 and 3: centroid (1, 1), I_c = m (a² + b²) / 18 = m
        let (tri, c) =
            ConvexPolygon::new(&[DVec2::ZERO, DVec2::new(3.0, 0.0), DVec2::new(0.0, 3.0)]).unwrap();
        assert!((c - DVec2::ONE).length() < 1e-12);
        assert!((Shape::Polygon(tri).inertia(1.0) - 1.0).abs() < 1e-12);
    }

    #[test]
    fn bad_shapes_and_bodies() {
        assert!(ConvexPolygon::new(&[DVec2::ZERO, DVec2::X]).is_err());
        assert!(ConvexPolygon::new(&[DVec2::ZERO, DVec2::X, DVec2::X * 2.0]).is_err());
        let dart = [
            DVec2::ZERO,
            DVec2::new(2.0, 0.0),
            DVec2::new(1.0, 0.3),
            DVec2::new(1.0, 2.0),
        ];
        assert!(ConvexPolygon::new(&dart).is_err());
        assert!(RigidBody2d::new(Shape::Disc { radius: 1.0 }, 0.0).is_err());
        assert!(
            RigidBody2d::new(
                Shape::Rectangle {
                    width: -1.0,
                    height: 1.0
                },
                1.0
            )
            .is_err()
        );
        let mut b = RigidBody2d::new(Shape::Disc { radius: 1.0 }, 1.0).unwrap();
        assert!(b.apply_force_at(DVec2::NAN, DVec2::ZERO).is_err());
    }

    #[test]
    fn torque_and_derivative() {
        let mut b = RigidBody2d::new(
            Shape::Rectangle {
                width: 2.0,
                height: 1.0,
            },
            3.0,
        )
        .unwrap();
        b.apply_force_at(DVec2::new(0.0, 4.0), DVec2::new(1.0, 0.5))
            .unwrap();
        let (f, t) = b.accumulated();
        assert_eq!(t, 4.0); // r_x F_y − r_y F_x = 1·4 − 0.5·0
        let (_, a, _, alpha) = b.derivative(f, t);
        assert!((a.y - 4.0 / 3.0).abs() < 1e-12 && (alpha - 4.0 / 1.25).abs() < 1e-12);
    }

    #[test]
    fn contains_follows_the_shape_and_the_pose() {
        // a 2 × 1 rectangle turned by 90° at (3, 1): it spans x ∈ [2.5, 3.5], y ∈ [0, 2]
        let b = RigidBody2d::new(
            Shape::Rectangle {
                width: 2.0,
                height: 1.0,
            },
            1.0,
        )
        .unwrap()
        .at(DVec2::new(3.0, 1.0), core::f64::consts::FRAC_PI_2);
        assert!(b.contains(DVec2::new(3.0, 1.9)) && b.contains(DVec2::new(3.4, 0.1)));
        assert!(!b.contains(DVec2::new(3.9, 1.0)) && !b.contains(DVec2::new(3.0, 2.1)));
        assert!(!b.contains(DVec2::NAN));
        let disc = RigidBody2d::new(Shape::Disc { radius: 0.5 }, 1.0).unwrap();
        assert!(disc.contains(DVec2::new(0.3, 0.3)) && !disc.contains(DVec2::new(0.4, 0.4)));
        // a triangle (0,0), (2,0), (0,2) about its centroid (2/3, 2/3)
        let (tri, c) =
            ConvexPolygon::new(&[DVec2::ZERO, DVec2::new(2.0, 0.0), DVec2::new(0.0, 2.0)]).unwrap();
        let t = RigidBody2d::new(Shape::Polygon(tri), 1.0)
            .unwrap()
            .at(c, 0.0);
        assert!(t.contains(DVec2::new(0.5, 0.5)) && t.contains(DVec2::new(0.1, 1.8)));
        assert!(!t.contains(DVec2::new(1.2, 1.2)) && !t.contains(DVec2::new(-0.1, 0.5)));
    }

    /// A constant torque τ from a force kept perpendicular to the lever (re-applied each step
    /// at the world point p + r(φ)), on a 2 × 1 m box of 3 kg (I = m(b² + h²)/12 = 1.25), no
    /// gravity. The world's symplectic Euler gives, in closed form after n steps of Δt,
    /// ω_n = n·Δt·τ/I and φ_n = Δt²·(τ/I)·n(n+1)/2, and the linear motion v_n = n·Δt·F/m. A
    /// sign flip in τ = r_x F_y − r_y F_x or in `apply_force_at`, or a wrong mass or inertia,
    /// changes these numbers.
    #[test]
    fn a_constant_torque_spins_the_body_up_in_closed_form() {
        let params = WorldParams {
            gravity: DVec2::ZERO,
            ..WorldParams::default()
        };
        let mut w = World2d::new(params);
        let b = RigidBody2d::new(
            Shape::Rectangle {
                width: 2.0,
                height: 1.0,
            },
            3.0,
        )
        .unwrap();
        assert_eq!((b.mass(), b.inertia()), (3.0, 1.25));
        w.add(b);
        let (dt, n, lever, f) = (0.01, 50, 0.8, 2.0);
        let mut force_sum = DVec2::ZERO;
        for _ in 0..n {
            let body = &mut w.bodies[0];
            let r = DVec2::from_angle(body.angle) * lever;
            // perpendicular to r, counter-clockwise: τ = |r|·|F| = 1.6 N·m
            let force = r.perp().normalize() * f;
            force_sum += force;
            body.apply_force_at(force, body.position + r).unwrap();
            assert!((body.accumulated().1 - lever * f).abs() < 1e-12);
            w.step(dt).unwrap();
        }
        let alpha = lever * f / 1.25;
        let body = &w.bodies[0];
        let nf = n as f64;
        assert!((body.angular_velocity - nf * dt * alpha).abs() < 1e-12);
        assert!((body.angle - dt * dt * alpha * nf * (nf + 1.0) / 2.0).abs() < 1e-12);
        assert!((body.velocity - force_sum * dt / 3.0).length() < 1e-12);
        // the velocity of a point on the body: v + ω × r
        let r = DVec2::new(0.0, 0.5);
        let v = body.velocity_at(body.position + r);
        let want = body.velocity + DVec2::new(-r.y, r.x) * body.angular_velocity;
        assert!((v - want).length() < 1e-12 && (v - body.velocity).x < 0.0);
        // polygon area and inertia of a triangle by hand: legs 3, 3 → area 4.5
        let (tri, _) =
            ConvexPolygon::new(&[DVec2::ZERO, DVec2::new(3.0, 0.0), DVec2::new(0.0, 3.0)]).unwrap();
        assert!((tri.area() - 4.5).abs() < 1e-12);
    }

    /// Values chosen so that no operator can be swapped unnoticed (no factor 1, no width 2
    /// where w + w = w·w): I of a 3 × 0.5 box of 4 kg = 4·(9 + 0.25)/12, of a disc of radius
    /// 3 and 2 kg = ½·2·9; world_point and contains on an asymmetric triangle turned by 90°;
    /// ForcedBody's acceleration at φ = 90°: r = R(90°)(1, 0) = (0, 1), F = (2, 1), so
    /// τ = 0·1 − 1·2 = −2, a = (2·½, 1·½, −2·¼).
    #[test]
    fn inertia_points_and_forced_acceleration_by_hand() {
        let rect = Shape::Rectangle {
            width: 3.0,
            height: 0.5,
        };
        assert!((rect.inertia(4.0) - 4.0 * 9.25 / 12.0).abs() < 1e-12);
        assert!((Shape::Disc { radius: 3.0 }.inertia(2.0) - 9.0).abs() < 1e-12);
        let b = RigidBody2d::new(rect, 4.0)
            .unwrap()
            .at(DVec2::new(1.0, 2.0), core::f64::consts::FRAC_PI_2);
        assert!((b.world_point(DVec2::new(1.0, 0.0)) - DVec2::new(1.0, 3.0)).length() < 1e-12);
        assert!((b.world_point(DVec2::new(0.0, 0.5)) - DVec2::new(0.5, 2.0)).length() < 1e-12);
        // the turned 3 × 0.5 box spans x ∈ [0.75, 1.25], y ∈ [0.5, 3.5]
        assert!(b.contains(DVec2::new(1.2, 3.4)) && !b.contains(DVec2::new(1.3, 2.0)));
        assert!(!b.contains(DVec2::new(1.0, 3.6)) && b.contains(DVec2::new(0.8, 0.6)));
        // a right triangle (0,0), (3,0), (0,1) about its centroid (1, ⅓), turned by +90°:
        // its corners go to (⅓, −1), (⅓, 2), (−⅔, −1), so at y = 1.5 it spans x ∈ [⅙, ⅓];
        // turned by −90° instead it would span x ∈ [−⅓, −⅙] at y = −1.5
        let (tri, c) =
            ConvexPolygon::new(&[DVec2::ZERO, DVec2::new(3.0, 0.0), DVec2::new(0.0, 1.0)]).unwrap();
        let t = RigidBody2d::new(Shape::Polygon(tri), 1.0)
            .unwrap()
            .at(DVec2::ZERO, core::f64::consts::FRAC_PI_2);
        assert!(c.distance(DVec2::new(1.0, 1.0 / 3.0)) < 1e-12);
        assert!(t.contains(DVec2::new(0.25, 1.5)), "up the turned long leg");
        assert!(
            !t.contains(DVec2::new(-0.25, -1.5)),
            "where −90° would put it"
        );
        let sys = ForcedBody {
            inv_mass: 0.5,
            inv_inertia: 0.25,
            load: BodyFixedForce {
                force: DVec2::new(2.0, 1.0),
                point_in_body: DVec2::new(1.0, 0.0),
            },
        };
        let mut a = [0.0; 3];
        sys.acceleration(
            0.0,
            &[5.0, 6.0, core::f64::consts::FRAC_PI_2],
            &[0.0; 3],
            &mut a,
        );
        assert!(
            (a[0] - 1.0).abs() < 1e-12 && (a[1] - 0.5).abs() < 1e-12 && (a[2] + 0.5).abs() < 1e-12,
            "{a:?}"
        );
        assert_eq!(sys.dof(), 3);
    }

    #[test]
    fn spinning_body_with_the_shared_integrators() {
        // a pure couple-free spin check: force through the centre gives no rotation
        let sys = ForcedBody {
            inv_mass: 1.0,
            inv_inertia: 1.0,
            load: BodyFixedForce {
                force: DVec2::new(1.0, 0.0),
                point_in_body: DVec2::ZERO,
            },
        };
        let (mut q, mut v) = (vec![0.0; 3], vec![0.0; 3]);
        let mut s = Scratch::default();
        for k in 0..100 {
            step(
                Integrator::Rk4,
                &sys,
                k as f64 * 0.01,
                0.01,
                &mut q,
                &mut v,
                &mut s,
            )
            .unwrap();
        }
        assert!((q[0] - 0.5).abs() < 1e-12 && q[2] == 0.0);
    }
}
