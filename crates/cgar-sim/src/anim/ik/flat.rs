//! A chain flattened for the solvers' inner loops.
//!
//! [`Chain`] is a list of links, each with its own lists of axes and limits: convenient to
//! build, but every forward pass would walk three heap lists and compare each axis and offset
//! against the principal axes again. A solve makes one [`Flat`] up front — one record per
//! degree of freedom with the axis and the following link offset already classified — and
//! its iterations run over that flat slice (a 2-link solve takes well under a microsecond,
//! so this bookkeeping was a sizeable part of it).

use glam::{DMat3, DVec3};

use super::Chain;

/// A link offset, classified once: along a principal axis (any length) or not.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Along {
    X(f64),
    Y(f64),
    Z(f64),
    Other(DVec3),
}

impl Along {
    fn new(v: DVec3) -> Self {
        if v.y == 0.0 && v.z == 0.0 {
            Self::X(v.x)
        } else if v.x == 0.0 && v.z == 0.0 {
            Self::Y(v.y)
        } else if v.x == 0.0 && v.y == 0.0 {
            Self::Z(v.z)
        } else {
            Self::Other(v)
        }
    }

    /// `r · v` for the rotation with columns `r`.
    #[inline(always)]
    fn rotate(self, r: &[DVec3; 3]) -> DVec3 {
        match self {
            Self::X(x) => r[0] * x,
            Self::Y(y) => r[1] * y,
            Self::Z(z) => r[2] * z,
            Self::Other(v) => r[0] * v.x + r[1] * v.y + r[2] * v.z,
        }
    }
}

/// A unit joint axis, classified once: exactly ±x, ±y or ±z (`true` for the negative
/// direction), or any other direction. Only an exact principal axis takes the fast turn: an
/// axis that is unit within [`Chain::check`]'s 1e-9 but not exactly ±1 goes the general way.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Axis {
    X(bool),
    Y(bool),
    Z(bool),
    Other(DVec3),
}

impl Axis {
    fn new(v: DVec3) -> Self {
        // float patterns compare by value, so a `-0.0` component counts as zero
        match (v.x, v.y, v.z) {
            (1.0, 0.0, 0.0) => Self::X(false),
            (-1.0, 0.0, 0.0) => Self::X(true),
            (0.0, 1.0, 0.0) => Self::Y(false),
            (0.0, -1.0, 0.0) => Self::Y(true),
            (0.0, 0.0, 1.0) => Self::Z(false),
            (0.0, 0.0, -1.0) => Self::Z(true),
            _ => Self::Other(v),
        }
    }

    /// `r · a` for the rotation with columns `r`.
    #[inline(always)]
    fn rotate(self, r: &[DVec3; 3]) -> DVec3 {
        match self {
            Self::X(neg) => flip(r[0], neg),
            Self::Y(neg) => flip(r[1], neg),
            Self::Z(neg) => flip(r[2], neg),
            Self::Other(v) => r[0] * v.x + r[1] * v.y + r[2] * v.z,
        }
    }
}

/// `-x` when `neg`, else `x`.
#[inline(always)]
fn flip<T: std::ops::Neg<Output = T>>(x: T, neg: bool) -> T {
    if neg { -x } else { x }
}

/// One degree of freedom: its axis (in its link's frame), its limits, and the offset to the
/// next joint when it is the last axis of its link.
#[derive(Debug, Clone, Copy)]
struct Dof {
    axis: Axis,
    lo: f64,
    hi: f64,
    offset: Option<Along>,
}

/// The chain as one record per degree of freedom.
#[derive(Debug, Clone)]
pub(super) struct Flat {
    base: DVec3,
    dofs: Vec<Dof>,
    /// Whether any limit is finite (else clamping is skipped).
    limited: bool,
}

impl Flat {
    /// Flattens a chain that passed [`Chain::check`].
    pub(super) fn new(chain: &Chain) -> Self {
        let mut dofs = Vec::with_capacity(chain.dof());
        for l in &chain.links {
            let last = l.axes.len().saturating_sub(1);
            for (i, (a, &(lo, hi))) in l.axes.iter().zip(&l.limits).enumerate() {
                dofs.push(Dof {
                    axis: Axis::new(*a),
                    lo,
                    hi,
                    offset: (i == last).then(|| Along::new(l.offset)),
                });
            }
        }
        let limited = dofs.iter().any(|d| d.lo.is_finite() || d.hi.is_finite());
        Self {
            base: chain.base,
            dofs,
            limited,
        }
    }

    /// Limits (min, max) of degree of freedom `k`.
    pub(super) fn limits(&self, k: usize) -> (f64, f64) {
        (self.dofs[k].lo, self.dofs[k].hi)
    }

    /// Clamps every angle into its limits.
    #[inline]
    pub(super) fn clamp(&self, angles: &mut [f64]) {
        if self.limited {
            for (a, d) in angles.iter_mut().zip(&self.dofs) {
                *a = a.clamp(d.lo, d.hi);
            }
        }
    }

    /// Forward kinematics: writes (joint position, world axis) of every degree of freedom and
    /// returns the end point. The rotation is kept as its three columns; a turn about a
    /// principal axis updates two of them.
    #[inline]
    pub(super) fn axes_into(&self, angles: &[f64], axes: &mut [(DVec3, DVec3)]) -> DVec3 {
        self.walk(angles, Some(axes))
    }

    /// The end point alone.
    #[inline]
    pub(super) fn end(&self, angles: &[f64]) -> DVec3 {
        self.walk(angles, None)
    }

    /// Every joint position, base first, end point last (one per link, plus the end), and the
    /// end point: the same operations in the same order as [`Self::end`], so it is that end bit
    /// for bit. Its own loop, so that the solvers' hot walk stays as it is.
    pub(super) fn joints(&self, angles: &[f64]) -> (Vec<DVec3>, DVec3) {
        let mut r = [DVec3::X, DVec3::Y, DVec3::Z];
        let mut p = self.base;
        let mut joints = Vec::with_capacity(self.dofs.len() + 1);
        joints.push(p);
        for (d, &a) in self.dofs.iter().zip(angles) {
            let (s, c) = a.sin_cos();
            turn(&mut r, d, s, c, a);
            if let Some(o) = d.offset {
                p += o.rotate(&r);
                joints.push(p);
            }
        }
        (joints, p)
    }

    #[inline(always)]
    fn walk(&self, angles: &[f64], mut axes: Option<&mut [(DVec3, DVec3)]>) -> DVec3 {
        const CHUNK: usize = 16;
        let mut r = [DVec3::X, DVec3::Y, DVec3::Z];
        let mut p = self.base;
        let mut sc = [(0.0, 0.0); CHUNK];
        for (c, (dofs, angles)) in self
            .dofs
            .chunks(CHUNK)
            .zip(angles.chunks(CHUNK))
            .enumerate()
        {
            // the sines and cosines first: independent of each other and of the running
            // rotation, they pipeline, and the rotation chain below runs without calls
            for (v, a) in sc.iter_mut().zip(angles) {
                *v = a.sin_cos();
            }
            for (i, (d, &(s, co))) in dofs.iter().zip(&sc).enumerate() {
                if let Some(axes) = axes.as_deref_mut() {
                    axes[c * CHUNK + i] = (p, d.axis.rotate(&r));
                }
                turn(&mut r, d, s, co, angles[i]);
                if let Some(o) = d.offset {
                    p += o.rotate(&r);
                }
            }
        }
        p
    }
}

/// `r ← r · R(axis, angle)` (the axis in the local frame of `r`).
#[inline(always)]
fn turn(r: &mut [DVec3; 3], d: &Dof, s: f64, c: f64, angle: f64) {
    let [c0, c1, c2] = *r;
    // a negative principal axis turns the other way
    match d.axis {
        Axis::X(neg) => {
            let s = flip(s, neg);
            r[1] = c1 * c + c2 * s;
            r[2] = c2 * c - c1 * s;
        }
        Axis::Y(neg) => {
            let s = flip(s, neg);
            r[0] = c0 * c - c2 * s;
            r[2] = c0 * s + c2 * c;
        }
        Axis::Z(neg) => {
            let s = flip(s, neg);
            r[0] = c0 * c + c1 * s;
            r[1] = c1 * c - c0 * s;
        }
        Axis::Other(a) => {
            let m = DMat3::from_cols(c0, c1, c2) * DMat3::from_axis_angle(a, angle);
            *r = [m.x_axis, m.y_axis, m.z_axis];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_exact_principal_axes_take_the_fast_turn() {
        let cases = [
            (DVec3::X, Axis::X(false)),
            (DVec3::NEG_X, Axis::X(true)),
            (DVec3::Y, Axis::Y(false)),
            (DVec3::NEG_Y, Axis::Y(true)),
            (DVec3::Z, Axis::Z(false)),
            (DVec3::NEG_Z, Axis::Z(true)),
            // −0 is zero
            (DVec3::new(-0.0, 1.0, -0.0), Axis::Y(false)),
        ];
        for (v, want) in cases {
            assert_eq!(Axis::new(v), want, "{v}");
        }
        // unit within Chain::check's 1e-9, but not exactly ±1: the general way
        for v in [
            DVec3::new(1.0 - 1e-12, 0.0, 0.0),
            DVec3::new(0.0, -1.0 - 1e-12, 0.0),
            DVec3::new(0.0, 0.0, 1.0 + 1e-12),
            DVec3::new(1e-12, 1.0, 0.0),
        ] {
            assert_eq!(Axis::new(v), Axis::Other(v), "{v}");
        }
    }

    #[test]
    fn offsets_are_principal_at_any_length() {
        assert_eq!(Along::new(DVec3::new(2.5, 0.0, 0.0)), Along::X(2.5));
        assert_eq!(Along::new(DVec3::new(0.0, -0.5, 0.0)), Along::Y(-0.5));
        assert_eq!(Along::new(DVec3::new(0.0, 0.0, 3.0)), Along::Z(3.0));
        let v = DVec3::new(0.0, 1.0, 1.0);
        assert_eq!(Along::new(v), Along::Other(v));
    }

    /// The fast turn about ±x, ±y, ±z equals the general Rodrigues rotation, and so does the
    /// world axis it reports.
    #[test]
    fn fast_turns_equal_the_general_rotation() {
        let start = DMat3::from_axis_angle(DVec3::new(1.0, 2.0, 3.0).normalize(), 0.7);
        for v in [
            DVec3::X,
            DVec3::NEG_X,
            DVec3::Y,
            DVec3::NEG_Y,
            DVec3::Z,
            DVec3::NEG_Z,
        ] {
            let fast = Dof {
                axis: Axis::new(v),
                lo: f64::NEG_INFINITY,
                hi: f64::INFINITY,
                offset: None,
            };
            let general = Dof {
                axis: Axis::Other(v),
                ..fast
            };
            let r0 = [start.x_axis, start.y_axis, start.z_axis];
            assert!((fast.axis.rotate(&r0) - general.axis.rotate(&r0)).length() < 1e-15);
            let angle = 0.4_f64;
            let (s, c) = angle.sin_cos();
            let (mut a, mut b) = (r0, r0);
            turn(&mut a, &fast, s, c, angle);
            turn(&mut b, &general, s, c, angle);
            for k in 0..3 {
                assert!((a[k] - b[k]).length() < 1e-14, "{v}: {:?} vs {:?}", a, b);
            }
        }
    }
}
