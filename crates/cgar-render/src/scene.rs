//! A renderable scene: cgar-math's scene graph (Skript 3.2.1) with meshes, materials and
//! textures attached to its nodes, and the lights. [`Renderer::render_scene`] traverses the
//! graph from the identity, multiplying each node's parent_from_node onto its parent's
//! world_from_node exactly as the lecture's traversal does, and draws every attached mesh
//! with the accumulated world_from_object.

use cgar_math::camera::GpuPipeline;
use cgar_math::scene_graph::{NodeId, SceneGraph};
use glam::{Mat4, Vec3, Vec4};
use image::RgbaImage;

use crate::error::{RenderError, Result};
use crate::gpu::Gpu;
use crate::mesh::Mesh;
use crate::renderer::{
    DirectionalLight, DrawItem, GpuMesh, Lights, MAX_POINT_LIGHTS, Material, Overlay, PointLight,
    Renderer,
};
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
    textures: Vec<GpuTexture>,
    drawables: Vec<(NodeId, Drawable)>,
    /// The directional light (and the ambient fraction).
    pub light: DirectionalLight,
    /// Point lights, at most [`MAX_POINT_LIGHTS`].
    pub point_lights: Vec<PointLight>,
}

impl RenderScene {
    /// An empty scene with the default directional light.
    pub fn new() -> Self {
        Self::default()
    }

    /// Uploads a mesh.
    pub fn add_mesh(&mut self, gpu: &Gpu, mesh: &Mesh) -> Result<MeshId> {
        self.meshes.push(GpuMesh::upload(gpu, mesh)?);
        Ok(MeshId(self.meshes.len() - 1))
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
            return Err(RenderError::Mesh(format!("no mesh {}", drawable.mesh.0)));
        }
        if let Some((t, _)) = drawable.texture
            && t.0 >= self.textures.len()
        {
            return Err(RenderError::Mesh(format!("no texture {}", t.0)));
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

impl Renderer {
    /// Renders a [`RenderScene`] from `camera` (eye position `eye` for the specular term).
    pub fn render_scene(
        &self,
        gpu: &Gpu,
        camera: &GpuPipeline,
        eye: Vec3,
        scene: &RenderScene,
        background: Vec4,
        overlay: Overlay<'_>,
    ) -> Result<RgbaImage> {
        if scene.point_lights.len() > MAX_POINT_LIGHTS {
            return Err(RenderError::Mesh(format!(
                "{} point lights (at most {MAX_POINT_LIGHTS})",
                scene.point_lights.len()
            )));
        }
        let lights = Lights {
            directional: scene.light,
            points: &scene.point_lights,
        };
        self.render_lit(
            gpu,
            camera,
            eye,
            &lights,
            background,
            &scene.draw_items(),
            overlay,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::golden::{Tolerance, check};
    use crate::gpu::gpu_or_skip;
    use cgar_math::camera::GpuCamera;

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
        let via_graph = renderer
            .render_scene(
                &gpu,
                &pipe,
                eye,
                &scene,
                Vec4::new(0.1, 0.1, 0.1, 1.0),
                Overlay::default(),
            )
            .unwrap();
        let items = scene.draw_items();
        assert_eq!(items[1].world_from_object, t_root * t_child);
        assert_eq!(
            items[2].world_from_object,
            t_root * t_child * Mat4::from_translation(Vec3::X)
        );
        let flat = renderer
            .render(
                &gpu,
                &pipe,
                eye,
                &scene.light,
                Vec4::new(0.1, 0.1, 0.1, 1.0),
                &items,
            )
            .unwrap();
        assert_eq!(via_graph, flat);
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
        let img = renderer
            .render_scene(
                &gpu,
                &pipe,
                cam.eye,
                &scene,
                Vec4::new(0.0, 0.0, 0.0, 1.0),
                Overlay::default(),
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
        let img = renderer
            .render_scene(
                &gpu,
                &pipe,
                cam.eye,
                &scene,
                Vec4::new(0.0, 0.0, 0.0, 1.0),
                Overlay::default(),
            )
            .unwrap();
        check("point-lights", &img, Tolerance { mean: 1.0, p99: 12 })
            .unwrap_or_else(|e| panic!("{e}"));
        scene.point_lights = vec![PointLight::default(); MAX_POINT_LIGHTS + 1];
        assert!(
            renderer
                .render_scene(&gpu, &pipe, cam.eye, &scene, Vec4::ONE, Overlay::default())
                .is_err()
        );
        scene.point_lights = vec![PointLight {
            range: 0.0,
            ..Default::default()
        }];
        assert!(
            renderer
                .render_scene(&gpu, &pipe, cam.eye, &scene, Vec4::ONE, Overlay::default())
                .is_err()
        );
    }
}
