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
pub enum PointBlend {
    /// Standard "over" alpha blending.
    #[default]
    Alpha,
    /// Additive: colour × alpha added (glowing fire).
    Additive,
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
