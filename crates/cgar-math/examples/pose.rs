//! Camera pose from 2D–3D correspondences, in OpenCV's `solvePnP` convention.
//!
//! `cargo run -q -p cgar-math --example pose -- FILE.json` where the file holds
//! `{"intrinsics": {"fx", "fy", "cx", "cy"}, "object_points": [[x,y,z]...],
//! "image_points": [[u,v]...], "method": "lm" | "planar"}` and prints one JSON line
//! `{"rotation": [[...]] (camera_from_object, rows), "translation": [x,y,z],
//! "reprojection_rms": r, "iterations": n}`.

use std::process::ExitCode;

use cgar_math::glam::{DVec2, DVec3};
use cgar_math::tracking::{Pinhole, PnpMethod, PnpSolution, solve_pnp};
use serde_json::{Value, json};

fn field<'a>(v: &'a Value, key: &str) -> Result<&'a Value, String> {
    v.get(key).ok_or_else(|| format!("missing field \"{key}\""))
}

fn number(v: &Value, key: &str) -> Result<f64, String> {
    field(v, key)?
        .as_f64()
        .ok_or_else(|| format!("field \"{key}\" must be a number"))
}

fn points<const N: usize>(v: &Value, key: &str) -> Result<Vec<[f64; N]>, String> {
    let arr = field(v, key)?
        .as_array()
        .ok_or_else(|| format!("\"{key}\" must be an array of {N}-vectors"))?;
    arr.iter()
        .enumerate()
        .map(|(i, p)| {
            let c = p
                .as_array()
                .filter(|c| c.len() == N)
                .ok_or_else(|| format!("\"{key}\"[{i}] must have {N} numbers"))?;
            let mut out = [0.0; N];
            for (o, x) in out.iter_mut().zip(c) {
                *o = x
                    .as_f64()
                    .ok_or_else(|| format!("\"{key}\"[{i}] must have {N} numbers"))?;
            }
            Ok(out)
        })
        .collect()
}

fn solve(text: &str) -> Result<PnpSolution, String> {
    let v: Value = serde_json::from_str(text).map_err(|e| format!("bad JSON: {e}"))?;
    let i = field(&v, "intrinsics")?;
    let k = Pinhole::new(
        number(i, "fx")?,
        number(i, "fy")?,
        number(i, "cx")?,
        number(i, "cy")?,
    )
    .map_err(|e| e.to_string())?;
    let object: Vec<DVec3> = points::<3>(&v, "object_points")?
        .into_iter()
        .map(DVec3::from_array)
        .collect();
    let image: Vec<DVec2> = points::<2>(&v, "image_points")?
        .into_iter()
        .map(DVec2::from_array)
        .collect();
    let method = match v.get("method").and_then(Value::as_str).unwrap_or("lm") {
        "lm" => PnpMethod::Lm,
        "planar" => PnpMethod::Planar,
        other => {
            return Err(format!(
                "unknown method \"{other}\" (use \"lm\" or \"planar\")"
            ));
        }
    };
    solve_pnp(&k, &object, &image, method).map_err(|e| e.to_string())
}

/// Solves PnP for the points in a JSON file and prints the pose in OpenCV's solvePnP
/// convention as one JSON line.
#[derive(Debug, clap::Parser)]
#[command(name = "pose", version)]
struct Cli {
    /// The input: {"intrinsics": {"fx", "fy", "cx", "cy"}, "object_points": [[x, y, z], …],
    /// "image_points": [[u, v], …], "method": "lm" | "planar" (default "lm")}.
    #[arg(value_name = "FILE.json")]
    file: String,
}

fn main() -> ExitCode {
    let path = <Cli as clap::Parser>::parse().file;
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) => {
            eprintln!("error: cannot read {path}: {e}");
            return ExitCode::FAILURE;
        }
    };
    match solve(&text) {
        Ok(s) => {
            let r = s.pose.rotation.transpose(); // columns of the transpose = rows
            let out = json!({
                "rotation": [r.x_axis.to_array(), r.y_axis.to_array(), r.z_axis.to_array()],
                "translation": s.pose.translation.to_array(),
                "reprojection_rms": s.reprojection_rms,
                "iterations": s.iterations,
            });
            println!("{out}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {path}: {e}");
            ExitCode::FAILURE
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_marker_file_and_reports_bad_ones() {
        let text = r#"{"intrinsics": {"fx": 800, "fy": 800, "cx": 320, "cy": 240},
            "object_points": [[-0.05,0.05,0],[0.05,0.05,0],[0.05,-0.05,0],[-0.05,-0.05,0]],
            "image_points": [[280,200],[360,200],[360,280],[280,280]], "method": "planar"}"#;
        let s = solve(text).unwrap();
        // a frontal 0.1 m square 80 px wide at f = 800 is 1 m away, facing the camera:
        // object y up is image y down, R = diag(1, −1, −1)
        assert!((s.pose.translation - DVec3::new(0.0, 0.0, 1.0)).length() < 1e-9);
        let flip = cgar_math::glam::DMat3::from_diagonal(DVec3::new(1.0, -1.0, -1.0));
        assert!(
            (s.pose.rotation - flip)
                .to_cols_array()
                .iter()
                .all(|v| v.abs() < 1e-9)
        );
        assert!(s.reprojection_rms < 1e-9);
        assert!(solve("{").unwrap_err().contains("bad JSON"));
        assert!(
            solve(r#"{"intrinsics": {"fx": 1}}"#)
                .unwrap_err()
                .contains("fy")
        );
        let few = text.replace("[[280,200],", "[");
        assert!(solve(&few).is_err());
    }
}
