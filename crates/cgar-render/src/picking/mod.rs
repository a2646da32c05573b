//! Picking: a ray from a pixel through the inverse GPU pipeline (cgar-math's
//! [`GpuPipeline::pixel_ray`]), cast through a BVH over the scene's world-space triangles.
//! obvhs builds a binary tree (PLOC, reinsertion, leaves of ≤ 4 triangles); cgar collapses it
//! into a 4-wide BVH and traverses it itself — 4 boxes or 4 triangles per SIMD step for one
//! ray, and 4×4-pixel ray packets culled by interval bounds for coherent rays
//! ([`PickScene::pick_image`], coherent runs in [`PickScene::cast_many`]) — with the same
//! Möller–Trumbore test as cgar-math's, so the BVH answer is the brute-force answer, only
//! faster.

mod wide;

pub use wide::PACKET;

/// Rays per side of a [`PickScene::pick_image`] tile (`TILE² = PACKET`).
const TILE: usize = 4;
/// Packet rays' directions are within acos(0.995) ≈ 5.7° of the first one's: a 4×4 tile's
/// spread is far below that for any usable field of view, random rays far above.
const COHERENT_COS: f32 = 0.995;

/// Per-thread scratch space of the traversals (reused between rays: no allocation per ray).
struct Scratch {
    single: Vec<(u32, f32)>,
    packet: Vec<(u32, u32)>,
    rays: Vec<(Vec3, Vec3)>,
    hits: [Option<wide::WideHit>; PACKET],
}

impl Default for Scratch {
    fn default() -> Self {
        Self {
            single: Vec::new(),
            packet: Vec::new(),
            rays: Vec::with_capacity(PACKET),
            hits: [None; PACKET],
        }
    }
}

use cgar_math::camera::GpuPipeline;
use cgar_math::geometry::{Ray, intersect_ray_triangle};
use cgar_math::matrix::CheckedInverse;
use glam::{Mat4, Vec2, Vec3};
use obvhs::BvhBuildParams;
use obvhs::bvh2::{Bvh2, leaf_collapser::collapse, reinsertion::ReinsertionOptimizer};
use obvhs::ploc::PlocBuilder;
use obvhs::splits::split_aabbs_preset;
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
///
/// ```
/// use cgar_math::camera::{GpuCamera, GpuPipeline};
/// use cgar_render::mesh::Mesh;
/// use cgar_render::picking::PickScene;
/// use glam::{Mat4, Vec2, Vec3};
///
/// let cube = Mesh::cube(0.5);
/// let scene = PickScene::build(&[(&cube, Mat4::from_translation(Vec3::new(0.0, 0.0, -1.0)))])?;
/// let camera = GpuCamera { eye: Vec3::new(0.0, 0.0, 3.0), ..Default::default() };
/// let view = GpuPipeline::new(&camera, 64, 48)?;
/// // the pixel at the centre sees the cube's front face at z = −0.5
/// let hit = scene.pick(&view, Vec2::new(32.0, 24.0))?.ok_or("the cube is in view")?;
/// assert_eq!(hit.mesh, 0);
/// assert!((hit.point.z + 0.5).abs() < 1e-5);
/// // the whole view at once: one entry per pixel, row-major
/// let buffer = scene.pick_image(&view)?;
/// assert_eq!(buffer.len(), 64 * 48);
/// assert!(buffer[0].is_none() && buffer[24 * 64 + 32].is_some());
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug)]
pub struct PickScene {
    bvh: wide::Bvh4,
    triangles: Vec<[Vec3; 3]>,
    owners: Vec<(u32, u32)>,
    /// Squared distance within which packet rays' origins count as coherent: 1 % of the
    /// scene's bounding-box diagonal.
    coherent_origin_sq: f32,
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
        let mut params = match quality {
            BvhQuality::Fast => BvhBuildParams::fast_build(),
            BvhQuality::Medium => BvhBuildParams::medium_build(),
            BvhQuality::High => BvhBuildParams::slow_build(),
        };
        // one 4-lane triangle block per leaf
        params.max_prims_per_leaf = 4;
        let bvh2 = build_bvh2(&tris, &params);
        let bvh = wide::Bvh4::from_bvh2(&bvh2, &triangles).map_err(|_| {
            RenderError::PickingLimit(
                "BVH too large: a leaf over 64 triangles or over 2^27 leaf blocks".into(),
            )
        })?;
        let (lo, hi) = triangles
            .iter()
            .flatten()
            .fold((Vec3::INFINITY, Vec3::NEG_INFINITY), |(lo, hi), p| {
                (lo.min(*p), hi.max(*p))
            });
        Ok(Self {
            bvh,
            triangles,
            owners,
            coherent_origin_sq: (0.01 * lo.distance(hi)).powi(2),
        })
    }

    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.triangles.len()
    }

    /// The nearest hit along `ray`, through the BVH.
    pub fn cast(&self, ray: &Ray<Vec3>) -> Option<PickHit> {
        self.cast_with(ray, &mut Vec::new())
    }

    fn cast_with(&self, ray: &Ray<Vec3>, stack: &mut Vec<(u32, f32)>) -> Option<PickHit> {
        let h = self.bvh.cast(ray.origin, ray.direction, stack)?;
        Some(self.pick_hit(ray, h))
    }

    /// The nearest hit by testing every triangle with cgar-math's
    /// [`intersect_ray_triangle`] (the reference the BVH is tested against).
    pub fn cast_brute_force(&self, ray: &Ray<Vec3>) -> Option<PickHit> {
        let (i, h) = self
            .triangles
            .iter()
            .enumerate()
            .filter_map(|(i, [a, b, c])| intersect_ray_triangle(ray, *a, *b, *c).map(|h| (i, h)))
            .min_by(|a, b| a.1.t.total_cmp(&b.1.t))?;
        Some(PickHit {
            mesh: self.owners[i].0 as usize,
            triangle: self.owners[i].1 as usize,
            distance: h.t,
            barycentric: Vec2::new(h.u, h.v),
            point: h.point,
        })
    }

    /// Many rays at once, in parallel; `result[i]` answers `rays[i]`. Runs of
    /// [`PACKET`] consecutive rays that are coherent (directions within about 6° and origins
    /// close, as neighbouring pixels' rays are) are traversed together as one packet; the
    /// others one by one. The answers are the same either way.
    pub fn cast_many(&self, rays: &[Ray<Vec3>]) -> Vec<Option<PickHit>> {
        use rayon::prelude::*;
        let mut out = vec![None; rays.len()];
        out.par_chunks_mut(PACKET)
            .zip(rays.par_chunks(PACKET))
            .for_each_init(Scratch::default, |scratch, (out, rays)| {
                self.cast_chunk(rays, out, scratch)
            });
        out
    }

    fn cast_chunk(&self, rays: &[Ray<Vec3>], out: &mut [Option<PickHit>], s: &mut Scratch) {
        let first = rays[0];
        let coherent = rays.len() > 1
            && rays.iter().all(|r| {
                r.direction.dot(first.direction) >= COHERENT_COS
                    && r.origin.distance_squared(first.origin) <= self.coherent_origin_sq
            });
        if !coherent {
            for (o, r) in out.iter_mut().zip(rays) {
                *o = self.cast_with(r, &mut s.single);
            }
            return;
        }
        s.rays.clear();
        s.rays.extend(rays.iter().map(|r| (r.origin, r.direction)));
        self.bvh.cast_packet(&s.rays, &mut s.packet, &mut s.hits);
        for ((o, r), h) in out.iter_mut().zip(rays).zip(&s.hits) {
            *o = h.map(|h| self.pick_hit(r, h));
        }
    }

    fn pick_hit(&self, ray: &Ray<Vec3>, h: wide::WideHit) -> PickHit {
        let (mesh, triangle) = self.owners[h.prim as usize];
        PickHit {
            mesh: mesh as usize,
            triangle: triangle as usize,
            distance: h.t,
            barycentric: Vec2::new(h.u, h.v),
            point: ray.at(h.t),
        }
    }

    /// What is under every pixel centre of the view `pipeline` (row-major, top-left first):
    /// an ID/depth buffer on the CPU. Rays start on the near plane, as in [`Self::pick`];
    /// 4×4 pixel tiles are traversed as packets, tile rows in parallel.
    pub fn pick_image(&self, pipeline: &GpuPipeline) -> Result<Vec<Option<PickHit>>> {
        use rayon::prelude::*;
        let (w, h) = (pipeline.width as usize, pipeline.height as usize);
        let world_from_clip = pipeline.clip_from_world().checked_inverse()?;
        let ray_at = |x: usize, y: usize| -> Result<Ray<Vec3>> {
            let ndc = pipeline.ndc_from_pixel(Vec2::new(x as f32 + 0.5, y as f32 + 0.5));
            let near = world_from_clip * glam::Vec4::new(ndc.x, ndc.y, 0.0, 1.0);
            let far = world_from_clip * glam::Vec4::new(ndc.x, ndc.y, 1.0, 1.0);
            Ok(Ray::through(
                cgar_math::vector::from_homogeneous(near)?,
                cgar_math::vector::from_homogeneous(far)?,
            )?)
        };
        let mut out = vec![None; w * h];
        out.par_chunks_mut(w * TILE).enumerate().try_for_each_init(
            Scratch::default,
            |s, (ty, rows)| -> Result<()> {
                let mut tile = Vec::with_capacity(PACKET);
                let mut hits = [None; PACKET];
                for tx in (0..w).step_by(TILE) {
                    tile.clear();
                    for y in ty * TILE..(ty * TILE + TILE).min(h) {
                        for x in tx..(tx + TILE).min(w) {
                            tile.push(ray_at(x, y)?);
                        }
                    }
                    self.cast_chunk(&tile, &mut hits[..tile.len()], s);
                    let mut i = 0;
                    for y in ty * TILE..(ty * TILE + TILE).min(h) {
                        for x in tx..(tx + TILE).min(w) {
                            rows[(y - ty * TILE) * w + x] = hits[i];
                            i += 1;
                        }
                    }
                }
                Ok(())
            },
        )?;
        Ok(out)
    }

    /// What is under a pixel (top-left origin) of the view `pipeline`.
    pub fn pick(&self, pipeline: &GpuPipeline, pixel: Vec2) -> Result<Option<PickHit>> {
        Ok(self.cast(&pipeline.pixel_ray(pixel)?))
    }
}

/// obvhs's `build_bvh2_from_tris` (its "feel free to reimplement" helper) minus its build
/// timer: `std::time::Instant` panics in the browser (wasm32).
fn build_bvh2(tris: &[Triangle], params: &BvhBuildParams) -> Bvh2 {
    let mut bvh2 = if params.pre_split {
        // spatial splits of the largest triangles' boxes first (the High preset)
        let mut aabbs: Vec<_> = tris.iter().map(|t| t.aabb()).collect();
        let largest = aabbs.iter().map(|a| a.half_area()).fold(0.0f32, f32::max);
        let average = aabbs.iter().map(|a| a.half_area()).sum::<f32>() / tris.len().max(1) as f32;
        let mut indices: Vec<u32> = (0..tris.len() as u32).collect();
        split_aabbs_preset(&mut aabbs, &mut indices, tris, average, largest);
        PlocBuilder::with_capacity(aabbs.len()).build(
            params.ploc_search_distance,
            &aabbs,
            indices,
            params.sort_precision,
            params.search_depth_threshold,
        )
    } else {
        PlocBuilder::with_capacity(tris.len()).build(
            params.ploc_search_distance,
            tris,
            (0..tris.len() as u32).collect::<Vec<_>>(),
            params.sort_precision,
            params.search_depth_threshold,
        )
    };
    bvh2.uses_spatial_splits = params.pre_split;
    let mut reinsertion = ReinsertionOptimizer::default();
    reinsertion.run(&mut bvh2, params.reinsertion_batch_ratio, None);
    collapse(
        &mut bvh2,
        params.max_prims_per_leaf.clamp(1, 255),
        params.collapse_traversal_cost,
    );
    reinsertion.run(
        &mut bvh2,
        params.reinsertion_batch_ratio * params.post_collapse_reinsertion_batch_ratio_multiplier,
        None,
    );
    bvh2
}

#[cfg(test)]
mod tests {
    use super::*;
    use cgar_math::camera::GpuCamera;
    use cgar_math::random::SplitMix64;

    fn random_rays(n: usize, seed: u64, from: f32, aim: f32) -> Vec<Ray<Vec3>> {
        let mut s = SplitMix64::new(seed);
        let mut rnd = || s.range_f32(-1.0, 1.0);
        (0..n)
            .filter_map(|_| {
                let origin = Vec3::new(rnd(), rnd(), rnd()) * from;
                Ray::through(origin, Vec3::new(rnd(), rnd(), rnd()) * aim).ok()
            })
            .collect()
    }

    fn test_scene() -> PickScene {
        let sphere = Mesh::uv_sphere(1.0, 24, 32).unwrap();
        let cube = Mesh::cube(0.4);
        PickScene::build(&[
            (&sphere, Mat4::IDENTITY),
            (&cube, Mat4::from_translation(Vec3::new(1.5, 0.0, 0.0))),
        ])
        .unwrap()
    }

    /// Every field the camera scene uses: the same mesh and triangle, the same point and
    /// distance, the same barycentric weights.
    fn same_answer(a: Option<PickHit>, b: Option<PickHit>) -> bool {
        match (a, b) {
            (Some(a), Some(b)) => {
                a.mesh == b.mesh
                    && a.triangle == b.triangle
                    && (a.distance - b.distance).abs() < 1e-5
                    && (a.point - b.point).length() < 1e-5
                    && (a.barycentric - b.barycentric).length() < 1e-4
            }
            (None, None) => true,
            _ => false,
        }
    }

    #[test]
    fn packets_agree_with_single_rays_coherent_or_not() {
        let scene = test_scene();
        // incoherent rays forced through the packet traversal: slow there, still exact
        let rays = random_rays(1600, 7, 4.0, 1.2);
        let mut stack = Vec::new();
        let mut hits = [None; PACKET];
        let mut compared = 0;
        for chunk in rays.chunks(PACKET) {
            let pairs: Vec<_> = chunk.iter().map(|r| (r.origin, r.direction)).collect();
            scene.bvh.cast_packet(&pairs, &mut stack, &mut hits);
            for (r, h) in chunk.iter().zip(&hits) {
                let packet = h.map(|h| scene.pick_hit(r, h));
                assert!(same_answer(packet, scene.cast(r)), "{r:?}: {packet:?}");
                compared += 1;
            }
        }
        assert_eq!(compared, rays.len());
        // cast_many picks packets or single rays per chunk; both must give cast's answers
        let cam = GpuCamera {
            eye: Vec3::new(0.7, 0.4, 3.0),
            ..Default::default()
        };
        let pipe = GpuPipeline::new(&cam, 64, 48).unwrap();
        let mut mixed: Vec<Ray<Vec3>> = (0..48)
            .flat_map(|y| (0..64).map(move |x| (x, y)))
            .map(|(x, y)| {
                pipe.pixel_ray(Vec2::new(x as f32 + 0.5, y as f32 + 0.5))
                    .unwrap()
            })
            .collect();
        mixed.extend(random_rays(333, 8, 4.0, 1.2));
        assert!(scene.cast_many(&[]).is_empty());
        let one = GpuPipeline::new(&cam, 1, 1).unwrap();
        assert_eq!(scene.pick_image(&one).unwrap().len(), 1);
        let many = scene.cast_many(&mixed);
        assert_eq!(many.len(), mixed.len());
        let mut hit = 0;
        for (r, h) in mixed.iter().zip(&many) {
            assert!(same_answer(*h, scene.cast(r)), "{r:?}");
            hit += h.is_some() as usize;
        }
        assert!(hit > 1000, "{hit}");
    }

    #[test]
    fn pick_image_is_every_pixel_picked() {
        let scene = test_scene();
        // odd sizes leave partial tiles at the right and bottom; the on-axis eye makes x and
        // y directions change sign inside tiles (the packet's unbounded-axis case)
        for (eye, w, h) in [
            (Vec3::new(0.0, 0.0, 3.5), 37, 23),
            (Vec3::new(2.5, 1.0, -2.0), 64, 41),
        ] {
            let cam = GpuCamera {
                eye,
                ..Default::default()
            };
            let pipe = GpuPipeline::new(&cam, w, h).unwrap();
            let img = scene.pick_image(&pipe).unwrap();
            assert_eq!(img.len(), (w * h) as usize);
            let mut hits = 0;
            for y in 0..h {
                for x in 0..w {
                    let ray = pipe
                        .pixel_ray(Vec2::new(x as f32 + 0.5, y as f32 + 0.5))
                        .unwrap();
                    let got = img[(y * w + x) as usize];
                    assert!(
                        same_answer(got, scene.cast_brute_force(&ray)),
                        "pixel ({x}, {y}): {got:?}"
                    );
                    hits += got.is_some() as usize;
                }
            }
            assert!(hits > (w * h) as usize / 10, "{hits}");
        }
    }

    #[test]
    fn bvh_agrees_with_brute_force() {
        let sphere = Mesh::uv_sphere(1.0, 24, 32).unwrap();
        let cube = Mesh::cube(0.4);
        let scene = PickScene::build(&[
            (&sphere, Mat4::IDENTITY),
            (&cube, Mat4::from_translation(Vec3::new(1.5, 0.0, 0.0))),
        ])
        .unwrap();
        let mut s = SplitMix64::new(12345);
        let mut rnd = || s.range_f32(-1.0, 1.0);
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

    /// The bench's workload in small: 20 000 incoherent rays through `cast_many` (the
    /// packet path `bvh/cast_100k` measures) against a 6144-triangle sphere each give the
    /// brute-force answer: hit or miss, the same triangle (another only at a shared edge or
    /// corner, at the same distance) and the distance within 1e-4 relative.
    #[test]
    fn cast_many_agrees_with_brute_force_on_20000_rays() {
        let sphere = Mesh::uv_sphere(1.0, 48, 64).unwrap();
        let scene = PickScene::build(&[(&sphere, Mat4::IDENTITY)]).unwrap();
        let mut s = SplitMix64::new(99);
        let mut rnd = || s.range_f32(-1.0, 1.0);
        let rays: Vec<Ray<Vec3>> = (0..20_000)
            .filter_map(|_| {
                Ray::through(
                    Vec3::new(rnd(), rnd(), rnd()).normalize() * 3.0,
                    Vec3::new(rnd(), rnd(), rnd()) * 0.8,
                )
                .ok()
            })
            .collect();
        assert!(rays.len() > 19_900);
        let (mut hits, mut ties) = (0, 0);
        for (ray, got) in rays.iter().zip(scene.cast_many(&rays)) {
            match (got, scene.cast_brute_force(ray)) {
                (Some(a), Some(b)) => {
                    hits += 1;
                    assert!(
                        (a.distance - b.distance).abs() <= 1e-4 * b.distance,
                        "{a:?} vs {b:?}"
                    );
                    if a.triangle != b.triangle {
                        assert!((a.distance - b.distance).abs() <= 1e-6, "{a:?} vs {b:?}");
                        ties += 1;
                    }
                }
                (None, None) => {}
                other => panic!("cast_many and brute force disagree: {other:?}"),
            }
        }
        assert!(hits > 5000 && ties < 10, "{hits} hits, {ties} ties");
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
