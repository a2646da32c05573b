//! Scene 8: an N-link planar chain reaching for a target you drag (Skript 6.3), with the
//! solver, its step size and iteration budget as parameters.

use cgar_sim::anim::ik::{
    Acceleration, CcdParams, Chain, GradientDescentParams, IkParams, IkResult, StepRule, ccd_with,
    damped_least_squares, fabrik_with, gradient_descent,
};
use glam::{DVec3, Vec2};

use super::Canvas;

/// The IK solvers.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Solver {
    /// The lecture's gradient descent.
    GradientDescent,
    /// Cyclic coordinate descent.
    Ccd,
    /// Damped least squares.
    Dls,
    /// FABRIK (positions only).
    Fabrik,
}

/// Settings of the IK scene.
#[derive(Debug, Clone, PartialEq)]
pub struct IkSettings {
    /// Number of links.
    pub links: usize,
    /// Total reach in world units.
    pub reach: f64,
    /// The solver.
    pub solver: Solver,
    /// Gradient-descent step size s.
    pub step: f64,
    /// Gradient descent with Barzilai–Borwein steps (beyond the lecture) instead of the fixed s.
    pub barzilai_borwein: bool,
    /// CCD and FABRIK with Anderson acceleration (beyond the papers) instead of plain sweeps.
    pub anderson: bool,
    /// CCD's largest turn of one joint per sweep in rad (`f64::INFINITY`: the paper's full
    /// turns).
    pub ccd_max_turn: f64,
    /// Iteration budget.
    pub max_iterations: usize,
    /// The target (drag it).
    pub target: Vec2,
    /// The current joint angles (each solve starts from them).
    pub angles: Vec<f64>,
}

impl Default for IkSettings {
    fn default() -> Self {
        Self {
            links: 4,
            reach: 4.0,
            solver: Solver::Dls,
            step: 0.1,
            barzilai_borwein: false,
            anderson: true,
            ccd_max_turn: CcdParams::default().max_turn,
            max_iterations: 200,
            target: Vec2::new(2.0, 1.5),
            angles: vec![0.3; 4],
        }
    }
}

/// The outcome of one solve, for the panel.
#[derive(Debug, Clone, PartialEq)]
pub struct IkOutcome {
    /// Joint positions, base first.
    pub joints: Vec<Vec2>,
    /// Distance to the target.
    pub residual: f64,
    /// Iterations used.
    pub iterations: usize,
}

impl IkSettings {
    fn acceleration(&self) -> Acceleration {
        if self.anderson {
            Acceleration::Anderson
        } else {
            Acceleration::Plain
        }
    }

    fn chain(&self) -> Result<Chain, String> {
        let n = self.links.max(1);
        Chain::new(&vec![(self.reach / n as f64, DVec3::Z); n]).map_err(|e| e.to_string())
    }

    /// Solves from the current angles towards the target and keeps the new angles.
    pub fn solve(&mut self) -> Result<IkOutcome, String> {
        let chain = self.chain()?;
        if self.angles.len() != chain.dof() {
            self.angles = vec![0.3; chain.dof()];
        }
        let target = DVec3::new(self.target.x as f64, self.target.y as f64, 0.0);
        let stop = IkParams {
            tolerance: 1e-6,
            max_iterations: self.max_iterations.max(1),
            ..IkParams::default()
        };
        let err = |e: cgar_sim::SimError| e.to_string();
        // angle-based solvers keep their angles (the next solve starts there); FABRIK works on
        // joint positions, which are drawn directly
        let (joints, residual, iterations) = match self.solver {
            Solver::Fabrik => {
                let r = fabrik_with(&chain, target, &self.angles, &stop, self.acceleration())
                    .map_err(err)?;
                (r.joints, r.residual, r.iterations)
            }
            solver => {
                let r: IkResult = match solver {
                    Solver::GradientDescent => {
                        let p = GradientDescentParams {
                            step: self.step.max(1e-6),
                            stop,
                            step_rule: if self.barzilai_borwein {
                                StepRule::BarzilaiBorwein
                            } else {
                                StepRule::Fixed
                            },
                            ..GradientDescentParams::default()
                        };
                        gradient_descent(&chain, target, &self.angles, &p).map_err(err)?
                    }
                    Solver::Ccd => {
                        let p = CcdParams {
                            acceleration: self.acceleration(),
                            max_turn: self.ccd_max_turn,
                        };
                        ccd_with(&chain, target, &self.angles, &stop, &p).map_err(err)?
                    }
                    _ => damped_least_squares(&chain, target, &self.angles, 0.05, &stop)
                        .map_err(err)?,
                };
                self.angles.clone_from(&r.angles);
                (
                    chain.forward(&r.angles).map_err(err)?.joints,
                    r.residual,
                    r.iterations,
                )
            }
        };
        Ok(IkOutcome {
            joints: joints
                .iter()
                .map(|p| Vec2::new(p.x as f32, p.y as f32))
                .collect(),
            residual,
            iterations,
        })
    }
}

/// The parameter panel; shows the last outcome.
pub fn ik_panel_ui(
    ui: &mut egui::Ui,
    s: &mut IkSettings,
    last: Option<&Result<IkOutcome, String>>,
) {
    ui.heading("Inverse kinematics (Skript 6.3)");
    ui.label("Drag the target (red).");
    ui.add(egui::Slider::new(&mut s.links, 1..=20).text("links"));
    ui.add(egui::Slider::new(&mut s.reach, 1.0..=6.0).text("reach"));
    ui.radio_value(
        &mut s.solver,
        Solver::GradientDescent,
        "gradient descent (lecture)",
    );
    ui.radio_value(&mut s.solver, Solver::Ccd, "CCD");
    ui.radio_value(&mut s.solver, Solver::Dls, "damped least squares");
    ui.radio_value(&mut s.solver, Solver::Fabrik, "FABRIK");
    if s.solver == Solver::GradientDescent {
        ui.add(
            egui::Slider::new(&mut s.step, 0.001..=0.5)
                .logarithmic(true)
                .text("step s"),
        );
        if let Ok(chain) = s.chain() {
            let stable = GradientDescentParams::stable_step(&chain);
            if ui
                .button(format!("s = 1/Σ R² = {stable:.4} (stable everywhere)"))
                .clicked()
            {
                s.step = stable;
            }
        }
        ui.checkbox(
            &mut s.barzilai_borwein,
            "Barzilai–Borwein steps (beyond the lecture)",
        );
    }
    if matches!(s.solver, Solver::Ccd | Solver::Fabrik) {
        ui.checkbox(&mut s.anderson, "Anderson acceleration (beyond the papers)");
    }
    if s.solver == Solver::Ccd {
        let mut full = s.ccd_max_turn.is_infinite();
        ui.checkbox(&mut full, "full turns (the paper)");
        if full {
            s.ccd_max_turn = f64::INFINITY;
        } else {
            if s.ccd_max_turn.is_infinite() {
                s.ccd_max_turn = CcdParams::default().max_turn;
            }
            ui.add(
                egui::Slider::new(&mut s.ccd_max_turn, 0.05..=3.0)
                    .logarithmic(true)
                    .text("max turn per sweep (rad)"),
            );
        }
    }
    ui.add(
        egui::Slider::new(&mut s.max_iterations, 1..=5000)
            .logarithmic(true)
            .text("iterations"),
    );
    ui.separator();
    match last {
        Some(Ok(o)) => {
            ui.monospace(format!("residual = {:.3e}", o.residual));
            ui.monospace(format!("iterations = {}", o.iterations));
        }
        Some(Err(e)) => {
            ui.colored_label(egui::Color32::LIGHT_RED, e);
        }
        None => {}
    }
}

/// The canvas; solves every frame and returns the outcome.
pub fn ik_view(ui: &mut egui::Ui, s: &mut IkSettings) -> Result<IkOutcome, String> {
    let (response, painter) = ui.allocate_painter(ui.available_size(), egui::Sense::drag());
    let canvas = Canvas {
        rect: response.rect,
        scale: 60.0,
        center: Vec2::new(1.0, 0.5),
    };
    canvas.grid(&painter);
    if let Some(p) = response
        .interact_pointer_pos()
        .filter(|_| response.dragged())
    {
        s.target = canvas.to_world(p);
    }
    let out = s.solve();
    if let Ok(o) = &out {
        let pts: Vec<egui::Pos2> = o.joints.iter().map(|p| canvas.to_screen(*p)).collect();
        painter.add(egui::Shape::line(
            pts.clone(),
            egui::Stroke::new(4.0, egui::Color32::from_rgb(220, 220, 230)),
        ));
        for p in &pts {
            painter.circle_filled(*p, 5.0, egui::Color32::from_rgb(90, 150, 240));
        }
    }
    painter.circle_filled(
        canvas.to_screen(s.target),
        7.0,
        egui::Color32::from_rgb(230, 70, 60),
    );
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_solver_reaches_a_reachable_target() {
        for solver in [
            Solver::GradientDescent,
            Solver::Ccd,
            Solver::Dls,
            Solver::Fabrik,
        ] {
            let mut s = IkSettings {
                solver,
                max_iterations: 20_000,
                ..IkSettings::default()
            };
            let o = s.solve().unwrap();
            assert!(o.residual < 1e-3, "{solver:?}: {}", o.residual);
            assert_eq!(o.joints.len(), s.links + 1);
        }
        for solver in [Solver::Ccd, Solver::Fabrik] {
            for anderson in [false, true] {
                for ccd_max_turn in [0.5, f64::INFINITY] {
                    let mut s = IkSettings {
                        solver,
                        anderson,
                        ccd_max_turn,
                        max_iterations: 20_000,
                        ..IkSettings::default()
                    };
                    let o = s.solve().unwrap();
                    assert!(o.residual < 1e-3, "{solver:?} {anderson}: {}", o.residual);
                }
            }
        }
        let mut bb = IkSettings {
            solver: Solver::GradientDescent,
            barzilai_borwein: true,
            ..IkSettings::default()
        };
        let o = bb.solve().unwrap();
        assert!(o.residual < 1e-3 && o.iterations < 200, "{o:?}");
        // changing the link count resets the angles instead of failing
        let mut s = IkSettings {
            links: 7,
            ..IkSettings::default()
        };
        assert!(s.solve().is_ok());
        assert_eq!(s.angles.len(), 7);
    }
}
