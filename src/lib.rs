//! # cgar — computer graphics for augmented reality
//!
//! The lecture *Einführung in die Computergrafik für Augmented Reality* as a Rust library.
//! This facade re-exports the workspace's crates:
//!
//! - [`math`] (`cgar-math`): vectors, matrices, homogeneous transforms, coordinate systems, the
//!   lecture's and the GPU's camera pipelines, geometry, curves, tracking. Its crate docs state
//!   the conventions (right-handed, column vectors, column-major, radians, WebGPU depth 0..1).
//! - [`sim`] (`cgar-sim`): simulation and animation (in progress).
//! - [`render`] (`cgar-render`): the wgpu renderer (in progress).
//!
//! ```
//! use cgar::math::glam::DVec3;
//! use cgar::math::camera::{Intrinsics, LectureCamera, LecturePipeline};
//! // The running example of Skript 3.2.
//! let cam = LectureCamera::look_at(DVec3::new(2.0, 3.0, 0.0), DVec3::new(5.0, 2.0, 0.0), DVec3::Z)?;
//! let pipe = LecturePipeline::new(cam, 1.0, Intrinsics::from_fovx(1024, 768, 60f64.to_radians())?)?;
//! let trace = pipe.trace(cgar::math::glam::DMat4::IDENTITY, DVec3::new(5.0, 2.0, 0.0))?;
//! assert!((trace.pixel.x - 512.0).abs() < 1e-9); // the reference point lands in the centre
//! # Ok::<(), cgar::math::MathError>(())
//! ```

#![warn(missing_docs)]

pub use cgar_math as math;
pub use cgar_render as render;
pub use cgar_sim as sim;
