//! Scene 8.3: deformables (Skript 8.3) — a shape-matching blob (Müller et al. 2005) that falls,
//! bounces on the ground and can be poked with the mouse; stiffness α and the linear blend β
//! as sliders. Drawn in the x–y plane.

use crate::error::AppError;
use cgar_sim::deformable::{DeformableBody, ShapeMatchingParams};
use glam::{Vec2, Vec3};

use super::SceneInfo;
use super::{Canvas, Lazy};

/// Settings of the deformables scene: the library's parameters and the scene's own.
#[derive(Debug, Clone, PartialEq)]
pub struct DeformablesSettings {
    /// Shape matching (stiffness α, linear blend β, damping, gravity, ground y = 0).
    pub params: ShapeMatchingParams,
    /// Speed a poke gives, m/s.
    pub poke: f32,
    /// Particles per side (a change rebuilds the blob).
    pub n: usize,
}

impl Default for DeformablesSettings {
    fn default() -> Self {
        Self {
            params: ShapeMatchingParams {
                stiffness: 0.3,
                linear_blend: 0.3,
                damping: 0.02,
                ground: Some(0.0),
                ..Default::default()
            },
            poke: 4.0,
            n: 6,
        }
    }
}

/// The body and its measurements.
pub struct DeformablesState {
    /// The simulation.
    pub body: DeformableBody,
    /// The last error.
    pub error: Option<AppError>,
    /// The particles per side it was built with.
    n: usize,
}

impl DeformablesState {
    /// A fresh blob above the ground.
    pub fn new(s: &DeformablesSettings) -> Result<Self, AppError> {
        let n = s.n.clamp(2, 12);
        let body = DeformableBody::cube(n, 1.2, 1.0, Vec3::new(0.0, 2.0, 0.0), s.params)?;
        Ok(Self {
            body,
            error: None,
            n: s.n,
        })
    }

    /// Takes the settings' parameters and advances by `dt` in four sub-steps.
    pub fn step(&mut self, s: &DeformablesSettings, dt: f32) {
        self.body.params = s.params;
        for _ in 0..4 {
            if let Err(e) = self.body.step(dt / 4.0) {
                self.error = Some(e.into());
                return;
            }
        }
    }

    /// Pushes the particles within 0.5 m of `at` away from it (x–y plane).
    pub fn poke(&mut self, at: Vec2, speed: f32) -> usize {
        let mut hit = 0;
        for (p, v) in self
            .body
            .positions
            .iter()
            .zip(self.body.velocities.iter_mut())
        {
            let d = p.truncate() - at;
            if d.length() < 0.5 {
                *v += (d.normalize_or_zero() * speed).extend(0.0);
                hit += 1;
            }
        }
        hit
    }
}

/// Scene 8.3: shape-matching deformables (Skript 8.3).
#[derive(Default)]
pub struct DeformablesScene {
    /// The settings.
    pub settings: DeformablesSettings,
    /// The blob.
    pub state: Lazy<DeformablesState>,
}

impl super::SceneData for DeformablesScene {
    const INFO: &'static SceneInfo = &SceneInfo::new("deformables", "8.3 Deformables").section(
        "Skript 8.3 (mesh-free deformables of particles; shape matching, Müller et al. 2005)",
    );
    const PRESETS: &'static [(super::Preset, super::PresetFn<Self>)] = &[(super::LECTURE, |s| {
        s.settings = DeformablesSettings::default()
    })];
    // the main control: the stiffness, which must reach the body being simulated.
    #[cfg(test)]
    const MAIN_CONTROL: super::MainControl<Self> =
        super::MainControl::<Self>::slider("stiffness α", 0.7, |s| {
            (s.settings.params.stiffness - 0.7).abs() < 1e-6
                && s.state
                    .get()
                    .is_some_and(|st| (st.body.params.stiffness - 0.7).abs() < 1e-6)
        });
    #[cfg(test)]
    fn shows(preset: &str) -> Option<Vec<String>> {
        Some(match preset {
            "lecture" => vec![],
            _ => return None,
        })
    }

    fn after_preset(&mut self) {
        self.state = Lazy::Untried;
    }
}

impl super::Scene for DeformablesScene {
    fn animated(&self) -> bool {
        true
    }

    fn update(&mut self, _gfx: Option<&crate::gfx::Gfx>, dt: f32) {
        if self.state.get().is_some_and(|st| st.n != self.settings.n) {
            self.state = Lazy::Untried;
        }
        let s = &self.settings;
        if let Ok(st) = self.state.get_or_init(|| DeformablesState::new(s)) {
            st.step(s, dt);
        }
    }

    fn panel(&mut self, ui: &mut egui::Ui) {
        let s = &mut self.settings;
        ui.heading("Shape matching (Skript 8.3)");
        ui.add(egui::Slider::new(&mut s.params.stiffness, 0.0..=1.0).text("stiffness α"));
        ui.add(egui::Slider::new(&mut s.params.linear_blend, 0.0..=1.0).text("linear blend β"));
        ui.add(egui::Slider::new(&mut s.params.damping, 0.0..=0.5).text("damping"));
        ui.add(egui::Slider::new(&mut s.poke, 0.0..=15.0).text("poke speed m/s"));
        ui.add(egui::Slider::new(&mut s.n, 2..=12).text("particles per side"));
        if ui.button("Reset blob").clicked() {
            self.state = Lazy::Untried;
        }
        ui.label("Click in the view to poke the blob.");
        if let Some(e) = self.state.error() {
            super::error_label(ui, e);
        }
        if let Some(st) = self.state.get_mut() {
            let c = st.body.center_of_mass();
            ui.monospace(format!(
                "centre of mass ({:.2}, {:.2}, {:.2})",
                c.x, c.y, c.z
            ));
            ui.monospace(format!("deformation {:.4}", st.body.deformation()));
            if let Some(e) = &st.error {
                super::error_label(ui, e);
            }
        }
    }

    fn view(&mut self, ui: &mut egui::Ui, _gfx: Option<&crate::gfx::Gfx>) {
        let Some(st) = self.state.get_mut() else {
            return;
        };
        let (response, painter, canvas) =
            Canvas::allocate(ui, 80.0, Vec2::new(0.0, 1.5), egui::Sense::click_and_drag());
        let left = canvas.to_screen(Vec2::new(-20.0, 0.0));
        let right = canvas.to_screen(Vec2::new(20.0, 0.0));
        painter.line_segment(
            [left, right],
            egui::Stroke::new(3.0, egui::Color32::from_gray(160)),
        );
        let goals = st.body.goals();
        for (p, g) in st.body.positions.iter().zip(&goals) {
            painter.line_segment(
                [
                    canvas.to_screen(p.truncate()),
                    canvas.to_screen(g.truncate()),
                ],
                egui::Stroke::new(1.0, egui::Color32::from_rgb(90, 90, 140)),
            );
        }
        for p in &st.body.positions {
            let shade = (150.0 + 100.0 * (p.z / 1.2).clamp(-0.5, 0.5)) as u8;
            painter.circle_filled(
                canvas.to_screen(p.truncate()),
                4.0,
                egui::Color32::from_rgb(shade, 120, 60),
            );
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
    fn blob_falls_to_the_ground_and_can_be_poked() {
        let s = DeformablesSettings::default();
        let mut st = DeformablesState::new(&s).unwrap();
        for _ in 0..240 {
            st.step(&s, 1.0 / 60.0);
        }
        let c = st.body.center_of_mass();
        assert!(c.y > 0.3 && c.y < 1.0, "rests on the ground: {c}");
        assert!(st.poke(c.truncate() + Vec2::new(-0.7, 0.0), 5.0) > 0);
        assert!(st.error.is_none());
    }
}
