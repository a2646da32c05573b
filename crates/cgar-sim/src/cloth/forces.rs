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
    /// The next (or, after the swap, the previous) positions and velocities.
    pub x_next: [Vec<S>; 3],
    /// See `x_next`.
    pub v_next: [Vec<S>; 3],
    /// 1/m, zero for pinned particles (refreshed every step: pins and masses may change).
    pub inv_m: Vec<S>,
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
    // Re-slice everything to exactly n so the loop has no bounds checks and vectorises.
    let (xa0, xa1, xa2) = (&xa[0][..n], &xa[1][..n], &xa[2][..n]);
    let (xb0, xb1, xb2) = (&xb[0][..n], &xb[1][..n], &xb[2][..n]);
    let (va0, va1, va2) = (&va[0][..n], &va[1][..n], &va[2][..n]);
    let (vb0, vb1, vb2) = (&vb[0][..n], &vb[1][..n], &vb[2][..n]);
    let (o0, o1, o2) = (&mut o0[..n], &mut o1[..n], &mut o2[..n]);
    for t in 0..n {
        let d0 = xb0[t] - xa0[t];
        let d1 = xb1[t] - xa1[t];
        let d2 = xb2[t] - xa2[t];
        let l = (d0 * d0 + d1 * d1 + d2 * d2).sqrt();
        // coincident particles exert no force (no direction), rather than NaN
        let inv = if l > S::ZERO { S::ONE / l } else { S::ZERO };
        let (n0, n1, n2) = (d0 * inv, d1 * inv, d2 * inv);
        let dv = (vb0[t] - va0[t]) * n0 + (vb1[t] - va1[t]) * n1 + (vb2[t] - va2[t]) * n2;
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
    let (g0, g1, g2) = (&mut g0[..nx], &mut g1[..nx], &mut g2[..nx]);
    let row = r * nx;
    g0.fill(S::ZERO);
    g1.fill(S::ZERO);
    g2.fill(S::ZERO);
    fn add<S: Real>(dst: &mut [S], src: &[S]) {
        for (d, s) in dst.iter_mut().zip(src) {
            *d = *d + *s;
        }
    }
    fn sub<S: Real>(dst: &mut [S], src: &[S]) {
        for (d, s) in dst.iter_mut().zip(src) {
            *d = *d - *s;
        }
    }
    for (o, &(dr, dc, _)) in OFFSETS.iter().enumerate() {
        // springs starting here (invalid entries are zero)
        let s = &fs[o];
        add(g0, &s[0][row..row + nx]);
        add(g1, &s[1][row..row + nx]);
        add(g2, &s[2][row..row + nx]);
        // springs ending here: a = p − dr·nx − dc, needs column c − dc inside the grid
        if r >= dr {
            let (c0, c1) = if dc >= 0 {
                (dc as usize, nx)
            } else {
                (0, (nx as isize + dc) as usize)
            };
            let a0 = (r - dr) * nx + (c0 as isize - dc) as usize;
            let len = c1 - c0;
            sub(&mut g0[c0..c1], &s[0][a0..a0 + len]);
            sub(&mut g1[c0..c1], &s[1][a0..a0 + len]);
            sub(&mut g2[c0..c1], &s[2][a0..a0 + len]);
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

    /// One explicit (the lecture's order) or symplectic Euler step into the work buffers.
    /// Per component and branch-free (pinned particles have 1/m = 0 and no gravity), so it
    /// vectorises.
    pub(crate) fn explicit_step(&mut self, dt: S, symplectic: bool) {
        self.spring_forces();
        self.update_inverse_masses();
        let (g, wind, drag) = (self.params.gravity, self.params.wind, self.params.drag);
        let w = &mut self.work;
        let inv_m = &w.inv_m;
        for c in 0..3 {
            let n = inv_m.len();
            let (x, v) = (&self.x[c][..n], &self.v[c][..n]);
            let (xn, vn) = (&mut w.x_next[c][..n], &mut w.v_next[c][..n]);
            let f = &w.f[c][..n];
            for p in 0..n {
                let im = inv_m[p];
                let free = if im > S::ZERO { S::ONE } else { S::ZERO };
                let a = (f[p] + wind[c] - drag * v[p]) * im + g[c] * free;
                let v_new = (v[p] + dt * a) * free;
                vn[p] = v_new;
                xn[p] = x[p] + dt * if symplectic { v_new } else { v[p] * free };
            }
        }
    }
}
