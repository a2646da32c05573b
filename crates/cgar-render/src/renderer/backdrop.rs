//! A camera image behind a frame's meshes: augmented reality's picture, the virtual objects
//! drawn with the tracked pose over what the camera saw (Skript 3.3). Drawn in the frame's
//! own pass, so the view stays one opaque texture (an app can copy it to the screen instead
//! of blending two full-view images).

use super::*;

/// What a [`Backdrop`]'s bytes hold, row after row from the top.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum BackdropPixels {
    /// One byte a pixel: sRGB-encoded grey (a tracker's luma image).
    Grey,
    /// Four bytes a pixel: sRGB-encoded RGBA (alpha is ignored: the backdrop is opaque).
    Rgba,
}

impl BackdropPixels {
    /// Bytes per pixel.
    pub fn bytes(self) -> u32 {
        match self {
            Self::Grey => 1,
            Self::Rgba => 4,
        }
    }

    // plain formats holding the encoded bytes (WebGPU has no R8 sRGB format); the shader
    // decodes, so both filter on encoded values alike
    fn format(self) -> wgpu::TextureFormat {
        match self {
            Self::Grey => wgpu::TextureFormat::R8Unorm,
            Self::Rgba => wgpu::TextureFormat::Rgba8Unorm,
        }
    }
}

/// A camera image a [`Frame`] is drawn over ([`Frame::backdrop`]): made by
/// [`Renderer::backdrop`] for that renderer, rewritten frame after frame by
/// [`Backdrop::write`]. It covers the whole target, bilinearly filtered, so its aspect ratio
/// should be the target's (a tracked camera's view is drawn at the camera image's aspect).
///
/// ```
/// use cgar_render::renderer::{BackdropPixels, Frame, Renderer};
/// use cgar_render::math::camera::{GpuCamera, GpuPipeline};
/// # let Some(gpu) = cgar_render::gpu::gpu_or_skip("the backdrop doc example") else { return Ok(()) };
/// let renderer = Renderer::new(&gpu)?;
/// let mut camera_image = renderer.backdrop(&gpu, BackdropPixels::Grey, 4, 2)?;
/// camera_image.write(&gpu, &[0, 60, 120, 255, 255, 120, 60, 0])?;
/// let frame = Frame::new(GpuPipeline::new(&GpuCamera::default(), 4, 2)?)
///     .with_backdrop(&camera_image);
/// let image = renderer.render(&gpu, &frame)?;
/// // at the size of the image every pixel is its own byte again (sRGB in, sRGB out)
/// assert_eq!(image.get_pixel(1, 0).0, [60, 60, 60, 255]);
/// assert!(camera_image.write(&gpu, &[0; 7]).is_err(), "8 bytes for 4 × 2 grey pixels");
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug)]
pub struct Backdrop {
    texture: wgpu::Texture,
    group: wgpu::BindGroup,
    /// The layout of the renderer that made it (a frame of another renderer refuses it).
    layout: wgpu::BindGroupLayout,
    pixels: BackdropPixels,
    size: (u32, u32),
    id: u64,
    generation: u64,
}

impl Backdrop {
    /// Width and height, pixels.
    pub fn size(&self) -> (u32, u32) {
        self.size
    }

    /// What its bytes hold.
    pub fn pixels(&self) -> BackdropPixels {
        self.pixels
    }

    /// Replaces the image: `data` holds width × height pixels of [`Self::pixels`], row after
    /// row from the top. Fails, leaving the image as it was, when the length is not that.
    pub fn write(&mut self, gpu: &Gpu, data: &[u8]) -> Result<()> {
        let (w, h) = self.size;
        let want = w as usize * h as usize * self.pixels.bytes() as usize;
        if data.len() != want {
            return Err(RenderError::InvalidFrame(format!(
                "a {w}×{h} {:?} backdrop takes {want} bytes, not {}",
                self.pixels,
                data.len()
            )));
        }
        gpu.queue.write_texture(
            wgpu::TexelCopyTextureInfo {
                texture: &self.texture,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            data,
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(w * self.pixels.bytes()),
                rows_per_image: Some(h),
            },
            wgpu::Extent3d {
                width: w,
                height: h,
                depth_or_array_layers: 1,
            },
        );
        self.generation += 1;
        Ok(())
    }

    /// Changes with every [`Self::write`] and differs between backdrops (for
    /// [`Frame::content_key`]).
    pub fn content_key(&self) -> (u64, u64) {
        (self.id, self.generation)
    }
}

/// The backdrop pipelines (one fragment entry per pixel kind), their layout and sampler.
#[derive(Debug)]
pub(super) struct BackdropPipelines {
    layout: wgpu::BindGroupLayout,
    sampler: wgpu::Sampler,
    grey: wgpu::RenderPipeline,
    rgba: wgpu::RenderPipeline,
}

impl Renderer {
    /// A `width × height` backdrop of `pixels` for this renderer's frames, black until
    /// written. Fails for an empty size or one beyond the device's limit.
    pub fn backdrop(
        &self,
        gpu: &Gpu,
        pixels: BackdropPixels,
        width: u32,
        height: u32,
    ) -> Result<Backdrop> {
        self.check_size(gpu, width, height)?;
        let pipelines = self.backdrop_pipelines(gpu)?;
        let device = &gpu.device;
        let texture = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("cgar backdrop"),
            size: wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: pixels.format(),
            usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
            view_formats: &[],
        });
        let view = texture.create_view(&Default::default());
        let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("cgar backdrop"),
            layout: &pipelines.layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::TextureView(&view),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::Sampler(&pipelines.sampler),
                },
            ],
        });
        Ok(Backdrop {
            texture,
            group,
            layout: pipelines.layout.clone(),
            pixels,
            size: (width, height),
            id: crate::gpu::next_resource_id(),
            generation: 0,
        })
    }

    fn backdrop_pipelines(&self, gpu: &Gpu) -> Result<&BackdropPipelines> {
        if let Some(p) = self.backdrop.get() {
            return Ok(p);
        }
        let device = &gpu.device;
        let module = shader_module(device, "backdrop.wgsl", crate::shaders::BACKDROP)?;
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("cgar backdrop"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: true },
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                    count: None,
                },
            ],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("cgar backdrop"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        // drawn first, under everything: no depth test, no depth written
        let pipeline = |fragment| {
            build_pipeline(
                device,
                PipelineSpec {
                    label: "cgar backdrop",
                    layout: &pipeline_layout,
                    module: &module,
                    vertex: "vs_main",
                    vertex_constants: &[],
                    buffers: &[],
                    primitive: wgpu::PrimitiveState::default(),
                    blend: None,
                    depth_write: false,
                    depth_compare: wgpu::CompareFunction::Always,
                    fragment,
                },
                (self.samples, self.format),
            )
        };
        // clamped: a repeating sampler would blend the opposite edge into the border texels
        let sampler = device.create_sampler(&wgpu::SamplerDescriptor {
            label: Some("cgar backdrop"),
            mag_filter: wgpu::FilterMode::Linear,
            min_filter: wgpu::FilterMode::Linear,
            ..Default::default()
        });
        let made = BackdropPipelines {
            grey: pipeline("fs_grey"),
            rgba: pipeline("fs_rgba"),
            layout,
            sampler,
        };
        Ok(self.backdrop.get_or_init(|| made))
    }

    /// The pipeline to draw `backdrop` with, or why it cannot be drawn by this renderer.
    pub(super) fn backdrop_pipeline(&self, backdrop: &Backdrop) -> Result<&wgpu::RenderPipeline> {
        match self.backdrop.get() {
            Some(p) if p.layout == backdrop.layout => Ok(match backdrop.pixels {
                BackdropPixels::Grey => &p.grey,
                BackdropPixels::Rgba => &p.rgba,
            }),
            _ => Err(RenderError::InvalidFrame(
                "the backdrop was made by another renderer".into(),
            )),
        }
    }

    /// Draws `backdrop` over the whole target (the first draw of the pass).
    pub(super) fn draw_backdrop(
        pass: &mut wgpu::RenderPass<'_>,
        pipeline: &wgpu::RenderPipeline,
        backdrop: &Backdrop,
    ) {
        pass.set_pipeline(pipeline);
        pass.set_bind_group(0, &backdrop.group, &[]);
        pass.draw(0..3, 0..1);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gpu::gpu_or_skip;
    use cgar_math::camera::GpuCamera;

    fn pipeline(width: u32, height: u32) -> GpuPipeline {
        GpuPipeline::new(&GpuCamera::default(), width, height).unwrap()
    }

    fn grey(img: &RgbaImage, x: u32, y: u32) -> [u8; 4] {
        img.get_pixel(x, y).0
    }

    /// At the image's own size each pixel samples its texel's centre: sRGB bytes in, the same
    /// bytes out (±1 for the float round trip), on an sRGB target and on a plain one whose
    /// shaders encode; the RGBA kind keeps each channel and ignores alpha.
    #[test]
    fn a_backdrop_at_its_own_size_comes_back_byte_for_byte() {
        let Some(gpu) = gpu_or_skip("a_backdrop_at_its_own_size_comes_back_byte_for_byte") else {
            return;
        };
        let (w, h) = (64u32, 48u32);
        let value = |x: u32, y: u32| ((x * 4 + y * 5) % 256) as u8;
        let bytes: Vec<u8> = (0..w * h).map(|i| value(i % w, i / w)).collect();
        for format in [COLOR_FORMAT, wgpu::TextureFormat::Rgba8Unorm] {
            let renderer = Renderer::with_format(&gpu, format, 1).unwrap();
            let mut b = renderer.backdrop(&gpu, BackdropPixels::Grey, w, h).unwrap();
            b.write(&gpu, &bytes).unwrap();
            let img = renderer
                .render(&gpu, &Frame::new(pipeline(w, h)).with_backdrop(&b))
                .unwrap();
            for (x, y, p) in img.enumerate_pixels() {
                let v = value(x, y);
                for c in &p.0[..3] {
                    assert!(
                        c.abs_diff(v) <= 1,
                        "{format:?} ({x}, {y}): {:?} vs {v}",
                        p.0
                    );
                }
                assert_eq!(p.0[3], 255);
            }
        }
        let renderer = Renderer::new(&gpu).unwrap();
        let mut b = renderer.backdrop(&gpu, BackdropPixels::Rgba, 2, 1).unwrap();
        b.write(&gpu, &[200, 30, 90, 0, 5, 250, 128, 7]).unwrap();
        let img = renderer
            .render(&gpu, &Frame::new(pipeline(2, 1)).with_backdrop(&b))
            .unwrap();
        for (x, want) in [(0, [200, 30, 90]), (1, [5, 250, 128])] {
            let got = grey(&img, x, 0);
            for c in 0..3 {
                assert!(
                    got[c].abs_diff(want[c]) <= 1,
                    "pixel {x}: {got:?} vs {want:?}"
                );
            }
            assert_eq!(got[3], 255, "the backdrop is opaque");
        }
    }

    /// Stretched: a 2×1 image [0, 255] over 4×2 pixels. Pixel centres fall at texel
    /// coordinates −¼, ¼, ¾, 1¼: clamped to the edge texels outside, and in between the
    /// bilinear mix of the encoded bytes, ¼ · 255 = 63.75 and ¾ · 255 = 191.25; row 0 of a
    /// 1×2 image is the target's top row.
    #[test]
    fn a_stretched_backdrop_by_hand() {
        let Some(gpu) = gpu_or_skip("a_stretched_backdrop_by_hand") else {
            return;
        };
        let renderer = Renderer::new(&gpu).unwrap();
        let mut b = renderer.backdrop(&gpu, BackdropPixels::Grey, 2, 1).unwrap();
        b.write(&gpu, &[0, 255]).unwrap();
        let img = renderer
            .render(&gpu, &Frame::new(pipeline(4, 2)).with_backdrop(&b))
            .unwrap();
        for y in 0..2 {
            for (x, want) in [(0, 0u8), (1, 64), (2, 191), (3, 255)] {
                let got = grey(&img, x, y)[0];
                assert!(got.abs_diff(want) <= 1, "({x}, {y}): {got} vs {want}");
            }
        }
        let mut b = renderer.backdrop(&gpu, BackdropPixels::Grey, 1, 2).unwrap();
        b.write(&gpu, &[10, 200]).unwrap();
        let img = renderer
            .render(&gpu, &Frame::new(pipeline(1, 2)).with_backdrop(&b))
            .unwrap();
        assert!(grey(&img, 0, 0)[0].abs_diff(10) <= 1);
        assert!(grey(&img, 0, 1)[0].abs_diff(200) <= 1);
    }

    /// The meshes are drawn over the backdrop (it writes no depth): a cube in front of the
    /// camera covers the centre, the corners keep the image's grey, not the background.
    #[test]
    fn meshes_cover_the_backdrop() {
        let Some(gpu) = gpu_or_skip("meshes_cover_the_backdrop") else {
            return;
        };
        let renderer = Renderer::new(&gpu).unwrap();
        let cube = GpuMesh::upload(&gpu, &Mesh::cube(0.5)).unwrap();
        let items = [DrawItem {
            mesh: &cube,
            world_from_object: Mat4::IDENTITY,
            material: Material {
                base_color: Vec4::new(0.9, 0.1, 0.1, 1.0),
                ..Material::default()
            },
            texture: None,
        }];
        let mut b = renderer.backdrop(&gpu, BackdropPixels::Grey, 8, 6).unwrap();
        b.write(&gpu, &[150; 48]).unwrap();
        let camera = GpuCamera {
            eye: Vec3::new(0.0, 0.0, 3.0),
            target: Vec3::ZERO,
            ..GpuCamera::default()
        };
        let frame = Frame::new(GpuPipeline::new(&camera, 64, 48).unwrap())
            .with_background(Vec4::new(0.0, 0.0, 1.0, 1.0))
            .with_items(&items)
            .with_backdrop(&b);
        let img = renderer.render(&gpu, &frame).unwrap();
        let centre = grey(&img, 32, 24);
        assert!(centre[0] > 2 * centre[1].max(1), "the red cube: {centre:?}");
        for (x, y) in [(0, 0), (63, 0), (0, 47), (63, 47)] {
            assert_eq!(grey(&img, x, y), [150, 150, 150, 255], "({x}, {y})");
        }
    }

    /// A write of the wrong length is refused and leaves the image; an empty size and a
    /// backdrop of another renderer are refused; each write changes the frame's key.
    #[test]
    fn bad_backdrops_are_refused_and_writes_change_the_key() {
        let Some(gpu) = gpu_or_skip("bad_backdrops_are_refused_and_writes_change_the_key") else {
            return;
        };
        let renderer = Renderer::new(&gpu).unwrap();
        assert!(matches!(
            renderer.backdrop(&gpu, BackdropPixels::Grey, 0, 4),
            Err(RenderError::TargetSize { .. })
        ));
        let mut b = renderer.backdrop(&gpu, BackdropPixels::Rgba, 2, 2).unwrap();
        b.write(&gpu, &[90; 16]).unwrap();
        let e = b.write(&gpu, &[0; 15]).unwrap_err().to_string();
        assert!(e.contains("16 bytes, not 15"), "{e}");
        let img = renderer
            .render(&gpu, &Frame::new(pipeline(2, 2)).with_backdrop(&b))
            .unwrap();
        assert!(img.pixels().all(|p| p.0 == [90, 90, 90, 255]));

        let key = |b: &Backdrop| {
            Frame::new(pipeline(2, 2))
                .with_backdrop(b)
                .content_key()
                .unwrap()
        };
        let before = key(&b);
        assert_eq!(key(&b), before);
        assert_ne!(Frame::new(pipeline(2, 2)).content_key(), Some(before));
        b.write(&gpu, &[90; 16]).unwrap();
        assert_ne!(
            key(&b),
            before,
            "a write is a new picture, whatever its bytes"
        );

        let other = Renderer::new(&gpu).unwrap();
        let e = other
            .render(&gpu, &Frame::new(pipeline(2, 2)).with_backdrop(&b))
            .unwrap_err();
        assert!(e.to_string().contains("another renderer"), "{e}");
    }
}
