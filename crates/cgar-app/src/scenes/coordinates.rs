//! Scene 2: coordinate systems — two frames K1, K2 (origin, rotation, scale), a point given in
//! K1, its coordinates in K2 through T2⁻¹·T1, and the 2D camera of Übung 3.5 (Skript 2, 3.1).

use cgar_math::coords::Camera2d;
use cgar_math::matrix::CheckedInverse;
use glam::{DMat3, DVec2, DVec3, Vec2};

use super::Canvas;

/// One 2D frame: origin, rotation and axis scales.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Frame2 {
    /// Origin in world coordinates.
    pub origin: DVec2,
    /// Rotation of the first axis from world x, radians.
    pub angle: f64,
    /// Lengths of the two axes.
    pub scale: DVec2,
}

impl Frame2 {
    /// T = world_from_frame as a homogeneous 3×3 matrix (columns: axes, origin).
    pub fn world_from_frame(&self) -> DMat3 {
        let (s, c) = self.angle.sin_cos();
        DMat3::from_cols(
            DVec3::new(c, s, 0.0) * self.scale.x,
            DVec3::new(-s, c, 0.0) * self.scale.y,
            self.origin.extend(1.0),
        )
    }
}

/// Settings of the coordinate-systems scene.
#[derive(Debug, Clone, PartialEq)]
pub struct CoordinatesSettings {
    /// Frame K1.
    pub k1: Frame2,
    /// Frame K2.
    pub k2: Frame2,
    /// The point in K1 coordinates.
    pub p_in_k1: DVec2,
    /// Eye of the 2D camera.
    pub eye: DVec2,
    /// Reference point the 2D camera looks at.
    pub reference: DVec2,
}

impl Default for CoordinatesSettings {
    fn default() -> Self {
        Self {
            k1: Frame2 {
                origin: DVec2::new(1.0, 1.0),
                angle: 0.0,
                scale: DVec2::ONE,
            },
            k2: Frame2 {
                origin: DVec2::new(-2.0, 2.0),
                angle: 30f64.to_radians(),
                scale: DVec2::new(1.5, 1.0),
            },
            p_in_k1: DVec2::new(1.0, 2.0),
            eye: DVec2::new(-3.0, -2.0),
            reference: DVec2::new(1.0, 1.0),
        }
    }
}

/// The numbers behind the picture.
#[derive(Debug, Clone, PartialEq)]
pub struct CoordinatesResult {
    /// T2⁻¹ · T1 (K1 → K2).
    pub k2_from_k1: DMat3,
    /// The point in world coordinates.
    pub p_in_world: DVec2,
    /// The point in K2 coordinates.
    pub p_in_k2: DVec2,
    /// The point in the 2D camera's coordinates, or why there is none.
    pub p_in_camera: Result<DVec2, String>,
}

impl CoordinatesSettings {
    /// Computes everything; an error when K2 is singular (a zero scale).
    pub fn compute(&self) -> Result<CoordinatesResult, String> {
        let t1 = self.k1.world_from_frame();
        let t2 = self.k2.world_from_frame();
        let t2_inv = t2.checked_inverse().map_err(|e| format!("K2: {e}"))?;
        let k2_from_k1 = t2_inv * t1;
        let p_in_world = (t1 * self.p_in_k1.extend(1.0)).truncate();
        let p_in_k2 = (k2_from_k1 * self.p_in_k1.extend(1.0)).truncate();
        let p_in_camera = Camera2d::look_at(self.eye, self.reference)
            .map(|c| c.to_camera(p_in_world))
            .map_err(|e| e.to_string());
        Ok(CoordinatesResult {
            k2_from_k1,
            p_in_world,
            p_in_k2,
            p_in_camera,
        })
    }
}

fn frame_ui(ui: &mut egui::Ui, name: &str, f: &mut Frame2) {
    ui.label(egui::RichText::new(name).strong());
    ui.horizontal(|ui| {
        let l = ui.label(format!("{name} origin")).id;
        ui.add(egui::DragValue::new(&mut f.origin.x).speed(0.05))
            .labelled_by(l);
        ui.add(egui::DragValue::new(&mut f.origin.y).speed(0.05))
            .labelled_by(l);
    });
    let mut deg = f.angle.to_degrees();
    if ui
        .add(egui::Slider::new(&mut deg, -180.0..=180.0).text(format!("{name} angle °")))
        .changed()
    {
        f.angle = deg.to_radians();
    }
    ui.add(egui::Slider::new(&mut f.scale.x, -3.0..=3.0).text(format!("{name} |x axis|")));
    ui.add(egui::Slider::new(&mut f.scale.y, -3.0..=3.0).text(format!("{name} |y axis|")));
}

fn mat_label(ui: &mut egui::Ui, m: &DMat3) {
    for r in 0..3 {
        let row = m.row(r);
        ui.monospace(format!("{:8.3} {:8.3} {:8.3}", row.x, row.y, row.z));
    }
}

/// The parameter panel.
pub fn coordinates_panel_ui(ui: &mut egui::Ui, s: &mut CoordinatesSettings) {
    ui.heading("Coordinate systems");
    frame_ui(ui, "K1", &mut s.k1);
    frame_ui(ui, "K2", &mut s.k2);
    ui.separator();
    ui.horizontal(|ui| {
        let l = ui.label("p in K1").id;
        ui.add(egui::DragValue::new(&mut s.p_in_k1.x).speed(0.05))
            .labelled_by(l);
        ui.add(egui::DragValue::new(&mut s.p_in_k1.y).speed(0.05))
            .labelled_by(l);
    });
    ui.label("2D camera (Übung 3.5): drag the eye (blue) and reference (yellow) points");
    if ui.button("Reset").clicked() {
        *s = CoordinatesSettings::default();
    }
    ui.separator();
    match s.compute() {
        Ok(r) => {
            ui.label("T2^-1 · T1 (K1 -> K2):");
            mat_label(ui, &r.k2_from_k1);
            ui.monospace(format!(
                "p in world = ({:.3}, {:.3})",
                r.p_in_world.x, r.p_in_world.y
            ));
            ui.monospace(format!(
                "p in K2    = ({:.3}, {:.3})",
                r.p_in_k2.x, r.p_in_k2.y
            ));
            match r.p_in_camera {
                Ok(c) => ui.monospace(format!("p in camera = ({:.3}, {:.3})", c.x, c.y)),
                Err(e) => ui.colored_label(egui::Color32::LIGHT_RED, e),
            };
        }
        Err(e) => {
            ui.colored_label(egui::Color32::LIGHT_RED, e);
        }
    }
}

/// The canvas: both frames with their grids, the point, and the camera.
pub fn coordinates_view(ui: &mut egui::Ui, s: &mut CoordinatesSettings) {
    let (response, painter) =
        ui.allocate_painter(ui.available_size(), egui::Sense::click_and_drag());
    let canvas = Canvas {
        rect: response.rect,
        scale: 50.0,
        center: Vec2::ZERO,
    };
    canvas.grid(&painter);
    let to = |p: DVec2| canvas.to_screen(p.as_vec2());
    for (f, col) in [
        (&s.k1, egui::Color32::from_rgb(230, 90, 80)),
        (&s.k2, egui::Color32::from_rgb(90, 200, 120)),
    ] {
        let t = f.world_from_frame();
        let o = f.origin;
        let x = (t * DVec3::new(1.0, 0.0, 1.0)).truncate();
        let y = (t * DVec3::new(0.0, 1.0, 1.0)).truncate();
        painter.arrow(to(o), to(x) - to(o), egui::Stroke::new(2.5, col));
        painter.arrow(
            to(o),
            to(y) - to(o),
            egui::Stroke::new(2.5, col.gamma_multiply(0.7)),
        );
        // the frame's own grid lines through integer coordinates
        for k in -3..=3 {
            let k = k as f64;
            let a = (t * DVec3::new(k, -3.0, 1.0)).truncate();
            let b = (t * DVec3::new(k, 3.0, 1.0)).truncate();
            painter.line_segment(
                [to(a), to(b)],
                egui::Stroke::new(0.5, col.gamma_multiply(0.35)),
            );
            let a = (t * DVec3::new(-3.0, k, 1.0)).truncate();
            let b = (t * DVec3::new(3.0, k, 1.0)).truncate();
            painter.line_segment(
                [to(a), to(b)],
                egui::Stroke::new(0.5, col.gamma_multiply(0.35)),
            );
        }
    }
    if let Ok(r) = s.compute() {
        painter.circle_filled(to(r.p_in_world), 6.0, egui::Color32::WHITE);
        painter.text(
            to(r.p_in_world) + egui::vec2(8.0, -8.0),
            egui::Align2::LEFT_BOTTOM,
            format!(
                "p: K1 ({:.2}, {:.2}), K2 ({:.2}, {:.2})",
                s.p_in_k1.x, s.p_in_k1.y, r.p_in_k2.x, r.p_in_k2.y
            ),
            egui::FontId::proportional(14.0),
            egui::Color32::WHITE,
        );
    }
    // the 2D camera: eye, view direction and its x axis; drag the handles
    if let Ok(cam) = Camera2d::look_at(s.eye, s.reference) {
        let w = cam.world_from_camera();
        let xc = (w * DVec3::new(1.0, 0.0, 0.0)).truncate();
        let yc = (w * DVec3::new(0.0, 1.0, 0.0)).truncate();
        painter.arrow(
            to(s.eye),
            (to(s.eye + yc) - to(s.eye)) * 1.5,
            egui::Stroke::new(2.0, egui::Color32::LIGHT_BLUE),
        );
        painter.arrow(
            to(s.eye),
            to(s.eye + xc) - to(s.eye),
            egui::Stroke::new(2.0, egui::Color32::from_rgb(120, 140, 255)),
        );
    }
    painter.circle_filled(to(s.eye), 7.0, egui::Color32::LIGHT_BLUE);
    painter.circle_filled(to(s.reference), 6.0, egui::Color32::YELLOW);
    if let Some(pos) = response.interact_pointer_pos()
        && response.dragged()
    {
        let w = canvas.to_world(pos).as_dvec2();
        if (w - s.eye).length() < (w - s.reference).length() {
            s.eye = w;
        } else {
            s.reference = w;
        }
    }
}

/// Scene 2: coordinate systems and the change of basis (Skript 3.1).
#[derive(Default)]
pub struct CoordinatesScene {
    /// The scene's settings.
    pub settings: CoordinatesSettings,
}

impl super::Scene for CoordinatesScene {
    fn name(&self) -> &'static str {
        "coordinates"
    }

    fn title(&self) -> &'static str {
        "2 Coordinate systems"
    }

    fn panel(&mut self, ui: &mut egui::Ui) {
        coordinates_panel_ui(ui, &mut self.settings);
    }

    fn view(&mut self, ui: &mut egui::Ui, _gfx: Option<&crate::gfx::Gfx>) {
        coordinates_view(ui, &mut self.settings);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn k2_coordinates_map_back_to_the_same_world_point() {
        let s = CoordinatesSettings::default();
        let r = s.compute().unwrap();
        let back = (s.k2.world_from_frame() * r.p_in_k2.extend(1.0)).truncate();
        assert!((back - r.p_in_world).length() < 1e-12);
        assert!(r.p_in_camera.is_ok());
        let mut bad = s.clone();
        bad.k2.scale.x = 0.0;
        assert!(bad.compute().is_err());
        bad = s;
        bad.reference = bad.eye;
        assert!(bad.compute().unwrap().p_in_camera.is_err());
    }
}
