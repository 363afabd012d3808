//! The engine alone for web pages (`Refinery.refine` in `web/embed.js`): a `.poly` text or
//! a drawing (SVG, DXF, GeoJSON: `format`) and parameters in, the mesh's typed arrays and statistics out, with none of the app's UI —
//! its own wasm module (`web/pkg-engine`, built by `scripts/build-web.sh`), about a sixth of the
//! app's size, so that a page that only meshes does not load egui.

use refinery_engine::{Params, Pslg};

/// What `Refinery.refine` takes besides the parameters: the input's format and, for the
/// outputs, `.msh` and `.vtu` texts.
#[derive(Clone, Debug, PartialEq)]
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
    /// `switches`: Triangle's letters (`"pq30a0.01"`, for code ported from Triangle's
    /// wrappers); unset, `pq` (a PSLG, quality at 20° unless `angle` says).
    pub switches: Option<refinery_engine::api::Switches>,
    /// `ruppert: true`: start from the paper's plain algorithm (the app's and the widgets'
    /// teaching default) instead of the engine's best, as the CLI's `--ruppert`.
    pub ruppert: bool,
    /// `check`: run the mesh's invariant check and report it as the result's `check` (default
    /// `true`; the npm package passes `false` unless asked: it is a pass over the whole mesh).
    pub check: bool,
    /// `holes: "given"`: a drawing's holes are not decided by its fill rule (every segment
    /// kept, only hole points given), as the CLI's `--holes=given`.
    pub holes_given: bool,
}

impl Default for ApiExtras {
    fn default() -> Self {
        ApiExtras {
            format: None,
            tolerance: None,
            msh: None,
            vtu: false,
            switches: None,
            ruppert: false,
            check: true,
            holes_given: false,
        }
    }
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
                holes: !extras.holes_given,
            };
            let imp = refinery_formats::import(text, fmt, &opts).map_err(|e| e.to_string())?;
            let names = refinery_formats::msh::Names {
                markers: imp.marker_names,
                attributes: imp.region_names,
                values: imp.region_values,
            };
            Ok((imp.pslg, names))
        }
    }
}

/// Parameters from a JSON object in the one vocabulary (numbers and booleans as their text),
/// on top of the engine's best with `pq` (the CLI's `refinery -pq<angle>`), for an input with
/// segments.
pub fn api_params(json: &str) -> Result<Params, String> {
    api_params_and_extras(json).map(|(p, _)| p)
}

/// [`api_params`] and the keys that are not parameters ([`ApiExtras`]).
pub fn api_params_and_extras(json: &str) -> Result<(Params, ApiExtras), String> {
    let (pairs, extras) = api_keys(json)?;
    let params = api_params_for(&pairs, &extras, false)?;
    Ok((params, extras))
}

/// The parameters for an input (`no_segments`: it has none, so its convex hull is meshed, as
/// the CLI does): the switches (`pq` unless given) on the engine's best (plain Ruppert with
/// `ruppert`), then each key of the one vocabulary over them.
pub fn api_params_for(
    pairs: &[(String, String)],
    extras: &ApiExtras,
    no_segments: bool,
) -> Result<Params, String> {
    let base = if extras.ruppert {
        Params::default()
    } else {
        Params::best()
    };
    let mut params = match &extras.switches {
        Some(sw) => sw.params(base, no_segments),
        None => default_switches().params(base, no_segments),
    };
    for (k, v) in pairs {
        params.set(k, v)?;
    }
    Ok(params)
}

/// The switches of a call without `switches`: a PSLG (`p`) with quality (`q`, 20°), its
/// regions' area bounds applied as the app applies them (Triangle's `a` alone; an `area`
/// key adds the global bound).
pub fn default_switches() -> refinery_engine::api::Switches {
    refinery_engine::api::Switches {
        poly: true,
        quality: Some(20.0),
        area_var: true,
        ..Default::default()
    }
}

/// The keys of a JSON object: the parameters of the one vocabulary (name, value as text, in
/// order) and the others ([`ApiExtras`]).
pub fn api_keys(json: &str) -> Result<(Vec<(String, String)>, ApiExtras), String> {
    let mut pairs = Vec::new();
    let mut extras = ApiExtras::default();
    if json.trim().is_empty() {
        return Ok((pairs, extras));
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
        let flag = |text: &str| match text {
            "true" => Ok(true),
            "false" => Ok(false),
            v => Err(format!("{name}=\"{v}\": true or false")),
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
            "vtu" => extras.vtu = flag(&text)?,
            "ruppert" => extras.ruppert = flag(&text)?,
            "check" => extras.check = flag(&text)?,
            "switches" => {
                extras.switches = Some(
                    refinery_engine::api::Switches::parse(&text)
                        .map_err(|e| format!("switches \"{text}\": {e}"))?,
                )
            }
            _ => {
                if name == "holes" {
                    extras.holes_given = text == "given";
                }
                // Checked now (the name and the value), applied once the input is known.
                Params::default().set(name, &text)?;
                pairs.push((name.to_string(), text));
            }
        }
    }
    Ok((pairs, extras))
}

/// The input of the array form (`refine({vertices, segments, ...})`), checked: lengths that do
/// not pair up are errors naming the array.
#[allow(clippy::too_many_arguments)]
pub fn arrays_input(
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
) -> Result<refinery_engine::api::Input, String> {
    use refinery_engine::Point;
    let even = |name: &str, len: usize, k: usize, what: &str| {
        if !len.is_multiple_of(k) {
            Err(format!(
                "{name}: {len} numbers, not a multiple of {k} ({what})"
            ))
        } else {
            Ok(())
        }
    };
    even("vertices", vertices.len(), 2, "x, y for each vertex")?;
    even(
        "segments",
        segments.len(),
        2,
        "two vertex indices for each segment",
    )?;
    even("holes", holes.len(), 2, "x, y for each hole")?;
    even(
        "regions",
        regions.len(),
        4,
        "x, y, attribute, maximum area for each region",
    )?;
    even(
        "triangles",
        triangles.len(),
        3,
        "three vertex indices for each triangle",
    )?;
    let n = vertices.len() / 2;
    let pts =
        |a: &[f64]| -> Vec<Point> { a.chunks_exact(2).map(|c| Point::new(c[0], c[1])).collect() };
    let count = |name: &str, len: usize, want: usize, of: &str| {
        if len != 0 && len != want {
            Err(format!("{name}: {len} for {want} {of} (one each)"))
        } else {
            Ok(())
        }
    };
    count("vertexMarkers", vertex_markers.len(), n, "vertices")?;
    count(
        "segmentMarkers",
        segment_markers.len(),
        segments.len() / 2,
        "segments",
    )?;
    count(
        "triangleAttributes",
        triangle_attributes.len(),
        triangles.len() / 3,
        "triangles",
    )?;
    count(
        "triangleMaxArea",
        triangle_max_area.len(),
        triangles.len() / 3,
        "triangles",
    )?;
    let k = vertex_attributes.len().checked_div(n).unwrap_or(0);
    if k * n != vertex_attributes.len() {
        return Err(format!(
            "vertexAttributes: {} numbers for {n} vertices (the same number for each)",
            vertex_attributes.len()
        ));
    }
    let pslg = refinery_engine::Pslg {
        vertices: pts(vertices),
        vertex_markers: vertex_markers.to_vec(),
        segments: segments
            .chunks_exact(2)
            .map(|c| [c[0] as usize, c[1] as usize])
            .collect(),
        segment_markers: segment_markers.to_vec(),
        holes: pts(holes),
        regions: refinery_engine::api::regions_of(regions),
    };
    Ok(refinery_engine::api::Input {
        pslg,
        vertex_attributes: vertex_attributes.to_vec(),
        n_vertex_attributes: k,
        triangles: triangles
            .chunks_exact(3)
            .map(|c| [c[0] as usize, c[1] as usize, c[2] as usize])
            .collect(),
        triangle_attributes: triangle_attributes.to_vec(),
        triangle_max_area: triangle_max_area.to_vec(),
    })
}

/// Most Steiner vertices the engine-only API inserts (the input is untrusted).
#[cfg(target_arch = "wasm32")]
const API_MAX_STEINER: usize = 5_000_000;

#[cfg(target_arch = "wasm32")]
mod js;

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
        // holes: "given", as the CLI's --holes=given: the fill rule decides nothing, every
        // segment is kept and no hole point is placed.
        let (_, x) = api_params_and_extras(r#"{"holes": "given"}"#).expect("valid");
        let (p, _) = api_input(svg, &x).expect("svg");
        assert!(p.holes.is_empty(), "no hole decided: {:?}", p.holes);
        assert_eq!(p.segments.len(), 8);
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
