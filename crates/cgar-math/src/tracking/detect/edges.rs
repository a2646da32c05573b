//! Sub-pixel corners from the grey edges of a rough quad.

use glam::DVec2;

use crate::tracking::gray::GrayImage;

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
