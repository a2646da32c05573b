//! Exercise mode: the Übungen of the current scene, above its panel. The task is stated with
//! its given values and the answer stays hidden: the student types numbers, the checker of
//! [`cgar_math::exercises`] says which part is wrong, a hint is one click away and the worked
//! solution opens one stage at a time. Solved exercises are remembered (between runs where the
//! app has storage).

use std::collections::{BTreeMap, BTreeSet};

use cgar_math::exercises::{Exercise, ExerciseError, Verdict, exercise};

/// One exercise as the student works on it.
#[derive(Debug, Default, Clone)]
struct Attempt {
    /// The answer as typed: numbers separated by spaces.
    answer: String,
    /// The last check: the verdict, or why the answer could not be read.
    verdict: Option<Result<Verdict, ExerciseError>>,
    /// Whether the hint is shown.
    hint: bool,
    /// How many stages of the worked solution are open.
    stages: usize,
}

/// The exercise mode's state: every attempt and which exercises are solved.
#[derive(Debug, Default)]
pub struct ExerciseMode {
    attempts: BTreeMap<&'static str, Attempt>,
    solved: BTreeSet<String>,
    /// The exercise open in the panel, by id.
    open: Option<&'static str>,
    /// Open the section on the next frame (an exercise opened from outside, `?exercise=ID`).
    expand: bool,
    /// Give the answer field the keyboard on the next frame.
    focus_answer: bool,
}

/// Where the solved exercises are kept (eframe's storage; the browser's local storage).
pub const STORAGE_KEY: &str = "cgar.exercises.solved";

impl ExerciseMode {
    /// The exercises solved so far, by id.
    pub fn solved(&self) -> impl Iterator<Item = &str> {
        self.solved.iter().map(String::as_str)
    }

    /// The solved exercises as stored: their ids, comma-separated.
    pub fn to_stored(&self) -> String {
        self.solved.iter().cloned().collect::<Vec<_>>().join(",")
    }

    /// Takes back what [`Self::to_stored`] wrote; ids that are not exercises are dropped.
    pub fn restore(&mut self, stored: &str) {
        self.solved = stored
            .split(',')
            .map(str::trim)
            .filter(|id| exercise(id).is_ok())
            .map(String::from)
            .collect();
    }

    /// Opens exercise `id` with the keyboard in its answer field, as the page's
    /// `?exercise=ID` does.
    pub fn open_now(&mut self, id: &'static str) {
        self.open = Some(id);
        self.expand = true;
        self.focus_answer = true;
    }

    /// Checks `answer` for exercise `id` as the Check button does, keeping the verdict; a
    /// right answer marks the exercise solved. In the browser the verdict also goes to the
    /// page, `data-cgar-verdict` on `<body>` (the line `lecture -- check` prints).
    pub fn check(&mut self, id: &'static str, answer: &str) -> Result<Verdict, ExerciseError> {
        let tokens: Vec<&str> = answer
            .split(|c: char| c.is_whitespace() || c == ';')
            .filter(|t| !t.is_empty())
            .collect();
        let verdict = exercise(id)?.check(&tokens);
        let attempt = self.attempts.entry(id).or_default();
        attempt.answer = answer.to_string();
        attempt.verdict = Some(verdict.clone());
        if let Ok(v) = &verdict
            && v.correct
        {
            self.solved.insert(id.to_string());
        }
        #[cfg(target_arch = "wasm32")]
        crate::page::set_body_data(
            "cgarVerdict",
            &match &verdict {
                Ok(v) => serde_json::json!({
                    "exercise": v.exercise, "correct": v.correct, "wrong": v.wrong
                }),
                Err(e) => serde_json::json!({ "exercise": id, "error": e.to_string() }),
            }
            .to_string(),
        );
        verdict
    }

    /// The section above a scene's panel for the exercises `ids` (nothing when there are
    /// none).
    pub fn ui(&mut self, ui: &mut egui::Ui, ids: &'static [&'static str]) {
        if ids.is_empty() {
            return;
        }
        let done = ids.iter().filter(|id| self.solved.contains(**id)).count();
        let mut header =
            egui::CollapsingHeader::new(format!("Exercises ({done}/{} solved)", ids.len()))
                .id_salt(ids);
        if std::mem::take(&mut self.expand) {
            header = header.open(Some(true));
        }
        header.show(ui, |ui| {
            ui.horizontal_wrapped(|ui| {
                for id in ids {
                    let mark = if self.solved.contains(*id) {
                        " (solved)"
                    } else {
                        ""
                    };
                    let open = self.open == Some(*id);
                    if ui.selectable_label(open, format!("{id}{mark}")).clicked() {
                        self.open = if open { None } else { Some(*id) };
                    }
                }
            });
            if let Some(id) = self.open.filter(|id| ids.contains(id)) {
                match exercise(id) {
                    Ok(e) => self.exercise_ui(ui, &e, id),
                    Err(e) => crate::scenes::error_label(ui, e),
                }
            }
        });
        ui.separator();
    }

    fn exercise_ui(&mut self, ui: &mut egui::Ui, e: &Exercise, id: &'static str) {
        ui.label(egui::RichText::new(e.title).strong());
        ui.label(e.task);
        let asks: Vec<String> = e
            .parts
            .iter()
            .map(|p| format!("{} ({})", p.name, p.key.len()))
            .collect();
        ui.small(format!(
            "Answer with {} numbers, separated by spaces: {}",
            e.numbers(),
            asks.join(", ")
        ));
        let mut answer = self.attempts.entry(id).or_default().answer.clone();
        let mut check = false;
        ui.horizontal(|ui| {
            let l = ui.label("answer").id;
            let field = ui.add(egui::TextEdit::singleline(&mut answer).desired_width(180.0));
            let field = field.labelled_by(l);
            if std::mem::take(&mut self.focus_answer) {
                field.request_focus();
            }
            let entered = field.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
            // Enter checks and keeps the keyboard in the field for the next try
            self.focus_answer |= entered;
            check = ui.button("Check").clicked() || entered;
        });
        self.attempts.entry(id).or_default().answer = answer.clone();
        if check {
            // an unreadable answer is kept as the attempt's verdict and shown below
            let _ = self.check(id, &answer);
        }
        let attempt = self.attempts.entry(id).or_default();
        match &attempt.verdict {
            Some(Ok(v)) if v.correct => {
                ui.colored_label(egui::Color32::LIGHT_GREEN, "correct");
            }
            Some(Ok(v)) => {
                crate::scenes::error_label(ui, format!("wrong: {}", v.wrong.join(", ")));
            }
            Some(Err(e)) => crate::scenes::error_label(ui, e),
            None => {}
        }
        ui.horizontal(|ui| {
            if ui.button("Hint").clicked() {
                attempt.hint = true;
            }
            let label = if attempt.stages == 0 {
                "Show the solution's first stage"
            } else {
                "Next stage"
            };
            if attempt.stages < e.stages.len() && ui.button(label).clicked() {
                attempt.stages += 1;
            }
        });
        if attempt.hint {
            ui.label(format!("Hint: {}", e.hint));
        }
        for s in e.stages.iter().take(attempt.stages) {
            ui.monospace(format!("{} = {}", s.name, s.value));
            if let Some(note) = s.note {
                ui.label(
                    egui::RichText::new(format!("  the script: {note}"))
                        .small()
                        .weak(),
                );
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// egui panics on a glyph no installed font has: every text the exercise mode shows (task,
    /// hint, parts, stages, notes, the verdicts' part names) is drawable with the app's fonts.
    #[test]
    fn every_exercise_text_has_its_glyphs() {
        let ctx = egui::Context::default();
        crate::fonts::install(&ctx);
        ctx.run_ui(egui::RawInput::default(), |_| {})
            .textures_delta
            .clear();
        let mut texts: Vec<String> = vec![
            "Exercises (0/1 solved) (solved) correct wrong: Hint: \
            Show the solution's first stage Next stage the script: Answer with numbers"
                .into(),
        ];
        for id in cgar_math::exercises::IDS {
            let e = exercise(id).unwrap();
            texts.extend([e.title.into(), e.task.into(), e.hint.into()]);
            texts.extend(e.parts.iter().map(|p| p.name.to_string()));
            for s in &e.stages {
                texts.extend([s.name.to_string(), s.value.clone()]);
                texts.extend(s.note.map(String::from));
            }
        }
        let missing: BTreeSet<char> = ctx.fonts_mut(|f| {
            let mut missing = BTreeSet::new();
            for family in [egui::FontFamily::Proportional, egui::FontFamily::Monospace] {
                let font = egui::FontId::new(14.0, family);
                for c in texts.iter().flat_map(|t| t.chars()) {
                    if !f.has_glyph(&font, c) {
                        missing.insert(c);
                    }
                }
            }
            missing
        });
        assert!(missing.is_empty(), "no glyph for {missing:?}");
    }

    #[test]
    fn a_right_answer_is_solved_and_survives_storage() {
        let mut m = ExerciseMode::default();
        assert!(!m.check("1.7", "1 2").unwrap().correct);
        assert_eq!(m.solved().count(), 0);
        // separated by spaces or semicolons, a negative number among them
        assert!(m.check("1.7", "-2; -1").unwrap().correct);
        assert!(m.check("1.4", "0").unwrap().correct);
        let stored = m.to_stored();
        assert_eq!(stored, "1.4,1.7");
        let mut back = ExerciseMode::default();
        back.restore(&format!("{stored},no-such, 9.9"));
        assert_eq!(back.solved().collect::<Vec<_>>(), ["1.4", "1.7"]);
        assert!(m.check("1.4", "zero").is_err());
    }
}
