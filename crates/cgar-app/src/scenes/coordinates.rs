//! Scene 3.1: coordinate systems — two frames K1, K2 given by their origin and basis vectors
//! (typed, non-orthogonal allowed), a point given in K1 and its coordinates in the Cartesian
//! system K and in K2 through T2⁻¹·T1, and the 2D camera of Übung 3.5: a point seen in camera
//! coordinates, in world coordinates (Skript 3.1.2–3.1.5).

use crate::error::AppError;
use cgar_math::coords::Camera2d;
use cgar_math::matrix::CheckedInverse;
use glam::{DMat3, DVec2, DVec3, Vec2};

use super::SceneInfo;
use super::{Canvas, Check, Preset, fmt_rows, fmt2};

/// One 2D frame: origin and basis vectors, in Cartesian coordinates.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Frame2 {
    /// Origin in Cartesian (world) coordinates.
    pub origin: DVec2,
    /// The first basis vector x⃗.
    pub x_axis: DVec2,
    /// The second basis vector y⃗.
    pub y_axis: DVec2,
}

impl Frame2 {
    /// A frame at the origin with basis vectors `x`, `y`.
    pub fn basis(x: DVec2, y: DVec2) -> Self {
        Self {
            origin: DVec2::ZERO,
            x_axis: x,
            y_axis: y,
        }
    }

    /// T = world_from_frame as a homogeneous 3×3 matrix (columns: x⃗, y⃗, origin; Skript 3.1.5
    /// writes the basis vectors into the columns).
    pub fn world_from_frame(&self) -> DMat3 {
        DMat3::from_cols(
            self.x_axis.extend(0.0),
            self.y_axis.extend(0.0),
            self.origin.extend(1.0),
        )
    }
}

/// Settings of the coordinate-systems scene.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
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
    /// A point as the camera sees it, in its (normalised) coordinates (Übung 3.5).
    pub p_in_camera: DVec2,
}

impl Default for CoordinatesSettings {
    fn default() -> Self {
        Self::example_1()
    }
}

impl CoordinatesSettings {
    /// Skript 3.1.5, Beispiel 1: T₁ = ((1, 1), (−1, 1)), T₂ = ((1, −1), (1, 1)), v₁ = (1, 1) in
    /// T₁; the camera of Übung 3.5 beside it.
    pub fn example_1() -> Self {
        Self {
            k1: Frame2::basis(DVec2::new(1.0, 1.0), DVec2::new(-1.0, 1.0)),
            k2: Frame2::basis(DVec2::new(1.0, -1.0), DVec2::new(1.0, 1.0)),
            p_in_k1: DVec2::new(1.0, 1.0),
            ..Self::exercise_3_5()
        }
    }

    /// Übung 3.2: a basis of two perpendicular vectors of length √2, one pointing north-east:
    /// (1, 1) and (−1, 1) as K1, the Cartesian system as K2, p = (1, 0) in K1.
    pub fn exercise_3_2() -> Self {
        Self {
            k1: Frame2::basis(DVec2::new(1.0, 1.0), DVec2::new(-1.0, 1.0)),
            k2: Frame2::basis(DVec2::X, DVec2::Y),
            p_in_k1: DVec2::new(1.0, 0.0),
            ..Self::exercise_3_5()
        }
    }

    /// Skript 3.1.2's basis example: y squeezed by 0.5, b₀ = (1, 0), b₁ = (0, 0.5); v = (1, 2)
    /// in that basis is the point 1·b₀ + 2·b₁ = (1, 1).
    pub fn squeezed_basis() -> Self {
        Self {
            k1: Frame2::basis(DVec2::X, DVec2::new(0.0, 0.5)),
            k2: Frame2::basis(DVec2::X, DVec2::Y),
            p_in_k1: DVec2::new(1.0, 2.0),
            ..Self::exercise_3_5()
        }
    }

    /// Übung 3.3: A = (1/14)·(3 −2; 1 4) maps Cartesian coordinates into T₁, so T₁ = A⁻¹
    /// (decision 13); K2 is the Cartesian system.
    pub fn exercise_3_3() -> Self {
        let a = glam::DMat2::from_cols(DVec2::new(3.0, 1.0), DVec2::new(-2.0, 4.0)) / 14.0;
        let t1 = a.checked_inverse().unwrap_or(glam::DMat2::IDENTITY);
        Self {
            k1: Frame2::basis(t1.x_axis, t1.y_axis),
            k2: Frame2::basis(DVec2::X, DVec2::Y),
            p_in_k1: DVec2::new(1.0, 0.0),
            ..Self::exercise_3_5()
        }
    }

    /// Übung 3.4: K1 = ((1, 1), (2, 3)), K2 = ((1, 0.5), (0.5, 1)); M = K2⁻¹·K1.
    pub fn exercise_3_4() -> Self {
        Self {
            k1: Frame2::basis(DVec2::new(1.0, 1.0), DVec2::new(2.0, 3.0)),
            k2: Frame2::basis(DVec2::new(1.0, 0.5), DVec2::new(0.5, 1.0)),
            p_in_k1: DVec2::new(1.0, 1.0),
            ..Self::exercise_3_5()
        }
    }

    /// Übung 3.5: the camera at (3, 3) looking at (4, 4) sees p_c = (0.25, 1).
    pub fn exercise_3_5() -> Self {
        Self {
            k1: Frame2::basis(DVec2::X, DVec2::Y),
            k2: Frame2 {
                origin: DVec2::new(-2.0, 2.0),
                x_axis: DVec2::new(1.3, 0.75),
                y_axis: DVec2::new(-0.5, 0.87),
            },
            p_in_k1: DVec2::new(1.0, 2.0),
            eye: DVec2::new(3.0, 3.0),
            reference: DVec2::new(4.0, 4.0),
            p_in_camera: DVec2::new(0.25, 1.0),
        }
    }
}

/// The numbers behind the picture.
#[derive(Debug, Clone, PartialEq)]
pub struct CoordinatesResult {
    /// T1 (K1 → K).
    pub t1: DMat3,
    /// T2 (K2 → K).
    pub t2: DMat3,
    /// T2⁻¹.
    pub t2_inv: DMat3,
    /// T2⁻¹ · T1 (K1 → K2).
    pub k2_from_k1: DMat3,
    /// The point in world coordinates.
    pub p_in_world: DVec2,
    /// The point in K2 coordinates.
    pub p_in_k2: DVec2,
    /// The camera's axes x_c, y_c and the camera point in world coordinates, or why there is
    /// no camera.
    pub camera: Result<(DVec2, DVec2, DVec2), cgar_math::MathError>,
}

impl CoordinatesSettings {
    /// Computes everything; an error when K2 is singular (parallel or zero basis vectors).
    pub fn compute(&self) -> Result<CoordinatesResult, AppError> {
        let t1 = self.k1.world_from_frame();
        let t2 = self.k2.world_from_frame();
        let t2_inv = t2
            .checked_inverse()
            .map_err(|e| AppError::within("K2", e))?;
        let k2_from_k1 = t2_inv * t1;
        let p_in_world = (t1 * self.p_in_k1.extend(1.0)).truncate();
        let p_in_k2 = (k2_from_k1 * self.p_in_k1.extend(1.0)).truncate();
        let camera = Camera2d::look_at(self.eye, self.reference)
            .map(|c| (c.x_c, c.y_c, c.to_world(self.p_in_camera)));
        Ok(CoordinatesResult {
            t1,
            t2,
            t2_inv,
            k2_from_k1,
            p_in_world,
            p_in_k2,
            camera,
        })
    }

    /// Whether both frames sit at the Cartesian origin (then T is the 2×2 of the lecture).
    fn linear(&self) -> bool {
        self.k1.origin == DVec2::ZERO && self.k2.origin == DVec2::ZERO
    }
}

/// A homogeneous 2D matrix as the lecture writes it: its 2×2 part when the frames share the
/// origin, all of it otherwise.
fn fmt_t(m: &DMat3, linear: bool) -> String {
    let r = cgar_math::matrix::f64::rows_3(*m);
    if linear {
        fmt_rows([[r[0][0], r[0][1]], [r[1][0], r[1][1]]])
    } else {
        fmt_rows(r)
    }
}

/// The panel's numbers.
pub fn checks(s: &CoordinatesSettings) -> Vec<Check> {
    let r = match s.compute() {
        Ok(r) => r,
        Err(e) => return vec![Check::new("error", e.to_string())],
    };
    let lin = s.linear();
    let mut t2_inv = Check::new("T₂⁻¹", fmt_t(&r.t2_inv, lin));
    if *s == CoordinatesSettings::example_1() {
        t2_inv = t2_inv.printed("½·(1 −1; 1 1)", "the same");
    }
    let mut t1 = Check::new("T₁", fmt_t(&r.t1, lin));
    if *s == CoordinatesSettings::exercise_3_3() {
        t1 = t1.printed("(1/14)·(4 2; 1 3)", "decision 13: A⁻¹ = (4 2; −1 3)");
    }
    let mut rows = vec![
        t1,
        Check::new("T₂", fmt_t(&r.t2, lin)),
        t2_inv,
        Check::new("M = T₂⁻¹·T₁", fmt_t(&r.k2_from_k1, lin)),
        Check::new(
            "K1's axes: |x|, |y|, x·y",
            format!(
                "{:.3}, {:.3}, {:.3}",
                s.k1.x_axis.length(),
                s.k1.y_axis.length(),
                super::clean(s.k1.x_axis.dot(s.k1.y_axis))
            ),
        ),
        Check::new("p in K1", fmt2(s.p_in_k1)),
        Check::new("p in K", fmt2(r.p_in_world)),
        Check::new("p in K2", fmt2(r.p_in_k2)),
    ];
    match r.camera {
        Ok((x_c, y_c, p)) => {
            rows.push(Check::new("x_c", fmt2(x_c)));
            rows.push(Check::new("y_c", fmt2(y_c)));
            rows.push(Check::new("p_c in world", fmt2(p)));
        }
        Err(e) => rows.push(Check::new("camera", e.to_string())),
    }
    rows
}

fn frame_ui(ui: &mut egui::Ui, name: &str, f: &mut Frame2) {
    ui.label(egui::RichText::new(name).strong());
    for (what, v) in [
        ("origin", &mut f.origin),
        ("x axis", &mut f.x_axis),
        ("y axis", &mut f.y_axis),
    ] {
        super::dvec2_row(ui, &format!("{name} {what}"), v);
    }
}

/// Scene 3.1: coordinate systems and the change of basis (Skript 3.1).
#[derive(Default)]
pub struct CoordinatesScene {
    /// The scene's settings.
    pub settings: CoordinatesSettings,
}

impl super::SceneData for CoordinatesScene {
    super::settings_field!(CoordinatesSettings);
    const INFO: &'static SceneInfo = &SceneInfo::new("coordinates", "3.1 Coordinate systems")
        .section("Skript 3.1.2–3.1.5, Beispiel 1, Übungen 3.2–3.5")
        .exercises(&["3.2", "B3.1", "3.3", "3.4", "3.5"]);
    const PRESETS: &'static [(Preset, super::PresetFn<Self>)] = &[
        (super::LECTURE, |s| {
            s.settings = CoordinatesSettings::example_1()
        }),
        (Preset::new("3.1.2", "Basis example (3.1.2)"), |s| {
            s.settings = CoordinatesSettings::squeezed_basis()
        }),
        (Preset::new("3.2", "Übung 3.2"), |s| {
            s.settings = CoordinatesSettings::exercise_3_2()
        }),
        (Preset::new("3.3", "Übung 3.3"), |s| {
            s.settings = CoordinatesSettings::exercise_3_3()
        }),
        (Preset::new("3.4", "Übung 3.4"), |s| {
            s.settings = CoordinatesSettings::exercise_3_4()
        }),
        (Preset::new("3.5", "Übung 3.5"), |s| {
            s.settings = CoordinatesSettings::exercise_3_5()
        }),
    ];
    // the main control: K2's x axis; T₂ = (2.5 1; −1 1), det 3.5, so T₂⁻¹ = (1 −1; 1 2.5)/3.5.
    #[cfg(test)]
    const MAIN_CONTROL: super::MainControl<Self> =
        super::MainControl::<Self>::slider("K2 x axis", 2.5, |s| s.settings.k2.x_axis.x == 2.5)
            .showing(|| {
                format!(
                    "T₂⁻¹ = [[{:.3}, {:.3}], [{:.3}, {:.3}]]",
                    1.0 / 3.5,
                    -1.0 / 3.5,
                    1.0 / 3.5,
                    2.5 / 3.5
                )
            });
    #[cfg(test)]
    fn shows(preset: &str) -> Option<Vec<String>> {
        Some(match preset {
            // Beispiel 1: T₁(1, 1) = (0, 2), T₂⁻¹ = ½(1 −1; 1 1), v₂ = (−1, 1)
            "lecture" => vec![
                "p in K = (0.000, 2.000)".into(),
                "p in K2 = (-1.000, 1.000)".into(),
                "T₂⁻¹ = [[0.500, -0.500], [0.500, 0.500]]".into(),
            ],
            // Übung 3.2: |(1, 1)| = |(−1, 1)| = √2, (1, 1)·(−1, 1) = 0; p = 1·(1, 1), north-east
            "3.2" => vec![
                format!(
                    "K1's axes: |x|, |y|, x·y = {0:.3}, {0:.3}, 0.000",
                    2f64.sqrt()
                ),
                "p in K = (1.000, 1.000)".into(),
            ],
            // Skript 3.1.2: 1·(1, 0) + 2·(0, 0.5) = (1, 1); the axes are 1 and 0.5 long
            "3.1.2" => vec![
                "K1's axes: |x|, |y|, x·y = 1.000, 0.500, 0.000".into(),
                "p in K = (1.000, 1.000)".into(),
            ],
            // Übung 3.3 (decision 13): T₁ = A⁻¹ = (4 2; −1 3)
            "3.3" => vec!["T₁ = [[4.000, 2.000], [-1.000, 3.000]]".into()],
            // Übung 3.4: M = (4/3)(1 −½; −½ 1)(1 2; 1 3) = (⅔ ⅔; ⅔ 8/3)
            "3.4" => vec!["M = T₂⁻¹·T₁ = [[0.667, 0.667], [0.667, 2.667]]".into()],
            // Übung 3.5: (3, 3) + ¼(√½, −√½) + (√½, √½) = (3 + 1.25·0.70711, 3 + 0.75·0.70711)
            // ... with K the Cartesian system, so p in K is p itself, (1, 2)
            "3.5" => vec![
                "p_c in world = (3.884, 3.530)".into(),
                "p in K = (1.000, 2.000)".into(),
            ],
            _ => return None,
        })
    }
}

impl super::Scene for CoordinatesScene {
    fn panel(&mut self, ui: &mut egui::Ui) {
        let s = &mut self.settings;
        ui.heading("Coordinate systems (Skript 3.1)");
        frame_ui(ui, "K1", &mut s.k1);
        frame_ui(ui, "K2", &mut s.k2);
        ui.separator();
        super::dvec2_row(ui, "p in K1", &mut s.p_in_k1);
        ui.label("2D camera (Übung 3.5): drag the eye (blue) and reference (yellow) points");
        super::dvec2_row(ui, "eye", &mut s.eye);
        super::dvec2_row(ui, "reference", &mut s.reference);
        super::dvec2_row(ui, "p_c (camera)", &mut s.p_in_camera);
        ui.separator();
        super::checks_ui(ui, "Computed by cgar-math", &checks(s));
    }

    fn view(&mut self, ui: &mut egui::Ui, _gfx: Option<&crate::gfx::Gfx>) {
        let s = &mut self.settings;
        let (response, painter, canvas) =
            Canvas::allocate(ui, 50.0, Vec2::ZERO, egui::Sense::click_and_drag());
        let to = |p: DVec2| canvas.to_screen(p.as_vec2());
        for (f, col) in [
            (&s.k1, egui::Color32::from_rgb(230, 90, 80)),
            (&s.k2, egui::Color32::from_rgb(90, 200, 120)),
        ] {
            let t = f.world_from_frame();
            let o = f.origin;
            let (x, y) = (o + f.x_axis, o + f.y_axis);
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
        // the 2D camera: eye, view direction and its x axis, the point it sees; drag the handles
        if let Ok(cam) = Camera2d::look_at(s.eye, s.reference) {
            painter.circle_filled(
                to(cam.to_world(s.p_in_camera)),
                5.0,
                egui::Color32::from_rgb(200, 120, 240),
            );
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
        assert!(r.camera.is_ok());
        let mut bad = s.clone();
        bad.k2.y_axis = bad.k2.x_axis * 2.0;
        assert!(bad.compute().is_err(), "parallel basis vectors");
        bad = s;
        bad.reference = bad.eye;
        assert!(bad.compute().unwrap().camera.is_err());
    }

    /// Beispiel 1 by hand: v_K = T₁(1, 1) = (0, 2); T₂⁻¹ = ½(1 −1; 1 1), v₂ = (−1, 1).
    #[test]
    fn example_1_by_hand() {
        let r = CoordinatesSettings::example_1().compute().unwrap();
        assert!((r.p_in_world - DVec2::new(0.0, 2.0)).length() < 1e-12);
        assert!((r.p_in_k2 - DVec2::new(-1.0, 1.0)).length() < 1e-12);
        let m = cgar_math::matrix::f64::rows_3(r.t2_inv);
        assert_eq!([m[0][0], m[0][1], m[1][0], m[1][1]], [0.5, -0.5, 0.5, 0.5]);
    }

    /// Übung 3.3 (decision 13): the basis vectors are the columns of A⁻¹ = (4 2; −1 3).
    /// Übung 3.4: M = K2⁻¹·K1 = (4/3)·(1 −½; −½ 1)·(1 2; 1 3) = (2/3 2/3; 2/3 8/3).
    /// Übung 3.5: y_c = (1, 1)/√2, x_c = (1, −1)/√2 (decision 5), p = (3, 3) + ¼x_c + y_c.
    #[test]
    fn exercises_3_3_to_3_5_by_hand() {
        let s = CoordinatesSettings::exercise_3_3();
        assert!((s.k1.x_axis - DVec2::new(4.0, -1.0)).length() < 1e-12);
        assert!((s.k1.y_axis - DVec2::new(2.0, 3.0)).length() < 1e-12);
        let r = CoordinatesSettings::exercise_3_4().compute().unwrap();
        let m = cgar_math::matrix::f64::rows_3(r.k2_from_k1);
        let want = [[2.0 / 3.0, 2.0 / 3.0], [2.0 / 3.0, 8.0 / 3.0]];
        for i in 0..2 {
            for j in 0..2 {
                assert!((m[i][j] - want[i][j]).abs() < 1e-12, "{m:?}");
            }
        }
        let (_, _, p) = CoordinatesSettings::exercise_3_5()
            .compute()
            .unwrap()
            .camera
            .unwrap();
        let h = 0.5f64.sqrt();
        let want = DVec2::new(3.0 + 0.25 * h + h, 3.0 - 0.25 * h + h);
        assert!((p - want).length() < 1e-12, "{p}");
    }
}
