//! Loading models: OBJ (+MTL) through tobj, glTF 2.0 (.gltf with embedded or external
//! buffers, .glb) through gltf. Errors name the file and the problem; nothing panics on
//! malformed input.
//!
//! One family, by where the model comes from: [`load_model`] (a path, the format by its
//! extension), [`load_model_files`] (files in memory: a browser's multi-file picker, the
//! model with its MTL, textures or buffers) and [`load_model_bytes`] (one file's bytes);
//! [`load_obj`], [`load_gltf`] and [`load_gltf_bytes`] for one format;
//! [`load_gltf_document`] for a document `cgar-gltf` has read already.

use std::path::Path;

use cgar_math::geometry::Aabb;
use glam::{Mat4, Vec3, Vec4};

pub use cgar_gltf::FileSet;

use crate::error::{RenderError, Result};
use crate::mesh::Mesh;
use crate::renderer::Material;

/// A mesh with its place in the scene and its material.
#[derive(Debug, Clone, PartialEq)]
pub struct LoadedMesh {
    /// Object or node name.
    pub name: String,
    /// The geometry in object coordinates.
    pub mesh: Mesh,
    /// Its model matrix (the node hierarchy's product for glTF; identity for OBJ).
    pub world_from_object: Mat4,
    /// Its material.
    pub material: Material,
    /// The base-colour texture (sRGB RGBA8), shared between meshes that use the same image.
    pub texture: Option<std::sync::Arc<image::RgbaImage>>,
}

fn load_err(file: &Path, problem: impl Into<String>) -> RenderError {
    RenderError::Load {
        file: file.display().to_string(),
        problem: problem.into(),
    }
}

fn obj_err(file: &Path, source: tobj::LoadError) -> RenderError {
    RenderError::Obj {
        file: file.display().to_string(),
        source,
    }
}

/// Loads `.obj`, `.gltf` or `.glb` by extension.
pub fn load_model(path: impl AsRef<Path>) -> Result<Vec<LoadedMesh>> {
    let path = path.as_ref();
    match model_format(&path.to_string_lossy()) {
        Some(ModelFormat::Obj) => load_obj(path),
        Some(ModelFormat::Gltf) => load_gltf(path),
        None => Err(load_err(
            path,
            "unknown model format (expected .obj, .gltf or .glb)",
        )),
    }
}

/// Loads an OBJ file (triangulated, one index per vertex); MTL diffuse colours (`Kd`) become
/// base colours and diffuse textures (`map_Kd`, PNG or JPEG, resolved against the OBJ's folder)
/// base-colour textures, each image decoded once; missing normals are computed. A missing MTL
/// file leaves the default material; a texture the MTL names but that cannot be read is an
/// error naming it.
///
/// ```
/// use cgar_render::loaders::load_obj;
/// use cgar_render::mesh::Mesh;
/// // write a cube, load it back
/// let path = std::env::temp_dir().join(format!("cgar-doc-cube-{}.obj", std::process::id()));
/// std::fs::write(&path, Mesh::cube(0.5).to_obj("cube"))?;
/// let meshes = load_obj(&path)?;
/// assert_eq!(meshes[0].mesh.triangle_count(), 12);
/// assert!(meshes[0].texture.is_none());
/// # std::fs::remove_file(&path)?;
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn load_obj(path: impl AsRef<Path>) -> Result<Vec<LoadedMesh>> {
    let path = path.as_ref();
    let (models, materials) =
        tobj::load_obj(path, &tobj::GPU_LOAD_OPTIONS).map_err(|e| obj_err(path, e))?;
    // A missing or broken MTL file is not fatal: the meshes keep the default material.
    let materials = materials.unwrap_or_default();
    let folder = path.parent().unwrap_or(Path::new(""));
    let mut textures: Vec<Option<std::sync::Arc<image::RgbaImage>>> = Vec::new();
    for mat in &materials {
        textures.push(match &mat.diffuse_texture {
            Some(name) => Some(obj_texture(path, folder, name)?),
            None => None,
        });
    }
    obj_meshes(path, models, &materials, &textures)
}

/// [`load_model`] for one file held in memory (bytes from a browser's file picker or a
/// drop): `.obj` (alone it has no MTL or textures, so the meshes keep the default material),
/// `.gltf` or `.glb` (buffers and images embedded), chosen by `name`'s extension. `name`
/// stands for the file in errors. With the files beside it: [`load_model_files`].
///
/// ```
/// use cgar_render::loaders::load_model_bytes;
/// use cgar_render::mesh::Mesh;
/// let obj = Mesh::cube(0.5).to_obj("cube");
/// let meshes = load_model_bytes("cube.obj", obj.as_bytes())?;
/// assert_eq!(meshes[0].mesh.triangle_count(), 12);
/// assert!(load_model_bytes("cube.stl", b"solid").is_err());
/// # Ok::<(), cgar_render::error::RenderError>(())
/// ```
pub fn load_model_bytes(name: &str, bytes: &[u8]) -> Result<Vec<LoadedMesh>> {
    let mut files = FileSet::new();
    files.insert(name, bytes.to_vec());
    load_model_files(&files)
}

/// The model among files held in memory, with the files it names taken from the others: an
/// OBJ's MTL and its `map_Kd` textures, a `.gltf`'s buffers and images (a browser's
/// multi-file picker gives bare names, so references are matched by file name; see
/// [`FileSet`]). Exactly one of the files must be a model (`.obj`, `.gltf`, `.glb`). As with
/// [`load_obj`], a missing MTL leaves the default material and a texture the MTL names but
/// the files lack is an error naming it.
///
/// ```
/// use cgar_render::loaders::{FileSet, load_model_files};
/// use cgar_render::mesh::Mesh;
/// let obj = format!("mtllib cube.mtl\nusemtl red\n{}", Mesh::cube(0.5).to_obj("cube"));
/// let mut files = FileSet::new();
/// files.insert("cube.obj", obj.into_bytes());
/// files.insert("cube.mtl", b"newmtl red\nKd 1 0 0\n".to_vec());
/// let meshes = load_model_files(&files)?;
/// assert_eq!(meshes[0].material.base_color.to_array(), [1.0, 0.0, 0.0, 1.0]);
/// # Ok::<(), cgar_render::error::RenderError>(())
/// ```
pub fn load_model_files(files: &FileSet) -> Result<Vec<LoadedMesh>> {
    let models: Vec<(&str, ModelFormat)> = files
        .names()
        .filter_map(|n| model_format(n).map(|f| (n, f)))
        .collect();
    let (name, format) = match models.as_slice() {
        [one] => *one,
        [] => {
            let names = files.names().collect::<Vec<_>>().join(", ");
            return Err(load_err(
                Path::new(if names.is_empty() {
                    "(no file)"
                } else {
                    &names
                }),
                "unknown model format (expected .obj, .gltf or .glb)",
            ));
        }
        several => {
            let names: Vec<&str> = several.iter().map(|(n, _)| *n).collect();
            return Err(load_err(
                Path::new(&names.join(", ")),
                "more than one model among the files: choose one model with its own files",
            ));
        }
    };
    let path = Path::new(name);
    let bytes = files.get(name).unwrap_or_default();
    match format {
        ModelFormat::Obj => {
            let (models, materials) = tobj::load_obj_buf(
                &mut std::io::Cursor::new(bytes),
                &tobj::GPU_LOAD_OPTIONS,
                |mtl| match files.get(&mtl.to_string_lossy()) {
                    Some(b) => tobj::load_mtl_buf(&mut std::io::Cursor::new(b)),
                    None => Err(tobj::LoadError::OpenFileFailed),
                },
            )
            .map_err(|e| obj_err(path, e))?;
            // as from a folder: a missing or broken MTL leaves the default material
            let materials = materials.unwrap_or_default();
            let mut textures = Vec::new();
            for mat in &materials {
                textures.push(match &mat.diffuse_texture {
                    Some(statement) => {
                        let file = texture_file(statement);
                        let bytes = files.get(file).ok_or_else(|| {
                            load_err(
                                path,
                                format!("texture {file} (map_Kd): not among the files given"),
                            )
                        })?;
                        let img = image::load_from_memory(bytes)
                            .map_err(|e| load_err(path, format!("texture {file} (map_Kd): {e}")))?;
                        Some(std::sync::Arc::new(img.to_rgba8()))
                    }
                    None => None,
                });
            }
            obj_meshes(path, models, &materials, &textures)
        }
        ModelFormat::Gltf => {
            let doc = cgar_gltf::GltfDocument::from_files(files, name)?;
            load_gltf_document(&doc, name)
        }
    }
}

/// The model formats, by extension.
#[derive(Clone, Copy)]
enum ModelFormat {
    Obj,
    Gltf,
}

fn model_format(name: &str) -> Option<ModelFormat> {
    let ext = Path::new(name)
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("obj") => Some(ModelFormat::Obj),
        Some("gltf") | Some("glb") => Some(ModelFormat::Gltf),
        _ => None,
    }
}

/// The file of an MTL `map_Kd` statement, which may carry options before it
/// (`map_Kd -s 1 1 1 wood.png`): its last word.
fn texture_file(statement: &str) -> &str {
    statement.split_whitespace().last().unwrap_or(statement)
}

/// tobj's models as meshes, with their materials' colours and textures.
fn obj_meshes(
    path: &Path,
    models: Vec<tobj::Model>,
    materials: &[tobj::Material],
    textures: &[Option<std::sync::Arc<image::RgbaImage>>],
) -> Result<Vec<LoadedMesh>> {
    let mut out = Vec::new();
    for m in models {
        let p = &m.mesh.positions;
        if p.len() % 3 != 0 {
            return Err(load_err(
                path,
                format!("object {}: position data is not xyz triples", m.name),
            ));
        }
        let positions: Vec<Vec3> = p
            .chunks_exact(3)
            .map(|c| Vec3::new(c[0], c[1], c[2]))
            .collect();
        let normals: Vec<Vec3> = if m.mesh.normals.len() == p.len() {
            m.mesh
                .normals
                .chunks_exact(3)
                .map(|c| Vec3::new(c[0], c[1], c[2]).normalize_or(Vec3::Y))
                .collect()
        } else {
            Vec::new()
        };
        if m.mesh.indices.is_empty() {
            continue; // points or lines only
        }
        let n_verts = positions.len();
        let mut mesh = Mesh::new(positions, normals, m.mesh.indices.clone())
            .map_err(|e| load_err(path, format!("object {}: {e}", m.name)))?;
        if m.mesh.texcoords.len() == 2 * n_verts {
            // OBJ's v runs upwards, texture rows downwards
            let uvs = m
                .mesh
                .texcoords
                .chunks_exact(2)
                .map(|c| glam::Vec2::new(c[0], 1.0 - c[1]))
                .collect();
            mesh = mesh
                .with_uvs(uvs)
                .map_err(|e| load_err(path, e.to_string()))?;
        }
        let mut material = Material::default();
        if let Some(d) = m
            .mesh
            .material_id
            .and_then(|i| materials.get(i))
            .and_then(|mat| mat.diffuse)
        {
            material.base_color = Vec4::new(d[0], d[1], d[2], 1.0);
        }
        let texture = m
            .mesh
            .material_id
            .and_then(|i| textures.get(i).cloned().flatten());
        out.push(LoadedMesh {
            name: m.name,
            mesh,
            world_from_object: Mat4::IDENTITY,
            material,
            texture,
        });
    }
    if out.is_empty() {
        return Err(load_err(path, "no triangles in the file"));
    }
    Ok(out)
}

/// Reads an MTL `map_Kd` image from the OBJ's folder.
fn obj_texture(
    obj: &Path,
    folder: &Path,
    statement: &str,
) -> Result<std::sync::Arc<image::RgbaImage>> {
    let file = folder.join(texture_file(statement));
    let img = image::open(&file)
        .map_err(|e| load_err(obj, format!("texture {} (map_Kd): {e}", file.display())))?;
    Ok(std::sync::Arc::new(img.to_rgba8()))
}

/// Loads the default scene of a glTF file through `cgar-gltf`: every triangle primitive under
/// every node of the scene, with the node hierarchy's model matrix, base colour factor and
/// texture. Every index and byte range is checked before the gltf crate reads, so malformed
/// files are errors naming the fault, never panics.
///
/// ```
/// use cgar_render::loaders::load_gltf;
/// use cgar_render::math::glam::{Mat4, Vec3};
/// // one triangle under a node moved by (0, 0, -2); the buffer is 3 positions, base64
/// let gltf = r#"{"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
///   "nodes": [{"mesh": 0, "name": "tri", "translation": [0, 0, -2]}],
///   "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
///   "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
///                  "min": [0, 0, 0], "max": [1, 1, 0]}],
///   "bufferViews": [{"buffer": 0, "byteLength": 36}],
///   "buffers": [{"byteLength": 36,
///     "uri": "data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA"}]}"#;
/// let path = std::env::temp_dir().join(format!("cgar-doc-tri-{}.gltf", std::process::id()));
/// std::fs::write(&path, gltf)?;
/// let meshes = load_gltf(&path)?;
/// assert_eq!((meshes.len(), meshes[0].name.as_str()), (1, "tri"));
/// assert_eq!(meshes[0].mesh.positions[1], Vec3::X); // object coordinates
/// assert_eq!(meshes[0].world_from_object, Mat4::from_translation(Vec3::new(0.0, 0.0, -2.0)));
/// assert_eq!(meshes[0].mesh.normals[0], Vec3::Z); // computed: the file has none
/// # std::fs::remove_file(&path)?;
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
pub fn load_gltf(path: impl AsRef<Path>) -> Result<Vec<LoadedMesh>> {
    let path = path.as_ref();
    let doc = cgar_gltf::GltfDocument::load(path)?;
    load_gltf_document(&doc, &path.display().to_string())
}

/// [`load_gltf`] for a file held in memory (an embedded asset, bytes from a browser's file
/// picker); buffers and images must be embedded. `name` stands for the file in errors.
pub fn load_gltf_bytes(name: &str, bytes: &[u8]) -> Result<Vec<LoadedMesh>> {
    let doc = cgar_gltf::GltfDocument::from_slice(bytes, name)?;
    load_gltf_document(&doc, name)
}

/// The drawable meshes of a document `cgar-gltf` has read: the default scene (or the first)
/// walked from its roots, triangle primitives only. `file` names the source in errors.
pub fn load_gltf_document(doc: &cgar_gltf::GltfDocument, file: &str) -> Result<Vec<LoadedMesh>> {
    let path = Path::new(file);
    let images: Vec<std::sync::Arc<image::RgbaImage>> = doc
        .images
        .iter()
        .map(|im| {
            image::RgbaImage::from_raw(im.width, im.height, im.rgba.clone())
                .map(std::sync::Arc::new)
                .ok_or_else(|| load_err(path, "texture size mismatch"))
        })
        .collect::<Result<_>>()?;
    let roots = doc
        .scene
        .as_ref()
        .ok_or_else(|| load_err(path, "the file has no scene"))?;
    let world = doc.world_from_node();
    let mut out = Vec::new();
    // depth first from the roots, as the scene lists them
    let mut stack: Vec<usize> = roots.clone();
    while let Some(n) = stack.pop() {
        let node = &doc.nodes[n];
        if let Some(m) = node.mesh {
            let mesh = &doc.meshes[m];
            for prim in &mesh.primitives {
                if prim.topology != cgar_gltf::Topology::Triangles {
                    continue;
                }
                let mut geometry = Mesh::new(
                    prim.positions.clone(),
                    prim.normals.clone(),
                    prim.indices.clone(),
                )
                .map_err(|e| load_err(path, e.to_string()))?;
                if !prim.uvs.is_empty() {
                    geometry = geometry
                        .with_uvs(prim.uvs.clone())
                        .map_err(|e| load_err(path, e.to_string()))?;
                }
                let material = prim.material.map(|i| &doc.materials[i]);
                let texture = material
                    .and_then(|m| m.base_color_image)
                    .and_then(|i| images.get(i).cloned());
                let base_color = material.map_or(Vec4::ONE, |m| m.base_color);
                let name = if node.name.is_empty() {
                    &mesh.name
                } else {
                    &node.name
                };
                out.push(LoadedMesh {
                    name: name.clone(),
                    mesh: geometry,
                    world_from_object: world[n],
                    material: Material {
                        base_color,
                        ..Material::default()
                    },
                    texture,
                });
            }
        }
        stack.extend(node.children.iter().copied());
    }
    if out.is_empty() {
        return Err(load_err(path, "no triangle meshes in the default scene"));
    }
    Ok(out)
}

/// The world-space bounding box of loaded meshes.
pub fn bounds(meshes: &[LoadedMesh]) -> Option<Aabb<Vec3>> {
    Aabb::from_points(meshes.iter().flat_map(|m| {
        m.mesh
            .positions
            .iter()
            .map(move |p| m.world_from_object.transform_point3(*p))
    }))
    .ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A shipped model: `$CGAR_ASSETS/rel`, else the repository's `assets/models/rel`. A
    use cgar_gltf::test_support::model_path as asset;

    /// Bytes in memory load as the file does, by extension (any case): the Box is one mesh
    /// of 24 vertices and 12 triangles under its file's y-up node matrix; an OBJ keeps the
    /// normals it gives (here all +x, which no computed normal of a cube would be); an unknown
    /// extension is an error.
    #[test]
    fn model_bytes_load_as_their_files_do() {
        for rel in [
            "Box/Box.gltf",
            "BoxTextured/BoxTextured.gltf",
            "cube-mtl/cube.obj",
        ] {
            let p = asset(rel);
            let bytes = std::fs::read(&p).unwrap();
            let name = rel.rsplit('/').next().unwrap().to_ascii_uppercase();
            let from_bytes = load_model_bytes(&name, &bytes).unwrap();
            let from_file = load_model(&p).unwrap();
            assert_eq!(from_bytes.len(), from_file.len(), "{rel}");
            for (a, b) in from_bytes.iter().zip(&from_file) {
                assert_eq!(a.mesh, b.mesh, "{rel}");
                assert_eq!(a.world_from_object, b.world_from_object, "{rel}");
            }
        }
        let bx =
            load_gltf_bytes("Box.gltf", &std::fs::read(asset("Box/Box.gltf")).unwrap()).unwrap();
        assert_eq!(bx.len(), 1);
        assert_eq!(
            (bx[0].mesh.positions.len(), bx[0].mesh.triangle_count()),
            (24, 12)
        );
        // the file's root matrix turns z-up into y-up: (x, y, z) -> (x, z, -y)
        let m = bx[0].world_from_object;
        assert!(
            (m.transform_vector3(Vec3::Y) - Vec3::new(0.0, 0.0, -1.0)).length() < 1e-6,
            "{m}"
        );
        let obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 1 0 0\nf 1//1 2//1 3//1\n";
        let tri = load_model_bytes("tri.obj", obj.as_bytes()).unwrap();
        assert_eq!(tri[0].mesh.normals, vec![Vec3::X; 3]);
        assert_eq!(tri[0].mesh.positions[1], Vec3::X);
        assert!(load_model_bytes("tri.ply", obj.as_bytes()).is_err());
        assert!(load_model_bytes("noextension", obj.as_bytes()).is_err());
    }

    #[test]
    fn shipped_models_load() {
        for (rel, min_tris) in [
            ("cube-mtl/cube.obj", 12),
            ("spot/spot_triangulated.obj", 5000),
            ("Box/Box.gltf", 12),
            ("BoxTextured/BoxTextured.gltf", 12),
            ("CesiumMan/CesiumMan.gltf", 4000),
        ] {
            let p = asset(rel);
            let meshes = load_model(&p).unwrap_or_else(|e| panic!("{e}"));
            let tris: usize = meshes.iter().map(|m| m.mesh.triangle_count()).sum();
            assert!(tris >= min_tris, "{rel}: {tris} triangles");
            let b = bounds(&meshes).unwrap();
            assert!(b.extent().max_element() > 0.0);
        }
        // the cube's MTL gives its faces colours
        {
            let p = asset("cube-mtl/cube.obj");
            let meshes = load_obj(p).unwrap();
            assert!(
                meshes
                    .iter()
                    .any(|m| m.material.base_color != Material::default().base_color)
            );
        }
    }

    /// Real models against golden images (tolerance as for the lit cube: interior shading
    /// within a few 8-bit steps across drivers, edges absorbed by the 99th percentile).
    #[test]
    fn shipped_models_match_their_golden_images() {
        use crate::golden::{Tolerance, check};
        use crate::renderer::{
            DirectionalLight, DrawItem, Frame, GpuMesh, Renderer, framing_camera,
        };
        let Some(gpu) = crate::gpu::gpu_or_skip("shipped_models_match_their_golden_images") else {
            return;
        };
        let renderer = Renderer::new(&gpu).unwrap();
        for (rel, golden) in [
            ("spot/spot_triangulated.obj", "spot-obj"),
            // the same cow through map_Kd: the texture and its flipped v on the GPU
            ("spot/spot_textured.obj", "spot-textured-obj"),
            ("Box/Box.gltf", "box-gltf"),
            ("BoxTextured/BoxTextured.gltf", "box-textured-gltf"),
        ] {
            let p = asset(rel);
            let meshes = load_model(&p).unwrap();
            let cam = framing_camera(&bounds(&meshes).unwrap(), 45f32.to_radians());
            let pipe = cgar_math::camera::GpuPipeline::new(&cam, 160, 120).unwrap();
            let up: Vec<GpuMesh> = meshes
                .iter()
                .map(|m| GpuMesh::upload(&gpu, &m.mesh).unwrap())
                .collect();
            let textures: Vec<Option<crate::texture::GpuTexture>> = meshes
                .iter()
                .map(|m| {
                    m.texture
                        .as_ref()
                        .map(|t| crate::texture::GpuTexture::upload(&gpu, t).unwrap())
                })
                .collect();
            let items: Vec<DrawItem<'_>> = meshes
                .iter()
                .zip(&up)
                .zip(&textures)
                .map(|((m, g), t)| DrawItem {
                    mesh: g,
                    world_from_object: m.world_from_object,
                    material: m.material,
                    texture: t.as_ref().map(|t| (t, crate::texture::Filter::Trilinear)),
                })
                .collect();
            let img = renderer
                .render(
                    &gpu,
                    &Frame::new(pipe)
                        .with_light(DirectionalLight::default())
                        .with_background(Vec4::new(0.02, 0.02, 0.03, 1.0))
                        .with_items(&items),
                )
                .unwrap();
            check(golden, &img, Tolerance::default()).unwrap_or_else(|e| panic!("{e}"));
        }
    }

    /// OBJ's v runs up from the image's bottom, the GPU's down from its top: a one-triangle
    /// file with `vt 0.25 0.1` loads with uv (0.25, 0.9) at that corner (the others likewise),
    /// positions and the face's order kept.
    #[test]
    fn obj_texture_coordinates_flip_v() {
        let obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0.25 0.1\nvt 1 0\nvt 0 0.75\nf 1/1 2/2 3/3\n";
        let m = load_model_bytes("one.obj", obj.as_bytes()).unwrap();
        let mesh = &m[0].mesh;
        assert_eq!(mesh.triangle_count(), 1);
        let corner = |p: glam::Vec3| {
            let i = mesh.positions.iter().position(|q| *q == p).unwrap();
            mesh.uvs[i]
        };
        let close = |a: glam::Vec2, b: glam::Vec2| (a - b).length() < 1e-6;
        assert!(close(corner(glam::Vec3::ZERO), glam::Vec2::new(0.25, 0.9)));
        assert!(close(corner(glam::Vec3::X), glam::Vec2::new(1.0, 1.0)));
        assert!(close(corner(glam::Vec3::Y), glam::Vec2::new(0.0, 0.25)));
    }

    /// `map_Kd` becomes the texture: spot's MTL names its 1024² PNG, and the texture is that
    /// image, pixel for pixel (decoded independently here); a texture the MTL names but that is
    /// absent is an error naming it.
    #[test]
    fn obj_diffuse_textures_load() {
        let meshes = load_obj(asset("spot/spot_textured.obj")).unwrap();
        assert_eq!(meshes.len(), 1);
        let tex = meshes[0].texture.as_ref().expect("spot's map_Kd");
        let want = image::open(asset("spot/spot_texture.png"))
            .unwrap()
            .to_rgba8();
        assert_eq!(tex.dimensions(), (1024, 1024));
        assert!(**tex == want);
        assert!(meshes[0].mesh.uvs.len() == meshes[0].mesh.positions.len());
        // the same geometry as the untextured file
        let plain = load_obj(asset("spot/spot_triangulated.obj")).unwrap();
        assert_eq!(plain[0].mesh.positions, meshes[0].mesh.positions);
        assert!(plain[0].texture.is_none());

        let dir = std::env::temp_dir().join(format!("cgar-mapkd-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        std::fs::write(
            dir.join("m.mtl"),
            "newmtl a\nKd 1 0 0\nmap_Kd -s 1 1 1 gone.png\n",
        )
        .unwrap();
        std::fs::write(
            dir.join("t.obj"),
            "mtllib m.mtl\nusemtl a\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
        )
        .unwrap();
        let e = load_obj(dir.join("t.obj")).unwrap_err().to_string();
        assert!(e.contains("gone.png") && e.contains("t.obj"), "{e}");
        // once the image is there it loads, its pixels as written
        image::RgbaImage::from_pixel(2, 2, image::Rgba([10, 20, 30, 255]))
            .save(dir.join("gone.png"))
            .unwrap();
        let m = load_obj(dir.join("t.obj")).unwrap();
        let t = m[0].texture.as_ref().unwrap();
        assert_eq!(t.get_pixel(1, 1).0, [10, 20, 30, 255]);
        assert_eq!(m[0].material.base_color, Vec4::new(1.0, 0.0, 0.0, 1.0));
        std::fs::remove_dir_all(&dir).ok();
    }

    /// spot as a multi-file picker gives it (OBJ, MTL and PNG by bare name, in any order)
    /// loads as it does from its folder: the same geometry, material and texture pixels. The
    /// OBJ alone keeps the default material; without the PNG the error names it; two models
    /// or none among the files are refused, naming them.
    #[test]
    fn a_file_set_loads_an_obj_with_its_mtl_and_texture_as_its_folder_does() {
        let read = |rel: &str| std::fs::read(asset(rel)).unwrap();
        let from_folder = load_obj(asset("spot/spot_textured.obj")).unwrap();
        let mut files = FileSet::new();
        files.insert("spot_texture.png", read("spot/spot_texture.png"));
        files.insert("spot_textured.obj", read("spot/spot_textured.obj"));
        files.insert("spot.mtl", read("spot/spot.mtl"));
        let from_files = load_model_files(&files).unwrap();
        assert_eq!(from_files, from_folder);
        assert!(from_files[0].texture.is_some());

        let alone = load_model_bytes("spot_textured.obj", &read("spot/spot_textured.obj")).unwrap();
        assert_eq!(alone[0].mesh, from_folder[0].mesh);
        assert_eq!(alone[0].material, Material::default());
        assert!(alone[0].texture.is_none());

        let no_png: FileSet = [
            ("spot_textured.obj", read("spot/spot_textured.obj")),
            ("spot.mtl", read("spot/spot.mtl")),
        ]
        .into_iter()
        .collect();
        let e = load_model_files(&no_png).unwrap_err().to_string();
        assert!(
            e.contains("spot_texture.png") && e.contains("not among the files given"),
            "{e}"
        );
        let mut two = files.clone();
        two.insert("Box.gltf", read("Box/Box.gltf"));
        let e = load_model_files(&two).unwrap_err().to_string();
        assert!(
            e.contains("spot_textured.obj, Box.gltf") && e.contains("more than one"),
            "{e}"
        );
        let e = load_model_files(&[("spot.mtl", read("spot/spot.mtl"))].into_iter().collect())
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("spot.mtl") && e.contains("unknown model format"),
            "{e}"
        );
        assert!(load_model_files(&FileSet::new()).is_err());
        // a glTF among its images and buffers goes through cgar-gltf's resolution
        let gltf: FileSet = [("BoxTextured.gltf", read("BoxTextured/BoxTextured.gltf"))]
            .into_iter()
            .collect();
        assert_eq!(
            load_model_files(&gltf).unwrap(),
            load_model(asset("BoxTextured/BoxTextured.gltf")).unwrap()
        );
    }

    #[test]
    fn malformed_files_are_errors_naming_the_file() {
        let dir = std::env::temp_dir().join(format!("cgar-load-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let cases: [(&str, &[u8]); 5] = [
            ("bad.obj", b"v 0 0 0\nv 1 0 0\nf 1 2 9\n"),
            ("empty.obj", b"# nothing\n"),
            ("bad.gltf", b"{ not json"),
            (
                "nobuf.gltf",
                br#"{"asset":{"version":"2.0"},"buffers":[{"uri":"missing.bin","byteLength":4}]}"#,
            ),
            ("model.xyz", b"hello"),
        ];
        for (name, data) in cases {
            let p = dir.join(name);
            std::fs::write(&p, data).unwrap();
            let e = load_model(&p).expect_err(name).to_string();
            assert!(e.contains(name), "{e}");
        }
        assert!(load_model(dir.join("absent.obj")).is_err());
    }

    /// The readers' own errors travel as the source: glTF's as a `GltfError`, tobj's as its
    /// `LoadError`, so a caller can tell a broken file from an unreadable one.
    #[test]
    fn load_errors_keep_the_readers_error_as_source() {
        use std::error::Error as _;
        let e = load_model_bytes("bad.gltf", b"{ not json").unwrap_err();
        let source = e.source().expect("a source");
        assert!(
            matches!(
                source.downcast_ref::<cgar_gltf::GltfError>(),
                Some(cgar_gltf::GltfError::Syntax { file, .. }) if file == "bad.gltf"
            ),
            "{source:?}"
        );
        let e = load_model(std::env::temp_dir().join("cgar-absent-model.obj")).unwrap_err();
        let source = e.source().expect("a source");
        assert_eq!(
            source.downcast_ref::<tobj::LoadError>(),
            Some(&tobj::LoadError::OpenFileFailed),
            "{e}"
        );
    }
}
