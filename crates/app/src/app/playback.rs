//! Keyboard shortcuts and playback: play, run to end in slices, step keys, edit keys.

use super::*;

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

    pub(super) fn step_shortcuts(&mut self, ui: &egui::Ui) {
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
    pub(super) fn advance(&mut self, ui: &egui::Ui) {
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
}
