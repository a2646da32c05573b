//! Reference scenarios of the simulation chapter, computed through cgar-sim's public API.
//!
//! ```text
//! cargo run -q -p cgar-sim --example scenarios -- <free_fall|rigid_spin|cloth_small|fire|all>
//! ```
//!
//! Each prints one JSON line. All runs are in `f64` except the particle system (`f32`).

use std::error::Error;

use cgar_sim::cloth::{Cloth, ClothIntegrator, ClothParams};
use cgar_sim::integrator::{Integrator, Scratch, SecondOrderSystem, step};
use cgar_sim::particles::{ParticleParams, ParticleSystem, fire};
use cgar_sim::rigid::{BodyFixedForce, ForcedBody, RigidBody2d, Shape};
use glam::{DVec2, Vec3};
use serde_json::{Value, json};

const NAMES: &[&str] = &["free_fall", "rigid_spin", "cloth_small", "fire"];

/// One particle under a constant force: q̈ = F/m.
struct ConstantForce {
    acceleration: [f64; 3],
}

impl SecondOrderSystem<f64> for ConstantForce {
    fn dof(&self) -> usize {
        3
    }
    fn acceleration(&self, _t: f64, _q: &[f64], _v: &[f64], a: &mut [f64]) {
        a.copy_from_slice(&self.acceleration);
    }
}

fn free_fall() -> Result<Value, Box<dyn Error>> {
    let m = 1.5;
    let force = [0.5, m * -9.81, 0.0];
    let sys = ConstantForce {
        acceleration: force.map(|f| f / m),
    };
    let mut out = serde_json::Map::new();
    for (name, integrator) in [
        ("explicit", Integrator::ExplicitEuler),
        ("symplectic", Integrator::SymplecticEuler),
    ] {
        let (mut p, mut v) = (vec![0.0, 10.0, 0.0], vec![2.0, 5.0, 0.0]);
        let mut scratch = Scratch::default();
        let dt = 0.01;
        for k in 0..250 {
            step(
                integrator,
                &sys,
                k as f64 * dt,
                dt,
                &mut p,
                &mut v,
                &mut scratch,
            )?;
        }
        out.insert(name.into(), json!({ "p": p, "v": v }));
    }
    Ok(Value::Object(out))
}

fn rigid_spin() -> Result<Value, Box<dyn Error>> {
    let body = RigidBody2d::new(
        Shape::Rectangle {
            width: 2.0,
            height: 1.0,
        },
        3.0,
    )?;
    let sys = ForcedBody {
        inv_mass: body.inv_mass(),
        inv_inertia: body.inv_inertia(), // I = m (b² + h²) / 12
        load: BodyFixedForce {
            force: DVec2::new(0.0, 4.0),
            point_in_body: DVec2::new(1.0, 0.5),
        },
    };
    let (mut q, mut v) = (vec![0.0; 3], vec![0.0; 3]);
    let mut scratch = Scratch::default();
    let dt = 0.01;
    for k in 0..100 {
        step(
            Integrator::ExplicitEuler,
            &sys,
            k as f64 * dt,
            dt,
            &mut q,
            &mut v,
            &mut scratch,
        )?;
    }
    Ok(json!({ "p": [q[0], q[1]], "v": [v[0], v[1]], "phi": q[2], "omega": v[2] }))
}

fn cloth_small() -> Result<Value, Box<dyn Error>> {
    let mut out = serde_json::Map::new();
    for (name, integrator) in [
        ("explicit", ClothIntegrator::ExplicitEuler),
        ("symplectic", ClothIntegrator::SymplecticEuler),
    ] {
        let params = ClothParams {
            k_structural: 50.0,
            k_shear: 20.0,
            k_bend: 10.0,
            spring_damping: 0.0,
            drag: 0.0,
            integrator,
            ..ClothParams::default()
        };
        let mut cloth = Cloth::<f64>::grid(5, 4)
            .spacing(0.1)
            .particle_mass(0.01)
            .pin(0, 0)
            .pin(4, 0)
            .params(params)
            .build()?;
        for _ in 0..200 {
            cloth.step(1e-3)?;
        }
        let mut pts = Vec::new();
        cloth.interleaved_positions(&mut pts);
        out.insert(name.into(), json!(pts));
    }
    Ok(Value::Object(out))
}

fn fire_alive() -> Result<Value, Box<dyn Error>> {
    let mut system = ParticleSystem::new(ParticleParams {
        forces: fire::forces(),
        ..ParticleParams::default()
    })?;
    let mut emitter = fire::emitter(Vec3::ZERO);
    emitter.rate = 1000.0;
    emitter.lifetime = 2.0;
    emitter.lifetime_spread = 0.0;
    system.add_emitter(emitter)?;
    let dt = 1.0 / 60.0;
    for _ in 0..600 {
        system.step(dt)?;
    }
    Ok(json!({ "alive": system.particles.len() }))
}

fn scenario(name: &str) -> Result<Value, Box<dyn Error>> {
    match name {
        "free_fall" => free_fall(),
        "rigid_spin" => rigid_spin(),
        "cloth_small" => cloth_small(),
        "fire" => fire_alive(),
        other => Err(format!("unknown scenario {other:?}; known: {}", NAMES.join(", ")).into()),
    }
}

#[path = "common/json_lines.rs"]
mod json_lines;

fn main() -> std::process::ExitCode {
    json_lines::run(
        "scenarios",
        "Prints the simulation chapter's reference scenarios as JSON lines.",
        NAMES,
        scenario,
    )
}

#[cfg(test)]
mod tests {
    //! Each scenario against an independent derivation.
    use super::*;

    fn arr(v: &Value) -> Vec<f64> {
        v.as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect()
    }

    #[test]
    fn free_fall_matches_the_closed_forms_of_both_eulers() {
        let r = free_fall().unwrap();
        let (n, dt) = (250.0, 0.01);
        let a = [0.5 / 1.5, -9.81, 0.0];
        let (p0, v0) = ([0.0, 10.0, 0.0], [2.0, 5.0, 0.0]);
        for (name, shift) in [("explicit", -1.0), ("symplectic", 1.0)] {
            let p = arr(&r[name]["p"]);
            let v = arr(&r[name]["v"]);
            for c in 0..3 {
                // Σ over n steps: explicit uses v_k (k < n), symplectic v_{k+1}
                let want_p = p0[c] + n * dt * v0[c] + a[c] * dt * dt * n * (n + shift) / 2.0;
                assert!(
                    (p[c] - want_p).abs() < 1e-9,
                    "{name} p[{c}] {} vs {want_p}",
                    p[c]
                );
                assert!((v[c] - (v0[c] + n * dt * a[c])).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn rigid_spin_agrees_with_a_fine_rk4_reference() {
        let r = rigid_spin().unwrap();
        // the same system, integrated with RK4 at a 100× smaller step: explicit Euler at
        // dt = 0.01 is first order, so they agree to O(dt)
        let sys = ForcedBody {
            inv_mass: 1.0 / 3.0,
            inv_inertia: 1.0 / 1.25,
            load: BodyFixedForce {
                force: DVec2::new(0.0, 4.0),
                point_in_body: DVec2::new(1.0, 0.5),
            },
        };
        let (mut q, mut v) = (vec![0.0; 3], vec![0.0; 3]);
        let mut s = Scratch::default();
        for k in 0..10_000 {
            step(
                Integrator::Rk4,
                &sys,
                k as f64 * 1e-4,
                1e-4,
                &mut q,
                &mut v,
                &mut s,
            )
            .unwrap();
        }
        assert!((r["phi"].as_f64().unwrap() - q[2]).abs() < 0.05 * q[2].abs());
        assert!((r["omega"].as_f64().unwrap() - v[2]).abs() < 0.05 * v[2].abs());
        // the linear motion does not depend on the rotation: v = F t / m, p = F t²/(2m) − …
        let vy = arr(&r["v"])[1];
        assert!((vy - 4.0 / 3.0).abs() < 1e-9);
        let py = arr(&r["p"])[1];
        assert!((py - 4.0 / 3.0 * 0.01 * 0.01 * 100.0 * 99.0 / 2.0).abs() < 1e-9);
    }

    #[test]
    fn cloth_small_is_pinned_and_symmetric() {
        let r = cloth_small().unwrap();
        for name in ["explicit", "symplectic"] {
            let pts: Vec<Vec<f64>> = r[name].as_array().unwrap().iter().map(arr).collect();
            assert_eq!(pts.len(), 20);
            assert_eq!(pts[0], vec![0.0, 0.0, 0.0]);
            assert_eq!(pts[4], vec![0.4, 0.0, 0.0]);
            // mirror symmetry about x = 0.2: particle (i, j) ↔ (4 − i, j)
            for j in 0..4 {
                for i in 0..5 {
                    let (a, b) = (&pts[j * 5 + i], &pts[j * 5 + 4 - i]);
                    assert!((a[0] + b[0] - 0.4).abs() < 1e-9 && (a[1] - b[1]).abs() < 1e-9);
                }
            }
            // after 0.2 s the free far edge has fallen, but less than free fall (½ g t² ≈ 0.196)
            let y = pts[17][1];
            assert!(y < -0.05 && y > -0.2, "{name}: {y}");
        }
    }

    #[test]
    fn fire_keeps_rate_times_lifetime_alive() {
        let n = fire_alive().unwrap()["alive"].as_u64().unwrap() as i64;
        assert!((n - 2000).abs() <= 17, "{n}");
    }
}
