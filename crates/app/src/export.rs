//! The state the page can read through `window.refinery.state()`: a small JSON snapshot
//! published by the app every frame. Tests read it instead of scraping pixels.
//!
//! Stable fields (relied on by the browser tests): `started`, `panicked`, `vertices`,
//! `triangles`, `step`. Others may be added.

use crate::canvas::Highlight;
use crate::stats::Stats;
use serde::Serialize;
use std::collections::BTreeMap;
use std::sync::{Mutex, OnceLock};

/// What the app shows right now.
#[derive(Clone, Debug, Default, Serialize, PartialEq)]
pub struct StateSnapshot {
    pub started: bool,
    /// Where the canvas drew the mesh in the last frame: `gpu` (vertex buffers and a paint
    /// callback) or `mesh` (one cached epaint mesh).
    pub draw: String,
    /// Triangles in the CPU path's cached tessellation (0 when none is held: the GPU path
    /// releases it).
    pub cpu_mesh_triangles: usize,
    /// CPU time of the previous frame in milliseconds (eframe's measure), if known.
    pub frame_cpu_ms: Option<f64>,
    /// Frames drawn with the panels held still during a pan or zoom (their picture from the
    /// gesture's first frame), and whether the last frame was one.
    pub still_frames: u64,
    pub still_last: bool,
    /// Why the last frame was not held (or `held`), and why the GL context cannot hold a
    /// picture, if it cannot.
    pub still_why: String,
    pub still_error: Option<String>,
    /// Why the GPU path could not be used (a shader error), if it failed.
    pub gpu_error: Option<String>,
    pub panicked: bool,
    /// Vertices in the mesh shown.
    pub vertices: usize,
    /// Triangles in the mesh shown.
    pub triangles: usize,
    /// Current step of the refinement (0 = the constrained Delaunay triangulation).
    pub step: u64,
    /// Steps known so far (the end, once run).
    pub known_steps: u64,
    pub done: bool,
    /// The rows of the log in view (first and last step, 1-based; `[0, 0]` when the log is
    /// not shown).
    pub log_rows: [usize; 2],
    /// The view: world point at the centre of the canvas and pixels per unit.
    pub view: ViewSnapshot,
    /// Input error shown to the user, if any.
    pub error: Option<String>,
    /// Kind and sentence of the last event.
    pub last_event_kind: Option<String>,
    pub last_event: Option<String>,
    /// PSLG size.
    pub input_vertices: usize,
    pub input_segments: usize,
    pub input_holes: usize,
    /// The drawing itself (what is saved), so tests can check that it survives.
    pub drawing: refinery_engine::Pslg,
    pub min_angle_param: f64,
    pub encroachment: String,
    /// The Terminator's enabled conditions, if it is on.
    pub terminator: Option<String>,
    pub frames: u64,
    /// The app's clock at this frame, in seconds (egui's input time): what its double-click
    /// detection measures, so tests can wait on it instead of sleeping.
    pub time: f64,
    /// The canvas rectangle in CSS pixels: `[x, y, width, height]`.
    pub canvas: [f32; 4],
    pub tool: String,
    /// Edits that can be undone.
    pub undo: usize,
    pub playing: bool,
    pub running: bool,
    /// The last event as the engine reports it (JSON of `Event`).
    pub last_event_data: Option<serde_json::Value>,
    /// What the canvas highlights for that event.
    pub highlight: Highlight,
    /// Statistics of the mesh shown.
    pub stats: Option<Stats>,
    /// Rectangles of the named controls, `[x, y, width, height]`, so browser tests can click
    /// the real widgets.
    pub widgets: BTreeMap<String, [f32; 4]>,
    /// Input repairs (merged duplicates, split crossings...).
    pub notes: Vec<String>,
    /// The last message shown (imports, exports).
    pub message: Option<String>,
    /// `"wide"` or `"compact"` (phones, tablets in portrait, narrow widgets).
    pub layout: crate::screen::Layout,
    /// The drawer open over the canvas in the compact layout: `"params"` or `"side"`.
    pub drawer: Option<crate::screen::Drawer>,
    /// Touch-sized controls.
    pub touch: bool,
    /// The widget takes the page's gestures (always for the full app; for an embedded widget
    /// after a tap or click on it, until the user interacts elsewhere on the page).
    pub engaged: bool,
    /// The status line's sentence, as the `aria-live` region announces it.
    pub announcement: String,
    /// What the Select tool or a long press selected: `{"Vertex": 3}`, `{"Segment": 0}`,
    /// `{"Hole": 0}`.
    pub selection: Option<crate::doc::Selection>,
    /// Why the last save of the drawing failed, while it has not succeeded since.
    pub save_error: Option<String>,
    /// What the Inspect tool shows: `{vertex, kind, ancestry}` or `{triangle, why}`.
    pub inspected: Option<serde_json::Value>,
    /// The Share window's texts, while it is open.
    pub share: Option<crate::authoring::ShareTexts>,
    /// Steps of the lesson being written in the Lessons tab.
    pub lesson_draft_steps: usize,
    /// The canvas's shading (`plain`, `quality`, `lfs`, `density`) and the overlays on
    /// (`radii`, `parents`, `kinds`, `rejected`).
    pub shading: String,
    pub overlays: Vec<String>,
    /// Exercise mode: `{kind, awaiting, asked, correct, max, prompt, step, last}`.
    pub exercise: Option<crate::exercise::ExerciseSnapshot>,
    /// The side panel's tab: `log`, `stats`, `debugger`, `lessons` or `legend`.
    pub side_tab: String,
    /// Once refinement has finished: how it ended (the Finished event's outcome).
    pub outcome: Option<String>,
    /// With a size field: the floor below which it is not followed.
    pub size_floor: Option<f64>,
    /// With holes by nesting (`holes=auto`): a point in each face nesting decided is a hole
    /// (drawn as hole marks; the Hole tool turns them into hole points and flips the face).
    pub nesting_holes: Vec<refinery_engine::Point>,
    /// The flattening tolerance for drawings opened next (a fraction of their diagonal), and
    /// whether the drawing shown was imported with it and can be imported again.
    pub import_tolerance: f64,
    pub reimportable: bool,
}

#[derive(Clone, Copy, Debug, Default, Serialize, PartialEq)]
pub struct ViewSnapshot {
    pub center_x: f64,
    pub center_y: f64,
    pub scale: f64,
}

fn cell() -> &'static Mutex<StateSnapshot> {
    static CELL: OnceLock<Mutex<StateSnapshot>> = OnceLock::new();
    CELL.get_or_init(|| Mutex::new(StateSnapshot::default()))
}

/// Publishes the snapshot of this frame.
pub fn publish(s: StateSnapshot) {
    if let Ok(mut g) = cell().lock() {
        *g = s;
    }
}

/// The latest snapshot.
pub fn snapshot() -> StateSnapshot {
    cell().lock().map(|g| g.clone()).unwrap_or_default()
}

/// The latest snapshot as JSON.
pub fn snapshot_json() -> String {
    serde_json::to_string(&snapshot()).unwrap_or_else(|_| "{}".into())
}

/// What one app instance shares with the outside (its `WebHandle`, the page's JavaScript):
/// several widgets on one page each have their own.
#[derive(Default)]
pub struct Shared {
    /// This instance's latest snapshot.
    pub snapshot: Mutex<StateSnapshot>,
    /// A file picked by the page, waiting to be imported.
    pub import: Mutex<Option<(String, String)>>,
    /// Commands from the JavaScript API, applied at the next frame.
    pub commands: Mutex<Vec<Command>>,
    /// Events (as JSON) since the page last took them, for subscribers.
    pub events: Mutex<Vec<String>>,
    /// Subscribers exist: record events.
    pub listening: std::sync::atomic::AtomicBool,
    pub ctx: OnceLock<egui::Context>,
    /// Not engaged (set by the embed loader until the widget is tapped or clicked): the
    /// page keeps its scroll, swipe and pinch gestures over the widget.
    pub disengaged: std::sync::atomic::AtomicBool,
    /// Results of IndexedDB writes and reads ([`crate::store`]), for the next frame.
    pub store: Mutex<Vec<crate::store::StoreResult>>,
    /// Where a parked widget was (JSON of `app::Resume`), for the app that starts next on
    /// this handle (set by the page before it starts).
    pub resume: Mutex<Option<String>>,
    /// Where the widget is, kept on every frame (so it is known even when its context or
    /// its runner is gone): the document's packed form by document version, and the rest
    /// (JSON of `app::Resume` without the document).
    pub resume_doc: Mutex<(u64, Option<String>)>,
    pub resume_rest: Mutex<String>,
    /// The page asked for a picture of the next frame (a widget about to be parked), and
    /// the picture once read.
    pub picture_wanted: std::sync::atomic::AtomicBool,
    pub picture: Mutex<Option<Picture>>,
}

pub use crate::canvas::Picture;

impl Shared {
    pub fn request_repaint(&self) {
        if let Some(c) = self.ctx.get() {
            c.request_repaint();
        }
    }

    /// Queues the result of an IndexedDB operation for the next frame.
    pub fn store_done(&self, r: crate::store::StoreResult) {
        if let Ok(mut g) = self.store.lock() {
            g.push(r);
        }
        self.request_repaint();
    }

    /// The IndexedDB results that arrived since the last call.
    pub fn take_store_results(&self) -> Vec<crate::store::StoreResult> {
        self.store
            .lock()
            .map(|mut g| std::mem::take(&mut *g))
            .unwrap_or_default()
    }

    pub fn push(&self, c: Command) {
        if let Ok(mut g) = self.commands.lock() {
            g.push(c);
        }
        self.request_repaint();
    }

    pub fn snapshot(&self) -> StateSnapshot {
        self.snapshot.lock().map(|g| g.clone()).unwrap_or_default()
    }
}

/// What the JavaScript API can ask of a widget.
#[derive(Clone, Debug, PartialEq)]
pub enum Command {
    /// Replace the PSLG by this text: a `.poly`, or a drawing (`format`: `poly`, `node`,
    /// `svg`, `dxf`, `geojson`; `None`: recognised by its first characters, else `.poly`).
    SetPoly {
        text: String,
        format: Option<String>,
    },
    /// Set parameters from embed options (JSON object of [`crate::embed::EmbedConfig`] fields).
    SetOptions(String),
    Step(u64),
    Back(u64),
    Seek(u64),
    Run,
    /// Stop a run or play where it is (the Cancel button).
    Cancel,
    Reset,
    Play(bool),
    /// What the canvas shows besides the mesh and the current step (a lesson step's
    /// highlight): the overlays named (`radii`, `parents`, `kinds`, `rejected`; the others
    /// off) and the shading, each when given.
    View {
        overlays: Option<crate::canvas::Overlays>,
        shading: Option<crate::canvas::Shading>,
    },
    /// An exercise's answer (parsed from `{x, y}`, `{segment: [a, b]}`, `"accept"`,
    /// `"reject"`).
    Answer(crate::exercise::Answer),
}

/// The page's `{view: {overlays: "radii,parents", shading: "quality"}}` (a lesson step's
/// highlight) as a command ([`crate::canvas::parse_view`]).
pub fn view_command(v: &serde_json::Value) -> Result<Command, String> {
    let crate::canvas::ViewSpec { overlays, shading } = crate::canvas::parse_view(v)?;
    Ok(Command::View { overlays, shading })
}
