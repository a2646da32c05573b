//! Picking an adapter and creating the device.
//!
//! Hardware first, then a software fallback (on Linux Mesa's lavapipe, which wgpu reports as
//! "llvmpipe", device type Cpu). No adapter at all is [`RenderError::NoAdapter`], whose
//! message says which package to install.

use crate::error::{RenderError, Result};

/// An adapter with its device and queue.
#[derive(Debug)]
pub struct Gpu {
    /// The adapter.
    pub adapter: wgpu::Adapter,
    /// The device.
    pub device: wgpu::Device,
    /// Its queue.
    pub queue: wgpu::Queue,
    /// Name, backend and type of the adapter.
    pub info: wgpu::AdapterInfo,
}

impl Gpu {
    /// The best adapter available: a hardware one if present, else the software fallback.
    pub fn new() -> Result<Self> {
        let instance =
            wgpu::Instance::new(wgpu::InstanceDescriptor::new_without_display_handle_from_env());
        let pick = |force_fallback_adapter| {
            pollster::block_on(instance.request_adapter(&wgpu::RequestAdapterOptions {
                power_preference: wgpu::PowerPreference::HighPerformance,
                force_fallback_adapter,
                compatible_surface: None,
                ..Default::default()
            }))
        };
        let adapter = match pick(false) {
            Ok(a) => a,
            Err(first) => pick(true)
                .map_err(|second| RenderError::NoAdapter(format!("{first}; fallback: {second}")))?,
        };
        let info = adapter.get_info();
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("cgar"),
            required_limits: wgpu::Limits::downlevel_defaults().using_resolution(adapter.limits()),
            ..Default::default()
        }))
        .map_err(|e| RenderError::RequestDevice {
            adapter: info.name.clone(),
            message: e.to_string(),
        })?;
        Ok(Self {
            adapter,
            device,
            queue,
            info,
        })
    }

    /// A `Gpu` on an adapter, device and queue someone else made — an app framework's own
    /// device (eframe's `RenderState`), so that cgar draws on the device that presents, with
    /// no second device and no copy between them. The device's limits are the creator's: a
    /// render target beyond them is an error when it is made.
    pub fn from_parts(adapter: wgpu::Adapter, device: wgpu::Device, queue: wgpu::Queue) -> Self {
        let info = adapter.get_info();
        Self {
            adapter,
            device,
            queue,
            info,
        }
    }

    /// One line describing the adapter: name, backend, device type.
    pub fn describe(&self) -> String {
        format!(
            "{} ({:?}, {:?})",
            self.info.name, self.info.backend, self.info.device_type
        )
    }
}

/// Identities of uploaded meshes and textures: unique for the life of the process, so a cache
/// keyed by them can never mistake a new upload for an old one.
pub(crate) fn next_resource_id() -> u64 {
    static NEXT: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(1);
    NEXT.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
}

/// For tests (feature `test-support`): the GPU, or — when none is available — `None` after one loud line on
/// stderr. With `CGAR_REQUIRE_GPU=1` (set by CI) a missing GPU is a failure instead.
#[cfg(any(test, feature = "test-support"))]
pub fn gpu_or_skip(what: &str) -> Option<Gpu> {
    match Gpu::new() {
        Ok(g) => Some(g),
        Err(e) => {
            let required = std::env::var("CGAR_REQUIRE_GPU").is_ok_and(|v| v == "1");
            assert!(!required, "CGAR_REQUIRE_GPU=1 but no GPU for {what}: {e}");
            eprintln!("SKIPPED {what}: no GPU adapter: {e}");
            None
        }
    }
}
