//! A renderable scene: cgar-math's scene graph (Skript 3.2.1) with meshes, materials and
//! textures attached to its nodes, and the lights. [`RenderScene::draw_items`] traverses the
//! graph from the identity, multiplying each node's parent_from_node onto its parent's
//! world_from_node exactly as the lecture's traversal does, and draws every attached mesh
//! with the accumulated world_from_object.
//!
//! A loaded model becomes a scene in one call ([`RenderScene::from_loaded`]), and a scene
//! frames itself ([`RenderScene::framing_camera`]), so a headless picture of any OBJ or glTF
//! file is a handful of lines:
//!
//! ```
//! use cgar_render::color::linear_from_srgb8;
//! use cgar_render::loaders::load_obj;
//! use cgar_render::mesh::Mesh;
//! use cgar_render::renderer::Renderer;
//! use cgar_render::scene::RenderScene;
//! use cgar_render::math::camera::GpuPipeline;
//! # let path = std::env::temp_dir().join(format!("cgar-doc-scene-{}.obj", std::process::id()));
//! # std::fs::write(&path, Mesh::uv_sphere(1.0, 16, 32)?.to_obj("ball"))?;
//! let meshes = load_obj(&path)?; // or load_model: .obj, .gltf, .glb
//! # let Some(gpu) = cgar_render::gpu::gpu_or_skip("the RenderScene doc example") else { return Ok(()) };
//! // let gpu = cgar_render::gpu::Gpu::new()?;
//! let renderer = Renderer::new(&gpu)?;
//! let scene = RenderScene::from_loaded(&gpu, &meshes)?;
//! let camera = scene.framing_camera(45f32.to_radians())?;
//! let pipeline = GpuPipeline::new(&camera, 160, 120)?;
//! let background = linear_from_srgb8([30, 30, 36]);
//! let items = scene.draw_items();
//! let image = renderer.render(&gpu, &scene.frame(pipeline, &items).with_background(background))?;
//! assert_eq!(image.dimensions(), (160, 120));
//! // the ball fills the centre, the corners show the background
//! assert_ne!(image.get_pixel(80, 60).0, [30, 30, 36, 255]);
//! assert_eq!(image.get_pixel(0, 0).0, [30, 30, 36, 255]);
//! # std::fs::remove_file(&path)?;
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use cgar_math::camera::{GpuCamera, GpuPipeline};
use cgar_math::geometry::Aabb;
use cgar_math::scene_graph::{NodeId, SceneGraph};
use glam::{Mat4, Vec3};
use image::RgbaImage;

use crate::error::{RenderError, Result};
use crate::gpu::Gpu;
use crate::loaders::LoadedMesh;
use crate::mesh::Mesh;
use crate::renderer::{DirectionalLight, DrawItem, Frame, GpuMesh, Lights, Material, PointLight};
use crate::texture::{Filter, GpuTexture};

/// Index of a mesh in a [`RenderScene`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct MeshId(pub usize);

/// Index of a texture in a [`RenderScene`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct TextureId(pub usize);

/// What a node draws.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Drawable {
    /// The mesh.
    pub mesh: MeshId,
    /// Its material.
    pub material: Material,
    /// Its base-colour texture and filter, if any.
    pub texture: Option<(TextureId, Filter)>,
}

/// Nodes, the meshes and textures they use, and the lights.
#[derive(Debug, Default)]
pub struct RenderScene {
    /// The node hierarchy.
    pub graph: SceneGraph<Mat4>,
    meshes: Vec<GpuMesh>,
    // each mesh's bounds in object coordinates (None for a mesh without positions)
    mesh_bounds: Vec<Option<Aabb<Vec3>>>,
    textures: Vec<GpuTexture>,
    drawables: Vec<(NodeId, Drawable)>,
    /// The directional light (and the ambient fraction).
    pub light: DirectionalLight,
    /// Point lights, at most [`MAX_POINT_LIGHTS`](crate::renderer::MAX_POINT_LIGHTS).
    pub point_lights: Vec<PointLight>,
}

impl RenderScene {
    /// An empty scene with the default directional light.
    pub fn new() -> Self {
        Self::default()
    }

    /// A scene of loaded meshes ([`crate::loaders`]): one root node per mesh with its
    /// world_from_object, its material, and its texture (trilinear; meshes that share an image
    /// share one upload).
    pub fn from_loaded(gpu: &Gpu, meshes: &[LoadedMesh]) -> Result<Self> {
        let mut scene = Self::new();
        let mut uploaded: Vec<(*const image::RgbaImage, TextureId)> = Vec::new();
        for m in meshes {
            let mesh = scene.add_mesh(gpu, &m.mesh)?;
            let texture = match &m.texture {
                None => None,
                Some(img) => {
                    let key = std::sync::Arc::as_ptr(img);
                    let id = match uploaded.iter().find(|(k, _)| *k == key) {
                        Some((_, id)) => *id,
                        None => {
                            let id = scene.add_texture(gpu, img)?;
                            uploaded.push((key, id));
                            id
                        }
                    };
                    Some((id, Filter::Trilinear))
                }
            };
            let node = scene.add_node(None, &m.name, m.world_from_object)?;
            scene.attach(
                node,
                Drawable {
                    mesh,
                    material: m.material,
                    texture,
                },
            )?;
        }
        Ok(scene)
    }

    /// Uploads a mesh.
    pub fn add_mesh(&mut self, gpu: &Gpu, mesh: &Mesh) -> Result<MeshId> {
        self.meshes.push(GpuMesh::upload(gpu, mesh)?);
        self.mesh_bounds
            .push(Aabb::from_points(mesh.positions.iter().copied()).ok());
        Ok(MeshId(self.meshes.len() - 1))
    }

    /// The world-space bounding box of everything the scene draws (each mesh's box carried by
    /// its node's world_from_object: its eight corners transformed), or `None` when nothing is
    /// attached.
    pub fn bounds(&self) -> Option<Aabb<Vec3>> {
        let mut world = vec![Mat4::IDENTITY; self.graph.len()];
        self.graph.traverse(|id, _, m| world[id.0] = m);
        let corners = self.drawables.iter().flat_map(|(node, d)| {
            let m = world[node.0];
            self.mesh_bounds[d.mesh.0].into_iter().flat_map(move |b| {
                (0..8).map(move |i| {
                    let pick = |bit: usize, lo: f32, hi: f32| if i & bit == 0 { lo } else { hi };
                    m.transform_point3(Vec3::new(
                        pick(1, b.min.x, b.max.x),
                        pick(2, b.min.y, b.max.y),
                        pick(4, b.min.z, b.max.z),
                    ))
                })
            })
        });
        Aabb::from_points(corners).ok()
    }

    /// The scene's lights, as a [`Frame`] takes them.
    pub fn lights(&self) -> Lights<'_> {
        Lights {
            directional: self.light,
            points: &self.point_lights,
        }
    }

    /// A frame of this scene seen through `pipeline`: its lights and `items`, the scene's
    /// [`Self::draw_items`] (made by the caller so that the frame can borrow them).
    pub fn frame<'a>(&'a self, pipeline: GpuPipeline, items: &'a [DrawItem<'a>]) -> Frame<'a> {
        Frame::new(pipeline)
            .with_lights(self.lights())
            .with_items(items)
    }

    /// A camera that frames the whole scene ([`crate::renderer::framing_camera`] on
    /// [`Self::bounds`]) with vertical field of view `fovy` (radians, in (0, π)). Fails for an
    /// empty scene or an invalid `fovy`.
    pub fn framing_camera(&self, fovy: f32) -> Result<GpuCamera> {
        if !(fovy > 0.0 && fovy < core::f32::consts::PI) {
            return Err(cgar_math::MathError::InvalidParameter {
                name: "fovy",
                value: f64::from(fovy),
                reason: "a field of view must lie in (0, π) radians",
            }
            .into());
        }
        let bounds = self.bounds().ok_or(RenderError::EmptyScene)?;
        Ok(crate::renderer::framing_camera(&bounds, fovy))
    }

    /// Uploads a texture (with its mip chain).
    pub fn add_texture(&mut self, gpu: &Gpu, image: &RgbaImage) -> Result<TextureId> {
        self.textures.push(GpuTexture::upload(gpu, image)?);
        Ok(TextureId(self.textures.len() - 1))
    }

    /// Adds a node under `parent` (or a root) with its parent_from_node transform.
    pub fn add_node(
        &mut self,
        parent: Option<NodeId>,
        name: &str,
        parent_from_node: Mat4,
    ) -> Result<NodeId> {
        Ok(match parent {
            Some(p) => self.graph.add_child(p, name, parent_from_node)?,
            None => {
                if !parent_from_node.is_finite() {
                    return Err(cgar_math::MathError::NonFinite {
                        what: "scene node transform",
                    }
                    .into());
                }
                self.graph.add_root(name, parent_from_node)
            }
        })
    }

    /// Attaches a drawable to `node`; fails for unknown nodes, meshes or textures.
    pub fn attach(&mut self, node: NodeId, drawable: Drawable) -> Result<()> {
        self.graph.node(node)?;
        if drawable.mesh.0 >= self.meshes.len() {
            return Err(RenderError::UnknownHandle {
                kind: "mesh",
                index: drawable.mesh.0,
            });
        }
        if let Some((t, _)) = drawable.texture
            && t.0 >= self.textures.len()
        {
            return Err(RenderError::UnknownHandle {
                kind: "texture",
                index: t.0,
            });
        }
        self.drawables.push((node, drawable));
        Ok(())
    }

    /// The draw list: every drawable with its node's accumulated world_from_object.
    pub fn draw_items(&self) -> Vec<DrawItem<'_>> {
        let mut world = vec![Mat4::IDENTITY; self.graph.len()];
        self.graph.traverse(|id, _, m| world[id.0] = m);
        self.drawables
            .iter()
            .map(|(node, d)| DrawItem {
                mesh: &self.meshes[d.mesh.0],
                world_from_object: world[node.0],
                material: d.material,
                texture: d.texture.map(|(t, f)| (&self.textures[t.0], f)),
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::golden::{Tolerance, check};
    use crate::gpu::gpu_or_skip;
    use crate::renderer::{MAX_POINT_LIGHTS, Renderer};
    use cgar_math::camera::GpuCamera;
    use glam::Vec4;

    /// The scene's frame through `pipe` on `background`, read back.
    fn draw(
        renderer: &Renderer,
        gpu: &crate::gpu::Gpu,
        pipe: &GpuPipeline,
        scene: &RenderScene,
        background: Vec4,
    ) -> Result<RgbaImage> {
        let items = scene.draw_items();
        renderer.render(gpu, &scene.frame(*pipe, &items).with_background(background))
    }

    fn camera(w: u32, h: u32) -> (GpuPipeline, Vec3) {
        let cam = GpuCamera {
            eye: Vec3::new(0.0, 3.0, 5.0),
            target: Vec3::new(0.0, 0.5, 0.0),
            ..Default::default()
        };
        (GpuPipeline::new(&cam, w, h).unwrap(), cam.eye)
    }

    /// An arm of two cubes: the child's world transform is parent · child, as in the
    /// lecture's traversal; the scene renders exactly what the flat draw list with those
    /// products renders.
    #[test]
    fn scene_graph_render_equals_the_flat_draw_list() {
        let Some(gpu) = gpu_or_skip("scene_graph_render_equals_the_flat_draw_list") else {
            return;
        };
        let renderer = Renderer::new(&gpu).unwrap();
        let mut scene = RenderScene::new();
        let cube = scene.add_mesh(&gpu, &Mesh::cube(0.3)).unwrap();
        let t_root = Mat4::from_rotation_y(0.6) * Mat4::from_translation(Vec3::new(-1.0, 0.3, 0.0));
        let t_child = Mat4::from_translation(Vec3::new(1.0, 0.0, 0.0)) * Mat4::from_rotation_z(0.8);
        let root = scene.add_node(None, "upper", t_root).unwrap();
        let child = scene.add_node(Some(root), "lower", t_child).unwrap();
        let grandchild = scene
            .add_node(Some(child), "hand", Mat4::from_translation(Vec3::X))
            .unwrap();
        for (n, c) in [(root, 0.9), (child, 0.5), (grandchild, 0.2)] {
            let material = Material {
                base_color: Vec4::new(c, 0.6, 1.0 - c, 1.0),
                ..Default::default()
            };
            scene
                .attach(
                    n,
                    Drawable {
                        mesh: cube,
                        material,
                        texture: None,
                    },
                )
                .unwrap();
        }
        let (pipe, eye) = camera(128, 96);
        let via_graph = draw(
            &renderer,
            &gpu,
            &pipe,
            &scene,
            Vec4::new(0.1, 0.1, 0.1, 1.0),
        )
        .unwrap();
        let items = scene.draw_items();
        assert_eq!(items[1].world_from_object, t_root * t_child);
        assert_eq!(
            items[2].world_from_object,
            t_root * t_child * Mat4::from_translation(Vec3::X)
        );
        // the expectation, built by hand: each cube with the product along its path
        let gpu_cube = GpuMesh::upload(&gpu, &Mesh::cube(0.3)).unwrap();
        let hand: Vec<DrawItem<'_>> = [
            (t_root, 0.9),
            (t_root * t_child, 0.5),
            (t_root * t_child * Mat4::from_translation(Vec3::X), 0.2),
        ]
        .map(|(m, c)| DrawItem {
            mesh: &gpu_cube,
            world_from_object: m,
            material: Material {
                base_color: Vec4::new(c, 0.6, 1.0 - c, 1.0),
                ..Default::default()
            },
            texture: None,
        })
        .to_vec();
        let flat = renderer
            .render(
                &gpu,
                &Frame::new(pipe)
                    .with_light(scene.light)
                    .with_background(Vec4::new(0.1, 0.1, 0.1, 1.0))
                    .with_items(&hand),
            )
            .unwrap();
        assert_eq!(via_graph, flat);
        let _ = eye;
        assert!(
            scene
                .attach(
                    NodeId(99),
                    Drawable {
                        mesh: cube,
                        material: Material::default(),
                        texture: None
                    }
                )
                .is_err()
        );
        assert!(
            scene
                .attach(
                    root,
                    Drawable {
                        mesh: MeshId(5),
                        material: Material::default(),
                        texture: None
                    }
                )
                .is_err()
        );
        assert!(scene.add_node(None, "bad", Mat4::NAN).is_err());
    }

    /// The scene's bounds are the transformed mesh boxes: a unit cube (half 0.5) under a
    /// translation (2, 0, 0) and a child scaled by 3 at (0, 5, 0) span [−1.5, 1.5]×… by hand.
    #[test]
    fn bounds_follow_the_graph() {
        let Some(gpu) = gpu_or_skip("bounds_follow_the_graph") else {
            return;
        };
        let mut scene = RenderScene::new();
        assert!(scene.bounds().is_none());
        assert!(scene.framing_camera(1.0).is_err());
        let cube = scene.add_mesh(&gpu, &Mesh::cube(0.5)).unwrap();
        let a = scene
            .add_node(None, "a", Mat4::from_translation(Vec3::new(2.0, 0.0, 0.0)))
            .unwrap();
        let b = scene
            .add_node(
                Some(a),
                "b",
                Mat4::from_translation(Vec3::new(-2.0, 5.0, 0.0))
                    * Mat4::from_scale(Vec3::splat(3.0)),
            )
            .unwrap();
        let d = Drawable {
            mesh: cube,
            material: Material::default(),
            texture: None,
        };
        scene.attach(a, d).unwrap();
        let only_a = scene.bounds().unwrap();
        assert_eq!(
            (only_a.min, only_a.max),
            (Vec3::new(1.5, -0.5, -0.5), Vec3::new(2.5, 0.5, 0.5))
        );
        scene.attach(b, d).unwrap();
        let both = scene.bounds().unwrap();
        assert_eq!(both.min, Vec3::new(-1.5, -0.5, -1.5));
        assert_eq!(both.max, Vec3::new(2.5, 6.5, 1.5));
        assert!(scene.framing_camera(0.0).is_err());
        assert!(scene.framing_camera(f32::NAN).is_err());
        let cam = scene.framing_camera(1.0).unwrap();
        assert_eq!(cam.target, both.center());
    }

    /// A loaded model becomes one node per mesh; two meshes sharing an image upload it once.
    #[test]
    fn from_loaded_keeps_transforms_materials_and_shared_textures() {
        let Some(gpu) = gpu_or_skip("from_loaded_keeps_transforms_materials_and_shared_textures")
        else {
            return;
        };
        let img = std::sync::Arc::new(image::RgbaImage::from_pixel(
            4,
            4,
            image::Rgba([9, 9, 9, 255]),
        ));
        let red = Material {
            base_color: Vec4::new(1.0, 0.0, 0.0, 1.0),
            ..Default::default()
        };
        let loaded = |x: f32, tex: Option<std::sync::Arc<image::RgbaImage>>| LoadedMesh {
            name: format!("m{x}"),
            mesh: Mesh::cube(0.5),
            world_from_object: Mat4::from_translation(Vec3::new(x, 0.0, 0.0)),
            material: red,
            texture: tex,
        };
        let meshes = [
            loaded(0.0, Some(img.clone())),
            loaded(3.0, Some(img.clone())),
            loaded(-3.0, None),
        ];
        let scene = RenderScene::from_loaded(&gpu, &meshes).unwrap();
        assert_eq!(scene.textures.len(), 1);
        let items = scene.draw_items();
        assert_eq!(items.len(), 3);
        for (item, m) in items.iter().zip(&meshes) {
            assert_eq!(item.world_from_object, m.world_from_object);
            assert_eq!(item.material, red);
            assert_eq!(item.texture.is_some(), m.texture.is_some());
        }
        let b = scene.bounds().unwrap();
        assert_eq!((b.min.x, b.max.x), (-3.5, 3.5));
    }

    /// A floor lit only by a point light (no directional light, no ambient): bright under the
    /// light, falling off with distance, black beyond the range; a golden image of three
    /// coloured point lights.
    #[test]
    fn point_lights_fall_off_and_match_their_golden_image() {
        let Some(gpu) = gpu_or_skip("point_lights_fall_off_and_match_their_golden_image") else {
            return;
        };
        let renderer = Renderer::new(&gpu).unwrap();
        let mut scene = RenderScene::new();
        let floor = scene
            .add_mesh(&gpu, &Mesh::plane(8.0, 32, 1.0).unwrap())
            .unwrap();
        let sphere = scene
            .add_mesh(&gpu, &Mesh::uv_sphere(0.5, 24, 48).unwrap())
            .unwrap();
        let root = scene.add_node(None, "floor", Mat4::IDENTITY).unwrap();
        let ball = scene
            .add_node(
                None,
                "ball",
                Mat4::from_translation(Vec3::new(0.0, 0.5, 0.0)),
            )
            .unwrap();
        let white = Material {
            base_color: Vec4::ONE,
            specular: 0.3,
            shininess: 32.0,
        };
        scene
            .attach(
                root,
                Drawable {
                    mesh: floor,
                    material: white,
                    texture: None,
                },
            )
            .unwrap();
        scene
            .attach(
                ball,
                Drawable {
                    mesh: sphere,
                    material: white,
                    texture: None,
                },
            )
            .unwrap();
        scene.light = DirectionalLight {
            color: Vec3::ZERO,
            ambient: 0.0,
            ..Default::default()
        };
        scene.point_lights = vec![PointLight {
            position: Vec3::new(-1.5, 0.6, 0.0),
            color: Vec3::ONE,
            // E = I cosθ / d² stays below 1 under the light (0.3 / 0.36): no clipping
            intensity: 0.25,
            range: 2.5,
        }];
        let cam = GpuCamera {
            eye: Vec3::new(0.0, 6.0, 0.01),
            target: Vec3::ZERO,
            fovy: 70f32.to_radians(),
            ..Default::default()
        };
        let pipe = GpuPipeline::new(&cam, 160, 120).unwrap();
        let img = draw(
            &renderer,
            &gpu,
            &pipe,
            &scene,
            Vec4::new(0.0, 0.0, 0.0, 1.0),
        )
        .unwrap();
        let at = |x: f32| {
            let px = pipe.project(Vec3::new(x, 0.0, 0.0)).unwrap().pixel;
            img.get_pixel(px.x as u32, px.y as u32).0[0]
        };
        // under the light, half a metre and a metre away, beyond the range
        let (a, b, c, d) = (at(-1.5), at(-1.0), at(-0.5), at(1.5));
        assert!(a > b && b > c && c > 0, "{a} {b} {c}");
        assert_eq!(d, 0, "beyond the range the light is zero");
        // three coloured lights for the golden image
        scene.light.ambient = 0.05;
        scene.point_lights = vec![
            PointLight {
                position: Vec3::new(-1.5, 0.6, 0.8),
                color: Vec3::new(1.0, 0.2, 0.1),
                intensity: 0.5,
                range: 4.0,
            },
            PointLight {
                position: Vec3::new(1.5, 0.6, 0.8),
                color: Vec3::new(0.1, 0.9, 0.2),
                intensity: 0.5,
                range: 4.0,
            },
            PointLight {
                position: Vec3::new(0.0, 0.6, -1.5),
                color: Vec3::new(0.2, 0.3, 1.0),
                intensity: 0.5,
                range: 4.0,
            },
        ];
        let img = draw(
            &renderer,
            &gpu,
            &pipe,
            &scene,
            Vec4::new(0.0, 0.0, 0.0, 1.0),
        )
        .unwrap();
        check("point-lights", &img, Tolerance::default()).unwrap_or_else(|e| panic!("{e}"));
        scene.point_lights = vec![PointLight::default(); MAX_POINT_LIGHTS + 1];
        assert!(draw(&renderer, &gpu, &pipe, &scene, Vec4::ONE).is_err());
        scene.point_lights = vec![PointLight {
            range: 0.0,
            ..Default::default()
        }];
        assert!(draw(&renderer, &gpu, &pipe, &scene, Vec4::ONE).is_err());
    }
}
