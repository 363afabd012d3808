//! The browser entry point: a `WebHandle` that starts eframe's `WebRunner` on the page's
//! canvas (the shape of egui_demo_app's `web.rs`), plus what the page reads and calls.

use crate::app::RefineryApp;
use crate::embed::EmbedConfig;
use crate::export::{Command, Shared};
use std::sync::Arc;
use wasm_bindgen::prelude::*;

/// A command of the widget API, checked: what [`WebHandle::command`] would do, or the error
/// it would give (the page checks a command for a parked widget before queueing it).
#[wasm_bindgen]
pub fn check_command(json: String) -> Result<(), JsValue> {
    parse_command(&json).map(|_| ())
}

fn parse_command(json: &str) -> Result<Command, JsValue> {
    let v: serde_json::Value =
        serde_json::from_str(json).map_err(|e| JsValue::from_str(&e.to_string()))?;
    let n = |k: &str| v.get(k).and_then(|x| x.as_u64());
    let c = if let Some(k) = n("step") {
        Command::Step(k)
    } else if let Some(k) = n("back") {
        Command::Back(k)
    } else if let Some(k) = n("seek") {
        Command::Seek(k)
    } else if v.get("run").is_some() {
        Command::Run
    } else if v.get("cancel").is_some() {
        Command::Cancel
    } else if v.get("reset").is_some() {
        Command::Reset
    } else if let Some(b) = v.get("play").and_then(|x| x.as_bool()) {
        Command::Play(b)
    } else if let Some(p) = v.get("poly").and_then(|x| x.as_str()) {
        if p.len() > crate::embed::MAX_POLY_BYTES {
            return Err(JsValue::from_str("poly: too large"));
        }
        let format = match v.get("format") {
            None | Some(serde_json::Value::Null) => None,
            Some(f) => match f.as_str().map(str::to_ascii_lowercase).as_deref() {
                Some(f @ ("poly" | "node" | "svg" | "dxf" | "geojson" | "json")) => {
                    Some(f.to_string())
                }
                _ => {
                    return Err(JsValue::from_str(&format!(
                        "format {f}: one of poly, node, svg, dxf, geojson"
                    )))
                }
            },
        };
        Command::SetPoly {
            text: p.to_string(),
            format,
        }
    } else if let Some(a) = v.get("answer") {
        Command::Answer(crate::exercise::Answer::from_json(a).map_err(|e| JsValue::from_str(&e))?)
    } else if let Some(view) = v.get("view") {
        crate::export::view_command(view).map_err(|e| JsValue::from_str(&e))?
    } else if let Some(o) = v.get("options") {
        Command::SetOptions(o.to_string())
    } else {
        return Err(JsValue::from_str(&format!("unknown command {json}")));
    };
    Ok(c)
}

/// Checks a widget's options (JSON of strings, as for `start_with`) without starting it: the
/// page shows a bad option in its widget at once, not when the reader reaches it.
#[wasm_bindgen]
pub fn check_options(options_json: String) -> Result<(), JsValue> {
    EmbedConfig::from_json(&options_json)
        .and_then(|c| c.settings(&crate::doc::Document::default().params))
        .map(|_| ())
        .map_err(|e| JsValue::from_str(&e))
}

/// Steps `from..=to` as an animated SVG for a widget that is not running (parked off screen or
/// not started yet): its document from its resume record or its options, refined here.
#[wasm_bindgen]
pub fn animation_svg_of(
    options_json: String,
    resume_json: Option<String>,
    from: f64,
    to: f64,
) -> Result<String, JsValue> {
    let bad = |x: f64| !(x.is_finite() && x >= 0.0 && x.fract() == 0.0);
    if bad(from) || bad(to) {
        return Err(JsValue::from_str(
            "animationSvg(fromStep, toStep): whole step numbers from 0",
        ));
    }
    let doc = crate::app::document_of(&options_json, resume_json.as_deref())
        .map_err(|e| JsValue::from_str(&e))?;
    let t = refinery_engine::Refiner::new(&doc.pslg, doc.params)
        .map(refinery_engine::Timeline::new)
        .map_err(|e| JsValue::from_str(&format!("no refinement: the input has an error: {e}")))?;
    crate::animation::animation_svg(&t, from as u64, to as u64).map_err(|e| JsValue::from_str(&e))
}

/// The app running in one canvas. Several handles on one page are independent widgets.
#[wasm_bindgen]
pub struct WebHandle {
    runner: eframe::WebRunner,
    shared: Arc<Shared>,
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
            shared: Arc::new(Shared::default()),
        }
    }

    /// Starts the full app on `canvas` (its drawing saved in the browser).
    #[wasm_bindgen]
    pub async fn start(&self, canvas: web_sys::HtmlCanvasElement) -> Result<(), JsValue> {
        self.run(canvas, None).await
    }

    /// Starts a widget on `canvas` with options (JSON of strings: the `data-*` attributes
    /// or the URL's fragment; see README). Rejects invalid options with the reason; the page
    /// shows it in that widget only.
    #[wasm_bindgen]
    pub async fn start_with(
        &self,
        canvas: web_sys::HtmlCanvasElement,
        options_json: String,
    ) -> Result<(), JsValue> {
        let config = EmbedConfig::from_json(&options_json).map_err(|e| JsValue::from_str(&e))?;
        // Validate before starting, so a bad option never shows a half-configured widget.
        config
            .settings(&crate::doc::Document::default().params)
            .map_err(|e| JsValue::from_str(&e))?;
        self.run(canvas, Some(config)).await
    }

    /// Sends a command: `{"step": n}`, `{"back": n}`, `{"seek": n}`, `{"run": true}`,
    /// `{"cancel": true}`, `{"reset": true}`, `{"play": bool}`, `{"poly": text}`,
    /// `{"options": {...}}`, `{"answer": ...}`, `{"view": {...}}` (see [`check_command`]).
    #[wasm_bindgen]
    pub fn command(&self, json: String) -> Result<(), JsValue> {
        self.shared.push(parse_command(&json)?);
        Ok(())
    }

    /// Is the widget in use? The embed loader sets it: false until the widget is tapped or
    /// clicked, false again when the user goes elsewhere on the page. While false the page
    /// keeps its gestures over the widget (a course page scrolls past it with a swipe).
    #[wasm_bindgen]
    pub fn set_engaged(&self, on: bool) {
        self.shared
            .disengaged
            .store(!on, std::sync::atomic::Ordering::Relaxed);
        self.shared.request_repaint();
    }

    /// Starts recording events for subscribers.
    #[wasm_bindgen]
    pub fn listen(&self, on: bool) {
        self.shared
            .listening
            .store(on, std::sync::atomic::Ordering::Relaxed);
    }

    /// The events since the last call, as a JSON array of `{step, kind, text, event}`.
    #[wasm_bindgen]
    pub fn take_events(&self) -> String {
        let evs: Vec<String> = self
            .shared
            .events
            .lock()
            .map(|mut g| std::mem::take(&mut *g))
            .unwrap_or_default();
        format!("[{}]", evs.join(","))
    }

    /// Where the running widget is (JSON of [`crate::app::Resume`]): read by the page just
    /// before it parks the widget off screen (#31).
    #[wasm_bindgen]
    pub fn park_state(&self) -> Result<String, JsValue> {
        if let Some(app) = self.runner.app_mut::<RefineryApp>() {
            return serde_json::to_string(&app.park_state())
                .map_err(|e| JsValue::from_str(&e.to_string()));
        }
        // Its runner is gone (a panic, a lost context): where it was at its last frame.
        crate::app::latest_resume(&self.shared)
            .ok_or_else(|| JsValue::from_str("the widget has drawn no frame"))
    }

    /// Hands a parked widget's record (from [`Self::park_state`]) to the app this handle
    /// starts next: it comes back where it was.
    #[wasm_bindgen]
    pub fn set_resume(&self, json: String) {
        if let Ok(mut g) = self.shared.resume.lock() {
            *g = Some(json);
        }
    }

    /// Asks for a picture of the next frame ([`Self::take_picture`] once drawn).
    #[wasm_bindgen]
    pub fn request_picture(&self) {
        if let Ok(mut g) = self.shared.picture.lock() {
            *g = None;
        }
        self.shared
            .picture_wanted
            .store(true, std::sync::atomic::Ordering::Relaxed);
        self.shared.request_repaint();
    }

    /// The picture asked for, once a frame has drawn it: `{width, height, data}` (RGBA bytes,
    /// bottom row first), or `undefined`.
    #[wasm_bindgen]
    pub fn take_picture(&self) -> JsValue {
        let Some(p) = self.shared.picture.lock().ok().and_then(|mut g| g.take()) else {
            return JsValue::UNDEFINED;
        };
        let o = js_sys::Object::new();
        let set = |k: &str, v: &JsValue| js_sys::Reflect::set(&o, &JsValue::from_str(k), v);
        let _ = set("width", &JsValue::from(p.width));
        let _ = set("height", &JsValue::from(p.height));
        let _ = set("data", &js_sys::Uint8Array::from(&p.rgba[..]).into());
        o.into()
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
        let mut s = self.shared.snapshot();
        s.panicked = self.runner.has_panicked();
        serde_json::to_string(&s).unwrap_or_else(|_| "{}".into())
    }

    /// Imports a `.poly` or `.node` file's text (the page's file picker calls this).
    #[wasm_bindgen]
    pub fn import(&self, name: String, text: String) {
        crate::files::set_import(&self.shared, name, text);
    }

    /// Steps `from..=to` of the refinement shown as a self-contained animated SVG (see
    /// [`crate::animation`]).
    #[wasm_bindgen]
    pub fn animation_svg(&self, from: f64, to: f64) -> Result<String, JsValue> {
        let bad = |x: f64| !(x.is_finite() && x >= 0.0 && x.fract() == 0.0);
        if bad(from) || bad(to) {
            return Err(JsValue::from_str(
                "animationSvg(fromStep, toStep): whole step numbers from 0",
            ));
        }
        let app = self
            .runner
            .app_mut::<RefineryApp>()
            .ok_or_else(|| JsValue::from_str("the widget is not running"))?;
        let t = app
            .timeline()
            .ok_or_else(|| JsValue::from_str("no refinement: the input has an error"))?;
        crate::animation::animation_svg(t, from as u64, to as u64)
            .map_err(|e| JsValue::from_str(&e))
    }

    /// Makes the app panic on its next frame (for testing the panic display).
    #[wasm_bindgen]
    pub fn panic_for_test(&self) {
        if let Some(mut app) = self.runner.app_mut::<RefineryApp>() {
            app.request_panic();
        }
        self.shared.request_repaint();
    }
}

impl WebHandle {
    /// Starts eframe's runner with the app (full, or with embed options).
    async fn run(
        &self,
        canvas: web_sys::HtmlCanvasElement,
        config: Option<EmbedConfig>,
    ) -> Result<(), JsValue> {
        let shared = self.shared.clone();
        let element = canvas.clone();
        // A widget that is not in use leaves the page its gestures: the pointer going down,
        // moving, the wheel and pinches are not prevented (the page scrolls and zooms), and
        // the app ignores them for its own pan and zoom. A release is always prevented, so a
        // tap is never delivered twice (as touch and as the browser's emulated mouse).
        let gate = self.shared.clone();
        let options = eframe::WebOptions {
            should_prevent_default: Box::new(move |ev: &egui::Event| {
                let idle = gate.disengaged.load(std::sync::atomic::Ordering::Relaxed);
                !(idle
                    && matches!(
                        ev,
                        egui::Event::PointerButton { pressed: true, .. }
                            | egui::Event::PointerMoved(_)
                            | egui::Event::MouseWheel { .. }
                            | egui::Event::Zoom(_)
                            | egui::Event::Rotate(_)
                            | egui::Event::Touch { .. }
                    ))
            }),
            ..Default::default()
        };
        self.runner
            .start(
                canvas,
                options,
                Box::new(move |cc| {
                    let mut app =
                        RefineryApp::new_embedded(cc, shared, config).unwrap_or_else(|(a, _)| *a);
                    app.live_element = crate::a11y::prepare(&element, &app.accessible_name());
                    app.set_touch(crate::a11y::touch_screen());
                    app.canvas_element = Some(element);
                    Ok(Box::new(app))
                }),
            )
            .await
    }
}
