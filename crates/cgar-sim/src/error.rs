//! The one error type of `cgar-sim`.

use thiserror::Error;

/// Everything that can go wrong in `cgar-sim`.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SimError {
    /// A parameter outside its valid range (negative mass, zero time step, NaN stiffness …).
    #[error("invalid parameter {name} = {value}: {reason}")]
    InvalidParameter {
        /// The parameter's name.
        name: &'static str,
        /// Its value.
        value: f64,
        /// Why it is invalid.
        reason: &'static str,
    },
    /// Slices or counts that do not fit together.
    #[error("dimension mismatch: {what} needs {expected}, got {found}")]
    DimensionMismatch {
        /// What was being set up.
        what: &'static str,
        /// What it needs.
        expected: usize,
        /// What it got.
        found: usize,
    },
    /// The simulation blew up: a NaN or infinity appeared, or a speed ran past the limit. The
    /// state is left as it was before the failing step.
    #[error(
        "simulation unstable at t = {time} s: {reason}; try a smaller time step or the implicit integrator"
    )]
    Unstable {
        /// Simulated time at the start of the failing step.
        time: f64,
        /// What was detected.
        reason: String,
    },
    /// A glTF file that could not be read, breaks the specification, or lacks what skinning
    /// needs; the loader's own error is the [`source`](std::error::Error::source).
    #[cfg(feature = "gltf")]
    #[error("reading glTF: {0}")]
    Gltf(#[from] cgar_gltf::GltfError),
    /// A mathematical error from `cgar-math`.
    #[error(transparent)]
    Math(#[from] cgar_math::MathError),
}

/// Shorthand for `Result<T, SimError>`.
pub type Result<T, E = SimError> = std::result::Result<T, E>;

/// Joint angles: one per degree of freedom (`expected`), all finite (IK chains in f64 and
/// skeletons in f32 both check through here).
pub(crate) fn joint_angles(found: usize, expected: usize, all_finite: bool) -> Result<()> {
    if found != expected {
        return Err(SimError::DimensionMismatch {
            what: "joint angles",
            expected,
            found,
        });
    }
    if !all_finite {
        return Err(SimError::InvalidParameter {
            name: "joint angle",
            value: f64::NAN,
            reason: "must be finite",
        });
    }
    Ok(())
}

pub(crate) fn positive(name: &'static str, v: f64) -> Result<()> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(SimError::InvalidParameter {
            name,
            value: v,
            reason: "must be positive and finite",
        })
    }
}

pub(crate) fn non_negative(name: &'static str, v: f64) -> Result<()> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(SimError::InvalidParameter {
            name,
            value: v,
            reason: "must be non-negative and finite",
        })
    }
}

pub(crate) fn finite(name: &'static str, v: f64) -> Result<()> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(SimError::InvalidParameter {
            name,
            value: v,
            reason: "must be finite",
        })
    }
}
