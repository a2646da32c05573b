//! The cgar desktop app. Until the egui app lands it prints a tour of the crates and runs the
//! lecture's running camera example through the library, so `cargo run --release` shows what
//! the workspace can do today.

use cgar_math::camera::{Intrinsics, LectureCamera, LecturePipeline};
use cgar_math::glam::DVec3;
use cgar_math::transform::f64 as transform;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    println!("cgar — computer graphics for augmented reality\n");
    println!("  cgar-math    vectors, matrices, transforms, coordinate systems, camera pipelines,");
    println!("               geometry, curves, 2D tracking (Skript ch. 1-4, 7)");
    println!("  cgar-sim     particles, cloth, rigid bodies, skinning, IK (in progress)");
    println!("  cgar-render  wgpu renderer, headless on lavapipe (in progress)");
    println!("  cgar-app     this program; the egui desktop app is in progress\n");
    println!("The lecture's exercises: cargo run -q -p cgar-math --example lecture -- all\n");

    // Skript 3.2's running example, stage by stage.
    let world_from_object = transform::translation(DVec3::new(5.0, 3.0, 0.0))
        * transform::rotation_z((-45f64).to_radians());
    let camera = LectureCamera::look_at(
        DVec3::new(2.0, 3.0, 0.0),
        DVec3::new(5.0, 2.0, 0.0),
        DVec3::Z,
    )?;
    let pipeline = LecturePipeline::new(
        camera,
        1.0,
        Intrinsics::from_fovx(1024, 768, 60f64.to_radians())?,
    )?;
    let t = pipeline.trace(world_from_object, DVec3::new(-1.0, 1.0, 0.0))?;
    println!("Skript 3.2, p = (-1, 1, 0) through the lecture's camera pipeline:");
    println!("  object  {:?}", t.object.to_array());
    println!("  world   {:?}", t.world.to_array());
    println!("  camera  {:?}", t.camera.to_array());
    println!("  image   {:?}", t.image.to_array());
    println!("  pixel   {:?} (origin lower left)", t.pixel.to_array());
    Ok(())
}
