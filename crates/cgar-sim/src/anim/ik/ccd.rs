//! Cyclic coordinate descent.

use glam::{DQuat, DVec3};

use super::{Chain, IkParams, IkResult, check_target, result};
use crate::error::Result;

/// Cyclic coordinate descent: from the last joint to the first, each axis turns the end point
/// towards the target in the plane perpendicular to the axis.
pub fn ccd(chain: &Chain, target: DVec3, start: &[f64], params: &IkParams) -> Result<IkResult> {
    chain.check(start)?;
    check_target(target)?;
    let mut delta = start.to_vec();
    chain.clamp(&mut delta);
    let mut prev = f64::INFINITY;
    let mut it = 0;
    let mut axes = vec![(DVec3::ZERO, DVec3::ZERO); delta.len()];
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
