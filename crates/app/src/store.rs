//! Drawings too large for the browser's local storage, kept in IndexedDB (#18).
//!
//! eframe persists through `localStorage`, whose quota (about 5 MB) a drawing of some 1.5e5
//! vertices exceeds even packed (about 32 characters a vertex). Such a drawing is written to IndexedDB (through the page's
//! `window.refineryStore`, see `index.html`) and `localStorage` then holds only a marker
//! naming it. The write is asynchronous: its result goes to the `done` callback (the app
//! queues it in its shared state and reads it at its next frame). The marker replaces the previous drawing only after
//! IndexedDB has confirmed the write, so a failed save never erases the last good one.

/// Above this many characters (the packed, encoded drawing) the drawing goes to IndexedDB.
pub const LOCAL_LIMIT: usize = 3_500_000;

/// What `localStorage` holds for a drawing kept in IndexedDB: this prefix and its length.
pub const MARKER: &str = "indexeddb:";

/// The IndexedDB key of the drawing.
pub const KEY: &str = "document";

/// The outcome of an asynchronous store operation.
#[derive(Clone, Debug, PartialEq)]
pub enum StoreResult {
    /// The drawing of save number `id` (`len` characters) is in IndexedDB.
    Saved {
        id: u64,
        len: usize,
    },
    /// Writing save number `id` failed.
    SaveFailed {
        id: u64,
        error: String,
    },
    /// The drawing read back at start (`None`: there was none).
    Loaded(Option<String>),
    LoadFailed(String),
}

#[cfg(target_arch = "wasm32")]
mod web {
    use super::*;
    use wasm_bindgen::prelude::*;
    use wasm_bindgen_futures::JsFuture;

    #[wasm_bindgen]
    extern "C" {
        #[wasm_bindgen(catch, js_namespace = ["window", "refineryStore"], js_name = put)]
        fn store_put(key: &str, text: &str) -> Result<js_sys::Promise, JsValue>;
        #[wasm_bindgen(catch, js_namespace = ["window", "refineryStore"], js_name = get)]
        fn store_get(key: &str) -> Result<js_sys::Promise, JsValue>;
    }

    fn describe(e: JsValue) -> String {
        e.as_string()
            .or_else(|| {
                js_sys::Reflect::get(&e, &"message".into())
                    .ok()
                    .and_then(|m| m.as_string())
            })
            .unwrap_or_else(|| format!("{e:?}"))
    }

    pub fn put(id: u64, text: String, done: impl FnOnce(StoreResult) + 'static) {
        let len = text.len();
        match store_put(KEY, &text) {
            Ok(p) => wasm_bindgen_futures::spawn_local(async move {
                done(match JsFuture::from(p).await {
                    Ok(_) => StoreResult::Saved { id, len },
                    Err(e) => StoreResult::SaveFailed {
                        id,
                        error: describe(e),
                    },
                });
            }),
            Err(e) => done(StoreResult::SaveFailed {
                id,
                error: format!("the page offers no database ({})", describe(e)),
            }),
        }
    }

    pub fn get(done: impl FnOnce(StoreResult) + 'static) {
        match store_get(KEY) {
            Ok(p) => wasm_bindgen_futures::spawn_local(async move {
                done(match JsFuture::from(p).await {
                    Ok(v) if v.is_null() || v.is_undefined() => StoreResult::Loaded(None),
                    Ok(v) => match v.as_string() {
                        Some(s) => StoreResult::Loaded(Some(s)),
                        None => StoreResult::LoadFailed("the stored drawing is not text".into()),
                    },
                    Err(e) => StoreResult::LoadFailed(describe(e)),
                });
            }),
            Err(e) => done(StoreResult::LoadFailed(format!(
                "the page offers no database ({})",
                describe(e)
            ))),
        }
    }
}

/// Writes `text` (save number `id`) to IndexedDB; `done` gets the result later.
pub fn put(id: u64, text: String, done: impl FnOnce(StoreResult) + 'static) {
    #[cfg(target_arch = "wasm32")]
    web::put(id, text, done);
    #[cfg(not(target_arch = "wasm32"))]
    {
        let _ = text;
        done(StoreResult::SaveFailed {
            id,
            error: "no IndexedDB outside the browser".into(),
        });
    }
}

/// Reads the drawing back from IndexedDB; `done` gets the result later.
pub fn get(done: impl FnOnce(StoreResult) + 'static) {
    #[cfg(target_arch = "wasm32")]
    web::get(done);
    #[cfg(not(target_arch = "wasm32"))]
    done(StoreResult::LoadFailed(
        "no IndexedDB outside the browser".into(),
    ));
}
