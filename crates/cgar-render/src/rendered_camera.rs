//! The GPU's synthetic camera as a [`FrameSource`]: the [`ArScene`] (a marker on a textured
//! table, drawn by the renderer with the camera's blur and noise) filmed along the CPU
//! synthetic camera's sway ([`SyntheticCamera::pose_at`]), each frame read back as RGBA with
//! its true pose. Desktop only: reading a frame back waits for the GPU, which a browser
//! cannot do.

use cgar_math::tracking::Pose;
use cgar_video::{Frame, FrameSource, PixelFormat, SyntheticCamera, SyntheticParams, VideoError};
use image::RgbaImage;

use crate::ar::{ArParams, ArScene};
use crate::error::Result;
use crate::gpu::Gpu;
use crate::renderer::Renderer;

/// Settings of a [`RenderedCamera`].
#[derive(Debug, Clone, PartialEq)]
pub struct RenderedCameraParams {
    /// The scene, the camera's intrinsics, noise and blur. Default [`ArParams::default`]
    /// (cgar's marker 7 of 10 cm, f = 800 px on 640 × 480).
    pub ar: ArParams,
    /// Distance of the camera from the marker, metres. Default 0.9 (the marker as large as
    /// the CPU camera's 5 cm one at 0.45 m).
    pub distance: f64,
    /// Frames per second of the sway. Default 30.
    pub fps: f64,
}

impl Default for RenderedCameraParams {
    fn default() -> Self {
        Self {
            ar: ArParams::default(),
            distance: 0.9,
            fps: 30.0,
        }
    }
}

/// Rendered frames of the AR scene, one per [`FrameSource::next_frame`], never ending.
pub struct RenderedCamera<'g> {
    gpu: &'g Gpu,
    renderer: Renderer,
    scene: ArScene,
    sway: SyntheticParams,
    frame: RgbaImage,
    next: u64,
    truth: Pose,
}

impl<'g> RenderedCamera<'g> {
    /// Uploads the scene to `gpu`; bad settings are an error naming them.
    ///
    /// ```no_run
    /// use cgar_render::gpu::Gpu;
    /// use cgar_render::rendered_camera::{RenderedCamera, RenderedCameraParams};
    /// use cgar_video::FrameSource;
    ///
    /// let gpu = Gpu::new()?;
    /// let mut camera = RenderedCamera::new(&gpu, RenderedCameraParams::default())?;
    /// let frame = camera.next_frame()?.expect("a camera never ends");
    /// assert_eq!((frame.width, frame.height), (640, 480));
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn new(gpu: &'g Gpu, params: RenderedCameraParams) -> Result<Self> {
        let sway = SyntheticParams {
            width: params.ar.width,
            height: params.ar.height,
            intrinsics: params.ar.intrinsics,
            marker_side: params.ar.marker_side,
            distance: params.distance,
            fps: params.fps,
            ..SyntheticParams::default()
        };
        // the CPU camera checks the same settings (distance > 4·side, fps > 0)
        SyntheticCamera::new(sway.clone())?;
        Ok(Self {
            gpu,
            renderer: Renderer::new(gpu)?,
            scene: ArScene::new(gpu, params.ar)?,
            truth: SyntheticCamera::pose_at(&sway, 0),
            sway,
            frame: RgbaImage::new(1, 1),
            next: 0,
        })
    }

    /// camera_from_marker of the frame last returned (OpenCV's convention).
    pub fn truth(&self) -> Pose {
        self.truth
    }

    /// The scene filmed.
    pub fn scene(&self) -> &ArScene {
        &self.scene
    }
}

impl FrameSource for RenderedCamera<'_> {
    fn next_frame(&mut self) -> cgar_video::Result<Option<Frame<'_>>> {
        let index = self.next;
        let pose = SyntheticCamera::pose_at(&self.sway, index);
        self.frame = self
            .scene
            .render_camera_frame(self.gpu, &self.renderer, &pose)
            .map_err(|e| VideoError::Backend {
                what: format!("rendering frame {index}"),
                source: Box::new(e),
            })?;
        self.next += 1;
        self.truth = pose;
        Frame::new(
            self.frame.width(),
            self.frame.height(),
            PixelFormat::Rgba8,
            self.frame.as_raw(),
            index,
        )
        .map(Some)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gpu::gpu_or_skip;
    use cgar_math::tracking::{
        DetectorParams, GrayImage, MarkerDictionary, detect_markers, solve_square_marker,
    };

    /// Rendered frames, read through the trait like any camera's, track to their true pose.
    #[test]
    fn rendered_frames_track_to_their_true_pose() {
        let Some(gpu) = gpu_or_skip("rendered_frames_track_to_their_true_pose") else {
            return;
        };
        let params = RenderedCameraParams::default();
        let k = params.ar.intrinsics;
        let side = params.ar.marker_side;
        let mut cam = RenderedCamera::new(&gpu, params).unwrap();
        let mut gray = GrayImage::new(1, 1, vec![0]).unwrap();
        for i in 0..4 {
            for _ in 0..(10 * i) {
                cam.next_frame().unwrap();
            }
            let f = cam.next_frame().unwrap().unwrap();
            assert_eq!(f.format, PixelFormat::Rgba8);
            f.to_gray(&mut gray).unwrap();
            let found = detect_markers(
                &gray,
                MarkerDictionary::standard(),
                &DetectorParams::default(),
            )
            .unwrap();
            assert_eq!(found.iter().map(|d| d.id).collect::<Vec<_>>(), [7]);
            let pose = solve_square_marker(&k, side, &found[0].corners)
                .unwrap()
                .best
                .pose;
            let truth = cam.truth();
            assert!(pose.rotation_angle_to(&truth).to_degrees() < 1.0);
            assert!(
                (pose.translation - truth.translation).length() < 0.01 * truth.translation.length()
            );
        }
        assert!(
            RenderedCamera::new(
                &gpu,
                RenderedCameraParams {
                    fps: 0.0,
                    ..RenderedCameraParams::default()
                }
            )
            .is_err()
        );
    }
}
