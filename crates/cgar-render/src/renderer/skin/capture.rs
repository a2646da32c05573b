//! Reading back what the skinning vertex shader computed.

use super::*;

impl Renderer {
    /// What the vertex shader makes of a skinned mesh in its current pose: each vertex's
    /// skinned position and normal in object space (normals not normalised: the LBS cofactor
    /// scales them), read back from the GPU. The same shader code as a drawn frame's
    /// (`skin_vertex` in skin.wgsl), for tests and debugging. Fails for a mesh without a skin.
    pub fn capture_skinned(&self, gpu: &Gpu, mesh: &GpuMesh) -> Result<(Vec<Vec3>, Vec<Vec3>)> {
        let skin = mesh
            .skin
            .as_ref()
            .ok_or_else(|| RenderError::Skin("capture of a mesh without a skin".into()))?;
        let pipelines = self.skin_pipelines(gpu)?;
        let device = &gpu.device;
        let n = mesh.vertex_count;
        const WIDTH: u32 = 256;
        let height = u32::try_from(n.div_ceil(WIDTH as usize))
            .map_err(|_| RenderError::Skin(format!("{n} vertices to capture")))?
            .max(1);
        self.check_size(gpu, WIDTH, height)?;
        let size_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("cgar skin capture"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 3,
                visibility: wgpu::ShaderStages::VERTEX,
                ty: wgpu::BindingType::Buffer {
                    ty: wgpu::BufferBindingType::Uniform,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            }],
        });
        let empty = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("cgar empty"),
            entries: &[],
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("cgar skin capture"),
            bind_group_layouts: &[Some(&empty), Some(&size_layout), Some(&pipelines.layout)],
            immediate_size: 0,
        });
        const CAPTURE_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba32Float;
        let target = Some(wgpu::ColorTargetState {
            format: CAPTURE_FORMAT,
            blend: None,
            write_mask: wgpu::ColorWrites::ALL,
        });
        let pipeline = device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: Some("cgar skin capture"),
            layout: Some(&layout),
            vertex: wgpu::VertexState {
                module: &pipelines.module,
                entry_point: Some("vs_capture"),
                compilation_options: Default::default(),
                buffers: &[Some(lit_vertex_layout()), Some(influence_layout())],
            },
            primitive: wgpu::PrimitiveState {
                topology: wgpu::PrimitiveTopology::PointList,
                ..Default::default()
            },
            depth_stencil: None,
            multisample: wgpu::MultisampleState::default(),
            fragment: Some(wgpu::FragmentState {
                module: &pipelines.module,
                entry_point: Some("fs_capture"),
                compilation_options: Default::default(),
                targets: &[target.clone(), target],
            }),
            multiview_mask: None,
            cache: None,
        });
        let empty_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("cgar empty"),
            layout: &empty,
            entries: &[],
        });
        let size_group = uniform_group_at(
            device,
            &size_layout,
            3,
            "cgar skin capture",
            bytemuck::cast_slice(&[WIDTH, height, 0, 0]),
        );
        let palette_group = self.palette_group(gpu, pipelines, skin)?;
        let extent = wgpu::Extent3d {
            width: WIDTH,
            height,
            depth_or_array_layers: 1,
        };
        let targets = [0, 1].map(|_| {
            device.create_texture(&wgpu::TextureDescriptor {
                label: Some("cgar skin capture"),
                size: extent,
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: CAPTURE_FORMAT,
                usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
                view_formats: &[],
            })
        });
        let views = targets
            .each_ref()
            .map(|t| t.create_view(&Default::default()));
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("cgar skin capture"),
        });
        {
            let attachment = |view| {
                Some(wgpu::RenderPassColorAttachment {
                    view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                        store: wgpu::StoreOp::Store,
                    },
                })
            };
            let mut pass = encoder.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("cgar skin capture"),
                color_attachments: &[attachment(&views[0]), attachment(&views[1])],
                depth_stencil_attachment: None,
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_pipeline(&pipeline);
            pass.set_bind_group(0, &empty_group, &[]);
            pass.set_bind_group(1, &size_group, &[]);
            pass.set_bind_group(2, &palette_group, &[]);
            pass.set_vertex_buffer(0, mesh.vertices.slice(..));
            pass.set_vertex_buffer(1, skin.influences.slice(..));
            pass.draw(0..n as u32, 0..1);
        }
        let [positions, normals] = read_back_floats(gpu, encoder, &targets, extent)?;
        Ok((positions[..n].to_vec(), normals[..n].to_vec()))
    }
}

/// Both RGBA32F targets copied out and read, as xyz per pixel.
fn read_back_floats(
    gpu: &Gpu,
    mut encoder: wgpu::CommandEncoder,
    targets: &[wgpu::Texture; 2],
    extent: wgpu::Extent3d,
) -> Result<[Vec<Vec3>; 2]> {
    // 16 bytes a pixel: rows of 256 pixels are already 256-byte aligned
    let row = extent.width * 16;
    let buffers = targets.each_ref().map(|texture| {
        let buffer = gpu.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("cgar skin capture"),
            size: u64::from(row) * u64::from(extent.height),
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        encoder.copy_texture_to_buffer(
            texture.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &buffer,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(row),
                    rows_per_image: Some(extent.height),
                },
            },
            extent,
        );
        buffer
    });
    gpu.queue.submit([encoder.finish()]);
    let mut out = [Vec::new(), Vec::new()];
    for (buffer, out) in buffers.iter().zip(&mut out) {
        let (tx, rx) = std::sync::mpsc::channel();
        buffer.slice(..).map_async(wgpu::MapMode::Read, move |r| {
            let _ = tx.send(r);
        });
        gpu.device
            .poll(wgpu::PollType::Wait {
                submission_index: None,
                timeout: None,
            })
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        rx.recv()
            .map_err(|e| RenderError::Readback(e.to_string()))?
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        let data = buffer
            .slice(..)
            .get_mapped_range()
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        let floats: &[f32] = bytemuck::cast_slice(&data);
        *out = floats
            .chunks_exact(4)
            .map(|c| Vec3::new(c[0], c[1], c[2]))
            .collect();
        drop(data);
        buffer.unmap();
    }
    Ok(out)
}
