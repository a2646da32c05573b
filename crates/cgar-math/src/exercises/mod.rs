//! The lecture's exercises as tasks with one answer key each, and the checker of a student's
//! answers (the app's exercise mode and `cargo run -p cgar-math --example lecture -- check`).
//!
//! Every Übung of the script and its worked examples (Lotta `2.0`, Beispiel 1 `B3.1`, the
//! running camera example `B3.2`, the tracking exercise `T3.3`) is an [`Exercise`]: the task in
//! this project's words with its given values, the [`Part`]s it asks for in order, a hint and
//! the worked solution stage by stage. The answer key is computed through this crate's own
//! functions from the task's inputs (with the decisions of [`crate::lecture_notes`]), never
//! written down as a literal.
//!
//! An answer is a list of plain numbers in the order the parts ask for them (a negative number
//! is a number, `2/3` a fraction; an angle may carry `deg`, `°` or `rad`). A number is right
//! when it is within [`TOLERANCE`] of the key, so answers rounded to three decimals pass; a part
//! accepts every answer the task allows (see [`Accepts`]).
//!
//! ```
//! use cgar_math::exercises::check;
//!
//! // Übung 1.7: any non-zero vector perpendicular to (−1, 2)
//! assert!(check("1.7", &["4", "2"])?.correct);
//! let verdict = check("1.7", &["0", "0"])?;
//! assert_eq!(verdict.wrong, ["perpendicular vector"]);
//! # Ok::<(), cgar_math::exercises::ExerciseError>(())
//! ```

mod key;
#[cfg(test)]
mod tests;

use thiserror::Error;

use crate::MathError;

pub use key::{IDS, exercise};

/// How far a typed number may be from the key: half a unit in the third decimal (answers
/// rounded to three decimals pass), and a little more for the rounding of the key itself.
pub const TOLERANCE: f64 = 5e-4 + 1e-9;

/// Why an answer could not be checked.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ExerciseError {
    /// No exercise has this id.
    #[error("no exercise {id:?}; the ids are {}", IDS.join(", "))]
    UnknownExercise {
        /// The id asked for.
        id: String,
    },
    /// A token of the answer is not a number.
    #[error("{token:?} is not a number (write e.g. -1.5, 2/3, or 90deg / 1.571rad for an angle)")]
    NotANumber {
        /// The token as typed.
        token: String,
    },
    /// A unit was typed where the part is not an angle.
    #[error("{token:?} has a unit, but {part} is not an angle")]
    UnitNotAllowed {
        /// The token as typed.
        token: String,
        /// The part it was typed for.
        part: &'static str,
    },
    /// Computing the answer key failed (a bug in this crate, not in the answer).
    #[error("the answer key could not be computed")]
    Key(#[from] MathError),
}

/// What a part accepts besides its key's numbers.
#[derive(Debug, Clone)]
pub enum Accepts {
    /// The key's numbers, each within [`TOLERANCE`].
    Value,
    /// The key or its negative (the task leaves the sign open).
    EitherSign,
    /// Any non-zero multiple of the key (a direction, a perpendicular vector).
    NonZeroMultiple,
    /// An angle, the key in degrees; typed as a bare number (degrees), or with `deg`, `°` or
    /// `rad`, compared in the unit typed.
    Angle,
    /// The key, or another reading of an ambiguous task (each the key's length).
    OrReadings(Vec<Vec<f64>>),
    /// A whole set of numbers checked by the task's own rule (a basis with given properties).
    Rule(fn(&[f64]) -> bool),
}

/// One thing an exercise asks for: its name, how many numbers, the key and what else passes.
#[derive(Debug, Clone)]
pub struct Part {
    /// The name the verdict uses ("A·B", "distance").
    pub name: &'static str,
    /// The key, row by row for a matrix; its length is how many numbers the part takes.
    pub key: Vec<f64>,
    /// What else the part accepts.
    pub accepts: Accepts,
}

impl Part {
    /// A part whose answer is exactly its key's numbers.
    pub fn value(name: &'static str, key: impl Into<Vec<f64>>) -> Self {
        Self {
            name,
            key: key.into(),
            accepts: Accepts::Value,
        }
    }

    /// A part with another acceptance rule.
    pub fn accepting(name: &'static str, key: impl Into<Vec<f64>>, accepts: Accepts) -> Self {
        Self {
            name,
            key: key.into(),
            accepts,
        }
    }

    /// Whether `typed` answers the part (`typed.len() == self.key.len()`).
    fn accepts(&self, typed: &[Typed]) -> bool {
        let values: Vec<f64> = typed.iter().map(|t| t.value).collect();
        let near = |a: &[f64], b: &[f64]| {
            a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() <= TOLERANCE)
        };
        match &self.accepts {
            Accepts::Value => near(&values, &self.key),
            Accepts::EitherSign => {
                let minus: Vec<f64> = self.key.iter().map(|k| -k).collect();
                near(&values, &self.key) || near(&values, &minus)
            }
            Accepts::NonZeroMultiple => is_multiple(&values, &self.key),
            Accepts::Angle => typed.iter().zip(&self.key).all(|(t, deg)| match t.unit {
                Some(AngleUnit::Radians) => (t.value - deg.to_radians()).abs() <= TOLERANCE,
                _ => (t.value - deg).abs() <= TOLERANCE,
            }),
            Accepts::OrReadings(others) => {
                near(&values, &self.key) || others.iter().any(|r| near(&values, r))
            }
            Accepts::Rule(rule) => values.len() == self.key.len() && rule(&values),
        }
    }
}

/// Whether `a` is a non-zero multiple of `key`: its distance from the line through `key` is
/// within the tolerance of a rounded answer, and it is not (within that) zero.
fn is_multiple(a: &[f64], key: &[f64]) -> bool {
    let norm = |v: &[f64]| v.iter().map(|x| x * x).sum::<f64>().sqrt();
    let (la, lk) = (norm(a), norm(key));
    if a.len() != key.len() || la <= TOLERANCE * (a.len() as f64).sqrt() || lk == 0.0 {
        return false;
    }
    let along: f64 = a.iter().zip(key).map(|(x, k)| x * k).sum::<f64>() / lk;
    let off = (la * la - along * along).max(0.0).sqrt();
    off <= TOLERANCE * (a.len() as f64).sqrt()
}

/// One stage of the worked solution: what it computes and its numbers, with the script's slip
/// where the stage meets one.
#[derive(Debug, Clone, PartialEq)]
pub struct Stage {
    /// What the stage computes ("normalise v").
    pub name: &'static str,
    /// Its result, formatted.
    pub value: String,
    /// The decision of [`crate::lecture_notes`] the stage meets, if any.
    pub note: Option<&'static str>,
}

impl Stage {
    /// A stage and its result.
    pub fn new(name: &'static str, value: impl Into<String>) -> Self {
        Self {
            name,
            value: value.into(),
            note: None,
        }
    }

    /// The script's slip at this stage.
    pub fn noting(mut self, note: &'static str) -> Self {
        self.note = Some(note);
        self
    }
}

/// An exercise: the task, what it asks, a hint and the worked solution.
#[derive(Debug, Clone)]
pub struct Exercise {
    /// The id, as the `lecture` example names it (`1.1`, `B3.2`, `T3.3`).
    pub id: &'static str,
    /// The heading ("Übung 1.6", "Beispiel 1").
    pub title: &'static str,
    /// The task in this project's words, with its given values.
    pub task: &'static str,
    /// A hint that does not give the answer away.
    pub hint: &'static str,
    /// What it asks for, in order.
    pub parts: Vec<Part>,
    /// The worked solution, stage by stage.
    pub stages: Vec<Stage>,
}

/// The verdict on an answer.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Verdict {
    /// The exercise's id.
    pub exercise: String,
    /// Whether every part is right.
    pub correct: bool,
    /// The names of the parts that are wrong or missing (and a line for numbers beyond the
    /// last part).
    pub wrong: Vec<String>,
}

impl Exercise {
    /// How many numbers the answer has: the sum over the parts.
    pub fn numbers(&self) -> usize {
        self.parts.iter().map(|p| p.key.len()).sum()
    }

    /// Checks `answer`, one token per number, in the parts' order.
    pub fn check<S: AsRef<str>>(&self, answer: &[S]) -> Result<Verdict, ExerciseError> {
        let mut wrong = Vec::new();
        let mut at = 0;
        for part in &self.parts {
            let n = part.key.len();
            let Some(tokens) = answer.get(at..at + n) else {
                wrong.push(format!("{} (missing)", part.name));
                at = answer.len();
                continue;
            };
            let typed = tokens
                .iter()
                .map(|t| parse(t.as_ref(), part))
                .collect::<Result<Vec<_>, _>>()?;
            if !part.accepts(&typed) {
                wrong.push(part.name.to_string());
            }
            at += n;
        }
        if answer.len() > self.numbers() {
            let extra = answer.len() - self.numbers();
            wrong.push(format!(
                "{extra} more number{} than the {} asked for",
                if extra == 1 { "" } else { "s" },
                self.numbers()
            ));
        }
        Ok(Verdict {
            exercise: self.id.to_string(),
            correct: wrong.is_empty(),
            wrong,
        })
    }
}

/// Checks `answer` (one token per number) against exercise `id`.
pub fn check<S: AsRef<str>>(id: &str, answer: &[S]) -> Result<Verdict, ExerciseError> {
    exercise(id)?.check(answer)
}

#[derive(Debug, Clone, Copy, PartialEq)]
enum AngleUnit {
    Degrees,
    Radians,
}

/// A typed number and the angle unit typed with it.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Typed {
    value: f64,
    unit: Option<AngleUnit>,
}

/// Reads one token: a number or a fraction, with an angle unit where `part` is an angle.
fn parse(token: &str, part: &Part) -> Result<Typed, ExerciseError> {
    let t = token.trim().replace('−', "-");
    let (number, unit) = if let Some(n) = t.strip_suffix("rad") {
        (n, Some(AngleUnit::Radians))
    } else if let Some(n) = t.strip_suffix("deg").or_else(|| t.strip_suffix('°')) {
        (n, Some(AngleUnit::Degrees))
    } else {
        (t.as_str(), None)
    };
    if unit.is_some() && !matches!(part.accepts, Accepts::Angle) {
        return Err(ExerciseError::UnitNotAllowed {
            token: token.to_string(),
            part: part.name,
        });
    }
    let not_a_number = || ExerciseError::NotANumber {
        token: token.to_string(),
    };
    let number = number.trim();
    let value = match number.split_once('/') {
        Some((a, b)) => {
            let (a, b): (f64, f64) = (
                a.trim().parse().map_err(|_| not_a_number())?,
                b.trim().parse().map_err(|_| not_a_number())?,
            );
            a / b
        }
        None => number.parse().map_err(|_| not_a_number())?,
    };
    if !value.is_finite() {
        return Err(not_a_number());
    }
    Ok(Typed { value, unit })
}
