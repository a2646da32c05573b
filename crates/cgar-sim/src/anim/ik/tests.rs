use super::*;
use cgar_math::random::SplitMix64;

/// The angles of an angle solver's answer.
fn angles(r: &IkSolution) -> &[f64] {
    r.angles
        .as_deref()
        .expect("an angle solver's answer has angles")
}

fn ccd_p(stop: IkStop) -> CcdParams {
    CcdParams {
        stop,
        ..CcdParams::default()
    }
}

fn dls_p(damping: f64, stop: IkStop) -> DampedLeastSquaresParams {
    DampedLeastSquaresParams { damping, stop }
}

fn fabrik_p(stop: IkStop) -> FabrikParams {
    FabrikParams {
        stop,
        ..FabrikParams::default()
    }
}

fn planar_two_bone() -> Chain {
    Chain::new(&[(1.0, DVec3::Z), (0.8, DVec3::Z)]).unwrap()
}

/// The closed form of the planar two-bone chain: the elbow angle from the law of cosines.
fn closed_form(x: f64, y: f64) -> (f64, f64) {
    let (l1, l2) = (1.0, 0.8);
    let c = (x * x + y * y - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
    let beta = c.clamp(-1.0, 1.0).acos();
    let alpha = y.atan2(x) - (l2 * beta.sin()).atan2(l1 + l2 * beta.cos());
    (alpha, beta)
}

fn wrap(a: f64) -> f64 {
    (a + core::f64::consts::PI).rem_euclid(core::f64::consts::TAU) - core::f64::consts::PI
}

#[test]
fn two_bone_solvers_match_the_closed_form() {
    let chain = planar_two_bone();
    let target = DVec3::new(1.2, 0.7, 0.0);
    let (alpha, beta) = closed_form(target.x, target.y);
    let start = [0.1, 0.3]; // on the elbow-positive side, where the closed form's branch is
    let p = IkStop::default();
    let results = [
        gradient_descent(&chain, target, &start, &GradientDescentParams::default()).unwrap(),
        ccd(&chain, target, &start, &ccd_p(p)).unwrap(),
        damped_least_squares(&chain, target, &start, &dls_p(0.1, p)).unwrap(),
    ];
    for r in &results {
        assert!(r.reached, "{r:?}");
        assert!(
            (wrap(angles(r)[0] - alpha)).abs() < 1e-4 && (wrap(angles(r)[1] - beta)).abs() < 1e-4,
            "{r:?} vs ({alpha}, {beta})"
        );
    }
    let f = fabrik(&chain, target, &start, &fabrik_p(p)).unwrap();
    assert!(f.reached);
    // the elbow of the planar solution
    let elbow = DVec3::new(alpha.cos(), alpha.sin(), 0.0);
    let mirrored = DVec3::new(
        (alpha + 2.0 * (beta.sin() * 0.8).atan2(1.0 + 0.8 * beta.cos())).cos(),
        (alpha + 2.0 * (beta.sin() * 0.8).atan2(1.0 + 0.8 * beta.cos())).sin(),
        0.0,
    );
    assert!((f.joints[1] - elbow).length() < 1e-4 || (f.joints[1] - mirrored).length() < 1e-4);
}

#[test]
fn a_thousand_reachable_targets_on_a_six_link_chain() {
    let chain = Chain::uniform(6, ChainAxes::Spatial).unwrap();
    let tol = 1e-4 * chain.reach();
    let p = IkStop {
        tolerance: tol * 0.1,
        max_iterations: 500,
        ..IkStop::default()
    };
    let mut rng = SplitMix64::new(42);
    let zero = vec![0.0; 6];
    for i in 0..1000 {
        let angles: Vec<f64> = (0..6).map(|_| rng.range_f64(-1.0, 1.0)).collect();
        let target = chain.forward(&angles).unwrap().end();
        let d = damped_least_squares(&chain, target, &zero, &dls_p(0.05, p)).unwrap();
        assert!(d.residual <= tol, "DLS target {i}: residual {}", d.residual);
        let f = fabrik(
            &chain,
            target,
            &zero,
            &fabrik_p(IkStop {
                max_iterations: 5000,
                ..p
            }),
        )
        .unwrap();
        assert!(
            f.residual <= tol,
            "FABRIK target {i}: residual {}",
            f.residual
        );
    }
}

#[test]
fn two_link_fabrik_closed_form_is_the_iterations_limit() {
    // a base away from the origin and a first link of length ≠ 1, so that neither b nor d₀²
    // can drop out of the closed form unseen
    let mut chain = Chain::new(&[(1.3, DVec3::Z), (0.7, DVec3::Y)]).unwrap();
    chain.base = DVec3::new(0.5, -1.0, 2.0);
    let start = [0.4, -0.6];
    let mut rng = SplitMix64::new(12345);
    let mut next = || rng.range_f64(-1.0, 1.0);
    let mut compared = 0;
    for _ in 0..200 {
        let target = chain.forward(&[next() * 2.0, next() * 1.5]).unwrap().end();
        let fast = fabrik(&chain, target, &start, &fabrik_p(IkStop::default())).unwrap();
        // the plain iteration from the same start, run to a tight tolerance
        let d = [1.3, 0.7];
        let mut p = chain.forward(&start).unwrap().joints;
        for _ in 0..200_000 {
            p[2] = target;
            p[1] = p[2] + (p[1] - p[2]).normalize() * d[1];
            p[0] = chain.base;
            p[1] = p[0] + (p[1] - p[0]).normalize() * d[0];
            p[2] = p[1] + (p[2] - p[1]).normalize() * d[1];
            if (p[2] - target).length() < 1e-13 {
                break;
            }
        }
        if (p[2] - target).length() < 1e-10 {
            assert!(
                (fast.joints[1] - p[1]).length() < 1e-6,
                "{:?} vs {:?}",
                fast.joints[1],
                p[1]
            );
            compared += 1;
        }
        assert!(fast.reached && fast.residual < 1e-9);
    }
    // near-straight targets converge too slowly to 1e-10 to compare; most do
    assert!(compared >= 150, "only {compared} iterations converged");
}

#[test]
fn unreachable_targets_return_the_closest_reach() {
    let chain = planar_two_bone();
    let target = DVec3::new(5.0, 0.0, 0.0);
    let p = IkStop::default();
    for r in [
        ccd(&chain, target, &[0.3, 0.3], &ccd_p(p)).unwrap(),
        damped_least_squares(&chain, target, &[0.3, 0.3], &dls_p(0.1, p)).unwrap(),
        gradient_descent(
            &chain,
            target,
            &[0.3, 0.3],
            &GradientDescentParams::default(),
        )
        .unwrap(),
    ] {
        assert!(!r.reached);
        assert!((r.residual - 3.2).abs() < 1e-3, "{r:?}");
        assert!(r.iterations <= 100_000);
    }
    let f = fabrik(&chain, target, &[0.3, 0.3], &fabrik_p(p)).unwrap();
    assert!((f.residual - 3.2).abs() < 1e-9);
}

#[test]
fn joint_limits_are_respected() {
    let mut chain = planar_two_bone();
    chain.links[1].limits = vec![(0.0, 0.5)];
    let target = DVec3::new(0.5, 1.0, 0.0); // needs a sharper elbow than 0.5 rad
    let r =
        damped_least_squares(&chain, target, &[0.0, 0.0], &dls_p(0.1, IkStop::default())).unwrap();
    assert!(angles(&r)[1] <= 0.5 + 1e-12 && angles(&r)[1] >= 0.0);
    let r = ccd(&chain, target, &[0.0, 0.0], &ccd_p(IkStop::default())).unwrap();
    assert!(angles(&r)[1] <= 0.5 + 1e-12);
}

#[test]
fn bad_input() {
    let chain = planar_two_bone();
    assert!(ccd(&chain, DVec3::NAN, &[0.0, 0.0], &ccd_p(IkStop::default())).is_err());
    assert!(ccd(&chain, DVec3::X, &[0.0], &ccd_p(IkStop::default())).is_err());
    assert!(
        damped_least_squares(
            &chain,
            DVec3::X,
            &[0.0, 0.0],
            &dls_p(0.0, IkStop::default())
        )
        .is_err()
    );
    assert!(Chain::new(&[(0.0, DVec3::Z)]).is_err());
    assert!(Chain::new(&[(1.0, DVec3::ZERO)]).is_err());
}

#[test]
fn a_probe_is_the_tail_turned_about_the_joint_axis() {
    // the identity gradient_descent's forward differences rest on
    let chain = Chain::uniform(6, ChainAxes::Spatial).unwrap();
    let mut rng = SplitMix64::new(5);
    for _ in 0..50 {
        let angles: Vec<f64> = (0..6).map(|_| rng.range_f64(-1.0, 1.0)).collect();
        let mut axes = vec![(DVec3::ZERO, DVec3::ZERO); chain.dof()];
        let flat = Flat::new(&chain);
        let end = flat.axes_into(&angles, &mut axes);
        for (k, (p, a)) in axes.iter().enumerate() {
            let h = 0.3 * rng.range_f64(-1.0, 1.0);
            let mut probe = angles.clone();
            probe[k] += h;
            let turned = *p + glam::DQuat::from_axis_angle(*a, h) * (end - *p);
            assert!((turned - flat.end(&probe)).length() < 1e-14);
        }
    }
}

#[test]
fn barzilai_borwein_steps_reach_the_targets_in_far_fewer_iterations() {
    for n in [2usize, 6, 20] {
        let chain = Chain::uniform(n, ChainAxes::Spatial).unwrap();
        let mut rng = SplitMix64::new(11 + n as u64);
        let zero = vec![0.0; n];
        let (mut fixed_it, mut bb_it, mut reached) = (0, 0, 0);
        for _ in 0..32 {
            let a: Vec<f64> = (0..n).map(|_| rng.range_f64(-1.0, 1.0)).collect();
            let target = chain.forward(&a).unwrap().end();
            let params = GradientDescentParams {
                step_rule: StepRule::BarzilaiBorwein,
                ..Default::default()
            };
            let bb = gradient_descent(&chain, target, &zero, &params).unwrap();
            bb_it += bb.iterations;
            if bb.reached {
                reached += 1;
            } else {
                // a descent method may end in a stationary point of ε that is not the target:
                // then the gradient vanishes there (no step of any size helps)
                let e = |d: &[f64]| (Flat::new(&chain).end(d) - target).length_squared();
                for k in 0..n {
                    let mut p = angles(&bb).to_vec();
                    p[k] += 1e-6;
                    assert!(
                        (e(&p) - e(angles(&bb))).abs() < 1e-9,
                        "{n} links: not stationary"
                    );
                }
            }
            if n == 2 {
                let fixed =
                    gradient_descent(&chain, target, &zero, &GradientDescentParams::default())
                        .unwrap();
                assert!(fixed.reached && bb.reached);
                fixed_it += fixed.iterations;
            }
        }
        assert!(reached >= 29, "{n} links: {reached} of 32 reached");
        assert!(
            bb_it < 32 * 100,
            "{n} links: {bb_it} iterations for 32 solves"
        );
        if n == 2 {
            assert!(bb_it * 4 < fixed_it, "BB {bb_it} vs fixed {fixed_it}");
        }
    }
}

#[test]
fn the_column_kinematics_equal_the_quaternion_product() {
    // principal axes (the fast turns) and general ones, offsets along x and skewed
    let mut rng = SplitMix64::new(3);
    let skew = DVec3::new(0.3, -0.5, 0.8).normalize();
    let mut chain = Chain::new(&[
        (0.5, DVec3::Z),
        (0.4, DVec3::Y),
        (0.3, skew),
        (0.2, DVec3::X),
        (0.6, -DVec3::Y),
    ])
    .unwrap();
    chain.base = DVec3::new(0.1, 0.2, -0.3);
    chain.links[1].offset = DVec3::new(0.1, 0.2, 0.3);
    chain.links[2].offset = DVec3::new(0.0, 0.25, 0.0);
    chain.links[4].offset = DVec3::new(0.0, 0.0, -0.6);
    chain.links[3].axes.push(DVec3::Z);
    chain.links[3].limits.push((-3.0, 3.0));
    for _ in 0..100 {
        let angles: Vec<f64> = (0..chain.dof())
            .map(|_| 3.0 * rng.range_f64(-1.0, 1.0))
            .collect();
        let state = chain.forward(&angles).unwrap();
        let mut axes = vec![(DVec3::ZERO, DVec3::ZERO); chain.dof()];
        let flat = Flat::new(&chain);
        let end = flat.axes_into(&angles, &mut axes);
        assert!((end - state.end()).length() < 1e-13);
        assert!((flat.end(&angles) - state.end()).length() < 1e-13);
        for ((p, a), (q, b)) in axes.iter().zip(&state.axes) {
            assert!((*p - *q).length() < 1e-13 && (*a - *b).length() < 1e-13);
        }
    }
}

#[test]
fn anderson_accelerated_fabrik_reaches_the_same_targets_in_fewer_passes() {
    for n in [6usize, 20] {
        let chain = Chain::uniform(n, ChainAxes::Spatial).unwrap();
        let lengths: Vec<f64> = chain.links.iter().map(|l| l.offset.length()).collect();
        let mut rng = SplitMix64::new(7 + n as u64);
        let zero = vec![0.0; n];
        let p = IkStop {
            max_iterations: 5000,
            ..IkStop::default()
        };
        let (mut plain_it, mut fast_it) = (0, 0);
        for _ in 0..64 {
            let a: Vec<f64> = (0..n).map(|_| rng.range_f64(-1.0, 1.0)).collect();
            let t = chain.forward(&a).unwrap().end();
            let with = |acceleration| FabrikParams {
                acceleration,
                stop: p,
            };
            let plain = fabrik(&chain, t, &zero, &with(Acceleration::Plain)).unwrap();
            let fast = fabrik(&chain, t, &zero, &with(Acceleration::Anderson)).unwrap();
            assert!(
                plain.reached && fast.reached,
                "{n}: {} {}",
                plain.residual,
                fast.residual
            );
            // still a FABRIK pass's output: the base in place, every link its length
            assert_eq!(fast.joints[0], chain.base);
            for (w, len) in fast.joints.windows(2).zip(&lengths) {
                assert!(((w[1] - w[0]).length() - len).abs() < 1e-12);
            }
            plain_it += plain.iterations;
            fast_it += fast.iterations;
        }
        assert!(
            fast_it * 3 < plain_it,
            "{n} links: {fast_it} vs {plain_it} passes"
        );
    }
}

#[test]
fn anderson_accelerated_ccd_reaches_at_least_as_many_targets_in_fewer_sweeps() {
    for n in [6usize, 20] {
        let chain = Chain::uniform(n, ChainAxes::Spatial).unwrap();
        let mut rng = SplitMix64::new(7 + n as u64);
        let zero = vec![0.0; n];
        let (mut plain_it, mut fast_it, mut plain_ok, mut fast_ok) = (0, 0, 0, 0);
        for _ in 0..64 {
            let a: Vec<f64> = (0..n).map(|_| rng.range_f64(-1.0, 1.0)).collect();
            let t = chain.forward(&a).unwrap().end();
            let with = |acceleration| CcdParams {
                acceleration,
                ..CcdParams::default()
            };
            let plain = ccd(&chain, t, &zero, &with(Acceleration::Plain)).unwrap();
            let fast = ccd(&chain, t, &zero, &with(Acceleration::Anderson)).unwrap();
            plain_it += plain.iterations;
            fast_it += fast.iterations;
            plain_ok += plain.reached as usize;
            fast_ok += fast.reached as usize;
            // the reported end is the forward kinematics of the reported angles
            let end = chain.forward(angles(&fast)).unwrap().end();
            assert!((end - fast.end).length() < 1e-12);
        }
        assert!(
            fast_ok >= plain_ok,
            "{n} links: {fast_ok} vs {plain_ok} reached"
        );
        assert!(
            fast_it * 3 < plain_it,
            "{n} links: {fast_it} vs {plain_it} sweeps"
        );
    }
}

#[test]
fn capped_ccd_turns_escape_the_local_minima_of_full_turns() {
    // From the straight 6-link chain (axes z, y, x), the paper's full turns fold the outer
    // links onto the target and leave a good share of targets in local minima far away;
    // turns capped at 0.5 rad per sweep (the default) avoid them.
    let n = 6;
    let chain = Chain::uniform(n, ChainAxes::Spatial).unwrap();
    let mut rng = SplitMix64::new(2024);
    let zero = vec![0.0; n];
    let p = IkStop::default();
    let full = CcdParams {
        max_turn: f64::INFINITY,
        ..CcdParams::default()
    };
    let (mut full_ok, mut full_far, mut capped_ok, mut capped_far) = (0, 0, 0, 0);
    let count = 300;
    for _ in 0..count {
        let a: Vec<f64> = (0..n).map(|_| rng.range_f64(-1.0, 1.0)).collect();
        let t = chain.forward(&a).unwrap().end();
        let r = ccd(&chain, t, &zero, &full).unwrap();
        full_ok += r.reached as usize;
        full_far += (r.residual > 0.05 && r.iterations < p.max_iterations) as usize;
        let r = ccd(&chain, t, &zero, &ccd_p(p)).unwrap();
        capped_ok += r.reached as usize;
        capped_far += (r.residual > 0.05 && r.iterations < p.max_iterations) as usize;
    }
    assert!(
        full_far * 10 > count,
        "full turns stuck far away: {full_far} of {count}"
    );
    assert!(full_ok + full_far <= count);
    // none ends in a far local minimum; CCD still crawls at the workspace's border (a nearly
    // straight chain), where a rare target runs out of sweeps short of 1e-6 m
    assert_eq!(
        capped_far, 0,
        "capped turns stuck far away: {capped_far} of {count}"
    );
    assert!(
        capped_ok * 100 >= count * 99,
        "capped turns reached {capped_ok} of {count}"
    );
}

#[test]
fn ccd_turns_each_joint_by_at_most_max_turn_per_sweep() {
    let chain = Chain::uniform(6, ChainAxes::Spatial).unwrap();
    let target = DVec3::new(-0.2, 0.3, 0.1);
    let zero = [0.0; 6];
    let one = IkStop {
        max_iterations: 1,
        ..IkStop::default()
    };
    for max_turn in [0.1, 0.5, 2.0] {
        let cp = CcdParams {
            max_turn,
            acceleration: Acceleration::Plain,
            stop: one,
        };
        let r = ccd(&chain, target, &zero, &cp).unwrap();
        assert_eq!(r.iterations, 1);
        assert!(
            angles(&r).iter().all(|a| a.abs() <= max_turn + 1e-15),
            "{:?}",
            r.angles
        );
        assert!(angles(&r).iter().any(|a| a.abs() > 0.0));
    }
    for bad in [0.0, -1.0, f64::NAN] {
        let cp = CcdParams {
            max_turn: bad,
            stop: one,
            ..CcdParams::default()
        };
        assert!(ccd(&chain, target, &zero, &cp).is_err(), "{bad}");
    }
}

#[test]
fn the_stable_step_bounds_the_jacobian_in_every_configuration() {
    let two = Chain::uniform(2, ChainAxes::Spatial).unwrap();
    assert!((GradientDescentParams::stable_step(&two) - 0.8).abs() < 1e-12);
    let mut rng = SplitMix64::new(11);
    for chain in [
        Chain::uniform(6, ChainAxes::Spatial).unwrap(),
        Chain::uniform(6, ChainAxes::Planar).unwrap(),
        Chain::uniform(20, ChainAxes::Spatial).unwrap(),
    ] {
        let bound = 1.0 / GradientDescentParams::stable_step(&chain);
        let flat = Flat::new(&chain);
        let mut axes = vec![(DVec3::ZERO, DVec3::ZERO); chain.dof()];
        for _ in 0..200 {
            let angles: Vec<f64> = (0..chain.dof())
                .map(|_| 3.0 * rng.range_f64(-1.0, 1.0))
                .collect();
            let end = flat.axes_into(&angles, &mut axes);
            // tr(JᵀJ) = Σ |aₖ × (f − pₖ)|² ≥ λ_max
            let trace: f64 = axes
                .iter()
                .map(|(p, a)| a.cross(end - *p).length_squared())
                .sum();
            assert!(trace <= bound * (1.0 + 1e-12), "{trace} > {bound}");
        }
        // attained by the straight planar chain (all columns parallel: λ_max = trace)
        if chain.links.iter().all(|l| l.axes == [DVec3::Z]) {
            let end = flat.axes_into(&vec![0.0; chain.dof()], &mut axes);
            let trace: f64 = axes
                .iter()
                .map(|(p, a)| a.cross(end - *p).length_squared())
                .sum();
            assert!((trace - bound).abs() < 1e-12 * bound);
        }
    }
    // the fixed step at this s: ~10x fewer iterations than the default s = 0.1, all reached
    let zero = [0.0; 2];
    let (mut fast, mut slow) = (0, 0);
    for _ in 0..32 {
        let t = two
            .forward(&[rng.range_f64(-1.0, 1.0), rng.range_f64(-1.0, 1.0)])
            .unwrap()
            .end();
        let stable = GradientDescentParams {
            step: GradientDescentParams::stable_step(&two),
            ..GradientDescentParams::default()
        };
        let r = gradient_descent(&two, t, &zero, &stable).unwrap();
        assert!(r.reached, "{}", r.residual);
        fast += r.iterations;
        slow += gradient_descent(&two, t, &zero, &GradientDescentParams::default())
            .unwrap()
            .iterations;
    }
    assert!(fast * 5 < slow, "{fast} vs {slow} iterations");
}

#[test]
fn every_solver_reports_the_forward_kinematics_of_its_angles() {
    let chain = Chain::uniform(6, ChainAxes::Spatial).unwrap();
    let flat = Flat::new(&chain);
    let mut rng = SplitMix64::new(21);
    let zero = [0.0; 6];
    let bb = GradientDescentParams {
        step_rule: StepRule::BarzilaiBorwein,
        ..GradientDescentParams::default()
    };
    for _ in 0..20 {
        let a: Vec<f64> = (0..6).map(|_| rng.range_f64(-1.0, 1.0)).collect();
        let t = chain.forward(&a).unwrap().end();
        for r in [
            gradient_descent(&chain, t, &zero, &bb).unwrap(),
            gradient_descent(&chain, t, &zero, &GradientDescentParams::default()).unwrap(),
            damped_least_squares(&chain, t, &zero, &dls_p(0.05, IkStop::default())).unwrap(),
            ccd(&chain, t, &zero, &ccd_p(IkStop::default())).unwrap(),
        ] {
            // bit for bit: the end the solver held is the one a fresh pass computes
            assert_eq!(r.end, flat.end(angles(&r)));
            assert_eq!(r.residual, (r.end - t).length());
        }
    }
}

#[test]
fn malformed_chains_are_errors_not_garbage() {
    let good = Chain::uniform(3, ChainAxes::Spatial).unwrap();
    let t = DVec3::new(0.3, 0.2, 0.1);
    let zero = [0.0; 3];
    let p = IkStop::default();
    let mut bad = Vec::new();
    let mut c = good.clone();
    c.links[1].axes[0] = DVec3::new(0.0, 2.0, 0.0);
    bad.push(c);
    let mut c = good.clone();
    c.links[0].axes[0] = DVec3::NAN;
    bad.push(c);
    let mut c = good.clone();
    c.links[2].offset = DVec3::new(f64::INFINITY, 0.0, 0.0);
    bad.push(c);
    let mut c = good.clone();
    c.links[1].limits[0] = (1.0, -1.0);
    bad.push(c);
    let mut c = good.clone();
    c.links[1].limits[0] = (f64::NAN, 1.0);
    bad.push(c);
    let mut c = good.clone();
    c.base = DVec3::new(0.0, f64::NAN, 0.0);
    bad.push(c);
    for c in &bad {
        assert!(c.forward(&zero).is_err());
        assert!(ccd(c, t, &zero, &ccd_p(p)).is_err());
        assert!(damped_least_squares(c, t, &zero, &dls_p(0.05, p)).is_err());
        assert!(fabrik(c, t, &zero, &fabrik_p(p)).is_err());
        assert!(gradient_descent(c, t, &zero, &GradientDescentParams::default()).is_err());
    }
    assert!(ccd(&good, t, &zero, &ccd_p(p)).is_ok());
}

proptest::proptest! {
    /// For random targets on a 4-link chain with limits on every joint, every solver that
    /// answers with angles keeps them within the limits, says "reached" only when the end is
    /// within the tolerance of the target (measured here by forward kinematics, not taken
    /// from the solver), and its reported residual is that distance.
    #[test]
    fn limits_hold_and_reached_means_within_tolerance(
        target in proptest::array::uniform3(-3.0f64..3.0),
        start in proptest::array::uniform4(-0.5f64..0.5),
    ) {
        let mut chain = Chain::new(&[
            (1.0, DVec3::Z),
            (0.8, DVec3::Y),
            (0.6, DVec3::Z),
            (0.4, DVec3::X),
        ])
        .unwrap();
        for l in &mut chain.links {
            l.limits = vec![(-1.2, 1.2)];
        }
        let target = DVec3::from(target);
        for solver in Solver::all() {
            let r = solve(&chain, target, &start, &solver).unwrap();
            let tol = solver.stop().tolerance;
            if let Some(a) = &r.angles {
                for x in a {
                    proptest::prop_assert!((-1.2 - 1e-12..=1.2 + 1e-12).contains(x), "{}: {x}", solver.name());
                }
                let end = chain.forward(a).unwrap().end();
                let d = (end - target).length();
                proptest::prop_assert!((d - r.residual).abs() < 1e-9, "{}: residual {} vs {d}", solver.name(), r.residual);
                if r.reached {
                    proptest::prop_assert!(d <= tol * (1.0 + 1e-9), "{}: reached at {d}", solver.name());
                }
            } else {
                let end = *r.joints.last().unwrap();
                if r.reached {
                    proptest::prop_assert!((end - target).length() <= tol * (1.0 + 1e-9));
                }
            }
        }
    }
}

/// The lecture's difference quotient against the closed form ∂ε/∂δₖ = 2 (f − t)·(aₖ × (f − pₖ))
/// on a bent 3D chain, and against the solver's own first step δ₁ = δ₀ − s ∇ε (one iteration,
/// no safeguard): the one-pass probes of `gradient_descent` give the lecture's numbers.
#[test]
fn the_difference_quotient_is_the_gradient() {
    let chain = Chain::uniform(6, ChainAxes::Spatial).unwrap();
    let start = [0.3, -0.2, 0.5, 0.1, -0.4, 0.25];
    let target = DVec3::new(0.2, 0.5, -0.3);
    let g = difference_quotient(&chain, target, &start, 1e-7).unwrap();
    let state = chain.forward(&start).unwrap();
    let f = state.end();
    for (k, (p, a)) in state.axes.iter().enumerate() {
        let exact = 2.0 * (f - target).dot(a.cross(f - *p));
        assert!((g[k] - exact).abs() < 1e-6, "{k}: {} vs {exact}", g[k]);
    }
    let params = GradientDescentParams {
        stop: IkStop {
            max_iterations: 1,
            ..IkStop::default()
        },
        halve_on_increase: false,
        ..GradientDescentParams::default()
    };
    let r = gradient_descent(&chain, target, &start, &params).unwrap();
    for (k, a) in angles(&r).iter().enumerate() {
        let want = start[k] - params.step * g[k];
        assert!((a - want).abs() < 1e-8, "{k}: {a} vs {want}");
    }
    assert!(difference_quotient(&chain, target, &start, 0.0).is_err());
    assert!(difference_quotient(&chain, DVec3::NAN, &start, 1e-7).is_err());
    assert!(difference_quotient(&chain, target, &start[..2], 1e-7).is_err());
}

/// A target on a joint's own axis (here (0, 0, 0.5), on the base joint's z axis): no turn of
/// that joint moves the end point towards it, so CCD leaves it; the elbow folds the chain as
/// close as the plane allows — the end at 1 − 0.8 = 0.2 from the axis, √(0.2² + 0.5²) from
/// the target — and nothing turns NaN: a NaN end point inside the sweep would never meet
/// the stopping rule and run the sweeps to the limit.
#[test]
fn ccd_leaves_a_joint_whose_axis_passes_through_the_target() {
    let chain = planar_two_bone();
    let target = DVec3::new(0.0, 0.0, 0.5);
    let start = [0.3, 0.1];
    let r = ccd(&chain, target, &start, &ccd_p(IkStop::default())).unwrap();
    assert!(r.end.is_finite(), "{:?}", r.end);
    let limit = IkStop::default().max_iterations;
    assert!(
        r.iterations < limit / 2,
        "{} sweeps of {limit}",
        r.iterations
    );
    assert!((angles(&r)[0] - 0.3).abs() < 1e-12, "{:?}", angles(&r));
    let folded = (0.2f64 * 0.2 + 0.5 * 0.5).sqrt();
    assert!(
        (r.residual - folded).abs() < 1e-6,
        "{} vs {folded}",
        r.residual
    );
    assert!(
        (r.end.truncate().length() - 0.2).abs() < 1e-6,
        "{:?}",
        r.end
    );
}

/// Anderson's mix waits while the sweeps turn a joint by the full cap: a target behind the
/// straight planar chain with a cap of 0.1 rad takes many capped sweeps, and through them
/// the accelerated solve is the plain one, bit for bit.
#[test]
fn ccd_mixes_no_sweeps_while_they_are_capped() {
    let chain = planar_two_bone();
    let target = DVec3::new(-1.2, 0.3, 0.0);
    let solve = |acceleration, sweeps| {
        let cp = CcdParams {
            max_turn: 0.1,
            acceleration,
            stop: IkStop {
                max_iterations: sweeps,
                ..IkStop::default()
            },
        };
        angles(&ccd(&chain, target, &[0.0, 0.0], &cp).unwrap()).to_vec()
    };
    let mut before = vec![0.0, 0.0];
    let mut capped_sweeps = 0;
    for sweeps in 1..=12 {
        let plain = solve(Acceleration::Plain, sweeps);
        let capped = plain
            .iter()
            .zip(&before)
            .any(|(a, b)| (a - b).abs() > 0.1 - 1e-12);
        if !capped {
            break;
        }
        capped_sweeps += 1;
        let mixed = solve(Acceleration::Anderson, sweeps + 1);
        let plain_next = solve(Acceleration::Plain, sweeps + 1);
        let bits = |v: &[f64]| v.iter().map(|a| a.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&mixed), bits(&plain_next), "after sweep {sweeps}");
        before = plain;
    }
    assert!(capped_sweeps >= 5, "only {capped_sweeps} capped sweeps");
}

/// One plain sweep of the planar two-bone chain by hand, in the plane with atan2: the elbow
/// at (1, 0) turns towards the target (−0.5, 1) by atan2(1, −1.5) = 2.55 rad, capped at 2;
/// the end it carries to (1, 0) + 0.8·(cos 2, sin 2) is what the base then turns, uncapped,
/// onto the target's direction: atan2(1, −0.5) − atan2(end).
#[test]
fn one_capped_ccd_sweep_by_hand() {
    let chain = planar_two_bone();
    let target = DVec3::new(-0.5, 1.0, 0.0);
    let cp = CcdParams {
        max_turn: 2.0,
        acceleration: Acceleration::Plain,
        stop: IkStop {
            max_iterations: 1,
            ..IkStop::default()
        },
    };
    let r = ccd(&chain, target, &[0.0, 0.0], &cp).unwrap();
    let elbow = 1.0f64.atan2(-0.5 - 1.0).min(2.0);
    assert!((elbow - 2.0).abs() < 1e-15, "the elbow's turn is capped");
    let (ex, ey) = (1.0 + 0.8 * elbow.cos(), 0.8 * elbow.sin());
    let base = 1.0f64.atan2(-0.5) - ey.atan2(ex);
    assert!(base.abs() < 2.0, "the base's turn is not");
    let got = angles(&r);
    assert!((got[1] - elbow).abs() < 1e-12, "{got:?}");
    assert!((got[0] - base).abs() < 1e-12, "{got:?} vs {base}");
}

/// DLS counts its iterations exactly: an unreachable target (3 m from a 1.8 m chain) takes
/// every one allowed and no more, and a target the start already reaches exactly, even with a
/// tolerance of 0, none.
#[test]
fn dls_iterates_up_to_the_limit_and_not_at_all_when_there() {
    let chain = planar_two_bone();
    for limit in [1, 3] {
        let stop = IkStop {
            max_iterations: limit,
            ..IkStop::default()
        };
        let far = damped_least_squares(
            &chain,
            DVec3::new(0.0, 3.0, 0.0),
            &[0.1, 0.2],
            &dls_p(0.05, stop),
        );
        assert_eq!(far.unwrap().iterations, limit);
    }
    let exact = IkStop {
        tolerance: 0.0,
        ..IkStop::default()
    };
    let r = damped_least_squares(
        &chain,
        DVec3::new(1.8, 0.0, 0.0),
        &[0.0, 0.0],
        &dls_p(0.05, exact),
    )
    .unwrap();
    assert_eq!((r.iterations, r.residual), (0, 0.0));
}

/// One DLS step of the planar two-bone chain by hand. In the plane the Jacobian's columns
/// are z × (f − pₖ), and Jᵀ(JJᵀ + λ²I)⁻¹ r = (JᵀJ + λ²I)⁻¹ Jᵀ r (push-through): a 2×2 solve
/// by Cramer's rule instead of the solver's 3×3 inverse.
#[test]
fn one_dls_step_by_hand() {
    let chain = planar_two_bone();
    let (a0, a1, lambda) = (0.3f64, 0.4f64, 0.05f64);
    // a small move from where the start reaches, so the linear step improves
    let target = chain.forward(&[a0, a1]).unwrap().end() + DVec3::new(-0.05, 0.08, 0.0);
    let stop = IkStop {
        max_iterations: 1,
        ..IkStop::default()
    };
    let r = damped_least_squares(&chain, target, &[a0, a1], &dls_p(lambda, stop)).unwrap();
    let p1 = (a0.cos(), a0.sin());
    let f = (p1.0 + 0.8 * (a0 + a1).cos(), p1.1 + 0.8 * (a0 + a1).sin());
    let cols = [(-f.1, f.0), (-(f.1 - p1.1), f.0 - p1.0)];
    let res = (target.x - f.0, target.y - f.1);
    let dot = |u: (f64, f64), v: (f64, f64)| u.0 * v.0 + u.1 * v.1;
    let l2 = lambda * lambda;
    let (m00, m01, m11) = (
        dot(cols[0], cols[0]) + l2,
        dot(cols[0], cols[1]),
        dot(cols[1], cols[1]) + l2,
    );
    let (b0, b1) = (dot(cols[0], res), dot(cols[1], res));
    let det = m00 * m11 - m01 * m01;
    let step = ((b0 * m11 - m01 * b1) / det, (m00 * b1 - m01 * b0) / det);
    let before = dot(res, res).sqrt();
    assert!(
        r.residual < before,
        "the step improves: {} vs {before}",
        r.residual
    );
    let got = angles(&r);
    assert!(
        (got[0] - (a0 + step.0)).abs() < 1e-12,
        "{got:?} vs {step:?}"
    );
    assert!(
        (got[1] - (a1 + step.1)).abs() < 1e-12,
        "{got:?} vs {step:?}"
    );
}

/// DLS's stall rule: it stops after an improving step that gained less than `stall` (m²).
/// With `stall` just above what the first step gains it stops there; just below, it goes on.
#[test]
fn dls_stops_when_a_step_gains_less_than_stall() {
    let chain = planar_two_bone();
    let start = [0.3, 0.4];
    // far enough that the first step leaves a good part of the error: e₁ > e₀ / 100
    let target = chain.forward(&start).unwrap().end() + DVec3::new(-0.3, 0.35, 0.0);
    let run = |max_iterations, stall| {
        let stop = IkStop {
            max_iterations,
            stall,
            ..IkStop::default()
        };
        damped_least_squares(&chain, target, &start, &dls_p(0.05, stop)).unwrap()
    };
    let e0 = (target - chain.forward(&start).unwrap().end()).length_squared();
    let e1 = run(1, 0.0).residual.powi(2);
    let gain = e0 - e1;
    assert!(gain > 0.0 && e1 > e0 / 100.0, "e0 {e0}, e1 {e1}");
    assert_eq!(run(100, gain * 1.01).iterations, 1);
    assert!(run(100, gain * 0.99).iterations >= 2);
}

/// Where no step improves (a target 3 m from a 1.8 m chain), DLS raises λ fourfold after each
/// failed step and gives up beyond 10⁶: from the stretched chain's λ that is a few dozen
/// iterations, far below the limit, even with the stall rule off.
#[test]
fn dls_gives_up_where_no_step_improves() {
    let chain = planar_two_bone();
    let stop = IkStop {
        stall: 0.0,
        ..IkStop::default()
    };
    let r = damped_least_squares(
        &chain,
        DVec3::new(0.0, 3.0, 0.0),
        &[0.1, 0.2],
        &dls_p(0.05, stop),
    )
    .unwrap();
    assert!(
        (r.residual - 1.2).abs() < 1e-6,
        "stretched towards it: {}",
        r.residual
    );
    assert!(r.iterations < 200, "{} iterations", r.iterations);
}

/// A target inside the two-link chain's inner radius |d₀ − d₁| = 0.6 (here 0.3 from the
/// base) cannot be reached: the closed form does not apply, the iteration keeps both link
/// lengths, and the end stays at least 0.6 − 0.3 = 0.3 from the target.
#[test]
fn two_link_fabrik_inside_the_inner_radius_keeps_the_links() {
    let mut chain = Chain::new(&[(1.3, DVec3::Z), (0.7, DVec3::Y)]).unwrap();
    chain.base = DVec3::new(0.5, -1.0, 2.0);
    let target = chain.base + DVec3::new(0.3, 0.0, 0.0);
    let f = fabrik(&chain, target, &[0.4, -0.6], &fabrik_p(IkStop::default())).unwrap();
    let j = &f.joints;
    assert!(((j[1] - j[0]).length() - 1.3).abs() < 1e-9, "{j:?}");
    assert!(((j[2] - j[1]).length() - 0.7).abs() < 1e-9, "{j:?}");
    assert!((j[0] - chain.base).length() < 1e-12);
    assert!(!f.reached && f.residual >= 0.3 - 1e-9, "{f:?}");
    assert!(f.iterations > 0, "{f:?}");
}

/// Out of reach from a base away from the origin, FABRIK stretches the chain along the line
/// from the base to the target: joints b + 1.3 û and b + 2.0 û, the residual |t − b| − 2.
#[test]
fn fabrik_stretches_towards_an_unreachable_target_from_an_offset_base() {
    let mut chain = Chain::new(&[(1.3, DVec3::Z), (0.7, DVec3::Y)]).unwrap();
    chain.base = DVec3::new(0.5, -1.0, 2.0);
    let offset = DVec3::new(2.0, 1.0, -2.0); // length 3
    let target = chain.base + offset;
    let f = fabrik(&chain, target, &[0.4, -0.6], &fabrik_p(IkStop::default())).unwrap();
    let u = offset / 3.0;
    let want = [chain.base, chain.base + 1.3 * u, chain.base + 2.0 * u];
    for (got, want) in f.joints.iter().zip(want) {
        assert!((*got - want).length() < 1e-12, "{:?}", f.joints);
    }
    assert!(!f.reached && (f.residual - 1.0).abs() < 1e-12, "{f:?}");
}

/// FABRIK's stopping rules on a three-link chain, against passes done here by hand (end to
/// the target, then base back in place): with tolerance and stall 0 it makes exactly
/// `max_iterations` passes; with a stall threshold between the first pass's change of the
/// error, |e₀ − e₁|, and both e₀ + e₁ and e₀ / e₁, it stops after exactly one.
#[test]
fn fabrik_stops_by_its_iteration_limit_and_by_the_stall_rule() {
    let chain = Chain::new(&[(1.0, DVec3::Z), (0.8, DVec3::Z), (0.6, DVec3::Z)]).unwrap();
    let (start, target) = ([0.3, 0.3, 0.3], DVec3::new(1.2, 0.9, 0.0));
    let d = [1.0, 0.8, 0.6];
    let pass = |p: &mut Vec<DVec3>| {
        p[3] = target;
        for i in (0..3).rev() {
            p[i] = p[i + 1] + (p[i] - p[i + 1]).normalize() * d[i];
        }
        p[0] = chain.base;
        for i in 0..3 {
            p[i + 1] = p[i] + (p[i + 1] - p[i]).normalize() * d[i];
        }
    };
    let params = |stop| FabrikParams {
        acceleration: Acceleration::Plain,
        stop,
    };
    let mut p = chain.forward(&start).unwrap().joints;
    let e0 = (p[3] - target).length();
    pass(&mut p);
    let e1 = (p[3] - target).length();
    pass(&mut p);
    pass(&mut p);
    let stop = IkStop {
        tolerance: 0.0,
        max_iterations: 3,
        stall: 0.0,
    };
    let f = fabrik(&chain, target, &start, &params(stop)).unwrap();
    assert_eq!(f.iterations, 3);
    for (got, want) in f.joints.iter().zip(&p) {
        assert!((*got - *want).length() < 1e-12, "{:?} vs {p:?}", f.joints);
    }
    let (change, bound) = ((e0 - e1).abs(), (e0 + e1).min(e0 / e1));
    assert!(
        change < bound,
        "a case that tells the rules apart: {change} {bound}"
    );
    let stop = IkStop {
        tolerance: 0.0,
        max_iterations: 50,
        stall: 0.5 * (change + bound),
    };
    let f = fabrik(&chain, target, &start, &params(stop)).unwrap();
    assert_eq!(f.iterations, 1, "{f:?}");
}

/// Depth-1 Anderson mixing by hand. On the scalar map G(x) = 0.8 x + 1 (fixed point 5) it
/// is the secant method, exact after one mix: from x₀ = 0.5 the first output G = 1.4 is taken
/// as it is (no history), then G(1.4) = 2.12 with residuals 0.9 and 0.72 gives
/// θ = −(0.72·0.18)/0.18² = −4 and the input 2.12 + (1.4 − 2.12)·θ = 5. A restart takes G as
/// it is; a move bound of 1.44 (half the mix's 0.72·4) halves θ: 2.12 + 0.72·2 = 3.56; a
/// projection is applied to what is taken; a growing residual (the map 3x + 1) is not mixed;
/// `Plain` never mixes. On vectors θ = −Σ g·Δg / Σ Δg·Δg: for G₀(x) = x/2 + (1, 0, 0) and
/// G₁(x) = 0.8 x + (0, 1, 0) from zero, θ = −(0.25 + 0.16)/(0.25 + 0.04).
#[test]
fn anderson_mixing_by_hand() {
    let run = |acc, g: fn(f64) -> f64, restart: bool, max_move: f64, cap: f64| {
        let mut a = Anderson::new(&[0.5], acc).with_max_move(max_move);
        let project = |v: &mut [f64]| v[0] = v[0].min(cap);
        let mut v = [g(0.5)];
        a.mix(&mut v, false, project);
        let first = v[0];
        v = [g(a.x[0])];
        a.mix(&mut v, restart, project);
        assert_eq!(a.x[0], v[0], "the input taken is remembered");
        (first, v[0])
    };
    let check = |(first, second): (f64, f64), want: (f64, f64)| {
        assert!(
            (first - want.0).abs() < 1e-12 && (second - want.1).abs() < 1e-12,
            "{first}, {second}: want {want:?}"
        );
    };
    let map = |x: f64| 0.8 * x + 1.0;
    let inf = f64::INFINITY;
    check(
        run(Acceleration::Anderson, map, false, inf, inf),
        (1.4, 5.0),
    );
    check(
        run(Acceleration::Anderson, map, true, inf, inf),
        (1.4, 2.12),
    );
    check(
        run(Acceleration::Anderson, map, false, 1.44, inf),
        (1.4, 3.56),
    );
    check(
        run(Acceleration::Anderson, map, false, inf, 3.0),
        (1.4, 3.0),
    );
    check(run(Acceleration::Plain, map, false, inf, inf), (1.4, 2.12));
    check(
        run(Acceleration::Anderson, |x| 3.0 * x + 1.0, false, inf, inf),
        (2.5, 8.5),
    );

    let g = |x: [DVec3; 2]| [0.5 * x[0] + DVec3::X, 0.8 * x[1] + DVec3::Y];
    let mut a = Anderson::new(&[DVec3::ZERO; 2], Acceleration::Anderson);
    let mut v = g([DVec3::ZERO; 2]);
    a.mix(&mut v, false, |_| {});
    let mut v = g([a.x[0], a.x[1]]);
    a.mix(&mut v, false, |_| {});
    let theta = -(0.25 + 0.16) / (0.25 + 0.04);
    let want = [
        DVec3::new(1.5 + (1.0 - 1.5) * theta, 0.0, 0.0),
        DVec3::new(0.0, 1.8 + (1.0 - 1.8) * theta, 0.0),
    ];
    for k in 0..2 {
        assert!((v[k] - want[k]).length() < 1e-12, "{:?} vs {want:?}", v);
    }
}

/// A link needs one to three axes with one limit pair each: none, four (with four limits),
/// or two axes with one limit are refused by name; three axes with three limits are fine.
/// Limits with min > max are refused with min − max as the value.
#[test]
fn a_link_has_one_to_three_axes_each_with_limits() {
    let free = (f64::NEG_INFINITY, f64::INFINITY);
    let chain = |axes: Vec<DVec3>, limits: usize| Chain {
        base: DVec3::ZERO,
        links: vec![
            Link {
                axes: vec![DVec3::Z],
                limits: vec![free],
                offset: DVec3::X,
            },
            Link {
                axes,
                limits: vec![free; limits],
                offset: DVec3::X,
            },
        ],
    };
    let (x, y, z) = (DVec3::X, DVec3::Y, DVec3::Z);
    for (axes, limits) in [(vec![], 0), (vec![z, y, x, z], 4), (vec![z, y], 1)] {
        let c = chain(axes, limits);
        match c.forward(&vec![0.0; c.dof()]) {
            Err(SimError::InvalidParameter { name, .. }) => assert_eq!(name, "link"),
            other => panic!("{} axes, {limits} limits: {other:?}", c.links[1].axes.len()),
        }
    }
    let c = chain(vec![z, y, x], 3);
    let end = c.forward(&[0.0; 4]).unwrap().end();
    assert!((end - DVec3::new(2.0, 0.0, 0.0)).length() < 1e-12);
    // reversed limits name by how much: min − max = 1 − (−1.5)
    let mut c = chain(vec![z], 1);
    c.links[1].limits[0] = (1.0, -1.5);
    match c.forward(&[0.0; 2]) {
        Err(SimError::InvalidParameter { name, value, .. }) => {
            assert_eq!((name, value), ("joint limits", 2.5));
        }
        other => panic!("{other:?}"),
    }
}

/// Link rotations from joint positions need one more position than the chain has links;
/// otherwise the error names the count it wanted (4 for three links) and the count found.
#[test]
fn link_rotations_want_one_joint_more_than_links() {
    let chain = Chain::uniform(3, ChainAxes::Planar).unwrap();
    let positions = IkSolution {
        angles: None,
        joints: vec![DVec3::ZERO; 3],
        end: DVec3::ZERO,
        residual: 0.0,
        iterations: 0,
        reached: false,
    };
    match positions.link_rotations(&chain) {
        Err(SimError::DimensionMismatch {
            expected, found, ..
        }) => {
            assert_eq!((expected, found), (4, 3));
        }
        other => panic!("{other:?}"),
    }
}

/// The lecture's gradient descent by hand on one link of 1 m about z, aimed at (0, 1, 0):
/// ε(δ) = |(cos δ, sin δ) − (0, 1)|² = 2 − 2 sin δ, and the forward difference with step h
/// is g(δ) = (ε(δ + h) − ε(δ))/h. From δ = 0 one step of s = 0.1 lands on −0.1·g(0) =
/// 0.2 sin h / h. With s = 2 the first trial (≈ 4 rad) raises ε, so it is undone and s
/// halved: the second iteration takes −1·g(0) (with the safeguard off, the first trial is
/// kept). Barzilai–Borwein from δ₀ = 1.2: the first step is the fixed one, δ₁ = δ₀ − 0.1 g(δ₀),
/// the second uses s = (δ₁ − δ₀)/(g(δ₁) − g(δ₀)).
#[test]
fn gradient_descent_steps_by_hand() {
    let chain = Chain::new(&[(1.0, DVec3::Z)]).unwrap();
    let h = 1e-3;
    let g = |d: f64| ((2.0 - 2.0 * (d + h).sin()) - (2.0 - 2.0 * d.sin())) / h;
    let run = |start: f64, step: f64, iterations: usize, halve: bool, rule: StepRule| {
        let p = GradientDescentParams {
            step,
            h,
            stop: IkStop {
                max_iterations: iterations,
                ..IkStop::default()
            },
            halve_on_increase: halve,
            step_rule: rule,
        };
        let r = gradient_descent(&chain, DVec3::Y, &[start], &p).unwrap();
        (angles(&r)[0], r.iterations)
    };
    let close = |(a, it): (f64, usize), (b, want_it): (f64, usize)| {
        assert!(
            (a - b).abs() < 1e-9 && it == want_it,
            "{a} after {it}, want {b} after {want_it}"
        );
    };
    close(run(0.0, 0.1, 1, true, StepRule::Fixed), (-0.1 * g(0.0), 1));
    close(run(0.0, 2.0, 2, true, StepRule::Fixed), (-g(0.0), 2));
    close(run(0.0, 2.0, 1, false, StepRule::Fixed), (-2.0 * g(0.0), 1));
    let d1 = 1.2 - 0.1 * g(1.2);
    let s = (d1 - 1.2) / (g(d1) - g(1.2));
    close(run(1.2, 0.1, 1, true, StepRule::BarzilaiBorwein), (d1, 1));
    close(
        run(1.2, 0.1, 2, true, StepRule::BarzilaiBorwein),
        (d1 - s * g(d1), 2),
    );
}

/// The stable step 1 / Σₖ Rₖ² by hand: links of 1.3 m (two axes) and 0.7 m (one axis) give
/// R = 2, 2, 0.7 and s = 1/(4 + 4 + 0.49); a chain without links gets s = 1.
#[test]
fn the_stable_step_by_hand() {
    let free = (f64::NEG_INFINITY, f64::INFINITY);
    let chain = Chain {
        base: DVec3::ZERO,
        links: vec![
            Link {
                axes: vec![DVec3::Z, DVec3::Y],
                limits: vec![free, free],
                offset: DVec3::new(1.3, 0.0, 0.0),
            },
            Link {
                axes: vec![DVec3::Z],
                limits: vec![free],
                offset: DVec3::new(0.0, 0.7, 0.0),
            },
        ],
    };
    let s = GradientDescentParams::stable_step(&chain);
    assert!((s - 1.0 / 8.49).abs() < 1e-15, "{s}");
    // no links, no bound: the step stays 1
    let empty = Chain {
        base: DVec3::ZERO,
        links: Vec::new(),
    };
    assert_eq!(GradientDescentParams::stable_step(&empty), 1.0);
}

/// With a wide probe h the third term of Rodrigues' formula, a (a·v)(1 − cos h), is large on a
/// spatial chain (axes not perpendicular to the tail): one fixed step must still be exactly
/// δ − s ∇ε with ∇ε the lecture's difference quotient, each probe a fresh forward pass.
#[test]
fn one_gradient_step_on_a_spatial_chain_is_the_difference_quotients() {
    let chain = Chain::uniform(4, ChainAxes::Spatial).unwrap();
    let mut rng = SplitMix64::new(17);
    for _ in 0..20 {
        let start: Vec<f64> = (0..chain.dof()).map(|_| rng.range_f64(-1.0, 1.0)).collect();
        let target = DVec3::new(
            rng.range_f64(-1.0, 1.0),
            rng.range_f64(-1.0, 1.0),
            rng.range_f64(-1.0, 1.0),
        );
        let h = 0.4;
        let s = 0.05;
        let p = GradientDescentParams {
            step: s,
            h,
            stop: IkStop {
                max_iterations: 1,
                ..IkStop::default()
            },
            halve_on_increase: false,
            step_rule: StepRule::Fixed,
        };
        let r = gradient_descent(&chain, target, &start, &p).unwrap();
        let g = difference_quotient(&chain, target, &start, h).unwrap();
        for ((got, d), gk) in angles(&r).iter().zip(&start).zip(&g) {
            let want = d - s * gk;
            assert!((got - want).abs() < 1e-12, "{got} vs {want}");
        }
    }
}

/// ε exactly at the tolerance counts as reached: no iteration is taken. One link of 1 m about
/// z at δ = 0 ends at (1, 0, 0); the target (1, 0.5, 0) is 0.5 away, and 0.5² = 0.25 exactly.
#[test]
fn a_start_exactly_at_the_tolerance_takes_no_step() {
    let chain = Chain::new(&[(1.0, DVec3::Z)]).unwrap();
    let stop = IkStop {
        tolerance: 0.5,
        ..IkStop::default()
    };
    for rule in [StepRule::Fixed, StepRule::BarzilaiBorwein] {
        let p = GradientDescentParams {
            stop,
            step_rule: rule,
            ..GradientDescentParams::default()
        };
        let r = gradient_descent(&chain, DVec3::new(1.0, 0.5, 0.0), &[0.0], &p).unwrap();
        assert_eq!((r.iterations, r.reached, angles(&r)[0]), (0, true, 0.0));
    }
}

/// Raydan's acceptance by hand on one link of L m about z aimed at (0, L, 0),
/// ε(δ) = L² (2 − 2 sin δ): from δ₀ = 1 a first step (the fixed s) to just short of the mirror
/// point π − δ₀ lowers ε, but by less than the Armijo margin 10⁻⁴ s |∇ε|², so
/// Barzilai–Borwein rejects it (δ stays δ₀ after the one iteration), while the lecture's
/// rule, which only asks for no increase, keeps it. Two cases, each lowering ε by more than a
/// misplaced margin would ask: L = 3 (|∇ε|² ≈ 94) against 10⁻⁴ s / |∇ε|², L = 0.5 (s ≈ 4)
/// against 10⁻⁴ |∇ε|² / s.
#[test]
fn a_step_that_lowers_epsilon_too_little_is_rejected_by_the_armijo_margin() {
    let h = 1e-3;
    let d0 = 1.0_f64;
    type Margin = fn(f64, f64) -> f64;
    let cases: [(f64, f64, Margin); 2] = [
        (3.0, 1e-5, |s, g2| 1e-4 * s / g2),
        (0.5, 2e-5, |s, g2| 1e-4 / s * g2),
    ];
    for (l, eta, wrong_margin) in cases {
        let chain = Chain::new(&[(l, DVec3::Z)]).unwrap();
        let eps = |d: f64| l * l * (2.0 - 2.0 * d.sin());
        let g0 = (eps(d0 + h) - eps(d0)) / h;
        let d1 = std::f64::consts::PI - d0 - eta;
        let s = (d0 - d1) / g0;
        // the construction: lower, but by less than half the margin, and by more than twice
        // the misplaced one
        let decrease = eps(d0) - eps(d1);
        assert!(decrease > 0.0 && decrease < 0.5 * 1e-4 * s * g0 * g0, "{l}");
        assert!(decrease > 2.0 * wrong_margin(s, g0 * g0), "{l}");
        let run = |rule| {
            let p = GradientDescentParams {
                step: s,
                h,
                stop: IkStop {
                    max_iterations: 1,
                    ..IkStop::default()
                },
                halve_on_increase: true,
                step_rule: rule,
            };
            let r = gradient_descent(&chain, l * DVec3::Y, &[d0], &p).unwrap();
            (angles(&r)[0], r.iterations)
        };
        assert_eq!(run(StepRule::BarzilaiBorwein), (d0, 1), "{l}");
        let (fixed, it) = run(StepRule::Fixed);
        assert!((fixed - d1).abs() < 1e-9 && it == 1, "{l}: {fixed}");
    }
}

/// A link about its own direction (x) cannot move its end: the forward difference is exactly
/// 0 (Rodrigues' v cos h + a (a·v)(1 − cos h) is v again, as c + (1 − c) = 1 exactly), every
/// step leaves ε as it is. Such a step is accepted (it is no increase), and the solve stalls
/// after it, under either step rule; with `stall` 0 it runs to its iteration limit.
#[test]
fn a_step_that_leaves_epsilon_unchanged_is_accepted_and_stalls() {
    let chain = Chain::new(&[(1.0, DVec3::X)]).unwrap();
    for rule in [StepRule::Fixed, StepRule::BarzilaiBorwein] {
        for (stall, want) in [(IkStop::default().stall, 1), (0.0, 5)] {
            let p = GradientDescentParams {
                stop: IkStop {
                    max_iterations: 5,
                    stall,
                    ..IkStop::default()
                },
                step_rule: rule,
                ..GradientDescentParams::default()
            };
            let r = gradient_descent(&chain, DVec3::Y, &[0.0], &p).unwrap();
            assert_eq!(
                (r.iterations, r.reached),
                (want, false),
                "{rule:?}, stall {stall}"
            );
        }
    }
}

/// One link of 1 m about z and the unreachable target (0, 2, 0): ε(δ) = 5 − 4 sin δ, least at
/// π/2. Just below it, at δ₀ = π/2 − 0.1, a forward difference over a wide h = 0.5 rises
/// (ε'(δ₀) < 0, yet ε(δ₀ + h) > ε(δ₀)), so every step δ₀ − s g climbs: each trial is undone
/// and s halved, until s < 10⁻¹² ends the solve. Starting from s = 10⁻¹² · 2³⁷, the 37th halving
/// gives exactly 10⁻¹² (not below), the 38th ends it: 38 iterations, δ unchanged.
#[test]
fn a_wrong_way_difference_halves_the_step_until_it_is_below_1e_12() {
    let chain = Chain::new(&[(1.0, DVec3::Z)]).unwrap();
    let (h, d0) = (0.5, std::f64::consts::FRAC_PI_2 - 0.1);
    let eps = |d: f64| 5.0 - 4.0 * d.sin();
    let g = (eps(d0 + h) - eps(d0)) / h;
    let s0 = 1e-12 * 2f64.powi(37);
    // the construction: g > 0 and every trial down to s = 1e-12 raises ε
    assert!(g > 0.0);
    for k in 0..=37 {
        let s = s0 / 2f64.powi(k);
        assert!(eps(d0 - s * g) > eps(d0) + 1e-14, "{k}");
    }
    let p = GradientDescentParams {
        step: s0,
        h,
        stop: IkStop {
            max_iterations: 1000,
            ..IkStop::default()
        },
        halve_on_increase: true,
        step_rule: StepRule::Fixed,
    };
    let r = gradient_descent(&chain, 2.0 * DVec3::Y, &[d0], &p).unwrap();
    assert_eq!((r.iterations, angles(&r)[0]), (38, d0));
}

/// Anderson mixing restarts after a CCD sweep that raised the error: the next input is then
/// that sweep's output, unmixed. Traced by solving with 1, 2, … sweeps (the solver is
/// deterministic, so the first m sweeps of a longer run are those of a run of m); uncapped
/// turns, so only the error's rule can restart.
#[test]
fn anderson_ccd_restarts_after_a_sweep_that_raised_the_error() {
    let n = 6;
    let chain = Chain::uniform(n, ChainAxes::Spatial).unwrap();
    let mut rng = SplitMix64::new(11);
    let zero = vec![0.0; n];
    let run = |acceleration, start: &[f64], t, max_iterations| {
        let stop = IkStop {
            tolerance: 0.0,
            stall: 0.0,
            max_iterations,
        };
        let p = CcdParams {
            acceleration,
            max_turn: f64::INFINITY,
            stop,
        };
        ccd(&chain, t, start, &p).unwrap()
    };
    let (mut grew, mut mixed) = (0, 0);
    for _ in 0..16 {
        let a: Vec<f64> = (0..n).map(|_| rng.range_f64(-1.0, 1.0)).collect();
        let t = chain.forward(&a).unwrap().end();
        let (mut x_prev, mut e_prev) = (zero.clone(), f64::INFINITY);
        for m in 1..=40 {
            // one plain sweep from the last input: its output and error
            let swept = run(Acceleration::Plain, &x_prev, t, 1);
            let x = angles(&run(Acceleration::Anderson, &zero, t, m)).to_vec();
            let e = swept.residual;
            // the solver measures the error along its sweep, the plain answer by forward
            // kinematics: they agree to ~1e-16 m, so only clear changes are judged
            if e_prev > 1e-8 && e > e_prev * (1.0 + 1e-6) {
                grew += 1;
                assert_eq!(x, angles(&swept), "target {t}, sweep {m}");
            } else if e_prev > 1e-8 && e < e_prev * (1.0 - 1e-6) && x != angles(&swept) {
                mixed += 1;
            }
            (x_prev, e_prev) = (x, e);
        }
    }
    assert!(grew >= 3 && mixed > grew, "{grew} grew, {mixed} mixed");
}

/// One FABRIK pass (Aristidou & Lasenby 2011): the end onto the target, back to the base,
/// the base back in place and out again, each link keeping its length.
fn fabrik_pass(p: &[DVec3], lengths: &[f64], base: DVec3, target: DVec3) -> Vec<DVec3> {
    let n = lengths.len();
    let mut q = p.to_vec();
    q[n] = target;
    for i in (0..n).rev() {
        q[i] = q[i + 1] + (q[i] - q[i + 1]).normalize_or(DVec3::X) * lengths[i];
    }
    q[0] = base;
    for i in 0..n {
        q[i + 1] = q[i] + (q[i + 1] - q[i]).normalize_or(DVec3::X) * lengths[i];
    }
    q
}

/// Anderson mixing restarts after a FABRIK pass that raised the error: the next pass then
/// starts from that pass's output, unmixed (traced as in the CCD test above).
#[test]
fn anderson_fabrik_restarts_after_a_pass_that_raised_the_error() {
    let n = 6;
    let chain = Chain::uniform(n, ChainAxes::Spatial).unwrap();
    let lengths: Vec<f64> = chain.links.iter().map(|l| l.offset.length()).collect();
    let mut rng = SplitMix64::new(13);
    let zero = vec![0.0; n];
    let run = |t, max_iterations| {
        let stop = IkStop {
            tolerance: 0.0,
            stall: 0.0,
            max_iterations,
        };
        let p = FabrikParams {
            acceleration: Acceleration::Anderson,
            stop,
        };
        fabrik(&chain, t, &zero, &p).unwrap().joints
    };
    let close = |a: &[DVec3], b: &[DVec3]| a.iter().zip(b).all(|(p, q)| (*p - *q).length() < 1e-12);
    let (mut grew, mut mixed) = (0, 0);
    for _ in 0..16 {
        let a: Vec<f64> = (0..n).map(|_| rng.range_f64(-1.0, 1.0)).collect();
        let t = chain.forward(&a).unwrap().end();
        let err = |p: &[DVec3]| (p[n] - t).length();
        let mut y = vec![chain.forward(&zero).unwrap().joints, run(t, 1)];
        for m in 2..=40 {
            y.push(run(t, m));
            let (before, last, now) = (&y[m - 2], &y[m - 1], &y[m]);
            let plain = fabrik_pass(last, &lengths, chain.base, t);
            if err(last) > err(before) {
                grew += 1;
                assert!(close(now, &plain), "target {t}, pass {m}");
            } else if !close(now, &plain) {
                mixed += 1;
            }
        }
    }
    assert!(grew >= 3 && mixed > grew, "{grew} grew, {mixed} mixed");
}
