//! Keyboard shortcuts and playback: play, run to end in slices, step keys, edit keys.

use super::*;

/// The share of wall time the engine gets during a run to the end.
const RUN_SHARE: f64 = 0.9;
/// The shortest and the longest slice of a run per frame (seconds).
const RUN_SLICE_MIN: f64 = 0.15;
const RUN_SLICE_MAX: f64 = 1.0;
/// The first slice of a run (seconds): a run the engine finishes within it ends in the frame
/// it began, as the engine alone would, without a frame of drawing between its slices (in
/// software WebGL one frame of a 1.8e5-triangle mesh costs 0.1-0.2 s of the GPU process).
const RUN_FIRST_SLICE: f64 = 0.5;

impl RefineryApp {
    /// Keyboard shortcuts: -> step, Shift+-> step ×N, <- back, Home reset, End run to the end,
    /// K play/pause, Ctrl+Z undo, Ctrl+Shift+Z redo, Delete, Enter, Esc, 1–5 tools.
    pub(super) fn shortcuts(&mut self, ui: &egui::Ui) {
        if self.settings.editable {
            self.edit_shortcuts(ui);
        }
        self.step_shortcuts(ui);
    }

    pub(super) fn edit_shortcuts(&mut self, ui: &egui::Ui) {
        let (undo, redo) = ui.input_mut(|i| {
            let redo = i.consume_key(Modifiers::COMMAND | Modifiers::SHIFT, Key::Z);
            (i.consume_key(Modifiers::COMMAND, Key::Z), redo)
        });
        if redo {
            self.redo();
        } else if undo {
            self.undo();
        }
        // Text pasted on the canvas (no text field focused): a .poly or a drawing (SVG, DXF,
        // GeoJSON) is imported as a dropped file is.
        let pasted = ui.input(|i| {
            i.events.iter().find_map(|e| match e {
                egui::Event::Paste(t) => Some(t.clone()),
                _ => None,
            })
        });
        if let Some(t) = pasted.filter(|_| ui.memory(|m| m.focused().is_none())) {
            if refinery_formats::Format::sniff(&t).is_some()
                || refinery_engine::poly::parse_poly(&t, None).is_ok()
            {
                self.import("pasted text", &t);
            } else if !t.trim().is_empty() {
                self.message = Some(
                    "The pasted text is not a .poly, an SVG, a DXF or a GeoJSON drawing (nothing changed)."
                        .into(),
                );
            }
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
            self.player.cancel();
        }
    }

    pub(super) fn step_shortcuts(&mut self, ui: &egui::Ui) {
        if self.player.timeline.is_err() {
            return;
        }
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
        let p = &mut self.player;
        p.step(step as u64 + many as u64 * self.step_n as u64);
        p.back(back as u64);
        if reset {
            p.reset();
        }
        if end {
            p.run_to_end();
        }
        if play {
            p.play(!p.is_playing());
        }
    }

    /// Play and the runs advance in slices per frame, so the UI stays responsive.
    pub(super) fn advance(&mut self, ui: &egui::Ui) {
        if *self.player.motion() == crate::player::Motion::Still {
            // Stopped (the end, a breakpoint or Cancel): the next run measures afresh.
            self.redraw_cost = 0.0;
            self.last_slice = 0.0;
            self.run_since = None;
            return;
        }
        let starting = self.run_since.is_none();
        if self.player.is_running() && starting {
            self.run_since = Some(web_time::Instant::now());
            self.run_view_moved = false;
        }
        let (dt, frame) = ui.input(|i| (i.stable_dt as f64, i.unstable_dt as f64));
        // The engine gets nearly the whole frame while running: its slice is
        // RUN_SHARE / (1 - RUN_SHARE) times what the rest of the last frame cost (drawing,
        // the panels, the browser: the frame's length less the last slice), within
        // [RUN_SLICE_MIN, RUN_SLICE_MAX] seconds, so Cancel and the counters still answer a
        // few times a second.
        let rest = (frame - self.last_slice).max(0.0);
        if std::mem::take(&mut self.redraw_measure) {
            self.redraw_cost = rest;
        }
        let budget = if starting {
            RUN_FIRST_SLICE
        } else {
            (rest * RUN_SHARE / (1.0 - RUN_SHARE)).clamp(RUN_SLICE_MIN, RUN_SLICE_MAX)
        };
        let t0 = web_time::Instant::now();
        if let Some(m) = self.player.advance(dt, budget) {
            self.message = Some(m);
        }
        self.last_slice = if self.player.is_running() {
            t0.elapsed().as_secs_f64()
        } else {
            self.redraw_cost = 0.0;
            0.0
        };
        ui.ctx().request_repaint();
    }
}
