//! Skeletal animation (Skript 6): bone trees and forward kinematics ([`skeleton`]), skinning
//! by the lecture's rules, linear blend and dual quaternions ([`skinning`]), and inverse
//! kinematics by the lecture's gradient descent, CCD, FABRIK and damped least squares
//! ([`ik`]).

#[cfg(feature = "gltf")]
pub mod gltf;
pub mod ik;
pub mod skeleton;
pub mod skinning;
