//! Cross-crate: skinning in cgar-render's vertex shader against cgar-sim's CPU skinning, the
//! reference (Skript 6.2.3 and Kavan et al. 2007) — CesiumMan's clip by linear blending and
//! a twisted two-bone arm by both rules, through the storage and the uniform joint palette,
//! read back from the vertex shader and drawn.

// the helpers abort the test on a broken fixture, as the tests themselves do
#![allow(clippy::unwrap_used, clippy::panic)]

use cgar::render::gpu::{Gpu, gpu_or_skip};
use cgar::render::mesh::Mesh;
use cgar::render::renderer::{
    DrawItem, Frame, GpuMesh, Renderer, SkinInfluence, SkinPalette, SkinPose,
};
use cgar::sim::anim::gltf::{GltfSkins, SkinnedMesh};
use cgar::sim::anim::skeleton::Skeleton;
use cgar::sim::anim::skinning::{
    DualQuat, SkinWeights, bone_matrices, bone_segments, gaussian_weights, skin_dqs, skin_lbs,
    skin_normals_lbs,
};
use glam::{Mat4, Vec3};

/// The stated parity: positions within 1e-5 of the model's size, unit normals within 1e-5.
const TOLERANCE: f32 = 1e-5;

/// A vertex's influences (at most four, in the weights' own order: the dual quaternion rule
/// aligns signs with the first) for the shader, and the same rows back as SkinWeights.
fn four_influences(weights: &SkinWeights) -> (Vec<SkinInfluence>, SkinWeights) {
    let mut lists = Vec::new();
    let influences = (0..weights.len())
        .map(|v| {
            let row: Vec<(usize, f32)> = weights.influences(v).collect();
            assert!(row.len() <= 4, "vertex {v} has {} influences", row.len());
            let mut inf = SkinInfluence {
                joints: [0; 4],
                weights: [0.0; 4],
            };
            for (k, (b, w)) in row.iter().enumerate() {
                inf.joints[k] = u16::try_from(*b).unwrap();
                inf.weights[k] = *w;
            }
            lists.push(row);
            inf
        })
        .collect();
    (influences, SkinWeights::from_lists(&lists).unwrap())
}

fn renderers(gpu: &Gpu) -> Vec<Renderer> {
    let mut out = vec![
        Renderer::new(gpu)
            .unwrap()
            .with_skin_palette(gpu, SkinPalette::Uniform)
            .unwrap(),
    ];
    if SkinPalette::best(gpu) == SkinPalette::Storage {
        out.push(
            Renderer::new(gpu)
                .unwrap()
                .with_skin_palette(gpu, SkinPalette::Storage)
                .unwrap(),
        );
    }
    out
}

/// The largest position difference relative to the largest |p| of the reference.
fn position_error(gpu: &[Vec3], cpu: &[Vec3]) -> f32 {
    assert_eq!(gpu.len(), cpu.len());
    let scale = cpu.iter().map(|p| p.length()).fold(0.0, f32::max);
    gpu.iter()
        .zip(cpu)
        .map(|(a, b)| (*a - *b).length())
        .fold(0.0, f32::max)
        / scale
}

/// The largest difference of unit normals (the shader's, normalised; vertices whose reference
/// normal collapsed to zero are left out).
fn normal_error(gpu: &[Vec3], cpu: &[Vec3]) -> f32 {
    gpu.iter()
        .zip(cpu)
        .filter(|(_, c)| **c != Vec3::ZERO)
        .map(|(g, c)| (g.normalize() - *c).length())
        .fold(0.0, f32::max)
}

/// A glTF mesh uploaded with its skin and posed by `matrices` (not yet captured), its bind
/// pose, and cgar-sim's linear blend of its positions and normals.
fn skinned_both_ways(
    gpu: &Gpu,
    mesh: &SkinnedMesh,
    matrices: &[Mat4],
) -> (GpuMesh, Mesh, Vec<Vec3>, Vec<Vec3>) {
    let (influences, weights) = four_influences(&mesh.weights);
    let mut cpu = vec![Vec3::ZERO; mesh.positions.len()];
    skin_lbs(&mesh.positions, &weights, matrices, &mut cpu).unwrap();
    let mut cpu_normals = vec![Vec3::ZERO; mesh.normals.len()];
    skin_normals_lbs(&mesh.normals, &weights, matrices, &mut cpu_normals).unwrap();
    let bind = Mesh::new(
        mesh.positions.clone(),
        mesh.normals.clone(),
        mesh.indices.clone(),
    )
    .unwrap();
    let g = GpuMesh::upload_skinned(gpu, &bind, &influences, mesh.joints.len()).unwrap();
    g.pose(gpu, SkinPose::Linear(matrices)).unwrap();
    (g, bind, cpu, cpu_normals)
}

fn cesium() -> GltfSkins {
    GltfSkins::load(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("assets/models/CesiumMan/CesiumMan.gltf"),
    )
    .unwrap()
}

#[test]
fn cesium_man_skinned_on_the_gpu_equals_the_cpu_reference() {
    let Some(gpu) = gpu_or_skip("cesium_man_skinned_on_the_gpu_equals_the_cpu_reference") else {
        return;
    };
    let skins = cesium();
    for renderer in renderers(&gpu) {
        for t in [0.0, 0.7, 1.6] {
            let globals = skins.global_transforms(&skins.local_transforms(Some(0), t).unwrap());
            for (m, mesh) in skins.meshes.iter().enumerate() {
                let matrices = skins.joint_matrices(m, &globals).unwrap();
                let (g, _, cpu, cpu_normals) = skinned_both_ways(&gpu, mesh, &matrices);
                let (positions, normals) = renderer.capture_skinned(&gpu, &g).unwrap();
                let (pe, ne) = (
                    position_error(&positions, &cpu),
                    normal_error(&normals, &cpu_normals),
                );
                let palette = renderer.skin_palette();
                eprintln!(
                    "CesiumMan mesh {m} {palette:?} t = {t}: positions {pe:.2e}, normals {ne:.2e}"
                );
                assert!(
                    pe <= TOLERANCE,
                    "{palette:?} t = {t}: positions off by {pe:e}"
                );
                assert!(
                    ne <= TOLERANCE,
                    "{palette:?} t = {t}: normals off by {ne:e}"
                );
                // the clip moves him: the comparison is not between two rest poses
                if t > 0.0 {
                    assert!(position_error(&mesh.positions, &cpu) > 1e-2);
                }
            }
        }
    }
}

/// The twisted arm (Skript 6.2's two bones, the second turned 120° about its own axis, the
/// whole moved off the origin): Gaussian weights over both bones, skinned by both rules, the
/// second joint's dual quaternion given with the opposite sign.
#[test]
fn the_twisted_arm_by_both_rules_equals_the_cpu_reference() {
    let Some(gpu) = gpu_or_skip("the_twisted_arm_by_both_rules_equals_the_cpu_reference") else {
        return;
    };
    let arm = Skeleton::chain(&[(1.0, Vec3::Z), (1.0, Vec3::X)]).unwrap();
    let mesh = Mesh::cylinder(0.2, 2.0, 40, 24).unwrap();
    let bones = bone_segments(&arm, &arm.rest_pose()).unwrap();
    let (weights, _) = gaussian_weights(&mesh.positions, &bones, None, None).unwrap();
    let (influences, weights) = four_influences(&weights);
    let pose = arm
        .pose_from_angles(&[20f32.to_radians(), 120f32.to_radians()])
        .unwrap();
    // the whole arm also carried away from the origin, so the motions translate as well
    let carry = Mat4::from_translation(Vec3::new(0.3, -0.2, 0.5));
    let matrices: Vec<Mat4> = bone_matrices(&arm, &pose)
        .unwrap()
        .into_iter()
        .map(|m| carry * m)
        .collect();
    let dqs: Vec<_> = matrices
        .iter()
        .enumerate()
        .map(|(i, m)| {
            let d = DualQuat::from_rigid(m).unwrap();
            // the second joint's dual quaternion negated: the same motion (q and −q rotate
            // alike), which the blend must align with the first joint's before adding
            let s = if i == 1 { -1.0 } else { 1.0 };
            (d.real * s, d.dual * s)
        })
        .collect();
    assert!(dqs[0].0.dot(dqs[1].0) < 0.0);
    let mut lbs = vec![Vec3::ZERO; mesh.positions.len()];
    skin_lbs(&mesh.positions, &weights, &matrices, &mut lbs).unwrap();
    let mut dq = vec![Vec3::ZERO; mesh.positions.len()];
    skin_dqs(&mesh.positions, &weights, &matrices, &mut dq).unwrap();
    // the two rules differ here by far more than the tolerance (LBS collapses the twist)
    assert!(position_error(&lbs, &dq) > 1e-2);
    for renderer in renderers(&gpu) {
        let g = GpuMesh::upload_skinned(&gpu, &mesh, &influences, 2).unwrap();
        let palette = renderer.skin_palette();
        g.pose(&gpu, SkinPose::Linear(&matrices)).unwrap();
        let (p, _) = renderer.capture_skinned(&gpu, &g).unwrap();
        let e = position_error(&p, &lbs);
        eprintln!("arm {palette:?} linear: {e:.2e}");
        assert!(e <= TOLERANCE, "{palette:?} linear: off by {e:e}");
        g.pose(&gpu, SkinPose::DualQuaternion(&dqs)).unwrap();
        let (p, n) = renderer.capture_skinned(&gpu, &g).unwrap();
        let e = position_error(&p, &dq);
        eprintln!("arm {palette:?} dual quaternion: {e:.2e}");
        assert!(e <= TOLERANCE, "{palette:?} dual quaternion: off by {e:e}");
        // normals turn rigidly with the blended rotation: still unit length
        assert!(n.iter().all(|n| (n.length() - 1.0).abs() < 1e-5));
    }
}

/// A drawn frame: CesiumMan skinned in the vertex shader looks like CesiumMan skinned on the
/// CPU and uploaded (the renderer's golden tolerance: rasterising positions a few ulps apart
/// flips at most a few edge pixels), and unlike him at rest.
#[test]
fn a_frame_skinned_on_the_gpu_looks_like_the_cpu_skinned_one() {
    let Some(gpu) = gpu_or_skip("a_frame_skinned_on_the_gpu_looks_like_the_cpu_skinned_one") else {
        return;
    };
    let skins = cesium();
    let globals = skins.global_transforms(&skins.local_transforms(Some(0), 0.7).unwrap());
    let mesh = &skins.meshes[0];
    let matrices = skins.joint_matrices(0, &globals).unwrap();
    let (skinned, bind, cpu, cpu_normals) = skinned_both_ways(&gpu, mesh, &matrices);
    let at_rest = GpuMesh::upload(&gpu, &bind).unwrap();
    let on_cpu = GpuMesh::upload(
        &gpu,
        &Mesh::new(cpu.clone(), cpu_normals, mesh.indices.clone()).unwrap(),
    )
    .unwrap();
    let camera = cgar::render::renderer::framing_camera(
        &cgar::math::geometry::Aabb::from_points(cpu.iter().copied()).unwrap(),
        0.8,
    );
    let pipeline = cgar::math::camera::GpuPipeline::new(&camera, 200, 200).unwrap();
    let draw = |renderer: &Renderer, m: &GpuMesh| {
        let items = [DrawItem {
            mesh: m,
            world_from_object: Mat4::IDENTITY,
            material: Default::default(),
            texture: None,
        }];
        renderer
            .render(&gpu, &Frame::new(pipeline).with_items(&items))
            .unwrap()
    };
    for renderer in renderers(&gpu) {
        skinned.pose(&gpu, SkinPose::Linear(&matrices)).unwrap();
        let (a, b, rest) = (
            draw(&renderer, &skinned),
            draw(&renderer, &on_cpu),
            draw(&renderer, &at_rest),
        );
        let differ = |x: &image::RgbaImage, y: &image::RgbaImage| {
            x.pixels()
                .zip(y.pixels())
                .filter(|(p, q)| (0..3).any(|c| p.0[c].abs_diff(q.0[c]) > 24))
                .count()
        };
        let palette = renderer.skin_palette();
        assert!(
            differ(&a, &b) <= 200 * 200 / 2000,
            "{palette:?}: {} pixels differ",
            differ(&a, &b)
        );
        assert!(differ(&a, &rest) > 500, "{palette:?}: he did not move");
    }
}
