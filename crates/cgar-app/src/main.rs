//! The `cgar-app` binary: the desktop window or, built for wasm32, the web page's start. All
//! of the app lives in the library (`cgar_app`).

#[cfg(not(target_arch = "wasm32"))]
fn main() -> std::process::ExitCode {
    cgar_app::native::main()
}

/// In the browser `main` runs when the module is instantiated; it starts the app on the
/// page's canvas and returns (the app runs on the browser's event loop).
#[cfg(target_arch = "wasm32")]
fn main() {
    cgar_app::web::start();
}
