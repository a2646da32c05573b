//! Scene 2: matrices (Skript 2.1) — an editable 2×2, 3×3 or 2×3 matrix A with its determinant,
//! transpose and inverse (or "singular"), the products A·B and A·v and the solution of A·x = v,
//! and the unit square and grid as A maps them (a 3×3 matrix acts on homogeneous 2D points,
//! Skript 3.1.1; a 2×3 one is the affine part of such a matrix). The lecture's Lotta example,
//! its 2.1.1 transpose example and Übungen 2.1–2.4 are presets.

use crate::error::AppError;
use cgar_math::matrix::Matrix;
use glam::{DVec2, Vec2};

use super::SceneInfo;
use super::{Canvas, Check, Preset, fmt_rows, fmt_vector};

/// The size of the matrices.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum MatrixSize {
    /// 2×2: a linear map of the plane.
    Two,
    /// 3×3: a homogeneous 2D transformation (affine when its last row is (0, 0, 1)).
    Three,
    /// 2×3: not square (no determinant, no inverse); as a map of the plane, the affine
    /// p ↦ A·(p, 1) — a 3×3 homogeneous matrix without its last row (Skript 2.1.1's example).
    TwoByThree,
}

impl MatrixSize {
    /// The number of rows.
    pub fn rows(self) -> usize {
        match self {
            MatrixSize::Two | MatrixSize::TwoByThree => 2,
            MatrixSize::Three => 3,
        }
    }

    /// The number of columns (also B's size, so that A·B has A's shape, and v's length).
    pub fn cols(self) -> usize {
        match self {
            MatrixSize::Two => 2,
            MatrixSize::Three | MatrixSize::TwoByThree => 3,
        }
    }
}

/// Settings of the matrices scene: A, B and v, of which the top-left part is used (A rows ×
/// cols, B cols × cols, v cols long).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MatricesSettings {
    /// 2×2 or 3×3.
    pub size: MatrixSize,
    /// The matrix A, by rows.
    pub a: [[f64; 3]; 3],
    /// The matrix B, by rows (for A·B).
    pub b: [[f64; 3]; 3],
    /// The vector v (for A·v and A·x = v).
    pub v: [f64; 3],
}

impl Default for MatricesSettings {
    fn default() -> Self {
        Self::lotta()
    }
}

const I3: [[f64; 3]; 3] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

impl MatricesSettings {
    /// Skript 2.1: fish + apple = 18, fish − 2·apple = 0, as printed (see `lecture_notes` 14).
    pub fn lotta() -> Self {
        Self {
            size: MatrixSize::Two,
            a: [[1.0, 1.0, 0.0], [1.0, -2.0, 0.0], [0.0, 0.0, 1.0]],
            b: I3,
            v: [18.0, 0.0, 1.0],
        }
    }

    /// A 2×2 exercise: A, B and v of the plane, kept in the 3×3 storage's upper-left.
    fn two(a: [[f64; 2]; 2], b: [[f64; 2]; 2], v: [f64; 2]) -> Self {
        Self {
            size: MatrixSize::Two,
            a: [
                [a[0][0], a[0][1], 0.0],
                [a[1][0], a[1][1], 0.0],
                [0.0, 0.0, 1.0],
            ],
            b: [
                [b[0][0], b[0][1], 0.0],
                [b[1][0], b[1][1], 0.0],
                [0.0, 0.0, 1.0],
            ],
            v: [v[0], v[1], 1.0],
        }
    }

    /// Skript 2.1.1's transpose example, (1 2 3; 4 5 6), with the printed 5 in the last entry
    /// read as 6 (its transpose is printed with a 6; `lecture_notes` 9).
    pub fn transpose_example() -> Self {
        Self {
            size: MatrixSize::TwoByThree,
            a: [[1.0, 2.0, 3.0], [4.0, 5.0, 6.0], [0.0, 0.0, 1.0]],
            b: I3,
            v: [1.0, 0.0, 1.0],
        }
    }

    fn matrix(&self, m: &[[f64; 3]; 3], rows: usize, cols: usize) -> Result<Matrix, AppError> {
        let rows: Vec<&[f64]> = m[..rows].iter().map(|r| &r[..cols]).collect();
        Matrix::from_rows(&rows).map_err(AppError::from)
    }

    /// Everything the panel shows, through cgar-math's [`Matrix`]; an error for a non-finite
    /// entry.
    pub fn facts(&self) -> Result<MatrixFacts, AppError> {
        let (rows, cols) = (self.size.rows(), self.size.cols());
        let a = self.matrix(&self.a, rows, cols)?;
        let b = self.matrix(&self.b, cols, cols)?;
        let v = &self.v[..cols];
        let det = a.determinant().unwrap_or(f64::NAN);
        let inverse = a.inverse().ok().map(|m| m.to_rows());
        Ok(MatrixFacts {
            det,
            transpose: a.transpose().to_rows(),
            inverse,
            ab: a.mul(&b).map(|m| m.to_rows()).unwrap_or_default(),
            av: a.mul_vec(v).unwrap_or_default(),
            solution: a.solve(v).ok(),
        })
    }

    /// Where A takes the point p of the plane: A·p for a 2×2, the homogeneous A·(p, 1) divided
    /// by its w for a 3×3 (none when w is 0), A·(p, 1) for a 2×3.
    pub fn map_point(&self, p: DVec2) -> Option<DVec2> {
        let a = &self.a;
        match self.size {
            MatrixSize::Two => Some(DVec2::new(
                a[0][0] * p.x + a[0][1] * p.y,
                a[1][0] * p.x + a[1][1] * p.y,
            )),
            MatrixSize::Three => {
                let h = |r: usize| a[r][0] * p.x + a[r][1] * p.y + a[r][2];
                let w = h(2);
                (w.abs() > 1e-9).then(|| DVec2::new(h(0) / w, h(1) / w))
            }
            MatrixSize::TwoByThree => Some(DVec2::new(
                a[0][0] * p.x + a[0][1] * p.y + a[0][2],
                a[1][0] * p.x + a[1][1] * p.y + a[1][2],
            )),
        }
    }
}

/// The numbers behind the picture.
#[derive(Debug, Clone, PartialEq)]
pub struct MatrixFacts {
    /// det A (NaN when it cannot be computed or A is not square).
    pub det: f64,
    /// Aᵀ by rows.
    pub transpose: Vec<Vec<f64>>,
    /// A⁻¹ by rows, none when A is singular or not square.
    pub inverse: Option<Vec<Vec<f64>>>,
    /// A·B by rows.
    pub ab: Vec<Vec<f64>>,
    /// A·v.
    pub av: Vec<f64>,
    /// x with A·x = v, none when A is singular or not square.
    pub solution: Option<Vec<f64>>,
}

fn grid_ui(ui: &mut egui::Ui, name: &str, m: &mut [[f64; 3]; 3], rows: usize, cols: usize) {
    ui.label(egui::RichText::new(name).strong());
    egui::Grid::new(name).show(ui, |ui| {
        for (i, row) in m.iter_mut().enumerate().take(rows) {
            let l = ui.label(format!("{name} row {i}")).id;
            for x in row.iter_mut().take(cols) {
                ui.add(egui::DragValue::new(x).speed(0.05).max_decimals(3))
                    .labelled_by(l)
                    .on_hover_text(format!(
                        "an entry of {name}: drag sideways or click to type"
                    ));
            }
            ui.end_row();
        }
    });
}

/// Scene 2: matrices (Skript 2.1).
#[derive(Default)]
pub struct MatricesScene {
    /// The scene's settings.
    pub settings: MatricesSettings,
}

const ID2: [[f64; 2]; 2] = [[1.0, 0.0], [0.0, 1.0]];

/// cos 45° and sin 45° (Übungen 2.4 and 3.1).
const C45: f64 = std::f64::consts::FRAC_1_SQRT_2;

impl super::SceneData for MatricesScene {
    super::settings_field!(MatricesSettings);
    const INFO: &'static SceneInfo = &SceneInfo::new("matrices", "2 Matrices")
        .section("Skript 2.1 (2.1.1–2.1.5), Übungen 2.1–2.4, 3.1")
        .exercises(&["2.0", "2.1", "2.2", "2.3", "2.4", "3.1"]);
    const PRESETS: &'static [(Preset, super::PresetFn<Self>)] = &[
        (super::LECTURE, |s| s.settings = MatricesSettings::lotta()),
        (Preset::new("2.1.1", "Transpose example (2.1.1)"), |s| {
            s.settings = MatricesSettings::transpose_example()
        }),
        (Preset::new("2.1", "Übung 2.1"), |s| {
            s.settings = MatricesSettings::two(
                [[2.0, 1.0], [5.0, 3.0]],
                [[-1.0, 1.0], [-2.0, 2.0]],
                [2.0, 3.0],
            )
        }),
        (Preset::new("2.2", "Übung 2.2"), |s| {
            s.settings = MatricesSettings::two([[2.0, 1.0], [5.0, 3.0]], ID2, [1.0, 0.0])
        }),
        (Preset::new("2.3", "Übung 2.3"), |s| {
            s.settings = MatricesSettings::two([[0.5, 0.0], [0.0, 3.0]], ID2, [2.0, 2.0])
        }),
        (Preset::new("2.4", "Übung 2.4"), |s| {
            s.settings = MatricesSettings::two([[C45, -C45], [C45, C45]], ID2, [1.0, 0.0])
        }),
        // Übung 3.1: turn by 45° counter-clockwise, then move by (1, 2)
        (Preset::new("3.1", "Übung 3.1 (3×3)"), |s| {
            s.settings = MatricesSettings {
                size: MatrixSize::Three,
                a: [[C45, -C45, 1.0], [C45, C45, 2.0], [0.0, 0.0, 1.0]],
                b: I3,
                v: [1.0, 0.0, 1.0],
            }
        }),
    ];
    // the main control: A's first entry; A = (4 1; 1 −2) has det = −8 − 1.
    #[cfg(test)]
    const MAIN_CONTROL: super::MainControl<Self> =
        super::MainControl::<Self>::slider("A row 0", 4.0, |s| s.settings.a[0][0] == 4.0)
            .showing(|| "det A = -9.000".into());
    #[cfg(test)]
    fn shows(preset: &str) -> Option<Vec<String>> {
        Some(match preset {
            // Skript 2.1.3: det = −2 − 1, x = ⅓(2 1; 1 −1)(18, 0) = (12, 6)
            "lecture" => vec![
                "det A = -3.000".into(),
                "A⁻¹ = [[0.667, 0.333], [0.333, -0.333]]".into(),
                "x = A⁻¹·v = (12.000, 6.000)".into(),
            ],
            // Skript 2.1.1: the rows (1 2 3), (4 5 6) become the columns; no determinant
            "2.1.1" => vec![
                "A^T = [[1.000, 4.000], [2.000, 5.000], [3.000, 6.000]]".into(),
                "det A = undefined (A is 2×3, not square)".into(),
            ],
            // Übung 2.1: (2 1; 5 3)(−1 1; −2 2) = (−4 4; −11 11), A(2, 3) = (7, 19)
            "2.1" => vec![
                "A·B = [[-4.000, 4.000], [-11.000, 11.000]]".into(),
                "A·v = (7.000, 19.000)".into(),
            ],
            // Übung 2.2: det = 6 − 5 = 1, inverse (3 −1; −5 2)
            "2.2" => vec!["A⁻¹ = [[3.000, -1.000], [-5.000, 2.000]]".into()],
            // Übung 2.3: diag(0.5, 3)(2, 2) = (1, 6)
            "2.3" => vec!["A·v = (1.000, 6.000)".into()],
            // Übung 2.4: e_x turns to (√½, √½)
            "2.4" => vec!["A·v = (0.707, 0.707)".into()],
            // Übung 3.1: turn (1, 0) by 45°, then move by (1, 2), in homogeneous coordinates
            "3.1" => vec!["A·v = (1.707, 2.707, 1.000)".into()],
            _ => return None,
        })
    }
}

impl super::Scene for MatricesScene {
    fn panel(&mut self, ui: &mut egui::Ui) {
        let s = &mut self.settings;
        ui.heading("Matrices (Skript 2.1)");
        ui.horizontal(|ui| {
            ui.selectable_value(&mut s.size, MatrixSize::Two, "2×2")
                .on_hover_text("2×2 matrices (linear maps of the plane)");
            ui.selectable_value(&mut s.size, MatrixSize::Three, "3×3 (homogeneous 2D)")
                .on_hover_text("3×3 matrices acting on homogeneous 2D points");
            ui.selectable_value(&mut s.size, MatrixSize::TwoByThree, "2×3 (affine 2D)")
                .on_hover_text("2×3 matrices: a linear map and a translation");
        });
        let (rows, cols) = (s.size.rows(), s.size.cols());
        grid_ui(ui, "A", &mut s.a, rows, cols);
        grid_ui(ui, "B", &mut s.b, cols, cols);
        super::values_row(ui, "v", s.v.iter_mut().take(cols), 0.05);
        ui.separator();
        let f = match s.facts() {
            Ok(f) => f,
            Err(e) => return super::error_label(ui, e),
        };
        let not_square = (rows != cols).then(|| format!("A is {rows}×{cols}, not square"));
        let rows = [
            Check::new(
                "det A",
                not_square.as_ref().map_or_else(
                    || format!("{:.3}", super::clean(f.det)),
                    |why| format!("undefined ({why})"),
                ),
            ),
            Check::new("A^T", fmt_rows(&f.transpose)),
            Check::new(
                "A⁻¹",
                match (&not_square, f.inverse.as_deref()) {
                    (Some(why), _) => format!("none ({why})"),
                    (None, Some(inv)) => fmt_rows(inv),
                    (None, None) => "singular (det A = 0)".into(),
                },
            ),
            Check::new("A·B", fmt_rows(&f.ab)),
            Check::new("A·v", fmt_vector(&f.av)),
            Check::new(
                "x = A⁻¹·v",
                match (&not_square, f.solution.as_deref()) {
                    (Some(why), _) => format!("none ({why})"),
                    (None, Some(x)) => fmt_vector(x),
                    (None, None) => "none (A is singular)".into(),
                },
            ),
        ];
        super::checks_ui(ui, "Computed by cgar-math", &rows);
        if *s == MatricesSettings::lotta() {
            ui.label(
                "Lotta (Skript 2.1.3): the system as printed gives fish = 12, apple = 6, as the \
             lecture says; the story (two apples for every fish) would be 2·fish − apple = 0, \
             giving fish = 6, apple = 12 (cgar_math::lecture_notes, decision 14).",
            );
        }
    }

    fn view(&mut self, ui: &mut egui::Ui, _gfx: Option<&crate::gfx::Gfx>) {
        let s = &self.settings;
        let (_response, painter, canvas) =
            Canvas::allocate(ui, 45.0, Vec2::new(1.0, 1.0), egui::Sense::hover());
        let to = |p: DVec2| s.map_point(p).map(|q| canvas.to_screen(q.as_vec2()));
        let mapped = egui::Stroke::new(1.0, egui::Color32::from_rgb(70, 110, 160));
        for k in -6..=6 {
            let k = k as f64;
            for (a, b) in [
                (DVec2::new(k, -6.0), DVec2::new(k, 6.0)),
                (DVec2::new(-6.0, k), DVec2::new(6.0, k)),
            ] {
                // lines stay lines under a homogeneous map too (where w keeps its sign)
                let pts: Vec<egui::Pos2> = (0..=24)
                    .filter_map(|i| to(a + (b - a) * (i as f64 / 24.0)))
                    .collect();
                painter.add(egui::Shape::line(pts, mapped));
            }
        }
        let square: Vec<egui::Pos2> = [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)]
            .into_iter()
            .filter_map(|(x, y)| to(DVec2::new(x, y)))
            .collect();
        if square.len() == 4 {
            painter.add(egui::Shape::closed_line(
                square.clone(),
                egui::Stroke::new(2.0, egui::Color32::from_rgb(240, 200, 80)),
            ));
            painter.add(egui::Shape::convex_polygon(
                square,
                egui::Color32::from_rgba_unmultiplied(240, 200, 80, 40),
                egui::Stroke::NONE,
            ));
        }
        let o = to(DVec2::ZERO).unwrap_or(canvas.to_screen(Vec2::ZERO));
        let arrow = |from: egui::Pos2, tip: Option<egui::Pos2>, color: egui::Color32| {
            if let Some(t) = tip {
                painter.arrow(from, t - from, egui::Stroke::new(3.0, color));
            }
        };
        arrow(o, to(DVec2::X), egui::Color32::from_rgb(230, 90, 90));
        arrow(o, to(DVec2::Y), egui::Color32::from_rgb(90, 200, 90));
        let origin = canvas.to_screen(Vec2::ZERO);
        let v = DVec2::new(s.v[0], s.v[1]);
        arrow(
            origin,
            Some(canvas.to_screen(v.as_vec2())),
            egui::Color32::from_rgb(240, 150, 60),
        );
        arrow(origin, to(v), egui::Color32::from_rgb(200, 120, 240));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenes::SceneMeta;

    /// The settings preset `id` loads.
    fn preset(id: &str) -> MatricesSettings {
        let mut scene = MatricesScene::default();
        assert!(scene.load_preset(id), "{id}");
        scene.settings
    }

    fn close(a: &[f64], b: &[f64]) -> bool {
        a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-12)
    }

    /// Hand-derived: Skript 2.1.3 prints det = −3, A⁻¹ = ⅓(2 1; 1 −1) and (12, 6).
    #[test]
    fn lotta_solves_as_the_lecture_prints() {
        let f = MatricesSettings::lotta().facts().unwrap();
        assert!((f.det + 3.0).abs() < 1e-12);
        let inv = f.inverse.unwrap();
        assert!(
            close(&inv[0], &[2.0 / 3.0, 1.0 / 3.0]) && close(&inv[1], &[1.0 / 3.0, -1.0 / 3.0])
        );
        assert!(close(&f.solution.unwrap(), &[12.0, 6.0]));
    }

    /// Übungen 2.1–2.4 and 3.1 by hand.
    #[test]
    fn exercises_by_hand() {
        let f = preset("2.1").facts().unwrap();
        // (2 1; 5 3)(−1 1; −2 2) = (−4 4; −11 11), (2 1; 5 3)(2, 3) = (7, 19)
        assert!(close(&f.ab[0], &[-4.0, 4.0]) && close(&f.ab[1], &[-11.0, 11.0]));
        assert!(close(&f.av, &[7.0, 19.0]));
        let f = preset("2.2").facts().unwrap();
        // det = 1, inverse (3 −1; −5 2)
        let inv = f.inverse.unwrap();
        assert!(close(&inv[0], &[3.0, -1.0]) && close(&inv[1], &[-5.0, 2.0]));
        let f = preset("2.3").facts().unwrap();
        assert!(close(&f.av, &[1.0, 6.0]));
        let f = preset("2.4").facts().unwrap();
        let h = 0.5f64.sqrt();
        assert!(close(&f.av, &[h, h]), "e_x turns to (√½, √½)");
        assert!(close(&f.transpose[1], &[-h, h]), "e_y turns to (−√½, √½)");
        let s = preset("3.1");
        let p = s.map_point(DVec2::X).unwrap();
        assert!((p - DVec2::new(1.0 + h, 2.0 + h)).length() < 1e-12);
    }

    /// Skript 2.1.1 by hand: (1 2 3; 4 5 6)ᵀ = (1 4; 2 5; 3 6); not square, so no det or inverse;
    /// as an affine map it takes (0, 0) to its last column and (1, 0) to (1 + 3, 4 + 6).
    #[test]
    fn the_transpose_example_is_two_by_three() {
        let s = preset("2.1.1");
        let f = s.facts().unwrap();
        assert_eq!(
            f.transpose,
            vec![vec![1.0, 4.0], vec![2.0, 5.0], vec![3.0, 6.0]]
        );
        assert!(f.det.is_nan() && f.inverse.is_none() && f.solution.is_none());
        // A·(1, 0, 1) = (1 + 3, 4 + 6)
        assert!(close(&f.av, &[4.0, 10.0]));
        assert_eq!(s.map_point(DVec2::ZERO), Some(DVec2::new(3.0, 6.0)));
        assert_eq!(s.map_point(DVec2::X), Some(DVec2::new(4.0, 10.0)));
        assert_eq!(f.ab, vec![vec![1.0, 2.0, 3.0], vec![4.0, 5.0, 6.0]]);
    }

    #[test]
    fn a_singular_matrix_has_no_inverse_and_no_solution() {
        let mut s = MatricesSettings::lotta();
        s.a[1] = [2.0, 2.0, 0.0];
        let f = s.facts().unwrap();
        assert_eq!(f.det, 0.0);
        assert!(f.inverse.is_none() && f.solution.is_none());
        // a homogeneous matrix sending a point to w = 0 maps it nowhere
        let mut h = preset("3.1");
        h.a[2] = [1.0, 0.0, -1.0];
        assert!(h.map_point(DVec2::X).is_none());
    }
}
