//! The skinned pipeline, built on first use, and a skinned mesh's palette bind group.

use super::*;

/// The skinned pipelines of a renderer, made on first use.
#[derive(Debug)]
pub(in crate::renderer) struct SkinPipelines {
    pub(in crate::renderer) layout: wgpu::BindGroupLayout,
    pub(in crate::renderer) module: wgpu::ShaderModule,
    /// By `usize::from(gouraud)`, as the renderer's own.
    pub(in crate::renderer) lit: [wgpu::RenderPipeline; 2],
}

impl Renderer {
    /// Where this renderer's skinned pipeline reads the joints ([`SkinPalette::best`] for
    /// its device unless [`Self::with_skin_palette`] chose).
    pub fn skin_palette(&self) -> SkinPalette {
        self.skin_palette
    }

    /// The renderer with its joints in `palette`: [`SkinPalette::Uniform`] works everywhere
    /// (WebGL2's path, testable on any device); [`SkinPalette::Storage`] fails where the device
    /// has no storage buffers in vertex shaders.
    pub fn with_skin_palette(mut self, gpu: &Gpu, palette: SkinPalette) -> Result<Self> {
        if palette == SkinPalette::Storage && !storage_in_vertex_shaders(gpu) {
            return Err(RenderError::UnsupportedTarget(
                "a storage joint palette: this device has no storage buffers in vertex shaders"
                    .into(),
            ));
        }
        self.skin_palette = palette;
        self.skin = std::sync::OnceLock::new();
        Ok(self)
    }

    /// The skinned pipelines, built the first time a skinned mesh is drawn.
    pub(in crate::renderer) fn skin_pipelines(&self, gpu: &Gpu) -> Result<&SkinPipelines> {
        if let Some(p) = self.skin.get() {
            return Ok(p);
        }
        let device = &gpu.device;
        let (name, source, ty) = match self.skin_palette {
            SkinPalette::Storage => (
                "lit.wgsl + skin.wgsl + skin_storage.wgsl",
                crate::shaders::LIT_SKINNED_STORAGE,
                wgpu::BufferBindingType::Storage { read_only: true },
            ),
            SkinPalette::Uniform => (
                "lit.wgsl + skin.wgsl + skin_uniform.wgsl",
                crate::shaders::LIT_SKINNED_UNIFORM,
                wgpu::BufferBindingType::Uniform,
            ),
        };
        let module = shader_module(device, name, source)?;
        let layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("cgar skin palette"),
            entries: &[wgpu::BindGroupLayoutEntry {
                binding: 0,
                visibility: wgpu::ShaderStages::VERTEX,
                ty: wgpu::BindingType::Buffer {
                    ty,
                    has_dynamic_offset: false,
                    min_binding_size: None,
                },
                count: None,
            }],
        });
        let pipeline_layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("cgar lit skinned"),
            bind_group_layouts: &[
                Some(&self.frame_layout),
                Some(&self.object_layout),
                Some(&layout),
            ],
            immediate_size: 0,
        });
        let buffers = [Some(lit_vertex_layout()), Some(influence_layout())];
        let spec = PipelineSpec::lit(
            "cgar lit skinned",
            &pipeline_layout,
            &module,
            "vs_skinned",
            &buffers,
        );
        let lit = lit_pipelines(device, spec, (self.samples, self.format));
        let _ = self.skin.set(SkinPipelines {
            layout,
            module,
            lit,
        });
        self.skin
            .get()
            .ok_or_else(|| RenderError::Skin("skinned pipelines missing".into()))
    }

    /// The bind group of a skinned mesh's palette for this renderer's pipelines; fails when a
    /// uniform palette cannot hold its joints.
    pub(in crate::renderer) fn palette_group(
        &self,
        gpu: &Gpu,
        pipelines: &SkinPipelines,
        skin: &GpuSkin,
    ) -> Result<wgpu::BindGroup> {
        // the pipelines were built for this palette (with_skin_palette drops them)
        let resource = match self.skin_palette {
            SkinPalette::Storage => skin.palette.as_entire_binding(),
            SkinPalette::Uniform => {
                if skin.joint_count > SkinPalette::UNIFORM_JOINTS {
                    return Err(RenderError::Skin(format!(
                        "{} joints: a uniform palette holds {}",
                        skin.joint_count,
                        SkinPalette::UNIFORM_JOINTS
                    )));
                }
                wgpu::BindingResource::Buffer(wgpu::BufferBinding {
                    buffer: &skin.palette,
                    offset: 0,
                    size: wgpu::BufferSize::new(UNIFORM_PALETTE_BYTES as u64),
                })
            }
        };
        Ok(gpu.device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("cgar skin palette"),
            layout: &pipelines.layout,
            entries: &[wgpu::BindGroupEntry {
                binding: 0,
                resource,
            }],
        }))
    }
}
