//! Whole slices of points through the pipeline at memory speed.
//!
//! Both pipelines end in an affine pixel map after the perspective division, so the whole
//! chain object → pixel folds into one 4×4 matrix whose output, divided by its w, is
//! (pixel x, pixel y, depth). [`PixelProjection`] holds that matrix and runs it over slices
//! with glam's SIMD matrix–vector product.

use glam::{DMat4, DVec4, Mat4, Vec3, Vec4};

use super::gpu::GpuPipeline;
use super::lecture::LecturePipeline;
use crate::error::{MathError, Result};

/// What a batch projection found.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct BatchReport {
    /// Points written.
    pub projected: usize,
    /// Points at or behind the eye (w ≤ 0). Their output is `Vec3::NAN`, so they cannot be
    /// mistaken for pixels; this count says how many there are.
    pub behind_camera: usize,
    /// Points with a NaN or infinite coordinate (their homogeneous w is not finite). Their
    /// output is `Vec3::NAN` too; they are counted apart from `behind_camera`, which they are
    /// not.
    pub non_finite: usize,
}

impl std::ops::Add for BatchReport {
    type Output = Self;

    fn add(self, o: Self) -> Self {
        Self {
            projected: self.projected + o.projected,
            behind_camera: self.behind_camera + o.behind_camera,
            non_finite: self.non_finite + o.non_finite,
        }
    }
}

/// The folded matrix object → (pixel·w, depth·w, w).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PixelProjection {
    /// Homogeneous pixel coordinates from object coordinates.
    pub pixel_from_object: Mat4,
}

impl PixelProjection {
    /// The GPU pipeline: top-left pixels and WebGPU depth 0..1.
    pub fn gpu(pipeline: &GpuPipeline, world_from_object: Mat4) -> Self {
        let (w2, h2) = (pipeline.width as f32 * 0.5, pipeline.height as f32 * 0.5);
        let viewport = Mat4::from_cols(
            Vec4::new(w2, 0.0, 0.0, 0.0),
            Vec4::new(0.0, -h2, 0.0, 0.0),
            Vec4::new(0.0, 0.0, 1.0, 0.0),
            Vec4::new(w2, h2, 0.0, 1.0),
        );
        Self {
            pixel_from_object: viewport * pipeline.clip_from_world() * world_from_object,
        }
    }

    /// The lecture pipeline: K · P(z₀) · V · M folded, lower-left pixels; the depth output is
    /// z₀, as P leaves it (the lecture's projection discards depth).
    ///
    /// The lecture pipeline is `f64`; the folded matrix is computed in `f64` and then rounded
    /// to `f32` once.
    pub fn lecture(pipeline: &LecturePipeline, world_from_object: DMat4) -> Self {
        let k = &pipeline.intrinsics;
        let (f, w2, h2) = (k.focal, k.width as f64 * 0.5, k.height as f64 * 0.5);
        let pixel_from_camera = DMat4::from_cols(
            DVec4::new(f, 0.0, 0.0, 0.0),
            DVec4::new(0.0, f, 0.0, 0.0),
            DVec4::new(w2, h2, pipeline.z0, 1.0),
            DVec4::ZERO,
        );
        Self {
            pixel_from_object: (pixel_from_camera
                * pipeline.camera.camera_from_world()
                * world_from_object)
                .as_mat4(),
        }
    }

    /// Projects one point; `None` when it is at or behind the eye or not finite.
    pub fn project(&self, p: Vec3) -> Option<Vec3> {
        let h = self.pixel_from_object * p.extend(1.0);
        (h.w > 0.0 && h.w < f32::INFINITY).then(|| h.truncate() / h.w)
    }

    /// Projects `points` into `out` (same length): pixel x, pixel y, depth. With the default
    /// `parallel` feature, slices of more than 64 Ki points are split across rayon's threads;
    /// the result is identical to [`Self::project_slice_sequential`] bit for bit.
    ///
    /// Fails with [`MathError::DimensionMismatch`] when the slices differ in length and with
    /// [`MathError::NonFinite`] when the matrix is not finite.
    pub fn project_slice(&self, points: &[Vec3], out: &mut [Vec3]) -> Result<BatchReport> {
        self.check(points, out)?;
        #[cfg(feature = "parallel")]
        {
            use rayon::prelude::*;
            const CHUNK: usize = 1 << 16;
            if points.len() > CHUNK {
                return Ok(points
                    .par_chunks(CHUNK)
                    .zip(out.par_chunks_mut(CHUNK))
                    .map(|(p, o)| self.kernel(p, o))
                    .reduce(BatchReport::default, |a, b| a + b));
            }
        }
        Ok(self.kernel(points, out))
    }

    /// [`Self::project_slice`] on the calling thread only.
    pub fn project_slice_sequential(
        &self,
        points: &[Vec3],
        out: &mut [Vec3],
    ) -> Result<BatchReport> {
        self.check(points, out)?;
        Ok(self.kernel(points, out))
    }

    fn check(&self, points: &[Vec3], out: &[Vec3]) -> Result<()> {
        if points.len() != out.len() {
            return Err(MathError::DimensionMismatch {
                operation: "PixelProjection::project_slice",
                expected: format!("an output slice of {} points", points.len()),
                found: format!("{} points", out.len()),
            });
        }
        if !self.pixel_from_object.is_finite() {
            return Err(MathError::NonFinite {
                what: "projection matrix",
            });
        }
        Ok(())
    }

    /// Projects one chunk and counts what could not be projected.
    fn kernel(&self, points: &[Vec3], out: &mut [Vec3]) -> BatchReport {
        // glam's Mat4 × Vec4 is four SIMD multiply-adds (SSE2/NEON/wasm) and one division by
        // the splatted w finishes the point. Measured faster than 4- and 8-wide
        // structure-of-arrays loops, which pay for (de)interleaving the 12-byte points.
        let m = self.pixel_from_object;
        let (mut behind, mut non_finite) = (0usize, 0usize);
        for (p, o) in points.iter().zip(out.iter_mut()) {
            let h = m * Vec4::new(p.x, p.y, p.z, 1.0);
            if h.w > 0.0 {
                *o = (h / h.w).truncate();
                // An infinite coordinate makes every component of h ±∞ or NaN (c·∞, 0·∞ = NaN),
                // so its output is NaN already; w = +∞ says which points those were. Counted
                // without a branch: `w > 0 && w < ∞` above cost 2.7× the loop's time, a
                // branch-free select 4.9× (criterion, pipeline bench).
                non_finite += usize::from(h.w == f32::INFINITY);
            } else {
                *o = Vec3::NAN;
                // a NaN coordinate makes w NaN, which fails `w > 0`: it is not "behind"
                if h.w.is_nan() || h.w == f32::NEG_INFINITY {
                    non_finite += 1;
                } else {
                    behind += 1;
                }
            }
        }
        BatchReport {
            projected: points.len(),
            behind_camera: behind,
            non_finite,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera::{GpuCamera, Intrinsics, LectureCamera};

    #[test]
    fn batch_agrees_with_point_by_point() {
        let cam = GpuCamera {
            eye: Vec3::new(0.5, 1.0, 4.0),
            ..Default::default()
        };
        let gpu = GpuPipeline::new(&cam, 640, 480).unwrap();
        let model = crate::transform::rotation_y(0.3);
        let proj = PixelProjection::gpu(&gpu, model);
        let lcam =
            LectureCamera::look_at(cam.eye.as_dvec3(), cam.target.as_dvec3(), cam.up.as_dvec3())
                .unwrap();
        let lecture = LecturePipeline::new(
            lcam,
            1.0,
            Intrinsics::from_fovy(640, 480, cam.fovy as f64).unwrap(),
        )
        .unwrap();
        let lproj = PixelProjection::lecture(&lecture, model.as_dmat4());
        // 37 points: chunks and a remainder; one behind the camera
        let mut pts: Vec<Vec3> = (0..37)
            .map(|i| {
                Vec3::new(
                    (i as f32 * 0.37).sin(),
                    (i as f32 * 0.11).cos(),
                    (i % 5) as f32 * 0.2 - 0.4,
                )
            })
            .collect();
        pts[9] = Vec3::new(0.0, 0.0, 10.0);
        let mut out = vec![Vec3::ZERO; pts.len()];
        let rep = proj.project_slice(&pts, &mut out).unwrap();
        assert_eq!(
            rep,
            BatchReport {
                projected: 37,
                behind_camera: 1,
                non_finite: 0,
            }
        );
        let mut lout = vec![Vec3::ZERO; pts.len()];
        lproj.project_slice(&pts, &mut lout).unwrap();
        for (i, p) in pts.iter().enumerate() {
            let world = (model * p.extend(1.0)).truncate();
            match gpu.project(world) {
                Ok(g) => {
                    assert!((out[i].truncate() - g.pixel).length() < 1e-2);
                    assert!((out[i].z - g.ndc.z).abs() < 1e-5);
                    let l = lecture.trace(model.as_dmat4(), p.as_dvec3()).unwrap();
                    assert!((lout[i].truncate().as_dvec2() - l.pixel).length() < 1e-2);
                    assert!((lout[i].z - 1.0).abs() < 1e-6);
                }
                Err(_) => assert!(out[i].is_nan() && i == 9),
            }
        }
        assert!(proj.project_slice(&pts, &mut out[1..]).is_err());
        // the parallel split gives the same bits as the sequential loop
        let big: Vec<Vec3> = (0..200_003)
            .map(|i| {
                Vec3::new(
                    (i as f32).sin(),
                    (i as f32 * 0.7).cos(),
                    (i % 13) as f32 * 0.1,
                )
            })
            .collect();
        let (mut a, mut b) = (vec![Vec3::ZERO; big.len()], vec![Vec3::ZERO; big.len()]);
        let ra = proj.project_slice(&big, &mut a).unwrap();
        let rb = proj.project_slice_sequential(&big, &mut b).unwrap();
        assert_eq!(ra, rb);
        assert!(
            a.iter()
                .zip(&b)
                .all(|(x, y)| x.to_array().map(f32::to_bits) == y.to_array().map(f32::to_bits))
        );
    }

    /// A NaN or infinite point is neither a pixel nor "behind the camera": it gets NaN and its
    /// own count, on both paths; a non-finite matrix is an error.
    #[test]
    fn non_finite_points_are_counted_apart_from_those_behind() {
        let cam = GpuCamera {
            eye: Vec3::new(0.0, 0.0, 4.0),
            ..Default::default()
        };
        let gpu = GpuPipeline::new(&cam, 320, 240).unwrap();
        let proj = PixelProjection::gpu(&gpu, Mat4::IDENTITY);
        let mut pts = vec![Vec3::new(0.1, 0.2, 0.0); 70_001];
        // every 1000th point NaN in one coordinate, every 1000th + 1 infinite, every
        // 1000th + 2 behind the eye (z = 10 with the eye at z = 4 looking down −z)
        let bad = [
            Vec3::new(f32::NAN, 0.0, 0.0),
            Vec3::new(0.0, f32::INFINITY, 0.0),
        ];
        for k in (0..pts.len()).step_by(1000) {
            pts[k] = bad[0];
            if k + 2 < pts.len() {
                pts[k + 1] = bad[1];
                pts[k + 2] = Vec3::new(0.0, 0.0, 10.0);
            }
        }
        let (nan, inf, behind) = (71, 70, 70);
        let want = BatchReport {
            projected: pts.len(),
            behind_camera: behind,
            non_finite: nan + inf,
        };
        let (mut a, mut b) = (vec![Vec3::ZERO; pts.len()], vec![Vec3::ZERO; pts.len()]);
        assert_eq!(proj.project_slice(&pts, &mut a).unwrap(), want);
        assert_eq!(proj.project_slice_sequential(&pts, &mut b).unwrap(), want);
        for (k, (p, q)) in pts.iter().zip(&a).enumerate() {
            let good = p.is_finite() && p.z < 4.0;
            assert_eq!(q.is_finite(), good, "point {k}: {p} -> {q}");
            // one point alone gives the slice's answer, bit for bit
            match proj.project(*p) {
                Some(one) => assert_eq!(
                    one.to_array().map(f32::to_bits),
                    q.to_array().map(f32::to_bits)
                ),
                None => assert!(!good, "point {k}"),
            }
        }
        // on the eye plane (w = 0) and infinitely far ahead (w = +∞) there is no pixel
        for p in [
            Vec3::new(0.3, 0.0, 4.0),
            Vec3::new(0.0, 0.0, f32::NEG_INFINITY),
        ] {
            assert_eq!(proj.project(p), None, "{p}");
        }
        // the same two through the slice: the eye plane (w = 0) is behind, w = +∞ is not
        // finite, and the good point beside them is a pixel
        let edge = [
            Vec3::new(0.3, 0.0, 4.0),
            Vec3::new(0.0, 0.0, f32::NEG_INFINITY),
            Vec3::new(0.1, 0.2, 0.0),
        ];
        let mut o = [Vec3::ZERO; 3];
        assert_eq!(
            proj.project_slice_sequential(&edge, &mut o).unwrap(),
            BatchReport {
                projected: 3,
                behind_camera: 1,
                non_finite: 1,
            }
        );
        assert!(
            o[0].is_nan() && !o[1].is_finite() && o[2].is_finite(),
            "{o:?}"
        );
        // the good point by hand: f = 120/tan(fovy/2), x = 160 + f·0.1/4, y = 120 − f·0.2/4
        let f = 120.0 / (cam.fovy * 0.5).tan();
        let p = a[3];
        assert!((p.x - (160.0 + f * 0.1 / 4.0)).abs() < 1e-3, "{p}");
        assert!((p.y - (120.0 - f * 0.2 / 4.0)).abs() < 1e-3, "{p}");
        let broken = PixelProjection {
            pixel_from_object: Mat4::from_scale(Vec3::new(f32::NAN, 1.0, 1.0)),
        };
        assert!(matches!(
            broken.project_slice(&pts, &mut a),
            Err(MathError::NonFinite { .. })
        ));
    }
}
