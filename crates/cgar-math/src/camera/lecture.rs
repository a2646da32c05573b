//! The lecture's camera pipeline (Skript 3.2), stage by stage.
//!
//! ```
//! use glam::DVec3;
//! use cgar_math::camera::{Intrinsics, LectureCamera, LecturePipeline};
//! let cam = LectureCamera::look_at(DVec3::ZERO, DVec3::Z, DVec3::Y)?;
//! let k = Intrinsics::from_fovx(640, 480, 90f64.to_radians())?;
//! let pipe = LecturePipeline::new(cam, 1.0, k)?;
//! let t = pipe.trace(glam::DMat4::IDENTITY, DVec3::new(0.0, 0.0, 5.0))?;
//! assert_eq!(t.pixel, glam::DVec2::new(320.0, 240.0)); // on the axis: the image centre
//! # Ok::<(), cgar_math::MathError>(())
//! ```

use glam::{DMat4, DVec2, DVec3, DVec4};

use super::camera_axes;
use super::intrinsics::Intrinsics;
use crate::error::{MathError, Result};
use crate::matrix::CheckedInverse;

/// The lecture's view frame (Skript 3.2.2): z = normalize(ref − eye), x = normalize(up × z),
/// y = z × x, origin at the eye. The camera looks along +z; for a y-up scene its x axis points
/// to the viewer's left (decision 1 of [`crate::lecture_notes`]). x is normalised, which the printed text omits
/// (decision 2 of [`crate::lecture_notes`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LectureCamera {
    /// The eye point in world coordinates.
    pub eye: DVec3,
    /// The camera's x axis in world coordinates.
    pub x: DVec3,
    /// The camera's y axis in world coordinates.
    pub y: DVec3,
    /// The camera's z axis (viewing direction) in world coordinates.
    pub z: DVec3,
}

impl LectureCamera {
    /// The frame from eye, reference point and up vector. Fails with
    /// [`MathError::DegenerateCamera`] when eye = ref or up ∥ (ref − eye).
    pub fn look_at(eye: DVec3, reference: DVec3, up: DVec3) -> Result<Self> {
        let (z, x) = camera_axes(eye, reference, up)?;
        let y = z.cross(x);
        Ok(Self { eye, x, y, z })
    }

    /// (x y z eye; 0 0 0 1): camera coordinates → world.
    pub fn world_from_camera(&self) -> DMat4 {
        DMat4::from_cols(
            self.x.extend(0.0),
            self.y.extend(0.0),
            self.z.extend(0.0),
            self.eye.extend(1.0),
        )
    }

    /// The view matrix V = (x y z eye; 0 0 0 1)⁻¹: world → camera coordinates. The frame is
    /// orthonormal, so the inverse is (Rᵀ, −Rᵀ·eye), exact to rounding.
    pub fn camera_from_world(&self) -> DMat4 {
        let (x, y, z) = (self.x, self.y, self.z);
        DMat4::from_cols(
            DVec4::new(x.x, y.x, z.x, 0.0),
            DVec4::new(x.y, y.y, z.y, 0.0),
            DVec4::new(x.z, y.z, z.z, 0.0),
            DVec4::new(-x.dot(self.eye), -y.dot(self.eye), -z.dot(self.eye), 1.0),
        )
    }
}

/// The central projection matrix P(z₀) = ((z₀,0,0,0), (0,z₀,0,0), (0,0,z₀,0), (0,0,1,0))
/// (Skript 3.2.3): after the division by w = z a camera point (x, y, z) lands on the image
/// plane z = z₀ at (x z₀/z, y z₀/z, z₀).
pub fn central_projection(z0: f64) -> Result<DMat4> {
    check_positive("z0", z0)?;
    Ok(DMat4::from_cols(
        DVec4::new(z0, 0.0, 0.0, 0.0),
        DVec4::new(0.0, z0, 0.0, 0.0),
        DVec4::new(0.0, 0.0, z0, 1.0),
        DVec4::ZERO,
    ))
}

fn check_positive(name: &'static str, v: f64) -> Result<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(MathError::InvalidParameter {
            name,
            value: v,
            reason: "must be positive and finite",
        })
    }
}

/// The perspective division (x/w, y/w, z/w) after P. For P the w is the camera depth z, so
/// w ≤ 0 means the point is at or behind the eye: [`MathError::BehindCamera`].
pub fn perspective_divide(p: DVec4) -> Result<DVec3> {
    if !p.is_finite() {
        return Err(MathError::NonFinite {
            what: "homogeneous image point",
        });
    }
    if p.w <= f64::EPSILON * 64.0 * p.truncate().abs().max_element().max(1.0) {
        return Err(MathError::BehindCamera { depth: p.w });
    }
    Ok(p.truncate() / p.w)
}

/// The lecture's linear depth map into the unit cube (Skript 3.2.3, Übung 3.6):
/// z'' = 2 (z − near) / (far − near) − 1, so near ↦ −1 and far ↦ +1. A real perspective
/// matrix maps depth hyperbolically; see [`super::gpu`] for that (decision 4 of [`crate::lecture_notes`]).
pub fn unit_cube_depth(z: f64, near: f64, far: f64) -> Result<f64> {
    if !(z.is_finite() && near.is_finite() && far.is_finite()) {
        return Err(MathError::NonFinite { what: "depth" });
    }
    if far <= near {
        return Err(MathError::InvalidParameter {
            name: "far",
            value: far,
            reason: "far must be greater than near",
        });
    }
    Ok(2.0 * (z - near) / (far - near) - 1.0)
}

/// The lecture's mapping of an image coordinate to the unit cube −1..1, given the half extent
/// of the view volume on the image plane (Übung 3.6: the view volume bounded at y = ±5 at the
/// far plane z = 5 is ±1 on the image plane z₀ = 1).
pub fn unit_cube_coordinate(projected: f64, half_extent_on_image_plane: f64) -> Result<f64> {
    check_positive("half_extent_on_image_plane", half_extent_on_image_plane)?;
    if !projected.is_finite() {
        return Err(MathError::NonFinite {
            what: "projected coordinate",
        });
    }
    Ok(projected / half_extent_on_image_plane)
}

/// One point followed through every stage of the lecture's pipeline.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Trace {
    /// The point in object coordinates.
    pub object: DVec3,
    /// M · p: world coordinates.
    pub world: DVec3,
    /// V · M · p: camera coordinates.
    pub camera: DVec3,
    /// P · V · M · p before the division (homogeneous, w = camera depth).
    pub image_homogeneous: DVec4,
    /// After the perspective division: (x', y', z₀).
    pub image: DVec3,
    /// Pixel coordinates, origin at the lower left, y up (the lecture's convention).
    pub pixel: DVec2,
    /// The *lecture's* pixel with its y axis flipped: origin at the top left, y down, as images
    /// sit in memory — but still the lecture camera's x, which points to the viewer's left.
    /// It is **not** where the GPU camera puts the point; that is [`Self::gpu_pixel`].
    pub lecture_pixel_top_left: DVec2,
    /// Where the GPU pipeline of the same camera ([`super::GpuPipeline::from_lecture`]) puts the
    /// point: the lecture pixel mirrored in both axes, (width − x, height − y) (decision 1 of
    /// [`crate::lecture_notes`]).
    pub gpu_pixel: DVec2,
}

/// The whole lecture pipeline: a camera, the image plane z₀ and the intrinsics.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LecturePipeline {
    /// The view frame.
    pub camera: LectureCamera,
    /// The image plane distance z₀ (= z_near).
    pub z0: f64,
    /// Resolution and focal length.
    pub intrinsics: Intrinsics,
}

impl LecturePipeline {
    /// A pipeline; fails for a non-positive z₀.
    pub fn new(camera: LectureCamera, z0: f64, intrinsics: Intrinsics) -> Result<Self> {
        check_positive("z0", z0)?;
        Ok(Self {
            camera,
            z0,
            intrinsics,
        })
    }

    /// P(z₀).
    pub fn projection(&self) -> Result<DMat4> {
        central_projection(self.z0)
    }

    /// The pixel stage: K applied to the image point. The lecture applies K to (x', y', z₀, 1)
    /// with z₀ = 1; here (x', y') are first divided by z₀ so that the pixel does not depend on
    /// where the image plane is put (identical for z₀ = 1). Origin lower left.
    pub fn pixel_from_image(&self, image: DVec3) -> DVec2 {
        let k = self.intrinsics.k_matrix();
        let v = DVec4::new(image.x / self.z0, image.y / self.z0, 1.0, 1.0);
        DVec2::new(DVec4::from(k[0]).dot(v), DVec4::from(k[1]).dot(v))
    }

    /// The pixel stage applied directly to a camera-space point (projection, division, K).
    pub fn pixel_from_camera(&self, p_in_camera: DVec3) -> Result<DVec2> {
        let h = self.projection()? * p_in_camera.extend(1.0);
        Ok(self.pixel_from_image(perspective_divide(h)?))
    }

    /// Follows `p_in_object` through every stage: M, V, P, division, K. Fails when the point
    /// is behind the camera or an input is not finite.
    pub fn trace(&self, world_from_object: DMat4, p_in_object: DVec3) -> Result<Trace> {
        if !p_in_object.is_finite() || !world_from_object.is_finite() {
            return Err(MathError::NonFinite {
                what: "traced point or model matrix",
            });
        }
        let world = (world_from_object * p_in_object.extend(1.0)).truncate();
        let camera = (self.camera.camera_from_world() * world.extend(1.0)).truncate();
        let image_homogeneous = self.projection()? * camera.extend(1.0);
        let image = perspective_divide(image_homogeneous)?;
        let pixel = self.pixel_from_image(image);
        Ok(Trace {
            object: p_in_object,
            world,
            camera,
            image_homogeneous,
            image,
            pixel,
            lecture_pixel_top_left: DVec2::new(pixel.x, self.intrinsics.height as f64 - pixel.y),
            gpu_pixel: DVec2::new(
                self.intrinsics.width as f64 - pixel.x,
                self.intrinsics.height as f64 - pixel.y,
            ),
        })
    }

    /// The inverse of [`Self::trace`]: the object point that lands on `pixel` (lower-left
    /// origin) at camera depth `depth`. Fails for a non-positive depth or a singular model
    /// matrix.
    pub fn untrace(&self, world_from_object: DMat4, pixel: DVec2, depth: f64) -> Result<DVec3> {
        check_positive("depth", depth)?;
        if !pixel.is_finite() {
            return Err(MathError::NonFinite { what: "pixel" });
        }
        let k = &self.intrinsics;
        let xn = (pixel.x - k.width as f64 * 0.5) / k.focal;
        let yn = (pixel.y - k.height as f64 * 0.5) / k.focal;
        let camera = DVec3::new(xn * depth, yn * depth, depth);
        let world = (self.camera.world_from_camera() * camera.extend(1.0)).truncate();
        let object_from_world = world_from_object.checked_inverse()?;
        Ok((object_from_world * world.extend(1.0)).truncate())
    }
}

/// Converts a pixel between the lower-left origin (y up) and the top-left origin (y down) of
/// an image of `height` pixels; the map is its own inverse.
pub fn flip_pixel_origin(pixel: DVec2, height: u32) -> DVec2 {
    DVec2::new(pixel.x, height as f64 - pixel.y)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::matrix::CheckedInverse;
    use proptest::prelude::*;

    fn running_example() -> LecturePipeline {
        let cam = LectureCamera::look_at(
            DVec3::new(2.0, 3.0, 0.0),
            DVec3::new(5.0, 2.0, 0.0),
            DVec3::Z,
        )
        .unwrap();
        LecturePipeline::new(
            cam,
            1.0,
            Intrinsics::from_fovx(1024, 768, 60f64.to_radians()).unwrap(),
        )
        .unwrap()
    }

    /// The behind-the-eye threshold scales with the point: w = 1e-8 next to x = 1e6 is at
    /// the eye (64 ε · 1e6 = 1.4e-8), w = 1e-7 is in front.
    #[test]
    fn the_division_threshold_scales_with_the_point() {
        assert!(matches!(
            perspective_divide(DVec4::new(1e6, 0.0, 0.0, 1e-8)),
            Err(MathError::BehindCamera { .. })
        ));
        let p = perspective_divide(DVec4::new(1e6, 0.0, 0.0, 1e-7)).unwrap();
        assert!((p.x - 1e13).abs() < 1e-3);
    }

    #[test]
    fn unit_cube_depth_refuses_each_non_finite_input() {
        for (z, near, far) in [
            (f64::NAN, 1.0, 5.0),
            (2.0, f64::NAN, 5.0),
            (2.0, 1.0, f64::INFINITY),
        ] {
            assert!(matches!(
                unit_cube_depth(z, near, far),
                Err(MathError::NonFinite { what: "depth" })
            ));
        }
    }

    /// The pixel stage on its own agrees with the full trace; the image's other origins are
    /// the pixel mirrored by hand: (x, h − y) top-left, (w − x, h − y) the GPU's.
    #[test]
    fn pixel_stage_and_the_other_origins_by_hand() {
        let pipe = running_example();
        let t = pipe
            .trace(DMat4::IDENTITY, DVec3::new(5.0, 1.5, 0.75))
            .unwrap();
        assert!((pipe.pixel_from_camera(t.camera).unwrap() - t.pixel).length() < 1e-9);
        assert!(
            t.pixel.x != 512.0 && t.pixel.y != 384.0,
            "off-centre: {:?}",
            t.pixel
        );
        assert!(
            (t.lecture_pixel_top_left - DVec2::new(t.pixel.x, 768.0 - t.pixel.y)).length() < 1e-12
        );
        assert!((t.gpu_pixel - DVec2::new(1024.0 - t.pixel.x, 768.0 - t.pixel.y)).length() < 1e-12);
        assert_eq!(
            flip_pixel_origin(DVec2::new(3.0, 10.0), 100),
            DVec2::new(3.0, 90.0)
        );
        assert_eq!(
            flip_pixel_origin(flip_pixel_origin(t.pixel, 768), 768),
            t.pixel
        );
    }

    /// A non-finite point is named as the traced point (not found later as a bad image point).
    #[test]
    fn a_non_finite_traced_point_is_named() {
        let pipe = running_example();
        for (m, p) in [
            (DMat4::IDENTITY, DVec3::new(f64::NAN, 0.0, 0.0)),
            (DMat4::from_scale(DVec3::splat(f64::INFINITY)), DVec3::X),
        ] {
            assert!(matches!(
                pipe.trace(m, p),
                Err(MathError::NonFinite {
                    what: "traced point or model matrix"
                })
            ));
        }
    }

    #[test]
    fn view_matrix_is_the_inverse_of_the_frame() {
        let cam = LectureCamera::look_at(
            DVec3::new(2.0, 3.0, 0.0),
            DVec3::new(5.0, 2.0, 0.0),
            DVec3::Z,
        )
        .unwrap();
        let v = cam.camera_from_world();
        assert!(v.abs_diff_eq(cam.world_from_camera().checked_inverse().unwrap(), 1e-6));
        // right-handed: x × y = z
        assert!((cam.x.cross(cam.y) - cam.z).length() < 1e-6);
    }

    #[test]
    fn degenerate_cameras_are_errors() {
        assert!(matches!(
            LectureCamera::look_at(DVec3::ONE, DVec3::ONE, DVec3::Y),
            Err(MathError::DegenerateCamera(_))
        ));
        assert!(matches!(
            LectureCamera::look_at(DVec3::ZERO, DVec3::Y * 3.0, DVec3::Y * 2.0),
            Err(MathError::DegenerateCamera(_))
        ));
        assert!(LectureCamera::look_at(DVec3::ZERO, DVec3::Z, DVec3::ZERO).is_err());
        assert!(LectureCamera::look_at(DVec3::NAN, DVec3::Z, DVec3::Y).is_err());
        assert!(central_projection(0.0).is_err());
        assert!(unit_cube_depth(1.0, 5.0, 1.0).is_err());
    }

    #[test]
    fn behind_the_camera_is_an_error() {
        let cam = LectureCamera::look_at(DVec3::ZERO, DVec3::Z, DVec3::Y).unwrap();
        let k = Intrinsics::from_fovy(100, 100, 1.0).unwrap();
        let p = LecturePipeline::new(cam, 1.0, k).unwrap();
        assert!(matches!(
            p.trace(DMat4::IDENTITY, DVec3::new(0.0, 0.0, -2.0)),
            Err(MathError::BehindCamera { .. })
        ));
        assert!(p.trace(DMat4::IDENTITY, DVec3::ZERO).is_err());
    }

    #[test]
    fn unit_cube_maps_near_and_far() {
        assert_eq!(unit_cube_depth(1.0, 1.0, 5.0).unwrap(), -1.0);
        assert_eq!(unit_cube_depth(5.0, 1.0, 5.0).unwrap(), 1.0);
        assert_eq!(unit_cube_depth(3.0, 1.0, 5.0).unwrap(), 0.0);
    }

    proptest! {
        #[test]
        fn view_frames_are_orthonormal(e in prop::array::uniform3(-10f64..10.0),
                                       r in prop::array::uniform3(-10f64..10.0),
                                       u in prop::array::uniform3(-1f64..1.0)) {
            let (e, r, u) = (DVec3::from(e), DVec3::from(r), DVec3::from(u));
            // degenerate exactly when the view direction vanishes or up is (nearly) parallel to it
            let d = r - e;
            let degenerate = d.length() < 1e-9 || u.cross(d).length() <= 1e-9 * u.length() * d.length();
            let cam = match LectureCamera::look_at(e, r, u) {
                Ok(cam) => cam,
                Err(err) => {
                    // an error only for a camera the lecture cannot build (decision 2)
                    prop_assert!(
                        degenerate || u.cross(d).length() < 1e-6 * u.length().max(1.0) * d.length().max(1.0),
                        "look_at failed for a proper camera: {err}"
                    );
                    return Ok(());
                }
            };
            prop_assert!(!degenerate, "a degenerate camera was accepted");
            // z looks from the eye to the reference point
            prop_assert!((cam.z - d.normalize()).length() < 1e-9);
            let m = glam::DMat3::from_cols(cam.x, cam.y, cam.z);
            prop_assert!((m.transpose() * m).abs_diff_eq(glam::DMat3::IDENTITY, 1e-5));
            prop_assert!((m.determinant() - 1.0).abs() < 1e-5);
        }

        #[test]
        fn trace_untrace_round_trip(p in prop::array::uniform3(-3f64..3.0),
                                    angle in -3f64..3.0) {
            let cam = LectureCamera::look_at(DVec3::new(0.0, 1.0, -10.0), DVec3::ZERO, DVec3::Y).unwrap();
            let k = Intrinsics::from_fovx(800, 600, 1.2).unwrap();
            let pipe = LecturePipeline::new(cam, 0.5, k).unwrap();
            let m = crate::transform::f64::translation(DVec3::new(0.5, 0.0, 1.0))
                * crate::transform::f64::rotation_y(angle);
            let t = pipe.trace(m, p.into()).unwrap();
            let back = pipe.untrace(m, t.pixel, t.camera.z).unwrap();
            prop_assert!((back - DVec3::from(p)).length() < 1e-3);
        }
    }
}
