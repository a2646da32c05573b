use super::{BasisFunctions, check_parameter};
use crate::error::{MathError, Result};
use crate::real::{Real, Vector};

/// The cubic Hermite basis on [0, 1]: h₀₀ = 2λ³ − 3λ² + 1 (p₀), h₁₀ = λ³ − 2λ² + λ (m₀),
/// h₀₁ = −2λ³ + 3λ² (p₁), h₁₁ = λ³ − λ² (m₁), in that order.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct HermiteBasis;

impl HermiteBasis {
    fn values<S: Real>(l: S) -> [S; 4] {
        let c = |x: f64| S::from_f64(x);
        let l2 = l * l;
        let l3 = l2 * l;
        [
            c(2.0) * l3 - c(3.0) * l2 + S::ONE,
            l3 - c(2.0) * l2 + l,
            c(-2.0) * l3 + c(3.0) * l2,
            l3 - l2,
        ]
    }

    fn derivatives<S: Real>(l: S) -> [S; 4] {
        let c = |x: f64| S::from_f64(x);
        let l2 = l * l;
        [
            c(6.0) * l2 - c(6.0) * l,
            c(3.0) * l2 - c(4.0) * l + S::ONE,
            c(-6.0) * l2 + c(6.0) * l,
            c(3.0) * l2 - c(2.0) * l,
        ]
    }
}

impl<S: Real> BasisFunctions<S> for HermiteBasis {
    fn count(&self) -> usize {
        4
    }
    fn eval(&self, i: usize, lambda: S) -> Option<S> {
        Self::values(lambda).get(i).copied()
    }
}

/// One cubic Hermite segment from p₀ (tangent m₀) to p₁ (tangent m₁), λ ∈ [0, 1].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CubicHermite<V: Vector> {
    /// Start point.
    pub p0: V,
    /// Tangent at the start.
    pub m0: V,
    /// End point.
    pub p1: V,
    /// Tangent at the end.
    pub m1: V,
}

impl<V: Vector> CubicHermite<V> {
    /// The point at λ.
    pub fn eval(&self, lambda: V::Scalar) -> Result<V> {
        check_parameter(lambda)?;
        let h = HermiteBasis::values(lambda);
        Ok(self.p0 * h[0] + self.m0 * h[1] + self.p1 * h[2] + self.m1 * h[3])
    }

    /// The derivative at λ.
    pub fn derivative(&self, lambda: V::Scalar) -> Result<V> {
        check_parameter(lambda)?;
        let h = HermiteBasis::derivatives(lambda);
        Ok(self.p0 * h[0] + self.m0 * h[1] + self.p1 * h[2] + self.m1 * h[3])
    }
}

/// A uniform Catmull-Rom spline through all its points: Hermite segments with tangents
/// mᵢ = (P_{i+1} − P_{i−1}) / 2 (one-sided at the ends). The parameter u runs over
/// [0, n − 1]; u = i lands exactly on Pᵢ.
#[derive(Debug, Clone, PartialEq)]
pub struct CatmullRom<V: Vector> {
    points: Vec<V>,
}

impl<V: Vector> CatmullRom<V> {
    /// A spline through at least two finite points.
    pub fn new(points: Vec<V>) -> Result<Self> {
        if points.len() < 2 {
            return Err(MathError::DimensionMismatch {
                operation: "CatmullRom::new",
                expected: "at least 2 points".into(),
                found: format!("{}", points.len()),
            });
        }
        if points.iter().any(|p| !p.is_finite()) {
            return Err(MathError::NonFinite {
                what: "spline point",
            });
        }
        Ok(Self { points })
    }

    /// The points interpolated.
    pub fn points(&self) -> &[V] {
        &self.points
    }

    /// The largest parameter, n − 1.
    pub fn max_parameter(&self) -> V::Scalar {
        V::Scalar::from_f64((self.points.len() - 1) as f64)
    }

    fn tangent(&self, i: usize) -> V {
        let n = self.points.len();
        let half = V::Scalar::from_f64(0.5);
        if i == 0 {
            self.points[1] - self.points[0]
        } else if i == n - 1 {
            self.points[n - 1] - self.points[n - 2]
        } else {
            (self.points[i + 1] - self.points[i - 1]) * half
        }
    }

    fn segment(&self, u: V::Scalar) -> Result<(CubicHermite<V>, V::Scalar)> {
        check_parameter(u)?;
        let n = self.points.len();
        let u = u.max(V::Scalar::ZERO).min(self.max_parameter());
        let i = (u.to_f64().floor() as usize).min(n - 2);
        let local = u - V::Scalar::from_f64(i as f64);
        Ok((
            CubicHermite {
                p0: self.points[i],
                m0: self.tangent(i),
                p1: self.points[i + 1],
                m1: self.tangent(i + 1),
            },
            local,
        ))
    }

    /// The point at u ∈ [0, n − 1] (clamped).
    pub fn eval(&self, u: V::Scalar) -> Result<V> {
        let (seg, l) = self.segment(u)?;
        seg.eval(l)
    }

    /// The derivative dP/du.
    pub fn derivative(&self, u: V::Scalar) -> Result<V> {
        let (seg, l) = self.segment(u)?;
        seg.derivative(l)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec2;

    #[test]
    fn hermite_matches_end_conditions() {
        let h = CubicHermite {
            p0: Vec2::ZERO,
            m0: Vec2::X,
            p1: Vec2::ONE,
            m1: Vec2::Y,
        };
        assert_eq!(h.eval(0.0).unwrap(), Vec2::ZERO);
        assert_eq!(h.eval(1.0).unwrap(), Vec2::ONE);
        assert_eq!(h.derivative(0.0).unwrap(), Vec2::X);
        assert_eq!(h.derivative(1.0).unwrap(), Vec2::Y);
        let w: f32 = (0..4)
            .map(|i| HermiteBasis.eval(i, 0.3f32).unwrap())
            .take(1)
            .sum::<f32>()
            + HermiteBasis.eval(2, 0.3f32).unwrap();
        assert!((w - 1.0).abs() < 1e-6); // h00 + h01 = 1
    }

    #[test]
    fn catmull_rom_interpolates_and_is_c1() {
        let pts = vec![
            Vec2::ZERO,
            Vec2::new(1.0, 2.0),
            Vec2::new(3.0, 3.0),
            Vec2::new(4.0, 0.0),
        ];
        let c = CatmullRom::new(pts.clone()).unwrap();
        for (i, p) in pts.iter().enumerate() {
            assert!((c.eval(i as f32).unwrap() - *p).length() < 1e-6);
        }
        let left = c.derivative(1.0 - 1e-4).unwrap();
        let right = c.derivative(1.0).unwrap();
        assert!((left - right).length() < 1e-2);
        assert!(CatmullRom::new(vec![Vec2::ZERO]).is_err());
    }

    /// The basis and its derivative by hand: at λ = ½, h = (½, ⅛, ½, −⅛) (e.g. h₁₀ = ⅛ − ½ + ½)
    /// and h' = (−3/2, −¼, 3/2, −¼) (h₁₀' = ¾ − 2 + 1); at λ = 0 and 1 the derivatives pick m₀
    /// and m₁ alone. Four functions, none beyond.
    #[test]
    fn hermite_basis_and_derivatives_by_hand() {
        let basis = HermiteBasis::values(0.5f64);
        for (got, want) in basis.iter().zip([0.5, 0.125, 0.5, -0.125]) {
            assert!((got - want).abs() < 1e-15, "{basis:?}");
        }
        for (l, want) in [
            (0.5, [-1.5, -0.25, 1.5, -0.25]),
            (0.0, [0.0, 1.0, 0.0, 0.0]),
            (1.0, [0.0, 0.0, 0.0, 1.0]),
        ] {
            let d = HermiteBasis::derivatives(l);
            for (got, want) in d.iter().zip(want) {
                assert!((got - want).abs() < 1e-15, "λ = {l}: {d:?}");
            }
        }
        assert_eq!(BasisFunctions::<f64>::count(&HermiteBasis), 4);
        assert_eq!(HermiteBasis.eval(3, 0.5f64), Some(-0.125));
        assert_eq!(HermiteBasis.eval(4, 0.5f64), None);
    }

    /// One segment by hand at λ = ½ with p₀ = 0, m₀ = (1, 2), p₁ = (3, 1), m₁ = (−1, 3):
    /// ½p₀ + ⅛m₀ + ½p₁ − ⅛m₁ = (1.75, 0.375) and −3/2 p₀ − ¼m₀ + 3/2 p₁ − ¼m₁ = (4.5, 0.25).
    #[test]
    fn a_hermite_segment_by_hand() {
        use glam::DVec2;
        let h = CubicHermite {
            p0: DVec2::ZERO,
            m0: DVec2::new(1.0, 2.0),
            p1: DVec2::new(3.0, 1.0),
            m1: DVec2::new(-1.0, 3.0),
        };
        assert!((h.eval(0.5).unwrap() - DVec2::new(1.75, 0.375)).length() < 1e-15);
        assert!((h.derivative(0.5).unwrap() - DVec2::new(4.5, 0.25)).length() < 1e-15);
        assert!(h.eval(f64::NAN).is_err() && h.derivative(f64::NAN).is_err());
    }

    /// The tangents by hand: one-sided at the ends (P₁ − P₀, Pₙ₋₁ − Pₙ₋₂), central inside
    /// ((Pᵢ₊₁ − Pᵢ₋₁)/2); each is dP/du at its point. u runs over [0, n − 1], clamped.
    #[test]
    fn catmull_rom_tangents_and_range_by_hand() {
        use glam::DVec2;
        // away from the origin, so that no tangent is a sum in disguise
        let pts = vec![
            DVec2::new(1.0, 1.0),
            DVec2::new(2.0, 3.0),
            DVec2::new(4.0, 4.0),
            DVec2::new(5.0, 2.0),
            DVec2::new(7.0, 1.0),
        ];
        let c = CatmullRom::new(pts.clone()).unwrap();
        assert_eq!(c.points(), &pts[..]);
        assert_eq!(c.max_parameter(), 4.0);
        for (u, want) in [
            (0.0, DVec2::new(1.0, 2.0)),
            (1.0, DVec2::new(1.5, 1.5)),
            (2.0, DVec2::new(1.5, -0.5)),
            (3.0, DVec2::new(1.5, -1.5)),
            (4.0, DVec2::new(2.0, -1.0)),
        ] {
            let got = c.derivative(u).unwrap();
            assert!((got - want).length() < 1e-12, "u = {u}: {got}");
            assert!((c.eval(u).unwrap() - pts[u as usize]).length() < 1e-12);
        }
        assert_eq!(c.eval(-3.0).unwrap(), pts[0]);
        assert_eq!(c.eval(7.5).unwrap(), pts[4]);
        assert_eq!(c.derivative(7.5).unwrap(), DVec2::new(2.0, -1.0));
    }
}
