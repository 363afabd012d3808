//! The engine alone for web pages (`Refinery.refine` in `web/embed.js`): a `.poly` text or
//! a drawing (SVG, DXF, GeoJSON: `format`) and parameters in, the mesh's typed arrays and statistics out, with none of the app's UI —
//! its own wasm module (`web/pkg-engine`, built by `scripts/build-web.sh`), about a sixth of the
//! app's size, so that a page that only meshes does not load egui.

use refinery_engine::{Params, Pslg};

/// What `Refinery.refine` takes besides the parameters: the input's format and, for the
/// outputs, `.msh` and `.vtu` texts.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ApiExtras {
    /// `format`: `poly` (the default for text that is not a drawing), `svg`, `dxf`,
    /// `geojson`; unset, the text's first characters decide.
    pub format: Option<String>,
    /// `tolerance`: curve flattening, relative to the drawing's diagonal.
    pub tolerance: Option<f64>,
    /// `msh`: `"4.1"` or `"2.2"` to return the mesh as gmsh's `.msh` text too.
    pub msh: Option<refinery_formats::msh::Version>,
    /// `vtu`: `true` to return the mesh as VTK's `.vtu` text too.
    pub vtu: bool,
}

/// The input of `Refinery.refine`: a `.poly` text or a drawing (SVG, DXF, GeoJSON), with the
/// names of its markers and attributes (for `.msh`).
pub fn api_input(
    text: &str,
    extras: &ApiExtras,
) -> Result<(Pslg, refinery_formats::msh::Names), String> {
    let format = match extras.format.as_deref() {
        None => refinery_formats::Format::sniff(text)
            .map(Some)
            .unwrap_or(None),
        Some("poly") => None,
        Some(f) => Some(refinery_formats::Format::parse(f)?),
    };
    match format {
        None => {
            if extras.tolerance.is_some() {
                return Err(
                    "tolerance flattens the curves of a drawing (svg, dxf); a .poly has none"
                        .into(),
                );
            }
            let f =
                refinery_engine::poly::parse_poly(text, None).map_err(|e| format!("poly: {e}"))?;
            if f.needs_node_file {
                return Err("poly: the file lists no vertices (they would be in a .node); give a .poly with its vertices".into());
            }
            Ok((f.pslg, Default::default()))
        }
        Some(fmt) => {
            let opts = refinery_formats::ImportOptions {
                tolerance: extras.tolerance.unwrap_or(1e-3),
                holes: true,
            };
            let imp = refinery_formats::import(text, fmt, &opts).map_err(|e| e.to_string())?;
            let names = refinery_formats::msh::Names {
                markers: imp.marker_names,
                attributes: imp.region_names,
            };
            Ok((imp.pslg, names))
        }
    }
}

/// Parameters from a JSON object in the one vocabulary (numbers and booleans as their text).
pub fn api_params(json: &str) -> Result<Params, String> {
    api_params_and_extras(json).map(|(p, _)| p)
}

/// [`api_params`] and the keys that are not parameters ([`ApiExtras`]).
pub fn api_params_and_extras(json: &str) -> Result<(Params, ApiExtras), String> {
    let mut params = Params::default();
    let mut extras = ApiExtras::default();
    if json.trim().is_empty() {
        return Ok((params, extras));
    }
    let v: serde_json::Value =
        serde_json::from_str(json).map_err(|e| format!("parameters: {e}"))?;
    let serde_json::Value::Object(map) = v else {
        return Err("parameters: expected an object".into());
    };
    for (k, v) in map {
        let name = match k.as_str() {
            "min_angle" => "angle",
            "max_area" => "area",
            "max_steiner" => "budget",
            other => other,
        };
        let text = match v {
            serde_json::Value::String(s) => s,
            serde_json::Value::Null => continue,
            other => other.to_string(),
        };
        match name {
            "format" => extras.format = Some(text.to_ascii_lowercase()),
            "tolerance" => {
                extras.tolerance = Some(refinery_engine::refine::params::number(
                    "tolerance",
                    &text,
                    1e-9,
                    0.49,
                )?)
            }
            "msh" => {
                extras.msh = match text.as_str() {
                    "false" => None,
                    "true" => Some(refinery_formats::msh::Version::V41),
                    v => Some(refinery_formats::msh::Version::parse(v)?),
                }
            }
            "vtu" => {
                extras.vtu = match text.as_str() {
                    "true" => true,
                    "false" => false,
                    v => return Err(format!("vtu=\"{v}\": true or false")),
                }
            }
            _ => params.set(name, &text)?,
        }
    }
    Ok((params, extras))
}

/// Most Steiner vertices the engine-only API inserts (the input is untrusted).
#[cfg(target_arch = "wasm32")]
const API_MAX_STEINER: usize = 5_000_000;

/// The engine without the UI: refines the PSLG of a `.poly` text with `params_json`, an
/// object in the parameters' one vocabulary (the embed attributes' names and values, see
/// [`refinery_engine::refine::params::PARAM_NAMES`]: `{"angle": 30, "area": 0.01,
/// "encroachment": "lenses", "terminator": "on"}`; `min_angle`, `max_area` and
/// `max_steiner` are accepted as the older names of `angle`, `area` and `budget`), and
/// returns `{vertices: Float64Array (x, y, ...), triangles: Uint32Array (a, b, c, ...),
/// segments: Uint32Array (subsegments a, b, ...), summary, check, refine_ms}`. `check` is
/// `"ok"` or the invariant checker's complaint. Errors name the line of the `.poly`, or the
/// parameter and its valid values.
#[cfg(target_arch = "wasm32")]
#[wasm_bindgen::prelude::wasm_bindgen]
pub fn refine_poly(
    poly: &str,
    params_json: &str,
    size: Option<js_sys::Function>,
) -> Result<wasm_bindgen::JsValue, wasm_bindgen::JsValue> {
    use refinery_engine::Refiner;
    use wasm_bindgen::JsValue;
    let (mut params, extras) =
        api_params_and_extras(params_json).map_err(|e| JsValue::from_str(&e))?;
    let (pslg, names) = api_input(poly, &extras).map_err(|e| JsValue::from_str(&e))?;
    params.max_steiner = Some(
        params
            .max_steiner
            .unwrap_or(API_MAX_STEINER)
            .min(API_MAX_STEINER),
    );
    let t0 = web_time::Instant::now();
    let mut r = Refiner::new(&pslg, params).map_err(|e| JsValue::from_str(&e.to_string()))?;
    // A size function of the page's (`size: (x, y) => ...`): what it throws or returns that
    // is not a number stops the run with an error naming the point.
    let failed: std::rc::Rc<std::cell::RefCell<Option<String>>> = Default::default();
    if let Some(f) = size {
        let failed = failed.clone();
        // One thread in the browser: the callback need not be Send.
        #[allow(clippy::arc_with_non_send_sync)]
        let field = std::sync::Arc::new(move |x: f64, y: f64| {
            if failed.borrow().is_some() {
                return f64::INFINITY;
            }
            match f.call2(&JsValue::NULL, &JsValue::from_f64(x), &JsValue::from_f64(y)) {
                Ok(v) => match v.as_f64() {
                    Some(h) if !h.is_nan() => h,
                    _ => {
                        *failed.borrow_mut() =
                            Some(format!("size({x}, {y}) returned {v:?}, not a number"));
                        f64::INFINITY
                    }
                },
                Err(e) => {
                    use wasm_bindgen::JsCast;
                    let why = e
                        .dyn_ref::<js_sys::Error>()
                        .map(|x| String::from(x.message()))
                        .or_else(|| e.as_string())
                        .or_else(|| js_sys::JSON::stringify(&e).ok().and_then(|s| s.as_string()))
                        .unwrap_or_default();
                    *failed.borrow_mut() = Some(format!("size({x}, {y}) threw: {why}"));
                    f64::INFINITY
                }
            }
        });
        r.set_size_field(field, None);
    }
    let summary = r.run();
    if let Some(e) = failed.borrow_mut().take() {
        return Err(JsValue::from_str(&e));
    }
    let refine_ms = t0.elapsed().as_secs_f64() * 1e3;
    let check = match r.check() {
        Ok(()) => "ok".to_string(),
        Err(e) => e,
    };
    let out = refinery_engine::poly::output_mesh(
        &r,
        &pslg,
        refinery_engine::poly::OutputParts::default(),
    );
    let verts: Vec<f64> = out.points.iter().flat_map(|p| [p.x, p.y]).collect();
    let tris: Vec<u32> = out.triangles.iter().flatten().map(|&i| i as u32).collect();
    let segs: Vec<u32> = out
        .subsegments
        .iter()
        .flat_map(|(e, _)| [e[0] as u32, e[1] as u32])
        .collect();
    let obj = js_sys::Object::new();
    let set = |k: &str, v: JsValue| js_sys::Reflect::set(&obj, &JsValue::from_str(k), &v);
    set("vertices", js_sys::Float64Array::from(&verts[..]).into())?;
    set("triangles", js_sys::Uint32Array::from(&tris[..]).into())?;
    set("segments", js_sys::Uint32Array::from(&segs[..]).into())?;
    let summary_json = serde_json::to_string(&summary).unwrap_or_else(|_| "{}".into());
    set("summary", js_sys::JSON::parse(&summary_json)?)?;
    set("check", JsValue::from_str(&check))?;
    set("refine_ms", JsValue::from_f64(refine_ms))?;
    if let Some(v) = extras.msh {
        set(
            "msh",
            JsValue::from_str(&refinery_formats::msh::write(&out, &names, v)),
        )?;
    }
    if extras.vtu {
        set(
            "vtu",
            JsValue::from_str(&refinery_formats::vtu::write(&out)),
        )?;
    }
    Ok(obj.into())
}

#[cfg(test)]
mod input_test {
    use super::*;

    #[test]
    fn refine_reads_drawings_by_format_or_by_their_first_characters() {
        let svg = r#"<svg xmlns="http://www.w3.org/2000/svg" viewBox="0 0 10 10"><path fill-rule="evenodd" d="M0 0H10V10H0Z M3 3H7V7H3Z"/></svg>"#;
        let (p, _) = api_input(svg, &ApiExtras::default()).expect("sniffed as svg");
        assert_eq!(p.holes.len(), 1, "the evenodd square is a hole");
        let x = ApiExtras {
            format: Some("geojson".into()),
            ..Default::default()
        };
        let e = api_input(svg, &x).expect_err("not json");
        assert!(e.starts_with("geojson:"), "{e}");
        let (p, _) =
            api_input("3 2 0 0\n1 0 0\n2 1 0\n3 0 1\n0 0\n", &ApiExtras::default()).expect("poly");
        assert_eq!(p.vertices.len(), 3);
        let x = ApiExtras {
            format: Some("stl".into()),
            ..Default::default()
        };
        assert!(api_input(svg, &x)
            .expect_err("unknown")
            .contains("svg, dxf, geojson"));
    }
}

#[cfg(test)]
mod test {
    use super::*;
    use refinery_engine::{Encroachment, QueueOrder};

    #[test]
    fn api_params_use_the_one_vocabulary() {
        let p = api_params(r#"{"encroachment": "lenses", "terminator": "ACE+edge", "angle": 30, "area": 8e-6, "queue": "heap", "range-restricted": true}"#)
            .expect("valid");
        assert_eq!(p.encroachment, Encroachment::DiametralLens);
        assert_eq!(p.terminator.map(|t| t.to_string()), Some("ACE+edge".into()));
        assert_eq!((p.min_angle, p.max_area), (30.0, Some(8e-6)));
        assert_eq!(p.queue, QueueOrder::Heap);
        assert!(p.range_restricted);
        // The older names of the README still work.
        let p = api_params(r#"{"min_angle": 28, "max_area": 0.5}"#).expect("valid");
        assert_eq!((p.min_angle, p.max_area), (28.0, Some(0.5)));
        // Rust's names and unknown keys are errors that list the valid ones.
        let e = api_params(r#"{"encroachment": "DiametralLens"}"#).expect_err("Rust name");
        assert!(e.contains("circles, lenses, chew"), "{e}");
        let e = api_params(r#"{"angel": 30}"#).expect_err("unknown name");
        // Keys that are not parameters: the input's format and the outputs.
        let (_, x) = api_params_and_extras(
            r#"{"format": "SVG", "msh": "2.2", "vtu": true, "tolerance": 0.01}"#,
        )
        .expect("valid");
        assert_eq!(x.format.as_deref(), Some("svg"));
        assert_eq!(x.msh, Some(refinery_formats::msh::Version::V22));
        assert!(x.vtu && x.tolerance == Some(0.01));
        assert!(api_params_and_extras(r#"{"msh": "3"}"#).is_err());
        assert!(e.contains("angle, area, encroachment"), "{e}");
        // The text form round-trips.
        let mut q = Params::default();
        for (k, v) in p.pairs() {
            q.set(k, &v).expect("pairs parse");
        }
        assert_eq!(q, p);
    }
}
