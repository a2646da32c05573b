//! The scripted runs of the desktop app: draw N frames (`--frames`), take a screenshot
//! (`--screenshot`), or time the frames and print one JSON line of statistics
//! (`--bench-frames`). The shell calls [`Script::after_frame`] once per frame; nothing here
//! knows a scene.

use std::sync::Arc;
use std::sync::atomic::{AtomicI32, Ordering};
use std::sync::mpsc;

use web_time::Instant;

use crate::error::AppError;

/// How the app runs (the scripted modes are the desktop's: the browser runs interactively).
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum RunMode {
    /// Until the window is closed.
    Interactive,
    /// `frames` frames, then exit.
    Frames {
        /// Frames to draw.
        frames: u64,
    },
    /// `frames` frames, then a screenshot to `out`, then exit.
    Screenshot {
        /// Frames before the shot.
        frames: u64,
        /// PNG path.
        out: String,
    },
    /// `frames` frames as fast as possible, then frame-time statistics on stdout, then exit.
    Bench {
        /// Frames to time.
        frames: u64,
    },
}

/// Frames drawn before a bench run starts timing (lazy GPU resources, shader compilation).
const WARM_UP: u64 = 10;

/// A run mode and its bookkeeping.
pub struct Script {
    mode: RunMode,
    /// Set to a non-zero exit code on failure.
    status: Arc<AtomicI32>,
    frame: u64,
    frame_times: Vec<f64>,
    ui_times: Vec<f64>,
    last_frame: Option<Instant>,
    /// The screenshot (or, for a bench run, the report) has been asked for.
    finishing: bool,
    screenshot: Option<mpsc::Receiver<Arc<egui::ColorImage>>>,
    /// Readbacks and resident memory when the timed frames of a bench run began.
    bench_start: Option<(usize, f64)>,
    /// Resident memory half-way through a bench run.
    bench_mid_rss: Option<f64>,
}

impl Script {
    /// Whether the run is the user's own (not scripted): only then is stored state read or
    /// written.
    pub fn interactive(&self) -> bool {
        matches!(self.mode, RunMode::Interactive)
    }

    /// A run as `mode`; failures set `status` to 1.
    pub fn new(mode: RunMode, status: Arc<AtomicI32>) -> Self {
        Self {
            mode,
            status,
            frame: 0,
            frame_times: Vec::new(),
            ui_times: Vec::new(),
            last_frame: None,
            finishing: false,
            screenshot: None,
            bench_start: None,
            bench_mid_rss: None,
        }
    }

    /// Counts a new frame and the time since the last; returns its number (from 1).
    pub fn next_frame(&mut self) -> u64 {
        self.frame += 1;
        let now = Instant::now();
        if let Some(last) = self.last_frame {
            self.frame_times
                .push(now.duration_since(last).as_secs_f64() * 1e3);
        }
        self.last_frame = Some(now);
        self.frame
    }

    /// The milliseconds the whole UI of a frame took (scene update, panel, view).
    pub fn record_ui(&mut self, ms: f64) {
        self.ui_times.push(ms);
    }

    /// What the mode does after the frame counted by [`Self::next_frame`]: `scene` names the
    /// current scene in the report, `readbacks` is the renderer's readback count so far.
    pub fn after_frame(&mut self, ctx: &egui::Context, scene: &str, readbacks: usize) {
        let frame = self.frame;
        match self.mode.clone() {
            RunMode::Interactive => {}
            RunMode::Frames { frames } => {
                ctx.request_repaint();
                if frame >= frames {
                    ctx.send_viewport_cmd(egui::ViewportCommand::Close);
                }
            }
            RunMode::Screenshot { frames, out } => {
                ctx.request_repaint();
                if frame >= frames && !self.finishing {
                    self.finishing = true;
                    let (tx, rx) = mpsc::channel();
                    self.screenshot = Some(rx);
                    let c = ctx.clone();
                    ctx.request_screenshot(move |img| {
                        let _ = tx.send(img);
                        c.request_repaint();
                    });
                }
                let shot = self.screenshot.as_ref().and_then(|rx| rx.try_recv().ok());
                if let Some(img) = shot {
                    match save_screenshot(&img, &out) {
                        Ok(()) => println!("wrote {out} ({}×{})", img.size[0], img.size[1]),
                        Err(e) => {
                            eprintln!("screenshot failed: {e}");
                            self.status.store(1, Ordering::SeqCst);
                        }
                    }
                    ctx.send_viewport_cmd(egui::ViewportCommand::Close);
                }
                if frame > frames + 120 {
                    eprintln!("no screenshot arrived after {frame} frames");
                    self.status.store(1, Ordering::SeqCst);
                    ctx.send_viewport_cmd(egui::ViewportCommand::Close);
                }
            }
            RunMode::Bench { frames } => {
                ctx.request_repaint();
                if frame == WARM_UP {
                    self.bench_start = Some((readbacks, rss_mb()));
                }
                if frame == WARM_UP + frames / 2 {
                    self.bench_mid_rss = Some(rss_mb());
                }
                if frame >= frames + WARM_UP && !self.finishing {
                    self.finishing = true;
                    let size = ctx.content_rect().size() * ctx.pixels_per_point();
                    println!("{}", self.bench_report(scene, [size.x, size.y], readbacks));
                    ctx.send_viewport_cmd(egui::ViewportCommand::Close);
                }
            }
        }
    }

    /// The statistics of a bench run as one JSON object: frame times after the warm-up
    /// (mean, median, 95th percentile in ms), the UI's median, readbacks during the timed
    /// frames and resident memory at the start, middle and end (MB).
    fn bench_report(&self, scene: &str, size: [f32; 2], readbacks: usize) -> serde_json::Value {
        let warm = WARM_UP as usize;
        let t = sorted(self.frame_times.iter().skip(warm).copied().collect());
        let u = sorted(self.ui_times.iter().skip(warm).copied().collect());
        let mean = t.iter().sum::<f64>() / t.len().max(1) as f64;
        let median = quantile(&t, 0.5);
        let (readbacks_start, rss_start) = self.bench_start.unwrap_or((0, 0.0));
        serde_json::json!({
            "scene": scene,
            "frames": t.len(),
            "width": size[0].round() as u32,
            "height": size[1].round() as u32,
            "mean_ms": round2(mean),
            "median_ms": round2(median),
            "p95_ms": round2(quantile(&t, 0.95)),
            "fps_median": (10.0 * 1000.0 / median.max(1e-9)).round() / 10.0,
            "ui_median_ms": round2(quantile(&u, 0.5)),
            "readbacks": readbacks - readbacks_start,
            "rss_mb_start": (rss_start * 10.0).round() / 10.0,
            "rss_mb_mid": (self.bench_mid_rss.unwrap_or(0.0) * 10.0).round() / 10.0,
            "rss_mb_end": (rss_mb() * 10.0).round() / 10.0,
        })
    }
}

fn sorted(mut v: Vec<f64>) -> Vec<f64> {
    v.sort_by(f64::total_cmp);
    v
}

/// The value at fraction `p` of sorted `v` (nearest rank; 0 when empty).
fn quantile(v: &[f64], p: f64) -> f64 {
    let n = v.len().max(1);
    v.get(((n - 1) as f64 * p).round() as usize)
        .copied()
        .unwrap_or(0.0)
}

fn round2(x: f64) -> f64 {
    (x * 100.0).round() / 100.0
}

/// Saves egui's screenshot as a PNG; a view that drew nothing (or only its panels) is a
/// failure.
/// A screenshot as an image.
fn rgba_image(img: &egui::ColorImage) -> Result<image::RgbaImage, AppError> {
    let [w, h] = img.size;
    let bytes: Vec<u8> = img.pixels.iter().flat_map(|c| c.to_array()).collect();
    image::RgbaImage::from_raw(w as u32, h as u32, bytes).ok_or(AppError::Platform(
        "the screenshot's buffer has the wrong size".into(),
    ))
}

/// A screenshot encoded as PNG.
pub fn png_bytes(img: &egui::ColorImage) -> Result<Vec<u8>, AppError> {
    let i = rgba_image(img)?;
    let mut png = Vec::new();
    i.write_to(&mut std::io::Cursor::new(&mut png), image::ImageFormat::Png)
        .map_err(|e| AppError::Write {
            what: "the screenshot (PNG)".into(),
            source: Arc::new(e),
        })?;
    Ok(png)
}

fn save_screenshot(img: &egui::ColorImage, out: &str) -> Result<(), AppError> {
    let i = rgba_image(img)?;
    i.save(out).map_err(|e| AppError::Write {
        what: out.to_string(),
        source: Arc::new(e),
    })?;
    let s = view_spread(&i);
    if s < 8.0 {
        return Err(AppError::Gpu(format!(
            "{out} is blank (grey-level spread {s:.1}): the view drew nothing"
        )));
    }
    Ok(())
}

/// Grey-level standard deviation of the central region (the scene's view, without the side
/// panels): near 0 when the view is blank.
pub fn view_spread(img: &image::RgbaImage) -> f64 {
    let (w, h) = img.dimensions();
    let (x0, x1, y0, y1) = (w / 5, w * 3 / 4, h / 8, h * 7 / 8);
    let mut lum = Vec::new();
    for y in y0..y1 {
        for x in x0..x1 {
            let p = img.get_pixel(x, y).0;
            lum.push(p[0] as f64 + p[1] as f64 + p[2] as f64);
        }
    }
    let n = lum.len().max(1) as f64;
    let mean = lum.iter().sum::<f64>() / n;
    (lum.iter().map(|l| (l - mean) * (l - mean)).sum::<f64>() / n).sqrt()
}

/// The resident memory of this process in MB (Linux: /proc/self/statm; 0 elsewhere).
fn rss_mb() -> f64 {
    let pages = std::fs::read_to_string("/proc/self/statm")
        .ok()
        .and_then(|s| s.split_whitespace().nth(1)?.parse::<f64>().ok())
        .unwrap_or(0.0);
    pages * 4096.0 / 1e6
}

#[cfg(test)]
mod tests {
    use super::*;

    /// File → Save screenshot's bytes are a PNG of the window's size and pixels.
    #[test]
    fn a_screenshot_encodes_as_the_same_png() {
        let mut img = egui::ColorImage::new([3, 2], vec![egui::Color32::BLACK; 6]);
        img.pixels[4] = egui::Color32::from_rgb(200, 10, 30);
        let back = image::load_from_memory(&png_bytes(&img).unwrap())
            .unwrap()
            .to_rgba8();
        assert_eq!(back.dimensions(), (3, 2));
        assert_eq!(back.get_pixel(1, 1).0, [200, 10, 30, 255]);
        assert_eq!(back.get_pixel(0, 0).0, [0, 0, 0, 255]);
    }

    /// The report's statistics by hand: 10 warm-up frames are skipped, then frame times
    /// 1, 2, …, 20 ms: mean 10.5, median (nearest rank of 19·0.5 = 9.5 → index 10) 11,
    /// p95 (index 18) 19.
    #[test]
    fn the_bench_report_skips_the_warm_up_and_takes_nearest_ranks() {
        let mut s = Script::new(RunMode::Bench { frames: 20 }, Arc::new(AtomicI32::new(0)));
        s.frame_times = (0..10)
            .map(|_| 500.0)
            .chain((1..=20).map(f64::from))
            .collect();
        s.ui_times = (0..10)
            .map(|_| 500.0)
            .chain((1..=20).map(|x| f64::from(x) / 10.0))
            .collect();
        s.bench_start = Some((3, 0.0));
        let r = s.bench_report("vectors", [1280.0, 720.0], 3);
        assert_eq!(r["scene"], "vectors");
        assert_eq!(r["frames"], 20);
        assert_eq!(
            (r["width"].clone(), r["height"].clone()),
            (1280.into(), 720.into())
        );
        assert_eq!(r["mean_ms"], 10.5);
        assert_eq!(r["median_ms"], 11.0);
        assert_eq!(r["p95_ms"], 19.0);
        assert_eq!(r["fps_median"], 90.9);
        assert_eq!(r["ui_median_ms"], 1.1);
        assert_eq!(r["readbacks"], 0);
        // one line of JSON that the bench scripts read back
        let line = r.to_string();
        assert!(!line.contains('\n'));
        let back: serde_json::Value = serde_json::from_str(&line).unwrap();
        assert_eq!(back, r);
    }

    #[test]
    fn a_blank_view_has_no_spread_and_a_drawn_one_has() {
        let blank = image::RgbaImage::from_pixel(100, 80, image::Rgba([40, 40, 40, 255]));
        assert_eq!(view_spread(&blank), 0.0);
        let mut drawn = blank.clone();
        for x in 20..75 {
            for y in 10..70 {
                if (x / 5 + y / 5) % 2 == 0 {
                    drawn.put_pixel(x, y, image::Rgba([220, 220, 220, 255]));
                }
            }
        }
        assert!(view_spread(&drawn) > 100.0);
    }
}
