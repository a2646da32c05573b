//! The front door to every IK solver: a [`Solver`] value — the method with its parameters,
//! stopping rule included — and [`solve`], for code that picks the method at run time (the
//! app's menu, the benches). The functions it calls ([`gradient_descent`], [`ccd`],
//! [`damped_least_squares`], [`fabrik`]) take the same arguments and answer the same
//! [`IkSolution`].
//!
//! ```
//! use cgar_sim::anim::ik::{Chain, ChainAxes, Solver, solve};
//! use glam::DVec3;
//! let chain = Chain::uniform(6, ChainAxes::Spatial)?;
//! let target = chain.forward(&[0.3, -0.2, 0.5, 0.1, -0.4, 0.2])?.end();
//! for solver in Solver::all() {
//!     let s = solve(&chain, target, &[0.0; 6], &solver)?;
//!     assert!(s.reached, "{}", solver.name());
//!     assert!((s.end - target).length() <= 1e-6);
//! }
//! # Ok::<(), cgar_sim::SimError>(())
//! ```

use glam::DVec3;

use super::{
    CcdParams, Chain, DampedLeastSquaresParams, FabrikParams, GradientDescentParams, IkSolution,
    IkStop, ccd, damped_least_squares, fabrik, gradient_descent,
};
use crate::error::Result;

/// An IK method with its parameters (each with its stopping rule in `stop`).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Solver {
    /// The lecture's gradient descent on ε = ‖a − f(δ)‖² (Skript 6.3.1).
    GradientDescent(GradientDescentParams),
    /// Cyclic coordinate descent.
    Ccd(CcdParams),
    /// Damped least squares (Levenberg–Marquardt on the analytic Jacobian).
    DampedLeastSquares(DampedLeastSquaresParams),
    /// FABRIK on joint positions (answers carry no angles).
    Fabrik(FabrikParams),
}

impl Solver {
    /// Each method with its default parameters, in the order the lecture and the field met
    /// them.
    pub fn all() -> [Solver; 4] {
        [
            Solver::GradientDescent(GradientDescentParams::default()),
            Solver::Ccd(CcdParams::default()),
            Solver::DampedLeastSquares(DampedLeastSquaresParams::default()),
            Solver::Fabrik(FabrikParams::default()),
        ]
    }

    /// The method's name.
    pub fn name(&self) -> &'static str {
        match self {
            Solver::GradientDescent(_) => "gradient descent",
            Solver::Ccd(_) => "CCD",
            Solver::DampedLeastSquares(_) => "damped least squares",
            Solver::Fabrik(_) => "FABRIK",
        }
    }

    /// The stopping rule.
    pub fn stop(&self) -> &IkStop {
        match self {
            Solver::GradientDescent(p) => &p.stop,
            Solver::Ccd(p) => &p.stop,
            Solver::DampedLeastSquares(p) => &p.stop,
            Solver::Fabrik(p) => &p.stop,
        }
    }

    /// The stopping rule, to change.
    pub fn stop_mut(&mut self) -> &mut IkStop {
        match self {
            Solver::GradientDescent(p) => &mut p.stop,
            Solver::Ccd(p) => &mut p.stop,
            Solver::DampedLeastSquares(p) => &mut p.stop,
            Solver::Fabrik(p) => &mut p.stop,
        }
    }
}

impl Default for Solver {
    /// Damped least squares: the fastest and most robust on the peers' chains.
    fn default() -> Self {
        Solver::DampedLeastSquares(DampedLeastSquaresParams::default())
    }
}

/// Solves `chain` for `target` from the angles `start` with `solver`. Errors as the chosen
/// solver's: a `start` of the wrong length, non-finite input, invalid parameters. An
/// unreachable target is not an error: the answer is the closest reach, `reached` false.
pub fn solve(chain: &Chain, target: DVec3, start: &[f64], solver: &Solver) -> Result<IkSolution> {
    match solver {
        Solver::GradientDescent(p) => gradient_descent(chain, target, start, p),
        Solver::Ccd(p) => ccd(chain, target, start, p),
        Solver::DampedLeastSquares(p) => damped_least_squares(chain, target, start, p),
        Solver::Fabrik(p) => fabrik(chain, target, start, p),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::anim::ik::ChainAxes;

    /// `solve` answers what the functions answer, bit for bit, for every method.
    #[test]
    fn solve_is_the_functions() {
        let chain = Chain::uniform(6, ChainAxes::Spatial).unwrap();
        let target = DVec3::new(0.3, 0.4, 0.2);
        let start = [0.1; 6];
        let direct = [
            gradient_descent(&chain, target, &start, &GradientDescentParams::default()).unwrap(),
            ccd(&chain, target, &start, &CcdParams::default()).unwrap(),
            damped_least_squares(&chain, target, &start, &Default::default()).unwrap(),
            fabrik(&chain, target, &start, &FabrikParams::default()).unwrap(),
        ];
        for (solver, d) in Solver::all().iter().zip(&direct) {
            let s = solve(&chain, target, &start, solver).unwrap();
            assert_eq!(&s, d, "{}", solver.name());
            // the last joint is the end point bit for bit (one forward pass gives both)
            // the last joint is the end point bit for bit (one forward pass gives both)
            assert_eq!(s.end, *s.joints.last().unwrap());
            assert_eq!(s.joints.len(), chain.links.len() + 1);
            assert_eq!(s.joints[0], chain.base);
            assert_eq!(s.joints.len(), chain.links.len() + 1);
            assert_eq!(s.joints[0], chain.base);
            assert_eq!(s.residual, (s.end - target).length());
            match &s.angles {
                Some(a) => {
                    let fk = chain.forward(a).unwrap();
                    for (j, k) in s.joints.iter().zip(&fk.joints) {
                        assert!((*j - *k).length() < 1e-12, "{}", solver.name());
                    }
                }
                None => assert_eq!(solver.name(), "FABRIK"),
            }
        }
        // the stopping rule is the variant's own
        let mut gd = Solver::all()[0];
        gd.stop_mut().max_iterations = 3;
        let r = solve(&chain, target, &start, &gd).unwrap();
        assert_eq!(r.iterations, 3);
        assert!(!r.reached);
        assert_eq!(gd.stop().max_iterations, 3);
    }

    /// The links' rotations carry each link's rest offset onto its solved segment, for angle
    /// solvers (forward kinematics) and FABRIK (shortest arcs) alike.
    #[test]
    fn link_rotations_carry_the_links_onto_the_solved_segments() {
        let chain = Chain::uniform(4, ChainAxes::Spatial).unwrap();
        let target = DVec3::new(0.2, 0.5, 0.3);
        for solver in Solver::all() {
            let s = solve(&chain, target, &[0.2; 4], &solver).unwrap();
            let rotations = s.link_rotations(&chain).unwrap();
            assert_eq!(rotations.len(), 4);
            for (i, (l, q)) in chain.links.iter().zip(&rotations).enumerate() {
                let segment = s.joints[i + 1] - s.joints[i];
                assert!(
                    (*q * l.offset - segment).length() < 1e-9,
                    "{} link {i}",
                    solver.name()
                );
            }
        }
        let mut fab = fabrik(&chain, target, &[0.0; 4], &FabrikParams::default()).unwrap();
        fab.joints.pop();
        assert!(fab.link_rotations(&chain).is_err());
    }

    /// Out of reach: every method gives the closest reach (the chain stretched towards the
    /// target, 1 m long here), not an error; bad input is an error for every method.
    #[test]
    fn unreachable_targets_and_bad_input() {
        let chain = Chain::uniform(2, ChainAxes::Spatial).unwrap();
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

    /// The two kinds of chain: planar keeps every joint in the xy plane, spatial does not.
    #[test]
    fn uniform_chains_have_the_axes_they_name() {
        let angles = [0.3, -0.4, 0.5];
        let planar = Chain::uniform(3, ChainAxes::Planar).unwrap();
        let spatial = Chain::uniform(3, ChainAxes::Spatial).unwrap();
        assert!((planar.reach() - 1.0).abs() < 1e-15);
        assert!(
            planar
                .forward(&angles)
                .unwrap()
                .joints
                .iter()
                .all(|j| j.z == 0.0)
        );
        let axes: Vec<DVec3> = spatial.links.iter().map(|l| l.axes[0]).collect();
        assert_eq!(axes, [DVec3::Z, DVec3::Y, DVec3::X]);
        assert!(spatial.forward(&angles).unwrap().end().z.abs() > 0.01);
    }
}
