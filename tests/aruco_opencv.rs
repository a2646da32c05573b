//! cgar decodes OpenCV's own marker images: every id of every OpenCV dictionary, drawn by
//! `cv2.aruco.generateImageMarker` (the sheets in `tests/data/aruco/`, written by
//! `tools/aruco/export_dictionaries.py`), under all four rotations, with OpenCV's corner order:
//! the printed marker's top-left, top-right, bottom-right, bottom-left.

// helpers of a test: a failure is a panic with its message
#![allow(clippy::unwrap_used, clippy::panic)]

use cgar_math::glam::DVec2;
use cgar_math::tracking::{DetectorParams, GrayImage, MarkerDictionary, detect_markers};

/// Pixels per cell on the sheets, and tiles per row (as the export script wrote them).
const CELL: u32 = 6;
const COLUMNS: u32 = 25;
/// White added around a cropped tile so the quiet zone is wide enough for the threshold.
const PAD: u32 = 12;

fn sheet(name: &str) -> GrayImage {
    let path = format!("{}/tests/data/aruco/{name}.png", env!("CARGO_MANIFEST_DIR"));
    let img = image::open(&path)
        .unwrap_or_else(|e| panic!("{path}: {e}"))
        .to_luma8();
    let (w, h) = img.dimensions();
    GrayImage::new(w, h, img.into_raw()).unwrap()
}

/// Tile `id` of the sheet with PAD white pixels around it.
fn tile(sheet: &GrayImage, bits: u32, id: u32) -> GrayImage {
    let t = (bits + 4) * CELL;
    let (x0, y0) = ((id % COLUMNS) * t, (id / COLUMNS) * t);
    let s = t + 2 * PAD;
    let mut data = vec![255u8; (s * s) as usize];
    for y in 0..t {
        for x in 0..t {
            data[((y + PAD) * s + x + PAD) as usize] =
                sheet.data[((y0 + y) * sheet.width + x0 + x) as usize];
        }
    }
    GrayImage::new(s, s, data).unwrap()
}

/// The image turned 90° clockwise: pixel (x, y) moves to (S − 1 − y, x).
fn turn(img: &GrayImage) -> GrayImage {
    let s = img.width;
    let mut data = vec![0u8; img.data.len()];
    for y in 0..s {
        for x in 0..s {
            data[(x * s + (s - 1 - y)) as usize] = img.data[(y * s + x) as usize];
        }
    }
    GrayImage::new(s, s, data).unwrap()
}

#[test]
fn every_opencv_marker_decodes_under_every_rotation_with_opencvs_corner_order() {
    for name in [
        "aruco-4x4-50",
        "aruco-5x5-100",
        "aruco-6x6-250",
        "apriltag-36h11",
    ] {
        let dict = MarkerDictionary::by_name(name).unwrap();
        let sheet = sheet(name);
        let n = dict.bits();
        // the black square's pixels span PAD + CELL ..= PAD + CELL + side − 1
        let side = ((n + 2) * CELL) as f64;
        let lo = (PAD + CELL) as f64 - 0.5;
        let hi = lo + side;
        let size = ((n + 4) * CELL + 2 * PAD) as f64;
        for id in 0..dict.len() as u32 {
            let mut img = tile(&sheet, n, id);
            let mut want = [
                DVec2::new(lo, lo),
                DVec2::new(hi, lo),
                DVec2::new(hi, hi),
                DVec2::new(lo, hi),
            ];
            for turns in 0..4 {
                let found = detect_markers(&img, dict, &DetectorParams::default()).unwrap();
                assert_eq!(found.len(), 1, "{name} id {id} turned {turns}: {found:?}");
                let d = &found[0];
                assert_eq!(
                    (d.id, d.bit_errors),
                    (id as usize, 0),
                    "{name} id {id} turned {turns}"
                );
                for (got, want) in d.corners.iter().zip(&want) {
                    assert!(
                        (*got - *want).length() < 0.1,
                        "{name} id {id} turned {turns}: corner {got} want {want}"
                    );
                }
                img = turn(&img);
                // a continuous point (x, y) turns to (S − 1 − y, x)
                for p in &mut want {
                    *p = DVec2::new(size - 1.0 - p.y, p.x);
                }
            }
        }
    }
}

/// A whole sheet at once (markers 12 px apart): every id found exactly once.
#[test]
fn a_whole_sheet_finds_every_id_once() {
    for name in [
        "aruco-4x4-50",
        "aruco-5x5-100",
        "aruco-6x6-250",
        "apriltag-36h11",
    ] {
        let dict = MarkerDictionary::by_name(name).unwrap();
        let sheet = sheet(name);
        let mut found: Vec<usize> = detect_markers(&sheet, dict, &DetectorParams::default())
            .unwrap()
            .iter()
            .map(|d| d.id)
            .collect();
        found.sort_unstable();
        assert_eq!(found, (0..dict.len()).collect::<Vec<_>>(), "{name}");
    }
}
