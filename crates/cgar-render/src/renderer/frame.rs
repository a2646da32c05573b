//! Drawing one frame: a [`Frame`] says what (camera, lights, background, meshes, overlay);
//! [`Renderer::render`] draws it into an offscreen texture read back into an image, and
//! [`Renderer::render_into`] into any texture view of the renderer's colour format — a
//! window's surface texture, a texture an egui app shows — with nothing read back. Both go
//! through the same pass.

use super::*;
use crate::shading::ShadingModel;

/// The lights of a frame: one directional light (with the ambient term) and up to
/// [`MAX_POINT_LIGHTS`] point lights.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Lights<'a> {
    /// The directional light and the ambient fraction. Default [`DirectionalLight::default`].
    pub directional: DirectionalLight,
    /// Point lights (at most [`MAX_POINT_LIGHTS`]). Default none.
    pub points: &'a [PointLight],
}

impl Lights<'static> {
    /// One directional light and no point lights.
    pub fn directional(light: DirectionalLight) -> Self {
        Self {
            directional: light,
            points: &[],
        }
    }
}

/// Everything one frame draws. The specular term's eye is the pipeline's camera position
/// ([`GpuPipeline::eye_in_world`]), so the two cannot disagree.
///
/// ```
/// use cgar_render::renderer::{Frame, Lights, DirectionalLight};
/// use cgar_render::math::camera::{GpuCamera, GpuPipeline};
/// use cgar_render::math::glam::Vec4;
/// let pipeline = GpuPipeline::new(&GpuCamera::default(), 64, 48)?;
/// let frame = Frame::new(pipeline).with_background(Vec4::new(0.1, 0.1, 0.1, 1.0));
/// assert!(frame.items.is_empty() && frame.lights.points.is_empty());
/// # Ok::<(), cgar_render::math::MathError>(())
/// ```
#[derive(Debug, Clone, Copy)]
pub struct Frame<'a> {
    /// The camera; its viewport is the target's size.
    pub pipeline: GpuPipeline,
    /// The lights. Default: the default directional light, no point lights.
    pub lights: Lights<'a>,
    /// Linear RGBA clear colour ([`crate::color::linear_from_srgb8`] converts sRGB). Default
    /// opaque black.
    pub background: Vec4,
    /// The meshes. Default none.
    pub items: &'a [DrawItem<'a>],
    /// Lines and billboards drawn after the meshes, depth-tested against them. Default none.
    pub overlay: Overlay<'a>,
    /// Where the lighting is evaluated. Default [`ShadingModel::PerPixel`].
    pub shading: ShadingModel,
    /// A camera image drawn over the whole target before the meshes, in place of the
    /// background (which still fills a target the backdrop leaves, such as a failed draw).
    /// Default none.
    pub backdrop: Option<&'a Backdrop>,
}

impl<'a> Frame<'a> {
    /// A frame of `pipeline` with the defaults of every other field.
    pub fn new(pipeline: GpuPipeline) -> Self {
        Self {
            pipeline,
            lights: Lights::default(),
            background: Vec4::new(0.0, 0.0, 0.0, 1.0),
            items: &[],
            overlay: Overlay::default(),
            shading: ShadingModel::PerPixel,
            backdrop: None,
        }
    }

    /// The frame drawn over this camera image.
    pub fn with_backdrop(mut self, backdrop: &'a Backdrop) -> Self {
        self.backdrop = Some(backdrop);
        self
    }

    /// The frame shaded per pixel, per vertex or per face.
    pub fn with_shading(mut self, shading: ShadingModel) -> Self {
        self.shading = shading;
        self
    }

    /// The frame with these meshes.
    pub fn with_items(mut self, items: &'a [DrawItem<'a>]) -> Self {
        self.items = items;
        self
    }

    /// The frame with these lights.
    pub fn with_lights(mut self, lights: Lights<'a>) -> Self {
        self.lights = lights;
        self
    }

    /// The frame with one directional light and no point lights.
    pub fn with_light(mut self, light: DirectionalLight) -> Self {
        self.lights = Lights::directional(light);
        self
    }

    /// The frame with this linear RGBA background.
    pub fn with_background(mut self, background: Vec4) -> Self {
        self.background = background;
        self
    }

    /// The frame with this overlay.
    pub fn with_overlay(mut self, overlay: Overlay<'a>) -> Self {
        self.overlay = overlay;
        self
    }
}

impl Renderer {
    /// Draws `frame` into an offscreen texture of the pipeline's size and reads it back into an
    /// image (counted by [`Self::readback_count`]). Blocks until the GPU is done: in a browser
    /// use [`Self::render_pending`].
    pub fn render(&self, gpu: &Gpu, frame: &Frame<'_>) -> Result<RgbaImage> {
        self.render_pending(gpu, frame)?.wait(gpu)
    }

    /// [`Self::render`] without waiting: the frame is drawn and its copy submitted; the image
    /// comes from [`PendingImage::try_take`] (a browser, polled frame after frame) or
    /// [`PendingImage::wait`].
    pub fn render_pending(&self, gpu: &Gpu, frame: &Frame<'_>) -> Result<PendingImage> {
        let (width, height) = (frame.pipeline.width, frame.pipeline.height);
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
        let (encoder, _uniforms) = self.encode(gpu, &view, frame)?;
        self.readbacks
            .fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        let mut pending = start_read_back(gpu, encoder, &color, width, height);
        pending.swap_red_blue = matches!(
            self.format,
            wgpu::TextureFormat::Bgra8UnormSrgb | wgpu::TextureFormat::Bgra8Unorm
        );
        Ok(pending)
    }

    /// Draws `frame` into `target`, a view of a texture of this renderer's
    /// [`format`](Self::format) and of the pipeline's size — a window's surface texture, or any
    /// render attachment the caller owns — and submits it. Nothing is read back.
    pub fn render_into(
        &self,
        gpu: &Gpu,
        target: &wgpu::TextureView,
        frame: &Frame<'_>,
    ) -> Result<()> {
        self.check_size(gpu, frame.pipeline.width, frame.pipeline.height)?;
        let (encoder, _uniforms) = self.encode(gpu, target, frame)?;
        gpu.queue.submit([encoder.finish()]);
        Ok(())
    }

    /// How many frames [`Self::render`] has read back from the GPU since this renderer was
    /// made. An interactive view that draws through [`Self::render_into`] keeps it at zero.
    pub fn readback_count(&self) -> usize {
        self.readbacks.load(std::sync::atomic::Ordering::Relaxed)
    }

    /// The depth (and, with MSAA, the multisampled colour) attachments of a frame this size:
    /// kept for the last few sizes drawn, so an interactive view allocates none per frame.
    fn attachments(
        &self,
        device: &wgpu::Device,
        extent: wgpu::Extent3d,
    ) -> Result<(wgpu::TextureView, Option<wgpu::TextureView>)> {
        const KEEP: usize = 4;
        let mut cache = self
            .attachments
            .lock()
            .map_err(|_| RenderError::Readback("attachment cache poisoned".into()))?;
        let key = (extent.width, extent.height);
        if let Some(i) = cache.iter().position(|(k, _, _)| *k == key) {
            let hit = cache.remove(i);
            let views = (hit.1.clone(), hit.2.clone());
            cache.push(hit);
            return Ok(views);
        }
        let texture = |label, format| {
            device
                .create_texture(&wgpu::TextureDescriptor {
                    label: Some(label),
                    size: extent,
                    mip_level_count: 1,
                    sample_count: self.samples,
                    dimension: wgpu::TextureDimension::D2,
                    format,
                    usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
                    view_formats: &[],
                })
                .create_view(&Default::default())
        };
        let depth = texture("cgar depth", DEPTH_FORMAT);
        // with MSAA the pass renders into a multisampled texture resolved into the target
        let msaa = (self.samples > 1).then(|| texture("cgar msaa", self.format));
        if cache.len() >= KEEP {
            cache.remove(0);
        }
        cache.push((key, depth.clone(), msaa.clone()));
        Ok((depth, msaa))
    }

    pub(super) fn check_size(&self, gpu: &Gpu, width: u32, height: u32) -> Result<()> {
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

    /// Records the whole frame into a command encoder targeting `color_view`. The uniform
    /// buffers it wrote stay locked until the returned guard drops: submit before that, so
    /// that another thread's frame cannot rewrite them first.
    fn encode(
        &self,
        gpu: &Gpu,
        color_view: &wgpu::TextureView,
        frame: &Frame<'_>,
    ) -> Result<(
        wgpu::CommandEncoder,
        std::sync::MutexGuard<'_, Vec<ObjectSlot>>,
    )> {
        let mut slots = self
            .objects
            .lock()
            .map_err(|_| RenderError::Readback("uniform slots poisoned".into()))?;
        let Frame {
            pipeline: ref camera,
            ref lights,
            background,
            items,
            overlay,
            shading,
            backdrop,
        } = *frame;
        let backdrop = match backdrop {
            Some(b) => Some((self.backdrop_pipeline(b)?, b)),
            None => None,
        };
        let eye = camera.eye_in_world();
        if lights.points.len() > MAX_POINT_LIGHTS {
            return Err(RenderError::TooManyLights {
                count: lights.points.len(),
                max: MAX_POINT_LIGHTS,
            });
        }
        if !background.is_finite() {
            return Err(RenderError::InvalidFrame(format!(
                "background {background:?} is not finite"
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
        let (depth_view, msaa_view) = self.attachments(device, extent)?;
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
                return Err(RenderError::InvalidFrame(format!("point light {i}: {p:?}")));
            }
            point_position[i] = p.position.extend(p.range).to_array();
            point_color[i] = (p.color * p.intensity).extend(0.0).to_array();
        }
        let frame_uniform = FrameUniform {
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
            point_count: [lights.points.len() as u32, shading.code(), 0, 0],
        };
        gpu.queue
            .write_buffer(&self.frame_uniform.0, 0, bytemuck::bytes_of(&frame_uniform));
        let frame_group = &self.frame_uniform.1;
        // Each item's uniform buffer and bind group are kept from frame to frame (slot i for
        // item i) and rewritten: made anew every frame, lavapipe leaked ~0.3 MB a frame of
        // a lit draw (its JIT compiled code for every new descriptor set).
        for (i, item) in items.iter().enumerate() {
            let linear = glam::Mat3::from_mat4(item.world_from_object);
            let normal = linear.checked_inverse()?.transpose();
            let u = ObjectUniform {
                world_from_object: item.world_from_object.to_cols_array_2d(),
                normal_from_object: Mat4::from_mat3(normal).to_cols_array_2d(),
                base_color: item.material.base_color.to_array(),
                specular: [item.material.specular, item.material.shininess, 0.0, 0.0],
            };
            let (texture, filter) = item.texture.unwrap_or((&self.white, Filter::Nearest));
            let binds = (texture.content_key(), filter);
            if slots.get(i).is_none_or(|s| s.binds != binds) {
                let buffer = device.create_buffer(&wgpu::BufferDescriptor {
                    label: Some("cgar object"),
                    size: core::mem::size_of::<ObjectUniform>() as u64,
                    usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
                    mapped_at_creation: false,
                });
                let sampler =
                    &self.samplers[Filter::ALL.iter().position(|f| *f == filter).unwrap_or(0)];
                let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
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
                });
                let slot = ObjectSlot {
                    buffer,
                    group,
                    binds,
                };
                if i < slots.len() {
                    slots[i] = slot;
                } else {
                    slots.push(slot);
                }
            }
            gpu.queue
                .write_buffer(&slots[i].buffer, 0, bytemuck::bytes_of(&u));
        }
        let object_groups: Vec<wgpu::BindGroup> = slots
            .iter()
            .take(items.len())
            .map(|s| s.group.clone())
            .collect();

        // skinned meshes: the skinned pipeline, each one's joint palette and influences
        let gouraud = usize::from(shading == ShadingModel::Gouraud);
        let skinned = if items.iter().any(|i| i.mesh.skin.is_some()) {
            Some(self.skin_pipelines(gpu)?)
        } else {
            None
        };
        let mut skin_draws = Vec::with_capacity(items.len());
        for item in items {
            skin_draws.push(match (&item.mesh.skin, skinned) {
                (Some(skin), Some(pipelines)) => Some((
                    &pipelines.lit[gouraud],
                    self.palette_group(gpu, pipelines, skin)?,
                    &skin.influences,
                )),
                _ => None,
            });
        }

        // the billboards' uniform: the projection's x and y scale
        let p = camera.clip_from_camera;
        let mut points_uniform = [0f32; 40];
        points_uniform[0] = p.x_axis.x;
        points_uniform[1] = p.y_axis.y;
        gpu.queue.write_buffer(
            &self.points_uniform.0,
            0,
            bytemuck::cast_slice(&points_uniform),
        );
        let points_group = &self.points_uniform.1;
        let mut buffers = self
            .buffers
            .lock()
            .map_err(|_| RenderError::Readback("overlay buffers poisoned".into()))?;
        let (line_buf, point_buf) = &mut *buffers;
        line_buf.write(device, &gpu.queue, bytemuck::cast_slice(overlay.lines));
        point_buf.write(device, &gpu.queue, bytemuck::cast_slice(overlay.points));

        // a plain 8-bit target stores what it is given: the clear colour is encoded as the
        // shaders encode their output (see ENCODE_SRGB)
        let clear = if self.format.is_srgb() {
            background
        } else {
            let e = crate::color::srgb_from_linear;
            Vec4::new(
                e(background.x),
                e(background.y),
                e(background.z),
                background.w,
            )
        };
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
                            r: clear.x as f64,
                            g: clear.y as f64,
                            b: clear.z as f64,
                            a: clear.w as f64,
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
            if let Some((pipeline, b)) = backdrop {
                Self::draw_backdrop(&mut pass, pipeline, b);
            }
            for ((item, group), skin) in items.iter().zip(&object_groups).zip(&skin_draws) {
                match skin {
                    Some((pipeline, palette, influences)) => {
                        pass.set_pipeline(pipeline);
                        pass.set_bind_group(2, palette, &[]);
                        pass.set_vertex_buffer(1, influences.slice(..));
                    }
                    None => pass.set_pipeline(&self.lit[gouraud]),
                }
                pass.set_bind_group(0, frame_group, &[]);
                pass.set_bind_group(1, group, &[]);
                pass.set_vertex_buffer(0, item.mesh.vertices.slice(..));
                pass.set_index_buffer(item.mesh.indices.slice(..), wgpu::IndexFormat::Uint32);
                pass.draw_indexed(0..item.mesh.index_count, 0, 0..1);
            }
            if let Some(slice) = line_buf.slice() {
                pass.set_pipeline(&self.lines_pipeline);
                pass.set_bind_group(0, frame_group, &[]);
                pass.set_vertex_buffer(0, slice);
                pass.draw(0..(overlay.lines.len() as u32 / 2) * 2, 0..1);
            }
            if let Some(slice) = point_buf.slice() {
                pass.set_pipeline(match overlay.blend {
                    PointBlend::Alpha => &self.points_alpha,
                    PointBlend::Additive => &self.points_additive,
                    PointBlend::Premultiplied => &self.points_premultiplied,
                });
                pass.set_bind_group(0, frame_group, &[]);
                pass.set_bind_group(1, points_group, &[]);
                pass.set_vertex_buffer(0, slice);
                pass.draw(0..3, 0..overlay.points.len() as u32);
            }
        }
        drop(buffers);
        Ok((encoder, slots))
    }
}
