//! Renders any OBJ or glTF model with one light into a PNG, headless.
//!
//! ```text
//! cargo run --release -p cgar-render --example render -- --model FILE
//!     [--eye x,y,z] [--target x,y,z] [--up x,y,z] [--fovy-deg D] [--size WxH]
//!     [--background r,g,b (0–255)] --out out.png
//! ```
//!
//! The model is always drawn in its own coordinates (no re-centring or scaling). Without
//! `--eye`/`--target` the camera frames the model's bounds. The camera follows the GPU
//! convention of cgar-math: right-handed look-at, vertical field of view, perspective, pixel
//! (0, 0) at the top left — so anyone can reproduce where a vertex lands.

use std::error::Error;
use std::process::ExitCode;

use clap::Parser;

use cgar_math::camera::{GpuCamera, GpuPipeline};
use cgar_render::error::RenderError;
use cgar_render::gpu::Gpu;
use cgar_render::loaders::{bounds, load_model};
use cgar_render::renderer::{DirectionalLight, DrawItem, Frame, GpuMesh, Renderer, framing_camera};
use cgar_render::texture::{Filter, GpuTexture};
use glam::{Vec3, Vec4};

/// Renders any OBJ or glTF model with one light into a PNG, headless.
#[derive(Debug, Parser)]
#[command(name = "render", version)]
struct Cli {
    /// The model: .obj (with its .mtl), .gltf or .glb.
    #[arg(long, value_name = "FILE")]
    model: String,
    /// The PNG to write.
    #[arg(long, value_name = "OUT.png")]
    out: String,
    /// The eye point in model coordinates [default: framing the model's bounds].
    #[arg(long, value_name = "x,y,z", value_parser = parse_vec3, allow_hyphen_values = true)]
    eye: Option<Vec3>,
    /// The point looked at [default: the centre of the model's bounds].
    #[arg(long, value_name = "x,y,z", value_parser = parse_vec3, allow_hyphen_values = true)]
    target: Option<Vec3>,
    /// The up vector.
    #[arg(long, value_name = "x,y,z", default_value = "0,1,0", value_parser = parse_vec3, allow_hyphen_values = true)]
    up: Vec3,
    /// The vertical field of view in degrees, in (0, 180).
    #[arg(long, value_name = "D", default_value_t = 45.0, value_parser = parse_fovy)]
    fovy_deg: f32,
    /// The image size in pixels, each side 1..=8192.
    #[arg(long, value_name = "WxH", default_value = "800x600", value_parser = parse_size)]
    size: (u32, u32),
    /// The background colour, sRGB 0–255 per channel.
    #[arg(long, value_name = "r,g,b", default_value = "30,30,36", value_parser = parse_background)]
    background: Vec3,
}

fn parse_vec3(s: &str) -> Result<Vec3, String> {
    let v: Vec<f32> = s
        .split(',')
        .map(|x| x.trim().parse::<f32>())
        .collect::<Result<_, _>>()
        .map_err(|_| format!("expected three numbers x,y,z, got {s:?}"))?;
    match v[..] {
        [x, y, z] if v.iter().all(|c| c.is_finite()) => Ok(Vec3::new(x, y, z)),
        _ => Err(format!("expected three finite numbers x,y,z, got {s:?}")),
    }
}

fn parse_background(s: &str) -> Result<Vec3, String> {
    let c = parse_vec3(s)?;
    if c.cmpge(Vec3::ZERO).all() && c.cmple(Vec3::splat(255.0)).all() {
        Ok(c)
    } else {
        Err(format!("each channel must lie in 0..=255, got {s:?}"))
    }
}

fn parse_fovy(s: &str) -> Result<f32, String> {
    match s.parse::<f32>() {
        Ok(d) if d > 0.0 && d < 180.0 => Ok(d),
        _ => Err(format!("expected degrees in (0, 180), got {s:?}")),
    }
}

fn parse_size(v: &str) -> Result<(u32, u32), String> {
    let (w, h) = v
        .split_once(['x', 'X'])
        .ok_or_else(|| format!("expected WxH such as 800x600, got {v:?}"))?;
    let side = |s: &str| match s.parse::<u32>() {
        Ok(n) if (1..=8192).contains(&n) => Ok(n),
        _ => Err(format!(
            "each side must be a whole number in 1..=8192, got {s:?}"
        )),
    };
    Ok((side(w)?, side(h)?))
}

fn main() -> ExitCode {
    let cli = Cli::parse();
    match run(&cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run(cli: &Cli) -> Result<(), Box<dyn Error>> {
    let (model, out, size) = (&cli.model, &cli.out, cli.size);
    let (up, fovy_deg, background) = (cli.up, cli.fovy_deg, cli.background);
    let meshes = load_model(model).map_err(|e| match e {
        RenderError::Load { problem, .. } => format!("cannot load {model}: {problem}"),
        RenderError::Obj { source, .. } => format!("cannot load {model}: {source}"),
        RenderError::Gltf(e) => format!("cannot load {e}"),
        other => format!("cannot load {model}: {other}"),
    })?;
    let b = bounds(&meshes).ok_or("the model has no vertices")?;
    let fovy = fovy_deg.to_radians();
    let framed = framing_camera(&b, fovy);
    let (center, radius) = (b.center(), (b.extent().length() * 0.5).max(1e-6));
    let target = cli.target.unwrap_or(framed.target);
    let eye = cli.eye.unwrap_or(framed.eye);
    let distance = (eye - center).length();
    let camera = GpuCamera {
        eye,
        target,
        up,
        fovy,
        near: ((distance - radius) * 0.5).max(radius * 1e-3),
        far: distance + 2.0 * radius,
    };
    let pipe = GpuPipeline::new(&camera, size.0, size.1)?;
    let gpu = Gpu::new()?;
    eprintln!("rendering {model} on {}", gpu.describe());
    let renderer = Renderer::new(&gpu)?;
    let uploaded: Vec<GpuMesh> = meshes
        .iter()
        .map(|m| GpuMesh::upload(&gpu, &m.mesh))
        .collect::<Result<_, _>>()?;
    let textures: Vec<Option<GpuTexture>> = meshes
        .iter()
        .map(|m| {
            m.texture
                .as_ref()
                .map(|t| GpuTexture::upload(&gpu, t))
                .transpose()
        })
        .collect::<Result<_, _>>()?;
    let items: Vec<DrawItem<'_>> = meshes
        .iter()
        .zip(&uploaded)
        .zip(&textures)
        .map(|((m, g), t)| DrawItem {
            mesh: g,
            world_from_object: m.world_from_object,
            material: m.material,
            texture: t.as_ref().map(|t| (t, Filter::Trilinear)),
        })
        .collect();
    let bg = background / 255.0;
    let bg = Vec4::new(
        cgar_render::color::linear_from_srgb(bg.x),
        cgar_render::color::linear_from_srgb(bg.y),
        cgar_render::color::linear_from_srgb(bg.z),
        1.0,
    );
    // one light from over the viewer's shoulder
    let light = DirectionalLight {
        direction: (target - eye).normalize() + Vec3::new(0.3, -0.8, 0.0),
        ..Default::default()
    };
    let image = renderer.render(
        &gpu,
        &Frame::new(pipe)
            .with_light(light)
            .with_background(bg)
            .with_items(&items),
    )?;
    image
        .save(out)
        .map_err(|e| format!("cannot write {out}: {e}"))?;
    println!("wrote {out} ({}×{})", size.0, size.1);
    Ok(())
}
