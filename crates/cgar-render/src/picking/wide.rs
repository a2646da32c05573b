//! A 4-wide BVH with its own single-ray traversal, four boxes or four triangles per SIMD step.
//!
//! obvhs builds the tree (PLOC, reinsertion, leaf collapse to ≤ 4 triangles); this module
//! collapses its binary tree into 4-wide nodes (Wald et al. 2008, "Getting rid of packets";
//! the layout Embree's BVH4 uses) and stores each leaf's triangles as one structure-of-arrays
//! block, so one ray is tested against 4 boxes or 4 triangles at once through glam's `Vec4`
//! (SSE on x86-64, NEON on aarch64, scalar elsewhere — no feature detection, no `unsafe`).
//! Children are visited nearest first and culled against the nearest hit so far.
//!
//! The triangle test is the same Möller–Trumbore with the same degenerate-triangle threshold
//! as `cgar_math::geometry::intersect_ray_triangle`, evaluated in the same order, lane-wise.

use glam::{BVec4A, Vec3, Vec4};
use obvhs::bvh2::Bvh2;

/// A child slot: an inner node index, a leaf (`LEAF` bit, block count − 1 in bits 27..31,
/// first block below) or `EMPTY`.
const LEAF: u32 = 1 << 31;
const EMPTY: u32 = u32::MAX;
const COUNT_SHIFT: u32 = 27;
const INDEX_MASK: u32 = (1 << COUNT_SHIFT) - 1;
const MAX_BLOCKS: usize = 16;

/// Four child boxes, structure of arrays: `b[0..3]` = min x, y, z; `b[3..6]` = max x, y, z.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(16))]
struct Node4 {
    b: [Vec4; 6],
    child: [u32; 4],
}

/// Four triangles, structure of arrays (corner `a`, edges `b − a`, `c − a`), their squared
/// degeneracy thresholds and their indices into the scene's triangle list.
#[derive(Clone, Copy, Debug)]
#[repr(C, align(16))]
struct Tri4 {
    a: [Vec4; 3],
    e1: [Vec4; 3],
    e2: [Vec4; 3],
    degenerate: Vec4,
    prim: [u32; 4],
}

/// The nearest hit of one ray: triangle index (scene order), distance and barycentrics.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct WideHit {
    pub prim: u32,
    pub t: f32,
    pub u: f32,
    pub v: f32,
}

/// The 4-wide BVH.
#[derive(Debug, Clone)]
pub(crate) struct Bvh4 {
    nodes: Vec<Node4>,
    blocks: Vec<Tri4>,
    /// The root when the whole scene is a single leaf (no inner node), else `EMPTY`.
    root_leaf: u32,
}

/// Refuses child counts the encoding cannot hold (obvhs' leaves hold ≤ 255 triangles).
#[derive(Debug)]
pub(crate) struct TooLargeLeaf;

impl Bvh4 {
    /// Collapses obvhs' binary tree over `triangles` (`bvh.primitive_indices` map its leaves
    /// to triangle indices).
    pub(crate) fn from_bvh2(bvh: &Bvh2, triangles: &[[Vec3; 3]]) -> Result<Self, TooLargeLeaf> {
        let mut out = Self {
            nodes: Vec::with_capacity(bvh.nodes.len() / 3 + 1),
            blocks: Vec::with_capacity(triangles.len() / 2 + 1),
            root_leaf: EMPTY,
        };
        if bvh.nodes.is_empty() {
            return Ok(out);
        }
        if bvh.nodes[0].is_leaf() {
            out.root_leaf = out.leaf(bvh, 0, triangles)?;
            return Ok(out);
        }
        out.inner(bvh, 0, triangles)?;
        Ok(out)
    }

    /// Emits the 4-wide node for the binary inner node `n`; returns its index.
    fn inner(&mut self, bvh: &Bvh2, n: usize, tris: &[[Vec3; 3]]) -> Result<u32, TooLargeLeaf> {
        // open the largest inner child until there are four (surface-area order: big boxes
        // are the ones rays hit most, so flattening them saves the most visits)
        let first = bvh.nodes[n].first_index as usize;
        let mut kids = vec![first, first + 1];
        while kids.len() < 4 {
            let Some((i, _)) = kids
                .iter()
                .enumerate()
                .filter(|(_, k)| !bvh.nodes[**k].is_leaf())
                .map(|(i, k)| (i, bvh.nodes[*k].aabb().half_area()))
                .max_by(|a, b| a.1.total_cmp(&b.1))
            else {
                break;
            };
            let f = bvh.nodes[kids[i]].first_index as usize;
            kids[i] = f;
            kids.push(f + 1);
        }
        let me = self.nodes.len();
        self.nodes.push(Node4 {
            b: [
                Vec4::INFINITY,
                Vec4::INFINITY,
                Vec4::INFINITY,
                Vec4::NEG_INFINITY,
                Vec4::NEG_INFINITY,
                Vec4::NEG_INFINITY,
            ],
            child: [EMPTY; 4],
        });
        for (slot, &k) in kids.iter().enumerate() {
            let node = &bvh.nodes[k];
            let bb = node.aabb();
            let child = if node.is_leaf() {
                self.leaf(bvh, k, tris)?
            } else {
                self.inner(bvh, k, tris)?
            };
            let n4 = &mut self.nodes[me];
            for axis in 0..3 {
                n4.b[axis][slot] = bb.min[axis];
                n4.b[axis + 3][slot] = bb.max[axis];
            }
            n4.child[slot] = child;
        }
        Ok(me as u32)
    }

    /// Emits the triangle blocks of the binary leaf `n`; returns the child code.
    fn leaf(&mut self, bvh: &Bvh2, n: usize, tris: &[[Vec3; 3]]) -> Result<u32, TooLargeLeaf> {
        let node = &bvh.nodes[n];
        let start = node.first_index as usize;
        let prims = &bvh.primitive_indices[start..start + node.prim_count as usize];
        let count = prims.len().div_ceil(4);
        if count == 0 || count > MAX_BLOCKS || self.blocks.len() >= INDEX_MASK as usize {
            return Err(TooLargeLeaf);
        }
        let first = self.blocks.len() as u32;
        for chunk in prims.chunks(4) {
            let nan = Vec4::splat(f32::NAN);
            let mut block = Tri4 {
                a: [nan; 3],
                e1: [nan; 3],
                e2: [nan; 3],
                degenerate: Vec4::INFINITY,
                prim: [EMPTY; 4],
            };
            for (lane, &p) in chunk.iter().enumerate() {
                let [a, b, c] = tris[p as usize];
                let (e1, e2) = (b - a, c - a);
                for axis in 0..3 {
                    block.a[axis][lane] = a[axis];
                    block.e1[axis][lane] = e1[axis];
                    block.e2[axis][lane] = e2[axis];
                }
                block.degenerate[lane] = 1e-18 * e1.length_squared() * e2.length_squared();
                block.prim[lane] = p;
            }
            self.blocks.push(block);
        }
        Ok(LEAF | ((count as u32 - 1) << COUNT_SHIFT) | first)
    }

    /// The nearest hit along the ray `origin + t·direction`, t ≥ 0. `stack` is scratch space
    /// (reused between rays to avoid an allocation per ray).
    pub(crate) fn cast(
        &self,
        origin: Vec3,
        direction: Vec3,
        stack: &mut Vec<(u32, f32)>,
    ) -> Option<WideHit> {
        let ray = RayLanes::new(origin, direction);
        let mut best = WideHit {
            prim: EMPTY,
            t: f32::INFINITY,
            u: 0.0,
            v: 0.0,
        };
        if self.root_leaf != EMPTY {
            self.leaf_hit(&ray, self.root_leaf, &mut best);
        } else if !self.nodes.is_empty() {
            stack.clear();
            let mut cur = 0u32;
            'traverse: loop {
                // descend: the nearest hit child becomes the current node, the others wait on
                // the stack (one hit, the common case, touches no stack at all)
                while cur & LEAF == 0 {
                    let n = &self.nodes[cur as usize];
                    let (near, mut mask) = ray.boxes(n, best.t);
                    if mask == 0 {
                        cur = EMPTY;
                        break;
                    }
                    let a = mask.trailing_zeros() as usize;
                    mask &= mask - 1;
                    if mask == 0 {
                        cur = n.child[a];
                        continue;
                    }
                    let b = mask.trailing_zeros() as usize;
                    mask &= mask - 1;
                    let (mut ca, mut da) = (n.child[a], near[a]);
                    let (mut cb, mut db) = (n.child[b], near[b]);
                    if db < da {
                        std::mem::swap(&mut ca, &mut cb);
                        std::mem::swap(&mut da, &mut db);
                    }
                    if mask == 0 {
                        stack.push((cb, db));
                        cur = ca;
                        continue;
                    }
                    // three or four: sort the few entries by distance, push all but the nearest
                    let mut more = [(ca, da), (cb, db), (EMPTY, 0.0), (EMPTY, 0.0)];
                    let mut k = 2;
                    while mask != 0 {
                        let i = mask.trailing_zeros() as usize;
                        mask &= mask - 1;
                        let entry = (n.child[i], near[i]);
                        let mut j = k;
                        while j > 0 && more[j - 1].1 > entry.1 {
                            more[j] = more[j - 1];
                            j -= 1;
                        }
                        more[j] = entry;
                        k += 1;
                    }
                    for &e in more[1..k].iter().rev() {
                        stack.push(e);
                    }
                    cur = more[0].0;
                }
                if cur != EMPTY {
                    self.leaf_hit(&ray, cur, &mut best);
                }
                // next waiting subtree that could still hold a nearer hit
                loop {
                    let Some((c, d)) = stack.pop() else {
                        break 'traverse;
                    };
                    if d <= best.t {
                        cur = c;
                        break;
                    }
                }
            }
        }
        (best.prim != EMPTY).then_some(best)
    }

    fn leaf_hit(&self, ray: &RayLanes, code: u32, best: &mut WideHit) {
        let first = (code & INDEX_MASK) as usize;
        let count = ((code & !LEAF) >> COUNT_SHIFT) as usize + 1;
        for block in &self.blocks[first..first + count] {
            ray.triangles(block, best);
        }
    }
}

/// One ray splatted into SIMD lanes, with the slab test's near/far plane choice per axis.
struct RayLanes {
    o: [Vec4; 3],
    d: [Vec4; 3],
    inv: [Vec4; 3],
    near: [usize; 3],
    far: [usize; 3],
}

impl RayLanes {
    fn new(origin: Vec3, direction: Vec3) -> Self {
        // a zero component would make 0·∞ = NaN in the slab test; a tiny one of the same
        // sign gives the same answer (the slab is then hit everywhere or nowhere)
        let inv = direction.to_array().map(|d| {
            let d = if d.abs() < 1e-30 {
                1e-30f32.copysign(d)
            } else {
                d
            };
            1.0 / d
        });
        let o = origin.to_array();
        Self {
            o: o.map(Vec4::splat),
            d: direction.to_array().map(Vec4::splat),
            inv: inv.map(Vec4::splat),
            near: [0, 1, 2].map(|i| if inv[i] >= 0.0 { i } else { i + 3 }),
            far: [0, 1, 2].map(|i| if inv[i] >= 0.0 { i + 3 } else { i }),
        }
    }

    /// Entry distances of the four boxes and the mask of those hit before `t_max`.
    #[inline(always)]
    fn boxes(&self, n: &Node4, t_max: f32) -> ([f32; 4], u32) {
        let mut t0 = Vec4::ZERO;
        let mut t1 = Vec4::splat(t_max);
        for axis in 0..3 {
            let nearp = n.b[self.near[axis]];
            let farp = n.b[self.far[axis]];
            // (b − o)·inv rather than b·inv − o·inv: the latter cancels badly for the huge
            // inverses of near-axis-parallel rays
            t0 = t0.max((nearp - self.o[axis]) * self.inv[axis]);
            t1 = t1.min((farp - self.o[axis]) * self.inv[axis]);
        }
        (t0.to_array(), t0.cmple(t1).bitmask())
    }

    /// Möller–Trumbore on four triangles; updates `best` with the nearest hit.
    #[inline(always)]
    fn triangles(&self, tri: &Tri4, best: &mut WideHit) {
        let (t, u, v, ok) = moller_trumbore(&self.o, &self.d, tri, Vec4::splat(best.t));
        let mut mask = ok.bitmask();
        while mask != 0 {
            let lane = mask.trailing_zeros() as usize;
            mask &= mask - 1;
            if t[lane] < best.t {
                *best = WideHit {
                    prim: tri.prim[lane],
                    t: t[lane],
                    u: u[lane],
                    v: v[lane],
                };
            }
        }
    }
}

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
                let di = if d[axis].abs() < 1e-30 {
                    1e-30f32.copysign(d[axis])
                } else {
                    d[axis]
                };
                p.o[g][axis][l] = o[axis];
                p.d[g][axis][l] = d[axis];
                p.inv[g][axis][l] = 1.0 / di;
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
                let da = if d[a].abs() < 1e-30 {
                    1e-30f32.copysign(d[a])
                } else {
                    d[a]
                };
                pos[a] |= da > 0.0;
                neg[a] |= da < 0.0;
                i_lo[a] = i_lo[a].min(1.0 / da);
                i_hi[a] = i_hi[a].max(1.0 / da);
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

/// Lane-wise Möller–Trumbore (same operations and thresholds as cgar-math's scalar test):
/// distance, barycentrics and the mask of lanes that hit nearer than `t_max`.
#[inline(always)]
fn moller_trumbore(
    o: &[Vec4; 3],
    d: &[Vec4; 3],
    tri: &Tri4,
    t_max: Vec4,
) -> (Vec4, Vec4, Vec4, BVec4A) {
    let cross = |a: &[Vec4; 3], b: &[Vec4; 3]| {
        [
            a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0],
        ]
    };
    let dot = |a: &[Vec4; 3], b: &[Vec4; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
    let pvec = cross(d, &tri.e2);
    let det = dot(&tri.e1, &pvec);
    let inv = Vec4::ONE / det;
    let tvec = [o[0] - tri.a[0], o[1] - tri.a[1], o[2] - tri.a[2]];
    let u = dot(&tvec, &pvec) * inv;
    let qvec = cross(&tvec, &tri.e1);
    let v = dot(d, &qvec) * inv;
    let t = dot(&tri.e2, &qvec) * inv;
    // NaN padding lanes fail every comparison; det² > threshold also rejects det = ∞/NaN
    let ok = (det * det).cmpgt(tri.degenerate)
        & det.is_finite_mask()
        & u.cmpge(Vec4::ZERO)
        & u.cmple(Vec4::ONE)
        & v.cmpge(Vec4::ZERO)
        & (u + v).cmple(Vec4::ONE)
        & t.cmpge(Vec4::ZERO)
        & t.cmplt(t_max);
    (t, u, v, ok)
}
