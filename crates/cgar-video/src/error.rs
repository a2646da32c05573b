//! The one error type of `cgar-video`.

use thiserror::Error;

/// Everything that can go wrong reading frames.
#[derive(Debug, Error)]
pub enum VideoError {
    /// The file or stream could not be read (or written).
    #[error("{what}: {source}")]
    Io {
        /// What was being read: a path, or "video stream".
        what: String,
        /// The I/O error.
        #[source]
        source: std::io::Error,
    },
    /// A YUV4MPEG2 stream header that is missing or malformed.
    #[error("not a usable YUV4MPEG2 file: {0}")]
    Header(String),
    /// A frame whose header or data is cut short or malformed.
    #[error("frame {frame}: {problem}")]
    Frame {
        /// The frame's index, from 0.
        frame: u64,
        /// What is wrong with it.
        problem: String,
    },
    /// Pixel data whose length does not match its format and size.
    #[error("{format:?} frame of {width}×{height} needs {expected} bytes, got {found}")]
    Layout {
        /// The pixel format.
        format: crate::PixelFormat,
        /// Width in pixels.
        width: u32,
        /// Height in pixels.
        height: u32,
        /// The bytes that format needs.
        expected: usize,
        /// The bytes given.
        found: usize,
    },
    /// A compressed (MJPEG) frame that does not decode.
    #[cfg(feature = "mjpeg")]
    #[error("MJPEG frame does not decode: {0}")]
    Jpeg(#[from] zune_jpeg::errors::DecodeErrors),
    /// MJPEG frames without the `mjpeg` feature.
    #[error("MJPEG frames need cgar-video's `mjpeg` feature")]
    MjpegDisabled,
    /// Settings of a frame source that cannot work.
    #[error("invalid frame source settings: {0}")]
    Settings(String),
    /// No camera can be used: none is connected, it is busy, or the page may not use one.
    #[error("no camera: {0}")]
    NoCamera(String),
    /// The user or the browser refused the camera permission.
    #[error("camera refused: {0}")]
    CameraDenied(String),
    /// The camera was opened but reading it failed.
    #[error("camera: {0}")]
    Camera(String),
    /// A frame source's own machinery failed (a renderer, a device).
    #[error("{what}: {source}")]
    Backend {
        /// What was being done.
        what: String,
        /// The source's error.
        #[source]
        source: Box<dyn std::error::Error + Send + Sync>,
    },
    /// A grey image the frame could not become.
    #[error(transparent)]
    Math(#[from] cgar_math::MathError),
}

/// Shorthand for `Result<T, VideoError>`.
pub type Result<T, E = VideoError> = std::result::Result<T, E>;
