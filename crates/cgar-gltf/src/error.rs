//! The error type of `cgar-gltf`.

use thiserror::Error;

/// Why a glTF file could not be read. Every variant names the file (or the name given for
/// bytes in memory) and says what is wrong in a sentence.
#[derive(Debug, Clone, PartialEq, Eq, Error)]
pub enum GltfError {
    /// The file (or a buffer or image it names) could not be read.
    #[error("{file}: cannot read: {message}")]
    Io {
        /// The file.
        file: String,
        /// The operating system's or URI decoder's message.
        message: String,
    },
    /// Not glTF at all: broken JSON or a broken GLB container.
    #[error("{file}: not a glTF 2.0 file: {message}")]
    Syntax {
        /// The file.
        file: String,
        /// The parser's message.
        message: String,
    },
    /// Well-formed, but breaks a rule of the glTF 2.0 specification (an index out of range,
    /// an accessor reading past its buffer view, a node cycle, a key time that goes back …).
    #[error("{file}: {problem}")]
    Invalid {
        /// The file.
        file: String,
        /// What is wrong, with the object's index.
        problem: String,
    },
    /// Valid glTF that cgar does not read (an accessor type the specification allows only
    /// elsewhere, an image format it cannot convert).
    #[error("{file}: unsupported: {problem}")]
    Unsupported {
        /// The file.
        file: String,
        /// What is not supported.
        problem: String,
    },
}

impl GltfError {
    /// The file the error is about.
    pub fn file(&self) -> &str {
        match self {
            Self::Io { file, .. }
            | Self::Syntax { file, .. }
            | Self::Invalid { file, .. }
            | Self::Unsupported { file, .. } => file,
        }
    }

    /// The problem without the file name (for errors that carry the file separately).
    pub fn problem(&self) -> String {
        match self {
            Self::Io { message, .. } => format!("cannot read: {message}"),
            Self::Syntax { message, .. } => format!("not a glTF 2.0 file: {message}"),
            Self::Invalid { problem, .. } => problem.clone(),
            Self::Unsupported { problem, .. } => format!("unsupported: {problem}"),
        }
    }
}

/// Shorthand for `Result<T, GltfError>`.
pub type Result<T, E = GltfError> = std::result::Result<T, E>;
