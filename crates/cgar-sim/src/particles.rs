//! Particle systems (Skript 8.1, 8.1.1): structure-of-arrays state, emitters, forces and the
//! life cycle spawn → move → die, with the fire preset of the lecture.
//!
//! Alive particles occupy the first [`Particles::len`] slots of every array; a dying particle
//! is replaced by the last alive one (its slot is reused), so the arrays the renderer reads
//! hold no holes. Stepping is deterministic: the emitter draws from a seeded generator and the
//! parallel path (feature `parallel`) computes exactly what the sequential one does.
//!
//! A flame in three lines, then its first second at 60 steps per second; the renderer reads the
//! positions and colours each particle by its life fraction:
//!
//! ```
//! use cgar_sim::particles::{ParticleSystem, fire};
//! use glam::Vec3;
//! let mut flame = ParticleSystem::fire(Vec3::ZERO)?;
//! for _ in 0..60 {
//!     flame.step(1.0 / 60.0)?;
//! }
//! let p = &flame.particles;
//! assert!((900..=1100).contains(&p.len())); // 1000 particles/s, none dead yet (they live ~2 s)
//! assert!(p.positions.iter().all(|x| x.y >= 0.0)); // launched upwards, buoyancy beats gravity
//! let colours: Vec<_> = p.life_fractions().map(fire::colour).collect(); // premultiplied RGBA
//! assert_eq!(colours.len(), p.len());
//! // a step that is not a positive finite number is an error, and nothing changes
//! assert!(flame.step(f32::NAN).is_err());
//! # Ok::<(), cgar_sim::SimError>(())
//! ```

use cgar_math::random::SplitMix64;
use glam::{Vec3, Vec4};

use crate::error::{Result, SimError, non_negative, positive};
use crate::integrator::{self, Integrator, Scratch, SecondOrderSystem};

/// External forces on every particle (Skript 8.1.1).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct Forces {
    /// Gravitational acceleration g in m/s²; the force is m·g. Default (0, −9.81, 0).
    pub gravity: Vec3,
    /// Wind force F_wind in N, the same on every particle. Default zero.
    pub wind: Vec3,
    /// Linear drag coefficient c in N·s/m (force −c·v). Default 0.
    pub drag: f32,
    /// Buoyancy acceleration b in m/s² (hot gas rising; beyond the lecture's gravity and
    /// wind). Default zero.
    pub buoyancy: Vec3,
}

impl Default for Forces {
    fn default() -> Self {
        Self {
            gravity: Vec3::new(0.0, -9.81, 0.0),
            wind: Vec3::ZERO,
            drag: 0.0,
            buoyancy: Vec3::ZERO,
        }
    }
}

impl Forces {
    fn validate(&self) -> Result<()> {
        if !(self.gravity.is_finite() && self.wind.is_finite() && self.buoyancy.is_finite()) {
            return Err(SimError::InvalidParameter {
                name: "gravity/wind",
                value: f64::NAN,
                reason: "must be finite",
            });
        }
        non_negative("drag", self.drag as f64)
    }

    /// The acceleration F/m = g + b + (F_wind − c·v)/m.
    #[inline]
    pub fn acceleration(&self, velocity: Vec3, mass: f32) -> Vec3 {
        self.gravity + self.buoyancy + (self.wind - velocity * self.drag) / mass
    }
}

/// Where and how particles are born.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct Emitter {
    /// Particles per second. Default 100.
    pub rate: f32,
    /// Centre of the emitting disc in m. Default the origin.
    pub position: Vec3,
    /// Radius of the emitting disc (in the plane ⟂ `direction`) in m. Default 0 (a point).
    pub radius: f32,
    /// Mean launch direction (normalised on use). Default +y.
    pub direction: Vec3,
    /// Half angle of the launch cone in radians. Default 0.3.
    pub cone_angle: f32,
    /// Mean launch speed in m/s. Default 1.
    pub speed: f32,
    /// Launch speeds are uniform in speed ± speed_spread (m/s). Default 0.2.
    pub speed_spread: f32,
    /// Mean lifetime in s. Default 2.
    pub lifetime: f32,
    /// Lifetimes are uniform in lifetime ± lifetime_spread (s). Default 0.
    pub lifetime_spread: f32,
    /// Mass of each particle in kg. Default 0.001.
    pub mass: f32,
    /// Seed of the emitter's random generator. Default 1.
    pub seed: u64,
}

impl Default for Emitter {
    fn default() -> Self {
        Self {
            rate: 100.0,
            position: Vec3::ZERO,
            radius: 0.0,
            direction: Vec3::Y,
            cone_angle: 0.3,
            speed: 1.0,
            speed_spread: 0.2,
            lifetime: 2.0,
            lifetime_spread: 0.0,
            mass: 0.001,
            seed: 1,
        }
    }
}

impl Emitter {
    fn validate(&self) -> Result<()> {
        non_negative("rate", self.rate as f64)?;
        non_negative("radius", self.radius as f64)?;
        non_negative("cone_angle", self.cone_angle as f64)?;
        non_negative("speed", self.speed as f64)?;
        non_negative("speed_spread", self.speed_spread as f64)?;
        positive("lifetime", self.lifetime as f64)?;
        non_negative("lifetime_spread", self.lifetime_spread as f64)?;
        if self.lifetime_spread >= self.lifetime {
            return Err(SimError::InvalidParameter {
                name: "lifetime_spread",
                value: self.lifetime_spread as f64,
                reason: "must be smaller than the lifetime",
            });
        }
        positive("mass", self.mass as f64)?;
        if !self.position.is_finite() {
            return Err(SimError::InvalidParameter {
                name: "position",
                value: f64::NAN,
                reason: "must be finite",
            });
        }
        cgar_math::vector::normalize(self.direction)?;
        Ok(())
    }
}

/// Parameters of a particle system.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct ParticleParams {
    /// Forces. Default [`Forces::default`].
    pub forces: Forces,
    /// Integration scheme. Default the lecture's [`Integrator::ExplicitEuler`].
    pub integrator: Integrator,
    /// Most particles alive at once; emission stops at the limit. Default 100 000.
    pub max_particles: usize,
}

impl Default for ParticleParams {
    fn default() -> Self {
        Self {
            forces: Forces::default(),
            integrator: Integrator::ExplicitEuler,
            max_particles: 100_000,
        }
    }
}

/// Structure-of-arrays particle state; index i of every array is particle i.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Particles {
    /// Positions p in m.
    pub positions: Vec<Vec3>,
    /// Velocities v in m/s.
    pub velocities: Vec<Vec3>,
    /// Masses in kg.
    pub masses: Vec<f32>,
    /// Ages in s.
    pub ages: Vec<f32>,
    /// Lifetimes in s.
    pub lifetimes: Vec<f32>,
}

impl Particles {
    /// Number of alive particles.
    pub fn len(&self) -> usize {
        self.positions.len()
    }

    /// True when none is alive.
    pub fn is_empty(&self) -> bool {
        self.positions.is_empty()
    }

    /// Adds one particle; fails for a non-positive mass or lifetime or a non-finite state.
    pub fn push(&mut self, position: Vec3, velocity: Vec3, mass: f32, lifetime: f32) -> Result<()> {
        positive("mass", mass as f64)?;
        positive("lifetime", lifetime as f64)?;
        if !(position.is_finite() && velocity.is_finite()) {
            return Err(SimError::InvalidParameter {
                name: "position/velocity",
                value: f64::NAN,
                reason: "must be finite",
            });
        }
        self.positions.push(position);
        self.velocities.push(velocity);
        self.masses.push(mass);
        self.ages.push(0.0);
        self.lifetimes.push(lifetime);
        Ok(())
    }

    fn swap_remove(&mut self, i: usize) {
        self.positions.swap_remove(i);
        self.velocities.swap_remove(i);
        self.masses.swap_remove(i);
        self.ages.swap_remove(i);
        self.lifetimes.swap_remove(i);
    }

    /// Removes particles whose position or velocity is not finite; returns how many.
    pub fn remove_non_finite(&mut self) -> usize {
        let mut removed = 0;
        let mut i = 0;
        while i < self.len() {
            if self.positions[i].is_finite() && self.velocities[i].is_finite() {
                i += 1;
            } else {
                self.swap_remove(i);
                removed += 1;
            }
        }
        removed
    }

    /// Normalised ages age / lifetime in [0, 1], for colour and size over life.
    pub fn life_fractions(&self) -> impl Iterator<Item = f32> + '_ {
        self.ages
            .iter()
            .zip(&self.lifetimes)
            .map(|(a, l)| (a / l).clamp(0.0, 1.0))
    }
}

/// What one step did.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct StepReport {
    /// Particles born.
    pub spawned: usize,
    /// Particles that died.
    pub died: usize,
    /// Particles alive after the step.
    pub alive: usize,
}

/// How many particles an emitter owes: Σ rate · dt over the steps taken, and how many it has
/// emitted (or dropped at the particle limit). Whole particles are born as the total owed
/// passes them, so fractional rates accumulate exactly, and a change of dt or rate carries on
/// from where emission stood (no jump, nothing lost).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct Emission {
    owed: f64,
    emitted: u64,
}

/// A particle system: state, emitters and parameters.
#[derive(Debug, Clone)]
pub struct ParticleSystem {
    /// The particles.
    pub particles: Particles,
    /// Parameters.
    pub params: ParticleParams,
    /// Each emitter with its generator and its emission account.
    emitters: Vec<(Emitter, SplitMix64, Emission)>,
    time: f64,
    scratch: Scratch<f32>,
}

struct Dynamics<'a> {
    forces: Forces,
    masses: &'a [f32],
}

impl SecondOrderSystem<f32> for Dynamics<'_> {
    fn dof(&self) -> usize {
        self.masses.len() * 3
    }
    fn acceleration(&self, _t: f32, _q: &[f32], v: &[f32], a: &mut [f32]) {
        for (i, m) in self.masses.iter().enumerate() {
            let vi = Vec3::new(v[3 * i], v[3 * i + 1], v[3 * i + 2]);
            let ai = self.forces.acceleration(vi, *m);
            a[3 * i..3 * i + 3].copy_from_slice(&ai.to_array());
        }
    }
}

/// Relative tolerance on age ≥ lifetime and on emission counts, so a lifetime or rate that is a
/// whole number of steps ends on that step instead of depending on rounding.
const TIME_TOLERANCE: f64 = 1e-6;

impl ParticleSystem {
    /// An empty system.
    pub fn new(params: ParticleParams) -> Result<Self> {
        params.forces.validate()?;
        Ok(Self {
            particles: Particles::default(),
            params,
            emitters: Vec::new(),
            time: 0.0,
            scratch: Scratch::default(),
        })
    }

    /// The fire preset ready to step: [`fire::forces`] and one [`fire::emitter`] at
    /// `position`, integrated by the lecture's explicit Euler.
    pub fn fire(position: Vec3) -> Result<Self> {
        if let Some(bad) = position.to_array().into_iter().find(|c| !c.is_finite()) {
            return Err(SimError::InvalidParameter {
                name: "fire position",
                value: f64::from(bad),
                reason: "must be finite",
            });
        }
        let mut system = Self::new(ParticleParams {
            forces: fire::forces(),
            ..Default::default()
        })?;
        system.add_emitter(fire::emitter(position))?;
        Ok(system)
    }

    /// Adds an emitter; fails for invalid emitter parameters.
    pub fn add_emitter(&mut self, emitter: Emitter) -> Result<()> {
        emitter.validate()?;
        let rng = SplitMix64::new(emitter.seed);
        self.emitters.push((emitter, rng, Emission::default()));
        Ok(())
    }

    /// The emitters.
    pub fn emitters(&self) -> impl Iterator<Item = &Emitter> {
        self.emitters.iter().map(|(e, _, _)| e)
    }

    /// Mutable access to emitter `i` (rate, position … may change between steps).
    pub fn emitter_mut(&mut self, i: usize) -> Option<&mut Emitter> {
        self.emitters.get_mut(i).map(|(e, _, _)| e)
    }

    /// Simulated time in s.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// One step of `dt` seconds: age and remove expired particles, integrate the rest, then
    /// emit new ones. Fails for an invalid `dt` or when the state blows up (left unchanged).
    pub fn step(&mut self, dt: f32) -> Result<StepReport> {
        integrator::check_dt(dt as f64)?;
        self.params.forces.validate()?;
        for (e, _, _) in &self.emitters {
            e.validate()?;
        }
        // 1. age and die
        let mut died = 0;
        let mut i = 0;
        while i < self.particles.len() {
            self.particles.ages[i] += dt;
            let (age, life) = (
                self.particles.ages[i] as f64,
                self.particles.lifetimes[i] as f64,
            );
            if age >= life * (1.0 - TIME_TOLERANCE) {
                self.particles.swap_remove(i);
                died += 1;
            } else {
                i += 1;
            }
        }
        // 2. move
        self.integrate(dt)?;
        // 3. emit: each emitter owes rate · dt more particles ([`Emission`]); the tolerance is
        //    relative to the running total, so a rate and step that make a whole number of
        //    particles per second give exactly that number.
        let mut spawned = 0;
        for (e, rng, account) in &mut self.emitters {
            account.owed += e.rate as f64 * dt as f64;
            let due = (account.owed * (1.0 + TIME_TOLERANCE)).floor() as u64;
            let n = due.saturating_sub(account.emitted);
            account.emitted += n;
            for _ in 0..n {
                if self.particles.len() >= self.params.max_particles {
                    break;
                }
                let (p, v, life) = sample(e, rng);
                self.particles.push(p, v, e.mass, life)?;
                spawned += 1;
            }
        }
        self.time += dt as f64;
        Ok(StepReport {
            spawned,
            died,
            alive: self.particles.len(),
        })
    }

    /// Moves every particle by one step of `dt` under the forces, without aging or emitting.
    /// Explicit and symplectic Euler run a fused loop (in parallel with the `parallel`
    /// feature); Verlet and RK4 go through [`integrator::step`].
    ///
    /// A blow-up (a non-finite position or velocity, which with validated forces only arises
    /// from overflow) is reported as [`SimError::Unstable`]. Particles are independent, so the
    /// fused loops update in place and leave the offending particles non-finite;
    /// [`Particles::remove_non_finite`] drops them.
    pub fn integrate(&mut self, dt: f32) -> Result<()> {
        integrator::check_dt(dt as f64)?;
        let forces = self.params.forces;
        let p = &mut self.particles;
        let integrator = self.params.integrator;
        let finite = match integrator {
            Integrator::ExplicitEuler | Integrator::SymplecticEuler => {
                euler(p, forces, dt, integrator == Integrator::SymplecticEuler)
            }
            other => {
                let dynamics = Dynamics {
                    forces,
                    masses: &p.masses,
                };
                // integrator::step checks finiteness and leaves the state unchanged on failure
                integrator::step(
                    other,
                    &dynamics,
                    self.time as f32,
                    dt,
                    bytemuck::cast_slice_mut(&mut p.positions),
                    bytemuck::cast_slice_mut(&mut p.velocities),
                    &mut self.scratch,
                )?;
                true
            }
        };
        if finite {
            Ok(())
        } else {
            Err(SimError::Unstable {
                time: self.time,
                reason: "a particle position or velocity became NaN or infinite".into(),
            })
        }
    }
}

/// One explicit or symplectic Euler step of a slice of particles. Works on the flat `f32`
/// view of the `Vec3` arrays, four particles (twelve floats) at a time, so the compiler can
/// vectorise it; returns 0 when every new value is finite and NaN otherwise (x·0 is NaN
/// exactly for non-finite x, and the sum propagates it without a branch; each value is
/// multiplied by 0 before the sum, since v + p can overflow where v and p are finite).
fn euler_chunk(
    pos: &mut [Vec3],
    vel: &mut [Vec3],
    mass: &[f32],
    f: Forces,
    dt: f32,
    symplectic: bool,
) -> f32 {
    let g = (f.gravity + f.buoyancy).to_array();
    let w = f.wind.to_array();
    let c = f.drag;
    let p: &mut [f32] = bytemuck::cast_slice_mut(pos);
    let v: &mut [f32] = bytemuck::cast_slice_mut(vel);
    // Four particles are twelve floats, three SIMD vectors whose lanes cycle x y z x | y z x y
    // | z x y z; the per-axis constants are laid out the same way.
    let pat = |a: [f32; 3], k: usize| Vec4::new(a[k % 3], a[(k + 1) % 3], a[(k + 2) % 3], a[k % 3]);
    let (g4, w4) = (
        [pat(g, 0), pat(g, 1), pat(g, 2)],
        [pat(w, 0), pat(w, 1), pat(w, 2)],
    );
    let mut lanes = [Vec4::ZERO; 3];
    let mut pc = p.chunks_exact_mut(12);
    let mut vc = v.chunks_exact_mut(12);
    let mut mc = mass.chunks_exact(4);
    for ((p12, v12), m4) in (&mut pc).zip(&mut vc).zip(&mut mc) {
        let inv = Vec4::ONE / Vec4::from_slice(m4);
        let invs = [
            Vec4::new(inv.x, inv.x, inv.x, inv.y),
            Vec4::new(inv.y, inv.y, inv.z, inv.z),
            Vec4::new(inv.z, inv.w, inv.w, inv.w),
        ];
        for k in 0..3 {
            let vs = &mut v12[4 * k..4 * k + 4];
            let ps = &mut p12[4 * k..4 * k + 4];
            let v_old = Vec4::from_slice(vs);
            let a = g4[k] + (w4[k] - v_old * c) * invs[k];
            let v_new = v_old + a * dt;
            let p_new = Vec4::from_slice(ps) + if symplectic { v_new } else { v_old } * dt;
            v_new.write_to_slice(vs);
            p_new.write_to_slice(ps);
            lanes[k] += v_new * 0.0 + p_new * 0.0;
        }
    }
    let mut poison = (lanes[0] + lanes[1] + lanes[2]).element_sum();
    for ((p3, v3), m) in pc
        .into_remainder()
        .chunks_exact_mut(3)
        .zip(vc.into_remainder().chunks_exact_mut(3))
        .zip(mc.remainder())
    {
        let inv = 1.0 / m;
        for k in 0..3 {
            let a = g[k] + (w[k] - c * v3[k]) * inv;
            let v_old = v3[k];
            let v_new = v_old + dt * a;
            let p_new = p3[k] + dt * if symplectic { v_new } else { v_old };
            v3[k] = v_new;
            p3[k] = p_new;
            poison += v_new * 0.0 + p_new * 0.0;
        }
    }
    poison
}

/// Returns true when every new value is finite.
fn euler(p: &mut Particles, f: Forces, dt: f32, symplectic: bool) -> bool {
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        const CHUNK: usize = 1 << 14;
        if p.len() > 4 * CHUNK {
            let poison: f32 = p
                .positions
                .par_chunks_mut(CHUNK)
                .zip(p.velocities.par_chunks_mut(CHUNK))
                .zip(p.masses.par_chunks(CHUNK))
                .map(|((pos, vel), m)| euler_chunk(pos, vel, m, f, dt, symplectic))
                .sum();
            return poison == 0.0;
        }
    }
    euler_chunk(
        &mut p.positions,
        &mut p.velocities,
        &p.masses,
        f,
        dt,
        symplectic,
    ) == 0.0
}

/// Draws one particle: a point of the emitter disc, a direction in the cone, a speed and a
/// lifetime.
fn sample(e: &Emitter, rng: &mut SplitMix64) -> (Vec3, Vec3, f32) {
    let axis = e.direction.normalize_or(Vec3::Y);
    let (t1, t2) = axis.any_orthonormal_pair();
    // uniform on the disc
    let r = e.radius * rng.next_f32().sqrt();
    let a = rng.next_f32() * core::f32::consts::TAU;
    let pos = e.position + (t1 * a.cos() + t2 * a.sin()) * r;
    // uniform on the spherical cap of half angle cone_angle
    let cos_max = e.cone_angle.cos();
    let cos_t = 1.0 - rng.next_f32() * (1.0 - cos_max);
    let sin_t = (1.0 - cos_t * cos_t).max(0.0).sqrt();
    let phi = rng.next_f32() * core::f32::consts::TAU;
    let dir = axis * cos_t + (t1 * phi.cos() + t2 * phi.sin()) * sin_t;
    let speed = (e.speed + e.speed_spread * rng.range_f32(-1.0, 1.0)).max(0.0);
    let life = e.lifetime + e.lifetime_spread * rng.range_f32(-1.0, 1.0);
    (pos, dir * speed, life)
}

/// The fire preset (Skript 8.1.1): particles launched upwards in a narrow cone, pushed
/// sideways by wind, with colour and size over their life for the renderer.
pub mod fire {
    use super::{Emitter, Forces};
    use glam::{Vec3, Vec4};

    /// An emitter for a small flame at `position`: 1000 particles/s living 2 s (±0.3 s),
    /// launched at 1.5 ± 0.5 m/s in a 0.35 rad cone from a 5 cm disc.
    pub fn emitter(position: Vec3) -> Emitter {
        Emitter {
            rate: 1000.0,
            position,
            radius: 0.05,
            direction: Vec3::Y,
            cone_angle: 0.35,
            speed: 1.5,
            speed_spread: 0.5,
            lifetime: 2.0,
            lifetime_spread: 0.3,
            mass: 0.001,
            seed: 7,
        }
    }

    /// The lecture's gravity F_G and a light breeze F_WIND along +x, plus buoyancy slightly
    /// stronger than gravity and air drag, so the hot particles rise and slow down.
    pub fn forces() -> Forces {
        Forces {
            gravity: Vec3::new(0.0, -9.81, 0.0),
            wind: Vec3::new(0.002, 0.0, 0.0),
            drag: 0.002,
            buoyancy: Vec3::new(0.0, 10.6, 0.0),
        }
    }

    /// Premultiplied-alpha colour over life t ∈ [0, 1]: a white-yellow core, orange, red, then
    /// grey smoke fading out. The opacity stays below one and falls over life, so that blended
    /// premultiplied ("over") dense regions converge to these colours and sparse edges fade;
    /// the smoke's grey is darker than the flame and more opaque than its brightness.
    pub fn colour(t: f32) -> Vec4 {
        // linear RGB (the renderer encodes sRGB): red needs little green in linear light
        const KEYS: [(f32, [f32; 4]); 6] = [
            (0.0, [1.0, 0.85, 0.45, 0.65]),
            (0.15, [1.0, 0.45, 0.06, 0.55]),
            (0.4, [0.75, 0.1, 0.012, 0.45]),
            (0.65, [0.25, 0.04, 0.01, 0.32]),
            (0.8, [0.06, 0.055, 0.05, 0.22]),
            (1.0, [0.08, 0.08, 0.08, 0.0]),
        ];
        let t = t.clamp(0.0, 1.0);
        for w in KEYS.windows(2) {
            let ((t0, c0), (t1, c1)) = (w[0], w[1]);
            if t <= t1 {
                let s = (t - t0) / (t1 - t0);
                let c = Vec4::from(c0).lerp(Vec4::from(c1), s);
                return Vec4::new(c.x * c.w, c.y * c.w, c.z * c.w, c.w);
            }
        }
        Vec4::ZERO
    }

    /// Billboard size in m over life t ∈ [0, 1]: grows from 4 cm, then shrinks as it burns out.
    pub fn size(t: f32) -> f32 {
        let t = t.clamp(0.0, 1.0);
        0.04 + 0.08 * t * (1.0 - t) * 4.0 * (1.0 - 0.5 * t)
    }
}

#[cfg(test)]
mod tests {

    /// Wind, drag and a mass of 1 g through the system's own force pass, RK4 and Verlet,
    /// against the closed form of `accuracy::DragParticle` (k = c/m = 2/s, a₀ = g + F_wind/m):
    /// after 1 s of Δt = 1/60 s, RK4 within 2e-5 m (f32 rounding; its own error is ~1e-7) and
    /// velocity Verlet within 2e-3 m (second order), each below the one before.
    #[test]
    fn wind_drag_and_mass_follow_the_closed_form() {
        use crate::accuracy::DragParticle;
        let forces = Forces {
            gravity: Vec3::new(0.0, -9.81, 0.0),
            wind: Vec3::new(0.003, 0.0, -0.001),
            drag: 0.002,
            buoyancy: Vec3::ZERO,
        };
        let (x0, v0, mass) = (Vec3::new(0.1, 0.2, 0.0), Vec3::new(0.5, 4.0, 0.3), 0.001);
        let exact = DragParticle::from_forces(&forces, mass as f64)
            .unwrap()
            .exact(1.0, x0.as_dvec3(), v0.as_dvec3())
            .0;
        let error = |integrator| {
            let mut sys = ParticleSystem::new(ParticleParams {
                forces,
                integrator,
                ..ParticleParams::default()
            })
            .unwrap();
            sys.particles.push(x0, v0, mass, 10.0).unwrap();
            for _ in 0..60 {
                sys.step(1.0 / 60.0).unwrap();
            }
            (sys.particles.positions[0].as_dvec3() - exact).length()
        };
        let (rk4, verlet, euler) = (
            error(Integrator::Rk4),
            error(Integrator::VelocityVerlet),
            error(Integrator::ExplicitEuler),
        );
        assert!(rk4 < 2e-5, "RK4 off by {rk4} m");
        assert!(verlet < 2e-3 && verlet > rk4, "Verlet off by {verlet} m");
        assert!(euler > verlet, "explicit Euler off by {euler} m");
    }

    /// Emitter sampling against its distributions: 20 000 particles from a tilted disc of
    /// radius 0.5 (emitted after the step's move, so the first step shows them as sampled):
    /// every start point on the disc (in the plane ⟂ the axis, within the radius), uniform
    /// (E[r²] = R²/2); every direction within the cone (uniform on the cap: E[cos θ] =
    /// (1 + cos θ_max)/2); speeds and lifetimes uniform in their spreads (means 2 and 1). The
    /// `max_particles` cap stops emission there.
    #[test]
    fn emitter_sampling_follows_its_distributions_and_the_cap_holds() {
        let axis = Vec3::new(1.0, 2.0, 0.5).normalize();
        let e = Emitter {
            rate: 4e6,
            position: Vec3::new(1.0, 2.0, 3.0),
            radius: 0.5,
            direction: axis * 3.0,
            cone_angle: 0.3,
            speed: 2.0,
            speed_spread: 0.5,
            lifetime: 1.0,
            lifetime_spread: 0.25,
            mass: 0.01,
            seed: 9,
        };
        let mut sys = ParticleSystem::new(ParticleParams {
            forces: Forces {
                gravity: Vec3::ZERO,
                ..Default::default()
            },
            max_particles: 1_000_000,
            ..Default::default()
        })
        .unwrap();
        sys.add_emitter(e.clone()).unwrap();
        sys.step(0.005).unwrap();
        let p = &sys.particles;
        let n = p.len();
        assert_eq!(n, 20_000);
        let (mut r2, mut cos, mut speed, mut life) = (0.0f64, 0.0f64, 0.0f64, 0.0f64);
        for i in 0..n {
            let d = p.positions[i] - e.position;
            assert!(d.dot(axis).abs() < 1e-5, "off the disc plane");
            assert!(d.length() <= 0.5 + 1e-5, "outside the disc");
            r2 += d.length_squared() as f64;
            let v = p.velocities[i];
            let c = v.normalize().dot(axis);
            assert!(c >= 0.3f32.cos() - 1e-5, "outside the cone: {c}");
            cos += c as f64;
            assert!((1.5 - 1e-5..=2.5 + 1e-5).contains(&v.length()));
            speed += v.length() as f64;
            assert!((0.75 - 1e-6..=1.25 + 1e-6).contains(&p.lifetimes[i]));
            life += p.lifetimes[i] as f64;
            assert_eq!(p.masses[i], 0.01);
        }
        let nf = n as f64;
        // centred: the mean offset on the disc and the mean sideways part of the direction
        // vanish (each coordinate has σ ≤ R/2 = 0.25 and ≤ sin 0.3; 4 standard errors)
        let mean_d = p
            .positions
            .iter()
            .map(|x| (*x - e.position).as_dvec3())
            .sum::<glam::DVec3>()
            / nf;
        assert!(
            mean_d.length() < 4.0 * 0.25 / nf.sqrt() * 3f64.sqrt(),
            "disc off centre: {mean_d}"
        );
        let side = p
            .velocities
            .iter()
            .map(|v| {
                let u = v.normalize();
                (u - axis * u.dot(axis)).as_dvec3()
            })
            .sum::<glam::DVec3>()
            / nf;
        assert!(
            side.length() < 4.0 * 0.3f64.sin() / nf.sqrt() * 3f64.sqrt(),
            "cone off axis: {side}"
        );
        // 4 standard errors: uniform r² on [0, R²] has σ = R²/√12
        assert!((r2 / nf - 0.125).abs() < 4.0 * 0.25 / 12f64.sqrt() / nf.sqrt());
        let want_cos = (1.0 + 0.3f64.cos()) / 2.0;
        assert!(
            (cos / nf - want_cos).abs() < 4.0 * (1.0 - 0.3f64.cos()) / 12f64.sqrt() / nf.sqrt()
        );
        assert!((speed / nf - 2.0).abs() < 4.0 * 1.0 / 12f64.sqrt() / nf.sqrt());
        assert!((life / nf - 1.0).abs() < 4.0 * 0.5 / 12f64.sqrt() / nf.sqrt());
        // the cap: emission stops at max_particles, and resumes as particles die
        sys.params.max_particles = 25_000;
        let r = sys.step(0.005).unwrap();
        assert_eq!((r.alive, r.spawned), (25_000, 5_000));
    }
    use super::*;

    fn fire_system() -> ParticleSystem {
        let mut s = ParticleSystem::new(ParticleParams {
            forces: fire::forces(),
            ..Default::default()
        })
        .unwrap();
        s.add_emitter(fire::emitter(Vec3::ZERO)).unwrap();
        s
    }

    /// The shortcut is the preset assembled by hand, step for step (bitwise), and rejects a
    /// non-finite position.
    #[test]
    fn fire_shortcut_equals_the_hand_built_preset() {
        let mut a = ParticleSystem::fire(Vec3::ZERO).unwrap();
        let mut b = fire_system();
        for _ in 0..30 {
            assert_eq!(a.step(0.02).unwrap(), b.step(0.02).unwrap());
        }
        assert_eq!(a.particles, b.particles);
        assert!(ParticleSystem::fire(Vec3::new(f32::NAN, 0.0, 0.0)).is_err());
        // the error names the offending coordinate
        match ParticleSystem::fire(Vec3::new(1.0, f32::NEG_INFINITY, 2.0)) {
            Err(SimError::InvalidParameter { name, value, .. }) => {
                assert_eq!((name, value), ("fire position", f64::NEG_INFINITY));
            }
            other => panic!("{other:?}"),
        }
    }

    /// F/m = g + b + (F_wind − c·v)/m by hand, each term distinct: g = (0, −9.81, 0),
    /// b = (0.5, 10.6, 0), F_wind = (0.003, 0, −0.001) N, c = 0.002 N·s/m, v = (1, 2, −3) m/s,
    /// m = 0.001 kg: (0.5 + 3 − 2, −9.81 + 10.6 − 4, −1 + 6) = (1.5, −3.21, 5).
    #[test]
    fn acceleration_by_hand() {
        let f = Forces {
            gravity: Vec3::new(0.0, -9.81, 0.0),
            wind: Vec3::new(0.003, 0.0, -0.001),
            drag: 0.002,
            buoyancy: Vec3::new(0.5, 10.6, 0.0),
        };
        let a = f.acceleration(Vec3::new(1.0, 2.0, -3.0), 0.001);
        assert!((a - Vec3::new(1.5, -3.21, 5.0)).length() < 1e-5, "{a}");
        // the same force through RK4's path (Dynamics), one particle at rest for one tiny step
        let mut s = ParticleSystem::new(ParticleParams {
            forces: f,
            integrator: Integrator::Rk4,
            ..Default::default()
        })
        .unwrap();
        s.particles
            .push(Vec3::ZERO, Vec3::new(1.0, 2.0, -3.0), 0.001, 1.0)
            .unwrap();
        s.integrate(1e-4).unwrap();
        let dv = (s.particles.velocities[0] - Vec3::new(1.0, 2.0, -3.0)) / 1e-4;
        assert!((dv - Vec3::new(1.5, -3.21, 5.0)).length() < 0.05, "{dv}");
    }

    /// Each of gravity, wind and buoyancy alone non-finite is refused.
    #[test]
    fn every_non_finite_force_is_refused() {
        for k in 0..3 {
            let mut f = Forces::default();
            let bad = Vec3::new(f32::INFINITY, 0.0, 0.0);
            match k {
                0 => f.gravity = bad,
                1 => f.wind = bad,
                _ => f.buoyancy = bad,
            }
            let err = ParticleSystem::new(ParticleParams {
                forces: f,
                ..Default::default()
            });
            assert!(matches!(err, Err(SimError::InvalidParameter { .. })), "{k}");
        }
    }

    /// len/is_empty, the emitters handed back, the clock and life fractions age/lifetime
    /// clamped to [0, 1] (0.5 s of 2 s is 0.25; past its lifetime a particle reads 1).
    #[test]
    fn accessors_report_the_state() {
        let mut s = ParticleSystem::new(ParticleParams::default()).unwrap();
        assert!(s.particles.is_empty());
        let e = Emitter {
            rate: 10.0,
            seed: 3,
            ..Default::default()
        };
        s.add_emitter(e.clone()).unwrap();
        assert_eq!(s.emitters().cloned().collect::<Vec<_>>(), vec![e]);
        for _ in 0..3 {
            s.step(0.25).unwrap();
        }
        assert_eq!(s.time(), 0.75);
        assert!(!s.particles.is_empty());
        let mut p = Particles::default();
        for (age, life) in [(0.0, 2.0), (0.5, 2.0), (3.0, 2.0)] {
            p.push(Vec3::ZERO, Vec3::ZERO, 1.0, life).unwrap();
            *p.ages.last_mut().unwrap() = age;
        }
        assert_eq!(p.life_fractions().collect::<Vec<_>>(), vec![0.0, 0.25, 1.0]);
    }

    /// A particle dies on the step whose age reaches its lifetime up to a relative 1e-6 of
    /// rounding: short by 5e-7 it dies, short by 3e-6 it lives one more step.
    #[test]
    fn death_at_the_lifetime_tolerates_rounding_only() {
        let dt = 0.125f32; // exact in binary: the age after one step is exactly dt
        for (short, dies) in [(5e-7f32, true), (3e-6, false)] {
            let mut s = ParticleSystem::new(ParticleParams::default()).unwrap();
            s.particles
                .push(Vec3::ZERO, Vec3::ZERO, 1.0, dt * (1.0 + short))
                .unwrap();
            let r = s.step(dt).unwrap();
            assert_eq!(r.died == 1, dies, "short by {short}");
        }
    }

    /// Emission and time follow the steps actually taken: 0.5 s at 10 ms then 0.5 s at
    /// 2.5 ms is 1 s of time and, at 1000 particles/s (living longer), 1000 particles — with
    /// a constant-step clock (t = steps · dt) the second half would rewind time to 0.625 s.
    #[test]
    fn a_change_of_step_keeps_time_and_emission_continuous() {
        let mut s = ParticleSystem::new(ParticleParams::default()).unwrap();
        s.add_emitter(Emitter {
            rate: 1000.0,
            lifetime: 5.0,
            lifetime_spread: 0.0,
            ..Default::default()
        })
        .unwrap();
        for _ in 0..50 {
            s.step(0.01).unwrap();
        }
        assert_eq!(s.particles.len(), 500);
        for _ in 0..200 {
            s.step(0.0025).unwrap();
        }
        assert!((s.time() - 1.0).abs() < 1e-6, "{}", s.time());
        assert_eq!(s.particles.len(), 1000);
        // a rate change carries on from there: 0.1 s at 200/s adds 20
        if let Some(e) = s.emitter_mut(0) {
            e.rate = 200.0;
        }
        for _ in 0..10 {
            s.step(0.01).unwrap();
        }
        assert_eq!(s.particles.len(), 1020);
    }

    #[test]
    fn emission_and_life_cycle_reach_steady_state() {
        let mut s = ParticleSystem::new(ParticleParams::default()).unwrap();
        s.add_emitter(Emitter {
            rate: 1000.0,
            lifetime: 2.0,
            ..Default::default()
        })
        .unwrap();
        let mut born = 0;
        let mut died = 0;
        for _ in 0..600 {
            let r = s.step(1.0 / 60.0).unwrap();
            born += r.spawned;
            died += r.died;
        }
        assert_eq!(born, 10_000); // floor(1000 · 10 s)
        assert_eq!(born - died, s.particles.len());
        // a 2 s lifetime at 1000/s keeps ~2000 alive
        assert!(
            (s.particles.len() as i64 - 2000).abs() <= 17,
            "{}",
            s.particles.len()
        );
        assert!(s.particles.ages.iter().all(|&a| a < 2.0));
    }

    #[test]
    fn particles_follow_the_lecture_euler() {
        let mut s = ParticleSystem::new(ParticleParams {
            forces: Forces {
                wind: Vec3::new(0.5, 0.0, 0.0),
                ..Default::default()
            },
            ..Default::default()
        })
        .unwrap();
        s.particles
            .push(
                Vec3::new(0.0, 10.0, 0.0),
                Vec3::new(2.0, 5.0, 0.0),
                1.5,
                100.0,
            )
            .unwrap();
        let dt = 0.01;
        for _ in 0..10 {
            s.integrate(dt).unwrap();
        }
        let a = Vec3::new(0.5 / 1.5, -9.81, 0.0);
        let n = 10.0;
        let want = Vec3::new(0.0, 10.0, 0.0)
            + Vec3::new(2.0, 5.0, 0.0) * n * dt
            + a * dt * dt * n * (n - 1.0) / 2.0;
        assert!((s.particles.positions[0] - want).length() < 1e-4);
    }

    #[test]
    fn deterministic_and_parallel_equals_sequential() {
        let run = || {
            let mut s = fire_system();
            for _ in 0..120 {
                s.step(1.0 / 60.0).unwrap();
            }
            s.particles
        };
        let (a, b) = (run(), run());
        let bits = |p: &Particles| {
            p.positions
                .iter()
                .flat_map(|v| v.to_array().map(f32::to_bits))
                .collect::<Vec<_>>()
        };
        assert_eq!(bits(&a), bits(&b));
        // a large system takes the parallel path; compare with the chunk kernel on one thread
        let mut big = Particles::default();
        for i in 0..100_000 {
            let f = i as f32;
            big.push(
                Vec3::new(f.sin(), f.cos(), 0.0),
                Vec3::new(0.1 * f.cos(), 1.0, 0.0),
                1.0 + (i % 3) as f32,
                5.0,
            )
            .unwrap();
        }
        let mut seq = big.clone();
        assert!(euler(&mut big, fire::forces(), 0.01, false));
        euler_chunk(
            &mut seq.positions,
            &mut seq.velocities,
            &seq.masses,
            fire::forces(),
            0.01,
            false,
        );
        assert_eq!(bits(&big), bits(&seq));
    }

    #[test]
    fn all_integrators_step_particles() {
        for integrator in Integrator::ALL {
            let mut s = ParticleSystem::new(ParticleParams {
                integrator,
                ..Default::default()
            })
            .unwrap();
            s.particles.push(Vec3::ZERO, Vec3::X, 1.0, 10.0).unwrap();
            for _ in 0..100 {
                s.integrate(0.01).unwrap();
            }
            // constant acceleration: y = −g t²/2 up to the first-order schemes' O(dt) error
            let y = s.particles.positions[0].y;
            assert!((y + 0.5 * 9.81).abs() < 0.06, "{integrator:?}: {y}");
        }
    }

    #[test]
    fn bad_input_is_rejected() {
        assert!(
            ParticleSystem::new(ParticleParams {
                forces: Forces {
                    drag: -1.0,
                    ..Default::default()
                },
                ..Default::default()
            })
            .is_err()
        );
        let mut s = fire_system();
        assert!(s.step(0.0).is_err());
        assert!(s.step(f32::NAN).is_err());
        assert!(
            s.add_emitter(Emitter {
                lifetime: 0.0,
                ..Default::default()
            })
            .is_err()
        );
        assert!(
            s.add_emitter(Emitter {
                direction: Vec3::ZERO,
                ..Default::default()
            })
            .is_err()
        );
        assert!(s.particles.push(Vec3::NAN, Vec3::ZERO, 1.0, 1.0).is_err());
        assert!(s.particles.push(Vec3::ZERO, Vec3::ZERO, 0.0, 1.0).is_err());
    }

    #[test]
    fn vectorised_kernel_matches_the_formula() {
        let f = Forces {
            wind: Vec3::new(0.3, -0.1, 0.2),
            drag: 0.05,
            ..fire::forces()
        };
        for symplectic in [false, true] {
            let mut p = Particles::default();
            for i in 0..1003 {
                let x = i as f32 * 0.37;
                p.push(
                    Vec3::new(x.sin(), x.cos(), x),
                    Vec3::new(x.cos(), 1.0 - x.sin(), 0.5),
                    0.5 + (i % 7) as f32,
                    1.0,
                )
                .unwrap();
            }
            let before = p.clone();
            let dt = 0.01;
            assert!(euler(&mut p, f, dt, symplectic));
            for i in 0..p.len() {
                let (x, v, m) = (before.positions[i], before.velocities[i], before.masses[i]);
                let a = f.gravity + f.buoyancy + (f.wind - v * f.drag) / m;
                let v1 = v + a * dt;
                let x1 = x + if symplectic { v1 } else { v } * dt;
                assert!(
                    (p.velocities[i] - v1).length() < 1e-5 && (p.positions[i] - x1).length() < 1e-5,
                    "particle {i}"
                );
            }
        }
    }

    #[test]
    fn overflow_is_reported_and_cleaned_up() {
        let mut s = ParticleSystem::new(ParticleParams::default()).unwrap();
        s.particles.push(Vec3::ZERO, Vec3::X, 1.0, 10.0).unwrap();
        s.particles
            .push(Vec3::ZERO, Vec3::new(3e38, 0.0, 0.0), 1.0, 10.0)
            .unwrap();
        assert!(matches!(s.integrate(10.0), Err(SimError::Unstable { .. })));
        assert_eq!(s.particles.remove_non_finite(), 1);
        assert_eq!(s.particles.len(), 1);
        assert!(s.integrate(0.01).is_ok());
    }

    /// A blow-up is found in the four-particle kernel, in its remainder and on the parallel
    /// path (100 000 particles): one particle overflowing among many makes the step fail. A
    /// state near the largest f32 (2e38, where p + v would overflow) that stays finite is no
    /// blow-up.
    #[test]
    fn blow_ups_are_found_on_every_path_and_large_finite_states_are_not() {
        let f = Forces::default();
        for (n, bad) in [(8, 5), (7, 6), (100_000, 77_777)] {
            let mut p = Particles::default();
            for i in 0..n {
                let v = if i == bad { 3e38 } else { 1.0 };
                p.push(Vec3::ZERO, Vec3::new(v, 0.0, 0.0), 1.0, 1.0)
                    .unwrap();
            }
            let mut fine = p.clone();
            fine.velocities[bad] = Vec3::X;
            assert!(euler(&mut fine, f, 0.01, false), "{n} finite particles");
            assert!(
                !euler(&mut p, f, 10.0, false),
                "{n} particles, #{bad} overflows"
            );
        }
        for symplectic in [false, true] {
            let mut p = Particles::default();
            for _ in 0..7 {
                p.push(Vec3::splat(2e38), Vec3::splat(2e38), 1.0, 1.0)
                    .unwrap();
                p.push(Vec3::splat(2e38), Vec3::splat(-2e38), 1.0, 1.0)
                    .unwrap();
            }
            assert!(
                euler(&mut p, f, 1e-3, symplectic),
                "symplectic {symplectic}"
            );
            assert!(p.positions.iter().all(|x| x.is_finite()));
        }
    }

    /// The fire preset's numbers as its docs give them: 1000 particles/s (after 1 s at
    /// 60 steps/s, 1000 of them), lifetimes 2 ± 0.3 s, speeds 1.5 ± 0.5 m/s within a 0.35 rad
    /// cone about +y, from a 5 cm disc; under its forces a particle at rest accelerates by
    /// g + b + F_wind/m = (0.002/0.001, −9.81 + 10.6, 0) = (2, 0.79, 0) m/s².
    #[test]
    fn fire_preset_by_its_numbers() {
        let a = fire::forces().acceleration(Vec3::ZERO, fire::emitter(Vec3::ZERO).mass);
        assert!((a - Vec3::new(2.0, 0.79, 0.0)).length() < 1e-5, "{a}");
        let mut s = ParticleSystem::fire(Vec3::new(0.0, 1.0, 0.0)).unwrap();
        // no forces, so every particle keeps its launch velocity
        s.params.forces = Forces {
            gravity: Vec3::ZERO,
            ..Forces::default()
        };
        for _ in 0..60 {
            s.step(1.0 / 60.0).unwrap();
        }
        let p = &s.particles;
        assert_eq!(p.len(), 1000);
        assert!(
            p.lifetimes
                .iter()
                .all(|l| (1.7 - 1e-6..=2.3 + 1e-6).contains(l))
        );
        assert!(p.lifetimes.iter().any(|l| *l < 1.8) && p.lifetimes.iter().any(|l| *l > 2.2));
        for (x, v) in p.positions.iter().zip(&p.velocities) {
            // the newest particles have not moved: they sit on the disc, radius 5 cm, at y = 1
            let speed = v.length();
            assert!((1.0 - 1e-4..=2.0 + 1e-4).contains(&speed), "{speed}");
            assert!(v.y / speed >= 0.35f32.cos() - 1e-4, "outside the cone: {v}");
            assert!(x.y >= 1.0 - 1e-6);
        }
        let newest = p.positions.iter().filter(|x| (x.y - 1.0).abs() < 1e-6);
        assert!(newest.clone().count() > 0);
        assert!(newest.clone().all(|x| x.x.hypot(x.z) <= 0.05 + 1e-6));
        assert!(newest.clone().any(|x| x.x.hypot(x.z) > 0.04));
    }

    /// The fire's keys interpolated by hand: halfway between the first two keys (t = 0.075)
    /// the straight colour is (1, 0.65, 0.255) at opacity 0.6, premultiplied (0.6, 0.39,
    /// 0.153, 0.6); a quarter into the last span (t = 0.85) it is (0.065, 0.06125, 0.0575)
    /// at 0.165. Below 0 and above 1 t is clamped. The size 0.04 + 0.32 t (1 − t)(1 − t/2) m:
    /// 0.04 at birth and death, 0.1 at t = ½, 0.0925 at t = ¼.
    #[test]
    fn fire_colour_and_size_by_hand() {
        let close = |a: Vec4, b: Vec4| (a - b).abs().max_element() < 1e-6;
        let c = fire::colour(0.075);
        assert!(close(c, Vec4::new(0.6, 0.39, 0.153, 0.6)), "{c}");
        let c = fire::colour(0.85);
        let w = 0.165;
        assert!(
            close(c, Vec4::new(0.065 * w, 0.06125 * w, 0.0575 * w, w)),
            "{c}"
        );
        assert!(close(fire::colour(-1.0), fire::colour(0.0)));
        assert!(close(
            fire::colour(0.0),
            Vec4::new(0.65, 0.5525, 0.2925, 0.65)
        ));
        assert!(close(fire::colour(2.0), Vec4::ZERO));
        for (t, want) in [
            (0.0, 0.04),
            (1.0, 0.04),
            (0.5, 0.1),
            (0.25, 0.0925),
            (-3.0, 0.04),
        ] {
            assert!(
                (fire::size(t) - want).abs() < 1e-6,
                "size({t}) = {}",
                fire::size(t)
            );
        }
    }

    #[test]
    fn fire_colour_fades_out() {
        // opaque enough to read as a core, fading to nothing; red before smoke
        assert!(fire::colour(0.0).w > 0.5 && fire::colour(0.0).x > 0.6);
        let mid = fire::colour(0.4);
        assert!(
            mid.x > 2.0 * mid.y && mid.y > 2.0 * mid.z,
            "orange-red: {mid}"
        );
        assert_eq!(fire::colour(1.0).w, 0.0);
        assert!(fire::size(0.5) > fire::size(0.0));
        let mut s = fire_system();
        for _ in 0..60 {
            s.step(1.0 / 60.0).unwrap();
        }
        // launched upwards: the flame rises
        let mean_y: f32 =
            s.particles.positions.iter().map(|p| p.y).sum::<f32>() / s.particles.len() as f32;
        assert!(mean_y > 0.0);
    }
}
