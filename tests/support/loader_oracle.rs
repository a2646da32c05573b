//! The invariants every model the loaders accept must keep — finite positions, whole triangles
//! with indices in range, one unit normal per vertex, finite transforms and colours; skins
//! with one inverse bind per joint and joints that are nodes, and per vertex a weight row of
//! influences on the skin's joints, non-negative and summing to 1. Shared by the stable fuzzer
//! (`tests/fuzz_loaders.rs`) and the cargo-fuzz targets (`fuzz/`), so both judge alike.
//!
//! Nothing here catches a panic: a panic below a loader is a crash for the fuzzers.

use std::path::Path;

use cgar_render::loaders::LoadedMesh;
use cgar_sim::anim::gltf::GltfSkins;

/// Loads `path` with cgar-render's model loader and, for glTF, cgar-sim's skins, and checks
/// what they return. `Err` names the broken invariant; a file both refuse is `Ok`.
pub fn load_and_check(path: &Path) -> Result<(), String> {
    if let Ok(meshes) = cgar_render::loaders::load_model(path) {
        check_meshes(path, &meshes)?;
    }
    let gltf = path.extension().is_some_and(|e| e == "gltf" || e == "glb");
    if gltf && let Ok(skins) = GltfSkins::load(path) {
        check_skins(path, &skins)?;
    }
    Ok(())
}

/// The invariants of drawable meshes.
pub fn check_meshes(path: &Path, meshes: &[LoadedMesh]) -> Result<(), String> {
    for (k, m) in meshes.iter().enumerate() {
        let g = &m.mesh;
        let n = g.positions.len();
        let broken = if !g.positions.iter().all(|p| p.is_finite()) {
            Some("a non-finite position")
        } else if !g.indices.len().is_multiple_of(3) {
            Some("a partial triangle")
        } else if !g.indices.iter().all(|&i| (i as usize) < n) {
            Some("an index out of range")
        } else if g.normals.len() != n {
            Some("not one normal per vertex")
        } else if !g.normals.iter().all(|v| (v.length() - 1.0).abs() < 1e-3) {
            Some("a normal that is not unit length")
        } else if !g.uvs.is_empty() && (g.uvs.len() != n || !g.uvs.iter().all(|u| u.is_finite())) {
            Some("texture coordinates that are not one finite pair per vertex")
        } else if !m.world_from_object.is_finite() {
            Some("a non-finite model matrix")
        } else if !m.material.base_color.is_finite() {
            Some("a non-finite colour")
        } else {
            None
        };
        if let Some(what) = broken {
            return Err(format!("mesh {k} of {} has {what}", path.display()));
        }
    }
    Ok(())
}

/// The invariants of skinned meshes.
pub fn check_skins(path: &Path, skins: &GltfSkins) -> Result<(), String> {
    for (k, m) in skins.meshes.iter().enumerate() {
        let ok = m.positions.iter().all(|p| p.is_finite())
            && m.indices.iter().all(|&i| (i as usize) < m.positions.len())
            && m.inverse_bind.len() == m.joints.len()
            && m.inverse_bind.iter().all(|b| b.is_finite())
            && m.joints.iter().all(|&j| j < skins.nodes.len());
        if !ok {
            return Err(format!(
                "skinned mesh {k} of {} breaks an invariant",
                path.display()
            ));
        }
        // per vertex: one weight row, at least one influence, each on one of the skin's joints
        // with a finite non-negative weight, the row summing to 1
        if m.weights.len() != m.positions.len() {
            return Err(format!(
                "skinned mesh {k} of {}: {} weight rows for {} vertices",
                path.display(),
                m.weights.len(),
                m.positions.len()
            ));
        }
        for v in 0..m.positions.len() {
            let row: Vec<(usize, f32)> = m.weights.influences(v).collect();
            let sum: f32 = row.iter().map(|x| x.1).sum();
            let fine = !row.is_empty()
                && row
                    .iter()
                    .all(|&(j, w)| j < m.joints.len() && w.is_finite() && w >= 0.0)
                && (sum - 1.0).abs() < 1e-3;
            if !fine {
                return Err(format!(
                    "skinned mesh {k} of {}: vertex {v} has the influences {row:?}",
                    path.display()
                ));
            }
        }
    }
    Ok(())
}
