//! One spring's numbers (Skript 8.1.4): its rest length l₀, its length l(t) and the force
//! F = k (l(t) − l₀) along it, with the damping term k_d d̂·(v_b − v_a) cgar adds, on each end.

use cgar_math::Real;

use super::{Cloth, OFFSETS, SpringFamily};
use crate::error::{Result, SimError};

/// What one spring does now ([`Cloth::spring`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SpringReading<S> {
    /// Its family (and so its stiffness k).
    pub family: SpringFamily,
    /// The particles it joins, a before b in grid order.
    pub ends: (usize, usize),
    /// k in N/m.
    pub stiffness: S,
    /// l₀ in m: the distance at construction.
    pub rest_length: S,
    /// l(t) in m.
    pub length: S,
    /// k (l(t) − l₀) in N (positive: stretched, pulling the ends together).
    pub elastic: S,
    /// k_d d̂·(v_b − v_a) in N (d̂ the unit vector from a to b).
    pub damping: S,
    /// The force on a, d̂ (elastic + damping), N; b feels the opposite.
    pub force_on_a: [S; 3],
}

impl<S: Real> Cloth<S> {
    /// The spring between particles `a` and `b` (either order). An error when they are not
    /// joined by one.
    pub fn spring(&self, a: usize, b: usize) -> Result<SpringReading<S>> {
        self.check_index(a)?;
        self.check_index(b)?;
        let (a, b) = (a.min(b), a.max(b));
        let (ra, ca) = (a / self.nx, (a % self.nx) as isize);
        let (rb, cb) = (b / self.nx, (b % self.nx) as isize);
        let found = OFFSETS
            .iter()
            .enumerate()
            .find(|(_, (dr, dc, _))| rb == ra + dr && cb == ca + dc);
        let Some((o, &(_, _, family))) = found else {
            return Err(SimError::InvalidParameter {
                name: "spring",
                value: b as f64,
                reason: "these two particles are not joined by a spring",
            });
        };
        let p = &self.params;
        let stiffness = match family {
            SpringFamily::Structural => p.k_structural,
            SpringFamily::Shear => p.k_shear,
            SpringFamily::Bend => p.k_bend,
        };
        let d: [S; 3] = std::array::from_fn(|c| self.x[c][b] - self.x[c][a]);
        let length = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
        let inv = if length > S::ZERO {
            S::ONE / length
        } else {
            S::ZERO
        };
        let n: [S; 3] = d.map(|x| x * inv);
        let dv = (0..3).fold(S::ZERO, |s, c| s + (self.v[c][b] - self.v[c][a]) * n[c]);
        let rest_length = self.rest[o][a];
        let elastic = stiffness * (length - rest_length);
        let damping = p.spring_damping * dv;
        Ok(SpringReading {
            family,
            ends: (a, b),
            stiffness,
            rest_length,
            length,
            elastic,
            damping,
            force_on_a: n.map(|x| x * (elastic + damping)),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cloth::{ClothParams, GridPlane};

    /// A 3×3 cloth, spacing 0.1 m, k = 1000 N/m: particle 1 pulled from x = 0.1 to 0.15 stretches
    /// the structural spring 0–1 to 0.15 m, so F = 1000·0.05 = 50 N, pulling 0 towards +x; the
    /// bend spring 0–2 (l₀ = 0.2 m) joins two particles that did not move; the shear spring 1–3 (row 1, column 0, at
    /// (0, −0.1, 0) on the vertical grid) is √(0.15² + 0.1²) long, l₀ = √0.02.
    #[test]
    fn a_stretched_spring_by_hand() {
        let mut cloth = Cloth::<f64>::grid(3, 3)
            .spacing(0.1)
            .plane(GridPlane::Vertical)
            .build()
            .unwrap();
        let p1 = cloth.position(1, 0);
        cloth.set_position(1, [p1[0] + 0.05, p1[1], p1[2]]).unwrap();
        let s = cloth.spring(1, 0).unwrap();
        assert_eq!((s.family, s.ends), (SpringFamily::Structural, (0, 1)));
        assert!((s.rest_length - 0.1).abs() < 1e-12 && (s.length - 0.15).abs() < 1e-12);
        assert!((s.elastic - 50.0).abs() < 1e-9 && s.damping == 0.0);
        assert!((s.force_on_a[0] - 50.0).abs() < 1e-9);
        assert!(s.force_on_a[1].abs() < 1e-12 && s.force_on_a[2].abs() < 1e-12);
        let bend = cloth.spring(0, 2).unwrap();
        assert_eq!(bend.family, SpringFamily::Bend);
        assert!((bend.rest_length - 0.2).abs() < 1e-12 && bend.elastic.abs() < 1e-9);
        // the diagonal from particle 1 to particle 3 (row 1, column 0)
        let shear = cloth.spring(1, 3).unwrap();
        assert_eq!(shear.family, SpringFamily::Shear);
        let want = (0.15f64 * 0.15 + 0.1 * 0.1).sqrt();
        assert!((shear.length - want).abs() < 1e-12, "{}", shear.length);
        assert!((shear.rest_length - 0.02f64.sqrt()).abs() < 1e-12);
        assert!(
            cloth.spring(0, 4 + 4).is_err(),
            "0 and 8 are not neighbours"
        );
        // the step's own force pass agrees: particle 0's only stretched spring is 0–1, so one
        // explicit Euler step without gravity gives it v = Δt·50 N / m along +x
        cloth.params.gravity = [0.0; 3];
        cloth.params.integrator = crate::cloth::ClothIntegrator::ExplicitEuler;
        let dt = 1e-4;
        cloth.step(dt).unwrap();
        let v = cloth.velocities();
        let m = 0.1; // the builder's default particle mass, kg
        assert!((v[0][0] - dt * 50.0 / m).abs() < 1e-9, "v = {}", v[0][0]);
        assert!(cloth.spring(0, 99).is_err());
    }

    /// One structural spring read by hand: ends at (1, 2, 3) and (3, 5, 9) (d = (2, 3, 6), so
    /// l = 7 and every component counts), velocities (1, 0, 0) and (0, 2, 1) (relative velocity
    /// along d̂ = (−2 + 6 + 6)/7 = 10/7), k = 100 N/m, k_d = 2 N·s/m, l₀ = 0.5 m from the build:
    /// elastic 100·6.5 = 650 N, damping 20/7 N, the force on a along d̂. Two ends at one point
    /// read a zero, finite force.
    #[test]
    fn a_spring_reads_its_length_and_forces_by_hand() {
        let params = ClothParams {
            k_structural: 100.0,
            spring_damping: 2.0,
            ..ClothParams::default()
        };
        let mut c = Cloth::<f64>::grid(2, 2)
            .spacing(0.5)
            .params(params)
            .build()
            .unwrap();
        for (k, (xa, xb, va, vb)) in [
            (1.0, 3.0, 1.0, 0.0),
            (2.0, 5.0, 0.0, 2.0),
            (3.0, 9.0, 0.0, 1.0),
        ]
        .into_iter()
        .enumerate()
        {
            c.x[k][0] = xa;
            c.x[k][1] = xb;
            c.v[k][0] = va;
            c.v[k][1] = vb;
        }
        let r = c.spring(1, 0).unwrap();
        assert_eq!(r.ends, (0, 1));
        assert_eq!((r.stiffness, r.rest_length), (100.0, 0.5));
        assert!((r.length - 7.0).abs() < 1e-12, "{r:?}");
        assert!((r.elastic - 650.0).abs() < 1e-9, "{r:?}");
        assert!((r.damping - 20.0 / 7.0).abs() < 1e-12, "{r:?}");
        let f = 650.0 + 20.0 / 7.0;
        for (got, dk) in r.force_on_a.iter().zip([2.0, 3.0, 6.0]) {
            assert!((got - f * dk / 7.0).abs() < 1e-9, "{r:?}");
        }
        for k in 0..3 {
            c.x[k][1] = c.x[k][0];
        }
        let r = c.spring(0, 1).unwrap();
        assert_eq!((r.length, r.damping), (0.0, 0.0));
        assert!(r.force_on_a.iter().all(|x| *x == 0.0), "{r:?}");
    }
}
