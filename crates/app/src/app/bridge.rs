//! The bridge to the page: commands from the JavaScript API, events for subscribers, and the
//! state export behind `window.refinery.state()`.

use super::*;

/// Events waiting for the page to take them, at most.
const EVENT_BUFFER: usize = 50_000;

impl RefineryApp {
    /// What the canvas shows besides the mesh ([`Command::View`]: a lesson step's highlight, an
    /// embed's `data-overlays`/`data-shading`): the overlays named (the grid kept as it was)
    /// and the shading, each when given.
    pub(super) fn apply_view(
        &mut self,
        overlays: Option<crate::canvas::Overlays>,
        shading: Option<crate::canvas::Shading>,
    ) {
        if let Some(o) = overlays {
            self.overlays = crate::canvas::Overlays {
                grid: self.overlays.grid,
                ..o
            };
        }
        if let Some(s) = shading {
            self.shading = s;
        }
    }

    /// Applies the commands of the JavaScript API.
    pub(super) fn apply_commands(&mut self) {
        let cmds: Vec<Command> = self
            .shared
            .commands
            .lock()
            .map(|mut g| std::mem::take(&mut *g))
            .unwrap_or_default();
        self.commands_seen += cmds.len() as u64;
        for c in cmds {
            match c {
                // A format named by the page, else the text's first characters decide
                // (a drawing), else it is read as a .poly.
                Command::SetPoly { text, format } => {
                    let name = format.map_or("api".to_string(), |f| format!("api.{f}"));
                    self.import(&name, &text)
                }
                Command::SetOptions(json) => {
                    match EmbedConfig::from_json(&json).and_then(|c| {
                        let s = c.settings(&self.doc.params)?;
                        Ok((c, s))
                    }) {
                        Ok((c, mut s)) => {
                            // Options from the API change parameters and the PSLG only.
                            s.lesson = self.settings.lesson;
                            s.exercise = self.settings.exercise.clone();
                            s.show_params = self.settings.show_params;
                            s.show_side = self.settings.show_side;
                            s.show_tools = self.settings.show_tools;
                            s.editable = self.settings.editable;
                            s.persist = self.settings.persist;
                            // ...and where the mesh is drawn, when they name it.
                            if c.gpu.is_none() {
                                s.gpu = self.settings.gpu;
                            }
                            self.history.record(self.doc.clone());
                            self.apply_settings(s, Some(&c));
                        }
                        Err(e) => self.message = Some(e),
                    }
                }
                Command::Answer(a) => self.answer(a),
                Command::View { overlays, shading } => self.apply_view(overlays, shading),
                Command::Step(n) => self.player.step(n),
                Command::Back(n) => self.player.back(n),
                Command::Seek(n) => self.player.seek(n),
                Command::Run => self.player.run_to_end(),
                Command::Cancel => self.player.cancel(),
                Command::Reset => self.player.reset(),
                Command::Play(on) => self.player.play(on),
            }
        }
    }

    /// Hands the events of the steps taken since the last frame to subscribers.
    pub(super) fn report_events(&mut self) {
        let Ok(t) = &self.player.timeline else {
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
        if pos <= self.reported {
            self.reported = pos;
            return;
        }
        // Every step reaches the subscribers, in order: at most EVENT_BUFFER wait for the
        // page to take them (it does every 50 ms); the rest follow on later frames, so a long
        // run to the end loses none and a page that never takes them does not grow memory.
        let evs = t.events();
        let from = (self.reported as usize).min(evs.len());
        let mut to = (pos as usize).min(evs.len());
        if let Ok(mut g) = self.shared.events.lock() {
            to = to.min(from + EVENT_BUFFER.saturating_sub(g.len()));
            for (i, e) in evs[from..to].iter().enumerate() {
                let json = serde_json::json!({
                    "step": from + i + 1,
                    "kind": e.kind(),
                    "text": e.describe(),
                    "event": e,
                });
                g.push(json.to_string());
            }
        }
        self.reported = to as u64;
        if self.reported < pos {
            if let Some(ctx) = self.shared.ctx.get() {
                ctx.request_repaint_after(std::time::Duration::from_millis(50));
            }
        }
    }

    pub(super) fn snapshot(&mut self) -> StateSnapshot {
        // Statistics cost O(n) per step: computed while their tab is shown, not while a run
        // to the end changes the mesh every frame.
        let stats = if self.side == SideTab::Stats && !self.player.is_running() {
            self.stats().cloned()
        } else {
            None
        };
        let mut s = StateSnapshot {
            started: true,
            draw: self.draw_path.into(),
            cpu_mesh_triangles: self.cache.triangles(),
            frame_cpu_ms: self.frame_cpu_ms,
            still_frames: self.still_frames,
            still_last: self.still_last,
            still_why: self.still_why.to_string(),
            still_error: self.still.failed(),
            gpu_error: self.gpu.failed(),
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
            time: self.time,
            tool: format!("{:?}", self.tool),
            undo: self.history.undo_len(),
            playing: self.player.is_playing(),
            running: self.player.is_running(),
            highlight: self.highlight.clone(),
            widgets: self.widgets.clone(),
            stats,
            message: self.message.clone(),
            layout: self.layout,
            drawer: self.drawer,
            touch: self.touch,
            engaged: self.engaged(),
            selection: self.selection,
            inspected: self.inspection(),
            exercise: self.player.exercise.as_ref().map(|x| x.snapshot()),
            size_floor: self
                .player
                .timeline
                .as_ref()
                .ok()
                .and_then(|t| t.current().size_field().map(|f| f.floor)),
            nesting_holes: self.nesting_holes.clone(),
            side_tab: format!("{:?}", self.side).to_lowercase(),
            outcome: self
                .player
                .timeline
                .as_ref()
                .ok()
                .and_then(|t| t.current().summary().map(|s| s.outcome())),
            import_tolerance: self.import_tolerance,
            reimportable: self.imported.as_ref().is_some_and(|i| i.current),
            save_error: self.save_error.clone(),
            share: self.share_snapshot(),
            lesson_draft_steps: self.lessons.draft.steps.len(),
            shading: format!("{:?}", self.shading).to_lowercase(),
            overlays: self
                .overlays
                .names()
                .into_iter()
                .map(String::from)
                .collect(),
            ..Default::default()
        };
        match &self.player.timeline {
            Ok(t) => {
                let r = t.current();
                let key = (self.version, t.position());
                // O(n): counted again once a run stops, not on every frame of it.
                s.vertices = if self.player.is_running() {
                    self.running_vertices
                } else {
                    self.derived
                        .vertex_count(key, || r.mesh().num_live_vertices())
                };
                self.running_vertices = s.vertices;
                s.triangles = r.mesh().num_triangles();
                s.step = t.position();
                s.known_steps = t.known_steps();
                s.log_rows = if self.side == SideTab::Log && self.settings.show_side {
                    [self.log.rows.0, self.log.rows.1]
                } else {
                    [0, 0]
                };
                s.done = r.is_done();
                if let Some(ev) = t.last_event() {
                    s.last_event_kind = Some(ev.kind().to_string());
                    s.last_event = Some(ev.describe());
                    s.last_event_data = serde_json::to_value(ev).ok();
                }
                // The status line's sentence, as the aria-live region says it.
                s.announcement = s
                    .last_event
                    .clone()
                    .unwrap_or_else(|| CDT_SENTENCE.to_string());
                s.notes = r.notes().iter().map(|n| n.to_string()).collect();
            }
            Err(e) => {
                s.announcement = format!("Input error: {e}");
                s.error = Some(e.clone());
            }
        }
        s
    }

    /// Is the widget in use? (The page's loader decides; the full app always is.)
    pub(super) fn engaged(&self) -> bool {
        !self
            .shared
            .disengaged
            .load(std::sync::atomic::Ordering::Relaxed)
    }

    /// Mirrors the status line into the page's `aria-live` region when it changes (the
    /// canvas is opaque to assistive technology).
    pub(super) fn announce(&mut self, snap: &StateSnapshot) {
        if self.announced == snap.announcement {
            return;
        }
        self.announced = snap.announcement.clone();
        #[cfg(target_arch = "wasm32")]
        if let Some(live) = &self.live_element {
            live.set_text_content(Some(&snap.announcement));
        }
    }
}
