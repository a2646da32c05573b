//! Every pixel format's grey image by hand.

use super::*;

fn gray_of(format: PixelFormat, w: u32, h: u32, data: &[u8]) -> Result<Vec<u8>> {
    let mut g = GrayImage::new(1, 1, vec![0]).unwrap();
    Frame::new(w, h, format, data, 0)?.to_gray(&mut g)?;
    assert_eq!((g.width, g.height), (w, h));
    Ok(g.data)
}

#[test]
fn planar_and_packed_yuv_give_their_luma() {
    // YUYV: Y0 U Y1 V — a 3-wide row is two pairs (the last V and Y unused)
    let yuyv = [10, 99, 20, 98, 30, 97, 0, 96, 40, 95, 50, 94, 60, 93, 0, 92];
    assert_eq!(
        gray_of(PixelFormat::Yuyv, 3, 2, &yuyv).unwrap(),
        [10, 20, 30, 40, 50, 60]
    );
    assert_eq!(PixelFormat::Yuyv.frame_bytes(3, 2), Some(16));
    // NV12 and I420 of 3×3: 9 luma bytes then 2·2·2 = 8 chroma bytes
    let mut planar: Vec<u8> = (1..=9).collect();
    planar.extend([128; 8]);
    for f in [PixelFormat::Nv12, PixelFormat::I420] {
        assert_eq!(f.frame_bytes(3, 3), Some(17));
        assert_eq!(
            gray_of(f, 3, 3, &planar).unwrap(),
            (1..=9).collect::<Vec<u8>>()
        );
    }
    assert_eq!(
        gray_of(PixelFormat::Gray8, 3, 3, &planar[..9]).unwrap(),
        (1..=9).collect::<Vec<u8>>()
    );
}

/// Rec. 601 luma rounded (the values of GrayImage::from_rgba's own test, by hand).
#[test]
fn rgba_gets_rec601_luma() {
    let rgba = [255, 0, 0, 255, 0, 255, 0, 0, 0, 0, 255, 9, 10, 20, 30, 255];
    assert_eq!(
        gray_of(PixelFormat::Rgba8, 2, 2, &rgba).unwrap(),
        [76, 150, 29, 18]
    );
}

#[test]
fn wrong_lengths_are_named() {
    let err = gray_of(PixelFormat::I420, 4, 4, &[0; 20])
        .unwrap_err()
        .to_string();
    assert_eq!(err, "I420 frame of 4×4 needs 24 bytes, got 20");
    assert!(gray_of(PixelFormat::Rgba8, 2, 2, &[0; 15]).is_err());
    assert!(gray_of(PixelFormat::Gray8, 0, 2, &[]).is_err());
    assert!(gray_of(PixelFormat::Mjpeg, 2, 2, &[]).is_err());
    // a frame built by hand with a wrong length is caught by to_gray too
    let f = Frame {
        width: 4,
        height: 4,
        format: PixelFormat::Gray8,
        data: &[0; 3],
        index: 0,
    };
    let mut g = GrayImage::new(1, 1, vec![0]).unwrap();
    assert!(f.to_gray(&mut g).is_err());
}

/// The grey image's buffer is reused from frame to frame of one size.
#[test]
fn to_gray_reuses_the_buffer() {
    let mut g = GrayImage::new(1, 1, vec![0]).unwrap();
    let a = vec![7u8; 640 * 480];
    Frame::new(640, 480, PixelFormat::Gray8, &a, 0)
        .unwrap()
        .to_gray(&mut g)
        .unwrap();
    let p = g.data.as_ptr();
    Frame::new(640, 480, PixelFormat::Gray8, &a, 1)
        .unwrap()
        .to_gray(&mut g)
        .unwrap();
    assert_eq!(p, g.data.as_ptr());
}

/// A JPEG written by the `image` crate's encoder decodes to its grey levels within JPEG's
/// loss on a smooth ramp (quality 95: ≤ 3 levels).
#[cfg(feature = "mjpeg")]
#[test]
fn mjpeg_decodes_to_luma() {
    use image::codecs::jpeg::JpegEncoder;
    let (w, h) = (64u32, 32u32);
    let rgb: Vec<u8> = (0..w * h)
        .flat_map(|i| {
            let v = ((i % w) * 3 + (i / w)) as u8;
            [v, v, v]
        })
        .collect();
    let mut jpeg = Vec::new();
    JpegEncoder::new_with_quality(&mut jpeg, 95)
        .encode(&rgb, w, h, image::ExtendedColorType::Rgb8)
        .unwrap();
    let got = gray_of(PixelFormat::Mjpeg, w, h, &jpeg).unwrap();
    let worst = got
        .iter()
        .zip(rgb.chunks_exact(3))
        .map(|(g, p)| (*g as i32 - p[0] as i32).abs())
        .max()
        .unwrap();
    assert!(worst <= 3, "worst {worst}");
    // a frame of another size than the camera said, and a corrupt one
    assert!(matches!(
        gray_of(PixelFormat::Mjpeg, 32, 32, &jpeg),
        Err(VideoError::Layout { .. })
    ));
    assert!(matches!(
        gray_of(PixelFormat::Mjpeg, w, h, &jpeg[..40]),
        Err(VideoError::Jpeg(_))
    ));
}
