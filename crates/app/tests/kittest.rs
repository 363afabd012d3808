//! The app driven through its widgets by label (egui_kittest + AccessKit): draw a polygon on
//! the canvas, set the angle, step, and read the log and the statistics.
#![cfg(not(target_arch = "wasm32"))]

use egui::{Event, Key, Modifiers, PointerButton, Pos2};
use egui_kittest::kittest::Queryable;
use egui_kittest::Harness;
use refinery_app::app::Tool;
use refinery_app::{Document, RefineryApp};

fn harness() -> Harness<'static, RefineryApp> {
    Harness::builder()
        .with_size(egui::vec2(1400.0, 900.0))
        .build_ui_state(
            |ui, app: &mut RefineryApp| app.ui_root(ui),
            RefineryApp::with_document(Document::default()),
        )
}

fn click_canvas(h: &mut Harness<'static, RefineryApp>, world: (f64, f64)) {
    let rect = h.state().canvas_rect();
    let view = h.state().view();
    let p = view.to_screen(rect, refinery_engine::Point::new(world.0, world.1));
    h.hover_at(p);
    h.run();
    for pressed in [true, false] {
        h.event(Event::PointerButton {
            pos: p,
            button: PointerButton::Primary,
            pressed,
            modifiers: Modifiers::NONE,
        });
        h.run_steps(1);
    }
    // Far enough in time from the next click not to make a double click.
    h.step();
    let _ = Pos2::ZERO;
}

#[test]
fn draw_a_polygon_set_the_angle_step_and_read_log_and_statistics() {
    let mut h = harness();
    h.run();
    h.get_by_label("File").click();
    h.run();
    h.get_by_label("Empty canvas").click();
    h.run();
    assert_eq!(h.state().doc.pslg.vertices.len(), 0);
    h.get_by_label("Polygon").click();
    h.run();
    assert_eq!(h.state().tool(), Tool::Polygon);
    // The empty canvas keeps the previous view: draw within it.
    let pts = [
        (0.1, 0.1),
        (0.9, 0.15),
        (0.8, 0.85),
        (0.35, 0.9),
        (0.05, 0.5),
    ];
    for p in pts {
        click_canvas(&mut h, p);
    }
    h.key_press(Key::Enter);
    h.run();
    let g = &h.state().doc.pslg;
    assert_eq!(g.vertices.len(), 5, "{g:?}");
    assert_eq!(g.segments.len(), 5, "a closed polygon");
    // Set the angle by typing it.
    let field = h.get_by_label("angle (°)");
    field.focus();
    h.run();
    h.key_press_modifiers(Modifiers::COMMAND, Key::A);
    h.get_by_label("angle (°)").type_text("31.5");
    h.run();
    h.key_press(Key::Enter);
    h.run();
    assert_eq!(h.state().doc.params.min_angle, 31.5);
    // Step three times: the log lists three sentences.
    for _ in 0..3 {
        h.get_by_label("Step").click();
        h.run();
    }
    assert_eq!(h.state().timeline().expect("valid").position(), 3);
    let events: Vec<String> = h
        .state()
        .timeline()
        .expect("valid")
        .events()
        .iter()
        .map(|e| e.describe())
        .collect();
    assert_eq!(events.len(), 3);
    for (i, e) in events.iter().enumerate() {
        // Each log row is "N. sentence".
        assert!(
            h.query_by_label(&format!("{}. {e}", i + 1)).is_some(),
            "the log lacks row {}: {e}",
            i + 1
        );
    }
    // Run to the end (in slices) and read the statistics.
    h.get_by_label("Run to end").click();
    h.run();
    for _ in 0..200 {
        if h.state().timeline().is_some_and(|t| t.current().is_done()) {
            break;
        }
        h.step();
    }
    let t = h.state().timeline().expect("valid");
    assert!(t.current().is_done());
    t.current().check().expect("valid mesh");
    let s = t.current().summary().expect("finished").clone();
    assert!(s.complete, "{s:?}");
    h.get_by_label("Statistics").click();
    h.run();
    assert!(h
        .query_by_label("No triangle is below the angle bound.")
        .is_some());
    // The statistics table shows this mesh's counts in its rows: the value is the label
    // right of its name on the same row, not just some label that equals the number.
    for (name, value) in [
        ("triangles", s.triangles.to_string()),
        ("vertices", s.vertices.to_string()),
        ("below the bound", "0".to_string()),
    ] {
        let key = h.get_by_label(name).rect();
        let beside = h.query_all_by_label(&value).any(|n| {
            let r = n.rect();
            (r.center().y - key.center().y).abs() < 4.0 && r.min.x > key.max.x
        });
        assert!(beside, "the statistics row '{name}' does not show {value}");
    }
}

#[test]
fn undo_and_redo_edits_and_examples_load() {
    let mut h = harness();
    h.run();
    let start = h.state().doc.clone();
    h.get_by_label("Examples").click();
    h.run();
    h.get_by_label("Segments at 5°").click();
    h.run();
    assert_ne!(h.state().doc, start);
    assert!(h.state().doc.params.terminator.is_some());
    h.get_by_label("Undo").click();
    h.run();
    assert_eq!(h.state().doc, start);
    h.key_press_modifiers(Modifiers::COMMAND | Modifiers::SHIFT, Key::Z);
    h.run();
    assert_ne!(h.state().doc, start);
    // Lenses by their label; the refinement restarts with them.
    h.get_by_label("diametral lenses").click();
    h.run();
    assert_eq!(
        h.state().doc.params.encroachment,
        refinery_engine::Encroachment::DiametralLens
    );
    assert_eq!(h.state().timeline().expect("valid").position(), 0);
}

#[test]
fn a_breakpoint_on_rejection_lands_on_the_first_rejected_circumcenter() {
    let mut h = harness();
    h.run();
    // Where the engine rejects first, on this document.
    let doc = h.state().doc.clone();
    let mut t = refinery_engine::Timeline::new(
        refinery_engine::Refiner::new(&doc.pslg, doc.params.clone()).expect("valid"),
    );
    t.run();
    let first = t
        .events()
        .iter()
        .position(|e| matches!(e, refinery_engine::Event::RejectCircumcenter { .. }))
        .expect("the sample rejects a circumcenter") as u64
        + 1;
    h.get_by_label("Debugger").click();
    h.run();
    // "circumcenter rejected" is on by default; run to it.
    h.get_by_label("Run to breakpoint").click();
    for _ in 0..100 {
        h.step();
    }
    h.run();
    let pos = h.state().timeline().expect("valid").position();
    assert_eq!(pos, first);
    let last = h
        .state()
        .timeline()
        .expect("valid")
        .last_event()
        .expect("an event")
        .clone();
    assert!(matches!(
        last,
        refinery_engine::Event::RejectCircumcenter { .. }
    ));
    // The flow graph is drawn with the nodes' names.
    assert!(h
        .query_by_label("Insertion-radius flow graph (Figs. 13, 17)")
        .is_some());
}

#[test]
fn lessons_open_at_their_first_step() {
    let mut h = harness();
    h.run();
    h.get_by_label("Lessons").click();
    h.run();
    h.get_by_label("The Terminator declines a split (§6.3, Fig. 30)")
        .click();
    h.run();
    let t = h.state().timeline().expect("valid");
    let l = refinery_app::lessons::lessons()
        .into_iter()
        .find(|l| l.name == "The Terminator declines a split")
        .expect("lesson");
    let (a, b) = l.range().expect("range");
    assert_eq!(t.position(), a);
    h.get_by_label("End of lesson").click();
    h.run();
    let t = h.state().timeline().expect("valid");
    assert_eq!(t.position(), b);
    assert_eq!(t.last_event().expect("event").kind(), "decline");
}

#[test]
fn a_small_input_angle_offers_the_terminator_in_one_click() {
    // A wedge of 5° under plain Ruppert: the parameters say so and offer the Terminator.
    let pslg = refinery_engine::Pslg {
        vertices: vec![
            refinery_engine::Point::new(0.0, 0.0),
            refinery_engine::Point::new(1.0, 0.0),
            refinery_engine::Point::new(5f64.to_radians().cos(), 5f64.to_radians().sin()),
        ],
        segments: vec![[0, 1], [1, 2], [2, 0]],
        ..Default::default()
    };
    let doc = Document {
        pslg,
        ..Document::default()
    };
    assert!(doc.params.terminator.is_none());
    let mut h = Harness::builder()
        .with_size(egui::vec2(1400.0, 900.0))
        .build_ui_state(
            |ui, app: &mut RefineryApp| app.ui_root(ui),
            RefineryApp::with_document(doc),
        );
    h.run();
    h.get_by_label("Use the Terminator").click();
    h.run();
    assert!(
        h.state().doc.params.terminator.is_some(),
        "one click turned the Terminator on"
    );
    h.run();
    assert!(
        h.query_by_label("Use the Terminator").is_none(),
        "the offer is gone once the Terminator is on"
    );
}

#[test]
fn the_parameters_panel_never_changes_a_value_it_was_given() {
    // Values outside the sliders' ranges, as an embed, a link or an imported file gives them:
    // an area bound of 2e-8 on the unit square, one of 500 on an input in hundreds (the old
    // slider ended at 10), a budget of 5, an angle of 50° and a playing speed of 5000 steps/s.
    // Until this test the panel clamped them silently and the refinement changed under the
    // user (a 2e-8 bound became 1e-6).
    // (1e-12 is below even the domain-relative range of the area slider.)
    for (scale, area, budget, angle) in [
        (1.0, 2e-8, 2_000_000, 30.0),
        (300.0, 500.0, 5, 50.0),
        (1.0, 1e-12, 100, 20.0),
    ] {
        let mut doc = Document::default();
        for v in &mut doc.pslg.vertices {
            v.x *= scale;
            v.y *= scale;
        }
        for p in &mut doc.pslg.holes {
            p.x *= scale;
            p.y *= scale;
        }
        doc.params.max_area = Some(area);
        doc.params.max_steiner = Some(budget);
        doc.params.min_angle = angle;
        let mut app = RefineryApp::with_document(doc.clone());
        let fast = refinery_app::embed::EmbedConfig::from_json(r#"{"speed": "5000"}"#)
            .and_then(|c| c.settings(&doc.params))
            .expect("a speed option");
        let mut settings = fast;
        settings.params = doc.params.clone();
        app.apply_settings(settings, None);
        let mut h = Harness::builder()
            .with_size(egui::vec2(1400.0, 900.0))
            .build_ui_state(|ui, app: &mut RefineryApp| app.ui_root(ui), app);
        h.run();
        h.run();
        // The panel is there (its sliders were drawn), and nothing moved.
        assert!(h.query_all_by_label("Steiner budget").count() > 0);
        assert_eq!(h.state().doc.params, doc.params, "scale {scale}");
        assert_eq!(h.state().playing_speed(), 5000.0);
    }
}
