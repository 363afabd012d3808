//! The Log tab: every event in a sentence (wrapped to a few lines, the whole sentence and its
//! pseudocode line in the tooltip), click a row to go there; the list follows the current step.

use super::*;
use crate::player::Player;

/// Lines of a log row's sentence before it ends with an ellipsis.
const LOG_ROW_LINES: usize = 3;

/// The log's own state: the step it last scrolled to and the rows it shows.
#[derive(Debug, Default)]
pub(super) struct LogPanel {
    followed: Option<usize>,
    /// The rows shown (1-based, inclusive), exported for tests.
    pub(super) rows: (usize, usize),
}

impl LogPanel {
    pub(super) fn ui(&mut self, ui: &mut egui::Ui, player: &mut Player) {
        let Ok(t) = &player.timeline else {
            return;
        };
        let n = t.events().len();
        let pos = t.position() as usize;
        let row_h = ui.text_style_height(&egui::TextStyle::Body) * (LOG_ROW_LINES as f32 + 1.6);
        let mut jump = None;
        let mut area = egui::ScrollArea::vertical().auto_shrink([false, false]);
        // The log follows the current step (after stepping, seeking or a run to the end): when
        // the step changed, scroll so that its row is in view; otherwise scroll freely.
        if self.followed != Some(pos) {
            self.followed = Some(pos);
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
        self.rows = shown;
        if let Some(j) = jump {
            player.seek(j);
        }
    }
}
