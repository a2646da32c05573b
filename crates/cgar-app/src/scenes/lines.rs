//! Scene 7.1: lines and planes (Skript 7.1) — two lines g₁ = p₁ + s·v⃗₁ and g₂ = p₂ + t·v⃗₂
//! (Übung 7.1) and a line against a plane in Hesse normal form x·n⃗ − d = 0 (Übung 7.2; in 2D a
//! "plane" is a line), each point and direction dragged on the canvas; the intersection with its
//! parameters, the distances, and the parallel and coincident cases named.

use cgar_math::error::MathError;
use cgar_math::geometry::{Line, Plane, intersect_line_plane, intersect_lines_2d};
use glam::{DVec2, Vec2};

use super::SceneInfo;
use super::{Canvas, Check, Preset, fmt2};

/// What the scene intersects.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LinesMode {
    /// g₁ and g₂ (Übung 7.1).
    TwoLines,
    /// g₁ and the plane E (Übung 7.2).
    LinePlane,
}

/// Settings of the lines-and-planes scene.
#[derive(Debug, Clone, PartialEq)]
pub struct LinesSettings {
    /// What is intersected.
    pub mode: LinesMode,
    /// g₁'s point p₁.
    pub p1: DVec2,
    /// g₁'s direction v⃗₁.
    pub v1: DVec2,
    /// g₂'s point p₂.
    pub p2: DVec2,
    /// g₂'s direction v⃗₂.
    pub v2: DVec2,
    /// The plane's normal n⃗ (any length: n⃗ and d are normalised together).
    pub n: DVec2,
    /// The plane's d.
    pub d: f64,
}

impl Default for LinesSettings {
    fn default() -> Self {
        Self::exercise_7_1()
    }
}

impl LinesSettings {
    /// Übung 7.1: g₁ = (1, 2) + s(1, 0), g₂ = (−1, −1) + t(1, 1).
    pub fn exercise_7_1() -> Self {
        Self {
            mode: LinesMode::TwoLines,
            p1: DVec2::new(1.0, 2.0),
            v1: DVec2::new(1.0, 0.0),
            p2: DVec2::new(-1.0, -1.0),
            v2: DVec2::new(1.0, 1.0),
            n: DVec2::new(1.0, 1.0),
            d: 1.0,
        }
    }

    /// Übung 7.2: E: x·(1, 1) − 1 = 0 and g = (1, 2) + s(1, 0).
    pub fn exercise_7_2() -> Self {
        Self {
            mode: LinesMode::LinePlane,
            ..Self::exercise_7_1()
        }
    }

    /// The intersection, through cgar-math.
    pub fn compute(&self) -> Result<LinesResult, MathError> {
        let g1 = Line::new(self.p1, self.v1)?;
        match self.mode {
            LinesMode::TwoLines => {
                let g2 = Line::new(self.p2, self.v2)?;
                let hit = intersect_lines_2d(&g1, &g2);
                Ok(LinesResult {
                    hit: hit.map(|h| (h.s, Some(h.t), h.point)),
                    distance: g2.distance(self.p1),
                })
            }
            LinesMode::LinePlane => {
                let e = Plane::new(self.n, self.d)?;
                Ok(LinesResult {
                    hit: intersect_line_plane(&g1, &e).map(|(s, p)| (s, None, p)),
                    distance: e.signed_distance(self.p1),
                })
            }
        }
    }
}

/// The numbers behind the picture.
#[derive(Debug, Clone, PartialEq)]
pub struct LinesResult {
    /// (s on g₁, t on g₂ when there is one, the point), or why there is no single point.
    pub hit: Result<(f64, Option<f64>, DVec2), MathError>,
    /// Two lines: the distance of p₁ from g₂; line and plane: dist(E, p₁) = p₁·n⃗ − d.
    pub distance: f64,
}

/// The panel's rows for the current settings.
pub fn checks(s: &LinesSettings) -> Vec<Check> {
    let r = match s.compute() {
        Ok(r) => r,
        Err(e) => return vec![Check::new("error", e.to_string())],
    };
    let mut rows = Vec::new();
    match &r.hit {
        Ok((lambda, t, p)) => {
            rows.push(Check::new("intersection", fmt2(*p)));
            rows.push(Check::new("s", format!("{lambda:.3}")));
            if let Some(t) = t {
                rows.push(Check::new("t", format!("{t:.3}")));
            }
        }
        Err(MathError::Parallel(_)) => rows.push(Check::new("intersection", "none: parallel")),
        Err(MathError::Coincident(_)) => rows.push(Check::new(
            "intersection",
            match s.mode {
                LinesMode::TwoLines => "every point: the lines coincide",
                LinesMode::LinePlane => "every point: the line lies in the plane",
            },
        )),
        Err(e) => rows.push(Check::new("intersection", e.to_string())),
    }
    match s.mode {
        LinesMode::TwoLines => rows.push(Check::new(
            "distance p₁ to g₂",
            format!("{:.3}", r.distance),
        )),
        LinesMode::LinePlane => {
            rows.push(Check::new(
                "dist(E, p₁), n⃗ normalised",
                format!("{:.3}", r.distance),
            ));
            // decision 16: the script's formula with its n⃗ as given, not of unit length, is
            // |n⃗| times the distance
            rows.push(Check::new(
                "p₁·n⃗ − d with n⃗ as given",
                format!("{:.3}", s.p1.dot(s.n) - s.d),
            ));
        }
    }
    rows
}

/// Scene 7.1: lines and planes (Skript 7.1).
#[derive(Default)]
pub struct LinesScene {
    /// The scene's settings.
    pub settings: LinesSettings,
}

impl super::SceneData for LinesScene {
    const INFO: &'static SceneInfo = &SceneInfo::new("lines-planes", "7.1 Lines and planes")
        .section("Skript 7.1.1–7.1.2, Übungen 7.1–7.2")
        .exercises(&["7.1", "7.2"]);
    const PRESETS: &'static [(Preset, super::PresetFn<Self>)] = &[
        (super::LECTURE, |s| {
            s.settings = LinesSettings::exercise_7_1()
        }),
        (Preset::new("7.1", "Übung 7.1"), |s| {
            s.settings = LinesSettings::exercise_7_1()
        }),
        (Preset::new("7.2", "Übung 7.2"), |s| {
            s.settings = LinesSettings::exercise_7_2()
        }),
        (Preset::new("parallel", "parallel"), |s| {
            s.settings = LinesSettings {
                v2: DVec2::new(2.0, 0.0),
                ..LinesSettings::exercise_7_1()
            }
        }),
        (Preset::new("coincident", "coincident"), |s| {
            s.settings = LinesSettings {
                p2: DVec2::new(-3.0, 2.0),
                v2: DVec2::new(-0.5, 0.0),
                ..LinesSettings::exercise_7_1()
            }
        }),
    ];
    // the main control: p₁; g₁ from (3, 2) meets g₂ at (2, 2), so s = −1.
    #[cfg(test)]
    const MAIN_CONTROL: super::MainControl<Self> =
        super::MainControl::<Self>::slider("p₁", 3.0, |s| s.settings.p1.x == 3.0)
            .showing(|| "s = -1.000".into());
    #[cfg(test)]
    fn shows(preset: &str) -> Option<Vec<String>> {
        Some(match preset {
            // Übung 7.1: t = 3, s = 1, (2, 2); Übung 7.2: s = −2, (−1, 2)
            "lecture" => vec![
                "intersection = (2.000, 2.000)".into(),
                "s = 1.000".into(),
                "t = 3.000".into(),
            ],
            // ... and p₁ = (1, 2): (1 + 2 − 1)/√2 = √2 with n⃗ normalised, 1 + 2 − 1 = 2 as given
            "7.2" => vec![
                "intersection = (-1.000, 2.000)".into(),
                "s = -2.000".into(),
                format!("dist(E, p₁), n⃗ normalised = {:.3}", 2f64.sqrt()),
                "p₁·n⃗ − d with n⃗ as given = 2.000".into(),
            ],
            "parallel" => vec!["intersection = none: parallel".into()],
            "coincident" => vec!["intersection = every point: the lines coincide".into()],
            "7.1" => vec!["intersection = (2.000, 2.000)".into()],
            _ => return None,
        })
    }
}

impl super::Scene for LinesScene {
    fn panel(&mut self, ui: &mut egui::Ui) {
        let s = &mut self.settings;
        ui.heading("Lines and planes (Skript 7.1)");
        ui.horizontal(|ui| {
            ui.selectable_value(&mut s.mode, LinesMode::TwoLines, "two lines");
            ui.selectable_value(&mut s.mode, LinesMode::LinePlane, "line and plane");
        });
        ui.label("Drag the points (circles) and the direction tips (arrows).");
        super::dvec2_row(ui, "p₁", &mut s.p1);
        super::dvec2_row(ui, "v₁", &mut s.v1);
        match s.mode {
            LinesMode::TwoLines => {
                super::dvec2_row(ui, "p₂", &mut s.p2);
                super::dvec2_row(ui, "v₂", &mut s.v2);
            }
            LinesMode::LinePlane => {
                super::dvec2_row(ui, "n", &mut s.n);
                super::values_row(ui, "d", [&mut s.d], 0.05);
            }
        }
        ui.separator();
        super::checks_ui(ui, "Computed by cgar-math", &checks(s));
    }

    fn view(&mut self, ui: &mut egui::Ui, _gfx: Option<&crate::gfx::Gfx>) {
        let s = &mut self.settings;
        let (response, painter, canvas) =
            Canvas::allocate(ui, 50.0, Vec2::new(1.0, 1.0), egui::Sense::drag());
        let sp = |p: DVec2| canvas.to_screen(p.as_vec2());
        // drag the nearest handle: points, and direction tips drawn at p + v
        if let Some(pos) = response
            .interact_pointer_pos()
            .filter(|_| response.dragged())
        {
            let q = canvas.to_world(pos).as_dvec2();
            let two = s.mode == LinesMode::TwoLines;
            let handles = [
                (s.p1, 0),
                (s.p1 + s.v1, 1),
                (
                    if two {
                        s.p2
                    } else {
                        s.n * s.d / s.n.length_squared()
                    },
                    2,
                ),
                (
                    if two {
                        s.p2 + s.v2
                    } else {
                        s.n * s.d / s.n.length_squared() + s.n
                    },
                    3,
                ),
            ];
            if let Some(&(_, k)) = handles
                .iter()
                .filter(|(h, _)| h.is_finite())
                .min_by(|a, b| (a.0 - q).length().total_cmp(&(b.0 - q).length()))
            {
                match (k, two) {
                    (0, _) => s.p1 = q,
                    (1, _) => s.v1 = q - s.p1,
                    (2, true) => s.p2 = q,
                    (3, true) => s.v2 = q - s.p2,
                    // the plane's foot point moves d along n; the tip turns n
                    (2, false) => s.d = q.dot(s.n),
                    _ => {
                        let foot = s.n * s.d / s.n.length_squared();
                        s.n = q - foot;
                        s.d = foot.dot(s.n);
                    }
                }
            }
        }
        let line = |p: DVec2, v: DVec2, color: egui::Color32| {
            if v.length() > 1e-9 {
                let k = 40.0 / v.length();
                painter.line_segment(
                    [sp(p - v * k), sp(p + v * k)],
                    egui::Stroke::new(2.0, color),
                );
                painter.arrow(sp(p), sp(p + v) - sp(p), egui::Stroke::new(3.0, color));
                painter.circle_stroke(sp(p), 5.0, egui::Stroke::new(2.0, color));
            }
        };
        let orange = egui::Color32::from_rgb(240, 150, 60);
        let blue = egui::Color32::from_rgb(90, 150, 240);
        line(s.p1, s.v1, orange);
        match s.mode {
            LinesMode::TwoLines => line(s.p2, s.v2, blue),
            LinesMode::LinePlane => {
                if s.n.length() > 1e-9 {
                    let foot = s.n * s.d / s.n.length_squared();
                    line(foot, s.n.perp(), blue);
                    painter.arrow(
                        sp(foot),
                        sp(foot + s.n) - sp(foot),
                        egui::Stroke::new(2.0, egui::Color32::from_rgb(120, 220, 120)),
                    );
                }
            }
        }
        if let Ok(LinesResult {
            hit: Ok((_, _, p)), ..
        }) = s.compute()
        {
            painter.circle_filled(sp(p), 6.0, egui::Color32::from_rgb(240, 220, 90));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// By hand: 1 + s = −1 + t and 2 = −1 + t give t = 3, s = 1, the point (2, 2); p₁ = (1, 2)
    /// lies |(1, 2) − (−1, −1)| × (1, 1)/√2 = |2·1 − 3·1|/√2 = 1/√2 from g₂.
    #[test]
    fn exercise_7_1_by_hand() {
        let r = LinesSettings::exercise_7_1().compute().unwrap();
        let (s, t, p) = r.hit.unwrap();
        assert!((s - 1.0).abs() < 1e-12 && (t.unwrap() - 3.0).abs() < 1e-12);
        assert!((p - DVec2::new(2.0, 2.0)).length() < 1e-12);
        assert!((r.distance - 0.5f64.sqrt()).abs() < 1e-12);
    }

    /// By hand: (1 + s) + 2 − 1 = 0 gives s = −2 and the point (−1, 2); dist(E, (1, 2)) =
    /// (1 + 2 − 1)/√2 = √2 (n⃗ normalised, decision of `Plane::new`).
    #[test]
    fn exercise_7_2_by_hand() {
        let r = LinesSettings::exercise_7_2().compute().unwrap();
        let (s, t, p) = r.hit.unwrap();
        assert!((s + 2.0).abs() < 1e-12 && t.is_none());
        assert!((p - DVec2::new(-1.0, 2.0)).length() < 1e-12);
        assert!((r.distance - 2f64.sqrt()).abs() < 1e-12);
    }

    #[test]
    fn parallel_coincident_and_degenerate_cases_are_named() {
        let mut scene = LinesScene::default();
        use super::super::SceneMeta;
        scene.load_preset("parallel");
        let rows = checks(&scene.settings);
        assert_eq!(rows[0].cgar, "none: parallel");
        assert!((rows.last().unwrap().cgar.parse::<f64>().unwrap() - 3.0).abs() < 1e-9);
        scene.load_preset("coincident");
        assert_eq!(
            checks(&scene.settings)[0].cgar,
            "every point: the lines coincide"
        );
        let mut s = LinesSettings::exercise_7_2();
        s.v1 = DVec2::new(1.0, -1.0);
        assert_eq!(checks(&s)[0].cgar, "none: parallel");
        s.p1 = DVec2::new(0.5, 0.5);
        assert_eq!(
            checks(&s)[0].cgar,
            "every point: the line lies in the plane"
        );
        s.v1 = DVec2::ZERO;
        assert_eq!(checks(&s)[0].quantity, "error");
        s.v1 = DVec2::new(f64::NAN, 1.0);
        assert_eq!(checks(&s)[0].quantity, "error");
    }
}
