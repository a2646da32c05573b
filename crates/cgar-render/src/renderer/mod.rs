//! Lit meshes, lines and billboards in one render pass, into an image read back from the GPU
//! or into any texture view.
//!
//! One lit cube to an image: upload a [`Mesh`] as a [`GpuMesh`], say where it goes and how it
//! looks in a [`DrawItem`], and render a [`Frame`] of it from a [`GpuPipeline`] camera.
//!
//! ```
//! use cgar_render::gpu::Gpu;
//! use cgar_render::mesh::Mesh;
//! use cgar_render::renderer::{DrawItem, Frame, GpuMesh, Material, Renderer};
//! use cgar_render::math::camera::{GpuCamera, GpuPipeline};
//! use cgar_render::math::glam::{Mat4, Vec3, Vec4};
//! # let Some(gpu) = cgar_render::gpu::gpu_or_skip("the renderer doc example") else { return Ok(()) };
//! // let gpu = Gpu::new()?;
//! let renderer = Renderer::new(&gpu)?;
//! let cube = GpuMesh::upload(&gpu, &Mesh::cube(0.5))?;
//! let item = DrawItem {
//!     mesh: &cube,
//!     world_from_object: Mat4::from_rotation_y(0.5),
//!     material: Material { base_color: Vec4::new(0.9, 0.3, 0.2, 1.0), ..Material::default() },
//!     texture: None,
//! };
//! let camera = GpuCamera { eye: Vec3::new(1.5, 1.5, 3.0), target: Vec3::ZERO, ..GpuCamera::default() };
//! let pipeline = GpuPipeline::new(&camera, 128, 96)?;
//! // the default directional light, an opaque black background (linear RGBA)
//! let items = [item];
//! let frame = Frame::new(pipeline).with_items(&items).with_background(Vec4::new(0.0, 0.0, 0.0, 1.0));
//! let image = renderer.render(&gpu, &frame)?;
//! let centre = image.get_pixel(64, 48).0;
//! assert!(centre[0] > centre[2], "the cube is red-orange: {centre:?}");
//! assert_eq!(image.get_pixel(0, 0).0, [0, 0, 0, 255]);
//! # let _ = Gpu::describe;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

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
    // xyz position, w range (m)
    point_position: [[f32; 4]; MAX_POINT_LIGHTS],
    // rgb colour × intensity
    point_color: [[f32; 4]; MAX_POINT_LIGHTS],
    // x = number of point lights
    point_count: [u32; 4],
}

/// The most point lights one frame takes.
pub const MAX_POINT_LIGHTS: usize = 4;

/// A point light: inverse-square falloff, windowed to zero at `range` (the smooth
/// (1 − (d/r)⁴)² window of physically based renderers), Blinn-Phong like the directional
/// light — beyond the lecture's single light.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct PointLight {
    /// World position, m.
    pub position: Vec3,
    /// Linear RGB colour.
    pub color: Vec3,
    /// Intensity: the irradiance factor at 1 m. Default 1.
    pub intensity: f32,
    /// Distance at which the light reaches zero, m. Default 10.
    pub range: f32,
}

impl Default for PointLight {
    fn default() -> Self {
        Self {
            position: Vec3::new(0.0, 2.0, 0.0),
            color: Vec3::ONE,
            intensity: 1.0,
            range: 10.0,
        }
    }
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
const _: () = assert!(core::mem::size_of::<FrameUniform>() == 256);
const _: () = assert!(core::mem::size_of::<ObjectUniform>() == 160);

/// A directional light.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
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
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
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
    /// The lit pipeline, by `usize::from(gouraud)` (see [`lit_pipelines`]).
    lit: [wgpu::RenderPipeline; 2],
    frame_layout: wgpu::BindGroupLayout,
    object_layout: wgpu::BindGroupLayout,
    lines_pipeline: wgpu::RenderPipeline,
    points_alpha: wgpu::RenderPipeline,
    points_additive: wgpu::RenderPipeline,
    points_premultiplied: wgpu::RenderPipeline,
    buffers: std::sync::Mutex<(DynamicBuffer, DynamicBuffer)>,
    samples: u32,
    format: wgpu::TextureFormat,
    white: GpuTexture,
    samplers: [wgpu::Sampler; Filter::ALL.len()],
    readbacks: std::sync::atomic::AtomicUsize,
    /// Depth and MSAA attachments of recent frame sizes: (size, depth, msaa).
    attachments: std::sync::Mutex<AttachmentCache>,
    /// The frame's and the billboards' uniform buffers and bind groups, rewritten each frame
    /// (under the lock of `objects`, held from the first write to the submit).
    frame_uniform: (wgpu::Buffer, wgpu::BindGroup),
    points_uniform: (wgpu::Buffer, wgpu::BindGroup),
    /// Each drawn item's uniform buffer and bind group, kept across frames (slot i: item i).
    objects: std::sync::Mutex<Vec<ObjectSlot>>,
    /// Where the skinned pipeline reads the joints.
    skin_palette: SkinPalette,
    /// The skinned pipelines, made when the first skinned mesh is drawn.
    skin: std::sync::OnceLock<skin::SkinPipelines>,
    /// The backdrop pipelines, made with the first backdrop.
    backdrop: std::sync::OnceLock<backdrop::BackdropPipelines>,
}

type AttachmentCache = Vec<((u32, u32), wgpu::TextureView, Option<wgpu::TextureView>)>;

/// An item's uniform buffer and its bind group with the texture and filter it binds.
#[derive(Debug)]
struct ObjectSlot {
    buffer: wgpu::Buffer,
    group: wgpu::BindGroup,
    /// The texture's content key and the filter.
    binds: (u64, Filter),
}

/// Lines and billboards of a [`Frame`], drawn after its meshes.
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
#[derive(Clone, Copy)]
struct PipelineSpec<'a> {
    label: &'a str,
    layout: &'a wgpu::PipelineLayout,
    module: &'a wgpu::ShaderModule,
    /// The vertex entry point.
    vertex: &'a str,
    /// The vertex stage's pipeline constants.
    vertex_constants: &'a [(&'a str, f64)],
    buffers: &'a [Option<wgpu::VertexBufferLayout<'a>>],
    primitive: wgpu::PrimitiveState,
    blend: Option<wgpu::BlendState>,
    depth_write: bool,
    depth_compare: wgpu::CompareFunction,
    /// The fragment entry point.
    fragment: &'a str,
}

impl<'a> PipelineSpec<'a> {
    /// Opaque, back-face culled, depth-tested triangles shaded by `fs_main`: the lit pipeline
    /// and its skinned variant differ only in their vertex stage.
    fn lit(
        label: &'a str,
        layout: &'a wgpu::PipelineLayout,
        module: &'a wgpu::ShaderModule,
        vertex: &'a str,
        buffers: &'a [Option<wgpu::VertexBufferLayout<'a>>],
    ) -> Self {
        Self {
            label,
            layout,
            module,
            vertex,
            vertex_constants: &[],
            buffers,
            primitive: wgpu::PrimitiveState {
                cull_mode: Some(wgpu::Face::Back),
                ..Default::default()
            },
            blend: None,
            depth_write: true,
            depth_compare: wgpu::CompareFunction::Less,
            fragment: "fs_main",
        }
    }
}

/// A lit pipeline's two vertex stages, indexed by `usize::from(gouraud)`: lighting left to
/// the fragments (per pixel, flat) or done per vertex (Gouraud), chosen by lit.wgsl's
/// `GOURAUD` constant (lit.wgsl says why not by a uniform).
fn lit_pipelines(
    device: &wgpu::Device,
    spec: PipelineSpec<'_>,
    target: (u32, wgpu::TextureFormat),
) -> [wgpu::RenderPipeline; 2] {
    [false, true].map(|gouraud| {
        let constants = [("GOURAUD", f64::from(u8::from(gouraud)))];
        build_pipeline(
            device,
            PipelineSpec {
                vertex_constants: &constants,
                ..spec
            },
            target,
        )
    })
}

fn build_pipeline(
    device: &wgpu::Device,
    spec: PipelineSpec<'_>,
    (samples, format): (u32, wgpu::TextureFormat),
) -> wgpu::RenderPipeline {
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(spec.label),
        layout: Some(spec.layout),
        vertex: wgpu::VertexState {
            module: spec.module,
            entry_point: Some(spec.vertex),
            compilation_options: wgpu::PipelineCompilationOptions {
                constants: spec.vertex_constants,
                ..Default::default()
            },
            buffers: spec.buffers,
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
            entry_point: Some(spec.fragment),
            compilation_options: wgpu::PipelineCompilationOptions {
                constants: &[("ENCODE_SRGB", f64::from(u8::from(!format.is_srgb())))],
                ..Default::default()
            },
            targets: &[Some(wgpu::ColorTargetState {
                format,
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
        Self::with_format(gpu, COLOR_FORMAT, samples)
    }

    /// A renderer whose pipelines draw into textures of `format` — a window surface's format
    /// (`Bgra8UnormSrgb` on most desktops) for [`Self::render_into`]; offscreen frames
    /// ([`Self::render`]) come back as RGBA whichever of the four it is. For the plain
    /// `Rgba8Unorm`/`Bgra8Unorm` (a WebGL2 texture egui shows, which cannot have an sRGB view)
    /// the shaders and the clear colour encode sRGB themselves, so the stored bytes are the
    /// same; blending then happens on encoded values.
    pub fn with_format(gpu: &Gpu, format: wgpu::TextureFormat, samples: u32) -> Result<Self> {
        if !matches!(
            format,
            wgpu::TextureFormat::Rgba8UnormSrgb
                | wgpu::TextureFormat::Bgra8UnormSrgb
                | wgpu::TextureFormat::Rgba8Unorm
                | wgpu::TextureFormat::Bgra8Unorm
        ) {
            return Err(RenderError::UnsupportedTarget(format!(
                "colour format {format:?} (use an 8-bit RGBA/BGRA format)"
            )));
        }
        if !matches!(samples, 1 | 4) {
            return Err(RenderError::UnsupportedTarget(format!(
                "{samples}× multisampling (use 1 or 4)"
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
        let lit = lit_pipelines(
            device,
            PipelineSpec::lit(
                "cgar lit",
                &layout,
                &module,
                "vs_main",
                &[Some(lit_vertex_layout())],
            ),
            (samples, format),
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
                vertex: "vs_main",
                vertex_constants: &[],
                buffers: &[Some(line_buffer)],
                primitive: wgpu::PrimitiveState {
                    topology: wgpu::PrimitiveTopology::LineList,
                    ..Default::default()
                },
                blend: None,
                depth_write: true,
                depth_compare: wgpu::CompareFunction::LessEqual,
                fragment: "fs_main",
            },
            (samples, format),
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
        let points = |label: &str, blend: wgpu::BlendState, fragment: &str| {
            build_pipeline(
                device,
                PipelineSpec {
                    label,
                    layout: &points_layout,
                    module: &points_module,
                    vertex: "vs_main",
                    vertex_constants: &[],
                    buffers: &[Some(point_buffer())],
                    primitive: wgpu::PrimitiveState {
                        topology: wgpu::PrimitiveTopology::TriangleList,
                        ..Default::default()
                    },
                    blend: Some(blend),
                    depth_write: false,
                    depth_compare: wgpu::CompareFunction::LessEqual,
                    fragment,
                },
                (samples, format),
            )
        };
        let points_alpha = points(
            "cgar points alpha",
            wgpu::BlendState::ALPHA_BLENDING,
            "fs_main",
        );
        let points_additive = points("cgar points additive", additive, "fs_main");
        // premultiplied "over": a sprite adds its (emitted) colour and hides (1 − α) of what is
        // behind, so many sprites of one colour converge to that colour instead of white
        let points_premultiplied = points(
            "cgar points premultiplied",
            wgpu::BlendState::PREMULTIPLIED_ALPHA_BLENDING,
            "fs_premultiplied",
        );
        let frame_uniform = uniform_slot(
            device,
            &frame_layout,
            "cgar frame",
            core::mem::size_of::<FrameUniform>(),
        );
        // the billboards' uniform: 40 floats (the projection's scale and padding)
        let points_uniform = uniform_slot(device, &points_uniform_layout, "cgar points", 160);
        Ok(Self {
            lit,
            points_premultiplied,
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
            samples,
            format,
            buffers: std::sync::Mutex::new((
                DynamicBuffer::new(wgpu::BufferUsages::VERTEX),
                DynamicBuffer::new(wgpu::BufferUsages::VERTEX),
            )),
            readbacks: std::sync::atomic::AtomicUsize::new(0),
            attachments: std::sync::Mutex::new(Vec::new()),
            frame_uniform,
            points_uniform,
            objects: std::sync::Mutex::new(Vec::new()),
            skin_palette: SkinPalette::best(gpu),
            skin: std::sync::OnceLock::new(),
            backdrop: std::sync::OnceLock::new(),
        })
    }

    /// The colour format the pipelines draw into.
    pub fn format(&self) -> wgpu::TextureFormat {
        self.format
    }

    /// How often the line and billboard buffers were (re)allocated so far.
    pub fn overlay_reallocations(&self) -> (usize, usize) {
        match self.buffers.lock() {
            Ok(b) => (b.0.reallocations(), b.1.reallocations()),
            Err(_) => (0, 0),
        }
    }
}

/// A uniform buffer holding `bytes` and its one-entry bind group at `binding`.
fn uniform_group_at(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    binding: u32,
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
            binding,
            resource: buffer.as_entire_binding(),
        }],
    })
}

/// A uniform buffer of `size` bytes, written before each use, and its one-entry bind group.
fn uniform_slot(
    device: &wgpu::Device,
    layout: &wgpu::BindGroupLayout,
    label: &str,
    size: usize,
) -> (wgpu::Buffer, wgpu::BindGroup) {
    let buffer = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size: size as u64,
        usage: wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let group = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some(label),
        layout,
        entries: &[wgpu::BindGroupEntry {
            binding: 0,
            resource: buffer.as_entire_binding(),
        }],
    });
    (buffer, group)
}

/// The lit pipeline's vertex buffer: position, normal, uv.
fn lit_vertex_layout() -> wgpu::VertexBufferLayout<'static> {
    const ATTRIBUTES: [wgpu::VertexAttribute; 3] =
        wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x2];
    wgpu::VertexBufferLayout {
        array_stride: core::mem::size_of::<Vertex>() as u64,
        step_mode: wgpu::VertexStepMode::Vertex,
        attributes: &ATTRIBUTES,
    }
}

/// A frame drawn and on its way back from the GPU ([`Renderer::render_pending`]): the copy is
/// submitted, the buffer's mapping requested. A browser cannot block on it — its WebGPU maps
/// buffers from the event loop, after the frame returns — so [`Self::try_take`] asks without
/// waiting, frame after frame; on the desktop [`Self::wait`] blocks instead.
pub struct PendingImage {
    buffer: wgpu::Buffer,
    mapped: std::sync::mpsc::Receiver<std::result::Result<(), wgpu::BufferAsyncError>>,
    width: u32,
    height: u32,
    padded: u32,
    swap_red_blue: bool,
}

impl std::fmt::Debug for PendingImage {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("PendingImage")
            .field("width", &self.width)
            .field("height", &self.height)
            .finish_non_exhaustive()
    }
}

impl PendingImage {
    /// The image if the GPU has delivered it (polling the device without blocking), `None`
    /// while it is still on its way.
    pub fn try_take(&self, gpu: &Gpu) -> Option<Result<RgbaImage>> {
        if let Err(e) = gpu.device.poll(wgpu::PollType::Poll) {
            return Some(Err(RenderError::Readback(e.to_string())));
        }
        match self.mapped.try_recv() {
            Ok(Ok(())) => Some(self.unpad()),
            Ok(Err(e)) => Some(Err(RenderError::Readback(e.to_string()))),
            Err(std::sync::mpsc::TryRecvError::Empty) => None,
            Err(std::sync::mpsc::TryRecvError::Disconnected) => Some(Err(RenderError::Readback(
                "the mapping request was dropped".into(),
            ))),
        }
    }

    /// Blocks until the image is there (not in a browser: see [`Self::try_take`]).
    pub fn wait(self, gpu: &Gpu) -> Result<RgbaImage> {
        gpu.device
            .poll(wgpu::PollType::Wait {
                submission_index: None,
                timeout: None,
            })
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        self.mapped
            .recv()
            .map_err(|e| RenderError::Readback(e.to_string()))?
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        self.unpad()
    }

    fn unpad(&self) -> Result<RgbaImage> {
        let slice = self.buffer.slice(..);
        let data = slice
            .get_mapped_range()
            .map_err(|e| RenderError::Readback(e.to_string()))?;
        let unpadded = (self.width * 4) as usize;
        let mut pixels = Vec::with_capacity(unpadded * self.height as usize);
        for row in data.chunks_exact(self.padded as usize) {
            pixels.extend_from_slice(&row[..unpadded]);
        }
        drop(data);
        self.buffer.unmap();
        if self.swap_red_blue {
            for p in pixels.chunks_exact_mut(4) {
                p.swap(0, 2);
            }
        }
        RgbaImage::from_raw(self.width, self.height, pixels)
            .ok_or_else(|| RenderError::Readback("image size mismatch".into()))
    }
}

/// Copies `texture` (RGBA8) into a buffer whose rows are padded to wgpu's 256-byte alignment,
/// submits, and asks for the buffer's mapping; the image is unpadded when it arrives.
fn start_read_back(
    gpu: &Gpu,
    mut encoder: wgpu::CommandEncoder,
    texture: &wgpu::Texture,
    width: u32,
    height: u32,
) -> PendingImage {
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
    let (tx, mapped) = std::sync::mpsc::channel();
    buffer.slice(..).map_async(wgpu::MapMode::Read, move |r| {
        let _ = tx.send(r);
    });
    PendingImage {
        buffer,
        mapped,
        width,
        height,
        padded,
        swap_red_blue: false,
    }
}

/// [`start_read_back`], waited for.
#[cfg(test)]
pub(crate) fn read_back(
    gpu: &Gpu,
    encoder: wgpu::CommandEncoder,
    texture: &wgpu::Texture,
    width: u32,
    height: u32,
) -> Result<RgbaImage> {
    start_read_back(gpu, encoder, texture, width, height).wait(gpu)
}

mod backdrop;
mod frame;
mod frame_key;
mod gpu_mesh;
mod skin;
#[cfg(test)]
mod tests;

pub use backdrop::{Backdrop, BackdropPixels};
pub use frame::{Frame, Lights};
pub use frame_key::MAX_KEYED_BILLBOARDS;
pub use gpu_mesh::GpuMesh;
pub use skin::{SkinInfluence, SkinPalette, SkinPose};
