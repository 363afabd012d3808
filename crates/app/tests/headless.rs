//! The app driven natively without a window: egui runs its frames on synthetic input, and the
//! state the page would export is checked (the same snapshot `window.refinery.state()` reads).
#![cfg(not(target_arch = "wasm32"))]

use egui::{Event, Key, Modifiers, RawInput, Rect};
use refinery_app::export;
use refinery_app::{Document, RefineryApp};

/// The snapshot is process-wide, so the tests take turns.
fn serial() -> std::sync::MutexGuard<'static, ()> {
    static LOCK: std::sync::Mutex<()> = std::sync::Mutex::new(());
    LOCK.lock().unwrap_or_else(|e| e.into_inner())
}

fn frame(ctx: &egui::Context, app: &mut RefineryApp, events: Vec<Event>) {
    let input = RawInput {
        screen_rect: Some(Rect::from_min_size(
            Default::default(),
            egui::vec2(1000.0, 700.0),
        )),
        events,
        ..Default::default()
    };
    let mut out = ctx.run_ui(input, |ui| app.ui_root(ui));
    out.textures_delta.clear(); // no renderer here
}

fn key(k: Key) -> Vec<Event> {
    [true, false]
        .into_iter()
        .map(|pressed| Event::Key {
            key: k,
            physical_key: None,
            pressed,
            repeat: false,
            modifiers: Modifiers::NONE,
        })
        .collect()
}

#[test]
fn keys_step_and_the_snapshot_follows_the_engine() {
    let _turn = serial();
    let ctx = egui::Context::default();
    let mut app = RefineryApp::with_document(Document::default());
    frame(&ctx, &mut app, vec![]);
    let s = export::snapshot();
    assert!(s.started);
    assert_eq!((s.step, s.vertices, s.triangles), (0, 8, 8));
    // Three presses in one frame are three steps.
    let mut ev = key(Key::ArrowRight);
    ev.extend(key(Key::ArrowRight));
    ev.extend(key(Key::ArrowRight));
    frame(&ctx, &mut app, ev);
    let s = export::snapshot();
    assert_eq!(s.step, 3);
    let t = app.timeline().expect("valid document");
    assert_eq!(s.triangles, t.current().mesh().num_triangles());
    assert_eq!(s.last_event, t.last_event().map(|e| e.describe()));
    frame(&ctx, &mut app, key(Key::ArrowLeft));
    assert_eq!(export::snapshot().step, 2);
    frame(&ctx, &mut app, key(Key::End));
    let s = export::snapshot();
    assert!(s.done, "{s:?}");
    let t = app.timeline().expect("valid document");
    t.current()
        .check()
        .expect("the mesh the app shows is valid");
    t.current().check_quality().expect("and meets the bounds");
    frame(&ctx, &mut app, key(Key::Home));
    assert_eq!(export::snapshot().step, 0);
}

#[test]
fn invalid_input_is_shown_not_fatal() {
    let _turn = serial();
    let ctx = egui::Context::default();
    let mut doc = Document::default();
    doc.pslg.vertices[3].x = f64::NAN;
    let mut app = RefineryApp::with_document(doc);
    frame(&ctx, &mut app, key(Key::ArrowRight));
    let s = export::snapshot();
    assert!(s.started);
    let err = s.error.expect("the error is shown");
    assert!(err.contains("vertex 3"), "{err}");
    assert_eq!(s.triangles, 0);
}
