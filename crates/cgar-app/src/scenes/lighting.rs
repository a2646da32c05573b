//! Scene 5: lighting and textures (Skript 5) — Blinn-Phong with sliders, per pixel, per vertex
//! (Gouraud) or flat, the light direction, texture filtering (nearest / bilinear / trilinear
//! with generated mipmaps) on a receding checkerboard, and any OBJ/glTF model opened with
//! File → Open or dropped on the window. A click on the sphere probes that pixel: its
//! Blinn-Phong terms computed on the CPU ([`cgar_render::shading`]), the same numbers the GPU
//! wrote there (a test compares them with the rendered pixel).

use crate::error::AppError;
use cgar_render::loaders::{LoadedMesh, bounds};
use cgar_render::mesh::Mesh;
use cgar_render::picking::PickScene;
use cgar_render::renderer::{DirectionalLight, DrawItem, GpuMesh, Lights, Material};
use cgar_render::shading::{Corner, Shading, ShadingModel, shade, shade_triangle};
use cgar_render::texture::{Filter, GpuTexture, mip_chain};
use glam::{Mat4, Vec2, Vec3, Vec4};

use super::Lazy;
use super::SceneInfo;
use crate::gfx::Gfx;
use crate::view3d::{Content, OrbitCamera, Viewport3d};

/// Settings of the lighting scene.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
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
    /// Per pixel, Gouraud or flat.
    pub shading: ShadingModel,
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
            shading: ShadingModel::PerPixel,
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
    /// How many of its meshes carry a texture.
    pub fn textured_meshes(&self) -> usize {
        self.meshes.iter().filter(|m| m.3.is_some()).count()
    }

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
    /// The sphere on the CPU and a picking structure over it, for the probe.
    sphere_mesh: Mesh,
    pick: PickScene,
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
            pick: PickScene::build(&[(&sphere, Mat4::IDENTITY)]).map_err(err)?,
            sphere: GpuMesh::upload(&gfx.gpu, &sphere).map_err(err)?,
            floor: GpuMesh::upload(&gfx.gpu, &Mesh::plane(40.0, 1, 40.0).map_err(err)?)
                .map_err(err)?,
            mip_levels: mip_chain(&checker).len(),
            checker: GpuTexture::upload(&gfx.gpu, &checker).map_err(err)?,
            sphere_mesh: sphere,
        })
    }
}

/// A probed pixel of the view.
#[derive(Debug, Clone, PartialEq)]
pub struct Probe {
    /// The pixel (top-left origin) of the view.
    pub pixel: Vec2,
    /// What the sphere shows there; none when the pixel is not on the sphere.
    pub shading: Option<Shading>,
}

/// The panel's rows for a probe.
pub fn probe_checks(p: &Probe) -> Vec<super::Check> {
    let mut rows = vec![super::Check::new(
        "probed pixel",
        format!("({:.0}, {:.0})", p.pixel.x.floor(), p.pixel.y.floor()),
    )];
    let Some(s) = &p.shading else {
        rows.push(super::Check::new(
            "surface",
            "not the sphere (the probe reads the untextured sphere)",
        ));
        return rows;
    };
    let f = |v: Vec3| super::fmt3(v);
    rows.extend([
        super::Check::new("n·l, n·h", format!("{:.4}, {:.4}", s.n_dot_l, s.n_dot_h)),
        super::Check::new("ambient c·a·L", f(s.ambient)),
        super::Check::new("diffuse c·(1 − a)·(n·l)·L", f(s.diffuse)),
        super::Check::new("specular k_s·(n·h)^s·L", f(s.specular)),
    ]);
    for (i, share) in s.points.iter().enumerate() {
        rows.push(super::Check::new(
            "point light",
            format!("{i}: {}", f(share.diffuse + share.specular)),
        ));
    }
    let [r, g, b] = s.srgb8;
    rows.extend([
        super::Check::new("sum (linear)", f(s.linear)),
        super::Check::new("pixel sRGB", format!("({r}, {g}, {b})")),
    ]);
    rows
}

/// Scene 5: lighting and textures (Skript 5).
pub struct LightingScene {
    /// The settings.
    pub settings: LightingSettings,
    resources: Lazy<LightingResources>,
    /// The opened model, drawn instead of the sphere.
    pub model: Option<LoadedModel>,
    viewport: Viewport3d,
    /// The last probed pixel, shaded again every frame (the camera may move).
    pub probe: Option<Probe>,
}

impl Default for LightingScene {
    fn default() -> Self {
        Self {
            settings: LightingSettings::default(),
            resources: Lazy::Untried,
            model: None,
            viewport: Viewport3d::new(OrbitCamera::new(Vec3::new(0.0, 0.6, 0.0), 4.5, 0.6, 0.35)),
            probe: None,
        }
    }
}

impl super::SceneData for LightingScene {
    super::settings_field!(LightingSettings);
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
        // the presets' camera elevations, 0.35 rad = 20.05° and 0.06 rad = 3.44°; the sphere's
        // top (n = +y) under the light at 50° elevation: n·l = sin 50° = 0.766, and with
        // c = (0.8, 0.35, 0.2), a = 0.2: c·(0.2 + 0.8·0.766)
        let k = 0.2 + 0.8 * 50f64.to_radians().sin();
        Some(match preset {
            "lecture" => vec![
                "camera elevation = 20.05°".into(),
                "floor filter = trilinear".into(),
                format!(
                    "top of the sphere (n = +y): n·l, c·(a + (1 − a)·n·l) = 0.766, ({:.3}, {:.3}, \
                     {:.3})",
                    0.8 * k,
                    0.35 * k,
                    0.2 * k
                ),
            ],
            "grazing" => vec![
                "camera elevation = 3.44°".into(),
                "floor filter = trilinear".into(),
            ],
            "anisotropic" => vec![
                "camera elevation = 3.44°".into(),
                "floor filter = anisotropic 16×".into(),
            ],
            _ => return None,
        })
    }
}

/// The sphere's pixel `px` as the renderer shades it: the pixel's ray, the triangle it hits and
/// the barycentric weights there (what the rasteriser interpolates), then
/// [`shade_triangle`].
fn probe_sphere(
    res: &LightingResources,
    pipe: &cgar_math::camera::GpuPipeline,
    px: Vec2,
    s: &LightingSettings,
) -> Option<Shading> {
    let hit = res.pick.pick(pipe, px).ok()??;
    let m = &res.sphere_mesh;
    let tri = m.indices.get(hit.triangle * 3..hit.triangle * 3 + 3)?;
    let corners = [0, 1, 2].map(|k| {
        let i = tri[k] as usize;
        Corner {
            position: m.positions[i],
            normal: m.normals[i],
        }
    });
    let (u, v) = (hit.barycentric.x, hit.barycentric.y);
    Some(shade_triangle(
        s.shading,
        &corners,
        Vec3::new(1.0 - u - v, u, v),
        s.material.base_color.truncate(),
        Vec3::ONE,
        pipe.eye_in_world(),
        &s.material,
        &Lights::directional(s.light()),
    ))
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
        ui.add(egui::Slider::new(&mut s.material.specular, 0.0..=2.0).text("specular k_s"))
            .on_hover_text(crate::scenes::range_tip(
                "specular reflection coefficient k_s of Blinn-Phong (no unit)",
                0.0..=2.0,
            ));
        ui.add(
            egui::Slider::new(&mut s.material.shininess, 1.0..=256.0)
                .logarithmic(true)
                .text("shininess n"),
        )
        .on_hover_text(crate::scenes::range_tip(
            "Blinn-Phong exponent n: larger is a smaller, sharper highlight",
            1.0..=256.0,
        ));
        ui.add(egui::Slider::new(&mut s.ambient, 0.0..=1.0).text("ambient"))
            .on_hover_text(crate::scenes::range_tip(
                "ambient light level (fraction of the base colour)",
                0.0..=1.0,
            ));
        ui.add(egui::Slider::new(&mut s.light_azimuth, -180.0..=180.0).text("light azimuth °"))
            .on_hover_text(crate::scenes::range_tip(
                "direction of the light around the vertical axis, degrees",
                -180.0..=180.0,
            ));
        ui.add(egui::Slider::new(&mut s.light_elevation, -10.0..=90.0).text("light elevation °"))
            .on_hover_text(crate::scenes::range_tip(
                "height of the light above the horizon, degrees",
                -10.0..=90.0,
            ));
        ui.horizontal(|ui| {
            for m in ShadingModel::ALL {
                ui.selectable_value(&mut s.shading, m, m.name())
                    .on_hover_text(match m {
                        ShadingModel::PerPixel => "Blinn-Phong evaluated at every pixel",
                        ShadingModel::Gouraud => {
                            "Blinn-Phong at the vertices, colours interpolated"
                        }
                        ShadingModel::Flat => "one normal per triangle",
                    });
            }
        });
        // the sphere's top by hand: n = +y, so n·l is the light's elevation's sine
        let top = shade(
            &cgar_render::shading::SurfacePoint {
                position: Vec3::new(0.0, 1.2, 0.0),
                normal: Vec3::Y,
                base: s.material.base_color.truncate(),
            },
            Vec3::new(0.0, 1.2, 0.0) + Vec3::Y,
            &Material {
                specular: 0.0,
                ..s.material
            },
            &Lights::directional(s.light()),
        );
        let camera = &self.viewport.camera;
        super::checks_ui(
            ui,
            "Computed by cgar-render",
            &[
                super::Check::new(
                    "camera elevation",
                    format!("{:.2}°", camera.pitch.to_degrees()),
                ),
                super::Check::new("floor filter", s.filter.name()),
                super::Check::new(
                    "top of the sphere (n = +y): n·l, c·(a + (1 − a)·n·l)",
                    format!("{:.3}, {}", top.n_dot_l, super::fmt3(top.linear)),
                ),
            ],
        );
        ui.label("Click the sphere to probe a pixel.");
        if let Some(p) = &self.probe {
            super::checks_ui(
                ui,
                "The probed pixel (CPU, as the GPU shades it)",
                &probe_checks(p),
            );
        }
        ui.separator();
        ui.heading("Texture");
        ui.checkbox(&mut s.textured, "checkerboard floor")
            .on_hover_text("a textured floor below the model, to see the texture filter");
        egui::ComboBox::from_label("filter")
            .selected_text(s.filter.name())
            .show_ui(ui, |ui| {
                for f in Filter::ALL {
                    ui.selectable_value(&mut s.filter, f, f.name());
                }
            })
            .response
            .on_hover_text("how the floor's texture is sampled: nearest, bilinear, trilinear (mipmaps) or anisotropic");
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
        let shown = self.viewport.show(
            ui,
            gfx,
            Content::new(&items)
                .with_light(s.light())
                .with_shading(s.shading),
        );
        if shown.response.clicked()
            && let Some(px) = shown.hover_pixel()
        {
            self.probe = Some(Probe {
                pixel: px,
                shading: None,
            });
        }
        // shaded again each frame: the sliders or the camera may have changed since the click
        if let (Some(probe), Some(pipe)) = (&mut self.probe, shown.pipeline) {
            probe.shading = if self.model.is_none() {
                probe_sphere(res, &pipe, probe.pixel, s)
            } else {
                None
            };
        }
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
