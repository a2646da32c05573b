//! Scene 5: lighting and textures (Skript 5) — per-pixel Blinn-Phong with sliders, the light
//! direction, texture filtering (nearest / bilinear / trilinear with generated mipmaps) on a
//! receding checkerboard, and any OBJ/glTF model opened with File → Open or dropped on the
//! window.

use crate::error::AppError;
use cgar_render::loaders::{LoadedMesh, bounds};
use cgar_render::mesh::Mesh;
use cgar_render::renderer::{DirectionalLight, DrawItem, GpuMesh, Material};
use cgar_render::texture::{Filter, GpuTexture, mip_chain};
use glam::{Mat4, Vec3, Vec4};

use super::Lazy;
use super::SceneInfo;
use crate::gfx::Gfx;
use crate::view3d::{Content, OrbitCamera, Viewport3d};

/// Settings of the lighting scene.
#[derive(Debug, Clone, PartialEq)]
pub struct LightingSettings {
    /// The sphere's material (linear RGB base colour, k_s, shininess n); k_s and n also apply
    /// to an opened model.
    pub material: Material,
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
}

impl Default for LightingSettings {
    fn default() -> Self {
        Self {
            material: Material {
                base_color: Vec4::new(0.8, 0.35, 0.2, 1.0),
                specular: 0.5,
                shininess: 32.0,
            },
            ambient: 0.2,
            light_azimuth: 40.0,
            light_elevation: 50.0,
            filter: Filter::Trilinear,
            textured: true,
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
    pub fn upload(gfx: &Gfx, name: String, loaded: &[LoadedMesh]) -> Result<Self, AppError> {
        let b = bounds(loaded).ok_or(AppError::setting("the model has no vertices"))?;
        let mut meshes = Vec::new();
        let mut triangles = 0;
        for m in loaded {
            if m.mesh.indices.is_empty() {
                continue;
            }
            triangles += m.mesh.triangle_count();
            let tex = match &m.texture {
                Some(t) => Some(GpuTexture::upload(&gfx.gpu, t)?),
                None => None,
            };
            meshes.push((
                GpuMesh::upload(&gfx.gpu, &m.mesh)?,
                m.world_from_object,
                m.material,
                tex,
            ));
        }
        if meshes.is_empty() {
            return Err(AppError::setting("the model has no triangles"));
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
}

impl LightingResources {
    /// Uploads the sphere, the floor and its checker texture.
    pub fn new(gfx: &Gfx) -> Result<Self, AppError> {
        let checker = image::RgbaImage::from_fn(256, 256, |x, y| {
            if ((x / 16) + (y / 16)) % 2 == 0 {
                image::Rgba([235, 235, 235, 255])
            } else {
                image::Rgba([40, 40, 50, 255])
            }
        });
        let err = AppError::from;
        let mut sphere = Mesh::uv_sphere(0.6, 48, 96).map_err(err)?;
        sphere
            .positions
            .iter_mut()
            .for_each(|p| *p += Vec3::new(0.0, 0.6, 0.0));
        Ok(Self {
            sphere: GpuMesh::upload(&gfx.gpu, &sphere).map_err(err)?,
            floor: GpuMesh::upload(&gfx.gpu, &Mesh::plane(40.0, 1, 40.0).map_err(err)?)
                .map_err(err)?,
            mip_levels: mip_chain(&checker).len(),
            checker: GpuTexture::upload(&gfx.gpu, &checker).map_err(err)?,
        })
    }
}

/// Scene 5: lighting and textures (Skript 5).
pub struct LightingScene {
    /// The settings.
    pub settings: LightingSettings,
    resources: Lazy<LightingResources>,
    /// The opened model, drawn instead of the sphere.
    pub model: Option<LoadedModel>,
    viewport: Viewport3d,
}

impl Default for LightingScene {
    fn default() -> Self {
        Self {
            settings: LightingSettings::default(),
            resources: Lazy::Untried,
            model: None,
            viewport: Viewport3d::new(OrbitCamera::new(Vec3::new(0.0, 0.6, 0.0), 4.5, 0.6, 0.35)),
        }
    }
}

impl super::SceneData for LightingScene {
    const INFO: &'static SceneInfo = &SceneInfo::new("lighting", "5 Lighting and textures")
        .section(
            "Skript 5 (a heading in the text; Phong/Blinn-Phong and filtering as the field has them, decision 10)",
        )
        .opens(&[super::Opens::Models])
        .gpu();
    const PRESETS: &'static [(super::Preset, super::PresetFn<Self>)] = &[
        (super::LECTURE, |s| s.set(Filter::Trilinear, 0.35)),
        (
            super::Preset::new("grazing", "grazing view, trilinear"),
            |s| s.set(Filter::Trilinear, 0.06),
        ),
        (
            super::Preset::new("anisotropic", "grazing view, anisotropic"),
            |s| s.set(Filter::Anisotropic, 0.06),
        ),
    ];
    // the main control: the shininess.
    #[cfg(test)]
    const MAIN_CONTROL: super::MainControl<Self> =
        super::MainControl::<Self>::slider("shininess n", 100.0, |s| {
            s.settings.material.shininess == 100.0
        });
    #[cfg(test)]
    fn shows(preset: &str) -> Option<Vec<String>> {
        Some(match preset {
            "anisotropic" => vec![],
            "lecture" => vec![],
            "grazing" => vec![],
            _ => return None,
        })
    }
}

impl LightingScene {
    /// The default settings with texture filter `filter`, seen from `elevation` (radians).
    fn set(&mut self, filter: Filter, elevation: f32) {
        self.settings = LightingSettings {
            filter,
            ..LightingSettings::default()
        };
        self.viewport = Viewport3d::new(OrbitCamera::new(
            Vec3::new(0.0, 0.6, 0.0),
            4.5,
            0.6,
            elevation,
        ));
    }
}

impl super::Scene for LightingScene {
    fn update(&mut self, gfx: Option<&Gfx>, _dt: f32) {
        if let Some(gfx) = gfx {
            let _ = self.resources.get_or_init(|| LightingResources::new(gfx));
        }
    }

    fn panel(&mut self, ui: &mut egui::Ui) {
        let s = &mut self.settings;
        ui.heading("Blinn-Phong (Skript 5)");
        ui.horizontal(|ui| {
            ui.label("base colour");
            let c = &mut s.material.base_color;
            let mut rgb = [c.x, c.y, c.z];
            if ui.color_edit_button_rgb(&mut rgb).changed() {
                *c = Vec4::new(rgb[0], rgb[1], rgb[2], c.w);
            }
        });
        ui.add(egui::Slider::new(&mut s.material.specular, 0.0..=2.0).text("specular k_s"));
        ui.add(
            egui::Slider::new(&mut s.material.shininess, 1.0..=256.0)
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
            .selected_text(s.filter.name())
            .show_ui(ui, |ui| {
                for f in Filter::ALL {
                    ui.selectable_value(&mut s.filter, f, f.name());
                }
            });
        ui.small(
            "At grazing angles a pixel covers a long thin patch of the texture: trilinear \
             filtering averages it as a square (the distant checker turns grey or shows moiré), \
             anisotropic filtering samples along the patch.",
        );
        if let Some(r) = self.resources.get() {
            ui.label(format!(
                "256² texture, {} mip levels (linear-light box filter)",
                r.mip_levels
            ));
        }
        if let Some(e) = self.resources.error() {
            super::error_label(ui, e);
        }
        if let Some(m) = &self.model {
            ui.label(format!("model: {} ({} triangles)", m.name, m.triangles));
        }
        ui.small("File -> Open or drop an OBJ/glTF file on the window to view it here.");
    }

    fn view(&mut self, ui: &mut egui::Ui, gfx: Option<&Gfx>) {
        let (Some(gfx), Some(res)) = (gfx, self.resources.get()) else {
            return;
        };
        let s = &self.settings;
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
        match &self.model {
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
                            specular: s.material.specular,
                            shininess: s.material.shininess,
                            ..*mat
                        },
                        texture: tex.as_ref().map(|t| (t, s.filter)),
                    });
                }
            }
            None => items.push(DrawItem {
                mesh: &res.sphere,
                world_from_object: Mat4::IDENTITY,
                material: s.material,
                texture: None,
            }),
        }
        self.viewport
            .show(ui, gfx, Content::new(&items).with_light(s.light()));
    }

    fn open_model(
        &mut self,
        gfx: &Gfx,
        name: &str,
        meshes: &[LoadedMesh],
    ) -> Option<Result<(), AppError>> {
        Some(LoadedModel::upload(gfx, name.to_string(), meshes).map(|m| self.model = Some(m)))
    }

    fn close_model(&mut self) {
        self.model = None;
    }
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
