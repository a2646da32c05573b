//! Meshes on the GPU: upload once, rewrite vertices in place.

use super::*;

/// A mesh uploaded to the GPU: its vertices (position, normal, uv) and triangle indices.
/// Upload once; [`GpuMesh::update`] rewrites the vertices in place when they move (cloth,
/// CPU skinning) without a new allocation.
///
/// ```
/// use cgar_render::mesh::Mesh;
/// use cgar_render::renderer::GpuMesh;
/// # let Some(gpu) = cgar_render::gpu::gpu_or_skip("the GpuMesh doc example") else { return Ok(()) };
/// // let gpu = cgar_render::gpu::Gpu::new()?;
/// let mut plane = Mesh::plane(2.0, 8, 1.0)?; // 8×8 quads
/// let gpu_plane = GpuMesh::upload(&gpu, &plane)?;
/// // move the vertices, keep the triangles: normals are recomputed when left empty
/// for p in &mut plane.positions {
///     p.y = 0.1 * (3.0 * p.x).sin();
/// }
/// plane.normals.clear();
/// gpu_plane.update(&gpu, &plane)?;
/// // a different vertex count is an error, not a silent overrun
/// assert!(gpu_plane.update(&gpu, &Mesh::cube(1.0)).is_err());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug)]
pub struct GpuMesh {
    pub(super) vertices: wgpu::Buffer,
    pub(super) indices: wgpu::Buffer,
    pub(super) index_count: u32,
    pub(super) vertex_count: usize,
    id: u64,
    revision: std::sync::atomic::AtomicU64,
    /// Joint influences and palette of a mesh skinned on the GPU.
    pub(super) skin: Option<super::skin::GpuSkin>,
}

/// The GPU vertices of `mesh`, after the checks both upload and update need: triangles whose
/// indices are in range, finite positions, and normals — computed from the triangles when the
/// (public) field is empty, an error when it has the wrong length.
fn vertices(mesh: &Mesh) -> Result<Vec<Vertex>> {
    let n = mesh.positions.len() as u32;
    if !mesh.indices.len().is_multiple_of(3) || mesh.indices.iter().any(|&i| i >= n) {
        return Err(RenderError::Mesh(format!(
            "{} indices (need a multiple of 3, each < {n})",
            mesh.indices.len()
        )));
    }
    if mesh.positions.iter().any(|p| !p.is_finite()) {
        return Err(RenderError::Mesh("non-finite vertex position".into()));
    }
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
    Ok(mesh
        .positions
        .iter()
        .zip(normals)
        .enumerate()
        .map(|(i, (p, n))| Vertex {
            position: p.to_array(),
            normal: n.to_array(),
            uv: mesh.uvs.get(i).map_or([0.0, 0.0], |u| u.to_array()),
        })
        .collect())
}

impl GpuMesh {
    /// Uploads `mesh`; fails for an empty or inconsistent mesh (see [`GpuMesh::update`]).
    pub fn upload(gpu: &Gpu, mesh: &Mesh) -> Result<Self> {
        if mesh.indices.is_empty() {
            return Err(RenderError::Mesh("nothing to draw: no triangles".into()));
        }
        let verts = vertices(mesh)?;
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
            id: crate::gpu::next_resource_id(),
            revision: std::sync::atomic::AtomicU64::new(0),
            skin: None,
        })
    }

    /// Rewrites the vertex data in place (cloth, CPU-skinned meshes): same vertex count, the
    /// index buffer and the allocation are kept. Normals are recomputed from `indices` when
    /// `normals` is empty; a wrong-length `normals`, out-of-range indices or non-finite
    /// positions are errors.
    pub fn update(&self, gpu: &Gpu, mesh: &Mesh) -> Result<()> {
        if mesh.positions.len() != self.vertex_count {
            return Err(RenderError::Mesh(format!(
                "update with {} vertices for a mesh of {}",
                mesh.positions.len(),
                self.vertex_count
            )));
        }
        let verts = vertices(mesh)?;
        gpu.queue
            .write_buffer(&self.vertices, 0, bytemuck::cast_slice(&verts));
        self.touch();
        Ok(())
    }

    /// Counts a change of what the mesh shows (its content key changes).
    pub(super) fn touch(&self) {
        self.revision
            .fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    }

    /// What this mesh holds now, as a value: its identity (unique among every mesh uploaded in
    /// this process) and how often [`Self::update`] rewrote it. Equal keys mean equal contents
    /// — what a view needs to know to skip drawing a picture that did not change.
    pub fn content_key(&self) -> (u64, u64) {
        (
            self.id,
            self.revision.load(std::sync::atomic::Ordering::Relaxed),
        )
    }
}
