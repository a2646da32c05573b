use super::{BasisFunctions, check_parameter};
use crate::error::{MathError, Result};
use crate::real::{Real, Vector};

fn binomial(n: usize, k: usize) -> f64 {
    (0..k).fold(1.0, |acc, i| acc * (n - i) as f64 / (i + 1) as f64)
}

fn powi<S: Real>(x: S, n: usize) -> S {
    (0..n).fold(S::ONE, |acc, _| acc * x)
}

/// The Bernstein polynomial B_{i,n}(λ) = C(n, i) λⁱ (1 − λ)ⁿ⁻ⁱ (zero for i > n).
pub fn bernstein<S: Real>(n: usize, i: usize, lambda: S) -> S {
    if i > n {
        return S::ZERO;
    }
    S::from_f64(binomial(n, i)) * powi(lambda, i) * powi(S::ONE - lambda, n - i)
}

/// The n + 1 Bernstein polynomials of degree n: a partition of unity on [0, 1].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct BernsteinBasis {
    /// The degree n.
    pub degree: usize,
}

impl<S: Real> BasisFunctions<S> for BernsteinBasis {
    fn count(&self) -> usize {
        self.degree + 1
    }
    fn eval(&self, i: usize, lambda: S) -> Option<S> {
        (i <= self.degree).then(|| bernstein(self.degree, i, lambda))
    }
}

/// A Bézier curve of degree n = (number of control points − 1) over λ ∈ [0, 1].
#[derive(Debug, Clone, PartialEq)]
pub struct Bezier<V: Vector> {
    control: Vec<V>,
}

impl<V: Vector> Bezier<V> {
    /// A curve from at least two finite control points.
    pub fn new(control: Vec<V>) -> Result<Self> {
        if control.len() < 2 {
            return Err(MathError::DimensionMismatch {
                operation: "Bezier::new",
                expected: "at least 2 control points".into(),
                found: format!("{}", control.len()),
            });
        }
        if control.iter().any(|p| !p.is_finite()) {
            return Err(MathError::NonFinite {
                what: "control point",
            });
        }
        Ok(Self { control })
    }

    /// The control points.
    pub fn control_points(&self) -> &[V] {
        &self.control
    }

    /// The degree n.
    pub fn degree(&self) -> usize {
        self.control.len() - 1
    }

    /// The point at λ by de Casteljau's algorithm: repeated linear interpolation, numerically
    /// the most stable evaluation.
    pub fn eval(&self, lambda: V::Scalar) -> Result<V> {
        check_parameter(lambda)?;
        let mut pts = self.control.clone();
        let one_minus = V::Scalar::ONE - lambda;
        for level in (1..pts.len()).rev() {
            for i in 0..level {
                pts[i] = pts[i] * one_minus + pts[i + 1] * lambda;
            }
        }
        Ok(pts[0])
    }

    /// The point at λ as Σ Pᵢ B_{i,n}(λ) (the basis-function form of Skript 4.1).
    pub fn eval_bernstein(&self, lambda: V::Scalar) -> Result<V> {
        super::interpolate(
            &self.control,
            &BernsteinBasis {
                degree: self.degree(),
            },
            lambda,
        )
    }

    /// The derivative dP/dλ = n Σ (P_{i+1} − Pᵢ) B_{i,n−1}(λ).
    pub fn derivative(&self, lambda: V::Scalar) -> Result<V> {
        check_parameter(lambda)?;
        let n = self.degree();
        let mut acc = V::ZERO;
        for i in 0..n {
            acc = acc + (self.control[i + 1] - self.control[i]) * bernstein(n - 1, i, lambda);
        }
        Ok(acc * V::Scalar::from_f64(n as f64))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec2;
    use proptest::prelude::*;

    #[test]
    fn control_points_are_kept_as_given() {
        let pts = vec![DVec2::ZERO, DVec2::new(1.0, 2.0), DVec2::new(3.0, 0.0)];
        let b = Bezier::new(pts.clone()).unwrap();
        assert_eq!(b.control_points(), pts.as_slice());
    }

    #[test]
    fn endpoints_and_partition_of_unity() {
        let b = Bezier::new(vec![
            DVec2::ZERO,
            DVec2::new(1.0, 2.0),
            DVec2::new(3.0, 2.0),
            DVec2::new(4.0, 0.0),
        ])
        .unwrap();
        assert_eq!(b.eval(0.0).unwrap(), DVec2::ZERO);
        assert_eq!(b.eval(1.0).unwrap(), DVec2::new(4.0, 0.0));
        // tangent at the ends points to the neighbouring control point: n (P1 − P0)
        assert!((b.derivative(0.0).unwrap() - DVec2::new(3.0, 6.0)).length() < 1e-12);
        for l in [0.0, 0.2, 0.7, 1.0] {
            let s: f64 = (0..=5).map(|i| bernstein(5, i, l)).sum();
            assert!((s - 1.0).abs() < 1e-12);
        }
        assert!(Bezier::new(vec![DVec2::ZERO]).is_err());
    }

    proptest! {
        #[test]
        fn de_casteljau_equals_bernstein(pts in prop::collection::vec(prop::array::uniform2(-5f64..5.0), 2..8),
                                         l in 0f64..1.0) {
            let b = Bezier::new(pts.into_iter().map(DVec2::from).collect()).unwrap();
            prop_assert!((b.eval(l).unwrap() - b.eval_bernstein(l).unwrap()).length() < 1e-9);
            let h = 1e-6;
            let fd = (b.eval(l + h).unwrap() - b.eval(l - h).unwrap()) / (2.0 * h);
            prop_assert!((fd - b.derivative(l).unwrap()).length() < 1e-5);
        }
    }
}
