//! Scene 3.3: tracking (Skript 3.3) — the lecture's 2D marker exercise (drag the camera, see the
//! reprojection error, step the optimisers with an error plot) and the AR loop on rendered
//! frames (detect the marker, estimate the pose, draw a cube on it).

use crate::error::AppError;
use cgar_math::random::SplitMix64;
use cgar_math::tracking::Pose;
use cgar_math::tracking::{Intrinsics1d, MarkerCamera2d, Tracking2dParams};
use cgar_render::ar::{ArParams, ArScene};
use cgar_render::renderer::PendingImage;
use glam::{DVec2, Vec2};

use super::SceneInfo;
use super::{Canvas, Check, Preset, fmt2};
use crate::gfx::Gfx;
use crate::view3d::show_image;

/// Which optimiser the "Solve" button runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Optimiser {
    /// The lecture's gradient descent.
    GradientDescent,
    /// Gauss–Newton.
    GaussNewton,
}

/// Settings of the tracking scene (the pose being fitted lives in [`TrackingScene`]).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrackingSettings {
    /// Marker corners c₁, c₂ (world).
    pub corners: [DVec2; 2],
    /// Observed pixels x₁, x₂.
    pub observed: [f64; 2],
    /// Focal length of K.
    pub focal: f64,
    /// Principal point c of K.
    pub center: f64,
    /// Optimiser.
    pub optimiser: Optimiser,
    /// The minimisers' parameters (gradient descent's step size s and difference h, the
    /// stopping rules).
    pub params: Tracking2dParams,
    /// AR loop: image noise σ (grey levels).
    pub ar_noise: f64,
}

impl Default for TrackingSettings {
    fn default() -> Self {
        Self {
            corners: [DVec2::new(3.0, 1.0), DVec2::new(4.0, 2.0)],
            observed: [150.0, 100.0],
            focal: 128.0,
            center: 128.0,
            optimiser: Optimiser::GaussNewton,
            params: Tracking2dParams {
                step_size: 1e-5,
                ..Default::default()
            },
            ar_noise: 2.0,
        }
    }
}

impl TrackingSettings {
    fn intrinsics(&self) -> Result<Intrinsics1d, AppError> {
        Intrinsics1d::from_rows([[self.focal, self.center], [0.0, 1.0]]).map_err(AppError::from)
    }
}

/// A view of the AR loop on its way back from the GPU: first the camera frame, then the
/// virtual layer drawn from the pose tracked in it. Polled every frame, because a browser
/// cannot wait for a readback (its WebGPU maps buffers from the event loop).
enum ArJob {
    /// The rendered camera frame of the true pose.
    Camera { truth: Pose, pending: PendingImage },
    /// The layer to lay over `frame`; `line` is the report for the result.
    Augment {
        frame: image::RgbaImage,
        line: String,
        pending: PendingImage,
    },
}

/// The AR loop's last frame and result.
#[derive(Default)]
pub struct ArState {
    scene: Option<Result<ArScene, AppError>>,
    frame: Option<image::RgbaImage>,
    texture: Option<egui::TextureHandle>,
    job: Option<ArJob>,
    /// One line per result.
    pub report: String,
}

impl ArState {
    /// Starts a new random view: renders it (to be tracked and augmented as the frames come
    /// back, see [`Self::poll`]). The AR loop reads its rendered camera frame back on purpose —
    /// detection runs on the CPU, as on a webcam's image — so it runs on demand, not every
    /// frame.
    pub fn run(&mut self, gfx: &Gfx, seed: u64, noise: f64) {
        let settings = ArParams {
            noise_sigma: noise,
            blur_radius: 1,
            seed,
            ..Default::default()
        };
        if self
            .scene
            .as_ref()
            .is_none_or(|s| s.as_ref().is_ok_and(|s| s.settings() != &settings))
        {
            self.scene = Some(ArScene::new(&gfx.gpu, settings).map_err(AppError::from));
        }
        let Some(Ok(scene)) = &self.scene else {
            self.report = "AR scene unavailable".into();
            return;
        };
        let mut rng = SplitMix64::new(seed);
        let started = scene
            .random_view(&mut rng, (0.3, 2.0), 60f64.to_radians())
            .and_then(|truth| {
                let pending = scene.render_camera_frame_pending(&gfx.gpu, &gfx.renderer, &truth)?;
                Ok(ArJob::Camera { truth, pending })
            });
        match started {
            Ok(job) => {
                self.job = Some(job);
                self.report = "rendering the camera frame…".into();
            }
            Err(e) => self.report = e.to_string(),
        }
    }

    /// Whether a view is on its way.
    pub fn busy(&self) -> bool {
        self.job.is_some()
    }

    /// Advances the view on its way, if its frame has come back: tracks the camera frame and
    /// starts the augmentation, or shows the augmented frame.
    pub fn poll(&mut self, gfx: &Gfx) {
        let (Some(job), Some(Ok(scene))) = (self.job.take(), &self.scene) else {
            return;
        };
        match job {
            ArJob::Camera { truth, pending } => match pending.try_take(&gfx.gpu) {
                None => self.job = Some(ArJob::Camera { truth, pending }),
                Some(Err(e)) => self.report = e.to_string(),
                Some(Ok(raw)) => {
                    let frame = scene.develop(raw);
                    let tracked = scene.track(&frame).and_then(|t| {
                        let rep = scene.report(&t, &truth)?;
                        let pending =
                            scene.augment_pending(&gfx.gpu, &gfx.renderer, &t.poses.best.pose)?;
                        Ok((rep, pending))
                    });
                    match tracked {
                        Ok((rep, pending)) => {
                            let line = format!(
                                "detected; rotation error {:.3}°, translation error {:.2} mm, corner RMS {:.3} px, reprojection RMS {:.3} px, distance {:.2} m",
                                rep.rotation_error_deg,
                                rep.translation_error * 1e3,
                                rep.corner_rms_px,
                                rep.reprojection_rms,
                                truth.translation.length()
                            );
                            self.report = "drawing the cube…".into();
                            self.job = Some(ArJob::Augment {
                                frame,
                                line,
                                pending,
                            });
                        }
                        Err(e) => {
                            self.report = format!("not tracked: {e}");
                            self.frame = Some(frame);
                        }
                    }
                }
            },
            ArJob::Augment {
                frame,
                line,
                pending,
            } => match pending.try_take(&gfx.gpu) {
                None => {
                    self.job = Some(ArJob::Augment {
                        frame,
                        line,
                        pending,
                    })
                }
                Some(layer) => match layer.and_then(|l| ArScene::composite(&frame, &l)) {
                    Ok(out) => {
                        self.frame = Some(out);
                        self.report = line;
                    }
                    Err(e) => self.report = e.to_string(),
                },
            },
        }
    }
}

/// Scene 3.3: tracking (Skript 3.3) and the AR loop.
pub struct TrackingScene {
    /// The settings.
    pub settings: TrackingSettings,
    /// Camera eye.
    pub eye: DVec2,
    /// Viewing angle φ of y_c = (cos φ, sin φ), radians.
    pub angle: f64,
    /// Error after each iteration of the last solve.
    pub history: Vec<f64>,
    /// Why the last solve failed.
    pub solve_error: Option<AppError>,
    solve_requested: bool,
    ar: ArState,
    ar_seed: u64,
    ar_requested: bool,
}

impl Default for TrackingScene {
    fn default() -> Self {
        Self {
            settings: TrackingSettings::default(),
            // decision 5 of cgar_math::lecture_notes: the exercise is evaluated at eye = (1, 4), y_c ∥ (1, −1)
            eye: DVec2::new(1.0, 4.0),
            angle: (-1.0f64).atan2(1.0),
            history: Vec::new(),
            solve_error: None,
            solve_requested: false,
            ar: ArState::default(),
            ar_seed: 1,
            ar_requested: true,
        }
    }
}

impl TrackingScene {
    /// The camera of the current pose.
    pub fn camera(&self) -> Result<MarkerCamera2d, AppError> {
        MarkerCamera2d::from_parameters([self.eye.x, self.eye.y, self.angle])
            .map_err(AppError::from)
    }

    /// Skript 3.3's exercise: c₁ = (3, 1), c₂ = (4, 2), K = (128 128; 0 1), x = (150, 100),
    /// solved by the lecture's gradient descent. `printed_guess` starts at the printed eye =
    /// (4, 1), from where the marker is behind the camera; otherwise at (1, 4) (decision 5).
    pub fn lecture(printed_guess: bool) -> Self {
        let mut s = Self::default();
        s.settings.optimiser = Optimiser::GradientDescent;
        s.eye = if printed_guess {
            DVec2::new(4.0, 1.0)
        } else {
            DVec2::new(1.0, 4.0)
        };
        s.angle = (-1.0f64).atan2(1.0);
        s.ar_requested = false;
        s
    }

    /// Each corner's camera point c^cam = (x, z), image point c^img = x/z and pixel
    /// u = f·x/z + c, and ε (Skript 3.3), as the panel lists them.
    pub fn checks(&self) -> Vec<Check> {
        let s = &self.settings;
        let (cam, k) = match (self.camera(), s.intrinsics()) {
            (Ok(c), Ok(k)) => (c, k),
            (Err(e), _) | (_, Err(e)) => return vec![Check::new("camera", e.to_string())],
        };
        let mut rows = vec![
            Check::new("x_c", fmt2(cam.x_c)),
            Check::new("y_c", fmt2(cam.y_c)),
        ];
        const NAMES: [[&str; 3]; 2] = [["c1 cam", "c1 img", "u1"], ["c2 cam", "c2 img", "u2"]];
        for (c, names) in s.corners.iter().zip(NAMES) {
            let p = cam.to_camera(*c);
            rows.push(Check::new(names[0], fmt2(p)));
            rows.push(Check::new(names[1], format!("{:.4}", p.x / p.y)));
            rows.push(Check::new(
                names[2],
                k.project(p)
                    .map_or_else(|e| e.to_string(), |u| format!("{u:.3} px")),
            ));
        }
        rows.push(Check::new(
            "ε",
            self.error()
                .map_or_else(|e| e.to_string(), |e| format!("{e:.4} px²")),
        ));
        rows
    }

    /// The reprojection error ε of the current pose (or why there is none).
    pub fn error(&self) -> Result<f64, AppError> {
        let s = &self.settings;
        self.camera()?
            .reprojection_error(&s.intrinsics()?, &s.corners, &s.observed)
            .map_err(AppError::from)
    }

    /// Runs the chosen optimiser from the current pose and moves the camera to its result.
    pub fn solve(&mut self) -> Result<(), AppError> {
        let s = &self.settings;
        let k = s.intrinsics()?;
        let cam = self.camera()?;
        let r = match s.optimiser {
            Optimiser::GradientDescent => {
                cam.track_gradient_descent(&k, &s.corners, &s.observed, &s.params)
            }
            Optimiser::GaussNewton => {
                cam.track_gauss_newton(&k, &s.corners, &s.observed, &s.params)
            }
        }?;
        let p = r.camera.parameters();
        self.eye = DVec2::new(p[0], p[1]);
        self.angle = p[2];
        self.history = r.history;
        Ok(())
    }
}

impl super::SceneData for TrackingScene {
    super::settings_field!(TrackingSettings);
    const INFO: &'static SceneInfo = &SceneInfo::new("tracking", "3.3 Tracking and AR")
        .section("Skript 3.3, the marker exercise (Abbildung 3.15)")
        .exercises(&["T3.3"]);
    const PRESETS: &'static [(Preset, super::PresetFn<Self>)] = &[
        (super::LECTURE, |s| s.restart(false)),
        (
            Preset::new("printed-guess", "printed guess eye = (4, 1)"),
            |s| s.restart(true),
        ),
    ];
    // the main control: x₁'s observed pixel; at eye (1, 4) u = (153.6, 102.4) against
    // x = (140, 100).
    #[cfg(test)]
    const MAIN_CONTROL: super::MainControl<Self> =
        super::MainControl::<Self>::slider("x₁ observed px", 140.0, |s| {
            s.settings.observed[0] == 140.0
        })
        .showing(|| format!("ε = {:.4} px²", 13.6f64.powi(2) + 2.4f64.powi(2)));
    #[cfg(test)]
    fn shows(preset: &str) -> Option<Vec<String>> {
        Some(match preset {
            // Skript 3.3 at eye = (1, 4) (decision 5): u = 128·(±⅕) + 128, ε = 3.6² + 2.4²
            "lecture" => vec![
                "u1 = 153.600 px".into(),
                "u2 = 102.400 px".into(),
                "ε = 18.7200 px²".into(),
            ],
            // decision 5: from the printed guess eye = (4, 1) the marker is behind the camera
            "printed-guess" => vec!["~ε = point behind the camera".into()],
            _ => return None,
        })
    }
}

impl TrackingScene {
    /// The exercise from its start (`printed`: the script's printed first guess), keeping the
    /// AR view's resources.
    fn restart(&mut self, printed: bool) {
        let ar = std::mem::take(&mut self.ar);
        *self = Self {
            ar,
            ..Self::lecture(printed)
        };
    }
}

impl super::Scene for TrackingScene {
    fn update(&mut self, gfx: Option<&Gfx>, _dt: f32) {
        if std::mem::take(&mut self.solve_requested) {
            self.solve_error = self.solve().err();
            if self.solve_error.is_some() {
                self.history.clear();
            }
        }
        if self.ar_requested {
            self.ar_requested = false;
            match gfx {
                Some(gfx) => {
                    self.ar.run(gfx, self.ar_seed, self.settings.ar_noise);
                    self.ar_seed += 1;
                }
                None => self.ar.report = "no GPU: the AR loop needs the renderer".into(),
            }
        }
        if let Some(gfx) = gfx {
            self.ar.poll(gfx);
        }
    }

    fn animated(&self) -> bool {
        // frames keep coming while a view is on its way back from the GPU
        self.ar.busy()
    }

    fn panel(&mut self, ui: &mut egui::Ui) {
        ui.heading("Marker tracking (2D, Skript 3.3)");
        super::values_row(ui, "eye", [&mut self.eye.x, &mut self.eye.y], 0.02);
        let mut deg = self.angle.to_degrees();
        if ui
            .add(egui::Slider::new(&mut deg, -180.0..=180.0).text("view angle °"))
            .on_hover_text(crate::scenes::range_tip(
                "the camera's viewing direction, degrees",
                -180.0..=180.0,
            ))
            .changed()
        {
            self.angle = deg.to_radians();
        }
        let s = &mut self.settings;
        ui.add(egui::Slider::new(&mut s.observed[0], 0.0..=256.0).text("x₁ observed px"))
            .on_hover_text(crate::scenes::range_tip(
                "where the camera sees the first landmark, pixels",
                0.0..=256.0,
            ));
        ui.add(egui::Slider::new(&mut s.observed[1], 0.0..=256.0).text("x₂ observed px"))
            .on_hover_text(crate::scenes::range_tip(
                "where the camera sees the second landmark, pixels",
                0.0..=256.0,
            ));
        ui.horizontal(|ui| {
            let l = ui.label("K = (f c; 0 1)").id;
            ui.add(
                egui::DragValue::new(&mut s.focal)
                    .speed(1.0)
                    .range(1.0..=4096.0),
            )
            .labelled_by(l)
            .on_hover_text(crate::scenes::range_tip(
                "focal length f, pixels",
                1.0..=4096.0,
            ));
            ui.add(egui::DragValue::new(&mut s.center).speed(1.0))
                .labelled_by(l)
                .on_hover_text("principal point c, pixels");
        });
        for (i, c) in s.corners.iter_mut().enumerate() {
            ui.horizontal(|ui| {
                let l = ui.label(format!("c{} world", i + 1)).id;
                let tip = format!("landmark c{} in world coordinates (x, y)", i + 1);
                ui.add(egui::DragValue::new(&mut c.x).speed(0.05))
                    .labelled_by(l)
                    .on_hover_text(&tip);
                ui.add(egui::DragValue::new(&mut c.y).speed(0.05))
                    .labelled_by(l)
                    .on_hover_text(&tip);
            });
        }
        super::checks_ui(
            ui,
            "ε = Σ (u(c_i) − x_i)², computed by cgar-math",
            &self.checks(),
        );
        let s = &mut self.settings;
        ui.horizontal(|ui| {
            ui.radio_value(
                &mut s.optimiser,
                Optimiser::GradientDescent,
                "gradient descent",
            )
            .on_hover_text("Skript 3.3.4's gradient descent on the reprojection error");
            ui.radio_value(&mut s.optimiser, Optimiser::GaussNewton, "Gauss–Newton")
                .on_hover_text("Gauss–Newton on the reprojection error (beyond the lecture)");
        });
        ui.add(
            egui::Slider::new(&mut s.params.step_size, 1e-7..=1e-3)
                .logarithmic(true)
                .text("GD step size"),
        )
        .on_hover_text(crate::scenes::range_tip(
            "gradient descent's step size (Skript 3.3.4)",
            1e-7..=1e-3,
        ));
        ui.add(
            egui::Slider::new(&mut s.params.h, 1e-9..=1e-2)
                .logarithmic(true)
                .text("GD difference h"),
        )
        .on_hover_text(crate::scenes::range_tip(
            "finite-difference step of the numerical gradient",
            1e-9..=1e-2,
        ));
        ui.horizontal(|ui| {
            if ui
                .button("Solve")
                .on_hover_text("run the chosen solver from the current guess")
                .clicked()
            {
                self.solve_requested = true;
            }
            if ui
                .button("Reset")
                .on_hover_text("the scene's default eye, landmarks and camera again")
                .clicked()
            {
                let ar = std::mem::take(&mut self.ar);
                *self = Self {
                    ar,
                    ar_requested: false,
                    ..Self::default()
                };
            }
        });
        if let Some(e) = &self.solve_error {
            super::error_label(ui, e);
        }
        if !self.history.is_empty() {
            ui.label(format!("{} iterations", self.history.len() - 1));
            let pts: egui_plot::PlotPoints = self
                .history
                .iter()
                .enumerate()
                .map(|(i, e)| [i as f64, e.max(1e-300).log10()])
                .collect();
            egui_plot::Plot::new("tracking_error")
                .height(140.0)
                .x_axis_label("iteration")
                .y_axis_label("log₁₀ ε")
                .show(ui, |p| p.line(egui_plot::Line::new("ε", pts)));
        }
        ui.separator();
        ui.heading("AR loop");
        ui.add(egui::Slider::new(&mut self.settings.ar_noise, 0.0..=8.0).text("image noise σ"))
            .on_hover_text(crate::scenes::range_tip(
                "standard deviation of the noise added to the rendered image, grey levels",
                0.0..=8.0,
            ));
    }

    /// The 2D exercise canvas and, below it, the AR loop's augmented frame.
    fn view(&mut self, ui: &mut egui::Ui, _gfx: Option<&Gfx>) {
        let avail = ui.available_size();
        let (response, painter) = ui.allocate_painter(
            egui::vec2(avail.x, avail.y * 0.45),
            egui::Sense::click_and_drag(),
        );
        let canvas = Canvas {
            rect: response.rect,
            scale: 45.0,
            center: Vec2::new(2.5, 2.0),
        };
        canvas.grid(&painter);
        let to = |p: DVec2| canvas.to_screen(p.as_vec2());
        let s = &self.settings;
        painter.line_segment(
            [to(s.corners[0]), to(s.corners[1])],
            egui::Stroke::new(4.0, egui::Color32::WHITE),
        );
        if let Ok(cam) = self.camera() {
            painter.arrow(
                to(cam.eye),
                to(cam.eye + cam.y_c) - to(cam.eye),
                egui::Stroke::new(2.0, egui::Color32::LIGHT_BLUE),
            );
            for c in s.corners {
                painter.line_segment(
                    [to(cam.eye), to(c)],
                    egui::Stroke::new(1.0, egui::Color32::from_gray(140)),
                );
            }
            // the image line at depth 1 with the observed pixels (u = f x/z + c ⇒ x/z = (u − c)/f)
            for (x, col) in [
                (s.observed[0], egui::Color32::YELLOW),
                (s.observed[1], egui::Color32::GOLD),
            ] {
                let t = (x - s.center) / s.focal;
                let q = cam.eye + cam.y_c + cam.x_c * t;
                painter.circle_filled(to(q), 4.0, col);
            }
        }
        painter.circle_filled(to(self.eye), 7.0, egui::Color32::LIGHT_BLUE);
        if response.dragged()
            && let Some(p) = response.interact_pointer_pos()
        {
            self.eye = canvas.to_world(p).as_dvec2();
            self.history.clear();
        }
        ui.horizontal(|ui| {
            if ui
                .button("New AR view")
                .on_hover_text("render the marker scene from a new random camera pose")
                .clicked()
            {
                self.ar_requested = true;
            }
            ui.label(&self.ar.report);
        });
        if let Some(img) = &self.ar.frame {
            let h = (ui.available_height() - 8.0).max(60.0);
            let w = h * img.width() as f32 / img.height() as f32;
            show_image(
                ui,
                &mut self.ar.texture,
                "ar",
                img,
                egui::vec2(w.min(ui.available_width()), h),
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::SceneMeta;

    /// Skript 3.3 by hand at eye = (1, 4), y_c = (1, −1)/√2, x_c = (−1, −1)/√2 (decision 5):
    /// c₁ − eye = (2, −3) gives (x, z) = (1, 5)/√2, u₁ = 128·⅕ + 128 = 153.6; c₂ − eye = (3, −2)
    /// gives (−1, 5)/√2, u₂ = 102.4; ε = 3.6² + 2.4² = 18.72 px².
    #[test]
    fn the_lecture_exercise_by_hand() {
        let mut scene = TrackingScene::default();
        assert!(scene.load_preset("lecture"));
        let rows = scene.checks();
        let get = |q: &str| rows.iter().find(|r| r.quantity == q).unwrap().cgar.clone();
        assert_eq!(get("u1"), "153.600 px");
        assert_eq!(get("u2"), "102.400 px");
        assert_eq!(get("c1 img"), "0.2000");
        assert_eq!(get("ε"), "18.7200 px²");
        assert_eq!(scene.settings.optimiser, Optimiser::GradientDescent);
        // from the printed guess both corners are behind the camera: an error, not a number
        assert!(scene.load_preset("printed-guess"));
        let rows = scene.checks();
        let eps = &rows.iter().find(|r| r.quantity == "ε").unwrap().cgar;
        assert!(eps.contains("behind"), "{eps}");
    }
    use super::*;

    #[test]
    fn solving_fits_the_observations() {
        let mut s = TrackingScene::default();
        let e0 = s.error().unwrap();
        s.solve().unwrap();
        assert!(s.error().unwrap() < 1e-6 * e0.max(1.0));
        // the printed start sees the marker behind the camera
        s.eye = DVec2::new(4.0, 1.0);
        s.angle = (-1.0f64).atan2(1.0);
        assert!(s.error().unwrap_err().to_string().contains("behind"));
    }
}
