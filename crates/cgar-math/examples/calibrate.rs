//! Camera calibration from views of a planar target (Zhang's closed form + Levenberg–Marquardt).
//!
//! `cargo run -q -p cgar-math --example calibrate -- FILE.json` where the file holds
//! `{"views": [{"object": [[x, y], …], "image": [[u, v], …]}, …], "radial_distortion": bool}`
//! (target points on its plane z = 0, pixels with centres at integers) and prints one JSON
//! line `{"fx", "fy", "cx", "cy", "k1", "k2", "rms_px", "iterations",
//! "closed_form": {"fx", "fy", "cx", "cy"}}`.

use std::process::ExitCode;

use cgar_math::glam::DVec2;
use cgar_math::tracking::{CalibrationParams, CalibrationView, calibrate};
use serde_json::{Value, json};

fn points(v: &Value, what: &str) -> Result<Vec<DVec2>, String> {
    v.as_array()
        .ok_or_else(|| format!("{what} must be an array of [x, y] pairs"))?
        .iter()
        .enumerate()
        .map(|(i, p)| match p.as_array().map(|a| a.as_slice()) {
            Some([x, y]) => match (x.as_f64(), y.as_f64()) {
                (Some(x), Some(y)) => Ok(DVec2::new(x, y)),
                _ => Err(format!("{what}[{i}] must hold two numbers")),
            },
            _ => Err(format!("{what}[{i}] must be [x, y]")),
        })
        .collect()
}

fn run(path: &str) -> Result<Value, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{path}: {e}"))?;
    let v: Value = serde_json::from_str(&text).map_err(|e| format!("{path}: {e}"))?;
    let views = v
        .get("views")
        .and_then(Value::as_array)
        .ok_or("missing array \"views\"")?
        .iter()
        .enumerate()
        .map(|(i, view)| {
            Ok(CalibrationView {
                object: points(&view["object"], &format!("views[{i}].object"))?,
                image: points(&view["image"], &format!("views[{i}].image"))?,
            })
        })
        .collect::<Result<Vec<_>, String>>()?;
    let params = CalibrationParams {
        radial_distortion: v
            .get("radial_distortion")
            .and_then(Value::as_bool)
            .unwrap_or(true),
        ..CalibrationParams::default()
    };
    let cal = calibrate(&views, &params).map_err(|e| e.to_string())?;
    let (k, c) = (cal.intrinsics, cal.closed_form);
    Ok(json!({
        "fx": k.fx, "fy": k.fy, "cx": k.cx, "cy": k.cy,
        "k1": cal.distortion[0], "k2": cal.distortion[1],
        "rms_px": cal.rms_px, "iterations": cal.iterations,
        "closed_form": {"fx": c.fx, "fy": c.fy, "cx": c.cx, "cy": c.cy},
    }))
}

fn main() -> ExitCode {
    let Some(path) = std::env::args().nth(1) else {
        eprintln!("usage: calibrate FILE.json");
        return ExitCode::FAILURE;
    };
    match run(&path) {
        Ok(v) => {
            println!("{v}");
            ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("calibrate: {e}");
            ExitCode::FAILURE
        }
    }
}
