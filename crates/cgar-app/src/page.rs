//! The page's side of the browser build (wasm32), below the app: what the app and its scenes
//! tell the page and take from it — the file input (File → Open and the test's
//! `setInputFiles`), the "Print a marker" button (`#cgar-print-marker`, shown on the live AR
//! scene) and downloads, the ready signal (`document.title = "cgar — NAME"` once the scene's
//! first frame is painted), `console.log` lines, and on `<body>` `data-cgar-adapter` (the
//! backend and adapter in use), `data-cgar-model` after a model load, `data-cgar-camera` (the
//! camera's state), `data-cgar-track-ms` (tracking time per camera frame), `data-cgar-verdict`
//! (the last exercise check, as JSON) and
//! `data-cgar-scenes` (the registry's names, which the browser check opens one by one). It
//! knows nothing of the app; [`crate::web`] starts the app and wires these up.

use std::cell::RefCell;

use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;

/// One choice of the file input: each file's name and bytes.
pub type Picked = Vec<(String, Vec<u8>)>;

thread_local! {
    /// What the page's file input read, one group per choice (a model with its MTL,
    /// textures or buffers), waiting for the next frame.
    static OPENED: RefCell<Vec<Picked>> = const { RefCell::new(Vec::new()) };
    /// egui's context, to ask for that frame (a still scene draws none of its own).
    static CONTEXT: RefCell<Option<egui::Context>> = const { RefCell::new(None) };
}

/// The page's document.
pub fn document() -> Option<web_sys::Document> {
    web_sys::window()?.document()
}

/// Reads whatever the page's `<input type="file" id="cgar-file" multiple>` is given into
/// [`OPENED`], the files of one choice together.
pub fn watch_file_input() {
    let Some(input) = document()
        .and_then(|d| d.get_element_by_id("cgar-file"))
        .and_then(|e| e.dyn_into::<web_sys::HtmlInputElement>().ok())
    else {
        return;
    };
    let reader = input.clone();
    let on_change = Closure::<dyn FnMut()>::new(move || {
        let Some(list) = reader.files() else {
            return;
        };
        let files: Vec<web_sys::File> = (0..list.length()).filter_map(|i| list.get(i)).collect();
        if files.is_empty() {
            return;
        }
        reader.set_value(""); // so that choosing the same files again is a change too
        wasm_bindgen_futures::spawn_local(async move {
            let mut group = Vec::new();
            for file in files {
                let name = file.name();
                match wasm_bindgen_futures::JsFuture::from(file.array_buffer()).await {
                    Ok(buffer) => group.push((name, js_sys::Uint8Array::new(&buffer).to_vec())),
                    Err(e) => {
                        log::error!("cannot read {name}: {e:?}");
                        return;
                    }
                }
            }
            OPENED.with(|o| o.borrow_mut().push(group));
            CONTEXT.with(|c| {
                if let Some(ctx) = c.borrow().as_ref() {
                    ctx.request_repaint();
                }
            });
        });
    });
    input.set_onchange(Some(on_change.as_ref().unchecked_ref()));
    on_change.forget(); // lives as long as the page
}

/// The groups of files read since the last call.
pub fn take_opened_files() -> Vec<Picked> {
    OPENED.with(|o| std::mem::take(&mut *o.borrow_mut()))
}

/// File → Open in the browser: the page's file picker.
pub fn pick_file() {
    if let Some(input) = document()
        .and_then(|d| d.get_element_by_id("cgar-file"))
        .and_then(|e| e.dyn_into::<web_sys::HtmlElement>().ok())
    {
        input.click();
    }
}

/// Called every frame: once the scene's first frame has been painted (the second `ui` call
/// begins after it), the title says so; the URL follows the scene and its preset.
pub fn frame_done(frame: u64, scene: &str, preset: Option<&str>) {
    follow_url(scene, preset);
    thread_local! {
        static SHOWN: RefCell<String> = const { RefCell::new(String::new()) };
    }
    SHOWN.with(|shown| {
        if *shown.borrow() != scene {
            show_print_button(scene);
            *shown.borrow_mut() = scene.to_string();
        }
    });
    if frame == 2
        && let Some(d) = document()
    {
        d.set_title(&format!("cgar — {scene}"));
    }
}

/// Keeps `?scene=` and `&preset=` equal to what is shown (`history.replaceState`, every other
/// parameter kept), so a copied link reopens the same view; writes only on a change.
fn follow_url(scene: &str, preset: Option<&str>) {
    thread_local! {
        static WRITTEN: RefCell<(String, Option<String>)> = const { RefCell::new((String::new(), None)) };
    }
    let state = (scene.to_string(), preset.map(str::to_string));
    if WRITTEN.with(|w| *w.borrow() == state) {
        return;
    }
    let Some(window) = web_sys::window() else {
        return;
    };
    let Ok(url) = web_sys::Url::new(&window.location().href().unwrap_or_default()) else {
        return;
    };
    let params = url.search_params();
    params.set("scene", scene);
    match preset {
        Some(id) => params.set("preset", id),
        None => params.delete("preset"),
    }
    url.set_search(&String::from(params.to_string()));
    if let Ok(history) = window.history()
        && history
            .replace_state_with_url(&JsValue::NULL, "", Some(&url.href()))
            .is_ok()
    {
        WRITTEN.with(|w| *w.borrow_mut() = state);
    }
}

/// A file beside the page: fetched on the first call (its bytes come back on a later call:
/// [`AppError::Pending`] until then, the next frame asked for when it arrives); a failed fetch
/// is an error naming the file.
pub fn fetched(name: &str) -> Result<Vec<u8>, crate::error::AppError> {
    use crate::error::AppError;
    /// Per file: `None` while in flight, then its bytes or the failure.
    type Fetches = std::collections::BTreeMap<String, Option<Result<Vec<u8>, String>>>;
    thread_local! {
        static FETCHES: RefCell<Fetches> = const { RefCell::new(std::collections::BTreeMap::new()) };
    }
    let state = FETCHES.with(|f| f.borrow().get(name).cloned());
    match state {
        Some(Some(Ok(bytes))) => return Ok(bytes),
        Some(Some(Err(e))) => return Err(AppError::Platform(format!("{name}: {e}"))),
        Some(None) => {}
        None => {
            FETCHES.with(|f| f.borrow_mut().insert(name.to_string(), None));
            let key = name.to_string();
            wasm_bindgen_futures::spawn_local(async move {
                let result = fetch_bytes(&key).await.map_err(|e| format!("{e:?}"));
                FETCHES.with(|f| f.borrow_mut().insert(key, Some(result)));
                CONTEXT.with(|c| {
                    if let Some(ctx) = c.borrow().as_ref() {
                        ctx.request_repaint();
                    }
                });
            });
        }
    }
    Err(AppError::Pending(format!("loading {name}…")))
}

async fn fetch_bytes(name: &str) -> Result<Vec<u8>, JsValue> {
    let window = web_sys::window().ok_or("no window")?;
    let response: web_sys::Response =
        wasm_bindgen_futures::JsFuture::from(window.fetch_with_str(name))
            .await?
            .dyn_into()?;
    if !response.ok() {
        return Err(format!("HTTP {}", response.status()).into());
    }
    let buffer = wasm_bindgen_futures::JsFuture::from(response.array_buffer()?).await?;
    Ok(js_sys::Uint8Array::new(&buffer).to_vec())
}

/// After a model load: `<body data-cgar-model="opened NAME">` or `"could not open NAME: …"`.
pub fn model_message(message: &str) {
    set_body_data("cgarModel", message);
}

/// `<body data-KEY="value">`: what the page's tests read (the adapter, a model load).
pub fn set_body_data(key: &str, value: &str) {
    if let Some(body) = document().and_then(|d| d.body()) {
        let _ = body.dataset().set(key, value);
    }
}

thread_local! {
    /// The page's "Print a marker" button was pressed.
    static PRINT_REQUESTED: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// `console.log(line)` itself, with no logger prefix (the page's `&log=track` lines).
pub fn console_log(line: &str) {
    web_sys::console::log_1(&JsValue::from_str(line));
}

/// The camera's state for the page and its tests: `<body data-cgar-camera="…">`
/// (`starting`, then `playing W×H`, or why there is none); a failure is also a console
/// warning (not an error: the page goes on with the synthetic camera).
pub fn camera_message(message: &str) {
    if message != "starting" && !message.starts_with("playing") {
        log::warn!("{message}");
    }
    set_body_data("cgarCamera", message);
}

/// The live AR scene's detection + pose time per camera frame: `<body
/// data-cgar-track-ms="MEDIAN over N frames">` (ms; the page's clock is coarse, 0.1 ms).
pub fn track_timing(median_ms: f64, frames: usize) {
    set_body_data(
        "cgarTrackMs",
        &format!("{median_ms:.2} over {frames} frames"),
    );
}

/// Offers `bytes` as a file download named `name`.
pub fn download(name: &str, bytes: &[u8], mime: &str) {
    let offered = (|| -> Result<(), JsValue> {
        let array = js_sys::Uint8Array::from(bytes);
        let parts = js_sys::Array::of1(&array);
        let options = web_sys::BlobPropertyBag::new();
        options.set_type(mime);
        let blob = web_sys::Blob::new_with_u8_array_sequence_and_options(&parts, &options)?;
        let url = web_sys::Url::create_object_url_with_blob(&blob)?;
        let document = document().ok_or("no document")?;
        let a: web_sys::HtmlAnchorElement = document.create_element("a")?.unchecked_into();
        a.set_href(&url);
        a.set_download(name);
        a.click();
        web_sys::Url::revoke_object_url(&url)?;
        Ok(())
    })();
    if let Err(e) = offered {
        log::error!("cannot offer {name} for download: {e:?}");
    }
}

/// Whether the page's "Print a marker" button was pressed since the last call.
pub fn take_print_request() -> bool {
    PRINT_REQUESTED.with(|p| p.replace(false))
}

/// The page's `<button id="cgar-print-marker">`: pressed, it asks the live AR scene for a
/// sheet (the scene's marker id, dictionary and side); shown while that scene is open.
pub fn watch_print_button() {
    let Some(button) = document().and_then(|d| d.get_element_by_id("cgar-print-marker")) else {
        return;
    };
    let on_click = Closure::<dyn FnMut()>::new(move || {
        PRINT_REQUESTED.with(|p| p.set(true));
        CONTEXT.with(|c| {
            if let Some(ctx) = c.borrow().as_ref() {
                ctx.request_repaint();
            }
        });
    });
    let _ = button.add_event_listener_with_callback("click", on_click.as_ref().unchecked_ref());
    on_click.forget(); // lives as long as the page
}

/// Shows the print button only on the live AR scene.
fn show_print_button(scene: &str) {
    if let Some(button) = document()
        .and_then(|d| d.get_element_by_id("cgar-print-marker"))
        .and_then(|e| e.dyn_into::<web_sys::HtmlElement>().ok())
    {
        let display = if scene == "live-ar" { "block" } else { "none" };
        let _ = button.style().set_property("display", display);
    }
}

/// Keeps egui's context, so that page events (a file read, a button) can ask for a frame.
pub fn set_context(ctx: egui::Context) {
    CONTEXT.with(|c| *c.borrow_mut() = Some(ctx));
}
