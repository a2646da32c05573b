//! The desktop camera (feature `camera`): nokhwa (V4L2 on Linux, AVFoundation on macOS, Media
//! Foundation on Windows) on a capture thread of its own.
//!
//! The camera is asked for its own raw formats only — grey, YUYV, NV12 or MJPEG, at the
//! highest frame rate it offers — never nokhwa's RGB decode: each raw frame becomes the grey
//! image on the capture thread ([`Frame::to_gray`]: the luma plane copied, MJPEG decoded
//! straight to luma), into a slot that [`FrameSource::next_frame`] swaps with its own buffer,
//! so the UI never waits for the device and no frame allocates once the two buffers exist.

use std::sync::mpsc;
use std::sync::{Arc, Mutex};
use std::thread::JoinHandle;

use cgar_math::tracking::GrayImage;
use nokhwa::utils::{CameraIndex, FrameFormat, RequestedFormat, RequestedFormatType};

use crate::error::{Result, VideoError};
use crate::{Frame, FrameSource, PixelFormat};

/// The formats cgar reads without nokhwa's RGB conversion.
const RAW_FORMATS: &[FrameFormat] = &[
    FrameFormat::GRAY,
    FrameFormat::NV12,
    FrameFormat::YUYV,
    FrameFormat::MJPEG,
];

/// What the capture thread hands over.
struct Slot {
    gray: GrayImage,
    /// Frames captured so far; the slot holds frame `captured − 1`.
    captured: u64,
    /// A frame arrived that the reader has not taken.
    fresh: bool,
    /// The thread stopped on this error.
    error: Option<String>,
    /// The reader is gone: the thread stops.
    stop: bool,
}

/// A desktop camera as a [`FrameSource`] of [`PixelFormat::Gray8`] frames.
///
/// [`FrameSource::next_frame`] gives the newest frame the camera delivered since the last
/// call, or `Ok(None)` when none came (a camera never ends); a camera that fails while running
/// gives [`VideoError::Camera`].
pub struct DesktopCamera {
    slot: Arc<Mutex<Slot>>,
    gray: GrayImage,
    index: u64,
    size: (u32, u32),
    format: PixelFormat,
    thread: Option<JoinHandle<()>>,
}

impl DesktopCamera {
    /// Opens camera `index` (0 is the system's first) and starts capturing. No camera, or one
    /// that offers none of the raw formats, is [`VideoError::NoCamera`] with the platform's
    /// reason; a refused permission (macOS) is [`VideoError::CameraDenied`].
    pub fn open(index: u32) -> Result<Self> {
        let slot = Arc::new(Mutex::new(Slot {
            gray: blank(),
            captured: 0,
            fresh: false,
            error: None,
            stop: false,
        }));
        let (opened, answer) = mpsc::channel();
        let shared = slot.clone();
        // nokhwa's camera is not Send on every platform: it lives and dies on this thread
        let thread = std::thread::Builder::new()
            .name(format!("cgar camera {index}"))
            .spawn(move || capture(index, shared, opened))
            .map_err(|source| VideoError::Io {
                what: "camera thread".into(),
                source,
            })?;
        match answer.recv() {
            Ok(Ok((size, format))) => Ok(Self {
                slot,
                gray: blank(),
                index: 0,
                size,
                format,
                thread: Some(thread),
            }),
            Ok(Err(e)) => {
                let _ = thread.join();
                Err(e)
            }
            Err(_) => Err(VideoError::Camera(
                "the camera thread ended at start".into(),
            )),
        }
    }

    /// The frame size the camera delivers.
    pub fn size(&self) -> Option<(u32, u32)> {
        Some(self.size)
    }

    /// The camera's raw pixel format.
    pub fn format(&self) -> PixelFormat {
        self.format
    }
}

impl FrameSource for DesktopCamera {
    fn next_frame(&mut self) -> Result<Option<Frame<'_>>> {
        {
            let mut slot = self
                .slot
                .lock()
                .map_err(|_| VideoError::Camera("the camera thread panicked".into()))?;
            if let Some(e) = &slot.error {
                return Err(VideoError::Camera(e.clone()));
            }
            if !slot.fresh {
                return Ok(None);
            }
            slot.fresh = false;
            std::mem::swap(&mut slot.gray, &mut self.gray);
        }
        let index = self.index;
        self.index += 1;
        Frame::new(
            self.gray.width,
            self.gray.height,
            PixelFormat::Gray8,
            &self.gray.data,
            index,
        )
        .map(Some)
    }
}

impl Drop for DesktopCamera {
    fn drop(&mut self) {
        if let Ok(mut slot) = self.slot.lock() {
            slot.stop = true;
        }
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

fn blank() -> GrayImage {
    GrayImage {
        width: 0,
        height: 0,
        data: Vec::new(),
    }
}

type Opened = Result<((u32, u32), PixelFormat)>;

/// The capture thread: opens the camera, answers once, then converts frames into the slot.
fn capture(index: u32, slot: Arc<Mutex<Slot>>, opened: mpsc::Sender<Opened>) {
    #[cfg(target_os = "macos")]
    nokhwa::nokhwa_initialize(|_| {});
    let requested =
        RequestedFormat::with_formats(RequestedFormatType::AbsoluteHighestFrameRate, RAW_FORMATS);
    let mut camera = match nokhwa::Camera::new(CameraIndex::Index(index), requested) {
        Ok(c) => c,
        Err(e) => {
            let _ = opened.send(Err(open_error(index, &e)));
            return;
        }
    };
    let format = match camera.frame_format() {
        FrameFormat::GRAY => PixelFormat::Gray8,
        FrameFormat::NV12 => PixelFormat::Nv12,
        FrameFormat::YUYV => PixelFormat::Yuyv,
        FrameFormat::MJPEG => PixelFormat::Mjpeg,
        other => {
            let _ = opened.send(Err(VideoError::NoCamera(format!(
                "camera {index} offers {other}, none of grey, NV12, YUYV or MJPEG"
            ))));
            return;
        }
    };
    let res = camera.resolution();
    let size = (res.width(), res.height());
    if let Err(e) = camera.open_stream() {
        let _ = opened.send(Err(open_error(index, &e)));
        return;
    }
    if opened.send(Ok((size, format))).is_err() {
        return;
    }
    let mut gray = blank();
    let mut captured = 0u64;
    loop {
        let converted = camera
            .frame_raw()
            .map_err(|e| format!("reading camera {index}: {e}"))
            .and_then(|raw| {
                let frame = Frame::new(size.0, size.1, format, &raw, captured)
                    .map_err(|e| format!("camera {index}: {e}"))?;
                frame
                    .to_gray(&mut gray)
                    .map_err(|e| format!("camera {index}: {e}"))
            });
        let Ok(mut s) = slot.lock() else { return };
        if s.stop {
            break;
        }
        match converted {
            Ok(()) => {
                captured += 1;
                std::mem::swap(&mut s.gray, &mut gray);
                s.captured = captured;
                s.fresh = true;
            }
            Err(e) => {
                s.error = Some(e);
                break;
            }
        }
    }
    let _ = camera.stop_stream();
}

fn open_error(index: u32, e: &nokhwa::NokhwaError) -> VideoError {
    let text = e.to_string();
    if text.contains("ermission") || text.contains("denied") || text.contains("authoriz") {
        VideoError::CameraDenied(format!("camera {index}: {text}"))
    } else {
        VideoError::NoCamera(format!("camera {index}: {text}"))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// This machine has no camera: opening one is a clear error, not a panic or a hang.
    #[test]
    fn a_missing_camera_is_an_error_naming_it() {
        match DesktopCamera::open(97) {
            Err(VideoError::NoCamera(m)) | Err(VideoError::CameraDenied(m)) => {
                assert!(m.contains("camera 97"), "{m}")
            }
            Err(e) => panic!("another error: {e}"),
            Ok(_) => eprintln!("camera 97 exists here: nothing to check"),
        }
    }
}
