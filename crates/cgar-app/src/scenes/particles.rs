//! Scene 8.1: particles and fire (Skript 8.1) — an emitter with rate, lifetime, start
//! velocity and mass, wind and gravity, the time step and the integrator (the lecture's
//! explicit Euler first); particles drawn as billboards blended premultiplied (the flame keeps
//! its colour over life where it is dense; additive glow and plain alpha to compare); particle
//! count and step
//! time.

use crate::error::AppError;
use cgar_render::overlay::{Billboard, PointBlend};
use cgar_render::renderer::Overlay;
use cgar_sim::particles::{Emitter, Forces, ParticleParams, ParticleSystem, fire};
use glam::{Vec3, Vec4};

use cgar_sim::accuracy::{DragParticle, convergence, error_at, observed_order, trace};
use cgar_sim::integrator::Integrator;
use glam::DVec3;

use super::SceneInfo;
use super::{Lazy, Preset};
use crate::view3d::{Content, OrbitCamera, Viewport3d};

/// Settings of the particle scene: the library's parameters and emitter, and the scene's own.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ParticlesSettings {
    /// Forces, integrator and the particle limit (the fire preset's forces by default).
    pub params: ParticleParams,
    /// The emitter (the fire preset's, at 50 000 particles/s).
    pub emitter: Emitter,
    /// How the billboards blend (premultiplied by default: dense fire keeps its colour).
    pub blend: PointBlend,
    /// Pause and single step.
    pub clock: super::Clock,
    /// The time step Δt in s (one step per frame). Default 1/60.
    pub dt: f32,
}

impl Default for ParticlesSettings {
    fn default() -> Self {
        Self {
            params: ParticleParams {
                // a light breeze: the preset's 2 m/s² sideways bends the flame flat
                forces: Forces {
                    wind: Vec3::new(0.0005, 0.0, 0.0),
                    ..fire::forces()
                },
                ..Default::default()
            },
            emitter: Emitter {
                rate: DEFAULT_RATE,
                ..fire::emitter(Vec3::ZERO)
            },
            blend: PointBlend::Premultiplied,
            clock: super::Clock::default(),
            dt: super::FRAME_DT,
        }
    }
}

impl ParticlesSettings {
    /// Skript 8.1.1–8.1.3's fire: each particle starts with a velocity v(t₀) upwards, then
    /// gravity F_G = m·g and a horizontal wind F_WIND act on it, advanced by explicit Euler.
    pub fn lecture() -> Self {
        let mut s = Self::default();
        s.params.integrator = Integrator::ExplicitEuler;
        s.params.forces.gravity = Vec3::new(0.0, -9.81, 0.0);
        s.params.forces.buoyancy = Vec3::ZERO;
        s.params.forces.drag = 0.0;
        s.params.forces.wind = Vec3::new(0.002, 0.0, 0.0);
        s.emitter.mass = 0.001;
        s.emitter.speed = 4.0;
        s.emitter.direction = Vec3::Y;
        s.emitter.lifetime = 0.8;
        s.dt = super::FRAME_DT;
        s
    }
}

/// The simulation, its billboards and timing.
pub struct ParticlesState {
    /// The particle system.
    pub system: ParticleSystem,
    billboards: Vec<Billboard>,
    /// Every `stride`-th particle is drawn.
    stride: usize,
    /// Milliseconds of the last step.
    pub step_ms: f32,
    /// The last error.
    pub error: Option<AppError>,
}

impl ParticlesState {
    /// A fresh system for the settings.
    pub fn new(s: &ParticlesSettings) -> Result<Self, AppError> {
        let mut system = ParticleSystem::new(s.params.clone())?;
        system.add_emitter(s.emitter.clone())?;
        Ok(Self {
            system,
            billboards: Vec::new(),
            stride: 1,
            step_ms: 0.0,
            error: None,
        })
    }

    /// Takes the settings' parameters and emitter and steps the system by `dt`.
    pub fn step(&mut self, s: &ParticlesSettings, dt: f32) {
        self.system.params = s.params.clone();
        if let Some(e) = self.system.emitter_mut(0) {
            e.clone_from(&s.emitter);
        }
        let t = web_time::Instant::now();
        self.error = self.system.step(dt).err().map(AppError::from);
        self.step_ms = t.elapsed().as_secs_f32() * 1e3;
    }

    /// The billboards of the particles: fire's colour and size over life. Beyond ~3000
    /// billboards each shrinks so that the covered area n·size² stays constant — the flame
    /// keeps its brightness instead of saturating to white. Beyond [`MAX_DRAWN`] particles
    /// every s-th is drawn (s = ⌈n / MAX_DRAWN⌉), sized by the same rule for the count drawn:
    /// the same covered area and brightness, at a fraction of the rasteriser's per-billboard
    /// cost; the simulation keeps all of them (the panel says how many are drawn).
    fn update_billboards(&mut self) {
        let p = &self.system.particles;
        let stride = p.len().div_ceil(MAX_DRAWN).max(1);
        let drawn = p.len().div_ceil(stride);
        let k = (3000.0 / drawn.max(1) as f32).min(1.0).sqrt();
        self.billboards.clear();
        self.billboards.extend(
            p.positions
                .iter()
                .zip(p.life_fractions())
                .step_by(stride)
                .map(|(x, t)| {
                    let c: Vec4 = fire::colour(t);
                    Billboard {
                        center: x.to_array(),
                        size: fire::size(t) * k,
                        color: c.to_array(),
                    }
                }),
        );
        // "over" blending depends on the order: the oldest (smoke) first, the young bright
        // core last, on top (the alpha of a colour falls over life, so it sorts by age)
        self.billboards
            .sort_unstable_by(|a, b| a.color[3].total_cmp(&b.color[3]));
        self.stride = stride;
    }
}

/// The most billboards the view draws (lavapipe's per-triangle setup dominates beyond this).
#[cfg(not(target_arch = "wasm32"))]
pub const MAX_DRAWN: usize = 20_000;
/// The browser's software rasterisers (SwiftShader) and one thread: a smaller fire.
#[cfg(target_arch = "wasm32")]
pub const MAX_DRAWN: usize = 5_000;

/// Particles emitted per second by default: 100 000 alive at the fire's 2 s lifetime.
#[cfg(not(target_arch = "wasm32"))]
const DEFAULT_RATE: f32 = 50_000.0;
/// In the browser (one thread, no SIMD build): 20 000 alive.
#[cfg(target_arch = "wasm32")]
const DEFAULT_RATE: f32 = 10_000.0;

/// Scene 8.1: particles and fire (Skript 8.1.1).
pub struct ParticlesScene {
    /// The settings.
    pub settings: ParticlesSettings,
    /// The simulation.
    pub state: Lazy<ParticlesState>,
    viewport: Viewport3d,
}

impl Default for ParticlesScene {
    fn default() -> Self {
        Self {
            settings: ParticlesSettings::default(),
            state: Lazy::Untried,
            viewport: Viewport3d::new(OrbitCamera::new(Vec3::new(0.0, 1.0, 0.0), 4.0, 0.0, 0.15)),
        }
    }
}

/// One particle of the emitter (launched at its mean velocity, without the spread) under the
/// scene's forces, against its closed form (Skript 8.1.3): every integrator's error after 1 s
/// as Δt halves from ½ s to 1/512 s, and the chosen one's error and path at the scene's Δt.
pub struct Accuracy {
    /// One curve per integrator.
    pub curves: Vec<Curve>,
    /// The chosen integrator's error at the scene's Δt over `steps` steps.
    pub error: f64,
    /// The steps of the scene's Δt that make about 1 s.
    pub steps: usize,
    /// The scene's Δt, s.
    pub dt: f64,
    /// y(t) of the chosen integrator and of the closed form, per step.
    pub path: Vec<(f64, f64, f64)>,
}

/// One integrator's errors.
pub struct Curve {
    /// The scheme.
    pub integrator: Integrator,
    /// (Δt, error at 1 s), Δt halving.
    pub points: Vec<(f64, f64)>,
    /// The observed order; none when the scheme is exact for these forces.
    pub order: Option<f64>,
}

/// Below this the error is rounding: the scheme is exact for these forces.
const EXACT: f64 = 1e-11;

impl Accuracy {
    /// The study for the scene's settings.
    pub fn of(s: &ParticlesSettings) -> Result<Self, AppError> {
        let particle = DragParticle::from_forces(&s.params.forces, s.emitter.mass as f64)?;
        let v0 = s.emitter.direction.normalize_or_zero().as_dvec3() * s.emitter.speed as f64;
        let x0 = DVec3::ZERO;
        let mut curves = Vec::new();
        for i in Integrator::ALL {
            let pts = convergence(i, &particle, x0, v0, 1.0, 9)?;
            let exact = pts.iter().all(|p| p.1 < EXACT);
            // the finest half of the points: the asymptotic range
            let order = (!exact).then(|| observed_order(&pts[4..])).flatten();
            curves.push(Curve {
                integrator: i,
                points: pts,
                order,
            });
        }
        let dt = s.dt as f64;
        let steps = ((1.0 / dt).round() as usize).max(1);
        let integrator = s.params.integrator;
        let error = error_at(integrator, &particle, x0, v0, steps as f64 * dt, steps)?;
        let path = trace(integrator, &particle, x0, v0, dt, steps)?
            .into_iter()
            .enumerate()
            .map(|(k, p)| {
                let t = k as f64 * dt;
                (t, p.y, particle.exact(t, x0, v0).0.y)
            })
            .collect();
        Ok(Self {
            curves,
            error,
            steps,
            dt,
            path,
        })
    }

    /// The orders as one line: `explicit Euler 1.00, …, RK4 exact`.
    pub fn orders(&self) -> String {
        let parts: Vec<String> = self
            .curves
            .iter()
            .map(|c| match c.order {
                Some(p) => format!("{} {p:.2}", c.integrator.name()),
                None => format!("{} exact", c.integrator.name()),
            })
            .collect();
        parts.join(", ")
    }

    fn ui(&self, ui: &mut egui::Ui, integrator: Integrator) {
        ui.label(
            egui::RichText::new("One particle against its closed form (Skript 8.1.3)").strong(),
        );
        ui.monospace(format!(
            "{}: |x(T) − exact| at Δt = {:.4} s, T = {:.3} s = {:.4} m",
            integrator.name(),
            self.dt,
            self.steps as f64 * self.dt,
            self.error
        ));
        ui.monospace(format!(
            "order (slope of log error over log Δt) = {}",
            self.orders()
        ));
        if self.curves.iter().any(|c| c.order.is_none()) {
            ui.small(
                "exact: without drag the acceleration is constant, which Verlet and RK4 integrate \
                 without error (their points lie at rounding level); add drag to see their orders.",
            );
        }
        let colors = [
            egui::Color32::from_rgb(230, 90, 80),
            egui::Color32::from_rgb(240, 180, 60),
            egui::Color32::from_rgb(90, 200, 120),
            egui::Color32::from_rgb(100, 150, 240),
        ];
        egui_plot::Plot::new("particle_convergence")
            .height(150.0)
            .legend(egui_plot::Legend::default())
            .x_axis_label("log₁₀ Δt (s)")
            .y_axis_label("log₁₀ error (m)")
            .show(ui, |plot| {
                for (c, color) in self.curves.iter().zip(colors) {
                    // rounding-level errors sit on a floor instead of at −∞
                    let line: egui_plot::PlotPoints = c
                        .points
                        .iter()
                        .map(|(dt, e)| [dt.log10(), e.max(1e-16).log10()])
                        .collect();
                    plot.line(egui_plot::Line::new(c.integrator.name(), line).color(color));
                }
            });
        egui_plot::Plot::new("particle_path")
            .height(110.0)
            .legend(egui_plot::Legend::default())
            .x_axis_label("t (s)")
            .y_axis_label("y (m)")
            .show(ui, |plot| {
                let numeric: egui_plot::PlotPoints =
                    self.path.iter().map(|(t, y, _)| [*t, *y]).collect();
                let exact: egui_plot::PlotPoints =
                    self.path.iter().map(|(t, _, y)| [*t, *y]).collect();
                plot.line(egui_plot::Line::new("closed form", exact));
                plot.line(egui_plot::Line::new(integrator.name(), numeric));
            });
    }
}

impl super::SceneData for ParticlesScene {
    super::settings_field!(ParticlesSettings);
    const INFO: &'static SceneInfo = &SceneInfo::new("particles", "8.1 Particles and fire")
        .section("Skript 8.1.1–8.1.3 (fire, integration, the particle system)")
        .gpu();
    const PRESETS: &'static [(Preset, super::PresetFn<Self>)] = &[
        (super::LECTURE, |s| {
            s.settings = ParticlesSettings::lecture()
        }),
        (Preset::new("flame", "flame (buoyancy, drag)"), |s| {
            s.settings = ParticlesSettings::default()
        }),
    ];
    // the main control: the particles' lifetime.
    #[cfg(test)]
    const MAIN_CONTROL: super::MainControl<Self> =
        super::MainControl::<Self>::slider("lifetime s", 1.5, |s| {
            s.settings.emitter.lifetime == 1.5
        });
    #[cfg(test)]
    fn shows(preset: &str) -> Option<Vec<String>> {
        Some(match preset {
            // F_G = 0.001 kg · (0, −9.81, 0); a = g + F_wind/m = (0.002/0.001, −9.81, 0)
            // explicit Euler with a constant a errs by exactly ½|a|·T·Δt = ½·√(2² + 9.81²)/60
            // = 0.0834 m after T = 1 s (accuracy's hand test); Verlet and RK4 are exact
            "lecture" => vec![
                "F_G = m·g = (0.000, -0.010, 0.000)".into(),
                "a = F/m at v = 0 = (2.000, -9.810, 0.000)".into(),
                format!(
                    "explicit Euler: |x(T) − exact| at Δt = 0.0167 s, T = 1.000 s = {:.4} m",
                    0.5 * (4.0f64 + 9.81 * 9.81).sqrt() / 60.0
                ),
                "order (slope of log error over log Δt) = explicit Euler 1.00, symplectic Euler \
                 1.00, velocity Verlet exact, RK4 exact"
                    .into(),
            ],
            "flame" => vec!["~F_G = m·g = ".into()],
            _ => return None,
        })
    }

    fn after_preset(&mut self) {
        self.state = Lazy::Untried;
    }
}

impl super::Scene for ParticlesScene {
    fn animated(&self) -> bool {
        self.settings.clock.running()
    }

    fn update(&mut self, _gfx: Option<&crate::gfx::Gfx>, _dt: f32) {
        let run = self.settings.clock.tick();
        let s = &self.settings;
        if let Ok(st) = self.state.get_or_init(|| ParticlesState::new(s)) {
            if run {
                // the scene's Δt, not the frame's: the integrator is what is being studied
                st.step(s, s.dt);
            }
            st.update_billboards();
        }
    }

    fn panel(&mut self, ui: &mut egui::Ui) {
        let s = &mut self.settings;
        ui.heading("Particles and fire (Skript 8.1.1)");
        #[cfg(target_arch = "wasm32")]
        ui.label(format!(
            "In the browser: {DEFAULT_RATE:.0} particles/s by default (the desktop: 50 000) and at \
             most {MAX_DRAWN} drawn; it steps on one thread."
        ));
        ui.add(
            egui::Slider::new(&mut s.emitter.rate, 0.0..=200_000.0)
                .logarithmic(true)
                .text("rate /s"),
        )
        .on_hover_text(crate::scenes::range_tip(
            "particles emitted per second",
            0.0..=200_000.0,
        ));
        ui.add(egui::Slider::new(&mut s.emitter.lifetime, 0.1..=5.0).text("lifetime s"))
            .on_hover_text(crate::scenes::range_tip(
                "how long a particle lives, seconds",
                0.1..=5.0,
            ));
        ui.add(egui::Slider::new(&mut s.emitter.speed, 0.0..=10.0).text("start speed |v(t₀)| m/s"))
            .on_hover_text(crate::scenes::range_tip(
                "speed of a particle when it is emitted, m/s",
                0.0..=10.0,
            ));
        ui.add(
            egui::Slider::new(&mut s.emitter.mass, 1e-4..=0.1)
                .logarithmic(true)
                .text("mass m kg"),
        )
        .on_hover_text(crate::scenes::range_tip(
            "mass of each particle, kg (forces are divided by it)",
            1e-4..=0.1,
        ));
        ui.add(
            egui::Slider::new(&mut s.dt, 1e-3..=0.1)
                .logarithmic(true)
                .text("Δt s"),
        )
        .on_hover_text(crate::scenes::range_tip(
            "time step of one integration step, seconds",
            1e-3..=0.1,
        ));
        ui.horizontal_wrapped(|ui| {
            for i in Integrator::ALL {
                ui.radio_value(&mut s.params.integrator, i, i.name())
                    .on_hover_text(super::integrator_tip(i));
            }
        });
        ui.add(egui::Slider::new(&mut s.params.forces.wind.x, -0.02..=0.02).text("wind N"))
            .on_hover_text(crate::scenes::range_tip(
                "constant wind force along x on every particle, N",
                -0.02..=0.02,
            ));
        ui.add(
            egui::Slider::new(&mut s.params.forces.gravity.y, -20.0..=0.0).text("gravity y m/s²"),
        )
        .on_hover_text(crate::scenes::range_tip(
            "gravity's acceleration along y, m/s²",
            -20.0..=0.0,
        ));
        ui.add(
            egui::Slider::new(&mut s.params.forces.buoyancy.y, 0.0..=20.0).text("buoyancy m/s²"),
        )
        .on_hover_text(crate::scenes::range_tip(
            "upward acceleration of hot particles, m/s²",
            0.0..=20.0,
        ));
        ui.add(
            egui::Slider::new(&mut s.params.forces.drag, 0.0..=0.01)
                .text("drag c N·s/m")
                .max_decimals(4),
        )
        .on_hover_text(crate::scenes::range_tip(
            "linear drag coefficient c (force −c·v), N·s/m",
            0.0..=0.01,
        ));
        ui.add(
            egui::Slider::new(&mut s.params.max_particles, 1000..=1_000_000)
                .logarithmic(true)
                .text("max particles"),
        )
        .on_hover_text(crate::scenes::range_tip(
            "most particles alive at once (the oldest make room)",
            1000..=1_000_000,
        ));
        ui.horizontal(|ui| {
            ui.radio_value(&mut s.blend, PointBlend::Premultiplied, "premultiplied")
                .on_hover_text("premultiplied alpha: glowing cores with smoke-like edges");
            ui.radio_value(&mut s.blend, PointBlend::Additive, "additive")
                .on_hover_text("colours add up: bright where particles overlap (fire)");
            ui.radio_value(&mut s.blend, PointBlend::Alpha, "alpha")
                .on_hover_text("ordinary alpha blending, drawn back to front");
        });
        ui.small(
            "Additive sprites add up to white where they are dense; premultiplied ones converge \
             to their own colour, so the core stays yellow and the tips red and smoky.",
        );
        s.clock.ui(ui);
        if ui
            .button("Reset particles")
            .on_hover_text("remove every particle and start emitting again")
            .clicked()
        {
            self.state = Lazy::Untried;
        }
        if let Some(e) = self.state.error() {
            super::error_label(ui, e);
        }
        let f = &s.params.forces;
        let m = s.emitter.mass;
        super::checks_ui(
            ui,
            "Per particle (Skript 8.1.1)",
            &[
                super::Check::new("F_G = m·g", super::fmt3(f.gravity * m)),
                super::Check::new("F_WIND", super::fmt3(f.wind)),
                super::Check::new(
                    "a = F/m at v = 0",
                    super::fmt3(f.acceleration(Vec3::ZERO, m)),
                ),
            ],
        );
        match Accuracy::of(s) {
            Ok(a) => a.ui(ui, s.params.integrator),
            Err(e) => super::error_label(ui, e),
        }
        if let Some(st) = self.state.get() {
            ui.monospace(format!("alive {}", st.system.particles.len()));
            if st.stride > 1 {
                ui.monospace(format!(
                    "drawn {} (every {}-th, sized to cover the same area)",
                    st.billboards.len(),
                    st.stride
                ));
            }
            ui.monospace(format!(
                "step {:.2} ms, render {:.1} ms",
                st.step_ms, self.viewport.view.last_ms
            ));
            if let Some(e) = &st.error {
                super::error_label(ui, e);
            }
        }
    }

    fn view(&mut self, ui: &mut egui::Ui, gfx: Option<&crate::gfx::Gfx>) {
        // (the accuracy study is drawn in the panel, below the particle numbers)
        let (Some(gfx), Some(st)) = (gfx, self.state.get()) else {
            return;
        };
        let blend = self.settings.blend;
        self.viewport.show(
            ui,
            gfx,
            Content::new(&[]).with_overlay(Overlay {
                lines: &[],
                points: &st.billboards,
                blend,
            }),
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sliders_reach_the_simulation() {
        let mut s = ParticlesSettings::default();
        s.emitter.rate = 1000.0;
        let mut st = ParticlesState::new(&s).unwrap();
        for _ in 0..30 {
            st.step(&s, 1.0 / 60.0);
        }
        let n = st.system.particles.len();
        assert!((400..=600).contains(&n), "{n}");
        // beyond MAX_DRAWN the view draws every s-th particle, covering the same area
        let mut many = ParticlesState::new(&ParticlesSettings::default()).unwrap();
        for _ in 0..90 {
            many.step(&ParticlesSettings::default(), 1.0 / 60.0);
        }
        many.update_billboards();
        let n = many.system.particles.len();
        assert!(n > 2 * MAX_DRAWN, "{n}");
        assert!(many.billboards.len() <= MAX_DRAWN && many.stride == n.div_ceil(MAX_DRAWN));
        let area = |st: &ParticlesState| st.billboards.iter().map(|b| b.size * b.size).sum::<f32>();
        let all = {
            let mut one = ParticlesState::new(&ParticlesSettings::default()).unwrap();
            one.system = many.system.clone();
            let p = &one.system.particles;
            let k = (3000.0 / p.len() as f32).sqrt();
            p.life_fractions()
                .map(|t| (fire::size(t) * k).powi(2))
                .sum::<f32>()
        };
        assert!(
            (area(&many) / all - 1.0).abs() < 0.05,
            "{} vs {all}",
            area(&many)
        );
        let mut none = s.clone();
        none.emitter.rate = 0.0;
        let mut st2 = ParticlesState::new(&none).unwrap();
        st2.step(&none, 1.0 / 60.0);
        assert_eq!(st2.system.particles.len(), 0);
    }
}
