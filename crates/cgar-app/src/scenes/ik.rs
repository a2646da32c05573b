//! Scene 8: an N-link planar chain reaching for a target you drag (Skript 6.3), with the
//! solver, its step size and iteration budget as parameters.

use cgar_sim::anim::ik::{
    Acceleration, CcdParams, Chain, GradientDescentParams, IkParams, Solver, StepRule, solve,
};
use glam::{DVec3, Vec2};

use super::Canvas;

/// Settings of the IK scene: the chain, the target, and cgar-sim's solver value (the method
/// with its parameters and stopping rule), which the controls edit in place.
#[derive(Debug, Clone, PartialEq)]
pub struct IkSettings {
    /// Number of links.
    pub links: usize,
    /// Total reach in world units.
    pub reach: f64,
    /// The solver.
    pub solver: Solver,
    /// The target (drag it).
    pub target: Vec2,
}

/// The stopping rule of the scene: 1e-6 with a budget of 200 iterations per frame.
fn scene_stop() -> IkParams {
    IkParams {
        tolerance: 1e-6,
        max_iterations: 200,
        ..IkParams::default()
    }
}

impl Default for IkSettings {
    fn default() -> Self {
        let mut solver = Solver::default();
        *solver.stop_mut() = scene_stop();
        Self {
            links: 4,
            reach: 4.0,
            solver,
            target: Vec2::new(2.0, 1.5),
        }
    }
}

impl IkSettings {
    fn chain(&self) -> Result<Chain, String> {
        let n = self.links.max(1);
        Chain::new(&vec![(self.reach / n as f64, DVec3::Z); n]).map_err(|e| e.to_string())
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

/// Scene 8: inverse kinematics on an N-link planar chain (Skript 6.3).
pub struct IkScene {
    /// The settings.
    pub settings: IkSettings,
    /// The current joint angles (each frame's solve starts from them).
    pub angles: Vec<f64>,
    /// This frame's outcome.
    pub last: Option<Result<IkOutcome, String>>,
}

impl Default for IkScene {
    fn default() -> Self {
        Self {
            settings: IkSettings::default(),
            angles: vec![0.3; 4],
            last: None,
        }
    }
}

impl IkScene {
    /// Solves from the current angles towards the target and keeps the new angles (FABRIK,
    /// which moves positions, leaves them as they are).
    pub fn solve(&mut self) -> Result<IkOutcome, String> {
        let s = &self.settings;
        let chain = s.chain()?;
        if self.angles.len() != chain.dof() {
            self.angles = vec![0.3; chain.dof()];
        }
        let target = DVec3::new(s.target.x as f64, s.target.y as f64, 0.0);
        let r = solve(&chain, target, &self.angles, &s.solver).map_err(|e| e.to_string())?;
        if let Some(a) = r.angles {
            self.angles = a;
        }
        Ok(IkOutcome {
            joints: r
                .joints
                .iter()
                .map(|p| Vec2::new(p.x as f32, p.y as f32))
                .collect(),
            residual: r.residual,
            iterations: r.iterations,
        })
    }
}

/// The solver's own controls.
fn solver_ui(ui: &mut egui::Ui, solver: &mut Solver, chain: Option<&Chain>) {
    let stop = *solver.stop();
    let pick = |ui: &mut egui::Ui, solver: &mut Solver, choice: Solver, label: &str| {
        if ui
            .radio(
                std::mem::discriminant(solver) == std::mem::discriminant(&choice),
                label,
            )
            .clicked()
            && std::mem::discriminant(solver) != std::mem::discriminant(&choice)
        {
            *solver = choice;
            *solver.stop_mut() = stop;
        }
    };
    for choice in Solver::all() {
        let label = match choice {
            Solver::GradientDescent(_) => "gradient descent (lecture)",
            _ => choice.name(),
        };
        pick(ui, solver, choice, label);
    }
    let anderson = |ui: &mut egui::Ui, a: &mut Acceleration| {
        let mut on = *a == Acceleration::Anderson;
        if ui
            .checkbox(&mut on, "Anderson acceleration (beyond the papers)")
            .changed()
        {
            *a = if on {
                Acceleration::Anderson
            } else {
                Acceleration::Plain
            };
        }
    };
    match solver {
        Solver::GradientDescent(p) => {
            ui.add(
                egui::Slider::new(&mut p.step, 0.001..=0.5)
                    .logarithmic(true)
                    .text("step s"),
            );
            if let Some(chain) = chain {
                let stable = GradientDescentParams::stable_step(chain);
                if ui
                    .button(format!("s = 1/Σ R² = {stable:.4} (stable everywhere)"))
                    .clicked()
                {
                    p.step = stable;
                }
            }
            let mut bb = p.step_rule == StepRule::BarzilaiBorwein;
            if ui
                .checkbox(&mut bb, "Barzilai–Borwein steps (beyond the lecture)")
                .changed()
            {
                p.step_rule = if bb {
                    StepRule::BarzilaiBorwein
                } else {
                    StepRule::Fixed
                };
            }
        }
        Solver::Ccd { params, .. } => {
            anderson(ui, &mut params.acceleration);
            let mut full = params.max_turn.is_infinite();
            ui.checkbox(&mut full, "full turns (the paper)");
            if full {
                params.max_turn = f64::INFINITY;
            } else {
                if params.max_turn.is_infinite() {
                    params.max_turn = CcdParams::default().max_turn;
                }
                ui.add(
                    egui::Slider::new(&mut params.max_turn, 0.05..=3.0)
                        .logarithmic(true)
                        .text("max turn per sweep (rad)"),
                );
            }
        }
        Solver::DampedLeastSquares { damping, .. } => {
            ui.add(
                egui::Slider::new(damping, 0.001..=1.0)
                    .logarithmic(true)
                    .text("starting damping λ"),
            );
        }
        Solver::Fabrik { acceleration, .. } => anderson(ui, acceleration),
    }
    ui.add(
        egui::Slider::new(&mut solver.stop_mut().max_iterations, 1..=5000)
            .logarithmic(true)
            .text("iterations"),
    );
}

impl super::Scene for IkScene {
    fn name(&self) -> &'static str {
        "ik"
    }

    fn title(&self) -> &'static str {
        "8 Inverse kinematics"
    }

    fn update(&mut self, _gfx: Option<&crate::gfx::Gfx>, _dt: f32) {
        self.last = Some(self.solve());
    }

    fn panel(&mut self, ui: &mut egui::Ui) {
        let s = &mut self.settings;
        ui.heading("Inverse kinematics (Skript 6.3)");
        ui.label("Drag the target (red).");
        ui.add(egui::Slider::new(&mut s.links, 1..=20).text("links"));
        ui.add(egui::Slider::new(&mut s.reach, 1.0..=6.0).text("reach"));
        let chain = s.chain().ok();
        solver_ui(ui, &mut s.solver, chain.as_ref());
        ui.separator();
        match &self.last {
            Some(Ok(o)) => {
                ui.monospace(format!("residual = {:.3e}", o.residual));
                ui.monospace(format!("iterations = {}", o.iterations));
            }
            Some(Err(e)) => super::error_label(ui, e),
            None => {}
        }
    }

    fn view(&mut self, ui: &mut egui::Ui, _gfx: Option<&crate::gfx::Gfx>) {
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
            self.settings.target = canvas.to_world(p);
        }
        if let Some(Ok(o)) = &self.last {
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
            canvas.to_screen(self.settings.target),
            7.0,
            egui::Color32::from_rgb(230, 70, 60),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_solver_reaches_a_reachable_target() {
        let scene = |solver: Solver| {
            let mut s = IkScene::default();
            s.settings.solver = solver;
            s.settings.solver.stop_mut().max_iterations = 20_000;
            s
        };
        for solver in Solver::all() {
            let mut s = scene(solver);
            let o = s.solve().unwrap();
            assert!(o.residual < 1e-3, "{}: {}", solver.name(), o.residual);
            assert_eq!(o.joints.len(), s.settings.links + 1);
        }
        for acceleration in [Acceleration::Plain, Acceleration::Anderson] {
            for max_turn in [0.5, f64::INFINITY] {
                let ccd = Solver::Ccd {
                    params: CcdParams {
                        max_turn,
                        acceleration,
                    },
                    stop: IkParams::default(),
                };
                let fabrik = Solver::Fabrik {
                    acceleration,
                    stop: IkParams::default(),
                };
                for solver in [ccd, fabrik] {
                    let o = scene(solver).solve().unwrap();
                    assert!(o.residual < 1e-3, "{solver:?}: {}", o.residual);
                }
            }
        }
        let mut bb = IkScene::default();
        bb.settings.solver = Solver::GradientDescent(GradientDescentParams {
            step_rule: StepRule::BarzilaiBorwein,
            stop: scene_stop(),
            ..Default::default()
        });
        let o = bb.solve().unwrap();
        assert!(o.residual < 1e-3 && o.iterations < 200, "{o:?}");
        // changing the link count resets the angles instead of failing
        let mut s = IkScene::default();
        s.settings.links = 7;
        assert!(s.solve().is_ok());
        assert_eq!(s.angles.len(), 7);
    }
}
