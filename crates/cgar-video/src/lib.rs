#![doc = include_str!("../README.md")]
//!
//! ## The pieces
//!
//! - [`FrameSource`]: anything that hands out frames one at a time (a video file, a camera,
//!   the renderer's synthetic camera), each a borrowed [`Frame`] in some [`PixelFormat`];
//! - [`Frame::to_gray`]: any pixel format into the detector's
//!   [`GrayImage`](cgar_math::tracking::GrayImage), reusing its buffer;
//! - [`SyntheticCamera`]: a marker on a table seen by a swaying camera, with the true pose of
//!   every frame, drawn on the CPU;
//! - [`track_line`]: the tracker's JSON line per frame (the `track` example, the web page's
//!   `cgar-track` log);
//! - [`Y4mReader`] and [`Y4mWriter`]: YUV4MPEG2 files, the format Chromium's fake camera
//!   plays and ffmpeg writes with `-f yuv4mpegpipe`.

#![warn(missing_docs)]

#[cfg(target_arch = "wasm32")]
mod browser;
#[cfg(all(feature = "camera", not(target_arch = "wasm32")))]
mod desktop;
mod error;
mod pixel;
mod synthetic;
mod track_line;
mod y4m;

#[cfg(target_arch = "wasm32")]
pub use browser::BrowserCamera;
#[cfg(all(feature = "camera", not(target_arch = "wasm32")))]
pub use desktop::DesktopCamera;
pub use error::{Result, VideoError};
pub use pixel::{Frame, PixelFormat};
pub use synthetic::{SyntheticCamera, SyntheticParams};
pub use track_line::{TrackedMarker, track_line};
pub use y4m::{Y4mColorSpace, Y4mHeader, Y4mReader, Y4mWriter};

/// A source of video frames, read one after another.
///
/// The frame borrows the source's own buffer, so the next call may overwrite it: convert (or
/// copy) what you keep before asking for the next one.
pub trait FrameSource {
    /// The next frame; `Ok(None)` when there is none: at the end of a file, or while a live
    /// source (a camera, which never ends) has no new frame yet.
    fn next_frame(&mut self) -> Result<Option<Frame<'_>>>;
}
