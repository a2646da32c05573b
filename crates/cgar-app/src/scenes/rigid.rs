//! Scene 8.2: 2D rigid bodies — the lecture's single body under a force at a point (p, v, φ,
//! ω, I, τ, explicit Euler), and a box stack on the ground with contacts; click a box to push
//! it at that point (the angular impulse r × J is shown) (Skript 8.2).

use crate::error::AppError;
use cgar_sim::rigid::{RigidBody2d, Shape, World2d, WorldParams, torque};
use glam::{DVec2, Vec2};

use super::SceneInfo;
use super::single_body::{SingleBody, SingleBodySettings};
use super::{Canvas, Preset};

/// What the scene shows.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum RigidMode {
    /// The lecture's single body (Skript 8.2).
    SingleBody,
    /// A stack of boxes with contacts and friction (beyond the lecture).
    Contacts,
}

/// Settings of the rigid-body scene (plain data; the world lives in [`RigidScene`]).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RigidSettings {
    /// Boxes in the stack.
    pub boxes: usize,
    /// Restitution of the boxes.
    pub restitution: f64,
    /// Friction of every body.
    pub friction: f64,
    /// Impulse of a click in N·s.
    pub push: f64,
    /// The contact solver's parameters (gravity, iterations, Baumgarte, slop …).
    pub world: WorldParams,
}

impl Default for RigidSettings {
    fn default() -> Self {
        Self {
            boxes: 5,
            restitution: 0.1,
            friction: 0.6,
            push: 3.0,
            world: WorldParams::default(),
        }
    }
}

impl RigidSettings {
    /// The stack these settings describe, at rest on the ground.
    pub fn build(&self) -> World2d {
        let mut w = World2d::new(self.world);
        if let Ok(mut g) = RigidBody2d::fixed(
            Shape::Rectangle {
                width: 30.0,
                height: 1.0,
            },
            DVec2::new(0.0, -0.5),
        ) {
            g.friction = self.friction;
            w.add(g);
        }
        for k in 0..self.boxes {
            if let Ok(b) = RigidBody2d::new(
                Shape::Rectangle {
                    width: 1.0,
                    height: 1.0,
                },
                1.0,
            ) {
                let mut b = b.at(DVec2::new(0.05 * k as f64, 0.5 + k as f64), 0.0);
                b.restitution = self.restitution;
                b.friction = self.friction;
                w.add(b);
            }
        }
        w
    }
}

/// Scene 8.2: 2D rigid bodies (Skript 8.2).
pub struct RigidScene {
    /// The settings.
    pub settings: RigidSettings,
    /// The simulation.
    pub world: World2d,
    /// The last push: point and angular impulse r × J (N·m·s), for display.
    pub last_push: Option<(Vec2, f64)>,
    /// Why the last step failed, if it did.
    pub error: Option<AppError>,
    /// Single body or contact world.
    pub mode: RigidMode,
    /// The lecture's single body.
    pub single: SingleBody,
    built_from: RigidSettings,
    /// Pause and single step of the box stack (the single body has its own run and step).
    pub clock: super::Clock,
}

impl Default for RigidScene {
    fn default() -> Self {
        let settings = RigidSettings::default();
        Self {
            world: settings.build(),
            built_from: settings.clone(),
            settings,
            last_push: None,
            error: None,
            mode: RigidMode::Contacts,
            single: SingleBody::default(),
            clock: super::Clock::default(),
        }
    }
}

impl RigidScene {
    /// Rebuilds the stack from the settings.
    pub fn reset(&mut self) {
        self.world = self.settings.build();
        self.built_from = self.settings.clone();
        self.last_push = None;
        self.error = None;
    }

    /// Pushes the body under `p` (world) — whatever its shape — with a horizontal impulse,
    /// applied as a force over the next step of `dt` at that point.
    pub fn push_at(&mut self, p: Vec2, dt: f64) {
        let q = DVec2::new(p.x as f64, p.y as f64);
        let impulse = DVec2::new(self.settings.push, 0.0);
        if let Some(b) = self
            .world
            .bodies
            .iter_mut()
            .find(|b| !b.is_static() && b.contains(q))
            && b.apply_force_at(impulse / dt, q).is_ok()
        {
            self.last_push = Some((p, torque(q - b.position, impulse)));
        }
    }
}

impl super::SceneData for RigidScene {
    super::settings_field!(RigidSettings);
    const INFO: &'static SceneInfo = &SceneInfo::new("rigid-bodies", "8.2 Rigid bodies 2D")
        .section("Skript 8.2 (state x = (p, v, φ, ω), τ = r_x F_y − r_y F_x)");
    const PRESETS: &'static [(Preset, super::PresetFn<Self>)] = &[
        (super::LECTURE, |s| {
            s.mode = RigidMode::SingleBody;
            s.single = SingleBody::default();
        }),
        (
            Preset::new("point-masses", "point masses, left half 3× denser"),
            |s| {
                s.mode = RigidMode::SingleBody;
                s.single = SingleBody::new(SingleBodySettings {
                    left_density: 3.0,
                    ..SingleBodySettings::default()
                });
            },
        ),
        (Preset::new("stack", "box stack with contacts"), |s| {
            s.mode = RigidMode::Contacts;
            s.settings = RigidSettings::default();
            s.reset();
        }),
    ];
    // the main control: the number of boxes, which must reach the world (and its ground).
    #[cfg(test)]
    const MAIN_CONTROL: super::MainControl<Self> =
        super::MainControl::<Self>::slider("boxes", 3.0, |s| {
            s.settings.boxes == 3 && s.world.bodies.len() == 4
        });
    #[cfg(test)]
    fn shows(preset: &str) -> Option<Vec<String>> {
        Some(match preset {
            // I = m(b² + h²)/12 = 1.25/12, τ = r_x F_y − r_y F_x = 0.5·1
            "lecture" => vec![
                format!("I = {:.4} kg·m²", 1.25 / 12.0),
                "τ = 0.5000 N·m".into(),
                "ω = 0.0000 rad/s".into(),
            ],
            // 16 masses: the left 8 of 3/32 kg, the right 8 of 1/32 kg (by hand in
            // single_body's tests): p₀ = (−0.125, 0), the printed sum over n = 16 gives
            // (−0.125/16, 0), I = 0.08203
            "point-masses" => vec![
                "p₀ = Σ m_i r_i / Σ m_i = (-0.125, 0.000) m".into(),
                "Σ m_i r_i / n (as printed, lecture_notes 6) = (-0.008, 0.000) m".into(),
                "I = Σ m_i |r_i − p₀|² = 0.0820 kg·m²".into(),
            ],
            "stack" => vec!["~contacts = ".into()],
            _ => return None,
        })
    }
}

impl super::Scene for RigidScene {
    fn animated(&self) -> bool {
        match self.mode {
            RigidMode::SingleBody => self.single.running,
            RigidMode::Contacts => self.clock.running(),
        }
    }

    fn update(&mut self, _gfx: Option<&crate::gfx::Gfx>, dt: f32) {
        if self.mode == RigidMode::SingleBody {
            self.single.update();
            return;
        }
        if self.settings != self.built_from {
            self.reset();
        }
        if self.clock.tick()
            && self.error.is_none()
            && let Err(e) = self.world.step(dt as f64)
        {
            self.error = Some(e.into());
        }
    }

    fn panel(&mut self, ui: &mut egui::Ui) {
        ui.heading("Rigid bodies 2D (Skript 8.2)");
        ui.horizontal(|ui| {
            ui.selectable_value(
                &mut self.mode,
                RigidMode::SingleBody,
                "single body (lecture)",
            )
            .on_hover_text("one rigid body under a force at a point (Skript 8.2)");
            ui.selectable_value(&mut self.mode, RigidMode::Contacts, "box stack")
                .on_hover_text("boxes stacked under gravity with contacts and friction");
        });
        if self.mode == RigidMode::SingleBody {
            self.single.panel(ui);
            return;
        }
        let s = &mut self.settings;
        ui.label("Click a body to push it sideways at that point.");
        self.clock.ui(ui);
        ui.add(egui::Slider::new(&mut s.boxes, 1..=12).text("boxes"))
            .on_hover_text(crate::scenes::range_tip(
                "boxes in the stack; changing it resets the stack",
                1..=12,
            ));
        ui.add(egui::Slider::new(&mut s.restitution, 0.0..=1.0).text("restitution"))
            .on_hover_text(crate::scenes::range_tip(
                "coefficient of restitution e: 0 no bounce, 1 elastic",
                0.0..=1.0,
            ));
        ui.add(egui::Slider::new(&mut s.friction, 0.0..=1.5).text("friction"))
            .on_hover_text(crate::scenes::range_tip(
                "Coulomb friction coefficient μ (no unit)",
                0.0..=1.5,
            ));
        ui.add(egui::Slider::new(&mut s.push, 0.5..=10.0).text("push impulse N·s"))
            .on_hover_text(crate::scenes::range_tip(
                "impulse a click gives the box under the pointer, N·s",
                0.5..=10.0,
            ));
        ui.add(
            egui::Slider::new(&mut s.world.velocity_iterations, 1..=50).text("solver iterations"),
        )
        .on_hover_text(crate::scenes::range_tip(
            "velocity iterations of the contact solver per step",
            1..=50,
        ));
        if ui
            .button("reset")
            .on_hover_text("rebuild the stack at rest")
            .clicked()
        {
            self.reset();
        }
        ui.separator();
        ui.monospace(format!(
            "t = {:.2} s, contacts = {}",
            self.world.time(),
            self.world.contact_count()
        ));
        if let Some((p, l)) = self.last_push {
            ui.monospace(format!(
                "push J at ({:.2}, {:.2}): angular impulse r_x J_y − r_y J_x = {l:.2} N·m·s",
                p.x, p.y
            ));
        }
    }

    fn view(&mut self, ui: &mut egui::Ui, _gfx: Option<&crate::gfx::Gfx>) {
        if self.mode == RigidMode::SingleBody {
            self.single.view(ui);
            return;
        }
        let (response, painter, canvas) =
            Canvas::allocate(ui, 40.0, Vec2::new(0.0, 4.0), egui::Sense::click());
        if let Some(p) = response
            .interact_pointer_pos()
            .filter(|_| response.clicked())
        {
            self.push_at(canvas.to_world(p), super::FRAME_DT as f64);
        }
        if let Some(e) = &self.error {
            painter.text(
                response.rect.center(),
                egui::Align2::CENTER_CENTER,
                format!("{e} — press reset"),
                egui::FontId::proportional(16.0),
                egui::Color32::LIGHT_RED,
            );
        }
        for b in &self.world.bodies {
            if let Some(poly) = b.shape.polygon() {
                let pts: Vec<egui::Pos2> = poly
                    .vertices()
                    .iter()
                    .map(|v| {
                        let w = b.world_point(*v);
                        canvas.to_screen(Vec2::new(w.x as f32, w.y as f32))
                    })
                    .collect();
                let fill = if b.is_static() {
                    egui::Color32::from_gray(70)
                } else {
                    egui::Color32::from_rgb(200, 140, 70)
                };
                painter.add(egui::Shape::convex_polygon(
                    pts,
                    fill,
                    egui::Stroke::new(1.0, egui::Color32::from_gray(20)),
                ));
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Paused, the stack stands still frame after frame; Step advances it by exactly one
    /// frame (the state equals one unpaused frame's, bit for bit), then it stands still again.
    #[test]
    fn pause_and_step_hold_and_advance_time() {
        use crate::scenes::Scene;
        let bits = |s: &RigidScene| {
            s.world
                .bodies
                .iter()
                .flat_map(|b| [b.position.x, b.position.y, b.angle, b.velocity.y])
                .map(f64::to_bits)
                .collect::<Vec<_>>()
        };
        let mut running = RigidScene::default();
        let mut paused = RigidScene::default();
        paused.clock.paused = true;
        let start = bits(&paused);
        for _ in 0..5 {
            paused.update(None, 1.0 / 60.0);
        }
        assert_eq!(bits(&paused), start, "time passed while paused");
        assert!(!paused.animated());
        running.update(None, 1.0 / 60.0);
        paused.clock = crate::scenes::Clock {
            paused: true,
            ..Default::default()
        };
        // the Step button's effect, without a UI
        paused.clock.step_for_test();
        assert!(paused.animated(), "a pending step asks for a frame");
        paused.update(None, 1.0 / 60.0);
        assert_eq!(bits(&paused), bits(&running), "one step is one frame");
        assert_ne!(bits(&paused), start);
        paused.update(None, 1.0 / 60.0);
        assert_eq!(bits(&paused), bits(&running), "and then it holds again");
    }

    #[test]
    fn the_stack_settles_and_a_push_moves_a_box() {
        use crate::scenes::Scene;
        let mut s = RigidScene::default();
        for _ in 0..240 {
            s.update(None, 1.0 / 60.0);
        }
        let before = s.world.bodies[1].position;
        // below the bottom box's centre: r = (−0.05·0, −0.3), J = (3, 0): r_x J_y − r_y J_x = 0.9
        s.push_at(
            Vec2::new(before.x as f32, before.y as f32 - 0.3),
            1.0 / 60.0,
        );
        let (_, l) = s.last_push.expect("the click hit the bottom box");
        assert!((l - 0.9).abs() < 1e-3, "{l}");
        s.update(None, 1.0 / 60.0);
        assert!(s.world.bodies[1].position.x > before.x);
        // empty space pushes nothing
        s.last_push = None;
        s.push_at(Vec2::new(10.0, 10.0), 1.0 / 60.0);
        assert!(s.last_push.is_none());
        // a settings change rebuilds the stack
        s.settings.boxes = 3;
        s.update(None, 1.0 / 60.0);
        assert_eq!(s.world.bodies.len(), 4);
    }
}
