//! Scene 11: 2D rigid bodies — a box stack on the ground; click a box to push it at that
//! point (the torque r × F is shown) (Skript 8.2).

use cgar_sim::rigid::{RigidBody2d, Shape, World2d, WorldParams, torque};
use glam::{DVec2, Vec2};

use super::Canvas;

/// Settings and state of the rigid-body scene.
#[derive(Debug, Clone)]
pub struct RigidSettings {
    /// Boxes in the stack.
    pub boxes: usize,
    /// Restitution of the boxes.
    pub restitution: f64,
    /// Friction of every body.
    pub friction: f64,
    /// Impulse of a click in N·s.
    pub push: f64,
    /// The simulation.
    pub world: World2d,
    /// The last push: point and torque, for display.
    pub last_push: Option<(Vec2, f64)>,
}

impl Default for RigidSettings {
    fn default() -> Self {
        let mut s = Self {
            boxes: 5,
            restitution: 0.1,
            friction: 0.6,
            push: 3.0,
            world: World2d::default(),
            last_push: None,
        };
        s.reset();
        s
    }
}

impl RigidSettings {
    /// Rebuilds the stack.
    pub fn reset(&mut self) {
        let mut w = World2d::new(WorldParams::default());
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
        self.world = w;
        self.last_push = None;
    }

    /// Pushes the body under `p` (world) with a horizontal impulse, applied as a force over
    /// one step at that point.
    pub fn push_at(&mut self, p: Vec2, dt: f64) {
        let q = DVec2::new(p.x as f64, p.y as f64);
        for b in self.world.bodies.iter_mut().filter(|b| !b.is_static()) {
            let local = DVec2::from_angle(-b.angle).rotate(q - b.position);
            if local.x.abs() <= 0.5 && local.y.abs() <= 0.5 {
                let force = DVec2::new(self.push / dt, 0.0);
                if b.apply_force_at(force, q).is_ok() {
                    self.last_push = Some((p, torque(q - b.position, DVec2::new(self.push, 0.0))));
                }
                return;
            }
        }
    }
}

/// The parameter panel.
pub fn rigid_panel_ui(ui: &mut egui::Ui, s: &mut RigidSettings) {
    ui.heading("Rigid bodies 2D (Skript 8.2)");
    ui.label("Click a box to push it sideways at that point.");
    let mut changed = ui
        .add(egui::Slider::new(&mut s.boxes, 1..=12).text("boxes"))
        .changed();
    changed |= ui
        .add(egui::Slider::new(&mut s.restitution, 0.0..=1.0).text("restitution"))
        .changed();
    changed |= ui
        .add(egui::Slider::new(&mut s.friction, 0.0..=1.5).text("friction"))
        .changed();
    ui.add(egui::Slider::new(&mut s.push, 0.5..=10.0).text("push impulse N·s"));
    if ui.button("reset").clicked() || changed {
        s.reset();
    }
    ui.separator();
    ui.monospace(format!(
        "t = {:.2} s, contacts = {}",
        s.world.time(),
        s.world.contact_count()
    ));
    if let Some((p, tau)) = s.last_push {
        ui.monospace(format!(
            "push at ({:.2}, {:.2}): τ = r_x F_y − r_y F_x = {tau:.2} N·m·s",
            p.x, p.y
        ));
    }
}

/// The canvas; advances the world by `dt` each frame.
pub fn rigid_view(ui: &mut egui::Ui, s: &mut RigidSettings, dt: f64) {
    let (response, painter) = ui.allocate_painter(ui.available_size(), egui::Sense::click());
    let canvas = Canvas {
        rect: response.rect,
        scale: 40.0,
        center: Vec2::new(0.0, 4.0),
    };
    canvas.grid(&painter);
    if let Some(p) = response
        .interact_pointer_pos()
        .filter(|_| response.clicked())
    {
        s.push_at(canvas.to_world(p), dt);
    }
    if let Err(e) = s.world.step(dt) {
        painter.text(
            response.rect.center(),
            egui::Align2::CENTER_CENTER,
            format!("{e} — press reset"),
            egui::FontId::proportional(16.0),
            egui::Color32::LIGHT_RED,
        );
    }
    for b in &s.world.bodies {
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
    ui.ctx().request_repaint();
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_stack_settles_and_a_push_moves_a_box() {
        let mut s = RigidSettings::default();
        for _ in 0..240 {
            s.world.step(1.0 / 60.0).unwrap();
        }
        let before = s.world.bodies[1].position;
        s.push_at(Vec2::new(0.0, 0.5), 1.0 / 60.0);
        assert!(s.last_push.is_some());
        s.world.step(1.0 / 60.0).unwrap();
        assert!(s.world.bodies[1].position.x > before.x);
    }
}
