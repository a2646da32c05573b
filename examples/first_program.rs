//! A first program with all of cgar: the lecture's camera traced stage by stage, a textured
//! model rendered and picked headless, a cloth dropped, an IK chain solved, a fire run and a
//! camera pose estimated by PnP.
//!
//! ```text
//! cargo run --release --example first_program [-- OUT.png]
//! ```
//!
//! It renders `assets/models/spot/spot_textured.obj` (or `$CGAR_ASSETS/spot/…`) into `OUT.png`
//! (default: `spot.png` in the system's temporary folder). Without a GPU it uses lavapipe
//! (`apt-get install mesa-vulkan-drivers libvulkan1`); without either, the rendering step says so
//! and the rest still runs.

use std::error::Error;
use std::path::PathBuf;

use cgar::glam::{DMat4, DVec2, DVec3, Vec2, Vec3};
use cgar::math::camera::{GpuPipeline, Intrinsics, LectureCamera, LecturePipeline};
use cgar::math::tracking::{Pinhole, PnpMethod, Pose, rotation_from_vector, solve_pnp};
use cgar::render::color::linear_from_srgb8;
use cgar::render::gpu::Gpu;
use cgar::render::loaders::load_model;
use cgar::render::picking::PickScene;
use cgar::render::renderer::Renderer;
use cgar::render::scene::RenderScene;
use cgar::sim::anim::ik::{Chain, ChainAxes, DampedLeastSquaresParams, damped_least_squares};
use cgar::sim::cloth::Cloth;
use cgar::sim::particles::ParticleSystem;

/// A first program on all of cgar.
#[derive(Debug, clap::Parser)]
#[command(name = "first_program", version)]
struct Cli {
    /// Where to write the render [default: spot.png in the temporary folder].
    #[arg(value_name = "OUT.png")]
    out: Option<PathBuf>,
}

fn main() -> Result<(), Box<dyn Error>> {
    lecture_camera()?;
    render_and_pick()?;
    cloth()?;
    inverse_kinematics()?;
    fire()?;
    pose()?;
    Ok(())
}

/// Skript 3.2's running example: eye (2, 3, 0) looking at (5, 2, 0), z up, 60° across 1024 px.
fn lecture_camera() -> Result<(), Box<dyn Error>> {
    let camera = LectureCamera::look_at(
        DVec3::new(2.0, 3.0, 0.0),
        DVec3::new(5.0, 2.0, 0.0),
        DVec3::Z,
    )?;
    let intrinsics = Intrinsics::from_fovx(1024, 768, 60f64.to_radians())?;
    let pipeline = LecturePipeline::new(camera, 1.0, intrinsics)?;
    let t = pipeline.trace(DMat4::IDENTITY, DVec3::new(5.0, 2.0, 1.0))?;
    println!(
        "lecture camera: (5, 2, 1) is {:.3?} in camera coordinates,",
        t.camera
    );
    println!(
        "  {:.3?} on the image plane, pixel {:.1?} (lower-left origin); the GPU camera puts it at {:.1?}",
        t.image, t.pixel, t.gpu_pixel
    );
    Ok(())
}

fn assets() -> PathBuf {
    std::env::var_os("CGAR_ASSETS").map_or_else(
        || PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("assets/models"),
        PathBuf::from,
    )
}

/// Spot, textured, framed and lit, to a PNG; then which triangle the centre pixel sees.
fn render_and_pick() -> Result<(), Box<dyn Error>> {
    let meshes = load_model(assets().join("spot/spot_textured.obj"))?;
    let gpu = match Gpu::new() {
        Ok(gpu) => gpu,
        Err(e) => {
            println!("render: skipped, {e}");
            return Ok(());
        }
    };
    let renderer = Renderer::new(&gpu)?;
    let scene = RenderScene::from_loaded(&gpu, &meshes)?;
    let camera = scene.framing_camera(40f32.to_radians())?;
    let pipeline = GpuPipeline::new(&camera, 640, 480)?;
    let background = linear_from_srgb8([30, 30, 36]);
    let image = renderer.render(
        &gpu,
        &scene
            .frame(pipeline, &scene.draw_items())
            .with_background(background),
    )?;
    let out = <Cli as clap::Parser>::parse()
        .out
        .unwrap_or_else(|| std::env::temp_dir().join("spot.png"));
    image.save(&out)?;
    println!("render: spot on {} → {}", gpu.describe(), out.display());

    let pickable: Vec<_> = meshes
        .iter()
        .map(|m| (&m.mesh, m.world_from_object))
        .collect();
    let picker = PickScene::build(&pickable)?;
    match picker.pick(&pipeline, Vec2::new(320.5, 240.5))? {
        Some(hit) => println!(
            "pick: the centre pixel sees triangle {} of mesh {} at {:.3?}, {:.3} m from the near plane",
            hit.triangle, hit.mesh, hit.point, hit.distance
        ),
        None => println!("pick: the centre pixel sees the background"),
    }
    Ok(())
}

/// A 32² cloth pinned at two corners, 2 s at 1 ms steps.
fn cloth() -> Result<(), Box<dyn Error>> {
    let mut cloth = Cloth::<f32>::grid(32, 32)
        .spacing(0.03)
        .pin_top_corners()
        .build()?;
    for _ in 0..2000 {
        cloth.step(1e-3)?;
    }
    let corner = cloth.position(0, 31); // row 0 is pinned, row 31 hangs free
    println!(
        "cloth: after 2 s the free corner hangs at y = {:.3} m",
        corner[1]
    );
    Ok(())
}

/// Damped least squares on a 6-link chain.
fn inverse_kinematics() -> Result<(), Box<dyn Error>> {
    let chain = Chain::uniform(6, ChainAxes::Spatial)?;
    let target = DVec3::new(0.4, 0.5, 0.3);
    let r = damped_least_squares(
        &chain,
        target,
        &[0.0; 6],
        &DampedLeastSquaresParams::default(),
    )?;
    println!(
        "ik: target {target:?} {} after {} iterations, {:.1e} m away",
        if r.reached { "reached" } else { "not reached" },
        r.iterations,
        r.residual
    );
    Ok(())
}

/// The fire preset for one second.
fn fire() -> Result<(), Box<dyn Error>> {
    let mut flame = ParticleSystem::fire(Vec3::ZERO)?;
    for _ in 0..60 {
        flame.step(1.0 / 60.0)?;
    }
    let top = flame
        .particles
        .positions
        .iter()
        .map(|p| p.y)
        .fold(0.0, f32::max);
    println!(
        "fire: {} particles alive after 1 s, the highest at {top:.2} m",
        flame.particles.len()
    );
    Ok(())
}

/// A 10 cm square marker seen from 50 cm: its pose from its four corners' pixels.
fn pose() -> Result<(), Box<dyn Error>> {
    let k = Pinhole::new(800.0, 800.0, 320.0, 240.0)?;
    let truth = Pose {
        rotation: rotation_from_vector(DVec3::new(0.3, -0.2, 0.1))?,
        translation: DVec3::new(0.02, -0.01, 0.5),
    };
    let corners = [(-0.05, 0.05), (0.05, 0.05), (0.05, -0.05), (-0.05, -0.05)]
        .map(|(x, y)| DVec3::new(x, y, 0.0));
    let pixels: Vec<DVec2> = corners
        .iter()
        .map(|p| k.project(truth.transform_point(*p)))
        .collect::<Result<_, _>>()?;
    let sol = solve_pnp(&k, &corners, &pixels, PnpMethod::Planar)?;
    println!(
        "pnp: marker at {:.4?} m (true {:?}), reprojection {:.1e} px",
        sol.pose.translation, truth.translation, sol.reprojection_rms
    );
    Ok(())
}
