//! The Lessons tab: the paper's figures as guided step ranges.

use super::*;

impl RefineryApp {
    pub(super) fn lessons_panel(&mut self, ui: &mut egui::Ui) {
        egui::ScrollArea::vertical().show(ui, |ui| {
            for (i, l) in crate::lessons::lessons().iter().enumerate() {
                let open = self.lesson.is_some_and(|x| x.0 == i);
                let r = ui.selectable_label(open, format!("{} ({})", l.name, l.section));
                let rc = r.rect;
                self.widgets.insert(
                    format!("lesson: {}", l.name),
                    [rc.min.x, rc.min.y, rc.width(), rc.height()],
                );
                if r.clicked() {
                    self.open_lesson(i);
                }
                if open {
                    ui.label(RichText::new(l.text).small());
                    if let (Some((_, a, b)), Ok(t)) = (self.lesson, &mut self.player.timeline) {
                        ui.label(format!("steps {a}–{b}; now at {}", t.position()));
                        ui.horizontal(|ui| {
                            if ui.button("Start").clicked() {
                                t.seek(a);
                            }
                            if ui.button("Next").clicked() && t.position() < b {
                                t.step();
                            }
                            if ui.button("End of lesson").clicked() {
                                t.seek(b);
                            }
                        });
                    }
                }
                ui.separator();
            }
        });
    }

    /// Opens lesson `i`: its document, at its first step.
    pub fn open_lesson(&mut self, i: usize) {
        let ls = crate::lessons::lessons();
        let Some(l) = ls.get(i) else { return };
        let (Some(doc), Some((a, b))) = (l.document(), l.range()) else {
            return;
        };
        self.load(doc);
        self.example = Some(l.example.to_string());
        if let Ok(t) = &mut self.player.timeline {
            t.seek(a);
        }
        self.lesson = Some((i, a, b));
        self.side = SideTab::Lessons;
        self.message = Some(format!("Lesson: {} ({})", l.name, l.section));
    }
}
