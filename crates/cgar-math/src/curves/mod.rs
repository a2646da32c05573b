//! Curves and basis functions (Skript 4.1): interpolation as a sum of values times basis
//! functions, f(λ) = Σ v⃗ᵢ bᵢ(λ), for any basis and any dimension; Bernstein polynomials and
//! Bézier curves (with de Casteljau), cubic Hermite segments, Catmull-Rom splines and uniform
//! cubic B-splines, each with evaluation and derivative.
//!
//! The lecture stops at linear interpolation and one exercise with a custom basis; the
//! polynomial curves here are the standard ones of the field.

mod bezier;
mod bspline;
mod hermite;

pub use bezier::{BernsteinBasis, Bezier, bernstein};
pub use bspline::UniformBSpline;
pub use hermite::{CatmullRom, CubicHermite, HermiteBasis};

use crate::error::{MathError, Result};
use crate::real::{Real, Vector};

/// A family of m scalar basis functions b₀ … b_{m−1} over a parameter λ.
pub trait BasisFunctions<S: Real> {
    /// Number of functions m.
    fn count(&self) -> usize;
    /// bᵢ(λ); `None` for i ≥ m.
    fn eval(&self, i: usize, lambda: S) -> Option<S>;
}

/// All weights b₀(λ) … b_{m−1}(λ).
pub fn weights<S: Real, B: BasisFunctions<S> + ?Sized>(basis: &B, lambda: S) -> Result<Vec<S>> {
    check_parameter(lambda)?;
    Ok((0..basis.count())
        .filter_map(|i| basis.eval(i, lambda))
        .collect())
}

/// f(λ) = Σ v⃗ᵢ · bᵢ(λ) (Skript 4.1), for values of any dimension. Fails when the number of
/// values differs from the number of basis functions or λ is not finite.
///
/// ```
/// use cgar_math::curves::{interpolate, LinearBasis};
/// let mid = interpolate(&[glam::Vec2::ZERO, glam::Vec2::new(2.0, 4.0)], &LinearBasis, 0.5)?;
/// assert_eq!(mid, glam::Vec2::new(1.0, 2.0));
/// # Ok::<(), cgar_math::MathError>(())
/// ```
pub fn interpolate<V: Vector, B: BasisFunctions<V::Scalar> + ?Sized>(
    values: &[V],
    basis: &B,
    lambda: V::Scalar,
) -> Result<V> {
    check_parameter(lambda)?;
    if values.len() != basis.count() {
        return Err(MathError::DimensionMismatch {
            operation: "interpolate",
            expected: format!("{} values, one per basis function", basis.count()),
            found: format!("{} values", values.len()),
        });
    }
    let mut acc = V::ZERO;
    for (i, v) in values.iter().enumerate() {
        if let Some(b) = basis.eval(i, lambda) {
            acc = acc + *v * b;
        }
    }
    Ok(acc)
}

pub(crate) fn check_parameter<S: Real>(lambda: S) -> Result<()> {
    if lambda.is_finite() {
        Ok(())
    } else {
        Err(MathError::NonFinite {
            what: "curve parameter",
        })
    }
}

/// The linear basis b₀(λ) = 1 − λ, b₁(λ) = λ (Skript 4.1).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct LinearBasis;

impl<S: Real> BasisFunctions<S> for LinearBasis {
    fn count(&self) -> usize {
        2
    }
    fn eval(&self, i: usize, lambda: S) -> Option<S> {
        match i {
            0 => Some(S::ONE - lambda),
            1 => Some(lambda),
            _ => None,
        }
    }
}

/// A basis made of arbitrary functions, e.g. Übung 4.1's b₀ = 1 − λ², b₁ = λ².
pub struct FnBasis<S> {
    functions: Vec<Box<dyn Fn(S) -> S + Send + Sync>>,
}

impl<S: Real> FnBasis<S> {
    /// A basis from functions.
    pub fn new(functions: Vec<Box<dyn Fn(S) -> S + Send + Sync>>) -> Self {
        Self { functions }
    }
}

impl<S: Real> core::fmt::Debug for FnBasis<S> {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        write!(f, "FnBasis({} functions)", self.functions.len())
    }
}

impl<S: Real> BasisFunctions<S> for FnBasis<S> {
    fn count(&self) -> usize {
        self.functions.len()
    }
    fn eval(&self, i: usize, lambda: S) -> Option<S> {
        self.functions.get(i).map(|f| f(lambda))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{DVec3, Vec2};

    #[test]
    fn linear_interpolation() {
        let v = [Vec2::new(1.0, 1.0), Vec2::new(3.0, 5.0)];
        assert_eq!(interpolate(&v, &LinearBasis, 0.0).unwrap(), v[0]);
        assert_eq!(interpolate(&v, &LinearBasis, 1.0).unwrap(), v[1]);
        assert_eq!(
            interpolate(&v, &LinearBasis, 0.5).unwrap(),
            (v[0] + v[1]) * 0.5
        );
        assert!(interpolate(&v[..1], &LinearBasis, 0.5).is_err());
        assert!(interpolate(&v, &LinearBasis, f32::NAN).is_err());
    }

    /// NaN or an infinity as a parameter or in a control point is an error for every curve,
    /// value and derivative alike; a control polygon with one is refused when built.
    #[test]
    fn non_finite_parameters_and_points_are_errors() {
        let pts = vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(1.0, 2.0),
            Vec2::new(3.0, 2.0),
            Vec2::new(4.0, 0.0),
            Vec2::new(5.0, 1.0),
        ];
        let bezier = Bezier::new(pts.clone()).unwrap();
        let spline = UniformBSpline::new(pts.clone()).unwrap();
        let cr = CatmullRom::new(pts.clone()).unwrap();
        for bad in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
            assert!(bezier.eval(bad).is_err(), "Bézier at {bad}");
            assert!(bezier.eval_bernstein(bad).is_err(), "Bernstein at {bad}");
            assert!(spline.eval(bad).is_err(), "B-spline at {bad}");
            assert!(
                spline.derivative(bad).is_err(),
                "B-spline derivative at {bad}"
            );
            assert!(cr.eval(bad).is_err(), "Catmull-Rom at {bad}");
            assert!(
                cr.derivative(bad).is_err(),
                "Catmull-Rom derivative at {bad}"
            );
            assert!(interpolate(&pts[..2], &LinearBasis, bad).is_err());
            let seg = CubicHermite {
                p0: pts[0],
                m0: pts[1],
                p1: pts[2],
                m1: pts[3],
            };
            assert!(seg.eval(bad).is_err() && seg.derivative(bad).is_err());
            let mut broken = pts.clone();
            broken[2].y = bad;
            assert!(Bezier::new(broken.clone()).is_err());
            assert!(UniformBSpline::new(broken.clone()).is_err());
            assert!(CatmullRom::new(broken).is_err());
        }
        // and the finite ones still evaluate: the Bézier starts and ends at its end points
        assert_eq!(bezier.eval(0.0).unwrap(), pts[0]);
        assert_eq!(bezier.eval(1.0).unwrap(), pts[4]);
    }

    #[test]
    fn custom_basis_any_dimension() {
        let b = FnBasis::<f64>::new(vec![Box::new(|l| 1.0 - l * l), Box::new(|l| l * l)]);
        assert_eq!(weights(&b, 0.5).unwrap(), vec![0.75, 0.25]);
        let v = [DVec3::ZERO, DVec3::new(4.0, 8.0, -4.0)];
        assert_eq!(
            interpolate(&v, &b, 0.5).unwrap(),
            DVec3::new(1.0, 2.0, -1.0)
        );
    }
}
