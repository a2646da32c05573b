//! Every checker against answers worked out by hand: the reference passes, rounded to three
//! decimals it passes, three or more wrong answers fail (naming the wrong part), and every
//! equivalent the task allows passes.

use super::*;

/// (id, the hand-derived answer, equivalent answers, wrong answers with the part they break)
type Case = (
    &'static str,
    &'static [f64],
    &'static [&'static [&'static str]],
    &'static [(&'static [f64], &'static str)],
);

const R: f64 = std::f64::consts::FRAC_1_SQRT_2; // √½, computed by the standard library

const CASES: &[Case] = &[
    // (1, 1)/√2
    (
        "1.1",
        &[R, R],
        &[],
        &[
            (&[1.0, 1.0], "unit vector"),
            (&[0.5, 0.5], "unit vector"),
            (&[-R, -R], "unit vector"),
        ],
    ),
    // (1, 2, 1) − (3, 1, 1): w = 0
    (
        "1.2",
        &[0.0],
        &[],
        &[
            (&[1.0], "w of q − p"),
            (&[2.0], "w of q − p"),
            (&[-1.0], "w of q − p"),
        ],
    ),
    (
        "1.3",
        &[-1.5, 3.0],
        &[&["-3/2", "3"]],
        &[
            (&[1.5, 3.0], "1.5 · v"),
            (&[-1.5, 2.0], "1.5 · v"),
            (&[-1.0, 2.0], "1.5 · v"),
        ],
    ),
    // −2 + 2
    (
        "1.4",
        &[0.0],
        &[],
        &[(&[4.0], "v · w"), (&[-4.0], "v · w"), (&[1.0], "v · w")],
    ),
    // cos φ = 0: 90° = π/2
    (
        "1.5",
        &[90.0],
        &[&["90deg"], &["90°"], &["1.571rad"], &["1.5708rad"]],
        &[(&[1.571], "angle"), (&[45.0], "angle"), (&[0.0], "angle")],
    ),
    // |(Q − P) × v| / |v| = |1·1 − 3·4| / √17 = 11/√17
    (
        "1.6",
        &[2.667_892_554_864_6],
        &[&["2.668"]],
        &[
            (&[11.0], "distance"),
            (&[1.697_749_375], "distance"),
            (&[3.162_277_66], "distance"),
        ],
    ),
    // v·w = 0 for w = (2, 1)·k, k ≠ 0
    (
        "1.7",
        &[2.0, 1.0],
        &[
            &["-2", "-1"],
            &["4", "2"],
            &["0.894", "0.447"],
            &["-6", "-3"],
        ],
        &[
            (&[0.0, 0.0], "perpendicular vector"),
            (&[-1.0, 2.0], "perpendicular vector"),
            (&[1.0, 2.0], "perpendicular vector"),
        ],
    ),
    (
        "1.8",
        &[0.0],
        &[],
        &[
            (&[1.0], "|v × w|"),
            (&[14.0], "|v × w|"),
            (&[28.0], "|v × w|"),
        ],
    ),
    (
        "1.9",
        &[0.5],
        &[&["1/2"]],
        &[(&[2.0], "factor"), (&[1.0], "factor"), (&[0.25], "factor")],
    ),
    // fish + apple = 18, fish = 2·apple: (12, 6); the story's reading (6, 12)
    (
        "2.0",
        &[12.0, 6.0],
        &[&["6", "12"]],
        &[
            (&[9.0, 9.0], "(fish, apple)"),
            (&[18.0, 0.0], "(fish, apple)"),
            (&[12.0, 12.0], "(fish, apple)"),
        ],
    ),
    // (2 1; 5 3)(−1 1; −2 2) = (−4 4; −11 11); (2·2 + 3, 5·2 + 9)
    (
        "2.1",
        &[-4.0, 4.0, -11.0, 11.0, 7.0, 19.0],
        &[],
        &[
            (&[-2.0, 1.0, -10.0, 6.0, 7.0, 19.0], "A·B"),
            (&[-4.0, -11.0, 4.0, 11.0, 7.0, 19.0], "A·B"),
            (&[-4.0, 4.0, -11.0, 11.0, 19.0, 7.0], "A·v"),
        ],
    ),
    // det 1: (3 −1; −5 2)
    (
        "2.2",
        &[3.0, -1.0, -5.0, 2.0],
        &[],
        &[
            (&[3.0, 1.0, 5.0, 2.0], "M⁻¹"),
            (&[2.0, -1.0, -5.0, 3.0], "M⁻¹"),
            (&[-3.0, 1.0, 5.0, -2.0], "M⁻¹"),
        ],
    ),
    (
        "2.3",
        &[0.5, 0.0, 0.0, 3.0, 1.0, 6.0],
        &[],
        &[
            (&[2.0, 0.0, 0.0, 3.0, 1.0, 6.0], "S"),
            (&[0.5, 0.0, 0.0, 3.0, 6.0, 1.0], "S·(2, 2)"),
            (&[0.0, 0.5, 3.0, 0.0, 1.0, 6.0], "S"),
        ],
    ),
    (
        "2.4",
        &[R, -R, R, R, R, R, -R, R],
        &[],
        &[
            (&[R, R, -R, R, R, R, -R, R], "R"),
            (&[R, -R, R, R, R, -R, -R, R], "R·e_x"),
            (&[R, -R, R, R, R, R, R, -R], "R·e_y"),
        ],
    ),
    // T(1, 2)·R(45°)
    (
        "3.1",
        &[R, -R, 1.0, R, R, 2.0, 0.0, 0.0, 1.0],
        &[],
        &[
            (
                &[R, -R, 1.0 * R - 2.0 * R, R, R, R + 2.0 * R, 0.0, 0.0, 1.0],
                "M",
            ),
            (&[R, R, 1.0, -R, R, 2.0, 0.0, 0.0, 1.0], "M"),
            (&[1.0, 0.0, 1.0, 0.0, 1.0, 2.0, 0.0, 0.0, 1.0], "M"),
        ],
    ),
    // (1, 1) and (−1, 1), in either order and either turn
    (
        "3.2",
        &[1.0, 1.0, -1.0, 1.0],
        &[
            &["1", "1", "1", "-1"],
            &["-1", "1", "1", "1"],
            &["1", "-1", "1", "1"],
        ],
        &[
            (&[R, R, -R, R], "basis"),
            (&[1.0, 1.0, 1.0, 1.0], "basis"),
            (&[-1.0, -1.0, 1.0, -1.0], "basis"),
        ],
    ),
    // T₁(1, 1) = (1, 1) + (−1, 1) = (0, 2); T₂⁻¹ = ½(1 −1; 1 1): (0, 2) → (−1, 1)
    (
        "B3.1",
        &[0.0, 2.0, -1.0, 1.0],
        &[],
        &[
            (&[2.0, 0.0, -1.0, 1.0], "v Cartesian"),
            (&[0.0, 2.0, 1.0, 1.0], "v in T₂"),
            (&[0.0, 2.0, 1.0, -1.0], "v in T₂"),
        ],
    ),
    // A⁻¹ = (4 2; −1 3): its columns
    (
        "3.3",
        &[4.0, -1.0, 2.0, 3.0],
        &[],
        &[
            (&[4.0, 1.0, 2.0, 3.0], "x₁"),
            (&[4.0, -1.0, 3.0, 2.0], "y₁"),
            (&[-4.0, 1.0, 2.0, 3.0], "x₁"),
        ],
    ),
    // K₂⁻¹ = (4/3)(1 −½; −½ 1); ·(1 2; 1 3) = (⅔ ⅔; ⅔ 8/3)
    (
        "3.4",
        &[2.0 / 3.0, 2.0 / 3.0, 2.0 / 3.0, 8.0 / 3.0],
        &[
            &["2/3", "2/3", "2/3", "8/3"],
            &["0.667", "0.667", "0.667", "2.667"],
        ],
        &[
            (&[1.0, 2.0, 1.0, 3.0], "M"),
            (&[2.0 / 3.0, 2.0 / 3.0, 2.0 / 3.0, 2.0 / 3.0], "M"),
            (&[1.5, 0.0, 0.0, 1.5], "M"),
        ],
    ),
    // y_c = (1, 1)/√2, x_c = (1, −1)/√2: (3, 3) + 0.25·x_c + 1·y_c
    (
        "3.5",
        &[3.0 + 1.25 * R, 3.0 + 0.75 * R],
        &[&["3.884", "3.530"]],
        &[
            (&[3.25, 4.0], "p in the world"),
            (&[3.0 + 0.75 * R, 3.0 + 1.25 * R], "p in the world"),
            (&[0.25, 1.0], "p in the world"),
        ],
    ),
    // worked out in the camera scene's test: (5, 3 + √2, 0), ((3 + 3√2)/√34, 0,
    // (39 + 5√2)/√34), (512 + 512√3·x/z, 384)
    (
        "B3.2",
        &[
            5.0,
            4.414_213_562_373_095,
            0.0,
            1.242_102_630_536_525_7,
            0.0,
            7.901_122_945_739_509,
            651.411_708_701_194_4,
            384.0,
        ],
        &[&["5", "4.414", "0", "1.242", "0", "7.901", "651.412", "384"]],
        &[
            (
                &[5.0, 4.414, 0.0, 2.290, 0.0, 2.399, 651.412, 384.0],
                "p camera",
            ),
            (
                &[5.0, 4.414, 0.0, 1.242, 0.0, 7.901, 651.402, 384.0],
                "pixel",
            ),
            (
                &[4.0, 4.0, 0.0, 1.242, 0.0, 7.901, 651.412, 384.0],
                "p world",
            ),
        ],
    ),
    // y′ = 3·1/3 = 1; y″ = 1 (±1 on the near plane) or 0.2 (±5 on the image plane)
    (
        "3.6",
        &[1.0, 1.0],
        &[&["1", "0.2"], &["1", "1/5"]],
        &[
            (&[1.0, 0.6], "y″"),
            (&[3.0, 1.0], "y′"),
            (&[0.6, 1.0], "y′"),
        ],
    ),
    // u = 128·x/z + 128: depths 5/√2 and sideways ±1/√2 → 153.6 and 102.4 against 150 and 100
    (
        "T3.3",
        &[18.72],
        &[&["18.720"]],
        &[
            (&[6.0], "ε"),
            (&[13.6 * 13.6 + 2.4 * 2.4], "ε"),
            (&[0.0], "ε"),
        ],
    ),
    (
        "4.1",
        &[0.75, 0.25],
        &[&["3/4", "1/4"]],
        &[
            (&[0.5, 0.5], "(b₀, b₁) at 0.5"),
            (&[0.25, 0.75], "(b₀, b₁) at 0.5"),
            (&[0.75, 0.75], "(b₀, b₁) at 0.5"),
        ],
    ),
    // 1 + s = −1 + t, 2 = −1 + t: t = 3, s = 1
    (
        "7.1",
        &[2.0, 2.0],
        &[],
        &[
            (&[1.0, 3.0], "intersection"),
            (&[3.0, 2.0], "intersection"),
            (&[2.0, -2.0], "intersection"),
        ],
    ),
    // (1 + s) + 2 − 1 = 0: s = −2
    (
        "7.2",
        &[-1.0, 2.0],
        &[],
        &[
            (&[-2.0, 2.0], "intersection"),
            (&[1.0, 2.0], "intersection"),
            (&[-1.0, 0.0], "intersection"),
        ],
    ),
];

fn tokens(values: &[f64]) -> Vec<String> {
    values.iter().map(|v| format!("{v}")).collect()
}

#[test]
fn every_exercise_has_hand_derived_cases() {
    let ids: Vec<&str> = CASES.iter().map(|c| c.0).collect();
    assert_eq!(ids, IDS, "one case per exercise, in the script's order");
}

#[test]
fn the_reference_answer_passes_and_so_does_it_rounded() {
    for (id, answer, _, _) in CASES {
        let e = exercise(id).unwrap();
        assert_eq!(e.numbers(), answer.len(), "{id}");
        let v = e.check(&tokens(answer)).unwrap();
        assert!(v.correct, "{id}: {:?}", v.wrong);
        assert_eq!(v.exercise, *id);
        let rounded: Vec<String> = answer.iter().map(|x| format!("{x:.3}")).collect();
        assert!(
            e.check(&rounded).unwrap().correct,
            "{id} rounded: {rounded:?}"
        );
    }
}

#[test]
fn every_equivalent_the_task_allows_passes() {
    for (id, _, equivalents, _) in CASES {
        for answer in *equivalents {
            let v = check(id, answer).unwrap();
            assert!(v.correct, "{id} {answer:?}: {:?}", v.wrong);
        }
    }
}

#[test]
fn wrong_answers_fail_naming_the_wrong_part() {
    for (id, _, _, wrong) in CASES {
        assert!(wrong.len() >= 3, "{id}");
        for (answer, part) in *wrong {
            let v = check(id, &tokens(answer)).unwrap();
            assert!(!v.correct, "{id} {answer:?} passed");
            assert_eq!(v.wrong, [*part], "{id} {answer:?}");
        }
    }
}

#[test]
fn missing_and_extra_numbers_are_wrong_and_named() {
    let v = check("2.1", &["-4", "4", "-11", "11"]).unwrap();
    assert_eq!(v.wrong, ["A·v (missing)"]);
    let v = check("1.4", &["0", "1"]).unwrap();
    assert_eq!(v.wrong, ["1 more number than the 1 asked for"]);
    let v = check::<&str>("1.4", &[]).unwrap();
    assert_eq!(v.wrong, ["v · w (missing)"]);
}

#[test]
fn bad_input_is_an_error_that_says_why() {
    assert!(matches!(
        check("9.9", &["1"]),
        Err(ExerciseError::UnknownExercise { id }) if id == "9.9"
    ));
    assert!(matches!(
        check("1.4", &["zero"]),
        Err(ExerciseError::NotANumber { token }) if token == "zero"
    ));
    assert!(matches!(
        check("1.4", &["1/0"]),
        Err(ExerciseError::NotANumber { .. })
    ));
    assert!(matches!(
        check("1.4", &["nan"]),
        Err(ExerciseError::NotANumber { .. })
    ));
    assert!(matches!(
        check("1.4", &["0rad"]),
        Err(ExerciseError::UnitNotAllowed { part: "v · w", .. })
    ));
    // the typographic minus of a copied answer is a minus
    assert!(check("1.3", &["−1.5", "3"]).unwrap().correct);
}

#[test]
fn a_multiple_must_be_parallel_and_not_zero() {
    let key = [2.0, 1.0];
    assert!(is_multiple(&[-0.002, -0.001], &key));
    assert!(
        !is_multiple(&[0.0004, 0.0002], &key),
        "within rounding of zero"
    );
    assert!(!is_multiple(&[2.0, 1.01], &key));
    assert!(!is_multiple(&[2.0], &key));
}

#[test]
fn every_exercise_states_its_task_and_shows_its_stages() {
    for id in IDS {
        let e = exercise(id).unwrap();
        assert!(e.task.len() > 30 && !e.hint.is_empty(), "{id}");
        assert!(e.stages.len() >= 2 || e.parts.len() == 1, "{id}");
        assert!(e.stages.iter().all(|s| !s.value.is_empty()), "{id}");
    }
    // the stages the issue names, in order
    let names = |id| -> Vec<&str> {
        exercise(id)
            .unwrap()
            .stages
            .iter()
            .map(|s| s.name)
            .collect()
    };
    assert!(names("1.6")[0].starts_with("normalise"));
    assert!(names("1.6")[3].starts_with("distance"));
    let b = names("B3.2");
    assert!(
        b[0] == "M" && b.last().unwrap().starts_with("pixel"),
        "{b:?}"
    );
    // the slips are named where a stage meets them
    let e = exercise("B3.2").unwrap();
    assert!(
        e.stages
            .iter()
            .any(|s| s.note.is_some_and(|n| n.starts_with("decision 11")))
    );
}
