use super::*;
use glam::Quat;
use proptest::prelude::*;

fn still() -> PhyxelParams {
    PhyxelParams {
        gravity: Vec3::ZERO,
        damping: 0.0,
        ..PhyxelParams::default()
    }
}

fn block(n: usize, params: PhyxelParams) -> PhyxelBody {
    PhyxelBody::block([n, n, n], 0.1, 1000.0, Vec3::new(-0.2, 0.0, 0.3), params).unwrap()
}

/// Entry by entry within `tol` relative to the larger of 1 and b's largest entry.
fn close(a: &Mat3, b: &Mat3, tol: f32) -> bool {
    let scale = b.to_cols_array().iter().fold(1.0f32, |m, x| m.max(x.abs()));
    a.to_cols_array()
        .iter()
        .zip(b.to_cols_array())
        .all(|(x, y)| (x - y).abs() <= tol * scale)
}

/// The poly6 kernel by hand: at r = 0 it is 315 / (64 π h³), at r = h/2 (3/4)³ of that, zero
/// from h on; and it integrates to 1 over its ball (midpoint rule in r).
#[test]
fn the_kernel_is_poly6() {
    let h = 0.2;
    let w0 = 315.0 / (64.0 * std::f32::consts::PI * h * h * h);
    assert!((kernel(0.0, h) - w0).abs() < 1e-3 * w0);
    assert!((kernel(0.1, h) - w0 * 0.421875).abs() < 1e-3 * w0);
    assert_eq!(kernel(0.2, h), 0.0);
    assert_eq!(kernel(0.3, h), 0.0);
    let n = 2000;
    let dr = h / n as f32;
    let total: f32 = (0..n)
        .map(|k| {
            let r = (k as f32 + 0.5) * dr;
            4.0 * std::f32::consts::PI * r * r * kernel(r, h) * dr
        })
        .sum();
    assert!((total - 1.0).abs() < 1e-4, "∫ w = {total}");
}

/// Hand values: E = 50 kPa, ν = 0.3 give λ = 15 000 / 0.52 = 28 846.15 Pa and
/// μ = 50 000 / 2.6 = 19 230.77 Pa.
#[test]
fn lame_constants_by_hand() {
    let (lambda, mu) = PhyxelParams::default().lame();
    assert!((lambda - 28_846.154).abs() < 0.01, "{lambda}");
    assert!((mu - 19_230.77).abs() < 0.01, "{mu}");
}

/// A uniform stretch by s = 1.1 along x, x = diag(s, 1, 1)·x⁰: MLS reproduces the linear field,
/// so every phyxel has ∇u = diag(0.1, 0, 0), ε = ½ (s² − 1) e_x e_xᵀ = diag(0.105, 0, 0) and, by
/// Hooke with the constants above, σ_xx = (λ + 2μ)·0.105 = 7 067.31 Pa,
/// σ_yy = σ_zz = λ·0.105 = 3 028.85 Pa, no shear; det F = 1.1.
#[test]
fn a_uniform_stretch_gives_the_stress_by_hand() {
    let mut b = block(4, still());
    let s = 1.1;
    b.positions = b
        .rest_positions()
        .iter()
        .map(|p| Vec3::new(p.x * s, p.y, p.z))
        .collect();
    for i in 0..b.positions.len() {
        let x = b.sample(i).unwrap();
        assert!(close(
            &x.displacement_gradient,
            &Mat3::from_diagonal(Vec3::new(0.1, 0.0, 0.0)),
            1e-4
        ));
        assert!(close(
            &x.strain,
            &Mat3::from_diagonal(Vec3::new(0.105, 0.0, 0.0)),
            1e-4
        ));
        let want = Mat3::from_diagonal(Vec3::new(7_067.308, 3_028.846, 3_028.846));
        assert!(close(&x.stress, &want, 1e-4), "{}", x.stress);
        assert!((x.volume_ratio - 1.1).abs() < 1e-5);
    }
}

/// Rigid motions (a turn about a skew axis and a shift) strain nothing and push nothing.
#[test]
fn rigid_motions_give_zero_strain_and_force() {
    let mut b = block(4, still());
    let r = Quat::from_axis_angle(Vec3::new(1.0, 2.0, -0.5).normalize(), 1.2);
    let t = Vec3::new(0.4, -1.0, 2.5);
    b.positions = b.rest_positions().iter().map(|p| r * *p + t).collect();
    for i in 0..b.positions.len() {
        let x = b.sample(i).unwrap();
        assert!(close(&x.strain, &Mat3::ZERO, 1e-5), "{}", x.strain);
        assert!((x.volume_ratio - 1.0).abs() < 1e-5);
    }
    // a force scale: the stretch of the previous test pushes with about E·ε·h² ≈ 50 N
    let largest = b.forces().iter().map(|f| f.length()).fold(0.0, f32::max);
    assert!(largest < 0.05, "rigid motion pushes with {largest} N");
}

/// The forces are minus the energy's gradient: central differences of [`PhyxelBody::energy`]
/// (in f64 from f32 positions) agree with [`PhyxelBody::forces`] for a random deformation;
/// a factor 2 or a sign off would miss by 50 % or more.
#[test]
fn forces_are_the_negative_energy_gradient() {
    let mut b = block(3, still());
    let mut rng = cgar_math::random::SplitMix64::new(7);
    for p in &mut b.positions {
        *p += Vec3::new(
            rng.range_f32(-1.0, 1.0),
            rng.range_f32(-1.0, 1.0),
            rng.range_f32(-1.0, 1.0),
        ) * 0.01;
    }
    let forces = b.forces();
    // one phyxel's force alone is the same sum
    for i in [0, 13, 26] {
        assert!(
            (b.sample(i).unwrap().force - forces[i]).length() < 1e-4 * forces[i].length().max(1.0)
        );
    }
    let h = 1e-4;
    let mut worst = 0.0f32;
    let scale = forces.iter().map(|f| f.length()).fold(0.0, f32::max);
    for i in [0, 4, 13, 26] {
        for axis in 0..3 {
            let mut plus = b.clone();
            plus.positions[i][axis] += h;
            let mut minus = b.clone();
            minus.positions[i][axis] -= h;
            let numeric = -(plus.energy() - minus.energy()) / (2.0 * h as f64);
            worst = worst.max((numeric as f32 - forces[i][axis]).abs());
        }
    }
    assert!(scale > 1.0, "the deformation pushes ({scale} N)");
    assert!(worst < 0.02 * scale, "off by {worst} N of {scale} N");
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 24, rng_seed: proptest::test_runner::RngSeed::Fixed(11), ..ProptestConfig::default() })]
    /// Internal forces sum to zero and exert no torque (the energy is invariant under
    /// translations and rotations), whatever the deformation.
    #[test]
    fn internal_forces_keep_momentum(seed in 0u64..1000, amount in 0.0f32..0.03) {
        let mut b = block(3, still());
        let mut rng = cgar_math::random::SplitMix64::new(seed);
        for p in &mut b.positions {
            *p += Vec3::new(rng.range_f32(-1.0, 1.0), rng.range_f32(-1.0, 1.0), rng.range_f32(-1.0, 1.0)) * amount;
        }
        let forces = b.forces();
        let scale: f32 = forces.iter().map(|f| f.length()).sum::<f32>() + 1.0;
        let total: Vec3 = forces.iter().sum();
        let torque: Vec3 = b.positions.iter().zip(&forces).map(|(x, f)| x.cross(*f)).sum();
        prop_assert!(total.length() < 1e-4 * scale, "Σf = {total}");
        prop_assert!(torque.length() < 1e-4 * scale, "Στ = {torque}");
    }
}

/// Released from a stretch, the block springs back towards its rest shape; the centre of mass
/// stays where it was (no external force) and the run is bit-for-bit repeatable.
#[test]
fn a_stretched_block_springs_back() {
    let params = PhyxelParams {
        damping: 5.0,
        ..still()
    };
    let run = || {
        let mut b = block(4, params);
        b.positions = b
            .rest_positions()
            .iter()
            .map(|p| Vec3::new(p.x * 1.2, p.y, p.z))
            .collect();
        let dt = b.stable_dt();
        let steps = (0.5 / dt) as usize;
        for _ in 0..steps {
            b.step(dt).unwrap();
        }
        b
    };
    let b = run();
    let com = |p: &[Vec3]| p.iter().sum::<Vec3>() / p.len() as f32;
    let stretched: Vec<Vec3> = b
        .rest_positions()
        .iter()
        .map(|p| Vec3::new(p.x * 1.2, p.y, p.z))
        .collect();
    assert!((com(&b.positions) - com(&stretched)).length() < 1e-4);
    // the x extent went back from 0.36 m to within 2 % of its rest 0.3 m
    let (lo, hi) = b
        .positions
        .iter()
        .fold((f32::MAX, f32::MIN), |(lo, hi), p| {
            (lo.min(p.x), hi.max(p.x))
        });
    assert!(((hi - lo) - 0.3).abs() < 0.006, "extent {}", hi - lo);
    let bits = |b: &PhyxelBody| {
        b.positions
            .iter()
            .flat_map(|v| v.to_array())
            .map(f32::to_bits)
            .collect::<Vec<_>>()
    };
    assert_eq!(bits(&b), bits(&run()));
}

/// With plasticity the same stretch, held for a while, leaves a permanent set: released, the
/// block stays longer than its rest length; without it, it does not.
#[test]
fn plasticity_leaves_a_permanent_set() {
    let extent = |plasticity| {
        let mut b = block(
            3,
            PhyxelParams {
                damping: 5.0,
                plasticity,
                ..still()
            },
        );
        let dt = b.stable_dt();
        let stretched: Vec<Vec3> = b
            .rest_positions()
            .iter()
            .map(|p| Vec3::new(p.x * 1.3, p.y, p.z))
            .collect();
        // hold the stretch for 0.2 s (positions reset each step), then let go for 2.5 s
        for _ in 0..(0.2 / dt) as usize {
            b.positions.clone_from(&stretched);
            b.velocities.fill(Vec3::ZERO);
            b.step(dt).unwrap();
        }
        for _ in 0..(2.5 / dt) as usize {
            b.step(dt).unwrap();
        }
        let (lo, hi) = b
            .positions
            .iter()
            .fold((f32::MAX, f32::MIN), |(lo, hi), p| {
                (lo.min(p.x), hi.max(p.x))
            });
        (hi - lo, b.sample(13).unwrap().plastic_strain)
    };
    let (elastic, none) = extent(None);
    let (plastic, set) = extent(Some(Plasticity::default()));
    assert_eq!(none, Mat3::ZERO);
    assert!((elastic - 0.2).abs() < 0.002, "elastic extent {elastic}");
    assert!(plastic > 0.21, "plastic extent {plastic}");
    assert!(set.x_axis.x > 0.01, "plastic strain {set}");
}

/// Dropped from 0.2 m it lands, bounces and comes to rest on the ground within 3 s (the
/// default damping, 2/s), sagging a little under its own weight.
#[test]
fn dropped_on_the_ground_it_comes_to_rest() {
    let params = PhyxelParams {
        ground: Some(0.0),
        ..PhyxelParams::default()
    };
    let mut b =
        PhyxelBody::block([4, 4, 4], 0.05, 1000.0, Vec3::new(0.0, 0.2, 0.0), params).unwrap();
    let dt = b.stable_dt();
    for _ in 0..(3.0 / dt) as usize {
        b.step(dt).unwrap();
    }
    assert!(b.positions.iter().all(|p| p.y >= 0.0));
    let low = b.positions.iter().map(|p| p.y).fold(f32::MAX, f32::min);
    assert!(low < 1e-3, "lowest phyxel at {low} m");
    let speed = b.velocities.iter().map(|v| v.length()).fold(0.0, f32::max);
    assert!(speed < 0.05, "still moving at {speed} m/s");
    let top = b.positions.iter().map(|p| p.y).fold(f32::MIN, f32::max);
    assert!(top > 0.12, "collapsed to {top} m (rest height 0.15 m)");
}

/// Bad input: a flat sheet, too few phyxels, a bad radius or ν, non-finite values, a step past
/// the stability bound — each an error naming it; a failed step leaves the state as it was.
#[test]
fn bad_input_is_an_error() {
    let flat: Vec<Vec3> = (0..9)
        .map(|k| Vec3::new((k % 3) as f32, 0.0, (k / 3) as f32) * 0.1)
        .collect();
    assert!(matches!(
        PhyxelBody::new(flat, vec![1.0; 9], 0.25, still()),
        Err(SimError::InvalidParameter {
            name: "phyxel neighbourhood",
            ..
        })
    ));
    let err = |r: Result<PhyxelBody>| match r {
        Err(SimError::InvalidParameter { name, .. }) => name,
        other => panic!("{other:?}"),
    };
    let with = |p: PhyxelParams| PhyxelBody::block([2, 2, 2], 0.1, 1000.0, Vec3::ZERO, p);
    assert_eq!(
        err(PhyxelBody::block([1, 3, 3], 0.1, 1.0, Vec3::ZERO, still())),
        "phyxels per axis"
    );
    assert_eq!(
        err(PhyxelBody::block(
            [2, 2, 2],
            f32::NAN,
            1.0,
            Vec3::ZERO,
            still()
        )),
        "spacing"
    );
    assert_eq!(
        err(with(PhyxelParams {
            poisson_ratio: 0.5,
            ..still()
        })),
        "poisson_ratio"
    );
    assert_eq!(
        err(with(PhyxelParams {
            young_modulus: f32::INFINITY,
            ..still()
        })),
        "young_modulus"
    );
    assert_eq!(
        err(with(PhyxelParams {
            gravity: Vec3::NAN,
            ..still()
        })),
        "gravity"
    );
    let mut b = with(still()).unwrap();
    let dt = b.stable_dt();
    assert!(dt > 0.0 && dt.is_finite());
    let before = b.positions.clone();
    assert_eq!(err(b.step(dt * 1.5).map(|_| b.clone())), "dt");
    assert!(b.step(f32::NAN).is_err());
    b.positions[3].y = f32::NAN;
    assert!(matches!(b.step(dt), Err(SimError::Unstable { .. })));
    b.positions[3] = before[3];
    assert_eq!(b.positions, before);
    assert!(b.sample(8).is_err());
}

/// The stability bound is a real bound with a margin: a stretched block stepped at 1× it stays
/// bounded, at 3× it blows up (measured: between 2.2× and 2.4×). The step refuses such steps,
/// so the body is driven through its own force pass here, undamped.
#[test]
fn steps_past_the_bound_blow_up() {
    let run = |factor: f32| {
        let mut b = block(4, still());
        b.positions = b
            .rest_positions()
            .iter()
            .map(|p| Vec3::new(p.x * 1.1, p.y, p.z))
            .collect();
        let dt = b.stable_dt() * factor;
        for _ in 0..2000 {
            let f = b.forces();
            for i in 0..b.positions.len() {
                let a = f[i] / b.masses()[i];
                b.velocities[i] += a * dt;
                let v = b.velocities[i];
                b.positions[i] += v * dt;
            }
        }
        b.positions
            .iter()
            .zip(b.rest_positions())
            .map(|(p, r)| (*p - *r).length())
            .map(|d| if d.is_finite() { d } else { f32::INFINITY })
            .fold(0.0, f32::max)
    };
    let at_bound = run(1.0);
    assert!(at_bound < 0.1, "at the bound it moved {at_bound} m");
    let past = run(3.0);
    assert!(
        past == f32::INFINITY,
        "at 3× the bound it stayed within {past} m"
    );
}

/// A 2×2×2 block by hand: spacing s = 0.1 m from the corner (1, 2, 3), z fastest; each phyxel
/// weighs 1000 · s³ = 1 kg; with h = 2s every phyxel sees the other seven, at s (three), s√2
/// (three) and s√3 (one), so ρ = m (w(0) + 3 w(s) + 3 w(s√2) + w(s√3)) for all, and the
/// stable step is 0.4 s / √((λ + 2μ + k_v) / ρ) (the kernel and the Lamé constants written out
/// here in f64 from their formulas).
#[test]
fn a_small_block_and_its_stable_step_by_hand() {
    let params = PhyxelParams {
        young_modulus: 2.0e4,
        poisson_ratio: 0.25,
        volume_stiffness: 3.0e3,
        ..still()
    };
    let corner = Vec3::new(1.0, 2.0, 3.0);
    let body = PhyxelBody::block([2, 2, 2], 0.1, 1000.0, corner, params).unwrap();
    for (i, p) in body.rest_positions().iter().enumerate() {
        let want = corner + Vec3::new((i / 4) as f32, ((i / 2) % 2) as f32, (i % 2) as f32) * 0.1;
        assert!((*p - want).length() < 1e-6, "{i}: {p} vs {want}");
    }
    assert!(body.masses().iter().all(|m| (m - 1.0).abs() < 1e-5));
    let (s, h) = (0.1_f64, 0.2_f64);
    let w = |r: f64| 315.0 / (64.0 * std::f64::consts::PI * h.powi(9)) * (h * h - r * r).powi(3);
    let rho = w(0.0) + 3.0 * w(s) + 3.0 * w(s * 2f64.sqrt()) + w(s * 3f64.sqrt());
    let (e, nu, kv) = (2.0e4, 0.25, 3.0e3);
    let lambda = e * nu / ((1.0 + nu) * (1.0 - 2.0 * nu));
    let mu = e / (2.0 * (1.0 + nu));
    let want = 0.4 * s / ((lambda + 2.0 * mu + kv) / rho).sqrt();
    let got = body.stable_dt() as f64;
    assert!((got - want).abs() < 1e-5 * want, "{got} vs {want}");
    // each phyxel's rest volume is m / ρ
    let v = body.sample(3).unwrap().volume as f64;
    assert!((v - 1.0 / rho).abs() < 1e-5 / rho, "{v}");
    // the step may exceed the bound by its rounding slack of 1e-6, not by one f32 more
    let longest = body.stable_dt() * (1.0 + 1e-6);
    assert!(body.clone().step(longest).is_ok());
    assert!(matches!(
        body.clone().step(longest.next_up()),
        Err(SimError::InvalidParameter { name: "dt", .. })
    ));
}

/// Each successful step adds its dt to the clock (kept in f64), which a blow-up reports; a
/// failed step leaves it.
#[test]
fn the_clock_counts_the_steps() {
    let mut body = block(2, still());
    let dt = body.stable_dt();
    for _ in 0..3 {
        body.step(dt).unwrap();
    }
    let want = 3.0 * dt as f64;
    assert!((body.time() - want).abs() < 1e-15, "{}", body.time());
    body.positions[0] = Vec3::NAN;
    match body.step(dt) {
        Err(SimError::Unstable { time, .. }) => assert!((time - want).abs() < 1e-15),
        other => panic!("{other:?}"),
    }
    assert!((body.time() - want).abs() < 1e-15);
}

/// The energy is Σᵢ vᵢ (½ (ε − ε_p) : σ + ½ k_v (det F − 1)²) summed here from each phyxel's
/// sample (its strain, plastic strain, stress, volume ratio and volume), also after plastic
/// flow has set in; the volume ratios are the samples' too, and a uniform stretch of 1.2
/// along x (which MLS reproduces exactly) gives det F = 1.2 everywhere.
#[test]
fn energy_and_volume_ratios_agree_with_the_samples() {
    let params = PhyxelParams {
        // a fast creep, so that ε_p is a sizeable part of ε within the 30 steps
        plasticity: Some(Plasticity {
            creep: 100.0,
            ..Plasticity::default()
        }),
        ..still()
    };
    let mut b = block(3, params);
    b.positions = b
        .rest_positions()
        .iter()
        .map(|p| Vec3::new(p.x * 1.2, p.y, p.z))
        .collect();
    assert!(b.volume_ratios().iter().all(|d| (d - 1.2).abs() < 1e-4));
    let by_samples = |b: &PhyxelBody| -> f64 {
        (0..b.positions.len())
            .map(|i| {
                let s = b.sample(i).unwrap();
                let e = s.strain - s.plastic_strain;
                let contraction: f32 = (0..3).map(|c| e.col(c).dot(s.stress.col(c))).sum();
                let volume = b.params.volume_stiffness * (s.volume_ratio - 1.0).powi(2);
                s.volume as f64 * 0.5 * (contraction as f64 + volume as f64)
            })
            .sum()
    };
    let dt = b.stable_dt();
    for step in 0..30 {
        let (got, want) = (b.energy(), by_samples(&b));
        assert!(
            (got - want).abs() <= 1e-6 * want.abs(),
            "{step}: {got} vs {want}"
        );
        let ratios = b.volume_ratios();
        assert_eq!(ratios.len(), b.positions.len());
        for (i, d) in ratios.iter().enumerate() {
            assert_eq!(*d, b.sample(i).unwrap().volume_ratio);
        }
        b.step(dt).unwrap();
    }
    // plastic flow did set in, so the first assertion saw ε_p ≠ 0
    let s = b.sample(13).unwrap();
    assert!(
        s.plastic_strain.x_axis.x.abs() > 0.1 * s.strain.x_axis.x.abs(),
        "{s:?}"
    );
}

/// [MKN⁺04] §5 by hand on a uniform stretch of 1.2 along x (ε ≈ diag(0.22, 0, 0) at every
/// phyxel): one flow of Δt = 0.01 s at c_creep = 5/s moves ε_p by Δt c_creep (ε − ε_p) = 0.05 ε,
/// a second by 0.05 (ε − ε_p); a plastic strain above c_max is scaled back to norm c_max; and
/// nothing flows while ‖ε − ε_p‖ (Frobenius) is at most c_yield, the boundary included.
#[test]
fn plastic_flow_by_hand() {
    let mut b = block(3, still());
    b.positions = b
        .rest_positions()
        .iter()
        .map(|p| Vec3::new(p.x * 1.2, p.y, p.z))
        .collect();
    let eps: Vec<Mat3> = (0..b.positions.len())
        .map(|i| b.sample(i).unwrap().strain)
        .collect();
    assert!((eps[13].x_axis.x - 0.22).abs() < 1e-5 && eps[13].y_axis.y.abs() < 1e-5);
    let norm = |m: &Mat3| m.to_cols_array().iter().map(|x| x * x).sum::<f32>().sqrt();
    let flow = |b: &mut PhyxelBody, yield_strain: f32, max_strain: f32| {
        let p = Plasticity {
            yield_strain,
            creep: 5.0,
            max_strain,
        };
        b.flow(p, 0.01);
    };
    let plastic = |b: &PhyxelBody, i: usize| b.sample(i).unwrap().plastic_strain;
    let near = |a: Mat3, w: Mat3| close(&a, &w, 1e-6);
    // two flows: 0.05 ε, then 0.05 ε + 0.05 (ε − 0.05 ε)
    let mut two = b.clone();
    flow(&mut two, 0.05, 0.5);
    for (i, e) in eps.iter().enumerate() {
        assert!(near(plastic(&two, i), *e * 0.05), "{i}");
    }
    flow(&mut two, 0.05, 0.5);
    for (i, e) in eps.iter().enumerate() {
        assert!(near(plastic(&two, i), *e * (0.05 + 0.05 * 0.95)), "{i}");
    }
    // clamped to the largest plastic strain: 0.05 ε has norm 0.011 > 0.005
    let mut capped = b.clone();
    flow(&mut capped, 0.05, 0.005);
    for (i, e) in eps.iter().enumerate() {
        let want = *e * 0.05 * (0.005 / norm(&(*e * 0.05)));
        assert!(near(plastic(&capped, i), want), "{i}");
        assert!((norm(&plastic(&capped, i)) - 0.005).abs() < 1e-7);
    }
    // below the yield (0.3 > 0.22) and exactly at it: no flow
    let mut below = b.clone();
    flow(&mut below, 0.3, 0.5);
    assert!((0..eps.len()).all(|i| plastic(&below, i) == Mat3::ZERO));
    let mut at = b.clone();
    let p = Plasticity {
        yield_strain: norm(&eps[13]),
        creep: 5.0,
        max_strain: 0.5,
    };
    at.flow(p, 0.01);
    assert_eq!(plastic(&at, 13), Mat3::ZERO);
}
