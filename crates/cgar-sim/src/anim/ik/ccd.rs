//! Cyclic coordinate descent.

use glam::DVec3;

use super::{Acceleration, Chain, Flat, IkSolution, IkStop, check_target, solution};
use crate::error::{Result, SimError};

/// Parameters of [`ccd`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct CcdParams {
    /// Largest turn of one joint in one sweep, in rad (three.js' `CCDIKSolver` calls it
    /// `maxAngle`). Default 0.5. The paper turns each joint fully (`f64::INFINITY`): from a
    /// straight chain the first sweeps then fold the outer links onto the target and often
    /// end in a local minimum of the distance: 15–17 % of random targets of the peers'
    /// 6-link chain (axes z, y, x) stay about 0.2 m away. Capped at 0.5 rad, none of 20 000
    /// did (0.35–0.7 rad behave alike; the cap costs a sweep or two on short chains).
    pub max_turn: f64,
    /// How the sweeps iterate. Default [`Acceleration::Anderson`].
    pub acceleration: Acceleration,
    /// When to stop (a sweep counts as an iteration). Default [`IkStop::default`].
    pub stop: IkStop,
}

impl Default for CcdParams {
    fn default() -> Self {
        Self {
            max_turn: 0.5,
            acceleration: Acceleration::Anderson,
            stop: IkStop::default(),
        }
    }
}

/// Cyclic coordinate descent (Wang & Chen 1991): from the last joint to the first, each axis
/// turns the end point towards the target in the plane perpendicular to the axis, by at most
/// [`CcdParams::max_turn`]. With [`Acceleration::Anderson`] the sweeps, a fixed-point map on
/// the angles, are mixed by Anderson acceleration (beyond the paper; every answer is still a
/// sweep's output): only after sweeps that turned no joint by the full cap, and moving no
/// angle by more than the cap, so that the mix cannot jump the chain into another basin.
pub fn ccd(chain: &Chain, target: DVec3, start: &[f64], ccd: &CcdParams) -> Result<IkSolution> {
    chain.check(start)?;
    check_target(target)?;
    if ccd.max_turn.is_nan() || ccd.max_turn <= 0.0 {
        return Err(SimError::InvalidParameter {
            name: "max_turn",
            value: ccd.max_turn,
            reason: "must be positive (f64::INFINITY for full turns)",
        });
    }
    // the stopping rule by value: the sweep loop then keeps it in registers
    let params = ccd.stop;
    let flat = Flat::new(chain);
    let max_turn = ccd.max_turn;
    let n = start.len();
    let mut delta = start.to_vec();
    flat.clamp(&mut delta);
    let mut prev = f64::INFINITY;
    let mut it = 0;
    let mut axes = vec![(DVec3::ZERO, DVec3::ZERO); n];
    let mut anderson = super::Anderson::new(&delta, ccd.acceleration).with_max_move(max_turn);
    while it < params.max_iterations {
        // Going from the last joint to the first, turning joint k moves nothing before it, so
        // one forward pass per sweep gives every (pₖ, aₖ); the end point is turned along.
        let mut end = flat.axes_into(&delta, &mut axes);
        let mut capped = false;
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
            let (lo, hi) = flat.limits(k);
            capped |= angle.abs() > max_turn;
            let turned = (delta[k] + angle.clamp(-max_turn, max_turn)).clamp(lo, hi) - delta[k];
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
        anderson.mix(&mut delta, increased || capped, |d| flat.clamp(d));
    }
    Ok(solution(&flat, delta, target, it, &params))
}
