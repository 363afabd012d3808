//! Share and the lesson editor (#31): the Share window gives the link, the `<div
//! data-refinery>` snippet and the `<iframe>` for the current drawing and parameters, with
//! the widget's mode, panels and height chosen there and a preview of the frame as it will
//! look; the Lessons tab's editor writes a teacher's own lesson (steps, captions, what to
//! highlight) that the snippets carry ([`crate::authoring`]).

use super::*;
use crate::authoring::{LessonDraft, Look, ShareTexts};
use std::hash::{Hash, Hasher};

/// The Share window's choices and its texts (made again when what they show changes).
#[derive(Debug, Default)]
pub(super) struct ShareWindow {
    look: Look,
    with_lesson: bool,
    texts: Option<(u64, ShareTexts)>,
}

/// Where `embed.js` and `embed.html` are beside the app's page: its `<meta
/// name="refinery-embed-dir">` (`web/` in the repository, empty in `make dist`'s folder).
fn embed_dir() -> String {
    #[cfg(target_arch = "wasm32")]
    {
        let meta = web_sys::window()
            .and_then(|w| w.document())
            .and_then(|d| {
                d.query_selector("meta[name=refinery-embed-dir]")
                    .ok()
                    .flatten()
            })
            .and_then(|m| m.get_attribute("content"));
        if let Some(dir) = meta {
            return dir;
        }
    }
    "web/".into()
}

/// Shows the frame as it will look: the page's `refineryPreview(url, height)` (index.html's
/// dialog), else the frame's page in a new tab.
fn preview(url: &str, height: u32) -> Result<(), String> {
    #[cfg(target_arch = "wasm32")]
    {
        use wasm_bindgen::JsCast;
        let w = web_sys::window().ok_or("no window")?;
        let f = js_sys::Reflect::get(&w, &"refineryPreview".into())
            .ok()
            .and_then(|f| f.dyn_into::<js_sys::Function>().ok());
        return match f {
            Some(f) => f
                .call2(&w, &url.into(), &height.into())
                .map(|_| ())
                .map_err(|e| format!("{e:?}")),
            None => w
                .open_with_url_and_target(url, "_blank")
                .map(|_| ())
                .map_err(|e| format!("{e:?}")),
        };
    }
    #[allow(unreachable_code)]
    {
        let _ = height;
        Err(format!("the preview needs the browser: {url}"))
    }
}

fn copy_row(ui: &mut egui::Ui, widgets: &mut Widgets, label: &str, text: &str, rows: usize) {
    ui.label(label);
    let mut t = text.to_string();
    ui.add(
        egui::TextEdit::multiline(&mut t)
            .desired_rows(rows)
            .desired_width(f32::INFINITY),
    );
    let b = ui.button(format!("Copy {}", label.split(':').next().unwrap_or(label)));
    put_rect(
        widgets,
        &format!("copy {}", label.split(':').next().unwrap_or(label)),
        &b,
    );
    if b.clicked() {
        ui.ctx().copy_text(text.to_string());
    }
}

impl RefineryApp {
    /// Opens Share (with the lesson being written, if it has steps).
    pub(super) fn open_share(&mut self) {
        self.share = Some(ShareWindow {
            with_lesson: !self.lessons.draft.steps.is_empty(),
            ..Default::default()
        });
    }

    /// Share's texts for the current document, look and lesson (kept while unchanged).
    fn share_texts(&mut self) -> Option<ShareTexts> {
        let w = self.share.as_mut()?;
        let lesson = w.with_lesson.then_some(&self.lessons.draft);
        let mut h = std::collections::hash_map::DefaultHasher::new();
        (self.version, self.example.as_deref(), &self.base_url).hash(&mut h);
        format!("{:?}", w.look).hash(&mut h);
        lesson.map(|l| l.to_json()).hash(&mut h);
        let key = h.finish();
        if w.texts.as_ref().is_none_or(|(k, _)| *k != key) {
            let t = crate::authoring::share(
                &self.doc,
                self.example.as_deref(),
                &self.base_url,
                &embed_dir(),
                &w.look,
                lesson,
            );
            w.texts = Some((key, t));
        }
        w.texts.as_ref().map(|(_, t)| t.clone())
    }

    /// What Share shows now (for the state export), if it is open.
    pub(super) fn share_snapshot(&self) -> Option<ShareTexts> {
        self.share
            .as_ref()
            .and_then(|w| w.texts.as_ref().map(|(_, t)| t.clone()))
    }

    pub(super) fn share_window(&mut self, ui: &mut egui::Ui) {
        let Some(texts) = self.share_texts() else {
            return;
        };
        let mut open = true;
        let steps = self.lessons.draft.steps.len();
        let mut look_preview = None;
        let (widgets, share) = (&mut self.widgets, &mut self.share);
        let Some(w) = share.as_mut() else { return };
        egui::Window::new("Share")
            .open(&mut open)
            .default_width(560.0)
            .vscroll(true)
            .show(ui.ctx(), |ui| {
                ui.horizontal_wrapped(|ui| {
                    ui.label("The widget:");
                    for mode in ["lesson", "exercise", "full"] {
                        let r = ui.selectable_value(&mut w.look.mode, mode, mode);
                        put_rect(widgets, &format!("share mode {mode}"), &r);
                    }
                });
                if w.look.mode == "lesson" {
                    ui.horizontal_wrapped(|ui| {
                        ui.label("Panels beside the canvas:");
                        for (on, name) in [
                            (&mut w.look.params, "parameters"),
                            (&mut w.look.log, "log"),
                            (&mut w.look.stats, "statistics"),
                        ] {
                            let r = ui.checkbox(on, name);
                            put_rect(widgets, &format!("share panel {name}"), &r);
                        }
                    });
                }
                ui.horizontal(|ui| {
                    ui.label("Height:");
                    let r = ui.add(egui::Slider::new(&mut w.look.height, 200..=1200).suffix(" px"));
                    put_rect(widgets, "share height", &r);
                });
                if steps > 0 {
                    let r = ui.checkbox(
                        &mut w.with_lesson,
                        format!("With your lesson ({steps} steps, from the Lessons tab)"),
                    );
                    put_rect(widgets, "share with lesson", &r);
                }
                let p = ui.button("Preview the widget as it will look");
                put_rect(widgets, "share preview", &p);
                if p.clicked() {
                    look_preview = Some((texts.frame_url.clone(), texts.frame_height));
                }
                ui.separator();
                copy_row(
                    ui,
                    widgets,
                    "link: the app with this drawing and these settings",
                    &texts.link,
                    2,
                );
                copy_row(
                    ui,
                    widgets,
                    "snippet: for a page that can load a script (same site as this copy)",
                    &texts.snippet,
                    4,
                );
                copy_row(
                    ui,
                    widgets,
                    "iframe: for a learning platform that takes only iframes",
                    &texts.iframe,
                    3,
                );
            });
        if let Some((url, h)) = look_preview {
            if let Err(e) = preview(&url, h) {
                self.message = Some(e);
            }
        }
        if !open {
            self.share = None;
        }
    }

    /// The Lessons tab's editor of a teacher's own lesson.
    pub(super) fn lesson_editor(&mut self, ui: &mut egui::Ui) {
        ui.heading("Your lesson");
        ui.label(
            RichText::new(
                "Steps of this drawing with your captions (plain text; $…$ is kept for the \
                 page's maths), each with the view's overlays and shading as its highlight. \
                 Share puts them in the snippet and the iframe.",
            )
            .small(),
        );
        let pos = self.player.timeline.as_ref().map_or(0, |t| t.position());
        let r = ui.add(
            egui::TextEdit::singleline(&mut self.lessons.draft.title)
                .hint_text("Title")
                .desired_width(f32::INFINITY),
        );
        put_rect(&mut self.widgets, "lesson title", &r);
        let add = ui.button(format!("Add this step ({pos})"));
        put_rect(&mut self.widgets, "lesson add step", &add);
        if add.clicked() {
            self.lessons.draft.put(pos, self.overlays, self.shading);
        }
        let mut remove = None;
        let mut go = None;
        for (i, st) in self.lessons.draft.steps.iter_mut().enumerate() {
            ui.horizontal(|ui| {
                ui.label(RichText::new(format!("Step {}", st.step)).strong());
                if ui.small_button("Go").clicked() {
                    go = Some(st.step);
                }
                if ui.small_button("Remove").clicked() {
                    remove = Some(i);
                }
            });
            let r = ui.add(
                egui::TextEdit::multiline(&mut st.caption)
                    .hint_text("Caption")
                    .desired_rows(2)
                    .desired_width(f32::INFINITY),
            );
            put_rect(&mut self.widgets, &format!("lesson caption {i}"), &r);
        }
        if let Some(i) = remove {
            self.lessons.draft.steps.remove(i);
        }
        if let Some(s) = go {
            self.player.seek(s);
        }
        if !self.lessons.draft.steps.is_empty() {
            let s = ui.button("Share this lesson…");
            put_rect(&mut self.widgets, "lesson share", &s);
            if s.clicked() {
                self.open_share();
            }
        }
    }
}

/// The lesson being written (kept with the Lessons tab's state).
pub(super) type Draft = LessonDraft;

/// Where the full app keeps the lesson being written (beside the drawing).
pub(super) const LESSON_KEY: &str = "refinery.lesson";

impl RefineryApp {
    /// Saves the lesson being written when it changed (the full app: a reload keeps it).
    pub(super) fn save_lesson(&mut self, frame: &mut eframe::Frame) {
        if !self.settings.persist || self.lessons.saved.as_ref() == Some(&self.lessons.draft) {
            return;
        }
        if let Some(s) = frame.storage_mut() {
            eframe::set_value(s, LESSON_KEY, &self.lessons.draft);
            s.flush();
            self.lessons.saved = Some(self.lessons.draft.clone());
        }
    }
}
