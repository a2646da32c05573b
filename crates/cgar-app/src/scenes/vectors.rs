//! Scene 1: two vectors on a canvas and everything the lecture computes from them (Skript 1.1):
//! lengths, unit vectors, dot product, angle, projection of v onto w, a perpendicular vector,
//! the cross product and both areas, |v × w| (parallelogram) and ½|v × w| (triangle).

use cgar_math::vector::{angle, dot, length, orthogonal_2d, project};
use glam::{Vec2, Vec3};

use super::SceneInfo;
use super::{Canvas, Check, Preset, fmt2, fmt3};

/// Settings and state of the vectors scene.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct VectorsSettings {
    /// The vector v (drag its tip).
    pub v: Vec2,
    /// The vector w (drag its tip).
    pub w: Vec2,
    /// Draw the projection of v onto w.
    pub show_projection: bool,
    /// Draw the vector orthogonal to v.
    pub show_orthogonal: bool,
    /// The factor λ of the scaled vector λ·v (Skript 1.1.3; default 2, as in Abbildung 1.3).
    pub scale: f32,
}

impl Default for VectorsSettings {
    fn default() -> Self {
        Self {
            v: Vec2::new(2.0, 1.0),
            w: Vec2::new(1.0, 2.5),
            show_projection: true,
            show_orthogonal: true,
            scale: 2.0,
        }
    }
}

/// The numbers behind the picture.
#[derive(Debug, Clone, PartialEq)]
pub struct VectorFacts {
    /// ‖v‖, ‖w‖.
    pub lengths: (f32, f32),
    /// λ·v (Skript 1.1.3, Übung 1.3).
    pub scaled: Vec2,
    /// v − w: the difference of two position vectors is a direction vector, from w's tip to
    /// v's (Übung 1.2).
    pub difference: Vec2,
    /// v · w.
    pub dot: f32,
    /// The angle in degrees, if both are non-zero.
    pub angle_deg: Option<f32>,
    /// The projection of v onto w, if w ≠ 0.
    pub projection: Option<Vec2>,
    /// How far v's tip is from the line along w, ‖v − proj_w v‖ (Übung 1.6 with v = Q − P), if
    /// w ≠ 0.
    pub distance: Option<f32>,
    /// (−v_y, v_x).
    pub orthogonal: Vec2,
    /// v / ‖v‖, if v ≠ 0 (Übung 1.1).
    pub unit_v: Option<Vec2>,
    /// v × w with v, w in the z = 0 plane (Skript 1.1.6).
    pub cross: Vec3,
    /// ‖v × w‖ (parallelogram).
    pub area: f32,
    /// ½‖v × w‖ (the triangle between v and w, Übung 1.9).
    pub triangle_area: f32,
}

impl VectorsSettings {
    /// Everything computed through cgar-math.
    pub fn facts(&self) -> VectorFacts {
        let (v3, w3) = (self.v.extend(0.0), self.w.extend(0.0));
        let cross = cgar_math::vector::cross(v3, w3);
        VectorFacts {
            unit_v: cgar_math::vector::normalize(self.v).ok(),
            cross,
            triangle_area: cgar_math::vector::triangle_area(v3, w3),
            lengths: (length(self.v), length(self.w)),
            scaled: self.scale * self.v,
            difference: self.v - self.w,
            dot: dot(self.v, self.w),
            angle_deg: angle(self.v, self.w).ok().map(f32::to_degrees),
            projection: project(self.v, self.w).ok().map(|p| p.vector),
            distance: project(self.v, self.w)
                .ok()
                .map(|p| length(self.v - p.vector)),
            orthogonal: orthogonal_2d(self.v),
            area: length::<Vec3>(cross),
        }
    }
}

/// The panel's numbers (Skript 1.1.2–1.1.6).
pub fn checks(f: &VectorFacts) -> Vec<Check> {
    let f2 = |v: Vec2| fmt2(v.as_dvec2());
    vec![
        Check::new("|v|", format!("{:.3}", f.lengths.0)),
        Check::new("|w|", format!("{:.3}", f.lengths.1)),
        Check::new("v/|v|", f.unit_v.map_or("undefined (v = 0)".into(), f2)),
        Check::new("λ·v", f2(f.scaled)),
        Check::new("v − w (a direction, from w's tip to v's)", f2(f.difference)),
        Check::new("v·w", format!("{:.3}", f.dot)),
        Check::new(
            "angle",
            f.angle_deg
                .map_or("undefined (zero vector)".into(), |a| format!("{a:.2}°")),
        ),
        Check::new(
            "proj_w v",
            f.projection.map_or("undefined (w = 0)".into(), f2),
        ),
        Check::new(
            "|v − proj_w v| (v's tip to the line along w)",
            f.distance
                .map_or("undefined (w = 0)".into(), |d| format!("{d:.3}")),
        ),
        Check::new("v perpendicular (−v_y, v_x)", f2(f.orthogonal)),
        Check::new("v × w", fmt3(f.cross)),
        Check::new("parallelogram |v × w|", format!("{:.3}", f.area)),
        Check::new("triangle ½|v × w|", format!("{:.3}", f.triangle_area)),
    ]
}

/// Scene 1: vectors (Skript 1.1).
#[derive(Default)]
pub struct VectorsScene {
    /// The scene's settings.
    pub settings: VectorsSettings,
}

impl super::SceneData for VectorsScene {
    super::settings_field!(VectorsSettings);
    const INFO: &'static SceneInfo = &SceneInfo::new("vectors", "1 Vectors")
        .section("Skript 1.1.2–1.1.6, Übungen 1.1–1.9")
        .exercises(&[
            "1.1", "1.2", "1.3", "1.4", "1.5", "1.6", "1.7", "1.8", "1.9",
        ]);
    // Übungen 1.3, 1.4 and 1.7 use (−1, 2); 1.4 pairs it with (2, 1)
    const PRESETS: &'static [(Preset, super::PresetFn<Self>)] = &[
        (super::LECTURE, |s| {
            s.set(Vec2::new(-1.0, 2.0), Vec2::new(2.0, 1.0))
        }),
        (Preset::new("1.5", "Übung 1.5"), |s| {
            s.set(Vec2::new(2.0, 0.0), Vec2::new(0.0, 1.0))
        }),
        (Preset::new("1.1", "Übung 1.1"), |s| {
            s.set(Vec2::new(1.0, 1.0), Vec2::new(1.0, 0.0))
        }),
        // Übung 1.2: two position vectors, P = (3, 2) and Q = (1, 1); P − Q is a direction
        (Preset::new("1.2", "Übung 1.2"), |s| {
            s.set(Vec2::new(3.0, 2.0), Vec2::new(1.0, 1.0))
        }),
        // Übung 1.3: (−1, 2) scaled by 1.5
        (Preset::new("1.3", "Übung 1.3"), |s| {
            s.set(Vec2::new(-1.0, 2.0), Vec2::new(2.0, 1.0));
            s.settings.scale = 1.5;
        }),
        // Übung 1.6: v = Q − P = (2, 4) − (1, 1), w = the line's direction (4, 1)
        (Preset::new("1.6", "Übung 1.6"), |s| {
            s.set(Vec2::new(1.0, 3.0), Vec2::new(4.0, 1.0))
        }),
    ];
    // the main control: the projection's checkbox, clicked off.
    #[cfg(test)]
    const MAIN_CONTROL: super::MainControl<Self> =
        super::MainControl::<Self>::click("projection of v onto w", |s| {
            !s.settings.show_projection
        });
    #[cfg(test)]
    fn shows(preset: &str) -> Option<Vec<String>> {
        Some(match preset {
            // (−1, 2)·(2, 1) = 0; (−1, 2) × (2, 1) = (0, 0, −1·1 − 2·2)
            "lecture" => vec![
                "v·w = 0.000".into(),
                "angle = 90.00°".into(),
                "v × w = (0.000, 0.000, -5.000)".into(),
                "parallelogram |v × w| = 5.000".into(),
                "triangle ½|v × w| = 2.500".into(),
                format!(
                    "v/|v| = ({:.3}, {:.3})",
                    -1.0 / 5f64.sqrt(),
                    2.0 / 5f64.sqrt()
                ),
            ],
            // Übung 1.5: (2, 0) and (0, 1) are perpendicular
            "1.5" => vec!["angle = 90.00°".into(), "|v| = 2.000".into()],
            // Übung 1.2: (3, 2) − (1, 1) = (2, 1), the arrow from (1, 1) to (3, 2)
            "1.2" => vec!["v − w (a direction, from w's tip to v's) = (2.000, 1.000)".into()],
            // Übung 1.3: 1.5·(−1, 2) = (−1.5, 3)
            "1.3" => vec!["λ·v = (-1.500, 3.000)".into()],
            // Übung 1.1: (1, 1)/√2, √½ = 0.70711
            "1.1" => vec!["v/|v| = (0.707, 0.707)".into()],
            // Übung 1.6: v·w = 4 + 3 = 7, proj = (7/17)(4, 1); the tip's distance |v × w|/|w|
            // = |1·1 − 3·4|/√17 = 11/√17
            "1.6" => vec![
                format!("proj_w v = ({:.3}, {:.3})", 28.0 / 17.0, 7.0 / 17.0),
                format!(
                    "|v − proj_w v| (v's tip to the line along w) = {:.3}",
                    11.0 / 17f64.sqrt()
                ),
            ],
            _ => return None,
        })
    }
}

impl VectorsScene {
    /// The default view of the vectors `v` and `w`.
    fn set(&mut self, v: Vec2, w: Vec2) {
        self.settings = VectorsSettings {
            v,
            w,
            ..VectorsSettings::default()
        };
    }
}

impl super::Scene for VectorsScene {
    fn panel(&mut self, ui: &mut egui::Ui) {
        let s = &mut self.settings;
        ui.heading("Vectors (Skript 1.1)");
        ui.label("Drag the tips of v (orange) and w (blue).");
        super::values_row(ui, "v", [&mut s.v.x, &mut s.v.y], 0.05);
        super::values_row(ui, "w", [&mut s.w.x, &mut s.w.y], 0.05);
        ui.add(egui::Slider::new(&mut s.scale, -3.0..=3.0).text("λ (scales v)"))
            .on_hover_text(crate::scenes::range_tip(
                "the scalar λ that multiplies v",
                -3.0..=3.0,
            ));
        ui.checkbox(&mut s.show_projection, "projection of v onto w")
            .on_hover_text("draw v's projection onto w");
        ui.checkbox(&mut s.show_orthogonal, "orthogonal to v")
            .on_hover_text("draw a vector orthogonal to v");
        ui.separator();
        super::checks_ui(ui, "Computed by cgar-math", &checks(&s.facts()));
    }

    fn view(&mut self, ui: &mut egui::Ui, _gfx: Option<&crate::gfx::Gfx>) {
        let s = &mut self.settings;
        let (response, painter, canvas) =
            Canvas::allocate(ui, 60.0, Vec2::new(1.0, 1.0), egui::Sense::drag());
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
        // λ·v under v, thin, so v stays visible on top of it
        painter.arrow(
            o,
            canvas.to_screen(f.scaled) - o,
            egui::Stroke::new(1.5, egui::Color32::from_rgb(200, 120, 220)),
        );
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
        // the lecture preset by hand: (−1, 2)·(2, 1) = 0, (−1, 2) × (2, 1) = (0, 0, −1 − 4)
        let mut scene = VectorsScene::default();
        super::super::SceneMeta::load_preset(&mut scene, "lecture");
        let f = scene.settings.facts();
        assert_eq!(f.dot, 0.0);
        assert_eq!(f.cross, Vec3::new(0.0, 0.0, -5.0));
        assert_eq!((f.area, f.triangle_area), (5.0, 2.5));
        let u = f.unit_v.unwrap();
        assert!((u - Vec2::new(-1.0, 2.0) / 5f32.sqrt()).length() < 1e-6);
        assert_eq!(f.projection, Some(Vec2::ZERO));
        let zero = VectorsSettings {
            w: Vec2::ZERO,
            ..Default::default()
        };
        assert!(zero.facts().angle_deg.is_none() && zero.facts().projection.is_none());
    }
}
