//! # cgar-render — the wgpu renderer of cgar
//!
//! wgpu 30 on a real GPU or, headless, on Mesa's lavapipe: adapter selection with a typed
//! error when there is none ([`gpu`]), indexed meshes, procedural shapes and an OBJ writer
//! ([`mesh`]), lit, textured triangles with per-pixel Blinn-Phong under a directional and up to
//! four point lights, lines and billboards ([`renderer`], [`overlay`], [`texture`]), a scene
//! graph of meshes ([`scene`]), sRGB helpers ([`color`]), OBJ/glTF loading ([`loaders`]), BVH
//! picking ([`picking`]) and the AR loop closed on rendered frames ([`ar`]); golden-image
//! comparison for tests (`golden`) comes with the `test-support` feature. A frame goes to an image read back from the GPU
//! ([`renderer::Renderer::render`]) or into any texture view — a window's surface, a
//! texture an egui app shows — with nothing read back ([`renderer::Renderer::render_into`]);
//! [`blit`] copies such a texture 1:1 into another render pass (an app's own).
//! Cameras are cgar-math's GPU pipeline (right-handed, WebGPU depth 0..1). Every WGSL file is
//! validated by naga on the CPU ([`shaders`]).
//!
//! A model on disk to a PNG, headless:
//!
//! ```no_run
//! use cgar_render::{color, gpu::Gpu, loaders, renderer::Renderer, scene::RenderScene};
//! use cgar_render::math::camera::GpuPipeline;
//! let gpu = Gpu::new()?; // a hardware adapter, else lavapipe; an error says what to install
//! let renderer = Renderer::new(&gpu)?;
//! let scene = RenderScene::from_loaded(&gpu, &loaders::load_model("spot.obj")?)?;
//! let camera = scene.framing_camera(45f32.to_radians())?;
//! let pipeline = GpuPipeline::new(&camera, 800, 600)?;
//! let items = scene.draw_items();
//! let frame = scene.frame(pipeline, &items).with_background(color::linear_from_srgb8([30, 30, 36]));
//! let image = renderer.render(&gpu, &frame)?;
//! image.save("spot.png")?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! (The same, run on a generated mesh, is the example of [`scene`].)
//!
//! On a headless Linux machine every device creation may print
//! `error: XDG_RUNTIME_DIR is invalid or not set in the environment.` to stderr. Mesa's Vulkan
//! driver (lavapipe) prints it while looking for a Wayland compositor, with only the Vulkan
//! backend enabled too; cgar and wgpu are not involved and nothing is wrong. Pointing
//! `XDG_RUNTIME_DIR` at a private folder (`mkdir -m 700 /tmp/xdg && export
//! XDG_RUNTIME_DIR=/tmp/xdg`) silences it.

#![warn(missing_docs)]

pub mod ar;
pub mod blit;
pub mod color;
pub mod error;
#[cfg(any(test, feature = "test-support"))]
pub mod golden;
pub mod gpu;
pub mod loaders;
pub mod marker_sheet;
pub mod mesh;
pub mod overlay;
pub mod picking;
#[cfg(not(target_arch = "wasm32"))]
pub mod rendered_camera;
pub mod renderer;
pub mod scene;
pub mod shaders;
pub mod shading;
pub mod texture;

pub use cgar_math as math;
pub use error::{RenderError, Result};
/// The image crate at the version cgar-render reads and writes (`RgbaImage` frames, textures).
pub use image;
/// wgpu at the version cgar-render draws with (adapters, devices, texture views).
pub use wgpu;

/// The README's examples, run as doc tests so that they stay true.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
