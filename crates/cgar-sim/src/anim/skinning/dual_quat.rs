//! Dual quaternion skinning (Kavan et al. 2007, beyond the lecture): the bones' rigid motions
//! are blended as unit dual quaternions, which keeps volume where linear blending collapses
//! (twists, the candy wrapper).

use glam::{Mat4, Quat, Vec3};

use super::{SkinWeights, check_skin};
use crate::error::{Result, SimError};

/// A unit dual quaternion q_r + ε q_d for a rigid motion.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DualQuat {
    /// Rotation part.
    pub real: Quat,
    /// Translation part, ½ t q_r.
    pub dual: Quat,
}

impl DualQuat {
    /// From a rigid transform; fails when the matrix scales or shears (more than 1e-3 away
    /// from a rotation).
    pub fn from_rigid(m: &Mat4) -> Result<Self> {
        let (s, r, t) = m.to_scale_rotation_translation();
        if (s - Vec3::ONE).abs().max_element() > 1e-3 || !m.is_finite() {
            return Err(SimError::InvalidParameter {
                name: "bone matrix",
                value: s.max_element() as f64,
                reason: "dual quaternion skinning needs rigid bone transforms",
            });
        }
        let tq = Quat::from_xyzw(t.x, t.y, t.z, 0.0);
        Ok(Self {
            real: r,
            dual: tq * r * 0.5,
        })
    }

    /// Applies the (normalised) motion to a point: R p + t.
    pub fn transform_point(&self, p: Vec3) -> Vec3 {
        let t = (self.dual * 2.0) * self.real.conjugate();
        self.real * p + Vec3::new(t.x, t.y, t.z)
    }
}

/// Dual quaternion skinning (Kavan et al. 2007): the bones' motions are blended as dual
/// quaternions (antipodal signs aligned with the first influence) and normalised, so the
/// blend is always a rigid motion.
pub fn skin_dqs(
    rest: &[Vec3],
    weights: &SkinWeights,
    matrices: &[Mat4],
    out: &mut [Vec3],
) -> Result<()> {
    check_skin(rest.len(), weights, matrices, out.len())?;
    let dqs: Vec<DualQuat> = matrices
        .iter()
        .map(DualQuat::from_rigid)
        .collect::<Result<_>>()?;
    for (v, (p, o)) in rest.iter().zip(out.iter_mut()).enumerate() {
        let mut real = Quat::from_xyzw(0.0, 0.0, 0.0, 0.0);
        let mut dual = real;
        let mut pivot: Option<Quat> = None;
        for (b, w) in weights.influences(v) {
            let dq = dqs[b];
            let sign = match pivot {
                Some(q0) if q0.dot(dq.real) < 0.0 => -1.0,
                Some(_) => 1.0,
                None => {
                    pivot = Some(dq.real);
                    1.0
                }
            };
            real += dq.real * (w * sign);
            dual += dq.dual * (w * sign);
        }
        let len = real.length();
        if len <= 1e-12 {
            return Err(SimError::InvalidParameter {
                name: "dual quaternion blend",
                value: v as f64,
                reason: "the blended rotation vanished",
            });
        }
        let blended = DualQuat {
            real: real * (1.0 / len),
            dual: dual * (1.0 / len),
        };
        *o = blended.transform_point(*p);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::super::tests::{cylinder, two_bones};
    use super::super::{bone_matrices, bone_segments, gaussian_weights, skin_lbs};
    use super::*;
    use crate::anim::skeleton::Skeleton;

    /// Kavan et al.'s candy-wrapper: twisting the second bone by 180° collapses linear blend
    /// skinning to the axis where the weights are ½ / ½; dual quaternions keep the radius.
    #[test]
    fn dual_quaternions_keep_volume_where_lbs_collapses() {
        let mut s = Skeleton::chain(&[(1.0, Vec3::X), (1.0, Vec3::X)]).unwrap();
        s.anchor = Mat4::IDENTITY;
        let verts = cylinder(40, 16);
        let segs = bone_segments(&s, &s.rest_pose()).unwrap();
        let (w, _) = gaussian_weights(&verts, &segs, Some(0.15), None).unwrap();
        let pose = s.pose_from_angles(&[0.0, core::f32::consts::PI]).unwrap();
        let m = bone_matrices(&s, &pose).unwrap();
        let (mut lbs, mut dqs) = (vec![Vec3::ZERO; verts.len()], vec![Vec3::ZERO; verts.len()]);
        skin_lbs(&verts, &w, &m, &mut lbs).unwrap();
        skin_dqs(&verts, &w, &m, &mut dqs).unwrap();
        let ring_radius = |pts: &[Vec3], ring: usize| -> f32 {
            pts[ring * 16..(ring + 1) * 16]
                .iter()
                .map(|p| (p.y * p.y + p.z * p.z).sqrt())
                .sum::<f32>()
                / 16.0
        };
        let middle = 20; // x = 1
        assert!(
            ring_radius(&lbs, middle) < 0.01,
            "LBS radius {}",
            ring_radius(&lbs, middle)
        );
        assert!(
            (ring_radius(&dqs, middle) - 0.2).abs() < 1e-3,
            "DQS radius {}",
            ring_radius(&dqs, middle)
        );
        // everywhere DQS keeps the radius (a rigid motion per vertex)
        for ring in 0..=40 {
            assert!((ring_radius(&dqs, ring) - 0.2).abs() < 1e-3);
        }
        // by hand at the middle ring (weights ½/½): the half-turn's rotor is (cos π/2; x̂ sin π/2)
        // and f32's cos(π/2) is −4.4e-8, so its dot product with the identity (1; 0) is
        // negative and the blend takes the other sign, (4.4e-8; −x̂): the blend (½; −½x̂)/|…|
        // is a quarter turn about −x through the joint (1, 0, 0) — every vertex of the ring
        // goes from (1, y, z) to (1, z, −y)
        for (rest, p) in verts[middle * 16..(middle + 1) * 16]
            .iter()
            .zip(&dqs[middle * 16..(middle + 1) * 16])
        {
            assert!(core::f32::consts::FRAC_PI_2.cos() < 0.0);
            let turned = Vec3::new(rest.x, rest.z, -rest.y);
            assert!(
                (*p - turned).length() < 1e-4,
                "{rest} went to {p}, not {turned}"
            );
        }
    }

    /// DQS of a vertex weighted ½/½ between an upper arm at rest and a forearm bent 90° about
    /// z at the elbow (1, 0, 0): both motions turn about the same axis, so the blend is the
    /// half turn, 45° about that axis — off the origin, so the blend's translation counts.
    /// (0.5, 0.2) from the elbow goes to ((0.5 − 0.2)/√2, (0.5 + 0.2)/√2).
    #[test]
    fn dual_quaternion_blend_about_an_elbow_by_hand() {
        let arm = two_bones();
        let bent = arm.pose_from_angles(&[0.0, 90f32.to_radians()]).unwrap();
        let m = bone_matrices(&arm, &bent).unwrap();
        let w = SkinWeights::from_lists(&[vec![(0, 0.5), (1, 0.5)]]).unwrap();
        let mut out = [Vec3::ZERO];
        skin_dqs(&[Vec3::new(1.5, 0.2, 0.0)], &w, &m, &mut out).unwrap();
        let h = core::f32::consts::FRAC_1_SQRT_2;
        let want = Vec3::new(1.0 + 0.3 * h, 0.7 * h, 0.0);
        assert!((out[0] - want).length() < 1e-5, "{} vs {want}", out[0]);
    }
}
