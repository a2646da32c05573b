//! Position constraints applied after each step: Provot's strain limiting (1995) on the
//! structural springs, and collisions with a sphere and the ground plane.

use cgar_math::Real;

use super::forces::springs_of;
use super::{Cloth, OFFSETS, SpringFamily};

impl<S: Real> Cloth<S> {
    pub(crate) fn apply_constraints(&mut self, dt: S) {
        if let Some(limit) = self.params.strain_limit {
            self.limit_strain(limit, dt);
        }
        if let Some(sphere) = self.params.sphere {
            let r = sphere.radius;
            for p in 0..self.len() {
                if self.pinned[p] {
                    continue;
                }
                let d = [
                    self.x[0][p] - sphere.center[0],
                    self.x[1][p] - sphere.center[1],
                    self.x[2][p] - sphere.center[2],
                ];
                let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
                if l < r && l > S::ZERO {
                    let n = [d[0] / l, d[1] / l, d[2] / l];
                    let vn = self.v[0][p] * n[0] + self.v[1][p] * n[1] + self.v[2][p] * n[2];
                    for c in 0..3 {
                        self.x[c][p] = sphere.center[c] + n[c] * r;
                        if vn < S::ZERO {
                            // inelastic: remove the inward normal velocity
                            self.v[c][p] = self.v[c][p] - n[c] * vn;
                        }
                    }
                }
            }
        }
        if let Some(ground) = self.params.ground {
            for p in 0..self.len() {
                if !self.pinned[p] && self.x[1][p] < ground {
                    self.x[1][p] = ground;
                    if self.v[1][p] < S::ZERO {
                        self.v[1][p] = S::ZERO;
                    }
                }
            }
        }
    }

    /// Shortens structural springs stretched beyond (1 + limit)·l₀, moving both ends (or only
    /// the free one), two Gauss–Seidel passes; the velocity change matches the correction.
    fn limit_strain(&mut self, limit: S, dt: S) {
        let half = S::from_f64(0.5);
        for _pass in 0..2 {
            for (o, &(dr, dc, fam)) in OFFSETS.iter().enumerate() {
                if fam != SpringFamily::Structural {
                    continue;
                }
                for (a, b) in springs_of(self.nx, self.ny, dr, dc) {
                    let max_len = self.rest[o][a] * (S::ONE + limit);
                    let d = [
                        self.x[0][b] - self.x[0][a],
                        self.x[1][b] - self.x[1][a],
                        self.x[2][b] - self.x[2][a],
                    ];
                    let l = (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt();
                    if l <= max_len || l <= S::ZERO {
                        continue;
                    }
                    let excess = (l - max_len) / l;
                    let (wa, wb) = match (self.pinned[a], self.pinned[b]) {
                        (true, true) => continue,
                        (true, false) => (S::ZERO, S::ONE),
                        (false, true) => (S::ONE, S::ZERO),
                        (false, false) => (half, half),
                    };
                    for c in 0..3 {
                        let corr = d[c] * excess;
                        self.x[c][a] = self.x[c][a] + corr * wa;
                        self.x[c][b] = self.x[c][b] - corr * wb;
                        self.v[c][a] = self.v[c][a] + corr * wa / dt;
                        self.v[c][b] = self.v[c][b] - corr * wb / dt;
                    }
                }
            }
        }
    }
}
