//! GeoJSON in (RFC 7946, and the older `crs` member tolerated): `Polygon` and `MultiPolygon`
//! rings become closed segments, the first ring of each polygon its outline and the others its
//! holes (whatever their orientation: many files wind them the other way); `LineString` and
//! `MultiLineString` become constraint segments; `Point` and `MultiPoint` become vertices;
//! a `GeometryCollection` is read through. Coordinates are kept as given (longitude, latitude
//! in degrees for RFC 7946 files). Each feature's polygons form a region whose attribute is
//! the feature's number (1, 2, ...), named by its `name` property (or its `id`); its numeric
//! properties are kept by name ([`Imported::region_values`], cell data in `.vtu`).
//!
//! A point is material if some polygon covers it: inside its outline and in none of its holes
//! (the even–odd count over its rings, so holes that touch or repeat do not matter). A
//! document without polygons (a route, a river network, survey points) is meshed over its
//! convex hull, its lines kept as constraints.

use crate::{decide_faces, Builder, ImportError, ImportOptions, Imported};
use refinery_engine::Point;
use serde_json::Value;

struct Poly {
    rings: Vec<Vec<Point>>,
    feature: usize,
}

#[derive(Default)]
struct Reader {
    b: Builder,
    polys: Vec<Poly>,
    /// LineStrings and Points, added again after the outline (which keeps only the segments
    /// between faces that differ).
    lines: Vec<Vec<Point>>,
    points: Vec<Point>,
    skipped: Vec<String>,
}

pub fn import(text: &str, opts: &ImportOptions) -> Result<Imported, ImportError> {
    let v: Value = serde_json::from_str(text).map_err(|e| ImportError(format!("geojson: {e}")))?;
    let mut r = Reader::default();
    let mut out = Imported {
        units: Some("degrees (longitude, latitude)".into()),
        ..Default::default()
    };
    match v.get("type").and_then(Value::as_str) {
        Some("FeatureCollection") => {
            let feats = v.get("features").and_then(Value::as_array).ok_or_else(|| {
                ImportError("geojson: a FeatureCollection without 'features'".into())
            })?;
            for (k, f) in feats.iter().enumerate() {
                r.feature(f, k + 1, &format!("features[{k}]"), &mut out)?;
            }
        }
        Some("Feature") => r.feature(&v, 1, "the feature", &mut out)?,
        Some(_) => r.geometry(&v, 1, "the geometry")?,
        None => return Err(ImportError("geojson: the document has no 'type'".into())),
    }
    for s in r.skipped.drain(..) {
        out.notes.push(s);
    }
    let mut pslg = std::mem::take(&mut r.b.pslg);
    if opts.holes && !pslg.segments.is_empty() && !r.polys.is_empty() {
        let polys = &r.polys;
        decide_faces(&mut pslg, |p| {
            polys
                .iter()
                .rev()
                .find(|poly| {
                    poly.rings
                        .iter()
                        .filter(|ring| crate::winding(ring, p) != 0)
                        .count()
                        % 2
                        == 1
                })
                .map(|poly| poly.feature as f64)
        })?;
        // The constraint lines and points inside the material are the user's: kept.
        let mut b = Builder::of(std::mem::take(&mut pslg));
        for l in &r.lines {
            b.polyline(l, false, 0);
        }
        for &p in &r.points {
            b.vertex(p);
        }
        pslg = b.pslg;
    } else if opts.holes && r.polys.is_empty() {
        // Lines and points bound no material in GeoJSON (only polygons do), even where they
        // cross into loops.
        crate::add_hull(&mut pslg, &mut out.notes);
    }
    out.region_names
        .retain(|(a, _)| pslg.regions.iter().any(|r| r.attribute == *a));
    for (_, values) in &mut out.region_values {
        values.retain(|(a, _)| pslg.regions.iter().any(|r| r.attribute == *a));
    }
    out.region_values.retain(|(_, values)| !values.is_empty());
    out.pslg = pslg;
    Ok(out)
}

impl Reader {
    fn feature(
        &mut self,
        f: &Value,
        number: usize,
        at: &str,
        out: &mut Imported,
    ) -> Result<(), ImportError> {
        let name = f
            .get("properties")
            .and_then(|p| p.get("name"))
            .and_then(Value::as_str)
            .map(str::to_string)
            .or_else(|| {
                f.get("id")
                    .map(|id| id.to_string().trim_matches('"').to_string())
            })
            .unwrap_or_else(|| format!("feature {number}"));
        out.region_names.push((number as f64, name));
        // Its numeric properties, kept with the region (a solver's coefficients, a census).
        if let Some(Value::Object(props)) = f.get("properties") {
            for (k, v) in props {
                let Some(x) = v.as_f64().filter(|x| x.is_finite()) else {
                    continue;
                };
                match out.region_values.iter_mut().find(|(name, _)| name == k) {
                    Some((_, list)) => list.push((number as f64, x)),
                    None => out
                        .region_values
                        .push((k.clone(), vec![(number as f64, x)])),
                }
            }
        }
        match f.get("geometry") {
            Some(Value::Null) | None => Ok(()),
            Some(g) => self.geometry(g, number, &format!("{at}.geometry")),
        }
    }

    fn geometry(&mut self, g: &Value, feature: usize, at: &str) -> Result<(), ImportError> {
        let kind = g
            .get("type")
            .and_then(Value::as_str)
            .ok_or_else(|| ImportError(format!("geojson: {at} has no 'type'")))?;
        let coords = || {
            g.get("coordinates")
                .ok_or_else(|| ImportError(format!("geojson: {at} ({kind}) has no 'coordinates'")))
        };
        match kind {
            "Point" => {
                let p = point(coords()?, &format!("{at}.coordinates"))?;
                self.b.vertex(p);
                self.points.push(p);
            }
            "MultiPoint" => {
                for (i, c) in array(coords()?, at)?.iter().enumerate() {
                    let p = point(c, &format!("{at}.coordinates[{i}]"))?;
                    self.b.vertex(p);
                    self.points.push(p);
                }
            }
            "LineString" => self.line(coords()?, &format!("{at}.coordinates"))?,
            "MultiLineString" => {
                for (i, l) in array(coords()?, at)?.iter().enumerate() {
                    self.line(l, &format!("{at}.coordinates[{i}]"))?;
                }
            }
            "Polygon" => self.polygon(coords()?, feature, &format!("{at}.coordinates"))?,
            "MultiPolygon" => {
                for (i, p) in array(coords()?, at)?.iter().enumerate() {
                    self.polygon(p, feature, &format!("{at}.coordinates[{i}]"))?;
                }
            }
            "GeometryCollection" => {
                let gs = g
                    .get("geometries")
                    .and_then(Value::as_array)
                    .ok_or_else(|| ImportError(format!("geojson: {at} has no 'geometries'")))?;
                for (i, sub) in gs.iter().enumerate() {
                    self.geometry(sub, feature, &format!("{at}.geometries[{i}]"))?;
                }
            }
            other => {
                return Err(ImportError(format!(
                    "geojson: {at} has type '{other}', not a GeoJSON geometry"
                )))
            }
        }
        Ok(())
    }

    fn line(&mut self, c: &Value, at: &str) -> Result<(), ImportError> {
        let pts = points(c, at)?;
        if pts.len() < 2 {
            self.skipped.push(format!(
                "{at}: a LineString of {} position skipped",
                pts.len()
            ));
            return Ok(());
        }
        self.b.polyline(&pts, false, 0);
        self.lines.push(pts);
        Ok(())
    }

    fn polygon(&mut self, c: &Value, feature: usize, at: &str) -> Result<(), ImportError> {
        let mut rings = Vec::new();
        for (i, ring) in array(c, at)?.iter().enumerate() {
            let at = format!("{at}[{i}]");
            let mut pts = points(ring, &at)?;
            pts.dedup();
            if pts.len() > 1 && pts.first() == pts.last() {
                pts.pop();
            }
            if pts.len() < 3 {
                self.skipped.push(format!(
                    "{at}: a ring of {} distinct positions skipped",
                    pts.len()
                ));
                continue;
            }
            self.b.polyline(&pts, true, 0);
            rings.push(pts);
        }
        if !rings.is_empty() {
            self.polys.push(Poly { rings, feature });
        }
        Ok(())
    }
}

fn array<'a>(v: &'a Value, at: &str) -> Result<&'a Vec<Value>, ImportError> {
    v.as_array()
        .ok_or_else(|| ImportError(format!("geojson: {at} is not an array")))
}

fn point(v: &Value, at: &str) -> Result<Point, ImportError> {
    let a = array(v, at)?;
    let x = a.first().and_then(Value::as_f64);
    let y = a.get(1).and_then(Value::as_f64);
    match (x, y) {
        (Some(x), Some(y)) if x.is_finite() && y.is_finite() => Ok(Point::new(x, y)),
        _ => Err(ImportError(format!(
            "geojson: {at} is not a position [x, y]: {}",
            short(v)
        ))),
    }
}

fn points(v: &Value, at: &str) -> Result<Vec<Point>, ImportError> {
    array(v, at)?
        .iter()
        .enumerate()
        .map(|(i, c)| point(c, &format!("{at}[{i}]")))
        .collect()
}

fn short(v: &Value) -> String {
    let s = v.to_string();
    if s.len() > 60 {
        format!(
            "{}...",
            &s[..s.char_indices().nth(57).map_or(s.len(), |c| c.0)]
        )
    } else {
        s
    }
}
