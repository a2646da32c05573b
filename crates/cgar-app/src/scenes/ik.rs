//! Scene 6.3: inverse kinematics (Skript 6.3) — the lecture's two-bone chain (B₁ turns about
//! y, B₂ about z: p = R₁,y(α)·T₁·R₂,z(β)·T₂·0) solved by its gradient descent with the step s
//! and the difference h exposed and the safeguard switchable, its first iterations listed; and
//! an N-link planar chain reaching for a target you drag, with every solver of cgar-sim.

use crate::error::AppError;
use cgar_sim::anim::ik::{
    Acceleration, CcdParams, Chain, GradientDescentParams, IkStop, Solver, StepRule,
    difference_quotient, solve,
};
use glam::{DVec3, Vec2};

use super::Canvas;
use super::SceneInfo;

/// Settings of the IK scene: the chain, the target, and cgar-sim's solver value (the method
/// with its parameters and stopping rule), which the controls edit in place.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct IkSettings {
    /// Number of links.
    pub links: usize,
    /// Total reach in world units.
    pub reach: f64,
    /// The solver.
    pub solver: Solver,
    /// The target (drag it).
    pub target: Vec2,
    /// The lecture's chain (Skript 6.3): two unit bones, the first turning about y, the
    /// second about z, instead of the planar chain.
    pub lecture_chain: bool,
    /// The target's z (the lecture's chain leaves the plane).
    pub target_z: f32,
}

/// The stopping rule of the scene: 1e-6 with a budget of 200 iterations per frame.
fn scene_stop() -> IkStop {
    IkStop {
        tolerance: 1e-6,
        max_iterations: 200,
        ..IkStop::default()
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
            lecture_chain: false,
            target_z: 0.0,
        }
    }
}

/// A view of the chain: 3D point → canvas point.
type Projection = fn(glam::Vec3) -> Vec2;

/// The lecture preset's target: reached exactly at α = 30°, β = 60° (the end is
/// R_y(α)·(1 + cos β, sin β, 0) = (1.5 cos 30°, sin 60°, −1.5 sin 30°)).
pub const LECTURE_TARGET: [f32; 3] = [1.299_038, 0.866_025_4, -0.75];

impl IkSettings {
    /// The lecture's chain and gradient descent as it states it: fixed s = 0.1, forward
    /// difference h = 1e-7, no safeguard.
    pub fn lecture() -> Self {
        Self {
            links: 2,
            reach: 2.0,
            solver: Solver::GradientDescent(GradientDescentParams {
                step: 0.1,
                h: 1e-7,
                stop: scene_stop(),
                halve_on_increase: false,
                step_rule: StepRule::Fixed,
            }),
            target: Vec2::new(LECTURE_TARGET[0], LECTURE_TARGET[1]),
            lecture_chain: true,
            target_z: LECTURE_TARGET[2],
        }
    }

    fn target3(&self) -> DVec3 {
        let z = if self.lecture_chain {
            self.target_z
        } else {
            0.0
        };
        DVec3::new(self.target.x as f64, self.target.y as f64, z as f64)
    }
}

impl IkSettings {
    fn chain(&self) -> Result<Chain, AppError> {
        if self.lecture_chain {
            return Chain::new(&[(1.0, DVec3::Y), (1.0, DVec3::Z)]).map_err(AppError::from);
        }
        let n = self.links.max(1);
        Chain::new(&vec![(self.reach / n as f64, DVec3::Z); n]).map_err(AppError::from)
    }
}

/// The outcome of one solve, for the panel.
#[derive(Debug, Clone, PartialEq)]
pub struct IkOutcome {
    /// Joint positions, base first.
    pub joints: Vec<glam::Vec3>,
    /// Distance to the target.
    pub residual: f64,
    /// Iterations used.
    pub iterations: usize,
}

/// Scene 6.3: inverse kinematics on an N-link planar chain (Skript 6.3).
pub struct IkScene {
    /// The settings.
    pub settings: IkSettings,
    /// The current joint angles (each frame's solve starts from them).
    pub angles: Vec<f64>,
    /// This frame's outcome.
    pub last: Option<Result<IkOutcome, AppError>>,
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
    pub fn solve(&mut self) -> Result<IkOutcome, AppError> {
        let s = &self.settings;
        let chain = s.chain()?;
        if self.angles.len() != chain.dof() {
            self.angles = vec![0.3; chain.dof()];
        }
        let target = s.target3();
        let r = solve(&chain, target, &self.angles, &s.solver)?;
        if let Some(a) = r.angles {
            self.angles = a;
        }
        Ok(IkOutcome {
            joints: r.joints.iter().map(|p| p.as_vec3()).collect(),
            residual: r.residual,
            iterations: r.iterations,
        })
    }
}

impl IkScene {
    /// The first `n` iterations from the straight chain (all angles 0), one iteration of the
    /// chosen solver at a time (for the lecture's plain gradient descent exactly its iteration
    /// δ ← δ − s∇ε): per iteration ∇ε at its start by the lecture's difference quotient (with
    /// the solver's h; 1e-7 for the others), then the angles and ε after it.
    pub fn trace(&self, n: usize) -> Result<Vec<TraceRow>, AppError> {
        let s = &self.settings;
        let chain = s.chain()?;
        let mut solver = s.solver;
        solver.stop_mut().max_iterations = 1;
        let h = match solver {
            Solver::GradientDescent(p) => p.h,
            _ => 1e-7,
        };
        let target = s.target3();
        let mut angles = vec![0.0; chain.dof()];
        let mut out = Vec::with_capacity(n);
        for _ in 0..n {
            let gradient = difference_quotient(&chain, target, &angles, h)?;
            let r = solve(&chain, target, &angles, &solver)?;
            let Some(a) = r.angles else {
                return Err(AppError::setting("this solver moves positions, not angles"));
            };
            angles = a;
            out.push(TraceRow {
                gradient,
                angles: angles.clone(),
                epsilon: r.residual * r.residual,
            });
        }
        Ok(out)
    }
}

/// One iteration of [`IkScene::trace`].
#[derive(Debug, Clone, PartialEq)]
pub struct TraceRow {
    /// ∇ε at the iteration's start (Skript 6.3.1's difference quotient), per degree of freedom.
    pub gradient: Vec<f64>,
    /// The angles after the iteration, rad.
    pub angles: Vec<f64>,
    /// ε = |f − target|² after it.
    pub epsilon: f64,
}

impl IkScene {}

/// The solver's own controls.
fn solver_ui(ui: &mut egui::Ui, solver: &mut Solver, chain: Option<&Chain>) {
    let stop = *solver.stop();
    let pick = |ui: &mut egui::Ui, solver: &mut Solver, choice: Solver, label: &str| {
        let tip = match choice {
            Solver::GradientDescent(_) => "Skript 6.3: steps along −∇ε with a fixed step size s",
            Solver::Ccd(_) => {
                "cyclic coordinate descent: turns one joint at a time toward the target"
            }
            Solver::DampedLeastSquares(_) => {
                "Levenberg–Marquardt on the Jacobian: Δθ = Jᵀ(JJᵀ + λ²I)⁻¹ e"
            }
            Solver::Fabrik(_) => {
                "forward and backward reaching: moves joint positions, then reads the angles"
            }
        };
        if ui
            .radio(
                std::mem::discriminant(solver) == std::mem::discriminant(&choice),
                label,
            )
            .on_hover_text(tip)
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
            .on_hover_text("extrapolates from the last sweeps' angles to converge in fewer sweeps")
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
            )
            .on_hover_text(crate::scenes::range_tip(
                "gradient descent's step size along −∇ (rad per unit of gradient)",
                0.001..=0.5,
            ));
            ui.add(
                egui::Slider::new(&mut p.h, 1e-9..=1e-1)
                    .logarithmic(true)
                    .text("difference h rad"),
            )
            .on_hover_text(crate::scenes::range_tip(
                "angle step of the finite-difference gradient, radians",
                1e-9..=1e-1,
            ));
            ui.checkbox(
                &mut p.halve_on_increase,
                "safeguard: undo a step that raises ε and halve s (beyond the lecture)",
            )
            .on_hover_text("a step that makes the error grow is taken back and s halved");
            if let Some(chain) = chain {
                let stable = GradientDescentParams::stable_step(chain);
                if ui
                    .button(format!("s = 1/Σ R² = {stable:.4} (stable everywhere)"))
                    .on_hover_text("the largest fixed step that cannot overshoot for this chain")
                    .clicked()
                {
                    p.step = stable;
                }
            }
            let mut bb = p.step_rule == StepRule::BarzilaiBorwein;
            if ui
                .checkbox(&mut bb, "Barzilai–Borwein steps (beyond the lecture)")
                .on_hover_text("step size from the last two gradients instead of a fixed s")
                .changed()
            {
                p.step_rule = if bb {
                    StepRule::BarzilaiBorwein
                } else {
                    StepRule::Fixed
                };
            }
        }
        Solver::Ccd(params) => {
            anderson(ui, &mut params.acceleration);
            let mut full = params.max_turn.is_infinite();
            ui.checkbox(&mut full, "full turns (the paper)")
                .on_hover_text(
                    "each joint turns all the way to the target, as in the original CCD",
                );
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
                )
                .on_hover_text(crate::scenes::range_tip(
                    "CCD's largest turn of one joint in one sweep, radians",
                    0.05..=3.0,
                ));
            }
        }
        Solver::DampedLeastSquares(params) => {
            ui.add(
                egui::Slider::new(&mut params.damping, 0.001..=1.0)
                    .logarithmic(true)
                    .text("starting damping λ"),
            )
            .on_hover_text(crate::scenes::range_tip(
                "damped least squares' starting λ (adapted while it solves; no unit)",
                0.001..=1.0,
            ));
        }
        Solver::Fabrik(params) => anderson(ui, &mut params.acceleration),
    }
    ui.add(
        egui::Slider::new(&mut solver.stop_mut().max_iterations, 1..=5000)
            .logarithmic(true)
            .text("iterations"),
    )
    .on_hover_text(crate::scenes::range_tip(
        "most iterations the solver may take",
        1..=5000,
    ));
}

impl super::SceneData for IkScene {
    super::settings_field!(IkSettings);
    const INFO: &'static SceneInfo = &SceneInfo::new("ik", "6.3 Inverse kinematics").section(
        "Skript 6.3–6.3.1 (the two-bone chain, ε(α, β), gradient descent, difference quotient)",
    );
    const PRESETS: &'static [(super::Preset, super::PresetFn<Self>)] = &[
        (super::LECTURE, |s| s.settings = IkSettings::lecture()),
        (super::Preset::new("planar", "planar chain, 4 links"), |s| {
            s.settings = IkSettings::default()
        }),
    ];
    // the main control: the number of links, which must reach the chain's angles.
    #[cfg(test)]
    const MAIN_CONTROL: super::MainControl<Self> =
        super::MainControl::<Self>::slider("links", 7.0, |s| {
            s.settings.links == 7 && s.angles.len() == 7
        });
    #[cfg(test)]
    fn shows(preset: &str) -> Option<Vec<String>> {
        Some(match preset {
            // the lecture's chain reaches its target only at α = 30°, β = 60°
            // and the first iteration's ∇ε(0) = (2 (f − a)·(0, 0, −2), 2 (f − a)·(0, 1, 0))
            // = (−3, −√3), its step δ₁ = −0.1·∇ε = (0.3, 0.1732) rad = (17.19°, 9.92°)
            "lecture" => vec![
                "α = 30.00°".into(),
                "β = 60.00°".into(),
                "~1: ∇ε = (-3.000, -1.732) → δ = (17.19°, 9.92°)".into(),
            ],
            "planar" => vec!["~residual = ".into()],
            _ => return None,
        })
    }

    fn after_preset(&mut self) {
        let joints = if self.settings.lecture_chain {
            2
        } else {
            self.settings.links
        };
        self.angles = vec![0.0; joints];
        self.last = None;
    }
}

impl super::Scene for IkScene {
    fn update(&mut self, _gfx: Option<&crate::gfx::Gfx>, _dt: f32) {
        self.last = Some(self.solve());
    }

    fn panel(&mut self, ui: &mut egui::Ui) {
        let s = &mut self.settings;
        ui.heading("Inverse kinematics (Skript 6.3)");
        ui.label("Drag the target (red).");
        ui.checkbox(
            &mut s.lecture_chain,
            "the lecture's chain: B₁ about y, B₂ about z",
        )
        .on_hover_text("the two-joint chain of Skript 6.3 instead of a generated planar one");
        if s.lecture_chain {
            ui.add(egui::Slider::new(&mut s.target_z, -2.0..=2.0).text("target z"))
                .on_hover_text(crate::scenes::range_tip(
                    "target's z coordinate (world units)",
                    -2.0..=2.0,
                ));
        } else {
            ui.add(egui::Slider::new(&mut s.links, 1..=20).text("links"))
                .on_hover_text(crate::scenes::range_tip(
                    "links of the generated chain",
                    1..=20,
                ));
            ui.add(egui::Slider::new(&mut s.reach, 1.0..=6.0).text("reach"))
                .on_hover_text(crate::scenes::range_tip(
                    "total length of the generated chain (world units)",
                    1.0..=6.0,
                ));
        }
        let chain = s.chain().ok();
        solver_ui(ui, &mut s.solver, chain.as_ref());
        ui.separator();
        match &self.last {
            Some(Ok(o)) => {
                let mut rows = vec![
                    super::Check::new("ε", format!("{:.3e}", o.residual * o.residual)),
                    super::Check::new("residual", format!("{:.3e}", o.residual)),
                    super::Check::new("iterations", o.iterations.to_string()),
                ];
                if self.settings.lecture_chain && self.angles.len() == 2 {
                    rows.insert(
                        0,
                        super::Check::new("α", format!("{:.2}°", self.angles[0].to_degrees())),
                    );
                    rows.insert(
                        1,
                        super::Check::new("β", format!("{:.2}°", self.angles[1].to_degrees())),
                    );
                }
                super::checks_ui(ui, "This frame's solve (from last frame's angles)", &rows);
            }
            Some(Err(e)) => super::error_label(ui, e),
            None => {}
        }
        if matches!(self.settings.solver, Solver::GradientDescent(_)) {
            ui.label(egui::RichText::new("First iterations from δ = 0").strong());
            match self.trace(8) {
                Ok(t) => {
                    // the first four degrees of freedom: a 20-link chain's rows stay readable
                    for (k, row) in t.iter().enumerate() {
                        let grad: Vec<String> = row
                            .gradient
                            .iter()
                            .take(4)
                            .map(|g| format!("{:.3}", super::clean(*g)))
                            .collect();
                        let deg: Vec<String> = row
                            .angles
                            .iter()
                            .take(4)
                            .map(|x| format!("{:.2}°", x.to_degrees()))
                            .collect();
                        ui.monospace(format!(
                            "{}: ∇ε = ({}) → δ = ({}), ε = {:.4}",
                            k + 1,
                            grad.join(", "),
                            deg.join(", "),
                            row.epsilon
                        ));
                    }
                }
                Err(e) => super::error_label(ui, e),
            }
        }
    }

    fn view(&mut self, ui: &mut egui::Ui, _gfx: Option<&crate::gfx::Gfx>) {
        let (response, painter, canvas) =
            Canvas::allocate(ui, 60.0, Vec2::new(1.0, 0.5), egui::Sense::drag());
        if let Some(p) = response
            .interact_pointer_pos()
            .filter(|_| response.dragged())
        {
            self.settings.target = canvas.to_world(p);
        }
        // the front view (x, y); the lecture's chain also gets a top view (x, −z) below
        let views: &[(f32, Projection)] = if self.settings.lecture_chain {
            &[
                (0.0, |p| Vec2::new(p.x, p.y)),
                (-3.5, |p| Vec2::new(p.x, -p.z)),
            ]
        } else {
            &[(0.0, |p| Vec2::new(p.x, p.y))]
        };
        let target = glam::Vec3::new(
            self.settings.target.x,
            self.settings.target.y,
            if self.settings.lecture_chain {
                self.settings.target_z
            } else {
                0.0
            },
        );
        for (dy, project) in views {
            let at = |p: glam::Vec3| canvas.to_screen(project(p) + Vec2::new(0.0, *dy));
            if let Some(Ok(o)) = &self.last {
                let pts: Vec<egui::Pos2> = o.joints.iter().map(|p| at(*p)).collect();
                painter.add(egui::Shape::line(
                    pts.clone(),
                    egui::Stroke::new(4.0, egui::Color32::from_rgb(220, 220, 230)),
                ));
                for p in &pts {
                    painter.circle_filled(*p, 5.0, egui::Color32::from_rgb(90, 150, 240));
                }
            }
            painter.circle_filled(at(target), 7.0, egui::Color32::from_rgb(230, 70, 60));
        }
        if self.settings.lecture_chain {
            painter.text(
                canvas.to_screen(Vec2::new(-1.5, -2.5)),
                egui::Align2::LEFT_TOP,
                "top view (x, −z)",
                egui::FontId::proportional(14.0),
                egui::Color32::GRAY,
            );
        }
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
                let ccd = Solver::Ccd(CcdParams {
                    max_turn,
                    acceleration,
                    stop: IkStop::default(),
                });
                let fabrik = Solver::Fabrik(cgar_sim::anim::ik::FabrikParams {
                    acceleration,
                    stop: IkStop::default(),
                });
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

    /// The lecture's chain by hand: the target is reached only at α = 30°, β = 60°; the plain
    /// iteration's first step is δ₁ = −s·∇ε(0) with ∇ε by the closed form (ε = |f − a|²,
    /// ∂f/∂α = a_y × f, ∂f/∂β = a_z × (f − p₁) at δ = 0).
    #[test]
    fn the_lecture_chain_by_hand() {
        use super::super::{Scene, SceneMeta};
        let mut scene = IkScene::default();
        assert!(scene.load_preset("lecture"));
        for _ in 0..50 {
            scene.update(None, 1.0 / 60.0);
        }
        let a = &scene.angles;
        assert!((a[0].to_degrees() - 30.0).abs() < 1e-3, "{a:?}");
        assert!((a[1].to_degrees() - 60.0).abs() < 1e-3, "{a:?}");
        let t = scene.trace(3).unwrap();
        let target = DVec3::new(
            LECTURE_TARGET[0] as f64,
            LECTURE_TARGET[1] as f64,
            LECTURE_TARGET[2] as f64,
        );
        let f = DVec3::new(2.0, 0.0, 0.0);
        let r = f - target;
        let df_da = DVec3::Y.cross(f);
        let df_db = DVec3::Z.cross(f - DVec3::X);
        let g = [2.0 * r.dot(df_da), 2.0 * r.dot(df_db)];
        for (k, (got, g)) in t[0].angles.iter().zip(g).enumerate() {
            assert!((got + 0.1 * g).abs() < 1e-5, "{k}: {got} vs {}", -0.1 * g);
            assert!(
                (t[0].gradient[k] - g).abs() < 1e-5,
                "{k}: ∇ε {:?}",
                t[0].gradient
            );
        }
        // by hand: f − a = (0.700962, −0.866025, 0.75), ∂f/∂α = (0, 0, −2), ∂f/∂β = (0, 1, 0)
        assert!((g[0] + 3.0).abs() < 1e-5 && (g[1] + 3f64.sqrt()).abs() < 1e-5);
        assert!(
            t[2].epsilon < t[1].epsilon && t[1].epsilon < t[0].epsilon,
            "ε falls: {t:?}"
        );
    }
}
