//! Spring forces on the grid, in two passes that vectorise and parallelise without atomics:
//! 1. per spring offset, the force of every spring starting at particle a, into `fs[o][a]`;
//! 2. per particle, the sum of the springs that start at it minus those that end at it.

use cgar_math::Real;

use super::work::PARALLEL_MIN_PARTICLES;
use super::{Cloth, OFFSETS};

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
#[inline(never)] // a real call keeps the slices' no-alias guarantee, so the loop vectorises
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

/// Spring forces of the springs starting in `rows`, accumulated into `f` (zeroed first):
/// row by row, each offset's springs are evaluated into the short `tmp` row (in L1) and added
/// to their first particles and subtracted from their second.
#[allow(clippy::too_many_arguments)]
fn accumulate_band<S: Real>(
    x: &[Vec<S>; 3],
    v: &[Vec<S>; 3],
    rest: &[Vec<S>; 6],
    ks: &[S; 6],
    kd: S,
    nx: usize,
    ny: usize,
    rows: core::ops::Range<usize>,
    f: &mut [Vec<S>; 3],
    tmp: &mut [Vec<S>; 3],
) {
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
    for fc in f.iter_mut() {
        fc.fill(S::ZERO);
    }
    for (o, &(dr, dc, _)) in OFFSETS.iter().enumerate() {
        let (c0, c1) = column_range(nx, dc);
        let len = c1 - c0;
        for r in rows.start..rows.end.min(ny.saturating_sub(dr)) {
            let a0 = r * nx + c0;
            let b0 = (r + dr) * nx + (c0 as isize + dc) as usize;
            let [t0, t1, t2] = tmp;
            spring_row(
                [&x[0][a0..], &x[1][a0..], &x[2][a0..]],
                [&x[0][b0..], &x[1][b0..], &x[2][b0..]],
                [&v[0][a0..], &v[1][a0..], &v[2][a0..]],
                [&v[0][b0..], &v[1][b0..], &v[2][b0..]],
                &rest[o][a0..a0 + len],
                ks[o],
                kd,
                [&mut t0[..len], &mut t1[..len], &mut t2[..len]],
            );
            for c in 0..3 {
                add(&mut f[c][a0..a0 + len], &tmp[c][..len]);
                sub(&mut f[c][b0..b0 + len], &tmp[c][..len]);
            }
        }
    }
}

impl<S: Real> Cloth<S> {
    /// Spring forces (Hooke + damping) of the current state into `work.f`.
    ///
    /// Large grids are split into two bands of rows, each accumulated into its own buffer
    /// (on two threads with the `parallel` feature) and then added in a fixed order, so the
    /// result is the same bits whether or not the bands ran in parallel.
    pub(crate) fn spring_forces(&mut self) {
        let (nx, ny, n) = (self.nx, self.ny, self.len());
        let kd = self.params.spring_damping;
        let ks: [S; 6] = core::array::from_fn(|o| self.params.stiffness(OFFSETS[o].2));
        let banded = n >= PARALLEL_MIN_PARTICLES;
        let parallel = self.work.parallel(n);
        let (x, v, rest) = (&self.x, &self.v, &self.rest);
        let w = &mut self.work;
        for t in w.tmp.iter_mut().chain(w.tmp2.iter_mut()) {
            t.resize(nx, S::ZERO);
        }
        if !banded {
            accumulate_band(x, v, rest, &ks, kd, nx, ny, 0..ny, &mut w.f, &mut w.tmp);
            return;
        }
        for b in w.f2.iter_mut() {
            b.resize(n, S::ZERO);
        }
        let mid = ny / 2;
        let (f, f2, tmp, tmp2) = (&mut w.f, &mut w.f2, &mut w.tmp, &mut w.tmp2);
        let mut top = move || accumulate_band(x, v, rest, &ks, kd, nx, ny, 0..mid, f, tmp);
        let mut bottom = move || accumulate_band(x, v, rest, &ks, kd, nx, ny, mid..ny, f2, tmp2);
        #[cfg(feature = "parallel")]
        if parallel {
            rayon::join(top, bottom);
        } else {
            top();
            bottom();
        }
        #[cfg(not(feature = "parallel"))]
        {
            let _ = parallel;
            top();
            bottom();
        }
        for c in 0..3 {
            for (a, b) in w.f[c].iter_mut().zip(&w.f2[c]) {
                *a = *a + *b;
            }
        }
    }

    /// One explicit (the lecture's order) or symplectic Euler step into the work buffers.
    /// Per component and branch-free (pinned particles have 1/m = 0 and no gravity), so it
    /// vectorises.
    pub(crate) fn explicit_step(&mut self, dt: S, symplectic: bool) {
        self.spring_forces();
        let (g, wind, drag) = (self.params.gravity, self.params.wind, self.params.drag);
        let w = &mut self.work;
        let (inv_m, free) = (&w.inv_m, &w.free);
        for c in 0..3 {
            let n = inv_m.len();
            let (x, v) = (&self.x[c][..n], &self.v[c][..n]);
            let (xn, vn) = (&mut w.x_next[c][..n], &mut w.v_next[c][..n]);
            let (f, free) = (&w.f[c][..n], &free[..n]);
            integrate_component(
                x, v, f, inv_m, free, xn, vn, wind[c], g[c], drag, dt, symplectic,
            );
        }
    }
}

/// One component of the Euler update. A separate function so its slice arguments are known
/// not to alias, which lets the loops vectorise.
#[allow(clippy::too_many_arguments)]
#[inline(never)]
fn integrate_component<S: Real>(
    x: &[S],
    v: &[S],
    f: &[S],
    inv_m: &[S],
    free: &[S],
    xn: &mut [S],
    vn: &mut [S],
    wc: S,
    gc: S,
    drag: S,
    dt: S,
    symplectic: bool,
) {
    let n = x.len();
    let (v, f, inv_m, free, xn, vn) = (
        &v[..n],
        &f[..n],
        &inv_m[..n],
        &free[..n],
        &mut xn[..n],
        &mut vn[..n],
    );
    // two loops instead of a branch inside one, so each vectorises
    if symplectic {
        for p in 0..n {
            let a = (f[p] + wc - drag * v[p]) * inv_m[p] + gc * free[p];
            let v_new = (v[p] + dt * a) * free[p];
            vn[p] = v_new;
            xn[p] = x[p] + dt * v_new;
        }
    } else {
        for p in 0..n {
            let a = (f[p] + wc - drag * v[p]) * inv_m[p] + gc * free[p];
            let v_old = v[p] * free[p];
            vn[p] = (v[p] + dt * a) * free[p];
            xn[p] = x[p] + dt * v_old;
        }
    }
}
