//! Shared by the fuzz targets: the loaders read files, so each input is written to a
//! per-process scratch file first.

use std::path::PathBuf;

/// Writes `data` to a scratch file named `name` and returns its path. When
/// `CGAR_FUZZ_SIDECARS` names directories (`:`-separated), their buffers, materials and
/// images are copied next to it once, so external `.bin`/`.mtl`/texture references resolve
/// and the fuzzer reaches the buffer and accessor code.
pub fn scratch(name: &str, data: &[u8]) -> Option<PathBuf> {
    let dir = std::env::temp_dir().join(format!("cgar-fuzz-{}", std::process::id()));
    static SIDECARS: std::sync::Once = std::sync::Once::new();
    std::fs::create_dir_all(&dir).ok()?;
    SIDECARS.call_once(|| {
        let Ok(list) = std::env::var("CGAR_FUZZ_SIDECARS") else {
            return;
        };
        for src in list.split(':') {
            let Ok(entries) = std::fs::read_dir(src) else {
                continue;
            };
            for e in entries.flatten() {
                let path = e.path();
                let keep = path
                    .extension()
                    .and_then(|x| x.to_str())
                    .is_some_and(|x| matches!(x, "bin" | "mtl" | "png" | "jpg" | "jpeg"));
                if keep && let Some(file) = path.file_name() {
                    let _ = std::fs::copy(&path, dir.join(file));
                }
            }
        }
    });
    let p = dir.join(name);
    std::fs::write(&p, data).ok()?;
    Some(p)
}
