//! A rigid camera pose and its rotation-vector (axis · angle) parametrisation.

use glam::{DMat3, DMat4, DVec3};

use crate::camera::LectureCamera;
use crate::error::{MathError, Result};

/// The pose of an object in front of a camera: `p_in_camera = rotation · p_in_object +
/// translation` (OpenCV's `solvePnP` convention, vision camera frame).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// camera_from_object rotation.
    pub rotation: DMat3,
    /// The object origin in camera coordinates.
    pub translation: DVec3,
}

impl Pose {
    /// The identity pose.
    pub const IDENTITY: Self = Self {
        rotation: DMat3::IDENTITY,
        translation: DVec3::ZERO,
    };

    /// The pose (camera_from_world) of a vision camera (x right, y down, z forward:
    /// [`super::pinhole`]) at `eye` looking at `target`, turned by `roll` radians about its
    /// optical axis. Roll 0 keeps world +z up in the image, or world +y when the view runs
    /// along z.
    ///
    /// The axes are the lecture's look-at frame (Skript 3.2.2, [`LectureCamera::look_at`])
    /// turned by 180° about the viewing direction: the lecture's mirrored x and y next to
    /// the vision ones, so there is one look-at in the project.
    ///
    /// ```
    /// # use cgar_math::glam::DVec3;
    /// # use cgar_math::tracking::Pose;
    /// let pose = Pose::look_at(DVec3::new(0.0, -2.0, 0.0), DVec3::ZERO, 0.0)?;
    /// // the target lies straight ahead, 2 units along the optical axis
    /// assert!((pose.transform_point(DVec3::ZERO) - DVec3::new(0.0, 0.0, 2.0)).length() < 1e-12);
    /// // world up (+z) points up in the image, i.e. along −y of the vision frame
    /// assert!((pose.rotation * DVec3::Z - DVec3::new(0.0, -1.0, 0.0)).length() < 1e-12);
    /// # Ok::<(), cgar_math::MathError>(())
    /// ```
    pub fn look_at(eye: DVec3, target: DVec3, roll: f64) -> Result<Self> {
        if !roll.is_finite() {
            return Err(MathError::NonFinite {
                what: "camera roll",
            });
        }
        let view = (target - eye).normalize_or_zero();
        let up = if view.cross(DVec3::Z).length() > 1e-3 {
            DVec3::Z
        } else {
            DVec3::Y
        };
        let lecture = LectureCamera::look_at(eye, target, up)?;
        let (x, y, z) = (-lecture.x, -lecture.y, lecture.z);
        let (s, c) = roll.sin_cos();
        let (x, y) = (x * c + y * s, y * c - x * s);
        let rotation = DMat3::from_cols(x, y, z).transpose();
        Ok(Self {
            rotation,
            translation: -(rotation * eye),
        })
    }

    /// Maps a point from object to camera coordinates.
    pub fn transform_point(&self, p_in_object: DVec3) -> DVec3 {
        self.rotation * p_in_object + self.translation
    }

    /// The 4×4 homogeneous camera_from_object matrix.
    pub fn camera_from_object(&self) -> DMat4 {
        DMat4::from_cols(
            self.rotation.x_axis.extend(0.0),
            self.rotation.y_axis.extend(0.0),
            self.rotation.z_axis.extend(0.0),
            self.translation.extend(1.0),
        )
    }

    /// The rotation vector (axis × angle in radians, OpenCV's `rvec`).
    pub fn rotation_vector(&self) -> DVec3 {
        rotation_vector(self.rotation)
    }

    /// The angle in radians of the rotation taking `self.rotation` to `other.rotation`.
    pub fn rotation_angle_to(&self, other: &Pose) -> f64 {
        rotation_angle(self.rotation * other.rotation.transpose())
    }
}

/// Rodrigues' formula: the rotation of angle |w| about w/|w|.
pub fn rotation_from_vector(w: DVec3) -> Result<DMat3> {
    if !w.is_finite() {
        return Err(MathError::NonFinite {
            what: "rotation vector",
        });
    }
    Ok(exp_so3(w))
}

pub(crate) fn exp_so3(w: DVec3) -> DMat3 {
    let theta = w.length();
    if theta < 1e-12 {
        // first order: I + [w]×
        return DMat3::IDENTITY + skew(w);
    }
    DMat3::from_axis_angle(w / theta, theta)
}

/// The cross-product matrix [w]× with [w]× v = w × v.
pub(crate) fn skew(w: DVec3) -> DMat3 {
    DMat3::from_cols(
        DVec3::new(0.0, w.z, -w.y),
        DVec3::new(-w.z, 0.0, w.x),
        DVec3::new(w.y, -w.x, 0.0),
    )
}

/// The angle of a rotation matrix, in 0..=π (through the quaternion's atan2, accurate near
/// 0 where acos((tr − 1)/2) loses half the digits).
pub fn rotation_angle(r: DMat3) -> f64 {
    rotation_vector(r).length()
}

/// The rotation vector of a rotation matrix (inverse of [`rotation_from_vector`]).
pub fn rotation_vector(r: DMat3) -> DVec3 {
    let q = glam::DQuat::from_mat3(&r).normalize();
    let q = if q.w < 0.0 { -q } else { q };
    let s = DVec3::new(q.x, q.y, q.z);
    let sn = s.length();
    if sn < 1e-15 {
        return 2.0 * s;
    }
    let angle = 2.0 * sn.atan2(q.w);
    s / sn * angle
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotation_vector_round_trip() {
        for w in [
            DVec3::new(0.1, -0.2, 0.3),
            DVec3::new(0.0, 3.0, 0.0),
            DVec3::new(1e-9, 0.0, 0.0),
            DVec3::ZERO,
        ] {
            let r = rotation_from_vector(w).unwrap();
            assert!((r.determinant() - 1.0).abs() < 1e-12);
            assert!((rotation_vector(r) - w).length() < 1e-9, "{w}");
            assert!((rotation_angle(r) - w.length()).abs() < 1e-7);
        }
        assert!(rotation_from_vector(DVec3::new(f64::NAN, 0.0, 0.0)).is_err());
        let p = Pose {
            rotation: rotation_from_vector(DVec3::new(0.0, 0.0, 0.5)).unwrap(),
            translation: DVec3::new(1.0, 2.0, 3.0),
        };
        let x = DVec3::new(0.3, -0.1, 0.2);
        assert!(
            (p.camera_from_object().transform_point3(x) - p.transform_point(x)).length() < 1e-14
        );
        assert!((p.rotation_angle_to(&Pose::IDENTITY) - 0.5).abs() < 1e-12);
        assert!((skew(x) * DVec3::Y - x.cross(DVec3::Y)).length() < 1e-15);
    }

    /// Looking along world +y from (0, −2, 0): the vision frame's z is world +y, its y (down)
    /// world −z and its x = y × z world +x, so camera_from_world has the rows (1, 0, 0),
    /// (0, 0, −1), (0, 1, 0) and the translation −R·eye = (0, 0, 2).
    #[test]
    fn look_at_by_hand() {
        let pose = Pose::look_at(DVec3::new(0.0, -2.0, 0.0), DVec3::ZERO, 0.0).unwrap();
        let rows = DMat3::from_cols(DVec3::X, -DVec3::Z, DVec3::Y).transpose();
        assert!(pose.rotation.abs_diff_eq(rows, 1e-12), "{}", pose.rotation);
        assert!(
            pose.translation
                .abs_diff_eq(DVec3::new(0.0, 0.0, 2.0), 1e-12)
        );
        // a view straight down −z keeps world +y up in the image (vision −y) and world +x
        // to the right
        let down = Pose::look_at(DVec3::new(0.0, 0.0, 3.0), DVec3::ZERO, 0.0).unwrap();
        assert!((down.rotation * DVec3::Y).abs_diff_eq(-DVec3::Y, 1e-12));
        assert!((down.rotation * DVec3::X).abs_diff_eq(DVec3::X, 1e-12));
        assert!(
            down.transform_point(DVec3::ZERO)
                .abs_diff_eq(3.0 * DVec3::Z, 1e-12)
        );
        // off the z axis, roll 0 keeps world +z up in the image (vision −y, no x); here the
        // eye and target sum to a vector along z, their difference does not
        let tilted = Pose::look_at(DVec3::X, DVec3::new(-1.0, 0.0, 5.0), 0.0).unwrap();
        let up = tilted.rotation * DVec3::Z;
        assert!(up.x.abs() < 1e-12 && up.y < -0.1, "{up}");
        assert!(
            tilted
                .rotation_vector()
                .abs_diff_eq(rotation_vector(tilted.rotation), 0.0)
                && tilted.rotation_vector().length() > 0.1
        );
        assert!(Pose::look_at(DVec3::ZERO, DVec3::X, f64::NAN).is_err());
        assert!(Pose::look_at(DVec3::ONE, DVec3::ONE, 0.0).is_err());
    }

    /// For any eye and target: the eye is the camera's origin, the target lies on its +z axis
    /// at their distance, R is a rotation, and turning the camera by θ about its optical axis
    /// turns every point's camera coordinates by −θ about z.
    #[test]
    fn look_at_frames_the_target_and_rolls_about_the_optical_axis() {
        let mut rng = crate::random::SplitMix64::new(9);
        let mut v = || {
            DVec3::new(
                rng.range_f64(-3.0, 3.0),
                rng.range_f64(-3.0, 3.0),
                rng.range_f64(-3.0, 3.0),
            )
        };
        for _ in 0..50 {
            let (eye, target, p) = (v(), v(), v());
            let pose = Pose::look_at(eye, target, 0.0).unwrap();
            let r = pose.rotation;
            assert!((r * r.transpose()).abs_diff_eq(DMat3::IDENTITY, 1e-12));
            assert!((r.determinant() - 1.0).abs() < 1e-12);
            assert!(pose.transform_point(eye).length() < 1e-12);
            let ahead = pose.transform_point(target);
            let d = (target - eye).length();
            assert!(
                ahead.abs_diff_eq(DVec3::new(0.0, 0.0, d), 1e-9 * d.max(1.0)),
                "{ahead}"
            );
            let m = pose.camera_from_object();
            assert!(
                m.transform_point3(p)
                    .abs_diff_eq(pose.transform_point(p), 1e-12)
            );
            for theta in [0.3, -1.2, 2.5] {
                let rolled = Pose::look_at(eye, target, theta).unwrap();
                let want = DMat3::from_rotation_z(-theta) * pose.transform_point(p);
                assert!(rolled.transform_point(p).abs_diff_eq(want, 1e-9), "{theta}");
            }
        }
    }

    /// Turns of 3 rad (beyond 90°, where a matrix's quaternion may come out with w < 0)
    /// about an axis in each octant: the rotation vector is the short way, |w| = 3 ≤ π, not
    /// the 2π − 3 = 3.28 rad turn the other way round.
    #[test]
    fn large_turns_come_back_the_short_way() {
        for sx in [-1.0, 1.0] {
            for sy in [-1.0, 1.0] {
                for sz in [-1.0, 1.0] {
                    for axis in [DVec3::new(0.3, 0.5, 0.8), DVec3::new(0.9, 0.2, 0.1)] {
                        let w = (axis * DVec3::new(sx, sy, sz)).normalize() * 3.0;
                        let r = rotation_from_vector(w).unwrap();
                        let back = rotation_vector(r);
                        assert!(back.abs_diff_eq(w, 1e-9), "{w} -> {back}");
                    }
                }
            }
        }
    }

    /// skew(w)·v = w × v, and below 1e-12 rad the exponential is I + skew(w): a turn of
    /// 1e-13 rad about x moves y towards +z (right-handed).
    #[test]
    fn skew_is_the_cross_product_and_tiny_turns_are_first_order() {
        let (w, v) = (DVec3::new(0.3, -1.2, 2.0), DVec3::new(-0.7, 0.4, 1.1));
        assert!((skew(w) * v).abs_diff_eq(w.cross(v), 1e-15));
        let r = rotation_from_vector(DVec3::new(1e-13, 0.0, 0.0)).unwrap();
        let y = r * DVec3::Y;
        assert_eq!(y.y, 1.0);
        assert!((y.z - 1e-13).abs() < 1e-20, "{y}");
    }
}
