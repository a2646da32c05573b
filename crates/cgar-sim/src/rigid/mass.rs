//! A body as point masses (Skript 8.2): its mass Σ mᵢ, centre of mass p₀ = Σ mᵢ rᵢ / Σ mᵢ
//! (the script prints Σ mᵢ rᵢ / n, `lecture_notes` 6) and moment of inertia about p₀,
//! I = Σ mᵢ |rᵢ − p₀|² — the sums the script's integrals ∫ρ r dV and ∫ρ r² dV approximate.

use glam::DVec2;

use crate::error::{Result, SimError, positive};

/// Mass, centre of mass and moment of inertia of a set of point masses.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassProperties {
    /// m = Σ mᵢ in kg.
    pub mass: f64,
    /// p₀ = Σ mᵢ rᵢ / Σ mᵢ in m, in the frame the points were given in.
    pub center_of_mass: DVec2,
    /// I = Σ mᵢ |rᵢ − p₀|² about p₀, in kg·m².
    pub inertia: f64,
}

/// The mass properties of point masses `(mᵢ, rᵢ)`. Fails for no points, a mass that is not
/// positive and finite, or a non-finite position.
///
/// ```
/// use cgar_sim::rigid::point_masses;
/// use glam::DVec2;
///
/// // 1 kg at x = 0 and 3 kg at x = 2: p₀ = 6/4 = 1.5, I = 1·1.5² + 3·0.5² = 3
/// let m = point_masses(&[(1.0, DVec2::ZERO), (3.0, DVec2::new(2.0, 0.0))])?;
/// assert_eq!((m.mass, m.center_of_mass, m.inertia), (4.0, DVec2::new(1.5, 0.0), 3.0));
/// # Ok::<(), cgar_sim::SimError>(())
/// ```
pub fn point_masses(points: &[(f64, DVec2)]) -> Result<MassProperties> {
    if points.is_empty() {
        return Err(SimError::InvalidParameter {
            name: "point masses",
            value: 0.0,
            reason: "a body needs at least one point mass",
        });
    }
    let mut mass = 0.0;
    let mut moment = DVec2::ZERO;
    for &(m, r) in points {
        positive("point mass", m)?;
        if !r.is_finite() {
            return Err(SimError::InvalidParameter {
                name: "point mass position",
                value: f64::NAN,
                reason: "must be finite",
            });
        }
        mass += m;
        moment += m * r;
    }
    let center_of_mass = moment / mass;
    let inertia = points
        .iter()
        .map(|&(m, r)| m * (r - center_of_mass).length_squared())
        .sum();
    Ok(MassProperties {
        mass,
        center_of_mass,
        inertia,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rigid::Shape;

    /// A b×h rectangle as n×n equal masses at the cell centres: the centre of mass is the
    /// middle, and I = m (b² + h²)(1 − 1/n²)/12 exactly (the variance of n equally spaced
    /// midpoints over a length L is L²(1 − 1/n²)/12), which tends to the closed form of
    /// Skript 8.2, m (b² + h²)/12, that `Shape::Rectangle` uses.
    #[test]
    fn a_grid_of_points_tends_to_the_rectangle() {
        let (m, b, h) = (2.0, 1.5, 0.4);
        let closed = Shape::Rectangle {
            width: b,
            height: h,
        }
        .inertia(m);
        assert!((closed - m * (b * b + h * h) / 12.0).abs() < 1e-12);
        for n in [1usize, 2, 5, 40] {
            let mut pts = Vec::new();
            for i in 0..n {
                for j in 0..n {
                    let x = (i as f64 + 0.5) / n as f64 * b - b / 2.0 + 3.0;
                    let y = (j as f64 + 0.5) / n as f64 * h - h / 2.0 - 1.0;
                    pts.push((m / (n * n) as f64, DVec2::new(x, y)));
                }
            }
            let p = point_masses(&pts).unwrap();
            assert!((p.mass - m).abs() < 1e-12);
            assert!((p.center_of_mass - DVec2::new(3.0, -1.0)).length() < 1e-12);
            let want = closed * (1.0 - 1.0 / (n * n) as f64);
            assert!((p.inertia - want).abs() < 1e-12, "n = {n}: {}", p.inertia);
        }
    }

    /// Unequal masses by hand: 1 kg at (0, 0), 2 kg at (3, 0), 1 kg at (0, 4): p₀ = (6, 4)/4 =
    /// (1.5, 1); I = 1·(1.5² + 1) + 2·(1.5² + 1) + 1·(1.5² + 3²) = 3.25 + 6.5 + 11.25 = 21.
    #[test]
    fn unequal_masses_by_hand() {
        let p = point_masses(&[
            (1.0, DVec2::ZERO),
            (2.0, DVec2::new(3.0, 0.0)),
            (1.0, DVec2::new(0.0, 4.0)),
        ])
        .unwrap();
        assert_eq!(p.center_of_mass, DVec2::new(1.5, 1.0));
        assert!((p.inertia - 21.0).abs() < 1e-12);
    }

    #[test]
    fn bad_points_are_errors() {
        assert!(point_masses(&[]).is_err());
        assert!(point_masses(&[(0.0, DVec2::ZERO)]).is_err());
        assert!(point_masses(&[(-1.0, DVec2::ZERO)]).is_err());
        assert!(point_masses(&[(f64::NAN, DVec2::ZERO)]).is_err());
        assert!(point_masses(&[(1.0, DVec2::new(f64::INFINITY, 0.0))]).is_err());
    }
}
