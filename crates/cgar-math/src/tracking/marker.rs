//! Square fiducial markers like ArUco's: a 6×6-cell black square whose inner 4×4 cells carry
//! a 16-bit code, surrounded by a one-cell white quiet zone.
//!
//! The dictionary is generated deterministically: codes are taken in a fixed pseudo-random
//! order and kept when they differ in at least [`MarkerDictionary::MIN_DISTANCE`] bits from
//! their own rotations and from every rotation of the codes kept before, so one flipped bit is
//! corrected and the rotation is never ambiguous. Detection lives in [`detect`](super::detect_markers).

// Index loops mirror the matrix formulas they implement; `!(x > 0.0)` is meant: NaN fails it.
#![allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]

use std::sync::OnceLock;

use crate::error::{MathError, Result};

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
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let (xi, yi) = (x0 as i64, y0 as i64);
        let a = self.at(xi, yi) * (1.0 - fx) + self.at(xi + 1, yi) * fx;
        let b = self.at(xi, yi + 1) * (1.0 - fx) + self.at(xi + 1, yi + 1) * fx;
        a * (1.0 - fy) + b * fy
    }
}

/// Rotates a 4×4 code by 90° clockwise (as the printed pattern turns on screen): the new cell
/// (r, c) is the old cell (3 − c, r). Bit r·4 + c is cell (row r, column c); 1 = white.
pub fn rotate_code(code: u16) -> u16 {
    let mut out = 0u16;
    for r in 0..4 {
        for c in 0..4 {
            let (or, oc) = (3 - c, r);
            if code >> (or * 4 + oc) & 1 == 1 {
                out |= 1 << (r * 4 + c);
            }
        }
    }
    out
}

/// The generated marker dictionary.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MarkerDictionary {
    codes: Vec<u16>,
}

impl MarkerDictionary {
    /// Minimum Hamming distance between any two codes under any rotation.
    pub const MIN_DISTANCE: u32 = 4;
    /// Number of markers in the dictionary.
    pub const SIZE: usize = 50;

    /// The shared dictionary of [`Self::SIZE`] markers (generated once).
    pub fn standard() -> &'static MarkerDictionary {
        static DICT: OnceLock<MarkerDictionary> = OnceLock::new();
        DICT.get_or_init(|| {
            let mut codes: Vec<u16> = Vec::with_capacity(Self::SIZE);
            for i in 0u32..65_536 {
                if codes.len() == Self::SIZE {
                    break;
                }
                // an odd multiplier permutes 0..65536: a fixed, well-mixed candidate order
                let c = (i.wrapping_mul(40_503) & 0xffff) as u16;
                let ones = c.count_ones();
                if !(5..=11).contains(&ones) {
                    continue;
                }
                let mut r = c;
                let mut ok = true;
                for _ in 0..3 {
                    r = rotate_code(r);
                    if (r ^ c).count_ones() < Self::MIN_DISTANCE {
                        ok = false;
                    }
                }
                ok &= codes.iter().all(|&k| {
                    let mut r = c;
                    (0..4).all(|_| {
                        let d = (r ^ k).count_ones();
                        r = rotate_code(r);
                        d >= Self::MIN_DISTANCE
                    })
                });
                if ok {
                    codes.push(c);
                }
            }
            MarkerDictionary { codes }
        })
    }

    /// The number of ids.
    pub fn len(&self) -> usize {
        self.codes.len()
    }

    /// Whether the dictionary is empty (never, for [`Self::standard`]).
    pub fn is_empty(&self) -> bool {
        self.codes.is_empty()
    }

    /// The 16-bit code of `id`.
    pub fn code(&self, id: usize) -> Result<u16> {
        self.codes
            .get(id)
            .copied()
            .ok_or(MathError::InvalidParameter {
                name: "marker id",
                value: id as f64,
                reason: "not in the dictionary",
            })
    }

    /// The best match of an observed code: (id, clockwise quarter turns of the observation
    /// relative to the printed marker, bit errors), when within `max_errors`.
    pub fn identify(&self, observed: u16, max_errors: u32) -> Option<(usize, usize, u32)> {
        let mut best: Option<(usize, usize, u32)> = None;
        for (id, &code) in self.codes.iter().enumerate() {
            let mut r = code;
            for turns in 0..4 {
                let d = (r ^ observed).count_ones();
                if d <= max_errors && best.is_none_or(|b| d < b.2) {
                    best = Some((id, turns, d));
                }
                r = rotate_code(r);
            }
        }
        best
    }

    /// The marker image of `id`: 8 × 8 cells of `cell_pixels` each (quiet zone, black border,
    /// 4 × 4 bits, border, quiet zone). The marker's side s is the black square, 6 cells.
    pub fn render(&self, id: usize, cell_pixels: u32) -> Result<GrayImage> {
        let code = self.code(id)?;
        if cell_pixels == 0 || cell_pixels > 512 {
            return Err(MathError::InvalidParameter {
                name: "cell_pixels",
                value: cell_pixels as f64,
                reason: "must be in 1..=512",
            });
        }
        let side = 8 * cell_pixels;
        let mut data = vec![255u8; (side * side) as usize];
        for y in 0..side {
            for x in 0..side {
                let (cx, cy) = (x / cell_pixels, y / cell_pixels);
                let value = if cx == 0 || cy == 0 || cx == 7 || cy == 7 {
                    255
                } else if cx == 1 || cy == 1 || cx == 6 || cy == 6 {
                    0
                } else {
                    let (r, c) = (cy - 2, cx - 2);
                    if code >> (r * 4 + c) & 1 == 1 { 255 } else { 0 }
                };
                data[(y * side + x) as usize] = value;
            }
        }
        GrayImage::new(side, side, data)
    }
}

#[cfg(test)]
mod gray_tests {
    use super::*;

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
