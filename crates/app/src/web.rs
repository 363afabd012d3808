//! The browser entry point: a `WebHandle` that starts eframe's `WebRunner` on the page's
//! canvas (the shape of egui_demo_app's `web.rs`), plus what the page reads and calls.

use crate::app::RefineryApp;
use crate::export;
use wasm_bindgen::prelude::*;

/// The app running in one canvas.
#[wasm_bindgen]
pub struct WebHandle {
    runner: eframe::WebRunner,
}

#[wasm_bindgen]
impl WebHandle {
    #[wasm_bindgen(constructor)]
    #[allow(clippy::new_without_default)]
    pub fn new() -> Self {
        // Logging goes to the browser console; a second init is harmless.
        let _ = eframe::WebLogger::init(log::LevelFilter::Info);
        WebHandle {
            runner: eframe::WebRunner::new(),
        }
    }

    /// Starts the app on `canvas`.
    #[wasm_bindgen]
    pub async fn start(&self, canvas: web_sys::HtmlCanvasElement) -> Result<(), JsValue> {
        self.runner
            .start(
                canvas,
                eframe::WebOptions::default(),
                Box::new(|cc| Ok(Box::new(RefineryApp::new(cc)))),
            )
            .await
    }

    #[wasm_bindgen]
    pub fn destroy(&self) {
        self.runner.destroy();
    }

    /// Has the app panicked? (The page then shows the message instead of a frozen canvas.)
    #[wasm_bindgen]
    pub fn has_panicked(&self) -> bool {
        self.runner.has_panicked()
    }

    #[wasm_bindgen]
    pub fn panic_message(&self) -> Option<String> {
        self.runner.panic_summary().map(|s| s.message())
    }

    #[wasm_bindgen]
    pub fn panic_callstack(&self) -> Option<String> {
        self.runner.panic_summary().map(|s| s.callstack())
    }

    /// The app's state as JSON (see [`crate::export::StateSnapshot`]).
    #[wasm_bindgen]
    pub fn state(&self) -> String {
        let mut s = export::snapshot();
        s.panicked = self.runner.has_panicked();
        serde_json::to_string(&s).unwrap_or_else(|_| "{}".into())
    }

    /// Imports a `.poly` or `.node` file's text (the page's file picker calls this).
    #[wasm_bindgen]
    pub fn import(&self, name: String, text: String) {
        crate::files::set_import(name, text);
    }

    /// Makes the app panic on its next frame (for testing the panic display).
    #[wasm_bindgen]
    pub fn panic_for_test(&self) {
        if let Some(mut app) = self.runner.app_mut::<RefineryApp>() {
            app.request_panic();
        }
        export::request_repaint();
    }
}
