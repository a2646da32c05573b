//! # cgar-sim — simulation and animation for cgar
//!
//! This crate will hold the lecture's chapters 6 and 8: particles and integrators, cloth
//! springs, 2D rigid bodies, deformable bodies, skeletons, skinning and inverse kinematics.
//! State is plain data (slices of positions and velocities) that the renderer reads; the crate
//! knows nothing of GPUs.
//!
//! It is not implemented yet: today it only re-exports the mathematics it builds on, so the
//! workspace and the facade crate have their final shape.

#![warn(missing_docs)]

pub use cgar_math as math;
