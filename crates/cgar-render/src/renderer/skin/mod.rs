//! Skinning in the vertex shader: a skinned [`GpuMesh`] keeps its bind-pose vertices and four
//! joint influences per vertex on the GPU, and a frame of an animation uploads only the
//! joints' motions ([`GpuMesh::pose`]) — 96 bytes a joint instead of 32 a vertex.
//!
//! The rules are those of cgar-sim's CPU skinning, which stays the reference: linear blend
//! skinning v' = Σ ωᵢ Mᵢ v with normals by the blended linear part's cofactor matrix (Skript
//! 6.2.3; `skin_lbs`, `skin_normals_lbs`), and dual quaternion skinning with signs aligned to
//! the first influence (Kavan et al. 2007; `skin_dqs`). [`Renderer::capture_skinned`] reads
//! back what the vertex shader computed, which is how the two are compared (within 1e-5).
//!
//! The joints live in a storage buffer where the device has storage buffers in the vertex
//! stage, else in a uniform array of [`SkinPalette::UNIFORM_JOINTS`] (WebGL2's 16 KiB uniform
//! blocks); [`SkinPalette::best`] picks.
//!
//! Two bones along +x, the second turned by 90° about the elbow at (1, 0, 0): the vertex that
//! follows it moves from (1.9, 0.2, 0) to (0.8, 0.9, 0):
//!
//! ```
//! use cgar_render::mesh::Mesh;
//! use cgar_render::renderer::{GpuMesh, Renderer, SkinInfluence, SkinPose};
//! use cgar_render::math::glam::{Mat4, Vec3};
//! # let Some(gpu) = cgar_render::gpu::gpu_or_skip("the skinning doc example") else { return Ok(()) };
//! let renderer = Renderer::new(&gpu)?;
//! let mesh = Mesh::new(
//!     vec![Vec3::new(0.5, 0.2, 0.0), Vec3::new(1.9, 0.2, 0.0), Vec3::new(1.0, 1.0, 0.0)],
//!     vec![Vec3::Z; 3],
//!     vec![0, 1, 2],
//! )?;
//! let on = |joint: u16| SkinInfluence { joints: [joint, 0, 0, 0], weights: [1.0, 0.0, 0.0, 0.0] };
//! let arm = GpuMesh::upload_skinned(&gpu, &mesh, &[on(0), on(1), on(0)], 2)?;
//! // the elbow's motion T_B' · T_B⁻¹: a turn about z through (1, 0, 0)
//! let elbow = Mat4::from_translation(Vec3::X)
//!     * Mat4::from_rotation_z(90f32.to_radians())
//!     * Mat4::from_translation(-Vec3::X);
//! arm.pose(&gpu, SkinPose::Linear(&[Mat4::IDENTITY, elbow]))?;
//! let (positions, _normals) = renderer.capture_skinned(&gpu, &arm)?;
//! assert!((positions[1] - Vec3::new(0.8, 0.9, 0.0)).length() < 1e-5);
//! assert!((positions[0] - Vec3::new(0.5, 0.2, 0.0)).length() < 1e-6);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use glam::Quat;

use super::*;

mod capture;
mod pipelines;
#[cfg(test)]
mod tests;

pub(in crate::renderer) use pipelines::SkinPipelines;

/// A vertex's four joints and their weights, as the vertex shader reads them (glTF's
/// `JOINTS_0` and `WEIGHTS_0`): unused slots have weight 0.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct SkinInfluence {
    /// Joint indices into the pose.
    pub joints: [u16; 4],
    /// Their weights: non-negative, normalised to sum 1 on upload.
    pub weights: [f32; 4],
}

const _: () = assert!(core::mem::size_of::<SkinInfluence>() == 24);

/// How the joints of a skinned mesh moved: one entry per joint.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SkinPose<'a> {
    /// Joint matrices jointMatrixᵢ = global(jointᵢ) · inverse_bindᵢ (T_B' · T_B⁻¹ in the
    /// lecture), blended linearly.
    Linear(&'a [Mat4]),
    /// The same motions as unit dual quaternions (real, dual) — cgar-sim's
    /// `DualQuat::from_rigid` of rigid joint matrices — blended as dual quaternions.
    DualQuaternion(&'a [(Quat, Quat)]),
}

/// Where the vertex shader finds the joints.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SkinPalette {
    /// A storage buffer: any number of joints.
    Storage,
    /// A uniform array of [`Self::UNIFORM_JOINTS`] joints (devices without storage buffers in
    /// the vertex stage: WebGL2).
    Uniform,
}

impl SkinPalette {
    /// The joints a uniform palette holds (96 bytes each, within WebGL2's 16 KiB blocks).
    pub const UNIFORM_JOINTS: usize = 128;

    /// Storage where the device allows storage buffers in vertex shaders, else uniform.
    pub fn best(gpu: &Gpu) -> Self {
        if storage_in_vertex_shaders(gpu) {
            Self::Storage
        } else {
            Self::Uniform
        }
    }
}

fn storage_in_vertex_shaders(gpu: &Gpu) -> bool {
    gpu.adapter
        .get_downlevel_capabilities()
        .flags
        .contains(wgpu::DownlevelFlags::VERTEX_STORAGE)
        && gpu.device.limits().max_storage_buffers_per_shader_stage > 0
}

/// One joint as the shader's `Joint`: the matrix and the dual quaternion (only the one the
/// pose's method reads is set).
#[repr(C)]
#[derive(Debug, Clone, Copy, Pod, Zeroable)]
struct JointGpu {
    matrix: [[f32; 4]; 4],
    real: [f32; 4],
    dual: [f32; 4],
}

const _: () = assert!(core::mem::size_of::<JointGpu>() == 96);
const HEADER_BYTES: usize = 16;
/// The uniform palette's size in the shader: header and 128 joints.
const UNIFORM_PALETTE_BYTES: usize =
    HEADER_BYTES + SkinPalette::UNIFORM_JOINTS * core::mem::size_of::<JointGpu>();

/// The skin of a [`GpuMesh`]: influences per vertex and the joint palette.
#[derive(Debug)]
pub(in crate::renderer) struct GpuSkin {
    pub(in crate::renderer) influences: wgpu::Buffer,
    pub(in crate::renderer) palette: wgpu::Buffer,
    pub(in crate::renderer) joint_count: usize,
}

/// The palette's bytes: header (method, joint count) and the joints.
fn palette_bytes(method: u32, joints: &[JointGpu], min_bytes: usize) -> Vec<u8> {
    let mut bytes = Vec::with_capacity(min_bytes.max(HEADER_BYTES + joints.len() * 96));
    let count = u32::try_from(joints.len()).unwrap_or(u32::MAX);
    bytes.extend_from_slice(bytemuck::cast_slice(&[method, count, 0, 0]));
    bytes.extend_from_slice(bytemuck::cast_slice(joints));
    if bytes.len() < min_bytes {
        bytes.resize(min_bytes, 0);
    }
    bytes
}

/// The influences checked and normalised.
fn checked_influences(
    influences: &[SkinInfluence],
    joint_count: usize,
) -> Result<Vec<SkinInfluence>> {
    influences
        .iter()
        .enumerate()
        .map(|(v, inf)| {
            let w = inf.weights;
            if w.iter().any(|x| !x.is_finite() || *x < 0.0) {
                return Err(RenderError::Skin(format!(
                    "vertex {v}: weights {w:?} (need finite and non-negative)"
                )));
            }
            let sum: f32 = w.iter().sum();
            if sum <= 0.0 {
                return Err(RenderError::Skin(format!(
                    "vertex {v}: all four weights are 0"
                )));
            }
            if let Some(j) = inf.joints.iter().find(|j| usize::from(**j) >= joint_count) {
                return Err(RenderError::Skin(format!(
                    "vertex {v}: joint {j} of a skin of {joint_count}"
                )));
            }
            Ok(SkinInfluence {
                joints: inf.joints,
                weights: w.map(|x| x / sum),
            })
        })
        .collect()
}

impl GpuMesh {
    /// Uploads `mesh` in its bind pose with four joint influences per vertex for a skin of
    /// `joint_count` joints, posed at rest (every joint the identity) until [`Self::pose`].
    /// Fails for a mesh [`GpuMesh::upload`] refuses, influences of another count than the
    /// vertices, a negative or non-finite weight, four zero weights, a joint index beyond
    /// `joint_count`, or no joints.
    pub fn upload_skinned(
        gpu: &Gpu,
        mesh: &Mesh,
        influences: &[SkinInfluence],
        joint_count: usize,
    ) -> Result<Self> {
        if influences.len() != mesh.positions.len() {
            return Err(RenderError::Skin(format!(
                "{} influences for {} vertices",
                influences.len(),
                mesh.positions.len()
            )));
        }
        if joint_count == 0 {
            return Err(RenderError::Skin("a skin without joints".into()));
        }
        let influences = checked_influences(influences, joint_count)?;
        let mut uploaded = Self::upload(gpu, mesh)?;
        let device = &gpu.device;
        let influence_buffer = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("cgar skin influences"),
            contents: bytemuck::cast_slice(&influences),
            usage: wgpu::BufferUsages::VERTEX,
        });
        let rest = vec![
            JointGpu {
                matrix: Mat4::IDENTITY.to_cols_array_2d(),
                real: [0.0, 0.0, 0.0, 1.0],
                dual: [0.0; 4],
            };
            joint_count
        ];
        // large enough to bind as the uniform array too, whichever palette the renderer uses
        let mut usage = wgpu::BufferUsages::UNIFORM | wgpu::BufferUsages::COPY_DST;
        if storage_in_vertex_shaders(gpu) {
            usage |= wgpu::BufferUsages::STORAGE;
        }
        let palette = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("cgar skin palette"),
            contents: &palette_bytes(0, &rest, UNIFORM_PALETTE_BYTES),
            usage,
        });
        uploaded.skin = Some(GpuSkin {
            influences: influence_buffer,
            palette,
            joint_count,
        });
        Ok(uploaded)
    }

    /// The number of joints of a skinned mesh (`None` for a mesh without a skin).
    pub fn joint_count(&self) -> Option<usize> {
        self.skin.as_ref().map(|s| s.joint_count)
    }

    /// Poses a skinned mesh: uploads the joints' motions (nothing per vertex). Fails for a
    /// mesh without a skin, a pose of another length than the skin's joints, a non-finite
    /// matrix or quaternion, or a real part that is not a unit quaternion (within 1e-3).
    pub fn pose(&self, gpu: &Gpu, pose: SkinPose<'_>) -> Result<()> {
        let skin = self
            .skin
            .as_ref()
            .ok_or_else(|| RenderError::Skin("pose of a mesh without a skin".into()))?;
        let (method, joints): (u32, Vec<JointGpu>) = match pose {
            SkinPose::Linear(matrices) => {
                check_pose_length(matrices.len(), skin.joint_count)?;
                if let Some(i) = matrices.iter().position(|m| !m.is_finite()) {
                    return Err(RenderError::Skin(format!("joint {i}: matrix not finite")));
                }
                let joints = matrices
                    .iter()
                    .map(|m| JointGpu {
                        matrix: m.to_cols_array_2d(),
                        real: [0.0, 0.0, 0.0, 1.0],
                        dual: [0.0; 4],
                    })
                    .collect();
                (0, joints)
            }
            SkinPose::DualQuaternion(dqs) => {
                check_pose_length(dqs.len(), skin.joint_count)?;
                for (i, (real, dual)) in dqs.iter().enumerate() {
                    if !real.is_finite() || !dual.is_finite() || (real.length() - 1.0).abs() > 1e-3
                    {
                        return Err(RenderError::Skin(format!(
                            "joint {i}: dual quaternion ({real}, {dual}) is not a finite unit one"
                        )));
                    }
                }
                let joints = dqs
                    .iter()
                    .map(|(real, dual)| JointGpu {
                        matrix: Mat4::IDENTITY.to_cols_array_2d(),
                        real: real.to_array(),
                        dual: dual.to_array(),
                    })
                    .collect();
                (1, joints)
            }
        };
        gpu.queue
            .write_buffer(&skin.palette, 0, &palette_bytes(method, &joints, 0));
        self.touch();
        Ok(())
    }
}

fn check_pose_length(given: usize, joints: usize) -> Result<()> {
    if given == joints {
        Ok(())
    } else {
        Err(RenderError::Skin(format!(
            "a pose of {given} joints for a skin of {joints}"
        )))
    }
}

/// The vertex buffer layout of the influences (locations 3 and 4).
pub(in crate::renderer) const INFLUENCE_ATTRIBUTES: [wgpu::VertexAttribute; 2] =
    wgpu::vertex_attr_array![3 => Uint16x4, 4 => Float32x4];

/// The vertex buffer layout of the influences.
pub(in crate::renderer) fn influence_layout() -> wgpu::VertexBufferLayout<'static> {
    wgpu::VertexBufferLayout {
        array_stride: core::mem::size_of::<SkinInfluence>() as u64,
        step_mode: wgpu::VertexStepMode::Vertex,
        attributes: &INFLUENCE_ATTRIBUTES,
    }
}
