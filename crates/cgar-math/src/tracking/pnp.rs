//! Perspective-n-point: the camera pose from n known 3D points and their pixels.
//!
//! Skript 3.3 states tracking as the minimisation of the reprojection error
//! ε = Σ |π(K, R·Xᵢ + t) − xᵢ|². The lecture minimises it in 2D by gradient descent
//! ([`super::marker2d`]); here the 3D problem is solved as computer vision does (going beyond
//! the lecture):
//!
//! - an initial pose from the direct linear transform (DLT, Hartley & Zisserman 7.1) for ≥ 6
//!   non-coplanar points, or from the plane's homography ([`super::planar`]) for ≥ 4 coplanar
//!   ones;
//! - Levenberg–Marquardt on ε over the 6 pose parameters (rotation increment as a rotation
//!   vector, translation), with the analytic Jacobian.
//!
//! Results follow OpenCV's `solvePnP`: `p_in_camera = R · p_in_object + t` in the vision camera
//! frame ([`super::pinhole`]), so they compare directly.

// Index loops mirror the matrix formulas they implement; `!(x > 0.0)` is meant: NaN fails it.
#![allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]

use glam::{DMat3, DVec2, DVec3};

use super::linalg::{nearest_rotation, smallest_eigenvector, solve, sym_eigen};
use super::pinhole::Pinhole;
use super::planar;
use super::pose::{Pose, exp_so3, skew};
use crate::error::{MathError, Result};

/// How [`solve_pnp`] finds the pose.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PnpMethod {
    /// DLT (or the homography for coplanar points) refined by Levenberg–Marquardt.
    #[default]
    Lm,
    /// Coplanar points only: both poses of the planar ambiguity from the homography (IPPE),
    /// each refined by Levenberg–Marquardt; the one with the lower error is returned.
    Planar,
}

/// Parameters of the Levenberg–Marquardt refinement.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LmParameters {
    /// Most iterations (Jacobian evaluations). Default 50.
    pub max_iterations: usize,
    /// Stop when a step changes the parameters by less than this (radians / object units).
    /// Default 1e-10.
    pub step_tolerance: f64,
    /// Stop when the squared error falls by less than this fraction. Default 1e-12.
    pub cost_tolerance: f64,
}

impl Default for LmParameters {
    fn default() -> Self {
        Self {
            max_iterations: 50,
            step_tolerance: 1e-10,
            cost_tolerance: 1e-12,
        }
    }
}

/// A solved pose with its fit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PnpSolution {
    /// camera_from_object.
    pub pose: Pose,
    /// √(ε / n): the root-mean-square pixel distance between observed and reprojected points.
    pub reprojection_rms: f64,
    /// Levenberg–Marquardt iterations used (0 for a closed-form pose).
    pub iterations: usize,
}

/// Checks matching, finite inputs with at least `needed` points.
pub(crate) fn check_inputs(
    method: &'static str,
    object: &[DVec3],
    image: &[DVec2],
    needed: usize,
) -> Result<()> {
    if object.len() != image.len() {
        return Err(MathError::DimensionMismatch {
            operation: method,
            expected: format!("{} image points, one per object point", object.len()),
            found: format!("{}", image.len()),
        });
    }
    if object.len() < needed {
        return Err(MathError::TooFewPoints {
            method,
            needed,
            found: object.len(),
        });
    }
    if !object.iter().all(|p| p.is_finite()) {
        return Err(MathError::NonFinite {
            what: "object points",
        });
    }
    if !image.iter().all(|p| p.is_finite()) {
        return Err(MathError::NonFinite {
            what: "image points",
        });
    }
    Ok(())
}

/// The spread of a point set: centroid and the eigen-decomposition (ascending) of its
/// covariance.
pub(crate) fn spread(points: &[DVec3]) -> (DVec3, [f64; 3], [[f64; 3]; 3]) {
    let n = points.len().max(1) as f64;
    let c = points.iter().copied().sum::<DVec3>() / n;
    let mut cov = [[0.0; 3]; 3];
    for p in points {
        let d = (*p - c).to_array();
        for i in 0..3 {
            for j in 0..3 {
                cov[i][j] += d[i] * d[j] / n;
            }
        }
    }
    let (w, v) = sym_eigen(cov);
    (c, w, v)
}

/// The shape of a point set, relative to its largest extent.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Shape {
    Collinear,
    Coplanar,
    General,
}

pub(crate) fn shape(w: [f64; 3]) -> Shape {
    let big = w[2].max(1e-300);
    if w[1] <= 1e-10 * big {
        Shape::Collinear
    } else if w[0] <= 1e-10 * big {
        Shape::Coplanar
    } else {
        Shape::General
    }
}

pub(crate) fn check_image_spread(image: &[DVec2]) -> Result<()> {
    let pts: Vec<DVec3> = image.iter().map(|p| p.extend(0.0)).collect();
    let (_, w, _) = spread(&pts);
    if shape(w) == Shape::Collinear {
        return Err(MathError::Degenerate("the image points are collinear"));
    }
    Ok(())
}

/// The pose from the direct linear transform of ≥ 6 non-coplanar points (Hartley–Zisserman
/// normalisation of the object points; the rotation is the nearest one to the DLT's 3×3
/// block).
pub fn solve_pnp_dlt(k: &Pinhole, object: &[DVec3], image: &[DVec2]) -> Result<Pose> {
    check_inputs("PnP DLT", object, image, 6)?;
    let (c, w, _) = spread(object);
    match shape(w) {
        Shape::Collinear => return Err(MathError::Degenerate("the object points are collinear")),
        Shape::Coplanar => {
            return Err(MathError::Degenerate(
                "the object points are coplanar: DLT needs a 3D spread, use the planar method",
            ));
        }
        Shape::General => {}
    }
    check_image_spread(image)?;
    let s = (w.iter().sum::<f64>() / 3.0).sqrt().max(1e-300);
    // AᵀA of the 2n×12 DLT system, accumulated without storing A
    let mut ata = [[0.0; 12]; 12];
    for (p, px) in object.iter().zip(image) {
        let x = (*p - c) / s;
        let uv = k.normalize(*px);
        let xh = [x.x, x.y, x.z, 1.0];
        let mut r1 = [0.0; 12];
        let mut r2 = [0.0; 12];
        for i in 0..4 {
            r1[i] = xh[i];
            r1[8 + i] = -uv.x * xh[i];
            r2[4 + i] = xh[i];
            r2[8 + i] = -uv.y * xh[i];
        }
        for i in 0..12 {
            for j in i..12 {
                ata[i][j] += r1[i] * r1[j] + r2[i] * r2[j];
            }
        }
    }
    for i in 0..12 {
        for j in 0..i {
            ata[i][j] = ata[j][i];
        }
    }
    let p = smallest_eigenvector(ata);
    // P = [M | p4] acting on normalised points; M = λR
    let mut m = DMat3::from_cols(
        DVec3::new(p[0], p[4], p[8]),
        DVec3::new(p[1], p[5], p[9]),
        DVec3::new(p[2], p[6], p[10]),
    );
    let mut p4 = DVec3::new(p[3], p[7], p[11]);
    // sign: the points must lie in front (positive depth) on average
    let depth_sum: f64 = object
        .iter()
        .map(|x| m.row(2).dot((*x - c) / s) + p4.z)
        .sum();
    if depth_sum < 0.0 {
        m = -m;
        p4 = -p4;
    }
    let lambda =
        (m.x_axis.length_squared() + m.y_axis.length_squared() + m.z_axis.length_squared()).sqrt()
            / 3f64.sqrt();
    if !(lambda > 1e-300) {
        return Err(MathError::Degenerate("DLT found no projection"));
    }
    let r = nearest_rotation(m / lambda);
    // P ∝ [R | (R c + t)/s] on the normalised points X' = (X − c)/s, so t = s p4/λ − R c
    let pose = Pose {
        rotation: r,
        translation: p4 * (s / lambda) - r * c,
    };
    check_in_front(&pose, object)?;
    Ok(pose)
}

pub(crate) fn check_in_front(pose: &Pose, object: &[DVec3]) -> Result<()> {
    for p in object {
        let z = pose.transform_point(*p).z;
        if !(z > 0.0) {
            return Err(MathError::BehindCamera { depth: z });
        }
    }
    Ok(())
}

/// √(mean squared pixel distance) of the reprojection; [`MathError::BehindCamera`] when a
/// point is behind the camera.
pub fn reprojection_rms(
    k: &Pinhole,
    pose: &Pose,
    object: &[DVec3],
    image: &[DVec2],
) -> Result<f64> {
    check_inputs("reprojection_rms", object, image, 1)?;
    let mut e = 0.0;
    for (p, px) in object.iter().zip(image) {
        e += (k.project(pose.transform_point(*p))? - *px).length_squared();
    }
    Ok((e / object.len() as f64).sqrt())
}

/// Squared error, or `None` when a point is behind the camera.
fn cost(k: &Pinhole, r: &DMat3, t: DVec3, object: &[DVec3], image: &[DVec2]) -> Option<f64> {
    let mut e = 0.0;
    for (p, px) in object.iter().zip(image) {
        let pc = *r * *p + t;
        if pc.z <= 1e-12 {
            return None;
        }
        let u = k.fx * pc.x / pc.z + k.cx - px.x;
        let v = k.fy * pc.y / pc.z + k.cy - px.y;
        e += u * u + v * v;
    }
    Some(e)
}

/// Levenberg–Marquardt refinement of `initial` on the reprojection error (analytic Jacobian;
/// the rotation is updated multiplicatively, R ← exp(\[ω\]×) R).
pub fn refine_lm(
    k: &Pinhole,
    object: &[DVec3],
    image: &[DVec2],
    initial: Pose,
    params: &LmParameters,
) -> Result<PnpSolution> {
    check_inputs("PnP Levenberg–Marquardt", object, image, 3)?;
    check_in_front(&initial, object)?;
    let (mut r, mut t) = (initial.rotation, initial.translation);
    let mut e = cost(k, &r, t, object, image).ok_or(MathError::BehindCamera { depth: 0.0 })?;
    let mut lambda = -1.0;
    let mut iterations = 0;
    while iterations < params.max_iterations && e > 0.0 {
        iterations += 1;
        let mut jtj = [[0.0; 6]; 6];
        let mut jtr = [0.0; 6];
        for (p, px) in object.iter().zip(image) {
            let rp = r * *p;
            let pc = rp + t;
            let iz = 1.0 / pc.z;
            let (x, y) = (pc.x * iz, pc.y * iz);
            let ru = k.fx * x + k.cx - px.x;
            let rv = k.fy * y + k.cy - px.y;
            let du = DVec3::new(k.fx * iz, 0.0, -k.fx * x * iz);
            let dv = DVec3::new(0.0, k.fy * iz, -k.fy * y * iz);
            // ∂pc/∂ω = −[R p]×, ∂pc/∂t = I
            let s = skew(rp);
            let ju_w = -(s.transpose() * du);
            let jv_w = -(s.transpose() * dv);
            let ju = [ju_w.x, ju_w.y, ju_w.z, du.x, du.y, du.z];
            let jv = [jv_w.x, jv_w.y, jv_w.z, dv.x, dv.y, dv.z];
            for i in 0..6 {
                jtr[i] += ju[i] * ru + jv[i] * rv;
                for j in i..6 {
                    jtj[i][j] += ju[i] * ju[j] + jv[i] * jv[j];
                }
            }
        }
        for i in 0..6 {
            for j in 0..i {
                jtj[i][j] = jtj[j][i];
            }
        }
        if lambda < 0.0 {
            // the initial poses (DLT, IPPE) are close: start near Gauss–Newton
            lambda = 1e-6;
        }
        let mut accepted = false;
        let mut converged = false;
        for _ in 0..30 {
            let mut a = jtj;
            for (i, row) in a.iter_mut().enumerate() {
                row[i] += lambda * jtj[i][i].max(1e-12);
            }
            let Ok(d) = solve(a, jtr.map(|v| -v)) else {
                lambda *= 10.0;
                continue;
            };
            let w = DVec3::new(d[0], d[1], d[2]);
            let dt = DVec3::new(d[3], d[4], d[5]);
            let r_new = exp_so3(w) * r;
            let t_new = t + dt;
            let step = (w.length_squared() + dt.length_squared()).sqrt();
            match cost(k, &r_new, t_new, object, image) {
                Some(e_new) if e_new <= e => {
                    let gain = e - e_new;
                    r = r_new;
                    t = t_new;
                    e = e_new;
                    lambda = (lambda / 10.0).max(1e-15);
                    accepted = true;
                    converged = step < params.step_tolerance * (1.0 + t.length())
                        || gain <= params.cost_tolerance * (e + gain);
                    break;
                }
                _ => {
                    lambda *= 10.0;
                    if step < params.step_tolerance * (1.0 + t.length()) {
                        converged = true;
                        break;
                    }
                }
            }
        }
        if !accepted || converged {
            break;
        }
    }
    // re-orthonormalise the product of many small rotations
    let pose = Pose {
        rotation: nearest_rotation(r),
        translation: t,
    };
    Ok(PnpSolution {
        pose,
        reprojection_rms: reprojection_rms(k, &pose, object, image)?,
        iterations,
    })
}

/// The pose of `object` seen at `image` through `k`, by `method`. [`PnpMethod::Lm`] takes
/// ≥ 6 points in general position or ≥ 4 coplanar ones; [`PnpMethod::Planar`] ≥ 4 coplanar.
///
/// ```
/// use cgar_math::glam::{DVec2, DVec3};
/// use cgar_math::tracking::{Pinhole, PnpMethod, Pose, solve_pnp, rotation_from_vector};
/// let k = Pinhole::new(800.0, 800.0, 320.0, 240.0).unwrap();
/// let truth = Pose {
///     rotation: rotation_from_vector(DVec3::new(0.2, -0.3, 0.1)).unwrap(),
///     translation: DVec3::new(0.05, -0.02, 1.5),
/// };
/// let object: Vec<DVec3> = (0..8)
///     .map(|i| DVec3::new((i % 2) as f64, ((i / 2) % 2) as f64, (i / 4) as f64) * 0.2)
///     .collect();
/// let image: Vec<DVec2> = object.iter().map(|p| k.project(truth.transform_point(*p)).unwrap()).collect();
/// let sol = solve_pnp(&k, &object, &image, PnpMethod::Lm).unwrap();
/// assert!((sol.pose.translation - truth.translation).length() < 1e-9);
/// assert!(sol.reprojection_rms < 1e-6);
/// ```
pub fn solve_pnp(
    k: &Pinhole,
    object: &[DVec3],
    image: &[DVec2],
    method: PnpMethod,
) -> Result<PnpSolution> {
    let params = LmParameters::default();
    match method {
        PnpMethod::Planar => Ok(planar::solve_planar(k, object, image, &params)?.best),
        PnpMethod::Lm => {
            check_inputs("PnP", object, image, 4)?;
            let (_, w, _) = spread(object);
            match shape(w) {
                Shape::Collinear => Err(MathError::Degenerate("the object points are collinear")),
                Shape::Coplanar => Ok(planar::solve_planar(k, object, image, &params)?.best),
                Shape::General => {
                    let init = solve_pnp_dlt(k, object, image)?;
                    refine_lm(k, object, image, init, &params)
                }
            }
        }
    }
}
