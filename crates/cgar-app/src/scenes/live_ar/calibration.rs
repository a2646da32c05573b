//! The live AR scene's calibration mode (Skript 3.3's K): views of a printed marker board are
//! collected — by a button, or every half second while the board is in sight — and, from six
//! on, `cgar_math::tracking::calibrate` estimates fx, fy, cx, cy, k₁, k₂ (Zhang's closed form
//! refined by Levenberg–Marquardt), which the scene can then track with.

use crate::error::AppError;
use cgar_math::tracking::{
    Calibration, CalibrationParams, CalibrationView, Detection, MarkerBoard, MarkerBoardParams,
    calibrate,
};

/// Fewest views [`CalibrationSession::run`] calibrates from.
pub const MIN_VIEWS: usize = 6;

/// Settings of the calibration mode.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CalibrationSettings {
    /// The printed board (its dictionary follows the scene's). Default 5 × 4 markers of
    /// 3 cm, 1 cm apart.
    pub board: MarkerBoardParams,
    /// Add a view by itself every [`Self::every_s`] while the board is in sight. Default on.
    pub auto_collect: bool,
    /// Seconds of stream time between automatic views. Default 0.5.
    pub every_s: f64,
    /// Board markers a view needs. Default 4 (16 points).
    pub min_markers: usize,
    /// The solver's parameters (radial distortion on by default).
    pub solver: CalibrationParams,
}

impl Default for CalibrationSettings {
    fn default() -> Self {
        Self {
            board: MarkerBoardParams::default(),
            auto_collect: true,
            every_s: 0.5,
            min_markers: 4,
            solver: CalibrationParams::default(),
        }
    }
}

/// Views collected and the last result.
#[derive(Debug, Clone, Default)]
pub struct CalibrationSession {
    /// Settings.
    pub settings: CalibrationSettings,
    /// The views so far.
    pub views: Vec<CalibrationView>,
    /// Frame size of the views (a view of another size starts the collection again).
    pub frame_size: Option<(u32, u32)>,
    /// The last calibration, or why it failed.
    pub result: Option<Result<Calibration, AppError>>,
    last_added: Option<f64>,
}

impl CalibrationSession {
    /// The board, with the scene's dictionary.
    pub fn board(&self, dictionary: &'static str) -> Result<MarkerBoard, AppError> {
        MarkerBoard::new(MarkerBoardParams {
            dictionary,
            ..self.settings.board
        })
        .map_err(|e| AppError::within("board", e))
    }

    /// Adds the view these detections make of the board; an error when it shows fewer than
    /// [`CalibrationSettings::min_markers`] of its markers.
    pub fn add(
        &mut self,
        board: &MarkerBoard,
        detections: &[Detection],
        frame_size: (u32, u32),
        time: f64,
    ) -> Result<(), AppError> {
        let n = board.markers_in(detections);
        if n < self.settings.min_markers {
            return Err(AppError::setting(format!(
                "the view shows {n} of the board's markers, {} needed",
                self.settings.min_markers
            )));
        }
        if self.frame_size != Some(frame_size) {
            // intrinsics belong to one frame size
            self.views.clear();
            self.frame_size = Some(frame_size);
        }
        self.views.push(board.view(detections));
        self.last_added = Some(time);
        Ok(())
    }

    /// With auto-collect on: adds a view when the last one is [`CalibrationSettings::every_s`]
    /// old and this frame shows enough of the board. Whether it added one.
    pub fn offer(
        &mut self,
        board: &MarkerBoard,
        detections: &[Detection],
        frame_size: (u32, u32),
        time: f64,
    ) -> bool {
        let due = self
            .last_added
            .is_none_or(|t| time - t >= self.settings.every_s || time < t);
        self.settings.auto_collect && due && self.add(board, detections, frame_size, time).is_ok()
    }

    /// Calibrates from the views so far (at least [`MIN_VIEWS`]).
    pub fn run(&mut self) -> Result<&Calibration, AppError> {
        let result = if self.views.len() < MIN_VIEWS {
            Err(AppError::setting(format!(
                "{} views so far: calibration needs at least {MIN_VIEWS}",
                self.views.len()
            )))
        } else {
            calibrate(&self.views, &self.settings.solver).map_err(AppError::from)
        };
        self.result = Some(result);
        match &self.result {
            Some(Ok(c)) => Ok(c),
            Some(Err(e)) => Err(e.clone()),
            None => Err(AppError::setting("no result")),
        }
    }

    /// Forgets the views and the result.
    pub fn clear(&mut self) {
        self.views.clear();
        self.result = None;
        self.last_added = None;
        self.frame_size = None;
    }
}
