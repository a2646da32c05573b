//! 8-bit grey images, the detector's input, with OpenCV's pixel convention.

use crate::error::{MathError, Result};

/// ⌊v⌋ as an integer (saturating; NaN gives 0), by hand: without SSE4.1 (x86-64's baseline)
/// `f64::floor` is a call into libm, and the detector needs it per sample.
#[inline]
pub(crate) fn floor_i64(v: f64) -> i64 {
    let t = v as i64;
    if (t as f64) > v {
        t.saturating_sub(1)
    } else {
        t
    }
}

/// An 8-bit grey image, row-major, `data[y * width + x]`; pixel (x, y) has its centre at the
/// continuous coordinate (x, y) (OpenCV's convention).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct GrayImage {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width * height` intensities.
    pub data: Vec<u8>,
}

impl GrayImage {
    /// Checks that `data` holds `width * height` bytes.
    pub fn new(width: u32, height: u32, data: Vec<u8>) -> Result<Self> {
        let n = width as usize * height as usize;
        if data.len() != n || n == 0 {
            return Err(MathError::DimensionMismatch {
                operation: "GrayImage::new",
                expected: format!("{width}×{height} = {n} > 0 bytes"),
                found: format!("{}", data.len()),
            });
        }
        Ok(Self {
            width,
            height,
            data,
        })
    }

    /// Luma (Rec. 601 weights) of tightly packed RGBA8 pixels.
    pub fn from_rgba(width: u32, height: u32, rgba: &[u8]) -> Result<Self> {
        let n = width as usize * height as usize;
        if rgba.len() != 4 * n || n == 0 {
            return Err(MathError::DimensionMismatch {
                operation: "GrayImage::from_rgba",
                expected: format!("{width}×{height}×4 = {} > 0 bytes", 4 * n),
                found: format!("{}", rgba.len()),
            });
        }
        let data = rgba
            .chunks_exact(4)
            .map(|p| {
                ((299 * p[0] as u32 + 587 * p[1] as u32 + 114 * p[2] as u32 + 500) / 1000) as u8
            })
            .collect();
        Ok(Self {
            width,
            height,
            data,
        })
    }

    /// The intensity at integer (x, y), clamped to the image.
    pub fn at(&self, x: i64, y: i64) -> f64 {
        let x = x.clamp(0, self.width as i64 - 1) as usize;
        let y = y.clamp(0, self.height as i64 - 1) as usize;
        self.data[y * self.width as usize + x] as f64
    }

    /// Bilinear intensity at the continuous (x, y) (pixel centres at integers).
    pub fn bilinear(&self, x: f64, y: f64) -> f64 {
        self.bilinear_map(x, y, |v| v as f64)
    }

    /// Bilinear interpolation of `map(intensity)` at (x, y), the image clamped at its border.
    #[inline]
    pub(crate) fn bilinear_map(&self, x: f64, y: f64, map: impl Fn(u8) -> f64) -> f64 {
        // clamping the point to the pixel centres gives what clamping each tap gives (the
        // border extends as a constant), and keeps a far-off point (1e30) from overflowing
        // the tap indices; NaN stays NaN
        let x = x.clamp(0.0, (self.width.max(1) - 1) as f64);
        let y = y.clamp(0.0, (self.height.max(1) - 1) as f64);
        let (xi, yi) = (floor_i64(x), floor_i64(y));
        let (fx, fy) = (x - xi as f64, y - yi as f64);
        // on the last column or row the far tap is the same pixel (its weight is 0 there)
        let (w, h) = (self.width as usize, self.height as usize);
        let (x0, y0) = (xi as usize, yi as usize);
        let (x1, y1) = ((x0 + 1).min(w - 1), (y0 + 1).min(h - 1));
        let (r0, r1) = (y0 * w, y1 * w);
        let (p00, p10, p01, p11) = (
            self.data[r0 + x0],
            self.data[r0 + x1],
            self.data[r1 + x0],
            self.data[r1 + x1],
        );
        let a = map(p00) * (1.0 - fx) + map(p10) * fx;
        let b = map(p01) * (1.0 - fx) + map(p11) * fx;
        a * (1.0 - fy) + b * fy
    }
}

#[cfg(test)]
mod gray_tests {
    use super::*;

    /// ⌊v⌋ by hand on both sides of zero, at integers and halves, and saturating.
    #[test]
    fn floor_by_hand() {
        for (v, want) in [
            (2.0, 2),
            (2.5, 2),
            (0.0, 0),
            (-0.0, 0),
            (0.999, 0),
            (-0.5, -1),
            (-2.0, -2),
            (-2.5, -3),
            (-1e-300, -1),
            (f64::NAN, 0),
            (1e30, i64::MAX),
            (-1e30, i64::MIN),
        ] {
            assert_eq!(floor_i64(v), want, "{v}");
        }
    }

    /// Bilinear samples of the 3×2 image (10 20 40 / 80 160 250) by hand, inside, on the last
    /// row and column and beyond the border (clamped): at (0.25, 0.5) the rows give 12.5 and 100,
    /// mixed 56.25; at (1.25, 0.75) 25 and 182.5 → 143.125; at (1.5, 0) 30; left of the image
    /// at (−0.5, 0.5) the clamped columns give (10 + 80)/2 = 45; beyond the corner 250; a map
    /// is applied before mixing: squares at (0.5, 0) give (100 + 400)/2 = 250.
    #[test]
    fn bilinear_by_hand() {
        let g = GrayImage::new(3, 2, vec![10, 20, 40, 80, 160, 250]).unwrap();
        for (x, y, want) in [
            (0.25, 0.5, 56.25),
            (1.25, 0.75, 143.125),
            (1.5, 0.0, 30.0),
            (0.0, 0.0, 10.0),
            (2.0, 1.0, 250.0),
            (1.0, 1.0, 160.0),
            (-0.5, 0.5, 45.0),
            (2.5, 1.5, 250.0),
            (1.5, -3.0, 30.0),
            (0.5, 1.25, 120.0),
        ] {
            assert_eq!(g.bilinear(x, y), want, "({x}, {y})");
        }
        assert_eq!(g.bilinear_map(0.5, 0.0, |v| (v as f64).powi(2)), 250.0);
        assert_eq!(g.bilinear(1e30, -1e30), 40.0);
        assert_eq!(g.bilinear(-1e30, 1e30), 80.0);
        assert!(g.bilinear(f64::NAN, 0.5).is_nan());
    }

    /// Rec. 601 luma by hand, rounded: white 255, black 0, pure red 0.299·255 = 76.2 → 76,
    /// green 149.7 → 150, blue 29.1 → 29, (10, 20, 30) → 18.1 → 18; alpha is ignored; the
    /// sizes must agree; `at` clamps to the border.
    #[test]
    fn luma_of_rgba_by_hand() {
        let px: [[u8; 4]; 6] = [
            [255, 255, 255, 255],
            [0, 0, 0, 0],
            [255, 0, 0, 255],
            [0, 255, 0, 7],
            [0, 0, 255, 255],
            [10, 20, 30, 255],
        ];
        let rgba: Vec<u8> = px.iter().flatten().copied().collect();
        let g = GrayImage::from_rgba(3, 2, &rgba).unwrap();
        assert_eq!(g.data, vec![255, 0, 76, 150, 29, 18]);
        assert_eq!(g.at(-5, 0), 255.0);
        assert_eq!(g.at(9, 9), 18.0);
        assert!(GrayImage::from_rgba(3, 2, &rgba[..20]).is_err());
        assert!(GrayImage::from_rgba(0, 0, &[]).is_err());
        assert!(GrayImage::new(2, 2, vec![0; 3]).is_err());
    }
}
