//! Reading a candidate quad's cells: the quick border check and the code matched against the
//! dictionary.

use glam::DVec2;

use super::Detection;
use crate::tracking::dictionary::MarkerDictionary;
use crate::tracking::gray::GrayImage;
use crate::tracking::planar::homography;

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
    for (cy, row) in values[..n + 2].iter_mut().enumerate() {
        for (cx, v) in row[..n + 2].iter_mut().enumerate() {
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
