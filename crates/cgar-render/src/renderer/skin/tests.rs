//! Skinned meshes' checks and the palette's limit.

use super::*;
use crate::gpu::gpu_or_skip;

fn triangle() -> Mesh {
    Mesh::new(
        vec![Vec3::ZERO, Vec3::X, Vec3::Y],
        vec![Vec3::Z; 3],
        vec![0, 1, 2],
    )
    .unwrap()
}

fn on(joints: [u16; 4], weights: [f32; 4]) -> SkinInfluence {
    SkinInfluence { joints, weights }
}

/// Each bad input is refused with what is wrong; nothing panics.
#[test]
fn bad_skins_and_poses_are_errors_that_say_why() {
    let Some(gpu) = gpu_or_skip("bad_skins_and_poses_are_errors_that_say_why") else {
        return;
    };
    let one = on([0; 4], [1.0, 0.0, 0.0, 0.0]);
    let upload = |inf: &[SkinInfluence], joints| {
        GpuMesh::upload_skinned(&gpu, &triangle(), inf, joints)
            .unwrap_err()
            .to_string()
    };
    assert!(upload(&[one; 2], 1).contains("2 influences for 3 vertices"));
    assert!(upload(&[one; 3], 0).contains("without joints"));
    let bad = [
        (on([0; 4], [-0.5, 1.5, 0.0, 0.0]), "non-negative"),
        (on([0; 4], [f32::NAN, 1.0, 0.0, 0.0]), "finite"),
        (on([0; 4], [0.0; 4]), "all four weights are 0"),
        (
            on([0, 3, 0, 0], [0.5, 0.5, 0.0, 0.0]),
            "joint 3 of a skin of 2",
        ),
    ];
    for (inf, says) in bad {
        let e = upload(&[one, inf, one], 2);
        assert!(e.contains("vertex 1") && e.contains(says), "{e}");
    }
    let plain = GpuMesh::upload(&gpu, &triangle()).unwrap();
    assert_eq!(plain.joint_count(), None);
    assert!(
        plain
            .pose(&gpu, SkinPose::Linear(&[Mat4::IDENTITY]))
            .unwrap_err()
            .to_string()
            .contains("without a skin")
    );
    let renderer = Renderer::new(&gpu).unwrap();
    assert!(renderer.capture_skinned(&gpu, &plain).is_err());
    let skinned = GpuMesh::upload_skinned(&gpu, &triangle(), &[one; 3], 2).unwrap();
    assert_eq!(skinned.joint_count(), Some(2));
    let pose_error = |pose: SkinPose<'_>| skinned.pose(&gpu, pose).unwrap_err().to_string();
    assert!(pose_error(SkinPose::Linear(&[Mat4::IDENTITY])).contains("1 joints for a skin of 2"));
    let nan = Mat4::from_translation(Vec3::new(f32::NAN, 0.0, 0.0));
    assert!(pose_error(SkinPose::Linear(&[Mat4::IDENTITY, nan])).contains("joint 1"));
    let unit = (Quat::IDENTITY, Quat::from_xyzw(0.0, 0.0, 0.0, 0.0));
    let long = (Quat::from_xyzw(0.0, 0.0, 0.0, 2.0), unit.1);
    assert!(pose_error(SkinPose::DualQuaternion(&[unit, long])).contains("joint 1"));
    let inf = (
        Quat::IDENTITY,
        Quat::from_xyzw(f32::INFINITY, 0.0, 0.0, 0.0),
    );
    assert!(pose_error(SkinPose::DualQuaternion(&[inf, unit])).contains("joint 0"));
}

/// By hand: weights (3, 1) are normalised to (¾, ¼), so a vertex at (1, 0, 0) between the
/// identity and a shift by (0, 4, 0) lands at (1, 1, 0); the pose changes the content key;
/// the uniform palette refuses more than 128 joints, the storage one draws them.
#[test]
fn weights_are_normalised_and_the_uniform_palette_has_a_limit() {
    let Some(gpu) = gpu_or_skip("weights_are_normalised_and_the_uniform_palette_has_a_limit")
    else {
        return;
    };
    let renderer = Renderer::new(&gpu).unwrap();
    let inf = on([0, 1, 0, 0], [3.0, 1.0, 0.0, 0.0]);
    let mesh = GpuMesh::upload_skinned(&gpu, &triangle(), &[inf; 3], 2).unwrap();
    let key = mesh.content_key();
    let shift = Mat4::from_translation(Vec3::new(0.0, 4.0, 0.0));
    mesh.pose(&gpu, SkinPose::Linear(&[Mat4::IDENTITY, shift]))
        .unwrap();
    assert_ne!(mesh.content_key(), key);
    let (p, n) = renderer.capture_skinned(&gpu, &mesh).unwrap();
    assert!(
        (p[1] - Vec3::new(1.0, 1.0, 0.0)).length() < 1e-6,
        "{}",
        p[1]
    );
    assert!((n[1] - Vec3::Z).length() < 1e-6, "{}", n[1]);

    let many = SkinPalette::UNIFORM_JOINTS + 1;
    let last = on([many as u16 - 1, 0, 0, 0], [1.0, 0.0, 0.0, 0.0]);
    let big = GpuMesh::upload_skinned(&gpu, &triangle(), &[last; 3], many).unwrap();
    let mut pose = vec![Mat4::IDENTITY; many];
    pose[many - 1] = shift;
    big.pose(&gpu, SkinPose::Linear(&pose)).unwrap();
    let uniform = Renderer::new(&gpu)
        .unwrap()
        .with_skin_palette(&gpu, SkinPalette::Uniform)
        .unwrap();
    let e = uniform.capture_skinned(&gpu, &big).unwrap_err().to_string();
    assert!(e.contains("129 joints: a uniform palette holds 128"), "{e}");
    if SkinPalette::best(&gpu) == SkinPalette::Storage {
        let (p, _) = renderer.capture_skinned(&gpu, &big).unwrap();
        assert!(
            (p[0] - Vec3::new(0.0, 4.0, 0.0)).length() < 1e-6,
            "{}",
            p[0]
        );
    }
}
