//! Camera calibration from views of a planar target (Skript 3.3's K, estimated instead of
//! given): Zhang's closed form (Z. Zhang, "A Flexible New Technique for Camera Calibration",
//! IEEE TPAMI 22(11), 2000) from one homography per view, then Levenberg–Marquardt over the
//! intrinsics, two radial distortion coefficients and every view's pose, minimising the
//! reprojection error — the model and the objective of OpenCV's `calibrateCamera` with
//! `k1, k2` free and `p1 = p2 = k3 = 0` (`CALIB_ZERO_TANGENT_DIST | CALIB_FIX_K3`).
//!
//! Distortion (OpenCV's radial model): a point (x, y) = (X/Z, Y/Z) in the camera becomes
//! (x, y)·(1 + k₁r² + k₂r⁴) with r² = x² + y², then u = fx·x + cx, v = fy·y + cy.

// Index loops mirror the matrix formulas they implement; `!(x > 0.0)` is meant: NaN fails it.
#![allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]

use glam::{DMat3, DVec2, DVec3};

use super::linalg::{nearest_rotation, sym_eigen};
use super::pinhole::Pinhole;
use super::planar::homography;
use super::pose::{Pose, exp_so3};
use crate::error::{MathError, Result};
use crate::matrix::Matrix;

/// One view of the planar target: its points on the plane z = 0 and where the camera saw
/// them.
#[derive(Debug, Clone, PartialEq)]
pub struct CalibrationView {
    /// Target points (x, y) on the target's plane, object units (e.g. metres).
    pub object: Vec<DVec2>,
    /// Their pixels, OpenCV's convention (pixel centres at integers).
    pub image: Vec<DVec2>,
}

/// Parameters of [`calibrate`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct CalibrationParams {
    /// Estimate the radial distortion k₁, k₂ (else both stay 0). Default true.
    pub radial_distortion: bool,
    /// Most Levenberg–Marquardt iterations. Default 100.
    pub max_iterations: usize,
    /// Stop when an accepted step lowers the squared error by less than this fraction.
    /// Default 1e-14.
    pub cost_tolerance: f64,
}

impl Default for CalibrationParams {
    fn default() -> Self {
        Self {
            radial_distortion: true,
            max_iterations: 100,
            cost_tolerance: 1e-14,
        }
    }
}

/// The estimated camera.
#[derive(Debug, Clone, PartialEq)]
pub struct Calibration {
    /// fx, fy, cx, cy.
    pub intrinsics: Pinhole,
    /// Radial distortion coefficients (k₁, k₂).
    pub distortion: [f64; 2],
    /// camera_from_target of every view, in input order.
    pub poses: Vec<Pose>,
    /// Root-mean-square reprojection error over every point of every view, pixels (what
    /// OpenCV's `calibrateCamera` returns as its first value).
    pub rms_px: f64,
    /// Zhang's closed-form intrinsics, before refinement.
    pub closed_form: Pinhole,
    /// Levenberg–Marquardt iterations run.
    pub iterations: usize,
}

/// Projects a camera-frame point with radial distortion; `None` at or behind the camera.
pub fn project_distorted(k: &Pinhole, distortion: [f64; 2], p_in_camera: DVec3) -> Option<DVec2> {
    if !(p_in_camera.z > 1e-12) {
        return None;
    }
    let (x, y) = (p_in_camera.x / p_in_camera.z, p_in_camera.y / p_in_camera.z);
    let r2 = x * x + y * y;
    let f = 1.0 + distortion[0] * r2 + distortion[1] * r2 * r2;
    Some(DVec2::new(k.fx * x * f + k.cx, k.fy * y * f + k.cy))
}

/// Calibrates a camera from ≥ 3 views of a planar target (each ≥ 4 points, not all views
/// parallel to each other).
///
/// Views of a 6 × 5 grid seen from three tilted poses give back the camera that made them:
///
/// ```
/// use cgar_math::glam::{DMat3, DVec2, DVec3};
/// use cgar_math::tracking::{CalibrationParams, CalibrationView, Pinhole, Pose, calibrate};
/// let truth = Pinhole::new(800.0, 790.0, 322.0, 241.0)?;
/// let grid: Vec<DVec2> = (0..30).map(|i| DVec2::new((i % 6) as f64, (i / 6) as f64) * 0.03).collect();
/// let views: Vec<CalibrationView> = [(0.4, 0.0), (0.0, 0.4), (-0.3, 0.3)]
///     .iter()
///     .map(|&(ax, ay)| {
///         let pose = Pose {
///             rotation: DMat3::from_rotation_x(ax) * DMat3::from_rotation_y(ay),
///             translation: DVec3::new(-0.07, -0.06, 0.5),
///         };
///         let image = grid
///             .iter()
///             .map(|p| truth.project(pose.transform_point(p.extend(0.0))).unwrap())
///             .collect();
///         CalibrationView { object: grid.clone(), image }
///     })
///     .collect();
/// let params = CalibrationParams { radial_distortion: false, ..Default::default() };
/// let cal = calibrate(&views, &params)?;
/// assert!((cal.intrinsics.fx - 800.0).abs() < 1e-6 && (cal.intrinsics.cy - 241.0).abs() < 1e-6);
/// assert!(cal.rms_px < 1e-8);
/// # Ok::<(), cgar_math::MathError>(())
/// ```
pub fn calibrate(views: &[CalibrationView], params: &CalibrationParams) -> Result<Calibration> {
    if views.len() < 3 {
        return Err(MathError::TooFewPoints {
            method: "calibrate (views)",
            needed: 3,
            found: views.len(),
        });
    }
    for v in views {
        if v.object.len() != v.image.len() {
            return Err(MathError::DimensionMismatch {
                operation: "calibrate",
                expected: format!("{} image points (one per target point)", v.object.len()),
                found: format!("{}", v.image.len()),
            });
        }
        if v.object.iter().chain(&v.image).any(|p| !p.is_finite()) {
            return Err(MathError::NonFinite {
                what: "calibration points",
            });
        }
    }
    // condition the pixels (centre 0, mean distance √2, as Hartley's DLT does) so that B's
    // entries are of one magnitude; K = N⁻¹ K′ afterwards
    let all: Vec<DVec2> = views.iter().flat_map(|v| v.image.iter().copied()).collect();
    let centre = all.iter().copied().sum::<DVec2>() / all.len().max(1) as f64;
    let spread = all.iter().map(|p| (*p - centre).length()).sum::<f64>() / all.len().max(1) as f64;
    let s = std::f64::consts::SQRT_2 / spread.max(1e-12);
    let norm = DMat3::from_cols(
        DVec3::new(s, 0.0, 0.0),
        DVec3::new(0.0, s, 0.0),
        DVec3::new(-s * centre.x, -s * centre.y, 1.0),
    );
    let homographies: Vec<DMat3> = views
        .iter()
        .map(|v| homography(&v.object, &v.image).map(|h| norm * h))
        .collect::<Result<_>>()?;
    let k_norm = zhang_intrinsics(&homographies)?;
    let closed_form = Pinhole::new(
        k_norm.fx / s,
        k_norm.fy / s,
        k_norm.cx / s + centre.x,
        k_norm.cy / s + centre.y,
    )?;
    let homographies: Vec<DMat3> = homographies.iter().map(|h| norm.inverse() * *h).collect();
    let mut poses: Vec<Pose> = homographies
        .iter()
        .map(|h| pose_from_homography(&closed_form, h))
        .collect::<Result<_>>()?;
    let mut k = closed_form;
    let mut dist = [0.0; 2];
    let iterations = refine(views, &mut k, &mut dist, &mut poses, params)?;
    let (sum, n) = squared_error(views, &k, dist, &poses);
    Ok(Calibration {
        intrinsics: k,
        distortion: dist,
        poses,
        rms_px: (sum / n as f64).sqrt(),
        closed_form,
        iterations,
    })
}

/// Zhang's closed form: each homography H = [h₁ h₂ h₃] gives h₁ᵀBh₂ = 0 and
/// h₁ᵀBh₁ = h₂ᵀBh₂ for B = K⁻ᵀK⁻¹; B is the null vector of the stacked constraints, K
/// follows from it (Zhang 2000, appendix B). The skew it finds is dropped (cameras have none;
/// OpenCV fixes it at 0 as well).
fn zhang_intrinsics(hs: &[DMat3]) -> Result<Pinhole> {
    let v = |h: &DMat3, i: usize, j: usize| -> [f64; 6] {
        let (a, b) = (h.col(i), h.col(j));
        [
            a.x * b.x,
            a.x * b.y + a.y * b.x,
            a.y * b.y,
            a.z * b.x + a.x * b.z,
            a.z * b.y + a.y * b.z,
            a.z * b.z,
        ]
    };
    let mut ata = [[0.0; 6]; 6];
    for h in hs {
        // normalise each homography so every view weighs alike
        let h = *h / h.col(2).length().max(1e-300);
        let r1 = v(&h, 0, 1);
        let (v11, v22) = (v(&h, 0, 0), v(&h, 1, 1));
        let r2: [f64; 6] = core::array::from_fn(|k| v11[k] - v22[k]);
        for row in [r1, r2] {
            for i in 0..6 {
                for j in 0..6 {
                    ata[i][j] += row[i] * row[j];
                }
            }
        }
    }
    // B is the null vector; a second (near-)null direction means the views repeat one
    // constraint (all tilted alike) and B is not determined
    let (values, vectors) = sym_eigen(ata);
    if !(values[1] > 1e-9 * values[5].abs()) {
        return Err(MathError::Degenerate(
            "the views do not determine the camera (too few distinct tilts: turn the target \
             about different axes between views)",
        ));
    }
    let b: [f64; 6] = core::array::from_fn(|i| vectors[i][0]);
    let (b11, b12, b22, b13, b23, b33) = (b[0], b[1], b[2], b[3], b[4], b[5]);
    let degenerate = || {
        MathError::Degenerate(
            "the views do not determine the camera (too few distinct tilts: turn the target \
             about different axes between views)",
        )
    };
    let den = b11 * b22 - b12 * b12;
    if !(den.abs() > 1e-300) || b11 == 0.0 {
        return Err(degenerate());
    }
    let v0 = (b12 * b13 - b11 * b23) / den;
    let lambda = b33 - (b13 * b13 + v0 * (b12 * b13 - b11 * b23)) / b11;
    let fx2 = lambda / b11;
    let fy2 = lambda * b11 / den;
    if !(fx2 > 0.0 && fy2 > 0.0) {
        return Err(degenerate());
    }
    let (fx, fy) = (fx2.sqrt(), fy2.sqrt());
    let gamma = -b12 * fx * fx * fy / lambda;
    let u0 = gamma * v0 / fy - b13 * fx * fx / lambda;
    if !(u0.is_finite() && v0.is_finite()) {
        return Err(degenerate());
    }
    // in conditioned coordinates the principal point may be negative: no Pinhole checks here
    Ok(Pinhole {
        fx,
        fy,
        cx: u0,
        cy: v0,
    })
}

/// The pose of the target in one view from its homography and K: r₁ = λK⁻¹h₁, r₂ = λK⁻¹h₂,
/// t = λK⁻¹h₃ with λ = 1/|K⁻¹h₁|, r₃ = r₁ × r₂, made a rotation; the sign puts the target in
/// front of the camera.
fn pose_from_homography(k: &Pinhole, h: &DMat3) -> Result<Pose> {
    let kinv = k.matrix().inverse();
    let (a1, a2, a3) = (kinv * h.col(0), kinv * h.col(1), kinv * h.col(2));
    let mut lambda = 2.0 / (a1.length() + a2.length()).max(1e-300);
    if a3.z * lambda < 0.0 {
        lambda = -lambda;
    }
    let (r1, r2) = (a1 * lambda, a2 * lambda);
    let rotation = nearest_rotation(DMat3::from_cols(r1, r2, r1.cross(r2)));
    Ok(Pose {
        rotation,
        translation: a3 * lambda,
    })
}

fn squared_error(
    views: &[CalibrationView],
    k: &Pinhole,
    dist: [f64; 2],
    poses: &[Pose],
) -> (f64, usize) {
    let mut sum = 0.0;
    let mut n = 0;
    for (v, pose) in views.iter().zip(poses) {
        for (o, i) in v.object.iter().zip(&v.image) {
            sum += match project_distorted(k, dist, pose.transform_point(o.extend(0.0))) {
                Some(p) => (p - *i).length_squared(),
                None => f64::INFINITY,
            };
            n += 1;
        }
    }
    (sum, n)
}

/// Residuals of one view (2 per point) for intrinsics `q` = [fx, fy, cx, cy, k₁, k₂] and the
/// pose turned by exp(δω) and shifted by δt.
fn view_residuals(
    view: &CalibrationView,
    q: &[f64; 6],
    pose: &Pose,
    dw: DVec3,
    dt: DVec3,
    out: &mut Vec<f64>,
) {
    let k = Pinhole {
        fx: q[0],
        fy: q[1],
        cx: q[2],
        cy: q[3],
    };
    let r = exp_so3(dw) * pose.rotation;
    let t = pose.translation + dt;
    for (o, i) in view.object.iter().zip(&view.image) {
        let p = r * o.extend(0.0) + t;
        let pix = project_distorted(&k, [q[4], q[5]], p).unwrap_or(DVec2::splat(1e12));
        out.push(pix.x - i.x);
        out.push(pix.y - i.y);
    }
}

/// Levenberg–Marquardt (Marquardt's diagonal scaling) over the intrinsics, k₁, k₂ and each
/// view's pose, with a central-difference Jacobian: the intrinsic columns touch every
/// residual, a view's six pose columns only that view's.
fn refine(
    views: &[CalibrationView],
    k: &mut Pinhole,
    dist: &mut [f64; 2],
    poses: &mut [Pose],
    params: &CalibrationParams,
) -> Result<usize> {
    let n_intr = if params.radial_distortion { 6 } else { 4 };
    let n_par = n_intr + 6 * views.len();
    let rows: usize = views.iter().map(|v| 2 * v.object.len()).sum();
    let mut q = [k.fx, k.fy, k.cx, k.cy, dist[0], dist[1]];
    let residuals = |q: &[f64; 6], poses: &[Pose]| -> Vec<f64> {
        let mut out = Vec::with_capacity(rows);
        for (v, p) in views.iter().zip(poses) {
            view_residuals(v, q, p, DVec3::ZERO, DVec3::ZERO, &mut out);
        }
        out
    };
    let mut r = residuals(&q, poses);
    let mut cost: f64 = r.iter().map(|x| x * x).sum();
    let mut mu = 1e-3;
    let mut iterations = 0;
    let mut buf_p = Vec::new();
    let mut buf_m = Vec::new();
    for _ in 0..params.max_iterations {
        iterations += 1;
        // Jacobian, column by column
        let mut jac = vec![0.0; rows * n_par];
        for c in 0..n_intr {
            let h = 1e-6 * q[c].abs().max(1e-2);
            let (mut qp, mut qm) = (q, q);
            qp[c] += h;
            qm[c] -= h;
            let (rp, rm) = (residuals(&qp, poses), residuals(&qm, poses));
            for row in 0..rows {
                jac[row * n_par + c] = (rp[row] - rm[row]) / (2.0 * h);
            }
        }
        let mut row0 = 0;
        for (vi, (v, pose)) in views.iter().zip(poses.iter()).enumerate() {
            let m = 2 * v.object.len();
            for c in 0..6 {
                let h = if c < 3 {
                    1e-7
                } else {
                    1e-7 * pose.translation.length().max(1e-3)
                };
                let mut d = [0.0; 6];
                d[c] = h;
                let (dw, dt) = (DVec3::new(d[0], d[1], d[2]), DVec3::new(d[3], d[4], d[5]));
                buf_p.clear();
                buf_m.clear();
                view_residuals(v, &q, pose, dw, dt, &mut buf_p);
                view_residuals(v, &q, pose, -dw, -dt, &mut buf_m);
                let col = n_intr + 6 * vi + c;
                for k in 0..m {
                    jac[(row0 + k) * n_par + col] = (buf_p[k] - buf_m[k]) / (2.0 * h);
                }
            }
            row0 += m;
        }
        // normal equations
        let mut jtj = vec![0.0; n_par * n_par];
        let mut jtr = vec![0.0; n_par];
        for row in 0..rows {
            let jr = &jac[row * n_par..(row + 1) * n_par];
            for a in 0..n_par {
                if jr[a] == 0.0 {
                    continue;
                }
                jtr[a] += jr[a] * r[row];
                for b in a..n_par {
                    jtj[a * n_par + b] += jr[a] * jr[b];
                }
            }
        }
        for a in 0..n_par {
            for b in 0..a {
                jtj[a * n_par + b] = jtj[b * n_par + a];
            }
        }
        let mut improved = false;
        for _ in 0..12 {
            let mut m = jtj.clone();
            for a in 0..n_par {
                m[a * n_par + a] += mu * jtj[a * n_par + a].max(1e-12);
            }
            let rhs: Vec<f64> = jtr.iter().map(|x| -x).collect();
            let Ok(delta) = Matrix::new(n_par, n_par, m).and_then(|m| m.solve(&rhs)) else {
                mu *= 10.0;
                continue;
            };
            let mut q_new = q;
            for c in 0..n_intr {
                q_new[c] += delta[c];
            }
            let new_poses: Vec<Pose> = poses
                .iter()
                .enumerate()
                .map(|(vi, p)| {
                    let d = &delta[n_intr + 6 * vi..n_intr + 6 * vi + 6];
                    Pose {
                        rotation: exp_so3(DVec3::new(d[0], d[1], d[2])) * p.rotation,
                        translation: p.translation + DVec3::new(d[3], d[4], d[5]),
                    }
                })
                .collect();
            let r_new = residuals(&q_new, &new_poses);
            let cost_new: f64 = r_new.iter().map(|x| x * x).sum();
            if cost_new.is_finite() && cost_new < cost {
                let gain = (cost - cost_new) / cost.max(1e-300);
                q = q_new;
                poses.copy_from_slice(&new_poses);
                r = r_new;
                cost = cost_new;
                mu = (mu * 0.3).max(1e-12);
                improved = true;
                if gain < params.cost_tolerance {
                    improved = false;
                }
                break;
            }
            mu *= 10.0;
        }
        if !improved {
            break;
        }
    }
    *k = Pinhole::new(q[0], q[1], q[2], q[3])?;
    *dist = [q[4], q[5]];
    if dist.iter().any(|d| !d.is_finite()) {
        return Err(MathError::NonFinite {
            what: "estimated distortion",
        });
    }
    Ok(iterations)
}

#[cfg(test)]
mod tests;
