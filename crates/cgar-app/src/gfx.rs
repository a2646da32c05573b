//! The GPU the app draws its 3D views with: eframe's own adapter, device and queue (no second
//! device), cgar-render's renderer on it, and egui's renderer to register the views' textures.

use crate::error::AppError;
use std::sync::Arc;

use cgar_render::blit::TextureBlit;
use cgar_render::gpu::Gpu;
use cgar_render::renderer::Renderer;
use eframe::{egui_wgpu, wgpu};

/// The shared GPU of every 3D scene.
pub struct Gfx {
    /// eframe's adapter, device and queue.
    pub gpu: Gpu,
    /// cgar-render's pipelines on that device, drawing into sRGB views of the views' textures
    /// or, where the device has no such views (WebGL2), into the plain textures themselves.
    pub renderer: Renderer,
    /// Whether textures may have views of another format (WebGPU, Vulkan: yes; WebGL2: no).
    pub srgb_views: bool,
    /// egui's renderer: the 3D views register their textures with it.
    pub(crate) egui: Arc<egui::mutex::RwLock<egui_wgpu::Renderer>>,
    /// Copies an opaque view's texture into egui's pass 1:1 (eframe's pass: the window's
    /// format, one sample, no depth — the defaults the app keeps).
    pub(crate) blit: TextureBlit,
}

impl Gfx {
    /// The renderer on eframe's device, or why there is none.
    pub fn new(state: &egui_wgpu::RenderState) -> Result<Self, AppError> {
        let gpu = Gpu::from_parts(
            state.adapter.clone(),
            state.device.clone(),
            state.queue.clone(),
        );
        // egui samples gamma-encoded Rgba8Unorm textures; the renderer writes an sRGB view of
        // one, or, without view formats, the texture itself with the shaders encoding sRGB
        let srgb_views = state
            .adapter
            .get_downlevel_capabilities()
            .flags
            .contains(wgpu::DownlevelFlags::VIEW_FORMATS);
        let renderer = if srgb_views {
            Renderer::new(&gpu)
        } else {
            Renderer::with_format(&gpu, wgpu::TextureFormat::Rgba8Unorm, 1)
        }?;
        let blit = TextureBlit::new(&gpu.device, state.target_format)?;
        Ok(Self {
            gpu,
            renderer,
            srgb_views,
            egui: state.renderer.clone(),
            blit,
        })
    }

    /// Frames read back from the GPU so far: the interactive views draw into textures egui
    /// shows, so this stays at zero (tested).
    pub fn readbacks(&self) -> usize {
        self.renderer.readback_count()
    }
}
