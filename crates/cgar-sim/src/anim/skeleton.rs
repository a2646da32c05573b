//! Bones, joints and forward kinematics (Skript 6.2).
//!
//! A bone starts at a joint and has a frame: the rotation R at its start joint followed by the
//! translation T_t along its length to its end joint. The frame at the start of bone B is the
//! product along the path from the anchor,
//! T_B = T_anchor · R₁ · T_t,1 · R₂ · T_t,2 · … · R_B (Skript 6.2), and B's end joint is
//! T_B · T_t,B · (0, 0, 0, 1). A bone's rotation is its rest rotation times its pose rotation
//! (identity in the rest pose), and the pose rotation comes from joint angles about the bone's
//! axes (the lecture's 1-DOF joints, or up to three) or from a quaternion.

use glam::{Mat4, Quat, Vec3};

use crate::error::{Result, SimError};

/// One bone.
#[derive(Debug, Clone, PartialEq)]
pub struct Bone {
    /// Name, for display.
    pub name: String,
    /// Parent bone (its end joint is this bone's start joint); `None` for roots at the anchor.
    pub parent: Option<usize>,
    /// The translation T_t from the start joint to the end joint, in the bone's frame
    /// (usually (length, 0, 0)).
    pub offset: Vec3,
    /// Rotation at the start joint in the rest pose, relative to the parent's end.
    pub rest_rotation: Quat,
    /// Rotation axes of the joint (in the bone's rest frame), applied in order: one for the
    /// lecture's 1-DOF joints, up to three.
    pub axes: Vec<Vec3>,
}

impl Bone {
    /// The bone's length ‖T_t‖.
    pub fn length(&self) -> f32 {
        self.offset.length()
    }
}

/// A bone tree; parents always come before their children.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Skeleton {
    bones: Vec<Bone>,
    /// T_anchor: where the roots start.
    pub anchor: Mat4,
}

/// A pose: each bone's rotation on top of its rest rotation.
#[derive(Debug, Clone, PartialEq)]
pub struct Pose {
    /// One rotation per bone.
    pub rotations: Vec<Quat>,
}

impl Skeleton {
    /// An empty skeleton anchored at `anchor`.
    pub fn new(anchor: Mat4) -> Self {
        Self {
            bones: Vec::new(),
            anchor,
        }
    }

    /// A chain of bones along +x with 1-DOF joints about the given axes (the lecture's IK
    /// example: `Skeleton::chain(&[(1.0, Vec3::Y), (0.8, Vec3::Z)])`).
    pub fn chain(links: &[(f32, Vec3)]) -> Result<Self> {
        let mut s = Self::new(Mat4::IDENTITY);
        for (i, &(length, axis)) in links.iter().enumerate() {
            s.add_bone(Bone {
                name: format!("bone{i}"),
                parent: i.checked_sub(1),
                offset: Vec3::new(length, 0.0, 0.0),
                rest_rotation: Quat::IDENTITY,
                axes: vec![axis],
            })?;
        }
        Ok(s)
    }

    /// Adds a bone; fails when its parent does not exist yet, an axis is zero, it has more
    /// than three axes or a value is not finite.
    pub fn add_bone(&mut self, mut bone: Bone) -> Result<usize> {
        if let Some(p) = bone.parent.filter(|p| *p >= self.bones.len()) {
            return Err(SimError::InvalidParameter {
                name: "parent",
                value: p as f64,
                reason: "a bone's parent must be added before it",
            });
        }
        if bone.axes.len() > 3 {
            return Err(SimError::InvalidParameter {
                name: "axes",
                value: bone.axes.len() as f64,
                reason: "a joint has at most three rotation axes",
            });
        }
        if !bone.offset.is_finite() || !bone.rest_rotation.is_finite() {
            return Err(SimError::InvalidParameter {
                name: "bone",
                value: f64::NAN,
                reason: "offset and rest rotation must be finite",
            });
        }
        for a in &mut bone.axes {
            *a = cgar_math::vector::normalize(*a)?;
        }
        bone.rest_rotation = bone.rest_rotation.normalize();
        self.bones.push(bone);
        Ok(self.bones.len() - 1)
    }

    /// The bones.
    pub fn bones(&self) -> &[Bone] {
        &self.bones
    }

    /// Total degrees of freedom (sum of the joints' axes).
    pub fn dof(&self) -> usize {
        self.bones.iter().map(|b| b.axes.len()).sum()
    }

    /// The rest pose.
    pub fn rest_pose(&self) -> Pose {
        Pose {
            rotations: vec![Quat::IDENTITY; self.bones.len()],
        }
    }

    /// A pose from joint angles in radians, one per axis, bones in order.
    pub fn pose_from_angles(&self, angles: &[f32]) -> Result<Pose> {
        crate::error::joint_angles(
            angles.len(),
            self.dof(),
            angles.iter().all(|a| a.is_finite()),
        )?;
        let mut k = 0;
        let rotations = self
            .bones
            .iter()
            .map(|b| {
                b.axes.iter().fold(Quat::IDENTITY, |q, axis| {
                    let r = q * Quat::from_axis_angle(*axis, angles[k]);
                    k += 1;
                    r
                })
            })
            .collect();
        Ok(Pose { rotations })
    }

    fn check_pose(&self, pose: &Pose) -> Result<()> {
        if pose.rotations.len() != self.bones.len() {
            return Err(SimError::DimensionMismatch {
                what: "pose rotations",
                expected: self.bones.len(),
                found: pose.rotations.len(),
            });
        }
        if pose.rotations.iter().any(|q| !q.is_finite()) {
            return Err(SimError::InvalidParameter {
                name: "pose rotation",
                value: f64::NAN,
                reason: "must be finite",
            });
        }
        Ok(())
    }

    /// T_B for every bone: the frame at its start joint, T_anchor · … · R_B (Skript 6.2).
    pub fn bone_frames(&self, pose: &Pose) -> Result<Vec<Mat4>> {
        self.check_pose(pose)?;
        let mut frames: Vec<Mat4> = Vec::with_capacity(self.bones.len());
        for (b, q) in self.bones.iter().zip(&pose.rotations) {
            let start = match b.parent {
                Some(p) => frames[p] * Mat4::from_translation(self.bones[p].offset),
                None => self.anchor,
            };
            frames.push(start * Mat4::from_quat(b.rest_rotation * q.normalize()));
        }
        Ok(frames)
    }

    /// World positions of every bone's start and end joint.
    pub fn joint_positions(&self, pose: &Pose) -> Result<Vec<(Vec3, Vec3)>> {
        Ok(self
            .bone_frames(pose)?
            .iter()
            .zip(&self.bones)
            .map(|(f, b)| (f.transform_point3(Vec3::ZERO), f.transform_point3(b.offset)))
            .collect())
    }

    /// The end joint of the last bone (the end effector of a chain).
    pub fn end_effector(&self, pose: &Pose) -> Result<Vec3> {
        self.joint_positions(pose)?
            .last()
            .map(|j| j.1)
            .ok_or(SimError::InvalidParameter {
                name: "skeleton",
                value: 0.0,
                reason: "the skeleton has no bones",
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cgar_math::transform;

    #[test]
    fn the_lectures_two_bone_chain() {
        // v = R_y(α) · T₁ · R_z(β) · T₂ · (0, 0, 0, 1)
        let s = Skeleton::chain(&[(1.0, Vec3::Y), (0.8, Vec3::Z)]).unwrap();
        let (a, b) = (30f32.to_radians(), 45f32.to_radians());
        let end = s
            .end_effector(&s.pose_from_angles(&[a, b]).unwrap())
            .unwrap();
        let m = transform::rotation_y(a)
            * transform::translation(Vec3::X)
            * transform::rotation_z(b)
            * transform::translation(Vec3::X * 0.8);
        assert!((end - m.transform_point3(Vec3::ZERO)).length() < 1e-6);
        let rest = s.joint_positions(&s.rest_pose()).unwrap();
        assert_eq!(rest[1], (Vec3::X, Vec3::X * 1.8));
    }

    #[test]
    fn bones_are_kept_in_order_with_their_lengths_and_indices() {
        // anchored off the origin, a 3-4-12 bone (length 13 by hand) under a bone of length 2
        // whose rest rotation is given unnormalised (2·q: the same rotation)
        let mut s = Skeleton::new(Mat4::from_translation(Vec3::new(1.0, 2.0, 3.0)));
        let quarter_z = Quat::from_rotation_z(std::f32::consts::FRAC_PI_2);
        let first = Bone {
            name: "upper".into(),
            parent: None,
            offset: Vec3::new(2.0, 0.0, 0.0),
            rest_rotation: quarter_z * 2.0,
            axes: vec![Vec3::new(0.0, 0.0, 5.0), Vec3::X, Vec3::Y],
        };
        assert_eq!(s.add_bone(first).unwrap(), 0, "three axes are allowed");
        let second = Bone {
            name: "lower".into(),
            parent: Some(0),
            offset: Vec3::new(3.0, 4.0, 12.0),
            rest_rotation: Quat::IDENTITY,
            axes: vec![Vec3::Z],
        };
        assert_eq!(s.add_bone(second).unwrap(), 1);
        let names: Vec<&str> = s.bones().iter().map(|b| b.name.as_str()).collect();
        assert_eq!(names, ["upper", "lower"]);
        assert!((s.bones()[1].length() - 13.0).abs() < 1e-6);
        assert!((s.bones()[0].length() - 2.0).abs() < 1e-6);
        // the axis was normalised: a turn of 90° about z₁ = (0, 0, 5)/5, the others 0
        assert_eq!(s.bones()[0].axes[0], Vec3::Z);
        assert_eq!(s.dof(), 4);
        // rest pose by hand: the first bone turned 90° about z runs from the anchor (1, 2, 3)
        // along +y to (1, 4, 3); the second, in that frame, adds R_z(90°)·(3, 4, 12) = (−4, 3, 12)
        let joints = s.joint_positions(&s.rest_pose()).unwrap();
        let close = |a: Vec3, b: Vec3| (a - b).length() < 1e-5;
        assert!(close(joints[0].0, Vec3::new(1.0, 2.0, 3.0)), "{joints:?}");
        assert!(close(joints[0].1, Vec3::new(1.0, 4.0, 3.0)), "{joints:?}");
        assert!(close(joints[1].0, Vec3::new(1.0, 4.0, 3.0)), "{joints:?}");
        assert!(close(joints[1].1, Vec3::new(-3.0, 7.0, 15.0)), "{joints:?}");
        // a parent equal to the bone count is refused, one just added is accepted
        let child = |parent| Bone {
            name: "c".into(),
            parent: Some(parent),
            offset: Vec3::X,
            rest_rotation: Quat::IDENTITY,
            axes: vec![],
        };
        assert!(s.add_bone(child(2)).is_err());
        assert_eq!(s.add_bone(child(1)).unwrap(), 2);
    }

    #[test]
    fn a_non_finite_offset_or_rest_rotation_alone_is_refused() {
        let bone = Bone {
            name: "b".into(),
            parent: None,
            offset: Vec3::X,
            rest_rotation: Quat::IDENTITY,
            axes: vec![],
        };
        let mut s = Skeleton::new(Mat4::IDENTITY);
        let bad_offset = Bone {
            offset: Vec3::new(f32::NAN, 0.0, 0.0),
            ..bone.clone()
        };
        assert!(s.add_bone(bad_offset).is_err());
        let bad_rotation = Bone {
            rest_rotation: Quat::from_xyzw(0.0, 0.0, f32::INFINITY, 1.0),
            ..bone
        };
        assert!(s.add_bone(bad_rotation).is_err());
        assert!(s.bones().is_empty());
    }

    #[test]
    fn a_pose_of_the_wrong_length_or_not_finite_is_refused() {
        let s = Skeleton::chain(&[(1.0, Vec3::Z), (1.0, Vec3::Z)]).unwrap();
        let short = Pose {
            rotations: vec![Quat::IDENTITY],
        };
        assert!(matches!(
            s.bone_frames(&short),
            Err(SimError::DimensionMismatch {
                expected: 2,
                found: 1,
                ..
            })
        ));
        let nan = Pose {
            rotations: vec![Quat::IDENTITY, Quat::from_xyzw(f32::NAN, 0.0, 0.0, 1.0)],
        };
        assert!(s.joint_positions(&nan).is_err());
        assert!(s.end_effector(&nan).is_err());
    }

    #[test]
    fn bad_skeletons() {
        let mut s = Skeleton::new(Mat4::IDENTITY);
        let bone = Bone {
            name: "b".into(),
            parent: Some(3),
            offset: Vec3::X,
            rest_rotation: Quat::IDENTITY,
            axes: vec![],
        };
        assert!(s.add_bone(bone.clone()).is_err());
        assert!(
            s.add_bone(Bone {
                parent: None,
                axes: vec![Vec3::ZERO],
                ..bone.clone()
            })
            .is_err()
        );
        assert!(
            s.add_bone(Bone {
                parent: None,
                axes: vec![Vec3::X; 4],
                ..bone
            })
            .is_err()
        );
        let c = Skeleton::chain(&[(1.0, Vec3::Z)]).unwrap();
        assert!(c.pose_from_angles(&[1.0, 2.0]).is_err());
        assert!(c.pose_from_angles(&[f32::NAN]).is_err());
        assert!(
            Skeleton::new(Mat4::IDENTITY)
                .end_effector(&Pose { rotations: vec![] })
                .is_err()
        );
    }
}
