// The README is the front page (on docs.rs too); its example runs as a doc test.
#![doc = include_str!("../README.md")]
//!
//! ## The crate in detail
//!
//! Vectors, matrices, homogeneous transforms, coordinate systems, the camera pipeline,
//! geometry, curves and tracking, built on [glam] and following the lecture notes
//! (`Skript` sections are cited on every formula).
//!
//! ### Conventions (stated once, tested in `conventions` below)
//!
//! - **Right-handed world**: x × y = z.
//! - **Column vectors**: a matrix acts as `M * v`; a chain `A * B * v` applies B first.
//! - **Column-major storage** (glam's): `Mat4::from_cols(x, y, z, t)` puts the translation in
//!   the last column. The lecture writes matrices as rows; [`matrix::mat4_from_rows`] and
//!   [`matrix::rows_4`] convert, and the example prints rows.
//! - **Radians** everywhere in the API; degrees only in printed output named `*_deg`.
//! - **Names say the direction**: `world_from_object` maps object to world coordinates, so
//!   `camera_from_world * world_from_object * p_in_object` reads correctly.
//! - **Names say what comes back**: [`matrix`] builds plain (linear) matrices and names them by
//!   their shape (`mat2_rotation`, `mat3_rotation_z`, `mat2_from_rows`); [`transform`] builds
//!   the homogeneous transforms and names them by what they do (`rotation_2d` is a 3×3,
//!   `rotation_z` a 4×4). A conversion is `b_from_a` (`linear_from_srgb`), a method that
//!   changes coordinates is `to_x` (`Basis2::to_cartesian`, `to_basis`); `from_*` is kept for
//!   constructors.
//! - **Two camera conventions**, both offered by name ([`camera`]):
//!   - the *lecture camera* (Skript 3.2.2): z = normalize(ref − eye), x = normalize(up × z),
//!     y = z × x; it looks along +z and for y-up scenes its x axis points to the viewer's left;
//!     pixels have their origin at the lower left;
//!   - the *GPU camera* the renderer uses: right-handed look-at looking down −z with x right,
//!     WebGPU clip depth 0..1 (near ↦ 0, far ↦ 1), pixels with the origin at the top left.
//!
//!   The lecture frame is the GPU frame with x and z negated; a lecture pixel is the GPU pixel
//!   mirrored in both axes, `(width − x, height − y)` (decision 1 of [`crate::lecture_notes`]).
//! - **Depth**: the lecture's unit-cube map is linear, z'' = 2(z − near)/(far − near) − 1
//!   ([`camera::lecture::unit_cube_depth`]); the GPU projection is hyperbolic, 0..1.
//! - **Precision**: `f32` for rendering and simulation; `f64` where it matters (the general
//!   [`matrix::Matrix`], [`tracking`]). Vector, geometry and curve code is generic over both
//!   through [`Vector`].
//! - **Errors, not panics**: zero-length vectors, singular matrices, degenerate cameras, points
//!   behind the camera, parallel lines and NaN/∞ inputs give a [`MathError`]. No function
//!   returns NaN silently.
//!
//! ### Where the library goes beyond the lecture
//!
//! The lecture's formulas are reproduced exactly (with the decisions of [`lecture_notes`]); in
//! addition the crate offers the GPU camera pipeline, general n×n inverses by Gauss–Jordan,
//! Möller–Trumbore ray–triangle and slab ray–box tests, Bézier/Hermite/Catmull-Rom/B-spline
//! curves, and a batch projection of point slices ([`camera::PixelProjection`]).

#![warn(missing_docs)]

pub mod camera;
pub mod coords;
pub mod curves;
pub mod error;
pub mod exercises;
pub mod geometry;
pub mod lecture_notes;
pub mod matrix;
pub mod random;
pub mod real;
pub mod scene_graph;
pub mod tracking;
pub mod transform;
pub mod vector;

pub use error::{MathError, Result};
pub use glam;
pub use real::{Real, Vector, Vector2};

#[cfg(test)]
mod conventions {
    use glam::{Mat4, Vec3, Vec4};

    #[test]
    fn right_handed_column_vectors_column_major() {
        // right-handed
        assert_eq!(Vec3::X.cross(Vec3::Y), Vec3::Z);
        // column-major: translation lives in the last column
        let t = crate::transform::translation(Vec3::new(1.0, 2.0, 3.0));
        assert_eq!(t.w_axis, Vec4::new(1.0, 2.0, 3.0, 1.0));
        // column vectors: A * B * v applies B first
        let a = crate::transform::translation(Vec3::X);
        let b = crate::transform::scaling(Vec3::splat(2.0));
        assert_eq!(
            (a * b).transform_point3(Vec3::ONE),
            Vec3::new(3.0, 2.0, 2.0)
        );
        // radians: a quarter turn is π/2
        let r = crate::transform::rotation_z(core::f32::consts::FRAC_PI_2);
        assert!((r.transform_point3(Vec3::X) - Vec3::Y).length() < 1e-6);
        assert_eq!(crate::transform::compose(&[a, b]), a * b);
        let _: Mat4 = a;
    }

    /// The naming rule: `matrix::` gives the linear matrix, `transform::` the homogeneous one
    /// with that matrix in its upper-left block and 1 in the corner.
    #[test]
    fn matrix_names_the_shape_transform_the_homogeneous_map() {
        use glam::{Mat2, Mat3};
        let phi = 0.7;
        let linear: Mat3 = crate::matrix::mat3_rotation_z(phi);
        let homogeneous: Mat4 = crate::transform::rotation_z(phi);
        assert_eq!(Mat4::from_mat3(linear), homogeneous);
        let linear: Mat2 = crate::matrix::mat2_rotation(phi);
        let homogeneous: Mat3 = crate::transform::rotation_2d(phi);
        assert_eq!(Mat3::from_mat2(linear), homogeneous);
        assert_eq!(homogeneous.z_axis, glam::Vec3::Z);
    }
}
