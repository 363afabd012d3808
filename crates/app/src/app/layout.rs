//! The window's arrangement by size (issue #13; the sizes are in [`crate::screen`]). A wide
//! window keeps the desktop layout: tools and step controls on top, the parameters on the
//! left, the side tabs on the right. Below the compact width or height (phones, tablets in
//! portrait, narrow widgets, a phone held sideways) the canvas takes the main area, the
//! toolbar is one row of icon buttons (an overflow menu ≡ holds the rest), the timeline moves
//! to the status line, and the parameters and the side tabs slide in over the canvas as
//! drawers. On touch screens every button is at least [`TOUCH_TARGET`] CSS points.
use super::*;

pub use crate::screen::{Drawer, Layout, TOUCH_TARGET};

/// The tools' icons in the compact toolbar (glyphs of egui's default fonts, which carry
/// no emoji font in this build).
fn tool_icon(t: Tool) -> &'static str {
    match t {
        Tool::Select => "⬉",
        Tool::Vertex => "●",
        Tool::Polyline => "↗",
        Tool::Polygon => "◇",
        Tool::Hole => "⊗",
        Tool::Inspect => "?",
    }
}

impl RefineryApp {
    /// Touch-sized controls from the start (the page has a coarse pointer); a touch seen
    /// later turns them on too.
    pub fn set_touch(&mut self, on: bool) {
        self.touch = on;
    }

    /// The canvas's accessible name: what it shows and how to use it from the keyboard.
    pub fn accessible_name(&self) -> String {
        let what = match (&self.example, self.settings.lesson) {
            (Some(e), true) => format!("lesson on {e}"),
            (Some(e), false) => e.clone(),
            (None, _) => "your drawing".to_string(),
        };
        format!(
            "Refinery: {what}. Delaunay refinement one insertion at a time: Right arrow steps, \
             Left arrow steps back, Home resets, K plays or pauses, End runs to the end."
        )
    }

    /// Decides the layout and the touch style for this frame.
    pub(super) fn arrange(&mut self, ctx: &egui::Context) {
        let layout = Layout::for_size(ctx.content_rect().size());
        if layout != self.layout {
            self.layout = layout;
            self.drawer = None;
            // The canvas changed shape: fit the drawing to it again.
            self.fitted = false;
            // Rectangles of the other layout's buttons are not on the screen any more.
            self.widgets.clear();
        }
        let touch = self.touch || ctx.input(|i| i.any_touches());
        if touch != self.touch_styled {
            self.touch = touch;
            self.touch_styled = touch;
            ctx.all_styles_mut(|s| {
                if touch {
                    s.spacing.interact_size.y = TOUCH_TARGET;
                    s.spacing.button_padding = egui::vec2(10.0, 8.0);
                    s.spacing.item_spacing = egui::vec2(6.0, 6.0);
                } else {
                    let d = egui::style::Spacing::default();
                    s.spacing.interact_size.y = d.interact_size.y;
                    s.spacing.button_padding = d.button_padding;
                    s.spacing.item_spacing = d.item_spacing;
                }
            });
        }
    }

    /// The side of a square icon button.
    fn icon_side(&self) -> f32 {
        if self.touch {
            TOUCH_TARGET
        } else {
            28.0
        }
    }

    /// The square icon button of the compact bar.
    fn icon(&self, icon: &str) -> egui::Button<'static> {
        let side = self.icon_side();
        egui::Button::new(RichText::new(icon).size(17.0)).min_size(egui::vec2(side, side))
    }

    /// A square icon button with a tooltip, remembered under `name` for tests.
    fn icon_button(&mut self, ui: &mut egui::Ui, icon: &str, name: &str, tip: &str) -> bool {
        let r = ui.add(self.icon(icon)).on_hover_text(tip);
        self.remember(name, &r);
        r.clicked()
    }

    /// A square icon button that opens a menu, remembered under `name` for tests.
    fn icon_menu(
        &mut self,
        ui: &mut egui::Ui,
        icon: &str,
        name: &str,
        tip: &str,
        contents: impl FnOnce(&mut Self, &mut egui::Ui),
    ) {
        let button = self.icon(icon);
        let (r, _) =
            egui::containers::menu::MenuButton::from_button(button).ui(ui, |ui| contents(self, ui));
        self.remember(name, &r.on_hover_text(tip));
    }

    /// The compact toolbar: one row (☰ menu, the tool, the step controls, the drawers).
    pub(super) fn compact_bar(&mut self, ui: &mut egui::Ui) {
        ui.horizontal(|ui| {
            ui.spacing_mut().item_spacing.x = 4.0;
            if self.settings.show_tools {
                self.icon_menu(
                    ui,
                    "≡",
                    "Menu",
                    "File, examples, undo, view, share",
                    |app, ui| app.overflow_menu(ui),
                );
                let side = self.icon_side();
                self.icon_menu(
                    ui,
                    tool_icon(self.tool),
                    "Tool",
                    "The drawing tool",
                    |app, ui| {
                        for (t, name, tip) in Tool::ALL {
                            let r = ui
                                .add(
                                    egui::Button::selectable(
                                        app.tool == t,
                                        format!("{}  {name}", tool_icon(t)),
                                    )
                                    .min_size(egui::vec2(140.0, side)),
                                )
                                .on_hover_text(tip);
                            app.remember(name, &r);
                            if r.clicked() {
                                app.set_tool(t);
                                ui.close();
                            }
                        }
                    },
                );
            }
            if self.player.timeline.is_ok() {
                if !self.settings.show_tools
                    && self.icon_button(ui, "⇤", "Reset", "Back to the CDT")
                {
                    self.player.reset();
                }
                if self.icon_button(ui, "◀", "Back", "One step back (<-)") {
                    self.player.back(1);
                }
                if self.icon_button(ui, "▶", "Step", "One step (->)") {
                    self.player.step(1);
                }
                let playing = self.player.is_playing();
                let (icon, name) = if playing {
                    ("‖", "Pause")
                } else {
                    ("▷", "Play")
                };
                if self.icon_button(ui, icon, name, "Play or pause (K)") {
                    self.player.play(!playing);
                }
                if self.player.is_running() {
                    // Its own id, as in the toolbar: a late release must not click "Run to end".
                    let icon = self.icon("■");
                    let r = ui
                        .push_id("cancel", |ui| ui.add(icon))
                        .inner
                        .on_hover_text("Stop running");
                    self.remember("Cancel", &r);
                    if super::toolbar::cancel_pressed(&r) {
                        self.player.cancel();
                    }
                } else if self.icon_button(ui, "⇥", "Run to end", "Run to the end (End)") {
                    self.player.run_to_end();
                }
            }
            if self.settings.show_params
                && self.icon_button(ui, "θ", "Parameters", "The parameters")
            {
                self.toggle_drawer(Drawer::Params);
            }
            if self.settings.show_side
                && self.icon_button(
                    ui,
                    "▤",
                    "Panels",
                    "Log, statistics, debugger, lessons, legend",
                )
            {
                self.toggle_drawer(Drawer::Side);
            }
        });
    }

    fn toggle_drawer(&mut self, d: Drawer) {
        self.drawer = if self.drawer == Some(d) {
            None
        } else {
            Some(d)
        };
    }

    /// What the compact toolbar has no room for.
    fn overflow_menu(&mut self, ui: &mut egui::Ui) {
        self.file_menu_button(ui);
        ui.menu_button("Examples", |ui| self.examples_menu(ui));
        ui.separator();
        if ui
            .add_enabled(self.history.can_undo(), egui::Button::new("Undo"))
            .clicked()
        {
            self.undo();
        }
        if ui
            .add_enabled(self.history.can_redo(), egui::Button::new("Redo"))
            .clicked()
        {
            self.redo();
        }
        if self.selection.is_some() {
            let r = ui.button("Delete the selection");
            self.remember("Delete", &r);
            if r.clicked() {
                self.delete_selection();
                ui.close();
            }
        }
        ui.separator();
        if self.player.timeline.is_ok() {
            let r = ui.button("Reset to the CDT");
            self.remember("Reset", &r);
            if r.clicked() {
                self.player.reset();
                ui.close();
            }
            let n = self.step_n;
            if ui.button(format!("Step ×{n}")).clicked() {
                self.player.step(n as u64);
                ui.close();
            }
            ui.add(
                egui::Slider::new(&mut self.player.speed, 1.0..=2000.0)
                    .clamping(egui::SliderClamping::Edits)
                    .logarithmic(true)
                    .text("steps/s"),
            );
        }
        ui.separator();
        let r = ui.checkbox(&mut self.snap_to_grid, "Snap to the grid");
        if r.changed() && self.snap_to_grid {
            self.overlays.grid = true;
        }
        ui.checkbox(&mut self.overlays.grid, "Grid");
        if ui.button("Fit the drawing to the view").clicked() {
            self.fitted = false;
            ui.close();
        }
        if ui.button("Share…").clicked() {
            self.open_share();
            ui.close();
        }
    }

    /// The open drawer, over the canvas (drawn after it).
    pub(super) fn drawer(&mut self, ui: &mut egui::Ui) {
        let Some(d) = self.drawer else {
            return;
        };
        let canvas = self.canvas_rect;
        if !canvas.is_positive() {
            return;
        }
        let w = (canvas.width() * 0.92).min(360.0);
        let x = match d {
            Drawer::Params => canvas.left(),
            Drawer::Side => canvas.right() - w,
        };
        let mut close = false;
        let area = egui::Area::new(egui::Id::unique("refinery.drawer"))
            .order(egui::Order::Foreground)
            .fixed_pos(egui::pos2(x, canvas.top()))
            .show(ui.ctx(), |ui| {
                egui::Frame::side_top_panel(ui.style())
                    .stroke(ui.visuals().window_stroke)
                    .show(ui, |ui| {
                        let inner = egui::vec2(w - 16.0, canvas.height() - 12.0);
                        ui.set_min_size(inner);
                        ui.set_max_size(inner);
                        ui.horizontal(|ui| {
                            ui.strong(match d {
                                Drawer::Params => "Parameters",
                                Drawer::Side => "Panels",
                            });
                            ui.with_layout(
                                egui::Layout::right_to_left(egui::Align::Center),
                                |ui| {
                                    close = self.icon_button(ui, "×", "Close panel", "Close");
                                },
                            );
                        });
                        match d {
                            Drawer::Params => self.parameters(ui),
                            Drawer::Side => self.side_panel(ui),
                        }
                    });
            });
        self.remember("drawer", &area.response);
        if close {
            self.drawer = None;
        }
    }
}
