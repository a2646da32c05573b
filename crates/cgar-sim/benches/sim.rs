//! Simulation benchmarks: `cargo bench -p cgar-sim --bench sim`.
//!
//! - `particles_1M`: one explicit Euler step of 1M particles under gravity and wind, next to a
//!   copy of the same bytes (positions, velocities, masses: the bandwidth limit);
//! - `cloth_symplectic/N`: one step of the peers' cloth model (Taichi and NumPy's:
//!   N×N, spacing 0.1 m, 0.1 kg, k = 1000 for all three families, k_d = 10, dt = 1 ms, two
//!   corners pinned, f32);
//! - `cloth_implicit_64`: one backward Euler step of the 64² cloth at dt = 1/60 s;
//! - `rigid_container_1000/settled_step`: one step (dt = 1/60 s, 10 velocity iterations) of
//!   1000 boxes of 0.5 m and 1 kg, dropped from a loose 25 × 40 grid into a 20 m wide
//!   container, after 600 steps (the pile has come to rest) — pymunk's workload in
//!   `benches/peers/rigid.py`.

// A benchmark aborts on a broken setup; criterion_group! generates undocumented items.
#![allow(clippy::expect_used, missing_docs)]

use std::hint::black_box;

use cgar_sim::cloth::{Cloth, ClothIntegrator};
use cgar_sim::math::random::SplitMix64;
use cgar_sim::particles::{Forces, ParticleParams, ParticleSystem};
use cgar_sim::rigid::{RigidBody2d, Shape, World2d, WorldParams};
use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use glam::DVec2;
use glam::Vec3;

fn particles(c: &mut Criterion) {
    const N: usize = 1_000_000;
    let mut sys = ParticleSystem::new(ParticleParams {
        forces: Forces {
            wind: Vec3::new(0.3, 0.0, 0.1),
            ..Forces::default()
        },
        max_particles: N,
        ..ParticleParams::default()
    })
    .expect("valid parameters");
    for i in 0..N {
        let f = i as f32;
        sys.particles
            .push(
                Vec3::new(f.sin(), f.cos(), 0.0),
                Vec3::new(0.0, 1.0, 0.0),
                1.0,
                1e9,
            )
            .expect("valid particle");
    }
    let bytes = N * (12 + 12 + 4);
    let mut g = c.benchmark_group("particles_1M");
    g.throughput(Throughput::Elements(N as u64));
    g.sample_size(30);
    let (src_p, src_v, src_m) = (
        sys.particles.positions.clone(),
        sys.particles.velocities.clone(),
        sys.particles.masses.clone(),
    );
    let (mut dp, mut dv, mut dm) = (src_p.clone(), src_v.clone(), src_m.clone());
    g.bench_function(format!("memcpy_same_bytes_{}MB", bytes / 1_000_000), |b| {
        b.iter(|| {
            dp.copy_from_slice(black_box(&src_p));
            dv.copy_from_slice(black_box(&src_v));
            dm.copy_from_slice(black_box(&src_m));
            black_box((&mut dp, &mut dv, &mut dm));
        })
    });
    g.bench_function("explicit_euler_step", |b| {
        b.iter(|| sys.integrate(black_box(1e-6)).expect("stable"))
    });
    g.finish();
}

fn peers_cloth(n: usize) -> Cloth<f32> {
    Cloth::grid(n, n)
        .spacing(0.1)
        .particle_mass(0.1)
        .pin_top_corners()
        .build()
        .expect("valid cloth")
}

fn cloth(c: &mut Criterion) {
    let mut g = c.benchmark_group("cloth_symplectic");
    g.sample_size(30);
    for n in [32usize, 64, 128] {
        let mut cloth = peers_cloth(n);
        // settle into a hanging, moving state first
        for _ in 0..200 {
            cloth.step(1e-3).expect("stable");
        }
        g.throughput(Throughput::Elements(1)); // elements/s = steps/s
        g.bench_with_input(BenchmarkId::from_parameter(n), &n, |b, _| {
            b.iter(|| cloth.step(black_box(1e-3)).expect("stable"))
        });
    }
    g.finish();
    let mut g = c.benchmark_group("cloth_implicit_64");
    g.sample_size(20);
    let mut cloth = peers_cloth(64);
    cloth.params.integrator = ClothIntegrator::Implicit;
    g.throughput(Throughput::Elements(1));
    g.bench_function("dt_1_60", |b| {
        b.iter(|| cloth.step(black_box(1.0 / 60.0)).expect("stable"))
    });
    g.finish();
}

/// The container of `benches/peers/rigid.py`: floor and two walls, 1000 boxes above.
fn container_1000() -> World2d {
    let mut world = World2d::new(WorldParams {
        velocity_iterations: 10,
        ..WorldParams::default()
    });
    let (w, h) = (20.0, 60.0);
    let wall = |width: f64, height: f64, at: DVec2| {
        RigidBody2d::fixed(Shape::Rectangle { width, height }, at).expect("valid wall")
    };
    world.add(wall(w + 0.4, 0.2, DVec2::new(0.0, -0.1)));
    world.add(wall(0.2, h, DVec2::new(-w / 2.0 - 0.1, h / 2.0)));
    world.add(wall(0.2, h, DVec2::new(w / 2.0 + 0.1, h / 2.0)));
    let mut rng = SplitMix64::new(0);
    for r in 0..40 {
        for c in 0..25 {
            let x = -w / 2.0 + 1.0 + f64::from(c) * 0.72 + rng.range_f64(-0.05, 0.05);
            let y = 2.0 + f64::from(r) * 0.72;
            let b = RigidBody2d::new(
                Shape::Rectangle {
                    width: 0.5,
                    height: 0.5,
                },
                1.0,
            )
            .expect("valid box")
            .at(DVec2::new(x, y), rng.range_f64(-0.3, 0.3));
            world.add(b);
        }
    }
    world
}

fn rigid(c: &mut Criterion) {
    let mut g = c.benchmark_group("rigid_container_1000");
    g.sample_size(10);
    let mut world = container_1000();
    for _ in 0..600 {
        world.step(1.0 / 60.0).expect("stable");
    }
    g.throughput(Throughput::Elements(1)); // steps/s
    g.bench_function("settled_step", |b| {
        b.iter(|| world.step(black_box(1.0 / 60.0)).expect("stable"))
    });
    g.finish();
}

criterion_group!(benches, particles, cloth, rigid);
criterion_main!(benches);
