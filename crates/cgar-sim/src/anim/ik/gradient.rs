//! The lecture's gradient descent (Skript 6.3.1).

use glam::DVec3;

use super::{Chain, Flat, IkSolution, IkStop, check_target, solution};
use crate::error::Result;

/// How the step size s of δ ← δ − s ∇ε is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum StepRule {
    /// The lecture's constant s (with the halving safeguard of
    /// [`GradientDescentParams::halve_on_increase`]). The default.
    #[default]
    Fixed,
    /// Beyond the lecture: Barzilai–Borwein steps (1988), s = ΔδᵀΔδ / ΔδᵀΔ∇ε from the last
    /// two iterates — the same update with a step that adapts to the curvature, which turns
    /// the fixed step's slow linear convergence near the target into a fast one. The first
    /// step uses [`GradientDescentParams::step`]; steps are accepted non-monotonically
    /// (Raydan 1997: below the worst of the last 10 ε by an Armijo margin), else retried with
    /// half the step.
    BarzilaiBorwein,
}

/// Parameters of the lecture's gradient descent.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct GradientDescentParams {
    /// Step size s. Default 0.1.
    pub step: f64,
    /// Forward-difference step h in rad. Default 1e-7.
    pub h: f64,
    /// Stopping rules (the default allows 100 000 iterations: plain gradient descent is slow).
    pub stop: IkStop,
    /// Safeguard beyond the lecture: a step that increases ε is undone and s halved for the
    /// rest of the solve (a fixed s oscillates far from the target). Default true. Only for
    /// [`StepRule::Fixed`]; Barzilai–Borwein steps always use their own acceptance rule.
    pub halve_on_increase: bool,
    /// How s is chosen. Default [`StepRule::Fixed`] (the lecture's).
    pub step_rule: StepRule,
}

impl Default for GradientDescentParams {
    fn default() -> Self {
        Self {
            step: 0.1,
            h: 1e-7,
            stop: IkStop {
                max_iterations: 100_000,
                ..IkStop::default()
            },
            halve_on_increase: true,
            step_rule: StepRule::Fixed,
        }
    }
}

impl GradientDescentParams {
    /// A fixed step for [`StepRule::Fixed`] derived from the chain: s = 1 / Σₖ Rₖ², with Rₖ
    /// the reach from degree of freedom k to the end (the link lengths from its joint on).
    ///
    /// The lecture wants s "so groß wie möglich, ohne dass das Verfahren instabil wird"
    /// (Skript 6.3.1). Near a solution the step multiplies the residual's components by
    /// 1 − 2sλ for the eigenvalues λ of J Jᵀ (J = ∂f/∂δ), so it is stable while
    /// s ≤ 1/λ_max; and λ_max ≤ tr(JᵀJ) = Σₖ |∂f/∂δₖ|² ≤ Σₖ Rₖ², because turning joint k
    /// moves the end at most Rₖ per radian. This s is therefore stable in every configuration
    /// of the chain — the bound is attained by a straight chain of parallel axes, and is
    /// conservative for others (on the peers' 3D chains, 1.5 s still converges).
    pub fn stable_step(chain: &Chain) -> f64 {
        let mut reach_after = chain.reach();
        let mut sum = 0.0;
        for l in &chain.links {
            sum += l.axes.len() as f64 * reach_after * reach_after;
            reach_after -= l.offset.length();
        }
        if sum > 0.0 { 1.0 / sum } else { 1.0 }
    }
}

/// The lecture's difference quotient (Skript 6.3.1) of ε(δ) = |f(δ) − target|², each probe a
/// fresh forward-kinematics pass as the script writes it: ∂ε/∂δₖ ≈ (ε(δ + h eₖ) − ε(δ)) / h.
/// (The solver below gets the same numbers from one pass; this is the reference it is tested
/// against and what the app prints per iteration.)
///
/// ```
/// use cgar_sim::anim::ik::{Chain, difference_quotient};
/// use glam::DVec3;
///
/// // one link of length 1 about z, pointing along x: ε = |(cos δ, sin δ) − (0, 1)|²,
/// // dε/dδ = −2 cos δ at δ = 0
/// let chain = Chain::new(&[(1.0, DVec3::Z)])?;
/// let g = difference_quotient(&chain, DVec3::Y, &[0.0], 1e-7)?;
/// assert!((g[0] + 2.0).abs() < 1e-6);
/// # Ok::<(), cgar_sim::SimError>(())
/// ```
pub fn difference_quotient(
    chain: &Chain,
    target: DVec3,
    angles: &[f64],
    h: f64,
) -> Result<Vec<f64>> {
    check_target(target)?;
    crate::error::positive("h", h)?;
    let e = (chain.forward(angles)?.end() - target).length_squared();
    let mut probe = angles.to_vec();
    (0..angles.len())
        .map(|k| {
            probe[k] = angles[k] + h;
            let e_k = (chain.forward(&probe)?.end() - target).length_squared();
            probe[k] = angles[k];
            Ok((e_k - e) / h)
        })
        .collect()
}

/// The lecture's gradient descent (Skript 6.3.1): ∂ε/∂δₖ = (ε(δ + h eₖ) − ε(δ)) / h,
/// δ ← δ − s ∇ε, until reached, stalled or out of iterations.
///
/// ε(δ + h eₖ) is evaluated without a second forward-kinematics pass: turning joint k by h
/// turns everything after it rigidly about that joint's world axis aₖ through its position
/// pₖ, so f(δ + h eₖ) = pₖ + R(aₖ, h)(f(δ) − pₖ) — the same value as the lecture's
/// re-evaluation (up to rounding), from one pass per iteration for all n probes instead of n.
pub fn gradient_descent(
    chain: &Chain,
    target: DVec3,
    start: &[f64],
    params: &GradientDescentParams,
) -> Result<IkSolution> {
    chain.check(start)?;
    check_target(target)?;
    let flat = Flat::new(chain);
    crate::error::positive("step", params.step)?;
    crate::error::positive("h", params.h)?;
    let n = start.len();
    let mut pairs = vec![(DVec3::ZERO, DVec3::ZERO); 2 * n];
    let (mut axes, mut trial_axes) = pairs.split_at_mut(n);
    // one allocation for the five work vectors (the solve takes about a microsecond: the
    // allocator would be a sizeable part of it); accepted steps swap them, never copy
    let mut work = vec![0.0; 5 * n];
    let (mut delta, rest) = work.split_at_mut(n);
    let (mut trial, rest) = rest.split_at_mut(n);
    let (mut prev_delta, rest) = rest.split_at_mut(n);
    let (mut grad, mut prev_grad) = rest.split_at_mut(n);
    delta.copy_from_slice(start);
    flat.clamp(delta);
    prev_delta.copy_from_slice(delta);
    let mut end = flat.axes_into(delta, axes);
    let mut e = (end - target).length_squared();
    let tol2 = params.stop.tolerance * params.stop.tolerance;
    let (sin_h, cos_h) = params.h.sin_cos();
    let inv_h = 1.0 / params.h;
    let bb = params.step_rule == StepRule::BarzilaiBorwein;
    let mut it = 0;
    let mut s = params.step;
    let mut fresh_gradient = true;
    let mut backtracked = false;
    let mut recent = [e; 10];
    let mut g2 = 0.0;
    while it < params.stop.max_iterations && e > tol2 {
        if fresh_gradient {
            // ∂ε/∂δₖ by the forward difference, and the sums the step rules need
            let (mut dd, mut dg) = (0.0, 0.0);
            g2 = 0.0;
            for k in 0..n {
                let (p, a) = axes[k];
                // Rodrigues: R(a, h) v = v cos h + (a × v) sin h + a (a·v)(1 − cos h)
                let v = end - p;
                let turned = v * cos_h + a.cross(v) * sin_h + a * (a.dot(v) * (1.0 - cos_h));
                let g = ((p + turned - target).length_squared() - e) * inv_h;
                let sd = delta[k] - prev_delta[k];
                dd += sd * sd;
                dg += sd * (g - prev_grad[k]);
                g2 += g * g;
                grad[k] = g;
            }
            // a non-positive curvature estimate says nothing: keep the last step. (dg > 0
            // needs a step taken, some Δδₖ ≠ 0, so dd > 0 too; before the first step
            // Δδ = 0 and dg = 0.)
            if bb && dg > 0.0 {
                s = dd / dg;
            }
        }
        for ((t, d), g) in trial.iter_mut().zip(delta.iter()).zip(grad.iter()) {
            *t = d - s * g;
        }
        flat.clamp(trial);
        let end_new = flat.axes_into(trial, trial_axes);
        let e_new = (end_new - target).length_squared();
        it += 1;
        let rejected = if bb {
            // Raydan's (1997) non-monotone acceptance: BB steps may raise ε for a while, as
            // long as they stay below the worst of the last few values by a sufficient
            // decrease (Armijo, 10⁻⁴)
            let worst = recent.iter().fold(e, |m, x| m.max(*x));
            e_new > worst - 1e-4 * s * g2
        } else {
            params.halve_on_increase && e_new > e
        };
        if rejected {
            s *= 0.5;
            fresh_gradient = false;
            backtracked = true;
            if s < 1e-12 {
                break;
            }
            continue;
        }
        if bb {
            recent[it % recent.len()] = e_new;
        }
        // prev_delta ← delta ← trial, prev_grad ← grad: by swapping the buffers
        std::mem::swap(&mut prev_delta, &mut delta);
        std::mem::swap(&mut delta, &mut trial);
        std::mem::swap(&mut prev_grad, &mut grad);
        std::mem::swap(&mut axes, &mut trial_axes);
        end = end_new;
        fresh_gradient = true;
        // a backtracked step may be tiny without the descent having stalled
        let stalled = !backtracked && (e - e_new).abs() < params.stop.stall;
        backtracked = false;
        e = e_new;
        if stalled {
            break;
        }
    }
    Ok(solution(&flat, delta.to_vec(), target, it, &params.stop))
}
