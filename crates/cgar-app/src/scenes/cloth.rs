//! Scene 10: cloth (Skript 8.1) — a mass–spring grid with a slider for every spring family,
//! damping, time step and integrator (explicit, symplectic, implicit); pin and unpin corners,
//! drag particles with the mouse, wind; an energy plot; a blow-up is a message with a reset.

use cgar_render::mesh::Mesh;
use cgar_render::overlay::{Billboard, PointBlend};
use cgar_render::renderer::{DrawItem, GpuMesh, Material, Overlay};
use cgar_sim::cloth::{Cloth, ClothIntegrator, ClothParams, GridPlane};
use glam::{Mat4, Vec2, Vec3, Vec4};

use crate::view3d::{BACKGROUND, Frame3d, OrbitCamera, Render3d, View3d, default_light};

/// Settings of the cloth scene.
#[derive(Debug, Clone, PartialEq)]
pub struct ClothSettings {
    /// Particles per side.
    pub n: usize,
    /// Structural stiffness, N/m.
    pub k_structural: f32,
    /// Shear stiffness, N/m.
    pub k_shear: f32,
    /// Bend stiffness, N/m.
    pub k_bend: f32,
    /// Spring damping, N·s/m.
    pub damping: f32,
    /// Time step, s.
    pub dt: f32,
    /// Sub-steps per frame.
    pub substeps: usize,
    /// Integrator.
    pub integrator: ClothIntegrator,
    /// Wind force along z per particle, N.
    pub wind: f32,
    /// The orbit camera.
    pub camera: OrbitCamera,
}

impl Default for ClothSettings {
    fn default() -> Self {
        Self {
            n: 64,
            k_structural: 1000.0,
            k_shear: 1000.0,
            k_bend: 1000.0,
            damping: 10.0,
            dt: 1e-3,
            substeps: 8,
            integrator: ClothIntegrator::SymplecticEuler,
            wind: 0.0,
            camera: OrbitCamera::new(Vec3::new(3.2, -3.0, 1.5), 14.0, 0.5, 0.25),
        }
    }
}

impl ClothSettings {
    /// Copies the sliders into the simulation's parameters (the rest stay as they are).
    pub fn apply(&self, params: &mut ClothParams<f32>) {
        params.k_structural = self.k_structural;
        params.k_shear = self.k_shear;
        params.k_bend = self.k_bend;
        params.spring_damping = self.damping;
        params.wind = [0.0, 0.0, self.wind];
        params.integrator = self.integrator;
    }
}

/// The cloth, its mesh and its history.
pub struct ClothState {
    /// The simulation.
    pub cloth: Cloth<f32>,
    mesh: Mesh,
    gpu: Option<GpuMesh>,
    view: View3d,
    /// Total energy after each frame (J), for the plot.
    pub energy: Vec<f64>,
    /// Set when a step blew up (the step is undone); cleared by a reset.
    pub blew_up: Option<String>,
    /// Milliseconds the last frame's steps took.
    pub step_ms: f32,
    dragging: Option<usize>,
    /// The frame's steps running on a worker thread.
    job: Option<std::sync::mpsc::Receiver<StepJob>>,
    /// Frames drawn while the current job runs (the progress shown).
    pub waiting_frames: u32,
    /// Edits made while a job runs, re-applied to its result: (particle, position) drags and
    /// corner pinning.
    pending_drag: Option<(usize, [f32; 3])>,
    pending_pins: Option<bool>,
}

/// What a worker hands back: the stepped cloth, the first error, the time taken.
type StepJob = (Cloth<f32>, Option<String>, f32);

impl ClothState {
    /// A fresh cloth hanging from its two top corners.
    pub fn new(s: &ClothSettings) -> Result<Self, String> {
        let n = s.n.clamp(2, 256);
        let cloth = Cloth::<f32>::grid(n, n)
            .spacing(0.1)
            .particle_mass(0.1)
            .plane(GridPlane::Horizontal)
            .pin_top_corners()
            .build()
            .map_err(|e| e.to_string())?;
        let mut mesh = Mesh::default();
        let mut pos = Vec::new();
        cloth.interleaved_positions(&mut pos);
        mesh.positions = pos.iter().map(|p| Vec3::from_array(*p)).collect();
        for j in 0..n - 1 {
            for i in 0..n - 1 {
                let (a, b, c, d) = (
                    (j * n + i) as u32,
                    (j * n + i + 1) as u32,
                    ((j + 1) * n + i + 1) as u32,
                    ((j + 1) * n + i) as u32,
                );
                // one winding: a second, reversed copy would z-fight with the first
                mesh.indices.extend([a, c, b, a, d, c]);
            }
        }
        mesh.uvs = (0..n * n)
            .map(|k| Vec2::new((k % n) as f32, (k / n) as f32) / n as f32)
            .collect();
        Ok(Self {
            cloth,
            mesh,
            gpu: None,
            view: View3d::default(),
            energy: Vec::new(),
            blew_up: None,
            step_ms: 0.0,
            dragging: None,
            job: None,
            waiting_frames: 0,
            pending_drag: None,
            pending_pins: None,
        })
    }

    /// Copies the sliders and advances one frame of `substeps` steps on this thread (the
    /// deterministic path the tests use; the app uses [`Self::step_background`]).
    #[cfg(test)]
    pub fn step(&mut self, s: &ClothSettings) {
        if self.blew_up.is_some() {
            return;
        }
        s.apply(&mut self.cloth.params);
        let t = std::time::Instant::now();
        for _ in 0..s.substeps {
            if let Err(e) = self.cloth.step(s.dt) {
                self.blew_up = Some(e.to_string());
                break;
            }
        }
        self.step_ms = t.elapsed().as_secs_f32() * 1e3;
        self.record_energy();
    }

    /// The frame's steps off the UI thread: takes a finished worker's cloth and starts
    /// the next frame's steps on a new worker; while one runs the UI keeps drawing the last
    /// cloth (implicit steps of a 128² cloth take longer than a frame).
    pub fn step_background(&mut self, s: &ClothSettings) {
        if let Some(rx) = &self.job {
            match rx.try_recv() {
                Ok((cloth, error, ms)) => {
                    self.job = None;
                    self.waiting_frames = 0;
                    self.cloth = cloth;
                    self.step_ms = ms;
                    if let Some(p) = self.pending_pins.take() {
                        let _ = self.set_corners_pinned(p);
                    }
                    if let Some((i, q)) = self.pending_drag {
                        let _ = self.cloth.set_position(i, q);
                    }
                    if error.is_some() {
                        self.blew_up = error;
                    }
                    self.record_energy();
                }
                Err(std::sync::mpsc::TryRecvError::Empty) => {
                    self.waiting_frames += 1;
                    return;
                }
                Err(std::sync::mpsc::TryRecvError::Disconnected) => {
                    self.job = None;
                    self.blew_up = Some("the cloth worker stopped".into());
                    return;
                }
            }
        }
        if self.blew_up.is_some() {
            return;
        }
        let mut cloth = self.cloth.clone();
        s.apply(&mut cloth.params);
        let (dt, substeps) = (s.dt, s.substeps);
        let (tx, rx) = std::sync::mpsc::channel();
        std::thread::spawn(move || {
            let t = std::time::Instant::now();
            let mut error = None;
            for _ in 0..substeps {
                if let Err(e) = cloth.step(dt) {
                    error = Some(e.to_string());
                    break;
                }
            }
            let _ = tx.send((cloth, error, t.elapsed().as_secs_f32() * 1e3));
        });
        self.job = Some(rx);
    }

    /// Appends the total energy to the plot's history (the last 600 frames).
    fn record_energy(&mut self) {
        self.energy.push(self.cloth.energy().total());
        if self.energy.len() > 600 {
            self.energy.remove(0);
        }
    }

    /// Pins or unpins the two top corners.
    pub fn set_corners_pinned(&mut self, pinned: bool) -> Result<(), String> {
        if self.job.is_some() {
            self.pending_pins = Some(pinned);
        }
        let n = self.cloth.nx();
        for p in [0, n - 1] {
            self.cloth
                .set_pinned(p, pinned)
                .map_err(|e| e.to_string())?;
        }
        Ok(())
    }
}

/// The parameter panel.
pub fn cloth_panel_ui(ui: &mut egui::Ui, s: &mut ClothSettings, state: Option<&mut ClothState>) {
    ui.heading("Cloth");
    ui.add(egui::Slider::new(&mut s.n, 4..=128).text("grid n (reset)"));
    ui.add(egui::Slider::new(&mut s.k_structural, 0.0..=5000.0).text("k structural N/m"));
    ui.add(egui::Slider::new(&mut s.k_shear, 0.0..=5000.0).text("k shear N/m"));
    ui.add(egui::Slider::new(&mut s.k_bend, 0.0..=5000.0).text("k bend N/m"));
    ui.add(egui::Slider::new(&mut s.damping, 0.0..=50.0).text("damping N·s/m"));
    ui.add(
        egui::Slider::new(&mut s.dt, 1e-4..=2e-2)
            .logarithmic(true)
            .text("dt s"),
    );
    ui.add(egui::Slider::new(&mut s.substeps, 1..=32).text("steps / frame"));
    ui.add(egui::Slider::new(&mut s.wind, -0.5..=0.5).text("wind N"));
    egui::ComboBox::from_label("integrator")
        .selected_text(format!("{:?}", s.integrator))
        .show_ui(ui, |ui| {
            for i in [
                ClothIntegrator::ExplicitEuler,
                ClothIntegrator::SymplecticEuler,
                ClothIntegrator::Implicit,
            ] {
                ui.selectable_value(&mut s.integrator, i, format!("{i:?}"));
            }
        });
    let Some(st) = state else { return };
    ui.horizontal(|ui| {
        if ui.button("Pin corners").clicked() {
            let _ = st.set_corners_pinned(true);
        }
        if ui.button("Unpin corners").clicked() {
            let _ = st.set_corners_pinned(false);
        }
    });
    ui.monospace(format!(
        "{} particles, {} springs",
        st.cloth.len(),
        st.cloth.spring_count()
    ));
    ui.monospace(format!(
        "steps {:.2} ms, render {:.1} ms",
        st.step_ms, st.view.last_ms
    ));
    if let Some(e) = &st.blew_up {
        ui.colored_label(egui::Color32::LIGHT_RED, format!("blew up: {e}"));
        ui.label("Lower dt or the stiffness, or pick the implicit integrator, then reset.");
    }
    let pts: egui_plot::PlotPoints = st
        .energy
        .iter()
        .enumerate()
        .map(|(i, e)| [i as f64, *e])
        .collect();
    egui_plot::Plot::new("cloth_energy")
        .height(140.0)
        .x_axis_label("frame")
        .y_axis_label("energy J")
        .show(ui, |p| p.line(egui_plot::Line::new("total energy", pts)));
}

/// Steps and draws the cloth; drag a particle with the left mouse button (shift/right: orbit
/// camera pans, scroll zooms; dragging empty space orbits).
pub fn cloth_view(ui: &mut egui::Ui, s: &mut ClothSettings, r3d: &Render3d, st: &mut ClothState) {
    st.step_background(s);
    let mut pos = Vec::new();
    st.cloth.interleaved_positions(&mut pos);
    for (m, p) in st.mesh.positions.iter_mut().zip(&pos) {
        *m = Vec3::from_array(*p);
    }
    st.mesh.normals.clear();
    if st.gpu.is_none() {
        st.gpu = GpuMesh::upload(&r3d.gpu, &st.mesh).ok();
    } else if let Some(g) = &st.gpu
        && g.update(&r3d.gpu, &st.mesh).is_err()
    {
        st.gpu = None;
    }
    let items: Vec<DrawItem<'_>> = st
        .gpu
        .iter()
        .map(|g| DrawItem {
            mesh: g,
            world_from_object: Mat4::IDENTITY,
            material: Material {
                base_color: Vec4::new(0.25, 0.45, 0.85, 1.0),
                specular: 0.2,
                ..Default::default()
            },
            texture: None,
        })
        .collect();
    let pins: Vec<Billboard> = (0..st.cloth.len())
        .filter(|&p| st.cloth.is_pinned(p))
        .map(|p| Billboard {
            center: pos[p],
            size: 0.15,
            color: [1.0, 0.3, 0.2, 1.0],
        })
        .collect();
    let size = ui.available_size();
    let shown = st.view.show(
        ui,
        r3d,
        size,
        Frame3d {
            camera: s.camera.gpu_camera(),
            light: default_light(),
            background: BACKGROUND,
            items: &items,
            overlay: Overlay {
                lines: &[],
                points: &pins,
                blend: PointBlend::Alpha,
            },
        },
    );
    // drag a particle: the nearest to the pointer's ray, moved in the plane facing the camera
    let ray = shown
        .hover_pixel()
        .and_then(|px| shown.pipeline.and_then(|p| p.pixel_ray(px).ok()));
    if shown.response.drag_started_by(egui::PointerButton::Primary)
        && !ui.input(|i| i.modifiers.shift)
        && let Some(r) = &ray
    {
        st.dragging = pos
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let d = Vec3::from_array(*p) - r.origin;
                (i, (d - r.direction * d.dot(r.direction)).length())
            })
            .filter(|(_, d)| *d < 0.2)
            .min_by(|a, b| a.1.total_cmp(&b.1))
            .map(|(i, _)| i);
    }
    if shown.response.drag_stopped() {
        st.dragging = None;
        st.pending_drag = None;
    }
    match (st.dragging, &ray) {
        (Some(i), Some(r)) if shown.response.dragged() => {
            let p = Vec3::from_array(pos[i]);
            let normal = (s.camera.eye() - s.camera.target).normalize_or_zero();
            let denom = r.direction.dot(normal);
            if denom.abs() > 1e-6 {
                let t = (p - r.origin).dot(normal) / denom;
                let q = r.origin + r.direction * t;
                let _ = st.cloth.set_position(i, q.to_array());
                st.pending_drag = Some((i, q.to_array()));
            }
        }
        _ => s.camera.handle(ui, &shown.response),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blow_up_is_caught_and_stops_the_cloth() {
        let s = ClothSettings {
            n: 16,
            integrator: ClothIntegrator::ExplicitEuler,
            dt: 2e-2,
            k_structural: 5000.0,
            ..Default::default()
        };
        let mut st = ClothState::new(&s).unwrap();
        for _ in 0..200 {
            st.step(&s);
        }
        assert!(
            st.blew_up.is_some(),
            "explicit Euler at dt = 20 ms must blow up"
        );
        // the stable defaults swing without one
        let s = ClothSettings {
            n: 16,
            ..Default::default()
        };
        let mut st = ClothState::new(&s).unwrap();
        for _ in 0..50 {
            st.step(&s);
        }
        assert!(st.blew_up.is_none() && st.energy.len() == 50);
        st.set_corners_pinned(false).unwrap();
        assert!(!st.cloth.is_pinned(0));
    }

    #[test]
    fn background_steps_arrive_and_keep_edits() {
        let s = ClothSettings {
            n: 16,
            ..Default::default()
        };
        let mut st = ClothState::new(&s).unwrap();
        let t0 = st.cloth.time();
        st.step_background(&s);
        // an edit while the worker runs is applied to its result
        st.set_corners_pinned(false).unwrap();
        for _ in 0..500 {
            st.step_background(&s);
            if st.cloth.time() > t0 {
                break;
            }
            std::thread::sleep(std::time::Duration::from_millis(2));
        }
        assert!(st.cloth.time() > t0, "no background step arrived");
        assert!(
            !st.cloth.is_pinned(0),
            "the unpin made during the step was lost"
        );
        assert!(!st.energy.is_empty());
    }
}
