//! The side tabs (Log, Statistics, Debugger, Lessons, Legend): the tab row and the legend; each
//! other tab is its own panel (`log_panel`, `stats_panel`, `debugger_panel`, `lessons_panel`).

use super::*;

/// Which side panel shows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum SideTab {
    Log,
    Stats,
    Debugger,
    Lessons,
    Legend,
}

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
            SideTab::Log => self.log.ui(ui, &mut self.player),
            SideTab::Stats => {
                let min_angle = self.doc.params.min_angle;
                let running = self.player.is_running();
                let stats = if running { None } else { self.stats().cloned() };
                let player = &self.player;
                egui::ScrollArea::vertical().show(ui, |ui| {
                    super::stats_panel::ui(ui, player, stats.as_ref(), min_angle)
                });
            }
            SideTab::Debugger => {
                let mut cx = PanelCx {
                    player: &mut self.player,
                    widgets: &mut self.widgets,
                    message: &mut self.message,
                };
                self.debugger.ui(ui, &mut cx, self.inspected.as_ref());
            }
            SideTab::Lessons => {
                let chosen = egui::ScrollArea::vertical()
                    .show(ui, |ui| {
                        let chosen = self.lessons.ui(ui, &mut self.player, &mut self.widgets);
                        self.lesson_editor(ui);
                        chosen
                    })
                    .inner;
                if let Some(i) = chosen {
                    self.open_lesson(i);
                }
            }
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
}
