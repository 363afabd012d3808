//! The Statistics tab: counts, the smallest and largest angles, why the run stopped, and the
//! histogram of smallest angles against the bound.

use super::*;
use crate::player::Player;

/// The statistics of the step shown (`stats`, computed by the app's cache of derived data);
/// while running only the step and the triangle count.
pub(super) fn ui(ui: &mut egui::Ui, player: &Player, stats: Option<&Stats>, min_angle: f64) {
    if player.is_running() {
        // O(n) per step: not recomputed while the mesh changes every frame.
        if let Ok(t) = &player.timeline {
            ui.label(format!(
                "Running: step {}, {} triangles. The statistics follow when it stops.",
                t.position(),
                t.current().mesh().num_triangles()
            ));
        }
        return;
    }
    let Some(s) = stats else {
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
            let below = (x + stats::BIN / 2.0) <= min_angle;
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
                egui_plot::VLine::new("bound", min_angle).color(Color32::from_rgb(200, 60, 40)),
            );
        });
}
