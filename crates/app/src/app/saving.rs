//! Saving the document (#18): after every edit, in the browser's `localStorage` through
//! eframe (packed, read back to catch a refused write), or, when too large for it, in
//! IndexedDB through [`crate::store`], with `localStorage` naming it once the write is
//! confirmed; and reading a drawing back from IndexedDB at start.

use super::*;

/// Where the drawing was stored before 2026-12-15 (RON of the `Document`); read if the
/// packed form is absent.
pub(super) const STORAGE_KEY: &str = "refinery.document";
/// Where the drawing is stored: [`doc::Stored`], the vertices and segments packed.
pub(super) const STORED_KEY: &str = "refinery.document.v2";
/// The encoded form eframe stores a value in (captured, so that what was stored can be read
/// back and compared).
#[derive(Default)]
struct Capture(Option<String>);

impl eframe::Storage for Capture {
    fn get_string(&self, _key: &str) -> Option<String> {
        self.0.clone()
    }
    fn set_string(&mut self, _key: &str, value: String) {
        self.0 = Some(value);
    }
    fn remove_string(&mut self, _key: &str) {
        self.0 = None;
    }
    fn flush(&mut self) {}
}

/// Saves `doc` and reads it back: a browser's storage that is full (`QuotaExceededError`)
/// keeps the previous value and only logs a warning, so the failure is found by comparing.
/// On failure the last good drawing is still stored; the error says what to do.
pub(super) fn save_checked(
    storage: &mut dyn eframe::Storage,
    doc: &Document,
    text: Option<String>,
) -> Result<(), String> {
    let text = text.ok_or("the drawing could not be encoded for saving")?;
    let len = text.len();
    storage.set_string(STORED_KEY, text.clone());
    storage.flush();
    if storage.get_string(STORED_KEY).as_deref() == Some(text.as_str()) {
        // The older, larger form is not needed any more.
        if storage.get_string(STORAGE_KEY).is_some() {
            storage.remove_string(STORAGE_KEY);
        }
        Ok(())
    } else {
        Err(format!(
            "Not saved: the drawing ({} vertices, {:.1} MB) does not fit in the browser's \
             storage. The last drawing that fit is kept for the next visit; download this \
             one as .poly to keep it.",
            doc.pslg.vertices.len(),
            len as f64 / 1e6
        ))
    }
}

/// The document in the form eframe stores it (packed, as RON text).
pub(super) fn encode(doc: &Document) -> Option<String> {
    let mut c = Capture::default();
    eframe::set_value(&mut c, STORED_KEY, &doc::Stored::pack(doc));
    c.0
}

/// The document back from [`encode`]'s text.
pub(super) fn decode(text: String) -> Option<Document> {
    let c = Capture(Some(text));
    eframe::get_value::<doc::Stored>(&c, STORED_KEY).and_then(|st| st.unpack().ok())
}

/// Does a drawing of this encoded size go to IndexedDB rather than `localStorage`?
pub(super) fn too_large_for_local(len: usize) -> bool {
    cfg!(target_arch = "wasm32") && len > crate::store::LOCAL_LIMIT
}

impl RefineryApp {
    /// Opens `doc` (an imported drawing): a drawing too large for `localStorage` is stored in
    /// IndexedDB first and shown once the write is confirmed, so a reload at any moment after
    /// it appears finds it (until then the status line says it is being saved); a smaller one
    /// is shown at once and saved before the refinement that follows runs (`save_now`).
    pub(super) fn open_document(&mut self, doc: Document, message: String) {
        if self.settings.persist && cfg!(target_arch = "wasm32") && !self.restoring {
            if let Some(text) = encode(&doc).filter(|t| too_large_for_local(t.len())) {
                self.save_count += 1;
                let id = self.save_count;
                self.pending_save = Some(id);
                self.message = Some(format!(
                    "Saving the drawing ({} vertices, {:.1} MB) before showing it…",
                    doc.pslg.vertices.len(),
                    text.len() as f64 / 1e6
                ));
                self.pending_import = Some((id, doc, message));
                let shared = self.shared.clone();
                crate::store::put(id, text, move |r| shared.store_done(r));
                return;
            }
        }
        self.load(doc);
        self.message = Some(message);
    }

    /// Saves the document now if it changed (before the refinement that follows the edit
    /// runs), so a crash or a reload never loses the drawing.
    pub(super) fn save_now(&mut self, frame: Option<&mut eframe::Frame>) {
        let mut storage = frame.and_then(|f| f.storage_mut());
        // What IndexedDB answered since the last frame.
        for r in self.shared.take_store_results() {
            use crate::store::StoreResult as R;
            match r {
                R::Saved { id, len } if self.pending_save == Some(id) => {
                    // Only now does the marker replace the last good drawing.
                    if let Some(s) = storage.as_deref_mut() {
                        s.set_string(STORED_KEY, format!("{}{len}", crate::store::MARKER));
                        s.remove_string(STORAGE_KEY);
                        s.flush();
                    }
                    self.pending_save = None;
                    self.save_error = None;
                    // An opened drawing stored before it is shown: shown now, not saved again.
                    if let Some((_, doc, message)) =
                        self.pending_import.take().filter(|p| p.0 == id)
                    {
                        self.load(doc);
                        self.message = Some(message);
                        self.dirty = false;
                    }
                }
                R::SaveFailed { id, error } if self.pending_save == Some(id) => {
                    self.pending_save = None;
                    if let Some((_, doc, message)) =
                        self.pending_import.take().filter(|p| p.0 == id)
                    {
                        self.load(doc);
                        self.message = Some(message);
                        self.dirty = false;
                    }
                    self.save_error = Some(format!(
                        "Not saved: the drawing ({} vertices) could not be stored in the \
                         browser's database ({error}). The last drawing that was saved is kept \
                         for the next visit; download this one as .poly to keep it.",
                        self.doc.pslg.vertices.len()
                    ));
                }
                R::Saved { id, .. } | R::SaveFailed { id, .. } => {
                    // Superseded by a later save; an opened drawing waiting on it is shown
                    // now and saved again (the later save may hold the drawing before it).
                    if let Some((_, doc, message)) =
                        self.pending_import.take().filter(|p| p.0 == id)
                    {
                        self.load(doc);
                        self.message = Some(message);
                    }
                }
                R::Loaded(text) => {
                    self.restoring = false;
                    match text.and_then(decode) {
                        Some(doc) => {
                            self.doc = doc;
                            self.fitted = false;
                            self.rebuild();
                        }
                        None => {
                            self.message = Some(
                                "The saved drawing could not be read back from the browser's \
                                 database."
                                    .into(),
                            )
                        }
                    }
                }
                R::LoadFailed(e) => {
                    self.restoring = false;
                    self.message = Some(format!(
                        "The saved drawing could not be read back from the browser's database: \
                         {e}"
                    ));
                }
            }
        }
        if self.restoring {
            return; // saved once the drawing is back (an edit meanwhile stays pending)
        }
        if !self.dirty || !self.settings.persist {
            self.dirty = false;
            return;
        }
        let Some(storage) = storage else {
            self.dirty = false;
            return;
        };
        match encode(&self.doc) {
            Some(text) if too_large_for_local(text.len()) => {
                self.save_count += 1;
                self.pending_save = Some(self.save_count);
                let shared = self.shared.clone();
                crate::store::put(self.save_count, text, move |r| shared.store_done(r));
            }
            text => self.save_error = save_checked(storage, &self.doc, text).err(),
        }
        self.dirty = false;
    }
}
