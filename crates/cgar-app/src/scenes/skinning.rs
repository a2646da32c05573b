//! Scene 6.2: skinning (Skript 6.2) — a generated two-bone arm bent or twisted by joint
//! sliders, skinned by the lecture's nearest-bone rule, by Gaussian weights (σ slider) or by
//! dual quaternions; weights shown as colours; and CesiumMan, built in (glTF
//! linear blend skinning) with its clip playing, paused or scrubbed.

use crate::error::AppError;
#[cfg(not(target_arch = "wasm32"))]
use std::path::PathBuf;

use cgar_render::mesh::Mesh;
use cgar_render::overlay::{Billboard, LineVertex, PointBlend};
use cgar_render::renderer::{DrawItem, GpuMesh, Material, Overlay, SkinInfluence, SkinPose};
use cgar_sim::anim::gltf::GltfSkins;
use cgar_sim::anim::skeleton::Skeleton;
use cgar_sim::anim::skinning::{
    Influences4, SkinWeights, bone_matrices, bone_segments, gaussian, gaussian_weights,
    nearest_bone_weights, skin_dqs, skin_lbs,
};
use glam::{Mat4, Vec3, Vec4};

use super::SceneInfo;
use super::{Lazy, Preset};
use crate::gfx::Gfx;
use crate::view3d::{Content, OrbitCamera, Viewport3d};

/// How the arm is skinned.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum SkinMode {
    /// Each vertex follows its nearest bone (Skript 6.2.1).
    Nearest,
    /// Gaussian weights over all bones, linear blend (Skript 6.2.3).
    Gaussian,
    /// Gaussian weights, dual quaternion blend (Kavan et al. 2007).
    DualQuaternion,
}

/// What the second joint does.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum JointKind {
    /// Bend about z.
    Bend,
    /// Twist about the bone's own axis (x): LBS collapses, DQS keeps the volume.
    Twist,
}

/// Settings of the skinning scene.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SkinningSettings {
    /// Show CesiumMan instead of the arm.
    pub cesium_man: bool,
    /// Skinning mode of the arm.
    pub mode: SkinMode,
    /// The second joint's kind.
    pub joint: JointKind,
    /// Root joint angle, degrees.
    pub angle0_deg: f32,
    /// Second joint angle, degrees.
    pub angle1_deg: f32,
    /// Gaussian σ (m), when not estimated.
    pub sigma: f32,
    /// Estimate σ from the mesh (the RMS distance of the vertices to their nearest bone,
    /// Skript 6.2.3) instead of using [`Self::sigma`].
    pub estimate_sigma: bool,
    /// Gaussian weights over the n nearest bones only; 0 = all bones.
    pub nearest_n: usize,
    /// The vertex whose weights the panel lists.
    pub picked_vertex: usize,
    /// Show the weights as coloured points.
    pub show_weights: bool,
    /// Play CesiumMan's clip.
    pub playing: bool,
    /// Where CesiumMan is skinned (settings saved before it existed: the GPU).
    #[serde(default = "gpu")]
    pub cesium_on: SkinOn,
}

fn gpu() -> SkinOn {
    SkinOn::Gpu
}

impl Default for SkinningSettings {
    fn default() -> Self {
        Self {
            cesium_man: false,
            mode: SkinMode::Gaussian,
            joint: JointKind::Bend,
            angle0_deg: 0.0,
            angle1_deg: 60.0,
            sigma: 0.25,
            estimate_sigma: false,
            nearest_n: 0,
            picked_vertex: 0,
            show_weights: false,
            playing: true,
            cesium_on: SkinOn::Gpu,
        }
    }
}

/// The arm's skeleton and rest mesh.
pub fn arm(joint: JointKind) -> Result<(Skeleton, Mesh), AppError> {
    let axis = match joint {
        JointKind::Bend => Vec3::Z,
        JointKind::Twist => Vec3::X,
    };
    let sk = Skeleton::chain(&[(1.0, Vec3::Z), (1.0, axis)])?;
    let mesh = Mesh::cylinder(0.2, 2.0, 40, 24)?;
    Ok((sk, mesh))
}

/// The arm's weights for the settings, and the σ used (none for nearest-bone skinning).
fn weights_for(
    s: &SkinningSettings,
    mesh: &Mesh,
    bones: &[cgar_math::geometry::Segment<Vec3>],
) -> Result<(SkinWeights, Option<f32>), AppError> {
    match s.mode {
        SkinMode::Nearest => nearest_bone_weights(&mesh.positions, bones)
            .map(|w| (w, None))
            .map_err(AppError::from),
        SkinMode::Gaussian | SkinMode::DualQuaternion => {
            let sigma = (!s.estimate_sigma).then_some(s.sigma);
            let nearest = (s.nearest_n > 0).then_some(s.nearest_n);
            gaussian_weights(&mesh.positions, bones, sigma, nearest)
                .map(|(w, sigma)| (w, Some(sigma)))
                .map_err(AppError::from)
        }
    }
}

/// One bone's share in a vertex (Skript 6.2.2–6.2.3).
#[derive(Debug, Clone, PartialEq)]
pub struct BoneShare {
    /// The bone.
    pub bone: usize,
    /// λ of the foot of the perpendicular on the bone's line, before the clamp.
    pub lambda: f32,
    /// λ clamped to the bone, [0, 1].
    pub clamped: f32,
    /// dᵢ: the distance from the bone (the segment).
    pub distance: f32,
    /// The weight before normalisation: ω(dᵢ) for Gaussian weights, 1 or 0 for the nearest bone.
    pub raw: f32,
    /// The weight used (normalised; 0 when this bone is not among the vertex's influences).
    pub weight: f32,
    /// v′ᵢ = T_B′ · T_B⁻¹ · v: where this bone alone takes the vertex.
    pub moved: Vec3,
}

/// One vertex of the arm: its rest position, σ, every bone's share and the blended result.
#[derive(Debug, Clone, PartialEq)]
pub struct VertexBreakdown {
    /// The rest position.
    pub rest: Vec3,
    /// The σ used (none for nearest-bone skinning).
    pub sigma: Option<f32>,
    /// Per bone.
    pub bones: Vec<BoneShare>,
    /// Σ wᵢ v′ᵢ (linear blend).
    pub blended: Vec3,
    /// The dual-quaternion blend of the same weights.
    pub dual_quaternion: Vec3,
}

/// Everything the panel shows of the arm's vertex `v`.
pub fn arm_vertex(s: &SkinningSettings, v: usize) -> Result<VertexBreakdown, AppError> {
    let (sk, mesh) = arm(s.joint)?;
    let bones = bone_segments(&sk, &sk.rest_pose())?;
    let (w, sigma) = weights_for(s, &mesh, &bones)?;
    let p = *mesh.positions.get(v).ok_or_else(|| {
        AppError::setting(format!("the arm has {} vertices", mesh.positions.len()))
    })?;
    let pose = sk.pose_from_angles(&[s.angle0_deg.to_radians(), s.angle1_deg.to_radians()])?;
    let mats = bone_matrices(&sk, &pose)?;
    let influences: Vec<(usize, f32)> = w.influences(v).collect();
    let nearest = bones
        .iter()
        .enumerate()
        .map(|(i, b)| (i, b.distance(p)))
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map_or(0, |x| x.0);
    let shares = bones
        .iter()
        .enumerate()
        .map(|(i, b)| {
            let axis = b.end - b.start;
            let closest = b.closest(p);
            BoneShare {
                bone: i,
                lambda: (p - b.start).dot(axis) / axis.length_squared(),
                clamped: closest.lambda,
                distance: closest.distance,
                raw: match sigma {
                    Some(sigma) => gaussian(closest.distance, sigma),
                    None => f32::from(i == nearest),
                },
                weight: influences.iter().find(|x| x.0 == i).map_or(0.0, |x| x.1),
                moved: mats[i].transform_point3(p),
            }
        })
        .collect::<Vec<_>>();
    let blended = shares.iter().map(|b| b.moved * b.weight).sum();
    let one = SkinWeights::from_lists(&[influences])?;
    let mut dq = [Vec3::ZERO];
    skin_dqs(&[p], &one, &mats, &mut dq)?;
    Ok(VertexBreakdown {
        rest: p,
        sigma,
        bones: shares,
        blended,
        dual_quaternion: dq[0],
    })
}

/// The panel's rows for one vertex.
pub fn vertex_checks(x: &VertexBreakdown) -> Vec<super::Check> {
    let mut rows = vec![super::Check::new("rest position v", super::fmt3(x.rest))];
    if let Some(sigma) = x.sigma {
        rows.push(super::Check::new("σ", format!("{sigma:.4} m")));
    }
    const NAMES: [[&str; 3]; 2] = [
        [
            "bone 1: λ → clamped, d",
            "bone 1: ω(d), weight",
            "bone 1: v′ = T_B′·T_B⁻¹·v",
        ],
        [
            "bone 2: λ → clamped, d",
            "bone 2: ω(d), weight",
            "bone 2: v′ = T_B′·T_B⁻¹·v",
        ],
    ];
    for b in &x.bones {
        let names = NAMES[b.bone.min(1)];
        rows.push(super::Check::new(
            names[0],
            format!("{:.3} → {:.3}, {:.4} m", b.lambda, b.clamped, b.distance),
        ));
        rows.push(super::Check::new(
            names[1],
            format!("{:.4}, {:.4}", b.raw, b.weight),
        ));
        rows.push(super::Check::new(names[2], super::fmt3(b.moved)));
    }
    rows.push(super::Check::new(
        "v′ = Σ w_i v′_i (linear blend)",
        super::fmt3(x.blended),
    ));
    rows.push(super::Check::new(
        "v′ (dual quaternions)",
        super::fmt3(x.dual_quaternion),
    ));
    rows
}

/// The skinned arm positions and the weights used.
pub fn skin_arm(
    s: &SkinningSettings,
) -> Result<(Vec<Vec3>, SkinWeights, Skeleton, Mesh), AppError> {
    let (sk, mesh) = arm(s.joint)?;
    let rest = sk.rest_pose();
    let bones = bone_segments(&sk, &rest)?;
    let (weights, _) = weights_for(s, &mesh, &bones)?;
    let pose = sk.pose_from_angles(&[s.angle0_deg.to_radians(), s.angle1_deg.to_radians()])?;
    let mats = bone_matrices(&sk, &pose)?;
    let mut out = vec![Vec3::ZERO; mesh.positions.len()];
    match s.mode {
        SkinMode::DualQuaternion => skin_dqs(&mesh.positions, &weights, &mats, &mut out),
        _ => skin_lbs(&mesh.positions, &weights, &mats, &mut out),
    }?;
    Ok((out, weights, sk, mesh))
}

/// CesiumMan (CC-BY 4.0, © Cesium; `crates/cgar-app/assets/CREDITS.md`), built into the
/// desktop binary so that an installed app needs no asset folder. (The page fetches it beside
/// the wasm when a scene first needs him: 690 kB less to load before the first frame.)
#[cfg(not(target_arch = "wasm32"))]
const CESIUM_MAN: &[u8] = include_bytes!("../../assets/CesiumMan.gltf");

/// The credit CC BY 4.0 asks for, shown wherever CesiumMan is drawn.
pub const CESIUM_CREDIT: &str = "CesiumMan © Cesium, CC BY 4.0 (creativecommons.org/licenses/by/4.0), from Khronos' glTF samples";

/// CesiumMan's skins: from `$CGAR_ASSETS/CesiumMan/CesiumMan.gltf` when `CGAR_ASSETS` is set,
/// else the copy built into the app.
#[cfg(not(target_arch = "wasm32"))]
fn cesium_skins() -> Result<GltfSkins, AppError> {
    match std::env::var_os("CGAR_ASSETS") {
        Some(dir) => GltfSkins::load(PathBuf::from(dir).join("CesiumMan/CesiumMan.gltf")),
        None => GltfSkins::from_slice(CESIUM_MAN, "CesiumMan.gltf (built in)"),
    }
    .map_err(AppError::from)
}

/// CesiumMan's skins in the browser: `CesiumMan.gltf` beside the page, fetched on first use
/// ([`AppError::Pending`] until it has arrived).
#[cfg(target_arch = "wasm32")]
fn cesium_skins() -> Result<GltfSkins, AppError> {
    let bytes = crate::page::fetched("CesiumMan.gltf")?;
    GltfSkins::from_slice(&bytes, "CesiumMan.gltf").map_err(AppError::from)
}

/// Where CesiumMan's vertices are skinned.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum SkinOn {
    /// In the vertex shader: a frame uploads the joints' matrices (96 bytes a joint).
    Gpu,
    /// By cgar-sim's `skin_lbs` (the reference): a frame uploads every vertex (32 bytes each).
    Cpu,
}

/// One of CesiumMan's meshes: on the GPU with its skin, its bind pose, and its last
/// CPU-skinned copy.
pub(crate) struct CesiumPart {
    /// The skinned mesh on the GPU.
    pub(crate) gpu: GpuMesh,
    bind: Mesh,
    /// The positions and normals of the last CPU skinning (the bind pose before any).
    pub(crate) cpu: Mesh,
    /// Whether the GPU's vertices hold CPU-skinned positions (else the bind pose).
    vertices_skinned: bool,
}

/// CesiumMan's skins and his meshes.
pub(crate) type Cesium = (GltfSkins, Vec<CesiumPart>);

/// A vertex's four strongest influences for the vertex shader (renormalised), from the skin's
/// weights.
pub(crate) fn gpu_influences(weights: &SkinWeights) -> Result<Vec<SkinInfluence>, AppError> {
    let four = Influences4::from_weights(weights)?;
    Ok(four
        .joints
        .iter()
        .zip(&four.weights)
        .map(|(joints, weights)| SkinInfluence {
            joints: *joints,
            weights: *weights,
        })
        .collect())
}

/// CesiumMan's skins, and his meshes uploaded with their skins (the skinning scene, the live
/// AR scene).
pub(crate) fn load_cesium(gfx: &Gfx) -> Result<Cesium, AppError> {
    let skins = cesium_skins()?;
    let mut parts = Vec::new();
    for m in &skins.meshes {
        let bind = Mesh::new(m.positions.clone(), m.normals.clone(), m.indices.clone())?;
        let gpu = GpuMesh::upload_skinned(
            &gfx.gpu,
            &bind,
            &gpu_influences(&m.weights)?,
            m.joints.len(),
        )?;
        parts.push(CesiumPart {
            gpu,
            cpu: bind.clone(),
            bind,
            vertices_skinned: false,
        });
    }
    Ok((skins, parts))
}

/// CesiumMan's meshes posed (linear blend) at time `t` of his first clip, skinned `on` the
/// GPU or the CPU; returns the bytes uploaded.
pub(crate) fn pose_cesium(
    skins: &GltfSkins,
    parts: &mut [CesiumPart],
    gfx: &Gfx,
    t: f32,
    on: SkinOn,
) -> Result<usize, AppError> {
    let globals = skins.global_transforms(&skins.local_transforms(Some(0), t)?);
    let mut bytes = 0;
    for (m, part) in parts.iter_mut().enumerate() {
        let joints = skins.joint_matrices(m, &globals)?;
        match on {
            SkinOn::Gpu => {
                if part.vertices_skinned {
                    part.gpu.update(&gfx.gpu, &part.bind)?;
                    part.vertices_skinned = false;
                }
                part.gpu.pose(&gfx.gpu, SkinPose::Linear(&joints))?;
                bytes += 96 * joints.len();
            }
            SkinOn::Cpu => {
                let (pos, nrm) = skins.skin(m, Some(0), t)?;
                part.cpu.positions = pos;
                part.cpu.normals = if nrm.len() == part.cpu.positions.len() {
                    nrm
                } else {
                    Vec::new()
                };
                part.gpu.update(&gfx.gpu, &part.cpu)?;
                part.vertices_skinned = true;
                // the vertices hold the skinned pose: the shader's joints stay at rest
                part.gpu.pose(
                    &gfx.gpu,
                    SkinPose::Linear(&vec![Mat4::IDENTITY; joints.len()]),
                )?;
                bytes += 32 * part.cpu.positions.len() + 96 * joints.len();
            }
        }
    }
    Ok(bytes)
}

/// Scene 6.2: skeletons and skinning (Skript 6.2).
pub struct SkinningScene {
    /// The settings.
    pub settings: SkinningSettings,
    /// CesiumMan's clip time, s.
    pub time: f32,
    /// The arm on the GPU, with its rest mesh and the settings it was skinned with.
    arm: Option<(GpuMesh, Mesh, SkinningSettings)>,
    cesium: Lazy<Cesium>,
    /// The clip time and skinning device CesiumMan was last posed at: a paused clip is not
    /// posed (nor drawn) again.
    posed: Option<(f32, SkinOn)>,
    lines: Vec<LineVertex>,
    points: Vec<Billboard>,
    /// The status line.
    pub status: String,
    viewport: Viewport3d,
}

impl Default for SkinningScene {
    fn default() -> Self {
        Self {
            settings: SkinningSettings::default(),
            time: 0.0,
            arm: None,
            cesium: Lazy::Untried,
            posed: None,
            lines: Vec::new(),
            points: Vec::new(),
            status: String::new(),
            viewport: Viewport3d::new(OrbitCamera::new(Vec3::new(1.0, 0.3, 0.0), 4.0, 0.3, 0.3)),
        }
    }
}

/// CesiumMan's material (also on the marker in the live AR scene).
pub(crate) const SKIN_MATERIAL: Material = Material {
    base_color: Vec4::new(0.85, 0.75, 0.6, 1.0),
    specular: 0.3,
    shininess: 32.0,
};

impl SkinningScene {
    /// CesiumMan at this frame's clip time.
    fn update_cesium(&mut self, gfx: &Gfx, dt: f32) {
        self.lines.clear();
        self.points.clear();
        let (skins, meshes) = match self.cesium.get_or_init(|| load_cesium(gfx)) {
            Ok(c) => c,
            Err(e) => {
                self.status = e.to_string();
                return;
            }
        };
        if self.settings.playing {
            let d = skins
                .animations
                .first()
                .map_or(1.0, |a| a.duration.max(1e-3));
            self.time = (self.time + dt) % d;
        }
        let on = self.settings.cesium_on;
        if self.posed == Some((self.time, on)) {
            return;
        }
        self.posed = Some((self.time, on));
        self.status = match pose_cesium(skins, meshes, gfx, self.time, on) {
            Ok(bytes) => format!(
                "t = {:.2} s, {} meshes, skinned on the {}: {:.1} kB uploaded a frame",
                self.time,
                meshes.len(),
                if on == SkinOn::Gpu { "GPU" } else { "CPU" },
                bytes as f32 / 1000.0
            ),
            Err(e) => e.to_string(),
        };
    }

    /// The arm, skinned again only when the settings changed.
    fn update_arm(&mut self, gfx: &Gfx) {
        let s = &self.settings;
        if self.arm.as_ref().is_some_and(|(_, _, done)| done == s) {
            return;
        }
        let (pos, weights, sk, rest_mesh) = match skin_arm(s) {
            Ok(r) => r,
            Err(e) => {
                self.status = e.to_string();
                return;
            }
        };
        let reuse = self
            .arm
            .take()
            .filter(|(_, m, done)| done.joint == s.joint && m.positions.len() == pos.len());
        let (g, _, _) = match reuse {
            Some(a) => a,
            None => match GpuMesh::upload(&gfx.gpu, &rest_mesh) {
                Ok(g) => (g, rest_mesh.clone(), s.clone()),
                Err(e) => {
                    self.status = e.to_string();
                    return;
                }
            },
        };
        let mut mesh = rest_mesh;
        mesh.positions = pos.clone();
        mesh.normals.clear();
        self.status = match g.update(&gfx.gpu, &mesh) {
            Ok(()) => format!("{} vertices, {} bones", pos.len(), sk.bones().len()),
            Err(e) => e.to_string(),
        };
        self.lines.clear();
        if let Ok(pose) =
            sk.pose_from_angles(&[s.angle0_deg.to_radians(), s.angle1_deg.to_radians()])
            && let Ok(joints) = sk.joint_positions(&pose)
        {
            for (a, b) in joints {
                for p in [a, b] {
                    self.lines.push(LineVertex {
                        position: p.to_array(),
                        color: [0.2, 1.0, 0.4, 1.0],
                    });
                }
            }
        }
        self.points.clear();
        if s.show_weights {
            for (v, p) in pos.iter().enumerate() {
                let w1: f32 = weights
                    .influences(v)
                    .filter(|(b, _)| *b == 1)
                    .map(|(_, w)| w)
                    .sum();
                self.points.push(Billboard {
                    center: p.to_array(),
                    size: 0.05,
                    color: [w1, 0.2, 1.0 - w1, 1.0],
                });
            }
        }
        // the vertex whose weights the panel lists
        if let Some(p) = pos.get(s.picked_vertex) {
            self.points.push(Billboard {
                center: p.to_array(),
                size: 0.09,
                color: [1.0, 0.9, 0.2, 1.0],
            });
        }
        self.arm = Some((g, mesh, s.clone()));
    }

    /// The arm's vertex under `pixel` of the view drawn with `pipeline`: the corner of the hit
    /// triangle nearest to the hit point, on the skinned mesh as drawn.
    fn pick_vertex(
        &self,
        pipeline: &cgar_math::camera::GpuPipeline,
        pixel: glam::Vec2,
    ) -> Option<usize> {
        let (_, mesh, _) = self.arm.as_ref()?;
        let scene = cgar_render::picking::PickScene::build(&[(mesh, Mat4::IDENTITY)]).ok()?;
        let hit = scene.pick(pipeline, pixel).ok()??;
        let tri = mesh.indices.get(3 * hit.triangle..3 * hit.triangle + 3)?;
        tri.iter().map(|&i| i as usize).min_by(|&a, &b| {
            let d = |i: usize| (mesh.positions[i] - hit.point).length_squared();
            d(a).total_cmp(&d(b))
        })
    }
}

impl super::SceneData for SkinningScene {
    super::settings_field!(SkinningSettings);
    const INFO: &'static SceneInfo = &SceneInfo::new("skinning", "6.2 Skinning")
        .section("Skript 6.2.1–6.2.3 (nearest bone, distance to a segment, Gaussian weights)")
        .gpu();
    const PRESETS: &'static [(Preset, super::PresetFn<Self>)] = &[
        (super::LECTURE, |s| {
            s.settings = SkinningSettings {
                mode: SkinMode::Nearest,
                ..SkinningSettings::default()
            }
        }),
        (
            Preset::new("6.2.3", "Gaussian, σ estimated (6.2.3)"),
            |s| {
                s.settings = SkinningSettings {
                    mode: SkinMode::Gaussian,
                    estimate_sigma: true,
                    ..SkinningSettings::default()
                }
            },
        ),
        // vertex 720: ring 30 of 40 at angle 0, (1.5, 0.2, 0), halfway along bone 2
        (
            Preset::new("vertex", "one vertex by hand (6.2.2–6.2.3)"),
            |s| {
                s.settings = SkinningSettings {
                    picked_vertex: 720,
                    ..SkinningSettings::default()
                }
            },
        ),
        (Preset::new("twist", "twist: LBS vs DQS"), |s| {
            s.settings = SkinningSettings {
                mode: SkinMode::DualQuaternion,
                joint: JointKind::Twist,
                angle1_deg: 150.0,
                ..SkinningSettings::default()
            }
        }),
    ];
    // the main control: the second joint's angle.
    #[cfg(test)]
    const MAIN_CONTROL: super::MainControl<Self> =
        super::MainControl::<Self>::slider("joint 2 °", 90.0, |s| s.settings.angle1_deg == 90.0);
    #[cfg(test)]
    fn shows(preset: &str) -> Option<Vec<String>> {
        Some(match preset {
            // nearest bone: the root vertex follows bone 1 alone
            "lecture" => vec!["bone 1: ω(d), weight = 1.0000, 1.0000".into()],
            "6.2.3" => vec!["~σ = 0.".into(), "~bone 2: ω(d), weight = ".into()],
            "vertex" => hand_vertex_720(),
            "twist" => vec!["~bone 2: ω(d), weight = ".into()],
            _ => return None,
        })
    }
}

/// The `vertex` preset's rows by hand: v = (1.5, 0.2, 0), σ = 0.25, joint 2 bent 60° about z at
/// (1, 0, 0). Bone 1 ((0,0,0)–(1,0,0)): λ = 1.5, clamped to 1, d₁ = √(0.5² + 0.2²); bone 2:
/// λ = 0.5, d₂ = 0.2; ω(d) = exp(−d²/2σ²)/√(2πσ²); v′₁ = v (bone 1 does not move), v′₂ = (1, 0, 0)
/// + R₆₀(0.5, 0.2, 0).
#[cfg(test)]
fn hand_vertex_720() -> Vec<String> {
    let sigma = 0.25f64;
    let omega = |d: f64| {
        (-(d * d) / (2.0 * sigma * sigma)).exp() / (std::f64::consts::TAU * sigma * sigma).sqrt()
    };
    let (d1, d2) = ((0.25f64 + 0.04).sqrt(), 0.2);
    let (o1, o2) = (omega(d1), omega(d2));
    let (w1, w2) = (o1 / (o1 + o2), o2 / (o1 + o2));
    let (c, s) = (0.5f64, 3f64.sqrt() / 2.0);
    let moved2 = (1.0 + 0.5 * c - 0.2 * s, 0.5 * s + 0.2 * c);
    let blend = (w1 * 1.5 + w2 * moved2.0, w1 * 0.2 + w2 * moved2.1);
    vec![
        "rest position v = (1.500, 0.200, 0.000)".into(),
        format!("bone 1: λ → clamped, d = 1.500 → 1.000, {d1:.4} m"),
        format!("bone 1: ω(d), weight = {o1:.4}, {w1:.4}"),
        "bone 1: v′ = T_B′·T_B⁻¹·v = (1.500, 0.200, 0.000)".into(),
        format!("bone 2: λ → clamped, d = 0.500 → 0.500, {d2:.4} m"),
        format!("bone 2: ω(d), weight = {o2:.4}, {w2:.4}"),
        format!(
            "bone 2: v′ = T_B′·T_B⁻¹·v = ({:.3}, {:.3}, 0.000)",
            moved2.0, moved2.1
        ),
        format!(
            "v′ = Σ w_i v′_i (linear blend) = ({:.3}, {:.3}, 0.000)",
            blend.0, blend.1
        ),
    ]
}

impl super::Scene for SkinningScene {
    fn animated(&self) -> bool {
        self.settings.cesium_man && self.settings.playing
    }

    fn update(&mut self, gfx: Option<&Gfx>, dt: f32) {
        let Some(gfx) = gfx else { return };
        if self.settings.cesium_man {
            self.update_cesium(gfx, dt);
        } else {
            self.update_arm(gfx);
        }
    }

    fn panel(&mut self, ui: &mut egui::Ui) {
        let s = &mut self.settings;
        ui.heading("Skinning (Skript 6.2)");
        ui.horizontal(|ui| {
            ui.radio_value(&mut s.cesium_man, false, "generated arm")
                .on_hover_text("a two-bone cylinder made for the lecture's example");
            ui.radio_value(&mut s.cesium_man, true, "CesiumMan (glTF)")
                .on_hover_text("the walking CesiumMan from the glTF sample models");
        });
        if s.cesium_man {
            ui.small(CESIUM_CREDIT);
            ui.checkbox(&mut s.playing, "play");
            ui.horizontal(|ui| {
                ui.label("skin on the");
                ui.radio_value(&mut s.cesium_on, SkinOn::Gpu, "GPU")
                    .on_hover_text("in the vertex shader: each frame uploads the joints only");
                ui.radio_value(&mut s.cesium_on, SkinOn::Cpu, "CPU")
                    .on_hover_text(
                        "cgar-sim's skin_lbs, the reference: each frame uploads every vertex",
                    );
            });
            ui.add(egui::Slider::new(&mut self.time, 0.0..=2.0).text("time s"))
                .on_hover_text(crate::scenes::range_tip(
                    "time in CesiumMan's walk cycle, seconds",
                    0.0..=2.0,
                ));
        } else {
            ui.horizontal(|ui| {
                ui.radio_value(&mut s.mode, SkinMode::Nearest, "nearest")
                    .on_hover_text("every vertex follows its nearest bone only (Skript 6.2.1)");
                ui.radio_value(&mut s.mode, SkinMode::Gaussian, "Gaussian LBS")
                    .on_hover_text("linear blend skinning with Gaussian distance weights");
                ui.radio_value(&mut s.mode, SkinMode::DualQuaternion, "dual quat")
                    .on_hover_text(
                        "dual quaternion skinning: no candy-wrapper collapse under a twist",
                    );
            });
            ui.horizontal(|ui| {
                ui.radio_value(&mut s.joint, JointKind::Bend, "bend")
                    .on_hover_text("bend the second joint sideways (the lecture's example)");
                ui.radio_value(&mut s.joint, JointKind::Twist, "twist")
                    .on_hover_text("turn the second bone about its own axis");
            });
            ui.add(egui::Slider::new(&mut s.angle0_deg, -90.0..=90.0).text("joint 1 °"))
                .on_hover_text(crate::scenes::range_tip(
                    "angle of the first joint, degrees",
                    -90.0..=90.0,
                ));
            ui.add(egui::Slider::new(&mut s.angle1_deg, -180.0..=180.0).text("joint 2 °"))
                .on_hover_text(crate::scenes::range_tip(
                    "angle of the second joint, degrees",
                    -180.0..=180.0,
                ));
            ui.checkbox(&mut s.estimate_sigma, "estimate σ from the mesh (6.2.3)")
                .on_hover_text(
                    "σ from the mean vertex distance to the bones, as Skript 6.2.3 suggests",
                );
            ui.add_enabled(
                !s.estimate_sigma,
                egui::Slider::new(&mut s.sigma, 0.02..=1.0).text("σ (Gaussian)"),
            )
            .on_hover_text(crate::scenes::range_tip(
                "width σ of the Gaussian weights by distance to a bone (world units)",
                0.02..=1.0,
            ));
            ui.add(egui::Slider::new(&mut s.nearest_n, 0..=2).text("nearest n bones (0 = all)"))
                .on_hover_text(crate::scenes::range_tip(
                    "keep each vertex's n strongest bones (0 keeps all)",
                    0..=2,
                ));
            ui.checkbox(&mut s.show_weights, "weights as colours (red = bone 2)")
                .on_hover_text("colour each vertex by its weight of the second bone");
            ui.label("Click the arm to pick a vertex (yellow), or type its index:");
            ui.horizontal(|ui| {
                let l = ui.label("vertex").id;
                ui.add(egui::DragValue::new(&mut s.picked_vertex).range(0..=40 * 25))
                    .labelled_by(l)
                    .on_hover_text(crate::scenes::range_tip(
                        "the arm vertex whose weights and skinned position the table shows (or click one)",
                        0..=40 * 25,
                    ));
            });
            match arm_vertex(s, s.picked_vertex) {
                Ok(x) => super::checks_ui(ui, "The vertex, bone by bone", &vertex_checks(&x)),
                Err(e) => super::error_label(ui, e),
            }
        }
        ui.label(&self.status);
    }

    fn view(&mut self, ui: &mut egui::Ui, gfx: Option<&Gfx>) {
        let Some(gfx) = gfx else { return };
        let items: Vec<DrawItem<'_>> = if self.settings.cesium_man {
            self.cesium
                .get()
                .map(|(_, parts)| parts.iter().map(|p| &p.gpu).collect::<Vec<_>>())
                .unwrap_or_default()
        } else {
            self.arm.iter().map(|(g, _, _)| g).collect()
        }
        .into_iter()
        .map(|g| DrawItem {
            mesh: g,
            world_from_object: Mat4::IDENTITY,
            material: SKIN_MATERIAL,
            texture: None,
        })
        .collect();
        let shown = self.viewport.show(
            ui,
            gfx,
            Content::new(&items).with_overlay(Overlay {
                lines: &self.lines,
                points: &self.points,
                blend: PointBlend::Alpha,
            }),
        );
        if !self.settings.cesium_man
            && shown.response.clicked()
            && let (Some(px), Some(pipe)) = (shown.hover_pixel(), shown.pipeline)
            && let Some(v) = self.pick_vertex(&pipe, px)
        {
            self.settings.picked_vertex = v;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn dual_quaternions_keep_the_twisted_arm_thick() {
        let radius_at_joint = |mode| {
            let s = SkinningSettings {
                mode,
                joint: JointKind::Twist,
                angle1_deg: 180.0,
                sigma: 0.3,
                ..Default::default()
            };
            let (pos, ..) = skin_arm(&s).unwrap();
            pos.iter()
                .filter(|p| (p.x - 1.0).abs() < 0.03)
                .map(|p| (p.y * p.y + p.z * p.z).sqrt())
                .fold(f32::INFINITY, f32::min)
        };
        assert!(radius_at_joint(SkinMode::Gaussian) < 0.05);
        assert!(radius_at_joint(SkinMode::DualQuaternion) > 0.15);
        // nearest-bone skinning moves every vertex rigidly with one bone
        let s = SkinningSettings {
            mode: SkinMode::Nearest,
            ..Default::default()
        };
        let (_, w, ..) = skin_arm(&s).unwrap();
        assert!((0..w.len()).all(|v| w.influences(v).count() == 1));
    }

    /// Skript 6.2.3 by hand for a vertex on the surface at the arm's root (x = 0, radius 0.2):
    /// its distance to bone 1 (from (0,0,0) to (1,0,0)) is 0.2 and to bone 2 (from (1,0,0) to
    /// (2,0,0)) √(1 + 0.04); the weights are ω(d) = exp(−d²/2σ²)/√(2πσ²), normalised.
    #[test]
    fn gaussian_weights_of_a_vertex_by_hand() {
        let s = SkinningSettings::default();
        let (sk, mesh) = arm(s.joint).unwrap();
        let v = mesh
            .positions
            .iter()
            .position(|p| p.x.abs() < 1e-6)
            .expect("a vertex at the root");
        let p = mesh.positions[v];
        let r = (p.y * p.y + p.z * p.z).sqrt();
        let x = arm_vertex(&s, v).unwrap();
        assert_eq!(x.sigma, Some(0.25));
        let g = |d: f32| (-(d * d) / (2.0 * 0.0625)).exp();
        let (w1, w2) = (g(r), g((1.0 + r * r).sqrt()));
        let want = [w1 / (w1 + w2), w2 / (w1 + w2)];
        for b in &x.bones {
            assert!(
                (b.weight - want[b.bone]).abs() < 1e-5,
                "bone {}: {} vs {}",
                b.bone,
                b.weight,
                want[b.bone]
            );
        }
        // nearest n = 1 keeps one bone; the estimate is the RMS distance to the nearest bone
        let one = SkinningSettings {
            nearest_n: 1,
            ..s.clone()
        };
        let kept = arm_vertex(&one, v).unwrap();
        assert_eq!(kept.bones.iter().filter(|b| b.weight > 0.0).count(), 1);
        let est = SkinningSettings {
            estimate_sigma: true,
            ..s
        };
        let bones = bone_segments(&sk, &sk.rest_pose()).unwrap();
        let rms = (mesh
            .positions
            .iter()
            .map(|p| {
                bones
                    .iter()
                    .map(|b| b.distance(*p))
                    .fold(f32::INFINITY, f32::min)
                    .powi(2)
            })
            .sum::<f32>()
            / mesh.positions.len() as f32)
            .sqrt();
        let got = arm_vertex(&est, v).unwrap().sigma.unwrap();
        assert!((got - rms).abs() < 1e-5, "{got} vs {rms}");
    }
}
