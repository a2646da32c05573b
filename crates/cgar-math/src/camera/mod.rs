//! The camera pipeline (Skript 3.2): from object coordinates to pixels, twice.
//!
//! - [`lecture`]: the lecture's pipeline exactly, every stage inspectable — model matrix M,
//!   view matrix V from eye/ref/up with z = normalize(ref − eye), x = normalize(up × z),
//!   y = z × x (camera looks along **+z**, its x axis points to the viewer's *left*), central
//!   projection P(z₀), perspective division, the linear unit-cube depth map, intrinsics K and
//!   pixels with the origin at the **lower left**.
//! - [`gpu`]: the pipeline the renderer uses — right-handed look-at (camera looks down **−z**,
//!   x right, y up), a perspective matrix with WebGPU depth 0..1, and pixels with the origin at
//!   the **top left** like images in memory.
//!
//! For the same eye, reference point, up vector and field of view the two agree up to a mirror
//! in both image axes (decisions 1 and 3 of [`crate::lecture_notes`]): `lecture_pixel = (width − x, height − y)` of the GPU
//! pixel. Equivalently the lecture's camera frame is the GPU's with x and z negated; the test
//! `lecture_and_gpu_pixels_are_mirrored` pins this down.
//!
//! The lecture pipeline computes in `f64` (it is the one students inspect stage by stage); the
//! GPU pipeline in `f32`, as the GPU does.
//!
//! [`batch`] pushes whole slices of points through either pipeline; [`bridge`] builds the GPU
//! camera that sees what a lecture camera sees ([`GpuPipeline::from_lecture`]).

pub mod batch;
pub mod bridge;
pub mod gpu;
pub mod intrinsics;
pub mod lecture;

pub use batch::{BatchReport, PixelProjection};
pub use gpu::{GpuCamera, GpuPipeline};
pub use intrinsics::Intrinsics;
pub use lecture::{LectureCamera, LecturePipeline, Trace};

use glam::DVec3;

use crate::error::{MathError, Result};

/// Validates eye, reference point and up vector shared by both camera conventions and returns
/// the unit viewing direction and the unit side vector normalize(up × view).
pub(crate) fn camera_axes(eye: DVec3, reference: DVec3, up: DVec3) -> Result<(DVec3, DVec3)> {
    if !(eye.is_finite() && reference.is_finite() && up.is_finite()) {
        return Err(MathError::NonFinite {
            what: "camera eye/reference/up",
        });
    }
    let d = reference - eye;
    let dl = d.length();
    if dl <= f64::EPSILON * 64.0 * eye.abs().max_element().max(1.0) {
        return Err(MathError::DegenerateCamera(
            "eye and reference point coincide",
        ));
    }
    let view = d / dl;
    let ul = up.length();
    if ul <= f64::EPSILON * 64.0 {
        return Err(MathError::DegenerateCamera("up vector has zero length"));
    }
    let side = up.cross(view);
    let sl = side.length();
    // |up × view| = |up| sin(angle): parallel within ~1e-4 rad is degenerate.
    if sl <= 1e-4 * ul {
        return Err(MathError::DegenerateCamera(
            "up vector is parallel to the viewing direction",
        ));
    }
    Ok((view, side / sl))
}
