//! A key of everything a [`Frame`] draws, so that a view can skip a frame equal to the last.
//! Every type is taken apart field by field with exhaustive patterns: a field added to any of
//! them fails to compile here until it is hashed, so a new field cannot leave stale frames.

use std::hash::{DefaultHasher, Hash, Hasher};

use super::*;
use crate::overlay::{Billboard, LineVertex};

/// Billboards beyond this count are not hashed ([`Frame::content_key`] is `None`): large
/// particle overlays change every frame anyway, and hashing them would cost more than it saves.
pub const MAX_KEYED_BILLBOARDS: usize = 20_000;

fn floats(h: &mut DefaultHasher, v: &[f32]) {
    for x in v {
        x.to_bits().hash(h);
    }
}

impl Frame<'_> {
    /// A hash of everything this frame draws — the pipeline (matrices and size), the lights,
    /// the background, the backdrop (by its writes), each mesh's contents, placement,
    /// material and texture, the overlay —
    /// equal for two frames exactly when they draw the same picture (up to hash collisions;
    /// floats by their bits, so −0 and 0 differ and a NaN equals itself). `None` when the
    /// overlay has more than [`MAX_KEYED_BILLBOARDS`] billboards.
    pub fn content_key(&self) -> Option<u64> {
        let Frame {
            pipeline,
            lights,
            background,
            items,
            overlay,
            shading,
            backdrop,
        } = self;
        let Overlay {
            lines,
            points: billboards,
            blend,
        } = overlay;
        if billboards.len() > MAX_KEYED_BILLBOARDS {
            return None;
        }
        let mut h = DefaultHasher::new();
        let GpuPipeline {
            camera_from_world,
            clip_from_camera,
            width,
            height,
        } = pipeline;
        floats(&mut h, &camera_from_world.to_cols_array());
        floats(&mut h, &clip_from_camera.to_cols_array());
        (width, height).hash(&mut h);
        shading.hash(&mut h);
        let Lights {
            directional,
            points: point_lights,
        } = lights;
        let DirectionalLight {
            direction,
            color,
            ambient,
        } = directional;
        floats(&mut h, &direction.to_array());
        floats(&mut h, &color.to_array());
        floats(&mut h, &[*ambient]);
        point_lights.len().hash(&mut h);
        for PointLight {
            position,
            color,
            intensity,
            range,
        } in point_lights.iter()
        {
            floats(&mut h, &position.to_array());
            floats(&mut h, &color.to_array());
            floats(&mut h, &[*intensity, *range]);
        }
        floats(&mut h, &background.to_array());
        backdrop.map(Backdrop::content_key).hash(&mut h);
        items.len().hash(&mut h);
        for DrawItem {
            mesh,
            world_from_object,
            material,
            texture,
        } in items.iter()
        {
            let Material {
                base_color,
                specular,
                shininess,
            } = material;
            mesh.content_key().hash(&mut h);
            floats(&mut h, &world_from_object.to_cols_array());
            floats(&mut h, &base_color.to_array());
            floats(&mut h, &[*specular, *shininess]);
            texture.map(|(t, f)| (t.content_key(), f)).hash(&mut h);
        }
        (lines.len(), billboards.len(), *blend as u8).hash(&mut h);
        for LineVertex { position, color } in lines.iter() {
            floats(&mut h, position);
            floats(&mut h, color);
        }
        for Billboard {
            center,
            size,
            color,
        } in billboards.iter()
        {
            floats(&mut h, center);
            floats(&mut h, &[*size]);
            floats(&mut h, color);
        }
        Some(h.finish())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use cgar_math::camera::GpuCamera;

    fn pipeline() -> GpuPipeline {
        GpuPipeline::new(&GpuCamera::default(), 64, 48).unwrap()
    }

    /// Equal frames share a key; changing any one input — the camera, the size, a light, a
    /// point light, the background, a line, a billboard, the blend — changes it; too many
    /// billboards give none.
    #[test]
    fn every_input_changes_the_key() {
        let base = Frame::new(pipeline());
        let key = base.content_key().unwrap();
        assert_eq!(Frame::new(pipeline()).content_key(), Some(key));
        let mut moved = pipeline();
        moved.camera_from_world.w_axis.x += 1e-3;
        let lamp = [PointLight::default()];
        let brighter = [PointLight {
            intensity: 2.0,
            ..PointLight::default()
        }];
        let line = [LineVertex {
            position: [0.0; 3],
            color: [1.0; 4],
        }];
        let dot = [Billboard {
            center: [0.0; 3],
            size: 0.1,
            color: [1.0; 4],
        }];
        let dimmer = DirectionalLight {
            ambient: 0.2,
            ..DirectionalLight::default()
        };
        let with_lamp = Frame::new(pipeline()).with_lights(Lights {
            directional: DirectionalLight::default(),
            points: &lamp,
        });
        let others = [
            Frame::new(moved),
            Frame::new(GpuPipeline::new(&GpuCamera::default(), 64, 49).unwrap()),
            Frame::new(pipeline()).with_light(dimmer),
            with_lamp,
            with_lamp.with_lights(Lights {
                directional: DirectionalLight::default(),
                points: &brighter,
            }),
            Frame::new(pipeline()).with_background(Vec4::new(0.0, 0.0, 0.1, 1.0)),
            Frame::new(pipeline()).with_overlay(Overlay {
                lines: &line,
                ..Overlay::default()
            }),
            Frame::new(pipeline()).with_overlay(Overlay {
                points: &dot,
                ..Overlay::default()
            }),
            Frame::new(pipeline()).with_overlay(Overlay {
                points: &dot,
                blend: PointBlend::Additive,
                ..Overlay::default()
            }),
        ];
        let mut keys: Vec<u64> = others.iter().map(|f| f.content_key().unwrap()).collect();
        assert!(!keys.contains(&key));
        keys.sort_unstable();
        keys.dedup();
        assert_eq!(keys.len(), others.len(), "two different frames share a key");
        let many = vec![dot[0]; MAX_KEYED_BILLBOARDS + 1];
        let crowded = Frame::new(pipeline()).with_overlay(Overlay {
            points: &many,
            ..Overlay::default()
        });
        assert_eq!(crowded.content_key(), None);
    }
}
