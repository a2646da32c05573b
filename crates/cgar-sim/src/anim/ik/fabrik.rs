//! FABRIK.

use glam::DVec3;

use super::{Acceleration, Chain, IkSolution, IkStop, check_target};
use crate::error::Result;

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

/// Parameters of [`fabrik`].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct FabrikParams {
    /// Plain passes or Anderson-accelerated ones. Default [`Acceleration::Anderson`].
    pub acceleration: Acceleration,
    /// When to stop (a backward + forward pass counts as an iteration). Default
    /// [`IkStop::default`].
    pub stop: IkStop,
}

/// FABRIK (Aristidou & Lasenby 2011) for a chain of ball joints, starting from the joint
/// positions of `start`. For two links the iteration's limit is computed directly (the
/// law-of-cosines elbow in the plane of the start, proven and tested equal to the iterated
/// limit), which reports 0 iterations. Joint axes and limits are not applied (ball joints); use
/// [`damped_least_squares`](super::damped_least_squares) or [`ccd`](super::ccd) for hinge
/// chains.
/// The answer has no angles ([`IkSolution::angles`] is `None`);
/// [`IkSolution::link_rotations`] gives the links' rotations.
pub fn fabrik(
    chain: &Chain,
    target: DVec3,
    start: &[f64],
    fabrik: &FabrikParams,
) -> Result<IkSolution> {
    let (params, acceleration) = (fabrik.stop, fabrik.acceleration);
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
        let mut anderson = super::Anderson::new(&p, acceleration);
        while it < params.max_iterations {
            let e = (p[n] - target).length();
            if e <= params.tolerance || (prev - e).abs() < params.stall {
                break;
            }
            if it > 0 {
                anderson.mix(&mut p, e > prev, |_| {});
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
    let residual = (p[n] - target).length();
    Ok(IkSolution {
        angles: None,
        end: p[n],
        joints: p,
        residual,
        iterations: it,
        reached: residual <= params.tolerance,
    })
}
