//! Tests of the renderer (lavapipe in CI).

use super::*;
use crate::golden::{Tolerance, check};
use crate::gpu::gpu_or_skip;
use crate::overlay::{Billboard, LineVertex, PointBlend};
use cgar_math::camera::GpuCamera;

fn cube_scene(gpu: &Gpu, width: u32, height: u32) -> (RgbaImage, GpuPipeline, Mat4) {
    let renderer = Renderer::new(gpu).unwrap();
    let cube = GpuMesh::upload(gpu, &Mesh::cube(0.5)).unwrap();
    let camera = GpuCamera {
        eye: Vec3::new(1.6, 1.2, 2.2),
        target: Vec3::ZERO,
        fovy: 45f32.to_radians(),
        ..Default::default()
    };
    let pipe = GpuPipeline::new(&camera, width, height).unwrap();
    let model = Mat4::from_rotation_y(0.3);
    let item = DrawItem {
        mesh: &cube,
        world_from_object: model,
        material: Material {
            base_color: Vec4::new(0.9, 0.45, 0.2, 1.0),
            ..Default::default()
        },
        texture: None,
    };
    let img = renderer
        .render(
            gpu,
            &Frame::new(pipe)
                .with_light(DirectionalLight::default())
                .with_background(Vec4::new(0.02, 0.02, 0.03, 1.0))
                .with_items(&[item]),
        )
        .unwrap();
    (img, pipe, model)
}

/// The lit cube against its golden image. Tolerance: lavapipe and hardware rasterisers
/// agree on interior pixels to a few 8-bit steps (float precision of pow/normalize) but
/// may differ on edge pixels by coverage rules, which the 99th percentile absorbs.
#[test]
fn lit_cube_matches_its_golden_image() {
    let Some(gpu) = gpu_or_skip("lit_cube_matches_its_golden_image") else {
        return;
    };
    eprintln!("rendering on {}", gpu.describe());
    let (img, _, _) = cube_scene(&gpu, 256, 256);
    let c = check("lit-cube", &img, Tolerance::default()).unwrap_or_else(|e| panic!("{e}"));
    eprintln!("lit-cube: {c:?}");
}

/// The renderer and cgar-math agree on where things land: the silhouette's bounding box
/// is the bounding box of the projected corners, within a pixel.
#[test]
fn silhouette_matches_the_math_pipeline() {
    let Some(gpu) = gpu_or_skip("silhouette_matches_the_math_pipeline") else {
        return;
    };
    let (w, h) = (200, 150);
    let (img, pipe, model) = cube_scene(&gpu, w, h);
    let (mut lo, mut hi) = (glam::Vec2::splat(f32::MAX), glam::Vec2::splat(f32::MIN));
    for p in &Mesh::cube(0.5).positions {
        let px = pipe.project(model.transform_point3(*p)).unwrap().pixel;
        lo = lo.min(px);
        hi = hi.max(px);
    }
    let (mut rlo, mut rhi) = ((u32::MAX, u32::MAX), (0u32, 0u32));
    for (x, y, p) in img.enumerate_pixels() {
        if p.0[0] > 40 {
            rlo = (rlo.0.min(x), rlo.1.min(y));
            rhi = (rhi.0.max(x), rhi.1.max(y));
        }
    }
    // pixel (i, j) covers [i, i+1) × [j, j+1): covered pixels span floor(lo) .. ceil(hi) − 1
    assert!(
        (rlo.0 as f32 - lo.x.floor()).abs() <= 1.0 && (rlo.1 as f32 - lo.y.floor()).abs() <= 1.0,
        "{rlo:?} vs {lo}"
    );
    assert!(
        (rhi.0 as f32 - (hi.x.ceil() - 1.0)).abs() <= 1.0
            && (rhi.1 as f32 - (hi.y.ceil() - 1.0)).abs() <= 1.0,
        "{rhi:?} vs {hi}"
    );
}

/// Axes as lines and a ring of billboards, alpha and additive, against golden images
/// (same tolerance as the lit cube). Rewriting the overlay every frame does not reallocate.
#[test]
fn lines_and_points_match_their_golden_images() {
    let Some(gpu) = gpu_or_skip("lines_and_points_match_their_golden_images") else {
        return;
    };
    let renderer = Renderer::new(&gpu).unwrap();
    let camera = GpuCamera {
        eye: Vec3::new(1.5, 1.2, 2.5),
        target: Vec3::ZERO,
        fovy: 50f32.to_radians(),
        ..Default::default()
    };
    let pipe = GpuPipeline::new(&camera, 192, 144).unwrap();
    let mut lines = Vec::new();
    for (axis, color) in [
        (Vec3::X, [1.0, 0.1, 0.1, 1.0]),
        (Vec3::Y, [0.1, 1.0, 0.1, 1.0]),
        (Vec3::Z, [0.2, 0.4, 1.0, 1.0]),
    ] {
        lines.push(LineVertex {
            position: [0.0; 3],
            color,
        });
        lines.push(LineVertex {
            position: axis.to_array(),
            color,
        });
    }
    let points: Vec<Billboard> = (0..24)
        .map(|i| {
            let a = i as f32 / 24.0 * core::f32::consts::TAU;
            Billboard {
                center: [0.8 * a.cos(), 0.3, 0.8 * a.sin()],
                size: 0.18,
                color: [1.0, 0.5 + 0.02 * i as f32, 0.1, 0.7],
            }
        })
        .collect();
    for (blend, golden) in [
        (PointBlend::Alpha, "points-alpha"),
        (PointBlend::Additive, "points-additive"),
    ] {
        let img = renderer
            .render(
                &gpu,
                &Frame::new(pipe)
                    .with_light(DirectionalLight::default())
                    .with_background(Vec4::new(0.02, 0.02, 0.03, 1.0))
                    .with_overlay(Overlay {
                        lines: &lines,
                        points: &points,
                        blend,
                    }),
            )
            .unwrap();
        check(golden, &img, Tolerance::default()).unwrap_or_else(|e| panic!("{e}"));
    }
    // the second frame reused the buffers of the first
    assert_eq!(renderer.overlay_reallocations(), (1, 1));
    // the projected origin is where the three axes meet: a line pixel
    let img = renderer
        .render(
            &gpu,
            &Frame::new(pipe)
                .with_light(DirectionalLight::default())
                .with_background(Vec4::ZERO)
                .with_overlay(Overlay {
                    lines: &lines,
                    points: &[],
                    blend: PointBlend::Alpha,
                }),
        )
        .unwrap();
    let o = pipe.project(Vec3::X * 0.5).unwrap().pixel;
    let px = img.get_pixel(o.x as u32, o.y as u32).0;
    assert!(
        px[0] > 150,
        "the x axis is drawn where cgar-math projects it: {px:?}"
    );
}

/// Many sprites of one premultiplied colour (c·α, α) stacked on one spot: "over" blending
/// converges to c itself, (1 − (1 − α)ⁿ)·c = c for n = 64, α = ½, while additive blending
/// saturates to white — why the fire is drawn premultiplied. Expectation: the closed form,
/// encoded to 8-bit sRGB by cgar-render's own `color::srgb_from_linear` (checked elsewhere against
/// the sRGB standard), ±3 levels.
#[test]
fn premultiplied_sprites_converge_to_their_colour_additive_ones_to_white() {
    let Some(gpu) =
        gpu_or_skip("premultiplied_sprites_converge_to_their_colour_additive_ones_to_white")
    else {
        return;
    };
    let renderer = Renderer::new(&gpu).unwrap();
    let camera = GpuCamera {
        eye: Vec3::new(0.0, 0.0, 3.0),
        target: Vec3::ZERO,
        fovy: 40f32.to_radians(),
        ..Default::default()
    };
    let pipe = GpuPipeline::new(&camera, 64, 64).unwrap();
    let c = [0.9f32, 0.3, 0.05];
    let a = 0.5;
    let stack = |premultiplied: bool| -> Vec<Billboard> {
        let color = if premultiplied {
            [c[0] * a, c[1] * a, c[2] * a, a]
        } else {
            [c[0], c[1], c[2], a]
        };
        vec![
            Billboard {
                center: [0.0; 3],
                size: 1.0,
                color,
            };
            64
        ]
    };
    let draw = |blend, points: &[Billboard]| {
        renderer
            .render(
                &gpu,
                &Frame::new(pipe)
                    .with_background(Vec4::new(0.0, 0.0, 0.0, 1.0))
                    .with_overlay(Overlay {
                        lines: &[],
                        points,
                        blend,
                    }),
            )
            .unwrap()
    };
    let pre = draw(PointBlend::Premultiplied, &stack(true));
    let add = draw(PointBlend::Additive, &stack(false));
    let centre = |img: &RgbaImage| img.get_pixel(32, 32).0;
    let want = c.map(|x| (crate::color::srgb_from_linear(x) * 255.0).round() as i32);
    let got = centre(&pre);
    for k in 0..3 {
        assert!(
            (got[k] as i32 - want[k]).abs() <= 3,
            "premultiplied: {got:?}, expected the colour itself {want:?}"
        );
    }
    let white = centre(&add);
    assert!(
        white[0] == 255 && white[1] == 255,
        "additive saturates: {white:?}"
    );
    // a single premultiplied sprite over black is its own premultiplied colour
    let one = draw(PointBlend::Premultiplied, &stack(true)[..1]);
    let want1 = c.map(|x| (crate::color::srgb_from_linear(x * a) * 255.0).round() as i32);
    let got1 = centre(&one);
    for k in 0..3 {
        assert!(
            (got1[k] as i32 - want1[k]).abs() <= 3,
            "{got1:?} vs {want1:?}"
        );
    }
}

/// A checkerboard plane receding to the horizon under each filter: nearest and bilinear
/// alias in the distance (moiré), trilinear fades to grey. Same tolerance as the lit cube.
#[test]
fn textured_plane_under_each_filter_matches_its_golden_image() {
    use crate::texture::{Filter, GpuTexture};
    let Some(gpu) = gpu_or_skip("textured_plane_under_each_filter_matches_its_golden_image") else {
        return;
    };
    let renderer = Renderer::new(&gpu).unwrap();
    let checker = image::RgbaImage::from_fn(64, 64, |x, y| {
        if (x / 8 + y / 8) % 2 == 0 {
            image::Rgba([240, 240, 240, 255])
        } else {
            image::Rgba([20, 20, 20, 255])
        }
    });
    let texture = GpuTexture::upload(&gpu, &checker).unwrap();
    assert_eq!(texture.mip_levels, 7);
    let plane = GpuMesh::upload(&gpu, &Mesh::plane(8.0, 1, 12.0).unwrap()).unwrap();
    let camera = GpuCamera {
        eye: Vec3::new(0.0, 0.35, 3.9),
        target: Vec3::new(0.0, 0.0, -2.0),
        fovy: 50f32.to_radians(),
        ..Default::default()
    };
    let pipe = GpuPipeline::new(&camera, 192, 128).unwrap();
    let light = DirectionalLight {
        direction: Vec3::NEG_Y,
        ambient: 1.0,
        ..Default::default()
    };
    let mut images = Vec::new();
    for (filter, golden) in [
        (Filter::Nearest, "plane-nearest"),
        (Filter::Bilinear, "plane-bilinear"),
        (Filter::Trilinear, "plane-trilinear"),
    ] {
        let item = DrawItem {
            mesh: &plane,
            world_from_object: Mat4::IDENTITY,
            material: Material {
                base_color: Vec4::ONE,
                specular: 0.0,
                ..Default::default()
            },
            texture: Some((&texture, filter)),
        };
        let img = renderer
            .render(
                &gpu,
                &Frame::new(pipe)
                    .with_light(light)
                    .with_background(Vec4::new(0.3, 0.5, 0.8, 1.0))
                    .with_items(&[item]),
            )
            .unwrap();
        check(golden, &img, Tolerance::default()).unwrap_or_else(|e| panic!("{e}"));
        images.push(img);
    }
    // far away (the rows just below the horizon) trilinear is smoother than nearest:
    // less contrast between neighbouring pixels
    let roughness = |img: &RgbaImage| -> f64 {
        let y0 = (0..img.height())
            .find(|&y| img.get_pixel(96, y).0[2] < 150)
            .unwrap_or(40);
        let mut s = 0.0;
        for y in y0..y0 + 8 {
            for x in 1..img.width() {
                s += (img.get_pixel(x, y).0[0] as f64 - img.get_pixel(x - 1, y).0[0] as f64).abs();
            }
        }
        s
    };
    assert!(
        roughness(&images[2]) < 0.5 * roughness(&images[0]),
        "{} vs {}",
        roughness(&images[2]),
        roughness(&images[0])
    );
    // at grazing angles trilinear filtering blurs the distant checker towards grey (the mip
    // level follows the footprint's long axis); anisotropic filtering keeps its contrast: the
    // spread of the red channel over the distant rows is larger
    let item = DrawItem {
        mesh: &plane,
        world_from_object: Mat4::IDENTITY,
        material: Material {
            base_color: Vec4::ONE,
            specular: 0.0,
            ..Default::default()
        },
        texture: Some((&texture, Filter::Anisotropic)),
    };
    let aniso = renderer
        .render(
            &gpu,
            &Frame::new(pipe)
                .with_light(light)
                .with_background(Vec4::new(0.3, 0.5, 0.8, 1.0))
                .with_items(&[item]),
        )
        .unwrap();
    check("plane-anisotropic", &aniso, Tolerance::default()).unwrap_or_else(|e| panic!("{e}"));
    // the horizon: the first row where the (aliasing) nearest image leaves the sky colour
    let sky = images[0].get_pixel(96, 0).0;
    let horizon = (0..images[0].height())
        .find(|&y| images[0].get_pixel(96, y).0 != sky)
        .unwrap_or(40);
    // the mean over the 16 rows below it of each row's spread of the red channel: how much of
    // the checker's contrast survives in the distance
    let contrast = |img: &RgbaImage| -> f64 {
        let rows = horizon..horizon + 16;
        let n = rows.len() as f64;
        rows.map(|y| {
            let v: Vec<f64> = (0..img.width())
                .map(|x| img.get_pixel(x, y).0[0] as f64)
                .collect();
            let mean = v.iter().sum::<f64>() / v.len() as f64;
            (v.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / v.len() as f64).sqrt()
        })
        .sum::<f64>()
            / n
    };
    let (tri, ani, near) = (contrast(&images[2]), contrast(&aniso), contrast(&images[0]));
    assert!(
        ani > 2.0 * tri && ani < 0.5 * near,
        "distant contrast: anisotropic {ani:.1}, trilinear {tri:.1}, nearest (aliased) {near:.1}"
    );
}

/// 4× MSAA smooths edges: more distinct grey levels along the silhouette than without.
/// (Not a golden image: lavapipe's multisampling is not reliable enough for one.)
#[test]
fn msaa_smooths_edges() {
    let Some(gpu) = gpu_or_skip("msaa_smooths_edges") else {
        return;
    };
    let (plain, _, _) = cube_scene(&gpu, 96, 96);
    let msaa_renderer = Renderer::with_samples(&gpu, 4).unwrap();
    let cube = GpuMesh::upload(&gpu, &Mesh::cube(0.5)).unwrap();
    let camera = GpuCamera {
        eye: Vec3::new(1.6, 1.2, 2.2),
        target: Vec3::ZERO,
        fovy: 45f32.to_radians(),
        ..Default::default()
    };
    let pipe = GpuPipeline::new(&camera, 96, 96).unwrap();
    let item = DrawItem {
        mesh: &cube,
        world_from_object: Mat4::from_rotation_y(0.3),
        material: Material {
            base_color: Vec4::new(0.9, 0.45, 0.2, 1.0),
            ..Default::default()
        },
        texture: None,
    };
    let msaa = msaa_renderer
        .render(
            &gpu,
            &Frame::new(pipe)
                .with_light(DirectionalLight::default())
                .with_background(Vec4::new(0.02, 0.02, 0.03, 1.0))
                .with_items(&[item]),
        )
        .unwrap();
    let levels = |img: &RgbaImage| {
        img.pixels()
            .map(|p| p.0[0])
            .collect::<std::collections::BTreeSet<_>>()
            .len()
    };
    assert!(
        levels(&msaa) > levels(&plain),
        "{} vs {}",
        levels(&msaa),
        levels(&plain)
    );
    assert!(Renderer::with_samples(&gpu, 3).is_err());
}

#[test]
fn odd_sizes_zero_sizes_and_empty_scenes() {
    let Some(gpu) = gpu_or_skip("odd_sizes_zero_sizes_and_empty_scenes") else {
        return;
    };
    // 67 × 33: rows of 268 bytes are padded to 512 in the readback buffer
    let (img, _, _) = cube_scene(&gpu, 67, 33);
    assert_eq!(img.dimensions(), (67, 33));
    assert!(img.pixels().any(|p| p.0[0] > 100), "the cube is visible");
    let renderer = Renderer::new(&gpu).unwrap();
    let pipe = GpuPipeline::new(&GpuCamera::default(), 16, 8).unwrap();
    let empty = renderer
        .render(
            &gpu,
            &Frame::new(pipe)
                .with_light(DirectionalLight::default())
                .with_background(Vec4::new(1.0, 0.0, 0.0, 1.0)),
        )
        .unwrap();
    assert!(empty.pixels().all(|p| p.0 == [255, 0, 0, 255]));
    let mut zero = pipe;
    zero.width = 0;
    assert!(matches!(
        renderer.render(
            &gpu,
            &Frame::new(zero)
                .with_light(DirectionalLight::default())
                .with_background(Vec4::ONE)
        ),
        Err(RenderError::TargetSize { .. })
    ));
    assert!(GpuMesh::upload(&gpu, &Mesh::default()).is_err());
}

/// One renderer, one set of GPU meshes, many target sizes in a row (a window being resized):
/// every size renders, and going back to a size gives the same image bit for bit.
#[test]
fn resizing_the_target_between_frames() {
    let Some(gpu) = gpu_or_skip("resizing_the_target_between_frames") else {
        return;
    };
    let renderer = Renderer::new(&gpu).unwrap();
    let cube = GpuMesh::upload(&gpu, &Mesh::cube(0.5)).unwrap();
    let camera = GpuCamera {
        eye: Vec3::new(1.6, 1.2, 2.2),
        target: Vec3::ZERO,
        ..Default::default()
    };
    let item = DrawItem {
        mesh: &cube,
        world_from_object: Mat4::IDENTITY,
        material: Material::default(),
        texture: None,
    };
    let frame = |w: u32, h: u32| {
        let pipe = GpuPipeline::new(&camera, w, h).unwrap();
        renderer
            .render(
                &gpu,
                &Frame::new(pipe)
                    .with_light(DirectionalLight::default())
                    .with_background(Vec4::ZERO)
                    .with_items(&[item]),
            )
            .unwrap()
    };
    let first = frame(64, 48);
    for (w, h) in [(300, 200), (17, 13), (1, 1), (640, 64)] {
        let img = frame(w, h);
        assert_eq!(img.dimensions(), (w, h));
    }
    assert_eq!(frame(64, 48), first);
}

/// The surface path: a renderer built for a window's BGRA format draws into a texture view
/// the caller owns (as a surface texture would be) through the same pass as the offscreen
/// path; read back, it is the offscreen RGBA image with red and blue swapped.
#[test]
fn render_into_a_bgra_view_matches_the_offscreen_image() {
    let Some(gpu) = gpu_or_skip("render_into_a_bgra_view_matches_the_offscreen_image") else {
        return;
    };
    let rgba = Renderer::new(&gpu).unwrap();
    let bgra = Renderer::with_format(&gpu, wgpu::TextureFormat::Bgra8UnormSrgb, 1).unwrap();
    assert_eq!(bgra.format(), wgpu::TextureFormat::Bgra8UnormSrgb);
    let cube = GpuMesh::upload(&gpu, &Mesh::cube(0.5)).unwrap();
    let camera = GpuCamera {
        eye: Vec3::new(1.6, 1.2, 2.2),
        target: Vec3::ZERO,
        ..Default::default()
    };
    let pipe = GpuPipeline::new(&camera, 96, 72).unwrap();
    let item = DrawItem {
        mesh: &cube,
        world_from_object: Mat4::IDENTITY,
        material: Material {
            base_color: Vec4::new(0.9, 0.3, 0.1, 1.0),
            ..Default::default()
        },
        texture: None,
    };
    let lights = Lights {
        directional: DirectionalLight::default(),
        points: &[],
    };
    let bg = Vec4::new(0.1, 0.2, 0.6, 1.0);
    let expected = rgba
        .render(
            &gpu,
            &Frame::new(pipe)
                .with_lights(lights)
                .with_background(bg)
                .with_items(&[item]),
        )
        .unwrap();
    let target = target_96x72(&gpu, wgpu::TextureFormat::Bgra8UnormSrgb);
    let view = target.create_view(&Default::default());
    bgra.render_into(
        &gpu,
        &view,
        &Frame::new(pipe)
            .with_lights(lights)
            .with_background(bg)
            .with_items(&[item]),
    )
    .unwrap();
    let encoder = gpu.device.create_command_encoder(&Default::default());
    let mut got = read_back(&gpu, encoder, &target, 96, 72).unwrap();
    for p in got.pixels_mut() {
        p.0.swap(0, 2);
    }
    assert_eq!(got, expected);
    // the BGRA renderer's own offscreen path swaps back to RGBA
    let own = bgra
        .render(
            &gpu,
            &Frame::new(pipe)
                .with_lights(lights)
                .with_background(bg)
                .with_items(&[item]),
        )
        .unwrap();
    assert_eq!(own, expected);
    assert!(Renderer::with_format(&gpu, wgpu::TextureFormat::Rgba16Float, 1).is_err());

    // a plain Rgba8Unorm target (WebGL2, which has no sRGB views of such a texture): the
    // shaders encode sRGB themselves, so its bytes match the sRGB target's to rounding
    let unorm = Renderer::with_format(&gpu, wgpu::TextureFormat::Rgba8Unorm, 1).unwrap();
    let plain = target_96x72(&gpu, wgpu::TextureFormat::Rgba8Unorm);
    unorm
        .render_into(
            &gpu,
            &plain.create_view(&Default::default()),
            &Frame::new(pipe)
                .with_lights(lights)
                .with_background(bg)
                .with_items(&[item]),
        )
        .unwrap();
    let encoder = gpu.device.create_command_encoder(&Default::default());
    let got = read_back(&gpu, encoder, &plain, 96, 72).unwrap();
    let worst = got
        .pixels()
        .zip(expected.pixels())
        .flat_map(|(a, b)| (0..4).map(move |c| a.0[c].abs_diff(b.0[c])))
        .max()
        .unwrap_or(0);
    assert!(worst <= 1, "largest channel difference {worst}");
    // the background is encoded too: the corner is sRGB(0.1, 0.2, 0.6), not the raw values
    assert_eq!(got.get_pixel(0, 0).0[..3], expected.get_pixel(0, 0).0[..3]);
    assert!(got.get_pixel(0, 0).0[2] > 190);
}

/// Upload and update share one check: bad meshes are errors, never a wgpu panic.
#[test]
fn gpu_mesh_upload_and_update_reject_inconsistent_meshes() {
    let Some(gpu) = gpu_or_skip("gpu_mesh_upload_and_update_reject_inconsistent_meshes") else {
        return;
    };
    let cube = Mesh::cube(0.5);
    let g = GpuMesh::upload(&gpu, &cube).unwrap();
    let mut m = cube.clone();
    m.normals.clear();
    assert!(g.update(&gpu, &m).is_ok(), "empty normals are computed");
    m.normals = vec![Vec3::Y; 3];
    assert!(g.update(&gpu, &m).is_err() && GpuMesh::upload(&gpu, &m).is_err());
    let mut m = cube.clone();
    m.indices[0] = 999;
    assert!(g.update(&gpu, &m).is_err() && GpuMesh::upload(&gpu, &m).is_err());
    let mut m = cube.clone();
    m.positions[0].x = f32::NAN;
    assert!(g.update(&gpu, &m).is_err() && GpuMesh::upload(&gpu, &m).is_err());
    let mut m = cube.clone();
    m.positions.pop();
    assert!(g.update(&gpu, &m).is_err());
}

/// A 96×72 render target of `format` that can be read back: a stand-in for a window's
/// surface or for the texture a browser's view draws into.
fn target_96x72(gpu: &Gpu, format: wgpu::TextureFormat) -> wgpu::Texture {
    gpu.device.create_texture(&wgpu::TextureDescriptor {
        label: Some("a view stand-in"),
        size: wgpu::Extent3d {
            width: 96,
            height: 72,
            depth_or_array_layers: 1,
        },
        mip_level_count: 1,
        sample_count: 1,
        dimension: wgpu::TextureDimension::D2,
        format,
        usage: wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
        view_formats: &[],
    })
}

/// Everything the app draws fits WebGL2, the browser's fallback: on a device created with
/// wgpu's WebGL2 limits (`Limits::downlevel_webgl2_defaults`, textures as large as the
/// adapter's), a textured lit mesh, lines and both billboard blends render into the plain
/// Rgba8Unorm target the browser's view uses, with and without MSAA, and come out as on the
/// full device (to rounding of the blend on encoded values).
#[test]
fn a_frame_fits_webgl2_limits() {
    use crate::texture::{Filter, GpuTexture};
    let Some(full) = gpu_or_skip("a_frame_fits_webgl2_limits") else {
        return;
    };
    let limits = wgpu::Limits::downlevel_webgl2_defaults().using_resolution(full.adapter.limits());
    let (device, queue) =
        pollster::block_on(full.adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("cgar webgl2 limits"),
            required_limits: limits,
            ..Default::default()
        }))
        .unwrap();
    let small = Gpu::from_parts(full.adapter.clone(), device, queue);
    let draw = |gpu: &Gpu, samples: u32| {
        let renderer =
            Renderer::with_format(gpu, wgpu::TextureFormat::Rgba8Unorm, samples).unwrap();
        let checker = RgbaImage::from_fn(64, 64, |x, y| {
            if (x / 8 + y / 8) % 2 == 0 {
                image::Rgba([230, 230, 230, 255])
            } else {
                image::Rgba([30, 30, 30, 255])
            }
        });
        let texture = GpuTexture::upload(gpu, &checker).unwrap();
        let plane = GpuMesh::upload(gpu, &Mesh::plane(3.0, 2, 4.0).unwrap()).unwrap();
        let camera = GpuCamera {
            eye: Vec3::new(1.5, 1.2, 2.5),
            target: Vec3::ZERO,
            ..Default::default()
        };
        let pipe = GpuPipeline::new(&camera, 128, 96).unwrap();
        let lines = [
            LineVertex {
                position: [0.0; 3],
                color: [1.0, 0.2, 0.2, 1.0],
            },
            LineVertex {
                position: [1.0, 0.5, 0.0],
                color: [1.0, 0.2, 0.2, 1.0],
            },
        ];
        let points: Vec<Billboard> = (0..8)
            .map(|i| Billboard {
                center: [0.2 * i as f32 - 0.7, 0.4, 0.0],
                size: 0.2,
                color: [1.0, 0.6, 0.1, 0.6],
            })
            .collect();
        let item = DrawItem {
            mesh: &plane,
            world_from_object: Mat4::IDENTITY,
            material: Material::default(),
            texture: Some((&texture, Filter::Trilinear)),
        };
        [PointBlend::Alpha, PointBlend::Additive].map(|blend| {
            renderer
                .render_pending(
                    gpu,
                    &Frame::new(pipe)
                        .with_light(DirectionalLight::default())
                        .with_items(&[item])
                        .with_overlay(Overlay {
                            lines: &lines,
                            points: &points,
                            blend,
                        }),
                )
                .unwrap()
                .wait(gpu)
                .unwrap()
        })
    };
    for samples in [1, 4] {
        let (a, b) = (draw(&small, samples), draw(&full, samples));
        for (x, y) in a.iter().zip(&b) {
            assert_eq!(x, y, "{samples}×: the limits change nothing drawn");
        }
        assert!(a[0] != a[1], "the two blends differ");
    }
}

/// One renderer, frames that change what each item binds and holds (the uniform slots are kept
/// across frames and rewritten): a frame drawn again after others is the same image byte for
/// byte as a fresh renderer draws it; a changed colour, a texture, one item more or fewer show.
#[test]
fn frames_after_other_frames_draw_as_a_fresh_renderer_does() {
    let Some(gpu) = gpu_or_skip("frames_after_other_frames_draw_as_a_fresh_renderer_does") else {
        return;
    };
    let cube = GpuMesh::upload(&gpu, &Mesh::cube(0.5)).unwrap();
    let checker = RgbaImage::from_fn(8, 8, |x, y| {
        image::Rgba(if (x + y) % 2 == 0 {
            [250, 250, 250, 255]
        } else {
            [20, 60, 200, 255]
        })
    });
    let texture = GpuTexture::upload(&gpu, &checker).unwrap();
    let camera = GpuCamera {
        eye: Vec3::new(1.6, 1.2, 2.2),
        ..Default::default()
    };
    let pipe = GpuPipeline::new(&camera, 96, 72).unwrap();
    let item = |x: f32, color: Vec4, textured: bool| DrawItem {
        mesh: &cube,
        world_from_object: Mat4::from_translation(Vec3::new(x, 0.0, 0.0)),
        material: Material {
            base_color: color,
            ..Material::default()
        },
        texture: textured.then_some((&texture, Filter::Nearest)),
    };
    let red = Vec4::new(0.9, 0.2, 0.1, 1.0);
    let blue = Vec4::new(0.1, 0.3, 0.9, 1.0);
    let frames: [Vec<DrawItem<'_>>; 4] = [
        vec![item(-0.4, red, false), item(0.5, blue, true)],
        vec![item(-0.4, blue, true)],
        vec![
            item(-0.4, red, true),
            item(0.5, blue, false),
            item(0.0, red, false),
        ],
        vec![],
    ];
    let draw = |r: &Renderer, items: &[DrawItem<'_>]| {
        r.render(&gpu, &Frame::new(pipe).with_items(items)).unwrap()
    };
    let fresh: Vec<RgbaImage> = frames
        .iter()
        .map(|f| draw(&Renderer::new(&gpu).unwrap(), f))
        .collect();
    let shared = Renderer::new(&gpu).unwrap();
    for round in 0..2 {
        for (i, f) in frames.iter().enumerate() {
            assert!(draw(&shared, f) == fresh[i], "frame {i}, round {round}");
        }
    }
    for i in 1..fresh.len() {
        assert!(
            fresh[i] != fresh[i - 1],
            "frames {} and {i} look alike",
            i - 1
        );
    }
}
