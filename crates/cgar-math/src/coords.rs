//! Coordinate systems (Skript 3.1.2, 3.1.5): bases from basis vectors, conversion to and from
//! Cartesian coordinates, the change of basis K₁ → K₂ = T₂⁻¹·T₁, and the 2D camera frame of
//! Übung 3.5. In `f64`: these are the lecture's exact exercises.

use glam::{DMat2, DMat3, DVec2, DVec3};

use crate::error::{MathError, Result};
use crate::matrix::CheckedInverse;
use crate::matrix::f64::mat2_from_rows;
use crate::vector::normalize;

/// A 2D basis (b₀, b₁). Its matrix T has the basis vectors as columns ("the images of the
/// basis vectors are the columns", Skript 3.1.3), so T maps coordinates in the basis to
/// Cartesian ones: p = Σ vᵢ bᵢ = T v.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Basis2 {
    cartesian_from_basis: DMat2,
    basis_from_cartesian: DMat2,
}

impl Basis2 {
    /// The Cartesian basis e₀ = (1, 0), e₁ = (0, 1).
    pub const CARTESIAN: Self = Self {
        cartesian_from_basis: DMat2::IDENTITY,
        basis_from_cartesian: DMat2::IDENTITY,
    };

    /// A basis from two vectors; fails when they are linearly dependent (no basis) or not
    /// finite.
    pub fn new(b0: DVec2, b1: DVec2) -> Result<Self> {
        Self::from_matrix(DMat2::from_cols(b0, b1))
    }

    /// A basis whose vectors are the columns of `cartesian_from_basis`.
    pub fn from_matrix(cartesian_from_basis: DMat2) -> Result<Self> {
        let basis_from_cartesian = cartesian_from_basis.checked_inverse()?;
        Ok(Self {
            cartesian_from_basis,
            basis_from_cartesian,
        })
    }

    /// The basis of the coordinate system that `basis_from_cartesian` maps into (Übung 3.3:
    /// given A, the basis vectors are the columns of A⁻¹).
    pub fn from_inverse_matrix(basis_from_cartesian: DMat2) -> Result<Self> {
        Self::from_matrix(basis_from_cartesian.checked_inverse()?)
    }

    /// The basis vectors.
    pub fn vectors(&self) -> [DVec2; 2] {
        [
            self.cartesian_from_basis.x_axis,
            self.cartesian_from_basis.y_axis,
        ]
    }

    /// T: coordinates in this basis → Cartesian.
    pub fn cartesian_from_basis(&self) -> DMat2 {
        self.cartesian_from_basis
    }

    /// T⁻¹: Cartesian → coordinates in this basis.
    pub fn basis_from_cartesian(&self) -> DMat2 {
        self.basis_from_cartesian
    }

    /// The Cartesian vector Σ vᵢ bᵢ for coordinates `v` in this basis.
    pub fn to_cartesian(&self, v_in_basis: DVec2) -> DVec2 {
        self.cartesian_from_basis * v_in_basis
    }

    /// The coordinates in this basis of a Cartesian vector.
    pub fn to_basis(&self, v: DVec2) -> DVec2 {
        self.basis_from_cartesian * v
    }
}

/// The change of basis from K₁ to K₂: M = T₂⁻¹ · T₁ (Skript 3.1.5), so v^{K₂} = M v^{K₁}.
///
/// ```
/// use glam::DVec2;
/// use cgar_math::coords::{Basis2, change_of_basis_2d};
/// let t1 = Basis2::new(DVec2::new(1.0, 1.0), DVec2::new(-1.0, 1.0))?;
/// let t2 = Basis2::new(DVec2::new(1.0, -1.0), DVec2::new(1.0, 1.0))?;
/// let v2 = change_of_basis_2d(&t1, &t2) * DVec2::new(1.0, 1.0);
/// assert!((t2.to_cartesian(v2) - t1.to_cartesian(DVec2::new(1.0, 1.0))).length() < 1e-6);
/// # Ok::<(), cgar_math::MathError>(())
/// ```
pub fn change_of_basis_2d(k1: &Basis2, k2: &Basis2) -> DMat2 {
    k2.basis_from_cartesian * k1.cartesian_from_basis
}

/// A 3D basis (b₀, b₁, b₂), the columns of its matrix T.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Basis3 {
    cartesian_from_basis: DMat3,
    basis_from_cartesian: DMat3,
}

impl Basis3 {
    /// A basis from three vectors; fails when they are linearly dependent.
    pub fn new(b0: DVec3, b1: DVec3, b2: DVec3) -> Result<Self> {
        let cartesian_from_basis = DMat3::from_cols(b0, b1, b2);
        let basis_from_cartesian = cartesian_from_basis.checked_inverse()?;
        Ok(Self {
            cartesian_from_basis,
            basis_from_cartesian,
        })
    }

    /// T: coordinates in this basis → Cartesian.
    pub fn cartesian_from_basis(&self) -> DMat3 {
        self.cartesian_from_basis
    }

    /// T⁻¹: Cartesian → coordinates in this basis.
    pub fn basis_from_cartesian(&self) -> DMat3 {
        self.basis_from_cartesian
    }

    /// Σ vᵢ bᵢ.
    pub fn to_cartesian(&self, v_in_basis: DVec3) -> DVec3 {
        self.cartesian_from_basis * v_in_basis
    }

    /// Coordinates in this basis.
    pub fn to_basis(&self, v: DVec3) -> DVec3 {
        self.basis_from_cartesian * v
    }
}

/// The change of basis K₁ → K₂ in 3D: T₂⁻¹ · T₁.
pub fn change_of_basis_3d(k1: &Basis3, k2: &Basis3) -> DMat3 {
    k2.basis_from_cartesian * k1.cartesian_from_basis
}

/// The 2D camera of Übung 3.5 and the tracking exercise 3.3: its y axis y_c points from the eye
/// to the reference point (the viewing direction), and x_c = (y_c.y, −y_c.x) is y_c turned
/// clockwise, "to the right" (decision 5 of [`crate::lecture_notes`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Camera2d {
    /// The eye point in world coordinates.
    pub eye: DVec2,
    /// The camera's x axis (unit), to the right of the viewing direction.
    pub x_c: DVec2,
    /// The camera's y axis (unit), the viewing direction.
    pub y_c: DVec2,
}

impl Camera2d {
    /// The camera at `eye` looking at `reference`; fails when they coincide.
    pub fn look_at(eye: DVec2, reference: DVec2) -> Result<Self> {
        if !eye.is_finite() || !reference.is_finite() {
            return Err(MathError::NonFinite {
                what: "2D camera eye/reference",
            });
        }
        let y_c = normalize(reference - eye)
            .map_err(|_| MathError::DegenerateCamera("eye and reference point coincide"))?;
        Ok(Self::from_axes(eye, y_c))
    }

    fn from_axes(eye: DVec2, y_c: DVec2) -> Self {
        Self {
            eye,
            x_c: DVec2::new(y_c.y, -y_c.x),
            y_c,
        }
    }

    /// The camera at `eye` looking along `view_dir` (normalised here).
    pub fn with_direction(eye: DVec2, view_dir: DVec2) -> Result<Self> {
        let y_c = normalize(view_dir)
            .map_err(|_| MathError::DegenerateCamera("zero viewing direction"))?;
        Ok(Self::from_axes(eye, y_c))
    }

    /// The homogeneous 3×3 matrix (x_c y_c eye; 0 0 1): camera coordinates → world.
    pub fn world_from_camera(&self) -> DMat3 {
        DMat3::from_cols(
            self.x_c.extend(0.0),
            self.y_c.extend(0.0),
            self.eye.extend(1.0),
        )
    }

    /// Its inverse, world → camera coordinates (an orthonormal frame: Rᵀ and −Rᵀ·eye).
    pub fn camera_from_world(&self) -> DMat3 {
        let rt = mat2_from_rows([self.x_c.to_array(), self.y_c.to_array()]);
        let t = -(rt * self.eye);
        DMat3::from_cols(rt.x_axis.extend(0.0), rt.y_axis.extend(0.0), t.extend(1.0))
    }

    /// A point given in camera coordinates, in world coordinates: eye + x·x_c + y·y_c.
    pub fn to_world(&self, p_in_camera: DVec2) -> DVec2 {
        self.eye + self.x_c * p_in_camera.x + self.y_c * p_in_camera.y
    }

    /// A world point in camera coordinates: ((p − eye)·x_c, (p − eye)·y_c).
    pub fn to_camera(&self, p_in_world: DVec2) -> DVec2 {
        let d = p_in_world - self.eye;
        DVec2::new(d.dot(self.x_c), d.dot(self.y_c))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    /// Skript 3.1.2's squeezed basis b₀ = (1, 0), b₁ = (0, 0.5): T has them as columns, and
    /// the Cartesian (1, 1) has coordinates (1, 2) in it, by hand.
    #[test]
    fn basis_matrix_and_coordinates_by_hand() {
        let b = Basis2::new(DVec2::X, DVec2::new(0.0, 0.5)).unwrap();
        assert_eq!(
            b.cartesian_from_basis(),
            DMat2::from_cols(DVec2::X, DVec2::new(0.0, 0.5))
        );
        assert_eq!(b.to_basis(DVec2::new(1.0, 1.0)), DVec2::new(1.0, 2.0));
        assert_eq!(b.to_cartesian(DVec2::new(1.0, 2.0)), DVec2::new(1.0, 1.0));
    }

    /// A 2D camera at (1, 1) looking along +x: x_c = (0, −1); the camera point (0.5, 2) is
    /// eye + 0.5·x_c + 2·y_c = (3, 0.5), by hand; a non-finite eye is named as such.
    #[test]
    fn camera_2d_to_world_by_hand() {
        let cam = Camera2d::look_at(DVec2::new(1.0, 1.0), DVec2::new(4.0, 1.0)).unwrap();
        assert!((cam.to_world(DVec2::new(0.5, 2.0)) - DVec2::new(3.0, 0.5)).length() < 1e-12);
        for (eye, reference) in [
            (DVec2::NAN, DVec2::X),
            (DVec2::ZERO, DVec2::new(f64::INFINITY, 0.0)),
        ] {
            assert!(matches!(
                Camera2d::look_at(eye, reference),
                Err(MathError::NonFinite { .. })
            ));
        }
    }

    /// 3D bases by hand: K₁ = columns (1,0,0), (1,1,0), (0,0,2); K₂ = 2·I. The point with
    /// K₁ coordinates (1, 2, 3) is (1 + 2, 2, 6) = (3, 2, 6) in Cartesian, (1.5, 1, 3) in K₂;
    /// to_basis inverts to_cartesian; dependent vectors are an error.
    #[test]
    fn bases_in_3d_by_hand() {
        let k1 = Basis3::new(
            DVec3::X,
            DVec3::new(1.0, 1.0, 0.0),
            DVec3::new(0.0, 0.0, 2.0),
        )
        .unwrap();
        let k2 = Basis3::new(DVec3::X * 2.0, DVec3::Y * 2.0, DVec3::Z * 2.0).unwrap();
        let v = DVec3::new(1.0, 2.0, 3.0);
        assert_eq!(k1.to_cartesian(v), DVec3::new(3.0, 2.0, 6.0));
        assert!((k1.to_basis(DVec3::new(3.0, 2.0, 6.0)) - v).length() < 1e-12);
        let m = change_of_basis_3d(&k1, &k2);
        assert!((m * v - DVec3::new(1.5, 1.0, 3.0)).length() < 1e-12);
        assert!(
            (k1.basis_from_cartesian() * k1.cartesian_from_basis() - DMat3::IDENTITY)
                .to_cols_array()
                .iter()
                .all(|x| x.abs() < 1e-12)
        );
        assert!(Basis3::new(DVec3::X, DVec3::Y, DVec3::X + DVec3::Y).is_err());
        assert!(Basis3::new(DVec3::X, DVec3::Y, DVec3::new(0.0, 0.0, f64::NAN)).is_err());
    }

    #[test]
    fn lecture_example_3_1_5() {
        let t1 = Basis2::new(DVec2::new(1.0, 1.0), DVec2::new(-1.0, 1.0)).unwrap();
        let t2 = Basis2::new(DVec2::new(1.0, -1.0), DVec2::new(1.0, 1.0)).unwrap();
        // The lecture's T₂⁻¹ = ½((1, −1), (1, 1)).
        let want = mat2_from_rows([[0.5, -0.5], [0.5, 0.5]]);
        assert!(t2.basis_from_cartesian().abs_diff_eq(want, 1e-6));
        let v = DVec2::new(1.0, 1.0);
        assert_eq!(t1.to_cartesian(v), DVec2::new(0.0, 2.0));
        let v2 = change_of_basis_2d(&t1, &t2) * v;
        assert!((v2 - DVec2::new(-1.0, 1.0)).length() < 1e-6);
    }

    #[test]
    fn dependent_vectors_are_no_basis() {
        assert!(Basis2::new(DVec2::new(1.0, 2.0), DVec2::new(2.0, 4.0)).is_err());
        assert!(Basis3::new(DVec3::X, DVec3::Y, DVec3::X + DVec3::Y).is_err());
        assert!(Camera2d::look_at(DVec2::ONE, DVec2::ONE).is_err());
        assert!(Camera2d::look_at(DVec2::NAN, DVec2::ONE).is_err());
    }

    #[test]
    fn camera_2d_frame_is_consistent() {
        let cam = Camera2d::look_at(DVec2::new(3.0, 3.0), DVec2::new(4.0, 4.0)).unwrap();
        // x_c is y_c turned clockwise: a right-handed (x, y) frame.
        assert!((cam.x_c.perp_dot(cam.y_c) - 1.0).abs() < 1e-6);
        let p = DVec2::new(0.25, 1.0);
        let w = cam.to_world(p);
        let m = cam.world_from_camera() * p.extend(1.0);
        assert!((m.truncate() - w).length() < 1e-6);
        assert!((cam.to_camera(w) - p).length() < 1e-5);
        let back = cam.camera_from_world() * cam.world_from_camera();
        assert!(back.abs_diff_eq(DMat3::IDENTITY, 1e-6));
    }

    proptest! {
        #[test]
        fn change_of_basis_round_trip(a in prop::array::uniform4(-5.0f64..5.0),
                                      b in prop::array::uniform4(-5.0f64..5.0),
                                      v in prop::array::uniform2(-10.0f64..10.0)) {
            let m1 = DMat2::from_cols_array(&a);
            let m2 = DMat2::from_cols_array(&b);
            prop_assume!(m1.determinant().abs() > 0.5 && m2.determinant().abs() > 0.5);
            let k1 = Basis2::from_matrix(m1).unwrap();
            let k2 = Basis2::from_matrix(m2).unwrap();
            let v = DVec2::from(v);
            let there = change_of_basis_2d(&k1, &k2) * v;
            let back = change_of_basis_2d(&k2, &k1) * there;
            prop_assert!((back - v).length() <= 1e-3 * v.length().max(1.0));
            // both describe the same Cartesian point
            prop_assert!((k2.to_cartesian(there) - k1.to_cartesian(v)).length()
                <= 1e-3 * v.length().max(1.0) * 25.0);
        }
    }
}
