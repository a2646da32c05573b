//! What the File menu does with a file: the four actions, their prompts, the file kinds a
//! dialog filters for, and whether they read or write.

/// What the File menu's path window is for (the desktop's: the browser uses its file picker
/// and downloads).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum FileAction {
    /// Open an .obj, .gltf or .glb model.
    OpenModel,
    /// Write every scene's settings as JSON.
    SaveSettings,
    /// Read settings written by Save settings.
    LoadSettings,
    /// Write the window as a PNG.
    SaveScreenshot,
}

impl FileAction {
    /// The window's title and the prompt above its path field.
    pub fn prompt(self) -> (&'static str, &'static str) {
        match self {
            Self::OpenModel => (
                "Open model",
                "Path of an .obj, .gltf or .glb file (or drop one on the window):",
            ),
            Self::SaveSettings => ("Save settings", "Write every scene's settings (JSON) to:"),
            Self::LoadSettings => (
                "Load settings",
                "Read settings (JSON, from Save settings) from:",
            ),
            Self::SaveScreenshot => ("Save screenshot", "Write the window (PNG) to:"),
        }
    }

    /// The kind of file and its extensions, for a file dialog's filter.
    pub fn filter(self) -> (&'static str, &'static [&'static str]) {
        match self {
            Self::OpenModel => ("Model", &["obj", "gltf", "glb"]),
            Self::SaveSettings | Self::LoadSettings => ("cgar settings (JSON)", &["json"]),
            Self::SaveScreenshot => ("PNG image", &["png"]),
        }
    }

    /// Whether the action writes a file (a save dialog) rather than reads one.
    pub fn writes(self) -> bool {
        matches!(self, Self::SaveSettings | Self::SaveScreenshot)
    }

    /// The button that does it.
    pub(crate) fn verb(self) -> &'static str {
        match self {
            Self::OpenModel => "Open",
            Self::SaveSettings | Self::SaveScreenshot => "Save",
            Self::LoadSettings => "Load",
        }
    }
}
