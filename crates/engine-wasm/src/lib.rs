//! The engine alone for web pages (`Refinery.refine` in `web/embed.js`): a `.poly` text and
//! parameters in, the mesh's typed arrays and statistics out, with none of the app's UI —
//! its own wasm module (`web/pkg-engine`, built by `scripts/build-web.sh`), a twelfth of the
//! app's size, so that a page that only meshes does not load egui.

use refinery_engine::Params;

/// Parameters from a JSON object in the one vocabulary (numbers and booleans as their text).
pub fn api_params(json: &str) -> Result<Params, String> {
    let mut params = Params::default();
    if json.trim().is_empty() {
        return Ok(params);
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
        params.set(name, &text)?;
    }
    Ok(params)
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
) -> Result<wasm_bindgen::JsValue, wasm_bindgen::JsValue> {
    use refinery_engine::Refiner;
    use wasm_bindgen::JsValue;
    let parsed = refinery_engine::poly::parse_poly(poly, None)
        .map_err(|e| JsValue::from_str(&e.to_string()))?;
    let mut params = api_params(params_json).map_err(|e| JsValue::from_str(&e))?;
    params.max_steiner = Some(
        params
            .max_steiner
            .unwrap_or(API_MAX_STEINER)
            .min(API_MAX_STEINER),
    );
    let t0 = web_time::Instant::now();
    let mut r =
        Refiner::new(&parsed.pslg, params).map_err(|e| JsValue::from_str(&e.to_string()))?;
    let summary = r.run();
    let refine_ms = t0.elapsed().as_secs_f64() * 1e3;
    let check = match r.check() {
        Ok(()) => "ok".to_string(),
        Err(e) => e,
    };
    let out = refinery_engine::poly::output_mesh(
        &r,
        &parsed.pslg,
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
    Ok(obj.into())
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
        assert!(e.contains("angle, area, encroachment"), "{e}");
        // The text form round-trips.
        let mut q = Params::default();
        for (k, v) in p.pairs() {
            q.set(k, &v).expect("pairs parse");
        }
        assert_eq!(q, p);
    }
}
