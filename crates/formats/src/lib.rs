//! Geometry in and meshes out for the Refinery mesher.
//!
//! **In**: an SVG drawing, a DXF file or a GeoJSON document becomes the engine's [`Pslg`]
//! (one module per format; the app, the CLI and the JavaScript API call [`import`]). Curves
//! are flattened to a tolerance relative to the drawing's size, the points kept on the curve;
//! where segments cross, the engine splits them (§1: the input is closed under intersection).
//! Which closed faces are holes is decided from the format's own rule — SVG's `fill-rule`,
//! GeoJSON's rings, nesting for DXF — through [`refinery_engine::faces`], and written as hole
//! points, so the result is an ordinary PSLG (Triangle can mesh its `.poly` too).
//!
//! **Out**: gmsh's `.msh` (4.1 and 2.2) and VTK's `.vtu` ([`msh`], [`vtu`]), with segment
//! markers and region attributes as physical groups and cell data.

use refinery_engine::{Point, Pslg};

mod dxf;
mod flatten;
mod geojson;
pub mod msh;
mod svg;
pub mod vtu;

/// The formats [`import`] reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Svg,
    Dxf,
    GeoJson,
}

impl Format {
    /// The format a file name's extension names (`.svg`, `.dxf`, `.geojson` or `.json`).
    pub fn of_name(name: &str) -> Option<Format> {
        let ext = name.rsplit_once('.')?.1.to_ascii_lowercase();
        match ext.as_str() {
            "svg" => Some(Format::Svg),
            "dxf" => Some(Format::Dxf),
            "geojson" | "json" => Some(Format::GeoJson),
            _ => None,
        }
    }

    /// The format a name in the parameters' vocabulary gives (`svg`, `dxf`, `geojson`).
    pub fn parse(s: &str) -> Result<Format, String> {
        match s.to_ascii_lowercase().as_str() {
            "svg" => Ok(Format::Svg),
            "dxf" => Ok(Format::Dxf),
            "geojson" | "json" => Ok(Format::GeoJson),
            other => Err(format!(
                "format '{other}' is not one refinery reads (svg, dxf, geojson, poly, node)"
            )),
        }
    }

    /// The format a text looks like, from its first characters.
    pub fn sniff(text: &str) -> Option<Format> {
        let t = text.trim_start_matches('\u{feff}').trim_start();
        if t.starts_with('<') {
            return t.contains("<svg").then_some(Format::Svg);
        }
        if t.starts_with('{') {
            return Some(Format::GeoJson);
        }
        let mut lines = t.lines().map(str::trim);
        match (lines.next(), lines.next()) {
            (Some("0"), Some("SECTION")) | (Some("999"), _) => Some(Format::Dxf),
            _ => None,
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Format::Svg => "svg",
            Format::Dxf => "dxf",
            Format::GeoJson => "geojson",
        }
    }
}

/// How curves are flattened and holes decided.
#[derive(Clone, Debug, PartialEq)]
pub struct ImportOptions {
    /// The largest distance between a curve and the chords that replace it, as a fraction of
    /// the drawing's bounding-box diagonal (default 0.001). Vertices lie on the curve.
    pub tolerance: f64,
    /// Decide holes from the format's rule (`true`, the default) or leave the PSLG without
    /// hole points.
    pub holes: bool,
}

impl Default for ImportOptions {
    fn default() -> Self {
        ImportOptions {
            tolerance: 1e-3,
            holes: true,
        }
    }
}

/// A drawing read into a PSLG.
#[derive(Clone, Debug, Default)]
pub struct Imported {
    pub pslg: Pslg,
    /// What the importer did that a user should know (skipped entities, units, fallbacks).
    pub notes: Vec<String>,
    /// Names of segment markers (marker, name): DXF layers.
    pub marker_names: Vec<(i32, String)>,
    /// Names of region attributes (attribute, name): GeoJSON features, SVG elements.
    pub region_names: Vec<(f64, String)>,
    /// Numbers the regions carry besides their attribute, by name (GeoJSON features' numeric
    /// properties): `(property, [(attribute, value)])`; `.vtu` writes each as cell data.
    pub region_values: Vec<(String, Vec<(f64, f64)>)>,
    /// The unit of the coordinates, where the file says (`mm`, `in`, `px`, degrees...).
    pub units: Option<String>,
}

/// An import error: what and where (an element, an entity and its line, a JSON path).
#[derive(Clone, Debug, PartialEq)]
pub struct ImportError(pub String);

impl std::fmt::Display for ImportError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for ImportError {}

/// Reads `text` in `format` into a PSLG.
pub fn import(text: &str, format: Format, opts: &ImportOptions) -> Result<Imported, ImportError> {
    if !(opts.tolerance.is_finite() && opts.tolerance > 0.0 && opts.tolerance < 0.5) {
        return Err(ImportError(format!(
            "the flattening tolerance {} is not a fraction of the drawing's size between 0 and 0.5",
            opts.tolerance
        )));
    }
    let mut out = match format {
        Format::Svg => svg::import(text, opts)?,
        Format::Dxf => dxf::import(text, opts)?,
        Format::GeoJson => geojson::import(text, opts)?,
    };
    if out.pslg.vertices.is_empty() {
        return Err(ImportError(format!(
            "the {} file has no geometry refinery reads{}",
            format.name(),
            match format {
                Format::Svg => " (path, polygon, polyline, rect, circle, ellipse, line)",
                Format::Dxf =>
                    " (LINE, LWPOLYLINE, POLYLINE, ARC, CIRCLE, ELLIPSE, SPLINE, INSERT)",
                Format::GeoJson => " (Polygon, MultiPolygon, LineString, MultiLineString, Point)",
            }
        )));
    }
    out.pslg.segment_markers.resize(out.pslg.segments.len(), 0);
    Ok(out)
}

/// Builds a PSLG from polylines, merging vertices that coincide exactly.
#[derive(Default)]
pub(crate) struct Builder {
    pub pslg: Pslg,
    index: std::collections::HashMap<(u64, u64), usize>,
    /// Vertices nearer than this are one (0: only equal ones); a grid of cells this wide.
    snap: f64,
    grid: std::collections::HashMap<(i64, i64), Vec<usize>>,
}

impl Builder {
    /// A builder that goes on from `pslg` (its vertices found again when repeated).
    pub fn of(pslg: Pslg) -> Builder {
        let mut b = Builder::default();
        for (i, p) in pslg.vertices.iter().enumerate() {
            b.index
                .insert(((p.x + 0.0).to_bits(), (p.y + 0.0).to_bits()), i);
        }
        b.pslg = pslg;
        b
    }

    /// A builder that joins vertices within `snap` of each other (the ends of CAD pieces
    /// that meet up to rounding).
    pub fn snapping(snap: f64) -> Builder {
        Builder {
            snap,
            ..Default::default()
        }
    }

    pub fn vertex(&mut self, p: Point) -> usize {
        let key = ((p.x + 0.0).to_bits(), (p.y + 0.0).to_bits());
        if let Some(&i) = self.index.get(&key) {
            return i;
        }
        let n = self.pslg.vertices.len();
        // (Beyond 2^52 snap widths from the origin the grid's cells would not fit an i64.)
        if self.snap > 0.0 && (p.x / self.snap).abs() < 4.5e15 && (p.y / self.snap).abs() < 4.5e15 {
            let cell = (
                (p.x / self.snap).floor() as i64,
                (p.y / self.snap).floor() as i64,
            );
            for dx in -1..=1 {
                for dy in -1..=1 {
                    if let Some(list) = self.grid.get(&(cell.0 + dx, cell.1 + dy)) {
                        for &i in list {
                            let q = self.pslg.vertices[i];
                            if (q.x - p.x).hypot(q.y - p.y) <= self.snap {
                                self.index.insert(key, i);
                                return i;
                            }
                        }
                    }
                }
            }
            self.grid.entry(cell).or_default().push(n);
        }
        self.index.insert(key, n);
        self.pslg.vertices.push(p);
        n
    }

    /// Adds the segments of a polyline (closed: back to its first point too) with a marker.
    /// Repeated points are skipped; returns the number of segments added.
    pub fn polyline(&mut self, pts: &[Point], closed: bool, marker: i32) -> usize {
        let ids: Vec<usize> = pts.iter().map(|&p| self.vertex(p)).collect();
        let mut added = 0;
        let n = ids.len();
        let m = if closed { n } else { n.saturating_sub(1) };
        for i in 0..m {
            let (a, b) = (ids[i], ids[(i + 1) % n]);
            if a != b {
                self.pslg.segments.push([a, b]);
                self.pslg.segment_markers.push(marker);
                added += 1;
            }
        }
        added
    }
}

/// The winding number of the closed polygon `ring` around `p` (Sunday's crossing rule).
pub(crate) fn winding(ring: &[Point], p: Point) -> i32 {
    let mut w = 0;
    let n = ring.len();
    for i in 0..n {
        let (a, b) = (ring[i], ring[(i + 1) % n]);
        let side = (b.x - a.x) * (p.y - a.y) - (p.x - a.x) * (b.y - a.y);
        if a.y <= p.y {
            if b.y > p.y && side > 0.0 {
                w += 1;
            }
        } else if b.y <= p.y && side < 0.0 {
            w -= 1;
        }
    }
    w
}

/// Bounding-box diagonal of a set of polylines (1 if empty or a point).
pub(crate) fn diagonal<'a>(polys: impl Iterator<Item = &'a [Point]>) -> f64 {
    let (mut lo, mut hi) = (
        Point::new(f64::INFINITY, f64::INFINITY),
        Point::new(f64::NEG_INFINITY, f64::NEG_INFINITY),
    );
    for p in polys.flatten() {
        lo = Point::new(lo.x.min(p.x), lo.y.min(p.y));
        hi = Point::new(hi.x.max(p.x), hi.y.max(p.y));
    }
    let d = ((hi.x - lo.x).powi(2) + (hi.y - lo.y).powi(2)).sqrt();
    if d.is_finite() && d > 0.0 {
        d
    } else {
        1.0
    }
}

/// Holes by nesting (as hole points in `pslg`). A drawing whose outlines enclose nothing
/// (open strokes only) is meshed over its convex hull instead, its lines kept as
/// constraints ([`add_hull`]); too few vertices is not an error here.
pub(crate) fn nesting_holes(pslg: &mut Pslg, notes: &mut Vec<String>) -> Result<(), ImportError> {
    use refinery_engine::InputError as E;
    match refinery_engine::faces::holes_by_nesting(pslg) {
        Ok(h) => pslg.holes = h,
        Err(E::EmptyDomain) => add_hull(pslg, notes),
        Err(E::TooFewVertices { .. } | E::AllCollinear { .. }) => {}
        Err(e) => return Err(ImportError(format!("finding the holes: {e}"))),
    }
    Ok(())
}

/// Makes the convex hull of `pslg`'s vertices its domain: the hull's edges become segments
/// (marker 0, through every vertex on the hull), the drawing's own segments stay as
/// constraints inside. For drawings of lines and points only, which bound no area.
pub(crate) fn add_hull(pslg: &mut Pslg, notes: &mut Vec<String>) {
    use refinery_engine::geometry::orient2d;
    let mut idx: Vec<usize> = (0..pslg.vertices.len()).collect();
    let v = &pslg.vertices;
    idx.sort_by(|&i, &j| v[i].x.total_cmp(&v[j].x).then(v[i].y.total_cmp(&v[j].y)));
    idx.dedup_by(|a, b| v[*a] == v[*b]);
    if idx.len() < 3 {
        return;
    }
    // Andrew's monotone chain, keeping the vertices on the hull's edges (exact orientation).
    let mut hull: Vec<usize> = Vec::new();
    for pass in 0..2 {
        let start = hull.len();
        let order: Vec<usize> = if pass == 0 {
            idx.clone()
        } else {
            idx.iter().rev().copied().collect()
        };
        for &i in &order {
            while hull.len() >= start + 2
                && orient2d(v[hull[hull.len() - 2]], v[hull[hull.len() - 1]], v[i]) < 0.0
            {
                hull.pop();
            }
            hull.push(i);
        }
        hull.pop();
    }
    if hull.len() < 3 {
        return; // all on one line: nothing to mesh, the engine says so
    }
    let n = hull.len();
    let have: std::collections::HashSet<(usize, usize)> = pslg
        .segments
        .iter()
        .map(|&[a, b]| (a.min(b), a.max(b)))
        .collect();
    pslg.segment_markers.resize(pslg.segments.len(), 0);
    let before = pslg.segments.len();
    for k in 0..n {
        let (a, b) = (hull[k], hull[(k + 1) % n]);
        if !have.contains(&(a.min(b), a.max(b))) {
            pslg.segments.push([a, b]);
            pslg.segment_markers.push(0);
        }
    }
    let added = pslg.segments.len() - before;
    notes.push(format!(
        "the drawing encloses no area (lines and points only): its convex hull is meshed \
         ({added} edges added as segments), the lines kept as constraints"
    ));
}

/// The outline of the drawing's material (see [`refinery_engine::faces::outline`]):
/// `classify` says of a point inside each face whether it is filled (`Some(attribute)`) or a
/// hole (`None`); segments inside one material or one hole are dropped.
pub(crate) fn decide_faces(
    pslg: &mut Pslg,
    classify: impl Fn(Point) -> Option<f64>,
) -> Result<(), ImportError> {
    *pslg = refinery_engine::faces::outline(pslg, classify)
        .map_err(|e| ImportError(format!("finding the outline: {e}")))?;
    Ok(())
}
