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

use cgar_math::camera::{GpuCamera, GpuPipeline};
use cgar_render::gpu::Gpu;
use cgar_render::loaders::{bounds, load_model};
use cgar_render::renderer::{DirectionalLight, DrawItem, Frame, GpuMesh, Renderer, framing_camera};
use cgar_render::texture::{Filter, GpuTexture};
use glam::{Vec3, Vec4};

fn parse_vec3(s: &str) -> Result<Vec3, Box<dyn Error>> {
    let v: Vec<f32> = s
        .split(',')
        .map(|x| x.trim().parse::<f32>())
        .collect::<Result<_, _>>()?;
    match v[..] {
        [x, y, z] if v.iter().all(|c| c.is_finite()) => Ok(Vec3::new(x, y, z)),
        _ => Err(format!("expected three numbers x,y,z, got {s:?}").into()),
    }
}

fn srgb_to_linear(c: f32) -> f32 {
    if c <= 0.04045 {
        c / 12.92
    } else {
        ((c + 0.055) / 1.055).powf(2.4)
    }
}

fn main() -> Result<(), Box<dyn Error>> {
    let mut args = std::env::args().skip(1);
    let (mut model, mut out) = (None, None);
    let (mut eye, mut target, mut up) = (None, None, Vec3::Y);
    let (mut fovy_deg, mut size, mut background) =
        (45.0f32, (800u32, 600u32), Vec3::new(30.0, 30.0, 36.0));
    while let Some(flag) = args.next() {
        let mut value = || args.next().ok_or_else(|| format!("{flag} needs a value"));
        match flag.as_str() {
            "--model" => model = Some(value()?),
            "--out" => out = Some(value()?),
            "--eye" => eye = Some(parse_vec3(&value()?)?),
            "--target" => target = Some(parse_vec3(&value()?)?),
            "--up" => up = parse_vec3(&value()?)?,
            "--fovy-deg" => fovy_deg = value()?.parse()?,
            "--size" => {
                let v = value()?;
                let (w, h) = v
                    .split_once(['x', 'X'])
                    .ok_or_else(|| format!("--size wants WxH, got {v:?}"))?;
                size = (w.parse()?, h.parse()?);
            }
            "--background" => background = parse_vec3(&value()?)?,
            "-h" | "--help" => {
                println!(
                    "usage: render --model FILE [--eye x,y,z] [--target x,y,z] [--up x,y,z] [--fovy-deg D] [--size WxH] [--background r,g,b] --out out.png"
                );
                return Ok(());
            }
            other => return Err(format!("unknown flag {other:?} (try --help)").into()),
        }
    }
    let model = model.ok_or("--model FILE is required")?;
    let out = out.ok_or("--out out.png is required")?;
    let meshes = load_model(&model)?;
    let b = bounds(&meshes).ok_or("the model has no vertices")?;
    let fovy = fovy_deg.to_radians();
    if !(fovy > 0.0 && fovy < core::f32::consts::PI) {
        return Err(format!("--fovy-deg must lie in (0, 180), got {fovy_deg}").into());
    }
    let framed = framing_camera(&b, fovy);
    let (center, radius) = (b.center(), (b.extent().length() * 0.5).max(1e-6));
    let target = target.unwrap_or(framed.target);
    let eye = eye.unwrap_or(framed.eye);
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
        srgb_to_linear(bg.x),
        srgb_to_linear(bg.y),
        srgb_to_linear(bg.z),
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
    image.save(&out)?;
    println!("wrote {out} ({}×{})", size.0, size.1);
    Ok(())
}
