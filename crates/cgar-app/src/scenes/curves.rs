//! Scene 5: curves from control points with a choice of basis (Skript 4.1), and the basis
//! functions plotted.

use cgar_math::curves::{Bezier, CatmullRom, UniformBSpline, bernstein};
use glam::Vec2;

use super::Canvas;

/// Which curve.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CurveKind {
    /// Bézier (Bernstein basis), de Casteljau evaluation.
    Bezier,
    /// Catmull-Rom through the points.
    CatmullRom,
    /// Uniform cubic B-spline.
    BSpline,
}

/// Settings of the curves scene.
#[derive(Debug, Clone, PartialEq)]
pub struct CurvesSettings {
    /// Control points (drag them).
    pub points: Vec<Vec2>,
    /// The curve type.
    pub kind: CurveKind,
    /// Samples along the curve.
    pub samples: usize,
}

impl Default for CurvesSettings {
    fn default() -> Self {
        Self {
            points: vec![
                Vec2::new(-3.0, -1.0),
                Vec2::new(-1.5, 2.0),
                Vec2::new(0.5, -1.5),
                Vec2::new(2.0, 1.5),
                Vec2::new(3.5, -0.5),
            ],
            kind: CurveKind::Bezier,
            samples: 200,
        }
    }
}

impl CurvesSettings {
    /// The sampled curve, or the reason there is none.
    pub fn polyline(&self) -> Result<Vec<Vec2>, String> {
        let n = self.samples.max(2);
        let pts = self.points.clone();
        let res: Result<Vec<Vec2>, cgar_math::MathError> = match self.kind {
            CurveKind::Bezier => {
                let c = Bezier::new(pts).map_err(|e| e.to_string())?;
                (0..n).map(|i| c.eval(i as f32 / (n - 1) as f32)).collect()
            }
            CurveKind::CatmullRom => {
                let c = CatmullRom::new(pts).map_err(|e| e.to_string())?;
                (0..n)
                    .map(|i| c.eval(c.max_parameter() * i as f32 / (n - 1) as f32))
                    .collect()
            }
            CurveKind::BSpline => {
                let c = UniformBSpline::new(pts).map_err(|e| e.to_string())?;
                (0..n)
                    .map(|i| c.eval(c.max_parameter() * i as f32 / (n - 1) as f32))
                    .collect()
            }
        };
        res.map_err(|e| e.to_string())
    }
}

/// The parameter panel.
pub fn curves_panel_ui(ui: &mut egui::Ui, s: &mut CurvesSettings) {
    ui.heading("Curves (Skript 4.1)");
    ui.label("f(λ) = Σ v_i · b_i(λ). Drag the control points.");
    ui.radio_value(&mut s.kind, CurveKind::Bezier, "Bézier (Bernstein)");
    ui.radio_value(&mut s.kind, CurveKind::CatmullRom, "Catmull-Rom");
    ui.radio_value(&mut s.kind, CurveKind::BSpline, "uniform cubic B-spline");
    ui.add(egui::Slider::new(&mut s.samples, 2..=500).text("samples"));
    ui.horizontal(|ui| {
        if ui.button("add point").clicked() {
            let last = s.points.last().copied().unwrap_or(Vec2::ZERO);
            s.points.push(last + Vec2::new(0.7, 0.3));
        }
        if ui.button("remove point").clicked() && s.points.len() > 2 {
            s.points.pop();
        }
    });
    if s.kind == CurveKind::Bezier {
        ui.label("Bernstein basis functions:");
        let (resp, painter) = ui.allocate_painter(
            egui::vec2(ui.available_width(), 100.0),
            egui::Sense::hover(),
        );
        let r = resp.rect;
        let n = s.points.len().saturating_sub(1);
        for i in 0..=n {
            let hue = i as f32 / (n + 1) as f32;
            let color: egui::Color32 = egui::ecolor::Hsva::new(hue, 0.7, 0.9, 1.0).into();
            let pts: Vec<egui::Pos2> = (0..=60)
                .map(|k| {
                    let l = k as f32 / 60.0;
                    egui::pos2(
                        r.left() + l * r.width(),
                        r.bottom() - bernstein(n, i, l) * r.height(),
                    )
                })
                .collect();
            painter.add(egui::Shape::line(pts, egui::Stroke::new(1.5, color)));
        }
    }
}

/// The canvas.
pub fn curves_view(ui: &mut egui::Ui, s: &mut CurvesSettings) {
    let (response, painter) = ui.allocate_painter(ui.available_size(), egui::Sense::drag());
    let canvas = Canvas {
        rect: response.rect,
        scale: 70.0,
        center: Vec2::ZERO,
    };
    canvas.grid(&painter);
    if let Some(p) = response
        .interact_pointer_pos()
        .filter(|_| response.dragged())
    {
        let q = canvas.to_world(p);
        if let Some(nearest) = s
            .points
            .iter_mut()
            .min_by(|a, b| (**a - q).length().total_cmp(&(**b - q).length()))
        {
            *nearest = q;
        }
    }
    let poly: Vec<egui::Pos2> = s.points.iter().map(|p| canvas.to_screen(*p)).collect();
    painter.add(egui::Shape::line(
        poly.clone(),
        egui::Stroke::new(1.0, egui::Color32::from_gray(130)),
    ));
    for p in &poly {
        painter.circle_filled(*p, 5.0, egui::Color32::WHITE);
    }
    match s.polyline() {
        Ok(curve) => {
            let pts = curve.iter().map(|p| canvas.to_screen(*p)).collect();
            painter.add(egui::Shape::line(
                pts,
                egui::Stroke::new(2.5, egui::Color32::from_rgb(250, 160, 60)),
            ));
        }
        Err(e) => {
            painter.text(
                response.rect.center(),
                egui::Align2::CENTER_CENTER,
                e,
                egui::FontId::proportional(16.0),
                egui::Color32::LIGHT_RED,
            );
        }
    }
}

/// Scene 5: curves and their basis functions (Skript 4.1).
#[derive(Default)]
pub struct CurvesScene {
    /// The scene's settings.
    pub settings: CurvesSettings,
}

impl super::Scene for CurvesScene {
    fn name(&self) -> &'static str {
        "curves"
    }

    fn title(&self) -> &'static str {
        "5 Curves"
    }

    fn panel(&mut self, ui: &mut egui::Ui) {
        curves_panel_ui(ui, &mut self.settings);
    }

    fn view(&mut self, ui: &mut egui::Ui, _gfx: Option<&crate::gfx::Gfx>) {
        curves_view(ui, &mut self.settings);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn curves_start_and_end_where_they_should() {
        let s = CurvesSettings::default();
        let b = s.polyline().unwrap();
        assert!(
            (b[0] - s.points[0]).length() < 1e-5 && (b[b.len() - 1] - s.points[4]).length() < 1e-5
        );
        let cr = CurvesSettings {
            kind: CurveKind::CatmullRom,
            ..CurvesSettings::default()
        }
        .polyline()
        .unwrap();
        assert!((cr[cr.len() - 1] - s.points[4]).length() < 1e-5);
        let too_few = CurvesSettings {
            kind: CurveKind::BSpline,
            points: vec![Vec2::ZERO; 3],
            ..CurvesSettings::default()
        };
        assert!(too_few.polyline().is_err());
    }
}
