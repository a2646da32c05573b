//! Marker detection in grey images: adaptive threshold → dark connected components → convex
//! quadrilaterals → sub-pixel edges (each side fitted to the mid-level crossings across it,
//! corners from intersecting the fitted lines) → perspective unwarp of the (N + 2)² cells →
//! bits read and matched against the dictionary under the four rotations.

// Index loops mirror the matrix formulas they implement; `!(x > 0.0)` is meant: NaN fails it.
#![allow(clippy::needless_range_loop, clippy::neg_cmp_op_on_partial_ord)]

use glam::DVec2;

use super::dictionary::MarkerDictionary;
use super::gray::{GrayImage, floor_i64};
use super::planar::homography;
use crate::error::{MathError, Result};

/// Parameters of [`detect_markers`].
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct DetectorParams {
    /// Half-widths of the adaptive-threshold windows, pixels; each is one detection pass.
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
    if image.data.len() != w * h {
        return Err(MathError::DimensionMismatch {
            operation: "detect_markers",
            expected: format!("{} bytes", w * h),
            found: format!("{}", image.data.len()),
        });
    }
    // integral image for the window means, in wrapping u32: a box sum computed with wrapping
    // arithmetic is exact while the true sum fits (97² · 255 < 2³²), and u32 halves the
    // memory the passes read
    let mut integral = vec![0u32; (w + 1) * (h + 1)];
    for (y, src) in image.data.chunks_exact(w).enumerate() {
        let (above, here) = integral.split_at_mut((y + 1) * (w + 1));
        let (above, here) = (&above[y * (w + 1)..], &mut here[..w + 1]);
        // the row's running sum (a serial chain of adds), then the row above added to it (a
        // loop the compiler vectorises)
        let mut row = 0u32;
        for (out, &v) in here[1..].iter_mut().zip(src) {
            row = row.wrapping_add(v as u32);
            *out = row;
        }
        for (out, &up) in here.iter_mut().zip(above) {
            *out = out.wrapping_add(up);
        }
    }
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
    let r = radius.max(1) as usize;
    let offset = params.threshold_offset;
    // 1. the adaptive threshold, row by row, as runs of dark pixels. Dark means
    //    v < mean − offset, i.e. sum − v·area > offset·area; both sides are integers but the
    //    right one, so the test is sum − v·area > ⌊offset·area⌋ (exact, no division).
    let mut runs: Vec<Run> = Vec::new();
    let mut row_start = Vec::with_capacity(h + 1);
    let mut mask = vec![0u8; w];
    for y in 0..h {
        row_start.push(runs.len());
        let (y0, y1) = (y.saturating_sub(r), (y + r + 1).min(h));
        let (top, bottom) = (&integral[y0 * (w + 1)..], &integral[y1 * (w + 1)..]);
        let row = &image.data[y * w..(y + 1) * w];
        let rows_in = (y1 - y0) as i64;
        let dark_at = |x: usize| {
            let (x0, x1) = (x.saturating_sub(r), (x + r + 1).min(w));
            let sum = bottom[x1]
                .wrapping_add(top[x0])
                .wrapping_sub(top[x1])
                .wrapping_sub(bottom[x0]) as i64;
            let area = (x1 - x0) as i64 * rows_in;
            let limit = floor_i64(offset * area as f64);
            (sum - row[x] as i64 * area > limit) as u8
        };
        // the windows that lie wholly inside the row's span share one area: a loop the
        // compiler vectorises
        let (lo, hi) = (r.min(w), w.saturating_sub(r + 1).max(r.min(w)));
        for x in 0..lo {
            mask[x] = dark_at(x);
        }
        for x in hi..w {
            mask[x] = dark_at(x);
        }
        if lo < hi {
            let area = (2 * r + 1) as i64 * rows_in;
            let limit = (offset * area as f64)
                .floor()
                .clamp(i32::MIN as f64, i32::MAX as f64) as i32;
            let area = area as i32;
            let (b1, t0) = (&bottom[lo + r + 1..hi + r + 1], &top[lo - r..hi - r]);
            let (t1, b0) = (&top[lo + r + 1..hi + r + 1], &bottom[lo - r..hi - r]);
            for (i, m) in mask[lo..hi].iter_mut().enumerate() {
                let sum = b1[i]
                    .wrapping_add(t0[i])
                    .wrapping_sub(t1[i])
                    .wrapping_sub(b0[i]) as i32;
                *m = (sum - row[lo + i] as i32 * area > limit) as u8;
            }
        }
        let mut x = 0;
        while let Some(x0) = next_byte(&mask, x, 0) {
            let end = next_byte(&mask, x0, 1).unwrap_or(w);
            runs.push(Run::new(y as u32, x0 as u32, end as u32 - 1, runs.len()));
            x = end;
        }
    }
    row_start.push(runs.len());
    // 2. 4-connected components: union runs that overlap a run of the row above
    for y in 1..h {
        let (above, here) = (
            row_start[y - 1]..row_start[y],
            row_start[y]..row_start[y + 1],
        );
        let mut j = above.start;
        for i in here {
            while j < above.end && runs[j].x1 < runs[i].x0 {
                j += 1;
            }
            let mut k = j;
            while k < above.end && runs[k].x0 <= runs[i].x1 {
                union(&mut runs, i, k);
                k += 1;
            }
        }
    }
    // 3. the runs of each component, in row order; components in the scan order of their
    //    first pixel
    //    (a counting sort by root: roots are run indices, so this is linear)
    let n = runs.len();
    let roots: Vec<usize> = (0..n).map(|i| find(&mut runs, i)).collect();
    let mut start = vec![0usize; n + 1];
    for &root in &roots {
        start[root + 1] += 1;
    }
    for i in 0..n {
        start[i + 1] += start[i];
    }
    let mut order = vec![(0usize, 0usize); n];
    for (i, &root) in roots.iter().enumerate() {
        order[start[root]] = (root, i);
        start[root] += 1;
    }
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

/// The first index ≥ `from` whose byte of the 0/1 `mask` is not `skip`, eight bytes at a
/// time (most of a row is one long stretch of either).
fn next_byte(mask: &[u8], from: usize, skip: u8) -> Option<usize> {
    let pattern = u64::from_le_bytes([skip; 8]);
    let mut x = from;
    while x + 8 <= mask.len() {
        let mut chunk = [0u8; 8];
        chunk.copy_from_slice(&mask[x..x + 8]);
        let differs = u64::from_le_bytes(chunk) ^ pattern;
        if differs != 0 {
            return Some(x + differs.trailing_zeros() as usize / 8);
        }
        x += 8;
    }
    mask[x.min(mask.len())..]
        .iter()
        .position(|b| *b != skip)
        .map(|i| x + i)
}

/// A horizontal run of dark pixels x0..=x1 in row y, with its union-find parent.
#[derive(Debug, Clone, Copy)]
struct Run {
    y: u32,
    x0: u32,
    x1: u32,
    parent: usize,
}

impl Run {
    fn new(y: u32, x0: u32, x1: u32, index: usize) -> Self {
        Self {
            y,
            x0,
            x1,
            parent: index,
        }
    }
}

fn find(runs: &mut [Run], mut i: usize) -> usize {
    while runs[i].parent != i {
        let grand = runs[runs[i].parent].parent;
        runs[i].parent = grand; // path halving
        i = grand;
    }
    i
}

fn union(runs: &mut [Run], a: usize, b: usize) {
    let (ra, rb) = (find(runs, a), find(runs, b));
    // the smaller index is the root: a component's root is its first run in scan order
    if ra < rb {
        runs[rb].parent = ra;
    } else if rb < ra {
        runs[ra].parent = rb;
    }
}

fn cross(o: DVec2, a: DVec2, b: DVec2) -> f64 {
    (a - o).perp_dot(b - o)
}

/// The convex quadrilateral of a component given by its rows' extents (y, leftmost x,
/// rightmost x) in increasing y, clockwise on screen, when its hull is one.
pub(super) fn quad_of_rows(rows: &[(u32, u32, u32)], min_side: f64) -> Option<[DVec2; 4]> {
    let mut pts: Vec<DVec2> = Vec::with_capacity(2 * rows.len());
    for &(y, x0, x1) in rows {
        let y = y as f64;
        pts.push(DVec2::new(x0 as f64, y));
        if x1 != x0 {
            pts.push(DVec2::new(x1 as f64, y));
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
    let sample = |x: f64, y: f64| image.bilinear_map(x, y, |v| lut[v as usize]);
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
        // tenth-pixel samples of the (gamma-linearised) profile: coarser ones move the crossing
        // enough to flip the planar pose ambiguity of small, far markers (quarter-pixel steps
        // did in the AR loop's noisy view 14); only marker-like quads get this far
        const STEP: f64 = 0.1;
        let steps = (2.0 * range / STEP) as usize;
        for s in 0..samples {
            let t = 0.15 + 0.7 * s as f64 / (samples - 1) as f64;
            let base = p0 + (p1 - p0) * t;
            // steps ≤ 2 · 3 px / 0.1 px = 60: the profile lives on the stack
            let mut buf = [0.0f64; 64];
            let prof = &mut buf[..=steps];
            for (k, v) in prof.iter_mut().enumerate() {
                let q = base + normal * (-range + k as f64 * STEP);
                *v = sample(q.x, q.y);
            }
            let prof = &*prof;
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
                let o = -range + (k as f64 + f) * STEP;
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

/// A quick look through the rough quad before the edge fit: the ring of border cells must be
/// darker than the quiet zone just outside it (by 15 levels, three quarters of its cells
/// below the middle). Most dark blobs of a cluttered scene fail here.
pub(super) fn border_is_dark(image: &GrayImage, dict: &MarkerDictionary, quad: [DVec2; 4]) -> bool {
    let cells = (dict.bits() + 2) as f64;
    let square = [
        DVec2::new(0.0, 0.0),
        DVec2::new(cells, 0.0),
        DVec2::new(cells, cells),
        DVec2::new(0.0, cells),
    ];
    let Ok(h) = homography(&square, &quad) else {
        return false;
    };
    let at = |u: f64, v: f64| {
        let p = h * glam::DVec3::new(u, v, 1.0);
        image.bilinear(p.x / p.z, p.y / p.z)
    };
    let n = dict.bits() as usize + 2;
    let mut border = Vec::with_capacity(4 * n);
    let mut outside = 0.0;
    for i in 0..n {
        let c = i as f64 + 0.5;
        for (u, v, ou, ov) in [
            (c, 0.5, c, -0.4),
            (c, cells - 0.5, c, cells + 0.4),
            (0.5, c, -0.4, c),
            (cells - 0.5, c, cells + 0.4, c),
        ] {
            border.push(at(u, v));
            outside += at(ou, ov);
        }
    }
    let outside = outside / border.len() as f64;
    let mean = border.iter().sum::<f64>() / border.len() as f64;
    if outside - mean < 15.0 {
        return false;
    }
    let mid = 0.5 * (outside + mean);
    border.iter().filter(|v| **v >= mid).count() * 4 <= border.len()
}

/// Reads the (N + 2)² cells through the quad's homography and matches the code.
pub(super) fn decode(
    image: &GrayImage,
    dict: &MarkerDictionary,
    quad: [DVec2; 4],
    max_errors: u32,
) -> Option<Detection> {
    let n = dict.bits() as usize;
    let cells = (n + 2) as f64;
    let square = [
        DVec2::new(0.0, 0.0),
        DVec2::new(cells, 0.0),
        DVec2::new(cells, cells),
        DVec2::new(0.0, cells),
    ];
    let h = homography(&square, &quad).ok()?;
    // at most 10 × 10 cells (N ≤ 8)
    let mut values = [[0.0f64; 10]; 10];
    for (cy, row) in values.iter_mut().enumerate().take(n + 2) {
        for (cx, v) in row.iter_mut().enumerate().take(n + 2) {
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
    let last = n + 1;
    let border: Vec<f64> = (0..last)
        .flat_map(|i| {
            [
                values[0][i],
                values[last][i + 1],
                values[i + 1][0],
                values[i][last],
            ]
        })
        .collect();
    let black = border.iter().sum::<f64>() / border.len() as f64;
    let white = (1..=n)
        .flat_map(|r| (1..=n).map(move |c| (r, c)))
        .map(|(r, c)| values[r][c])
        .fold(f64::NEG_INFINITY, f64::max);
    if white - black < 30.0 {
        return None;
    }
    let thr = 0.5 * (black + white);
    // a bright border cell or two (one in twelve) is blur or glare, more is not a marker
    if border.iter().filter(|v| **v >= thr).count() > (border.len() / 12).max(1) {
        return None;
    }
    let mut code = 0u64;
    for r in 0..n {
        for c in 0..n {
            if values[r + 1][c + 1] >= thr {
                code |= 1 << (r * n + c);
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
