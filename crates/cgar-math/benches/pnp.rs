//! Time per PnP solve on the workload the peers were timed on (OpenCV's bench_pnp):
//! a 0.10 m square marker at 0.3–1 m (4 corners) and 50 random points in a 0.4 m cube at
//! 1–2 m; 640×480, f = 800 px, 0.5 px Gaussian noise. Compare with cv2.solvePnP
//! IPPE_SQUARE (~12 µs) and SQPNP (~23 µs) measured on the same machine.
#![allow(clippy::expect_used, missing_docs)]

use cgar_math::glam::{DMat3, DQuat, DVec2, DVec3};
use cgar_math::random::SplitMix64;
use cgar_math::tracking::{
    Pinhole, PnpMethod, Pose, solve_pnp, solve_square_marker, square_marker_points,
};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

fn observe(k: &Pinhole, obj: &[DVec3], pose: &Pose, rng: &mut SplitMix64) -> Option<Vec<DVec2>> {
    obj.iter()
        .map(|p| {
            let pc = pose.transform_point(*p);
            if pc.z <= 0.05 {
                return None;
            }
            let uv = k.project(pc).ok()?;
            (uv.x >= 0.0 && uv.x <= 640.0 && uv.y >= 0.0 && uv.y <= 480.0)
                .then(|| uv + DVec2::new(rng.normal_f64(), rng.normal_f64()) * 0.5)
        })
        .collect()
}

fn cases(k: &Pinhole, square: bool, n: usize) -> Vec<(Vec<DVec3>, Vec<DVec2>)> {
    let mut rng = SplitMix64::new(42);
    let mut out = Vec::new();
    while out.len() < n {
        let (obj, pose) = if square {
            let tilt = rng.range_f64(0.0, 45f64.to_radians());
            let a = rng.range_f64(0.0, std::f64::consts::TAU);
            let r = DMat3::from_axis_angle(DVec3::new(a.cos(), a.sin(), 0.0), tilt)
                * DMat3::from_rotation_z(
                    rng.range_f64(-std::f64::consts::PI, std::f64::consts::PI),
                );
            let z = rng.range_f64(0.3, 1.0);
            let t = DVec3::new(
                rng.range_f64(-0.3, 0.3) * z,
                rng.range_f64(-0.2, 0.2) * z,
                z,
            );
            (
                square_marker_points(0.1).to_vec(),
                Pose {
                    rotation: r,
                    translation: t,
                },
            )
        } else {
            let obj: Vec<DVec3> = (0..50)
                .map(|_| {
                    DVec3::new(
                        rng.range_f64(-0.2, 0.2),
                        rng.range_f64(-0.2, 0.2),
                        rng.range_f64(-0.2, 0.2),
                    )
                })
                .collect();
            let q = DQuat::from_xyzw(
                rng.normal_f64(),
                rng.normal_f64(),
                rng.normal_f64(),
                rng.normal_f64(),
            )
            .normalize();
            let z = rng.range_f64(1.0, 2.0);
            let t = DVec3::new(
                rng.range_f64(-0.2, 0.2) * z,
                rng.range_f64(-0.15, 0.15) * z,
                z,
            );
            (
                obj,
                Pose {
                    rotation: DMat3::from_quat(q),
                    translation: t,
                },
            )
        };
        if let Some(img) = observe(k, &obj, &pose, &mut rng) {
            out.push((obj, img));
        }
    }
    out
}

fn bench(c: &mut Criterion) {
    let k = Pinhole::new(800.0, 800.0, 320.0, 240.0).expect("intrinsics");
    let square = cases(&k, true, 256);
    let cloud = cases(&k, false, 256);
    let mut g = c.benchmark_group("pnp");
    let mut i = 0;
    g.bench_function("square4_ippe_lm", |b| {
        b.iter(|| {
            i = (i + 1) % square.len();
            let img = &square[i].1;
            black_box(solve_square_marker(&k, 0.1, &[img[0], img[1], img[2], img[3]]).ok())
        })
    });
    g.bench_function("rand50_dlt_lm", |b| {
        b.iter(|| {
            i = (i + 1) % cloud.len();
            black_box(solve_pnp(&k, &cloud[i].0, &cloud[i].1, PnpMethod::Lm).ok())
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
