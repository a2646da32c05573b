//! Scene 4: curves as f(λ) = Σ v⃗ᵢ·bᵢ(λ) (Skript 4.1): the lecture's linear basis and Übung
//! 4.1's basis (1 − λ², λ²) between two points, then Bézier, Hermite, Catmull-Rom and B-spline
//! curves from control points; a λ slider with f(λ) and every basis function plotted and
//! evaluated at λ.

use crate::error::AppError;
use cgar_math::curves::{
    Bezier, CatmullRom, CubicHermite, FnBasis, LinearBasis, UniformBSpline, interpolate,
};
use glam::Vec2;

use super::SceneInfo;
use super::{Canvas, Check, Preset, fmt2};

/// Which curve.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum CurveKind {
    /// The lecture's linear basis b₀ = 1 − λ, b₁ = λ between the first two points.
    Linear,
    /// Übung 4.1's basis b₀ = 1 − λ², b₁ = λ² between the first two points.
    Squared,
    /// Bézier (Bernstein basis), de Casteljau evaluation.
    Bezier,
    /// One cubic Hermite segment P₀ → P₃ with tangents m₀ = P₁ − P₀, m₁ = P₃ − P₂.
    Hermite,
    /// Catmull-Rom through the points.
    CatmullRom,
    /// Uniform cubic B-spline.
    BSpline,
}

impl CurveKind {
    /// Every kind, in the panel's order, with its name.
    pub const ALL: [(CurveKind, &'static str); 6] = [
        (CurveKind::Linear, "linear basis (Skript 4.1)"),
        (CurveKind::Squared, "basis 1 − λ², λ² (Übung 4.1)"),
        (CurveKind::Bezier, "Bézier (Bernstein)"),
        (CurveKind::Hermite, "cubic Hermite"),
        (CurveKind::CatmullRom, "Catmull-Rom"),
        (CurveKind::BSpline, "uniform cubic B-spline"),
    ];
}

/// Settings of the curves scene.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CurvesSettings {
    /// Control points (drag them).
    pub points: Vec<Vec2>,
    /// The curve type.
    pub kind: CurveKind,
    /// Samples along the curve.
    pub samples: usize,
    /// The parameter λ where f and the basis functions are evaluated, as a fraction 0..1 of
    /// the curve's parameter range.
    pub lambda: f32,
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
            lambda: 0.5,
        }
    }
}

/// Evaluates the curve of `kind` over `points` at parameter `u` (in the curve's own range).
fn eval(kind: CurveKind, points: &[Vec2], u: f32) -> Result<Vec2, AppError> {
    let two = || -> Result<&[Vec2], AppError> {
        points
            .get(..2)
            .ok_or(AppError::setting("the basis needs two points v₀, v₁"))
    };
    let e = |r: Result<Vec2, cgar_math::MathError>| r.map_err(AppError::from);
    match kind {
        CurveKind::Linear => e(interpolate(two()?, &LinearBasis, u)),
        CurveKind::Squared => {
            let basis = FnBasis::new(vec![
                Box::new(|l: f32| 1.0 - l * l),
                Box::new(|l: f32| l * l),
            ]);
            e(interpolate(two()?, &basis, u))
        }
        CurveKind::Bezier => e(Bezier::new(points.to_vec()).and_then(|c| c.eval(u))),
        CurveKind::Hermite => {
            let [p0, p1, p2, p3] = points
                .get(..4)
                .and_then(|p| <[Vec2; 4]>::try_from(p).ok())
                .ok_or(AppError::setting("a Hermite segment needs four points"))?;
            e(CubicHermite {
                p0,
                m0: p1 - p0,
                p1: p3,
                m1: p3 - p2,
            }
            .eval(u))
        }
        CurveKind::CatmullRom => e(CatmullRom::new(points.to_vec()).and_then(|c| c.eval(u))),
        CurveKind::BSpline => e(UniformBSpline::new(points.to_vec()).and_then(|c| c.eval(u))),
    }
}

impl CurvesSettings {
    /// The number of points the curve uses.
    pub fn used_points(&self) -> usize {
        match self.kind {
            CurveKind::Linear | CurveKind::Squared => 2.min(self.points.len()),
            CurveKind::Hermite => 4.min(self.points.len()),
            _ => self.points.len(),
        }
    }

    /// The curve's parameter range [0, max].
    pub fn max_parameter(&self) -> f32 {
        let pts = self.points.clone();
        match self.kind {
            CurveKind::CatmullRom => CatmullRom::new(pts).map_or(1.0, |c| c.max_parameter()),
            CurveKind::BSpline => UniformBSpline::new(pts).map_or(1.0, |c| c.max_parameter()),
            _ => 1.0,
        }
    }

    /// f at parameter u.
    pub fn eval(&self, u: f32) -> Result<Vec2, AppError> {
        eval(self.kind, &self.points, u)
    }

    /// The basis functions at u: bᵢ(u) is the curve through the impulse control points
    /// (δᵢⱼ, 0), so f(u) = Σ Pᵢ·bᵢ(u) holds by construction of a linear curve (Skript 4.1).
    pub fn basis(&self, u: f32) -> Result<Vec<f32>, AppError> {
        let n = self.used_points();
        (0..n)
            .map(|i| {
                let mut impulse = vec![Vec2::ZERO; self.points.len()];
                impulse[i] = Vec2::X;
                eval(self.kind, &impulse, u).map(|p| p.x)
            })
            .collect()
    }

    /// The sampled curve, or the reason there is none.
    pub fn polyline(&self) -> Result<Vec<Vec2>, AppError> {
        let n = self.samples.max(2);
        let max = self.max_parameter();
        (0..n)
            .map(|i| self.eval(max * i as f32 / (n - 1) as f32))
            .collect()
    }

    /// The panel's numbers at the slider's λ.
    pub fn checks(&self) -> Vec<Check> {
        let u = self.lambda * self.max_parameter();
        let mut rows = vec![Check::new("λ", format!("{u:.3}"))];
        match (self.eval(u), self.basis(u)) {
            (Ok(f), Ok(b)) => {
                rows.push(Check::new("f(λ)", fmt2(f.as_dvec2())));
                for (i, w) in b.iter().enumerate() {
                    rows.push(Check::new(
                        BASIS_NAMES[i.min(BASIS_NAMES.len() - 1)],
                        format!("{w:.4}"),
                    ));
                }
                rows.push(Check::new(
                    "Σ b_i(λ)",
                    format!("{:.4}", b.iter().sum::<f32>()),
                ));
            }
            (Err(e), _) | (_, Err(e)) => rows.push(Check::new("f(λ)", e.to_string())),
        }
        rows
    }
}

const BASIS_NAMES: [&str; 11] = [
    "b0(λ)", "b1(λ)", "b2(λ)", "b3(λ)", "b4(λ)", "b5(λ)", "b6(λ)", "b7(λ)", "b8(λ)", "b9(λ)",
    "b10+(λ)",
];

/// Scene 4: curves and their basis functions (Skript 4.1).
#[derive(Default)]
pub struct CurvesScene {
    /// The scene's settings.
    pub settings: CurvesSettings,
}

impl super::SceneData for CurvesScene {
    super::settings_field!(CurvesSettings);
    const INFO: &'static SceneInfo = &SceneInfo::new("curves", "4 Curves")
        .section("Skript 4.1, Übung 4.1")
        .exercises(&["4.1"]);
    const PRESETS: &'static [(Preset, super::PresetFn<Self>)] = &[
        (super::LECTURE, |s| {
            s.settings = CurvesSettings::example(CurveKind::Linear)
        }),
        (Preset::new("4.1", "Übung 4.1"), |s| {
            s.settings = CurvesSettings::example(CurveKind::Squared)
        }),
    ];
    // the main control: the number of samples.
    #[cfg(test)]
    const MAIN_CONTROL: super::MainControl<Self> =
        super::MainControl::<Self>::slider("samples", 42.0, |s| s.settings.samples == 42);
    #[cfg(test)]
    fn shows(preset: &str) -> Option<Vec<String>> {
        Some(match preset {
            // Skript 4.1: the mean at λ = ½; Übung 4.1: ¾v₀ + ¼v₁ for v = (−2, −1), (2, 1)
            "lecture" => vec![
                "f(λ) = (0.000, 0.000)".into(),
                "b0(λ) = 0.5000".into(),
                "b1(λ) = 0.5000".into(),
            ],
            "4.1" => vec![
                "f(λ) = (-1.000, -0.500)".into(),
                "b0(λ) = 0.7500".into(),
                "b1(λ) = 0.2500".into(),
            ],
            _ => return None,
        })
    }
}

impl CurvesSettings {
    /// The lecture's two points (−2, −1) and (2, 1) under the basis `kind`.
    fn example(kind: CurveKind) -> Self {
        Self {
            points: vec![Vec2::new(-2.0, -1.0), Vec2::new(2.0, 1.0)],
            kind,
            samples: 200,
            lambda: 0.5,
        }
    }
}

impl super::Scene for CurvesScene {
    fn panel(&mut self, ui: &mut egui::Ui) {
        let s = &mut self.settings;
        ui.heading("Curves (Skript 4.1)");
        ui.label("f(λ) = Σ v_i · b_i(λ). Drag the control points.");
        for (kind, name) in CurveKind::ALL {
            ui.radio_value(&mut s.kind, kind, name)
                .on_hover_text(format!("the curve through the control points: {name}"));
        }
        ui.add(egui::Slider::new(&mut s.lambda, 0.0..=1.0).text("λ (of the range)"))
            .on_hover_text(crate::scenes::range_tip(
                "curve parameter as a fraction of its range: where the marked point sits",
                0.0..=1.0,
            ));
        ui.add(egui::Slider::new(&mut s.samples, 2..=500).text("samples"))
            .on_hover_text(crate::scenes::range_tip(
                "points the curve is drawn with",
                2..=500,
            ));
        ui.horizontal(|ui| {
            if ui
                .button("add point")
                .on_hover_text("append a control point after the last one")
                .clicked()
            {
                let last = s.points.last().copied().unwrap_or(Vec2::ZERO);
                s.points.push(last + Vec2::new(0.7, 0.3));
            }
            if ui
                .button("remove point")
                .on_hover_text("drop the last control point")
                .clicked()
                && s.points.len() > 2
            {
                s.points.pop();
            }
        });
        let used = s.used_points();
        if used < s.points.len() {
            ui.label(format!("This basis uses the first {used} points."));
        }
        ui.separator();
        super::checks_ui(ui, "Computed by cgar-math", &s.checks());
        ui.label("Basis functions b_i over the range (the line marks λ):");
        let (resp, painter) = ui.allocate_painter(
            egui::vec2(ui.available_width(), 110.0),
            egui::Sense::hover(),
        );
        let r = resp.rect.shrink(4.0);
        painter.rect_stroke(
            resp.rect,
            0.0,
            egui::Stroke::new(1.0, egui::Color32::from_gray(70)),
            egui::StrokeKind::Inside,
        );
        let max = s.max_parameter();
        // plotted between −0.25 and 1.25 (Hermite and λ² weights leave 0..1)
        let y = |w: f32| r.bottom() - (w + 0.25) / 1.5 * r.height();
        // every basis function at 81 parameters, each sample evaluated once for all of them
        let samples: Vec<(f32, Vec<f32>)> = (0..=80)
            .filter_map(|k| {
                let l = k as f32 / 80.0;
                Some((l, s.basis(l * max).ok()?))
            })
            .collect();
        for i in 0..used {
            let hue = i as f32 / used.max(1) as f32;
            let color: egui::Color32 = egui::ecolor::Hsva::new(hue, 0.7, 0.9, 1.0).into();
            let pts: Vec<egui::Pos2> = samples
                .iter()
                .filter_map(|(l, b)| Some(egui::pos2(r.left() + l * r.width(), y(*b.get(i)?))))
                .collect();
            painter.add(egui::Shape::line(pts, egui::Stroke::new(1.5, color)));
        }
        let x = r.left() + s.lambda * r.width();
        painter.line_segment(
            [egui::pos2(x, r.top()), egui::pos2(x, r.bottom())],
            egui::Stroke::new(1.0, egui::Color32::WHITE),
        );
    }

    fn view(&mut self, ui: &mut egui::Ui, _gfx: Option<&crate::gfx::Gfx>) {
        let s = &mut self.settings;
        let (response, painter, canvas) =
            Canvas::allocate(ui, 70.0, Vec2::ZERO, egui::Sense::drag());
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
        if let Ok(f) = s.eval(s.lambda * s.max_parameter()) {
            painter.circle_filled(
                canvas.to_screen(f),
                6.0,
                egui::Color32::from_rgb(240, 220, 90),
            );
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

    /// Skript 4.1: at λ = ½ the linear basis gives the mean (v₀ + v₁)/2; Übung 4.1's basis
    /// gives ¾v₀ + ¼v₁ (b₀ = 1 − ¼, b₁ = ¼).
    #[test]
    fn the_lecture_bases_at_one_half() {
        let mut s = CurvesScene::default();
        use super::super::SceneMeta;
        s.load_preset("lecture");
        let (v0, v1) = (s.settings.points[0], s.settings.points[1]);
        assert!((s.settings.eval(0.5).unwrap() - (v0 + v1) / 2.0).length() < 1e-6);
        assert_eq!(s.settings.basis(0.5).unwrap(), vec![0.5, 0.5]);
        s.load_preset("4.1");
        assert!((s.settings.eval(0.5).unwrap() - (0.75 * v0 + 0.25 * v1)).length() < 1e-6);
        assert_eq!(s.settings.basis(0.5).unwrap(), vec![0.75, 0.25]);
    }

    /// The impulse basis agrees with closed forms: Bernstein B₁,₂(λ) = 2λ(1 − λ) for three
    /// points, the Hermite h₀₀ + h₁₀·(−1) weight of P₀, and f = Σ Pᵢ bᵢ for every kind.
    #[test]
    fn basis_functions_match_closed_forms_and_sum_to_the_curve() {
        let mut s = CurvesSettings {
            points: vec![Vec2::ZERO, Vec2::new(1.0, 2.0), Vec2::new(3.0, 0.0)],
            ..CurvesSettings::default()
        };
        let b = s.basis(0.3).unwrap();
        assert!((b[1] - 2.0 * 0.3 * 0.7).abs() < 1e-6);
        s.points.push(Vec2::new(4.0, 1.0));
        s.kind = CurveKind::Hermite;
        let l: f32 = 0.3;
        let (h00, h10) = (
            2.0 * l.powi(3) - 3.0 * l * l + 1.0,
            l.powi(3) - 2.0 * l * l + l,
        );
        // P₀ enters through p₀ (h₀₀) and m₀ = P₁ − P₀ (−h₁₀)
        assert!((s.basis(l).unwrap()[0] - (h00 - h10)).abs() < 1e-6);
        s.points.push(Vec2::new(5.0, -1.0));
        for (kind, _) in CurveKind::ALL {
            s.kind = kind;
            let u = 0.37 * s.max_parameter();
            let f = s.eval(u).unwrap();
            let b = s.basis(u).unwrap();
            let sum: Vec2 = s.points.iter().zip(&b).map(|(p, w)| *p * *w).sum();
            assert!((f - sum).length() < 1e-5, "{kind:?}: {f} vs {sum}");
            assert!(
                (b.iter().sum::<f32>() - 1.0).abs() < 1e-5,
                "{kind:?}: partition of unity"
            );
        }
    }
}
