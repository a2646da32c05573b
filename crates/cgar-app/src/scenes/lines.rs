//! Scene 7.1: lines and planes (Skript 7.1) — two lines g₁ = p₁ + s·v⃗₁ and g₂ = p₂ + t·v⃗₂
//! (Übung 7.1), either of them a ray (λ ≥ 0, 7.1.1), and a line against a plane in Hesse normal
//! form x·n⃗ − d = 0 (Übung 7.2; in 2D a "plane" is a line), each point and direction dragged on
//! the canvas; the intersection with its parameters, the distances, and the parallel and
//! coincident cases named. In 3D (7.1.2): the plane through three points a, b, c with
//! u⃗ = b − a, v⃗ = c − a, n⃗ = u⃗ × v⃗, and a ray against it, in a view that turns.

use cgar_math::camera::GpuPipeline;
use cgar_math::error::MathError;
use cgar_math::geometry::{
    Line, ParametricPlane, Plane, Ray, intersect_line_plane, intersect_lines_2d,
    intersect_ray_plane,
};
use glam::{DVec2, Vec2, Vec3};

use crate::view3d::OrbitCamera;

use super::SceneInfo;
use super::{Canvas, Check, Preset, fmt2, fmt3};

/// What the scene intersects.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum LinesMode {
    /// g₁ and g₂ (Übung 7.1).
    TwoLines,
    /// g₁ and the plane E (Übung 7.2).
    LinePlane,
    /// A plane through three points and a ray, in 3D (Skript 7.1.2).
    Space,
}

/// The 3D part: a plane through a, b, c and a ray (Skript 7.1.2).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SpaceSettings {
    /// The three points.
    pub a: Vec3,
    /// b.
    pub b: Vec3,
    /// c.
    pub c: Vec3,
    /// The ray's origin.
    pub origin: Vec3,
    /// The ray's direction (any length).
    pub direction: Vec3,
}

impl Default for SpaceSettings {
    /// The plane x + y + z = 1 through the unit points, a ray from the origin along (1, 2, 3).
    fn default() -> Self {
        Self {
            a: Vec3::X,
            b: Vec3::Y,
            c: Vec3::Z,
            origin: Vec3::ZERO,
            direction: Vec3::new(1.0, 2.0, 3.0),
        }
    }
}

/// What the 3D part computes.
#[derive(Debug, Clone, PartialEq)]
pub struct SpaceResult {
    /// u⃗ = b − a, v⃗ = c − a.
    pub u: Vec3,
    /// v⃗.
    pub v: Vec3,
    /// n⃗ = u⃗ × v⃗, not normalised.
    pub n: Vec3,
    /// The Hesse form: unit normal and d = n̂·a.
    pub plane: Plane<Vec3>,
    /// The ray's λ ≥ 0 (along the direction as given), the point, and its plane parameters
    /// (s, t); none when it misses.
    pub hit: Option<(f32, Vec3, (f32, f32))>,
}

impl SpaceSettings {
    /// The plane and the ray's hit, through cgar-math; an error for collinear points, a zero
    /// direction, a ray in the plane or non-finite input.
    pub fn compute(&self) -> Result<SpaceResult, MathError> {
        let param = ParametricPlane::from_points(self.a, self.b, self.c)?;
        let plane = param.to_hesse()?;
        let ray = Ray::new(self.origin, self.direction)?;
        let hit = match intersect_ray_plane(&ray, &plane)? {
            // cgar's rays are unit length; the lecture's λ runs along the direction as given
            Some((t, p)) => Some((t / self.direction.length(), p, param.parameters(p)?)),
            None => None,
        };
        Ok(SpaceResult {
            u: param.u,
            v: param.v,
            n: param.u.cross(param.v),
            plane,
            hit,
        })
    }
}

/// Settings of the lines-and-planes scene.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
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
    /// g₁ is a ray: only s ≥ 0 (Skript 7.1.1).
    pub ray1: bool,
    /// g₂ is a ray: only t ≥ 0.
    pub ray2: bool,
    /// The 3D part.
    pub space: SpaceSettings,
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
            ray1: false,
            ray2: false,
            space: SpaceSettings::default(),
        }
    }

    /// Übung 7.2: E: x·(1, 1) − 1 = 0 and g = (1, 2) + s(1, 0).
    pub fn exercise_7_2() -> Self {
        Self {
            mode: LinesMode::LinePlane,
            ..Self::exercise_7_1()
        }
    }

    /// The intersection, through cgar-math (the 2D modes; the 3D one is
    /// [`SpaceSettings::compute`]).
    pub fn compute(&self) -> Result<LinesResult, MathError> {
        let g1 = Line::new(self.p1, self.v1)?;
        match self.mode {
            LinesMode::TwoLines | LinesMode::Space => {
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

/// The 3D part's rows.
pub fn space_checks(s: &SpaceSettings) -> Vec<Check> {
    let r = match s.compute() {
        Ok(r) => r,
        Err(e) => return vec![Check::new("error", e.to_string())],
    };
    let mut rows = vec![
        Check::new("u⃗ = b − a", fmt3(r.u)),
        Check::new("v⃗ = c − a", fmt3(r.v)),
        Check::new("n⃗ = u⃗ × v⃗", fmt3(r.n)),
        Check::new("n̂ = n⃗/|n⃗|", fmt3(r.plane.normal)),
        Check::new("d = n̂·a", format!("{:.3}", r.plane.d)),
        Check::new(
            "dist(E, ray origin)",
            format!("{:.3}", r.plane.signed_distance(s.origin)),
        ),
    ];
    match r.hit {
        Some((lambda, p, (ps, pt))) => {
            rows.push(Check::new("ray hits at λ", format!("{lambda:.3}")));
            rows.push(Check::new("point", fmt3(p)));
            rows.push(Check::new(
                "= a + s·u⃗ + t·v⃗ with (s, t)",
                format!("({ps:.3}, {pt:.3})"),
            ));
        }
        None => rows.push(Check::new(
            "ray hits at λ",
            "none: parallel, or the plane is behind it (λ < 0)",
        )),
    }
    rows
}

/// The panel's rows for the current settings.
pub fn checks(s: &LinesSettings) -> Vec<Check> {
    if s.mode == LinesMode::Space {
        return space_checks(&s.space);
    }
    let r = match s.compute() {
        Ok(r) => r,
        Err(e) => return vec![Check::new("error", e.to_string())],
    };
    let mut rows = Vec::new();
    match &r.hit {
        // a ray holds only the points with λ ≥ 0 (Skript 7.1.1)
        Ok((lambda, _, _)) if s.ray1 && *lambda < 0.0 => rows.push(Check::new(
            "intersection",
            format!("none on the ray g₁: s = {lambda:.3} < 0"),
        )),
        Ok((_, Some(t), _)) if s.ray2 && *t < 0.0 => rows.push(Check::new(
            "intersection",
            format!("none on the ray g₂: t = {t:.3} < 0"),
        )),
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
                LinesMode::LinePlane => "every point: the line lies in the plane",
                LinesMode::TwoLines | LinesMode::Space => "every point: the lines coincide",
            },
        )),
        Err(e) => rows.push(Check::new("intersection", e.to_string())),
    }
    match s.mode {
        LinesMode::TwoLines | LinesMode::Space => rows.push(Check::new(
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
pub struct LinesScene {
    /// The scene's settings.
    pub settings: LinesSettings,
    /// The 3D view's camera (drag orbits, scroll zooms).
    camera: OrbitCamera,
}

impl Default for LinesScene {
    fn default() -> Self {
        Self {
            settings: LinesSettings::default(),
            camera: OrbitCamera::new(Vec3::splat(0.3), 6.0, 0.9, 0.45),
        }
    }
}

impl super::SceneData for LinesScene {
    super::settings_field!(LinesSettings);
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
        // g₁ turned round: the lines still meet at s = −1, which the ray g₁ does not reach
        (Preset::new("ray", "g₁ a ray (λ ≥ 0)"), |s| {
            s.settings = LinesSettings {
                v1: DVec2::new(-1.0, 0.0),
                ray1: true,
                ..LinesSettings::exercise_7_1()
            }
        }),
        (
            Preset::new("7.1.2", "plane through three points (3D)"),
            |s| {
                s.settings = LinesSettings {
                    mode: LinesMode::Space,
                    ..LinesSettings::exercise_7_1()
                }
            },
        ),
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
            // g₁ = (1, 2) + s(−1, 0) meets g₂ where 1 − s = 2, s = −1
            "ray" => vec!["intersection = none on the ray g₁: s = -1.000 < 0".into()],
            // a, b, c the unit points: u⃗ = (−1, 1, 0), v⃗ = (−1, 0, 1), n⃗ = (1, 1, 1), d = 1/√3;
            // the ray (1, 2, 3)λ meets x + y + z = 1 at λ = 1/6, (1/6, 1/3, 1/2)
            // = a + ⅓u⃗ + ½v⃗
            "7.1.2" => vec![
                "n⃗ = u⃗ × v⃗ = (1.000, 1.000, 1.000)".into(),
                format!("d = n̂·a = {:.3}", 1.0 / 3f64.sqrt()),
                "ray hits at λ = 0.167".into(),
                "point = (0.167, 0.333, 0.500)".into(),
                "= a + s·u⃗ + t·v⃗ with (s, t) = (0.333, 0.500)".into(),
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
            ui.selectable_value(&mut s.mode, LinesMode::TwoLines, "two lines")
                .on_hover_text("the intersection of two 2D lines (Skript 7.1)");
            ui.selectable_value(&mut s.mode, LinesMode::LinePlane, "line and plane")
                .on_hover_text("a 2D line against a plane's trace");
            ui.selectable_value(&mut s.mode, LinesMode::Space, "3D: plane and ray")
                .on_hover_text("Übung 7.2 in 3D: a plane through three points and a ray");
        });
        if s.mode == LinesMode::Space {
            let sp = &mut s.space;
            ui.label("Drag the view to turn it, scroll to zoom.");
            for (label, v) in [
                ("a", &mut sp.a),
                ("b", &mut sp.b),
                ("c", &mut sp.c),
                ("ray origin", &mut sp.origin),
                ("ray direction", &mut sp.direction),
            ] {
                super::vec3_row(ui, label, v, 0.05);
            }
            ui.separator();
            super::checks_ui(ui, "Computed by cgar-math", &checks(s));
            return;
        }
        ui.label("Drag the points (circles) and the direction tips (arrows).");
        super::dvec2_row(ui, "p₁", &mut s.p1);
        super::dvec2_row(ui, "v₁", &mut s.v1);
        ui.checkbox(&mut s.ray1, "g₁ is a ray (s ≥ 0)")
            .on_hover_text("g₁ only forward of p₁: a hit at s < 0 does not count");
        match s.mode {
            LinesMode::TwoLines | LinesMode::Space => {
                super::dvec2_row(ui, "p₂", &mut s.p2);
                super::dvec2_row(ui, "v₂", &mut s.v2);
                ui.checkbox(&mut s.ray2, "g₂ is a ray (t ≥ 0)")
                    .on_hover_text("g₂ only forward of p₂: a hit at t < 0 does not count");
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
        if self.settings.mode == LinesMode::Space {
            return space_view(ui, &self.settings.space, &mut self.camera);
        }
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
        // a ray is drawn from its start only
        let line = |p: DVec2, v: DVec2, ray: bool, color: egui::Color32| {
            if v.length() > 1e-9 {
                let k = 40.0 / v.length();
                let back = if ray { p } else { p - v * k };
                painter.line_segment([sp(back), sp(p + v * k)], egui::Stroke::new(2.0, color));
                painter.arrow(sp(p), sp(p + v) - sp(p), egui::Stroke::new(3.0, color));
                painter.circle_stroke(sp(p), 5.0, egui::Stroke::new(2.0, color));
            }
        };
        let orange = egui::Color32::from_rgb(240, 150, 60);
        let blue = egui::Color32::from_rgb(90, 150, 240);
        line(s.p1, s.v1, s.ray1, orange);
        match s.mode {
            LinesMode::TwoLines | LinesMode::Space => line(s.p2, s.v2, s.ray2, blue),
            LinesMode::LinePlane => {
                if s.n.length() > 1e-9 {
                    let foot = s.n * s.d / s.n.length_squared();
                    line(foot, s.n.perp(), false, blue);
                    painter.arrow(
                        sp(foot),
                        sp(foot + s.n) - sp(foot),
                        egui::Stroke::new(2.0, egui::Color32::from_rgb(120, 220, 120)),
                    );
                }
            }
        }
        if let Ok(LinesResult {
            hit: Ok((lambda, t, p)),
            ..
        }) = s.compute()
            && !(s.ray1 && lambda < 0.0)
            && !(s.ray2 && t.is_some_and(|t| t < 0.0))
        {
            painter.circle_filled(sp(p), 6.0, egui::Color32::from_rgb(240, 220, 90));
        }
    }
}

/// The 3D part drawn through cgar-math's GPU pipeline on the painter: the triangle a, b, c, the
/// plane around it, n̂ at a, the ray and its hit; dragging orbits the camera.
fn space_view(ui: &mut egui::Ui, s: &SpaceSettings, camera: &mut OrbitCamera) {
    let (response, painter) = ui.allocate_painter(ui.available_size(), egui::Sense::drag());
    let rect = response.rect;
    painter.rect_filled(rect, 0.0, egui::Color32::from_gray(24));
    camera.handle(ui, &response);
    let (w, h) = (rect.width().max(1.0) as u32, rect.height().max(1.0) as u32);
    let Ok(pipeline) = GpuPipeline::new(&camera.gpu_camera(), w, h) else {
        return;
    };
    let to = |p: Vec3| -> Option<egui::Pos2> {
        let g = pipeline.project(p).ok()?;
        Some(rect.min + egui::vec2(g.pixel.x, g.pixel.y))
    };
    let segment = |a: Vec3, b: Vec3, stroke: egui::Stroke| {
        if let (Some(p), Some(q)) = (to(a), to(b)) {
            painter.line_segment([p, q], stroke);
        }
    };
    // the axes: x red, y green, z blue
    for (axis, color) in [
        (Vec3::X, egui::Color32::from_rgb(200, 80, 80)),
        (Vec3::Y, egui::Color32::from_rgb(80, 180, 80)),
        (Vec3::Z, egui::Color32::from_rgb(80, 120, 220)),
    ] {
        segment(Vec3::ZERO, axis * 2.0, egui::Stroke::new(1.5, color));
    }
    let Ok(r) = s.compute() else {
        return;
    };
    // the plane as the parallelogram a + s u⃗ + t v⃗, s, t ∈ [−1, 2]
    let at = |ps: f32, pt: f32| s.a + r.u * ps + r.v * pt;
    let quad: Option<Vec<egui::Pos2>> = [(-1.0, -1.0), (2.0, -1.0), (2.0, 2.0), (-1.0, 2.0)]
        .into_iter()
        .map(|(ps, pt)| to(at(ps, pt)))
        .collect();
    if let Some(q) = quad {
        painter.add(egui::Shape::convex_polygon(
            q,
            egui::Color32::from_rgba_unmultiplied(120, 160, 220, 40),
            egui::Stroke::new(1.0, egui::Color32::from_gray(90)),
        ));
    }
    let tri = egui::Stroke::new(2.0, egui::Color32::from_rgb(240, 200, 80));
    segment(s.a, s.b, tri);
    segment(s.b, s.c, tri);
    segment(s.c, s.a, tri);
    let n_hat = r.plane.normal;
    segment(
        s.a,
        s.a + n_hat,
        egui::Stroke::new(3.0, egui::Color32::from_rgb(120, 220, 120)),
    );
    let far = match r.hit {
        Some((lambda, ..)) => lambda * 1.6 + 1.0,
        None => 6.0,
    };
    let dir = s.direction.normalize_or_zero();
    segment(
        s.origin,
        s.origin + dir * far,
        egui::Stroke::new(2.0, egui::Color32::from_rgb(240, 150, 60)),
    );
    if let Some(p) = to(s.origin) {
        painter.circle_stroke(
            p,
            5.0,
            egui::Stroke::new(2.0, egui::Color32::from_rgb(240, 150, 60)),
        );
    }
    if let Some((_, hit, _)) = r.hit
        && let Some(p) = to(hit)
    {
        painter.circle_filled(p, 6.0, egui::Color32::from_rgb(240, 220, 90));
    }
    for (name, p) in [("a", s.a), ("b", s.b), ("c", s.c)] {
        if let Some(q) = to(p) {
            painter.text(
                q + egui::vec2(6.0, -6.0),
                egui::Align2::LEFT_BOTTOM,
                name,
                egui::FontId::proportional(14.0),
                egui::Color32::WHITE,
            );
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

    /// The 7.1.2 preset by hand (see `shows`): n⃗ = (−1, 1, 0) × (−1, 0, 1) = (1, 1, 1); the ray
    /// (1, 2, 3)λ meets x + y + z = 1 where 6λ = 1; a ray pointing away, or lying in the plane,
    /// or collinear points are named.
    #[test]
    fn a_ray_against_a_plane_through_three_points() {
        let s = SpaceSettings::default();
        let r = s.compute().unwrap();
        assert_eq!(r.n, Vec3::ONE);
        assert!((r.plane.d - 1.0 / 3f32.sqrt()).abs() < 1e-6);
        let (lambda, p, (ps, pt)) = r.hit.unwrap();
        assert!((lambda - 1.0 / 6.0).abs() < 1e-6);
        assert!((p - Vec3::new(1.0, 2.0, 3.0) / 6.0).length() < 1e-6);
        assert!((ps - 1.0 / 3.0).abs() < 1e-6 && (pt - 0.5).abs() < 1e-6);
        let away = SpaceSettings {
            direction: -Vec3::ONE,
            ..SpaceSettings::default()
        };
        assert!(away.compute().unwrap().hit.is_none());
        let inside = SpaceSettings {
            origin: Vec3::X,
            direction: Vec3::Y - Vec3::X,
            ..SpaceSettings::default()
        };
        assert!(
            inside.compute().is_err(),
            "a ray in the plane hits everywhere"
        );
        let collinear = SpaceSettings {
            c: Vec3::new(2.0, -1.0, 0.0),
            ..SpaceSettings::default()
        };
        assert_eq!(space_checks(&collinear)[0].quantity, "error");
    }

    /// A ray holds only λ ≥ 0: Übung 7.1's lines meet at s = 1, t = 3, so as rays they still
    /// meet; with g₁ turned round they meet at s = −1, off the ray.
    #[test]
    fn rays_keep_only_positive_parameters() {
        let mut s = LinesSettings {
            ray1: true,
            ray2: true,
            ..LinesSettings::exercise_7_1()
        };
        assert_eq!(checks(&s)[0].cgar, "(2.000, 2.000)");
        s.v1 = DVec2::new(-1.0, 0.0);
        assert_eq!(checks(&s)[0].cgar, "none on the ray g₁: s = -1.000 < 0");
        s.ray1 = false;
        s.v2 = DVec2::new(-1.0, -1.0);
        assert_eq!(checks(&s)[0].cgar, "none on the ray g₂: t = -3.000 < 0");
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
