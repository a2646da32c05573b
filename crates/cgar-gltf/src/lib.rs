//! One checked glTF 2.0 reader for cgar: a `.gltf` (embedded or external buffers) or `.glb`
//! file becomes plain data — nodes with their rest transforms and parents, triangle meshes,
//! materials, images, skins and animation clips — read once, with one set of checks, for the
//! renderer (`cgar-render`'s model loader) and the animation code (`cgar-sim`'s skins) alike.
//! The simulation crate never touches a file: it builds on the [`GltfDocument`] this crate
//! returns.
//!
//! Malformed files are errors that say what is wrong, never panics: before the gltf crate
//! looks at a document, every index of its JSON is checked against its array, every buffer
//! view against its buffer and every accessor against its view (see `check.rs`), so the
//! gltf crate's own validation and readers only ever see what they can handle. A node cycle is
//! reported as a cycle, an accessor that reads past its buffer view as exactly that.
//!
//! ```
//! use cgar_gltf::GltfDocument;
//! // one triangle under a node moved by (0, 0, -2); the buffer is 3 positions, base64
//! let gltf = br#"{"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
//!   "nodes": [{"mesh": 0, "name": "tri", "translation": [0, 0, -2]}],
//!   "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
//!   "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
//!                  "min": [0, 0, 0], "max": [1, 1, 0]}],
//!   "bufferViews": [{"buffer": 0, "byteLength": 36}],
//!   "buffers": [{"byteLength": 36,
//!     "uri": "data:application/octet-stream;base64,AAAAAAAAAAAAAAAAAACAPwAAAAAAAAAAAAAAAAAAgD8AAAAA"}]}"#;
//! let doc = GltfDocument::from_slice(gltf, "tri.gltf")?;
//! assert_eq!(doc.nodes[0].name, "tri");
//! assert_eq!(doc.meshes[0].primitives[0].positions.len(), 3);
//! assert_eq!(doc.meshes[0].primitives[0].indices, [0, 1, 2]); // generated: the file has none
//! assert_eq!(doc.world_from_node()[0].w_axis.z, -2.0);
//!
//! // the same file with the view one byte short: the accessor reads past it
//! let short = std::str::from_utf8(gltf)?.replace(r#""byteLength": 36}],"#, r#""byteLength": 35}],"#);
//! let e = GltfDocument::from_slice(short.as_bytes(), "short.gltf").unwrap_err();
//! assert!(e.to_string().contains("reads past buffer view 0"), "{e}");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

#![warn(missing_docs)]

mod check;
pub mod error;
mod files;
mod read;
#[cfg(any(test, feature = "test-support"))]
pub mod test_support;

use std::path::Path;

use glam::{Mat4, Quat, Vec2, Vec3, Vec4};

pub use error::{GltfError, Result};
pub use files::FileSet;

/// A node of the scene hierarchy with its rest transform.
#[derive(Debug, Clone, PartialEq)]
pub struct Node {
    /// Name (may be empty).
    pub name: String,
    /// Parent node (none for roots). A node has at most one parent and the hierarchy has no
    /// cycle (checked).
    pub parent: Option<usize>,
    /// Child nodes, in file order.
    pub children: Vec<usize>,
    /// Rest translation.
    pub translation: Vec3,
    /// Rest rotation (normalised).
    pub rotation: Quat,
    /// Rest scale.
    pub scale: Vec3,
    /// The mesh drawn at this node.
    pub mesh: Option<usize>,
    /// The skin that deforms that mesh.
    pub skin: Option<usize>,
}

impl Node {
    /// parent_from_node at rest: T · R · S (glTF's order).
    pub fn local_matrix(&self) -> Mat4 {
        Mat4::from_scale_rotation_translation(self.scale, self.rotation, self.translation)
    }
}

/// How a primitive's vertices are assembled.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Topology {
    /// Triangle lists (glTF mode 4, the default).
    Triangles,
    /// Points, lines, strips or fans: read, but not drawn by cgar.
    Other,
}

/// One primitive of a mesh: the attributes cgar uses, each with one entry per vertex (or
/// empty when the file has none).
#[derive(Debug, Clone, PartialEq)]
pub struct Primitive {
    /// How the vertices are assembled.
    pub topology: Topology,
    /// POSITION (finite, checked).
    pub positions: Vec<Vec3>,
    /// NORMAL (finite, checked), or empty.
    pub normals: Vec<Vec3>,
    /// TEXCOORD_0 (normalised integers converted to floats), or empty.
    pub uvs: Vec<Vec2>,
    /// Vertex indices, all below `positions.len()` (checked); generated 0, 1, 2 … when the
    /// file has none. For triangles, a multiple of 3.
    pub indices: Vec<u32>,
    /// JOINTS_0 (indices into the skin's joints), or empty.
    pub joints: Vec<[u16; 4]>,
    /// WEIGHTS_0 (normalised integers converted to floats; finite), or empty.
    pub weights: Vec<[f32; 4]>,
    /// The material, an index into [`GltfDocument::materials`].
    pub material: Option<usize>,
}

/// A mesh: a named list of primitives.
#[derive(Debug, Clone, PartialEq)]
pub struct Mesh {
    /// Name (may be empty).
    pub name: String,
    /// Its primitives.
    pub primitives: Vec<Primitive>,
}

/// The part of a glTF material cgar's Blinn-Phong renderer uses.
#[derive(Debug, Clone, PartialEq)]
pub struct Material {
    /// Name (may be empty).
    pub name: String,
    /// The base colour factor (linear RGBA). glTF's default is white.
    pub base_color: Vec4,
    /// The base-colour texture's image, an index into [`GltfDocument::images`].
    pub base_color_image: Option<usize>,
}

/// A decoded image as 8-bit RGBA (sRGB for colour textures), rows top to bottom.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Image {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width · height · 4` bytes.
    pub rgba: Vec<u8>,
}

/// A skin: its joints and their inverse bind matrices.
#[derive(Debug, Clone, PartialEq)]
pub struct Skin {
    /// Name (may be empty).
    pub name: String,
    /// The node of each joint.
    pub joints: Vec<usize>,
    /// One inverse bind matrix per joint (identity when the file has none; finite, checked).
    pub inverse_bind: Vec<Mat4>,
}

/// Interpolation of an animation sampler.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interpolation {
    /// Hold the previous key.
    Step,
    /// Linear (slerp for rotations).
    Linear,
    /// Cubic Hermite with in/out tangents (three values per key: in-tangent, value,
    /// out-tangent).
    CubicSpline,
}

/// The animated property.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Property {
    /// Translation.
    Translation,
    /// Rotation (quaternion x, y, z, w).
    Rotation,
    /// Scale.
    Scale,
}

/// One animated property of one node.
#[derive(Debug, Clone, PartialEq)]
pub struct Channel {
    /// The target node.
    pub node: usize,
    /// The property.
    pub property: Property,
    /// How keys are interpolated.
    pub interpolation: Interpolation,
    /// Key times in s, finite and non-decreasing (checked).
    pub times: Vec<f32>,
    /// Key values (xyz and 0 for translation and scale, xyzw for rotation); three per key for
    /// cubic splines (checked).
    pub values: Vec<Vec4>,
}

/// An animation clip.
#[derive(Debug, Clone, PartialEq)]
pub struct Animation {
    /// Name (may be empty).
    pub name: String,
    /// Channels. Left out: morph-target weights (cgar does not morph) and channels whose target
    /// path or interpolation glTF 2.0 does not define (an extension's: the schema allows any
    /// string there, and clients skip what they do not know).
    pub channels: Vec<Channel>,
    /// The last key time in s.
    pub duration: f32,
}

/// What to read besides the geometry.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ReadParams {
    /// Decode the images (PNG/JPEG) into [`GltfDocument::images`]. Default true; the
    /// animation code leaves them undecoded.
    pub images: bool,
}

impl Default for ReadParams {
    fn default() -> Self {
        Self { images: true }
    }
}

/// A glTF file as plain data, every index checked: all of it refers only to what exists.
#[derive(Debug, Clone, PartialEq)]
pub struct GltfDocument {
    /// Every node.
    pub nodes: Vec<Node>,
    /// The root nodes of the default scene (or of the first scene); `None` when the file has
    /// no scene.
    pub scene: Option<Vec<usize>>,
    /// Every mesh.
    pub meshes: Vec<Mesh>,
    /// Every material.
    pub materials: Vec<Material>,
    /// Every image, decoded (empty when [`ReadParams::images`] is off).
    pub images: Vec<Image>,
    /// Every skin.
    pub skins: Vec<Skin>,
    /// Every animation.
    pub animations: Vec<Animation>,
}

impl GltfDocument {
    /// Reads a `.gltf` or `.glb` file with everything in it (images decoded); external
    /// buffers and images resolve against the file's folder.
    pub fn load(path: impl AsRef<Path>) -> Result<Self> {
        Self::load_with(path, ReadParams::default())
    }

    /// [`GltfDocument::load`] with [`ReadParams`].
    pub fn load_with(path: impl AsRef<Path>, options: ReadParams) -> Result<Self> {
        let path = path.as_ref();
        let file = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|e| GltfError::Io {
            file: file.clone(),
            message: e.to_string(),
        })?;
        let beside = path
            .parent()
            .map_or(read::Beside::Nothing, read::Beside::Folder);
        read::document(&bytes, &file, beside, options)
    }

    /// Reads a `.gltf` or `.glb` file held in memory (an embedded asset, bytes from a browser's
    /// file picker). Buffers and images must be embedded (`data:` URIs or the GLB chunk):
    /// there is no folder to resolve external ones against. `name` stands for the file in
    /// error messages.
    pub fn from_slice(bytes: &[u8], name: &str) -> Result<Self> {
        Self::from_slice_with(bytes, name, ReadParams::default())
    }

    /// [`GltfDocument::from_slice`] with [`ReadParams`].
    pub fn from_slice_with(bytes: &[u8], name: &str, options: ReadParams) -> Result<Self> {
        read::document(bytes, name, read::Beside::Nothing, options)
    }

    /// Reads the `.gltf` or `.glb` file `name` of `files`, its external buffers and images
    /// from the other files (a browser's multi-file picker: `scene.gltf` with `scene.bin` and
    /// its textures). A file it names that is not among them is an error naming both.
    ///
    /// ```
    /// use cgar_gltf::{FileSet, GltfDocument};
    /// // one triangle whose buffer is a separate file
    /// let gltf = r#"{"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": [0]}],
    ///   "nodes": [{"mesh": 0}], "meshes": [{"primitives": [{"attributes": {"POSITION": 0}}]}],
    ///   "accessors": [{"bufferView": 0, "componentType": 5126, "count": 3, "type": "VEC3",
    ///                  "min": [0, 0, 0], "max": [1, 1, 0]}],
    ///   "bufferViews": [{"buffer": 0, "byteLength": 36}],
    ///   "buffers": [{"byteLength": 36, "uri": "tri.bin"}]}"#;
    /// let bin: Vec<u8> = [0.0f32, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0, 0.0]
    ///     .iter().flat_map(|x| x.to_le_bytes()).collect();
    /// let mut files = FileSet::new();
    /// files.insert("tri.gltf", gltf.as_bytes().to_vec());
    /// assert!(GltfDocument::from_files(&files, "tri.gltf").is_err()); // no tri.bin yet
    /// files.insert("tri.bin", bin);
    /// let doc = GltfDocument::from_files(&files, "tri.gltf")?;
    /// assert_eq!(doc.meshes[0].primitives[0].positions.len(), 3);
    /// # Ok::<(), cgar_gltf::GltfError>(())
    /// ```
    pub fn from_files(files: &FileSet, name: &str) -> Result<Self> {
        Self::from_files_with(files, name, ReadParams::default())
    }

    /// [`GltfDocument::from_files`] with [`ReadParams`].
    pub fn from_files_with(files: &FileSet, name: &str, options: ReadParams) -> Result<Self> {
        let bytes = files.get(name).ok_or_else(|| GltfError::Io {
            file: name.to_string(),
            message: "not among the files given".into(),
        })?;
        read::document(bytes, name, read::Beside::Files(files), options)
    }

    /// world_from_node of every node at rest: the product of the local matrices from its root
    /// down (the hierarchy has no cycle, so every chain ends).
    pub fn world_from_node(&self) -> Vec<Mat4> {
        let mut out: Vec<Option<Mat4>> = vec![None; self.nodes.len()];
        for i in 0..self.nodes.len() {
            // walk up to the first node already known (or a root), then back down
            let mut chain = vec![i];
            let mut up = self.nodes[i].parent;
            while let Some(p) = up {
                if out[p].is_some() {
                    break;
                }
                chain.push(p);
                up = self.nodes[p].parent;
            }
            let mut m = up.and_then(|p| out[p]).unwrap_or(Mat4::IDENTITY);
            for &n in chain.iter().rev() {
                m *= self.nodes[n].local_matrix();
                out[n] = Some(m);
            }
        }
        out.into_iter()
            .map(|m| m.unwrap_or(Mat4::IDENTITY))
            .collect()
    }
}

#[cfg(test)]
mod tests;

/// The README's example, run as a doc test so that it stays true.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
