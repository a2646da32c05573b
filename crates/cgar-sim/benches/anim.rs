//! Animation benchmarks: `cargo bench -p cgar-sim --bench anim`.
//!
//! - `lbs_100k`: linear blend skinning of a generated 100 000-vertex cylinder with four
//!   influences per vertex, next to a copy of the same vertex bytes (positions, joints,
//!   weights: the bandwidth limit); `skin_lbs4` in the mesh's order (rings of 16 vertices
//!   that share their bones, so groups of four go through the SIMD lanes together),
//!   `skin_lbs4_unshared` in a shuffled order (nearly every vertex alone);
//! - `ik/<solver>/<n>`: one solve on the peers' 3D chains (the ikpy workload: n links
//!   of length 1/n, axes z, y, x in turn, targets = forward kinematics of random angles in
//!   [−1, 1], tolerance 1e-6 m), cycling through 64 targets; `ccd` and `fabrik_ball_joints`
//!   are Anderson-accelerated (the default), `*_plain` the published iterations (CCD's turns
//!   capped at the default 0.5 rad in both);
//!   `gradient_descent_bb` is the
//!   lecture's gradient descent with Barzilai–Borwein steps, `lecture_gradient_descent` with
//!   the lecture's fixed step at the default s = 0.1 (2 links only: it needs thousands of
//!   iterations on longer chains), `lecture_gradient_descent_stable_step` with the fixed
//!   s = `GradientDescentParams::stable_step(&chain)`.
//!
//! Criterion's figure for `ik/*` is the mean over the 64 targets. After the group, the bench
//! prints bench_ik.py's own statistic for each solver: the median and 90th percentile over
//! the targets of the time per solve, the median iterations and the targets reached.

// A benchmark aborts on a broken setup; criterion_group! generates undocumented items.
#![allow(clippy::expect_used, missing_docs)]

use std::hint::black_box;
use std::time::Instant;

use cgar_math::random::SplitMix64;
use cgar_sim::anim::ik::{
    Acceleration, CcdParams, Chain, ChainAxes, DampedLeastSquaresParams, FabrikParams,
    GradientDescentParams, IkStop, StepRule, ccd, damped_least_squares, fabrik, gradient_descent,
};
use cgar_sim::anim::skeleton::Skeleton;
use cgar_sim::anim::skinning::{
    Influences4, bone_matrices, bone_segments, gaussian_weights, skin_lbs4,
};
use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use glam::{DVec3, Vec3};

fn lbs(c: &mut Criterion) {
    const RINGS: usize = 6250;
    const AROUND: usize = 16; // 100 000 vertices
    let bones = 8;
    let skeleton = Skeleton::chain(&vec![(0.25, Vec3::Z); bones]).expect("valid chain");
    let verts: Vec<Vec3> = (0..RINGS)
        .flat_map(|i| {
            let x = 2.0 * i as f32 / (RINGS - 1) as f32;
            (0..AROUND).map(move |k| {
                let a = k as f32 / AROUND as f32 * core::f32::consts::TAU;
                Vec3::new(x, 0.1 * a.cos(), 0.1 * a.sin())
            })
        })
        .collect();
    let segs = bone_segments(&skeleton, &skeleton.rest_pose()).expect("segments");
    let (w, _) = gaussian_weights(&verts, &segs, Some(0.2), Some(4)).expect("weights");
    let inf = Influences4::from_weights(&w).expect("four influences");
    let angles: Vec<f32> = (0..bones).map(|i| 0.1 * (i as f32 + 1.0)).collect();
    let m = bone_matrices(
        &skeleton,
        &skeleton.pose_from_angles(&angles).expect("pose"),
    )
    .expect("matrices");
    let mut out = vec![Vec3::ZERO; verts.len()];
    let (mut cp, mut cj, mut cw) = (verts.clone(), inf.joints.clone(), inf.weights.clone());
    let mut g = c.benchmark_group("lbs_100k");
    g.throughput(Throughput::Elements(verts.len() as u64));
    g.sample_size(50);
    g.bench_function("memcpy_vertex_bytes_36B", |b| {
        b.iter(|| {
            cp.copy_from_slice(black_box(&verts));
            cj.copy_from_slice(black_box(&inf.joints));
            cw.copy_from_slice(black_box(&inf.weights));
            black_box((&mut cp, &mut cj, &mut cw));
        })
    });
    g.bench_function("skin_lbs4", |b| {
        b.iter(|| skin_lbs4(black_box(&verts), &inf, &m, &mut out).expect("skinning"))
    });
    // the same vertices in a shuffled order: neighbours rarely share their bones, so nearly
    // every vertex takes the one-at-a-time path
    let mut order: Vec<usize> = (0..verts.len()).collect();
    let mut rng = SplitMix64::new(5);
    for i in (1..order.len()).rev() {
        order.swap(i, rng.below(i + 1));
    }
    let shuffled: Vec<Vec3> = order.iter().map(|&i| verts[i]).collect();
    let shuffled_inf = Influences4 {
        joints: order.iter().map(|&i| inf.joints[i]).collect(),
        weights: order.iter().map(|&i| inf.weights[i]).collect(),
    };
    g.bench_function("skin_lbs4_unshared", |b| {
        b.iter(|| skin_lbs4(black_box(&shuffled), &shuffled_inf, &m, &mut out).expect("skinning"))
    });
    g.finish();
}

/// One IK solver as the benchmark runs it: (target reached, iterations).
type Solve<'a> = Box<dyn Fn(DVec3) -> (bool, usize) + 'a>;

fn ik(c: &mut Criterion) {
    let mut g = c.benchmark_group("ik");
    g.sample_size(30);
    let p = IkStop {
        tolerance: 1e-6,
        max_iterations: 1000,
        ..IkStop::default()
    };
    let dls = DampedLeastSquaresParams {
        damping: 0.05,
        stop: p,
    };
    let ccd_fast = CcdParams {
        stop: p,
        ..CcdParams::default()
    };
    let ccd_plain = CcdParams {
        acceleration: Acceleration::Plain,
        ..ccd_fast
    };
    let fab = FabrikParams {
        acceleration: Acceleration::Anderson,
        stop: IkStop {
            max_iterations: 5000,
            ..p
        },
    };
    let fab_plain = FabrikParams {
        acceleration: Acceleration::Plain,
        ..fab
    };
    let bb = GradientDescentParams {
        step_rule: StepRule::BarzilaiBorwein,
        ..GradientDescentParams::default()
    };
    let mut report = Vec::new();
    for n in [2usize, 6, 20] {
        let chain = Chain::uniform(n, ChainAxes::Spatial).expect("chain");
        let mut rng = SplitMix64::new(7 + n as u64);
        let targets: Vec<DVec3> = (0..64)
            .map(|_| {
                let a: Vec<f64> = (0..n).map(|_| rng.range_f64(-1.0, 1.0)).collect();
                chain.forward(&a).expect("fk").end()
            })
            .collect();
        let zero = vec![0.0; n];
        let stable = GradientDescentParams {
            step: GradientDescentParams::stable_step(&chain),
            ..GradientDescentParams::default()
        };
        let (chain, zero) = (&chain, &zero);
        let mut solvers: Vec<(&str, Solve)> = vec![
            (
                "dls",
                Box::new(|t| {
                    let r = damped_least_squares(chain, t, zero, &dls).expect("dls");
                    (r.reached, r.iterations)
                }),
            ),
            (
                "ccd",
                Box::new(|t| {
                    let r = ccd(chain, t, zero, &ccd_fast).expect("ccd");
                    (r.reached, r.iterations)
                }),
            ),
            (
                "ccd_plain",
                Box::new(|t| {
                    let r = ccd(chain, t, zero, &ccd_plain).expect("ccd");
                    (r.reached, r.iterations)
                }),
            ),
            (
                "fabrik_ball_joints",
                Box::new(|t| {
                    let r = fabrik(chain, t, zero, &fab).expect("fabrik");
                    (r.reached, r.iterations)
                }),
            ),
            (
                "fabrik_plain_ball_joints",
                Box::new(|t| {
                    let r = fabrik(chain, t, zero, &fab_plain).expect("fabrik");
                    (r.reached, r.iterations)
                }),
            ),
            (
                "gradient_descent_bb",
                Box::new(|t| {
                    let r = gradient_descent(chain, t, zero, &bb).expect("gd");
                    (r.reached, r.iterations)
                }),
            ),
            (
                "lecture_gradient_descent_stable_step",
                Box::new(move |t| {
                    let r = gradient_descent(chain, t, zero, &stable).expect("gd");
                    (r.reached, r.iterations)
                }),
            ),
        ];
        if n == 2 {
            solvers.push((
                "lecture_gradient_descent",
                Box::new(|t| {
                    let gd = GradientDescentParams::default();
                    let r = gradient_descent(chain, t, zero, &gd).expect("gd");
                    (r.reached, r.iterations)
                }),
            ));
        }
        // equal accuracy: DLS must reach 1e-6 m on every target; the others say how many
        assert!(targets.iter().all(|t| solvers[0].1(*t).0), "DLS {n}");
        for (name, solve) in &solvers {
            let mut k = 0;
            g.bench_with_input(BenchmarkId::new(*name, n), &n, |b, _| {
                b.iter(|| {
                    k = (k + 1) % targets.len();
                    black_box(solve(targets[k]))
                })
            });
            report.push(per_target(name, n, solve, &targets));
        }
    }
    g.finish();
    eprintln!(
        "\nik per target, as bench_ik.py reports ikpy (median and p90 over the targets of \
         the time per solve; each target the fastest of 5 batches of solves):"
    );
    for line in report {
        eprintln!("{line}");
    }
}

/// ikpy's statistic: the time of one solve per target (the fastest of five batches of
/// repeated solves of it), its
/// median and 90th percentile over the 64 targets, and how many targets reach 1e-6 m.
fn per_target(name: &str, n: usize, solve: &Solve, targets: &[DVec3]) -> String {
    let mut times: Vec<f64> = targets
        .iter()
        .map(|t| {
            // the fastest of 5 batches of about 0.2 ms: robust to the machine's noise
            (0..5)
                .map(|_| {
                    let start = Instant::now();
                    let mut reps = 0u32;
                    while reps < 3 || start.elapsed().as_secs_f64() < 2e-4 {
                        black_box(solve(black_box(*t)));
                        reps += 1;
                    }
                    start.elapsed().as_secs_f64() / f64::from(reps)
                })
                .fold(f64::INFINITY, f64::min)
        })
        .collect();
    times.sort_by(f64::total_cmp);
    let outcomes: Vec<(bool, usize)> = targets.iter().map(|t| solve(*t)).collect();
    let reached = outcomes.iter().filter(|o| o.0).count();
    let mut iterations: Vec<usize> = outcomes.iter().map(|o| o.1).collect();
    iterations.sort_unstable();
    format!(
        "ik {name}/{n}: median {:.3} µs, p90 {:.3} µs per solve; median {} iterations; \
         {reached}/64 reached",
        times[times.len() / 2] * 1e6,
        times[times.len() * 9 / 10] * 1e6,
        iterations[iterations.len() / 2],
    )
}

criterion_group!(benches, lbs, ik);
criterion_main!(benches);
