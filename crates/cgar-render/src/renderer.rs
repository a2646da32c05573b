//! Offscreen rendering of lit meshes, read back into an image.

use bytemuck::{Pod, Zeroable};
use cgar_math::camera::GpuPipeline;
use cgar_math::matrix::CheckedInverse;
use glam::{Mat4, Vec3, Vec4};
use image::RgbaImage;
use wgpu::util::DeviceExt;

use crate::error::{RenderError, Result};
use crate::gpu::Gpu;
use crate::mesh::Mesh;
use crate::overlay::{Billboard, DynamicBuffer, LineVertex, PointBlend};
use crate::texture::{Filter, GpuTexture};

/// The colour format of offscreen targets (sRGB-encoded 8-bit, like a PNG).
pub const COLOR_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Rgba8UnormSrgb;
/// The depth format.
pub const DEPTH_FORMAT: wgpu::TextureFormat = wgpu::TextureFormat::Depth32Float;

/// One vertex as the lit pipeline reads it.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct Vertex {
    /// Position in object coordinates.
    pub position: [f32; 3],
    /// Unit normal in object coordinates.
    pub normal: [f32; 3],
    /// Texture coordinates.
    pub uv: [f32; 2],
}

#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
struct FrameUniform {
    clip_from_world: [[f32; 4]; 4],
    eye_in_world: [f32; 4],
    light_direction: [f32; 4],
    light_color: [f32; 4],
}

#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
struct ObjectUniform {
    world_from_object: [[f32; 4]; 4],
    normal_from_object: [[f32; 4]; 4],
    base_color: [f32; 4],
    specular: [f32; 4],
}

// The WGSL structs in shaders/lit.wgsl have exactly these sizes.
const _: () = assert!(core::mem::size_of::<Vertex>() == 32);
const _: () = assert!(core::mem::size_of::<FrameUniform>() == 112);
const _: () = assert!(core::mem::size_of::<ObjectUniform>() == 160);

/// A directional light.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DirectionalLight {
    /// The direction the light travels, world space. Default (−0.4, −1, −0.6).
    pub direction: Vec3,
    /// Linear RGB colour. Default white.
    pub color: Vec3,
    /// Ambient fraction in [0, 1]. Default 0.15.
    pub ambient: f32,
}

impl Default for DirectionalLight {
    fn default() -> Self {
        Self {
            direction: Vec3::new(-0.4, -1.0, -0.6),
            color: Vec3::ONE,
            ambient: 0.15,
        }
    }
}

/// Blinn-Phong material parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Material {
    /// Linear RGBA base colour. Default light grey.
    pub base_color: Vec4,
    /// Specular strength. Default 0.3.
    pub specular: f32,
    /// Blinn-Phong exponent. Default 32.
    pub shininess: f32,
}

impl Default for Material {
    fn default() -> Self {
        Self {
            base_color: Vec4::new(0.8, 0.8, 0.8, 1.0),
            specular: 0.3,
            shininess: 32.0,
        }
    }
}

/// A camera that frames a bounding box: looking at its centre from the front-right-above
/// direction (0.55, 0.45, 1) at a distance where the bounding sphere fits the vertical field
/// of view with 10 % margin; near and far planes hug the sphere.
pub fn framing_camera(
    bounds: &cgar_math::geometry::Aabb<Vec3>,
    fovy: f32,
) -> cgar_math::camera::GpuCamera {
    let (center, radius) = (bounds.center(), (bounds.extent().length() * 0.5).max(1e-6));
    let distance = radius / (0.5 * fovy).sin() * 1.1;
    let eye = center + Vec3::new(0.55, 0.45, 1.0).normalize() * distance;
    cgar_math::camera::GpuCamera {
        eye,
        target: center,
        up: Vec3::Y,
        fovy,
        near: ((distance - radius) * 0.5).max(radius * 1e-3),
        far: distance + 2.0 * radius,
    }
}

/// A mesh uploaded to the GPU.
#[derive(Debug)]
pub struct GpuMesh {
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    index_count: u32,
    vertex_count: usize,
}

impl GpuMesh {
    /// Uploads `mesh`; fails for an empty mesh.
    pub fn upload(gpu: &Gpu, mesh: &Mesh) -> Result<Self> {
        if mesh.indices.is_empty() {
            return Err(RenderError::Mesh("nothing to draw: no triangles".into()));
        }
        let n = mesh.positions.len() as u32;
        if !mesh.indices.len().is_multiple_of(3) || mesh.indices.iter().any(|&i| i >= n) {
            return Err(RenderError::Mesh(format!(
                "{} indices (need a multiple of 3, each < {n})",
                mesh.indices.len()
            )));
        }
        // the fields are public, so a hand-built mesh may lack normals: compute them
        let computed;
        let normals = if mesh.normals.len() == mesh.positions.len() {
            &mesh.normals
        } else if mesh.normals.is_empty() {
            computed = crate::mesh::vertex_normals(&mesh.positions, &mesh.indices);
            &computed
        } else {
            return Err(RenderError::Mesh(format!(
                "{} normals for {} vertices",
                mesh.normals.len(),
                mesh.positions.len()
            )));
        };
        let verts: Vec<Vertex> = mesh
            .positions
            .iter()
            .zip(normals)
            .enumerate()
            .map(|(i, (p, n))| Vertex {
                position: p.to_array(),
                normal: n.to_array(),
                uv: mesh.uvs.get(i).map_or([0.0, 0.0], |u| u.to_array()),
            })
            .collect();
        let vertices = gpu
            .device
            .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("cgar vertices"),
                contents: bytemuck::cast_slice(&verts),
                usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
            });
        let indices = gpu
            .device
            .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("cgar indices"),
                contents: bytemuck::cast_slice(&mesh.indices),
                usage: wgpu::BufferUsages::INDEX,
            });
        Ok(Self {
            vertices,
            indices,
            index_count: mesh.indices.len() as u32,
            vertex_count: verts.len(),
        })
    }

    /// Rewrites the vertex data in place (cloth, CPU-skinned meshes): same vertex count, the
    /// index buffer and the allocation are kept. Normals are recomputed from `indices` when
    /// `normals` is empty.
    pub fn update(&self, gpu: &Gpu, mesh: &Mesh) -> Result<()> {
        if mesh.positions.len() != self.vertex_count {
            return Err(RenderError::Mesh(format!(
                "update with {} vertices for a mesh of {}",
                mesh.positions.len(),
                self.vertex_count
            )));
        }
        if mesh.positions.iter().any(|p| !p.is_finite()) {
            return Err(RenderError::Mesh("non-finite vertex position".into()));
        }
        let computed;
        let normals = if mesh.normals.len() == mesh.positions.len() {
            &mesh.normals
        } else {
            computed = crate::mesh::vertex_normals(&mesh.positions, &mesh.indices);
            &computed
        };
        let verts: Vec<Vertex> = mesh
            .positions
            .iter()
            .zip(normals)
            .enumerate()
            .map(|(i, (p, n))| Vertex {
                position: p.to_array(),
                normal: n.to_array(),
                uv: mesh.uvs.get(i).map_or([0.0, 0.0], |u| u.to_array()),
            })
            .collect();
        gpu.queue
            .write_buffer(&self.vertices, 0, bytemuck::cast_slice(&verts));
        Ok(())
    }
}

/// One mesh to draw, where, and how it looks.
#[derive(Debug, Clone, Copy)]
pub struct DrawItem<'a> {
    /// The uploaded mesh.
    pub mesh: &'a GpuMesh,
    /// Its model matrix.
    pub world_from_object: Mat4,
    /// Its material.
    pub material: Material,
    /// An optional base-colour texture (multiplied with the material colour) and its filter.
    pub texture: Option<(&'a GpuTexture, Filter)>,
}

/// The pipelines (lit triangles, lines, billboards) and their layouts.
#[derive(Debug)]
pub struct Renderer {
    pipeline: wgpu::RenderPipeline,
    frame_layout: wgpu::BindGroupLayout,
    object_layout: wgpu::BindGroupLayout,
    lines_pipeline: wgpu::RenderPipeline,
    points_alpha: wgpu::RenderPipeline,
    points_additive: wgpu::RenderPipeline,
    buffers: std::sync::Mutex<(DynamicBuffer, DynamicBuffer)>,
    points_uniform_layout: wgpu::BindGroupLayout,
    samples: u32,
    white: GpuTexture,
    samplers: [wgpu::Sampler; 3],
}

/// Lines and billboards for [`Renderer::render_with`].
#[derive(Debug, Clone, Copy, Default)]
pub struct Overlay<'a> {
    /// Line vertices, two per line.
    pub lines: &'a [LineVertex],
    /// Billboards.
    pub points: &'a [Billboard],
    /// How billboards blend.
    pub blend: PointBlend,
}

/// What distinguishes the crate's render pipelines; the rest (entry points, formats, one
/// colour target, the depth format) is shared.
struct PipelineSpec<'a> {
    label: &'a str,
    layout: &'a wgpu::PipelineLayout,
    module: &'a wgpu::ShaderModule,
    buffer: wgpu::VertexBufferLayout<'a>,
    primitive: wgpu::PrimitiveState,
    blend: Option<wgpu::BlendState>,
    depth_write: bool,
    depth_compare: wgpu::CompareFunction,
}

fn build_pipeline(
    device: &wgpu::Device,
    spec: PipelineSpec<'_>,
    samples: u32,
) -> wgpu::RenderPipeline {
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(spec.label),
        layout: Some(spec.layout),
        vertex: wgpu::VertexState {
            module: spec.module,
            entry_point: Some("vs_main"),
            compilation_options: Default::default(),
            buffers: &[Some(spec.buffer)],
        },
        primitive: spec.primitive,
        depth_stencil: Some(wgpu::DepthStencilState {
            format: DEPTH_FORMAT,
            depth_write_enabled: Some(spec.depth_write),
            depth_compare: Some(spec.depth_compare),
            stencil: Default::default(),
            bias: Default::default(),
        }),
        multisample: wgpu::MultisampleState {
            count: samples,
            ..Default::default()
        },
        fragment: Some(wgpu::FragmentState {
            module: spec.module,
            entry_point: Some("fs_main"),
            compilation_options: Default::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format: COLOR_FORMAT,
                blend: spec.blend,
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    })
}

/// Validates a WGSL source with naga (clear errors on the CPU) and creates its module.
fn shader_module(
    device: &wgpu::Device,
    name: &'static str,
    source: &str,
) -> Result<wgpu::ShaderModule> {
    crate::shaders::validate(name, source)?;
    Ok(device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some(name),
        source: wgpu::ShaderSource::Wgsl(source.into()),
    }))
}

fn uniform_layout(device: &wgpu::Device, label: &str) -> wgpu::BindGroupLayout {
    device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some(label),
        entries: &[wgpu::BindGroupLayoutEntry {
            binding: 0,
            visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        }],
    })
}

impl Renderer {
    /// Builds the pipeline for offscreen targets of [`COLOR_FORMAT`].
    pub fn new(gpu: &Gpu) -> Result<Self> {
        Self::with_samples(gpu, 1)
    }

    /// [`Self::new`] with `samples`-fold multisampling (1 = off, 4 = the usual MSAA). MSAA
    /// is off by default: lavapipe's multisampling is not reliable enough for golden images.
    pub fn with_samples(gpu: &Gpu, samples: u32) -> Result<Self> {
        if !matches!(samples, 1 | 4) {
            return Err(RenderError::Mesh(format!(
                "{samples}× multisampling is not supported (use 1 or 4)"
            )));
        }
        let device = &gpu.device;
        let module = shader_module(device, "lit.wgsl", crate::shaders::LIT)?;
        let frame_layout = uniform_layout(device, "cgar frame");
        let object_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("cgar object"),
            entries: &[
                wgpu::BindGroupLayoutEntry {
                    binding: 0,
                    visibility: wgpu::ShaderStages::VERTEX_FRAGMENT,
                    ty: wgpu::BindingType::Buffer {
                        ty: wgpu::BufferBindingType::Uniform,
                        has_dynamic_offset: false,
                        min_binding_size: None,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 1,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Texture {
                        sample_type: wgpu::TextureSampleType::Float { filterable: true },
                        view_dimension: wgpu::TextureViewDimension::D2,
                        multisampled: false,
                    },
                    count: None,
                },
                wgpu::BindGroupLayoutEntry {
                    binding: 2,
                    visibility: wgpu::ShaderStages::FRAGMENT,
                    ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
                    count: None,
                },
            ],
        });
        let points_uniform_layout = uniform_layout(device, "cgar points");
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("cgar lit"),
            bind_group_layouts: &[Some(&frame_layout), Some(&object_layout)],
            immediate_size: 0,
        });
        let pipeline = build_pipeline(
            device,
            PipelineSpec {
                label: "cgar lit",
                layout: &layout,
                module: &module,
                buffer: wgpu::VertexBufferLayout {
                    array_stride: core::mem::size_of::<Vertex>() as u64,
                    step_mode: wgpu::VertexStepMode::Vertex,
                    attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x2],
                },
                primitive: wgpu::PrimitiveState {
                    cull_mode: Some(wgpu::Face::Back),
                    ..Default::default()
                },
                blend: None,
                depth_write: true,
                depth_compare: wgpu::CompareFunction::Less,
            },
            samples,
        );
        let lines_module = shader_module(device, "lines.wgsl", crate::shaders::LINES)?;
        let points_module = shader_module(device, "points.wgsl", crate::shaders::POINTS)?;
        let lines_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("cgar lines"),
            bind_group_layouts: &[Some(&frame_layout)],
            immediate_size: 0,
        });
        let points_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("cgar points"),
            bind_group_layouts: &[Some(&frame_layout), Some(&points_uniform_layout)],
            immediate_size: 0,
        });
        let line_buffer = wgpu::VertexBufferLayout {
            array_stride: core::mem::size_of::<LineVertex>() as u64,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x4],
        };
        const POINT_ATTRIBUTES: [wgpu::VertexAttribute; 3] =
            wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32, 2 => Float32x4];
        let point_buffer = || wgpu::VertexBufferLayout {
            array_stride: core::mem::size_of::<Billboard>() as u64,
            step_mode: wgpu::VertexStepMode::Instance,
            attributes: &POINT_ATTRIBUTES,
        };
        let lines_pipeline = build_pipeline(
            device,
            PipelineSpec {
                label: "cgar lines",
                layout: &lines_layout,
                module: &lines_module,
                buffer: line_buffer,
                primitive: wgpu::PrimitiveState {
                    topology: wgpu::PrimitiveTopology::LineList,
                    ..Default::default()
                },
                blend: None,
                depth_write: true,
                depth_compare: wgpu::CompareFunction::LessEqual,
            },
            samples,
        );
        let additive = wgpu::BlendState {
            color: wgpu::BlendComponent {
                src_factor: wgpu::BlendFactor::SrcAlpha,
                dst_factor: wgpu::BlendFactor::One,
                operation: wgpu::BlendOperation::Add,
            },
            alpha: wgpu::BlendComponent {
                src_factor: wgpu::BlendFactor::One,
                dst_factor: wgpu::BlendFactor::One,
                operation: wgpu::BlendOperation::Add,
            },
        };
        // billboards test depth but do not write it, so overlapping sprites all show
        let points_alpha = build_pipeline(
            device,
            PipelineSpec {
                label: "cgar points alpha",
                layout: &points_layout,
                module: &points_module,
                buffer: point_buffer(),
                primitive: wgpu::PrimitiveState {
                    topology: wgpu::PrimitiveTopology::TriangleList,
                    ..Default::default()
                },
                blend: Some(wgpu::BlendState::ALPHA_BLENDING),
                depth_write: false,
                depth_compare: wgpu::CompareFunction::LessEqual,
            },
            samples,
        );
        let points_additive = build_pipeline(
            device,
            PipelineSpec {
                label: "cgar points additive",
                layout: &points_layout,
                module: &points_module,
                buffer: point_buffer(),
                primitive: wgpu::PrimitiveState {
                    topology: wgpu::PrimitiveTopology::TriangleList,
                    ..Default::default()
                },
                blend: Some(additive),
                depth_write: false,
                depth_compare: wgpu::CompareFunction::LessEqual,
            },
            samples,
        );
        Ok(Self {
            pipeline,
            frame_layout,
            object_layout,
            lines_pipeline,
            points_alpha,
            points_additive,
            white: GpuTexture::upload(
                gpu,
                &image::RgbaImage::from_pixel(1, 1, image::Rgba([255; 4])),
            )?,
            samplers: Filter::ALL.map(|f| f.sampler(device)),
            points_uniform_layout,
            samples,
            buffers: std::sync::Mutex::new((
                DynamicBuffer::new(wgpu::BufferUsages::VERTEX),
                DynamicBuffer::new(wgpu::BufferUsages::VERTEX),
            )),
        })
    }

    /// How often the line and billboard buffers were (re)allocated so far.
    pub fn overlay_reallocations(&self) -> (usize, usize) {
        match self.buffers.lock() {
            Ok(b) => (b.0.reallocations(), b.1.reallocations()),
            Err(_) => (0, 0),
        }
    }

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
        let (width, height) = (camera.width, camera.height);
        let limit = gpu.device.limits().max_texture_dimension_2d;
        if width == 0 || height == 0 || width > limit || height > limit {
            return Err(RenderError::TargetSize {
                width,
                height,
                limit,
            });
        }
        let device = &gpu.device;
        let extent = wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        };
        let color = device.create_texture(&wgpu::TextureDescriptor {
            label: Some("cgar color"),
            size: extent,
            mip_level_count: 1,
            sample_count: 1,
            dimension: wgpu::TextureDimension::D2,
            format: COLOR_FORMAT,
            usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            view_formats: &[],
        });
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
        let color_view = color.create_view(&Default::default());
        let depth_view = depth.create_view(&Default::default());
        // with MSAA the pass renders into a multisampled texture resolved into `color`
        let msaa_view = (self.samples > 1).then(|| {
            device
                .create_texture(&wgpu::TextureDescriptor {
                    label: Some("cgar msaa"),
                    size: extent,
                    mip_level_count: 1,
                    sample_count: self.samples,
                    dimension: wgpu::TextureDimension::D2,
                    format: COLOR_FORMAT,
                    usage: wgpu::TextureUsages::RENDER_ATTACHMENT,
                    view_formats: &[],
                })
                .create_view(&Default::default())
        });

        let frame = FrameUniform {
            clip_from_world: camera.clip_from_world().to_cols_array_2d(),
            eye_in_world: eye.extend(1.0).to_array(),
            light_direction: light
                .direction
                .normalize_or(Vec3::NEG_Y)
                .extend(0.0)
                .to_array(),
            light_color: light.color.extend(light.ambient.clamp(0.0, 1.0)).to_array(),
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
                    view: msaa_view.as_ref().unwrap_or(&color_view),
                    depth_slice: None,
                    resolve_target: msaa_view.as_ref().map(|_| &color_view),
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
        read_back(gpu, encoder, &color, width, height)
    }
}

/// A uniform buffer holding `bytes` and its one-entry bind group.
fn uniform_group(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    label: &str,
    bytes: &[u8],
) -> wgpu::BindGroup {
    let buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some(label),
        contents: bytes,
        usage: wgpu::BufferUsages::UNIFORM,
    });
    device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some(label),
        layout,
        entries: &[wgpu::BindGroupEntry {
            binding: 0,
            resource: buffer.as_entire_binding(),
        }],
    })
}

/// Copies `texture` (RGBA8) into a buffer whose rows are padded to wgpu's 256-byte alignment
/// and unpads them into an image.
fn read_back(
    gpu: &Gpu,
    mut encoder: wgpu::CommandEncoder,
    texture: &wgpu::Texture,
    width: u32,
    height: u32,
) -> Result<RgbaImage> {
    let unpadded = width * 4;
    let align = wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    let padded = unpadded.div_ceil(align) * align;
    let buffer = gpu.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("cgar readback"),
        size: padded as u64 * height as u64,
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    encoder.copy_texture_to_buffer(
        wgpu::TexelCopyTextureInfo {
            texture,
            mip_level: 0,
            origin: wgpu::Origin3d::ZERO,
            aspect: wgpu::TextureAspect::All,
        },
        wgpu::TexelCopyBufferInfo {
            buffer: &buffer,
            layout: wgpu::TexelCopyBufferLayout {
                offset: 0,
                bytes_per_row: Some(padded),
                rows_per_image: Some(height),
            },
        },
        wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        },
    );
    gpu.queue.submit([encoder.finish()]);
    let slice = buffer.slice(..);
    let (tx, rx) = std::sync::mpsc::channel();
    slice.map_async(wgpu::MapMode::Read, move |r| {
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
    let data = slice
        .get_mapped_range()
        .map_err(|e| RenderError::Readback(e.to_string()))?;
    let mut pixels = Vec::with_capacity((unpadded * height) as usize);
    for row in data.chunks_exact(padded as usize) {
        pixels.extend_from_slice(&row[..unpadded as usize]);
    }
    drop(data);
    buffer.unmap();
    RgbaImage::from_raw(width, height, pixels)
        .ok_or_else(|| RenderError::Readback("image size mismatch".into()))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::golden::{Tolerance, check};
    use crate::gpu::gpu_or_skip;
    use crate::overlay::{Billboard, LineVertex, PointBlend};
    use cgar_math::camera::GpuCamera;

    fn cube_scene(gpu: &Gpu, width: u32, height: u32) -> (RgbaImage, GpuPipeline, Mat4) {
        let renderer = Renderer::new(gpu).unwrap();
        let cube = GpuMesh::upload(gpu, &Mesh::cube(0.5)).unwrap();
        let camera = GpuCamera {
            eye: Vec3::new(1.6, 1.2, 2.2),
            target: Vec3::ZERO,
            fovy: 45f32.to_radians(),
            ..Default::default()
        };
        let pipe = GpuPipeline::new(&camera, width, height).unwrap();
        let model = Mat4::from_rotation_y(0.3);
        let item = DrawItem {
            mesh: &cube,
            world_from_object: model,
            material: Material {
                base_color: Vec4::new(0.9, 0.45, 0.2, 1.0),
                ..Default::default()
            },
            texture: None,
        };
        let img = renderer
            .render(
                gpu,
                &pipe,
                camera.eye,
                &DirectionalLight::default(),
                Vec4::new(0.02, 0.02, 0.03, 1.0),
                &[item],
            )
            .unwrap();
        (img, pipe, model)
    }

    /// The lit cube against its golden image. Tolerance: lavapipe and hardware rasterisers
    /// agree on interior pixels to a few 8-bit steps (float precision of pow/normalize) but
    /// may differ on edge pixels by coverage rules, which the 99th percentile absorbs.
    #[test]
    fn lit_cube_matches_its_golden_image() {
        let Some(gpu) = gpu_or_skip("lit_cube_matches_its_golden_image") else {
            return;
        };
        eprintln!("rendering on {}", gpu.describe());
        let (img, _, _) = cube_scene(&gpu, 256, 256);
        let c = check("lit-cube", &img, Tolerance { mean: 1.0, p99: 12 })
            .unwrap_or_else(|e| panic!("{e}"));
        eprintln!("lit-cube: {c:?}");
    }

    /// The renderer and cgar-math agree on where things land: the silhouette's bounding box
    /// is the bounding box of the projected corners, within a pixel.
    #[test]
    fn silhouette_matches_the_math_pipeline() {
        let Some(gpu) = gpu_or_skip("silhouette_matches_the_math_pipeline") else {
            return;
        };
        let (w, h) = (200, 150);
        let (img, pipe, model) = cube_scene(&gpu, w, h);
        let (mut lo, mut hi) = (glam::Vec2::splat(f32::MAX), glam::Vec2::splat(f32::MIN));
        for p in &Mesh::cube(0.5).positions {
            let px = pipe.project(model.transform_point3(*p)).unwrap().pixel;
            lo = lo.min(px);
            hi = hi.max(px);
        }
        let (mut rlo, mut rhi) = ((u32::MAX, u32::MAX), (0u32, 0u32));
        for (x, y, p) in img.enumerate_pixels() {
            if p.0[0] > 40 {
                rlo = (rlo.0.min(x), rlo.1.min(y));
                rhi = (rhi.0.max(x), rhi.1.max(y));
            }
        }
        // pixel (i, j) covers [i, i+1) × [j, j+1): covered pixels span floor(lo) .. ceil(hi) − 1
        assert!(
            (rlo.0 as f32 - lo.x.floor()).abs() <= 1.0
                && (rlo.1 as f32 - lo.y.floor()).abs() <= 1.0,
            "{rlo:?} vs {lo}"
        );
        assert!(
            (rhi.0 as f32 - (hi.x.ceil() - 1.0)).abs() <= 1.0
                && (rhi.1 as f32 - (hi.y.ceil() - 1.0)).abs() <= 1.0,
            "{rhi:?} vs {hi}"
        );
    }

    /// Axes as lines and a ring of billboards, alpha and additive, against golden images
    /// (same tolerance as the lit cube). Rewriting the overlay every frame does not reallocate.
    #[test]
    fn lines_and_points_match_their_golden_images() {
        let Some(gpu) = gpu_or_skip("lines_and_points_match_their_golden_images") else {
            return;
        };
        let renderer = Renderer::new(&gpu).unwrap();
        let camera = GpuCamera {
            eye: Vec3::new(1.5, 1.2, 2.5),
            target: Vec3::ZERO,
            fovy: 50f32.to_radians(),
            ..Default::default()
        };
        let pipe = GpuPipeline::new(&camera, 192, 144).unwrap();
        let mut lines = Vec::new();
        for (axis, color) in [
            (Vec3::X, [1.0, 0.1, 0.1, 1.0]),
            (Vec3::Y, [0.1, 1.0, 0.1, 1.0]),
            (Vec3::Z, [0.2, 0.4, 1.0, 1.0]),
        ] {
            lines.push(LineVertex {
                position: [0.0; 3],
                color,
            });
            lines.push(LineVertex {
                position: axis.to_array(),
                color,
            });
        }
        let points: Vec<Billboard> = (0..24)
            .map(|i| {
                let a = i as f32 / 24.0 * core::f32::consts::TAU;
                Billboard {
                    center: [0.8 * a.cos(), 0.3, 0.8 * a.sin()],
                    size: 0.18,
                    color: [1.0, 0.5 + 0.02 * i as f32, 0.1, 0.7],
                }
            })
            .collect();
        for (blend, golden) in [
            (PointBlend::Alpha, "points-alpha"),
            (PointBlend::Additive, "points-additive"),
        ] {
            let img = renderer
                .render_with(
                    &gpu,
                    &pipe,
                    camera.eye,
                    &DirectionalLight::default(),
                    Vec4::new(0.02, 0.02, 0.03, 1.0),
                    &[],
                    Overlay {
                        lines: &lines,
                        points: &points,
                        blend,
                    },
                )
                .unwrap();
            check(golden, &img, Tolerance { mean: 1.0, p99: 12 }).unwrap_or_else(|e| panic!("{e}"));
        }
        // the second frame reused the buffers of the first
        assert_eq!(renderer.overlay_reallocations(), (1, 1));
        // the projected origin is where the three axes meet: a line pixel
        let img = renderer
            .render_with(
                &gpu,
                &pipe,
                camera.eye,
                &DirectionalLight::default(),
                Vec4::ZERO,
                &[],
                Overlay {
                    lines: &lines,
                    points: &[],
                    blend: PointBlend::Alpha,
                },
            )
            .unwrap();
        let o = pipe.project(Vec3::X * 0.5).unwrap().pixel;
        let px = img.get_pixel(o.x as u32, o.y as u32).0;
        assert!(
            px[0] > 150,
            "the x axis is drawn where cgar-math projects it: {px:?}"
        );
    }

    /// A checkerboard plane receding to the horizon under each filter: nearest and bilinear
    /// alias in the distance (moiré), trilinear fades to grey. Same tolerance as the lit cube.
    #[test]
    fn textured_plane_under_each_filter_matches_its_golden_image() {
        use crate::texture::{Filter, GpuTexture};
        let Some(gpu) = gpu_or_skip("textured_plane_under_each_filter_matches_its_golden_image")
        else {
            return;
        };
        let renderer = Renderer::new(&gpu).unwrap();
        let checker = image::RgbaImage::from_fn(64, 64, |x, y| {
            if (x / 8 + y / 8) % 2 == 0 {
                image::Rgba([240, 240, 240, 255])
            } else {
                image::Rgba([20, 20, 20, 255])
            }
        });
        let texture = GpuTexture::upload(&gpu, &checker).unwrap();
        assert_eq!(texture.mip_levels, 7);
        let plane = GpuMesh::upload(&gpu, &Mesh::plane(8.0, 1, 12.0).unwrap()).unwrap();
        let camera = GpuCamera {
            eye: Vec3::new(0.0, 0.35, 3.9),
            target: Vec3::new(0.0, 0.0, -2.0),
            fovy: 50f32.to_radians(),
            ..Default::default()
        };
        let pipe = GpuPipeline::new(&camera, 192, 128).unwrap();
        let light = DirectionalLight {
            direction: Vec3::NEG_Y,
            ambient: 1.0,
            ..Default::default()
        };
        let mut images = Vec::new();
        for (filter, golden) in [
            (Filter::Nearest, "plane-nearest"),
            (Filter::Bilinear, "plane-bilinear"),
            (Filter::Trilinear, "plane-trilinear"),
        ] {
            let item = DrawItem {
                mesh: &plane,
                world_from_object: Mat4::IDENTITY,
                material: Material {
                    base_color: Vec4::ONE,
                    specular: 0.0,
                    ..Default::default()
                },
                texture: Some((&texture, filter)),
            };
            let img = renderer
                .render(
                    &gpu,
                    &pipe,
                    camera.eye,
                    &light,
                    Vec4::new(0.3, 0.5, 0.8, 1.0),
                    &[item],
                )
                .unwrap();
            check(golden, &img, Tolerance { mean: 1.0, p99: 12 }).unwrap_or_else(|e| panic!("{e}"));
            images.push(img);
        }
        // far away (the rows just below the horizon) trilinear is smoother than nearest:
        // less contrast between neighbouring pixels
        let roughness = |img: &RgbaImage| -> f64 {
            let y0 = (0..img.height())
                .find(|&y| img.get_pixel(96, y).0[2] < 150)
                .unwrap_or(40);
            let mut s = 0.0;
            for y in y0..y0 + 8 {
                for x in 1..img.width() {
                    s += (img.get_pixel(x, y).0[0] as f64 - img.get_pixel(x - 1, y).0[0] as f64)
                        .abs();
                }
            }
            s
        };
        assert!(
            roughness(&images[2]) < 0.5 * roughness(&images[0]),
            "{} vs {}",
            roughness(&images[2]),
            roughness(&images[0])
        );
    }

    /// 4× MSAA smooths edges: more distinct grey levels along the silhouette than without.
    /// (Not a golden image: lavapipe's multisampling is not reliable enough for one.)
    #[test]
    fn msaa_smooths_edges() {
        let Some(gpu) = gpu_or_skip("msaa_smooths_edges") else {
            return;
        };
        let (plain, _, _) = cube_scene(&gpu, 96, 96);
        let msaa_renderer = Renderer::with_samples(&gpu, 4).unwrap();
        let cube = GpuMesh::upload(&gpu, &Mesh::cube(0.5)).unwrap();
        let camera = GpuCamera {
            eye: Vec3::new(1.6, 1.2, 2.2),
            target: Vec3::ZERO,
            fovy: 45f32.to_radians(),
            ..Default::default()
        };
        let pipe = GpuPipeline::new(&camera, 96, 96).unwrap();
        let item = DrawItem {
            mesh: &cube,
            world_from_object: Mat4::from_rotation_y(0.3),
            material: Material {
                base_color: Vec4::new(0.9, 0.45, 0.2, 1.0),
                ..Default::default()
            },
            texture: None,
        };
        let msaa = msaa_renderer
            .render(
                &gpu,
                &pipe,
                camera.eye,
                &DirectionalLight::default(),
                Vec4::new(0.02, 0.02, 0.03, 1.0),
                &[item],
            )
            .unwrap();
        let levels = |img: &RgbaImage| {
            img.pixels()
                .map(|p| p.0[0])
                .collect::<std::collections::BTreeSet<_>>()
                .len()
        };
        assert!(
            levels(&msaa) > levels(&plain),
            "{} vs {}",
            levels(&msaa),
            levels(&plain)
        );
        assert!(Renderer::with_samples(&gpu, 3).is_err());
    }

    #[test]
    fn odd_sizes_zero_sizes_and_empty_scenes() {
        let Some(gpu) = gpu_or_skip("odd_sizes_zero_sizes_and_empty_scenes") else {
            return;
        };
        // 67 × 33: rows of 268 bytes are padded to 512 in the readback buffer
        let (img, _, _) = cube_scene(&gpu, 67, 33);
        assert_eq!(img.dimensions(), (67, 33));
        assert!(img.pixels().any(|p| p.0[0] > 100), "the cube is visible");
        let renderer = Renderer::new(&gpu).unwrap();
        let pipe = GpuPipeline::new(&GpuCamera::default(), 16, 8).unwrap();
        let empty = renderer
            .render(
                &gpu,
                &pipe,
                Vec3::Z,
                &DirectionalLight::default(),
                Vec4::new(1.0, 0.0, 0.0, 1.0),
                &[],
            )
            .unwrap();
        assert!(empty.pixels().all(|p| p.0 == [255, 0, 0, 255]));
        let mut zero = pipe;
        zero.width = 0;
        assert!(matches!(
            renderer.render(
                &gpu,
                &zero,
                Vec3::Z,
                &DirectionalLight::default(),
                Vec4::ONE,
                &[]
            ),
            Err(RenderError::TargetSize { .. })
        ));
        assert!(GpuMesh::upload(&gpu, &Mesh::default()).is_err());
    }
}
