//! # cgar-render — the wgpu renderer of cgar
//!
//! This crate will hold the wgpu 30 renderer (headless and windowed, on real GPUs and on Mesa
//! lavapipe), its WGSL shaders validated by naga, OBJ/glTF loading, textures and BVH picking.
//!
//! It is not implemented yet: today it only re-exports the mathematics it builds on (the GPU
//! camera pipeline it will use is [`cgar_math::camera::gpu`]), so the workspace and the facade
//! crate have their final shape.

#![warn(missing_docs)]

pub use cgar_math as math;
