//! Authoring course material in the app (#31): a teacher's own lesson (steps with captions and
//! what to highlight, written in the Lessons tab) and *Share*'s three forms of the current
//! drawing, parameters and lesson — the link to the app, the `<div data-refinery>` snippet
//! for a page that can load `embed.js`, and the `<iframe>` of `embed.html` for a learning
//! platform that takes only iframes — with the widget's look (mode, panels, height) chosen
//! in the Share window.
//!
//! The lesson's JSON is the one `embed.js` plays (`data-lesson-json`, or a `.json` file named
//! by `data-lesson-src`): `{"title", "options", "steps": [{"step", "caption", "highlight":
//! {"overlays", "shading"}}]}`. Captions are plain text; `$…$` stays as typed, for the
//! page's own maths renderer.

use crate::canvas::{Overlays, Shading};
use crate::doc::Document;
use crate::embed::{encode, options_for};
use serde_json::json;

/// One step of a teacher's lesson.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DraftStep {
    pub step: u64,
    pub caption: String,
    pub overlays: Overlays,
    pub shading: Shading,
}

/// A teacher's lesson, as written in the Lessons tab (kept in the browser with the drawing).
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(default)]
pub struct LessonDraft {
    pub title: String,
    pub steps: Vec<DraftStep>,
}

fn overlay_names(o: &Overlays) -> String {
    let names = o.names();
    if names.is_empty() {
        "none".into()
    } else {
        names.join(",")
    }
}

fn shading_name(s: Shading) -> &'static str {
    match s {
        Shading::Plain => "plain",
        Shading::Quality => "quality",
        Shading::Lfs => "lfs",
        Shading::Density => "density",
        Shading::Size => "size",
    }
}

impl LessonDraft {
    /// Adds (or replaces) the step `step` with the view's highlight; steps stay in order.
    pub fn put(&mut self, step: u64, overlays: Overlays, shading: Shading) -> usize {
        let overlays = Overlays {
            grid: false,
            ..overlays
        };
        match self.steps.binary_search_by_key(&step, |s| s.step) {
            Ok(i) => {
                self.steps[i].overlays = overlays;
                self.steps[i].shading = shading;
                i
            }
            Err(i) => {
                self.steps.insert(
                    i,
                    DraftStep {
                        step,
                        caption: String::new(),
                        overlays,
                        shading,
                    },
                );
                i
            }
        }
    }

    /// The lesson as `embed.js` reads it (without `options`: the snippet's attributes give
    /// the drawing and the parameters).
    pub fn to_json(&self) -> String {
        let plain = self
            .steps
            .iter()
            .all(|s| s.overlays == Overlays::default() && s.shading == Shading::Plain);
        let steps: Vec<serde_json::Value> = self
            .steps
            .iter()
            .map(|s| {
                let mut v = json!({"step": s.step, "caption": s.caption});
                if !plain {
                    v["highlight"] = json!({
                        "overlays": overlay_names(&s.overlays),
                        "shading": shading_name(s.shading),
                    });
                }
                v
            })
            .collect();
        let mut l = json!({ "steps": steps });
        if !self.title.trim().is_empty() {
            l["title"] = json!(self.title.trim());
        }
        l.to_string()
    }
}

/// How the shared widget looks.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Look {
    /// `full`, `lesson` or `exercise`.
    pub mode: &'static str,
    /// With `lesson`: the parameters, the log, the statistics beside the canvas.
    pub params: bool,
    pub log: bool,
    pub stats: bool,
    /// CSS pixels of the canvas.
    pub height: u32,
}

impl Default for Look {
    fn default() -> Self {
        Look {
            mode: "lesson",
            params: false,
            log: false,
            stats: false,
            height: 400,
        }
    }
}

/// Pixels a lesson's caption bar adds under the canvas, about (for the iframe's height).
const CAPTION_BAR: u32 = 90;

/// Share's texts.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize)]
pub struct ShareTexts {
    /// The app with this drawing and these parameters.
    pub link: String,
    /// `<script src=…embed.js>` and the `<div data-refinery …>`.
    pub snippet: String,
    /// The `<iframe src=…embed.html#…>`.
    pub iframe: String,
    /// The address of the iframe's page (the preview shows it).
    pub frame_url: String,
    pub frame_height: u32,
}

fn attr(v: &str) -> String {
    v.replace('&', "&amp;")
        .replace('"', "&quot;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('\n', "&#10;")
}

/// The directory of `url` (the page's address without its file, query and fragment).
fn dir_of(url: &str) -> String {
    let u = url.split(['#', '?']).next().unwrap_or(url);
    match u.rfind('/') {
        Some(i) => u[..=i].to_string(),
        None => String::new(),
    }
}

/// The three forms of `doc` with `look` and `lesson`. `page_url` is the app's address;
/// `embed_dir` where `embed.js` and `embed.html` are beside it (`web/` in the repository,
/// `` in `make dist`'s folder).
pub fn share(
    doc: &Document,
    example: Option<&str>,
    page_url: &str,
    embed_dir: &str,
    look: &Look,
    lesson: Option<&LessonDraft>,
) -> ShareTexts {
    let opts = options_for(doc, example);
    let fragment = |o: &[(String, String)]| -> String {
        o.iter()
            .map(|(k, v)| format!("{k}={}", encode(v)))
            .collect::<Vec<_>>()
            .join("&")
    };
    let base = page_url.split('#').next().unwrap_or(page_url);
    let link = format!("{base}#{}", fragment(&opts));
    let mut widget = opts.clone();
    widget.push(("mode".into(), look.mode.into()));
    let panels: Vec<&str> = [
        ("params", look.params),
        ("log", look.log),
        ("stats", look.stats),
    ]
    .iter()
    .filter(|(_, on)| *on)
    .map(|(n, _)| *n)
    .collect();
    if look.mode == "lesson" && !panels.is_empty() {
        widget.push(("panels".into(), panels.join(",")));
    }
    widget.push(("height".into(), look.height.to_string()));
    let lesson = lesson.filter(|l| !l.steps.is_empty());
    if let Some(l) = lesson {
        widget.push(("lesson-json".into(), l.to_json()));
    }
    let at = format!("{}{embed_dir}", dir_of(page_url));
    let attrs: Vec<String> = widget
        .iter()
        .map(|(k, v)| format!("data-{k}=\"{}\"", attr(v)))
        .collect();
    let snippet = format!(
        "<script src=\"{at}embed.js\" defer></script>\n<div data-refinery {}></div>",
        attrs.join(" ")
    );
    let frame_url = format!("{at}embed.html#{}", fragment(&widget));
    let frame_height = look.height + if lesson.is_some() { CAPTION_BAR } else { 0 };
    let iframe = format!(
        "<iframe src=\"{}\" width=\"100%\" height=\"{frame_height}\" style=\"border:0;max-width:100%\" \
         title=\"Refinery: Delaunay refinement, step by step\" loading=\"lazy\"></iframe>",
        attr(&frame_url)
    );
    ShareTexts {
        link,
        snippet,
        iframe,
        frame_url,
        frame_height,
    }
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn a_lesson_keeps_its_steps_in_order_and_its_highlights() {
        let mut l = LessonDraft::default();
        l.put(5, Overlays::default(), Shading::Plain);
        l.put(
            2,
            Overlays {
                radii: true,
                grid: true,
                ..Default::default()
            },
            Shading::Quality,
        );
        l.steps[0].caption = "Two: $r \\ge \\sqrt 2$".into();
        l.steps[1].caption = "Five".into();
        assert_eq!(l.put(5, Overlays::default(), Shading::Lfs), 1, "replaced");
        let v: serde_json::Value = serde_json::from_str(&l.to_json()).expect("json");
        let steps = v["steps"].as_array().expect("steps");
        assert_eq!(steps.len(), 2);
        assert_eq!(steps[0]["step"], 2);
        assert_eq!(steps[0]["caption"], "Two: $r \\ge \\sqrt 2$");
        assert_eq!(
            steps[0]["highlight"]["overlays"], "radii",
            "the grid is no highlight"
        );
        assert_eq!(steps[0]["highlight"]["shading"], "quality");
        assert_eq!(steps[1]["highlight"]["shading"], "lfs");
        assert!(v.get("title").is_none());
    }

    #[test]
    fn share_gives_the_link_the_snippet_and_the_iframe() {
        let doc = Document::default();
        let mut l = LessonDraft {
            title: "Mine".into(),
            ..Default::default()
        };
        l.put(3, Overlays::default(), Shading::Plain);
        l.steps[0].caption = "a \"quoted\" <b> & more".into();
        let look = Look {
            log: true,
            height: 360,
            ..Default::default()
        };
        let t = share(
            &doc,
            Some("Narrow slot"),
            "https://c.example/course/refinery/index.html#x=1",
            "web/",
            &look,
            Some(&l),
        );
        assert_eq!(
            t.link,
            format!(
                "https://c.example/course/refinery/index.html#example=narrow-slot&{}",
                t.link.split_once("narrow-slot&").expect("more").1
            )
        );
        assert!(t
            .snippet
            .starts_with("<script src=\"https://c.example/course/refinery/web/embed.js\" defer>"));
        assert!(t.snippet.contains("data-mode=\"lesson\""));
        assert!(t.snippet.contains("data-panels=\"log\""));
        assert!(t.snippet.contains("data-height=\"360\""));
        assert!(
            t.snippet.contains(
                "&quot;caption&quot;:&quot;a \\&quot;quoted\\&quot; &lt;b&gt; &amp; more&quot;"
            ),
            "{}",
            t.snippet
        );
        assert!(!t.snippet.contains("<b>"), "nothing of a caption is markup");
        assert!(t
            .frame_url
            .starts_with("https://c.example/course/refinery/web/embed.html#example=narrow-slot&"));
        assert!(t
            .frame_url
            .contains("&mode=lesson&panels=log&height=360&lesson-json=%7B"));
        assert_eq!(t.frame_height, 360 + CAPTION_BAR);
        assert!(t.iframe.contains("height=\"450\""));
        // In make dist's folder the widget's files are beside the app.
        let d = share(
            &doc,
            None,
            "http://h/x/index.html",
            "",
            &Look::default(),
            None,
        );
        assert!(d.snippet.starts_with("<script src=\"http://h/x/embed.js\""));
        assert!(d.frame_url.starts_with("http://h/x/embed.html#poly="));
        assert!(!d.snippet.contains("lesson-json"));
    }

    #[test]
    fn share_round_trips() {
        let doc = Document::default();
        let t = share(
            &doc,
            None,
            "http://x/index.html#old",
            "web/",
            &Look::default(),
            None,
        );
        let (link, snippet) = (t.link, t.snippet);
        assert!(link.starts_with("http://x/index.html#poly="));
        assert!(snippet.contains("data-refinery") && snippet.contains("data-poly="));
        // Parse the fragment back.
        let frag = link.split('#').nth(1).expect("fragment");
        let mut map = serde_json::Map::new();
        for kv in frag.split('&') {
            let (k, v) = kv.split_once('=').expect("k=v");
            let mut bytes = Vec::new();
            let b = v.as_bytes();
            let mut i = 0;
            while i < b.len() {
                if b[i] == b'%' {
                    bytes.push(u8::from_str_radix(&v[i + 1..i + 3], 16).expect("hex"));
                    i += 3;
                } else {
                    bytes.push(b[i]);
                    i += 1;
                }
            }
            map.insert(k.into(), String::from_utf8(bytes).expect("utf8").into());
        }
        let c = crate::embed::EmbedConfig::from_json(&serde_json::Value::Object(map).to_string())
            .expect("ok");
        let s = c
            .settings(&refinery_engine::Params::default())
            .expect("valid");
        let g = s.pslg.expect("pslg");
        // Markers come back as explicit zeros; the geometry is the same.
        assert_eq!(
            (&g.vertices, &g.segments, &g.holes),
            (&doc.pslg.vertices, &doc.pslg.segments, &doc.pslg.holes)
        );
        assert_eq!(s.params, doc.params);
    }
}
