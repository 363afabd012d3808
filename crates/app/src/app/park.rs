//! Parking (#31): a widget far off screen gives its WebGL context and its memory back to the
//! page (`embed.js` destroys its runner), and comes back exactly where it was. What it needs
//! for that is a [`Resume`] record — the document, the step, the view, whether it was
//! playing, the exercise's score — read just before it is parked and handed to the app that
//! starts next on the same element; the picture shown meanwhile is its last frame, read
//! from the framebuffer by a paint callback on the topmost layer ([`crate::canvas::frame_picture`]).

use super::*;
use serde::{Deserialize, Serialize};

/// Where a widget was when it was parked.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Resume {
    /// The document (packed, as the app saves it): the options' own, or what the reader or
    /// the page's script (`setPslg`, `setParams`) made of it.
    pub doc: Option<String>,
    pub step: u64,
    /// The view: world point at the canvas's centre and pixels per unit.
    pub view: Option<[f64; 3]>,
    pub playing: bool,
    /// What the canvas showed besides the mesh.
    pub overlays: Option<crate::canvas::Overlays>,
    pub shading: Option<Shading>,
    /// An exercise's score, and whether a question was waiting (it is asked again).
    pub exercise: Option<crate::exercise::Score>,
    pub asking: bool,
}

impl RefineryApp {
    /// Where this widget is, for [`Self::resume`] on the app that replaces it.
    pub fn park_state(&self) -> Resume {
        Resume {
            doc: encode(&self.doc),
            ..self.park_state_without_doc()
        }
    }

    fn park_state_without_doc(&self) -> Resume {
        Resume {
            doc: None,
            step: self.player.timeline.as_ref().map_or(0, |t| t.position()),
            view: self.fitted.then_some([
                self.view.center[0],
                self.view.center[1],
                self.view.scale,
            ]),
            playing: self.player.is_playing(),
            overlays: Some(self.overlays),
            shading: Some(self.shading),
            exercise: self.player.exercise.as_ref().map(|x| x.score()),
            asking: self
                .player
                .exercise
                .as_ref()
                .is_some_and(|x| x.awaiting.is_some()),
        }
    }

    /// Takes up where a parked widget was: its document, its exercise's score, its step
    /// (reached without asking again what was asked), its view and its play.
    pub fn resume(&mut self, r: Resume) {
        if let Some(doc) = r.doc.and_then(saving::decode) {
            if doc != self.doc {
                self.doc = doc;
                self.rebuild();
            }
        }
        if let (Some(x), Some(s)) = (&mut self.player.exercise, &r.exercise) {
            x.restore(s);
        }
        let exercise = self.player.exercise.take();
        self.player.seek(r.step);
        self.player.exercise = exercise;
        self.resume_view = r.view.map(|[x, y, scale]| View {
            center: [x, y],
            scale,
        });
        self.player.play(r.playing);
        if let Some(o) = r.overlays {
            self.overlays = o;
        }
        if let Some(s) = r.shading {
            self.shading = s;
        }
        if r.asking {
            // The question that was waiting: the gate asks it again before the step.
            self.player.step(1);
        }
    }

    /// Keeps where the widget is in its shared state, on every frame (the document only when
    /// it changed): read by the page when it parks the widget, or when its context was lost
    /// and its runner can no longer be asked.
    pub(super) fn publish_resume(&mut self) {
        if let Ok(mut g) = self.shared.resume_doc.lock() {
            if g.1.is_none() || g.0 != self.version {
                *g = (self.version, encode(&self.doc));
            }
        }
        let r = self.park_state_without_doc();
        if let (Ok(json), Ok(mut g)) = (serde_json::to_string(&r), self.shared.resume_rest.lock()) {
            *g = json;
        }
    }

    /// Reads the frame back for the page, when it asked (the picture of a widget it parks).
    pub(super) fn picture_if_asked(&mut self, ctx: &egui::Context) {
        if !self.has_gl
            || !self
                .shared
                .picture_wanted
                .swap(false, std::sync::atomic::Ordering::Relaxed)
        {
            return;
        }
        let shared = self.shared.clone();
        let layer = egui::LayerId::new(egui::Order::Debug, egui::Id::unique("refinery.picture"));
        ctx.layer_painter(layer)
            .add(crate::canvas::frame_picture(ctx.content_rect(), move |p| {
                if let Ok(mut g) = shared.picture.lock() {
                    *g = Some(p);
                }
            }));
    }
}

/// The document a widget shows, without running it: its resume record's, else its options'
/// (for the calls a parked or waiting widget answers on its own, `animationSvg`).
pub fn document_of(options_json: &str, resume_json: Option<&str>) -> Result<Document, String> {
    if let Some(doc) = resume_json
        .and_then(|j| serde_json::from_str::<Resume>(j).ok())
        .and_then(|r| r.doc)
        .and_then(saving::decode)
    {
        return Ok(doc);
    }
    let base = Document::default();
    let s = EmbedConfig::from_json(options_json)?.settings(&base.params)?;
    Ok(Document {
        pslg: s.pslg.unwrap_or(base.pslg),
        params: s.params,
    })
}

/// Where the widget was at its last frame, from what [`RefineryApp::publish_resume`] kept.
pub fn latest_resume(shared: &Shared) -> Option<String> {
    let rest = shared.resume_rest.lock().ok()?.clone();
    let mut r: Resume = serde_json::from_str(&rest).ok()?;
    r.doc = shared.resume_doc.lock().ok()?.1.clone();
    serde_json::to_string(&r).ok()
}

/// The resume record the page left for this handle, if any (a record it cannot read is
/// ignored: the widget starts as its options say).
pub(super) fn take_resume(shared: &Shared) -> Option<Resume> {
    let text = shared.resume.lock().ok()?.take()?;
    serde_json::from_str(&text).ok()
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn a_parked_widget_resumes_its_document_step_view_and_play() {
        let mut a = RefineryApp::with_document(Document::default());
        a.doc.params.min_angle = 28.0;
        a.rebuild();
        a.player.step(7);
        a.fitted = true;
        a.view = View {
            center: [0.25, 0.75],
            scale: 333.0,
        };
        a.overlays.radii = true;
        a.shading = Shading::Quality;
        let r = a.park_state();
        let json = serde_json::to_string(&r).expect("json");
        let r: Resume = serde_json::from_str(&json).expect("back");
        assert_eq!(r.step, 7);
        // A fresh app with the options' document takes up where the first was.
        let mut b = RefineryApp::with_document(Document::default());
        b.resume(r);
        assert_eq!(b.doc, a.doc, "the document (its parameters changed)");
        assert_eq!(
            b.player.timeline.as_ref().map(|t| t.position()).ok(),
            Some(7)
        );
        assert_eq!(
            b.resume_view.map(|v| (v.center, v.scale)),
            Some(([0.25, 0.75], 333.0))
        );
        assert!(b.overlays.radii && b.shading == Shading::Quality);
        // A record the page garbled is ignored.
        let s = Shared::default();
        *s.resume.lock().expect("lock") = Some("{not json".into());
        assert!(take_resume(&s).is_none());
    }
}
