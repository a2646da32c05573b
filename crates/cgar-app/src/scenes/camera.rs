//! Scene 3.2: the camera pipeline (Skript 3.2) — a camera with sliders (eye, reference, up,
//! horizontal or vertical field of view, near/far, resolution), a model matrix with rotation,
//! its view, an observer view with the frustum drawn, M, V, P and K as matrices, and a point
//! (typed in object coordinates, or a picked vertex) followed through every stage in the
//! lecture's and the GPU convention. The lecture's running example is the `lecture` preset
//! (decision 11 of `cgar_math::lecture_notes`).

use crate::error::AppError;
use cgar_math::camera::intrinsics::Intrinsics;
use cgar_math::camera::lecture::{LectureCamera, LecturePipeline};
use cgar_math::camera::{GpuCamera, GpuPipeline};
use cgar_render::mesh::Mesh;
use cgar_render::overlay::{axes_lines, frustum_lines};
use cgar_render::picking::PickScene;
use cgar_render::renderer::{DrawItem, GpuMesh, Lights, Material, Overlay};
use glam::{Mat4, Vec3, Vec4};

use super::SceneInfo;
use super::{Check, Lazy, fmt2, fmt3, vec3_row};
use crate::gfx::Gfx;
use crate::view3d::{BACKGROUND, Content, Frame3d, OrbitCamera, View3d, Viewport3d, default_light};

/// Settings of the camera-pipeline scene.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CameraSettings {
    /// Eye position.
    pub eye: Vec3,
    /// Reference point looked at.
    pub target: Vec3,
    /// Up vector.
    pub up: Vec3,
    /// Which field of view [`Self::fov_deg`] is.
    pub fov_axis: FovAxis,
    /// The field of view, degrees (horizontal or vertical, see [`Self::fov_axis`]).
    pub fov_deg: f32,
    /// Near plane distance.
    pub near: f32,
    /// Far plane distance.
    pub far: f32,
    /// Image width, pixels.
    pub width: u32,
    /// Image height, pixels.
    pub height: u32,
    /// The model matrix M = T(translation) · R_z(rotation) of the first object, the cube.
    pub model_translation: Vec3,
    /// M's rotation about z, degrees.
    pub model_rotation_z_deg: f32,
    /// The traced point: object index (0 = the cube M moves) and position in object
    /// coordinates (typed, or the vertex picked in the camera view).
    pub traced: (usize, Vec3),
}

/// Which field of view the slider sets (the lecture gives fovx, Skript 3.2.4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum FovAxis {
    /// Horizontal: f = w / (2 tan(fovx / 2)).
    Horizontal,
    /// Vertical: f = h / (2 tan(fovy / 2)).
    Vertical,
}

impl Default for CameraSettings {
    fn default() -> Self {
        Self {
            eye: Vec3::new(2.5, 1.5, 3.0),
            target: Vec3::new(0.0, 0.3, 0.0),
            up: Vec3::Y,
            fov_axis: FovAxis::Vertical,
            fov_deg: 45.0,
            near: 0.5,
            far: 8.0,
            width: 320,
            height: 240,
            model_translation: Vec3::new(-0.6, 0.5, 0.0),
            model_rotation_z_deg: 0.0,
            traced: (0, Vec3::splat(0.25)),
        }
    }
}

impl CameraSettings {
    /// Skript 3.2's running example: p = (−1, 1, 0) on the object, M = T(5, 3, 0)·R_z(−45°),
    /// eye = (2, −3, 0), ref = (5, 2, 0), up = (0, 0, 1), z_near = z₀ = 1, 1024×768 pixels and
    /// fovx = 60°. The script writes eye = (2, 3, 0), but every stage it prints follows from
    /// (2, −3, 0): one sign slip (decision 11 of `cgar_math::lecture_notes`).
    pub fn lecture_example() -> Self {
        Self {
            eye: Vec3::new(2.0, -3.0, 0.0),
            target: Vec3::new(5.0, 2.0, 0.0),
            up: Vec3::Z,
            fov_axis: FovAxis::Horizontal,
            fov_deg: 60.0,
            near: 1.0,
            far: 10.0,
            width: 1024,
            height: 768,
            model_translation: Vec3::new(5.0, 3.0, 0.0),
            model_rotation_z_deg: -45.0,
            traced: (0, Vec3::new(-1.0, 1.0, 0.0)),
        }
    }

    /// Übung 3.6 in the scene: the camera at the origin looking along +z (up = y), near 1,
    /// far 5, and the view volume reaching y = ±5 at the far plane — a vertical field of view
    /// of 2·atan(5/5) = 90° on a square image — with the point (0, 3, 3) traced (M = I).
    pub fn exercise_3_6() -> Self {
        Self {
            eye: Vec3::ZERO,
            target: Vec3::Z,
            up: Vec3::Y,
            fov_axis: FovAxis::Vertical,
            fov_deg: 90.0,
            near: 1.0,
            far: 5.0,
            width: 240,
            height: 240,
            model_translation: Vec3::ZERO,
            model_rotation_z_deg: 0.0,
            traced: (0, Vec3::new(0.0, 3.0, 3.0)),
        }
    }

    /// The running example with the eye as the script writes it, (2, 3, 0).
    pub fn as_printed() -> Self {
        Self {
            eye: Vec3::new(2.0, 3.0, 0.0),
            ..Self::lecture_example()
        }
    }

    /// M = T · R_z, as the lecture composes it.
    pub fn world_from_model(&self) -> Mat4 {
        Mat4::from_translation(self.model_translation)
            * Mat4::from_rotation_z(self.model_rotation_z_deg.to_radians())
    }

    /// The vertical field of view in radians, from whichever the slider sets.
    pub fn fovy(&self) -> f32 {
        let fov = self.fov_deg.to_radians();
        match self.fov_axis {
            FovAxis::Vertical => fov,
            FovAxis::Horizontal => {
                2.0 * ((0.5 * fov).tan() * self.height as f32 / self.width as f32).atan()
            }
        }
    }

    /// The lecture's intrinsics for the slider's field of view.
    pub fn intrinsics(&self) -> Result<Intrinsics, AppError> {
        let fov = (self.fov_deg as f64).to_radians();
        match self.fov_axis {
            FovAxis::Horizontal => Intrinsics::from_fovx(self.width, self.height, fov),
            FovAxis::Vertical => Intrinsics::from_fovy(self.width, self.height, fov),
        }
        .map_err(AppError::from)
    }

    /// The world_from_object matrix of object `index` (the cube follows M).
    pub fn object_matrix(&self, index: usize) -> Mat4 {
        match index {
            0 => self.world_from_model(),
            i => fixed_transform(i),
        }
    }

    /// The traced point through the lecture's stages, as the panel lists them (and where
    /// the GPU pipeline puts it).
    pub fn stage_checks(&self) -> Vec<Check> {
        let lp = match self.lecture() {
            Ok(lp) => lp,
            Err(e) => return vec![Check::new("camera", e.to_string())],
        };
        let (obj, p) = self.traced;
        let m = self.object_matrix(obj).as_dmat4();
        let t = match lp.trace(m, p.as_dvec3()) {
            Ok(t) => t,
            Err(e) => return vec![Check::new("point", e.to_string())],
        };
        // the running example: read right (every printed stage beside cgar's) or as printed
        let example = *self == Self::lecture_example();
        let as_printed = *self == Self::as_printed();
        let agrees = |c: Check, printed: &'static str| {
            if example {
                c.printed(printed, "agrees")
            } else {
                c
            }
        };
        let v = lp.camera.camera_from_world();
        let mut eye = Check::new("eye", fmt3(self.eye));
        let mut camera = Check::new("p camera", fmt3(t.camera));
        if example {
            eye = eye.printed(
                "(2, 3, 0)",
                "NOTES 11: a sign slip, the stages follow from (2, −3, 0)",
            );
        } else if as_printed {
            eye = eye.printed("(2, 3, 0)", "as printed");
            camera = camera.printed("(1.242, 0, 7.901)", "NOTES 11: from eye (2, −3, 0)");
        }
        let h = t.image_homogeneous;
        let k = &lp.intrinsics;
        let z0 = lp.z0;
        // the image plane's half extents at z₀ (Skript 3.2.3): x'' = x' / (z₀·w / 2f)
        let cube = |v: f64, side: u32| {
            cgar_math::camera::lecture::unit_cube_coordinate(v, z0 * side as f64 / (2.0 * k.focal))
                .map_or_else(|e| e.to_string(), |c| format!("{c:.3}"))
        };
        let depth = cgar_math::camera::lecture::unit_cube_depth(
            t.camera.z,
            self.near as f64,
            self.far as f64,
        )
        .map_or_else(|e| e.to_string(), |c| format!("{c:.3}"));
        let inside = (0.0..=k.width as f64).contains(&t.pixel.x)
            && (0.0..=k.height as f64).contains(&t.pixel.y)
            && (self.near as f64..=self.far as f64).contains(&t.camera.z);
        let mut rows = vec![
            eye,
            agrees(
                Check::new("view x", fmt3(lp.camera.x)),
                "(−0.857, 0.514, 0)",
            ),
            agrees(Check::new("view y", fmt3(lp.camera.y)), "(0, 0, 1)"),
            agrees(Check::new("view z", fmt3(lp.camera.z)), "(0.514, 0.857, 0)"),
            agrees(
                Check::new("V translation", fmt3(v.w_axis.truncate())),
                "(3.258, 0, 1.543)",
            ),
            Check::new("p object", fmt3(t.object)),
            agrees(Check::new("p world", fmt3(t.world)), "(5, 4.414, 0)"),
            agrees(camera, "(1.242, 0, 7.901)"),
            agrees(
                Check::new("|p world − eye|", format!("{:.3}", t.camera.length())),
                "8.0",
            ),
            Check::new(
                "p image (homogeneous)",
                format!("({:.3}, {:.3}, {:.3}, {:.3})", h.x, h.y, h.z, h.w),
            ),
            agrees(Check::new("p image", fmt3(t.image)), "(0.157, 0, 1)"),
            Check::new(
                "p unit cube",
                format!(
                    "({}, {}, {})",
                    cube(t.image.x, k.width),
                    cube(t.image.y, k.height),
                    depth
                ),
            ),
            Check::new("focal f px", format!("{:.3}", k.focal)),
            agrees(
                Check::new("pixel (lower left)", fmt2(t.pixel)),
                "(651.41, 384)",
            ),
            Check::new(
                "in the image",
                if inside {
                    "yes".to_string()
                } else {
                    "no: outside the image or the near/far range".to_string()
                },
            ),
            Check::new("GPU pixel (top left)", fmt2(t.gpu_pixel)),
        ];
        if as_printed {
            let printed = glam::DVec3::new(1.242, 0.0, 7.901);
            rows.push(Check::new(
                "pixel of the printed p camera",
                lp.pixel_from_camera(printed)
                    .map_or_else(|e| e.to_string(), fmt2),
            ));
        }
        rows
    }
}

/// Übung 3.6 in its three readings (decision 12 of `cgar_math::lecture_notes`): the point
/// (0, 3, 3) seen from the origin along +z, z_near = 1, z_far = 5, the view volume bounded at
/// y = ±5; y″ in the unit cube when ±5 bounds the far plane (cgar's reading), when it bounds
/// the image plane, and as the printed solution computes it (the unprojected y in the box
/// formula).
pub fn exercise_3_6() -> Vec<Check> {
    use cgar_math::camera::lecture::unit_cube_coordinate;
    let (y, z, near, far, bound) = (3.0, 3.0, 1.0, 5.0, 5.0);
    let projected = y * near / z;
    let row = |quantity, v: cgar_math::Result<f64>| {
        Check::new(
            quantity,
            v.map_or_else(|e| e.to_string(), |v| format!("{v:.3}")),
        )
    };
    vec![
        Check::new("y′ = y·z_near/z", format!("{projected:.3}")),
        row(
            "y″, ±5 at the far plane",
            unit_cube_coordinate(projected, bound * near / far),
        ),
        row(
            "y″, ±5 on the image plane",
            unit_cube_coordinate(projected, bound),
        ),
        row("y″, box formula on y = 3", unit_cube_coordinate(y, bound)).printed("0.6", "NOTES 12"),
    ]
}

/// The scene's objects: (mesh, world_from_object, colour).
fn objects() -> Vec<(Mesh, Mat4, Vec4)> {
    let mut v = vec![(
        Mesh::cube(0.5),
        CameraSettings::default().world_from_model(),
        Vec4::new(0.9, 0.5, 0.2, 1.0),
    )];
    if let Ok(s) = Mesh::uv_sphere(0.45, 16, 24) {
        v.push((s, fixed_transform(1), Vec4::new(0.3, 0.6, 0.9, 1.0)));
    }
    if let Ok(p) = Mesh::plane(4.0, 1, 1.0) {
        v.push((p, fixed_transform(2), Vec4::new(0.5, 0.5, 0.5, 1.0)));
    }
    v
}

/// world_from_object of the objects M does not move: the sphere (1) and the floor (2).
fn fixed_transform(index: usize) -> Mat4 {
    match index {
        1 => Mat4::from_translation(Vec3::new(0.8, 0.45, -0.3)),
        _ => Mat4::IDENTITY,
    }
}

/// GPU meshes and the picking BVH of the scene.
pub struct CameraResources {
    meshes: Vec<(GpuMesh, Mat4, Vec4)>,
    cpu: Vec<(Mesh, Mat4)>,
    pick: PickScene,
}

impl CameraResources {
    /// Uploads the objects.
    pub fn new(gfx: &Gfx) -> Result<Self, AppError> {
        let objs = objects();
        let cpu: Vec<(Mesh, Mat4)> = objs.iter().map(|(m, t, _)| (m.clone(), *t)).collect();
        let refs: Vec<(&Mesh, Mat4)> = cpu.iter().map(|(m, t)| (m, *t)).collect();
        let pick = PickScene::build(&refs)?;
        let meshes = objs
            .iter()
            .map(|(m, t, c)| GpuMesh::upload(&gfx.gpu, m).map(|g| (g, *t, *c)))
            .collect::<Result<_, _>>()?;
        Ok(Self { meshes, cpu, pick })
    }

    /// Moves the cube (object 0) to `world_from_object` for picking.
    fn move_cube(&mut self, world_from_object: Mat4) -> Result<(), AppError> {
        self.cpu[0].1 = world_from_object;
        let refs: Vec<(&Mesh, Mat4)> = self.cpu.iter().map(|(m, t)| (m, *t)).collect();
        self.pick = PickScene::build(&refs)?;
        Ok(())
    }
}

impl CameraSettings {
    /// The GPU camera of the sliders.
    pub fn gpu_camera(&self) -> GpuCamera {
        GpuCamera {
            eye: self.eye,
            target: self.target,
            up: self.up,
            fovy: self.fovy(),
            near: self.near,
            far: self.far,
        }
    }

    /// The GPU pipeline, or why the camera is degenerate (eye = target, up ∥ view, …).
    pub fn pipeline(&self) -> Result<GpuPipeline, AppError> {
        GpuPipeline::new(&self.gpu_camera(), self.width, self.height).map_err(AppError::from)
    }

    /// The lecture's pipeline for the same camera (z₀ = near, focal length from the fov;
    /// Skript 3.2.2–3.2.4).
    pub fn lecture(&self) -> Result<LecturePipeline, AppError> {
        let cam = LectureCamera::look_at(
            self.eye.as_dvec3(),
            self.target.as_dvec3(),
            self.up.as_dvec3(),
        )?;
        LecturePipeline::new(cam, self.near as f64, self.intrinsics()?).map_err(AppError::from)
    }
}

/// Scene 3.2: the camera pipeline (Skript 3.2).
pub struct CameraScene {
    /// The settings.
    pub settings: CameraSettings,
    resources: Lazy<CameraResources>,
    camera_view: View3d,
    observer: Viewport3d,
}

impl Default for CameraScene {
    fn default() -> Self {
        Self {
            settings: CameraSettings::default(),
            resources: Lazy::Untried,
            camera_view: View3d::default(),
            observer: Viewport3d::new(OrbitCamera::new(Vec3::new(0.5, 0.5, 0.5), 11.0, 1.9, 0.45)),
        }
    }
}

impl super::SceneData for CameraScene {
    super::settings_field!(CameraSettings);
    const INFO: &'static SceneInfo = &SceneInfo::new("camera", "3.2 Camera pipeline")
        .section("Skript 3.2.1–3.2.4, the running example (Abbildung 3.8), Übung 3.6")
        .gpu()
        .exercises(&["B3.2", "3.6"]);
    const PRESETS: &'static [(super::Preset, super::PresetFn<Self>)] = &[
        (super::LECTURE, |s| {
            s.set_up(CameraSettings::lecture_example())
        }),
        (
            super::Preset::new("as-printed", "eye as printed (2, 3, 0)"),
            |s| s.set_up(CameraSettings::as_printed()),
        ),
        (super::Preset::new("3.6", "Übung 3.6"), |s| {
            s.set_up(CameraSettings::exercise_3_6())
        }),
    ];
    // the main control: the field of view; fovy 60° on 240 rows gives f = 120 / tan 30°.
    #[cfg(test)]
    const MAIN_CONTROL: super::MainControl<Self> =
        super::MainControl::<Self>::slider("fov °", 60.0, |s| s.settings.fov_deg == 60.0)
            .showing(|| format!("focal f px = {:.3}", 120.0 / 30f64.to_radians().tan()));
    #[cfg(test)]
    fn shows(preset: &str) -> Option<Vec<String>> {
        let f = 512.0 / 30f64.to_radians().tan();
        let (r2, r34, r10) = (2f64.sqrt(), 34f64.sqrt(), 10f64.sqrt());
        Some(match preset {
            // the running example read right (decision 11), eye = (2, −3, 0): M·p =
            // (5, 3 + √2, 0), z = (3, 5, 0)/√34, x = (−5, 3, 0)/√34, p − eye = (3, 6 + √2, 0),
            // the camera point ((3 + 3√2)/√34, 0, (39 + 5√2)/√34), f = 512/tan 30°
            "lecture" => {
                let (cx, cz) = ((3.0 + 3.0 * r2) / r34, (39.0 + 5.0 * r2) / r34);
                vec![
                    "eye = (2.000, -3.000, 0.000)".into(),
                    format!("view z = ({:.3}, {:.3}, 0.000)", 3.0 / r34, 5.0 / r34),
                    format!("p world = (5.000, {:.3}, 0.000)", 3.0 + r2),
                    format!("p camera = ({cx:.3}, 0.000, {cz:.3})"),
                    format!("focal f px = {f:.3}"),
                    format!("pixel (lower left) = ({:.3}, 384.000)", 512.0 + f * cx / cz),
                ]
            }
            // as printed, eye = (2, 3, 0): p − eye = (3, √2, 0), z = (3, −1, 0)/√10, x =
            // (1, 3, 0)/√10: ((3 + 3√2)/√10, 0, (9 − √2)/√10); the printed point's pixel
            // Übung 3.6: x = up × z = (1, 0, 0), y = (0, 1, 0), so p camera = (0, 3, 3); divided
            // by z = 3: (0, 1, 1); f = 120/tan 45° = 120 on 240 rows puts ±1 at the image
            // plane's edge, so y″ = 1; z″ = 2(3 − 1)/(5 − 1) − 1 = 0
            "3.6" => vec![
                "p camera = (0.000, 3.000, 3.000)".into(),
                "p image = (0.000, 1.000, 1.000)".into(),
                "p unit cube = (0.000, 1.000, 0.000)".into(),
            ],
            "as-printed" => vec![
                "eye = (2.000, 3.000, 0.000)".into(),
                format!(
                    "p camera = ({:.3}, 0.000, {:.3})",
                    (3.0 + 3.0 * r2) / r10,
                    (9.0 - r2) / r10
                ),
                format!(
                    "pixel of the printed p camera = ({:.3}, 384.000)",
                    512.0 + f * 1.242 / 7.901
                ),
            ],
            _ => return None,
        })
    }
}

impl CameraScene {
    /// A preset's `settings`, the observer looking at the running example's moved cube.
    fn set_up(&mut self, settings: CameraSettings) {
        self.settings = settings;
        self.observer = Viewport3d::new(OrbitCamera::new(Vec3::new(3.5, 0.0, 0.0), 13.0, 1.2, 0.5));
    }
}

impl super::Scene for CameraScene {
    fn update(&mut self, gfx: Option<&Gfx>, _dt: f32) {
        if let Some(gfx) = gfx
            && let Ok(res) = self.resources.get_or_init(|| CameraResources::new(gfx))
        {
            let m = self.settings.world_from_model();
            if res.cpu[0].1 != m {
                // picking follows the cube where M puts it
                if let Err(e) = res.move_cube(m) {
                    self.resources = Lazy::Failed(e);
                }
            }
        }
    }

    /// The parameters and the stage table of the picked vertex.
    fn panel(&mut self, ui: &mut egui::Ui) {
        let s = &mut self.settings;
        ui.heading("Camera pipeline (Skript 3.2)");
        vec3_row(ui, "eye", &mut s.eye, 0.05);
        vec3_row(ui, "ref", &mut s.target, 0.05);
        vec3_row(ui, "up", &mut s.up, 0.05);
        ui.horizontal(|ui| {
            ui.selectable_value(&mut s.fov_axis, FovAxis::Horizontal, "fovx")
                .on_hover_text("the field of view slider sets the horizontal angle");
            ui.selectable_value(&mut s.fov_axis, FovAxis::Vertical, "fovy")
                .on_hover_text("the field of view slider sets the vertical angle");
        });
        ui.add(egui::Slider::new(&mut s.fov_deg, 5.0..=150.0).text("fov °"))
            .on_hover_text(crate::scenes::range_tip(
                "field of view of the camera, in degrees (fovx or fovy, as chosen above)",
                5.0..=150.0,
            ));
        ui.add(egui::Slider::new(&mut s.near, 0.05..=5.0).text("near"))
            .on_hover_text(crate::scenes::range_tip(
                "distance of the near clipping plane from the eye (world units)",
                0.05..=5.0,
            ));
        ui.add(egui::Slider::new(&mut s.far, 1.0..=30.0).text("far"))
            .on_hover_text(crate::scenes::range_tip(
                "distance of the far clipping plane from the eye (world units)",
                1.0..=30.0,
            ));
        ui.add(egui::Slider::new(&mut s.width, 16..=1280).text("width px"))
            .on_hover_text(crate::scenes::range_tip(
                "image width in pixels (the viewport of Skript 3.2)",
                16..=1280,
            ));
        ui.add(egui::Slider::new(&mut s.height, 16..=960).text("height px"))
            .on_hover_text(crate::scenes::range_tip("image height in pixels", 16..=960));
        ui.label(egui::RichText::new("Model matrix M = T · R_z (the cube)").strong());
        vec3_row(ui, "M translation", &mut s.model_translation, 0.05);
        ui.add(
            egui::Slider::new(&mut s.model_rotation_z_deg, -180.0..=180.0).text("M rotation z °"),
        )
        .on_hover_text(crate::scenes::range_tip(
            "the model matrix's rotation about z, in degrees",
            -180.0..=180.0,
        ));
        ui.label("The traced point (object coordinates; or click a surface in the camera view):");
        let (obj, p) = &mut s.traced;
        vec3_row(ui, "p object", p, 0.05);
        ui.label(format!(
            "on object {obj} ({})",
            ["cube", "sphere", "floor"].get(*obj).unwrap_or(&"?")
        ));
        if ui
            .button("Reset camera")
            .on_hover_text("eye, reference point, up and frustum back to the scene's default")
            .clicked()
        {
            *s = CameraSettings::default();
        }
        if let Some(e) = self.resources.error() {
            super::error_label(ui, e);
        }
        ui.separator();
        let s = &self.settings;
        ui.label(egui::RichText::new("Lecture convention (Skript 3.2.2, looks along +z)").strong());
        match s.lecture() {
            Ok(lp) => {
                let rows = |m: glam::DMat4| cgar_math::matrix::f64::rows_4(m);
                super::matrix_ui(
                    ui,
                    "M (world from object)",
                    rows(s.object_matrix(s.traced.0).as_dmat4()),
                );
                super::matrix_ui(
                    ui,
                    "V (camera from world)",
                    rows(lp.camera.camera_from_world()),
                );
                if let Ok(p) = lp.projection() {
                    super::matrix_ui(ui, "P (z₀ = near)", rows(p));
                }
                super::matrix_ui(
                    ui,
                    "K (pixels, origin lower left)",
                    lp.intrinsics.k_matrix(),
                );
            }
            Err(e) => super::error_label(ui, e),
        }
        super::checks_ui(ui, "The point, stage by stage", &s.stage_checks());
        ui.small("lecture pixel = GPU pixel mirrored: (w − x, h − y) (decision 1)");
        ui.separator();
        egui::CollapsingHeader::new("Übung 3.6: y″ of (0, 3, 3), three readings").show(ui, |ui| {
            super::checks_ui(ui, "near 1, far 5, bounded at y = ±5", &exercise_3_6());
        });
        ui.separator();
        ui.label(egui::RichText::new("GPU convention (looks down −z, depth 0..1)").strong());
        let (obj, p) = s.traced;
        let world_from_object = s.object_matrix(obj);
        match s.pipeline() {
            Ok(pipe) => {
                let w = world_from_object.transform_point3(p);
                let c = pipe.camera_from_world.transform_point3(w);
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
            .enumerate()
            .map(|(i, (m, _, c))| DrawItem {
                mesh: m,
                world_from_object: s.object_matrix(i),
                material: Material {
                    base_color: *c,
                    ..Default::default()
                },
                texture: None,
            })
            .collect();
        let mut picked = None;
        let traced = s.traced;
        let camera_view = &mut self.camera_view;
        let observer = &mut self.observer;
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
                        let w = s.object_matrix(traced.0).transform_point3(traced.1);
                        let marker = cross_lines(w, 0.05);
                        let overlay_lines: &[cgar_render::overlay::LineVertex] = &marker;
                        let shown = camera_view.show(
                            ui,
                            gfx,
                            size,
                            Frame3d {
                                camera: s.gpu_camera().into(),
                                lights: Lights::directional(default_light()),
                                background: BACKGROUND,
                                items: &items,
                                overlay: Overlay {
                                    lines: overlay_lines,
                                    ..Default::default()
                                },
                                shading: Default::default(),
                                backdrop: None,
                            },
                        );
                        if shown.response.clicked()
                            && let (Some(px), Some(view_pipe)) =
                                (shown.hover_pixel(), shown.pipeline)
                            && let Ok(Some(hit)) = res.pick.pick(&view_pipe, px)
                        {
                            picked = nearest_vertex(&res.cpu, s, hit.mesh, hit.triangle, hit.point);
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
                    Content::new(&items)
                        .with_overlay(Overlay {
                            lines: &lines,
                            ..Default::default()
                        })
                        .with_size(half - egui::vec2(0.0, 20.0)),
                );
            });
        });
        if let Some(p) = picked {
            self.settings.traced = p;
        }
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
    s: &CameraSettings,
    mesh: usize,
    triangle: usize,
    point: Vec3,
) -> Option<(usize, Vec3)> {
    let (m, _) = cpu.get(mesh)?;
    let t = s.object_matrix(mesh);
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

    /// A click near a corner of the cube picks that corner: the pixel is the corner's GPU
    /// projection moved 3 px towards the cube's centre on screen, the BVH is hit on the cube
    /// and the hit triangle's nearest vertex is the corner. Its stage table then shows the
    /// corner in object coordinates, M·corner in the world (M = T·R_z built here from the
    /// settings' numbers) and, as the GPU pixel, the pixel the GPU pipeline projects it to.
    #[test]
    fn a_click_near_a_corner_traces_that_corner_through_every_stage() {
        let mut s = CameraSettings {
            // above the floor, clear of the sphere
            model_translation: Vec3::new(-0.7, 0.75, 0.2),
            model_rotation_z_deg: 30.0,
            ..Default::default()
        };
        let (c30, s30) = (30f32.to_radians().cos(), 30f32.to_radians().sin());
        let m = |p: Vec3| {
            Vec3::new(c30 * p.x - s30 * p.y, s30 * p.x + c30 * p.y, p.z) + s.model_translation
        };
        let mut cpu: Vec<(Mesh, Mat4)> = objects().into_iter().map(|(m, t, _)| (m, t)).collect();
        cpu[0].1 = s.world_from_model();
        let refs: Vec<(&Mesh, Mat4)> = cpu.iter().map(|(m, t)| (m, *t)).collect();
        let pick = PickScene::build(&refs).unwrap();
        let pipe = s.pipeline().unwrap();
        let centre = pipe.project(m(Vec3::ZERO)).unwrap().pixel;
        let parse = |v: &str| -> Vec<f64> {
            v.trim_matches(|c| c == '(' || c == ')')
                .split(", ")
                .map(|x| x.parse().unwrap())
                .collect()
        };
        let mut traced = 0;
        for k in 0..8 {
            // the scene's cube is Mesh::cube(0.5): [−0.5, 0.5]³
            let corner = Vec3::new(
                if k & 1 == 0 { -0.5 } else { 0.5 },
                if k & 2 == 0 { -0.5 } else { 0.5 },
                if k & 4 == 0 { -0.5 } else { 0.5 },
            );
            let g = pipe.project(m(corner)).unwrap().pixel;
            let px = g + (centre - g).normalize() * 3.0;
            let Some(hit) = pick.pick(&pipe, px).unwrap() else {
                continue;
            };
            // a corner hidden behind the cube itself or another object is not clicked
            let seen = (hit.point - m(corner)).length() < 0.1;
            if hit.mesh != 0 || !seen {
                continue;
            }
            let picked = nearest_vertex(&cpu, &s, hit.mesh, hit.triangle, hit.point);
            assert_eq!(picked, Some((0, corner)), "corner {corner}");
            s.traced = picked.unwrap();
            let rows = s.stage_checks();
            let get = |q: &str| rows.iter().find(|r| r.quantity == q).unwrap().cgar.clone();
            assert_eq!(get("p object"), fmt3(corner.as_dvec3()));
            let world = parse(&get("p world"));
            let want = m(corner);
            for (a, b) in world.iter().zip(want.to_array()) {
                assert!((a - b as f64).abs() < 1.5e-3, "{world:?} vs {want}");
            }
            let gpu = parse(&get("GPU pixel (top left)"));
            assert!(
                (gpu[0] - g.x as f64).abs() < 0.02 && (gpu[1] - g.y as f64).abs() < 0.02,
                "{gpu:?} vs {g}"
            );
            traced += 1;
        }
        assert!(traced >= 4, "only {traced} corners could be clicked");
    }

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

    /// The running example by hand, read right (decision 11): eye = (2, −3, 0); M·p =
    /// (5, 3, 0) + R_z(−45°)(−1, 1, 0) = (5, 3 + √2, 0); the view axes z = (3, 5, 0)/√34, x =
    /// up × z = (−5, 3, 0)/√34, y = z × x = (0, 0, 1); the camera point ((p − eye)·x, ·y, ·z)
    /// with p − eye = (3, 6 + √2, 0): ((3 + 3√2)/√34, 0, (39 + 5√2)/√34); f = 512 / tan 30°;
    /// the pixel (512 + f·x/z, 384). Every value the script prints agrees to its digits.
    #[test]
    fn the_running_example_by_hand() {
        let s = CameraSettings::lecture_example();
        let rows = s.stage_checks();
        let get = |q: &str| rows.iter().find(|r| r.quantity == q).unwrap().cgar.clone();
        let r2 = 2f64.sqrt();
        let r34 = 34f64.sqrt();
        assert_eq!(
            get("view z"),
            fmt3(glam::DVec3::new(3.0 / r34, 5.0 / r34, 0.0))
        );
        assert_eq!(
            get("view x"),
            fmt3(glam::DVec3::new(-5.0 / r34, 3.0 / r34, 0.0))
        );
        assert_eq!(get("view y"), "(0.000, 0.000, 1.000)");
        // −Rᵀ·eye = −(x·eye, y·eye, z·eye) = (19/√34, 0, 9/√34)
        assert_eq!(
            get("V translation"),
            fmt3(glam::DVec3::new(19.0 / r34, 0.0, 9.0 / r34))
        );
        assert_eq!(get("p world"), fmt3(glam::DVec3::new(5.0, 3.0 + r2, 0.0)));
        let (cx, cz) = ((3.0 + 3.0 * r2) / r34, (39.0 + 5.0 * r2) / r34);
        assert_eq!(get("p camera"), fmt3(glam::DVec3::new(cx, 0.0, cz)));
        // a rigid view keeps the distance: |(3, 6 + √2)|² = 47 + 12√2
        assert_eq!(
            get("|p world − eye|"),
            format!("{:.3}", (47.0 + 12.0 * r2).sqrt())
        );
        let f = 512.0 / (30f64.to_radians()).tan();
        assert_eq!(get("focal f px"), format!("{f:.3}"));
        assert_eq!(
            get("pixel (lower left)"),
            fmt2(glam::DVec2::new(512.0 + f * cx / cz, 384.0))
        );
        // x/z = 0.157 < tan 30°, 1 ≤ z ≤ 10: the example's point is in the image
        assert_eq!(get("in the image"), "yes");
        // every printed value agrees with cgar's to the digits it prints (half a unit of its
        // last digit); the eye is the one row that differs
        let numbers = |t: &str| -> Vec<(f64, f64)> {
            t.trim_matches(|c| c == '(' || c == ')')
                .split(", ")
                .map(|x| {
                    let x = x.replace('−', "-");
                    let digits = x.split_once('.').map_or(0, |(_, d)| d.len());
                    (
                        x.parse().unwrap(),
                        0.5 * 10f64.powi(-(digits as i32)) + 1e-9,
                    )
                })
                .collect()
        };
        let mut compared = 0;
        for r in &rows {
            let (Some(printed), Some(note)) = (r.lecture, r.note) else {
                continue;
            };
            if r.quantity == "eye" {
                assert!(note.starts_with("NOTES 11"), "{note}");
                continue;
            }
            assert_eq!(note, "agrees", "{}", r.quantity);
            let ours = numbers(&r.cgar);
            let theirs = numbers(printed);
            assert_eq!(ours.len(), theirs.len(), "{}", r.quantity);
            for ((a, _), (b, tol)) in ours.iter().zip(&theirs) {
                assert!(
                    (a - b).abs() <= *tol,
                    "{}: {} against {printed}",
                    r.quantity,
                    r.cgar
                );
            }
            compared += 1;
        }
        assert_eq!(
            compared, 9,
            "view x, y, z, V, p world, p camera, distance, image, pixel"
        );
        // unit cube: x'' = x' / (w / 2f) with z₀ = 1, z'' = 2(z − 1)/(10 − 1) − 1
        let xc = (cx / cz) / (1024.0 / (2.0 * f));
        let zc = 2.0 * (cz - 1.0) / 9.0 - 1.0;
        assert_eq!(get("p unit cube"), format!("({xc:.3}, 0.000, {zc:.3})"));
        // a point in the image and inside near/far is flagged as such; beyond far it is not
        let mut wide = s.clone();
        wide.fov_deg = 120.0;
        let rows = wide.stage_checks();
        assert!(
            rows.iter()
                .any(|r| r.quantity == "in the image" && r.cgar == "yes")
        );
        wide.far = 2.0;
        let rows = wide.stage_checks();
        assert!(
            rows.iter()
                .any(|r| r.quantity == "in the image" && r.cgar.starts_with("no"))
        );
    }

    /// Übung 3.6 by hand: y′ = 3·1/3 = 1; ±5 at the far plane is ±1 on the near plane, so
    /// y″ = 2(1 + 1)/2 − 1 = 1; ±5 on the image plane: y″ = 2(1 + 5)/10 − 1 = 0.2; the printed
    /// box reading of y = 3: 2(3 + 5)/10 − 1 = 0.6.
    #[test]
    fn exercise_3_6_in_three_readings() {
        let rows = exercise_3_6();
        let values: Vec<&str> = rows.iter().map(|r| r.cgar.as_str()).collect();
        assert_eq!(values, ["1.000", "1.000", "0.200", "0.600"]);
        assert_eq!(rows[3].lecture, Some("0.6"));
    }

    /// The example as printed, eye = (2, 3, 0): p − eye = (3, √2, 0), z = (3, −1, 0)/√10, x =
    /// (1, 3, 0)/√10, the camera point ((3 + 3√2)/√10, 0, (9 − √2)/√10), x/z = 0.955 >
    /// tan 30°: outside the 60° image. The printed camera point's own pixel is shown beside it.
    #[test]
    fn the_running_example_as_printed() {
        let rows = CameraSettings::as_printed().stage_checks();
        let get = |q: &str| rows.iter().find(|r| r.quantity == q).unwrap().cgar.clone();
        let (r2, r10) = (2f64.sqrt(), 10f64.sqrt());
        let (cx, cz) = ((3.0 + 3.0 * r2) / r10, (9.0 - r2) / r10);
        assert_eq!(get("p camera"), fmt3(glam::DVec3::new(cx, 0.0, cz)));
        assert_eq!(get("|p world − eye|"), format!("{:.3}", 11f64.sqrt()));
        assert!(get("in the image").starts_with("no"));
        let f = 512.0 / (30f64.to_radians()).tan();
        assert_eq!(
            get("pixel of the printed p camera"),
            fmt2(glam::DVec2::new(512.0 + f * 1.242 / 7.901, 384.0))
        );
        let eye = rows.iter().find(|r| r.quantity == "eye").unwrap();
        assert_eq!(
            (eye.lecture, eye.note),
            (Some("(2, 3, 0)"), Some("as printed"))
        );
    }
}
