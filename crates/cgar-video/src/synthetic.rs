//! A synthetic camera on the CPU: a printed marker on a textured table, seen from a camera
//! that sways around it, with the true pose of every frame — a frame source for scenes and
//! tests when there is no camera and no video (the GPU's synthetic frames are
//! `cgar-render`'s `ar` module; these need no GPU and no readback).

use cgar_math::glam::{DMat3, DVec2, DVec3};
use cgar_math::tracking::{MarkerDictionary, Pinhole, Pose};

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
        }
    }
}

/// The synthetic camera (a [`FrameSource`] that never ends).
#[derive(Debug, Clone)]
pub struct SyntheticCamera {
    params: SyntheticParams,
    /// The marker with its quiet zone, one byte per cell.
    cells: Vec<u8>,
    cells_per_side: u32,
    buffer: Vec<u8>,
    next: u64,
    truth: Pose,
}

impl SyntheticCamera {
    /// A camera with these settings.
    pub fn new(params: SyntheticParams) -> Result<Self> {
        let dict = MarkerDictionary::by_name(params.dictionary)?;
        let cells_per_side = dict.bits() + 4;
        let img = dict.render(params.marker_id, 1)?;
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
            cells: img.data,
            cells_per_side,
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
        let cells = self.cells_per_side as f64;
        // the black square is N + 2 = cells − 2 wide (a quiet-zone cell on each side)
        let cell = p.marker_side / (cells - 2.0);
        let half = 0.5 * cell * cells;
        for y in 0..h {
            for x in 0..w {
                let mut sum = 0.0;
                for (dx, dy) in [(-0.25, -0.25), (0.25, -0.25), (-0.25, 0.25), (0.25, 0.25)] {
                    let q = inv * DVec3::new(x as f64 + dx, y as f64 + dy, 1.0);
                    let m = DVec2::new(q.x / q.z, q.y / q.z);
                    // marker coordinates: (−half, half) is the top-left of the quiet zone
                    let (u, v) = ((m.x + half) / cell, (half - m.y) / cell);
                    sum += if q.z > 0.0 && u >= 0.0 && v >= 0.0 && u < cells && v < cells {
                        let c = self.cells[v as usize * self.cells_per_side as usize + u as usize];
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
