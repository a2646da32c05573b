//! Skinning (Skript 6.2–6.2.3): moving a mesh with its skeleton.
//!
//! The lecture's rule moves a vertex with bone B as v' = T_B' · T_B⁻¹ · v, where T_B is the
//! bone's frame in the rest pose and T_B' in the current pose ([`bone_matrices`]). Which bones
//! a vertex follows is decided by weights: the *nearest bone* by distance to the bone segment
//! (λ clamped, Skript 6.2.1/6.2.2), or *all bones* (or the nearest n) weighted by the normal
//! distribution ω(d) = exp(−d²/2σ²)/√(2πσ²) and normalised (Skript 6.2.3). The weighted sum
//! v' = Σ ωᵢ T_Bᵢ' T_Bᵢ⁻¹ v / Σ ωᵢ is linear blend skinning ([`skin_lbs`]).
//!
//! Beyond the lecture, [`skin_dqs`] blends the bones' rigid motions as dual quaternions
//! (Kavan et al. 2007), which keeps volume where linear blending collapses (twists).
//!
//! Two bones along +x, the elbow bent by 90° about z; a vertex near the forearm turns with it
//! about the elbow at (1, 0, 0), one near the upper arm stays:
//!
//! ```
//! use cgar_sim::anim::skeleton::Skeleton;
//! use cgar_sim::anim::skinning::{bone_matrices, bone_segments, nearest_bone_weights, skin_lbs};
//! use glam::Vec3;
//! let arm = Skeleton::chain(&[(1.0, Vec3::Z), (1.0, Vec3::Z)])?; // bones [0,1] and [1,2] on x
//! let mesh = [Vec3::new(0.5, 0.2, 0.0), Vec3::new(1.9, 0.2, 0.0)];
//! // weights from the rest pose (Skript 6.2.2: the nearest bone segment)
//! let weights = nearest_bone_weights(&mesh, &bone_segments(&arm, &arm.rest_pose())?)?;
//! let bent = arm.pose_from_angles(&[0.0, 90f32.to_radians()])?;
//! let mut skinned = [Vec3::ZERO; 2];
//! skin_lbs(&mesh, &weights, &bone_matrices(&arm, &bent)?, &mut skinned)?; // v' = T_B' T_B⁻¹ v
//! assert!((skinned[0] - mesh[0]).length() < 1e-6);
//! // (0.9, 0.2) from the elbow, turned by 90°: (−0.2, 0.9)
//! assert!((skinned[1] - Vec3::new(0.8, 0.9, 0.0)).length() < 1e-5);
//! # Ok::<(), cgar_sim::SimError>(())
//! ```

use cgar_math::geometry::Segment;
use cgar_math::matrix::CheckedInverse;
use glam::{Mat3, Mat4, Vec3};

use super::skeleton::{Pose, Skeleton};
use crate::error::{Result, SimError};

mod dual_quat;
mod four;

pub use dual_quat::{DualQuat, skin_dqs};
pub use four::{Influences4, skin_lbs4};

/// Per-vertex bone weights in compressed rows: vertex v's influences are
/// `bones[offsets[v]..offsets[v + 1]]` with `weights[…]`, which sum to 1.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SkinWeights {
    /// Row starts, one more than the vertex count.
    pub offsets: Vec<usize>,
    /// Bone indices.
    pub bones: Vec<usize>,
    /// Weights, normalised per vertex.
    pub weights: Vec<f32>,
}

impl SkinWeights {
    /// Number of vertices.
    pub fn len(&self) -> usize {
        self.offsets.len().saturating_sub(1)
    }

    /// True when there are no vertices.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The (bone, weight) pairs of vertex `v`.
    pub fn influences(&self, v: usize) -> impl Iterator<Item = (usize, f32)> + '_ {
        let r = self.offsets[v]..self.offsets[v + 1];
        self.bones[r.clone()]
            .iter()
            .copied()
            .zip(self.weights[r].iter().copied())
    }

    /// Weights from per-vertex lists; each list is normalised. Fails for an empty list, a
    /// negative or non-finite weight, or a zero sum.
    pub fn from_lists(lists: &[Vec<(usize, f32)>]) -> Result<Self> {
        let mut w = SkinWeights {
            offsets: vec![0],
            ..Default::default()
        };
        for (v, list) in lists.iter().enumerate() {
            let sum: f32 = list.iter().map(|x| x.1).sum();
            if list.iter().any(|x| !x.1.is_finite() || x.1 < 0.0) || sum.is_nan() || sum <= 0.0 {
                return Err(SimError::InvalidParameter {
                    name: "skin weights",
                    value: v as f64,
                    reason: "weights must be non-negative, finite and not all zero",
                });
            }
            for &(b, x) in list {
                w.bones.push(b);
                w.weights.push(x / sum);
            }
            w.offsets.push(w.bones.len());
        }
        Ok(w)
    }
}

/// The rest-pose bone segments (start joint → end joint).
pub fn bone_segments(skeleton: &Skeleton, pose: &Pose) -> Result<Vec<Segment<Vec3>>> {
    Ok(skeleton
        .joint_positions(pose)?
        .into_iter()
        .map(|(s, e)| Segment::new(s, e))
        .collect())
}

/// M_B = T_B' · T_B⁻¹ for every bone: the lecture's per-bone vertex transform from the rest
/// frames to the posed frames.
pub fn bone_matrices(skeleton: &Skeleton, pose: &Pose) -> Result<Vec<Mat4>> {
    let rest = skeleton.bone_frames(&skeleton.rest_pose())?;
    let posed = skeleton.bone_frames(pose)?;
    rest.iter()
        .zip(&posed)
        .map(|(r, p)| Ok(*p * r.checked_inverse()?))
        .collect()
}

/// The inputs of the weight builders: at least one bone, and every vertex and bone end
/// finite (a NaN distance is never the nearest, so a NaN vertex would silently follow bone 0).
fn check_weight_inputs(vertices: &[Vec3], bones: &[Segment<Vec3>]) -> Result<()> {
    if bones.is_empty() {
        return Err(SimError::InvalidParameter {
            name: "bones",
            value: 0.0,
            reason: "skinning needs at least one bone",
        });
    }
    if let Some(v) = vertices.iter().position(|v| !v.is_finite()) {
        return Err(SimError::InvalidParameter {
            name: "vertex",
            value: v as f64,
            reason: "every vertex must be finite (value: its index)",
        });
    }
    if let Some(b) = bones
        .iter()
        .position(|b| !(b.start.is_finite() && b.end.is_finite()))
    {
        return Err(SimError::InvalidParameter {
            name: "bone",
            value: b as f64,
            reason: "every bone segment must be finite (value: its index)",
        });
    }
    Ok(())
}

/// Each vertex follows only its nearest bone, by distance to the bone segment (Skript 6.2.1).
pub fn nearest_bone_weights(vertices: &[Vec3], bones: &[Segment<Vec3>]) -> Result<SkinWeights> {
    check_weight_inputs(vertices, bones)?;
    let lists: Vec<Vec<(usize, f32)>> = vertices
        .iter()
        .map(|v| {
            let (b, _) = bones
                .iter()
                .enumerate()
                .map(|(i, s)| (i, s.distance(*v)))
                .fold(
                    (0, f32::INFINITY),
                    |best, c| if c.1 < best.1 { c } else { best },
                );
            vec![(b, 1.0)]
        })
        .collect();
    SkinWeights::from_lists(&lists)
}

/// σ estimated from the data: the root mean square of every vertex's distance to its nearest
/// bone (the standard deviation of those distances about zero).
pub fn estimate_sigma(vertices: &[Vec3], bones: &[Segment<Vec3>]) -> Result<f32> {
    let n = vertices.len();
    check_weight_inputs(vertices, bones)?;
    if n == 0 {
        return Err(SimError::InvalidParameter {
            name: "vertices/bones",
            value: 0.0,
            reason: "estimating σ needs vertices and bones",
        });
    }
    let s: f32 = vertices
        .iter()
        .map(|v| {
            bones
                .iter()
                .map(|b| b.distance(*v))
                .fold(f32::INFINITY, f32::min)
                .powi(2)
        })
        .sum();
    let sigma = (s / n as f32).sqrt();
    if sigma > 0.0 && sigma.is_finite() {
        Ok(sigma)
    } else {
        Err(SimError::InvalidParameter {
            name: "sigma",
            value: sigma as f64,
            reason: "every vertex lies on a bone; give σ explicitly",
        })
    }
}

/// The lecture's normal distribution ω(d) = exp(−d²/(2σ²)) / √(2πσ²) (Skript 6.2.3).
pub fn gaussian(d: f32, sigma: f32) -> f32 {
    (-(d * d) / (2.0 * sigma * sigma)).exp() / (2.0 * core::f32::consts::PI * sigma * sigma).sqrt()
}

/// Weights by ω(d) over all bones, or over the `nearest` n bones, normalised (Skript 6.2.3).
/// `sigma` = `None` estimates it with [`estimate_sigma`]. A vertex so far from every bone that
/// all weights underflow follows its nearest bone. Returns the weights and the σ used.
pub fn gaussian_weights(
    vertices: &[Vec3],
    bones: &[Segment<Vec3>],
    sigma: Option<f32>,
    nearest: Option<usize>,
) -> Result<(SkinWeights, f32)> {
    let sigma = match sigma {
        Some(s) if s.is_finite() && s > 0.0 => s,
        Some(s) => {
            return Err(SimError::InvalidParameter {
                name: "sigma",
                value: s as f64,
                reason: "must be positive and finite",
            });
        }
        None => estimate_sigma(vertices, bones)?,
    };
    check_weight_inputs(vertices, bones)?;
    let keep = nearest.unwrap_or(bones.len()).clamp(1, bones.len());
    let lists: Vec<Vec<(usize, f32)>> = vertices
        .iter()
        .map(|v| {
            let mut d: Vec<(usize, f32)> = bones
                .iter()
                .enumerate()
                .map(|(i, s)| (i, s.distance(*v)))
                .collect();
            d.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
            d.truncate(keep);
            let w: Vec<(usize, f32)> = d.iter().map(|&(i, di)| (i, gaussian(di, sigma))).collect();
            if w.iter().map(|x| x.1).sum::<f32>() > 0.0 {
                w
            } else {
                vec![(d[0].0, 1.0)]
            }
        })
        .collect();
    Ok((SkinWeights::from_lists(&lists)?, sigma))
}

fn check_lengths(what: &'static str, expected: usize, found: usize) -> Result<()> {
    if expected == found {
        Ok(())
    } else {
        Err(SimError::DimensionMismatch {
            what,
            expected,
            found,
        })
    }
}

/// The shared input checks of the skinning functions: one weight row and one output slot per
/// vertex, no weight on a bone without a matrix, and finite bone matrices (a few per frame,
/// cheap to check; one NaN would spread to every vertex it moves).
fn check_skin(n: usize, weights: &SkinWeights, matrices: &[Mat4], out: usize) -> Result<()> {
    check_lengths("skin weights", n, weights.len())?;
    check_lengths("skinned output", n, out)?;
    check_matrices(matrices)?;
    check_bones(weights, matrices.len())
}

fn check_matrices(matrices: &[Mat4]) -> Result<()> {
    match matrices.iter().position(|m| !m.is_finite()) {
        Some(b) => Err(SimError::InvalidParameter {
            name: "bone matrix",
            value: b as f64,
            reason: "every bone matrix must be finite (value: its index)",
        }),
        None => Ok(()),
    }
}

fn check_bones(weights: &SkinWeights, n_bones: usize) -> Result<()> {
    match weights.bones.iter().find(|b| **b >= n_bones) {
        Some(b) => Err(SimError::InvalidParameter {
            name: "bone index",
            value: *b as f64,
            reason: "a weight refers to a bone that has no matrix",
        }),
        None => Ok(()),
    }
}

/// Linear blend skinning v' = Σ ωᵢ Mᵢ v (Skript 6.2.3), positions into `out`.
pub fn skin_lbs(
    rest: &[Vec3],
    weights: &SkinWeights,
    matrices: &[Mat4],
    out: &mut [Vec3],
) -> Result<()> {
    check_skin(rest.len(), weights, matrices, out.len())?;
    for (v, (p, o)) in rest.iter().zip(out.iter_mut()).enumerate() {
        let mut acc = Vec3::ZERO;
        for (b, w) in weights.influences(v) {
            acc += matrices[b].transform_point3(*p) * w;
        }
        *o = acc;
    }
    Ok(())
}

/// Linear blend skinning of normals: the blended linear part's inverse transpose (the
/// cofactor matrix), renormalised; zero where the blend collapses the normal's plane.
pub fn skin_normals_lbs(
    normals: &[Vec3],
    weights: &SkinWeights,
    matrices: &[Mat4],
    out: &mut [Vec3],
) -> Result<()> {
    check_skin(normals.len(), weights, matrices, out.len())?;
    for (v, (n, o)) in normals.iter().zip(out.iter_mut()).enumerate() {
        let mut m = Mat3::ZERO;
        for (b, w) in weights.influences(v) {
            m += Mat3::from_mat4(matrices[b]) * w;
        }
        // cofactor = det · M⁻ᵀ: the same direction as the inverse transpose, and defined even
        // when the blend is singular
        let cof = Mat3::from_cols(
            m.y_axis.cross(m.z_axis),
            m.z_axis.cross(m.x_axis),
            m.x_axis.cross(m.y_axis),
        );
        // a blend that collapses the normal's plane (bones turned half a turn apart, evenly
        // weighted) leaves only rounding noise, which would normalise to an arbitrary
        // direction: below a millionth of the blend's squared scale it is zero instead
        let scale2 = m
            .x_axis
            .length_squared()
            .max(m.y_axis.length_squared())
            .max(m.z_axis.length_squared());
        let c = cof * *n;
        *o = if c.length() > 1e-6 * scale2 * n.length() {
            c.normalize()
        } else {
            Vec3::ZERO
        };
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Quat;

    /// Normals by hand: a 90° turn about z takes x to y; a stretch diag(2, 1, 1) takes the
    /// normal (1, 1, 0)/√2 of the plane x + y = 0 to S⁻ᵀn ∝ (1, 2, 0) (perpendicular to the
    /// stretched tangent (2, −1, 0)); an even blend of 0° and 90° turns by 45°; a translation
    /// changes nothing; the blend of 0° and 180° is singular in the plane and gives zero.
    #[test]
    fn normals_follow_the_inverse_transpose_by_hand() {
        let one = SkinWeights::from_lists(&[vec![(0, 1.0)]]).unwrap();
        let half = SkinWeights::from_lists(&[vec![(0, 0.5), (1, 0.5)]]).unwrap();
        let mut out = [Vec3::ZERO];
        let turn = Mat4::from_rotation_z(core::f32::consts::FRAC_PI_2)
            * Mat4::from_translation(Vec3::new(3.0, 4.0, 5.0));
        skin_normals_lbs(&[Vec3::X], &one, &[turn], &mut out).unwrap();
        assert!((out[0] - Vec3::Y).length() < 1e-6, "{}", out[0]);
        let stretch = Mat4::from_scale(Vec3::new(2.0, 1.0, 1.0));
        skin_normals_lbs(
            &[Vec3::new(1.0, 1.0, 0.0).normalize()],
            &one,
            &[stretch],
            &mut out,
        )
        .unwrap();
        assert!(
            (out[0] - Vec3::new(1.0, 2.0, 0.0) / 5f32.sqrt()).length() < 1e-6,
            "{}",
            out[0]
        );
        assert!(out[0].dot(Vec3::new(2.0, -1.0, 0.0)).abs() < 1e-6);
        let mats = [
            Mat4::IDENTITY,
            Mat4::from_rotation_z(core::f32::consts::FRAC_PI_2),
        ];
        skin_normals_lbs(&[Vec3::X], &half, &mats, &mut out).unwrap();
        let h = core::f32::consts::FRAC_1_SQRT_2;
        assert!(
            (out[0] - Vec3::new(h, h, 0.0)).length() < 1e-6,
            "{}",
            out[0]
        );
        let opposite = [Mat4::IDENTITY, Mat4::from_rotation_z(core::f32::consts::PI)];
        skin_normals_lbs(&[Vec3::X], &half, &opposite, &mut out).unwrap();
        assert!(out[0].length() < 1e-5, "{}", out[0]);
        // lengths must agree
        assert!(skin_normals_lbs(&[Vec3::X, Vec3::Y], &one, &[turn], &mut out).is_err());
    }

    pub(super) fn two_bones() -> Skeleton {
        Skeleton::chain(&[(1.0, Vec3::Z), (1.0, Vec3::Z)]).unwrap()
    }

    #[test]
    fn lecture_rule_and_nearest_bone() {
        let s = two_bones();
        let segs = bone_segments(&s, &s.rest_pose()).unwrap();
        let verts: Vec<Vec3> = [0.1, 0.9, 1.1, 1.9]
            .iter()
            .map(|&x| Vec3::new(x, 0.2, 0.0))
            .collect();
        let w = nearest_bone_weights(&verts, &segs).unwrap();
        assert_eq!(
            (0..4)
                .map(|v| w.influences(v).next().unwrap().0)
                .collect::<Vec<_>>(),
            vec![0, 0, 1, 1]
        );
        let pose = s
            .pose_from_angles(&[0.0, core::f32::consts::FRAC_PI_2])
            .unwrap();
        let m = bone_matrices(&s, &pose).unwrap();
        let mut out = vec![Vec3::ZERO; 4];
        skin_lbs(&verts, &w, &m, &mut out).unwrap();
        // bone 1 turned 90° about z at (1, 0, 0): (x, 0.2) ↦ (0.8, x − 1)
        assert!((out[2] - Vec3::new(0.8, 0.1, 0.0)).length() < 1e-6);
        assert!((out[0] - verts[0]).length() < 1e-6);
        // at the rest pose skinning is the identity
        skin_lbs(
            &verts,
            &w,
            &bone_matrices(&s, &s.rest_pose()).unwrap(),
            &mut out,
        )
        .unwrap();
        assert!(
            out.iter()
                .zip(&verts)
                .all(|(a, b)| (*a - *b).length() < 1e-6)
        );
    }

    #[test]
    fn gaussian_weights_normalise_and_estimate_sigma() {
        let s = two_bones();
        let segs = bone_segments(&s, &s.rest_pose()).unwrap();
        let verts: Vec<Vec3> = (0..20)
            .map(|i| Vec3::new(i as f32 * 0.1, 0.2, 0.0))
            .collect();
        let (w, sigma) = gaussian_weights(&verts, &segs, None, None).unwrap();
        assert!((sigma - 0.2).abs() < 1e-6); // every vertex is 0.2 from its nearest bone
        for v in 0..verts.len() {
            let sum: f32 = w.influences(v).map(|x| x.1).sum();
            assert!((sum - 1.0).abs() < 1e-6);
        }
        // the middle vertex (x = 1) sits between both bones equally
        let mid: Vec<f32> = w.influences(10).map(|x| x.1).collect();
        assert!((mid[0] - 0.5).abs() < 1e-6);
        let (w1, _) = gaussian_weights(&verts, &segs, Some(0.3), Some(1)).unwrap();
        assert!((0..verts.len()).all(|v| w1.influences(v).count() == 1));
        assert!(gaussian_weights(&verts, &segs, Some(0.0), None).is_err());
        assert!(estimate_sigma(&[Vec3::ZERO], &segs).is_err()); // on the bone: σ = 0
    }

    pub(super) fn cylinder(n_rings: usize, n_around: usize) -> Vec<Vec3> {
        let mut v = Vec::new();
        for i in 0..=n_rings {
            let x = 2.0 * i as f32 / n_rings as f32;
            for k in 0..n_around {
                let a = k as f32 / n_around as f32 * core::f32::consts::TAU;
                v.push(Vec3::new(x, 0.2 * a.cos(), 0.2 * a.sin()));
            }
        }
        v
    }

    #[test]
    fn bad_input() {
        let s = two_bones();
        let segs = bone_segments(&s, &s.rest_pose()).unwrap();
        assert!(nearest_bone_weights(&[Vec3::ZERO], &[]).is_err());
        let w = nearest_bone_weights(&[Vec3::ZERO, Vec3::X], &segs).unwrap();
        let mut out = vec![Vec3::ZERO; 1];
        assert!(skin_lbs(&[Vec3::ZERO, Vec3::X], &w, &[Mat4::IDENTITY; 2], &mut out).is_err());
        let mut out = vec![Vec3::ZERO; 2];
        // a weight on bone 1 with only one bone matrix is an error, not an out-of-bounds read
        let on_bone_1 = SkinWeights::from_lists(&[vec![(1, 1.0)], vec![(0, 1.0)]]).unwrap();
        assert!(
            skin_lbs(
                &[Vec3::ZERO, Vec3::X],
                &on_bone_1,
                &[Mat4::IDENTITY],
                &mut out
            )
            .is_err()
        );
        assert!(
            skin_dqs(
                &[Vec3::ZERO, Vec3::X],
                &on_bone_1,
                &[Mat4::IDENTITY],
                &mut out
            )
            .is_err()
        );
        assert!(
            skin_dqs(
                &[Vec3::ZERO, Vec3::X],
                &w,
                &[Mat4::from_scale(Vec3::splat(2.0)); 2],
                &mut out
            )
            .is_err()
        );
        assert!(SkinWeights::from_lists(&[vec![(0, -1.0)]]).is_err());
        assert!(SkinWeights::from_lists(&[vec![]]).is_err());
    }

    /// NaN or an infinity in a vertex, a bone, σ, a weight or a bone matrix is an error that
    /// names it — a NaN distance is never "nearest", so a NaN vertex used to follow bone 0
    /// silently, and σ estimated from one came out NaN with "every vertex lies on a bone".
    #[test]
    fn non_finite_skinning_input_is_an_error() {
        let s = two_bones();
        let segs = bone_segments(&s, &s.rest_pose()).unwrap();
        let name = |r: Result<()>| match r {
            Err(SimError::InvalidParameter { name, .. }) => name,
            other => panic!("{other:?}"),
        };
        for bad in [f32::NAN, f32::INFINITY] {
            let verts = [Vec3::new(0.2, 0.1, 0.0), Vec3::new(0.5, bad, 0.0)];
            assert_eq!(
                name(nearest_bone_weights(&verts, &segs).map(drop)),
                "vertex"
            );
            assert_eq!(name(estimate_sigma(&verts, &segs).map(drop)), "vertex");
            for sigma in [None, Some(0.3)] {
                let got = gaussian_weights(&verts, &segs, sigma, None).map(drop);
                assert_eq!(name(got), "vertex");
            }
            assert_eq!(
                name(gaussian_weights(&verts[..1], &segs, Some(bad), None).map(drop)),
                "sigma"
            );
            let mut broken = segs.clone();
            broken[1].end.z = bad;
            assert_eq!(
                name(nearest_bone_weights(&verts[..1], &broken).map(drop)),
                "bone"
            );
            assert_eq!(
                name(SkinWeights::from_lists(&[vec![(0, bad)]]).map(drop)),
                "skin weights"
            );
            let w = nearest_bone_weights(&verts[..1], &segs).unwrap();
            let mut m = [Mat4::IDENTITY; 2];
            m[1].w_axis.x = bad;
            let mut out = [Vec3::ZERO];
            assert_eq!(name(skin_lbs(&verts[..1], &w, &m, &mut out)), "bone matrix");
            assert_eq!(name(skin_dqs(&verts[..1], &w, &m, &mut out)), "bone matrix");
            let four = Influences4::from_weights(&w).unwrap();
            assert_eq!(
                name(skin_lbs4(&verts[..1], &four, &m, &mut out)),
                "bone matrix"
            );
        }
        // the finite data still works: the vertex near bone 0 follows bone 0
        let w = nearest_bone_weights(&[Vec3::new(0.2, 0.1, 0.0)], &segs).unwrap();
        assert_eq!(w.influences(0).collect::<Vec<_>>(), vec![(0, 1.0)]);
    }

    proptest::proptest! {
        /// The bind pose (every bone matrix the identity) returns the rest mesh for any
        /// weights, by linear blending and by dual quaternions; under random rigid bone
        /// motions, a vertex bound to a single bone moves rigidly with it in both, so the two
        /// agree there.
        #[test]
        fn bind_pose_is_the_rest_mesh_and_dqs_equals_lbs_for_one_bone(
            verts in proptest::collection::vec(
                (proptest::array::uniform3(-2f32..2.0), 0usize..3, 0usize..3, 0.05f32..1.0, 0usize..4),
                1..30,
            ),
            motions in proptest::collection::vec(
                (proptest::array::uniform3(-1f32..1.0), -3f32..3.0, proptest::array::uniform3(-2f32..2.0)),
                3,
            ),
        ) {
            let rest: Vec<Vec3> = verts.iter().map(|v| Vec3::from(v.0)).collect();
            // every fourth vertex (by its last field) follows one bone alone
            let lists: Vec<Vec<(usize, f32)>> = verts
                .iter()
                .map(|&(_, a, b, w, single)| {
                    if single == 0 || a == b {
                        vec![(a, 1.0)]
                    } else {
                        vec![(a, w), (b, 1.0 - w + 0.05)]
                    }
                })
                .collect();
            let weights = SkinWeights::from_lists(&lists).unwrap();
            let mut out = vec![Vec3::ZERO; rest.len()];
            let id = [Mat4::IDENTITY; 3];
            skin_lbs(&rest, &weights, &id, &mut out).unwrap();
            for (a, b) in out.iter().zip(&rest) {
                proptest::prop_assert!((*a - *b).length() < 1e-5, "LBS {a} vs {b}");
            }
            skin_dqs(&rest, &weights, &id, &mut out).unwrap();
            for (a, b) in out.iter().zip(&rest) {
                proptest::prop_assert!((*a - *b).length() < 1e-5, "DQS {a} vs {b}");
            }
            let mats: Vec<Mat4> = motions
                .iter()
                .map(|(axis, angle, t)| {
                    let axis = Vec3::from(*axis).normalize_or(Vec3::Z);
                    Mat4::from_rotation_translation(Quat::from_axis_angle(axis, *angle), Vec3::from(*t))
                })
                .collect();
            let (mut lbs, mut dqs) = (vec![Vec3::ZERO; rest.len()], vec![Vec3::ZERO; rest.len()]);
            skin_lbs(&rest, &weights, &mats, &mut lbs).unwrap();
            skin_dqs(&rest, &weights, &mats, &mut dqs).unwrap();
            for (v, l) in lists.iter().enumerate() {
                if l.len() == 1 {
                    let want = mats[l[0].0].transform_point3(rest[v]);
                    proptest::prop_assert!((lbs[v] - want).length() < 1e-4, "LBS {v}");
                    proptest::prop_assert!((dqs[v] - want).length() < 1e-4, "DQS {v}: {} vs {want}", dqs[v]);
                }
            }
        }
    }

    /// Rows, a zero weight beside a positive one (kept), a negative one (refused), and the
    /// four strongest of five influences renormalised by their sum 0.9, by hand.
    #[test]
    fn weight_rows_and_the_four_strongest_by_hand() {
        let empty = SkinWeights::default();
        assert!(empty.is_empty());
        assert_eq!(empty.len(), 0);
        let w = SkinWeights::from_lists(&[vec![(0, 2.0), (1, 0.0)], vec![(1, 1.0)]]).unwrap();
        assert!(!w.is_empty() && w.len() == 2);
        assert_eq!(
            w.influences(0).collect::<Vec<_>>(),
            vec![(0, 1.0), (1, 0.0)]
        );
        assert!(SkinWeights::from_lists(&[vec![(0, 1.0), (1, -0.5)]]).is_err());
        let five =
            SkinWeights::from_lists(&[vec![(4, 0.10), (0, 0.30), (3, 0.15), (1, 0.25), (2, 0.20)]])
                .unwrap();
        let four = Influences4::from_weights(&five).unwrap();
        assert_eq!(four.joints, vec![[0, 1, 2, 3]]);
        let want = [0.30 / 0.9, 0.25 / 0.9, 0.20 / 0.9, 0.15 / 0.9];
        for (got, want) in four.weights[0].iter().zip(want) {
            assert!((got - want).abs() < 1e-6, "{:?}", four.weights);
        }
    }

    /// ω(d) = exp(−d²/2σ²)/√(2πσ²) at two distances and two σ, computed here in f64.
    #[test]
    fn the_normal_distribution_by_hand() {
        for (d, sigma) in [(0.3f64, 0.2f64), (0.0, 0.5), (1.0, 0.7)] {
            let want = (-(d * d) / (2.0 * sigma * sigma)).exp()
                / (2.0 * std::f64::consts::PI * sigma * sigma).sqrt();
            let got = f64::from(gaussian(d as f32, sigma as f32));
            assert!(
                (got - want).abs() < 1e-6 * want,
                "ω({d}, {sigma}) {got} vs {want}"
            );
        }
    }

    /// Normals under a blend of unequal weights, a zero normal, and the collapse threshold
    /// |c| > 10⁻⁶ · scale² · |n| on both sides, by hand. Identity (¼) and a quarter turn about
    /// z (¾) blend the xy plane into a scaled rotation by atan2(¾, ¼), so X turns to
    /// (1, 3)/√10. Identity and the half turn diag(−1, −1, 1), weighted ½ ± ε and both
    /// scaled by S, blend into diag(2εS, 2εS, S): the cofactor takes n = 2X to
    /// c = (4εS², 0, 0) against the threshold 10⁻⁶ · S² · 2.
    #[test]
    fn normal_blends_and_the_collapse_threshold_by_hand() {
        let mut out = [Vec3::ONE];
        let uneven = SkinWeights::from_lists(&[vec![(0, 0.25), (1, 0.75)]]).unwrap();
        let quarter = [
            Mat4::IDENTITY,
            Mat4::from_rotation_z(core::f32::consts::FRAC_PI_2),
        ];
        skin_normals_lbs(&[Vec3::X], &uneven, &quarter, &mut out).unwrap();
        let want = Vec3::new(1.0, 3.0, 0.0) / 10f32.sqrt();
        assert!((out[0] - want).length() < 1e-6, "{}", out[0]);
        skin_normals_lbs(&[Vec3::ZERO], &uneven, &quarter, &mut out).unwrap();
        assert_eq!(out[0], Vec3::ZERO, "a zero normal stays zero, not NaN");
        let half = Mat4::from_diagonal(glam::Vec4::new(-1.0, -1.0, 1.0, 1.0));
        for scale in [1.0f32, 10.0] {
            let mats = [
                Mat4::from_scale(Vec3::splat(scale)),
                Mat4::from_scale(Vec3::splat(scale)) * half,
            ];
            // 4εS² against 2·10⁻⁶ S²: ε = 2e-6 keeps the normal, 2.5e-7 (and 1e-7) zero it
            for (eps, kept) in [(2e-6f32, true), (2.5e-7, false), (1e-7, false)] {
                let w = SkinWeights::from_lists(&[vec![(0, 0.5 + eps), (1, 0.5 - eps)]]).unwrap();
                skin_normals_lbs(&[2.0 * Vec3::X], &w, &mats, &mut out).unwrap();
                let want = if kept { Vec3::X } else { Vec3::ZERO };
                assert!(
                    (out[0] - want).length() < 1e-3,
                    "S {scale} ε {eps}: {}",
                    out[0]
                );
            }
        }
    }

    /// A vertex so far from every bone that each ω underflows to 0 follows its nearest bone.
    #[test]
    fn a_vertex_beyond_every_weight_follows_its_nearest_bone() {
        let s = two_bones();
        let segs = bone_segments(&s, &s.rest_pose()).unwrap();
        assert_eq!(gaussian(1000.0, 0.01), 0.0);
        let (w, _) =
            gaussian_weights(&[Vec3::new(1000.0, 0.0, 0.0)], &segs, Some(0.01), None).unwrap();
        assert_eq!(w.influences(0).collect::<Vec<_>>(), vec![(1, 1.0)]);
    }
}
