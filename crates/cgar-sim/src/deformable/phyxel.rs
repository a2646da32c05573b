//! Point-based elasticity (Skript 8.3, after [MKN⁺04]: Müller, Keiser, Nealen, Pauly, Gross &
//! Alexa, *Point Based Animation of Elastic, Plastic and Melting Objects*, SCA 2004).
//!
//! The body is a set of particles ("phyxels") with rest positions x⁰ᵢ, masses mᵢ and one
//! support radius h. Everything below is evaluated in the rest configuration's neighbourhoods,
//! which are fixed at construction (a Lagrangian method):
//!
//! 1. **Kernel and volume.** w(r, h) = 315 / (64 π h⁹) · (h² − r²)³ for r < h, else 0
//!    ([MKN⁺04] §4, the poly6 kernel); ρᵢ = Σⱼ mⱼ wᵢⱼ (j = i included), vᵢ = mᵢ / ρᵢ.
//! 2. **Displacement gradient by moving least squares** (§4.2). With uᵢ = xᵢ − x⁰ᵢ and
//!    x⁰ᵢⱼ = x⁰ⱼ − x⁰ᵢ, the moment matrix Aᵢ = Σⱼ x⁰ᵢⱼ x⁰ᵢⱼᵀ wᵢⱼ and
//!    dⱼ = Aᵢ⁻¹ x⁰ᵢⱼ wᵢⱼ, the gradient is ∇u = Σⱼ (uⱼ − uᵢ) dⱼᵀ, entry (a, b) = ∂u_a/∂x_b. It
//!    reproduces every linear displacement field exactly.
//! 3. **Strain and stress** (§4.3). F = I + ∇u; Green's strain ε = ½ (FᵀF − I), zero for every
//!    rigid motion; Hooke's law for an isotropic material σ = λ tr(ε) I + 2μ ε with the Lamé
//!    constants λ = Eν / ((1 + ν)(1 − 2ν)), μ = E / (2 (1 + ν)). (The paper writes the strain
//!    without the ½ and its forces with a factor 2; the forces are the same.)
//! 4. **Forces** (§4.4) are minus the gradient of the energy Uᵢ = vᵢ (½ ε : σ + ½ k_v (det F − 1)²)
//!    — the second term is the paper's volume conservation: the force phyxel i's strain puts
//!    on a neighbour j is fⱼ = −vᵢ (F σ + k_v (det F − 1) cof F) dⱼ, on i itself the same with
//!    dᵢ = −Σⱼ dⱼ. They sum to zero (momentum is kept).
//! 5. **Plasticity** (§5, optional): the stress uses ε − ε_plastic; where ‖ε − ε_plastic‖
//!    exceeds the yield strain, ε_plastic grows by Δt · creep · (ε − ε_plastic), clamped to a
//!    largest norm.
//! 6. **Explicit integration**: v += Δt (f / m + g), damped, then x += Δt v (symplectic Euler;
//!    the paper uses leap-frog, the same order). Explicit steps are stable only below about the
//!    time a pressure wave needs to cross a neighbour distance, [`PhyxelBody::stable_dt`];
//!    [`PhyxelBody::step`] refuses a longer step.

use glam::{Mat3, Vec3};

use super::outer;
use crate::error::{Result, SimError, non_negative, positive};

/// Plastic flow of [MKN⁺04] §5: where the elastic strain's Frobenius norm exceeds
/// `yield_strain`, the plastic strain creeps towards it.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct Plasticity {
    /// c_yield: the elastic strain (Frobenius norm, dimensionless) above which the body flows.
    /// Default 0.05.
    pub yield_strain: f32,
    /// c_creep in 1/s: the rate at which the plastic strain takes up the elastic strain above
    /// the yield. Default 5.
    pub creep: f32,
    /// c_max: the largest plastic strain (Frobenius norm). Default 0.5.
    pub max_strain: f32,
}

impl Default for Plasticity {
    fn default() -> Self {
        Self {
            yield_strain: 0.05,
            creep: 5.0,
            max_strain: 0.5,
        }
    }
}

/// Parameters of a [`PhyxelBody`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct PhyxelParams {
    /// Young's modulus E in Pa. Default 50 000 (a soft rubber).
    pub young_modulus: f32,
    /// Poisson's ratio ν, dimensionless, in [0, 0.5). Default 0.3.
    pub poisson_ratio: f32,
    /// k_v in Pa: the stiffness of the volume-conservation energy ½ k_v (det F − 1)², which
    /// also suppresses the modes MLS cannot see. Default 10 000.
    pub volume_stiffness: f32,
    /// Gravitational acceleration in m/s². Default (0, −9.81, 0).
    pub gravity: Vec3,
    /// Optional ground plane y = ground in m. Default none.
    pub ground: Option<f32>,
    /// Velocity damping in 1/s: v is scaled by 1 − damping·Δt each step. Default 2.
    pub damping: f32,
    /// Plastic flow; none (the default) is a purely elastic body.
    pub plasticity: Option<Plasticity>,
}

impl Default for PhyxelParams {
    fn default() -> Self {
        Self {
            young_modulus: 5.0e4,
            poisson_ratio: 0.3,
            volume_stiffness: 1.0e4,
            gravity: Vec3::new(0.0, -9.81, 0.0),
            ground: None,
            damping: 2.0,
            plasticity: None,
        }
    }
}

impl PhyxelParams {
    /// The Lamé constants (λ, μ) in Pa from E and ν.
    pub fn lame(&self) -> (f32, f32) {
        let (e, nu) = (self.young_modulus, self.poisson_ratio);
        (
            e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu)),
            e / (2.0 * (1.0 + nu)),
        )
    }

    /// Hooke's law for an isotropic material, σ = λ tr(ε) I + 2μ ε (Pa).
    pub fn stress(&self, strain: &Mat3) -> Mat3 {
        let (lambda, mu) = self.lame();
        let trace = strain.x_axis.x + strain.y_axis.y + strain.z_axis.z;
        Mat3::from_diagonal(Vec3::splat(lambda * trace)) + *strain * (2.0 * mu)
    }

    fn validate(&self) -> Result<()> {
        positive("young_modulus", self.young_modulus as f64)?;
        non_negative("poisson_ratio", self.poisson_ratio as f64)?;
        if self.poisson_ratio >= 0.5 {
            return Err(SimError::InvalidParameter {
                name: "poisson_ratio",
                value: self.poisson_ratio as f64,
                reason: "must lie in [0, 0.5) (0.5 is incompressible: λ is infinite)",
            });
        }
        non_negative("volume_stiffness", self.volume_stiffness as f64)?;
        non_negative("damping", self.damping as f64)?;
        if !self.gravity.is_finite() {
            return Err(SimError::InvalidParameter {
                name: "gravity",
                value: f64::NAN,
                reason: "must be finite",
            });
        }
        if let Some(g) = self.ground {
            crate::error::finite("ground", g as f64)?;
        }
        if let Some(p) = self.plasticity {
            non_negative("yield_strain", p.yield_strain as f64)?;
            non_negative("creep", p.creep as f64)?;
            non_negative("max_strain", p.max_strain as f64)?;
        }
        Ok(())
    }
}

/// What one phyxel's strain is at the current positions ([`PhyxelBody::sample`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PhyxelSample {
    /// ∇u, entry (a, b) = ∂u_a/∂x_b (glam stores columns: column b is ∂u/∂x_b).
    pub displacement_gradient: Mat3,
    /// Green's strain ε = ½ (FᵀF − I), dimensionless.
    pub strain: Mat3,
    /// The plastic part of the strain (zero without plasticity).
    pub plastic_strain: Mat3,
    /// Hooke's stress of the elastic strain, σ = λ tr(ε − ε_p) I + 2μ (ε − ε_p), in Pa.
    pub stress: Mat3,
    /// det F: the local volume ratio (1 at rest).
    pub volume_ratio: f32,
    /// The phyxel's rest volume vᵢ = mᵢ / ρᵢ in m³.
    pub volume: f32,
    /// The total elastic force on the phyxel (from its own and its neighbours' strain), in N.
    pub force: Vec3,
}

/// One neighbour of a phyxel: its index and the MLS weight vector dⱼ = Aᵢ⁻¹ x⁰ᵢⱼ wᵢⱼ.
#[derive(Debug, Clone, Copy)]
struct Neighbour {
    index: usize,
    d: Vec3,
}

/// An elastic (optionally plastic) body of phyxels, [MKN⁺04].
///
/// ```
/// use cgar_sim::deformable::{PhyxelBody, PhyxelParams};
/// use glam::Vec3;
///
/// // a 4×4×4 block of 5 cm phyxels, 1000 kg/m³, resting on the ground
/// let params = PhyxelParams { ground: Some(0.0), ..PhyxelParams::default() };
/// let mut body = PhyxelBody::block([4, 4, 4], 0.05, 1000.0, Vec3::ZERO, params)?;
/// let dt = body.stable_dt();
/// for _ in 0..100 {
///     body.step(dt)?;
/// }
/// // it sags under its own weight but keeps its volume to a few per cent
/// let s = body.sample(0)?;
/// assert!((s.volume_ratio - 1.0).abs() < 0.1);
/// # Ok::<(), cgar_sim::SimError>(())
/// ```
#[derive(Debug, Clone)]
pub struct PhyxelBody {
    /// Current positions in m.
    pub positions: Vec<Vec3>,
    /// Current velocities in m/s.
    pub velocities: Vec<Vec3>,
    /// Parameters (checked by every step).
    pub params: PhyxelParams,
    rest: Vec<Vec3>,
    masses: Vec<f32>,
    volumes: Vec<f32>,
    /// Per phyxel: its neighbours and dᵢ = −Σⱼ dⱼ.
    neighbours: Vec<(Vec<Neighbour>, Vec3)>,
    plastic: Vec<Mat3>,
    /// The smallest rest distance between neighbours, for the stability bound.
    min_distance: f32,
    time: f64,
}

/// The poly6 kernel w(r, h) = 315 / (64 π h⁹) (h² − r²)³ for r < h ([MKN⁺04] §4).
pub fn kernel(r: f32, h: f32) -> f32 {
    if r >= h {
        return 0.0;
    }
    let q = h * h - r * r;
    315.0 / (64.0 * std::f32::consts::PI * h.powi(9)) * q * q * q
}

impl PhyxelBody {
    /// A body of phyxels at `rest` with `masses` (kg) and the kernel's support radius `h` (m).
    /// Fails for mismatched or non-positive masses, non-finite points, a bad `h`, or a phyxel
    /// whose neighbourhood is flat (fewer than three independent directions within h: its
    /// moment matrix is singular).
    pub fn new(rest: Vec<Vec3>, masses: Vec<f32>, h: f32, params: PhyxelParams) -> Result<Self> {
        params.validate()?;
        positive("support radius", h as f64)?;
        super::check_particles(&rest, &masses, "phyxel masses")?;
        let n = rest.len();
        // the neighbourhoods, by brute force once (the rest shape never changes)
        let mut within: Vec<Vec<(usize, f32)>> = vec![Vec::new(); n];
        let mut min_distance = f32::INFINITY;
        for i in 0..n {
            for j in 0..n {
                let r = (rest[j] - rest[i]).length();
                if j != i && r < h {
                    within[i].push((j, kernel(r, h)));
                    min_distance = min_distance.min(r);
                }
            }
        }
        let volumes: Vec<f32> = (0..n)
            .map(|i| {
                let rho = masses[i] * kernel(0.0, h)
                    + within[i].iter().map(|&(j, w)| masses[j] * w).sum::<f32>();
                masses[i] / rho
            })
            .collect();
        let mut neighbours = Vec::with_capacity(n);
        for (i, list) in within.iter().enumerate() {
            let mut a = Mat3::ZERO;
            for &(j, w) in list {
                let x = rest[j] - rest[i];
                a += outer(x, x) * w;
            }
            // scale-free test: det A against the cube of its size
            let size = a.x_axis.x + a.y_axis.y + a.z_axis.z;
            let det = a.determinant();
            if !(det.is_finite() && size > 0.0 && det > 1e-6 * size * size * size) {
                return Err(SimError::InvalidParameter {
                    name: "phyxel neighbourhood",
                    value: i as f64,
                    reason: "this phyxel's neighbours within the support radius are flat or \
                             too few (its moment matrix is singular): use a larger radius",
                });
            }
            let a_inv = a.inverse();
            let ds: Vec<Neighbour> = list
                .iter()
                .map(|&(j, w)| Neighbour {
                    index: j,
                    d: a_inv * (rest[j] - rest[i]) * w,
                })
                .collect();
            let d_self = -ds.iter().map(|nb| nb.d).sum::<Vec3>();
            neighbours.push((ds, d_self));
        }
        Ok(Self {
            velocities: vec![Vec3::ZERO; n],
            positions: rest.clone(),
            params,
            rest,
            masses,
            volumes,
            neighbours,
            plastic: vec![Mat3::ZERO; n],
            min_distance,
            time: 0.0,
        })
    }

    /// A box of `counts` phyxels per axis, `spacing` m apart, of `density` kg/m³ (each phyxel
    /// weighs density · spacing³), its lowest corner at `min_corner`; the support radius is
    /// 2 · spacing (26 neighbours inside, as the paper's "about 10–20").
    pub fn block(
        counts: [usize; 3],
        spacing: f32,
        density: f32,
        min_corner: Vec3,
        params: PhyxelParams,
    ) -> Result<Self> {
        for c in counts {
            if c < 2 {
                return Err(SimError::InvalidParameter {
                    name: "phyxels per axis",
                    value: c as f64,
                    reason: "a block needs at least 2 phyxels along each axis",
                });
            }
        }
        positive("spacing", spacing as f64)?;
        positive("density", density as f64)?;
        let rest: Vec<Vec3> = super::lattice(counts, spacing)
            .into_iter()
            .map(|p| min_corner + p)
            .collect();
        let mass = density * spacing.powi(3);
        let count = rest.len();
        Self::new(rest, vec![mass; count], 2.0 * spacing, params)
    }

    /// The rest positions x⁰ᵢ in m.
    pub fn rest_positions(&self) -> &[Vec3] {
        &self.rest
    }

    /// The masses in kg.
    pub fn masses(&self) -> &[f32] {
        &self.masses
    }

    /// Simulated time in s.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The largest explicit step (s) this body takes: 0.4 of the time a pressure wave, speed
    /// √((λ + 2μ + k_v) / ρ) with ρ the lightest phyxel's mᵢ / vᵢ, needs to cross the shortest
    /// neighbour distance (a Courant bound; measured, a stretched 4³ block at the default
    /// parameters, undamped, blows up between 2.2 and 2.4 times this step).
    pub fn stable_dt(&self) -> f32 {
        let (lambda, mu) = self.params.lame();
        let modulus = lambda + 2.0 * mu + self.params.volume_stiffness;
        let rho = self
            .masses
            .iter()
            .zip(&self.volumes)
            .map(|(m, v)| m / v)
            .fold(f32::INFINITY, f32::min);
        0.4 * self.min_distance / (modulus / rho).sqrt()
    }

    /// F = I + ∇u of phyxel `i` and ∇u itself.
    fn gradient(&self, i: usize) -> (Mat3, Mat3) {
        let u_i = self.positions[i] - self.rest[i];
        let mut grad = Mat3::ZERO;
        for nb in &self.neighbours[i].0 {
            let u_j = self.positions[nb.index] - self.rest[nb.index];
            grad += outer(u_j - u_i, nb.d);
        }
        (Mat3::IDENTITY + grad, grad)
    }

    /// Strain, elastic stress and ∂Uᵢ/∂F / vᵢ of phyxel `i`.
    fn stress_state(&self, i: usize) -> (Mat3, Mat3, Mat3, f32) {
        let (f, _) = self.gradient(i);
        let strain = (f.transpose() * f - Mat3::IDENTITY) * 0.5;
        let stress = self.params.stress(&(strain - self.plastic[i]));
        let det = f.determinant();
        let cofactor = Mat3::from_cols(
            f.y_axis.cross(f.z_axis),
            f.z_axis.cross(f.x_axis),
            f.x_axis.cross(f.y_axis),
        );
        let piola = f * stress + cofactor * (self.params.volume_stiffness * (det - 1.0));
        (strain, stress, piola, det)
    }

    /// The elastic force on every phyxel, in N.
    pub fn forces(&self) -> Vec<Vec3> {
        let mut forces = vec![Vec3::ZERO; self.positions.len()];
        for i in 0..self.positions.len() {
            let (_, _, piola, _) = self.stress_state(i);
            let p = piola * self.volumes[i];
            let (list, d_self) = &self.neighbours[i];
            forces[i] -= p * *d_self;
            for nb in list {
                forces[nb.index] -= p * nb.d;
            }
        }
        forces
    }

    /// The elastic energy Σᵢ vᵢ (½ ε : σ + ½ k_v (det F − 1)²) in J, whose negative gradient
    /// the forces are.
    pub fn energy(&self) -> f64 {
        (0..self.positions.len())
            .map(|i| {
                let (strain, stress, _, det) = self.stress_state(i);
                let elastic = strain - self.plastic[i];
                let contraction = elastic.x_axis.dot(stress.x_axis)
                    + elastic.y_axis.dot(stress.y_axis)
                    + elastic.z_axis.dot(stress.z_axis);
                let volume = self.params.volume_stiffness * (det - 1.0).powi(2);
                self.volumes[i] as f64 * 0.5 * (contraction as f64 + volume as f64)
            })
            .sum()
    }

    /// Phyxel `i`'s displacement gradient, strain, stress, volume ratio and force.
    pub fn sample(&self, i: usize) -> Result<PhyxelSample> {
        if i >= self.positions.len() {
            return Err(SimError::InvalidParameter {
                name: "phyxel index",
                value: i as f64,
                reason: "there is no phyxel with this index",
            });
        }
        let (_, grad) = self.gradient(i);
        let (strain, stress, _, det) = self.stress_state(i);
        Ok(PhyxelSample {
            displacement_gradient: grad,
            strain,
            plastic_strain: self.plastic[i],
            stress,
            volume_ratio: det,
            volume: self.volumes[i],
            force: self.force_on(i),
        })
    }

    /// det F of every phyxel (1 at rest), without the forces.
    pub fn volume_ratios(&self) -> Vec<f32> {
        (0..self.positions.len())
            .map(|i| self.gradient(i).0.determinant())
            .collect()
    }

    /// The elastic force on phyxel `i` alone: its own strain's share and each neighbour's
    /// (neighbourhoods are symmetric, so i's neighbours are the phyxels that see i).
    fn force_on(&self, i: usize) -> Vec3 {
        let share = |k: usize, d: Vec3| -(self.stress_state(k).2 * self.volumes[k]) * d;
        let (list, d_self) = &self.neighbours[i];
        let mut f = share(i, *d_self);
        for nb in list {
            if let Some(back) = self.neighbours[nb.index].0.iter().find(|b| b.index == i) {
                f += share(nb.index, back.d);
            }
        }
        f
    }

    /// One explicit step of `dt` s (at most [`stable_dt`](Self::stable_dt)). On failure the
    /// state is unchanged.
    pub fn step(&mut self, dt: f32) -> Result<()> {
        crate::integrator::check_dt(dt as f64)?;
        self.params.validate()?;
        let limit = self.stable_dt();
        if dt > limit * (1.0 + 1e-6) {
            return Err(SimError::InvalidParameter {
                name: "dt",
                value: dt as f64,
                reason: "longer than the explicit stability bound PhyxelBody::stable_dt \
                         (take several shorter steps)",
            });
        }
        let forces = self.forces();
        let damping = (1.0 - self.params.damping * dt).max(0.0);
        let mut positions = self.positions.clone();
        let mut velocities = self.velocities.clone();
        for i in 0..positions.len() {
            let v =
                (velocities[i] + (forces[i] / self.masses[i] + self.params.gravity) * dt) * damping;
            velocities[i] = v;
            positions[i] += v * dt;
        }
        if let Some(ground) = self.params.ground {
            super::collide_with_ground(&mut positions, &mut velocities, ground);
        }
        if !positions.iter().chain(&velocities).all(|p| p.is_finite()) {
            return Err(SimError::Unstable {
                time: self.time,
                reason: "a phyxel became NaN or infinite".into(),
            });
        }
        (self.positions, self.velocities) = (positions, velocities);
        if let Some(p) = self.params.plasticity {
            self.flow(p, dt);
        }
        self.time += dt as f64;
        Ok(())
    }

    /// [MKN⁺04] §5: ε_p += Δt c_creep (ε − ε_p) where ‖ε − ε_p‖ > c_yield, ‖ε_p‖ ≤ c_max.
    fn flow(&mut self, p: Plasticity, dt: f32) {
        let norm = |m: &Mat3| m.to_cols_array().iter().map(|x| x * x).sum::<f32>().sqrt();
        for i in 0..self.positions.len() {
            let (strain, ..) = self.stress_state(i);
            let elastic = strain - self.plastic[i];
            if norm(&elastic) > p.yield_strain {
                let mut plastic = self.plastic[i] + elastic * (dt * p.creep);
                let size = norm(&plastic);
                if size > p.max_strain {
                    plastic *= p.max_strain / size;
                }
                self.plastic[i] = plastic;
            }
        }
    }
}

#[cfg(test)]
#[path = "phyxel_tests.rs"]
mod tests;
