//! # cgar-sim — simulation and animation for cgar (Skript ch. 8)
//!
//! - [`integrator`]: explicit Euler exactly in the lecture's order, symplectic Euler, velocity
//!   Verlet and RK4 over one [`integrator::SecondOrderSystem`] trait (8.1.2, 8.1.3);
//! - [`particles`]: structure-of-arrays particle systems with emitters, forces, a life cycle
//!   and the fire preset (8.1, 8.1.1);
//! - [`cloth`]: mass-spring cloth with structural, shear and bend springs, explicit,
//!   symplectic and implicit (Baraff & Witkin) integration, collisions and strain limiting
//!   (8.1.4);
//! - [`rigid`]: 2D rigid bodies — inertia, torque, the state derivative (v, F/m, ω, τ/I) — and
//!   beyond the lecture a contact world with friction and restitution (8.2);
//! - [`deformable`]: meshless shape matching (Müller et al. 2005) for deformable bodies (8.3);
//! - [`anim`]: skeletons and forward kinematics, skinning by the lecture's rules, linear blend
//!   and dual quaternion skinning, glTF skins and clips, and inverse kinematics (ch. 6).
//!
//! State is plain data (slices of positions and velocities) that the renderer reads; the crate
//! knows nothing of GPUs. Every simulation is deterministic for equal inputs.

#![warn(missing_docs)]
// Index loops over parallel component arrays read more clearly than zips of six iterators.
#![allow(clippy::needless_range_loop)]

pub mod anim;
pub mod cloth;
pub mod deformable;
pub mod error;
pub mod integrator;
pub mod particles;
pub mod rigid;

pub use cgar_math as math;
pub use error::{Result, SimError};

/// The README's examples, run as doc tests so that they stay true.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
