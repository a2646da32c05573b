//! A synthetic camera on the CPU: a printed marker on a textured table, seen from a camera
//! that sways around it, with the true pose of every frame — a frame source for scenes and
//! tests when there is no camera and no video (the GPU's synthetic frames are
//! `cgar-render`'s `ar` module; these need no GPU and no readback).

use cgar_math::glam::{DMat3, DVec2, DVec3};
use cgar_math::tracking::{MarkerBoard, MarkerBoardParams, MarkerDictionary, Pinhole, Pose};

use crate::FrameSource;
use crate::error::{Result, VideoError};
use crate::pixel::{Frame, PixelFormat};

/// What the synthetic camera sees.
#[derive(Debug, Clone, PartialEq)]
pub struct SyntheticParams {
    /// Frame width, pixels. Default 640.
    pub width: u32,
    /// Frame height, pixels. Default 480.
    pub height: u32,
    /// Intrinsics. Default f = 800 px, principal point (319.5, 239.5).
    pub intrinsics: Pinhole,
    /// The marker's dictionary name. Default `aruco-4x4-50`.
    pub dictionary: &'static str,
    /// The marker's id. Default 7.
    pub marker_id: usize,
    /// Side of the black square, metres. Default 0.05.
    pub marker_side: f64,
    /// Distance of the camera from the marker, metres. Default 0.45.
    pub distance: f64,
    /// Frames per second of the sway (one sway cycle is 6 s). Default 30.
    pub fps: f64,
    /// Show this calibration board in place of the single marker (`dictionary`, `marker_id`
    /// and `marker_side` then do not apply; the truth is camera_from_board). Default none.
    pub board: Option<MarkerBoardParams>,
}

impl Default for SyntheticParams {
    fn default() -> Self {
        Self {
            width: 640,
            height: 480,
            intrinsics: Pinhole {
                fx: 800.0,
                fy: 800.0,
                cx: 319.5,
                cy: 239.5,
            },
            dictionary: "aruco-4x4-50",
            marker_id: 7,
            marker_side: 0.05,
            distance: 0.45,
            fps: 30.0,
            board: None,
        }
    }
}

/// The synthetic camera (a [`FrameSource`] that never ends).
#[derive(Debug, Clone)]
pub struct SyntheticCamera {
    params: SyntheticParams,
    /// The printed plane (the marker with its quiet zone, or the board with its margin), one
    /// byte per cell, row-major.
    cells: Vec<u8>,
    cells_w: u32,
    cells_h: u32,
    /// Side of one cell on the plane, metres.
    cell: f64,
    buffer: Vec<u8>,
    next: u64,
    truth: Pose,
}

impl SyntheticCamera {
    /// A camera with these settings.
    pub fn new(params: SyntheticParams) -> Result<Self> {
        let (img, cell) = match &params.board {
            Some(b) => {
                let board = MarkerBoard::new(*b)?;
                (board.render(1)?, board.cell())
            }
            None => {
                let dict = MarkerDictionary::by_name(params.dictionary)?;
                // the black square is N + 2 of the N + 4 cells (a quiet-zone cell each side)
                (
                    dict.render(params.marker_id, 1)?,
                    params.marker_side / (dict.bits() + 2) as f64,
                )
            }
        };
        let usable = params.marker_side > 0.0
            && params.distance > 4.0 * params.marker_side
            && params.fps > 0.0
            && params.fps.is_finite();
        if !usable || params.width < 16 || params.height < 16 {
            return Err(VideoError::Settings(format!(
                "synthetic camera: need side > 0, distance > 4·side, fps > 0 and a frame of at \
                 least 16×16 (got side {}, distance {}, fps {}, {}×{})",
                params.marker_side, params.distance, params.fps, params.width, params.height
            )));
        }
        let n = params.width as usize * params.height as usize;
        Ok(Self {
            cells_w: img.width,
            cells_h: img.height,
            cells: img.data,
            cell,
            buffer: vec![0; n],
            next: 0,
            truth: Self::pose_at(&params, 0),
            params,
        })
    }

    /// camera_from_marker (OpenCV's convention, the marker's z towards the camera) at frame
    /// `index`: the camera sways ±25° about two axes and turns ±20° about its view.
    pub fn pose_at(params: &SyntheticParams, index: u64) -> Pose {
        let t = index as f64 / params.fps;
        let w = std::f64::consts::TAU / 6.0;
        let tilt_x = 0.45 * (w * t).sin();
        let tilt_y = 0.4 * (0.7 * w * t).cos();
        let roll = 0.35 * (0.5 * w * t).sin();
        // marker upright facing the camera: x right, y up (image y down), z towards the camera
        let facing = DMat3::from_diagonal(DVec3::new(1.0, -1.0, -1.0));
        let rotation = DMat3::from_rotation_x(tilt_x)
            * DMat3::from_rotation_y(tilt_y)
            * DMat3::from_rotation_z(roll)
            * facing;
        let drift = DVec3::new(0.03 * (0.3 * w * t).sin(), 0.02 * (0.4 * w * t).cos(), 0.0);
        Pose {
            rotation,
            translation: DVec3::new(0.0, 0.0, params.distance) + drift,
        }
    }

    /// The true pose of the frame last returned.
    pub fn truth(&self) -> Pose {
        self.truth
    }

    /// The settings.
    pub fn params(&self) -> &SyntheticParams {
        &self.params
    }

    fn render(&mut self, pose: &Pose) {
        let p = &self.params;
        let k = p.intrinsics;
        let (w, h) = (p.width as usize, p.height as usize);
        // pixel → marker plane: invert K [r1 r2 t]
        let hm = k.matrix()
            * DMat3::from_cols(pose.rotation.x_axis, pose.rotation.y_axis, pose.translation);
        let inv = hm.inverse();
        let (cells_w, cells_h) = (self.cells_w as f64, self.cells_h as f64);
        let cell = self.cell;
        let (half_w, half_h) = (0.5 * cell * cells_w, 0.5 * cell * cells_h);
        for y in 0..h {
            for x in 0..w {
                let mut sum = 0.0;
                for (dx, dy) in [(-0.25, -0.25), (0.25, -0.25), (-0.25, 0.25), (0.25, 0.25)] {
                    let q = inv * DVec3::new(x as f64 + dx, y as f64 + dy, 1.0);
                    let m = DVec2::new(q.x / q.z, q.y / q.z);
                    // plane coordinates: (−half_w, half_h) is the top-left of the quiet zone
                    let (u, v) = ((m.x + half_w) / cell, (half_h - m.y) / cell);
                    sum += if q.z > 0.0 && u >= 0.0 && v >= 0.0 && u < cells_w && v < cells_h {
                        let c = self.cells[v as usize * self.cells_w as usize + u as usize];
                        if c > 127 { 210.0 } else { 20.0 }
                    } else {
                        // the table: soft wood-like stripes in the plane
                        let s = (m.x * 37.0 + (m.y * 5.0).sin()).sin() * 0.5 + 0.5;
                        90.0 + 40.0 * s
                    };
                }
                self.buffer[y * w + x] = (sum / 4.0).round() as u8;
            }
        }
    }
}

impl FrameSource for SyntheticCamera {
    fn next_frame(&mut self) -> Result<Option<Frame<'_>>> {
        let index = self.next;
        self.next += 1;
        let pose = Self::pose_at(&self.params, index);
        self.render(&pose);
        self.truth = pose;
        Frame::new(
            self.params.width,
            self.params.height,
            PixelFormat::Gray8,
            &self.buffer,
            index,
        )
        .map(Some)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cgar_math::tracking::{DetectorParams, GrayImage, detect_markers, solve_square_marker};

    /// The detector finds the marker in every synthetic frame, and the pose solved from its
    /// corners is the true one (within what a 2×2-supersampled picture allows).
    #[test]
    fn synthetic_frames_track_to_their_true_pose() {
        let params = SyntheticParams::default();
        let mut cam = SyntheticCamera::new(params.clone()).unwrap();
        let dict = MarkerDictionary::by_name(params.dictionary).unwrap();
        let mut gray = GrayImage::new(1, 1, vec![0]).unwrap();
        for _ in 0..6 {
            for _ in 0..14 {
                cam.next_frame().unwrap();
            }
            let f = cam.next_frame().unwrap().unwrap();
            f.to_gray(&mut gray).unwrap();
            let truth = cam.truth();
            let found = detect_markers(&gray, dict, &DetectorParams::default()).unwrap();
            assert_eq!(found.len(), 1);
            assert_eq!(found[0].id, 7);
            let pose =
                solve_square_marker(&params.intrinsics, params.marker_side, &found[0].corners)
                    .unwrap()
                    .best
                    .pose;
            assert!(pose.rotation_angle_to(&truth).to_degrees() < 1.0);
            assert!(
                (pose.translation - truth.translation).length() < 0.01 * truth.translation.length()
            );
        }
    }

    /// With a board in place of the marker, its markers are found where K and the true
    /// camera_from_board put the board's own corner points (within half a pixel).
    #[test]
    fn a_synthetic_board_is_seen_where_its_pose_puts_it() {
        let params = SyntheticParams {
            board: Some(MarkerBoardParams::default()),
            ..SyntheticParams::default()
        };
        let board = MarkerBoard::new(MarkerBoardParams::default()).unwrap();
        let mut cam = SyntheticCamera::new(params.clone()).unwrap();
        let mut gray = GrayImage::new(1, 1, vec![0]).unwrap();
        for _ in 0..4 {
            for _ in 0..20 {
                cam.next_frame().unwrap();
            }
            cam.next_frame()
                .unwrap()
                .unwrap()
                .to_gray(&mut gray)
                .unwrap();
            let truth = cam.truth();
            let found =
                detect_markers(&gray, board.dictionary(), &DetectorParams::default()).unwrap();
            assert!(board.markers_in(&found) >= 16, "{} markers", found.len());
            for d in &found {
                let on_board = board.marker_corners(d.id).expect("a board id");
                for (c, b) in d.corners.iter().zip(on_board) {
                    let want = params
                        .intrinsics
                        .project(truth.transform_point(DVec3::new(b.x, b.y, 0.0)))
                        .unwrap();
                    // 2×2 supersampling of 3 cm markers at 0.45 m (≈ 50 px): a few tenths
                    assert!((*c - want).length() < 0.5, "id {}: {c} vs {want}", d.id);
                }
            }
        }
    }

    #[test]
    fn bad_synthetic_settings_are_refused() {
        let bad = |f: fn(&mut SyntheticParams)| {
            let mut p = SyntheticParams::default();
            f(&mut p);
            SyntheticCamera::new(p).is_err()
        };
        assert!(bad(|p| p.dictionary = "nope"));
        assert!(bad(|p| p.marker_id = 50));
        assert!(bad(|p| p.marker_side = 0.0));
        assert!(bad(|p| p.distance = 0.1));
        assert!(bad(|p| p.fps = f64::NAN));
        assert!(bad(|p| p.width = 4));
    }
}
