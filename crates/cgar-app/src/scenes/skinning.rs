//! Scene 6.2: skinning (Skript 6.2) — a generated two-bone arm bent or twisted by joint
//! sliders, skinned by the lecture's nearest-bone rule, by Gaussian weights (σ slider) or by
//! dual quaternions; weights shown as colours; and CesiumMan, built in (glTF
//! linear blend skinning) with its clip playing, paused or scrubbed.

use crate::error::AppError;
use std::path::PathBuf;

use cgar_render::mesh::Mesh;
use cgar_render::overlay::{Billboard, LineVertex, PointBlend};
use cgar_render::renderer::{DrawItem, GpuMesh, Material, Overlay};
use cgar_sim::anim::gltf::GltfSkins;
use cgar_sim::anim::skeleton::Skeleton;
use cgar_sim::anim::skinning::{
    SkinWeights, bone_matrices, bone_segments, gaussian_weights, nearest_bone_weights, skin_dqs,
    skin_lbs,
};
use glam::{Mat4, Vec3, Vec4};

use super::SceneInfo;
use super::{Lazy, Preset};
use crate::gfx::Gfx;
use crate::view3d::{Content, OrbitCamera, Viewport3d};

/// How the arm is skinned.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SkinMode {
    /// Each vertex follows its nearest bone (Skript 6.2.1).
    Nearest,
    /// Gaussian weights over all bones, linear blend (Skript 6.2.3).
    Gaussian,
    /// Gaussian weights, dual quaternion blend (Kavan et al. 2007).
    DualQuaternion,
}

/// What the second joint does.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum JointKind {
    /// Bend about z.
    Bend,
    /// Twist about the bone's own axis (x): LBS collapses, DQS keeps the volume.
    Twist,
}

/// Settings of the skinning scene.
#[derive(Debug, Clone, PartialEq)]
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

/// One vertex of the arm and its weights, for the panel.
#[derive(Debug, Clone, PartialEq)]
pub struct VertexWeights {
    /// The rest position.
    pub rest: Vec3,
    /// The σ used (none for nearest-bone skinning).
    pub sigma: Option<f32>,
    /// (bone, weight) pairs.
    pub weights: Vec<(usize, f32)>,
}

/// The weights of the arm's vertex `v`.
pub fn arm_vertex_weights(s: &SkinningSettings, v: usize) -> Result<VertexWeights, AppError> {
    let (sk, mesh) = arm(s.joint)?;
    let bones = bone_segments(&sk, &sk.rest_pose())?;
    let (w, sigma) = weights_for(s, &mesh, &bones)?;
    let p = *mesh.positions.get(v).ok_or_else(|| {
        AppError::setting(format!("the arm has {} vertices", mesh.positions.len()))
    })?;
    Ok(VertexWeights {
        rest: p,
        sigma,
        weights: w.influences(v).collect(),
    })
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

/// CesiumMan (CC-BY 4.0, © Cesium; `crates/cgar-app/assets/CREDITS.md`), built into the binary so that
/// an installed app needs no asset folder.
const CESIUM_MAN: &[u8] = include_bytes!("../../assets/CesiumMan.gltf");

/// CesiumMan's skins: from `$CGAR_ASSETS/CesiumMan/CesiumMan.gltf` when `CGAR_ASSETS` is set,
/// else the copy built into the app.
fn cesium_skins() -> Result<GltfSkins, AppError> {
    match std::env::var_os("CGAR_ASSETS") {
        Some(dir) => GltfSkins::load(PathBuf::from(dir).join("CesiumMan/CesiumMan.gltf")),
        None => GltfSkins::from_slice(CESIUM_MAN, "CesiumMan.gltf (built in)"),
    }
    .map_err(AppError::from)
}

/// CesiumMan's skins and its meshes on the GPU (with their CPU copies for updates).
pub(crate) type Cesium = (GltfSkins, Vec<(GpuMesh, Mesh)>);

/// CesiumMan's skins, and its meshes uploaded (the skinning scene, the live AR scene).
pub(crate) fn load_cesium(gfx: &Gfx) -> Result<Cesium, AppError> {
    let skins = cesium_skins()?;
    let mut meshes = Vec::new();
    for m in &skins.meshes {
        let mesh = Mesh::new(m.positions.clone(), m.normals.clone(), m.indices.clone())?;
        meshes.push((GpuMesh::upload(&gfx.gpu, &mesh)?, mesh));
    }
    Ok((skins, meshes))
}

/// CesiumMan's meshes skinned (linear blend) at time `t` of its first clip and uploaded.
pub(crate) fn pose_cesium(
    skins: &GltfSkins,
    meshes: &mut [(GpuMesh, Mesh)],
    gfx: &Gfx,
    t: f32,
) -> Result<(), AppError> {
    for (m, (g, cpu)) in meshes.iter_mut().enumerate() {
        let (pos, nrm) = skins.skin(m, Some(0), t)?;
        cpu.positions = pos;
        cpu.normals = if nrm.len() == cpu.positions.len() {
            nrm
        } else {
            Vec::new()
        };
        g.update(&gfx.gpu, cpu)?;
    }
    Ok(())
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
        self.status = match pose_cesium(skins, meshes, gfx, self.time) {
            Ok(()) => format!("t = {:.2} s, {} meshes", self.time, meshes.len()),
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
            "lecture" => vec!["weight bone 1 = 1.0000".into()],
            "6.2.3" => vec!["~σ = 0.".into(), "~weight bone 2 = ".into()],
            "twist" => vec!["~weight bone 2 = ".into()],
            _ => return None,
        })
    }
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
            ui.radio_value(&mut s.cesium_man, false, "generated arm");
            ui.radio_value(&mut s.cesium_man, true, "CesiumMan (glTF)");
        });
        if s.cesium_man {
            ui.checkbox(&mut s.playing, "play");
            ui.add(egui::Slider::new(&mut self.time, 0.0..=2.0).text("time s"));
        } else {
            ui.horizontal(|ui| {
                ui.radio_value(&mut s.mode, SkinMode::Nearest, "nearest");
                ui.radio_value(&mut s.mode, SkinMode::Gaussian, "Gaussian LBS");
                ui.radio_value(&mut s.mode, SkinMode::DualQuaternion, "dual quat");
            });
            ui.horizontal(|ui| {
                ui.radio_value(&mut s.joint, JointKind::Bend, "bend");
                ui.radio_value(&mut s.joint, JointKind::Twist, "twist");
            });
            ui.add(egui::Slider::new(&mut s.angle0_deg, -90.0..=90.0).text("joint 1 °"));
            ui.add(egui::Slider::new(&mut s.angle1_deg, -180.0..=180.0).text("joint 2 °"));
            ui.checkbox(&mut s.estimate_sigma, "estimate σ from the mesh (6.2.3)");
            ui.add_enabled(
                !s.estimate_sigma,
                egui::Slider::new(&mut s.sigma, 0.02..=1.0).text("σ (Gaussian)"),
            );
            ui.add(egui::Slider::new(&mut s.nearest_n, 0..=2).text("nearest n bones (0 = all)"));
            ui.checkbox(&mut s.show_weights, "weights as colours (red = bone 2)");
            ui.label("Click the arm to pick a vertex (yellow), or type its index:");
            ui.horizontal(|ui| {
                let l = ui.label("vertex").id;
                ui.add(egui::DragValue::new(&mut s.picked_vertex).range(0..=40 * 25))
                    .labelled_by(l);
            });
            match arm_vertex_weights(s, s.picked_vertex) {
                Ok(VertexWeights {
                    rest: p,
                    sigma,
                    weights: w,
                }) => {
                    let mut rows = vec![super::Check::new("rest position", super::fmt3(p))];
                    if let Some(sigma) = sigma {
                        rows.push(super::Check::new("σ", format!("{sigma:.4} m")));
                    }
                    const NAMES: [&str; 2] = ["weight bone 1", "weight bone 2"];
                    for (b, x) in w {
                        rows.push(super::Check::new(NAMES[b.min(1)], format!("{x:.4}")));
                    }
                    super::checks_ui(ui, "The vertex's weights", &rows);
                }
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
                .map(|(_, meshes)| meshes.iter().map(|(g, _)| g).collect::<Vec<_>>())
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
        let VertexWeights {
            sigma, weights: w, ..
        } = arm_vertex_weights(&s, v).unwrap();
        assert_eq!(sigma, Some(0.25));
        let g = |d: f32| (-(d * d) / (2.0 * 0.0625)).exp();
        let (w1, w2) = (g(r), g((1.0 + r * r).sqrt()));
        let want = [w1 / (w1 + w2), w2 / (w1 + w2)];
        for (b, x) in w {
            assert!((x - want[b]).abs() < 1e-5, "bone {b}: {x} vs {}", want[b]);
        }
        // nearest n = 1 keeps one bone; the estimate is the RMS distance to the nearest bone
        let one = SkinningSettings {
            nearest_n: 1,
            ..s.clone()
        };
        assert_eq!(arm_vertex_weights(&one, v).unwrap().weights.len(), 1);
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
        let got = arm_vertex_weights(&est, v).unwrap().sigma.unwrap();
        assert!((got - rms).abs() < 1e-5, "{got} vs {rms}");
    }
}
