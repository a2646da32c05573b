use super::check_parameter;
use crate::error::{MathError, Result};
use crate::real::{Real, Vector};

/// A uniform cubic B-spline over control points P₀ … P_{n−1} (n ≥ 4): n − 3 segments, each a
/// blend of four neighbouring points with the weights
/// ((1 − t)³, 3t³ − 6t² + 4, −3t³ + 3t² + 3t + 1, t³) / 6. It is C² and approximates (does not
/// pass through) its control points. The parameter u runs over [0, n − 3].
#[derive(Debug, Clone, PartialEq)]
pub struct UniformBSpline<V: Vector> {
    control: Vec<V>,
}

impl<V: Vector> UniformBSpline<V> {
    /// A spline from at least four finite control points.
    pub fn new(control: Vec<V>) -> Result<Self> {
        if control.len() < 4 {
            return Err(MathError::DimensionMismatch {
                operation: "UniformBSpline::new",
                expected: "at least 4 control points".into(),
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

    /// The largest parameter, n − 3.
    pub fn max_parameter(&self) -> V::Scalar {
        V::Scalar::from_f64((self.control.len() - 3) as f64)
    }

    /// The four basis weights at local parameter t ∈ [0, 1].
    pub fn basis(t: V::Scalar) -> [V::Scalar; 4] {
        let c = |x: f64| V::Scalar::from_f64(x);
        let t2 = t * t;
        let t3 = t2 * t;
        let s = V::Scalar::ONE - t;
        let sixth = c(1.0 / 6.0);
        [
            s * s * s * sixth,
            (c(3.0) * t3 - c(6.0) * t2 + c(4.0)) * sixth,
            (c(-3.0) * t3 + c(3.0) * t2 + c(3.0) * t + V::Scalar::ONE) * sixth,
            t3 * sixth,
        ]
    }

    fn basis_derivative(t: V::Scalar) -> [V::Scalar; 4] {
        let c = |x: f64| V::Scalar::from_f64(x);
        let t2 = t * t;
        let s = V::Scalar::ONE - t;
        let half = c(0.5);
        [
            -(s * s) * half,
            (c(3.0) * t2 - c(4.0) * t) * half,
            (c(-3.0) * t2 + c(2.0) * t + V::Scalar::ONE) * half,
            t2 * half,
        ]
    }

    fn locate(&self, u: V::Scalar) -> Result<(usize, V::Scalar)> {
        check_parameter(u)?;
        let u = u.max(V::Scalar::ZERO).min(self.max_parameter());
        let i = (u.to_f64().floor() as usize).min(self.control.len() - 4);
        Ok((i, u - V::Scalar::from_f64(i as f64)))
    }

    /// The point at u ∈ [0, n − 3] (clamped).
    pub fn eval(&self, u: V::Scalar) -> Result<V> {
        let (i, t) = self.locate(u)?;
        let w = Self::basis(t);
        Ok((0..4).fold(V::ZERO, |acc, k| acc + self.control[i + k] * w[k]))
    }

    /// The derivative dP/du.
    pub fn derivative(&self, u: V::Scalar) -> Result<V> {
        let (i, t) = self.locate(u)?;
        let w = Self::basis_derivative(t);
        Ok((0..4).fold(V::ZERO, |acc, k| acc + self.control[i + k] * w[k]))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec2;

    #[test]
    fn partition_of_unity_continuity_and_derivative() {
        for t in [0.0, 0.25, 0.5, 1.0] {
            let s: f64 = UniformBSpline::<DVec2>::basis(t).iter().sum();
            assert!((s - 1.0).abs() < 1e-12);
        }
        let pts: Vec<DVec2> = (0..6)
            .map(|i| DVec2::new(i as f64, ((i * 7) % 4) as f64))
            .collect();
        let s = UniformBSpline::new(pts).unwrap();
        // C0/C1 at the joint u = 1
        let (a, b) = (s.eval(1.0 - 1e-9).unwrap(), s.eval(1.0).unwrap());
        assert!((a - b).length() < 1e-6);
        let h = 1e-6;
        for u in [0.3, 1.0, 2.5] {
            let fd = (s.eval(u + h).unwrap() - s.eval(u - h).unwrap()) / (2.0 * h);
            assert!((fd - s.derivative(u).unwrap()).length() < 1e-5);
        }
        assert!(UniformBSpline::new(vec![DVec2::ZERO; 3]).is_err());
    }

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-12
    }

    /// The weights by hand: t = 0 gives (1, 4, 1, 0)/6, t = 1 gives (0, 1, 4, 1)/6, t = ½
    /// gives (1, 23, 23, 1)/48 (e.g. (3/8 − 3/2 + 4)/6 = 23/48); their derivatives
    /// (−½, 0, ½, 0), (0, −½, 0, ½) and (−1, −5, 5, 1)/8.
    #[test]
    fn basis_and_its_derivative_by_hand() {
        type S = UniformBSpline<DVec2>;
        for (t, want, dwant) in [
            (
                0.0,
                [1.0, 4.0, 1.0, 0.0].map(|w| w / 6.0),
                [-0.5, 0.0, 0.5, 0.0],
            ),
            (
                1.0,
                [0.0, 1.0, 4.0, 1.0].map(|w| w / 6.0),
                [0.0, -0.5, 0.0, 0.5],
            ),
            (
                0.5,
                [1.0, 23.0, 23.0, 1.0].map(|w| w / 48.0),
                [-1.0, -5.0, 5.0, 1.0].map(|w| w / 8.0),
            ),
        ] {
            let (got, dgot) = (S::basis(t), S::basis_derivative(t));
            for k in 0..4 {
                assert!(close(got[k], want[k]), "t = {t}: w{k} = {}", got[k]);
                assert!(close(dgot[k], dwant[k]), "t = {t}: w{k}' = {}", dgot[k]);
            }
        }
    }

    /// A uniform cubic B-spline reproduces straight lines and turns x² into x² + ⅓: with
    /// Pᵢ = (i, i²) the point at u is (u + 1, (u + 1)² + ⅓) and dP/du = (1, 2(u + 1)), e.g.
    /// at a joint ((x − 1)² + 4x² + (x + 1)²)/6 = x² + ⅓. Outside [0, n − 3] u is clamped.
    #[test]
    fn lines_and_parabolas_by_hand_with_clamping() {
        let pts: Vec<DVec2> = (0..7)
            .map(|i| DVec2::new(i as f64, (i * i) as f64))
            .collect();
        let s = UniformBSpline::new(pts).unwrap();
        assert_eq!(s.max_parameter(), 4.0);
        for u in [0.0, 0.3, 1.0, 1.75, 2.5, 3.999, 4.0] {
            let x = u + 1.0;
            let p = s.eval(u).unwrap();
            assert!(
                close(p.x, x) && (p.y - (x * x + 1.0 / 3.0)).abs() < 1e-9,
                "{u}: {p}"
            );
            let d = s.derivative(u).unwrap();
            assert!(close(d.x, 1.0) && (d.y - 2.0 * x).abs() < 1e-9, "{u}: {d}");
        }
        for (outside, inside) in [(-2.0, 0.0), (9.5, 4.0)] {
            assert_eq!(s.eval(outside).unwrap(), s.eval(inside).unwrap());
            assert_eq!(
                s.derivative(outside).unwrap(),
                s.derivative(inside).unwrap()
            );
        }
        assert!(s.eval(f64::NAN).is_err() && s.derivative(f64::INFINITY).is_err());
        // polynomials are the same on every segment: a bump on the last point shows which
        // segment is used, (1, 23, 23, 1)/48 at u = 3.5 and (1, 4, 1)/6 at u = 4
        let mut bump: Vec<DVec2> = (0..7).map(|i| DVec2::new(i as f64, 0.0)).collect();
        bump[6].y = 6.0;
        let s = UniformBSpline::new(bump).unwrap();
        assert!(close(s.eval(3.5).unwrap().y, 6.0 / 48.0));
        assert!(close(s.eval(4.0).unwrap().y, 1.0));
    }

    #[test]
    fn bad_control_points_are_refused() {
        assert!(matches!(
            UniformBSpline::new(vec![DVec2::ZERO; 3]),
            Err(MathError::DimensionMismatch { .. })
        ));
        let mut pts = vec![DVec2::ONE; 4];
        assert!(UniformBSpline::new(pts.clone()).is_ok());
        pts[2].y = f64::NAN;
        assert!(matches!(
            UniformBSpline::new(pts),
            Err(MathError::NonFinite { .. })
        ));
    }
}
