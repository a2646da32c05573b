//! The 3D pinhole camera of computer vision (OpenCV's convention), next to the lecture's and
//! the GPU's camera frames.
//!
//! | frame | x | y | z | pixels |
//! |---|---|---|---|---|
//! | **vision** (OpenCV, this module) | right | down | forward (into the scene) | origin at the *centre* of the top-left pixel |
//! | **GPU** ([`crate::camera::gpu`]) | right | up | backward (looks down −z) | origin at the top-left *corner* |
//! | **lecture** ([`crate::camera::lecture`], Skript 3.2.2) | left (for y-up scenes) | up | forward | origin at the lower left |
//!
//! So `p_in_gpu = diag(1, −1, −1) · p_in_vision` and `p_in_lecture = diag(−1, −1, 1) ·
//! p_in_vision`; a vision pixel (u, v) covers the GPU pixel area around (u + ½, v + ½). The
//! intrinsics project p = (x, y, z) with z > 0 to u = f_x x/z + c_x, v = f_y y/z + c_y.

use glam::{DMat3, DMat4, DVec2, DVec3, DVec4, Mat4};

use crate::error::{MathError, Result};

/// `p_in_gpu = GPU_FROM_VISION · p_in_vision` (flip y and z).
pub const GPU_FROM_VISION: DMat3 = DMat3::from_cols(
    DVec3::new(1.0, 0.0, 0.0),
    DVec3::new(0.0, -1.0, 0.0),
    DVec3::new(0.0, 0.0, -1.0),
);

/// `p_in_lecture = LECTURE_FROM_VISION · p_in_vision` (flip x and y).
pub const LECTURE_FROM_VISION: DMat3 = DMat3::from_cols(
    DVec3::new(-1.0, 0.0, 0.0),
    DVec3::new(0.0, -1.0, 0.0),
    DVec3::new(0.0, 0.0, 1.0),
);

/// Pinhole intrinsics K = ((f_x, 0, c_x), (0, f_y, c_y), (0, 0, 1)) in pixels, no skew, no
/// distortion.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct Pinhole {
    /// Focal length along x, pixels (> 0).
    pub fx: f64,
    /// Focal length along y, pixels (> 0).
    pub fy: f64,
    /// Principal point x, pixels.
    pub cx: f64,
    /// Principal point y, pixels.
    pub cy: f64,
}

impl Pinhole {
    /// Checked intrinsics: finite, positive focal lengths.
    pub fn new(fx: f64, fy: f64, cx: f64, cy: f64) -> Result<Self> {
        if ![fx, fy, cx, cy].iter().all(|v| v.is_finite()) {
            return Err(MathError::NonFinite { what: "intrinsics" });
        }
        if fx <= 0.0 || fy <= 0.0 {
            return Err(MathError::DegenerateCamera(
                "focal lengths fx, fy must be positive",
            ));
        }
        Ok(Self { fx, fy, cx, cy })
    }

    /// The 3×3 matrix K.
    pub fn matrix(&self) -> DMat3 {
        DMat3::from_cols(
            DVec3::new(self.fx, 0.0, 0.0),
            DVec3::new(0.0, self.fy, 0.0),
            DVec3::new(self.cx, self.cy, 1.0),
        )
    }

    /// The pixel of a point in the vision camera frame; [`MathError::BehindCamera`] for
    /// z ≤ 0.
    pub fn project(&self, p_in_camera: DVec3) -> Result<DVec2> {
        if !p_in_camera.is_finite() {
            return Err(MathError::NonFinite {
                what: "camera point",
            });
        }
        if p_in_camera.z <= 1e-12 {
            return Err(MathError::BehindCamera {
                depth: p_in_camera.z,
            });
        }
        Ok(DVec2::new(
            self.fx * p_in_camera.x / p_in_camera.z + self.cx,
            self.fy * p_in_camera.y / p_in_camera.z + self.cy,
        ))
    }

    /// Normalised image coordinates K⁻¹ (u, v, 1): the direction (x/z, y/z) of the pixel's ray.
    pub fn normalize(&self, pixel: DVec2) -> DVec2 {
        DVec2::new((pixel.x - self.cx) / self.fx, (pixel.y - self.cy) / self.fy)
    }

    /// The WebGPU projection matrix (GPU camera frame → clip, depth 0..1) that renders exactly
    /// what these intrinsics see in a `width`×`height` image: a vision pixel (u, v) lands at
    /// the GPU pixel coordinate (u + ½, v + ½). Use it with
    /// `camera_from_world = GPU_FROM_VISION · vision_camera_from_world`.
    pub fn clip_from_camera_gpu(
        &self,
        width: u32,
        height: u32,
        near: f64,
        far: f64,
    ) -> Result<Mat4> {
        if width == 0 || height == 0 {
            return Err(MathError::DegenerateCamera("viewport has a zero side"));
        }
        if !(near > 0.0 && far > near && far.is_finite()) {
            return Err(MathError::InvalidParameter {
                name: "near/far",
                value: near,
                reason: "need 0 < near < far < ∞",
            });
        }
        let (w, h) = (width as f64, height as f64);
        let r = far / (near - far);
        let m = DMat4::from_cols(
            DVec4::new(2.0 * self.fx / w, 0.0, 0.0, 0.0),
            DVec4::new(0.0, 2.0 * self.fy / h, 0.0, 0.0),
            DVec4::new(
                1.0 - 2.0 * (self.cx + 0.5) / w,
                2.0 * (self.cy + 0.5) / h - 1.0,
                r,
                -1.0,
            ),
            DVec4::new(0.0, 0.0, r * near, 0.0),
        );
        Ok(m.as_mat4())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::GpuPipeline;
    use crate::camera::gpu::GpuCamera;

    #[test]
    fn frames_relate_as_documented() {
        // The GPU camera looks down −z with y up; the vision camera looks down +z with y down.
        let p_vision = DVec3::new(0.2, -0.1, 2.0);
        let p_gpu = GPU_FROM_VISION * p_vision;
        assert_eq!(p_gpu, DVec3::new(0.2, 0.1, -2.0));
        let p_lecture = LECTURE_FROM_VISION * p_vision;
        assert_eq!(p_lecture, DVec3::new(-0.2, 0.1, 2.0));
        assert!((GPU_FROM_VISION.determinant() - 1.0).abs() < 1e-15);
        assert!((LECTURE_FROM_VISION.determinant() - 1.0).abs() < 1e-15);
    }

    #[test]
    fn gpu_projection_matches_the_intrinsics_to_half_a_pixel_shift() {
        let k = Pinhole::new(800.0, 780.0, 321.5, 239.0).unwrap();
        let pipe = GpuPipeline {
            camera_from_world: Mat4::IDENTITY,
            clip_from_camera: k.clip_from_camera_gpu(640, 480, 0.05, 50.0).unwrap(),
            width: 640,
            height: 480,
        };
        for p in [
            DVec3::new(0.0, 0.0, 1.0),
            DVec3::new(0.1, -0.05, 0.6),
            DVec3::new(-0.3, 0.2, 1.7),
        ] {
            let want = k.project(p).unwrap() + DVec2::splat(0.5);
            let got = pipe.project((GPU_FROM_VISION * p).as_vec3()).unwrap();
            assert!(
                (got.pixel.as_dvec2() - want).length() < 2e-3,
                "{:?} vs {want:?}",
                got.pixel
            );
            assert!(got.ndc.z > 0.0 && got.ndc.z < 1.0);
        }
        // the ordinary GPU camera is the special case fx = fy = h/2 / tan(fovy/2), c = centre − ½
        let cam = GpuCamera::default();
        let f = 240.0 / (0.5 * cam.fovy as f64).tan();
        let k = Pinhole::new(f, f, 319.5, 239.5).unwrap();
        let a = k
            .clip_from_camera_gpu(640, 480, cam.near as f64, cam.far as f64)
            .unwrap();
        let b = cam.clip_from_camera(640.0 / 480.0).unwrap();
        assert!(a.abs_diff_eq(b, 1e-5), "{a} vs {b}");
    }

    #[test]
    fn bad_intrinsics_and_points_behind() {
        assert!(Pinhole::new(0.0, 1.0, 0.0, 0.0).is_err());
        assert!(Pinhole::new(f64::NAN, 1.0, 0.0, 0.0).is_err());
        let k = Pinhole::new(1.0, 1.0, 0.0, 0.0).unwrap();
        assert!(matches!(
            k.project(DVec3::new(0.0, 0.0, -1.0)),
            Err(MathError::BehindCamera { .. })
        ));
        assert!(k.clip_from_camera_gpu(0, 1, 0.1, 1.0).is_err());
        assert!(k.clip_from_camera_gpu(1, 1, 1.0, 0.1).is_err());
    }

    /// The clipping planes at their bounds: near = 0 and far = near are refused, just inside
    /// is accepted.
    #[test]
    fn clipping_planes_at_their_bounds() {
        let k = Pinhole::new(500.0, 500.0, 320.0, 240.0).unwrap();
        for (near, far) in [
            (0.0, 1.0),
            (0.5, 0.5),
            (0.1, f64::INFINITY),
            (f64::NAN, 1.0),
        ] {
            assert!(
                matches!(
                    k.clip_from_camera_gpu(640, 480, near, far),
                    Err(MathError::InvalidParameter {
                        name: "near/far",
                        ..
                    })
                ),
                "near {near}, far {far}"
            );
        }
        assert!(k.clip_from_camera_gpu(640, 480, 1e-6, 1e-6 * 1.001).is_ok());
    }
}
