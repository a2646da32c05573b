//! # cgar-render — the wgpu renderer of cgar
//!
//! wgpu 30 on a real GPU or, headless, on Mesa's lavapipe. Today: adapter selection with a
//! typed error when there is none ([`gpu`]), indexed meshes and procedural shapes ([`mesh`]),
//! and offscreen rendering of lit triangles with per-pixel Blinn-Phong read back into an
//! image ([`renderer`]), using cgar-math's GPU camera pipeline (right-handed, WebGPU depth
//! 0..1). Every WGSL file is validated by naga on the CPU ([`shaders`]).
//!
//! Still to come (see the project's issues): loaders, textures, lines and points, picking,
//! windowed output.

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
pub mod shaders;
pub mod texture;

pub use cgar_math as math;
pub use error::{RenderError, Result};
