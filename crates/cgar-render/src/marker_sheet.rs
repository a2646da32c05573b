//! Printable marker sheets: one marker of a dictionary at its true size on paper, at 300 dpi,
//! with its dictionary, id and side written under it, as a PNG whose `pHYs` chunk tells the
//! printer the resolution (so "print at 100 %" gives the stated side).

use std::io::BufWriter;
use std::path::Path;

use cgar_math::MathError;
use cgar_math::tracking::{GrayImage, MarkerBoard, MarkerDictionary};

use crate::error::{RenderError, Result};

/// What to print.
#[derive(Debug, Clone, PartialEq)]
pub struct MarkerSheetParams {
    /// The marker's id in the dictionary. Default 0.
    pub id: usize,
    /// Side of the black square on paper, millimetres. Default 50.
    pub side_mm: f64,
    /// Print resolution, dots per inch. Default 300.
    pub dpi: f64,
    /// White paper around the marker (beyond its one-cell quiet zone), millimetres. Default 10.
    pub margin_mm: f64,
}

impl Default for MarkerSheetParams {
    fn default() -> Self {
        Self {
            id: 0,
            side_mm: 50.0,
            dpi: 300.0,
            margin_mm: 10.0,
        }
    }
}

/// A rendered sheet: the grey image and where the marker's black square lies on it.
#[derive(Debug, Clone, PartialEq)]
pub struct MarkerSheet {
    /// The page, white with the marker and the caption in black.
    pub image: GrayImage,
    /// Left and top pixel of the black square.
    pub square_origin: (u32, u32),
    /// Side of the black square in pixels (side_mm / 25.4 · dpi, rounded).
    pub square_px: u32,
    /// The caption written under the marker.
    pub caption: String,
    /// The resolution the PNG records.
    pub dpi: f64,
}

fn mm_to_px(mm: f64, dpi: f64) -> u32 {
    (mm / 25.4 * dpi).round() as u32
}

/// Renders the sheet of `params.id` of `dict`.
pub fn marker_sheet(dict: &MarkerDictionary, params: &MarkerSheetParams) -> Result<MarkerSheet> {
    let code = dict.code(params.id)?;
    let check = |name: &'static str, v: f64, lo: f64, hi: f64| {
        if v.is_finite() && (lo..=hi).contains(&v) {
            Ok(())
        } else {
            Err(MathError::InvalidParameter {
                name,
                value: v,
                reason: "outside its range (side 5..=250 mm, dpi 72..=1200, margin 0..=50 mm)",
            })
        }
    };
    check("side_mm", params.side_mm, 5.0, 250.0)?;
    check("dpi", params.dpi, 72.0, 1200.0)?;
    check("margin_mm", params.margin_mm, 0.0, 50.0)?;
    let n = dict.bits();
    let cells = n + 2;
    let square = mm_to_px(params.side_mm, params.dpi);
    let quiet = square.div_ceil(cells);
    let margin = mm_to_px(params.margin_mm, params.dpi);
    let side_text = format!("{}", (params.side_mm * 10.0).round() / 10.0);
    let caption = format!(
        "{}  ID {}  SIDE {} MM",
        dict.name().to_uppercase(),
        params.id,
        side_text
    );
    // caption glyphs about 3 mm tall
    let scale = (mm_to_px(3.0, params.dpi) / 7).max(1);
    let text_w = text_width(&caption, scale);
    let text_h = 7 * scale;
    let gap = mm_to_px(4.0, params.dpi);
    let block = square + 2 * quiet;
    let width = (block.max(text_w) + 2 * margin).max(1);
    let height = margin + block + gap + text_h + margin;
    let mut data = vec![255u8; width as usize * height as usize];
    let (x0, y0) = ((width - square) / 2, margin + quiet);
    for y in 0..square {
        let cy = (y as u64 * cells as u64 / square as u64) as u32;
        for x in 0..square {
            let cx = (x as u64 * cells as u64 / square as u64) as u32;
            let border = cx == 0 || cy == 0 || cx == cells - 1 || cy == cells - 1;
            let white = !border && code >> ((cy - 1) * n + (cx - 1)) & 1 == 1;
            if !white {
                data[((y0 + y) * width + x0 + x) as usize] = 0;
            }
        }
    }
    let ty = margin + block + gap;
    draw_text(&mut data, width, (width - text_w) / 2, ty, &caption, scale)?;
    Ok(MarkerSheet {
        image: GrayImage::new(width, height, data)?,
        square_origin: (x0, y0),
        square_px: square,
        caption,
        dpi: params.dpi,
    })
}

/// Renders a calibration board at its true size: the grid (with a white margin of the gap
/// around it) sampled at `dpi`, a 10 mm paper margin, and a caption with the dictionary, the
/// grid, the ids, the side and the gap. `square_origin` and `square_px` are the top-left
/// marker's black square.
pub fn board_sheet(board: &MarkerBoard, dpi: f64) -> Result<MarkerSheet> {
    if !(dpi.is_finite() && (72.0..=1200.0).contains(&dpi)) {
        return Err(MathError::InvalidParameter {
            name: "dpi",
            value: dpi,
            reason: "outside 72..=1200",
        }
        .into());
    }
    let cells = board.render(1)?;
    let px_per_m = dpi / 0.0254;
    let cell = board.cell();
    let (grid_w, grid_h) = (
        (cells.width as f64 * cell * px_per_m).round() as u32,
        (cells.height as f64 * cell * px_per_m).round() as u32,
    );
    let p = board.params();
    if grid_w > 16384 || grid_h > 16384 {
        return Err(MathError::InvalidParameter {
            name: "marker_side",
            value: p.marker_side,
            reason: "the board would be more than 16384 pixels wide at this dpi",
        }
        .into());
    }
    let mm = |m: f64| (m * 1000.0 * 10.0).round() / 10.0;
    let caption = format!(
        "{}  GRID {}X{}  IDS {}-{}  SIDE {} MM  GAP {} MM",
        p.dictionary.to_uppercase(),
        p.columns,
        p.rows,
        board.ids().start,
        board.ids().end - 1,
        mm(p.marker_side),
        mm(p.gap_cells as f64 * cell)
    );
    let scale = (mm_to_px(3.0, dpi) / 7).max(1);
    let text_w = text_width(&caption, scale);
    let margin = mm_to_px(10.0, dpi);
    let gap = mm_to_px(4.0, dpi);
    let width = grid_w.max(text_w) + 2 * margin;
    let height = margin + grid_h + gap + 7 * scale + margin;
    let mut data = vec![255u8; width as usize * height as usize];
    let x0 = (width - grid_w) / 2;
    for y in 0..grid_h {
        // nearest cell of the board's one-pixel-per-cell picture
        let cy = ((y as f64 + 0.5) * cells.height as f64 / grid_h as f64) as u32;
        for x in 0..grid_w {
            let cx = ((x as f64 + 0.5) * cells.width as f64 / grid_w as f64) as u32;
            data[((margin + y) * width + x0 + x) as usize] = cells.data
                [(cy.min(cells.height - 1) * cells.width + cx.min(cells.width - 1)) as usize];
        }
    }
    draw_text(
        &mut data,
        width,
        (width - text_w) / 2,
        margin + grid_h + gap,
        &caption,
        scale,
    )?;
    let quiet = (p.gap_cells.max(1) as f64 * cell * px_per_m).round() as u32;
    Ok(MarkerSheet {
        image: GrayImage::new(width, height, data)?,
        square_origin: (x0 + quiet, margin + quiet),
        square_px: (p.marker_side * px_per_m).round() as u32,
        caption,
        dpi,
    })
}

/// The sheet as an 8-bit grey PNG file's bytes, its resolution in the `pHYs` chunk (what the
/// web page offers as a download).
pub fn marker_sheet_png(sheet: &MarkerSheet) -> Result<Vec<u8>> {
    let mut bytes = Vec::new();
    encode(sheet, &mut bytes).map_err(|source| RenderError::WritePng {
        path: "memory".to_string(),
        source,
    })?;
    Ok(bytes)
}

/// Writes the sheet as an 8-bit grey PNG with its resolution in the `pHYs` chunk.
pub fn write_marker_sheet(sheet: &MarkerSheet, path: &Path) -> Result<()> {
    let write_error = |source: png::EncodingError| RenderError::WritePng {
        path: path.display().to_string(),
        source,
    };
    let file =
        std::fs::File::create(path).map_err(|e| write_error(png::EncodingError::IoError(e)))?;
    encode(sheet, BufWriter::new(file)).map_err(write_error)
}

fn encode(sheet: &MarkerSheet, out: impl std::io::Write) -> Result<(), png::EncodingError> {
    let mut enc = png::Encoder::new(out, sheet.image.width, sheet.image.height);
    enc.set_color(png::ColorType::Grayscale);
    enc.set_depth(png::BitDepth::Eight);
    let per_metre = (sheet.dpi / 0.0254).round() as u32;
    enc.set_pixel_dims(Some(png::PixelDimensions {
        xppu: per_metre,
        yppu: per_metre,
        unit: png::Unit::Meter,
    }));
    let mut writer = enc.write_header()?;
    writer.write_image_data(&sheet.image.data)?;
    writer.finish()
}

/// 5×7 capitals, digits and a little punctuation, rows top to bottom, bit 4 the leftmost
/// column (drawn for this project).
fn glyph(c: char) -> Option<[u8; 7]> {
    Some(match c {
        '0' => [0x0e, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0e],
        '1' => [0x04, 0x0c, 0x04, 0x04, 0x04, 0x04, 0x0e],
        '2' => [0x0e, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1f],
        '3' => [0x1f, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0e],
        '4' => [0x02, 0x06, 0x0a, 0x12, 0x1f, 0x02, 0x02],
        '5' => [0x1f, 0x10, 0x1e, 0x01, 0x01, 0x11, 0x0e],
        '6' => [0x06, 0x08, 0x10, 0x1e, 0x11, 0x11, 0x0e],
        '7' => [0x1f, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08],
        '8' => [0x0e, 0x11, 0x11, 0x0e, 0x11, 0x11, 0x0e],
        '9' => [0x0e, 0x11, 0x11, 0x0f, 0x01, 0x02, 0x0c],
        'A' => [0x0e, 0x11, 0x11, 0x1f, 0x11, 0x11, 0x11],
        'C' => [0x0e, 0x11, 0x10, 0x10, 0x10, 0x11, 0x0e],
        'D' => [0x1c, 0x12, 0x11, 0x11, 0x11, 0x12, 0x1c],
        'E' => [0x1f, 0x10, 0x10, 0x1e, 0x10, 0x10, 0x1f],
        'G' => [0x0e, 0x11, 0x10, 0x17, 0x11, 0x11, 0x0f],
        'H' => [0x11, 0x11, 0x11, 0x1f, 0x11, 0x11, 0x11],
        'I' => [0x0e, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0e],
        'L' => [0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x1f],
        'M' => [0x11, 0x1b, 0x15, 0x15, 0x11, 0x11, 0x11],
        'O' => [0x0e, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0e],
        'P' => [0x1e, 0x11, 0x11, 0x1e, 0x10, 0x10, 0x10],
        'R' => [0x1e, 0x11, 0x11, 0x1e, 0x14, 0x12, 0x11],
        'S' => [0x0f, 0x10, 0x10, 0x0e, 0x01, 0x01, 0x1e],
        'T' => [0x1f, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04],
        'U' => [0x11, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0e],
        'X' => [0x11, 0x11, 0x0a, 0x04, 0x0a, 0x11, 0x11],
        '-' => [0x00, 0x00, 0x00, 0x1f, 0x00, 0x00, 0x00],
        '.' => [0x00, 0x00, 0x00, 0x00, 0x00, 0x0c, 0x0c],
        ' ' => [0; 7],
        _ => return None,
    })
}

/// Glyphs are 5 columns plus one of spacing.
fn text_width(text: &str, scale: u32) -> u32 {
    (6 * text.chars().count() as u32).saturating_sub(1) * scale
}

fn draw_text(data: &mut [u8], width: u32, x0: u32, y0: u32, text: &str, scale: u32) -> Result<()> {
    for (i, c) in text.chars().enumerate() {
        let g = glyph(c).ok_or(MathError::Degenerate(
            "the caption has a character the sheet's font lacks",
        ))?;
        for (row, bits) in g.iter().enumerate() {
            for col in 0..5u32 {
                if bits >> (4 - col) & 1 == 0 {
                    continue;
                }
                for dy in 0..scale {
                    for dx in 0..scale {
                        let x = x0 + (i as u32 * 6 + col) * scale + dx;
                        let y = y0 + row as u32 * scale + dy;
                        data[(y * width + x) as usize] = 0;
                    }
                }
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use cgar_math::tracking::{DetectorParams, detect_markers};

    /// 50 mm at 300 dpi is 590.55 → 591 px; the detector finds the id with that side; the PNG
    /// says 11 811 pixels per metre (300 / 0.0254).
    #[test]
    fn a_sheet_prints_its_marker_at_its_size_and_decodes() {
        for name in MarkerDictionary::NAMES {
            let dict = MarkerDictionary::by_name(name).unwrap();
            let params = MarkerSheetParams {
                id: 3,
                ..MarkerSheetParams::default()
            };
            let sheet = marker_sheet(dict, &params).unwrap();
            assert_eq!(sheet.square_px, 591);
            let found = detect_markers(&sheet.image, dict, &DetectorParams::default()).unwrap();
            assert_eq!(found.len(), 1, "{name}");
            assert_eq!(found[0].id, 3);
            let (x0, y0) = sheet.square_origin;
            let tl = found[0].corners[0];
            assert!(
                (tl.x - (x0 as f64 - 0.5)).abs() < 0.1 && (tl.y - (y0 as f64 - 0.5)).abs() < 0.1
            );
            let side = (found[0].corners[1] - found[0].corners[0]).length();
            assert!((side - 591.0).abs() < 0.2, "{side}");
            assert_eq!(
                sheet.caption,
                format!("{}  ID 3  SIDE 50 MM", name.to_uppercase())
            );
        }
        let dir = std::env::temp_dir().join(format!("cgar-sheet-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("m.png");
        let sheet =
            marker_sheet(MarkerDictionary::standard(), &MarkerSheetParams::default()).unwrap();
        write_marker_sheet(&sheet, &path).unwrap();
        let decoder =
            png::Decoder::new(std::io::BufReader::new(std::fs::File::open(&path).unwrap()));
        let reader = decoder.read_info().unwrap();
        let dims = reader.info().pixel_dims.unwrap();
        assert_eq!(
            (dims.xppu, dims.yppu, dims.unit),
            (11_811, 11_811, png::Unit::Meter)
        );
        assert_eq!(
            (reader.info().width, reader.info().height),
            (sheet.image.width, sheet.image.height)
        );
        // the bytes the web page downloads are the file's bytes
        assert_eq!(
            marker_sheet_png(&sheet).unwrap(),
            std::fs::read(&path).unwrap()
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    /// The board sheet: its markers are found, every id once, and the top-left one is where
    /// the sheet says, its side 30 mm at 300 dpi = 354 px (30 / 25.4 · 300, rounded).
    #[test]
    fn a_board_sheet_prints_every_marker_at_its_size() {
        use cgar_math::tracking::{DetectorParams, MarkerBoardParams, detect_markers};
        let board = MarkerBoard::new(MarkerBoardParams::default()).unwrap();
        let sheet = board_sheet(&board, 300.0).unwrap();
        assert_eq!(sheet.square_px, 354);
        let found =
            detect_markers(&sheet.image, board.dictionary(), &DetectorParams::default()).unwrap();
        let mut ids: Vec<usize> = found.iter().map(|d| d.id).collect();
        ids.sort_unstable();
        assert_eq!(ids, board.ids().collect::<Vec<_>>());
        let first = found.iter().find(|d| d.id == 0).unwrap();
        let (x0, y0) = sheet.square_origin;
        // the corner lies on the black square's outer edge: half a pixel before its first pixel
        assert!(
            (first.corners[0].x - (x0 as f64 - 0.5)).abs() < 1.0,
            "{:?}",
            first.corners[0]
        );
        assert!((first.corners[0].y - (y0 as f64 - 0.5)).abs() < 1.0);
        assert!((first.corners[1].x - first.corners[0].x - 354.0).abs() < 1.0);
        assert_eq!(
            sheet.caption,
            "ARUCO-4X4-50  GRID 5X4  IDS 0-19  SIDE 30 MM  GAP 10 MM"
        );
        assert!(board_sheet(&board, 10.0).is_err());
    }

    /// The caption under the marker: "7" at scale 1 is the glyph's pixels, by hand.
    #[test]
    fn the_caption_is_drawn_from_the_glyphs() {
        let mut data = vec![255u8; 6 * 7];
        draw_text(&mut data, 6, 0, 0, "7", 1).unwrap();
        let rows: Vec<String> = data
            .chunks(6)
            .map(|r| r.iter().map(|v| if *v == 0 { '#' } else { '.' }).collect())
            .collect();
        assert_eq!(
            rows,
            [
                "#####.", "....#.", "...#..", "..#...", ".#....", ".#....", ".#...."
            ]
        );
        // every glyph differs from every other
        let chars: Vec<char> = "0123456789ACDEGHILMOPRSTUX-. ".chars().collect();
        for (i, a) in chars.iter().enumerate() {
            for b in &chars[i + 1..] {
                assert_ne!(glyph(*a), glyph(*b), "{a} {b}");
            }
        }
        assert!(draw_text(&mut data, 6, 0, 0, "z", 1).is_err());
    }

    #[test]
    fn bad_sheets_are_refused() {
        let d = MarkerDictionary::standard();
        let p = |f: fn(&mut MarkerSheetParams)| {
            let mut p = MarkerSheetParams::default();
            f(&mut p);
            marker_sheet(d, &p)
        };
        assert!(p(|p| p.id = 50).is_err());
        assert!(p(|p| p.side_mm = f64::NAN).is_err());
        assert!(p(|p| p.side_mm = 1.0).is_err());
        assert!(p(|p| p.dpi = 0.0).is_err());
        assert!(p(|p| p.margin_mm = -1.0).is_err());
        assert!(p(|p| p.side_mm = 12.5).is_ok());
    }
}
