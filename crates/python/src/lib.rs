//! `refinery_mesh._core`: the engine's [`refinery_engine::api::triangulate`] for the Python
//! package (`python/refinery_mesh/__init__.py` gives it the `triangle` package's dictionary
//! keys and NumPy arrays). Arrays cross as bytes (little-endian `f64`, `i32`), both ways;
//! the GIL is released while the engine meshes, so threads mesh at once. Every error is a
//! Python exception (`ValueError` for the input and the switches), never a process exit.

use pyo3::exceptions::{PyRuntimeError, PyTypeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::{PyByteArray, PyDict};
use refinery_engine::api::{triangulate, Input, Switches};
use refinery_engine::{Params, Point, Pslg};

fn f64s(b: &[u8], name: &str) -> PyResult<Vec<f64>> {
    if !b.len().is_multiple_of(8) {
        return Err(PyValueError::new_err(format!(
            "{name}: not an array of float64"
        )));
    }
    Ok(b.chunks_exact(8)
        .map(|c| f64::from_le_bytes([c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]]))
        .collect())
}

fn i32s(b: &[u8], name: &str) -> PyResult<Vec<i32>> {
    if !b.len().is_multiple_of(4) {
        return Err(PyValueError::new_err(format!(
            "{name}: not an array of int32"
        )));
    }
    Ok(b.chunks_exact(4)
        .map(|c| i32::from_le_bytes([c[0], c[1], c[2], c[3]]))
        .collect())
}

/// Vertex indices from int32 pairs or triples; a negative one names its row.
fn indices<const K: usize>(b: &[u8], name: &str) -> PyResult<Vec<[usize; K]>> {
    let v = i32s(b, name)?;
    if !v.len().is_multiple_of(K) {
        return Err(PyValueError::new_err(format!(
            "{name}: {} numbers, not rows of {K}",
            v.len()
        )));
    }
    v.chunks_exact(K)
        .enumerate()
        .map(|(r, c)| {
            let mut row = [0usize; K];
            for (k, &x) in c.iter().enumerate() {
                row[k] = usize::try_from(x).map_err(|_| {
                    PyValueError::new_err(format!("{name}[{r}] refers to vertex {x}"))
                })?;
            }
            Ok(row)
        })
        .collect()
}

/// A bytearray of `n` little-endian values written straight into it (no copy in between:
/// a mesh of 1e6 triangles is tens of MB).
fn bytes_of<const W: usize, T>(
    py: Python<'_>,
    n: usize,
    v: impl IntoIterator<Item = T>,
    le: impl Fn(T) -> [u8; W],
) -> PyResult<Bound<'_, PyByteArray>> {
    PyByteArray::new_with(py, n * W, |buf| {
        for (chunk, x) in buf.chunks_exact_mut(W).zip(v) {
            chunk.copy_from_slice(&le(x));
        }
        Ok(())
    })
}

/// `n` float64s.
fn bytes_f64(
    py: Python<'_>,
    n: usize,
    v: impl IntoIterator<Item = f64>,
) -> PyResult<Bound<'_, PyByteArray>> {
    bytes_of(py, n, v, f64::to_le_bytes)
}

/// `n` int32s.
fn bytes_i32(
    py: Python<'_>,
    n: usize,
    v: impl IntoIterator<Item = i32>,
) -> PyResult<Bound<'_, PyByteArray>> {
    bytes_of(py, n, v, i32::to_le_bytes)
}

/// Meshes the arrays with Triangle's switches `opts` on the engine's best (`ruppert`: the
/// paper's plain algorithm). Returns a dict of name -> (bytes, dtype, columns).
#[pyfunction]
#[pyo3(signature = (opts, vertices, segments, holes, regions, vertex_markers, segment_markers,
                    vertex_attributes, n_attributes, triangles, triangle_attributes,
                    triangle_max_area, ruppert = false, size = None, size_floor = None,
                    holes_auto = false))]
#[allow(clippy::too_many_arguments)]
fn triangulate_arrays<'py>(
    py: Python<'py>,
    opts: &str,
    vertices: &[u8],
    segments: &[u8],
    holes: &[u8],
    regions: &[u8],
    vertex_markers: &[u8],
    segment_markers: &[u8],
    vertex_attributes: &[u8],
    n_attributes: usize,
    triangles: &[u8],
    triangle_attributes: &[u8],
    triangle_max_area: &[u8],
    ruppert: bool,
    size: Option<Bound<'py, PyAny>>,
    size_floor: Option<f64>,
    holes_auto: bool,
) -> PyResult<Bound<'py, PyDict>> {
    let sw = Switches::parse(opts).map_err(PyValueError::new_err)?;
    let xy = f64s(vertices, "vertices")?;
    let pts =
        |v: &[f64]| -> Vec<Point> { v.chunks_exact(2).map(|c| Point::new(c[0], c[1])).collect() };
    let regions = f64s(regions, "regions")?;
    if !regions.len().is_multiple_of(4) {
        return Err(PyValueError::new_err(
            "regions: rows of 4 (x, y, attribute, maximum area)",
        ));
    }
    let pslg = Pslg {
        vertices: pts(&xy),
        vertex_markers: i32s(vertex_markers, "vertex_markers")?,
        segments: indices::<2>(segments, "segments")?,
        segment_markers: i32s(segment_markers, "segment_markers")?,
        holes: pts(&f64s(holes, "holes")?),
        regions: refinery_engine::api::regions_of(&regions),
    };
    let n = pslg.vertices.len();
    if !pslg.vertex_markers.is_empty() && pslg.vertex_markers.len() != n {
        return Err(PyValueError::new_err(format!(
            "vertex_markers: {} for {n} vertices",
            pslg.vertex_markers.len()
        )));
    }
    if !pslg.segment_markers.is_empty() && pslg.segment_markers.len() != pslg.segments.len() {
        return Err(PyValueError::new_err(format!(
            "segment_markers: {} for {} segments",
            pslg.segment_markers.len(),
            pslg.segments.len()
        )));
    }
    let input = Input {
        pslg,
        vertex_attributes: f64s(vertex_attributes, "vertex_attributes")?,
        n_vertex_attributes: n_attributes,
        triangles: indices::<3>(triangles, "triangles")?,
        triangle_attributes: f64s(triangle_attributes, "triangle_attributes")?,
        triangle_max_area: f64s(triangle_max_area, "triangle_max_area")?,
    };
    let no_segments = (input.pslg.segments.is_empty() || !sw.poly) && !sw.refine;
    let base = if ruppert {
        Params::default()
    } else {
        Params::best()
    };
    let mut params = sw.params(base, no_segments);
    // holes="auto": the faces the segments enclose decide the holes (added to those given).
    params.holes_auto = holes_auto;
    if let Some(f) = size_floor {
        if !(f.is_finite() && f > 0.0) {
            return Err(PyValueError::new_err(format!(
                "size_floor={f}: must be a positive length"
            )));
        }
        params.size_floor = Some(f);
    }
    // A size field: an expression (the CLI's --size), or a callable size(x, y) -> float.
    let failed: std::sync::Arc<std::sync::Mutex<Option<PyErr>>> = Default::default();
    let mut size_fn = None;
    match size {
        None => {}
        Some(s) if s.is_instance_of::<pyo3::types::PyString>() => {
            let e: String = s.extract()?;
            refinery_engine::field::SizeExpr::parse(&e)
                .map_err(|why| PyValueError::new_err(format!("size: {why}")))?;
            params.size = Some(e);
        }
        Some(s) if s.is_callable() => size_fn = Some(size_callback(s.unbind(), failed.clone())),
        Some(s) => {
            return Err(PyTypeError::new_err(format!(
                "size: an expression in x and y (a str) or a callable size(x, y) -> float, not {}",
                s.get_type().name()?
            )))
        }
    }
    // The engine needs no Python: other threads run meanwhile (a size callable takes the GIL
    // for each call).
    let out = py
        .detach(|| {
            std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                triangulate(&input, &sw, params, size_fn)
            }))
        })
        .map_err(|_| {
            PyRuntimeError::new_err(
                "refinery_mesh: the engine stopped on an internal error; please report the input",
            )
        })?;
    if let Some(e) = failed.lock().map_or(None, |mut f| f.take()) {
        return Err(e);
    }
    let out = out.map_err(PyValueError::new_err)?;
    let m = &out.mesh;
    let d = PyDict::new(py);
    let put = |k: &str, b: Bound<'py, PyByteArray>, dtype: &str, cols: usize| {
        d.set_item(k, (b, dtype, cols))
    };
    put(
        "vertices",
        bytes_f64(
            py,
            2 * m.points.len(),
            m.points.iter().flat_map(|p| [p.x, p.y]),
        )?,
        "f8",
        2,
    )?;
    put(
        "vertex_markers",
        bytes_i32(py, m.markers.len(), m.markers.iter().copied())?,
        "i4",
        1,
    )?;
    if m.midside.is_empty() {
        put(
            "triangles",
            bytes_i32(
                py,
                3 * m.triangles.len(),
                m.triangles.iter().flatten().map(|&v| v as i32),
            )?,
            "i4",
            3,
        )?;
    } else {
        put(
            "triangles",
            bytes_i32(
                py,
                6 * m.triangles.len(),
                m.triangles.iter().zip(&m.midside).flat_map(|(t, s)| {
                    t.iter()
                        .chain(s.iter())
                        .map(|&v| v as i32)
                        .collect::<Vec<_>>()
                }),
            )?,
            "i4",
            6,
        )?;
    }
    if out.has_triangle_attributes {
        put(
            "triangle_attributes",
            bytes_f64(py, m.attributes.len(), m.attributes.iter().copied())?,
            "f8",
            1,
        )?;
    }
    // As Triangle's library: segments out with p or c (with r alone, none).
    if sw.poly || sw.convex_hull {
        put(
            "segments",
            bytes_i32(
                py,
                2 * m.subsegments.len(),
                m.subsegments
                    .iter()
                    .flat_map(|(e, _)| [e[0] as i32, e[1] as i32]),
            )?,
            "i4",
            2,
        )?;
        put(
            "segment_markers",
            bytes_i32(
                py,
                m.subsegments.len(),
                m.subsegments.iter().map(|&(_, k)| k),
            )?,
            "i4",
            1,
        )?;
    }
    if sw.neighbors {
        put(
            "neighbors",
            bytes_i32(
                py,
                3 * m.neighbors.len(),
                m.neighbors
                    .iter()
                    .flatten()
                    .map(|t| t.map_or(-1, |t| t as i32)),
            )?,
            "i4",
            3,
        )?;
    }
    if sw.edges {
        put(
            "edges",
            bytes_i32(
                py,
                2 * m.edges.len(),
                m.edges.iter().flat_map(|(e, _)| [e[0] as i32, e[1] as i32]),
            )?,
            "i4",
            2,
        )?;
        put(
            "edge_markers",
            bytes_i32(py, m.edges.len(), m.edges.iter().map(|&(_, k)| k))?,
            "i4",
            1,
        )?;
    }
    if out.n_vertex_attributes > 0 {
        put(
            "vertex_attributes",
            bytes_f64(
                py,
                out.vertex_attributes.len(),
                out.vertex_attributes.iter().copied(),
            )?,
            "f8",
            out.n_vertex_attributes,
        )?;
    }
    if let Some(v) = &out.voronoi {
        put(
            "voronoi_vertices",
            bytes_f64(
                py,
                2 * v.points.len(),
                v.points.iter().flat_map(|p| [p.x, p.y]),
            )?,
            "f8",
            2,
        )?;
        put(
            "voronoi_edges",
            bytes_i32(
                py,
                2 * v.edges.len(),
                v.edges
                    .iter()
                    .flat_map(|&(a, b)| [a as i32, b.map_or(-1, |b| b as i32)]),
            )?,
            "i4",
            2,
        )?;
        put(
            "voronoi_directions",
            bytes_f64(
                py,
                2 * v.directions.len(),
                v.directions.iter().flat_map(|p| [p.x, p.y]),
            )?,
            "f8",
            2,
        )?;
    }
    let s = &out.summary;
    let summary = PyDict::new(py);
    summary.set_item("steiner", s.steiner)?;
    summary.set_item("min_angle", s.min_angle)?;
    summary.set_item("max_angle", s.max_angle)?;
    summary.set_item("bad_remaining", s.bad_remaining)?;
    summary.set_item("outcome", s.outcome())?;
    // With a size field: the floor it was not followed below (None without one).
    summary.set_item("size_floor", s.size_floor)?;
    d.set_item("summary", summary)?;
    d.set_item("notes", out.notes.clone())?;
    Ok(d)
}

/// A callable `size(x, y) -> float` of the caller's as the engine's size field. The first
/// exception it raises, or a value that is not a number, ends the field (it asks for nothing
/// more) and is raised when the engine returns, naming the point: nothing is lost, nothing
/// exits.
fn size_callback(
    f: Py<PyAny>,
    failed: std::sync::Arc<std::sync::Mutex<Option<PyErr>>>,
) -> std::sync::Arc<refinery_engine::field::SizeFn> {
    std::sync::Arc::new(move |x: f64, y: f64| {
        let Ok(mut slot) = failed.lock() else {
            return f64::INFINITY;
        };
        if slot.is_some() {
            return f64::INFINITY;
        }
        Python::attach(|py| {
            let err = match f.call1(py, (x, y)) {
                Ok(v) => match v.extract::<f64>(py) {
                    Ok(h) if !h.is_nan() => return h,
                    _ => PyValueError::new_err(format!(
                        "size({x}, {y}) returned {}, not a number",
                        v.bind(py)
                            .repr()
                            .map_or_else(|_| "?".to_string(), |r| r.to_string())
                    )),
                },
                Err(e) => {
                    let err = PyValueError::new_err(format!("size({x}, {y}) raised: {e}"));
                    err.set_cause(py, Some(e));
                    err
                }
            };
            *slot = Some(err);
            f64::INFINITY
        })
    })
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(triangulate_arrays, m)?)?;
    Ok(())
}
