//! Damped least squares.

use glam::DVec3;

use super::{Chain, Flat, IkSolution, IkStop, check_target, solution};
use crate::error::Result;

/// Parameters of [`damped_least_squares`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct DampedLeastSquaresParams {
    /// The starting damping λ in m (the units of the end-effector error; positive). Default
    /// 0.05, which suits chains of about 1 m reach (the benches', the app's and the peers'
    /// comparisons'); a chain of length L takes about 0.05·L. Because λ adapts, the start
    /// matters little for convergence; too large a start only costs the first few iterations
    /// (short steps).
    pub damping: f64,
    /// When to stop. Default [`IkStop::default`].
    pub stop: IkStop,
}

impl Default for DampedLeastSquaresParams {
    fn default() -> Self {
        Self {
            damping: 0.05,
            stop: IkStop::default(),
        }
    }
}

/// Damped least squares with the analytic Jacobian (Buss 2004): Jₖ = aₖ × (f − pₖ),
/// Δδ = Jᵀ (J Jᵀ + λ² I)⁻¹ (a − f). λ starts at [`DampedLeastSquaresParams::damping`] and
/// adapts: halved after an improving step, a failed step is undone and retried with 4λ
/// (Levenberg–Marquardt). The damping keeps the step short where J Jᵀ has singular values
/// below λ — near a stretched or folded chain — instead of jumping.
pub fn damped_least_squares(
    chain: &Chain,
    target: DVec3,
    start: &[f64],
    dls: &DampedLeastSquaresParams,
) -> Result<IkSolution> {
    let (damping, params) = (dls.damping, dls.stop);
    chain.check(start)?;
    check_target(target)?;
    let flat = Flat::new(chain);
    crate::error::positive("damping", damping)?;
    let n = start.len();
    let mut delta = start.to_vec();
    flat.clamp(&mut delta);
    let mut lambda = damping;
    let mut trial = delta.clone();
    let mut axes = vec![(DVec3::ZERO, DVec3::ZERO); n];
    let mut cols = vec![DVec3::ZERO; n];
    let mut end = flat.axes_into(&delta, &mut axes);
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
        flat.clamp(&mut trial);
        let end_new = flat.end(&trial);
        let e_new = (target - end_new).length_squared();
        if e_new < e {
            let improvement = e - e_new;
            delta.copy_from_slice(&trial);
            end = flat.axes_into(&delta, &mut axes);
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
    Ok(solution(&flat, delta, target, it, &params))
}
