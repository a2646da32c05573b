//! The GPU camera pipeline the renderer uses: right-handed look-at (camera looks down −z,
//! x right, y up), a perspective matrix mapping depth to WebGPU's clip range 0..1 (near ↦ 0,
//! far ↦ 1), and pixels with the origin at the top left, y down.
//!
//! ```
//! use glam::{Vec2, Vec3};
//! use cgar_math::camera::{GpuCamera, GpuPipeline};
//! let cam = GpuCamera { eye: Vec3::new(0.0, 0.0, 5.0), target: Vec3::ZERO, ..GpuCamera::default() };
//! let pipe = GpuPipeline::new(&cam, 640, 480)?;
//! let p = pipe.project(Vec3::ZERO)?;
//! assert!((p.pixel - Vec2::new(320.0, 240.0)).length() < 1e-3);
//! # Ok::<(), cgar_math::MathError>(())
//! ```

use glam::{Mat4, Vec2, Vec3, Vec4};

use super::camera_axes;
use crate::error::{MathError, Result};
use crate::geometry::Ray;
use crate::matrix::CheckedInverse;

/// Camera parameters in the GPU convention.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct GpuCamera {
    /// Eye position in world coordinates. Default (0, 0, 3).
    pub eye: Vec3,
    /// The point looked at. Default the origin.
    pub target: Vec3,
    /// Up direction (need not be unit or orthogonal to the view). Default +y.
    pub up: Vec3,
    /// Vertical field of view in radians, in (0, π). Default 60° (π/3).
    pub fovy: f32,
    /// Near plane distance (> 0). Default 0.1.
    pub near: f32,
    /// Far plane distance (> near). Default 100.
    pub far: f32,
}

impl Default for GpuCamera {
    fn default() -> Self {
        Self {
            eye: Vec3::new(0.0, 0.0, 3.0),
            target: Vec3::ZERO,
            up: Vec3::Y,
            fovy: core::f32::consts::FRAC_PI_3,
            near: 0.1,
            far: 100.0,
        }
    }
}

impl GpuCamera {
    /// The view matrix: rows s = normalize(f × up), u = s × f, −f with f = normalize(target −
    /// eye), translated by −eye (the same as glam's `camera::rh::view::look_at_mat4`). Fails for degenerate
    /// cameras.
    pub fn camera_from_world(&self) -> Result<Mat4> {
        let (f, side) = camera_axes(
            self.eye.as_dvec3(),
            self.target.as_dvec3(),
            self.up.as_dvec3(),
        )?;
        let (f, side) = (f.as_vec3(), side.as_vec3());
        // camera_axes returns normalize(up × f); the GPU's right vector is f × up.
        let s = -side;
        let u = s.cross(f);
        Ok(Mat4::from_cols(
            Vec4::new(s.x, u.x, -f.x, 0.0),
            Vec4::new(s.y, u.y, -f.y, 0.0),
            Vec4::new(s.z, u.z, -f.z, 0.0),
            Vec4::new(-s.dot(self.eye), -u.dot(self.eye), f.dot(self.eye), 1.0),
        ))
    }

    /// The projection for an aspect ratio (width / height): right-handed, depth 0..1 (the same
    /// as glam's `camera::rh::proj::directx::perspective`). Fails for a field of view outside (0, π), near ≤ 0,
    /// far ≤ near or a non-positive aspect.
    pub fn clip_from_camera(&self, aspect: f32) -> Result<Mat4> {
        if !(self.fovy.is_finite() && self.fovy > 0.0 && self.fovy < core::f32::consts::PI) {
            return Err(MathError::InvalidParameter {
                name: "fovy",
                value: self.fovy as f64,
                reason: "field of view must lie strictly between 0 and π radians",
            });
        }
        if !(self.near.is_finite() && self.near > 0.0) {
            return Err(MathError::InvalidParameter {
                name: "near",
                value: self.near as f64,
                reason: "near plane must be positive",
            });
        }
        if !(self.far.is_finite() && self.far > self.near) {
            return Err(MathError::InvalidParameter {
                name: "far",
                value: self.far as f64,
                reason: "far plane must be finite and beyond the near plane",
            });
        }
        if !(aspect.is_finite() && aspect > 0.0) {
            return Err(MathError::InvalidParameter {
                name: "aspect",
                value: aspect as f64,
                reason: "aspect ratio must be positive",
            });
        }
        let h = 1.0 / (0.5 * self.fovy).tan();
        let w = h / aspect;
        let r = self.far / (self.near - self.far);
        Ok(Mat4::from_cols(
            Vec4::new(w, 0.0, 0.0, 0.0),
            Vec4::new(0.0, h, 0.0, 0.0),
            Vec4::new(0.0, 0.0, r, -1.0),
            Vec4::new(0.0, 0.0, r * self.near, 0.0),
        ))
    }
}

/// A point projected by [`GpuPipeline::project`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GpuProjection {
    /// Clip coordinates (before the division).
    pub clip: Vec4,
    /// Normalised device coordinates: x, y in −1..1, depth z in 0..1 inside the frustum.
    pub ndc: Vec3,
    /// Pixel coordinates, origin at the top left, y down; pixel (i, j) covers [i, i+1)×[j, j+1).
    pub pixel: Vec2,
}

/// View, projection and viewport of the GPU pipeline.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GpuPipeline {
    /// World → camera (view matrix).
    pub camera_from_world: Mat4,
    /// Camera → clip (projection matrix).
    pub clip_from_camera: Mat4,
    /// Viewport width in pixels.
    pub width: u32,
    /// Viewport height in pixels.
    pub height: u32,
}

impl GpuPipeline {
    /// The pipeline of `camera` for a `width`×`height` viewport.
    pub fn new(camera: &GpuCamera, width: u32, height: u32) -> Result<Self> {
        if width == 0 || height == 0 {
            return Err(MathError::DegenerateCamera("viewport has a zero side"));
        }
        Ok(Self {
            camera_from_world: camera.camera_from_world()?,
            clip_from_camera: camera.clip_from_camera(width as f32 / height as f32)?,
            width,
            height,
        })
    }

    /// The camera's position in world coordinates: camera_from_world⁻¹ applied to the origin
    /// (for the rigid view matrices of [`GpuCamera`], −Rᵀ·t).
    pub fn eye_in_world(&self) -> Vec3 {
        let r = glam::Mat3::from_mat4(self.camera_from_world);
        let t = self.camera_from_world.w_axis.truncate();
        -(r.transpose() * t)
    }

    /// clip_from_camera · camera_from_world.
    pub fn clip_from_world(&self) -> Mat4 {
        self.clip_from_camera * self.camera_from_world
    }

    /// NDC → top-left pixel coordinates.
    pub fn pixel_from_ndc(&self, ndc: Vec2) -> Vec2 {
        Vec2::new(
            (ndc.x + 1.0) * 0.5 * self.width as f32,
            (1.0 - ndc.y) * 0.5 * self.height as f32,
        )
    }

    /// Top-left pixel coordinates → NDC.
    pub fn ndc_from_pixel(&self, pixel: Vec2) -> Vec2 {
        Vec2::new(
            pixel.x / self.width as f32 * 2.0 - 1.0,
            1.0 - pixel.y / self.height as f32 * 2.0,
        )
    }

    /// Projects a world point. Fails with [`MathError::BehindCamera`] when clip w ≤ 0.
    pub fn project(&self, p_in_world: Vec3) -> Result<GpuProjection> {
        if !p_in_world.is_finite() {
            return Err(MathError::NonFinite { what: "point" });
        }
        let clip = self.clip_from_world() * p_in_world.extend(1.0);
        if clip.w <= 0.0 {
            return Err(MathError::BehindCamera {
                depth: clip.w as f64,
            });
        }
        let ndc = clip.truncate() / clip.w;
        Ok(GpuProjection {
            clip,
            ndc,
            pixel: self.pixel_from_ndc(ndc.truncate()),
        })
    }

    /// The world-space ray through a (top-left origin) pixel position, for picking: the inverse
    /// of the whole pipeline applied to the pixel at depth 0 and 1. It lies on the line from
    /// the eye through the pixel and starts on the near plane, so, like the rendered view, it
    /// sees nothing closer than `near`.
    pub fn pixel_ray(&self, pixel: Vec2) -> Result<Ray<Vec3>> {
        if !pixel.is_finite() {
            return Err(MathError::NonFinite { what: "pixel" });
        }
        let world_from_clip = self.clip_from_world().checked_inverse()?;
        let ndc = self.ndc_from_pixel(pixel);
        let near = world_from_clip * Vec4::new(ndc.x, ndc.y, 0.0, 1.0);
        let far = world_from_clip * Vec4::new(ndc.x, ndc.y, 1.0, 1.0);
        let near = crate::vector::from_homogeneous(near)?;
        let far = crate::vector::from_homogeneous(far)?;
        Ray::through(near, far)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_pipeline_knows_its_eye() {
        let cam = GpuCamera {
            eye: Vec3::new(1.5, -2.0, 4.0),
            target: Vec3::new(0.2, 0.3, -1.0),
            up: Vec3::new(0.1, 1.0, 0.2),
            ..GpuCamera::default()
        };
        let pipe = GpuPipeline::new(&cam, 32, 32).unwrap();
        assert!((pipe.eye_in_world() - cam.eye).length() < 1e-5);
    }
    use crate::camera::{Intrinsics, LectureCamera, LecturePipeline};
    use proptest::prelude::*;

    #[test]
    fn matches_glam() {
        let cam = GpuCamera {
            eye: Vec3::new(2.0, 3.0, 1.0),
            target: Vec3::new(5.0, 2.0, 0.5),
            up: Vec3::Z,
            fovy: 0.9,
            near: 0.2,
            far: 50.0,
        };
        let v = cam.camera_from_world().unwrap();
        assert!(v.abs_diff_eq(
            glam::camera::rh::view::look_at_mat4(cam.eye, cam.target, cam.up),
            1e-6
        ));
        let p = cam.clip_from_camera(1.5).unwrap();
        assert!(p.abs_diff_eq(
            glam::camera::rh::proj::directx::perspective(0.9, 1.5, 0.2, 50.0),
            1e-6
        ));
    }

    #[test]
    fn depth_range_is_zero_to_one() {
        let cam = GpuCamera::default();
        let pipe = GpuPipeline::new(&cam, 100, 100).unwrap();
        let near = pipe.project(cam.eye + Vec3::NEG_Z * cam.near).unwrap();
        let far = pipe.project(cam.eye + Vec3::NEG_Z * cam.far).unwrap();
        assert!(near.ndc.z.abs() < 1e-5);
        assert!((far.ndc.z - 1.0).abs() < 1e-5);
        assert!(pipe.project(cam.eye + Vec3::Z).is_err());
    }

    #[test]
    fn bad_parameters_are_errors() {
        let bad = [
            GpuCamera {
                fovy: 0.0,
                ..Default::default()
            },
            GpuCamera {
                near: 0.0,
                ..Default::default()
            },
            GpuCamera {
                far: 0.05,
                ..Default::default()
            },
            GpuCamera {
                target: Vec3::new(0.0, 0.0, 3.0),
                ..Default::default()
            },
            GpuCamera {
                up: Vec3::Z,
                ..Default::default()
            },
            GpuCamera {
                eye: Vec3::splat(f32::INFINITY),
                ..Default::default()
            },
        ];
        for c in bad {
            assert!(GpuPipeline::new(&c, 10, 10).is_err(), "{c:?}");
        }
        assert!(GpuPipeline::new(&GpuCamera::default(), 0, 10).is_err());
    }

    /// decision 1 of [`crate::lecture_notes`]: the lecture pixel (lower-left origin) is the GPU pixel (top-left
    /// origin) mirrored in both axes; equivalently the lecture's camera frame is the GPU's with
    /// x and z negated.
    #[test]
    fn lecture_and_gpu_pixels_are_mirrored() {
        let eye = Vec3::new(2.0, 3.0, 0.5);
        let target = Vec3::new(5.0, 2.0, 0.0);
        let up = Vec3::Z;
        let (w, h) = (1024, 768);
        let fovy = 0.8;
        let gcam = GpuCamera {
            eye,
            target,
            up,
            fovy,
            near: 0.1,
            far: 100.0,
        };
        let gpu = GpuPipeline::new(&gcam, w, h).unwrap();
        let lcam =
            LectureCamera::look_at(eye.as_dvec3(), target.as_dvec3(), up.as_dvec3()).unwrap();
        let lecture =
            LecturePipeline::new(lcam, 1.0, Intrinsics::from_fovy(w, h, fovy as f64).unwrap())
                .unwrap();
        let mirror = Mat4::from_diagonal(glam::Vec4::new(-1.0, 1.0, -1.0, 1.0));
        assert!(
            (mirror * gpu.camera_from_world).abs_diff_eq(lcam.camera_from_world().as_mat4(), 1e-5)
        );
        for p in [
            Vec3::new(5.0, 2.0, 0.0),
            Vec3::new(4.0, 3.5, 1.0),
            Vec3::new(6.0, 0.0, -1.0),
        ] {
            let g = gpu.project(p).unwrap().pixel;
            let l = lecture
                .trace(glam::DMat4::IDENTITY, p.as_dvec3())
                .unwrap()
                .pixel
                .as_vec2();
            assert!(
                (l - Vec2::new(w as f32 - g.x, h as f32 - g.y)).length() < 1e-2,
                "{l} vs {g}"
            );
        }
    }

    /// Each bound of the projection's parameters at its value: fovy = π, far = near, an
    /// infinite far plane and an aspect of 0, −1, ∞ or NaN are refused, by name.
    #[test]
    fn projection_parameters_at_their_bounds() {
        let base = GpuCamera::default();
        let refused = |c: GpuCamera, aspect: f32| match c.clip_from_camera(aspect) {
            Err(MathError::InvalidParameter { name, .. }) => name,
            other => panic!("{c:?} at aspect {aspect}: {other:?}"),
        };
        let pi = core::f32::consts::PI;
        assert_eq!(refused(GpuCamera { fovy: pi, ..base }, 1.0), "fovy");
        assert_eq!(
            refused(
                GpuCamera {
                    far: base.near,
                    ..base
                },
                1.0
            ),
            "far"
        );
        assert_eq!(
            refused(
                GpuCamera {
                    far: f32::INFINITY,
                    ..base
                },
                1.0
            ),
            "far"
        );
        for aspect in [0.0, -1.0, f32::INFINITY, f32::NAN] {
            assert_eq!(refused(base, aspect), "aspect");
        }
        // just inside every bound
        let edge = GpuCamera {
            fovy: 3.1,
            far: 0.1001,
            ..base
        };
        assert!(edge.clip_from_camera(1e-3).is_ok());
    }

    proptest! {
        #[test]
        fn pixel_ray_passes_through_the_projected_point(p in prop::array::uniform3(-2f32..2.0)) {
            let cam = GpuCamera { eye: Vec3::new(1.0, 2.0, 6.0), ..Default::default() };
            let pipe = GpuPipeline::new(&cam, 320, 240).unwrap();
            let p = Vec3::from(p);
            let pr = pipe.project(p).unwrap();
            let ray = pipe.pixel_ray(pr.pixel).unwrap();
            let d = crate::geometry::distance_point_line(p, ray.origin, ray.direction).unwrap();
            prop_assert!(d < 1e-3, "distance {}", d);
            prop_assert!((ray.origin - cam.eye).length() < 0.2);
        }
    }
}
