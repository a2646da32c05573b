// The README is the front page (on docs.rs too); its example runs as a doc test.
#![doc = include_str!("../README.md")]
//!
//! ## The crate in detail (Skript ch. 6 and 8)
//!
//! - [`integrator`]: explicit Euler exactly in the lecture's order, symplectic Euler, velocity
//!   Verlet and RK4 over one [`integrator::SecondOrderSystem`] trait (8.1.2, 8.1.3);
//! - [`accuracy`]: each integrator's error against a particle's closed form as Δt shrinks, and
//!   the observed order (8.1.3);
//! - [`particles`]: structure-of-arrays particle systems with emitters, forces, a life cycle
//!   and the fire preset (8.1, 8.1.1);
//! - [`cloth`]: mass-spring cloth with structural, shear and bend springs, explicit,
//!   symplectic and implicit (Baraff & Witkin) integration, collisions and strain limiting
//!   (8.1.4);
//! - [`rigid`]: 2D rigid bodies — inertia, torque, the state derivative (v, F/m, ω, τ/I) — and
//!   beyond the lecture a contact world with friction and restitution (8.2);
//! - [`deformable`]: deformable bodies (8.3) — the point-based elasticity of [MKN⁺04] the
//!   lecture names (phyxels) and meshless shape matching (Müller et al. 2005);
//! - [`anim`]: skeletons and forward kinematics, skinning by the lecture's rules, linear blend
//!   and dual quaternion skinning, glTF skins and clips, and inverse kinematics (ch. 6).
//!
//! State is plain data (slices of positions and velocities) that the renderer reads; the crate
//! knows nothing of GPUs. Every simulation is deterministic for equal inputs.
//!
//! ### Precision (the one rule)
//!
//! - **`f32` where the result is drawn every frame and errors do not accumulate past a
//!   frame's use**: particles and fire, deformables (phyxels and shape matching), skeletons,
//!   skinning and glTF clips — the renderer's type (glam's `Vec3`/`Mat4`), no conversion per
//!   vertex.
//! - **`f64` where a solve or a long integration needs it**: inverse kinematics (tolerances of
//!   1e-6 m over chains of 20 links, finite differences with h = 1e-7 would drown in `f32`
//!   rounding) and 2D rigid bodies (contacts resolved by iteration, stacks that must come to
//!   rest).
//! - **Generic over [`math::Real`] where both have a use**: the integrators and cloth
//!   (`Cloth<f32>` for the app, `Cloth<f64>` for the closed-form and convergence tests).
//!
//! Time steps and parameters come in the type of the state they act on; errors report their
//! values as `f64` whatever the type.

#![warn(missing_docs)]
// Index loops over parallel component arrays read more clearly than zips of six iterators.
#![allow(clippy::needless_range_loop)]

pub mod accuracy;
pub mod anim;
pub mod cloth;
pub mod deformable;
pub mod error;
pub mod integrator;
pub mod particles;
pub mod rigid;

pub use cgar_math as math;
pub use error::{Result, SimError};
