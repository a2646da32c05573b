//! The scenes of the app, one per file behind one trait (the `Demo`/`View` split of
//! egui_demo_lib): [`Scene::update`] steps and solves without egui, then [`Scene::panel`]
//! draws the controls and numbers and [`Scene::view`] the picture and its pointer input, so a
//! panel shows this frame's numbers. Settings are plain data embedding the libraries'
//! parameter structs; runtime state (worlds, angles, histories, GPU resources) lives beside
//! them in the scene. A new scene is one file and one line in the `registry!` list, which
//! declares its module and adds it to [`registry`].

use crate::error::AppError;
use serde::Deserialize as _;
use std::any::Any;

use cgar_render::loaders::LoadedMesh;

use crate::gfx::Gfx;

pub mod single_body;

/// The simulation time step per frame: fixed, so runs are reproducible (the shell steps
/// every scene by it).
pub const FRAME_DT: f32 = 1.0 / 60.0;

/// A named setup of a scene (`--preset ID`, `?preset=ID`, a button above the panel).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Preset {
    /// The command-line id: one kebab-case word or an exercise number (`lecture`, `2.1`).
    pub id: &'static str,
    /// The button's text.
    pub label: &'static str,
}

impl Preset {
    /// A preset with its command-line id and button text.
    pub const fn new(id: &'static str, label: &'static str) -> Self {
        Self { id, label }
    }
}

/// Video for a scene, named on the desktop's command line.
#[cfg(not(target_arch = "wasm32"))]
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum VideoInput {
    /// A YUV4MPEG2 file (`--video FILE.y4m`).
    File(String),
    /// A desktop camera by index (`--camera INDEX`, feature `camera`).
    Camera(u32),
}

/// The preset every scene has first: the lecture's own example, with its numbers.
pub const LECTURE: Preset = Preset {
    id: "lecture",
    label: "Lecture example",
};

/// What a scene is, as data: the menu and the command line read it, tests check it. Written
/// `SceneInfo::new(name, title).section(…)`, with `.opens(…)` where the scene takes input.
#[derive(Debug, Clone, Copy)]
pub struct SceneInfo {
    /// The command-line name: one kebab-case word (`--scene NAME`).
    pub name: &'static str,
    /// The menu title, starting with the scene's number: the Skript section it follows.
    pub title: &'static str,
    /// The lecture sections the scene follows, as the panel cites them ("Skript 3.2").
    pub section: &'static str,
    /// What the user can hand the scene. An opened model goes to the current scene when it
    /// opens [`Opens::Models`], else to the first scene in menu order that does; video
    /// (`--video`, `--camera`) goes to the current scene only.
    pub opens: &'static [Opens],
    /// Whether the scene draws with the GPU (without one it shows why instead).
    pub needs_gpu: bool,
    /// The exercises of [`cgar_math::exercises`] that belong to the scene, by id.
    pub exercises: &'static [&'static str],
}

impl SceneInfo {
    /// A scene named `name` (command line) and `title` (menu), citing no section yet and
    /// opening nothing.
    pub const fn new(name: &'static str, title: &'static str) -> Self {
        Self {
            name,
            title,
            section: "",
            opens: &[],
            needs_gpu: false,
            exercises: &[],
        }
    }

    /// Its exercise `id` (`?exercise=ID`, `--exercise ID`), or an error that lists the
    /// scene's exercises.
    pub fn exercise(&self, id: &str) -> Result<&'static str, AppError> {
        self.exercises
            .iter()
            .copied()
            .find(|e| *e == id)
            .ok_or_else(|| {
                AppError::setting(format!(
                    "scene {} has no exercise {id:?}; its exercises are {}",
                    self.name,
                    if self.exercises.is_empty() {
                        "none".to_string()
                    } else {
                        self.exercises.join(", ")
                    }
                ))
            })
    }

    /// The exercises that belong to it (ids of [`cgar_math::exercises::IDS`]).
    pub const fn exercises(self, exercises: &'static [&'static str]) -> Self {
        Self { exercises, ..self }
    }

    /// Drawn with the GPU.
    pub const fn gpu(self) -> Self {
        Self {
            needs_gpu: true,
            ..self
        }
    }

    /// The lecture sections it follows.
    pub const fn section(self, section: &'static str) -> Self {
        Self { section, ..self }
    }

    /// What the user can hand it.
    pub const fn opens(self, opens: &'static [Opens]) -> Self {
        Self { opens, ..self }
    }
}

/// What a preset does to its scene: a plain function (a closure that captures nothing).
pub type PresetFn<S> = fn(&mut S);

/// A scene's description as data, written once in its file: what it is and its presets, each
/// button beside what it does. Every scene implements it; [`SceneMeta`] is its face behind
/// `dyn Scene`.
pub trait SceneData: Sized + 'static {
    /// The scene's name, title, sections and what it opens.
    const INFO: &'static SceneInfo;
    /// The presets in button order, [`LECTURE`] first.
    const PRESETS: &'static [(Preset, PresetFn<Self>)];
    /// The scene's main control, for the app's reaction test (tests only).
    #[cfg(test)]
    const MAIN_CONTROL: MainControl<Self>;
    /// The labels the panel shows after preset `preset` (by id) is pressed, derived by hand
    /// in the comments (`~text`: a label that contains text); `None` for an id the scene has
    /// no case for, which fails the app's preset test (tests only).
    #[cfg(test)]
    fn shows(preset: &str) -> Option<Vec<String>>;
    /// Brings the state in line with the settings a preset wrote (a simulation rebuilt,
    /// histories cleared); runs after every preset and after settings are loaded. Default:
    /// nothing.
    fn after_preset(&mut self) {}
    /// The scene's settings: what File → Save settings writes, and what the app keeps
    /// between runs (its state — a simulation, a camera stream — is rebuilt from them).
    type Settings: serde::Serialize + serde::de::DeserializeOwned;
    /// The settings, to read and to replace (`settings_field!` for a `settings` field).
    fn settings(&mut self) -> &mut Self::Settings;
}

/// [`SceneData`]'s settings of a scene that keeps them in its `settings` field.
macro_rules! settings_field {
    ($t:ty) => {
        type Settings = $t;
        fn settings(&mut self) -> &mut $t {
            &mut self.settings
        }
    };
}
pub(crate) use settings_field;

/// Why a scene's settings were not taken (serde's sentence; [`crate::settings`] finds the
/// field it is about).
pub type SettingsFieldError = serde_json::Error;

/// [`SceneData`] as the app calls it on a `dyn Scene` (given to every scene by it).
pub trait SceneMeta {
    /// The scene's name, title, sections and what it opens.
    fn info(&self) -> &'static SceneInfo;
    /// The presets in button order.
    fn presets(&self) -> Vec<Preset>;
    /// Sets the scene up as preset `id` says; false (and nothing changed) when the scene has
    /// no such preset.
    fn load_preset(&mut self, id: &str) -> bool;
    /// The settings as JSON.
    fn settings_json(&mut self) -> serde_json::Value;
    /// Whether `value` would be taken by [`Self::restore_settings`] (nothing changes).
    fn check_settings(&self, value: &serde_json::Value) -> Result<(), SettingsFieldError>;
    /// Takes the settings in `value` and rebuilds the state from them; on an error nothing
    /// changes.
    fn restore_settings(&mut self, value: &serde_json::Value) -> Result<(), SettingsFieldError>;
}

impl<S: SceneData> SceneMeta for S {
    fn info(&self) -> &'static SceneInfo {
        S::INFO
    }

    fn presets(&self) -> Vec<Preset> {
        S::PRESETS.iter().map(|(p, _)| *p).collect()
    }

    fn settings_json(&mut self) -> serde_json::Value {
        // plain data (numbers, strings, enums): serde_json's to_value cannot fail on it
        serde_json::to_value(&*self.settings()).unwrap_or(serde_json::Value::Null)
    }

    fn check_settings(&self, value: &serde_json::Value) -> Result<(), SettingsFieldError> {
        S::Settings::deserialize(value).map(drop)
    }

    fn restore_settings(&mut self, value: &serde_json::Value) -> Result<(), SettingsFieldError> {
        let settings = S::Settings::deserialize(value)?;
        *self.settings() = settings;
        self.after_preset();
        Ok(())
    }

    fn load_preset(&mut self, id: &str) -> bool {
        let Some((_, apply)) = S::PRESETS.iter().find(|(p, _)| p.id == id) else {
            return false;
        };
        apply(self);
        self.after_preset();
        true
    }
}

/// What a scene's tests check, kept in its file (tests only): the presets' numbers
/// ([`SceneData::shows`]) and the main control ([`SceneData::MAIN_CONTROL`]); the
/// registry collects them, so a scene without them does not compile.
#[cfg(test)]
#[derive(Clone, Copy)]
pub struct SceneTests {
    /// The scene's name.
    pub name: &'static str,
    /// What each preset shows ([`SceneData::shows`]).
    pub shows: fn(&str) -> Option<Vec<String>>,
    /// The main control and its check.
    pub main_control: MainControl<dyn Scene>,
}

/// A scene's main control for the app's reaction test (tests only): setting it must reach
/// the scene's state, redraw the view, and (where derived by hand) show a number.
#[cfg(test)]
pub struct MainControl<S: ?Sized> {
    /// The control's label (a slider's, or a checkbox's).
    pub label: &'static str,
    /// The value a slider is set to; `None` clicks the control.
    pub value: Option<f64>,
    /// Whether the scene's state shows the change (false before it).
    pub changed: fn(&S) -> bool,
    /// The label the panel then shows, derived by hand; `None` when the view's change is the
    /// check.
    pub shows: Option<fn() -> String>,
}

#[cfg(test)]
impl<S: ?Sized> Clone for MainControl<S> {
    fn clone(&self) -> Self {
        *self
    }
}

#[cfg(test)]
impl<S: ?Sized> Copy for MainControl<S> {}

#[cfg(test)]
impl<S: ?Sized> MainControl<S> {
    /// A slider set to `value`.
    pub const fn slider(label: &'static str, value: f64, changed: fn(&S) -> bool) -> Self {
        Self {
            label,
            value: Some(value),
            changed,
            shows: None,
        }
    }

    /// A checkbox or button, clicked.
    pub const fn click(label: &'static str, changed: fn(&S) -> bool) -> Self {
        Self {
            label,
            value: None,
            changed,
            shows: None,
        }
    }

    /// The label the panel then shows.
    pub const fn showing(self, shows: fn() -> String) -> Self {
        Self {
            shows: Some(shows),
            ..self
        }
    }
}

/// What a scene takes from outside: [`Scene::open_model`] or `Scene::open_video`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Opens {
    /// Models from a file (OBJ, glTF), the File menu or a drop.
    Models,
    /// A video file or a camera (desktop).
    Video,
}

#[cfg(test)]
impl SceneInfo {
    /// The scene's number: the title's first word (`3.2` of "3.2 Camera pipeline").
    pub fn number(&self) -> &'static str {
        self.title.split(' ').next().unwrap_or("")
    }
}

/// One live scene of the lecture (its description and presets: [`SceneData`]).
pub trait Scene: Any + SceneMeta {
    /// Whether the scene moves by itself (the app then repaints continuously).
    fn animated(&self) -> bool {
        false
    }
    /// Advances the scene by one frame of `dt` seconds: steps simulations, solves, creates GPU
    /// resources on `gfx` when it has them. No egui here.
    fn update(&mut self, gfx: Option<&Gfx>, dt: f32) {
        let _ = (gfx, dt);
    }
    /// The right-hand panel: parameters and the numbers behind the picture.
    fn panel(&mut self, ui: &mut egui::Ui);
    /// The central view: the picture and what the pointer does to it.
    fn view(&mut self, ui: &mut egui::Ui, gfx: Option<&Gfx>);
    /// Takes a model opened by the user; scenes that show models return `Some`.
    fn open_model(
        &mut self,
        gfx: &Gfx,
        name: &str,
        meshes: &[LoadedMesh],
    ) -> Option<Result<(), AppError>> {
        let _ = (gfx, name, meshes);
        None
    }
    /// Forgets an opened model.
    fn close_model(&mut self) {}
    /// Reads the scene's own options from `get` (the web page's URL parameters, `&key=value`):
    /// an unknown key is not the scene's and is ignored, a bad value is an error naming it.
    fn configure(&mut self, get: &dyn Fn(&str) -> Option<String>) -> Result<(), AppError> {
        let _ = get;
        Ok(())
    }
    /// Plays a video file (`--video FILE.y4m`) or a desktop camera (`--camera INDEX`);
    /// scenes that take video return `Some`.
    #[cfg(not(target_arch = "wasm32"))]
    fn open_video(&mut self, input: &VideoInput) -> Option<Result<(), AppError>> {
        let _ = input;
        None
    }
}

/// Declares each scene's module and lists the scenes in menu order: a new scene is its file
/// and one line here.
macro_rules! registry {
    ($($module:ident :: $scene:ident),* $(,)?) => {
        $(pub mod $module;)*

        /// Every scene, in menu order: the one place a scene is listed.
        pub fn registry() -> Vec<Box<dyn Scene>> {
            vec![$(Box::new($module::$scene::default())),*]
        }

        /// Every scene's test expectations, in menu order (each file's `shows` and
        /// `MAIN_CONTROL`).
        #[cfg(test)]
        pub fn scene_tests() -> Vec<SceneTests> {
            vec![$({
                const C: MainControl<$module::$scene> =
                    <$module::$scene as SceneData>::MAIN_CONTROL;
                SceneTests {
                    name: <$module::$scene as SceneData>::INFO.name,
                    shows: <$module::$scene as SceneData>::shows,
                    main_control: MainControl {
                        label: C.label,
                        value: C.value,
                        changed: |scene| downcast::<$module::$scene>(scene).is_some_and(C.changed),
                        shows: C.shows,
                    },
                }
            }),*]
        }
    };
}

registry! {
    vectors::VectorsScene,
    matrices::MatricesScene,
    coordinates::CoordinatesScene,
    camera::CameraScene,
    tracking::TrackingScene,
    live_ar::LiveArScene,
    curves::CurvesScene,
    lighting::LightingScene,
    skinning::SkinningScene,
    ik::IkScene,
    lines::LinesScene,
    particles::ParticlesScene,
    cloth::ClothScene,
    rigid::RigidScene,
    deformables::DeformablesScene,
}

/// A scene as its concrete type (for tests).
#[cfg(test)]
pub fn downcast<T: Scene>(scene: &dyn Scene) -> Option<&T> {
    (scene as &dyn Any).downcast_ref::<T>()
}

/// A scene's state that is made on first use and then kept: its GPU resources (meshes and
/// textures on the device: lighting, camera), a model it loads (skinning's CesiumMan) or a
/// simulation built from its settings with the view's resources (particles, cloth,
/// deformables). Making it can fail (no GPU, a bad file, parameters the library refuses); the
/// failure is kept with its message, shown in the view and not retried every frame, until the
/// scene resets it to `Untried`.
#[derive(Default)]
pub enum Lazy<T> {
    /// Not tried yet.
    #[default]
    Untried,
    /// Made.
    Ready(T),
    /// Could not be made; the error is shown.
    Failed(AppError),
}

impl<T> Lazy<T> {
    /// Makes the value on first call ([`AppError::Pending`]: not yet, tried again next call).
    pub fn get_or_init(
        &mut self,
        f: impl FnOnce() -> Result<T, AppError>,
    ) -> Result<&mut T, AppError> {
        if matches!(self, Lazy::Untried) {
            *self = match f() {
                Ok(v) => Lazy::Ready(v),
                Err(e @ AppError::Pending(_)) => return Err(e),
                Err(e) => Lazy::Failed(e),
            };
        }
        match self {
            Lazy::Ready(v) => Ok(v),
            Lazy::Failed(e) => Err(e.clone()),
            Lazy::Untried => Err(AppError::setting("not initialised")),
        }
    }

    /// The value, if made.
    pub fn get(&self) -> Option<&T> {
        match self {
            Lazy::Ready(v) => Some(v),
            _ => None,
        }
    }

    /// The value, if made.
    pub fn get_mut(&mut self) -> Option<&mut T> {
        match self {
            Lazy::Ready(v) => Some(v),
            _ => None,
        }
    }

    /// Why it could not be made, if it failed.
    pub fn error(&self) -> Option<&AppError> {
        match self {
            Lazy::Failed(e) => Some(e),
            _ => None,
        }
    }
}

/// Shows `e` in red.
pub fn error_label(ui: &mut egui::Ui, e: impl std::fmt::Display) {
    ui.colored_label(egui::Color32::LIGHT_RED, e.to_string());
}

/// The lecture's section and the preset buttons, above every panel; true when a preset was
/// loaded.
pub fn preset_bar(ui: &mut egui::Ui, scene: &mut dyn Scene) -> Option<&'static str> {
    ui.label(egui::RichText::new(scene.info().section).weak());
    let mut loaded = None;
    ui.horizontal_wrapped(|ui| {
        for p in scene.presets() {
            let tip = format!(
                "loads this example's values into the scene (also `--preset {id}`, `&preset={id}`)",
                id = p.id
            );
            if ui.button(p.label).on_hover_text(tip).clicked() && scene.load_preset(p.id) {
                loaded = Some(p.id);
            }
        }
    });
    ui.separator();
    loaded
}

/// One row of a preset's comparison: what cgar computes, what the lecture prints (when its
/// text still prints a value) and the decision of `cgar_math::lecture_notes` that differs.
#[derive(Debug, Clone, PartialEq)]
pub struct Check {
    /// The quantity.
    pub quantity: &'static str,
    /// cgar's value, formatted.
    pub cgar: String,
    /// The value the lecture prints, if it prints one.
    pub lecture: Option<&'static str>,
    /// The note that decides where the two differ (`"NOTES 11"`).
    pub note: Option<&'static str>,
}

impl Check {
    /// A row with cgar's value only (the lecture leaves the result to the reader).
    pub fn new(quantity: &'static str, cgar: impl Into<String>) -> Self {
        Self {
            quantity,
            cgar: cgar.into(),
            lecture: None,
            note: None,
        }
    }

    /// The value the lecture prints and the note deciding between them.
    pub fn printed(mut self, lecture: &'static str, note: &'static str) -> Self {
        self.lecture = Some(lecture);
        self.note = Some(note);
        self
    }
}

/// The comparison table of a preset: quantity, cgar, lecture, note. Each value is its own
/// label (`"quantity = value"`), so tests read them through AccessKit.
pub fn checks_ui(ui: &mut egui::Ui, title: &str, rows: &[Check]) {
    ui.label(egui::RichText::new(title).strong());
    for r in rows {
        ui.monospace(format!("{} = {}", r.quantity, r.cgar));
        if let Some(printed) = r.lecture {
            let note = r.note.unwrap_or("");
            ui.label(
                egui::RichText::new(format!("  lecture prints {printed} ({note})"))
                    .small()
                    .weak(),
            );
        }
    }
}

/// Formats a 2-vector for the number tables.
pub fn fmt2(v: impl Into<glam::DVec2>) -> String {
    let v = v.into();
    format!("({:.3}, {:.3})", clean(v.x), clean(v.y))
}

/// A matrix as rows, `[[a, b], [c, d]]`, 3 decimals (any size: fixed arrays or `Vec`s).
pub fn fmt_rows<R: AsRef<[f64]>>(rows: impl IntoIterator<Item = R>) -> String {
    let inner: Vec<String> = rows
        .into_iter()
        .map(|r| {
            let c: Vec<String> = r
                .as_ref()
                .iter()
                .map(|x| format!("{:.3}", clean(*x)))
                .collect();
            format!("[{}]", c.join(", "))
        })
        .collect();
    format!("[{}]", inner.join(", "))
}

/// A vector of any length, `(x, y, …)`, 3 decimals.
pub fn fmt_vector(v: &[f64]) -> String {
    let c: Vec<String> = v.iter().map(|x| format!("{:.3}", clean(*x))).collect();
    format!("({})", c.join(", "))
}

/// −0.000 reads as 0.000.
pub fn clean(x: f64) -> f64 {
    if x.abs() < 5e-4 { 0.0 } else { x }
}

/// A matrix shown as a monospace block, one label per row.
pub fn matrix_ui<const N: usize, const M: usize>(
    ui: &mut egui::Ui,
    name: &str,
    rows: [[f64; M]; N],
) {
    ui.label(egui::RichText::new(name).strong());
    for r in rows {
        let c: Vec<String> = r.iter().map(|x| format!("{:8.3}", clean(*x))).collect();
        ui.monospace(c.join(" "));
    }
}

/// A labelled 2-vector of drag values (f64).
pub fn dvec2_row(ui: &mut egui::Ui, label: &str, v: &mut glam::DVec2) {
    values_row(ui, label, [&mut v.x, &mut v.y], 0.05);
}

/// Pause and single step for a simulated scene: `pause` stops time, `Step` advances one frame.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Clock {
    /// Time stands still.
    pub paused: bool,
    /// One frame to take while paused (the Step button).
    step_once: bool,
}

impl Clock {
    /// The pause checkbox and the Step button.
    pub fn ui(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            ui.checkbox(&mut self.paused, "pause")
                .on_hover_text("stops the simulation's time; Step then advances one frame");
            if ui
                .add_enabled(self.paused, egui::Button::new("Step"))
                .on_hover_text("advance one frame while paused")
                .clicked()
            {
                self.step_once = true;
            }
        });
    }

    /// Whether this frame advances the simulation (taking a pending step).
    pub fn tick(&mut self) -> bool {
        !self.paused || std::mem::take(&mut self.step_once)
    }

    /// Whether frames must keep coming: running, or a step pending.
    pub fn running(&self) -> bool {
        !self.paused || self.step_once
    }

    /// What the Step button does, for tests without a UI.
    #[cfg(test)]
    pub fn step_for_test(&mut self) {
        self.step_once = true;
    }
}

/// What each time integrator is, for its radio button's hover text (Skript 8.1.2).
pub fn integrator_tip(i: cgar_sim::integrator::Integrator) -> &'static str {
    use cgar_sim::integrator::Integrator as I;
    match i {
        I::ExplicitEuler => "x and v advanced from the old values: 1st order, gains energy",
        I::SymplecticEuler => "v first, then x with the new v: 1st order, energy stays bounded",
        I::VelocityVerlet => "velocity Verlet: 2nd order and symplectic",
        I::Rk4 => "classical Runge–Kutta: 4th order (global error ∝ Δt⁴)",
    }
}

/// A slider's hover text: what it sets (with its unit), then its range.
pub fn range_tip<N: std::fmt::Display>(what: &str, range: std::ops::RangeInclusive<N>) -> String {
    format!("{what}\nrange {} to {}", range.start(), range.end())
}

/// A labelled row of drag values, moving `speed` per point dragged, shown to 3 decimals.
pub fn values_row<'a, T: egui::emath::Numeric>(
    ui: &mut egui::Ui,
    label: &str,
    values: impl IntoIterator<Item = &'a mut T>,
    speed: f64,
) {
    ui.horizontal(|ui| {
        let l = ui.label(label).id;
        for c in values {
            ui.add(egui::DragValue::new(c).speed(speed).max_decimals(3))
                .labelled_by(l)
                .on_hover_text(format!("{label}: drag sideways or click to type"));
        }
    });
}

/// A labelled 3-vector of drag values; true when changed.
pub fn vec3_row(ui: &mut egui::Ui, label: &str, v: &mut glam::Vec3, speed: f32) -> bool {
    ui.horizontal(|ui| {
        let l = ui.label(label).id;
        let mut changed = false;
        for c in [&mut v.x, &mut v.y, &mut v.z] {
            changed |= ui
                .add(egui::DragValue::new(c).speed(speed).max_decimals(3))
                .labelled_by(l)
                .on_hover_text(format!("{label} (x, y, z): drag sideways or click to type"))
                .changed();
        }
        changed
    })
    .inner
}

/// Formats a 3-vector for the number tables (−0.000 reads as 0.000).
pub fn fmt3(v: impl Into<glam::DVec3>) -> String {
    let v = v.into();
    format!("({:.3}, {:.3}, {:.3})", clean(v.x), clean(v.y), clean(v.z))
}

/// Maps a canvas: world units (y up) to screen points (y down), centred in `rect`.
#[derive(Debug, Clone, Copy)]
pub struct Canvas {
    /// The screen rectangle.
    pub rect: egui::Rect,
    /// Screen points per world unit.
    pub scale: f32,
    /// World point at the rectangle's centre.
    pub center: glam::Vec2,
}

impl Canvas {
    /// Takes the rest of `ui` as a canvas of `scale` points per world unit centred on
    /// `center`, sensing `sense`, and draws its grid.
    pub fn allocate(
        ui: &mut egui::Ui,
        scale: f32,
        center: glam::Vec2,
        sense: egui::Sense,
    ) -> (egui::Response, egui::Painter, Self) {
        let (response, painter) = ui.allocate_painter(ui.available_size(), sense);
        let canvas = Self {
            rect: response.rect,
            scale,
            center,
        };
        canvas.grid(&painter);
        (response, painter, canvas)
    }

    /// World → screen.
    pub fn to_screen(self, p: glam::Vec2) -> egui::Pos2 {
        let c = self.rect.center();
        egui::pos2(
            c.x + (p.x - self.center.x) * self.scale,
            c.y - (p.y - self.center.y) * self.scale,
        )
    }

    /// Screen → world.
    pub fn to_world(self, p: egui::Pos2) -> glam::Vec2 {
        let c = self.rect.center();
        glam::Vec2::new(
            (p.x - c.x) / self.scale + self.center.x,
            -(p.y - c.y) / self.scale + self.center.y,
        )
    }

    /// Draws a light grid with unit spacing and the axes.
    pub fn grid(self, painter: &egui::Painter) {
        let grey = egui::Stroke::new(1.0, egui::Color32::from_gray(50));
        let axis = egui::Stroke::new(1.5, egui::Color32::from_gray(110));
        let lo = self.to_world(self.rect.left_bottom());
        let hi = self.to_world(self.rect.right_top());
        for x in (lo.x.floor() as i32)..=(hi.x.ceil() as i32) {
            let s = if x == 0 { axis } else { grey };
            painter.line_segment(
                [
                    self.to_screen(glam::Vec2::new(x as f32, lo.y)),
                    self.to_screen(glam::Vec2::new(x as f32, hi.y)),
                ],
                s,
            );
        }
        for y in (lo.y.floor() as i32)..=(hi.y.ceil() as i32) {
            let s = if y == 0 { axis } else { grey };
            painter.line_segment(
                [
                    self.to_screen(glam::Vec2::new(lo.x, y as f32)),
                    self.to_screen(glam::Vec2::new(hi.x, y as f32)),
                ],
                s,
            );
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_are_unique_single_kebab_case_words() {
        let scenes = registry();
        let mut names: Vec<&str> = scenes.iter().map(|s| s.info().name).collect();
        for n in &names {
            assert!(n.chars().all(|c| c.is_ascii_lowercase() || c == '-'), "{n}");
        }
        names.sort_unstable();
        names.dedup();
        assert_eq!(names.len(), scenes.len(), "a name is used twice");
    }

    /// How each scene file starts its description (`.ci/run` counts the files by it too).
    const INFO_AT: &str = "    const INFO: &'static SceneInfo =";

    /// The scene files as written: (file, its first doc line, the title in its `INFO`).
    fn scene_files() -> Vec<(String, String, String)> {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("src/scenes");
        let mut files = Vec::new();
        for entry in std::fs::read_dir(&dir).expect("src/scenes") {
            let path = entry.expect("entry").path();
            if path.file_name().is_some_and(|n| n == "mod.rs") {
                continue; // this file: the trait and the registry
            }
            let path = if path.is_dir() {
                path.join("mod.rs")
            } else {
                path
            };
            let text = std::fs::read_to_string(&path).unwrap_or_default();
            let Some(at) = text.find(INFO_AT) else {
                continue;
            };
            // … = &SceneInfo::new("name", "title")
            let title = text[at + INFO_AT.len()..]
                .trim_start()
                .strip_prefix("&SceneInfo::new(")
                .unwrap_or_default()
                .split('"')
                .nth(3)
                .unwrap_or_default()
                .to_string();
            let first = text.lines().next().unwrap_or("").to_string();
            files.push((path.display().to_string(), first, title));
        }
        files
    }

    /// Every file that declares a scene is in the registry (a scene file without its registry
    /// line fails here), and each scene is numbered once: its title's number is the Skript
    /// section it cites first and the number its file's doc comment gives.
    #[test]
    fn every_scene_file_is_registered_and_numbered_by_its_section() {
        let scenes = registry();
        let files = scene_files();
        assert_eq!(
            files.len(),
            scenes.len(),
            "scene files {:?} against the registry's {} scenes",
            files.iter().map(|f| &f.0).collect::<Vec<_>>(),
            scenes.len()
        );
        for (file, first, title) in &files {
            let scene = scenes
                .iter()
                .find(|s| s.info().title == title)
                .unwrap_or_else(|| panic!("{file}: the title {title:?} is not registered"));
            let info = scene.info();
            let number = info.number();
            assert!(
                number.split('.').all(|d| d.parse::<u32>().is_ok()),
                "{file}: the title {title:?} does not start with a section number"
            );
            let cited = info.section.trim_start_matches("Skript ");
            assert!(
                cited.starts_with(number)
                    && !cited[number.len()..].starts_with(|c: char| c.is_ascii_digit()),
                "{}: number {number} but it cites {:?} first",
                info.name,
                info.section
            );
            assert!(
                first.starts_with(&format!("//! Scene {number}:"))
                    || first.starts_with(&format!("//! Scene {number} ")),
                "{file}: its doc comment says {first:?}, its title {title:?}"
            );
        }
    }

    #[test]
    fn every_scene_has_the_lecture_preset_first_and_cites_its_section() {
        for mut scene in registry() {
            let name = scene.info().name;
            assert!(scene.info().section.starts_with("Skript "), "{name}");
            let presets = scene.presets();
            assert_eq!(presets.first(), Some(&LECTURE), "{name}");
            let mut ids: Vec<&str> = presets.iter().map(|p| p.id).collect();
            ids.sort_unstable();
            ids.dedup();
            assert_eq!(ids.len(), presets.len(), "{name}: a preset id twice");
            for p in &presets {
                assert!(
                    scene.load_preset(p.id),
                    "{name}: preset {} did not load",
                    p.id
                );
            }
            assert!(!scene.load_preset("no-such-preset"), "{name}");
        }
    }

    /// Every exercise of the script belongs to exactly one scene, and every id a scene names
    /// is an exercise.
    #[test]
    fn every_exercise_belongs_to_one_scene() {
        let mut seen: Vec<&str> = registry()
            .iter()
            .flat_map(|s| s.info().exercises.iter().copied())
            .collect();
        seen.sort_unstable();
        let mut all = cgar_math::exercises::IDS.to_vec();
        all.sort_unstable();
        assert_eq!(seen, all);
    }

    #[test]
    fn matrices_format_by_rows_without_negative_zero() {
        assert_eq!(
            fmt_rows([[1.0, -0.00001], [2.5, -3.0]]),
            "[[1.000, 0.000], [2.500, -3.000]]"
        );
    }

    #[test]
    fn canvas_round_trip() {
        let c = Canvas {
            rect: egui::Rect::from_min_size(egui::pos2(10.0, 20.0), egui::vec2(400.0, 300.0)),
            scale: 50.0,
            center: glam::Vec2::new(1.0, -1.0),
        };
        let p = glam::Vec2::new(2.5, 0.5);
        assert!((c.to_world(c.to_screen(p)) - p).length() < 1e-5);
        assert!(
            c.to_screen(glam::Vec2::new(1.0, 0.0)).y < c.to_screen(glam::Vec2::new(1.0, -1.0)).y,
            "world y up"
        );
    }
}
