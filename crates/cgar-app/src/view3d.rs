//! 3D views: cgar-render draws straight into a texture on eframe's own device (the renderer
//! the tests check on lavapipe), egui shows that texture, and an orbit camera follows the
//! mouse. Nothing is read back.

use crate::error::AppError;
use cgar_math::camera::{GpuCamera, GpuPipeline};
use cgar_render::blit::{BlitSource, TextureBlit};
use cgar_render::renderer::{DirectionalLight, DrawItem, Frame, Lights, Overlay};
use cgar_render::shading::ShadingModel;
use cgar_render::wgpu;
use glam::{Vec2, Vec3, Vec4};

use crate::gfx::Gfx;

/// A camera orbiting a target (y up): drag to orbit, right-drag or shift-drag to pan, scroll
/// to zoom.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OrbitCamera {
    /// The point looked at.
    pub target: Vec3,
    /// Azimuth about +y, radians.
    pub yaw: f32,
    /// Elevation, radians (clamped to ±1.5).
    pub pitch: f32,
    /// Distance from the target.
    pub distance: f32,
    /// Vertical field of view, radians.
    pub fovy: f32,
    home: (Vec3, f32, f32, f32),
}

impl OrbitCamera {
    /// A camera at `distance` from `target`.
    pub fn new(target: Vec3, distance: f32, yaw: f32, pitch: f32) -> Self {
        Self {
            target,
            yaw,
            pitch,
            distance,
            fovy: 45f32.to_radians(),
            home: (target, distance, yaw, pitch),
        }
    }

    /// Back to the starting view.
    pub fn reset(&mut self) {
        (self.target, self.distance, self.yaw, self.pitch) = self.home;
    }

    /// The eye position.
    pub fn eye(&self) -> Vec3 {
        let (sy, cy) = self.yaw.sin_cos();
        let (sp, cp) = self.pitch.sin_cos();
        self.target + self.distance * Vec3::new(cp * sy, sp, cp * cy)
    }

    /// The GPU camera.
    pub fn gpu_camera(&self) -> GpuCamera {
        GpuCamera {
            eye: self.eye(),
            target: self.target,
            up: Vec3::Y,
            fovy: self.fovy,
            near: 0.01 * self.distance.max(0.1),
            far: 100.0 * self.distance.max(0.1),
        }
    }

    /// Applies the mouse: drag orbits, secondary/shift drag pans, scroll zooms.
    pub fn handle(&mut self, ui: &egui::Ui, response: &egui::Response) {
        let d = response.drag_delta();
        let shift = ui.input(|i| i.modifiers.shift);
        if response.dragged_by(egui::PointerButton::Secondary)
            || (shift && response.dragged_by(egui::PointerButton::Primary))
        {
            let cam = self.gpu_camera();
            let fwd = (cam.target - cam.eye).normalize_or_zero();
            let right = fwd.cross(Vec3::Y).normalize_or_zero();
            let up = right.cross(fwd);
            let k = self.distance * 0.002;
            self.target += (-right * d.x + up * d.y) * k;
        } else if response.dragged_by(egui::PointerButton::Primary) {
            self.yaw -= d.x * 0.01;
            self.pitch = (self.pitch + d.y * 0.01).clamp(-1.5, 1.5);
        }
        if response.hovered() {
            let scroll = ui.input(|i| i.smooth_scroll_delta.y);
            if scroll != 0.0 {
                self.distance = (self.distance * (-scroll * 0.002).exp()).clamp(0.05, 500.0);
            }
        }
    }
}

/// The texture a [`View3d`] draws into: `Rgba8Unorm` storage (what egui samples, sRGB-encoded
/// bytes as egui's own textures hold) written through an `Rgba8UnormSrgb` view, so the
/// renderer's linear output is encoded on the GPU. Registered with egui once; freed on drop.
struct Target {
    _texture: wgpu::Texture,
    srgb_view: wgpu::TextureView,
    /// The plain view bound for [`TextureBlit`]'s copy into egui's pass.
    blit: BlitSource,
    id: egui::TextureId,
    size: (u32, u32),
    egui: std::sync::Arc<egui::mutex::RwLock<eframe::egui_wgpu::Renderer>>,
}

impl Target {
    /// The texture, the view the renderer writes and the view egui samples.
    fn textures(
        gfx: &Gfx,
        (width, height): (u32, u32),
    ) -> (wgpu::Texture, wgpu::TextureView, wgpu::TextureView) {
        let texture = gfx.gpu.device.create_texture(&wgpu::TextureDescriptor {
            label: Some("cgar view"),
            size: wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::Rgba8Unorm,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::TEXTURE_BINDING,
            view_formats: if gfx.srgb_views {
                &[wgpu::TextureFormat::Rgba8UnormSrgb]
            } else {
                &[]
            },
        });
        let plain_view = texture.create_view(&Default::default());
        // without view formats (WebGL2) the renderer encodes sRGB into the plain texture
        let srgb_view = if gfx.srgb_views {
            texture.create_view(&wgpu::TextureViewDescriptor {
                format: Some(wgpu::TextureFormat::Rgba8UnormSrgb),
                ..Default::default()
            })
        } else {
            plain_view.clone()
        };
        (texture, srgb_view, plain_view)
    }

    fn new(gfx: &Gfx, size: (u32, u32)) -> Self {
        let (texture, srgb_view, plain_view) = Self::textures(gfx, size);
        let id = gfx.egui.write().register_native_texture(
            &gfx.gpu.device,
            &plain_view,
            wgpu::FilterMode::Nearest,
        );
        Self {
            _texture: texture,
            srgb_view,
            blit: gfx.blit.source(&gfx.gpu.device, &plain_view, size),
            id,
            size,
            egui: gfx.egui.clone(),
        }
    }

    /// A texture of the new size under the same egui id (the old one is dropped).
    fn resize(&mut self, gfx: &Gfx, size: (u32, u32)) {
        let (texture, srgb_view, plain_view) = Self::textures(gfx, size);
        gfx.egui.write().update_egui_texture_from_wgpu_texture(
            &gfx.gpu.device,
            &plain_view,
            wgpu::FilterMode::Nearest,
            self.id,
        );
        self.blit = gfx.blit.source(&gfx.gpu.device, &plain_view, size);
        (self._texture, self.srgb_view, self.size) = (texture, srgb_view, size);
    }
}

impl Drop for Target {
    fn drop(&mut self) {
        self.egui.write().free_texture(&self.id);
    }
}

/// One 3D view: the texture it draws into on eframe's device and the time its last frame took.
/// A frame whose inputs equal the last one's (camera, lights, background, the meshes' contents,
/// materials and textures, the overlay) is not drawn again: egui shows the texture as it is, so a
/// still view costs the GPU nothing.
#[derive(Default)]
pub struct View3d {
    target: Option<Target>,
    last_key: Option<u64>,
    /// How the texture reaches the window.
    pub composite: Composite,
    /// Milliseconds the last drawn frame took to record and submit.
    pub last_ms: f32,
    /// Frames drawn into the texture so far (skipped frames not counted).
    pub draws: u64,
}

/// How [`View3d::show`] puts the view's texture on screen.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Composite {
    /// An opaque view is copied into egui's pass texel for texel ([`TextureBlit`]): lavapipe
    /// spent more compositing the view as an egui image (sampled and blended over every pixel
    /// of it) than drawing the scene, 15–20 ms of a 55 ms cloth frame at 720p. The default; a
    /// view with a translucent background is shown as an image all the same.
    #[default]
    Copy,
    /// As an egui image: what the copy must look like (a test compares the two).
    Image,
}

/// egui's paint callback of a [`Composite::Copy`] view: the copy, in egui's own pass.
struct PaintView {
    blit: TextureBlit,
    source: BlitSource,
}

impl eframe::egui_wgpu::CallbackTrait for PaintView {
    fn paint(
        &self,
        _info: egui::PaintCallbackInfo,
        render_pass: &mut wgpu::RenderPass<'static>,
        _resources: &eframe::egui_wgpu::CallbackResources,
    ) {
        self.blit.draw(render_pass, &self.source);
    }
}

/// What [`View3d::show`] hands back: the response (for clicks and drags) and the pipeline it
/// drew with (for picking: pixel = (pointer − rect.min) · pixels_per_point).
pub struct Shown {
    /// The image's response.
    pub response: egui::Response,
    /// The pipeline of the frame.
    pub pipeline: Option<GpuPipeline>,
    /// Points → pixels.
    pub pixels_per_point: f32,
}

impl Shown {
    /// The pixel under the pointer, if it is over the view.
    pub fn hover_pixel(&self) -> Option<Vec2> {
        let p = self
            .response
            .hover_pos()
            .or(self.response.interact_pointer_pos())?;
        let r = self.response.rect;
        Some(Vec2::new(p.x - r.min.x, p.y - r.min.y) * self.pixels_per_point)
    }
}

/// How a 3D view looks at its scene.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ViewCamera {
    /// A look-at camera (eye, target, up, field of view); its projection follows the view's
    /// size.
    LookAt(GpuCamera),
    /// Matrices given outright, e.g. a view matrix from camera tracking and the projection of
    /// the tracked camera's intrinsics (the view must have that camera's aspect ratio).
    Tracked {
        /// The view matrix V (GPU convention).
        camera_from_world: glam::Mat4,
        /// The projection.
        clip_from_camera: glam::Mat4,
    },
}

impl From<GpuCamera> for ViewCamera {
    fn from(c: GpuCamera) -> Self {
        Self::LookAt(c)
    }
}

impl ViewCamera {
    fn pipeline(&self, width: u32, height: u32) -> Result<GpuPipeline, AppError> {
        match self {
            Self::LookAt(c) => GpuPipeline::new(c, width, height).map_err(AppError::from),
            Self::Tracked {
                camera_from_world,
                clip_from_camera,
            } => Ok(GpuPipeline {
                camera_from_world: *camera_from_world,
                clip_from_camera: *clip_from_camera,
                width,
                height,
            }),
        }
    }
}

/// Everything one frame of a 3D view needs: cgar-render's [`Frame`] with the camera still to
/// be fitted to the view's size ([`Frame3d::at_size`]).
pub struct Frame3d<'a> {
    /// The camera.
    pub camera: ViewCamera,
    /// The lights (directional and point lights).
    pub lights: Lights<'a>,
    /// Linear RGBA background.
    pub background: Vec4,
    /// The meshes.
    pub items: &'a [DrawItem<'a>],
    /// Lines and billboards.
    pub overlay: Overlay<'a>,
    /// Per pixel, Gouraud or flat.
    pub shading: ShadingModel,
    /// A camera image behind the meshes (see cgar-render's `Backdrop`).
    pub backdrop: Option<&'a cgar_render::renderer::Backdrop>,
}

impl<'a> Frame3d<'a> {
    /// The renderer's frame at `w × h` pixels: the camera's pipeline for that size.
    pub fn at_size(&self, w: u32, h: u32) -> Result<Frame<'a>, AppError> {
        Ok(Frame {
            pipeline: self.camera.pipeline(w, h)?,
            lights: self.lights,
            background: self.background,
            items: self.items,
            overlay: self.overlay,
            shading: self.shading,
            backdrop: self.backdrop,
        })
    }
}

impl View3d {
    /// Draws `frame` at the size `size` (points) straight into this view's texture on eframe's
    /// device and shows it; nothing is read back. A failure (a degenerate camera, a view
    /// beyond the device's limits, a lost device) is shown in place of the image.
    pub fn show(
        &mut self,
        ui: &mut egui::Ui,
        gfx: &Gfx,
        size: egui::Vec2,
        frame: Frame3d<'_>,
    ) -> Shown {
        let ppp = ui.pixels_per_point();
        let w = ((size.x * ppp) as u32).max(1);
        let h = ((size.y * ppp) as u32).max(1);
        // whole pixels: the texture covers its rect texel for pixel, never resampled
        let size = egui::vec2(w as f32, h as f32) / ppp;
        let opaque = frame.background.w >= 1.0;
        match self.draw(gfx, (w, h), frame) {
            Ok((id, pipe)) => {
                let response = match (&self.target, opaque && self.composite == Composite::Copy) {
                    (Some(target), true) => {
                        let (rect, response) =
                            ui.allocate_exact_size(size, egui::Sense::click_and_drag());
                        let origin = (rect.min.to_vec2() * ppp).round();
                        target
                            .blit
                            .place(&gfx.gpu.queue, [origin.x as i32, origin.y as i32]);
                        ui.painter()
                            .add(eframe::egui_wgpu::Callback::new_paint_callback(
                                rect,
                                PaintView {
                                    blit: gfx.blit.clone(),
                                    source: target.blit.clone(),
                                },
                            ));
                        response
                    }
                    _ => ui.add(
                        egui::Image::from_texture(egui::load::SizedTexture::new(id, size))
                            .sense(egui::Sense::click_and_drag()),
                    ),
                };
                Shown {
                    response,
                    pipeline: Some(pipe),
                    pixels_per_point: ppp,
                }
            }
            Err(e) => Shown {
                response: ui.colored_label(egui::Color32::LIGHT_RED, format!("render failed: {e}")),
                pipeline: None,
                pixels_per_point: ppp,
            },
        }
    }

    /// Draws `frame` at `w × h` pixels into this view's texture (unless it equals the last
    /// frame) and returns the texture for egui with the pipeline it drew with — for a caller
    /// that paints it itself, e.g. over a camera image.
    pub fn draw(
        &mut self,
        gfx: &Gfx,
        (w, h): (u32, u32),
        frame: Frame3d<'_>,
    ) -> Result<(egui::TextureId, GpuPipeline), AppError> {
        let started = web_time::Instant::now();
        let frame = frame.at_size(w, h)?;
        let pipe = frame.pipeline;
        let limit = gfx.gpu.device.limits().max_texture_dimension_2d;
        if w > limit || h > limit {
            return Err(AppError::Gpu(format!(
                "a {w}×{h} view exceeds the GPU's limit of {limit}"
            )));
        }
        let key = frame.content_key();
        let target = match &mut self.target {
            Some(t) => {
                if t.size != (w, h) {
                    t.resize(gfx, (w, h));
                    self.last_key = None;
                }
                t
            }
            None => self.target.insert(Target::new(gfx, (w, h))),
        };
        if key.is_some() && key == self.last_key {
            return Ok((target.id, pipe));
        }
        self.last_key = None;
        self.draws += 1;
        gfx.renderer
            .render_into(&gfx.gpu, &target.srgb_view, &frame)?;
        self.last_key = key;
        self.last_ms = started.elapsed().as_secs_f32() * 1e3;
        Ok((target.id, pipe))
    }
}

/// What a drag on a [`Viewport3d`] does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Orbit {
    /// The camera follows: drag orbits, right/shift-drag pans, scroll zooms. The default.
    #[default]
    Follow,
    /// The scene decides (it drags its own objects) and calls [`OrbitCamera::handle`] itself
    /// when the camera should move.
    Manual,
}

/// What a [`Viewport3d`] draws: meshes, lines and billboards under its lights, and what a
/// drag does.
pub struct Content<'a> {
    /// The lights. Default [`default_light`], no point lights.
    pub lights: Lights<'a>,
    /// The meshes.
    pub items: &'a [DrawItem<'a>],
    /// Lines and billboards.
    pub overlay: Overlay<'a>,
    /// What a drag does. Default [`Orbit::Follow`].
    pub orbit: Orbit,
    /// The view's size in points, the hint's line included; `None` (the default) fills the
    /// space left in the `Ui`.
    pub size: Option<egui::Vec2>,
    /// Per pixel (the default), Gouraud or flat.
    pub shading: ShadingModel,
}

impl<'a> Content<'a> {
    /// `items` under the standard light, no overlay.
    pub fn new(items: &'a [DrawItem<'a>]) -> Self {
        Self {
            lights: Lights::directional(default_light()),
            items,
            overlay: Overlay::default(),
            orbit: Orbit::Follow,
            size: None,
            shading: ShadingModel::PerPixel,
        }
    }

    /// Shaded per pixel, per vertex or per face.
    pub fn with_shading(mut self, shading: ShadingModel) -> Self {
        self.shading = shading;
        self
    }

    /// At this size (points) instead of the space left.
    pub fn with_size(mut self, size: egui::Vec2) -> Self {
        self.size = Some(size);
        self
    }

    /// With drags left to the scene ([`Orbit::Manual`]) or to the camera.
    pub fn with_orbit(mut self, orbit: Orbit) -> Self {
        self.orbit = orbit;
        self
    }

    /// With this overlay.
    pub fn with_overlay(mut self, overlay: Overlay<'a>) -> Self {
        self.overlay = overlay;
        self
    }

    /// Under this directional light.
    pub fn with_light(mut self, light: DirectionalLight) -> Self {
        self.lights.directional = light;
        self
    }

    /// With these point lights (at most [`cgar_render::renderer::MAX_POINT_LIGHTS`]).
    pub fn with_point_lights(mut self, points: &'a [cgar_render::renderer::PointLight]) -> Self {
        self.lights.points = points;
        self
    }
}

/// A 3D view with its orbit camera: the block every 3D scene shares — a hint line with a
/// "Reset view" button, the view, and the mouse driving the camera (drag: orbit, right- or
/// shift-drag: pan, scroll: zoom).
pub struct Viewport3d {
    /// The orbit camera.
    pub camera: OrbitCamera,
    /// The view's texture.
    pub view: View3d,
}

impl Viewport3d {
    /// A viewport looking from `camera`.
    pub fn new(camera: OrbitCamera) -> Self {
        Self {
            camera,
            view: View3d::default(),
        }
    }

    /// The hint and reset button, then the view filling `content.size` (points, less the
    /// hint's line; by default the space left) drawn with this viewport's camera on the
    /// standard background; a drag does what `content.orbit` says.
    pub fn show(&mut self, ui: &mut egui::Ui, gfx: &Gfx, content: Content<'_>) -> Shown {
        let size = content.size.unwrap_or_else(|| ui.available_size());
        ui.horizontal(|ui| {
            if ui
                .small_button("Reset view")
                .on_hover_text("the orbit camera back to where it started")
                .clicked()
            {
                self.camera.reset();
            }
            ui.small("drag: orbit · right/shift-drag: pan · scroll: zoom");
        });
        let size = egui::vec2(size.x, (size.y - 24.0).max(16.0));
        let shown = self.view.show(
            ui,
            gfx,
            size,
            Frame3d {
                camera: self.camera.gpu_camera().into(),
                lights: content.lights,
                background: BACKGROUND,
                items: content.items,
                overlay: content.overlay,
                shading: content.shading,
                backdrop: None,
            },
        );
        if content.orbit == Orbit::Follow {
            self.camera.handle(ui, &shown.response);
        }
        shown
    }
}

/// Shows an RGBA image (e.g. an AR frame) in a texture slot.
pub fn show_image(
    ui: &mut egui::Ui,
    slot: &mut Option<egui::TextureHandle>,
    name: &str,
    img: &image::RgbaImage,
    size: egui::Vec2,
) -> egui::Response {
    let color = egui::ColorImage::from_rgba_unmultiplied(
        [img.width() as usize, img.height() as usize],
        img.as_raw(),
    );
    match slot {
        Some(t) => t.set(color, egui::TextureOptions::LINEAR),
        None => {
            *slot = Some(
                ui.ctx()
                    .load_texture(name, color, egui::TextureOptions::LINEAR),
            )
        }
    }
    match slot {
        Some(t) => ui.add(egui::Image::new(&*t).fit_to_exact_size(size)),
        None => ui.label(""),
    }
}

/// The standard light of the 3D scenes.
pub fn default_light() -> DirectionalLight {
    DirectionalLight {
        direction: Vec3::new(-0.4, -1.0, -0.5).normalize(),
        ambient: 0.25,
        ..Default::default()
    }
}

/// The standard background (linear RGBA).
pub const BACKGROUND: Vec4 = Vec4::new(0.06, 0.07, 0.09, 1.0);

#[cfg(test)]
mod tests {
    use super::*;
    use egui_kittest::kittest::Queryable;

    /// A view that cannot be drawn — wider than the device allows — shows why in its place;
    /// the next frame at a drawable size works again on the same texture slot.
    #[test]
    fn a_view_that_cannot_be_drawn_says_why_and_the_next_one_works() {
        if cgar_render::gpu::gpu_or_skip("a_view_that_cannot_be_drawn_says_why").is_none() {
            return;
        }
        struct Probe {
            gfx: Option<Gfx>,
            view: View3d,
            size: egui::Vec2,
            drawn: Option<bool>,
        }
        impl eframe::App for Probe {
            fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
                egui::CentralPanel::default().show(ui, |ui| {
                    if let Some(gfx) = &self.gfx {
                        let shown = self.view.show(
                            ui,
                            gfx,
                            self.size,
                            Frame3d {
                                camera: OrbitCamera::new(Vec3::ZERO, 3.0, 0.0, 0.0)
                                    .gpu_camera()
                                    .into(),
                                lights: Lights::directional(default_light()),
                                background: BACKGROUND,
                                items: &[],
                                overlay: Overlay::default(),
                                shading: ShadingModel::PerPixel,
                                backdrop: None,
                            },
                        );
                        self.drawn = Some(shown.pipeline.is_some());
                    }
                });
            }
        }
        let mut h = egui_kittest::Harness::builder()
            .with_size(egui::vec2(400.0, 300.0))
            .wgpu()
            .build_eframe(|cc| {
                crate::fonts::install(&cc.egui_ctx);
                Probe {
                    gfx: cc
                        .wgpu_render_state
                        .as_ref()
                        .and_then(|rs| Gfx::new(rs).ok()),
                    view: View3d::default(),
                    size: egui::vec2(100_000.0, 50.0),
                    drawn: None,
                }
            });
        h.run_steps(2);
        assert_eq!(h.state().drawn, Some(false));
        assert!(
            h.query_by_label_contains("exceeds the GPU's limit")
                .is_some(),
            "no message in the view"
        );
        h.state_mut().size = egui::vec2(200.0, 150.0);
        h.run_steps(2);
        assert_eq!(h.state().drawn, Some(true));
        assert!(h.query_by_label_contains("render failed").is_none());
        assert_eq!(h.state().gfx.as_ref().map(Gfx::readbacks), Some(0));
    }

    /// A still view is drawn once; a moved camera or a rewritten mesh draws it again.
    #[test]
    fn a_still_view_is_drawn_once() {
        if cgar_render::gpu::gpu_or_skip("a_still_view_is_drawn_once").is_none() {
            return;
        }
        struct Still {
            gfx: Option<Gfx>,
            cube: Option<cgar_render::renderer::GpuMesh>,
            view: View3d,
            distance: f32,
        }
        impl eframe::App for Still {
            fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
                egui::CentralPanel::default().show(ui, |ui| {
                    let (Some(gfx), Some(cube)) = (&self.gfx, &self.cube) else {
                        return;
                    };
                    let items = [DrawItem {
                        mesh: cube,
                        world_from_object: glam::Mat4::IDENTITY,
                        material: Default::default(),
                        texture: None,
                    }];
                    self.view.show(
                        ui,
                        gfx,
                        egui::vec2(120.0, 90.0),
                        Frame3d {
                            camera: OrbitCamera::new(Vec3::ZERO, self.distance, 0.3, 0.2)
                                .gpu_camera()
                                .into(),
                            lights: Lights::directional(default_light()),
                            background: BACKGROUND,
                            items: &items,
                            overlay: Overlay::default(),
                            shading: ShadingModel::PerPixel,
                            backdrop: None,
                        },
                    );
                });
            }
        }
        let mut h = egui_kittest::Harness::builder()
            .with_size(egui::vec2(200.0, 150.0))
            .wgpu()
            .build_eframe(|cc| {
                let gfx = cc
                    .wgpu_render_state
                    .as_ref()
                    .and_then(|rs| Gfx::new(rs).ok());
                let cube = gfx.as_ref().and_then(|g| {
                    cgar_render::renderer::GpuMesh::upload(
                        &g.gpu,
                        &cgar_render::mesh::Mesh::cube(0.5),
                    )
                    .ok()
                });
                Still {
                    gfx,
                    cube,
                    view: View3d::default(),
                    distance: 3.0,
                }
            });
        h.run_steps(4);
        assert_eq!(h.state().view.draws, 1);
        h.state_mut().distance = 4.0;
        h.run_steps(3);
        assert_eq!(h.state().view.draws, 2);
        let state = h.state_mut();
        if let (Some(gfx), Some(cube)) = (&state.gfx, &state.cube) {
            cube.update(&gfx.gpu, &cgar_render::mesh::Mesh::cube(0.7))
                .unwrap();
        }
        h.run_steps(3);
        assert_eq!(h.state().view.draws, 3);
    }

    /// The copy into egui's pass puts the same pixels on screen as egui's image of the
    /// texture (the oracle: egui's own textured quad) — below a label, so the view does not
    /// start at the window's corner, at 1 and 2 pixels per point; and the cube is there.
    #[test]
    fn the_copied_view_looks_like_egui_s_image_of_it() {
        if cgar_render::gpu::gpu_or_skip("the_copied_view_looks_like_egui_s_image_of_it").is_none()
        {
            return;
        }
        struct Probe {
            gfx: Option<Gfx>,
            cube: Option<cgar_render::renderer::GpuMesh>,
            view: View3d,
        }
        impl eframe::App for Probe {
            fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
                egui::CentralPanel::default().show(ui, |ui| {
                    ui.label("a line above the view");
                    let (Some(gfx), Some(cube)) = (&self.gfx, &self.cube) else {
                        return;
                    };
                    let items = [DrawItem {
                        mesh: cube,
                        world_from_object: glam::Mat4::from_rotation_y(0.4),
                        material: Default::default(),
                        texture: None,
                    }];
                    self.view.show(
                        ui,
                        gfx,
                        egui::vec2(150.5, 90.25),
                        Frame3d {
                            camera: OrbitCamera::new(Vec3::ZERO, 2.5, 0.3, 0.2)
                                .gpu_camera()
                                .into(),
                            lights: Lights::directional(default_light()),
                            background: BACKGROUND,
                            items: &items,
                            overlay: Overlay::default(),
                            shading: ShadingModel::PerPixel,
                            backdrop: None,
                        },
                    );
                });
            }
        }
        for ppp in [1.0, 2.0] {
            let shot = |composite| {
                let mut h = egui_kittest::Harness::builder()
                    .with_size(egui::vec2(220.0, 150.0))
                    .with_pixels_per_point(ppp)
                    .wgpu()
                    .build_eframe(|cc| {
                        crate::fonts::install(&cc.egui_ctx);
                        let gfx = cc
                            .wgpu_render_state
                            .as_ref()
                            .and_then(|rs| Gfx::new(rs).ok());
                        let cube = gfx.as_ref().and_then(|g| {
                            cgar_render::renderer::GpuMesh::upload(
                                &g.gpu,
                                &cgar_render::mesh::Mesh::cube(0.6),
                            )
                            .ok()
                        });
                        Probe {
                            gfx,
                            cube,
                            view: View3d {
                                composite,
                                ..View3d::default()
                            },
                        }
                    });
                h.run_steps(3);
                h.render().unwrap_or_else(|e| panic!("{e}"))
            };
            let (copied, image) = (shot(Composite::Copy), shot(Composite::Image));
            assert_eq!(copied.dimensions(), image.dimensions());
            let differ = copied
                .pixels()
                .zip(image.pixels())
                .filter(|(a, b)| a != b)
                .count();
            assert_eq!(differ, 0, "{differ} pixels differ at {ppp} px/pt");
            // the lit cube: pixels far from the background's colour
            let bg = cgar_render::color::srgb8_from_linear(BACKGROUND);
            let lit = copied
                .pixels()
                .filter(|p| (0..3).any(|c| p.0[c].abs_diff(bg[c]) > 60))
                .count();
            assert!(lit > 500, "only {lit} lit pixels at {ppp} px/pt");
        }
    }

    #[test]
    fn orbit_camera_keeps_its_distance_and_resets() {
        let mut c = OrbitCamera::new(Vec3::new(1.0, 0.0, 0.0), 3.0, 0.3, 0.4);
        assert!(((c.eye() - c.target).length() - 3.0).abs() < 1e-5);
        c.yaw = 2.0;
        c.distance = 10.0;
        c.reset();
        assert_eq!((c.yaw, c.distance), (0.3, 3.0));
        let g = c.gpu_camera();
        assert!(g.near > 0.0 && g.far > g.near);
    }

    /// The mouse through egui, by hand: a drag of (50, 20) points turns yaw by −0.5 and pitch
    /// by +0.2 rad; pitch stops at 1.5; a shift-drag pans the target by
    /// distance·0.002·(−right·dx + up·dy) (looking down −z: right = +x, up = +y) and keeps
    /// the angles; a scroll of 100 points multiplies the distance by e^(−0.2).
    #[test]
    fn orbit_camera_follows_the_mouse_by_hand() {
        use egui::{Event, Modifiers, PointerButton, Pos2, Vec2 as EVec2};
        let mut h = egui_kittest::Harness::builder()
            .with_size(egui::vec2(400.0, 300.0))
            .build_ui_state(
                |ui, cam: &mut OrbitCamera| {
                    let r =
                        ui.allocate_response(ui.available_size(), egui::Sense::click_and_drag());
                    cam.handle(ui, &r);
                },
                OrbitCamera::new(Vec3::ZERO, 4.0, 0.0, 0.0),
            );
        let press = |h: &mut egui_kittest::Harness<'_, OrbitCamera>, pos: Pos2, pressed| {
            let modifiers = h.ctx.input(|i| i.modifiers);
            h.event(Event::PointerButton {
                pos,
                button: PointerButton::Primary,
                pressed,
                modifiers,
            });
            h.step();
        };
        let to = |h: &mut egui_kittest::Harness<'_, OrbitCamera>, pos: Pos2| {
            h.hover_at(pos);
            h.step();
        };
        // start a drag (past egui's click threshold), then one measured move
        let drag = |h: &mut egui_kittest::Harness<'_, OrbitCamera>, delta: EVec2| {
            let start = Pos2::new(150.0, 150.0);
            to(h, start);
            press(h, start, true);
            to(h, start + EVec2::new(0.0, 10.0));
            let before = *h.state();
            to(h, start + EVec2::new(0.0, 10.0) + delta);
            let after = *h.state();
            press(h, start + EVec2::new(0.0, 10.0) + delta, false);
            (before, after)
        };
        let (a, b) = drag(&mut h, EVec2::new(50.0, 20.0));
        assert!(a.pitch > 0.0, "the threshold move already orbits: {a:?}");
        assert!((b.yaw - (a.yaw - 0.5)).abs() < 1e-6, "{a:?} -> {b:?}");
        assert!((b.pitch - (a.pitch + 0.2)).abs() < 1e-6, "{a:?} -> {b:?}");
        assert_eq!((b.target, b.distance), (Vec3::ZERO, 4.0));
        let (_, b) = drag(&mut h, EVec2::new(0.0, 200.0));
        assert_eq!(b.pitch, 1.5, "pitch is clamped");

        h.state_mut().reset();
        h.event(Event::ModifiersChanged(Modifiers::SHIFT));
        let (a, b) = drag(&mut h, EVec2::new(50.0, 20.0));
        h.event(Event::ModifiersChanged(Modifiers::NONE));
        assert_eq!(
            (b.yaw, b.pitch, b.distance),
            (0.0, 0.0, 4.0),
            "a pan keeps the angles"
        );
        let k = 4.0 * 0.002;
        let want = a.target + Vec3::new(-50.0 * k, 20.0 * k, 0.0);
        assert!(
            (b.target - want).length() < 1e-6,
            "{:?} vs {want}",
            b.target
        );
        assert!(
            a.target.y > 0.0,
            "the threshold move already pans up: {a:?}"
        );

        h.state_mut().reset();
        to(&mut h, Pos2::new(150.0, 150.0));
        h.event(Event::MouseWheel {
            unit: egui::MouseWheelUnit::Point,
            delta: EVec2::new(0.0, 100.0),
            phase: egui::TouchPhase::Move,
            source: egui::MouseWheelSource::Wheel,
            modifiers: Modifiers::NONE,
        });
        // egui spreads a wheel step over frames; their product is e^(−0.002·100)
        for _ in 0..120 {
            h.step();
        }
        let d = h.state().distance;
        assert!((d - 4.0 * (-0.2f32).exp()).abs() < 1e-3, "distance {d}");
        assert_eq!(h.state().target, Vec3::ZERO);
    }
}
