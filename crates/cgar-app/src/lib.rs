//! # cgar-app — the lecture as live scenes (eframe + egui on wgpu)
//!
//! The app as a library, so that its scenes can be tested, benchmarked and mutation-tested
//! without a window; the `cgar-app` binary is [`native::main`] on the desktop and
//! `web::start` in the browser.
//!
//! - [`scenes`]: one file per scene of the lecture behind the [`scenes::Scene`] trait, each
//!   with its [`scenes::SceneInfo`]; [`scenes::registry`] lists them in menu order.
//! - [`app`]: the shell (scene list, panel, view, File menu, model loading);
//!   [`run_mode`]: the scripted runs (`--frames`, `--screenshot`, `--bench-frames`).
//! - [`gfx`] and [`view3d`]: the 3D views on eframe's own wgpu device.
//! - [`error`]: [`error::AppError`], what went wrong by cause; [`fonts`]: the cut UI fonts.
//! - `native` (desktop: the command line) and `page` + `web` (browser: the page's hooks and
//!   the start).
//!
//! ```text
//! cargo run --release                                   # opens the app
//! cargo run --release -- --list-scenes                  # prints the scene names, one per line
//! cargo run --release -- --scene ik                     # opens the app on one scene
//! cargo run --release -- --scene cloth --frames 30 --screenshot cloth.png   # then exits
//! cargo run --release -- --scene particles --bench-frames 300   # prints frame-time statistics
//! tools/web.sh build && tools/web.sh serve                # the same app as a web page
//! ```

#![warn(missing_docs)]

pub mod app;
pub mod error;
pub mod exercise_mode;
pub mod file_action;
#[cfg(not(target_arch = "wasm32"))]
pub mod file_dialog;
pub mod fonts;
pub mod gfx;
#[cfg(not(target_arch = "wasm32"))]
pub mod native;
#[cfg(target_arch = "wasm32")]
pub mod page;
pub mod run_mode;
pub mod scenes;
pub mod settings;
pub mod view3d;
#[cfg(target_arch = "wasm32")]
pub mod web;
