//! Tracking (Skript 3.3): the lecture's 2D marker model, in `f64`.
//!
//! A 2D camera at `eye` looks along the unit vector y_c; x_c = (y_c.y, −y_c.x) is y_c turned
//! clockwise (decision 5 of [`crate::lecture_notes`]). A world point p has camera coordinates
//! x = (p − eye)·x_c (sideways) and z = (p − eye)·y_c (depth). The 1D intrinsics
//! K = ((f, c), (0, 1)) map (x, z) homogeneously to the pixel u = (f x + c z) / z. The
//! reprojection error of the marker corners cᵢ observed at pixels xᵢ is ε = Σ (u(cᵢ) − xᵢ)²,
//! the quantity the tracker minimises.

// Index loops mirror the matrix formulas they implement; `!(x > 0.0)` is meant: NaN fails it.
#![allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]

use glam::DVec2;

use crate::error::{MathError, Result};

/// The 1D pinhole intrinsics K = ((f, c), (0, 1)) of the 2D marker exercise.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Intrinsics1d {
    /// Focal length f in pixels.
    pub focal: f64,
    /// Principal point c in pixels.
    pub center: f64,
}

impl Intrinsics1d {
    /// From the lecture's 2×2 matrix (rows); the bottom row must be (0, 1) and f > 0.
    pub fn from_rows(k: [[f64; 2]; 2]) -> Result<Self> {
        if k.iter().flatten().any(|v| !v.is_finite()) {
            return Err(MathError::NonFinite {
                what: "1D intrinsics",
            });
        }
        if k[1] != [0.0, 1.0] {
            return Err(MathError::DegenerateCamera(
                "1D intrinsics need the bottom row (0, 1)",
            ));
        }
        if k[0][0] <= 0.0 {
            return Err(MathError::DegenerateCamera("focal length must be positive"));
        }
        Ok(Self {
            focal: k[0][0],
            center: k[0][1],
        })
    }

    /// The pixel of a camera-space point (x, z): (f x + c z) / z. Fails with
    /// [`MathError::BehindCamera`] for z ≤ 0.
    pub fn project(&self, p_in_camera: DVec2) -> Result<f64> {
        let (x, z) = (p_in_camera.x, p_in_camera.y);
        if !(x.is_finite() && z.is_finite()) {
            return Err(MathError::NonFinite {
                what: "camera point",
            });
        }
        if z <= 1e-12 {
            return Err(MathError::BehindCamera { depth: z });
        }
        Ok((self.focal * x + self.center * z) / z)
    }
}

/// The pose of the 2D tracking camera.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MarkerCamera2d {
    /// Eye position.
    pub eye: DVec2,
    /// Unit viewing direction y_c.
    pub y_c: DVec2,
    /// Unit x axis x_c = (y_c.y, −y_c.x), to the right.
    pub x_c: DVec2,
}

impl MarkerCamera2d {
    /// A camera at `eye` looking along `view_dir` (normalised here); fails for a zero
    /// direction.
    pub fn new(eye: DVec2, view_dir: DVec2) -> Result<Self> {
        if !(eye.is_finite() && view_dir.is_finite()) {
            return Err(MathError::NonFinite {
                what: "camera pose",
            });
        }
        let l = view_dir.length();
        if l <= 1e-12 {
            return Err(MathError::DegenerateCamera("zero viewing direction"));
        }
        let y_c = view_dir / l;
        Ok(Self {
            eye,
            y_c,
            x_c: DVec2::new(y_c.y, -y_c.x),
        })
    }

    /// Camera coordinates (x, z) = ((p − eye)·x_c, (p − eye)·y_c) of a world point.
    pub fn to_camera(&self, p_in_world: DVec2) -> DVec2 {
        let d = p_in_world - self.eye;
        DVec2::new(d.dot(self.x_c), d.dot(self.y_c))
    }

    /// The pixels of `points`; fails with [`MathError::BehindCamera`] when any is behind.
    pub fn project(&self, k: &Intrinsics1d, points: &[DVec2]) -> Result<Vec<f64>> {
        points
            .iter()
            .map(|p| k.project(self.to_camera(*p)))
            .collect()
    }

    /// The reprojection error ε = Σ (u(cᵢ) − xᵢ)² of marker corners observed at `observed`.
    pub fn reprojection_error(
        &self,
        k: &Intrinsics1d,
        corners: &[DVec2],
        observed: &[f64],
    ) -> Result<f64> {
        if corners.len() != observed.len() {
            return Err(MathError::DimensionMismatch {
                operation: "reprojection_error",
                expected: format!("{} observations, one per corner", corners.len()),
                found: format!("{}", observed.len()),
            });
        }
        let pixels = self.project(k, corners)?;
        Ok(pixels
            .iter()
            .zip(observed)
            .map(|(u, x)| (u - x) * (u - x))
            .sum())
    }
}

/// Parameters of the 2D marker trackers.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct Tracking2dParams {
    /// Gradient descent step size s in δ ← δ − s ∇ε (px⁻² · unit²). Default 1e-5.
    pub step_size: f64,
    /// Forward-difference step h of the numerical gradient (world units / radians). Default 1e-7.
    pub h: f64,
    /// Most iterations. Default 20 000.
    pub max_iterations: usize,
    /// Stop when ε (px²) falls below this. Default 1e-10.
    pub tolerance: f64,
    /// Stop when one iteration lowers ε by less than this (px²). Default 1e-14.
    pub min_change: f64,
}

impl Default for Tracking2dParams {
    fn default() -> Self {
        Self {
            step_size: 1e-5,
            h: 1e-7,
            max_iterations: 20_000,
            tolerance: 1e-10,
            min_change: 1e-14,
        }
    }
}

/// The outcome of a 2D tracker.
#[derive(Debug, Clone, PartialEq)]
pub struct Tracking2dResult {
    /// The estimated camera.
    pub camera: MarkerCamera2d,
    /// The final reprojection error ε (px²).
    pub error: f64,
    /// Iterations run.
    pub iterations: usize,
    /// ε after each iteration (index 0 = the start), for plots.
    pub history: Vec<f64>,
}

impl MarkerCamera2d {
    /// The pose parameters (eye.x, eye.y, φ) with y_c = (cos φ, sin φ).
    pub fn parameters(&self) -> [f64; 3] {
        [self.eye.x, self.eye.y, self.y_c.y.atan2(self.y_c.x)]
    }

    /// The camera of the pose parameters (eye.x, eye.y, φ).
    pub fn from_parameters(p: [f64; 3]) -> Result<Self> {
        Self::new(DVec2::new(p[0], p[1]), DVec2::new(p[2].cos(), p[2].sin()))
    }

    fn checked_error(&self, k: &Intrinsics1d, corners: &[DVec2], observed: &[f64]) -> Result<f64> {
        if observed.iter().any(|x| !x.is_finite()) || corners.iter().any(|c| !c.is_finite()) {
            return Err(MathError::NonFinite {
                what: "marker corners or observations",
            });
        }
        self.reprojection_error(k, corners, observed)
    }

    /// The lecture's tracker (Skript 3.3, the method of 6.3.1 applied to the pose): gradient
    /// descent on ε over (eye, φ) with forward-difference gradients. As in the IK solver, a
    /// step that would raise ε is retried with half the step size (a safeguard the lecture
    /// does not need for its small example). Fails when the start sees a corner behind the
    /// camera (decision 5 of [`crate::lecture_notes`]).
    pub fn track_gradient_descent(
        &self,
        k: &Intrinsics1d,
        corners: &[DVec2],
        observed: &[f64],
        params: &Tracking2dParams,
    ) -> Result<Tracking2dResult> {
        if !(params.step_size > 0.0 && params.h > 0.0) {
            return Err(MathError::InvalidParameter {
                name: "step_size/h",
                value: params.step_size.min(params.h),
                reason: "step size and difference step must be positive",
            });
        }
        let mut p = self.parameters();
        let eval = |p: [f64; 3]| -> Result<f64> {
            Self::from_parameters(p)?.checked_error(k, corners, observed)
        };
        let mut e = eval(p)?;
        let mut history = vec![e];
        let mut s = params.step_size;
        let mut iterations = 0;
        while iterations < params.max_iterations && e > params.tolerance {
            iterations += 1;
            let mut g = [0.0; 3];
            for i in 0..3 {
                let mut q = p;
                q[i] += params.h;
                // a difference point behind the camera gives no gradient: stop there
                g[i] = (eval(q)? - e) / params.h;
            }
            let mut improved = None;
            for _ in 0..60 {
                let q = [p[0] - s * g[0], p[1] - s * g[1], p[2] - s * g[2]];
                match eval(q) {
                    Ok(eq) if eq < e => {
                        improved = Some((q, eq));
                        break;
                    }
                    _ => s *= 0.5,
                }
            }
            let Some((q, eq)) = improved else { break };
            let change = e - eq;
            p = q;
            e = eq;
            history.push(e);
            if change < params.min_change {
                break;
            }
        }
        Ok(Tracking2dResult {
            camera: Self::from_parameters(p)?,
            error: e,
            iterations,
            history,
        })
    }

    /// One corner's pixel residual u(c) − x_obs and its derivatives by (eye.x, eye.y, φ):
    /// ∂x/∂eye = −x_c, ∂z/∂eye = −y_c, ∂x/∂φ = z, ∂z/∂φ = −x (turning y_c by dφ turns x_c
    /// along with it), and ∂u/∂x = f/z, ∂u/∂z = −f x/z².
    fn residual_and_jacobian(
        &self,
        k: &Intrinsics1d,
        corner: DVec2,
        x_obs: f64,
    ) -> Result<(f64, [f64; 3])> {
        let d = corner - self.eye;
        let (x, z) = (d.dot(self.x_c), d.dot(self.y_c));
        let r = k.project(DVec2::new(x, z))? - x_obs;
        let (du_dx, du_dz) = (k.focal / z, -k.focal * x / (z * z));
        let j = [
            -du_dx * self.x_c.x - du_dz * self.y_c.x,
            -du_dx * self.x_c.y - du_dz * self.y_c.y,
            du_dx * z - du_dz * x,
        ];
        Ok((r, j))
    }

    /// The full Gauss–Newton step (JᵀJ + μI) δ = −Jᵀr in (eye.x, eye.y, φ), with μ = 10⁻⁹ of
    /// JᵀJ's trace: two corners give only two residuals for three parameters, and μ picks the
    /// step of least length among the exact ones.
    fn gauss_newton_step(
        &self,
        k: &Intrinsics1d,
        corners: &[DVec2],
        observed: &[f64],
    ) -> Result<[f64; 3]> {
        let mut jtj = [[0.0; 3]; 3];
        let mut jtr = [0.0; 3];
        for (c, x_obs) in corners.iter().zip(observed) {
            let (r, j) = self.residual_and_jacobian(k, *c, *x_obs)?;
            for a in 0..3 {
                jtr[a] += j[a] * r;
                for b in 0..3 {
                    jtj[a][b] += j[a] * j[b];
                }
            }
        }
        let mu = 1e-9 * (jtj[0][0] + jtj[1][1] + jtj[2][2]).max(1e-300);
        for (a, row) in jtj.iter_mut().enumerate() {
            row[a] += mu;
        }
        super::linalg::solve(jtj, jtr.map(|v| -v))
    }

    /// Gauss–Newton on the corner residuals with the analytic Jacobian (beyond the lecture).
    /// With two corners and three pose parameters the normal equations are rank-deficient, so
    /// a tiny Levenberg damping picks the minimum-norm step; a step that raises ε is halved.
    pub fn track_gauss_newton(
        &self,
        k: &Intrinsics1d,
        corners: &[DVec2],
        observed: &[f64],
        params: &Tracking2dParams,
    ) -> Result<Tracking2dResult> {
        let mut cam = *self;
        let mut e = cam.checked_error(k, corners, observed)?;
        let mut history = vec![e];
        let mut iterations = 0;
        while iterations < params.max_iterations.min(200) && e > params.tolerance {
            iterations += 1;
            let step = cam.gauss_newton_step(k, corners, observed)?;
            let p = cam.parameters();
            let mut scale = 1.0;
            let mut next = None;
            for _ in 0..40 {
                let q = [
                    p[0] + scale * step[0],
                    p[1] + scale * step[1],
                    p[2] + scale * step[2],
                ];
                if let Ok(c2) = Self::from_parameters(q)
                    && let Ok(e2) = c2.checked_error(k, corners, observed)
                    && e2 < e
                {
                    next = Some((c2, e2));
                    break;
                }
                scale *= 0.5;
            }
            let Some((c2, e2)) = next else { break };
            let change = e - e2;
            cam = c2;
            e = e2;
            history.push(e);
            if change < params.min_change {
                break;
            }
        }
        Ok(Tracking2dResult {
            camera: cam,
            error: e,
            iterations,
            history,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The exercise of Skript 3.3: K = ((128, 128), (0, 1)), corners (3, 1) and (4, 2) seen at
    /// pixels 150 and 100, the start eye = (1, 4) looking along (1, −1).
    struct Exercise {
        k: Intrinsics1d,
        corners: [DVec2; 2],
        observed: [f64; 2],
        start: MarkerCamera2d,
    }

    fn exercise() -> Exercise {
        Exercise {
            k: Intrinsics1d::from_rows([[128.0, 128.0], [0.0, 1.0]]).unwrap(),
            corners: [DVec2::new(3.0, 1.0), DVec2::new(4.0, 2.0)],
            observed: [150.0, 100.0],
            start: MarkerCamera2d::new(DVec2::new(1.0, 4.0), DVec2::new(1.0, -1.0)).unwrap(),
        }
    }

    type Track = fn(
        &MarkerCamera2d,
        &Intrinsics1d,
        &[DVec2],
        &[f64],
        &Tracking2dParams,
    ) -> Result<Tracking2dResult>;

    const TRACKERS: [(&str, Track); 2] = [
        ("gradient descent", MarkerCamera2d::track_gradient_descent),
        ("Gauss-Newton", MarkerCamera2d::track_gauss_newton),
    ];

    #[test]
    fn true_pose_has_zero_error_and_behind_is_reported() {
        let k = Intrinsics1d::from_rows([[128.0, 128.0], [0.0, 1.0]]).unwrap();
        let cam = MarkerCamera2d::new(DVec2::new(1.0, 4.0), DVec2::new(1.0, -1.0)).unwrap();
        let corners = [DVec2::new(3.0, 1.0), DVec2::new(4.0, 2.0)];
        let px = cam.project(&k, &corners).unwrap();
        assert!(cam.reprojection_error(&k, &corners, &px).unwrap() < 1e-20);
        let behind = MarkerCamera2d::new(DVec2::new(4.0, 1.0), DVec2::new(1.0, -1.0)).unwrap();
        assert!(matches!(
            behind.reprojection_error(&k, &corners, &px),
            Err(MathError::BehindCamera { .. })
        ));
        assert!(Intrinsics1d::from_rows([[128.0, 128.0], [1.0, 1.0]]).is_err());
        assert!(MarkerCamera2d::new(DVec2::ZERO, DVec2::ZERO).is_err());
        assert!(cam.reprojection_error(&k, &corners, &px[..1]).is_err());
    }

    #[test]
    fn both_trackers_fit_the_exercise_observations() {
        let Exercise {
            k,
            corners,
            observed,
            start,
        } = exercise();
        let e0 = start.reprojection_error(&k, &corners, &observed).unwrap();
        let p = Tracking2dParams::default();
        let gd = start
            .track_gradient_descent(&k, &corners, &observed, &p)
            .unwrap();
        let gn = start
            .track_gauss_newton(&k, &corners, &observed, &p)
            .unwrap();
        for r in [&gd, &gn] {
            assert!(r.error < 1e-6 * e0.max(1.0), "{} from {e0}", r.error);
            assert!(r.history.windows(2).all(|w| w[1] < w[0]));
            let px = r.camera.project(&k, &corners).unwrap();
            assert!((px[0] - 150.0).abs() < 1e-3 && (px[1] - 100.0).abs() < 1e-3);
        }
        // Gauss–Newton needs far fewer iterations than first-order descent
        assert!(
            gn.iterations * 10 < gd.iterations,
            "{} vs {}",
            gn.iterations,
            gd.iterations
        );
        // the printed start sees the marker behind it
        let behind = MarkerCamera2d::new(DVec2::new(4.0, 1.0), DVec2::new(1.0, -1.0)).unwrap();
        assert!(matches!(
            behind.track_gradient_descent(&k, &corners, &observed, &p),
            Err(MathError::BehindCamera { .. })
        ));
        assert!(
            start
                .track_gauss_newton(&k, &corners, &[f64::NAN, 1.0], &p)
                .is_err()
        );
    }

    /// The exercise's start pose worked by hand (Skript 3.3): eye (1, 4), y_c = (1, −1)/√2,
    /// so x_c = (−1, −1)/√2; corner (3, 1) is d = (2, −3) from the eye, x = 1/√2, z = 5/√2,
    /// u = 128·(1/5) + 128 = 153.6; corner (4, 2): d = (3, −2), x = −1/√2, z = 5/√2,
    /// u = 102.4; ε = 3.6² + 2.4² = 18.72.
    #[test]
    fn the_exercise_start_by_hand() {
        let k = Intrinsics1d::from_rows([[128.0, 128.0], [0.0, 1.0]]).unwrap();
        assert_eq!((k.focal, k.center), (128.0, 128.0));
        let cam = MarkerCamera2d::new(DVec2::new(1.0, 4.0), DVec2::new(3.0, -3.0)).unwrap();
        let r = core::f64::consts::FRAC_1_SQRT_2;
        assert!((cam.y_c - DVec2::new(r, -r)).length() < 1e-15);
        assert!((cam.x_c - DVec2::new(-r, -r)).length() < 1e-15);
        let c = cam.to_camera(DVec2::new(3.0, 1.0));
        assert!((c - DVec2::new(r, 5.0 * r)).length() < 1e-14, "{c}");
        let corners = [DVec2::new(3.0, 1.0), DVec2::new(4.0, 2.0)];
        let px = cam.project(&k, &corners).unwrap();
        assert!(
            (px[0] - 153.6).abs() < 1e-12 && (px[1] - 102.4).abs() < 1e-12,
            "{px:?}"
        );
        let e = cam
            .reprojection_error(&k, &corners, &[150.0, 100.0])
            .unwrap();
        assert!((e - 18.72).abs() < 1e-10, "{e}");
        // the pose parameters: φ = atan2(−1, 1) = −π/4, and back
        let p = cam.parameters();
        assert_eq!(p[..2], [1.0, 4.0]);
        assert!((p[2] + core::f64::consts::FRAC_PI_4).abs() < 1e-15);
        let back = MarkerCamera2d::from_parameters(p).unwrap();
        assert!((back.y_c - cam.y_c).length() < 1e-15 && back.eye == cam.eye);
        // u = (f x + c z) / z at one point by hand: (128·1 + 128·2) / 2 = 192
        assert_eq!(k.project(DVec2::new(1.0, 2.0)).unwrap(), 192.0);
    }

    /// Every refusal of the 2D model, each alone.
    #[test]
    fn bad_intrinsics_points_and_parameters_are_refused() {
        let nf = |r: Result<Intrinsics1d>| matches!(r, Err(MathError::NonFinite { .. }));
        let dg = |r: Result<Intrinsics1d>| matches!(r, Err(MathError::DegenerateCamera(_)));
        assert!(nf(Intrinsics1d::from_rows([[f64::NAN, 1.0], [0.0, 1.0]])));
        assert!(nf(Intrinsics1d::from_rows([
            [1.0, 1.0],
            [0.0, f64::INFINITY]
        ])));
        assert!(dg(Intrinsics1d::from_rows([[0.0, 1.0], [0.0, 1.0]])));
        assert!(dg(Intrinsics1d::from_rows([[-2.0, 1.0], [0.0, 1.0]])));
        assert!(dg(Intrinsics1d::from_rows([[1.0, 1.0], [0.0, 2.0]])));
        let k = Intrinsics1d::from_rows([[100.0, 50.0], [0.0, 1.0]]).unwrap();
        for p in [DVec2::new(f64::NAN, 1.0), DVec2::new(0.0, f64::INFINITY)] {
            assert!(
                matches!(k.project(p), Err(MathError::NonFinite { .. })),
                "{p}"
            );
        }
        for z in [0.0, 1e-12, -1.0] {
            assert!(matches!(
                k.project(DVec2::new(0.0, z)),
                Err(MathError::BehindCamera { .. })
            ));
        }
        assert!(k.project(DVec2::new(0.0, 2e-12)).is_ok());
        for (eye, dir) in [
            (DVec2::new(f64::NAN, 0.0), DVec2::X),
            (DVec2::ZERO, DVec2::new(0.0, f64::INFINITY)),
        ] {
            assert!(matches!(
                MarkerCamera2d::new(eye, dir),
                Err(MathError::NonFinite { .. })
            ));
        }
        assert!(MarkerCamera2d::new(DVec2::ZERO, DVec2::new(1e-12, 0.0)).is_err());
        assert!(MarkerCamera2d::new(DVec2::ZERO, DVec2::new(2e-12, 0.0)).is_ok());
        let cam = MarkerCamera2d::new(DVec2::new(1.0, 4.0), DVec2::new(1.0, -1.0)).unwrap();
        let corners = [DVec2::new(3.0, 1.0), DVec2::new(4.0, 2.0)];
        for bad in [
            Tracking2dParams {
                step_size: 0.0,
                ..Default::default()
            },
            Tracking2dParams {
                h: 0.0,
                ..Default::default()
            },
            Tracking2dParams {
                h: f64::NAN,
                ..Default::default()
            },
        ] {
            assert!(matches!(
                cam.track_gradient_descent(&k, &corners, &[150.0, 100.0], &bad),
                Err(MathError::InvalidParameter { .. })
            ));
        }
        let inf_corner = [DVec2::new(3.0, 1.0), DVec2::new(f64::INFINITY, 2.0)];
        assert!(matches!(
            cam.track_gauss_newton(&k, &inf_corner, &[150.0, 100.0], &Default::default()),
            Err(MathError::NonFinite { .. })
        ));
    }

    /// The stopping rules by their values: no iteration at max_iterations = 0 or when the
    /// start is already within tolerance, one when any improvement is below min_change.
    #[test]
    fn stopping_rules_by_their_values() {
        let Exercise {
            k,
            corners,
            observed,
            start,
        } = exercise();
        for (name, track) in TRACKERS {
            let run = |p: Tracking2dParams| track(&start, &k, &corners, &observed, &p).unwrap();
            let none = run(Tracking2dParams {
                max_iterations: 0,
                ..Default::default()
            });
            assert_eq!((none.iterations, none.history.len()), (0, 1), "{name}");
            assert!((none.error - 18.72).abs() < 1e-10, "{name}");
            // gradient descent rebuilds the camera from (eye, φ): the same pose to rounding
            assert_eq!(none.camera.eye, start.eye, "{name}");
            assert!((none.camera.y_c - start.y_c).length() < 1e-15, "{name}");
            // ε = 18.72 at the start: a tolerance just above it is met at once
            // and exactly at the start's own ε (the loop runs while ε > tolerance)
            let at = run(Tracking2dParams {
                tolerance: none.error,
                ..Default::default()
            });
            assert_eq!(at.iterations, 0, "{name}");
            let met = run(Tracking2dParams {
                tolerance: 18.72 + 1e-9,
                ..Default::default()
            });
            assert_eq!(met.iterations, 0, "{name}");
            let one = run(Tracking2dParams {
                min_change: 1e9,
                ..Default::default()
            });
            assert_eq!((one.iterations, one.history.len()), (1, 2), "{name}");
            assert!(one.error < 18.72, "{name}");
            let capped = run(Tracking2dParams {
                max_iterations: 3,
                ..Default::default()
            });
            assert_eq!(capped.iterations, 3, "{name}");
        }
    }

    /// The analytic Jacobian against central difference quotients of the pixel by
    /// (eye.x, eye.y, φ), through [`MarkerCamera2d::from_parameters`] (h = 10⁻⁶), at three
    /// cameras and both corners; the residual against the projection.
    #[test]
    fn the_corner_jacobian_is_the_difference_quotient() {
        let k = Intrinsics1d::from_rows([[128.0, 128.0], [0.0, 1.0]]).unwrap();
        for p in [[1.0, 4.0, -0.785], [0.0, 8.0, -0.9], [2.5, 5.0, -1.6]] {
            let cam = MarkerCamera2d::from_parameters(p).unwrap();
            for c in [DVec2::new(3.0, 1.0), DVec2::new(4.0, 2.0)] {
                let (r, j) = cam.residual_and_jacobian(&k, c, 120.0).unwrap();
                let u = cam.project(&k, &[c]).unwrap()[0];
                assert!((r - (u - 120.0)).abs() < 1e-12);
                for i in 0..3 {
                    let at = |s: f64| {
                        let mut q = p;
                        q[i] += s * 1e-6;
                        MarkerCamera2d::from_parameters(q)
                            .unwrap()
                            .project(&k, &[c])
                            .unwrap()[0]
                    };
                    let want = (at(1.0) - at(-1.0)) / 2e-6;
                    assert!(
                        (j[i] - want).abs() < 1e-6 * want.abs().max(1.0),
                        "{p:?} {c}: ∂u/∂p{i} {} vs {want}",
                        j[i]
                    );
                }
            }
        }
    }

    /// With two corners J is 2×3 and (JᵀJ + μI)⁻¹Jᵀ = Jᵀ(JJᵀ + μI)⁻¹, so the damped step is
    /// δ = −Jᵀ(JJᵀ + μI)⁻¹r with a 2×2 inverted by hand; at μ = 0 that is the exact step of
    /// least length, which the damped one stays within 10⁻⁴ of. (The 3×3 solve is accurate to
    /// 2·10⁻⁹ here, its matrix being singular but for μ, and is checked to 10⁻⁸; the damping
    /// moves the step by ~10⁻⁵, and μ taken from a wrong trace by ~10⁻⁸ already.)
    #[test]
    fn the_step_is_the_least_length_exact_one() {
        let Exercise {
            k,
            corners,
            observed,
            ..
        } = exercise();
        for p in [[1.0, 4.0, -0.785], [0.0, 8.0, -0.9]] {
            let cam = MarkerCamera2d::from_parameters(p).unwrap();
            let (r0, j0) = cam
                .residual_and_jacobian(&k, corners[0], observed[0])
                .unwrap();
            let (r1, j1) = cam
                .residual_and_jacobian(&k, corners[1], observed[1])
                .unwrap();
            let dot = |a: &[f64; 3], b: &[f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
            let (a, b, d) = (dot(&j0, &j0), dot(&j0, &j1), dot(&j1, &j1));
            // y = (JJᵀ + μI)⁻¹ r, δ = −Jᵀ y, with μ = 10⁻⁹ tr(JᵀJ) = 10⁻⁹ (a + d)
            let step = |mu: f64| -> [f64; 3] {
                let (a, d) = (a + mu, d + mu);
                let det = a * d - b * b;
                let y = [(d * r0 - b * r1) / det, (a * r1 - b * r0) / det];
                core::array::from_fn(|i| -(j0[i] * y[0] + j1[i] * y[1]))
            };
            let damped = step(1e-9 * (a + d));
            let exact = step(0.0);
            let got = cam.gauss_newton_step(&k, &corners, &observed).unwrap();
            let size = dot(&exact, &exact).sqrt();
            for i in 0..3 {
                assert!(
                    (got[i] - damped[i]).abs() < 1e-8 * size,
                    "{got:?} vs {damped:?}"
                );
                assert!(
                    (got[i] - exact[i]).abs() < 1e-4 * size,
                    "{got:?} vs {exact:?}"
                );
            }
        }
    }

    /// Starts whose full Gauss–Newton step raises ε 900-fold or puts a corner behind the
    /// camera: the step is halved until ε falls, ε falls at every iteration, and the fit is
    /// reached all the same.
    #[test]
    fn a_step_that_overshoots_is_halved() {
        let Exercise {
            k,
            corners,
            observed,
            ..
        } = exercise();
        for p in [[0.0, 8.0, -0.9], [-1.0, 8.0, -0.6]] {
            let cam = MarkerCamera2d::from_parameters(p).unwrap();
            let e0 = cam.reprojection_error(&k, &corners, &observed).unwrap();
            let d = cam.gauss_newton_step(&k, &corners, &observed).unwrap();
            let full = MarkerCamera2d::from_parameters([p[0] + d[0], p[1] + d[1], p[2] + d[2]])
                .unwrap()
                .reprojection_error(&k, &corners, &observed);
            assert!(
                full.as_ref().map_or(true, |e| *e > 100.0 * e0),
                "{full:?} from {e0}"
            );
            let r = cam
                .track_gauss_newton(&k, &corners, &observed, &Default::default())
                .unwrap();
            assert!(r.history.windows(2).all(|w| w[1] < w[0]), "{:?}", r.history);
            assert!(r.error < 1e-9, "{r:?}");
        }
    }

    /// Gradient descent with a step size 1000 times the default: its first step from the
    /// exercise's start raises ε (checked with the same forward differences), so it is halved
    /// until ε falls; ε falls at every iteration and the fit is reached.
    #[test]
    fn gradient_descent_halves_a_step_that_overshoots() {
        let Exercise {
            k,
            corners,
            observed,
            start,
        } = exercise();
        let params = Tracking2dParams {
            step_size: 1e-2,
            ..Default::default()
        };
        let eps = |p: [f64; 3]| {
            MarkerCamera2d::from_parameters(p)
                .and_then(|c| c.reprojection_error(&k, &corners, &observed))
        };
        let p = start.parameters();
        let e0 = eps(p).unwrap();
        let g: [f64; 3] = core::array::from_fn(|i| {
            let mut q = p;
            q[i] += params.h;
            (eps(q).unwrap() - e0) / params.h
        });
        let first = eps(core::array::from_fn(|i| p[i] - params.step_size * g[i]));
        assert!(
            first.as_ref().map_or(true, |e| *e > e0),
            "{first:?} from {e0}"
        );
        let r = start
            .track_gradient_descent(&k, &corners, &observed, &params)
            .unwrap();
        assert!(
            r.history.windows(2).all(|w| w[1] < w[0]),
            "{:?}",
            &r.history[..5]
        );
        assert!(r.error < 1e-6, "{}", r.error);
    }

    /// min_change stops both trackers after the first iteration whose fall is below it, found
    /// here from the history of a run without that rule, at two values each.
    #[test]
    fn min_change_stops_where_the_history_says() {
        let Exercise { k, start, .. } = exercise();
        // four corners seen 3–6 px off where the start sees them: three pose parameters cannot
        // fit them all (ε stays above 0), so the fall e − e' and e + e' differ even where
        // Gauss–Newton converges quadratically
        let corners = [
            DVec2::new(3.0, 1.0),
            DVec2::new(4.0, 2.0),
            DVec2::new(5.0, 1.5),
            DVec2::new(2.0, 0.0),
        ];
        let seen = start.project(&k, &corners).unwrap();
        let observed: Vec<f64> = seen
            .iter()
            .zip([5.0, -3.0, 4.0, -6.0])
            .map(|(u, d)| u + d)
            .collect();
        for (_, track) in TRACKERS {
            let run = |min_change: f64| {
                let p = Tracking2dParams {
                    min_change,
                    max_iterations: 5000,
                    tolerance: 0.0,
                    ..Default::default()
                };
                track(&start, &k, &corners, &observed, &p).unwrap()
            };
            let full = run(0.0);
            for m in [1e-2, 1e-6] {
                let want = (1..full.history.len())
                    .find(|&i| full.history[i - 1] - full.history[i] < m)
                    .unwrap();
                assert!(want >= 2, "{m}: the rule must not stop the first step");
                let got = run(m);
                assert_eq!(got.iterations, want, "min_change {m}");
                assert_eq!(got.history[..], full.history[..=want]);
            }
        }
    }
}
