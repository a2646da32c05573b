//! # cgar — computer graphics for augmented reality
//!
//! The lecture *Einführung in die Computergrafik für Augmented Reality* as a Rust library:
//! every formula of the course, tested, and where the field has moved on, what it uses today.
//! This facade re-exports the workspace's crates:
//!
//! - [`math`] (`cgar-math`, always): vectors, matrices, homogeneous transforms, coordinate
//!   systems, the lecture's and the GPU's camera pipelines, geometry, curves, tracking (the 2D
//!   marker model, PnP, planar poses, square markers). Its crate docs state the conventions
//!   (right-handed, column vectors, column-major, radians, WebGPU depth 0..1) and
//!   [`math::lecture_notes`] the decisions where the printed lecture slips.
//! - [`sim`] (`cgar-sim`, feature **`sim`**, on by default): integrators, particles and fire,
//!   cloth, 2D rigid bodies with contacts, phyxel and shape-matching deformables; skeletons,
//!   skinning, glTF skins and clips, inverse kinematics.
//! - [`render`] (`cgar-render`, feature **`render`**, on by default): the wgpu renderer —
//!   Blinn-Phong meshes, textures, lines and billboards, a scene graph, OBJ/glTF loaders, BVH
//!   picking, the AR loop — on a GPU or, headless, on Mesa's lavapipe. It brings wgpu, and with
//!   it most of the dependency tree.
//! - [`gltf`] (`cgar-gltf`, feature **`gltf`**, on by default and always with `render`): one
//!   checked glTF 2.0 reader — a `.gltf`/`.glb` file
//!   into plain data (nodes, meshes, materials, images, skins, clips), every index and byte
//!   range checked before the gltf crate reads, so malformed files are errors, never panics.
//! - [`glam`]: the vector library all three speak, at the version they use.
//!
//! For the mathematics alone (nine crates, cgar's own included, instead of the renderer's
//! hundred), or with the simulation but neither glTF nor threads:
//!
//! ```toml
//! cgar = { version = "0.1", default-features = false }
//! cgar = { version = "0.1", default-features = false, features = ["sim"] }
//! ```
//!
//!
//! ```
//! use cgar::glam::{DMat4, DVec3};
//! use cgar::math::camera::{Intrinsics, LectureCamera, LecturePipeline};
//! // The running example of Skript 3.2.
//! let cam = LectureCamera::look_at(DVec3::new(2.0, 3.0, 0.0), DVec3::new(5.0, 2.0, 0.0), DVec3::Z)?;
//! let pipe = LecturePipeline::new(cam, 1.0, Intrinsics::from_fovx(1024, 768, 60f64.to_radians())?)?;
//! let trace = pipe.trace(DMat4::IDENTITY, DVec3::new(5.0, 2.0, 0.0))?;
//! assert!((trace.pixel.x - 512.0).abs() < 1e-9); // the reference point lands in the centre
//! # Ok::<(), cgar::math::MathError>(())
//! ```
//!
//! `examples/first_program.rs` (`cargo run --release --example first_program`) uses all three:
//! it traces the lecture camera, renders and picks a textured model headless, drops a cloth,
//! solves IK, runs a fire and estimates a pose by PnP.
//!
//! ## Features
#![doc = document_features::document_features!()]
#![warn(missing_docs)]

#[cfg(feature = "gltf")]
pub use cgar_gltf as gltf;
pub use cgar_math as math;
pub use cgar_math::glam;
#[cfg(feature = "render")]
pub use cgar_render as render;
#[cfg(feature = "sim")]
pub use cgar_sim as sim;

/// The READMEs' examples (the crate's and the repository's), run as doc tests so that they
/// stay true (they use every part, so only with the default features).
#[cfg(all(doctest, feature = "sim", feature = "render"))]
#[doc = include_str!("../crates/README-cgar.md")]
struct ReadmeDoctests;

#[cfg(all(doctest, feature = "sim", feature = "render"))]
#[doc = include_str!("../README.md")]
struct RepositoryReadmeDoctests;
