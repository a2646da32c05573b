//! The cgar desktop app: the lecture as live scenes (eframe + egui on wgpu).
//!
//! ```text
//! cargo run --release                                   # opens the app
//! cargo run --release -- --list-scenes                  # prints the scene names, one per line
//! cargo run --release -- --scene ik                     # opens the app on one scene
//! cargo run --release -- --scene cloth --frames 30 --screenshot cloth.png   # then exits
//! cargo run --release -- --scene particles --bench-frames 300   # prints frame-time statistics
//! tools/web.sh build && tools/web.sh serve                # the same app as a web page
//! ```

mod app;
mod error;
mod gfx;
#[cfg(not(target_arch = "wasm32"))]
mod native;
#[cfg(target_arch = "wasm32")]
mod page;
mod scenes;
mod view3d;
#[cfg(target_arch = "wasm32")]
mod web;

#[cfg(not(target_arch = "wasm32"))]
fn main() -> std::process::ExitCode {
    native::main()
}

/// In the browser `main` runs when the module is instantiated; it starts the app on the
/// page's canvas and returns (the app runs on the browser's event loop).
#[cfg(target_arch = "wasm32")]
fn main() {
    web::start();
}
