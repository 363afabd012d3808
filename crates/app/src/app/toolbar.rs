//! The toolbar: the File and Examples menus, the drawing tools and the stepping controls.

use super::*;

impl RefineryApp {
    pub(super) fn status(&mut self, ui: &mut egui::Ui) {
        if let Some(e) = self.save_error.clone() {
            ui.horizontal_wrapped(|ui| {
                ui.label(RichText::new(e).color(colors::ERROR));
                let r = ui.button("Download .poly");
                self.remember("Download .poly", &r);
                if r.clicked() {
                    let text = refinery_engine::poly::write_poly(&self.doc.pslg, 1);
                    self.message = Some(crate::files::save("drawing.poly", &text, "text/plain"));
                }
            });
        }
        if let Some(m) = &self.message {
            ui.label(RichText::new(m).small());
        }
        match &self.player.timeline {
            Ok(t) => match t.last_event() {
                Some(ev) => {
                    ui.label(RichText::new(ev.pseudocode_line()).weak());
                    ui.label(ev.describe());
                }
                None => {
                    // Two lines like a step's (the canvas does not move when a run starts).
                    ui.label(RichText::new("Fig. A.1, lines 1–2").weak());
                    ui.label(CDT_SENTENCE);
                }
            },
            Err(e) => {
                ui.label(RichText::new(format!("Input error: {e}")).color(colors::ERROR));
            }
        }
    }

    /// The File menu's button: the menu stays open for clicks inside it (its fields and
    /// checkboxes; each of its actions closes it), and closes on a click elsewhere.
    pub(super) fn file_menu_button(&mut self, ui: &mut egui::Ui) -> egui::Response {
        use egui::containers::menu::{MenuButton, MenuConfig, SubMenuButton};
        let config =
            MenuConfig::new().close_behavior(egui::PopupCloseBehavior::CloseOnClickOutside);
        if egui::containers::menu::is_in_menu(ui) {
            SubMenuButton::new("File")
                .config(config)
                .ui(ui, |ui| self.file_menu(ui))
                .0
        } else {
            MenuButton::new("File")
                .config(config)
                .ui(ui, |ui| self.file_menu(ui))
                .0
        }
    }

    pub(super) fn file_menu(&mut self, ui: &mut egui::Ui) {
        let open = ui.button("Open .poly…");
        self.remember("Open .poly…", &open);
        if open.clicked() {
            crate::files::open_dialog();
            ui.close();
        }
        ui.label(
            RichText::new("or drop a .poly, .node, .svg, .dxf or .geojson file on the page")
                .small(),
        );
        // How finely SVG and DXF curves are flattened (a fraction of the drawing's diagonal);
        // a drawing shown unedited is imported again when it changes.
        ui.horizontal(|ui| {
            let label = ui.label("curve tolerance").on_hover_text(
                "SVG and DXF curves are flattened to this fraction of the drawing's diagonal \
                 (every vertex lies on its curve); the drawing shown, if unedited, is imported \
                 again",
            );
            let current = self.import_tolerance;
            let text = self
                .tolerance_text
                .get_or_insert_with(|| current.to_string());
            let r = ui
                .add(egui::TextEdit::singleline(text).desired_width(70.0))
                .labelled_by(label.id);
            put_rect(&mut self.widgets, "curve tolerance", &r);
            if r.lost_focus() || (r.changed() && ui.input(|i| i.key_pressed(Key::Enter))) {
                let t = text.trim().to_string();
                self.tolerance_text = None;
                match t.parse::<f64>() {
                    Ok(v) if v == current => {}
                    Ok(v) => {
                        if let Err(e) = self.set_import_tolerance(v) {
                            self.message = Some(e);
                        }
                    }
                    Err(_) => {
                        self.message = Some(format!(
                            "curve tolerance '{t}': a number (a fraction of the drawing's diagonal)"
                        ))
                    }
                }
            } else if !r.has_focus() && text.trim() != current.to_string() {
                self.tolerance_text = None;
            }
            ui.label(RichText::new("of the diagonal").small());
        });
        let save = ui.button("Save drawing as .poly");
        self.remember("Save drawing as .poly", &save);
        if save.clicked() {
            let text = refinery_engine::poly::write_poly(&self.doc.pslg, 1);
            self.message = Some(crate::files::save("drawing.poly", &text, "text/plain"));
            ui.close();
        }
        if let Ok(t) = &self.player.timeline {
            let r = t.current();
            let out = || {
                refinery_engine::poly::output_mesh(
                    r,
                    &self.doc.pslg,
                    refinery_engine::poly::OutputParts::default(),
                )
            };
            let node_ele = ui.button("Export mesh as .node/.ele");
            put_rect(&mut self.widgets, "Export mesh as .node/.ele", &node_ele);
            if node_ele.clicked() {
                let m = out();
                let node = refinery_engine::poly::write_node(&m, 1);
                let ele = refinery_engine::poly::write_ele(&m, 1, false);
                let a = crate::files::save("mesh.node", &node, "text/plain");
                let b = crate::files::save("mesh.ele", &ele, "text/plain");
                self.message = Some(format!("{a} {b}"));
                ui.close();
            }
            // For solvers: gmsh's .msh (4.1, or 2.2 for old readers) and VTK's .vtu, with the
            // segment markers and region attributes as physical groups / cell data, named as
            // the imported drawing named them (DXF layers, GeoJSON features).
            let o2 = ui
                .checkbox(&mut self.export_o2, "second order (-o2)")
                .on_hover_text("6-node triangles: a node at the midpoint of every edge");
            put_rect(&mut self.widgets, "second order (-o2)", &o2);
            use refinery_formats::msh::Version;
            for (label, file, version) in [
                ("Export .msh", "mesh.msh", Some(Version::V41)),
                ("Export .msh (2.2)", "mesh.msh", Some(Version::V22)),
                ("Export .vtu", "mesh.vtu", None),
            ] {
                let b = ui.button(label);
                put_rect(&mut self.widgets, label, &b);
                if b.clicked() {
                    let mut m = out();
                    if self.export_o2 {
                        refinery_engine::poly::add_midside_nodes(&mut m);
                    }
                    let names = self
                        .imported
                        .as_ref()
                        .filter(|i| i.current)
                        .map(|i| i.names.clone())
                        .unwrap_or_default();
                    let text = match version {
                        Some(v) => refinery_formats::msh::write(&m, &names, v),
                        None => refinery_formats::vtu::write(&m, &names),
                    };
                    self.message = Some(crate::files::save(file, &text, "text/plain"));
                    ui.close();
                }
            }
            let svg = ui.button("Export mesh as SVG");
            put_rect(&mut self.widgets, "Export mesh as SVG", &svg);
            if svg.clicked() {
                let svg = refinery_engine::poly::write_svg(&out(), 1200.0);
                self.message = Some(crate::files::save("mesh.svg", &svg, "image/svg+xml"));
                ui.close();
            }
            let anim = ui.button("Export animation (SVG)").on_hover_text(
                "The steps up to this one (at most the last 500) as an animated SVG for slides",
            );
            put_rect(&mut self.widgets, "Export animation (SVG)", &anim);
            if anim.clicked() {
                let to = t.position();
                let from = to.saturating_sub(500);
                self.message = Some(match crate::animation::animation_svg(t, from, to) {
                    Ok(svg) => crate::files::save("refinement.svg", &svg, "image/svg+xml"),
                    Err(e) => e,
                });
                ui.close();
            }
            let label = if self.recording {
                "Stop recording (WebM)"
            } else {
                "Record WebM"
            };
            let rec = ui.button(label).on_hover_text(
                "Record the canvas as a WebM video while you step or play; stop to download it",
            );
            put_rect(&mut self.widgets, "Record WebM", &rec);
            if rec.clicked() {
                let r = crate::files::record(!self.recording);
                self.recording = r == "started";
                self.message = Some(format!("Recording: {r}."));
                ui.close();
            }
            let png = ui.button("Export mesh as PNG");
            put_rect(&mut self.widgets, "Export mesh as PNG", &png);
            if png.clicked() {
                let svg = refinery_engine::poly::write_svg(&out(), 1200.0);
                self.message = Some(crate::files::save_png("mesh.png", &svg));
                ui.close();
            }
        }
        ui.separator();
        let empty = ui.button("Empty canvas");
        self.remember("Empty canvas", &empty);
        if empty.clicked() {
            let params = self.doc.params.clone();
            self.load(Document {
                pslg: Pslg::default(),
                params,
            });
            ui.close();
        }
    }

    pub(super) fn examples_menu(&mut self, ui: &mut egui::Ui) {
        for ex in crate::gallery::examples() {
            let r = ui.button(ex.name).on_hover_text(ex.about);
            self.remember(ex.name, &r);
            if r.clicked() {
                self.load(Document {
                    pslg: ex.pslg,
                    params: ex.params,
                });
                self.example = Some(ex.name.to_string());
                self.message = Some(format!("{}: {}", ex.name, ex.about));
                ui.close();
            }
        }
    }

    pub(super) fn controls(&mut self, ui: &mut egui::Ui) {
        if self.settings.show_tools {
            self.tools_row(ui);
        }
        self.step_rows(ui);
    }

    pub(super) fn tools_row(&mut self, ui: &mut egui::Ui) {
        ui.horizontal_wrapped(|ui| {
            ui.heading("Refinery");
            ui.separator();
            let f = self.file_menu_button(ui);
            self.remember("File", &f);
            let e = ui.menu_button("Examples", |ui| self.examples_menu(ui));
            self.remember("Examples", &e.response);
            ui.separator();
            let undo = ui
                .add_enabled(self.history.can_undo(), egui::Button::new("Undo"))
                .on_hover_text("Ctrl+Z");
            self.remember("Undo", &undo);
            if undo.clicked() {
                self.undo();
            }
            let redo = ui
                .add_enabled(self.history.can_redo(), egui::Button::new("Redo"))
                .on_hover_text("Ctrl+Shift+Z");
            self.remember("Redo", &redo);
            if redo.clicked() {
                self.redo();
            }
            ui.separator();
            for (t, name, tip) in Tool::ALL {
                let r = ui.selectable_label(self.tool == t, name).on_hover_text(tip);
                self.remember(name, &r);
                if r.clicked() {
                    self.set_tool(t);
                }
            }
            ui.separator();
            let r = ui.checkbox(&mut self.snap_to_grid, "Snap");
            self.remember("Snap", &r);
            if r.changed() && self.snap_to_grid {
                self.overlays.grid = true;
            }
            ui.checkbox(&mut self.overlays.grid, "Grid");
            if ui
                .button("Fit")
                .on_hover_text("Fit the drawing to the view")
                .clicked()
            {
                self.fitted = false;
            }
            let share = ui
                .button("Share")
                .on_hover_text("A link and an embed snippet for this drawing and settings");
            self.remember("Share", &share);
            if share.clicked() {
                self.open_share();
            }
        });
    }

    pub(super) fn step_rows(&mut self, ui: &mut egui::Ui) {
        ui.horizontal_wrapped(|ui| {
            if self.player.timeline.is_err() {
                ui.label(RichText::new("Fix the input to refine it.").color(colors::ERROR));
                return;
            }
            let p = &mut self.player;
            let clicked =
                |ui: &mut egui::Ui, name: &str, tip: &str, w: &mut BTreeMap<String, [f32; 4]>| {
                    let r = ui.button(name).on_hover_text(tip);
                    let rc = r.rect;
                    w.insert(
                        name.to_string(),
                        [rc.min.x, rc.min.y, rc.width(), rc.height()],
                    );
                    r.clicked()
                };
            if clicked(ui, "Reset", "Back to the CDT (Home)", &mut self.widgets) {
                p.reset();
            }
            if clicked(ui, "Back", "One step back (<-)", &mut self.widgets) {
                p.back(1);
            }
            if clicked(ui, "Step", "One step (->)", &mut self.widgets) {
                p.step(1);
            }
            let n = self.step_n;
            if clicked(ui, &format!("Step ×{n}"), "Shift+->", &mut self.widgets) {
                p.step(n as u64);
            }
            let n_label = ui.label("N");
            ui.add(egui::DragValue::new(&mut self.step_n).range(1..=100_000))
                .labelled_by(n_label.id)
                .on_hover_text("N, the number of steps of Step ×N");
            let p = &mut self.player;
            let playing = p.is_playing();
            let play = if playing { "Pause" } else { "Play" };
            if clicked(ui, play, "Play or pause (K)", &mut self.widgets) {
                p.play(!playing);
            }
            ui.add(
                egui::Slider::new(&mut p.speed, 1.0..=2000.0)
                    .clamping(egui::SliderClamping::Edits)
                    .logarithmic(true)
                    .text("steps/s"),
            );
            if p.is_running() {
                // An id of its own: "Run to end" takes this place when the run stops, and a
                // release that arrives a frame after the cancelling press must not click it.
                let r = ui
                    .push_id("cancel", |ui| ui.button("Cancel"))
                    .inner
                    .on_hover_text("Stop running");
                put_rect(&mut self.widgets, "Cancel", &r);
                if cancel_pressed(&r) {
                    p.cancel();
                }
                ui.spinner();
            } else if clicked(ui, "Run to end", "End", &mut self.widgets) {
                p.run_to_end();
            }
        });
        self.timeline_row(ui);
    }

    /// The step counter and the timeline slider (seek anywhere).
    pub(super) fn timeline_row(&mut self, ui: &mut egui::Ui) {
        let mut go = None;
        if let Ok(t) = &self.player.timeline {
            ui.horizontal(|ui| {
                let known = t.known_steps().max(t.position());
                let mut pos = t.position();
                let finished = t
                    .events()
                    .last()
                    .is_some_and(|e| matches!(e, refinery_engine::Event::Finished(_)));
                let label = if finished {
                    format!("step {pos} of {known}")
                } else {
                    format!("step {pos} of {known}+")
                };
                let l = ui.label(label);
                ui.spacing_mut().slider_width = (ui.available_width() - 20.0).max(100.0);
                let r = ui
                    .add(egui::Slider::new(&mut pos, 0..=known.max(1)).show_value(false))
                    .labelled_by(l.id);
                let rc = r.rect;
                self.widgets.insert(
                    "timeline".into(),
                    [rc.min.x, rc.min.y, rc.width(), rc.height()],
                );
                if r.changed() {
                    go = Some(pos);
                }
            });
        }
        if let Some(pos) = go {
            self.player.seek(pos);
        }
    }
}

/// Cancel answers the press as well as the click. During a run a frame can last longer than
/// egui's longest click (0.8 s of its frame clock), so a press and its release that fall in
/// two frames would not make a click, and the run would go on.
pub(super) fn cancel_pressed(r: &egui::Response) -> bool {
    r.clicked() || r.is_pointer_button_down_on()
}
