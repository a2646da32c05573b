//! What every pose solver of this module shares: the input checks (matching, finite points;
//! collinear, coplanar or general), the reprojection error ε of Skript 3.3, and the
//! Levenberg–Marquardt refinement that [`super::pnp`] and [`super::planar`] both finish with.
//! Kept apart from both so that neither solver has to import the other.

// Index loops mirror the matrix formulas they implement; `!(x > 0.0)` is meant: NaN fails it.
#![allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]

use glam::{DMat3, DVec2, DVec3};

use super::linalg::{nearest_rotation, solve, sym_eigen};
use super::pinhole::Pinhole;
use super::pose::{Pose, exp_so3, skew};
use crate::error::{MathError, Result};
/// Parameters of the Levenberg–Marquardt refinement.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LmParams {
    /// Most iterations (Jacobian evaluations). Default 50.
    pub max_iterations: usize,
    /// Stop when a step changes the parameters by less than this (radians / object units).
    /// Default 1e-10.
    pub step_tolerance: f64,
    /// Stop when the squared error falls by less than this fraction. Default 1e-12.
    pub cost_tolerance: f64,
}

impl Default for LmParams {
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

/// An initial pose must be finite (a NaN cost ends the iteration at once, and the
/// re-orthonormalisation would turn a NaN rotation into the identity) and a rotation.
fn check_pose(pose: &Pose) -> Result<()> {
    if !(pose.rotation.is_finite() && pose.translation.is_finite()) {
        return Err(MathError::NonFinite {
            what: "initial pose",
        });
    }
    let r = pose.rotation;
    let off = (r.transpose() * r - DMat3::IDENTITY)
        .to_cols_array()
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()));
    if off > 1e-6 || r.determinant() < 0.0 {
        return Err(MathError::InvalidParameter {
            name: "initial rotation",
            value: off,
            reason: "must be a rotation: orthonormal (RᵀR = I within 1e-6) with det +1",
        });
    }
    Ok(())
}

/// Levenberg–Marquardt refinement of `initial` on the reprojection error (analytic Jacobian;
/// the rotation is updated multiplicatively, R ← exp(\[ω\]×) R).
pub fn refine_lm(
    k: &Pinhole,
    object: &[DVec3],
    image: &[DVec2],
    initial: Pose,
    params: &LmParams,
) -> Result<PnpSolution> {
    check_inputs("PnP Levenberg–Marquardt", object, image, 3)?;
    check_pose(&initial)?;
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
