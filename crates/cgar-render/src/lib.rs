//! # cgar-render — the wgpu renderer of cgar
//!
//! wgpu 30 on a real GPU or, headless, on Mesa's lavapipe: adapter selection with a typed
//! error when there is none ([`gpu`]), indexed meshes, procedural shapes and an OBJ writer
//! ([`mesh`]), offscreen rendering of lit, textured triangles with per-pixel Blinn-Phong, lines
//! and billboards read back into an image ([`renderer`], [`overlay`], [`texture`]), OBJ/glTF
//! loading ([`loaders`]), BVH picking ([`picking`]), the AR loop closed on rendered frames
//! ([`ar`]) and golden-image comparison ([`golden`]). Cameras are cgar-math's GPU pipeline
//! (right-handed, WebGPU depth 0..1). Every WGSL file is validated by naga on the CPU
//! ([`shaders`]).
//!
//! Not yet here (see the project's issues): a renderer-level scene graph with point lights and
//! drawing straight into a window surface (the app shows offscreen frames as textures).

#![warn(missing_docs)]

pub mod ar;
pub mod error;
pub mod golden;
pub mod gpu;
pub mod loaders;
pub mod mesh;
pub mod overlay;
pub mod picking;
pub mod renderer;
pub mod scene;
pub mod shaders;
pub mod texture;

pub use cgar_math as math;
pub use error::{RenderError, Result};
