//! A texture copied 1:1 into part of a render pass's target: how an app shows a 3D view it
//! drew offscreen without a textured, blended quad.
//!
//! A UI toolkit composites a view's texture as an image — sampled, tinted, blended over what
//! is behind it. For an opaque view that drew at exactly its on-screen size all of that is
//! wasted work, and on a software rasteriser (lavapipe) it costs more than drawing the 3D
//! scene did: the image touches every pixel of the view, the scene only those its meshes
//! cover. [`TextureBlit`] draws one triangle over the pass's viewport whose fragments load the
//! texel under them: no sampler, no blending, the same bytes in the target as in the source.
//!
//! The source is a texture of 8-bit sRGB-encoded colours seen through a plain
//! (`Rgba8Unorm`) view, as the app's views are; for an sRGB target the shader decodes them so
//! that the target's encoding gives the same bytes back.
//!
//! ```
//! use cgar_render::blit::TextureBlit;
//! use cgar_render::wgpu;
//! # let Some(gpu) = cgar_render::gpu::gpu_or_skip("the blit doc example") else { return Ok(()) };
//! let blit = TextureBlit::new(&gpu.device, wgpu::TextureFormat::Rgba8Unorm)?;
//! let texture = gpu.device.create_texture(&wgpu::TextureDescriptor {
//!     label: None,
//!     size: wgpu::Extent3d { width: 64, height: 32, depth_or_array_layers: 1 },
//!     mip_level_count: 1,
//!     sample_count: 1,
//!     dimension: wgpu::TextureDimension::D2,
//!     format: wgpu::TextureFormat::Rgba8Unorm,
//!     usage: wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::RENDER_ATTACHMENT,
//!     view_formats: &[],
//! });
//! let source = blit.source(&gpu.device, &texture.create_view(&Default::default()), (64, 32));
//! // where the texture goes in the target, in the target's pixels (its top-left corner)
//! source.place(&gpu.queue, [100, 40]);
//! // then, in a render pass on a target of that format: blit.draw(&mut pass, &source)
//! # Ok::<(), cgar_render::RenderError>(())
//! ```

use crate::error::Result;

/// The pipeline that copies a texture into a render pass's target of one format.
#[derive(Debug, Clone)]
pub struct TextureBlit {
    pipeline: wgpu::RenderPipeline,
    layout: wgpu::BindGroupLayout,
}

/// One source texture bound for [`TextureBlit::draw`], with where it goes
/// ([`BlitSource::place`]).
#[derive(Debug, Clone)]
pub struct BlitSource {
    group: wgpu::BindGroup,
    placement: wgpu::Buffer,
    size: (u32, u32),
}

impl TextureBlit {
    /// The pipeline for render passes whose one colour target has `target_format`, one
    /// sample and no depth attachment (egui's own pass as eframe sets it up by default).
    pub fn new(device: &wgpu::Device, target_format: wgpu::TextureFormat) -> Result<Self> {
        crate::shaders::validate("blit.wgsl", crate::shaders::BLIT)?;
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("cgar blit"),
            source: wgpu::ShaderSource::Wgsl(crate::shaders::BLIT.into()),
        });
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("cgar blit"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: false },
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: false,
                        min_binding_size: wgpu::BufferSize::new(16),
                    },
                    count: None,
                },
            ],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("cgar blit"),
            bind_group_layouts: &[Some(&layout)],
            immediate_size: 0,
        });
        let decode = f64::from(u8::from(target_format.is_srgb()));
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("cgar blit"),
            layout: Some(&pipeline_layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_main"),
                compilation_options: Default::default(),
                buffers: &[],
            },
            primitive: wgpu::PrimitiveState::default(),
            depth_stencil: None,
            multisample: wgpu::MultisampleState::default(),
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("fs_main"),
                compilation_options: wgpu::PipelineCompilationOptions {
                    constants: &[("DECODE_SRGB", decode)],
                    ..Default::default()
                },
                targets: &[Some(wgpu::ColorTargetState {
                    format: target_format,
                    blend: None,
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        });
        Ok(Self { pipeline, layout })
    }

    /// Binds `view` — a plain (not sRGB) view of a `size`-texel texture holding sRGB-encoded
    /// colours — placed at the target's origin until [`BlitSource::place`] moves it.
    pub fn source(
        &self,
        device: &wgpu::Device,
        view: &wgpu::TextureView,
        size: (u32, u32),
    ) -> BlitSource {
        use wgpu::util::DeviceExt;
        let placement = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("cgar blit placement"),
            contents: bytemuck::cast_slice(&placement([0, 0], size)),
            usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        });
        let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("cgar blit"),
            layout: &self.layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: wgpu::BindingResource::TextureView(view),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: placement.as_entire_binding(),
                },
            ],
        });
        BlitSource {
            group,
            placement,
            size,
        }
    }

    /// Copies `source` into the pass's target, within the pass's viewport and scissor: target
    /// pixel `origin + t` gets texel `t`; pixels the source does not cover keep their colour.
    pub fn draw(&self, pass: &mut wgpu::RenderPass<'_>, source: &BlitSource) {
        pass.set_pipeline(&self.pipeline);
        pass.set_bind_group(0, &source.group, &[]);
        pass.draw(0..3, 0..1);
    }
}

impl BlitSource {
    /// Puts the source's texel (0, 0) at target pixel `origin` (x right, y down) from the next
    /// submitted draw on.
    pub fn place(&self, queue: &wgpu::Queue, origin: [i32; 2]) {
        queue.write_buffer(
            &self.placement,
            0,
            bytemuck::cast_slice(&placement(origin, self.size)),
        );
    }

    /// The source's size in texels.
    pub fn size(&self) -> (u32, u32) {
        self.size
    }
}

/// The shader's `Placement`: origin, then size (saturated to i32, far beyond any texture).
fn placement(origin: [i32; 2], (w, h): (u32, u32)) -> [i32; 4] {
    let s = |v: u32| i32::try_from(v).unwrap_or(i32::MAX);
    [origin[0], origin[1], s(w), s(h)]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gpu::gpu_or_skip;

    /// Every byte value through the copy, into a plain and an sRGB target: the texels land at
    /// the origin unchanged (the sRGB target's decode–encode round trip is exact for 8-bit
    /// values), alpha included; pixels outside the source keep the clear colour, and so do
    /// those outside the viewport the pass sets.
    #[test]
    fn the_copy_is_exact_at_its_origin_and_nowhere_else() {
        let Some(gpu) = gpu_or_skip("the blit test") else {
            return;
        };
        let (sw, sh) = (37u32, 23u32);
        let mut s = 0x2545_F491u32;
        let bytes: Vec<u8> = (0..sw * sh * 4)
            .map(|i| {
                s ^= s << 13;
                s ^= s >> 17;
                s ^= s << 5;
                // red runs through every value; the other channels are pseudo-random
                if i % 4 == 0 {
                    (i / 4 % 256) as u8
                } else {
                    (s >> 24) as u8
                }
            })
            .collect();
        let device = &gpu.device;
        let texture = |w, h, format, usage| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: None,
                size: wgpu::Extent3d {
                    width: w,
                    height: h,
                    depth_or_array_layers: 1,
                },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        let src = texture(
            sw,
            sh,
            wgpu::TextureFormat::Rgba8Unorm,
            wgpu::TextureUsages::TEXTURE_BINDING | wgpu::TextureUsages::COPY_DST,
        );
        gpu.queue.write_texture(
            src.as_image_copy(),
            &bytes,
            wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(sw * 4),
                rows_per_image: Some(sh),
            },
            src.size(),
        );
        let (tw, th) = (64u32, 48u32);
        let origin = [5i32, 9i32];
        // the pass's viewport stops 3 pixels short of the source's right edge
        let viewport_right = origin[0] as u32 + sw - 3;
        for format in [
            wgpu::TextureFormat::Rgba8Unorm,
            wgpu::TextureFormat::Rgba8UnormSrgb,
        ] {
            let blit = TextureBlit::new(device, format).unwrap();
            let source = blit.source(device, &src.create_view(&Default::default()), (sw, sh));
            assert_eq!(source.size(), (sw, sh));
            source.place(&gpu.queue, origin);
            let target = texture(
                tw,
                th,
                format,
                wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            );
            let view = target.create_view(&Default::default());
            let mut encoder = device.create_command_encoder(&Default::default());
            {
                let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                    label: None,
                    color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                        view: &view,
                        depth_slice: None,
                        resolve_target: None,
                        ops: wgpu::Operations {
                            // 0.0 and 1.0 encode to 0 and 255 in either format
                            load: wgpu::LoadOp::Clear(wgpu::Color {
                                r: 0.0,
                                g: 1.0,
                                b: 0.0,
                                a: 1.0,
                            }),
                            store: wgpu::StoreOp::Store,
                        },
                    })],
                    depth_stencil_attachment: None,
                    timestamp_writes: None,
                    occlusion_query_set: None,
                    multiview_mask: None,
                });
                pass.set_viewport(0.0, 0.0, viewport_right as f32, th as f32, 0.0, 1.0);
                blit.draw(&mut pass, &source);
            }
            let image = crate::renderer::read_back(&gpu, encoder, &target, tw, th).unwrap();
            for (x, y, p) in image.enumerate_pixels() {
                let (u, v) = (x as i32 - origin[0], y as i32 - origin[1]);
                let inside = u >= 0 && v >= 0 && u < sw as i32 && v < sh as i32;
                let expected = if inside && x < viewport_right {
                    let i = ((v as u32 * sw + u as u32) * 4) as usize;
                    [bytes[i], bytes[i + 1], bytes[i + 2], bytes[i + 3]]
                } else {
                    [0, 255, 0, 255]
                };
                assert_eq!(p.0, expected, "{format:?} at ({x}, {y})");
            }
        }
    }
}
