//! A differential oracle for cgar's glTF reader: the Khronos glTF-Validator judged every file
//! of `tests/gltf-corpus/` (mutations of shipped models, made and judged by
//! `tools/gltf-validator/corpus.mjs`; the verdicts are committed in `verdicts.json`, and CI
//! re-judges the files to keep them current). cgar must agree:
//! - a file the validator accepts without errors loads (cgar-gltf's document, cgar-render's
//!   meshes, and cgar-sim's skins where the file has one);
//! - a file with errors is rejected with an error, unless every one of its errors is in
//!   [`TOLERATED`], a deviation cgar makes on purpose (each with its reason).

use std::path::Path;

/// Validator errors cgar accepts on purpose, with why: a file whose errors are all here may
/// load. Empty: on this corpus cgar rejects every file the validator finds an error in (bounds
/// that disagree with the data, misaligned accessors and the like included, because each such
/// file also breaks a rule cgar checks).
const TOLERATED: &[(&str, &str)] = &[];

#[derive(Debug)]
struct Verdict {
    file: String,
    errors: Vec<String>,
}

/// A minimal reader of verdicts.json's `{"files": [{"file": "...", "errors": ["..."]}]}`
/// (the workspace has no JSON dependency at its root).
fn verdicts(dir: &Path) -> Result<Vec<Verdict>, String> {
    let text = std::fs::read_to_string(dir.join("verdicts.json")).map_err(|e| e.to_string())?;
    let mut out = Vec::new();
    for part in text.split("\"file\":").skip(1) {
        let file = part
            .split('"')
            .nth(1)
            .ok_or_else(|| format!("a file entry without a name: {part:.40}"))?
            .to_string();
        let errs = part
            .split("\"errors\":")
            .nth(1)
            .and_then(|e| e.split(']').next())
            .ok_or_else(|| format!("{file}: no errors list"))?;
        let errors = errs
            .split('"')
            .skip(1)
            .step_by(2)
            .map(str::to_string)
            .collect();
        out.push(Verdict { file, errors });
    }
    Ok(out)
}

/// Loads a file through every glTF consumer of cgar; the first error, if any.
fn load(bytes: &[u8], name: &str) -> Result<(), String> {
    let doc = cgar::gltf::GltfDocument::from_slice(bytes, name).map_err(|e| e.to_string())?;
    cgar::render::loaders::load_gltf_document(&doc, name).map_err(|e| e.to_string())?;
    if !doc.skins.is_empty() {
        cgar::sim::anim::gltf::GltfSkins::from_document(&doc, name).map_err(|e| e.to_string())?;
    }
    Ok(())
}

#[test]
fn cgar_agrees_with_the_khronos_validator() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/gltf-corpus");
    let verdicts = verdicts(&dir).unwrap_or_else(|e| panic!("verdicts.json: {e}"));
    assert!(verdicts.len() >= 100, "{} verdicts", verdicts.len());
    let tolerated = |code: &str| TOLERATED.iter().any(|(c, _)| *c == code);
    let (mut valid, mut rejected, mut tolerated_loads) = (0, 0, 0);
    let mut disagreements = Vec::new();
    for v in &verdicts {
        let bytes = std::fs::read(dir.join(&v.file)).unwrap();
        let got = load(&bytes, &v.file);
        match (&got, v.errors.is_empty()) {
            (Ok(()), true) => valid += 1,
            (Err(e), true) => disagreements.push(format!("{}: valid, but cgar says {e}", v.file)),
            (Err(_), false) => rejected += 1,
            (Ok(()), false) if v.errors.iter().all(|c| tolerated(c)) => tolerated_loads += 1,
            (Ok(()), false) => disagreements.push(format!(
                "{}: the validator reports {:?}, cgar loads it",
                v.file, v.errors
            )),
        }
    }
    eprintln!(
        "gltf differential: {valid} valid loaded, {rejected} invalid rejected, \
         {tolerated_loads} loaded with tolerated errors, {} disagreements",
        disagreements.len()
    );
    assert!(disagreements.is_empty(), "{}", disagreements.join("\n"));
    assert!(
        valid >= 15 && rejected >= 60,
        "{valid} valid, {rejected} rejected"
    );
}

/// What a file holds, as cgar loads it: every mesh's geometry, placement and material, and
/// every skinned mesh's vertices, joints and weights (names, extras, unused nodes and node
/// indices left out: the mutations that keep a file valid change only those).
type Content = (
    Vec<(
        cgar::render::mesh::Mesh,
        glam::Mat4,
        cgar::render::renderer::Material,
    )>,
    Vec<(
        Vec<glam::Vec3>,
        Vec<u32>,
        Vec<usize>,
        cgar::sim::anim::skinning::SkinWeights,
    )>,
);

fn content(bytes: &[u8], name: &str) -> Result<Content, String> {
    let doc = cgar::gltf::GltfDocument::from_slice(bytes, name).map_err(|e| e.to_string())?;
    let meshes = cgar::render::loaders::load_gltf_document(&doc, name)
        .map_err(|e| e.to_string())?
        .into_iter()
        .map(|m| (m.mesh, m.world_from_object, m.material))
        .collect();
    let skins = if doc.skins.is_empty() {
        Vec::new()
    } else {
        cgar::sim::anim::gltf::GltfSkins::from_document(&doc, name)
            .map_err(|e| e.to_string())?
            .meshes
            .into_iter()
            .map(|m| (m.positions, m.indices, m.joints, m.weights))
            .collect()
    };
    Ok((meshes, skins))
}

/// Every file the validator accepts holds its original's content, but for the field its
/// mutation changed: the valid mutations add names, extras, a copyright or an unused node
/// (nothing to load changes), set a valid material (the material may change, nothing else), or
/// add an animation channel or interpolation cgar does not play (meshes and skins unchanged);
/// the GLB is the box's own content.
#[test]
fn valid_mutations_keep_the_original_content() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/gltf-corpus");
    let verdicts = verdicts(&dir).unwrap();
    let read = |f: &str| std::fs::read(dir.join(f)).unwrap();
    let mut compared = 0;
    for v in verdicts.iter().filter(|v| v.errors.is_empty()) {
        // NNN-<model>-<mutation>: the model's unchanged file is the original
        let base = v.file.split('-').nth(1).unwrap_or("box");
        let original = verdicts
            .iter()
            .find(|o| o.file.ends_with(&format!("-{base}-unchanged.gltf")))
            .unwrap_or_else(|| panic!("{}: no unchanged {base}", v.file));
        let (want_meshes, want_skins) = content(&read(&original.file), &original.file).unwrap();
        let (got_meshes, got_skins) = content(&read(&v.file), &v.file).unwrap();
        assert_eq!(got_meshes.len(), want_meshes.len(), "{}", v.file);
        for (g, w) in got_meshes.iter().zip(&want_meshes) {
            assert_eq!(g.0, w.0, "{}: geometry", v.file);
            assert_eq!(g.1, w.1, "{}: placement", v.file);
            if !v.file.contains("material-valid") {
                assert_eq!(g.2, w.2, "{}: material", v.file);
            }
        }
        assert_eq!(got_skins, want_skins, "{}: skins", v.file);
        compared += 1;
    }
    assert!(compared >= 15, "{compared} valid files compared");
}
