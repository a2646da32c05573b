//! Draws a small scene with nothing but cgar-math: a scene graph, the GPU camera pipeline and
//! the batch projection, plotted into a PNG on the CPU. It made the README's picture:
//!
//! ```text
//! cargo run -q -p cgar-math --example wireframe -- assets/screenshot.png
//! ```
//!
//! The scene: the world axes, a ground grid, a cube turned by a scene-graph node, a second cube
//! as its child, a Catmull-Rom curve and a cubic Bézier curve with their control polygons.

use std::error::Error;

use cgar_math::camera::{GpuCamera, GpuPipeline, PixelProjection};
use cgar_math::curves::{Bezier, CatmullRom};
use cgar_math::glam::{Mat4, Vec3};
use cgar_math::scene_graph::SceneGraph;
use cgar_math::transform;
use image::{Rgb, RgbImage};

const W: u32 = 800;
const H: u32 = 450;

/// Splats points sampled densely along a 3D polyline (sampling in 3D keeps the perspective
/// correct and needs no clipping: samples behind the camera are skipped).
fn draw_polyline(
    img: &mut RgbImage,
    proj: &PixelProjection,
    pts: &[Vec3],
    colour: [u8; 3],
) -> Result<(), Box<dyn Error>> {
    let mut samples = Vec::new();
    for seg in pts.windows(2) {
        let n = 400;
        for i in 0..=n {
            samples.push(seg[0].lerp(seg[1], i as f32 / n as f32));
        }
    }
    let mut out = vec![Vec3::ZERO; samples.len()];
    proj.project_slice(&samples, &mut out)?;
    for p in out.iter().filter(|p| p.is_finite()) {
        let (x, y) = (p.x.floor(), p.y.floor());
        for (dx, dy) in [(0.0, 0.0), (1.0, 0.0), (0.0, 1.0), (1.0, 1.0)] {
            let (px, py) = (x + dx, y + dy);
            if px >= 0.0 && py >= 0.0 && px < W as f32 && py < H as f32 {
                img.put_pixel(px as u32, py as u32, Rgb(colour));
            }
        }
    }
    Ok(())
}

fn cube_edges() -> Vec<[Vec3; 2]> {
    let c = |i: u32| {
        Vec3::new(
            (i & 1) as f32 - 0.5,
            ((i >> 1) & 1) as f32 - 0.5,
            ((i >> 2) & 1) as f32 - 0.5,
        )
    };
    let mut edges = Vec::new();
    for i in 0..8u32 {
        for bit in [1, 2, 4] {
            if i & bit == 0 {
                edges.push([c(i), c(i | bit)]);
            }
        }
    }
    edges
}

/// Draws the README's wireframe picture with cgar-math alone.
#[derive(Debug, clap::Parser)]
#[command(name = "wireframe", version)]
struct Cli {
    /// The PNG to write.
    #[arg(value_name = "OUT.png", default_value = "wireframe.png")]
    out: String,
}

fn main() -> Result<(), Box<dyn Error>> {
    let out_path = <Cli as clap::Parser>::parse().out;
    let mut img = RgbImage::from_pixel(W, H, Rgb([24, 26, 32]));
    let camera = GpuCamera {
        eye: Vec3::new(3.2, 2.4, 4.2),
        target: Vec3::new(0.2, 0.4, 0.0),
        fovy: 50f32.to_radians(),
        ..GpuCamera::default()
    };
    let gpu = GpuPipeline::new(&camera, W, H)?;
    let world = PixelProjection::gpu(&gpu, Mat4::IDENTITY);

    // ground grid
    for i in -4..=4 {
        let t = i as f32 * 0.5;
        draw_polyline(
            &mut img,
            &world,
            &[Vec3::new(t, 0.0, -2.0), Vec3::new(t, 0.0, 2.0)],
            [58, 62, 74],
        )?;
        draw_polyline(
            &mut img,
            &world,
            &[Vec3::new(-2.0, 0.0, t), Vec3::new(2.0, 0.0, t)],
            [58, 62, 74],
        )?;
    }
    // world axes: x red, y green, z blue
    for (axis, colour) in [
        (Vec3::X, [230, 80, 70]),
        (Vec3::Y, [90, 210, 100]),
        (Vec3::Z, [80, 140, 240]),
    ] {
        draw_polyline(&mut img, &world, &[Vec3::ZERO, axis * 1.5], colour)?;
    }

    // a scene graph: a turned cube and a smaller child cube on top of it
    let mut graph = SceneGraph::<Mat4>::new();
    let root = graph.add_root(
        "cube",
        transform::translation(Vec3::new(0.0, 0.5, 0.0))
            * transform::rotation_y(35f32.to_radians()),
    );
    let child = graph.add_child(
        root,
        "child",
        transform::translation(Vec3::new(0.0, 0.8, 0.0))
            * transform::rotation_z(20f32.to_radians())
            * transform::scaling(Vec3::splat(0.5)),
    )?;
    for (node, colour) in [(root, [240, 200, 90]), (child, [220, 120, 220])] {
        let proj = PixelProjection::gpu(&gpu, graph.world_from_node(node)?);
        for e in cube_edges() {
            draw_polyline(&mut img, &proj, &e, colour)?;
        }
    }

    // curves on the ground: Catmull-Rom through points, Bézier from a control polygon
    let through = vec![
        Vec3::new(-1.8, 0.02, 1.6),
        Vec3::new(-1.0, 0.02, 0.8),
        Vec3::new(-1.4, 0.02, -0.4),
        Vec3::new(-0.4, 0.02, -1.5),
        Vec3::new(1.2, 0.02, -1.4),
    ];
    let cr = CatmullRom::new(through.clone())?;
    let samples: Vec<Vec3> = (0..=200)
        .map(|i| cr.eval(cr.max_parameter() * i as f32 / 200.0))
        .collect::<Result<_, _>>()?;
    draw_polyline(&mut img, &world, &samples, [100, 220, 230])?;
    for p in &through {
        draw_polyline(
            &mut img,
            &world,
            &[*p - Vec3::X * 0.05, *p + Vec3::X * 0.05],
            [255, 255, 255],
        )?;
    }
    let control = vec![
        Vec3::new(0.8, 0.02, 1.8),
        Vec3::new(2.0, 1.2, 1.6),
        Vec3::new(1.8, 1.4, 0.2),
        Vec3::new(1.7, 0.02, -0.8),
    ];
    draw_polyline(&mut img, &world, &control, [110, 110, 130])?;
    let bez = Bezier::new(control)?;
    let samples: Vec<Vec3> = (0..=200)
        .map(|i| bez.eval(i as f32 / 200.0))
        .collect::<Result<_, _>>()?;
    draw_polyline(&mut img, &world, &samples, [250, 150, 60])?;

    img.save(&out_path)?;
    println!("wrote {out_path} ({W}×{H})");
    Ok(())
}
