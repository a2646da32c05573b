//! Scene 3: the camera pipeline (Skript 3.2) — a camera with sliders (eye, reference, up,
//! field of view, near/far, resolution), its view, an observer view with the frustum drawn,
//! and a picked vertex followed through every stage in the lecture's and the GPU convention.

use cgar_math::camera::intrinsics::Intrinsics;
use cgar_math::camera::lecture::{LectureCamera, LecturePipeline};
use cgar_math::camera::{GpuCamera, GpuPipeline};
use cgar_render::mesh::Mesh;
use cgar_render::overlay::{axes_lines, frustum_lines};
use cgar_render::picking::PickScene;
use cgar_render::renderer::{DrawItem, GpuMesh, Material, Overlay};
use glam::{Mat4, Vec3, Vec4};

use super::{Lazy, fmt3, vec3_row};
use crate::gfx::Gfx;
use crate::view3d::{BACKGROUND, Content, Frame3d, OrbitCamera, View3d, Viewport3d, default_light};

/// Settings of the camera-pipeline scene.
#[derive(Debug, Clone, PartialEq)]
pub struct CameraSettings {
    /// Eye position.
    pub eye: Vec3,
    /// Reference point looked at.
    pub target: Vec3,
    /// Up vector.
    pub up: Vec3,
    /// Vertical field of view, degrees.
    pub fovy_deg: f32,
    /// Near plane distance.
    pub near: f32,
    /// Far plane distance.
    pub far: f32,
    /// Image width, pixels.
    pub width: u32,
    /// Image height, pixels.
    pub height: u32,
}

impl Default for CameraSettings {
    fn default() -> Self {
        Self {
            eye: Vec3::new(2.5, 1.5, 3.0),
            target: Vec3::new(0.0, 0.3, 0.0),
            up: Vec3::Y,
            fovy_deg: 45.0,
            near: 0.5,
            far: 8.0,
            width: 320,
            height: 240,
        }
    }
}

/// The scene's objects: (mesh, world_from_object, colour).
fn objects() -> Vec<(Mesh, Mat4, Vec4)> {
    let mut v = vec![(
        Mesh::cube(0.5),
        Mat4::from_translation(Vec3::new(-0.6, 0.5, 0.0)),
        Vec4::new(0.9, 0.5, 0.2, 1.0),
    )];
    if let Ok(s) = Mesh::uv_sphere(0.45, 16, 24) {
        v.push((
            s,
            Mat4::from_translation(Vec3::new(0.8, 0.45, -0.3)),
            Vec4::new(0.3, 0.6, 0.9, 1.0),
        ));
    }
    if let Ok(p) = Mesh::plane(4.0, 1, 1.0) {
        v.push((p, Mat4::IDENTITY, Vec4::new(0.5, 0.5, 0.5, 1.0)));
    }
    v
}

/// GPU meshes and the picking BVH of the scene.
pub struct CameraResources {
    meshes: Vec<(GpuMesh, Mat4, Vec4)>,
    cpu: Vec<(Mesh, Mat4)>,
    pick: PickScene,
}

impl CameraResources {
    /// Uploads the objects.
    pub fn new(gfx: &Gfx) -> Result<Self, String> {
        let objs = objects();
        let cpu: Vec<(Mesh, Mat4)> = objs.iter().map(|(m, t, _)| (m.clone(), *t)).collect();
        let refs: Vec<(&Mesh, Mat4)> = cpu.iter().map(|(m, t)| (m, *t)).collect();
        let pick = PickScene::build(&refs).map_err(|e| e.to_string())?;
        let meshes = objs
            .iter()
            .map(|(m, t, c)| GpuMesh::upload(&gfx.gpu, m).map(|g| (g, *t, *c)))
            .collect::<Result<_, _>>()
            .map_err(|e| e.to_string())?;
        Ok(Self { meshes, cpu, pick })
    }
}

impl CameraSettings {
    /// The GPU camera of the sliders.
    pub fn gpu_camera(&self) -> GpuCamera {
        GpuCamera {
            eye: self.eye,
            target: self.target,
            up: self.up,
            fovy: self.fovy_deg.to_radians(),
            near: self.near,
            far: self.far,
        }
    }

    /// The GPU pipeline, or why the camera is degenerate (eye = target, up ∥ view, …).
    pub fn pipeline(&self) -> Result<GpuPipeline, String> {
        GpuPipeline::new(&self.gpu_camera(), self.width, self.height).map_err(|e| e.to_string())
    }

    /// The lecture's pipeline for the same camera (z₀ = near, focal length from the fov).
    pub fn lecture(&self) -> Result<LecturePipeline, String> {
        let cam = LectureCamera::look_at(
            self.eye.as_dvec3(),
            self.target.as_dvec3(),
            self.up.as_dvec3(),
        )
        .map_err(|e| e.to_string())?;
        let focal = 0.5 * self.height as f64 / (0.5 * self.fovy_deg.to_radians() as f64).tan();
        LecturePipeline::new(
            cam,
            self.near as f64,
            Intrinsics {
                width: self.width,
                height: self.height,
                focal,
            },
        )
        .map_err(|e| e.to_string())
    }
}

/// Scene 3: the camera pipeline (Skript 3.2).
pub struct CameraScene {
    /// The settings.
    pub settings: CameraSettings,
    /// The picked vertex: object index and position in object coordinates.
    pub picked: Option<(usize, Vec3)>,
    resources: Lazy<CameraResources>,
    camera_view: View3d,
    observer: Viewport3d,
}

impl Default for CameraScene {
    fn default() -> Self {
        Self {
            settings: CameraSettings::default(),
            picked: None,
            resources: Lazy::Untried,
            camera_view: View3d::default(),
            observer: Viewport3d::new(OrbitCamera::new(Vec3::new(0.5, 0.5, 0.5), 11.0, 1.9, 0.45)),
        }
    }
}

impl super::Scene for CameraScene {
    fn name(&self) -> &'static str {
        "camera"
    }

    fn title(&self) -> &'static str {
        "3 Camera pipeline"
    }

    fn needs_gpu(&self) -> bool {
        true
    }

    fn update(&mut self, gfx: Option<&Gfx>, _dt: f32) {
        if let Some(gfx) = gfx {
            let _ = self.resources.get_or_init(|| CameraResources::new(gfx));
        }
    }

    /// The parameters and the stage table of the picked vertex.
    fn panel(&mut self, ui: &mut egui::Ui) {
        let s = &mut self.settings;
        ui.heading("Camera pipeline (Skript 3.2)");
        vec3_row(ui, "eye", &mut s.eye, 0.05);
        vec3_row(ui, "ref", &mut s.target, 0.05);
        vec3_row(ui, "up", &mut s.up, 0.05);
        ui.add(egui::Slider::new(&mut s.fovy_deg, 5.0..=150.0).text("fovy °"));
        ui.add(egui::Slider::new(&mut s.near, 0.05..=5.0).text("near"));
        ui.add(egui::Slider::new(&mut s.far, 1.0..=30.0).text("far"));
        ui.add(egui::Slider::new(&mut s.width, 16..=1280).text("width px"));
        ui.add(egui::Slider::new(&mut s.height, 16..=960).text("height px"));
        if ui.button("Reset camera").clicked() {
            *s = CameraSettings::default();
        }
        if let Some(e) = self.resources.error() {
            super::error_label(ui, e);
        }
        ui.separator();
        ui.label("Click a surface in the camera view to pick its nearest vertex.");
        let Some((obj, p)) = self.picked else {
            return;
        };
        let s = &self.settings;
        let world_from_object = self
            .resources
            .get()
            .and_then(|r| r.cpu.get(obj))
            .map_or(Mat4::IDENTITY, |c| c.1);
        ui.label(egui::RichText::new("GPU convention (looks down −z, depth 0..1)").strong());
        match s.pipeline() {
            Ok(pipe) => {
                let w = world_from_object.transform_point3(p);
                let c = pipe.camera_from_world.transform_point3(w);
                ui.monospace(format!("object {}", fmt3(p)));
                ui.monospace(format!("world  {}", fmt3(w)));
                ui.monospace(format!("camera {}", fmt3(c)));
                match pipe.project(w) {
                    Ok(pr) => {
                        ui.monospace(format!(
                            "clip   ({:.3}, {:.3}, {:.3}, {:.3})",
                            pr.clip.x, pr.clip.y, pr.clip.z, pr.clip.w
                        ));
                        ui.monospace(format!("ndc    {}", fmt3(pr.ndc)));
                        ui.monospace(format!(
                            "pixel  ({:.2}, {:.2}) top-left",
                            pr.pixel.x, pr.pixel.y
                        ));
                    }
                    Err(e) => super::error_label(ui, e),
                }
            }
            Err(e) => super::error_label(ui, e),
        }
        ui.label(egui::RichText::new("Lecture convention (Skript 3.2.2, looks along +z)").strong());
        match s.lecture() {
            Ok(lp) => match lp.trace(world_from_object.as_dmat4(), p.as_dvec3()) {
                Ok(t) => {
                    ui.monospace(format!("world  {}", fmt3(t.world)));
                    ui.monospace(format!("camera {}", fmt3(t.camera)));
                    ui.monospace(format!("image  {}", fmt3(t.image)));
                    ui.monospace(format!(
                        "pixel  ({:.2}, {:.2}) lower-left",
                        t.pixel.x, t.pixel.y
                    ));
                    ui.small("lecture pixel = GPU pixel mirrored: (w − x, h − y)");
                }
                Err(e) => super::error_label(ui, e),
            },
            Err(e) => super::error_label(ui, e),
        }
    }

    /// The camera view (left) and the observer view with the frustum (right).
    fn view(&mut self, ui: &mut egui::Ui, gfx: Option<&Gfx>) {
        let (Some(gfx), Some(res)) = (gfx, self.resources.get()) else {
            return;
        };
        let s = &self.settings;
        let avail = ui.available_size();
        let pipe = s.pipeline();
        let items: Vec<DrawItem<'_>> = res
            .meshes
            .iter()
            .map(|(m, t, c)| DrawItem {
                mesh: m,
                world_from_object: *t,
                material: Material {
                    base_color: *c,
                    ..Default::default()
                },
                texture: None,
            })
            .collect();
        let (camera_view, observer, picked) =
            (&mut self.camera_view, &mut self.observer, &mut self.picked);
        ui.horizontal_top(|ui| {
            let half = egui::vec2((avail.x - 12.0) * 0.5, avail.y);
            // the camera's own image, letter-boxed to its aspect
            let aspect = s.width as f32 / s.height as f32;
            let size = if half.x / half.y > aspect {
                egui::vec2(half.y * aspect, half.y)
            } else {
                egui::vec2(half.x, half.x / aspect)
            };
            ui.vertical(|ui| {
                ui.label(format!("camera view {}×{}", s.width, s.height));
                match &pipe {
                    Ok(_) => {
                        let marker;
                        let overlay_lines: &[cgar_render::overlay::LineVertex] =
                            if let Some((o, p)) = *picked {
                                let w = res
                                    .cpu
                                    .get(o)
                                    .map_or(Mat4::IDENTITY, |c| c.1)
                                    .transform_point3(p);
                                marker = cross_lines(w, 0.05);
                                &marker
                            } else {
                                &[]
                            };
                        let shown = camera_view.show(
                            ui,
                            gfx,
                            size,
                            Frame3d {
                                camera: s.gpu_camera(),
                                light: default_light(),
                                background: BACKGROUND,
                                items: &items,
                                overlay: Overlay {
                                    lines: overlay_lines,
                                    ..Default::default()
                                },
                            },
                        );
                        if shown.response.clicked()
                            && let (Some(px), Some(view_pipe)) =
                                (shown.hover_pixel(), shown.pipeline)
                            && let Ok(Some(hit)) = res.pick.pick(&view_pipe, px)
                        {
                            *picked = nearest_vertex(&res.cpu, hit.mesh, hit.triangle, hit.point);
                        }
                    }
                    Err(e) => super::error_label(ui, format!("no image: {e}")),
                }
            });
            ui.vertical(|ui| {
                ui.label("observer");
                let mut lines = axes_lines(1.0);
                if let Ok(p) = &pipe
                    && let Ok(f) = frustum_lines(p, [1.0, 0.9, 0.2, 1.0])
                {
                    lines.extend(f);
                }
                observer.show(
                    ui,
                    gfx,
                    half - egui::vec2(0.0, 20.0),
                    Content::new(&items).with_overlay(Overlay {
                        lines: &lines,
                        ..Default::default()
                    }),
                    true,
                );
            });
        });
    }
}

fn cross_lines(p: Vec3, r: f32) -> Vec<cgar_render::overlay::LineVertex> {
    let c = [1.0, 0.2, 0.8, 1.0];
    [Vec3::X, Vec3::Y, Vec3::Z]
        .into_iter()
        .flat_map(|a| {
            [
                cgar_render::overlay::LineVertex {
                    position: (p - a * r).to_array(),
                    color: c,
                },
                cgar_render::overlay::LineVertex {
                    position: (p + a * r).to_array(),
                    color: c,
                },
            ]
        })
        .collect()
}

/// The vertex of the hit triangle nearest to the hit point (object coordinates).
fn nearest_vertex(
    cpu: &[(Mesh, Mat4)],
    mesh: usize,
    triangle: usize,
    point: Vec3,
) -> Option<(usize, Vec3)> {
    let (m, t) = cpu.get(mesh)?;
    let tri = m.indices.get(3 * triangle..3 * triangle + 3)?;
    tri.iter()
        .filter_map(|&i| m.positions.get(i as usize).copied())
        .min_by(|a, b| {
            let da = (t.transform_point3(*a) - point).length_squared();
            let db = (t.transform_point3(*b) - point).length_squared();
            da.total_cmp(&db)
        })
        .map(|p| (mesh, p))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pipelines_agree_and_degenerate_cameras_are_reported() {
        let s = CameraSettings::default();
        let gpu = s.pipeline().unwrap();
        let lec = s.lecture().unwrap();
        let p = Vec3::new(0.3, 0.2, -0.1);
        let g = gpu.project(p).unwrap().pixel;
        let l = lec
            .trace(glam::DMat4::IDENTITY, p.as_dvec3())
            .unwrap()
            .pixel;
        // decision 1 of cgar_math::lecture_notes: the lecture pixel is the GPU pixel mirrored in both axes
        assert!(
            (l.x - (s.width as f64 - g.x as f64)).abs() < 1e-2,
            "{l} vs {g}"
        );
        assert!(
            (l.y - (s.height as f64 - g.y as f64)).abs() < 1e-2,
            "{l} vs {g}"
        );
        let mut bad = s.clone();
        bad.target = bad.eye;
        assert!(bad.pipeline().is_err() && bad.lecture().is_err());
        bad = s;
        bad.up = bad.target - bad.eye;
        assert!(bad.pipeline().is_err());
    }
}
