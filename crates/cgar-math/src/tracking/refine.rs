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
    /// Stop when an accepted step is shorter than this times (1 + |t|): its length is
    /// √(|ω|² + |δt|²), the turn in radians and the shift in object units. Default 1e-10.
    pub step_tolerance: f64,
    /// Stop when an accepted step lowers the squared error by at most this fraction of its
    /// value before the step. Default 1e-12.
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

/// One point's pixel residual (u, v) = π(K, R p + t) − px and its derivatives by the pose
/// increment (ω, δt), where R ← exp(\[ω\]×) R and t ← t + δt: ∂pc/∂ω = −\[R p\]×, ∂pc/∂δt = I,
/// and ∂u/∂pc = (f_x/z, 0, −f_x x/z²) (likewise v).
#[inline]
fn residual_and_jacobian(
    k: &Pinhole,
    r: &DMat3,
    t: DVec3,
    p: DVec3,
    px: DVec2,
) -> ([f64; 2], [[f64; 6]; 2]) {
    let rp = *r * p;
    let pc = rp + t;
    let iz = 1.0 / pc.z;
    let (x, y) = (pc.x * iz, pc.y * iz);
    let ru = k.fx * x + k.cx - px.x;
    let rv = k.fy * y + k.cy - px.y;
    let du = DVec3::new(k.fx * iz, 0.0, -k.fx * x * iz);
    let dv = DVec3::new(0.0, k.fy * iz, -k.fy * y * iz);
    let s = skew(rp);
    let ju_w = -(s.transpose() * du);
    let jv_w = -(s.transpose() * dv);
    (
        [ru, rv],
        [
            [ju_w.x, ju_w.y, ju_w.z, du.x, du.y, du.z],
            [jv_w.x, jv_w.y, jv_w.z, dv.x, dv.y, dv.z],
        ],
    )
}

/// The Gauss–Newton normal equations at (R, t): JᵀJ and Jᵀr over all points.
fn normal_equations(
    k: &Pinhole,
    r: &DMat3,
    t: DVec3,
    object: &[DVec3],
    image: &[DVec2],
) -> ([[f64; 6]; 6], [f64; 6]) {
    let mut jtj = [[0.0; 6]; 6];
    let mut jtr = [0.0; 6];
    for (p, px) in object.iter().zip(image) {
        let ([ru, rv], [ju, jv]) = residual_and_jacobian(k, r, t, *p, *px);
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
    (jtj, jtr)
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
    // the initial poses (DLT, IPPE) are close: start near Gauss–Newton
    let mut lambda = 1e-6;
    let mut iterations = 0;
    while iterations < params.max_iterations && e > 0.0 {
        iterations += 1;
        let (jtj, jtr) = normal_equations(k, &r, t, object, image);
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
                // a rise (or a point pushed behind the camera): damp harder, towards a short
                // gradient step, and try again
                _ => lambda *= 10.0,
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

#[cfg(test)]
mod tests {
    use super::*;

    fn k() -> Pinhole {
        Pinhole::new(800.0, 700.0, 320.0, 240.0).unwrap()
    }

    /// Twelve points on a ring of `radius` at three depths (±0.2·radius) and the pose that sees
    /// them at 0.8 m, turned 0.37 rad.
    fn ring(radius: f64) -> (Pose, Vec<DVec3>) {
        let truth = Pose {
            rotation: exp_so3(DVec3::new(-0.3, 0.2, 0.1)),
            translation: DVec3::new(-0.04, 0.03, 0.8),
        };
        let object = (0..12)
            .map(|i| {
                let a = i as f64 * 0.52;
                DVec3::new(a.cos(), a.sin(), 0.2 * (i % 3) as f64 - 0.2) * radius
            })
            .collect();
        (truth, object)
    }

    /// The exact pixels of `object` seen from `pose`.
    fn seen(pose: &Pose, object: &[DVec3]) -> Vec<DVec2> {
        object
            .iter()
            .map(|p| k().project(pose.transform_point(*p)).unwrap())
            .collect()
    }

    /// The analytic Jacobian against central difference quotients of the residual (h = 1e-6,
    /// the rotation increment applied on the left as the solver does), for points at
    /// several depths and off-axis positions.
    #[test]
    fn the_jacobian_is_the_difference_quotient() {
        let r = exp_so3(DVec3::new(0.3, -0.5, 0.2));
        let t = DVec3::new(0.1, -0.05, 1.2);
        let px = DVec2::new(300.0, 250.0);
        for p in [
            DVec3::new(0.1, 0.2, 0.0),
            DVec3::new(-0.3, 0.1, 0.4),
            DVec3::new(0.2, -0.25, -0.3),
        ] {
            let (res, jac) = residual_and_jacobian(&k(), &r, t, p, px);
            let pc = r * p + t;
            let want = k().project(pc).unwrap() - px;
            assert!((res[0] - want.x).abs() < 1e-9 && (res[1] - want.y).abs() < 1e-9);
            let h = 1e-6;
            for j in 0..6 {
                let mut d = [0.0; 6];
                d[j] = h;
                let at = |sign: f64| {
                    let w = DVec3::new(d[0], d[1], d[2]) * sign;
                    let dt = DVec3::new(d[3], d[4], d[5]) * sign;
                    k().project(exp_so3(w) * r * p + t + dt).unwrap()
                };
                let dq = (at(1.0) - at(-1.0)) / (2.0 * h);
                for (row, want) in [dq.x, dq.y].into_iter().enumerate() {
                    let got = jac[row][j];
                    assert!(
                        (got - want).abs() < 1e-5 * want.abs().max(1.0),
                        "{p}: ∂{row}/∂{j} {got} vs {want}"
                    );
                }
            }
        }
    }

    /// Gauss–Newton converges quadratically near the optimum: from a pose 0.01 rad and 1 cm
    /// off, on exact pixels, a handful of steps reach the truth to 1e-10 (a wrong Jacobian
    /// converges linearly at best and needs many more).
    #[test]
    fn a_close_start_converges_in_a_few_steps() {
        let truth = Pose {
            rotation: exp_so3(DVec3::new(0.2, 0.4, -0.1)),
            translation: DVec3::new(0.05, 0.02, 1.0),
        };
        let object: Vec<DVec3> = (0..9)
            .map(|i| {
                DVec3::new(
                    (i % 3) as f64 - 1.0,
                    (i / 3) as f64 - 1.0,
                    0.3 * (i % 2) as f64,
                ) * 0.1
            })
            .collect();
        let image = seen(&truth, &object);
        let start = Pose {
            rotation: exp_so3(DVec3::new(0.01, 0.0, -0.005)) * truth.rotation,
            translation: truth.translation + DVec3::new(0.01, -0.005, 0.01),
        };
        let sol = refine_lm(&k(), &object, &image, start, &LmParams::default()).unwrap();
        assert!(sol.pose.rotation_angle_to(&truth) < 1e-10, "{sol:?}");
        assert!((sol.pose.translation - truth.translation).length() < 1e-10);
        assert!(sol.iterations <= 6, "{} iterations", sol.iterations);
        assert!(sol.reprojection_rms < 1e-7);
        // the iteration limit holds, and a start at the truth takes no step
        let two = LmParams {
            max_iterations: 2,
            ..Default::default()
        };
        let cut = refine_lm(&k(), &object, &image, start, &two).unwrap();
        assert_eq!(cut.iterations, 2);
        let exact = refine_lm(&k(), &object, &image, truth, &LmParams::default()).unwrap();
        assert_eq!(exact.iterations, 0);
    }

    /// The shape is judged relative to the largest spread (eigenvalues of the covariance,
    /// ascending): a middle one at most 1e-10 of the largest is a line, a smallest one at most
    /// 1e-10 a plane; at two scales, so that neither the threshold nor its scale can be
    /// absolute.
    #[test]
    fn shapes_relative_to_the_largest_spread() {
        for big in [1e-2, 1e2] {
            assert_eq!(shape([0.0, 5e-11 * big, big]), Shape::Collinear);
            assert_eq!(shape([0.0, 2e-10 * big, big]), Shape::Coplanar);
            assert_eq!(shape([5e-11 * big, 1e-3 * big, big]), Shape::Coplanar);
            assert_eq!(shape([2e-10 * big, 1e-3 * big, big]), Shape::General);
        }
        // the covariance of (±1, 0, 0) and (0, ±2, 0): diag(1/2, 2, 0), so eigenvalues 0, ½, 2
        let pts = [DVec3::X, -DVec3::X, DVec3::Y * 2.0, -DVec3::Y * 2.0]
            .map(|p| p + DVec3::new(3.0, -1.0, 5.0));
        let (c, w, _) = spread(&pts);
        assert!((c - DVec3::new(3.0, -1.0, 5.0)).length() < 1e-15);
        for (got, want) in w.iter().zip([0.0, 0.5, 2.0]) {
            assert!((got - want).abs() < 1e-12, "{w:?}");
        }
        // image points on one line are refused, a triangle is not
        let line = [
            DVec2::new(0.0, 1.0),
            DVec2::new(2.0, 2.0),
            DVec2::new(4.0, 3.0),
        ];
        assert!(matches!(
            check_image_spread(&line),
            Err(MathError::Degenerate(msg)) if msg.contains("image points are collinear")
        ));
        assert!(check_image_spread(&[DVec2::ZERO, DVec2::X, DVec2::Y]).is_ok());
    }

    /// From far off (a 1.35 rad turn and 0.6 m), far outside the quadratic region, the
    /// refinement still reaches the truth, in more than the close start's few steps.
    #[test]
    fn a_far_start_still_reaches_the_truth() {
        let (truth, object) = ring(0.12);
        let image = seen(&truth, &object);
        let start = Pose {
            rotation: exp_so3(DVec3::new(0.9, -0.8, 0.6)) * truth.rotation,
            translation: truth.translation + DVec3::new(0.3, -0.2, 0.5),
        };
        let before = reprojection_rms(&k(), &start, &object, &image).unwrap();
        let sol = refine_lm(&k(), &object, &image, start, &LmParams::default()).unwrap();
        assert!(
            sol.pose.rotation_angle_to(&truth) < 1e-9,
            "{sol:?} from {before} px"
        );
        assert!((sol.pose.translation - truth.translation).length() < 1e-9);
        assert!(
            sol.iterations > 3 && sol.iterations < 50,
            "{}",
            sol.iterations
        );
    }

    /// The RMS by hand: two points, one exact and one 3 px right and 4 px down (5 px), give
    /// √(25/2); a point behind the camera is an error.
    #[test]
    fn reprojection_rms_by_hand() {
        let pose = Pose::IDENTITY;
        let object = [DVec3::new(0.0, 0.0, 2.0), DVec3::new(0.1, 0.1, 1.0)];
        let mut image = [DVec2::new(320.0, 240.0), DVec2::new(400.0, 310.0)];
        image[1] += DVec2::new(3.0, 4.0);
        let rms = reprojection_rms(&k(), &pose, &object, &image).unwrap();
        assert!((rms - (12.5f64).sqrt()).abs() < 1e-12, "{rms}");
        let behind = [DVec3::new(0.0, 0.0, -1.0), object[1]];
        assert!(reprojection_rms(&k(), &pose, &behind, &image).is_err());
        // the solver's cost is the sum of squares, 0 + 3² + 4²
        let e = cost(&k(), &DMat3::IDENTITY, DVec3::ZERO, &object, &image).unwrap();
        assert!((e - 25.0).abs() < 1e-9, "{e}");
    }

    /// Every point must be in front of the camera, strictly: a point at depth exactly 0 or
    /// behind is refused, by the check and by the solver's start.
    #[test]
    fn points_at_or_behind_the_camera_are_refused() {
        let pose = Pose {
            rotation: DMat3::IDENTITY,
            translation: DVec3::new(0.0, 0.0, 1.0),
        };
        let mut object = vec![
            DVec3::new(0.0, 0.0, 0.0),
            DVec3::new(0.1, 0.0, 0.0),
            DVec3::new(0.0, 0.1, 0.0),
            DVec3::new(0.1, 0.1, 0.0),
        ];
        let image = seen(&pose, &object);
        assert!(check_in_front(&pose, &object).is_ok());
        object[3].z = -1.0;
        assert!(matches!(
            check_in_front(&pose, &object),
            Err(MathError::BehindCamera { depth }) if depth == 0.0
        ));
        assert!(matches!(
            refine_lm(&k(), &object, &image, pose, &LmParams::default()),
            Err(MathError::BehindCamera { .. })
        ));
        object[3].z = -1.5;
        assert!(matches!(
            check_in_front(&pose, &object),
            Err(MathError::BehindCamera { depth }) if depth == -0.5
        ));
    }

    /// An initial rotation must be one: RᵀR = I within 1e-6 and det +1. A reflection, a
    /// matrix scaled by 1 + 1e-5 and a NaN are refused; one scaled by 1 + 1e-7 is taken.
    #[test]
    fn initial_poses_must_be_rotations() {
        let object: Vec<DVec3> = (0..4)
            .map(|i| DVec3::new((i % 2) as f64, (i / 2) as f64, 0.0) * 0.1)
            .collect();
        let truth = Pose {
            rotation: DMat3::IDENTITY,
            translation: DVec3::new(0.0, 0.0, 1.0),
        };
        let image = seen(&truth, &object);
        let with = |rotation: DMat3| {
            refine_lm(
                &k(),
                &object,
                &image,
                Pose {
                    rotation,
                    translation: truth.translation,
                },
                &LmParams::default(),
            )
        };
        let reflect = DMat3::from_diagonal(DVec3::new(1.0, 1.0, -1.0));
        assert!(matches!(
            with(reflect * DMat3::from_rotation_z(0.1)),
            Err(MathError::InvalidParameter { .. })
        ));
        assert!(matches!(
            with(DMat3::IDENTITY * (1.0 + 1e-5)),
            Err(MathError::InvalidParameter { .. })
        ));
        assert!(with(DMat3::IDENTITY * (1.0 + 1e-7)).is_ok());
        let mut nan = DMat3::IDENTITY;
        nan.x_axis.y = f64::NAN;
        assert!(matches!(with(nan), Err(MathError::NonFinite { .. })));
    }

    /// A wide object (radius 0.5 at 0.8 m) and starts whose plain Gauss–Newton step raises
    /// the error. Levenberg–Marquardt must refuse that step, damp and retry, never let the
    /// error rise from one iteration to the next, and still reach the truth.
    #[test]
    fn a_step_that_raises_the_error_is_damped_and_retried() {
        let (truth, object) = ring(0.5);
        let image = seen(&truth, &object);
        for (w, dt) in [
            (DVec3::new(0.06, 0.24, 0.01), DVec3::new(0.05, -0.13, 0.37)),
            (
                DVec3::new(-0.19, -0.29, -0.18),
                DVec3::new(-0.14, 0.07, 0.57),
            ),
        ] {
            let start = Pose {
                rotation: exp_so3(w) * truth.rotation,
                translation: truth.translation + dt,
            };
            let (r, t) = (start.rotation, start.translation);
            let e0 = cost(&k(), &r, t, &object, &image).unwrap();
            let (jtj, jtr) = normal_equations(&k(), &r, t, &object, &image);
            let d = solve(jtj, jtr.map(|v| -v)).unwrap();
            let r_gn = exp_so3(DVec3::new(d[0], d[1], d[2])) * r;
            let t_gn = t + DVec3::new(d[3], d[4], d[5]);
            let e_gn = cost(&k(), &r_gn, t_gn, &object, &image).unwrap();
            assert!(
                e_gn > 1.05 * e0,
                "the plain step must overshoot: {e0} → {e_gn}"
            );

            let sol = refine_lm(&k(), &object, &image, start, &LmParams::default()).unwrap();
            assert!(sol.pose.rotation_angle_to(&truth) < 1e-9, "{sol:?}");
            assert!((sol.pose.translation - truth.translation).length() < 1e-9);
            let mut last = e0;
            for n in 1..=sol.iterations {
                let cut = LmParams {
                    max_iterations: n,
                    ..Default::default()
                };
                let p = refine_lm(&k(), &object, &image, start, &cut).unwrap().pose;
                let e = cost(&k(), &p.rotation, p.translation, &object, &image).unwrap();
                assert!(e <= last * (1.0 + 1e-12), "iteration {n}: {last} → {e}");
                last = e;
            }
        }
    }

    /// Each stopping rule alone ends the iteration at the first step its doc names, found
    /// here from the trajectory itself (the poses after 1, 2, … iterations): on pixels with
    /// up to 0.6 px of fixed noise, from far off, the step rule (the step's length against
    /// tol·(1 + |t|)) and the cost rule (the fall against tol times the error before the
    /// step), each at two tolerances.
    #[test]
    fn each_stopping_rule_ends_where_its_doc_says() {
        let (truth, object) = ring(0.12);
        let image: Vec<DVec2> = seen(&truth, &object)
            .iter()
            .enumerate()
            .map(|(i, p)| {
                let noise = DVec2::new(((i * 7) % 5) as f64 * 0.3, ((i * 3) % 4) as f64 * 0.4);
                *p + noise - 0.6
            })
            .collect();
        let start = Pose {
            rotation: exp_so3(DVec3::new(0.9, -0.8, 0.6)) * truth.rotation,
            translation: truth.translation + DVec3::new(0.3, -0.2, 0.5),
        };
        let after = |n: usize| {
            let cut = LmParams {
                max_iterations: n,
                step_tolerance: 0.0,
                cost_tolerance: 0.0,
            };
            let p = refine_lm(&k(), &object, &image, start, &cut).unwrap().pose;
            let e = cost(&k(), &p.rotation, p.translation, &object, &image).unwrap();
            (p, e)
        };
        let path: Vec<(Pose, f64)> = (0..12).map(after).collect();
        /// The first iteration after which `rule(before, after)` holds.
        fn first(path: &[(Pose, f64)], rule: impl Fn(&(Pose, f64), &(Pose, f64)) -> bool) -> usize {
            (1..path.len())
                .find(|&n| rule(&path[n - 1], &path[n]))
                .unwrap()
        }
        let by_step = |tol: f64| {
            first(&path, |(a, _), (b, _)| {
                let step = (a.rotation_angle_to(b).powi(2)
                    + (b.translation - a.translation).length_squared())
                .sqrt();
                step < tol * (1.0 + b.translation.length())
            })
        };
        let by_cost = |tol: f64| first(&path, |(_, ea), (_, eb)| ea - eb <= tol * ea);
        // 0.07 falls between √(|ω|² − |δt|²) and √(|ω|² + |δt|²) of the third step, and 0.7
        // between the fall of the fourth step relative to the error before and after it
        for (step_tolerance, cost_tolerance, want) in [
            (0.01, 0.0, by_step(0.01)),
            (0.07, 0.0, by_step(0.07)),
            (0.0, 1e-3, by_cost(1e-3)),
            (0.0, 0.7, by_cost(0.7)),
        ] {
            // every rule must stop well before the error stops changing
            assert!((3..8).contains(&want), "{want}");
            let params = LmParams {
                step_tolerance,
                cost_tolerance,
                ..Default::default()
            };
            let sol = refine_lm(&k(), &object, &image, start, &params).unwrap();
            assert_eq!(sol.iterations, want, "{params:?}");
        }
    }
}
