//! DXF in (ASCII, every version from R12's AC1009 back to AC1003 and up to AC1032): the
//! entities of the `ENTITIES` section, and of the blocks an `INSERT` there places (with its
//! position, scale, rotation and rows/columns), become segments:
//! `LINE`; `LWPOLYLINE` and 2D `POLYLINE`/`VERTEX`/`SEQEND` with their bulges (arcs between
//! vertices); `ARC`; `CIRCLE`; `ELLIPSE` (whole or an arc); `SPLINE` (B-spline of any degree,
//! rational or not, by its control points, or its fit points when it has none). Entities
//! drawn in an object coordinate system (`LWPOLYLINE`, `POLYLINE`, `ARC`, `CIRCLE`, `INSERT`:
//! an extrusion direction in groups 210/220/230 and an elevation) are mapped to world
//! coordinates by the DXF reference's arbitrary axis algorithm and seen from above (the
//! world's x and y): an extrusion of (0, 0, −1), common from CAD, mirrors x; a tilted one
//! foreshortens.
//! Each layer becomes a segment marker (1, 2, ... in order of first use; the names are kept).
//! Text, dimensions, hatches, 3D faces and meshes are not geometry to mesh and are skipped
//! (counted in the notes). Holes are decided by nesting: a DXF has no fill.

use crate::{diagonal, flatten, Builder, ImportError, ImportOptions, Imported};
use refinery_engine::Point;
use std::collections::HashMap;

/// The most curves a drawing may expand to (INSERTs multiply their blocks' entities).
const MAX_CURVES: usize = 1_000_000;

/// One entity: its type, its line in the file, and its group codes in order.
#[derive(Clone, Debug)]
struct Entity {
    kind: String,
    line: usize,
    codes: Vec<(i32, String)>,
}

impl Entity {
    fn get(&self, code: i32) -> Option<&str> {
        self.codes
            .iter()
            .find(|(c, _)| *c == code)
            .map(|(_, v)| v.as_str())
    }
    /// The value `v` of group `code` as a finite number; the error names the entity's line.
    fn number(&self, code: i32, v: &str) -> Result<f64, ImportError> {
        v.trim()
            .parse::<f64>()
            .ok()
            .filter(|x| x.is_finite())
            .ok_or_else(|| {
                ImportError(format!(
                    "dxf: line {}: {} group {code} '{}' is not a number",
                    self.line,
                    self.kind,
                    v.trim()
                ))
            })
    }
    fn f(&self, code: i32, default: f64) -> Result<f64, ImportError> {
        match self.get(code) {
            None => Ok(default),
            Some(v) => self.number(code, v),
        }
    }
    fn all(&self, code: i32) -> Result<Vec<f64>, ImportError> {
        self.codes
            .iter()
            .filter(|(c, _)| *c == code)
            .map(|(c, v)| self.number(*c, v))
            .collect()
    }
    fn layer(&self) -> &str {
        self.get(8).map(str::trim).unwrap_or("0")
    }
    /// The extrusion direction (groups 210, 220, 230; default the world's z), unit length.
    fn extrusion(&self) -> Result<[f64; 3], ImportError> {
        let n = [self.f(210, 0.0)?, self.f(220, 0.0)?, self.f(230, 1.0)?];
        let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
        if !(len > 0.0 && len.is_finite()) {
            return Err(ImportError(format!(
                "dxf: line {}: {} has a zero extrusion direction (groups 210, 220, 230)",
                self.line, self.kind
            )));
        }
        Ok([n[0] / len, n[1] / len, n[2] / len])
    }
    /// The entity's object coordinate system seen from above: OCS (x, y) at `elevation` to
    /// the world's (x, y).
    fn ocs(&self, elevation: f64) -> Result<Place, ImportError> {
        Ok(Place::ocs(self.extrusion()?, elevation))
    }
}

fn cross(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

fn unit(a: [f64; 3]) -> [f64; 3] {
    let l = (a[0] * a[0] + a[1] * a[1] + a[2] * a[2]).sqrt();
    [a[0] / l, a[1] / l, a[2] / l]
}

/// The group-code/value pairs of the file, with the line of each code.
fn pairs(text: &str) -> Result<Vec<(usize, i32, String)>, ImportError> {
    if text.starts_with("AutoCAD Binary DXF") {
        return Err(ImportError(
            "dxf: a binary DXF; save it as ASCII DXF (refinery reads ASCII DXF)".into(),
        ));
    }
    let lines: Vec<&str> = text.lines().collect();
    let mut out = Vec::with_capacity(lines.len() / 2);
    let mut i = 0;
    while i + 1 < lines.len() {
        let code = lines[i].trim();
        let code: i32 = code.parse().map_err(|_| {
            ImportError(format!(
                "dxf: line {}: '{}' is not a group code (a DXF is pairs of lines: code, value)",
                i + 1,
                code
            ))
        })?;
        out.push((i + 1, code, lines[i + 1].trim_end_matches('\r').to_string()));
        i += 2;
    }
    Ok(out)
}

/// Splits the pairs of a section into entities (each starts at a group 0).
fn entities(pairs: &[(usize, i32, String)]) -> Vec<Entity> {
    let mut out: Vec<Entity> = Vec::new();
    for (line, code, value) in pairs {
        if *code == 0 {
            out.push(Entity {
                kind: value.trim().to_string(),
                line: *line,
                codes: Vec::new(),
            });
        } else if let Some(e) = out.last_mut() {
            e.codes.push((*code, value.clone()));
        }
    }
    out
}

/// The sections of the file by name: the pairs between `0 SECTION / 2 NAME` and `0 ENDSEC`.
fn sections(pairs: &[(usize, i32, String)]) -> HashMap<String, &[(usize, i32, String)]> {
    let mut out = HashMap::new();
    let mut i = 0;
    while i < pairs.len() {
        if pairs[i].1 == 0 && pairs[i].2.trim() == "SECTION" && i + 1 < pairs.len() {
            let name = pairs[i + 1].2.trim().to_string();
            let start = i + 2;
            let mut j = start;
            while j < pairs.len() && !(pairs[j].1 == 0 && pairs[j].2.trim() == "ENDSEC") {
                j += 1;
            }
            out.insert(name, &pairs[start..j]);
            i = j + 1;
        } else {
            i += 1;
        }
    }
    out
}

/// A placement: world = rotate·scale·local + offset (applied innermost first).
#[derive(Clone, Copy)]
struct Place {
    a: [f64; 6],
}

impl Place {
    const ID: Place = Place {
        a: [1.0, 0.0, 0.0, 1.0, 0.0, 0.0],
    };
    /// The arbitrary axis algorithm (DXF reference, "Object Coordinate Systems"): for the
    /// unit extrusion `n`, the OCS x axis is Wy × n when n is within 1/64 of the world's z in
    /// both x and y, else Wz × n; its y axis is n × x. A point (x, y) at `elevation` is
    /// x·Ax + y·Ay + elevation·n in the world; the map keeps its world x and y.
    fn ocs(n: [f64; 3], elevation: f64) -> Place {
        if n == [0.0, 0.0, 1.0] && elevation == 0.0 {
            return Place::ID;
        }
        let w = if n[0].abs() < 1.0 / 64.0 && n[1].abs() < 1.0 / 64.0 {
            [0.0, 1.0, 0.0]
        } else {
            [0.0, 0.0, 1.0]
        };
        let ax = unit(cross(w, n));
        let ay = unit(cross(n, ax));
        Place {
            a: [
                ax[0],
                ay[0],
                ax[1],
                ay[1],
                elevation * n[0],
                elevation * n[1],
            ],
        }
    }
    /// The largest factor by which the map stretches a length (its largest singular value).
    fn stretch(&self) -> f64 {
        let [a, b, c, d, _, _] = self.a;
        let f = a * a + b * b + c * c + d * d;
        let det = a * d - b * c;
        ((f + (f * f - 4.0 * det * det).max(0.0).sqrt()) / 2.0).sqrt()
    }
    fn apply(&self, p: Point) -> Point {
        let a = &self.a;
        Point::new(
            a[0] * p.x + a[1] * p.y + a[4],
            a[2] * p.x + a[3] * p.y + a[5],
        )
    }
    /// `self` after `inner` (inner applied first).
    fn then(&self, inner: &Place) -> Place {
        let (o, i) = (&self.a, &inner.a);
        Place {
            a: [
                o[0] * i[0] + o[1] * i[2],
                o[0] * i[1] + o[1] * i[3],
                o[2] * i[0] + o[3] * i[2],
                o[2] * i[1] + o[3] * i[3],
                o[0] * i[4] + o[1] * i[5] + o[4],
                o[2] * i[4] + o[3] * i[5] + o[5],
            ],
        }
    }
}

/// A polyline of the drawing, in world coordinates, with its layer.
struct Piece {
    pts: Vec<Point>,
    closed: bool,
    layer: String,
}

/// Curves are kept exact until the drawing's size is known: each is flattened afterwards.
enum Curve {
    Poly(Vec<(Point, f64)>, bool),
    Arc(Point, f64, f64, f64),
    /// Centre, major and minor axis vectors, start parameter, sweep.
    Ellipse(Point, Point, Point, f64, f64),
    Spline(usize, Vec<f64>, Vec<Point>, Vec<f64>, bool),
}

struct Reader<'a> {
    /// Each block's entities and its base point (group 10 of `BLOCK`).
    blocks: HashMap<String, (Vec<Entity>, Point)>,
    /// Each curve in its own coordinates, the placement to the world's, its layer.
    curves: Vec<(Curve, Place, String)>,
    skipped: HashMap<String, usize>,
    depth: usize,
    _p: std::marker::PhantomData<&'a ()>,
}

pub fn import(text: &str, opts: &ImportOptions) -> Result<Imported, ImportError> {
    let pairs = pairs(text.trim_start_matches('\u{feff}'))?;
    let secs = sections(&pairs);
    let ents = secs
        .get("ENTITIES")
        .ok_or_else(|| ImportError("dxf: the file has no ENTITIES section".into()))?;
    let mut r = Reader {
        blocks: HashMap::new(),
        curves: Vec::new(),
        skipped: HashMap::new(),
        depth: 0,
        _p: std::marker::PhantomData,
    };
    if let Some(b) = secs.get("BLOCKS") {
        let mut name: Option<String> = None;
        let mut base = Point::new(0.0, 0.0);
        let mut body = Vec::new();
        for e in entities(b) {
            match e.kind.as_str() {
                "BLOCK" => {
                    name = e.get(2).map(|s| s.trim().to_string());
                    base = Point::new(e.f(10, 0.0)?, e.f(20, 0.0)?);
                    body.clear();
                }
                "ENDBLK" => {
                    if let Some(n) = name.take() {
                        r.blocks.insert(n, (std::mem::take(&mut body), base));
                    }
                }
                _ => body.push(e),
            }
        }
    }
    let list = entities(ents);
    r.read(&list, &Place::ID)?;
    let mut out = Imported {
        units: units(secs.get("HEADER").copied()),
        ..Default::default()
    };
    // Flatten with a tolerance relative to the drawing's size.
    let mut pieces: Vec<Piece> = Vec::new();
    let boxes: Vec<Vec<Point>> = r.curves.iter().map(|(c, pl, _)| bounds(c, pl)).collect();
    let tol = opts.tolerance * diagonal(boxes.iter().map(Vec::as_slice));
    for (c, pl, layer) in &r.curves {
        // Curves are flattened in their own coordinates: the tolerance divided by the most the
        // placement stretches (a block's scale; an OCS seen from above only shortens).
        let stretch = pl.stretch();
        let local = if stretch.is_finite() && stretch > 0.0 {
            tol / stretch
        } else {
            tol
        };
        let (pts, closed) = flatten_curve(c, local);
        let pts: Vec<Point> = pts.into_iter().map(|p| pl.apply(p)).collect();
        pieces.push(Piece {
            pts,
            closed,
            layer: layer.clone(),
        });
    }
    let mut layers: Vec<String> = Vec::new();
    // CAD pieces meet up to rounding (an ARC's computed ends, a LINE's written ones).
    let mut b = Builder::snapping(1e-7 * diagonal(pieces.iter().map(|p| p.pts.as_slice())));
    for p in &pieces {
        let k = match layers.iter().position(|l| *l == p.layer) {
            Some(k) => k,
            None => {
                layers.push(p.layer.clone());
                layers.len() - 1
            }
        };
        b.polyline(&p.pts, p.closed && p.pts.len() >= 3, (k + 1) as i32);
    }
    out.marker_names = layers
        .into_iter()
        .enumerate()
        .map(|(k, l)| ((k + 1) as i32, l))
        .collect();
    let mut skipped: Vec<_> = r.skipped.into_iter().collect();
    skipped.sort();
    for (kind, n) in skipped {
        out.notes
            .push(format!("{n} {kind} skipped (not geometry to mesh)"));
    }
    let mut pslg = b.pslg;
    if opts.holes && !pslg.segments.is_empty() {
        crate::nesting_holes(&mut pslg, &mut out.notes)?;
    }
    out.pslg = pslg;
    Ok(out)
}

fn units(header: Option<&[(usize, i32, String)]>) -> Option<String> {
    let h = header?;
    let i = h
        .iter()
        .position(|(_, c, v)| *c == 9 && v.trim() == "$INSUNITS")?;
    let code: i32 = h.get(i + 1)?.2.trim().parse().ok()?;
    let name = match code {
        1 => "in",
        2 => "ft",
        4 => "mm",
        5 => "cm",
        6 => "m",
        7 => "km",
        8 => "microinches",
        9 => "mils",
        10 => "yd",
        13 => "µm",
        14 => "dm",
        _ => return None,
    };
    Some(name.to_string())
}

impl Reader<'_> {
    fn skip(&mut self, kind: &str) {
        *self.skipped.entry(kind.to_string()).or_default() += 1;
    }

    fn read(&mut self, list: &[Entity], place: &Place) -> Result<(), ImportError> {
        let mut i = 0;
        while i < list.len() {
            if self.curves.len() > MAX_CURVES {
                return Err(ImportError(format!(
                    "dxf: line {}: the drawing expands to more than {MAX_CURVES} entities (INSERTs of blocks with rows and columns, nested)",
                    list[i].line
                )));
            }
            let e = &list[i];
            let layer = e.layer().to_string();
            match e.kind.as_str() {
                "LINE" => {
                    let a = Point::new(e.f(10, 0.0)?, e.f(20, 0.0)?);
                    let b = Point::new(e.f(11, 0.0)?, e.f(21, 0.0)?);
                    self.curves
                        .push((Curve::Poly(vec![(a, 0.0), (b, 0.0)], false), *place, layer));
                }
                "LWPOLYLINE" => {
                    let closed = e.f(70, 0.0)? as i64 & 1 == 1;
                    let mut verts: Vec<(Point, f64)> = Vec::new();
                    let mut x = None;
                    for (c, v) in &e.codes {
                        let num = || e.number(*c, v);
                        match c {
                            10 => x = Some(num()?),
                            20 => verts.push((Point::new(x.take().unwrap_or(0.0), num()?), 0.0)),
                            42 => {
                                if let Some(last) = verts.last_mut() {
                                    last.1 = num()?;
                                }
                            }
                            _ => {}
                        }
                    }
                    let ocs = e.ocs(e.f(38, 0.0)?)?;
                    self.curves
                        .push((Curve::Poly(verts, closed), place.then(&ocs), layer));
                }
                "POLYLINE" => {
                    let flags = e.f(70, 0.0)? as i64;
                    let mut verts = Vec::new();
                    let mut j = i + 1;
                    while j < list.len() && list[j].kind == "VERTEX" {
                        let v = &list[j];
                        let vf = v.f(70, 0.0)? as i64;
                        // Spline frame control points (16) and polyface records (128 without 64).
                        if vf & 16 == 0 && !(vf & 128 != 0 && vf & 64 == 0) {
                            verts.push((Point::new(v.f(10, 0.0)?, v.f(20, 0.0)?), v.f(42, 0.0)?));
                        }
                        j += 1;
                    }
                    if j < list.len() && list[j].kind == "SEQEND" {
                        j += 1;
                    }
                    if flags & (16 | 64) != 0 {
                        self.skip("polygon or polyface meshes");
                    } else if flags & 8 != 0 {
                        // A 3D polyline: its vertices are world points.
                        self.curves
                            .push((Curve::Poly(verts, flags & 1 == 1), *place, layer));
                    } else {
                        // A 2D polyline: its elevation is the z of its own group 10.
                        let ocs = e.ocs(e.f(30, 0.0)?)?;
                        self.curves.push((
                            Curve::Poly(verts, flags & 1 == 1),
                            place.then(&ocs),
                            layer,
                        ));
                    }
                    i = j;
                    continue;
                }
                "ARC" => {
                    let c = Point::new(e.f(10, 0.0)?, e.f(20, 0.0)?);
                    let (r, a0, a1) = (e.f(40, 0.0)?, e.f(50, 0.0)?, e.f(51, 360.0)?);
                    let mut sweep = (a1 - a0).rem_euclid(360.0);
                    if sweep == 0.0 {
                        sweep = 360.0;
                    }
                    self.curves.push((
                        Curve::Arc(c, r, a0.to_radians(), sweep.to_radians()),
                        place.then(&e.ocs(e.f(30, 0.0)?)?),
                        layer,
                    ));
                }
                "CIRCLE" => {
                    let c = Point::new(e.f(10, 0.0)?, e.f(20, 0.0)?);
                    self.curves.push((
                        Curve::Arc(c, e.f(40, 0.0)?, 0.0, std::f64::consts::TAU),
                        place.then(&e.ocs(e.f(30, 0.0)?)?),
                        layer,
                    ));
                }
                "ELLIPSE" => {
                    // Centre and major axis are world points and vectors; the minor axis is
                    // the extrusion × the major, times the ratio (seen from above).
                    let c = Point::new(e.f(10, 0.0)?, e.f(20, 0.0)?);
                    let u3 = [e.f(11, 1.0)?, e.f(21, 0.0)?, e.f(31, 0.0)?];
                    let ratio = e.f(40, 1.0)?;
                    let v3 = cross(e.extrusion()?, u3);
                    let u = Point::new(u3[0], u3[1]);
                    let v = Point::new(ratio * v3[0], ratio * v3[1]);
                    let (t0, t1) = (e.f(41, 0.0)?, e.f(42, std::f64::consts::TAU)?);
                    let mut sweep = (t1 - t0).rem_euclid(std::f64::consts::TAU);
                    if sweep < 1e-12 {
                        sweep = std::f64::consts::TAU;
                    }
                    self.curves
                        .push((Curve::Ellipse(c, u, v, t0, sweep), *place, layer));
                }
                "SPLINE" => {
                    let flags = e.f(70, 0.0)? as i64;
                    let degree = e.f(71, 3.0)? as usize;
                    let knots = e.all(40)?;
                    let weights = e.all(41)?;
                    let (xs, ys) = (e.all(10)?, e.all(20)?);
                    let ctrl: Vec<Point> = xs
                        .iter()
                        .zip(&ys)
                        .map(|(&x, &y)| Point::new(x, y))
                        .collect();
                    if ctrl.is_empty() {
                        let (fx, fy) = (e.all(11)?, e.all(21)?);
                        let fit: Vec<(Point, f64)> = fx
                            .iter()
                            .zip(&fy)
                            .map(|(&x, &y)| (Point::new(x, y), 0.0))
                            .collect();
                        self.curves
                            .push((Curve::Poly(fit, flags & 1 == 1), *place, layer));
                    } else {
                        self.curves.push((
                            Curve::Spline(degree, knots, ctrl, weights, flags & 1 == 1),
                            *place,
                            layer,
                        ));
                    }
                }
                "INSERT" => self.insert(e, place)?,
                "VERTEX" | "SEQEND" => {}
                other => self.skip(other),
            }
            i += 1;
        }
        Ok(())
    }

    fn insert(&mut self, e: &Entity, place: &Place) -> Result<(), ImportError> {
        let name = e.get(2).map(str::trim).unwrap_or("").to_string();
        let Some((body, base)) = self.blocks.get(&name).cloned() else {
            return Err(ImportError(format!(
                "dxf: line {}: INSERT of block '{name}', which the BLOCKS section does not define",
                e.line
            )));
        };
        if self.depth > 16 {
            return Err(ImportError(format!(
                "dxf: line {}: blocks nested more than 16 deep (block '{name}' inserts itself?)",
                e.line
            )));
        }
        let at = Point::new(e.f(10, 0.0)?, e.f(20, 0.0)?);
        let (sx, sy) = (e.f(41, 1.0)?, e.f(42, 1.0)?);
        let rot = e.f(50, 0.0)?.to_radians();
        let (cols, rows) = (
            e.f(70, 1.0)?.max(1.0) as usize,
            e.f(71, 1.0)?.max(1.0) as usize,
        );
        let (dc, dr) = (e.f(44, 0.0)?, e.f(45, 0.0)?);
        let (s, c) = rot.sin_cos();
        // The insertion point and the block's axes are in the INSERT's OCS.
        let ocs = e.ocs(e.f(30, 0.0)?)?;
        for row in 0..rows.min(1000) {
            for col in 0..cols.min(1000) {
                // The block's base point goes to the insertion point (plus the cell's offset).
                let off = Point::new(col as f64 * dc, row as f64 * dr);
                let local = Place {
                    a: [
                        c * sx,
                        -s * sy,
                        s * sx,
                        c * sy,
                        at.x + c * off.x - s * off.y,
                        at.y + s * off.x + c * off.y,
                    ],
                };
                let local = ocs.then(&local);
                let to_base = Place {
                    a: [1.0, 0.0, 0.0, 1.0, -base.x, -base.y],
                };
                self.depth += 1;
                let r = self.read(&body, &place.then(&local).then(&to_base));
                self.depth -= 1;
                r?;
            }
        }
        Ok(())
    }
}

/// Points bounding a curve (before its placement is applied: the placement maps them).
fn bounds(c: &Curve, pl: &Place) -> Vec<Point> {
    let pts: Vec<Point> = match c {
        Curve::Poly(v, _) => v.iter().map(|p| p.0).collect(),
        Curve::Arc(c, r, _, _) => vec![Point::new(c.x - r, c.y - r), Point::new(c.x + r, c.y + r)],
        Curve::Ellipse(c, u, v, _, _) => {
            let r = (u.x * u.x + u.y * u.y)
                .sqrt()
                .max((v.x * v.x + v.y * v.y).sqrt());
            vec![Point::new(c.x - r, c.y - r), Point::new(c.x + r, c.y + r)]
        }
        Curve::Spline(_, _, ctrl, _, _) => ctrl.clone(),
    };
    pts.into_iter().map(|p| pl.apply(p)).collect()
}

fn flatten_curve(c: &Curve, tol: f64) -> (Vec<Point>, bool) {
    match c {
        Curve::Poly(v, closed) => {
            let mut out = Vec::new();
            if let Some(&(p0, _)) = v.first() {
                out.push(p0);
            }
            let n = v.len();
            let m = if *closed { n } else { n.saturating_sub(1) };
            for i in 0..m {
                let (a, bulge) = v[i];
                let b = v[(i + 1) % n].0;
                flatten::bulge(a, b, bulge, tol, &mut out);
            }
            if *closed && out.len() > 1 && out.first() == out.last() {
                out.pop();
            }
            out.dedup();
            (out, *closed)
        }
        Curve::Arc(c, r, a0, sweep) => {
            let u = Point::new(*r, 0.0);
            let v = Point::new(0.0, *r);
            if (*sweep - std::f64::consts::TAU).abs() < 1e-12 {
                (flatten::full_ellipse(*c, u, v, tol), true)
            } else {
                let mut out = vec![Point::new(c.x + r * a0.cos(), c.y + r * a0.sin())];
                flatten::ellipse(*c, u, v, *a0, *sweep, tol, &mut out);
                (out, false)
            }
        }
        Curve::Ellipse(c, u, v, t0, sweep) => {
            let v = *v;
            if (*sweep - std::f64::consts::TAU).abs() < 1e-12 {
                (flatten::full_ellipse(*c, *u, v, tol), true)
            } else {
                let (s, k) = t0.sin_cos();
                let mut out = vec![Point::new(c.x + k * u.x + s * v.x, c.y + k * u.y + s * v.y)];
                flatten::ellipse(*c, *u, v, *t0, *sweep, tol, &mut out);
                (out, false)
            }
        }
        Curve::Spline(degree, knots, ctrl, weights, closed) => {
            let mut pts = flatten::bspline(*degree, knots, ctrl, weights, tol);
            pts.dedup();
            let closed = *closed || (pts.len() > 2 && pts.first() == pts.last());
            if closed && pts.len() > 1 && pts.first() == pts.last() {
                pts.pop();
            }
            (pts, closed)
        }
    }
}
