//! One way to call every IK solver: a [`Solver`] value — the method with its parameters and
//! stopping rule — and [`solve`]. The plain functions ([`gradient_descent`], [`ccd_with`],
//! [`damped_least_squares`], [`fabrik_with`]) stay as the building blocks.
//!
//! ```
//! use cgar_sim::anim::ik::{Chain, Solver, solve};
//! use glam::DVec3;
//! let chain = Chain::peers(6, false)?;
//! let target = chain.forward(&[0.3, -0.2, 0.5, 0.1, -0.4, 0.2])?.end();
//! for solver in Solver::all() {
//!     let s = solve(&chain, target, &[0.0; 6], &solver)?;
//!     assert!(s.reached, "{}", solver.name());
//!     assert!((s.joints.last().copied().unwrap_or_default() - target).length() <= 1e-6);
//! }
//! # Ok::<(), cgar_sim::SimError>(())
//! ```

use glam::DVec3;

use super::{
    Acceleration, CcdParams, Chain, DEFAULT_DLS_DAMPING, GradientDescentParams, IkParams, ccd_with,
    damped_least_squares, fabrik_with, gradient_descent,
};
use crate::error::Result;

/// An IK method with its parameters and stopping rule.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Solver {
    /// The lecture's gradient descent on ε = ‖a − f(δ)‖² (Skript 6.3); its stopping rule is
    /// inside its parameters.
    GradientDescent(GradientDescentParams),
    /// Cyclic coordinate descent.
    Ccd {
        /// The turn cap and the acceleration.
        params: CcdParams,
        /// When to stop (sweeps count as iterations).
        stop: IkParams,
    },
    /// Damped least squares (Levenberg–Marquardt on the analytic Jacobian).
    DampedLeastSquares {
        /// The starting damping λ in m ([`DEFAULT_DLS_DAMPING`]; about 0.05 × the reach).
        damping: f64,
        /// When to stop.
        stop: IkParams,
    },
    /// FABRIK on joint positions (answers carry no angles).
    Fabrik {
        /// Plain passes or Anderson-accelerated ones.
        acceleration: Acceleration,
        /// When to stop (a backward + forward pass counts as an iteration).
        stop: IkParams,
    },
}

impl Solver {
    /// Each method with its default parameters, in the order the lecture and the field met
    /// them.
    pub fn all() -> [Solver; 4] {
        [
            Solver::GradientDescent(GradientDescentParams::default()),
            Solver::Ccd {
                params: CcdParams::default(),
                stop: IkParams::default(),
            },
            Solver::DampedLeastSquares {
                damping: DEFAULT_DLS_DAMPING,
                stop: IkParams::default(),
            },
            Solver::Fabrik {
                acceleration: Acceleration::default(),
                stop: IkParams::default(),
            },
        ]
    }

    /// The method's name.
    pub fn name(&self) -> &'static str {
        match self {
            Solver::GradientDescent(_) => "gradient descent",
            Solver::Ccd { .. } => "CCD",
            Solver::DampedLeastSquares { .. } => "damped least squares",
            Solver::Fabrik { .. } => "FABRIK",
        }
    }

    /// The stopping rule.
    pub fn stop(&self) -> &IkParams {
        match self {
            Solver::GradientDescent(p) => &p.stop,
            Solver::Ccd { stop, .. }
            | Solver::DampedLeastSquares { stop, .. }
            | Solver::Fabrik { stop, .. } => stop,
        }
    }

    /// The stopping rule, to change.
    pub fn stop_mut(&mut self) -> &mut IkParams {
        match self {
            Solver::GradientDescent(p) => &mut p.stop,
            Solver::Ccd { stop, .. }
            | Solver::DampedLeastSquares { stop, .. }
            | Solver::Fabrik { stop, .. } => stop,
        }
    }
}

impl Default for Solver {
    /// Damped least squares: the fastest and most robust on the peers' chains.
    fn default() -> Self {
        Solver::DampedLeastSquares {
            damping: DEFAULT_DLS_DAMPING,
            stop: IkParams::default(),
        }
    }
}

/// What any solver answers.
#[derive(Debug, Clone, PartialEq)]
pub struct IkSolution {
    /// Joint positions, base first, end effector last.
    pub joints: Vec<DVec3>,
    /// Joint angles in rad; `None` for FABRIK, which moves positions.
    pub angles: Option<Vec<f64>>,
    /// Distance from the end effector to the target in m.
    pub residual: f64,
    /// Iterations used.
    pub iterations: usize,
    /// Whether the residual is within the tolerance.
    pub reached: bool,
}

/// Solves `chain` for `target` from the angles `start` with `solver`. Errors as the chosen
/// solver's: a `start` of the wrong length, non-finite input, invalid parameters. An
/// unreachable target is not an error: the answer is the closest reach, `reached` false.
pub fn solve(chain: &Chain, target: DVec3, start: &[f64], solver: &Solver) -> Result<IkSolution> {
    let angles = match solver {
        Solver::Fabrik { acceleration, stop } => {
            let r = fabrik_with(chain, target, start, stop, *acceleration)?;
            return Ok(IkSolution {
                joints: r.joints,
                angles: None,
                residual: r.residual,
                iterations: r.iterations,
                reached: r.reached,
            });
        }
        Solver::GradientDescent(p) => gradient_descent(chain, target, start, p)?,
        Solver::Ccd { params, stop } => ccd_with(chain, target, start, stop, params)?,
        Solver::DampedLeastSquares { damping, stop } => {
            damped_least_squares(chain, target, start, *damping, stop)?
        }
    };
    Ok(IkSolution {
        joints: chain.forward(&angles.angles)?.joints,
        residual: angles.residual,
        iterations: angles.iterations,
        reached: angles.reached,
        angles: Some(angles.angles),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::anim::ik::{ccd, fabrik};

    /// `solve` answers what the building blocks answer, bit for bit.
    #[test]
    fn solve_is_the_building_blocks() {
        let chain = Chain::peers(6, false).unwrap();
        let target = DVec3::new(0.3, 0.4, 0.2);
        let start = [0.1; 6];
        let stop = IkParams::default();
        let c = ccd(&chain, target, &start, &stop).unwrap();
        let s = solve(
            &chain,
            target,
            &start,
            &Solver::Ccd {
                params: CcdParams::default(),
                stop,
            },
        )
        .unwrap();
        assert_eq!(s.angles.as_deref(), Some(&c.angles[..]));
        assert_eq!(
            (s.residual, s.iterations, s.reached),
            (c.residual, c.iterations, c.reached)
        );
        assert_eq!(s.joints, chain.forward(&c.angles).unwrap().joints);
        let f = fabrik(&chain, target, &start, &stop).unwrap();
        let s = solve(
            &chain,
            target,
            &start,
            &Solver::Fabrik {
                acceleration: Acceleration::default(),
                stop,
            },
        )
        .unwrap();
        assert_eq!((s.joints, s.angles), (f.joints, None));
        // the stopping rule is the variant's own
        let mut gd = Solver::all()[0];
        gd.stop_mut().max_iterations = 3;
        let r = solve(&chain, target, &start, &gd).unwrap();
        assert_eq!(r.iterations, 3);
        assert!(!r.reached);
        assert_eq!(gd.stop().max_iterations, 3);
    }

    /// Out of reach: every method gives the closest reach (the chain stretched towards the
    /// target, 1 m long here), not an error; bad input is an error for every method.
    #[test]
    fn unreachable_targets_and_bad_input() {
        let chain = Chain::peers(2, false).unwrap();
        let far = DVec3::new(3.0, 0.0, 0.0);
        for solver in Solver::all() {
            let s = solve(&chain, far, &[0.2, 0.1], &solver).unwrap();
            assert!(!s.reached, "{}", solver.name());
            assert!(
                (s.residual - 2.0).abs() < 1e-3,
                "{}: {}",
                solver.name(),
                s.residual
            );
            assert!(solve(&chain, DVec3::NAN, &[0.0, 0.0], &solver).is_err());
            assert!(solve(&chain, far, &[0.0], &solver).is_err());
        }
    }
}
