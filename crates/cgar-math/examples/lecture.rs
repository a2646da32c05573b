//! The lecture's exercises and worked examples, computed through cgar-math's public API.
//!
//! ```text
//! cargo run -q -p cgar-math --example lecture -- <id>|all
//! ```
//!
//! prints one JSON object per line, `{"exercise": "<id>", ...}`, and
//!
//! ```text
//! cargo run -q -p cgar-math --example lecture -- check <id> <answer>…
//! ```
//!
//! checks an answer against [`cgar_math::exercises`]' key, printing one line
//! `{"exercise": "<id>", "correct": bool, "wrong": [parts]}`. Matrices are arrays of rows,
//! vectors arrays. Inputs are the lecture's, with the decisions of `cgar_math::lecture_notes`. Nothing here is
//! a literal answer: every number comes out of the library.

use std::error::Error;

use cgar_math::MathError;
use cgar_math::camera::lecture::{
    LectureCamera, LecturePipeline, central_projection, perspective_divide, unit_cube_coordinate,
    unit_cube_depth,
};
use cgar_math::camera::{Intrinsics, PixelProjection};
use cgar_math::coords::{Basis2, Camera2d, change_of_basis_2d};
use cgar_math::curves::{FnBasis, weights};
use cgar_math::geometry::{Line, Plane, intersect_line_plane, intersect_lines_2d};
use cgar_math::matrix::f64::{mat2_rotation, mat2_scaling, rows_2, rows_3};
use cgar_math::matrix::{Matrix, inverse_2x2};
use cgar_math::scene_graph::SceneGraph;
use cgar_math::tracking::{Intrinsics1d, MarkerCamera2d};
use cgar_math::transform::f64 as transform;
use cgar_math::vector::{
    angle, cross_f64, dot, length, normalize, orthogonal_2d_f64, parallelogram_area, point_h_2d,
    project, scale, triangle_area,
};
use glam::{DMat2, DMat4, DVec2, DVec3, Vec2, Vec3};
use serde_json::{Value, json};

type Res = Result<Value, Box<dyn Error>>;

use cgar_math::exercises::IDS;

fn v2(v: DVec2) -> Value {
    json!(v.to_array())
}
fn v3(v: DVec3) -> Value {
    json!(v.to_array())
}

fn exercise(id: &str) -> Res {
    let fields = match id {
        // Übung 1.1: normalise (1, 1).
        "1.1" => json!({ "v": v2(normalize(DVec2::new(1.0, 1.0))?) }),
        // Übung 1.2: the difference of two position vectors is a direction vector — in
        // homogeneous coordinates w = 1 − 1 = 0.
        "1.2" => {
            let (p, q) = (
                point_h_2d(Vec2::new(3.0, 1.0)),
                point_h_2d(Vec2::new(1.0, 2.0)),
            );
            let d = q - p;
            json!({
                "answer": "a direction vector (Richtungsvektor): the difference of two position vectors has w = 1 − 1 = 0",
                "check": { "p": p.to_array(), "q": q.to_array(), "q_minus_p": d.to_array(), "w": d.z },
            })
        }
        // Übung 1.3: scale (−1, 2) by 1.5.
        "1.3" => json!({ "v": v2(scale(DVec2::new(-1.0, 2.0), 1.5)) }),
        // Übung 1.4: (−1, 2) · (2, 1).
        "1.4" => json!({ "dot": dot(DVec2::new(-1.0, 2.0), DVec2::new(2.0, 1.0)) }),
        // Übung 1.5: angle between (2, 0) and (0, 1), in degrees.
        "1.5" => {
            let phi = angle(DVec2::new(2.0, 0.0), DVec2::new(0.0, 1.0))?;
            json!({ "angle_deg": phi.to_degrees() })
        }
        // Übung 1.6: distance of Q from the line through P along v, via the projection.
        "1.6" => {
            let (p, q, v) = (
                DVec2::new(1.0, 1.0),
                DVec2::new(2.0, 4.0),
                DVec2::new(4.0, 1.0),
            );
            let proj = project(q - p, v)?;
            let foot = p + proj.vector;
            json!({ "s": proj.length, "foot": foot.to_array(), "distance": length(q - foot) })
        }
        // Übung 1.7: a non-zero vector perpendicular to (−1, 2): turn it by 90° (Skript 1.1.5).
        "1.7" => {
            let v = DVec2::new(-1.0, 2.0);
            let w = orthogonal_2d_f64(v);
            json!({ "vector": v2(w), "dot": dot(v, w), "length": length(w) })
        }
        // Übung 1.8 with two parallel vectors.
        "1.8" => {
            let c = cross_f64(DVec3::new(1.0, 2.0, 3.0), DVec3::new(2.0, 4.0, 6.0));
            json!({ "cross_norm": length(c) })
        }
        // Übung 1.9: the triangle between v and w is half their parallelogram.
        "1.9" => {
            let (v, w) = (Vec3::new(3.0, 0.0, 0.0), Vec3::new(1.0, 2.0, 0.0));
            json!({
                "answer": "the triangle spanned by v and w is half the parallelogram: A = |v × w| / 2",
                "check": {
                    "v": v.to_array(),
                    "w": w.to_array(),
                    "parallelogram": parallelogram_area(v, w),
                    "triangle": triangle_area(v, w),
                },
            })
        }
        // 2.1.3: the fish/apple system ((1, 1), (1, −2)) x = (18, 0), by the 2×2 formula.
        "2.0" => {
            let a = DMat2::from_cols_array_2d(&[[1.0, 1.0], [1.0, -2.0]]); // columns
            let inv = inverse_2x2(a)?;
            let x = inv * DVec2::new(18.0, 0.0);
            json!({ "inverse": inv.transpose().to_cols_array_2d(), "x": x.to_array() })
        }
        // Übung 2.1: A·B and A·v.
        "2.1" => {
            let a = Matrix::from_rows(&[&[2.0, 1.0], &[5.0, 3.0]])?;
            let b = Matrix::from_rows(&[&[-1.0, 1.0], &[-2.0, 2.0]])?;
            json!({ "ab": a.mul(&b)?.to_rows(), "av": a.mul_vec(&[2.0, 3.0])? })
        }
        // Übung 2.2: inverse of ((2, 1), (5, 3)).
        "2.2" => {
            let m = DMat2::from_cols_array_2d(&[[2.0, 5.0], [1.0, 3.0]]); // columns
            json!({ "inverse": inverse_2x2(m)?.transpose().to_cols_array_2d() })
        }
        // Übung 2.3: scale x by 0.5 and y by 3, applied to (2, 2).
        "2.3" => json!({ "v": v2(mat2_scaling(0.5, 3.0) * DVec2::new(2.0, 2.0)) }),
        // Übung 2.4: rotate the unit axes by 45° counter-clockwise.
        "2.4" => {
            let r = mat2_rotation(45f64.to_radians());
            json!({ "e0": v2(r * DVec2::X), "e1": v2(r * DVec2::Y) })
        }
        // Übung 3.1: rotate by 45° counter-clockwise, then translate by (1, 2).
        "3.1" => {
            let m = transform::compose_2d(&[
                transform::translation_2d(DVec2::new(1.0, 2.0)),
                transform::rotation_2d(45f64.to_radians()),
            ]);
            json!({ "m": rows_3(m) })
        }
        // Beispiel 1 of 3.1.5: v₁ = (1, 1) in T₁, to Cartesian and to T₂.
        // Übung 3.2: a 2D basis of two perpendicular vectors of length √2, one pointing
        // north-east: b₀ = √2 · normalize(1, 1), b₁ = b₀ turned by 90°.
        "3.2" => {
            let b0 = scale(normalize(DVec2::new(1.0, 1.0))?, 2f64.sqrt());
            let b1 = orthogonal_2d_f64(b0);
            json!({
                "basis": [b0.to_array(), b1.to_array()],
                "lengths": [length(b0), length(b1)],
                "dot": dot(b0, b1),
            })
        }
        "B3.1" => {
            let t1 = Basis2::new(DVec2::new(1.0, 1.0), DVec2::new(-1.0, 1.0))?;
            let t2 = Basis2::new(DVec2::new(1.0, -1.0), DVec2::new(1.0, 1.0))?;
            let v1 = DVec2::new(1.0, 1.0);
            json!({
                "v_cartesian": v2(t1.to_cartesian(v1)),
                "v_in_t2": v2(change_of_basis_2d(&t1, &t2) * v1),
            })
        }
        // Übung 3.3: A maps Cartesian → T; the basis vectors are the columns of A⁻¹.
        "3.3" => {
            let a = cgar_math::matrix::f64::mat2_from_rows([
                [3.0 / 14.0, -2.0 / 14.0],
                [1.0 / 14.0, 4.0 / 14.0],
            ]);
            let [x1, y1] = Basis2::from_inverse_matrix(a)?.vectors();
            json!({ "x1": v2(x1), "y1": v2(y1) })
        }
        // Übung 3.4: K₁ → K₂.
        "3.4" => {
            let k1 = Basis2::new(DVec2::new(1.0, 1.0), DVec2::new(2.0, 3.0))?;
            let k2 = Basis2::new(DVec2::new(1.0, 0.5), DVec2::new(0.5, 1.0))?;
            json!({ "m": rows_2(change_of_basis_2d(&k1, &k2)) })
        }
        // Übung 3.5: the 2D camera at (3, 3) looking at (4, 4) sees p_c = (0.25, 1).
        "3.5" => {
            let cam = Camera2d::look_at(DVec2::new(3.0, 3.0), DVec2::new(4.0, 4.0))?;
            json!({ "p": v2(cam.to_world(DVec2::new(0.25, 1.0))) })
        }
        "B3.2" => running_camera_example()?,
        // Übung 3.6: camera at the origin looking along z, near 1, far 5, p = (y, z) = (3, 3).
        "3.6" => {
            let cam = LectureCamera::look_at(DVec3::ZERO, DVec3::Z, DVec3::Y)?;
            let p_cam =
                transform::transform_point(cam.camera_from_world(), DVec3::new(0.0, 3.0, 3.0))?;
            let (near, far, y_limit) = (1.0, 5.0, 5.0);
            let image = perspective_divide(central_projection(near)? * p_cam.extend(1.0))?;
            // decision 12 of cgar_math::lecture_notes: the view volume bounded at y = ±5 at the
            // far plane is ±5·near/far on the image plane
            let half_extent = y_limit * near / far;
            // the two other readings: ±5 bounds the image plane itself, and the printed
            // solution's box formula applied to the unprojected y
            json!({
                "y_projected": image.y,
                "z_unit_cube": unit_cube_depth(p_cam.z, near, far)?,
                "y_unit_cube": unit_cube_coordinate(image.y, half_extent)?,
                "y_unit_cube_image_plane": unit_cube_coordinate(image.y, y_limit)?,
                "y_unit_cube_printed": unit_cube_coordinate(p_cam.y, y_limit)?,
                "note": "y_unit_cube: ±5 bounds the far plane (±1 on the near plane); \
                    y_unit_cube_image_plane: ±5 bounds the image plane; y_unit_cube_printed: the \
                    lecture's 0.6, the box formula on the unprojected y = 3",
            })
        }
        // Tracking exercise 3.3 (decision 5 of cgar_math::lecture_notes): evaluated at eye = (1, 4); at (4, 1) the
        // marker is behind the camera.
        "T3.3" => {
            let k = Intrinsics1d::from_rows([[128.0, 128.0], [0.0, 1.0]])?;
            let corners = [DVec2::new(3.0, 1.0), DVec2::new(4.0, 2.0)];
            let observed = [150.0, 100.0];
            let y_c = DVec2::new(1.0, -1.0);
            let cam = MarkerCamera2d::new(DVec2::new(1.0, 4.0), y_c)?;
            let pixels = cam.project(&k, &corners)?;
            let error = cam.reprojection_error(&k, &corners, &observed)?;
            let guess = MarkerCamera2d::new(DVec2::new(4.0, 1.0), y_c)?;
            let behind = matches!(
                guess.reprojection_error(&k, &corners, &observed),
                Err(MathError::BehindCamera { .. })
            );
            json!({
                "eye_1_4": { "pixels": pixels, "error": error },
                "eye_4_1_behind_camera": behind,
            })
        }
        // Übung 4.1: b₀ = 1 − λ², b₁ = λ² at λ = 0.5.
        "4.1" => {
            let basis = FnBasis::<f64>::new(vec![Box::new(|l| 1.0 - l * l), Box::new(|l| l * l)]);
            json!({ "weights": weights(&basis, 0.5)? })
        }
        // Übung 7.1: g₁ = (1, 2) + s (1, 0), g₂ = (−1, −1) + t (1, 1).
        "7.1" => {
            let g1 = Line::new(DVec2::new(1.0, 2.0), DVec2::new(1.0, 0.0))?;
            let g2 = Line::new(DVec2::new(-1.0, -1.0), DVec2::new(1.0, 1.0))?;
            let i = intersect_lines_2d(&g1, &g2)?;
            json!({ "point": v2(i.point), "s": i.s, "t": i.t })
        }
        // Übung 7.2: E: x·(1, 1) − 1 = 0 and g = (1, 2) + s (1, 0).
        "7.2" => {
            let e = Plane::new(DVec2::new(1.0, 1.0), 1.0)?;
            let g = Line::new(DVec2::new(1.0, 2.0), DVec2::new(1.0, 0.0))?;
            let (s, point) = intersect_line_plane(&g, &e)?;
            json!({ "point": v2(point), "s": s })
        }
        other => {
            return Err(format!("unknown exercise id {other:?}; known: {}", IDS.join(", ")).into());
        }
    };
    let mut obj = serde_json::Map::new();
    obj.insert("exercise".into(), json!(id));
    if let Value::Object(m) = fields {
        obj.extend(m);
    }
    Ok(Value::Object(obj))
}

/// The running example of Skript 3.2: p = (−1, 1, 0) under M = T(5, 3, 0) · R_z(−45°), the
/// camera eye = (2, −3, 0), ref = (5, 2, 0), up = (0, 0, 1), z₀ = 1, 1024×768, fovx = 60°.
/// The script writes eye = (2, 3, 0); every stage it prints follows from (2, −3, 0) (decision
/// 11 of `cgar_math::lecture_notes`), so that eye is the example's, and the literal one is
/// traced too (`as_printed`).
fn running_camera_example() -> Res {
    // The model matrix from a scene-graph path, as the lecture's traversal builds it.
    let mut graph = SceneGraph::<DMat4>::new();
    let root = graph.add_root("root", DMat4::IDENTITY);
    let moved = graph.add_child(
        root,
        "translate",
        transform::translation(DVec3::new(5.0, 3.0, 0.0)),
    )?;
    let object = graph.add_child(
        moved,
        "rotate",
        transform::rotation_z((-45f64).to_radians()),
    )?;
    let world_from_object = graph.world_from_node(object)?;

    let intrinsics = Intrinsics::from_fovx(1024, 768, 60f64.to_radians())?;
    let pipeline_at = |eye: DVec3| -> Result<LecturePipeline, Box<dyn std::error::Error>> {
        let camera = LectureCamera::look_at(eye, DVec3::new(5.0, 2.0, 0.0), DVec3::Z)?;
        Ok(LecturePipeline::new(camera, 1.0, intrinsics)?)
    };
    let eye = DVec3::new(2.0, -3.0, 0.0);
    let pipeline = pipeline_at(eye)?;
    let camera = pipeline.camera;
    let p_object = DVec3::new(-1.0, 1.0, 0.0);
    let trace = pipeline.trace(world_from_object, p_object)?;
    let printed_eye = DVec3::new(2.0, 3.0, 0.0);
    let literal = pipeline_at(printed_eye)?;
    let literal_trace = literal.trace(world_from_object, p_object)?;

    // The same pixel through the folded batch matrix: a consistency check of the library.
    let folded = PixelProjection::lecture(&pipeline, world_from_object)
        .project(trace.object.as_vec3())
        .ok_or("folded projection disagrees: point behind the camera")?;
    if (folded.truncate().as_dvec2() - trace.pixel).length() > 1e-2 {
        return Err("folded projection disagrees with the stage-by-stage trace".into());
    }

    let printed_p_cam = DVec3::new(1.242, 0.0, 7.901);
    Ok(json!({
        "eye": v3(eye),
        "p_world": v3(trace.world),
        "z": v3(camera.z),
        "x": v3(camera.x),
        "y": v3(camera.y),
        "view_translation": v3(camera.camera_from_world().w_axis.truncate()),
        "p_cam": v3(trace.camera),
        "distance_to_eye": (trace.world - eye).length(),
        "p_image": v3(trace.image),
        "focal": intrinsics.focal,
        "pixel": v2(trace.pixel),
        "pixel_from_lecture_p_cam": v2(pipeline.pixel_from_camera(printed_p_cam)?),
        "as_printed": {
            "eye": v3(printed_eye),
            "p_cam": v3(literal_trace.camera),
            "pixel": v2(literal_trace.pixel),
        },
    }))
}

#[derive(Debug, clap::Parser)]
#[command(
    name = "lecture",
    version,
    about = "Prints the lecture's exercises, computed, as JSON lines; `check ID ANSWER…` checks \
             an answer.",
    after_help = "check ID ANSWER…: the answer's numbers in the order the task asks (a negative \
                  number is a number, 2/3 a fraction, an angle may end in deg or rad); prints \
                  {\"exercise\": ID, \"correct\": bool, \"wrong\": [the wrong parts]}."
)]
struct Cli {
    /// The exercise to print (Skript numbering; `all` prints every one, one JSON line each),
    /// or `check` to check an answer.
    #[arg(value_name = "ID", default_value = "all", value_parser = clap::builder::PossibleValuesParser::new(["all", "check"].into_iter().chain(IDS.iter().copied())))]
    which: String,
    /// With `check`: the exercise's id, then the answer's numbers.
    #[arg(value_name = "ID ANSWER", num_args = 0.., allow_hyphen_values = true, trailing_var_arg = true)]
    answer: Vec<String>,
}

/// `check ID ANSWER…`: one JSON line with the verdict, or the reason the answer could not be
/// read (exit status 2).
fn check(args: &[String]) -> std::process::ExitCode {
    let Some((id, answer)) = args.split_first() else {
        eprintln!("error: check needs an exercise id and the answer's numbers");
        return std::process::ExitCode::from(2);
    };
    match cgar_math::exercises::check(id, answer) {
        Ok(v) => {
            println!(
                "{}",
                json!({ "exercise": v.exercise, "correct": v.correct, "wrong": v.wrong })
            );
            std::process::ExitCode::SUCCESS
        }
        Err(e) => {
            eprintln!("error: {e}");
            std::process::ExitCode::from(2)
        }
    }
}

fn main() -> std::process::ExitCode {
    let cli = <Cli as clap::Parser>::parse();
    if cli.which == "check" {
        return check(&cli.answer);
    }
    if !cli.answer.is_empty() {
        eprintln!("error: an answer is only read after `check ID`");
        return std::process::ExitCode::from(2);
    }
    let ids: Vec<&str> = match cli.which.as_str() {
        "all" => IDS.to_vec(),
        one => vec![one],
    };
    for id in ids {
        match exercise(id).and_then(|v| Ok(serde_json::to_string(&v)?)) {
            Ok(line) => println!("{line}"),
            Err(e) => {
                eprintln!("error: {id}: {e}");
                return std::process::ExitCode::FAILURE;
            }
        }
    }
    std::process::ExitCode::SUCCESS
}

#[cfg(test)]
mod tests {
    //! Every exercise against a closed form derived by hand from the lecture's inputs
    //! (independent of the library's code paths).
    use super::*;

    fn get(id: &str) -> Value {
        exercise(id).unwrap_or_else(|e| panic!("exercise {id}: {e}"))
    }

    fn num(v: &Value, key: &str) -> f64 {
        v[key]
            .as_f64()
            .unwrap_or_else(|| panic!("{key} missing in {v}"))
    }

    fn vec_of(v: &Value) -> Vec<f64> {
        v.as_array()
            .unwrap_or_else(|| panic!("not an array: {v}"))
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect()
    }

    fn close(got: &Value, want: &[f64]) {
        let g = vec_of(got);
        assert_eq!(g.len(), want.len(), "{got} vs {want:?}");
        for (a, b) in g.iter().zip(want) {
            assert!(
                (a - b).abs() <= 1e-9 * b.abs().max(1.0),
                "{got} vs {want:?}"
            );
        }
    }

    fn close_rows(got: &Value, want: &[&[f64]]) {
        let rows = got.as_array().unwrap();
        assert_eq!(rows.len(), want.len());
        for (r, w) in rows.iter().zip(want) {
            close(r, w);
        }
    }

    #[test]
    fn every_id_prints_its_id() {
        for id in IDS {
            assert_eq!(get(id)["exercise"], json!(id));
        }
        assert!(exercise("9.9").is_err());
    }

    #[test]
    fn chapter_1() {
        let h = 0.5f64.sqrt();
        close(&get("1.1")["v"], &[h, h]);
        close(&get("1.3")["v"], &[-1.5, 3.0]);
        assert_eq!(num(&get("1.4"), "dot"), 0.0);
        assert!((num(&get("1.5"), "angle_deg") - 90.0).abs() < 1e-12);
        let e = get("1.6");
        let r17 = 17f64.sqrt();
        assert!((num(&e, "s") - 7.0 / r17).abs() < 1e-12);
        close(&e["foot"], &[45.0 / 17.0, 24.0 / 17.0]);
        assert!((num(&e, "distance") - 11.0 / r17).abs() < 1e-12);
        assert_eq!(num(&get("1.8"), "cross_norm"), 0.0);
        // 1.2: (1, 2, 1) − (3, 1, 1) = (−2, 1, 0), a direction
        let e = get("1.2");
        close(&e["check"]["q_minus_p"], &[-2.0, 1.0, 0.0]);
        assert!(e["answer"].as_str().unwrap().contains("direction"));
        // 1.7: (−1, 2) turned by 90° is (−2, −1): dot 0, length √5
        let e = get("1.7");
        close(&e["vector"], &[-2.0, -1.0]);
        assert_eq!(num(&e, "dot"), 0.0);
        // 1.9: v = (3, 0, 0), w = (1, 2, 0): |v × w| = 6, the triangle 3
        let e = get("1.9");
        assert_eq!(
            (
                num(&e["check"], "parallelogram"),
                num(&e["check"], "triangle")
            ),
            (6.0, 3.0)
        );
        // 3.2: (1, 1) and (−1, 1), both √2 long, perpendicular
        let e = get("3.2");
        let b = e["basis"].as_array().unwrap();
        close(&b[0], &[1.0, 1.0]);
        close(&b[1], &[-1.0, 1.0]);
        assert!(num(&e, "dot").abs() < 1e-12);
    }

    #[test]
    fn chapter_2() {
        let e = get("2.0");
        close_rows(
            &e["inverse"],
            &[&[2.0 / 3.0, 1.0 / 3.0], &[1.0 / 3.0, -1.0 / 3.0]],
        );
        close(&e["x"], &[12.0, 6.0]);
        let e = get("2.1");
        close_rows(&e["ab"], &[&[-4.0, 4.0], &[-11.0, 11.0]]);
        close(&e["av"], &[7.0, 19.0]);
        close_rows(&get("2.2")["inverse"], &[&[3.0, -1.0], &[-5.0, 2.0]]);
        close(&get("2.3")["v"], &[1.0, 6.0]);
        let h = 0.5f64.sqrt();
        let e = get("2.4");
        close(&e["e0"], &[h, h]);
        close(&e["e1"], &[-h, h]);
    }

    #[test]
    fn chapter_3_coordinates() {
        let h = 0.5f64.sqrt();
        close_rows(
            &get("3.1")["m"],
            &[&[h, -h, 1.0], &[h, h, 2.0], &[0.0, 0.0, 1.0]],
        );
        let e = get("B3.1");
        close(&e["v_cartesian"], &[0.0, 2.0]);
        close(&e["v_in_t2"], &[-1.0, 1.0]);
        let e = get("3.3");
        close(&e["x1"], &[4.0, -1.0]);
        close(&e["y1"], &[2.0, 3.0]);
        // T2⁻¹ = 1/0.75 ((1, −0.5), (−0.5, 1)), times T1 = ((1, 2), (1, 3))
        close_rows(
            &get("3.4")["m"],
            &[&[2.0 / 3.0, 2.0 / 3.0], &[2.0 / 3.0, 8.0 / 3.0]],
        );
        close(&get("3.5")["p"], &[3.0 + 1.25 * h, 3.0 + 0.75 * h]);
    }

    /// `check ID ANSWER…` reads negative numbers as answers, not as flags.
    #[test]
    fn check_takes_negative_numbers_as_answers() {
        let cli = <Cli as clap::Parser>::try_parse_from(["lecture", "check", "1.3", "-1.5", "3"])
            .unwrap();
        assert_eq!(
            (cli.which.as_str(), cli.answer.as_slice()),
            ("check", &["1.3".to_string(), "-1.5".into(), "3".into()][..])
        );
        assert!(<Cli as clap::Parser>::try_parse_from(["lecture", "no-such"]).is_err());
    }

    #[test]
    fn running_camera_example_b3_2() {
        let e = get("B3.2");
        let (r2, r34, r10) = (2f64.sqrt(), 34f64.sqrt(), 10f64.sqrt());
        // eye (2, −3, 0): ref − eye = (3, 5, 0), x = up × z, y = z × x
        close(&e["eye"], &[2.0, -3.0, 0.0]);
        close(&e["p_world"], &[5.0, 3.0 + r2, 0.0]);
        close(&e["z"], &[3.0 / r34, 5.0 / r34, 0.0]);
        close(&e["x"], &[-5.0 / r34, 3.0 / r34, 0.0]);
        close(&e["y"], &[0.0, 0.0, 1.0]);
        // −Rᵀ·eye = −(x·eye, y·eye, z·eye) = −(−19, 0, −9)/√34
        close(&e["view_translation"], &[19.0 / r34, 0.0, 9.0 / r34]);
        // p − eye = (3, 6 + √2, 0)
        let (xc, zc) = ((3.0 + 3.0 * r2) / r34, (39.0 + 5.0 * r2) / r34);
        close(&e["p_cam"], &[xc, 0.0, zc]);
        close(&e["p_image"], &[xc / zc, 0.0, 1.0]);
        let f = 512.0 * 3f64.sqrt(); // 512 / tan 30°
        assert!((num(&e, "focal") - f).abs() < 1e-9);
        close(&e["pixel"], &[f * xc / zc + 512.0, 384.0]);
        // a rigid view keeps the distance to the eye: |(3, 6 + √2)|
        assert!((num(&e, "distance_to_eye") - (47.0 + 12.0 * r2).sqrt()).abs() < 1e-12);
        let p = vec_of(&e["p_cam"]);
        assert!(
            (p.iter().map(|v| v * v).sum::<f64>().sqrt() - (47.0 + 12.0 * r2).sqrt()).abs() < 1e-12
        );
        // every value the script prints, to its digits: V's translation (3.258, 0, 1.543),
        // p_cam (1.242, 0, 7.901), |p_cam| 8.0, p_bild (0.157, 0, 1), pixel 651.41
        let near = |got: &[f64], printed: &[f64], half_unit: f64| {
            got.iter()
                .zip(printed)
                .all(|(a, b)| (a - b).abs() <= half_unit)
        };
        assert!(near(
            &vec_of(&e["view_translation"]),
            &[3.258, 0.0, 1.543],
            5e-4
        ));
        assert!(near(&p, &[1.242, 0.0, 7.901], 5e-4));
        assert!((num(&e, "distance_to_eye") - 8.0).abs() <= 0.05);
        assert!(near(&vec_of(&e["p_image"]), &[0.157, 0.0, 1.0], 5e-4));
        assert!(near(&vec_of(&e["pixel"])[..1], &[651.41], 5e-3));
        // the printed camera point's pixel is then the example's own pixel
        close(
            &e["pixel_from_lecture_p_cam"],
            &[f * 1.242 / 7.901 + 512.0, 384.0],
        );
        // as printed, eye (2, 3, 0): p − eye = (3, √2, 0), z = (3, −1, 0)/√10, x = (1, 3, 0)/√10
        let lit = &e["as_printed"];
        close(&lit["eye"], &[2.0, 3.0, 0.0]);
        let (lx, lz) = ((3.0 + 3.0 * r2) / r10, (9.0 - r2) / r10);
        close(&lit["p_cam"], &[lx, 0.0, lz]);
        close(&lit["pixel"], &[f * lx / lz + 512.0, 384.0]);
    }

    #[test]
    fn projection_tracking_curves_geometry() {
        let e = get("3.6");
        assert_eq!((num(&e, "y_projected"), num(&e, "z_unit_cube")), (1.0, 0.0));
        // y′ = 3·1/3 = 1 on the frustum's top plane: y″ = 2(1 − (−1))/(1 − (−1)) − 1 = 1
        assert_eq!(num(&e, "y_unit_cube"), 1.0);
        // ±5 on the image plane: y″ = 1/5; the printed box reading of y = 3: 2·8/10 − 1
        assert!((num(&e, "y_unit_cube_image_plane") - 0.2).abs() < 1e-12);
        assert!((num(&e, "y_unit_cube_printed") - 0.6).abs() < 1e-12);
        let e = get("T3.3");
        // eye (1, 4), y_c = (1, −1)/√2: depths 5/√2, sideways ±1/√2 → u = 128 ± 128/5
        close(&e["eye_1_4"]["pixels"], &[153.6, 102.4]);
        assert!(
            (e["eye_1_4"]["error"].as_f64().unwrap() - (3.6f64 * 3.6 + 2.4 * 2.4)).abs() < 1e-9
        );
        assert_eq!(e["eye_4_1_behind_camera"], json!(true));
        close(&get("4.1")["weights"], &[0.75, 0.25]);
        let e = get("7.1");
        close(&e["point"], &[2.0, 2.0]);
        assert_eq!((num(&e, "s"), num(&e, "t")), (1.0, 3.0));
        let e = get("7.2");
        close(&e["point"], &[-1.0, 2.0]);
        assert!((num(&e, "s") + 2.0).abs() < 1e-12);
    }
}
