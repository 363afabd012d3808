//! The canvas: drawing the mesh and the overlays (through [`crate::canvas`]), pan and zoom,
//! and the tools' input (draw, select, move, delete, inspect).

use super::*;

/// While a run to the end is in progress, the mesh is tessellated again at most this often
/// (seconds); the status line and the step counter follow every frame.
const RUN_REDRAW_SECS: f64 = 0.5;
/// A run to the end redraws the mesh only once it has lasted this long (seconds): a shorter
/// run is shown when it ends, as the engine alone would give it, and its step counter moves
/// meanwhile. (In software WebGL one redraw of a 1e6-triangle mesh blocks for a few hundred
/// milliseconds in `texImage2D`: a run of 1.4 s of engine time took 1.9-2.3 s with its
/// redraws.)
const RUN_FIRST_REDRAW_SECS: f64 = 2.0;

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
            "Click a face to flip it: a hole marker is placed (the face is not meshed), or a face's markers are removed (5)",
        ),
        (
            Tool::Inspect,
            "Inspect",
            "Click a vertex for its ancestry (Fig. 11), a triangle for why it is still bad (6)",
        ),
    ];
}

/// What the Inspect tool points at.
#[derive(Clone, Debug, PartialEq)]
pub(super) enum Inspected {
    Vertex(VertexId),
    Triangle([VertexId; 3]),
}

impl RefineryApp {
    pub(super) fn canvas(&mut self, ui: &mut egui::Ui) {
        // One id for the canvas whether the panels are laid out or held (still_frames.rs).
        let rect = Rect::from_min_size(ui.available_rect_before_wrap().min, ui.available_size());
        ui.advance_cursor_after_rect(rect);
        let resp = ui.interact(
            rect,
            egui::Id::unique(super::still_frames::CANVAS_ID),
            Sense::click_and_drag(),
        );
        let painter = ui.painter_at(rect);
        self.canvas_rect = rect;
        // Fit the drawing to the canvas when asked, and again while the canvas changes size
        // before the user has moved the view (egui sizes the panels over the first frames).
        if !self.fitted || (self.fit_rect != Some(rect) && !self.view_moved) {
            if let Some(v) = self.resume_view.take().filter(|_| !self.fitted) {
                // A parked widget back: the view it had (park.rs).
                self.view = v;
                self.view_moved = true;
            } else {
                if let Some((lo, hi)) = self.doc.pslg.bbox() {
                    self.view.fit(rect, lo, hi);
                }
                if !self.fitted {
                    self.view_moved = false;
                }
            }
            self.fitted = true;
            self.fit_rect = Some(rect);
        }
        let before = (self.view.center, self.view.scale);
        // Two fingers: pinch-zoom around the fingers and pan with them (and nothing else).
        // Only while the widget is in use: otherwise the page keeps its gestures.
        let multi = ui
            .input(|i| i.multi_touch())
            .filter(|m| rect.contains(m.center_pos) || resp.is_pointer_button_down_on());
        if let Some(m) = multi {
            if self.engaged() {
                self.view.pan(m.translation_delta);
                self.view.zoom_at(rect, m.center_pos, m.zoom_delta as f64);
            }
        }
        // Pan: middle or right drag, space + drag, a drag on empty space with Select, or a
        // drag (one finger) with a drawing tool, whose taps draw.
        let space = ui.input(|i| i.key_down(Key::Space));
        let pan_button = resp.dragged_by(egui::PointerButton::Middle)
            || resp.dragged_by(egui::PointerButton::Secondary)
            || (space && resp.dragged_by(egui::PointerButton::Primary));
        let primary_pan =
            resp.dragged_by(egui::PointerButton::Primary) && !space && self.dragging.is_none();
        if multi.is_none() && self.engaged() && (pan_button || primary_pan) {
            self.view.pan(resp.drag_delta());
        }
        if let (Some(pos), None, true) = (resp.hover_pos(), multi, self.engaged()) {
            let (scroll, zoom) = ui.input(|i| (i.smooth_scroll_delta().y, i.zoom_delta()));
            let factor = zoom as f64 * (scroll as f64 / 200.0).exp();
            if factor != 1.0 {
                self.view.zoom_at(rect, pos, factor);
            }
        }
        let moved = (self.view.center, self.view.scale) != before;
        if moved {
            self.view_moved = true;
            self.run_view_moved |= self.player.is_running();
        }
        // A pan or zoom of the view (not a drag of a vertex): the next frame may hold the
        // panels (still_frames.rs).
        self.view_gesture =
            self.dragging.is_none() && (multi.is_some() || pan_button || primary_pan || moved);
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
        if multi.is_none()
            && resp.clicked_by(egui::PointerButton::Primary)
            && self.exercise_wants_click()
        {
            // Exercise mode: a click answers the question waiting (a point, a subsegment).
            if let Some(pos) = resp.interact_pointer_pos() {
                self.exercise_click(self.view.to_world(rect, pos), 12.0 * px);
            }
        } else if !space && self.settings.editable && multi.is_none() {
            // A finger held still sends no events: keep drawing frames, so that the long
            // press is noticed when it is one (egui decides by its clock).
            if resp.is_pointer_button_down_on() && ui.input(|i| i.any_touches()) {
                ui.ctx()
                    .request_repaint_after(std::time::Duration::from_millis(100));
            }
            if resp.long_touched() {
                // A long press selects what is under the finger, whatever the tool.
                if let Some(pos) = resp.interact_pointer_pos().or(resp.hover_pos()) {
                    self.select_at(self.view.to_world(rect, pos), 8.0 * px);
                }
            } else {
                self.tool_input(&resp, rect, px, &to_world);
            }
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
        match &self.player.timeline {
            Ok(t) => {
                let r = t.current();
                // While running to the end, the drawing follows at a low rate: at most every
                // RUN_REDRAW_SECS, or nine times what the last rebuild's frame cost beyond
                // the engine's slice (with its upload: at 1e6 triangles in software WebGL
                // that is about a second, where building the data alone is a tenth of it).
                let running = self.player.is_running();
                // (Not once the user pans or zooms: then the mesh reached is drawn, on the
                // GPU by its size.)
                let early = !self.run_view_moved
                    && self
                        .run_since
                        .is_some_and(|t| t.elapsed().as_secs_f64() < RUN_FIRST_REDRAW_SECS);
                let max_age = running.then_some(if early {
                    f64::INFINITY
                } else {
                    RUN_REDRAW_SECS.max(9.0 * self.redraw_cost)
                });
                let built = (self.gpu.built_at(), self.cache.built_at());
                // Large meshes on the GPU (buffers uploaded once per change), the rest as one
                // cached epaint mesh.
                // Until a run redraws (its first RUN_FIRST_REDRAW_SECS) the mesh stays as it
                // was drawn before the run: switching to the GPU when the mesh passes
                // GPU_TRIANGLES would build and upload it at once (measured at 1e6: 5 MB of
                // textures after the first slice, then the GPU process rasterizing 322,000
                // stale triangles every frame, 270-690 ms between frames on this VM). So is
                // the CPU path's tessellation, placed anew if the canvas or the view moves
                // (the status line wraps differently once the run begins): a new one of the
                // growing mesh would cost a long frame, and hold ~70 MB at 300,000 triangles.
                // Once the user pans or zooms (run_view_moved) the rule ends: the mesh
                // reached is drawn, on the GPU by its size.
                use crate::canvas::GpuMode;
                let by_size = r.mesh().num_triangles() >= crate::canvas::GPU_TRIANGLES;
                let kept = self.draw_path == "mesh" && self.cache.holds(self.version, shading);
                let gpu = self.has_gl
                    && self.gpu.failed().is_none()
                    && match self.settings.gpu {
                        GpuMode::On => true,
                        GpuMode::Off => false,
                        GpuMode::Auto if running && early => {
                            !kept && (by_size || self.draw_path == "gpu")
                        }
                        GpuMode::Auto => by_size,
                    };
                self.draw_path = if gpu { "gpu" } else { "mesh" };
                if gpu {
                    self.cache.release();
                }
                painter.add(if gpu {
                    self.gpu.shape(
                        r,
                        rect,
                        &self.view,
                        self.version,
                        shading,
                        lfs.as_ref(),
                        max_age,
                    )
                } else {
                    // A pan or zoom by the user in this frame draws the mesh reached on the
                    // CPU path (a young tessellation placed anew would show blank where its
                    // culled triangles were, and scale its edges' widths); the GPU path's
                    // view is a uniform.
                    self.cache.shape(
                        r,
                        rect,
                        &self.view,
                        self.version,
                        shading,
                        lfs.as_ref(),
                        max_age.filter(|_| !moved),
                    )
                });
                if running && built != (self.gpu.built_at(), self.cache.built_at()) {
                    self.redraw_measure = true;
                }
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
                if let Some(q) = self
                    .player
                    .exercise
                    .as_ref()
                    .and_then(|x| x.awaiting.as_ref())
                {
                    painter.extend(exercise_panel::question_shapes(r, q, rect, &self.view));
                }
            }
            Err(e) => {
                // Draw the input so the user sees what is wrong, the culprit in red.
                let culprit = &self.culprit;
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
        if let (Some(Inspected::Vertex(v)), Ok(t)) = (&self.inspected, &self.player.timeline) {
            painter.extend(crate::canvas::ancestry_shapes(
                t.current(),
                *v,
                rect,
                &self.view,
            ));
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
        // The faces holes by nesting decided are holes: a ringed mark in each (the Hole
        // tool turns them into hole points and flips the face clicked).
        for h in &self.nesting_holes {
            let p = self.view.to_screen(rect, *h);
            let s = Stroke::new(1.5, colors::DRAWING);
            painter.circle_stroke(p, 7.0, s);
            painter.line_segment([p - egui::vec2(4.0, 4.0), p + egui::vec2(4.0, 4.0)], s);
            painter.line_segment([p - egui::vec2(4.0, -4.0), p + egui::vec2(4.0, -4.0)], s);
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
    pub(super) fn tool_input(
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
                // The face around the click flips: its hole points go, or one is placed.
                // With holes by nesting, the holes it found become hole points first (so a
                // face it decided is a hole can be meshed), and holes=auto goes off.
                let nesting = std::mem::take(&mut self.nesting_holes);
                let was_auto = self.doc.params.holes_auto;
                self.edit(|d| {
                    if d.params.holes_auto {
                        d.pslg.holes.extend(nesting);
                        d.params.holes_auto = false;
                    }
                    match refinery_engine::faces::flip(&d.pslg, w) {
                        Ok(holes) => d.pslg.holes = holes,
                        Err(_) => d.pslg.holes.push(w),
                    }
                });
                if was_auto {
                    self.message = Some(
                        "The holes found by nesting are hole points now (holes by nesting is \
                         off), and the face clicked flipped."
                            .into(),
                    );
                }
            }
            Tool::Inspect if primary_click => {
                if let Ok(t) = &self.player.timeline {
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
                    self.select_at(raw, snap_r);
                }
            }
            _ => {}
        }
    }

    /// Selects the vertex, else the hole, else the segment within `r` of `p`.
    fn select_at(&mut self, p: Point, r: f64) {
        let g = &self.doc.pslg;
        self.selection = doc::nearest_vertex(g, p, r)
            .map(Selection::Vertex)
            .or_else(|| doc::nearest_hole(g, p, r).map(Selection::Hole))
            .or_else(|| doc::nearest_segment(g, p, r).map(Selection::Segment));
    }

    pub(super) fn finish_drawing(&mut self, snap_r: f64) {
        let pts = std::mem::take(&mut self.drawing);
        let closed = self.tool == Tool::Polygon;
        if pts.len() >= if closed { 3 } else { 2 } {
            self.edit(|d| doc::add_polyline(&mut d.pslg, &pts, closed, snap_r));
        }
    }

    pub(super) fn delete_selection(&mut self) {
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
}
