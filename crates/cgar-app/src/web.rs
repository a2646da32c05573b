//! The browser start (wasm32): the page's URL chooses the scene (`?scene=NAME`, with
//! `&preset=ID` a preset such as `lecture`) and the graphics API (`?backend=gl` forces WebGL2;
//! otherwise WebGPU with WebGL2 as the fallback), a scene reads its own parameters from the URL
//! (the live AR scene: `&dictionary=`, `&side=`, `&fx=&fy=&cx=&cy=`, `&log=track`), and
//! eframe's `WebRunner` runs the same [`CgarApp`] as the desktop on the page's canvas; the
//! page's hooks are [`crate::page`]'s.

use crate::error::AppError;
use std::sync::Arc;
use std::sync::atomic::AtomicI32;

use wasm_bindgen::JsCast;

use crate::app::CgarApp;
use crate::page::{document, set_body_data, set_context, watch_file_input, watch_print_button};
use crate::run_mode::RunMode;
use crate::scenes;

/// The value of `?key=…` in the page's URL.
fn url_parameter(key: &str) -> Option<String> {
    let search = web_sys::window()?.location().search().ok()?;
    web_sys::UrlSearchParams::new_with_str(&search)
        .ok()?
        .get(key)
}

/// Shows a start-up failure on the page (and in the console).
fn fail(message: &str) {
    log::error!("{message}");
    let Some(d) = document() else { return };
    if let Some(e) = d.get_element_by_id("cgar-error") {
        e.set_text_content(Some(message));
    }
    // the page's loading line would cover the message
    if let Some(e) = d.get_element_by_id("cgar-loading") {
        e.remove();
    }
}

/// Starts the app on `<canvas id="cgar-canvas">`.
pub fn start() {
    let _ = eframe::WebLogger::init(log::LevelFilter::Warn);
    let names: Vec<&str> = scenes::registry().iter().map(|s| s.info().name).collect();
    // the registry's names for the page's tests (tools/web-test/check.mjs opens every one)
    set_body_data("cgarScenes", &names.join(" "));
    // a preset or an exercise belongs to the scene named (or the first)
    let requested = ["scene", "preset", "exercise"]
        .iter()
        .any(|k| url_parameter(k).is_some());
    let scene = match url_parameter("scene") {
        None => names[0].to_string(),
        Some(s) if names.contains(&s.as_str()) => s,
        Some(s) => {
            fail(&format!(
                "unknown scene {s:?}; the scenes are {}",
                names.join(", ")
            ));
            return;
        }
    };
    let preset = url_parameter("preset");
    if let Some(id) = &preset {
        let registry = scenes::registry();
        let ids: Vec<&str> = registry
            .iter()
            .find(|s| s.info().name == scene)
            .map(|s| s.presets().iter().map(|p| p.id).collect())
            .unwrap_or_default();
        if !ids.contains(&id.as_str()) {
            fail(&format!(
                "scene {scene} has no preset {id:?}; its presets are {}",
                ids.join(", ")
            ));
            return;
        }
    }
    let mut options = eframe::WebOptions {
        // dithering costs a software rasteriser a noise function per pixel of every panel
        dithering: false,
        ..Default::default()
    };
    if url_parameter("backend").as_deref() == Some("gl")
        && let eframe::egui_wgpu::WgpuSetup::CreateNew(new) = &mut options.wgpu_options.wgpu_setup
    {
        new.instance_descriptor.backends = wgpu::Backends::GL;
    }
    let Some(canvas) = document()
        .and_then(|d| d.get_element_by_id("cgar-canvas"))
        .and_then(|e| e.dyn_into::<web_sys::HtmlCanvasElement>().ok())
    else {
        fail("the page has no <canvas id=\"cgar-canvas\">");
        return;
    };
    watch_file_input();
    watch_print_button();
    wasm_bindgen_futures::spawn_local(async move {
        let started = eframe::WebRunner::new()
            .start(
                canvas,
                options,
                Box::new(move |cc| {
                    set_context(cc.egui_ctx.clone());
                    crate::fonts::install(&cc.egui_ctx);
                    if let Some(rs) = cc.wgpu_render_state.as_ref() {
                        let info = rs.adapter.get_info();
                        set_body_data("cgarAdapter", &format!("{:?}: {}", info.backend, info.name));
                    }
                    let status = Arc::new(AtomicI32::new(0));
                    let mut app = CgarApp::new(
                        cc.wgpu_render_state.as_ref(),
                        &scene,
                        RunMode::Interactive,
                        status,
                    )
                    .with_storage(cc.storage, !requested);
                    if let Some(id) = &preset {
                        app.load_preset(id);
                    }
                    app.configure(&url_parameter)
                        .map_err(|e| AppError::within(format!("?scene={scene}"), e))?;
                    if let Some(id) = url_parameter("exercise") {
                        app.open_exercise(&id)
                            .map_err(|e| AppError::within(format!("?exercise={id}"), e))?;
                    }
                    Ok(Box::new(app.in_window()))
                }),
            )
            .await;
        if let Err(e) = started {
            fail(&format!("cgar could not start: {e:?}"));
        }
    });
}
