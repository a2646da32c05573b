//! YUV4MPEG2 (`.y4m`) files: a text header line, then per frame a `FRAME` line and the raw
//! planes (Y, then Cb and Cr at the colour space's subsampling).
//!
//! The format as mjpegtools' `yuv4mpeg(5)` describes it: the header is `YUV4MPEG2` followed by
//! space-separated tagged fields, `W` width, `H` height, `F` frame rate `n:d`, `I` interlacing,
//! `A` pixel aspect, `C` colour space (default 4:2:0) and `X` comments, ended by a newline.
//! This reader takes the 8-bit colour spaces (`420jpeg`, `420paldv`, `420mpeg2`, `420`, `422`,
//! `444`, `mono`) and refuses the high-bit-depth ones by name.

use std::fs::File;
use std::io::{BufRead, BufReader, Read, Write};
use std::path::Path;

use crate::FrameSource;
use crate::error::{Result, VideoError};
use crate::pixel::{Frame, PixelFormat};

/// The longest header or `FRAME` line accepted, bytes (real ones are under 100).
const MAX_LINE: usize = 4096;
/// The largest frame side accepted, pixels.
const MAX_SIDE: u32 = 16_384;

/// The chroma layout of a `.y4m` file (8 bits per sample).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Y4mColorSpace {
    /// 4:2:0, chroma at half resolution both ways (`420jpeg`, `420paldv`, `420mpeg2`, `420`;
    /// the siting differs, the byte layout does not).
    C420,
    /// 4:2:2, chroma at half width.
    C422,
    /// 4:4:4, chroma at full resolution.
    C444,
    /// Luma only.
    Mono,
}

impl Y4mColorSpace {
    /// Bytes of one frame's planes.
    pub fn frame_bytes(self, width: u32, height: u32) -> usize {
        let (w, h) = (width as usize, height as usize);
        w * h
            + match self {
                Self::C420 => 2 * w.div_ceil(2) * h.div_ceil(2),
                Self::C422 => 2 * w.div_ceil(2) * h,
                Self::C444 => 2 * w * h,
                Self::Mono => 0,
            }
    }
}

/// The stream header of a `.y4m` file.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Y4mHeader {
    /// Frame width, pixels.
    pub width: u32,
    /// Frame height, pixels.
    pub height: u32,
    /// Frames per second as numerator and denominator (`F30:1`); (0, 0) when not given.
    pub frame_rate: (u32, u32),
    /// The chroma layout.
    pub color_space: Y4mColorSpace,
}

impl Y4mHeader {
    /// Parses a header line (without its newline).
    pub fn parse(line: &[u8]) -> Result<Self> {
        let text = std::str::from_utf8(line)
            .map_err(|_| VideoError::Header("the header line is not ASCII text".into()))?;
        let mut fields = text.split(' ').filter(|f| !f.is_empty());
        if fields.next() != Some("YUV4MPEG2") {
            let start: String = text.chars().take(12).collect();
            return Err(VideoError::Header(format!(
                "it starts with {start:?}, not the signature \"YUV4MPEG2\""
            )));
        }
        let (mut width, mut height) = (None, None);
        let mut frame_rate = (0, 0);
        let mut color_space = Y4mColorSpace::C420;
        for field in fields {
            let (tag, value) = field.split_at(1);
            let side = |name: &str| -> Result<u32> {
                match value.parse::<u32>() {
                    Ok(v) if (1..=MAX_SIDE).contains(&v) => Ok(v),
                    _ => Err(VideoError::Header(format!(
                        "{name} {value:?} is not a whole number in 1..={MAX_SIDE}"
                    ))),
                }
            };
            match tag {
                "W" => width = Some(side("width")?),
                "H" => height = Some(side("height")?),
                "F" => {
                    let bad = || VideoError::Header(format!("frame rate {value:?} is not n:d"));
                    let (n, d) = value.split_once(':').ok_or_else(bad)?;
                    frame_rate = (n.parse().map_err(|_| bad())?, d.parse().map_err(|_| bad())?);
                }
                "C" => {
                    color_space = match value {
                        "420jpeg" | "420paldv" | "420mpeg2" | "420" => Y4mColorSpace::C420,
                        "422" => Y4mColorSpace::C422,
                        "444" => Y4mColorSpace::C444,
                        "mono" => Y4mColorSpace::Mono,
                        other => {
                            return Err(VideoError::Header(format!(
                                "colour space {other:?} is not supported (8-bit 420*, 422, \
                                 444 and mono are)"
                            )));
                        }
                    }
                }
                // interlacing, aspect, comments: nothing the luma plane depends on
                "I" | "A" | "X" => {}
                _ => {
                    return Err(VideoError::Header(format!(
                        "unknown header field {field:?}"
                    )));
                }
            }
        }
        let width = width.ok_or_else(|| VideoError::Header("no width (W) field".into()))?;
        let height = height.ok_or_else(|| VideoError::Header("no height (H) field".into()))?;
        Ok(Self {
            width,
            height,
            frame_rate,
            color_space,
        })
    }
}

/// Reads a `.y4m` stream frame by frame into one reused buffer.
#[derive(Debug)]
pub struct Y4mReader<R> {
    input: R,
    header: Y4mHeader,
    buffer: Vec<u8>,
    line: Vec<u8>,
    next_index: u64,
}

impl Y4mReader<BufReader<File>> {
    /// Opens a `.y4m` file and reads its header.
    pub fn open(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref();
        let file = File::open(path).map_err(|source| VideoError::Io {
            what: path.display().to_string(),
            source,
        })?;
        Self::new(BufReader::with_capacity(1 << 20, file))
    }
}

impl<R: BufRead> Y4mReader<R> {
    /// Reads the stream header from `input`.
    pub fn new(mut input: R) -> Result<Self> {
        let mut line = Vec::new();
        match read_line(&mut input, &mut line)? {
            Some(()) => {}
            None if line.is_empty() => {
                return Err(VideoError::Header("the file is empty".into()));
            }
            None => {
                return Err(VideoError::Header(
                    "the header line has no end (no newline in the first 4 KiB)".into(),
                ));
            }
        }
        let header = Y4mHeader::parse(&line)?;
        let buffer = vec![0; header.color_space.frame_bytes(header.width, header.height)];
        Ok(Self {
            input,
            header,
            buffer,
            line,
            next_index: 0,
        })
    }

    /// The stream header.
    pub fn header(&self) -> &Y4mHeader {
        &self.header
    }
}

/// Reads up to a newline (not included) into `line`: `Some` when one was found, `None` at the
/// end of the input or past [`MAX_LINE`] bytes.
fn read_line(input: &mut impl BufRead, line: &mut Vec<u8>) -> Result<Option<()>> {
    line.clear();
    let read = input
        .take(MAX_LINE as u64 + 1)
        .read_until(b'\n', line)
        .map_err(|source| VideoError::Io {
            what: "video stream".into(),
            source,
        })?;
    if read > 0 && line.last() == Some(&b'\n') {
        line.pop();
        Ok(Some(()))
    } else {
        Ok(None)
    }
}

impl<R: BufRead> FrameSource for Y4mReader<R> {
    fn next_frame(&mut self) -> Result<Option<Frame<'_>>> {
        let frame = self.next_index;
        let bad = |problem: String| VideoError::Frame { frame, problem };
        if read_line(&mut self.input, &mut self.line)?.is_none() {
            if self.line.is_empty() {
                return Ok(None); // a clean end between frames
            }
            return Err(bad(format!(
                "the file ends inside a frame header ({} bytes)",
                self.line.len()
            )));
        }
        if !self.line.starts_with(b"FRAME") || self.line.get(5).is_some_and(|b| *b != b' ') {
            let start: String = String::from_utf8_lossy(&self.line)
                .chars()
                .take(12)
                .collect();
            return Err(bad(format!(
                "expected a \"FRAME\" line, found {start:?} (is the header's size right?)"
            )));
        }
        let mut filled = 0;
        while filled < self.buffer.len() {
            match self.input.read(&mut self.buffer[filled..]) {
                Ok(0) => {
                    return Err(bad(format!(
                        "the file ends after {filled} of its {} bytes (truncated)",
                        self.buffer.len()
                    )));
                }
                Ok(n) => filled += n,
                Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
                Err(source) => {
                    return Err(VideoError::Io {
                        what: format!("video stream, frame {frame}"),
                        source,
                    });
                }
            }
        }
        self.next_index += 1;
        let (w, h) = (self.header.width, self.header.height);
        let (format, data) = match self.header.color_space {
            Y4mColorSpace::C420 => (PixelFormat::I420, &self.buffer[..]),
            // the Y plane is the grey image; the chroma of 4:2:2 and 4:4:4 is not needed
            _ => (PixelFormat::Gray8, &self.buffer[..w as usize * h as usize]),
        };
        Frame::new(w, h, format, data, frame).map(Some)
    }
}

/// Writes a `.y4m` stream of grey frames (4:2:0 with neutral chroma, or mono).
#[derive(Debug)]
pub struct Y4mWriter<W: Write> {
    output: W,
    width: u32,
    height: u32,
    mono: bool,
    chroma: Vec<u8>,
}

impl<W: Write> Y4mWriter<W> {
    /// A 4:2:0 stream (`C420jpeg`, what Chromium's fake camera plays) at `frame_rate` (n, d).
    pub fn new(output: W, width: u32, height: u32, frame_rate: (u32, u32)) -> Result<Self> {
        Self::with_color_space(output, width, height, frame_rate, false)
    }

    /// A luma-only stream (`Cmono`).
    pub fn mono(output: W, width: u32, height: u32, frame_rate: (u32, u32)) -> Result<Self> {
        Self::with_color_space(output, width, height, frame_rate, true)
    }

    fn with_color_space(
        mut output: W,
        width: u32,
        height: u32,
        frame_rate: (u32, u32),
        mono: bool,
    ) -> Result<Self> {
        if !(1..=MAX_SIDE).contains(&width) || !(1..=MAX_SIDE).contains(&height) {
            return Err(VideoError::Header(format!(
                "a {width}×{height} frame: sides must be in 1..={MAX_SIDE}"
            )));
        }
        let cs = if mono { "mono" } else { "420jpeg" };
        writeln!(
            output,
            "YUV4MPEG2 W{width} H{height} F{}:{} Ip A1:1 C{cs}",
            frame_rate.0, frame_rate.1
        )
        .map_err(|source| VideoError::Io {
            what: "video stream".into(),
            source,
        })?;
        let chroma = if mono {
            Vec::new()
        } else {
            vec![128; 2 * (width as usize).div_ceil(2) * (height as usize).div_ceil(2)]
        };
        Ok(Self {
            output,
            width,
            height,
            mono,
            chroma,
        })
    }

    /// Appends one frame from its `width × height` luma bytes.
    pub fn write_gray(&mut self, luma: &[u8]) -> Result<()> {
        let n = self.width as usize * self.height as usize;
        if luma.len() != n {
            return Err(VideoError::Layout {
                format: PixelFormat::Gray8,
                width: self.width,
                height: self.height,
                expected: n,
                found: luma.len(),
            });
        }
        let io = |source| VideoError::Io {
            what: "video stream".into(),
            source,
        };
        self.output.write_all(b"FRAME\n").map_err(io)?;
        self.output.write_all(luma).map_err(io)?;
        if !self.mono {
            self.output.write_all(&self.chroma).map_err(io)?;
        }
        Ok(())
    }

    /// Flushes and returns the output.
    pub fn finish(mut self) -> Result<W> {
        self.output.flush().map_err(|source| VideoError::Io {
            what: "video stream".into(),
            source,
        })?;
        Ok(self.output)
    }
}

#[cfg(test)]
mod tests;
