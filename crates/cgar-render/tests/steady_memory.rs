//! Drawing frame after frame holds the process's memory steady. A vertex shader whose control
//! flow read a uniform (the Gouraud switch, before it became a pipeline constant) made
//! lavapipe (Mesa 22.3) compile it again at every draw and keep ~0.16 MB of each compilation:
//! an interactive view grew by tens of megabytes a minute. Its own test binary: the resident size it reads is the
//! whole process's, which other tests running beside it would move.

// a broken fixture aborts the test, as the assertions do
#![allow(clippy::unwrap_used, clippy::panic)]

use cgar_math::camera::{GpuCamera, GpuPipeline};
use cgar_render::gpu::{Gpu, gpu_or_skip};
use cgar_render::mesh::Mesh;
use cgar_render::renderer::{
    DirectionalLight, DrawItem, Frame, GpuMesh, Lights, Material, PointLight, Renderer,
    SkinInfluence, SkinPalette, SkinPose,
};
use cgar_render::shading::ShadingModel;
use glam::{Mat4, Quat, Vec3};

/// The dual part of a rotation about the origin.
const ZERO_DUAL: Quat = Quat::from_xyzw(0.0, 0.0, 0.0, 0.0);

/// The process's resident set in MB (Linux's /proc/self/status, in kB there).
fn resident_mb() -> Option<f64> {
    let status = std::fs::read_to_string("/proc/self/status").ok()?;
    let line = status.lines().find(|l| l.starts_with("VmRSS:"))?;
    let kb: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kb / 1e3)
}

fn target(gpu: &Gpu, format: wgpu::TextureFormat) -> wgpu::TextureView {
    gpu.device
        .create_texture(&wgpu::TextureDescriptor {
            label: Some("steady-memory target"),
            size: wgpu::Extent3d {
                width: 96,
                height: 72,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            view_formats: &[],
        })
        .create_view(&Default::default())
}

/// Every lit draw the renderer has — each shading model, four point lights, a skinned mesh
/// posed anew every frame by linear blending and by dual quaternions, through each joint
/// palette the device offers — 300 frames after a warm-up: the process may grow by less than
/// 12 MB. With the Gouraud switch back as a uniform branch it grew by 290 MB here.
#[test]
fn three_hundred_lit_frames_hold_memory_steady() {
    let Some(gpu) = gpu_or_skip("three_hundred_lit_frames_hold_memory_steady") else {
        return;
    };
    if resident_mb().is_none() {
        eprintln!("skipped: no /proc/self/status to read the resident size from");
        return;
    }
    let mut palettes = vec![SkinPalette::Uniform];
    if SkinPalette::best(&gpu) == SkinPalette::Storage {
        palettes.push(SkinPalette::Storage);
    }
    let renderers: Vec<Renderer> = palettes
        .iter()
        .map(|p| {
            Renderer::new(&gpu)
                .unwrap()
                .with_skin_palette(&gpu, *p)
                .unwrap()
        })
        .collect();
    let view = target(&gpu, renderers[0].format());
    let cube = GpuMesh::upload(&gpu, &Mesh::cube(0.4)).unwrap();
    // a cube whose upper half follows joint 1, the rest joint 0
    let skinned_cube = Mesh::cube(0.3);
    let influences: Vec<SkinInfluence> = skinned_cube
        .positions
        .iter()
        .map(|p| SkinInfluence {
            joints: [0, 1, 0, 0],
            weights: if p.y > 0.0 {
                [0.2, 0.8, 0.0, 0.0]
            } else {
                [1.0, 0.0, 0.0, 0.0]
            },
        })
        .collect();
    let skinned = GpuMesh::upload_skinned(&gpu, &skinned_cube, &influences, 2).unwrap();
    let camera = GpuCamera {
        eye: Vec3::new(1.6, 1.2, 2.2),
        ..Default::default()
    };
    let pipe = GpuPipeline::new(&camera, 96, 72).unwrap();
    let points = [0.0f32, 1.0, 2.0, 3.0].map(|k| PointLight {
        position: Vec3::new(k - 1.5, 1.0, 1.0),
        color: Vec3::new(1.0, 0.5 + 0.1 * k, 0.2),
        ..PointLight::default()
    });
    let models = [
        ShadingModel::PerPixel,
        ShadingModel::Gouraud,
        ShadingModel::Flat,
    ];
    let draw = |frame: usize| {
        let angle = frame as f32 * 0.05;
        let twist = Quat::from_rotation_y(angle);
        if frame.is_multiple_of(2) {
            let pose = [Mat4::IDENTITY, Mat4::from_quat(twist)];
            skinned.pose(&gpu, SkinPose::Linear(&pose)).unwrap();
        } else {
            let pose = [(Quat::IDENTITY, ZERO_DUAL), (twist, ZERO_DUAL)];
            skinned.pose(&gpu, SkinPose::DualQuaternion(&pose)).unwrap();
        }
        let items = [
            DrawItem {
                mesh: &cube,
                world_from_object: Mat4::from_rotation_y(angle),
                material: Material::default(),
                texture: None,
            },
            DrawItem {
                mesh: &skinned,
                world_from_object: Mat4::from_translation(Vec3::new(0.6, 0.0, 0.0)),
                material: Material::default(),
                texture: None,
            },
        ];
        for renderer in &renderers {
            let frame = Frame::new(pipe)
                .with_lights(Lights {
                    directional: DirectionalLight::default(),
                    points: &points,
                })
                .with_shading(models[frame % models.len()])
                .with_items(&items);
            renderer.render_into(&gpu, &view, &frame).unwrap();
        }
    };
    let settle = |gpu: &Gpu| {
        gpu.device
            .poll(wgpu::PollType::wait_indefinitely())
            .unwrap()
    };
    for f in 0..60 {
        draw(f);
    }
    settle(&gpu);
    let before = resident_mb().unwrap();
    for f in 60..360 {
        draw(f);
    }
    settle(&gpu);
    let after = resident_mb().unwrap();
    let grown = after - before;
    eprintln!(
        "{} renderer(s), 300 frames: {before:.1} → {after:.1} MB ({grown:+.1} MB)",
        renderers.len()
    );
    assert!(
        grown < 12.0,
        "300 frames grew the process by {grown:.1} MB ({before:.1} → {after:.1})"
    );
}
