//! Packets of coherent rays through the 4-wide BVH: each node is fetched once for the whole
//! packet and culled by interval bounds of its rays; the exact per-ray tests happen in the
//! leaves.

use glam::{Vec3, Vec4};

use super::{
    Bvh4, COUNT_SHIFT, EMPTY, INDEX_MASK, LEAF, Node4, Tri4, WideHit, moller_trumbore, slab_inverse,
};

/// Rays per packet of `cast_many` and `pick_image`: 4 SIMD groups of 4 lanes (a 4×4 pixel
/// tile).
pub const PACKET: usize = 4 * GROUPS;
const GROUPS: usize = 4;
const ALL_GROUPS: u32 = (1 << GROUPS) - 1;

/// A packet of up to [`PACKET`] rays in SIMD lanes, with each ray's nearest hit so far.
struct Packet {
    o: [[Vec4; 3]; GROUPS],
    d: [[Vec4; 3]; GROUPS],
    inv: [[Vec4; 3]; GROUPS],
    t: [Vec4; GROUPS],
    u: [Vec4; GROUPS],
    v: [Vec4; GROUPS],
    prim: [[u32; 4]; GROUPS],
}

impl Packet {
    /// The groups with a ray that enters child `slot` of `n` before its nearest hit so far.
    #[inline(always)]
    fn groups_entering(&self, n: &Node4, slot: usize) -> u32 {
        let lo = [0, 1, 2].map(|a| Vec4::splat(n.b[a][slot]));
        let hi = [0, 1, 2].map(|a| Vec4::splat(n.b[a + 3][slot]));
        let mut groups = 0;
        for g in 0..GROUPS {
            let mut t0 = Vec4::ZERO;
            let mut t1 = self.t[g];
            for a in 0..3 {
                let ta = (lo[a] - self.o[g][a]) * self.inv[g][a];
                let tb = (hi[a] - self.o[g][a]) * self.inv[g][a];
                t0 = t0.max(ta.min(tb));
                t1 = t1.min(ta.max(tb));
            }
            if t0.cmple(t1).any() {
                groups |= 1 << g;
            }
        }
        groups
    }
}

impl Bvh4 {
    /// The nearest hits of up to [`PACKET`] rays `(origin, direction)` traversed together:
    /// each node is fetched once for all of them and tested against every ray in SIMD lanes.
    /// Fast for coherent rays (neighbouring pixels); correct for any. `out[i]` answers
    /// `rays[i]`.
    pub(crate) fn cast_packet(
        &self,
        rays: &[(Vec3, Vec3)],
        stack: &mut Vec<(u32, u32)>,
        out: &mut [Option<WideHit>],
    ) {
        let zero = [Vec4::ZERO; 3];
        let mut p = Packet {
            o: [zero; GROUPS],
            d: [zero; GROUPS],
            inv: [zero; GROUPS],
            // lanes without a ray can never hit anything: t ≤ 0 < any entry distance test
            t: [Vec4::splat(-1.0); GROUPS],
            u: [Vec4::ZERO; GROUPS],
            v: [Vec4::ZERO; GROUPS],
            prim: [[EMPTY; 4]; GROUPS],
        };
        for (i, (o, d)) in rays.iter().take(PACKET).enumerate() {
            let (g, l) = (i / 4, i % 4);
            for axis in 0..3 {
                p.o[g][axis][l] = o[axis];
                p.d[g][axis][l] = d[axis];
                p.inv[g][axis][l] = slab_inverse(d[axis]);
            }
            p.t[g][l] = f32::INFINITY;
        }
        if self.root_leaf != EMPTY {
            self.packet_leaf(&mut p, self.root_leaf, ALL_GROUPS);
        } else if !self.nodes.is_empty() {
            let bounds = PacketBounds::new(rays);
            // the farthest nearest-hit of the packet: a box entered beyond it is skipped
            let mut t_far = f32::INFINITY;
            stack.clear();
            stack.push((0, ALL_GROUPS));
            while let Some((code, groups)) = stack.pop() {
                if code & LEAF != 0 {
                    self.packet_leaf(&mut p, code, groups);
                    t_far =
                        p.t.iter()
                            .fold(f32::NEG_INFINITY, |m, t| m.max(t.max_element()));
                    continue;
                }
                let n = &self.nodes[code as usize];
                let (near, mut mask) = bounds.boxes(n, t_far);
                // farthest first: the stack pops the nearest next
                let mut order = [(EMPTY, 0f32, 0usize); 4];
                let mut k = 0;
                while mask != 0 {
                    let slot = mask.trailing_zeros() as usize;
                    mask &= mask - 1;
                    let entry = (n.child[slot], near[slot], slot);
                    let mut j = k;
                    while j > 0 && order[j - 1].1 < entry.1 {
                        order[j] = order[j - 1];
                        j -= 1;
                    }
                    order[j] = entry;
                    k += 1;
                }
                for &(child, _, slot) in &order[..k] {
                    if child & LEAF == 0 {
                        stack.push((child, ALL_GROUPS));
                        continue;
                    }
                    // a leaf: which groups' rays really enter its box (exact per-ray slab
                    // tests, cheaper than the triangle tests they save)
                    let groups = p.groups_entering(n, slot);
                    if groups != 0 {
                        stack.push((child, groups));
                    }
                }
            }
        }
        for (i, slot) in out.iter_mut().take(rays.len().min(PACKET)).enumerate() {
            let (g, l) = (i / 4, i % 4);
            let prim = p.prim[g][l];
            *slot = (prim != EMPTY).then(|| WideHit {
                prim,
                t: p.t[g][l],
                u: p.u[g][l],
                v: p.v[g][l],
            });
        }
    }

    fn packet_leaf(&self, p: &mut Packet, code: u32, groups: u32) {
        let first = (code & INDEX_MASK) as usize;
        let count = ((code & !LEAF) >> COUNT_SHIFT) as usize + 1;
        for block in &self.blocks[first..first + count] {
            for lane in 0..4 {
                if block.prim[lane] == EMPTY {
                    break;
                }
                let tri = Tri4 {
                    a: block.a.map(|c| Vec4::splat(c[lane])),
                    e1: block.e1.map(|c| Vec4::splat(c[lane])),
                    e2: block.e2.map(|c| Vec4::splat(c[lane])),
                    degenerate: Vec4::splat(block.degenerate[lane]),
                    prim: [block.prim[lane]; 4],
                };
                for g in 0..GROUPS {
                    if groups & (1 << g) == 0 {
                        continue;
                    }
                    let (t, u, v, ok) = moller_trumbore(&p.o[g], &p.d[g], &tri, p.t[g]);
                    p.t[g] = Vec4::select(ok, t, p.t[g]);
                    p.u[g] = Vec4::select(ok, u, p.u[g]);
                    p.v[g] = Vec4::select(ok, v, p.v[g]);
                    let m = ok.bitmask();
                    if m != 0 {
                        for l in 0..4 {
                            if m & (1 << l) != 0 {
                                p.prim[g][l] = tri.prim[l];
                            }
                        }
                    }
                }
            }
        }
    }
}

/// Interval bounds of a packet's rays (Boulos et al. 2007, "Geometric and arithmetic culling
/// methods for entire ray packets"): per axis the range of origins and of inverse
/// directions. A box that no ray of the range can enter is skipped for the whole packet with
/// one 4-box test, the price a single ray pays; the exact per-ray tests happen in the leaves.
struct PacketBounds {
    o_lo: [Vec4; 3],
    o_hi: [Vec4; 3],
    i_lo: [Vec4; 3],
    i_hi: [Vec4; 3],
    /// Axes along which the directions change sign: no bound from those slabs.
    free: [bool; 3],
}

impl PacketBounds {
    fn new(rays: &[(Vec3, Vec3)]) -> Self {
        let mut o_lo = Vec3::INFINITY;
        let mut o_hi = Vec3::NEG_INFINITY;
        let mut i_lo = Vec3::INFINITY;
        let mut i_hi = Vec3::NEG_INFINITY;
        let (mut pos, mut neg) = ([false; 3], [false; 3]);
        for (o, d) in rays.iter().take(PACKET) {
            o_lo = o_lo.min(*o);
            o_hi = o_hi.max(*o);
            for a in 0..3 {
                let inv = slab_inverse(d[a]);
                pos[a] |= inv > 0.0;
                neg[a] |= inv < 0.0;
                i_lo[a] = i_lo[a].min(inv);
                i_hi[a] = i_hi[a].max(inv);
            }
        }
        Self {
            o_lo: o_lo.to_array().map(Vec4::splat),
            o_hi: o_hi.to_array().map(Vec4::splat),
            i_lo: i_lo.to_array().map(Vec4::splat),
            i_hi: i_hi.to_array().map(Vec4::splat),
            free: [0, 1, 2].map(|a| pos[a] && neg[a]),
        }
    }

    /// Lower bounds of the rays' entry distances into the four boxes and the mask of boxes
    /// some ray may enter before `t_max`.
    #[inline(always)]
    fn boxes(&self, n: &Node4, t_max: f32) -> ([f32; 4], u32) {
        // the extremes of (plane − o)·inv over o ∈ [o_lo, o_hi], inv ∈ [i_lo, i_hi] are at
        // the corners of that rectangle
        let range = |plane: Vec4, a: usize| {
            let (p, q) = (plane - self.o_hi[a], plane - self.o_lo[a]);
            let (w, x) = (p * self.i_lo[a], p * self.i_hi[a]);
            let (y, z) = (q * self.i_lo[a], q * self.i_hi[a]);
            (w.min(x).min(y.min(z)), w.max(x).max(y.max(z)))
        };
        let mut t0 = Vec4::ZERO;
        let mut t1 = Vec4::splat(t_max);
        for a in 0..3 {
            if self.free[a] {
                continue;
            }
            let (lo_min, lo_max) = range(n.b[a], a);
            let (hi_min, hi_max) = range(n.b[a + 3], a);
            // the directions share this axis' sign, so every ray enters through the same
            // plane (min for +, max for −) and leaves through the other
            let (enter, leave) = if self.i_lo[a].x >= 0.0 {
                (lo_min, hi_max)
            } else {
                (hi_min, lo_max)
            };
            t0 = t0.max(enter);
            t1 = t1.min(leave);
        }
        // empty slots (min = +∞ > max = −∞) fail here even with every axis unbounded
        let hit = t0.cmple(t1) & n.b[0].cmple(n.b[3]);
        (t0.to_array(), hit.bitmask())
    }
}
