//! The lit shader's Blinn-Phong model on the CPU, term by term (Skript 5 names the lighting
//! model; the formulas are the field's, `lecture_notes` 10): for one surface point, the
//! ambient, diffuse and specular parts of the directional light, each point light's share, the
//! sum in linear light and its sRGB encoding — what `lit.wgsl` computes for that pixel.
//!
//! With n̂ the unit normal, l̂ the unit direction to the light, v̂ to the eye, ĥ = (l̂ + v̂)/|l̂ + v̂|,
//! base colour c (material × texel), ambient fraction a, light colour L, specular strength k_s
//! and shininess s:
//!
//! - directional: c·(a + (1 − a)·max(n̂·l̂, 0))·L + k_s·max(n̂·ĥ, 0)^s·L (the specular part only
//!   where n̂·l̂ > 0);
//! - each point light at distance r, range R, colour×intensity P: (c·max(n̂·l̂ₚ, 0) +
//!   k_s·max(n̂·ĥₚ, 0)^s)·P·w(r)²/r² with the window w(r) = clamp(1 − (r/R)⁴, 0, 1)
//!   (inverse-square falloff that reaches zero at R).
//!
//! ```
//! use cgar_render::renderer::{DirectionalLight, Lights, Material};
//! use cgar_render::shading::{SurfacePoint, shade};
//! use glam::Vec3;
//!
//! // a surface facing the light head on, seen along its normal: n·l = n·h = 1
//! let point = SurfacePoint { position: Vec3::ZERO, normal: Vec3::Z, base: Vec3::splat(0.5) };
//! let light = DirectionalLight { direction: -Vec3::Z, color: Vec3::ONE, ambient: 0.2 };
//! let material = Material { specular: 0.25, ..Material::default() };
//! let s = shade(&point, Vec3::new(0.0, 0.0, 5.0), &material, &Lights::directional(light));
//! // 0.5·(0.2 + 0.8·1) + 0.25·1 = 0.75
//! assert!((s.linear - Vec3::splat(0.75)).length() < 1e-6);
//! ```

use glam::Vec3;

use crate::color::srgb_from_linear;

/// Where the lit shader evaluates the lighting (a frame's [`crate::renderer::Frame::shading`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum ShadingModel {
    /// Per pixel, with the interpolated normal (Phong shading). The default.
    #[default]
    PerPixel,
    /// Per vertex, the colours interpolated across the triangle (Gouraud shading); a texture
    /// multiplies the interpolated colour.
    Gouraud,
    /// Per pixel with the triangle's own normal (flat shading).
    Flat,
}

impl ShadingModel {
    /// All three, for UIs.
    pub const ALL: [ShadingModel; 3] = [
        ShadingModel::PerPixel,
        ShadingModel::Gouraud,
        ShadingModel::Flat,
    ];

    /// Its name.
    pub fn name(self) -> &'static str {
        match self {
            ShadingModel::PerPixel => "per pixel (Phong)",
            ShadingModel::Gouraud => "per vertex (Gouraud)",
            ShadingModel::Flat => "flat",
        }
    }

    /// The shader's code for it (the frame uniform's `point_count.y`).
    pub(crate) fn code(self) -> u32 {
        match self {
            ShadingModel::PerPixel => 0,
            ShadingModel::Gouraud => 1,
            ShadingModel::Flat => 2,
        }
    }
}

/// A triangle corner: world position and normal.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Corner {
    /// World position, m.
    pub position: Vec3,
    /// World normal (any length).
    pub normal: Vec3,
}

/// The pixel at barycentric weights `weights` (of corners 0, 1, 2; they sum to 1) of a
/// triangle, as `model` shades it: per pixel with the interpolated normal, flat with the
/// triangle's normal (turned to the side of the interpolated one; where that lies in the
/// face's plane, the normal the winding gives, counter-clockwise about it), or Gouraud —
/// every term shaded at the corners with the material's base colour and blended with the
/// weights, then multiplied by `texel`. `base` is the material's linear RGB base colour, `texel` the
/// texture's (white when untextured).
#[allow(clippy::too_many_arguments)]
pub fn shade_triangle(
    model: ShadingModel,
    corners: &[Corner; 3],
    weights: Vec3,
    base: Vec3,
    texel: Vec3,
    eye: Vec3,
    material: &Material,
    lights: &Lights,
) -> Shading {
    let w = weights.to_array();
    let position: Vec3 = (0..3).map(|i| corners[i].position * w[i]).sum();
    let smooth: Vec3 = (0..3).map(|i| corners[i].normal * w[i]).sum();
    match model {
        ShadingModel::PerPixel | ShadingModel::Flat => {
            let normal = if model == ShadingModel::Flat {
                let [a, b, c] = corners.map(|k| k.position);
                let face = (b - a).cross(c - a);
                if face.dot(smooth) < 0.0 { -face } else { face }
            } else {
                smooth
            };
            let point = SurfacePoint {
                position,
                normal,
                base: base * texel,
            };
            shade(&point, eye, material, lights)
        }
        ShadingModel::Gouraud => {
            let at: Vec<Shading> = corners
                .iter()
                .map(|k| {
                    let point = SurfacePoint {
                        position: k.position,
                        normal: k.normal,
                        base,
                    };
                    shade(&point, eye, material, lights)
                })
                .collect();
            let blend3 = |f: &dyn Fn(&Shading) -> Vec3| -> Vec3 {
                (0..3).map(|i| f(&at[i]) * w[i]).sum::<Vec3>() * texel
            };
            let blend1 =
                |f: &dyn Fn(&Shading) -> f32| -> f32 { (0..3).map(|i| f(&at[i]) * w[i]).sum() };
            let points = (0..at[0].points.len())
                .map(|j| PointShare {
                    distance: blend1(&|s| s.points[j].distance),
                    attenuation: blend1(&|s| s.points[j].attenuation),
                    n_dot_l: blend1(&|s| s.points[j].n_dot_l),
                    diffuse: blend3(&|s| s.points[j].diffuse),
                    specular: blend3(&|s| s.points[j].specular),
                })
                .collect();
            let linear = blend3(&|s| s.linear);
            Shading {
                n_dot_l: blend1(&|s| s.n_dot_l),
                n_dot_h: blend1(&|s| s.n_dot_h),
                ambient: blend3(&|s| s.ambient),
                diffuse: blend3(&|s| s.diffuse),
                specular: blend3(&|s| s.specular),
                points,
                linear,
                srgb8: srgb8(linear),
            }
        }
    }
}

/// Linear RGB to 8-bit sRGB, clamped, rounded.
fn srgb8(linear: Vec3) -> [u8; 3] {
    let encode = |x: f32| (srgb_from_linear(x.clamp(0.0, 1.0)) * 255.0).round() as u8;
    [encode(linear.x), encode(linear.y), encode(linear.z)]
}
use crate::renderer::{Lights, MAX_POINT_LIGHTS, Material, PointLight};

/// A point of a surface as the fragment shader sees it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SurfacePoint {
    /// World position, m.
    pub position: Vec3,
    /// The (interpolated) normal; normalised here.
    pub normal: Vec3,
    /// Linear RGB base colour: the material's times the texel's.
    pub base: Vec3,
}

/// One point light's share.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointShare {
    /// Distance to the light, m.
    pub distance: f32,
    /// w(r)²/r², the falloff.
    pub attenuation: f32,
    /// max(n̂·l̂ₚ, 0).
    pub n_dot_l: f32,
    /// c·(n̂·l̂ₚ)·P·att.
    pub diffuse: Vec3,
    /// k_s·(n̂·ĥₚ)^s·P·att.
    pub specular: Vec3,
}

/// The terms of one pixel.
#[derive(Debug, Clone, PartialEq)]
pub struct Shading {
    /// max(n̂·l̂, 0) of the directional light.
    pub n_dot_l: f32,
    /// max(n̂·ĥ, 0) of the directional light.
    pub n_dot_h: f32,
    /// c·a·L.
    pub ambient: Vec3,
    /// c·(1 − a)·(n̂·l̂)·L.
    pub diffuse: Vec3,
    /// k_s·(n̂·ĥ)^s·L (zero where n̂·l̂ ≤ 0).
    pub specular: Vec3,
    /// Each point light's share (the first [`MAX_POINT_LIGHTS`]).
    pub points: Vec<PointShare>,
    /// The sum, linear light.
    pub linear: Vec3,
    /// The sum encoded to 8-bit sRGB (clamped), as the render target stores it.
    pub srgb8: [u8; 3],
}

/// Shades `point` seen from `eye` under `lights` with `material`'s specular strength and
/// shininess (its base colour is already in `point.base`).
pub fn shade(point: &SurfacePoint, eye: Vec3, material: &Material, lights: &Lights) -> Shading {
    let n = point.normal.normalize_or_zero();
    let v = (eye - point.position).normalize_or_zero();
    let d = &lights.directional;
    let l = (-d.direction).normalize_or_zero();
    let h = (l + v).normalize_or_zero();
    let n_dot_l = n.dot(l).max(0.0);
    let n_dot_h = n.dot(h).max(0.0);
    let spec = |ndl: f32, ndh: f32| {
        if ndl > 0.0 {
            ndh.powf(material.shininess)
        } else {
            0.0
        }
    };
    let c = point.base;
    let ambient = c * d.ambient * d.color;
    let diffuse = c * ((1.0 - d.ambient) * n_dot_l) * d.color;
    let specular = d.color * (material.specular * spec(n_dot_l, n_dot_h));
    let points: Vec<PointShare> = lights
        .points
        .iter()
        .take(MAX_POINT_LIGHTS)
        .map(|p| point_share(p, point.position, n, v, c, material, spec))
        .collect();
    let linear =
        ambient + diffuse + specular + points.iter().map(|p| p.diffuse + p.specular).sum::<Vec3>();
    Shading {
        n_dot_l,
        n_dot_h,
        ambient,
        diffuse,
        specular,
        points,
        linear,
        srgb8: srgb8(linear),
    }
}

fn point_share(
    p: &PointLight,
    at: Vec3,
    n: Vec3,
    v: Vec3,
    c: Vec3,
    material: &Material,
    spec: impl Fn(f32, f32) -> f32,
) -> PointShare {
    let d = p.position - at;
    let dist2 = d.length_squared().max(1e-4);
    let lp = d / dist2.sqrt();
    let x = dist2 / (p.range * p.range);
    let window = (1.0 - x * x).clamp(0.0, 1.0);
    let attenuation = window * window / dist2;
    let n_dot_l = n.dot(lp).max(0.0);
    let hp = (lp + v).normalize_or_zero();
    let light = p.color * p.intensity * attenuation;
    PointShare {
        distance: dist2.sqrt(),
        attenuation,
        n_dot_l,
        diffuse: c * n_dot_l * light,
        specular: light * (material.specular * spec(n_dot_l, n.dot(hp).max(0.0))),
    }
}

#[cfg(test)]
#[path = "shading_tests.rs"]
mod tests;
