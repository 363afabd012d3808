//! The Debugger tab: breakpoints, Run to breakpoint, Step over cascade, the insertion-radius
//! flow graph (Figs. 13, 17) and the radius timeline.

use super::*;

/// The debugger's breakpoints (checkboxes) and values.
#[derive(Clone, Debug)]
pub(super) struct Breakpoints {
    rejected: bool,
    split: bool,
    split_segment: Option<u32>,
    deleted: bool,
    declined: bool,
    radius_below: Option<f64>,
    below_parent: bool,
    at_step: Option<u64>,
    /// A point region: centre and radius.
    near: Option<(f64, f64, f64)>,
}

impl Default for Breakpoints {
    fn default() -> Self {
        Breakpoints {
            rejected: true,
            split: false,
            split_segment: None,
            deleted: false,
            declined: false,
            radius_below: None,
            below_parent: false,
            at_step: None,
            near: None,
        }
    }
}

impl Breakpoints {
    pub(super) fn list(&self) -> Vec<refinery_engine::debug::Breakpoint> {
        use refinery_engine::debug::Breakpoint as B;
        let mut v = Vec::new();
        if self.rejected {
            v.push(B::Rejected);
        }
        if self.split {
            v.push(B::Split(self.split_segment));
        }
        if self.deleted {
            v.push(B::Deleted);
        }
        if self.declined {
            v.push(B::Declined);
        }
        if let Some(x) = self.radius_below {
            v.push(B::RadiusBelow(x));
        }
        if self.below_parent {
            v.push(B::RadiusBelowParent);
        }
        if let Some(n) = self.at_step {
            v.push(B::AtStep(n));
        }
        if let Some((x, y, r)) = self.near {
            v.push(B::Near { x, y, r });
        }
        v
    }
}

/// The debugger's own state: its breakpoints.
#[derive(Debug, Default)]
pub(super) struct DebuggerPanel {
    pub(super) breakpoints: Breakpoints,
}

impl DebuggerPanel {
    /// The breakpoints, Run to breakpoint and Step over cascade (through the player), the
    /// flow graph, the radius plot (click to go to a step) and what `inspected` is.
    pub(super) fn ui(
        &mut self,
        ui: &mut egui::Ui,
        cx: &mut PanelCx,
        inspected: Option<&Inspected>,
    ) {
        egui::ScrollArea::vertical().show(ui, |ui| {
            ui.label(RichText::new("Breakpoints").strong());
            let b = &mut self.breakpoints;
            let r = ui.checkbox(&mut b.rejected, "circumcenter rejected");
            put_rect(cx.widgets, "circumcenter rejected", &r);
            let b = &mut self.breakpoints;
            ui.horizontal(|ui| {
                ui.checkbox(&mut b.split, "subsegment split");
                let mut any = b.split_segment.is_none();
                ui.checkbox(&mut any, "any");
                if any {
                    b.split_segment = None;
                } else {
                    let mut s = b.split_segment.unwrap_or(0);
                    let l = ui.label("segment");
                    ui.add(egui::DragValue::new(&mut s)).labelled_by(l.id);
                    b.split_segment = Some(s);
                }
            });
            ui.checkbox(&mut b.deleted, "free vertex deleted");
            ui.checkbox(&mut b.declined, "split declined (Terminator)");
            ui.horizontal(|ui| {
                let mut on = b.radius_below.is_some();
                ui.checkbox(&mut on, "insertion radius below");
                let mut x = b.radius_below.unwrap_or(1e-3);
                let l = ui.label("value");
                ui.add(egui::DragValue::new(&mut x).speed(1e-4).range(0.0..=1e30))
                    .labelled_by(l.id);
                b.radius_below = on.then_some(x);
            });
            ui.checkbox(&mut b.below_parent, "insertion radius below its parent's");
            ui.horizontal(|ui| {
                let mut on = b.at_step.is_some();
                ui.checkbox(&mut on, "at step");
                let mut n = b.at_step.unwrap_or(100);
                let l = ui.label("N");
                ui.add(egui::DragValue::new(&mut n)).labelled_by(l.id);
                b.at_step = on.then_some(n);
            });
            ui.horizontal_wrapped(|ui| {
                let mut on = b.near.is_some();
                ui.checkbox(&mut on, "touches the disk at");
                let (mut x, mut y, mut r) = b.near.unwrap_or((0.5, 0.5, 0.05));
                for (v, name) in [(&mut x, "x"), (&mut y, "y"), (&mut r, "radius")] {
                    let l = ui.label(name);
                    ui.add(egui::DragValue::new(v).speed(0.01)).labelled_by(l.id);
                }
                b.near = on.then_some((x, y, r.abs()));
            });
            if let Some(Inspected::Vertex(v)) = inspected {
                if let Some(p) = cx
                    .player
                    .timeline
                    .as_ref()
                    .ok()
                    .and_then(|t| t.current().mesh().point(*v))
                {
                    if ui.button("region around the inspected vertex").clicked() {
                        let r = self.breakpoints.near.map_or(0.05, |n| n.2);
                        self.breakpoints.near = Some((p.x, p.y, r));
                    }
                }
            }
            ui.horizontal(|ui| {
                let r = ui.button("Run to breakpoint");
                put_rect(cx.widgets, "Run to breakpoint", &r);
                if r.clicked() {
                    let bps = self.breakpoints.list();
                    if bps.is_empty() {
                        *cx.message = Some("Set a breakpoint first.".into());
                    } else {
                        cx.player.run_to_breakpoint(bps);
                    }
                }
                let over = ui
                    .button("Step over cascade")
                    .on_hover_text("Step until the subsegment splits that follow this event are done (Fig. A.2, lines 36–49)");
                put_rect(cx.widgets, "Step over cascade", &over);
                if over.clicked() {
                    cx.player.step_over_cascade();
                }
            });
            ui.separator();
            ui.label(RichText::new("Insertion-radius flow graph (Figs. 13, 17)").strong());
            let mut go = None;
            if let Ok(t) = &cx.player.timeline {
                let g = refinery_engine::debug::flow_graph(t.current());
                flow_graph_ui(ui, &g, t.current());
                ui.separator();
                ui.label(RichText::new("Insertion radii over the steps (log scale)").strong());
                go = radius_plot(ui, t.current());
            }
            if let Some(step) = go {
                cx.player.seek(step);
            }
            ui.separator();
            ui.label(RichText::new("Inspect").strong());
            ui.label(RichText::new("Choose the Inspect tool and click a vertex or a triangle.").small());
            if let (Some(ins), Ok(t)) = (inspected, &cx.player.timeline) {
                let r = t.current();
                match ins {
                    Inspected::Vertex(v) => {
                        let Some(info) = r.vertex_infos().get((*v).index()) else {
                            ui.label(format!("Vertex {v} is not there at this step."));
                            return;
                        };
                        ui.label(format!("vertex {v}: {:?}, insertion radius {:.4e}", info.kind, info.radius));
                        for p in refinery_engine::debug::ancestry(r, *v) {
                            let line = match p {
                                refinery_engine::trace::Parent::Vertex(q) => {
                                    let i = r.vertex_info(q);
                                    format!("← vertex {q}: {:?}, r = {:.4e}", i.kind, i.radius)
                                }
                                refinery_engine::trace::Parent::Rejected(q) => {
                                    let x = &r.rejected()[q as usize];
                                    format!("← rejected circumcenter r{q}, r = {:.4e}", x.radius)
                                }
                            };
                            ui.label(RichText::new(line).small());
                        }
                    }
                    Inspected::Triangle(tri) => {
                        let slot = r.mesh().find_triangle(*tri);
                        match slot {
                            Some(x) => {
                                let w = refinery_engine::debug::why_bad(r, t.events(), x);
                                ui.label(format!("triangle {}–{}–{}:", tri[0], tri[1], tri[2]));
                                ui.label(w.describe());
                            }
                            None => {
                                ui.label("That triangle is gone at this step.");
                            }
                        }
                    }
                }
            }
        });
    }
}

impl RefineryApp {
    /// What the Inspect tool shows, for the state export: a vertex with its ancestry (vertex
    /// ids, `"r3"` for a rejected circumcenter), or a triangle with why it is still bad.
    pub(super) fn inspection(&self) -> Option<serde_json::Value> {
        let (ins, Ok(t)) = (self.inspected.as_ref()?, &self.player.timeline) else {
            return None;
        };
        let r = t.current();
        Some(match ins {
            Inspected::Vertex(v) => {
                let chain: Vec<serde_json::Value> = refinery_engine::debug::ancestry(r, *v)
                    .into_iter()
                    .map(|p| match p {
                        refinery_engine::trace::Parent::Vertex(q) => serde_json::json!(q),
                        refinery_engine::trace::Parent::Rejected(q) => {
                            serde_json::json!(format!("r{q}"))
                        }
                    })
                    .collect();
                serde_json::json!({
                    "vertex": v,
                    "kind": r.vertex_infos().get((*v).index()).map(|i| format!("{:?}", i.kind)),
                    "ancestry": chain,
                })
            }
            Inspected::Triangle(tri) => {
                let why = r
                    .mesh()
                    .find_triangle(*tri)
                    .map(|x| refinery_engine::debug::why_bad(r, t.events(), x).describe());
                serde_json::json!({ "triangle": tri, "why": why })
            }
        })
    }
}

/// The flow graph of Figs. 13/17 drawn: three nodes, an arrow per observed parent → child
/// relation with its count, smallest and median ratio, and the paper's multiplier; a
/// diminishing cycle (product of smallest ratios below one) in red.
fn flow_graph_ui(ui: &mut egui::Ui, g: &refinery_engine::debug::FlowGraph, r: &Refiner) {
    let w = ui.available_width().min(320.0);
    let (resp, painter) = ui.allocate_painter(egui::vec2(w, 210.0), Sense::hover());
    let rect = resp.rect;
    let names = ["input", "segment", "free"];
    let pos = [
        rect.center_top() + egui::vec2(0.0, 22.0),
        rect.left_bottom() + egui::vec2(44.0, -28.0),
        rect.right_bottom() + egui::vec2(-44.0, -28.0),
    ];
    let in_cycle = |i: usize, j: usize| {
        g.diminishing
            .iter()
            .any(|c| c.windows(2).any(|w| w[0] == i && w[1] == j))
    };
    let font = egui::FontId::proportional(10.5);
    for i in 0..3 {
        for j in 0..3 {
            let a = &g.arrows[i][j];
            if a.count == 0 {
                continue;
            }
            let color = if in_cycle(i, j) {
                Color32::from_rgb(210, 40, 40)
            } else {
                Color32::from_rgb(90, 100, 130)
            };
            let mult = refinery_engine::debug::paper_multiplier(i, j, r).unwrap_or_default();
            let label = format!(
                "{} · min {:.2} · med {:.2} · {mult}",
                a.count, a.min_ratio, a.median_ratio
            );
            if i == j {
                // A loop above or beside the node.
                let c = pos[i] + egui::vec2(0.0, if i == 0 { -12.0 } else { 22.0 });
                painter.circle_stroke(c, 10.0, Stroke::new(1.5, color));
                painter.text(
                    c + egui::vec2(0.0, 12.0),
                    egui::Align2::CENTER_TOP,
                    label,
                    font.clone(),
                    color,
                );
            } else {
                let (p, q) = (pos[i], pos[j]);
                let d = (q - p).normalized();
                let n = egui::vec2(-d.y, d.x) * 6.0; // the two directions side by side
                let (a0, b0) = (p + d * 26.0 + n, q - d * 26.0 + n);
                painter.arrow(a0, b0 - a0, Stroke::new(1.5, color));
                let mid = a0 + (b0 - a0) * 0.5 + n * 1.6;
                painter.text(mid, egui::Align2::CENTER_CENTER, label, font.clone(), color);
            }
        }
    }
    for (i, name) in names.iter().enumerate() {
        painter.circle_filled(pos[i], 20.0, Color32::from_rgb(235, 238, 245));
        painter.circle_stroke(pos[i], 20.0, Stroke::new(1.0, Color32::DARK_GRAY));
        painter.text(
            pos[i],
            egui::Align2::CENTER_CENTER,
            *name,
            egui::FontId::proportional(11.0),
            Color32::BLACK,
        );
    }
    if !g.diminishing.is_empty() {
        ui.label(
            RichText::new("A cycle with product below one: radii are diminishing (§6.2).")
                .color(Color32::from_rgb(210, 40, 40)),
        );
    }
}

/// Insertion radius of every Steiner vertex by the step that inserted it (log scale), with the
/// smallest so far; a click returns the step under the pointer.
fn radius_plot(ui: &mut egui::Ui, r: &Refiner) -> Option<u64> {
    let mut pts: Vec<[f64; 2]> = Vec::new();
    let mut low: Vec<[f64; 2]> = Vec::new();
    let mut min = f64::INFINITY;
    let mut infos: Vec<(u64, f64)> = r
        .vertex_infos()
        .iter()
        .filter(|v| v.step > 0 && v.radius > 0.0 && v.radius.is_finite())
        .map(|v| (v.step, v.radius))
        .collect();
    infos.sort_by_key(|x| x.0);
    let stride = (infos.len() / 5000).max(1);
    for (i, &(step, rad)) in infos.iter().enumerate() {
        min = min.min(rad);
        if i % stride == 0 {
            pts.push([step as f64, rad.log10()]);
            low.push([step as f64, min.log10()]);
        }
    }
    let resp = egui_plot::Plot::new("radii")
        .height(150.0)
        .allow_drag(false)
        .allow_scroll(false)
        .x_axis_label("step")
        .y_axis_label("log10 radius")
        .show(ui, |pu| {
            pu.points(egui_plot::Points::new("insertion radius", pts).radius(1.5));
            pu.line(egui_plot::Line::new("smallest so far", low));
            if pu.response().clicked() {
                pu.pointer_coordinate().map(|p| p.x.max(0.0).round() as u64)
            } else {
                None
            }
        });
    resp.inner
}
