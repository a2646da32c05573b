//! The lecture's single rigid body (Skript 8.2), shown in the rigid-body scene next to the
//! contact world: a rectangle of mass m with a constant force F acting at a point r fixed in
//! the body; state x = (p, v, φ, ω), ẋ = (v, F/m, ω, τ/I) with τ = r_x F_y − r_y F_x and
//! I = m(b² + h²)/12, advanced by cgar-sim's integrators (explicit Euler, as the lecture says).

use crate::error::AppError;
use cgar_sim::integrator::{Integrator, Scratch, step};
use cgar_sim::rigid::{BodyFixedForce, ForcedBody, Shape, point_masses, torque};
use glam::DVec2;

use super::{Canvas, Check, fmt2};

/// The body and its load (plain data).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SingleBodySettings {
    /// Mass m in kg. Default 1.
    pub mass: f64,
    /// Width b in m. Default 1.
    pub width: f64,
    /// Height h in m. Default 0.5.
    pub height: f64,
    /// The force F in N (world frame). Default (0, 1).
    pub force: DVec2,
    /// Where F acts, r in the body's frame from the centre of mass, m. Default (0.5, 0).
    pub point_in_body: DVec2,
    /// Time step Δt in s. Default 1/60.
    pub dt: f64,
    /// The integrator. Default explicit Euler (Skript 8.2).
    pub integrator: Integrator,
    /// The body as n×n point masses at its cells' centres (the panel's sums). Default 4.
    pub points_per_side: usize,
    /// How much denser the left half is than the right (1 = uniform). Default 1.
    pub left_density: f64,
}

impl Default for SingleBodySettings {
    fn default() -> Self {
        Self {
            mass: 1.0,
            width: 1.0,
            height: 0.5,
            force: DVec2::new(0.0, 1.0),
            point_in_body: DVec2::new(0.5, 0.0),
            dt: 1.0 / 60.0,
            integrator: Integrator::ExplicitEuler,
            points_per_side: 4,
            left_density: 1.0,
        }
    }
}

impl SingleBodySettings {
    /// The body as point masses in its own frame: n×n cell centres, the left half's masses
    /// `left_density` times the right's, all together `mass`.
    pub fn point_masses(&self) -> Vec<(f64, DVec2)> {
        let n = self.points_per_side.clamp(1, 32);
        let (b, h) = (self.width, self.height);
        let weight = |x: f64| if x < 0.0 { self.left_density } else { 1.0 };
        let mut pts = Vec::with_capacity(n * n);
        for i in 0..n {
            for j in 0..n {
                let x = ((i as f64 + 0.5) / n as f64 - 0.5) * b;
                let y = ((j as f64 + 0.5) / n as f64 - 0.5) * h;
                pts.push((weight(x), DVec2::new(x, y)));
            }
        }
        let total: f64 = pts.iter().map(|p| p.0).sum();
        pts.iter()
            .map(|&(w, r)| (self.mass * w / total, r))
            .collect()
    }
}

/// The body's state and its time.
#[derive(Debug, Clone)]
pub struct SingleBody {
    /// The settings it was built from.
    pub settings: SingleBodySettings,
    /// q = (p_x, p_y, φ) in m, m, rad.
    pub q: Vec<f64>,
    /// v = (v_x, v_y, ω) in m/s, m/s, rad/s.
    pub v: Vec<f64>,
    /// Simulated time in s.
    pub time: f64,
    /// Whether it advances every frame.
    pub running: bool,
    /// Why the last step failed.
    pub error: Option<AppError>,
    scratch: Scratch<f64>,
}

impl Default for SingleBody {
    fn default() -> Self {
        Self::new(SingleBodySettings::default())
    }
}

impl SingleBody {
    /// The body at rest at the origin, not running.
    pub fn new(settings: SingleBodySettings) -> Self {
        Self {
            settings,
            q: vec![0.0; 3],
            v: vec![0.0; 3],
            time: 0.0,
            running: false,
            error: None,
            scratch: Scratch::default(),
        }
    }

    fn shape(&self) -> Shape {
        Shape::Rectangle {
            width: self.settings.width,
            height: self.settings.height,
        }
    }

    /// I = m(b² + h²)/12 (Skript 8.2), through cgar-sim's shape.
    pub fn inertia(&self) -> f64 {
        self.shape().inertia(self.settings.mass)
    }

    /// r in world coordinates (turned with the body).
    pub fn r_in_world(&self) -> DVec2 {
        DVec2::from_angle(self.q[2]).rotate(self.settings.point_in_body)
    }

    /// τ = r_x F_y − r_y F_x at the current angle, N·m.
    pub fn torque(&self) -> f64 {
        torque(self.r_in_world(), self.settings.force)
    }

    /// One step of Δt; an error (and no change) for bad parameters or an unstable step.
    pub fn step(&mut self) -> Result<(), AppError> {
        let s = &self.settings;
        let ok = |x: f64| x.is_finite() && x > 0.0;
        if !(ok(s.mass) && ok(s.width) && ok(s.height)) {
            return Err(AppError::setting(
                "mass, width and height must be positive and finite",
            ));
        }
        if !(s.force.is_finite() && s.point_in_body.is_finite()) {
            return Err(AppError::setting("force and point must be finite"));
        }
        let sys = ForcedBody {
            inv_mass: 1.0 / s.mass,
            inv_inertia: 1.0 / self.inertia(),
            load: BodyFixedForce {
                force: s.force,
                point_in_body: s.point_in_body,
            },
        };
        step(
            s.integrator,
            &sys,
            self.time,
            s.dt,
            &mut self.q,
            &mut self.v,
            &mut self.scratch,
        )?;
        self.time += s.dt;
        Ok(())
    }

    /// The panel's numbers.
    pub fn checks(&self) -> Vec<Check> {
        let i = self.inertia();
        let tau = self.torque();
        vec![
            Check::new("t", format!("{:.3} s", self.time)),
            Check::new("p", format!("{} m", fmt2(DVec2::new(self.q[0], self.q[1])))),
            Check::new(
                "v",
                format!("{} m/s", fmt2(DVec2::new(self.v[0], self.v[1]))),
            ),
            Check::new("φ", format!("{:.4} rad", self.q[2])),
            Check::new("ω", format!("{:.4} rad/s", self.v[2])),
            Check::new("I", format!("{i:.4} kg·m²")),
            Check::new("τ", format!("{tau:.4} N·m")),
            Check::new("α = τ/I", format!("{:.4} rad/s²", tau / i)),
        ]
    }

    /// The body as point masses (Skript 8.2): Σ mᵢ, p₀, the printed Σ mᵢ rᵢ / n, I by the sum.
    pub fn point_mass_checks(&self) -> Result<Vec<Check>, AppError> {
        let pts = self.settings.point_masses();
        let props = point_masses(&pts)?;
        let moment: DVec2 = pts.iter().map(|&(m, r)| m * r).sum();
        Ok(vec![
            Check::new("n", pts.len().to_string()),
            Check::new("Σ m_i", format!("{:.4} kg", props.mass)),
            Check::new(
                "p₀ = Σ m_i r_i / Σ m_i",
                format!("{} m", fmt2(props.center_of_mass)),
            ),
            Check::new(
                "Σ m_i r_i / n (as printed, lecture_notes 6)",
                format!("{} m", fmt2(moment / pts.len() as f64)),
            ),
            Check::new(
                "I = Σ m_i |r_i − p₀|²",
                format!("{:.4} kg·m²", props.inertia),
            ),
        ])
    }

    /// The controls and numbers.
    pub fn panel(&mut self, ui: &mut egui::Ui) {
        let s = &mut self.settings;
        ui.label("A rectangle under a force F at a point r fixed in the body (Skript 8.2).");
        ui.add(egui::Slider::new(&mut s.mass, 0.1..=10.0).text("mass m kg"))
            .on_hover_text(crate::scenes::range_tip("the body's mass, kg", 0.1..=10.0));
        ui.add(egui::Slider::new(&mut s.width, 0.1..=3.0).text("width b m"))
            .on_hover_text(crate::scenes::range_tip(
                "the box's width b, metres",
                0.1..=3.0,
            ));
        ui.add(egui::Slider::new(&mut s.height, 0.1..=3.0).text("height h m"))
            .on_hover_text(crate::scenes::range_tip(
                "the box's height h, metres",
                0.1..=3.0,
            ));
        for (label, v) in [("F N", &mut s.force), ("r in body m", &mut s.point_in_body)] {
            ui.horizontal(|ui| {
                let l = ui.label(label).id;
                let tip = if label == "F N" {
                    "the force on the body (x, y), newtons"
                } else {
                    "where the force acts, in body coordinates (x, y), metres"
                };
                ui.add(egui::DragValue::new(&mut v.x).speed(0.05))
                    .labelled_by(l)
                    .on_hover_text(tip);
                ui.add(egui::DragValue::new(&mut v.y).speed(0.05))
                    .labelled_by(l)
                    .on_hover_text(tip);
            });
        }
        ui.add(
            egui::Slider::new(&mut s.dt, 0.001..=0.1)
                .logarithmic(true)
                .text("Δt s"),
        )
        .on_hover_text(crate::scenes::range_tip(
            "time step of one integration step, seconds",
            0.001..=0.1,
        ));
        ui.horizontal(|ui| {
            for i in [
                Integrator::ExplicitEuler,
                Integrator::SymplecticEuler,
                Integrator::Rk4,
            ] {
                ui.radio_value(&mut s.integrator, i, i.name())
                    .on_hover_text(super::integrator_tip(i));
            }
        });
        ui.horizontal(|ui| {
            ui.checkbox(&mut self.running, "run")
                .on_hover_text("keep stepping every frame");
            if ui
                .button("step")
                .on_hover_text("advance one time step")
                .clicked()
            {
                self.error = self.step().err();
            }
            if ui
                .button("restart")
                .on_hover_text("put the body back at its start")
                .clicked()
            {
                *self = Self::new(self.settings.clone());
            }
        });
        if let Some(e) = &self.error {
            super::error_label(ui, e);
        }
        super::checks_ui(ui, "State x = (p, v, φ, ω)", &self.checks());
        ui.separator();
        let s = &mut self.settings;
        ui.add(egui::Slider::new(&mut s.points_per_side, 1..=16).text("point masses per side"))
            .on_hover_text(crate::scenes::range_tip(
                "point masses per side of the body's grid (Skript 8.2's sums)",
                1..=16,
            ));
        ui.add(
            egui::Slider::new(&mut s.left_density, 0.25..=4.0)
                .logarithmic(true)
                .text("left half's density ×"),
        )
        .on_hover_text(crate::scenes::range_tip(
            "how many times denser the left half is than the right",
            0.25..=4.0,
        ));
        ui.label(
            egui::RichText::new(
                "(the motion above stays the uniform rectangle's: I = m(b² + h²)/12 about its \
                 middle)",
            )
            .small(),
        );
        match self.point_mass_checks() {
            Ok(rows) => super::checks_ui(ui, "The body as point masses (body frame)", &rows),
            Err(e) => super::error_label(ui, e),
        }
    }

    /// Advances one frame when running.
    pub fn update(&mut self) {
        if self.running && self.error.is_none() {
            self.error = self.step().err();
        }
    }

    /// Draws the body, its centre of mass and the force at r.
    pub fn view(&self, ui: &mut egui::Ui) {
        let (response, painter) = ui.allocate_painter(ui.available_size(), egui::Sense::hover());
        // follow the body
        let p = DVec2::new(self.q[0], self.q[1]);
        let canvas = Canvas {
            rect: response.rect,
            scale: 120.0,
            center: p.as_vec2(),
        };
        canvas.grid(&painter);
        let to = |w: DVec2| canvas.to_screen(w.as_vec2());
        let (hb, hh) = (self.settings.width / 2.0, self.settings.height / 2.0);
        let rot = DVec2::from_angle(self.q[2]);
        let corners: Vec<egui::Pos2> = [(-hb, -hh), (hb, -hh), (hb, hh), (-hb, hh)]
            .into_iter()
            .map(|(x, y)| to(p + rot.rotate(DVec2::new(x, y))))
            .collect();
        painter.add(egui::Shape::convex_polygon(
            corners,
            egui::Color32::from_rgb(200, 140, 70),
            egui::Stroke::new(1.0, egui::Color32::from_gray(20)),
        ));
        // the point masses, their area by mass, and their centre p₀ (a ring)
        let pts = self.settings.point_masses();
        let largest = pts.iter().map(|q| q.0).fold(0.0, f64::max);
        for &(m, r) in &pts {
            let radius = 1.0 + 3.0 * (m / largest).sqrt() as f32;
            painter.circle_filled(
                to(p + rot.rotate(r)),
                radius,
                egui::Color32::from_rgb(90, 60, 30),
            );
        }
        if let Ok(props) = point_masses(&pts) {
            painter.circle_stroke(
                to(p + rot.rotate(props.center_of_mass)),
                7.0,
                egui::Stroke::new(2.0, egui::Color32::from_rgb(120, 200, 255)),
            );
        }
        painter.circle_filled(to(p), 4.0, egui::Color32::WHITE);
        let at = p + self.r_in_world();
        let f = self.settings.force;
        painter.arrow(
            to(at),
            to(at + f * 0.5) - to(at),
            egui::Stroke::new(3.0, egui::Color32::from_rgb(230, 70, 60)),
        );
        painter.line_segment(
            [to(p), to(at)],
            egui::Stroke::new(1.5, egui::Color32::from_rgb(120, 220, 120)),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// By hand: I = 1·(1² + 0.5²)/12 = 0.104 17 kg·m², τ = 0.5·1 − 0·0 = 0.5 N·m; one explicit
    /// Euler step moves nothing (old velocities) and gives ω = Δt·τ/I, v = Δt·F/m.
    #[test]
    fn one_explicit_euler_step_by_hand() {
        let mut b = SingleBody::default();
        let i = 1.25 / 12.0;
        assert!((b.inertia() - i).abs() < 1e-12);
        assert!((b.torque() - 0.5).abs() < 1e-12);
        b.step().unwrap();
        let dt = 1.0 / 60.0;
        assert_eq!(
            b.q,
            vec![0.0; 3],
            "explicit Euler moves with the old velocity"
        );
        assert!((b.v[2] - dt * 0.5 / i).abs() < 1e-12);
        assert!((b.v[1] - dt).abs() < 1e-12 && b.v[0] == 0.0);
        // a force through the centre of mass turns nothing
        let mut c = SingleBody::new(SingleBodySettings {
            point_in_body: DVec2::ZERO,
            ..Default::default()
        });
        c.step().unwrap();
        assert_eq!(c.v[2], 0.0);
        // a force to the left at the top turns counter-clockwise: τ = 0·0 − 0.25·(−1) > 0
        let d = SingleBody::new(SingleBodySettings {
            force: DVec2::new(-1.0, 0.0),
            point_in_body: DVec2::new(0.0, 0.25),
            ..Default::default()
        });
        assert!((d.torque() - 0.25).abs() < 1e-12);
    }

    /// The point-mass preset by hand: 4×4 cells of 0.25 × 0.125 m, the left columns' masses
    /// 3/32 kg, the right's 1/32 kg. Σ mᵢ xᵢ = 4·(3/32)(−0.5) + 4·(1/32)(0.5) = −0.125, so
    /// p₀ = (−0.125, 0); Σ mᵢ y² = 1·(0.1875² + 0.0625²)/2 = 0.019 531 25 and
    /// Σ mᵢ x² − m p₀ₓ² = 0.078 125 − 0.015 625, so I = 0.082 031 25.
    #[test]
    fn point_masses_by_hand() {
        let s = SingleBodySettings {
            left_density: 3.0,
            ..Default::default()
        };
        let p = point_masses(&s.point_masses()).unwrap();
        assert!((p.mass - 1.0).abs() < 1e-12);
        assert!((p.center_of_mass - DVec2::new(-0.125, 0.0)).length() < 1e-12);
        assert!((p.inertia - 0.082_031_25).abs() < 1e-12);
    }

    #[test]
    fn bad_parameters_are_errors_and_change_nothing() {
        let mut b = SingleBody::new(SingleBodySettings {
            mass: 0.0,
            ..Default::default()
        });
        assert!(b.step().is_err());
        b.settings.mass = 1.0;
        b.settings.force.x = f64::NAN;
        assert!(b.step().is_err());
        b.settings.force.x = 0.0;
        b.settings.dt = -1.0;
        assert!(b.step().is_err());
        assert_eq!(
            (b.q.clone(), b.v.clone(), b.time),
            (vec![0.0; 3], vec![0.0; 3], 0.0)
        );
    }
}
