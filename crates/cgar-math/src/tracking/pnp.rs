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

use super::linalg::{nearest_rotation, smallest_eigenvector};
use super::pinhole::Pinhole;
use super::planar;
use super::pose::Pose;
pub use super::refine::{LmParams, PnpSolution, refine_lm, reprojection_rms};
use super::refine::{Shape, check_image_spread, check_in_front, check_inputs, shape, spread};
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
    // six distinct points at least: with repeated points the 12 unknowns are under-determined
    // and the smallest eigenvector is an arbitrary member of a larger null space (a cloud of
    // five coincident points and three others returned a pose 10× too close)
    let mut distinct: Vec<DVec3> = Vec::with_capacity(6);
    for p in object {
        if distinct.len() == 6 {
            break;
        }
        if distinct.iter().all(|q| (*p - *q).length() > 1e-9 * s) {
            distinct.push(*p);
        }
    }
    if distinct.len() < 6 {
        return Err(MathError::Degenerate(
            "DLT needs six distinct object points (some coincide)",
        ));
    }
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
    // sign: the points must lie in front on average; their mean depth, that of the centroid
    // (the normalised origin, as Σ(X − c) = 0), is p4.z
    if p4.z < 0.0 {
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
    let params = LmParams::default();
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
