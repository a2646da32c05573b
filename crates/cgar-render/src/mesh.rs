//! Triangle meshes and the procedural shapes the project owns.

use glam::Vec3;

use crate::error::{RenderError, Result};

/// An indexed triangle mesh.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Mesh {
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// Vertex normals (unit), one per position.
    pub normals: Vec<Vec3>,
    /// Triangles, three indices each, counter-clockwise seen from outside.
    pub indices: Vec<u32>,
    /// Texture coordinates, one per position, or empty (then all (0, 0)).
    pub uvs: Vec<glam::Vec2>,
}

impl Mesh {
    /// A mesh; computes area-weighted vertex normals when `normals` is empty and normalises
    /// given ones. Fails for indices out of range, a count not divisible by three, non-finite
    /// positions, or a given normal that is zero or not finite.
    pub fn new(positions: Vec<Vec3>, normals: Vec<Vec3>, indices: Vec<u32>) -> Result<Self> {
        if !indices.len().is_multiple_of(3) {
            return Err(RenderError::Mesh(format!(
                "{} indices do not form triangles",
                indices.len()
            )));
        }
        if let Some(i) = indices.iter().find(|&&i| i as usize >= positions.len()) {
            return Err(RenderError::Mesh(format!(
                "index {i} past {} vertices",
                positions.len()
            )));
        }
        if positions.iter().any(|p| !p.is_finite()) {
            return Err(RenderError::Mesh("non-finite vertex position".into()));
        }
        let normals = if normals.is_empty() {
            vertex_normals(&positions, &indices)
        } else if normals.len() != positions.len() {
            return Err(RenderError::Mesh(format!(
                "{} normals for {} vertices",
                normals.len(),
                positions.len()
            )));
        } else {
            // glTF and OBJ want unit normals; files slip, and the shader assumes unit length
            let unit: Vec<Vec3> = normals.iter().map(|v| v.normalize_or_zero()).collect();
            if let Some(i) = unit.iter().position(|v| *v == Vec3::ZERO) {
                return Err(RenderError::Mesh(format!(
                    "normal {i} ({}) is zero or not finite",
                    normals[i]
                )));
            }
            unit
        };
        Ok(Self {
            positions,
            normals,
            indices,
            uvs: Vec::new(),
        })
    }

    /// Sets texture coordinates (one per vertex); fails for a wrong count or non-finite value.
    pub fn with_uvs(mut self, uvs: Vec<glam::Vec2>) -> Result<Self> {
        if uvs.len() != self.positions.len() || uvs.iter().any(|u| !u.is_finite()) {
            return Err(RenderError::Mesh(format!(
                "{} texture coordinates for {} vertices",
                uvs.len(),
                self.positions.len()
            )));
        }
        self.uvs = uvs;
        Ok(self)
    }

    /// A square of side `size` in the x–z plane facing +y, split into n × n quads, with UVs
    /// running 0..`uv_scale` across it.
    pub fn plane(size: f32, n: u32, uv_scale: f32) -> Result<Self> {
        if n == 0 || !(size > 0.0 && size.is_finite()) || !uv_scale.is_finite() {
            return Err(RenderError::Mesh(
                "a plane needs n ≥ 1 and a positive size".into(),
            ));
        }
        let mut m = Mesh::default();
        for j in 0..=n {
            for i in 0..=n {
                let (s, t) = (i as f32 / n as f32, j as f32 / n as f32);
                m.positions
                    .push(Vec3::new((s - 0.5) * size, 0.0, (t - 0.5) * size));
                m.normals.push(Vec3::Y);
                m.uvs.push(glam::Vec2::new(s, t) * uv_scale);
            }
        }
        let w = n + 1;
        for j in 0..n {
            for i in 0..n {
                let (a, b, c, d) = (
                    j * w + i,
                    j * w + i + 1,
                    (j + 1) * w + i + 1,
                    (j + 1) * w + i,
                );
                m.indices.extend([a, c, b, a, d, c]);
            }
        }
        Ok(m)
    }

    /// The axis-aligned cube [−h, h]³ with flat faces (24 vertices, 12 triangles).
    pub fn cube(half: f32) -> Self {
        let mut m = Mesh::default();
        let faces = [
            (Vec3::X, Vec3::Y),
            (Vec3::NEG_X, Vec3::Y),
            (Vec3::Y, Vec3::Z),
            (Vec3::NEG_Y, Vec3::Z),
            (Vec3::Z, Vec3::Y),
            (Vec3::NEG_Z, Vec3::Y),
        ];
        for (n, up) in faces {
            let right = up.cross(n);
            let base = m.positions.len() as u32;
            for (s, t) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                m.positions.push((n + right * s + up * t) * half);
                m.normals.push(n);
                m.uvs
                    .push(glam::Vec2::new((s + 1.0) * 0.5, (1.0 - t) * 0.5));
            }
            m.indices
                .extend([base, base + 1, base + 2, base, base + 2, base + 3]);
        }
        m
    }

    /// A UV sphere of `radius` with `rings` × `segments` quads.
    pub fn uv_sphere(radius: f32, rings: u32, segments: u32) -> Result<Self> {
        if rings < 2 || segments < 3 || !(radius > 0.0 && radius.is_finite()) {
            return Err(RenderError::Mesh(
                "a sphere needs ≥ 2 rings, ≥ 3 segments and a positive radius".into(),
            ));
        }
        let mut m = Mesh::default();
        for r in 0..=rings {
            let theta = core::f32::consts::PI * r as f32 / rings as f32;
            for s in 0..=segments {
                let phi = core::f32::consts::TAU * s as f32 / segments as f32;
                let n = Vec3::new(
                    theta.sin() * phi.cos(),
                    theta.cos(),
                    -theta.sin() * phi.sin(),
                );
                m.positions.push(n * radius);
                m.normals.push(n);
                m.uvs.push(glam::Vec2::new(
                    s as f32 / segments as f32,
                    r as f32 / rings as f32,
                ));
            }
        }
        let w = segments + 1;
        for r in 0..rings {
            for s in 0..segments {
                let (a, b, c, d) = (
                    r * w + s,
                    (r + 1) * w + s,
                    (r + 1) * w + s + 1,
                    r * w + s + 1,
                );
                m.indices.extend([a, b, c, a, c, d]);
            }
        }
        Ok(m)
    }

    /// A capped cylinder along +x from x = 0 to `length`, `radius`, with `rings` + 1 rings of
    /// `segments` vertices along its length (the skinning scenes bend it).
    pub fn cylinder(radius: f32, length: f32, rings: u32, segments: u32) -> Result<Self> {
        if rings < 1
            || segments < 3
            || !(radius > 0.0 && length > 0.0 && radius.is_finite() && length.is_finite())
        {
            return Err(RenderError::Mesh(
                "a cylinder needs ≥ 1 ring, ≥ 3 segments and positive sizes".into(),
            ));
        }
        let mut m = Mesh::default();
        for r in 0..=rings {
            let x = length * r as f32 / rings as f32;
            for k in 0..segments {
                let a = core::f32::consts::TAU * k as f32 / segments as f32;
                let n = Vec3::new(0.0, a.cos(), a.sin());
                m.positions.push(Vec3::new(x, 0.0, 0.0) + n * radius);
                m.normals.push(n);
                m.uvs.push(glam::Vec2::new(
                    k as f32 / segments as f32,
                    r as f32 / rings as f32,
                ));
            }
        }
        for r in 0..rings {
            for k in 0..segments {
                let (a, b) = (r * segments + k, r * segments + (k + 1) % segments);
                let (c, d) = (a + segments, b + segments);
                m.indices.extend([a, b, d, a, d, c]);
            }
        }
        // caps: a centre vertex and a fan, with flat normals
        for (x, n) in [(0.0, Vec3::NEG_X), (length, Vec3::X)] {
            let centre = m.positions.len() as u32;
            m.positions.push(Vec3::new(x, 0.0, 0.0));
            m.normals.push(n);
            m.uvs.push(glam::Vec2::splat(0.5));
            let first = m.positions.len() as u32;
            for k in 0..segments {
                let a = core::f32::consts::TAU * k as f32 / segments as f32;
                m.positions
                    .push(Vec3::new(x, radius * a.cos(), radius * a.sin()));
                m.normals.push(n);
                m.uvs
                    .push(glam::Vec2::new(0.5 + 0.5 * a.cos(), 0.5 + 0.5 * a.sin()));
            }
            for k in 0..segments {
                let (p, q) = (first + k, first + (k + 1) % segments);
                if n.x > 0.0 {
                    m.indices.extend([centre, p, q])
                } else {
                    m.indices.extend([centre, q, p])
                }
            }
        }
        Ok(m)
    }

    /// Writes the mesh as Wavefront OBJ text (positions, normals, texture coordinates when
    /// present, 1-based faces), so generated models can live in `assets/`.
    pub fn to_obj(&self, name: &str) -> String {
        use std::fmt::Write;
        let mut s = format!("# written by cgar-render\no {name}\n");
        for p in &self.positions {
            let _ = writeln!(s, "v {} {} {}", p.x, p.y, p.z);
        }
        for n in &self.normals {
            let _ = writeln!(s, "vn {} {} {}", n.x, n.y, n.z);
        }
        let uv = self.uvs.len() == self.positions.len();
        if uv {
            for t in &self.uvs {
                let _ = writeln!(s, "vt {} {}", t.x, 1.0 - t.y);
            }
        }
        for f in self.indices.chunks_exact(3) {
            let v = |i: u32| {
                if uv {
                    format!("{0}/{0}/{0}", i + 1)
                } else {
                    format!("{0}//{0}", i + 1)
                }
            };
            let _ = writeln!(s, "f {} {} {}", v(f[0]), v(f[1]), v(f[2]));
        }
        s
    }

    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.indices.len() / 3
    }
}

/// Area-weighted vertex normals (the cross product's length is twice the triangle's area).
pub fn vertex_normals(positions: &[Vec3], indices: &[u32]) -> Vec<Vec3> {
    let mut n = vec![Vec3::ZERO; positions.len()];
    for t in indices.chunks_exact(3) {
        let (a, b, c) = (t[0] as usize, t[1] as usize, t[2] as usize);
        let face = (positions[b] - positions[a]).cross(positions[c] - positions[a]);
        n[a] += face;
        n[b] += face;
        n[c] += face;
    }
    n.into_iter().map(|v| v.normalize_or(Vec3::Y)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::golden::base64;

    /// The smallest sphere is 2 rings × 3 segments; one fewer of either, or a radius that is
    /// not positive and finite, is refused on its own. Its vertices lie on the sphere.
    #[test]
    fn sphere_arguments_are_checked_one_by_one() {
        let s = Mesh::uv_sphere(2.0, 2, 3).unwrap();
        assert_eq!(s.positions.len(), 3 * 4);
        assert!(s.positions.iter().all(|p| (p.length() - 2.0).abs() < 1e-5));
        // UVs: u = segment / segments along each ring, v = ring / rings down the sphere
        let want: Vec<glam::Vec2> = (0..3)
            .flat_map(|r| (0..4).map(move |k| glam::Vec2::new(k as f32 / 3.0, r as f32 / 2.0)))
            .collect();
        assert_eq!(s.uvs, want);
        assert!(Mesh::uv_sphere(2.0, 1, 3).is_err());
        assert!(Mesh::uv_sphere(2.0, 2, 2).is_err());
        for r in [0.0, -1.0, f32::NAN, f32::INFINITY] {
            assert!(Mesh::uv_sphere(r, 2, 3).is_err(), "radius {r}");
        }
    }

    /// Each bad argument alone is refused; the smallest plane is 2×2 vertices with UVs 0..s.
    #[test]
    fn plane_and_uv_arguments_are_checked_one_by_one() {
        assert!(Mesh::plane(1.0, 0, 1.0).is_err());
        for size in [0.0, -1.0, f32::NAN, f32::INFINITY] {
            assert!(Mesh::plane(size, 1, 1.0).is_err(), "size {size}");
        }
        for uv in [f32::NAN, f32::INFINITY] {
            assert!(Mesh::plane(1.0, 1, uv).is_err(), "uv scale {uv}");
        }
        // n = 3: 18 triangles, each half of a (2/3)² cell, tiling the 2 × 2 square
        let p = Mesh::plane(2.0, 3, 1.0).unwrap();
        let areas: Vec<f32> = p
            .indices
            .chunks_exact(3)
            .map(|t| {
                let [a, b, c] = [0, 1, 2].map(|k| p.positions[t[k] as usize]);
                0.5 * (b - a).cross(c - a).length()
            })
            .collect();
        assert_eq!(areas.len(), 18);
        let cell = (2.0f32 / 3.0).powi(2) * 0.5;
        assert!(areas.iter().all(|a| (a - cell).abs() < 1e-5), "{areas:?}");
        let p = Mesh::plane(2.0, 1, 3.0).unwrap();
        assert_eq!((p.positions.len(), p.triangle_count()), (4, 2));
        assert_eq!(p.positions[3], Vec3::new(1.0, 0.0, 1.0));
        assert_eq!(p.uvs[3], glam::Vec2::new(3.0, 3.0));
        let tri = || Mesh::new(vec![Vec3::ZERO, Vec3::X, Vec3::Y], vec![], vec![0, 1, 2]).unwrap();
        assert!(
            tri().with_uvs(vec![glam::Vec2::ZERO; 2]).is_err(),
            "too few"
        );
        let mut nan = vec![glam::Vec2::ZERO; 3];
        nan[1].y = f32::NAN;
        assert!(tri().with_uvs(nan).is_err(), "a NaN coordinate");
        assert_eq!(
            tri().with_uvs(vec![glam::Vec2::ONE; 3]).unwrap().uvs.len(),
            3
        );
    }

    #[test]
    fn cylinder_is_closed_and_outward() {
        let c = Mesh::cylinder(0.2, 2.0, 8, 12).unwrap();
        // closed: every edge, taken between vertex *positions* (the caps have vertices of their
        // own on the rims, for their own normals), is shared by exactly two triangles, once in
        // each direction (consistently wound)
        let key = |i: u32| {
            (c.positions[i as usize] * 1e4)
                .round()
                .as_ivec3()
                .to_array()
        };
        let mut edges = std::collections::HashMap::new();
        for t in c.indices.chunks_exact(3) {
            for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
                let (ka, kb) = (key(a), key(b));
                assert_ne!(ka, kb, "a degenerate edge");
                let e = edges.entry((ka.min(kb), ka.max(kb))).or_insert((0, 0));
                if ka < kb { e.0 += 1 } else { e.1 += 1 }
            }
        }
        assert!(
            edges.values().all(|&k| k == (1, 1)),
            "open or doubly-used edges: {:?}",
            edges
                .iter()
                .filter(|(_, k)| **k != (1, 1))
                .take(4)
                .collect::<Vec<_>>()
        );
        // Euler's formula for a closed genus-0 surface: V − E + F = 2 (positions, not indices)
        let v: std::collections::HashSet<_> = (0..c.positions.len() as u32).map(key).collect();
        let f = c.indices.len() / 3;
        assert_eq!(v.len() as i64 - edges.len() as i64 + f as i64, 2);
        let side_tris = 8 * 12 * 2;
        for t in c.indices.chunks_exact(3).take(side_tris) {
            let (a, b, d) = (
                c.positions[t[0] as usize],
                c.positions[t[1] as usize],
                c.positions[t[2] as usize],
            );
            let n = (b - a).cross(d - a);
            let mid = (a + b + d) / 3.0;
            assert!(
                n.dot(Vec3::new(0.0, mid.y, mid.z)) > 0.0,
                "side faces point outwards"
            );
        }
        assert!(Mesh::cylinder(0.0, 1.0, 1, 3).is_err());
    }

    #[test]
    fn obj_writer_round_trips_through_the_loader() {
        let m = Mesh::cube(0.5);
        let dir = std::env::temp_dir().join(format!("cgar-objw-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("cube.obj");
        std::fs::write(&p, m.to_obj("cube")).unwrap();
        let back = crate::loaders::load_obj(&p).unwrap();
        assert_eq!(back.len(), 1);
        let b = &back[0].mesh;
        assert_eq!(b.triangle_count(), 12);
        for (x, y) in b.positions.iter().zip(&m.positions) {
            assert!((*x - *y).length() < 1e-6);
        }
        for (x, y) in b.uvs.iter().zip(&m.uvs) {
            assert!((*x - *y).length() < 1e-6);
        }
    }

    /// Area weighting by hand: v₀ is shared by a triangle of area 2 facing +z (face vector
    /// (2,0,0) × (0,2,0) = (0,0,4)) and one of area ½ facing +y ((0,0,1) × (1,0,0) = (0,1,0)):
    /// its normal is (0, 1, 4)/√17; a vertex of the first alone gets +z; a degenerate
    /// triangle's lone vertex falls back to +y.
    #[test]
    fn vertex_normals_are_area_weighted() {
        let p = vec![
            Vec3::ZERO,
            Vec3::new(2.0, 0.0, 0.0),
            Vec3::new(0.0, 2.0, 0.0),
            Vec3::new(0.0, 0.0, 1.0),
            Vec3::new(1.0, 0.0, 0.0),
            Vec3::new(5.0, 5.0, 5.0),
            Vec3::new(6.0, 6.0, 6.0),
        ];
        let n = vertex_normals(&p, &[0, 1, 2, 0, 3, 4, 5, 6, 6]);
        assert!((n[0] - Vec3::new(0.0, 1.0, 4.0) / 17f32.sqrt()).length() < 1e-6);
        assert!((n[2] - Vec3::Z).length() < 1e-6);
        assert!((n[3] - Vec3::Y).length() < 1e-6);
        assert_eq!(n[5], Vec3::Y, "a degenerate triangle gives no direction");
        // Mesh::new computes them when the file has none
        let m = Mesh::new(p[..3].to_vec(), vec![], vec![0, 1, 2]).unwrap();
        assert!(m.normals.iter().all(|v| (*v - Vec3::Z).length() < 1e-6));
    }

    #[test]
    fn cube_faces_point_outwards() {
        let c = Mesh::cube(1.0);
        assert_eq!((c.positions.len(), c.triangle_count()), (24, 12));
        for t in c.indices.chunks_exact(3) {
            let (a, b, d) = (
                c.positions[t[0] as usize],
                c.positions[t[1] as usize],
                c.positions[t[2] as usize],
            );
            let n = (b - a).cross(d - a).normalize();
            assert!((n - c.normals[t[0] as usize]).length() < 1e-6, "winding");
        }
        // every face carries the whole texture upright: its corners in the order
        // bottom-left, bottom-right, top-right, top-left get (0, 1), (1, 1), (1, 0), (0, 0)
        let quad = [
            glam::Vec2::new(0.0, 1.0),
            glam::Vec2::new(1.0, 1.0),
            glam::Vec2::new(1.0, 0.0),
            glam::Vec2::new(0.0, 0.0),
        ];
        assert_eq!(c.uvs, quad.repeat(6));
        // and the +z face's corners by hand: (−1, −1, 1), (1, −1, 1), (1, 1, 1), (−1, 1, 1)
        let half = Mesh::cube(0.5);
        assert_eq!(
            half.positions[16..20],
            [
                Vec3::new(-0.5, -0.5, 0.5),
                Vec3::new(0.5, -0.5, 0.5),
                Vec3::new(0.5, 0.5, 0.5),
                Vec3::new(-0.5, 0.5, 0.5),
            ]
        );
        let s = Mesh::uv_sphere(1.0, 8, 12).unwrap();
        let recomputed = vertex_normals(&s.positions, &s.indices);
        // interior vertices: computed normals agree with the analytic ones
        for (i, (a, b)) in recomputed.iter().zip(&s.normals).enumerate() {
            if i > 13 && i < s.positions.len() - 13 && i % 13 != 0 && i % 13 != 12 {
                assert!(a.dot(*b) > 0.99, "{i}");
            }
        }
        assert!(Mesh::new(vec![Vec3::ZERO], vec![], vec![0, 0, 1]).is_err());
        assert!(Mesh::new(vec![Vec3::ZERO; 3], vec![], vec![0, 1]).is_err());
        assert!(Mesh::uv_sphere(0.0, 8, 8).is_err());
        let p = Mesh::plane(2.0, 4, 3.0).unwrap();
        assert_eq!(
            (p.positions.len(), p.triangle_count(), p.uvs[24]),
            (25, 32, glam::Vec2::splat(3.0))
        );
        for t in p.indices.chunks_exact(3) {
            let (a, b, d) = (
                p.positions[t[0] as usize],
                p.positions[t[1] as usize],
                p.positions[t[2] as usize],
            );
            assert!((b - a).cross(d - a).y > 0.0, "plane faces +y");
        }
    }

    /// A mesh as a glTF 2.0 file written by hand from the specification (one buffer: positions,
    /// normals, u32 indices; one node translated by `t`), as .gltf with a data URI or as .glb.
    fn to_gltf(m: &Mesh, t: Vec3, glb: bool) -> Vec<u8> {
        let mut bin: Vec<u8> = Vec::new();
        for v in m.positions.iter().chain(&m.normals) {
            for c in v.to_array() {
                bin.extend_from_slice(&c.to_le_bytes());
            }
        }
        for i in &m.indices {
            bin.extend_from_slice(&i.to_le_bytes());
        }
        let n = m.positions.len();
        let (lo, hi) = m.positions.iter().fold(
            (Vec3::splat(f32::INFINITY), Vec3::splat(f32::NEG_INFINITY)),
            |(lo, hi), p| (lo.min(*p), hi.max(*p)),
        );
        let uri = if glb {
            String::new()
        } else {
            format!(
                r#","uri":"data:application/octet-stream;base64,{}""#,
                base64(&bin)
            )
        };
        let json = format!(
            r#"{{"asset":{{"version":"2.0"}},"scene":0,"scenes":[{{"nodes":[0]}}],
"nodes":[{{"mesh":0,"translation":[{tx:?},{ty:?},{tz:?}]}}],
"meshes":[{{"primitives":[{{"attributes":{{"POSITION":0,"NORMAL":1}},"indices":2}}]}}],
"buffers":[{{"byteLength":{len}{uri}}}],
"bufferViews":[{{"buffer":0,"byteOffset":0,"byteLength":{vb}}},{{"buffer":0,"byteOffset":{vb},"byteLength":{vb}}},{{"buffer":0,"byteOffset":{ib0},"byteLength":{ib}}}],
"accessors":[{{"bufferView":0,"componentType":5126,"count":{n},"type":"VEC3","min":[{:?},{:?},{:?}],"max":[{:?},{:?},{:?}]}},
{{"bufferView":1,"componentType":5126,"count":{n},"type":"VEC3"}},
{{"bufferView":2,"componentType":5125,"count":{ni},"type":"SCALAR"}}]}}"#,
            lo.x,
            lo.y,
            lo.z,
            hi.x,
            hi.y,
            hi.z,
            tx = t.x,
            ty = t.y,
            tz = t.z,
            len = bin.len(),
            vb = 12 * n,
            ib0 = 24 * n,
            ib = 4 * m.indices.len(),
            ni = m.indices.len(),
        );
        if !glb {
            return json.into_bytes();
        }
        let mut json = json.into_bytes();
        while !json.len().is_multiple_of(4) {
            json.push(b' ');
        }
        while !bin.len().is_multiple_of(4) {
            bin.push(0);
        }
        let total = 12 + 8 + json.len() + 8 + bin.len();
        let mut out = Vec::with_capacity(total);
        out.extend_from_slice(b"glTF");
        out.extend_from_slice(&2u32.to_le_bytes());
        out.extend_from_slice(&(total as u32).to_le_bytes());
        out.extend_from_slice(&(json.len() as u32).to_le_bytes());
        out.extend_from_slice(b"JSON");
        out.extend_from_slice(&json);
        out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
        out.extend_from_slice(b"BIN\0");
        out.extend_from_slice(&bin);
        out
    }

    #[test]
    fn base64_matches_the_rfc_vectors() {
        for (plain, coded) in [
            ("", ""),
            ("f", "Zg=="),
            ("fo", "Zm8="),
            ("foo", "Zm9v"),
            ("foob", "Zm9vYg=="),
            ("fooba", "Zm9vYmE="),
            ("foobar", "Zm9vYmFy"),
        ] {
            assert_eq!(base64(plain.as_bytes()), coded);
        }
    }

    proptest::proptest! {
        /// A random mesh written as glTF (JSON with a data URI, or GLB) by a writer made from
        /// the specification and read back by cgar's loader: the same positions and indices
        /// bit for bit, the normals within rounding, the node's translation as its matrix.
        #[test]
        fn gltf_round_trip_keeps_the_geometry(
            pts in proptest::collection::vec(proptest::array::uniform3(-100f32..100.0), 3..40),
            tris in proptest::collection::vec(proptest::array::uniform3(0usize..1000), 1..60),
            t in proptest::array::uniform3(-10f32..10.0),
            glb in proptest::bool::ANY,
        ) {
            let n = pts.len();
            let positions: Vec<Vec3> = pts.iter().map(|p| Vec3::from(*p)).collect();
            let indices: Vec<u32> = tris.iter().flat_map(|t| t.map(|i| (i % n) as u32)).collect();
            let m = Mesh::new(positions, vec![], indices).unwrap();
            let t = Vec3::from(t);
            let name = if glb { "m.glb" } else { "m.gltf" };
            let back = crate::loaders::load_gltf_bytes(name, &to_gltf(&m, t, glb))
                .map_err(|e| proptest::test_runner::TestCaseError::fail(e.to_string()))?;
            proptest::prop_assert_eq!(back.len(), 1);
            let b = &back[0].mesh;
            let bits = |v: &[Vec3]| v.iter().flat_map(|p| p.to_array().map(f32::to_bits)).collect::<Vec<_>>();
            proptest::prop_assert_eq!(&b.indices, &m.indices);
            proptest::prop_assert_eq!(bits(&b.positions), bits(&m.positions));
            for (a, c) in m.normals.iter().zip(&b.normals) {
                proptest::prop_assert!((*a - *c).length() < 1e-6, "{a} vs {c}");
            }
            let want = glam::Mat4::from_translation(t);
            proptest::prop_assert!(back[0].world_from_object.abs_diff_eq(want, 1e-6));
        }

        /// A random mesh written as OBJ and read back by cgar's loader has the same triangles:
        /// every corner's position bit for bit (Rust prints the shortest round-trip decimal)
        /// and its normal within rounding.
        #[test]
        fn obj_round_trip_keeps_the_geometry(
            pts in proptest::collection::vec(proptest::array::uniform3(-100f32..100.0), 3..40),
            tris in proptest::collection::vec(proptest::array::uniform3(0usize..1000), 1..60),
        ) {
            let n = pts.len();
            let positions: Vec<Vec3> = pts.iter().map(|p| Vec3::from(*p)).collect();
            let indices: Vec<u32> = tris
                .iter()
                .flat_map(|t| t.map(|i| (i % n) as u32))
                .collect();
            let m = Mesh::new(positions, vec![], indices).unwrap();
            let dir = std::env::temp_dir().join(format!("cgar-objprop-{}", std::process::id()));
            std::fs::create_dir_all(&dir).unwrap();
            let path = dir.join("m.obj");
            std::fs::write(&path, m.to_obj("m")).unwrap();
            let back = crate::loaders::load_obj(&path).unwrap();
            proptest::prop_assert_eq!(back.len(), 1);
            let b = &back[0].mesh;
            proptest::prop_assert_eq!(b.indices.len(), m.indices.len());
            for (i, j) in m.indices.iter().zip(&b.indices) {
                let (p, q) = (m.positions[*i as usize], b.positions[*j as usize]);
                proptest::prop_assert_eq!(p.to_array().map(f32::to_bits), q.to_array().map(f32::to_bits));
                let (a, c) = (m.normals[*i as usize], b.normals[*j as usize]);
                proptest::prop_assert!((a - c).length() < 1e-5, "{a} vs {c}");
            }
        }
    }
}
