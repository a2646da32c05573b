//! Spring forces on the grid, in two passes that vectorise and parallelise without atomics:
//! 1. per spring offset, the force of every spring starting at particle a, into `fs[o][a]`;
//! 2. per particle, the sum of the springs that start at it minus those that end at it.

use cgar_math::Real;

use super::{Cloth, OFFSETS};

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
    pub implicit: super::implicit::ImplicitWork<S>,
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
        }
    }

    pub fn parallel(&self, n: usize) -> bool {
        cfg!(feature = "parallel") && !self.sequential && n >= PARALLEL_MIN_PARTICLES
    }
}

/// The springs (a, b) at grid offset (dr rows, dc columns): a = r·nx + c, b = a + dr·nx + dc.
pub(crate) fn springs_of(
    nx: usize,
    ny: usize,
    dr: usize,
    dc: isize,
) -> impl Iterator<Item = (usize, usize)> {
    let (c0, c1) = column_range(nx, dc);
    (0..ny.saturating_sub(dr)).flat_map(move |r| {
        (c0..c1).map(move |c| {
            let a = r * nx + c;
            let b = (r + dr) * nx + (c as isize + dc) as usize;
            (a, b)
        })
    })
}

/// Columns c with c + dc inside the grid.
pub(crate) fn column_range(nx: usize, dc: isize) -> (usize, usize) {
    if dc >= 0 {
        (0, nx.saturating_sub(dc as usize))
    } else {
        ((-dc) as usize, nx)
    }
}

/// Calls `kernel(o, row_start_a, row_start_b, len)` for every row of springs at every offset:
/// the springs a = row_start_a + t, b = row_start_b + t for t in 0..len.
pub(crate) fn for_each_spring_row(
    nx: usize,
    ny: usize,
    o: usize,
    mut kernel: impl FnMut(usize, usize, usize),
) {
    let (dr, dc, _) = OFFSETS[o];
    let (c0, c1) = column_range(nx, dc);
    for r in 0..ny.saturating_sub(dr) {
        let a0 = r * nx + c0;
        let b0 = (r + dr) * nx + (c0 as isize + dc) as usize;
        kernel(a0, b0, c1 - c0);
    }
}

/// The Hooke + damping force of each spring of one row: out = d̂ (k (l − l₀) + k_d d̂·(v_b − v_a)).
#[allow(clippy::too_many_arguments)]
#[inline]
fn spring_row<S: Real>(
    xa: [&[S]; 3],
    xb: [&[S]; 3],
    va: [&[S]; 3],
    vb: [&[S]; 3],
    rest: &[S],
    k: S,
    kd: S,
    out: [&mut [S]; 3],
) {
    let [o0, o1, o2] = out;
    let n = rest.len();
    for t in 0..n {
        let d0 = xb[0][t] - xa[0][t];
        let d1 = xb[1][t] - xa[1][t];
        let d2 = xb[2][t] - xa[2][t];
        let l = (d0 * d0 + d1 * d1 + d2 * d2).sqrt();
        // coincident particles exert no force (no direction), rather than NaN
        let inv = if l > S::ZERO { S::ONE / l } else { S::ZERO };
        let (n0, n1, n2) = (d0 * inv, d1 * inv, d2 * inv);
        let dv =
            (vb[0][t] - va[0][t]) * n0 + (vb[1][t] - va[1][t]) * n1 + (vb[2][t] - va[2][t]) * n2;
        let mag = k * (l - rest[t]) + kd * dv;
        o0[t] = n0 * mag;
        o1[t] = n1 * mag;
        o2[t] = n2 * mag;
    }
}

fn offset_forces<S: Real>(
    cloth_x: &[Vec<S>; 3],
    cloth_v: &[Vec<S>; 3],
    rest: &[S],
    nx: usize,
    ny: usize,
    o: usize,
    k: S,
    kd: S,
    fs: &mut [Vec<S>; 3],
) {
    let [f0, f1, f2] = fs;
    for_each_spring_row(nx, ny, o, |a0, b0, len| {
        fn sl<S>(v: &[S], s: usize, len: usize) -> &[S] {
            &v[s..s + len]
        }
        spring_row(
            [
                sl(&cloth_x[0], a0, len),
                sl(&cloth_x[1], a0, len),
                sl(&cloth_x[2], a0, len),
            ],
            [
                sl(&cloth_x[0], b0, len),
                sl(&cloth_x[1], b0, len),
                sl(&cloth_x[2], b0, len),
            ],
            [
                sl(&cloth_v[0], a0, len),
                sl(&cloth_v[1], a0, len),
                sl(&cloth_v[2], a0, len),
            ],
            [
                sl(&cloth_v[0], b0, len),
                sl(&cloth_v[1], b0, len),
                sl(&cloth_v[2], b0, len),
            ],
            &rest[a0..a0 + len],
            k,
            kd,
            [
                &mut f0[a0..a0 + len],
                &mut f1[a0..a0 + len],
                &mut f2[a0..a0 + len],
            ],
        );
    });
}

/// Pass 2 for one row r: out[c] = Σ_o fs[o][r·nx + c] − Σ_o fs[o][(r − dr)·nx + c − dc].
pub(crate) fn gather_row<S: Real>(fs: &[[Vec<S>; 3]; 6], nx: usize, r: usize, out: [&mut [S]; 3]) {
    let [g0, g1, g2] = out;
    let row = r * nx;
    for c in 0..nx {
        g0[c] = S::ZERO;
        g1[c] = S::ZERO;
        g2[c] = S::ZERO;
    }
    for (o, &(dr, dc, _)) in OFFSETS.iter().enumerate() {
        // springs starting here (invalid entries are zero)
        let s = &fs[o];
        for c in 0..nx {
            g0[c] = g0[c] + s[0][row + c];
            g1[c] = g1[c] + s[1][row + c];
            g2[c] = g2[c] + s[2][row + c];
        }
        // springs ending here: a = p − dr·nx − dc, needs column c − dc inside the grid
        if r >= dr {
            let (c0, c1) = if dc >= 0 {
                (dc as usize, nx)
            } else {
                (0, (nx as isize + dc) as usize)
            };
            let base = (r - dr) * nx;
            for c in c0..c1 {
                let a = base + (c as isize - dc) as usize;
                g0[c] = g0[c] - s[0][a];
                g1[c] = g1[c] - s[1][a];
                g2[c] = g2[c] - s[2][a];
            }
        }
    }
}

/// Gathers per-spring vectors `fs` into per-particle sums `f` (in parallel for big grids).
pub(crate) fn gather<S: Real>(
    fs: &[[Vec<S>; 3]; 6],
    f: &mut [Vec<S>; 3],
    nx: usize,
    ny: usize,
    parallel: bool,
) {
    let [f0, f1, f2] = f;
    #[cfg(feature = "parallel")]
    if parallel {
        use rayon::prelude::*;
        f0.par_chunks_mut(nx)
            .zip(f1.par_chunks_mut(nx))
            .zip(f2.par_chunks_mut(nx))
            .enumerate()
            .for_each(|(r, ((a, b), c))| gather_row(fs, nx, r, [a, b, c]));
        return;
    }
    let _ = parallel;
    for r in 0..ny {
        let rng = r * nx..(r + 1) * nx;
        gather_row(
            fs,
            nx,
            r,
            [&mut f0[rng.clone()], &mut f1[rng.clone()], &mut f2[rng]],
        );
    }
}

impl<S: Real> Cloth<S> {
    /// Spring forces (Hooke + damping) of the current state into `work.f`.
    pub(crate) fn spring_forces(&mut self) {
        let (nx, ny) = (self.nx, self.ny);
        let parallel = self.work.parallel(self.len());
        let kd = self.params.spring_damping;
        let ks: [S; 6] = core::array::from_fn(|o| self.params.stiffness(OFFSETS[o].2));
        let (x, v, rest) = (&self.x, &self.v, &self.rest);
        #[cfg(feature = "parallel")]
        if parallel {
            use rayon::prelude::*;
            self.work
                .fs
                .par_iter_mut()
                .enumerate()
                .for_each(|(o, fs)| offset_forces(x, v, &rest[o], nx, ny, o, ks[o], kd, fs));
            gather(&self.work.fs, &mut self.work.f, nx, ny, true);
            return;
        }
        for (o, fs) in self.work.fs.iter_mut().enumerate() {
            offset_forces(x, v, &rest[o], nx, ny, o, ks[o], kd, fs);
        }
        gather(&self.work.fs, &mut self.work.f, nx, ny, parallel);
    }

    /// One explicit (the lecture's order) or symplectic Euler step.
    pub(crate) fn explicit_step(&mut self, dt: S, symplectic: bool) {
        self.spring_forces();
        let g = self.params.gravity;
        let wind = self.params.wind;
        let drag = self.params.drag;
        let f = &self.work.f;
        for p in 0..self.len() {
            if self.pinned[p] {
                for c in 0..3 {
                    self.v[c][p] = S::ZERO;
                }
                continue;
            }
            let inv_m = S::ONE / self.mass[p];
            for c in 0..3 {
                let vc = self.v[c][p];
                let a = (f[c][p] + wind[c] - drag * vc) * inv_m + g[c];
                if symplectic {
                    let vn = vc + dt * a;
                    self.v[c][p] = vn;
                    self.x[c][p] = self.x[c][p] + dt * vn;
                } else {
                    self.x[c][p] = self.x[c][p] + dt * vc;
                    self.v[c][p] = vc + dt * a;
                }
            }
        }
    }
}
