//! The wasm-bindgen exports: `refine_poly`, `refine_arrays` and the stepping `Job` (for
//! `refineInWorker`), over [`refinery_engine::api`].

use super::*;
use refinery_engine::api::{Input, Output, Run, Switches};
use wasm_bindgen::prelude::wasm_bindgen;
use wasm_bindgen::JsValue;

/// What a job needs besides its input: switches, parameters, outputs, names.
pub struct Prepared {
    pub sw: Switches,
    pub params: Params,
    pub extras: ApiExtras,
    pub names: refinery_formats::msh::Names,
}

pub fn prepare(
    input: &Input,
    names: refinery_formats::msh::Names,
    pairs: &[(String, String)],
    extras: ApiExtras,
) -> Result<Prepared, JsValue> {
    let sw = extras.switches.clone().unwrap_or_else(default_switches);
    let no_segments = (input.pslg.segments.is_empty() || !sw.poly) && !sw.refine;
    let mut params =
        api_params_for(pairs, &extras, no_segments).map_err(|e| JsValue::from_str(&e))?;
    params.max_steiner = Some(
        params
            .max_steiner
            .unwrap_or(API_MAX_STEINER)
            .min(API_MAX_STEINER),
    );
    Ok(Prepared {
        sw,
        params,
        extras,
        names,
    })
}

/// A size function of the page's (`size: (x, y) => ...`): what it throws or returns that
/// is not a number stops the run with an error naming the point (kept in `failed`).
pub fn size_field(
    f: js_sys::Function,
    failed: std::rc::Rc<std::cell::RefCell<Option<String>>>,
) -> std::sync::Arc<refinery_engine::field::SizeFn> {
    // One thread in the browser: the callback need not be Send.
    #[allow(clippy::arc_with_non_send_sync)]
    std::sync::Arc::new(move |x: f64, y: f64| {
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
    })
}

/// The result object: typed arrays of the mesh and its parts, the summary, the notes.
pub fn result(
    out: &Output,
    check: String,
    p: &Prepared,
    refine_ms: f64,
) -> Result<JsValue, JsValue> {
    let m = &out.mesh;
    let obj = js_sys::Object::new();
    let set = |k: &str, v: JsValue| js_sys::Reflect::set(&obj, &JsValue::from_str(k), &v);
    // Typed arrays copied from slices (the mesh's own where it has them, else one gathered).
    let f64s = |v: &[f64]| -> JsValue { js_sys::Float64Array::from(v).into() };
    let u32s = |v: &[u32]| -> JsValue { js_sys::Uint32Array::from(v).into() };
    let i32s = |v: &[i32]| -> JsValue { js_sys::Int32Array::from(v).into() };
    set(
        "vertices",
        f64s(&m.points.iter().flat_map(|q| [q.x, q.y]).collect::<Vec<_>>()),
    )?;
    set("vertexMarkers", i32s(&m.markers))?;
    let per = if m.midside.is_empty() { 3 } else { 6 };
    let tris: Vec<u32> = if per == 3 {
        m.triangles.iter().flatten().map(|&i| i as u32).collect()
    } else {
        m.triangles
            .iter()
            .zip(&m.midside)
            .flat_map(|(t, s)| {
                t.iter()
                    .chain(s.iter())
                    .map(|&i| i as u32)
                    .collect::<Vec<_>>()
            })
            .collect()
    };
    set("triangles", u32s(&tris))?;
    set("nodesPerTriangle", JsValue::from_f64(per as f64))?;
    if out.has_triangle_attributes {
        set("triangleAttributes", f64s(&m.attributes))?;
    }
    set(
        "segments",
        u32s(
            &m.subsegments
                .iter()
                .flat_map(|(e, _)| [e[0] as u32, e[1] as u32])
                .collect::<Vec<_>>(),
        ),
    )?;
    set(
        "segmentMarkers",
        i32s(&m.subsegments.iter().map(|&(_, k)| k).collect::<Vec<_>>()),
    )?;
    if p.sw.edges {
        set(
            "edges",
            u32s(&m.edges.iter().flat_map(|(e, _)| *e).collect::<Vec<_>>()),
        )?;
        set(
            "edgeMarkers",
            i32s(&m.edges.iter().map(|&(_, k)| k).collect::<Vec<_>>()),
        )?;
    }
    if p.sw.neighbors {
        set(
            "neighbors",
            i32s(
                &m.neighbors
                    .iter()
                    .flatten()
                    .map(|n| n.map_or(-1, |t| t as i32))
                    .collect::<Vec<_>>(),
            ),
        )?;
    }
    if out.n_vertex_attributes > 0 {
        set("vertexAttributes", f64s(&out.vertex_attributes))?;
        set(
            "vertexAttributeCount",
            JsValue::from_f64(out.n_vertex_attributes as f64),
        )?;
    }
    if let Some(v) = &out.voronoi {
        let o = js_sys::Object::new();
        let put = |k: &str, x: JsValue| js_sys::Reflect::set(&o, &JsValue::from_str(k), &x);
        put(
            "vertices",
            f64s(&v.points.iter().flat_map(|q| [q.x, q.y]).collect::<Vec<_>>()),
        )?;
        put(
            "edges",
            i32s(
                &v.edges
                    .iter()
                    .flat_map(|&(a, b)| [a as i32, b.map_or(-1, |b| b as i32)])
                    .collect::<Vec<_>>(),
            ),
        )?;
        put(
            "directions",
            f64s(
                &v.directions
                    .iter()
                    .flat_map(|q| [q.x, q.y])
                    .collect::<Vec<_>>(),
            ),
        )?;
        set("voronoi", o.into())?;
    }
    let summary_json = serde_json::to_string(&out.summary).unwrap_or_else(|_| "{}".into());
    set("summary", js_sys::JSON::parse(&summary_json)?)?;
    let notes = js_sys::Array::new();
    for n in &out.notes {
        notes.push(&JsValue::from_str(n));
    }
    set("notes", notes.into())?;
    set("check", JsValue::from_str(&check))?;
    set("refine_ms", JsValue::from_f64(refine_ms))?;
    if let Some(v) = p.extras.msh {
        set(
            "msh",
            JsValue::from_str(&refinery_formats::msh::write(m, &p.names, v)),
        )?;
    }
    if p.extras.vtu {
        set(
            "vtu",
            JsValue::from_str(&refinery_formats::vtu::write(m, &p.names)),
        )?;
    }
    Ok(obj.into())
}

fn err(e: String) -> JsValue {
    js_sys::Error::new(&e).into()
}

/// Runs a prepared job to the end.
fn run_all(input: Input, p: Prepared, size: Option<js_sys::Function>) -> Result<JsValue, JsValue> {
    let t0 = web_time::Instant::now();
    let failed: std::rc::Rc<std::cell::RefCell<Option<String>>> = Default::default();
    let field = size.map(|f| size_field(f, failed.clone()));
    let mut run = Run::start(
        std::borrow::Cow::Owned(input),
        &p.sw,
        p.params.clone(),
        field,
    )
    .map_err(err)?;
    while run.advance(usize::MAX).is_none() {}
    if let Some(e) = failed.borrow_mut().take() {
        return Err(err(e));
    }
    let ms = t0.elapsed().as_secs_f64() * 1e3;
    finish(run, &p, ms)
}

fn finish(mut run: Run<'_>, p: &Prepared, ms: f64) -> Result<JsValue, JsValue> {
    while run.advance(usize::MAX).is_none() {}
    // The mesh's own invariant check (a pass over the whole mesh): by default for
    // `Refinery.refine`, on request (`check: true`) for the npm package.
    let check = if p.extras.check {
        match run.refiner().check() {
            Ok(()) => "ok".to_string(),
            Err(e) => e,
        }
    } else {
        "not checked".to_string()
    };
    let out = run.finish().map_err(err)?;
    result(&out, check, p, ms)
}

/// The engine without the UI: refines the PSLG of a `.poly` text or a drawing (`format`:
/// `svg`, `dxf`, `geojson`; unset, the text's first characters decide) with `params_json`,
/// an object in the parameters' one vocabulary (the embed attributes' names and values,
/// see [`refinery_engine::refine::params::PARAM_NAMES`]: `{"angle": 30, "area": 0.01}`;
/// `min_angle`, `max_area` and `max_steiner` are the older names of `angle`, `area` and
/// `budget`), on the engine's best (`ruppert: true` for the paper's plain algorithm),
/// and `switches` for Triangle's letters. Returns the mesh as typed arrays ([`result`]).
/// Errors name the line of the `.poly`, or the parameter and its valid values.
#[wasm_bindgen]
pub fn refine_poly(
    poly: &str,
    params_json: &str,
    size: Option<js_sys::Function>,
) -> Result<JsValue, JsValue> {
    let (pairs, extras) = api_keys(params_json).map_err(err)?;
    let (pslg, names) = api_input(poly, &extras).map_err(err)?;
    let input = Input::of(pslg);
    let p = prepare(&input, names, &pairs, extras)?;
    run_all(input, p, size)
}

/// [`refine_poly`] for arrays: vertices (x, y, ...), segments (a, b, ...), holes (x, y,
/// ...), regions (x, y, attribute, maximum area, ...), markers, vertex attributes (the
/// same number for each vertex, row by row), and for `r` the triangles with their
/// attributes and area bounds.
#[wasm_bindgen]
#[allow(clippy::too_many_arguments)]
pub fn refine_arrays(
    vertices: &[f64],
    segments: &[u32],
    holes: &[f64],
    regions: &[f64],
    vertex_markers: &[i32],
    segment_markers: &[i32],
    vertex_attributes: &[f64],
    triangles: &[u32],
    triangle_attributes: &[f64],
    triangle_max_area: &[f64],
    params_json: &str,
    size: Option<js_sys::Function>,
) -> Result<JsValue, JsValue> {
    let (pairs, extras) = api_keys(params_json).map_err(err)?;
    let input = arrays_input(
        vertices,
        segments,
        holes,
        regions,
        vertex_markers,
        segment_markers,
        vertex_attributes,
        triangles,
        triangle_attributes,
        triangle_max_area,
    )
    .map_err(err)?;
    let p = prepare(&input, Default::default(), &pairs, extras)?;
    run_all(input, p, size)
}

/// A refinement run in steps, for a worker: `advance(n)` performs up to `n` steps and says
/// whether the run has finished; `progress()` counts; `result()` the mesh.
#[wasm_bindgen]
pub struct Job {
    prepared: Prepared,
    /// The run, owning its input.
    run: Option<Run<'static>>,
    t0: web_time::Instant,
}

#[wasm_bindgen]
impl Job {
    /// A job from a text (as `refine_poly`) or, when `text` is `undefined`, arrays (as
    /// `refine_arrays`, in the same order).
    #[wasm_bindgen(constructor)]
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        text: Option<String>,
        vertices: &[f64],
        segments: &[u32],
        holes: &[f64],
        regions: &[f64],
        vertex_markers: &[i32],
        segment_markers: &[i32],
        vertex_attributes: &[f64],
        triangles: &[u32],
        triangle_attributes: &[f64],
        triangle_max_area: &[f64],
        params_json: &str,
    ) -> Result<Job, JsValue> {
        let (pairs, extras) = api_keys(params_json).map_err(err)?;
        let (input, names) = match text {
            Some(t) => {
                let (pslg, names) = api_input(&t, &extras).map_err(err)?;
                (Input::of(pslg), names)
            }
            None => (
                arrays_input(
                    vertices,
                    segments,
                    holes,
                    regions,
                    vertex_markers,
                    segment_markers,
                    vertex_attributes,
                    triangles,
                    triangle_attributes,
                    triangle_max_area,
                )
                .map_err(err)?,
                Default::default(),
            ),
        };
        let prepared = prepare(&input, names, &pairs, extras)?;
        let run = Run::start(
            std::borrow::Cow::Owned(input),
            &prepared.sw,
            prepared.params.clone(),
            None,
        )
        .map_err(err)?;
        Ok(Job {
            prepared,
            run: Some(run),
            t0: web_time::Instant::now(),
        })
    }

    /// Up to `steps` steps; `true` once the refinement has finished.
    pub fn advance(&mut self, steps: u32) -> bool {
        match &mut self.run {
            Some(r) => r.advance(steps as usize).is_some(),
            None => true,
        }
    }

    /// `{steps, vertices, triangles}` so far.
    pub fn progress(&self) -> Result<JsValue, JsValue> {
        let o = js_sys::Object::new();
        if let Some(r) = &self.run {
            let rf = r.refiner();
            let put = |k: &str, x: f64| {
                js_sys::Reflect::set(&o, &JsValue::from_str(k), &JsValue::from_f64(x))
            };
            put("steps", rf.steps() as f64)?;
            put("vertices", rf.mesh().num_vertices() as f64)?;
            put("triangles", rf.mesh().num_triangles() as f64)?;
        }
        Ok(o.into())
    }

    /// The mesh (refining to the end first); once.
    pub fn result(&mut self) -> Result<JsValue, JsValue> {
        let run = self
            .run
            .take()
            .ok_or_else(|| err("the job's result was taken already".into()))?;
        let ms = self.t0.elapsed().as_secs_f64() * 1e3;
        finish(run, &self.prepared, ms)
    }
}
