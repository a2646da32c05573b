//! A calibration board: a grid of square markers printed on one sheet (an ArUco "grid
//! board"). Every marker found in a view gives four known points of the board's plane, so a
//! view with a few markers feeds [`calibrate`](super::calibrate()) with many correspondences,
//! and markers hidden at the image border do not spoil the view.
//!
//! The board's frame is a marker's, enlarged: origin at the centre of the grid, x to the
//! printed right, y to the printed top, z out of the paper. Ids run row by row from the
//! printed top-left, starting at [`MarkerBoardParams::first_id`].

use glam::DVec2;

use super::calibrate::CalibrationView;
use super::detect::Detection;
use super::dictionary::MarkerDictionary;
use super::gray::GrayImage;
use crate::error::{MathError, Result};

/// The layout of a [`MarkerBoard`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct MarkerBoardParams {
    /// The markers' dictionary (one of [`MarkerDictionary::NAMES`]). Default `aruco-4x4-50`.
    #[cfg_attr(feature = "serde", serde(deserialize_with = "dictionary_name"))]
    pub dictionary: DictionaryName,
    /// Markers per row. Default 5.
    pub columns: u32,
    /// Rows of markers. Default 4.
    pub rows: u32,
    /// Side of each marker's black square, metres. Default 0.03.
    pub marker_side: f64,
    /// White space between neighbouring markers, in the markers' cells (a cell is
    /// side / (bits + 2)). Default 2.
    pub gap_cells: u32,
    /// The id of the top-left marker. Default 0.
    pub first_id: usize,
}

impl Default for MarkerBoardParams {
    fn default() -> Self {
        Self {
            dictionary: "aruco-4x4-50",
            columns: 5,
            rows: 4,
            marker_side: 0.03,
            gap_cells: 2,
            first_id: 0,
        }
    }
}

/// A grid of markers with known positions on one plane.
#[derive(Debug, Clone, Copy)]
pub struct MarkerBoard {
    params: MarkerBoardParams,
    dict: &'static MarkerDictionary,
}

impl MarkerBoard {
    /// The board these parameters describe; an unknown dictionary, an empty grid, more ids
    /// than the dictionary has, a side that is not a positive finite length or a gap of no
    /// cells is an error.
    ///
    /// ```
    /// use cgar_math::tracking::{MarkerBoard, MarkerBoardParams};
    ///
    /// let board = MarkerBoard::new(MarkerBoardParams::default())?;
    /// // 5 × 4 markers of 3 cm, 2 cells (1 cm) apart: 19 cm × 15 cm, centred on the origin
    /// let size = board.size();
    /// assert!((size.x - 0.19).abs() < 1e-12 && (size.y - 0.15).abs() < 1e-12);
    /// let tl = board.marker_corners(0).unwrap()[0];
    /// assert!((tl.x + 0.095).abs() < 1e-12 && (tl.y - 0.075).abs() < 1e-12);
    /// # Ok::<(), cgar_math::MathError>(())
    /// ```
    pub fn new(params: MarkerBoardParams) -> Result<Self> {
        let dict = MarkerDictionary::by_name(params.dictionary)?;
        let invalid = |name, value: f64, reason| MathError::InvalidParameter {
            name,
            value,
            reason,
        };
        if !(1..=32).contains(&params.columns) {
            return Err(invalid(
                "columns",
                params.columns as f64,
                "must be in 1..=32",
            ));
        }
        if !(1..=32).contains(&params.rows) {
            return Err(invalid("rows", params.rows as f64, "must be in 1..=32"));
        }
        if !(params.marker_side.is_finite() && params.marker_side > 0.0) {
            return Err(invalid(
                "marker_side",
                params.marker_side,
                "must be a positive length",
            ));
        }
        if !(1..=64).contains(&params.gap_cells) {
            return Err(invalid(
                "gap_cells",
                params.gap_cells as f64,
                "must be in 1..=64",
            ));
        }
        let last = params.first_id + (params.columns * params.rows) as usize - 1;
        if last >= dict.len() {
            return Err(invalid(
                "first_id",
                params.first_id as f64,
                "the board needs more ids than its dictionary has",
            ));
        }
        Ok(Self { params, dict })
    }

    /// The layout.
    pub fn params(&self) -> &MarkerBoardParams {
        &self.params
    }

    /// The dictionary.
    pub fn dictionary(&self) -> &'static MarkerDictionary {
        self.dict
    }

    /// Side of one cell of a marker, metres.
    pub fn cell(&self) -> f64 {
        self.params.marker_side / (self.dict.bits() + 2) as f64
    }

    /// Width and height of the grid, outer black edge to outer black edge, metres.
    pub fn size(&self) -> DVec2 {
        let p = &self.params;
        let gap = p.gap_cells as f64 * self.cell();
        DVec2::new(
            p.columns as f64 * p.marker_side + (p.columns - 1) as f64 * gap,
            p.rows as f64 * p.marker_side + (p.rows - 1) as f64 * gap,
        )
    }

    /// The ids on the board.
    pub fn ids(&self) -> std::ops::Range<usize> {
        let p = &self.params;
        p.first_id..p.first_id + (p.columns * p.rows) as usize
    }

    /// Marker `id`'s corners on the board plane (top-left, top-right, bottom-right,
    /// bottom-left, as detections give them); `None` when the id is not on the board.
    pub fn marker_corners(&self, id: usize) -> Option<[DVec2; 4]> {
        if !self.ids().contains(&id) {
            return None;
        }
        let p = &self.params;
        let k = (id - p.first_id) as u32;
        let (row, col) = (k / p.columns, k % p.columns);
        let pitch = p.marker_side + p.gap_cells as f64 * self.cell();
        let half = 0.5 * self.size();
        let tl = DVec2::new(-half.x + col as f64 * pitch, half.y - row as f64 * pitch);
        let s = p.marker_side;
        Some([
            tl,
            tl + DVec2::new(s, 0.0),
            tl + DVec2::new(s, -s),
            tl + DVec2::new(0.0, -s),
        ])
    }

    /// The correspondences of one view: the four corners of every detected board marker (each
    /// id once; detections of other ids are ignored) with their board points.
    pub fn view(&self, detections: &[Detection]) -> CalibrationView {
        let mut seen = Vec::new();
        let mut view = CalibrationView {
            object: Vec::new(),
            image: Vec::new(),
        };
        for d in detections {
            if seen.contains(&d.id) {
                continue;
            }
            if let Some(corners) = self.marker_corners(d.id) {
                seen.push(d.id);
                view.object.extend_from_slice(&corners);
                view.image.extend_from_slice(&d.corners);
            }
        }
        view
    }

    /// How many board markers `detections` hold (each id once).
    pub fn markers_in(&self, detections: &[Detection]) -> usize {
        self.view(detections).object.len() / 4
    }

    /// The board as printed, `cell_pixels` pixels per cell, with a white margin of the gap
    /// (at least one cell) around the grid: pixel column `m + c` of the margin `m` (in pixels)
    /// starts at board x = −width/2 + c / cell_pixels · cell.
    pub fn render(&self, cell_pixels: u32) -> Result<GrayImage> {
        let p = &self.params;
        let bits = self.dict.bits();
        let per_marker = bits + 2;
        let margin = p.gap_cells.max(1);
        let cells_w = p.columns * per_marker + (p.columns - 1) * p.gap_cells + 2 * margin;
        let cells_h = p.rows * per_marker + (p.rows - 1) * p.gap_cells + 2 * margin;
        let (w, h) = (cells_w * cell_pixels, cells_h * cell_pixels);
        if cell_pixels == 0 || w > 16384 || h > 16384 {
            return Err(MathError::InvalidParameter {
                name: "cell_pixels",
                value: cell_pixels as f64,
                reason: "the board must be 1..=16384 pixels on each side",
            });
        }
        let mut data = vec![255u8; w as usize * h as usize];
        for id in self.ids() {
            // the dictionary's own picture, less its one-cell quiet zone
            let marker = self.dict.render(id, cell_pixels)?;
            let k = (id - p.first_id) as u32;
            let (row, col) = (k / p.columns, k % p.columns);
            let x0 = (margin + col * (per_marker + p.gap_cells)) * cell_pixels;
            let y0 = (margin + row * (per_marker + p.gap_cells)) * cell_pixels;
            let side = per_marker * cell_pixels;
            for y in 0..side {
                let src = ((y + cell_pixels) * marker.width + cell_pixels) as usize;
                let dst = ((y0 + y) * w + x0) as usize;
                data[dst..dst + side as usize]
                    .copy_from_slice(&marker.data[src..src + side as usize]);
            }
        }
        GrayImage::new(w, h, data)
    }
}

/// A dictionary's name. (An alias: serde's derive would borrow a field written `&str` from
/// the input, which a name read from a file cannot be.)
pub type DictionaryName = &'static str;

/// A dictionary's name read from a file, as the `&'static str` of the dictionary it names
/// ([`MarkerDictionary::NAMES`]); another name is an error that lists them.
#[cfg(feature = "serde")]
pub fn dictionary_name<'de, D: serde::Deserializer<'de>>(d: D) -> Result<&'static str, D::Error> {
    use serde::Deserialize;
    let name = String::deserialize(d)?;
    MarkerDictionary::NAMES
        .iter()
        .copied()
        .find(|n| *n == name)
        .ok_or_else(|| {
            serde::de::Error::custom(format!(
                "unknown dictionary {name:?}; the dictionaries are {}",
                MarkerDictionary::NAMES.join(", ")
            ))
        })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tracking::{DetectorParams, detect_markers};

    /// The printed board, detected straight on: every id once, and each marker's pixel corners
    /// are its board corners under one scale and offset (the print's), to a tenth of a pixel.
    #[test]
    fn the_rendered_board_detects_to_its_own_layout() {
        let board = MarkerBoard::new(MarkerBoardParams::default()).unwrap();
        let cell_px = 8u32;
        let img = board.render(cell_px).unwrap();
        let found = detect_markers(&img, board.dictionary(), &DetectorParams::default()).unwrap();
        let mut ids: Vec<usize> = found.iter().map(|d| d.id).collect();
        ids.sort_unstable();
        assert_eq!(ids, board.ids().collect::<Vec<_>>());
        // pixel edge u ↔ board x: x = −W/2 + (u − margin) · cell / cell_px; pixel centres at
        // integers put the edge at u − ½
        let px_per_m = cell_px as f64 / board.cell();
        let margin = (board.params().gap_cells * cell_px) as f64;
        let half = 0.5 * board.size();
        for d in &found {
            let want = board.marker_corners(d.id).unwrap();
            for (c, w) in d.corners.iter().zip(want) {
                let expect = DVec2::new(
                    margin + (w.x + half.x) * px_per_m - 0.5,
                    margin + (half.y - w.y) * px_per_m - 0.5,
                );
                assert!((*c - expect).length() < 0.1, "id {}: {c} vs {expect}", d.id);
            }
        }
        // a view of it: four points per marker, each with its board point
        let view = board.view(&found);
        assert_eq!(view.object.len(), 4 * 20);
        assert_eq!(board.markers_in(&found), 20);
    }

    /// A 3 × 2 board of 4 cm markers (4×4 bits: a cell is 4 cm / 6), one cell apart, ids
    /// from 10, by hand: 12 cm + 2 cells wide and 8 cm + 1 cell high; id 14 is the middle
    /// marker of the lower row, its top-left corner one pitch (4 cm + 1 cell) right of the left
    /// edge, −W/2 + pitch = −2 cm, and one pitch below the top, H/2 − pitch = −cell/2.
    #[test]
    fn a_small_board_by_hand() {
        let params = MarkerBoardParams {
            dictionary: "aruco-4x4-50",
            columns: 3,
            rows: 2,
            marker_side: 0.04,
            gap_cells: 1,
            first_id: 10,
        };
        let board = MarkerBoard::new(params).unwrap();
        assert_eq!(*board.params(), params);
        let cell = 0.04 / 6.0;
        assert!((board.cell() - cell).abs() < 1e-15);
        let size = board.size();
        assert!((size.x - (0.12 + 2.0 * cell)).abs() < 1e-15, "{size}");
        assert!((size.y - (0.08 + cell)).abs() < 1e-15, "{size}");
        assert_eq!(board.ids(), 10..16);
        let tl = DVec2::new(-0.02, -cell / 2.0);
        let want = [
            tl,
            tl + DVec2::new(0.04, 0.0),
            tl + DVec2::new(0.04, -0.04),
            tl + DVec2::new(0.0, -0.04),
        ];
        let got = board.marker_corners(14).unwrap();
        for (g, w) in got.iter().zip(want) {
            assert!((*g - w).length() < 1e-15, "{g} vs {w}");
        }
        // the first id is the top-left marker, the last the bottom-right one
        assert!(
            (board.marker_corners(10).unwrap()[0] - DVec2::new(-size.x, size.y) / 2.0).length()
                < 1e-15
        );
        assert!(
            (board.marker_corners(15).unwrap()[2] - DVec2::new(size.x, -size.y) / 2.0).length()
                < 1e-15
        );
        assert!(board.marker_corners(9).is_none() && board.marker_corners(16).is_none());
        // printed at 4 px per cell with a one-cell margin: (3·6 + 2 + 2) × (2·6 + 1 + 2) cells
        let img = board.render(4).unwrap();
        assert_eq!((img.width, img.height), (22 * 4, 15 * 4));
        // id 14 (row 1, column 1) starts one margin + one pitch = 1 + 7 cells in, at pixel 32
        // both ways: pixel (33, 33) is its black border, (31, 33) the gap before it, (2, 2) the
        // margin
        let at = |x: usize, y: usize| img.data[y * img.width as usize + x];
        assert_eq!((at(33, 33), at(31, 33), at(2, 2)), (0, 255, 255));
        // 32 markers in a row, one cell apart: 32·6 + 31 + 2 = 225 cells, 16 425 px at 73 px
        // per cell (over the 16 384 limit), 16 200 at 72; the same standing up; and 0 px per
        // cell is refused
        let long = |columns, rows| {
            MarkerBoard::new(MarkerBoardParams {
                columns,
                rows,
                gap_cells: 1,
                ..Default::default()
            })
            .unwrap()
        };
        for b in [long(32, 1), long(1, 32)] {
            assert!(matches!(
                b.render(73),
                Err(MathError::InvalidParameter {
                    name: "cell_pixels",
                    ..
                })
            ));
            assert!(b.render(0).is_err());
        }
        let wide = long(32, 1).render(72).unwrap();
        assert_eq!((wide.width, wide.height), (16200, 8 * 72));
    }

    /// A view takes each board id once, with its four board points in detection order, and
    /// ignores ids that are not on the board.
    #[test]
    fn views_take_each_board_marker_once() {
        let board = MarkerBoard::new(MarkerBoardParams {
            first_id: 10,
            ..Default::default()
        })
        .unwrap();
        let det = |id: usize, x: f64| Detection {
            id,
            corners: [
                DVec2::new(x, 0.0),
                DVec2::new(x + 1.0, 0.0),
                DVec2::new(x + 1.0, 1.0),
                DVec2::new(x, 1.0),
            ],
            bit_errors: 0,
        };
        let found = [
            det(12, 0.0),
            det(3, 5.0),
            det(12, 9.0),
            det(29, 20.0),
            det(30, 30.0),
        ];
        let view = board.view(&found);
        assert_eq!(board.markers_in(&found), 2);
        assert_eq!(view.object.len(), 8);
        assert_eq!(&view.object[..4], &board.marker_corners(12).unwrap());
        assert_eq!(&view.object[4..], &board.marker_corners(29).unwrap());
        assert_eq!(view.image[0], DVec2::new(0.0, 0.0));
        assert_eq!(view.image[4], DVec2::new(20.0, 0.0));
    }

    /// With serde, a board reads back from JSON, and an unknown dictionary is an error that
    /// lists the known ones.
    #[cfg(feature = "serde")]
    #[test]
    fn board_params_read_back_from_json() {
        let params = MarkerBoardParams {
            dictionary: "aruco-5x5-100",
            columns: 3,
            ..Default::default()
        };
        let json = serde_json::to_string(&params).unwrap();
        let back: MarkerBoardParams = serde_json::from_str(&json).unwrap();
        assert_eq!(back, params);
        let bad = json.replace("aruco-5x5-100", "aruco-9x9-1");
        let err = serde_json::from_str::<MarkerBoardParams>(&bad)
            .unwrap_err()
            .to_string();
        assert!(err.contains("unknown dictionary \"aruco-9x9-1\""), "{err}");
        assert!(err.contains("aruco-4x4-50"), "{err}");
    }

    #[test]
    fn bad_boards_are_refused() {
        let bad = |f: fn(&mut MarkerBoardParams)| {
            let mut p = MarkerBoardParams::default();
            f(&mut p);
            MarkerBoard::new(p).is_err()
        };
        assert!(bad(|p| p.dictionary = "nope"));
        assert!(bad(|p| p.columns = 0));
        assert!(bad(|p| p.rows = 33));
        assert!(bad(|p| p.marker_side = f64::NAN));
        assert!(bad(|p| p.gap_cells = 0));
        assert!(bad(|p| p.first_id = 31)); // 31 + 20 ids > aruco-4x4-50's 50
        assert!(!bad(|p| p.first_id = 30));
        let board = MarkerBoard::new(MarkerBoardParams::default()).unwrap();
        assert!(board.marker_corners(20).is_none());
    }
}
