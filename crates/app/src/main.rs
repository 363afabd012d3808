//! Native entry point, for development: `cargo run -p refinery-app`.

#[cfg(not(target_arch = "wasm32"))]
fn main() -> eframe::Result {
    let options = eframe::NativeOptions {
        viewport: egui::ViewportBuilder::default().with_inner_size([1200.0, 800.0]),
        ..Default::default()
    };
    eframe::run_native(
        "Refinery",
        options,
        Box::new(|cc| Ok(Box::new(refinery_app::RefineryApp::new(cc)))),
    )
}

#[cfg(target_arch = "wasm32")]
fn main() {}
