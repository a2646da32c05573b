//! Scene 6: lighting and textures (Skript 5) — per-pixel Blinn-Phong with sliders, the light
//! direction, texture filtering (nearest / bilinear / trilinear with generated mipmaps) on a
//! receding checkerboard, and any OBJ/glTF model opened with File → Open or dropped on the
//! window.

use cgar_render::loaders::{LoadedMesh, bounds};
use cgar_render::mesh::Mesh;
use cgar_render::renderer::{DirectionalLight, DrawItem, GpuMesh, Material, Overlay};
use cgar_render::texture::{Filter, GpuTexture, mip_chain};
use glam::{Mat4, Vec3, Vec4};

use crate::view3d::{BACKGROUND, Frame3d, OrbitCamera, Render3d, View3d};

/// Settings of the lighting scene.
#[derive(Debug, Clone, PartialEq)]
pub struct LightingSettings {
    /// Base colour (linear RGB).
    pub base_color: [f32; 3],
    /// Specular strength.
    pub specular: f32,
    /// Blinn-Phong exponent.
    pub shininess: f32,
    /// Ambient fraction.
    pub ambient: f32,
    /// Light azimuth, degrees.
    pub light_azimuth: f32,
    /// Light elevation, degrees.
    pub light_elevation: f32,
    /// Texture filter of the floor.
    pub filter: Filter,
    /// Texture the floor.
    pub textured: bool,
    /// The orbit camera.
    pub camera: OrbitCamera,
}

impl Default for LightingSettings {
    fn default() -> Self {
        Self {
            base_color: [0.8, 0.35, 0.2],
            specular: 0.5,
            shininess: 32.0,
            ambient: 0.2,
            light_azimuth: 40.0,
            light_elevation: 50.0,
            filter: Filter::Trilinear,
            textured: true,
            camera: OrbitCamera::new(Vec3::new(0.0, 0.6, 0.0), 4.5, 0.6, 0.35),
        }
    }
}

impl LightingSettings {
    /// The directional light of the sliders (direction points from the light into the scene).
    pub fn light(&self) -> DirectionalLight {
        let (a, e) = (
            self.light_azimuth.to_radians(),
            self.light_elevation.to_radians(),
        );
        DirectionalLight {
            direction: -Vec3::new(e.cos() * a.sin(), e.sin(), e.cos() * a.cos()),
            ambient: self.ambient,
            ..Default::default()
        }
    }
}

/// A loaded model on the GPU.
pub struct LoadedModel {
    /// Its file name.
    pub name: String,
    meshes: Vec<(GpuMesh, Mat4, Material, Option<GpuTexture>)>,
    /// Its bounds' centre and radius.
    pub center: Vec3,
    /// Bounding radius.
    pub radius: f32,
    /// Triangle count.
    pub triangles: usize,
}

impl LoadedModel {
    /// Uploads loaded meshes.
    pub fn upload(r3d: &Render3d, name: String, loaded: &[LoadedMesh]) -> Result<Self, String> {
        let b = bounds(loaded).ok_or("the model has no vertices")?;
        let mut meshes = Vec::new();
        let mut triangles = 0;
        for m in loaded {
            if m.mesh.indices.is_empty() {
                continue;
            }
            triangles += m.mesh.triangle_count();
            let tex = match &m.texture {
                Some(t) => Some(GpuTexture::upload(&r3d.gpu, t).map_err(|e| e.to_string())?),
                None => None,
            };
            meshes.push((
                GpuMesh::upload(&r3d.gpu, &m.mesh).map_err(|e| e.to_string())?,
                m.world_from_object,
                m.material,
                tex,
            ));
        }
        if meshes.is_empty() {
            return Err("the model has no triangles".into());
        }
        Ok(Self {
            name,
            meshes,
            center: 0.5 * (b.min + b.max),
            radius: (0.5 * (b.max - b.min).length()).max(1e-6),
            triangles,
        })
    }
}

/// GPU resources of the lighting scene.
pub struct LightingResources {
    sphere: GpuMesh,
    floor: GpuMesh,
    checker: GpuTexture,
    mip_levels: usize,
    view: View3d,
    /// The opened model, drawn instead of the sphere.
    pub model: Option<LoadedModel>,
}

impl LightingResources {
    /// Uploads the sphere, the floor and its checker texture.
    pub fn new(r3d: &Render3d) -> Result<Self, String> {
        let checker = image::RgbaImage::from_fn(256, 256, |x, y| {
            if ((x / 16) + (y / 16)) % 2 == 0 {
                image::Rgba([235, 235, 235, 255])
            } else {
                image::Rgba([40, 40, 50, 255])
            }
        });
        let err = |e: cgar_render::RenderError| e.to_string();
        let sphere = Mesh::uv_sphere(0.6, 48, 96).map_err(err)?;
        let mut sphere = sphere;
        sphere
            .positions
            .iter_mut()
            .for_each(|p| *p += Vec3::new(0.0, 0.6, 0.0));
        Ok(Self {
            sphere: GpuMesh::upload(&r3d.gpu, &sphere).map_err(err)?,
            floor: GpuMesh::upload(&r3d.gpu, &Mesh::plane(40.0, 1, 40.0).map_err(err)?)
                .map_err(err)?,
            mip_levels: mip_chain(&checker).len(),
            checker: GpuTexture::upload(&r3d.gpu, &checker).map_err(err)?,
            view: View3d::default(),
            model: None,
        })
    }
}

/// The parameter panel.
pub fn lighting_panel_ui(
    ui: &mut egui::Ui,
    s: &mut LightingSettings,
    res: Option<&LightingResources>,
) {
    ui.heading("Blinn-Phong");
    ui.horizontal(|ui| {
        ui.label("base colour");
        ui.color_edit_button_rgb(&mut s.base_color);
    });
    ui.add(egui::Slider::new(&mut s.specular, 0.0..=2.0).text("specular k_s"));
    ui.add(
        egui::Slider::new(&mut s.shininess, 1.0..=256.0)
            .logarithmic(true)
            .text("shininess n"),
    );
    ui.add(egui::Slider::new(&mut s.ambient, 0.0..=1.0).text("ambient"));
    ui.add(egui::Slider::new(&mut s.light_azimuth, -180.0..=180.0).text("light azimuth °"));
    ui.add(egui::Slider::new(&mut s.light_elevation, -10.0..=90.0).text("light elevation °"));
    ui.separator();
    ui.heading("Texture");
    ui.checkbox(&mut s.textured, "checkerboard floor");
    egui::ComboBox::from_label("filter")
        .selected_text(format!("{:?}", s.filter))
        .show_ui(ui, |ui| {
            for f in Filter::ALL {
                ui.selectable_value(&mut s.filter, f, format!("{f:?}"));
            }
        });
    if let Some(r) = res {
        ui.label(format!(
            "256² texture, {} mip levels (linear-light box filter)",
            r.mip_levels
        ));
        if let Some(m) = &r.model {
            ui.label(format!("model: {} ({} triangles)", m.name, m.triangles));
        }
    }
    ui.small("File -> Open or drop an OBJ/glTF file on the window to view it here.");
    if ui.button("Reset view").clicked() {
        s.camera.reset();
    }
}

/// The 3D view.
pub fn lighting_view(
    ui: &mut egui::Ui,
    s: &mut LightingSettings,
    r3d: &Render3d,
    res: &mut LightingResources,
) {
    let material = Material {
        base_color: Vec4::new(s.base_color[0], s.base_color[1], s.base_color[2], 1.0),
        specular: s.specular,
        shininess: s.shininess,
    };
    let mut items = vec![DrawItem {
        mesh: &res.floor,
        world_from_object: Mat4::IDENTITY,
        material: Material {
            base_color: Vec4::ONE,
            specular: 0.1,
            ..Default::default()
        },
        texture: s.textured.then_some((&res.checker, s.filter)),
    }];
    match &res.model {
        Some(m) => {
            // scale the model to a 1.2 m radius standing on the floor
            let k = 1.2 / m.radius;
            let place = Mat4::from_translation(Vec3::new(0.0, 1.2, 0.0))
                * Mat4::from_scale(Vec3::splat(k))
                * Mat4::from_translation(-m.center);
            for (g, t, mat, tex) in &m.meshes {
                items.push(DrawItem {
                    mesh: g,
                    world_from_object: place * *t,
                    material: Material {
                        specular: s.specular,
                        shininess: s.shininess,
                        ..*mat
                    },
                    texture: tex.as_ref().map(|t| (t, s.filter)),
                });
            }
        }
        None => items.push(DrawItem {
            mesh: &res.sphere,
            world_from_object: Mat4::IDENTITY,
            material,
            texture: None,
        }),
    }
    let size = ui.available_size();
    let shown = res.view.show(
        ui,
        r3d,
        size,
        Frame3d {
            camera: s.camera.gpu_camera(),
            light: s.light(),
            background: BACKGROUND,
            items: &items,
            overlay: Overlay::default(),
        },
    );
    s.camera.handle(ui, &shown.response);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn light_direction_follows_the_sliders() {
        let mut s = LightingSettings {
            light_elevation: 90.0,
            ..Default::default()
        };
        assert!((s.light().direction - Vec3::NEG_Y).length() < 1e-5);
        s.light_elevation = 0.0;
        s.light_azimuth = 0.0;
        assert!((s.light().direction - Vec3::NEG_Z).length() < 1e-5);
    }
}
