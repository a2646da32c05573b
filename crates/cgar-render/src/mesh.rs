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
    /// A mesh; computes area-weighted vertex normals when `normals` is empty. Fails for
    /// indices out of range, a count not divisible by three, or non-finite positions.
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
            normals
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
}
