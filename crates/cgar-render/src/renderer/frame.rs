//! Drawing one frame: uniforms, the render pass (meshes, then lines and billboards), and the
//! target — an offscreen texture read back into an image ([`Renderer::render_lit`]) or any
//! texture view of the renderer's colour format, such as a window's surface texture
//! ([`Renderer::render_into`]). Both go through the same pass.

use super::*;

/// The lights of a frame: one directional light (with the ambient term) and up to
/// [`MAX_POINT_LIGHTS`] point lights.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lights<'a> {
    /// The directional light and the ambient fraction.
    pub directional: DirectionalLight,
    /// Point lights (at most [`MAX_POINT_LIGHTS`]).
    pub points: &'a [PointLight],
}

impl Renderer {
    /// Renders `items` seen by `camera` (its viewport is the image size) into an image.
    /// `background` is linear RGBA.
    pub fn render(
        &self,
        gpu: &Gpu,
        camera: &GpuPipeline,
        eye: Vec3,
        light: &DirectionalLight,
        background: Vec4,
        items: &[DrawItem<'_>],
    ) -> Result<RgbaImage> {
        self.render_with(
            gpu,
            camera,
            eye,
            light,
            background,
            items,
            Overlay::default(),
        )
    }

    /// [`Self::render`] plus lines and billboards drawn after the meshes, depth-tested
    /// against them.
    #[allow(clippy::too_many_arguments)]
    pub fn render_with(
        &self,
        gpu: &Gpu,
        camera: &GpuPipeline,
        eye: Vec3,
        light: &DirectionalLight,
        background: Vec4,
        items: &[DrawItem<'_>],
        overlay: Overlay<'_>,
    ) -> Result<RgbaImage> {
        let lights = Lights {
            directional: *light,
            points: &[],
        };
        self.render_lit(gpu, camera, eye, &lights, background, items, overlay)
    }

    /// The general offscreen frame: any lights, meshes and overlay, read back into an image.
    #[allow(clippy::too_many_arguments)]
    pub fn render_lit(
        &self,
        gpu: &Gpu,
        camera: &GpuPipeline,
        eye: Vec3,
        lights: &Lights<'_>,
        background: Vec4,
        items: &[DrawItem<'_>],
        overlay: Overlay<'_>,
    ) -> Result<RgbaImage> {
        let (width, height) = (camera.width, camera.height);
        self.check_size(gpu, width, height)?;
        let color = gpu.device.create_texture(&wgpu::TextureDescriptor {
            label: Some("cgar color"),
            size: wgpu::Extent3d {
                width,
                height,
                depth_or_array_layers: 1,
            },
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: self.format,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
        let view = color.create_view(&Default::default());
        let encoder = self.encode(gpu, &view, camera, eye, lights, background, items, overlay)?;
        let mut img = read_back(gpu, encoder, &color, width, height)?;
        if self.format == wgpu::TextureFormat::Bgra8UnormSrgb {
            for p in img.pixels_mut() {
                p.0.swap(0, 2);
            }
        }
        Ok(img)
    }

    /// Draws the frame into `target`, a view of a texture of this renderer's
    /// [`format`](Self::format) and of `camera`'s size — a window's surface texture, or any
    /// render attachment the caller owns — and submits it. Nothing is read back.
    #[allow(clippy::too_many_arguments)]
    pub fn render_into(
        &self,
        gpu: &Gpu,
        target: &wgpu::TextureView,
        camera: &GpuPipeline,
        eye: Vec3,
        lights: &Lights<'_>,
        background: Vec4,
        items: &[DrawItem<'_>],
        overlay: Overlay<'_>,
    ) -> Result<()> {
        self.check_size(gpu, camera.width, camera.height)?;
        let encoder = self.encode(gpu, target, camera, eye, lights, background, items, overlay)?;
        gpu.queue.submit([encoder.finish()]);
        Ok(())
    }

    fn check_size(&self, gpu: &Gpu, width: u32, height: u32) -> Result<()> {
        let limit = gpu.device.limits().max_texture_dimension_2d;
        if width == 0 || height == 0 || width > limit || height > limit {
            return Err(RenderError::TargetSize {
                width,
                height,
                limit,
            });
        }
        Ok(())
    }

    /// Records the whole frame into a command encoder targeting `color_view`.
    #[allow(clippy::too_many_arguments)]
    fn encode(
        &self,
        gpu: &Gpu,
        color_view: &wgpu::TextureView,
        camera: &GpuPipeline,
        eye: Vec3,
        lights: &Lights<'_>,
        background: Vec4,
        items: &[DrawItem<'_>],
        overlay: Overlay<'_>,
    ) -> Result<wgpu::CommandEncoder> {
        if lights.points.len() > MAX_POINT_LIGHTS {
            return Err(RenderError::Mesh(format!(
                "{} point lights (at most {MAX_POINT_LIGHTS})",
                lights.points.len()
            )));
        }
        let light = &lights.directional;
        let (width, height) = (camera.width, camera.height);
        let device = &gpu.device;
        let extent = wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        };
        let depth = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("cgar depth"),
            size: extent,
            mip_level_count: 1,
            sample_count: self.samples,
            dimension: wgpu::TextureDimension::D2,
            format: DEPTH_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
            view_formats: &[],
        });
        let depth_view = depth.create_view(&Default::default());
        // with MSAA the pass renders into a multisampled texture resolved into the target
        let msaa_view = (self.samples > 1).then(|| {
            device
                .create_texture(&wgpu::TextureDescriptor {
                    label: Some("cgar msaa"),
                    size: extent,
                    mip_level_count: 1,
                    sample_count: self.samples,
                    dimension: wgpu::TextureDimension::D2,
                    format: self.format,
                    usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
                    view_formats: &[],
                })
                .create_view(&Default::default())
        });
        let mut point_position = [[0f32; 4]; MAX_POINT_LIGHTS];
        let mut point_color = [[0f32; 4]; MAX_POINT_LIGHTS];
        for (i, p) in lights.points.iter().enumerate() {
            let valid = p.position.is_finite()
                && p.color.is_finite()
                && p.intensity.is_finite()
                && p.intensity >= 0.0
                && p.range.is_finite()
                && p.range > 0.0;
            if !valid {
                return Err(RenderError::Mesh(format!("invalid point light {i}: {p:?}")));
            }
            point_position[i] = p.position.extend(p.range).to_array();
            point_color[i] = (p.color * p.intensity).extend(0.0).to_array();
        }
        let frame = FrameUniform {
            clip_from_world: camera.clip_from_world().to_cols_array_2d(),
            eye_in_world: eye.extend(1.0).to_array(),
            light_direction: light
                .direction
                .normalize_or(Vec3::NEG_Y)
                .extend(0.0)
                .to_array(),
            light_color: light.color.extend(light.ambient.clamp(0.0, 1.0)).to_array(),
            point_position,
            point_color,
            point_count: [lights.points.len() as u32, 0, 0, 0],
        };
        let frame_group = uniform_group(
            device,
            &self.frame_layout,
            "cgar frame",
            bytemuck::bytes_of(&frame),
        );
        let mut object_groups = Vec::with_capacity(items.len());
        for item in items {
            let linear = glam::Mat3::from_mat4(item.world_from_object);
            let normal = linear.checked_inverse()?.transpose();
            let u = ObjectUniform {
                world_from_object: item.world_from_object.to_cols_array_2d(),
                normal_from_object: Mat4::from_mat3(normal).to_cols_array_2d(),
                base_color: item.material.base_color.to_array(),
                specular: [item.material.specular, item.material.shininess, 0.0, 0.0],
            };
            let buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("cgar object"),
                contents: bytemuck::bytes_of(&u),
                usage: wgpu::BufferUsages::UNIFORM,
            });
            let (texture, filter) = item.texture.unwrap_or((&self.white, Filter::Nearest));
            let sampler =
                &self.samplers[Filter::ALL.iter().position(|f| *f == filter).unwrap_or(0)];
            object_groups.push(device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("cgar object"),
                layout: &self.object_layout,
                entries: &[
                    wgpu::BindGroupEntry {
                        binding: 0,
                        resource: buffer.as_entire_binding(),
                    },
                    wgpu::BindGroupEntry {
                        binding: 1,
                        resource: wgpu::BindingResource::TextureView(&texture.view),
                    },
                    wgpu::BindGroupEntry {
                        binding: 2,
                        resource: wgpu::BindingResource::Sampler(sampler),
                    },
                ],
            }));
        }

        // the billboards' uniform: the projection's x and y scale
        let p = camera.clip_from_camera;
        let mut points_uniform = [0f32; 40];
        points_uniform[0] = p.x_axis.x;
        points_uniform[1] = p.y_axis.y;
        let points_group = uniform_group(
            device,
            &self.points_uniform_layout,
            "cgar points",
            bytemuck::cast_slice(&points_uniform),
        );
        let mut buffers = self
            .buffers
            .lock()
            .map_err(|_| RenderError::Readback("overlay buffers poisoned".into()))?;
        let (line_buf, point_buf) = &mut *buffers;
        line_buf.write(device, &gpu.queue, bytemuck::cast_slice(overlay.lines));
        point_buf.write(device, &gpu.queue, bytemuck::cast_slice(overlay.points));

        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("cgar frame"),
        });
        {
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("cgar lit"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: msaa_view.as_ref().unwrap_or(color_view),
                    depth_slice: None,
                    resolve_target: msaa_view.as_ref().map(|_| color_view),
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color {
                            r: background.x as f64,
                            g: background.y as f64,
                            b: background.z as f64,
                            a: background.w as f64,
                        }),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &depth_view,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(1.0),
                        store: wgpu::StoreOp::Store,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_pipeline(&self.pipeline);
            pass.set_bind_group(0, &frame_group, &[]);
            for (item, group) in items.iter().zip(&object_groups) {
                pass.set_bind_group(1, group, &[]);
                pass.set_vertex_buffer(0, item.mesh.vertices.slice(..));
                pass.set_index_buffer(item.mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..item.mesh.index_count, 0, 0..1);
            }
            if let Some(slice) = line_buf.slice() {
                pass.set_pipeline(&self.lines_pipeline);
                pass.set_bind_group(0, &frame_group, &[]);
                pass.set_vertex_buffer(0, slice);
                pass.draw(0..(overlay.lines.len() as u32 / 2) * 2, 0..1);
            }
            if let Some(slice) = point_buf.slice() {
                pass.set_pipeline(match overlay.blend {
                    PointBlend::Alpha => &self.points_alpha,
                    PointBlend::Additive => &self.points_additive,
                });
                pass.set_bind_group(0, &frame_group, &[]);
                pass.set_bind_group(1, &points_group, &[]);
                pass.set_vertex_buffer(0, slice);
                pass.draw(0..6, 0..overlay.points.len() as u32);
            }
        }
        drop(buffers);
        Ok(encoder)
    }
}
