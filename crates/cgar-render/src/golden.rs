//! Golden-image comparison for render tests (feature `test-support`: it resolves paths inside
//! this repository, so it is a test helper, not part of the published API).
//!
//! An image is compared with `assets/golden/<name>.png` by the per-pixel difference (the
//! largest channel difference, 0–255): at most a small number of pixels may differ by more than
//! a threshold, and the mean difference over the foreground (where either image is not the
//! background) must stay small. A test in this module proves the oracle on every committed
//! golden: an object erased, a 2-pixel shift and a swapped blend mode are each rejected. On failure `<name>-actual.png` and `<name>-diff.png` (git-ignored) are written
//! next to the golden. `UPDATE_GOLDEN=1` rewrites the golden instead of comparing.

use std::path::{Path, PathBuf};

use image::{Rgba, RgbaImage};

/// The workspace's `assets/golden` folder.
pub fn golden_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/golden")
}

/// Limits for a comparison: how many pixels may differ visibly, and how much on average where
/// the picture is (not its background).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tolerance {
    /// A pixel differs when its largest channel difference exceeds this (0–255). Default 24:
    /// above a driver's antialiasing noise, below any visible edge.
    pub threshold: u8,
    /// Most differing pixels allowed: this fraction of the image (at least 8 pixels).
    /// Default 1/2000 (461 of 1280×720, 8 of 192×128): an erased object, a 2-pixel shift or a
    /// swapped blend mode changes far more.
    pub max_fraction: f64,
    /// Largest mean difference (0–255) over the foreground: the pixels where the golden or the
    /// image is not the background (the golden's top-left colour). Default 1.2: ±1 level of
    /// noise on every channel averages 0.96 (the largest of three differences in {−1, 0, 1});
    /// a uniform +2-level shift averages 2 and `point-lights` turned by 1° averages 1.44, and
    /// neither moves a single pixel past the threshold — only this limit sees them.
    pub max_mean: f64,
    /// A region `[x, y, width, height]` where no pixel may differ past the threshold: where an
    /// image holds text (an app's panel of numbers) one wrong digit is a few dozen pixels, far
    /// below `max_fraction` of the whole. Default none.
    pub exact_region: Option<[u32; 4]>,
}

impl Default for Tolerance {
    fn default() -> Self {
        Self {
            threshold: 24,
            max_fraction: 1.0 / 2000.0,
            max_mean: 1.2,
            exact_region: None,
        }
    }
}

impl Tolerance {
    /// The most differing pixels allowed in an image of `pixels` pixels.
    pub fn max_pixels(&self, pixels: usize) -> usize {
        ((pixels as f64 * self.max_fraction) as usize).max(8)
    }
}

/// The outcome of a comparison.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Comparison {
    /// Pixels whose largest channel difference exceeds the threshold.
    pub differing: usize,
    /// Foreground pixels (not the background colour in the golden or in the image).
    pub foreground: usize,
    /// Mean largest-channel difference over the foreground.
    pub mean_foreground: f64,
    /// Largest difference.
    pub max: u8,
    /// Pixels past the threshold inside the tolerance's exact region (0 without one).
    pub differing_in_region: usize,
}

impl Comparison {
    /// Whether the comparison is within `tol` for an image of `pixels` pixels.
    pub fn within(&self, tol: &Tolerance, pixels: usize) -> bool {
        self.differing <= tol.max_pixels(pixels)
            && self.mean_foreground <= tol.max_mean
            && self.differing_in_region == 0
    }
}

/// Difference statistics of two images of equal size (`None` if sizes differ) under the
/// threshold of `tol`, and the difference image (the difference as grey, amplified ×4;
/// differing pixels red).
pub fn compare(
    actual: &RgbaImage,
    expected: &RgbaImage,
    tol: &Tolerance,
) -> Option<(Comparison, RgbaImage)> {
    if actual.dimensions() != expected.dimensions() {
        return None;
    }
    let background = expected.get_pixel(0, 0).0;
    let is_background = |p: &Rgba<u8>| (0..3).all(|c| p.0[c].abs_diff(background[c]) <= 2);
    let mut img = RgbaImage::new(actual.width(), actual.height());
    let (mut differing, mut foreground, mut sum, mut max) = (0usize, 0usize, 0.0f64, 0u8);
    let mut differing_in_region = 0;
    let inside = |x: u32, y: u32| {
        tol.exact_region
            .is_some_and(|[rx, ry, w, h]| x >= rx && x < rx + w && y >= ry && y < ry + h)
    };
    for (((x, y, a), e), d) in actual
        .enumerate_pixels()
        .zip(expected.pixels())
        .zip(img.pixels_mut())
    {
        let m = (0..4).map(|c| a.0[c].abs_diff(e.0[c])).max().unwrap_or(0);
        max = max.max(m);
        if !(is_background(a) && is_background(e)) {
            foreground += 1;
            sum += m as f64;
        }
        *d = if m > tol.threshold {
            differing += 1;
            differing_in_region += usize::from(inside(x, y));
            Rgba([255, 0, 0, 255])
        } else {
            let g = m.saturating_mul(4);
            Rgba([g, g, g, 255])
        };
    }
    let mean_foreground = if foreground == 0 {
        0.0
    } else {
        sum / foreground as f64
    };
    Some((
        Comparison {
            differing,
            foreground,
            mean_foreground,
            max,
            differing_in_region,
        },
        img,
    ))
}

/// Whether `UPDATE_GOLDEN`'s value asks for the goldens to be rewritten: exactly `1`.
fn update_requested(value: Option<&str>) -> bool {
    value == Some("1")
}

/// Compares `actual` with the golden `name`; see the module docs. Returns the statistics, or
/// a message saying what failed and where the actual and diff images are.
pub fn check(name: &str, actual: &RgbaImage, tol: Tolerance) -> Result<Comparison, String> {
    let dir = golden_dir();
    let golden = dir.join(format!("{name}.png"));
    if update_requested(std::env::var("UPDATE_GOLDEN").ok().as_deref()) {
        std::fs::create_dir_all(&dir).map_err(|e| e.to_string())?;
        actual.save(&golden).map_err(|e| e.to_string())?;
        return Ok(Comparison {
            differing: 0,
            foreground: 0,
            mean_foreground: 0.0,
            max: 0,
            differing_in_region: 0,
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
    let pixels = (actual.width() * actual.height()) as usize;
    match compare(actual, &expected, &tol) {
        None => {
            let _ = actual.save(&actual_path);
            Err(format!(
                "{name}: size {:?} differs from the golden's {:?}",
                actual.dimensions(),
                expected.dimensions()
            ))
        }
        Some((c, diff)) if !c.within(&tol, pixels) => {
            let _ = actual.save(&actual_path);
            let _ = diff.save(&diff_path);
            Err(format!(
                "{name}: {} pixels differ by more than {} (limit {}; {} of them in the exact \
                 region, limit 0), mean over the {} foreground pixels {:.3} (limit {}), max {}; \
                 see {} and {}",
                c.differing,
                tol.threshold,
                tol.max_pixels(pixels),
                c.differing_in_region,
                c.foreground,
                c.mean_foreground,
                tol.max_mean,
                c.max,
                actual_path.display(),
                diff_path.display()
            ))
        }
        Some((c, _)) => Ok(c),
    }
}

/// Standard base64 (RFC 4648, padded): the data URIs of the tests' glTF buffers and of the
/// filter docs' golden images.
#[cfg(test)]
pub(crate) fn base64(bytes: &[u8]) -> String {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::new();
    for c in bytes.chunks(3) {
        let n = (c[0] as u32) << 16
            | (*c.get(1).unwrap_or(&0) as u32) << 8
            | *c.get(2).unwrap_or(&0) as u32;
        for k in 0..4 {
            if k <= c.len() {
                out.push(A[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn statistics_of_a_known_difference() {
        let tol = Tolerance::default();
        let a = RgbaImage::from_pixel(20, 20, Rgba([10, 10, 10, 255]));
        let mut b = a.clone();
        b.put_pixel(0, 1, Rgba([110, 10, 10, 255]));
        b.put_pixel(3, 3, Rgba([30, 10, 10, 255]));
        let (c, _) = compare(&a, &b, &tol).unwrap();
        // two foreground pixels (where b is not the background), one above the threshold
        assert_eq!((c.max, c.differing, c.foreground), (100, 1, 2));
        assert!((c.mean_foreground - 60.0).abs() < 1e-12);
        // a difference of exactly the threshold does not count, one more does
        let mut at = a.clone();
        at.put_pixel(7, 7, Rgba([10 + tol.threshold, 10, 10, 255]));
        assert_eq!(compare(&at, &a, &tol).unwrap().0.differing, 0);
        at.put_pixel(7, 7, Rgba([11 + tol.threshold, 10, 10, 255]));
        assert_eq!(compare(&at, &a, &tol).unwrap().0.differing, 1);
        assert!(compare(&a, &RgbaImage::new(3, 3), &tol).is_none());
        // the same difference inside an exact region fails, outside it does not count
        // (a mean limit that does not decide here: the two pixels average 60)
        let boxed = |region| Tolerance {
            exact_region: Some(region),
            max_mean: 100.0,
            ..tol
        };
        let (c, _) = compare(&a, &b, &boxed([0, 1, 1, 1])).unwrap();
        assert_eq!(c.differing_in_region, 1);
        assert!(!c.within(&boxed([0, 1, 1, 1]), 400));
        let (c, _) = compare(&a, &b, &boxed([1, 0, 19, 20])).unwrap();
        assert_eq!(c.differing_in_region, 0);
        assert!(c.within(&boxed([1, 0, 19, 20]), 400));
        // the region's edges: a pixel off at (7, 7) is in [7, 7, 1, 1] and [5, 5, 3, 3], not in
        // [5, 5, 2, 2] (it ends before column and row 7) nor in [8, 8, 2, 2]
        let mut one = a.clone();
        one.put_pixel(7, 7, Rgba([60, 10, 10, 255]));
        for (region, want) in [
            ([7, 7, 1, 1], 1),
            ([5, 5, 3, 3], 1),
            ([5, 5, 2, 2], 0),
            ([5, 7, 2, 1], 0),
            ([8, 8, 2, 2], 0),
            ([7, 8, 1, 2], 0),
        ] {
            let (c, _) = compare(&one, &a, &boxed(region)).unwrap();
            assert_eq!(c.differing_in_region, want, "{region:?}");
        }
        assert_eq!(tol.max_pixels(1280 * 720), 460);
        assert_eq!(tol.max_pixels(100), 8);
    }

    /// `check` through a golden file of its own (named like a leftover, so that the golden
    /// listing below skips it): an image with 100 pixels off in 1280×720 passes (limit 460),
    /// one with 600 fails with a message naming it and leaves its actual and diff images; only
    /// `UPDATE_GOLDEN=1` asks for a rewrite.
    #[test]
    fn check_passes_and_fails_through_the_golden_file() {
        let name = format!("selftest-{}-actual", std::process::id());
        let dir = golden_dir();
        // a picture: a large foreground rectangle on the background, so that a few pixels off
        // leave the mean small
        let golden = RgbaImage::from_fn(1280, 720, |x, y| {
            if (100..1100).contains(&x) && (50..650).contains(&y) {
                Rgba([200, 120, 60, 255])
            } else {
                Rgba([20, 20, 20, 255])
            }
        });
        golden.save(dir.join(format!("{name}.png"))).unwrap();
        let off = |n: u32| {
            let mut img = golden.clone();
            for k in 0..n {
                img.put_pixel(200 + k % 800, 100 + k / 800, Rgba([240, 120, 60, 255]));
            }
            img
        };
        let result = (
            check(&name, &off(100), Tolerance::default()),
            check(&name, &off(600), Tolerance::default()),
        );
        let leftovers = [
            dir.join(format!("{name}-actual.png")),
            dir.join(format!("{name}-diff.png")),
        ];
        let left = leftovers.iter().all(|p| p.exists());
        for p in leftovers.iter().chain([&dir.join(format!("{name}.png"))]) {
            let _ = std::fs::remove_file(p);
        }
        assert_eq!(result.0.unwrap().differing, 100);
        let e = result.1.unwrap_err();
        assert!(e.contains(&name) && e.contains("600 pixels differ"), "{e}");
        assert!(left, "no actual and diff images after a failure");
        assert!(update_requested(Some("1")));
        assert!(!update_requested(Some("0")) && !update_requested(None));
    }

    /// The goldens of the repository, without the failure leftovers.
    fn goldens() -> Vec<(String, RgbaImage)> {
        let mut out: Vec<(String, RgbaImage)> = std::fs::read_dir(golden_dir())
            .map(|d| {
                d.filter_map(|e| e.ok())
                    .map(|e| e.path())
                    .filter(|p| p.extension().is_some_and(|x| x == "png"))
                    .filter(|p| {
                        let n = p.file_stem().and_then(|s| s.to_str()).unwrap_or("");
                        !n.ends_with("-actual") && !n.ends_with("-diff")
                    })
                    .filter_map(|p| {
                        let name = p.file_stem()?.to_str()?.to_string();
                        Some((name, image::open(&p).ok()?.to_rgba8()))
                    })
                    .collect()
            })
            .unwrap_or_default();
        out.sort_by(|a, b| a.0.cmp(&b.0));
        out
    }

    /// Pixels past the threshold.
    fn counted(a: &RgbaImage, b: &RgbaImage) -> usize {
        compare(a, b, &Tolerance::default()).map_or(usize::MAX, |(c, _)| c.differing)
    }

    fn passes(a: &RgbaImage, b: &RgbaImage) -> bool {
        let tol = Tolerance::default();
        compare(a, b, &tol).is_some_and(|(c, _)| c.within(&tol, (a.width() * a.height()) as usize))
    }

    /// The golden shifted right by `k` pixels (the left columns repeat).
    fn shifted(img: &RgbaImage, k: u32) -> RgbaImage {
        RgbaImage::from_fn(img.width(), img.height(), |x, y| {
            *img.get_pixel(x.saturating_sub(k), y)
        })
    }

    /// The golden with its densest patch of foreground (a square of side 1/12 of the smaller
    /// side, at least 10 pixels) painted in the background colour: an object erased.
    fn erased(img: &RgbaImage) -> RgbaImage {
        let bg = *img.get_pixel(0, 0);
        let side = (img.width().min(img.height()) / 12).max(10);
        let fg = |x: u32, y: u32| {
            let p = img.get_pixel(x, y);
            (0..3).any(|c| p.0[c].abs_diff(bg.0[c]) > 40)
        };
        let mut best = (0, 0, 0);
        for y0 in (0..img.height().saturating_sub(side)).step_by(side as usize / 2) {
            for x0 in (0..img.width().saturating_sub(side)).step_by(side as usize / 2) {
                let n = (y0..y0 + side)
                    .flat_map(|y| (x0..x0 + side).map(move |x| (x, y)))
                    .filter(|&(x, y)| fg(x, y))
                    .count();
                if n > best.0 {
                    best = (n, x0, y0);
                }
            }
        }
        let mut out = img.clone();
        for y in best.2..best.2 + side {
            for x in best.1..best.1 + side {
                out.put_pixel(x, y, bg);
            }
        }
        out
    }

    /// The golden with every foreground pixel (not the background colour) `k` levels brighter:
    /// a uniform shift no pixel count sees.
    fn brighter(img: &RgbaImage, k: u8) -> RgbaImage {
        let bg = img.get_pixel(0, 0).0;
        let mut out = img.clone();
        for p in out.pixels_mut() {
            if (0..3).any(|c| p.0[c].abs_diff(bg[c]) > 2) {
                for c in 0..3 {
                    p.0[c] = p.0[c].saturating_add(k);
                }
            }
        }
        out
    }

    /// The golden turned by `degrees` about its centre (bilinear resampling; the background
    /// colour outside).
    fn rotated(img: &RgbaImage, degrees: f32) -> RgbaImage {
        let bg = *img.get_pixel(0, 0);
        let (w, h) = (img.width() as f32, img.height() as f32);
        let (s, c) = degrees.to_radians().sin_cos();
        RgbaImage::from_fn(img.width(), img.height(), |x, y| {
            let (dx, dy) = (x as f32 + 0.5 - w / 2.0, y as f32 + 0.5 - h / 2.0);
            // the source of this pixel: turned back by the angle
            let (sx, sy) = (
                c * dx + s * dy + w / 2.0 - 0.5,
                -s * dx + c * dy + h / 2.0 - 0.5,
            );
            if sx < 0.0 || sy < 0.0 || sx > w - 1.0 || sy > h - 1.0 {
                return bg;
            }
            let (x0, y0) = (sx.floor() as u32, sy.floor() as u32);
            let (fx, fy) = (sx - x0 as f32, sy - y0 as f32);
            let at = |x: u32, y: u32| {
                img.get_pixel(x.min(img.width() - 1), y.min(img.height() - 1))
                    .0
            };
            let mut out = [0u8; 4];
            for (k, o) in out.iter_mut().enumerate() {
                let v = at(x0, y0)[k] as f32 * (1.0 - fx) * (1.0 - fy)
                    + at(x0 + 1, y0)[k] as f32 * fx * (1.0 - fy)
                    + at(x0, y0 + 1)[k] as f32 * (1.0 - fx) * fy
                    + at(x0 + 1, y0 + 1)[k] as f32 * fx * fy;
                *o = v.round() as u8;
            }
            Rgba(out)
        })
    }

    /// The oracle sees a wrong picture: for every committed golden, the golden itself and a
    /// copy with ±1 grey level of noise pass; an object erased, a 2-pixel shift and a uniform
    /// +2-level shift are rejected (the last by the mean alone), as is `point-lights` turned by
    /// 1° (by the mean alone); so are the pairs that differ by one setting (alpha vs additive blending,
    /// trilinear vs anisotropic filtering).
    #[test]
    fn every_golden_rejects_a_wrong_picture() {
        let goldens = goldens();
        assert!(goldens.len() >= 15, "{} goldens found", goldens.len());
        let mut rng = cgar_math::random::SplitMix64::new(7);
        for (name, g) in &goldens {
            assert!(passes(g, g), "{name}: the golden itself");
            let mut noisy = g.clone();
            for p in noisy.pixels_mut() {
                for c in 0..3 {
                    let d = rng.below(3) as i32 - 1;
                    p.0[c] = (p.0[c] as i32 + d).clamp(0, 255) as u8;
                }
            }
            assert!(passes(&noisy, g), "{name}: ±1 level of noise must pass");
            assert!(!passes(&shifted(g, 2), g), "{name}: a 2-pixel shift passes");
            assert!(!passes(&erased(g), g), "{name}: an erased object passes");
            // a uniform +2 levels: no pixel differs past the threshold, the mean sees it
            let bright = brighter(g, 2);
            assert_eq!(
                counted(&bright, g),
                0,
                "{name}: +2 levels moved a pixel count"
            );
            assert!(
                !passes(&bright, g),
                "{name}: a uniform +2-level shift passes"
            );
        }
        // turned by 1°: the point lights' soft picture moves no pixel past the threshold
        // either (measured: 0 of 9 allowed, mean 1.44); the mean limit rejects it
        let lights = &goldens.iter().find(|(n, _)| n == "point-lights").unwrap().1;
        let turned = rotated(lights, 1.0);
        assert!(
            counted(&turned, lights) <= Tolerance::default().max_pixels(160 * 120),
            "the rotation is visible to the pixel count alone"
        );
        assert!(!passes(&turned, lights), "point-lights turned by 1° passes");
        let get = |n: &str| &goldens.iter().find(|(name, _)| name == n).unwrap().1;
        for (a, b) in [
            ("points-alpha", "points-additive"),
            ("plane-trilinear", "plane-anisotropic"),
            ("plane-nearest", "plane-bilinear"),
        ] {
            assert!(!passes(get(a), get(b)), "{a} passes as {b}");
        }
    }
}
