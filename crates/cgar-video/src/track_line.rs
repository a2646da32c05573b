//! The tracker's output, one JSON line per frame: what the `track` example prints and the web
//! page logs after `cgar-track ` (`?log=track`), written by one function so the two agree.
//!
//! `{"frame": i, "markers": [{"id": n, "corners": [[x, y], … 4], "rotation": [[…], […], […]],
//! "translation": [x, y, z], "rms_px": e}]}` in OpenCV's conventions: corners the printed
//! marker's top-left, top-right, bottom-right, bottom-left with pixel centres at integers;
//! `rotation` (a list of rows) and `translation` are camera_from_marker for the object points
//! (−s/2, s/2, 0), (s/2, s/2, 0), (s/2, −s/2, 0), (−s/2, −s/2, 0).

use std::fmt::Write;

use cgar_math::glam::DVec2;
use cgar_math::tracking::Pose;

/// One marker of a frame's line.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TrackedMarker {
    /// Its id in the dictionary.
    pub id: usize,
    /// Its corners, pixels (OpenCV's order and convention).
    pub corners: [DVec2; 4],
    /// camera_from_marker, vision frame (x right, y down, z forward).
    pub pose: Pose,
    /// Reprojection RMS of the pose, pixels.
    pub rms_px: f64,
}

/// The JSON line of frame `frame` (no newline).
///
/// ```
/// use cgar_video::{TrackedMarker, track_line};
/// use cgar_math::glam::DVec2;
/// use cgar_math::tracking::Pose;
///
/// assert_eq!(track_line(3, &[]), r#"{"frame": 3, "markers": []}"#);
/// let m = TrackedMarker { id: 7, corners: [DVec2::ZERO; 4], pose: Pose::IDENTITY, rms_px: 0.5 };
/// assert!(track_line(0, &[m]).contains(r#""rotation": [[1, 0, 0], [0, 1, 0], [0, 0, 1]]"#));
/// ```
pub fn track_line(frame: u64, markers: &[TrackedMarker]) -> String {
    let mut s = format!("{{\"frame\": {frame}, \"markers\": [");
    for (i, m) in markers.iter().enumerate() {
        if i > 0 {
            s.push_str(", ");
        }
        let _ = write!(s, "{{\"id\": {}, \"corners\": [", m.id);
        for (j, c) in m.corners.iter().enumerate() {
            let sep = if j > 0 { ", " } else { "" };
            let _ = write!(s, "{sep}[{}, {}]", number(c.x), number(c.y));
        }
        s.push_str("], \"rotation\": [");
        let r = m.pose.rotation;
        for row in 0..3 {
            let sep = if row > 0 { ", " } else { "" };
            let _ = write!(
                s,
                "{sep}[{}, {}, {}]",
                number(r.x_axis[row]),
                number(r.y_axis[row]),
                number(r.z_axis[row])
            );
        }
        let t = m.pose.translation;
        let _ = write!(
            s,
            "], \"translation\": [{}, {}, {}], \"rms_px\": {}}}",
            number(t.x),
            number(t.y),
            number(t.z),
            number(m.rms_px)
        );
    }
    s.push_str("]}");
    s
}

/// A JSON number: Rust's shortest round-trip digits; `null` for NaN and ±∞, which JSON lacks.
fn number(x: f64) -> String {
    if x.is_finite() {
        format!("{x}")
    } else {
        "null".to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cgar_math::glam::{DMat3, DVec3};

    /// Every number comes back bit for bit through a JSON reader written for the test (rows of
    /// the rotation as rows), and a non-finite value becomes `null`.
    #[test]
    fn the_line_holds_every_number_exactly() {
        let rotation = DMat3::from_cols(
            DVec3::new(0.1, 0.2, 0.3),
            DVec3::new(-1e-9, 0.5, 1.0 / 3.0),
            DVec3::new(7.0, 8.0, 9.5),
        );
        let m = TrackedMarker {
            id: 42,
            corners: [
                DVec2::new(1.25, 2.5),
                DVec2::new(3.0, 4.0),
                DVec2::new(5.0, 6.0),
                DVec2::new(7.0, 8.0),
            ],
            pose: Pose {
                rotation,
                translation: DVec3::new(0.01, -0.02, 0.345),
            },
            rms_px: f64::NAN,
        };
        let line = track_line(9, &[m, m]);
        let v: serde_json::Value = serde_json::from_str(&line).expect("valid JSON");
        let num = |x: &serde_json::Value| x.as_f64().unwrap().to_bits();
        assert_eq!(v["frame"], 9);
        assert_eq!(v["markers"].as_array().unwrap().len(), 2);
        let m0 = &v["markers"][0];
        assert_eq!(m0["id"], 42);
        for (k, c) in m.corners.iter().enumerate() {
            assert_eq!(num(&m0["corners"][k][0]), c.x.to_bits());
            assert_eq!(num(&m0["corners"][k][1]), c.y.to_bits());
        }
        // rotation[r][c], as numpy's R.tolist()
        for r in 0..3 {
            for c in 0..3 {
                assert_eq!(num(&m0["rotation"][r][c]), rotation.col(c)[r].to_bits());
            }
        }
        for (k, t) in [0.01, -0.02, 0.345].iter().enumerate() {
            assert_eq!(num(&m0["translation"][k]), f64::to_bits(*t));
        }
        assert!(m0["rms_px"].is_null());
        assert!(
            line.starts_with("{\"frame\": 9, \"markers\": [{\"id\": 42, \"corners\": [[1.25, 2.5]")
        );
        assert_eq!(line.matches("\"id\"").count(), 2);
        assert!(line.ends_with("\"rms_px\": null}]}"));
    }
}
