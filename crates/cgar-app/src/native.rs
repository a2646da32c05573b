//! The desktop start: the command line (clap), the window (eframe's native runner).

use crate::app::CgarApp;
use crate::error::AppError;
use crate::run_mode::RunMode;
use crate::scenes::{self, VideoInput};

/// What the command line asks for. Flag names and value formats are fixed: scripts and CI
/// call them.
#[derive(Debug, clap::Parser)]
#[command(
    name = "cgar-app",
    version,
    about = "The lecture as live scenes: vectors to cameras, tracking, curves, lighting, \
             skinning, IK and simulation",
    after_help = scene_help()
)]
struct Cli {
    /// Print the scene names, one per line, and exit.
    #[arg(long)]
    list_scenes: bool,
    /// The scene to open [default: the last one of an interactive run, at first vectors].
    #[arg(long, value_name = "NAME", value_parser = clap::builder::PossibleValuesParser::new(scene_names()))]
    scene: Option<String>,
    /// Open the scene with a preset loaded: `lecture` (every scene: the lecture's own example)
    /// or another of its presets (listed below, many named by their Übung).
    #[arg(long, value_name = "ID")]
    preset: Option<String>,
    /// Open one of the scene's exercises (listed below), the keyboard in its answer field.
    #[arg(long, value_name = "ID")]
    exercise: Option<String>,
    /// Draw N frames, then exit; with --screenshot, the frames before the shot (default 10,
    /// at least 2).
    #[arg(long, value_name = "N")]
    frames: Option<u64>,
    /// After the frames, save the window as a PNG and exit.
    #[arg(long, value_name = "OUT.png")]
    screenshot: Option<String>,
    /// Draw N frames (at least 2) as fast as possible, then print frame-time statistics as
    /// JSON on stdout and exit.
    #[arg(long, value_name = "N", conflicts_with_all = ["screenshot", "frames"])]
    bench_frames: Option<u64>,
    /// Write a printable sheet of marker ID (a 300 dpi PNG, the dictionary, id and side written
    /// under it) to --out and exit.
    #[arg(
        long,
        value_name = "ID",
        requires = "out",
        conflicts_with = "print_board"
    )]
    print_marker: Option<usize>,
    /// Write a printable calibration board COLSxROWS (such as 5x4: ids from 0 row by row, the
    /// markers --side-mm wide and two cells apart, 300 dpi) to --out and exit.
    #[arg(long, value_name = "COLSxROWS", requires = "out", value_parser = parse_grid)]
    print_board: Option<(u32, u32)>,
    /// The dictionary of --print-marker and --print-board: cgar, aruco-4x4-50, aruco-5x5-100,
    /// aruco-6x6-250 or apriltag-36h11.
    #[arg(long, value_name = "D", default_value = "aruco-4x4-50")]
    dictionary: String,
    /// Side of the printed marker's black square, millimetres (5..=250; a board's markers too).
    #[arg(long, value_name = "S", default_value_t = 50.0)]
    side_mm: f64,
    /// Where --print-marker writes its sheet.
    #[arg(long, value_name = "FILE.png")]
    out: Option<std::path::PathBuf>,
    /// Play a YUV4MPEG2 video (.y4m) in the live AR scene (opens that scene).
    #[arg(long, value_name = "FILE.y4m", conflicts_with = "camera")]
    video: Option<String>,
    /// Track desktop camera INDEX (0 is the first) in the live AR scene (opens that scene);
    /// needs a build with `--features camera`.
    #[arg(long, value_name = "INDEX")]
    camera: Option<u32>,
    /// Window size in logical pixels, each side 64..=8192.
    #[arg(long, value_name = "WxH", default_value = "1280x720", value_parser = parse_size)]
    size: Size,
}

/// A window size (logical pixels).
#[derive(Debug, Clone, Copy)]
struct Size([f32; 2]);

fn parse_size(v: &str) -> Result<Size, AppError> {
    let (w, h) = v
        .split_once('x')
        .ok_or_else(|| AppError::setting(format!("expected WxH such as 1280x720, got {v:?}")))?;
    let side = |s: &str| -> Result<f32, AppError> {
        let n: u32 = s
            .parse()
            .map_err(|_| AppError::setting(format!("{s:?} is not a whole number of pixels")))?;
        if (64..=8192).contains(&n) {
            Ok(n as f32)
        } else {
            Err(AppError::setting(format!(
                "each side must lie in 64..=8192, got {n}"
            )))
        }
    };
    Ok(Size([side(w)?, side(h)?]))
}

fn scene_names() -> Vec<&'static str> {
    scenes::registry().iter().map(|s| s.info().name).collect()
}

fn scene_help() -> String {
    let list: Vec<String> = scenes::registry()
        .iter()
        .map(|s| {
            let presets: Vec<&str> = s.presets().iter().map(|p| p.id).collect();
            let exercises = match s.info().exercises {
                [] => String::new(),
                e => format!("; exercises: {}", e.join(", ")),
            };
            format!(
                "  {:<12} {} (presets: {}{exercises})",
                s.info().name,
                s.info().title,
                presets.join(", ")
            )
        })
        .collect();
    format!("Scenes:\n{}", list.join("\n"))
}

/// Whether scene `scene` has the preset `id`; the error lists the ones it has.
fn check_preset(scene: &str, id: &str) -> Result<(), AppError> {
    let registry = scenes::registry();
    let Some(s) = registry.iter().find(|s| s.info().name == scene) else {
        return Err(AppError::setting(format!("there is no scene {scene:?}")));
    };
    if s.presets().iter().any(|p| p.id == id) {
        return Ok(());
    }
    let ids: Vec<&str> = s.presets().iter().map(|p| p.id).collect();
    Err(AppError::setting(format!(
        "scene {scene} has no preset {id:?}; its presets are {}",
        ids.join(", ")
    )))
}

/// Whether scene `scene` has the exercise `id`; the error lists the ones it has.
fn check_exercise(scene: &str, id: &str) -> Result<(), AppError> {
    let registry = scenes::registry();
    let Some(s) = registry.iter().find(|s| s.info().name == scene) else {
        return Err(AppError::setting(format!("there is no scene {scene:?}")));
    };
    s.info().exercise(id).map(|_| ())
}

impl Cli {
    /// `--scene`, or the first scene when it is not given (what `--preset` is checked against).
    fn scene_or_first(&self) -> &str {
        self.scene.as_deref().unwrap_or(scene_names()[0])
    }
}

/// What the window opens on.
struct Start {
    /// None: the stored last scene (interactive runs), else the first.
    scene: Option<String>,
    video: Option<VideoInput>,
    preset: Option<String>,
    exercise: Option<String>,
    mode: RunMode,
    size: [f32; 2],
}

/// `--print-marker`: the sheet written, or why not.
fn print_marker(cli: &Cli, id: usize) -> Result<String, AppError> {
    use cgar_render::marker_sheet::{MarkerSheetParams, marker_sheet};
    let dict = cgar_math::tracking::MarkerDictionary::by_name(&cli.dictionary)?;
    let params = MarkerSheetParams {
        id,
        side_mm: cli.side_mm,
        ..MarkerSheetParams::default()
    };
    let sheet = marker_sheet(dict, &params)?;
    write_sheet(cli, "--print-marker", &sheet)
}

/// Writes a printed sheet to `--out`; the line that says what was written.
fn write_sheet(
    cli: &Cli,
    flag: &str,
    sheet: &cgar_render::marker_sheet::MarkerSheet,
) -> Result<String, AppError> {
    let out = cli
        .out
        .as_deref()
        .ok_or_else(|| AppError::setting(format!("{flag} needs --out FILE.png")))?;
    cgar_render::marker_sheet::write_marker_sheet(sheet, out)?;
    Ok(format!(
        "{}: {} ({} × {} px at {} dpi)",
        out.display(),
        sheet.caption,
        sheet.image.width,
        sheet.image.height,
        sheet.dpi
    ))
}

fn parse_grid(v: &str) -> Result<(u32, u32), AppError> {
    let (c, r) = v
        .split_once('x')
        .ok_or_else(|| AppError::setting(format!("expected COLSxROWS such as 5x4, got {v:?}")))?;
    let n = |s: &str| -> Result<u32, AppError> {
        s.parse()
            .map_err(|_| AppError::setting(format!("{s:?} is not a whole number of markers")))
    };
    Ok((n(c)?, n(r)?))
}

/// `--print-board`: the board sheet written, or why not.
fn print_board(cli: &Cli, (columns, rows): (u32, u32)) -> Result<String, AppError> {
    use cgar_math::tracking::{MarkerBoard, MarkerBoardParams, MarkerDictionary};
    use cgar_render::marker_sheet::board_sheet;
    let dictionary = MarkerDictionary::by_name(&cli.dictionary)?.name();
    if !(cli.side_mm.is_finite() && (5.0..=250.0).contains(&cli.side_mm)) {
        return Err(AppError::setting(format!(
            "--side-mm {} must lie in 5..=250",
            cli.side_mm
        )));
    }
    let board = MarkerBoard::new(MarkerBoardParams {
        dictionary,
        columns,
        rows,
        marker_side: cli.side_mm / 1000.0,
        ..MarkerBoardParams::default()
    })?;
    let sheet = board_sheet(&board, 300.0)?;
    write_sheet(cli, "--print-board", &sheet)
}

fn parse_args() -> Option<Start> {
    let cli = <Cli as clap::Parser>::parse();
    // the printing modes write their sheet and exit (the two flags conflict)
    let printed = match (cli.print_board, cli.print_marker) {
        (Some(grid), _) => Some(print_board(&cli, grid)),
        (None, Some(id)) => Some(print_marker(&cli, id)),
        (None, None) => None,
    };
    match printed {
        Some(Ok(line)) => {
            println!("{line}");
            return None;
        }
        Some(Err(message)) => <Cli as clap::CommandFactory>::command()
            .error(clap::error::ErrorKind::InvalidValue, message)
            .exit(),
        None => {}
    }
    if let Some(id) = &cli.preset
        && let Err(message) = check_preset(cli.scene_or_first(), id)
    {
        <Cli as clap::CommandFactory>::command()
            .error(clap::error::ErrorKind::InvalidValue, message)
            .exit();
    }
    if let Some(id) = &cli.exercise
        && let Err(message) = check_exercise(cli.scene_or_first(), id)
    {
        <Cli as clap::CommandFactory>::command()
            .error(clap::error::ErrorKind::InvalidValue, message)
            .exit();
    }
    if cli.list_scenes {
        for name in scene_names() {
            println!("{name}");
        }
        return None;
    }
    let mode = match (cli.bench_frames, cli.screenshot, cli.frames) {
        (Some(n), _, _) => RunMode::Bench { frames: n.max(2) },
        (None, Some(out), n) => RunMode::Screenshot {
            frames: n.unwrap_or(10).max(2),
            out,
        },
        (None, None, Some(n)) => RunMode::Frames { frames: n },
        (None, None, None) => RunMode::Interactive,
    };
    if let Some(path) = &cli.video
        && let Err(e) = cgar_video::Y4mReader::open(path)
    {
        <Cli as clap::CommandFactory>::command()
            .error(
                clap::error::ErrorKind::InvalidValue,
                format!("--video {path}: {e}"),
            )
            .exit();
    }
    let video = match (cli.video, cli.camera) {
        (Some(path), _) => Some(VideoInput::File(path)),
        (None, Some(index)) => Some(VideoInput::Camera(index)),
        (None, None) => None,
    };
    #[cfg(not(feature = "camera"))]
    if cli.camera.is_some() {
        <Cli as clap::CommandFactory>::command()
            .error(
                clap::error::ErrorKind::InvalidValue,
                crate::scenes::live_ar::NO_CAMERA_FEATURE,
            )
            .exit();
    }
    let scene = if video.is_some() {
        Some("live-ar".to_string())
    } else {
        cli.scene
    };
    Some(Start {
        scene,
        video,
        preset: cli.preset,
        exercise: cli.exercise,
        mode,
        size: cli.size.0,
    })
}

/// Runs the desktop app as the command line says; the exit code is non-zero when a scripted
/// run failed or an argument was wrong.
pub fn main() -> std::process::ExitCode {
    let Some(Start {
        scene,
        video,
        preset,
        exercise,
        mode,
        size,
    }) = parse_args()
    else {
        return std::process::ExitCode::SUCCESS;
    };
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_inner_size(size)
            .with_title("cgar")
            .with_drag_and_drop(true),
        // dithering costs lavapipe a noise function per pixel of every panel
        dithering: false,
        // scripted runs (screenshots, timings, CI) neither read nor write the user's state:
        // they get a storage file of their own, which nothing writes to
        persist_window: matches!(mode, RunMode::Interactive),
        persistence_path: (!matches!(mode, RunMode::Interactive))
            .then(|| std::env::temp_dir().join("cgar-scripted-run.ron")),
        // scripted runs measure the app, not the display's refresh
        wgpu_options: eframe::egui_wgpu::WgpuConfiguration {
            surface: eframe::egui_wgpu::SurfaceConfig {
                present_mode: if matches!(mode, RunMode::Interactive) {
                    eframe::wgpu::PresentMode::AutoVsync
                } else {
                    eframe::wgpu::PresentMode::AutoNoVsync
                },
                desired_maximum_frame_latency: Some(2),
            },
            ..Default::default()
        },
        ..Default::default()
    };
    let status = std::sync::Arc::new(std::sync::atomic::AtomicI32::new(0));
    let app_status = status.clone();
    match eframe::run_native(
        "cgar",
        options,
        Box::new(move |cc| {
            crate::fonts::install(&cc.egui_ctx);
            // a preset or an exercise belongs to the scene named (or the first)
            let requested = scene.is_some() || preset.is_some() || exercise.is_some();
            let first = scene.as_deref().unwrap_or(scene_names()[0]);
            let interactive = matches!(mode, RunMode::Interactive);
            let mut app = CgarApp::new(cc.wgpu_render_state.as_ref(), first, mode, app_status)
                .with_storage(cc.storage, !requested)
                .with_native_dialogs(interactive && crate::file_dialog::available());
            if let Some(id) = &preset {
                // checked against the scene's presets above
                app.load_preset(id);
            }
            if let Some(id) = &exercise
                && let Err(e) = app.open_exercise(id)
            {
                // checked against the scene's exercises above
                eprintln!("error: {e}");
            }
            if let Some(input) = &video
                && let Err(e) = app.open_video(input)
            {
                // a file was read once before the window opened, so only one changed since
                // lands here; a camera that cannot be opened is said here and in the view
                eprintln!("error: {e}");
            }
            Ok(Box::new(app.in_window()))
        }),
    ) {
        Ok(()) => match status.load(std::sync::atomic::Ordering::SeqCst) {
            0 => std::process::ExitCode::SUCCESS,
            _ => std::process::ExitCode::FAILURE,
        },
        Err(e) => {
            eprintln!("error: cgar could not open a window: {e}");
            eprintln!("(headless? run it under Xvfb: xvfb-run -a cargo run --release)");
            std::process::ExitCode::FAILURE
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn presets_are_checked_against_the_scene() {
        let cli = <Cli as clap::Parser>::try_parse_from([
            "cgar-app", "--scene", "camera", "--preset", "lecture",
        ])
        .unwrap();
        assert_eq!(cli.preset.as_deref(), Some("lecture"));
        assert!(check_preset("camera", "lecture").is_ok());
        assert!(check_preset("matrices", "2.1").is_ok());
        let cli = <Cli as clap::Parser>::try_parse_from([
            "cgar-app",
            "--scene",
            "vectors",
            "--exercise",
            "1.7",
        ])
        .unwrap();
        assert_eq!(cli.exercise.as_deref(), Some("1.7"));
        assert!(check_exercise("vectors", "1.7").is_ok());
        let e = check_exercise("cloth", "1.7").unwrap_err().to_string();
        assert!(
            e.contains("has no exercise \"1.7\"") && e.contains("none"),
            "{e}"
        );
        let e = check_preset("camera", "2.1").unwrap_err().to_string();
        assert!(
            e.contains("has no preset \"2.1\"") && e.contains("lecture"),
            "{e}"
        );
        // every scene answers to `lecture`
        for s in scenes::registry() {
            assert!(
                check_preset(s.info().name, "lecture").is_ok(),
                "{}",
                s.info().name
            );
        }
        // the help lists each scene's presets
        assert!(scene_help().contains("matrices") && scene_help().contains("2.4"));
    }

    /// A timing run takes no screenshot and no frame count of its own: asking for both is an
    /// error that names them (it used to drop --screenshot silently).
    #[test]
    fn bench_frames_conflicts_with_screenshot_and_frames() {
        for other in [["--screenshot", "out.png"], ["--frames", "5"]] {
            let e = <Cli as clap::Parser>::try_parse_from(
                ["cgar-app", "--bench-frames", "10"]
                    .into_iter()
                    .chain(other),
            )
            .unwrap_err();
            assert_eq!(e.kind(), clap::error::ErrorKind::ArgumentConflict);
            assert!(e.to_string().contains(other[0]), "{e}");
        }
        assert!(
            <Cli as clap::Parser>::try_parse_from(["cgar-app", "--bench-frames", "10"]).is_ok()
        );
    }
}
