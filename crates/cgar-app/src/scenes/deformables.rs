//! Scene 12: deformables (Skript 8.3) — a shape-matching blob (Müller et al. 2005) that falls,
//! bounces on the ground and can be poked with the mouse; stiffness α and the linear blend β
//! as sliders. Drawn in the x–y plane.

use cgar_sim::deformable::{DeformableBody, ShapeMatchingParams};
use glam::{Vec2, Vec3};

use super::Canvas;

/// Settings of the deformables scene.
#[derive(Debug, Clone, PartialEq)]
pub struct DeformablesSettings {
    /// Stiffness α ∈ [0, 1].
    pub stiffness: f32,
    /// Linear blend β ∈ [0, 1].
    pub linear_blend: f32,
    /// Velocity damping.
    pub damping: f32,
    /// Speed a poke gives, m/s.
    pub poke: f32,
    /// Particles per side.
    pub n: usize,
}

impl Default for DeformablesSettings {
    fn default() -> Self {
        Self {
            stiffness: 0.3,
            linear_blend: 0.3,
            damping: 0.02,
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
    pub error: Option<String>,
}

impl DeformablesState {
    /// A fresh blob above the ground.
    pub fn new(s: &DeformablesSettings) -> Result<Self, String> {
        let params = ShapeMatchingParams {
            stiffness: s.stiffness,
            linear_blend: s.linear_blend,
            damping: s.damping,
            ground: Some(0.0),
            ..Default::default()
        };
        let body =
            DeformableBody::cube(s.n.clamp(2, 12), 1.2, 1.0, Vec3::new(0.0, 2.0, 0.0), params)
                .map_err(|e| e.to_string())?;
        Ok(Self { body, error: None })
    }

    /// Copies the sliders and advances by `dt` in four sub-steps.
    pub fn step(&mut self, s: &DeformablesSettings, dt: f32) {
        self.body.params.stiffness = s.stiffness.clamp(0.0, 1.0);
        self.body.params.linear_blend = s.linear_blend.clamp(0.0, 1.0);
        self.body.params.damping = s.damping.clamp(0.0, 1.0);
        for _ in 0..4 {
            if let Err(e) = self.body.step(dt / 4.0) {
                self.error = Some(e.to_string());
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

/// The parameter panel.
pub fn deformables_panel_ui(
    ui: &mut egui::Ui,
    s: &mut DeformablesSettings,
    state: Option<&mut DeformablesState>,
) {
    ui.heading("Shape matching");
    ui.add(egui::Slider::new(&mut s.stiffness, 0.0..=1.0).text("stiffness α"));
    ui.add(egui::Slider::new(&mut s.linear_blend, 0.0..=1.0).text("linear blend β"));
    ui.add(egui::Slider::new(&mut s.damping, 0.0..=0.5).text("damping"));
    ui.add(egui::Slider::new(&mut s.poke, 0.0..=15.0).text("poke speed m/s"));
    ui.add(egui::Slider::new(&mut s.n, 2..=12).text("particles per side (reset)"));
    ui.label("Click in the view to poke the blob.");
    if let Some(st) = state {
        let c = st.body.center_of_mass();
        ui.monospace(format!(
            "centre of mass ({:.2}, {:.2}, {:.2})",
            c.x, c.y, c.z
        ));
        ui.monospace(format!("deformation {:.4}", st.body.deformation()));
        if let Some(e) = &st.error {
            ui.colored_label(egui::Color32::LIGHT_RED, e);
        }
    }
}

/// Steps and draws the blob (x–y projection).
pub fn deformables_view(
    ui: &mut egui::Ui,
    s: &mut DeformablesSettings,
    st: &mut DeformablesState,
    dt: f32,
) {
    st.step(s, dt);
    let (response, painter) =
        ui.allocate_painter(ui.available_size(), egui::Sense::click_and_drag());
    let canvas = Canvas {
        rect: response.rect,
        scale: 80.0,
        center: Vec2::new(0.0, 1.5),
    };
    canvas.grid(&painter);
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
        st.poke(canvas.to_world(pos), s.poke);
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
