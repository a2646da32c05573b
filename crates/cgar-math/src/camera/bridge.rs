//! From the lecture's camera to the GPU's: the same eye, viewing direction, up axis and field
//! of view, so that the GPU pipeline renders what the lecture pipeline traces — mirrored in
//! both image axes, `gpu_pixel = (width − x, height − y)` of the lecture pixel (decision 1 of
//! [`crate::lecture_notes`]).
//!
//! ```
//! use glam::{DMat4, DVec3};
//! use cgar_math::camera::{GpuPipeline, Intrinsics, LectureCamera, LecturePipeline};
//! // the running example of Skript 3.2
//! let cam = LectureCamera::look_at(DVec3::new(2.0, 3.0, 0.0), DVec3::new(5.0, 2.0, 0.0), DVec3::Z)?;
//! let lecture = LecturePipeline::new(cam, 1.0, Intrinsics::from_fovx(1024, 768, 60f64.to_radians())?)?;
//! let gpu = GpuPipeline::from_lecture(&lecture, 100.0)?;
//! let p = DVec3::new(5.5, 2.5, 0.5);
//! let traced = lecture.trace(DMat4::IDENTITY, p)?;
//! let projected = gpu.project(p.as_vec3())?;
//! assert!((projected.pixel.as_dvec2() - traced.gpu_pixel).length() < 1e-3);
//! # Ok::<(), cgar_math::MathError>(())
//! ```

use super::gpu::{GpuCamera, GpuPipeline};
use super::lecture::LecturePipeline;
use crate::error::{MathError, Result};

impl GpuCamera {
    /// The GPU camera that sees what `lecture` sees: eye = the lecture's eye, target one unit
    /// along its viewing axis z, up = its y axis, fovy from its intrinsics, near = its image
    /// plane z₀, and `far` (the lecture's pipeline has no far plane). Fails for `far ≤ z₀` or a
    /// non-finite `far`.
    pub fn from_lecture(lecture: &LecturePipeline, far: f32) -> Result<Self> {
        let near = lecture.z0 as f32;
        if !far.is_finite() || far <= near {
            return Err(MathError::InvalidParameter {
                name: "far",
                value: far as f64,
                reason: "must be finite and beyond the image plane z0",
            });
        }
        let cam = &lecture.camera;
        let eye = cam.eye.as_vec3();
        Ok(Self {
            eye,
            target: eye + cam.z.as_vec3(),
            up: cam.y.as_vec3(),
            fovy: lecture.intrinsics.fovy() as f32,
            near,
            far,
        })
    }
}

impl GpuPipeline {
    /// The GPU pipeline of [`GpuCamera::from_lecture`] at the lecture's resolution.
    pub fn from_lecture(lecture: &LecturePipeline, far: f32) -> Result<Self> {
        let camera = GpuCamera::from_lecture(lecture, far)?;
        Self::new(&camera, lecture.intrinsics.width, lecture.intrinsics.height)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::{Intrinsics, LectureCamera};
    use glam::{DMat4, DVec3};
    use proptest::prelude::*;

    proptest! {
        /// For random cameras and points in front of them, the GPU pixel is the lecture pixel
        /// mirrored in both axes; the lecture's own `gpu_pixel` field says the same.
        #[test]
        fn gpu_pipeline_from_lecture_mirrors_the_pixel(
            eye in prop::array::uniform3(-5.0f64..5.0),
            dir in prop::array::uniform3(-1.0f64..1.0),
            fovx_deg in 20.0f64..120.0,
            offset in prop::array::uniform3(-0.3f64..0.3),
            depth in 1.5f64..20.0,
        ) {
            let eye = DVec3::from(eye);
            let dir = DVec3::from(dir);
            prop_assume!(dir.length() > 0.2);
            prop_assume!(dir.normalize().cross(DVec3::Y).length() > 0.2);
            let cam = LectureCamera::look_at(eye, eye + dir, DVec3::Y).unwrap();
            let k = Intrinsics::from_fovx(640, 480, fovx_deg.to_radians()).unwrap();
            let lecture = LecturePipeline::new(cam, 1.0, k).unwrap();
            let gpu_cam = GpuCamera::from_lecture(&lecture, 100.0).unwrap();
            prop_assert!(((gpu_cam.target - gpu_cam.eye).normalize().as_dvec3() - cam.z).length() < 1e-5);
            let gpu = GpuPipeline::from_lecture(&lecture, 100.0).unwrap();
            // a point in front of the camera, inside or near the view
            let p = eye + cam.z * depth + (cam.x * offset[0] + cam.y * offset[1]) * depth;
            let t = lecture.trace(DMat4::IDENTITY, p).unwrap();
            let g = gpu.project(p.as_vec3()).unwrap();
            let mirrored = glam::DVec2::new(640.0 - t.pixel.x, 480.0 - t.pixel.y);
            let tol = 2e-3 * (1.0 + p.length());
            prop_assert!((g.pixel.as_dvec2() - mirrored).length() < tol, "{:?} vs {:?}", g.pixel, mirrored);
            prop_assert!((t.gpu_pixel - mirrored).length() < 1e-9);
        }
    }

    #[test]
    fn a_far_plane_before_the_image_plane_is_an_error() {
        let cam = LectureCamera::look_at(DVec3::ZERO, DVec3::Z, DVec3::Y).unwrap();
        let k = Intrinsics::from_fovx(64, 48, 1.0).unwrap();
        let lecture = LecturePipeline::new(cam, 2.0, k).unwrap();
        for far in [1.0, 2.0, f32::NAN, f32::INFINITY] {
            assert!(GpuCamera::from_lecture(&lecture, far).is_err(), "{far}");
        }
        let g = GpuCamera::from_lecture(&lecture, 50.0).unwrap();
        assert_eq!((g.near, g.far), (2.0, 50.0));
        assert!((g.fovy as f64 - k.fovy()).abs() < 1e-6);
    }
}
