//! Time per 640×480 frame of marker detection and pose: three aruco-4x4-50 markers (60–160 px)
//! at tilted poses over a textured, cluttered background, blurred and noised (the workload of
//! `tools/aruco/track_compare.py`, which times OpenCV's ArucoDetector + solvePnP on such
//! frames in the same minutes). Groups: `detect_640x480/detect` (detection alone) and
//! `…/detect_and_pose` (detection, then IPPE + LM per marker).
#![allow(clippy::expect_used, missing_docs)]

use cgar_math::glam::{DMat3, DVec3};
use cgar_math::random::SplitMix64;
use cgar_math::tracking::{
    DetectorParams, GrayImage, MarkerDictionary, Pinhole, detect_markers, solve_square_marker,
};
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

/// One frame: each marker (side 5 cm, quiet zone one cell) drawn through the inverse of its
/// plane homography with 2×2 supersampling; the background sine texture with dark bars.
fn frame(k: &Pinhole, dict: &MarkerDictionary) -> GrayImage {
    let (w, h) = (640usize, 480usize);
    let mut rng = SplitMix64::new(11);
    let mut data: Vec<f64> = (0..w * h)
        .map(|i| {
            let (x, y) = ((i % w) as f64, (i / w) as f64);
            let bar = if (x as usize / 90 + y as usize / 70).is_multiple_of(5) {
                -60.0
            } else {
                0.0
            };
            110.0 + 30.0 * (x * 0.05).sin() * (y * 0.033).cos() + bar
        })
        .collect();
    let side = 0.05;
    for (id, centre, z, tilt) in [
        (3, (200.0, 160.0), 0.3, 0.5),
        (17, (450.0, 300.0), 0.5, -0.6),
        (41, (160.0, 370.0), 0.65, 0.3),
    ] {
        let marker = dict.render(id, 1).expect("marker");
        let cells = marker.width as f64;
        let cell = side / (cells - 2.0);
        let half = 0.5 * cell * cells;
        let r = DMat3::from_rotation_x(tilt)
            * DMat3::from_rotation_z(0.4 * tilt)
            * DMat3::from_diagonal(DVec3::new(1.0, -1.0, -1.0));
        let t = DVec3::new(
            (centre.0 - k.cx) / k.fx * z,
            (centre.1 - k.cy) / k.fy * z,
            z,
        );
        let inv = (k.matrix() * DMat3::from_cols(r.x_axis, r.y_axis, t)).inverse();
        for (i, v) in data.iter_mut().enumerate() {
            let (x, y) = ((i % w) as f64, (i / w) as f64);
            let mut sum = 0.0;
            let mut inside = 0;
            for (dx, dy) in [(-0.25, -0.25), (0.25, -0.25), (-0.25, 0.25), (0.25, 0.25)] {
                let q = inv * DVec3::new(x + dx, y + dy, 1.0);
                let (u, vv) = ((q.x / q.z + half) / cell, (half - q.y / q.z) / cell);
                if u >= 0.0 && vv >= 0.0 && u < cells && vv < cells {
                    inside += 1;
                    let c = marker.data[vv as usize * marker.width as usize + u as usize];
                    sum += if c > 127 { 200.0 } else { 25.0 };
                }
            }
            if inside > 0 {
                *v = (sum + *v * (4 - inside) as f64) / 4.0;
            }
        }
    }
    let bytes = data
        .iter()
        .map(|v| (v + 2.0 * rng.normal_f64()).clamp(0.0, 255.0) as u8)
        .collect();
    GrayImage::new(w as u32, h as u32, bytes).expect("frame")
}

fn bench(c: &mut Criterion) {
    let k = Pinhole::new(800.0, 800.0, 319.5, 239.5).expect("intrinsics");
    let dict = MarkerDictionary::by_name("aruco-4x4-50").expect("dictionary");
    let img = frame(&k, dict);
    let params = DetectorParams::default();
    assert_eq!(
        detect_markers(&img, dict, &params).expect("detect").len(),
        3,
        "the bench frame shows three markers"
    );
    let mut g = c.benchmark_group("detect_640x480");
    g.bench_function("detect", |b| {
        b.iter(|| black_box(detect_markers(&img, dict, &params).ok()))
    });
    g.bench_function("detect_and_pose", |b| {
        b.iter(|| {
            let found = detect_markers(&img, dict, &params).expect("detect");
            for d in &found {
                black_box(solve_square_marker(&k, 0.05, &d.corners).ok());
            }
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
