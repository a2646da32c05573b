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

mod packet;

pub use packet::PACKET;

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

/// A tree the encoding cannot hold: a leaf of more than 64 triangles or more than 2²⁷ leaf
/// blocks.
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

/// 1 / d for slab tests. A zero component would make 0·∞ = NaN there; a tiny one of the same
/// sign gives the same answer (the slab is then hit everywhere or nowhere).
fn slab_inverse(d: f32) -> f32 {
    1.0 / if d.abs() < 1e-30 {
        1e-30f32.copysign(d)
    } else {
        d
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
        let inv = direction.to_array().map(slab_inverse);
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
