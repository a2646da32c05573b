//! The one error type of `cgar-math`.

use thiserror::Error;

/// Everything that can go wrong in `cgar-math`.
///
/// Every fallible function returns `Result<_, MathError>`; nothing in this crate panics on bad
/// input and nothing returns NaN silently.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum MathError {
    /// A vector whose length is zero (or too small to divide by) where a direction is needed.
    #[error("zero-length vector: {what} has length {length:e}, too small to normalise")]
    ZeroLength {
        /// Which input was degenerate.
        what: &'static str,
        /// The length that was found.
        length: f64,
    },
    /// A NaN or infinite input.
    #[error("non-finite input: {what} contains NaN or infinity")]
    NonFinite {
        /// Which input was not finite.
        what: &'static str,
    },
    /// A matrix that is singular or too close to singular to invert.
    #[error(
        "singular matrix: determinant {determinant:e} is zero relative to its entries (scale {scale:e})"
    )]
    Singular {
        /// The determinant (or the pivot that vanished).
        determinant: f64,
        /// The magnitude it was compared against.
        scale: f64,
    },
    /// Matrix or vector dimensions that do not fit the operation.
    #[error("dimension mismatch: {operation} needs {expected}, got {found}")]
    DimensionMismatch {
        /// The operation attempted.
        operation: &'static str,
        /// What the operation needs.
        expected: String,
        /// What it was given.
        found: String,
    },
    /// A camera that defines no frame: eye = reference, up parallel to the view direction, or
    /// bad intrinsics.
    #[error("degenerate camera: {0}")]
    DegenerateCamera(&'static str),
    /// A homogeneous point with w = 0 (a point at infinity) where a Cartesian point is needed.
    #[error("point at infinity: homogeneous w = {w:e} cannot be divided by")]
    PointAtInfinity {
        /// The w component found.
        w: f64,
    },
    /// A point at or behind the camera's image plane, which central projection cannot map.
    #[error("point behind the camera: depth {depth} along the view direction is not positive")]
    BehindCamera {
        /// The depth of the point in camera coordinates.
        depth: f64,
    },
    /// Two lines (or a line and a plane) that are parallel and do not meet.
    #[error("parallel: {0} do not intersect")]
    Parallel(&'static str),
    /// Two lines (or a line and a plane) that coincide: infinitely many intersections.
    #[error("coincident: {0} overlap, the intersection is not a single point")]
    Coincident(&'static str),
    /// Points that define nothing: collinear points for a plane, equal points for a line.
    #[error("degenerate geometry: {0}")]
    Degenerate(&'static str),
    /// Fewer inputs than a method needs (e.g. PnP points).
    #[error("too few points for {method}: needs at least {needed}, got {found}")]
    TooFewPoints {
        /// The method that was asked for.
        method: &'static str,
        /// How many it needs.
        needed: usize,
        /// How many it was given.
        found: usize,
    },
    /// An iterative method that did not reach its tolerance within its iteration budget.
    #[error("{method} did not converge in {iterations} iterations (final value {value:e})")]
    NotConverged {
        /// The method.
        method: &'static str,
        /// The iterations it ran.
        iterations: usize,
        /// The last value of its objective.
        value: f64,
    },
    /// A parameter outside its valid range.
    #[error("invalid parameter {name} = {value}: {reason}")]
    InvalidParameter {
        /// The parameter's name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// Why it is invalid.
        reason: &'static str,
    },
    /// A name (of a dictionary, a preset, …) that is not one of the known ones.
    #[error("unknown {what} \"{name}\"; known: {known}")]
    UnknownName {
        /// What kind of name it was.
        what: &'static str,
        /// The name given.
        name: String,
        /// The names that are known, comma-separated.
        known: &'static str,
    },
}

/// Shorthand for `Result<T, MathError>`.
pub type Result<T, E = MathError> = std::result::Result<T, E>;
