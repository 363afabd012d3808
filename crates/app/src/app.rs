//! The main window: parameters on the left, step controls on top, the canvas in the middle,
//! the explanation of the current step at the bottom.

use crate::canvas::{event_shapes, MeshCache, View};
use crate::export::{self, StateSnapshot, ViewSnapshot};
use egui::{Color32, RichText, Sense};
use refinery_engine::{
    Encroachment, InteriorBound, Params, Pslg, QueueOrder, RadiusRule, Refiner, TerminatorOptions,
    Timeline,
};
use serde::{Deserialize, Serialize};

/// What the user made and what is saved: the PSLG and the parameters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Document {
    pub pslg: Pslg,
    pub params: Params,
}

impl Default for Document {
    fn default() -> Self {
        Document {
            pslg: Pslg::square_with_hole(),
            params: Params {
                min_angle: 25.0,
                max_area: Some(0.01),
                max_steiner: Some(200_000),
                ..Params::default()
            },
        }
    }
}

const STORAGE_KEY: &str = "refinery.document";

/// The app.
pub struct RefineryApp {
    pub doc: Document,
    timeline: Result<Timeline, String>,
    view: View,
    fitted: bool,
    cache: MeshCache,
    version: u64,
    frames: u64,
    panic_requested: bool,
    /// Live vertex count of the mesh shown, for (document version, step): counting is O(n),
    /// so it is redone only when either changes, not every frame.
    vertex_count: Option<((u64, u64), usize)>,
}

impl RefineryApp {
    /// Starts with the saved document, if any, else the sample.
    pub fn new(cc: &eframe::CreationContext<'_>) -> Self {
        let _ = export::context().set(cc.egui_ctx.clone());
        let doc = cc
            .storage
            .and_then(|s| eframe::get_value::<Document>(s, STORAGE_KEY))
            .unwrap_or_default();
        Self::with_document(doc)
    }

    pub fn with_document(doc: Document) -> Self {
        let mut app = RefineryApp {
            doc,
            timeline: Err(String::new()),
            view: View::default(),
            fitted: false,
            cache: MeshCache::default(),
            version: 0,
            frames: 0,
            panic_requested: false,
            vertex_count: None,
        };
        app.rebuild();
        app
    }

    /// Recomputes the CDT from the document (after any change of input or parameters).
    pub fn rebuild(&mut self) {
        self.version += 1;
        self.timeline = Refiner::new(&self.doc.pslg, self.doc.params.clone())
            .map(Timeline::new)
            .map_err(|e| e.to_string());
    }

    pub fn timeline(&self) -> Option<&Timeline> {
        self.timeline.as_ref().ok()
    }

    pub fn view(&self) -> View {
        self.view
    }

    /// Makes the next frame panic (to test the page's panic display).
    pub fn request_panic(&mut self) {
        self.panic_requested = true;
    }

    fn snapshot(&mut self) -> StateSnapshot {
        let mut s = StateSnapshot {
            started: true,
            panicked: false,
            view: ViewSnapshot {
                center_x: self.view.center[0],
                center_y: self.view.center[1],
                scale: self.view.scale,
            },
            input_vertices: self.doc.pslg.vertices.len(),
            input_segments: self.doc.pslg.segments.len(),
            min_angle_param: self.doc.params.min_angle,
            frames: self.frames,
            ..Default::default()
        };
        match &self.timeline {
            Ok(t) => {
                let r = t.current();
                let key = (self.version, t.position());
                s.vertices = match self.vertex_count {
                    Some((k, n)) if k == key => n,
                    _ => {
                        let n = r
                            .mesh()
                            .vert_edge
                            .iter()
                            .filter(|&&e| e != u32::MAX)
                            .count();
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
                }
            }
            Err(e) => s.error = Some(e.clone()),
        }
        s
    }

    fn controls(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            ui.heading("Refinery");
            ui.separator();
            let Ok(t) = &mut self.timeline else {
                return;
            };
            if ui
                .button("Reset")
                .on_hover_text("Back to the CDT")
                .clicked()
            {
                t.seek(0);
            }
            if ui
                .button("Back")
                .on_hover_text("One step back (←)")
                .clicked()
            {
                t.back();
            }
            if ui.button("Step").on_hover_text("One step (→)").clicked() {
                t.step();
            }
            if ui.button("Step ×10").clicked() {
                for _ in 0..10 {
                    t.step();
                }
            }
            if ui.button("Run to end").on_hover_text("End").clicked() {
                t.run();
            }
            ui.separator();
            ui.label(format!(
                "step {} · {} triangles",
                t.position(),
                t.current().mesh().num_triangles()
            ));
        });
    }

    fn parameters(&mut self, ui: &mut egui::Ui) {
        ui.heading("Parameters");
        let mut changed = false;
        let p = &mut self.doc.params;
        changed |= ui
            .add(egui::Slider::new(&mut p.min_angle, 0.0..=40.0).text("minimum angle (°)"))
            .changed();
        let b = refinery_engine::geometry::ratio_bound_for_angle(p.min_angle);
        ui.label(format!("B = {b:.3} (circumradius / shortest edge)"));
        let mut use_area = p.max_area.is_some();
        if ui.checkbox(&mut use_area, "maximum area").changed() {
            p.max_area = if use_area { Some(0.01) } else { None };
            changed = true;
        }
        if let Some(a) = &mut p.max_area {
            changed |= ui
                .add(
                    egui::Slider::new(a, 1e-5..=1.0)
                        .logarithmic(true)
                        .text("area"),
                )
                .changed();
        }
        ui.label("Encroachment");
        changed |= ui
            .radio_value(
                &mut p.encroachment,
                Encroachment::DiametralCircle,
                "diametral circles",
            )
            .changed();
        changed |= ui
            .radio_value(
                &mut p.encroachment,
                Encroachment::DiametralLens,
                "diametral lenses",
            )
            .changed();
        changed |= ui
            .radio_value(&mut p.encroachment, Encroachment::Chew, "Chew's rule (§4)")
            .on_hover_text(
                "A subsegment is encroached only when a skinny triangle's circumcenter lies \
                 beyond it; free vertices in its diametral circle are deleted first",
            )
            .changed();
        ui.label("Small angles");
        let mut term = p.terminator.is_some();
        if ui
            .checkbox(&mut term, "the Terminator (§6.3)")
            .on_hover_text(
                "Concentric shells plus SPLITPERMITTED: splits at small input angles that \
                 would create shorter edges are declined",
            )
            .changed()
        {
            p.terminator = term.then(TerminatorOptions::default);
            changed = true;
        }
        if let Some(o) = &mut p.terminator {
            ui.horizontal_wrapped(|ui| {
                for (flag, name, tip) in [
                    (
                        &mut o.a,
                        "A",
                        "r_min ≥ d: no edge shorter than an existing one",
                    ),
                    (&mut o.b, "B", "the triangle is too large"),
                    (&mut o.c, "C", "the length is not a power of two"),
                    (&mut o.d, "D", "a cluster at each end"),
                    (&mut o.e, "E", "a shorter subsegment in the cluster"),
                    (&mut o.f, "F", "no ancestor on the same segment"),
                ] {
                    changed |= ui.checkbox(flag, name).on_hover_text(tip).changed();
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
                changed = true;
            }
        } else {
            changed |= ui
                .checkbox(&mut p.shells, "concentric shells (§6.2)")
                .on_hover_text(
                    "Split subsegments at small input angles on power-of-two shells, and \
                     leave triangles whose small angle is an input angle alone",
                )
                .changed();
        }
        changed |= ui
            .checkbox(&mut p.corner_lop, "corner-lopping (§6.1)")
            .on_hover_text(
                "Cut small input angles off with shields of radius lfs/3, fill with fans",
            )
            .changed();
        ui.label("Splitting");
        changed |= ui
            .checkbox(&mut p.range_restricted, "range-restricted lengths (§7.3)")
            .changed();
        changed |= ui
            .checkbox(&mut p.offcenter, "off-centers (Üngör)")
            .on_hover_text("Insert the off-center when it is nearer the shortest edge")
            .changed();
        ui.horizontal(|ui| {
            ui.label("interior bound (§7.2)");
            egui::ComboBox::from_id_salt("interior")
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
                        changed |= ui.selectable_value(&mut p.interior, v, name).changed();
                    }
                });
        });
        ui.label("Queue order");
        for (q, name) in [
            (QueueOrder::Buckets, "64 buckets"),
            (QueueOrder::Heap, "heap (worst first)"),
            (QueueOrder::Fifo, "FIFO"),
        ] {
            changed |= ui.radio_value(&mut p.queue, q, name).changed();
        }
        if changed {
            self.rebuild();
        }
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
        ui.separator();
        if ui.button("Sample: square with a hole").clicked() {
            self.doc.pslg = Pslg::square_with_hole();
            self.fitted = false;
            self.rebuild();
        }
        if ui.button("Fit view").clicked() {
            self.fitted = false;
        }
    }

    fn canvas(&mut self, ui: &mut egui::Ui) {
        let (resp, painter) = ui.allocate_painter(ui.available_size(), Sense::click_and_drag());
        let rect = resp.rect;
        if !self.fitted {
            if let Some((lo, hi)) = self.doc.pslg.bbox() {
                self.view.fit(rect, lo, hi);
            }
            self.fitted = true;
        }
        if resp.dragged() {
            self.view.pan(resp.drag_delta());
        }
        if let Some(pos) = resp.hover_pos() {
            let (scroll, zoom) = ui.input(|i| (i.smooth_scroll_delta().y, i.zoom_delta()));
            let factor = zoom as f64 * (scroll as f64 / 200.0).exp();
            if factor != 1.0 {
                self.view.zoom_at(rect, pos, factor);
            }
        }
        painter.rect_filled(rect, 0.0, Color32::from_rgb(250, 250, 252));
        match &self.timeline {
            Ok(t) => {
                let r = t.current();
                painter.add(self.cache.shape(r, rect, &self.view, self.version));
                if let Some(ev) = t.last_event() {
                    for s in event_shapes(r, ev, rect, &self.view) {
                        painter.add(s);
                    }
                }
            }
            Err(_) => {
                // Draw the input so the user sees what is wrong.
                let pts: Vec<_> = self
                    .doc
                    .pslg
                    .vertices
                    .iter()
                    .map(|&p| self.view.to_screen(rect, p))
                    .collect();
                for s in &self.doc.pslg.segments {
                    if let (Some(a), Some(b)) = (pts.get(s[0]), pts.get(s[1])) {
                        painter.line_segment([*a, *b], egui::Stroke::new(1.5, Color32::RED));
                    }
                }
            }
        }
        if let Some(pos) = resp.hover_pos() {
            let w = self.view.to_world(rect, pos);
            painter.text(
                rect.left_bottom() + egui::vec2(6.0, -6.0),
                egui::Align2::LEFT_BOTTOM,
                format!("({:.6}, {:.6})", w.x, w.y),
                egui::FontId::monospace(12.0),
                Color32::DARK_GRAY,
            );
        }
    }

    fn status(&self, ui: &mut egui::Ui) {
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
                ui.label(RichText::new(format!("Input error: {e}")).color(Color32::RED));
            }
        }
    }

    /// Keyboard shortcuts: → or N step, ← or B back, Home reset, End run to the end.
    fn shortcuts(&mut self, ui: &egui::Ui) {
        let Ok(t) = &mut self.timeline else {
            return;
        };
        // Count every press: several can arrive within one frame.
        let (step, back, reset, end) = ui.input_mut(|i| {
            let m = egui::Modifiers::NONE;
            (
                i.count_and_consume_key(m, egui::Key::ArrowRight)
                    + i.count_and_consume_key(m, egui::Key::N),
                i.count_and_consume_key(m, egui::Key::ArrowLeft)
                    + i.count_and_consume_key(m, egui::Key::B),
                i.count_and_consume_key(m, egui::Key::Home) > 0,
                i.count_and_consume_key(m, egui::Key::End) > 0,
            )
        });
        for _ in 0..step {
            t.step();
        }
        for _ in 0..back {
            t.back();
        }
        if reset {
            t.seek(0);
        }
        if end {
            t.run();
        }
    }

    /// The whole UI (also driven by tests).
    pub fn ui_root(&mut self, ui: &mut egui::Ui) {
        if self.panic_requested {
            panic!("refinery: panic requested for testing");
        }
        self.frames += 1;
        if !ui.ctx().egui_wants_keyboard_input() {
            self.shortcuts(ui);
        }
        egui::Panel::top("controls").show(ui, |ui| self.controls(ui));
        egui::Panel::bottom("status").show(ui, |ui| self.status(ui));
        egui::Panel::left("parameters")
            .default_size(240.0)
            .show(ui, |ui| self.parameters(ui));
        egui::CentralPanel::no_frame().show(ui, |ui| self.canvas(ui));
        export::publish(self.snapshot());
    }
}

impl eframe::App for RefineryApp {
    fn ui(&mut self, ui: &mut egui::Ui, _frame: &mut eframe::Frame) {
        self.ui_root(ui);
    }

    fn save(&mut self, storage: &mut dyn eframe::Storage) {
        eframe::set_value(storage, STORAGE_KEY, &self.doc);
    }

    #[cfg(target_arch = "wasm32")]
    fn as_any_mut(&mut self) -> Option<&mut dyn std::any::Any> {
        Some(&mut *self)
    }
}
