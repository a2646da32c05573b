//! The AR loop on rendered frames: random views of a marker on a table are rendered, the
//! marker detected and the pose estimated; prints one JSON line of statistics and, with
//! `--out`, writes the augmented last frame.
//!
//! ```text
//! cargo run --release -p cgar-render --example ar -- [--views N (20)] [--noise SIGMA (0)]
//!     [--blur RADIUS (0)] [--seed S (2026)] [--out augmented.png]
//! ```
//!
//! Views: distance 0.3–2 m, tilt up to 60° from the table's normal, any azimuth and roll.

use std::error::Error;
use std::process::ExitCode;

use clap::Parser;

use cgar_math::random::SplitMix64;
use cgar_render::ar::{ArParams, ArScene};
use cgar_render::gpu::Gpu;
use cgar_render::renderer::Renderer;
use serde_json::json;

fn median(mut v: Vec<f64>) -> Option<f64> {
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied()
}

/// The AR loop on rendered frames; prints one JSON line of statistics.
#[derive(Debug, Parser)]
#[command(name = "ar", version)]
struct Cli {
    /// Random views to render and track (at least 1).
    #[arg(long, value_name = "N", default_value_t = 20, value_parser = clap::value_parser!(u64).range(1..=100_000))]
    views: u64,
    /// Gaussian pixel noise σ in grey levels (0–255 scale), at least 0.
    #[arg(long, value_name = "SIGMA", default_value_t = 0.0, value_parser = parse_noise)]
    noise: f64,
    /// Box-blur radius in pixels, 0..=64.
    #[arg(long, value_name = "RADIUS", default_value_t = 0, value_parser = clap::value_parser!(u32).range(0..=64))]
    blur: u32,
    /// Seed of the views and the noise.
    #[arg(long, value_name = "S", default_value_t = 2026)]
    seed: u64,
    /// Write the augmented last tracked frame to this PNG.
    #[arg(long, value_name = "augmented.png")]
    out: Option<String>,
}

fn parse_noise(s: &str) -> Result<f64, String> {
    match s.parse::<f64>() {
        Ok(x) if x.is_finite() && x >= 0.0 => Ok(x),
        _ => Err(format!("expected a finite σ ≥ 0, got {s:?}")),
    }
}

fn main() -> ExitCode {
    match run(&Cli::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run(cli: &Cli) -> Result<(), Box<dyn Error>> {
    let (views, noise, blur, seed) = (cli.views as usize, cli.noise, cli.blur, cli.seed);
    let gpu = Gpu::new()?;
    let renderer = Renderer::new(&gpu)?;
    let scene = ArScene::new(
        &gpu,
        ArParams {
            noise_sigma: noise,
            blur_radius: blur,
            seed,
            ..Default::default()
        },
    )?;
    let mut rng = SplitMix64::new(seed);
    let (mut found, mut corner_sq) = (0usize, 0.0);
    let (mut rot, mut trans, mut reproj) = (Vec::new(), Vec::new(), Vec::new());
    let mut last = None;
    // progress on stderr (stdout holds the one JSON line): a line rewritten in a terminal, a
    // line per tenth of the views in a log
    let terminal = std::io::IsTerminal::is_terminal(&std::io::stderr());
    let every = (views / 10).max(1);
    for k in 0..views {
        let truth = scene.random_view(&mut rng, (0.3, 2.0), 60f64.to_radians())?;
        let frame = scene.render_camera_frame(&gpu, &renderer, &truth)?;
        if let Ok(t) = scene.track(&frame) {
            let r = scene.report(&t, &truth)?;
            found += 1;
            corner_sq += r.corner_rms_px * r.corner_rms_px;
            rot.push(r.rotation_error_deg);
            trans.push(r.translation_error * 1e3);
            reproj.push(r.reprojection_rms);
            last = Some((frame, t.poses.best.pose));
        }
        let done = k + 1;
        if terminal {
            eprint!("\rview {done}/{views}, {found} detected");
            if done == views {
                eprintln!();
            }
        } else if done % every == 0 || done == views {
            eprintln!("view {done}/{views}, {found} detected");
        }
    }
    println!(
        "{}",
        json!({
            "adapter": gpu.describe(),
            "views": views,
            "detected": found,
            "corner_rms_px": (corner_sq / found.max(1) as f64).sqrt(),
            "rotation_error_deg_median": median(rot),
            "translation_error_mm_median": median(trans),
            "reprojection_rms_px_median": median(reproj),
        })
    );
    if let (Some(path), Some((frame, pose))) = (&cli.out, last) {
        scene
            .augment(&gpu, &renderer, &frame, &pose)?
            .save(path)
            .map_err(|e| format!("cannot write {path}: {e}"))?;
    }
    Ok(())
}
