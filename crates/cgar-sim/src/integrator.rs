//! Time integration (Skript 8.1.2, 8.1.3) shared by particles, cloth and rigid bodies.
//!
//! Every simulated thing is a second-order system: generalised positions q, velocities v and
//! accelerations a(t, q, v) (F/m for particles and cloth, (F/m, τ/I) for rigid bodies). The
//! state lives in flat slices, so one [`Integrator`] serves them all:
//!
//! - [`Integrator::ExplicitEuler`] — exactly the lecture's order: the position moves with the
//!   *old* velocity, then the velocity with the old acceleration: p += Δt·v; v += Δt·F/m
//!   (decision 7 of [`cgar_math::lecture_notes`]). First order; gains energy on oscillators.
//! - [`Integrator::SymplecticEuler`] — velocity first, then position with the *new* velocity.
//!   First order, but symplectic: energy stays bounded on oscillators.
//! - [`Integrator::VelocityVerlet`] — second order, symplectic for position-only forces.
//! - [`Integrator::Rk4`] — classical fourth-order Runge–Kutta.
//!
//! Implicit (backward) Euler needs the force Jacobians and lives with the cloth
//! ([`crate::cloth`]), the one system stiff enough to need it.

use cgar_math::Real;

use crate::error::{Result, SimError};

/// A second-order system q̈ = a(t, q, ν) over flat slices.
pub trait SecondOrderSystem<S: Real> {
    /// Number of generalised coordinates (the length of q, v and a).
    fn dof(&self) -> usize;
    /// Writes the accelerations at time `t` for positions `q` and velocities `v` into `a`.
    fn acceleration(&self, t: S, q: &[S], v: &[S], a: &mut [S]);
}

/// The explicit integration schemes.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Hash)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Integrator {
    /// The lecture's explicit Euler (position with the old velocity first).
    ExplicitEuler,
    /// Semi-implicit (symplectic) Euler: velocity first. The default: as cheap as explicit
    /// Euler and far more stable.
    #[default]
    SymplecticEuler,
    /// Velocity Verlet (second order).
    VelocityVerlet,
    /// Classical Runge–Kutta (fourth order).
    Rk4,
}

impl Integrator {
    /// Every scheme, for UIs and tests.
    pub const ALL: [Integrator; 4] = [
        Integrator::ExplicitEuler,
        Integrator::SymplecticEuler,
        Integrator::VelocityVerlet,
        Integrator::Rk4,
    ];

    /// The scheme's name.
    pub fn name(self) -> &'static str {
        match self {
            Integrator::ExplicitEuler => "explicit Euler",
            Integrator::SymplecticEuler => "symplectic Euler",
            Integrator::VelocityVerlet => "velocity Verlet",
            Integrator::Rk4 => "RK4",
        }
    }

    /// The order of accuracy (global error ∝ Δtᵖ).
    pub fn order(self) -> u32 {
        match self {
            Integrator::ExplicitEuler | Integrator::SymplecticEuler => 1,
            Integrator::VelocityVerlet => 2,
            Integrator::Rk4 => 4,
        }
    }
}

/// Reusable buffers, so stepping never allocates after the first step.
#[derive(Debug, Clone, Default)]
pub struct Scratch<S> {
    a: Vec<S>,
    b: Vec<S>,
    q1: Vec<S>,
    v1: Vec<S>,
    kq: Vec<S>,
    kv: Vec<S>,
}

impl<S: Real> Scratch<S> {
    fn resize(&mut self, n: usize) {
        for buf in [
            &mut self.a,
            &mut self.b,
            &mut self.q1,
            &mut self.v1,
            &mut self.kq,
            &mut self.kv,
        ] {
            buf.resize(n, S::ZERO);
        }
    }
}

/// Checks a time step: positive and finite.
pub fn check_dt(dt: f64) -> Result<()> {
    crate::error::positive("dt", dt)
}

/// Advances `q`, `v` from `t` to `t + dt` with `integrator`.
///
/// Fails for a non-positive or non-finite `dt` or slices of the wrong length, and with
/// [`SimError::Unstable`] when the new state is not finite; `q` and `v` are then unchanged.
///
/// ```
/// use cgar_sim::integrator::{Integrator, Scratch, SecondOrderSystem, step};
/// struct Fall;
/// impl SecondOrderSystem<f64> for Fall {
///     fn dof(&self) -> usize { 1 }
///     fn acceleration(&self, _t: f64, _q: &[f64], _v: &[f64], a: &mut [f64]) { a[0] = -9.81; }
/// }
/// let (mut q, mut v) = (vec![10.0], vec![0.0]);
/// step(Integrator::ExplicitEuler, &Fall, 0.0, 0.1, &mut q, &mut v, &mut Scratch::default())?;
/// assert_eq!(q[0], 10.0); // the position moved with the old velocity (zero)
/// assert!((v[0] + 0.981).abs() < 1e-12);
/// # Ok::<(), cgar_sim::SimError>(())
/// ```
pub fn step<S: Real, Sys: SecondOrderSystem<S> + ?Sized>(
    integrator: Integrator,
    sys: &Sys,
    t: S,
    dt: S,
    q: &mut [S],
    v: &mut [S],
    scratch: &mut Scratch<S>,
) -> Result<()> {
    check_dt(dt.to_f64())?;
    let n = sys.dof();
    if q.len() != n || v.len() != n {
        return Err(SimError::DimensionMismatch {
            what: "integrator state",
            expected: n,
            found: q.len().min(v.len()),
        });
    }
    scratch.resize(n);
    let half = S::from_f64(0.5);
    let Scratch {
        a,
        b,
        q1,
        v1,
        kq,
        kv,
    } = scratch;
    match integrator {
        Integrator::ExplicitEuler => {
            sys.acceleration(t, q, v, a);
            for i in 0..n {
                q1[i] = q[i] + dt * v[i];
                v1[i] = v[i] + dt * a[i];
            }
        }
        Integrator::SymplecticEuler => {
            sys.acceleration(t, q, v, a);
            for i in 0..n {
                v1[i] = v[i] + dt * a[i];
                q1[i] = q[i] + dt * v1[i];
            }
        }
        Integrator::VelocityVerlet => {
            sys.acceleration(t, q, v, a);
            for i in 0..n {
                q1[i] = q[i] + dt * v[i] + half * dt * dt * a[i];
                kv[i] = v[i] + dt * a[i]; // predicted velocity for velocity-dependent forces
            }
            sys.acceleration(t + dt, q1, kv, b);
            for i in 0..n {
                v1[i] = v[i] + half * dt * (a[i] + b[i]);
            }
        }
        Integrator::Rk4 => {
            let sixth = S::from_f64(1.0 / 6.0);
            let two = S::from_f64(2.0);
            // k1
            sys.acceleration(t, q, v, a);
            for i in 0..n {
                q1[i] = q[i] + sixth * dt * v[i];
                v1[i] = v[i] + sixth * dt * a[i];
                kq[i] = q[i] + half * dt * v[i];
                kv[i] = v[i] + half * dt * a[i];
            }
            // k2 at (kq, kv)
            sys.acceleration(t + half * dt, kq, kv, b);
            for i in 0..n {
                let (k2q, k2v) = (kv[i], b[i]);
                q1[i] = q1[i] + sixth * two * dt * k2q;
                v1[i] = v1[i] + sixth * two * dt * k2v;
                kq[i] = q[i] + half * dt * k2q;
                kv[i] = v[i] + half * dt * k2v;
            }
            // k3
            sys.acceleration(t + half * dt, kq, kv, b);
            for i in 0..n {
                let (k3q, k3v) = (kv[i], b[i]);
                q1[i] = q1[i] + sixth * two * dt * k3q;
                v1[i] = v1[i] + sixth * two * dt * k3v;
                kq[i] = q[i] + dt * k3q;
                kv[i] = v[i] + dt * k3v;
            }
            // k4
            sys.acceleration(t + dt, kq, kv, b);
            for i in 0..n {
                q1[i] = q1[i] + sixth * dt * kv[i];
                v1[i] = v1[i] + sixth * dt * b[i];
            }
        }
    }
    if q1.iter().chain(v1.iter()).any(|x| !x.is_finite()) {
        return Err(SimError::Unstable {
            time: t.to_f64(),
            reason: "a position or velocity became NaN or infinite".into(),
        });
    }
    q.copy_from_slice(q1);
    v.copy_from_slice(v1);
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Harmonic oscillator q̈ = −ω² q.
    struct Oscillator(f64);
    impl SecondOrderSystem<f64> for Oscillator {
        fn dof(&self) -> usize {
            1
        }
        fn acceleration(&self, _t: f64, q: &[f64], _v: &[f64], a: &mut [f64]) {
            a[0] = -self.0 * self.0 * q[0];
        }
    }

    struct FreeFall;
    impl SecondOrderSystem<f64> for FreeFall {
        fn dof(&self) -> usize {
            2
        }
        fn acceleration(&self, _t: f64, _q: &[f64], _v: &[f64], a: &mut [f64]) {
            a[0] = 0.0;
            a[1] = -9.81;
        }
    }

    /// Linear drag v̇ = −c·v: velocity Verlet predicts the end velocity v + Δt·a₀ for the force
    /// at the end of the step, so one step is Heun's method, v₁ = v·(1 − cΔt + (cΔt)²/2) — the
    /// second-order Taylor polynomial of the exact e^(−cΔt) — and x moves by Δt·v − cΔt²·v/2.
    #[test]
    fn verlet_predicts_the_velocity_for_velocity_dependent_forces() {
        struct Drag(f64);
        impl SecondOrderSystem<f64> for Drag {
            fn dof(&self) -> usize {
                1
            }
            fn acceleration(&self, _t: f64, _q: &[f64], v: &[f64], a: &mut [f64]) {
                a[0] = -self.0 * v[0];
            }
        }
        let (c, dt, v0) = (3.0, 0.05, 2.0);
        let (mut q, mut v) = (vec![1.0], vec![v0]);
        step(
            Integrator::VelocityVerlet,
            &Drag(c),
            0.0,
            dt,
            &mut q,
            &mut v,
            &mut Scratch::default(),
        )
        .unwrap();
        let h = c * dt;
        assert!(
            (v[0] - v0 * (1.0 - h + h * h / 2.0)).abs() < 1e-15,
            "{}",
            v[0]
        );
        assert!(
            (q[0] - (1.0 + dt * v0 - 0.5 * dt * dt * c * v0)).abs() < 1e-15,
            "{}",
            q[0]
        );
    }

    /// A force that grows with time, a(t) = t, one step from t₀ = 1 (so a wrong time argument
    /// shows): Euler's two schemes take a(t₀) for the whole step; velocity Verlet's trapezoid
    /// over a(t₀) and a(t₀ + Δt) gives the exact velocity v₀ + t₀Δt + Δt²/2; RK4 is exact for
    /// this cubic x(t) (q₀ + v₀Δt + t₀Δt²/2 + Δt³/6), its stages at t₀, t₀ + Δt/2 and t₀ + Δt.
    #[test]
    fn each_scheme_reads_the_force_at_its_own_times() {
        struct Ramp;
        impl SecondOrderSystem<f64> for Ramp {
            fn dof(&self) -> usize {
                1
            }
            fn acceleration(&self, t: f64, _q: &[f64], _v: &[f64], a: &mut [f64]) {
                a[0] = t;
            }
        }
        let (t0, dt, q0, v0) = (1.0, 0.1, 0.5, -0.25);
        let exact_v = v0 + t0 * dt + dt * dt / 2.0;
        let exact_q = q0 + v0 * dt + t0 * dt * dt / 2.0 + dt * dt * dt / 6.0;
        let euler_v = v0 + dt * t0;
        for (int, want_q, want_v) in [
            (Integrator::ExplicitEuler, q0 + dt * v0, euler_v),
            (Integrator::SymplecticEuler, q0 + dt * euler_v, euler_v),
            (
                Integrator::VelocityVerlet,
                q0 + dt * v0 + dt * dt * t0 / 2.0,
                exact_v,
            ),
            (Integrator::Rk4, exact_q, exact_v),
        ] {
            let (mut q, mut v) = (vec![q0], vec![v0]);
            step(int, &Ramp, t0, dt, &mut q, &mut v, &mut Scratch::default()).unwrap();
            assert!(
                (q[0] - want_q).abs() < 1e-14,
                "{int:?}: q {} vs {want_q}",
                q[0]
            );
            assert!(
                (v[0] - want_v).abs() < 1e-14,
                "{int:?}: v {} vs {want_v}",
                v[0]
            );
        }
    }

    /// The names the app's menus show, one per scheme.
    #[test]
    fn every_scheme_has_its_name() {
        let names = Integrator::ALL.map(Integrator::name);
        assert_eq!(
            names,
            [
                "explicit Euler",
                "symplectic Euler",
                "velocity Verlet",
                "RK4"
            ]
        );
    }

    fn run(
        int: Integrator,
        sys: &impl SecondOrderSystem<f64>,
        q0: &[f64],
        v0: &[f64],
        dt: f64,
        t_end: f64,
    ) -> (Vec<f64>, Vec<f64>) {
        let (mut q, mut v) = (q0.to_vec(), v0.to_vec());
        let mut s = Scratch::default();
        let steps = (t_end / dt).round() as usize;
        for k in 0..steps {
            step(int, sys, k as f64 * dt, dt, &mut q, &mut v, &mut s).unwrap();
        }
        (q, v)
    }

    #[test]
    fn explicit_euler_follows_the_lecture_order() {
        // constant acceleration: closed forms of the two Euler variants after n steps
        let (n, dt) = (50usize, 0.02);
        let (q, v) = run(
            Integrator::ExplicitEuler,
            &FreeFall,
            &[0.0, 10.0],
            &[2.0, 5.0],
            dt,
            n as f64 * dt,
        );
        let nf = n as f64;
        assert!(
            (q[1] - (10.0 + nf * dt * 5.0 - 9.81 * dt * dt * nf * (nf - 1.0) / 2.0)).abs() < 1e-9
        );
        assert!((v[1] - (5.0 - 9.81 * nf * dt)).abs() < 1e-9);
        let (q, _) = run(
            Integrator::SymplecticEuler,
            &FreeFall,
            &[0.0, 10.0],
            &[2.0, 5.0],
            dt,
            nf * dt,
        );
        assert!(
            (q[1] - (10.0 + nf * dt * 5.0 - 9.81 * dt * dt * nf * (nf + 1.0) / 2.0)).abs() < 1e-9
        );
        // second-order schemes are exact for constant acceleration
        for int in [Integrator::VelocityVerlet, Integrator::Rk4] {
            let (q, _) = run(int, &FreeFall, &[0.0, 10.0], &[2.0, 5.0], dt, 1.0);
            assert!((q[1] - (10.0 + 5.0 - 0.5 * 9.81)).abs() < 1e-9, "{int:?}");
            assert!((q[0] - 2.0).abs() < 1e-9);
        }
    }

    #[test]
    fn convergence_orders_on_the_oscillator() {
        let osc = Oscillator(2.0);
        let exact = |t: f64| (2.0 * t).cos();
        for int in Integrator::ALL {
            let err = |dt: f64| (run(int, &osc, &[1.0], &[0.0], dt, 2.0).0[0] - exact(2.0)).abs();
            let (e1, e2) = (err(0.01), err(0.005));
            let ratio = e1 / e2;
            let want = 2f64.powi(int.order() as i32);
            assert!(
                (ratio / want - 1.0).abs() < 0.15,
                "{int:?}: error ratio {ratio}, expected ≈ {want}"
            );
        }
    }

    #[test]
    fn energy_explicit_grows_symplectic_stays_bounded() {
        let osc = Oscillator(1.0);
        let energy = |q: f64, v: f64| 0.5 * v * v + 0.5 * q * q;
        let (q, v) = run(Integrator::ExplicitEuler, &osc, &[1.0], &[0.0], 0.05, 100.0);
        assert!(
            energy(q[0], v[0]) > 1.5 * 0.5,
            "explicit Euler should gain energy"
        );
        let (mut q, mut v) = (vec![1.0], vec![0.0]);
        let mut s = Scratch::default();
        let mut max_dev: f64 = 0.0;
        for k in 0..20_000 {
            step(
                Integrator::SymplecticEuler,
                &osc,
                k as f64 * 0.05,
                0.05,
                &mut q,
                &mut v,
                &mut s,
            )
            .unwrap();
            max_dev = max_dev.max((energy(q[0], v[0]) - 0.5).abs());
        }
        assert!(
            max_dev < 0.05 * 0.5,
            "symplectic energy drifted by {max_dev}"
        );
    }

    #[test]
    fn bad_steps_are_errors_and_leave_the_state() {
        let (mut q, mut v) = (vec![1.0], vec![0.0]);
        let mut s = Scratch::default();
        let osc = Oscillator(1.0);
        for dt in [0.0, -1.0, f64::NAN, f64::INFINITY] {
            assert!(step(Integrator::Rk4, &osc, 0.0, dt, &mut q, &mut v, &mut s).is_err());
        }
        let mut short = vec![1.0, 2.0];
        assert!(step(Integrator::Rk4, &osc, 0.0, 0.1, &mut short, &mut v, &mut s).is_err());
        let huge = Oscillator(1e200);
        assert!(matches!(
            step(
                Integrator::ExplicitEuler,
                &huge,
                0.0,
                1.0,
                &mut q,
                &mut v,
                &mut s
            ),
            Err(SimError::Unstable { .. })
        ));
        assert_eq!((q[0], v[0]), (1.0, 0.0));
    }

    /// The scratch buffers carry nothing from one step to the next: a run that reuses one
    /// `Scratch` (and stops and resumes half-way) equals, bit for bit, a run with a fresh
    /// `Scratch` every step, for every scheme, on a coupled system whose scratch contents
    /// differ from step to step (a leak would show in the last bits).
    #[test]
    fn deterministic_bits() {
        struct Coupled;
        impl SecondOrderSystem<f64> for Coupled {
            fn dof(&self) -> usize {
                3
            }
            fn acceleration(&self, t: f64, q: &[f64], v: &[f64], a: &mut [f64]) {
                a[0] = -4.0 * q[0] + 0.3 * q[1] - 0.01 * v[0];
                a[1] = -q[1] + 0.5 * q[2].sin() + t.cos() * 0.1;
                a[2] = -9.0 * q[2] + q[0] * q[1];
            }
        }
        for int in Integrator::ALL {
            let (dt, n) = (0.01, 400);
            let (mut q1, mut v1) = (vec![0.3, -0.2, 1.0], vec![1.0, 0.0, -0.5]);
            let (mut q2, mut v2) = (q1.clone(), v1.clone());
            let mut shared = Scratch::default();
            for k in 0..n {
                let t = k as f64 * dt;
                step(int, &Coupled, t, dt, &mut q1, &mut v1, &mut shared).unwrap();
                step(
                    int,
                    &Coupled,
                    t,
                    dt,
                    &mut q2,
                    &mut v2,
                    &mut Scratch::default(),
                )
                .unwrap();
            }
            let bits = |x: &[f64]| x.iter().map(|v| v.to_bits()).collect::<Vec<_>>();
            assert_eq!(bits(&q1), bits(&q2), "{int:?}");
            assert_eq!(bits(&v1), bits(&v2), "{int:?}");
            assert!(q1.iter().all(|x| x.is_finite()) && q1 != vec![0.3, -0.2, 1.0]);
        }
    }

    proptest::proptest! {
        /// On a harmonic oscillator ω from random initial states: symplectic Euler and
        /// velocity Verlet keep the energy within a bound that does not grow with time.
        /// Symplectic Euler conserves H̃ = H − ½Δt·ω²·q·v exactly, and ½Δt·ω²|qv| ≤ (ωΔt/2)·H,
        /// so |H(t) − H(0)| ≤ ωΔt·H(0)/(1 − ωΔt/2), 10.5 % for ωΔt = 0.1; Verlet's deviation is
        /// second order, below (ωΔt)² = 1 %. Explicit Euler gains energy by exactly the factor
        /// 1 + (ωΔt)² every step. Each scheme's phase-space error falls with its order when Δt
        /// halves.
        #[test]
        fn energy_bounds_and_convergence_orders_from_random_states(
            q0 in -2.0f64..2.0,
            v0 in -2.0f64..2.0,
            omega in 0.5f64..3.0,
        ) {
            proptest::prop_assume!(q0.abs() + v0.abs() > 0.1);
            let osc = Oscillator(omega);
            let energy = |q: f64, v: f64| 0.5 * v * v + 0.5 * omega * omega * q * q;
            let e0 = energy(q0, v0);
            let dt = 0.1 / omega;
            for (int, bound) in [(Integrator::SymplecticEuler, 0.1 / 0.95), (Integrator::VelocityVerlet, 0.01)] {
                let (mut q, mut v) = (vec![q0], vec![v0]);
                let mut s = Scratch::default();
                let mut worst: f64 = 0.0;
                for k in 0..5000 {
                    step(int, &osc, k as f64 * dt, dt, &mut q, &mut v, &mut s).unwrap();
                    worst = worst.max((energy(q[0], v[0]) - e0).abs() / e0);
                }
                proptest::prop_assert!(worst <= bound, "{int:?}: energy off by {worst}");
            }
            let (q, v) = run(Integrator::ExplicitEuler, &osc, &[q0], &[v0], dt, 100.0 * dt);
            let want = e0 * (1.0 + 0.01f64).powi(100);
            proptest::prop_assert!((energy(q[0], v[0]) / want - 1.0).abs() < 1e-9);
            // the error is the largest phase-space distance √(Δq² + (Δv/ω)²) from the exact
            // solution q0 cos ωt + v0/ω sin ωt over [0, 2]: a single end time can fall where a
            // scheme's leading error term cancels (symplectic Euler at half periods)
            let exact = |t: f64| {
                let (c, sn) = ((omega * t).cos(), (omega * t).sin());
                (q0 * c + v0 / omega * sn, -q0 * omega * sn + v0 * c)
            };
            let sup_error = |int: Integrator, h: f64| {
                let (mut q, mut v) = (vec![q0], vec![v0]);
                let mut s = Scratch::default();
                let mut worst: f64 = 0.0;
                for k in 0..(2.0 / h).round() as usize {
                    step(int, &osc, k as f64 * h, h, &mut q, &mut v, &mut s).unwrap();
                    let (qe, ve) = exact((k + 1) as f64 * h);
                    worst = worst.max(((q[0] - qe).powi(2) + ((v[0] - ve) / omega).powi(2)).sqrt());
                }
                worst
            };
            for int in Integrator::ALL {
                let (e1, e2) = (sup_error(int, 0.01), sup_error(int, 0.005));
                proptest::prop_assume!(e2 > 1e-11);
                let order = (e1 / e2).log2();
                let want = int.order() as f64;
                proptest::prop_assert!((order - want).abs() < 0.35, "{int:?}: order {order}");
            }
        }
    }
}
