//! The live AR scene's tests (no GPU: the GPU ones are the app's).

use super::*;
use cgar_video::Y4mWriter;

/// The synthetic camera's frames track to its true pose (corners found, pose within a
/// degree and 1 % of the distance); V in the two conventions is the same matrix with the
/// camera axes flipped.
#[test]
fn the_synthetic_camera_is_tracked_to_its_true_pose() {
    let mut scene = LiveArScene::default();
    for _ in 0..20 {
        assert!(scene.step().unwrap());
        let Ok(Source::Synthetic(cam)) = &scene.source else {
            panic!("synthetic source")
        };
        let truth = cam.truth();
        assert_eq!(scene.visible().count(), 1);
        let t = &scene.tracks[0];
        assert_eq!(t.id, 7);
        assert!(t.pose.rotation_angle_to(&truth).to_degrees() < 1.0);
        assert!(
            (t.pose.translation - truth.translation).length() < 0.01 * truth.translation.length()
        );
    }
    let (lecture, gpu) = scene.view_matrices().unwrap();
    let v = scene.tracks[0].pose.camera_from_object();
    for c in 0..4 {
        let (l, g, o) = (lecture.col(c), gpu.col(c), v.col(c));
        assert_eq!((l.x, l.y, l.z, l.w), (-o.x, -o.y, o.z, o.w));
        assert_eq!((g.x, g.y, g.z, g.w), (o.x, -o.y, -o.z, o.w));
    }
}

/// f = w / (2 tan(fovx/2)): 60° on 640 pixels is 320/tan 30° = 554.256 px.
#[test]
fn intrinsics_from_the_field_of_view_by_hand() {
    let s = LiveArSettings {
        intrinsics: IntrinsicsInput::FieldOfView { fovx_deg: 60.0 },
        ..LiveArSettings::default()
    };
    let k = s.pinhole(640, 480).unwrap();
    assert!((k.fx - 320.0 / 30f64.to_radians().tan()).abs() < 1e-9);
    assert_eq!((k.cx, k.cy), (319.5, 239.5));
    // the default is the synthetic camera's f = 800 px
    let k = LiveArSettings::default().pinhole(640, 480).unwrap();
    assert!((k.fx - 800.0).abs() < 1e-9);
}

/// A video whose marker leaves: no pose is kept beyond 0.2 s of stream time; a truncated
/// file is an error naming it, and the scene goes on with what it had.
#[test]
fn a_marker_that_leaves_is_not_drawn_after_a_fifth_of_a_second() {
    let dir = std::env::temp_dir().join(format!("cgar-live-ar-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("leaves.y4m");
    let mut cam = SyntheticCamera::new(SyntheticParams::default()).unwrap();
    let mut bytes = Vec::new();
    let mut w = Y4mWriter::new(&mut bytes, 640, 480, (24, 1)).unwrap();
    let mut gray = GrayImage::new(1, 1, vec![0]).unwrap();
    for _ in 0..3 {
        cam.next_frame()
            .unwrap()
            .unwrap()
            .to_gray(&mut gray)
            .unwrap();
        w.write_gray(&gray.data).unwrap();
    }
    for _ in 0..9 {
        w.write_gray(&vec![128; 640 * 480]).unwrap();
    }
    w.finish().unwrap();
    std::fs::write(&path, &bytes).unwrap();
    let mut scene = LiveArScene::default();
    scene
        .open_video(&VideoInput::File(path.to_str().unwrap().to_string()))
        .unwrap();
    let mut drawn = Vec::new();
    for _ in 0..12 {
        assert!(scene.step().unwrap());
        drawn.push(scene.tracks.len());
    }
    // seen in frames 0–2 (t = 1/24 … 3/24 s); kept while t − 0.125 ≤ 0.2, i.e. while
    // (k + 1)/24 ≤ 0.325: frames 0–6
    assert_eq!(drawn, [1, 1, 1, 1, 1, 1, 1, 0, 0, 0, 0, 0]);
    assert_eq!(scene.visible().count(), 0);
    // a cut file
    let cut = dir.join("cut.y4m");
    std::fs::write(&cut, &bytes[..bytes.len() / 2 - 10]).unwrap();
    scene
        .open_video(&VideoInput::File(cut.to_str().unwrap().to_string()))
        .unwrap();
    let err = (0..12)
        .find_map(|_| scene.step().err())
        .unwrap()
        .to_string();
    assert!(err.contains("truncated"), "{err}");
    assert!(
        scene
            .open_video(&VideoInput::File("/no/such.y4m".into()))
            .unwrap_err()
            .to_string()
            .contains("/no/such.y4m")
    );
    std::fs::remove_dir_all(&dir).unwrap();
}

/// The page's options: each sets what it names, a bad one is an error naming it, and
/// the intrinsics come all four or not at all.
#[test]
fn url_options_set_the_tracker_or_name_their_problem() {
    use super::super::Scene;
    let options = |pairs: &'static [(&'static str, &'static str)]| {
        move |k: &str| {
            pairs
                .iter()
                .find(|(key, _)| *key == k)
                .map(|(_, v)| v.to_string())
        }
    };
    let mut scene = LiveArScene::default();
    scene
        .configure(&options(&[
            ("dictionary", "aruco-6x6-250"),
            ("side", "0.08"),
            ("fx", "610"),
            ("fy", "612.5"),
            ("cx", "300"),
            ("cy", "200.25"),
            ("log", "track"),
            ("scene", "live-ar"),
        ]))
        .unwrap();
    let s = &scene.settings;
    assert_eq!(
        (s.dictionary, s.marker_side, s.log_track),
        ("aruco-6x6-250", 0.08, true)
    );
    assert_eq!(
        s.intrinsics,
        IntrinsicsInput::Typed(Pinhole {
            fx: 610.0,
            fy: 612.5,
            cx: 300.0,
            cy: 200.25
        })
    );
    let err = |pairs| {
        LiveArScene::default()
            .configure(&options(pairs))
            .unwrap_err()
            .to_string()
    };
    assert!(err(&[("dictionary", "aruco-9x9")]).contains("aruco-9x9"));
    assert!(err(&[("side", "big")]).contains("side"));
    assert!(err(&[("side", "-1")]).contains("positive"));
    assert!(err(&[("fx", "800")]).contains("all four"));
    assert!(err(&[("fx", "0"), ("fy", "1"), ("cx", "1"), ("cy", "1")]).contains("fx fy cx cy"));
    assert!(err(&[("log", "everything")]).contains("log=track"));
    // nothing given: the defaults stay
    let mut plain = LiveArScene::default();
    plain.configure(&|_| None).unwrap();
    assert_eq!(plain.settings, LiveArSettings::default());
}

/// "Print a marker": the PNG's bytes decode (by the image crate) to a sheet on which the
/// detector finds the marker asked for, and the name says what it is.
#[test]
fn the_printed_sheet_holds_the_marker_asked_for() {
    let mut scene = LiveArScene {
        print_id: 23,
        ..LiveArScene::default()
    };
    scene.settings.marker_side = 0.04;
    let (name, png) = scene.print_sheet().unwrap();
    assert_eq!(name, "marker-aruco-4x4-50-23-40mm.png");
    let img = image::load_from_memory(&png).unwrap().to_luma8();
    // 40 mm at 300 dpi: 472 px of black square, margins around it
    assert!(img.width() > 472 && img.height() > 472);
    let gray = GrayImage::new(img.width(), img.height(), img.into_raw()).unwrap();
    let dict = MarkerDictionary::by_name("aruco-4x4-50").unwrap();
    let found = detect_markers(&gray, dict, &DetectorParams::default()).unwrap();
    assert_eq!(found.iter().map(|d| d.id).collect::<Vec<_>>(), [23]);
    scene.print_id = 50; // aruco-4x4-50 has ids 0..=49
    assert!(scene.print_sheet().is_err());
}

/// The calibration mode (preset `calibrate`): the synthetic camera films the board while it
/// sways, a view is collected every half second, and from the views of five seconds the
/// calibration finds the synthetic camera's true K (f = 800 px, principal point (319.5,
/// 239.5): `SyntheticParams::default()`) within 0.5 % — from a starting guess of f = 554 px —
/// with no distortion to speak of; "use" then tracks with it.
#[test]
fn the_board_calibrates_the_synthetic_camera_to_its_true_intrinsics() {
    use super::super::SceneMeta;
    let mut scene = LiveArScene::default();
    assert!(scene.load_preset("calibrate"));
    let guess = scene.settings.pinhole(640, 480).unwrap();
    assert!((guess.fx - 554.256).abs() < 1e-3, "{}", guess.fx);
    // too early: fewer than six views is an error saying so
    for _ in 0..20 {
        scene.step().unwrap();
    }
    assert!(scene.calibration.views.len() < MIN_VIEWS);
    assert!(
        scene
            .calibration
            .run()
            .unwrap_err()
            .to_string()
            .contains("at least 6")
    );
    for _ in 0..130 {
        scene.step().unwrap();
    }
    let views = scene.calibration.views.len();
    assert!((9..=11).contains(&views), "{views} views in 5 s");
    assert!(scene.calibration.views.iter().all(|v| v.object.len() >= 16));
    let cal = scene.calibration.run().unwrap().clone();
    let k = cal.intrinsics;
    let truth = SyntheticParams::default().intrinsics;
    for (got, want, name) in [
        (k.fx, truth.fx, "fx"),
        (k.fy, truth.fy, "fy"),
        (k.cx, truth.cx, "cx"),
        (k.cy, truth.cy, "cy"),
    ] {
        assert!(
            (got - want).abs() <= 0.005 * want,
            "{name} = {got}, truth {want}"
        );
    }
    assert!(cal.distortion[0].abs() < 0.05 && cal.distortion[1].abs() < 0.5);
    assert!(cal.rms_px < 0.5, "{}", cal.rms_px);
    eprintln!(
        "calibration: fx {:.3} fy {:.3} cx {:.3} cy {:.3} k {:?} rms {:.4} px, {views} views",
        k.fx, k.fy, k.cx, k.cy, cal.distortion, cal.rms_px
    );
}
