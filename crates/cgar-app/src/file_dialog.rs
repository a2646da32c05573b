//! The desktop's own file dialogs (rfd: the XDG desktop portal on Linux, the system dialogs on
//! Windows and macOS), run off the UI thread so the scene keeps drawing while one is open.
//!
//! Where none can open — no D-Bus session for the portal (a bare X server, CI), or
//! `CGAR_FILE_DIALOG=typed` — the File menu's typed-path window stands in; scripted runs and
//! tests always use that window, so no dialog ever waits for a person there.

use std::path::PathBuf;
use std::sync::mpsc;

use crate::file_action::FileAction;

/// Whether the desktop's dialogs can be used: on Linux the portal needs the session bus
/// (`DBUS_SESSION_BUS_ADDRESS`, or the bus socket in `XDG_RUNTIME_DIR`); elsewhere the
/// system's dialogs always exist. `CGAR_FILE_DIALOG=typed` turns them off.
pub fn available() -> bool {
    if std::env::var("CGAR_FILE_DIALOG").is_ok_and(|v| v == "typed") {
        return false;
    }
    if !cfg!(target_os = "linux") {
        return true;
    }
    std::env::var_os("DBUS_SESSION_BUS_ADDRESS").is_some()
        || std::env::var_os("XDG_RUNTIME_DIR")
            .is_some_and(|d| std::path::Path::new(&d).join("bus").exists())
}

/// A dialog open on its own thread, for one File-menu action.
pub struct OpenDialog {
    /// What the chosen path is for.
    pub action: FileAction,
    rx: mpsc::Receiver<Option<PathBuf>>,
}

impl OpenDialog {
    /// Opens the dialog for `action`; a file to write starts as `suggested`.
    pub fn spawn(action: FileAction, suggested: &str) -> Self {
        let (tx, rx) = mpsc::channel();
        let (title, _) = action.prompt();
        let (kind, extensions) = action.filter();
        let dialog = rfd::FileDialog::new()
            .set_title(title)
            .add_filter(kind, extensions);
        let suggested = suggested.to_string();
        std::thread::spawn(move || {
            let chosen = if action.writes() {
                dialog.set_file_name(suggested).save_file()
            } else {
                dialog.pick_file()
            };
            let _ = tx.send(chosen);
        });
        Self { action, rx }
    }

    /// `None` while the dialog is open; then the path chosen, `Some(None)` when cancelled.
    pub fn poll(&self) -> Option<Option<PathBuf>> {
        match self.rx.try_recv() {
            Ok(chosen) => Some(chosen),
            Err(mpsc::TryRecvError::Empty) => None,
            Err(mpsc::TryRecvError::Disconnected) => Some(None),
        }
    }
}
