//! The detector's first step, an adaptive threshold (beyond the lecture; ArUco's detector
//! starts the same way): a pixel is dark when it lies more than an offset below the mean of
//! the square window around it, the windows clipped to the image; the dark pixels come out as
//! horizontal runs, row by row.

use super::components::Run;
use crate::tracking::gray::{GrayImage, floor_i64};

/// The largest accepted window half-width, pixels: with it a window's grey sum stays below
/// 2³¹ ((2·1450 + 1)² · 255 < 2³¹), which keeps the wrapping u32 box sums and the i32 test of
/// [`dark_runs`] exact on images of any size.
pub(super) const MAX_WINDOW_RADIUS: u32 = 1450;

/// The integral image, `(w + 1) × (h + 1)` entries with a zero first row and column, in
/// wrapping u32: a box sum computed from it with wrapping arithmetic is exact while the true
/// sum fits in 32 bits, and u32 halves the memory the passes read.
pub(super) fn integral_image(image: &GrayImage) -> Vec<u32> {
    let (w, h) = (image.width as usize, image.height as usize);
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
    integral
}

/// The dark pixels of `image` for windows of half-width `r` (≥ 1, ≤ [`MAX_WINDOW_RADIUS`]) as
/// runs in scan order, and where each row's runs start (`h + 1` entries, the last one the
/// total). Dark means v < mean − offset, i.e. sum − v·area > offset·area; the left side is
/// an integer, so the test is sum − v·area > ⌊offset·area⌋, exact and without a division.
pub(super) fn dark_runs(
    image: &GrayImage,
    integral: &[u32],
    r: usize,
    offset: f64,
) -> (Vec<Run>, Vec<usize>) {
    let (w, h) = (image.width as usize, image.height as usize);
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
        // the windows that lie wholly inside the row's span (r ≤ x and x + r + 1 ≤ w) share
        // one area: a loop the compiler vectorises
        let (lo, hi) = (r.min(w), w.saturating_sub(r).max(r.min(w)));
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
    (runs, row_start)
}

/// The first index ≥ `from` whose byte of the 0/1 `mask` is not `skip`, eight bytes at a
/// time (most of a row is one long stretch of either).
pub(super) fn next_byte(mask: &[u8], from: usize, skip: u8) -> Option<usize> {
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
