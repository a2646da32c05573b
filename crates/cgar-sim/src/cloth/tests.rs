use super::*;

fn bits(c: &Cloth<f32>) -> Vec<u32> {
    c.x.iter()
        .chain(c.v.iter())
        .flatten()
        .map(|v| v.to_bits())
        .collect()
}

fn peers_cloth(n: usize) -> Cloth<f32> {
    Cloth::grid(n, n)
        .spacing(0.1)
        .particle_mass(0.1)
        .pin_top_corners()
        .build()
        .unwrap()
}

#[test]
fn spring_counts_match_the_peers_model() {
    // 128²: 97 026 springs, the count the peers' workload states
    assert_eq!(peers_cloth(128).spring_count(), 97_026);
    assert_eq!(peers_cloth(4).spring_count(), 2 * 12 + 2 * 9 + 2 * 8);
}

#[test]
fn forces_balance_and_match_hooke() {
    let mut c = Cloth::<f64>::grid(3, 2).spacing(1.0).build().unwrap();
    c.params.spring_damping = 0.0;
    // stretch particle (2, 0) by 0.5 along x
    c.x[0][2] += 0.5;
    c.spring_forces();
    let total: f64 = c.work.f[0].iter().sum();
    assert!(total.abs() < 1e-12, "internal forces cancel");
    // particle 2: structural to 1 (l 1.5) and to 5 (d = (−0.5, 0, 1)), shear to 4 (the
    // (1, −1) diagonal, d = (−1.5, 0, 1)), bend to 0 (l 2.5); all k = 1000
    let l_down = 1.25f64.sqrt();
    let l_shear = 3.25f64.sqrt();
    let want = -1000.0 * 0.5
        - 1000.0 * (l_down - 1.0) * 0.5 / l_down
        - 1000.0 * (l_shear - 2f64.sqrt()) * 1.5 / l_shear
        - 1000.0 * 0.5;
    assert!(
        (c.work.f[0][2] - want).abs() < 1e-9,
        "{} vs {want}",
        c.work.f[0][2]
    );
}

#[test]
fn pinned_particles_stay_and_the_cloth_hangs() {
    let mut c = peers_cloth(8);
    let p0 = c.position(0, 0);
    for _ in 0..500 {
        c.step(1e-3).unwrap();
    }
    assert_eq!(c.position(0, 0), p0);
    assert_eq!(c.position(7, 0), [0.7, 0.0, 0.0]);
    assert!(c.position(4, 7)[1] < -0.05);
    // unpinning a corner lets it fall; pinning a moving particle stops it
    c.set_pinned(7, false).unwrap();
    c.set_pinned(4 * 8 + 4, true).unwrap();
    let held = c.position(4, 4);
    for _ in 0..200 {
        c.step(1e-3).unwrap();
    }
    assert!(c.position(7, 0)[1] < -0.01);
    assert_eq!(c.position(4, 4), held);
    assert!(c.set_pinned(64, true).is_err());
}

#[test]
fn symplectic_conserves_energy_without_damping() {
    let mut c = Cloth::<f64>::grid(6, 6)
        .spacing(0.1)
        .particle_mass(0.1)
        .stiffness(100.0, 50.0, 20.0)
        .pin_top_corners()
        .build()
        .unwrap();
    c.params.spring_damping = 0.0;
    let e0 = c.energy();
    let (mut max_dev, mut turnover): (f64, f64) = (0.0, 0.0);
    for _ in 0..3000 {
        c.step(1e-3).unwrap();
        let e = c.energy();
        max_dev = max_dev.max((e.total() - e0.total()).abs());
        turnover = turnover.max((e.gravity - e0.gravity).abs());
    }
    // energy sloshes between gravity, springs and motion; the total stays within 2 %
    assert!(turnover > 1.0);
    assert!(
        max_dev < 0.02 * turnover,
        "energy drift {max_dev} of {turnover}"
    );
}

fn survives(integrator: ClothIntegrator, dt: f32, seconds: f32) -> bool {
    let mut c = peers_cloth(16);
    c.params.integrator = integrator;
    c.params.spring_damping = 0.0;
    c.params.max_speed = 50.0;
    let steps = (seconds / dt).ceil() as usize;
    (0..steps).all(|_| c.step(dt).is_ok())
}

/// Baraff & Witkin's point: implicit Euler stays stable at steps far beyond the explicit
/// limit. The largest stable symplectic step is found by bisection; implicit runs at 20×.
#[test]
fn implicit_is_stable_at_twenty_times_the_explicit_limit() {
    let (mut lo, mut hi) = (1e-4f32, 1e-1f32);
    assert!(survives(ClothIntegrator::SymplecticEuler, lo, 1.0));
    assert!(!survives(ClothIntegrator::SymplecticEuler, hi, 1.0));
    for _ in 0..12 {
        let mid = (lo * hi).sqrt();
        if survives(ClothIntegrator::SymplecticEuler, mid, 1.0) {
            lo = mid
        } else {
            hi = mid
        }
    }
    let dt_explicit = lo;
    let dt_implicit = 20.0 * dt_explicit;
    let mut c = peers_cloth(16);
    c.params.integrator = ClothIntegrator::Implicit;
    c.params.spring_damping = 0.0;
    c.params.max_speed = 50.0;
    let steps = (2.0 / dt_implicit).ceil() as usize;
    for _ in 0..steps {
        c.step(dt_implicit).unwrap_or_else(|e| {
            panic!("implicit at {dt_implicit} s (explicit limit {dt_explicit} s): {e}")
        });
    }
    // it hangs below its pins and the energy has not run away
    assert!(c.position(8, 15)[1] < -0.5);
    let e = c.energy();
    assert!(e.kinetic < 50.0, "{e:?}");
}

#[test]
fn blow_up_is_reported_and_the_state_kept() {
    let mut c = peers_cloth(8);
    c.params.integrator = ClothIntegrator::ExplicitEuler;
    c.params.spring_damping = 0.0;
    c.params.max_speed = 20.0;
    let mut err = None;
    for _ in 0..2000 {
        let before = bits(&c);
        if let Err(e) = c.step(0.02) {
            assert_eq!(bits(&c), before, "failed step must not change the state");
            err = Some(e);
            break;
        }
    }
    assert!(matches!(err, Some(SimError::Unstable { .. })), "{err:?}");
    assert!(c.step(0.0).is_err() && c.step(f32::NAN).is_err());
    c.params.k_shear = -1.0;
    assert!(c.step(1e-3).is_err());
}

/// Simulated time is the sum of the steps taken (a failed step adds none), and a NaN is
/// found wherever it sits: in the eight-wide part of the state check (particle 3 of a 3×3
/// cloth) or in its remainder (particle 8 of it, every particle of a 2×2).
#[test]
fn time_adds_up_and_a_nan_is_found_in_every_lane() {
    let mut c = Cloth::<f32>::grid(3, 3).build().unwrap();
    let dt = 1.0 / 4096.0; // exact in binary: the sum of seven is exact too
    for _ in 0..7 {
        c.step(dt).unwrap();
    }
    assert_eq!(c.time(), 7.0 / 4096.0);
    for (nx, p) in [(3, 3), (3, 8), (2, 0), (2, 3)] {
        let mut c = Cloth::<f32>::grid(nx, nx).build().unwrap();
        c.step(1e-3).unwrap();
        let t = c.time();
        // a NaN velocity keeps every position finite until the step moves it
        c.v[1][p] = f32::NAN;
        assert!(
            matches!(c.step(1e-3), Err(SimError::Unstable { .. })),
            "{nx}×{nx}, particle {p}"
        );
        assert_eq!(c.time(), t, "a failed step advanced the time");
    }
}

#[test]
fn deterministic_and_parallel_matches_sequential() {
    let run = |sequential: bool, integrator| {
        let mut c = peers_cloth(64);
        c.params.integrator = integrator;
        c.work.sequential = sequential;
        for _ in 0..20 {
            c.step(1e-3).unwrap();
        }
        bits(&c)
    };
    for integrator in [ClothIntegrator::SymplecticEuler, ClothIntegrator::Implicit] {
        let a = run(false, integrator);
        assert_eq!(a, run(false, integrator));
        assert_eq!(a, run(true, integrator), "{integrator:?}");
    }
}

#[test]
fn collisions_keep_the_cloth_outside() {
    let mut c = Cloth::<f32>::grid(12, 12)
        .spacing(0.1)
        .origin([-0.55, 0.5, -0.55])
        .build()
        .unwrap();
    c.params.sphere = Some(Sphere {
        center: [0.0, 0.0, 0.0],
        radius: 0.3,
    });
    c.params.ground = Some(-0.4);
    c.params.strain_limit = Some(0.1);
    for _ in 0..3000 {
        c.step(1e-3).unwrap();
    }
    let [x, y, z] = c.positions();
    for p in 0..c.len() {
        assert!((x[p] * x[p] + y[p] * y[p] + z[p] * z[p]).sqrt() >= 0.3 - 1e-4);
        assert!(y[p] >= -0.4 - 1e-6);
    }
    // draped over the sphere: the particles nearest the top rest on it
    let top = (0..c.len()).map(|p| y[p]).fold(f32::MIN, f32::max);
    assert!((top - 0.3).abs() < 0.02, "highest particle at {top}");
}

#[test]
fn bad_builds_are_errors() {
    assert!(Cloth::<f32>::grid(1, 5).build().is_err());
    assert!(Cloth::<f32>::grid(5, 5).spacing(0.0).build().is_err());
    assert!(
        Cloth::<f32>::grid(5, 5)
            .particle_mass(-1.0)
            .build()
            .is_err()
    );
    assert!(Cloth::<f32>::grid(5, 5).pin(5, 0).build().is_err());
    assert!(
        Cloth::<f32>::grid(5, 5)
            .stiffness(f32::NAN, 1.0, 1.0)
            .build()
            .is_err()
    );
}

/// The render triangulation covers the grid once with one winding: 2(nx−1)(ny−1) triangles
/// whose areas sum to the sheet's (nx−1)(ny−1)·h², all facing the same way, every index in
/// range; texture coordinates run (i/nx, j/ny).
#[test]
fn render_triangles_tile_the_sheet_once() {
    let (nx, ny, h) = (4usize, 3usize, 0.5f32);
    let c = Cloth::<f32>::grid(nx, ny).spacing(h).build().unwrap();
    let tri = c.triangle_indices();
    assert_eq!(tri.len(), 6 * (nx - 1) * (ny - 1));
    assert!(tri.iter().all(|&i| (i as usize) < nx * ny));
    let mut pos = Vec::new();
    c.interleaved_positions(&mut pos);
    let p = |i: u32| glam::Vec3::from_array(pos[i as usize]);
    let normals: Vec<glam::Vec3> = tri
        .chunks_exact(3)
        .map(|t| (p(t[1]) - p(t[0])).cross(p(t[2]) - p(t[0])))
        .collect();
    let area: f32 = normals.iter().map(|n| 0.5 * n.length()).sum();
    assert!(
        (area - ((nx - 1) * (ny - 1)) as f32 * h * h).abs() < 1e-5,
        "{area}"
    );
    let first = normals[0].normalize();
    assert!(normals.iter().all(|n| n.normalize().dot(first) > 0.999));
    let uv = c.texture_coordinates();
    assert_eq!(uv.len(), nx * ny);
    assert_eq!(uv[nx + 2], [2.0 / nx as f32, 1.0 / ny as f32]);
}

/// The largest structural strain l/l₀ − 1 of a cloth built with rest spacing `spacing`.
fn max_structural_strain(c: &Cloth<f64>, spacing: f64) -> f64 {
    let [x, y, z] = c.positions();
    c.springs()
        .filter(|s| s.2 == SpringFamily::Structural)
        .map(|(a, b, _)| {
            let l = ((x[a] - x[b]).powi(2) + (y[a] - y[b]).powi(2) + (z[a] - z[b]).powi(2)).sqrt();
            l / spacing - 1.0
        })
        .fold(f64::MIN, f64::max)
}

/// Provot's strain limit: a soft cloth (20 N/m) hanging from two corners stretches its
/// structural springs by far more than 10 %; with `strain_limit = 0.1` no structural spring
/// ends a step longer than 1.1·l₀ by more than what two Gauss–Seidel passes leave (2 %).
#[test]
fn strain_limiting_bounds_the_structural_strain() {
    let hang = |limit: Option<f64>| {
        let mut c = Cloth::<f64>::grid(10, 10)
            .spacing(0.1)
            .stiffness(20.0, 20.0, 5.0)
            .pin_top_corners()
            .build()
            .unwrap();
        c.params.strain_limit = limit;
        let mut worst: f64 = 0.0;
        for k in 0..1500 {
            c.step(1e-3).unwrap();
            if k > 100 {
                worst = worst.max(max_structural_strain(&c, 0.1));
            }
        }
        worst
    };
    let free = hang(None);
    let limited = hang(Some(0.1));
    assert!(free > 0.3, "the soft cloth stretches: {free}");
    assert!(
        limited <= 0.1 + 0.02,
        "strain {limited} with a limit of 0.1"
    );
    assert!(
        limited >= 0.05,
        "the limit is reached, not avoided: {limited}"
    );
}

/// Wind alone (no gravity, no drag) on a free cloth: every particle feels the same force, the
/// springs stay at rest length, and symplectic Euler moves the cloth as one particle:
/// z_n = Δt²·(F/m)·n(n + 1)/2.
#[test]
fn wind_pushes_a_free_cloth_as_the_closed_form() {
    let mut c = Cloth::<f64>::grid(6, 6)
        .spacing(0.1)
        .particle_mass(0.02)
        .stiffness(50.0, 50.0, 50.0)
        .build()
        .unwrap();
    c.params.gravity = [0.0; 3];
    // (the default spring damping, 10 N·s/m on 20 g, is beyond explicit stability at 1 ms)
    c.params.spring_damping = 0.0;
    c.params.wind = [0.0, 0.0, 0.05];
    let z0: Vec<f64> = c.positions()[2].to_vec();
    let (dt, n) = (1e-3, 200);
    for _ in 0..n {
        c.step(dt).unwrap();
    }
    let a = 0.05 / 0.02;
    let want = dt * dt * a * (n * (n + 1)) as f64 / 2.0;
    for (p, z) in c.positions()[2].iter().enumerate() {
        assert!(
            (z - z0[p] - want).abs() < 1e-9,
            "particle {p}: {} vs {want}",
            z - z0[p]
        );
    }
    assert!(max_structural_strain(&c, 0.1).abs() < 1e-9);
}

/// The grid's layout by hand: particle (i, j) of a vertical grid with spacing 0.25 from the
/// origin (1, 2, 3) sits at (1 + 0.25 i, 2 − 0.25 j, 3); of a horizontal one at
/// (1 + 0.25 i, 2, 3 + 0.25 j). The smallest cloth is 2×2; 1×n and n×1 are errors.
#[test]
fn grid_positions_by_hand_and_the_smallest_cloth() {
    for plane in [GridPlane::Vertical, GridPlane::Horizontal] {
        let c = Cloth::<f64>::grid(3, 4)
            .spacing(0.25)
            .origin([1.0, 2.0, 3.0])
            .plane(plane)
            .build()
            .unwrap();
        for j in 0..4 {
            for i in 0..3 {
                let (fi, fj) = (i as f64 * 0.25, j as f64 * 0.25);
                let want = match plane {
                    GridPlane::Vertical => [1.0 + fi, 2.0 - fj, 3.0],
                    GridPlane::Horizontal => [1.0 + fi, 2.0, 3.0 + fj],
                };
                let got = c.position(i, j);
                for k in 0..3 {
                    assert!(
                        (got[k] - want[k]).abs() < 1e-12,
                        "{plane:?} ({i}, {j}): {got:?} vs {want:?}"
                    );
                }
            }
        }
    }
    assert!(Cloth::<f64>::grid(2, 2).build().is_ok());
    assert!(Cloth::<f64>::grid(1, 2).build().is_err());
    assert!(Cloth::<f64>::grid(2, 1).build().is_err());
    // a pin below the top row: particle (1, 2) of a 3-wide grid is index 2·3 + 1 = 7
    let c = Cloth::<f64>::grid(3, 4).pin(1, 2).build().unwrap();
    assert!((0..12).all(|p| c.is_pinned(p) == (p == 7)));
    // a pin outside the grid names its would-be index, 1·3 + 5 = 8
    match Cloth::<f64>::grid(3, 4).pin(5, 1).build() {
        Err(SimError::InvalidParameter { name, value, .. }) => {
            assert_eq!((name, value), ("pin", 8.0));
        }
        other => panic!("{other:?}"),
    }
}

proptest::proptest! {
    #![proptest_config(proptest::prelude::ProptestConfig::with_cases(12))]

    /// Random grids big enough for the rayon path (≥ 64·64 particles), random parameters and
    /// a random disturbance: the parallel and the sequential step give the same bits, for
    /// every integrator, step after step; and no NaN or infinity leaves a step — either the
    /// step succeeds with a finite state or it fails and leaves the state as it was.
    #[test]
    fn parallel_equals_sequential_and_no_nan_leaves_a_step(
        nx in 64usize..72,
        ny in 64usize..70,
        k in 10.0f32..3000.0,
        damping in 0.0f32..20.0,
        drag in 0.0f32..0.5,
        wind in proptest::array::uniform3(-2.0f32..2.0),
        integrator in 0usize..3,
        dt_exp in -4.0f32..-1.3,
        kick in proptest::collection::vec((0usize..4096, proptest::array::uniform3(-0.3f32..0.3)), 1..6),
        obstacles in 0u8..4,
        strain in proptest::option::of(0.05f32..0.3),
    ) {
        let integrator = [
            ClothIntegrator::ExplicitEuler,
            ClothIntegrator::SymplecticEuler,
            ClothIntegrator::Implicit,
        ][integrator];
        let make = |sequential: bool| {
            let mut c = Cloth::<f32>::grid(nx, ny)
                .spacing(0.05)
                .particle_mass(0.01)
                .pin_top_corners()
                .build()
                .unwrap();
            c.params.k_structural = k;
            c.params.k_shear = k * 0.5;
            c.params.k_bend = k * 0.25;
            c.params.spring_damping = damping;
            c.params.drag = drag;
            c.params.wind = wind;
            c.params.integrator = integrator;
            c.params.strain_limit = strain;
            c.params.max_speed = 50.0;
            if obstacles & 1 == 1 {
                c.params.sphere = Some(Sphere { center: [1.6, -1.0, 0.0], radius: 0.8 });
            }
            if obstacles & 2 == 2 {
                c.params.ground = Some(-2.0);
            }
            for (p, d) in &kick {
                let p = p % c.len();
                let x = [0, 1, 2].map(|i| c.x[i][p] + d[i]);
                c.set_position(p, x).unwrap();
            }
            c.work.sequential = sequential;
            c
        };
        let (mut par, mut seq) = (make(false), make(true));
        let dt = 10f32.powf(dt_exp);
        for step in 0..4 {
            let before = bits(&par);
            let (a, b) = (par.step(dt), seq.step(dt));
            proptest::prop_assert_eq!(a.is_ok(), b.is_ok(), "step {}", step);
            proptest::prop_assert_eq!(bits(&par), bits(&seq), "step {}", step);
            match a {
                Ok(_) => {
                    let [x, y, z] = par.positions();
                    let [u, v, w] = par.velocities();
                    let finite = (0..par.len())
                        .all(|p| [x[p], y[p], z[p], u[p], v[p], w[p]].iter().all(|c| c.is_finite()));
                    proptest::prop_assert!(finite, "step {} left a non-finite state", step);
                }
                Err(_) => {
                    proptest::prop_assert_eq!(bits(&par), before, "a failed step changed the state");
                    break;
                }
            }
        }
    }
}

/// A solve cut short says so: with one CG iteration allowed, a falling 16² cloth's implicit step
/// stops far from the tolerance and reports `cg_converged = false` with its residual; with the
/// default budget the same step converges and its residual is within the tolerance. An
/// explicit step reports nothing to converge.
#[test]
fn an_unconverged_implicit_solve_is_reported() {
    let mut c = peers_cloth(16);
    c.params.integrator = ClothIntegrator::Implicit;
    // from rest the right-hand side is gravity alone and one iteration solves it: let the
    // cloth fall and stretch first
    for _ in 0..20 {
        assert!(c.step(1e-2).unwrap().cg_converged);
    }
    c.params.cg_max_iterations = 1;
    let cut = c.clone().step(1e-2).unwrap();
    assert_eq!(cut.cg_iterations, 1);
    assert!(!cut.cg_converged, "{cut:?}");
    assert!(
        cut.cg_relative_residual > f64::from(c.params.cg_tolerance),
        "{cut:?}"
    );
    c.params.cg_max_iterations = ClothParams::<f32>::default().cg_max_iterations;
    let full = c.step(1e-2).unwrap();
    assert!(full.cg_converged && full.cg_iterations > 1, "{full:?}");
    assert!(
        full.cg_relative_residual <= f64::from(c.params.cg_tolerance),
        "{full:?}"
    );
    let mut e = peers_cloth(16);
    e.params.integrator = ClothIntegrator::SymplecticEuler;
    let r = e.step(1e-4).unwrap();
    assert_eq!(
        (r.cg_iterations, r.cg_converged, r.cg_relative_residual),
        (0, true, 0.0)
    );
}

/// One backward Euler step against the linear system solved by hand: a 2×2 cloth with three
/// corners pinned leaves particle 3 free, joined to 1 and 2 by structural springs (k = 1000)
/// and to 0 by a shear spring (k = 500). For each spring from 3 to q, with d = x₃ − x_q,
/// n = d/|d|: f = −k (|d| − l₀) n and K = k [max(0, 1 − l₀/|d|)(I − nnᵀ) + nnᵀ]; then
/// (m I + h² ΣK) Δv = h (Σf + m g − h ΣK v₀), v₁ = v₀ + Δv, x₁ = x₀ + h v₁ (Baraff & Witkin
/// with the pinned neighbours at rest; no damping). Solved here with glam's 3×3 inverse; the
/// cloth's conjugate gradients must agree to 1e-9.
#[test]
fn one_backward_euler_step_by_hand() {
    use glam::{DMat3, DVec3};
    let mut c = Cloth::<f64>::grid(2, 2)
        .spacing(0.1)
        .particle_mass(0.05)
        .plane(GridPlane::Vertical)
        .pin(0, 0)
        .pin(1, 0)
        .pin(0, 1)
        .stiffness(1000.0, 500.0, 0.0)
        .build()
        .unwrap();
    c.params.integrator = ClothIntegrator::Implicit;
    c.params.spring_damping = 0.0;
    c.params.cg_tolerance = 1e-15;
    let x0 = DVec3::new(0.13, -0.12, 0.02);
    let v0 = DVec3::new(0.1, -0.2, 0.05);
    c.set_position(3, x0.to_array()).unwrap();
    for (k, v) in v0.to_array().into_iter().enumerate() {
        c.v[k][3] = v;
    }
    let h = 0.01;
    let m = 0.05;
    let g = DVec3::new(0.0, -9.81, 0.0);
    let pos = |c: &Cloth<f64>, p: usize| DVec3::new(c.x[0][p], c.x[1][p], c.x[2][p]);
    // (neighbour, k, rest length) of particle 3
    let springs = [
        (pos(&c, 1), 1000.0, 0.1),
        (pos(&c, 2), 1000.0, 0.1),
        (pos(&c, 0), 500.0, 0.02f64.sqrt()),
    ];
    let (mut force, mut stiffness) = (m * g, DMat3::ZERO);
    for (q, k, rest) in springs {
        let d = x0 - q;
        let l = d.length();
        let n = d / l;
        force -= k * (l - rest) * n;
        let nn = DMat3::from_cols(n * n.x, n * n.y, n * n.z);
        let s = (1.0 - rest / l).max(0.0);
        stiffness += k * (s * (DMat3::IDENTITY - nn) + nn);
    }
    let a = DMat3::IDENTITY * m + stiffness * (h * h);
    let dv = a.inverse() * (h * (force - h * (stiffness * v0)));
    let (v1, x1) = (v0 + dv, x0 + h * (v0 + dv));
    let report = c.step(h).unwrap();
    assert!(report.cg_converged, "{report:?}");
    let got_v = DVec3::new(c.v[0][3], c.v[1][3], c.v[2][3]);
    let got_x = DVec3::new(c.x[0][3], c.x[1][3], c.x[2][3]);
    assert!((got_v - v1).length() < 1e-9, "v {got_v} vs {v1}");
    assert!((got_x - x1).length() < 1e-9, "x {got_x} vs {x1}");
    // the pinned corners did not move
    assert_eq!(
        (pos(&c, 0), pos(&c, 1), pos(&c, 2)),
        (
            DVec3::ZERO,
            DVec3::new(0.1, 0.0, 0.0),
            DVec3::new(0.0, -0.1, 0.0)
        )
    );
}

#[test]
fn coincident_particles_exert_no_force_rather_than_nan() {
    // a 2×2 sheet of spacing 1; particle 1 = (1, 0) moved onto particle 0 = (0, 0): the
    // spring between them has no direction, and particle 0's other springs (down to (0, −1),
    // the diagonal to (1, −1)) are at their rest lengths 1 and √2, so its force is exactly 0
    let mut c = Cloth::<f64>::grid(2, 2).spacing(1.0).build().unwrap();
    c.params.spring_damping = 0.0;
    c.x[0][1] = 0.0;
    c.spring_forces();
    for k in 0..3 {
        assert!(c.work.f[k].iter().all(|f| f.is_finite()), "{:?}", c.work.f);
        assert!(c.work.f[k][0].abs() < 1e-12, "{:?}", c.work.f);
    }
}

/// The springs of an nx × ny grid of spacing s, enumerated by hand as (a, b, rest length, k):
/// to the right and down (structural, s), both diagonals down (shear, s√2), two right and two
/// down (bend, 2s), with ks = [structural, shear, bend].
fn hand_springs(nx: usize, ny: usize, s: f64, ks: [f64; 3]) -> Vec<(usize, usize, f64, f64)> {
    let neighbours: [(isize, usize, f64, f64); 6] = [
        (1, 0, s, ks[0]),
        (0, 1, s, ks[0]),
        (1, 1, s * 2f64.sqrt(), ks[1]),
        (-1, 1, s * 2f64.sqrt(), ks[1]),
        (2, 0, 2.0 * s, ks[2]),
        (0, 2, 2.0 * s, ks[2]),
    ];
    let mut springs = Vec::new();
    for j in 0..ny {
        for i in 0..nx {
            for &(di, dj, rest, k) in &neighbours {
                let (i2, j2) = (i as isize + di, j + dj);
                if i2 >= 0 && i2 < nx as isize && j2 < ny {
                    springs.push((j * nx + i, j2 * nx + i2 as usize, rest, k));
                }
            }
        }
    }
    springs
}

/// The spring forces of a grid big enough to be split into two bands of rows, against a
/// brute-force sum over the springs enumerated here by hand (right, down, both diagonals,
/// two right and two down), Hooke + damping on a random disturbance.
#[test]
fn banded_spring_forces_equal_a_brute_force_sum() {
    let (nx, ny, s) = (64usize, 65usize, 0.1f64);
    assert!(nx * ny >= super::work::PARALLEL_MIN_PARTICLES);
    let mut c = Cloth::<f64>::grid(nx, ny)
        .spacing(s)
        .stiffness(700.0, 300.0, 50.0)
        .build()
        .unwrap();
    c.params.spring_damping = 2.0;
    let mut rng = cgar_math::random::SplitMix64::new(3);
    let mut rnd = move || rng.range_f64(-0.5, 0.5);
    for k in 0..3 {
        for p in 0..nx * ny {
            c.x[k][p] += 0.02 * rnd();
            c.v[k][p] = rnd();
        }
    }
    c.spring_forces();
    let pos = |p: usize| [c.x[0][p], c.x[1][p], c.x[2][p]];
    let vel = |p: usize| [c.v[0][p], c.v[1][p], c.v[2][p]];
    let mut want = vec![[0.0f64; 3]; nx * ny];
    for (a, b, rest, k) in hand_springs(nx, ny, s, [700.0, 300.0, 50.0]) {
        let d: Vec<f64> = (0..3).map(|q| pos(b)[q] - pos(a)[q]).collect();
        let l = d.iter().map(|x| x * x).sum::<f64>().sqrt();
        let n: Vec<f64> = d.iter().map(|x| x / l).collect();
        let dv: f64 = (0..3).map(|q| (vel(b)[q] - vel(a)[q]) * n[q]).sum();
        let mag = k * (l - rest) + 2.0 * dv;
        for q in 0..3 {
            want[a][q] += mag * n[q];
            want[b][q] -= mag * n[q];
        }
    }
    for (p, w) in want.iter().enumerate() {
        for q in 0..3 {
            let got = c.work.f[q][p];
            assert!(
                (got - w[q]).abs() < 1e-9,
                "particle {p}[{q}]: {got} vs {}",
                w[q]
            );
        }
    }
}

/// One explicit and one symplectic Euler step of a free sheet at its rest lengths moving
/// uniformly (so the springs exert nothing), with gravity, wind, drag and a mass of 20 g:
/// a = (w − c v₀)/m + g; explicit x₁ = x₀ + h v₀, symplectic x₁ = x₀ + h v₁, v₁ = v₀ + h a.
#[test]
fn one_euler_step_with_wind_drag_and_mass_by_hand() {
    let (m, h, drag) = (0.02, 1e-3, 0.05);
    let (g, wind, v0) = ([0.0, -9.81, 0.0], [0.01, 0.02, -0.03], [0.3, -0.2, 0.1]);
    for integrator in [
        ClothIntegrator::ExplicitEuler,
        ClothIntegrator::SymplecticEuler,
    ] {
        let mut c = Cloth::<f64>::grid(3, 3)
            .spacing(0.1)
            .particle_mass(m)
            .build()
            .unwrap();
        c.params.integrator = integrator;
        c.params.gravity = g;
        c.params.wind = wind;
        c.params.drag = drag;
        for k in 0..3 {
            c.v[k].fill(v0[k]);
        }
        let x0 = c.x.clone();
        c.step(h).unwrap();
        for k in 0..3 {
            let a = (wind[k] - drag * v0[k]) / m + g[k];
            let v1 = v0[k] + h * a;
            let dx = match integrator {
                ClothIntegrator::ExplicitEuler => h * v0[k],
                _ => h * v1,
            };
            for p in 0..9 {
                let (x, v) = (c.x[k][p], c.v[k][p]);
                assert!(
                    (v - v1).abs() < 1e-12,
                    "{integrator:?} v[{k}][{p}] {v} vs {v1}"
                );
                assert!(
                    (x - x0[k][p] - dx).abs() < 1e-12,
                    "{integrator:?} x[{k}][{p}] moved {} vs {dx}",
                    x - x0[k][p]
                );
            }
        }
    }
}

/// Under every integrator a pinned particle keeps its position's bits and a zero velocity,
/// and nothing else turns NaN, while the rest of the sheet falls.
#[test]
fn pinned_particles_stay_under_every_integrator() {
    for integrator in [
        ClothIntegrator::ExplicitEuler,
        ClothIntegrator::SymplecticEuler,
        ClothIntegrator::Implicit,
    ] {
        let mut c = Cloth::<f64>::grid(4, 4)
            .spacing(0.1)
            .particle_mass(0.1)
            .pin_top_corners()
            .build()
            .unwrap();
        c.params.integrator = integrator;
        c.params.spring_damping = 0.1;
        let held = [c.position(0, 0), c.position(3, 0)];
        let y0 = c.position(1, 3)[1];
        for _ in 0..20 {
            c.step(1e-3).unwrap();
        }
        let (x, v) = (c.positions(), c.velocities());
        for (p, corner) in [(0usize, held[0]), (3, held[1])] {
            for k in 0..3 {
                assert_eq!(x[k][p].to_bits(), corner[k].to_bits(), "{integrator:?} {p}");
                assert_eq!(v[k][p], 0.0, "{integrator:?} {p}");
            }
        }
        assert!(
            x.iter()
                .chain(v.iter())
                .all(|s| s.iter().all(|q| q.is_finite()))
        );
        assert!(
            c.position(1, 3)[1] < y0 - 1e-3,
            "{integrator:?}: the sheet falls"
        );
    }
}

/// Solves the dense system a·x = b by Gaussian elimination with partial pivoting.
fn solve_dense(mut a: Vec<Vec<f64>>, mut b: Vec<f64>) -> Vec<f64> {
    let n = b.len();
    for col in 0..n {
        let piv = (col..n)
            .max_by(|&i, &j| a[i][col].abs().total_cmp(&a[j][col].abs()))
            .unwrap();
        a.swap(col, piv);
        b.swap(col, piv);
        for row in col + 1..n {
            let f = a[row][col] / a[col][col];
            for k in col..n {
                a[row][k] -= f * a[col][k];
            }
            b[row] -= f * b[col];
        }
    }
    let mut x = vec![0.0; n];
    for row in (0..n).rev() {
        let s: f64 = (row + 1..n).map(|k| a[row][k] * x[k]).sum();
        x[row] = (b[row] - s) / a[row][row];
    }
    x
}

/// One backward Euler step of a whole 3×3 sheet against the dense system assembled here
/// from Baraff & Witkin's formulas (the implicit rule x_{n+1} = x_n + Δt·x'_{n+1} of
/// Skript 8.1.2 applied to the cloth of 8.1.4, linearised once): every spring in a random stretched and compressed state, random
/// velocities in all three components, spring damping, drag, wind and gravity, one corner
/// pinned. With f the spring, damping and external forces, K = k [s (I − nnᵀ) + nnᵀ],
/// s = max(0, 1 − l₀/l), D = k_d nnᵀ:
/// (M + h c I + h D_L + h² K_L) Δv = h f − h² K_L v₀ over the free particles, where X_L is the
/// graph Laplacian of the per-spring blocks X. Solved by Gaussian elimination; the cloth's
/// conjugate gradients must agree to 1e-9.
#[test]
fn implicit_step_matches_a_dense_solve_of_the_whole_sheet() {
    let (nx, ny, s) = (3usize, 3usize, 0.1f64);
    let n = nx * ny;
    let (m, h, kd, drag) = (0.03, 0.02, 0.4, 0.07);
    let (g, wind) = ([0.0, -9.81, 0.0], [0.02, -0.01, 0.05]);
    let ks = [800.0, 300.0, 60.0];
    let mut c = Cloth::<f64>::grid(nx, ny)
        .spacing(s)
        .particle_mass(m)
        .stiffness(ks[0], ks[1], ks[2])
        .pin(0, 0)
        .build()
        .unwrap();
    c.params.integrator = ClothIntegrator::Implicit;
    c.params.spring_damping = kd;
    c.params.drag = drag;
    c.params.gravity = g;
    c.params.wind = wind;
    c.params.cg_tolerance = 1e-14;
    c.params.cg_max_iterations = 1000;
    let mut rng = cgar_math::random::SplitMix64::new(5);
    for p in 1..n {
        for k in 0..3 {
            c.x[k][p] += rng.range_f64(-0.03, 0.03);
            c.v[k][p] = rng.range_f64(-0.5, 0.5);
        }
    }
    let x0 = c.x.clone();
    let v0 = c.v.clone();
    let xv = |p: usize| glam::DVec3::new(x0[0][p], x0[1][p], x0[2][p]);
    let vv = |p: usize| glam::DVec3::new(v0[0][p], v0[1][p], v0[2][p]);
    let springs = hand_springs(nx, ny, s, ks);
    assert_eq!(springs.len(), 12 + 8 + 6);
    let mut a = vec![vec![0.0; 3 * n]; 3 * n];
    let mut b = vec![0.0; 3 * n];
    for p in 0..n {
        for k in 0..3 {
            a[3 * p + k][3 * p + k] += m + h * drag;
            b[3 * p + k] += h * (m * g[k] + wind[k] - drag * v0[k][p]);
        }
    }
    for &(pa, pb, rest, k) in &springs {
        let d = xv(pb) - xv(pa);
        let l = d.length();
        let nn = d / l;
        let f = nn * (k * (l - rest) + kd * nn.dot(vv(pb) - vv(pa)));
        let sc = (1.0 - rest / l).max(0.0);
        let nv = nn.to_array();
        // the block J = h D + h² K of this spring, and K alone
        let kblock = |r: usize, q: usize| {
            let outer = nv[r] * nv[q];
            k * (sc * (f64::from(u8::from(r == q)) - outer) + outer)
        };
        let jblock = |r: usize, q: usize| h * kd * nv[r] * nv[q] + h * h * kblock(r, q);
        let dv = vv(pa) - vv(pb);
        for r in 0..3 {
            b[3 * pa + r] += h * f[r];
            b[3 * pb + r] -= h * f[r];
            for q in 0..3 {
                let (jv, kv) = (jblock(r, q), kblock(r, q) * dv[q]);
                a[3 * pa + r][3 * pa + q] += jv;
                a[3 * pb + r][3 * pb + q] += jv;
                a[3 * pa + r][3 * pb + q] -= jv;
                a[3 * pb + r][3 * pa + q] -= jv;
                b[3 * pa + r] -= h * h * kv;
                b[3 * pb + r] += h * h * kv;
            }
        }
    }
    // the pinned particle 0: its Δv is zero, so drop its rows and columns
    let free: Vec<usize> = (3..3 * n).collect();
    let a_free: Vec<Vec<f64>> = free
        .iter()
        .map(|&r| free.iter().map(|&q| a[r][q]).collect())
        .collect();
    let b_free: Vec<f64> = free.iter().map(|&r| b[r]).collect();
    let dv = solve_dense(a_free.clone(), b_free.clone());
    // two iterations only: the report's residual is |b − A Δv| / |b| of the partial Δv
    let mut cut = c.clone();
    cut.params.cg_max_iterations = 2;
    let cut_report = cut.step(h).unwrap();
    let partial: Vec<f64> = free
        .iter()
        .map(|&u| cut.v[u % 3][u / 3] - v0[u % 3][u / 3])
        .collect();
    let norm = |r: &[f64]| r.iter().map(|x| x * x).sum::<f64>().sqrt();
    let residual: Vec<f64> = (0..free.len())
        .map(|r| {
            b_free[r]
                - (0..free.len())
                    .map(|q| a_free[r][q] * partial[q])
                    .sum::<f64>()
        })
        .collect();
    let want = norm(&residual) / norm(&b_free);
    assert!(!cut_report.cg_converged && want > 1e-6, "{cut_report:?}");
    assert!(
        (cut_report.cg_relative_residual - want).abs() < 1e-6 * want,
        "{} vs {want}",
        cut_report.cg_relative_residual
    );
    // conjugate gradients end in at most as many iterations as there are unknowns (in exact
    // arithmetic; 1e-8 leaves room for rounding): a solver that has lost conjugacy (a wrong
    // search direction or preconditioner) still converges, but takes longer
    let mut loose = c.clone();
    loose.params.cg_tolerance = 1e-8;
    let loose_report = loose.step(h).unwrap();
    assert!(
        loose_report.cg_converged && loose_report.cg_iterations <= free.len(),
        "{loose_report:?}"
    );
    let report = c.step(h).unwrap();
    assert!(report.cg_converged, "{report:?}");
    for (row, &u) in free.iter().enumerate() {
        let (p, k) = (u / 3, u % 3);
        let v1 = v0[k][p] + dv[row];
        let x1 = x0[k][p] + h * v1;
        assert!(
            (c.v[k][p] - v1).abs() < 1e-9,
            "v[{k}][{p}] {} vs {v1}",
            c.v[k][p]
        );
        assert!(
            (c.x[k][p] - x1).abs() < 1e-9,
            "x[{k}][{p}] {} vs {x1}",
            c.x[k][p]
        );
    }
    for k in 0..3 {
        assert_eq!((c.x[k][0], c.v[k][0]), (x0[k][0], 0.0));
    }
}

/// The implicit step of a sheet with two coincident particles (a spring of length zero) stays
/// finite: the spring has no direction, so it contributes no force and an isotropic block.
#[test]
fn an_implicit_step_survives_a_zero_length_spring() {
    let mut c = Cloth::<f64>::grid(2, 2).spacing(1.0).build().unwrap();
    c.params.integrator = ClothIntegrator::Implicit;
    c.x[0][1] = 0.0;
    c.step(1e-2).unwrap();
    let (x, v) = (c.positions(), c.velocities());
    assert!(
        x.iter()
            .chain(v.iter())
            .all(|s| s.iter().all(|q| q.is_finite()))
    );
}

/// A state so far apart that a spring's length overflows to infinity makes the implicit
/// system NaN: conjugate gradients refuse it at the first product (rather than iterating
/// on NaN to the limit), and the state is kept.
#[test]
fn a_nan_implicit_system_is_refused_by_the_solver() {
    let mut c = Cloth::<f64>::grid(2, 2).spacing(0.1).build().unwrap();
    c.params.integrator = ClothIntegrator::Implicit;
    c.set_position(3, [1e200, 0.0, 0.0]).unwrap();
    let before = (c.x.clone(), c.v.clone());
    match c.step(1e-3) {
        Err(SimError::Unstable { reason, .. }) => {
            assert!(reason.contains("positive definiteness"), "{reason}");
        }
        other => panic!("{other:?}"),
    }
    assert_eq!((c.x.clone(), c.v.clone()), before);
}

/// A vertical sheet at rest pushed perpendicular to its plane: every spring lies in the
/// plane and is at its rest length, so the z rows of the system decouple into (m + h c) I,
/// the Jacobi preconditioner inverts them exactly, and conjugate gradients end after exactly
/// one iteration with Δv_z = h (m g_z + w_z) / (m + h c) on every free particle.
#[test]
fn a_decoupled_implicit_system_is_solved_in_one_iteration() {
    let (m, h, drag) = (0.05, 0.01, 0.3);
    let mut c = Cloth::<f64>::grid(3, 3)
        .spacing(0.1)
        .particle_mass(m)
        .plane(GridPlane::Vertical)
        .pin_top_corners()
        .build()
        .unwrap();
    c.params.integrator = ClothIntegrator::Implicit;
    c.params.gravity = [0.0, 0.0, -9.81];
    c.params.wind = [0.0, 0.0, 0.02];
    c.params.drag = drag;
    let report = c.step(h).unwrap();
    assert_eq!(
        (report.cg_iterations, report.cg_converged),
        (1, true),
        "{report:?}"
    );
    let want = h * (m * -9.81 + 0.02) / (m + h * drag);
    for p in 0..9 {
        let expected = if c.is_pinned(p) { 0.0 } else { want };
        assert!(
            (c.v[2][p] - expected).abs() < 1e-12,
            "{p}: {} vs {expected}",
            c.v[2][p]
        );
        assert!(c.v[0][p].abs() < 1e-12 && c.v[1][p].abs() < 1e-12);
    }
}

/// The energies of a 2×2 sheet by hand: unit square in the x–z plane, masses 1, 2, 3, 4 kg,
/// k = 100 N/m structural and 50 N/m shear. Lifting particle 3 to y = 0.5 stretches its two
/// structural springs to √1.25 and the shear spring 0–3 from √2 to 1.5, so the springs hold
/// 2·½·100·(√1.25 − 1)² + ½·50·(1.5 − √2)² J and gravity −m g·p = 4·9.81·0.5 J; nothing
/// moves yet. After one step the kinetic energy is Σ ½ m |v|² over the velocities read back.
#[test]
fn energies_by_hand() {
    let x = [
        vec![0.0, 1.0, 0.0, 1.0],
        vec![0.0; 4],
        vec![0.0, 0.0, 1.0, 1.0],
    ];
    let params = ClothParams {
        k_structural: 100.0,
        k_shear: 50.0,
        k_bend: 10.0,
        ..ClothParams::default()
    };
    let mut c =
        Cloth::<f64>::from_grid(2, 2, x, vec![1.0, 2.0, 3.0, 4.0], vec![false; 4], params).unwrap();
    assert!(!c.is_empty());
    c.set_position(3, [1.0, 0.5, 1.0]).unwrap();
    let e = c.energy();
    let spring = 100.0 * (1.25f64.sqrt() - 1.0).powi(2) + 25.0 * (1.5 - 2f64.sqrt()).powi(2);
    let gravity = 4.0 * 9.81 * 0.5;
    assert!((e.spring - spring).abs() < 1e-12, "{e:?}");
    assert!((e.gravity - gravity).abs() < 1e-12, "{e:?}");
    assert_eq!(e.kinetic, 0.0);
    assert!((e.total() - (spring + gravity)).abs() < 1e-12);
    c.step(1e-3).unwrap();
    let v = c.velocities();
    let kinetic: f64 = (0..4)
        .map(|p| {
            0.5 * [1.0, 2.0, 3.0, 4.0][p] * (v[0][p].powi(2) + v[1][p].powi(2) + v[2][p].powi(2))
        })
        .sum();
    let e = c.energy();
    assert!(
        kinetic > 0.0 && (e.kinetic - kinetic).abs() < 1e-12 * kinetic,
        "{e:?}"
    );
    assert!((e.total() - (e.kinetic + e.spring + e.gravity)).abs() < 1e-12);
}

/// Pinning and then freeing a particle leaves it as if it had never been pinned (its
/// inverse mass 1/m restored, here m = 0.1 kg under a stretched spring), bit for bit, for
/// every integrator; while pinned it keeps its place and has zero velocity.
#[test]
fn a_freed_pin_is_as_if_never_pinned() {
    for integrator in [
        ClothIntegrator::ExplicitEuler,
        ClothIntegrator::SymplecticEuler,
        ClothIntegrator::Implicit,
    ] {
        let build = || {
            let mut c = Cloth::<f32>::grid(3, 3)
                .spacing(0.1)
                .particle_mass(0.1)
                .build()
                .unwrap();
            c.params.integrator = integrator;
            c.set_position(4, [0.12, 0.03, 0.1]).unwrap();
            c
        };
        let (mut never, mut freed) = (build(), build());
        never.step(1e-3).unwrap();
        freed.step(1e-3).unwrap();
        freed.set_pinned(4, true).unwrap();
        assert!(freed.is_pinned(4));
        let held = freed.position(1, 1);
        freed.step(1e-3).unwrap();
        assert_eq!(freed.position(1, 1), held, "{integrator:?}");
        assert!((0..3).all(|k| freed.velocities()[k][4] == 0.0));
        // start both again from the same state, one of them just freed
        let mut freed = never.clone();
        freed.set_pinned(4, true).unwrap();
        freed.set_pinned(4, false).unwrap();
        let mut never = never.clone();
        for k in 0..3 {
            never.v[k][4] = 0.0; // pinning zeroed it
        }
        for _ in 0..3 {
            never.step(1e-3).unwrap();
            freed.step(1e-3).unwrap();
        }
        assert_eq!(bits(&freed), bits(&never), "{integrator:?}");
    }
}

/// The blow-up check on a 3×3 sheet, whose last particle (8) falls outside the eight-wide
/// loop: a speed of 1100 m/s along x, y or z alone (above max_speed = 1000 m/s, though
/// twice it is not above 1000²) fails the step in either part, exactly 1000 m/s does not;
/// a particle far out at (2e38, 2e38, 0), finite though the sum of its coordinates is not,
/// is no blow-up.
#[test]
fn the_speed_limit_holds_in_every_lane_and_far_finite_states_pass() {
    for p in [3, 8] {
        for axis in 0..3 {
            let mut c = Cloth::<f32>::grid(3, 3).build().unwrap();
            c.v[axis][p] = 1100.0;
            match c.step(1e-6) {
                Err(SimError::Unstable { reason, .. }) => {
                    assert!(reason.contains("above max_speed"), "{reason}")
                }
                other => panic!("particle {p}, axis {axis}: {other:?}"),
            }
            c.v[axis][p] = 999.0;
            assert!(
                c.step(1e-6).is_ok(),
                "particle {p}, axis {axis} under the limit"
            );
        }
        let mut c = Cloth::<f32>::grid(3, 3).build().unwrap();
        c.x[0][p] = 2e38;
        c.x[1][p] = 2e38;
        assert!(c.check_state().is_ok(), "particle {p} far out");
        // exactly max_speed is not faster than it
        c.v[2][p] = 1000.0;
        assert!(c.check_state().is_ok(), "particle {p} at max_speed");
        c.v[2][p] = 1000.001;
        assert!(c.check_state().is_err(), "particle {p} above max_speed");
    }
}
