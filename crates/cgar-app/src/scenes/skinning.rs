//! Scene 7: skinning (Skript 6.2) — a generated two-bone arm bent or twisted by joint
//! sliders, skinned by the lecture's nearest-bone rule, by Gaussian weights (σ slider) or by
//! dual quaternions; weights shown as colours; and CesiumMan from `../shared/assets` (glTF
//! linear blend skinning) with its clip playing, paused or scrubbed.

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

use crate::view3d::{BACKGROUND, Frame3d, OrbitCamera, Render3d, View3d, default_light};

/// How the arm is skinned.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SkinMode {
    /// Each vertex follows its nearest bone (Skript 6.2.1).
    Nearest,
    /// Gaussian weights over all bones, linear blend (Skript 6.2.2).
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
    /// Gaussian σ (m).
    pub sigma: f32,
    /// Show the weights as coloured points.
    pub show_weights: bool,
    /// Animation time, s.
    pub time: f32,
    /// Play the clip.
    pub playing: bool,
    /// The orbit camera.
    pub camera: OrbitCamera,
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
            show_weights: false,
            time: 0.0,
            playing: true,
            camera: OrbitCamera::new(Vec3::new(1.0, 0.3, 0.0), 4.0, 0.3, 0.3),
        }
    }
}

/// The arm's skeleton and rest mesh.
pub fn arm(joint: JointKind) -> Result<(Skeleton, Mesh), String> {
    let axis = match joint {
        JointKind::Bend => Vec3::Z,
        JointKind::Twist => Vec3::X,
    };
    let sk = Skeleton::chain(&[(1.0, Vec3::Z), (1.0, axis)]).map_err(|e| e.to_string())?;
    let mesh = Mesh::cylinder(0.2, 2.0, 40, 24).map_err(|e| e.to_string())?;
    Ok((sk, mesh))
}

/// The skinned arm positions and the weights used.
pub fn skin_arm(s: &SkinningSettings) -> Result<(Vec<Vec3>, SkinWeights, Skeleton, Mesh), String> {
    let (sk, mesh) = arm(s.joint)?;
    let rest = sk.rest_pose();
    let bones = bone_segments(&sk, &rest).map_err(|e| e.to_string())?;
    let weights = match s.mode {
        SkinMode::Nearest => {
            nearest_bone_weights(&mesh.positions, &bones).map_err(|e| e.to_string())?
        }
        SkinMode::Gaussian | SkinMode::DualQuaternion => {
            gaussian_weights(&mesh.positions, &bones, Some(s.sigma), None)
                .map_err(|e| e.to_string())?
                .0
        }
    };
    let pose = sk
        .pose_from_angles(&[s.angle0_deg.to_radians(), s.angle1_deg.to_radians()])
        .map_err(|e| e.to_string())?;
    let mats = bone_matrices(&sk, &pose).map_err(|e| e.to_string())?;
    let mut out = vec![Vec3::ZERO; mesh.positions.len()];
    match s.mode {
        SkinMode::DualQuaternion => skin_dqs(&mesh.positions, &weights, &mats, &mut out),
        _ => skin_lbs(&mesh.positions, &weights, &mats, &mut out),
    }
    .map_err(|e| e.to_string())?;
    Ok((out, weights, sk, mesh))
}

fn assets_dir() -> Option<PathBuf> {
    if let Ok(p) = std::env::var("CGAR_ASSETS") {
        return Some(PathBuf::from(p));
    }
    [
        "../shared/assets",
        "../../shared/assets",
        "../../../shared/assets",
    ]
    .into_iter()
    .map(PathBuf::from)
    .find(|p| p.is_dir())
}

/// CesiumMan's skins and its meshes on the GPU (with their CPU copies for updates).
type Cesium = (GltfSkins, Vec<(GpuMesh, Mesh)>);

/// GPU resources of the skinning scene.
pub struct SkinningResources {
    arm: Option<(GpuMesh, Mesh, JointKind)>,
    cesium: Option<Result<Cesium, String>>,
    view: View3d,
    /// The last error or status line.
    pub status: String,
}

impl SkinningResources {
    /// Nothing uploaded yet; meshes are made on first use.
    pub fn new() -> Self {
        Self {
            arm: None,
            cesium: None,
            view: View3d::default(),
            status: String::new(),
        }
    }
}

impl Default for SkinningResources {
    fn default() -> Self {
        Self::new()
    }
}

/// The parameter panel.
pub fn skinning_panel_ui(
    ui: &mut egui::Ui,
    s: &mut SkinningSettings,
    res: Option<&SkinningResources>,
) {
    ui.heading("Skinning");
    ui.horizontal(|ui| {
        ui.radio_value(&mut s.cesium_man, false, "generated arm");
        ui.radio_value(&mut s.cesium_man, true, "CesiumMan (glTF)");
    });
    if s.cesium_man {
        ui.checkbox(&mut s.playing, "play");
        ui.add(egui::Slider::new(&mut s.time, 0.0..=2.0).text("time s"));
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
        ui.add(egui::Slider::new(&mut s.sigma, 0.02..=1.0).text("σ (Gaussian)"));
        ui.checkbox(&mut s.show_weights, "weights as colours (red = bone 2)");
    }
    if let Some(r) = res {
        ui.label(&r.status);
    }
    if ui.button("Reset view").clicked() {
        s.camera.reset();
    }
}

/// The 3D view.
pub fn skinning_view(
    ui: &mut egui::Ui,
    s: &mut SkinningSettings,
    r3d: &Render3d,
    res: &mut SkinningResources,
    dt: f32,
) {
    let mut lines: Vec<LineVertex> = Vec::new();
    let mut points: Vec<Billboard> = Vec::new();
    let material = Material {
        base_color: Vec4::new(0.85, 0.75, 0.6, 1.0),
        ..Default::default()
    };
    let mut items: Vec<DrawItem<'_>> = Vec::new();
    if s.cesium_man {
        if res.cesium.is_none() {
            res.cesium = Some(load_cesium(r3d));
        }
        match &res.cesium {
            Some(Ok((skins, meshes))) => {
                if s.playing {
                    let d = skins
                        .animations
                        .first()
                        .map_or(1.0, |a| a.duration.max(1e-3));
                    s.time = (s.time + dt) % d;
                }
                let mut status = format!("t = {:.2} s, {} meshes", s.time, meshes.len());
                for (m, (g, cpu)) in meshes.iter().enumerate() {
                    match skins.skin(m, Some(0), s.time) {
                        Ok((pos, nrm)) => {
                            let mut mesh = cpu.clone();
                            mesh.positions = pos;
                            mesh.normals = if nrm.len() == mesh.positions.len() {
                                nrm
                            } else {
                                Vec::new()
                            };
                            if let Err(e) = g.update(&r3d.gpu, &mesh) {
                                status = e.to_string();
                            }
                        }
                        Err(e) => status = e.to_string(),
                    }
                }
                res.status = status;
                for (g, _) in meshes {
                    items.push(DrawItem {
                        mesh: g,
                        world_from_object: Mat4::IDENTITY,
                        material,
                        texture: None,
                    });
                }
            }
            Some(Err(e)) => res.status = e.clone(),
            None => {}
        }
    } else {
        match skin_arm(s) {
            Ok((pos, weights, sk, rest_mesh)) => {
                if res.arm.as_ref().is_none_or(|a| a.2 != s.joint) {
                    res.arm = GpuMesh::upload(&r3d.gpu, &rest_mesh)
                        .ok()
                        .map(|g| (g, rest_mesh.clone(), s.joint));
                }
                if let Some((g, cpu, _)) = &res.arm {
                    let mut mesh = cpu.clone();
                    mesh.positions = pos.clone();
                    mesh.normals.clear();
                    res.status = match g.update(&r3d.gpu, &mesh) {
                        Ok(()) => format!("{} vertices, {} bones", pos.len(), sk.bones().len()),
                        Err(e) => e.to_string(),
                    };
                    items.push(DrawItem {
                        mesh: g,
                        world_from_object: Mat4::IDENTITY,
                        material,
                        texture: None,
                    });
                }
                if let Ok(pose) =
                    sk.pose_from_angles(&[s.angle0_deg.to_radians(), s.angle1_deg.to_radians()])
                    && let Ok(joints) = sk.joint_positions(&pose)
                {
                    for (a, b) in joints {
                        for p in [a, b] {
                            lines.push(LineVertex {
                                position: p.to_array(),
                                color: [0.2, 1.0, 0.4, 1.0],
                            });
                        }
                    }
                }
                if s.show_weights {
                    for (v, p) in pos.iter().enumerate() {
                        let w1: f32 = weights
                            .influences(v)
                            .filter(|(b, _)| *b == 1)
                            .map(|(_, w)| w)
                            .sum();
                        points.push(Billboard {
                            center: p.to_array(),
                            size: 0.05,
                            color: [w1, 0.2, 1.0 - w1, 1.0],
                        });
                    }
                }
            }
            Err(e) => res.status = e,
        }
    }
    let size = ui.available_size();
    let shown = res.view.show(
        ui,
        r3d,
        size,
        Frame3d {
            camera: s.camera.gpu_camera(),
            light: default_light(),
            background: BACKGROUND,
            items: &items,
            overlay: Overlay {
                lines: &lines,
                points: &points,
                blend: PointBlend::Alpha,
            },
        },
    );
    s.camera.handle(ui, &shown.response);
}

fn load_cesium(r3d: &Render3d) -> Result<Cesium, String> {
    let dir = assets_dir().ok_or(
        "../shared/assets not found (set CGAR_ASSETS): CesiumMan is not shipped with cgar",
    )?;
    let skins = GltfSkins::load(dir.join("CesiumMan/CesiumMan.gltf")).map_err(|e| e.to_string())?;
    let mut meshes = Vec::new();
    for m in &skins.meshes {
        let mesh = Mesh::new(m.positions.clone(), m.normals.clone(), m.indices.clone())
            .map_err(|e| e.to_string())?;
        meshes.push((
            GpuMesh::upload(&r3d.gpu, &mesh).map_err(|e| e.to_string())?,
            mesh,
        ));
    }
    Ok((skins, meshes))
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
}
