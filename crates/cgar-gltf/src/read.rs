//! From bytes to a [`GltfDocument`]: container and JSON, the checks of `check.rs`, then the
//! gltf crate's validation and readers, then the rules the readers do not enforce (counts,
//! index ranges, finite values, one parent per node, no cycle).

use std::path::Path;

use glam::{Mat4, Quat, Vec2, Vec3, Vec4};
use gltf::accessor::{DataType as T, Dimensions as D};

use crate::check::{self, Faults};
use crate::error::{GltfError, Result};
use crate::{
    Animation, Channel, FileSet, GltfDocument, Image, Interpolation, Material, Mesh, Node,
    Primitive, Property, ReadParams, Skin, Topology,
};

/// Where a file's external buffers and images are: a folder, the files given with it in
/// memory, or nowhere (bytes alone: only embedded data).
#[derive(Clone, Copy)]
pub(crate) enum Beside<'a> {
    Folder(&'a Path),
    Files(&'a FileSet),
    Nothing,
}

pub(crate) fn document(
    bytes: &[u8],
    file: &str,
    beside: Beside<'_>,
    options: ReadParams,
) -> Result<GltfDocument> {
    let f = Faults::new(file);
    let syntax = |e: &dyn std::fmt::Display| GltfError::Syntax {
        file: file.to_string(),
        message: e.to_string(),
    };
    let (root, blob): (gltf::json::Root, Option<Vec<u8>>) = if bytes.starts_with(b"glTF") {
        let glb = gltf::binary::Glb::from_slice(bytes).map_err(|e| syntax(&e))?;
        let root = gltf::json::deserialize::from_slice(&glb.json).map_err(|e| syntax(&e))?;
        (root, glb.bin.map(|b| b.into_owned()))
    } else {
        let root = gltf::json::deserialize::from_slice(bytes).map_err(|e| syntax(&e))?;
        (root, None)
    };
    check::version(&root, &f)?;
    check::indices(&root, &f)?;
    let mut root = root;
    let base = match beside {
        Beside::Folder(folder) => Some(folder),
        Beside::Files(files) => {
            inline_files(&mut root, files, file)?;
            None
        }
        Beside::Nothing => None,
    };
    let skipped = check::extension_channels(&mut root);
    let doc = gltf::Document::from_json(root).map_err(|e| f.invalid(e.to_string()))?;
    check::ranges(&doc, &f)?;
    let buffers = gltf::import_buffers(&doc, base, blob).map_err(|e| match e {
        gltf::Error::Io(io) => GltfError::Io {
            file: file.to_string(),
            message: io.to_string(),
        },
        other => f.invalid(other.to_string()),
    })?;
    let get = |b: gltf::Buffer<'_>| buffers.get(b.index()).map(|d| &d.0[..]);

    let nodes = nodes(&doc, &f)?;
    let scene = doc
        .default_scene()
        .or_else(|| doc.scenes().next())
        .map(|s| s.nodes().map(|n| n.index()).collect());
    let mut meshes = Vec::new();
    for m in doc.meshes() {
        let mut primitives = Vec::new();
        for (j, p) in m.primitives().enumerate() {
            primitives.push(primitive(&p, &get, &f, m.index(), j)?);
        }
        meshes.push(Mesh {
            name: m.name().unwrap_or_default().to_string(),
            primitives,
        });
    }
    let mut materials = Vec::new();
    for m in doc.materials().filter(|m| m.index().is_some()) {
        let pbr = m.pbr_metallic_roughness();
        let base_color = Vec4::from(pbr.base_color_factor());
        if !(base_color.cmpge(Vec4::ZERO).all() && base_color.cmple(Vec4::ONE).all()) {
            return Err(f.invalid(format!(
                "material {}'s base colour factor {base_color} lies outside 0..=1",
                m.index().unwrap_or_default()
            )));
        }
        materials.push(Material {
            name: m.name().unwrap_or_default().to_string(),
            base_color,
            base_color_image: pbr
                .base_color_texture()
                .map(|t| t.texture().source().index()),
        });
    }
    let images = if options.images {
        let mut images = Vec::new();
        for im in doc.images() {
            // gltf refuses every URI without a folder, data: URIs included; those need none
            // (its data branch reads no file), so they get a stand-in folder
            let base = match (base, im.source()) {
                (None, gltf::image::Source::Uri { uri, .. }) if uri.starts_with("data:") => {
                    Some(Path::new("."))
                }
                (None, gltf::image::Source::Uri { .. }) => {
                    return Err(f.unsupported(format!(
                        "image {} is an external file, which bytes in memory cannot reach",
                        im.index()
                    )));
                }
                (base, _) => base,
            };
            let data = gltf::image::Data::from_source(im.source(), base, &buffers)
                .map_err(|e| f.invalid(format!("image {}: {e}", im.index())))?;
            images.push(to_rgba(data, &f, im.index())?);
        }
        images
    } else {
        Vec::new()
    };
    let mut skins = Vec::new();
    for s in doc.skins() {
        skins.push(skin(&s, &get, &f)?);
    }
    let mut animations = Vec::new();
    for a in doc.animations() {
        animations.push(animation(&skipped, &a, &get, &f)?);
    }
    Ok(GltfDocument {
        nodes,
        scene,
        meshes,
        materials,
        images,
        skins,
        animations,
    })
}

/// Every external buffer and image URI replaced by a `data:` URI of the file it names among
/// `files`, so that the readers below take them as embedded; a missing one is an error naming
/// it and the files there are.
fn inline_files(root: &mut gltf::json::Root, files: &FileSet, file: &str) -> Result<()> {
    let external = |uri: &Option<String>| uri.as_ref().filter(|u| !u.starts_with("data:")).cloned();
    let find = |what: &str, uri: &str| {
        files.get(uri).ok_or_else(|| GltfError::Io {
            file: file.to_string(),
            message: format!(
                "{what}'s file {uri} is not among the files given ({})",
                files.names().collect::<Vec<_>>().join(", ")
            ),
        })
    };
    for (i, b) in root.buffers.iter_mut().enumerate() {
        if let Some(uri) = external(&b.uri) {
            let bytes = find(&format!("buffer {i}"), &uri)?;
            b.uri = Some(format!(
                "data:application/octet-stream;base64,{}",
                base64::encode(bytes)
            ));
        }
    }
    for (i, im) in root.images.iter_mut().enumerate() {
        if let Some(uri) = external(&im.uri) {
            let bytes = find(&format!("image {i}"), &uri)?;
            let lower = uri.to_ascii_lowercase();
            let mime = if lower.ends_with(".png") {
                "image/png"
            } else if lower.ends_with(".jpg") || lower.ends_with(".jpeg") {
                "image/jpeg"
            } else {
                "application/octet-stream" // the decoder guesses from the bytes
            };
            im.uri = Some(format!("data:{mime};base64,{}", base64::encode(bytes)));
        }
    }
    Ok(())
}

fn nodes(doc: &gltf::Document, f: &Faults<'_>) -> Result<Vec<Node>> {
    let mut nodes = Vec::new();
    for n in doc.nodes() {
        let (t, r, s) = n.transform().decomposed();
        let (t, r, s) = (Vec3::from(t), Quat::from_array(r), Vec3::from(s));
        if !(t.is_finite() && r.is_finite() && s.is_finite()) || r.length() < 1e-6 {
            return Err(f.invalid(format!("node {} has a non-finite transform", n.index())));
        }
        nodes.push(Node {
            name: n.name().unwrap_or_default().to_string(),
            parent: None,
            children: n.children().map(|c| c.index()).collect(),
            translation: t,
            rotation: r.normalize(),
            scale: s,
            mesh: n.mesh().map(|m| m.index()),
            skin: n.skin().map(|s| s.index()),
        });
    }
    for i in 0..nodes.len() {
        for c in nodes[i].children.clone() {
            if let Some(p) = nodes[c].parent {
                return Err(f.invalid(format!("node {c} has two parents ({p} and {i})")));
            }
            nodes[c].parent = Some(i);
        }
    }
    // every chain of parents must end: one that runs longer than there are nodes repeats
    for start in 0..nodes.len() {
        let (mut up, mut steps) = (nodes[start].parent, 0);
        while let Some(p) = up {
            steps += 1;
            if steps > nodes.len() {
                return Err(f.invalid(format!(
                    "the node hierarchy has a cycle through node {start}"
                )));
            }
            up = nodes[p].parent;
        }
    }
    Ok(nodes)
}

fn finite<const N: usize>(f: &Faults<'_>, what: &str, values: &[[f32; N]]) -> Result<()> {
    if values.iter().flatten().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(f.invalid(format!("{what} holds a non-finite value")))
    }
}

fn primitive<'b>(
    p: &gltf::Primitive<'_>,
    get: &(impl Fn(gltf::Buffer<'_>) -> Option<&'b [u8]> + Clone),
    f: &Faults<'_>,
    mesh: usize,
    j: usize,
) -> Result<Primitive> {
    let at = format!("mesh {mesh} primitive {j}");
    let what = |s: &str| format!("{at}: {s}");
    check::shape(
        f,
        p.get(&gltf::Semantic::Positions),
        D::Vec3,
        &[T::F32],
        &what("POSITION"),
    )?;
    check::shape(
        f,
        p.get(&gltf::Semantic::Normals),
        D::Vec3,
        &[T::F32],
        &what("NORMAL"),
    )?;
    check::shape(
        f,
        p.get(&gltf::Semantic::TexCoords(0)),
        D::Vec2,
        &[T::F32, T::U8, T::U16],
        &what("TEXCOORD_0"),
    )?;
    check::shape(
        f,
        p.get(&gltf::Semantic::Joints(0)),
        D::Vec4,
        &[T::U8, T::U16],
        &what("JOINTS_0"),
    )?;
    check::shape(
        f,
        p.get(&gltf::Semantic::Weights(0)),
        D::Vec4,
        &[T::F32, T::U8, T::U16],
        &what("WEIGHTS_0"),
    )?;
    check::shape(
        f,
        p.indices(),
        D::Scalar,
        &[T::U8, T::U16, T::U32],
        &what("index"),
    )?;
    let reader = p.reader(get.clone());
    // ranges were checked, so a reader that returns nothing means the attribute is absent
    let positions: Vec<[f32; 3]> = reader
        .read_positions()
        .ok_or_else(|| f.invalid(format!("{at} has no POSITION")))?
        .collect();
    finite(f, &what("POSITION"), &positions)?;
    let normals: Vec<[f32; 3]> = reader
        .read_normals()
        .map(|n| n.collect())
        .unwrap_or_default();
    finite(f, &what("NORMAL"), &normals)?;
    let uvs: Vec<[f32; 2]> = reader
        .read_tex_coords(0)
        .map(|t| t.into_f32().collect())
        .unwrap_or_default();
    finite(f, &what("TEXCOORD_0"), &uvs)?;
    let joints: Vec<[u16; 4]> = reader
        .read_joints(0)
        .map(|j| j.into_u16().collect())
        .unwrap_or_default();
    let weights: Vec<[f32; 4]> = reader
        .read_weights(0)
        .map(|w| w.into_f32().collect())
        .unwrap_or_default();
    finite(f, &what("WEIGHTS_0"), &weights)?;
    let n = positions.len();
    for (name, len) in [
        ("NORMAL", normals.len()),
        ("TEXCOORD_0", uvs.len()),
        ("JOINTS_0", joints.len()),
        ("WEIGHTS_0", weights.len()),
    ] {
        if len != 0 && len != n {
            return Err(f.invalid(format!("{at}: {name} has {len} entries, POSITION {n}")));
        }
    }
    let indices: Vec<u32> = match reader.read_indices() {
        Some(i) => i.into_u32().collect(),
        None => (0..n as u32).collect(),
    };
    if let Some(bad) = indices.iter().find(|&&i| i as usize >= n) {
        return Err(f.invalid(format!("{at}: index {bad} points past its {n} vertices")));
    }
    let topology = if p.mode() == gltf::mesh::Mode::Triangles {
        Topology::Triangles
    } else {
        Topology::Other
    };
    if topology == Topology::Triangles && !indices.len().is_multiple_of(3) {
        return Err(f.invalid(format!(
            "{at}: {} indices do not make whole triangles",
            indices.len()
        )));
    }
    Ok(Primitive {
        topology,
        positions: positions.into_iter().map(Vec3::from).collect(),
        normals: normals.into_iter().map(Vec3::from).collect(),
        uvs: uvs.into_iter().map(Vec2::from).collect(),
        indices,
        joints,
        weights,
        material: p.material().index(),
    })
}

fn skin<'b>(
    s: &gltf::Skin<'_>,
    get: &(impl Fn(gltf::Buffer<'_>) -> Option<&'b [u8]> + Clone),
    f: &Faults<'_>,
) -> Result<Skin> {
    let at = format!("skin {}", s.index());
    check::shape(
        f,
        s.inverse_bind_matrices(),
        D::Mat4,
        &[T::F32],
        &format!("{at}: inverse bind matrix"),
    )?;
    let joints: Vec<usize> = s.joints().map(|j| j.index()).collect();
    let inverse_bind: Vec<Mat4> = match s.reader(get.clone()).read_inverse_bind_matrices() {
        Some(it) => it.map(|m| Mat4::from_cols_array_2d(&m)).collect(),
        None if s.inverse_bind_matrices().is_some() => {
            return Err(f.invalid(format!("{at}: the inverse bind matrices cannot be read")));
        }
        None => vec![Mat4::IDENTITY; joints.len()],
    };
    if inverse_bind.len() != joints.len() {
        return Err(f.invalid(format!(
            "{at}: {} inverse bind matrices for {} joints",
            inverse_bind.len(),
            joints.len()
        )));
    }
    if !inverse_bind.iter().all(|m| m.is_finite()) {
        return Err(f.invalid(format!("{at}: an inverse bind matrix is not finite")));
    }
    Ok(Skin {
        name: s.name().unwrap_or_default().to_string(),
        joints,
        inverse_bind,
    })
}

fn animation<'b>(
    skipped: &std::collections::HashSet<(usize, usize)>,
    a: &gltf::Animation<'_>,
    get: &(impl Fn(gltf::Buffer<'_>) -> Option<&'b [u8]> + Clone),
    f: &Faults<'_>,
) -> Result<Animation> {
    use gltf::animation::util::ReadOutputs as Out;
    let mut channels = Vec::new();
    let mut duration: f32 = 0.0;
    for ch in a.channels() {
        let at = format!("animation {} channel {}", a.index(), ch.index());
        if skipped.contains(&(a.index(), ch.index())) {
            // an extension's path or interpolation: skipped, as the specification lets clients
            continue;
        }
        let property = match ch.target().property() {
            gltf::animation::Property::Translation => Property::Translation,
            gltf::animation::Property::Rotation => Property::Rotation,
            gltf::animation::Property::Scale => Property::Scale,
            gltf::animation::Property::MorphTargetWeights => continue, // cgar does not morph
        };
        let interpolation = match ch.sampler().interpolation() {
            gltf::animation::Interpolation::Step => Interpolation::Step,
            gltf::animation::Interpolation::Linear => Interpolation::Linear,
            gltf::animation::Interpolation::CubicSpline => Interpolation::CubicSpline,
        };
        let input = ch.sampler().input();
        check::shape(
            f,
            Some(input),
            D::Scalar,
            &[T::F32],
            &format!("{at}: input"),
        )?;
        let (dims, types): (D, &[T]) = match property {
            Property::Rotation => (D::Vec4, &[T::F32, T::I8, T::U8, T::I16, T::U16]),
            _ => (D::Vec3, &[T::F32]),
        };
        check::shape(
            f,
            Some(ch.sampler().output()),
            dims,
            types,
            &format!("{at}: output"),
        )?;
        let reader = ch.reader(get.clone());
        let times: Vec<f32> = reader
            .read_inputs()
            .ok_or_else(|| f.invalid(format!("{at}: the key times cannot be read")))?
            .collect();
        let values: Vec<Vec4> = match reader
            .read_outputs()
            .ok_or_else(|| f.invalid(format!("{at}: the key values cannot be read")))?
        {
            Out::Translations(t) | Out::Scales(t) => t.map(|v| Vec3::from(v).extend(0.0)).collect(),
            Out::Rotations(r) => r.into_f32().map(Vec4::from).collect(),
            Out::MorphTargetWeights(_) => continue,
        };
        let per_key = if interpolation == Interpolation::CubicSpline {
            3
        } else {
            1
        };
        if values.len() != times.len() * per_key {
            return Err(f.invalid(format!(
                "{at}: {} values for {} key times ({per_key} per key)",
                values.len(),
                times.len()
            )));
        }
        if times.iter().any(|t| !t.is_finite()) || !values.iter().all(|v| v.is_finite()) {
            return Err(f.invalid(format!("{at}: a key time or value is not finite")));
        }
        if times.windows(2).any(|w| w[1] < w[0]) {
            return Err(f.invalid(format!("{at}: the key times go back")));
        }
        duration = duration.max(times.last().copied().unwrap_or(0.0));
        channels.push(Channel {
            node: ch.target().node().index(),
            property,
            interpolation,
            times,
            values,
        });
    }
    Ok(Animation {
        name: a.name().unwrap_or_default().to_string(),
        channels,
        duration,
    })
}

fn to_rgba(d: gltf::image::Data, f: &Faults<'_>, index: usize) -> Result<Image> {
    use gltf::image::Format;
    let n = (d.width as usize).saturating_mul(d.height as usize);
    let px = d.pixels;
    let rgba: Vec<u8> = match d.format {
        Format::R8G8B8A8 if px.len() == 4 * n => px,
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
            return Err(f.unsupported(format!("image {index} has pixel format {other:?}")));
        }
    };
    Ok(Image {
        width: d.width,
        height: d.height,
        rgba,
    })
}
