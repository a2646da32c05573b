//! Small fixed-size dense linear algebra for pose estimation: a cyclic Jacobi eigensolver for
//! symmetric matrices, Gaussian elimination with partial pivoting, and the rotation nearest
//! to a 3×3 matrix. Sizes are const generics so every loop is unrolled-friendly and nothing
//! allocates.

// Index loops mirror the matrix formulas they implement; `!(x > 0.0)` is meant: NaN fails it.
#![allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]

use glam::{DMat3, DQuat, DVec3};

use crate::error::{MathError, Result};

/// Eigen-decomposition of a symmetric N×N matrix by cyclic Jacobi rotations: returns the
/// eigenvalues (ascending) and the eigenvectors as the matching columns `v[.][k]`.
///
/// Jacobi is slow for large N but unconditionally stable and accurate to the last bits for
/// the 4×4 … 12×12 matrices of DLT and Horn's method.
pub(crate) fn sym_eigen<const N: usize>(mut a: [[f64; N]; N]) -> ([f64; N], [[f64; N]; N]) {
    let mut v = [[0.0; N]; N];
    for (i, row) in v.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    for _sweep in 0..60 {
        let mut off = 0.0;
        let mut diag = 0.0;
        for i in 0..N {
            diag += a[i][i] * a[i][i];
            for j in i + 1..N {
                off += a[i][j] * a[i][j];
            }
        }
        if off <= 1e-30 * diag.max(1e-300) {
            break;
        }
        for p in 0..N {
            for q in p + 1..N {
                let apq = a[p][q];
                if apq.abs() < 1e-300 {
                    continue;
                }
                let theta = (a[q][q] - a[p][p]) / (2.0 * apq);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let t = if theta == 0.0 { 1.0 } else { t };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                // A ← Jᵀ A J on rows/columns p, q
                for k in 0..N {
                    let akp = a[k][p];
                    let akq = a[k][q];
                    a[k][p] = c * akp - s * akq;
                    a[k][q] = s * akp + c * akq;
                }
                for k in 0..N {
                    let apk = a[p][k];
                    let aqk = a[q][k];
                    a[p][k] = c * apk - s * aqk;
                    a[q][k] = s * apk + c * aqk;
                }
                for row in v.iter_mut() {
                    let vkp = row[p];
                    let vkq = row[q];
                    row[p] = c * vkp - s * vkq;
                    row[q] = s * vkp + c * vkq;
                }
            }
        }
    }
    // sort ascending
    let mut order = [0usize; N];
    for (i, o) in order.iter_mut().enumerate() {
        *o = i;
    }
    order.sort_by(|&i, &j| a[i][i].total_cmp(&a[j][j]));
    let mut values = [0.0; N];
    let mut vectors = [[0.0; N]; N];
    for (k, &i) in order.iter().enumerate() {
        values[k] = a[i][i];
        for r in 0..N {
            vectors[r][k] = v[r][i];
        }
    }
    (values, vectors)
}

/// The unit eigenvector of the smallest eigenvalue of a symmetric positive semi-definite
/// matrix: by [`inverse_iteration`], or by [`sym_eigen`] when that does not settle. For DLT's
/// 12×12 normal matrix this costs a tenth of Jacobi.
pub(crate) fn smallest_eigenvector<const N: usize>(a: [[f64; N]; N]) -> [f64; N] {
    inverse_iteration(a).unwrap_or_else(|| {
        let (_, v) = sym_eigen(a);
        core::array::from_fn(|i| v[i][0])
    })
}

/// Inverse iteration on the LU factors of a symmetric positive semi-definite matrix: the unit
/// eigenvector of its smallest eigenvalue, once 30 steps from (1, …, 1)/√N change no entry by
/// 10⁻¹³ or more, else `None` (the two smallest eigenvalues too close, or a NaN or overflow
/// in an iterate). Pivots below 10⁻¹⁵ of
/// the largest diagonal entry are clamped to that size, so an exactly singular matrix gives
/// its null vector at once.
fn inverse_iteration<const N: usize>(a: [[f64; N]; N]) -> Option<[f64; N]> {
    let scale = (0..N)
        .map(|i| a[i][i].abs())
        .fold(0.0f64, f64::max)
        .max(1e-300);
    // LU with partial pivoting
    let mut lu = a;
    let mut perm: [usize; N] = core::array::from_fn(|i| i);
    for col in 0..N {
        let mut piv = col;
        for r in col + 1..N {
            if lu[r][col].abs() > lu[piv][col].abs() {
                piv = r;
            }
        }
        lu.swap(col, piv);
        perm.swap(col, piv);
        if lu[col][col].abs() < 1e-15 * scale {
            lu[col][col] = if lu[col][col] < 0.0 { -1e-15 } else { 1e-15 } * scale;
        }
        for r in col + 1..N {
            let f = lu[r][col] / lu[col][col];
            lu[r][col] = f;
            for c in col + 1..N {
                lu[r][c] -= f * lu[col][c];
            }
        }
    }
    let lu_solve = |b: &[f64; N]| -> [f64; N] {
        let mut y = [0.0; N];
        for i in 0..N {
            let mut s = b[perm[i]];
            for j in 0..i {
                s -= lu[i][j] * y[j];
            }
            y[i] = s;
        }
        for i in (0..N).rev() {
            let mut s = y[i];
            for j in i + 1..N {
                s -= lu[i][j] * y[j];
            }
            y[i] = s / lu[i][i];
        }
        y
    };
    let norm = |v: &[f64; N]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
    let mut x = [1.0 / (N as f64).sqrt(); N];
    for _ in 0..30 {
        let y = lu_solve(&x);
        let n = norm(&y);
        if !(n > 0.0) || !n.is_finite() {
            return None;
        }
        let mut y = y.map(|v| v / n);
        let dot: f64 = y.iter().zip(&x).map(|(a, b)| a * b).sum();
        if dot < 0.0 {
            y = y.map(|v| -v);
        }
        let change: f64 = y
            .iter()
            .zip(&x)
            .map(|(a, b)| (a - b).abs())
            .fold(0.0, f64::max);
        x = y;
        if change < 1e-13 {
            return Some(x);
        }
    }
    None
}

/// Solves A x = b by Gaussian elimination with partial pivoting; a pivot below `1e-14` times
/// the largest entry is [`MathError::Singular`].
pub(crate) fn solve<const N: usize>(mut a: [[f64; N]; N], mut b: [f64; N]) -> Result<[f64; N]> {
    let scale = a
        .iter()
        .flatten()
        .fold(0.0f64, |m, v| m.max(v.abs()))
        .max(1e-300);
    for col in 0..N {
        let mut piv = col;
        for r in col + 1..N {
            if a[r][col].abs() > a[piv][col].abs() {
                piv = r;
            }
        }
        if a[piv][col].abs() <= 1e-14 * scale || !a[piv][col].is_finite() {
            return Err(MathError::Singular {
                determinant: a[piv][col],
                scale,
            });
        }
        a.swap(col, piv);
        b.swap(col, piv);
        for r in col + 1..N {
            let f = a[r][col] / a[col][col];
            if f != 0.0 {
                for c in col..N {
                    a[r][c] -= f * a[col][c];
                }
                b[r] -= f * b[col];
            }
        }
    }
    let mut x = [0.0; N];
    for r in (0..N).rev() {
        let mut s = b[r];
        for c in r + 1..N {
            s -= a[r][c] * x[c];
        }
        x[r] = s / a[r][r];
    }
    Ok(x)
}

/// The rotation nearest to `m` in the Frobenius norm (the orthogonal polar factor with
/// det = +1), by Horn's quaternion method: the eigenvector of the largest eigenvalue of a
/// symmetric 4×4 matrix built from `m` (Bar-Itzhack 2000). Works for any `m`, including
/// rank-deficient ones, and always returns a proper rotation.
pub(crate) fn nearest_rotation(m: DMat3) -> DMat3 {
    // m = Σ (rotated ⊗ original); with m's entries m_rc (row r, column c)
    let c = |r: usize, col: usize| m.col(col)[r];
    let (m00, m01, m02) = (c(0, 0), c(0, 1), c(0, 2));
    let (m10, m11, m12) = (c(1, 0), c(1, 1), c(1, 2));
    let (m20, m21, m22) = (c(2, 0), c(2, 1), c(2, 2));
    let k = [
        [m00 + m11 + m22, m21 - m12, m02 - m20, m10 - m01],
        [m21 - m12, m00 - m11 - m22, m01 + m10, m02 + m20],
        [m02 - m20, m01 + m10, -m00 + m11 - m22, m12 + m21],
        [m10 - m01, m02 + m20, m12 + m21, -m00 - m11 + m22],
    ];
    let (_, v) = sym_eigen(k);
    // a column of Jacobi's orthonormal eigenvectors: a unit quaternion unless m had a NaN
    let q = DQuat::from_xyzw(v[1][3], v[2][3], v[3][3], v[0][3]);
    if !q.is_finite() {
        return DMat3::IDENTITY;
    }
    DMat3::from_quat(q.normalize())
}

/// The rotation that turns the z axis onto the unit vector `dir` along the shortest arc.
pub(crate) fn rotation_z_to(dir: DVec3) -> DMat3 {
    let axis = DVec3::Z.cross(dir);
    let s = axis.length();
    let c = dir.z;
    if s < 1e-15 {
        return if c > 0.0 {
            DMat3::IDENTITY
        } else {
            DMat3::from_diagonal(DVec3::new(1.0, -1.0, -1.0))
        };
    }
    DMat3::from_axis_angle(axis / s, s.atan2(c))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn jacobi_reconstructs_a_symmetric_matrix() {
        let a = [
            [4.0, 1.0, -2.0, 0.5],
            [1.0, 3.0, 0.0, 1.0],
            [-2.0, 0.0, 5.0, -1.0],
            [0.5, 1.0, -1.0, 2.0],
        ];
        let (w, v) = sym_eigen(a);
        assert!(w.windows(2).all(|p| p[0] <= p[1]));
        for i in 0..4 {
            for j in 0..4 {
                let r: f64 = (0..4).map(|k| v[i][k] * w[k] * v[j][k]).sum();
                assert!((r - a[i][j]).abs() < 1e-12, "{i}{j}: {r} vs {}", a[i][j]);
            }
        }
    }

    /// Against closed forms: a 2×2 matrix [[a, b], [b, c]] has the eigenvalues
    /// (a + c)/2 ∓ √(((a − c)/2)² + b²); a 4×4 built as Q·diag(w)·Qᵀ from an orthonormal Q
    /// (a rotation in two planes) has w and Q's columns. Each at scales 10⁻²⁰, 1 and 10²⁰,
    /// so that the stopping test cannot be absolute, and with nearly equal diagonal entries
    /// (the rotation angle θ ≈ 0, where a wrong tangent formula turns by ~90° and stalls).
    #[test]
    fn jacobi_against_closed_forms() {
        for scale in [1e-20, 1.0, 1e20] {
            for (a, b, c) in [
                (2.0, 1.0, 5.0),
                (1.0, 1.0, 1.0 + 1e-8),
                (3.0, -0.5, 3.0),
                (-4.0, 2.0, 1.0),
            ] {
                let (a, b, c) = (a * scale, b * scale, c * scale);
                let (w, v) = sym_eigen([[a, b], [b, c]]);
                let m = 0.5 * (a + c);
                let r = (0.25 * (a - c) * (a - c) + b * b).sqrt();
                for (got, want) in w.iter().zip([m - r, m + r]) {
                    assert!(
                        (got - want).abs() <= 1e-14 * r,
                        "{a} {b} {c}: {w:?} vs {want}"
                    );
                }
                // A v = λ v for each column
                for k in 0..2 {
                    let (x, y) = (v[0][k], v[1][k]);
                    assert!((x * x + y * y - 1.0).abs() < 1e-14);
                    assert!((a * x + b * y - w[k] * x).abs() <= 1e-13 * r, "{w:?} {v:?}");
                    assert!((b * x + c * y - w[k] * y).abs() <= 1e-13 * r, "{w:?} {v:?}");
                }
            }
            let (c1, s1, c2, s2) = (0.6, 0.8, 0.28, -0.96);
            let q = [
                [c1, -s1, 0.0, 0.0],
                [s1, c1, 0.0, 0.0],
                [0.0, 0.0, c2, -s2],
                [0.0, 0.0, s2, c2],
            ];
            // and a turn mixing the two planes: rows 1 and 2 by 45°
            let h = std::f64::consts::FRAC_1_SQRT_2;
            let mut q2 = q;
            for col in 0..4 {
                q2[1][col] = h * (q[1][col] - q[2][col]);
                q2[2][col] = h * (q[1][col] + q[2][col]);
            }
            let want = [-3.0, 0.5, 2.0, 7.0].map(|x| x * scale);
            let mut a = [[0.0; 4]; 4];
            for i in 0..4 {
                for j in 0..4 {
                    a[i][j] = (0..4).map(|k| q2[i][k] * want[k] * q2[j][k]).sum();
                }
            }
            let (w, v) = sym_eigen(a);
            for k in 0..4 {
                assert!((w[k] - want[k]).abs() <= 1e-13 * 7.0 * scale, "{w:?}");
                let dot: f64 = (0..4).map(|i| v[i][k] * q2[i][k]).sum();
                assert!((dot.abs() - 1.0).abs() < 1e-12, "column {k}: {dot}");
            }
        }
    }

    #[test]
    fn inverse_iteration_finds_the_smallest_eigenvector() {
        let a = [
            [4.0, 1.0, -2.0, 0.5],
            [1.0, 3.0, 0.0, 1.0],
            [-2.0, 0.0, 5.0, -1.0],
            [0.5, 1.0, -1.0, 2.0],
        ];
        let (_, v) = sym_eigen(a);
        let x = smallest_eigenvector(a);
        let d: f64 = (0..4).map(|i| x[i] * v[i][0]).sum();
        assert!((d.abs() - 1.0).abs() < 1e-12);
        // exactly singular: the null vector
        let s = [[1.0, 1.0], [1.0, 1.0]];
        let x = smallest_eigenvector(s);
        assert!((x[0] + x[1]).abs() < 1e-12);
    }

    /// Inverse iteration on its own (without the Jacobi fallback): a 4×4 Q·diag(w)·Qᵀ with
    /// w = (10⁻³, ½, 2, 7) gives Q's first column, and with w = (2, ½, 10⁻³, 7) its third; singular matrices their null vectors, one
    /// of them only found with a row exchange and one with a zero first row; two smallest
    /// eigenvalues 10⁻⁹ apart do not settle in 30 steps (the Jacobi fallback answers); a NaN
    /// gives `None`.
    #[test]
    fn inverse_iteration_by_hand() {
        let parallel = |x: &[f64], want: &[f64]| {
            let dot: f64 = x.iter().zip(want).map(|(a, b)| a * b).sum();
            (dot.abs() - 1.0).abs() < 1e-12
        };
        let h = std::f64::consts::FRAC_1_SQRT_2;
        // orthonormal: the reflection I − 2uuᵀ, u = (1, 2, 3, 4)/√30; no column is orthogonal
        // to the start (1, 1, 1, 1)/2 (their dot products are 1/2 − (k + 1)/3)
        let q: [[f64; 4]; 4] = core::array::from_fn(|i| {
            core::array::from_fn(|j| {
                f64::from(u8::from(i == j)) - 2.0 * ((i + 1) * (j + 1)) as f64 / 30.0
            })
        });
        let build = |w: [f64; 4]| {
            let mut a = [[0.0; 4]; 4];
            for i in 0..4 {
                for j in 0..4 {
                    a[i][j] = (0..4).map(|k| q[i][k] * w[k] * q[j][k]).sum();
                }
            }
            a
        };
        let col = |k: usize| [q[0][k], q[1][k], q[2][k], q[3][k]];
        let x = inverse_iteration(build([1e-3, 0.5, 2.0, 7.0])).unwrap();
        assert!(parallel(&x, &col(0)), "{x:?}");
        let x = inverse_iteration(build([2.0, 0.5, 1e-3, 7.0])).unwrap();
        assert!(parallel(&x, &col(2)), "{x:?}");
        // singular at three scales: the clamped pivot is relative to the matrix
        for scale in [1e-20, 1.0, 1e20] {
            let x = inverse_iteration([[scale, scale], [scale, scale]]).unwrap();
            assert!(parallel(&x, &[h, -h]), "{scale}: {x:?}");
        }
        let s5 = 5f64.sqrt();
        let x = inverse_iteration([[1.0, 2.0, 0.0], [2.0, 4.0, 0.0], [0.0, 0.0, 3.0]]).unwrap();
        assert!(parallel(&x, &[2.0 / s5, -1.0 / s5, 0.0]), "{x:?}");
        let x = inverse_iteration([[0.0, 0.0, 0.0], [0.0, 2.0, 1.0], [0.0, 1.0, 2.0]]).unwrap();
        assert!(parallel(&x, &[1.0, 0.0, 0.0]), "{x:?}");
        let close = build([1.0, 1.0 + 1e-9, 3.0, 4.0]);
        assert_eq!(inverse_iteration(close), None);
        let x = smallest_eigenvector(close);
        let (_, v) = sym_eigen(close);
        assert!(parallel(&x, &[v[0][0], v[1][0], v[2][0], v[3][0]]));
        let mut nan = build([1e-3, 0.5, 2.0, 7.0]);
        nan[2][1] = f64::NAN;
        assert_eq!(inverse_iteration(nan), None);
    }

    #[test]
    fn solve_and_singular() {
        let x = solve([[2.0, 1.0], [1.0, 3.0]], [3.0, 5.0]).unwrap();
        assert!((x[0] - 0.8).abs() < 1e-14 && (x[1] - 1.4).abs() < 1e-14);
        assert!(matches!(
            solve([[1.0, 2.0], [2.0, 4.0]], [1.0, 1.0]),
            Err(MathError::Singular { .. })
        ));
    }

    #[test]
    fn nearest_rotation_recovers_a_scaled_noisy_rotation() {
        let r = DMat3::from_euler(glam::EulerRot::XYZ, 0.3, -1.2, 2.5);
        let noisy =
            r * 2.5 + DMat3::from_cols_array(&[0.01, -0.02, 0.0, 0.0, 0.015, 0.0, 0.0, 0.0, -0.01]);
        let got = nearest_rotation(noisy);
        assert!((got.determinant() - 1.0).abs() < 1e-12);
        let diff = (got - r)
            .to_cols_array()
            .iter()
            .map(|v| v.abs())
            .fold(0.0, f64::max);
        assert!(diff < 0.02, "{diff}");
        let exact = nearest_rotation(r);
        assert!((exact - r).to_cols_array().iter().all(|v| v.abs() < 1e-12));
        let dir = DVec3::new(0.3, -0.4, 1.0).normalize();
        assert!((rotation_z_to(dir) * DVec3::Z - dir).length() < 1e-14);
    }

    /// Elimination by hand: a 3×3 whose first pivot is 0 (a row exchange is needed), the same
    /// system scaled by 10⁻²⁰⁰ and 10²⁰⁰ (the singularity test is relative), pivots of
    /// 2.5·10⁻¹⁵ (refused) and 2.5·10⁻¹³ (taken) of the largest entry, and a NaN.
    #[test]
    fn solve_by_hand() {
        // x = (1, −2, 3): [0 2 1; 1 1 1; 2 1 3]·x = (−1, 2, 9)
        let a = [[0.0, 2.0, 1.0], [1.0, 1.0, 1.0], [2.0, 1.0, 3.0]];
        let b = [-1.0, 2.0, 9.0];
        for scale in [1.0, 1e-200, 1e200] {
            let x = solve(a.map(|r| r.map(|v| v * scale)), b.map(|v| v * scale)).unwrap();
            for (got, want) in x.iter().zip([1.0, -2.0, 3.0]) {
                assert!((got - want).abs() < 1e-14, "{scale}: {x:?}");
            }
        }
        let nearly = [[1.0, 2.0], [2.0, 4.0 + 1e-14]];
        assert!(matches!(
            solve(nearly, [1.0, 1.0]),
            Err(MathError::Singular { .. })
        ));
        let barely = [[1.0, 2.0], [2.0, 4.0 + 1e-12]];
        assert!(solve(barely, [1.0, 1.0]).is_ok());
        let mut nan = a;
        nan[1][1] = f64::NAN;
        assert!(matches!(solve(nan, b), Err(MathError::Singular { .. })));
        let inf = [[f64::INFINITY, 0.0], [0.0, 1.0]];
        assert!(solve(inf, [1.0, 1.0]).is_err());
    }

    /// The nearest rotation against Newton's polar iteration Xₖ₊₁ = (Xₖ + Xₖ⁻ᵀ)/2 (Higham),
    /// which converges to the orthogonal polar factor of a matrix with det > 0; on matrices
    /// far from any rotation (shears, anisotropic scales). A NaN gives the identity; a
    /// reflection's nearest proper rotation is still one (det +1).
    #[test]
    fn nearest_rotation_is_the_polar_factor() {
        let polar = |m: DMat3| {
            let mut x = m;
            for _ in 0..100 {
                x = (x + x.inverse().transpose()) * 0.5;
            }
            x
        };
        for m in [
            DMat3::from_cols_array(&[2.0, 0.3, -0.1, 0.5, 1.0, 0.2, -0.4, 0.6, 3.0]),
            DMat3::from_cols_array(&[0.1, 2.0, 0.0, -3.0, 0.2, 0.5, 0.3, -0.2, 1.5]),
            DMat3::from_diagonal(DVec3::new(5.0, 0.2, 1.0)) * DMat3::from_rotation_y(2.0),
        ] {
            assert!(m.determinant() > 0.0);
            let want = polar(m);
            let got = nearest_rotation(m);
            let diff = (got - want)
                .to_cols_array()
                .iter()
                .fold(0.0f64, |d, v| d.max(v.abs()));
            assert!(diff < 1e-12, "{m}: {got} vs {want}");
        }
        let mut nan = DMat3::IDENTITY;
        nan.y_axis.x = f64::NAN;
        assert_eq!(nearest_rotation(nan), DMat3::IDENTITY);
        let reflected = nearest_rotation(DMat3::from_diagonal(DVec3::new(1.0, 2.0, -3.0)));
        assert!((reflected.determinant() - 1.0).abs() < 1e-12);
        let ortho = reflected.transpose() * reflected - DMat3::IDENTITY;
        assert!(ortho.to_cols_array().iter().all(|v| v.abs() < 1e-12));
    }

    /// The shortest-arc turn of z onto a direction: z itself gives the identity, −z the half
    /// turn about x, a direction within 10⁻¹⁷ of −z that half turn too, a general one turns
    /// about z × d.
    #[test]
    fn rotation_z_to_by_hand() {
        assert_eq!(rotation_z_to(DVec3::Z), DMat3::IDENTITY);
        let half = DMat3::from_diagonal(DVec3::new(1.0, -1.0, -1.0));
        assert_eq!(rotation_z_to(-DVec3::Z), half);
        assert_eq!(rotation_z_to(DVec3::new(1e-17, 0.0, -1.0)), half);
        // z onto x: a quarter turn about +y
        let r = rotation_z_to(DVec3::X);
        assert!(
            (r - DMat3::from_rotation_y(std::f64::consts::FRAC_PI_2))
                .abs_diff_eq(DMat3::ZERO, 1e-15)
        );
        let d = DVec3::new(0.0, 0.6, 0.8);
        let r = rotation_z_to(d);
        assert!((r * DVec3::Z - d).length() < 1e-15);
        assert!(
            (r * DVec3::X - DVec3::X).length() < 1e-15,
            "the axis is z × d = x"
        );
    }
}
