//! Textures with generated mipmaps and the classic filters (Skript 5; Heckbert 1986):
//! nearest, bilinear (one level), trilinear (bilinear within and linear between mip levels)
//! and anisotropic (trilinear with up to 16 samples along the footprint's long axis).
//! Sampling a texture that is minified without mipmaps aliases — Shannon's sampling theorem at
//! work — which the golden images of the three filters show.

use image::RgbaImage;

use crate::error::{RenderError, Result};
use crate::gpu::Gpu;

/// A texture filter mode.
///
/// What each one does to a 64×64 checker (8-texel squares) on a plane that runs to the
/// horizon, 192×128 pixels on lavapipe — the renderer's golden images, embedded here
/// byte for byte (a test keeps them equal to `assets/golden/plane-*.png`): nearest and
/// bilinear alias into moiré where a pixel covers many texels, trilinear averages the distance
/// to grey, anisotropic keeps the squares further out.
///
#[doc = include_str!("texture_filters.md")]
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Filter {
    /// The nearest texel of the base level.
    Nearest,
    /// Bilinear interpolation of the base level.
    Bilinear,
    /// Bilinear within and linear between mip levels. The default.
    #[default]
    Trilinear,
    /// Trilinear with anisotropic filtering (wgpu's `anisotropy_clamp` = 16): at grazing
    /// angles a pixel's footprint on the texture is a long thin ellipse; isotropic filtering
    /// picks the mip level of its long axis and blurs across the short one (a distant checker
    /// turns grey), anisotropic filtering takes several samples along the long axis at the
    /// level of the short one.
    Anisotropic,
}

impl Filter {
    /// Every mode.
    pub const ALL: [Filter; 4] = [
        Filter::Nearest,
        Filter::Bilinear,
        Filter::Trilinear,
        Filter::Anisotropic,
    ];

    /// The mode's name for UIs.
    pub fn name(self) -> &'static str {
        match self {
            Filter::Nearest => "nearest",
            Filter::Bilinear => "bilinear",
            Filter::Trilinear => "trilinear",
            Filter::Anisotropic => "anisotropic 16×",
        }
    }

    pub(crate) fn sampler(self, device: &wgpu::Device) -> wgpu::Sampler {
        let (filter, mip, lod_max) = match self {
            Filter::Nearest => (
                wgpu::FilterMode::Nearest,
                wgpu::MipmapFilterMode::Nearest,
                0.0,
            ),
            Filter::Bilinear => (
                wgpu::FilterMode::Linear,
                wgpu::MipmapFilterMode::Nearest,
                0.0,
            ),
            Filter::Trilinear | Filter::Anisotropic => (
                wgpu::FilterMode::Linear,
                wgpu::MipmapFilterMode::Linear,
                32.0,
            ),
        };
        // wgpu clamps this to 1 on adapters without anisotropic filtering
        let anisotropy_clamp = if self == Filter::Anisotropic { 16 } else { 1 };
        device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("cgar sampler"),
            address_mode_u: wgpu::AddressMode::Repeat,
            address_mode_v: wgpu::AddressMode::Repeat,
            address_mode_w: wgpu::AddressMode::Repeat,
            mag_filter: filter,
            min_filter: filter,
            mipmap_filter: mip,
            lod_min_clamp: 0.0,
            lod_max_clamp: lod_max,
            anisotropy_clamp,
            ..Default::default()
        })
    }
}

fn decode8(v: u8) -> f32 {
    crate::color::linear_from_srgb(f32::from(v) / 255.0)
}

fn encode8(l: f32) -> u8 {
    (crate::color::srgb_from_linear(l) * 255.0).round() as u8
}

/// The mip chain of an sRGB image: each level half the previous (rounded down, at least 1),
/// each texel the 2×2 box average of the level above *in linear light* (decoded from sRGB,
/// averaged, re-encoded; alpha averaged as is). Averaging the encoded values instead would
/// darken every black–white edge and make dark shapes grow at a distance.
pub fn mip_chain(image: &RgbaImage) -> Vec<RgbaImage> {
    let lut: [f32; 256] = core::array::from_fn(|v| decode8(v as u8));
    let mut levels = vec![image.clone()];
    while let Some(last) = levels.last() {
        let (w, h) = last.dimensions();
        if w == 1 && h == 1 {
            break;
        }
        let (nw, nh) = ((w / 2).max(1), (h / 2).max(1));
        let next = RgbaImage::from_fn(nw, nh, |x, y| {
            let mut acc = [0f32; 4];
            for (dx, dy) in [(0, 0), (1, 0), (0, 1), (1, 1)] {
                let p = last
                    .get_pixel((2 * x + dx).min(w - 1), (2 * y + dy).min(h - 1))
                    .0;
                for c in 0..3 {
                    acc[c] += lut[p[c] as usize];
                }
                acc[3] += p[3] as f32;
            }
            image::Rgba([
                encode8(acc[0] / 4.0),
                encode8(acc[1] / 4.0),
                encode8(acc[2] / 4.0),
                (acc[3] / 4.0).round() as u8,
            ])
        });
        levels.push(next);
    }
    levels
}

/// An sRGB texture on the GPU with its mip levels.
#[derive(Debug)]
pub struct GpuTexture {
    pub(crate) view: wgpu::TextureView,
    /// Number of mip levels.
    pub mip_levels: u32,
    id: u64,
}

impl GpuTexture {
    /// Uploads `image` (sRGB RGBA8) with a full mip chain. Fails for an empty image or one
    /// beyond the device's size limit.
    pub fn upload(gpu: &Gpu, image: &RgbaImage) -> Result<Self> {
        let (w, h) = image.dimensions();
        let limit = gpu.device.limits().max_texture_dimension_2d;
        if w == 0 || h == 0 || w > limit || h > limit {
            return Err(RenderError::TargetSize {
                width: w,
                height: h,
                limit,
            });
        }
        let levels = mip_chain(image);
        let texture = gpu.device.create_texture(&wgpu::TextureDescriptor {
            label: Some("cgar texture"),
            size: wgpu::Extent3d {
                width: w,
                height: h,
                depth_or_array_layers: 1,
            },
            mip_level_count: levels.len() as u32,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: wgpu::TextureFormat::Rgba8UnormSrgb,
            usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
            view_formats: &[],
        });
        for (level, img) in levels.iter().enumerate() {
            let (lw, lh) = img.dimensions();
            gpu.queue.write_texture(
                wgpu::TexelCopyTextureInfo {
                    texture: &texture,
                    mip_level: level as u32,
                    origin: wgpu::Origin3d::ZERO,
                    aspect: wgpu::TextureAspect::All,
                },
                img.as_raw(),
                wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(4 * lw),
                    rows_per_image: Some(lh),
                },
                wgpu::Extent3d {
                    width: lw,
                    height: lh,
                    depth_or_array_layers: 1,
                },
            );
        }
        Ok(Self {
            view: texture.create_view(&Default::default()),
            mip_levels: levels.len() as u32,
            id: crate::gpu::next_resource_id(),
        })
    }

    /// This texture's identity, unique among every texture and mesh uploaded in this process
    /// (textures never change after upload).
    pub fn content_key(&self) -> u64 {
        self.id
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::golden::base64;

    /// The filter docs embed the four golden images; regenerated with `UPDATE_GOLDEN=1` like
    /// the goldens themselves.
    #[test]
    fn filter_docs_embed_the_current_golden_images() {
        let mut md =
            String::from("| nearest | bilinear | trilinear | anisotropic |\n|---|---|---|---|\n|");
        for name in [
            "plane-nearest",
            "plane-bilinear",
            "plane-trilinear",
            "plane-anisotropic",
        ] {
            let png = std::fs::read(crate::golden::golden_dir().join(format!("{name}.png")))
                .unwrap_or_else(|e| panic!("{name}: {e}"));
            md += &format!(" ![{name}](data:image/png;base64,{}) |", base64(&png));
        }
        md.push('\n');
        let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src/texture_filters.md");
        if std::env::var_os("UPDATE_GOLDEN").is_some() {
            std::fs::write(&path, &md).unwrap();
        }
        let on_disk = std::fs::read_to_string(&path).unwrap_or_default();
        assert!(
            on_disk == md,
            "src/texture_filters.md is not the current goldens: rerun with UPDATE_GOLDEN=1"
        );
    }

    #[test]
    fn mip_chain_halves_to_one_texel_and_averages() {
        let mut img = RgbaImage::new(8, 4);
        for (x, y, p) in img.enumerate_pixels_mut() {
            *p = if (x + y) % 2 == 0 {
                image::Rgba([255, 255, 255, 255])
            } else {
                image::Rgba([0, 0, 0, 255])
            };
        }
        let chain = mip_chain(&img);
        let sizes: Vec<(u32, u32)> = chain.iter().map(|l| l.dimensions()).collect();
        assert_eq!(sizes, vec![(8, 4), (4, 2), (2, 1), (1, 1)]);
        // a black–white checkerboard low-passes to half the *light*: linear 0.5 is sRGB 188,
        // not the 128 of averaging encoded values
        for level in &chain[1..] {
            for p in level.pixels() {
                assert!((187..=189).contains(&p.0[0]) && p.0[3] == 255, "{p:?}");
            }
        }
        assert_eq!(encode8(decode8(77)), 77);
    }
}
