//! Import and export: in the browser through small functions of the page (`index.html`:
//! `refineryDownload`, `refineryDownloadPng`, `refineryOpenFile`), natively into files under
//! `refinery-export/`. Drag and drop comes through egui (`RawInput::dropped_files`).

use crate::export::Shared;

/// Queues a file for `shared`'s app (the page's file input, a drop read in the background).
pub fn set_import(shared: &Shared, name: String, text: String) {
    if let Ok(mut g) = shared.import.lock() {
        *g = Some((name, text));
    }
    shared.request_repaint();
}

/// The file queued since the last frame, if any.
pub fn take_import(shared: &Shared) -> Option<(String, String)> {
    shared.import.lock().ok().and_then(|mut g| g.take())
}

#[cfg(target_arch = "wasm32")]
mod imp {
    use wasm_bindgen::prelude::*;

    #[wasm_bindgen]
    extern "C" {
        #[wasm_bindgen(catch, js_namespace = window, js_name = refineryDownload)]
        fn download(name: &str, data: &str, mime: &str) -> Result<(), JsValue>;
        #[wasm_bindgen(catch, js_namespace = window, js_name = refineryDownloadPng)]
        fn download_png(name: &str, svg: &str) -> Result<(), JsValue>;
        #[wasm_bindgen(catch, js_namespace = window, js_name = refineryOpenFile)]
        fn open_file() -> Result<(), JsValue>;
        #[wasm_bindgen(catch, js_namespace = window, js_name = refineryRecord)]
        fn record_js(on: bool) -> Result<String, JsValue>;
    }

    /// Starts or stops recording the canvas as WebM (the page's MediaRecorder); returns
    /// `"started"`, `"stopped"` (downloaded) or why it cannot.
    pub fn record(on: bool) -> String {
        record_js(on).unwrap_or_else(|_| "this page cannot record the canvas".into())
    }

    pub fn save(name: &str, data: &str, mime: &str) -> String {
        match download(name, data, mime) {
            Ok(()) => format!("Downloaded {name}."),
            Err(_) => format!("{name}: this page cannot download files."),
        }
    }

    pub fn save_png(name: &str, svg: &str) -> String {
        match download_png(name, svg) {
            Ok(()) => format!("Downloaded {name}."),
            Err(_) => format!("{name}: this page cannot download files."),
        }
    }

    pub fn open_dialog() {
        let _ = open_file();
    }
}

#[cfg(not(target_arch = "wasm32"))]
mod imp {
    use std::path::PathBuf;

    fn dir() -> PathBuf {
        PathBuf::from("refinery-export")
    }

    pub fn save(name: &str, data: &str, _mime: &str) -> String {
        let d = dir();
        let p = d.join(name);
        match std::fs::create_dir_all(&d).and_then(|_| std::fs::write(&p, data)) {
            Ok(()) => format!("Wrote {}.", p.display()),
            Err(e) => format!("{}: {e}", p.display()),
        }
    }

    pub fn save_png(name: &str, svg: &str) -> String {
        // Natively the SVG is written; convert it with any tool (the browser app makes PNGs).
        save(&name.replace(".png", ".svg"), svg, "image/svg+xml")
    }

    pub fn open_dialog() {}

    pub fn record(_on: bool) -> String {
        "recording the canvas needs the browser (MediaRecorder)".into()
    }
}

pub use imp::{open_dialog, record, save, save_png};

/// Reads a file dropped on the app: natively now (returns its text), in the browser in the
/// background (it arrives through [`take_import`]; returns `None`).
pub fn read_dropped(
    f: &egui::DroppedFileHandle,
    shared: &std::sync::Arc<Shared>,
) -> Option<Result<String, String>> {
    let name = f
        .path()
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "dropped file".into());
    #[cfg(not(target_arch = "wasm32"))]
    {
        let _ = (&name, shared);
        Some(f.bytes().map(|b| String::from_utf8_lossy(&b).into_owned()))
    }
    #[cfg(target_arch = "wasm32")]
    {
        let f = f.clone();
        let shared = shared.clone();
        wasm_bindgen_futures::spawn_local(async move {
            match f.bytes_async().await {
                Ok(b) => set_import(&shared, name, String::from_utf8_lossy(&b).into_owned()),
                Err(e) => set_import(&shared, name, format!("\u{0}error: {e}")),
            }
        });
        None
    }
}
