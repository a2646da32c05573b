//! Marker detection in grey images: adaptive threshold → dark connected components → convex
//! quadrilaterals → sub-pixel edges (each side fitted to the mid-level crossings across it,
//! corners from intersecting the fitted lines) → perspective unwarp of the 6×6 cells → bits
//! read and matched against the dictionary under the four rotations.

// Index loops mirror the matrix formulas they implement; `!(x > 0.0)` is meant: NaN fails it.
#![allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]

use glam::DVec2;

use super::marker::{GrayImage, MarkerDictionary};
use super::planar::homography;
use crate::error::{MathError, Result};

/// Parameters of [`detect_markers`].
#[derive(Debug, Clone, PartialEq)]
pub struct DetectorParams {
    /// Half-widths of the adaptive-threshold windows, pixels; each is one detection pass.
    /// Default `[6, 16, 48]`.
    pub window_radii: Vec<u32>,
    /// A pixel is dark when it lies this many grey levels below its window mean. Default 7.
    pub threshold_offset: f64,
    /// Smallest accepted side of a marker's black square, pixels. Default 16.
    pub min_side_px: f64,
    /// Bit errors the code match may correct. Default 1.
    pub max_bit_errors: u32,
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
            max_bit_errors: 1,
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
    let (w, h) = (image.width as usize, image.height as usize);
    if image.data.len() != w * h {
        return Err(MathError::DimensionMismatch {
            operation: "detect_markers",
            expected: format!("{} bytes", w * h),
            found: format!("{}", image.data.len()),
        });
    }
    // integral image for the window means
    let mut integral = vec![0u64; (w + 1) * (h + 1)];
    for y in 0..h {
        let mut row = 0u64;
        for x in 0..w {
            row += image.data[y * w + x] as u64;
            integral[(y + 1) * (w + 1) + x + 1] = integral[y * (w + 1) + x + 1] + row;
        }
    }
    let mut found: Vec<Detection> = Vec::new();
    let mut dark = vec![false; w * h];
    let mut label = vec![0u32; w * h];
    let mut stack = Vec::new();
    let mut pixels: Vec<(u32, u32)> = Vec::new();
    for &radius in &params.window_radii {
        let r = radius.max(1) as usize;
        for y in 0..h {
            let (y0, y1) = (y.saturating_sub(r), (y + r + 1).min(h));
            for x in 0..w {
                let (x0, x1) = (x.saturating_sub(r), (x + r + 1).min(w));
                let sum = integral[y1 * (w + 1) + x1] + integral[y0 * (w + 1) + x0]
                    - integral[y0 * (w + 1) + x1]
                    - integral[y1 * (w + 1) + x0];
                let mean = sum as f64 / ((x1 - x0) * (y1 - y0)) as f64;
                dark[y * w + x] = (image.data[y * w + x] as f64) < mean - params.threshold_offset;
            }
        }
        label.iter_mut().for_each(|l| *l = 0);
        let mut next = 0u32;
        for start in 0..w * h {
            if !dark[start] || label[start] != 0 {
                continue;
            }
            next += 1;
            pixels.clear();
            stack.push(start);
            label[start] = next;
            let mut touches_border = false;
            while let Some(i) = stack.pop() {
                let (x, y) = (i % w, i / w);
                pixels.push((x as u32, y as u32));
                if x == 0 || y == 0 || x + 1 == w || y + 1 == h {
                    touches_border = true;
                }
                let mut visit = |j: usize| {
                    if dark[j] && label[j] == 0 {
                        label[j] = next;
                        stack.push(j);
                    }
                };
                if x > 0 {
                    visit(i - 1);
                }
                if x + 1 < w {
                    visit(i + 1);
                }
                if y > 0 {
                    visit(i - w);
                }
                if y + 1 < h {
                    visit(i + w);
                }
            }
            if touches_border || (pixels.len() as f64) < 0.2 * params.min_side_px.powi(2) {
                continue;
            }
            let Some(quad) = quad_of(&pixels, params.min_side_px) else {
                continue;
            };
            let quad = if params.refine_edges {
                refine(image, &lut, quad).unwrap_or(quad)
            } else {
                quad
            };
            let Some(det) = decode(image, dict, quad, params.max_bit_errors) else {
                continue;
            };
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
    }
    Ok(found)
}

fn cross(o: DVec2, a: DVec2, b: DVec2) -> f64 {
    (a - o).perp_dot(b - o)
}

/// The convex quadrilateral of a component, clockwise on screen (positive shoelace in y-down
/// coordinates), when its hull is one.
pub(super) fn quad_of(pixels: &[(u32, u32)], min_side: f64) -> Option<[DVec2; 4]> {
    let y_min = pixels.iter().map(|p| p.1).min()?;
    let y_max = pixels.iter().map(|p| p.1).max()?;
    let rows = (y_max - y_min + 1) as usize;
    let mut ext = vec![(u32::MAX, 0u32); rows];
    for &(x, y) in pixels {
        let e = &mut ext[(y - y_min) as usize];
        e.0 = e.0.min(x);
        e.1 = e.1.max(x);
    }
    let mut pts: Vec<DVec2> = Vec::with_capacity(2 * rows);
    for (i, e) in ext.iter().enumerate() {
        if e.0 == u32::MAX {
            continue;
        }
        let y = (y_min as usize + i) as f64;
        pts.push(DVec2::new(e.0 as f64, y));
        if e.1 != e.0 {
            pts.push(DVec2::new(e.1 as f64, y));
        }
    }
    // monotone chain hull
    pts.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    let mut hull: Vec<DVec2> = Vec::with_capacity(pts.len() + 1);
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &DVec2>> = if pass == 0 {
            Box::new(pts.iter())
        } else {
            Box::new(pts.iter().rev())
        };
        for &p in iter {
            while hull.len() >= start + 2
                && cross(hull[hull.len() - 2], hull[hull.len() - 1], p) <= 0.0
            {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop();
    }
    if hull.len() < 4 {
        return None;
    }
    // diagonal: the farthest pair; the other corners: farthest from it on each side
    let (mut ia, mut ic, mut best) = (0, 0, -1.0);
    for i in 0..hull.len() {
        for j in i + 1..hull.len() {
            let d = (hull[i] - hull[j]).length_squared();
            if d > best {
                (ia, ic, best) = (i, j, d);
            }
        }
    }
    let (a, c) = (hull[ia], hull[ic]);
    let (mut b, mut d) = (None::<(f64, DVec2)>, None::<(f64, DVec2)>);
    for &p in &hull {
        let s = cross(a, c, p);
        if s > 0.0 && b.is_none_or(|v| s > v.0) {
            b = Some((s, p));
        }
        if s < 0.0 && d.is_none_or(|v| s < v.0) {
            d = Some((s, p));
        }
    }
    let (b, d) = (b?.1, d?.1);
    let mut quad = [a, b, c, d];
    let area: f64 = (0..4).map(|i| quad[i].perp_dot(quad[(i + 1) % 4])).sum();
    if area < 0.0 {
        quad.swap(1, 3);
    }
    // every side long enough, convex, and the hull hugging the quad
    let sides: Vec<f64> = (0..4)
        .map(|i| (quad[(i + 1) % 4] - quad[i]).length())
        .collect();
    if sides.iter().any(|s| *s < min_side - 2.0) {
        return None;
    }
    if (0..4).any(|i| cross(quad[i], quad[(i + 1) % 4], quad[(i + 2) % 4]) <= 0.0) {
        return None;
    }
    let tol = (0.06 * sides.iter().sum::<f64>() / 4.0).max(1.5);
    for p in &hull {
        let dist = (0..4)
            .map(|i| {
                let (p0, p1) = (quad[i], quad[(i + 1) % 4]);
                (p1 - p0).perp_dot(*p - p0).abs() / (p1 - p0).length()
            })
            .fold(f64::INFINITY, f64::min);
        if dist > tol {
            return None;
        }
    }
    Some(quad)
}

/// Sub-pixel corners: each side refitted to where the grey profile across it crosses the
/// middle between the black border and the white quiet zone.
pub(super) fn refine(image: &GrayImage, lut: &[f64; 256], quad: [DVec2; 4]) -> Option<[DVec2; 4]> {
    let sample = |x: f64, y: f64| {
        let (x0, y0) = (x.floor(), y.floor());
        let (fx, fy) = (x - x0, y - y0);
        let (xi, yi) = (x0 as i64, y0 as i64);
        let at = |x: i64, y: i64| lut[image.at(x, y) as usize];
        let a = at(xi, yi) * (1.0 - fx) + at(xi + 1, yi) * fx;
        let b = at(xi, yi + 1) * (1.0 - fx) + at(xi + 1, yi + 1) * fx;
        a * (1.0 - fy) + b * fy
    };
    let side = (0..4)
        .map(|i| (quad[(i + 1) % 4] - quad[i]).length())
        .sum::<f64>()
        / 4.0;
    let range = (0.35 * side / 6.0).clamp(1.0, 3.0);
    let mut lines = [(DVec2::ZERO, DVec2::ZERO); 4];
    for (i, line) in lines.iter_mut().enumerate() {
        let (p0, p1) = (quad[i], quad[(i + 1) % 4]);
        let len = (p1 - p0).length();
        let dir = (p1 - p0) / len;
        let normal = DVec2::new(dir.y, -dir.x); // outward for a clockwise-on-screen quad
        let samples = (len / 2.0).clamp(8.0, 40.0) as usize;
        let mut pts = Vec::with_capacity(samples);
        let steps = (2.0 * range / 0.1) as usize;
        for s in 0..samples {
            let t = 0.15 + 0.7 * s as f64 / (samples - 1) as f64;
            let base = p0 + (p1 - p0) * t;
            let prof: Vec<f64> = (0..=steps)
                .map(|k| {
                    let o = -range + k as f64 * 0.1;
                    let q = base + normal * o;
                    sample(q.x, q.y)
                })
                .collect();
            let lo = prof.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = prof.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            if hi - lo < 10.0 {
                continue;
            }
            let mid = 0.5 * (lo + hi);
            // the last crossing from dark (inside) to bright (outside)
            if let Some(k) = (0..steps)
                .rev()
                .find(|&k| prof[k] <= mid && prof[k + 1] > mid)
            {
                let f = (mid - prof[k]) / (prof[k + 1] - prof[k]);
                let o = -range + (k as f64 + f) * 0.1;
                pts.push(base + normal * o);
            }
        }
        if pts.len() < 4 {
            return None;
        }
        // total least squares line: centroid and principal direction
        let c = pts.iter().copied().sum::<DVec2>() / pts.len() as f64;
        let (mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0);
        for p in &pts {
            let d = *p - c;
            sxx += d.x * d.x;
            sxy += d.x * d.y;
            syy += d.y * d.y;
        }
        let angle = 0.5 * (2.0 * sxy).atan2(sxx - syy);
        *line = (c, DVec2::new(angle.cos(), angle.sin()));
    }
    let mut out = quad;
    for (i, corner) in out.iter_mut().enumerate() {
        let (c1, d1) = lines[(i + 3) % 4];
        let (c2, d2) = lines[i];
        let den = d1.perp_dot(d2);
        if den.abs() < 1e-6 {
            return None;
        }
        let s = (c2 - c1).perp_dot(d2) / den;
        let p = c1 + d1 * s;
        if (p - *corner).length() > 0.25 * side {
            return None;
        }
        *corner = p;
    }
    Some(out)
}

/// Reads the 6×6 cells through the quad's homography and matches the code.
pub(super) fn decode(
    image: &GrayImage,
    dict: &MarkerDictionary,
    quad: [DVec2; 4],
    max_errors: u32,
) -> Option<Detection> {
    let cells = [
        DVec2::new(0.0, 0.0),
        DVec2::new(6.0, 0.0),
        DVec2::new(6.0, 6.0),
        DVec2::new(0.0, 6.0),
    ];
    let h = homography(&cells, &quad).ok()?;
    let mut values = [[0.0f64; 6]; 6];
    for (cy, row) in values.iter_mut().enumerate() {
        for (cx, v) in row.iter_mut().enumerate() {
            let mut sum = 0.0;
            for sy in [-0.2, 0.0, 0.2] {
                for sx in [-0.2, 0.0, 0.2] {
                    let p = h * glam::DVec3::new(cx as f64 + 0.5 + sx, cy as f64 + 0.5 + sy, 1.0);
                    sum += image.bilinear(p.x / p.z, p.y / p.z);
                }
            }
            *v = sum / 9.0;
        }
    }
    let border: Vec<f64> = (0..6)
        .flat_map(|i| [values[0][i], values[5][i], values[i][0], values[i][5]])
        .collect();
    let black = border.iter().sum::<f64>() / border.len() as f64;
    let white = (1..5)
        .flat_map(|r| (1..5).map(move |c| (r, c)))
        .map(|(r, c)| values[r][c])
        .fold(f64::NEG_INFINITY, f64::max);
    if white - black < 30.0 {
        return None;
    }
    let thr = 0.5 * (black + white);
    if border.iter().filter(|v| **v >= thr).count() > 1 {
        return None;
    }
    let mut code = 0u16;
    for r in 0..4 {
        for c in 0..4 {
            if values[r + 1][c + 1] >= thr {
                code |= 1 << (r * 4 + c);
            }
        }
    }
    let (id, turns, errors) = dict.identify(code, max_errors)?;
    // observed = printed turned `turns` times clockwise: the printed top-left sits at quad[turns]
    let corners = core::array::from_fn(|i| quad[(i + turns) % 4]);
    Some(Detection {
        id,
        corners,
        bit_errors: errors,
    })
}
