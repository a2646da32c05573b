//! Backward Euler for cloth (Baraff & Witkin 1998, "Large Steps in Cloth Simulation"):
//!
//! (M − h ∂f/∂v − h² ∂f/∂x) Δv = h (f₀ + h ∂f/∂x v₀),  v ← v + Δv,  x ← x + h v.
//!
//! For a spring with direction n, length l and rest length l₀ the stiffness block is
//! K = k [s (I − nnᵀ) + nnᵀ] with s = max(0, 1 − l₀/l) (the compressive part is dropped so the
//! matrix stays positive definite, as is usual), and damping adds k_d nnᵀ. The system matrix is
//! assembled implicitly: each spring contributes J = h k_d nnᵀ + h² K = α I + β nnᵀ to the
//! graph Laplacian, and conjugate gradients with a Jacobi preconditioner solve it matrix-free.
//! Pinned particles are handled by filtering (their Δv is held at zero).

use cgar_math::Real;

use super::forces::{for_each_spring_row, gather};
use super::work::ImplicitWork;
use super::{Cloth, OFFSETS};
use crate::error::{Result, SimError};

fn dot<S: Real>(a: &[Vec<S>; 3], b: &[Vec<S>; 3]) -> f64 {
    let mut s = 0.0;
    for c in 0..3 {
        for (x, y) in a[c].iter().zip(&b[c]) {
            s += (*x * *y).to_f64();
        }
    }
    s
}

impl<S: Real> Cloth<S> {
    /// ap = A p for the implicit system (pinned rows filtered out).
    fn apply_system(&mut self, h: S) {
        let (nx, ny, n) = (self.nx, self.ny, self.len());
        let parallel = self.work.parallel(n);
        let w = &mut self.work;
        let input = &w.implicit.p;
        // per spring t = J (x_a − x_b) = α d + β n (n·d)
        for (o, fs) in w.fs.iter_mut().enumerate() {
            let blk = &w.implicit.blocks[o];
            let [f0, f1, f2] = fs;
            for_each_spring_row(nx, ny, o, |a0, b0, len| {
                for t in 0..len {
                    let (a, b) = (a0 + t, b0 + t);
                    let d = [
                        input[0][a] - input[0][b],
                        input[1][a] - input[1][b],
                        input[2][a] - input[2][b],
                    ];
                    let (alpha, beta) = (blk[0][a], blk[1][a]);
                    let nd = blk[2][a] * d[0] + blk[3][a] * d[1] + blk[4][a] * d[2];
                    f0[a] = alpha * d[0] + beta * blk[2][a] * nd;
                    f1[a] = alpha * d[1] + beta * blk[3][a] * nd;
                    f2[a] = alpha * d[2] + beta * blk[4][a] * nd;
                }
            });
        }
        gather(&w.fs, &mut w.f, nx, ny, parallel);
        let drag_h = h * self.params.drag;
        let iw = &mut w.implicit;
        for c in 0..3 {
            for q in 0..n {
                iw.ap[c][q] = if self.pinned[q] {
                    S::ZERO
                } else {
                    (self.mass[q] + drag_h) * iw.p[c][q] + w.f[c][q]
                };
            }
        }
    }

    /// One backward Euler step; returns how its conjugate-gradient solve ended.
    pub(crate) fn implicit_step(&mut self, h: S) -> Result<CgSolve> {
        let (nx, ny, n) = (self.nx, self.ny, self.len());
        self.work.implicit.ensure(n);
        // f₀: spring forces at the current state
        self.spring_forces();
        let kd = self.params.spring_damping;
        let (h2, zero) = (h * h, S::ZERO);
        // blocks J = α I + β nnᵀ, the preconditioner diagonal, and ∂f/∂x v₀ into fs
        let drag = self.params.drag;
        {
            let w = &mut self.work;
            for c in 0..3 {
                for q in 0..n {
                    w.implicit.diag[c][q] = self.mass[q] + h * drag;
                }
            }
            for (o, &(_, _, fam)) in OFFSETS.iter().enumerate() {
                let k = self.params.stiffness(fam);
                let rest = &self.rest[o];
                let blk = &mut w.implicit.blocks[o];
                let [f0, f1, f2] = &mut w.fs[o];
                let diag = &mut w.implicit.diag;
                let (x, v) = (&self.x, &self.v);
                for_each_spring_row(nx, ny, o, |a0, b0, len| {
                    for t in 0..len {
                        let (a, b) = (a0 + t, b0 + t);
                        let d = [x[0][b] - x[0][a], x[1][b] - x[1][a], x[2][b] - x[2][a]];
                        let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
                        let inv = if l > zero { S::ONE / l } else { zero };
                        let nn = [d[0] * inv, d[1] * inv, d[2] * inv];
                        let s = (S::ONE - rest[a] * inv).max(zero);
                        let alpha = h2 * k * s;
                        let beta = h * kd + h2 * k * (S::ONE - s);
                        blk[0][a] = alpha;
                        blk[1][a] = beta;
                        blk[2][a] = nn[0];
                        blk[3][a] = nn[1];
                        blk[4][a] = nn[2];
                        for c in 0..3 {
                            let add = alpha + beta * nn[c] * nn[c];
                            diag[c][a] = diag[c][a] + add;
                            diag[c][b] = diag[c][b] + add;
                        }
                        // K (v_a − v_b) with K = k s I + k (1 − s) nnᵀ (stored per spring;
                        // the gather turns it into −(∂f/∂x v₀) per particle)
                        let dv = [v[0][a] - v[0][b], v[1][a] - v[1][b], v[2][a] - v[2][b]];
                        let ndv = nn[0] * dv[0] + nn[1] * dv[1] + nn[2] * dv[2];
                        let (ks, kn) = (k * s, k * (S::ONE - s));
                        f0[a] = ks * dv[0] + kn * nn[0] * ndv;
                        f1[a] = ks * dv[1] + kn * nn[1] * ndv;
                        f2[a] = ks * dv[2] + kn * nn[2] * ndv;
                    }
                });
            }
        }
        // rhs = h (f₀ + f_ext) − h² Σ K (v_a − v_b): keep f₀ before gathering K v₀
        let f0 = self.work.f.clone();
        let parallel = self.work.parallel(n);
        gather(&self.work.fs, &mut self.work.f, nx, ny, parallel);
        let (g, wind) = (self.params.gravity, self.params.wind);
        {
            let w = &mut self.work;
            for c in 0..3 {
                for q in 0..n {
                    w.implicit.rhs[c][q] = if self.pinned[q] {
                        zero
                    } else {
                        let ext = self.mass[q] * g[c] + wind[c] - drag * self.v[c][q];
                        h * (f0[c][q] + ext) - h2 * w.f[c][q]
                    };
                    w.implicit.dv[c][q] = zero;
                }
            }
        }
        // preconditioned conjugate gradients from Δv = 0: r = b
        let iterations = self.conjugate_gradients(h)?;
        let w = &mut self.work;
        for c in 0..3 {
            for q in 0..n {
                if self.pinned[q] {
                    w.v_next[c][q] = zero;
                    w.x_next[c][q] = self.x[c][q];
                } else {
                    let v_new = self.v[c][q] + w.implicit.dv[c][q];
                    w.v_next[c][q] = v_new;
                    w.x_next[c][q] = self.x[c][q] + h * v_new;
                }
            }
        }
        Ok(iterations)
    }

    fn conjugate_gradients(&mut self, h: S) -> Result<CgSolve> {
        let n = self.len();
        let tol = self.params.cg_tolerance.to_f64();
        {
            let iw = &mut self.work.implicit;
            iw.r = iw.rhs.clone();
        }
        let b_norm = dot(&self.work.implicit.rhs, &self.work.implicit.rhs).sqrt();
        if b_norm == 0.0 {
            return Ok(CgSolve {
                iterations: 0,
                converged: true,
                relative_residual: 0.0,
            });
        }
        let precondition = |iw: &mut ImplicitWork<S>, pinned: &[bool]| {
            for c in 0..3 {
                for q in 0..n {
                    iw.z[c][q] = if pinned[q] {
                        S::ZERO
                    } else {
                        iw.r[c][q] / iw.diag[c][q]
                    };
                }
            }
        };
        precondition(&mut self.work.implicit, &self.pinned);
        self.work.implicit.p = self.work.implicit.z.clone();
        let mut rz = dot(&self.work.implicit.r, &self.work.implicit.z);
        let mut relative_residual = 1.0;
        for it in 0..self.params.cg_max_iterations {
            self.apply_system(h);
            let iw = &mut self.work.implicit;
            let pap = dot(&iw.p, &iw.ap);
            if pap.is_nan() || pap <= 0.0 {
                return Err(SimError::Unstable {
                    time: self.time,
                    reason: "implicit system lost positive definiteness".into(),
                });
            }
            let alpha = S::from_f64(rz / pap);
            for c in 0..3 {
                for q in 0..n {
                    iw.dv[c][q] = iw.dv[c][q] + alpha * iw.p[c][q];
                    iw.r[c][q] = iw.r[c][q] - alpha * iw.ap[c][q];
                }
            }
            let r_norm = dot(&iw.r, &iw.r).sqrt();
            relative_residual = r_norm / b_norm;
            if r_norm <= tol * b_norm {
                return Ok(CgSolve {
                    iterations: it + 1,
                    converged: true,
                    relative_residual,
                });
            }
            precondition(iw, &self.pinned);
            let rz_new = dot(&iw.r, &iw.z);
            let beta = S::from_f64(rz_new / rz);
            rz = rz_new;
            for c in 0..3 {
                for q in 0..n {
                    iw.p[c][q] = iw.z[c][q] + beta * iw.p[c][q];
                }
            }
        }
        // Not converged: the partial solution is still a descent step; the report says so.
        Ok(CgSolve {
            iterations: self.params.cg_max_iterations,
            converged: false,
            relative_residual,
        })
    }
}

/// How a conjugate-gradient solve ended.
pub(crate) struct CgSolve {
    pub(crate) iterations: usize,
    pub(crate) converged: bool,
    pub(crate) relative_residual: f64,
}

#[cfg(test)]
mod tests {
    use super::super::ClothIntegrator;
    use super::*;

    /// The Jacobi preconditioner is the diagonal of the system matrix: the matrix-free product
    /// applied to each unit vector e_u, read at u, equals `diag[u]` — on a disturbed 4×3 sheet
    /// with damping and drag, so every term of the diagonal (mass, h·drag, each spring's
    /// α + β n_c²) is exercised. (A wrong preconditioner still converges, only more slowly,
    /// so the step's result alone cannot tell.)
    #[test]
    fn the_preconditioner_is_the_diagonal_of_the_system() {
        let mut c = Cloth::<f64>::grid(4, 3)
            .spacing(0.1)
            .particle_mass(0.03)
            .stiffness(800.0, 300.0, 60.0)
            .pin(0, 0)
            .build()
            .unwrap();
        c.params.integrator = ClothIntegrator::Implicit;
        c.params.spring_damping = 0.4;
        c.params.drag = 0.7;
        let mut rng = cgar_math::random::SplitMix64::new(9);
        for k in 0..3 {
            for p in 0..c.len() {
                c.x[k][p] += rng.range_f64(-0.03, 0.03);
            }
        }
        let h = 0.02;
        c.implicit_step(h).unwrap();
        let n = c.len();
        for p in 1..n {
            for k in 0..3 {
                for q in 0..3 {
                    c.work.implicit.p[q].fill(0.0);
                }
                c.work.implicit.p[k][p] = 1.0;
                c.apply_system(h);
                let (got, want) = (c.work.implicit.diag[k][p], c.work.implicit.ap[k][p]);
                assert!(
                    (got - want).abs() < 1e-12 * want.abs(),
                    "diag[{k}][{p}] {got} vs (A e)[{k}][{p}] {want}"
                );
            }
        }
    }
}
