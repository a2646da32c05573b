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

/// A joint axis or link offset, classified once.
#[derive(Debug, Clone, Copy)]
enum Along {
    X(f64),
    Y(f64),
    Z(f64),
    Other(DVec3),
}

impl Along {
    /// A unit joint axis: principal only when exactly ±1 along it.
    fn axis(v: DVec3) -> Self {
        match Self::new(v) {
            Self::X(x) if x.abs() == 1.0 => Self::X(x),
            Self::Y(y) if y.abs() == 1.0 => Self::Y(y),
            Self::Z(z) if z.abs() == 1.0 => Self::Z(z),
            _ => Self::Other(v),
        }
    }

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

/// One degree of freedom: its axis (in its link's frame), its limits, and the offset to the
/// next joint when it is the last axis of its link.
#[derive(Debug, Clone, Copy)]
struct Dof {
    axis: Along,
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
                    axis: Along::axis(*a),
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
        Along::X(x) => {
            let s = s * x;
            r[1] = c1 * c + c2 * s;
            r[2] = c2 * c - c1 * s;
        }
        Along::Y(y) => {
            let s = s * y;
            r[0] = c0 * c - c2 * s;
            r[2] = c0 * s + c2 * c;
        }
        Along::Z(z) => {
            let s = s * z;
            r[0] = c0 * c + c1 * s;
            r[1] = c1 * c - c0 * s;
        }
        Along::Other(a) => {
            let m = DMat3::from_cols(c0, c1, c2) * DMat3::from_axis_angle(a, angle);
            *r = [m.x_axis, m.y_axis, m.z_axis];
        }
    }
}
