//! The browser's camera (wasm32): `navigator.mediaDevices.getUserMedia({video: true})` into a
//! `<video>` element that is never added to the page, each new camera frame drawn onto a
//! canvas of the frame's own size and read back as RGBA.
//!
//! The stream is asked for without width or height constraints, so frames arrive at the
//! camera's own size and intrinsics given for the camera apply as they are. A frame is new
//! when the video element's `requestVideoFrameCallback` says so (Chromium, Safari; elsewhere
//! when the element's `currentTime` moves). The RGBA bytes are copied into one buffer that
//! lives as long as the camera, so reading a frame allocates nothing on the Rust side (the
//! canvas's `ImageData` is the browser's own).

use std::cell::RefCell;
use std::rc::Rc;

use wasm_bindgen::JsCast;
use wasm_bindgen::prelude::*;

use crate::error::{Result, VideoError};
use crate::{Frame, FrameSource, PixelFormat};

/// What the asynchronous start has come to.
enum State {
    /// Waiting for the user's permission or the device.
    Starting,
    /// Playing into `video`.
    Playing(web_sys::HtmlVideoElement),
    /// The camera could not be opened.
    Failed(VideoError),
}

/// Shared between the camera and the callbacks the browser calls.
struct Shared {
    state: State,
    /// A frame arrived since the last read.
    new_frame: bool,
    /// `requestVideoFrameCallback`'s callback, kept alive while it is registered.
    on_frame: Option<Closure<dyn FnMut(JsValue, JsValue)>>,
}

/// The page's camera as a [`FrameSource`] of [`PixelFormat::Rgba8`] frames.
///
/// [`BrowserCamera::open`] returns at once; frames come when the user has allowed the camera
/// and the stream plays. Until then, and between camera frames, [`FrameSource::next_frame`]
/// gives `Ok(None)` (a camera never ends); once the browser refuses, it gives the reason as
/// [`VideoError::CameraDenied`] or [`VideoError::NoCamera`].
pub struct BrowserCamera {
    shared: Rc<RefCell<Shared>>,
    canvas: Option<(
        web_sys::HtmlCanvasElement,
        web_sys::CanvasRenderingContext2d,
    )>,
    rgba: Vec<u8>,
    last_time: f64,
    index: u64,
}

impl BrowserCamera {
    /// Asks the browser for a camera (the permission prompt appears now).
    pub fn open() -> Self {
        let shared = Rc::new(RefCell::new(Shared {
            state: State::Starting,
            new_frame: false,
            on_frame: None,
        }));
        let task = shared.clone();
        wasm_bindgen_futures::spawn_local(async move {
            let state = match start().await {
                Ok(video) => {
                    watch_frames(&task, &video);
                    State::Playing(video)
                }
                Err(e) => State::Failed(e),
            };
            task.borrow_mut().state = state;
        });
        Self {
            shared,
            canvas: None,
            rgba: Vec::new(),
            last_time: -1.0,
            index: 0,
        }
    }

    /// Whether the camera is still starting (no answer from the user or the device yet).
    pub fn is_starting(&self) -> bool {
        matches!(self.shared.borrow().state, State::Starting)
    }

    /// The frame size while the camera plays.
    pub fn size(&self) -> Option<(u32, u32)> {
        match &self.shared.borrow().state {
            State::Playing(v) if v.video_width() > 0 => Some((v.video_width(), v.video_height())),
            _ => None,
        }
    }

    /// Draws the current video frame onto the canvas and copies its pixels into `rgba`.
    fn read(&mut self, video: &web_sys::HtmlVideoElement) -> Result<Option<(u32, u32)>> {
        let (w, h) = (video.video_width(), video.video_height());
        if w == 0 || h == 0 {
            return Ok(None);
        }
        let resized = match &self.canvas {
            Some((c, _)) => c.width() != w || c.height() != h,
            None => true,
        };
        if resized {
            self.canvas = Some(canvas(w, h)?);
        }
        let Some((_, ctx)) = &self.canvas else {
            return Ok(None);
        };
        ctx.draw_image_with_html_video_element(video, 0.0, 0.0)
            .map_err(|e| camera_error("drawing the camera frame", &e))?;
        let image = ctx
            .get_image_data(0.0, 0.0, w as f64, h as f64)
            .map_err(|e| camera_error("reading the camera frame", &e))?;
        // the ImageData's bytes as a typed-array view, copied straight into our buffer
        let data: js_sys::Uint8ClampedArray = js_sys::Reflect::get(&image, &"data".into())
            .map_err(|e| camera_error("reading the camera frame", &e))?
            .unchecked_into();
        let n = 4 * w as usize * h as usize;
        if data.length() as usize != n {
            return Err(VideoError::Camera(format!(
                "the camera frame has {} bytes, {n} expected for {w}×{h}",
                data.length()
            )));
        }
        self.rgba.resize(n, 0);
        data.copy_to(&mut self.rgba);
        Ok(Some((w, h)))
    }
}

impl FrameSource for BrowserCamera {
    fn next_frame(&mut self) -> Result<Option<Frame<'_>>> {
        let video = {
            let mut shared = self.shared.borrow_mut();
            let video = match &shared.state {
                State::Starting => return Ok(None),
                State::Failed(e) => return Err(e.clone_message()),
                State::Playing(v) => v.clone(),
            };
            let fresh = if shared.on_frame.is_some() {
                std::mem::take(&mut shared.new_frame)
            } else {
                // no requestVideoFrameCallback: a frame is new when the clock moved
                let t = video.current_time();
                let moved = t != self.last_time;
                self.last_time = t;
                moved && video.ready_state() >= 2
            };
            if !fresh {
                return Ok(None);
            }
            video
        };
        let Some((w, h)) = self.read(&video)? else {
            return Ok(None);
        };
        let index = self.index;
        self.index += 1;
        Frame::new(w, h, PixelFormat::Rgba8, &self.rgba, index).map(Some)
    }
}

impl Drop for BrowserCamera {
    fn drop(&mut self) {
        // stop the device (the browser's camera light goes off)
        if let State::Playing(video) = &self.shared.borrow().state
            && let Some(stream) = video.src_object()
        {
            for track in stream.get_tracks().iter() {
                if let Ok(track) = track.dyn_into::<web_sys::MediaStreamTrack>() {
                    track.stop();
                }
            }
        }
    }
}

impl VideoError {
    /// The same error again (the camera's failure is reported on every read).
    fn clone_message(&self) -> VideoError {
        match self {
            VideoError::NoCamera(m) => VideoError::NoCamera(m.clone()),
            VideoError::CameraDenied(m) => VideoError::CameraDenied(m.clone()),
            other => VideoError::Camera(other.to_string()),
        }
    }
}

/// getUserMedia, then a playing video element.
async fn start() -> Result<web_sys::HtmlVideoElement> {
    let window = web_sys::window().ok_or_else(|| VideoError::NoCamera("no window".into()))?;
    let devices = window.navigator().media_devices().map_err(|_| {
        VideoError::NoCamera(
            "this page cannot use cameras (navigator.mediaDevices is missing: the page must \
             come from https:// or localhost)"
                .into(),
        )
    })?;
    let constraints = web_sys::MediaStreamConstraints::new();
    // any camera, at its own size: no width or height constraints
    constraints.set_video_bool(true);
    let promise = devices
        .get_user_media_with_constraints(&constraints)
        .map_err(|e| refused(&e))?;
    let stream: web_sys::MediaStream = wasm_bindgen_futures::JsFuture::from(promise)
        .await
        .map_err(|e| refused(&e))?
        .unchecked_into();
    let document = window
        .document()
        .ok_or_else(|| VideoError::NoCamera("no document".into()))?;
    let video: web_sys::HtmlVideoElement = document
        .create_element("video")
        .map_err(|e| camera_error("creating a video element", &e))?
        .unchecked_into();
    video.set_muted(true);
    let _ = video.set_attribute("playsinline", "");
    video.set_src_object(Some(&stream));
    let playing = video
        .play()
        .map_err(|e| camera_error("playing the camera", &e))?;
    wasm_bindgen_futures::JsFuture::from(playing)
        .await
        .map_err(|e| camera_error("playing the camera", &e))?;
    Ok(video)
}

/// Registers `requestVideoFrameCallback` (again after every frame) where the browser has it.
fn watch_frames(shared: &Rc<RefCell<Shared>>, video: &web_sys::HtmlVideoElement) {
    let Ok(register) = js_sys::Reflect::get(video, &"requestVideoFrameCallback".into()) else {
        return;
    };
    let Ok(register) = register.dyn_into::<js_sys::Function>() else {
        return;
    };
    let weak = Rc::downgrade(shared);
    let element = video.clone();
    let again = register.clone();
    let on_frame = Closure::<dyn FnMut(JsValue, JsValue)>::new(move |_now, _meta| {
        let Some(shared) = weak.upgrade() else {
            return; // the camera is gone: do not register again
        };
        let mut s = shared.borrow_mut();
        s.new_frame = true;
        if let Some(cb) = &s.on_frame {
            let _ = again.call1(&element, cb.as_ref());
        }
    });
    let _ = register.call1(video, on_frame.as_ref());
    shared.borrow_mut().on_frame = Some(on_frame);
}

/// A canvas of the frame's size with a 2D context meant for reading back.
fn canvas(
    w: u32,
    h: u32,
) -> Result<(
    web_sys::HtmlCanvasElement,
    web_sys::CanvasRenderingContext2d,
)> {
    let document = web_sys::window()
        .and_then(|w| w.document())
        .ok_or_else(|| VideoError::Camera("no document".into()))?;
    let canvas: web_sys::HtmlCanvasElement = document
        .create_element("canvas")
        .map_err(|e| camera_error("creating a canvas", &e))?
        .unchecked_into();
    canvas.set_width(w);
    canvas.set_height(h);
    let options = js_sys::Object::new();
    let _ = js_sys::Reflect::set(&options, &"willReadFrequently".into(), &JsValue::TRUE);
    let ctx = canvas
        .get_context_with_context_options("2d", &options)
        .map_err(|e| camera_error("a 2D canvas", &e))?
        .ok_or_else(|| VideoError::Camera("the browser gives no 2D canvas".into()))?
        .unchecked_into();
    Ok((canvas, ctx))
}

/// getUserMedia's rejection as the error a user can act on.
fn refused(e: &JsValue) -> VideoError {
    let (name, message) = match e.dyn_ref::<web_sys::DomException>() {
        Some(d) => (d.name(), d.message()),
        None => (String::new(), format!("{e:?}")),
    };
    match name.as_str() {
        "NotAllowedError" | "SecurityError" => VideoError::CameraDenied(format!(
            "the camera permission was refused ({name}: {message})"
        )),
        "NotFoundError" | "OverconstrainedError" => {
            VideoError::NoCamera(format!("no camera was found ({name}: {message})"))
        }
        "NotReadableError" | "AbortError" => VideoError::NoCamera(format!(
            "the camera is in use or failed to start ({name}: {message})"
        )),
        _ => VideoError::Camera(format!("getUserMedia failed: {name} {message}")),
    }
}

fn camera_error(what: &str, e: &JsValue) -> VideoError {
    VideoError::Camera(format!("{what}: {e:?}"))
}
