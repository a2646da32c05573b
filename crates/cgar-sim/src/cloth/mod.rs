//! Cloth as a grid of mass points joined by springs (Skript 8.1.4, after Terzopoulos et al.
//! 1987 and Baraff & Witkin 1998).
//!
//! Three spring families connect each particle to its grid neighbours: *structural* (the four
//! direct neighbours), *shear* (the diagonals) and *bend* (skipping one). Each spring between
//! particles i and j pulls with Hooke's force F = k (l − l₀) (pⱼ − pᵢ)/‖pⱼ − pᵢ‖ on i and the
//! opposite force on j; optional damping k_d ((vⱼ − vᵢ)·d̂) d̂ acts along the spring.
//!
//! ```
//! use cgar_sim::cloth::{Cloth, ClothParams, ClothIntegrator};
//! let mut cloth = Cloth::<f32>::grid(16, 16).spacing(0.05).pin_top_corners().build()?;
//! cloth.params.integrator = ClothIntegrator::Implicit;
//! for _ in 0..100 {
//!     cloth.step(1.0 / 60.0)?; // implicit Euler takes frame-sized steps
//! }
//! assert!(cloth.position(8, 15)[1] < 0.0); // the free edge fell
//! # Ok::<(), cgar_sim::SimError>(())
//! ```
//!
//! **Layout.** Particle (i, j) — column i along x, row j — has index j·nx + i. Positions and
//! velocities are stored per component ([`Cloth::positions`] gives x, y, z slices) so the
//! kernels vectorise; [`Cloth::interleaved_positions`] writes xyz triples for a vertex buffer.
//!
//! **Integrators.** Explicit Euler (the lecture's order), symplectic Euler, and implicit
//! (backward) Euler solved by conjugate gradients as in Baraff & Witkin 1998, stable at steps
//! far beyond the explicit limit. A step that produces NaN or a speed above
//! [`ClothParams::max_speed`] is undone and reported as [`SimError::Unstable`].

mod constraints;
mod forces;
mod implicit;
mod spring;
mod work;

pub use spring::SpringReading;

use cgar_math::Real;

use crate::error::{Result, SimError, non_negative, positive};

/// The spring families of Skript 8.1.4.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum SpringFamily {
    /// To the four direct neighbours.
    Structural,
    /// Along the diagonals.
    Shear,
    /// Skipping one neighbour.
    Bend,
}

/// The six grid offsets (row, column) that carry springs, each undirected spring once.
pub(crate) const OFFSETS: [(usize, isize, SpringFamily); 6] = [
    (0, 1, SpringFamily::Structural),
    (1, 0, SpringFamily::Structural),
    (1, 1, SpringFamily::Shear),
    (1, -1, SpringFamily::Shear),
    (0, 2, SpringFamily::Bend),
    (2, 0, SpringFamily::Bend),
];

/// Which scheme advances the cloth.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum ClothIntegrator {
    /// The lecture's explicit Euler: positions with the old velocities.
    ExplicitEuler,
    /// Symplectic Euler: velocities first. The default.
    #[default]
    SymplecticEuler,
    /// Backward Euler, (M − h ∂f/∂v − h² ∂f/∂x) Δv = h (f₀ + h ∂f/∂x v₀), by preconditioned
    /// conjugate gradients (Baraff & Witkin 1998).
    Implicit,
}

/// A sphere obstacle.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct Sphere<S> {
    /// Centre in m.
    pub center: [S; 3],
    /// Radius in m.
    pub radius: S,
}

/// Cloth parameters; all may change between steps (the app's sliders).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct ClothParams<S> {
    /// Structural stiffness k in N/m. Default 1000.
    pub k_structural: S,
    /// Shear stiffness k in N/m. Default 1000.
    pub k_shear: S,
    /// Bend stiffness k in N/m. Default 1000.
    pub k_bend: S,
    /// Damping k_d along each spring in N·s/m. Default 10.
    pub spring_damping: S,
    /// Global drag c in N·s/m (force −c·v on every particle). Default 0.
    pub drag: S,
    /// Gravitational acceleration in m/s². Default (0, −9.81, 0).
    pub gravity: [S; 3],
    /// Wind force on every particle in N. Default zero.
    pub wind: [S; 3],
    /// Integration scheme. Default symplectic Euler.
    pub integrator: ClothIntegrator,
    /// Optional sphere the cloth cannot enter. Default none.
    pub sphere: Option<Sphere<S>>,
    /// Optional ground plane y = ground the cloth cannot pass. Default none.
    pub ground: Option<S>,
    /// Provot strain limiting: structural springs longer than (1 + limit)·l₀ are shortened
    /// after each step. Default none.
    pub strain_limit: Option<S>,
    /// Any particle faster than this (m/s) means the simulation blew up. Default 1000.
    pub max_speed: S,
    /// Relative residual at which conjugate gradients stop (implicit only). Default 1e-5.
    pub cg_tolerance: S,
    /// Most conjugate-gradient iterations per implicit step. Default 200.
    pub cg_max_iterations: usize,
}

impl<S: Real> Default for ClothParams<S> {
    fn default() -> Self {
        let f = S::from_f64;
        Self {
            k_structural: f(1000.0),
            k_shear: f(1000.0),
            k_bend: f(1000.0),
            spring_damping: f(10.0),
            drag: S::ZERO,
            gravity: [S::ZERO, f(-9.81), S::ZERO],
            wind: [S::ZERO; 3],
            integrator: ClothIntegrator::SymplecticEuler,
            sphere: None,
            ground: None,
            strain_limit: None,
            max_speed: f(1000.0),
            cg_tolerance: f(1e-5),
            cg_max_iterations: 200,
        }
    }
}

impl<S: Real> ClothParams<S> {
    fn validate(&self) -> Result<()> {
        let v = |x: S| x.to_f64();
        non_negative("k_structural", v(self.k_structural))?;
        non_negative("k_shear", v(self.k_shear))?;
        non_negative("k_bend", v(self.k_bend))?;
        non_negative("spring_damping", v(self.spring_damping))?;
        non_negative("drag", v(self.drag))?;
        positive("max_speed", v(self.max_speed))?;
        positive("cg_tolerance", v(self.cg_tolerance))?;
        for (name, arr) in [("gravity", self.gravity), ("wind", self.wind)] {
            if arr.iter().any(|x| !x.is_finite()) {
                return Err(SimError::InvalidParameter {
                    name,
                    value: f64::NAN,
                    reason: "must be finite",
                });
            }
        }
        if let Some(s) = self.sphere {
            positive("sphere radius", v(s.radius))?;
        }
        if let Some(g) = self.ground {
            crate::error::finite("ground", v(g))?;
        }
        if let Some(l) = self.strain_limit {
            positive("strain_limit", v(l))?;
        }
        Ok(())
    }

    pub(crate) fn stiffness(&self, family: SpringFamily) -> S {
        match family {
            SpringFamily::Structural => self.k_structural,
            SpringFamily::Shear => self.k_shear,
            SpringFamily::Bend => self.k_bend,
        }
    }
}

/// How the grid lies in space.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum GridPlane {
    /// Flat in the x–z plane at y = 0 (rows along +z): it swings down from its pins.
    #[default]
    Horizontal,
    /// Hanging in the x–y plane at z = 0 (rows along −y).
    Vertical,
}

/// Builder for a rectangular cloth: `Cloth::grid(nx, ny).spacing(0.1).pin_top_corners().build()`.
#[derive(Debug, Clone)]
pub struct ClothBuilder<S> {
    nx: usize,
    ny: usize,
    spacing: S,
    mass: S,
    plane: GridPlane,
    origin: [S; 3],
    pins: Vec<(usize, usize)>,
    params: ClothParams<S>,
}

impl<S: Real> ClothBuilder<S> {
    /// Distance between neighbours in m. Default 0.1.
    pub fn spacing(mut self, spacing: S) -> Self {
        self.spacing = spacing;
        self
    }

    /// Mass of each particle in kg. Default 0.1.
    pub fn particle_mass(mut self, mass: S) -> Self {
        self.mass = mass;
        self
    }

    /// The plane the grid starts in. Default [`GridPlane::Horizontal`].
    pub fn plane(mut self, plane: GridPlane) -> Self {
        self.plane = plane;
        self
    }

    /// Position of particle (0, 0) in m. Default the origin.
    pub fn origin(mut self, origin: [S; 3]) -> Self {
        self.origin = origin;
        self
    }

    /// Pins particle (column i, row j).
    pub fn pin(mut self, i: usize, j: usize) -> Self {
        self.pins.push((i, j));
        self
    }

    /// Pins the two corners of row 0.
    pub fn pin_top_corners(self) -> Self {
        let last = self.nx.saturating_sub(1);
        self.pin(0, 0).pin(last, 0)
    }

    /// The three stiffnesses in N/m.
    pub fn stiffness(mut self, structural: S, shear: S, bend: S) -> Self {
        self.params.k_structural = structural;
        self.params.k_shear = shear;
        self.params.k_bend = bend;
        self
    }

    /// All parameters.
    pub fn params(mut self, params: ClothParams<S>) -> Self {
        self.params = params;
        self
    }

    /// The cloth; rest lengths are the initial distances. Fails for fewer than 2×2 particles,
    /// a non-positive spacing or mass, a pin outside the grid or invalid parameters.
    pub fn build(self) -> Result<Cloth<S>> {
        if self.nx < 2 || self.ny < 2 {
            return Err(SimError::InvalidParameter {
                name: "grid size",
                value: self.nx.min(self.ny) as f64,
                reason: "a cloth needs at least 2×2 particles",
            });
        }
        positive("spacing", self.spacing.to_f64())?;
        positive("particle mass", self.mass.to_f64())?;
        self.params.validate()?;
        let n = self.nx * self.ny;
        let mut x = [vec![S::ZERO; n], vec![S::ZERO; n], vec![S::ZERO; n]];
        for j in 0..self.ny {
            for i in 0..self.nx {
                let p = j * self.nx + i;
                let (fi, fj) = (S::from_f64(i as f64), S::from_f64(j as f64));
                let (dx, dy, dz) = match self.plane {
                    GridPlane::Horizontal => (fi * self.spacing, S::ZERO, fj * self.spacing),
                    GridPlane::Vertical => (fi * self.spacing, -(fj * self.spacing), S::ZERO),
                };
                x[0][p] = self.origin[0] + dx;
                x[1][p] = self.origin[1] + dy;
                x[2][p] = self.origin[2] + dz;
            }
        }
        let mut pinned = vec![false; n];
        for &(i, j) in &self.pins {
            if i >= self.nx || j >= self.ny {
                return Err(SimError::InvalidParameter {
                    name: "pin",
                    value: (j * self.nx + i) as f64,
                    reason: "pinned particle outside the grid",
                });
            }
            pinned[j * self.nx + i] = true;
        }
        Cloth::from_grid(self.nx, self.ny, x, vec![self.mass; n], pinned, self.params)
    }
}

/// Energies of the cloth in J.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClothEnergy {
    /// Σ ½ m v².
    pub kinetic: f64,
    /// Σ ½ k (l − l₀)².
    pub spring: f64,
    /// Σ −m g·p (relative to the origin).
    pub gravity: f64,
}

impl ClothEnergy {
    /// The sum.
    pub fn total(&self) -> f64 {
        self.kinetic + self.spring + self.gravity
    }
}

/// What one step did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ClothStepReport {
    /// Conjugate-gradient iterations (implicit steps only; 0 otherwise).
    pub cg_iterations: usize,
    /// Whether the implicit solve reached [`ClothParams::cg_tolerance`]; false when it stopped
    /// at [`ClothParams::cg_max_iterations`] and the step used the partial solution (still a
    /// descent step of the system, but not backward Euler's answer). True for explicit steps.
    pub cg_converged: bool,
    /// The solve's final relative residual |b − A Δv| / |b| (0 for explicit steps).
    pub cg_relative_residual: f64,
}

impl Default for ClothStepReport {
    fn default() -> Self {
        Self {
            cg_iterations: 0,
            cg_converged: true,
            cg_relative_residual: 0.0,
        }
    }
}

/// A cloth simulation.
#[derive(Debug, Clone)]
pub struct Cloth<S = f32> {
    nx: usize,
    ny: usize,
    x: [Vec<S>; 3],
    v: [Vec<S>; 3],
    mass: Vec<S>,
    pinned: Vec<bool>,
    /// Rest length of the spring at offset o starting at particle p: `rest[o][p]`.
    rest: [Vec<S>; 6],
    /// Parameters.
    pub params: ClothParams<S>,
    time: f64,
    work: work::Work<S>,
}

impl<S: Real> Cloth<S> {
    /// A builder for an `nx` × `ny` grid.
    pub fn grid(nx: usize, ny: usize) -> ClothBuilder<S> {
        ClothBuilder {
            nx,
            ny,
            spacing: S::from_f64(0.1),
            mass: S::from_f64(0.1),
            plane: GridPlane::Horizontal,
            origin: [S::ZERO; 3],
            pins: Vec::new(),
            params: ClothParams::default(),
        }
    }

    /// A cloth from explicit per-component positions, masses and pins; rest lengths are the
    /// initial distances.
    pub fn from_grid(
        nx: usize,
        ny: usize,
        x: [Vec<S>; 3],
        mass: Vec<S>,
        pinned: Vec<bool>,
        params: ClothParams<S>,
    ) -> Result<Self> {
        let n = nx * ny;
        for len in [x[0].len(), x[1].len(), x[2].len(), mass.len(), pinned.len()] {
            if len != n {
                return Err(SimError::DimensionMismatch {
                    what: "cloth arrays",
                    expected: n,
                    found: len,
                });
            }
        }
        if x.iter().flatten().any(|c| !c.is_finite()) {
            return Err(SimError::InvalidParameter {
                name: "positions",
                value: f64::NAN,
                reason: "must be finite",
            });
        }
        for m in &mass {
            positive("particle mass", m.to_f64())?;
        }
        params.validate()?;
        let mut rest: [Vec<S>; 6] = Default::default();
        for (o, &(dr, dc, _)) in OFFSETS.iter().enumerate() {
            rest[o] = vec![S::ZERO; n];
            for (a, b) in forces::springs_of(nx, ny, dr, dc) {
                let d = [x[0][b] - x[0][a], x[1][b] - x[1][a], x[2][b] - x[2][a]];
                let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
                if l.to_f64() <= 0.0 {
                    return Err(SimError::InvalidParameter {
                        name: "positions",
                        value: a as f64,
                        reason: "two connected particles coincide (zero rest length)",
                    });
                }
                rest[o][a] = l;
            }
        }
        let mut cloth = Self {
            nx,
            ny,
            v: [vec![S::ZERO; n], vec![S::ZERO; n], vec![S::ZERO; n]],
            x,
            mass,
            pinned,
            rest,
            params,
            time: 0.0,
            work: work::Work::new(n),
        };
        cloth.update_inverse_masses();
        Ok(cloth)
    }

    /// Columns nx.
    pub fn nx(&self) -> usize {
        self.nx
    }

    /// Rows ny.
    pub fn ny(&self) -> usize {
        self.ny
    }

    /// Number of particles.
    pub fn len(&self) -> usize {
        self.nx * self.ny
    }

    /// Always false: a cloth has at least 2×2 particles.
    pub fn is_empty(&self) -> bool {
        false
    }

    /// Number of springs.
    pub fn spring_count(&self) -> usize {
        OFFSETS
            .iter()
            .map(|&(dr, dc, _)| forces::springs_of(self.nx, self.ny, dr, dc).count())
            .sum()
    }

    /// The springs as (i, j, family), for drawing them.
    pub fn springs(&self) -> impl Iterator<Item = (usize, usize, SpringFamily)> + '_ {
        OFFSETS.iter().flat_map(move |&(dr, dc, fam)| {
            forces::springs_of(self.nx, self.ny, dr, dc).map(move |(a, b)| (a, b, fam))
        })
    }

    /// Positions as x, y and z slices.
    pub fn positions(&self) -> [&[S]; 3] {
        [&self.x[0], &self.x[1], &self.x[2]]
    }

    /// Velocities as x, y and z slices.
    pub fn velocities(&self) -> [&[S]; 3] {
        [&self.v[0], &self.v[1], &self.v[2]]
    }

    /// The position of particle (column i, row j).
    pub fn position(&self, i: usize, j: usize) -> [S; 3] {
        let p = j * self.nx + i;
        [self.x[0][p], self.x[1][p], self.x[2][p]]
    }

    /// Writes xyz triples (for a vertex buffer); `out` is resized to the particle count.
    pub fn interleaved_positions(&self, out: &mut Vec<[S; 3]>) {
        out.clear();
        out.extend((0..self.len()).map(|p| [self.x[0][p], self.x[1][p], self.x[2][p]]));
    }

    /// The grid's triangles for a renderer: two per cell, (a, c, b) and (a, d, c) with
    /// a = (i, j), b = (i + 1, j), c = (i + 1, j + 1), d = (i, j + 1), indices into
    /// [`Self::interleaved_positions`]. One winding only: a second, reversed copy would
    /// z-fight with the first (draw both sides with back-face culling off instead).
    pub fn triangle_indices(&self) -> Vec<u32> {
        let (nx, ny) = (self.nx(), self.ny());
        let mut out = Vec::with_capacity(6 * nx.saturating_sub(1) * ny.saturating_sub(1));
        for j in 0..ny.saturating_sub(1) {
            for i in 0..nx.saturating_sub(1) {
                let (a, b, c, d) = (
                    (j * nx + i) as u32,
                    (j * nx + i + 1) as u32,
                    ((j + 1) * nx + i + 1) as u32,
                    ((j + 1) * nx + i) as u32,
                );
                out.extend([a, c, b, a, d, c]);
            }
        }
        out
    }

    /// Texture coordinates of the particles, (i / nx, j / ny) in the order of
    /// [`Self::interleaved_positions`].
    pub fn texture_coordinates(&self) -> Vec<[f32; 2]> {
        let (nx, ny) = (self.nx(), self.ny());
        (0..nx * ny)
            .map(|k| [(k % nx) as f32 / nx as f32, (k / nx) as f32 / ny as f32])
            .collect()
    }

    /// Whether particle p is pinned.
    pub fn is_pinned(&self, p: usize) -> bool {
        self.pinned.get(p).copied().unwrap_or(false)
    }

    /// Pins or frees particle p (a pinned particle keeps its position and has zero velocity).
    pub fn set_pinned(&mut self, p: usize, pinned: bool) -> Result<()> {
        self.check_index(p)?;
        self.pinned[p] = pinned;
        if pinned {
            for c in 0..3 {
                self.v[c][p] = S::ZERO;
            }
        }
        self.work.inv_m[p] = if pinned {
            S::ZERO
        } else {
            S::ONE / self.mass[p]
        };
        self.work.free[p] = if pinned { S::ZERO } else { S::ONE };
        Ok(())
    }

    /// Moves particle p (for dragging it with the mouse).
    pub fn set_position(&mut self, p: usize, position: [S; 3]) -> Result<()> {
        self.check_index(p)?;
        if position.iter().any(|c| !c.is_finite()) {
            return Err(SimError::InvalidParameter {
                name: "position",
                value: f64::NAN,
                reason: "must be finite",
            });
        }
        for (c, value) in position.into_iter().enumerate() {
            self.x[c][p] = value;
        }
        Ok(())
    }

    fn check_index(&self, p: usize) -> Result<()> {
        if p < self.len() {
            Ok(())
        } else {
            Err(SimError::InvalidParameter {
                name: "particle index",
                value: p as f64,
                reason: "outside the cloth",
            })
        }
    }

    /// Simulated time in s.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Kinetic, spring and gravitational energy.
    pub fn energy(&self) -> ClothEnergy {
        let mut e = ClothEnergy {
            kinetic: 0.0,
            spring: 0.0,
            gravity: 0.0,
        };
        for p in 0..self.len() {
            let m = self.mass[p].to_f64();
            let v2: f64 = (0..3).map(|c| self.v[c][p].to_f64().powi(2)).sum();
            e.kinetic += 0.5 * m * v2;
            let gp: f64 = (0..3)
                .map(|c| self.params.gravity[c].to_f64() * self.x[c][p].to_f64())
                .sum();
            e.gravity -= m * gp;
        }
        for (o, &(dr, dc, fam)) in OFFSETS.iter().enumerate() {
            let k = self.params.stiffness(fam).to_f64();
            for (a, b) in forces::springs_of(self.nx, self.ny, dr, dc) {
                let l: f64 = (0..3)
                    .map(|c| (self.x[c][b] - self.x[c][a]).to_f64().powi(2))
                    .sum::<f64>()
                    .sqrt();
                e.spring += 0.5 * k * (l - self.rest[o][a].to_f64()).powi(2);
            }
        }
        e
    }

    /// Advances the cloth by `dt` seconds. On failure (invalid dt or parameters, or a
    /// blow-up) the state is left as it was before the step.
    pub fn step(&mut self, dt: S) -> Result<ClothStepReport> {
        crate::integrator::check_dt(dt.to_f64())?;
        self.params.validate()?;
        let mut report = ClothStepReport::default();
        // The integrators write the new state into the work buffers; swapping makes it
        // current and keeps the old one there, so a failed check can swap it back.
        match self.params.integrator {
            ClothIntegrator::ExplicitEuler => self.explicit_step(dt, false),
            ClothIntegrator::SymplecticEuler => self.explicit_step(dt, true),
            ClothIntegrator::Implicit => {
                let cg = self.implicit_step(dt)?;
                report.cg_iterations = cg.iterations;
                report.cg_converged = cg.converged;
                report.cg_relative_residual = cg.relative_residual;
            }
        }
        self.swap_state();
        self.apply_constraints(dt);
        if let Err(e) = self.check_state() {
            self.swap_state();
            return Err(e);
        }
        self.time += dt.to_f64();
        Ok(report)
    }

    fn swap_state(&mut self) {
        std::mem::swap(&mut self.x, &mut self.work.x_next);
        std::mem::swap(&mut self.v, &mut self.work.v_next);
    }

    fn check_state(&self) -> Result<()> {
        let n = self.len();
        // Eight independent accumulators: a single running sum or max would be a serial
        // dependency chain the compiler may not reorder (no fast-math), so it would not
        // vectorise.
        const L: usize = 8;
        let mut poison_l = [S::ZERO; L];
        let mut max_l = [S::ZERO; L];
        let [x0, x1, x2] = &self.x;
        let [v0, v1, v2] = &self.v;
        let (x0, x1, x2, v0, v1, v2) = (&x0[..n], &x1[..n], &x2[..n], &v0[..n], &v1[..n], &v2[..n]);
        let z = S::ZERO;
        let mut p = 0;
        while p + L <= n {
            for l in 0..L {
                let q = p + l;
                let s = v0[q] * v0[q] + v1[q] * v1[q] + v2[q] * v2[q];
                max_l[l] = if s > max_l[l] { s } else { max_l[l] };
                // x·0 is NaN exactly when x is not finite (each on its own: a sum of finite
                // values may overflow)
                poison_l[l] = poison_l[l] + (x0[q] * z + x1[q] * z) + (x2[q] * z + s * z);
            }
            p += L;
        }
        for q in p..n {
            let s = v0[q] * v0[q] + v1[q] * v1[q] + v2[q] * v2[q];
            max_l[0] = if s > max_l[0] { s } else { max_l[0] };
            poison_l[0] = poison_l[0] + (x0[q] * z + x1[q] * z) + (x2[q] * z + s * z);
        }
        let poison = poison_l.iter().fold(S::ZERO, |a, b| a + *b);
        let max_v2 = max_l.iter().fold(S::ZERO, |a, b| a.max(*b));
        if poison != S::ZERO {
            return Err(SimError::Unstable {
                time: self.time,
                reason: "a particle position or velocity became NaN or infinite".into(),
            });
        }
        let limit = self.params.max_speed;
        if max_v2 > limit * limit {
            return Err(SimError::Unstable {
                time: self.time,
                reason: format!(
                    "a particle moves at {:.3e} m/s, above max_speed = {:.3e} m/s",
                    max_v2.to_f64().sqrt(),
                    limit.to_f64()
                ),
            });
        }
        Ok(())
    }

    /// Fills `work.inv_m` (1/m, 0 for pinned particles) and `work.free` (1 or 0). Masses are
    /// fixed at construction and pins change only through [`Self::set_pinned`], which keeps
    /// both up to date, so this runs once, not every step.
    pub(crate) fn update_inverse_masses(&mut self) {
        let n = self.mass.len();
        let w = &mut self.work;
        w.inv_m.resize(n, S::ZERO);
        w.free.resize(n, S::ZERO);
        for (((i, f), m), pin) in w
            .inv_m
            .iter_mut()
            .zip(&mut w.free)
            .zip(&self.mass)
            .zip(&self.pinned)
        {
            (*i, *f) = if *pin {
                (S::ZERO, S::ZERO)
            } else {
                (S::ONE / *m, S::ONE)
            };
        }
    }
}

#[cfg(test)]
mod tests;
