//! Animation benchmarks: `cargo bench -p cgar-sim --bench anim`.
//!
//! - `lbs_100k`: linear blend skinning of a generated 100 000-vertex cylinder with four
//!   influences per vertex, next to a copy of the same vertex bytes (positions, joints,
//!   weights: the bandwidth limit);
//! - `ik/<solver>/<n>`: one solve on the peers' 3D chains (`../shared/peers/README.md`: n links
//!   of length 1/n, axes z, y, x in turn, targets = forward kinematics of random angles in
//!   [−1, 1], tolerance 1e-6 m), cycling through 64 targets; `ccd` and `fabrik_ball_joints`
//!   are Anderson-accelerated (the default), `*_plain` the published iterations (CCD's turns
//!   capped at the default 0.5 rad in both);
//!   `gradient_descent_bb` is the
//!   lecture's gradient descent with Barzilai–Borwein steps, `lecture_gradient_descent` with
//!   the lecture's fixed step at the default s = 0.1 (2 links only: it needs thousands of
//!   iterations on longer chains), `lecture_gradient_descent_stable_step` with the fixed
//!   s = `GradientDescentParams::stable_step(&chain)`.

// A benchmark aborts on a broken setup; criterion_group! generates undocumented items.
#![allow(clippy::expect_used, missing_docs)]

use std::hint::black_box;

use cgar_sim::anim::ik::{
    Acceleration, CcdParams, Chain, GradientDescentParams, IkParams, StepRule, ccd, ccd_with,
    damped_least_squares, fabrik, fabrik_with, gradient_descent,
};
use cgar_sim::anim::skeleton::Skeleton;
use cgar_sim::anim::skinning::{
    Influences4, bone_matrices, bone_segments, gaussian_weights, skin_lbs4,
};
use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use glam::{DVec3, Vec3};

fn lbs(c: &mut Criterion) {
    const RINGS: usize = 6250;
    const AROUND: usize = 16; // 100 000 vertices
    let bones = 8;
    let skeleton = Skeleton::chain(&vec![(0.25, Vec3::Z); bones]).expect("valid chain");
    let verts: Vec<Vec3> = (0..RINGS)
        .flat_map(|i| {
            let x = 2.0 * i as f32 / (RINGS - 1) as f32;
            (0..AROUND).map(move |k| {
                let a = k as f32 / AROUND as f32 * core::f32::consts::TAU;
                Vec3::new(x, 0.1 * a.cos(), 0.1 * a.sin())
            })
        })
        .collect();
    let segs = bone_segments(&skeleton, &skeleton.rest_pose()).expect("segments");
    let (w, _) = gaussian_weights(&verts, &segs, Some(0.2), Some(4)).expect("weights");
    let inf = Influences4::from_weights(&w).expect("four influences");
    let angles: Vec<f32> = (0..bones).map(|i| 0.1 * (i as f32 + 1.0)).collect();
    let m = bone_matrices(
        &skeleton,
        &skeleton.pose_from_angles(&angles).expect("pose"),
    )
    .expect("matrices");
    let mut out = vec![Vec3::ZERO; verts.len()];
    let (mut cp, mut cj, mut cw) = (verts.clone(), inf.joints.clone(), inf.weights.clone());
    let mut g = c.benchmark_group("lbs_100k");
    g.throughput(Throughput::Elements(verts.len() as u64));
    g.sample_size(50);
    g.bench_function("memcpy_vertex_bytes_36B", |b| {
        b.iter(|| {
            cp.copy_from_slice(black_box(&verts));
            cj.copy_from_slice(black_box(&inf.joints));
            cw.copy_from_slice(black_box(&inf.weights));
            black_box((&mut cp, &mut cj, &mut cw));
        })
    });
    g.bench_function("skin_lbs4", |b| {
        b.iter(|| skin_lbs4(black_box(&verts), &inf, &m, &mut out).expect("skinning"))
    });
    g.finish();
}

struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        ((self.0 >> 11) as f64 / (1u64 << 53) as f64) * 2.0 - 1.0
    }
}

fn ik(c: &mut Criterion) {
    let mut g = c.benchmark_group("ik");
    g.sample_size(30);
    let p = IkParams {
        tolerance: 1e-6,
        max_iterations: 1000,
        ..IkParams::default()
    };
    for n in [2usize, 6, 20] {
        let chain = Chain::peers(n, false).expect("chain");
        let mut rng = Lcg(7 + n as u64);
        let targets: Vec<DVec3> = (0..64)
            .map(|_| {
                let a: Vec<f64> = (0..n).map(|_| rng.next()).collect();
                chain.forward(&a).expect("fk").end()
            })
            .collect();
        let zero = vec![0.0; n];
        // equal accuracy: every solver must reach 1e-6 m on these targets
        for t in &targets {
            let r = damped_least_squares(&chain, *t, &zero, 0.05, &p).expect("dls");
            assert!(r.residual <= 1e-6, "DLS {n}: {}", r.residual);
        }
        let mut k = 0;
        g.bench_with_input(BenchmarkId::new("dls", n), &n, |b, _| {
            b.iter(|| {
                k = (k + 1) % targets.len();
                black_box(damped_least_squares(&chain, targets[k], &zero, 0.05, &p).expect("dls"))
            })
        });
        g.bench_with_input(BenchmarkId::new("ccd", n), &n, |b, _| {
            b.iter(|| {
                k = (k + 1) % targets.len();
                black_box(ccd(&chain, targets[k], &zero, &p).expect("ccd"))
            })
        });
        g.bench_with_input(BenchmarkId::new("fabrik_ball_joints", n), &n, |b, _| {
            b.iter(|| {
                k = (k + 1) % targets.len();
                black_box(
                    fabrik(
                        &chain,
                        targets[k],
                        &zero,
                        &IkParams {
                            max_iterations: 5000,
                            ..p
                        },
                    )
                    .expect("fabrik"),
                )
            })
        });
        let bb = GradientDescentParams {
            step_rule: StepRule::BarzilaiBorwein,
            ..GradientDescentParams::default()
        };
        // equal accuracy is per target: say how many of the 64 each solver reaches
        let reached = |f: &dyn Fn(DVec3) -> bool| targets.iter().filter(|t| f(**t)).count();
        let plain = Acceleration::Plain;
        let ccd_plain = CcdParams {
            acceleration: plain,
            ..CcdParams::default()
        };
        let fab = IkParams {
            max_iterations: 5000,
            ..p
        };
        eprintln!(
            "ik {n} links, targets reached to 1e-6 m of 64: ccd {} (plain {}), fabrik {} \
             (plain {}), gradient descent (BB) {}, fixed stable step {}",
            reached(&|t| ccd(&chain, t, &zero, &p).expect("ccd").reached),
            reached(&|t| ccd_with(&chain, t, &zero, &p, &ccd_plain)
                .expect("ccd")
                .reached),
            reached(&|t| fabrik(&chain, t, &zero, &fab).expect("fabrik").reached),
            reached(&|t| fabrik_with(&chain, t, &zero, &fab, plain)
                .expect("fabrik")
                .reached),
            reached(&|t| gradient_descent(&chain, t, &zero, &bb).expect("gd").reached),
            reached(&|t| {
                let stable = GradientDescentParams {
                    step: GradientDescentParams::stable_step(&chain),
                    ..GradientDescentParams::default()
                };
                gradient_descent(&chain, t, &zero, &stable)
                    .expect("gd")
                    .reached
            }),
        );
        g.bench_with_input(BenchmarkId::new("ccd_plain", n), &n, |b, _| {
            b.iter(|| {
                k = (k + 1) % targets.len();
                black_box(ccd_with(&chain, targets[k], &zero, &p, &ccd_plain).expect("ccd"))
            })
        });
        g.bench_with_input(
            BenchmarkId::new("fabrik_plain_ball_joints", n),
            &n,
            |b, _| {
                b.iter(|| {
                    k = (k + 1) % targets.len();
                    black_box(fabrik_with(&chain, targets[k], &zero, &fab, plain).expect("fabrik"))
                })
            },
        );
        g.bench_with_input(BenchmarkId::new("gradient_descent_bb", n), &n, |b, _| {
            b.iter(|| {
                k = (k + 1) % targets.len();
                black_box(gradient_descent(&chain, targets[k], &zero, &bb).expect("gd"))
            })
        });
        let stable = GradientDescentParams {
            step: GradientDescentParams::stable_step(&chain),
            ..GradientDescentParams::default()
        };
        g.bench_with_input(
            BenchmarkId::new("lecture_gradient_descent_stable_step", n),
            &n,
            |b, _| {
                b.iter(|| {
                    k = (k + 1) % targets.len();
                    black_box(gradient_descent(&chain, targets[k], &zero, &stable).expect("gd"))
                })
            },
        );
        if n == 2 {
            let gd = GradientDescentParams::default();
            g.bench_with_input(
                BenchmarkId::new("lecture_gradient_descent", n),
                &n,
                |b, _| {
                    b.iter(|| {
                        k = (k + 1) % targets.len();
                        black_box(gradient_descent(&chain, targets[k], &zero, &gd).expect("gd"))
                    })
                },
            );
        }
    }
    g.finish();
}

criterion_group!(benches, lbs, ik);
criterion_main!(benches);
