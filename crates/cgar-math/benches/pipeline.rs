//! The batch camera pipeline against a plain memory copy of the same bytes.
//!
//! `cargo bench -p cgar-math --bench pipeline`. Both functions read 1M points (12 MB) and
//! write 1M results (12 MB); the copy is the bandwidth limit the projection is measured
//! against (target: at least half its throughput). `project_*` use both cores through rayon
//! (the default `parallel` feature); `project_gpu_single_thread` is the same kernel on one.

// A benchmark aborts on a broken setup; criterion_group! generates undocumented items.
#![allow(clippy::expect_used, missing_docs)]

use std::hint::black_box;

use cgar_math::camera::{
    GpuCamera, GpuPipeline, Intrinsics, LectureCamera, LecturePipeline, PixelProjection,
};
use cgar_math::glam::{DMat4, DVec3, Mat4, Vec3};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};

const N: usize = 1_000_000;

fn points() -> Vec<Vec3> {
    // A deterministic cloud in front of the camera (a few behind it, exercising that path).
    let mut s = 0x9E37_79B9_7F4A_7C15u64;
    let mut next = || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 40) as f32 / (1u64 << 24) as f32 * 2.0 - 1.0
    };
    (0..N)
        .map(|_| Vec3::new(next() * 2.0, next() * 2.0, next() * 2.0))
        .collect()
}

fn bench(c: &mut Criterion) {
    let pts = points();
    let mut out = vec![Vec3::ZERO; N];
    let cam = GpuCamera {
        eye: Vec3::new(0.5, 1.0, 6.0),
        ..GpuCamera::default()
    };
    let gpu = GpuPipeline::new(&cam, 1280, 720).expect("valid camera");
    let gpu_proj = PixelProjection::gpu(&gpu, Mat4::from_rotation_y(0.3));
    let lcam = LectureCamera::look_at(DVec3::new(0.5, 1.0, 6.0), DVec3::ZERO, DVec3::Y)
        .expect("valid camera");
    let lecture = LecturePipeline::new(
        lcam,
        1.0,
        Intrinsics::from_fovy(1280, 720, 1.0).expect("valid"),
    )
    .expect("valid pipeline");
    let lecture_proj = PixelProjection::lecture(&lecture, DMat4::IDENTITY);

    let mut g = c.benchmark_group("pipeline_1M_points");
    g.throughput(Throughput::Bytes(
        (2 * N * std::mem::size_of::<Vec3>()) as u64,
    ));
    g.sample_size(30);
    g.bench_function("memcpy_same_bytes", |b| {
        b.iter(|| {
            out.copy_from_slice(black_box(&pts));
            black_box(&mut out);
        })
    });
    // The same bytes through ordinary stores, each point times a factor the compiler cannot see
    // is 1 (so no memcpy): the cost of writing with a read-for-ownership per line, which memcpy's
    // string copies avoid — the store-bound ceiling a projection loop can reach without
    // non-temporal stores (unsafe, which the workspace forbids).
    let one = black_box(1.0f32);
    g.bench_function("scale_same_bytes", |b| {
        b.iter(|| {
            for (o, p) in out.iter_mut().zip(black_box(&pts)) {
                *o = *p * one;
            }
            black_box(&mut out);
        })
    });
    g.bench_function("project_gpu", |b| {
        b.iter(|| black_box(gpu_proj.project_slice(black_box(&pts), &mut out)))
    });
    g.bench_function("project_gpu_single_thread", |b| {
        b.iter(|| black_box(gpu_proj.project_slice_sequential(black_box(&pts), &mut out)))
    });
    g.bench_function("project_lecture", |b| {
        b.iter(|| black_box(lecture_proj.project_slice(black_box(&pts), &mut out)))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
