//! Renderer benchmarks: `cargo bench -p cgar-render --bench render`.
//!
//! - `bvh/build_1M_triangles`: the picking BVH over a 1M-triangle sphere;
//! - `bvh/cast_100k`: 100 000 random (incoherent) rays against a 100k-triangle sphere, both
//!   cores (throughput in rays/s);
//! - `bvh/cast_100k_obvhs` and `bvh/cast_100k_obvhs_cwbvh`: the same rays and triangles through
//!   obvhs' own traversals — its binary tree (the one cgar collapses, same build preset) and
//!   its 8-wide compressed CWBVH — on rayon's threads as `cast_many` is; they return the
//!   triangle and distance only (cgar also returns barycentrics);
//! - `bvh/pick_image_1024x768`: one ray per pixel of a 1024×768 view of the same sphere
//!   (64.5 % of the pixels hit it), ray generation included, packets of 4×4 pixels;
//! - `bvh/cast_many_camera_rays`: the same rays precomputed, row-major, through `cast_many`;
//! - `frame/sphere_100k_1024x768`: one offscreen frame with readback (skipped without a GPU).

// A benchmark aborts on a broken setup; criterion_group! generates undocumented items.
#![allow(clippy::expect_used, missing_docs)]

use std::hint::black_box;

use cgar_math::camera::{GpuCamera, GpuPipeline};
use cgar_math::geometry::Ray;
use cgar_math::random::SplitMix64;
use cgar_render::mesh::Mesh;
use cgar_render::picking::{BvhQuality, PickScene};
use cgar_render::renderer::{DirectionalLight, DrawItem, Frame, GpuMesh, Material, Renderer};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use glam::{Mat4, Vec3, Vec4};

fn bvh(c: &mut Criterion) {
    let mut g = c.benchmark_group("bvh");
    g.sample_size(10);
    let big = Mesh::uv_sphere(1.0, 708, 708).expect("sphere"); // 1.0M triangles
    g.throughput(Throughput::Elements(big.triangle_count() as u64));
    g.bench_function("build_1M_triangles", |b| {
        b.iter(|| black_box(PickScene::build(&[(&big, Mat4::IDENTITY)]).expect("bvh")))
    });
    let sphere = Mesh::uv_sphere(1.0, 224, 224).expect("sphere"); // 100k triangles
    let scene = PickScene::build(&[(&sphere, Mat4::IDENTITY)]).expect("bvh");
    let mut s = SplitMix64::new(99);
    let mut rnd = || s.range_f32(-1.0, 1.0);
    let rays: Vec<Ray<Vec3>> = (0..100_000)
        .filter_map(|_| {
            Ray::through(
                Vec3::new(rnd(), rnd(), rnd()).normalize() * 3.0,
                Vec3::new(rnd(), rnd(), rnd()) * 0.8,
            )
            .ok()
        })
        .collect();
    g.throughput(Throughput::Elements(rays.len() as u64));
    g.bench_function("cast_100k", |b| {
        b.iter(|| black_box(scene.cast_many(&rays)))
    });
    {
        use obvhs::ray::{Ray as ObRay, RayHit};
        use rayon::prelude::*;
        let p = &sphere.positions;
        let tris: Vec<obvhs::triangle::Triangle> = sphere
            .indices
            .chunks_exact(3)
            .map(|t| obvhs::triangle::Triangle {
                v0: p[t[0] as usize].into(),
                v1: p[t[1] as usize].into(),
                v2: p[t[2] as usize].into(),
            })
            .collect();
        let ob_rays: Vec<ObRay> = rays
            .iter()
            .map(|r| ObRay::new_inf(r.origin.into(), r.direction.into()))
            .collect();
        let mut t = std::time::Duration::ZERO;
        let params = obvhs::BvhBuildParams::medium_build();
        let bvh2 = obvhs::bvh2::builder::build_bvh2_from_tris(&tris, params, &mut t);
        let cwbvh = obvhs::cwbvh::builder::build_cwbvh_from_tris(&tris, params, &mut t);
        // equal work: on 20 000 of the rays both obvhs traversals find what cgar's cast finds
        // (the same distance within 1e-4 relative; a different triangle only at a shared edge)
        let ours = scene.cast_many(&rays[..20_000]);
        for (i, (r, mine)) in ob_rays.iter().zip(&ours).enumerate() {
            let mut h2 = RayHit::none();
            let a = bvh2
                .ray_traverse(*r, &mut h2, |ray, id| {
                    tris[bvh2.primitive_indices[id] as usize].intersect(ray)
                })
                .then_some(h2.t);
            let mut h8 = RayHit::none();
            let b = cwbvh
                .ray_traverse(*r, &mut h8, |ray, id| {
                    tris[cwbvh.primitive_indices[id] as usize].intersect(ray)
                })
                .then_some(h8.t);
            let same = |t: Option<f32>| match (t, mine) {
                (Some(t), Some(m)) => (t - m.distance).abs() <= 1e-4 * m.distance,
                (None, None) => true,
                _ => false,
            };
            assert!(
                same(a) && same(b),
                "ray {i}: obvhs {a:?} / {b:?}, cgar {mine:?}"
            );
        }
        g.bench_function("cast_100k_obvhs", |b| {
            b.iter(|| {
                let hits: Vec<Option<(u32, f32)>> = ob_rays
                    .par_iter()
                    .map(|r| {
                        let mut hit = RayHit::none();
                        bvh2.ray_traverse(*r, &mut hit, |ray, id| {
                            tris[bvh2.primitive_indices[id] as usize].intersect(ray)
                        })
                        .then(|| (bvh2.primitive_indices[hit.primitive_id as usize], hit.t))
                    })
                    .collect();
                black_box(hits)
            })
        });
        g.bench_function("cast_100k_obvhs_cwbvh", |b| {
            b.iter(|| {
                let hits: Vec<Option<(u32, f32)>> = ob_rays
                    .par_iter()
                    .map(|r| {
                        let mut hit = RayHit::none();
                        cwbvh
                            .ray_traverse(*r, &mut hit, |ray, id| {
                                tris[cwbvh.primitive_indices[id] as usize].intersect(ray)
                            })
                            .then(|| (cwbvh.primitive_indices[hit.primitive_id as usize], hit.t))
                    })
                    .collect();
                black_box(hits)
            })
        });
    }
    for (name, q) in [
        ("cast_100k_fast_bvh", BvhQuality::Fast),
        ("cast_100k_high_bvh", BvhQuality::High),
    ] {
        let scene = PickScene::build_with(&[(&sphere, Mat4::IDENTITY)], q).expect("bvh");
        g.bench_function(name, |b| b.iter(|| black_box(scene.cast_many(&rays))));
    }
    let cam = GpuCamera {
        eye: Vec3::new(0.0, 0.3, 1.9),
        ..Default::default()
    };
    let pipe = GpuPipeline::new(&cam, 1024, 768).expect("camera");
    g.throughput(Throughput::Elements(1024 * 768));
    g.bench_function("pick_image_1024x768", |b| {
        b.iter(|| black_box(scene.pick_image(&pipe).expect("pick")))
    });
    let camera_rays: Vec<Ray<Vec3>> = (0..768)
        .flat_map(|y| (0..1024).map(move |x| (x, y)))
        .map(|(x, y)| {
            pipe.pixel_ray(glam::Vec2::new(x as f32 + 0.5, y as f32 + 0.5))
                .expect("ray")
        })
        .collect();
    g.bench_function("cast_many_camera_rays", |b| {
        b.iter(|| black_box(scene.cast_many(&camera_rays)))
    });
    g.finish();
}

fn frame(c: &mut Criterion) {
    let Ok(gpu) = cgar_render::gpu::Gpu::new() else {
        eprintln!("SKIPPED frame benchmark: no GPU adapter");
        return;
    };
    let renderer = Renderer::new(&gpu).expect("pipeline");
    let sphere =
        GpuMesh::upload(&gpu, &Mesh::uv_sphere(1.0, 224, 224).expect("sphere")).expect("upload");
    let cam = GpuCamera {
        eye: Vec3::new(0.0, 0.5, 3.0),
        ..Default::default()
    };
    let pipe = GpuPipeline::new(&cam, 1024, 768).expect("camera");
    let items = [DrawItem {
        mesh: &sphere,
        world_from_object: Mat4::IDENTITY,
        material: Material::default(),
        texture: None,
    }];
    let mut g = c.benchmark_group("frame");
    g.sample_size(10);
    g.bench_function("sphere_100k_1024x768", |b| {
        b.iter(|| {
            black_box(
                renderer
                    .render(
                        &gpu,
                        &Frame::new(pipe)
                            .with_light(DirectionalLight::default())
                            .with_background(Vec4::ZERO)
                            .with_items(&items),
                    )
                    .expect("frame"),
            )
        })
    });
    // the same draw in bare wgpu: the lit shader, one pipeline, resources made once, only the
    // pass, the copy and the readback per frame — the floor the renderer's layer is measured
    // against
    let bare = Bare::new(&gpu, &sphere_cpu(), &pipe, cam.eye);
    g.bench_function("bare_wgpu_sphere_100k_1024x768", |b| {
        b.iter(|| black_box(bare.frame(&gpu)))
    });
    g.finish();
}

fn sphere_cpu() -> Mesh {
    Mesh::uv_sphere(1.0, 224, 224).expect("sphere")
}

struct Bare {
    pipeline: wgpu::RenderPipeline,
    groups: [wgpu::BindGroup; 2],
    vertices: wgpu::Buffer,
    indices: wgpu::Buffer,
    count: u32,
    color: wgpu::Texture,
    depth: wgpu::TextureView,
    readback: wgpu::Buffer,
    padded: u32,
}

impl Bare {
    fn new(gpu: &cgar_render::gpu::Gpu, mesh: &Mesh, pipe: &GpuPipeline, eye: Vec3) -> Self {
        use wgpu::util::DeviceExt;
        let d = &gpu.device;
        let module = d.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: None,
            source: wgpu::ShaderSource::Wgsl(cgar_render::shaders::LIT.into()),
        });
        let uniform = |binding, vis| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: vis,
            ty: wgpu::BindingType::Buffer {
                ty: wgpu::BufferBindingType::Uniform,
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        };
        let l0 = d.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: None,
            entries: &[uniform(0, wgpu::ShaderStages::VERTEX_FRAGMENT)],
        });
        let l1 = d.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: None,
            entries: &[
                uniform(0, wgpu::ShaderStages::VERTEX_FRAGMENT),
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
        let layout = d.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: None,
            bind_group_layouts: &[Some(&l0), Some(&l1)],
            immediate_size: 0,
        });
        let pipeline = d.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
            label: None,
            layout: Some(&layout),
            vertex: wgpu::VertexState {
                module: &module,
                entry_point: Some("vs_main"),
                compilation_options: Default::default(),
                buffers: &[Some(wgpu::VertexBufferLayout {
                    array_stride: 32,
                    step_mode: wgpu::VertexStepMode::Vertex,
                    attributes: &wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x2],
                })],
            },
            primitive: wgpu::PrimitiveState {
                cull_mode: Some(wgpu::Face::Back),
                ..Default::default()
            },
            depth_stencil: Some(wgpu::DepthStencilState {
                format: wgpu::TextureFormat::Depth32Float,
                depth_write_enabled: Some(true),
                depth_compare: Some(wgpu::CompareFunction::Less),
                stencil: Default::default(),
                bias: Default::default(),
            }),
            multisample: Default::default(),
            fragment: Some(wgpu::FragmentState {
                module: &module,
                entry_point: Some("fs_main"),
                compilation_options: Default::default(),
                targets: &[Some(wgpu::ColorTargetState {
                    format: wgpu::TextureFormat::Rgba8UnormSrgb,
                    blend: None,
                    write_mask: wgpu::ColorWrites::ALL,
                })],
            }),
            multiview_mask: None,
            cache: None,
        });
        // Frame (256 B) and Object (160 B) uniforms, laid out as in lit.wgsl
        let mut frame = [0f32; 64];
        frame[..16].copy_from_slice(&pipe.clip_from_world().to_cols_array());
        frame[16..20].copy_from_slice(&eye.extend(1.0).to_array());
        frame[20..24].copy_from_slice(
            &Vec3::new(-0.4, -1.0, -0.6)
                .normalize()
                .extend(0.0)
                .to_array(),
        );
        frame[24..28].copy_from_slice(&[1.0, 1.0, 1.0, 0.15]);
        let mut object = [0f32; 40];
        object[..16].copy_from_slice(&Mat4::IDENTITY.to_cols_array());
        object[16..32].copy_from_slice(&Mat4::IDENTITY.to_cols_array());
        object[32..36].copy_from_slice(&[0.8, 0.8, 0.8, 1.0]);
        object[36..40].copy_from_slice(&[0.3, 32.0, 0.0, 0.0]);
        let buf = |bytes: &[u8], usage| {
            d.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: None,
                contents: bytes,
                usage,
            })
        };
        let fb = buf(bytemuck::cast_slice(&frame), wgpu::BufferUsages::UNIFORM);
        let ob = buf(bytemuck::cast_slice(&object), wgpu::BufferUsages::UNIFORM);
        let white = d.create_texture_with_data(
            &gpu.queue,
            &wgpu::TextureDescriptor {
                label: None,
                size: wgpu::Extent3d {
                    width: 1,
                    height: 1,
                    depth_or_array_layers: 1,
                },
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format: wgpu::TextureFormat::Rgba8UnormSrgb,
                usage: wgpu::TextureUsages::TEXTURE_BINDING,
                view_formats: &[],
            },
            Default::default(),
            &[255, 255, 255, 255],
        );
        let white_view = white.create_view(&Default::default());
        let sampler = d.create_sampler(&Default::default());
        let g0 = d.create_bind_group(&wgpu::BindGroupDescriptor {
            label: None,
            layout: &l0,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource: fb.as_entire_binding(),
            }],
        });
        let g1 = d.create_bind_group(&wgpu::BindGroupDescriptor {
            label: None,
            layout: &l1,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: ob.as_entire_binding(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: wgpu::BindingResource::TextureView(&white_view),
                },
                wgpu::BindGroupEntry {
                    binding: 2,
                    resource: wgpu::BindingResource::Sampler(&sampler),
                },
            ],
        });
        let verts: Vec<f32> = mesh
            .positions
            .iter()
            .zip(&mesh.normals)
            .flat_map(|(p, n)| [p.x, p.y, p.z, n.x, n.y, n.z, 0.0, 0.0])
            .collect();
        let vertices = buf(bytemuck::cast_slice(&verts), wgpu::BufferUsages::VERTEX);
        let indices = buf(
            bytemuck::cast_slice(&mesh.indices),
            wgpu::BufferUsages::INDEX,
        );
        let size = wgpu::Extent3d {
            width: pipe.width,
            height: pipe.height,
            depth_or_array_layers: 1,
        };
        let tex = |format, usage| {
            d.create_texture(&wgpu::TextureDescriptor {
                label: None,
                size,
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        let color = tex(
            wgpu::TextureFormat::Rgba8UnormSrgb,
            wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        );
        let depth = tex(
            wgpu::TextureFormat::Depth32Float,
            wgpu::TextureUsages::RENDER_ATTACHMENT,
        )
        .create_view(&Default::default());
        let padded = (pipe.width * 4).div_ceil(256) * 256;
        let readback = d.create_buffer(&wgpu::BufferDescriptor {
            label: None,
            size: (padded * pipe.height) as u64,
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        Self {
            pipeline,
            groups: [g0, g1],
            vertices,
            indices,
            count: mesh.indices.len() as u32,
            color,
            depth,
            readback,
            padded,
        }
    }

    fn frame(&self, gpu: &cgar_render::gpu::Gpu) -> Vec<u8> {
        let (w, h) = (self.color.width(), self.color.height());
        let view = self.color.create_view(&Default::default());
        let mut enc = gpu.device.create_command_encoder(&Default::default());
        {
            let mut pass = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: None,
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &self.depth,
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
            pass.set_bind_group(0, &self.groups[0], &[]);
            pass.set_bind_group(1, &self.groups[1], &[]);
            pass.set_vertex_buffer(0, self.vertices.slice(..));
            pass.set_index_buffer(self.indices.slice(..), wgpu::IndexFormat::Uint32);
            pass.draw_indexed(0..self.count, 0, 0..1);
        }
        enc.copy_texture_to_buffer(
            self.color.as_image_copy(),
            wgpu::TexelCopyBufferInfo {
                buffer: &self.readback,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(self.padded),
                    rows_per_image: Some(h),
                },
            },
            self.color.size(),
        );
        gpu.queue.submit([enc.finish()]);
        let slice = self.readback.slice(..);
        slice.map_async(wgpu::MapMode::Read, |_| {});
        gpu.device
            .poll(wgpu::PollType::Wait {
                submission_index: None,
                timeout: None,
            })
            .expect("poll");
        let mut out = Vec::with_capacity((w * h * 4) as usize);
        {
            let data = slice.get_mapped_range().expect("mapped");
            for row in data.chunks(self.padded as usize).take(h as usize) {
                out.extend_from_slice(&row[..(w * 4) as usize]);
            }
        }
        self.readback.unmap();
        out
    }
}

criterion_group!(benches, bvh, frame);
criterion_main!(benches);
