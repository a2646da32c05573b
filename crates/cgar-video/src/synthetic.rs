//! A synthetic camera on the CPU: a printed marker on a textured table, seen from a camera
//! that sways around it, with the true pose of every frame — a frame source for scenes and
//! tests when there is no camera and no video (the GPU's synthetic frames are
//! `cgar-render`'s `ar` module; these need no GPU and no readback).

use cgar_math::glam::{DMat3, DVec3};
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

    /// The marker-plane homography's inverse for `pose`: image pixel (x, y, 1) → plane point
    /// (homogeneous), inverting K [r1 r2 t].
    fn plane_from_pixel(&self, pose: &Pose) -> DMat3 {
        let hm = self.params.intrinsics.matrix()
            * DMat3::from_cols(pose.rotation.x_axis, pose.rotation.y_axis, pose.translation);
        hm.inverse()
    }

    /// The printed plane's grey at homogeneous plane point `q` (210 on a white cell, 20 on a
    /// black one), or `None` off it (the table, or behind the camera).
    fn printed_at(&self, q: DVec3) -> Option<f64> {
        let (cells_w, cells_h) = (self.cells_w as f64, self.cells_h as f64);
        let (m_x, m_y) = (q.x / q.z, q.y / q.z);
        // plane coordinates: (−half_w, half_h) is the top-left of the quiet zone
        let u = (m_x + 0.5 * self.cell * cells_w) / self.cell;
        let v = (0.5 * self.cell * cells_h - m_y) / self.cell;
        let on = q.z > 0.0 && u >= 0.0 && v >= 0.0 && u < cells_w && v < cells_h;
        on.then(|| {
            let c = self.cells[v as usize * self.cells_w as usize + u as usize];
            if c > 127 { 210.0 } else { 20.0 }
        })
    }

    /// The table's grey at homogeneous plane point `q`: soft wood-like stripes in the plane,
    /// 90 ± 40 with a period of 2π/37 m ≈ 17 cm across. In f32: glibc's f64 sine took twice
    /// as long, and the grey moves by under 10⁻⁴ levels.
    fn table_at(q: DVec3) -> f64 {
        let (m_x, m_y) = ((q.x / q.z) as f32, (q.y / q.z) as f32);
        let s = (m_x * 37.0 + (m_y * 5.0).sin()).sin() * 0.5 + 0.5;
        f64::from(90.0 + 40.0 * s)
    }

    /// The image box (x0, y0, x1, y1), pixels, that holds every pixel of which a sample can
    /// fall on the printed plane, or `None` when the plane reaches behind the camera (then
    /// every pixel is tested).
    fn printed_box(&self, pose: &Pose) -> Option<(f64, f64, f64, f64)> {
        let (half_w, half_h) = (
            0.5 * self.cell * self.cells_w as f64,
            0.5 * self.cell * self.cells_h as f64,
        );
        let mut b = (
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        );
        for (x, y) in [(-1.0, -1.0), (1.0, -1.0), (-1.0, 1.0), (1.0, 1.0)] {
            let p = pose.transform_point(DVec3::new(x * half_w, y * half_h, 0.0));
            let px = self.params.intrinsics.project(p).ok()?;
            b = (b.0.min(px.x), b.1.min(px.y), b.2.max(px.x), b.3.max(px.y));
        }
        // a sample lies ¼ px from its pixel's centre; one pixel of margin besides
        Some((b.0 - 1.0, b.1 - 1.0, b.2 + 1.0, b.3 + 1.0))
    }

    /// Each pixel is the mean of four samples at (±¼, ±¼) px (2×2 supersampling, for the
    /// marker's edges), except a pixel whose four samples all miss the printed plane: the
    /// stripes change by under 10⁻³ grey levels across a pixel at the sway's distances, so
    /// one sample at its centre gives the same byte almost everywhere (the tests bound it)
    /// at a quarter of the sines (most of this camera's cost). Pixels outside the printed
    /// plane's image box are not tested against it at all. Rows are independent: with the
    /// `parallel` feature they are split across rayon's threads (the same bytes either way).
    fn render(&mut self, pose: &Pose) {
        let w = self.params.width as usize;
        let inv = self.plane_from_pixel(pose);
        let printed_box = self.printed_box(pose);
        let mut buffer = std::mem::take(&mut self.buffer);
        let this = &*self;
        let row = |(y, out): (usize, &mut [u8])| this.render_row(y, out, &inv, printed_box);
        #[cfg(feature = "parallel")]
        {
            use rayon::prelude::*;
            buffer.par_chunks_mut(w).enumerate().for_each(row);
        }
        #[cfg(not(feature = "parallel"))]
        buffer.chunks_mut(w).enumerate().for_each(row);
        self.buffer = buffer;
    }

    /// Row `y` of the frame into `out` (see [`Self::render`]).
    fn render_row(
        &self,
        y: usize,
        out: &mut [u8],
        inv: &DMat3,
        printed_box: Option<(f64, f64, f64, f64)>,
    ) {
        let (step_x, step_y) = (0.25 * inv.x_axis, 0.25 * inv.y_axis);
        let yf = y as f64;
        for (x, byte) in out.iter_mut().enumerate() {
            let xf = x as f64;
            let centre = *inv * DVec3::new(xf, yf, 1.0);
            let near_print = printed_box
                .is_none_or(|(x0, y0, x1, y1)| xf >= x0 && xf <= x1 && yf >= y0 && yf <= y1);
            let samples = [
                centre - step_x - step_y,
                centre + step_x - step_y,
                centre - step_x + step_y,
                centre + step_x + step_y,
            ];
            let printed = if near_print {
                samples.map(|q| self.printed_at(q))
            } else {
                [None; 4]
            };
            let grey = if printed.iter().all(Option::is_none) {
                Self::table_at(centre)
            } else {
                let sum: f64 = printed
                    .iter()
                    .zip(samples)
                    .map(|(p, q)| p.unwrap_or_else(|| Self::table_at(q)))
                    .sum();
                sum / 4.0
            };
            // grey ≥ 20: adding ½ and truncating rounds it (libm's round is a call)
            *byte = (grey + 0.5) as u8;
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
    use cgar_math::glam::DVec2;
    use cgar_math::tracking::{DetectorParams, GrayImage, detect_markers, solve_square_marker};

    /// The rows rendered one after the other on this thread give the frame's bytes (however
    /// `render` split them across threads), for the marker and for a board.
    #[test]
    fn rows_one_by_one_give_the_frame() {
        for board in [None, Some(MarkerBoardParams::default())] {
            let mut cam = SyntheticCamera::new(SyntheticParams {
                board,
                ..SyntheticParams::default()
            })
            .unwrap();
            for index in [0, 17, 95] {
                let pose = SyntheticCamera::pose_at(&cam.params, index);
                cam.render(&pose);
                let (w, h) = (cam.params.width as usize, cam.params.height as usize);
                let inv = cam.plane_from_pixel(&pose);
                let printed_box = cam.printed_box(&pose);
                let mut rows = vec![0u8; w * h];
                for (y, out) in rows.chunks_mut(w).enumerate() {
                    cam.render_row(y, out, &inv, printed_box);
                }
                assert!(rows == cam.buffer, "frame {index}");
                // the frame is not blank: the print and the table are both in it
                assert!(rows.contains(&20) && rows.iter().any(|&g| g > 50 && g < 130));
            }
        }
    }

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

    /// The picture by brute force: every pixel the mean of its four samples, each sample
    /// mapped through K [r1 r2 t]⁻¹ on its own and looked up in the marker's own rendering.
    fn brute_force(cam: &SyntheticCamera, pose: &Pose) -> Vec<u8> {
        let p = &cam.params;
        let hm = p.intrinsics.matrix()
            * DMat3::from_cols(pose.rotation.x_axis, pose.rotation.y_axis, pose.translation);
        let inv = hm.inverse();
        let (n_w, n_h) = (cam.cells_w as f64, cam.cells_h as f64);
        let mut out = Vec::new();
        for y in 0..p.height {
            for x in 0..p.width {
                let mut sum = 0.0;
                for (dx, dy) in [(-0.25, -0.25), (0.25, -0.25), (-0.25, 0.25), (0.25, 0.25)] {
                    let q = inv * DVec3::new(x as f64 + dx, y as f64 + dy, 1.0);
                    let m = DVec2::new(q.x / q.z, q.y / q.z);
                    let u = m.x / cam.cell + 0.5 * n_w;
                    let v = 0.5 * n_h - m.y / cam.cell;
                    sum += if q.z > 0.0 && (0.0..n_w).contains(&u) && (0.0..n_h).contains(&v) {
                        let c = cam.cells[v as usize * cam.cells_w as usize + u as usize];
                        if c > 127 { 210.0 } else { 20.0 }
                    } else {
                        90.0 + 20.0 * ((m.x * 37.0 + (m.y * 5.0).sin()).sin() + 1.0)
                    };
                }
                out.push((sum / 4.0).round() as u8);
            }
        }
        out
    }

    /// The frames against the brute-force picture: no byte off by more than one level, and
    /// under 0.1 % of them off at all (28–71 of 307 200 here: the table's one centre sample
    /// against four).
    #[test]
    fn synthetic_frames_match_the_brute_force_picture() {
        for board in [None, Some(MarkerBoardParams::default())] {
            let params = SyntheticParams {
                board,
                ..SyntheticParams::default()
            };
            let mut cam = SyntheticCamera::new(params).unwrap();
            for index in 0..90 {
                let f = cam.next_frame().unwrap().unwrap();
                if index % 30 != 0 {
                    continue;
                }
                let got = f.data.to_vec();
                let want = brute_force(&cam, &cam.truth());
                let worst = got.iter().zip(&want).map(|(a, b)| a.abs_diff(*b)).max();
                let off = got.iter().zip(&want).filter(|(a, b)| a != b).count();
                assert_eq!(worst, Some(if off == 0 { 0 } else { 1 }), "frame {index}");
                assert!(off * 1000 < got.len(), "frame {index}: {off} bytes differ");
                // the picture holds the marker's black, its white and the table
                for level in [20, 210] {
                    assert!(got.contains(&level), "frame {index}: no {level}");
                }
                assert!(got.iter().any(|&g| (90..=130).contains(&g) && g != 110));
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
