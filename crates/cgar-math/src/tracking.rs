//! Tracking (Skript 3.3): the lecture's 2D marker model, in `f64`.
//!
//! A 2D camera at `eye` looks along the unit vector y_c; x_c = (y_c.y, −y_c.x) is y_c turned
//! clockwise (NOTES.md item 5). A world point p has camera coordinates
//! x = (p − eye)·x_c (sideways) and z = (p − eye)·y_c (depth). The 1D intrinsics
//! K = ((f, c), (0, 1)) map (x, z) homogeneously to the pixel u = (f x + c z) / z. The
//! reprojection error of the marker corners cᵢ observed at pixels xᵢ is ε = Σ (u(cᵢ) − xᵢ)²,
//! the quantity the tracker minimises.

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

#[cfg(test)]
mod tests {
    use super::*;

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
}
