//! The WGSL sources, embedded with `include_str!` and validated by naga on the CPU.

use crate::error::{RenderError, Result};

/// The output encoding every fragment shader ends with: sRGB encoded in the shader when the
/// target is a plain 8-bit format (the `ENCODE_SRGB` override), prepended to each source.
pub const ENCODE: &str = include_str!("shaders/encode.wgsl");

/// Lit triangles: per-pixel Blinn-Phong, one directional light.
pub const LIT: &str = concat!(
    include_str!("shaders/encode.wgsl"),
    include_str!("shaders/lit.wgsl")
);

/// Unlit coloured lines.
pub const LINES: &str = concat!(
    include_str!("shaders/encode.wgsl"),
    include_str!("shaders/lines.wgsl")
);

/// Camera-facing billboards with per-particle colour and size.
pub const POINTS: &str = concat!(
    include_str!("shaders/encode.wgsl"),
    include_str!("shaders/points.wgsl")
);

/// Lit triangles skinned in the vertex shader, the joint palette in a storage buffer.
pub const LIT_SKINNED_STORAGE: &str = concat!(
    include_str!("shaders/encode.wgsl"),
    include_str!("shaders/lit.wgsl"),
    include_str!("shaders/skin.wgsl"),
    include_str!("shaders/skin_storage.wgsl")
);

/// Lit triangles skinned in the vertex shader, the joint palette in a uniform array (WebGL2).
pub const LIT_SKINNED_UNIFORM: &str = concat!(
    include_str!("shaders/encode.wgsl"),
    include_str!("shaders/lit.wgsl"),
    include_str!("shaders/skin.wgsl"),
    include_str!("shaders/skin_uniform.wgsl")
);

/// A camera image behind the scene ([`crate::renderer::Backdrop`]).
pub const BACKDROP: &str = concat!(
    include_str!("shaders/encode.wgsl"),
    include_str!("shaders/backdrop.wgsl")
);

/// A texture copied 1:1 into part of a render target ([`crate::blit::TextureBlit`]).
pub const BLIT: &str = include_str!("shaders/blit.wgsl");

/// Every shader of the crate, by file name.
pub const ALL: &[(&str, &str)] = &[
    ("backdrop.wgsl", BACKDROP),
    ("blit.wgsl", BLIT),
    ("encode.wgsl", ENCODE),
    ("lit.wgsl", LIT),
    (
        "lit.wgsl + skin.wgsl + skin_storage.wgsl",
        LIT_SKINNED_STORAGE,
    ),
    (
        "lit.wgsl + skin.wgsl + skin_uniform.wgsl",
        LIT_SKINNED_UNIFORM,
    ),
    ("lines.wgsl", LINES),
    ("points.wgsl", POINTS),
];

/// Parses and validates a WGSL source with naga (no GPU needed).
pub fn validate(name: &'static str, source: &str) -> Result<()> {
    let module = naga::front::wgsl::parse_str(source).map_err(|e| RenderError::Shader {
        name,
        message: e.emit_to_string(source),
    })?;
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::all(),
    )
    .validate(&module)
    .map_err(|e| RenderError::Shader {
        name,
        message: e.emit_to_string(source),
    })?;
    Ok(())
}

#[cfg(test)]
mod tests {
    #[test]
    fn every_shader_validates_with_naga() {
        for (name, src) in super::ALL {
            super::validate(name, src).unwrap_or_else(|e| panic!("{e}"));
        }
    }

    #[test]
    fn broken_wgsl_is_reported() {
        let e = super::validate("broken.wgsl", "fn main( {")
            .unwrap_err()
            .to_string();
        assert!(e.contains("broken.wgsl"));
    }
}
