//! sRGB ↔ linear light. The renderer computes in linear light (materials, lights and the
//! background are linear RGB) and stores sRGB-encoded 8-bit images, as PNGs and screens
//! expect. Colours picked in a paint program or written as `#1e1e24` are sRGB: convert them
//! with [`linear_from_srgb8`] before handing them to the renderer.
//!
//! ```
//! use cgar_render::color::{linear_from_srgb8, srgb8_from_linear};
//! let bg = linear_from_srgb8([30, 30, 36]); // a dark grey as a paint program shows it
//! assert!((bg.x - 0.0129).abs() < 1e-4 && bg.w == 1.0);
//! assert_eq!(srgb8_from_linear(bg), [30, 30, 36, 255]);
//! ```

use glam::Vec4;

/// The sRGB transfer function's inverse (IEC 61966-2-1): an encoded value in [0, 1] to linear
/// light in [0, 1]. Values outside [0, 1] are clamped first; NaN gives 0.
pub fn linear_from_srgb(encoded: f32) -> f32 {
    let c = if encoded.is_nan() {
        0.0
    } else {
        encoded.clamp(0.0, 1.0)
    };
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

/// The sRGB transfer function: linear light in [0, 1] to an encoded value in [0, 1]. Values
/// outside [0, 1] are clamped first; NaN gives 0.
pub fn srgb_from_linear(linear: f32) -> f32 {
    let l = if linear.is_nan() {
        0.0
    } else {
        linear.clamp(0.0, 1.0)
    };
    if l <= 0.003_130_8 {
        12.92 * l
    } else {
        1.055 * l.powf(1.0 / 2.4) - 0.055
    }
}

/// An opaque sRGB colour of 8-bit channels as the linear RGBA the renderer takes.
pub fn linear_from_srgb8(rgb: [u8; 3]) -> Vec4 {
    let f = |c: u8| linear_from_srgb(f32::from(c) / 255.0);
    Vec4::new(f(rgb[0]), f(rgb[1]), f(rgb[2]), 1.0)
}

/// Linear RGBA (alpha as is) as 8-bit sRGB, rounded to the nearest step.
pub fn srgb8_from_linear(linear: Vec4) -> [u8; 4] {
    let q = |c: f32| (c * 255.0).round().clamp(0.0, 255.0) as u8;
    [
        q(srgb_from_linear(linear.x)),
        q(srgb_from_linear(linear.y)),
        q(srgb_from_linear(linear.z)),
        q(if linear.w.is_nan() { 0.0 } else { linear.w }),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The standard's anchor points: 0 ↦ 0, 1 ↦ 1, the linear toe below 0.04045 (slope
    /// 1/12.92), and mid-grey 0.5 ↦ 0.21404 (IEC 61966-2-1's curve, to 5 digits).
    #[test]
    fn transfer_function_anchor_points() {
        assert_eq!(linear_from_srgb(0.0), 0.0);
        assert!((linear_from_srgb(1.0) - 1.0).abs() < 1e-6);
        assert!((linear_from_srgb(0.04) - 0.04 / 12.92).abs() < 1e-7);
        assert!((linear_from_srgb(0.5) - 0.214_04).abs() < 1e-5);
        assert!((srgb_from_linear(0.214_04) - 0.5).abs() < 1e-5);
        assert_eq!(linear_from_srgb(f32::NAN), 0.0);
        assert_eq!(linear_from_srgb(2.0), linear_from_srgb(1.0));
    }

    /// Every 8-bit value survives the round trip exactly.
    #[test]
    fn every_8_bit_value_round_trips() {
        for v in 0..=255u8 {
            let l = linear_from_srgb8([v, v, v]);
            assert_eq!(srgb8_from_linear(l), [v, v, v, 255], "{v}");
        }
    }
}
