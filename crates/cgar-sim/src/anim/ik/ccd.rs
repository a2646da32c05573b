//! Cyclic coordinate descent.

use glam::DVec3;

use super::{Acceleration, Chain, IkParams, IkResult, check_target, result};
use crate::error::Result;

/// CCD with [`Acceleration::Anderson`]; see [`ccd_with`].
pub fn ccd(chain: &Chain, target: DVec3, start: &[f64], params: &IkParams) -> Result<IkResult> {
    ccd_with(chain, target, start, params, Acceleration::default())
}

/// Cyclic coordinate descent (Wang & Chen 1991): from the last joint to the first, each axis
/// turns the end point towards the target in the plane perpendicular to the axis. With
/// [`Acceleration::Anderson`] the sweeps, a fixed-point map on the angles, are mixed by
/// Anderson acceleration (beyond the paper; every answer is still a sweep's output).
pub fn ccd_with(
    chain: &Chain,
    target: DVec3,
    start: &[f64],
    params: &IkParams,
    acceleration: Acceleration,
) -> Result<IkResult> {
    chain.check(start)?;
    check_target(target)?;
    let n = start.len();
    let limits: Vec<(f64, f64)> = chain
        .links
        .iter()
        .flat_map(|l| l.limits.iter().copied())
        .collect();
    let mut delta = start.to_vec();
    chain.clamp(&mut delta);
    let mut prev = f64::INFINITY;
    let mut it = 0;
    let mut axes = vec![(DVec3::ZERO, DVec3::ZERO); n];
    let mut anderson = super::Anderson::new(&delta, acceleration);
    while it < params.max_iterations {
        // Going from the last joint to the first, turning joint k moves nothing before it, so
        // one forward pass per sweep gives every (pₖ, aₖ); the end point is turned along.
        let mut end = chain.axes_into(&delta, &mut axes);
        for k in (0..n).rev() {
            let (p, a) = axes[k];
            let v = end - p;
            let along = a * a.dot(v);
            let (u, w) = (v - along, (target - p) - a * a.dot(target - p));
            let (u2, w2) = (u.length_squared(), w.length_squared());
            if u2 < 1e-24 || w2 < 1e-24 {
                continue;
            }
            let angle = a.dot(u.cross(w)).atan2(u.dot(w));
            let (lo, hi) = limits[k];
            let turned = (delta[k] + angle).clamp(lo, hi) - delta[k];
            delta[k] += turned;
            end = if turned == angle {
                // the full turn lays u onto w's direction: no trigonometry needed
                p + along + w * (u2 / w2).sqrt()
            } else {
                let (s, c) = turned.sin_cos();
                p + along + u * c + a.cross(u) * s
            };
        }
        it += 1;
        let e = (end - target).length_squared();
        if e.sqrt() <= params.tolerance || (prev - e).abs() < params.stall {
            break;
        }
        let increased = e > prev;
        prev = e;
        anderson.mix(&mut delta, increased, |d| chain.clamp(d));
    }
    Ok(result(chain, delta, target, it, params.tolerance))
}
