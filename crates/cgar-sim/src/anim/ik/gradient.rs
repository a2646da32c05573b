//! The lecture's gradient descent (Skript 6.3.1).

use glam::DVec3;

use super::{Chain, IkParams, IkResult, check_target, result};
use crate::error::Result;

/// How the step size s of δ ← δ − s ∇ε is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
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
pub struct GradientDescentParams {
    /// Step size s. Default 0.1.
    pub step: f64,
    /// Forward-difference step h in rad. Default 1e-7.
    pub h: f64,
    /// Stopping rules (the default allows 100 000 iterations: plain gradient descent is slow).
    pub stop: IkParams,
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
            stop: IkParams {
                max_iterations: 100_000,
                ..IkParams::default()
            },
            halve_on_increase: true,
            step_rule: StepRule::Fixed,
        }
    }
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
) -> Result<IkResult> {
    chain.check(start)?;
    check_target(target)?;
    crate::error::positive("step", params.step)?;
    crate::error::positive("h", params.h)?;
    let n = start.len();
    let mut delta = start.to_vec();
    chain.clamp(&mut delta);
    let mut pairs = vec![(DVec3::ZERO, DVec3::ZERO); 2 * n];
    let (mut axes, mut trial_axes) = pairs.split_at_mut(n);
    let mut end = chain.axes_into(&delta, axes);
    let mut e = (end - target).length_squared();
    // one allocation for the four work vectors (the solve takes about a microsecond: the
    // allocator would be a sizeable part of it)
    let mut work = vec![0.0; 4 * n];
    let (grad, rest) = work.split_at_mut(n);
    let (prev_grad, rest) = rest.split_at_mut(n);
    let (prev_delta, trial) = rest.split_at_mut(n);
    prev_delta.copy_from_slice(&delta);
    trial.copy_from_slice(&delta);
    let tol2 = params.stop.tolerance * params.stop.tolerance;
    let (sin_h, cos_h) = params.h.sin_cos();
    let mut it = 0;
    let mut s = params.step;
    let mut fresh_gradient = true;
    let mut backtracked = false;
    let mut recent = [e; 10];
    while it < params.stop.max_iterations && e > tol2 {
        if fresh_gradient {
            for (g, (p, a)) in grad.iter_mut().zip(axes.iter()) {
                // Rodrigues: R(a, h) v = v cos h + (a × v) sin h + a (a·v)(1 − cos h)
                let v = end - *p;
                let turned = v * cos_h + a.cross(v) * sin_h + *a * (a.dot(v) * (1.0 - cos_h));
                *g = ((*p + turned - target).length_squared() - e) / params.h;
            }
            if params.step_rule == StepRule::BarzilaiBorwein && it > 0 {
                let (mut dd, mut dg) = (0.0, 0.0);
                for k in 0..n {
                    let sd = delta[k] - prev_delta[k];
                    dd += sd * sd;
                    dg += sd * (grad[k] - prev_grad[k]);
                }
                // a non-positive curvature estimate says nothing: keep the last step
                if dg > 0.0 && dd > 0.0 {
                    s = dd / dg;
                }
            }
        }
        for ((t, d), g) in trial.iter_mut().zip(&delta).zip(grad.iter()) {
            *t = d - s * g;
        }
        chain.clamp(trial);
        let end_new = chain.axes_into(trial, trial_axes);
        let e_new = (end_new - target).length_squared();
        it += 1;
        let rejected = match params.step_rule {
            StepRule::Fixed => params.halve_on_increase && e_new > e,
            // Raydan's (1997) non-monotone acceptance: BB steps may raise ε for a while, as
            // long as they stay below the worst of the last few values by a sufficient
            // decrease (Armijo, 10⁻⁴)
            StepRule::BarzilaiBorwein => {
                let g2: f64 = grad.iter().map(|g| g * g).sum();
                let worst = recent.iter().fold(e, |m, x| m.max(*x));
                e_new > worst - 1e-4 * s * g2
            }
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
        if params.step_rule == StepRule::BarzilaiBorwein {
            recent[it % recent.len()] = e_new;
        }
        prev_delta.copy_from_slice(&delta);
        prev_grad.copy_from_slice(grad);
        delta.copy_from_slice(trial);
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
    Ok(result(chain, delta, target, it, params.stop.tolerance))
}
