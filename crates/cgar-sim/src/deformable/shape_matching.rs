//! Meshless shape matching (Müller, Heidelberger, Teschner & Gross 2005), the practical
//! successor of the point-based approach the lecture cites for 8.3 ([MKN⁺04]).
//!
//! The body is a cloud of particles with a rest shape. Each step the particles move under the
//! external forces; then the best rigid transform of the rest shape onto the moved particles is
//! found — the centre of mass c and the rotation R of the polar decomposition of
//! A_pq = Σ mᵢ pᵢ qᵢᵀ (pᵢ = xᵢ − c, qᵢ = x⁰ᵢ − c⁰) — and every particle is pulled towards its
//! goal gᵢ = R qᵢ + c with stiffness α: vᵢ += α (gᵢ − xᵢ)/h, xᵢ += α (gᵢ − xᵢ). With
//! `linear_blend` β > 0 the goal mixes in the best linear map A = A_pq A_qq⁻¹ (volume-normalised)
//! for softer, shearing motion.
//!
//! The rotation is extracted with the robust iterative method of Müller et al. 2016, warm
//! started from the previous step.

use glam::{Mat3, Quat, Vec3};

use super::outer;
use crate::error::{Result, SimError, non_negative, positive};

/// Shape-matching parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct ShapeMatchingParams {
    /// Stiffness α ∈ [0, 1]: the fraction of the way to the goal per step. Default 0.5.
    pub stiffness: f32,
    /// β ∈ [0, 1]: blend of the linear fit into the rigid one. Default 0 (rigid).
    pub linear_blend: f32,
    /// Gravitational acceleration in m/s². Default (0, −9.81, 0).
    pub gravity: Vec3,
    /// Optional ground plane y = ground. Default none.
    pub ground: Option<f32>,
    /// Iterations of the rotation extraction per step. Default 10.
    pub rotation_iterations: usize,
    /// Fraction k ∈ [0, 1] of the non-rigid part of the velocities removed per step (the
    /// damping of position-based dynamics, which keeps linear and angular momentum).
    /// Default 0.05.
    pub damping: f32,
}

impl Default for ShapeMatchingParams {
    fn default() -> Self {
        Self {
            stiffness: 0.5,
            linear_blend: 0.0,
            gravity: Vec3::new(0.0, -9.81, 0.0),
            ground: None,
            rotation_iterations: 10,
            damping: 0.05,
        }
    }
}

impl ShapeMatchingParams {
    fn validate(&self) -> Result<()> {
        for (name, v) in [
            ("stiffness", self.stiffness),
            ("linear_blend", self.linear_blend),
            ("damping", self.damping),
        ] {
            non_negative(name, v as f64)?;
            if v > 1.0 {
                return Err(SimError::InvalidParameter {
                    name,
                    value: v as f64,
                    reason: "must lie in [0, 1]",
                });
            }
        }
        if !self.gravity.is_finite() {
            return Err(SimError::InvalidParameter {
                name: "gravity",
                value: f64::NAN,
                reason: "must be finite",
            });
        }
        if let Some(g) = self.ground {
            crate::error::finite("ground", g as f64)?;
        }
        Ok(())
    }
}

/// A shape-matching deformable body.
#[derive(Debug, Clone)]
pub struct DeformableBody {
    /// Current positions in m.
    pub positions: Vec<Vec3>,
    /// Current velocities in m/s.
    pub velocities: Vec<Vec3>,
    masses: Vec<f32>,
    /// Rest positions relative to the rest centre of mass, qᵢ.
    rest_offsets: Vec<Vec3>,
    aqq_inv: Mat3,
    rotation: Quat,
    /// Parameters.
    pub params: ShapeMatchingParams,
    time: f64,
}

/// Rotational part of `a` by the iterative method of Müller et al. 2016, starting from `q`.
pub fn extract_rotation(a: &Mat3, mut q: Quat, iterations: usize) -> Quat {
    for _ in 0..iterations {
        let r = Mat3::from_quat(q);
        let num = r.x_axis.cross(a.x_axis) + r.y_axis.cross(a.y_axis) + r.z_axis.cross(a.z_axis);
        let den =
            (r.x_axis.dot(a.x_axis) + r.y_axis.dot(a.y_axis) + r.z_axis.dot(a.z_axis)).abs() + 1e-9;
        let omega = num / den;
        let w = omega.length();
        if w < 1e-9 {
            break;
        }
        q = (Quat::from_axis_angle(omega / w, w) * q).normalize();
    }
    q
}

impl DeformableBody {
    /// A body whose rest shape is `rest` with per-particle `masses`. Fails for fewer than 4
    /// particles, non-positive masses, non-finite points or a flat (coplanar) rest shape, whose
    /// A_qq is singular.
    pub fn new(rest: Vec<Vec3>, masses: Vec<f32>, params: ShapeMatchingParams) -> Result<Self> {
        params.validate()?;
        if rest.len() < 4 {
            return Err(SimError::InvalidParameter {
                name: "particles",
                value: rest.len() as f64,
                reason: "shape matching in 3D needs at least 4 particles",
            });
        }
        super::check_particles(&rest, &masses, "deformable masses")?;
        let total: f32 = masses.iter().sum();
        let cm = rest.iter().zip(&masses).map(|(p, m)| *p * *m).sum::<Vec3>() / total;
        let rest_offsets: Vec<Vec3> = rest.iter().map(|p| *p - cm).collect();
        let mut aqq = Mat3::ZERO;
        for (q, m) in rest_offsets.iter().zip(&masses) {
            aqq += outer(*q, *q) * *m;
        }
        let aqq_inv = cgar_math::matrix::CheckedInverse::checked_inverse(&aqq).map_err(|_| {
            SimError::InvalidParameter {
                name: "rest shape",
                value: aqq.determinant() as f64,
                reason: "the rest shape is flat or degenerate (A_qq is singular)",
            }
        })?;
        Ok(Self {
            velocities: vec![Vec3::ZERO; rest.len()],
            positions: rest,
            masses,
            rest_offsets,
            aqq_inv,
            rotation: Quat::IDENTITY,
            params,
            time: 0.0,
        })
    }

    /// A box-shaped blob of n×n×n particles of total mass `mass` (kg, shared equally), centred
    /// at `center`: particle (i, j, k) sits at `center − size/2 + (i, j, k) · size/(n − 1)`,
    /// at index (i·n + j)·n + k (z fastest, the corner `center − size/2` first).
    pub fn cube(
        n: usize,
        size: f32,
        mass: f32,
        center: Vec3,
        params: ShapeMatchingParams,
    ) -> Result<Self> {
        if n < 2 {
            return Err(SimError::InvalidParameter {
                name: "n",
                value: n as f64,
                reason: "a cube needs at least 2 particles per side",
            });
        }
        positive("size", size as f64)?;
        positive("mass", mass as f64)?;
        let step = size / (n - 1) as f32;
        let pts: Vec<Vec3> = super::lattice([n; 3], step)
            .into_iter()
            .map(|p| center + (p - Vec3::splat(size * 0.5)))
            .collect();
        let m = mass / pts.len() as f32;
        let count = pts.len();
        Self::new(pts, vec![m; count], params)
    }

    /// The centre of mass.
    pub fn center_of_mass(&self) -> Vec3 {
        let total: f32 = self.masses.iter().sum();
        self.positions
            .iter()
            .zip(&self.masses)
            .map(|(p, m)| *p * *m)
            .sum::<Vec3>()
            / total
    }

    /// The particles' masses in kg.
    pub fn masses(&self) -> &[f32] {
        &self.masses
    }

    /// Simulated time in s.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The rotation of the last rigid fit.
    pub fn rotation(&self) -> Quat {
        self.rotation
    }

    /// The goal positions gᵢ for the current positions.
    pub fn goals(&mut self) -> Vec<Vec3> {
        let c = self.center_of_mass();
        let mut apq = Mat3::ZERO;
        for ((x, q), m) in self
            .positions
            .iter()
            .zip(&self.rest_offsets)
            .zip(&self.masses)
        {
            apq += outer(*x - c, *q) * *m;
        }
        self.rotation = extract_rotation(&apq, self.rotation, self.params.rotation_iterations);
        let r = Mat3::from_quat(self.rotation);
        let beta = self.params.linear_blend;
        let t = if beta > 0.0 {
            let mut a = apq * self.aqq_inv;
            let det = a.determinant();
            if det > 1e-12 {
                a *= 1.0 / det.cbrt(); // keep the volume
                a * beta + r * (1.0 - beta)
            } else {
                r
            }
        } else {
            r
        };
        self.rest_offsets.iter().map(|q| t * *q + c).collect()
    }

    /// One step of `dt` seconds. On failure the state is unchanged.
    pub fn step(&mut self, dt: f32) -> Result<()> {
        crate::integrator::check_dt(dt as f64)?;
        self.params.validate()?;
        let backup = (
            self.positions.clone(),
            self.velocities.clone(),
            self.rotation,
        );
        // external forces, then the shape-matching pull (Müller et al. 2005, eq. 2)
        let alpha = self.params.stiffness;
        let g = self.params.gravity;
        let goals = self.goals();
        for ((x, v), goal) in self
            .positions
            .iter_mut()
            .zip(&mut self.velocities)
            .zip(&goals)
        {
            *v += (*goal - *x) * (alpha / dt) + g * dt;
            *x += *v * dt;
        }
        self.damp_velocities();
        if let Some(ground) = self.params.ground {
            super::collide_with_ground(&mut self.positions, &mut self.velocities, ground);
        }
        if !self
            .positions
            .iter()
            .chain(&self.velocities)
            .all(|p| p.is_finite())
        {
            (self.positions, self.velocities, self.rotation) = backup;
            return Err(SimError::Unstable {
                time: self.time,
                reason: "a particle became NaN or infinite".into(),
            });
        }
        self.time += dt as f64;
        Ok(())
    }

    /// v_i += k (v_cm + ω × r_i − v_i): removes a fraction of the velocity that is not rigid
    /// motion, keeping momentum and angular momentum.
    fn damp_velocities(&mut self) {
        let k = self.params.damping;
        if k <= 0.0 {
            return;
        }
        let total: f32 = self.masses.iter().sum();
        let c = self.center_of_mass();
        let v_cm = self
            .velocities
            .iter()
            .zip(&self.masses)
            .map(|(v, m)| *v * *m)
            .sum::<Vec3>()
            / total;
        let mut l = Vec3::ZERO;
        let mut inertia = Mat3::ZERO;
        for ((x, v), m) in self
            .positions
            .iter()
            .zip(&self.velocities)
            .zip(&self.masses)
        {
            let r = *x - c;
            l += r.cross(*v * *m);
            inertia += (Mat3::from_diagonal(Vec3::splat(r.length_squared())) - outer(r, r)) * *m;
        }
        let omega = cgar_math::matrix::CheckedInverse::checked_inverse(&inertia)
            .map(|inv| inv * l)
            .unwrap_or(Vec3::ZERO);
        for (x, v) in self.positions.iter().zip(&mut self.velocities) {
            let rigid = v_cm + omega.cross(*x - c);
            *v += (rigid - *v) * k;
        }
    }

    /// Root-mean-square distance of the particles from their goals (0 for an undeformed body).
    pub fn deformation(&mut self) -> f32 {
        let goals = self.goals();
        let s: f32 = self
            .positions
            .iter()
            .zip(&goals)
            .map(|(x, g)| (*x - *g).length_squared())
            .sum();
        (s / self.positions.len() as f32).sqrt()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn zero_g() -> ShapeMatchingParams {
        ShapeMatchingParams {
            gravity: Vec3::ZERO,
            ..Default::default()
        }
    }

    #[test]
    fn rotation_extraction_recovers_rotations() {
        let q = Quat::from_euler(glam::EulerRot::XYZ, 0.4, -1.1, 2.0);
        let a = Mat3::from_quat(q) * Mat3::from_diagonal(Vec3::new(1.5, 0.7, 1.1)); // R S
        let r = extract_rotation(&a, Quat::IDENTITY, 50);
        assert!(r.dot(q).abs() > 1.0 - 1e-5, "{r} vs {q}");
    }

    #[test]
    fn a_rigidly_moved_body_has_no_deformation() {
        let mut b = DeformableBody::cube(3, 1.0, 1.0, Vec3::ZERO, zero_g()).unwrap();
        let rot = Quat::from_rotation_y(0.7) * Quat::from_rotation_x(0.3);
        for p in &mut b.positions {
            *p = rot * *p + Vec3::new(1.0, 2.0, 3.0);
        }
        assert!(b.deformation() < 1e-5);
        assert!(b.rotation().dot(rot).abs() > 1.0 - 1e-5);
    }

    #[test]
    fn a_poked_blob_recovers_its_shape() {
        let mut b = DeformableBody::cube(4, 1.0, 1.0, Vec3::ZERO, zero_g()).unwrap();
        b.positions[0] += Vec3::new(-0.4, -0.3, 0.2);
        b.positions[63] += Vec3::new(0.3, 0.5, 0.0);
        let d0 = b.deformation();
        let c0 = b.center_of_mass();
        for _ in 0..200 {
            b.step(1.0 / 60.0).unwrap();
        }
        let d1 = b.deformation();
        assert!(d1 < 0.01 * d0, "deformation {d0} → {d1}");
        // no external force: momentum is kept, the centre of mass stays put (to f32 rounding)
        assert!(
            (b.center_of_mass() - c0).length() < 5e-4,
            "{} vs {c0}",
            b.center_of_mass()
        );
    }

    #[test]
    fn dropped_on_the_ground_it_lands_and_settles() {
        let params = ShapeMatchingParams {
            ground: Some(0.0),
            stiffness: 0.8,
            linear_blend: 0.3,
            ..Default::default()
        };
        let mut b = DeformableBody::cube(3, 0.5, 1.0, Vec3::new(0.0, 1.0, 0.0), params).unwrap();
        for _ in 0..600 {
            b.step(1.0 / 120.0).unwrap();
        }
        let c = b.center_of_mass();
        assert!((c.y - 0.25).abs() < 0.05, "resting centre at {c}");
        assert!(b.positions.iter().all(|p| p.y >= -1e-6));
        assert!(b.velocities.iter().all(|v| v.length() < 0.1));
    }

    #[test]
    fn bad_input() {
        let flat = vec![Vec3::ZERO, Vec3::X, Vec3::Z, Vec3::X + Vec3::Z];
        assert!(DeformableBody::new(flat, vec![1.0; 4], zero_g()).is_err());
        assert!(
            DeformableBody::cube(
                3,
                1.0,
                1.0,
                Vec3::ZERO,
                ShapeMatchingParams {
                    stiffness: 1.5,
                    ..zero_g()
                }
            )
            .is_err()
        );
        let mut b = DeformableBody::cube(2, 1.0, 1.0, Vec3::ZERO, zero_g()).unwrap();
        assert!(b.step(0.0).is_err());
    }

    /// The linear goals of Müller et al. 2005 §4.2 by hand: for positions F·qᵢ + c with
    /// F = R₀·D (R₀ a rotation, D = diag(2, 1, ½), det 1), the rigid fit is R₀, the linear fit
    /// is F itself, and the goals with blend β are (β F + (1 − β) R₀)·qᵢ + c. A uniform
    /// stretch 2·I is scaled back to the rest volume: the linear goal is the rest shape.
    #[test]
    fn linear_goals_blend_the_affine_fit_by_hand() {
        let params = ShapeMatchingParams {
            rotation_iterations: 200,
            ..zero_g()
        };
        let mut b = DeformableBody::cube(3, 1.0, 2.7, Vec3::ZERO, params).unwrap();
        let q: Vec<Vec3> = b.positions.clone(); // centred cube: the offsets themselves
        let r0 = Mat3::from_axis_angle(Vec3::new(1.0, 2.0, 2.0).normalize(), 0.7);
        let f = r0 * Mat3::from_diagonal(Vec3::new(2.0, 1.0, 0.5));
        let c = Vec3::new(0.3, -1.0, 2.0);
        for beta in [0.0, 0.25, 1.0] {
            b.params.linear_blend = beta;
            b.positions = q.iter().map(|x| f * *x + c).collect();
            let goals = b.goals();
            let t = f * beta + r0 * (1.0 - beta);
            for (g, x) in goals.iter().zip(&q) {
                let want = t * *x + c;
                assert!((*g - want).length() < 1e-4, "β = {beta}: {g} vs {want}");
            }
            let angle = b.rotation().angle_between(Quat::from_mat3(&r0));
            assert!(angle < 1e-4, "rigid fit off by {angle} rad");
        }
        b.params.linear_blend = 1.0;
        b.positions = q.iter().map(|x| *x * 2.0 + c).collect();
        for (g, x) in b.goals().iter().zip(&q) {
            assert!((*g - (*x + c)).length() < 1e-4, "{g} vs {}", *x + c);
        }
    }

    /// NaN or an infinity in the parameters, the rest shape, the masses or the step is an
    /// error; a state made non-finite from outside fails the step and is left as it was.
    #[test]
    fn non_finite_input_is_an_error() {
        let cube = |p: ShapeMatchingParams| DeformableBody::cube(2, 1.0, 1.0, Vec3::ZERO, p);
        for bad in [f32::NAN, f32::INFINITY] {
            for p in [
                ShapeMatchingParams {
                    stiffness: bad,
                    ..zero_g()
                },
                ShapeMatchingParams {
                    linear_blend: bad,
                    ..zero_g()
                },
                ShapeMatchingParams {
                    damping: bad,
                    ..zero_g()
                },
                ShapeMatchingParams {
                    gravity: Vec3::new(0.0, bad, 0.0),
                    ..zero_g()
                },
                ShapeMatchingParams {
                    ground: Some(bad),
                    ..zero_g()
                },
            ] {
                assert!(
                    matches!(cube(p), Err(SimError::InvalidParameter { .. })),
                    "{p:?}"
                );
            }
            assert!(DeformableBody::cube(2, bad, 1.0, Vec3::ZERO, zero_g()).is_err());
            assert!(DeformableBody::cube(2, 1.0, bad, Vec3::ZERO, zero_g()).is_err());
            let mut rest = DeformableBody::cube(2, 1.0, 1.0, Vec3::ZERO, zero_g())
                .unwrap()
                .positions;
            assert!(
                DeformableBody::new(
                    rest.clone(),
                    vec![1.0, 1.0, bad, 1.0, 1.0, 1.0, 1.0, 1.0],
                    zero_g()
                )
                .is_err()
            );
            rest[3].x = bad;
            assert!(DeformableBody::new(rest, vec![1.0; 8], zero_g()).is_err());
            let mut b = cube(ShapeMatchingParams::default()).unwrap();
            assert!(b.step(bad).is_err());
            b.step(0.01).unwrap();
            b.positions[5].y = bad;
            let before = (b.positions.clone(), b.velocities.clone());
            assert!(matches!(b.step(0.01), Err(SimError::Unstable { .. })));
            let after = (b.positions.clone(), b.velocities.clone());
            let bits = |s: &(Vec<Vec3>, Vec<Vec3>)| {
                s.0.iter()
                    .chain(&s.1)
                    .flat_map(|v| v.to_array())
                    .map(f32::to_bits)
                    .collect::<Vec<_>>()
            };
            assert_eq!(
                bits(&after),
                bits(&before),
                "a failed step changed the state"
            );
            // a parameter broken between steps is caught by the step
            let mut b = cube(zero_g()).unwrap();
            b.params.stiffness = bad;
            assert!(matches!(
                b.step(0.01),
                Err(SimError::InvalidParameter {
                    name: "stiffness",
                    ..
                })
            ));
        }
    }

    /// α, β and k may each be exactly 1 (the closed interval [0, 1]); just above 1 is refused,
    /// and the error names the field.
    #[test]
    fn fractions_may_be_one_but_not_more() {
        let one = ShapeMatchingParams {
            stiffness: 1.0,
            linear_blend: 1.0,
            damping: 1.0,
            ..zero_g()
        };
        let mut b = DeformableBody::cube(2, 1.0, 1.0, Vec3::ZERO, one).unwrap();
        b.step(0.01).unwrap();
        let above = 1.0 + f32::EPSILON;
        for (name, params) in [
            (
                "stiffness",
                ShapeMatchingParams {
                    stiffness: above,
                    ..one
                },
            ),
            (
                "linear_blend",
                ShapeMatchingParams {
                    linear_blend: above,
                    ..one
                },
            ),
            (
                "damping",
                ShapeMatchingParams {
                    damping: above,
                    ..one
                },
            ),
        ] {
            let e = DeformableBody::cube(2, 1.0, 1.0, Vec3::ZERO, params).unwrap_err();
            assert!(
                matches!(e, SimError::InvalidParameter { name: n, .. } if n == name),
                "{name}: {e}"
            );
        }
    }

    /// The cube's layout by hand: n = 3, size 2 about (1, 2, 3) puts particle (i, j, k) at
    /// (i, 1 + j, 2 + k) with index 9i + 3j + k, each of mass 2.7 / 27 = 0.1 kg.
    #[test]
    fn the_cube_by_hand() {
        let b = DeformableBody::cube(3, 2.0, 2.7, Vec3::new(1.0, 2.0, 3.0), zero_g()).unwrap();
        assert_eq!(b.positions.len(), 27);
        for i in 0..3 {
            for j in 0..3 {
                for k in 0..3 {
                    let want = Vec3::new(i as f32, 1.0 + j as f32, 2.0 + k as f32);
                    assert_eq!(b.positions[9 * i + 3 * j + k], want);
                }
            }
        }
        assert!(b.masses().iter().all(|m| (m - 0.1).abs() < 1e-7));
        let total: f32 = b.masses().iter().sum();
        assert!((total - 2.7).abs() < 1e-5, "{total}");
    }

    /// An affine map is fitted exactly whatever the masses: with unequal masses the rest
    /// offsets qᵢ are taken from the weighted centre, and positions F·qᵢ + c (det F = 1) still
    /// give the linear goals F·qᵢ + c (β = 1); a rotation R₀·qᵢ + c gives the rigid fit R₀.
    #[test]
    fn unequal_masses_fit_an_affine_map_exactly() {
        let rest: Vec<Vec3> = super::super::lattice([2, 3, 2], 0.5);
        let masses: Vec<f32> = (0..rest.len()).map(|i| 0.5 + 0.25 * i as f32).collect();
        let total: f32 = masses.iter().sum();
        let cm = rest.iter().zip(&masses).map(|(p, m)| *p * *m).sum::<Vec3>() / total;
        let params = ShapeMatchingParams {
            rotation_iterations: 200,
            linear_blend: 1.0,
            ..zero_g()
        };
        let mut b = DeformableBody::new(rest.clone(), masses, params).unwrap();
        let r0 = Mat3::from_axis_angle(Vec3::new(-1.0, 2.0, 0.5).normalize(), 1.1);
        let f = r0 * Mat3::from_diagonal(Vec3::new(1.5, 0.8, 1.0 / 1.2));
        let c = Vec3::new(-0.4, 1.0, 0.7);
        b.positions = rest.iter().map(|p| f * (*p - cm) + c).collect();
        for (g, p) in b.goals().iter().zip(&rest) {
            let want = f * (*p - cm) + c;
            assert!((*g - want).length() < 1e-4, "{g} vs {want}");
        }
        // the rigid fit is the rotation of A_pq = F A_qq, R₀ itself when F = R₀ (A_qq is
        // symmetric positive definite)
        b.positions = rest.iter().map(|p| r0 * (*p - cm) + c).collect();
        b.goals();
        let angle = b.rotation().angle_between(Quat::from_mat3(&r0));
        assert!(angle < 1e-4, "rigid fit off by {angle} rad");
    }

    /// Σ mᵢ vᵢ and Σ mᵢ (xᵢ − c) × vᵢ.
    fn momenta(b: &DeformableBody) -> (Vec3, Vec3) {
        let c = b.center_of_mass();
        let mut p = Vec3::ZERO;
        let mut l = Vec3::ZERO;
        for ((x, v), m) in b.positions.iter().zip(&b.velocities).zip(b.masses()) {
            p += *v * *m;
            l += (*x - c).cross(*v * *m);
        }
        (p, l)
    }

    /// The damping removes only what is not rigid motion: a translation plus a rotation about
    /// the centre of mass is left as it is, any velocities keep their momentum and angular
    /// momentum, and with k = 1 what is left is rigid (damping it again changes nothing).
    #[test]
    fn damping_keeps_rigid_motion_and_both_momenta() {
        let params = ShapeMatchingParams {
            damping: 0.4,
            ..zero_g()
        };
        let mut b = DeformableBody::cube(3, 1.0, 2.7, Vec3::new(0.2, 1.0, -0.3), params).unwrap();
        // a sheared, unequally weighted body, so that the inertia tensor is not a multiple of I
        let rest = b.positions.clone();
        let masses: Vec<f32> = (0..rest.len()).map(|i| 0.1 + 0.01 * i as f32).collect();
        b = DeformableBody::new(rest.clone(), masses, params).unwrap();
        b.positions = rest.iter().map(|x| *x + Vec3::X * (0.3 * x.y)).collect();
        let c = b.center_of_mass();
        let (v0, w0) = (Vec3::new(1.0, 2.0, -0.5), Vec3::new(0.3, -0.2, 0.5));
        let rigid: Vec<Vec3> = b.positions.iter().map(|x| v0 + w0.cross(*x - c)).collect();
        b.velocities = rigid.clone();
        b.damp_velocities();
        for (v, want) in b.velocities.iter().zip(&rigid) {
            assert!((*v - *want).length() < 1e-5, "{v} vs {want}");
        }
        let mut rng = cgar_math::random::SplitMix64::new(3);
        b.velocities = (0..rest.len())
            .map(|_| {
                Vec3::new(
                    rng.range_f64(-1.0, 1.0) as f32,
                    rng.range_f64(-1.0, 1.0) as f32,
                    rng.range_f64(-1.0, 1.0) as f32,
                )
            })
            .collect();
        let (p0, l0) = momenta(&b);
        b.damp_velocities();
        let (p1, l1) = momenta(&b);
        assert!(
            (p1 - p0).length() < 1e-5 && (l1 - l0).length() < 1e-5,
            "{p0} {p1} {l0} {l1}"
        );
        let before = b.velocities.clone();
        b.params.damping = 1.0;
        b.damp_velocities();
        let once = b.velocities.clone();
        b.damp_velocities();
        for (v, w) in b.velocities.iter().zip(&once) {
            assert!((*v - *w).length() < 1e-5, "{v} vs {w}");
        }
        // and there was a non-rigid part to remove
        assert!(
            once.iter()
                .zip(&before)
                .any(|(a, b)| (*a - *b).length() > 0.1)
        );
    }

    /// Each successful step adds its dt to the clock (kept in f64), which a blow-up reports.
    #[test]
    fn the_clock_counts_the_steps() {
        let mut b = DeformableBody::cube(2, 1.0, 1.0, Vec3::ZERO, zero_g()).unwrap();
        for _ in 0..3 {
            b.step(0.25).unwrap();
        }
        assert_eq!(b.time(), 0.75);
        b.positions[0] = Vec3::NAN;
        match b.step(0.25) {
            Err(SimError::Unstable { time, .. }) => assert_eq!(time, 0.75),
            other => panic!("{other:?}"),
        }
        assert_eq!(b.time(), 0.75);
    }
}
