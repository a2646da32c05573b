//! glTF 2.0 skins and animations: the joint hierarchy, inverse bind matrices, JOINTS_0 /
//! WEIGHTS_0 (u8/u16 joints, float or normalised-integer weights), and animation clips with
//! translation/rotation/scale channels and step, linear or cubic-spline interpolation, sampled
//! at any time, then skinned by linear blending (or dual quaternions).
//!
//! glTF's rules are followed: a joint's matrix is `global(joint) · inverse_bind`, a skinned
//! vertex is Σ wᵢ · jointMatrixᵢ · v, and the skinned mesh node's own transform is ignored, so
//! skinned positions are in world (scene) space. Weights whose sum is off by more than
//! [`WEIGHT_SUM_TOLERANCE`] are reported in [`WeightReport`] and renormalised, not hidden.

use std::path::Path;

use cgar_gltf::{GltfDocument, GltfError, ReadParams};
use glam::{Mat4, Quat, Vec3, Vec4};

use super::skinning::{SkinWeights, skin_dqs, skin_lbs, skin_normals_lbs};
use crate::error::{Result, SimError};

pub use cgar_gltf::{Animation, Channel, Interpolation, Node, Property};

/// A weight sum farther than this from 1 is reported.
pub const WEIGHT_SUM_TOLERANCE: f32 = 1e-3;

/// A file that is valid glTF but not a skinned model cgar can animate.
fn err(file: &str, problem: impl Into<String>) -> SimError {
    SimError::Gltf(GltfError::Invalid {
        file: file.to_string(),
        problem: problem.into(),
    })
}

/// How weights compared with the glTF rule that they sum to 1.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct WeightReport {
    /// Vertices whose weight sum was off by more than [`WEIGHT_SUM_TOLERANCE`] (renormalised).
    pub off_vertices: usize,
    /// Smallest sum seen.
    pub min_sum: f32,
    /// Largest sum seen.
    pub max_sum: f32,
}

/// One skinned primitive.
#[derive(Debug, Clone, PartialEq)]
pub struct SkinnedMesh {
    /// The node the mesh hangs from (its transform is ignored for skinning).
    pub node: usize,
    /// Bind-pose positions.
    pub positions: Vec<Vec3>,
    /// Bind-pose normals (empty when the file has none).
    pub normals: Vec<Vec3>,
    /// Triangle indices.
    pub indices: Vec<u32>,
    /// Weights over the skin's joints (indices into `joints`), normalised.
    pub weights: SkinWeights,
    /// Node index of each joint.
    pub joints: Vec<usize>,
    /// Inverse bind matrix of each joint.
    pub inverse_bind: Vec<Mat4>,
    /// The weight check.
    pub report: WeightReport,
}

/// Sampling of a glTF animation channel.
pub trait SampleChannel {
    /// The value at time `t` (clamped to the keys' range), interpolated by the channel's
    /// rule: step, linear (slerp for rotations) or cubic Hermite; rotations come out unit.
    fn sample(&self, t: f32) -> Vec4;
}

impl SampleChannel for Channel {
    fn sample(&self, t: f32) -> Vec4 {
        let n = self.times.len();
        let cubic = self.interpolation == Interpolation::CubicSpline;
        let value = |k: usize| {
            if cubic {
                self.values[3 * k + 1]
            } else {
                self.values[k]
            }
        };
        if n == 0 {
            return Vec4::ZERO;
        }
        if t <= self.times[0] || n == 1 {
            return normalise(self, value(0));
        }
        if t >= self.times[n - 1] {
            return normalise(self, value(n - 1));
        }
        // times[0] < t < times[n − 1] here, so times[k] ≤ t < times[k + 1]: dt > 0
        let k = self.times.partition_point(|&x| x <= t) - 1;
        let (t0, t1) = (self.times[k], self.times[k + 1]);
        let dt = t1 - t0;
        let s = (t - t0) / dt;
        let v = match self.interpolation {
            Interpolation::Step => value(k),
            Interpolation::Linear => {
                if self.property == Property::Rotation {
                    let a = Quat::from_vec4(value(k)).normalize();
                    let b = Quat::from_vec4(value(k + 1)).normalize();
                    Vec4::from(a.slerp(b, s))
                } else {
                    value(k).lerp(value(k + 1), s)
                }
            }
            Interpolation::CubicSpline => {
                let (s2, s3) = (s * s, s * s * s);
                let out_tangent = self.values[3 * k + 2];
                let in_tangent = self.values[3 * (k + 1)];
                value(k) * (2.0 * s3 - 3.0 * s2 + 1.0)
                    + out_tangent * (dt * (s3 - 2.0 * s2 + s))
                    + value(k + 1) * (-2.0 * s3 + 3.0 * s2)
                    + in_tangent * (dt * (s3 - s2))
            }
        };
        normalise(self, v)
    }
}

fn normalise(c: &Channel, v: Vec4) -> Vec4 {
    if c.property == Property::Rotation {
        v.normalize_or(Vec4::W)
    } else {
        v
    }
}

/// Nodes, skinned meshes and animations of a glTF file.
#[derive(Debug, Clone, PartialEq)]
pub struct GltfSkins {
    /// Every node.
    pub nodes: Vec<Node>,
    /// Every skinned primitive.
    pub meshes: Vec<SkinnedMesh>,
    /// Every animation.
    pub animations: Vec<Animation>,
}

impl GltfSkins {
    /// Loads a `.gltf` (embedded or external buffers) or `.glb` file through `cgar-gltf`
    /// (images are not decoded). Errors name the file and the problem; nothing panics on
    /// malformed input: every index and byte range is checked before the gltf crate reads.
    pub fn load(path: impl AsRef<Path>) -> Result<Self> {
        let path = path.as_ref();
        let doc = GltfDocument::load_with(path, ReadParams { images: false })?;
        Self::from_document(&doc, &path.display().to_string())
    }

    /// Parses a `.gltf` or `.glb` file held in memory (an embedded asset, bytes from a browser's
    /// file picker). Buffers must be embedded (`data:` URIs or the GLB chunk): there is no
    /// folder to resolve external ones against. `name` stands for the file in error messages.
    ///
    /// ```
    /// use cgar_sim::anim::gltf::GltfSkins;
    /// // not a glTF document: an error that names the source, no panic
    /// let e = GltfSkins::from_slice(b"{ not json", "inline.gltf").unwrap_err();
    /// assert!(e.to_string().contains("inline.gltf"));
    /// ```
    pub fn from_slice(bytes: &[u8], name: &str) -> Result<Self> {
        let doc = GltfDocument::from_slice_with(bytes, name, ReadParams { images: false })?;
        Self::from_document(&doc, name)
    }

    /// The skins and clips of a document `cgar-gltf` has read (indices, counts and key times
    /// already checked there). What skinning needs beyond that is checked here: every skinned
    /// primitive has JOINTS_0 and WEIGHTS_0, every weighted joint exists in its skin; weight
    /// sums are reported in [`WeightReport`]. `file` names the source in errors.
    pub fn from_document(doc: &GltfDocument, file: &str) -> Result<Self> {
        let mut meshes = Vec::new();
        for (n, node) in doc.nodes.iter().enumerate() {
            let (Some(mesh), Some(skin)) = (node.mesh, node.skin) else {
                continue;
            };
            let skin = &doc.skins[skin];
            for (j, prim) in doc.meshes[mesh].primitives.iter().enumerate() {
                let at = format!("mesh {mesh} primitive {j}");
                if prim.joints.is_empty() || prim.weights.is_empty() {
                    return Err(err(
                        file,
                        format!("{at} is skinned but has no JOINTS_0 or WEIGHTS_0"),
                    ));
                }
                let mut report = WeightReport {
                    off_vertices: 0,
                    min_sum: f32::INFINITY,
                    max_sum: 0.0,
                };
                let mut lists = Vec::with_capacity(prim.positions.len());
                for (v, (j4, w4)) in prim.joints.iter().zip(&prim.weights).enumerate() {
                    let sum: f32 = w4.iter().sum();
                    report.min_sum = report.min_sum.min(sum);
                    report.max_sum = report.max_sum.max(sum);
                    if (sum - 1.0).abs() > WEIGHT_SUM_TOLERANCE {
                        report.off_vertices += 1;
                    }
                    let mut list = Vec::with_capacity(4);
                    for (j, w) in j4.iter().zip(w4) {
                        if *w > 0.0 {
                            if *j as usize >= skin.joints.len() {
                                return Err(err(
                                    file,
                                    format!(
                                        "{at}: vertex {v} uses joint {j}, the skin has {}",
                                        skin.joints.len()
                                    ),
                                ));
                            }
                            list.push((*j as usize, *w));
                        }
                    }
                    lists.push(list);
                }
                let weights =
                    SkinWeights::from_lists(&lists).map_err(|e| err(file, format!("{at}: {e}")))?;
                meshes.push(SkinnedMesh {
                    node: n,
                    positions: prim.positions.clone(),
                    normals: prim.normals.clone(),
                    indices: prim.indices.clone(),
                    weights,
                    joints: skin.joints.clone(),
                    inverse_bind: skin.inverse_bind.clone(),
                    report,
                });
            }
        }
        Ok(Self {
            nodes: doc.nodes.clone(),
            meshes,
            animations: doc.animations.clone(),
        })
    }

    /// Local transforms of every node at time `t` of `animation` (`None`: the rest pose).
    pub fn local_transforms(&self, animation: Option<usize>, t: f32) -> Result<Vec<Mat4>> {
        let mut trs: Vec<(Vec3, Quat, Vec3)> = self
            .nodes
            .iter()
            .map(|n| (n.translation, n.rotation, n.scale))
            .collect();
        if let Some(a) = animation {
            let anim = self.animations.get(a).ok_or(SimError::InvalidParameter {
                name: "animation",
                value: a as f64,
                reason: "no such animation",
            })?;
            if !t.is_finite() {
                return Err(SimError::InvalidParameter {
                    name: "time",
                    value: t as f64,
                    reason: "must be finite",
                });
            }
            for ch in &anim.channels {
                let v = ch.sample(t);
                let Some(x) = trs.get_mut(ch.node) else {
                    continue;
                };
                match ch.property {
                    Property::Translation => x.0 = v.truncate(),
                    Property::Rotation => x.1 = Quat::from_vec4(v),
                    Property::Scale => x.2 = v.truncate(),
                }
            }
        }
        Ok(trs
            .into_iter()
            .map(|(t, r, s)| Mat4::from_scale_rotation_translation(s, r, t))
            .collect())
    }

    /// Global (world) transforms from local ones: parent · child down the hierarchy.
    pub fn global_transforms(&self, locals: &[Mat4]) -> Vec<Mat4> {
        let mut out: Vec<Option<Mat4>> = vec![None; self.nodes.len()];
        fn resolve(i: usize, nodes: &[Node], locals: &[Mat4], out: &mut [Option<Mat4>]) -> Mat4 {
            if let Some(m) = out[i] {
                return m;
            }
            let m = match nodes[i].parent {
                Some(p) => resolve(p, nodes, locals, out) * locals[i],
                None => locals[i],
            };
            out[i] = Some(m);
            m
        }
        (0..self.nodes.len())
            .map(|i| resolve(i, &self.nodes, locals, &mut out))
            .collect()
    }

    /// jointMatrixᵢ = global(jointᵢ) · inverse_bindᵢ for mesh `m`.
    pub fn joint_matrices(&self, m: usize, globals: &[Mat4]) -> Result<Vec<Mat4>> {
        let mesh = self.mesh(m)?;
        Ok(mesh
            .joints
            .iter()
            .zip(&mesh.inverse_bind)
            .map(|(j, ibm)| globals[*j] * *ibm)
            .collect())
    }

    fn mesh(&self, m: usize) -> Result<&SkinnedMesh> {
        self.meshes.get(m).ok_or(SimError::InvalidParameter {
            name: "mesh",
            value: m as f64,
            reason: "no such skinned mesh",
        })
    }

    /// Skinned positions (and normals, if the mesh has them) of mesh `m` at time `t` of
    /// `animation`, by linear blend skinning, in world space.
    pub fn skin(
        &self,
        m: usize,
        animation: Option<usize>,
        t: f32,
    ) -> Result<(Vec<Vec3>, Vec<Vec3>)> {
        let globals = self.global_transforms(&self.local_transforms(animation, t)?);
        let jm = self.joint_matrices(m, &globals)?;
        let mesh = self.mesh(m)?;
        let mut pos = vec![Vec3::ZERO; mesh.positions.len()];
        skin_lbs(&mesh.positions, &mesh.weights, &jm, &mut pos)?;
        let mut nrm = vec![Vec3::ZERO; mesh.normals.len()];
        if !mesh.normals.is_empty() {
            skin_normals_lbs(&mesh.normals, &mesh.weights, &jm, &mut nrm)?;
        }
        Ok((pos, nrm))
    }

    /// As [`Self::skin`] with dual quaternion skinning (positions only).
    pub fn skin_dual_quaternion(
        &self,
        m: usize,
        animation: Option<usize>,
        t: f32,
    ) -> Result<Vec<Vec3>> {
        let globals = self.global_transforms(&self.local_transforms(animation, t)?);
        let jm = self.joint_matrices(m, &globals)?;
        let mesh = self.mesh(m)?;
        let mut pos = vec![Vec3::ZERO; mesh.positions.len()];
        skin_dqs(&mesh.positions, &mesh.weights, &jm, &mut pos)?;
        Ok(pos)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    // shipped models: `$CGAR_ASSETS/rel`, else the repository's `assets/models/rel`
    use cgar_gltf::test_support::model_path as asset;

    fn v(x: f32) -> Vec4 {
        Vec4::new(x, 0.0, 0.0, 0.0)
    }

    /// A translation channel of node 0 with the keys 0, 2, 6 (in x) at times 0, 1, 3.
    fn keys_0_2_6(interpolation: Interpolation) -> Channel {
        Channel {
            node: 0,
            property: Property::Translation,
            interpolation,
            times: vec![0.0, 1.0, 3.0],
            values: vec![v(0.0), v(2.0), v(6.0)],
        }
    }

    /// LINEAR by hand: translations lerp (keys 0, 2, 6 at times 0, 1, 3: 4 at t = 2, ½ at
    /// t = ¼, and a repeated key time switches at once); rotations slerp between keys that
    /// are normalised first (a key stored at twice unit length), so a quarter of the way
    /// from the identity to 90° about z is 22.5° about z. No keys give zero, one key that
    /// key, and a rotation of zero length the identity.
    #[test]
    fn linear_sampling_by_hand() {
        let lin = keys_0_2_6(Interpolation::Linear);
        assert!((lin.sample(2.0).x - 4.0).abs() < 1e-6);
        assert!((lin.sample(0.25).x - 0.5).abs() < 1e-6);
        assert_eq!(lin.sample(1.0), v(2.0));
        let jump = Channel {
            times: vec![0.0, 1.0, 1.0, 2.0],
            values: vec![v(0.0), v(1.0), v(5.0), v(7.0)],
            ..lin.clone()
        };
        assert!((jump.sample(0.5).x - 0.5).abs() < 1e-6);
        assert_eq!(jump.sample(1.0), v(5.0));
        assert!((jump.sample(1.5).x - 6.0).abs() < 1e-6);
        let (s45, c45) = (45f32.to_radians().sin(), 45f32.to_radians().cos());
        let rot = Channel {
            property: Property::Rotation,
            times: vec![0.0, 2.0],
            values: vec![Vec4::new(0.0, 0.0, 0.0, 2.0), Vec4::new(0.0, 0.0, s45, c45)],
            ..lin.clone()
        };
        let half = 11.25f32.to_radians();
        let want = Vec4::new(0.0, 0.0, half.sin(), half.cos());
        assert!(
            (rot.sample(0.5) - want).length() < 1e-6,
            "{}",
            rot.sample(0.5)
        );
        let none = Channel {
            times: vec![],
            values: vec![],
            ..lin.clone()
        };
        assert_eq!(none.sample(1.0), Vec4::ZERO);
        let one = Channel {
            times: vec![2.0],
            values: vec![v(3.0)],
            ..lin
        };
        assert_eq!(one.sample(0.0), v(3.0));
        assert_eq!(one.sample(5.0), v(3.0));
        let zero = Channel {
            times: vec![0.0],
            values: vec![Vec4::ZERO],
            ..rot
        };
        assert_eq!(zero.sample(0.0), Vec4::W);
    }

    /// STEP holds the previous key; CUBICSPLINE is the Hermite segment of glTF's appendix
    /// (values stored as in-tangent, value, out-tangent; tangents scaled by the key interval);
    /// both clamp outside the keys. By hand at s = ½ of the second interval (Δt = 2):
    /// h₀₀ = h₀₁ = ½, h₁₀ = ⅛, h₁₁ = −⅛, so p = ½·2 + ⅛·2·2 + ½·6 − ⅛·2·3 = 3.75; at s = ¼,
    /// h = (27/32, 9/64, 5/32, −3/64) and p = 2.90625. (The tangents give the segment a cubic
    /// term, 2·2 + 2·2 − 2·6 + 2·3 = 2: with out-tangent 1 it was a parabola, and an s³ taken
    /// wrong went unseen.)
    #[test]
    fn step_and_cubic_spline_sampling_by_hand() {
        let step = keys_0_2_6(Interpolation::Step);
        assert_eq!(step.sample(0.5), v(0.0));
        assert_eq!(step.sample(1.0), v(2.0));
        assert_eq!(step.sample(2.9), v(2.0));
        assert_eq!(step.sample(-1.0), v(0.0));
        assert_eq!(step.sample(9.0), v(6.0));
        let cubic = Channel {
            interpolation: Interpolation::CubicSpline,
            // (in, value, out) per key
            values: vec![
                v(0.0),
                v(0.0),
                v(0.0),
                v(5.0),
                v(2.0),
                v(2.0),
                v(3.0),
                v(6.0),
                v(0.0),
            ],
            ..step.clone()
        };
        for (t, want) in [(2.0, 3.75), (1.5, 2.90625)] {
            let got = cubic.sample(t);
            assert!((got - v(want)).length() < 1e-6, "{t}: {got}");
        }
        assert_eq!(cubic.sample(1.0), v(2.0), "keys are hit exactly");
        assert_eq!(cubic.sample(5.0), v(6.0));
        // a cubic rotation comes out unit length
        let q = |z: f32, w: f32| Vec4::new(0.0, 0.0, z, w);
        let rot = Channel {
            property: Property::Rotation,
            interpolation: Interpolation::CubicSpline,
            times: vec![0.0, 1.0],
            values: vec![
                q(0.0, 0.0),
                q(0.0, 1.0),
                q(0.5, 0.0),
                q(0.5, 0.0),
                q(
                    core::f32::consts::FRAC_1_SQRT_2,
                    core::f32::consts::FRAC_1_SQRT_2,
                ),
                q(0.0, 0.0),
            ],
            ..step
        };
        assert!((rot.sample(0.5).length() - 1.0).abs() < 1e-6);
    }

    const MODELS: [&str; 4] = [
        "SimpleSkin/SimpleSkin.gltf",
        "RiggedSimple/RiggedSimple.gltf",
        "RiggedFigure/RiggedFigure.gltf",
        "CesiumMan/CesiumMan.gltf",
    ];

    /// The bind pose against the rest hierarchy, by hand: each joint's global transform is the
    /// product of its ancestors' node TRS matrices (walked here from the nodes' parent links,
    /// not through `global_transforms`). Every shipped model is bound in its rest pose up to
    /// the root's Z-up → Y-up turn: global(joint)·inverse_bind is one rigid rotation C for all
    /// joints (the identity for SimpleSkin), and skinning at rest returns the bind-pose mesh
    /// turned by C.
    #[test]
    fn the_rest_hierarchy_is_the_bind_pose() {
        for rel in MODELS {
            let path = asset(rel);
            let s = GltfSkins::load(&path).unwrap();
            assert!(!s.meshes.is_empty(), "{rel}: no skinned mesh");
            let by_hand = |mut i: usize| -> Mat4 {
                let mut m = Mat4::IDENTITY;
                loop {
                    let n = &s.nodes[i];
                    m = Mat4::from_scale_rotation_translation(n.scale, n.rotation, n.translation)
                        * m;
                    match n.parent {
                        Some(p) => i = p,
                        None => return m,
                    }
                }
            };
            for (m, mesh) in s.meshes.iter().enumerate() {
                let c0 = by_hand(mesh.joints[0]) * mesh.inverse_bind[0];
                let worst = mesh
                    .joints
                    .iter()
                    .zip(&mesh.inverse_bind)
                    .map(|(j, ibm)| {
                        let d = by_hand(*j) * *ibm - c0;
                        d.to_cols_array().iter().fold(0.0f32, |a, x| a.max(x.abs()))
                    })
                    .fold(0.0f32, f32::max);
                assert!(worst < 1e-5, "{rel}: the joints disagree on C by {worst}");
                let r = glam::Mat3::from_mat4(c0);
                assert!(
                    (r.transpose() * r - glam::Mat3::IDENTITY)
                        .to_cols_array()
                        .iter()
                        .all(|x| x.abs() < 1e-5)
                        && (r.determinant() - 1.0).abs() < 1e-5
                        && c0.w_axis.truncate().length() < 1e-5,
                    "{rel}: C is not a rotation: {c0}"
                );
                let (rest, _) = s.skin(m, None, 0.0).unwrap();
                let scale = mesh
                    .positions
                    .iter()
                    .map(|p| p.abs().max_element())
                    .fold(1.0f32, f32::max);
                for (a, b) in rest.iter().zip(&mesh.positions) {
                    let want = c0.transform_point3(*b);
                    assert!((*a - want).length() <= 1e-5 * scale, "{rel}: {a} vs {want}");
                }
                assert_eq!(mesh.report.off_vertices, 0, "{rel}: {:?}", mesh.report);
            }
        }
    }

    #[test]
    fn mid_animation_poses_are_sane_for_every_model() {
        for rel in MODELS {
            let path = asset(rel);
            let s = GltfSkins::load(&path).unwrap();
            assert!(!s.animations.is_empty(), "{rel}: no animation");
            let t = s.animations[0].duration * 0.3; // SimpleSkin is back at rest half-way
            for m in 0..s.meshes.len() {
                let (rest, _) = s.skin(m, None, 0.0).unwrap();
                let (posed, normals) = s.skin(m, Some(0), t).unwrap();
                assert!(
                    posed.iter().all(|p| p.is_finite()) && normals.iter().all(|n| n.is_finite())
                );
                // the animation moves the mesh, but keeps it about its size
                let moved = posed
                    .iter()
                    .zip(&rest)
                    .map(|(a, b)| (*a - *b).length())
                    .fold(0.0f32, f32::max);
                let extent = |v: &[Vec3]| {
                    let (lo, hi) = v.iter().fold((Vec3::MAX, Vec3::MIN), |(lo, hi), p| {
                        (lo.min(*p), hi.max(*p))
                    });
                    (hi - lo).length()
                };
                assert!(
                    moved > 1e-4 * extent(&rest),
                    "{rel}: nothing moved at t = {t}"
                );
                assert!(
                    extent(&posed) < 2.0 * extent(&rest) + 1e-6,
                    "{rel}: the mesh exploded"
                );
                for n in &normals {
                    assert!(n.length() == 0.0 || (n.length() - 1.0).abs() < 1e-4);
                }
                // dual quaternions and linear blending agree exactly where a vertex follows a
                // single joint (both apply that joint's rigid motion)
                let dq = s.skin_dual_quaternion(m, Some(0), t).unwrap();
                let mesh = &s.meshes[m];
                let mut single = 0;
                for v in 0..posed.len() {
                    assert!(dq[v].is_finite());
                    if mesh
                        .weights
                        .influences(v)
                        .filter(|x| x.1 > 0.999_99)
                        .count()
                        == 1
                    {
                        single += 1;
                        assert!(
                            (dq[v] - posed[v]).length() <= 1e-4 * extent(&rest).max(1.0),
                            "{rel}: vertex {v}"
                        );
                    }
                }
                assert!(single > 0, "{rel}: no single-joint vertex to compare");
            }
        }
    }

    /// The in-memory parse reads what the file parse reads; an external buffer cannot resolve.
    #[test]
    fn from_slice_equals_load() {
        for rel in MODELS {
            let path = asset(rel);
            let bytes = std::fs::read(&path).unwrap();
            assert_eq!(
                GltfSkins::from_slice(&bytes, rel).unwrap(),
                GltfSkins::load(&path).unwrap(),
                "{rel}"
            );
        }
        let external =
            br#"{"asset":{"version":"2.0"},"buffers":[{"uri":"skin.bin","byteLength":4}]}"#;
        let e = GltfSkins::from_slice(external, "external.gltf").unwrap_err();
        assert!(e.to_string().contains("external.gltf"), "{e}");
    }

    /// SimpleSkin: joint 1 rotates about z; a vertex weighted only to it turns with it.
    #[test]
    fn simple_skin_follows_its_joint() {
        let path = asset("SimpleSkin/SimpleSkin.gltf");
        let s = GltfSkins::load(&path).unwrap();
        let mesh = &s.meshes[0];
        // at a key time the pose is the file's key itself: joint 1's rotation there, put on its
        // node's TRS and under its parent by hand (SimpleSkin's joint 0 does not move), gives
        // the joint's global transform independently of the sampler and the hierarchy code
        let joint = mesh.joints[1];
        let ch = s.animations[0]
            .channels
            .iter()
            .find(|c| c.node == joint && c.property == Property::Rotation)
            .expect("SimpleSkin animates joint 1's rotation");
        // the key turned furthest from rest
        let k = (0..ch.times.len())
            .max_by(|&a, &b| {
                let angle = |i: usize| Quat::from_vec4(ch.values[i]).angle_between(Quat::IDENTITY);
                angle(a).total_cmp(&angle(b))
            })
            .unwrap();
        let t = ch.times[k];
        let key = Quat::from_vec4(ch.values[k]).normalize();
        assert!(
            key.angle_between(Quat::IDENTITY) > 0.1,
            "a key away from rest"
        );
        let trs =
            |n: &Node, r: Quat| Mat4::from_scale_rotation_translation(n.scale, r, n.translation);
        let node = &s.nodes[joint];
        let parent = node.parent.map_or(Mat4::IDENTITY, |p| {
            let pn = &s.nodes[p];
            assert!(
                pn.parent.is_none(),
                "SimpleSkin's joint 1 hangs from the root joint"
            );
            trs(pn, pn.rotation)
        });
        let global = parent * trs(node, key);
        let (posed, _) = s.skin(0, Some(0), t).unwrap();
        let mut checked = 0;
        for v in 0..mesh.positions.len() {
            let inf: Vec<(usize, f32)> = mesh.weights.influences(v).collect();
            if inf.len() == 1 && inf[0].0 == 1 {
                let want = (global * mesh.inverse_bind[1]).transform_point3(mesh.positions[v]);
                assert!(
                    (posed[v] - want).length() < 1e-5,
                    "{v}: {} vs {want}",
                    posed[v]
                );
                checked += 1;
            }
        }
        assert!(checked > 0);
        // and the top of the skin has moved sideways from the rest pose
        let (rest, _) = s.skin(0, None, 0.0).unwrap();
        let top = mesh.positions.len() - 1;
        assert!((posed[top].x - rest[top].x).abs() > 0.1);
    }

    /// The 2017 revisions of CesiumMan and RiggedFigure carry weights that do not sum to 1:
    /// the loader reports them and renormalises.
    #[test]
    fn bad_weight_sums_are_reported() {
        for rel in [
            "CesiumMan/khronos-2017-d9c5cbf/CesiumMan.gltf",
            "RiggedFigure/khronos-2017-d9c5cbf/RiggedFigure.gltf",
        ] {
            let path = asset(rel);
            let s = GltfSkins::load(&path).unwrap();
            let off: usize = s.meshes.iter().map(|m| m.report.off_vertices).sum();
            assert!(
                off > 0,
                "{rel}: expected non-normalised weights to be reported"
            );
            let min = s
                .meshes
                .iter()
                .map(|m| m.report.min_sum)
                .fold(f32::INFINITY, f32::min);
            assert!(min < 0.9, "{rel}: min sum {min}");
            for m in &s.meshes {
                for v in 0..m.weights.len() {
                    let sum: f32 = m.weights.influences(v).map(|x| x.1).sum();
                    assert!((sum - 1.0).abs() < 1e-5);
                }
            }
        }
    }

    #[test]
    fn malformed_files_name_the_file() {
        let dir = std::env::temp_dir().join(format!("cgar-gltf-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let bad = dir.join("broken.gltf");
        std::fs::write(&bad, b"{ this is not json").unwrap();
        let e = GltfSkins::load(&bad).unwrap_err();
        // The loader's own error travels as the source, not as its string.
        let source = std::error::Error::source(&e).expect("the glTF error is the source");
        assert!(
            matches!(
                source.downcast_ref::<GltfError>(),
                Some(GltfError::Syntax { file, .. }) if file.ends_with("broken.gltf")
            ),
            "{source:?}"
        );
        let e = e.to_string();
        assert!(e.contains("broken.gltf"), "{e}");
        let missing = dir.join("missing-buffer.gltf");
        std::fs::write(
            &missing,
            br#"{"asset":{"version":"2.0"},"buffers":[{"uri":"nope.bin","byteLength":12}]}"#,
        )
        .unwrap();
        assert!(
            GltfSkins::load(&missing)
                .unwrap_err()
                .to_string()
                .contains("missing-buffer.gltf")
        );
        assert!(GltfSkins::load(dir.join("does-not-exist.gltf")).is_err());
    }

    /// What skinning needs beyond the reader's checks, on SimpleSkin edited in memory: a
    /// skinned primitive missing either JOINTS_0 or WEIGHTS_0 is refused; a zero weight may
    /// name any joint (glTF pads with zeros) and adds no influence, a positive one must name a
    /// joint of the skin.
    #[test]
    fn skinned_primitives_need_joints_and_weights_for_their_skin() {
        let path = asset("SimpleSkin/SimpleSkin.gltf");
        let doc = GltfDocument::load_with(&path, ReadParams { images: false }).unwrap();
        let mesh = doc
            .nodes
            .iter()
            .find(|n| n.skin.is_some())
            .and_then(|n| n.mesh)
            .expect("SimpleSkin has a skinned node");
        let edited = |edit: &dyn Fn(&mut cgar_gltf::Primitive)| {
            let mut d = doc.clone();
            edit(&mut d.meshes[mesh].primitives[0]);
            GltfSkins::from_document(&d, "edited.gltf")
        };
        for e in [
            edited(&|p| p.weights.clear()).unwrap_err(),
            edited(&|p| p.joints.clear()).unwrap_err(),
        ] {
            assert!(
                e.to_string().contains("has no JOINTS_0 or WEIGHTS_0"),
                "{e}"
            );
        }
        let original = GltfSkins::from_document(&doc, "SimpleSkin.gltf").unwrap();
        let count = |s: &GltfSkins| s.meshes[0].weights.influences(0).count();
        // vertex 0 with a zero weight on joint 99 in its last slot
        let padded = edited(&|p| {
            p.joints[0][3] = 99;
            p.weights[0][3] = 0.0;
        })
        .unwrap();
        assert!(count(&original) <= 3, "slot 3 of vertex 0 was free");
        assert_eq!(count(&padded), count(&original));
        let e = edited(&|p| {
            p.joints[0][3] = 99;
            p.weights[0][3] = 0.25;
        })
        .unwrap_err();
        assert!(e.to_string().contains("vertex 0 uses joint 99"), "{e}");
    }
}
