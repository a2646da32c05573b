//! Lines and billboards drawn on top of the lit meshes (same depth buffer): unlit coloured
//! lines for bones, springs, normals, axes and frusta, and camera-facing billboards with
//! per-particle colour and size for particles and fire, blended by alpha or additively.
//!
//! Their vertex data changes every frame (cloth springs, particles), so it lives in
//! [`DynamicBuffer`]s that are rewritten in place and only reallocated when they must grow.

use bytemuck::{Pod, Zeroable};

/// A line vertex: lines are consecutive pairs.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct LineVertex {
    /// World position.
    pub position: [f32; 3],
    /// Linear RGBA colour.
    pub color: [f32; 4],
}

/// One particle as a billboard.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Pod, Zeroable)]
pub struct Billboard {
    /// World position of the centre.
    pub center: [f32; 3],
    /// World-space diameter.
    pub size: f32,
    /// Linear RGBA colour (alpha used by both blend modes).
    pub color: [f32; 4],
}

const _: () = assert!(core::mem::size_of::<LineVertex>() == 28);
const _: () = assert!(core::mem::size_of::<Billboard>() == 32);

/// How billboards combine with what is behind them.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum PointBlend {
    /// Standard "over" alpha blending.
    #[default]
    Alpha,
    /// Additive: colour × alpha added (glow; many sprites saturate to white).
    Additive,
    /// Premultiplied alpha "over": `color` is premultiplied (rgb already × α); a sprite adds
    /// its rgb and hides 1 − α of what is behind. Dense overlaps converge to the colour rgb/α
    /// rather than to white, so a fire's colour over life stays visible; a low α with a bright
    /// rgb glows, a high α with a dark rgb is smoke.
    Premultiplied,
}

/// A GPU buffer rewritten every frame that keeps its allocation while the data fits.
#[derive(Debug)]
pub struct DynamicBuffer {
    buffer: Option<wgpu::Buffer>,
    capacity: u64,
    usage: wgpu::BufferUsages,
    reallocations: usize,
    len: u64,
}

impl DynamicBuffer {
    /// An empty buffer for `usage` (COPY_DST is added).
    pub fn new(usage: wgpu::BufferUsages) -> Self {
        Self {
            buffer: None,
            capacity: 0,
            usage: usage | wgpu::BufferUsages::COPY_DST,
            reallocations: 0,
            len: 0,
        }
    }

    /// Uploads `bytes`, growing (to the next power of two) only when they do not fit.
    pub fn write(&mut self, device: &wgpu::Device, queue: &wgpu::Queue, bytes: &[u8]) {
        let len = bytes.len() as u64;
        self.len = len;
        if len == 0 {
            return;
        }
        if self.buffer.is_none() || len > self.capacity {
            let capacity = len.next_power_of_two().max(256);
            self.buffer = Some(device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("cgar dynamic"),
                size: capacity,
                usage: self.usage,
                mapped_at_creation: false,
            }));
            self.capacity = capacity;
            self.reallocations += 1;
        }
        if let Some(b) = &self.buffer {
            queue.write_buffer(b, 0, bytes);
        }
    }

    /// The written part, `None` when empty.
    pub fn slice(&self) -> Option<wgpu::BufferSlice<'_>> {
        match &self.buffer {
            Some(b) if self.len > 0 => Some(b.slice(..self.len)),
            _ => None,
        }
    }

    /// How often the buffer was (re)allocated.
    pub fn reallocations(&self) -> usize {
        self.reallocations
    }

    /// Bytes allocated.
    pub fn capacity(&self) -> u64 {
        self.capacity
    }
}

/// The world axes as lines: x red, y green, z blue, each `length` long.
pub fn axes_lines(length: f32) -> Vec<LineVertex> {
    let mut v = Vec::with_capacity(6);
    for (axis, color) in [
        ([length, 0.0, 0.0], [0.9, 0.15, 0.1, 1.0]),
        ([0.0, length, 0.0], [0.15, 0.8, 0.2, 1.0]),
        ([0.0, 0.0, length], [0.15, 0.35, 0.95, 1.0]),
    ] {
        v.push(LineVertex {
            position: [0.0; 3],
            color,
        });
        v.push(LineVertex {
            position: axis,
            color,
        });
    }
    v
}

/// The twelve edges of a camera's view frustum (near and far rectangles and the four side
/// edges), found by un-projecting the corners of clip space — for the observer view of the
/// camera-pipeline scene.
pub fn frustum_lines(
    camera: &cgar_math::camera::GpuPipeline,
    color: [f32; 4],
) -> crate::Result<Vec<LineVertex>> {
    use cgar_math::matrix::CheckedInverse;
    let world_from_clip = camera.clip_from_world().checked_inverse()?;
    let corner = |x: f32, y: f32, z: f32| -> crate::Result<[f32; 3]> {
        let p =
            cgar_math::vector::from_homogeneous(world_from_clip * glam::Vec4::new(x, y, z, 1.0))?;
        Ok(p.to_array())
    };
    let mut c = Vec::with_capacity(8);
    for z in [0.0, 1.0] {
        for (x, y) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
            c.push(corner(x, y, z)?);
        }
    }
    let mut v = Vec::with_capacity(24);
    for i in 0..4 {
        for (a, b) in [(i, (i + 1) % 4), (4 + i, 4 + (i + 1) % 4), (i, 4 + i)] {
            v.push(LineVertex {
                position: c[a],
                color,
            });
            v.push(LineVertex {
                position: c[b],
                color,
            });
        }
    }
    Ok(v)
}

/// The edges of a mesh as lines (each shared edge once), placed by `world_from_object`: the
/// wireframe overlay.
pub fn wireframe_lines(
    mesh: &crate::mesh::Mesh,
    world_from_object: glam::Mat4,
    color: [f32; 4],
) -> Vec<LineVertex> {
    let mut edges = std::collections::BTreeSet::new();
    for t in mesh.indices.chunks_exact(3) {
        for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
            edges.insert((a.min(b), a.max(b)));
        }
    }
    let at = |i: u32| {
        world_from_object
            .transform_point3(mesh.positions[i as usize])
            .to_array()
    };
    edges
        .into_iter()
        .flat_map(|(a, b)| {
            [
                LineVertex {
                    position: at(a),
                    color,
                },
                LineVertex {
                    position: at(b),
                    color,
                },
            ]
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use cgar_math::camera::{GpuCamera, GpuPipeline};

    #[test]
    fn frustum_corners_project_to_the_image_corners() {
        let cam = GpuCamera {
            eye: glam::Vec3::new(1.0, 2.0, 5.0),
            ..Default::default()
        };
        let pipe = GpuPipeline::new(&cam, 320, 200).unwrap();
        let lines = frustum_lines(&pipe, [1.0; 4]).unwrap();
        assert_eq!(lines.len(), 24);
        // the first near-plane corner is clip (−1, −1, 0): the bottom-left pixel
        let p = pipe.project(glam::Vec3::from(lines[0].position)).unwrap();
        assert!((p.pixel - glam::Vec2::new(0.0, 200.0)).length() < 1e-2);
        assert!(p.ndc.z.abs() < 1e-4);
        assert_eq!(axes_lines(2.0)[1].position, [2.0, 0.0, 0.0]);
        // a cube has 6 faces × (4 border + 1 diagonal) edges, no vertex shared between faces
        assert_eq!(
            wireframe_lines(
                &crate::mesh::Mesh::cube(1.0),
                glam::Mat4::IDENTITY,
                [1.0; 4]
            )
            .len(),
            2 * 30
        );
    }
}
