//! Cross-module tests of pose estimation and marker detection on synthetic data.

// Index loops mirror the matrix formulas they implement; `!(x > 0.0)` is meant: NaN fails it.
#![allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]

use glam::{DMat3, DVec2, DVec3};

use super::*;
use crate::error::MathError;

use crate::random::SplitMix64;

fn k() -> Pinhole {
    Pinhole::new(800.0, 800.0, 320.0, 240.0).unwrap()
}

/// The peers' square-marker case: tilt ≤ 45°, z in 0.3..1 m, in view.
fn square_case(rng: &mut SplitMix64, noise: f64) -> (Vec<DVec3>, Vec<DVec2>, Pose) {
    loop {
        let obj = square_marker_points(0.1).to_vec();
        let tilt = rng.range_f64(0.0, 45f64.to_radians());
        let ang = rng.range_f64(0.0, std::f64::consts::TAU);
        let axis = DVec3::new(ang.cos(), ang.sin(), 0.0);
        let rot = DMat3::from_axis_angle(axis, tilt)
            * DMat3::from_rotation_z(rng.range_f64(-std::f64::consts::PI, std::f64::consts::PI));
        let z = rng.range_f64(0.3, 1.0);
        let t = DVec3::new(
            rng.range_f64(-0.3, 0.3) * z,
            rng.range_f64(-0.2, 0.2) * z,
            z,
        );
        let pose = Pose {
            rotation: rot,
            translation: t,
        };
        if let Some(img) = observe(&obj, &pose, rng, noise) {
            return (obj, img, pose);
        }
    }
}

fn random_rotation(rng: &mut SplitMix64) -> DMat3 {
    let q = glam::DQuat::from_xyzw(
        rng.normal_f64(),
        rng.normal_f64(),
        rng.normal_f64(),
        rng.normal_f64(),
    );
    DMat3::from_quat(q.normalize())
}

/// The peers' 50-point case: a 0.4 m cube at 1–2 m, uniform rotation.
fn cloud_case(rng: &mut SplitMix64, noise: f64) -> (Vec<DVec3>, Vec<DVec2>, Pose) {
    loop {
        let obj: Vec<DVec3> = (0..50)
            .map(|_| {
                DVec3::new(
                    rng.range_f64(-0.2, 0.2),
                    rng.range_f64(-0.2, 0.2),
                    rng.range_f64(-0.2, 0.2),
                )
            })
            .collect();
        let z = rng.range_f64(1.0, 2.0);
        let pose = Pose {
            rotation: random_rotation(rng),
            translation: DVec3::new(
                rng.range_f64(-0.2, 0.2) * z,
                rng.range_f64(-0.15, 0.15) * z,
                z,
            ),
        };
        if let Some(img) = observe(&obj, &pose, rng, noise) {
            return (obj, img, pose);
        }
    }
}

fn observe(obj: &[DVec3], pose: &Pose, rng: &mut SplitMix64, noise: f64) -> Option<Vec<DVec2>> {
    let mut out = Vec::new();
    for p in obj {
        let pc = pose.transform_point(*p);
        if pc.z <= 0.05 {
            return None;
        }
        let uv = k().project(pc).ok()?;
        if uv.x < 0.0 || uv.x > 640.0 || uv.y < 0.0 || uv.y > 480.0 {
            return None;
        }
        out.push(uv + DVec2::new(rng.normal_f64(), rng.normal_f64()) * noise);
    }
    Some(out)
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

#[test]
fn exact_data_gives_the_exact_pose() {
    let mut rng = SplitMix64::new(1);
    for _ in 0..50 {
        let (obj, img, truth) = cloud_case(&mut rng, 0.0);
        let dlt = solve_pnp_dlt(&k(), &obj, &img).unwrap();
        assert!(dlt.rotation_angle_to(&truth) < 1e-8);
        let sol = solve_pnp(&k(), &obj, &img, PnpMethod::Lm).unwrap();
        assert!(sol.pose.rotation_angle_to(&truth) < 1e-9);
        assert!((sol.pose.translation - truth.translation).length() < 1e-9);
        assert!(sol.reprojection_rms < 1e-6);
        let (obj, img, truth) = square_case(&mut rng, 0.0);
        let both = solve_square_marker(&k(), 0.1, &[img[0], img[1], img[2], img[3]]).unwrap();
        assert!(
            both.best.pose.rotation_angle_to(&truth) < 1e-8,
            "{both:?} vs {truth:?}"
        );
        assert!((both.best.pose.translation - truth.translation).length() < 1e-9);
        let lm = solve_pnp(&k(), &obj, &img, PnpMethod::Lm).unwrap();
        assert!(lm.pose.rotation_angle_to(&truth) < 1e-8);
    }
}

/// The DLT works on points centred and scaled to unit spread; its translation must undo that
/// (t = s·p₄/λ − R·c). Shifting a cloud by o and the truth's translation by −R·o leaves every
/// pixel unchanged, so the pose of the shifted cloud is known by hand, whatever o is.
#[test]
fn dlt_undoes_its_normalisation_for_a_cloud_off_the_object_origin() {
    let mut rng = SplitMix64::new(11);
    for case in 0..30 {
        let (obj, img, truth) = cloud_case(&mut rng, 0.0);
        let o = DVec3::new(
            rng.range_f64(-3.0, 3.0),
            rng.range_f64(-3.0, 3.0),
            rng.range_f64(-3.0, 3.0),
        );
        let shifted: Vec<DVec3> = obj.iter().map(|p| *p + o).collect();
        let want = truth.translation - truth.rotation * o;
        let dlt = solve_pnp_dlt(&k(), &shifted, &img).unwrap();
        assert!(dlt.rotation_angle_to(&truth) < 1e-8, "case {case}");
        let err = (dlt.translation - want).length();
        assert!(err < 1e-8 * want.length(), "case {case}: {err}");
        // the same cloud far off the optical axis, down and to the left (out of the image,
        // which the DLT does not mind): the null vector's sign, fixed by the eigen solver,
        // now puts the centroid behind the camera, and the DLT must flip it
        let aside = Pose {
            rotation: truth.rotation,
            translation: truth.translation + DVec3::new(-3.0, -3.0, 0.0) * truth.translation.z,
        };
        let seen: Vec<DVec2> = obj
            .iter()
            .map(|p| k().project(aside.transform_point(*p)).unwrap())
            .collect();
        let dlt = solve_pnp_dlt(&k(), &obj, &seen).unwrap();
        assert!(dlt.rotation_angle_to(&aside) < 1e-8, "case {case}");
        let err = (dlt.translation - aside.translation).length();
        assert!(
            err < 1e-8 * aside.translation.length(),
            "case {case}: {err}"
        );
    }
}

/// Coincidence is relative to the cloud's spread s (1e-9·s): on a 400 m cloud (a building
/// façade seen from 1.5 km) five points 1e-8 m apart are one point, and the DLT says so;
/// 2e-9·s apart they are five.
#[test]
fn dlt_coincidence_is_relative_to_the_spread() {
    let mut rng = SplitMix64::new(5);
    let (cloud, _, truth) = cloud_case(&mut rng, 0.0);
    let big = |p: DVec3| p * 1000.0;
    let mut cloud: Vec<DVec3> = cloud[..8].iter().map(|p| big(*p)).collect();
    for i in 1..5 {
        cloud[i] = cloud[0] + DVec3::new(1e-8 * i as f64, 0.0, 0.0);
    }
    let far = Pose {
        rotation: truth.rotation,
        translation: truth.translation * 1000.0,
    };
    let seen: Vec<DVec2> = cloud
        .iter()
        .map(|p| k().project(far.transform_point(*p)).unwrap())
        .collect();
    match solve_pnp_dlt(&k(), &cloud, &seen) {
        Err(MathError::Degenerate(msg)) => assert!(msg.contains("coincide"), "{msg}"),
        other => panic!("{other:?}"),
    }
    // s is the RMS spread per axis, √(Σ|X − c|²/3n): points 2e-9·s from the first, along ±x
    // and ±y (2e-9·s and more apart from each other too), count as distinct
    let n = cloud.len() as f64;
    let c = cloud.iter().copied().sum::<DVec3>() / n;
    let s = (cloud.iter().map(|p| (*p - c).length_squared()).sum::<f64>() / (3.0 * n)).sqrt();
    let d = 2e-9 * s;
    for (i, dir) in [DVec3::X, -DVec3::X, DVec3::Y, -DVec3::Y]
        .into_iter()
        .enumerate()
    {
        cloud[i + 1] = cloud[0] + dir * d;
    }
    let seen: Vec<DVec2> = cloud
        .iter()
        .map(|p| k().project(far.transform_point(*p)).unwrap())
        .collect();
    assert!(!matches!(
        solve_pnp_dlt(&k(), &cloud, &seen),
        Err(MathError::Degenerate(msg)) if msg.contains("coincide")
    ));
}

#[test]
fn planar_ambiguity_gives_both_poses_ranked() {
    // a small, tilted, distant marker: the flip about the line of sight fits almost as well
    let truth = Pose {
        rotation: DMat3::from_rotation_x(0.5),
        translation: DVec3::new(0.02, 0.01, 1.5),
    };
    let obj = square_marker_points(0.1);
    let img: Vec<DVec2> = obj
        .iter()
        .map(|p| k().project(truth.transform_point(*p)).unwrap())
        .collect();
    let both = solve_square_marker(&k(), 0.1, &[img[0], img[1], img[2], img[3]]).unwrap();
    let alt = both.alternative.expect("the second pose of the ambiguity");
    assert!(both.best.reprojection_rms <= alt.reprojection_rms);
    assert!(both.best.pose.rotation_angle_to(&truth) < 1e-8);
    // the other pose is a genuinely different rotation (about twice the tilt away)
    assert!(
        alt.pose.rotation_angle_to(&truth) > 0.3,
        "{}",
        alt.pose.rotation_angle_to(&truth)
    );
    // planar points off the z = 0 plane: a plane frame is found
    let off: Vec<DVec3> = obj
        .iter()
        .map(|p| DMat3::from_rotation_y(0.4) * *p + DVec3::new(0.3, -0.1, 0.2))
        .collect();
    let img: Vec<DVec2> = off
        .iter()
        .map(|p| k().project(truth.transform_point(*p)).unwrap())
        .collect();
    let sol = solve_pnp(&k(), &off, &img, PnpMethod::Planar).unwrap();
    assert!(sol.pose.rotation_angle_to(&truth) < 1e-8);
    assert!((sol.pose.translation - truth.translation).length() < 1e-8);
}

#[test]
fn noisy_accuracy_matches_the_peers_figures() {
    // bench_pnp.py (0.5 px noise): cv2 IPPE_SQUARE median rotation error ~1.0°, ITERATIVE on
    // 50 points 0.09°. The thresholds here sit 25 % above those medians.
    let mut rng = SplitMix64::new(7);
    let (mut rs, mut rc, mut ts) = (Vec::new(), Vec::new(), Vec::new());
    for _ in 0..400 {
        let (_, img, truth) = square_case(&mut rng, 0.5);
        let s = solve_square_marker(&k(), 0.1, &[img[0], img[1], img[2], img[3]]).unwrap();
        rs.push(s.best.pose.rotation_angle_to(&truth).to_degrees());
        ts.push(
            (s.best.pose.translation - truth.translation).length() / truth.translation.length(),
        );
        let (obj, img, truth) = cloud_case(&mut rng, 0.5);
        let s = solve_pnp(&k(), &obj, &img, PnpMethod::Lm).unwrap();
        rc.push(s.pose.rotation_angle_to(&truth).to_degrees());
        assert!(s.reprojection_rms < 0.85 && s.iterations < 50, "{s:?}");
    }
    let (ms, mc, mt) = (median(rs), median(rc), median(ts));
    assert!(ms < 1.25, "square: median rotation error {ms}°");
    assert!(mc < 0.11, "cloud: median rotation error {mc}°");
    assert!(mt < 0.01, "square: median relative translation error {mt}");
}

#[test]
fn bad_inputs_are_typed_errors() {
    let k = k();
    let obj = square_marker_points(0.1);
    let img = [
        DVec2::new(300.0, 200.0),
        DVec2::new(340.0, 200.0),
        DVec2::new(340.0, 240.0),
        DVec2::new(300.0, 240.0),
    ];
    assert!(matches!(
        solve_pnp(&k, &obj[..3], &img[..3], PnpMethod::Lm),
        Err(MathError::TooFewPoints {
            needed: 4,
            found: 3,
            ..
        })
    ));
    assert!(matches!(
        solve_pnp(&k, &obj, &img[..3], PnpMethod::Lm),
        Err(MathError::DimensionMismatch { .. })
    ));
    let line: Vec<DVec3> = (0..6).map(|i| DVec3::X * i as f64).collect();
    let limg: Vec<DVec2> = (0..6)
        .map(|i| DVec2::new(i as f64, 0.5 * i as f64))
        .collect();
    assert!(matches!(
        solve_pnp(&k, &line, &limg, PnpMethod::Lm),
        Err(MathError::Degenerate(_))
    ));
    assert!(matches!(
        solve_pnp_dlt(&k, &obj, &img),
        Err(MathError::TooFewPoints { .. })
    ));
    // eight points, five of them one point: too few distinct ones for the DLT
    let mut rng = SplitMix64::new(5);
    let (mut cloud, _, truth) = cloud_case(&mut rng, 0.0);
    cloud.truncate(8);
    for i in 1..5 {
        cloud[i] = cloud[0];
    }
    let seen: Vec<DVec2> = cloud
        .iter()
        .map(|p| k.project(truth.transform_point(*p)).unwrap())
        .collect();
    assert!(matches!(
        solve_pnp_dlt(&k, &cloud, &seen),
        Err(MathError::Degenerate(_))
    ));
    let mut nan = img;
    nan[2].x = f64::NAN;
    assert!(matches!(
        solve_pnp(&k, &obj, &nan, PnpMethod::Planar),
        Err(MathError::NonFinite { .. })
    ));
    let collinear_img = [
        DVec2::new(1.0, 1.0),
        DVec2::new(2.0, 2.0),
        DVec2::new(3.0, 3.0),
        DVec2::new(4.0, 4.0),
    ];
    assert!(matches!(
        solve_pnp(&k, &obj, &collinear_img, PnpMethod::Planar),
        Err(MathError::Degenerate(_))
    ));
    assert!(solve_square_marker(&k, -1.0, &img).is_err());
    // points that only a camera looking backwards could see
    let truth = Pose {
        rotation: DMat3::IDENTITY,
        translation: DVec3::new(0.0, 0.0, -1.0),
    };
    let cube: Vec<DVec3> = (0..8)
        .map(|i| DVec3::new((i % 2) as f64, ((i / 2) % 2) as f64, (i / 4) as f64) * 0.1)
        .collect();
    let seen: Vec<DVec2> = cube
        .iter()
        .map(|p| {
            let q = truth.transform_point(*p);
            DVec2::new(800.0 * q.x / q.z + 320.0, 800.0 * q.y / q.z + 240.0)
        })
        .collect();
    match solve_pnp(&k, &cube, &seen, PnpMethod::Lm) {
        Err(MathError::BehindCamera { .. }) => {}
        Ok(s) => assert!(cube.iter().all(|p| s.pose.transform_point(*p).z > 0.0)),
        Err(e) => panic!("unexpected {e}"),
    }
}

#[test]
fn solves_are_deterministic() {
    let mut rng = SplitMix64::new(3);
    let (obj, img, _) = cloud_case(&mut rng, 0.5);
    let a = solve_pnp(&k(), &obj, &img, PnpMethod::Lm).unwrap();
    let b = solve_pnp(&k(), &obj, &img, PnpMethod::Lm).unwrap();
    assert_eq!(
        a.pose.translation.x.to_bits(),
        b.pose.translation.x.to_bits()
    );
    assert_eq!(
        a.pose.rotation.x_axis.y.to_bits(),
        b.pose.rotation.x_axis.y.to_bits()
    );
}

/// Projects a marker image lying in the z = 0 plane (its black square of `side` metres
/// centred at the origin, printed top-left at (−s/2, s/2)) into a 640×480 grey frame with 4×4
/// supersampling over a mid-grey background.
pub(crate) fn warp_marker(id: usize, side: f64, pose: &Pose) -> GrayImage {
    let marker = MarkerDictionary::standard().render(id, 16).unwrap();
    let cell = side / 6.0;
    let (w, h) = (640u32, 480u32);
    // image → plane: invert the plane homography K [r1 r2 t]
    let kk = k().matrix();
    let hm = kk * DMat3::from_cols(pose.rotation.x_axis, pose.rotation.y_axis, pose.translation);
    let inv = hm.inverse();
    let mut data = vec![0u8; (w * h) as usize];
    for y in 0..h {
        for x in 0..w {
            let mut acc = 0.0;
            for sy in 0..4 {
                for sx in 0..4 {
                    let u = x as f64 - 0.375 + 0.25 * sx as f64;
                    let v = y as f64 - 0.375 + 0.25 * sy as f64;
                    let p = inv * DVec3::new(u, v, 1.0);
                    let (px, py) = (p.x / p.z, p.y / p.z);
                    // marker image pixel coordinates: 8 cells of 16 px, black square from cell 1
                    let mx = (px / cell + 4.0) * 16.0;
                    let my = (4.0 - py / cell) * 16.0;
                    acc += if mx >= 0.0 && my >= 0.0 && mx < 128.0 && my < 128.0 {
                        marker.data[my as usize * 128 + mx as usize] as f64
                    } else {
                        140.0
                    };
                }
            }
            data[(y * w + x) as usize] = (acc / 16.0).round() as u8;
        }
    }
    GrayImage::new(w, h, data).unwrap()
}

#[test]
fn detects_warped_markers_with_subpixel_corners_and_rotation() {
    let mut rng = SplitMix64::new(11);
    // the warp averages intensities linearly (no sRGB encoding): gamma 1
    let params = DetectorParams {
        edge_gamma: 1.0,
        ..Default::default()
    };
    let mut sq = 0.0;
    let mut n = 0;
    for trial in 0..12 {
        // the peers' poses look at the marker's back (R ≈ I puts its z axis away from the
        // camera); a printed marker is seen from the front, R ≈ diag(1, −1, −1)
        let (obj, _, pose) = square_case(&mut rng, 0.0);
        let truth = Pose {
            rotation: pose.rotation * DMat3::from_rotation_x(std::f64::consts::PI),
            translation: pose.translation,
        };
        let corners: Vec<DVec2> = obj
            .iter()
            .map(|p| k().project(truth.transform_point(*p)).unwrap())
            .collect();
        let id = (trial * 7) % MarkerDictionary::standard().len();
        let img = warp_marker(id, 0.1, &truth);
        let found = detect_markers(&img, MarkerDictionary::standard(), &params).unwrap();
        assert_eq!(found.len(), 1, "trial {trial}: {found:?}");
        assert_eq!(found[0].id, id);
        for (a, b) in found[0].corners.iter().zip(&corners) {
            sq += (*a - *b).length_squared();
            n += 1;
        }
        let pose = solve_square_marker(&k(), 0.1, &found[0].corners).unwrap();
        assert!(pose.best.pose.rotation_angle_to(&truth).to_degrees() < 3.0);
    }
    let rms = (sq / n as f64).sqrt();
    eprintln!("corner RMS {rms} px");
    assert!(rms < 0.25, "corner RMS {rms} px");
    // an empty frame has no markers; a wrongly sized buffer is an error
    let blank = GrayImage::new(64, 48, vec![200; 64 * 48]).unwrap();
    assert!(
        detect_markers(&blank, MarkerDictionary::standard(), &params)
            .unwrap()
            .is_empty()
    );
    assert!(GrayImage::new(4, 4, vec![0; 3]).is_err());
}

/// NaN or an infinity anywhere in a solver's input is a `NonFinite` error, never a pose:
/// every coordinate of every corner or point, the intrinsics, the marker side, the initial
/// pose of a refinement.
#[test]
fn non_finite_inputs_to_the_pose_solvers_are_errors() {
    let k = k();
    let mut rng = SplitMix64::new(11);
    let (obj, img, truth) = square_case(&mut rng, 0.0);
    let corners = [img[0], img[1], img[2], img[3]];
    let (cloud, cloud_img, _) = cloud_case(&mut rng, 0.0);
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        for i in 0..4 {
            for c in 0..2 {
                let mut px = corners;
                px[i][c] = bad;
                let got = solve_square_marker(&k, 0.1, &px);
                assert!(
                    matches!(got, Err(MathError::NonFinite { .. })),
                    "corner {i}.{c} = {bad}: {got:?}"
                );
            }
            for c in 0..3 {
                let mut o = obj.clone();
                o[i][c] = bad;
                let got = solve_planar(&k, &o, &img, &LmParams::default());
                assert!(matches!(got, Err(MathError::NonFinite { .. })), "{got:?}");
                let mut o = cloud.clone();
                o[i * 7][c] = bad;
                for method in [PnpMethod::Lm, PnpMethod::Planar] {
                    let got = solve_pnp(&k, &o, &cloud_img, method);
                    assert!(matches!(got, Err(MathError::NonFinite { .. })), "{got:?}");
                }
                let got = solve_pnp_dlt(&k, &o, &cloud_img);
                assert!(matches!(got, Err(MathError::NonFinite { .. })), "{got:?}");
            }
        }
        assert!(matches!(
            Pinhole::new(800.0, bad, 320.0, 240.0),
            Err(MathError::NonFinite { .. })
        ));
        assert!(matches!(
            solve_square_marker(&k, bad, &corners),
            Err(MathError::InvalidParameter { name: "side", .. })
        ));
        let mut init = truth;
        init.translation.z = bad;
        let got = refine_lm(&k, &obj, &img, init, &LmParams::default());
        assert!(
            matches!(got, Err(MathError::NonFinite { .. })),
            "a refinement from a {bad} pose: {got:?}"
        );
        let mut init = truth;
        init.rotation.y_axis.x = bad;
        let got = refine_lm(&k, &obj, &img, init, &LmParams::default());
        assert!(
            matches!(got, Err(MathError::NonFinite { .. })),
            "a refinement from a {bad} rotation: {got:?}"
        );
    }
    // an initial "rotation" that is not one: scaled, or a reflection
    for r in [
        truth.rotation * 2.0,
        truth.rotation * DMat3::from_diagonal(DVec3::new(1.0, 1.0, -1.0)),
    ] {
        let init = Pose {
            rotation: r,
            translation: truth.translation,
        };
        let got = refine_lm(&k, &obj, &img, init, &LmParams::default());
        assert!(
            matches!(
                got,
                Err(MathError::InvalidParameter {
                    name: "initial rotation",
                    ..
                })
            ),
            "{got:?}"
        );
    }
}

/// The detector's parameters are checked before any pixel is read, each error naming its
/// field; a buffer that does not match the image's size is an error.
#[test]
fn detector_parameters_and_buffers_are_checked() {
    let dict = MarkerDictionary::standard();
    let img = GrayImage::new(64, 48, vec![200; 64 * 48]).unwrap();
    let name_of = |p: DetectorParams| match detect_markers(&img, dict, &p) {
        Err(MathError::InvalidParameter { name, .. }) => name,
        other => panic!("{p:?}: {other:?}"),
    };
    for bad in [f64::NAN, f64::INFINITY] {
        let p = DetectorParams {
            threshold_offset: bad,
            ..Default::default()
        };
        assert_eq!(name_of(p), "threshold_offset");
        let p = DetectorParams {
            min_side_px: bad,
            ..Default::default()
        };
        assert_eq!(name_of(p), "min_side_px");
    }
    for gamma in [0.0, -2.2, f64::NAN, f64::INFINITY] {
        let p = DetectorParams {
            edge_gamma: gamma,
            ..Default::default()
        };
        assert_eq!(name_of(p), "edge_gamma");
    }
    let p = DetectorParams {
        min_side_px: 3.9,
        ..Default::default()
    };
    assert_eq!(name_of(p), "min_side_px");
    let p = DetectorParams {
        window_radii: Vec::new(),
        ..Default::default()
    };
    assert_eq!(name_of(p), "window_radii");
    let torn = GrayImage {
        width: 64,
        height: 48,
        data: vec![0; 100],
    };
    assert!(matches!(
        detect_markers(&torn, dict, &DetectorParams::default()),
        Err(MathError::DimensionMismatch { .. })
    ));
}

fn pose_from(w: [f64; 3], t: [f64; 3]) -> Option<Pose> {
    let w = DVec3::from_array(w);
    Some(Pose {
        rotation: rotation_from_vector(w).ok()?,
        translation: DVec3::from_array(t),
    })
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(64))]

    /// Exact projections of a random cloud seen by a random pose: the DLT and the refined
    /// solver return that pose, and it reprojects to the pixels.
    #[test]
    fn pnp_round_trips_random_poses(
        w in proptest::array::uniform3(-1.8f64..1.8),
        t in (-0.3f64..0.3, -0.2f64..0.2, 1.0f64..2.5),
        pts in proptest::collection::vec(proptest::array::uniform3(-0.2f64..0.2), 8..14),
    ) {
        let truth = pose_from(w, [t.0, t.1, t.2]).unwrap();
        let obj: Vec<DVec3> = pts.iter().map(|p| DVec3::from_array(*p)).collect();
        // a well-spread cloud: the smallest spread is not a tenth of the largest
        let (_, spread_w, _) = super::refine::spread(&obj);
        proptest::prop_assume!(spread_w[0] > 0.01 * spread_w[2]);
        let img: Vec<DVec2> = obj
            .iter()
            .map(|p| k().project(truth.transform_point(*p)).unwrap())
            .collect();
        let dlt = solve_pnp_dlt(&k(), &obj, &img).unwrap();
        proptest::prop_assert!(dlt.rotation_angle_to(&truth) < 1e-6, "{:?}", dlt);
        let sol = solve_pnp(&k(), &obj, &img, PnpMethod::Lm).unwrap();
        proptest::prop_assert!(sol.pose.rotation_angle_to(&truth) < 1e-9);
        proptest::prop_assert!((sol.pose.translation - truth.translation).length() < 1e-9);
        proptest::prop_assert!(sol.reprojection_rms < 1e-6);
    }

    /// A random planar target (a square marker, or points scattered on a tilted plane) seen
    /// exactly: the best pose fits to rounding, it is ranked no worse than the alternative,
    /// both put every point in front of the camera, and where the alternative fits visibly
    /// worse (more than 0.01 px) the best is the truth.
    #[test]
    fn planar_poses_round_trip_and_rank(
        tilt in 0.0f64..1.05,
        azimuth in 0.0f64..std::f64::consts::TAU,
        spin in -3.1f64..3.1,
        t in (-0.1f64..0.1, -0.1f64..0.1, 0.4f64..2.0),
        scatter in proptest::option::of((
            proptest::collection::vec(proptest::array::uniform2(-0.1f64..0.1), 5..9),
            proptest::array::uniform3(-0.8f64..0.8),
        )),
    ) {
        let axis = DVec3::new(azimuth.cos(), azimuth.sin(), 0.0);
        // seen from the front: the marker's z axis points at the camera
        let truth = Pose {
            rotation: DMat3::from_axis_angle(axis, tilt)
                * DMat3::from_rotation_z(spin)
                * DMat3::from_rotation_x(std::f64::consts::PI),
            translation: DVec3::new(t.0, t.1, t.2),
        };
        let obj: Vec<DVec3> = match &scatter {
            None => square_marker_points(0.1).to_vec(),
            Some((uv, w)) => {
                let plane = rotation_from_vector(DVec3::from_array(*w)).unwrap();
                uv.iter()
                    .map(|p| plane * DVec3::new(p[0], p[1], 0.0) + DVec3::new(0.01, -0.02, 0.03))
                    .collect()
            }
        };
        let cam: Vec<DVec3> = obj.iter().map(|p| truth.transform_point(*p)).collect();
        proptest::prop_assume!(cam.iter().all(|p| p.z > 0.1));
        let img: Vec<DVec2> = cam.iter().map(|p| k().project(*p).unwrap()).collect();
        let (_, spread_w, _) = super::refine::spread(&obj);
        proptest::prop_assume!(spread_w[1] > 0.05 * spread_w[2]);
        let both = solve_planar(&k(), &obj, &img, &LmParams::default()).unwrap();
        proptest::prop_assert!(both.best.reprojection_rms < 1e-6, "{:?}", both.best);
        for sol in std::iter::once(&both.best).chain(both.alternative.iter()) {
            proptest::prop_assert!(obj.iter().all(|p| sol.pose.transform_point(*p).z > 0.0));
            let rms = reprojection_rms(&k(), &sol.pose, &obj, &img).unwrap();
            proptest::prop_assert!((rms - sol.reprojection_rms).abs() < 1e-9);
        }
        if let Some(alt) = both.alternative {
            proptest::prop_assert!(both.best.reprojection_rms <= alt.reprojection_rms);
            if alt.reprojection_rms > 0.01 {
                proptest::prop_assert!(both.best.pose.rotation_angle_to(&truth) < 1e-7);
            }
        } else {
            proptest::prop_assert!(both.best.pose.rotation_angle_to(&truth) < 1e-7);
        }
    }
}

/// A marker cut by the image border is not reported (its corners would be guesses, and a pose
/// from them wrong); the same marker wholly inside is, and so is one whose quiet zone alone
/// is cut (its black square is whole).
#[test]
fn a_marker_cut_by_the_image_border_is_not_reported() {
    let dict = MarkerDictionary::by_name("aruco-4x4-50").unwrap();
    let marker = dict.render(3, 12).unwrap(); // 8 cells of 12 px: the square is 6 cells
    let find_at = |x0: i64, y0: i64| {
        let (w, h) = (200i64, 160i64);
        let mut data = vec![255u8; (w * h) as usize];
        for y in 0..marker.height as i64 {
            for x in 0..marker.width as i64 {
                let (u, v) = (x0 + x, y0 + y);
                if (0..w).contains(&u) && (0..h).contains(&v) {
                    data[(v * w + u) as usize] =
                        marker.data[(y * marker.width as i64 + x) as usize];
                }
            }
        }
        let img = GrayImage::new(w as u32, h as u32, data).unwrap();
        detect_markers(&img, dict, &DetectorParams::default())
            .unwrap()
            .iter()
            .map(|d| d.id)
            .collect::<Vec<_>>()
    };
    assert_eq!(find_at(50, 30), [3]);
    // only the white quiet zone (12 px) lies beyond the left edge
    assert_eq!(find_at(-10, 30), [3]);
    // a sixth of the black square beyond the left, the top, the right, the bottom edge
    assert!(find_at(-24, 30).is_empty());
    assert!(find_at(50, -24).is_empty());
    assert!(find_at(200 - 96 + 24, 30).is_empty());
    assert!(find_at(50, 160 - 96 + 24).is_empty());
}
