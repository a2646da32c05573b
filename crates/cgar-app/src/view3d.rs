//! 3D views: cgar-render draws offscreen (the same renderer the tests check on lavapipe), the
//! frame becomes an egui texture, and an orbit camera follows the mouse.

use cgar_math::camera::{GpuCamera, GpuPipeline};
use cgar_render::gpu::Gpu;
use cgar_render::renderer::{DirectionalLight, DrawItem, Overlay, Renderer};
use glam::{Vec2, Vec3, Vec4};

/// The GPU and renderer shared by every 3D scene.
pub struct Render3d {
    /// Adapter, device and queue.
    pub gpu: Gpu,
    /// The offscreen renderer.
    pub renderer: Renderer,
}

impl Render3d {
    /// A GPU and renderer, or the reason there is none (shown in the view instead).
    pub fn new() -> Result<Self, String> {
        let gpu = Gpu::new().map_err(|e| e.to_string())?;
        let renderer = Renderer::new(&gpu).map_err(|e| e.to_string())?;
        Ok(Self { gpu, renderer })
    }
}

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

/// One 3D view: its texture and the time its last frame took.
#[derive(Default)]
pub struct View3d {
    texture: Option<egui::TextureHandle>,
    /// Milliseconds the last render + readback took.
    pub last_ms: f32,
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

/// Everything one frame of a 3D view needs.
pub struct Frame3d<'a> {
    /// The camera.
    pub camera: GpuCamera,
    /// The light.
    pub light: DirectionalLight,
    /// Linear RGBA background.
    pub background: Vec4,
    /// The meshes.
    pub items: &'a [DrawItem<'a>],
    /// Lines and billboards.
    pub overlay: Overlay<'a>,
}

impl View3d {
    /// Renders `frame` at the size `size` (points) and shows it.
    pub fn show(
        &mut self,
        ui: &mut egui::Ui,
        r3d: &Render3d,
        size: egui::Vec2,
        frame: Frame3d<'_>,
    ) -> Shown {
        let ppp = ui.pixels_per_point();
        let w = ((size.x * ppp) as u32).max(1);
        let h = ((size.y * ppp) as u32).max(1);
        let started = std::time::Instant::now();
        let result = GpuPipeline::new(&frame.camera, w, h)
            .map_err(|e| e.to_string())
            .and_then(|pipe| {
                r3d.renderer
                    .render_with(
                        &r3d.gpu,
                        &pipe,
                        frame.camera.eye,
                        &frame.light,
                        frame.background,
                        frame.items,
                        frame.overlay,
                    )
                    .map(|img| (img, pipe))
                    .map_err(|e| e.to_string())
            });
        self.last_ms = started.elapsed().as_secs_f32() * 1e3;
        match result {
            Ok((img, pipe)) => {
                let color = egui::ColorImage::from_rgba_unmultiplied(
                    [img.width() as usize, img.height() as usize],
                    img.as_raw(),
                );
                match &mut self.texture {
                    Some(t) => t.set(color, egui::TextureOptions::LINEAR),
                    None => {
                        self.texture = Some(ui.ctx().load_texture(
                            "view3d",
                            color,
                            egui::TextureOptions::LINEAR,
                        ))
                    }
                }
                let response = match &self.texture {
                    Some(t) => ui.add(
                        egui::Image::new(t)
                            .fit_to_exact_size(size)
                            .sense(egui::Sense::click_and_drag()),
                    ),
                    None => ui.label("no texture"),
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
}
