//! Cross-crate: the facade's math used the way the renderer and the app will use it — a
//! scene-graph model matrix, the GPU camera, the batch projection and a picking ray from a
//! pixel back into the scene.

use cgar::math::camera::{GpuCamera, GpuPipeline, PixelProjection};
use cgar::math::geometry::intersect_ray_triangle;
use cgar::math::glam::{Mat4, Vec3};
use cgar::math::scene_graph::SceneGraph;
use cgar::math::transform;

#[test]
fn a_pixel_ray_picks_the_triangle_point_that_projected_there() {
    let mut graph = SceneGraph::<Mat4>::new();
    let root = graph.add_root("table", transform::translation(Vec3::new(0.0, -0.5, 0.0)));
    let tri_node = graph
        .add_child(
            root,
            "triangle",
            transform::rotation_y(0.4) * transform::scaling(Vec3::splat(2.0)),
        )
        .unwrap();
    let world_from_object = graph.world_from_node(tri_node).unwrap();
    let corners_in_object = [
        Vec3::new(-0.5, 0.0, 0.0),
        Vec3::new(0.5, 0.0, 0.0),
        Vec3::new(0.0, 0.8, 0.1),
    ];
    let [a, b, c] =
        corners_in_object.map(|p| transform::transform_point(world_from_object, p).unwrap());

    let camera = GpuCamera {
        eye: Vec3::new(0.3, 0.8, 4.0),
        target: Vec3::new(0.0, 0.2, 0.0),
        ..GpuCamera::default()
    };
    let gpu = GpuPipeline::new(&camera, 640, 480).unwrap();
    let batch = PixelProjection::gpu(&gpu, world_from_object);

    // Points inside the triangle, by barycentric weights.
    let weights = [(0.2, 0.3), (0.6, 0.1), (0.25, 0.5), (0.05, 0.05)];
    let inside: Vec<Vec3> = weights
        .iter()
        .map(|&(u, v)| {
            corners_in_object[0] * (1.0 - u - v)
                + corners_in_object[1] * u
                + corners_in_object[2] * v
        })
        .collect();
    let mut projected = vec![Vec3::ZERO; inside.len()];
    let report = batch.project_slice(&inside, &mut projected).unwrap();
    assert_eq!(report.behind_camera, 0);

    for ((&(u, v), p), obj) in weights.iter().zip(&projected).zip(&inside) {
        assert!((0.0..1.0).contains(&p.z), "depth {} outside 0..1", p.z);
        let ray = gpu.pixel_ray(p.truncate()).unwrap();
        let hit = intersect_ray_triangle(&ray, a, b, c)
            .expect("the ray through the pixel hits the triangle");
        assert!(
            (hit.u - u).abs() < 1e-3 && (hit.v - v).abs() < 1e-3,
            "{hit:?} vs ({u}, {v})"
        );
        let world = transform::transform_point(world_from_object, *obj).unwrap();
        assert!((hit.point - world).length() < 1e-3);
    }
}
