//! The app's one error type: what went wrong, by cause. The libraries' errors travel whole
//! (each is the [`source`](std::error::Error::source) of its variant); the panels show the
//! [`Display`](std::fmt::Display) sentence.

use std::fmt;
use std::sync::Arc;

/// Everything that can go wrong in the app. Cheap to clone (the errors that cannot be cloned
/// are shared), so a scene can keep the error of a failed setup and show it every frame.
/// `source()` is the library's error itself (not the shared pointer), so it downcasts to
/// `RenderError`, `VideoError`, `MathError` …
#[derive(Debug, Clone)]
pub enum AppError {
    /// A computation of cgar-math refused its input (parallel basis vectors, a singular
    /// matrix, a degenerate camera …).
    Math(cgar_math::MathError),
    /// A simulation or animation of cgar-sim refused its parameters or became unstable.
    Sim(cgar_sim::SimError),
    /// The renderer failed (no adapter, a bad mesh, a model file it cannot read …).
    Render(Arc<cgar_render::error::RenderError>),
    /// A video file or camera could not be read.
    Video(Arc<cgar_video::VideoError>),
    /// Input the scene cannot use — a slider's combination, a typed value, a URL parameter, a
    /// command-line argument, an opened model without triangles — in a sentence naming it.
    Setting(String),
    /// No GPU for the 3D views, or it cannot do what a view needs.
    Gpu(String),
    /// The platform lacks what the app needs (a page without a document, a worker thread that
    /// could not start or stopped).
    Platform(String),
    /// Not yet: a file the browser is still fetching (shown, and tried again next frame).
    Pending(String),
    /// An error in a named part of a scene or of its input ("K2", "?scene=live-ar", a file):
    /// the part is said first, the error itself is the source.
    In {
        /// What the error is about.
        part: String,
        /// The error.
        source: Box<AppError>,
    },
    /// A file could not be written or encoded.
    Write {
        /// The file or what was being written.
        what: String,
        /// The file system's or encoder's error.
        source: Arc<dyn std::error::Error + Send + Sync>,
    },
}

impl fmt::Display for AppError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Self::Math(e) => e.fmt(f),
            Self::Sim(e) => e.fmt(f),
            Self::Render(e) => e.fmt(f),
            Self::Video(e) => e.fmt(f),
            Self::Setting(m) | Self::Gpu(m) | Self::Platform(m) | Self::Pending(m) => {
                f.write_str(m)
            }
            Self::In { part, source } => write!(f, "{part}: {source}"),
            Self::Write { what, source } => write!(f, "{what}: {source}"),
        }
    }
}

impl std::error::Error for AppError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            Self::Math(e) => Some(e),
            Self::Sim(e) => Some(e),
            Self::Render(e) => Some(&**e),
            Self::Video(e) => Some(&**e),
            Self::In { source, .. } => Some(&**source),
            Self::Write { source, .. } => Some(&**source),
            Self::Setting(_) | Self::Gpu(_) | Self::Platform(_) | Self::Pending(_) => None,
        }
    }
}

impl From<cgar_math::MathError> for AppError {
    fn from(e: cgar_math::MathError) -> Self {
        Self::Math(e)
    }
}

impl From<cgar_sim::SimError> for AppError {
    fn from(e: cgar_sim::SimError) -> Self {
        Self::Sim(e)
    }
}

impl From<cgar_render::error::RenderError> for AppError {
    fn from(e: cgar_render::error::RenderError) -> Self {
        Self::Render(Arc::new(e))
    }
}

impl From<cgar_video::VideoError> for AppError {
    fn from(e: cgar_video::VideoError) -> Self {
        Self::Video(Arc::new(e))
    }
}

impl AppError {
    /// A [`AppError::Setting`] from a sentence.
    pub fn setting(message: impl Into<String>) -> Self {
        Self::Setting(message.into())
    }

    /// `e` as an error of `part` ([`AppError::In`]).
    pub fn within(part: impl Into<String>, e: impl Into<AppError>) -> Self {
        Self::In {
            part: part.into(),
            source: Box::new(e.into()),
        }
    }
}

#[cfg(test)]
mod tests {
    use std::error::Error as _;

    use super::*;

    /// The library's error is the source, whole, and the sentence is its own.
    #[test]
    fn library_errors_are_kept_as_the_source() {
        let math = cgar_math::MathError::NonFinite { what: "v" };
        let e = AppError::from(math.clone());
        assert_eq!(e.to_string(), math.to_string());
        let source = e.source().expect("a source");
        assert_eq!(source.downcast_ref::<cgar_math::MathError>(), Some(&math));
        let render = cgar_render::error::RenderError::EmptyScene;
        let e = AppError::from(render);
        assert_eq!(e.to_string(), "an empty scene cannot be framed");
        assert!(matches!(
            e.source()
                .and_then(|s| s.downcast_ref::<cgar_render::error::RenderError>()),
            Some(cgar_render::error::RenderError::EmptyScene)
        ));
        assert!(AppError::setting("x").source().is_none());
        // a named part keeps the error beneath it
        let e = AppError::within("K2", math.clone());
        assert_eq!(e.to_string(), format!("K2: {math}"));
        let inner = e.source().and_then(|s| s.downcast_ref::<AppError>());
        assert!(matches!(inner, Some(AppError::Math(m)) if *m == math));
    }
}
