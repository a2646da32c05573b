//! Ordinary use of cgar-render: spot (textured, `assets/models/spot/`) framed, lit and
//! rendered headless into a PNG, then the pixel under the centre picked back to its triangle.
//!
//! ```text
//! cargo run --release -p cgar-render --example render_basics [-- OUT.png]
//! ```
//!
//! `CGAR_ASSETS` may point to another folder with the layout of `assets/models/`.

use std::error::Error;
use std::path::PathBuf;

use cgar_render::color::linear_from_srgb8;
use cgar_render::gpu::Gpu;
use cgar_render::loaders::load_model;
use cgar_render::math::camera::GpuPipeline;
use cgar_render::math::glam::{Vec2, Vec3};
use cgar_render::picking::PickScene;
use cgar_render::renderer::{PointLight, Renderer};
use cgar_render::scene::RenderScene;

/// Renders spot through its MTL, then picks a pixel.
#[derive(Debug, clap::Parser)]
#[command(name = "render_basics", version)]
struct Cli {
    /// The PNG to write [default: cgar-render-basics.png in the temporary folder].
    #[arg(value_name = "OUT.png")]
    out: Option<PathBuf>,
}

fn main() -> Result<(), Box<dyn Error>> {
    let models = std::env::var_os("CGAR_ASSETS").map_or_else(
        || PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../assets/models"),
        PathBuf::from,
    );
    let out = <Cli as clap::Parser>::parse()
        .out
        .unwrap_or_else(|| std::env::temp_dir().join("cgar-render-basics.png"));

    let meshes = load_model(models.join("spot/spot_textured.obj"))?; // OBJ + MTL + map_Kd
    let gpu = Gpu::new()?; // hardware first, then lavapipe; no adapter is an error saying why
    println!("adapter: {}", gpu.describe());
    let renderer = Renderer::with_samples(&gpu, 4)?; // 4× MSAA
    let mut scene = RenderScene::from_loaded(&gpu, &meshes)?;
    let camera = scene.framing_camera(40f32.to_radians())?;
    // a warm point light beside the camera, next to the default directional light
    scene.point_lights.push(PointLight {
        position: camera.eye + Vec3::new(1.0, 0.5, 0.0),
        color: Vec3::new(1.0, 0.8, 0.6),
        intensity: 2.0,
        range: 10.0,
    });
    let pipeline = GpuPipeline::new(&camera, 640, 480)?;
    let background = linear_from_srgb8([30, 30, 36]);
    let image = renderer.render(
        &gpu,
        &scene
            .frame(pipeline, &scene.draw_items())
            .with_background(background),
    )?;
    image.save(&out)?;
    println!("wrote {}", out.display());

    let pickable: Vec<_> = meshes
        .iter()
        .map(|m| (&m.mesh, m.world_from_object))
        .collect();
    let picker = PickScene::build(&pickable)?;
    match picker.pick(&pipeline, Vec2::new(320.5, 240.5))? {
        Some(hit) => println!(
            "the centre pixel shows triangle {} at {:.3?}",
            hit.triangle, hit.point
        ),
        None => println!("the centre pixel shows the background"),
    }
    Ok(())
}
