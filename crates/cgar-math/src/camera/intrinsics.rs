//! Intrinsics (Skript 3.2.4): resolution, focal length in pixels and the matrix K.

use crate::error::{MathError, Result};

/// Image resolution and focal length in pixels.
///
/// K = ((f, 0, 0, w/2), (0, f, 0, h/2)) maps an image-plane point (x', y', z₀ = 1, 1) to
/// pixels with the origin at the lower left (Skript 3.2.4). Square pixels: f = f_x = f_y.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct Intrinsics {
    /// Width w in pixels.
    pub width: u32,
    /// Height h in pixels.
    pub height: u32,
    /// Focal length f in pixels.
    pub focal: f64,
}

fn check_resolution(width: u32, height: u32) -> Result<()> {
    if width == 0 || height == 0 {
        return Err(MathError::DegenerateCamera(
            "image resolution has a zero side",
        ));
    }
    Ok(())
}

fn check_fov(name: &'static str, fov: f64) -> Result<f64> {
    if !fov.is_finite() || fov <= 0.0 || fov >= core::f64::consts::PI {
        return Err(MathError::InvalidParameter {
            name,
            value: fov,
            reason: "field of view must lie strictly between 0 and π radians",
        });
    }
    Ok((fov * 0.5).tan())
}

impl Intrinsics {
    /// From the horizontal field of view: f_x = w / (2 tan(fovx / 2)) (radians).
    pub fn from_fovx(width: u32, height: u32, fovx: f64) -> Result<Self> {
        check_resolution(width, height)?;
        let t = check_fov("fovx", fovx)?;
        Ok(Self {
            width,
            height,
            focal: width as f64 / (2.0 * t),
        })
    }

    /// From the vertical field of view: f_y = h / (2 tan(fovy / 2)) (radians).
    pub fn from_fovy(width: u32, height: u32, fovy: f64) -> Result<Self> {
        check_resolution(width, height)?;
        let t = check_fov("fovy", fovy)?;
        Ok(Self {
            width,
            height,
            focal: height as f64 / (2.0 * t),
        })
    }

    /// From a focal length in pixels.
    pub fn from_focal(width: u32, height: u32, focal: f64) -> Result<Self> {
        check_resolution(width, height)?;
        if !focal.is_finite() || focal <= 0.0 {
            return Err(MathError::InvalidParameter {
                name: "focal",
                value: focal,
                reason: "focal length must be positive and finite",
            });
        }
        Ok(Self {
            width,
            height,
            focal,
        })
    }

    /// Aspect ratio w / h.
    pub fn aspect(&self) -> f64 {
        self.width as f64 / self.height as f64
    }

    /// The vertical field of view 2 atan(h / (2f)) in radians.
    pub fn fovy(&self) -> f64 {
        2.0 * (self.height as f64 / (2.0 * self.focal)).atan()
    }

    /// The horizontal field of view 2 atan(w / (2f)) in radians.
    pub fn fovx(&self) -> f64 {
        2.0 * (self.width as f64 / (2.0 * self.focal)).atan()
    }

    /// The lecture's 2×4 matrix K, as rows.
    pub fn k_matrix(&self) -> [[f64; 4]; 2] {
        let (w2, h2) = (self.width as f64 * 0.5, self.height as f64 * 0.5);
        [[self.focal, 0.0, 0.0, w2], [0.0, self.focal, 0.0, h2]]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn focal_from_fov() {
        let k = Intrinsics::from_fovx(1024, 768, 60f64.to_radians()).unwrap();
        assert!((k.focal - 512.0 / 30f64.to_radians().tan()).abs() < 1e-3);
        assert!((k.fovx() - 60f64.to_radians()).abs() < 1e-6);
        let k = Intrinsics::from_fovy(640, 480, 1.0).unwrap();
        assert!((k.fovy() - 1.0).abs() < 1e-6);
        assert!(Intrinsics::from_fovx(0, 10, 1.0).is_err());
        assert!(Intrinsics::from_fovx(10, 10, 0.0).is_err());
        assert!(Intrinsics::from_fovx(10, 10, f64::NAN).is_err());
        assert!(Intrinsics::from_fovy(10, 10, 4.0).is_err());
        assert!(Intrinsics::from_focal(10, 10, -1.0).is_err());
    }

    /// The derived quantities worked by hand, and each bound at its value.
    #[test]
    fn k_aspect_and_fields_of_view_by_hand() {
        use core::f64::consts::{FRAC_PI_2, PI};
        let k = Intrinsics::from_focal(640, 480, 240.0).unwrap();
        assert_eq!(k.aspect(), 640.0 / 480.0);
        // h / (2f) = 1: fovy = 2·atan 1 = π/2; w / (2f) = 4/3
        assert!((k.fovy() - FRAC_PI_2).abs() < 1e-12);
        assert!((k.fovx() - 2.0 * (4.0f64 / 3.0).atan()).abs() < 1e-12);
        assert_eq!(
            k.k_matrix(),
            [[240.0, 0.0, 0.0, 320.0], [0.0, 240.0, 0.0, 240.0]]
        );
        // tan(π/4) = 1, so a right angle gives f = h/2 (fovy) and f = w/2 (fovx)
        let k = Intrinsics::from_fovy(640, 480, FRAC_PI_2).unwrap();
        assert!((k.focal - 240.0).abs() < 1e-9);
        let k = Intrinsics::from_fovx(640, 480, FRAC_PI_2).unwrap();
        assert!((k.focal - 320.0).abs() < 1e-9);
        for (w, h) in [(0, 10), (10, 0)] {
            assert!(matches!(
                Intrinsics::from_focal(w, h, 1.0),
                Err(MathError::DegenerateCamera(_))
            ));
        }
        for fov in [PI, 0.0, -0.1, f64::INFINITY, f64::NAN] {
            assert!(matches!(
                Intrinsics::from_fovy(10, 10, fov),
                Err(MathError::InvalidParameter { name: "fovy", .. })
            ));
            assert!(matches!(
                Intrinsics::from_fovx(10, 10, fov),
                Err(MathError::InvalidParameter { name: "fovx", .. })
            ));
        }
        for f in [0.0, -1.0, f64::INFINITY, f64::NAN] {
            assert!(matches!(
                Intrinsics::from_focal(10, 10, f),
                Err(MathError::InvalidParameter { name: "focal", .. })
            ));
        }
    }
}
