//! The four-influence fast path of linear blend skinning, [`skin_lbs4`] (glTF's
//! JOINTS_0/WEIGHTS_0 layout), and its bone-index check.

use glam::{Mat4, Vec3, Vec4};

use super::{SkinWeights, check_lengths, check_matrices};
use crate::error::{Result, SimError};

/// Vertices a group: the lanes of a `Vec4`.
const LANES: usize = 4;

/// Exactly four influences per vertex, glTF's JOINTS_0/WEIGHTS_0 layout: the fast path of
/// [`skin_lbs4`].
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Influences4 {
    /// Four bone indices per vertex.
    pub joints: Vec<[u16; 4]>,
    /// Four weights per vertex, summing to 1.
    pub weights: Vec<[f32; 4]>,
}

impl Influences4 {
    /// The four strongest influences of each vertex of `w`, renormalised (vertices with fewer
    /// are padded with zero weights). Fails for bone indices beyond u16.
    pub fn from_weights(w: &SkinWeights) -> Result<Self> {
        let mut out = Influences4::default();
        for v in 0..w.len() {
            let mut inf: Vec<(usize, f32)> = w.influences(v).collect();
            inf.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
            inf.truncate(4);
            let sum: f32 = inf.iter().map(|x| x.1).sum();
            let (mut j, mut wt) = ([0u16; 4], [0f32; 4]);
            for (k, (b, x)) in inf.into_iter().enumerate() {
                j[k] = u16::try_from(b).map_err(|_| SimError::InvalidParameter {
                    name: "bone index",
                    value: b as f64,
                    reason: "four-influence skinning indexes bones with u16",
                })?;
                wt[k] = x / sum;
            }
            out.joints.push(j);
            out.weights.push(wt);
        }
        Ok(out)
    }
}

/// Linear blend skinning with four influences per vertex, v' = Σ ωᵢ (Mᵢ v) (Skript 6.2.3),
/// positions into `out`.
///
/// A vertex on its own goes through glam's SIMD `Vec4`: each bone moves it as one column sum,
/// Mᵢ(x, y, z, 1) = c₀x + c₁y + c₂z + c₃, and the four results are blended — 16 products, where
/// blending the 4×4 matrices first takes 19. Four consecutive vertices that name the same four
/// bones in the same order (neighbours on a mesh often do: the vertices of one ring of a limb)
/// go through the four lanes together, one vertex a lane, with each bone's twelve
/// affine entries splatted once a call: no lane is spent on the homogeneous row, 12 products a
/// vertex. Both evaluate each coordinate with the same operations in the same order, so a
/// vertex gets the same bits either way; large meshes are split across rayon's threads with
/// the `parallel` feature, with the same bits too.
///
/// Errors: lengths that differ, a bone matrix that is not finite, a joint index without a
/// matrix; `out` is written only when the input passes.
///
/// The arm of the [module example](super), bent 90° at the elbow, in glTF's layout:
///
/// ```
/// use cgar_sim::anim::skeleton::Skeleton;
/// use cgar_sim::anim::skinning::{Influences4, bone_matrices, bone_segments};
/// use cgar_sim::anim::skinning::{nearest_bone_weights, skin_lbs4};
/// use glam::Vec3;
/// let arm = Skeleton::chain(&[(1.0, Vec3::Z), (1.0, Vec3::Z)])?;
/// let mesh = [Vec3::new(0.5, 0.2, 0.0), Vec3::new(1.9, 0.2, 0.0)];
/// let weights = nearest_bone_weights(&mesh, &bone_segments(&arm, &arm.rest_pose())?)?;
/// let four = Influences4::from_weights(&weights)?; // one bone each, three weights of 0
/// assert_eq!(four.joints[1][0], 1);
/// let bent = arm.pose_from_angles(&[0.0, 90f32.to_radians()])?;
/// let mut skinned = [Vec3::ZERO; 2];
/// skin_lbs4(&mesh, &four, &bone_matrices(&arm, &bent)?, &mut skinned)?;
/// assert!((skinned[0] - mesh[0]).length() < 1e-6);
/// assert!((skinned[1] - Vec3::new(0.8, 0.9, 0.0)).length() < 1e-5);
/// # Ok::<(), cgar_sim::SimError>(())
/// ```
pub fn skin_lbs4(
    rest: &[Vec3],
    inf: &Influences4,
    matrices: &[Mat4],
    out: &mut [Vec3],
) -> Result<()> {
    check_lengths("skin joints", rest.len(), inf.joints.len())?;
    check_lengths("skin weights", rest.len(), inf.weights.len())?;
    check_lengths("skinned output", rest.len(), out.len())?;
    check_matrices(matrices)?;
    check_joints4(&inf.joints, matrices.len())?;
    // 192 bytes a bone, built each call: worth it where the vertices outnumber the bones
    let splat: Vec<SplatBone> = if matrices.len() <= rest.len() {
        matrices.iter().map(SplatBone::new).collect()
    } else {
        Vec::new()
    };
    let block = |rest: &[Vec3], joints: &[[u16; 4]], weights: &[[f32; 4]], out: &mut [Vec3]| {
        skin_block(rest, joints, weights, matrices, &splat, out);
    };
    #[cfg(feature = "parallel")]
    {
        use rayon::prelude::*;
        // a multiple of LANES, so the groups are the same on one thread or many
        const CHUNK: usize = 8192;
        if rest.len() > 2 * CHUNK {
            rest.par_chunks(CHUNK)
                .zip(inf.joints.par_chunks(CHUNK))
                .zip(inf.weights.par_chunks(CHUNK))
                .zip(out.par_chunks_mut(CHUNK))
                .for_each(|(((r, j), w), o)| block(r, j, w, o));
            return Ok(());
        }
    }
    block(rest, &inf.joints, &inf.weights, out);
    Ok(())
}

/// One bone's affine entries, each splatted across the lanes: `e[4·r + c]` is row r, column c
/// of the matrix (rows 0 to 2; the homogeneous row is not needed).
#[derive(Debug, Clone, Copy)]
struct SplatBone {
    e: [Vec4; 12],
}

impl SplatBone {
    fn new(m: &Mat4) -> Self {
        Self {
            e: std::array::from_fn(|i| Vec4::splat(m.col(i % 4)[i / 4])),
        }
    }
}

/// Skins one run of vertices: a group of four that name the same bones in the same order takes
/// the lanes together (where `splat` was built), every other vertex goes alone.
fn skin_block(
    rest: &[Vec3],
    joints: &[[u16; 4]],
    weights: &[[f32; 4]],
    matrices: &[Mat4],
    splat: &[SplatBone],
    out: &mut [Vec3],
) {
    let groups = rest
        .chunks(LANES)
        .zip(joints.chunks(LANES))
        .zip(weights.chunks(LANES))
        .zip(out.chunks_mut(LANES));
    for (((p, j), w), o) in groups {
        if let (Ok(p), Ok(w), Ok(o)) = (
            <&[Vec3; LANES]>::try_from(p),
            <&[[f32; 4]; LANES]>::try_from(w),
            <&mut [Vec3; LANES]>::try_from(&mut *o),
        ) && !splat.is_empty()
            && j.iter().all(|b| *b == j[0])
        {
            *o = four_sharing_bones(p, j[0], w, splat);
            continue;
        }
        for (((p, j), w), o) in p.iter().zip(j).zip(w).zip(o.iter_mut()) {
            *o = one_vertex(*p, j, w, matrices);
        }
    }
}

/// One vertex in the lanes of a `Vec4`: lane r of bone k's column sum is row r of Mₖ(p, 1).
#[inline]
fn one_vertex(p: Vec3, j: &[u16; 4], w: &[f32; 4], matrices: &[Mat4]) -> Vec3 {
    let (x, y, z) = (Vec4::splat(p.x), Vec4::splat(p.y), Vec4::splat(p.z));
    // the pairs shorten the chains of dependent adds
    let moved = |k: usize| {
        let m = &matrices[j[k] as usize];
        (m.x_axis * x + m.y_axis * y) + (m.z_axis * z + m.w_axis)
    };
    let v = (moved(0) * w[0] + moved(1) * w[1]) + (moved(2) * w[2] + moved(3) * w[3]);
    v.truncate()
}

/// Four vertices that name the same bones, one a lane: row r of bone k moves all four at once,
/// with the same operations in the same order as [`one_vertex`]'s lane r.
#[inline]
fn four_sharing_bones(
    p: &[Vec3; LANES],
    bones: [u16; 4],
    w: &[[f32; 4]; LANES],
    splat: &[SplatBone],
) -> [Vec3; LANES] {
    let x = Vec4::new(p[0].x, p[1].x, p[2].x, p[3].x);
    let y = Vec4::new(p[0].y, p[1].y, p[2].y, p[3].y);
    let z = Vec4::new(p[0].z, p[1].z, p[2].z, p[3].z);
    // column l is vertex l's weights, so row k holds every lane's weight of its k-th bone
    let by_bone = Mat4::from_cols_array_2d(w).transpose();
    let moved = |k: usize| {
        let e = &splat[bones[k] as usize].e;
        let row = |r: usize| (e[4 * r] * x + e[4 * r + 1] * y) + (e[4 * r + 2] * z + e[4 * r + 3]);
        [row(0), row(1), row(2)]
    };
    let (a, b, c, d) = (moved(0), moved(1), moved(2), moved(3));
    let blend = |r: usize| {
        (a[r] * by_bone.x_axis + b[r] * by_bone.y_axis)
            + (c[r] * by_bone.z_axis + d[r] * by_bone.w_axis)
    };
    let (bx, by, bz) = (blend(0), blend(1), blend(2));
    std::array::from_fn(|l| Vec3::new(bx[l], by[l], bz[l]))
}

/// No joint index of `joints` at or beyond `n_bones`. A branch-free fold over the indices
/// (the saturating subtraction vectorises) clears a valid mesh in a sixth of an early-exit
/// search's time on 100 000 vertices; the search runs only where the fold found a bad index,
/// to name it.
fn check_joints4(joints: &[[u16; 4]], n_bones: usize) -> Result<()> {
    let flat = joints.as_flattened();
    let cleared = match u16::try_from(n_bones) {
        Ok(0) => false,
        Ok(n) => flat.iter().fold(0, |acc, &j| acc | j.saturating_sub(n - 1)) == 0,
        // more matrices than a u16 can index: every index has one
        Err(_) => true,
    };
    if cleared {
        return Ok(());
    }
    match flat.iter().find(|j| usize::from(**j) >= n_bones) {
        Some(j) => Err(SimError::InvalidParameter {
            name: "bone index",
            value: f64::from(*j),
            reason: "a weight refers to a bone that has no matrix",
        }),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    use super::super::tests::cylinder;
    use super::super::{bone_matrices, bone_segments, gaussian_weights, skin_lbs};
    use super::*;
    use crate::anim::skeleton::Skeleton;

    #[test]
    fn four_influence_path_matches_the_general_one() {
        let s = Skeleton::chain(&[
            (0.5, Vec3::Z),
            (0.5, Vec3::Y),
            (0.5, Vec3::Z),
            (0.5, Vec3::X),
            (0.5, Vec3::Z),
        ])
        .unwrap();
        let segs = bone_segments(&s, &s.rest_pose()).unwrap();
        let verts = cylinder(2000, 16);
        let (w, _) = gaussian_weights(&verts, &segs, Some(0.2), Some(4)).unwrap();
        let inf = Influences4::from_weights(&w).unwrap();
        let m = bone_matrices(
            &s,
            &s.pose_from_angles(&[0.3, -0.5, 0.8, 1.0, -0.2]).unwrap(),
        )
        .unwrap();
        let (mut a, mut b) = (vec![Vec3::ZERO; verts.len()], vec![Vec3::ZERO; verts.len()]);
        skin_lbs(&verts, &w, &m, &mut a).unwrap();
        skin_lbs4(&verts, &inf, &m, &mut b).unwrap();
        assert!(a.iter().zip(&b).all(|(x, y)| (*x - *y).length() < 1e-5));
        assert!(skin_lbs4(&verts, &inf, &m[..2], &mut b).is_err());
    }

    /// Each vertex skinned alone (a run shorter than a group goes vertex by vertex).
    fn one_by_one(rest: &[Vec3], inf: &Influences4, m: &[Mat4]) -> Vec<Vec3> {
        (0..rest.len())
            .map(|v| {
                let one = Influences4 {
                    joints: vec![inf.joints[v]],
                    weights: vec![inf.weights[v]],
                };
                let mut o = [Vec3::ZERO];
                skin_lbs4(&rest[v..=v], &one, m, &mut o).unwrap();
                o[0]
            })
            .collect()
    }

    fn bits(v: &[Vec3]) -> Vec<[u32; 3]> {
        v.iter().map(|p| p.to_array().map(f32::to_bits)).collect()
    }

    /// Groups of four that share their bones give every vertex the bits it gets alone; groups
    /// broken by one vertex that names the same bones in another order, and a tail of three,
    /// go vertex by vertex.
    #[test]
    fn grouped_lanes_give_each_vertex_its_own_bits() {
        let s = Skeleton::chain(&[(0.5, Vec3::Z), (0.5, Vec3::Y), (0.5, Vec3::X)]).unwrap();
        let segs = bone_segments(&s, &s.rest_pose()).unwrap();
        // rings of 16 share their bones; 41 rings and 3 more vertices: a tail of 3
        let mut verts = cylinder(40, 16);
        verts.extend([
            Vec3::new(0.3, 0.1, 0.0),
            Vec3::new(0.9, 0.0, 0.1),
            Vec3::ZERO,
        ]);
        let (w, _) = gaussian_weights(&verts, &segs, Some(0.3), Some(4)).unwrap();
        let mut inf = Influences4::from_weights(&w).unwrap();
        for v in (5..verts.len()).step_by(23) {
            inf.joints[v].swap(0, 1);
            inf.weights[v].swap(0, 1);
        }
        let shared = inf
            .joints
            .chunks_exact(LANES)
            .filter(|j| j.iter().all(|b| *b == j[0]))
            .count();
        assert!(shared > 100 && shared < verts.len() / LANES, "{shared}");
        let m = bone_matrices(&s, &s.pose_from_angles(&[0.4, -0.7, 1.1]).unwrap()).unwrap();
        let mut all = vec![Vec3::ZERO; verts.len()];
        skin_lbs4(&verts, &inf, &m, &mut all).unwrap();
        assert_eq!(bits(&all), bits(&one_by_one(&verts, &inf, &m)));
        // and the general path agrees to rounding
        let mut general = vec![Vec3::ZERO; verts.len()];
        skin_lbs(&verts, &w, &m, &mut general).unwrap();
        let worst = all
            .iter()
            .zip(&general)
            .map(|(a, b)| (*a - *b).length())
            .fold(0.0, f32::max);
        assert!(worst < 1e-5, "{worst}");
    }

    /// Four vertices that name bones [0, 1, 1, 0] — the identity and a quarter turn about z
    /// followed by t = (1, 2, 3), written with exact entries — and a fifth alone, by hand.
    #[test]
    fn a_group_and_a_tail_by_hand() {
        let turn = Mat4::from_cols(Vec4::Y, -Vec4::X, Vec4::Z, Vec4::new(1.0, 2.0, 3.0, 1.0));
        let m = [Mat4::IDENTITY, turn];
        let rest = [Vec3::X, Vec3::X, Vec3::Y, Vec3::new(2.0, 4.0, 0.5), Vec3::Z];
        let inf = Influences4 {
            joints: vec![[0, 1, 1, 0]; 5],
            weights: vec![
                [1.0, 0.0, 0.0, 0.0],
                [0.25, 0.25, 0.25, 0.25],
                [0.0, 0.75, 0.25, 0.0],
                [0.5, 0.125, 0.375, 0.0],
                [0.0, 0.5, 0.0, 0.5],
            ],
        };
        // turn·(x, y, z) = (1 − y, 2 + x, 3 + z)
        let want = [
            Vec3::X,                   // unmoved
            Vec3::new(1.0, 1.5, 1.5),  // ½ (1, 0, 0) + ½ (1, 3, 3)
            Vec3::new(0.0, 2.0, 3.0),  // turned alone
            Vec3::new(-0.5, 4.0, 2.0), // ½ (2, 4, ½) + ½ (−3, 4, 3.5)
            Vec3::new(0.5, 1.0, 2.5),  // ½ (0, 0, 1) + ½ (1, 2, 4)
        ];
        // 2 bones, 5 vertices: the group goes through the lanes
        let mut out = [Vec3::ZERO; 5];
        skin_lbs4(&rest, &inf, &m, &mut out).unwrap();
        assert_eq!(out, want);
        // more bones than vertices: no splatted table, every vertex alone, the same answer
        let many = [
            Mat4::IDENTITY,
            turn,
            Mat4::ZERO,
            Mat4::ZERO,
            Mat4::ZERO,
            Mat4::ZERO,
        ];
        skin_lbs4(&rest, &inf, &many, &mut out).unwrap();
        assert_eq!(out, want);
    }

    /// A joint index at the number of matrices is refused and named, wherever it stands and
    /// whatever the number of bones; more matrices than u16 indexes admit every index.
    #[test]
    fn joint_indices_without_a_matrix() {
        let value = |r: Result<()>| match r {
            Err(SimError::InvalidParameter { name, value, .. }) => {
                assert_eq!(name, "bone index");
                value
            }
            other => panic!("{other:?}"),
        };
        let mut joints = vec![[0u16, 1, 2, 3]; 9];
        assert!(check_joints4(&joints, 4).is_ok());
        assert_eq!(value(check_joints4(&joints, 3)), 3.0);
        joints[7] = [0, 11, 1, 7];
        assert_eq!(value(check_joints4(&joints, 4)), 11.0);
        assert!(check_joints4(&joints, 12).is_ok());
        assert_eq!(value(check_joints4(&joints, 11)), 11.0);
        assert_eq!(value(check_joints4(&joints, 0)), 0.0);
        assert!(check_joints4(&[], 0).is_ok());
        let top = vec![[u16::MAX; 4]; 2];
        assert_eq!(value(check_joints4(&top, 65535)), 65535.0);
        assert!(check_joints4(&top, 65536).is_ok());
        assert!(check_joints4(&top, 70000).is_ok());
        // through the public function: no output written on a refusal
        let rest = [Vec3::ONE; 9];
        let inf = Influences4 {
            joints,
            weights: vec![[0.25; 4]; 9],
        };
        let mut out = [Vec3::NAN; 9];
        assert!(skin_lbs4(&rest, &inf, &[Mat4::IDENTITY; 11], &mut out).is_err());
        assert!(out.iter().all(|p| p.x.is_nan()));
    }
}
