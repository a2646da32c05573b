//! Inverse kinematics (Skript 6.3, 6.3.1), in `f64`.
//!
//! A chain of links, each with a joint of one to three rotation axes at its start and a fixed
//! translation to the next joint; f(δ) is the end point for joint angles δ. Solvers:
//!
//! - [`gradient_descent`] — the lecture's method: ε(δ) = |f(δ) − a|², the gradient by forward
//!   differences with step h, δ ← δ − s ∇ε, stopping when the target is reached, when ε stops
//!   changing, or after a maximum of iterations. Beyond the lecture: the n probes come from
//!   one forward pass (the tail turned about each joint axis);
//!   [`GradientDescentParams::stable_step`] gives a constant s that is stable in every
//!   configuration of the chain (the lecture asks for s as large as possible without
//!   instability); [`StepRule::BarzilaiBorwein`] adapts s to the curvature (about 10
//!   iterations instead of 25 at the stable s and about 240 at s = 0.1 on the peers' 2-link
//!   chain);
//! - [`ccd`] — cyclic coordinate descent (Wang & Chen 1991), each turn capped per sweep
//!   ([`CcdParams::max_turn`], beyond the paper: full turns fold a straight chain into local
//!   minima);
//! - [`damped_least_squares`] — Δδ = Jᵀ (J Jᵀ + λ² I)⁻¹ (a − f) with the analytic Jacobian
//!   Jₖ = aₖ × (f − pₖ) (Buss 2004), λ adapted Levenberg–Marquardt style;
//! - [`fabrik`] — forward and backward reaching on joint positions (Aristidou & Lasenby 2011),
//!   for chains of ball joints.
//!
//! CCD and FABRIK are fixed-point iterations that crawl near the target. Beyond their papers,
//! [`Acceleration::Anderson`] (the default of [`CcdParams`] and [`FabrikParams`]) mixes their
//! sweeps and cuts the iterations 3–9× on the peers' chains, with answers that are still a
//! sweep's output.
//!
//! One shape for all four: `solver(chain, target, start, &XParams) -> Result<IkSolution>`,
//! every parameter struct with its stopping rule in `stop` ([`IkStop`]), and [`Solver`] +
//! [`solve`] as the front door that picks the method at run time.
//!
//! Joint limits clamp every angle. An unreachable target gives the closest reach found and its
//! residual distance; every solver stops after its iteration limit.
//!
//! ```
//! use cgar_sim::anim::ik::{
//!     CcdParams, Chain, ChainAxes, DampedLeastSquaresParams, FabrikParams,
//!     GradientDescentParams, StepRule, ccd, damped_least_squares, fabrik, gradient_descent,
//! };
//! use glam::DVec3;
//!
//! // the peers' 6-link chain: links of 1/6 m, hinge axes z, y, x in turn
//! let chain = Chain::uniform(6, ChainAxes::Spatial)?;
//! let target = chain.forward(&[0.3, -0.2, 0.5, 0.1, -0.4, 0.2])?.end();
//! let start = [0.0; 6];
//! let dls = DampedLeastSquaresParams::default(); // stops within 1e-6 m
//! assert!(damped_least_squares(&chain, target, &start, &dls)?.reached);
//! assert!(ccd(&chain, target, &start, &CcdParams::default())?.reached);
//! assert!(fabrik(&chain, target, &start, &FabrikParams::default())?.reached);
//! let bb = GradientDescentParams { step_rule: StepRule::BarzilaiBorwein, ..Default::default() };
//! let r = gradient_descent(&chain, target, &start, &bb)?;
//! assert!(r.reached && (r.end - target).length() <= 1e-6);
//! // out of reach: the closest reach, not an endless loop
//! let far = damped_least_squares(&chain, DVec3::new(3.0, 0.0, 0.0), &start, &dls)?;
//! assert!(!far.reached && (far.residual - 2.0).abs() < 1e-6);
//! # Ok::<(), cgar_sim::error::SimError>(())
//! ```

use glam::{DQuat, DVec3};

use crate::error::{Result, SimError};
use flat::Flat;

mod ccd;
mod dls;
mod fabrik;
mod flat;
mod gradient;
mod solver;
#[cfg(test)]
mod tests;

pub use ccd::{CcdParams, ccd};
pub use dls::{DampedLeastSquaresParams, damped_least_squares};
pub use fabrik::{FabrikParams, fabrik};
pub use gradient::{GradientDescentParams, StepRule, difference_quotient, gradient_descent};
pub use solver::{Solver, solve};

/// One link of a chain.
#[derive(Debug, Clone, PartialEq)]
pub struct Link {
    /// Joint axes at the link's start, in the link's frame, applied in order (1–3).
    pub axes: Vec<DVec3>,
    /// Angle limits (min, max) in rad, one per axis.
    pub limits: Vec<(f64, f64)>,
    /// Translation from this joint to the next, in the link's frame.
    pub offset: DVec3,
}

/// A serial chain anchored at `base`.
#[derive(Debug, Clone, PartialEq)]
pub struct Chain {
    /// World position of the first joint.
    pub base: DVec3,
    /// The links from the base outwards.
    pub links: Vec<Link>,
}

/// The hinge axes of a [`Chain::uniform`] chain.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ChainAxes {
    /// Every axis z: the chain moves in the xy plane.
    Planar,
    /// Axes z, y, x in turn: the chain reaches into 3D.
    Spatial,
}

/// Forward kinematics of a chain for some angles.
#[derive(Debug, Clone, PartialEq)]
pub struct ChainState {
    /// World position of every joint (link starts) and, last, of the end effector.
    pub joints: Vec<DVec3>,
    /// For every degree of freedom: (joint position, world axis).
    pub axes: Vec<(DVec3, DVec3)>,
    /// World orientation of every link after its joint rotation.
    pub orientations: Vec<DQuat>,
}

impl ChainState {
    /// The end effector f(δ).
    pub fn end(&self) -> DVec3 {
        self.joints.last().copied().unwrap_or(DVec3::ZERO)
    }
}

impl Chain {
    /// A chain of 1-DOF links along local +x: `(length, axis)` per link, no limits.
    pub fn new(links: &[(f64, DVec3)]) -> Result<Self> {
        let mut out = Vec::with_capacity(links.len());
        for &(len, axis) in links {
            crate::error::positive("link length", len)?;
            out.push(Link {
                axes: vec![cgar_math::vector::normalize(axis)?],
                limits: vec![(f64::NEG_INFINITY, f64::INFINITY)],
                offset: DVec3::new(len, 0.0, 0.0),
            });
        }
        Ok(Self {
            base: DVec3::ZERO,
            links: out,
        })
    }

    /// `n` links of length 1/n m along local +x (reach 1 m), with hinge axes as `axes` says,
    /// no limits: the chains the peers (ikpy) were timed on.
    pub fn uniform(n: usize, axes: ChainAxes) -> Result<Self> {
        let spatial = [DVec3::Z, DVec3::Y, DVec3::X];
        let links: Vec<(f64, DVec3)> = (0..n)
            .map(|i| {
                let axis = match axes {
                    ChainAxes::Planar => DVec3::Z,
                    ChainAxes::Spatial => spatial[i % 3],
                };
                (1.0 / n as f64, axis)
            })
            .collect();
        Self::new(&links)
    }

    /// Degrees of freedom.
    pub fn dof(&self) -> usize {
        self.links.iter().map(|l| l.axes.len()).sum()
    }

    /// Σ link lengths: the chain's reach.
    pub fn reach(&self) -> f64 {
        self.links.iter().map(|l| l.offset.length()).sum()
    }

    fn check(&self, angles: &[f64]) -> Result<()> {
        crate::error::joint_angles(
            angles.len(),
            self.dof(),
            angles.iter().all(|a| a.is_finite()),
        )?;
        for l in &self.links {
            if l.axes.is_empty() || l.axes.len() > 3 || l.limits.len() != l.axes.len() {
                return Err(SimError::InvalidParameter {
                    name: "link",
                    value: l.axes.len() as f64,
                    reason: "a link needs 1–3 axes and one limit pair per axis",
                });
            }
            // the solvers turn about these axes as given: a non-unit axis would scale the
            // turns, a NaN would spread through every answer
            let unit = |a: &DVec3| (a.length() - 1.0).abs() < 1e-9; // false for NaN
            if let Some(a) = l.axes.iter().find(|a| !unit(a)) {
                return Err(SimError::InvalidParameter {
                    name: "joint axis",
                    value: a.length(),
                    reason: "must be a unit vector",
                });
            }
            if !l.offset.is_finite() {
                return Err(SimError::InvalidParameter {
                    name: "link offset",
                    value: f64::NAN,
                    reason: "must be finite",
                });
            }
            let ordered = |&(lo, hi): &(f64, f64)| lo <= hi; // false for NaN
            if let Some(&(lo, hi)) = l.limits.iter().find(|l| !ordered(l)) {
                return Err(SimError::InvalidParameter {
                    name: "joint limits",
                    value: lo - hi,
                    reason: "need min ≤ max (and no NaN)",
                });
            }
        }
        if !self.base.is_finite() {
            return Err(SimError::InvalidParameter {
                name: "chain base",
                value: f64::NAN,
                reason: "must be finite",
            });
        }
        Ok(())
    }

    /// Forward kinematics f(δ): the lecture's product R₁ T₁ R₂ T₂ … applied to the origin.
    pub fn forward(&self, angles: &[f64]) -> Result<ChainState> {
        self.check(angles)?;
        Ok(self.forward_unchecked(angles))
    }

    fn forward_unchecked(&self, angles: &[f64]) -> ChainState {
        let mut q = DQuat::IDENTITY;
        let mut p = self.base;
        let mut joints = Vec::with_capacity(self.links.len() + 1);
        let mut axes = Vec::with_capacity(angles.len());
        let mut orientations = Vec::with_capacity(self.links.len());
        let mut k = 0;
        for l in &self.links {
            joints.push(p);
            for a in &l.axes {
                axes.push((p, q * *a));
                q *= DQuat::from_axis_angle(*a, angles[k]);
                k += 1;
            }
            orientations.push(q);
            p += q * l.offset;
        }
        joints.push(p);
        ChainState {
            joints,
            axes,
            orientations,
        }
    }
}

/// How the fixed-point solvers ([`ccd`], [`fabrik`]) iterate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Acceleration {
    /// The published iteration: one sweep (CCD) or backward + forward pass (FABRIK) after
    /// the other.
    Plain,
    /// Beyond the papers: the sweeps or passes as a fixed-point map G, mixed by Anderson
    /// acceleration (Walker & Ni 2011) of depth 1 — the next input is the affine mix of the
    /// last two outputs whose mixed residual G(x) − x is smallest — restarted whenever the
    /// error or that residual grows. Answers are still outputs of G (FABRIK's link lengths hold exactly, CCD's
    /// angles are a sweep's); near the target, where both methods crawl, it needs several
    /// times fewer iterations. The default.
    #[default]
    Anderson,
}

/// Depth-1 Anderson mixing of a fixed-point iteration x ← G(x) on a flat vector of values.
struct Anderson<T> {
    on: bool,
    /// The last input x, the previous output G and its residual G − x.
    x: Vec<T>,
    g_prev: Vec<T>,
    f_prev: Vec<T>,
    history: bool,
    /// Largest distance the mix may move one value from G(x) (∞: unbounded).
    max_move: f64,
}

impl<T> Anderson<T>
where
    T: Copy
        + std::ops::Sub<Output = T>
        + std::ops::Add<Output = T>
        + std::ops::Mul<f64, Output = T>
        + Dot,
{
    fn new(x0: &[T], acceleration: Acceleration) -> Self {
        Self {
            on: acceleration == Acceleration::Anderson,
            x: x0.to_vec(),
            g_prev: x0.to_vec(),
            f_prev: x0.to_vec(),
            history: false,
            max_move: f64::INFINITY,
        }
    }

    /// Bounds how far the mix may move one value away from the map's output.
    fn with_max_move(mut self, max_move: f64) -> Self {
        self.max_move = max_move;
        self
    }

    /// `v` holds G(x) for the last input x; replaces it by the next input (passed through
    /// `project`, e.g. joint limits) and remembers it. `restart` (the error grew) drops the
    /// history: the next step is a plain one.
    fn mix(&mut self, v: &mut [T], restart: bool, project: impl Fn(&mut [T])) {
        if self.on {
            let (mut num, mut den, mut g2, mut g2_prev) = (0.0, 0.0, 0.0, 0.0);
            if self.history {
                for i in 0..v.len() {
                    let g = v[i] - self.x[i];
                    let dg = self.g_prev[i] - g;
                    num -= g.dot(dg);
                    den += dg.dot(dg);
                    g2 += g.dot(g);
                    g2_prev += self.g_prev[i].dot(self.g_prev[i]);
                }
            }
            // restart when the error or the fixed-point residual grew: the mix went astray
            if self.history && !restart && g2 <= g2_prev {
                let mut theta = if den > 1e-300 { num / den } else { 0.0 };
                if self.max_move.is_finite() {
                    // the mix moves each value by θ (G_prev − G): keep that within max_move
                    let far = (0..v.len())
                        .map(|i| {
                            let d = self.f_prev[i] - v[i];
                            d.dot(d)
                        })
                        .fold(0.0, f64::max)
                        .sqrt()
                        * theta.abs();
                    if far > self.max_move {
                        theta *= self.max_move / far;
                    }
                }
                for i in 0..v.len() {
                    let fx = v[i];
                    self.g_prev[i] = fx - self.x[i];
                    v[i] = fx + (self.f_prev[i] - fx) * theta;
                    self.f_prev[i] = fx;
                }
            } else {
                for i in 0..v.len() {
                    self.g_prev[i] = v[i] - self.x[i];
                    self.f_prev[i] = v[i];
                }
                self.history = true;
            }
        }
        project(v);
        self.x.copy_from_slice(v);
    }
}

/// The inner product Anderson mixing needs.
trait Dot {
    fn dot(self, other: Self) -> f64;
}

impl Dot for f64 {
    fn dot(self, other: Self) -> f64 {
        self * other
    }
}

impl Dot for DVec3 {
    fn dot(self, other: Self) -> f64 {
        DVec3::dot(self, other)
    }
}

/// The stopping rule every solver's parameters carry in `stop`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct IkStop {
    /// The target counts as reached within this distance in m. Default 1e-6.
    pub tolerance: f64,
    /// Most iterations (sweeps for CCD, backward + forward passes for FABRIK). Default 1000.
    pub max_iterations: usize,
    /// Stop when the error changes by less than this between iterations (m²). Default 1e-16.
    pub stall: f64,
}

impl Default for IkStop {
    fn default() -> Self {
        Self {
            tolerance: 1e-6,
            max_iterations: 1000,
            stall: 1e-16,
        }
    }
}

/// What every solver answers.
#[derive(Debug, Clone, PartialEq)]
pub struct IkSolution {
    /// Joint angles in rad, one per degree of freedom; `None` for [`fabrik`], which moves
    /// joint positions (ball joints) rather than angles.
    pub angles: Option<Vec<f64>>,
    /// Joint positions, base first, end effector last.
    pub joints: Vec<DVec3>,
    /// The end point reached (the last of `joints`).
    pub end: DVec3,
    /// Distance from the end point to the target in m.
    pub residual: f64,
    /// Iterations used.
    pub iterations: usize,
    /// Whether the residual is within the tolerance.
    pub reached: bool,
}

impl IkSolution {
    /// The world rotation of each link of `chain` (the chain that was solved): from the
    /// angles' forward kinematics where there are angles; for [`fabrik`]'s positions, the
    /// shortest arc taking each link's rest direction (its offset) onto its solved segment.
    pub fn link_rotations(&self, chain: &Chain) -> Result<Vec<DQuat>> {
        if let Some(angles) = &self.angles {
            return Ok(chain.forward(angles)?.orientations);
        }
        if self.joints.len() != chain.links.len() + 1 {
            return Err(SimError::DimensionMismatch {
                what: "joint positions of the chain",
                expected: chain.links.len() + 1,
                found: self.joints.len(),
            });
        }
        Ok(chain
            .links
            .iter()
            .zip(self.joints.windows(2))
            .map(|(l, seg)| {
                let from = l.offset.normalize_or(DVec3::X);
                let to = (seg[1] - seg[0]).normalize_or(from);
                DQuat::from_rotation_arc(from, to)
            })
            .collect())
    }
}

fn check_target(target: DVec3) -> Result<()> {
    if target.is_finite() {
        Ok(())
    } else {
        Err(SimError::InvalidParameter {
            name: "target",
            value: f64::NAN,
            reason: "must be finite",
        })
    }
}

/// The answer of an angle solver: one forward pass for the joints, whose last is the end point
/// (bit for bit what [`Flat::end`] and the solvers' own passes compute: the same walk).
fn solution(
    flat: &Flat,
    angles: Vec<f64>,
    target: DVec3,
    iterations: usize,
    stop: &IkStop,
) -> IkSolution {
    let (joints, end) = flat.joints(&angles);
    let residual = (end - target).length();
    IkSolution {
        angles: Some(angles),
        joints,
        end,
        residual,
        iterations,
        reached: residual <= stop.tolerance,
    }
}
