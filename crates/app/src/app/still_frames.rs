//! When the panels are held still ([`crate::canvas::PanelStill`]): while the user pans or
//! zooms the canvas and nothing the panels show changes, a frame lays out the canvas alone
//! and draws the panels from the picture of the gesture's first frame (#18: the CPU time of
//! a pan frame is the panels', not the mesh's).

use super::*;
use std::hash::{Hash, Hasher};

/// The canvas's widget id: the same whether the panels are laid out or held (a drag must
/// continue from one kind of frame to the other).
pub(super) const CANVAS_ID: &str = "refinery.canvas";

/// Pictures of the panels copied in one gesture at most.
const MAX_CAPTURES: u32 = 8;

impl RefineryApp {
    /// A digest of what the panels show and of where they are: equal on two frames only if
    /// the panels would be drawn the same, given that no input reaches them (a gesture's
    /// frames have none: `in_view_gesture`). The parameters, the settings and an exercise
    /// change only by input to the panels, by a key, or by a command from the page (counted
    /// in `commands_seen`): they are not formatted here, which would cost more than the rest.
    pub(super) fn still_key(&self, ctx: &egui::Context) -> u64 {
        let mut h = std::collections::hash_map::DefaultHasher::new();
        (self.version, self.commands_seen).hash(&mut h);
        match &self.player.timeline {
            Ok(t) => (t.position(), t.known_steps()).hash(&mut h),
            Err(e) => e.to_string().hash(&mut h),
        }
        (self.player.is_playing(), self.player.is_running()).hash(&mut h);
        (&self.message, &self.save_error, self.share.is_some()).hash(&mut h);
        (self.history.undo_len(), self.step_n, self.snap_to_grid).hash(&mut h);
        (
            self.touch,
            self.recording,
            self.dirty,
            self.example.as_deref(),
        )
            .hash(&mut h);
        format!(
            "{:?}{:?}{:?}{:?}{:?}{:?}{:?}{:?}",
            self.selection,
            self.inspected,
            self.tool,
            self.side,
            self.layout,
            self.drawer,
            self.overlays,
            self.shading,
        )
        .hash(&mut h);
        let r = ctx.content_rect();
        let c = self.canvas_rect;
        for v in [
            r.min.x, r.min.y, r.max.x, r.max.y, c.min.x, c.min.y, c.max.x, c.max.y,
        ] {
            v.to_bits().hash(&mut h);
        }
        ctx.pixels_per_point().to_bits().hash(&mut h);
        format!("{:?}", ctx.theme()).hash(&mut h);
        h.finish()
    }

    /// Is this frame part of a pan or zoom of the canvas, with nothing else on the screen
    /// that moves: the pointer dragging the canvas (or a wheel or pinch over it) after a frame
    /// in which the canvas moved the view, no popup, window, drawer or tooltip, no text field
    /// with the keyboard, no run or play? `Err` says why not (exported as `still_why`).
    pub(super) fn in_view_gesture(&self, ctx: &egui::Context) -> Result<(), &'static str> {
        if !self.has_gl {
            return Err("no GL context");
        }
        if !self.view_gesture {
            return Err("the last frame did not move the view");
        }
        if self.player.is_running() || self.player.is_playing() {
            return Err("running");
        }
        if self.share.is_some() || self.drawer.is_some() {
            return Err("a window or drawer is open");
        }
        let canvas = egui::Id::unique(CANVAS_ID);
        let (wheel, keys) = ctx.input(|i| {
            let over = i
                .pointer
                .hover_pos()
                .is_some_and(|p| self.canvas_rect.contains(p));
            // As the canvas zooms: by the vertical scroll and the zoom delta.
            let wheel = over && (i.smooth_scroll_delta().y != 0.0 || i.zoom_delta() != 1.0);
            let keys = i.events.iter().any(|e| {
                matches!(
                    e,
                    egui::Event::Key { .. } | egui::Event::Text(_) | egui::Event::Paste(_)
                )
            });
            (wheel || i.multi_touch().is_some(), keys)
        });
        if !(ctx.dragged_id() == Some(canvas) || wheel) {
            return Err("no drag, wheel or pinch on the canvas");
        }
        if keys || ctx.egui_wants_keyboard_input() {
            return Err("keyboard input");
        }
        // Only the background layer (the panels and the canvas) is on the screen.
        let only_background = ctx.memory(|m| {
            m.areas()
                .visible_layer_ids()
                .iter()
                .all(|l| l.order == egui::Order::Background)
        });
        if !only_background {
            return Err("a popup, menu or tooltip is shown");
        }
        Ok(())
    }

    /// Holds back, by one frame, a press on the panels that arrives right after a held frame.
    /// egui hit-tests a press against the widgets of the frame before, and a held frame laid
    /// out the canvas alone: a quick click on a button after a zoom by the wheel (the pointer's
    /// move and press in one frame's input: eframe runs a frame's logic at every press) was
    /// lost. The events before the press (the move) go through and lay the panels out; the
    /// press and what follows come in the next frame, and are never held back twice. Not while
    /// a button or a finger is down (a drag or a pinch of the canvas goes on: held frames
    /// follow, and holding its events back would stall the gesture).
    pub(super) fn defer_panel_press(&mut self, ctx: &egui::Context, raw: &mut egui::RawInput) {
        if !self.deferred.is_empty() {
            let mut events = std::mem::take(&mut self.deferred);
            events.append(&mut raw.events);
            raw.events = events;
            return;
        }
        let idle = ctx.input(|i| !i.pointer.any_down() && !i.any_touches());
        if !(self.still_last && idle) {
            return;
        }
        let canvas = self.canvas_rect;
        let press = raw.events.iter().position(|e| match e {
            egui::Event::PointerButton {
                pressed: true, pos, ..
            } => !canvas.contains(*pos),
            egui::Event::Touch { phase, pos, .. } => {
                *phase == egui::TouchPhase::Start && !canvas.contains(*pos)
            }
            _ => false,
        });
        if let Some(i) = press {
            // (The frame asks for the next one while events are held back: frame_panels.)
            self.deferred = raw.events.split_off(i);
        }
    }

    /// This frame with the panels held: their picture, then the canvas in its rectangle.
    pub(super) fn held_frame(&mut self, ui: &mut egui::Ui, key: u64) {
        let screen = ui.ctx().content_rect();
        ui.painter()
            .add(self.still.draw(screen, self.canvas_rect, key));
        let rect = self.canvas_rect;
        ui.scope_builder(egui::UiBuilder::new().max_rect(rect), |ui| self.canvas(ui));
        self.still_frames += 1;
    }

    /// This frame's panels: held if the frame is part of a gesture and their picture is of
    /// the same key, else laid out (and, in a gesture, copied for the frames after it).
    pub(super) fn frame_panels(&mut self, ui: &mut egui::Ui) {
        let still_layer =
            egui::LayerId::new(egui::Order::Debug, egui::Id::unique("refinery.still"));
        if self.has_gl && self.still.unprepared() {
            let ctx = ui.ctx().clone();
            ctx.layer_painter(still_layer)
                .add(self.still.prepare(ctx.content_rect()));
        }
        if !self.deferred.is_empty() {
            ui.ctx().request_repaint(); // the held-back press comes in the next frame
        }
        let key = self.still_key(ui.ctx());
        let gesture = self.in_view_gesture(ui.ctx());
        self.still_last = gesture.is_ok() && self.still.holds(key);
        if self.still_last {
            self.held_frame(ui, key);
            let ctx = ui.ctx().clone();
            self.still_why = "held";
            if self.in_view_gesture(&ctx).is_err() || self.still_key(&ctx) != key {
                self.still.release();
            }
        } else {
            self.laid_out_frame(ui);
            // A frame of a pan or zoom drawn in full: keep its picture (the copy is the GPU's
            // work only; at most MAX_CAPTURES a gesture, should what the panels show keep
            // changing).
            let ctx = ui.ctx().clone();
            let now = self.in_view_gesture(&ctx);
            self.still_why = match (gesture, now) {
                (Err(why), _) | (_, Err(why)) => why,
                _ => "no picture of these panels yet",
            };
            if self.still.failed().is_some() {
                self.still_why = "the GL context cannot hold a picture (still_error)";
            }
            if now.is_ok() && self.still_key(&ctx) == key && self.captures < MAX_CAPTURES {
                self.captures += 1;
                ctx.layer_painter(still_layer)
                    .add(self.still.capture(ctx.content_rect(), key));
            } else if now.is_err() {
                self.still.release();
                self.captures = 0;
                if self.still.keeps_picture() {
                    ctx.layer_painter(still_layer)
                        .add(self.still.forget(ctx.content_rect()));
                }
            }
        }
    }
}
