//! Test helpers (feature `test-support`) for the crates built on this one: where the shipped
//! models are. Not part of the published API: it resolves a path inside this repository.

use std::path::PathBuf;

/// A shipped model: `$CGAR_ASSETS/rel` when `CGAR_ASSETS` is set, else the repository's
/// `assets/models/rel`. A missing file fails the calling test: the repository ships every
/// model its tests read, so a missing one is a fault, never a reason to skip.
pub fn model_path(rel: &str) -> PathBuf {
    let dir = std::env::var_os("CGAR_ASSETS").map_or_else(
        || PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../assets/models"),
        PathBuf::from,
    );
    let p = dir.join(rel);
    assert!(
        p.exists(),
        "{} is missing (assets/models/ ships it)",
        p.display()
    );
    p
}
