//! The checks that run before the gltf crate looks at a document, so that it never panics on
//! our inputs and every fault is reported as what it is:
//! 1. every index in the JSON names an existing object (gltf-json's own validation indexes
//!    `accessors[POSITION]` unchecked, so an out-of-range POSITION would panic there);
//! 2. every buffer view lies inside its buffer, and every accessor (sparse parts included)
//!    inside its buffer view — the readers would otherwise return nothing (reported as a
//!    missing attribute) or slice out of range;
//! 3. every accessor that is read has the shape the specification prescribes for its use
//!    (the readers assert on others).

use gltf::json;

use crate::error::{GltfError, Result};

/// Makes the errors of one file (every check stops at its first fault).
pub(crate) struct Faults<'f> {
    file: &'f str,
}

impl<'f> Faults<'f> {
    pub(crate) fn new(file: &'f str) -> Self {
        Self { file }
    }

    pub(crate) fn invalid(&self, problem: impl Into<String>) -> GltfError {
        GltfError::Invalid {
            file: self.file.to_string(),
            problem: problem.into(),
        }
    }

    pub(crate) fn unsupported(&self, problem: impl Into<String>) -> GltfError {
        GltfError::Unsupported {
            file: self.file.to_string(),
            problem: problem.into(),
        }
    }

    /// `index` must be below `len`; `what` names the referring field, `kind` the array.
    fn index(
        &self,
        what: impl FnOnce() -> String,
        index: usize,
        kind: &str,
        len: usize,
    ) -> Result<()> {
        if index < len {
            Ok(())
        } else {
            Err(self.invalid(format!(
                "{} names {kind} {index}, but the file has {len}",
                what()
            )))
        }
    }
}

/// Step 1: every index of the JSON in range, every enumerated value the gltf crate unwraps
/// known.
pub(crate) fn indices(root: &json::Root, f: &Faults<'_>) -> Result<()> {
    let n_acc = root.accessors.len();
    let n_view = root.buffer_views.len();
    let n_node = root.nodes.len();
    let n_tex = root.textures.len();
    if let Some(s) = root.scene {
        f.index(
            || "the default scene".into(),
            s.value(),
            "scene",
            root.scenes.len(),
        )?;
    }
    for (i, s) in root.scenes.iter().enumerate() {
        for n in &s.nodes {
            f.index(|| format!("scene {i}"), n.value(), "node", n_node)?;
        }
    }
    for (i, n) in root.nodes.iter().enumerate() {
        for c in n.children.iter().flatten() {
            f.index(|| format!("node {i}'s children"), c.value(), "node", n_node)?;
        }
        if let Some(m) = n.mesh {
            f.index(|| format!("node {i}"), m.value(), "mesh", root.meshes.len())?;
        }
        if let Some(s) = n.skin {
            f.index(|| format!("node {i}"), s.value(), "skin", root.skins.len())?;
        }
        if let Some(c) = n.camera {
            f.index(
                || format!("node {i}"),
                c.value(),
                "camera",
                root.cameras.len(),
            )?;
        }
    }
    for (i, m) in root.meshes.iter().enumerate() {
        for (j, p) in m.primitives.iter().enumerate() {
            let at = || format!("mesh {i} primitive {j}");
            for (semantic, a) in &p.attributes {
                let name = match semantic {
                    json::validation::Checked::Valid(s) => s.to_string(),
                    json::validation::Checked::Invalid => "an attribute".into(),
                };
                f.index(|| format!("{}: {name}", at()), a.value(), "accessor", n_acc)?;
            }
            if let Some(a) = p.indices {
                f.index(
                    || format!("{}: indices", at()),
                    a.value(),
                    "accessor",
                    n_acc,
                )?;
            }
            if let Some(m) = p.material {
                f.index(at, m.value(), "material", root.materials.len())?;
            }
            known(f, &p.mode, || format!("{}'s mode", at()))?;
            for t in p.targets.iter().flatten() {
                for a in [t.positions, t.normals, t.tangents].into_iter().flatten() {
                    f.index(
                        || format!("{}: a morph target", at()),
                        a.value(),
                        "accessor",
                        n_acc,
                    )?;
                }
            }
        }
    }
    for (i, a) in root.accessors.iter().enumerate() {
        known(f, &a.component_type, || {
            format!("accessor {i}'s component type")
        })?;
        known(f, &a.type_, || format!("accessor {i}'s type"))?;
        if let Some(v) = a.buffer_view {
            f.index(|| format!("accessor {i}"), v.value(), "buffer view", n_view)?;
        }
        if let Some(s) = &a.sparse {
            let at = || format!("accessor {i}'s sparse part");
            f.index(at, s.indices.buffer_view.value(), "buffer view", n_view)?;
            f.index(at, s.values.buffer_view.value(), "buffer view", n_view)?;
            // the gltf crate has `unreachable!` for any other index type
            use json::accessor::ComponentType as C;
            let integral = matches!(
                s.indices.component_type,
                json::validation::Checked::Valid(json::accessor::IndexComponentType(
                    C::U8 | C::U16 | C::U32
                ))
            );
            if !integral {
                return Err(f.invalid(format!(
                    "accessor {i}'s sparse indices are not unsigned 8-, 16- or 32-bit integers"
                )));
            }
        }
    }
    for (i, v) in root.buffer_views.iter().enumerate() {
        f.index(
            || format!("buffer view {i}"),
            v.buffer.value(),
            "buffer",
            root.buffers.len(),
        )?;
    }
    for (i, s) in root.skins.iter().enumerate() {
        if let Some(a) = s.inverse_bind_matrices {
            f.index(
                || format!("skin {i}'s inverse bind matrices"),
                a.value(),
                "accessor",
                n_acc,
            )?;
        }
        for j in &s.joints {
            f.index(|| format!("skin {i}'s joints"), j.value(), "node", n_node)?;
        }
        if let Some(n) = s.skeleton {
            f.index(|| format!("skin {i}'s skeleton"), n.value(), "node", n_node)?;
        }
    }
    for (i, a) in root.animations.iter().enumerate() {
        for (j, c) in a.channels.iter().enumerate() {
            let at = || format!("animation {i} channel {j}");
            f.index(
                at,
                c.sampler.value(),
                "sampler of the animation",
                a.samplers.len(),
            )?;
            f.index(at, c.target.node.value(), "node", n_node)?;
            // a target path or interpolation glTF 2.0 does not define is an extension's: the
            // schema allows any string there and clients skip what they do not know (the
            // reader leaves such channels out; see `known_channel`)
        }
        for (j, s) in a.samplers.iter().enumerate() {
            let at = || format!("animation {i} sampler {j}");
            f.index(at, s.input.value(), "accessor", n_acc)?;
            f.index(at, s.output.value(), "accessor", n_acc)?;
        }
    }
    for (i, m) in root.materials.iter().enumerate() {
        let pbr = &m.pbr_metallic_roughness;
        let textures = [
            pbr.base_color_texture.as_ref().map(|t| t.index),
            pbr.metallic_roughness_texture.as_ref().map(|t| t.index),
            m.normal_texture.as_ref().map(|t| t.index),
            m.occlusion_texture.as_ref().map(|t| t.index),
            m.emissive_texture.as_ref().map(|t| t.index),
        ];
        for t in textures.into_iter().flatten() {
            f.index(|| format!("material {i}"), t.value(), "texture", n_tex)?;
        }
    }
    for (i, t) in root.textures.iter().enumerate() {
        f.index(
            || format!("texture {i}"),
            t.source.value(),
            "image",
            root.images.len(),
        )?;
        if let Some(s) = t.sampler {
            f.index(
                || format!("texture {i}"),
                s.value(),
                "sampler",
                root.samplers.len(),
            )?;
        }
    }
    for (i, im) in root.images.iter().enumerate() {
        if let Some(v) = im.buffer_view {
            f.index(|| format!("image {i}"), v.value(), "buffer view", n_view)?;
        }
    }
    Ok(())
}

/// An enumerated value the gltf crate will unwrap must be one the specification defines.
fn known<T>(
    f: &Faults<'_>,
    value: &json::validation::Checked<T>,
    what: impl FnOnce() -> String,
) -> Result<()> {
    match value {
        json::validation::Checked::Valid(_) => Ok(()),
        json::validation::Checked::Invalid => {
            Err(f.invalid(format!("{} is not a value glTF 2.0 defines", what())))
        }
    }
}

/// The channels whose target path or sampler interpolation glTF 2.0 does not define (an
/// extension's: the schema allows any string there and clients skip what they do not know), as
/// (animation, channel) pairs. Unknown interpolations are set to LINEAR in `root` so that the
/// gltf crate's validation (which rejects them) and its unwrapping (which panics on them) pass;
/// the reader leaves those channels out.
pub(crate) fn extension_channels(
    root: &mut json::Root,
) -> std::collections::HashSet<(usize, usize)> {
    use json::validation::Checked::{Invalid, Valid};
    let mut out = std::collections::HashSet::new();
    for (i, a) in root.animations.iter_mut().enumerate() {
        let unknown: Vec<bool> = a
            .samplers
            .iter()
            .map(|s| matches!(s.interpolation, Invalid))
            .collect();
        for (j, c) in a.channels.iter().enumerate() {
            let sampler_unknown = unknown.get(c.sampler.value()).copied().unwrap_or(false);
            if matches!(c.target.path, Invalid) || sampler_unknown {
                out.insert((i, j));
            }
        }
        for s in &mut a.samplers {
            if matches!(s.interpolation, Invalid) {
                s.interpolation = Valid(json::animation::Interpolation::Linear);
            }
        }
    }
    out
}

/// The asset's version must be 2.x: another major version is a format cgar does not read.
pub(crate) fn version(root: &json::Root, f: &Faults<'_>) -> Result<()> {
    let v = root.asset.version.trim();
    let major = v.split('.').next().unwrap_or("");
    if major == "2"
        && v.split('.')
            .nth(1)
            .is_some_and(|m| m.parse::<u32>().is_ok())
    {
        Ok(())
    } else {
        Err(f.unsupported(format!("asset version {v:?}: cgar reads glTF 2.x")))
    }
}

/// `offset + len ≤ within`, without overflow.
fn fits(offset: usize, len: usize, within: usize) -> bool {
    offset.checked_add(len).is_some_and(|end| end <= within)
}

/// Step 2: buffer views inside their buffers, accessors inside their views.
pub(crate) fn ranges(doc: &gltf::Document, f: &Faults<'_>) -> Result<()> {
    for v in doc.views() {
        let b = v.buffer();
        if !fits(v.offset(), v.length(), b.length()) {
            return Err(f.invalid(format!(
                "buffer view {} (bytes {}..+{}) reaches past buffer {} ({} bytes)",
                v.index(),
                v.offset(),
                v.length(),
                b.index(),
                b.length()
            )));
        }
        if let Some(s) = v.stride()
            && !(4..=252).contains(&s)
        {
            return Err(f.invalid(format!(
                "buffer view {} has a byte stride of {s} (4..=252 allowed)",
                v.index()
            )));
        }
    }
    for a in doc.accessors() {
        // the specification's minimum; the gltf crate's readers compute `count − 1`
        if a.count() == 0 {
            return Err(f.invalid(format!("accessor {} has count 0 (at least 1)", a.index())));
        }
        let size = a.size();
        if let Some(v) = a.view() {
            let stride = v.stride().unwrap_or(size);
            if stride < size {
                return Err(f.invalid(format!(
                    "accessor {} has elements of {size} bytes in buffer view {} of stride {stride}",
                    a.index(),
                    v.index()
                )));
            }
            let span = stride
                .checked_mul(a.count() - 1)
                .and_then(|s| s.checked_add(size));
            if !span.is_some_and(|span| fits(a.offset(), span, v.length())) {
                return Err(f.invalid(format!(
                    "accessor {} ({} elements of {size} bytes from byte {}) reads past buffer view {} ({} bytes)",
                    a.index(),
                    a.count(),
                    a.offset(),
                    v.index(),
                    v.length()
                )));
            }
        }
        if let Some(s) = a.sparse() {
            let n = s.count();
            if n > a.count() {
                return Err(f.invalid(format!(
                    "accessor {} replaces {n} of its {} elements sparsely",
                    a.index(),
                    a.count()
                )));
            }
            let (iv, vv) = (s.indices().view(), s.values().view());
            let index_bytes = n.checked_mul(s.indices().index_type().size());
            let value_bytes = n.checked_mul(size);
            if !index_bytes.is_some_and(|b| fits(s.indices().offset(), b, iv.length()))
                || !value_bytes.is_some_and(|b| fits(s.values().offset(), b, vv.length()))
            {
                return Err(f.invalid(format!(
                    "accessor {}'s sparse indices or values read past their buffer view",
                    a.index()
                )));
            }
        }
    }
    Ok(())
}

/// Step 3: an accessor used as `what` has dimensions `dims` and one of `types`.
pub(crate) fn shape(
    f: &Faults<'_>,
    accessor: Option<gltf::Accessor<'_>>,
    dims: gltf::accessor::Dimensions,
    types: &[gltf::accessor::DataType],
    what: &str,
) -> Result<()> {
    let Some(a) = accessor else { return Ok(()) };
    if a.dimensions() != dims || !types.contains(&a.data_type()) {
        return Err(f.invalid(format!(
            "{what} accessor {} is {:?} of {:?}, the specification wants {dims:?} of {types:?}",
            a.index(),
            a.dimensions(),
            a.data_type()
        )));
    }
    if a.view().is_none() && a.sparse().is_none() {
        return Err(f.invalid(format!("{what} accessor {} has no data", a.index())));
    }
    Ok(())
}
