//! Scene 3.3 (live): AR on camera frames (Skript 3.2.2's *vuforia* camera module: the view
//! matrix comes from tracking; Skript 3.3). Frames come from a [`FrameSource`] — in the
//! browser the page's camera (the synthetic camera when there is none or it is refused), on
//! the desktop the synthetic camera or a `.y4m` video with `--video FILE` — and are shown as
//! they are; every
//! marker found is outlined with its id, its pose is solved (IPPE + Levenberg–Marquardt) and
//! a cube with the marker's axes is drawn over the frame with **V = the tracked pose**.
//! Nothing is read back: the frame is uploaded as the 3D view's backdrop and the virtual
//! layer drawn over it on eframe's device, in one pass.

use crate::error::AppError;
use cgar_math::glam::{DMat4, DVec2, DVec3, Mat4, Vec3, Vec4};
use cgar_math::tracking::{
    Detection, DetectorParams, GPU_FROM_VISION, GrayImage, LECTURE_FROM_VISION, MarkerBoardParams,
    MarkerDictionary, OneEuroParams, Pinhole, Pose, PoseFilter, detect_markers,
    solve_square_marker,
};
use cgar_render::mesh::Mesh;
use cgar_render::overlay::{LineVertex, axes_lines};
use cgar_render::renderer::{
    Backdrop, BackdropPixels, DirectionalLight, DrawItem, GpuMesh, Lights, Material, Overlay,
};
/// The camera this build can open: the page's in the browser, nokhwa's with `camera`.
#[cfg(target_arch = "wasm32")]
type Camera = cgar_video::BrowserCamera;
#[cfg(all(feature = "camera", not(target_arch = "wasm32")))]
type Camera = cgar_video::DesktopCamera;
#[cfg(not(target_arch = "wasm32"))]
use cgar_video::Y4mReader;
use cgar_video::{FrameSource, SyntheticCamera, SyntheticParams, TrackedMarker};

use super::SceneInfo;
#[cfg(not(target_arch = "wasm32"))]
use super::VideoInput;
use super::skinning::{Cesium, SKIN_MATERIAL, SkinOn, load_cesium, pose_cesium};
use super::{LECTURE, Lazy, Preset, error_label, matrix_ui};
use crate::gfx::Gfx;
use crate::view3d::{Frame3d, View3d, ViewCamera};

/// What a build without the desktop camera says to `--camera`.
#[cfg(all(not(target_arch = "wasm32"), not(feature = "camera")))]
pub const NO_CAMERA_FEATURE: &str = "this cgar-app was built without the desktop camera: \
     build it with `cargo run --release -p cgar-app --features camera`";

/// The camera's state where the page shows it (`data-cgar-camera`); the desktop shows it in
/// the panel only.
#[cfg(any(target_arch = "wasm32", feature = "camera"))]
fn camera_status(message: &str) {
    #[cfg(target_arch = "wasm32")]
    crate::page::camera_message(message);
    #[cfg(not(target_arch = "wasm32"))]
    let _ = message;
}

/// Hands a PNG to the user: a download in the browser, a file in the working folder on the
/// desktop; what happened.
fn save_or_download(name: &str, png: &[u8]) -> String {
    #[cfg(target_arch = "wasm32")]
    {
        crate::page::download(name, png, "image/png");
        format!("downloaded {name}")
    }
    #[cfg(not(target_arch = "wasm32"))]
    match std::fs::write(name, png) {
        Ok(()) => format!("wrote {name} in the working folder"),
        Err(e) => format!("cannot write {name}: {e}"),
    }
}

/// A pose older than this is not drawn (seconds of stream time).
pub const STALE_AFTER_S: f64 = 0.2;

/// What stands on each marker.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum VirtualObject {
    /// A cube of the marker's side on it (the lecture's first AR object).
    Cube,
    /// CesiumMan walking (glTF, linear blend skinning; Skript 6.2), twice the marker's side
    /// tall.
    CesiumMan,
}

/// How the intrinsics are given.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum IntrinsicsInput {
    /// From the horizontal field of view: f = w / (2 tan(fovx/2)) (Skript 3.2.4), square
    /// pixels, the principal point in the middle ((w − 1)/2, (h − 1)/2).
    FieldOfView {
        /// Horizontal field of view, degrees.
        fovx_deg: f64,
    },
    /// fx, fy, cx, cy typed in (pixels, centres at integers).
    Typed(Pinhole),
}

/// Settings of the live AR scene.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LiveArSettings {
    /// The marker dictionary (one of [`MarkerDictionary::NAMES`]).
    #[serde(deserialize_with = "cgar_math::tracking::dictionary_name")]
    pub dictionary: cgar_math::tracking::DictionaryName,
    /// Side of the printed black square, metres. Default 0.05.
    pub marker_side: f64,
    /// The camera's intrinsics. Default: fovx = 2·atan(320/800) (f = 800 px at 640 wide).
    pub intrinsics: IntrinsicsInput,
    /// Smooth poses with the 1€ filter. Default off.
    pub smoothing: bool,
    /// The filter's parameters.
    pub filter: OneEuroParams,
    /// The detector's parameters.
    pub detector: DetectorParams,
    /// What stands on the markers. Default the cube.
    pub object: VirtualObject,
    /// Hold the current frame.
    pub paused: bool,
    /// Write every camera frame's tracking as a `cgar-track {json}` console line (the page's
    /// `&log=track`; the line is the `track` example's). Default off.
    pub log_track: bool,
}

impl Default for LiveArSettings {
    fn default() -> Self {
        Self {
            dictionary: "aruco-4x4-50",
            marker_side: 0.05,
            intrinsics: IntrinsicsInput::FieldOfView {
                fovx_deg: 2.0 * (320.0f64 / 800.0).atan().to_degrees(),
            },
            smoothing: false,
            filter: OneEuroParams::default(),
            detector: DetectorParams::default(),
            object: VirtualObject::Cube,
            paused: false,
            log_track: false,
        }
    }
}

impl LiveArSettings {
    /// The intrinsics for frames of `width × height`.
    pub fn pinhole(&self, width: u32, height: u32) -> Result<Pinhole, AppError> {
        match self.intrinsics {
            IntrinsicsInput::FieldOfView { fovx_deg } => {
                let f = width as f64 / (2.0 * (0.5 * fovx_deg.to_radians()).tan());
                Pinhole::new(
                    f,
                    f,
                    0.5 * (width as f64 - 1.0),
                    0.5 * (height as f64 - 1.0),
                )
            }
            IntrinsicsInput::Typed(k) => Pinhole::new(k.fx, k.fy, k.cx, k.cy),
        }
        .map_err(AppError::from)
    }
}

/// Where frames come from.
pub enum Source {
    /// The CPU synthetic camera (a marker on a table, a swaying camera).
    Synthetic(Box<SyntheticCamera>),
    /// A camera: the page's (browser), or a desktop one (`--camera INDEX`, feature `camera`).
    #[cfg(any(target_arch = "wasm32", feature = "camera"))]
    Camera(Box<Camera>),
    /// A `.y4m` file, looped (desktop).
    #[cfg(not(target_arch = "wasm32"))]
    Video {
        /// Its path.
        path: String,
        /// The reader.
        reader: Box<Y4mReader<std::io::BufReader<std::fs::File>>>,
        /// Frames per second from its header (30 when it gives none).
        fps: f64,
    },
}

/// One tracked marker.
pub struct Track {
    /// Its id.
    pub id: usize,
    /// Its corners in this frame (OpenCV's order).
    pub corners: [DVec2; 4],
    /// The pose drawn (filtered when smoothing is on): camera_from_marker, vision frame.
    pub pose: Pose,
    /// Reprojection RMS of the solved pose, pixels.
    pub rms_px: f64,
    /// Stream time it was last seen, seconds.
    pub last_seen: f64,
    filter: PoseFilter,
}

/// The live AR scene.
pub struct LiveArScene {
    /// Settings.
    pub settings: LiveArSettings,
    /// The frame source.
    pub source: Result<Source, AppError>,
    /// The latest frame's luma.
    pub gray: GrayImage,
    /// The markers tracked, the primary (lowest id) first.
    pub tracks: Vec<Track>,
    /// Stream time of the latest frame, seconds.
    pub time: f64,
    /// Frames processed.
    pub frames: u64,
    /// Detection time of the latest frame, ms.
    pub detect_ms: f64,
    /// Pose time of the latest frame (all markers), ms.
    pub pose_ms: f64,
    /// Frames per second of the app's updates (smoothed).
    pub fps: f64,
    /// Why the last frame could not be processed.
    pub error: Option<AppError>,
    /// Why the camera is not used (none, refused), shown over the view.
    pub camera_note: Option<String>,
    /// The id the "Print a marker" button prints.
    pub print_id: usize,
    /// What the last print did.
    pub print_message: Option<String>,
    /// Calibration mode: views of the board are collected (see [`calibration`]).
    pub calibrating: bool,
    /// The calibration's views and result.
    pub calibration: CalibrationSession,
    /// What the calibration controls last said.
    pub calibration_message: Option<AppError>,
    /// The latest frame's detections.
    pub detections: Vec<Detection>,
    #[cfg(target_arch = "wasm32")]
    camera_asked: bool,
    #[cfg(any(target_arch = "wasm32", feature = "camera"))]
    clock: web_time::Instant,
    #[cfg(target_arch = "wasm32")]
    camera_ms: Vec<f64>,
    last_update: Option<web_time::Instant>,
    /// Where the frame was last shown (points): frame pixel (u, v) is at
    /// `min + (u + ½, v + ½) · width / frame width`.
    pub frame_rect: Option<egui::Rect>,
    /// The egui texture is older than the frame.
    frame_dirty: bool,
    /// The backdrop is older than the frame.
    backdrop_dirty: bool,
    /// The frame on the GPU, the 3D view's backdrop.
    backdrop: Option<Backdrop>,
    /// The frame as an egui texture, where there is no GPU.
    texture: Option<egui::TextureHandle>,
    cube: Lazy<GpuMesh>,
    cesium: Lazy<Cesium>,
    /// CesiumMan's clip time, s.
    cesium_time: f32,
    /// CesiumMan's skinned space (glTF's, Y-up) to one of marker space: feet on the plane,
    /// centred, one unit tall along the marker's z (from the bounds of the clip's first frame).
    cesium_fit: Option<Mat4>,
    view: View3d,
}

impl Default for LiveArScene {
    fn default() -> Self {
        Self {
            settings: LiveArSettings::default(),
            source: synthetic(),
            gray: GrayImage {
                width: 0,
                height: 0,
                data: Vec::new(),
            },
            tracks: Vec::new(),
            time: 0.0,
            frames: 0,
            detect_ms: 0.0,
            pose_ms: 0.0,
            fps: 0.0,
            error: None,
            camera_note: None,
            print_id: 7,
            print_message: None,
            calibrating: false,
            calibration: CalibrationSession::default(),
            calibration_message: None,
            detections: Vec::new(),
            #[cfg(target_arch = "wasm32")]
            camera_asked: false,
            #[cfg(any(target_arch = "wasm32", feature = "camera"))]
            clock: web_time::Instant::now(),
            #[cfg(target_arch = "wasm32")]
            camera_ms: Vec::new(),
            last_update: None,
            frame_rect: None,
            frame_dirty: false,
            backdrop_dirty: false,
            backdrop: None,
            texture: None,
            cube: Lazy::default(),
            cesium: Lazy::default(),
            cesium_time: 0.0,
            cesium_fit: None,
            view: View3d::default(),
        }
    }
}

fn synthetic() -> Result<Source, AppError> {
    SyntheticCamera::new(SyntheticParams::default())
        .map(|c| Source::Synthetic(Box::new(c)))
        .map_err(AppError::from)
}

impl LiveArScene {
    /// Plays `input`: a `.y4m` file (looped), or a desktop camera (feature `camera`). A file
    /// or camera that cannot be opened is an error, and the scene keeps what it had.
    #[cfg(not(target_arch = "wasm32"))]
    pub fn open_video(&mut self, input: &VideoInput) -> Result<(), AppError> {
        let path = match input {
            VideoInput::File(path) => path,
            #[cfg(feature = "camera")]
            VideoInput::Camera(index) => {
                let cam = Camera::open(*index).map_err(|e| {
                    // the view says so too, and the synthetic camera goes on
                    self.camera_note = Some(format!("{e} — showing the synthetic camera instead"));
                    AppError::from(e)
                })?;
                self.source = Ok(Source::Camera(Box::new(cam)));
                self.camera_note = None;
                self.tracks.clear();
                return Ok(());
            }
            #[cfg(not(feature = "camera"))]
            VideoInput::Camera(_) => return Err(AppError::setting(NO_CAMERA_FEATURE)),
        };
        let reader = Y4mReader::open(path).map_err(|e| AppError::within(path.as_str(), e))?;
        let (n, d) = reader.header().frame_rate;
        let fps = if n > 0 && d > 0 {
            n as f64 / d as f64
        } else {
            30.0
        };
        self.source = Ok(Source::Video {
            path: path.to_string(),
            reader: Box::new(reader),
            fps,
        });
        self.tracks.clear();
        Ok(())
    }

    /// Reads the next frame, detects, solves and filters. `Ok(false)` when the source has no
    /// frame to give (a video at its end is reopened).
    pub fn step(&mut self) -> Result<bool, AppError> {
        let source = self.source.as_mut().map_err(|e| e.clone())?;
        let frame_dt;
        #[cfg_attr(
            not(any(target_arch = "wasm32", feature = "camera")),
            allow(unused_mut)
        )]
        let mut camera_frame: Option<u64> = None;
        match source {
            #[cfg(any(target_arch = "wasm32", feature = "camera"))]
            Source::Camera(cam) => match cam.next_frame() {
                Ok(None) => return Ok(false),
                Ok(Some(f)) => {
                    // a camera's stream time is the wall clock
                    let now = self.clock.elapsed().as_secs_f64();
                    frame_dt = (now - self.time).max(1e-3);
                    self.time = now - frame_dt;
                    camera_frame = Some(f.index);
                    if f.index == 0 {
                        camera_status(&format!("playing {}×{}", f.width, f.height));
                    }
                    f.to_gray(&mut self.gray)?;
                }
                Err(e) => {
                    // no camera or refused: say so, and go on with the synthetic one
                    let note = format!("{e} — showing the synthetic camera instead");
                    camera_status(&note);
                    self.camera_note = Some(note);
                    self.source = synthetic();
                    self.tracks.clear();
                    return Ok(false);
                }
            },
            Source::Synthetic(cam) => {
                frame_dt = 1.0 / cam.params().fps;
                let f = cam.next_frame()?;
                let Some(f) = f else { return Ok(false) };
                f.to_gray(&mut self.gray)?;
            }
            #[cfg(not(target_arch = "wasm32"))]
            Source::Video { path, reader, fps } => {
                frame_dt = 1.0 / *fps;
                let got = reader.next_frame()?;
                match got {
                    Some(f) => f.to_gray(&mut self.gray)?,
                    None => {
                        let again = Y4mReader::open(path.as_str())?;
                        **reader = again;
                        return Ok(false);
                    }
                }
            }
        }
        self.frame_dirty = true;
        self.backdrop_dirty = true;
        self.frames += 1;
        self.time += frame_dt;
        let dict = MarkerDictionary::by_name(self.settings.dictionary)?;
        let k = self.settings.pinhole(self.gray.width, self.gray.height)?;
        let started = web_time::Instant::now();
        let found = detect_markers(&self.gray, dict, &self.settings.detector)?;
        self.detect_ms = started.elapsed().as_secs_f64() * 1e3;
        let started = web_time::Instant::now();
        let mut solved = Vec::with_capacity(found.len());
        for d in &found {
            let Ok(poses) = solve_square_marker(&k, self.settings.marker_side, &d.corners) else {
                continue;
            };
            let raw = poses.best.pose;
            solved.push(TrackedMarker {
                id: d.id,
                corners: d.corners,
                pose: raw,
                rms_px: poses.best.reprojection_rms,
            });
            let i = match self.tracks.iter().position(|t| t.id == d.id) {
                Some(i) => i,
                None => {
                    self.tracks.push(Track {
                        id: d.id,
                        corners: d.corners,
                        pose: raw,
                        rms_px: poses.best.reprojection_rms,
                        last_seen: self.time,
                        filter: PoseFilter::new(self.settings.filter)?,
                    });
                    self.tracks.len() - 1
                }
            };
            let t = &mut self.tracks[i];
            let dt = (self.time - t.last_seen).max(frame_dt);
            if self.time - t.last_seen > STALE_AFTER_S {
                t.filter.reset();
            }
            t.pose = if self.settings.smoothing {
                t.filter.filter(&raw, dt)?
            } else {
                raw
            };
            t.corners = d.corners;
            t.rms_px = poses.best.reprojection_rms;
            t.last_seen = self.time;
        }
        self.pose_ms = started.elapsed().as_secs_f64() * 1e3;
        self.detections = found;
        if self.calibrating {
            let board = self.calibration.board(self.settings.dictionary)?;
            let size = (self.gray.width, self.gray.height);
            if self
                .calibration
                .offer(&board, &self.detections, size, self.time)
            {
                self.calibration_message = None;
            }
        }
        let now = self.time;
        self.tracks.retain(|t| now - t.last_seen <= STALE_AFTER_S);
        self.tracks.sort_by_key(|t| t.id);
        #[cfg(target_arch = "wasm32")]
        if camera_frame.is_some() {
            // detection + pose per camera frame, the median so far, for the page's tests
            self.camera_ms.push(self.detect_ms + self.pose_ms);
            if self.camera_ms.len() > 1000 {
                self.camera_ms.remove(0);
            }
            let mut sorted = self.camera_ms.clone();
            sorted.sort_by(f64::total_cmp);
            crate::page::track_timing(sorted[sorted.len() / 2], sorted.len());
        }
        #[cfg(target_arch = "wasm32")]
        if let Some(index) = camera_frame
            && self.settings.log_track
        {
            crate::page::console_log(&format!(
                "cgar-track {}",
                cgar_video::track_line(index, &solved)
            ));
        }
        #[cfg(not(target_arch = "wasm32"))]
        let _ = (camera_frame, solved);
        Ok(true)
    }

    /// CesiumMan's skinned vertices of the current frame in marker coordinates (metres), as
    /// drawn on each marker; empty before he is first posed (for the tests' oracle).
    #[cfg(test)]
    pub fn man_in_marker(&self) -> Vec<DVec3> {
        let (Some((skins, parts)), Some(fit)) = (self.cesium.get(), self.cesium_fit) else {
            return Vec::new();
        };
        let m = Mat4::from_scale(Vec3::splat(2.0 * self.settings.marker_side as f32)) * fit;
        // the vertex shader skins him; the CPU's skin_lbs of the same clip time is the oracle
        (0..parts.len())
            .filter_map(|i| skins.skin(i, Some(0), self.cesium_time).ok())
            .flat_map(|(positions, _)| positions)
            .map(|p| m.transform_point3(p).as_dvec3())
            .collect()
    }

    /// CesiumMan loaded on first use, his clip advanced by `dt` and skinned.
    fn pose_man(&mut self, gfx: &Gfx, dt: f32) -> Result<(), AppError> {
        let (skins, meshes) = self.cesium.get_or_init(|| load_cesium(gfx))?;
        let duration = skins
            .animations
            .first()
            .map_or(1.0, |a| a.duration.max(1e-3));
        if self.cesium_fit.is_none() {
            // his size from the CPU's skinning of the clip's first frame
            pose_cesium(skins, meshes, gfx, 0.0, SkinOn::Cpu)?;
            let (mut lo, mut hi) = (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY));
            for part in meshes.iter() {
                for p in &part.cpu.positions {
                    lo = lo.min(*p);
                    hi = hi.max(*p);
                }
            }
            let height = hi.y - lo.y;
            if !(height.is_finite() && height > 0.0) {
                return Err(AppError::setting("CesiumMan has no height"));
            }
            // glTF is Y-up, the marker's normal is its z: turned +90° about x (y → z), feet
            // on the marker plane, centred on the marker
            self.cesium_fit = Some(
                Mat4::from_rotation_x(std::f32::consts::FRAC_PI_2)
                    * Mat4::from_scale(Vec3::splat(1.0 / height))
                    * Mat4::from_translation(Vec3::new(
                        -0.5 * (lo.x + hi.x),
                        -lo.y,
                        -0.5 * (lo.z + hi.z),
                    )),
            );
        }
        self.cesium_time = (self.cesium_time + dt) % duration;
        pose_cesium(skins, meshes, gfx, self.cesium_time, SkinOn::Gpu).map(|_| ())
    }

    /// The calibration controls: the mode, the board, the views, the result and its use.
    fn calibration_panel(&mut self, ui: &mut egui::Ui) {
        ui.checkbox(&mut self.calibrating, "calibration mode (Skript 3.3's K)")
            .on_hover_text("estimate the camera matrix K from views of a marker board");
        if !self.calibrating {
            return;
        }
        let c = &mut self.calibration;
        let b = &mut c.settings.board;
        ui.horizontal(|ui| {
            ui.label("board");
            ui.add(
                egui::DragValue::new(&mut b.columns)
                    .range(1..=10)
                    .suffix(" ×"),
            )
            .on_hover_text(crate::scenes::range_tip(
                "markers per row of the board",
                1..=10,
            ));
            ui.add(egui::DragValue::new(&mut b.rows).range(1..=10))
                .on_hover_text(crate::scenes::range_tip(
                    "rows of markers on the board",
                    1..=10,
                ));
            ui.add(
                egui::DragValue::new(&mut b.marker_side)
                    .range(0.005..=0.2)
                    .speed(0.001)
                    .suffix(" m"),
            )
            .on_hover_text(crate::scenes::range_tip(
                "side of one printed marker of the board, metres",
                0.005..=0.2,
            ));
        });
        let board = c.board(self.settings.dictionary);
        ui.horizontal(|ui| {
            ui.checkbox(&mut c.settings.auto_collect, "collect every ½ s")
                .on_hover_text("keep a view automatically twice a second");
            let in_sight = board.as_ref().map_or(0, |b| b.markers_in(&self.detections));
            if ui
                .add_enabled(
                    in_sight >= c.settings.min_markers,
                    egui::Button::new("Add this view"),
                )
                .on_hover_text("keep the board corners of the current frame for calibration")
                .clicked()
                && let Ok(b) = &board
            {
                let size = (self.gray.width, self.gray.height);
                self.calibration_message = c.add(b, &self.detections, size, self.time).err();
            }
        });
        ui.label(format!(
            "views = {} (calibration needs {MIN_VIEWS}); board markers in sight = {}",
            c.views.len(),
            board.as_ref().map_or(0, |b| b.markers_in(&self.detections))
        ));
        let (mut run, mut clear, mut print) = (false, false, false);
        ui.horizontal(|ui| {
            run = ui
                .add_enabled(c.views.len() >= MIN_VIEWS, egui::Button::new("Calibrate"))
                .on_hover_text("estimate K (fx, fy, cx, cy) and distortion from the kept views")
                .clicked();
            clear = ui
                .button("Clear views")
                .on_hover_text("forget the kept views")
                .clicked();
            print = ui
                .button("Print the board")
                .on_hover_text("save the calibration board as a PNG to print")
                .clicked();
        });
        if run {
            self.calibration_message = c.run().err();
        }
        if clear {
            c.clear();
        }
        if print {
            self.print_message = Some(match &board {
                Ok(b) => self.print_board(b),
                Err(e) => e.to_string(),
            });
        }
        let c = &self.calibration;
        if let Some(Ok(cal)) = &c.result {
            let k = cal.intrinsics;
            ui.label(format!(
                "fx = {:.2}, fy = {:.2}, cx = {:.2}, cy = {:.2}",
                k.fx, k.fy, k.cx, k.cy
            ));
            ui.label(format!(
                "k1 = {:.4}, k2 = {:.4}; reprojection RMS = {:.3} px over {} views",
                cal.distortion[0],
                cal.distortion[1],
                cal.rms_px,
                cal.poses.len()
            ));
            if ui
                .button("Use these intrinsics")
                .on_hover_text("track with this K (the distortion is not undone)")
                .clicked()
            {
                self.settings.intrinsics = IntrinsicsInput::Typed(k);
            }
        }
        if let Some(Err(e)) = &c.result {
            error_label(ui, e);
        }
        if let Some(e) = &self.calibration_message {
            error_label(ui, e);
        }
    }

    /// The board as a 300 dpi PNG: a download in the browser, a file on the desktop.
    fn print_board(&self, board: &cgar_math::tracking::MarkerBoard) -> String {
        use cgar_render::marker_sheet::{board_sheet, marker_sheet_png};
        let png = board_sheet(board, 300.0).and_then(|sheet| marker_sheet_png(&sheet));
        let p = board.params();
        let name = format!(
            "board-{}-{}x{}-{}mm.png",
            p.dictionary,
            p.columns,
            p.rows,
            (p.marker_side * 1000.0).round()
        );
        match png {
            Ok(png) => save_or_download(&name, &png),
            Err(e) => format!("cannot print the board: {e}"),
        }
    }

    /// The marker sheet the "Print a marker" button makes: [`Self::print_id`] of the
    /// dictionary at the marker side set (millimetres), 300 dpi; the PNG's bytes and a file
    /// name.
    pub fn print_sheet(&self) -> Result<(String, Vec<u8>), AppError> {
        use cgar_render::marker_sheet::{MarkerSheetParams, marker_sheet, marker_sheet_png};
        let dict = MarkerDictionary::by_name(self.settings.dictionary)?;
        let params = MarkerSheetParams {
            id: self.print_id,
            side_mm: (self.settings.marker_side * 1000.0).round(),
            ..MarkerSheetParams::default()
        };
        let sheet = marker_sheet(dict, &params)?;
        let png = marker_sheet_png(&sheet)?;
        let name = format!(
            "marker-{}-{}-{}mm.png",
            self.settings.dictionary, self.print_id, params.side_mm
        );
        Ok((name, png))
    }

    /// Makes the sheet and hands it over: a download in the browser, a file in the working
    /// folder on the desktop.
    fn print(&mut self) {
        self.print_message = Some(match self.print_sheet() {
            Ok((name, png)) => save_or_download(&name, &png),
            Err(e) => format!("cannot print: {e}"),
        });
    }

    /// The tracks seen in the latest frame (older ones are kept for [`STALE_AFTER_S`] but
    /// not outlined).
    pub fn visible(&self) -> impl Iterator<Item = &Track> {
        self.tracks.iter().filter(|t| t.last_seen == self.time)
    }

    /// Frames drawn into the 3D view so far (a frame equal to the last is not drawn again).
    #[cfg(test)]
    pub(crate) fn view_draws(&self) -> u64 {
        self.view.draws
    }

    /// V of the primary marker (camera_from_marker) in the lecture's and the GPU's
    /// conventions: the same matrix with the camera axes flipped (x, y for the lecture's camera
    /// looking along +z with y up; y, z for the GPU's looking down −z).
    pub fn view_matrices(&self) -> Option<(DMat4, DMat4)> {
        let v = self.tracks.first()?.pose.camera_from_object();
        let lecture = DMat4::from_mat3(LECTURE_FROM_VISION) * v;
        let gpu = DMat4::from_mat3(GPU_FROM_VISION) * v;
        Some((lecture, gpu))
    }

    fn draw_frame(&mut self, ui: &mut egui::Ui, gfx: Option<&Gfx>) {
        let (w, h) = (self.gray.width, self.gray.height);
        if w == 0 || h == 0 {
            ui.label("no frame yet");
            return;
        }
        let avail = ui.available_size();
        let scale = (avail.x / w as f32).min(avail.y / h as f32).max(0.05);
        let size = egui::vec2(w as f32 * scale, h as f32 * scale);
        // no virtual layer (no GPU, or intrinsics it cannot draw with): the frame alone,
        // the reason written over it
        let rect = match gfx.map(|gfx| self.draw_layers(ui, gfx, size)) {
            Some(Ok(rect)) => rect,
            Some(Err(e)) => {
                let rect = self.draw_image(ui, size);
                ui.painter_at(rect).text(
                    rect.left_top(),
                    egui::Align2::LEFT_TOP,
                    e,
                    egui::FontId::proportional(14.0),
                    egui::Color32::LIGHT_RED,
                );
                rect
            }
            None => self.draw_image(ui, size),
        };
        self.frame_rect = Some(rect);
        // whole pixels: the drawn frame may be a fraction of a point smaller than asked
        let scale = rect.width() / w as f32;
        // outlines and ids; pixel (u, v) has its centre at (u + ½, v + ½) of the image rect
        let to_screen = |p: DVec2| {
            rect.min + egui::vec2((p.x as f32 + 0.5) * scale, (p.y as f32 + 0.5) * scale)
        };
        let painter = ui.painter_at(rect);
        for t in self.visible() {
            let pts: Vec<egui::Pos2> = t.corners.iter().map(|c| to_screen(*c)).collect();
            painter.add(egui::Shape::closed_line(
                pts.clone(),
                egui::Stroke::new(2.0, egui::Color32::from_rgb(80, 230, 90)),
            ));
            painter.circle_filled(pts[0], 4.0, egui::Color32::from_rgb(240, 60, 60));
            painter.text(
                pts[0] - egui::vec2(0.0, 6.0),
                egui::Align2::LEFT_BOTTOM,
                format!("id {}", t.id),
                egui::FontId::proportional(15.0),
                egui::Color32::YELLOW,
            );
        }
    }

    /// The frame alone, as an egui texture (without a GPU).
    fn draw_image(&mut self, ui: &mut egui::Ui, size: egui::Vec2) -> egui::Rect {
        let (w, h) = (self.gray.width as usize, self.gray.height as usize);
        if self.frame_dirty || self.texture.is_none() {
            let image = egui::ColorImage::from_gray([w, h], &self.gray.data);
            match &mut self.texture {
                Some(t) => t.set(image, egui::TextureOptions::LINEAR),
                None => {
                    self.texture = Some(ui.ctx().load_texture(
                        "live-ar frame",
                        image,
                        egui::TextureOptions::LINEAR,
                    ))
                }
            }
            self.frame_dirty = false;
        }
        let (rect, _) = ui.allocate_exact_size(size, egui::Sense::hover());
        if let Some(t) = &self.texture {
            let uv = egui::Rect::from_min_max(egui::pos2(0.0, 0.0), egui::pos2(1.0, 1.0));
            ui.painter_at(rect)
                .image(t.id(), rect, uv, egui::Color32::WHITE);
        }
        rect
    }

    /// The frame as the backdrop of the 3D view and the virtual layer drawn over it with
    /// V = the primary marker's pose, in one pass: the view is opaque, so it is copied into
    /// egui's pass instead of two full-view images blended there (at 1280×720 on lavapipe
    /// 86–91 ms a frame against 37–39 with the backdrop and the copy, README).
    fn draw_layers(
        &mut self,
        ui: &mut egui::Ui,
        gfx: &Gfx,
        size: egui::Vec2,
    ) -> Result<egui::Rect, AppError> {
        let (w, h) = (self.gray.width, self.gray.height);
        let k = self.settings.pinhole(w, h)?;
        let backdrop = match &mut self.backdrop {
            Some(b) if b.size() == (w, h) => b,
            slot => {
                self.backdrop_dirty = true;
                slot.insert(
                    gfx.renderer
                        .backdrop(&gfx.gpu, BackdropPixels::Grey, w, h)?,
                )
            }
        };
        if self.backdrop_dirty {
            backdrop.write(&gfx.gpu, &self.gray.data)?;
            self.backdrop_dirty = false;
        }
        let cube = self
            .cube
            .get_or_init(|| GpuMesh::upload(&gfx.gpu, &Mesh::cube(0.5)).map_err(AppError::from))?;
        let s = self.settings.marker_side as f32;
        // world = the primary marker's frame; the others placed by V⁻¹ · camera_from_marker
        // (no marker: nothing but the frame, seen from the camera itself)
        let v = self
            .tracks
            .first()
            .map_or(DMat4::IDENTITY, |t| t.pose.camera_from_object());
        let v_inv = v.inverse();
        let mut items = Vec::new();
        let mut lines: Vec<LineVertex> = Vec::new();
        let axes = axes_lines(1.5 * s);
        let man = match (self.settings.object, self.cesium.get(), self.cesium_fit) {
            (VirtualObject::CesiumMan, Some((_, meshes)), Some(fit)) => Some((meshes, fit)),
            _ => None,
        };
        for t in &self.tracks {
            let world_from_marker = (v_inv * t.pose.camera_from_object()).as_mat4();
            match man {
                Some((meshes, fit)) => {
                    for part in meshes.iter() {
                        items.push(DrawItem {
                            mesh: &part.gpu,
                            world_from_object: world_from_marker
                                * Mat4::from_scale(Vec3::splat(2.0 * s))
                                * fit,
                            material: SKIN_MATERIAL,
                            texture: None,
                        });
                    }
                }
                None => items.push(DrawItem {
                    mesh: &*cube,
                    world_from_object: world_from_marker
                        * Mat4::from_translation(Vec3::new(0.0, 0.0, 0.5 * s))
                        * Mat4::from_scale(Vec3::splat(0.999 * s)),
                    material: Material {
                        base_color: Vec4::new(0.95, 0.55, 0.15, 1.0),
                        ..Material::default()
                    },
                    texture: None,
                }),
            }
            lines.extend(axes.iter().map(|a| {
                LineVertex {
                    position: world_from_marker
                        .transform_point3(Vec3::from_array(a.position))
                        .to_array(),
                    color: a.color,
                }
            }));
        }
        let camera = ViewCamera::Tracked {
            camera_from_world: (DMat4::from_mat3(GPU_FROM_VISION) * v).as_mat4(),
            clip_from_camera: k.clip_from_camera_gpu(w, h, 0.01, 50.0)?,
        };
        let light_dir = (v_inv.transform_vector3(DVec3::new(0.3, 0.6, 1.0)))
            .normalize()
            .as_vec3();
        let shown = self.view.show(
            ui,
            gfx,
            size,
            Frame3d {
                camera,
                lights: Lights::directional(DirectionalLight {
                    direction: -light_dir,
                    ambient: 0.45,
                    ..Default::default()
                }),
                background: Vec4::new(0.0, 0.0, 0.0, 1.0),
                items: &items,
                overlay: Overlay {
                    lines: &lines,
                    ..Overlay::default()
                },
                shading: Default::default(),
                backdrop: Some(backdrop),
            },
        );
        Ok(shown.response.rect)
    }
}

impl super::SceneData for LiveArScene {
    super::settings_field!(LiveArSettings);
    const INFO: &'static SceneInfo = &SceneInfo::new("live-ar", "3.3 Live AR")
        .section("Skript 3.3 + 3.2.2 (the view matrix from tracking)")
        .opens(&[super::Opens::Video])
        .gpu();
    const PRESETS: &'static [(Preset, super::PresetFn<Self>)] = &[
        (LECTURE, |s| s.set_up(LiveArSettings::default(), None)),
        (Preset::new("smoothed", "1€ filter on"), |s| {
            let smoothed = LiveArSettings {
                smoothing: true,
                ..LiveArSettings::default()
            };
            s.set_up(smoothed, None)
        }),
        (Preset::new("cesium-man", "CesiumMan on the marker"), |s| {
            let cesium = LiveArSettings {
                object: VirtualObject::CesiumMan,
                ..LiveArSettings::default()
            };
            s.set_up(cesium, None)
        }),
        (Preset::new("calibrate", "Calibrate on a board"), |s| {
            // the synthetic camera films the board, and K starts from a wrong guess (fovx
            // 60°, f = 554 px on 640) for the calibration to correct
            let board = calibration::CalibrationSettings::default().board;
            let calibrate = LiveArSettings {
                marker_side: board.marker_side,
                intrinsics: IntrinsicsInput::FieldOfView { fovx_deg: 60.0 },
                ..LiveArSettings::default()
            };
            s.set_up(calibrate, Some(board))
        }),
    ];
    // the main control: the marker's side.
    #[cfg(test)]
    const MAIN_CONTROL: super::MainControl<Self> =
        super::MainControl::<Self>::slider("marker side m", 0.1, |s| s.settings.marker_side == 0.1);
    #[cfg(test)]
    fn shows(preset: &str) -> Option<Vec<String>> {
        Some(match preset {
            // live AR on the synthetic camera: fovx = 2·atan(320/800) on 640 pixels gives
            // f = 320 / (320/800) = 800, the principal point ((640 − 1)/2, (480 − 1)/2); the
            // camera sees one marker
            "lecture" => vec![
                "K: fx = 800.00, fy = 800.00, cx = 319.50, cy = 239.50".into(),
                "markers = 1".into(),
                "~id 7: reprojection error".into(),
            ],
            // the 1€ filter's own controls appear
            "smoothed" => vec![
                "K: fx = 800.00, fy = 800.00, cx = 319.50, cy = 239.50".into(),
                "~min cutoff Hz".into(),
                "~lag added".into(),
            ],
            // CesiumMan on the marker: twice the 0.05 m side tall
            "cesium-man" => vec![
                "~CesiumMan: 0.100 m tall".into(),
                "markers = 1".into(),
                super::skinning::CESIUM_CREDIT.into(),
            ],
            // calibration mode: K starts from fovx = 60°, f = 320 / tan 30° = 554.26 px, and
            // the board's views are being counted
            "calibrate" => vec![
                "K: fx = 554.26, fy = 554.26, cx = 319.50, cy = 239.50".into(),
                "~views = ".into(),
                "~calibration needs 6".into(),
            ],
            _ => return None,
        })
    }

    fn after_preset(&mut self) {
        self.tracks.clear();
    }
}

impl LiveArScene {
    /// A preset's set-up: `settings`, and calibration on `board` when there is one. The
    /// synthetic camera (not a user's video) films the board, or the single marker without
    /// one, so every preset starts from the same footage whatever came before.
    fn set_up(&mut self, settings: LiveArSettings, board: Option<MarkerBoardParams>) {
        self.settings = settings;
        self.calibrating = board.is_some();
        self.calibration = CalibrationSession::default();
        if matches!(self.source, Ok(Source::Synthetic(_))) {
            self.source = SyntheticCamera::new(SyntheticParams {
                board,
                ..SyntheticParams::default()
            })
            .map(|c| Source::Synthetic(Box::new(c)))
            .map_err(AppError::from);
        }
    }
}

impl super::Scene for LiveArScene {
    fn animated(&self) -> bool {
        !self.settings.paused
    }

    #[cfg(not(target_arch = "wasm32"))]
    fn open_video(&mut self, input: &VideoInput) -> Option<Result<(), AppError>> {
        Some(LiveArScene::open_video(self, input))
    }

    fn configure(&mut self, get: &dyn Fn(&str) -> Option<String>) -> Result<(), AppError> {
        let number = |key: &str| -> Result<Option<f64>, AppError> {
            match get(key) {
                None => Ok(None),
                Some(v) => match v.parse::<f64>() {
                    Ok(x) if x.is_finite() => Ok(Some(x)),
                    _ => Err(AppError::setting(format!("{key}={v:?} is not a number"))),
                },
            }
        };
        let s = &mut self.settings;
        if let Some(name) = get("dictionary") {
            s.dictionary = MarkerDictionary::NAMES
                .iter()
                .copied()
                .find(|n| *n == name)
                .ok_or_else(|| {
                    AppError::setting(format!(
                        "dictionary={name:?} is none of {}",
                        MarkerDictionary::NAMES.join(", ")
                    ))
                })?;
        }
        if let Some(side) = number("side")? {
            if side <= 0.0 {
                return Err(AppError::setting(format!(
                    "side={side} must be a positive number of metres"
                )));
            }
            s.marker_side = side;
        }
        let k = [number("fx")?, number("fy")?, number("cx")?, number("cy")?];
        match k {
            [None, None, None, None] => {}
            [Some(fx), Some(fy), Some(cx), Some(cy)] => {
                let k =
                    Pinhole::new(fx, fy, cx, cy).map_err(|e| AppError::within("fx fy cx cy", e))?;
                s.intrinsics = IntrinsicsInput::Typed(k);
            }
            _ => {
                return Err(AppError::setting(
                    "fx, fy, cx and cy go together: give all four or none",
                ));
            }
        }
        match get("log").as_deref() {
            None => {}
            Some("track") => s.log_track = true,
            Some(v) => {
                return Err(AppError::setting(format!(
                    "log={v:?}: the one log is log=track"
                )));
            }
        }
        Ok(())
    }

    fn update(&mut self, gfx: Option<&Gfx>, _dt: f32) {
        // frames per second of the app itself (wall clock, not the fixed simulation step)
        let now = web_time::Instant::now();
        let mut wall_dt = 0.0;
        if let Some(last) = self.last_update.replace(now) {
            let dt = (now - last).as_secs_f64();
            wall_dt = dt;
            if dt > 0.0 {
                self.fps = if self.fps == 0.0 {
                    1.0 / dt
                } else {
                    0.9 * self.fps + 0.1 / dt
                };
            }
        }
        #[cfg(target_arch = "wasm32")]
        if !self.camera_asked {
            self.camera_asked = true;
            crate::page::camera_message("starting");
            self.source = Ok(Source::Camera(Box::new(Camera::open())));
        }
        #[cfg(target_arch = "wasm32")]
        if crate::page::take_print_request() {
            self.print();
        }
        if self.settings.paused && self.frames > 0 {
            return;
        }
        if let (VirtualObject::CesiumMan, Some(gfx)) = (self.settings.object, gfx)
            && let Err(e) = self.pose_man(gfx, wall_dt.min(0.1) as f32)
        {
            self.error = Some(e);
            return;
        }
        self.error = self.step().err();
    }

    fn panel(&mut self, ui: &mut egui::Ui) {
        let s = &mut self.settings;
        ui.label(match &self.source {
            Ok(Source::Synthetic(_)) if cfg!(target_arch = "wasm32") => {
                "source: synthetic camera".to_string()
            }
            Ok(Source::Synthetic(_)) => {
                "source: synthetic camera (run with --video FILE.y4m for a video)".to_string()
            }
            #[cfg(any(target_arch = "wasm32", feature = "camera"))]
            Ok(Source::Camera(cam)) => match cam.size() {
                Some((w, h)) => format!("source: camera, {w}×{h}"),
                None => "source: camera (starting: allow it in the browser)".to_string(),
            },
            #[cfg(not(target_arch = "wasm32"))]
            Ok(Source::Video { path, .. }) => format!("source: {path}"),
            Err(e) => format!("source: none ({e})"),
        });
        ui.checkbox(&mut s.paused, "pause")
            .on_hover_text("stops the simulation's time; Step then advances one frame");
        egui::ComboBox::from_label("dictionary")
            .selected_text(s.dictionary)
            .show_ui(ui, |ui| {
                for name in MarkerDictionary::NAMES {
                    ui.selectable_value(&mut s.dictionary, name, name);
                }
            })
            .response
            .on_hover_text(
                "the ArUco dictionary the printed markers come from (OpenCV's bit patterns)",
            );
        ui.add(
            egui::Slider::new(&mut s.marker_side, 0.01..=0.3)
                .text("marker side m")
                .max_decimals(3),
        )
        .on_hover_text(crate::scenes::range_tip(
            "printed marker's side length, metres (scales the pose's translation)",
            0.01..=0.3,
        ));
        let mut typed = matches!(s.intrinsics, IntrinsicsInput::Typed(_));
        ui.horizontal(|ui| {
            ui.radio_value(&mut typed, false, "from fovx")
                .on_hover_text("camera intrinsics from the field of view and the image size");
            ui.radio_value(&mut typed, true, "fx fy cx cy")
                .on_hover_text("camera intrinsics typed in, pixels");
        });
        let (w, h) = (self.gray.width.max(1), self.gray.height.max(1));
        match (&mut s.intrinsics, typed) {
            (IntrinsicsInput::FieldOfView { fovx_deg }, false) => {
                ui.add(egui::Slider::new(fovx_deg, 10.0..=120.0).text("fovx °"))
                    .on_hover_text(crate::scenes::range_tip(
                        "camera's horizontal field of view, degrees (gives fx and fy)",
                        10.0..=120.0,
                    ));
            }
            (IntrinsicsInput::Typed(k), true) => {
                ui.horizontal(|ui| {
                    for (v, name) in [
                        (&mut k.fx, "fx"),
                        (&mut k.fy, "fy"),
                        (&mut k.cx, "cx"),
                        (&mut k.cy, "cy"),
                    ] {
                        ui.label(name);
                        ui.add(egui::DragValue::new(v).speed(0.5))
                            .on_hover_text(format!("{name} of the camera matrix K, pixels"));
                    }
                });
            }
            (IntrinsicsInput::FieldOfView { .. }, true) => {
                let k = LiveArSettings::pinhole(s, w, h).unwrap_or(Pinhole {
                    fx: 800.0,
                    fy: 800.0,
                    cx: 319.5,
                    cy: 239.5,
                });
                s.intrinsics = IntrinsicsInput::Typed(k);
            }
            (IntrinsicsInput::Typed(k), false) => {
                let fovx = 2.0 * (w as f64 / (2.0 * k.fx)).atan().to_degrees();
                s.intrinsics = IntrinsicsInput::FieldOfView { fovx_deg: fovx };
            }
        }
        match s.pinhole(w, h) {
            Ok(k) => {
                ui.label(format!(
                    "K: fx = {:.2}, fy = {:.2}, cx = {:.2}, cy = {:.2}",
                    k.fx, k.fy, k.cx, k.cy
                ));
            }
            Err(e) => error_label(ui, e),
        }
        ui.horizontal(|ui| {
            ui.label("on the marker:");
            ui.radio_value(&mut s.object, VirtualObject::Cube, "cube")
                .on_hover_text("draw a cube on the marker");
            ui.radio_value(&mut s.object, VirtualObject::CesiumMan, "CesiumMan")
                .on_hover_text("draw CesiumMan standing on the marker");
        });
        if s.object == VirtualObject::CesiumMan {
            let clip = self
                .cesium
                .get()
                .and_then(|(skins, _)| skins.animations.first())
                .map_or(0.0, |a| a.duration);
            ui.label(format!(
                "CesiumMan: {:.3} m tall (twice the side), t = {:.2} s of his {:.2} s walk",
                2.0 * s.marker_side,
                self.cesium_time,
                clip
            ));
            ui.small(super::skinning::CESIUM_CREDIT);
        }
        ui.checkbox(&mut s.smoothing, "1€ filter")
            .on_hover_text("smooth the marker pose with the 1€ filter (Casiez et al. 2012)");
        if s.smoothing {
            let before = s.filter;
            ui.add(
                egui::Slider::new(&mut s.filter.min_cutoff, 0.05..=10.0)
                    .text("min cutoff Hz")
                    .logarithmic(true),
            )
            .on_hover_text(crate::scenes::range_tip(
                "1€ filter's cutoff at rest, hertz: lower is smoother and lags more",
                0.05..=10.0,
            ));
            ui.add(
                egui::Slider::new(&mut s.filter.beta, 0.0..=20.0)
                    .text("β")
                    .logarithmic(true),
            )
            .on_hover_text(crate::scenes::range_tip(
                "1€ filter's speed coefficient: higher follows fast motion with less lag",
                0.0..=20.0,
            ));
            if s.filter != before {
                // new parameters: the filters start again from the next pose
                for t in &mut self.tracks {
                    if let Ok(f) = PoseFilter::new(s.filter) {
                        t.filter = f;
                    }
                }
            }
            if let Some(t) = self.tracks.first() {
                ui.label(format!("lag added = {:.1} ms", t.filter.lag() * 1e3));
            }
        }
        ui.separator();
        let n = MarkerDictionary::by_name(s.dictionary).map_or(1, |d| d.len());
        ui.horizontal(|ui| {
            ui.add(egui::DragValue::new(&mut self.print_id).range(0..=n - 1).prefix("id "))
                .on_hover_text(crate::scenes::range_tip(
                    "which marker of the dictionary Print a marker prints",
                    0..=n - 1,
                ));
            if ui
                .button("Print a marker")
                .on_hover_text("a 300 dpi PNG of this marker at the side set above, id and side written under it")
                .clicked()
            {
                self.print_id = self.print_id.min(n - 1);
                self.print();
            }
        });
        if let Some(m) = &self.print_message {
            ui.label(m);
        }
        ui.separator();
        self.calibration_panel(ui);
        ui.separator();
        ui.label(format!(
            "frame {} · {}×{}",
            self.frames, self.gray.width, self.gray.height
        ));
        ui.label(format!("detection = {:.2} ms", self.detect_ms));
        if cfg!(target_arch = "wasm32") && self.pose_ms < 0.1 {
            // browsers coarsen performance.now() to a tenth of a millisecond
            ui.label("pose < 0.1 ms (the browser's clock ticks in 0.1 ms)");
        } else {
            ui.label(format!("pose = {:.2} ms", self.pose_ms));
        }
        ui.label(format!("frames per second = {:.1}", self.fps));
        if let Some(e) = &self.error {
            error_label(ui, e);
        }
        let visible: Vec<&Track> = self.visible().collect();
        ui.label(format!("markers = {}", visible.len()));
        for t in &visible {
            ui.label(format!(
                "id {}: reprojection error = {:.3} px",
                t.id, t.rms_px
            ));
        }
        if let Some((lecture, gpu)) = self.view_matrices() {
            let rows = |m: DMat4| -> [[f64; 4]; 4] {
                core::array::from_fn(|r| core::array::from_fn(|c| m.col(c)[r]))
            };
            matrix_ui(
                ui,
                "V (lecture camera: x left, y up, looks along +z)",
                rows(lecture),
            );
            matrix_ui(
                ui,
                "V (GPU camera: x right, y up, looks along −z)",
                rows(gpu),
            );
        } else {
            ui.label("no marker: nothing drawn");
        }
    }

    fn view(&mut self, ui: &mut egui::Ui, gfx: Option<&Gfx>) {
        if let Err(e) = &self.source {
            error_label(ui, e);
        }
        if let Some(note) = &self.camera_note {
            error_label(ui, note);
        }
        self.draw_frame(ui, gfx);
    }
}

pub mod calibration;

#[cfg(test)]
mod tests;

use calibration::{CalibrationSession, MIN_VIEWS};
