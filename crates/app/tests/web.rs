//! Tests that run as WebAssembly in headless Chromium (`wasm-pack test --headless --chrome`):
//! the engine refines in wasm exactly as natively, and the app state works there.
#![cfg(target_arch = "wasm32")]

use refinery_app::{Document, RefineryApp};
use refinery_engine::{Encroachment, Event, Params, Pslg, Refiner, Timeline};
use wasm_bindgen_test::*;

wasm_bindgen_test_configure!(run_in_browser);

#[wasm_bindgen_test]
fn engine_refines_and_checks_in_wasm() {
    for enc in [Encroachment::DiametralCircle, Encroachment::DiametralLens] {
        let params = Params {
            min_angle: 30.0,
            max_area: Some(0.005),
            encroachment: enc,
            ..Params::default()
        };
        let mut r = Refiner::new(&Pslg::square_with_hole(), params).expect("valid input");
        let s = r.run();
        assert!(s.complete, "{s:?}");
        assert!(s.min_angle >= 30.0, "{s:?}");
        r.check().expect("mesh invariants");
        r.check_quality().expect("quality");
    }
}

#[wasm_bindgen_test]
fn stepping_back_replays_exactly_in_wasm() {
    let params = Params {
        min_angle: 28.0,
        max_area: Some(0.004),
        ..Params::default()
    };
    let r = Refiner::new(&Pslg::square_with_hole(), params).expect("valid input");
    let mut t = Timeline::new(r);
    let mut events = Vec::new();
    for _ in 0..40 {
        events.push(t.step());
    }
    assert_eq!(t.position(), 40, "the run is longer than 40 steps");
    t.seek(10);
    assert_eq!(t.position(), 10);
    let again: Vec<Event> = (0..30).map(|_| t.step()).collect();
    assert_eq!(&events[10..], &again[..]);
}

#[wasm_bindgen_test]
fn app_starts_on_the_sample() {
    let app = RefineryApp::with_document(Document::default());
    let t = app.timeline().expect("the sample is valid");
    assert_eq!(t.current().mesh().num_triangles(), 8);
}
