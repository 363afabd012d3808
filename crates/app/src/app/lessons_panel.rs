//! The Lessons tab: the paper's figures as guided step ranges.

use super::*;
use crate::player::Player;

/// The lessons' own state: the lesson open and its step range.
#[derive(Debug, Default)]
pub(super) struct LessonsPanel {
    /// (lesson index, first step, last step).
    pub(super) open: Option<(usize, u64, u64)>,
    /// The teacher's own lesson being written (share_window.rs).
    pub(super) draft: super::share_window::Draft,
    /// The draft as last saved (share_window.rs).
    pub(super) saved: Option<super::share_window::Draft>,
}

impl LessonsPanel {
    /// The list; the open lesson's text and its Start / Next / End controls (through the
    /// player). Returns the lesson to open when one is clicked.
    pub(super) fn ui(
        &mut self,
        ui: &mut egui::Ui,
        player: &mut Player,
        widgets: &mut Widgets,
    ) -> Option<usize> {
        let mut chosen = None;
        {
            for (i, l) in crate::lessons::lessons().iter().enumerate() {
                let open = self.open.is_some_and(|x| x.0 == i);
                let r = ui.selectable_label(open, format!("{} ({})", l.name, l.section));
                put_rect(widgets, &format!("lesson: {}", l.name), &r);
                if r.clicked() {
                    chosen = Some(i);
                }
                if open {
                    ui.label(RichText::new(l.text).small());
                    if let (Some((_, a, b)), Ok(t)) = (self.open, &player.timeline) {
                        let pos = t.position();
                        ui.label(format!("steps {a}–{b}; now at {pos}"));
                        ui.horizontal(|ui| {
                            if ui.button("Start").clicked() {
                                player.seek(a);
                            }
                            if ui.button("Next").clicked() && pos < b {
                                player.step(1);
                            }
                            if ui.button("End of lesson").clicked() {
                                player.seek(b);
                            }
                        });
                    }
                }
                ui.separator();
            }
        }
        chosen
    }
}

impl RefineryApp {
    /// Opens lesson `i`: its document, at its first step.
    pub fn open_lesson(&mut self, i: usize) {
        let ls = crate::lessons::lessons();
        let Some(l) = ls.get(i) else { return };
        let (Some(doc), Some((a, b))) = (l.document(), l.range()) else {
            return;
        };
        self.load(doc);
        self.example = Some(l.example.to_string());
        self.player.seek(a);
        self.lessons.open = Some((i, a, b));
        self.side = SideTab::Lessons;
        self.message = Some(format!("Lesson: {} ({})", l.name, l.section));
    }
}
