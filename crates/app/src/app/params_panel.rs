//! The Parameters panel: the angle and B, φ and Table 1's bound, the area bound, the budget,
//! encroachment, the small-angle strategies, splitting, the interior bound, the queue, the view.

use super::*;

impl RefineryApp {
    /// The Parameters panel in a scroll area; a changed parameter set is applied as an edit
    /// of the document (undoable; refinement restarts from the CDT and the view is kept).
    pub(super) fn parameters(&mut self, ui: &mut egui::Ui) {
        let phi = self.phi();
        let mut cx = PanelCx {
            player: &mut self.player,
            widgets: &mut self.widgets,
            message: &mut self.message,
        };
        let (panel, params, look) = (
            &mut self.params_panel,
            &self.doc.params,
            (&mut self.overlays, &mut self.shading),
        );
        let changed = egui::ScrollArea::vertical()
            .show(ui, |ui| panel.ui(ui, &mut cx, params, phi, look))
            .inner;
        if let Some(p) = changed {
            self.edit(|d| d.params = p);
        }
    }
}

/// The panel's own state: the angle being typed.
#[derive(Debug, Default)]
pub(super) struct ParamsPanel {
    angle_text: Option<String>,
    /// The size field being typed (applied on Enter or when the field is left).
    size_text: Option<String>,
}

impl ParamsPanel {
    /// The parameters `params` of the document (φ the engine measured, for Table 1's bounds)
    /// and the view's shading and overlays; returns the new parameters when one changed.
    pub(super) fn ui(
        &mut self,
        ui: &mut egui::Ui,
        cx: &mut PanelCx,
        params: &refinery_engine::Params,
        phi: Option<f64>,
        (overlays, shading): (&mut Overlays, &mut Shading),
    ) -> Option<refinery_engine::Params> {
        ui.heading("Parameters");
        let before = params.clone();
        let mut p = params.clone();
        ui.horizontal(|ui| {
            // Sliders never change a value they were given (an embed's, a link's, a file's):
            // `Edits` clamps only what the user enters.
            ui.add(
                egui::Slider::new(&mut p.min_angle, 0.0..=45.0)
                    .clamping(egui::SliderClamping::Edits)
                    .text("min angle (°)"),
            );
        });
        ui.horizontal(|ui| {
            let label = ui.label("angle (°)");
            // A text field: type the bound exactly (Enter or leaving the field applies it).
            if self.angle_text.is_none() {
                self.angle_text = Some(format!("{}", p.min_angle));
            }
            let text = self.angle_text.get_or_insert_with(String::new);
            let r = ui
                .add(egui::TextEdit::singleline(text).desired_width(60.0))
                .labelled_by(label.id);
            if r.lost_focus() || (r.changed() && ui.input(|i| i.key_pressed(Key::Enter))) {
                match text.trim().trim_end_matches('°').parse::<f64>() {
                    Ok(v) if (0.0..=60.0).contains(&v) => p.min_angle = v,
                    _ => *cx.message = Some(format!("'{text}' is not an angle between 0 and 60")),
                }
                self.angle_text = None;
            } else if !r.has_focus() && text.parse::<f64>().ok() != Some(p.min_angle) {
                self.angle_text = None;
            }
        });
        let b = refinery_engine::geometry::ratio_bound_for_angle(p.min_angle);
        ui.label(format!("B = {b:.3} (circumradius / shortest edge)"));
        if let Some(phi) = phi {
            let h = (phi.min(60.0) / 2.0).to_radians().sin();
            let (circle, lens) = (
                (h / 2f64.sqrt()).asin().to_degrees(),
                ((3f64.sqrt() / 2.0) * h).asin().to_degrees(),
            );
            if phi < 60.0 {
                ui.label(
                    RichText::new(format!(
                        "Smallest input angle φ = {phi:.2}°: the Terminator guarantees \
                         {circle:.2}° with circles, {lens:.2}° with lenses (Table 1)."
                    ))
                    .small(),
                );
                if p.terminator.is_none() && p.encroachment != Encroachment::Chew {
                    ui.label(
                        RichText::new(
                            "With an input angle below 60° Ruppert's algorithm may not \
                             terminate (Theorem 4 needs 60°): it can refine toward the apex \
                             until the precision floor or the budget stops it.",
                        )
                        .small()
                        .color(colors::ERROR),
                    );
                    let r = ui
                        .button("Use the Terminator")
                        .on_hover_text("Turn on the Terminator (§6.3): it terminates on any input");
                    put_rect(cx.widgets, "Use the Terminator", &r);
                    if r.clicked() {
                        p.terminator = Some(TerminatorOptions::default());
                    }
                }
            } else {
                ui.label(
                    RichText::new(format!(
                        "Smallest input angle φ = {phi:.1}° >= 60°: Ruppert terminates up to \
                         20.7°, lenses to 25.7°, Chew to 26.5° (§3.3, §4.2, §6.4)."
                    ))
                    .small(),
                );
            }
        }
        if p.min_angle > 34.0 {
            ui.label(
                RichText::new(
                    "Above about 34° refinement is not expected to terminate: the Steiner \
                     budget will end it.",
                )
                .color(Color32::from_rgb(200, 110, 0)),
            );
        }
        let mut use_area = p.max_area.is_some();
        if ui.checkbox(&mut use_area, "maximum area").changed() {
            p.max_area = if use_area { Some(0.01) } else { None };
        }
        if let Some(a) = &mut p.max_area {
            // In the input's units: from a billionth of the domain's area to all of it.
            let domain = cx
                .player
                .timeline
                .as_ref()
                .ok()
                .map(|t| t.current().domain_area())
                .filter(|d| d.is_finite() && *d > 0.0)
                .unwrap_or(1.0);
            ui.add(
                egui::Slider::new(a, domain * 1e-9..=domain)
                    .logarithmic(true)
                    .clamping(egui::SliderClamping::Edits)
                    .text("area"),
            );
        }
        ui.horizontal(|ui| {
            // A size field (Triangle's -u without recompiling): an expression in x and y.
            let label = ui.label("size field").on_hover_text(
                "The longest edge wanted at (x, y), e.g. 0.02 + 0.1*hypot(x-1, y); empty for none",
            );
            let text = self
                .size_text
                .get_or_insert_with(|| p.size.clone().unwrap_or_default());
            let r = ui
                .add(egui::TextEdit::singleline(text).desired_width(140.0))
                .labelled_by(label.id);
            put_rect(cx.widgets, "size field", &r);
            if r.lost_focus() || (r.changed() && ui.input(|i| i.key_pressed(Key::Enter))) {
                let t = text.trim().to_string();
                if t.is_empty() {
                    p.size = None;
                } else {
                    match refinery_engine::field::SizeExpr::parse(&t) {
                        Ok(_) => p.size = Some(t),
                        Err(e) => *cx.message = Some(e),
                    }
                }
                self.size_text = None;
            } else if !r.has_focus() && text.trim() != p.size.as_deref().unwrap_or("") {
                self.size_text = None;
            }
        });
        // The floor below which the field is not followed (so refinement ends), shown
        // whenever a field is in use.
        if let Some(floor) = cx
            .player
            .timeline
            .as_ref()
            .ok()
            .and_then(|t| t.current().size_field().map(|f| f.floor))
        {
            let how = if p.size_floor.is_some() {
                "size-floor"
            } else {
                "a thousandth of the domain's diagonal"
            };
            let l = ui.small(format!("floor {floor:.4e} ({how})"));
            put_rect(cx.widgets, "size floor", &l);
        }
        let holes = ui
            .checkbox(&mut p.holes_auto, "holes by nesting (holes=auto)")
            .on_hover_text("Find the holes from the segments: a face inside an odd number of outlines is meshed, inside an even number it is a hole");
        put_rect(cx.widgets, "holes by nesting", &holes);
        let mut budget = p.max_steiner.unwrap_or(200_000);
        ui.add(
            egui::Slider::new(&mut budget, 10..=5_000_000)
                .logarithmic(true)
                .clamping(egui::SliderClamping::Edits)
                .text("Steiner budget"),
        );
        p.max_steiner = Some(budget);
        ui.separator();
        ui.label("Encroachment");
        for (e, name, tip) in [
            (
                Encroachment::DiametralCircle,
                "diametral circles",
                "Ruppert (§3)",
            ),
            (
                Encroachment::DiametralLens,
                "diametral lenses",
                "§6.4, Fig. 32",
            ),
            (
                Encroachment::Chew,
                "Chew's rule (§4)",
                "A subsegment is encroached only when a skinny triangle's circumcenter lies \
                 beyond it; free vertices in its diametral circle are deleted first",
            ),
        ] {
            let r = ui
                .radio_value(&mut p.encroachment, e, name)
                .on_hover_text(tip);
            put_rect(cx.widgets, name, &r);
            if r.changed() && e == Encroachment::Chew && p.terminator.is_some() {
                // §6.4: the Chew–Terminator combination is unsatisfactory (Fig. 31).
                p.terminator = None;
                *cx.message = Some(
                    "The Terminator was turned off: it is not combined with Chew's rule (§6.4, \
                     Fig. 31)."
                        .into(),
                );
            }
        }
        ui.label("Small angles");
        let mut term = p.terminator.is_some();
        let chew = p.encroachment == Encroachment::Chew;
        let r = ui
            .add_enabled(
                !chew,
                egui::Checkbox::new(&mut term, "the Terminator (§6.3)"),
            )
            .on_hover_text(
                "Concentric shells plus SPLITPERMITTED: splits at small input angles that would \
             create shorter edges are declined",
            )
            .on_disabled_hover_text(
                "Not with Chew's rule: §6.4 shows the combination may not terminate or leaves \
                 arbitrarily skinny triangles (Fig. 31), and Table 1 gives it no bound",
            );
        put_rect(cx.widgets, "the Terminator (§6.3)", &r);
        if r.changed() {
            p.terminator = term.then(TerminatorOptions::default);
        }
        if let Some(o) = &mut p.terminator {
            ui.horizontal_wrapped(|ui| {
                for (flag, name, tip) in [
                    (
                        &mut o.a,
                        "A",
                        "r_min >= d: no edge shorter than an existing one",
                    ),
                    (&mut o.b, "B", "the triangle is too large"),
                    (&mut o.c, "C", "the length is not a power of two"),
                    (&mut o.d, "D", "a cluster at each end"),
                    (&mut o.e, "E", "a shorter subsegment in the cluster"),
                    (&mut o.f, "F", "no ancestor on the same segment"),
                ] {
                    ui.checkbox(flag, name).on_hover_text(tip);
                }
            });
            let mut edge = o.radius == RadiusRule::ShortestEdge;
            if ui
                .checkbox(&mut edge, "d = shortest edge (§6.5)")
                .on_hover_text("Compare r_min with the triangle's shortest edge instead of r_g")
                .changed()
            {
                o.radius = if edge {
                    RadiusRule::ShortestEdge
                } else {
                    RadiusRule::Grandparent
                };
            }
        } else {
            ui.checkbox(&mut p.shells, "concentric shells (§6.2)")
                .on_hover_text(
                    "Split subsegments at small input angles on power-of-two shells, and leave \
                 triangles whose small angle is an input angle alone",
                );
        }
        ui.checkbox(&mut p.corner_lop, "corner-lopping (§6.1)")
            .on_hover_text(
                "Cut small input angles off with shields of radius lfs/3, fill with fans",
            );
        ui.label("Splitting");
        ui.checkbox(&mut p.range_restricted, "range-restricted lengths (§7.3)");
        ui.checkbox(&mut p.offcenter, "off-centers (Üngör)")
            .on_hover_text("Insert the off-center when it is nearer the shortest edge");
        ui.horizontal(|ui| {
            let l = ui.label("interior bound (§7.2)");
            let combo = egui::ComboBox::from_id_salt("interior")
                .selected_text(match p.interior {
                    None => "off",
                    Some(InteriorBound::SegmentFree) => "B = 1 away from segments",
                    Some(InteriorBound::RadiusGuarded) => "guarded splits",
                })
                .show_ui(ui, |ui| {
                    for (v, name) in [
                        (None, "off"),
                        (Some(InteriorBound::SegmentFree), "B = 1 away from segments"),
                        (Some(InteriorBound::RadiusGuarded), "guarded splits"),
                    ] {
                        ui.selectable_value(&mut p.interior, v, name);
                    }
                });
            combo.response.labelled_by(l.id);
        });
        ui.label("Queue order");
        for (q, name) in [
            (QueueOrder::Buckets, "64 buckets"),
            (QueueOrder::Heap, "heap (worst first)"),
            (QueueOrder::Fifo, "FIFO"),
        ] {
            ui.radio_value(&mut p.queue, q, name);
        }

        ui.separator();
        ui.heading("View");
        ui.horizontal_wrapped(|ui| {
            ui.label("shading");
            ui.radio_value(shading, Shading::Plain, "plain");
            ui.radio_value(shading, Shading::Quality, "quality");
            ui.radio_value(shading, Shading::Lfs, "lfs");
            ui.radio_value(shading, Shading::Density, "size / lfs")
                .on_hover_text(
                    "Density against the local feature size (§3.2, Theorem 8): dark where \
                     triangles are much smaller than the input's features need",
                );
            ui.radio_value(shading, Shading::Size, "size field")
                .on_hover_text(
                    "The size field (size=) at each triangle: dark where it asks for small edges",
                );
        });
        ui.checkbox(&mut overlays.radii, "insertion radii");
        ui.checkbox(&mut overlays.parents, "parent -> child (Fig. 11)");
        ui.checkbox(&mut overlays.kinds, "vertex kinds");
        ui.checkbox(&mut overlays.rejected, "all rejected circumcenters");
        if let Ok(t) = &cx.player.timeline {
            let notes = t.current().notes();
            if !notes.is_empty() {
                ui.separator();
                ui.label(RichText::new("Input repairs").strong());
                for n in notes.iter().take(20) {
                    ui.label(RichText::new(n.to_string()).small());
                }
                if notes.len() > 20 {
                    ui.label(format!("… and {} more", notes.len() - 20));
                }
            }
        }
        (p != before).then_some(p)
    }
}
