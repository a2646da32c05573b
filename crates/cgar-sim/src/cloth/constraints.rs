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

#[cfg(test)]
mod tests {
    use super::super::{Cloth, ClothParams, Sphere};

    /// A 2×2 cloth whose four particles are placed and moving by hand, with a sphere of
    /// radius 1 about (1, 2, 3) (off the origin, so a sign slip in the offset shows) or a
    /// ground plane at y = 0.5.
    fn cloth(params: ClothParams<f64>, x: [[f64; 3]; 4], v: [[f64; 3]; 4]) -> Cloth<f64> {
        let mut c = Cloth::<f64>::grid(2, 2).params(params).build().unwrap();
        for p in 0..4 {
            for k in 0..3 {
                c.x[k][p] = x[p][k];
                c.v[k][p] = v[p][k];
            }
        }
        c
    }

    fn state(c: &Cloth<f64>, p: usize) -> ([f64; 3], [f64; 3]) {
        (
            [c.x[0][p], c.x[1][p], c.x[2][p]],
            [c.v[0][p], c.v[1][p], c.v[2][p]],
        )
    }

    /// By hand: a particle 0.5 inside along +x moves out to the surface point (2, 2, 3) and
    /// loses its inward normal speed (−1), keeping the tangential 0.5; one inside moving
    /// outwards is moved and keeps its velocity; one exactly on the surface moving inwards
    /// and one at the very centre (no direction to push) stay as they are.
    #[test]
    fn the_sphere_pushes_inside_particles_to_its_surface() {
        let params = ClothParams {
            sphere: Some(Sphere {
                center: [1.0, 2.0, 3.0],
                radius: 1.0,
            }),
            ..ClothParams::default()
        };
        let mut c = cloth(
            params,
            [
                [1.5, 2.0, 3.0],
                [1.0, 2.0, 2.4],
                [2.0, 2.0, 3.0],
                [1.0, 2.0, 3.0],
            ],
            [
                [-1.0, 0.5, 0.0],
                [0.0, 0.0, -2.0],
                [-1.0, 0.0, 0.0],
                [3.0, 0.0, 0.0],
            ],
        );
        c.apply_constraints(0.01);
        assert_eq!(state(&c, 0), ([2.0, 2.0, 3.0], [0.0, 0.5, 0.0]));
        assert_eq!(state(&c, 1), ([1.0, 2.0, 2.0], [0.0, 0.0, -2.0]));
        assert_eq!(state(&c, 2), ([2.0, 2.0, 3.0], [-1.0, 0.0, 0.0]));
        assert_eq!(state(&c, 3), ([1.0, 2.0, 3.0], [3.0, 0.0, 0.0]));
    }

    /// A particle below the ground is lifted onto it and stops falling, one rising keeps its
    /// speed, one exactly on the ground or above it is left alone, a pinned one too.
    #[test]
    fn the_ground_lifts_particles_below_it() {
        let params = ClothParams {
            ground: Some(0.5),
            ..ClothParams::default()
        };
        let mut c = cloth(
            params,
            [
                [0.0, 0.2, 0.0],
                [1.0, 0.3, 0.0],
                [0.0, 0.5, 1.0],
                [1.0, 0.9, 1.0],
            ],
            [
                [0.1, -2.0, 0.0],
                [0.0, 1.5, 0.0],
                [0.0, -1.0, 0.0],
                [0.0, -1.0, 0.0],
            ],
        );
        c.apply_constraints(0.01);
        assert_eq!(state(&c, 0), ([0.0, 0.5, 0.0], [0.1, 0.0, 0.0]));
        assert_eq!(state(&c, 1), ([1.0, 0.5, 0.0], [0.0, 1.5, 0.0]));
        assert_eq!(state(&c, 2), ([0.0, 0.5, 1.0], [0.0, -1.0, 0.0]));
        assert_eq!(state(&c, 3), ([1.0, 0.9, 1.0], [0.0, -1.0, 0.0]));
        c.pinned[0] = true;
        c.x[1][0] = 0.1;
        c.apply_constraints(0.01);
        assert_eq!(state(&c, 0).0, [0.0, 0.1, 0.0]);
    }
}
