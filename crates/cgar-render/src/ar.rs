//! The AR loop, closed on rendered frames (Skript 3.3, beyond the lecture): a synthetic camera
//! sees a square marker lying on a textured table at a known pose; the frame is read back,
//! the marker detected ([`cgar_math::tracking::detect_markers`]), the pose estimated (IPPE +
//! Levenberg–Marquardt), and a virtual object is drawn registered on the marker with the
//! *estimated* pose over the camera frame.
//!
//! World coordinates are the marker's: the black square of side s is centred at the origin in
//! the plane z = 0, its printed top-left corner at (−s/2, s/2, 0), z out of the table. Camera
//! poses are `camera_from_world` in the vision frame (OpenCV's), rendered through
//! [`Pinhole::clip_from_camera_gpu`] so that a point the intrinsics map to the pixel (u, v)
//! is drawn where the detector measures (u, v).

use cgar_math::glam::{DVec2, DVec3, Mat4, Vec3, Vec4};
use cgar_math::random::SplitMix64;
use cgar_math::tracking::{
    DetectorParams, GPU_FROM_VISION, GrayImage, MarkerDictionary, Pinhole, PlanarPoses, Pose,
    detect_markers, solve_square_marker, square_marker_points,
};
use cgar_math::{MathError, camera::GpuPipeline};
use image::{Rgba, RgbaImage};

use crate::error::{RenderError, Result};
use crate::gpu::Gpu;
use crate::mesh::Mesh;
use crate::overlay::{LineVertex, axes_lines};
use crate::renderer::{
    DirectionalLight, DrawItem, Frame, GpuMesh, Material, Overlay, PendingImage, Renderer,
};
use crate::texture::{Filter, GpuTexture};

/// The synthetic AR set-up.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct ArParams {
    /// Frame width in pixels. Default 640.
    pub width: u32,
    /// Frame height in pixels. Default 480.
    pub height: u32,
    /// Camera intrinsics. Default f = 800 px, principal point at the centre (the peers' camera).
    pub intrinsics: Pinhole,
    /// Marker id in [`MarkerDictionary::standard`]. Default 7.
    pub marker_id: usize,
    /// Side of the marker's black square, metres. Default 0.10.
    pub marker_side: f64,
    /// Side of the square table, metres. Default 3.0.
    pub table_size: f64,
    /// Gaussian noise added to each colour channel, grey levels (0–255). Default 0.
    pub noise_sigma: f64,
    /// Box-blur radius applied to the frame, pixels (0 = none). Default 0.
    pub blur_radius: u32,
    /// Seed of the noise. Default 1.
    pub seed: u64,
}

impl Default for ArParams {
    fn default() -> Self {
        Self {
            width: 640,
            height: 480,
            intrinsics: Pinhole {
                fx: 800.0,
                fy: 800.0,
                cx: 319.5,
                cy: 239.5,
            },
            marker_id: 7,
            marker_side: 0.10,
            table_size: 3.0,
            noise_sigma: 0.0,
            blur_radius: 0,
            seed: 1,
        }
    }
}

/// What the tracker found in one frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArTracking {
    /// The detected marker corners (IPPE order), pixels.
    pub corners: [DVec2; 4],
    /// Both poses of the planar ambiguity, the best first.
    pub poses: PlanarPoses,
}

/// Errors of the estimate against the ground truth.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArReport {
    /// Angle between estimated and true rotation, degrees.
    pub rotation_error_deg: f64,
    /// Distance between estimated and true translation, metres.
    pub translation_error: f64,
    /// RMS distance of the detected corners from the true projections, pixels.
    pub corner_rms_px: f64,
    /// Reprojection RMS of the estimated pose on the detected corners, pixels.
    pub reprojection_rms: f64,
}

/// The marker including its white quiet zone (8 cells of 6 per marker side), object corners.
fn outer_corners(side: f64) -> [DVec3; 4] {
    square_marker_points(side * 8.0 / 6.0)
}

/// The textures, meshes and settings of the AR scene.
pub struct ArScene {
    settings: ArParams,
    table: GpuMesh,
    table_texture: GpuTexture,
    marker: GpuMesh,
    marker_texture: GpuTexture,
    cube: GpuMesh,
}

impl ArScene {
    /// Uploads the table (a procedural wood-like plank texture), the marker and the virtual
    /// cube.
    pub fn new(gpu: &Gpu, settings: ArParams) -> Result<Self> {
        let s = settings.marker_side;
        if !(s > 0.0 && s.is_finite() && settings.table_size > 2.0 * s) {
            return Err(MathError::InvalidParameter {
                name: "marker_side",
                value: s,
                reason: "need 0 < marker side < table size / 2",
            }
            .into());
        }
        if !(settings.noise_sigma >= 0.0 && settings.noise_sigma.is_finite()) {
            return Err(MathError::InvalidParameter {
                name: "noise_sigma",
                value: settings.noise_sigma,
                reason: "must be finite and ≥ 0",
            }
            .into());
        }
        let dict = MarkerDictionary::standard();
        let gray = dict.render(settings.marker_id, 32)?;
        let marker_img = RgbaImage::from_fn(gray.width, gray.height, |x, y| {
            let v = gray.data[(y * gray.width + x) as usize];
            Rgba([v, v, v, 255])
        });
        // planks: light wood tones with grain, contrast well below the marker's
        let table_img = RgbaImage::from_fn(512, 512, |x, y| {
            let plank = y / 64;
            let grain = ((x as f32 * 0.07 + plank as f32 * 1.7).sin() * 0.5 + 0.5) * 18.0;
            let seam = if y % 64 < 2 { 40.0 } else { 0.0 };
            let base = 170.0 + (plank % 3) as f32 * 12.0 - grain - seam;
            Rgba([base as u8, (base * 0.78) as u8, (base * 0.55) as u8, 255])
        });
        let quad = |half: f32, z: f32| -> Result<Mesh> {
            let p = [
                Vec3::new(-half, half, z),
                Vec3::new(half, half, z),
                Vec3::new(half, -half, z),
                Vec3::new(-half, -half, z),
            ];
            Mesh::new(p.to_vec(), vec![Vec3::Z; 4], vec![0, 2, 1, 0, 3, 2])?.with_uvs(vec![
                glam::Vec2::new(0.0, 0.0),
                glam::Vec2::new(1.0, 0.0),
                glam::Vec2::new(1.0, 1.0),
                glam::Vec2::new(0.0, 1.0),
            ])
        };
        let outer = (s * 8.0 / 6.0 * 0.5) as f32;
        let table_half = (settings.table_size * 0.5) as f32;
        // the table 1 mm below the marker (a card's thickness): depth testing keeps the marker
        // in front at 2 m, where a hair's offset would z-fight
        let mut table = quad(table_half, -1e-3)?;
        let repeats = settings.table_size as f32 / 0.6;
        table.uvs.iter_mut().for_each(|uv| *uv *= repeats);
        // half the marker's side, so the marker stays visible around it
        let mut cube = Mesh::cube(0.25 * s as f32);
        cube.positions
            .iter_mut()
            .for_each(|p| *p += Vec3::new(0.0, 0.0, 0.25 * s as f32));
        Ok(Self {
            table: GpuMesh::upload(gpu, &table)?,
            table_texture: GpuTexture::upload(gpu, &table_img)?,
            marker: GpuMesh::upload(gpu, &quad(outer, 0.0)?)?,
            marker_texture: GpuTexture::upload(gpu, &marker_img)?,
            cube: GpuMesh::upload(gpu, &cube)?,
            settings,
        })
    }

    /// The settings.
    pub fn settings(&self) -> &ArParams {
        &self.settings
    }

    /// The GPU pipeline of a vision camera pose.
    pub fn pipeline(&self, camera_from_world: &Pose) -> Result<GpuPipeline> {
        let s = &self.settings;
        let m = camera_from_world.camera_from_object();
        let flip = Mat4::from_mat3(GPU_FROM_VISION.as_mat3());
        Ok(GpuPipeline {
            camera_from_world: flip * m.as_mat4(),
            clip_from_camera: s
                .intrinsics
                .clip_from_camera_gpu(s.width, s.height, 0.05, 20.0)?,
            width: s.width,
            height: s.height,
        })
    }

    fn light() -> DirectionalLight {
        DirectionalLight {
            direction: Vec3::new(0.3, 0.2, -1.0).normalize(),
            ambient: 0.55,
            ..Default::default()
        }
    }

    /// The camera frame at the true pose, with the configured noise and blur.
    pub fn render_camera_frame(
        &self,
        gpu: &Gpu,
        renderer: &Renderer,
        truth: &Pose,
    ) -> Result<RgbaImage> {
        let raw = self
            .render_camera_frame_pending(gpu, renderer, truth)?
            .wait(gpu)?;
        Ok(self.develop(raw))
    }

    /// [`Self::render_camera_frame`] without waiting (a browser cannot): the raw frame comes
    /// from [`PendingImage::try_take`]; [`Self::develop`] then adds the camera's blur and noise.
    pub fn render_camera_frame_pending(
        &self,
        gpu: &Gpu,
        renderer: &Renderer,
        truth: &Pose,
    ) -> Result<PendingImage> {
        let pipe = self.pipeline(truth)?;
        let plain = Material {
            base_color: Vec4::ONE,
            specular: 0.0,
            ..Default::default()
        };
        let items = [
            DrawItem {
                mesh: &self.table,
                world_from_object: Mat4::IDENTITY,
                material: plain,
                texture: Some((&self.table_texture, Filter::Trilinear)),
            },
            DrawItem {
                mesh: &self.marker,
                world_from_object: Mat4::IDENTITY,
                material: plain,
                texture: Some((&self.marker_texture, Filter::Trilinear)),
            },
        ];
        renderer.render_pending(
            gpu,
            &Frame::new(pipe)
                .with_light(Self::light())
                .with_background(Vec4::new(0.05, 0.05, 0.06, 1.0))
                .with_items(&items),
        )
    }

    /// What the camera's sensor does to a rendered frame: the settings' blur, then their
    /// noise (seeded, so a view is reproducible).
    pub fn develop(&self, rendered: RgbaImage) -> RgbaImage {
        let mut img = rendered;
        if self.settings.blur_radius > 0 {
            img = box_blur(&img, self.settings.blur_radius);
        }
        if self.settings.noise_sigma > 0.0 {
            let mut rng = SplitMix64::new(self.settings.seed);
            for p in img.pixels_mut() {
                for c in 0..3 {
                    let v = p.0[c] as f64 + rng.normal_f64() * self.settings.noise_sigma;
                    p.0[c] = v.round().clamp(0.0, 255.0) as u8;
                }
            }
        }
        img
    }

    /// Detects the marker and estimates the pose; [`RenderError::Tracking`] when the marker is
    /// not found.
    pub fn track(&self, frame: &RgbaImage) -> Result<ArTracking> {
        let gray = GrayImage::from_rgba(frame.width(), frame.height(), frame.as_raw())?;
        let found = detect_markers(
            &gray,
            MarkerDictionary::standard(),
            &DetectorParams::default(),
        )?;
        let det = found
            .iter()
            .find(|d| d.id == self.settings.marker_id)
            .ok_or_else(|| {
                RenderError::Tracking(format!(
                    "marker {} not found ({} other markers)",
                    self.settings.marker_id,
                    found.len()
                ))
            })?;
        let poses = solve_square_marker(
            &self.settings.intrinsics,
            self.settings.marker_side,
            &det.corners,
        )?;
        Ok(ArTracking {
            corners: det.corners,
            poses,
        })
    }

    /// The errors of a tracking result against the true pose.
    pub fn report(&self, tracking: &ArTracking, truth: &Pose) -> Result<ArReport> {
        let est = tracking.poses.best.pose;
        let mut sq = 0.0;
        for (p, c) in square_marker_points(self.settings.marker_side)
            .iter()
            .zip(&tracking.corners)
        {
            sq += (self
                .settings
                .intrinsics
                .project(truth.transform_point(*p))?
                - *c)
                .length_squared();
        }
        Ok(ArReport {
            rotation_error_deg: est.rotation_angle_to(truth).to_degrees(),
            translation_error: (est.translation - truth.translation).length(),
            corner_rms_px: (sq / 4.0).sqrt(),
            reprojection_rms: tracking.poses.best.reprojection_rms,
        })
    }

    /// The camera frame with the virtual object (a cube standing on the marker, the marker's
    /// axes and the outline of its black square) drawn over it from the `estimated` pose.
    pub fn augment(
        &self,
        gpu: &Gpu,
        renderer: &Renderer,
        frame: &RgbaImage,
        estimated: &Pose,
    ) -> Result<RgbaImage> {
        let layer = self.augment_pending(gpu, renderer, estimated)?.wait(gpu)?;
        Self::composite(frame, &layer)
    }

    /// The virtual layer of [`Self::augment`] without waiting (a browser cannot): when
    /// [`PendingImage::try_take`] delivers it, [`Self::composite`] lays it over the frame.
    pub fn augment_pending(
        &self,
        gpu: &Gpu,
        renderer: &Renderer,
        estimated: &Pose,
    ) -> Result<PendingImage> {
        let pipe = self.pipeline(estimated)?;
        let item = DrawItem {
            mesh: &self.cube,
            world_from_object: Mat4::IDENTITY,
            material: Material {
                base_color: Vec4::new(0.95, 0.55, 0.15, 1.0),
                specular: 0.4,
                shininess: 32.0,
            },
            texture: None,
        };
        let mut axes: Vec<LineVertex> = axes_lines(self.settings.marker_side as f32);
        let square = square_marker_points(self.settings.marker_side);
        for i in 0..4 {
            for p in [square[i], square[(i + 1) % 4]] {
                axes.push(LineVertex {
                    position: (p + DVec3::new(0.0, 0.0, 1e-3)).as_vec3().to_array(),
                    color: [1.0, 0.9, 0.1, 1.0],
                });
            }
        }
        renderer.render_pending(
            gpu,
            &Frame::new(pipe)
                .with_light(Self::light())
                .with_background(Vec4::ZERO)
                .with_items(&[item])
                .with_overlay(Overlay {
                    lines: &axes,
                    ..Default::default()
                }),
        )
    }

    /// The rendered virtual `layer` (transparent where nothing is drawn) over the camera
    /// `frame`, by its alpha.
    pub fn composite(frame: &RgbaImage, layer: &RgbaImage) -> Result<RgbaImage> {
        if layer.dimensions() != frame.dimensions() {
            return Err(RenderError::TargetSize {
                width: frame.width(),
                height: frame.height(),
                limit: layer.width(),
            });
        }
        let mut out = frame.clone();
        for (o, l) in out.pixels_mut().zip(layer.pixels()) {
            let a = l.0[3] as u32;
            for c in 0..3 {
                o.0[c] = ((l.0[c] as u32 * a + o.0[c] as u32 * (255 - a) + 127) / 255) as u8;
            }
        }
        Ok(out)
    }

    /// A random view of the marker: distance 0.3–2 m (`distance`), tilt from the table's
    /// normal up to `max_tilt` radians, any azimuth and roll, aimed near the marker centre,
    /// with the whole marker (quiet zone included) at least 4 px inside the frame.
    pub fn random_view(
        &self,
        rng: &mut SplitMix64,
        distance: (f64, f64),
        max_tilt: f64,
    ) -> Result<Pose> {
        let s = &self.settings;
        for _ in 0..1000 {
            let d = rng.range_f64(distance.0, distance.1);
            let tilt = rng.range_f64(0.0, max_tilt);
            let az = rng.range_f64(0.0, std::f64::consts::TAU);
            let target = DVec3::new(
                rng.range_f64(-0.5, 0.5) * s.marker_side,
                rng.range_f64(-0.5, 0.5) * s.marker_side,
                0.0,
            );
            let eye =
                target + d * DVec3::new(tilt.sin() * az.cos(), tilt.sin() * az.sin(), tilt.cos());
            let pose = Pose::look_at(
                eye,
                target,
                rng.range_f64(-std::f64::consts::PI, std::f64::consts::PI),
            )?;
            let inside = outer_corners(s.marker_side).iter().all(|p| {
                s.intrinsics
                    .project(pose.transform_point(*p))
                    .is_ok_and(|u| {
                        u.x >= 4.0
                            && u.y >= 4.0
                            && u.x <= s.width as f64 - 5.0
                            && u.y <= s.height as f64 - 5.0
                    })
            });
            if inside {
                return Ok(pose);
            }
        }
        Err(RenderError::Tracking(
            "no view of the marker fits the frame for these ranges".into(),
        ))
    }
}

/// A separable box blur of radius `r` in linear light, as optics blur (colour channels;
/// alpha kept). Blurring the sRGB-encoded values instead would shift every edge.
fn box_blur(img: &RgbaImage, r: u32) -> RgbaImage {
    let (w, h) = img.dimensions();
    let decode = |v: u8| {
        let c = v as f32 / 255.0;
        if c <= 0.04045 {
            c / 12.92
        } else {
            ((c + 0.055) / 1.055).powf(2.4)
        }
    };
    let lut: [f32; 256] = core::array::from_fn(|v| decode(v as u8));
    let encode = |l: f32| {
        let c = if l <= 0.003_130_8 {
            12.92 * l
        } else {
            1.055 * l.powf(1.0 / 2.4) - 0.055
        };
        (c * 255.0).round().clamp(0.0, 255.0) as u8
    };
    let mut linear: Vec<[f32; 4]> = img
        .pixels()
        .map(|p| {
            [
                lut[p.0[0] as usize],
                lut[p.0[1] as usize],
                lut[p.0[2] as usize],
                p.0[3] as f32,
            ]
        })
        .collect();
    for horizontal in [true, false] {
        let src = linear.clone();
        for y in 0..h as i64 {
            for x in 0..w as i64 {
                let mut acc = [0f32; 3];
                for k in -(r as i64)..=r as i64 {
                    let (sx, sy) = if horizontal {
                        ((x + k).clamp(0, w as i64 - 1), y)
                    } else {
                        (x, (y + k).clamp(0, h as i64 - 1))
                    };
                    let p = src[(sy * w as i64 + sx) as usize];
                    for c in 0..3 {
                        acc[c] += p[c];
                    }
                }
                let n = (2 * r + 1) as f32;
                let o = &mut linear[(y * w as i64 + x) as usize];
                for c in 0..3 {
                    o[c] = acc[c] / n;
                }
            }
        }
    }
    RgbaImage::from_fn(w, h, |x, y| {
        let p = linear[(y * w + x) as usize];
        Rgba([encode(p[0]), encode(p[1]), encode(p[2]), p[3] as u8])
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::golden::{Tolerance, check};
    use crate::gpu::gpu_or_skip;

    #[test]
    fn look_at_builds_a_vision_camera() {
        let pose = Pose::look_at(DVec3::new(0.0, 0.0, 1.0), DVec3::ZERO, 0.0).unwrap();
        // straight down at the marker: it is 1 m ahead
        assert!((pose.transform_point(DVec3::ZERO) - DVec3::new(0.0, 0.0, 1.0)).length() < 1e-12);
        assert!((pose.rotation.determinant() - 1.0).abs() < 1e-12);
        assert!(Pose::look_at(DVec3::ONE, DVec3::ONE, 0.0).is_err());
    }

    /// The detection target: ≥ 19 of 20 random views (0.3–2 m, tilt ≤ 60°) found and
    /// corners within 0.5 px RMS — clean, and with sensor noise (σ = 3 grey levels) and blur.
    #[test]
    fn detects_and_tracks_twenty_random_views() {
        let Some(gpu) = gpu_or_skip("detects_and_tracks_twenty_random_views") else {
            return;
        };
        let renderer = Renderer::new(&gpu).unwrap();
        for (noise, blur) in [(0.0, 0), (3.0, 1)] {
            let settings = ArParams {
                noise_sigma: noise,
                blur_radius: blur,
                ..Default::default()
            };
            let scene = ArScene::new(&gpu, settings).unwrap();
            let mut rng = SplitMix64::new(2026);
            let (mut found, mut sq) = (0, 0.0);
            for i in 0..20 {
                let truth = scene
                    .random_view(&mut rng, (0.3, 2.0), 60f64.to_radians())
                    .unwrap();
                let frame = scene.render_camera_frame(&gpu, &renderer, &truth).unwrap();
                match scene.track(&frame) {
                    Ok(t) => {
                        let r = scene.report(&t, &truth).unwrap();
                        found += 1;
                        sq += r.corner_rms_px * r.corner_rms_px;
                        assert!(r.rotation_error_deg < 3.0, "view {i}: {r:?}");
                    }
                    Err(e) => {
                        eprintln!("view {i}: {e}");
                        if std::env::var("CGAR_AR_DEBUG").is_ok() {
                            frame.save(format!("/tmp/ar-miss-{i}.png")).unwrap();
                        }
                    }
                }
            }
            let rms = (sq / found.max(1) as f64).sqrt();
            eprintln!("AR loop (noise {noise}, blur {blur}): {found}/20, corner RMS {rms:.3} px");
            assert!(found >= 19, "{found}/20");
            assert!(rms <= 0.5, "corner RMS {rms}");
        }
    }

    #[test]
    fn augmented_frame_matches_its_golden_image() {
        let Some(gpu) = gpu_or_skip("augmented_frame_matches_its_golden_image") else {
            return;
        };
        let renderer = Renderer::new(&gpu).unwrap();
        let settings = ArParams {
            width: 320,
            height: 240,
            intrinsics: Pinhole::new(400.0, 400.0, 159.5, 119.5).unwrap(),
            noise_sigma: 2.0,
            blur_radius: 1,
            ..Default::default()
        };
        let scene = ArScene::new(&gpu, settings).unwrap();
        let truth =
            Pose::look_at(DVec3::new(0.25, -0.3, 0.35), DVec3::new(0.0, 0.0, 0.0), 0.2).unwrap();
        let frame = scene.render_camera_frame(&gpu, &renderer, &truth).unwrap();
        let t = scene.track(&frame).unwrap();
        let r = scene.report(&t, &truth).unwrap();
        assert!(
            r.rotation_error_deg < 2.0 && r.translation_error < 0.01,
            "{r:?}"
        );
        let out = scene
            .augment(&gpu, &renderer, &frame, &t.poses.best.pose)
            .unwrap();
        // noise is seeded, so frames repeat; the tolerance of the other goldens (at most 1/2000
        // of the pixels off by more than 24 levels)
        check("ar-augmented", &out, Tolerance::default()).unwrap_or_else(|e| panic!("{e}"));
        // the cube covers the marker centre in the augmented frame, not in the camera frame
        let c = scene
            .settings()
            .intrinsics
            .project(truth.transform_point(DVec3::new(0.0, 0.0, 0.05)))
            .unwrap();
        let (x, y) = (c.x.round() as u32, c.y.round() as u32);
        assert_ne!(out.get_pixel(x, y), frame.get_pixel(x, y));
        // errors: a frame without the marker
        let away =
            Pose::look_at(DVec3::new(1.2, 1.2, 0.3), DVec3::new(1.4, 1.4, 0.0), 0.0).unwrap();
        let empty = scene.render_camera_frame(&gpu, &renderer, &away).unwrap();
        assert!(matches!(scene.track(&empty), Err(RenderError::Tracking(_))));
    }
}
