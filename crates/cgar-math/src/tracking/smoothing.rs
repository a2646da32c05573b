//! The 1€ filter against tracking jitter (G. Casiez, N. Roussel, D. Vogel, "1€ Filter: A
//! Simple Speed-based Low-pass Filter for Noisy Input in Interactive Systems", CHI 2012): a
//! first-order low-pass whose cutoff rises with the signal's speed, so a still marker is
//! smoothed hard and a moving one follows with little lag.
//!
//! Per sample with period Tₑ: the speed is the difference quotient low-passed at
//! `derivative_cutoff`; the cutoff is f_c = `min_cutoff` + β·|speed|; the output is
//! x̂ = x̂ + α(x − x̂) with α = 1 / (1 + τ/Tₑ), τ = 1/(2π f_c). On a steady ramp the output
//! trails the input by exactly τ seconds ([`OneEuroFilter::lag`]).

// `!(x > 0.0)` is meant: NaN fails it.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use glam::{DQuat, DVec3};

use super::pose::Pose;
use crate::error::{MathError, Result};

/// Parameters of the 1€ filter.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct OneEuroParams {
    /// Cutoff frequency at rest, Hz: lower smooths more and lags more. Default 1.0.
    pub min_cutoff: f64,
    /// How fast the cutoff rises with speed, Hz per (unit/s): higher lags less when moving.
    /// Default 0.5 (for metres and radians at hand speeds).
    pub beta: f64,
    /// Cutoff of the speed estimate, Hz. Default 1.0.
    pub derivative_cutoff: f64,
}

impl Default for OneEuroParams {
    fn default() -> Self {
        Self {
            min_cutoff: 1.0,
            beta: 0.5,
            derivative_cutoff: 1.0,
        }
    }
}

impl OneEuroParams {
    fn check(&self) -> Result<()> {
        for (name, v) in [
            ("min_cutoff", self.min_cutoff),
            ("derivative_cutoff", self.derivative_cutoff),
        ] {
            if !(v > 0.0 && v.is_finite()) {
                return Err(MathError::InvalidParameter {
                    name,
                    value: v,
                    reason: "a cutoff must be a positive, finite frequency in Hz",
                });
            }
        }
        if !(self.beta >= 0.0 && self.beta.is_finite()) {
            return Err(MathError::InvalidParameter {
                name: "beta",
                value: self.beta,
                reason: "must be finite and ≥ 0",
            });
        }
        Ok(())
    }
}

fn alpha(cutoff: f64, dt: f64) -> f64 {
    let tau = 1.0 / (std::f64::consts::TAU * cutoff);
    1.0 / (1.0 + tau / dt)
}

/// The 1€ filter of one scalar signal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OneEuroFilter {
    params: OneEuroParams,
    /// (output, speed estimate, previous raw sample).
    state: Option<(f64, f64, f64)>,
    cutoff: f64,
}

impl OneEuroFilter {
    /// A filter that has seen nothing yet.
    pub fn new(params: OneEuroParams) -> Result<Self> {
        params.check()?;
        Ok(Self {
            params,
            state: None,
            cutoff: params.min_cutoff,
        })
    }

    /// Filters sample `x` taken `dt` seconds after the previous one (the first sample passes
    /// through).
    pub fn filter(&mut self, x: f64, dt: f64) -> Result<f64> {
        if !x.is_finite() {
            return Err(MathError::NonFinite {
                what: "filtered sample",
            });
        }
        if !(dt > 0.0 && dt.is_finite()) {
            return Err(MathError::InvalidParameter {
                name: "dt",
                value: dt,
                reason: "the time between samples must be positive and finite",
            });
        }
        let Some((prev, prev_speed, prev_raw)) = self.state else {
            self.state = Some((x, 0.0, x));
            return Ok(x);
        };
        // the signal's own difference quotient: against the previous output instead, the
        // speed would include the filter's own catching up
        let raw_speed = (x - prev_raw) / dt;
        let speed =
            prev_speed + alpha(self.params.derivative_cutoff, dt) * (raw_speed - prev_speed);
        self.cutoff = self.params.min_cutoff + self.params.beta * speed.abs();
        let out = prev + alpha(self.cutoff, dt) * (x - prev);
        self.state = Some((out, speed, x));
        Ok(out)
    }

    /// The lag the filter adds now, seconds: τ = 1/(2π f_c) at the current cutoff (what a
    /// steady ramp trails by).
    pub fn lag(&self) -> f64 {
        1.0 / (std::f64::consts::TAU * self.cutoff)
    }

    /// Forgets the signal (the next sample passes through), e.g. when tracking is lost.
    pub fn reset(&mut self) {
        self.state = None;
        self.cutoff = self.params.min_cutoff;
    }
}

/// The 1€ filter on a pose: the translation per axis, the rotation's quaternion per
/// component (kept in one hemisphere) and renormalised.
#[derive(Debug, Clone, PartialEq)]
pub struct PoseFilter {
    translation: [OneEuroFilter; 3],
    rotation: [OneEuroFilter; 4],
    last_quat: Option<DQuat>,
}

impl PoseFilter {
    /// A filter that has seen nothing yet.
    pub fn new(params: OneEuroParams) -> Result<Self> {
        let f = OneEuroFilter::new(params)?;
        Ok(Self {
            translation: [f; 3],
            rotation: [f; 4],
            last_quat: None,
        })
    }

    /// Filters a pose `dt` seconds after the previous one.
    pub fn filter(&mut self, pose: &Pose, dt: f64) -> Result<Pose> {
        if !(pose.translation.is_finite() && pose.rotation.is_finite()) {
            return Err(MathError::NonFinite {
                what: "filtered pose",
            });
        }
        let mut q = DQuat::from_mat3(&pose.rotation).normalize();
        if let Some(last) = self.last_quat
            && last.dot(q) < 0.0
        {
            q = -q;
        }
        let t = pose.translation;
        let mut out_t = [0.0; 3];
        for (i, (f, x)) in self.translation.iter_mut().zip([t.x, t.y, t.z]).enumerate() {
            out_t[i] = f.filter(x, dt)?;
        }
        let mut out_q = [0.0; 4];
        for (i, (f, x)) in self
            .rotation
            .iter_mut()
            .zip([q.x, q.y, q.z, q.w])
            .enumerate()
        {
            out_q[i] = f.filter(x, dt)?;
        }
        let smoothed = DQuat::from_xyzw(out_q[0], out_q[1], out_q[2], out_q[3]).normalize();
        self.last_quat = Some(q);
        Ok(Pose {
            rotation: glam::DMat3::from_quat(smoothed),
            translation: DVec3::from_array(out_t),
        })
    }

    /// The largest lag of its seven filters (translation and rotation), seconds.
    pub fn lag(&self) -> f64 {
        self.translation
            .iter()
            .chain(&self.rotation)
            .map(OneEuroFilter::lag)
            .fold(0.0, f64::max)
    }

    /// Forgets the pose.
    pub fn reset(&mut self) {
        self.translation.iter_mut().for_each(OneEuroFilter::reset);
        self.rotation.iter_mut().for_each(OneEuroFilter::reset);
        self.last_quat = None;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// On a ramp x = v·t the speed estimate settles at v, the cutoff at min + β·v, and the
    /// output trails by τ = 1/(2π f_c) seconds: with α = 1/(1 + τ/Tₑ) the steady error of
    /// x̂ₙ = x̂ₙ₋₁ + α(xₙ − x̂ₙ₋₁) is v·Tₑ(1 − α)/α = v·τ.
    #[test]
    fn a_ramp_trails_by_tau() {
        let p = OneEuroParams {
            min_cutoff: 1.0,
            beta: 0.2,
            derivative_cutoff: 1.0,
        };
        let mut f = OneEuroFilter::new(p).unwrap();
        let (v, dt) = (2.0, 1.0 / 60.0);
        let mut out = 0.0;
        let mut x = 0.0;
        for n in 0..2000 {
            x = v * n as f64 * dt;
            out = f.filter(x, dt).unwrap();
        }
        let fc = 1.0 + 0.2 * 2.0;
        let tau = 1.0 / (std::f64::consts::TAU * fc);
        assert!((f.lag() - tau).abs() < 1e-9, "{} vs {tau}", f.lag());
        assert!(
            ((x - out) / v - tau).abs() < 1e-9,
            "{} vs {tau}",
            (x - out) / v
        );
    }

    /// Three samples by hand (min_cutoff 1 Hz, β = 0.5, derivative cutoff 1 Hz, Tₑ = 0.1 s):
    /// 0 passes through; at 1 the raw speed is 10/s, α_d = 1/(1 + 1/(0.2π)) = 0.385869, the
    /// speed estimate 3.85869/s, f_c = 1 + 0.5·3.85869 = 2.929348 Hz, α = 1/(1 + 1/(0.2π·f_c))
    /// = 0.647957 and the output 0.647957; at 1 again the raw speed (against the raw 1, not
    /// the output) is 0, the estimate 3.85869·(1 − α_d) = 2.369742, f_c = 2.184871 and the
    /// output 0.647957 + α(2.184871)·0.352043.
    #[test]
    fn three_samples_by_hand() {
        let mut f = OneEuroFilter::new(OneEuroParams::default()).unwrap();
        let dt = 0.1;
        let a = |fc: f64| 1.0 / (1.0 + 1.0 / (std::f64::consts::TAU * fc * dt));
        assert_eq!(f.filter(0.0, dt).unwrap(), 0.0);
        let ad = a(1.0);
        assert!((ad - 0.385869).abs() < 1e-6);
        let s1 = ad * 10.0;
        let fc1 = 1.0 + 0.5 * s1;
        let y1 = a(fc1);
        assert!((y1 - 0.647957).abs() < 1e-6, "{y1}");
        assert!((f.filter(1.0, dt).unwrap() - y1).abs() < 1e-12);
        assert!((f.lag() - 1.0 / (std::f64::consts::TAU * fc1)).abs() < 1e-12);
        let s2 = s1 * (1.0 - ad);
        let fc2 = 1.0 + 0.5 * s2;
        assert!((s2 - 2.369742).abs() < 1e-6 && (fc2 - 2.184871).abs() < 1e-6);
        let y2 = y1 + a(fc2) * (1.0 - y1);
        assert!((f.filter(1.0, dt).unwrap() - y2).abs() < 1e-12);
        // falling: the speed's magnitude raises the cutoff as a rise does
        let mut g = OneEuroFilter::new(OneEuroParams::default()).unwrap();
        g.filter(0.0, dt).unwrap();
        assert!((g.filter(-1.0, dt).unwrap() + y1).abs() < 1e-12);
        // reset: the next sample passes through and the lag is back at 1/(2π·1 Hz)
        f.reset();
        assert_eq!(f.filter(7.0, dt).unwrap(), 7.0);
        assert!((f.lag() - 1.0 / std::f64::consts::TAU).abs() < 1e-15);
    }

    /// A constant passes unchanged; the first sample passes through; noise on a still signal
    /// is reduced (σ of the output well below the input's).
    #[test]
    fn still_signals_are_smoothed() {
        let mut f = OneEuroFilter::new(OneEuroParams::default()).unwrap();
        assert_eq!(f.filter(5.0, 0.01).unwrap(), 5.0);
        for _ in 0..10 {
            assert_eq!(f.filter(5.0, 0.01).unwrap(), 5.0);
        }
        let mut rng = crate::random::SplitMix64::new(4);
        f.reset();
        let (mut sin, mut sout) = (0.0, 0.0);
        for n in 0..3000 {
            let x = 0.001 * rng.normal_f64();
            let y = f.filter(x, 1.0 / 60.0).unwrap();
            if n > 100 {
                sin += x * x;
                sout += y * y;
            }
        }
        assert!(sout < 0.2 * sin, "{sout} vs {sin}");
    }

    #[test]
    fn poses_are_filtered_and_stay_rotations() {
        let mut f = PoseFilter::new(OneEuroParams::default()).unwrap();
        let a = Pose {
            rotation: glam::DMat3::from_rotation_y(0.3),
            translation: DVec3::new(0.0, 0.0, 0.5),
        };
        assert_eq!(f.filter(&a, 0.02).unwrap().translation, a.translation);
        let b = Pose {
            rotation: glam::DMat3::from_rotation_y(0.5),
            translation: DVec3::new(0.1, 0.0, 0.5),
        };
        let out = f.filter(&b, 0.02).unwrap();
        let angle = out.rotation_angle_to(&a);
        assert!(angle > 0.0 && angle < 0.2, "between the two: {angle}");
        assert!(out.translation.x > 0.0 && out.translation.x < 0.1);
        let r = out.rotation;
        assert!((r.transpose() * r - glam::DMat3::IDENTITY).abs_diff_eq(glam::DMat3::ZERO, 1e-12));
        assert!(f.lag() > 0.0);
        // reset: the next pose passes through, however far it is from the last
        f.reset();
        let back = f.filter(&a, 0.02).unwrap();
        assert_eq!(back.translation, a.translation);
        assert!(back.rotation_angle_to(&a) < 1e-12);
        // and every filter is back at the resting cutoff: τ = 1/(2π · 1 Hz)
        assert!((f.lag() - 1.0 / std::f64::consts::TAU).abs() < 1e-15);
    }

    /// A turn about y growing from 4.4 to 5.0 rad: where cos θ turns positive (θ > 3π/2 = 4.71)
    /// glam's `from_mat3` moves from its y-dominant to its w-dominant case and the quaternion
    /// comes back with w > 0, in the other hemisphere from the last one (q and −q are one
    /// rotation); averaged as they are the components would cancel. Kept in one hemisphere,
    /// each output lies between the inputs.
    #[test]
    fn turns_past_three_halves_pi_stay_in_one_hemisphere() {
        let mut f = PoseFilter::new(OneEuroParams::default()).unwrap();
        let pose = |angle: f64| Pose {
            rotation: glam::DMat3::from_rotation_y(angle),
            translation: DVec3::new(0.0, 0.0, 1.0),
        };
        let mut last = pose(4.4);
        f.filter(&last, 1.0 / 30.0).unwrap();
        let mut flipped = false;
        for angle in [4.5, 4.6, 4.7, 4.8, 4.9, 5.0] {
            let (a, b) = (
                glam::DQuat::from_mat3(&pose(angle - 0.1).rotation),
                glam::DQuat::from_mat3(&pose(angle).rotation),
            );
            flipped |= a.dot(b) < 0.0;
            let now = pose(angle);
            let out = f.filter(&now, 1.0 / 30.0).unwrap();
            let (to_last, to_now) = (out.rotation_angle_to(&last), out.rotation_angle_to(&now));
            // on the arc from the last output's side to the new input: no farther than 0.3 rad
            // from either, the turn's axis still y
            assert!(to_now < 0.3 && to_last < 0.3, "{angle}: {to_last} {to_now}");
            assert!((out.rotation * DVec3::Y - DVec3::Y).length() < 1e-12);
            last = out;
        }
        assert!(flipped, "the sweep must cross glam's change of hemisphere");
    }

    /// A pose with a NaN in its translation or rotation is refused as a pose.
    #[test]
    fn non_finite_poses_are_refused() {
        let mut f = PoseFilter::new(OneEuroParams::default()).unwrap();
        let mut bad = Pose::IDENTITY;
        bad.translation.y = f64::NAN;
        let mut turned = Pose::IDENTITY;
        turned.rotation.y_axis.z = f64::INFINITY;
        for p in [bad, turned] {
            assert!(matches!(
                f.filter(&p, 0.1),
                Err(MathError::NonFinite {
                    what: "filtered pose"
                })
            ));
        }
    }

    #[test]
    fn bad_filter_input_is_refused() {
        for p in [
            OneEuroParams {
                min_cutoff: 0.0,
                ..Default::default()
            },
            OneEuroParams {
                beta: f64::NAN,
                ..Default::default()
            },
            OneEuroParams {
                derivative_cutoff: f64::INFINITY,
                ..Default::default()
            },
            OneEuroParams {
                beta: -0.1,
                ..Default::default()
            },
            OneEuroParams {
                beta: f64::INFINITY,
                ..Default::default()
            },
        ] {
            assert!(OneEuroFilter::new(p).is_err());
        }
        let mut f = OneEuroFilter::new(OneEuroParams::default()).unwrap();
        assert!(f.filter(f64::NAN, 0.1).is_err());
        assert!(f.filter(1.0, 0.0).is_err());
        assert!(f.filter(1.0, -1.0).is_err());
    }
}
