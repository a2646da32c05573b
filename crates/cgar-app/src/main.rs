//! The cgar desktop app: the lecture as live scenes (eframe + egui on wgpu).
//!
//! ```text
//! cargo run --release                                   # opens the app
//! cargo run --release -- --list-scenes                  # prints the scene names, one per line
//! cargo run --release -- --scene ik                     # opens the app on one scene
//! cargo run --release -- --scene cloth --frames 30 --screenshot cloth.png   # then exits
//! cargo run --release -- --scene particles --bench-frames 300   # prints frame-time statistics
//! ```

mod app;
mod gfx;
mod scenes;
mod view3d;

use app::{CgarApp, RunMode};

fn usage() -> &'static str {
    "usage: cgar-app [--list-scenes] [--scene NAME] [--frames N] [--screenshot OUT.png] \
     [--bench-frames N] [--size WxH]"
}

fn parse_args() -> Result<Option<(String, RunMode, [f32; 2])>, String> {
    let names: Vec<&str> = scenes::registry().iter().map(|s| s.name()).collect();
    let mut scene = names[0].to_string();
    let mut frames: Option<u64> = None;
    let mut screenshot: Option<String> = None;
    let mut bench: Option<u64> = None;
    let mut size = [1280.0, 720.0];
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut value = |flag: &str| {
            args.next()
                .ok_or_else(|| format!("{flag} needs a value; {}", usage()))
        };
        match a.as_str() {
            "--list-scenes" => {
                for name in &names {
                    println!("{name}");
                }
                return Ok(None);
            }
            "--scene" => {
                let name = value("--scene")?;
                if !names.contains(&name.as_str()) {
                    return Err(format!(
                        "unknown scene {name:?}; the scenes are {}",
                        names.join(", ")
                    ));
                }
                scene = name;
            }
            "--frames" => {
                frames = Some(
                    value("--frames")?
                        .parse()
                        .map_err(|e| format!("--frames: {e}"))?,
                )
            }
            "--screenshot" => screenshot = Some(value("--screenshot")?),
            "--bench-frames" => {
                bench = Some(
                    value("--bench-frames")?
                        .parse()
                        .map_err(|e| format!("--bench-frames: {e}"))?,
                )
            }
            "--size" => {
                let v = value("--size")?;
                let (w, h) = v.split_once('x').ok_or(format!("--size WxH, got {v:?}"))?;
                size = [
                    w.parse().map_err(|e| format!("--size: {e}"))?,
                    h.parse().map_err(|e| format!("--size: {e}"))?,
                ];
            }
            "-h" | "--help" => {
                println!("{}", usage());
                return Ok(None);
            }
            other => return Err(format!("unknown argument {other:?}; {}", usage())),
        }
    }
    let mode = match (bench, screenshot, frames) {
        (Some(n), _, _) => RunMode::Bench { frames: n.max(2) },
        (None, Some(out), n) => RunMode::Screenshot {
            frames: n.unwrap_or(10).max(2),
            out,
        },
        (None, None, Some(n)) => RunMode::Frames { frames: n },
        (None, None, None) => RunMode::Interactive,
    };
    Ok(Some((scene, mode, size)))
}

fn main() -> std::process::ExitCode {
    let (scene, mode, size) = match parse_args() {
        Ok(Some(x)) => x,
        Ok(None) => return std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("{e}");
            return std::process::ExitCode::from(2);
        }
    };
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_inner_size(size)
            .with_title("cgar")
            .with_drag_and_drop(true),
        // dithering costs lavapipe a noise function per pixel of every panel
        dithering: false,
        // scripted runs measure the app, not the display's refresh
        wgpu_options: eframe::egui_wgpu::WgpuConfiguration {
            surface: eframe::egui_wgpu::SurfaceConfig {
                present_mode: if matches!(mode, RunMode::Interactive) {
                    eframe::wgpu::PresentMode::AutoVsync
                } else {
                    eframe::wgpu::PresentMode::AutoNoVsync
                },
                desired_maximum_frame_latency: Some(2),
            },
            ..Default::default()
        },
        ..Default::default()
    };
    let status = std::sync::Arc::new(std::sync::atomic::AtomicI32::new(0));
    let app_status = status.clone();
    match eframe::run_native(
        "cgar",
        options,
        Box::new(move |cc| {
            Ok(Box::new(
                CgarApp::new(cc.wgpu_render_state.as_ref(), &scene, mode, app_status).in_window(),
            ))
        }),
    ) {
        Ok(()) => match status.load(std::sync::atomic::Ordering::SeqCst) {
            0 => std::process::ExitCode::SUCCESS,
            _ => std::process::ExitCode::FAILURE,
        },
        Err(e) => {
            eprintln!("cgar could not open a window: {e}");
            eprintln!("(headless? run it under Xvfb: xvfb-run -a cargo run --release)");
            std::process::ExitCode::FAILURE
        }
    }
}
