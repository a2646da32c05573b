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

use cgar_math::random::SplitMix64;
use cgar_render::ar::{ArScene, ArSettings};
use cgar_render::gpu::Gpu;
use cgar_render::renderer::Renderer;
use serde_json::json;

fn median(mut v: Vec<f64>) -> Option<f64> {
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied()
}

fn main() -> Result<(), Box<dyn Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let get = |flag: &str| {
        args.iter()
            .position(|a| a == flag)
            .and_then(|i| args.get(i + 1))
    };
    let views: usize = get("--views").map(|v| v.parse()).transpose()?.unwrap_or(20);
    let noise: f64 = get("--noise")
        .map(|v| v.parse())
        .transpose()?
        .unwrap_or(0.0);
    let blur: u32 = get("--blur").map(|v| v.parse()).transpose()?.unwrap_or(0);
    let seed: u64 = get("--seed")
        .map(|v| v.parse())
        .transpose()?
        .unwrap_or(2026);
    let gpu = Gpu::new()?;
    let renderer = Renderer::new(&gpu)?;
    let scene = ArScene::new(
        &gpu,
        ArSettings {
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
    for _ in 0..views {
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
    if let (Some(path), Some((frame, pose))) = (get("--out"), last) {
        scene.augment(&gpu, &renderer, &frame, &pose)?.save(path)?;
    }
    Ok(())
}
