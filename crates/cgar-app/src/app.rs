//! The app: scene list (left), view (centre), parameters and numbers (right), a File menu,
//! drag-and-drop of models loaded off the UI thread, and the scripted run modes used for
//! screenshots and frame-time measurements.

use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::{AtomicI32, Ordering};
use std::sync::mpsc;
use std::time::Instant;

use cgar_render::loaders::{LoadedMesh, load_model};

use crate::scenes::SceneId;
use crate::scenes::camera::{CameraResources, CameraSettings, camera_panel_ui, camera_view};
use crate::scenes::cloth::{ClothSettings, ClothState, cloth_panel_ui, cloth_view};
use crate::scenes::coordinates::{CoordinatesSettings, coordinates_panel_ui, coordinates_view};
use crate::scenes::curves::{CurvesSettings, curves_panel_ui, curves_view};
use crate::scenes::deformables::{
    DeformablesSettings, DeformablesState, deformables_panel_ui, deformables_view,
};
use crate::scenes::ik::{IkOutcome, IkSettings, ik_panel_ui, ik_view};
use crate::scenes::lighting::{
    LightingResources, LightingSettings, LoadedModel, lighting_panel_ui, lighting_view,
};
use crate::scenes::particles::{
    ParticlesSettings, ParticlesState, particles_panel_ui, particles_view,
};
use crate::scenes::rigid::{RigidSettings, rigid_panel_ui, rigid_view};
use crate::scenes::skinning::{
    SkinningResources, SkinningSettings, skinning_panel_ui, skinning_view,
};
use crate::scenes::tracking::{ArState, TrackingSettings, tracking_panel_ui, tracking_view};
use crate::scenes::vectors::{VectorsSettings, vectors_panel_ui, vectors_view};
use crate::view3d::Render3d;

/// The simulation time step per frame: fixed, so runs are reproducible.
pub const FRAME_DT: f32 = 1.0 / 60.0;

/// Grey-level standard deviation of the central region (the scene's view, without the side
/// panels): near 0 when the view is blank.
pub fn view_spread(img: &image::RgbaImage) -> f64 {
    let (w, h) = img.dimensions();
    let (x0, x1, y0, y1) = (w / 5, w * 3 / 4, h / 8, h * 7 / 8);
    let mut lum = Vec::new();
    for y in y0..y1 {
        for x in x0..x1 {
            let p = img.get_pixel(x, y).0;
            lum.push(p[0] as f64 + p[1] as f64 + p[2] as f64);
        }
    }
    let n = lum.len().max(1) as f64;
    let mean = lum.iter().sum::<f64>() / n;
    (lum.iter().map(|l| (l - mean) * (l - mean)).sum::<f64>() / n).sqrt()
}

/// The receiving end of a model load running on a worker thread.
type LoadJob = mpsc::Receiver<Result<Vec<LoadedMesh>, String>>;

/// How the app runs.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum RunMode {
    /// Until the window is closed.
    Interactive,
    /// `frames` frames, then exit.
    Frames {
        /// Frames to draw.
        frames: u64,
    },
    /// `frames` frames, then a screenshot to `out`, then exit.
    Screenshot {
        /// Frames before the shot.
        frames: u64,
        /// PNG path.
        out: String,
    },
    /// `frames` frames as fast as possible, then frame-time statistics on stdout, then exit.
    Bench {
        /// Frames to time.
        frames: u64,
    },
}

/// Lazily created resources of one scene: not yet tried, ready, or failed with a message.
enum Lazy<T> {
    Untried,
    Ready(T),
    Failed(String),
}

impl<T> Lazy<T> {
    fn get_or_init(&mut self, f: impl FnOnce() -> Result<T, String>) -> Result<&mut T, String> {
        if matches!(self, Lazy::Untried) {
            *self = match f() {
                Ok(v) => Lazy::Ready(v),
                Err(e) => Lazy::Failed(e),
            };
        }
        match self {
            Lazy::Ready(v) => Ok(v),
            Lazy::Failed(e) => Err(e.clone()),
            Lazy::Untried => Err("not initialised".into()),
        }
    }

    fn get(&self) -> Option<&T> {
        match self {
            Lazy::Ready(v) => Some(v),
            _ => None,
        }
    }

    fn get_mut(&mut self) -> Option<&mut T> {
        match self {
            Lazy::Ready(v) => Some(v),
            _ => None,
        }
    }
}

/// The app's state: the chosen scene and every scene's settings and resources.
pub struct CgarApp {
    /// The scene shown.
    pub scene: SceneId,
    mode: RunMode,
    status: Arc<AtomicI32>,
    frame: u64,
    frame_times: Vec<f64>,
    last_frame: Option<Instant>,
    screenshot_requested: bool,
    ui_times: Vec<f64>,
    screenshot: Option<mpsc::Receiver<Arc<egui::ColorImage>>>,
    r3d: Lazy<Render3d>,
    /// Scene settings (plain data).
    pub vectors: VectorsSettings,
    /// Coordinate systems.
    pub coordinates: CoordinatesSettings,
    /// Camera pipeline.
    pub camera: CameraSettings,
    camera_res: Lazy<CameraResources>,
    /// Tracking.
    pub tracking: TrackingSettings,
    ar: ArState,
    /// Curves.
    pub curves: CurvesSettings,
    /// Lighting.
    pub lighting: LightingSettings,
    lighting_res: Lazy<LightingResources>,
    /// Skinning.
    pub skinning: SkinningSettings,
    skinning_res: SkinningResources,
    /// IK.
    pub ik: IkSettings,
    ik_last: Option<Result<IkOutcome, String>>,
    /// Particles.
    pub particles: ParticlesSettings,
    particles_state: Lazy<ParticlesState>,
    /// Cloth.
    pub cloth: ClothSettings,
    cloth_state: Lazy<ClothState>,
    /// Rigid bodies.
    pub rigid: RigidSettings,
    /// Deformables.
    pub deformables: DeformablesSettings,
    deformables_state: Lazy<DeformablesState>,
    open_path: String,
    open_window: bool,
    loading: Option<(String, LoadJob)>,
    /// The last message of the model loader.
    pub load_message: Option<String>,
}

impl CgarApp {
    /// The app on `scene`, run as `mode`; `status` receives a non-zero exit code on failure.
    pub fn new(scene: SceneId, mode: RunMode, status: Arc<AtomicI32>) -> Self {
        Self {
            scene,
            mode,
            status,
            frame: 0,
            frame_times: Vec::new(),
            last_frame: None,
            screenshot_requested: false,
            ui_times: Vec::new(),
            screenshot: None,
            r3d: Lazy::Untried,
            vectors: VectorsSettings::default(),
            coordinates: CoordinatesSettings::default(),
            camera: CameraSettings::default(),
            camera_res: Lazy::Untried,
            tracking: TrackingSettings::default(),
            ar: ArState::default(),
            curves: CurvesSettings::default(),
            lighting: LightingSettings::default(),
            lighting_res: Lazy::Untried,
            skinning: SkinningSettings::default(),
            skinning_res: SkinningResources::new(),
            ik: IkSettings::default(),
            ik_last: None,
            particles: ParticlesSettings::default(),
            particles_state: Lazy::Untried,
            cloth: ClothSettings::default(),
            cloth_state: Lazy::Untried,
            rigid: RigidSettings::default(),
            deformables: DeformablesSettings::default(),
            deformables_state: Lazy::Untried,
            open_path: String::new(),
            open_window: false,
            loading: None,
            load_message: None,
        }
    }

    /// Starts loading a model on a worker thread; the UI keeps running.
    pub fn open_model(&mut self, path: PathBuf) {
        let (tx, rx) = mpsc::channel();
        let name = path.display().to_string();
        std::thread::spawn(move || {
            let r = load_model(&path).map_err(|e| e.to_string());
            let _ = tx.send(r);
        });
        self.loading = Some((name, rx));
    }

    /// Whether a model is being loaded.
    #[cfg(test)]
    pub fn is_loading(&self) -> bool {
        self.loading.is_some()
    }

    fn poll_loading(&mut self) {
        let Some((name, rx)) = &self.loading else {
            return;
        };
        let result = match rx.try_recv() {
            Ok(r) => r,
            Err(mpsc::TryRecvError::Empty) => return,
            Err(mpsc::TryRecvError::Disconnected) => Err("the loader thread stopped".into()),
        };
        let name = name.clone();
        self.loading = None;
        let uploaded = result.and_then(|meshes| {
            let r3d = self.r3d.get_or_init(Render3d::new)?;
            let res = self
                .lighting_res
                .get_or_init(|| LightingResources::new(r3d))?;
            let model = LoadedModel::upload(r3d, name.clone(), &meshes)?;
            res.model = Some(model);
            Ok(())
        });
        // a bad file shows an error and changes nothing
        self.load_message = Some(match uploaded {
            Ok(()) => {
                self.scene = SceneId::Lighting;
                format!("opened {name}")
            }
            Err(e) => format!("could not open {name}: {e}"),
        });
    }

    fn menu(&mut self, ui: &mut egui::Ui) {
        egui::MenuBar::new().ui(ui, |ui| {
            ui.menu_button("File", |ui| {
                if ui.button("Open model…").clicked() {
                    self.open_window = true;
                    ui.close();
                }
                if ui.button("Close model").clicked() {
                    if let Some(r) = self.lighting_res.get_mut() {
                        r.model = None;
                    }
                    ui.close();
                }
                if ui.button("Quit").clicked() {
                    ui.ctx().send_viewport_cmd(egui::ViewportCommand::Close);
                }
            });
            if let Some((name, _)) = &self.loading {
                ui.spinner();
                ui.label(format!("loading {name}…"));
            } else if let Some(m) = &self.load_message {
                ui.label(m);
            }
        });
    }

    fn open_dialog(&mut self, ctx: &egui::Context) {
        if !self.open_window {
            return;
        }
        let mut open = true;
        let mut chosen = None;
        egui::Window::new("Open model")
            .open(&mut open)
            .show(ctx, |ui| {
                ui.label("Path of an .obj, .gltf or .glb file (or drop one on the window):");
                ui.text_edit_singleline(&mut self.open_path);
                if ui.button("Open").clicked() {
                    chosen = Some(PathBuf::from(self.open_path.trim()));
                }
            });
        if let Some(p) = chosen {
            self.open_model(p);
            open = false;
        }
        self.open_window = open;
    }

    fn scripted(&mut self, ctx: &egui::Context) {
        self.frame += 1;
        let now = Instant::now();
        if let Some(last) = self.last_frame {
            self.frame_times
                .push(now.duration_since(last).as_secs_f64() * 1e3);
        }
        self.last_frame = Some(now);
        match self.mode.clone() {
            RunMode::Interactive => {}
            RunMode::Frames { frames } => {
                ctx.request_repaint();
                if self.frame >= frames {
                    ctx.send_viewport_cmd(egui::ViewportCommand::Close);
                }
            }
            RunMode::Screenshot { frames, out } => {
                ctx.request_repaint();
                if self.frame >= frames && !self.screenshot_requested {
                    self.screenshot_requested = true;
                    let (tx, rx) = mpsc::channel();
                    self.screenshot = Some(rx);
                    let c = ctx.clone();
                    ctx.request_screenshot(move |img| {
                        let _ = tx.send(img);
                        c.request_repaint();
                    });
                }
                let shot = self.screenshot.as_ref().and_then(|rx| rx.try_recv().ok());
                if let Some(img) = shot {
                    let [w, h] = img.size;
                    let bytes: Vec<u8> = img.pixels.iter().flat_map(|c| c.to_array()).collect();
                    let saved = image::RgbaImage::from_raw(w as u32, h as u32, bytes)
                        .ok_or_else(|| "bad screenshot buffer".to_string())
                        .and_then(|i| {
                            i.save(&out).map_err(|e| e.to_string())?;
                            // a scene that drew nothing (or only its panels) is a failure
                            let s = view_spread(&i);
                            if s < 8.0 {
                                return Err(format!("{out} is blank (grey-level spread {s:.1})"));
                            }
                            Ok(())
                        });
                    match saved {
                        Ok(()) => println!("wrote {out} ({w}×{h})"),
                        Err(e) => {
                            eprintln!("screenshot failed: {e}");
                            self.status.store(1, Ordering::SeqCst);
                        }
                    }
                    ctx.send_viewport_cmd(egui::ViewportCommand::Close);
                }
                if self.frame > frames + 120 {
                    eprintln!("no screenshot arrived after {} frames", self.frame);
                    self.status.store(1, Ordering::SeqCst);
                    ctx.send_viewport_cmd(egui::ViewportCommand::Close);
                }
            }
            RunMode::Bench { frames } => {
                ctx.request_repaint();
                // the first 10 frames warm up (lazy GPU resources, shader compilation)
                if self.frame >= frames + 10 && !self.screenshot_requested {
                    self.screenshot_requested = true;
                    let mut t: Vec<f64> = self.frame_times.iter().skip(10).copied().collect();
                    t.sort_by(f64::total_cmp);
                    let n = t.len().max(1);
                    let mean = t.iter().sum::<f64>() / n as f64;
                    let q = |p: f64| {
                        t.get(((n - 1) as f64 * p).round() as usize)
                            .copied()
                            .unwrap_or(0.0)
                    };
                    let size = ctx.content_rect().size() * ctx.pixels_per_point();
                    let mut u: Vec<f64> = self.ui_times.iter().skip(10).copied().collect();
                    u.sort_by(f64::total_cmp);
                    let ui_median = u.get(u.len() / 2).copied().unwrap_or(0.0);
                    println!(
                        "{{\"scene\":\"{}\",\"frames\":{},\"width\":{},\"height\":{},\"mean_ms\":{:.2},\"median_ms\":{:.2},\"p95_ms\":{:.2},\"fps_median\":{:.1},\"ui_median_ms\":{:.2}}}",
                        self.scene.name(),
                        t.len(),
                        size.x.round(),
                        size.y.round(),
                        mean,
                        q(0.5),
                        q(0.95),
                        1000.0 / q(0.5).max(1e-9),
                        ui_median
                    );
                    ctx.send_viewport_cmd(egui::ViewportCommand::Close);
                }
            }
        }
    }

    /// One frame of the whole UI.
    pub fn frame_ui(&mut self, ui: &mut egui::Ui) {
        let ctx = ui.ctx().clone();
        self.scripted(&ctx);
        self.poll_loading();
        let dropped: Vec<PathBuf> = ctx.input(|i| {
            i.raw
                .dropped_files
                .iter()
                .map(|f| f.path().to_path_buf())
                .collect()
        });
        if let Some(p) = dropped.into_iter().next() {
            self.open_model(p);
        }
        if self.loading.is_some() {
            ctx.request_repaint();
        }
        egui::Panel::top("menu").show(ui, |ui| self.menu(ui));
        self.open_dialog(&ctx);
        egui::Panel::left("scenes")
            .default_size(190.0)
            .show(ui, |ui| {
                ui.heading("cgar");
                ui.label("Computer graphics for AR");
                ui.separator();
                for s in SceneId::ALL {
                    ui.selectable_value(&mut self.scene, s, s.title());
                }
            });
        // 3D scenes need the renderer; animated ones repaint continuously
        let needs_gpu = matches!(
            self.scene,
            SceneId::Camera
                | SceneId::Lighting
                | SceneId::Skinning
                | SceneId::Particles
                | SceneId::Cloth
                | SceneId::Tracking
        );
        if needs_gpu {
            let _ = self.r3d.get_or_init(Render3d::new);
        }
        if matches!(
            self.scene,
            SceneId::Skinning
                | SceneId::Particles
                | SceneId::Cloth
                | SceneId::Rigid
                | SceneId::Deformables
        ) {
            ctx.request_repaint();
        }
        let r3d = self.r3d.get();
        if let Some(r3d) = r3d {
            match self.scene {
                SceneId::Camera => {
                    let _ = self.camera_res.get_or_init(|| CameraResources::new(r3d));
                }
                SceneId::Lighting => {
                    let _ = self
                        .lighting_res
                        .get_or_init(|| LightingResources::new(r3d));
                }
                _ => {}
            }
        }
        match self.scene {
            SceneId::Particles => {
                let s = &self.particles;
                let _ = self.particles_state.get_or_init(|| ParticlesState::new(s));
            }
            SceneId::Cloth => {
                let s = &self.cloth;
                let _ = self.cloth_state.get_or_init(|| ClothState::new(s));
            }
            SceneId::Deformables => {
                let s = &self.deformables;
                let _ = self
                    .deformables_state
                    .get_or_init(|| DeformablesState::new(s));
            }
            _ => {}
        }
        let mut reset_cloth = false;
        let mut reset_particles = false;
        let mut reset_blob = false;
        egui::Panel::right("parameters")
            .default_size(330.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| match self.scene {
                    SceneId::Vectors => vectors_panel_ui(ui, &mut self.vectors),
                    SceneId::Coordinates => coordinates_panel_ui(ui, &mut self.coordinates),
                    SceneId::Camera => camera_panel_ui(ui, &mut self.camera, self.camera_res.get()),
                    SceneId::Tracking => tracking_panel_ui(ui, &mut self.tracking),
                    SceneId::Curves => curves_panel_ui(ui, &mut self.curves),
                    SceneId::Lighting => {
                        lighting_panel_ui(ui, &mut self.lighting, self.lighting_res.get())
                    }
                    SceneId::Skinning => {
                        skinning_panel_ui(ui, &mut self.skinning, Some(&self.skinning_res))
                    }
                    SceneId::Ik => ik_panel_ui(ui, &mut self.ik, self.ik_last.as_ref()),
                    SceneId::Particles => {
                        particles_panel_ui(ui, &mut self.particles, self.particles_state.get());
                        reset_particles = ui.button("Reset particles").clicked();
                    }
                    SceneId::Cloth => {
                        cloth_panel_ui(ui, &mut self.cloth, self.cloth_state.get_mut());
                        reset_cloth = ui.button("Reset cloth").clicked();
                    }
                    SceneId::Rigid => rigid_panel_ui(ui, &mut self.rigid),
                    SceneId::Deformables => {
                        deformables_panel_ui(
                            ui,
                            &mut self.deformables,
                            self.deformables_state.get_mut(),
                        );
                        reset_blob = ui.button("Reset blob").clicked();
                    }
                });
            });
        if reset_cloth {
            self.cloth_state = Lazy::Untried;
        }
        if reset_particles {
            self.particles_state = Lazy::Untried;
        }
        if reset_blob {
            self.deformables_state = Lazy::Untried;
        }
        let r3d = self.r3d.get();
        let gpu_error = match &self.r3d {
            Lazy::Failed(e) => Some(e.clone()),
            _ => None,
        };
        egui::CentralPanel::default_margins().show(ui, |ui| {
            if needs_gpu && r3d.is_none() && self.scene != SceneId::Tracking {
                ui.colored_label(
                    egui::Color32::LIGHT_RED,
                    format!("no renderer: {}", gpu_error.clone().unwrap_or_default()),
                );
                return;
            }
            match self.scene {
                SceneId::Vectors => vectors_view(ui, &mut self.vectors),
                SceneId::Coordinates => coordinates_view(ui, &mut self.coordinates),
                SceneId::Camera => match (r3d, self.camera_res.get_mut()) {
                    (Some(r), Some(res)) => camera_view(ui, &mut self.camera, r, res),
                    _ => {
                        ui.label("camera scene unavailable");
                    }
                },
                SceneId::Tracking => tracking_view(ui, &mut self.tracking, r3d, &mut self.ar),
                SceneId::Curves => curves_view(ui, &mut self.curves),
                SceneId::Lighting => match (r3d, self.lighting_res.get_mut()) {
                    (Some(r), Some(res)) => lighting_view(ui, &mut self.lighting, r, res),
                    _ => {
                        ui.label("lighting scene unavailable");
                    }
                },
                SceneId::Skinning => {
                    if let Some(r) = r3d {
                        skinning_view(ui, &mut self.skinning, r, &mut self.skinning_res, FRAME_DT)
                    }
                }
                SceneId::Ik => self.ik_last = Some(ik_view(ui, &mut self.ik)),
                SceneId::Particles => match (r3d, self.particles_state.get_mut()) {
                    (Some(r), Some(st)) => particles_view(ui, &mut self.particles, r, st, FRAME_DT),
                    _ => {
                        ui.label("particles unavailable");
                    }
                },
                SceneId::Cloth => match (r3d, &mut self.cloth_state) {
                    (Some(r), Lazy::Ready(st)) => cloth_view(ui, &mut self.cloth, r, st),
                    (_, Lazy::Failed(e)) => {
                        ui.colored_label(egui::Color32::LIGHT_RED, e.as_str());
                    }
                    _ => {}
                },
                SceneId::Rigid => rigid_view(ui, &mut self.rigid, FRAME_DT as f64),
                SceneId::Deformables => match self.deformables_state.get_mut() {
                    Some(st) => deformables_view(ui, &mut self.deformables, st, FRAME_DT),
                    None => {
                        ui.label("deformables unavailable");
                    }
                },
            }
        });
    }
}

impl eframe::App for CgarApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        let t = Instant::now();
        self.frame_ui(ui);
        self.ui_times.push(t.elapsed().as_secs_f64() * 1e3);
    }
}

#[cfg(test)]
mod tests {
    //! The whole app under egui_kittest with its wgpu renderer (lavapipe in CI).
    use super::*;
    use cgar_render::golden::{Tolerance, check};
    use cgar_render::gpu::gpu_or_skip;
    use egui_kittest::Harness;
    use egui_kittest::kittest::{By, Queryable};

    fn harness(scene: SceneId) -> Harness<'static, CgarApp> {
        Harness::builder()
            .with_size(egui::vec2(1280.0, 720.0))
            .with_pixels_per_point(1.0)
            .wgpu()
            .build_eframe(move |_cc| {
                CgarApp::new(scene, RunMode::Interactive, Arc::new(AtomicI32::new(0)))
            })
    }

    #[test]
    fn every_scene_builds_renders_and_its_main_control_changes_its_state() {
        if gpu_or_skip("every_scene_builds_renders_and_its_main_control_changes_its_state")
            .is_none()
        {
            return;
        }
        // (scene, label of its main control, value to set, check on the app state)
        type Check = fn(&CgarApp) -> bool;
        let cases: [(SceneId, &str, Option<f64>, Check); 12] = [
            (SceneId::Vectors, "projection of v onto w", None, |a| {
                !a.vectors.show_projection
            }),
            (SceneId::Coordinates, "K2 angle °", Some(45.0), |a| {
                (a.coordinates.k2.angle.to_degrees() - 45.0).abs() < 1e-6
            }),
            (SceneId::Camera, "fovy °", Some(60.0), |a| {
                a.camera.fovy_deg == 60.0
            }),
            (SceneId::Tracking, "x₁ observed px", Some(140.0), |a| {
                a.tracking.observed[0] == 140.0
            }),
            (SceneId::Curves, "samples", Some(42.0), |a| {
                a.curves.samples == 42
            }),
            (SceneId::Lighting, "shininess n", Some(100.0), |a| {
                a.lighting.shininess == 100.0
            }),
            (SceneId::Skinning, "joint 2 °", Some(90.0), |a| {
                a.skinning.angle1_deg == 90.0
            }),
            (SceneId::Ik, "links", Some(7.0), |a| a.ik.links == 7),
            (SceneId::Particles, "lifetime s", Some(1.5), |a| {
                a.particles.lifetime == 1.5
            }),
            (SceneId::Cloth, "k structural N/m", Some(2500.0), |a| {
                a.cloth.k_structural == 2500.0
            }),
            (SceneId::Rigid, "restitution", Some(0.5), |a| {
                a.rigid.restitution == 0.5
            }),
            (SceneId::Deformables, "stiffness α", Some(0.7), |a| {
                (a.deformables.stiffness - 0.7).abs() < 1e-6
            }),
        ];
        for (scene, label, value, changed) in cases {
            let mut h = harness(scene);
            h.run_steps(3);
            let img = h
                .render()
                .unwrap_or_else(|e| panic!("{}: render failed: {e}", scene.name()));
            assert!(view_spread(&img) > 8.0, "{} renders blank", scene.name());
            assert!(
                !changed(h.state()),
                "{}: the check holds before the change",
                scene.name()
            );
            // a slider and its value box share the label: the slider comes first
            let node = h
                .query_all(By::new().label(label))
                .next()
                .unwrap_or_else(|| panic!("{}: no control {label:?}", scene.name()));
            match value {
                Some(v) => node.set_value_accesskit(v),
                None => node.click(),
            }
            h.run_steps(2);
            assert!(
                changed(h.state()),
                "{}: setting {label:?} did not reach the state",
                scene.name()
            );
        }
    }

    /// Snapshots of four scenes against `assets/golden/app-*.png` with the renderer's golden
    /// tolerance (mean ≤ 1.0, p99 ≤ 12 grey levels): egui text and lines rasterise the same
    /// on lavapipe from run to run; the tolerance absorbs driver-version antialiasing changes.
    #[test]
    fn scene_snapshots_match_their_golden_images() {
        if gpu_or_skip("scene_snapshots_match_their_golden_images").is_none() {
            return;
        }
        for scene in [
            SceneId::Vectors,
            SceneId::Coordinates,
            SceneId::Curves,
            SceneId::Camera,
        ] {
            let mut h = harness(scene);
            h.run_steps(4);
            let img = h.render().unwrap_or_else(|e| panic!("{e}"));
            check(
                &format!("app-{}", scene.name()),
                &img,
                Tolerance { mean: 1.0, p99: 12 },
            )
            .unwrap_or_else(|e| panic!("{e}"));
        }
    }

    #[test]
    fn a_bad_model_file_shows_an_error_and_changes_nothing() {
        if gpu_or_skip("a_bad_model_file_shows_an_error_and_changes_nothing").is_none() {
            return;
        }
        let dir = std::env::temp_dir().join("cgar-app-test");
        std::fs::create_dir_all(&dir).unwrap();
        let bad = dir.join("broken.obj");
        std::fs::write(&bad, "v 0 0 0\nf 1 2 3\n").unwrap();
        let mut h = harness(SceneId::Vectors);
        h.run_steps(2);
        h.state_mut().open_model(bad);
        for _ in 0..200 {
            h.run_steps(1);
            if !h.state().is_loading() {
                break;
            }
            std::thread::sleep(std::time::Duration::from_millis(10));
        }
        let msg = h.state().load_message.clone().unwrap_or_default();
        assert!(msg.contains("could not open"), "{msg}");
        assert_eq!(h.state().scene, SceneId::Vectors);
        // a good one (generated here) opens and switches to the lighting scene
        let good = dir.join("cube.obj");
        std::fs::write(&good, cgar_render::mesh::Mesh::cube(0.5).to_obj("cube")).unwrap();
        h.state_mut().open_model(good);
        for _ in 0..200 {
            h.run_steps(1);
            if !h.state().is_loading() {
                break;
            }
            std::thread::sleep(std::time::Duration::from_millis(10));
        }
        assert_eq!(
            h.state().scene,
            SceneId::Lighting,
            "{:?}",
            h.state().load_message
        );
    }
}
