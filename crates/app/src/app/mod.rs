//! The main window: tools and step controls on top, parameters on the left, the event log and
//! statistics on the right, the canvas in the middle, the explanation of the current step at
//! the bottom.
//!
//! `RefineryApp` holds the document, the timeline and the view; each part of the window is
//! its own file: `toolbar` (menus, tools, step controls, the status line, Share),
//! `params_panel`, `side_panel` (log, statistics), `debugger_panel`, `lessons_panel`,
//! `canvas_input` (the canvas and the tools' input), `playback` (shortcuts, play, run in
//! slices) and `bridge` (commands from the page, events, the state export).

mod bridge;
mod canvas_input;
mod debugger_panel;
mod exercise_panel;
mod fonts;
mod layout;
mod lessons_panel;
mod log_panel;
mod open;
mod params_panel;
mod park;
mod playback;
mod saving;
mod share_window;
mod side_panel;
mod stats_panel;
mod still_frames;
mod toolbar;

use debugger_panel::DebuggerPanel;
use lessons_panel::LessonsPanel;
use log_panel::LogPanel;
use params_panel::ParamsPanel;
use saving::{encode, save_checked, too_large_for_local, STORAGE_KEY, STORED_KEY};
use side_panel::SideTab;

use crate::canvas::{
    colors, event_shapes, grid_shapes, grid_spacing, overlay_shapes, snap, Highlight, MeshCache,
    Overlays, Shading, View,
};
pub use crate::doc::Document;
use crate::doc::{self, History, Selection};
use crate::embed::{EmbedConfig, Settings};
use crate::export::{self, Command, Shared, StateSnapshot, ViewSnapshot};
use crate::stats::{self, Stats};
use canvas_input::Inspected;
pub use canvas_input::Tool;
use egui::{Color32, Key, Modifiers, Pos2, Rect, RichText, Sense, Stroke};
pub use layout::{Drawer, Layout};
pub use park::{document_of, latest_resume, Resume};
use refinery_engine::lfs::LocalFeatureSize;
use refinery_engine::{
    Encroachment, InteriorBound, Point, Pslg, QueueOrder, RadiusRule, Refiner, TerminatorOptions,
    Timeline, VertexId,
};
use std::collections::BTreeMap;
use std::sync::Arc;

/// The status line before the first step.
const CDT_SENTENCE: &str = "The constrained Delaunay triangulation of the input. Press Step.";

/// Records the rectangle of the named control (for the state export).
/// The screen rectangles of named widgets (exported for tests that click by name).
type Widgets = BTreeMap<String, [f32; 4]>;

/// What a panel may use of the app besides its own state: the player (every step, seek and
/// run goes through it), the named widgets' rectangles and the message line.
struct PanelCx<'a> {
    player: &'a mut crate::player::Player,
    widgets: &'a mut Widgets,
    message: &'a mut Option<String>,
}

fn put_rect(widgets: &mut Widgets, name: &str, r: &egui::Response) {
    let rc = r.rect;
    widgets.insert(
        name.to_string(),
        [rc.min.x, rc.min.y, rc.width(), rc.height()],
    );
}

/// The app.
pub struct RefineryApp {
    /// egui's input time of the current frame (exported for tests).
    time: f64,
    /// The panels, each with its own state.
    log: LogPanel,
    params_panel: ParamsPanel,
    debugger: DebuggerPanel,
    lessons: LessonsPanel,
    /// The timeline and the motion along it.
    player: crate::player::Player,
    /// What the input error (if any) names: drawn in red.
    culprit: refinery_engine::pslg::Culprit,
    /// The page's canvas (web): its backing store is kept at the device's resolution.
    #[cfg(target_arch = "wasm32")]
    pub(crate) canvas_element: Option<web_sys::HtmlCanvasElement>,
    pub doc: Document,
    history: History,
    view: View,
    fitted: bool,
    /// The canvas rectangle the view was last fitted to, and whether the user has panned or
    /// zoomed since (then a new canvas size keeps the view).
    fit_rect: Option<Rect>,
    view_moved: bool,
    /// The view a parked widget had, for its first fit (park.rs).
    resume_view: Option<View>,
    cache: MeshCache,
    /// The mesh in GPU buffers, for large meshes ([`crate::canvas::GpuMesh`]).
    gpu: crate::canvas::GpuMesh,
    /// eframe draws with glow (a paint callback can run).
    has_gl: bool,
    /// The panels' picture during a pan or zoom, the frames drawn with it, whether the last
    /// frame's canvas moved the view, and the pictures copied in this gesture
    /// (still_frames.rs).
    still: crate::canvas::PanelStill,
    still_frames: u64,
    still_last: bool,
    still_why: &'static str,
    /// Input held back a frame: a press on the panels right after a held frame (still_frames.rs).
    deferred: Vec<egui::Event>,
    /// Commands taken from the page so far (any may change what the panels show).
    commands_seen: u64,
    view_gesture: bool,
    captures: u32,
    /// Where the mesh was drawn in the last frame: `gpu` or `mesh` (exported).
    draw_path: &'static str,
    /// CPU time of the previous frame (eframe's measure: update, tessellation, painting).
    frame_cpu_ms: Option<f64>,
    /// The saved drawing is being read back from IndexedDB: nothing is saved meanwhile.
    restoring: bool,
    /// The number of the last save sent to IndexedDB and not confirmed yet, and its count.
    pending_save: Option<u64>,
    save_count: u64,
    /// A drawing opened or dropped that goes to IndexedDB: shown once it is stored (the
    /// save's id, the document, the message to show then).
    pending_import: Option<(u64, Document, String)>,
    version: u64,
    frames: u64,
    panic_requested: bool,
    /// Statistics, vertex count and lfs of what is shown, by (document version, step).
    derived: crate::derived::Derived,
    // Drawing.
    tool: Tool,
    drawing: Vec<Point>,
    selection: Option<Selection>,
    dragging: Option<usize>,
    snap_to_grid: bool,
    overlays: Overlays,
    shading: Shading,
    // Stepping.
    step_n: u32,
    // Panels.
    side: SideTab,
    message: Option<String>,
    /// The document changed and must be saved (before the next refinement run).
    dirty: bool,
    widgets: Widgets,
    highlight: Highlight,
    canvas_rect: Rect,
    pointer_world: Option<Point>,
    /// What this instance shares with its page (snapshot, commands, events).
    shared: Arc<Shared>,
    /// Embed / link settings: which panels, editable, persistence.
    settings: Settings,
    /// The example the document came from, while unedited (for Share).
    example: Option<String>,
    /// The page's URL (for Share links).
    base_url: String,
    /// The Share window, while open (share_window.rs).
    share: Option<share_window::ShareWindow>,
    /// Events already handed to subscribers (the timeline position).
    reported: u64,
    inspected: Option<Inspected>,
    /// The arrangement for the window's size, and the drawer open over the canvas.
    layout: Layout,
    drawer: Option<Drawer>,
    /// A touch screen (the page's coarse pointer, or a touch seen): larger buttons.
    touch: bool,
    touch_styled: bool,
    /// How long the last slice of a run took (seconds; the rest of the frame is the rest).
    last_slice: f64,
    /// What the frame of the last mesh rebuild during a run cost beyond the engine's slice
    /// (seconds; 0 when not running), and whether the next frame is to measure it.
    redraw_cost: f64,
    redraw_measure: bool,
    /// When the current run to the end (or play) began; `None` when still.
    run_since: Option<web_time::Instant>,
    /// The user moved the view during this run: its first seconds' rule (the mesh drawn as
    /// before the run) no longer holds.
    run_view_moved: bool,
    /// Why the last save failed (shown until a save succeeds).
    save_error: Option<String>,
    /// The canvas is being recorded as WebM (File > Record WebM).
    recording: bool,
    /// The vertex count last exported (kept while a run to the end is in progress).
    running_vertices: usize,
    /// The sentence last put in the `aria-live` region, and that region (web).
    announced: String,
    #[cfg(target_arch = "wasm32")]
    pub(crate) live_element: Option<web_sys::Element>,
    /// Holes by nesting (`holes=auto`): a point in each face nesting decides is a hole, for
    /// the canvas's marks (computed in `rebuild`).
    nesting_holes: Vec<Point>,
    /// The flattening tolerance for drawings (a fraction of their diagonal; File menu).
    import_tolerance: f64,
    /// The text being typed into the tolerance's field.
    tolerance_text: Option<String>,
    /// The last drawing imported, kept in memory: imported again when the tolerance changes
    /// (while the drawing is unedited), its names of markers and attributes for `.msh`.
    imported: Option<open::ImportedDrawing>,
    /// File menu: the exports are second-order (Triangle's `-o2`).
    export_o2: bool,
}

impl RefineryApp {
    /// Starts with the saved document, if any, else the sample.
    pub fn new(cc: &eframe::CreationContext<'_>) -> Self {
        Self::new_embedded(cc, Arc::new(Shared::default()), None).unwrap_or_else(|(app, _)| *app)
    }

    /// Starts an instance with its own shared state and, for embeds and links, options.
    /// Invalid options give the app anyway (with the default document) and the error.
    #[allow(clippy::result_large_err)]
    pub fn new_embedded(
        cc: &eframe::CreationContext<'_>,
        shared: Arc<Shared>,
        config: Option<EmbedConfig>,
    ) -> Result<Self, (Box<Self>, String)> {
        let _ = shared.ctx.set(cc.egui_ctx.clone());
        cc.egui_ctx.set_fonts(fonts::fonts());
        // The full app persists; an embed or a link only if its options say so.
        let settings = match &config {
            None => Ok(Settings::default()),
            Some(c) => c.settings(&Document::default().params),
        };
        let persist = settings.as_ref().map(|s| s.persist).unwrap_or(false);
        let saved = if persist {
            cc.storage.and_then(|s| {
                eframe::get_value::<doc::Stored>(s, STORED_KEY)
                    .and_then(|st| st.unpack().ok())
                    .or_else(|| eframe::get_value::<Document>(s, STORAGE_KEY))
            })
        } else {
            None
        };
        // A drawing too large for localStorage is in IndexedDB; localStorage names it.
        let in_database = persist
            && cc.storage.is_some_and(|s| {
                s.get_string(STORED_KEY)
                    .is_some_and(|t| t.starts_with(crate::store::MARKER))
            });
        let mut app = Self::with_document(saved.unwrap_or_default());
        if persist {
            if let Some(l) = cc.storage.and_then(|s| {
                eframe::get_value::<crate::authoring::LessonDraft>(s, share_window::LESSON_KEY)
            }) {
                app.lessons.saved = Some(l.clone());
                app.lessons.draft = l;
            }
        }
        app.shared = shared;
        app.has_gl = cc.gl.is_some();
        if in_database {
            app.restoring = true;
            let shared = app.shared.clone();
            crate::store::get(move |r| shared.store_done(r));
        }
        match settings {
            Ok(s) if config.is_none() => {
                app.settings = s; // the full app: the saved document as it is
                Ok(app)
            }
            Ok(s) => {
                app.apply_settings(s, config.as_ref());
                if let Some(r) = park::take_resume(&app.shared) {
                    app.resume(r);
                }
                Ok(app)
            }
            Err(e) => {
                app.settings.persist = false;
                Err((Box::new(app), e))
            }
        }
    }

    /// Applies validated options: document, panels, first step, autoplay.
    pub fn apply_settings(&mut self, s: Settings, config: Option<&EmbedConfig>) {
        if s.exercise != self.settings.exercise {
            self.player.exercise = s
                .exercise
                .as_ref()
                .map(|(kinds, max)| crate::exercise::Exercise::new(kinds.clone(), *max));
        }
        let mut doc = self.doc.clone();
        if let Some(p) = s.pslg.clone() {
            doc.pslg = p;
            self.fitted = false;
        }
        doc.params = s.params.clone();
        if doc != self.doc {
            self.doc = doc;
            self.rebuild();
        }
        self.example = config.and_then(|c| c.example.clone());
        if s.step > 0 {
            // The first step the options name (a lesson's start) is where the exercise
            // begins: no questions on the way there.
            let exercise = self.player.exercise.take();
            self.player.seek(s.step);
            self.player.exercise = exercise;
        }
        self.player.play(s.autoplay);
        self.player.speed = s.speed;
        if !s.editable {
            self.tool = Tool::Select;
        }
        if let Some(tab) = s.side_tab {
            self.side = match tab {
                "stats" => SideTab::Stats,
                "legend" => SideTab::Legend,
                "debugger" => SideTab::Debugger,
                _ => SideTab::Log,
            };
        }
        if let Some(v) = s.view {
            self.apply_view(v.overlays, v.shading);
        }
        self.settings = s;
    }

    /// This instance's shared state.
    pub fn shared(&self) -> &Arc<Shared> {
        &self.shared
    }

    pub fn with_document(doc: Document) -> Self {
        let mut app = RefineryApp {
            time: 0.0,
            log: LogPanel::default(),
            params_panel: ParamsPanel::default(),
            debugger: DebuggerPanel::default(),
            lessons: LessonsPanel::default(),
            player: Default::default(),
            culprit: Default::default(),
            #[cfg(target_arch = "wasm32")]
            canvas_element: None,
            doc,
            history: History::default(),
            view: View::default(),
            fitted: false,
            fit_rect: None,
            view_moved: false,
            resume_view: None,
            cache: MeshCache::default(),
            gpu: Default::default(),
            still: Default::default(),
            still_frames: 0,
            still_last: false,
            still_why: "",
            deferred: Vec::new(),
            commands_seen: 0,
            view_gesture: false,
            captures: 0,
            has_gl: false,
            draw_path: "mesh",
            frame_cpu_ms: None,
            restoring: false,
            pending_save: None,
            save_count: 0,
            pending_import: None,
            version: 0,
            frames: 0,
            panic_requested: false,
            derived: Default::default(),
            tool: Tool::Select,
            drawing: Vec::new(),
            selection: None,
            dragging: None,
            snap_to_grid: false,
            overlays: Overlays::default(),
            shading: Shading::Plain,
            step_n: 10,
            side: SideTab::Log,
            message: None,
            dirty: false,
            widgets: BTreeMap::new(),
            highlight: Highlight::default(),
            canvas_rect: Rect::NOTHING,
            pointer_world: None,
            shared: Arc::new(Shared::default()),
            settings: Settings::default(),
            example: None,
            base_url: String::new(),
            share: None,
            reported: 0,
            inspected: None,
            layout: Layout::Wide,
            drawer: None,
            touch: false,
            touch_styled: false,
            last_slice: 0.0,
            redraw_cost: 0.0,
            redraw_measure: false,
            run_since: None,
            run_view_moved: false,
            save_error: None,
            recording: false,
            running_vertices: 0,
            announced: String::new(),
            #[cfg(target_arch = "wasm32")]
            live_element: None,
            nesting_holes: Vec::new(),
            import_tolerance: refinery_formats::ImportOptions::default().tolerance,
            tolerance_text: None,
            imported: None,
            export_o2: false,
        };
        app.rebuild();
        app
    }

    /// Recomputes the CDT from the document (after any change of input or parameters); the
    /// view is kept.
    pub fn rebuild(&mut self) {
        self.version += 1;
        self.nesting_holes = if self.doc.params.holes_auto {
            refinery_engine::faces::holes_by_nesting(&self.doc.pslg).unwrap_or_default()
        } else {
            Vec::new()
        };
        let timeline = Refiner::new(&self.doc.pslg, self.doc.params.clone())
            .map(Timeline::new)
            .map_err(|e| {
                self.culprit = e.culprit();
                e.to_string()
            });
        self.player.load(timeline);
        self.reported = 0;
    }

    /// Applies an edit of the document: recorded for undo, saved, and refinement restarts.
    pub fn edit(&mut self, f: impl FnOnce(&mut Document)) {
        let before = self.doc.clone();
        let pslg_before = self.doc.pslg.clone();
        f(&mut self.doc);
        if self.doc != before {
            if self.doc.pslg != pslg_before {
                self.example = None;
                if let Some(i) = &mut self.imported {
                    i.current = self.doc.pslg == i.pslg;
                }
            }
            self.history.record(before);
            self.dirty = true;
            self.rebuild();
        }
    }

    /// Replaces the document (an example, an import): undoable, and the view is fitted.
    pub fn load(&mut self, doc: Document) {
        self.edit(|d| *d = doc);
        self.selection = None;
        self.drawing.clear();
        self.fitted = false;
    }

    pub fn undo(&mut self) {
        if self.history.undo(&mut self.doc) {
            self.dirty = true;
            self.selection = None;
            self.rebuild();
        }
    }

    pub fn redo(&mut self) {
        if self.history.redo(&mut self.doc) {
            self.dirty = true;
            self.selection = None;
            self.rebuild();
        }
    }

    pub fn timeline(&self) -> Option<&Timeline> {
        self.player.timeline.as_ref().ok()
    }

    pub fn view(&self) -> View {
        self.view
    }

    /// The view, to move it (as the user would: a new canvas size then keeps it).
    pub fn view_mut(&mut self) -> &mut View {
        self.view_moved = true;
        &mut self.view
    }

    pub fn tool(&self) -> Tool {
        self.tool
    }

    pub fn set_tool(&mut self, t: Tool) {
        self.tool = t;
        self.drawing.clear();
    }

    /// Makes the next frame panic (to test the page's panic display).
    pub fn request_panic(&mut self) {
        self.panic_requested = true;
    }

    fn stats(&mut self) -> Option<&Stats> {
        let t = self.player.timeline.as_ref().ok()?;
        let key = (self.version, t.position());
        Some(self.derived.stats(key, || stats::compute(t)))
    }

    /// φ, the smallest input angle of this input inside the domain (Table 1), as the engine
    /// measured it.
    fn phi(&self) -> Option<f64> {
        self.player
            .timeline
            .as_ref()
            .ok()
            .map(|t| t.current().input_angle())
    }

    fn lfs(&mut self) -> Option<&LocalFeatureSize> {
        let pslg = &self.doc.pslg;
        Some(
            self.derived
                .lfs(self.version, || LocalFeatureSize::new(pslg)),
        )
    }

    fn remember(&mut self, name: &str, r: &egui::Response) {
        put_rect(&mut self.widgets, name, r);
    }

    /// The whole UI (also driven by tests).
    pub fn ui_root(&mut self, ui: &mut egui::Ui) {
        if self.panic_requested {
            panic!("refinery: panic requested for testing");
        }
        self.frames += 1;
        self.time = ui.input(|i| i.time);
        self.apply_commands();
        if let Some((name, text)) = crate::files::take_import(&self.shared) {
            self.import(&name, &text);
        }
        let dropped: Vec<egui::DroppedFileHandle> = ui.input(|i| i.raw.dropped_files.clone());
        for f in dropped {
            let name = f
                .path()
                .file_name()
                .map(|n| n.to_string_lossy().into_owned())
                .unwrap_or_default();
            match crate::files::read_dropped(&f, &self.shared) {
                Some(Ok(t)) => self.import(&name, &t),
                Some(Err(e)) => self.message = Some(format!("{name}: could not be read: {e}")),
                None => {} // read in the background (web)
            }
        }
        if !ui.ctx().egui_wants_keyboard_input() {
            self.shortcuts(ui);
        }
        // A command or a key may have moved back (a reset, then a run in the same frame):
        // the subscribers hear the steps again from there.
        if let Ok(t) = &self.player.timeline {
            self.reported = self.reported.min(t.position());
        }
        self.advance(ui);
        // An inspected vertex inserted after the step shown is not there: forget it.
        if let (Some(Inspected::Vertex(v)), Ok(t)) = (&self.inspected, &self.player.timeline) {
            if (*v).index() >= t.current().mesh().num_vertices() {
                self.inspected = None;
            }
        }
        self.arrange(ui.ctx());
        self.frame_panels(ui);
        self.report_events();
        self.picture_if_asked(ui.ctx());
        self.publish_resume();
        let snap = self.snapshot();
        self.announce(&snap);
        if let Ok(mut g) = self.shared.snapshot.lock() {
            *g = snap.clone();
        }
        export::publish(snap);
    }

    /// A frame with every panel laid out.
    fn laid_out_frame(&mut self, ui: &mut egui::Ui) {
        let compact = self.layout == Layout::Compact;
        egui::Panel::top("controls").show(ui, |ui| {
            if compact {
                self.compact_bar(ui)
            } else {
                self.controls(ui)
            }
        });
        if self.player.exercise.is_some() {
            egui::Panel::top("exercise").show(ui, |ui| self.exercise_bar(ui));
        }
        egui::Panel::bottom("status").show(ui, |ui| {
            if compact {
                self.timeline_row(ui);
            }
            self.status(ui)
        });
        if compact {
            egui::CentralPanel::no_frame().show(ui, |ui| self.canvas(ui));
            self.drawer(ui);
        } else {
            self.wide_panels(ui);
        }
        self.share_window(ui);
    }

    /// The desktop layout: the parameters left, the side tabs right, the canvas between.
    fn wide_panels(&mut self, ui: &mut egui::Ui) {
        if self.settings.show_params {
            egui::Panel::left("parameters")
                .default_size(260.0)
                .show(ui, |ui| self.parameters(ui));
        }
        if self.settings.show_side {
            egui::Panel::right("side")
                .resizable(true)
                .default_size(260.0)
                .show(ui, |ui| self.side_panel(ui));
        }
        egui::CentralPanel::no_frame().show(ui, |ui| self.canvas(ui));
    }

    /// The canvas rectangle (screen points) of the last frame.
    pub fn canvas_rect(&self) -> Rect {
        self.canvas_rect
    }

    /// Steps per second while playing.
    pub fn playing_speed(&self) -> f64 {
        self.player.speed
    }

    /// Is the document waiting to be saved? (For tests of persistence.)
    pub fn needs_save(&self) -> bool {
        self.dirty
    }
}

impl eframe::App for RefineryApp {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        self.frame_cpu_ms = frame.info().cpu_usage.map(|s| s as f64 * 1e3);
        #[cfg(target_arch = "wasm32")]
        {
            self.base_url = frame.info().web_info.location.url.clone();
        }
        self.ui_root(ui);
        self.save_now(Some(frame));
        self.save_lesson(frame);
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        // A large drawing is saved to IndexedDB after each edit (`save_now`); here only what
        // fits in local storage, and nothing while the saved drawing is read back.
        if !self.settings.persist || self.restoring {
            return;
        }
        let text = encode(&self.doc);
        if !text.as_ref().is_some_and(|t| too_large_for_local(t.len())) {
            self.save_error = save_checked(storage, &self.doc, text).err();
        }
    }

    fn raw_input_hook(&mut self, ctx: &egui::Context, raw_input: &mut egui::RawInput) {
        #[cfg(target_arch = "wasm32")]
        if let Some(c) = &self.canvas_element {
            crate::dpi::fit_backing_store(c, ctx, raw_input);
        }
        self.defer_panel_press(ctx, raw_input);
    }

    fn persist_egui_memory(&self) -> bool {
        self.settings.persist
    }

    #[cfg(target_arch = "wasm32")]
    fn as_any_mut(&mut self) -> Option<&mut dyn std::any::Any> {
        Some(&mut *self)
    }
}
