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
