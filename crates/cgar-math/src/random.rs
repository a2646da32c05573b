//! The project's one random generator: SplitMix64 (Steele, Lea & Flood 2014, as in Vigna's
//! reference code). Tiny, seedable and the same on every platform, so a seed names a run: the
//! particle emitters, the AR scene's views and noise, and the tests' random cases all draw from
//! it. Not for cryptography.
//!
//! ```
//! use cgar_math::random::SplitMix64;
//! let mut a = SplitMix64::new(7);
//! let mut b = SplitMix64::new(7);
//! assert_eq!(a.next_u64(), b.next_u64()); // equal seeds, equal streams
//! let x = a.next_f64();
//! assert!((0.0..1.0).contains(&x));
//! ```

/// SplitMix64: a 64-bit state advanced by the golden-ratio increment and mixed by two
/// multiply–xorshift rounds.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// A generator from a seed (any value, zero included).
    pub fn new(seed: u64) -> Self {
        Self(seed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    /// Uniform in [0, 1), from the top 53 bits.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [0, 1), from the top 24 bits.
    pub fn next_f32(&mut self) -> f32 {
        (self.next_u64() >> 40) as f32 / (1u64 << 24) as f32
    }

    /// Uniform in [lo, hi).
    pub fn range_f64(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next_f64()
    }

    /// Uniform in [lo, hi).
    pub fn range_f32(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * self.next_f32()
    }

    /// Uniform in 0..n (Lemire's multiply-shift; 0 when `n` is 0).
    pub fn below(&mut self, n: usize) -> usize {
        ((self.next_u64() as u128 * n as u128) >> 64) as usize
    }

    /// Standard normal (Box–Muller, one of the pair; two draws per call).
    pub fn normal_f64(&mut self) -> f64 {
        let u = self.next_f64().max(1e-300);
        (-2.0 * u.ln()).sqrt() * (std::f64::consts::TAU * self.next_f64()).cos()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The first outputs for seed 1234567, as listed by Rosetta Code's "Pseudo-random numbers/Splitmix64" task.
    #[test]
    fn matches_the_reference_stream() {
        let mut r = SplitMix64::new(1234567);
        let expect: [u64; 5] = [
            6457827717110365317,
            3203168211198807973,
            9817491932198370423,
            4593380528125082431,
            16408922859458223821,
        ];
        for e in expect {
            assert_eq!(r.next_u64(), e);
        }
    }

    #[test]
    fn floats_stay_in_their_ranges_and_spread() {
        let mut r = SplitMix64::new(3);
        let n = 20_000;
        let (mut s64, mut s32, mut sn, mut sn2) = (0.0, 0.0, 0.0, 0.0);
        for _ in 0..n {
            let a = r.next_f64();
            assert!((0.0..1.0).contains(&a));
            s64 += a;
            let b = r.next_f32();
            assert!((0.0..1.0).contains(&b));
            s32 += b as f64;
            let c = r.range_f64(-2.0, 3.0);
            assert!((-2.0..3.0).contains(&c));
            let d = r.range_f32(-1.0, 1.0);
            assert!((-1.0..1.0).contains(&d));
            assert!(r.below(7) < 7);
            let g = r.normal_f64();
            sn += g;
            sn2 += g * g;
        }
        assert_eq!(r.below(0), 0);
        let mut counts = [0usize; 4];
        for _ in 0..4000 {
            counts[r.below(4)] += 1;
        }
        // each bucket within ~6σ of 1000 (σ = √(4000·¼·¾) ≈ 27)
        assert!(counts.iter().all(|&c| c.abs_diff(1000) < 165), "{counts:?}");
        let n = n as f64;
        // means within ~5 standard errors of 1/2 (σ = 1/√12) and of the normal's 0 and 1
        assert!((s64 / n - 0.5).abs() < 5.0 * 0.2887 / n.sqrt());
        assert!((s32 / n - 0.5).abs() < 5.0 * 0.2887 / n.sqrt());
        assert!((sn / n).abs() < 5.0 / n.sqrt());
        assert!((sn2 / n - 1.0).abs() < 5.0 * 2f64.sqrt() / n.sqrt());
    }
}
