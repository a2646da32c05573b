//! Inverse kinematics (Skript 6.3, 6.3.1), in `f64`.
//!
//! A chain of links, each with a joint of one to three rotation axes at its start and a fixed
//! translation to the next joint; f(δ) is the end point for joint angles δ. Solvers:
//!
//! - [`gradient_descent`] — the lecture's method: ε(δ) = |f(δ) − a|², the gradient by forward
//!   differences with step h, δ ← δ − s ∇ε, stopping when the target is reached, when ε stops
//!   changing, or after a maximum of iterations;
//! - [`ccd`] — cyclic coordinate descent (Wang & Chen 1991);
//! - [`damped_least_squares`] — Δδ = Jᵀ (J Jᵀ + λ² I)⁻¹ (a − f) with the analytic Jacobian
//!   Jₖ = aₖ × (f − pₖ) (Buss 2004), λ adapted Levenberg–Marquardt style;
//! - [`fabrik`] — forward and backward reaching on joint positions (Aristidou & Lasenby 2011),
//!   for chains of ball joints.
//!
//! Joint limits clamp every angle. An unreachable target gives the closest reach found and its
//! residual distance; every solver stops after its iteration limit.

use glam::{DQuat, DVec3};

use crate::error::{Result, SimError};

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

    /// The peers' test chains (`../shared/peers/README.md`): n links of length 1/n, all axes z
    /// (planar) or z, y, x in turn (3D).
    pub fn peers(n: usize, planar: bool) -> Result<Self> {
        let axes = [DVec3::Z, DVec3::Y, DVec3::X];
        let links: Vec<(f64, DVec3)> = (0..n)
            .map(|i| (1.0 / n as f64, if planar { DVec3::Z } else { axes[i % 3] }))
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
        if angles.len() != self.dof() {
            return Err(SimError::DimensionMismatch {
                what: "joint angles",
                expected: self.dof(),
                found: angles.len(),
            });
        }
        if angles.iter().any(|a| !a.is_finite()) {
            return Err(SimError::InvalidParameter {
                name: "joint angle",
                value: f64::NAN,
                reason: "must be finite",
            });
        }
        for l in &self.links {
            if l.axes.is_empty() || l.axes.len() > 3 || l.limits.len() != l.axes.len() {
                return Err(SimError::InvalidParameter {
                    name: "link",
                    value: l.axes.len() as f64,
                    reason: "a link needs 1–3 axes and one limit pair per axis",
                });
            }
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

    /// The (joint position, world axis) of every degree of freedom into `axes` (cleared
    /// first); returns the end point. Allocation-free once `axes` has capacity.
    fn axes_into(&self, angles: &[f64], axes: &mut Vec<(DVec3, DVec3)>) -> DVec3 {
        axes.clear();
        let mut q = DQuat::IDENTITY;
        let mut p = self.base;
        let mut k = 0;
        for l in &self.links {
            for a in &l.axes {
                axes.push((p, q * *a));
                q *= DQuat::from_axis_angle(*a, angles[k]);
                k += 1;
            }
            p += q * l.offset;
        }
        p
    }

    fn end_unchecked(&self, angles: &[f64]) -> DVec3 {
        let mut q = DQuat::IDENTITY;
        let mut p = self.base;
        let mut k = 0;
        for l in &self.links {
            for a in &l.axes {
                q *= DQuat::from_axis_angle(*a, angles[k]);
                k += 1;
            }
            p += q * l.offset;
        }
        p
    }

    fn clamp(&self, angles: &mut [f64]) {
        let mut k = 0;
        for l in &self.links {
            for &(lo, hi) in &l.limits {
                angles[k] = angles[k].clamp(lo, hi);
                k += 1;
            }
        }
    }
}

/// Stopping rules shared by the solvers.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct IkParams {
    /// The target counts as reached within this distance in m. Default 1e-6.
    pub tolerance: f64,
    /// Most iterations (sweeps for CCD and FABRIK). Default 1000.
    pub max_iterations: usize,
    /// Stop when the error changes by less than this between iterations (m²). Default 1e-16.
    pub stall: f64,
}

impl Default for IkParams {
    fn default() -> Self {
        Self {
            tolerance: 1e-6,
            max_iterations: 1000,
            stall: 1e-16,
        }
    }
}

/// What a solver found.
#[derive(Debug, Clone, PartialEq)]
pub struct IkResult {
    /// Joint angles in rad.
    pub angles: Vec<f64>,
    /// The end point reached.
    pub end: DVec3,
    /// Distance from the end point to the target in m.
    pub residual: f64,
    /// Iterations used.
    pub iterations: usize,
    /// Whether the residual is within the tolerance.
    pub reached: bool,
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

fn result(chain: &Chain, angles: Vec<f64>, target: DVec3, iterations: usize, tol: f64) -> IkResult {
    let end = chain.end_unchecked(&angles);
    let residual = (end - target).length();
    IkResult {
        angles,
        end,
        residual,
        iterations,
        reached: residual <= tol,
    }
}

/// Parameters of the lecture's gradient descent.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GradientDescentParams {
    /// Step size s. Default 0.1.
    pub step: f64,
    /// Forward-difference step h in rad. Default 1e-7.
    pub h: f64,
    /// Stopping rules (the default allows 100 000 iterations: plain gradient descent is slow).
    pub stop: IkParams,
    /// Safeguard beyond the lecture: a step that increases ε is undone and s halved for the
    /// rest of the solve (a fixed s oscillates far from the target). Default true.
    pub halve_on_increase: bool,
}

impl Default for GradientDescentParams {
    fn default() -> Self {
        Self {
            step: 0.1,
            h: 1e-7,
            stop: IkParams {
                max_iterations: 100_000,
                ..IkParams::default()
            },
            halve_on_increase: true,
        }
    }
}

/// The lecture's gradient descent (Skript 6.3.1): ∂ε/∂δₖ = (ε(δ + h eₖ) − ε(δ)) / h,
/// δ ← δ − s ∇ε, until reached, stalled or out of iterations.
pub fn gradient_descent(
    chain: &Chain,
    target: DVec3,
    start: &[f64],
    params: &GradientDescentParams,
) -> Result<IkResult> {
    chain.check(start)?;
    check_target(target)?;
    crate::error::positive("step", params.step)?;
    crate::error::positive("h", params.h)?;
    let err = |d: &[f64]| (chain.end_unchecked(d) - target).length_squared();
    let mut delta = start.to_vec();
    chain.clamp(&mut delta);
    let mut e = err(&delta);
    let mut grad = vec![0.0; delta.len()];
    let tol2 = params.stop.tolerance * params.stop.tolerance;
    let mut it = 0;
    let mut s = params.step;
    let mut trial = delta.clone();
    while it < params.stop.max_iterations && e > tol2 {
        let mut probe = delta.clone();
        for k in 0..delta.len() {
            probe[k] += params.h;
            grad[k] = (err(&probe) - e) / params.h;
            probe[k] = delta[k];
        }
        for ((t, d), g) in trial.iter_mut().zip(&delta).zip(&grad) {
            *t = d - s * g;
        }
        chain.clamp(&mut trial);
        let e_new = err(&trial);
        it += 1;
        if params.halve_on_increase && e_new > e {
            s *= 0.5;
            if s < 1e-12 {
                break;
            }
            continue;
        }
        delta.copy_from_slice(&trial);
        let stalled = (e - e_new).abs() < params.stop.stall;
        e = e_new;
        if stalled {
            break;
        }
    }
    Ok(result(chain, delta, target, it, params.stop.tolerance))
}

/// Cyclic coordinate descent: from the last joint to the first, each axis turns the end point
/// towards the target in the plane perpendicular to the axis.
pub fn ccd(chain: &Chain, target: DVec3, start: &[f64], params: &IkParams) -> Result<IkResult> {
    chain.check(start)?;
    check_target(target)?;
    let mut delta = start.to_vec();
    chain.clamp(&mut delta);
    let mut prev = f64::INFINITY;
    let mut it = 0;
    let mut axes = Vec::with_capacity(delta.len());
    while it < params.max_iterations {
        // Going from the last joint to the first, turning joint k moves nothing before it, so
        // one forward pass per sweep gives every (pₖ, aₖ); the end point is rotated along.
        let mut end = chain.axes_into(&delta, &mut axes);
        for k in (0..delta.len()).rev() {
            let (p, a) = axes[k];
            let u = end - p;
            let w = target - p;
            let (u, w) = (u - a * a.dot(u), w - a * a.dot(w));
            if u.length_squared() < 1e-24 || w.length_squared() < 1e-24 {
                continue;
            }
            let angle = a.dot(u.cross(w)).atan2(u.dot(w));
            let old = delta[k];
            delta[k] += angle;
            chain.clamp(&mut delta);
            let turned = delta[k] - old;
            end = p + DQuat::from_axis_angle(a, turned) * (end - p);
        }
        it += 1;
        let e = (end - target).length_squared();
        if e.sqrt() <= params.tolerance || (prev - e).abs() < params.stall {
            break;
        }
        prev = e;
    }
    Ok(result(chain, delta, target, it, params.tolerance))
}

/// Damped least squares with the analytic Jacobian (Buss 2004): Jₖ = aₖ × (f − pₖ),
/// Δδ = Jᵀ (J Jᵀ + λ² I)⁻¹ (a − f). λ starts at `damping` and adapts: halved after an
/// improving step, a failed step is undone and retried with 4λ (Levenberg–Marquardt).
pub fn damped_least_squares(
    chain: &Chain,
    target: DVec3,
    start: &[f64],
    damping: f64,
    params: &IkParams,
) -> Result<IkResult> {
    chain.check(start)?;
    check_target(target)?;
    crate::error::positive("damping", damping)?;
    let n = start.len();
    let mut delta = start.to_vec();
    chain.clamp(&mut delta);
    let mut lambda = damping;
    let mut trial = delta.clone();
    let mut axes = Vec::with_capacity(n);
    let mut cols = vec![DVec3::ZERO; n];
    let mut end = chain.axes_into(&delta, &mut axes);
    let mut e = (target - end).length_squared();
    let mut it = 0;
    while it < params.max_iterations && e.sqrt() > params.tolerance {
        it += 1;
        let r = target - end;
        // J Jᵀ (3×3, symmetric) from the columns aₖ × (f − pₖ)
        let mut jjt = glam::DMat3::ZERO;
        for (c, (p, a)) in cols.iter_mut().zip(&axes) {
            *c = a.cross(end - *p);
            jjt += glam::DMat3::from_cols(*c * c.x, *c * c.y, *c * c.z);
        }
        let m = jjt + glam::DMat3::from_diagonal(DVec3::splat(lambda * lambda));
        let det = m.determinant();
        if det.is_nan() || det.abs() <= 1e-300 {
            lambda *= 4.0;
            continue;
        }
        let y = m.inverse() * r;
        for k in 0..n {
            trial[k] = delta[k] + cols[k].dot(y);
        }
        chain.clamp(&mut trial);
        let end_new = chain.end_unchecked(&trial);
        let e_new = (target - end_new).length_squared();
        if e_new < e {
            let improvement = e - e_new;
            delta.copy_from_slice(&trial);
            end = chain.axes_into(&delta, &mut axes);
            e = e_new;
            lambda = (lambda * 0.5).max(1e-9);
            if improvement < params.stall {
                break;
            }
        } else {
            lambda *= 4.0;
            if lambda > 1e6 {
                break; // no step improves: a local minimum (or an unreachable target)
            }
        }
    }
    Ok(result(chain, delta, target, it, params.tolerance))
}

/// FABRIK's limit for two links, in closed form. Both half-steps move the elbow along lines
/// through the base or the target, so the elbow never leaves the plane spanned by base,
/// target and its start; alternating projections onto the two spheres |e − b| = d₀ and
/// |e − t| = d₁ converge to the point of their intersection circle in that half-plane — the
/// law-of-cosines elbow on the start's side. Writes it into `p` and returns true; false when
/// the start is collinear with base and target (no half-plane: the iteration decides) or the
/// target is out of the annulus |d₀ − d₁| … d₀ + d₁.
fn two_link_fixed_point(p: &mut [DVec3], d: &[f64], target: DVec3) -> bool {
    let (b, e0) = (p[0], p[1]);
    let bt = target - b;
    let dist = bt.length();
    if dist <= (d[0] - d[1]).abs() + 1e-12 || dist >= d[0] + d[1] || dist < 1e-12 {
        return false;
    }
    let u = bt / dist;
    let side = (e0 - b) - u * u.dot(e0 - b);
    let Some(w) = side.try_normalize() else {
        return false;
    };
    let c = ((d[0] * d[0] + dist * dist - d[1] * d[1]) / (2.0 * d[0] * dist)).clamp(-1.0, 1.0);
    let s = (1.0 - c * c).sqrt();
    p[1] = b + (u * c + w * s) * d[0];
    p[2] = target;
    true
}

/// FABRIK's answer: joint positions and the link rotations that realise them.
#[derive(Debug, Clone, PartialEq)]
pub struct FabrikResult {
    /// Joint positions, base first, end effector last.
    pub joints: Vec<DVec3>,
    /// World rotation of each link, taking its rest direction (its offset) onto the solved
    /// segment by the shortest arc.
    pub rotations: Vec<DQuat>,
    /// Distance from the end effector to the target.
    pub residual: f64,
    /// Iterations (backward + forward passes).
    pub iterations: usize,
    /// Whether the residual is within the tolerance.
    pub reached: bool,
}

/// FABRIK (Aristidou & Lasenby 2011) for a chain of ball joints, starting from the joint
/// positions of `start`. For two links the iteration's limit is computed directly (the
/// law-of-cosines elbow in the plane of the start, proven and tested equal to the iterated
/// limit), which reports 0 iterations. Joint axes and limits are not applied (ball joints); use
/// [`damped_least_squares`] or [`ccd`] for hinge chains.
pub fn fabrik(
    chain: &Chain,
    target: DVec3,
    start: &[f64],
    params: &IkParams,
) -> Result<FabrikResult> {
    chain.check(start)?;
    check_target(target)?;
    let mut p = chain.forward_unchecked(start).joints;
    let d: Vec<f64> = chain.links.iter().map(|l| l.offset.length()).collect();
    let base = chain.base;
    let n = d.len();
    let mut it = 0;
    if (target - base).length() >= chain.reach() {
        // unreachable: stretch towards the target
        for i in 0..n {
            let dir = (target - p[i]).normalize_or_zero();
            p[i + 1] = p[i] + dir * d[i];
        }
        it = 1;
    } else if n == 2 && two_link_fixed_point(&mut p, &d, target) {
        // closed form of the iteration's limit (see `two_link_fixed_point`): no iterations
    } else {
        let mut prev = f64::INFINITY;
        while it < params.max_iterations {
            let e = (p[n] - target).length();
            if e <= params.tolerance || (prev - e).abs() < params.stall {
                break;
            }
            prev = e;
            // backward: end to the target
            p[n] = target;
            for i in (0..n).rev() {
                let dir = (p[i] - p[i + 1]).normalize_or(DVec3::X);
                p[i] = p[i + 1] + dir * d[i];
            }
            // forward: base back in place
            p[0] = base;
            for i in 0..n {
                let dir = (p[i + 1] - p[i]).normalize_or(DVec3::X);
                p[i + 1] = p[i] + dir * d[i];
            }
            it += 1;
        }
    }
    let rotations = chain
        .links
        .iter()
        .enumerate()
        .map(|(i, l)| {
            let from = l.offset.normalize_or(DVec3::X);
            let to = (p[i + 1] - p[i]).normalize_or(from);
            DQuat::from_rotation_arc(from, to)
        })
        .collect();
    let residual = (p[n] - target).length();
    Ok(FabrikResult {
        joints: p,
        rotations,
        residual,
        iterations: it,
        reached: residual <= params.tolerance,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn planar_two_bone() -> Chain {
        Chain::new(&[(1.0, DVec3::Z), (0.8, DVec3::Z)]).unwrap()
    }

    /// The closed form of the planar two-bone chain: the elbow angle from the law of cosines.
    fn closed_form(x: f64, y: f64) -> (f64, f64) {
        let (l1, l2) = (1.0, 0.8);
        let c = (x * x + y * y - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
        let beta = c.clamp(-1.0, 1.0).acos();
        let alpha = y.atan2(x) - (l2 * beta.sin()).atan2(l1 + l2 * beta.cos());
        (alpha, beta)
    }

    fn wrap(a: f64) -> f64 {
        (a + core::f64::consts::PI).rem_euclid(core::f64::consts::TAU) - core::f64::consts::PI
    }

    #[test]
    fn two_bone_solvers_match_the_closed_form() {
        let chain = planar_two_bone();
        let target = DVec3::new(1.2, 0.7, 0.0);
        let (alpha, beta) = closed_form(target.x, target.y);
        let start = [0.1, 0.3]; // on the elbow-positive side, where the closed form's branch is
        let p = IkParams::default();
        let results = [
            gradient_descent(&chain, target, &start, &GradientDescentParams::default()).unwrap(),
            ccd(&chain, target, &start, &p).unwrap(),
            damped_least_squares(&chain, target, &start, 0.1, &p).unwrap(),
        ];
        for r in &results {
            assert!(r.reached, "{r:?}");
            assert!(
                (wrap(r.angles[0] - alpha)).abs() < 1e-4 && (wrap(r.angles[1] - beta)).abs() < 1e-4,
                "{r:?} vs ({alpha}, {beta})"
            );
        }
        let f = fabrik(&chain, target, &start, &p).unwrap();
        assert!(f.reached);
        // the elbow of the planar solution
        let elbow = DVec3::new(alpha.cos(), alpha.sin(), 0.0);
        let mirrored = DVec3::new(
            (alpha + 2.0 * (beta.sin() * 0.8).atan2(1.0 + 0.8 * beta.cos())).cos(),
            (alpha + 2.0 * (beta.sin() * 0.8).atan2(1.0 + 0.8 * beta.cos())).sin(),
            0.0,
        );
        assert!((f.joints[1] - elbow).length() < 1e-4 || (f.joints[1] - mirrored).length() < 1e-4);
    }

    struct Lcg(u64);
    impl Lcg {
        fn next(&mut self) -> f64 {
            self.0 = self
                .0
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        }
    }

    #[test]
    fn a_thousand_reachable_targets_on_a_six_link_chain() {
        let chain = Chain::peers(6, false).unwrap();
        let tol = 1e-4 * chain.reach();
        let p = IkParams {
            tolerance: tol * 0.1,
            max_iterations: 500,
            ..IkParams::default()
        };
        let mut rng = Lcg(42);
        let zero = vec![0.0; 6];
        for i in 0..1000 {
            let angles: Vec<f64> = (0..6).map(|_| rng.next()).collect();
            let target = chain.forward(&angles).unwrap().end();
            let d = damped_least_squares(&chain, target, &zero, 0.05, &p).unwrap();
            assert!(d.residual <= tol, "DLS target {i}: residual {}", d.residual);
            let f = fabrik(
                &chain,
                target,
                &zero,
                &IkParams {
                    max_iterations: 5000,
                    ..p
                },
            )
            .unwrap();
            assert!(
                f.residual <= tol,
                "FABRIK target {i}: residual {}",
                f.residual
            );
        }
    }

    #[test]
    fn two_link_fabrik_closed_form_is_the_iterations_limit() {
        let chain = Chain::new(&[(1.0, DVec3::Z), (0.7, DVec3::Y)]).unwrap();
        let start = [0.4, -0.6];
        let mut rng = 12345u64;
        let mut next = || {
            rng = rng
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((rng >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
        };
        let mut compared = 0;
        for _ in 0..200 {
            let target = chain.forward(&[next() * 2.0, next() * 1.5]).unwrap().end();
            let fast = fabrik(&chain, target, &start, &IkParams::default()).unwrap();
            // the plain iteration from the same start, run to a tight tolerance
            let d = [1.0, 0.7];
            let mut p = chain.forward(&start).unwrap().joints;
            for _ in 0..200_000 {
                p[2] = target;
                p[1] = p[2] + (p[1] - p[2]).normalize() * d[1];
                p[0] = chain.base;
                p[1] = p[0] + (p[1] - p[0]).normalize() * d[0];
                p[2] = p[1] + (p[2] - p[1]).normalize() * d[1];
                if (p[2] - target).length() < 1e-13 {
                    break;
                }
            }
            if (p[2] - target).length() < 1e-10 {
                assert!(
                    (fast.joints[1] - p[1]).length() < 1e-6,
                    "{:?} vs {:?}",
                    fast.joints[1],
                    p[1]
                );
                compared += 1;
            }
            assert!(fast.reached && fast.residual < 1e-9);
        }
        // near-straight targets converge too slowly to 1e-10 to compare; most do
        assert!(compared >= 150, "only {compared} iterations converged");
    }

    #[test]
    fn unreachable_targets_return_the_closest_reach() {
        let chain = planar_two_bone();
        let target = DVec3::new(5.0, 0.0, 0.0);
        let p = IkParams::default();
        for r in [
            ccd(&chain, target, &[0.3, 0.3], &p).unwrap(),
            damped_least_squares(&chain, target, &[0.3, 0.3], 0.1, &p).unwrap(),
            gradient_descent(
                &chain,
                target,
                &[0.3, 0.3],
                &GradientDescentParams::default(),
            )
            .unwrap(),
        ] {
            assert!(!r.reached);
            assert!((r.residual - 3.2).abs() < 1e-3, "{r:?}");
            assert!(r.iterations <= 100_000);
        }
        let f = fabrik(&chain, target, &[0.3, 0.3], &p).unwrap();
        assert!((f.residual - 3.2).abs() < 1e-9);
    }

    #[test]
    fn joint_limits_are_respected() {
        let mut chain = planar_two_bone();
        chain.links[1].limits = vec![(0.0, 0.5)];
        let target = DVec3::new(0.5, 1.0, 0.0); // needs a sharper elbow than 0.5 rad
        let r =
            damped_least_squares(&chain, target, &[0.0, 0.0], 0.1, &IkParams::default()).unwrap();
        assert!(r.angles[1] <= 0.5 + 1e-12 && r.angles[1] >= 0.0);
        let r = ccd(&chain, target, &[0.0, 0.0], &IkParams::default()).unwrap();
        assert!(r.angles[1] <= 0.5 + 1e-12);
    }

    #[test]
    fn bad_input() {
        let chain = planar_two_bone();
        assert!(ccd(&chain, DVec3::NAN, &[0.0, 0.0], &IkParams::default()).is_err());
        assert!(ccd(&chain, DVec3::X, &[0.0], &IkParams::default()).is_err());
        assert!(
            damped_least_squares(&chain, DVec3::X, &[0.0, 0.0], 0.0, &IkParams::default()).is_err()
        );
        assert!(Chain::new(&[(0.0, DVec3::Z)]).is_err());
        assert!(Chain::new(&[(1.0, DVec3::ZERO)]).is_err());
    }
}
