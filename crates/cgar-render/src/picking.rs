//! Picking: a ray from a pixel through the inverse GPU pipeline (cgar-math's
//! [`GpuPipeline::pixel_ray`]), cast through an obvhs compressed wide BVH over the scene's
//! world-space triangles. Triangle tests use cgar-math's Möller–Trumbore, so the BVH answer
//! is exactly the brute-force answer, only faster.

use std::time::Duration;

use cgar_math::camera::GpuPipeline;
use cgar_math::geometry::{Ray, intersect_ray_triangle};
use glam::{Mat4, Vec2, Vec3};
use obvhs::BvhBuildParams;
use obvhs::cwbvh::CwBvh;
use obvhs::cwbvh::builder::build_cwbvh_from_tris;
use obvhs::ray::RayHit;
use obvhs::triangle::Triangle;

use crate::error::{RenderError, Result};
use crate::mesh::Mesh;

/// A hit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PickHit {
    /// Index of the mesh in the list given to [`PickScene::build`].
    pub mesh: usize,
    /// Triangle index within that mesh.
    pub triangle: usize,
    /// Distance along the (unit) ray from its origin (for [`PickScene::pick`], the near plane).
    pub distance: f32,
    /// Barycentric weights (u, v) of the triangle's second and third corner.
    pub barycentric: Vec2,
    /// The hit point in world coordinates.
    pub point: Vec3,
}

/// How much time the BVH build may take (obvhs' PLOC presets).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum BvhQuality {
    /// obvhs' `fast_build`: for scenes rebuilt often.
    Fast,
    /// obvhs' `medium_build` (about Embree's build time, faster traversal). The default.
    #[default]
    Medium,
    /// obvhs' `slow_build` (triangle pre-splitting, wider PLOC search): for static scenes cast
    /// against many times.
    High,
}

/// World-space triangles of a scene with their BVH.
#[derive(Debug)]
pub struct PickScene {
    bvh: CwBvh,
    triangles: Vec<[Vec3; 3]>,
    owners: Vec<(u32, u32)>,
    /// obvhs triangles in BVH order (no index indirection during traversal).
    ordered: Vec<Triangle>,
}

impl PickScene {
    /// Builds the BVH over `meshes` placed by their model matrices. Fails for a scene without
    /// triangles.
    pub fn build(meshes: &[(&Mesh, Mat4)]) -> Result<Self> {
        Self::build_with(meshes, BvhQuality::Medium)
    }

    /// [`Self::build`] with a chosen build quality: higher quality builds slower and casts
    /// faster.
    pub fn build_with(meshes: &[(&Mesh, Mat4)], quality: BvhQuality) -> Result<Self> {
        let mut triangles = Vec::new();
        let mut owners = Vec::new();
        for (mi, (mesh, m)) in meshes.iter().enumerate() {
            for (ti, t) in mesh.indices.chunks_exact(3).enumerate() {
                let p = |i: u32| m.transform_point3(mesh.positions[i as usize]);
                triangles.push([p(t[0]), p(t[1]), p(t[2])]);
                owners.push((mi as u32, ti as u32));
            }
        }
        if triangles.is_empty() {
            return Err(RenderError::Mesh("nothing to pick: no triangles".into()));
        }
        let tris: Vec<Triangle> = triangles
            .iter()
            .map(|t| Triangle {
                v0: t[0].into(),
                v1: t[1].into(),
                v2: t[2].into(),
            })
            .collect();
        let bvh = build_cwbvh_from_tris(
            &tris,
            match quality {
                BvhQuality::Fast => BvhBuildParams::fast_build(),
                BvhQuality::Medium => BvhBuildParams::medium_build(),
                BvhQuality::High => BvhBuildParams::slow_build(),
            },
            &mut Duration::default(),
        );
        let ordered = bvh
            .primitive_indices
            .iter()
            .map(|&i| tris[i as usize])
            .collect();
        Ok(Self {
            bvh,
            triangles,
            owners,
            ordered,
        })
    }

    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.triangles.len()
    }

    fn hit(&self, ray: &Ray<Vec3>, prim: usize) -> Option<PickHit> {
        let [a, b, c] = self.triangles[prim];
        intersect_ray_triangle(ray, a, b, c).map(|h| PickHit {
            mesh: self.owners[prim].0 as usize,
            triangle: self.owners[prim].1 as usize,
            distance: h.t,
            barycentric: Vec2::new(h.u, h.v),
            point: h.point,
        })
    }

    /// The nearest hit along `ray`, through the BVH. The nearest triangle is found with
    /// obvhs' Möller–Trumbore test; the hit's barycentrics and point come from cgar-math's.
    pub fn cast(&self, ray: &Ray<Vec3>) -> Option<PickHit> {
        let r = obvhs::ray::Ray::new_inf(ray.origin.into(), ray.direction.into());
        let mut hit = RayHit::none();
        let found = self
            .bvh
            .ray_traverse(r, &mut hit, |r, id| self.ordered[id].intersect(r));
        if !found {
            return None;
        }
        self.hit(
            ray,
            self.bvh.primitive_indices[hit.primitive_id as usize] as usize,
        )
    }

    /// The nearest hit by testing every triangle with the same triangle test (the reference
    /// the BVH is tested against).
    pub fn cast_brute_force(&self, ray: &Ray<Vec3>) -> Option<PickHit> {
        let r = obvhs::ray::Ray::new_inf(ray.origin.into(), ray.direction.into());
        let best = (0..self.triangles.len())
            .map(|i| {
                let [a, b, c] = self.triangles[i];
                (
                    i,
                    Triangle {
                        v0: a.into(),
                        v1: b.into(),
                        v2: c.into(),
                    }
                    .intersect(&r),
                )
            })
            .filter(|(_, t)| t.is_finite())
            .min_by(|a, b| a.1.total_cmp(&b.1))?;
        self.hit(ray, best.0)
    }

    /// Many rays at once, in parallel.
    pub fn cast_many(&self, rays: &[Ray<Vec3>]) -> Vec<Option<PickHit>> {
        use rayon::prelude::*;
        rays.par_iter().map(|r| self.cast(r)).collect()
    }

    /// What is under a pixel (top-left origin) of the view `pipeline`.
    pub fn pick(&self, pipeline: &GpuPipeline, pixel: Vec2) -> Result<Option<PickHit>> {
        Ok(self.cast(&pipeline.pixel_ray(pixel)?))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cgar_math::camera::GpuCamera;

    #[test]
    fn bvh_agrees_with_brute_force() {
        let sphere = Mesh::uv_sphere(1.0, 24, 32).unwrap();
        let cube = Mesh::cube(0.4);
        let scene = PickScene::build(&[
            (&sphere, Mat4::IDENTITY),
            (&cube, Mat4::from_translation(Vec3::new(1.5, 0.0, 0.0))),
        ])
        .unwrap();
        let mut s = 12345u64;
        let mut rnd = || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            ((s >> 40) as f32 / (1u64 << 24) as f32) * 2.0 - 1.0
        };
        let mut hits = 0;
        for _ in 0..2000 {
            let origin = Vec3::new(rnd(), rnd(), rnd()) * 4.0;
            let aim = Vec3::new(rnd(), rnd(), rnd()) * 1.2;
            let Ok(ray) = Ray::through(origin, aim) else {
                continue;
            };
            let (a, b) = (scene.cast(&ray), scene.cast_brute_force(&ray));
            match (a, b) {
                (Some(a), Some(b)) => {
                    hits += 1;
                    assert!((a.distance - b.distance).abs() < 1e-5, "{a:?} vs {b:?}");
                }
                (None, None) => {}
                other => panic!("BVH and brute force disagree: {other:?}"),
            }
        }
        assert!(hits > 500);
    }

    #[test]
    fn picking_through_a_pixel_finds_the_cube_face() {
        let cube = Mesh::cube(0.5);
        let scene = PickScene::build(&[(&cube, Mat4::IDENTITY)]).unwrap();
        let cam = GpuCamera {
            eye: Vec3::new(0.0, 0.0, 3.0),
            ..Default::default()
        };
        let pipe = GpuPipeline::new(&cam, 200, 100).unwrap();
        let hit = scene.pick(&pipe, Vec2::new(100.0, 50.0)).unwrap().unwrap();
        assert!((hit.point - Vec3::new(0.0, 0.0, 0.5)).length() < 1e-4);
        // the ray starts on the near plane (0.1 in front of the eye), like the rendered view
        assert!((hit.distance - (2.5 - cam.near)).abs() < 1e-4);
        assert_eq!(
            cube.normals[cube.indices[hit.triangle * 3] as usize],
            Vec3::Z
        );
        assert!(scene.pick(&pipe, Vec2::new(2.0, 2.0)).unwrap().is_none());
        assert!(PickScene::build(&[]).is_err());
    }
}
