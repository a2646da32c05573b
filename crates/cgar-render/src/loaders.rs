//! Loading models: OBJ (+MTL) through tobj, glTF 2.0 (.gltf with embedded or external
//! buffers, .glb) through gltf. Errors name the file and the problem; nothing panics on
//! malformed input.

use std::path::Path;

use cgar_math::geometry::Aabb;
use glam::{Mat4, Quat, Vec3, Vec4};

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

/// Loads `.obj`, `.gltf` or `.glb` by extension.
pub fn load_model(path: impl AsRef<Path>) -> Result<Vec<LoadedMesh>> {
    let path = path.as_ref();
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("obj") => load_obj(path),
        Some("gltf") | Some("glb") => load_gltf(path),
        _ => Err(load_err(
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
        tobj::load_obj(path, &tobj::GPU_LOAD_OPTIONS).map_err(|e| load_err(path, e.to_string()))?;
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

/// Reads an MTL `map_Kd` image. The statement may carry options before the file name
/// (`map_Kd -s 1 1 1 wood.png`); the file is its last word.
fn obj_texture(
    obj: &Path,
    folder: &Path,
    statement: &str,
) -> Result<std::sync::Arc<image::RgbaImage>> {
    let name = statement.split_whitespace().last().unwrap_or(statement);
    let file = folder.join(name);
    let img = image::open(&file)
        .map_err(|e| load_err(obj, format!("texture {} (map_Kd): {e}", file.display())))?;
    Ok(std::sync::Arc::new(img.to_rgba8()))
}

/// Loads the default scene of a glTF file: every triangle primitive under every node, with
/// the node hierarchy's model matrix, base colour factor and texture. (The gltf crate itself
/// can panic on some malformed documents — found by fuzzing — so the parse runs under
/// `catch_unwind` and such a panic becomes an error.)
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
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| load_gltf_unguarded(path)))
        .unwrap_or_else(|_| {
            Err(load_err(
                path,
                "the glTF parser panicked on this malformed file",
            ))
        })
}

fn load_gltf_unguarded(path: &Path) -> Result<Vec<LoadedMesh>> {
    let gltf = gltf::Gltf::open(path).map_err(|e| load_err(path, e.to_string()))?;
    let buffers = gltf::import_buffers(&gltf.document, path.parent(), gltf.blob.clone())
        .map_err(|e| load_err(path, e.to_string()))?;
    let doc = &gltf.document;
    let images: Vec<std::sync::Arc<image::RgbaImage>> =
        gltf::import_images(doc, path.parent(), &buffers)
            .map_err(|e| load_err(path, e.to_string()))?
            .into_iter()
            .map(|d| to_rgba(path, d).map(std::sync::Arc::new))
            .collect::<Result<_>>()?;
    let scene = doc
        .default_scene()
        .or_else(|| doc.scenes().next())
        .ok_or_else(|| load_err(path, "the file has no scene"))?;
    let mut out = Vec::new();
    let mut stack: Vec<(gltf::Node<'_>, Mat4, usize)> =
        scene.nodes().map(|n| (n, Mat4::IDENTITY, 0)).collect();
    while let Some((node, parent, depth)) = stack.pop() {
        if depth > 256 {
            return Err(load_err(
                path,
                "the node hierarchy is deeper than 256 (a cycle?)",
            ));
        }
        let (t, r, s) = node.transform().decomposed();
        let world = parent
            * Mat4::from_scale_rotation_translation(
                Vec3::from(s),
                Quat::from_array(r).normalize(),
                Vec3::from(t),
            );
        if let Some(mesh) = node.mesh() {
            for prim in mesh.primitives() {
                if prim.mode() != gltf::mesh::Mode::Triangles {
                    continue;
                }
                {
                    use gltf::accessor::{DataType as T, Dimensions as D};
                    check_accessor(
                        path,
                        prim.get(&gltf::Semantic::Positions),
                        D::Vec3,
                        &[T::F32],
                        "POSITION",
                    )?;
                    check_accessor(
                        path,
                        prim.get(&gltf::Semantic::Normals),
                        D::Vec3,
                        &[T::F32],
                        "NORMAL",
                    )?;
                    check_accessor(
                        path,
                        prim.get(&gltf::Semantic::TexCoords(0)),
                        D::Vec2,
                        &[T::F32, T::U8, T::U16],
                        "TEXCOORD_0",
                    )?;
                    check_accessor(
                        path,
                        prim.indices(),
                        D::Scalar,
                        &[T::U8, T::U16, T::U32],
                        "index",
                    )?;
                }
                let reader = prim.reader(|b| buffers.get(b.index()).map(|d| &d.0[..]));
                let positions: Vec<Vec3> = reader
                    .read_positions()
                    .ok_or_else(|| load_err(path, "a primitive has no POSITION"))?
                    .map(Vec3::from)
                    .collect();
                let normals: Vec<Vec3> = reader
                    .read_normals()
                    .map(|n| n.map(Vec3::from).collect())
                    .unwrap_or_default();
                let indices: Vec<u32> = match reader.read_indices() {
                    Some(i) => i.into_u32().collect(),
                    None => (0..positions.len() as u32).collect(),
                };
                let uvs: Vec<glam::Vec2> = reader
                    .read_tex_coords(0)
                    .map(|t| t.into_f32().map(glam::Vec2::from).collect())
                    .unwrap_or_default();
                let mut m = Mesh::new(positions, normals, indices)
                    .map_err(|e| load_err(path, e.to_string()))?;
                if !uvs.is_empty() {
                    m = m.with_uvs(uvs).map_err(|e| load_err(path, e.to_string()))?;
                }
                let pbr = prim.material().pbr_metallic_roughness();
                let texture = pbr
                    .base_color_texture()
                    .and_then(|t| images.get(t.texture().source().index()).cloned());
                let c = pbr.base_color_factor();
                let material = Material {
                    base_color: Vec4::from(c),
                    ..Material::default()
                };
                out.push(LoadedMesh {
                    name: node.name().or(mesh.name()).unwrap_or_default().to_string(),
                    mesh: m,
                    world_from_object: world,
                    material,
                    texture,
                });
            }
        }
        for child in node.children() {
            stack.push((child, world, depth + 1));
        }
    }
    if out.is_empty() {
        return Err(load_err(path, "no triangle meshes in the default scene"));
    }
    Ok(out)
}

fn to_rgba(path: &Path, d: gltf::image::Data) -> Result<image::RgbaImage> {
    use gltf::image::Format;
    let n = (d.width * d.height) as usize;
    let px = &d.pixels;
    let rgba: Vec<u8> = match d.format {
        Format::R8G8B8A8 if px.len() == 4 * n => px.clone(),
        Format::R8G8B8 if px.len() == 3 * n => px
            .chunks_exact(3)
            .flat_map(|c| [c[0], c[1], c[2], 255])
            .collect(),
        Format::R8G8 if px.len() == 2 * n => px
            .chunks_exact(2)
            .flat_map(|c| [c[0], c[0], c[0], c[1]])
            .collect(),
        Format::R8 if px.len() == n => px.iter().flat_map(|&c| [c, c, c, 255]).collect(),
        other => {
            return Err(load_err(
                path,
                format!("unsupported texture format {other:?}"),
            ));
        }
    };
    image::RgbaImage::from_raw(d.width, d.height, rgba)
        .ok_or_else(|| load_err(path, "texture size mismatch"))
}

/// Checks an accessor's shape before the gltf crate reads it (its readers assume the types the
/// specification prescribes and assert on others).
fn check_accessor(
    file: &Path,
    accessor: Option<gltf::Accessor<'_>>,
    dims: gltf::accessor::Dimensions,
    types: &[gltf::accessor::DataType],
    what: &str,
) -> Result<()> {
    let Some(a) = accessor else { return Ok(()) };
    if a.dimensions() != dims || !types.contains(&a.data_type()) {
        return Err(load_err(
            file,
            format!(
                "{what} accessor {} is {:?} {:?}, expected {dims:?} of {types:?}",
                a.index(),
                a.dimensions(),
                a.data_type()
            ),
        ));
    }
    if a.view().is_none() && a.sparse().is_none() {
        return Err(load_err(
            file,
            format!("{what} accessor {} has no data", a.index()),
        ));
    }
    Ok(())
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
    use std::path::PathBuf;

    /// A shipped model: `$CGAR_ASSETS/rel`, else the repository's `assets/models/rel`. A
    /// missing file fails the test: nothing is skipped.
    fn asset(rel: &str) -> PathBuf {
        let dir = std::env::var_os("CGAR_ASSETS").map_or_else(
            || PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../assets/models"),
            PathBuf::from,
        );
        let p = dir.join(rel);
        assert!(
            p.exists(),
            "{} is missing (assets/models/ ships it)",
            p.display()
        );
        p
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
            check(golden, &img, Tolerance { mean: 1.0, p99: 12 }).unwrap_or_else(|e| panic!("{e}"));
        }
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
}
