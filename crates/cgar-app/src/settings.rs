//! Settings that persist and travel: every scene's settings and the scene shown, as one
//! versioned JSON document — what File → Save settings writes, File → Load settings reads, and
//! the app keeps between interactive runs (eframe's storage: a file on the desktop, the
//! browser's local storage). Loading is all or nothing: a file of another format or version,
//! an unknown scene or a bad field is an error naming it, and nothing changes.

use std::collections::BTreeMap;

use serde::{Deserialize, Serialize};
use serde_json::Value;

use crate::scenes::{Scene, SettingsFieldError};

/// The `format` every settings file names.
pub const FORMAT: &str = "cgar-settings";
/// The version this build writes and reads; a file of another version is refused (its
/// fields may mean something else).
pub const VERSION: u32 = 1;
/// The key of eframe's storage the settings are kept under.
pub const STORAGE_KEY: &str = "cgar-settings";

/// The document.
#[derive(Debug, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct SettingsFile {
    format: String,
    version: u32,
    /// The scene shown.
    scene: String,
    /// Each scene's settings by scene name (a scene left out keeps its own).
    scenes: BTreeMap<String, serde_json::Value>,
}

/// Why a settings document was refused.
#[derive(Debug, thiserror::Error)]
pub enum SettingsError {
    /// Not JSON, or not a settings document's shape.
    #[error("not a cgar settings file: {0}")]
    Syntax(#[source] serde_json::Error),
    /// Another `format` field.
    #[error("format: {found:?} is not {FORMAT:?}")]
    Format {
        /// The format the file names.
        found: String,
    },
    /// Another `version`.
    #[error("version: the file is version {found}, this cgar reads version {VERSION}")]
    Version {
        /// The version the file names.
        found: u32,
    },
    /// A scene name the app does not have.
    #[error("{field}: there is no scene {name:?}")]
    UnknownScene {
        /// Where the name stands (`scene` or `scenes.NAME`).
        field: String,
        /// The name.
        name: String,
    },
    /// A scene's settings with a bad, missing or unknown field.
    #[error("scenes.{scene}{field}: {source}")]
    Field {
        /// The scene.
        scene: String,
        /// The field's path inside the scene's settings (`.params.k_shear`; empty when the
        /// shape is right and a value is not, such as an unknown enum variant: serde's
        /// sentence names it).
        field: String,
        /// serde's error.
        #[source]
        source: SettingsFieldError,
    },
}

/// Every scene's settings and the name of the one shown, as pretty-printed JSON.
pub fn save(scenes: &mut [Box<dyn Scene>], current: usize) -> String {
    let file = SettingsFile {
        format: FORMAT.into(),
        version: VERSION,
        scene: scenes[current].info().name.into(),
        scenes: scenes
            .iter_mut()
            .map(|s| (s.info().name.to_string(), s.settings_json()))
            .collect(),
    };
    // a struct of strings, numbers and JSON values: serialising cannot fail
    serde_json::to_string_pretty(&file).unwrap_or_default()
}

/// Reads `text` into the scenes (each checked before any is changed) and returns the index
/// of the scene the file shows.
pub fn load(scenes: &mut [Box<dyn Scene>], text: &str) -> Result<usize, SettingsError> {
    let file: SettingsFile = serde_json::from_str(text).map_err(SettingsError::Syntax)?;
    if file.format != FORMAT {
        return Err(SettingsError::Format { found: file.format });
    }
    if file.version != VERSION {
        return Err(SettingsError::Version {
            found: file.version,
        });
    }
    let index = |name: &str| scenes.iter().position(|s| s.info().name == name);
    let current = index(&file.scene).ok_or_else(|| SettingsError::UnknownScene {
        field: "scene".into(),
        name: file.scene.clone(),
    })?;
    let mut taken = Vec::with_capacity(file.scenes.len());
    for (name, value) in &file.scenes {
        let i = index(name).ok_or_else(|| SettingsError::UnknownScene {
            field: format!("scenes.{name}"),
            name: name.clone(),
        })?;
        if let Err(source) = scenes[i].check_settings(value) {
            let mut field = String::new();
            first_difference(value, &scenes[i].settings_json(), &mut field);
            return Err(SettingsError::Field {
                scene: name.clone(),
                field,
                source,
            });
        }
        taken.push((i, value));
    }
    for (i, value) in taken {
        // checked above: restoring the same value cannot fail
        let _ = scenes[i].restore_settings(value);
    }
    Ok(current)
}

/// Where `found` first departs from the shape of `expected` (the scene's own settings, which
/// its type reads): a key missing or extra, or a value of another JSON type; the path is
/// appended to `path` (`.params.k_shear`, `.points[2]`). A null on either side is no
/// difference (an optional value set or not). True when a difference was found.
fn first_difference(found: &Value, expected: &Value, path: &mut String) -> bool {
    match (found, expected) {
        (Value::Null, _) | (_, Value::Null) => false,
        (Value::Object(f), Value::Object(e)) => {
            let missing = e.keys().find(|k| !f.contains_key(*k));
            let extra = f.keys().find(|k| !e.contains_key(*k));
            if let Some(k) = missing.or(extra) {
                path.push('.');
                path.push_str(k);
                return true;
            }
            f.iter().any(|(k, v)| {
                let len = path.len();
                path.push('.');
                path.push_str(k);
                let found = first_difference(v, &e[k], path);
                if !found {
                    path.truncate(len);
                }
                found
            })
        }
        (Value::Array(f), Value::Array(e)) => f.iter().zip(e).enumerate().any(|(i, (v, w))| {
            let len = path.len();
            path.push_str(&format!("[{i}]"));
            let found = first_difference(v, w, path);
            if !found {
                path.truncate(len);
            }
            found
        }),
        (f, e) => std::mem::discriminant(f) != std::mem::discriminant(e),
    }
}
