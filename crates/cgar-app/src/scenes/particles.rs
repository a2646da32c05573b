//! Scene 9: particles and fire (Skript 8.1) — an emitter with rate, lifetime, wind and
//! gravity sliders, particles drawn as additive billboards; particle count and step time.

use cgar_render::overlay::{Billboard, PointBlend};
use cgar_render::renderer::Overlay;
use cgar_sim::particles::{ParticleParams, ParticleSystem, fire};
use glam::{Vec3, Vec4};

use crate::view3d::{Frame3d, OrbitCamera, Render3d, View3d, default_light};

/// Settings of the particle scene.
#[derive(Debug, Clone, PartialEq)]
pub struct ParticlesSettings {
    /// Particles per second.
    pub rate: f32,
    /// Mean lifetime, s.
    pub lifetime: f32,
    /// Wind force along x, N (per particle of 1 g).
    pub wind: f32,
    /// Gravity, m/s² (downwards).
    pub gravity: f32,
    /// Buoyancy, m/s² (upwards).
    pub buoyancy: f32,
    /// Most particles alive.
    pub max_particles: usize,
    /// Additive blending (fire) instead of alpha.
    pub additive: bool,
    /// Pause the simulation.
    pub paused: bool,
    /// The orbit camera.
    pub camera: OrbitCamera,
}

impl Default for ParticlesSettings {
    fn default() -> Self {
        let f = fire::forces();
        Self {
            rate: 50_000.0,
            lifetime: 2.0,
            wind: f.wind.x,
            gravity: -f.gravity.y,
            buoyancy: f.buoyancy.y,
            max_particles: 100_000,
            additive: true,
            paused: false,
            camera: OrbitCamera::new(Vec3::new(0.0, 1.0, 0.0), 4.0, 0.0, 0.15),
        }
    }
}

/// The simulation, its billboards and timing.
pub struct ParticlesState {
    /// The particle system.
    pub system: ParticleSystem,
    billboards: Vec<Billboard>,
    view: View3d,
    /// Milliseconds of the last step.
    pub step_ms: f32,
    /// The last error.
    pub error: Option<String>,
}

impl ParticlesState {
    /// A fresh system for the settings.
    pub fn new(s: &ParticlesSettings) -> Result<Self, String> {
        let mut system = ParticleSystem::new(ParticleParams {
            forces: fire::forces(),
            max_particles: s.max_particles,
            ..Default::default()
        })
        .map_err(|e| e.to_string())?;
        system
            .add_emitter(fire::emitter(Vec3::ZERO))
            .map_err(|e| e.to_string())?;
        Ok(Self {
            system,
            billboards: Vec::new(),
            view: View3d::default(),
            step_ms: 0.0,
            error: None,
        })
    }

    /// Copies the sliders into the system and steps it by `dt`.
    pub fn step(&mut self, s: &ParticlesSettings, dt: f32) {
        self.system.params.forces.wind = Vec3::new(s.wind, 0.0, 0.0);
        self.system.params.forces.gravity = Vec3::new(0.0, -s.gravity, 0.0);
        self.system.params.forces.buoyancy = Vec3::new(0.0, s.buoyancy, 0.0);
        self.system.params.max_particles = s.max_particles;
        if let Some(e) = self.system.emitter_mut(0) {
            e.rate = s.rate;
            e.lifetime = s.lifetime;
        }
        let t = std::time::Instant::now();
        self.error = self.system.step(dt).err().map(|e| e.to_string());
        self.step_ms = t.elapsed().as_secs_f32() * 1e3;
    }
}

/// The parameter panel.
pub fn particles_panel_ui(
    ui: &mut egui::Ui,
    s: &mut ParticlesSettings,
    state: Option<&ParticlesState>,
) {
    ui.heading("Particles and fire");
    ui.add(
        egui::Slider::new(&mut s.rate, 0.0..=200_000.0)
            .logarithmic(true)
            .text("rate /s"),
    );
    ui.add(egui::Slider::new(&mut s.lifetime, 0.1..=5.0).text("lifetime s"));
    ui.add(egui::Slider::new(&mut s.wind, -0.02..=0.02).text("wind N"));
    ui.add(egui::Slider::new(&mut s.gravity, 0.0..=20.0).text("gravity m/s²"));
    ui.add(egui::Slider::new(&mut s.buoyancy, 0.0..=20.0).text("buoyancy m/s²"));
    ui.add(
        egui::Slider::new(&mut s.max_particles, 1000..=1_000_000)
            .logarithmic(true)
            .text("max particles"),
    );
    ui.checkbox(&mut s.additive, "additive blending");
    ui.checkbox(&mut s.paused, "pause");
    if let Some(st) = state {
        ui.monospace(format!("alive {}", st.system.particles.len()));
        ui.monospace(format!(
            "step {:.2} ms, render {:.1} ms",
            st.step_ms, st.view.last_ms
        ));
        if let Some(e) = &st.error {
            ui.colored_label(egui::Color32::LIGHT_RED, e);
        }
    }
    if ui.button("Reset view").clicked() {
        s.camera.reset();
    }
}

/// Steps and draws the particles.
pub fn particles_view(
    ui: &mut egui::Ui,
    s: &mut ParticlesSettings,
    r3d: &Render3d,
    st: &mut ParticlesState,
    dt: f32,
) {
    if !s.paused {
        st.step(s, dt);
    }
    let p = &st.system.particles;
    // density-normalised splats: beyond ~3000 particles each billboard shrinks so that the
    // covered area n·size² stays constant — the flame keeps its brightness instead of
    // saturating to white, and the fill cost no longer grows with the count
    let k = (3000.0 / p.len().max(1) as f32).min(1.0).sqrt();
    st.billboards.clear();
    st.billboards
        .extend(p.positions.iter().zip(p.life_fractions()).map(|(x, t)| {
            let c: Vec4 = fire::colour(t);
            Billboard {
                center: x.to_array(),
                size: fire::size(t) * k,
                color: c.to_array(),
            }
        }));
    let size = ui.available_size();
    let shown = st.view.show(
        ui,
        r3d,
        size,
        Frame3d {
            camera: s.camera.gpu_camera(),
            light: default_light(),
            background: Vec4::new(0.01, 0.01, 0.015, 1.0),
            items: &[],
            overlay: Overlay {
                lines: &[],
                points: &st.billboards,
                blend: if s.additive {
                    PointBlend::Additive
                } else {
                    PointBlend::Alpha
                },
            },
        },
    );
    s.camera.handle(ui, &shown.response);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sliders_reach_the_simulation() {
        let s = ParticlesSettings {
            rate: 1000.0,
            ..Default::default()
        };
        let mut st = ParticlesState::new(&s).unwrap();
        for _ in 0..30 {
            st.step(&s, 1.0 / 60.0);
        }
        let n = st.system.particles.len();
        assert!((400..=600).contains(&n), "{n}");
        let none = ParticlesSettings { rate: 0.0, ..s };
        let mut st2 = ParticlesState::new(&none).unwrap();
        st2.step(&none, 1.0 / 60.0);
        assert_eq!(st2.system.particles.len(), 0);
    }
}
