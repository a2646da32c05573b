//! A seeded mutation fuzzer over the shipped OBJ and glTF models: every mutated file must load
//! or fail with an error, never panic. Both loaders are exercised: cgar-render's model loader
//! and cgar-sim's glTF skin loader.
//!
//! By default each target runs for `CGAR_FUZZ_SECONDS` (default 3) seconds, so the test suite
//! stays quick; run it longer by hand, e.g.
//! `CGAR_FUZZ_SECONDS=600 cargo test --release --test fuzz_loaders -- --nocapture`.
//! An input that panics is saved under `tests/fuzz-regressions/` (commit it as a regression
//! test: files there are replayed first).

use cgar::math::random::SplitMix64;
use std::path::Path;
use std::time::{Duration, Instant};

fn mutate(rng: &mut SplitMix64, data: &[u8]) -> Vec<u8> {
    let mut d = data.to_vec();
    for _ in 0..1 + rng.below(4) {
        let len = d.len().max(1);
        match rng.below(6) {
            0 => {
                let i = rng.below(len);
                if let Some(b) = d.get_mut(i) {
                    *b ^= 1 << rng.below(8);
                }
            }
            1 => {
                let i = rng.below(len);
                let byte = b"0123456789-.,:{}[]\"e/ \nfv#"[rng.below(26)];
                d.insert(i.min(d.len()), byte);
            }
            2 => {
                if !d.is_empty() {
                    let i = rng.below(d.len());
                    let n = rng.below(16).min(d.len() - i);
                    d.drain(i..i + n);
                }
            }
            3 => {
                let keep = rng.below(len);
                d.truncate(keep);
            }
            4 => {
                if !d.is_empty() {
                    let i = rng.below(d.len());
                    let n = (1 + rng.below(64)).min(d.len() - i);
                    let chunk: Vec<u8> = d[i..i + n].to_vec();
                    let at = rng.below(d.len());
                    d.splice(at..at, chunk);
                }
            }
            _ => {
                // replace a number-like byte with a huge or odd value
                if let Some(i) = (0..8)
                    .map(|_| rng.below(len))
                    .find(|&i| d.get(i).is_some_and(u8::is_ascii_digit))
                {
                    let odd: &[&[u8]] = &[b"99999999999", b"-1", b"1e39", b"nan", b"0"];
                    let s = odd[rng.below(odd.len())];
                    d.splice(i..i + 1, s.iter().copied());
                }
            }
        }
    }
    d
}

use cgar_gltf::test_support::model_path as asset;

#[path = "support/loader_oracle.rs"]
mod loader_oracle;

/// Both loaders on `path`: `Err` when either panics (no loader catches panics, so a panic
/// anywhere below them is a crash) or returns a model that breaks its invariants (the oracle
/// the cargo-fuzz targets use too).
fn load_all(path: &Path) -> Result<(), String> {
    std::panic::catch_unwind(|| loader_oracle::load_and_check(path))
        .map_err(|_| format!("a loader panicked on {}", path.display()))?
}

#[test]
fn loaders_never_panic_on_mutated_files() {
    let seconds: u64 = std::env::var("CGAR_FUZZ_SECONDS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(3);
    let regressions = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/fuzz-regressions");
    let dir = std::env::temp_dir().join(format!("cgar-fuzz-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // replay saved crashers first
    if let Ok(entries) = std::fs::read_dir(&regressions) {
        for e in entries.flatten() {
            if let Err(why) = load_all(&e.path()) {
                panic!("regression input {}: {why}", e.path().display());
            }
        }
    }
    let targets = [
        "cube-mtl/cube.obj",
        "cornell-box-mtl/cornell_box.obj",
        "Box/Box.gltf",
        "SimpleSkin/SimpleSkin.gltf",
        "AnimatedTriangle/AnimatedTriangle.gltf",
        "RiggedSimple/RiggedSimple.gltf",
    ];
    let mut total = 0usize;
    for (k, rel) in targets.iter().enumerate() {
        let src = asset(rel);
        let data = std::fs::read(&src).unwrap();
        let ext = src
            .extension()
            .and_then(|e| e.to_str())
            .unwrap_or("bin")
            .to_string();
        let mut rng = SplitMix64::new(k as u64 + 1);
        let deadline = Instant::now() + Duration::from_secs(seconds) / targets.len() as u32;
        let mut runs = 0usize;
        while Instant::now() < deadline {
            let input = mutate(&mut rng, &data);
            let path = dir.join(format!("input.{ext}"));
            std::fs::write(&path, &input).unwrap();
            if let Err(why) = load_all(&path) {
                std::fs::create_dir_all(&regressions).unwrap();
                let keep =
                    regressions.join(format!("crash-{}-{runs}.{ext}", rel.replace('/', "_")));
                std::fs::write(&keep, &input).unwrap();
                panic!("{rel}: mutated input: {why}; saved as {}", keep.display());
            }
            runs += 1;
        }
        eprintln!("fuzz {rel}: {runs} executions without a panic");
        total += runs;
    }
    eprintln!("fuzz total: {total} executions in {seconds} s");
}
