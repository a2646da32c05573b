//! Matrices (Skript 2.1): a general n×m [`Matrix`] for the lecture's arithmetic (transpose,
//! product, determinant, inverse, solving A x = b), the 2×2 inverse by the lecture's formula,
//! checked inverses of glam's square matrices, and scaling/rotation matrices.
//!
//! glam stores matrices column-major and multiplies column vectors (`M * v`); [`Matrix`] is
//! row-major because the lecture writes matrices as rows, and [`Matrix::to_rows`] gives that
//! form back.

use glam::{DMat2, DMat3, DMat4, Mat2, Mat3, Mat4};

use crate::error::{MathError, Result};

/// A dense n×m matrix of `f64`, stored row-major: entry a_{i,j} is row i, column j (Skript 2.1).
#[derive(Debug, Clone, PartialEq)]
pub struct Matrix {
    rows: usize,
    cols: usize,
    data: Vec<f64>,
}

impl Matrix {
    /// A matrix from its rows. Fails when the rows have different lengths, there are none, or
    /// an entry is not finite.
    ///
    /// ```
    /// use cgar_math::matrix::Matrix;
    /// let a = Matrix::from_rows(&[&[1.0, 2.0, 3.0], &[4.0, 5.0, 6.0]])?;
    /// assert_eq!(a.transpose().to_rows(), vec![vec![1.0, 4.0], vec![2.0, 5.0], vec![3.0, 6.0]]);
    /// # Ok::<(), cgar_math::MathError>(())
    /// ```
    pub fn from_rows(rows: &[&[f64]]) -> Result<Self> {
        let n = rows.len();
        let m = rows.first().map_or(0, |r| r.len());
        if n == 0 || m == 0 {
            return Err(MathError::DimensionMismatch {
                operation: "Matrix::from_rows",
                expected: "at least one row and one column".into(),
                found: format!("{n} rows of {m} columns"),
            });
        }
        let mut data = Vec::with_capacity(n * m);
        for (i, r) in rows.iter().enumerate() {
            if r.len() != m {
                return Err(MathError::DimensionMismatch {
                    operation: "Matrix::from_rows",
                    expected: format!("{m} columns in every row"),
                    found: format!("{} columns in row {i}", r.len()),
                });
            }
            data.extend_from_slice(r);
        }
        Self::new(n, m, data)
    }

    /// A `rows`×`cols` matrix from row-major data.
    pub fn new(rows: usize, cols: usize, data: Vec<f64>) -> Result<Self> {
        if rows == 0 || cols == 0 || data.len() != rows * cols {
            return Err(MathError::DimensionMismatch {
                operation: "Matrix::new",
                expected: format!("{rows}×{cols} = {} entries", rows * cols),
                found: format!("{} entries", data.len()),
            });
        }
        if data.iter().any(|x| !x.is_finite()) {
            return Err(MathError::NonFinite {
                what: "matrix entry",
            });
        }
        Ok(Self { rows, cols, data })
    }

    /// The n×n identity I.
    pub fn identity(n: usize) -> Result<Self> {
        let mut data = vec![0.0; n * n];
        for i in 0..n {
            data[i * n + i] = 1.0;
        }
        Self::new(n, n, data)
    }

    /// A column vector (n×1).
    pub fn column(v: &[f64]) -> Result<Self> {
        Self::new(v.len(), 1, v.to_vec())
    }

    /// Number of rows n.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Number of columns m.
    pub fn cols(&self) -> usize {
        self.cols
    }

    /// Entry a_{i,j}, `None` outside the matrix.
    pub fn get(&self, i: usize, j: usize) -> Option<f64> {
        (i < self.rows && j < self.cols).then(|| self.data[i * self.cols + j])
    }

    /// The rows as vectors, the lecture's way of writing a matrix.
    pub fn to_rows(&self) -> Vec<Vec<f64>> {
        self.data.chunks(self.cols).map(<[f64]>::to_vec).collect()
    }

    /// The transpose, Aᵀ_{i,j} = A_{j,i} (Skript 2.1.1).
    pub fn transpose(&self) -> Self {
        let mut data = Vec::with_capacity(self.data.len());
        for j in 0..self.cols {
            for i in 0..self.rows {
                data.push(self.data[i * self.cols + j]);
            }
        }
        Self {
            rows: self.cols,
            cols: self.rows,
            data,
        }
    }

    /// The product C = A·B with C_{i,j} = A_{i,*} · B_{*,j} (Skript 2.1.2); fails unless A has
    /// as many columns as B has rows.
    pub fn mul(&self, b: &Matrix) -> Result<Matrix> {
        if self.cols != b.rows {
            return Err(MathError::DimensionMismatch {
                operation: "matrix product",
                expected: format!("{} rows in the right factor", self.cols),
                found: format!("{}×{}", b.rows, b.cols),
            });
        }
        let mut data = vec![0.0; self.rows * b.cols];
        for i in 0..self.rows {
            for k in 0..self.cols {
                let a = self.data[i * self.cols + k];
                for j in 0..b.cols {
                    data[i * b.cols + j] += a * b.data[k * b.cols + j];
                }
            }
        }
        Ok(Matrix {
            rows: self.rows,
            cols: b.cols,
            data,
        })
    }

    /// The matrix–vector product M·v, the special case l = 1 of the product (Skript 2.1.2).
    pub fn mul_vec(&self, v: &[f64]) -> Result<Vec<f64>> {
        Ok(self.mul(&Matrix::column(v)?)?.data)
    }

    fn require_square(&self, operation: &'static str) -> Result<()> {
        if self.rows == self.cols {
            Ok(())
        } else {
            Err(MathError::DimensionMismatch {
                operation,
                expected: "a square matrix".into(),
                found: format!("{}×{}", self.rows, self.cols),
            })
        }
    }

    fn max_abs(&self) -> f64 {
        self.data.iter().fold(0.0f64, |m, x| m.max(x.abs()))
    }

    /// The determinant, by LU decomposition with partial pivoting (ad − bc for 2×2).
    pub fn determinant(&self) -> Result<f64> {
        self.require_square("determinant")?;
        let n = self.rows;
        let mut a = self.data.clone();
        let mut det = 1.0;
        for c in 0..n {
            let p = (c..n)
                .max_by(|&x, &y| a[x * n + c].abs().total_cmp(&a[y * n + c].abs()))
                .unwrap_or(c);
            if a[p * n + c] == 0.0 {
                return Ok(0.0);
            }
            if p != c {
                for j in 0..n {
                    a.swap(c * n + j, p * n + j);
                }
                det = -det;
            }
            let piv = a[c * n + c];
            det *= piv;
            for r in c + 1..n {
                let f = a[r * n + c] / piv;
                for j in c..n {
                    a[r * n + j] -= f * a[c * n + j];
                }
            }
        }
        Ok(det)
    }

    /// The inverse A⁻¹ with A·A⁻¹ = I = A⁻¹·A (Skript 2.1.3), by Gauss–Jordan elimination with
    /// partial pivoting. Fails with [`MathError::Singular`] when a pivot vanishes relative to
    /// the matrix's largest entry (tolerance 1e-12), so near-singular input is an error rather
    /// than a matrix of huge garbage.
    pub fn inverse(&self) -> Result<Matrix> {
        self.require_square("inverse")?;
        let n = self.rows;
        let rhs = Matrix::identity(n)?;
        self.solve_matrix(&rhs)
    }

    /// Solves A·x = b for x (Skript 2.1.3: x = A⁻¹ b), without forming the inverse.
    pub fn solve(&self, b: &[f64]) -> Result<Vec<f64>> {
        self.require_square("solve")?;
        if b.len() != self.rows {
            return Err(MathError::DimensionMismatch {
                operation: "solve",
                expected: format!("a right-hand side of length {}", self.rows),
                found: format!("length {}", b.len()),
            });
        }
        Ok(self.solve_matrix(&Matrix::column(b)?)?.data)
    }

    fn solve_matrix(&self, rhs: &Matrix) -> Result<Matrix> {
        let n = self.rows;
        let m = rhs.cols;
        let mut a = self.data.clone();
        let mut x = rhs.data.clone();
        let scale = self.max_abs();
        if scale == 0.0 {
            return Err(MathError::Singular {
                determinant: 0.0,
                scale,
            });
        }
        let tol = 1e-12 * scale;
        for c in 0..n {
            let p = (c..n)
                .max_by(|&i, &j| a[i * n + c].abs().total_cmp(&a[j * n + c].abs()))
                .unwrap_or(c);
            let piv = a[p * n + c];
            if piv.abs() <= tol {
                return Err(MathError::Singular {
                    determinant: self.determinant().unwrap_or(0.0),
                    scale,
                });
            }
            if p != c {
                for j in 0..n {
                    a.swap(c * n + j, p * n + j);
                }
                for j in 0..m {
                    x.swap(c * m + j, p * m + j);
                }
            }
            for j in 0..n {
                a[c * n + j] /= piv;
            }
            for j in 0..m {
                x[c * m + j] /= piv;
            }
            for r in 0..n {
                if r == c {
                    continue;
                }
                let f = a[r * n + c];
                if f == 0.0 {
                    continue;
                }
                for j in 0..n {
                    a[r * n + j] -= f * a[c * n + j];
                }
                for j in 0..m {
                    x[r * m + j] -= f * x[c * m + j];
                }
            }
        }
        Matrix::new(n, m, x)
    }
}

/// The 2×2 inverse by the lecture's formula (Skript 2.1.3):
/// M⁻¹ = 1/det(M) · ((d, −b), (−c, a)) with det(M) = ad − bc.
///
/// Fails with [`MathError::Singular`] when |det| ≤ 1e-12 · (largest entry)².
///
/// ```
/// use glam::DMat2;
/// use cgar_math::matrix::inverse_2x2;
/// // The fish/apple system: ((1, 1), (1, −2)); glam takes columns.
/// let a = DMat2::from_cols_array(&[1.0, 1.0, 1.0, -2.0]);
/// let x = inverse_2x2(a)? * glam::DVec2::new(18.0, 0.0);
/// assert!((x - glam::DVec2::new(12.0, 6.0)).length() < 1e-12);
/// # Ok::<(), cgar_math::MathError>(())
/// ```
pub fn inverse_2x2(m: DMat2) -> Result<DMat2> {
    if !m.is_finite() {
        return Err(MathError::NonFinite { what: "matrix" });
    }
    // glam is column-major: x_axis = (a, c), y_axis = (b, d).
    let (a, c) = (m.x_axis.x, m.x_axis.y);
    let (b, d) = (m.y_axis.x, m.y_axis.y);
    let det = a * d - b * c;
    let scale = a.abs().max(b.abs()).max(c.abs()).max(d.abs());
    if det.abs() <= 1e-12 * scale * scale || scale == 0.0 {
        return Err(MathError::Singular {
            determinant: det,
            scale: scale * scale,
        });
    }
    let k = 1.0 / det;
    Ok(DMat2::from_cols_array(&[k * d, -k * c, -k * b, k * a]))
}

/// Inverses of glam's square matrices that fail on singular input instead of returning
/// infinities (glam's own `inverse` does not check).
///
/// The test is relative: |det| ≤ tol · sᴺ with s the largest entry and tol = 64 ε (f32:
/// 7.6e-6, f64: 1.4e-14).
pub trait CheckedInverse: Sized {
    /// The checked inverse.
    fn checked_inverse(&self) -> Result<Self>;
}

macro_rules! impl_checked_inverse {
    ($m:ty, $s:ty, $n:expr) => {
        impl CheckedInverse for $m {
            fn checked_inverse(&self) -> Result<Self> {
                if !self.is_finite() {
                    return Err(MathError::NonFinite { what: "matrix" });
                }
                let scale = self
                    .to_cols_array()
                    .iter()
                    .fold(0.0 as $s, |m, x| m.max(x.abs()));
                let det = self.determinant();
                let bound = (64.0 * <$s>::EPSILON) * scale.powi($n);
                if scale == 0.0 || det.abs() <= bound {
                    return Err(MathError::Singular {
                        determinant: det as f64,
                        scale: scale.powi($n) as f64,
                    });
                }
                Ok(self.inverse())
            }
        }
    };
}
impl_checked_inverse!(Mat2, f32, 2);
impl_checked_inverse!(Mat3, f32, 3);
impl_checked_inverse!(Mat4, f32, 4);
impl_checked_inverse!(DMat2, f64, 2);
impl_checked_inverse!(DMat3, f64, 3);
impl_checked_inverse!(DMat4, f64, 4);

macro_rules! square_matrices {
    ($s:ident, $v2:ident, $v3:ident, $m2:ident, $m3:ident, $m4:ident) => {
        use glam::{$m2, $m3, $m4, $v2, $v3};

        /// The rows of a glam 2×2 matrix (glam stores columns).
        pub fn rows_2(m: $m2) -> [[$s; 2]; 2] {
            m.transpose().to_cols_array_2d()
        }

        /// The rows of a glam 3×3 matrix.
        pub fn rows_3(m: $m3) -> [[$s; 3]; 3] {
            m.transpose().to_cols_array_2d()
        }

        /// The rows of a glam 4×4 matrix.
        pub fn rows_4(m: $m4) -> [[$s; 4]; 4] {
            m.transpose().to_cols_array_2d()
        }

        /// A 2×2 matrix from its rows, as the lecture writes it.
        pub fn mat2_from_rows(r: [[$s; 2]; 2]) -> $m2 {
            $m2::from_cols_array_2d(&r).transpose()
        }

        /// A 3×3 matrix from its rows.
        pub fn mat3_from_rows(r: [[$s; 3]; 3]) -> $m3 {
            $m3::from_cols_array_2d(&r).transpose()
        }

        /// A 4×4 matrix from its rows.
        pub fn mat4_from_rows(r: [[$s; 4]; 4]) -> $m4 {
            $m4::from_cols_array_2d(&r).transpose()
        }

        /// The 2D scaling matrix ((a, 0), (0, b)) (Skript 2.1.4).
        pub fn mat2_scaling(a: $s, b: $s) -> $m2 {
            $m2::from_diagonal($v2::new(a, b))
        }

        /// The 3D scaling matrix diag(a, b, c).
        pub fn mat3_scaling(s: $v3) -> $m3 {
            $m3::from_diagonal(s)
        }

        /// The 2D rotation by φ radians counter-clockwise, ((cos φ, −sin φ), (sin φ, cos φ))
        /// (Skript 2.1.5).
        pub fn mat2_rotation(phi: $s) -> $m2 {
            let (s, c) = phi.sin_cos();
            mat2_from_rows([[c, -s], [s, c]])
        }

        /// R_x(φ) = ((1, 0, 0), (0, cos φ, −sin φ), (0, sin φ, cos φ)) (Skript 2.1.5).
        pub fn mat3_rotation_x(phi: $s) -> $m3 {
            let (s, c) = phi.sin_cos();
            mat3_from_rows([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])
        }

        /// R_y(φ) = ((cos φ, 0, sin φ), (0, 1, 0), (−sin φ, 0, cos φ)) (Skript 2.1.5).
        pub fn mat3_rotation_y(phi: $s) -> $m3 {
            let (s, c) = phi.sin_cos();
            mat3_from_rows([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])
        }

        /// R_z(φ) = ((cos φ, −sin φ, 0), (sin φ, cos φ, 0), (0, 0, 1)) (Skript 2.1.5).
        pub fn mat3_rotation_z(phi: $s) -> $m3 {
            let (s, c) = phi.sin_cos();
            mat3_from_rows([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])
        }
    };
}

/// Row conversions, scaling and rotation matrices in `f32` (also re-exported at
/// [`crate::matrix`]'s top level).
pub mod f32 {
    square_matrices!(f32, Vec2, Vec3, Mat2, Mat3, Mat4);
}

/// Row conversions, scaling and rotation matrices in `f64`.
pub mod f64 {
    square_matrices!(f64, DVec2, DVec3, DMat2, DMat3, DMat4);
}

pub use self::f32::*;

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{Vec2, Vec3};
    use proptest::prelude::*;

    fn close(a: &Matrix, b: &Matrix, tol: f64) -> bool {
        a.rows == b.rows
            && a.cols == b.cols
            && a.data
                .iter()
                .zip(&b.data)
                .all(|(x, y)| (x - y).abs() <= tol)
    }

    #[test]
    fn lecture_examples() {
        let a = Matrix::from_rows(&[&[2.0, 1.0], &[5.0, 3.0]]).unwrap();
        let b = Matrix::from_rows(&[&[-1.0, 1.0], &[-2.0, 2.0]]).unwrap();
        assert_eq!(
            a.mul(&b).unwrap().to_rows(),
            vec![vec![-4.0, 4.0], vec![-11.0, 11.0]]
        );
        assert_eq!(a.mul_vec(&[2.0, 3.0]).unwrap(), vec![7.0, 19.0]);
        let inv = a.inverse().unwrap();
        let want = Matrix::from_rows(&[&[3.0, -1.0], &[-5.0, 2.0]]).unwrap();
        assert!(close(&inv, &want, 1e-12));
        let fish = Matrix::from_rows(&[&[1.0, 1.0], &[1.0, -2.0]]).unwrap();
        assert!((fish.determinant().unwrap() + 3.0).abs() < 1e-12);
        let x = fish.solve(&[18.0, 0.0]).unwrap();
        assert!((x[0] - 12.0).abs() < 1e-12 && (x[1] - 6.0).abs() < 1e-12);
    }

    #[test]
    fn singular_and_mismatched_are_errors() {
        let s = Matrix::from_rows(&[&[1.0, 2.0], &[2.0, 4.0]]).unwrap();
        assert!(matches!(s.inverse(), Err(MathError::Singular { .. })));
        assert!(matches!(
            s.solve(&[1.0, 1.0]),
            Err(MathError::Singular { .. })
        ));
        let near = Matrix::from_rows(&[&[1.0, 2.0], &[1.0, 2.0 + 1e-15]]).unwrap();
        assert!(near.inverse().is_err());
        let r = Matrix::from_rows(&[&[1.0, 2.0, 3.0]]).unwrap();
        assert!(matches!(
            r.inverse(),
            Err(MathError::DimensionMismatch { .. })
        ));
        assert!(r.mul(&r).is_err());
        assert!(Matrix::from_rows(&[&[1.0], &[1.0, 2.0]]).is_err());
        assert!(Matrix::from_rows(&[&[f64::NAN]]).is_err());
        assert!(inverse_2x2(DMat2::from_cols_array(&[1.0, 2.0, 2.0, 4.0])).is_err());
        assert!(inverse_2x2(DMat2::ZERO).is_err());
        assert!(Mat4::ZERO.checked_inverse().is_err());
        assert!(
            Mat3::from_cols(Vec3::X, Vec3::X, Vec3::Z)
                .checked_inverse()
                .is_err()
        );
        assert!(Mat4::IDENTITY.checked_inverse().is_ok());
    }

    #[test]
    fn rotations_match_glam() {
        for phi in [-2.0f32, -0.3, 0.0, 0.7, 3.0] {
            assert!(mat3_rotation_x(phi).abs_diff_eq(Mat3::from_rotation_x(phi), 1e-6));
            assert!(mat3_rotation_y(phi).abs_diff_eq(Mat3::from_rotation_y(phi), 1e-6));
            assert!(mat3_rotation_z(phi).abs_diff_eq(Mat3::from_rotation_z(phi), 1e-6));
            assert!(mat2_rotation(phi).abs_diff_eq(Mat2::from_angle(phi), 1e-6));
        }
        assert_eq!(
            mat2_scaling(0.5, 3.0) * Vec2::new(2.0, 2.0),
            Vec2::new(1.0, 6.0)
        );
    }

    /// The singular test is relative to the matrix's largest entry: the same nearly singular
    /// matrix is refused at every scale (its last pivot is 1e-14 of the scale, below 1e-12).
    #[test]
    fn near_singularity_is_judged_relative_to_the_scale() {
        for s in [1e-3, 1.0, 1e3, 1e6] {
            let m = Matrix::from_rows(&[&[s, 2.0 * s], &[s, 2.0 * s * (1.0 + 5e-15)]]).unwrap();
            assert!(
                matches!(m.inverse(), Err(MathError::Singular { .. })),
                "scale {s}"
            );
            let ok = Matrix::from_rows(&[&[s, 2.0 * s], &[s, 3.0 * s]]).unwrap();
            assert!(ok.inverse().is_ok(), "scale {s}");
            // the lecture's 2×2 formula judges alike, det against (largest entry)², and says so
            let (a, b, c, d) = (s, 2.0 * s, s, 2.0 * s * (1.0 + 5e-15));
            match inverse_2x2(DMat2::from_cols_array(&[a, c, b, d])) {
                Err(MathError::Singular { determinant, scale }) => {
                    assert_eq!(determinant, a * d - b * c);
                    assert_eq!(scale, d * d, "the largest entry squared");
                }
                other => panic!("scale {s}: {other:?}"),
            }
            assert!(inverse_2x2(DMat2::from_cols_array(&[s, s, 2.0 * s, 3.0 * s])).is_ok());
        }
    }

    /// The shape and entries of a 2×3 matrix, and the edges where `get` stops.
    #[test]
    fn shape_and_entries_by_hand() {
        let a = Matrix::from_rows(&[&[1.0, 2.0, 3.0], &[4.0, 5.0, 6.0]]).unwrap();
        assert_eq!((a.rows(), a.cols()), (2, 3));
        assert_eq!((a.transpose().rows(), a.transpose().cols()), (3, 2));
        assert_eq!(a.get(0, 1), Some(2.0));
        assert_eq!(a.get(1, 2), Some(6.0));
        // one past the last row, one past the last column, both
        assert_eq!(a.get(2, 0), None);
        assert_eq!(a.get(0, 3), None);
        assert_eq!(a.get(1, 3), None);
        assert_eq!(a.get(2, 3), None);
        // a row of no columns is refused by from_rows itself, naming it
        for empty in [&[][..], &[&[][..]][..]] {
            match Matrix::from_rows(empty) {
                Err(MathError::DimensionMismatch { operation, .. }) => {
                    assert_eq!(operation, "Matrix::from_rows")
                }
                other => panic!("expected DimensionMismatch, got {other:?}"),
            }
        }
    }

    /// Determinants by Sarrus' rule and by permutation parity (Skript 2.1.3), on matrices
    /// whose largest entry of a column is off the diagonal, so every row swap, its sign and
    /// each elimination factor count.
    #[test]
    fn determinants_by_hand() {
        // a11a22a33 + a12a23a31 + a13a21a32 − a13a22a31 − a11a23a32 − a12a21a33
        // = 2·3·(−2) + (−1)·4·5 + 0 − 0 − 2·4·0 − (−1)·1·(−2) = −12 − 20 − 2 = −34
        let a =
            Matrix::from_rows(&[&[2.0, -1.0, 0.0], &[1.0, 3.0, 4.0], &[5.0, 0.0, -2.0]]).unwrap();
        assert!((a.determinant().unwrap() + 34.0).abs() < 1e-12);
        // D·P with the 3-cycle (0 → 1 → 2 → 0): an even permutation, det = 2·3·5
        let cycle =
            Matrix::from_rows(&[&[0.0, 2.0, 0.0], &[0.0, 0.0, 3.0], &[5.0, 0.0, 0.0]]).unwrap();
        assert!((cycle.determinant().unwrap() - 30.0).abs() < 1e-12);
        // one transposition (rows 1 and 3 of a 4×4): det = −1·2·3·4
        let swap = Matrix::from_rows(&[
            &[1.0, 0.0, 0.0, 0.0],
            &[0.0, 0.0, 0.0, 2.0],
            &[0.0, 0.0, 3.0, 0.0],
            &[0.0, 4.0, 0.0, 0.0],
        ])
        .unwrap();
        assert!((swap.determinant().unwrap() + 24.0).abs() < 1e-12);
        // a zero column: 0 exactly, without dividing by it
        let z = Matrix::from_rows(&[&[1.0, 0.0, 2.0], &[3.0, 0.0, 4.0], &[5.0, 0.0, 6.0]]).unwrap();
        assert_eq!(z.determinant().unwrap(), 0.0);
    }

    proptest! {
        /// glam's cofactor expansion is an independent oracle for the LU determinant.
        #[test]
        fn determinant_matches_glam(e in prop::collection::vec(-4.0f64..4.0, 16)) {
            let lu = Matrix::new(4, 4, e.clone()).unwrap().determinant().unwrap();
            let cofactor = DMat4::from_cols_array(&<[f64; 16]>::try_from(e).unwrap()).determinant();
            prop_assert!((lu - cofactor).abs() <= 1e-10 * cofactor.abs().max(1.0), "{lu} vs {cofactor}");
        }

        /// A generalised permutation matrix (one non-zero per row and column) has exactly one
        /// usable pivot in each column at each step: any other choice is a zero pivot, and a
        /// wrong row swap scrambles the answer. Its inverse is known in closed form:
        /// (D·P)⁻¹ has entry 1/d at the transposed position.
        #[test]
        fn permutations_need_every_pivot_and_swap_right(
            perm in Just((0..5).collect::<Vec<usize>>()).prop_shuffle(),
            d in prop::collection::vec(prop_oneof![-8.0f64..-0.5, 0.5f64..8.0], 5),
        ) {
            let mut data = vec![0.0; 25];
            for (r, &c) in perm.iter().enumerate() {
                data[r * 5 + c] = d[r];
            }
            let m = Matrix::new(5, 5, data).unwrap();
            let inv = m.inverse().unwrap();
            for (r, &c) in perm.iter().enumerate() {
                for k in 0..5 {
                    let want = if k == r { 1.0 / d[r] } else { 0.0 };
                    prop_assert!((inv.get(c, k).unwrap() - want).abs() < 1e-12);
                }
            }
            // and A·x = b returns x: b_r = d_r · x_{perm(r)}
            let x: Vec<f64> = (0..5).map(|i| i as f64 - 1.5).collect();
            let b: Vec<f64> = perm.iter().enumerate().map(|(r, &c)| d[r] * x[c]).collect();
            let got = m.solve(&b).unwrap();
            for (g, w) in got.iter().zip(&x) {
                prop_assert!((g - w).abs() < 1e-12, "{:?} vs {:?}", got, x);
            }
        }

        #[test]
        fn inverse_round_trip(entries in prop::collection::vec(-10.0f64..10.0, 16)) {
            // Diagonally dominant: well conditioned by construction.
            let mut d = entries.clone();
            for i in 0..4 { d[i * 4 + i] += 45.0_f64.copysign(d[i * 4 + i]); }
            let m = Matrix::new(4, 4, d).unwrap();
            let inv = m.inverse().unwrap();
            let id = Matrix::identity(4).unwrap();
            prop_assert!(close(&m.mul(&inv).unwrap(), &id, 1e-12));
            prop_assert!(close(&inv.mul(&m).unwrap(), &id, 1e-12));
        }

        #[test]
        fn inverse_2x2_matches_general(a in -10.0f64..10.0, b in -10.0f64..10.0,
                                       c in -10.0f64..10.0, d in -10.0f64..10.0) {
            prop_assume!((a * d - b * c).abs() > 1e-3);
            let lecture = inverse_2x2(DMat2::from_cols_array(&[a, c, b, d])).unwrap();
            let general = Matrix::from_rows(&[&[a, b], &[c, d]]).unwrap().inverse().unwrap();
            let rows = lecture.transpose().to_cols_array_2d();
            for (i, row) in rows.iter().enumerate() {
                for (j, r) in row.iter().enumerate() {
                    let g = general.get(i, j).unwrap();
                    prop_assert!((r - g).abs() <= 1e-9 * g.abs().max(1.0));
                }
            }
        }

        #[test]
        fn transpose_of_product(a in prop::collection::vec(-5.0f64..5.0, 6),
                                b in prop::collection::vec(-5.0f64..5.0, 6)) {
            let a = Matrix::new(2, 3, a).unwrap();
            let b = Matrix::new(3, 2, b).unwrap();
            let lhs = a.mul(&b).unwrap().transpose();
            let rhs = b.transpose().mul(&a.transpose()).unwrap();
            prop_assert!(close(&lhs, &rhs, 1e-12));
        }
    }
}
