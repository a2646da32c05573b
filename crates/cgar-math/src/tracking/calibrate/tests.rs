//! Calibration against the cameras that made the views.

use super::*;
use crate::random::SplitMix64;

fn grid(cols: usize, rows: usize, pitch: f64) -> Vec<DVec2> {
    (0..cols * rows)
        .map(|i| DVec2::new((i % cols) as f64, (i / cols) as f64) * pitch)
        .collect()
}

/// Views of a 9 × 6 grid (pitch 3 cm) from random tilts of 11°–46° at 0.3–0.55 m, spread
/// over the image so that its corners (where distortion shows) are seen.
fn views(
    k: &Pinhole,
    dist: [f64; 2],
    count: usize,
    noise: f64,
    seed: u64,
) -> (Vec<CalibrationView>, Vec<Pose>) {
    let mut rng = SplitMix64::new(seed);
    let object = grid(9, 6, 0.03);
    let centre = DVec3::new(0.12, 0.075, 0.0);
    let mut out = Vec::new();
    let mut poses = Vec::new();
    while out.len() < count {
        let axis = DVec3::new(rng.range_f64(-1.0, 1.0), rng.range_f64(-1.0, 1.0), 0.0);
        if axis.length() < 0.2 {
            continue;
        }
        let rotation = DMat3::from_axis_angle(axis.normalize(), rng.range_f64(0.2, 0.8))
            * DMat3::from_rotation_z(rng.range_f64(-0.5, 0.5));
        let z = rng.range_f64(0.3, 0.55);
        let pose = Pose {
            rotation,
            translation: DVec3::new(rng.range_f64(-0.12, 0.12), rng.range_f64(-0.09, 0.09), z)
                - rotation * centre,
        };
        let image: Option<Vec<DVec2>> = object
            .iter()
            .map(|o| {
                project_distorted(k, dist, pose.transform_point(o.extend(0.0)))
                    .map(|p| p + DVec2::new(rng.normal_f64(), rng.normal_f64()) * noise)
            })
            .collect();
        let Some(image) = image else { continue };
        if image
            .iter()
            .any(|p| p.x < 0.0 || p.y < 0.0 || p.x > 639.0 || p.y > 479.0)
        {
            continue;
        }
        out.push(CalibrationView {
            object: object.clone(),
            image,
        });
        poses.push(pose);
    }
    (out, poses)
}

/// Without distortion and noise Zhang's closed form is exact, and the refinement keeps it.
#[test]
fn exact_views_give_the_camera_back_in_closed_form() {
    let truth = Pinhole::new(812.0, 798.0, 327.5, 236.25).unwrap();
    let (vs, poses) = views(&truth, [0.0; 2], 6, 0.0, 1);
    let params = CalibrationParams {
        radial_distortion: false,
        ..Default::default()
    };
    let cal = calibrate(&vs, &params).unwrap();
    for (got, want) in [
        (cal.closed_form.fx, 812.0),
        (cal.closed_form.fy, 798.0),
        (cal.closed_form.cx, 327.5),
        (cal.closed_form.cy, 236.25),
        (cal.intrinsics.fx, 812.0),
        (cal.intrinsics.cy, 236.25),
    ] {
        assert!((got - want).abs() < 1e-6, "{got} vs {want}");
    }
    assert!(cal.rms_px < 1e-8, "{}", cal.rms_px);
    for (p, t) in cal.poses.iter().zip(&poses) {
        assert!(p.rotation_angle_to(t) < 1e-9);
        assert!((p.translation - t.translation).length() < 1e-9);
    }
}

/// A lens with barrel distortion, 15 views with 0.2 px noise: focal lengths and principal
/// point within 0.5 % of the truth, k₁ near its value, the fit's RMS about the noise's
/// (0.2 · √2 per point, a little less for the fitted parameters).
#[test]
fn noisy_distorted_views_are_calibrated_within_half_a_percent() {
    let truth = Pinhole::new(800.0, 800.0, 319.5, 239.5).unwrap();
    let dist = [-0.12, 0.05];
    let (vs, poses) = views(&truth, dist, 15, 0.2, 7);
    let cal = calibrate(&vs, &CalibrationParams::default()).unwrap();
    // the optimum fits no worse than the truth does
    let (at_truth, n) = squared_error(&vs, &truth, dist, &poses);
    assert!(cal.rms_px <= (at_truth / n as f64).sqrt());
    let k = cal.intrinsics;
    for (got, want) in [(k.fx, 800.0), (k.fy, 800.0), (k.cx, 319.5), (k.cy, 239.5)] {
        assert!((got / want - 1.0).abs() < 0.005, "{got} vs {want}");
    }
    assert!(
        (cal.distortion[0] + 0.12).abs() < 0.02,
        "{:?}",
        cal.distortion
    );
    assert!(cal.rms_px > 0.2 && cal.rms_px < 0.3, "{}", cal.rms_px);
    // ignoring the distortion fits far worse
    let plain = calibrate(
        &vs,
        &CalibrationParams {
            radial_distortion: false,
            ..Default::default()
        },
    )
    .unwrap();
    assert!(
        plain.rms_px > 2.0 * cal.rms_px,
        "{} vs {}",
        plain.rms_px,
        cal.rms_px
    );
}

#[test]
fn projection_with_distortion_by_hand() {
    let k = Pinhole::new(100.0, 200.0, 10.0, 20.0).unwrap();
    // (x, y) = (0.5, 0.25), r² = 0.3125; factor 1 + 0.1·0.3125 + 0.01·0.09765625
    let f = 1.0 + 0.1 * 0.3125 + 0.01 * 0.3125 * 0.3125;
    let p = project_distorted(&k, [0.1, 0.01], DVec3::new(1.0, 0.5, 2.0)).unwrap();
    assert!((p.x - (100.0 * 0.5 * f + 10.0)).abs() < 1e-12);
    assert!((p.y - (200.0 * 0.25 * f + 20.0)).abs() < 1e-12);
    assert!(project_distorted(&k, [0.0; 2], DVec3::new(0.0, 0.0, -1.0)).is_none());
}

#[test]
fn bad_calibration_input_is_refused() {
    let truth = Pinhole::new(800.0, 800.0, 319.5, 239.5).unwrap();
    let (vs, _) = views(&truth, [0.0; 2], 4, 0.0, 3);
    assert!(matches!(
        calibrate(&vs[..2], &CalibrationParams::default()),
        Err(MathError::TooFewPoints { .. })
    ));
    let mut bad = vs.clone();
    bad[1].image.pop();
    assert!(matches!(
        calibrate(&bad, &CalibrationParams::default()),
        Err(MathError::DimensionMismatch { .. })
    ));
    let mut bad = vs.clone();
    bad[2].image[3].x = f64::NAN;
    assert!(matches!(
        calibrate(&bad, &CalibrationParams::default()),
        Err(MathError::NonFinite { .. })
    ));
    // three views of one tilt, only moved: the constraints repeat, K is not determined
    let object = grid(9, 6, 0.025);
    let rotation = DMat3::from_rotation_x(0.3);
    let same: Vec<CalibrationView> = [0.0, 0.02, -0.03]
        .iter()
        .map(|&dx| {
            let pose = Pose {
                rotation,
                translation: DVec3::new(-0.1 + dx, -0.06, 0.5),
            };
            CalibrationView {
                object: object.clone(),
                image: object
                    .iter()
                    .map(|o| truth.project(pose.transform_point(o.extend(0.0))).unwrap())
                    .collect(),
            }
        })
        .collect();
    assert!(calibrate(&same, &CalibrationParams::default()).is_err());
}

/// Zhang's closed form recovers α, β, u₀, v₀ of a camera with skew too (Zhang 2000, appendix
/// B: u₀ = γv₀/β − B₁₃α²/λ); only the skew γ itself is dropped. With γ = 0 every term of B₁₂
/// vanishes, so views from a skewed camera are what check those terms.
#[test]
fn closed_form_of_a_skewed_camera_keeps_its_focal_lengths_and_principal_point() {
    let (alpha, beta, gamma, u0, v0) = (812.0, 798.0, 24.0, 327.5, 236.25);
    let plain = Pinhole::new(alpha, beta, u0, v0).unwrap();
    let (vs, poses) = views(&plain, [0.0; 2], 5, 0.0, 11);
    let skewed: Vec<CalibrationView> = vs
        .iter()
        .zip(&poses)
        .map(|(v, pose)| CalibrationView {
            object: v.object.clone(),
            image: v
                .object
                .iter()
                .map(|o| {
                    let p = pose.transform_point(o.extend(0.0));
                    let (x, y) = (p.x / p.z, p.y / p.z);
                    DVec2::new(alpha * x + gamma * y + u0, beta * y + v0)
                })
                .collect(),
        })
        .collect();
    let params = CalibrationParams {
        radial_distortion: false,
        ..Default::default()
    };
    let cal = calibrate(&skewed, &params).unwrap();
    let k = cal.closed_form;
    for (got, want) in [(k.fx, alpha), (k.fy, beta), (k.cx, u0), (k.cy, v0)] {
        assert!((got - want).abs() < 1e-6, "{got} vs {want}");
    }
    // the skew-free model cannot fit these views exactly
    assert!(cal.rms_px > 1e-3, "{}", cal.rms_px);
}

/// The pose from H = μ·K[r₁ r₂ t] for any scale μ, negative included (a homography is
/// known only up to scale; the sign puts the target in front of the camera).
#[test]
fn pose_from_homography_undoes_any_scale() {
    let k = Pinhole::new(700.0, 690.0, 310.0, 250.0).unwrap();
    let truth = Pose {
        rotation: DMat3::from_rotation_x(0.4) * DMat3::from_rotation_y(-0.3),
        translation: DVec3::new(-0.05, 0.03, 0.6),
    };
    let r = truth.rotation;
    let h = k.matrix() * DMat3::from_cols(r.col(0), r.col(1), truth.translation);
    for mu in [1.0, 2.5e-3, -3.7, -2.5e-3] {
        let pose = pose_from_homography(&k, &(h * mu)).unwrap();
        assert!(pose.rotation_angle_to(&truth) < 1e-12, "μ = {mu}");
        assert!(
            (pose.translation - truth.translation).length() < 1e-12,
            "μ = {mu}: {:?}",
            pose.translation
        );
    }
}

/// Three views are the fewest that determine K, and enough.
#[test]
fn three_views_are_enough() {
    let truth = Pinhole::new(800.0, 790.0, 322.0, 241.0).unwrap();
    let (vs, _) = views(&truth, [0.0; 2], 3, 0.0, 5);
    let params = CalibrationParams {
        radial_distortion: false,
        ..Default::default()
    };
    let cal = calibrate(&vs, &params).unwrap();
    assert!(
        (cal.intrinsics.fx - 800.0).abs() < 1e-6,
        "{:?}",
        cal.intrinsics
    );
}

/// The refinement's two stopping rules by their definitions: it stops after the first accepted
/// step that lowers the squared error by less than `cost_tolerance` (a fraction of it), and it
/// never runs more than `max_iterations` steps — none at all leaves Zhang's closed form. Each
/// run with a cap of m steps and no tolerance retraces the first m steps of any other.
#[test]
fn refinement_stops_by_its_tolerance_and_its_cap() {
    let truth = Pinhole::new(800.0, 800.0, 319.5, 239.5).unwrap();
    let (vs, _) = views(&truth, [-0.12, 0.05], 15, 0.2, 7);
    let run = |max_iterations, cost_tolerance| {
        calibrate(
            &vs,
            &CalibrationParams {
                max_iterations,
                cost_tolerance,
                ..Default::default()
            },
        )
        .unwrap()
    };
    let tol = 1e-2;
    let stopped = run(100, tol);
    let n = stopped.iterations;
    assert!((2..100).contains(&n), "{n} iterations");
    // the squared error after m steps (rms² times the fixed point count)
    let cost = |m: usize| run(m, 0.0).rms_px.powi(2);
    let gain = |m: usize| (cost(m - 1) - cost(m)) / cost(m - 1);
    assert!(gain(n) < tol, "step {n} gained {}", gain(n));
    assert!(gain(n - 1) >= tol, "step {} gained {}", n - 1, gain(n - 1));
    assert_eq!(run(n, 0.0).rms_px.to_bits(), stopped.rms_px.to_bits());
    // without a tolerance it runs on, to the cap
    assert!(run(100, 0.0).iterations > n);
    assert_eq!(run(3, 0.0).iterations, 3);
    let none = run(0, tol);
    // the first step already improves on the closed form (which has no distortion)
    assert!(run(1, 0.0).rms_px < 0.5 * none.rms_px);
    assert_eq!(none.iterations, 0);
    assert_eq!(none.intrinsics, none.closed_form);
    assert_eq!(none.distortion, [0.0; 2]);
}

/// Levenberg–Marquardt from a start far from the optimum (focal lengths 30 % and 20 % off,
/// the principal point 50 px off, every pose turned by 0.1 rad and pushed 3 cm away): each
/// accepted step lowers the squared error, and it ends where the solve from Zhang's closed
/// form does.
#[test]
fn refinement_from_a_poor_start_descends_to_the_same_optimum() {
    let truth = Pinhole::new(800.0, 800.0, 319.5, 239.5).unwrap();
    let (vs, _) = views(&truth, [-0.12, 0.05], 15, 0.2, 7);
    let best = calibrate(&vs, &CalibrationParams::default()).unwrap();
    let k0 = Pinhole::new(1040.0, 640.0, 359.5, 209.5).unwrap();
    let poses0: Vec<Pose> = best
        .poses
        .iter()
        .map(|p| Pose {
            rotation: exp_so3(DVec3::new(0.06, -0.08, 0.0)) * p.rotation,
            translation: p.translation + DVec3::new(0.0, 0.0, 0.03),
        })
        .collect();
    let from_start = |max_iterations| {
        let (mut k, mut dist, mut poses) = (k0, [0.0; 2], poses0.clone());
        let params = CalibrationParams {
            max_iterations,
            cost_tolerance: 0.0,
            ..Default::default()
        };
        let n = refine(&vs, &mut k, &mut dist, &mut poses, &params).unwrap();
        (n, k, squared_error(&vs, &k, dist, &poses).0)
    };
    let mut last = squared_error(&vs, &k0, [0.0; 2], &poses0).0;
    for m in 1..=10 {
        let (_, _, cost) = from_start(m);
        assert!(cost <= last, "step {m}: {last} → {cost}");
        last = cost;
    }
    let (n, k, cost) = from_start(100);
    assert!(n < 100, "{n} iterations");
    let (best_cost, _) = squared_error(&vs, &best.intrinsics, best.distortion, &best.poses);
    assert!(
        (cost / best_cost - 1.0).abs() < 1e-9,
        "{cost} vs {best_cost}"
    );
    for (got, want) in [
        (k.fx, best.intrinsics.fx),
        (k.fy, best.intrinsics.fy),
        (k.cx, best.intrinsics.cx),
        (k.cy, best.intrinsics.cy),
    ] {
        assert!((got / want - 1.0).abs() < 1e-6, "{got} vs {want}");
    }
}
