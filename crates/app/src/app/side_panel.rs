//! The side tabs: Log (every event in a sentence, click to go there) and Statistics.

use super::*;

/// Lines of a log row's sentence before it ends with an ellipsis.
const LOG_ROW_LINES: usize = 3;

impl RefineryApp {
    pub(super) fn side_panel(&mut self, ui: &mut egui::Ui) {
        ui.horizontal_wrapped(|ui| {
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
            SideTab::Stats => {
                egui::ScrollArea::vertical().show(ui, |ui| self.stats_panel(ui));
            }
            SideTab::Debugger => self.debugger_panel(ui),
            SideTab::Lessons => self.lessons_panel(ui),
            SideTab::Legend => {
                egui::ScrollArea::vertical().show(ui, |ui| {
                    for (name, c) in colors::LEGEND {
                        ui.horizontal_wrapped(|ui| {
                            let (r, p) =
                                ui.allocate_painter(egui::vec2(14.0, 14.0), Sense::hover());
                            p.rect_filled(r.rect, 2.0, c.to_opaque());
                            ui.label(name);
                        });
                    }
                });
            }
        }
    }

    pub(super) fn log(&mut self, ui: &mut egui::Ui) {
        let Ok(t) = &mut self.player.timeline else {
            return;
        };
        let n = t.events().len();
        let pos = t.position() as usize;
        let row_h = ui.text_style_height(&egui::TextStyle::Body) * (LOG_ROW_LINES as f32 + 1.6);
        let mut jump = None;
        let mut area = egui::ScrollArea::vertical().auto_shrink([false, false]);
        // The log follows the current step (after stepping, seeking or a run to the end): when
        // the step changed, scroll so that its row is in view; otherwise scroll freely.
        if self.log_followed != Some(pos) {
            self.log_followed = Some(pos);
            let full = row_h + ui.spacing().item_spacing.y;
            let offset =
                (pos.saturating_sub(1) as f32 * full - ui.available_height() / 2.0).max(0.0);
            area = area.vertical_scroll_offset(offset);
        }
        let mut shown = (0, 0);
        area.show_rows(ui, row_h, n, |ui, range| {
            shown = (range.start + 1, range.end);
            for i in range {
                let ev = &t.events()[i];
                let current = i + 1 == pos;
                let text = RichText::new(format!("{}. {}", i + 1, ev.describe()));
                let text = if current {
                    text.strong().background_color(colors::CURRENT_ROW)
                } else {
                    text
                };
                // Wrapped to at most three lines (the row height is fixed for the virtual
                // list); the whole sentence is in the tooltip.
                let mut job = egui::text::LayoutJob::default();
                text.append_to(
                    &mut job,
                    ui.style(),
                    egui::FontSelection::Default,
                    egui::Align::LEFT,
                );
                job.wrap = egui::text::TextWrapping {
                    max_width: ui.available_width(),
                    max_rows: LOG_ROW_LINES,
                    break_anywhere: false,
                    overflow_character: Some('…'),
                };
                let r = ui
                    .add(egui::Label::new(job).sense(Sense::click()))
                    .on_hover_text(format!("{}\n{}", ev.describe(), ev.pseudocode_line()));
                ui.label(RichText::new(ev.pseudocode_line()).weak().small());
                if r.clicked() {
                    jump = Some(i as u64 + 1);
                }
            }
        });
        self.log_rows = shown;
        if let Some(j) = jump {
            t.seek(j);
        }
    }

    pub(super) fn stats_panel(&mut self, ui: &mut egui::Ui) {
        if self.player.is_running() {
            // O(n) per step: not recomputed while the mesh changes every frame.
            if let Ok(t) = &self.player.timeline {
                ui.label(format!(
                    "Running: step {}, {} triangles. The statistics follow when it stops.",
                    t.position(),
                    t.current().mesh().num_triangles()
                ));
            }
            return;
        }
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
                ui.add(egui::Label::new(v).wrap());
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
}
