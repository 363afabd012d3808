//! The main window: tools and step controls on top, parameters on the left, the event log and
//! statistics on the right, the canvas in the middle, the explanation of the current step at
//! the bottom.

use crate::canvas::{
    colors, event_shapes, grid_shapes, grid_spacing, overlay_shapes, snap, Highlight, MeshCache,
    Overlays, Shading, View,
};
pub use crate::doc::Document;
use crate::doc::{self, History, Selection};
use crate::embed::{EmbedConfig, Settings};
use crate::export::{self, Command, Shared, StateSnapshot, ViewSnapshot};
use crate::stats::{self, Stats};
use egui::{Color32, Key, Modifiers, Pos2, Rect, RichText, Sense, Stroke};
use refinery_engine::cluster::smallest_domain_angle;
use refinery_engine::lfs::LocalFeatureSize;
use refinery_engine::{
    Encroachment, InteriorBound, Point, Pslg, QueueOrder, RadiusRule, Refiner, TerminatorOptions,
    Timeline,
};
use std::collections::BTreeMap;
use std::sync::Arc;

const STORAGE_KEY: &str = "refinery.document";

/// The drawing tools.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
pub enum Tool {
    Select,
    Vertex,
    Polyline,
    Polygon,
    Hole,
    Inspect,
}

impl Tool {
    pub const ALL: [(Tool, &'static str, &'static str); 6] = [
        (
            Tool::Select,
            "Select",
            "Select, move (drag) and delete vertices, segments, holes (1)",
        ),
        (Tool::Vertex, "Vertex", "Add vertices (2)"),
        (
            Tool::Polyline,
            "Polyline",
            "Click to add points; double-click or Enter to finish, Esc to cancel (3)",
        ),
        (
            Tool::Polygon,
            "Polygon",
            "Click to add corners; double-click or Enter to close, Esc to cancel (4)",
        ),
        (
            Tool::Hole,
            "Hole",
            "Place a hole marker: the region around it is not meshed (5)",
        ),
        (
            Tool::Inspect,
            "Inspect",
            "Click a vertex for its ancestry (Fig. 11), a triangle for why it is still bad (6)",
        ),
    ];
}

/// Which side panel shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum SideTab {
    Log,
    Stats,
    Debugger,
    Lessons,
    Legend,
}

/// What the Inspect tool points at.
#[derive(Clone, Debug, PartialEq)]
enum Inspected {
    Vertex(u32),
    Triangle([u32; 3]),
}

/// The debugger's breakpoints (checkboxes) and values.
#[derive(Clone, Debug)]
struct Breakpoints {
    rejected: bool,
    split: bool,
    split_segment: Option<u32>,
    deleted: bool,
    declined: bool,
    radius_below: Option<f64>,
    below_parent: bool,
    at_step: Option<u64>,
    /// A point region: centre and radius.
    near: Option<(f64, f64, f64)>,
}

impl Default for Breakpoints {
    fn default() -> Self {
        Breakpoints {
            rejected: true,
            split: false,
            split_segment: None,
            deleted: false,
            declined: false,
            radius_below: None,
            below_parent: false,
            at_step: None,
            near: None,
        }
    }
}

impl Breakpoints {
    fn list(&self) -> Vec<refinery_engine::debug::Breakpoint> {
        use refinery_engine::debug::Breakpoint as B;
        let mut v = Vec::new();
        if self.rejected {
            v.push(B::Rejected);
        }
        if self.split {
            v.push(B::Split(self.split_segment));
        }
        if self.deleted {
            v.push(B::Deleted);
        }
        if self.declined {
            v.push(B::Declined);
        }
        if let Some(x) = self.radius_below {
            v.push(B::RadiusBelow(x));
        }
        if self.below_parent {
            v.push(B::RadiusBelowParent);
        }
        if let Some(n) = self.at_step {
            v.push(B::AtStep(n));
        }
        if let Some((x, y, r)) = self.near {
            v.push(B::Near { x, y, r });
        }
        v
    }
}

/// The app.
pub struct RefineryApp {
    /// The page's canvas (web): its backing store is kept at the device's resolution.
    #[cfg(target_arch = "wasm32")]
    pub(crate) canvas_element: Option<web_sys::HtmlCanvasElement>,
    pub doc: Document,
    history: History,
    timeline: Result<Timeline, String>,
    view: View,
    fitted: bool,
    cache: MeshCache,
    version: u64,
    frames: u64,
    panic_requested: bool,
    /// Live vertex count of the mesh shown, for (document version, step).
    vertex_count: Option<((u64, u64), usize)>,
    // Drawing.
    tool: Tool,
    drawing: Vec<Point>,
    selection: Option<Selection>,
    dragging: Option<usize>,
    snap_to_grid: bool,
    overlays: Overlays,
    shading: Shading,
    // Stepping.
    playing: bool,
    speed: f64,
    play_acc: f64,
    running: bool,
    step_n: u32,
    // Panels.
    side: SideTab,
    lfs: Option<(u64, LocalFeatureSize)>,
    phi: Option<(u64, f64)>,
    stats: Option<((u64, u64), Stats)>,
    message: Option<String>,
    /// The document changed and must be saved (before the next refinement run).
    dirty: bool,
    widgets: BTreeMap<String, [f32; 4]>,
    highlight: Highlight,
    canvas_rect: Rect,
    pointer_world: Option<Point>,
    /// The angle being typed in the number field.
    angle_text: Option<String>,
    /// What this instance shares with its page (snapshot, commands, events).
    shared: Arc<Shared>,
    /// Embed / link settings: which panels, editable, persistence.
    settings: Settings,
    /// The example the document came from, while unedited (for Share).
    example: Option<String>,
    /// The page's URL (for Share links).
    base_url: String,
    /// Share dialog contents: the link and the embed snippet.
    share: Option<(String, String)>,
    /// Events already handed to subscribers (the timeline position).
    reported: u64,
    breakpoints: Breakpoints,
    /// Running toward a breakpoint (in slices per frame).
    to_breakpoint: bool,
    inspected: Option<Inspected>,
    /// The lesson open, with its step range.
    lesson: Option<(usize, u64, u64)>,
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
        // The full app persists; an embed or a link only if its options say so.
        let settings = match &config {
            None => Ok(Settings::default()),
            Some(c) => c.settings(&Document::default().params),
        };
        let persist = settings.as_ref().map(|s| s.persist).unwrap_or(false);
        let saved = if persist {
            cc.storage
                .and_then(|s| eframe::get_value::<Document>(s, STORAGE_KEY))
        } else {
            None
        };
        let mut app = Self::with_document(saved.unwrap_or_default());
        app.shared = shared;
        match settings {
            Ok(s) if config.is_none() => {
                app.settings = s; // the full app: the saved document as it is
                Ok(app)
            }
            Ok(s) => {
                app.apply_settings(s, config.as_ref());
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
        if let Ok(t) = &mut self.timeline {
            if s.step > 0 {
                t.seek(s.step);
            }
        }
        self.playing = s.autoplay;
        self.speed = s.speed;
        if !s.editable {
            self.tool = Tool::Select;
        }
        self.settings = s;
    }

    /// This instance's shared state.
    pub fn shared(&self) -> &Arc<Shared> {
        &self.shared
    }

    /// Applies the commands of the JavaScript API.
    fn apply_commands(&mut self) {
        let cmds: Vec<Command> = self
            .shared
            .commands
            .lock()
            .map(|mut g| std::mem::take(&mut *g))
            .unwrap_or_default();
        for c in cmds {
            match c {
                Command::SetPoly(text) => self.import("api.poly", &text),
                Command::SetOptions(json) => {
                    match EmbedConfig::from_json(&json).and_then(|c| {
                        let s = c.settings(&self.doc.params)?;
                        Ok((c, s))
                    }) {
                        Ok((c, mut s)) => {
                            // Options from the API change parameters and the PSLG only.
                            s.lesson = self.settings.lesson;
                            s.show_params = self.settings.show_params;
                            s.show_side = self.settings.show_side;
                            s.show_tools = self.settings.show_tools;
                            s.editable = self.settings.editable;
                            s.persist = self.settings.persist;
                            self.history.record(self.doc.clone());
                            self.apply_settings(s, Some(&c));
                        }
                        Err(e) => self.message = Some(e),
                    }
                }
                Command::Step(n) => {
                    if let Ok(t) = &mut self.timeline {
                        for _ in 0..n.min(crate::embed::MAX_STEP) {
                            if let refinery_engine::Event::Finished(_) = t.step() {
                                break;
                            }
                        }
                    }
                }
                Command::Back(n) => {
                    if let Ok(t) = &mut self.timeline {
                        let p = t.position().saturating_sub(n);
                        t.seek(p);
                    }
                }
                Command::Seek(n) => {
                    if let Ok(t) = &mut self.timeline {
                        t.seek(n.min(crate::embed::MAX_STEP));
                    }
                }
                Command::Run => self.running = true,
                Command::Reset => {
                    if let Ok(t) = &mut self.timeline {
                        t.seek(0);
                    }
                    self.playing = false;
                    self.running = false;
                }
                Command::Play(on) => self.playing = on,
            }
        }
    }

    /// Hands the events of the steps taken since the last frame to subscribers.
    fn report_events(&mut self) {
        let Ok(t) = &self.timeline else {
            return;
        };
        let pos = t.position();
        if !self
            .shared
            .listening
            .load(std::sync::atomic::Ordering::Relaxed)
        {
            self.reported = pos;
            return;
        }
        if pos > self.reported {
            let evs = t.events();
            let from = (self.reported as usize).min(evs.len());
            let to = (pos as usize).min(evs.len());
            if let Ok(mut g) = self.shared.events.lock() {
                for (i, e) in evs[from..to].iter().enumerate() {
                    let json = serde_json::json!({
                        "step": from + i + 1,
                        "kind": e.kind(),
                        "text": e.describe(),
                        "event": e,
                    });
                    g.push(json.to_string());
                }
                // Bounded: a page that never takes its events does not grow memory.
                let n = g.len();
                if n > 10_000 {
                    g.drain(..n - 10_000);
                }
            }
        }
        self.reported = pos;
    }

    pub fn with_document(doc: Document) -> Self {
        let mut app = RefineryApp {
            #[cfg(target_arch = "wasm32")]
            canvas_element: None,
            doc,
            history: History::default(),
            timeline: Err(String::new()),
            view: View::default(),
            fitted: false,
            cache: MeshCache::default(),
            version: 0,
            frames: 0,
            panic_requested: false,
            vertex_count: None,
            tool: Tool::Select,
            drawing: Vec::new(),
            selection: None,
            dragging: None,
            snap_to_grid: false,
            overlays: Overlays::default(),
            shading: Shading::Plain,
            playing: false,
            speed: 20.0,
            play_acc: 0.0,
            running: false,
            step_n: 10,
            side: SideTab::Log,
            lfs: None,
            phi: None,
            stats: None,
            message: None,
            dirty: false,
            widgets: BTreeMap::new(),
            highlight: Highlight::default(),
            canvas_rect: Rect::NOTHING,
            pointer_world: None,
            angle_text: None,
            shared: Arc::new(Shared::default()),
            settings: Settings::default(),
            example: None,
            base_url: String::new(),
            share: None,
            reported: 0,
            breakpoints: Breakpoints::default(),
            to_breakpoint: false,
            inspected: None,
            lesson: None,
        };
        app.rebuild();
        app
    }

    /// Recomputes the CDT from the document (after any change of input or parameters); the
    /// view is kept.
    pub fn rebuild(&mut self) {
        self.version += 1;
        self.running = false;
        self.playing = false;
        self.timeline = Refiner::new(&self.doc.pslg, self.doc.params.clone())
            .map(Timeline::new)
            .map_err(|e| e.to_string());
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
        self.timeline.as_ref().ok()
    }

    pub fn view(&self) -> View {
        self.view
    }

    pub fn view_mut(&mut self) -> &mut View {
        &mut self.view
    }

    pub fn tool(&self) -> Tool {
        self.tool
    }

    pub fn set_tool(&mut self, t: Tool) {
        self.tool = t;
        self.drawing.clear();
    }

    /// Imports a Triangle `.poly` (or `.node`) text; errors name the line and leave the
    /// drawing as it was.
    pub fn import(&mut self, name: &str, text: &str) {
        if let Some(e) = text.strip_prefix('\u{0}') {
            self.message = Some(format!("{name}: could not be read: {e}"));
            return;
        }
        let parsed = if name.to_ascii_lowercase().ends_with(".node") {
            refinery_engine::poly::parse_node(text)
        } else {
            refinery_engine::poly::parse_poly(text, None)
        };
        match parsed {
            Ok(f) => {
                let params = self.doc.params.clone();
                self.load(Document {
                    pslg: f.pslg,
                    params,
                });
                self.message = Some(format!("Imported {name}."));
            }
            Err(e) => self.message = Some(format!("{name}: {e} (the drawing is unchanged)")),
        }
    }

    /// Makes the next frame panic (to test the page's panic display).
    pub fn request_panic(&mut self) {
        self.panic_requested = true;
    }

    fn stats(&mut self) -> Option<&Stats> {
        let t = self.timeline.as_ref().ok()?;
        let key = (self.version, t.position());
        if self.stats.as_ref().is_none_or(|s| s.0 != key) {
            self.stats = Some((key, stats::compute(t)));
        }
        self.stats.as_ref().map(|s| &s.1)
    }

    /// φ, the smallest input angle of this input inside the domain (Table 1).
    fn phi(&mut self) -> Option<f64> {
        if self.phi.as_ref().is_none_or(|p| p.0 != self.version) {
            let r = Refiner::new(
                &self.doc.pslg,
                refinery_engine::Params {
                    corner_lop: false,
                    ..self.doc.params.clone()
                },
            )
            .ok()?;
            self.phi = Some((self.version, smallest_domain_angle(r.mesh())));
        }
        self.phi.map(|p| p.1)
    }

    fn lfs(&mut self) -> Option<&LocalFeatureSize> {
        if self.lfs.as_ref().is_none_or(|l| l.0 != self.version) {
            self.lfs = Some((self.version, LocalFeatureSize::new(&self.doc.pslg)));
        }
        self.lfs.as_ref().map(|l| &l.1)
    }

    fn remember(&mut self, name: &str, r: &egui::Response) {
        let rc = r.rect;
        self.widgets.insert(
            name.to_string(),
            [rc.min.x, rc.min.y, rc.width(), rc.height()],
        );
    }

    fn snapshot(&mut self) -> StateSnapshot {
        // Statistics cost O(n) per step: computed while their tab is shown.
        let stats = if self.side == SideTab::Stats {
            self.stats().cloned()
        } else {
            None
        };
        let mut s = StateSnapshot {
            started: true,
            panicked: false,
            view: ViewSnapshot {
                center_x: self.view.center[0],
                center_y: self.view.center[1],
                scale: self.view.scale,
            },
            canvas: [
                self.canvas_rect.min.x,
                self.canvas_rect.min.y,
                self.canvas_rect.width(),
                self.canvas_rect.height(),
            ],
            input_vertices: self.doc.pslg.vertices.len(),
            input_segments: self.doc.pslg.segments.len(),
            input_holes: self.doc.pslg.holes.len(),
            drawing: self.doc.pslg.clone(),
            min_angle_param: self.doc.params.min_angle,
            encroachment: format!("{:?}", self.doc.params.encroachment),
            terminator: self.doc.params.terminator.map(|o| o.letters()),
            frames: self.frames,
            tool: format!("{:?}", self.tool),
            undo: self.history.undo_len(),
            playing: self.playing,
            running: self.running,
            highlight: self.highlight.clone(),
            widgets: self.widgets.clone(),
            stats,
            message: self.message.clone(),
            ..Default::default()
        };
        match &self.timeline {
            Ok(t) => {
                let r = t.current();
                let key = (self.version, t.position());
                s.vertices = match self.vertex_count {
                    Some((k, n)) if k == key => n,
                    _ => {
                        let n = r.mesh().num_live_vertices();
                        self.vertex_count = Some((key, n));
                        n
                    }
                };
                s.triangles = r.mesh().num_triangles();
                s.step = t.position();
                s.known_steps = t.known_steps();
                s.done = r.is_done();
                if let Some(ev) = t.last_event() {
                    s.last_event_kind = Some(ev.kind().to_string());
                    s.last_event = Some(ev.describe());
                    s.last_event_data = serde_json::to_value(ev).ok();
                }
                s.notes = r.notes().iter().map(|n| n.to_string()).collect();
            }
            Err(e) => s.error = Some(e.clone()),
        }
        s
    }

    // ----- panels -----

    fn file_menu(&mut self, ui: &mut egui::Ui) {
        let open = ui.button("Open .poly…");
        self.remember("Open .poly…", &open);
        if open.clicked() {
            crate::files::open_dialog();
            ui.close();
        }
        ui.label(RichText::new("or drop a .poly / .node file on the page").small());
        if ui.button("Save drawing as .poly").clicked() {
            let text = refinery_engine::poly::write_poly(&self.doc.pslg, 1);
            self.message = Some(crate::files::save("drawing.poly", &text, "text/plain"));
            ui.close();
        }
        if let Ok(t) = &self.timeline {
            let r = t.current();
            let out = || {
                refinery_engine::poly::output_mesh(
                    r,
                    &self.doc.pslg,
                    refinery_engine::poly::OutputParts::default(),
                )
            };
            if ui.button("Export mesh as .node/.ele").clicked() {
                let m = out();
                let node = refinery_engine::poly::write_node(&m, 1);
                let ele = refinery_engine::poly::write_ele(&m, 1, false);
                let a = crate::files::save("mesh.node", &node, "text/plain");
                let b = crate::files::save("mesh.ele", &ele, "text/plain");
                self.message = Some(format!("{a} {b}"));
                ui.close();
            }
            if ui.button("Export mesh as SVG").clicked() {
                let svg = refinery_engine::poly::write_svg(&out(), 1200.0);
                self.message = Some(crate::files::save("mesh.svg", &svg, "image/svg+xml"));
                ui.close();
            }
            if ui.button("Export mesh as PNG").clicked() {
                let svg = refinery_engine::poly::write_svg(&out(), 1200.0);
                self.message = Some(crate::files::save_png("mesh.png", &svg));
                ui.close();
            }
        }
        ui.separator();
        let empty = ui.button("Empty canvas");
        self.remember("Empty canvas", &empty);
        if empty.clicked() {
            let params = self.doc.params.clone();
            self.load(Document {
                pslg: Pslg::default(),
                params,
            });
            ui.close();
        }
    }

    fn examples_menu(&mut self, ui: &mut egui::Ui) {
        for ex in crate::gallery::examples() {
            let r = ui.button(ex.name).on_hover_text(ex.about);
            self.remember(ex.name, &r);
            if r.clicked() {
                self.load(Document {
                    pslg: ex.pslg,
                    params: ex.params,
                });
                self.example = Some(ex.name.to_string());
                self.message = Some(format!("{}: {}", ex.name, ex.about));
                ui.close();
            }
        }
    }

    fn controls(&mut self, ui: &mut egui::Ui) {
        if self.settings.show_tools {
            self.tools_row(ui);
        }
        self.step_rows(ui);
    }

    fn tools_row(&mut self, ui: &mut egui::Ui) {
        ui.horizontal_wrapped(|ui| {
            ui.heading("Refinery");
            ui.separator();
            let f = ui.menu_button("File", |ui| self.file_menu(ui));
            self.remember("File", &f.response);
            let e = ui.menu_button("Examples", |ui| self.examples_menu(ui));
            self.remember("Examples", &e.response);
            ui.separator();
            let undo = ui
                .add_enabled(self.history.can_undo(), egui::Button::new("Undo"))
                .on_hover_text("Ctrl+Z");
            self.remember("Undo", &undo);
            if undo.clicked() {
                self.undo();
            }
            let redo = ui
                .add_enabled(self.history.can_redo(), egui::Button::new("Redo"))
                .on_hover_text("Ctrl+Shift+Z");
            self.remember("Redo", &redo);
            if redo.clicked() {
                self.redo();
            }
            ui.separator();
            for (t, name, tip) in Tool::ALL {
                let r = ui.selectable_label(self.tool == t, name).on_hover_text(tip);
                self.remember(name, &r);
                if r.clicked() {
                    self.set_tool(t);
                }
            }
            ui.separator();
            let r = ui.checkbox(&mut self.snap_to_grid, "Snap");
            self.remember("Snap", &r);
            if r.changed() && self.snap_to_grid {
                self.overlays.grid = true;
            }
            ui.checkbox(&mut self.overlays.grid, "Grid");
            if ui
                .button("Fit")
                .on_hover_text("Fit the drawing to the view")
                .clicked()
            {
                self.fitted = false;
            }
            let share = ui
                .button("Share")
                .on_hover_text("A link and an embed snippet for this drawing and settings");
            self.remember("Share", &share);
            if share.clicked() {
                self.share = Some(crate::embed::share(
                    &self.doc,
                    self.example.as_deref(),
                    &self.base_url,
                ));
            }
        });
    }

    fn step_rows(&mut self, ui: &mut egui::Ui) {
        ui.horizontal_wrapped(|ui| {
            let Ok(t) = &mut self.timeline else {
                ui.label(RichText::new("Fix the input to refine it.").color(colors::ERROR));
                return;
            };
            let clicked =
                |ui: &mut egui::Ui, name: &str, tip: &str, w: &mut BTreeMap<String, [f32; 4]>| {
                    let r = ui.button(name).on_hover_text(tip);
                    let rc = r.rect;
                    w.insert(
                        name.to_string(),
                        [rc.min.x, rc.min.y, rc.width(), rc.height()],
                    );
                    r.clicked()
                };
            if clicked(ui, "Reset", "Back to the CDT (Home)", &mut self.widgets) {
                t.seek(0);
                self.playing = false;
            }
            if clicked(ui, "Back", "One step back (<-)", &mut self.widgets) {
                t.back();
            }
            if clicked(ui, "Step", "One step (->)", &mut self.widgets) {
                t.step();
            }
            let n = self.step_n;
            if clicked(ui, &format!("Step ×{n}"), "Shift+->", &mut self.widgets) {
                for _ in 0..n {
                    t.step();
                }
            }
            let n_label = ui.label("N");
            ui.add(egui::DragValue::new(&mut self.step_n).range(1..=100_000))
                .labelled_by(n_label.id)
                .on_hover_text("N, the number of steps of Step ×N");
            let play = if self.playing { "Pause" } else { "Play" };
            if clicked(ui, play, "Play or pause (K)", &mut self.widgets) {
                self.playing = !self.playing;
            }
            ui.add(
                egui::Slider::new(&mut self.speed, 1.0..=2000.0)
                    .logarithmic(true)
                    .text("steps/s"),
            );
            if self.running {
                if clicked(ui, "Cancel", "Stop running", &mut self.widgets) {
                    self.running = false;
                }
                ui.spinner();
            } else if clicked(ui, "Run to end", "End", &mut self.widgets) {
                self.running = true;
            }
        });
        if let Ok(t) = &mut self.timeline {
            ui.horizontal(|ui| {
                let known = t.known_steps().max(t.position());
                let mut pos = t.position();
                let finished = t
                    .events()
                    .last()
                    .is_some_and(|e| matches!(e, refinery_engine::Event::Finished(_)));
                let label = if finished {
                    format!("step {pos} of {known}")
                } else {
                    format!("step {pos} of {known}+")
                };
                let l = ui.label(label);
                ui.spacing_mut().slider_width = (ui.available_width() - 20.0).max(100.0);
                let r = ui
                    .add(egui::Slider::new(&mut pos, 0..=known.max(1)).show_value(false))
                    .labelled_by(l.id);
                let rc = r.rect;
                self.widgets.insert(
                    "timeline".into(),
                    [rc.min.x, rc.min.y, rc.width(), rc.height()],
                );
                if r.changed() {
                    t.seek(pos);
                }
            });
        }
    }

    fn parameters(&mut self, ui: &mut egui::Ui) {
        egui::ScrollArea::vertical().show(ui, |ui| self.parameters_inner(ui));
    }

    fn parameters_inner(&mut self, ui: &mut egui::Ui) {
        ui.heading("Parameters");
        let phi = self.phi();
        let before = self.doc.params.clone();
        let mut p = self.doc.params.clone();
        ui.horizontal(|ui| {
            ui.add(egui::Slider::new(&mut p.min_angle, 0.0..=45.0).text("min angle (°)"));
        });
        ui.horizontal(|ui| {
            let label = ui.label("angle (°)");
            // A text field: type the bound exactly (Enter or leaving the field applies it).
            if self.angle_text.is_none() {
                self.angle_text = Some(format!("{}", p.min_angle));
            }
            let text = self.angle_text.get_or_insert_with(String::new);
            let r = ui
                .add(egui::TextEdit::singleline(text).desired_width(60.0))
                .labelled_by(label.id);
            if r.lost_focus() || (r.changed() && ui.input(|i| i.key_pressed(Key::Enter))) {
                match text.trim().trim_end_matches('°').parse::<f64>() {
                    Ok(v) if (0.0..=60.0).contains(&v) => p.min_angle = v,
                    _ => self.message = Some(format!("'{text}' is not an angle between 0 and 60")),
                }
                self.angle_text = None;
            } else if !r.has_focus() && text.parse::<f64>().ok() != Some(p.min_angle) {
                self.angle_text = None;
            }
        });
        let b = refinery_engine::geometry::ratio_bound_for_angle(p.min_angle);
        ui.label(format!("B = {b:.3} (circumradius / shortest edge)"));
        if let Some(phi) = phi {
            let h = (phi.min(60.0) / 2.0).to_radians().sin();
            let (circle, lens) = (
                (h / 2f64.sqrt()).asin().to_degrees(),
                ((3f64.sqrt() / 2.0) * h).asin().to_degrees(),
            );
            if phi < 60.0 {
                ui.label(
                    RichText::new(format!(
                        "Smallest input angle φ = {phi:.2}°: the Terminator guarantees \
                         {circle:.2}° with circles, {lens:.2}° with lenses (Table 1)."
                    ))
                    .small(),
                );
            } else {
                ui.label(
                    RichText::new(format!(
                        "Smallest input angle φ = {phi:.1}° >= 60°: Ruppert terminates up to \
                         20.7°, lenses to 25.7°, Chew to 26.5° (§3.3, §4.2, §6.4)."
                    ))
                    .small(),
                );
            }
        }
        if p.min_angle > 34.0 {
            ui.label(
                RichText::new(
                    "Above about 34° refinement is not expected to terminate: the Steiner \
                     budget will end it.",
                )
                .color(Color32::from_rgb(200, 110, 0)),
            );
        }
        let mut use_area = p.max_area.is_some();
        if ui.checkbox(&mut use_area, "maximum area").changed() {
            p.max_area = if use_area { Some(0.01) } else { None };
        }
        if let Some(a) = &mut p.max_area {
            ui.add(
                egui::Slider::new(a, 1e-6..=10.0)
                    .logarithmic(true)
                    .text("area"),
            );
        }
        let mut budget = p.max_steiner.unwrap_or(200_000);
        ui.add(
            egui::Slider::new(&mut budget, 10..=5_000_000)
                .logarithmic(true)
                .text("Steiner budget"),
        );
        p.max_steiner = Some(budget);
        ui.separator();
        ui.label("Encroachment");
        for (e, name, tip) in [
            (
                Encroachment::DiametralCircle,
                "diametral circles",
                "Ruppert (§3)",
            ),
            (
                Encroachment::DiametralLens,
                "diametral lenses",
                "§6.4, Fig. 32",
            ),
            (
                Encroachment::Chew,
                "Chew's rule (§4)",
                "A subsegment is encroached only when a skinny triangle's circumcenter lies \
                 beyond it; free vertices in its diametral circle are deleted first",
            ),
        ] {
            let r = ui
                .radio_value(&mut p.encroachment, e, name)
                .on_hover_text(tip);
            self.remember(name, &r);
        }
        ui.label("Small angles");
        let mut term = p.terminator.is_some();
        let r = ui
            .checkbox(&mut term, "the Terminator (§6.3)")
            .on_hover_text(
                "Concentric shells plus SPLITPERMITTED: splits at small input angles that would \
             create shorter edges are declined",
            );
        self.remember("the Terminator (§6.3)", &r);
        if r.changed() {
            p.terminator = term.then(TerminatorOptions::default);
        }
        if let Some(o) = &mut p.terminator {
            ui.horizontal_wrapped(|ui| {
                for (flag, name, tip) in [
                    (
                        &mut o.a,
                        "A",
                        "r_min >= d: no edge shorter than an existing one",
                    ),
                    (&mut o.b, "B", "the triangle is too large"),
                    (&mut o.c, "C", "the length is not a power of two"),
                    (&mut o.d, "D", "a cluster at each end"),
                    (&mut o.e, "E", "a shorter subsegment in the cluster"),
                    (&mut o.f, "F", "no ancestor on the same segment"),
                ] {
                    ui.checkbox(flag, name).on_hover_text(tip);
                }
            });
            let mut edge = o.radius == RadiusRule::ShortestEdge;
            if ui
                .checkbox(&mut edge, "d = shortest edge (§6.5)")
                .on_hover_text("Compare r_min with the triangle's shortest edge instead of r_g")
                .changed()
            {
                o.radius = if edge {
                    RadiusRule::ShortestEdge
                } else {
                    RadiusRule::Grandparent
                };
            }
        } else {
            ui.checkbox(&mut p.shells, "concentric shells (§6.2)")
                .on_hover_text(
                    "Split subsegments at small input angles on power-of-two shells, and leave \
                 triangles whose small angle is an input angle alone",
                );
        }
        ui.checkbox(&mut p.corner_lop, "corner-lopping (§6.1)")
            .on_hover_text(
                "Cut small input angles off with shields of radius lfs/3, fill with fans",
            );
        ui.label("Splitting");
        ui.checkbox(&mut p.range_restricted, "range-restricted lengths (§7.3)");
        ui.checkbox(&mut p.offcenter, "off-centers (Üngör)")
            .on_hover_text("Insert the off-center when it is nearer the shortest edge");
        ui.horizontal(|ui| {
            let l = ui.label("interior bound (§7.2)");
            let combo = egui::ComboBox::from_id_salt("interior")
                .selected_text(match p.interior {
                    None => "off",
                    Some(InteriorBound::SegmentFree) => "B = 1 away from segments",
                    Some(InteriorBound::RadiusGuarded) => "guarded splits",
                })
                .show_ui(ui, |ui| {
                    for (v, name) in [
                        (None, "off"),
                        (Some(InteriorBound::SegmentFree), "B = 1 away from segments"),
                        (Some(InteriorBound::RadiusGuarded), "guarded splits"),
                    ] {
                        ui.selectable_value(&mut p.interior, v, name);
                    }
                });
            combo.response.labelled_by(l.id);
        });
        ui.label("Queue order");
        for (q, name) in [
            (QueueOrder::Buckets, "64 buckets"),
            (QueueOrder::Heap, "heap (worst first)"),
            (QueueOrder::Fifo, "FIFO"),
        ] {
            ui.radio_value(&mut p.queue, q, name);
        }
        if p != before {
            // Changing a parameter restarts from the CDT and keeps the view.
            self.edit(|d| d.params = p);
        }
        ui.separator();
        ui.heading("View");
        ui.horizontal_wrapped(|ui| {
            ui.label("shading");
            ui.radio_value(&mut self.shading, Shading::Plain, "plain");
            ui.radio_value(&mut self.shading, Shading::Quality, "quality");
            ui.radio_value(&mut self.shading, Shading::Lfs, "lfs");
            ui.radio_value(&mut self.shading, Shading::Density, "size / lfs")
                .on_hover_text(
                    "Density against the local feature size (§3.2, Theorem 8): dark where \
                     triangles are much smaller than the input's features need",
                );
        });
        ui.checkbox(&mut self.overlays.radii, "insertion radii");
        ui.checkbox(&mut self.overlays.parents, "parent -> child (Fig. 11)");
        ui.checkbox(&mut self.overlays.kinds, "vertex kinds");
        ui.checkbox(&mut self.overlays.rejected, "all rejected circumcenters");
        if let Ok(t) = &self.timeline {
            let notes = t.current().notes();
            if !notes.is_empty() {
                ui.separator();
                ui.label(RichText::new("Input repairs").strong());
                for n in notes.iter().take(20) {
                    ui.label(RichText::new(n.to_string()).small());
                }
                if notes.len() > 20 {
                    ui.label(format!("… and {} more", notes.len() - 20));
                }
            }
        }
    }

    fn side_panel(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            for (tab, name) in [
                (SideTab::Log, "Log"),
                (SideTab::Stats, "Statistics"),
                (SideTab::Debugger, "Debugger"),
                (SideTab::Lessons, "Lessons"),
                (SideTab::Legend, "Legend"),
            ] {
                let r = ui.selectable_label(self.side == tab, name);
                self.remember(name, &r);
                if r.clicked() {
                    self.side = tab;
                }
            }
        });
        ui.separator();
        match self.side {
            SideTab::Log => self.log(ui),
            SideTab::Stats => self.stats_panel(ui),
            SideTab::Debugger => self.debugger_panel(ui),
            SideTab::Lessons => self.lessons_panel(ui),
            SideTab::Legend => {
                for (name, c) in colors::LEGEND {
                    ui.horizontal(|ui| {
                        let (r, p) = ui.allocate_painter(egui::vec2(14.0, 14.0), Sense::hover());
                        p.rect_filled(r.rect, 2.0, c.to_opaque());
                        ui.label(name);
                    });
                }
            }
        }
    }

    fn log(&mut self, ui: &mut egui::Ui) {
        let Ok(t) = &mut self.timeline else {
            return;
        };
        let n = t.events().len();
        let pos = t.position() as usize;
        let row_h = ui.text_style_height(&egui::TextStyle::Body) * 2.6;
        let mut jump = None;
        egui::ScrollArea::vertical()
            .auto_shrink([false, false])
            .show_rows(ui, row_h, n, |ui, range| {
                for i in range {
                    let ev = &t.events()[i];
                    let current = i + 1 == pos;
                    let text = RichText::new(format!("{}. {}", i + 1, ev.describe()));
                    let text = if current { text.strong() } else { text };
                    let r = ui
                        .add(egui::Label::new(text).sense(Sense::click()).truncate())
                        .on_hover_text(format!("{}\n{}", ev.describe(), ev.pseudocode_line()));
                    ui.label(RichText::new(ev.pseudocode_line()).weak().small());
                    if r.clicked() {
                        jump = Some(i as u64 + 1);
                    }
                }
            });
        if let Some(j) = jump {
            t.seek(j);
        }
    }

    fn stats_panel(&mut self, ui: &mut egui::Ui) {
        let Some(s) = self.stats().cloned() else {
            return;
        };
        egui::Grid::new("stats").num_columns(2).show(ui, |ui| {
            for (k, v) in [
                ("vertices", s.vertices.to_string()),
                ("triangles", s.triangles.to_string()),
                ("Steiner vertices", s.steiner.to_string()),
                ("rejected circumcenters", s.rejected.to_string()),
                ("deleted vertices", s.deleted.to_string()),
                ("smallest angle", format!("{:.2}°", s.min_angle)),
                ("largest angle", format!("{:.2}°", s.max_angle)),
                ("below the bound", s.below_bound.to_string()),
                (
                    "finished",
                    s.stop.clone().unwrap_or_else(|| "not yet".into()),
                ),
            ] {
                ui.label(k);
                ui.label(v);
                ui.end_row();
            }
        });
        ui.label(s.why_line());
        ui.label(RichText::new("Triangles by smallest angle").strong());
        let bars: Vec<egui_plot::Bar> = s
            .histogram
            .iter()
            .enumerate()
            .map(|(i, &c)| {
                let x = i as f64 * stats::BIN + stats::BIN / 2.0;
                let below = (x + stats::BIN / 2.0) <= self.doc.params.min_angle;
                egui_plot::Bar::new(x, c as f64)
                    .width(stats::BIN * 0.9)
                    .fill(if below {
                        Color32::from_rgb(230, 110, 90)
                    } else {
                        Color32::from_rgb(110, 150, 210)
                    })
            })
            .collect();
        egui_plot::Plot::new("histogram")
            .height(160.0)
            .allow_drag(false)
            .allow_zoom(false)
            .allow_scroll(false)
            .x_axis_label("smallest angle (°)")
            .show(ui, |pu| {
                pu.bar_chart(egui_plot::BarChart::new("triangles", bars));
                pu.vline(
                    egui_plot::VLine::new("bound", self.doc.params.min_angle)
                        .color(Color32::from_rgb(200, 60, 40)),
                );
            });
    }

    fn debugger_panel(&mut self, ui: &mut egui::Ui) {
        egui::ScrollArea::vertical().show(ui, |ui| {
            ui.label(RichText::new("Breakpoints").strong());
            let b = &mut self.breakpoints;
            let r = ui.checkbox(&mut b.rejected, "circumcenter rejected");
            let rc = r.rect;
            self.widgets.insert(
                "circumcenter rejected".into(),
                [rc.min.x, rc.min.y, rc.width(), rc.height()],
            );
            let b = &mut self.breakpoints;
            ui.horizontal(|ui| {
                ui.checkbox(&mut b.split, "subsegment split");
                let mut any = b.split_segment.is_none();
                ui.checkbox(&mut any, "any");
                if any {
                    b.split_segment = None;
                } else {
                    let mut s = b.split_segment.unwrap_or(0);
                    let l = ui.label("segment");
                    ui.add(egui::DragValue::new(&mut s)).labelled_by(l.id);
                    b.split_segment = Some(s);
                }
            });
            ui.checkbox(&mut b.deleted, "free vertex deleted");
            ui.checkbox(&mut b.declined, "split declined (Terminator)");
            ui.horizontal(|ui| {
                let mut on = b.radius_below.is_some();
                ui.checkbox(&mut on, "insertion radius below");
                let mut x = b.radius_below.unwrap_or(1e-3);
                let l = ui.label("value");
                ui.add(egui::DragValue::new(&mut x).speed(1e-4).range(0.0..=1e30))
                    .labelled_by(l.id);
                b.radius_below = on.then_some(x);
            });
            ui.checkbox(&mut b.below_parent, "insertion radius below its parent's");
            ui.horizontal(|ui| {
                let mut on = b.at_step.is_some();
                ui.checkbox(&mut on, "at step");
                let mut n = b.at_step.unwrap_or(100);
                let l = ui.label("N");
                ui.add(egui::DragValue::new(&mut n)).labelled_by(l.id);
                b.at_step = on.then_some(n);
            });
            ui.horizontal_wrapped(|ui| {
                let mut on = b.near.is_some();
                ui.checkbox(&mut on, "touches the disk at");
                let (mut x, mut y, mut r) = b.near.unwrap_or((0.5, 0.5, 0.05));
                for (v, name) in [(&mut x, "x"), (&mut y, "y"), (&mut r, "radius")] {
                    let l = ui.label(name);
                    ui.add(egui::DragValue::new(v).speed(0.01)).labelled_by(l.id);
                }
                b.near = on.then_some((x, y, r.abs()));
            });
            if let Some(Inspected::Vertex(v)) = &self.inspected {
                if let Ok(t) = &self.timeline {
                    let p = t.current().mesh().pt(*v);
                    if ui.button("region around the inspected vertex").clicked() {
                        let r = self.breakpoints.near.map_or(0.05, |n| n.2);
                        self.breakpoints.near = Some((p.x, p.y, r));
                    }
                }
            }
            ui.horizontal(|ui| {
                let r = ui.button("Run to breakpoint");
                let rc = r.rect;
                self.widgets
                    .insert("Run to breakpoint".into(), [rc.min.x, rc.min.y, rc.width(), rc.height()]);
                if r.clicked() {
                    self.to_breakpoint = true;
                }
                if ui
                    .button("Step over cascade")
                    .on_hover_text("Step until the subsegment splits that follow this event are done (Fig. A.2, lines 36–49)")
                    .clicked()
                {
                    self.step_over_cascade();
                }
            });
            ui.separator();
            ui.label(RichText::new("Insertion-radius flow graph (Figs. 13, 17)").strong());
            if let Ok(t) = &self.timeline {
                let g = refinery_engine::debug::flow_graph(t.current());
                flow_graph_ui(ui, &g, t.current());
                ui.separator();
                ui.label(RichText::new("Insertion radii over the steps (log scale)").strong());
                if let Some(step) = radius_plot(ui, t.current()) {
                    if let Ok(t) = &mut self.timeline {
                        t.seek(step);
                    }
                }
            }
            ui.separator();
            ui.label(RichText::new("Inspect").strong());
            ui.label(RichText::new("Choose the Inspect tool and click a vertex or a triangle.").small());
            if let (Some(ins), Ok(t)) = (&self.inspected, &self.timeline) {
                let r = t.current();
                match ins {
                    Inspected::Vertex(v) => {
                        let info = r.vertex_info(*v);
                        ui.label(format!("vertex {v}: {:?}, insertion radius {:.4e}", info.kind, info.radius));
                        for p in refinery_engine::debug::ancestry(r, *v) {
                            let line = match p {
                                refinery_engine::trace::Parent::Vertex(q) => {
                                    let i = r.vertex_info(q);
                                    format!("← vertex {q}: {:?}, r = {:.4e}", i.kind, i.radius)
                                }
                                refinery_engine::trace::Parent::Rejected(q) => {
                                    let x = &r.rejected()[q as usize];
                                    format!("← rejected circumcenter r{q}, r = {:.4e}", x.radius)
                                }
                            };
                            ui.label(RichText::new(line).small());
                        }
                    }
                    Inspected::Triangle(tri) => {
                        let slot = r.mesh().find_triangle(*tri);
                        match slot {
                            Some(x) => {
                                let w = refinery_engine::debug::why_bad(r, t.events(), x);
                                ui.label(format!("triangle {}–{}–{}:", tri[0], tri[1], tri[2]));
                                ui.label(w.describe());
                            }
                            None => {
                                ui.label("That triangle is gone at this step.");
                            }
                        }
                    }
                }
            }
        });
    }

    /// Steps until the cascade of subsegment splits (and deletions) that follows the current
    /// event is over.
    fn step_over_cascade(&mut self) {
        let Ok(t) = &mut self.timeline else {
            return;
        };
        for _ in 0..1_000_000 {
            let ev = t.step();
            match ev {
                refinery_engine::Event::Finished(_) => break,
                _ if t.current().seg_queue().next().is_none() => break,
                _ => {}
            }
        }
    }

    fn lessons_panel(&mut self, ui: &mut egui::Ui) {
        egui::ScrollArea::vertical().show(ui, |ui| {
            for (i, l) in crate::lessons::lessons().iter().enumerate() {
                let open = self.lesson.is_some_and(|x| x.0 == i);
                let r = ui.selectable_label(open, format!("{} ({})", l.name, l.section));
                let rc = r.rect;
                self.widgets.insert(
                    format!("lesson: {}", l.name),
                    [rc.min.x, rc.min.y, rc.width(), rc.height()],
                );
                if r.clicked() {
                    self.open_lesson(i);
                }
                if open {
                    ui.label(RichText::new(l.text).small());
                    if let (Some((_, a, b)), Ok(t)) = (self.lesson, &mut self.timeline) {
                        ui.label(format!("steps {a}–{b}; now at {}", t.position()));
                        ui.horizontal(|ui| {
                            if ui.button("Start").clicked() {
                                t.seek(a);
                            }
                            if ui.button("Next").clicked() && t.position() < b {
                                t.step();
                            }
                            if ui.button("End of lesson").clicked() {
                                t.seek(b);
                            }
                        });
                    }
                }
                ui.separator();
            }
        });
    }

    /// Opens lesson `i`: its document, at its first step.
    pub fn open_lesson(&mut self, i: usize) {
        let ls = crate::lessons::lessons();
        let Some(l) = ls.get(i) else { return };
        let (Some(doc), Some((a, b))) = (l.document(), l.range()) else {
            return;
        };
        self.load(doc);
        self.example = Some(l.example.to_string());
        if let Ok(t) = &mut self.timeline {
            t.seek(a);
        }
        self.lesson = Some((i, a, b));
        self.side = SideTab::Lessons;
        self.message = Some(format!("Lesson: {} ({})", l.name, l.section));
    }

    // ----- the canvas -----

    fn canvas(&mut self, ui: &mut egui::Ui) {
        let (resp, painter) = ui.allocate_painter(ui.available_size(), Sense::click_and_drag());
        let rect = resp.rect;
        self.canvas_rect = rect;
        if !self.fitted {
            if let Some((lo, hi)) = self.doc.pslg.bbox() {
                self.view.fit(rect, lo, hi);
            }
            self.fitted = true;
        }
        // Pan: middle or right drag, space + drag, or a drag on empty space with Select.
        let space = ui.input(|i| i.key_down(Key::Space));
        let pan_button = resp.dragged_by(egui::PointerButton::Middle)
            || resp.dragged_by(egui::PointerButton::Secondary)
            || (space && resp.dragged_by(egui::PointerButton::Primary));
        if pan_button
            || (self.tool == Tool::Select
                && self.dragging.is_none()
                && resp.dragged_by(egui::PointerButton::Primary)
                && !space)
        {
            self.view.pan(resp.drag_delta());
        }
        if let Some(pos) = resp.hover_pos() {
            let (scroll, zoom) = ui.input(|i| (i.smooth_scroll_delta().y, i.zoom_delta()));
            let factor = zoom as f64 * (scroll as f64 / 200.0).exp();
            if factor != 1.0 {
                self.view.zoom_at(rect, pos, factor);
            }
        }
        let grid = grid_spacing(&self.view);
        let px = 1.0 / self.view.scale;
        let to_world = |app: &Self, p: Pos2| {
            let w = app.view.to_world(rect, p);
            if app.snap_to_grid {
                snap(w, grid)
            } else {
                w
            }
        };
        self.pointer_world = resp.hover_pos().map(|p| to_world(self, p));
        if !space && self.settings.editable {
            self.tool_input(&resp, rect, px, &to_world);
        } else if resp.dragged_by(egui::PointerButton::Primary) && !pan_button {
            self.view.pan(resp.drag_delta());
        }

        // Drawing.
        painter.rect_filled(rect, 0.0, Color32::from_rgb(250, 250, 252));
        let mut shapes = Vec::new();
        if self.overlays.grid {
            grid_shapes(rect, &self.view, &mut shapes);
        }
        painter.extend(shapes);
        let shading = self.shading;
        let lfs = if matches!(shading, Shading::Lfs | Shading::Density) {
            self.lfs().cloned()
        } else {
            None
        };
        let mut highlight = Highlight::default();
        match &self.timeline {
            Ok(t) => {
                let r = t.current();
                painter.add(self.cache.shape(
                    r,
                    rect,
                    &self.view,
                    self.version,
                    shading,
                    lfs.as_ref(),
                ));
                painter.extend(overlay_shapes(r, &self.overlays, rect, &self.view));
                // Where the engine split crossing segments: a visible note on the drawing.
                for n in r.notes() {
                    if let refinery_engine::InputNote::SegmentsCross { at, .. } = n {
                        let p = self.view.to_screen(rect, *at);
                        painter.circle_stroke(
                            p,
                            6.0,
                            Stroke::new(2.0, Color32::from_rgb(230, 140, 0)),
                        );
                    }
                }
                if let Some(ev) = t.last_event() {
                    let (shapes, hl) = event_shapes(r, ev, rect, &self.view);
                    painter.extend(shapes);
                    highlight = hl;
                }
            }
            Err(e) => {
                // Draw the input so the user sees what is wrong, the culprit in red.
                let culprit = culprit_of(e);
                let g = &self.doc.pslg;
                let pts: Vec<Pos2> = g
                    .vertices
                    .iter()
                    .map(|&p| self.view.to_screen(rect, p))
                    .collect();
                for (i, s) in g.segments.iter().enumerate() {
                    if let (Some(a), Some(b)) = (pts.get(s[0]), pts.get(s[1])) {
                        let bad = culprit.segments.contains(&i);
                        let stroke = if bad {
                            Stroke::new(3.0, colors::ERROR)
                        } else {
                            Stroke::new(1.5, colors::SUBSEGMENT)
                        };
                        painter.line_segment([*a, *b], stroke);
                    }
                }
                for (i, p) in pts.iter().enumerate() {
                    let c = if culprit.vertices.contains(&i) {
                        colors::ERROR
                    } else {
                        colors::SUBSEGMENT
                    };
                    painter.circle_filled(*p, if c == colors::ERROR { 5.0 } else { 2.5 }, c);
                }
                painter.text(
                    rect.left_top() + egui::vec2(8.0, 8.0),
                    egui::Align2::LEFT_TOP,
                    e,
                    egui::FontId::proportional(14.0),
                    colors::ERROR,
                );
            }
        }
        self.highlight = highlight;
        // The inspected vertex's ancestry (Fig. 11), drawn as a chain of arrows.
        if let (Some(Inspected::Vertex(v)), Ok(t)) = (&self.inspected, &self.timeline) {
            let r = t.current();
            let mut at = r.mesh().point(*v);
            painter.circle_stroke(
                self.view.to_screen(rect, at.unwrap_or_default()),
                7.0,
                Stroke::new(2.0, colors::PARENT),
            );
            for p in refinery_engine::debug::ancestry(r, *v) {
                let from = match p {
                    refinery_engine::trace::Parent::Vertex(q) => r.mesh().point(q),
                    refinery_engine::trace::Parent::Rejected(q) => {
                        r.rejected().get(q as usize).map(|x| x.at)
                    }
                };
                if let (Some(f), Some(a)) = (from, at) {
                    let (fs, as_) = (self.view.to_screen(rect, f), self.view.to_screen(rect, a));
                    painter.arrow(fs, as_ - fs, Stroke::new(2.0, colors::PARENT));
                    painter.circle_stroke(fs, 4.0, Stroke::new(1.5, colors::PARENT));
                }
                at = from;
            }
        }
        // Holes, selection, the polyline being drawn.
        for h in &self.doc.pslg.holes {
            let p = self.view.to_screen(rect, *h);
            painter.line_segment(
                [p - egui::vec2(5.0, 5.0), p + egui::vec2(5.0, 5.0)],
                Stroke::new(2.0, colors::DRAWING),
            );
            painter.line_segment(
                [p - egui::vec2(5.0, -5.0), p + egui::vec2(5.0, -5.0)],
                Stroke::new(2.0, colors::DRAWING),
            );
        }
        match self.selection {
            Some(Selection::Vertex(v)) => {
                if let Some(p) = self.doc.pslg.vertices.get(v) {
                    painter.circle_stroke(
                        self.view.to_screen(rect, *p),
                        7.0,
                        Stroke::new(2.0, colors::DRAWING),
                    );
                }
            }
            Some(Selection::Segment(s)) => {
                let g = &self.doc.pslg;
                if let Some([a, b]) = g.segments.get(s) {
                    if let (Some(a), Some(b)) = (g.vertices.get(*a), g.vertices.get(*b)) {
                        painter.line_segment(
                            [self.view.to_screen(rect, *a), self.view.to_screen(rect, *b)],
                            Stroke::new(4.0, colors::DRAWING),
                        );
                    }
                }
            }
            Some(Selection::Hole(h)) => {
                if let Some(p) = self.doc.pslg.holes.get(h) {
                    painter.circle_stroke(
                        self.view.to_screen(rect, *p),
                        8.0,
                        Stroke::new(2.0, colors::DRAWING),
                    );
                }
            }
            None => {}
        }
        if !self.drawing.is_empty() {
            let mut pts: Vec<Pos2> = self
                .drawing
                .iter()
                .map(|&p| self.view.to_screen(rect, p))
                .collect();
            if let Some(w) = self.pointer_world {
                pts.push(self.view.to_screen(rect, w));
            }
            if self.tool == Tool::Polygon && pts.len() >= 3 {
                pts.push(pts[0]);
            }
            painter.add(egui::Shape::line(
                pts.clone(),
                Stroke::new(2.0, colors::DRAWING),
            ));
            for p in pts {
                painter.circle_filled(p, 3.0, colors::DRAWING);
            }
        }
        if let Some(w) = self.pointer_world {
            painter.text(
                rect.left_bottom() + egui::vec2(6.0, -6.0),
                egui::Align2::LEFT_BOTTOM,
                format!(
                    "({:.6}, {:.6}){}",
                    w.x,
                    w.y,
                    if self.snap_to_grid {
                        format!("  grid {grid}")
                    } else {
                        String::new()
                    }
                ),
                egui::FontId::monospace(12.0),
                Color32::DARK_GRAY,
            );
        }
    }

    /// Clicks and drags on the canvas for the current tool.
    fn tool_input(
        &mut self,
        resp: &egui::Response,
        rect: Rect,
        px: f64,
        to_world: &dyn Fn(&Self, Pos2) -> Point,
    ) {
        let primary_click = resp.clicked_by(egui::PointerButton::Primary);
        let Some(pos) = resp.interact_pointer_pos().or(resp.hover_pos()) else {
            return;
        };
        let w = to_world(self, pos);
        let raw = self.view.to_world(rect, pos);
        let snap_r = 8.0 * px;
        match self.tool {
            Tool::Vertex if primary_click => {
                self.edit(|d| {
                    doc::vertex_at(&mut d.pslg, w, snap_r);
                });
            }
            Tool::Hole if primary_click => {
                self.edit(|d| d.pslg.holes.push(w));
            }
            Tool::Inspect if primary_click => {
                if let Ok(t) = &self.timeline {
                    let r = t.current();
                    let m = r.mesh();
                    let near = m
                        .live_vertices()
                        .map(|v| (v, m.pt(v).dist(raw)))
                        .filter(|x| x.1 <= snap_r)
                        .min_by(|a, b| a.1.total_cmp(&b.1));
                    self.inspected = match near {
                        Some((v, _)) => Some(Inspected::Vertex(v)),
                        None => m
                            .locate_point(raw)
                            .map(|tr| Inspected::Triangle(m.triangle(tr))),
                    };
                    self.side = SideTab::Debugger;
                }
            }
            Tool::Polyline | Tool::Polygon => {
                if resp.double_clicked() {
                    self.finish_drawing(snap_r);
                } else if primary_click {
                    // A click on the first corner closes the polygon.
                    if self.tool == Tool::Polygon
                        && self.drawing.len() >= 3
                        && self.drawing[0].dist(raw) <= snap_r
                    {
                        self.finish_drawing(snap_r);
                        return;
                    }
                    let p = doc::nearest_vertex(&self.doc.pslg, raw, snap_r)
                        .map(|v| self.doc.pslg.vertices[v])
                        .unwrap_or(w);
                    if self.drawing.last() != Some(&p) {
                        self.drawing.push(p);
                    }
                }
            }
            Tool::Select => {
                if resp.drag_started_by(egui::PointerButton::Primary) {
                    if let Some(v) = doc::nearest_vertex(&self.doc.pslg, raw, snap_r) {
                        self.selection = Some(Selection::Vertex(v));
                        self.dragging = Some(v);
                        self.history.record(self.doc.clone());
                    }
                }
                if let Some(v) = self.dragging {
                    if resp.dragged_by(egui::PointerButton::Primary)
                        && v < self.doc.pslg.vertices.len()
                        && self.doc.pslg.vertices[v] != w
                    {
                        self.doc.pslg.vertices[v] = w;
                        self.dirty = true;
                        self.rebuild();
                    }
                    if resp.drag_stopped() {
                        self.dragging = None;
                    }
                } else if primary_click {
                    let g = &self.doc.pslg;
                    self.selection = doc::nearest_vertex(g, raw, snap_r)
                        .map(Selection::Vertex)
                        .or_else(|| doc::nearest_hole(g, raw, snap_r).map(Selection::Hole))
                        .or_else(|| doc::nearest_segment(g, raw, snap_r).map(Selection::Segment));
                }
            }
            _ => {}
        }
    }

    fn finish_drawing(&mut self, snap_r: f64) {
        let pts = std::mem::take(&mut self.drawing);
        let closed = self.tool == Tool::Polygon;
        if pts.len() >= if closed { 3 } else { 2 } {
            self.edit(|d| doc::add_polyline(&mut d.pslg, &pts, closed, snap_r));
        }
    }

    fn delete_selection(&mut self) {
        match self.selection.take() {
            Some(Selection::Vertex(v)) => self.edit(|d| doc::delete_vertex(&mut d.pslg, v)),
            Some(Selection::Segment(s)) => self.edit(|d| doc::delete_segment(&mut d.pslg, s)),
            Some(Selection::Hole(h)) => self.edit(|d| {
                if h < d.pslg.holes.len() {
                    d.pslg.holes.remove(h);
                }
            }),
            None => {}
        }
    }

    fn status(&self, ui: &mut egui::Ui) {
        if let Some(m) = &self.message {
            ui.label(RichText::new(m).small());
        }
        match &self.timeline {
            Ok(t) => match t.last_event() {
                Some(ev) => {
                    ui.label(RichText::new(ev.pseudocode_line()).weak());
                    ui.label(ev.describe());
                }
                None => {
                    ui.label("The constrained Delaunay triangulation of the input. Press Step.");
                }
            },
            Err(e) => {
                ui.label(RichText::new(format!("Input error: {e}")).color(colors::ERROR));
            }
        }
    }

    /// Keyboard shortcuts: -> step, Shift+-> step ×N, <- back, Home reset, End run to the end,
    /// K play/pause, Ctrl+Z undo, Ctrl+Shift+Z redo, Delete, Enter, Esc, 1–5 tools.
    fn shortcuts(&mut self, ui: &egui::Ui) {
        if self.settings.editable {
            self.edit_shortcuts(ui);
        }
        self.step_shortcuts(ui);
    }

    fn edit_shortcuts(&mut self, ui: &egui::Ui) {
        let (undo, redo) = ui.input_mut(|i| {
            let redo = i.consume_key(Modifiers::COMMAND | Modifiers::SHIFT, Key::Z);
            (i.consume_key(Modifiers::COMMAND, Key::Z), redo)
        });
        if redo {
            self.redo();
        } else if undo {
            self.undo();
        }
        let (del, enter, esc, tool) = ui.input_mut(|i| {
            let m = Modifiers::NONE;
            let tool = [
                Key::Num1,
                Key::Num2,
                Key::Num3,
                Key::Num4,
                Key::Num5,
                Key::Num6,
            ]
            .iter()
            .position(|&k| i.consume_key(m, k));
            (
                i.consume_key(m, Key::Delete) || i.consume_key(m, Key::Backspace),
                i.consume_key(m, Key::Enter),
                i.consume_key(m, Key::Escape),
                tool,
            )
        });
        if let Some(k) = tool {
            self.set_tool(Tool::ALL[k].0);
        }
        if del {
            self.delete_selection();
        }
        if enter {
            self.finish_drawing(8.0 / self.view.scale);
        }
        if esc {
            self.drawing.clear();
            self.selection = None;
            self.running = false;
            self.playing = false;
        }
    }

    fn step_shortcuts(&mut self, ui: &egui::Ui) {
        let Ok(t) = &mut self.timeline else {
            return;
        };
        // Count every press: several can arrive within one frame.
        let (step, many, back, reset, end, play) = ui.input_mut(|i| {
            let m = Modifiers::NONE;
            (
                i.count_and_consume_key(m, Key::ArrowRight) + i.count_and_consume_key(m, Key::N),
                i.count_and_consume_key(Modifiers::SHIFT, Key::ArrowRight),
                i.count_and_consume_key(m, Key::ArrowLeft) + i.count_and_consume_key(m, Key::B),
                i.count_and_consume_key(m, Key::Home) > 0,
                i.count_and_consume_key(m, Key::End) > 0,
                i.count_and_consume_key(m, Key::K) > 0,
            )
        });
        for _ in 0..step + many * self.step_n as usize {
            t.step();
        }
        for _ in 0..back {
            t.back();
        }
        if reset {
            t.seek(0);
        }
        if end {
            self.running = true;
        }
        if play {
            self.playing = !self.playing;
        }
    }

    /// Play and Run to end advance in slices per frame, so the UI stays responsive.
    fn advance(&mut self, ui: &egui::Ui) {
        let Ok(t) = &mut self.timeline else {
            return;
        };
        if self.to_breakpoint {
            let bps = self.breakpoints.list();
            let start = web_time::Instant::now();
            let mut stop = bps.is_empty();
            while !stop && start.elapsed().as_secs_f64() < 0.012 {
                for _ in 0..64 {
                    let ev = t.step();
                    let r = t.current();
                    if bps.iter().any(|b| b.hit(r, r.steps(), &ev)) {
                        self.message = Some(format!(
                            "Breakpoint at step {}: {}",
                            r.steps(),
                            ev.describe()
                        ));
                        stop = true;
                        break;
                    }
                    if let refinery_engine::Event::Finished(_) = ev {
                        self.message = Some("No breakpoint hit before the end.".into());
                        stop = true;
                        break;
                    }
                }
            }
            if stop {
                self.to_breakpoint = false;
            }
            ui.ctx().request_repaint();
        } else if self.running {
            let start = web_time::Instant::now();
            while !t.current().is_done() && start.elapsed().as_secs_f64() < 0.012 {
                for _ in 0..64 {
                    if let refinery_engine::Event::Finished(_) = t.step() {
                        break;
                    }
                }
            }
            if t.current().is_done() {
                self.running = false;
            }
            ui.ctx().request_repaint();
        } else if self.playing {
            let dt = ui.input(|i| i.stable_dt).min(0.1) as f64;
            self.play_acc += dt * self.speed;
            let n = self.play_acc.floor() as usize;
            self.play_acc -= n as f64;
            for _ in 0..n {
                if let refinery_engine::Event::Finished(_) = t.step() {
                    self.playing = false;
                    break;
                }
            }
            ui.ctx().request_repaint();
        }
    }

    /// Saves the document now if it changed (before the refinement that follows the edit
    /// runs), so a crash or a reload never loses the drawing.
    fn save_now(&mut self, frame: Option<&mut eframe::Frame>) {
        if !self.dirty || !self.settings.persist {
            self.dirty = false;
            return;
        }
        if let Some(storage) = frame.and_then(|f| f.storage_mut()) {
            eframe::set_value(storage, STORAGE_KEY, &self.doc);
            storage.flush();
        }
        self.dirty = false;
    }

    /// The whole UI (also driven by tests).
    pub fn ui_root(&mut self, ui: &mut egui::Ui) {
        if self.panic_requested {
            panic!("refinery: panic requested for testing");
        }
        self.frames += 1;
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
        self.advance(ui);
        egui::Panel::top("controls").show(ui, |ui| self.controls(ui));
        egui::Panel::bottom("status").show(ui, |ui| self.status(ui));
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
        self.share_window(ui);
        self.report_events();
        let snap = self.snapshot();
        if let Ok(mut g) = self.shared.snapshot.lock() {
            *g = snap.clone();
        }
        export::publish(snap);
    }

    fn share_window(&mut self, ui: &mut egui::Ui) {
        let Some((link, snippet)) = self.share.clone() else {
            return;
        };
        let mut open = true;
        egui::Window::new("Share")
            .open(&mut open)
            .default_width(520.0)
            .show(ui.ctx(), |ui| {
                ui.label("A link to this drawing and these settings:");
                let mut l = link.clone();
                ui.add(
                    egui::TextEdit::multiline(&mut l)
                        .desired_rows(2)
                        .desired_width(f32::INFINITY),
                );
                if ui.button("Copy link").clicked() {
                    ui.ctx().copy_text(link.clone());
                }
                ui.label("The snippet to paste into a course page:");
                let mut s = snippet.clone();
                ui.add(
                    egui::TextEdit::multiline(&mut s)
                        .desired_rows(4)
                        .desired_width(f32::INFINITY),
                );
                if ui.button("Copy snippet").clicked() {
                    ui.ctx().copy_text(snippet.clone());
                }
            });
        if !open {
            self.share = None;
        }
    }

    /// The canvas rectangle (screen points) of the last frame.
    pub fn canvas_rect(&self) -> Rect {
        self.canvas_rect
    }

    /// Is the document waiting to be saved? (For tests of persistence.)
    pub fn needs_save(&self) -> bool {
        self.dirty
    }
}

/// The vertices and segments an input error names (drawn in red).
#[derive(Default)]
struct Culprit {
    vertices: Vec<usize>,
    segments: Vec<usize>,
}

fn culprit_of(msg: &str) -> Culprit {
    // Messages name "vertex N" and "segment N" (see `InputError`).
    let mut c = Culprit::default();
    let words: Vec<&str> = msg
        .split(|ch: char| !ch.is_alphanumeric())
        .filter(|w| !w.is_empty())
        .collect();
    for w in words.windows(2) {
        if let Ok(n) = w[1].parse::<usize>() {
            match w[0] {
                "vertex" | "vertices" => c.vertices.push(n),
                "segment" | "segments" => c.segments.push(n),
                _ => {}
            }
        }
    }
    c
}

impl eframe::App for RefineryApp {
    fn ui(&mut self, ui: &mut egui::Ui, frame: &mut eframe::Frame) {
        #[cfg(target_arch = "wasm32")]
        {
            self.base_url = frame.info().web_info.location.url.clone();
        }
        self.ui_root(ui);
        self.save_now(Some(frame));
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        if self.settings.persist {
            eframe::set_value(storage, STORAGE_KEY, &self.doc);
        }
    }

    #[cfg(target_arch = "wasm32")]
    fn raw_input_hook(&mut self, ctx: &egui::Context, raw_input: &mut egui::RawInput) {
        if let Some(c) = &self.canvas_element {
            crate::web::fit_backing_store(c, ctx, raw_input);
        }
    }

    fn persist_egui_memory(&self) -> bool {
        self.settings.persist
    }

    #[cfg(target_arch = "wasm32")]
    fn as_any_mut(&mut self) -> Option<&mut dyn std::any::Any> {
        Some(&mut *self)
    }
}

/// The flow graph of Figs. 13/17 drawn: three nodes, an arrow per observed parent → child
/// relation with its count, smallest and median ratio, and the paper's multiplier; a
/// diminishing cycle (product of smallest ratios below one) in red.
fn flow_graph_ui(ui: &mut egui::Ui, g: &refinery_engine::debug::FlowGraph, r: &Refiner) {
    let w = ui.available_width().min(320.0);
    let (resp, painter) = ui.allocate_painter(egui::vec2(w, 210.0), Sense::hover());
    let rect = resp.rect;
    let names = ["input", "segment", "free"];
    let pos = [
        rect.center_top() + egui::vec2(0.0, 22.0),
        rect.left_bottom() + egui::vec2(44.0, -28.0),
        rect.right_bottom() + egui::vec2(-44.0, -28.0),
    ];
    let in_cycle = |i: usize, j: usize| {
        g.diminishing
            .iter()
            .any(|c| c.windows(2).any(|w| w[0] == i && w[1] == j))
    };
    let font = egui::FontId::proportional(10.5);
    for i in 0..3 {
        for j in 0..3 {
            let a = &g.arrows[i][j];
            if a.count == 0 {
                continue;
            }
            let color = if in_cycle(i, j) {
                Color32::from_rgb(210, 40, 40)
            } else {
                Color32::from_rgb(90, 100, 130)
            };
            let mult = refinery_engine::debug::paper_multiplier(i, j, r).unwrap_or_default();
            let label = format!(
                "{} · min {:.2} · med {:.2} · {mult}",
                a.count, a.min_ratio, a.median_ratio
            );
            if i == j {
                // A loop above or beside the node.
                let c = pos[i] + egui::vec2(0.0, if i == 0 { -12.0 } else { 22.0 });
                painter.circle_stroke(c, 10.0, Stroke::new(1.5, color));
                painter.text(
                    c + egui::vec2(0.0, 12.0),
                    egui::Align2::CENTER_TOP,
                    label,
                    font.clone(),
                    color,
                );
            } else {
                let (p, q) = (pos[i], pos[j]);
                let d = (q - p).normalized();
                let n = egui::vec2(-d.y, d.x) * 6.0; // the two directions side by side
                let (a0, b0) = (p + d * 26.0 + n, q - d * 26.0 + n);
                painter.arrow(a0, b0 - a0, Stroke::new(1.5, color));
                let mid = a0 + (b0 - a0) * 0.5 + n * 1.6;
                painter.text(mid, egui::Align2::CENTER_CENTER, label, font.clone(), color);
            }
        }
    }
    for (i, name) in names.iter().enumerate() {
        painter.circle_filled(pos[i], 20.0, Color32::from_rgb(235, 238, 245));
        painter.circle_stroke(pos[i], 20.0, Stroke::new(1.0, Color32::DARK_GRAY));
        painter.text(
            pos[i],
            egui::Align2::CENTER_CENTER,
            *name,
            egui::FontId::proportional(11.0),
            Color32::BLACK,
        );
    }
    if !g.diminishing.is_empty() {
        ui.label(
            RichText::new("A cycle with product below one: radii are diminishing (§6.2).")
                .color(Color32::from_rgb(210, 40, 40)),
        );
    }
}

/// Insertion radius of every Steiner vertex by the step that inserted it (log scale), with the
/// smallest so far; a click returns the step under the pointer.
fn radius_plot(ui: &mut egui::Ui, r: &Refiner) -> Option<u64> {
    let mut pts: Vec<[f64; 2]> = Vec::new();
    let mut low: Vec<[f64; 2]> = Vec::new();
    let mut min = f64::INFINITY;
    let mut infos: Vec<(u64, f64)> = r
        .vertex_infos()
        .iter()
        .filter(|v| v.step > 0 && v.radius > 0.0 && v.radius.is_finite())
        .map(|v| (v.step, v.radius))
        .collect();
    infos.sort_by_key(|x| x.0);
    let stride = (infos.len() / 5000).max(1);
    for (i, &(step, rad)) in infos.iter().enumerate() {
        min = min.min(rad);
        if i % stride == 0 {
            pts.push([step as f64, rad.log10()]);
            low.push([step as f64, min.log10()]);
        }
    }
    let resp = egui_plot::Plot::new("radii")
        .height(150.0)
        .allow_drag(false)
        .allow_scroll(false)
        .x_axis_label("step")
        .y_axis_label("log10 radius")
        .show(ui, |pu| {
            pu.points(egui_plot::Points::new("insertion radius", pts).radius(1.5));
            pu.line(egui_plot::Line::new("smallest so far", low));
            if pu.response().clicked() {
                pu.pointer_coordinate().map(|p| p.x.max(0.0).round() as u64)
            } else {
                None
            }
        });
    resp.inner
}
