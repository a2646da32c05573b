//! The shader against its formula: a flat plane rendered on the GPU (lavapipe in CI), each
//! sampled pixel compared with [`shade`] at the point its ray hits, to 2 levels of 8 bits.

use super::*;
use crate::gpu::{Gpu, gpu_or_skip};
use crate::mesh::Mesh;
use crate::renderer::{DirectionalLight, DrawItem, Frame, GpuMesh, Renderer};
use cgar_math::camera::{GpuCamera, GpuPipeline};
use glam::{Mat4, Vec2, Vec4};

const SIZE: u32 = 96;

/// The plane y = 0 (4 m square, facing +y) seen from above and in front.
fn pipeline() -> GpuPipeline {
    let camera = GpuCamera {
        eye: Vec3::new(0.4, 2.2, 1.6),
        target: Vec3::ZERO,
        fovy: 50f32.to_radians(),
        ..Default::default()
    };
    GpuPipeline::new(&camera, SIZE, SIZE).unwrap()
}

fn render(gpu: &Gpu, material: Material, lights: Lights<'_>) -> image::RgbaImage {
    let renderer = Renderer::new(gpu).unwrap();
    let plane = GpuMesh::upload(gpu, &Mesh::plane(4.0, 4, 1.0).unwrap()).unwrap();
    let items = [DrawItem {
        mesh: &plane,
        world_from_object: Mat4::IDENTITY,
        material,
        texture: None,
    }];
    renderer
        .render(
            gpu,
            &Frame::new(pipeline())
                .with_lights(lights)
                .with_background(Vec4::new(0.0, 0.0, 0.0, 1.0))
                .with_items(&items),
        )
        .unwrap()
}

/// The formula's value at pixel (x, y): the ray through its centre meets y = 0.
fn expected(material: &Material, lights: &Lights<'_>, x: u32, y: u32) -> Shading {
    let pipe = pipeline();
    let ray = pipe
        .pixel_ray(Vec2::new(x as f32 + 0.5, y as f32 + 0.5))
        .unwrap();
    let t = -ray.origin.y / ray.direction.y;
    let point = SurfacePoint {
        position: ray.at(t),
        normal: Vec3::Y,
        base: material.base_color.truncate(),
    };
    shade(&point, pipe.eye_in_world(), material, lights)
}

/// Every 8th pixel of the rows and columns that show the plane: GPU against formula, and the
/// largest difference (levels).
fn compare(gpu: &Gpu, material: Material, lights: Lights<'_>) -> (u8, usize) {
    let img = render(gpu, material, lights);
    let (mut worst, mut n) = (0u8, 0usize);
    for y in (4..SIZE).step_by(8) {
        for x in (4..SIZE).step_by(8) {
            let got = img.get_pixel(x, y).0;
            if got == [0, 0, 0, 255] {
                continue; // background: the ray misses the plane
            }
            let want = expected(&material, &lights, x, y).srgb8;
            for c in 0..3 {
                worst = worst.max(got[c].abs_diff(want[c]));
            }
            n += 1;
        }
    }
    (worst, n)
}

fn directional() -> DirectionalLight {
    DirectionalLight {
        direction: Vec3::new(-0.3, -1.0, -0.5),
        color: Vec3::ONE,
        ambient: 0.1,
    }
}

/// Diffuse and specular of the directional light, for two shininess values: every sampled
/// pixel within 2 levels. A wrong exponent, a missing (1 − a), Phong's reflection vector
/// instead of the half vector, or no sRGB encoding miss by far more.
#[test]
fn the_directional_light_is_its_formula() {
    let Some(gpu) = gpu_or_skip("the_directional_light_is_its_formula") else {
        return;
    };
    for shininess in [8.0, 64.0] {
        let material = Material {
            base_color: Vec4::new(0.7, 0.45, 0.25, 1.0),
            specular: 0.6,
            shininess,
        };
        let (worst, n) = compare(&gpu, material, Lights::directional(directional()));
        assert!(n > 60, "only {n} pixels show the plane");
        assert!(worst <= 2, "s = {shininess}: {worst} levels off");
    }
}

/// The formula itself can tell the exponents apart: the same pixel near the highlight is
/// darker at s = 64 than at s = 8 (so the test above compares different pictures), and the
/// brightest pixel of a specular-only frame sits where the mirror direction of the light meets
/// the plane (n̂·ĥ = 1), within a pixel.
#[test]
fn the_highlight_sits_at_the_mirror_point() {
    let Some(gpu) = gpu_or_skip("the_highlight_sits_at_the_mirror_point") else {
        return;
    };
    // a light whose mirror image the eye sees near the plane's middle
    let light = DirectionalLight {
        direction: Vec3::new(0.5, -2.2, 1.3),
        ambient: 0.0,
        ..directional()
    };
    let material = Material {
        base_color: Vec4::new(0.0, 0.0, 0.0, 1.0),
        specular: 0.5,
        shininess: 64.0,
    };
    let img = render(&gpu, material, Lights::directional(light));
    // the highlight's centre: the centroid of the pixels within 90 % of the brightest (it is
    // not saturated: k_s = 0.5)
    let level = |p: &image::Rgba<u8>| p.0[0] as f32;
    let top = img.pixels().map(level).fold(0.0, f32::max);
    let (mut sum, mut weight) = (Vec2::ZERO, 0.0);
    for (x, y, p) in img.enumerate_pixels() {
        if level(p) >= 0.9 * top {
            sum += Vec2::new(x as f32 + 0.5, y as f32 + 0.5) * level(p);
            weight += level(p);
        }
    }
    let centre = sum / weight;
    let (bx, by) = (centre.x as u32, centre.y as u32);
    // v̂ = l̂ mirrored about +y: the eye sees the light reflected at p = eye − t·v̂ on y = 0
    let l = -light.direction.normalize();
    let v = Vec3::new(-l.x, l.y, -l.z);
    let pipe = pipeline();
    let eye = pipe.eye_in_world();
    let p = eye - v * (eye.y / v.y);
    let px = pipe.project(p).unwrap().pixel;
    assert!(
        top > 100.0 && (centre - px).length() <= 1.0,
        "highlight centred at {centre}, mirror point at {px}"
    );
    let at = |s: f32| {
        expected(
            &Material {
                shininess: s,
                ..material
            },
            &Lights::directional(light),
            bx + 15,
            by,
        )
        .specular
        .x
    };
    assert!(at(64.0) < 0.9 * at(8.0), "{} vs {}", at(64.0), at(8.0));
}

/// Four point lights of four colours over four parts of the plane (the directional light
/// black): every sampled pixel within 2 levels, and under each light its own colour dominates —
/// a shader that stops after three lights leaves the fourth's corner dark.
#[test]
fn four_point_lights_each_count() {
    let Some(gpu) = gpu_or_skip("four_point_lights_each_count") else {
        return;
    };
    let colors = [
        Vec3::new(1.0, 0.1, 0.1),
        Vec3::new(0.1, 1.0, 0.1),
        Vec3::new(0.1, 0.1, 1.0),
        Vec3::new(1.0, 1.0, 0.1),
    ];
    let spots = [(-0.8, -0.6), (0.8, -0.6), (-0.8, 0.7), (0.8, 0.7)];
    let points: Vec<PointLight> = spots
        .iter()
        .zip(colors)
        .map(|(&(x, z), color)| PointLight {
            position: Vec3::new(x, 0.5, z),
            color,
            intensity: 0.4,
            range: 3.0,
        })
        .collect();
    let lights = Lights {
        directional: DirectionalLight {
            color: Vec3::ZERO,
            ambient: 0.0,
            ..directional()
        },
        points: &points,
    };
    let material = Material {
        base_color: Vec4::ONE,
        specular: 0.3,
        shininess: 16.0,
    };
    let (worst, n) = compare(&gpu, material, lights);
    assert!(n > 60 && worst <= 2, "{worst} levels off over {n} pixels");
    let img = render(&gpu, material, lights);
    let pipe = pipeline();
    for (k, &(x, z)) in spots.iter().enumerate() {
        let px = pipe.project(Vec3::new(x, 0.0, z)).unwrap().pixel;
        let got = img.get_pixel(px.x as u32, px.y as u32).0;
        let mine = colors[k];
        // the channel this light alone is strong in is the brightest there
        let strongest = (0..3).max_by_key(|&c| got[c]).unwrap();
        assert!(
            mine[strongest] > 0.5 && got[strongest] > 100,
            "light {k}: pixel {got:?} under a light of colour {mine}"
        );
    }
}

/// The falloff law between two distances: the pixel under one white point light at heights
/// 0.5 m and 1 m is the formula's at both (inverse square times the window w(r)²), and the
/// formula's ratio is the law's: (w(1)²/1²)/(w(0.5)²/0.5²) for diffuse light straight down.
#[test]
fn the_falloff_follows_its_law() {
    let Some(gpu) = gpu_or_skip("the_falloff_follows_its_law") else {
        return;
    };
    let material = Material {
        base_color: Vec4::new(0.5, 0.5, 0.5, 1.0),
        specular: 0.0,
        shininess: 1.0,
    };
    let mut linear = Vec::new();
    for height in [0.5f32, 1.0] {
        let light = [PointLight {
            position: Vec3::new(0.0, height, 0.0),
            color: Vec3::ONE,
            intensity: 0.12,
            range: 2.0,
        }];
        let lights = Lights {
            directional: DirectionalLight {
                color: Vec3::ZERO,
                ambient: 0.0,
                ..directional()
            },
            points: &light,
        };
        let img = render(&gpu, material, lights);
        let px = pipeline().project(Vec3::ZERO).unwrap().pixel;
        let (x, y) = (px.x as u32, px.y as u32);
        let want = expected(&material, &lights, x, y);
        let got = img.get_pixel(x, y).0;
        for c in 0..3 {
            assert!(
                got[c].abs_diff(want.srgb8[c]) <= 2,
                "h = {height}: {got:?} vs {:?}",
                want.srgb8
            );
        }
        linear.push(want.linear.x);
    }
    let w = |r: f32| (1.0 - (r / 2.0).powi(4)).clamp(0.0, 1.0);
    let law = (w(1.0).powi(2) / 1.0) / (w(0.5).powi(2) / 0.25);
    // the sampled pixel is not exactly under the light: a few per cent of slant
    assert!(
        (linear[1] / linear[0] - law).abs() < 0.03 * law,
        "{} vs {law}",
        linear[1] / linear[0]
    );
}

/// The CPU model by hand, no GPU: head-on light and eye give n·l = n·h = 1; a light from
/// behind gives no diffuse and no specular; one point light 2 m straight above with range 4:
/// w = 1 − (2/4)⁴ = 15/16, attenuation w²/4.
#[test]
fn terms_by_hand() {
    let point = SurfacePoint {
        position: Vec3::ZERO,
        normal: Vec3::Y * 3.0,
        base: Vec3::new(0.5, 0.25, 1.0),
    };
    let eye = Vec3::new(0.0, 4.0, 0.0);
    let material = Material {
        specular: 0.5,
        shininess: 10.0,
        ..Material::default()
    };
    let light = DirectionalLight {
        direction: Vec3::NEG_Y,
        color: Vec3::ONE,
        ambient: 0.2,
    };
    let s = shade(&point, eye, &material, &Lights::directional(light));
    assert_eq!((s.n_dot_l, s.n_dot_h), (1.0, 1.0));
    assert!((s.linear - (point.base + Vec3::splat(0.5))).length() < 1e-6);
    let behind = DirectionalLight {
        direction: Vec3::Y,
        ..light
    };
    let s = shade(&point, eye, &material, &Lights::directional(behind));
    assert_eq!((s.diffuse, s.specular), (Vec3::ZERO, Vec3::ZERO));
    assert!((s.linear - point.base * 0.2).length() < 1e-6);
    let above = [PointLight {
        position: Vec3::new(0.0, 2.0, 0.0),
        color: Vec3::ONE,
        intensity: 1.0,
        range: 4.0,
    }];
    let s = shade(
        &point,
        eye,
        &material,
        &Lights {
            directional: DirectionalLight {
                color: Vec3::ZERO,
                ..light
            },
            points: &above,
        },
    );
    let att = (15.0f32 / 16.0).powi(2) / 4.0;
    assert!((s.points[0].attenuation - att).abs() < 1e-6);
    assert!((s.points[0].diffuse - point.base * att).length() < 1e-6);
    assert!((s.points[0].specular - Vec3::splat(0.5 * att)).length() < 1e-6);
    // 8-bit sRGB of the sum: 0.5·att + 0.5·att per channel…
    let enc = |x: f32| (crate::color::srgb_from_linear(x) * 255.0).round() as u8;
    assert_eq!(s.srgb8[0], enc(point.base.x * att + 0.5 * att));
}

/// Per pixel, Gouraud and flat shading of a sphere, each against [`shade_triangle`] at the
/// triangle and barycentric weights the pixel's ray hits (the rasteriser interpolates
/// perspective-correctly, which is what weights in world space are): every sampled pixel within
/// 2 levels; and the three differ from each other, so each comparison sees its own model.
#[test]
fn the_three_shading_models_are_their_formulas() {
    use cgar_math::geometry::intersect_ray_triangle;
    let Some(gpu) = gpu_or_skip("the_three_shading_models_are_their_formulas") else {
        return;
    };
    let mesh = Mesh::uv_sphere(1.0, 12, 16).unwrap();
    let renderer = Renderer::new(&gpu).unwrap();
    let sphere = GpuMesh::upload(&gpu, &mesh).unwrap();
    let camera = GpuCamera {
        eye: Vec3::new(0.5, 1.0, 3.2),
        target: Vec3::ZERO,
        fovy: 45f32.to_radians(),
        ..Default::default()
    };
    let pipe = GpuPipeline::new(&camera, SIZE, SIZE).unwrap();
    let material = Material {
        base_color: Vec4::new(0.6, 0.5, 0.9, 1.0),
        specular: 0.5,
        shininess: 24.0,
    };
    let point = [PointLight {
        position: Vec3::new(-1.5, 1.0, 1.5),
        color: Vec3::new(1.0, 0.6, 0.3),
        intensity: 1.5,
        range: 6.0,
    }];
    let lights = Lights {
        directional: directional(),
        points: &point,
    };
    let items = [DrawItem {
        mesh: &sphere,
        world_from_object: Mat4::IDENTITY,
        material,
        texture: None,
    }];
    let mut images = Vec::new();
    for model in ShadingModel::ALL {
        let img = renderer
            .render(
                &gpu,
                &Frame::new(pipe)
                    .with_lights(lights)
                    .with_shading(model)
                    .with_items(&items),
            )
            .unwrap();
        let (mut worst, mut n) = (0u8, 0usize);
        for y in (2..SIZE).step_by(5) {
            for x in (2..SIZE).step_by(5) {
                let ray = pipe
                    .pixel_ray(Vec2::new(x as f32 + 0.5, y as f32 + 0.5))
                    .unwrap();
                let hit = mesh
                    .indices
                    .chunks(3)
                    .filter_map(|t| {
                        let c = [0, 1, 2].map(|k| t[k] as usize);
                        let [a, b, cc] = c.map(|i| mesh.positions[i]);
                        intersect_ray_triangle(&ray, a, b, cc).map(|h| (h, c))
                    })
                    .min_by(|p, q| p.0.t.total_cmp(&q.0.t));
                let Some((h, idx)) = hit else { continue };
                // skip pixels near a triangle's edge: coverage there can go either way
                if h.u < 0.02 || h.v < 0.02 || 1.0 - h.u - h.v < 0.02 {
                    continue;
                }
                let corners = idx.map(|i| Corner {
                    position: mesh.positions[i],
                    normal: mesh.normals[i],
                });
                let weights = Vec3::new(1.0 - h.u - h.v, h.u, h.v);
                let want = shade_triangle(
                    model,
                    &corners,
                    weights,
                    material.base_color.truncate(),
                    Vec3::ONE,
                    pipe.eye_in_world(),
                    &material,
                    &lights,
                )
                .srgb8;
                let got = img.get_pixel(x, y).0;
                for c in 0..3 {
                    worst = worst.max(got[c].abs_diff(want[c]));
                }
                n += 1;
            }
        }
        assert!(n > 60, "{model:?}: only {n} pixels sampled");
        assert!(worst <= 2, "{model:?}: {worst} levels off over {n} pixels");
        images.push(img);
    }
    let differ = |a: &image::RgbaImage, b: &image::RgbaImage| {
        a.pixels()
            .zip(b.pixels())
            .filter(|(p, q)| (0..3).any(|c| p.0[c].abs_diff(q.0[c]) > 8))
            .count()
    };
    assert!(
        differ(&images[0], &images[1]) > 50,
        "Gouraud looks like per pixel"
    );
    assert!(
        differ(&images[0], &images[2]) > 50,
        "flat looks like per pixel"
    );
}

/// The base colour of [`flat_case`]'s material.
const FLAT_BASE: Vec3 = Vec3::new(0.6, 0.5, 0.9);

/// A triangle in z = 0 with +z corner normals, lit by the standard light and one point light,
/// shaded at `weights` with `base` (e.g. [`FLAT_BASE`]) and `texel` — for the CPU-only checks
/// below.
fn flat_case(
    model: ShadingModel,
    corners: [Vec3; 3],
    weights: Vec3,
    base: Vec3,
    texel: Vec3,
) -> Shading {
    flat_case_normals(model, corners, Vec3::Z, weights, base, texel)
}

/// [`flat_case`] with every corner normal `normal`.
fn flat_case_normals(
    model: ShadingModel,
    corners: [Vec3; 3],
    normal: Vec3,
    weights: Vec3,
    base: Vec3,
    texel: Vec3,
) -> Shading {
    let material = Material {
        base_color: base.extend(1.0),
        specular: 0.5,
        shininess: 24.0,
    };
    let point = [PointLight {
        position: Vec3::new(-0.5, 0.8, 1.2),
        color: Vec3::new(1.0, 0.6, 0.3),
        intensity: 1.5,
        range: 6.0,
    }];
    let lights = Lights {
        directional: directional(),
        points: &point,
    };
    let corners = corners.map(|position| Corner { position, normal });
    shade_triangle(
        model,
        &corners,
        weights,
        base,
        texel,
        Vec3::new(0.3, 0.4, 2.5),
        &material,
        &lights,
    )
}

/// Flat shading turns the face normal to the side of the corner normals: a triangle wound
/// either way shades as the plane with normal +z does (here per pixel, whose interpolated
/// normal is +z too), and not as its back side would.
#[test]
fn flat_shading_faces_the_corner_normals_for_either_winding() {
    let (a, b, c) = (
        Vec3::new(-0.5, -0.4, 0.0),
        Vec3::new(0.6, -0.3, 0.0),
        Vec3::new(0.1, 0.7, 0.0),
    );
    let w = Vec3::new(0.2, 0.3, 0.5);
    let plane = flat_case(ShadingModel::PerPixel, [a, b, c], w, FLAT_BASE, Vec3::ONE);
    assert!(plane.n_dot_l > 0.1, "the light must reach the front side");
    for (corners, weights) in [([a, b, c], w), ([a, c, b], Vec3::new(0.2, 0.5, 0.3))] {
        let flat = flat_case(ShadingModel::Flat, corners, weights, FLAT_BASE, Vec3::ONE);
        assert!(
            (flat.linear - plane.linear).abs().max_element() < 1e-6,
            "{corners:?}: {} vs {}",
            flat.linear,
            plane.linear
        );
        assert_eq!(flat.srgb8, plane.srgb8);
    }
}

/// Where the corner normals lie in the face's plane they pick no side, and the winding's normal
/// stands (as in the shader's `select(…, dot < 0)`): a triangle wound counter-clockwise about
/// +z shades as the plane facing +z, wound the other way as the plane facing −z. The light
/// reaches only the +z side, so the two differ.
#[test]
fn flat_shading_keeps_the_winding_when_the_corner_normals_pick_no_side() {
    let (a, b, c) = (
        Vec3::new(-0.5, -0.4, 0.0),
        Vec3::new(0.6, -0.3, 0.0),
        Vec3::new(0.1, 0.7, 0.0),
    );
    let w = Vec3::new(0.2, 0.3, 0.5);
    let shade =
        |model, corners, normal| flat_case_normals(model, corners, normal, w, FLAT_BASE, Vec3::ONE);
    let front = shade(ShadingModel::PerPixel, [a, b, c], Vec3::Z);
    let back = shade(ShadingModel::PerPixel, [a, b, c], -Vec3::Z);
    assert!(
        front.n_dot_l > 0.1 && back.n_dot_l == 0.0,
        "{front:?} / {back:?}"
    );
    for (corners, want) in [([a, b, c], front), ([a, c, b], back)] {
        let flat = shade(ShadingModel::Flat, corners, Vec3::X);
        assert!(
            (flat.linear - want.linear).abs().max_element() < 1e-6,
            "{corners:?}: {} vs {}",
            flat.linear,
            want.linear
        );
    }
}

/// The texel multiplies the base colour per pixel (and flat), and the blended Gouraud terms:
/// each model's result with a texel t is its result for base·t (per pixel, flat) or its
/// untextured terms times t (Gouraud).
#[test]
fn the_texel_scales_what_its_model_says() {
    let corners = [
        Vec3::new(-0.5, -0.4, 0.0),
        Vec3::new(0.6, -0.3, 0.0),
        Vec3::new(0.1, 0.7, 0.0),
    ];
    let w = Vec3::new(0.2, 0.3, 0.5);
    let t = Vec3::new(0.5, 1.0, 0.25);
    let close = |p: Vec3, q: Vec3| (p - q).abs().max_element() < 1e-6;
    for model in [ShadingModel::PerPixel, ShadingModel::Flat] {
        let textured = flat_case(model, corners, w, FLAT_BASE, t);
        let by_base = flat_case(model, corners, w, FLAT_BASE * t, Vec3::ONE);
        assert!(close(textured.linear, by_base.linear), "{model:?}");
    }
    let plain = flat_case(ShadingModel::Gouraud, corners, w, FLAT_BASE, Vec3::ONE);
    let textured = flat_case(ShadingModel::Gouraud, corners, w, FLAT_BASE, t);
    for (p, q) in [
        (textured.linear, plain.linear),
        (textured.ambient, plain.ambient),
        (textured.diffuse, plain.diffuse),
        (textured.specular, plain.specular),
        (textured.points[0].diffuse, plain.points[0].diffuse),
    ] {
        assert!(close(p, q * t), "{p} vs {q} · {t}");
    }
    assert!(plain.linear.min_element() > 0.05);
    // Gouraud's scalars are the corners' blended by the weights: n̂·l̂ of the directional
    // light is one value on the plane, the distance to the point light is Σ wᵢ·|pᵢ − light|
    let per_pixel = flat_case(ShadingModel::PerPixel, corners, w, FLAT_BASE, Vec3::ONE);
    assert!((plain.n_dot_l - per_pixel.n_dot_l).abs() < 1e-6);
    let light = Vec3::new(-0.5, 0.8, 1.2);
    let blended: f32 = (0..3).map(|i| w[i] * corners[i].distance(light)).sum();
    assert!((plain.points[0].distance - blended).abs() < 1e-5);
    assert!((per_pixel.points[0].distance - blended).abs() > 1e-3);
}

/// Each model's name is its own (the app's radio buttons show them).
#[test]
fn shading_model_names_differ() {
    let names = ShadingModel::ALL.map(ShadingModel::name);
    for (i, a) in names.iter().enumerate() {
        assert!(!a.is_empty());
        assert!(names[i + 1..].iter().all(|b| b != a), "{names:?}");
    }
    assert!(names[0].contains("Phong") && names[1].contains("Gouraud"));
}

/// No highlight without light on the front: where the light grazes the surface (n̂·l̂ = 0
/// exactly) the specular term is zero for the directional and a point light, though the half
/// vector leans 45° toward the normal; tilted a hair toward the front, both highlights appear.
#[test]
fn a_grazing_light_makes_no_highlight() {
    let material = Material {
        base_color: Vec4::ONE,
        specular: 1.0,
        shininess: 1.0,
    };
    let shade_with = |from: Vec3| {
        let point = [PointLight {
            position: from * 2.0,
            color: Vec3::ONE,
            intensity: 2.0,
            range: 10.0,
        }];
        let lights = Lights {
            directional: DirectionalLight {
                direction: -from,
                color: Vec3::ONE,
                ambient: 0.1,
            },
            points: &point,
        };
        let surface = SurfacePoint {
            position: Vec3::ZERO,
            normal: Vec3::Z,
            base: Vec3::splat(0.5),
        };
        shade(&surface, Vec3::new(0.0, 0.0, 3.0), &material, &lights)
    };
    let grazing = shade_with(Vec3::Y);
    assert_eq!((grazing.n_dot_l, grazing.points[0].n_dot_l), (0.0, 0.0));
    assert!(grazing.n_dot_h > 0.7, "{grazing:?}");
    assert_eq!(grazing.specular, Vec3::ZERO);
    assert_eq!(grazing.points[0].specular, Vec3::ZERO);
    let lit = shade_with(Vec3::new(0.0, 1.0, 0.01).normalize());
    assert!(lit.specular.min_element() > 0.5, "{lit:?}");
    assert!(lit.points[0].specular.min_element() > 0.05, "{lit:?}");
}
