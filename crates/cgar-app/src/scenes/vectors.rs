//! Scene 1: two vectors on a canvas and everything the lecture computes from them (Skript 1.1):
//! lengths, dot product, angle, projection of v onto w, the orthogonal vector, the
//! parallelogram area |v × w|.

use cgar_math::vector::{angle, dot, length, orthogonal_2d, project};
use glam::{Vec2, Vec3};

use super::Canvas;

/// Settings and state of the vectors scene.
#[derive(Debug, Clone, PartialEq)]
pub struct VectorsSettings {
    /// The vector v (drag its tip).
    pub v: Vec2,
    /// The vector w (drag its tip).
    pub w: Vec2,
    /// Draw the projection of v onto w.
    pub show_projection: bool,
    /// Draw the vector orthogonal to v.
    pub show_orthogonal: bool,
}

impl Default for VectorsSettings {
    fn default() -> Self {
        Self {
            v: Vec2::new(2.0, 1.0),
            w: Vec2::new(1.0, 2.5),
            show_projection: true,
            show_orthogonal: true,
        }
    }
}

/// The numbers behind the picture.
#[derive(Debug, Clone, PartialEq)]
pub struct VectorFacts {
    /// ‖v‖, ‖w‖.
    pub lengths: (f32, f32),
    /// v · w.
    pub dot: f32,
    /// The angle in degrees, if both are non-zero.
    pub angle_deg: Option<f32>,
    /// The projection of v onto w, if w ≠ 0.
    pub projection: Option<Vec2>,
    /// (−v_y, v_x).
    pub orthogonal: Vec2,
    /// ‖v × w‖ (v, w in the z = 0 plane).
    pub area: f32,
}

impl VectorsSettings {
    /// Everything computed through cgar-math.
    pub fn facts(&self) -> VectorFacts {
        let cross = cgar_math::vector::cross(self.v.extend(0.0), self.w.extend(0.0));
        VectorFacts {
            lengths: (length(self.v), length(self.w)),
            dot: dot(self.v, self.w),
            angle_deg: angle(self.v, self.w).ok().map(f32::to_degrees),
            projection: project(self.v, self.w).ok().map(|p| p.vector),
            orthogonal: orthogonal_2d(self.v),
            area: length::<Vec3>(cross),
        }
    }
}

/// The parameter panel.
pub fn vectors_panel_ui(ui: &mut egui::Ui, s: &mut VectorsSettings) {
    ui.heading("Vectors (Skript 1.1)");
    ui.label("Drag the tips of v (orange) and w (blue).");
    ui.horizontal(|ui| {
        let l = ui.label("v").id;
        ui.add(egui::DragValue::new(&mut s.v.x).speed(0.05))
            .labelled_by(l);
        ui.add(egui::DragValue::new(&mut s.v.y).speed(0.05))
            .labelled_by(l);
    });
    ui.horizontal(|ui| {
        let l = ui.label("w").id;
        ui.add(egui::DragValue::new(&mut s.w.x).speed(0.05))
            .labelled_by(l);
        ui.add(egui::DragValue::new(&mut s.w.y).speed(0.05))
            .labelled_by(l);
    });
    ui.checkbox(&mut s.show_projection, "projection of v onto w");
    ui.checkbox(&mut s.show_orthogonal, "orthogonal to v");
    ui.separator();
    let f = s.facts();
    ui.monospace(format!(
        "|v| = {:.3}   |w| = {:.3}",
        f.lengths.0, f.lengths.1
    ));
    ui.monospace(format!("v·w = {:.3}", f.dot));
    ui.monospace(match f.angle_deg {
        Some(a) => format!("angle = {a:.2}°"),
        None => "angle undefined (zero vector)".into(),
    });
    if let Some(p) = f.projection {
        ui.monospace(format!("proj_w v = ({:.3}, {:.3})", p.x, p.y));
    }
    ui.monospace(format!("|v × w| = {:.3} (parallelogram)", f.area));
}

/// The canvas.
pub fn vectors_view(ui: &mut egui::Ui, s: &mut VectorsSettings) {
    let (response, painter) = ui.allocate_painter(ui.available_size(), egui::Sense::drag());
    let canvas = Canvas {
        rect: response.rect,
        scale: 60.0,
        center: Vec2::new(1.0, 1.0),
    };
    canvas.grid(&painter);
    if let Some(p) = response
        .interact_pointer_pos()
        .filter(|_| response.dragged())
    {
        let q = canvas.to_world(p);
        if (q - s.v).length() < (q - s.w).length() {
            s.v = q
        } else {
            s.w = q
        }
    }
    let o = canvas.to_screen(Vec2::ZERO);
    let f = s.facts();
    // the parallelogram
    let quad = [Vec2::ZERO, s.v, s.v + s.w, s.w].map(|p| canvas.to_screen(p));
    painter.add(egui::Shape::convex_polygon(
        quad.to_vec(),
        egui::Color32::from_rgba_unmultiplied(120, 120, 200, 30),
        egui::Stroke::NONE,
    ));
    let arrow = |v: Vec2, color: egui::Color32| {
        painter.arrow(o, canvas.to_screen(v) - o, egui::Stroke::new(3.0, color))
    };
    arrow(s.v, egui::Color32::from_rgb(240, 150, 60));
    arrow(s.w, egui::Color32::from_rgb(90, 150, 240));
    if let Some(p) = f.projection.filter(|_| s.show_projection) {
        arrow(p, egui::Color32::from_rgb(240, 220, 90));
        painter.line_segment(
            [canvas.to_screen(s.v), canvas.to_screen(p)],
            egui::Stroke::new(1.0, egui::Color32::GRAY),
        );
    }
    if s.show_orthogonal {
        arrow(f.orthogonal, egui::Color32::from_rgb(120, 220, 120));
    }
}

/// Scene 1: vectors (Skript 1.1).
#[derive(Default)]
pub struct VectorsScene {
    /// The scene's settings.
    pub settings: VectorsSettings,
}

impl super::Scene for VectorsScene {
    fn name(&self) -> &'static str {
        "vectors"
    }

    fn title(&self) -> &'static str {
        "1 Vectors and matrices"
    }

    fn panel(&mut self, ui: &mut egui::Ui) {
        vectors_panel_ui(ui, &mut self.settings);
    }

    fn view(&mut self, ui: &mut egui::Ui, _gfx: Option<&crate::gfx::Gfx>) {
        vectors_view(ui, &mut self.settings);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn facts_follow_the_lecture() {
        let s = VectorsSettings {
            v: Vec2::new(2.0, 0.0),
            w: Vec2::new(0.0, 1.0),
            ..Default::default()
        };
        let f = s.facts();
        assert_eq!(f.dot, 0.0);
        assert!((f.angle_deg.unwrap() - 90.0).abs() < 1e-4);
        assert_eq!(f.area, 2.0);
        assert_eq!(f.orthogonal, Vec2::new(0.0, 2.0));
        let zero = VectorsSettings {
            w: Vec2::ZERO,
            ..Default::default()
        };
        assert!(zero.facts().angle_deg.is_none() && zero.facts().projection.is_none());
    }
}
