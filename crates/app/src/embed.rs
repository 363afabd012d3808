//! Widgets embedded in course pages and links to the app: the options (from `data-*`
//! attributes, the URL's `#...`, or the JavaScript API), validated and bounded, since they
//! come from pages and links nobody vetted.

use crate::doc::Document;
use refinery_engine::Params;
use serde::{Deserialize, Serialize};

/// Largest inline `.poly` text accepted (bytes).
pub const MAX_POLY_BYTES: usize = 1 << 20;
/// Most input vertices accepted from an embed or a link.
pub const MAX_VERTICES: usize = 100_000;
/// Most Steiner vertices an embed may ask for.
pub const MAX_BUDGET: usize = 2_000_000;
/// Latest first step an embed may ask for.
pub const MAX_STEP: u64 = 10_000_000;

/// The options of one widget (every field optional; strings as attributes give them).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(default, deny_unknown_fields)]
pub struct EmbedConfig {
    /// Inline `.poly` text.
    pub poly: Option<String>,
    /// An example's name (see [`crate::gallery::examples`]).
    pub example: Option<String>,
    /// A lesson's name (see [`crate::lessons::lessons`]): its PSLG, settings and first step.
    pub lesson: Option<String>,
    pub angle: Option<String>,
    pub area: Option<String>,
    /// `circles`, `lenses` or `chew`.
    pub encroachment: Option<String>,
    /// `on`/`true`, or condition letters (`ACE`, `ABCDEF+edge`); `off` for none.
    pub terminator: Option<String>,
    pub shells: Option<String>,
    /// `fifo`, `heap` or `buckets`.
    pub queue: Option<String>,
    /// `segfree` or `radius`.
    pub interior: Option<String>,
    pub range_restricted: Option<String>,
    pub offcenter: Option<String>,
    pub corner_lop: Option<String>,
    pub mpw: Option<String>,
    pub local_shells: Option<String>,
    pub presplit: Option<String>,
    pub wide_apices: Option<String>,
    pub coarsen: Option<String>,
    /// `off`, `boundary` or `segments` (Triangle's `-Y`, `-YY`).
    pub no_steiner: Option<String>,
    pub convex_hull: Option<String>,
    pub budget: Option<String>,
    /// A size field: an expression in `x` and `y` (`0.02 + 0.1*hypot(x-1, y)`).
    pub size: Option<String>,
    pub size_floor: Option<String>,
    /// `auto` (holes by nesting) or `given`.
    pub holes: Option<String>,
    /// The first step shown.
    pub step: Option<String>,
    pub autoplay: Option<String>,
    /// Steps per second when playing.
    pub speed: Option<String>,
    /// `full` (the whole app), `lesson` (canvas and step controls) or `exercise` (a lesson
    /// that asks the student to predict the next event; see [`crate::exercise`]).
    pub mode: Option<String>,
    /// Exercise mode: the kinds of question, comma-separated (`next-point`, `encroached`,
    /// `accept-or-reject`), or `all` (the default).
    pub exercise: Option<String>,
    /// Exercise mode: at most this many questions.
    pub questions: Option<String>,
    /// Panels shown besides the canvas, comma-separated: `params`, `log`, `stats`, `tools`.
    pub panels: Option<String>,
    pub editable: Option<String>,
    /// Save the drawing in the browser (the full app: yes; embeds: no).
    pub persist: Option<String>,
    /// Height in CSS pixels (the loader applies it).
    pub height: Option<String>,
    /// Draw the mesh on the GPU: `auto` (from 100,000 triangles), `on`, `off`.
    pub gpu: Option<String>,
    /// What the canvas shows besides the mesh from the start (as a lesson step's highlight):
    /// the shading (`plain`, `quality`, `lfs`, `density`, `size`) and the overlays
    /// (`radii`, `parents`, `kinds`, `rejected`, comma-separated).
    pub shading: Option<String>,
    pub overlays: Option<String>,
}

/// What the app does with validated options.
#[derive(Clone, Debug, PartialEq)]
pub struct Settings {
    /// The PSLG to show, if the options name one.
    pub pslg: Option<refinery_engine::Pslg>,
    /// The parameters (the base ones with the options applied).
    pub params: Params,
    pub step: u64,
    pub autoplay: bool,
    pub speed: f64,
    pub lesson: bool,
    pub show_params: bool,
    pub show_side: bool,
    pub show_tools: bool,
    pub editable: bool,
    pub persist: bool,
    /// Exercise mode: the kinds of question and their cap.
    pub exercise: Option<(Vec<crate::exercise::Kind>, Option<u32>)>,
    /// Where the mesh is drawn (see [`crate::canvas::GpuMode`]).
    pub gpu: crate::canvas::GpuMode,
    /// The side panel's tab to open on (the first of `log`, `stats`, `legend`, `debugger`
    /// in `panels`).
    pub side_tab: Option<&'static str>,
    /// The canvas's shading and overlays from the start (`shading`, `overlays`).
    pub view: Option<crate::canvas::ViewSpec>,
}

impl Default for Settings {
    fn default() -> Self {
        Settings {
            pslg: None,
            params: Params::default(),
            step: 0,
            autoplay: false,
            speed: 20.0,
            lesson: false,
            show_params: true,
            show_side: true,
            show_tools: true,
            editable: true,
            persist: true,
            exercise: None,
            gpu: crate::canvas::GpuMode::Auto,
            side_tab: None,
            view: None,
        }
    }
}

use refinery_engine::refine::params::number;

/// An optional boolean attribute (absent: `default`), in the parameters' text form.
fn flag(name: &str, v: &Option<String>, default: bool) -> Result<bool, String> {
    v.as_deref().map_or(Ok(default), |x| {
        refinery_engine::refine::params::flag(name, x)
    })
}

impl EmbedConfig {
    /// Parses options from JSON (an object of strings; numbers and booleans are accepted).
    pub fn from_json(text: &str) -> Result<EmbedConfig, String> {
        if text.len() > MAX_POLY_BYTES + 64 * 1024 {
            return Err("options too large".into());
        }
        let v: serde_json::Value =
            serde_json::from_str(text).map_err(|e| format!("options: {e}"))?;
        let serde_json::Value::Object(map) = v else {
            return Err("options: expected an object".into());
        };
        // Attributes arrive as strings; the JS API may pass numbers and booleans.
        let mut strings = serde_json::Map::new();
        for (k, v) in map {
            let key = k.replace('-', "_");
            let s = match v {
                serde_json::Value::String(s) => s,
                serde_json::Value::Null => continue,
                other => other.to_string(),
            };
            strings.insert(key, serde_json::Value::String(s));
        }
        serde_json::from_value(serde_json::Value::Object(strings))
            .map_err(|e| format!("options: {e}"))
    }

    /// Validates the options against `base` parameters and builds the settings.
    pub fn settings(&self, base: &Params) -> Result<Settings, String> {
        let mut s = Settings::default();
        let mut params = base.clone();
        let mut pslg = None;
        if let Some(name) = &self.lesson {
            let l = crate::lessons::find(name).ok_or_else(|| {
                let names: Vec<String> = crate::lessons::lessons()
                    .iter()
                    .map(|l| slug(l.name))
                    .collect();
                format!("lesson=\"{name}\": unknown (one of {})", names.join(", "))
            })?;
            let doc = l.document().ok_or("lesson: its example is missing")?;
            let (start, _) = l.range().ok_or("lesson: no step range")?;
            params = Params {
                max_steiner: base.max_steiner,
                ..doc.params
            };
            pslg = Some(doc.pslg);
            s.step = start;
        }
        if let Some(text) = &self.poly {
            if text.len() > MAX_POLY_BYTES {
                return Err(format!(
                    "poly: {} bytes, at most {MAX_POLY_BYTES}",
                    text.len()
                ));
            }
            let f =
                refinery_engine::poly::parse_poly(text, None).map_err(|e| format!("poly: {e}"))?;
            if f.pslg.vertices.len() > MAX_VERTICES {
                return Err(format!(
                    "poly: {} vertices, at most {MAX_VERTICES}",
                    f.pslg.vertices.len()
                ));
            }
            pslg = Some(f.pslg);
            // No absolute area bound for an input in units of its own (`area` sets one).
            params.max_area = None;
        } else if let Some(name) = &self.example {
            let ex = crate::gallery::examples();
            let found = ex
                .into_iter()
                .find(|e| e.name.eq_ignore_ascii_case(name.trim()) || slug(e.name) == slug(name));
            match found {
                Some(e) => {
                    params = Params {
                        max_steiner: base.max_steiner,
                        ..e.params
                    };
                    pslg = Some(e.pslg);
                }
                None => {
                    let names: Vec<String> = crate::gallery::examples()
                        .iter()
                        .map(|e| slug(e.name))
                        .collect();
                    return Err(format!(
                        "example=\"{name}\": unknown (one of {})",
                        names.join(", ")
                    ));
                }
            }
        }
        // The parameters in the engine's one vocabulary (`Params::set`).
        for (name, value) in [
            ("angle", &self.angle),
            ("area", &self.area),
            ("encroachment", &self.encroachment),
            ("terminator", &self.terminator),
            ("shells", &self.shells),
            ("range-restricted", &self.range_restricted),
            ("offcenter", &self.offcenter),
            ("corner-lop", &self.corner_lop),
            ("mpw", &self.mpw),
            ("local-shells", &self.local_shells),
            ("presplit", &self.presplit),
            ("wide-apices", &self.wide_apices),
            ("coarsen", &self.coarsen),
            ("no-steiner", &self.no_steiner),
            ("convex-hull", &self.convex_hull),
            ("queue", &self.queue),
            ("interior", &self.interior),
            ("budget", &self.budget),
            ("size", &self.size),
            ("size-floor", &self.size_floor),
            ("holes", &self.holes),
        ] {
            if let Some(v) = value {
                params.set(name, v)?;
            }
        }
        params.validate().map_err(|e| e.to_string())?;
        if self.budget.is_some() && params.max_steiner.is_none_or(|b| b > MAX_BUDGET) {
            return Err(format!("budget: at most {MAX_BUDGET}"));
        }
        params.max_steiner = Some(params.max_steiner.unwrap_or(MAX_BUDGET).min(MAX_BUDGET));
        if let Some(st) = &self.step {
            s.step = number("step", st, 0.0, MAX_STEP as f64)? as u64;
        }
        s.autoplay = flag("autoplay", &self.autoplay, false)?;
        if let Some(g) = &self.gpu {
            s.gpu = g.parse()?;
        }
        if let Some(sp) = &self.speed {
            s.speed = number("speed", sp, 0.1, 10_000.0)?;
        }
        match self.mode.as_deref().map(str::trim) {
            None | Some("full") => {}
            Some("lesson") => {
                s.lesson = true;
                s.show_params = false;
                s.show_side = false;
                s.show_tools = false;
            }
            Some("exercise") => {
                s.lesson = true;
                s.show_params = false;
                s.show_side = false;
                s.show_tools = false;
                // The kinds asked for, else the lesson's own, else all.
                let lesson_kinds = self
                    .lesson
                    .as_deref()
                    .and_then(crate::lessons::find)
                    .map(|l| l.exercise.to_vec());
                let kinds = match (&self.exercise, lesson_kinds) {
                    (Some(e), _) => crate::exercise::Kind::parse_list(e)?,
                    (None, Some(k)) if !k.is_empty() => k,
                    (None, _) => crate::exercise::Kind::ALL.to_vec(),
                };
                let max = match &self.questions {
                    Some(q) => Some(number("questions", q, 1.0, 10_000.0)? as u32),
                    None => None,
                };
                s.exercise = Some((kinds, max));
                // An exercise plays to its first question (autoplay="false" waits for Play).
                s.autoplay = flag("autoplay", &self.autoplay, true)?;
            }
            Some(x) => return Err(format!("mode=\"{x}\": full, lesson or exercise")),
        }
        if s.exercise.is_none() && (self.exercise.is_some() || self.questions.is_some()) {
            return Err("exercise, questions: only with mode=\"exercise\"".into());
        }
        if let Some(p) = &self.panels {
            let (mut params_on, mut side, mut tools) = (false, false, false);
            for part in p.split(',').map(str::trim).filter(|x| !x.is_empty()) {
                match part {
                    "params" => params_on = true,
                    tab @ ("log" | "stats" | "legend" | "debugger") => {
                        side = true;
                        s.side_tab = s.side_tab.or(Some(match tab {
                            "log" => "log",
                            "stats" => "stats",
                            "legend" => "legend",
                            _ => "debugger",
                        }));
                    }
                    "tools" => tools = true,
                    "none" => {}
                    x => {
                        return Err(format!(
                            "panels: \"{x}\" (params, log, stats, legend, debugger, tools)"
                        ))
                    }
                }
            }
            s.show_params = params_on;
            s.show_side = side;
            s.show_tools = tools;
        }
        s.editable = flag("editable", &self.editable, !s.lesson)?;
        if !s.editable {
            s.show_tools = false;
        }
        s.persist = flag("persist", &self.persist, false)?;
        if let Some(h) = &self.height {
            number("height", h.trim_end_matches("px"), 100.0, 4000.0)?;
        }
        if self.shading.is_some() || self.overlays.is_some() {
            let mut v = serde_json::Map::new();
            if let Some(x) = &self.shading {
                v.insert("shading".into(), x.clone().into());
            }
            if let Some(x) = &self.overlays {
                v.insert("overlays".into(), x.clone().into());
            }
            s.view = Some(
                crate::canvas::parse_view(&serde_json::Value::Object(v))
                    .map_err(|e| e.replacen("view.", "", 1))?,
            );
        }
        s.pslg = pslg;
        s.params = params;
        Ok(s)
    }
}

pub use crate::gallery::slug;

/// The options that reproduce `doc` (for Share): the example's name when it is one, else
/// the `.poly` inline.
pub fn options_for(doc: &Document, example: Option<&str>) -> Vec<(String, String)> {
    let p = &doc.params;
    let mut o: Vec<(String, String)> = Vec::new();
    match example {
        Some(e) => o.push(("example".into(), slug(e))),
        None => o.push((
            "poly".into(),
            refinery_engine::poly::write_poly(&doc.pslg, 1),
        )),
    }
    for (k, v) in p.pairs() {
        let v = match k {
            "budget" => p
                .max_steiner
                .unwrap_or(MAX_BUDGET)
                .min(MAX_BUDGET)
                .to_string(),
            _ => v,
        };
        o.push((k.to_string(), v));
    }
    o
}

/// Percent-encodes for a URL fragment or an attribute value.
pub fn encode(s: &str) -> String {
    let mut out = String::new();
    for b in s.bytes() {
        match b {
            b'A'..=b'Z' | b'a'..=b'z' | b'0'..=b'9' | b'-' | b'_' | b'.' | b'~' => {
                out.push(b as char)
            }
            _ => out.push_str(&format!("%{b:02X}")),
        }
    }
    out
}

#[cfg(test)]
mod test {
    use super::*;
    use refinery_engine::Encroachment;

    #[test]
    fn options_validate_and_bound() {
        let base = Params::default();
        let c = EmbedConfig::from_json(r#"{"example": "segments-at-5", "angle": "28", "encroachment": "lenses", "autoplay": true, "step": 3}"#).expect("ok");
        let s = c.settings(&base).expect("valid");
        assert!(s.pslg.is_some());
        assert_eq!(s.params.min_angle, 28.0);
        assert_eq!(s.params.encroachment, Encroachment::DiametralLens);
        assert!(s.params.terminator.is_some(), "the example's settings");
        assert!(s.autoplay);
        assert_eq!(s.step, 3);
        for bad in [
            r#"{"angle": "75"}"#,
            r#"{"angle": "abc"}"#,
            r#"{"encroachment": "squares"}"#,
            r#"{"example": "nope"}"#,
            r#"{"budget": "1e12"}"#,
            r#"{"speed": "-1"}"#,
            r#"{"mode": "kiosk"}"#,
            r#"{"height": "5"}"#,
            r#"{"poly": "3 2 0 0\n1 0 0\n"}"#,
            r#"{"unknown": "x"}"#,
        ] {
            let r = EmbedConfig::from_json(bad).and_then(|c| c.settings(&base));
            assert!(r.is_err(), "{bad} was accepted");
        }
    }

    #[test]
    fn every_parameter_is_in_embed_js_and_the_readme() {
        // embed.js passes only the attributes it lists; the README documents the vocabulary.
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
        let js = std::fs::read_to_string(root.join("web/embed.js")).expect("web/embed.js");
        let start = js
            .find("const OPTIONS = [")
            .expect("embed.js lists its OPTIONS");
        let options = &js[start..start + js[start..].find("];").expect("the list's end")];
        let readme = std::fs::read_to_string(root.join("README.md")).expect("README.md");
        for name in refinery_engine::refine::params::PARAM_NAMES {
            assert!(
                options.contains(&format!("\"{name}\"")),
                "{name} is not among embed.js's OPTIONS"
            );
            assert!(
                readme.contains(&format!("`{name}`")),
                "{name} is not in the README"
            );
        }
    }

    #[test]
    fn every_parameter_is_an_embed_option() {
        // Each name of the one vocabulary is an attribute too (the link of Share uses them).
        let mut p = Params::default();
        p.set("mpw", "true").expect("mpw");
        p.set("local-shells", "true").expect("local-shells");
        p.set("presplit", "true").expect("presplit");
        p.set("no-steiner", "segments").expect("no-steiner");
        p.set("convex-hull", "true").expect("convex-hull");
        p.set("budget", "100000").expect("a widget's budget");
        p.set("size", "0.05 + 0.1*abs(x)").expect("size");
        p.set("size-floor", "0.001").expect("size-floor");
        p.set("holes", "auto").expect("holes");
        let mut map = serde_json::Map::new();
        for (k, v) in p.pairs() {
            map.insert(k.into(), v.into());
        }
        let c = EmbedConfig::from_json(&serde_json::Value::Object(map).to_string())
            .expect("every pair is an option");
        let s = c.settings(&Params::default()).expect("valid");
        assert!(s.params.mpw && s.params.local_shells && s.params.presplit);
        assert!(s.params.convex_hull);
        assert_eq!(s.params.size.as_deref(), Some("0.05 + 0.1*abs(x)"));
        assert_eq!(s.params.size_floor, Some(0.001));
        assert!(s.params.holes_auto);
        assert_eq!(s.params.no_steiner, refinery_engine::SteinerBan::Segments);
        let e = EmbedConfig::from_json(r#"{"no-steiner": "everywhere"}"#)
            .and_then(|c| c.settings(&Params::default()))
            .expect_err("bad value");
        assert!(e.contains("no-steiner") && e.contains("boundary"), "{e}");
    }
}
