//! The error type of `cgar-render`.

use thiserror::Error;

/// Everything that can go wrong in `cgar-render`.
#[derive(Debug, Error)]
pub enum RenderError {
    /// Settings of a frame source that cannot work.
    #[error(transparent)]
    Video(#[from] cgar_video::VideoError),
    /// No GPU adapter at all, not even a software one.
    #[error(
        "no GPU adapter found ({0}); on Debian/Ubuntu install the Vulkan software renderer: \
         apt-get install mesa-vulkan-drivers libvulkan1"
    )]
    NoAdapter(String),
    /// The adapter refused to create a device.
    #[error("could not create a GPU device on {adapter}: {message}")]
    RequestDevice {
        /// Adapter name.
        adapter: String,
        /// wgpu's message.
        message: String,
    },
    /// A render target with a zero side or beyond the device's limit.
    #[error("invalid render target size {width}×{height} (limit {limit})")]
    TargetSize {
        /// Width in pixels.
        width: u32,
        /// Height in pixels.
        height: u32,
        /// The device's maximum texture side.
        limit: u32,
    },
    /// Reading the image back from the GPU failed.
    #[error("reading the frame back failed: {0}")]
    Readback(String),
    /// A WGSL shader failed to parse or validate.
    #[error("shader {name}: {message}")]
    Shader {
        /// Shader file.
        name: &'static str,
        /// naga's report.
        message: String,
    },
    /// A mesh that cannot be drawn or picked (indices out of range, non-finite positions, no
    /// triangles, an update of the wrong size).
    #[error("invalid mesh: {0}")]
    Mesh(String),
    /// A colour format or sample count the renderer does not draw into.
    #[error("unsupported render target: {0}")]
    UnsupportedTarget(String),
    /// More point lights than the shader holds.
    #[error("{count} point lights (at most {max})")]
    TooManyLights {
        /// Lights asked for.
        count: usize,
        /// [`crate::renderer::MAX_POINT_LIGHTS`].
        max: usize,
    },
    /// A frame's parameters are not finite or out of range (a light, the background).
    #[error("invalid frame: {0}")]
    InvalidFrame(String),
    /// A handle that names no mesh or texture of the scene.
    #[error("no {kind} {index} in the scene")]
    UnknownHandle {
        /// "mesh" or "texture".
        kind: &'static str,
        /// The handle's index.
        index: usize,
    },
    /// An empty scene has no bounds to frame a camera on.
    #[error("an empty scene cannot be framed")]
    EmptyScene,
    /// A mesh beyond what the picking structure can index.
    #[error("picking: {0}")]
    PickingLimit(String),
    /// A glTF file that could not be read or is malformed; the reader's error is the
    /// [`source`](std::error::Error::source).
    #[error("model file {0}")]
    Gltf(#[from] cgar_gltf::GltfError),
    /// An OBJ file that tobj could not read; tobj's error is the source.
    #[error("model file {file}: {source}")]
    Obj {
        /// The file.
        file: String,
        /// tobj's error.
        #[source]
        source: tobj::LoadError,
    },
    /// A model file whose content cgar cannot draw (an unknown format, no triangles, a mesh
    /// that fails [`crate::mesh::Mesh::new`]'s checks).
    #[error("model file {file}: {problem}")]
    Load {
        /// The file.
        file: String,
        /// What is wrong.
        problem: String,
    },
    /// The AR loop lost its marker (not detected, or no view fits the frame).
    #[error("tracking: {0}")]
    Tracking(String),
    /// A PNG that could not be written.
    #[error("writing {path}: {source}")]
    WritePng {
        /// The file.
        path: String,
        /// The encoder's (or the file system's) error.
        #[source]
        source: png::EncodingError,
    },
    /// A skinned mesh or pose that cannot be drawn: influences of the wrong count, a weight
    /// that is negative or not finite, a joint index beyond the skin, a pose of the wrong
    /// length or not finite, a mesh without a skin, more joints than a uniform palette holds.
    #[error("skinning: {0}")]
    Skin(String),
    /// A mathematical error from `cgar-math` (degenerate camera …).
    #[error(transparent)]
    Math(#[from] cgar_math::MathError),
}

/// Shorthand for `Result<T, RenderError>`.
pub type Result<T, E = RenderError> = std::result::Result<T, E>;
