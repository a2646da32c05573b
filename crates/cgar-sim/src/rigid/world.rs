//! A 2D world of rigid bodies with contacts, solved by sequential impulses (Catto, "Iterative
//! Dynamics with Temporal Coherence", GDC 2005 — the scheme of Box2D).
//!
//! Each step: forces and gravity change the velocities (symplectic Euler); contacts are
//! found; accumulated normal and friction impulses from the previous step are applied again
//! (warm starting); a fixed number of iterations projects the relative velocity at every
//! contact (normal impulses ≥ 0 with restitution, friction |j_t| ≤ μ j_n); finally positions
//! move with the new velocities. Penetration beyond the slop is removed by split impulses
//! (Catto; Chipmunk's bias velocities): a Baumgarte bias solved on pseudo velocities that move
//! the positions this step and are then dropped, so the correction adds no kinetic energy.

use std::collections::BTreeMap;

use glam::DVec2;

use super::RigidBody2d;
use super::collision::{Manifold, candidate_pairs, collide};
use crate::error::{Result, SimError, non_negative, positive};

/// Solver parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct WorldParams {
    /// Gravitational acceleration in m/s². Default (0, −9.81).
    pub gravity: DVec2,
    /// Impulse iterations per step. Default 10.
    pub velocity_iterations: usize,
    /// Fraction of the penetration removed per step (Baumgarte). Default 0.2.
    pub baumgarte: f64,
    /// Penetration allowed without correction, in m. Default 0.005.
    pub slop: f64,
    /// Approach speeds up to this (m/s) do not bounce. Default 1.
    pub restitution_threshold: f64,
    /// Reuse last step's impulses as the starting guess. Default true.
    pub warm_starting: bool,
}

impl Default for WorldParams {
    fn default() -> Self {
        Self {
            gravity: DVec2::new(0.0, -9.81),
            velocity_iterations: 10,
            baumgarte: 0.2,
            slop: 0.005,
            restitution_threshold: 1.0,
            warm_starting: true,
        }
    }
}

#[derive(Debug, Clone, Copy, Default)]
struct ContactState {
    pn: f64,
    pt: f64,
}

#[derive(Debug, Clone)]
struct SolverContact {
    ra: DVec2,
    rb: DVec2,
    mass_n: f64,
    mass_t: f64,
    /// Separation speed that removes the penetration beyond the slop (Baumgarte), solved on
    /// the pseudo velocities only.
    bias: f64,
    /// Restitution's target separation speed, solved on the real velocities.
    bounce: f64,
    /// This step's accumulated pseudo impulse (never warm-started).
    pn_bias: f64,
    state: ContactState,
    feature: u32,
}

#[derive(Debug, Clone)]
struct Arbiter {
    normal: DVec2,
    friction: f64,
    contacts: Vec<SolverContact>,
}

/// Bodies, their contacts and the solver.
///
/// A box dropped on the ground comes to rest on it:
///
/// ```
/// use cgar_sim::rigid::{RigidBody2d, Shape};
/// use cgar_sim::rigid::{World2d, WorldParams};
/// use glam::DVec2;
/// let mut world = World2d::new(WorldParams::default()); // gravity (0, −9.81) m/s²
/// let ground = Shape::Rectangle { width: 10.0, height: 1.0 };
/// world.add(RigidBody2d::fixed(ground, DVec2::new(0.0, -0.5))?); // top face at y = 0
/// let crate_ = Shape::Rectangle { width: 1.0, height: 1.0 };
/// let b = world.add(RigidBody2d::new(crate_, 2.0)?.at(DVec2::new(0.0, 2.0), 0.0));
/// for _ in 0..240 {
///     world.step(1.0 / 60.0)?; // 4 s
/// }
/// let body = &world.bodies[b];
/// assert!((body.position.y - 0.5).abs() < 0.01, "resting on the ground: {}", body.position.y);
/// assert!(body.velocity.length() < 1e-3 && body.angle.abs() < 1e-6);
/// assert!(world.step(-1.0).is_err()); // a negative or non-finite step is an error
/// # Ok::<(), cgar_sim::SimError>(())
/// ```
#[derive(Debug, Clone, Default)]
pub struct World2d {
    /// The bodies; indices are stable.
    pub bodies: Vec<RigidBody2d>,
    /// Parameters.
    pub params: WorldParams,
    arbiters: BTreeMap<(usize, usize), Arbiter>,
    time: f64,
}

fn cross_sv(s: f64, v: DVec2) -> DVec2 {
    DVec2::new(-s * v.y, s * v.x)
}

impl World2d {
    /// An empty world.
    pub fn new(params: WorldParams) -> Self {
        Self {
            params,
            ..Default::default()
        }
    }

    /// Adds a body and returns its index.
    pub fn add(&mut self, body: RigidBody2d) -> usize {
        self.bodies.push(body);
        self.bodies.len() - 1
    }

    /// Simulated time in s.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Number of contact points in the last step.
    pub fn contact_count(&self) -> usize {
        self.arbiters.values().map(|a| a.contacts.len()).sum()
    }

    /// The current contacts, for drawing: (body a, body b, manifold).
    pub fn manifolds(&self) -> Vec<(usize, usize, Manifold)> {
        let mut out = Vec::new();
        for i in 0..self.bodies.len() {
            for j in i + 1..self.bodies.len() {
                if let Some(m) = collide(&self.bodies[i], &self.bodies[j]) {
                    out.push((i, j, m));
                }
            }
        }
        out
    }

    fn validate(&self, dt: f64) -> Result<()> {
        crate::integrator::check_dt(dt)?;
        positive("baumgarte", self.params.baumgarte)?;
        non_negative("slop", self.params.slop)?;
        if !self.params.gravity.is_finite() {
            return Err(SimError::InvalidParameter {
                name: "gravity",
                value: f64::NAN,
                reason: "must be finite",
            });
        }
        for (i, b) in self.bodies.iter().enumerate() {
            // a state set from outside: caught here, by name, rather than as a blow-up (a NaN
            // static body would otherwise just never touch anything)
            if !(b.position.is_finite()
                && b.velocity.is_finite()
                && b.angle.is_finite()
                && b.angular_velocity.is_finite())
            {
                return Err(SimError::InvalidParameter {
                    name: "body state",
                    value: i as f64,
                    reason: "position, velocity, angle and angular velocity must be finite (value: the body's index)",
                });
            }
            non_negative("friction", b.friction)?;
            if !(0.0..=1.0).contains(&b.restitution) {
                return Err(SimError::InvalidParameter {
                    name: "restitution",
                    value: b.restitution,
                    reason: "must lie in [0, 1]",
                });
            }
        }
        Ok(())
    }

    /// Advances the world by `dt` seconds. On failure nothing moves.
    pub fn step(&mut self, dt: f64) -> Result<()> {
        self.validate(dt)?;
        let backup = self.bodies.clone();
        self.step_inner(dt);
        let finite = self.bodies.iter().all(|b| {
            b.position.is_finite()
                && b.velocity.is_finite()
                && b.angle.is_finite()
                && b.angular_velocity.is_finite()
        });
        if !finite {
            self.bodies = backup;
            return Err(SimError::Unstable {
                time: self.time,
                reason: "a rigid body state became NaN or infinite".into(),
            });
        }
        self.time += dt;
        Ok(())
    }

    fn step_inner(&mut self, dt: f64) {
        let p = self.params;
        // 1. forces → velocities
        for b in &mut self.bodies {
            if !b.is_static() {
                let (f, t) = b.accumulated();
                b.velocity += (p.gravity + f * b.inv_mass()) * dt;
                b.angular_velocity += t * b.inv_inertia() * dt;
            }
            b.clear_forces();
        }
        // 2. contacts, keeping accumulated impulses of persisting features
        let mut arbiters = BTreeMap::new();
        // the pairs whose bounding boxes touch, in the (i, j) order of a double loop
        for (i, j) in candidate_pairs(&self.bodies) {
            {
                let (a, b) = (&self.bodies[i], &self.bodies[j]);
                if a.is_static() && b.is_static() {
                    continue;
                }
                let Some(m) = collide(a, b) else { continue };
                let old = self.arbiters.get(&(i, j));
                let inv_dt = 1.0 / dt;
                let contacts = m
                    .contacts
                    .iter()
                    .map(|c| {
                        let ra = c.point - a.position;
                        let rb = c.point - b.position;
                        let k = |d: DVec2| {
                            let (rna, rnb) = (ra.perp_dot(d), rb.perp_dot(d));
                            a.inv_mass()
                                + b.inv_mass()
                                + a.inv_inertia() * rna * rna
                                + b.inv_inertia() * rnb * rnb
                        };
                        let tangent = DVec2::new(m.normal.y, -m.normal.x);
                        let rel = b.velocity_at(c.point) - a.velocity_at(c.point);
                        let vn = rel.dot(m.normal);
                        let e = a.restitution.max(b.restitution);
                        let bounce = if vn < -p.restitution_threshold {
                            -e * vn
                        } else {
                            0.0
                        };
                        let bias = p.baumgarte * inv_dt * (-c.separation - p.slop).max(0.0);
                        let state = old
                            .filter(|_| p.warm_starting)
                            .and_then(|o| o.contacts.iter().find(|oc| oc.feature == c.feature))
                            .map(|oc| oc.state)
                            .unwrap_or_default();
                        SolverContact {
                            ra,
                            rb,
                            mass_n: 1.0 / k(m.normal),
                            mass_t: 1.0 / k(tangent),
                            bias,
                            bounce,
                            pn_bias: 0.0,
                            state,
                            feature: c.feature,
                        }
                    })
                    .collect();
                let friction = (a.friction * b.friction).sqrt();
                arbiters.insert(
                    (i, j),
                    Arbiter {
                        normal: m.normal,
                        friction,
                        contacts,
                    },
                );
            }
        }
        self.arbiters = arbiters;
        // 3. warm start
        let bodies = &mut self.bodies;
        for (&(i, j), arb) in &self.arbiters {
            let tangent = DVec2::new(arb.normal.y, -arb.normal.x);
            for c in &arb.contacts {
                let impulse = arb.normal * c.state.pn + tangent * c.state.pt;
                apply_impulse(bodies, i, j, c.ra, c.rb, impulse);
            }
        }
        // 4. sequential impulses. Split impulses (Catto; Chipmunk's bias velocities): the
        // penetration is pushed out through pseudo velocities that move the positions this
        // step and are then dropped, so the position correction adds no kinetic energy — fed
        // into the real velocities (Baumgarte on velocities) it kept tall stacks rocking.
        let mut pseudo = vec![(DVec2::ZERO, 0.0f64); bodies.len()];
        for _ in 0..p.velocity_iterations {
            for (&(i, j), arb) in self.arbiters.iter_mut() {
                let n = arb.normal;
                let tangent = DVec2::new(n.y, -n.x);
                for c in &mut arb.contacts {
                    // normal
                    let dv = relative_velocity(bodies, i, j, c.ra, c.rb);
                    let dpn = c.mass_n * (-dv.dot(n) + c.bounce);
                    let pn0 = c.state.pn;
                    c.state.pn = (pn0 + dpn).max(0.0);
                    apply_impulse(bodies, i, j, c.ra, c.rb, n * (c.state.pn - pn0));
                    // position correction on the pseudo velocities
                    let dvb = relative_pseudo_velocity(&pseudo, i, j, c.ra, c.rb);
                    let dpb = c.mass_n * (-dvb.dot(n) + c.bias);
                    let pb0 = c.pn_bias;
                    c.pn_bias = (pb0 + dpb).max(0.0);
                    apply_pseudo_impulse(
                        bodies,
                        &mut pseudo,
                        i,
                        j,
                        c.ra,
                        c.rb,
                        n * (c.pn_bias - pb0),
                    );
                    // friction
                    let dv = relative_velocity(bodies, i, j, c.ra, c.rb);
                    let dpt = c.mass_t * (-dv.dot(tangent));
                    let max_t = arb.friction * c.state.pn;
                    let pt0 = c.state.pt;
                    c.state.pt = (pt0 + dpt).clamp(-max_t, max_t);
                    apply_impulse(bodies, i, j, c.ra, c.rb, tangent * (c.state.pt - pt0));
                }
            }
        }
        // 5. positions, with the pseudo velocities of the position correction
        for (b, (vb, wb)) in bodies.iter_mut().zip(&pseudo) {
            if !b.is_static() {
                b.position += (b.velocity + *vb) * dt;
                b.angle += (b.angular_velocity + *wb) * dt;
            }
        }
    }
}

fn relative_velocity(bodies: &[RigidBody2d], i: usize, j: usize, ra: DVec2, rb: DVec2) -> DVec2 {
    let (a, b) = (&bodies[i], &bodies[j]);
    b.velocity + cross_sv(b.angular_velocity, rb) - a.velocity - cross_sv(a.angular_velocity, ra)
}

fn relative_pseudo_velocity(
    pseudo: &[(DVec2, f64)],
    i: usize,
    j: usize,
    ra: DVec2,
    rb: DVec2,
) -> DVec2 {
    let ((va, wa), (vb, wb)) = (pseudo[i], pseudo[j]);
    vb + cross_sv(wb, rb) - va - cross_sv(wa, ra)
}

fn apply_pseudo_impulse(
    bodies: &[RigidBody2d],
    pseudo: &mut [(DVec2, f64)],
    i: usize,
    j: usize,
    ra: DVec2,
    rb: DVec2,
    impulse: DVec2,
) {
    let (a, b) = (&bodies[i], &bodies[j]);
    pseudo[i].0 -= impulse * a.inv_mass();
    pseudo[i].1 -= a.inv_inertia() * ra.perp_dot(impulse);
    pseudo[j].0 += impulse * b.inv_mass();
    pseudo[j].1 += b.inv_inertia() * rb.perp_dot(impulse);
}

fn apply_impulse(
    bodies: &mut [RigidBody2d],
    i: usize,
    j: usize,
    ra: DVec2,
    rb: DVec2,
    impulse: DVec2,
) {
    let a = &mut bodies[i];
    a.velocity -= impulse * a.inv_mass();
    a.angular_velocity -= a.inv_inertia() * ra.perp_dot(impulse);
    let b = &mut bodies[j];
    b.velocity += impulse * b.inv_mass();
    b.angular_velocity += b.inv_inertia() * rb.perp_dot(impulse);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rigid::Shape;

    fn ground() -> RigidBody2d {
        RigidBody2d::fixed(
            Shape::Rectangle {
                width: 40.0,
                height: 1.0,
            },
            DVec2::new(0.0, -0.5),
        )
        .unwrap()
    }

    /// Every body's position, angle and velocities as bits.
    fn state_bits(w: &World2d) -> Vec<[u64; 6]> {
        w.bodies
            .iter()
            .map(|b| {
                [
                    b.position.x,
                    b.position.y,
                    b.angle,
                    b.velocity.x,
                    b.velocity.y,
                    b.angular_velocity,
                ]
                .map(f64::to_bits)
            })
            .collect()
    }

    fn boxy(x: f64, y: f64) -> RigidBody2d {
        RigidBody2d::new(
            Shape::Rectangle {
                width: 1.0,
                height: 1.0,
            },
            1.0,
        )
        .unwrap()
        .at(DVec2::new(x, y), 0.0)
    }

    #[test]
    fn a_stack_of_boxes_comes_to_rest_and_stays() {
        let mut w = World2d::new(WorldParams::default());
        w.add(ground());
        for k in 0..5 {
            w.add(boxy(0.0, 0.5 + k as f64 * 1.0));
        }
        let dt = 1.0 / 60.0;
        for _ in 0..(5.0 / dt) as usize {
            w.step(dt).unwrap();
        }
        let settled: Vec<_> = w.bodies.iter().map(|b| (b.position, b.angle)).collect();
        for _ in 0..(5.0 / dt) as usize {
            w.step(dt).unwrap();
        }
        for (k, b) in w.bodies.iter().enumerate().skip(1) {
            assert!(
                b.velocity.length() < 1e-2 && b.angular_velocity.abs() < 1e-2,
                "box {k} still moves: {b:?}"
            );
            // resting on top of each other (up to the allowed slop) and not drifting
            assert!(
                (b.position.y - (k as f64 - 0.5)).abs() < 0.05,
                "box {k} at {}",
                b.position.y
            );
            assert!(b.position.x.abs() < 0.01 && b.angle.abs() < 0.01);
            assert!((b.position - settled[k].0).length() < 0.005);
        }
    }

    #[test]
    fn a_dropped_box_bounces_with_restitution() {
        let mut w = World2d::new(WorldParams::default());
        w.add(ground());
        let mut b = boxy(0.0, 3.0);
        b.restitution = 0.5;
        let i = w.add(b);
        let mut max_up: f64 = 0.0;
        for _ in 0..200 {
            w.step(1.0 / 120.0).unwrap();
            max_up = max_up.max(w.bodies[i].velocity.y);
        }
        // impact at ~sqrt(2 g 2.5) ≈ 7 m/s, rebound ≈ 3.5 m/s
        assert!((max_up - 3.5).abs() < 0.6, "rebound speed {max_up}");
    }

    /// How far a unit box slides in `seconds` on a long slope of `theta` rad, both surfaces with
    /// friction `mu`, released touching it (at 60 steps/s).
    fn slide_on_slope(theta: f64, mu: f64, seconds: f64) -> f64 {
        let mut w = World2d::new(WorldParams::default());
        let mut g = ground();
        g.position = DVec2::ZERO;
        g.angle = theta;
        g.friction = mu;
        w.add(g);
        let up = DVec2::from_angle(theta).rotate(DVec2::Y);
        let mut b = boxy(0.0, 0.0);
        b.position = up * 1.0;
        b.angle = theta;
        b.friction = mu;
        let i = w.add(b);
        for _ in 0..(seconds * 60.0) as usize {
            w.step(1.0 / 60.0).unwrap();
        }
        (w.bodies[i].position - up).length()
    }

    #[test]
    fn friction_holds_a_box_on_a_gentle_slope_and_not_on_ice() {
        // tan 0.2 ≈ 0.2 < 0.6
        for (mu, should_slide) in [(0.6, false), (0.0, true)] {
            let moved = slide_on_slope(0.2, mu, 2.0);
            assert_eq!(moved > 0.5, should_slide, "mu {mu}: moved {moved}");
        }
    }

    /// Coulomb friction at its threshold μ = tan θ: on a slope of θ = 0.3 rad (tan θ = 0.3093)
    /// a box with μ = 0.32 (3 % above) stays put and with μ = 0.30 (3 % below) slides; well
    /// below, at μ = 0.1, it slides with a = g (sin θ − μ cos θ) = 1.962 m/s², ½ a t² = 0.98 m
    /// in 1 s. (Right at the threshold a is tiny and any solver error a large part of it, so
    /// the closed form is checked away from it.)
    #[test]
    fn friction_at_its_threshold_by_hand() {
        let theta = 0.3f64;
        // (settling onto the slope and the solver's creep: 2.3 cm here)
        let held = slide_on_slope(theta, 0.32, 3.0);
        assert!(held < 0.04, "μ above tan θ: moved {held} m");
        let slid = slide_on_slope(theta, 0.30, 3.0);
        assert!(slid > 0.2, "μ below tan θ: moved only {slid} m");
        let a = 9.81 * (theta.sin() - 0.1 * theta.cos());
        let want = 0.5 * a;
        let moved = slide_on_slope(theta, 0.1, 1.0);
        assert!(
            (moved - want).abs() < 0.05 * want,
            "μ = 0.1: moved {moved} m, ½at² = {want}"
        );
    }

    /// Restitution at its threshold (1 m/s): a box meeting the ground at 0.8 m/s does not bounce,
    /// one at 1.3 m/s leaves it at e·v = 0.5·1.3 m/s (dropped from h = v²/2g).
    #[test]
    fn restitution_at_its_threshold_by_hand() {
        let rebound = |v: f64| {
            let mut w = World2d::new(WorldParams::default());
            w.add(ground());
            let h = v * v / (2.0 * 9.81);
            let mut b = boxy(0.0, 0.5 + h);
            b.restitution = 0.5;
            let i = w.add(b);
            let mut up: f64 = 0.0;
            for _ in 0..240 {
                w.step(1.0 / 480.0).unwrap();
                up = up.max(w.bodies[i].velocity.y);
            }
            up
        };
        let slow = rebound(0.8);
        assert!(slow < 0.05, "0.8 m/s bounced at {slow} m/s");
        let fast = rebound(1.3);
        assert!(
            (fast - 0.65).abs() < 0.07,
            "1.3 m/s bounced at {fast} m/s, e·v = 0.65"
        );
    }

    #[test]
    fn deterministic_and_rejects_bad_steps() {
        let run = || {
            let mut w = World2d::new(WorldParams::default());
            w.add(ground());
            for k in 0..4 {
                let mut b = boxy(0.3 * k as f64, 1.0 + 1.2 * k as f64);
                b.angle = 0.2 * k as f64;
                w.add(b);
            }
            for _ in 0..120 {
                w.step(1.0 / 60.0).unwrap();
            }
            state_bits(&w)
        };
        assert_eq!(run(), run());
        let mut w = World2d::new(WorldParams::default());
        assert!(w.step(0.0).is_err());
        w.add(boxy(0.0, 0.0));
        w.bodies[0].restitution = 2.0;
        assert!(w.step(0.01).is_err());
    }

    proptest::proptest! {
        /// Without contacts or gravity, a world step changes each body's momentum by exactly
        /// F·Δt and its angular velocity by τ·Δt/I for the forces applied (random, at random
        /// points), and the bodies' sum of momenta by ΣF·Δt.
        #[test]
        fn momentum_follows_the_applied_forces(
            forces in proptest::collection::vec(
                (proptest::array::uniform2(-5f64..5.0), proptest::array::uniform2(-0.4f64..0.4)),
                3,
            ),
            dt in 0.001f64..0.05,
        ) {
            let mut w = World2d::new(WorldParams { gravity: DVec2::ZERO, ..WorldParams::default() });
            for k in 0..3 {
                // far apart: no contacts
                let mut b = boxy(10.0 * k as f64, 0.0);
                b.velocity = DVec2::new(0.3 * k as f64, -0.2);
                b.angular_velocity = 0.1 * k as f64;
                w.add(b);
            }
            let before: Vec<(DVec2, f64)> =
                w.bodies.iter().map(|b| (b.velocity * b.mass(), b.angular_velocity)).collect();
            let mut total = DVec2::ZERO;
            for (b, (f, r)) in w.bodies.iter_mut().zip(&forces) {
                let (f, r) = (DVec2::from(*f), DVec2::from(*r));
                b.apply_force_at(f, b.position + r).unwrap();
                total += f;
            }
            w.step(dt).unwrap();
            proptest::prop_assert_eq!(w.contact_count(), 0);
            let mut sum = DVec2::ZERO;
            for ((b, (p0, w0)), (f, r)) in w.bodies.iter().zip(&before).zip(&forces) {
                let (f, r) = (DVec2::from(*f), DVec2::from(*r));
                let p = b.velocity * b.mass();
                proptest::prop_assert!((p - *p0 - f * dt).length() < 1e-9);
                let tau = r.x * f.y - r.y * f.x;
                proptest::prop_assert!((b.angular_velocity - w0 - tau * dt / b.inertia()).abs() < 1e-9);
                sum += p - *p0;
            }
            proptest::prop_assert!((sum - total * dt).length() < 1e-9);
        }
    }

    /// The overlap of two convex polygons along their least-overlapping face normal (the
    /// separating-axis test, written here apart from the collider); ≤ 0 when they are apart.
    fn sat_overlap(a: &RigidBody2d, b: &RigidBody2d) -> f64 {
        let corners = |body: &RigidBody2d| -> Vec<DVec2> {
            let poly = body.shape.polygon().unwrap();
            poly.vertices()
                .iter()
                .map(|v| body.world_point(*v))
                .collect()
        };
        let (pa, pb) = (corners(a), corners(b));
        let mut least = f64::INFINITY;
        for poly in [&pa, &pb] {
            for i in 0..poly.len() {
                let edge = poly[(i + 1) % poly.len()] - poly[i];
                let axis = edge.perp().normalize();
                let span = |q: &[DVec2]| {
                    q.iter()
                        .map(|v| v.dot(axis))
                        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), d| {
                            (lo.min(d), hi.max(d))
                        })
                };
                let ((a0, a1), (b0, b1)) = (span(&pa), span(&pb));
                least = least.min(a1.min(b1) - a0.max(b0));
            }
        }
        least
    }

    /// A pile of boxes stacked from the ground up without touching, in the order given.
    fn pile(boxes: &[(f64, f64, f64, f64, f64)], params: WorldParams) -> World2d {
        let mut w = World2d::new(params);
        w.add(ground());
        let mut y = 0.0;
        for &(width, height, mass, x, angle) in boxes {
            let reach = 0.5 * width.hypot(height);
            y += reach + 0.05;
            let b = RigidBody2d::new(Shape::Rectangle { width, height }, mass)
                .unwrap()
                .at(DVec2::new(x, y), angle);
            y += reach;
            w.add(b);
        }
        w
    }

    /// The largest overlap of any two bodies (≤ 0: none touch).
    fn worst_overlap(w: &World2d) -> f64 {
        let mut worst = f64::NEG_INFINITY;
        for (i, b) in w.bodies.iter().enumerate() {
            for c in &w.bodies[..i] {
                worst = worst.max(sat_overlap(b, c));
            }
        }
        worst
    }

    proptest::proptest! {
        // a fixed seed: how long a pile rocks is measured, not bounded in closed form, so the
        // cases are the same on every run (the regression file replays the slowest found)
        #![proptest_config(proptest::prelude::ProptestConfig {
            cases: 24,
            rng_seed: proptest::test_runner::RngSeed::Fixed(0x6367_6172),
            ..proptest::prelude::ProptestConfig::default()
        })]

        /// Random piles of boxes (sizes, masses, offsets, tilts) dropped on the ground: after
        /// 15 s no two bodies overlap by more than the slop plus one step of gravity's sink,
        /// g·Δt² (the position correction pushes any deeper overlap back to the slop), with
        /// the default parameters; and with 20 solver iterations every pile has come to rest
        /// after 40 s. (At the default 10 iterations a tall pile with light boxes under heavy
        /// ones may rock for a long time — sequential impulses converge slowly through a
        /// stack; 148 of 150 random piles were at rest after 8 s, the slowest after 15.4 s.
        /// With 20 the slowest found, a five-box tower of tall boxes, rocks until 24 s.)
        #[test]
        fn random_piles_settle_without_interpenetration(
            boxes in proptest::collection::vec(
                (0.4f64..1.4, 0.4f64..1.4, 0.5f64..3.0, -0.3f64..0.3, -0.3f64..0.3),
                2..7,
            ),
        ) {
            let dt = 1.0 / 60.0;
            for iterations in [WorldParams::default().velocity_iterations, 20] {
                let mut w = pile(&boxes, WorldParams { velocity_iterations: iterations, ..Default::default() });
                let seconds = if iterations == 20 { 40 } else { 15 };
                for _ in 0..60 * seconds {
                    w.step(dt).unwrap();
                }
                let p = w.params;
                let allowed = p.slop + p.gravity.length() * dt * dt + 1e-6;
                let overlap = worst_overlap(&w);
                proptest::prop_assert!(
                    overlap <= allowed,
                    "{} iterations: an overlap of {} m (allowed {})", iterations, overlap, allowed
                );
                if iterations == 20 {
                    for (i, b) in w.bodies.iter().enumerate().skip(1) {
                        proptest::prop_assert!(
                            b.velocity.length() < 0.05 && b.angular_velocity.abs() < 0.05,
                            "box {} still moves: {:?}", i, b
                        );
                    }
                }
            }
        }
    }

    /// A box resting on the ground (1 mm deep) and one far away: the clock counts the steps
    /// taken, the only manifold is ground → resting box with normal +y and its two bottom
    /// corners, and the solver holds those two contacts.
    #[test]
    fn time_contacts_and_manifolds_report_the_state() {
        let mut w = World2d::new(WorldParams::default());
        w.add(ground());
        w.add(boxy(0.0, 0.499));
        w.add(boxy(10.0, 3.0));
        let m = w.manifolds();
        assert_eq!(m.len(), 1, "{m:?}");
        let (i, j, man) = &m[0];
        assert_eq!((*i, *j), (0, 1));
        assert!((man.normal - DVec2::Y).length() < 1e-12, "{:?}", man.normal);
        let mut xs: Vec<f64> = man.contacts.iter().map(|c| c.point.x).collect();
        xs.sort_by(f64::total_cmp);
        assert_eq!(xs.len(), 2);
        assert!(
            (xs[0] + 0.5).abs() < 1e-9 && (xs[1] - 0.5).abs() < 1e-9,
            "{xs:?}"
        );
        assert_eq!(w.contact_count(), 0, "no step taken yet");
        for _ in 0..3 {
            w.step(0.01).unwrap();
        }
        assert_eq!(w.contact_count(), 2);
        assert!((w.time() - 0.03).abs() < 1e-15, "{}", w.time());
    }

    /// One body's relative velocity at `p` against another's, from their states `(x, v, ω)`
    /// before the step (x) and after it (v, ω): v_b + ω_b × r_b − v_a − ω_a × r_a.
    fn relative_at(p: DVec2, a: (DVec2, DVec2, f64), b: (DVec2, DVec2, f64)) -> DVec2 {
        let at = |(x, v, w): (DVec2, DVec2, f64)| v + DVec2::new(-w * (p - x).y, w * (p - x).x);
        at(b) - at(a)
    }

    /// One iteration of sequential impulses solves a lone contact's rows exactly. A box
    /// (1 kg, I = 1/6 kg·m², tilted 0.3 rad) falls at 2 m/s onto a free flat box (2 kg,
    /// I = 1/3) rising at 0.5 m/s, meeting it with one corner, restitution ½, no friction,
    /// no gravity: the approach is 2.5 m/s, the impulse j = (2.5 + ½·2.5)/k with
    /// k = 1/2 + 1/1 + 3 r_a,x² + 6 r_b,x² (the normal is +y), and the contact separates at
    /// e·2.5 = 1.25 m/s. Then the tangent row: a box meeting a 0.2 rad slope
    /// with one corner while sliding along it at 0.3 m/s (μ = 1, no bounce) stops sliding at
    /// that point after one iteration, which needs the tangent's own effective mass.
    #[test]
    fn one_iteration_solves_a_lone_contact_exactly() {
        let params = WorldParams {
            gravity: DVec2::ZERO,
            velocity_iterations: 1,
            ..Default::default()
        };
        let corner = |angle: f64| DVec2::from_angle(angle).rotate(DVec2::new(-0.5, -0.5));
        // normal row, two free bodies
        let mut w = World2d::new(params);
        let mut a = RigidBody2d::new(
            Shape::Rectangle {
                width: 1.0,
                height: 1.0,
            },
            2.0,
        )
        .unwrap();
        a.friction = 0.0;
        a.velocity = DVec2::new(0.0, 0.5);
        w.add(a);
        let mut b = boxy(0.2, 0.5 - corner(0.3).y - 1e-4);
        b.angle = 0.3;
        b.velocity = DVec2::new(0.0, -2.0);
        b.restitution = 0.5;
        b.friction = 0.0;
        w.add(b);
        let m = w.manifolds();
        assert_eq!(m.len(), 1);
        assert_eq!(m[0].2.contacts.len(), 1, "{m:?}");
        assert!((m[0].2.normal - DVec2::Y).length() < 1e-12);
        let p = m[0].2.contacts[0].point;
        assert!(
            (p.x - (0.2 + corner(0.3).x)).abs() < 1e-9,
            "the corner: {p}"
        );
        let (xa, xb) = (w.bodies[0].position, w.bodies[1].position);
        let (rax, rbx) = ((p - xa).x, (p - xb).x);
        let k = 0.5 + 1.0 + 3.0 * rax * rax + 6.0 * rbx * rbx;
        let j = 3.75 / k;
        w.step(0.01).unwrap();
        let (ba, bb) = (&w.bodies[0], &w.bodies[1]);
        assert!(
            (ba.velocity - DVec2::new(0.0, 0.5 - j / 2.0)).length() < 1e-12,
            "{:?}",
            ba.velocity
        );
        assert!(
            (bb.velocity - DVec2::new(0.0, -2.0 + j)).length() < 1e-12,
            "{:?}",
            bb.velocity
        );
        assert!((ba.angular_velocity + 3.0 * rax * j).abs() < 1e-12);
        assert!((bb.angular_velocity - 6.0 * rbx * j).abs() < 1e-12);
        let rel = relative_at(
            p,
            (xa, ba.velocity, ba.angular_velocity),
            (xb, bb.velocity, bb.angular_velocity),
        );
        assert!((rel.y - 1.25).abs() < 1e-12, "separates at {}", rel.y);

        // tangent row, on a slope
        let theta = 0.2;
        let mut w = World2d::new(params);
        let mut slope = ground();
        slope.position = DVec2::ZERO;
        slope.angle = theta;
        slope.friction = 1.0;
        w.add(slope);
        let (n, t) = (
            DVec2::from_angle(theta).rotate(DVec2::Y),
            DVec2::from_angle(theta).rotate(DVec2::X),
        );
        let mut b = boxy(0.0, 0.0);
        b.angle = theta + 0.35;
        b.position = n * (0.5 - corner(0.35).y - 1e-4);
        b.velocity = -2.0 * n + 0.3 * t;
        b.friction = 1.0;
        w.add(b);
        let m = w.manifolds();
        assert_eq!(m[0].2.contacts.len(), 1);
        assert!((m[0].2.normal - n).length() < 1e-12);
        let p = m[0].2.contacts[0].point;
        let before = (w.bodies[0].position, w.bodies[1].position);
        w.step(0.01).unwrap();
        let bb = &w.bodies[1];
        let rel = relative_at(
            p,
            (before.0, DVec2::ZERO, 0.0),
            (before.1, bb.velocity, bb.angular_velocity),
        );
        assert!(rel.dot(t).abs() < 1e-12, "still slides at {}", rel.dot(t));
        assert!(rel.dot(n) > -2.0, "the normal row acted: {}", rel.dot(n));
    }

    /// An approach at exactly the restitution threshold (1 m/s, exact in binary) does not
    /// bounce; one just faster does, at e·v. A tilted box meets the ground with one corner, so
    /// one iteration gives the contact point's separation speed exactly.
    #[test]
    fn restitution_threshold_is_inclusive() {
        let low = DVec2::from_angle(0.3).rotate(DVec2::new(-0.5, -0.5)).y;
        for (v, want) in [(1.0, 0.0), (1.0 + 1e-9, 0.5 * (1.0 + 1e-9))] {
            let mut w = World2d::new(WorldParams {
                gravity: DVec2::ZERO,
                velocity_iterations: 1,
                ..Default::default()
            });
            w.add(ground());
            let mut b = boxy(0.0, -low - 1e-4);
            b.angle = 0.3;
            b.velocity = DVec2::new(0.0, -v);
            b.restitution = 0.5;
            b.friction = 0.0; // a friction row after the normal one would disturb it
            w.add(b);
            let p = w.manifolds()[0].2.contacts[0].point;
            let x = w.bodies[1].position;
            w.step(0.01).unwrap();
            let b = &w.bodies[1];
            let rel = relative_at(
                p,
                (DVec2::ZERO, DVec2::ZERO, 0.0),
                (x, b.velocity, b.angular_velocity),
            );
            assert!((rel.y - want).abs() < 1e-12, "{v} m/s: {}", rel.y);
        }
    }

    /// A torque that overflows the angular velocity alone (position and velocity stay finite)
    /// is a blow-up: the step fails, and neither the bodies nor the clock move.
    #[test]
    fn an_angular_blow_up_is_refused_and_moves_nothing() {
        let mut w = World2d::new(WorldParams {
            gravity: DVec2::ZERO,
            ..Default::default()
        });
        w.add(boxy(0.0, 0.0));
        w.step(0.5).unwrap();
        // τ = 0.5 m · 1e308 N, ω += τ·Δt/I with I = 1/6 kg·m²: 3e308 rad/s, past f64::MAX
        w.bodies[0]
            .apply_force_at(DVec2::new(0.0, 1e308), DVec2::new(0.5, 0.0))
            .unwrap();
        let before = state_bits(&w);
        assert!(matches!(w.step(1.0), Err(SimError::Unstable { .. })));
        assert_eq!(state_bits(&w), before);
        assert_eq!(w.time(), 0.5);
        // and the position alone: 1e308 m/s for 2 s, while velocity and spin stay finite
        let mut w = World2d::new(WorldParams {
            gravity: DVec2::ZERO,
            ..Default::default()
        });
        w.add(boxy(0.0, 0.0));
        w.bodies[0].velocity = DVec2::new(0.0, 1e308);
        let before = state_bits(&w);
        assert!(matches!(w.step(2.0), Err(SimError::Unstable { .. })));
        assert_eq!(state_bits(&w), before);
    }

    /// NaN or an infinity in a parameter, a body's state, material, shape or position, or the
    /// step is an error naming it, and a failed step moves nothing.
    #[test]
    fn non_finite_input_is_an_error_and_moves_nothing() {
        let world = || {
            let mut w = World2d::new(WorldParams::default());
            w.add(ground());
            w.add(boxy(0.0, 0.6));
            w.add(boxy(0.2, 1.8));
            w.step(1.0 / 60.0).unwrap();
            w
        };
        let name_of = |w: &mut World2d| match w.step(1.0 / 60.0) {
            Err(SimError::InvalidParameter { name, .. }) => name,
            other => panic!("{other:?}"),
        };
        for bad in [f64::NAN, f64::INFINITY] {
            type Breaker = fn(&mut World2d, f64);
            let breakers: [(&str, Breaker); 9] = [
                ("baumgarte", |w, x| w.params.baumgarte = x),
                ("slop", |w, x| w.params.slop = x),
                ("gravity", |w, x| w.params.gravity.y = x),
                ("friction", |w, x| w.bodies[2].friction = x),
                ("restitution", |w, x| w.bodies[1].restitution = x),
                ("body state", |w, x| w.bodies[2].position.x = x),
                ("body state", |w, x| w.bodies[1].angular_velocity = x),
                ("body state", |w, x| w.bodies[0].position.y = x),
                ("body state", |w, x| w.bodies[1].angle = x),
            ];
            for (name, brk) in breakers {
                let mut w = world();
                brk(&mut w, bad);
                let before = state_bits(&w);
                assert_eq!(name_of(&mut w), name, "{name} = {bad}");
                assert_eq!(
                    state_bits(&w),
                    before,
                    "{name} = {bad}: a failed step moved something"
                );
            }
            let mut w = world();
            assert!(w.step(bad).is_err());
            let shapes = [
                Shape::Rectangle {
                    width: bad,
                    height: 1.0,
                },
                Shape::Rectangle {
                    width: 1.0,
                    height: bad,
                },
                Shape::Disc { radius: bad },
            ];
            for shape in shapes {
                assert!(RigidBody2d::new(shape.clone(), 1.0).is_err());
                assert!(RigidBody2d::fixed(shape, DVec2::ZERO).is_err());
            }
            assert!(RigidBody2d::new(Shape::Disc { radius: 1.0 }, bad).is_err());
            assert!(RigidBody2d::fixed(Shape::Disc { radius: 1.0 }, DVec2::new(bad, 0.0)).is_err());
            assert!(
                crate::rigid::ConvexPolygon::new(&[DVec2::ZERO, DVec2::X, DVec2::new(0.0, bad)])
                    .is_err()
            );
            let mut b = boxy(0.0, 0.0);
            assert!(b.apply_force_at(DVec2::new(bad, 0.0), DVec2::ZERO).is_err());
            assert!(b.apply_force_at(DVec2::X, DVec2::new(0.0, bad)).is_err());
            assert_eq!(
                b.accumulated(),
                (DVec2::ZERO, 0.0),
                "a refused force was kept"
            );
        }
    }
}
