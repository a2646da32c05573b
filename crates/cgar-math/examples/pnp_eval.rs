//! Rotation and translation errors of cgar's PnP on a file of cases written by
//! `tools/pnp_compare.py` (the same noisy data cv2.solvePnP was run on).
//!
//! `cargo run --release -p cgar-math --example pnp_eval -- FILE.json`

use std::process::ExitCode;

use cgar_math::glam::{DMat3, DVec2, DVec3};
use cgar_math::tracking::{Pinhole, PnpMethod, Pose, solve_pnp, solve_square_marker};
use serde_json::Value;

fn vecs(v: &Value) -> Option<Vec<Vec<f64>>> {
    v.as_array()?
        .iter()
        .map(|p| p.as_array()?.iter().map(Value::as_f64).collect())
        .collect()
}

fn stats(name: &str, mut r: Vec<f64>, mut t: Vec<f64>) {
    let q = |v: &mut Vec<f64>, p: f64| {
        v.sort_by(f64::total_cmp);
        v[((v.len() - 1) as f64 * p).round() as usize]
    };
    println!(
        "cgar {name:32}: rot err median {:.4} deg p90 {:.4} | t err median {:.3} mm p90 {:.3}",
        q(&mut r, 0.5),
        q(&mut r, 0.9),
        q(&mut t, 0.5),
        q(&mut t, 0.9)
    );
}

/// Scores cgar's PnP on the peers' noisy cases and prints error quantiles per method.
#[derive(Debug, clap::Parser)]
#[command(name = "pnp_eval", version)]
struct Cli {
    /// The cases: {"cases": [...]} as the peers' script writes them.
    #[arg(value_name = "FILE.json")]
    file: String,
}

fn main() -> ExitCode {
    let path = <Cli as clap::Parser>::parse().file;
    let Ok(text) = std::fs::read_to_string(&path) else {
        eprintln!("error: cannot read {path}");
        return ExitCode::FAILURE;
    };
    let Ok(v) = serde_json::from_str::<Value>(&text) else {
        eprintln!("error: {path} is not JSON");
        return ExitCode::FAILURE;
    };
    let Ok(k) = Pinhole::new(800.0, 800.0, 320.0, 240.0) else {
        return ExitCode::FAILURE;
    };
    let mut res: std::collections::BTreeMap<String, (Vec<f64>, Vec<f64>)> = Default::default();
    for c in v["cases"].as_array().into_iter().flatten() {
        let (Some(o), Some(i), Some(r), Some(t)) = (
            vecs(&c["object_points"]),
            vecs(&c["image_points"]),
            vecs(&c["rotation"]),
            c["translation"]
                .as_array()
                .and_then(|a| a.iter().map(Value::as_f64).collect::<Option<Vec<f64>>>()),
        ) else {
            eprintln!("error: malformed case");
            return ExitCode::FAILURE;
        };
        if t.len() != 3 || r.len() != 3 || r.iter().any(|row| row.len() != 3) {
            eprintln!("error: malformed pose");
            return ExitCode::FAILURE;
        }
        let object: Vec<DVec3> = o.iter().map(|p| DVec3::new(p[0], p[1], p[2])).collect();
        let image: Vec<DVec2> = i.iter().map(|p| DVec2::new(p[0], p[1])).collect();
        let truth = Pose {
            rotation: DMat3::from_cols_array(&[
                r[0][0], r[1][0], r[2][0], r[0][1], r[1][1], r[2][1], r[0][2], r[1][2], r[2][2],
            ]),
            translation: DVec3::new(t[0], t[1], t[2]),
        };
        let case = c["case"].as_str().unwrap_or("?").to_string();
        let mut record = |name: String, pose: Option<Pose>| {
            let e = res.entry(name).or_default();
            match pose {
                Some(p) => {
                    e.0.push(p.rotation_angle_to(&truth).to_degrees());
                    e.1.push((p.translation - truth.translation).length() * 1e3);
                }
                None => {
                    e.0.push(180.0);
                    e.1.push(1e9);
                }
            }
        };
        let lm = solve_pnp(&k, &object, &image, PnpMethod::Lm)
            .ok()
            .map(|s| s.pose);
        record(format!("{case} lm"), lm);
        if image.len() == 4 {
            let sq = solve_square_marker(&k, 0.1, &[image[0], image[1], image[2], image[3]])
                .ok()
                .map(|s| s.best.pose);
            record(format!("{case} square (IPPE + LM)"), sq);
        }
    }
    for (name, (r, t)) in res {
        stats(&name, r, t);
    }
    ExitCode::SUCCESS
}
