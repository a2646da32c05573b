//! How accurate each integrator is (Skript 8.1.3): one particle under constant forces and
//! linear drag, whose motion has a closed form, integrated with a shrinking Δt; the error at a
//! fixed time falls as Δtᵖ, p the scheme's order — the slope of a log-log plot.
//!
//! The particle is the particle system's ([`crate::particles::Forces`]): acceleration
//! a = g + b + F_wind/m − (c/m)·v. With k = c/m > 0 and the terminal velocity v∞ = a₀/k
//! (a₀ = g + b + F_wind/m),
//! v(t) = v∞ + (v₀ − v∞) e^(−kt), x(t) = x₀ + v∞ t + (v₀ − v∞)(1 − e^(−kt))/k;
//! without drag, x(t) = x₀ + v₀ t + ½ a₀ t² (the limit k → 0, which [`DragParticle::exact`]
//! takes without cancellation). The study runs in `f64` so the orders show down
//! to 1e-12 (the particle system itself is `f32`).

use glam::DVec3;

use crate::error::{Result, SimError};
use crate::integrator::{Integrator, Scratch, SecondOrderSystem, step};

/// A particle under a constant acceleration and linear drag.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DragParticle {
    /// a₀ = g + b + F_wind/m in m/s².
    pub acceleration: DVec3,
    /// k = c/m in 1/s (0: no drag).
    pub drag_rate: f64,
}

impl DragParticle {
    /// The particle of [`crate::particles::Forces`] with mass `mass` kg.
    pub fn from_forces(forces: &crate::particles::Forces, mass: f64) -> Result<Self> {
        crate::error::positive("mass", mass)?;
        let wind = forces.wind.as_dvec3() / mass;
        Ok(Self {
            acceleration: forces.gravity.as_dvec3() + forces.buoyancy.as_dvec3() + wind,
            drag_rate: forces.drag as f64 / mass,
        })
    }

    /// The exact position and velocity at time `t` from `x0`, `v0` at 0, written as
    /// x = x₀ + v₀ t φ₁(kt) + a₀ t² φ₂(kt), v = v₀ e^(−kt) + a₀ t φ₁(kt) with
    /// φ₁(z) = (1 − e^(−z))/z and φ₂(z) = (z − 1 + e^(−z))/z², which stay accurate as k → 0
    /// (φ₁ → 1, φ₂ → ½: the parabola).
    pub fn exact(&self, t: f64, x0: DVec3, v0: DVec3) -> (DVec3, DVec3) {
        let z = self.drag_rate * t;
        let (phi1, phi2) = if z < 0.1 {
            // the series φ₁ = Σ (−z)ⁿ/(n + 1)!, φ₂ = Σ (−z)ⁿ/(n + 2)!, 12 terms
            let (mut p1, mut p2, mut term) = (0.0, 0.0, 1.0);
            for n in 0..12 {
                p1 += term / (n + 1) as f64;
                p2 += term / ((n + 1) * (n + 2)) as f64;
                term *= -z / (n + 1) as f64;
            }
            (p1, p2)
        } else {
            let gone = -(-z).exp_m1();
            (gone / z, (z - gone) / (z * z))
        };
        let a = self.acceleration;
        (
            x0 + v0 * (t * phi1) + a * (t * t * phi2),
            v0 * (-z).exp() + a * (t * phi1),
        )
    }
}

impl SecondOrderSystem<f64> for DragParticle {
    fn dof(&self) -> usize {
        3
    }

    fn acceleration(&self, _t: f64, _q: &[f64], v: &[f64], a: &mut [f64]) {
        for c in 0..3 {
            a[c] = self.acceleration[c] - self.drag_rate * v[c];
        }
    }
}

/// The positions at each step from 0 to `steps`·`dt` with `integrator` (the first is `x0`).
pub fn trace(
    integrator: Integrator,
    particle: &DragParticle,
    x0: DVec3,
    v0: DVec3,
    dt: f64,
    steps: usize,
) -> Result<Vec<DVec3>> {
    check(particle, x0, v0)?;
    let (mut q, mut v) = (x0.to_array().to_vec(), v0.to_array().to_vec());
    let mut scratch = Scratch::default();
    let mut out = Vec::with_capacity(steps + 1);
    out.push(x0);
    for k in 0..steps {
        step(
            integrator,
            particle,
            k as f64 * dt,
            dt,
            &mut q,
            &mut v,
            &mut scratch,
        )?;
        out.push(DVec3::new(q[0], q[1], q[2]));
    }
    Ok(out)
}

/// |x_numeric(T) − x(T)| in m after `steps` steps of Δt = T / `steps`.
pub fn error_at(
    integrator: Integrator,
    particle: &DragParticle,
    x0: DVec3,
    v0: DVec3,
    duration: f64,
    steps: usize,
) -> Result<f64> {
    crate::error::positive("duration", duration)?;
    if steps == 0 {
        return Err(SimError::InvalidParameter {
            name: "steps",
            value: 0.0,
            reason: "needs at least one step",
        });
    }
    let dt = duration / steps as f64;
    let end = *trace(integrator, particle, x0, v0, dt, steps)?
        .last()
        .unwrap_or(&x0);
    Ok((end - particle.exact(duration, x0, v0).0).length())
}

/// (Δt, error at `duration`) for `steps` = 2, 4, 8, … 2^`halvings`.
pub fn convergence(
    integrator: Integrator,
    particle: &DragParticle,
    x0: DVec3,
    v0: DVec3,
    duration: f64,
    halvings: u32,
) -> Result<Vec<(f64, f64)>> {
    (1..=halvings.min(20))
        .map(|k| {
            let steps = 1usize << k;
            let e = error_at(integrator, particle, x0, v0, duration, steps)?;
            Ok((duration / steps as f64, e))
        })
        .collect()
}

/// The least-squares slope of log(error) over log(Δt): the observed order. Points with a zero
/// error (exact up to rounding) are left out; none when fewer than two remain.
pub fn observed_order(points: &[(f64, f64)]) -> Option<f64> {
    let logs: Vec<(f64, f64)> = points
        .iter()
        .filter(|(dt, e)| *dt > 0.0 && *e > 0.0)
        .map(|(dt, e)| (dt.ln(), e.ln()))
        .collect();
    if logs.len() < 2 {
        return None;
    }
    let n = logs.len() as f64;
    let mx = logs.iter().map(|(x, _)| x / n).sum::<f64>();
    // Σ (x − x̄)(y − ȳ) = Σ (x − x̄) y and Σ (x − x̄)² = Σ (x − x̄) x, since Σ (x − x̄) = 0
    let sxy: f64 = logs.iter().map(|(x, y)| (x - mx) * y).sum();
    let sxx: f64 = logs.iter().map(|(x, _)| (x - mx) * x).sum();
    (sxx > 0.0).then(|| sxy / sxx)
}

fn check(particle: &DragParticle, x0: DVec3, v0: DVec3) -> Result<()> {
    let finite = particle.acceleration.is_finite() && x0.is_finite() && v0.is_finite();
    if !finite {
        return Err(SimError::InvalidParameter {
            name: "particle",
            value: f64::NAN,
            reason: "acceleration, start position and velocity must be finite",
        });
    }
    crate::error::non_negative("drag rate", particle.drag_rate)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn falling(k: f64) -> DragParticle {
        DragParticle {
            acceleration: DVec3::new(2.0, -9.81, 0.0),
            drag_rate: k,
        }
    }

    const V0: DVec3 = DVec3::new(0.0, 3.0, 1.0);

    /// Constant acceleration by hand: explicit Euler's positions are
    /// x₀ + v₀T + a Δt² n(n − 1)/2, symplectic Euler's x₀ + v₀T + a Δt² n(n + 1)/2, so their
    /// errors at T are exactly ½|a|TΔt (one short, one long); Verlet and RK4 are exact.
    #[test]
    fn constant_acceleration_by_hand() {
        let p = falling(0.0);
        let a = p.acceleration.length();
        for steps in [4usize, 60, 1000] {
            let want = 0.5 * a * 1.0 / steps as f64;
            for i in [Integrator::ExplicitEuler, Integrator::SymplecticEuler] {
                let e = error_at(i, &p, DVec3::ZERO, V0, 1.0, steps).unwrap();
                assert!((e - want).abs() < 1e-9 * (1.0 + want), "{i:?} {steps}: {e}");
            }
            for i in [Integrator::VelocityVerlet, Integrator::Rk4] {
                let e = error_at(i, &p, DVec3::ZERO, V0, 1.0, steps).unwrap();
                assert!(e < 1e-12, "{i:?} {steps}: {e}");
            }
        }
    }

    /// The closed form with drag against a fine RK4 run, and its limits: v → v∞ = a₀/k, and a
    /// tiny k agrees with the parabola.
    #[test]
    fn the_closed_form_is_right() {
        let p = falling(0.8);
        let fine = trace(Integrator::Rk4, &p, DVec3::ZERO, V0, 1e-3, 2000).unwrap();
        let (x, _) = p.exact(2.0, DVec3::ZERO, V0);
        assert!((fine[2000] - x).length() < 1e-11);
        let (_, v) = p.exact(60.0, DVec3::ZERO, V0);
        assert!((v - p.acceleration / 0.8).length() < 1e-12);
        let (a, _) = falling(1e-12).exact(1.5, DVec3::ZERO, V0);
        let (b, _) = falling(0.0).exact(1.5, DVec3::ZERO, V0);
        assert!((a - b).length() < 1e-9);
    }

    /// With drag the errors fall with each scheme's own order: the observed slopes are 1, 1,
    /// 2 and 4 within 0.1.
    #[test]
    fn each_scheme_shows_its_order() {
        let p = falling(1.5);
        for i in Integrator::ALL {
            let pts = convergence(i, &p, DVec3::ZERO, V0, 1.0, 9).unwrap();
            // the coarsest steps are outside the asymptotic range
            let order = observed_order(&pts[3..]).unwrap();
            assert!(
                (order - i.order() as f64).abs() < 0.1,
                "{i:?}: slope {order}, {pts:?}"
            );
        }
    }

    #[test]
    fn bad_input_is_an_error() {
        let p = falling(1.0);
        assert!(error_at(Integrator::Rk4, &p, DVec3::ZERO, V0, 0.0, 10).is_err());
        assert!(error_at(Integrator::Rk4, &p, DVec3::ZERO, V0, 1.0, 0).is_err());
        // each of acceleration, start and velocity alone, refused by the particle check
        let name = |r: Result<f64>| match r {
            Err(SimError::InvalidParameter { name, .. }) => name,
            other => panic!("{other:?}"),
        };
        let thrown = DragParticle {
            acceleration: DVec3::new(0.0, f64::INFINITY, 0.0),
            drag_rate: 1.0,
        };
        let v_nan = DVec3::new(0.0, f64::NAN, 1.0);
        for (q, x0, v0) in [
            (&thrown, DVec3::ZERO, V0),
            (&p, DVec3::NAN, V0),
            (&p, DVec3::ZERO, v_nan),
        ] {
            assert_eq!(
                name(error_at(Integrator::Rk4, q, x0, v0, 1.0, 10)),
                "particle"
            );
            assert_eq!(
                name(trace(Integrator::Rk4, q, x0, v0, 0.1, 3).map(|_| 0.0)),
                "particle"
            );
        }
        assert!(error_at(Integrator::Rk4, &falling(-1.0), DVec3::ZERO, V0, 1.0, 10).is_err());
        assert!(DragParticle::from_forces(&crate::particles::Forces::default(), 0.0).is_err());
        assert_eq!(observed_order(&[(0.1, 0.0), (0.05, 0.0)]), None);
    }

    /// The particle of a force set by hand: mass 2 kg, so a₀ = g + b + F_wind/2 and k = c/2.
    #[test]
    fn from_forces_by_hand() {
        let forces = crate::particles::Forces {
            gravity: glam::Vec3::new(0.0, -9.75, 0.0),
            wind: glam::Vec3::new(3.0, 0.0, -1.0),
            drag: 0.5,
            buoyancy: glam::Vec3::new(0.0, 1.25, 0.5),
        };
        let p = DragParticle::from_forces(&forces, 2.0).unwrap();
        assert_eq!(p.acceleration, DVec3::new(1.5, -8.5, 0.0));
        assert_eq!(p.drag_rate, 0.25);
    }

    /// Below kt = 0.1 the closed form is summed as a series; there it must equal the direct
    /// formulas φ₁ = (1 − e^(−z))/z and φ₂ = (z − 1 + e^(−z))/z² (accurate to ~10⁻¹³ at these
    /// z), and the position and velocity built from them; also at z = 0 (the parabola) and at
    /// t = 0 (the start itself).
    #[test]
    fn the_series_is_the_closed_form() {
        let x0 = DVec3::new(0.5, -1.0, 2.0);
        for (k, t) in [(0.02, 1.0), (0.1, 0.5), (0.5, 0.1998), (1.0, 0.0999)] {
            let p = falling(k);
            let z: f64 = k * t;
            let gone = -(-z).exp_m1();
            let (phi1, phi2) = (gone / z, (z - gone) / (z * z));
            let want_x = x0 + V0 * (t * phi1) + p.acceleration * (t * t * phi2);
            let want_v = V0 * (-z).exp() + p.acceleration * (t * phi1);
            let (x, v) = p.exact(t, x0, V0);
            assert!((x - want_x).length() < 1e-12, "z = {z}: {x} vs {want_x}");
            assert!((v - want_v).length() < 1e-12, "z = {z}: {v} vs {want_v}");
        }
        let (x, v) = falling(0.0).exact(1.5, x0, V0);
        let a = falling(0.0).acceleration;
        assert!((x - (x0 + V0 * 1.5 + a * (0.5 * 1.5 * 1.5))).length() < 1e-14);
        assert!((v - (V0 + a * 1.5)).length() < 1e-14);
        assert_eq!(falling(0.7).exact(0.0, x0, V0), (x0, V0));
    }

    /// The slope by hand: errors 3·Δt^2.5 give 2.5; points with a zero error or Δt are left
    /// out; one point, or points all at one Δt, give none; two give the line through them.
    #[test]
    fn observed_order_by_hand() {
        let mut pts: Vec<(f64, f64)> = [0.1, 0.05, 0.02, 0.01]
            .iter()
            .map(|&dt: &f64| (dt, 3.0 * dt.powf(2.5)))
            .collect();
        pts.push((0.3, 0.0));
        pts.push((0.0, 1.0));
        pts.push((-0.1, 2.0));
        let slope = observed_order(&pts).unwrap();
        assert!((slope - 2.5).abs() < 1e-12, "{slope}");
        assert_eq!(observed_order(&pts[..1]), None);
        assert_eq!(observed_order(&[(0.1, 1.0), (0.1, 2.0)]), None);
        // two points are enough: ln(0.04 / 0.01) / ln(0.2 / 0.1) = 2
        let two = observed_order(&[(0.1, 0.01), (0.2, 0.04)]).unwrap();
        assert!((two - 2.0).abs() < 1e-12, "{two}");
    }

    /// Two explicit Euler steps by hand (a = a₀ − k v): the trace holds x₀ and both positions;
    /// `convergence` halves Δt from T/2 with the errors of `error_at`.
    #[test]
    fn trace_and_convergence_by_hand() {
        let p = falling(0.5);
        let (x0, dt) = (DVec3::new(1.0, 0.0, 0.0), 0.1);
        let got = trace(Integrator::ExplicitEuler, &p, x0, V0, dt, 2).unwrap();
        let a0 = p.acceleration - V0 * 0.5;
        let x1 = x0 + V0 * dt;
        let v1 = V0 + a0 * dt;
        let x2 = x1 + v1 * dt;
        assert_eq!(got.len(), 3);
        assert_eq!(got[0], x0);
        assert!((got[1] - x1).length() < 1e-15 && (got[2] - x2).length() < 1e-15);
        let pts = convergence(Integrator::Rk4, &p, x0, V0, 2.0, 3).unwrap();
        assert_eq!(pts.len(), 3);
        for (i, (dt, e)) in pts.iter().enumerate() {
            let steps = 2usize << i;
            assert_eq!(*dt, 2.0 / steps as f64);
            assert_eq!(
                *e,
                error_at(Integrator::Rk4, &p, x0, V0, 2.0, steps).unwrap()
            );
        }
        // the number of halvings is capped at 20 (a million steps)
        let capped = convergence(Integrator::ExplicitEuler, &p, x0, V0, 1e-3, 25).unwrap();
        assert_eq!(capped.len(), 20);
    }
}
