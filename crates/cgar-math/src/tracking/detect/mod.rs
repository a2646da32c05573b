//! Marker detection in grey images: adaptive threshold → dark connected components → convex
//! quadrilaterals → sub-pixel edges (each side fitted to the mid-level crossings across it,
//! corners from intersecting the fitted lines) → perspective unwarp of the (N + 2)² cells →
//! bits read and matched against the dictionary under the four rotations.

// Index loops mirror the matrix formulas they implement; `!(x > 0.0)` is meant: NaN fails it.
#![allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]

use glam::DVec2;

mod components;
mod decode;
mod edges;
mod quad;
#[cfg(test)]
mod tests;
mod threshold;

use super::dictionary::MarkerDictionary;
use super::gray::GrayImage;
use crate::error::{MathError, Result};
use components::{connect_runs, runs_by_component};
use decode::{border_is_dark, decode};
use edges::refine;
use quad::quad_of_rows;
use threshold::{MAX_WINDOW_RADIUS, dark_runs, integral_image};

/// Parameters of [`detect_markers`].
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct DetectorParams {
    /// Half-widths of the adaptive-threshold windows, pixels; each is one detection pass
    /// (0 is taken as 1; at most 1450, which keeps the window sums exact in 32 bits).
    /// Default `[6, 16, 48]`.
    pub window_radii: Vec<u32>,
    /// A pixel is dark when it lies this many grey levels below its window mean. Default 7.
    pub threshold_offset: f64,
    /// Smallest accepted side of a marker's black square, pixels. Default 16.
    pub min_side_px: f64,
    /// Bit errors the code match may correct; `None` takes the dictionary's
    /// [`correctable_bits`](MarkerDictionary::correctable_bits), the most that can never
    /// confuse two ids. Default `None`.
    pub max_bit_errors: Option<u32>,
    /// Refine the corners to sub-pixel accuracy from the grey edges. Default true.
    pub refine_edges: bool,
    /// The image's encoding gamma: edges are located where the *linear* intensity
    /// (v/255)^gamma crosses the middle between black and white. Cameras and this project's
    /// renderer write sRGB-like images (≈ 2.2); finding the crossing in encoded values instead
    /// shifts every edge towards the bright side by a fraction of the blur width. Default 2.2.
    pub edge_gamma: f64,
}

impl Default for DetectorParams {
    fn default() -> Self {
        Self {
            window_radii: vec![6, 16, 48],
            threshold_offset: 7.0,
            min_side_px: 16.0,
            max_bit_errors: None,
            refine_edges: true,
            edge_gamma: 2.2,
        }
    }
}

/// A detected marker.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Detection {
    /// Its dictionary id.
    pub id: usize,
    /// The black square's corners in pixels, in the order of
    /// [`square_marker_points`](super::square_marker_points): the printed marker's top-left,
    /// top-right, bottom-right, bottom-left.
    pub corners: [DVec2; 4],
    /// Bits that the dictionary match corrected.
    pub bit_errors: u32,
}

/// Finds every marker of `dict` in `image`.
///
/// Print marker 3 into a white page and find it again:
///
/// ```
/// use cgar_math::tracking::{DetectorParams, GrayImage, MarkerDictionary, detect_markers};
/// let dict = MarkerDictionary::standard();
/// let marker = dict.render(3, 20)?; // 8×8 cells of 20 px: the black square spans 20..140
/// let mut page = vec![255u8; 240 * 240];
/// for y in 0..160 {
///     for x in 0..160 {
///         page[(y + 40) * 240 + x + 40] = marker.data[y * 160 + x];
///     }
/// }
/// let page = GrayImage::new(240, 240, page)?;
/// let found = detect_markers(&page, dict, &DetectorParams::default())?;
/// assert_eq!(found.len(), 1);
/// assert_eq!((found[0].id, found[0].bit_errors), (3, 0));
/// // corners top-left, top-right, bottom-right, bottom-left of the black square; pixel centres
/// // sit at integer coordinates (OpenCV's convention), so its pixels 60..=179 span [59.5, 179.5]
/// let (lo, hi) = (59.5, 179.5);
/// for (c, want) in found[0].corners.iter().zip([(lo, lo), (hi, lo), (hi, hi), (lo, hi)]) {
///     assert!((c.x - want.0).abs() < 0.05 && (c.y - want.1).abs() < 0.05, "{c:?}");
/// }
/// # Ok::<(), cgar_math::MathError>(())
/// ```
pub fn detect_markers(
    image: &GrayImage,
    dict: &MarkerDictionary,
    params: &DetectorParams,
) -> Result<Vec<Detection>> {
    if !(params.edge_gamma > 0.0 && params.edge_gamma.is_finite()) {
        return Err(MathError::InvalidParameter {
            name: "edge_gamma",
            value: params.edge_gamma,
            reason: "must be positive and finite",
        });
    }
    if params.window_radii.is_empty() {
        return Err(MathError::InvalidParameter {
            name: "window_radii",
            value: 0.0,
            reason: "at least one threshold window is needed (none means no pass runs)",
        });
    }
    if let Some(&r) = params.window_radii.iter().find(|&&r| r > MAX_WINDOW_RADIUS) {
        return Err(MathError::InvalidParameter {
            name: "window_radii",
            value: r as f64,
            reason: "a window half-width must be at most 1450 px",
        });
    }
    let lut: [f64; 256] =
        core::array::from_fn(|v| 255.0 * (v as f64 / 255.0).powf(params.edge_gamma));
    if !params.threshold_offset.is_finite() {
        return Err(MathError::InvalidParameter {
            name: "threshold_offset",
            value: params.threshold_offset,
            reason: "must be finite",
        });
    }
    if !(params.min_side_px.is_finite() && params.min_side_px >= 4.0) {
        return Err(MathError::InvalidParameter {
            name: "min_side_px",
            value: params.min_side_px,
            reason: "must be finite and ≥ 4 px",
        });
    }
    let max_bit_errors = params
        .max_bit_errors
        .unwrap_or_else(|| dict.correctable_bits());
    let (w, h) = (image.width as usize, image.height as usize);
    if image.data.len() != w * h || w * h == 0 {
        return Err(MathError::DimensionMismatch {
            operation: "detect_markers",
            expected: format!("{w}×{h} = {} > 0 bytes", w * h),
            found: format!("{}", image.data.len()),
        });
    }
    let integral = integral_image(image);
    let pass = |&radius: &u32| {
        detection_pass(image, &integral, &lut, dict, params, radius, max_bit_errors)
    };
    // each window size is one independent pass; with `parallel` they run side by side
    #[cfg(feature = "parallel")]
    let per_pass: Vec<Vec<Detection>> = {
        use rayon::prelude::*;
        // larger windows cost more (more of each row is border, where windows are clipped):
        // started largest first, the two cores finish together; merged in the given order
        let mut order: Vec<usize> = (0..params.window_radii.len()).collect();
        order.sort_by_key(|&i| std::cmp::Reverse(params.window_radii[i]));
        let mut done: Vec<(usize, Vec<Detection>)> = order
            .par_iter()
            .map(|&i| (i, pass(&params.window_radii[i])))
            .collect();
        done.sort_by_key(|(i, _)| *i);
        done.into_iter().map(|(_, d)| d).collect()
    };
    #[cfg(not(feature = "parallel"))]
    let per_pass: Vec<Vec<Detection>> = params.window_radii.iter().map(pass).collect();
    // merged in pass order: the first pass to find a marker reports it
    let mut found: Vec<Detection> = Vec::new();
    for det in per_pass.into_iter().flatten() {
        let c = det.corners.iter().copied().sum::<DVec2>() / 4.0;
        let size = (det.corners[0] - det.corners[2]).length();
        let duplicate = found.iter().any(|f| {
            let fc = f.corners.iter().copied().sum::<DVec2>() / 4.0;
            (fc - c).length() < 0.3 * size
        });
        if !duplicate {
            found.push(det);
        }
    }
    Ok(found)
}

/// One detection pass: the adaptive threshold with windows of half-width `radius`, its dark
/// components, their quads, refined and decoded.
fn detection_pass(
    image: &GrayImage,
    integral: &[u32],
    lut: &[f64; 256],
    dict: &MarkerDictionary,
    params: &DetectorParams,
    radius: u32,
    max_bit_errors: u32,
) -> Vec<Detection> {
    let (w, h) = (image.width as usize, image.height as usize);
    let (mut runs, row_start) = dark_runs(
        image,
        integral,
        radius.max(1) as usize,
        params.threshold_offset,
    );
    connect_runs(&mut runs, &row_start);
    let order = runs_by_component(&mut runs);
    let mut found: Vec<Detection> = Vec::new();
    let mut rows: Vec<(u32, u32, u32)> = Vec::new();
    let min_pixels = 0.2 * params.min_side_px.powi(2);
    for group in order.chunk_by(|a, b| a.0 == b.0) {
        let mut pixels = 0usize;
        let mut touches_border = false;
        rows.clear();
        for &(_, i) in group {
            let run = runs[i];
            pixels += (run.x1 - run.x0 + 1) as usize;
            touches_border |=
                run.y == 0 || run.y as usize + 1 == h || run.x0 == 0 || run.x1 as usize + 1 == w;
            match rows.last_mut() {
                Some(last) if last.0 == run.y => {
                    last.1 = last.1.min(run.x0);
                    last.2 = last.2.max(run.x1);
                }
                _ => rows.push((run.y, run.x0, run.x1)),
            }
        }
        if touches_border || (pixels as f64) < min_pixels {
            continue;
        }
        // a marker's dark pixels (its border ring at least) fill a good part of its bounding
        // box, and even a steeply tilted one is not a sliver: lines and specks go here
        let (x_min, x_max) = rows
            .iter()
            .fold((u32::MAX, 0), |a, r| (a.0.min(r.1), a.1.max(r.2)));
        // a 4-connected component covers every row between its first and last
        let (bw, bh) = ((x_max - x_min + 1) as f64, rows.len() as f64);
        if (pixels as f64) < 0.12 * bw * bh || bw > 6.0 * bh || bh > 6.0 * bw {
            continue;
        }
        let Some(quad) = quad_of_rows(&rows, params.min_side_px) else {
            continue;
        };
        // a quad whose cells show no black border is no marker: skip the costly edge fit
        if !border_is_dark(image, dict, quad) {
            continue;
        }
        let quad = if params.refine_edges {
            refine(image, lut, quad).unwrap_or(quad)
        } else {
            quad
        };
        if let Some(det) = decode(image, dict, quad, max_bit_errors) {
            found.push(det);
        }
    }
    found
}
