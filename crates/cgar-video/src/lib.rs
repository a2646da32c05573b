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
//! - [`Y4mReader`] and [`Y4mWriter`]: YUV4MPEG2 files, the format Chromium's fake camera
//!   plays and ffmpeg writes with `-f yuv4mpegpipe`.

#![warn(missing_docs)]

mod error;
mod pixel;
mod synthetic;
mod y4m;

pub use error::{Result, VideoError};
pub use pixel::{Frame, PixelFormat};
pub use synthetic::{SyntheticCamera, SyntheticParams};
pub use y4m::{Y4mColorSpace, Y4mHeader, Y4mReader, Y4mWriter};

/// A source of video frames, read one after another.
///
/// The frame borrows the source's own buffer, so the next call may overwrite it: convert (or
/// copy) what you keep before asking for the next one.
pub trait FrameSource {
    /// The next frame, `Ok(None)` at the end of the stream (a camera never ends).
    fn next_frame(&mut self) -> Result<Option<Frame<'_>>>;
}
