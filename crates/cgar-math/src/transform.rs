//! Homogeneous transforms (Skript 3.1.1, 3.1.3): 3×3 matrices for 2D and 4×4 for 3D that
//! combine a linear map with a translation. A 2×2/3×3 matrix gives a *linear* map; the
//! homogeneous matrix gives an *affine* one (translations are affine but not linear; decision
//! 8 of [`crate::lecture_notes`]).
//!
//! Names follow `a_from_b`: `world_from_object * p_in_object = p_in_world`.

macro_rules! homogeneous_transforms {
    ($s:ident, $v2:ident, $v3:ident, $v4:ident, $m2:ident, $m3:ident, $m4:ident) => {
        use glam::{$m2, $m3, $m4, $v2, $v3, $v4};

        use crate::error::{MathError, Result};
        use crate::matrix::$s as matrix;
        use crate::real::Real;

        /// Embeds a 2×2 linear map into a homogeneous 3×3 matrix: zeros in the new row and
        /// column, 1 on the diagonal (Skript 3.1.1).
        pub fn homogeneous_2d(m: $m2) -> $m3 {
            $m3::from_mat2(m)
        }

        /// Embeds a 3×3 linear map into a homogeneous 4×4 matrix.
        pub fn homogeneous_3d(m: $m3) -> $m4 {
            $m4::from_mat3(m)
        }

        /// The 2D translation ((1, 0, t_x), (0, 1, t_y), (0, 0, 1)) (Skript 3.1.1).
        pub fn translation_2d(t: $v2) -> $m3 {
            matrix::mat3_from_rows([[1.0, 0.0, t.x], [0.0, 1.0, t.y], [0.0, 0.0, 1.0]])
        }

        /// The homogeneous 2D rotation by φ radians counter-clockwise.
        pub fn rotation_2d(phi: $s) -> $m3 {
            homogeneous_2d(matrix::mat2_rotation(phi))
        }

        /// The homogeneous 2D scaling diag(a, b, 1).
        pub fn scaling_2d(a: $s, b: $s) -> $m3 {
            homogeneous_2d(matrix::mat2_scaling(a, b))
        }

        /// The 3D translation by `t`: identity with `t` in the last column.
        pub fn translation(t: $v3) -> $m4 {
            matrix::mat4_from_rows([
                [1.0, 0.0, 0.0, t.x],
                [0.0, 1.0, 0.0, t.y],
                [0.0, 0.0, 1.0, t.z],
                [0.0, 0.0, 0.0, 1.0],
            ])
        }

        /// Homogeneous R_x(φ).
        pub fn rotation_x(phi: $s) -> $m4 {
            homogeneous_3d(matrix::mat3_rotation_x(phi))
        }

        /// Homogeneous R_y(φ).
        pub fn rotation_y(phi: $s) -> $m4 {
            homogeneous_3d(matrix::mat3_rotation_y(phi))
        }

        /// Homogeneous R_z(φ).
        pub fn rotation_z(phi: $s) -> $m4 {
            homogeneous_3d(matrix::mat3_rotation_z(phi))
        }

        /// Homogeneous scaling diag(s_x, s_y, s_z, 1).
        pub fn scaling(s: $v3) -> $m4 {
            homogeneous_3d(matrix::mat3_scaling(s))
        }

        /// The composition M₀·M₁·…·Mₙ₋₁ (applied right to left: the last matrix acts first),
        /// as a scene-graph traversal multiplies it up (Skript 3.2.1). The empty product is the
        /// identity.
        pub fn compose(ms: &[$m4]) -> $m4 {
            ms.iter().fold($m4::IDENTITY, |acc, m| acc * *m)
        }

        /// [`compose`] for 2D homogeneous matrices.
        pub fn compose_2d(ms: &[$m3]) -> $m3 {
            ms.iter().fold($m3::IDENTITY, |acc, m| acc * *m)
        }

        /// Applies a homogeneous 4×4 transform to a point (w = 1) and divides by the resulting
        /// w. Fails when the result lies at infinity (w ≈ 0) or the input is not finite.
        pub fn transform_point(b_from_a: $m4, p_in_a: $v3) -> Result<$v3> {
            if !p_in_a.is_finite() || !b_from_a.is_finite() {
                return Err(MathError::NonFinite {
                    what: "point or transform",
                });
            }
            let h = b_from_a * p_in_a.extend(1.0);
            let scale = h.truncate().abs().max_element().max(1.0);
            if h.w.abs() <= <$s as Real>::TOLERANCE * scale {
                return Err(MathError::PointAtInfinity { w: h.w as f64 });
            }
            Ok(h.truncate() / h.w)
        }

        /// Applies a homogeneous 4×4 transform to a direction (w = 0): translations do not act.
        pub fn transform_direction(b_from_a: $m4, d_in_a: $v3) -> $v3 {
            (b_from_a * $v4::from((d_in_a, 0.0))).truncate()
        }

        /// Applies a homogeneous 3×3 transform to a 2D point and divides by w.
        pub fn transform_point_2d(b_from_a: $m3, p_in_a: $v2) -> Result<$v2> {
            if !p_in_a.is_finite() || !b_from_a.is_finite() {
                return Err(MathError::NonFinite {
                    what: "point or transform",
                });
            }
            let h = b_from_a * p_in_a.extend(1.0);
            let scale = h.truncate().abs().max_element().max(1.0);
            if h.z.abs() <= <$s as Real>::TOLERANCE * scale {
                return Err(MathError::PointAtInfinity { w: h.z as f64 });
            }
            Ok(h.truncate() / h.z)
        }
    };
}

/// Homogeneous transforms in `f32` (also re-exported at [`crate::transform`]'s top level).
pub mod f32 {
    homogeneous_transforms!(f32, Vec2, Vec3, Vec4, Mat2, Mat3, Mat4);
}

/// Homogeneous transforms in `f64`.
pub mod f64 {
    homogeneous_transforms!(f64, DVec2, DVec3, DVec4, DMat2, DMat3, DMat4);
}

pub use self::f32::*;

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{Mat4, Vec2, Vec3};

    #[test]
    fn translation_moves_points_not_directions() {
        let t = translation(Vec3::new(1.0, 2.0, 3.0));
        assert_eq!(t, Mat4::from_translation(Vec3::new(1.0, 2.0, 3.0)));
        assert_eq!(
            transform_point(t, Vec3::ONE).unwrap(),
            Vec3::new(2.0, 3.0, 4.0)
        );
        assert_eq!(transform_direction(t, Vec3::ONE), Vec3::ONE);
        let t2 = translation_2d(Vec2::new(3.0, -1.0));
        assert_eq!(
            transform_point_2d(t2, Vec2::new(1.0, 1.0)).unwrap(),
            Vec2::new(4.0, 0.0)
        );
    }

    #[test]
    fn composition_order_is_right_to_left() {
        // rotate first, then translate
        let m = compose_2d(&[
            translation_2d(Vec2::new(1.0, 2.0)),
            rotation_2d(core::f32::consts::FRAC_PI_2),
        ]);
        let p = transform_point_2d(m, Vec2::X).unwrap();
        assert!((p - Vec2::new(1.0, 3.0)).length() < 1e-6);
        assert_eq!(compose(&[]), Mat4::IDENTITY);
    }

    #[test]
    fn projective_point_at_infinity_is_an_error() {
        let mut m = Mat4::IDENTITY;
        m.w_axis.w = 0.0; // w' = 0 for every point at the origin side
        assert!(transform_point(m, Vec3::ZERO).is_err());
        assert!(transform_point(Mat4::IDENTITY, Vec3::NAN).is_err());
    }
}
