//! The cgar desktop app: the lecture as live scenes (eframe + egui on wgpu).
//!
//! ```text
//! cargo run --release                      # opens the app
//! cargo run --release -- --list-scenes     # prints the scene names, one per line
//! cargo run --release -- --scene ik        # opens the app on one scene
//! ```

mod scenes;

use scenes::SceneId;
use scenes::curves::{CurvesSettings, curves_panel_ui, curves_view};
use scenes::ik::{IkOutcome, IkSettings, ik_panel_ui, ik_view};
use scenes::rigid::{RigidSettings, rigid_panel_ui, rigid_view};
use scenes::vectors::{VectorsSettings, vectors_panel_ui, vectors_view};

/// The app's state: the chosen scene and every scene's settings.
struct CgarApp {
    scene: SceneId,
    vectors: VectorsSettings,
    curves: CurvesSettings,
    ik: IkSettings,
    ik_last: Option<Result<IkOutcome, String>>,
    rigid: RigidSettings,
}

impl CgarApp {
    fn new(scene: SceneId) -> Self {
        Self {
            scene,
            vectors: VectorsSettings::default(),
            curves: CurvesSettings::default(),
            ik: IkSettings::default(),
            ik_last: None,
            rigid: RigidSettings::default(),
        }
    }
}

impl eframe::App for CgarApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        egui::Panel::left("scenes")
            .default_size(190.0)
            .show(ui, |ui| {
                ui.heading("cgar");
                ui.label("Computer graphics for AR");
                ui.separator();
                for s in SceneId::ALL {
                    ui.selectable_value(&mut self.scene, s, s.title());
                }
                ui.separator();
                ui.small("More scenes arrive with the renderer and app issues.");
            });
        egui::Panel::right("parameters")
            .default_size(300.0)
            .show(ui, |ui| match self.scene {
                SceneId::Vectors => vectors_panel_ui(ui, &mut self.vectors),
                SceneId::Curves => curves_panel_ui(ui, &mut self.curves),
                SceneId::Ik => ik_panel_ui(ui, &mut self.ik, self.ik_last.as_ref()),
                SceneId::Rigid => rigid_panel_ui(ui, &mut self.rigid),
            });
        egui::CentralPanel::default_margins().show(ui, |ui| match self.scene {
            SceneId::Vectors => vectors_view(ui, &mut self.vectors),
            SceneId::Curves => curves_view(ui, &mut self.curves),
            SceneId::Ik => self.ik_last = Some(ik_view(ui, &mut self.ik)),
            SceneId::Rigid => rigid_view(ui, &mut self.rigid, 1.0 / 60.0),
        });
    }
}

fn usage() -> &'static str {
    "usage: cgar-app [--list-scenes] [--scene NAME]"
}

fn main() -> std::process::ExitCode {
    let mut scene = SceneId::Vectors;
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--list-scenes" => {
                for s in SceneId::ALL {
                    println!("{}", s.name());
                }
                return std::process::ExitCode::SUCCESS;
            }
            "--scene" => {
                let Some(name) = args.next() else {
                    eprintln!("--scene needs a name; {}", usage());
                    return std::process::ExitCode::from(2);
                };
                match SceneId::from_name(&name) {
                    Some(s) => scene = s,
                    None => {
                        eprintln!("unknown scene {name:?}; try --list-scenes");
                        return std::process::ExitCode::from(2);
                    }
                }
            }
            "-h" | "--help" => {
                println!("{}", usage());
                return std::process::ExitCode::SUCCESS;
            }
            other => {
                eprintln!("unknown argument {other:?}; {}", usage());
                return std::process::ExitCode::from(2);
            }
        }
    }
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default()
            .with_inner_size([1280.0, 720.0])
            .with_title("cgar"),
        ..Default::default()
    };
    match eframe::run_native(
        "cgar",
        options,
        Box::new(move |_cc| Ok(Box::new(CgarApp::new(scene)))),
    ) {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("cgar could not open a window: {e}");
            eprintln!("(headless? run it under Xvfb: xvfb-run -a cargo run --release)");
            std::process::ExitCode::FAILURE
        }
    }
}
