//! Scene 8.3: deformables (Skript 8.3) — a block that falls, bounces on the ground and can be
//! poked with the mouse, simulated two ways: the point-based elasticity the lecture names
//! ([MKN⁺04]: phyxels, MLS displacement gradient, Green strain, Hooke stress, explicit steps,
//! optional plasticity), with one phyxel's numbers on the panel, or meshless shape matching
//! (Müller et al. 2005). Drawn in the x–y plane.

use crate::error::AppError;
use cgar_sim::deformable::{
    DeformableBody, PhyxelBody, PhyxelParams, PhyxelSample, Plasticity, ShapeMatchingParams,
};
use glam::{Mat3, Vec2, Vec3};

use super::SceneInfo;
use super::{Canvas, Check, Lazy, Preset, fmt_rows, fmt3};

/// Which model moves the body.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Method {
    /// [MKN⁺04]'s phyxels, the lecture's (8.3).
    Phyxels,
    /// Shape matching (Müller et al. 2005).
    ShapeMatching,
}

/// Settings of the deformables scene: the library's parameters and the scene's own.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DeformablesSettings {
    /// The model.
    pub method: Method,
    /// Phyxel elasticity (E, ν, k_v, damping, gravity, ground y = 0, plasticity).
    pub phyxel: PhyxelParams,
    /// Shape matching (stiffness α, linear blend β, damping, gravity, ground y = 0).
    pub params: ShapeMatchingParams,
    /// Speed a poke gives, m/s.
    pub poke: f32,
    /// Particles per side (a change rebuilds the body).
    pub n: usize,
    /// The phyxel whose numbers the panel shows.
    pub inspect: usize,
    /// x scale of the body when it is built (1 = at rest; the stretch preset's 1.1).
    pub stretch: f32,
    /// Pause and single step.
    pub clock: super::Clock,
}

/// The block's edge in m and its lowest point when it is built.
const SIZE: f32 = 1.0;
const DROP_FROM: f32 = 1.0;

impl Default for DeformablesSettings {
    fn default() -> Self {
        Self::lecture()
    }
}

impl DeformablesSettings {
    /// Skript 8.3 as [MKN⁺04]: a 1 m block of 6³ phyxels, 1000 kg/m³ rubber with E = 200 kPa
    /// (the library's 50 kPa would sag by a fifth under its own weight), ν = 0.3.
    pub fn lecture() -> Self {
        Self {
            method: Method::Phyxels,
            phyxel: PhyxelParams {
                young_modulus: 2.0e5,
                ground: Some(0.0),
                ..PhyxelParams::default()
            },
            params: ShapeMatchingParams {
                stiffness: 0.3,
                linear_blend: 0.3,
                damping: 0.02,
                ground: Some(0.0),
                ..Default::default()
            },
            poke: 4.0,
            n: 6,
            // the middle of the bottom front row: it carries the weight above it
            inspect: 3 * 36 + 5,
            stretch: 1.0,
            clock: super::Clock::default(),
        }
    }

    /// The same block stretched by 10 % along x without gravity, time stopped: every phyxel
    /// shows the same strain and stress, computable by hand.
    pub fn stretched() -> Self {
        let mut s = Self::lecture();
        s.phyxel.gravity = Vec3::ZERO;
        s.stretch = 1.1;
        s.clock.paused = true;
        s
    }

    /// Shape matching, cgar's interactive alternative.
    pub fn shape_matching() -> Self {
        Self {
            method: Method::ShapeMatching,
            ..Self::lecture()
        }
    }
}

/// The simulated body, by model.
pub enum Body {
    /// Phyxels.
    Phyxels(PhyxelBody),
    /// Shape matching.
    ShapeMatching(DeformableBody),
}

/// The body and its measurements.
pub struct DeformablesState {
    /// The simulation.
    pub body: Body,
    /// The last error.
    pub error: Option<AppError>,
    /// Explicit sub-steps of the last frame (phyxels).
    pub substeps: usize,
    /// The particles per side and model it was built with.
    built: (usize, Method),
}

/// The most sub-steps one frame takes; past it the phyxels run in slow motion.
const MAX_SUBSTEPS: usize = 48;

impl DeformablesState {
    /// A fresh body above the ground.
    pub fn new(s: &DeformablesSettings) -> Result<Self, AppError> {
        let n = s.n.clamp(2, 12);
        let body = match s.method {
            Method::Phyxels => {
                let spacing = SIZE / (n - 1) as f32;
                let corner = Vec3::new(-0.5 * SIZE, DROP_FROM, -0.5 * SIZE);
                let mut b = PhyxelBody::block([n; 3], spacing, 1000.0, corner, s.phyxel)?;
                let cx = 0.0;
                for p in &mut b.positions {
                    p.x = cx + (p.x - cx) * s.stretch;
                }
                Body::Phyxels(b)
            }
            Method::ShapeMatching => {
                let center = Vec3::new(0.0, DROP_FROM + 0.5 * SIZE, 0.0);
                Body::ShapeMatching(DeformableBody::cube(n, SIZE, 1.0, center, s.params)?)
            }
        };
        Ok(Self {
            body,
            error: None,
            substeps: 0,
            built: (s.n, s.method),
        })
    }

    /// Takes the settings' parameters and advances by `dt`: shape matching in four sub-steps,
    /// phyxels in as many as the stability bound asks (at most `MAX_SUBSTEPS`).
    pub fn step(&mut self, s: &DeformablesSettings, dt: f32) {
        let result = match &mut self.body {
            Body::Phyxels(b) => {
                b.params = s.phyxel;
                let bound = b.stable_dt();
                let n = ((dt / bound).ceil() as usize).clamp(1, MAX_SUBSTEPS);
                self.substeps = n;
                let h = (dt / n as f32).min(bound);
                (0..n).try_for_each(|_| b.step(h))
            }
            Body::ShapeMatching(b) => {
                b.params = s.params;
                self.substeps = 4;
                (0..4).try_for_each(|_| b.step(dt / 4.0))
            }
        };
        if let Err(e) = result {
            self.error = Some(e.into());
        }
    }

    /// The particles' positions.
    pub fn positions(&self) -> &[Vec3] {
        match &self.body {
            Body::Phyxels(b) => &b.positions,
            Body::ShapeMatching(b) => &b.positions,
        }
    }

    /// The centre of mass (equal masses in both models).
    pub fn center_of_mass(&self) -> Vec3 {
        let p = self.positions();
        p.iter().sum::<Vec3>() / p.len().max(1) as f32
    }

    /// Pushes the particles within 0.5 m of `at` away from it (x–y plane).
    pub fn poke(&mut self, at: Vec2, speed: f32) -> usize {
        let (positions, velocities) = match &mut self.body {
            Body::Phyxels(b) => (&b.positions, &mut b.velocities),
            Body::ShapeMatching(b) => (&b.positions, &mut b.velocities),
        };
        let mut hit = 0;
        for (p, v) in positions.iter().zip(velocities.iter_mut()) {
            let d = p.truncate() - at;
            if d.length() < 0.5 {
                *v += (d.normalize_or_zero() * speed).extend(0.0);
                hit += 1;
            }
        }
        hit
    }
}

/// A 3×3 matrix by rows, scaled by `k`, for [`fmt_rows`].
fn rows(m: &Mat3, k: f32) -> [[f64; 3]; 3] {
    m.transpose()
        .to_cols_array_2d()
        .map(|r| r.map(|x| (x * k) as f64))
}

/// The panel's numbers for one phyxel (Skript 8.3, [MKN⁺04] §4).
pub fn phyxel_checks(s: &PhyxelSample) -> Vec<Check> {
    vec![
        Check::new("∇u", fmt_rows(rows(&s.displacement_gradient, 1.0))),
        Check::new("ε = ½(F^T F − I)", fmt_rows(rows(&s.strain, 1.0))),
        Check::new("σ (kPa)", fmt_rows(rows(&s.stress, 1e-3))),
        Check::new("det F", format!("{:.3}", s.volume_ratio)),
        Check::new("volume v_i (cm³)", format!("{:.3}", s.volume * 1e6)),
        Check::new("elastic force (N)", fmt3(s.force)),
    ]
}

/// Scene 8.3: deformables (Skript 8.3).
#[derive(Default)]
pub struct DeformablesScene {
    /// The settings.
    pub settings: DeformablesSettings,
    /// The body.
    pub state: Lazy<DeformablesState>,
}

impl super::SceneData for DeformablesScene {
    super::settings_field!(DeformablesSettings);
    const INFO: &'static SceneInfo = &SceneInfo::new("deformables", "8.3 Deformables").section(
        "Skript 8.3 (phyxels after [MKN+04]; shape matching, Müller et al. 2005, beside it)",
    );
    const PRESETS: &'static [(Preset, super::PresetFn<Self>)] = &[
        (super::LECTURE, |s| {
            s.settings = DeformablesSettings::lecture()
        }),
        (Preset::new("stretch", "Uniform stretch 10 %"), |s| {
            s.settings = DeformablesSettings::stretched()
        }),
        (Preset::new("shape-matching", "Shape matching"), |s| {
            s.settings = DeformablesSettings::shape_matching()
        }),
    ];
    // the main control: Young's modulus, which must reach the body being simulated.
    #[cfg(test)]
    const MAIN_CONTROL: super::MainControl<Self> =
        super::MainControl::<Self>::slider("Young's modulus E (Pa)", 1.0e5, |s| {
            s.settings.phyxel.young_modulus == 1.0e5
                && s.state.get().is_some_and(|st| match &st.body {
                    Body::Phyxels(b) => b.params.young_modulus == 1.0e5,
                    Body::ShapeMatching(_) => false,
                })
        });
    #[cfg(test)]
    fn shows(preset: &str) -> Option<Vec<String>> {
        Some(match preset {
            // E = 200 kPa, ν = 0.3: λ = 60/0.52 = 115.385 kPa, μ = 200/2.6 = 76.923 kPa
            "lecture" => vec![
                "model: phyxel elasticity [MKN+04], explicit steps".into(),
                "Lamé λ, μ (kPa) = 115.385, 76.923".into(),
            ],
            // x scaled by 1.1: ε_xx = ½(1.21 − 1) = 0.105; σ_xx = (λ + 2μ)·0.105
            // = 269.231·0.105 = 28.269 kPa, σ_yy = σ_zz = λ·0.105 = 12.115 kPa; det F = 1.1
            "stretch" => vec![
                "∇u = [[0.100, 0.000, 0.000], [0.000, 0.000, 0.000], [0.000, 0.000, 0.000]]".into(),
                "ε = ½(F^T F − I) = [[0.105, 0.000, 0.000], [0.000, 0.000, 0.000], [0.000, 0.000, \
                 0.000]]"
                    .into(),
                "σ (kPa) = [[28.269, 0.000, 0.000], [0.000, 12.115, 0.000], [0.000, 0.000, 12.115]]"
                    .into(),
                "det F = 1.100".into(),
            ],
            "shape-matching" => {
                vec!["model: shape matching (Müller et al. 2005), not the lecture's".into()]
            }
            _ => return None,
        })
    }

    fn after_preset(&mut self) {
        self.state = Lazy::Untried;
    }
}

impl super::Scene for DeformablesScene {
    fn animated(&self) -> bool {
        self.settings.clock.running()
    }

    fn update(&mut self, _gfx: Option<&crate::gfx::Gfx>, dt: f32) {
        let run = self.settings.clock.tick();
        let s = &self.settings;
        if self
            .state
            .get()
            .is_some_and(|st| st.built != (s.n, s.method))
        {
            self.state = Lazy::Untried;
        }
        if let Ok(st) = self.state.get_or_init(|| DeformablesState::new(s))
            && run
        {
            st.step(s, dt);
        }
    }

    fn panel(&mut self, ui: &mut egui::Ui) {
        let s = &mut self.settings;
        ui.heading("Deformables (Skript 8.3)");
        ui.horizontal(|ui| {
            ui.selectable_value(&mut s.method, Method::Phyxels, "phyxels [MKN+04]")
.on_hover_text("meshless finite elements (Müller et al. 2004): strain and stress per particle");
            ui.selectable_value(&mut s.method, Method::ShapeMatching, "shape matching")
.on_hover_text("meshless shape matching (Müller et al. 2005): particles pulled to a best-fit goal shape");
        });
        match s.method {
            Method::Phyxels => {
                ui.label("model: phyxel elasticity [MKN+04], explicit steps");
                let p = &mut s.phyxel;
                ui.add(
                    egui::Slider::new(&mut p.young_modulus, 1.0e4..=1.0e6)
                        .logarithmic(true)
                        .text("Young's modulus E (Pa)"),
                )
                .on_hover_text(crate::scenes::range_tip(
                    "the material's stiffness E, pascals",
                    1.0e4..=1.0e6,
                ));
                ui.add(egui::Slider::new(&mut p.poisson_ratio, 0.0..=0.45).text("Poisson ν"))
                    .on_hover_text(crate::scenes::range_tip(
                        "Poisson's ratio ν: how much the block narrows when stretched (no unit)",
                        0.0..=0.45,
                    ));
                ui.add(
                    egui::Slider::new(&mut p.volume_stiffness, 0.0..=5.0e4)
                        .text("volume stiffness k_v (Pa)"),
                )
                .on_hover_text(crate::scenes::range_tip(
                    "penalty that keeps each phyxel's volume, pascals",
                    0.0..=5.0e4,
                ));
                ui.add(egui::Slider::new(&mut p.damping, 0.0..=10.0).text("damping 1/s"))
                    .on_hover_text(crate::scenes::range_tip(
                        "velocity damping rate, 1/s",
                        0.0..=10.0,
                    ));
                let mut plastic = p.plasticity.is_some();
                if ui
                    .checkbox(&mut plastic, "plasticity (yield 0.05, creep 5/s)")
                    .on_hover_text(
                        "strain above 0.05 flows into the rest shape at 5/s, so a poke leaves a dent",
                    )
                    .changed()
                {
                    p.plasticity = plastic.then(Plasticity::default);
                }
                let (lambda, mu) = p.lame();
                ui.monospace(format!(
                    "Lamé λ, μ (kPa) = {:.3}, {:.3}",
                    lambda * 1e-3,
                    mu * 1e-3
                ));
            }
            Method::ShapeMatching => {
                ui.label("model: shape matching (Müller et al. 2005), not the lecture's");
                let p = &mut s.params;
                ui.add(egui::Slider::new(&mut p.stiffness, 0.0..=1.0).text("stiffness α"))
.on_hover_text(crate::scenes::range_tip("shape matching's α: the fraction of the way to the goal shape per step (no unit)", 0.0..=1.0));
                ui.add(egui::Slider::new(&mut p.linear_blend, 0.0..=1.0).text("linear blend β"))
                    .on_hover_text(crate::scenes::range_tip(
                        "shape matching's β: blend of the rigid (0) and linear (1) goal shapes",
                        0.0..=1.0,
                    ));
                ui.add(egui::Slider::new(&mut p.damping, 0.0..=0.5).text("damping"))
                    .on_hover_text(crate::scenes::range_tip(
                        "velocity damping per step (no unit)",
                        0.0..=0.5,
                    ));
            }
        }
        ui.add(egui::Slider::new(&mut s.poke, 0.0..=15.0).text("poke speed m/s"))
            .on_hover_text(crate::scenes::range_tip(
                "speed given to the poked particles, m/s",
                0.0..=15.0,
            ));
        ui.add(egui::Slider::new(&mut s.n, 2..=12).text("particles per side"))
            .on_hover_text(crate::scenes::range_tip(
                "particles per edge of the block; changing it rebuilds the block",
                2..=12,
            ));
        s.clock.ui(ui);
        if ui
            .button("Reset")
            .on_hover_text("start the simulation again from its initial state")
            .clicked()
        {
            self.state = Lazy::Untried;
        }
        ui.label("Click in the view to poke the body.");
        if let Some(e) = self.state.error() {
            super::error_label(ui, e);
        }
        let Some(st) = self.state.get_mut() else {
            return;
        };
        ui.monospace(format!("centre of mass = {}", fmt3(st.center_of_mass())));
        if let Some(e) = &st.error {
            super::error_label(ui, e);
        }
        match &mut st.body {
            Body::Phyxels(b) => {
                let bound = b.stable_dt();
                ui.monospace(format!(
                    "t = {:.3} s, stable Δt ≤ {:.2} ms, {} sub-steps per frame",
                    b.time(),
                    bound * 1e3,
                    st.substeps
                ));
                if st.substeps >= MAX_SUBSTEPS {
                    ui.label(
                        "(slow motion: the stiffness asks for more sub-steps than a frame has)",
                    );
                }
                let last = b.positions.len() - 1;
                s.inspect = s.inspect.min(last);
                ui.add(egui::Slider::new(&mut s.inspect, 0..=last).text("inspect phyxel"))
                    .on_hover_text(crate::scenes::range_tip(
                        "which phyxel's strain and stress the table shows (its index)",
                        0..=last,
                    ));
                match b.sample(s.inspect) {
                    Ok(x) => super::checks_ui(
                        ui,
                        "This phyxel (ringed), by cgar-sim",
                        &phyxel_checks(&x),
                    ),
                    Err(e) => super::error_label(ui, e),
                }
            }
            Body::ShapeMatching(b) => {
                ui.monospace(format!("deformation {:.4}", b.deformation()));
            }
        }
    }

    fn view(&mut self, ui: &mut egui::Ui, _gfx: Option<&crate::gfx::Gfx>) {
        let inspect = self.settings.inspect;
        let Some(st) = self.state.get_mut() else {
            return;
        };
        let (response, painter, canvas) = Canvas::allocate(
            ui,
            150.0,
            Vec2::new(0.0, 1.0),
            egui::Sense::click_and_drag(),
        );
        let left = canvas.to_screen(Vec2::new(-20.0, 0.0));
        let right = canvas.to_screen(Vec2::new(20.0, 0.0));
        painter.line_segment(
            [left, right],
            egui::Stroke::new(3.0, egui::Color32::from_gray(160)),
        );
        let dot = |p: Vec3, color: egui::Color32| {
            painter.circle_filled(canvas.to_screen(p.truncate()), 4.0, color)
        };
        match &mut st.body {
            Body::ShapeMatching(b) => {
                let goals = b.goals();
                for (p, g) in b.positions.iter().zip(&goals) {
                    painter.line_segment(
                        [
                            canvas.to_screen(p.truncate()),
                            canvas.to_screen(g.truncate()),
                        ],
                        egui::Stroke::new(1.0, egui::Color32::from_rgb(90, 90, 140)),
                    );
                }
                for p in &b.positions {
                    let shade = (150.0 + 100.0 * (p.z / SIZE).clamp(-0.5, 0.5)) as u8;
                    dot(*p, egui::Color32::from_rgb(shade, 120, 60));
                }
            }
            Body::Phyxels(b) => {
                // colour by the local volume change: blue compressed, red stretched
                for (i, det) in b.volume_ratios().into_iter().enumerate() {
                    let t = ((det - 1.0) * 10.0).clamp(-1.0, 1.0);
                    let red = (150.0 + 100.0 * t) as u8;
                    let blue = (150.0 - 100.0 * t) as u8;
                    dot(b.positions[i], egui::Color32::from_rgb(red, 130, blue));
                }
                if let Some(p) = b.positions.get(inspect) {
                    painter.circle_stroke(
                        canvas.to_screen(p.truncate()),
                        8.0,
                        egui::Stroke::new(2.0, egui::Color32::YELLOW),
                    );
                }
            }
        }
        if response.clicked()
            && let Some(pos) = response.interact_pointer_pos()
        {
            st.poke(canvas.to_world(pos), self.settings.poke);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn both_bodies_fall_to_the_ground_and_can_be_poked() {
        for s in [
            DeformablesSettings::lecture(),
            DeformablesSettings::shape_matching(),
        ] {
            let mut st = DeformablesState::new(&s).unwrap();
            for _ in 0..240 {
                st.step(&s, 1.0 / 60.0);
            }
            assert!(st.error.is_none(), "{:?}", st.error);
            let c = st.center_of_mass();
            // the 1 m block's centre rests near 0.5 m (a little lower: it sags)
            assert!(c.y > 0.3 && c.y < 0.6, "{:?} rests at {c}", s.method);
            assert!(st.positions().iter().all(|p| p.y >= 0.0));
            assert!(st.poke(c.truncate() + Vec2::new(-0.7, 0.0), 5.0) > 0);
        }
    }

    /// The stretch preset's phyxel by hand (as the panel shows): ε_xx = ½(1.1² − 1) = 0.105.
    #[test]
    fn the_stretch_preset_is_uniform() {
        let s = DeformablesSettings::stretched();
        let st = DeformablesState::new(&s).unwrap();
        let Body::Phyxels(b) = &st.body else {
            panic!("phyxels")
        };
        let x = b.sample(s.inspect).unwrap();
        assert!((x.strain.x_axis.x - 0.105).abs() < 1e-5);
        assert!((x.volume_ratio - 1.1).abs() < 1e-5);
    }
}
