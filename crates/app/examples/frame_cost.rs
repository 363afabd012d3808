//! CPU cost of the app's frames on a large mesh (native, no GPU): layout + tessellation per
//! frame while panning (the cached mesh is moved), and per step (the cache is rebuilt).
//!
//! ```text
//! cargo run --release -p refinery-app --example frame_cost [TRIANGLES]
//! ```
use refinery_app::{Document, RefineryApp};
use refinery_engine::{Params, Pslg};
use std::time::Instant;

fn frame(ctx: &egui::Context, app: &mut RefineryApp, events: Vec<egui::Event>) -> f64 {
    let input = egui::RawInput {
        screen_rect: Some(egui::Rect::from_min_size(
            Default::default(),
            egui::vec2(1280.0, 860.0),
        )),
        events,
        ..Default::default()
    };
    let t = Instant::now();
    let out = ctx.run_ui(input, |ui| app.ui_root(ui));
    let _prims = ctx.tessellate(out.shapes, out.pixels_per_point);
    t.elapsed().as_secs_f64() * 1e3
}

fn main() {
    let target: f64 = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(1e5);
    // An area bound that gives about `target` triangles on the unit square.
    let area = 1.0 / (target * 0.63);
    let doc = Document {
        pslg: Pslg::unit_square(),
        params: Params {
            min_angle: 30.0,
            max_area: Some(area),
            max_steiner: Some(5_000_000),
            ..Params::default()
        },
    };
    let mut app = RefineryApp::with_document(doc);
    let ctx = egui::Context::default();
    frame(&ctx, &mut app, vec![]);
    let t = Instant::now();
    // Run to the end with the End key (in slices per frame).
    let mut frames = 0;
    frame(&ctx, &mut app, key(egui::Key::End));
    while !app.timeline().is_some_and(|t| t.current().is_done()) {
        frame(&ctx, &mut app, vec![]);
        frames += 1;
    }
    let tris = app
        .timeline()
        .map_or(0, |t| t.current().mesh().num_triangles());
    println!(
        "refined to {tris} triangles in {:.0} ms over {frames} frames",
        t.elapsed().as_secs_f64() * 1e3
    );
    let mut pan = Vec::new();
    for i in 0..30 {
        let dx = if i % 2 == 0 { 3.0 } else { -3.0 };
        app.view_mut().pan(egui::vec2(dx, 0.0));
        pan.push(frame(&ctx, &mut app, vec![]));
    }
    let mut idle = Vec::new();
    for _ in 0..30 {
        idle.push(frame(&ctx, &mut app, vec![]));
    }
    let mut back = Vec::new();
    for _ in 0..10 {
        back.push(frame(&ctx, &mut app, key(egui::Key::ArrowLeft)));
    }
    let med = |v: &mut Vec<f64>| {
        v.sort_by(f64::total_cmp);
        v[v.len() / 2]
    };
    println!(
        "median ms per frame at {tris} triangles: idle {:.2}, pan {:.2}, step back (cache rebuilt) {:.2}",
        med(&mut idle),
        med(&mut pan),
        med(&mut back)
    );
}

fn key(k: egui::Key) -> Vec<egui::Event> {
    [true, false]
        .into_iter()
        .map(|pressed| egui::Event::Key {
            key: k,
            physical_key: None,
            pressed,
            repeat: false,
            modifiers: egui::Modifiers::NONE,
        })
        .collect()
}
