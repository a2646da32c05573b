//! Scene 8.1.4: cloth (Skript 8.1) — a mass–spring grid with a slider for every spring family,
//! damping, time step and integrator (explicit, symplectic, implicit); pin and unpin corners,
//! drag particles with the mouse, wind; an energy plot; a blow-up is a message with a reset.
//! One spring's l₀, l(t) and F = k (l(t) − l₀) on each end are on the panel: the spring from the
//! last particle grabbed (at first the top edge's middle) along the chosen family.

use crate::error::AppError;
#[cfg(not(target_arch = "wasm32"))]
use std::sync::mpsc;

use cgar_math::geometry::Ray;
use cgar_render::mesh::Mesh;
use cgar_render::overlay::{Billboard, PointBlend};
use cgar_render::renderer::{DrawItem, GpuMesh, Material, Overlay};
use cgar_sim::cloth::{
    Cloth, ClothIntegrator, ClothParams, GridPlane, SpringFamily, SpringReading,
};
use glam::{Mat4, Vec2, Vec3, Vec4};

use super::Lazy;
use super::SceneInfo;
use crate::gfx::Gfx;
use crate::view3d::{Content, Orbit, OrbitCamera, Viewport3d};

/// Settings of the cloth scene: the library's parameters and the scene's own.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClothSettings {
    /// Particles per side (a change rebuilds the cloth).
    pub n: usize,
    /// The simulation's parameters: stiffnesses, damping, wind, integrator, limits.
    pub params: ClothParams<f32>,
    /// Time step, s.
    pub dt: f32,
    /// Steps per frame.
    pub substeps: usize,
}

impl Default for ClothSettings {
    fn default() -> Self {
        Self {
            n: 64,
            params: ClothParams::default(),
            dt: 1e-3,
            substeps: 8,
        }
    }
}

impl ClothSettings {
    /// The script's model (Skript 8.1.4, decision 17): springs without damping, explicit
    /// Euler; whatever it does is what the lecture's model does (cgar's default damps).
    pub fn lecture() -> Self {
        let mut s = Self::default();
        s.params.spring_damping = 0.0;
        s.params.integrator = ClothIntegrator::ExplicitEuler;
        s
    }
}

/// A frame's steps: the cloth goes to the worker and comes back stepped.
#[cfg(not(target_arch = "wasm32"))]
struct StepJob {
    cloth: Cloth<f32>,
    dt: f32,
    substeps: usize,
}

/// What the worker hands back: the stepped cloth, the first error, the milliseconds taken.
#[cfg(not(target_arch = "wasm32"))]
struct StepDone {
    cloth: Cloth<f32>,
    error: Option<AppError>,
    ms: f32,
}

/// The scene's one worker thread, alive as long as the scene's cloth: fed a cloth per frame
/// through a channel (the cloth moves there and back; nothing is copied), so the UI keeps
/// drawing while implicit steps of a 128² cloth take longer than a frame.
#[cfg(not(target_arch = "wasm32"))]
struct Worker {
    jobs: mpsc::Sender<StepJob>,
    done: mpsc::Receiver<StepDone>,
}

#[cfg(not(target_arch = "wasm32"))]
impl Worker {
    fn spawn() -> Result<Self, AppError> {
        let (jobs, job_rx) = mpsc::channel::<StepJob>();
        let (done_tx, done) = mpsc::channel();
        std::thread::Builder::new()
            .name("cgar cloth".into())
            .spawn(move || {
                // ends when the scene drops its sender
                while let Ok(StepJob {
                    mut cloth,
                    dt,
                    substeps,
                }) = job_rx.recv()
                {
                    let t = web_time::Instant::now();
                    let mut error = None;
                    for _ in 0..substeps {
                        if let Err(e) = cloth.step(dt) {
                            error = Some(e.into());
                            break;
                        }
                    }
                    let ms = t.elapsed().as_secs_f32() * 1e3;
                    if done_tx.send(StepDone { cloth, error, ms }).is_err() {
                        break;
                    }
                }
            })
            .map_err(|e| AppError::Platform(format!("cannot start the cloth worker: {e}")))?;
        Ok(Self { jobs, done })
    }
}

/// The cloth, its mesh, its worker and its history.
pub struct ClothState {
    /// The simulation, here unless the worker is stepping it.
    cloth: Option<Cloth<f32>>,
    /// The positions last drawn (kept while the worker has the cloth).
    positions: Vec<[f32; 3]>,
    /// Pinned particles, as last seen.
    pinned: Vec<usize>,
    /// Particle and spring counts.
    counts: (usize, usize),
    /// The simulated time, s, as last seen.
    pub time: f64,
    mesh: Mesh,
    gpu: Option<GpuMesh>,
    #[cfg(not(target_arch = "wasm32"))]
    worker: Option<Worker>,
    /// Total energy after each frame (J), for the plot.
    pub energy: Vec<f64>,
    /// Set when a step blew up (the step is undone); cleared by a reset.
    pub blew_up: Option<AppError>,
    /// Milliseconds the last frame's steps took.
    pub step_ms: f32,
    dragging: Option<usize>,
    /// Frames drawn while the current job runs (the progress shown).
    pub waiting_frames: u32,
    /// Edits made while a job runs, applied to its result: a drag and corner pinning.
    pending_drag: Option<(usize, [f32; 3])>,
    pending_pins: Option<bool>,
    n: usize,
    /// The spring on the panel: from this particle, of this family.
    pub spring_pick: (usize, SpringFamily),
    /// Its reading when the cloth was last here.
    pub spring: Option<Result<SpringReading<f32>, AppError>>,
}

/// The panel's rows for one spring.
pub fn spring_checks(r: &SpringReading<f32>) -> Vec<super::Check> {
    let [x, y, z] = r.force_on_a;
    let f = glam::DVec3::new(x as f64, y as f64, z as f64);
    vec![
        super::Check::new(
            "spring",
            format!(
                "{:?}, particles {}–{}, k = {:.0} N/m",
                r.family, r.ends.0, r.ends.1, r.stiffness
            ),
        ),
        super::Check::new("l₀", format!("{:.4} m", r.rest_length)),
        super::Check::new("l(t)", format!("{:.4} m", r.length)),
        super::Check::new("k (l(t) − l₀)", format!("{:.3} N", r.elastic)),
        super::Check::new("k_d (v_b − v_a)·n", format!("{:.3} N", r.damping)),
        super::Check::new("F on a (b: the opposite)", format!("{} N", super::fmt3(f))),
    ]
}

/// The partner of particle `a` in an `n`×`n` grid along `family`: the next column (the one
/// before at the right edge), for shear also the next row (the one before at the bottom), for
/// bend two columns on.
pub fn spring_partner(n: usize, a: usize, family: SpringFamily) -> usize {
    let (row, col) = (a / n, a % n);
    let step = if family == SpringFamily::Bend { 2 } else { 1 };
    let col = if col + step < n {
        col + step
    } else {
        col - step
    };
    let row = match family {
        SpringFamily::Shear if row + 1 < n => row + 1,
        SpringFamily::Shear => row - 1,
        _ => row,
    };
    row * n + col
}

impl ClothState {
    /// A fresh cloth hanging from its two top corners.
    pub fn new(s: &ClothSettings) -> Result<Self, AppError> {
        let n = s.n.clamp(2, 256);
        let mut cloth = Cloth::<f32>::grid(n, n)
            .spacing(0.1)
            .particle_mass(0.1)
            .plane(GridPlane::Horizontal)
            .pin_top_corners()
            .build()?;
        cloth.params = s.params.clone();
        let mut positions = Vec::new();
        cloth.interleaved_positions(&mut positions);
        let mesh = Mesh {
            positions: positions.iter().map(|p| Vec3::from_array(*p)).collect(),
            indices: cloth.triangle_indices(),
            uvs: cloth
                .texture_coordinates()
                .into_iter()
                .map(Vec2::from_array)
                .collect(),
            ..Mesh::default()
        };
        let mut state = Self {
            pinned: Vec::new(),
            counts: (cloth.len(), cloth.spring_count()),
            time: cloth.time(),
            cloth: None,
            positions,
            mesh,
            gpu: None,
            #[cfg(not(target_arch = "wasm32"))]
            worker: None,
            energy: Vec::new(),
            blew_up: None,
            step_ms: 0.0,
            dragging: None,
            waiting_frames: 0,
            pending_drag: None,
            pending_pins: None,
            n: s.n,
            spring_pick: (n / 2, SpringFamily::Structural),
            spring: None,
        };
        state.took_back(cloth);
        Ok(state)
    }

    /// The cloth is back on this thread: record what the UI shows of it.
    fn took_back(&mut self, cloth: Cloth<f32>) {
        cloth.interleaved_positions(&mut self.positions);
        self.pinned = (0..cloth.len()).filter(|&p| cloth.is_pinned(p)).collect();
        self.time = cloth.time();
        let (a, family) = self.spring_pick;
        let a = a.min(cloth.len() - 1);
        let b = spring_partner(cloth.nx(), a, family);
        self.spring = Some(cloth.spring(a, b).map_err(AppError::from));
        self.cloth = Some(cloth);
    }

    /// Takes the settings and advances one frame of `substeps` steps on this thread (the
    /// deterministic path the tests use, and the browser's, which has no threads; the desktop
    /// app steps on the worker).
    #[cfg(any(test, target_arch = "wasm32"))]
    pub fn step(&mut self, s: &ClothSettings) {
        let Some(mut cloth) = self.cloth.take() else {
            return;
        };
        if self.blew_up.is_none() {
            cloth.params = s.params.clone();
            let t = web_time::Instant::now();
            for _ in 0..s.substeps {
                if let Err(e) = cloth.step(s.dt) {
                    self.blew_up = Some(e.into());
                    break;
                }
            }
            self.step_ms = t.elapsed().as_secs_f32() * 1e3;
            self.energy_of(&cloth);
        }
        self.took_back(cloth);
    }

    /// One frame on the worker: collects a finished job (applying the edits made meanwhile)
    /// and, when `send` (the scene is not paused), hands the cloth over for the next frame's
    /// steps.
    #[cfg(not(target_arch = "wasm32"))]
    pub fn step_on_worker(&mut self, s: &ClothSettings, send: bool) {
        if self.cloth.is_none() {
            let Some(w) = &self.worker else {
                return;
            };
            match w.done.try_recv() {
                Ok(StepDone {
                    mut cloth,
                    error,
                    ms,
                }) => {
                    self.waiting_frames = 0;
                    self.step_ms = ms;
                    if let Some(p) = self.pending_pins.take() {
                        let _ = pin_corners(&mut cloth, p);
                    }
                    if let Some((i, q)) = self.pending_drag {
                        let _ = cloth.set_position(i, q);
                    }
                    if error.is_some() {
                        self.blew_up = error;
                    }
                    self.energy_of(&cloth);
                    self.took_back(cloth);
                }
                Err(mpsc::TryRecvError::Empty) => {
                    self.waiting_frames += 1;
                    return;
                }
                Err(mpsc::TryRecvError::Disconnected) => {
                    self.worker = None;
                    self.blew_up = Some(AppError::Platform("the cloth worker stopped".into()));
                    return;
                }
            }
        }
        if self.blew_up.is_some() || !send {
            return;
        }
        if self.worker.is_none() {
            match Worker::spawn() {
                Ok(w) => self.worker = Some(w),
                Err(e) => {
                    self.blew_up = Some(e);
                    return;
                }
            }
        }
        let (Some(w), Some(mut cloth)) = (&self.worker, self.cloth.take()) else {
            return;
        };
        cloth.params = s.params.clone();
        let job = StepJob {
            cloth,
            dt: s.dt,
            substeps: s.substeps,
        };
        if let Err(mpsc::SendError(job)) = w.jobs.send(job) {
            self.took_back(job.cloth);
            self.worker = None;
        }
    }

    /// Appends the total energy to the plot's history (the last 600 frames).
    fn energy_of(&mut self, cloth: &Cloth<f32>) {
        self.energy.push(cloth.energy().total());
        if self.energy.len() > 600 {
            self.energy.remove(0);
        }
    }

    /// Pins or unpins the two top corners (now, or when the worker hands the cloth back).
    pub fn set_corners_pinned(&mut self, pinned: bool) -> Result<(), AppError> {
        match &mut self.cloth {
            Some(c) => {
                pin_corners(c, pinned)?;
                self.pinned = (0..c.len()).filter(|&p| c.is_pinned(p)).collect();
                Ok(())
            }
            None => {
                self.pending_pins = Some(pinned);
                Ok(())
            }
        }
    }

    /// Moves particle `i` (now, or when the worker hands the cloth back).
    fn drag_to(&mut self, i: usize, q: [f32; 3]) {
        if let Some(c) = &mut self.cloth {
            let _ = c.set_position(i, q);
        }
        self.positions[i] = q;
        self.pending_drag = Some((i, q));
    }

    /// Whether particle `p` is pinned, as last seen.
    #[cfg(test)]
    pub fn is_pinned(&self, p: usize) -> bool {
        self.pinned.contains(&p)
    }

    /// The mesh on the GPU with this frame's positions (uploaded on first use).
    fn upload(&mut self, gfx: &Gfx) {
        for (m, p) in self.mesh.positions.iter_mut().zip(&self.positions) {
            *m = Vec3::from_array(*p);
        }
        self.mesh.normals.clear();
        let ok = match &self.gpu {
            None => {
                self.gpu = GpuMesh::upload(&gfx.gpu, &self.mesh).ok();
                true
            }
            Some(g) => g.update(&gfx.gpu, &self.mesh).is_ok(),
        };
        if !ok {
            self.gpu = None;
        }
    }
}

fn pin_corners(cloth: &mut Cloth<f32>, pinned: bool) -> Result<(), AppError> {
    let n = cloth.nx();
    for p in [0, n - 1] {
        cloth.set_pinned(p, pinned)?;
    }
    Ok(())
}

/// Scene 8.1.4: mass–spring cloth (Skript 8.1.4).
pub struct ClothScene {
    /// The settings.
    pub settings: ClothSettings,
    /// The cloth.
    pub state: Lazy<ClothState>,
    viewport: Viewport3d,
    /// Pause and single step.
    pub clock: super::Clock,
}

impl Default for ClothScene {
    fn default() -> Self {
        Self {
            settings: ClothSettings::default(),
            state: Lazy::Untried,
            viewport: Viewport3d::new(OrbitCamera::new(Vec3::new(3.2, -3.0, 1.5), 14.0, 0.5, 0.25)),
            clock: super::Clock::default(),
        }
    }
}

impl super::SceneData for ClothScene {
    super::settings_field!(ClothSettings);
    const INFO: &'static SceneInfo = &SceneInfo::new("cloth", "8.1.4 Cloth")
        .section("Skript 8.1.4 (mass–spring cloth after [TPBF87]; implicit steps after [BW98])")
        .gpu();
    const PRESETS: &'static [(super::Preset, super::PresetFn<Self>)] = &[
        (super::LECTURE, |s| s.settings = ClothSettings::lecture()),
        (
            super::Preset::new("damped", "damped springs, symplectic Euler (cgar)"),
            |s| s.settings = ClothSettings::default(),
        ),
        (
            super::Preset::new("implicit", "implicit Euler [BW98]"),
            |s| {
                s.settings = ClothSettings::default();
                s.settings.params.integrator = ClothIntegrator::Implicit;
            },
        ),
    ];
    // the main control: the structural stiffness.
    #[cfg(test)]
    const MAIN_CONTROL: super::MainControl<Self> =
        super::MainControl::<Self>::slider("k structural N/m", 2500.0, |s| {
            s.settings.params.k_structural == 2500.0
        });
    #[cfg(test)]
    fn shows(preset: &str) -> Option<Vec<String>> {
        Some(match preset {
            // Skript 8.1.4's springs as printed: no damping, explicit Euler (decision 17)
            // and the panel's spring: from the top edge's middle (particle 64/2 = 32) to its
            // right neighbour, l₀ the grid spacing 0.1 m, k_structural = 1000 N/m
            "lecture" => vec![
                "model: ExplicitEuler, spring damping k_d = 0.000 N·s/m".into(),
                "spring = Structural, particles 32–33, k = 1000 N/m".into(),
                "l₀ = 0.1000 m".into(),
                "k_d (v_b − v_a)·n = 0.000 N".into(),
            ],
            // cgar's default: ClothParams' damping of 10 N·s/m, symplectic Euler
            "damped" => vec!["model: SymplecticEuler, spring damping k_d = 10.000 N·s/m".into()],
            "implicit" => vec!["model: Implicit, spring damping k_d = 10.000 N·s/m".into()],
            _ => return None,
        })
    }

    fn after_preset(&mut self) {
        self.state = Lazy::Untried;
    }
}

impl super::Scene for ClothScene {
    fn animated(&self) -> bool {
        self.clock.running()
    }

    fn update(&mut self, gfx: Option<&Gfx>, _dt: f32) {
        let run = self.clock.tick();
        if self.state.get().is_some_and(|st| st.n != self.settings.n) {
            self.state = Lazy::Untried;
        }
        let s = &self.settings;
        if let Ok(st) = self.state.get_or_init(|| ClothState::new(s)) {
            // the browser has no threads: the frame's steps run here
            #[cfg(target_arch = "wasm32")]
            if run {
                st.step(s);
            }
            // paused, a job under way still comes back, and no new one goes out
            #[cfg(not(target_arch = "wasm32"))]
            st.step_on_worker(s, run);
            if let Some(gfx) = gfx {
                st.upload(gfx);
            }
        }
    }

    fn panel(&mut self, ui: &mut egui::Ui) {
        let s = &mut self.settings;
        ui.heading("Cloth (Skript 8.1.4)");
        ui.add(egui::Slider::new(&mut s.n, 4..=128).text("grid n (reset)"))
            .on_hover_text(crate::scenes::range_tip(
                "particles per side of the square cloth; changing it rebuilds the cloth",
                4..=128,
            ));
        let p = &mut s.params;
        ui.add(egui::Slider::new(&mut p.k_structural, 0.0..=5000.0).text("k structural N/m"))
            .on_hover_text(crate::scenes::range_tip(
                "stiffness of the springs between grid neighbours, N/m",
                0.0..=5000.0,
            ));
        ui.add(egui::Slider::new(&mut p.k_shear, 0.0..=5000.0).text("k shear N/m"))
            .on_hover_text(crate::scenes::range_tip(
                "stiffness of the diagonal (shear) springs, N/m",
                0.0..=5000.0,
            ));
        ui.add(egui::Slider::new(&mut p.k_bend, 0.0..=5000.0).text("k bend N/m"))
            .on_hover_text(crate::scenes::range_tip(
                "stiffness of the springs that skip one particle (bending), N/m",
                0.0..=5000.0,
            ));
        ui.add(egui::Slider::new(&mut p.spring_damping, 0.0..=50.0).text("damping N·s/m"))
            .on_hover_text(crate::scenes::range_tip(
                "damping along each spring, N·s/m",
                0.0..=50.0,
            ));
        ui.add(egui::Slider::new(&mut p.wind[2], -0.5..=0.5).text("wind N"))
            .on_hover_text(crate::scenes::range_tip(
                "constant wind force on every particle along z, N",
                -0.5..=0.5,
            ));
        ui.monospace(format!(
            "model: {:?}, spring damping k_d = {:.3} N·s/m",
            p.integrator, p.spring_damping
        ));
        egui::ComboBox::from_label("integrator")
            .selected_text(format!("{:?}", p.integrator))
            .show_ui(ui, |ui| {
                for i in [
                    ClothIntegrator::ExplicitEuler,
                    ClothIntegrator::SymplecticEuler,
                    ClothIntegrator::Implicit,
                ] {
                    ui.selectable_value(&mut p.integrator, i, format!("{i:?}"));
                }
            })
            .response
            .on_hover_text(
                "explicit Euler gains energy, symplectic Euler keeps it bounded, implicit \
                 Euler [BW98] stays stable with stiff springs and large steps",
            );
        ui.add(
            egui::Slider::new(&mut s.dt, 1e-4..=2e-2)
                .logarithmic(true)
                .text("dt s"),
        )
        .on_hover_text(crate::scenes::range_tip(
            "time step of one integration step, seconds",
            1e-4..=2e-2,
        ));
        ui.add(egui::Slider::new(&mut s.substeps, 1..=32).text("steps / frame"))
            .on_hover_text(crate::scenes::range_tip(
                "integration steps taken per drawn frame",
                1..=32,
            ));
        self.clock.ui(ui);
        if ui
            .button("Reset cloth")
            .on_hover_text("rebuild the cloth flat, at rest")
            .clicked()
        {
            self.state = Lazy::Untried;
        }
        if let Some(e) = self.state.error() {
            super::error_label(ui, e);
        }
        let Some(st) = self.state.get_mut() else {
            return;
        };
        ui.horizontal(|ui| {
            if ui
                .button("Pin corners")
                .on_hover_text("hold the two top corners in place")
                .clicked()
            {
                let _ = st.set_corners_pinned(true);
            }
            if ui
                .button("Unpin corners")
                .on_hover_text("let the top corners fall too")
                .clicked()
            {
                let _ = st.set_corners_pinned(false);
            }
        });
        ui.monospace(format!(
            "{} particles, {} springs, t = {:.3} s",
            st.counts.0, st.counts.1, st.time
        ));
        ui.monospace(format!(
            "steps {:.2} ms, render {:.1} ms",
            st.step_ms, self.viewport.view.last_ms
        ));
        if st.waiting_frames > 1 {
            ui.monospace(format!("stepping… ({} frames)", st.waiting_frames));
        }
        if let Some(e) = &st.blew_up {
            super::error_label(ui, format!("blew up: {e}"));
            ui.label("Lower dt or the stiffness, or pick the implicit integrator, then reset.");
        }
        // (a horizontal row does not wrap: the label on a line of its own keeps the panel narrow)
        ui.label("The spring from the last particle grabbed:");
        ui.horizontal(|ui| {
            for (f, name) in [
                (SpringFamily::Structural, "structural"),
                (SpringFamily::Shear, "shear"),
                (SpringFamily::Bend, "bend"),
            ] {
                ui.selectable_value(&mut st.spring_pick.1, f, name)
                    .on_hover_text(format!(
                        "pick among the {name} springs (click one in the view)"
                    ));
            }
        });
        match &st.spring {
            Some(Ok(r)) => super::checks_ui(ui, "This spring (Skript 8.1.4)", &spring_checks(r)),
            Some(Err(e)) => super::error_label(ui, e),
            None => {}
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

    /// Draws the cloth; drag a particle with the left mouse button (shift/right: the camera
    /// pans, scroll zooms; dragging empty space orbits).
    fn view(&mut self, ui: &mut egui::Ui, gfx: Option<&Gfx>) {
        let (Some(gfx), Some(st)) = (gfx, self.state.get_mut()) else {
            return;
        };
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
        let pins: Vec<Billboard> = st
            .pinned
            .iter()
            .map(|&p| Billboard {
                center: st.positions[p],
                size: 0.15,
                color: [1.0, 0.3, 0.2, 1.0],
            })
            .collect();
        let shown = self.viewport.show(
            ui,
            gfx,
            Content::new(&items)
                .with_overlay(Overlay {
                    lines: &[],
                    points: &pins,
                    blend: PointBlend::Alpha,
                })
                .with_orbit(Orbit::Manual),
        );
        drop(items);
        // drag a particle: the nearest to the pointer's ray, moved in the plane facing the camera
        let ray = shown
            .hover_pixel()
            .and_then(|px| shown.pipeline.and_then(|p| p.pixel_ray(px).ok()));
        if shown.response.drag_started_by(egui::PointerButton::Primary)
            && !ui.input(|i| i.modifiers.shift)
            && let Some(r) = &ray
        {
            st.dragging = particle_under(&st.positions, r, GRAB_RADIUS);
            if let Some(p) = st.dragging {
                st.spring_pick.0 = p;
            }
        }
        if shown.response.drag_stopped() {
            st.dragging = None;
            st.pending_drag = None;
        }
        let camera = &mut self.viewport.camera;
        match (st.dragging, &ray) {
            (Some(i), Some(r)) if shown.response.dragged() => {
                let p = Vec3::from_array(st.positions[i]);
                let facing = camera.eye() - camera.target;
                if let Some(q) = drag_point(p, r, facing) {
                    st.drag_to(i, q.to_array());
                }
            }
            _ => camera.handle(ui, &shown.response),
        }
    }
}

/// How far from the pointer's ray (m) a particle may be and still be grabbed.
const GRAB_RADIUS: f32 = 0.2;

/// The particle nearest to `ray` (by distance from the line), if one lies within `radius`.
fn particle_under(positions: &[[f32; 3]], ray: &Ray<Vec3>, radius: f32) -> Option<usize> {
    positions
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let d = Vec3::from_array(*p) - ray.origin;
            (i, (d - ray.direction * d.dot(ray.direction)).length())
        })
        .filter(|(_, d)| *d < radius)
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(i, _)| i)
}

/// Where the pointer's ray meets the plane through the dragged particle `p` that faces the
/// camera (normal `facing`, eye minus target): the particle follows the pointer at its depth.
/// `None` when the ray runs along that plane.
fn drag_point(p: Vec3, ray: &Ray<Vec3>, facing: Vec3) -> Option<Vec3> {
    let normal = facing.normalize_or_zero();
    let denom = ray.direction.dot(normal);
    (denom.abs() > 1e-6).then(|| {
        let t = (p - ray.origin).dot(normal) / denom;
        ray.origin + ray.direction * t
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Grabbing by hand: a ray straight down through particle (2, 3) of the flat cloth picks
    /// it, and so does one 0.04 m beside it; 0.15 m outside the grid's corner the corner is
    /// grabbed, 0.25 m outside nothing. A drag
    /// seen from +z moves the particle in its plane z = const to where the ray crosses it.
    /// The spring partners by hand on a 4×4 grid: 5 (row 1, column 1) → 6 along a row, → 10
    /// on the diagonal, → 7 two on; at the edges the spring goes back: 7 → 6, 3 → 1 (bend),
    /// 15 (row 3, column 3) → row 2, column 2 = 10 (shear).
    #[test]
    fn spring_partners_stay_in_the_grid() {
        assert_eq!(spring_partner(4, 5, SpringFamily::Structural), 6);
        assert_eq!(spring_partner(4, 5, SpringFamily::Shear), 10);
        assert_eq!(spring_partner(4, 5, SpringFamily::Bend), 7);
        assert_eq!(spring_partner(4, 7, SpringFamily::Structural), 6);
        assert_eq!(spring_partner(4, 15, SpringFamily::Shear), 10);
        assert_eq!(spring_partner(4, 3, SpringFamily::Bend), 1);
    }

    #[test]
    fn particles_are_grabbed_and_dragged_by_hand() {
        let st = ClothState::new(&ClothSettings {
            n: 8,
            ..Default::default()
        })
        .unwrap();
        let pos = &st.positions;
        let target = 3 * 8 + 2;
        let p = Vec3::from_array(pos[target]);
        let down = |x: Vec3| Ray::new(x + Vec3::Y * 5.0, -Vec3::Y).unwrap();
        assert_eq!(particle_under(pos, &down(p), GRAB_RADIUS), Some(target));
        // spacing 0.1: 0.04 beside it is still nearest to it
        assert_eq!(
            particle_under(pos, &down(p + Vec3::new(0.04, 0.0, 0.0)), GRAB_RADIUS),
            Some(target)
        );
        // beyond the grid's edge by 0.15 the edge particle is grabbed, by 0.25 nothing
        let corner = Vec3::from_array(pos[0]);
        let side = corner - Vec3::new(0.15, 0.0, 0.0);
        assert_eq!(particle_under(pos, &down(side), GRAB_RADIUS), Some(0));
        let far = corner - Vec3::new(0.25, 0.0, 0.0);
        assert_eq!(particle_under(pos, &down(far), GRAB_RADIUS), None);
        // looking along −z from eye (0.3, 0.4, 5) at the point (0.7, −0.2, p.z): the particle
        // moves there, keeping its depth
        let eye = Vec3::new(0.3, 0.4, 5.0);
        let aim = Vec3::new(0.7, -0.2, p.z);
        let ray = Ray::new(eye, aim - eye).unwrap();
        let q = drag_point(p, &ray, Vec3::Z * 3.0).unwrap();
        assert!((q - aim).length() < 1e-5, "{q} vs {aim}");
        // a ray along the plane has no crossing
        let grazing = Ray::new(eye, Vec3::X).unwrap();
        assert_eq!(drag_point(p, &grazing, Vec3::Z), None);
    }

    /// A drag made while the worker steps is applied to the cloth it hands back, and the
    /// dragged particle stays where the pointer holds it frame after frame.
    #[test]
    fn a_dragged_particle_follows_the_pointer_across_worker_steps() {
        let s = ClothSettings {
            n: 8,
            ..Default::default()
        };
        let mut st = ClothState::new(&s).unwrap();
        let q = [0.35, -0.1, 0.4];
        st.step_on_worker(&s, true);
        st.drag_to(20, q);
        let mut arrived = 0;
        for _ in 0..5000 {
            let t = st.time;
            st.step_on_worker(&s, true);
            if st.time > t {
                arrived += 1;
                assert_eq!(st.positions[20], q, "after worker frame {arrived}");
                if arrived == 3 {
                    break;
                }
            }
            std::thread::sleep(std::time::Duration::from_millis(1));
        }
        assert_eq!(arrived, 3);
        // released: the springs and gravity move it again
        st.pending_drag = None;
        for _ in 0..5000 {
            let t = st.time;
            st.step_on_worker(&s, true);
            if st.time > t {
                break;
            }
            std::thread::sleep(std::time::Duration::from_millis(1));
        }
        assert_ne!(st.positions[20], q);
    }

    #[test]
    fn blow_up_is_caught_and_stops_the_cloth() {
        let s = ClothSettings {
            n: 16,
            params: ClothParams {
                integrator: ClothIntegrator::ExplicitEuler,
                k_structural: 5000.0,
                ..Default::default()
            },
            dt: 2e-2,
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
        assert!(!st.is_pinned(0));
    }

    #[test]
    fn worker_steps_arrive_and_keep_edits() {
        let s = ClothSettings {
            n: 16,
            ..Default::default()
        };
        let mut st = ClothState::new(&s).unwrap();
        let t0 = st.time;
        st.step_on_worker(&s, true);
        assert!(st.cloth.is_none(), "the cloth went to the worker");
        // an edit while the worker runs is applied to its result
        st.set_corners_pinned(false).unwrap();
        for _ in 0..500 {
            st.step_on_worker(&s, true);
            if st.time > t0 {
                break;
            }
            std::thread::sleep(std::time::Duration::from_millis(2));
        }
        assert!(st.time > t0, "no worker step arrived");
        assert!(!st.is_pinned(0), "the unpin made during the step was lost");
        assert!(!st.energy.is_empty());
        // the same worker serves frame after frame: ten more frames advance ten times
        let t1 = st.time;
        let mut frames = 0;
        for _ in 0..5000 {
            let before = st.time;
            st.step_on_worker(&s, true);
            if st.time > before {
                frames += 1;
                if frames == 10 {
                    break;
                }
            }
            std::thread::sleep(std::time::Duration::from_millis(1));
        }
        assert_eq!(frames, 10);
        let expected = t1 + 10.0 * (s.substeps as f64) * s.dt as f64;
        assert!(
            (st.time - expected).abs() < 1e-6,
            "{} vs {expected}",
            st.time
        );
    }
}
