//! Deformable bodies (Skript 8.3), two ways:
//!
//! - [`phyxel`]: the point-based elasticity the lecture names ([MKN⁺04], Müller, Keiser,
//!   Nealen, Pauly, Gross & Alexa 2004): a grid of particles ("phyxels"), per phyxel the
//!   moving-least-squares displacement gradient, Green strain, Hooke stress and the elastic
//!   forces, integrated explicitly, with optional plasticity — [`PhyxelBody`];
//! - [`shape_matching`]: meshless shape matching (Müller et al. 2005), unconditionally stable
//!   and the app's interactive default — [`DeformableBody`].
//!
//! Both keep their state as plain `positions` and `velocities` in m and m/s, `f32` (drawn every
//! frame), and share the ground contact below.

use glam::{Mat3, Vec3};

pub mod phyxel;
pub mod shape_matching;

pub use phyxel::{PhyxelBody, PhyxelParams, PhyxelSample, Plasticity};
pub use shape_matching::{DeformableBody, ShapeMatchingParams, extract_rotation};

/// The checks both bodies make of their particles: one positive, finite mass per rest
/// position (`what` names the masses in the error), every rest position finite.
pub(crate) fn check_particles(
    rest: &[Vec3],
    masses: &[f32],
    what: &'static str,
) -> crate::error::Result<()> {
    use crate::error::SimError;
    if masses.len() != rest.len() {
        return Err(SimError::DimensionMismatch {
            what,
            expected: rest.len(),
            found: masses.len(),
        });
    }
    for m in masses {
        crate::error::positive("mass", *m as f64)?;
    }
    if rest.iter().any(|p| !p.is_finite()) {
        return Err(SimError::InvalidParameter {
            name: "rest positions",
            value: f64::NAN,
            reason: "must be finite",
        });
    }
    Ok(())
}

/// The points (i, j, k)·`step` of a `counts[0]`×`counts[1]`×`counts[2]` lattice, k fastest.
pub(crate) fn lattice(counts: [usize; 3], step: f32) -> Vec<Vec3> {
    let mut out = Vec::with_capacity(counts.iter().product());
    for i in 0..counts[0] {
        for j in 0..counts[1] {
            for k in 0..counts[2] {
                out.push(Vec3::new(i as f32, j as f32, k as f32) * step);
            }
        }
    }
    out
}

/// The outer product a bᵀ.
pub(crate) fn outer(a: Vec3, b: Vec3) -> Mat3 {
    Mat3::from_cols(a * b.x, a * b.y, a * b.z)
}

/// Particles below the plane y = `ground` are put back on it, lose their downward speed and a
/// tenth of their tangential speed (a simple ground friction).
pub(crate) fn collide_with_ground(positions: &mut [Vec3], velocities: &mut [Vec3], ground: f32) {
    for (x, v) in positions.iter_mut().zip(velocities) {
        if x.y < ground {
            x.y = ground;
            if v.y < 0.0 {
                v.y = 0.0;
            }
            v.x *= 0.9;
            v.z *= 0.9;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::error::SimError;

    #[test]
    fn the_lattice_runs_k_fastest() {
        let pts = lattice([2, 1, 3], 0.5);
        let want = [
            [0.0, 0.0, 0.0],
            [0.0, 0.0, 0.5],
            [0.0, 0.0, 1.0],
            [0.5, 0.0, 0.0],
            [0.5, 0.0, 0.5],
            [0.5, 0.0, 1.0],
        ];
        assert_eq!(pts.len(), want.len());
        for (p, w) in pts.iter().zip(want) {
            assert_eq!(p.to_array(), w);
        }
        assert!(lattice([0, 4, 4], 1.0).is_empty());
    }

    #[test]
    fn outer_product_by_hand() {
        // (a bᵀ)ᵢⱼ = aᵢ bⱼ: column j is a·bⱼ
        let m = outer(Vec3::new(1.0, 2.0, 3.0), Vec3::new(4.0, 5.0, 6.0));
        assert_eq!(m.x_axis.to_array(), [4.0, 8.0, 12.0]);
        assert_eq!(m.y_axis.to_array(), [5.0, 10.0, 15.0]);
        assert_eq!(m.z_axis.to_array(), [6.0, 12.0, 18.0]);
    }

    #[test]
    fn ground_contact_by_hand() {
        let mut x = vec![
            Vec3::new(0.0, -0.5, 0.0), // below, falling
            Vec3::new(0.0, -0.5, 0.0), // below, already rising
            Vec3::new(0.0, 0.0, 0.0),  // on the plane: not below
            Vec3::new(0.0, 1.0, 0.0),  // above
        ];
        let v0 = Vec3::new(1.0, -2.0, 3.0);
        let mut v = vec![v0, Vec3::new(1.0, 2.0, 3.0), v0, v0];
        collide_with_ground(&mut x, &mut v, 0.0);
        assert_eq!(x[0].to_array(), [0.0, 0.0, 0.0]);
        assert_eq!(v[0].to_array(), [0.9, 0.0, 3.0 * 0.9]);
        assert_eq!(x[1].y, 0.0);
        assert_eq!(v[1].to_array(), [0.9, 2.0, 3.0 * 0.9]);
        assert_eq!((x[2].y, v[2]), (0.0, v0));
        assert_eq!((x[3].y, v[3]), (1.0, v0));
    }

    #[test]
    fn particle_checks_name_what_is_wrong() {
        let rest = [Vec3::ZERO, Vec3::X];
        assert!(check_particles(&rest, &[1.0, 2.0], "masses").is_ok());
        assert!(matches!(
            check_particles(&rest, &[1.0], "masses"),
            Err(SimError::DimensionMismatch {
                what: "masses",
                expected: 2,
                found: 1
            })
        ));
        for bad in [0.0, -1.0, f32::NAN, f32::INFINITY] {
            assert!(
                check_particles(&rest, &[1.0, bad], "masses").is_err(),
                "{bad}"
            );
        }
        let far = [Vec3::ZERO, Vec3::new(0.0, f32::INFINITY, 0.0)];
        assert!(matches!(
            check_particles(&far, &[1.0, 1.0], "masses"),
            Err(SimError::InvalidParameter {
                name: "rest positions",
                ..
            })
        ));
    }
}
