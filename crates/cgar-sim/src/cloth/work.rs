//! The scratch buffers of a cloth, allocated once and reused by every step: the explicit
//! spring passes' (`forces`) and the implicit solver's (`implicit`). They live here, apart from
//! the code that fills them, so that neither of those modules has to import the other's types.

use cgar_math::Real;

/// Grids with at least this many particles use rayon (with the `parallel` feature).
pub(crate) const PARALLEL_MIN_PARTICLES: usize = 64 * 64;

/// Scratch buffers of a cloth, allocated once.
#[derive(Debug, Clone)]
pub(crate) struct Work<S> {
    /// Per-spring vectors: `fs[o][component][a]`. Entries of invalid springs stay zero.
    pub fs: [[Vec<S>; 3]; 6],
    /// Per-particle sums.
    pub f: [Vec<S>; 3],
    /// Run on the calling thread only (tests compare the two paths).
    pub sequential: bool,
    /// Implicit-solver buffers, sized on first use.
    pub implicit: ImplicitWork<S>,
    /// The next (or, after the swap, the previous) positions and velocities.
    pub x_next: [Vec<S>; 3],
    /// See `x_next`.
    pub v_next: [Vec<S>; 3],
    /// 1/m, zero for pinned particles (kept current by `Cloth::set_pinned`).
    pub inv_m: Vec<S>,
    /// 1 for free particles, 0 for pinned ones.
    pub free: Vec<S>,
    /// Second band's force sums (banded grids only).
    pub f2: [Vec<S>; 3],
    /// Row scratch of the two bands.
    pub tmp: [Vec<S>; 3],
    /// See `tmp`.
    pub tmp2: [Vec<S>; 3],
}

impl<S: Real> Work<S> {
    pub fn new(n: usize) -> Self {
        let z = || vec![S::ZERO; n];
        let three = || [z(), z(), z()];
        Self {
            fs: [three(), three(), three(), three(), three(), three()],
            f: three(),
            sequential: false,
            implicit: Default::default(),
            x_next: three(),
            v_next: three(),
            inv_m: z(),
            free: z(),
            f2: [Vec::new(), Vec::new(), Vec::new()],
            tmp: [Vec::new(), Vec::new(), Vec::new()],
            tmp2: [Vec::new(), Vec::new(), Vec::new()],
        }
    }

    pub fn parallel(&self, n: usize) -> bool {
        cfg!(feature = "parallel") && !self.sequential && n >= PARALLEL_MIN_PARTICLES
    }
}

/// Buffers of the implicit solver.
#[derive(Debug, Clone)]
pub(crate) struct ImplicitWork<S> {
    /// Per spring: α, β and the unit direction n (5 values) at `[o][k][a]`.
    pub blocks: Vec<[Vec<S>; 5]>,
    pub rhs: [Vec<S>; 3],
    pub dv: [Vec<S>; 3],
    pub r: [Vec<S>; 3],
    pub z: [Vec<S>; 3],
    pub p: [Vec<S>; 3],
    pub ap: [Vec<S>; 3],
    pub diag: [Vec<S>; 3],
}

fn zeros<S: Real>(n: usize) -> [Vec<S>; 3] {
    [vec![S::ZERO; n], vec![S::ZERO; n], vec![S::ZERO; n]]
}

impl<S: Real> Default for ImplicitWork<S> {
    fn default() -> Self {
        Self {
            blocks: Vec::new(),
            rhs: zeros(0),
            dv: zeros(0),
            r: zeros(0),
            z: zeros(0),
            p: zeros(0),
            ap: zeros(0),
            diag: zeros(0),
        }
    }
}

impl<S: Real> ImplicitWork<S> {
    pub fn ensure(&mut self, n: usize) {
        if self.rhs[0].len() != n || self.blocks.is_empty() {
            self.blocks = (0..6)
                .map(|_| core::array::from_fn(|_| vec![S::ZERO; n]))
                .collect();
            self.rhs = zeros(n);
            self.dv = zeros(n);
            self.r = zeros(n);
            self.z = zeros(n);
            self.p = zeros(n);
            self.ap = zeros(n);
            self.diag = zeros(n);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn threads_from_a_64_by_64_grid_on_unless_told_otherwise() {
        let mut w = Work::<f64>::new(4);
        // the documented threshold, 64 × 64 = 4096 particles
        assert!(!w.parallel(4095));
        assert_eq!(w.parallel(4096), cfg!(feature = "parallel"));
        assert_eq!(w.parallel(10_000), cfg!(feature = "parallel"));
        w.sequential = true;
        assert!(!w.parallel(4096));
        assert!(!w.parallel(10_000));
    }

    #[test]
    fn the_implicit_buffers_follow_the_particle_count() {
        let mut w = ImplicitWork::<f32>::default();
        let lengths = |w: &ImplicitWork<f32>| {
            let mut l: Vec<usize> = [&w.rhs, &w.dv, &w.r, &w.z, &w.p, &w.ap, &w.diag]
                .iter()
                .flat_map(|v| v.iter().map(Vec::len))
                .collect();
            l.extend(w.blocks.iter().flat_map(|b| b.iter().map(Vec::len)));
            l
        };
        w.ensure(5);
        assert_eq!(w.blocks.len(), 6);
        assert_eq!(lengths(&w), vec![5; 7 * 3 + 6 * 5]);
        // the same count keeps what the buffers hold; another count makes them anew
        w.dv[0][2] = 1.5;
        w.ensure(5);
        assert_eq!(w.dv[0][2], 1.5);
        w.ensure(7);
        assert_eq!(lengths(&w), vec![7; 7 * 3 + 6 * 5]);
        assert!(w.dv[0].iter().all(|&x| x == 0.0));
    }
}
