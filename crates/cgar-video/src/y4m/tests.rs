//! `.y4m` files by hand (bytes written here from the format's description) and round trips.

use super::*;
use cgar_math::tracking::GrayImage;

fn gray() -> GrayImage {
    GrayImage::new(1, 1, vec![0]).unwrap()
}

fn all_frames(bytes: &[u8]) -> Result<Vec<(u64, PixelFormat, Vec<u8>)>> {
    let mut r = Y4mReader::new(bytes)?;
    let mut out = Vec::new();
    let mut g = gray();
    while let Some(f) = r.next_frame()? {
        f.to_gray(&mut g)?;
        out.push((f.index, f.format, g.data.clone()));
    }
    Ok(out)
}

/// A 4:4:4 file with every optional field and a FRAME line with a parameter, bytes by hand:
/// the grey image is the Y plane, the two chroma planes are skipped.
#[test]
fn a_hand_written_444_file_reads_its_luma() {
    let mut bytes = b"YUV4MPEG2 W3 H2 F25:1 It A0:0 C444 XYSCSS=444\n".to_vec();
    for k in 0..2u8 {
        bytes.extend_from_slice(b"FRAME Ixyz\n");
        bytes.extend([1, 2, 3, 4, 5, 6].map(|v| v + 10 * k)); // Y
        bytes.extend([200; 12]); // Cb, Cr
    }
    let r = Y4mReader::new(&bytes[..]).unwrap();
    assert_eq!(
        r.header(),
        &Y4mHeader {
            width: 3,
            height: 2,
            frame_rate: (25, 1),
            color_space: Y4mColorSpace::C444
        }
    );
    let frames = all_frames(&bytes).unwrap();
    assert_eq!(
        frames,
        vec![
            (0, PixelFormat::Gray8, vec![1, 2, 3, 4, 5, 6]),
            (1, PixelFormat::Gray8, vec![11, 12, 13, 14, 15, 16]),
        ]
    );
}

/// 4:2:0 of an odd size: chroma planes of ⌈5/2⌉·⌈3/2⌉ = 6 bytes each, so a frame is
/// 15 + 12 = 27 bytes; no colour space field means 4:2:0.
#[test]
fn odd_sized_420_frames_round_up_their_chroma() {
    assert_eq!(Y4mColorSpace::C420.frame_bytes(5, 3), 27);
    assert_eq!(Y4mColorSpace::C422.frame_bytes(5, 3), 15 + 18);
    assert_eq!(Y4mColorSpace::C444.frame_bytes(5, 3), 45);
    assert_eq!(Y4mColorSpace::Mono.frame_bytes(5, 3), 15);
    let mut bytes = b"YUV4MPEG2 W5 H3\nFRAME\n".to_vec();
    bytes.extend(0..15u8);
    bytes.extend([128; 12]);
    let frames = all_frames(&bytes).unwrap();
    assert_eq!(frames, vec![(0, PixelFormat::I420, (0..15).collect())]);
}

#[test]
fn the_writer_and_reader_round_trip_420_and_mono() {
    for mono in [false, true] {
        let mut bytes = Vec::new();
        let mut w = if mono {
            Y4mWriter::mono(&mut bytes, 7, 5, (30, 1)).unwrap()
        } else {
            Y4mWriter::new(&mut bytes, 7, 5, (30, 1)).unwrap()
        };
        let frames: Vec<Vec<u8>> = (0..3u8)
            .map(|k| (0..35).map(|v| v * 7 + k).collect())
            .collect();
        for f in &frames {
            w.write_gray(f).unwrap();
        }
        assert!(w.write_gray(&[0; 34]).is_err());
        w.finish().unwrap();
        let header = if mono { "C mono" } else { "C420jpeg" }.replace(' ', "");
        assert!(String::from_utf8_lossy(&bytes[..50]).contains(&header));
        let want: Vec<_> = frames
            .iter()
            .enumerate()
            .map(|(i, f)| {
                let format = if mono {
                    PixelFormat::Gray8
                } else {
                    PixelFormat::I420
                };
                (i as u64, format, f.clone())
            })
            .collect();
        assert_eq!(all_frames(&bytes).unwrap(), want);
    }
}

/// Frames are borrowed from one buffer: the second frame's bytes sit where the first's did.
#[test]
fn frames_reuse_one_buffer() {
    let mut bytes = Vec::new();
    let mut w = Y4mWriter::new(&mut bytes, 64, 48, (30, 1)).unwrap();
    for k in 0..3 {
        w.write_gray(&vec![k; 64 * 48]).unwrap();
    }
    let mut r = Y4mReader::new(&bytes[..]).unwrap();
    let first = r.next_frame().unwrap().unwrap().data.as_ptr();
    let second = r.next_frame().unwrap().unwrap().data.as_ptr();
    assert_eq!(first, second);
}

fn header_error(bytes: &[u8]) -> String {
    match Y4mReader::new(bytes) {
        Err(e) => e.to_string(),
        Ok(_) => panic!("accepted {:?}", String::from_utf8_lossy(bytes)),
    }
}

#[test]
fn bad_headers_are_named() {
    assert!(header_error(b"").contains("empty"));
    assert!(header_error(b"RIFF\x10\0\0\0WAVEfmt \n").contains("not the signature \"YUV4MPEG2\""));
    assert!(header_error(b"YUV4MPEG2 H2\n").contains("no width"));
    assert!(header_error(b"YUV4MPEG2 W2\n").contains("no height"));
    assert!(header_error(b"YUV4MPEG2 W0 H2\n").contains("width \"0\""));
    assert!(header_error(b"YUV4MPEG2 W2 H-2\n").contains("height \"-2\""));
    assert!(header_error(b"YUV4MPEG2 W99999 H2\n").contains("1..=16384"));
    assert!(header_error(b"YUV4MPEG2 W2 H2 C420p10\n").contains("\"420p10\" is not supported"));
    assert!(header_error(b"YUV4MPEG2 W2 H2 F30\n").contains("frame rate \"30\""));
    assert!(header_error(b"YUV4MPEG2 W2 H2 Q7\n").contains("unknown header field \"Q7\""));
    assert!(header_error(b"YUV4MPEG2 W2 H2").contains("no end"));
    assert!(header_error(&[0xff, 0xfe, b'\n']).contains("not ASCII"));
}

#[test]
fn bad_frames_are_named_with_their_index() {
    let mut good = Vec::new();
    let mut w = Y4mWriter::new(&mut good, 4, 4, (30, 1)).unwrap();
    w.write_gray(&[9; 16]).unwrap();
    w.write_gray(&[9; 16]).unwrap();
    w.finish().unwrap();
    // cut inside the second frame's data
    let cut = &good[..good.len() - 5];
    let err = all_frames(cut).unwrap_err().to_string();
    assert_eq!(
        err,
        "frame 1: the file ends after 19 of its 24 bytes (truncated)"
    );
    // cut inside the second frame's header
    let header_len = good.iter().position(|b| *b == b'\n').unwrap() + 1;
    let second = header_len + 6 + 24;
    let err = all_frames(&good[..second + 3]).unwrap_err().to_string();
    assert!(
        err.starts_with("frame 1: the file ends inside a frame header"),
        "{err}"
    );
    // a header that claims the wrong size: the next FRAME line is not where it should be
    let mut wrong = b"YUV4MPEG2 W4 H3 C420jpeg\n".to_vec();
    wrong.extend_from_slice(&good[header_len..]);
    let err = all_frames(&wrong).unwrap_err().to_string();
    assert!(
        err.starts_with("frame 1: expected a \"FRAME\" line"),
        "{err}"
    );
    let mut junk = good[..header_len].to_vec();
    junk.extend_from_slice(b"FRAMEX\n");
    assert!(all_frames(&junk).is_err());
    // a missing file names its path
    let err = Y4mReader::open("/no/such/video.y4m")
        .unwrap_err()
        .to_string();
    assert!(err.starts_with("/no/such/video.y4m: "), "{err}");
}

#[test]
fn the_writer_refuses_empty_frames() {
    assert!(Y4mWriter::new(Vec::new(), 0, 4, (30, 1)).is_err());
    assert!(Y4mWriter::mono(Vec::new(), 4, 20_000, (30, 1)).is_err());
}
