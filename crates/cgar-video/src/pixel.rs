//! Camera pixel formats and their grey images.
//!
//! The detector reads luma. Planar YUV formats (I420, NV12, and the Y plane of every `.y4m`)
//! already hold it as their first plane, so the grey image is that plane, copied once; YUYV
//! holds it in every other byte; RGBA gets Rec. 601 luma weights; MJPEG is decoded straight to
//! luma, without the chroma upsampling and colour conversion a full decode would do.

use cgar_math::tracking::GrayImage;

use crate::error::{Result, VideoError};

/// How a frame's bytes are laid out (tightly packed rows, no padding).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum PixelFormat {
    /// One byte of luma per pixel.
    Gray8,
    /// R, G, B, A bytes per pixel (a browser's canvas, wgpu's readback).
    Rgba8,
    /// Packed 4:2:2, Y₀ U Y₁ V per two pixels (most webcams' raw format).
    Yuyv,
    /// The Y plane, then interleaved U V at half resolution both ways.
    Nv12,
    /// The Y plane, then the U and the V planes at half resolution both ways (the `.y4m`
    /// 4:2:0 layout).
    I420,
    /// A JPEG image per frame (webcams' compressed format).
    Mjpeg,
}

impl PixelFormat {
    /// The bytes a `width × height` frame of this format holds; `None` for MJPEG (varies).
    /// Odd sizes round the chroma planes up, as YUV4MPEG2 and V4L2 do.
    pub fn frame_bytes(self, width: u32, height: u32) -> Option<usize> {
        let (w, h) = (width as usize, height as usize);
        let chroma = w.div_ceil(2) * h.div_ceil(2);
        match self {
            Self::Gray8 => Some(w * h),
            Self::Rgba8 => Some(4 * w * h),
            Self::Yuyv => Some(4 * w.div_ceil(2) * h),
            Self::Nv12 | Self::I420 => Some(w * h + 2 * chroma),
            Self::Mjpeg => None,
        }
    }
}

/// One frame, borrowed from its source.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Frame<'a> {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// How `data` is laid out.
    pub format: PixelFormat,
    /// The pixel bytes.
    pub data: &'a [u8],
    /// The frame's index in its stream, from 0.
    pub index: u64,
}

impl<'a> Frame<'a> {
    /// A frame, checked: `data` must hold what `format` needs at this size (MJPEG: any
    /// non-empty size, checked when decoded).
    pub fn new(
        width: u32,
        height: u32,
        format: PixelFormat,
        data: &'a [u8],
        index: u64,
    ) -> Result<Self> {
        let layout_error = |expected| VideoError::Layout {
            format,
            width,
            height,
            expected,
            found: data.len(),
        };
        if width == 0 || height == 0 {
            return Err(layout_error(1));
        }
        match format.frame_bytes(width, height) {
            Some(n) if n != data.len() => return Err(layout_error(n)),
            None if data.is_empty() => return Err(layout_error(1)),
            _ => {}
        }
        Ok(Self {
            width,
            height,
            format,
            data,
            index,
        })
    }

    /// The frame's luma as a grey image, written into `out` (its buffer is reused: after the
    /// first frame no allocation happens for frames of the same size).
    pub fn to_gray(&self, out: &mut GrayImage) -> Result<()> {
        // a frame built by hand (fields are public) is checked here as well
        let frame = Frame::new(self.width, self.height, self.format, self.data, self.index)?;
        let n = self.width as usize * self.height as usize;
        out.width = self.width;
        out.height = self.height;
        out.data.resize(n, 0);
        match frame.format {
            PixelFormat::Gray8 | PixelFormat::Nv12 | PixelFormat::I420 => {
                out.data.copy_from_slice(&frame.data[..n]);
            }
            PixelFormat::Yuyv => {
                let (w, row_bytes) = (self.width as usize, 4 * (self.width as usize).div_ceil(2));
                for (dst, src) in out
                    .data
                    .chunks_exact_mut(w)
                    .zip(frame.data.chunks_exact(row_bytes))
                {
                    for (d, s) in dst.iter_mut().zip(src.iter().step_by(2)) {
                        *d = *s;
                    }
                }
            }
            PixelFormat::Rgba8 => {
                for (d, p) in out.data.iter_mut().zip(frame.data.chunks_exact(4)) {
                    // Rec. 601 luma, as GrayImage::from_rgba
                    *d = ((299 * p[0] as u32 + 587 * p[1] as u32 + 114 * p[2] as u32 + 500) / 1000)
                        as u8;
                }
            }
            PixelFormat::Mjpeg => decode_mjpeg(frame.data, out)?,
        }
        Ok(())
    }
}

#[cfg(feature = "mjpeg")]
fn decode_mjpeg(jpeg: &[u8], out: &mut GrayImage) -> Result<()> {
    use zune_core::bytestream::ZCursor;
    use zune_core::colorspace::ColorSpace;
    use zune_core::options::DecoderOptions;
    use zune_jpeg::JpegDecoder;

    let options = DecoderOptions::default().jpeg_set_out_colorspace(ColorSpace::Luma);
    let mut decoder = JpegDecoder::new_with_options(ZCursor::new(jpeg), options);
    decoder.decode_headers()?;
    let (w, h) = decoder.dimensions().unwrap_or((0, 0));
    if (w, h) != (out.width as usize, out.height as usize) {
        return Err(VideoError::Layout {
            format: PixelFormat::Mjpeg,
            width: out.width,
            height: out.height,
            expected: out.width as usize * out.height as usize,
            found: w * h,
        });
    }
    decoder.decode_into(&mut out.data)?;
    Ok(())
}

#[cfg(not(feature = "mjpeg"))]
fn decode_mjpeg(_jpeg: &[u8], _out: &mut GrayImage) -> Result<()> {
    Err(VideoError::MjpegDisabled)
}

#[cfg(test)]
mod tests;
