//! Reference scenarios of the animation chapter (Skript 6), computed through cgar-sim.
//!
//! ```text
//! cargo run -q -p cgar-sim --example anim -- <fk_two_bone|ik_two_bone_gd|skin_two_bone|gltf_cesium_man|all>
//! ```
//!
//! Each prints one JSON line. `gltf_cesium_man` reads `assets/models/CesiumMan/CesiumMan.gltf`
//! (relative to the repository root; override with `CGAR_ASSETS`).

use std::error::Error;
use std::path::PathBuf;

use cgar_sim::anim::gltf::GltfSkins;
use cgar_sim::anim::ik::{Chain, GradientDescentParams, gradient_descent};
use cgar_sim::anim::skeleton::Skeleton;
use cgar_sim::anim::skinning::{
    bone_matrices, bone_segments, gaussian_weights, nearest_bone_weights, skin_lbs,
};
use glam::{DVec3, Vec3};
use serde_json::{Value, json};

const NAMES: &[&str] = &[
    "fk_two_bone",
    "ik_two_bone_gd",
    "skin_two_bone",
    "gltf_cesium_man",
];

/// The lecture's chain v = R_y(α)·T₁·R_z(β)·T₂·(0, 0, 0, 1), L₁ = 1, L₂ = 0.8.
fn lecture_chain() -> Result<Chain, Box<dyn Error>> {
    Ok(Chain::new(&[(1.0, DVec3::Y), (0.8, DVec3::Z)])?)
}

fn fk_two_bone() -> Result<Value, Box<dyn Error>> {
    let end = lecture_chain()?
        .forward(&[30f64.to_radians(), 45f64.to_radians()])?
        .end();
    Ok(json!({ "end": end.to_array() }))
}

fn ik_two_bone_gd() -> Result<Value, Box<dyn Error>> {
    let chain = lecture_chain()?;
    let target = chain
        .forward(&[20f64.to_radians(), 70f64.to_radians()])?
        .end();
    let r = gradient_descent(
        &chain,
        target,
        &[0.0, 0.0],
        &GradientDescentParams::default(),
    )?;
    let angles = r.angles.ok_or("gradient descent answers with angles")?;
    Ok(json!({
        "alpha_deg": angles[0].to_degrees(),
        "beta_deg": angles[1].to_degrees(),
        "distance": r.residual,
        "iterations": r.iterations,
    }))
}

fn skin_two_bone() -> Result<Value, Box<dyn Error>> {
    // bones [0, 1] and [1, 2] along +x, 1-DOF joints about z
    let skeleton = Skeleton::chain(&[(1.0, Vec3::Z), (1.0, Vec3::Z)])?;
    let rest = bone_segments(&skeleton, &skeleton.rest_pose())?;
    let vertices: Vec<Vec3> = [0.1, 0.4, 0.7, 0.9, 1.1, 1.3, 1.6, 1.9]
        .iter()
        .map(|&x| Vec3::new(x, 0.2, 0.0))
        .collect();
    let pose = skeleton.pose_from_angles(&[0.0, 90f32.to_radians()])?;
    let matrices = bone_matrices(&skeleton, &pose)?;
    let mut nearest = vec![Vec3::ZERO; vertices.len()];
    skin_lbs(
        &vertices,
        &nearest_bone_weights(&vertices, &rest)?,
        &matrices,
        &mut nearest,
    )?;
    let (weights, _) = gaussian_weights(&vertices, &rest, Some(0.3), None)?;
    let mut gaussian = vec![Vec3::ZERO; vertices.len()];
    skin_lbs(&vertices, &weights, &matrices, &mut gaussian)?;
    let rows = |v: &[Vec3]| v.iter().map(|p| p.to_array()).collect::<Vec<_>>();
    Ok(json!({ "nearest": rows(&nearest), "gaussian_sigma_0_3": rows(&gaussian) }))
}

fn assets() -> PathBuf {
    std::env::var_os("CGAR_ASSETS")
        .map(PathBuf::from)
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../assets/models"))
}

fn gltf_cesium_man() -> Result<Value, Box<dyn Error>> {
    let path = assets().join("CesiumMan/CesiumMan.gltf");
    let skins = GltfSkins::load(&path)?;
    let mut all = Vec::new();
    for m in 0..skins.meshes.len() {
        all.extend(skins.skin(m, Some(0), 1.0)?.0);
    }
    let (lo, hi) = all.iter().fold((Vec3::MAX, Vec3::MIN), |(lo, hi), p| {
        (lo.min(*p), hi.max(*p))
    });
    Ok(json!({
        "vertex_count": all.len(),
        "first_10": all.iter().take(10).map(|p| p.to_array()).collect::<Vec<_>>(),
        "bbox_min": lo.to_array(),
        "bbox_max": hi.to_array(),
    }))
}

fn scenario(name: &str) -> Result<Value, Box<dyn Error>> {
    match name {
        "fk_two_bone" => fk_two_bone(),
        "ik_two_bone_gd" => ik_two_bone_gd(),
        "skin_two_bone" => skin_two_bone(),
        "gltf_cesium_man" => gltf_cesium_man(),
        other => Err(format!("unknown scenario {other:?}; known: {}", NAMES.join(", ")).into()),
    }
}

#[path = "common/json_lines.rs"]
mod json_lines;

fn main() -> std::process::ExitCode {
    json_lines::run(
        "anim",
        "Prints the animation chapter's reference scenarios as JSON lines.",
        NAMES,
        scenario,
    )
}

#[cfg(test)]
mod tests {
    //! Each scenario against an independent derivation.
    use super::*;

    fn arr(v: &Value) -> Vec<f64> {
        v.as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect()
    }

    #[test]
    fn fk_matches_the_written_out_product() {
        let e = arr(&fk_two_bone().unwrap()["end"]);
        // R_y(α) (L₁ + L₂ cos β, L₂ sin β, 0)
        let (a, b) = (30f64.to_radians(), 45f64.to_radians());
        let r = 1.0 + 0.8 * b.cos();
        let want = [a.cos() * r, 0.8 * b.sin(), -a.sin() * r];
        for c in 0..3 {
            assert!((e[c] - want[c]).abs() < 1e-12);
        }
    }

    #[test]
    fn gradient_descent_recovers_the_angles() {
        let r = ik_two_bone_gd().unwrap();
        assert!((r["alpha_deg"].as_f64().unwrap() - 20.0).abs() < 1e-3);
        assert!((r["beta_deg"].as_f64().unwrap() - 70.0).abs() < 1e-3);
        assert!(r["distance"].as_f64().unwrap() <= 1e-6);
    }

    #[test]
    fn skinning_follows_the_turned_bone() {
        let r = skin_two_bone().unwrap();
        let nearest: Vec<Vec<f64>> = r["nearest"].as_array().unwrap().iter().map(arr).collect();
        let xs = [0.1, 0.4, 0.7, 0.9, 1.1, 1.3, 1.6, 1.9];
        for (p, x) in nearest.iter().zip(xs) {
            // bone 0 (x < 1) stays; bone 1 turns +90° about z at (1, 0, 0): (x, 0.2) ↦ (0.8, x − 1)
            let want = if x < 1.0 {
                [x, 0.2, 0.0]
            } else {
                [0.8, x - 1.0, 0.0]
            };
            for c in 0..3 {
                assert!((p[c] - want[c]).abs() < 1e-6, "{p:?} vs {want:?}");
            }
        }
        // Gaussian weights by hand: wᵢ ∝ exp(−dᵢ²/(2σ²)) with the segment distances
        let gauss: Vec<Vec<f64>> = r["gaussian_sigma_0_3"]
            .as_array()
            .unwrap()
            .iter()
            .map(arr)
            .collect();
        for (p, x) in gauss.iter().zip(xs) {
            let d0 = if x <= 1.0 {
                0.2f64
            } else {
                ((x - 1.0) * (x - 1.0) + 0.04f64).sqrt()
            };
            let d1 = if x >= 1.0 {
                0.2f64
            } else {
                ((1.0 - x) * (1.0 - x) + 0.04f64).sqrt()
            };
            let (w0, w1) = ((-d0 * d0 / 0.18).exp(), (-d1 * d1 / 0.18).exp());
            let (w0, w1) = (w0 / (w0 + w1), w1 / (w0 + w1));
            let want = [w0 * x + w1 * 0.8, w0 * 0.2 + w1 * (x - 1.0), 0.0];
            for c in 0..3 {
                assert!((p[c] - want[c]).abs() < 1e-5, "x = {x}: {p:?} vs {want:?}");
            }
        }
    }

    #[test]
    fn cesium_man_loads_and_skins() {
        let r = gltf_cesium_man().unwrap();
        assert!(r["vertex_count"].as_u64().unwrap() > 3000);
        assert_eq!(r["first_10"].as_array().unwrap().len(), 10);
        let (lo, hi) = (arr(&r["bbox_min"]), arr(&r["bbox_max"]));
        // a walking man about 1.5 m tall
        let size = (0..3).map(|c| hi[c] - lo[c]).fold(0.0, f64::max);
        assert!((1.0..2.5).contains(&size), "{lo:?} {hi:?}");
    }
}
