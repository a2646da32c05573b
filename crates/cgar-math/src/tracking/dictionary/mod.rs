//! Square fiducial marker dictionaries: an id is an N×N grid of bits inside a one-cell black
//! border, printed on a white quiet zone.
//!
//! Five dictionaries, chosen by name ([`MarkerDictionary::by_name`]):
//!
//! | name | bits | ids | min. distance | corrects |
//! |---|---|---|---|---|
//! | `cgar` | 4×4 | 50 | 4 | 1 bit |
//! | `aruco-4x4-50` | 4×4 | 50 | 4 | 1 bit |
//! | `aruco-5x5-100` | 5×5 | 100 | 7 | 3 bits |
//! | `aruco-6x6-250` | 6×6 | 250 | 11 | 5 bits |
//! | `apriltag-36h11` | 6×6 | 587 | 11 | 5 bits |
//!
//! `cgar` is generated here (below); the others are OpenCV's predefined dictionaries,
//! `DICT_4X4_50`, `DICT_5X5_100`, `DICT_6X6_250` and `DICT_APRILTAG_36h11`, stored as data in
//! `opencv.rs` (its header names the source and licences). A marker printed by OpenCV's
//! `cv2.aruco.generateImageMarker` is found here with the same id and corner order.
//!
//! **Bits**: bit r·N + c of a code is the cell in row r, column c of the printed marker
//! (row 0 at the top), 1 = white. **Distance**: the minimum Hamming distance between two codes
//! under any of the four rotations, and between a code and its own rotations; a dictionary of
//! distance d corrects ⌊(d − 1)/2⌋ bit errors without ever confusing two ids or a rotation,
//! which is the detector's default ([`MarkerDictionary::correctable_bits`]).

// `!(x > 0.0)` is meant: NaN fails it.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod opencv;

use std::sync::OnceLock;

use super::gray::GrayImage;
use crate::error::{MathError, Result};

/// Rotates an N×N code by 90° clockwise (as the printed pattern turns on screen): the new
/// cell (r, c) is the old cell (N − 1 − c, r).
pub fn rotate_code(code: u64, n: u32) -> u64 {
    let mut out = 0u64;
    for r in 0..n {
        for c in 0..n {
            let (or, oc) = (n - 1 - c, r);
            if code >> (or * n + oc) & 1 == 1 {
                out |= 1 << (r * n + c);
            }
        }
    }
    out
}

/// A dictionary of square markers: its codes with their four rotations, and its distance.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct MarkerDictionary {
    name: &'static str,
    bits: u32,
    /// Per id the code turned 0, 1, 2 and 3 times clockwise.
    rotations: Vec<[u64; 4]>,
    min_distance: u32,
}

impl MarkerDictionary {
    /// The names [`Self::by_name`] knows, cgar's own first.
    pub const NAMES: [&'static str; 5] = [
        "cgar",
        "aruco-4x4-50",
        "aruco-5x5-100",
        "aruco-6x6-250",
        "apriltag-36h11",
    ];

    /// A dictionary from its codes (bit r·N + c = cell (r, c), 1 = white): every code must fit
    /// in N² bits (N in 3..=8) and the codes must be distinct under rotation.
    pub fn new(name: &'static str, bits: u32, codes: &[u64]) -> Result<Self> {
        if !(3..=8).contains(&bits) {
            return Err(MathError::InvalidParameter {
                name: "marker bits per side",
                value: bits as f64,
                reason: "must be in 3..=8 (a code is at most 64 bits)",
            });
        }
        if codes.is_empty() {
            return Err(MathError::TooFewPoints {
                method: "MarkerDictionary::new (codes)",
                needed: 1,
                found: 0,
            });
        }
        let mask = if bits == 8 {
            u64::MAX
        } else {
            (1u64 << (bits * bits)) - 1
        };
        if let Some(bad) = codes.iter().position(|c| c & !mask != 0) {
            return Err(MathError::InvalidParameter {
                name: "marker code index",
                value: bad as f64,
                reason: "has bits set beyond N×N",
            });
        }
        let rotations: Vec<[u64; 4]> = codes
            .iter()
            .map(|&c| {
                let r1 = rotate_code(c, bits);
                let r2 = rotate_code(r1, bits);
                [c, r1, r2, rotate_code(r2, bits)]
            })
            .collect();
        let mut min_distance = bits * bits;
        for (i, rot) in rotations.iter().enumerate() {
            for turned in &rot[1..] {
                min_distance = min_distance.min((turned ^ rot[0]).count_ones());
            }
            for other in &rotations[i + 1..] {
                for turned in rot {
                    min_distance = min_distance.min((turned ^ other[0]).count_ones());
                }
            }
        }
        if min_distance == 0 {
            return Err(MathError::Degenerate(
                "two marker codes (or a code and its rotation) are equal: ids would be ambiguous",
            ));
        }
        Ok(Self {
            name,
            bits,
            rotations,
            min_distance,
        })
    }

    /// A dictionary by name (one of [`Self::NAMES`]), built once.
    ///
    /// ```
    /// use cgar_math::tracking::MarkerDictionary;
    /// let d = MarkerDictionary::by_name("aruco-6x6-250")?;
    /// assert_eq!((d.bits(), d.len(), d.correctable_bits()), (6, 250, 5));
    /// assert!(MarkerDictionary::by_name("aruco-7x7").is_err());
    /// # Ok::<(), cgar_math::MathError>(())
    /// ```
    pub fn by_name(name: &str) -> Result<&'static MarkerDictionary> {
        static ARUCO4: OnceLock<MarkerDictionary> = OnceLock::new();
        static ARUCO5: OnceLock<MarkerDictionary> = OnceLock::new();
        static ARUCO6: OnceLock<MarkerDictionary> = OnceLock::new();
        static APRIL: OnceLock<MarkerDictionary> = OnceLock::new();
        type Cell = OnceLock<MarkerDictionary>;
        let (cell, canonical, bits, codes): (&'static Cell, &'static str, u32, &'static [u64]) =
            match name {
                "cgar" => return Ok(Self::standard()),
                "aruco-4x4-50" => (&ARUCO4, "aruco-4x4-50", 4, &opencv::ARUCO_4X4_50),
                "aruco-5x5-100" => (&ARUCO5, "aruco-5x5-100", 5, &opencv::ARUCO_5X5_100),
                "aruco-6x6-250" => (&ARUCO6, "aruco-6x6-250", 6, &opencv::ARUCO_6X6_250),
                "apriltag-36h11" => (&APRIL, "apriltag-36h11", 6, &opencv::APRILTAG_36H11),
                _ => {
                    return Err(MathError::UnknownName {
                        what: "marker dictionary",
                        name: name.to_owned(),
                        known: "cgar, aruco-4x4-50, aruco-5x5-100, aruco-6x6-250, apriltag-36h11",
                    });
                }
            };
        if let Some(d) = cell.get() {
            return Ok(d);
        }
        let built = Self::new(canonical, bits, codes)?;
        Ok(cell.get_or_init(|| built))
    }

    /// cgar's own dictionary: 50 codes of 4×4 bits, generated deterministically (codes taken
    /// in a fixed pseudo-random order, kept when they have 5 to 11 white cells and differ in at
    /// least 4 bits from their own rotations and from every rotation of the codes kept before).
    pub fn standard() -> &'static MarkerDictionary {
        static DICT: OnceLock<MarkerDictionary> = OnceLock::new();
        DICT.get_or_init(|| {
            const SIZE: usize = 50;
            const MIN_DISTANCE: u32 = 4;
            let mut codes: Vec<u64> = Vec::with_capacity(SIZE);
            for i in 0u64..65_536 {
                if codes.len() == SIZE {
                    break;
                }
                // an odd multiplier permutes 0..65536: a fixed, well-mixed candidate order
                let c = i.wrapping_mul(40_503) & 0xffff;
                if !(5..=11).contains(&c.count_ones()) {
                    continue;
                }
                let mut r = c;
                let mut ok = true;
                for _ in 0..3 {
                    r = rotate_code(r, 4);
                    ok &= (r ^ c).count_ones() >= MIN_DISTANCE;
                }
                ok &= codes.iter().all(|&k| {
                    let mut r = c;
                    (0..4).all(|_| {
                        let d = (r ^ k).count_ones();
                        r = rotate_code(r, 4);
                        d >= MIN_DISTANCE
                    })
                });
                if ok {
                    codes.push(c);
                }
            }
            let rotations = codes
                .iter()
                .map(|&c| {
                    let r1 = rotate_code(c, 4);
                    let r2 = rotate_code(r1, 4);
                    [c, r1, r2, rotate_code(r2, 4)]
                })
                .collect();
            MarkerDictionary {
                name: "cgar",
                bits: 4,
                rotations,
                min_distance: MIN_DISTANCE,
            }
        })
    }

    /// Its name (one of [`Self::NAMES`] for the built-in ones).
    pub fn name(&self) -> &'static str {
        self.name
    }

    /// N: the code is an N×N grid of cells inside the black border.
    pub fn bits(&self) -> u32 {
        self.bits
    }

    /// The number of ids.
    pub fn len(&self) -> usize {
        self.rotations.len()
    }

    /// Whether the dictionary has no ids (never: [`Self::new`] refuses that).
    pub fn is_empty(&self) -> bool {
        self.rotations.is_empty()
    }

    /// The minimum Hamming distance between two codes under any rotation (and between a code
    /// and its own rotations).
    pub fn min_distance(&self) -> u32 {
        self.min_distance
    }

    /// ⌊(d − 1)/2⌋ for the distance d: the bit errors that can be corrected without two ids
    /// (or two rotations) ever claiming the same observation.
    pub fn correctable_bits(&self) -> u32 {
        (self.min_distance - 1) / 2
    }

    /// The code of `id` as printed (not rotated).
    pub fn code(&self, id: usize) -> Result<u64> {
        self.rotations
            .get(id)
            .map(|r| r[0])
            .ok_or(MathError::InvalidParameter {
                name: "marker id",
                value: id as f64,
                reason: "not in the dictionary",
            })
    }

    /// The best match of an observed code: (id, clockwise quarter turns of the observation
    /// relative to the printed marker, bit errors), when within `max_errors`.
    pub fn identify(&self, observed: u64, max_errors: u32) -> Option<(usize, usize, u32)> {
        let mut best: Option<(usize, usize, u32)> = None;
        for (id, rot) in self.rotations.iter().enumerate() {
            for (turns, &r) in rot.iter().enumerate() {
                let d = (r ^ observed).count_ones();
                if d <= max_errors && best.is_none_or(|b| d < b.2) {
                    best = Some((id, turns, d));
                    if d == 0 {
                        return best;
                    }
                }
            }
        }
        best
    }

    /// The marker image of `id`: (N + 4) × (N + 4) cells of `cell_pixels` each (quiet zone,
    /// black border, N × N bits, border, quiet zone). The marker's side s is the black square,
    /// N + 2 cells.
    pub fn render(&self, id: usize, cell_pixels: u32) -> Result<GrayImage> {
        let code = self.code(id)?;
        if cell_pixels == 0 || cell_pixels > 512 {
            return Err(MathError::InvalidParameter {
                name: "cell_pixels",
                value: cell_pixels as f64,
                reason: "must be in 1..=512",
            });
        }
        let cells = self.bits + 4;
        let side = cells * cell_pixels;
        let mut data = vec![255u8; (side * side) as usize];
        for y in 0..side {
            for x in 0..side {
                let (cx, cy) = (x / cell_pixels, y / cell_pixels);
                let value = if cx == 0 || cy == 0 || cx == cells - 1 || cy == cells - 1 {
                    255
                } else if cx == 1 || cy == 1 || cx == cells - 2 || cy == cells - 2 {
                    0
                } else {
                    let (r, c) = (cy - 2, cx - 2);
                    if code >> (r * self.bits + c) & 1 == 1 {
                        255
                    } else {
                        0
                    }
                };
                data[(y * side + x) as usize] = value;
            }
        }
        GrayImage::new(side, side, data)
    }
}

#[cfg(test)]
mod tests;
