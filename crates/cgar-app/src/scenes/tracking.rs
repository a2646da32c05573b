//! Scene 4: tracking (Skript 3.3) — the lecture's 2D marker exercise (drag the camera, see the
//! reprojection error, step the optimisers with an error plot) and the AR loop on rendered
//! frames (detect the marker, estimate the pose, draw a cube on it).

use cgar_math::tracking::{Intrinsics1d, MarkerCamera2d, Tracking2dParameters};
use cgar_render::ar::{ArScene, ArSettings, SplitMix};
use glam::{DVec2, Vec2};

use super::Canvas;
use crate::view3d::{Render3d, show_image};

/// Which optimiser the "Solve" button runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Optimiser {
    /// The lecture's gradient descent.
    GradientDescent,
    /// Gauss–Newton.
    GaussNewton,
}

/// Settings and state of the tracking scene.
#[derive(Debug, Clone, PartialEq)]
pub struct TrackingSettings {
    /// Marker corners c₁, c₂ (world).
    pub corners: [DVec2; 2],
    /// Observed pixels x₁, x₂.
    pub observed: [f64; 2],
    /// Focal length and principal point of K.
    pub focal: f64,
    /// Principal point c of K.
    pub center: f64,
    /// Camera eye.
    pub eye: DVec2,
    /// Viewing angle φ of y_c = (cos φ, sin φ), radians.
    pub angle: f64,
    /// Optimiser.
    pub optimiser: Optimiser,
    /// Gradient descent step size.
    pub step_size: f64,
    /// Error after each iteration of the last solve.
    pub history: Vec<f64>,
    /// AR loop: image noise σ (grey levels).
    pub ar_noise: f64,
    /// AR loop: seed of the next random view.
    pub ar_seed: u64,
}

impl Default for TrackingSettings {
    fn default() -> Self {
        Self {
            corners: [DVec2::new(3.0, 1.0), DVec2::new(4.0, 2.0)],
            observed: [150.0, 100.0],
            focal: 128.0,
            center: 128.0,
            // NOTES.md item 5: the exercise is evaluated at eye = (1, 4), y_c ∥ (1, −1)
            eye: DVec2::new(1.0, 4.0),
            angle: (-1.0f64).atan2(1.0),
            optimiser: Optimiser::GaussNewton,
            step_size: 1e-5,
            history: Vec::new(),
            ar_noise: 2.0,
            ar_seed: 1,
        }
    }
}

impl TrackingSettings {
    fn intrinsics(&self) -> Result<Intrinsics1d, String> {
        Intrinsics1d::from_rows([[self.focal, self.center], [0.0, 1.0]]).map_err(|e| e.to_string())
    }

    /// The camera of the current pose.
    pub fn camera(&self) -> Result<MarkerCamera2d, String> {
        MarkerCamera2d::from_parameters([self.eye.x, self.eye.y, self.angle])
            .map_err(|e| e.to_string())
    }

    /// The reprojection error ε of the current pose (or why there is none).
    pub fn error(&self) -> Result<f64, String> {
        self.camera()?
            .reprojection_error(&self.intrinsics()?, &self.corners, &self.observed)
            .map_err(|e| e.to_string())
    }

    /// Runs the chosen optimiser from the current pose and moves the camera to its result.
    pub fn solve(&mut self) -> Result<(), String> {
        let k = self.intrinsics()?;
        let params = Tracking2dParameters {
            step_size: self.step_size,
            ..Default::default()
        };
        let cam = self.camera()?;
        let r = match self.optimiser {
            Optimiser::GradientDescent => {
                cam.track_gradient_descent(&k, &self.corners, &self.observed, &params)
            }
            Optimiser::GaussNewton => {
                cam.track_gauss_newton(&k, &self.corners, &self.observed, &params)
            }
        }
        .map_err(|e| e.to_string())?;
        let p = r.camera.parameters();
        self.eye = DVec2::new(p[0], p[1]);
        self.angle = p[2];
        self.history = r.history;
        Ok(())
    }
}

/// The AR loop's last frame and result.
#[derive(Default)]
pub struct ArState {
    scene: Option<Result<ArScene, String>>,
    frame: Option<image::RgbaImage>,
    texture: Option<egui::TextureHandle>,
    /// One line per result.
    pub report: String,
}

impl ArState {
    /// Renders a new random view, tracks it and augments it.
    pub fn run(&mut self, r3d: &Render3d, seed: u64, noise: f64) {
        let settings = ArSettings {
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
            self.scene = Some(ArScene::new(&r3d.gpu, settings).map_err(|e| e.to_string()));
        }
        let Some(Ok(scene)) = &self.scene else {
            self.report = "AR scene unavailable".into();
            return;
        };
        let mut rng = SplitMix::new(seed);
        let result = (|| -> Result<(image::RgbaImage, String), String> {
            let truth = scene
                .random_view(&mut rng, (0.3, 2.0), 60f64.to_radians())
                .map_err(|e| e.to_string())?;
            let frame = scene
                .render_camera_frame(&r3d.gpu, &r3d.renderer, &truth)
                .map_err(|e| e.to_string())?;
            match scene.track(&frame) {
                Ok(t) => {
                    let rep = scene.report(&t, &truth).map_err(|e| e.to_string())?;
                    let out = scene
                        .augment(&r3d.gpu, &r3d.renderer, &frame, &t.poses.best.pose)
                        .map_err(|e| e.to_string())?;
                    Ok((
                        out,
                        format!(
                            "detected; rotation error {:.3}°, translation error {:.2} mm, corner RMS {:.3} px, reprojection RMS {:.3} px, distance {:.2} m",
                            rep.rotation_error_deg,
                            rep.translation_error * 1e3,
                            rep.corner_rms_px,
                            rep.reprojection_rms,
                            truth.translation.length()
                        ),
                    ))
                }
                Err(e) => Ok((frame, format!("not tracked: {e}"))),
            }
        })();
        match result {
            Ok((img, line)) => {
                self.frame = Some(img);
                self.report = line;
            }
            Err(e) => self.report = e,
        }
    }
}

/// The parameter panel with the error plot.
pub fn tracking_panel_ui(ui: &mut egui::Ui, s: &mut TrackingSettings) {
    ui.heading("Marker tracking (2D)");
    ui.horizontal(|ui| {
        let l = ui.label("eye").id;
        ui.add(egui::DragValue::new(&mut s.eye.x).speed(0.02))
            .labelled_by(l);
        ui.add(egui::DragValue::new(&mut s.eye.y).speed(0.02))
            .labelled_by(l);
    });
    let mut deg = s.angle.to_degrees();
    if ui
        .add(egui::Slider::new(&mut deg, -180.0..=180.0).text("view angle °"))
        .changed()
    {
        s.angle = deg.to_radians();
    }
    ui.add(egui::Slider::new(&mut s.observed[0], 0.0..=256.0).text("x₁ observed px"));
    ui.add(egui::Slider::new(&mut s.observed[1], 0.0..=256.0).text("x₂ observed px"));
    match s.error() {
        Ok(e) => ui.monospace(format!("ε = Σ (u(c_i) − x_i)² = {e:.4} px²")),
        Err(e) => ui.colored_label(egui::Color32::LIGHT_RED, e),
    };
    ui.horizontal(|ui| {
        ui.radio_value(
            &mut s.optimiser,
            Optimiser::GradientDescent,
            "gradient descent",
        );
        ui.radio_value(&mut s.optimiser, Optimiser::GaussNewton, "Gauss–Newton");
    });
    ui.add(
        egui::Slider::new(&mut s.step_size, 1e-7..=1e-3)
            .logarithmic(true)
            .text("GD step size"),
    );
    ui.horizontal(|ui| {
        if ui.button("Solve").clicked()
            && let Err(e) = s.solve()
        {
            s.history.clear();
            ui.colored_label(egui::Color32::LIGHT_RED, e);
        }
        if ui.button("Reset").clicked() {
            *s = TrackingSettings::default();
        }
    });
    if !s.history.is_empty() {
        ui.label(format!("{} iterations", s.history.len() - 1));
        let pts: egui_plot::PlotPoints = s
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
    ui.add(egui::Slider::new(&mut s.ar_noise, 0.0..=8.0).text("image noise σ"));
}

/// The 2D exercise canvas and, below it, the AR loop's augmented frame.
pub fn tracking_view(
    ui: &mut egui::Ui,
    s: &mut TrackingSettings,
    r3d: Option<&Render3d>,
    ar: &mut ArState,
) {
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
    painter.line_segment(
        [to(s.corners[0]), to(s.corners[1])],
        egui::Stroke::new(4.0, egui::Color32::WHITE),
    );
    if let Ok(cam) = s.camera() {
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
    painter.circle_filled(to(s.eye), 7.0, egui::Color32::LIGHT_BLUE);
    if response.dragged()
        && let Some(p) = response.interact_pointer_pos()
    {
        s.eye = canvas.to_world(p).as_dvec2();
        s.history.clear();
    }
    ui.horizontal(|ui| {
        let run = ui.button("New AR view").clicked() || ar.frame.is_none();
        if let Some(r3d) = r3d {
            if run {
                ar.run(r3d, s.ar_seed, s.ar_noise);
                s.ar_seed += 1;
            }
        } else {
            ui.label("no GPU: the AR loop needs the renderer");
        }
        ui.label(&ar.report);
    });
    if let Some(img) = &ar.frame {
        let h = (ui.available_height() - 8.0).max(60.0);
        let w = h * img.width() as f32 / img.height() as f32;
        show_image(
            ui,
            &mut ar.texture,
            "ar",
            img,
            egui::vec2(w.min(ui.available_width()), h),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solving_fits_the_observations() {
        let mut s = TrackingSettings::default();
        let e0 = s.error().unwrap();
        s.solve().unwrap();
        assert!(s.error().unwrap() < 1e-6 * e0.max(1.0));
        // the printed start sees the marker behind the camera
        s.eye = DVec2::new(4.0, 1.0);
        s.angle = (-1.0f64).atan2(1.0);
        assert!(s.error().unwrap_err().contains("behind"));
    }
}
