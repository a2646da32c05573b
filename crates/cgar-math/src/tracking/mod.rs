//! Tracking (Skript 3.3): estimating a camera's pose from a marker by minimising the
//! reprojection error.
//!
//! - [`marker2d`]: the lecture's own 2D marker model and exercise, its reprojection error, and
//!   two minimisers (the lecture's gradient descent and Gauss–Newton);
//! - [`pinhole`]: the 3D pinhole camera in the vision (OpenCV) frame, with conversions to the
//!   lecture's and the GPU's frames and a GPU projection matrix for exact synthetic renders;
//! - [`pnp`] and [`planar`]: perspective-n-point (DLT + Levenberg–Marquardt, homography + IPPE
//!   for planar targets and square markers), with OpenCV's `solvePnP` conventions;
//! - [`calibrate`](mod@calibrate): the intrinsics K (and radial distortion) from views of a planar target,
//!   Zhang's closed form refined by Levenberg–Marquardt; [`MarkerBoard`], a printed grid of
//!   markers as that target;
//! - [`smoothing`]: the 1€ filter against pose jitter;
//! - [`dictionary`]: square fiducial markers (an id in an N×N bit pattern inside a black
//!   border): cgar's own dictionary and OpenCV's ArUco and AprilTag 36h11 dictionaries; and
//!   [`detect_markers`], their detection in grey images with sub-pixel corners.
//!
//! Everything past the 2D model goes beyond the lecture.

mod board;
pub mod calibrate;
mod detect;
pub mod dictionary;
mod gray;
mod linalg;
pub mod marker2d;
pub mod pinhole;
pub mod planar;
pub mod pnp;
pub mod pose;
mod refine;
pub mod smoothing;
#[cfg(test)]
mod tests;

#[cfg(feature = "serde")]
pub use board::dictionary_name;
pub use board::{DictionaryName, MarkerBoard, MarkerBoardParams};
pub use calibrate::{
    Calibration, CalibrationParams, CalibrationView, calibrate, project_distorted,
};
pub use detect::{Detection, DetectorParams, detect_markers};
pub use dictionary::MarkerDictionary;
pub use gray::GrayImage;
pub use marker2d::{Intrinsics1d, MarkerCamera2d, Tracking2dParams, Tracking2dResult};
pub use pinhole::{GPU_FROM_VISION, LECTURE_FROM_VISION, Pinhole};
pub use planar::{
    PlanarPoses, homography, solve_planar, solve_square_marker, square_marker_points,
};
pub use pnp::{
    LmParams, PnpMethod, PnpSolution, refine_lm, reprojection_rms, solve_pnp, solve_pnp_dlt,
};
pub use pose::{Pose, rotation_angle, rotation_from_vector, rotation_vector};
pub use smoothing::{OneEuroFilter, OneEuroParams, PoseFilter};
