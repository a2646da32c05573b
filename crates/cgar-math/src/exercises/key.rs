//! The answer keys: each exercise's task, parts and worked solution, computed through the
//! crate's own functions from the task's inputs.

use glam::{DMat2, DMat4, DVec2, DVec3, DVec4};

use super::{Accepts, Exercise, ExerciseError, Part, Stage};
use crate::MathError;
use crate::camera::Intrinsics;
use crate::camera::lecture::{
    LectureCamera, LecturePipeline, central_projection, perspective_divide, unit_cube_coordinate,
};
use crate::coords::{Basis2, Camera2d, change_of_basis_2d};
use crate::curves::{FnBasis, weights};
use crate::geometry::{Line, Plane, intersect_line_plane, intersect_lines_2d};
use crate::matrix::f64::{mat2_from_rows, mat2_rotation, mat2_scaling, rows_2, rows_3};
use crate::matrix::inverse_2x2;
use crate::tracking::{Intrinsics1d, MarkerCamera2d};
use crate::transform::f64 as transform;
use crate::vector::{angle, cross_f64, dot, length, normalize, orthogonal_2d_f64, project};

/// Every exercise id, in the script's order (the `lecture` example's ids).
pub const IDS: &[&str] = &[
    "1.1", "1.2", "1.3", "1.4", "1.5", "1.6", "1.7", "1.8", "1.9", "2.0", "2.1", "2.2", "2.3",
    "2.4", "3.1", "3.2", "B3.1", "3.3", "3.4", "3.5", "B3.2", "3.6", "T3.3", "4.1", "7.1", "7.2",
];

type Key = Result<Exercise, MathError>;

/// The exercise `id` (one of [`IDS`]) with its answer key.
pub fn exercise(id: &str) -> Result<Exercise, ExerciseError> {
    let make: fn() -> Key = match id {
        "1.1" => e1_1,
        "1.2" => e1_2,
        "1.3" => e1_3,
        "1.4" => e1_4,
        "1.5" => e1_5,
        "1.6" => e1_6,
        "1.7" => e1_7,
        "1.8" => e1_8,
        "1.9" => e1_9,
        "2.0" => lotta,
        "2.1" => e2_1,
        "2.2" => e2_2,
        "2.3" => e2_3,
        "2.4" => e2_4,
        "3.1" => e3_1,
        "3.2" => e3_2,
        "B3.1" => beispiel_1,
        "3.3" => e3_3,
        "3.4" => e3_4,
        "3.5" => e3_5,
        "B3.2" => camera_example,
        "3.6" => e3_6,
        "T3.3" => tracking,
        "4.1" => e4_1,
        "7.1" => e7_1,
        "7.2" => e7_2,
        _ => return Err(ExerciseError::UnknownExercise { id: id.to_string() }),
    };
    Ok(make()?)
}

fn f(x: f64) -> String {
    let x = if x.abs() < 5e-4 { 0.0 } else { x };
    format!("{x:.3}")
}

fn f2(v: DVec2) -> String {
    format!("({}, {})", f(v.x), f(v.y))
}

fn f3(v: DVec3) -> String {
    format!("({}, {}, {})", f(v.x), f(v.y), f(v.z))
}

fn rows<const N: usize>(m: [[f64; N]; N]) -> String {
    let r: Vec<String> = m
        .iter()
        .map(|r| {
            format!(
                "({})",
                r.iter().map(|x| f(*x)).collect::<Vec<_>>().join(" ")
            )
        })
        .collect();
    r.join(" ")
}

fn flat<const N: usize>(m: [[f64; N]; N]) -> Vec<f64> {
    m.iter().flatten().copied().collect()
}

fn e1_1() -> Key {
    let v = DVec2::new(1.0, 1.0);
    let u = normalize(v)?;
    Ok(Exercise {
        id: "1.1",
        title: "Übung 1.1",
        task: "Scale v = (1, 1) to length 1: give the unit vector in its direction.",
        hint: "Divide each component by the length |v| = √(x² + y²).",
        parts: vec![Part::value("unit vector", u.to_array())],
        stages: vec![
            Stage::new("|v|", f(length(v))),
            Stage::new("v / |v|", f2(u)),
        ],
    })
}

fn e1_2() -> Key {
    let (p, q) = (DVec3::new(3.0, 1.0, 1.0), DVec3::new(1.0, 2.0, 1.0));
    let d = q - p;
    Ok(Exercise {
        id: "1.2",
        title: "Übung 1.2",
        task: "Subtract two position vectors, e.g. q = (1, 2) and p = (3, 1). What kind of vector \
               is the difference? Answer with its homogeneous coordinate w (1: a point, 0: a \
               direction).",
        hint: "Write both as homogeneous points (x, y, 1) and subtract all three components.",
        parts: vec![Part::value("w of q − p", [d.z])],
        stages: vec![
            Stage::new("p, q with w = 1", format!("{}, {}", f3(p), f3(q))),
            Stage::new("q − p", f3(d)),
            Stage::new("w = 1 − 1 = 0", "a direction vector"),
        ],
    })
}

fn e1_3() -> Key {
    let v = crate::vector::scale(DVec2::new(-1.0, 2.0), 1.5);
    Ok(Exercise {
        id: "1.3",
        title: "Übung 1.3",
        task: "Multiply the vector (−1, 2) by the factor 1.5.",
        hint: "A scalar multiplies every component.",
        parts: vec![Part::value("1.5 · v", v.to_array())],
        stages: vec![Stage::new("1.5 · (−1, 2)", f2(v))],
    })
}

fn e1_4() -> Key {
    let d = dot(DVec2::new(-1.0, 2.0), DVec2::new(2.0, 1.0));
    Ok(Exercise {
        id: "1.4",
        title: "Übung 1.4",
        task: "Compute the dot product of (−1, 2) and (2, 1).",
        hint: "Multiply component by component and add the products.",
        parts: vec![Part::value("v · w", [d])],
        stages: vec![
            Stage::new("−1·2 + 2·1", f(d)),
            Stage::new("zero", "the vectors are perpendicular"),
        ],
    })
}

fn e1_5() -> Key {
    let phi = angle(DVec2::new(2.0, 0.0), DVec2::new(0.0, 1.0))?;
    Ok(Exercise {
        id: "1.5",
        title: "Übung 1.5",
        task: "How large is the angle between (2, 0) and (0, 1), in degrees?",
        hint: "cos φ = v·w / (|v| |w|).",
        parts: vec![Part::accepting("angle", [phi.to_degrees()], Accepts::Angle)],
        stages: vec![
            Stage::new("v·w", "0"),
            Stage::new("|v| |w|", "2 · 1 = 2"),
            Stage::new(
                "φ = acos(0)",
                format!("{}° = {} rad", f(phi.to_degrees()), f(phi)),
            ),
        ],
    })
}

fn e1_6() -> Key {
    let (p, q, v) = (
        DVec2::new(1.0, 1.0),
        DVec2::new(2.0, 4.0),
        DVec2::new(4.0, 1.0),
    );
    let proj = project(q - p, v)?;
    let foot = p + proj.vector;
    let distance = length(q - foot);
    Ok(Exercise {
        id: "1.6",
        title: "Übung 1.6",
        task: "A line g passes through P = (1, 1) in the direction v = (4, 1). How far is the \
               point Q = (2, 4) from g?",
        hint: "Project Q − P onto v: the projection's end is the foot of the perpendicular; the \
               distance is what is left.",
        parts: vec![Part::value("distance", [distance])],
        stages: vec![
            Stage::new("normalise v", f2(normalize(v)?)),
            Stage::new("project Q − P onto v (signed length s)", f(proj.length)),
            Stage::new("foot of the perpendicular P + s·v/|v|", f2(foot)),
            Stage::new("distance |Q − foot|", f(distance)),
        ],
    })
}

fn e1_7() -> Key {
    let v = DVec2::new(-1.0, 2.0);
    let w = orthogonal_2d_f64(v);
    Ok(Exercise {
        id: "1.7",
        title: "Übung 1.7",
        task: "Give a vector perpendicular to (−1, 2) that is not the zero vector.",
        hint: "Swap the two components and change one sign; any non-zero multiple works too.",
        parts: vec![Part::accepting(
            "perpendicular vector",
            w.to_array(),
            Accepts::NonZeroMultiple,
        )],
        stages: vec![
            Stage::new("(x, y) turned by 90°: (−y, x)", f2(w)),
            Stage::new("check: dot product", f(dot(v, w))),
        ],
    })
}

fn e1_8() -> Key {
    let c = cross_f64(DVec3::new(1.0, 2.0, 3.0), DVec3::new(2.0, 4.0, 6.0));
    Ok(Exercise {
        id: "1.8",
        title: "Übung 1.8",
        task: "Two vectors are parallel. How large is the length of their cross product?",
        hint: "|v × w| = |v| |w| sin φ: what is φ for parallel vectors?",
        parts: vec![Part::value("|v × w|", [length(c)])],
        stages: vec![
            Stage::new("(1, 2, 3) × (2, 4, 6), for example", f3(c)),
            Stage::new("sin 0° = 0", f(length(c))),
        ],
    })
}

fn e1_9() -> Key {
    let (v, w) = (DVec3::new(3.0, 0.0, 0.0), DVec3::new(1.0, 2.0, 0.0));
    let parallelogram = length(cross_f64(v, w));
    // the triangle's own area from its corners 0, v, w, by Heron's formula: an independent path
    let (a, b, c) = (length(v), length(w), length(w - v));
    let s = 0.5 * (a + b + c);
    let triangle = (s * (s - a) * (s - b) * (s - c)).sqrt();
    Ok(Exercise {
        id: "1.9",
        title: "Übung 1.9",
        task: "Two vectors span a parallelogram of area |v × w|. The triangle between them is \
               which fraction of it? Answer with the factor.",
        hint: "The diagonal cuts the parallelogram into two equal triangles.",
        parts: vec![Part::value("factor", [triangle / parallelogram])],
        stages: vec![
            Stage::new("v = (3, 0, 0), w = (1, 2, 0): |v × w|", f(parallelogram)),
            Stage::new("the triangle by Heron's formula", f(triangle)),
            Stage::new("triangle / parallelogram", f(triangle / parallelogram)),
        ],
    })
}

fn lotta() -> Key {
    let a = DMat2::from_cols(DVec2::new(1.0, 1.0), DVec2::new(1.0, -2.0)); // rows (1 1; 1 −2)
    let inv = inverse_2x2(a)?;
    let x = inv * DVec2::new(18.0, 0.0);
    let story = inverse_2x2(DMat2::from_cols(
        DVec2::new(1.0, 2.0),
        DVec2::new(1.0, -1.0),
    ))? * DVec2::new(18.0, 0.0);
    Ok(Exercise {
        id: "2.0",
        title: "Lotta (2.1.3)",
        task: "Lotta eats 18 things, fish and apples, as the system fish + apple = 18, \
               fish − 2·apple = 0 says. Solve it: give (fish, apple).",
        hint: "Write the system as A·x = b and multiply b by A⁻¹ = (1/det A)·(d −b; −c a).",
        parts: vec![Part::accepting(
            "(fish, apple)",
            x.to_array(),
            // the key solves the printed system; the story (two apples per fish) reads it as
            // 2·fish − apple = 0
            Accepts::OrReadings(vec![story.to_array().to_vec()]),
        )],
        stages: vec![
            Stage::new("det A", f(a.determinant())),
            Stage::new("A⁻¹", rows(rows_2(inv))),
            Stage::new("x = A⁻¹·(18, 0)", f2(x)),
            Stage::new("the story's reading, 2·fish − apple = 0", f2(story)).noting(
                "decision 14: the printed system says two fish per apple, the story two \
                 apples per fish",
            ),
        ],
    })
}

fn e2_1() -> Key {
    let a = mat2_from_rows([[2.0, 1.0], [5.0, 3.0]]);
    let b = mat2_from_rows([[-1.0, 1.0], [-2.0, 2.0]]);
    let ab = rows_2(a * b);
    let av = a * DVec2::new(2.0, 3.0);
    Ok(Exercise {
        id: "2.1",
        title: "Übung 2.1",
        task: "A = (2 1; 5 3), B = (−1 1; −2 2), v = (2, 3). Compute A·B (row by row) and A·v.",
        hint: "Entry (i, j) of A·B is row i of A times column j of B — not entry times entry.",
        parts: vec![
            Part::value("A·B", flat(ab)),
            Part::value("A·v", av.to_array()),
        ],
        stages: vec![
            Stage::new("A·B", rows(ab)).noting(
                "decision 15: 2.1.2 calls the product componentwise; it is row times column",
            ),
            Stage::new("A·v", f2(av)),
        ],
    })
}

fn e2_2() -> Key {
    let m = mat2_from_rows([[2.0, 1.0], [5.0, 3.0]]);
    let inv = rows_2(inverse_2x2(m)?);
    Ok(Exercise {
        id: "2.2",
        title: "Übung 2.2",
        task: "Invert M = (2 1; 5 3); give M⁻¹ row by row.",
        hint: "For (a b; c d): M⁻¹ = (1/(ad − bc))·(d −b; −c a).",
        parts: vec![Part::value("M⁻¹", flat(inv))],
        stages: vec![
            Stage::new("det M = 2·3 − 1·5", f(m.determinant())),
            Stage::new("M⁻¹", rows(inv)),
        ],
    })
}

fn e2_3() -> Key {
    let s = mat2_scaling(0.5, 3.0);
    let v = s * DVec2::new(2.0, 2.0);
    Ok(Exercise {
        id: "2.3",
        title: "Übung 2.3",
        task: "Give the 2D scaling matrix that halves x and triples y (row by row), and apply it \
               to (2, 2).",
        hint: "A scaling matrix has the factors on its diagonal.",
        parts: vec![
            Part::value("S", flat(rows_2(s))),
            Part::value("S·(2, 2)", v.to_array()),
        ],
        stages: vec![
            Stage::new("S", rows(rows_2(s))),
            Stage::new("S·(2, 2)", f2(v)),
        ],
    })
}

fn e2_4() -> Key {
    let r = mat2_rotation(45f64.to_radians());
    let (ex, ey) = (r * DVec2::X, r * DVec2::Y);
    Ok(Exercise {
        id: "2.4",
        title: "Übung 2.4",
        task: "Give the 2D matrix that turns by 45° counter-clockwise (row by row), and turn the \
               unit vectors e_x and e_y with it.",
        hint: "R(φ) = (cos φ −sin φ; sin φ cos φ); its columns are the turned unit vectors.",
        parts: vec![
            Part::value("R", flat(rows_2(r))),
            Part::value("R·e_x", ex.to_array()),
            Part::value("R·e_y", ey.to_array()),
        ],
        stages: vec![
            Stage::new("cos 45° = sin 45°", f(45f64.to_radians().cos())),
            Stage::new("R", rows(rows_2(r))),
            Stage::new("R·e_x, R·e_y", format!("{}, {}", f2(ex), f2(ey))),
        ],
    })
}

fn e3_1() -> Key {
    let rotate = transform::rotation_2d(45f64.to_radians());
    let shift = transform::translation_2d(DVec2::new(1.0, 2.0));
    let m = rows_3(transform::compose_2d(&[shift, rotate]));
    Ok(Exercise {
        id: "3.1",
        title: "Übung 3.1",
        task: "Give the homogeneous 2D matrix (3×3, row by row) that first turns by 45° \
               counter-clockwise and then moves by (1, 2).",
        hint: "Applied right to left: M = T(1, 2) · R(45°).",
        parts: vec![Part::value("M", flat(m))],
        stages: vec![
            Stage::new("R(45°)", rows(rows_3(rotate))),
            Stage::new("T(1, 2)", rows(rows_3(shift))),
            Stage::new("M = T · R", rows(m)),
        ],
    })
}

/// Übung 3.2's rule: two perpendicular vectors of length √2, one of them (1, 1).
fn north_east_basis(v: &[f64]) -> bool {
    let tol = super::TOLERANCE;
    let (a, b) = (DVec2::new(v[0], v[1]), DVec2::new(v[2], v[3]));
    let ne = DVec2::new(1.0, 1.0);
    let len_ok = |u: DVec2| (u.length() - 2f64.sqrt()).abs() <= 2.0 * tol;
    len_ok(a)
        && len_ok(b)
        && a.dot(b).abs() <= 4.0 * tol
        && ((a - ne).abs().max_element() <= tol || (b - ne).abs().max_element() <= tol)
}

fn e3_2() -> Key {
    let b0 = crate::vector::scale(normalize(DVec2::new(1.0, 1.0))?, 2f64.sqrt());
    let b1 = orthogonal_2d_f64(b0);
    Ok(Exercise {
        id: "3.2",
        title: "Übung 3.2",
        task: "Give a 2D basis b₀, b₁ of two perpendicular vectors, each of length √2, one of \
               them pointing north-east.",
        hint: "North-east is the direction (1, 1); what is its length? Then turn it by 90°.",
        parts: vec![Part::accepting(
            "basis",
            [b0.x, b0.y, b1.x, b1.y],
            Accepts::Rule(north_east_basis),
        )],
        stages: vec![
            Stage::new("b₀ = √2 · (1, 1)/|(1, 1)|", f2(b0)),
            Stage::new("b₁ = b₀ turned by 90° (or by −90°)", f2(b1)),
            Stage::new("check: b₀·b₁", f(dot(b0, b1))),
        ],
    })
}

fn beispiel_1() -> Key {
    let t1 = Basis2::new(DVec2::new(1.0, 1.0), DVec2::new(-1.0, 1.0))?;
    let t2 = Basis2::new(DVec2::new(1.0, -1.0), DVec2::new(1.0, 1.0))?;
    let v1 = DVec2::new(1.0, 1.0);
    let cartesian = t1.to_cartesian(v1);
    let m = change_of_basis_2d(&t1, &t2);
    let v2 = m * v1;
    Ok(Exercise {
        id: "B3.1",
        title: "Beispiel 1 (3.1.5)",
        task: "T₁ has the basis (1, 1), (−1, 1); T₂ has (1, −1), (1, 1). The vector v has the \
               coordinates (1, 1) in T₁. Give v in Cartesian coordinates, then in T₂.",
        hint: "Cartesian = T₁·v (the basis vectors as columns); into T₂ with T₂⁻¹.",
        parts: vec![
            Part::value("v Cartesian", cartesian.to_array()),
            Part::value("v in T₂", v2.to_array()),
        ],
        stages: vec![
            Stage::new("T₁·(1, 1)", f2(cartesian)),
            Stage::new("T₂⁻¹·T₁", rows(rows_2(m))),
            Stage::new("v in T₂", f2(v2)),
        ],
    })
}

fn e3_3() -> Key {
    let a = mat2_from_rows([[3.0 / 14.0, -2.0 / 14.0], [1.0 / 14.0, 4.0 / 14.0]]);
    let [x1, y1] = Basis2::from_inverse_matrix(a)?.vectors();
    Ok(Exercise {
        id: "3.3",
        title: "Übung 3.3",
        task: "A = (1/14)·(3 −2; 1 4) takes Cartesian coordinates into T₁. Give T₁'s basis \
               vectors x₁ and y₁.",
        hint: "A is the inverse of the matrix whose columns are the basis vectors.",
        parts: vec![
            Part::value("x₁", x1.to_array()),
            Part::value("y₁", y1.to_array()),
        ],
        stages: vec![
            Stage::new("det A", f(a.determinant())),
            Stage::new("A⁻¹", rows(rows_2(inverse_2x2(a)?))).noting(
                "decision 13: the printed inverse (1/14)·(4 2; 1 3) is wrong; A⁻¹ = (4 2; −1 3)",
            ),
            Stage::new(
                "x₁, y₁ = the columns of A⁻¹",
                format!("{}, {}", f2(x1), f2(y1)),
            ),
        ],
    })
}

fn e3_4() -> Key {
    let k1 = Basis2::new(DVec2::new(1.0, 1.0), DVec2::new(2.0, 3.0))?;
    let k2 = Basis2::new(DVec2::new(1.0, 0.5), DVec2::new(0.5, 1.0))?;
    let m = rows_2(change_of_basis_2d(&k1, &k2));
    Ok(Exercise {
        id: "3.4",
        title: "Übung 3.4",
        task: "K₁ has the basis (1, 1), (2, 3); K₂ has (1, 0.5), (0.5, 1). Give the matrix M \
               (row by row) that takes a vector's K₁ coordinates to its K₂ coordinates.",
        hint: "From K₁ to Cartesian, then from Cartesian to K₂: M = K₂⁻¹·K₁.",
        parts: vec![Part::value("M", flat(m))],
        stages: vec![Stage::new("M = K₂⁻¹·K₁", rows(m))],
    })
}

fn e3_5() -> Key {
    let cam = Camera2d::look_at(DVec2::new(3.0, 3.0), DVec2::new(4.0, 4.0))?;
    let p = cam.to_world(DVec2::new(0.25, 1.0));
    Ok(Exercise {
        id: "3.5",
        title: "Übung 3.5",
        task: "A 2D camera at (3, 3) looks at (4, 4). In its normalised frame it sees a point at \
               (0.25, 1). Where is the point in the world?",
        hint: "The camera's y axis points at the reference point; its x axis is y turned by −90°.",
        parts: vec![Part::value("p in the world", p.to_array())],
        stages: vec![Stage::new("eye + 0.25·x_c + 1·y_c", f2(p))],
    })
}

fn camera_example() -> Key {
    let m = transform::translation(DVec3::new(5.0, 3.0, 0.0))
        * transform::rotation_z((-45f64).to_radians());
    let eye = DVec3::new(2.0, -3.0, 0.0);
    let camera = LectureCamera::look_at(eye, DVec3::new(5.0, 2.0, 0.0), DVec3::Z)?;
    let k = Intrinsics::from_fovx(1024, 768, 60f64.to_radians())?;
    let pipe = LecturePipeline::new(camera, 1.0, k)?;
    let t = pipe.trace(m, DVec3::new(-1.0, 1.0, 0.0))?;
    let v: DMat4 = camera.camera_from_world();
    Ok(Exercise {
        id: "B3.2",
        title: "The running camera example (3.2)",
        task: "The point (−1, 1, 0) of an object placed by M = T(5, 3, 0)·R_z(−45°) is seen by a \
               camera at eye = (2, −3, 0) looking at (5, 2, 0) with up = (0, 0, 1), image plane \
               z₀ = 1, 1024×768 pixels, 60° horizontal field of view. Give the point in world \
               coordinates, in camera coordinates, and its pixel (origin lower left).",
        hint: "z points from the eye to the reference, x = up × z, y = z × x; V = (R, −R·eye) \
               with the axes as R's rows; then divide by z and apply K with f = (w/2)/tan 30°.",
        parts: vec![
            Part::value("p world", t.world.to_array()),
            Part::value("p camera", t.camera.to_array()),
            Part::value("pixel", t.pixel.to_array()),
        ],
        stages: vec![
            Stage::new("M", rows(crate::matrix::f64::rows_4(m))),
            Stage::new("p world = M·p", f3(t.world)),
            Stage::new("eye", f3(eye)).noting(
                "decision 11: the script writes eye = (2, 3, 0); every stage it prints follows \
                 from (2, −3, 0)",
            ),
            Stage::new(
                "z, x, y",
                format!("{}, {}, {}", f3(camera.z), f3(camera.x), f3(camera.y)),
            ),
            Stage::new("V's translation −R·eye", f3(v.w_axis.truncate())),
            Stage::new("p camera = V·p world", f3(t.camera)),
            Stage::new("P(z₀)·p camera", {
                let h: DVec4 = t.image_homogeneous;
                format!("({}, {}, {}, {})", f(h.x), f(h.y), f(h.z), f(h.w))
            }),
            Stage::new("divide by w", f3(t.image)),
            Stage::new("f = 512 / tan 30°", f(k.focal)),
            Stage::new("pixel = K·p image", f2(t.pixel)),
        ],
    })
}

fn e3_6() -> Key {
    let camera = LectureCamera::look_at(DVec3::ZERO, DVec3::Z, DVec3::Y)?;
    let p = crate::transform::f64::transform_point(
        camera.camera_from_world(),
        DVec3::new(0.0, 3.0, 3.0),
    )?;
    let (near, far, bound) = (1.0, 5.0, 5.0);
    let image = perspective_divide(central_projection(near)? * p.extend(1.0))?;
    let far_plane = unit_cube_coordinate(image.y, bound * near / far)?;
    let image_plane = unit_cube_coordinate(image.y, bound)?;
    let printed = unit_cube_coordinate(p.y, bound)?;
    Ok(Exercise {
        id: "3.6",
        title: "Übung 3.6",
        task: "A camera at the origin looks along +z; near plane z = 1, far plane z = 5, the view \
               volume bounded at y = ±5. Project the point (y, z) = (3, 3) onto the near plane, \
               then map its y into the unit cube: give y′ and y″.",
        hint: "y′ = y·z_near/z. For y″ decide where ±5 bounds the volume: at the far plane it \
               is ±5·z_near/z_far on the near plane.",
        parts: vec![
            Part::value("y′", [image.y]),
            Part::accepting(
                "y″",
                [far_plane],
                // the key bounds the far plane at ±5; the other reading bounds the image plane
                Accepts::OrReadings(vec![vec![image_plane]]),
            ),
        ],
        stages: vec![
            Stage::new("y′ = 3·1/3", f(image.y)),
            Stage::new(
                "y″ with ±5 at the far plane (±1 on the near plane)",
                f(far_plane),
            ),
            Stage::new("y″ with ±5 on the image plane", f(image_plane)),
            Stage::new("the printed solution's y″", f(printed)).noting(
                "decision 12: the printed 0.6 puts the unprojected y = 3 into the box formula",
            ),
        ],
    })
}

fn tracking() -> Key {
    let k = Intrinsics1d::from_rows([[128.0, 128.0], [0.0, 1.0]])?;
    let corners = [DVec2::new(3.0, 1.0), DVec2::new(4.0, 2.0)];
    let observed = [150.0, 100.0];
    let cam = MarkerCamera2d::new(DVec2::new(1.0, 4.0), DVec2::new(1.0, -1.0))?;
    let pixels = cam.project(&k, &corners)?;
    let error = cam.reprojection_error(&k, &corners, &observed)?;
    Ok(Exercise {
        id: "T3.3",
        title: "The tracking exercise (3.3)",
        task: "A 2D marker has its corners at (3, 1) and (4, 2); the camera's K = (128 128; 0 1) \
               sees them at the pixels 150 and 100. For the guess eye = (1, 4), y_c = (1, −1), \
               what is the squared reprojection error ε?",
        hint: "Take the corners into the camera's frame, divide by depth, apply K, and add the \
               squared differences to the observed pixels.",
        parts: vec![Part::value("ε", [error])],
        stages: vec![
            Stage::new("the guess eye = (1, 4)", "(1, 4)")
                .noting("decision 5: the printed guess (4, 1) has the marker behind the camera"),
            Stage::new(
                "projected pixels",
                format!("({}, {})", f(pixels[0]), f(pixels[1])),
            ),
            Stage::new("ε = Σ (u − x)²", f(error)),
        ],
    })
}

fn e4_1() -> Key {
    let basis = FnBasis::<f64>::new(vec![Box::new(|l| 1.0 - l * l), Box::new(|l| l * l)]);
    let w = weights(&basis, 0.5)?;
    Ok(Exercise {
        id: "4.1",
        title: "Übung 4.1",
        task: "Interpolate between v₀ and v₁ with b₀(λ) = 1 − λ² and b₁(λ) = λ² at λ = 0.5: give \
               the weights of v₀ and v₁.",
        hint: "f(λ) = v₀·b₀(λ) + v₁·b₁(λ).",
        parts: vec![Part::value("(b₀, b₁) at 0.5", w.clone())],
        stages: vec![
            Stage::new("b₀(0.5), b₁(0.5)", format!("{}, {}", f(w[0]), f(w[1]))),
            Stage::new("f(0.5)", format!("{}·v₀ + {}·v₁", f(w[0]), f(w[1]))),
        ],
    })
}

fn e7_1() -> Key {
    let g1 = Line::new(DVec2::new(1.0, 2.0), DVec2::new(1.0, 0.0))?;
    let g2 = Line::new(DVec2::new(-1.0, -1.0), DVec2::new(1.0, 1.0))?;
    let i = intersect_lines_2d(&g1, &g2)?;
    Ok(Exercise {
        id: "7.1",
        title: "Übung 7.1",
        task: "g₁ = (1, 2) + s·(1, 0), g₂ = (−1, −1) + t·(1, 1). Do they meet? Give the \
               intersection point.",
        hint: "Directions that are not parallel meet; set g₁ = g₂ and solve for s and t.",
        parts: vec![Part::value("intersection", i.point.to_array())],
        stages: vec![
            Stage::new("(1, 0) × (1, 1) ≠ 0", "not parallel: they meet"),
            Stage::new("s, t", format!("{}, {}", f(i.s), f(i.t))),
            Stage::new("the point", f2(i.point)),
        ],
    })
}

fn e7_2() -> Key {
    let e = Plane::new(DVec2::new(1.0, 1.0), 1.0)?;
    let g = Line::new(DVec2::new(1.0, 2.0), DVec2::new(1.0, 0.0))?;
    let (s, point) = intersect_line_plane(&g, &e)?;
    Ok(Exercise {
        id: "7.2",
        title: "Übung 7.2",
        task: "Where does the line g = (1, 2) + s·(1, 0) meet the plane (a line in 2D) \
               x·(1, 1) − 1 = 0?",
        hint: "Put g's point into the plane's equation and solve for s.",
        parts: vec![Part::value("intersection", point.to_array())],
        stages: vec![
            Stage::new("(1 + s) + 2 − 1 = 0: s", f(s)),
            Stage::new("the point", f2(point)).noting(
                "decision 16: n = (1, 1) is not a unit normal, so x·n − 1 is √2 times the distance",
            ),
        ],
    })
}
