//! Golden-image comparison for render tests (feature `test-support`: it resolves paths inside
//! this repository, so it is a test helper, not part of the published API).
//!
//! An image is compared with `assets/golden/<name>.png` by the per-pixel difference (the
//! largest channel difference, 0–255): its mean and its 99th percentile must stay within the
//! given limits. On failure `<name>-actual.png` and `<name>-diff.png` (git-ignored) are written
//! next to the golden. `UPDATE_GOLDEN=1` rewrites the golden instead of comparing.

use std::path::{Path, PathBuf};

use image::{Rgba, RgbaImage};

/// The workspace's `assets/golden` folder.
pub fn golden_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/golden")
}

/// Limits for a comparison.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerance {
    /// Largest allowed mean per-pixel difference (0–255).
    pub mean: f64,
    /// Largest allowed 99th-percentile per-pixel difference (0–255).
    pub p99: u8,
}

/// The outcome of a comparison.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Comparison {
    /// Mean per-pixel difference.
    pub mean: f64,
    /// 99th-percentile per-pixel difference.
    pub p99: u8,
    /// Largest difference.
    pub max: u8,
}

/// Per-pixel difference statistics of two images of equal size (`None` if sizes differ) and
/// the difference image (the difference as grey, amplified ×4).
pub fn compare(actual: &RgbaImage, expected: &RgbaImage) -> Option<(Comparison, RgbaImage)> {
    if actual.dimensions() != expected.dimensions() {
        return None;
    }
    let mut diffs: Vec<u8> = Vec::with_capacity((actual.width() * actual.height()) as usize);
    let mut img = RgbaImage::new(actual.width(), actual.height());
    for ((a, e), d) in actual.pixels().zip(expected.pixels()).zip(img.pixels_mut()) {
        let m = (0..4).map(|c| a.0[c].abs_diff(e.0[c])).max().unwrap_or(0);
        diffs.push(m);
        let g = m.saturating_mul(4);
        *d = Rgba([g, g, g, 255]);
    }
    let mean = diffs.iter().map(|&x| x as f64).sum::<f64>() / diffs.len().max(1) as f64;
    let max = diffs.iter().copied().max().unwrap_or(0);
    diffs.sort_unstable();
    let p99 = diffs
        .get(((diffs.len() as f64) * 0.99) as usize)
        .copied()
        .unwrap_or(max);
    Some((Comparison { mean, p99, max }, img))
}

/// Compares `actual` with the golden `name`; see the module docs. Returns the statistics, or
/// a message saying what failed and where the actual and diff images are.
pub fn check(name: &str, actual: &RgbaImage, tol: Tolerance) -> Result<Comparison, String> {
    let dir = golden_dir();
    let golden = dir.join(format!("{name}.png"));
    if std::env::var("UPDATE_GOLDEN").is_ok_and(|v| v == "1") {
        std::fs::create_dir_all(&dir).map_err(|e| e.to_string())?;
        actual.save(&golden).map_err(|e| e.to_string())?;
        return Ok(Comparison {
            mean: 0.0,
            p99: 0,
            max: 0,
        });
    }
    let expected = image::open(&golden)
        .map_err(|e| {
            format!(
                "golden {} unreadable ({e}); regenerate with UPDATE_GOLDEN=1",
                golden.display()
            )
        })?
        .to_rgba8();
    let actual_path = dir.join(format!("{name}-actual.png"));
    let diff_path = dir.join(format!("{name}-diff.png"));
    match compare(actual, &expected) {
        None => {
            let _ = actual.save(&actual_path);
            Err(format!(
                "{name}: size {:?} differs from the golden's {:?}",
                actual.dimensions(),
                expected.dimensions()
            ))
        }
        Some((c, diff)) if c.mean > tol.mean || c.p99 > tol.p99 => {
            let _ = actual.save(&actual_path);
            let _ = diff.save(&diff_path);
            Err(format!(
                "{name}: mean difference {:.3} (limit {}), p99 {} (limit {}), max {}; see {} and {}",
                c.mean,
                tol.mean,
                c.p99,
                tol.p99,
                c.max,
                actual_path.display(),
                diff_path.display()
            ))
        }
        Some((c, _)) => Ok(c),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn statistics_of_a_known_difference() {
        let a = RgbaImage::from_pixel(20, 20, Rgba([10, 10, 10, 255]));
        let mut b = a.clone();
        b.put_pixel(0, 0, Rgba([110, 10, 10, 255]));
        let (c, _) = compare(&a, &b).unwrap();
        assert_eq!((c.max, c.p99), (100, 0));
        assert!((c.mean - 0.25).abs() < 1e-12);
        assert!(compare(&a, &RgbaImage::new(3, 3)).is_none());
    }
}
