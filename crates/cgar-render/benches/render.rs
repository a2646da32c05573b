//! Renderer benchmarks: `cargo bench -p cgar-render --bench render`.
//!
//! - `bvh/build_1M_triangles`: the picking BVH over a 1M-triangle sphere;
//! - `bvh/cast_100k`: 100 000 random rays against a 100k-triangle sphere, both cores
//!   (throughput in rays/s);
//! - `frame/sphere_100k_1024x768`: one offscreen frame with readback (skipped without a GPU).

// A benchmark aborts on a broken setup; criterion_group! generates undocumented items.
#![allow(clippy::expect_used, missing_docs)]

use std::hint::black_box;

use cgar_math::camera::{GpuCamera, GpuPipeline};
use cgar_math::geometry::Ray;
use cgar_render::mesh::Mesh;
use cgar_render::picking::PickScene;
use cgar_render::renderer::{DirectionalLight, DrawItem, GpuMesh, Material, Renderer};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use glam::{Mat4, Vec3, Vec4};

fn bvh(c: &mut Criterion) {
    let mut g = c.benchmark_group("bvh");
    g.sample_size(10);
    let big = Mesh::uv_sphere(1.0, 708, 708).expect("sphere"); // 1.0M triangles
    g.throughput(Throughput::Elements(big.triangle_count() as u64));
    g.bench_function("build_1M_triangles", |b| {
        b.iter(|| black_box(PickScene::build(&[(&big, Mat4::IDENTITY)]).expect("bvh")))
    });
    let sphere = Mesh::uv_sphere(1.0, 224, 224).expect("sphere"); // 100k triangles
    let scene = PickScene::build(&[(&sphere, Mat4::IDENTITY)]).expect("bvh");
    let mut s = 99u64;
    let mut rnd = || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((s >> 40) as f32 / (1u64 << 24) as f32) * 2.0 - 1.0
    };
    let rays: Vec<Ray<Vec3>> = (0..100_000)
        .filter_map(|_| {
            Ray::through(
                Vec3::new(rnd(), rnd(), rnd()).normalize() * 3.0,
                Vec3::new(rnd(), rnd(), rnd()) * 0.8,
            )
            .ok()
        })
        .collect();
    g.throughput(Throughput::Elements(rays.len() as u64));
    g.bench_function("cast_100k", |b| {
        b.iter(|| black_box(scene.cast_many(&rays)))
    });
    g.finish();
}

fn frame(c: &mut Criterion) {
    let Ok(gpu) = cgar_render::gpu::Gpu::new() else {
        eprintln!("SKIPPED frame benchmark: no GPU adapter");
        return;
    };
    let renderer = Renderer::new(&gpu).expect("pipeline");
    let sphere =
        GpuMesh::upload(&gpu, &Mesh::uv_sphere(1.0, 224, 224).expect("sphere")).expect("upload");
    let cam = GpuCamera {
        eye: Vec3::new(0.0, 0.5, 3.0),
        ..Default::default()
    };
    let pipe = GpuPipeline::new(&cam, 1024, 768).expect("camera");
    let items = [DrawItem {
        mesh: &sphere,
        world_from_object: Mat4::IDENTITY,
        material: Material::default(),
        texture: None,
    }];
    let mut g = c.benchmark_group("frame");
    g.sample_size(10);
    g.bench_function("sphere_100k_1024x768", |b| {
        b.iter(|| {
            black_box(
                renderer
                    .render(
                        &gpu,
                        &pipe,
                        cam.eye,
                        &DirectionalLight::default(),
                        Vec4::ZERO,
                        &items,
                    )
                    .expect("frame"),
            )
        })
    });
    g.finish();
}

criterion_group!(benches, bvh, frame);
criterion_main!(benches);
