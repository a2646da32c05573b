//! A command-line marker tracker: every frame of a `.y4m` video, its markers' ids, corners and
//! poses as one JSON line (Skript 3.3: the view matrix from camera tracking).
//!
//! ```text
//! cargo run --release --example track -- --video FILE.y4m --dictionary aruco-4x4-50 \
//!     --side 0.05 --fx 800 --fy 800 --cx 319.5 --cy 239.5
//! ```
//!
//! prints per frame `{"frame": i, "markers": [{"id": n, "corners": [[x, y], … 4],
//! "rotation": [[…], […], […]], "translation": [x, y, z], "rms_px": e}]}`, in OpenCV's
//! conventions: corners the printed marker's top-left, top-right, bottom-right, bottom-left,
//! with pixel centres at integer coordinates; `rotation` (rows) and `translation` are
//! camera_from_marker for the object points (−s/2, s/2, 0), (s/2, s/2, 0), (s/2, −s/2, 0),
//! (−s/2, −s/2, 0) — what `cv2.solvePnP(…, flags=SOLVEPNP_IPPE_SQUARE)` returns for those
//! corners. Every frame gets a line, `"markers": []` when it has none.

use std::io::{BufWriter, Write};
use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use cgar_math::tracking::{
    DetectorParams, GrayImage, MarkerDictionary, Pinhole, detect_markers, solve_square_marker,
};
use cgar_video::{FrameSource, TrackedMarker, Y4mReader, track_line};
use clap::Parser;
use serde_json::json;

/// Tracks square markers in a YUV4MPEG2 video and prints one JSON line per frame.
#[derive(Parser, Debug)]
#[command(name = "track")]
struct Args {
    /// The video: a YUV4MPEG2 file (4:2:0, 4:2:2, 4:4:4 or mono, 8 bits); its luma is tracked.
    #[arg(long)]
    video: PathBuf,
    /// The marker dictionary: cgar, aruco-4x4-50, aruco-5x5-100, aruco-6x6-250 or
    /// apriltag-36h11.
    #[arg(long, default_value = "aruco-4x4-50")]
    dictionary: String,
    /// Side of the marker's black square, metres (sets the scale of `translation`).
    #[arg(long)]
    side: f64,
    /// Focal length in x, pixels.
    #[arg(long)]
    fx: f64,
    /// Focal length in y, pixels.
    #[arg(long)]
    fy: f64,
    /// Principal point x, pixels (pixel centres at integers: 319.5 is the middle of 640).
    #[arg(long)]
    cx: f64,
    /// Principal point y, pixels.
    #[arg(long)]
    cy: f64,
    /// Bit errors the id match may correct (default: the dictionary's safe capacity,
    /// ⌊(distance − 1)/2⌋).
    #[arg(long)]
    max_bit_errors: Option<u32>,
    /// At the end, print the detection + pose time per frame (median and mean, ms) as one
    /// JSON line on stderr.
    #[arg(long)]
    timing: bool,
}

fn run(args: &Args) -> Result<(), String> {
    let dict = MarkerDictionary::by_name(&args.dictionary).map_err(|e| e.to_string())?;
    let k =
        Pinhole::new(args.fx, args.fy, args.cx, args.cy).map_err(|e| format!("intrinsics: {e}"))?;
    if !(args.side.is_finite() && args.side > 0.0) {
        return Err(format!(
            "--side {} must be a positive number of metres",
            args.side
        ));
    }
    let params = DetectorParams {
        max_bit_errors: args.max_bit_errors,
        ..DetectorParams::default()
    };
    let mut video =
        Y4mReader::open(&args.video).map_err(|e| format!("{}: {e}", args.video.display()))?;
    let mut gray = GrayImage::new(1, 1, vec![0]).map_err(|e| e.to_string())?;
    let stdout = std::io::stdout();
    let mut out = BufWriter::new(stdout.lock());
    let mut times_ms: Vec<f64> = Vec::new();
    loop {
        let frame = match video.next_frame() {
            Ok(Some(f)) => f,
            Ok(None) => break,
            Err(e) => return Err(format!("{}: {e}", args.video.display())),
        };
        let index = frame.index;
        frame.to_gray(&mut gray).map_err(|e| e.to_string())?;
        let started = Instant::now();
        let found = detect_markers(&gray, dict, &params).map_err(|e| e.to_string())?;
        let mut markers = Vec::with_capacity(found.len());
        for d in &found {
            let poses = match solve_square_marker(&k, args.side, &d.corners) {
                Ok(p) => p,
                Err(e) => {
                    eprintln!("frame {index}: marker {} has no pose ({e})", d.id);
                    continue;
                }
            };
            markers.push(TrackedMarker {
                id: d.id,
                corners: d.corners,
                pose: poses.best.pose,
                rms_px: poses.best.reprojection_rms,
            });
        }
        times_ms.push(started.elapsed().as_secs_f64() * 1e3);
        writeln!(out, "{}", track_line(index, &markers)).map_err(|e| format!("stdout: {e}"))?;
    }
    out.flush().map_err(|e| format!("stdout: {e}"))?;
    if args.timing && !times_ms.is_empty() {
        let mean = times_ms.iter().sum::<f64>() / times_ms.len() as f64;
        times_ms.sort_by(f64::total_cmp);
        let median = times_ms[times_ms.len() / 2];
        eprintln!(
            "{}",
            json!({"frames": times_ms.len(), "detect_pose_ms_median": median, "detect_pose_ms_mean": mean})
        );
    }
    Ok(())
}

fn main() -> ExitCode {
    let args = Args::parse();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("track: {e}");
            ExitCode::FAILURE
        }
    }
}
