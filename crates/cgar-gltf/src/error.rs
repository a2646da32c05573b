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

#[cfg(test)]
mod tests {
    use super::*;

    /// The message is "file: problem" and `problem()` is that message without the file.
    #[test]
    fn every_variant_names_its_file_and_problem() {
        let (file, text) = ("a/b.gltf".to_string(), "node 3 has two parents".to_string());
        let cases = [
            (
                GltfError::Io {
                    file: file.clone(),
                    message: text.clone(),
                },
                "cannot read: node 3 has two parents",
            ),
            (
                GltfError::Syntax {
                    file: file.clone(),
                    message: text.clone(),
                },
                "not a glTF 2.0 file: node 3 has two parents",
            ),
            (
                GltfError::Invalid {
                    file: file.clone(),
                    problem: text.clone(),
                },
                "node 3 has two parents",
            ),
            (
                GltfError::Unsupported {
                    file: file.clone(),
                    problem: text.clone(),
                },
                "unsupported: node 3 has two parents",
            ),
        ];
        for (e, problem) in cases {
            assert_eq!(e.file(), "a/b.gltf");
            assert_eq!(e.problem(), problem);
            assert_eq!(e.to_string(), format!("a/b.gltf: {problem}"));
        }
    }
}
