//! The app's shell: the scene list (left), the current scene's panel (right) and view
//! (centre), a File menu, drag-and-drop of models loaded off the UI thread, and the scripted
//! run modes used for screenshots and frame-time measurements. It holds the scenes, the
//! current one, the GPU and the shell — nothing of any one scene.

use crate::error::AppError;
use std::path::PathBuf;
use std::sync::Arc;
use std::sync::atomic::AtomicI32;
use std::sync::mpsc;
use web_time::Instant;

use cgar_render::loaders::{LoadedMesh, load_model};

use crate::exercise_mode::ExerciseMode;
use crate::gfx::Gfx;
use crate::run_mode::{RunMode, Script};
use crate::scenes::{FRAME_DT, Opens, Scene, registry};

/// The receiving end of a model load running on a worker thread.
type LoadJob = mpsc::Receiver<Result<Vec<LoadedMesh>, AppError>>;

pub use crate::file_action::FileAction;

/// The app's state: the scenes, the current one, the GPU and the shell.
pub struct CgarApp {
    scenes: Vec<Box<dyn Scene>>,
    current: usize,
    gfx: Result<Gfx, AppError>,
    /// The run mode and its bookkeeping (frames drawn, frame times, a screenshot in flight).
    script: Script,
    open_path: String,
    /// The path window, while open.
    file_window: Option<FileAction>,
    /// Whether the File menu uses the desktop's own dialogs (an interactive desktop run where
    /// one can open) instead of the path window.
    #[cfg(not(target_arch = "wasm32"))]
    native_dialogs: bool,
    /// The desktop dialog open on its thread, if any.
    #[cfg(not(target_arch = "wasm32"))]
    dialog: Option<crate::file_dialog::OpenDialog>,
    /// A screenshot asked for by File → Save screenshot and where it goes (a path; the
    /// browser downloads it).
    screenshot: Option<(mpsc::Receiver<Arc<egui::ColorImage>>, String)>,
    loading: Option<(String, LoadJob)>,
    /// The last message of the model loader.
    pub load_message: Option<String>,
    /// Whether the window is cleared to the panel colour (eframe honours `clear_color`).
    window_clears_to_panel: bool,
    /// The exercises: attempts and progress.
    pub exercises: ExerciseMode,
    /// The preset last loaded and the scene it belongs to (the browser's URL names it while
    /// that scene is shown).
    preset: Option<(usize, &'static str)>,
}

impl CgarApp {
    /// The app on the scene named `scene` (the first when unknown), run as `mode`, drawing on
    /// eframe's wgpu device when `render_state` has one; `status` receives a non-zero exit
    /// code on failure.
    pub fn new(
        render_state: Option<&eframe::egui_wgpu::RenderState>,
        scene: &str,
        mode: RunMode,
        status: Arc<AtomicI32>,
    ) -> Self {
        let scenes = registry();
        let current = scenes
            .iter()
            .position(|s| s.info().name == scene)
            .unwrap_or(0);
        let gfx = match render_state {
            Some(rs) => Gfx::new(rs),
            None => Err(AppError::Gpu("eframe runs without a wgpu device".into())),
        };
        Self {
            scenes,
            current,
            gfx,
            script: Script::new(mode, status),
            open_path: String::new(),
            file_window: None,
            #[cfg(not(target_arch = "wasm32"))]
            native_dialogs: false,
            #[cfg(not(target_arch = "wasm32"))]
            dialog: None,
            screenshot: None,
            loading: None,
            load_message: None,
            window_clears_to_panel: false,
            exercises: ExerciseMode::default(),
            preset: None,
        }
    }

    /// Takes back what [`eframe::App::save`] stored (the solved exercises), in an interactive
    /// run only: scripted runs neither read nor write stored state.
    /// What an interactive run keeps between runs: exercise progress, every scene's settings
    /// and, when `restore_scene` (no scene was asked for), the scene last shown. Stored
    /// settings this build cannot read are left alone (and said on the menu bar).
    pub fn with_storage(
        mut self,
        storage: Option<&dyn eframe::Storage>,
        restore_scene: bool,
    ) -> Self {
        if !self.script.interactive() {
            return self;
        }
        if let Some(stored) = storage.and_then(|s| s.get_string(crate::exercise_mode::STORAGE_KEY))
        {
            self.exercises.restore(&stored);
        }
        if let Some(stored) = storage.and_then(|s| s.get_string(crate::settings::STORAGE_KEY)) {
            let current = self.current;
            match crate::settings::load(&mut self.scenes, &stored) {
                Ok(shown) => self.current = if restore_scene { shown } else { current },
                Err(e) => self.load_message = Some(format!("stored settings not restored: {e}")),
            }
        }
        self
    }

    /// The File menu with the desktop's own file dialogs when `on` (see
    /// [`crate::file_dialog`]); off, the typed-path window (scripted runs and tests).
    #[cfg(not(target_arch = "wasm32"))]
    pub fn with_native_dialogs(mut self, on: bool) -> Self {
        self.native_dialogs = on;
        self
    }

    /// Every scene's settings and the scene shown, as File → Save settings writes them.
    pub fn settings_json(&mut self) -> String {
        crate::settings::save(&mut self.scenes, self.current)
    }

    /// Reads settings (File → Load settings): all or nothing, the scene they show opened.
    pub fn load_settings(&mut self, text: &str) -> Result<(), crate::settings::SettingsError> {
        self.current = crate::settings::load(&mut self.scenes, text)?;
        Ok(())
    }

    /// For eframe's native window, which clears to [`eframe::App::clear_color`]: the central
    /// panel then draws no fill of its own.
    pub fn in_window(mut self) -> Self {
        self.window_clears_to_panel = true;
        self
    }

    /// The current scene.
    pub fn scene(&self) -> &dyn Scene {
        self.scenes[self.current].as_ref()
    }

    /// The current scene as its concrete type.
    #[cfg(test)]
    pub fn scene_as<T: Scene>(&self) -> Option<&T> {
        crate::scenes::downcast::<T>(self.scene())
    }

    /// Switches to the scene named `name`; false when there is none.
    #[cfg(test)]
    pub fn select(&mut self, name: &str) -> bool {
        match self.scenes.iter().position(|s| s.info().name == name) {
            Some(i) => {
                self.current = i;
                true
            }
            None => false,
        }
    }

    /// Hands a video file or camera to the current scene; an error when it takes none or
    /// cannot open it (desktop: a browser has no files to name).
    #[cfg(not(target_arch = "wasm32"))]
    pub fn open_video(&mut self, input: &crate::scenes::VideoInput) -> Result<(), AppError> {
        let scene = &mut self.scenes[self.current];
        let name = scene.info().name;
        scene
            .open_video(input)
            .unwrap_or_else(|| Err(AppError::setting(format!("scene {name} shows no video"))))
    }

    /// Hands the current scene its options (the page's URL parameters).
    #[cfg_attr(not(target_arch = "wasm32"), allow(dead_code))]
    pub fn configure(&mut self, get: &dyn Fn(&str) -> Option<String>) -> Result<(), AppError> {
        self.scenes[self.current].configure(get)
    }

    /// Opens the current scene's exercise `id` with the keyboard in its answer field; an
    /// error naming the scene's exercises when it has no such one.
    pub fn open_exercise(&mut self, id: &str) -> Result<(), AppError> {
        let id = self.scene().info().exercise(id)?;
        self.exercises.open_now(id);
        Ok(())
    }

    /// Loads preset `id` into the current scene; false when the scene has none of that id.
    pub fn load_preset(&mut self, id: &str) -> bool {
        let scene = &mut self.scenes[self.current];
        let Some(id) = scene.presets().into_iter().map(|p| p.id).find(|p| *p == id) else {
            return false;
        };
        self.preset = Some((self.current, id));
        scene.load_preset(id)
    }

    /// The preset the current scene last loaded, if any (a scene left and reopened keeps it).
    pub fn current_preset(&self) -> Option<&'static str> {
        self.preset
            .filter(|(scene, _)| *scene == self.current)
            .map(|(_, id)| id)
    }

    /// The shared GPU, if there is one.
    #[cfg(test)]
    pub fn gfx(&self) -> Option<&Gfx> {
        self.gfx.as_ref().ok()
    }

    /// Starts loading a model on a worker thread; the UI keeps running.
    pub fn open_model(&mut self, path: PathBuf) {
        let (tx, rx) = mpsc::channel();
        let name = path.display().to_string();
        std::thread::spawn(move || {
            let r = load_model(&path).map_err(AppError::from);
            let _ = tx.send(r);
        });
        self.loading = Some((name, rx));
    }

    /// Loads the model among files held in memory, its MTL, textures or buffers from the
    /// others (a browser's multi-file picker or drop: no file system, no threads): parsed on
    /// this thread, then handed to the scenes as a file would be.
    #[cfg(any(test, target_arch = "wasm32"))]
    pub fn open_model_files(&mut self, files: &cgar_render::loaders::FileSet) {
        let (tx, rx) = mpsc::channel();
        let _ = tx.send(cgar_render::loaders::load_model_files(files).map_err(AppError::from));
        self.loading = Some((model_name(files.names()), rx));
    }

    /// Files dropped on the window together: on the desktop the model among them is opened
    /// from its path (its folder has the rest); in the browser every file is read
    /// (asynchronously) and the model loads with the others beside it.
    fn open_dropped(&mut self, files: Vec<egui::DroppedFileHandle>) {
        #[cfg(not(target_arch = "wasm32"))]
        {
            let paths: Vec<PathBuf> = files.iter().map(|f| f.path().to_path_buf()).collect();
            let model = paths
                .iter()
                .find(|p| is_model_name(&p.to_string_lossy()))
                .or(paths.first());
            if let Some(path) = model {
                self.open_model(path.clone());
            }
        }
        #[cfg(target_arch = "wasm32")]
        {
            let (tx, rx) = mpsc::channel();
            let name = model_name(files.iter().map(|f| f.path().to_str().unwrap_or_default()));
            wasm_bindgen_futures::spawn_local(async move {
                let mut set = cgar_render::loaders::FileSet::new();
                for file in &files {
                    let key = file.path().display().to_string();
                    match file.bytes_async().await {
                        Ok(bytes) => set.insert(key, bytes),
                        Err(e) => {
                            let _ = tx.send(Err(AppError::Platform(format!("{key}: {e}"))));
                            return;
                        }
                    }
                }
                let _ =
                    tx.send(cgar_render::loaders::load_model_files(&set).map_err(AppError::from));
            });
            self.loading = Some((name, rx));
        }
    }

    /// Whether a model is being loaded.
    #[cfg(test)]
    pub fn is_loading(&self) -> bool {
        self.loading.is_some()
    }

    fn poll_loading(&mut self) {
        let Some((name, rx)) = &self.loading else {
            return;
        };
        let result = match rx.try_recv() {
            Ok(r) => r,
            Err(mpsc::TryRecvError::Empty) => return,
            Err(mpsc::TryRecvError::Disconnected) => {
                Err(AppError::Platform("the loader thread stopped".into()))
            }
        };
        let name = name.clone();
        self.loading = None;
        // the current scene when it opens models, else the first that does
        // (SceneInfo::opens); a bad file shows an error and changes nothing
        let opens = |s: &dyn Scene| s.info().opens.contains(&Opens::Models);
        let target = if opens(self.scene()) {
            Some(self.current)
        } else {
            self.scenes.iter().position(|s| opens(s.as_ref()))
        };
        let gfx = self.gfx.as_ref();
        let scenes = &mut self.scenes;
        let uploaded = result.and_then(|meshes| {
            let gfx = gfx.map_err(|e| e.clone())?;
            let i = target.ok_or(AppError::setting("no scene shows models"))?;
            scenes[i]
                .open_model(gfx, &name, &meshes)
                .unwrap_or_else(|| Err(AppError::setting("the scene does not show models")))
                .map(|()| i)
        });
        let message = match uploaded {
            Ok(i) => {
                self.current = i;
                format!("opened {name}")
            }
            Err(e) => format!("could not open {name}: {e}"),
        };
        #[cfg(target_arch = "wasm32")]
        crate::page::model_message(&message);
        self.load_message = Some(message);
    }

    fn menu(&mut self, ui: &mut egui::Ui) {
        egui::MenuBar::new().ui(ui, |ui| {
            ui.menu_button("File", |ui| {
                if ui
                    .button("Open model…")
                    .on_hover_text("an .obj (with its .mtl and textures) or a .gltf/.glb")
                    .clicked()
                {
                    // the browser has no paths to type: its file picker instead
                    #[cfg(target_arch = "wasm32")]
                    crate::page::pick_file();
                    #[cfg(not(target_arch = "wasm32"))]
                    self.open_file_window(FileAction::OpenModel);
                    ui.close();
                }
                if ui
                    .button("Close model")
                    .on_hover_text("every scene goes back to its own geometry")
                    .clicked()
                {
                    for s in &mut self.scenes {
                        s.close_model();
                    }
                    ui.close();
                }
                ui.separator();
                if ui
                    .button("Save settings…")
                    .on_hover_text("every scene's settings as a JSON file")
                    .clicked()
                {
                    #[cfg(target_arch = "wasm32")]
                    {
                        let json = self.settings_json();
                        crate::page::download(
                            "cgar-settings.json",
                            json.as_bytes(),
                            "application/json",
                        );
                    }
                    #[cfg(not(target_arch = "wasm32"))]
                    self.open_file_window(FileAction::SaveSettings);
                    ui.close();
                }
                if ui
                    .button("Load settings…")
                    .on_hover_text("settings saved by Save settings; a bad file changes nothing")
                    .clicked()
                {
                    #[cfg(target_arch = "wasm32")]
                    crate::page::pick_file();
                    #[cfg(not(target_arch = "wasm32"))]
                    self.open_file_window(FileAction::LoadSettings);
                    ui.close();
                }
                if ui
                    .button("Save screenshot…")
                    .on_hover_text("the window as a PNG")
                    .clicked()
                {
                    #[cfg(target_arch = "wasm32")]
                    self.request_screenshot(
                        ui.ctx(),
                        format!("cgar-{}.png", self.scene().info().name),
                    );
                    #[cfg(not(target_arch = "wasm32"))]
                    self.open_file_window(FileAction::SaveScreenshot);
                    ui.close();
                }
                ui.separator();
                if ui
                    .button("Quit")
                    .on_hover_text("closes the window")
                    .clicked()
                {
                    ui.ctx().send_viewport_cmd(egui::ViewportCommand::Close);
                }
            })
            .response
            .on_hover_text("models, settings and screenshots");
            if let Some((name, _)) = &self.loading {
                ui.spinner();
                ui.label(format!("loading {name}…"));
            } else if let Some(m) = &self.load_message {
                ui.label(m);
            }
        });
    }

    /// Opens the desktop's dialog (when the app uses them) or the path window for `action`,
    /// with a name to start from for a file to write.
    #[cfg(not(target_arch = "wasm32"))]
    fn open_file_window(&mut self, action: FileAction) {
        match action {
            FileAction::SaveSettings | FileAction::LoadSettings => {
                self.open_path = "cgar-settings.json".into();
            }
            FileAction::SaveScreenshot => {
                self.open_path = format!("cgar-{}.png", self.scene().info().name);
            }
            FileAction::OpenModel => {}
        }
        if self.native_dialogs {
            if self.dialog.is_none() {
                self.dialog = Some(crate::file_dialog::OpenDialog::spawn(
                    action,
                    &self.open_path,
                ));
            }
        } else {
            self.file_window = Some(action);
        }
    }

    /// The path a desktop dialog returned, once it has.
    #[cfg(not(target_arch = "wasm32"))]
    fn poll_native_dialog(&mut self, ctx: &egui::Context) {
        let Some(dialog) = &self.dialog else {
            return;
        };
        match dialog.poll() {
            None => ctx.request_repaint_after(std::time::Duration::from_millis(100)),
            Some(chosen) => {
                let action = dialog.action;
                self.dialog = None;
                if let Some(path) = chosen {
                    self.file_chosen(ctx, action, path);
                }
            }
        }
    }

    /// Asks egui for the next frame's pixels, to be written to (desktop) or downloaded as
    /// (browser) `target`.
    fn request_screenshot(&mut self, ctx: &egui::Context, target: String) {
        let (tx, rx) = mpsc::channel();
        let c = ctx.clone();
        ctx.request_screenshot(move |img| {
            let _ = tx.send(img);
            c.request_repaint();
        });
        self.screenshot = Some((rx, target));
    }

    /// Writes a screenshot that has arrived.
    fn poll_screenshot(&mut self) {
        let Some((rx, target)) = &self.screenshot else {
            return;
        };
        let Ok(img) = rx.try_recv() else { return };
        let target = target.clone();
        self.screenshot = None;
        #[cfg(target_arch = "wasm32")]
        let written = crate::run_mode::png_bytes(&img)
            .map(|png| crate::page::download(&target, &png, "image/png"));
        #[cfg(not(target_arch = "wasm32"))]
        let written = crate::run_mode::png_bytes(&img).and_then(|png| {
            std::fs::write(&target, png).map_err(|e| AppError::Write {
                what: target.clone(),
                source: Arc::new(e),
            })
        });
        self.load_message = Some(match written {
            Ok(()) => format!("screenshot {target} ({}×{})", img.size[0], img.size[1]),
            Err(e) => format!("screenshot not saved: {e}"),
        });
    }

    /// The outcome of a settings file read from disk or a browser's file picker.
    fn settings_loaded(&mut self, name: &str, text: Result<String, String>) {
        let result = text.and_then(|t| self.load_settings(&t).map_err(|e| e.to_string()));
        self.load_message = Some(match result {
            Ok(()) => format!("settings loaded from {name}"),
            Err(e) => format!("settings not loaded from {name}: {e}"),
        });
    }

    fn open_dialog(&mut self, ctx: &egui::Context) {
        let Some(action) = self.file_window else {
            return;
        };
        let mut open = true;
        let mut chosen = None;
        let (title, prompt) = action.prompt();
        egui::Window::new(title).open(&mut open).show(ctx, |ui| {
            ui.label(prompt);
            let field = ui.text_edit_singleline(&mut self.open_path);
            let enter = field.lost_focus() && ui.input(|i| i.key_pressed(egui::Key::Enter));
            if ui.button(action.verb()).clicked() || enter {
                chosen = Some(PathBuf::from(self.open_path.trim()));
            }
        });
        if let Some(path) = chosen {
            open = false;
            self.file_chosen(ctx, action, path);
        }
        if !open {
            self.file_window = None;
        }
    }

    /// Does what the File menu's `action` was for with the path typed or chosen.
    fn file_chosen(&mut self, ctx: &egui::Context, action: FileAction, path: PathBuf) {
        let name = path.display().to_string();
        match action {
            FileAction::OpenModel => self.open_model(path),
            FileAction::SaveSettings => {
                let json = self.settings_json();
                self.load_message = Some(match std::fs::write(&path, json) {
                    Ok(()) => format!("settings saved to {name}"),
                    Err(e) => format!("settings not saved to {name}: {e}"),
                });
            }
            FileAction::LoadSettings => {
                let text = std::fs::read_to_string(&path).map_err(|e| e.to_string());
                self.settings_loaded(&name, text);
            }
            FileAction::SaveScreenshot => self.request_screenshot(ctx, name),
        }
    }

    /// One frame of the scripted run: counts it and, when the run mode says so, takes the
    /// screenshot, prints the statistics or closes the window.
    fn scripted(&mut self, ctx: &egui::Context) {
        let readbacks = self.readbacks();
        let frame = self.script.next_frame();
        #[cfg(target_arch = "wasm32")]
        crate::page::frame_done(frame, self.scene().info().name, self.current_preset());
        #[cfg(not(target_arch = "wasm32"))]
        let _ = frame;
        self.script
            .after_frame(ctx, self.scenes[self.current].info().name, readbacks);
    }

    /// Frames the renderer has read back so far (0 without a GPU).
    fn readbacks(&self) -> usize {
        self.gfx.as_ref().map_or(0, Gfx::readbacks)
    }

    /// One frame of the whole UI: the scene's update first, then its panel and view, so the
    /// numbers the panel shows are this frame's.
    pub fn frame_ui(&mut self, ui: &mut egui::Ui) {
        let ctx = ui.ctx().clone();
        self.scripted(&ctx);
        self.poll_loading();
        let dropped = ctx.input(|i| i.raw.dropped_files.clone());
        if !dropped.is_empty() {
            self.open_dropped(dropped);
        }
        self.poll_screenshot();
        #[cfg(target_arch = "wasm32")]
        for mut picked in crate::page::take_opened_files() {
            // a settings file goes to File → Load settings; everything else is one model
            if let Some(at) = picked
                .iter()
                .position(|(n, _)| n.to_lowercase().ends_with(".json"))
            {
                let (name, bytes) = picked.swap_remove(at);
                let text = String::from_utf8(bytes).map_err(|_| "not UTF-8 text".to_string());
                self.settings_loaded(&name, text);
            }
            if !picked.is_empty() {
                self.open_model_files(&picked.into_iter().collect());
            }
        }
        if self.loading.is_some() {
            ctx.request_repaint();
        }
        let gfx = self.gfx.as_ref().ok();
        let scene = &mut self.scenes[self.current];
        scene.update(gfx, FRAME_DT);
        if scene.animated() {
            ctx.request_repaint();
        }
        egui::Panel::top("menu").show(ui, |ui| self.menu(ui));
        self.open_dialog(&ctx);
        #[cfg(not(target_arch = "wasm32"))]
        self.poll_native_dialog(&ctx);
        egui::Panel::left("scenes")
            .default_size(190.0)
            .show(ui, |ui| {
                ui.heading("cgar");
                ui.label("Computer graphics for AR");
                ui.separator();
                for (i, s) in self.scenes.iter().enumerate() {
                    let info = s.info();
                    ui.selectable_value(&mut self.current, i, info.title)
                        .on_hover_text(format!(
                            "{} (also `--scene {}`, `?scene={}`)",
                            info.section, info.name, info.name
                        ));
                }
            });
        let scene = &mut self.scenes[self.current];
        egui::Panel::right("parameters")
            .default_size(330.0)
            .show(ui, |ui| {
                egui::ScrollArea::vertical().show(ui, |ui| {
                    if let Some(id) = crate::scenes::preset_bar(ui, scene.as_mut()) {
                        self.preset = Some((self.current, id));
                    }
                    self.exercises.ui(ui, scene.info().exercises);
                    scene.panel(ui);
                });
            });
        let gfx = self.gfx.as_ref();
        // In a window the central panel has no fill of its own: eframe clears the window to the
        // panel colour (`clear_color`), so nothing looks different, and lavapipe shades the
        // panel's pixels once instead of twice (fill, then the scene) — 18 of 41 ms a frame of
        // the vectors scene at 720p. (Test harnesses that clear to another colour keep the fill.)
        let mut central = egui::CentralPanel::default_margins();
        if self.window_clears_to_panel {
            central = central
                .frame(egui::Frame::central_panel(ui.style()).fill(egui::Color32::TRANSPARENT));
        }
        central.show(ui, |ui| match gfx {
            Err(e) if scene.info().needs_gpu => {
                crate::scenes::error_label(ui, format!("no renderer: {e}"));
            }
            _ => scene.view(ui, gfx.ok()),
        });
    }
}

/// Whether a file name is a model's (`.obj`, `.gltf`, `.glb`, any case).
fn is_model_name(name: &str) -> bool {
    let lower = name.to_ascii_lowercase();
    [".obj", ".gltf", ".glb"].iter().any(|e| lower.ends_with(e))
}

/// The name a load of several files goes by: the model's, else all of them.
#[cfg(any(test, target_arch = "wasm32"))]
fn model_name<'a>(names: impl Iterator<Item = &'a str>) -> String {
    let names: Vec<&str> = names.collect();
    match names.iter().find(|n| is_model_name(n)) {
        Some(model) => (*model).to_string(),
        None => names.join(", "),
    }
}

impl eframe::App for CgarApp {
    fn clear_color(&self, visuals: &egui::Visuals) -> [f32; 4] {
        visuals.panel_fill.to_normalized_gamma_f32()
    }

    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        let t = Instant::now();
        self.frame_ui(ui);
        self.script.record_ui(t.elapsed().as_secs_f64() * 1e3);
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        if self.script.interactive() {
            storage.set_string(
                crate::exercise_mode::STORAGE_KEY,
                self.exercises.to_stored(),
            );
            storage.set_string(crate::settings::STORAGE_KEY, self.settings_json());
        }
    }

    /// The browser saves only at this interval (eframe's save-on-close listens to an event
    /// name that never fires), so a reload a moment after a change must still find it.
    fn auto_save_interval(&self) -> std::time::Duration {
        if cfg!(target_arch = "wasm32") {
            std::time::Duration::from_secs(1)
        } else {
            std::time::Duration::from_secs(30)
        }
    }

    fn persist_egui_memory(&self) -> bool {
        self.script.interactive()
    }
}

#[cfg(test)]
mod tests {
    //! The whole app under egui_kittest with its wgpu renderer (lavapipe in CI).
    use super::*;
    use crate::run_mode::view_spread;
    use crate::scenes::MainControl;
    use crate::scenes::{lighting::LightingScene, live_ar::LiveArScene, skinning::SkinningScene};
    use cgar_render::golden::{Tolerance, check};
    use cgar_render::gpu::gpu_or_skip;
    use egui_kittest::Harness;
    use egui_kittest::kittest::{By, Queryable};

    type EframeDevice = Arc<std::sync::Mutex<Option<wgpu::Device>>>;

    /// The app on `scene`, and the device eframe (kittest's wgpu renderer) created.
    fn harness_with_device(scene: &'static str) -> (Harness<'static, CgarApp>, EframeDevice) {
        let device: EframeDevice = Arc::default();
        let seen = device.clone();
        let h = Harness::builder()
            .with_size(egui::vec2(1280.0, 720.0))
            .with_pixels_per_point(1.0)
            .wgpu()
            .build_eframe(move |cc| {
                crate::fonts::install(&cc.egui_ctx);
                if let (Some(rs), Ok(mut d)) = (cc.wgpu_render_state.as_ref(), seen.lock()) {
                    *d = Some(rs.device.clone());
                }
                CgarApp::new(
                    cc.wgpu_render_state.as_ref(),
                    scene,
                    RunMode::Interactive,
                    Arc::new(AtomicI32::new(0)),
                )
            });
        (h, device)
    }

    /// A primary click at `pos`: the pointer moves there, presses and releases, a frame each.
    fn click_at(h: &mut Harness<'static, CgarApp>, pos: egui::Pos2) {
        for pressed in [true, false] {
            h.input_mut().events.push(egui::Event::PointerMoved(pos));
            h.input_mut().events.push(egui::Event::PointerButton {
                pos,
                button: egui::PointerButton::Primary,
                pressed,
                modifiers: egui::Modifiers::NONE,
            });
            h.run_steps(1);
        }
    }

    fn harness(scene: &'static str) -> Harness<'static, CgarApp> {
        harness_with_device(scene).0
    }

    /// Every control of every scene, in its default state and after each of its presets,
    /// says what it is when hovered (egui gives the hover text to AccessKit as the node's
    /// description); a slider's also gives its range. The number field inside a slider is
    /// the slider's own (named alike) and is not asked again.
    #[test]
    fn every_control_says_what_it_is() {
        use egui::accesskit::Role;
        use egui_kittest::kittest::NodeT as _;
        if gpu_or_skip("every_control_says_what_it_is").is_none() {
            return;
        }
        let mut lacking = std::collections::BTreeSet::new();
        let mut seen = 0;
        for scene in crate::scenes::registry() {
            let name = scene.info().name;
            let presets = scene.presets();
            for preset in std::iter::once("").chain(presets.iter().map(|p| p.id)) {
                let mut h = harness(name);
                if !preset.is_empty() {
                    h.state_mut().load_preset(preset);
                }
                h.run_steps(3);
                let sliders: Vec<String> = h
                    .query_all(By::new().role(Role::Slider))
                    .filter_map(|n| n.accesskit_node().label())
                    .collect();
                for n in h.query_all(By::new().predicate(|n| {
                    matches!(
                        n.role(),
                        Role::Slider
                            | Role::CheckBox
                            | Role::Button
                            | Role::ComboBox
                            | Role::RadioButton
                            | Role::SpinButton
                    )
                })) {
                    let node = n.accesskit_node();
                    let label = node.label().unwrap_or_default();
                    if node.role() == Role::SpinButton && sliders.contains(&label) {
                        continue;
                    }
                    // egui_plot draws its legend's entries as checkboxes of its own, which
                    // take no hover text: the particle scene's error plot
                    let legend_entry = name == "particles"
                        && node.role() == Role::CheckBox
                        && (label == "closed form"
                            || cgar_sim::integrator::Integrator::ALL
                                .iter()
                                .any(|i| i.name() == label));
                    if legend_entry {
                        continue;
                    }
                    seen += 1;
                    let ok = match node.description() {
                        Some(d) => node.role() != Role::Slider || d.contains("\nrange "),
                        None => false,
                    };
                    if !ok {
                        lacking.insert(format!("{name}: {:?} {label:?}", node.role()));
                    }
                }
            }
        }
        assert!(seen > 300, "{seen} controls seen");
        assert!(
            lacking.is_empty(),
            "{} without a hover text:\n{}",
            lacking.len(),
            lacking.into_iter().collect::<Vec<_>>().join("\n")
        );
    }

    use cgar_render::wgpu;

    /// Progress survives a restart through eframe's storage, in an interactive run only: a
    /// scripted run (screenshot, timing, CI) neither reads nor writes it.
    #[test]
    fn solved_exercises_are_stored_by_interactive_runs_only() {
        use eframe::{App as _, Storage as _};
        let app = |mode| CgarApp::new(None, "vectors", mode, Arc::new(AtomicI32::new(0)));
        let mut stored = MemoryStorage::default();
        let mut first = app(RunMode::Interactive).with_storage(Some(&stored), true);
        assert!(first.exercises.check("1.4", "0").unwrap().correct);
        first.save(&mut stored);
        assert_eq!(
            stored
                .get_string(crate::exercise_mode::STORAGE_KEY)
                .as_deref(),
            Some("1.4")
        );
        let again = app(RunMode::Interactive).with_storage(Some(&stored), true);
        assert_eq!(again.exercises.solved().collect::<Vec<_>>(), ["1.4"]);
        assert!(again.persist_egui_memory());
        // scripted: nothing read, nothing written
        let mut scripted = app(RunMode::Frames { frames: 1 }).with_storage(Some(&stored), true);
        assert_eq!(scripted.exercises.solved().count(), 0);
        assert!(scripted.exercises.check("1.7", "2 1").unwrap().correct);
        let mut untouched = MemoryStorage::default();
        scripted.save(&mut untouched);
        assert!(untouched.0.is_empty());
        assert!(!scripted.persist_egui_memory());
    }

    /// An eframe storage in memory.
    #[derive(Default)]
    struct MemoryStorage(std::collections::BTreeMap<String, String>);
    impl eframe::Storage for MemoryStorage {
        fn get_string(&self, key: &str) -> Option<String> {
            self.0.get(key).cloned()
        }
        fn set_string(&mut self, key: &str, value: String) {
            self.0.insert(key.into(), value);
        }
        fn remove_string(&mut self, key: &str) {
            self.0.remove(key);
        }
        fn flush(&mut self) {}
    }

    /// `text` with `scenes.cloth.n` set to `n` and the scene shown set to `scene`.
    fn edited(text: &str, scene: &str, n: u64) -> String {
        let mut v: serde_json::Value = serde_json::from_str(text).unwrap();
        v["scene"] = scene.into();
        v["scenes"]["cloth"]["n"] = n.into();
        serde_json::to_string(&v).unwrap()
    }

    /// Every scene's settings through the file and back unchanged; a changed value and the
    /// scene shown survive a restart through eframe's storage (interactive runs only); an
    /// asked-for scene wins over the stored one.
    #[test]
    fn settings_round_trip_and_persist_between_interactive_runs() {
        use crate::scenes::cloth::ClothScene;
        use eframe::App as _;
        let app = |mode| CgarApp::new(None, "vectors", mode, Arc::new(AtomicI32::new(0)));
        let mut first = app(RunMode::Interactive);
        let text = first.settings_json();
        first.load_settings(&text).unwrap();
        assert_eq!(
            first.settings_json(),
            text,
            "every scene's settings round-trip"
        );
        first.load_settings(&edited(&text, "cloth", 24)).unwrap();
        assert_eq!(first.scene().info().name, "cloth");
        let mut stored = MemoryStorage::default();
        first.save(&mut stored);
        let again = app(RunMode::Interactive).with_storage(Some(&stored), true);
        assert_eq!(again.scene().info().name, "cloth");
        assert_eq!(again.scene_as::<ClothScene>().unwrap().settings.n, 24);
        // `--scene vectors` given: the stored scene does not replace it, its settings still load
        let asked = app(RunMode::Interactive).with_storage(Some(&stored), false);
        assert_eq!(asked.scene().info().name, "vectors");
        // scripted runs neither read nor write
        let mut scripted = app(RunMode::Frames { frames: 1 }).with_storage(Some(&stored), true);
        assert_eq!(scripted.scene().info().name, "vectors");
        let mut untouched = MemoryStorage::default();
        scripted.save(&mut untouched);
        assert!(untouched.0.is_empty());
    }

    /// A bad or old file is refused with the field named, and nothing changes.
    #[test]
    fn a_bad_settings_file_names_its_field_and_changes_nothing() {
        let mut app = CgarApp::new(None, "vectors", RunMode::Interactive, Arc::default());
        let text = app.settings_json();
        let mut v: serde_json::Value = serde_json::from_str(&text).unwrap();
        v["scene"] = "cloth".into();
        let cases = [
            ("scenes.cloth.n", {
                let mut b = v.clone();
                b["scenes"]["cloth"]["n"] = "many".into();
                b
            }),
            ("scenes.cloth.params.k_shear: missing field `k_shear`", {
                let mut b = v.clone();
                b["scenes"]["cloth"]["params"]
                    .as_object_mut()
                    .unwrap()
                    .remove("k_shear");
                b
            }),
            ("scenes.cloth.params.stiffness", {
                let mut b = v.clone();
                b["scenes"]["cloth"]["params"]["stiffness"] = 1.0.into();
                b
            }),
            ("version: the file is version 0", {
                let mut b = v.clone();
                b["version"] = 0.into();
                b
            }),
            ("scenes.teapot", {
                let mut b = v.clone();
                b["scenes"]["teapot"] = serde_json::json!({});
                b
            }),
            ("format", {
                let mut b = v.clone();
                b["format"] = "something-else".into();
                b
            }),
        ];
        for (field, bad) in cases {
            let e = app.load_settings(&bad.to_string()).unwrap_err().to_string();
            assert!(e.contains(field), "{field}: {e}");
            assert_eq!(app.settings_json(), text, "{field}: nothing changes");
            assert_eq!(app.scene().info().name, "vectors");
        }
        let e = app.load_settings("{ not json").unwrap_err().to_string();
        assert!(e.starts_with("not a cgar settings file"), "{e}");
    }

    /// A settings file written by this version (`tests/fixtures/settings-v1.json`: the cloth
    /// at 24 particles a side, the cloth scene shown) loads through File → Load settings…;
    /// with `UPDATE_GOLDEN=1` it is written anew (a change of the settings' shape must bump
    /// `settings::VERSION`, and this file fails until then).
    #[test]
    fn a_saved_settings_file_loads_through_the_file_menu() {
        use crate::scenes::cloth::ClothScene;
        let fixture = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("tests/fixtures/settings-v1.json");
        if std::env::var_os("UPDATE_GOLDEN").is_some() {
            let mut app = CgarApp::new(None, "vectors", RunMode::Interactive, Arc::default());
            let text = edited(&app.settings_json(), "cloth", 24);
            app.load_settings(&text).unwrap();
            std::fs::write(&fixture, app.settings_json() + "\n").unwrap();
        }
        if gpu_or_skip("a_saved_settings_file_loads_through_the_file_menu").is_none() {
            return;
        }
        let mut h = harness("vectors");
        h.run_steps(2);
        h.get_by_label("File").click();
        h.run_steps(3);
        if h.query_by_label("Load settings…").is_none() {
            // the menu opens on the pointer's press and release
            let file = h.get_by_label("File").rect().center();
            click_at(&mut h, file);
            h.run_steps(2);
        }
        h.get_by_label("Load settings…").click();
        h.run_steps(2);
        let path = fixture.display().to_string();
        assert_eq!(
            h.state().open_path,
            "cgar-settings.json",
            "the window suggests a name"
        );
        h.state_mut().open_path.clear();
        h.run_steps(1);
        let field = h.get_by_role(egui::accesskit::Role::TextInput);
        field.focus();
        field.type_text(&path);
        h.run_steps(1);
        h.get_by_label("Load").click();
        h.run_steps(3);
        let app = h.state();
        assert_eq!(
            app.load_message.as_deref(),
            Some(format!("settings loaded from {path}").as_str())
        );
        assert_eq!(app.scene().info().name, "cloth");
        assert_eq!(app.scene_as::<ClothScene>().unwrap().settings.n, 24);
    }

    /// `?exercise=ID` opens one of the current scene's exercises; another scene's is an error
    /// that lists the ones it has.
    #[test]
    fn an_exercise_opens_only_in_its_own_scene() {
        let mut app = CgarApp::new(None, "vectors", RunMode::Interactive, Arc::default());
        assert!(app.open_exercise("1.7").is_ok());
        let e = app.open_exercise("2.1").unwrap_err().to_string();
        assert!(
            e.contains("has no exercise \"2.1\"") && e.contains("1.1, 1.2"),
            "{e}"
        );
    }

    /// Exercise mode through the UI: the task shows, an incomplete answer names the missing
    /// part, a wrong one the wrong part, the right one is counted as solved; the hint and the
    /// solution's stages open on request.
    #[test]
    fn an_exercise_names_the_wrong_part_and_counts_the_right_answer() {
        if gpu_or_skip("an_exercise_names_the_wrong_part_and_counts_the_right_answer").is_none() {
            return;
        }
        let mut h = harness("matrices");
        h.run_steps(2);
        assert!(
            h.query_by_label_contains("A = (2 1; 5 3)").is_none(),
            "task hidden at first"
        );
        h.get_by_label("Exercises (0/6 solved)").click();
        h.run_steps(2);
        h.get_by_label("2.1").click();
        h.run_steps(2);
        assert!(h.query_by_label_contains("A = (2 1; 5 3)").is_some());
        let answer = |h: &mut Harness<'static, CgarApp>, typed: &str| {
            h.get_by_label("answer").focus();
            h.run_steps(1);
            h.get_by_label("answer").type_text(typed);
            h.run_steps(1);
            h.get_by_label("Check").click();
            h.run_steps(2);
        };
        // A·B = (−4 4; −11 11), A·v = (7, 19): worked out in cgar-math's exercise tests
        answer(&mut h, "-4 4 -11 11 7");
        assert!(h.query_by_label("wrong: A·v (missing)").is_some());
        answer(&mut h, " 9");
        assert!(h.query_by_label("wrong: A·v").is_some());
        assert!(h.query_by_label("correct").is_none());
        assert_eq!(h.state().exercises.solved().count(), 0);
        h.get_by_label("Hint").click();
        h.run_steps(2);
        assert!(h.query_by_label_contains("Hint: Entry (i, j)").is_some());
        h.get_by_label("Show the solution's first stage").click();
        h.run_steps(2);
        assert!(h.query_by_label_contains("A·B = (-4.000 4.000)").is_some());
        // the panel shows this scene's own A·v; the exercise's second stage is not open yet
        assert!(
            h.query_by_label("A·v = (7.000, 19.000)").is_none(),
            "one stage at a time"
        );
        h.state_mut().exercises = Default::default();
        h.run_steps(2);
        h.get_by_label("2.1").click();
        h.run_steps(2);
        answer(&mut h, "-4 4 -11 11 7 19");
        assert!(h.query_by_label("correct").is_some());
        assert!(h.query_by_label("Exercises (1/6 solved)").is_some());
        assert_eq!(h.state().exercises.solved().collect::<Vec<_>>(), ["2.1"]);
    }

    #[test]
    fn every_scene_builds_renders_and_its_main_control_changes_its_state() {
        if gpu_or_skip("every_scene_builds_renders_and_its_main_control_changes_its_state")
            .is_none()
        {
            return;
        }
        // each scene's main control, the value to set and the check on its state: its file's
        // MAIN_CONTROL
        for tests in crate::scenes::scene_tests() {
            let MainControl {
                label,
                value,
                changed,
                shows,
            } = tests.main_control;
            let scene = tests.name;
            let mut h = harness(scene);
            h.run_steps(3);
            assert_eq!(h.state().scene().info().name, scene);
            let img = h
                .render()
                .unwrap_or_else(|e| panic!("{scene}: render failed: {e}"));
            assert!(view_spread(&img) > 8.0, "{scene} renders blank");
            assert!(
                !changed(h.state().scene()),
                "{scene}: the check holds before the change"
            );
            // a slider and its value box share the label: the slider comes first
            let node = h
                .query_all(By::new().label(label))
                .next()
                .unwrap_or_else(|| panic!("{scene}: no control {label:?}"));
            match value {
                Some(v) => node.set_value_accesskit(v),
                None => node.click(),
            }
            h.run_steps(2);
            assert!(
                changed(h.state().scene()),
                "{scene}: setting {label:?} did not reach the state"
            );
            // the scene reacts: the view is drawn anew and differs in the central panel, and
            // the panel shows the new number (worked out by hand below); the cloth steps on a
            // worker thread, whose frames arrive when they are done, so a few more frames may
            // be needed under load
            let mut moved = 0;
            for _ in 0..8 {
                h.run_steps(2);
                let after = h
                    .render()
                    .unwrap_or_else(|e| panic!("{scene}: render failed: {e}"));
                moved = view_pixels_changed(&img, &after);
                if moved > 100 {
                    break;
                }
            }
            assert!(
                moved > 100,
                "{scene}: the view did not react to {label:?} ({moved} pixels)"
            );
            if let Some(want) = shows.map(|f| f()) {
                assert!(
                    h.query_by_label(&want).is_some(),
                    "{scene}: after {label:?} the panel does not show {want:?}"
                );
            }
        }
    }

    /// Pixels of the central view (between the scene list and the panel) that differ by more
    /// than 24 levels in any channel.
    fn view_pixels_changed(a: &image::RgbaImage, b: &image::RgbaImage) -> usize {
        let (w, h) = a.dimensions();
        let (x0, x1) = (w * 200 / 1280, w * 940 / 1280);
        let (y0, y1) = (h * 40 / 720, h * 700 / 720);
        (y0..y1)
            .flat_map(|y| (x0..x1).map(move |x| (x, y)))
            .filter(|&(x, y)| {
                let (p, q) = (a.get_pixel(x, y).0, b.get_pixel(x, y).0);
                (0..3).any(|c| p[c].abs_diff(q[c]) > 24)
            })
            .count()
    }

    /// Every scene's presets, loaded through the UI (the button above the panel): the numbers
    /// the panel then shows, read back through AccessKit, are the hand-derived ones of the
    /// lecture's example (or of the decision in `cgar_math::lecture_notes` that replaces a
    /// printed slip). The expectations are worked out in the comments, not taken from cgar.
    #[test]
    fn every_preset_loads_through_the_ui_and_shows_the_lecture_numbers() {
        if gpu_or_skip("every_preset_loads_through_the_ui_and_shows_the_lecture_numbers").is_none()
        {
            return;
        }
        // every preset button of every scene, and the labels the panel must show afterwards:
        // each scene file's `shows` (a preset without a case fails)
        let scenes = registry();
        let tests = crate::scenes::scene_tests();
        assert_eq!(tests.len(), scenes.len());
        for (t, scene) in tests.into_iter().zip(&scenes) {
            assert_eq!(t.name, scene.info().name);
            for p in scene.presets() {
                let name = t.name;
                let labels = (t.shows)(p.id)
                    .unwrap_or_else(|| panic!("{name}: preset {} has no case", p.id));
                let mut h = harness(name);
                h.run_steps(2);
                assert!(
                    h.query_all(By::new().label_contains("Skript "))
                        .next()
                        .is_some(),
                    "{name}: no section reference on the panel"
                );
                let shown = |h: &Harness<'static, CgarApp>, l: &str| match l.strip_prefix('~') {
                    Some(part) => h.query_all(By::new().label_contains(part)).next().is_some(),
                    None => h.query_by_label(l).is_some(),
                };
                // the numbers must not all be there before the button is pressed: where the
                // scene opens on this preset's state, another preset goes first, so a button
                // that did nothing fails
                let exact: Vec<&String> = labels.iter().filter(|l| !l.starts_with('~')).collect();
                let all_shown = |h: &Harness<'static, CgarApp>| {
                    !exact.is_empty() && exact.iter().all(|l| shown(h, l))
                };
                // the IK scene converges over frames from the straight chain, the live AR scene
                // tracks the synthetic camera's next frames
                let settle = match name {
                    "ik" => 40,
                    "live-ar" => 12,
                    _ => 3,
                };
                if all_shown(&h) {
                    for other in scene.presets().iter().filter(|q| q.id != p.id) {
                        h.get_by_label(other.label).click();
                        h.run_steps(settle);
                        if !all_shown(&h) {
                            break;
                        }
                    }
                }
                assert!(
                    !all_shown(&h),
                    "{name} / {}: {exact:?} are all shown before the button is pressed",
                    p.label
                );
                h.get_by_label(p.label).click();
                // the IK scene converges over frames from the straight chain
                h.run_steps(if name == "ik" { 40 } else { 3 });
                for l in &labels {
                    assert!(
                        shown(&h, l),
                        "{name} / {}: the panel does not show {l:?}",
                        p.label
                    );
                }
            }
        }
        // clicking the arm picks the vertex under the pointer: its index and rest position move
        // to the panel (a click on the view's centre row and below, until one hits the arm)
        let mut h = harness("skinning");
        h.run_steps(3);
        let mut picked = None;
        for dy in (0..120).step_by(8) {
            let pos = egui::pos2(570.0, 360.0 + dy as f32);
            click_at(&mut h, pos);
            h.run_steps(1);
            let v = h
                .state()
                .scene_as::<SkinningScene>()
                .map_or(0, |s| s.settings.picked_vertex);
            if v != 0 {
                picked = Some(v);
                break;
            }
        }
        let v = picked.expect("a click on the arm picks a vertex");
        let s = h
            .state()
            .scene_as::<SkinningScene>()
            .unwrap()
            .settings
            .clone();
        let w = crate::scenes::skinning::arm_vertex(&s, v).unwrap();
        let want = format!("rest position v = {}", crate::scenes::fmt3(w.rest));
        assert!(h.query_by_label(&want).is_some(), "no {want:?}");
        // the lighting preset chose the anisotropic filter
        let mut h = harness("lighting");
        h.run_steps(2);
        h.get_by_label("grazing view, anisotropic").click();
        h.run_steps(2);
        assert!(
            h.state()
                .scene_as::<LightingScene>()
                .is_some_and(|s| s.settings.filter == cgar_render::texture::Filter::Anisotropic)
        );
        // one explicit Euler step of the single body: ω = Δt·τ/I = (1/60)·0.5/(1.25/12)
        let mut h = harness("rigid-bodies");
        h.run_steps(2);
        h.get_by_label("Lecture example").click();
        h.run_steps(2);
        h.get_by_label("step").click();
        h.run_steps(2);
        let omega = (1.0 / 60.0) * 0.5 / (1.25 / 12.0);
        let want = format!("ω = {omega:.4} rad/s");
        assert!(h.query_by_label(&want).is_some(), "no {want:?}");
    }

    /// The lighting probe is the pixel the GPU drew: a click on the sphere, for each shading
    /// model, puts the CPU's Blinn-Phong value on the panel, and the window's pixel under the
    /// pointer is that value within 2 levels (the rendered image against `cgar_render::shading`,
    /// through the whole app).
    #[test]
    fn the_lighting_probe_reads_what_the_gpu_drew() {
        use cgar_render::shading::ShadingModel;
        if gpu_or_skip("the_lighting_probe_reads_what_the_gpu_drew").is_none() {
            return;
        }
        for model in ShadingModel::ALL {
            let mut h = harness("lighting");
            h.run_steps(3);
            h.get_by_label(model.name()).click();
            h.run_steps(2);
            let mut checked = 0;
            for (dx, dy) in [(0.0, 0.0), (-40.0, -30.0), (35.0, 20.0), (10.0, 45.0)] {
                let pos = egui::pos2(570.5 + dx, 330.5 + dy);
                click_at(&mut h, pos);
                h.run_steps(2);
                let probe = h
                    .state()
                    .scene_as::<LightingScene>()
                    .and_then(|s| s.probe.clone())
                    .expect("a click sets the probe");
                let Some(shading) = probe.shading else {
                    continue; // not on the sphere
                };
                let [r, g, b] = shading.srgb8;
                let label = format!("pixel sRGB = ({r}, {g}, {b})");
                assert!(h.query_by_label(&label).is_some(), "no {label:?}");
                // the pointer is drawn: move it off the view before reading the pixel
                h.input_mut()
                    .events
                    .push(egui::Event::PointerMoved(egui::pos2(5.0, 700.0)));
                h.run_steps(2);
                let img = h.render().unwrap();
                let got = img.get_pixel(pos.x as u32, pos.y as u32).0;
                for (c, want) in [r, g, b].into_iter().enumerate() {
                    assert!(
                        got[c].abs_diff(want) <= 2,
                        "{model:?} at {pos:?}: drawn {got:?}, probe {:?}",
                        shading.srgb8
                    );
                }
                checked += 1;
            }
            assert!(
                checked >= 3,
                "{model:?}: only {checked} clicks hit the sphere"
            );
        }
    }

    /// The live AR scene draws its cube where the synthetic camera's *true* pose puts it
    /// (the oracle: [`assert_cube_at`]).
    #[test]
    fn the_live_ar_cube_stands_where_the_true_pose_puts_it() {
        use crate::scenes::live_ar::Source;
        if gpu_or_skip("the_live_ar_cube_stands_where_the_true_pose_puts_it").is_none() {
            return;
        }
        let mut h = harness("live-ar");
        h.run_steps(4);
        h.get_by_label("pause").click();
        h.run_steps(3);
        let img = h.render().expect("render");
        let scene = h.state().scene_as::<LiveArScene>().expect("live-ar");
        let Ok(Source::Synthetic(cam)) = &scene.source else {
            panic!("the synthetic camera")
        };
        assert_cube_at(&img, scene, &cam.truth());
    }

    /// A paused live AR view is not drawn again (its backdrop is not rewritten, so the frame's
    /// content key stays); playing, every frame is a new camera image and is drawn.
    #[test]
    fn a_paused_live_ar_view_is_not_drawn_again() {
        if gpu_or_skip("a_paused_live_ar_view_is_not_drawn_again").is_none() {
            return;
        }
        let mut h = harness("live-ar");
        h.run_steps(4);
        h.get_by_label("pause").click();
        h.run_steps(2);
        let draws = |h: &Harness<'static, CgarApp>| {
            h.state()
                .scene_as::<LiveArScene>()
                .expect("live-ar")
                .view_draws()
        };
        let paused = draws(&h);
        assert!(paused >= 4, "{paused} draws");
        h.run_steps(5);
        assert_eq!(draws(&h), paused, "paused, yet drawn again");
        h.get_by_label("pause").click();
        h.run_steps(5);
        assert!(
            draws(&h) >= paused + 4,
            "{} draws playing",
            draws(&h) - paused
        );
    }

    /// The same oracle on the file source (`--video FILE.y4m`): frames of the synthetic camera
    /// written to a `.y4m` (grey luma, as a camera's video would be), played back by the
    /// scene, and the cube drawn where the pose of the frame on screen puts it.
    #[test]
    fn the_live_ar_cube_on_a_video_file_stands_where_its_true_pose_puts_it() {
        use crate::scenes::VideoInput;
        use cgar_math::tracking::GrayImage;
        use cgar_video::{FrameSource, SyntheticCamera, SyntheticParams, Y4mWriter};
        if gpu_or_skip("the_live_ar_cube_on_a_video_file_stands_where_its_true_pose_puts_it")
            .is_none()
        {
            return;
        }
        let mut cam = SyntheticCamera::new(SyntheticParams::default()).expect("camera");
        let (mut bytes, mut truths) = (Vec::new(), Vec::new());
        let mut w = Y4mWriter::new(&mut bytes, 640, 480, (30, 1)).expect("writer");
        let mut gray = GrayImage::new(1, 1, vec![0]).expect("image");
        for _ in 0..24 {
            let f = cam.next_frame().expect("frame").expect("a frame");
            f.to_gray(&mut gray).expect("grey");
            w.write_gray(&gray.data).expect("write");
            truths.push(cam.truth());
        }
        w.finish().expect("finish");
        let path =
            std::env::temp_dir().join(format!("cgar-live-ar-file-{}.y4m", std::process::id()));
        std::fs::write(&path, &bytes).expect("write the video");
        let mut h = harness("live-ar");
        h.state_mut()
            .open_video(&VideoInput::File(path.display().to_string()))
            .expect("opens");
        // well into the sway: frame 10 onwards differs from the synthetic start
        h.run_steps(12);
        h.get_by_label("pause").click();
        h.run_steps(3);
        let img = h.render().expect("render");
        let scene = h.state().scene_as::<LiveArScene>().expect("live-ar");
        let shown = scene.frames as usize - 1;
        assert!(shown >= 10, "frame {shown}");
        assert_cube_at(&img, scene, &truths[shown]);
        std::fs::remove_file(&path).expect("clean up");
    }

    /// CesiumMan stands on the marker (preset `cesium-man`): his skinned vertices, placed on the
    /// marker and projected by hand through K and the *true* pose, land on his colour (more
    /// than 80 % of them; hidden ones and the outline's need not); the table beside the marker
    /// stays grey. Proven by perturbation: with the pose turned by 6° about the camera's y axis
    /// fewer than half do.
    /// CesiumMan skinned in the vertex shader and by cgar-sim's `skin_lbs`, paused at the same
    /// clip time: the same picture within the renderer's golden tolerance (1/2000 of the view's
    /// pixels), and the status line's upload a frame — 96 bytes a joint on the GPU, 32 bytes a
    /// vertex more on the CPU.
    #[test]
    fn cesium_man_looks_the_same_skinned_on_the_gpu_or_the_cpu() {
        if gpu_or_skip("cesium_man_looks_the_same_skinned_on_the_gpu_or_the_cpu").is_none() {
            return;
        }
        let mut h = harness("skinning");
        h.run_steps(2);
        h.get_by_label("CesiumMan (glTF)").click();
        h.run_steps(3);
        h.get_by_label("play").click();
        h.run_steps(3);
        let skins = cgar_sim::anim::gltf::GltfSkins::load(
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("assets/CesiumMan.gltf"),
        )
        .unwrap();
        let joints: usize = skins.meshes.iter().map(|m| m.joints.len()).sum();
        let vertices: usize = skins.meshes.iter().map(|m| m.positions.len()).sum();
        let status = |h: &Harness<'static, CgarApp>| {
            h.state()
                .scene_as::<SkinningScene>()
                .unwrap()
                .status
                .clone()
        };
        let kb = |bytes: usize| format!("{:.1} kB uploaded a frame", bytes as f32 / 1000.0);
        let on_gpu = h.render().unwrap();
        let s = status(&h);
        assert!(
            s.contains("skinned on the GPU") && s.contains(&kb(96 * joints)),
            "{s}"
        );
        h.get_by_label("CPU").click();
        h.run_steps(3);
        let on_cpu = h.render().unwrap();
        let s = status(&h);
        assert!(
            s.contains("skinned on the CPU") && s.contains(&kb(96 * joints + 32 * vertices)),
            "{s}"
        );
        let (w, hgt) = on_gpu.dimensions();
        let view = (w * 740 / 1280) * (hgt * 660 / 720);
        let differ = view_pixels_changed(&on_gpu, &on_cpu);
        assert!(differ <= view as usize / 2000, "{differ} pixels differ");
        // and the view shows him: back at rest (the arm scene's default) it changes
        h.get_by_label("generated arm").click();
        h.run_steps(3);
        assert!(view_pixels_changed(&on_cpu, &h.render().unwrap()) > 1000);
    }

    #[test]
    fn cesium_man_stands_on_the_marker_where_the_true_pose_puts_it() {
        use crate::scenes::live_ar::Source;
        use cgar_math::glam::DVec3;
        use cgar_math::tracking::Pose;
        if gpu_or_skip("cesium_man_stands_on_the_marker_where_the_true_pose_puts_it").is_none() {
            return;
        }
        let mut h = harness("live-ar");
        assert!(h.state_mut().load_preset("cesium-man"));
        h.run_steps(4);
        h.get_by_label("pause").click();
        h.run_steps(3);
        let img = h.render().expect("render");
        let scene = h.state().scene_as::<LiveArScene>().expect("live-ar");
        let Ok(Source::Synthetic(cam)) = &scene.source else {
            panic!("the synthetic camera")
        };
        let truth = cam.truth();
        let s = scene.settings.marker_side;
        let skin = |pose: &Pose, p: DVec3| {
            let c = screen_pixel(&img, scene, pose, p);
            // the frame is grey (r = g = b); his lit beige is warmer
            c[0] as i32 >= c[2] as i32 + 10
        };
        // every 7th vertex of him as drawn, projected by hand with the true pose: most land
        // on his colour (the rest are hidden behind him or on the anti-aliased outline)
        let vertices: Vec<DVec3> = scene.man_in_marker().into_iter().step_by(7).collect();
        assert!(vertices.len() > 300, "{} vertices", vertices.len());
        let on = |pose: &Pose| {
            vertices.iter().filter(|p| skin(pose, **p)).count() as f64 / vertices.len() as f64
        };
        let seen = on(&truth);
        assert!(
            seen > 0.8,
            "only {seen:.2} of his vertices land on his colour"
        );
        for (a, b) in [(1.5, 1.5), (-1.5, 1.5), (1.5, -1.5), (-1.5, -1.5)] {
            let p = DVec3::new(a * s, b * s, 0.0);
            assert!(!skin(&truth, p), "skin colour on the table at {p}");
        }
        let missed = on(&turned_6deg(&truth));
        assert!(
            missed < 0.5,
            "the sampling would also accept a picture turned by 6° ({missed:.2})"
        );
        eprintln!(
            "CesiumMan: {seen:.3} of his vertices on skin with the true pose, {missed:.3} turned 6°"
        );
    }

    /// The screen pixel where the live AR view shows marker point `p_in_marker` for `pose`:
    /// projected by hand through K, then into the frame's rectangle (pixel (u, v) of the
    /// frame has its centre at `min + (u + ½, v + ½) · scale`).
    fn screen_pixel(
        img: &image::RgbaImage,
        scene: &LiveArScene,
        pose: &cgar_math::tracking::Pose,
        p_in_marker: cgar_math::glam::DVec3,
    ) -> [u8; 4] {
        let k = scene.settings.pinhole(640, 480).expect("K");
        let rect = scene.frame_rect.expect("the frame was shown");
        let scale = rect.width() as f64 / 640.0;
        let px = k
            .project(pose.transform_point(p_in_marker))
            .expect("in front");
        let x = rect.min.x as f64 + (px.x + 0.5) * scale;
        let y = rect.min.y as f64 + (px.y + 0.5) * scale;
        img.get_pixel(x as u32, y as u32).0
    }

    /// `pose` turned by 6° about the camera's y axis: the perturbation the oracles must reject
    /// (about 5 cm at 0.45 m).
    fn turned_6deg(pose: &cgar_math::tracking::Pose) -> cgar_math::tracking::Pose {
        let turn = cgar_math::glam::DMat3::from_rotation_y(6f64.to_radians());
        cgar_math::tracking::Pose {
            rotation: turn * pose.rotation,
            translation: turn * pose.translation,
        }
    }

    /// The oracle of the two tests above: points of the cube's top face ((0,0,s) and four points
    /// around it at ±0.4s, marker frame), projected by hand through K and the true
    /// camera_from_marker, are the cube's orange on screen; points of the table well beside it
    /// ((±1.5s, ±1.5s, 0)) are not, and show the camera frame's own grey there (within 6
    /// levels: the backdrop, not a blank view). Proven by perturbation: with the pose turned 6°
    /// about the camera's y axis (the picture moved by ~5 cm at 0.45 m) the same sampling no
    /// longer finds the cube everywhere it should.
    fn assert_cube_at(
        img: &image::RgbaImage,
        scene: &LiveArScene,
        truth: &cgar_math::tracking::Pose,
    ) {
        use cgar_math::glam::DVec3;
        use cgar_math::tracking::Pose;
        let s = scene.settings.marker_side;
        let orange = |pose: &Pose, p: DVec3| {
            let c = screen_pixel(img, scene, pose, p);
            c[0] as i32 > c[2] as i32 + 50 && c[0] > 90
        };
        let top: Vec<DVec3> = [
            (0.0, 0.0),
            (0.4, 0.4),
            (-0.4, 0.4),
            (0.4, -0.4),
            (-0.4, -0.4),
        ]
        .iter()
        .map(|&(a, b)| DVec3::new(a * s, b * s, s))
        .collect();
        let table: Vec<DVec3> = [(1.5, 1.5), (-1.5, 1.5), (1.5, -1.5), (-1.5, -1.5)]
            .iter()
            .map(|&(a, b)| DVec3::new(a * s, b * s, 0.0))
            .collect();
        for p in &top {
            assert!(orange(truth, *p), "no cube at {p} of the true pose");
        }
        for p in &table {
            assert!(!orange(truth, *p), "cube colour on the table at {p}");
        }
        // behind the cube, the camera frame itself: the table's grey of the frame on screen
        // (bilinearly magnified; the stripes change by about a level a pixel)
        let k = scene.settings.pinhole(640, 480).expect("K");
        for p in &table {
            let px = k.project(truth.transform_point(*p)).expect("in front");
            let (u, v) = (px.x.round() as usize, px.y.round() as usize);
            let want = scene.gray.data[v * scene.gray.width as usize + u];
            let got = screen_pixel(img, scene, truth, *p);
            assert!(
                want > 60 && got[..3].iter().all(|c| c.abs_diff(want) <= 6),
                "the frame at {p}: {got:?} on screen, {want} in the frame"
            );
        }
        let turned = turned_6deg(truth);
        assert!(
            !top.iter().all(|p| orange(&turned, *p)),
            "the sampling would also accept a picture turned by 6°"
        );
    }

    /// The 3D views draw on eframe's own device into textures egui shows: after a warm-up
    /// (lazy resources; the tracking scene's AR loop reads its camera frame and its overlay
    /// back once per view, on purpose, over a few frames), 60 frames of every scene read
    /// nothing back, and the renderer is on eframe's device.
    #[test]
    fn interactive_frames_read_nothing_back_and_share_eframes_device() {
        if gpu_or_skip("interactive_frames_read_nothing_back_and_share_eframes_device").is_none() {
            return;
        }
        for scene in crate::scenes::registry().iter().map(|s| s.info().name) {
            let (mut h, device) = harness_with_device(scene);
            h.run_steps(5);
            // the AR view on its way back from the GPU (polled, as a browser must)
            for _ in 0..200 {
                if scene != "tracking" || !h.state().scene().animated() {
                    break;
                }
                h.run_steps(1);
            }
            let eframe_device = device.lock().ok().and_then(|d| d.clone());
            let gfx = h.state().gfx().expect("a GPU");
            assert_eq!(
                Some(&gfx.gpu.device),
                eframe_device.as_ref(),
                "{scene}: a second device"
            );
            let before = gfx.readbacks();
            for _ in 0..60 {
                h.run_steps(1);
            }
            let after = h.state().gfx().map_or(usize::MAX, Gfx::readbacks);
            assert_eq!(
                after,
                before,
                "{scene}: {} readbacks in 60 frames",
                after - before
            );
        }
    }

    /// Snapshots of four scenes against `assets/golden/app-*.png` with the renderer's golden
    /// tolerance (at most 1/2000 of the pixels off by more than 24 levels, mean difference over
    /// the foreground ≤ 1.5): egui text and lines rasterise the same on lavapipe from run to
    /// run; a number that changes, an erased vector or a shifted panel does not pass.
    #[test]
    fn scene_snapshots_match_their_golden_images() {
        if gpu_or_skip("scene_snapshots_match_their_golden_images").is_none() {
            return;
        }
        for scene in ["vectors", "coordinates", "curves", "camera"] {
            let mut h = harness(scene);
            h.run_steps(4);
            let img = h.render().unwrap_or_else(|e| panic!("{e}"));
            check(&format!("app-{scene}"), &img, PANEL_EXACT).unwrap_or_else(|e| panic!("{e}"));
        }
    }

    /// The side panel of a 1280×720 window (right of x = 950, below the menu bar): its numbers
    /// are text, where one wrong digit is a few dozen pixels — below the whole image's limit
    /// of 460, so no pixel there may differ.
    const PANEL_EXACT: Tolerance = Tolerance {
        threshold: 24,
        max_fraction: 1.0 / 2000.0,
        max_mean: 1.2,
        exact_region: Some([950, 24, 330, 696]),
    };

    /// The proof, on every golden compared here: one character of the panel replaced by the one
    /// beside it (the densest 8×14 cell of the panel, a glyph of its monospace numbers, overwritten
    /// by the cell one character to the right where the two differ) — a changed digit, a few
    /// dozen pixels. The whole-image limits alone pass that picture; the exact panel rejects it.
    #[test]
    fn a_changed_digit_on_the_panel_fails_the_golden() {
        let [px, py, pw, ph] = PANEL_EXACT.exact_region.unwrap();
        let (cw, chh) = (8u32, 14u32);
        for scene in ["vectors", "coordinates", "curves", "camera"] {
            let golden =
                image::open(cgar_render::golden::golden_dir().join(format!("app-{scene}.png")))
                    .unwrap()
                    .to_rgba8();
            let bg = *golden.get_pixel(px + pw - 2, py + ph - 2);
            let ink = |x: u32, y: u32| {
                let p = golden.get_pixel(x, y);
                (0..3).any(|c| p.0[c].abs_diff(bg.0[c]) > 60)
            };
            let cell = |x0: u32, y0: u32| {
                (y0..y0 + chh)
                    .flat_map(|y| (x0..x0 + cw).map(move |x| (x, y)))
                    .filter(|&(x, y)| ink(x, y))
                    .count()
            };
            let differ = |x0: u32, y0: u32| {
                (y0..y0 + chh)
                    .flat_map(|y| (x0..x0 + cw).map(move |x| (x, y)))
                    .filter(|&(x, y)| ink(x, y) != ink(x + cw, y))
                    .count()
            };
            let mut best = (0, 0, 0);
            for y0 in (py..py + ph - chh).step_by(2) {
                for x0 in px..px + pw - 2 * cw {
                    let n = cell(x0, y0);
                    if n > best.0 && differ(x0, y0) > 10 {
                        best = (n, x0, y0);
                    }
                }
            }
            let (_, x0, y0) = best;
            let mut changed = golden.clone();
            for y in y0..y0 + chh {
                for x in x0..x0 + cw {
                    changed.put_pixel(x, y, *golden.get_pixel(x + cw, y));
                }
            }
            let pixels = (golden.width() * golden.height()) as usize;
            let loose = Tolerance::default();
            let (c, _) = cgar_render::golden::compare(&changed, &golden, &loose).unwrap();
            assert!(
                c.differing > 10 && c.within(&loose, pixels),
                "{scene}: the whole-image limits alone already see it ({c:?})"
            );
            let (c, _) = cgar_render::golden::compare(&changed, &golden, &PANEL_EXACT).unwrap();
            assert!(
                !c.within(&PANEL_EXACT, pixels),
                "{scene}: the exact panel passes a changed character at ({x0}, {y0}): {c:?}"
            );
        }
    }

    /// A scene says what it opens, and what it says is what it does: a scene that does not
    /// declare models or video refuses them (`None`), one that declares them takes them.
    #[test]
    fn scenes_open_what_their_info_declares() {
        use crate::scenes::{Opens, VideoInput};
        if gpu_or_skip("scenes_open_what_their_info_declares").is_none() {
            return;
        }
        let h = harness("vectors");
        let Some(gfx) = h.state().gfx() else {
            panic!("no renderer in the harness");
        };
        let cube = LoadedMesh {
            name: "cube".into(),
            mesh: cgar_render::mesh::Mesh::cube(0.5),
            world_from_object: glam::Mat4::IDENTITY,
            material: cgar_render::renderer::Material::default(),
            texture: None,
        };
        let mut takers = 0;
        for mut scene in registry() {
            let info = scene.info();
            let taken = scene.open_model(gfx, "cube.obj", std::slice::from_ref(&cube));
            assert_eq!(
                taken.is_some(),
                info.opens.contains(&Opens::Models),
                "{}",
                info.name
            );
            if let Some(r) = taken {
                assert!(r.is_ok(), "{}: {r:?}", info.name);
                takers += 1;
            }
            let video = scene.open_video(&VideoInput::File("/no/such.y4m".into()));
            assert_eq!(
                video.is_some(),
                info.opens.contains(&Opens::Video),
                "{}",
                info.name
            );
        }
        assert!(takers >= 1, "no scene opens models");
    }

    /// A desktop dialog filters by the extensions of the files each action reads or writes:
    /// the names the path window suggests pass their own action's filter, and only the two
    /// actions that write open a save dialog.
    #[test]
    fn each_file_action_filters_for_its_own_files() {
        let mut app = CgarApp::new(
            None,
            "vectors",
            RunMode::Frames { frames: 1 },
            Arc::new(AtomicI32::new(0)),
        );
        for action in [
            FileAction::OpenModel,
            FileAction::SaveSettings,
            FileAction::LoadSettings,
            FileAction::SaveScreenshot,
        ] {
            app.open_file_window(action);
            assert_eq!(app.file_window, Some(action), "no native dialog in a test");
            let (_, extensions) = action.filter();
            let suggested = app.open_path.clone();
            if action != FileAction::OpenModel {
                let ext = suggested.rsplit('.').next().unwrap();
                assert!(extensions.contains(&ext), "{action:?}: {suggested}");
            }
            assert_eq!(
                action.writes(),
                matches!(
                    action,
                    FileAction::SaveSettings | FileAction::SaveScreenshot
                )
            );
        }
        assert_eq!(FileAction::OpenModel.filter().1, ["obj", "gltf", "glb"]);
        for name in ["a.obj", "b.GLTF", "c.glb"] {
            assert!(is_model_name(name), "{name}");
        }
        assert!(!is_model_name("a.mtl"));
    }

    fn one_file(name: &str, bytes: &[u8]) -> cgar_render::loaders::FileSet {
        [(name, bytes.to_vec())].into_iter().collect()
    }

    /// spot as the browser's multi-file picker hands it over: the OBJ with its MTL opens as an
    /// error naming the missing texture; with the PNG too the lighting scene shows spot
    /// textured.
    #[test]
    fn several_files_open_as_one_model_with_its_material_and_texture() {
        if gpu_or_skip("several_files_open_as_one_model_with_its_material_and_texture").is_none() {
            return;
        }
        let models = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../assets/models");
        let read = |rel: &str| std::fs::read(models.join(rel)).unwrap();
        let mut files: cgar_render::loaders::FileSet = [
            ("spot_textured.obj", read("spot/spot_textured.obj")),
            ("spot.mtl", read("spot/spot.mtl")),
        ]
        .into_iter()
        .collect();
        let mut h = harness("vectors");
        h.run_steps(2);
        h.state_mut().open_model_files(&files);
        h.run_steps(2);
        let msg = h.state().load_message.clone().unwrap_or_default();
        assert!(
            msg.contains("could not open spot_textured.obj") && msg.contains("spot_texture.png"),
            "{msg}"
        );
        files.insert("spot_texture.png", read("spot/spot_texture.png"));
        h.state_mut().open_model_files(&files);
        h.run_steps(2);
        let msg = h.state().load_message.clone().unwrap_or_default();
        assert_eq!(msg, "opened spot_textured.obj");
        let model = h
            .state()
            .scene_as::<LightingScene>()
            .and_then(|s| s.model.as_ref());
        assert_eq!(
            model.map(|m| (m.name.as_str(), m.textured_meshes())),
            Some(("spot_textured.obj", 1))
        );
    }

    #[test]
    fn model_bytes_open_as_the_browser_hands_them_over() {
        if gpu_or_skip("model_bytes_open_as_the_browser_hands_them_over").is_none() {
            return;
        }
        let mut h = harness("vectors");
        h.run_steps(2);
        h.state_mut()
            .open_model_files(&one_file("broken.obj", b"v 0 0 0\nf 1 2 3\n"));
        h.run_steps(2);
        let msg = h.state().load_message.clone().unwrap_or_default();
        assert!(msg.contains("could not open broken.obj"), "{msg}");
        assert_eq!(h.state().scene().info().name, "vectors");
        let cube = cgar_render::mesh::Mesh::cube(0.5).to_obj("cube");
        h.state_mut()
            .open_model_files(&one_file("cube.obj", cube.as_bytes()));
        h.run_steps(2);
        assert_eq!(h.state().scene().info().name, "lighting");
        assert!(
            h.state()
                .scene_as::<LightingScene>()
                .is_some_and(|s| s.model.as_ref().is_some_and(|m| m.triangles == 12))
        );
    }

    #[test]
    fn a_bad_model_file_shows_an_error_and_changes_nothing() {
        if gpu_or_skip("a_bad_model_file_shows_an_error_and_changes_nothing").is_none() {
            return;
        }
        let dir = std::env::temp_dir().join("cgar-app-test");
        std::fs::create_dir_all(&dir).unwrap();
        let bad = dir.join("broken.obj");
        std::fs::write(&bad, "v 0 0 0\nf 1 2 3\n").unwrap();
        let mut h = harness("vectors");
        h.run_steps(2);
        h.state_mut().open_model(bad);
        for _ in 0..200 {
            h.run_steps(1);
            if !h.state().is_loading() {
                break;
            }
            std::thread::sleep(std::time::Duration::from_millis(10));
        }
        let msg = h.state().load_message.clone().unwrap_or_default();
        assert!(msg.contains("could not open"), "{msg}");
        assert_eq!(h.state().scene().info().name, "vectors");
        // a good one (generated here) opens and switches to the lighting scene
        let good = dir.join("cube.obj");
        std::fs::write(&good, cgar_render::mesh::Mesh::cube(0.5).to_obj("cube")).unwrap();
        h.state_mut().open_model(good);
        for _ in 0..200 {
            h.run_steps(1);
            if !h.state().is_loading() {
                break;
            }
            std::thread::sleep(std::time::Duration::from_millis(10));
        }
        assert_eq!(
            h.state().scene().info().name,
            "lighting",
            "{:?}",
            h.state().load_message
        );
        assert!(
            h.state()
                .scene_as::<LightingScene>()
                .is_some_and(|s| s.model.as_ref().is_some_and(|m| m.triangles == 12))
        );
        // and the other scenes still work after it
        assert!(h.state_mut().select("cloth"));
        h.run_steps(3);
        assert!(view_spread(&h.render().unwrap()) > 8.0);
    }
}
