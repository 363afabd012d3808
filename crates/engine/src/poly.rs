//! Triangle's text formats: reading `.poly` and `.node`, writing `.node`, `.ele` and `.poly`.
//!
//! These work on strings; reading and writing files is the caller's business (the engine
//! does no I/O). Errors name the line (1-based) and what was expected there.

use crate::geometry::Point;
use crate::mesh::{Mesh, NONE};
use crate::pslg::{Pslg, Region};
use crate::refine::{Refiner, VertexKind};
use std::fmt::Write as _;

/// A syntax or consistency error in a Triangle file.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error("line {line}: {message}")]
pub struct ParseError {
    /// 1-based line number in the file (0 if the file ended early).
    pub line: usize,
    pub message: String,
}

/// What was read from a `.poly` or `.node` file, with the numbering it used.
#[derive(Clone, Debug, PartialEq)]
pub struct PolyFile {
    pub pslg: Pslg,
    /// The number of the first vertex (0 or 1).
    pub base: usize,
    /// Vertex attributes as read (`n_attributes` per vertex).
    pub n_attributes: usize,
    pub attributes: Vec<f64>,
    /// The line each vertex and segment was read from (for error messages).
    pub vertex_lines: Vec<usize>,
    pub segment_lines: Vec<usize>,
    /// True if the `.poly` file had no vertices (they are in a separate `.node`).
    pub needs_node_file: bool,
}

struct Lines<'a> {
    it: std::iter::Enumerate<std::str::Lines<'a>>,
    last: usize,
}

impl<'a> Lines<'a> {
    fn new(s: &'a str) -> Self {
        Lines {
            it: s.lines().enumerate(),
            last: 0,
        }
    }
    /// The next line with content, as (line number, tokens without comments).
    fn next(&mut self, what: &str) -> Result<(usize, Vec<&'a str>), ParseError> {
        for (i, raw) in self.it.by_ref() {
            let l = raw.split('#').next().unwrap_or("").trim();
            if l.is_empty() {
                continue;
            }
            self.last = i + 1;
            return Ok((i + 1, l.split_whitespace().collect()));
        }
        Err(ParseError {
            line: self.last,
            message: format!("the file ended where {what} was expected"),
        })
    }
    fn next_opt(&mut self) -> Option<(usize, Vec<&'a str>)> {
        self.next("").ok()
    }
}

fn num(tok: Option<&&str>, line: usize, what: &str) -> Result<f64, ParseError> {
    let t = tok.ok_or_else(|| ParseError {
        line,
        message: format!("{what} is missing"),
    })?;
    let v: f64 = t.parse().map_err(|_| ParseError {
        line,
        message: format!("{what} '{t}' is not a number"),
    })?;
    if !v.is_finite() {
        return Err(ParseError {
            line,
            message: format!("{what} '{t}' is not a finite number"),
        });
    }
    Ok(v)
}

fn count(tok: Option<&&str>, line: usize, what: &str, max: usize) -> Result<usize, ParseError> {
    let t = tok.ok_or_else(|| ParseError {
        line,
        message: format!("{what} is missing"),
    })?;
    let v: i64 = t.parse().map_err(|_| ParseError {
        line,
        message: format!("{what} '{t}' is not a whole number"),
    })?;
    if v < 0 || v as u64 > max as u64 {
        return Err(ParseError {
            line,
            message: format!("{what} {v} is out of range (0 to {max})"),
        });
    }
    Ok(v as usize)
}

/// Largest count accepted in a header (guards against absurd allocations).
pub const MAX_ITEMS: usize = 50_000_000;

fn read_vertices(
    lines: &mut Lines,
    out: &mut PolyFile,
    header_line: usize,
    header: &[&str],
) -> Result<(), ParseError> {
    let n = count(
        header.first(),
        header_line,
        "the number of vertices",
        MAX_ITEMS,
    )?;
    if let Some(d) = header.get(1) {
        if *d != "2" {
            return Err(ParseError {
                line: header_line,
                message: format!("dimension must be 2, not {d}"),
            });
        }
    }
    let na = match header.get(2) {
        Some(_) => count(header.get(2), header_line, "the number of attributes", 1000)?,
        None => 0,
    };
    let nm = match header.get(3) {
        Some(_) => count(
            header.get(3),
            header_line,
            "the number of boundary markers",
            1,
        )?,
        None => 0,
    };
    out.n_attributes = na;
    for i in 0..n {
        let (ln, t) = lines.next(&format!("vertex {} of {n}", i + 1))?;
        let id = count(t.first(), ln, "the vertex number", usize::MAX / 2)?;
        if i == 0 {
            if id > 1 {
                return Err(ParseError {
                    line: ln,
                    message: format!("the first vertex must be numbered 0 or 1, not {id}"),
                });
            }
            out.base = id;
        } else if id != i + out.base {
            return Err(ParseError {
                line: ln,
                message: format!(
                    "vertex number {id} out of sequence (expected {})",
                    i + out.base
                ),
            });
        }
        let x = num(t.get(1), ln, "the x coordinate")?;
        let y = num(t.get(2), ln, "the y coordinate")?;
        for a in 0..na {
            let v = num(t.get(3 + a), ln, "an attribute")?;
            out.attributes.push(v);
        }
        let marker = if nm == 1 {
            num(t.get(3 + na), ln, "the boundary marker")? as i32
        } else {
            0
        };
        if t.len() > 3 + na + nm {
            return Err(ParseError {
                line: ln,
                message: format!(
                    "vertex line has {} fields; expected {} (number, x, y, {na} attributes, {nm} markers)",
                    t.len(),
                    3 + na + nm
                ),
            });
        }
        out.pslg.vertices.push(Point::new(x, y));
        out.pslg.vertex_markers.push(marker);
        out.vertex_lines.push(ln);
    }
    Ok(())
}

fn empty_file() -> PolyFile {
    PolyFile {
        pslg: Pslg::default(),
        base: 1,
        n_attributes: 0,
        attributes: Vec::new(),
        vertex_lines: Vec::new(),
        segment_lines: Vec::new(),
        needs_node_file: false,
    }
}

/// Parses a `.node` file.
pub fn parse_node(text: &str) -> Result<PolyFile, ParseError> {
    let mut lines = Lines::new(text);
    let mut out = empty_file();
    let (hl, h) = lines.next("the header (number of vertices, 2, attributes, markers)")?;
    read_vertices(&mut lines, &mut out, hl, &h)?;
    Ok(out)
}

/// Parses a `.poly` file. If it lists no vertices, `node` supplies them (Triangle reads the
/// `.node` file of the same name then); without it, `needs_node_file` is set.
pub fn parse_poly(text: &str, node: Option<&str>) -> Result<PolyFile, ParseError> {
    let mut lines = Lines::new(text);
    let mut out = empty_file();
    let (hl, h) = lines.next("the header (number of vertices, 2, attributes, markers)")?;
    read_vertices(&mut lines, &mut out, hl, &h)?;
    if out.pslg.vertices.is_empty() {
        match node {
            Some(n) => {
                let nf = parse_node(n)?;
                out.pslg.vertices = nf.pslg.vertices;
                out.pslg.vertex_markers = nf.pslg.vertex_markers;
                out.base = nf.base;
                out.n_attributes = nf.n_attributes;
                out.attributes = nf.attributes;
                out.vertex_lines = nf.vertex_lines;
            }
            None => out.needs_node_file = true,
        }
    }
    let nv = out.pslg.vertices.len();
    let (sl, sh) = lines.next("the segment header (number of segments, markers)")?;
    let ns = count(sh.first(), sl, "the number of segments", MAX_ITEMS)?;
    let sm = match sh.get(1) {
        Some(_) => count(sh.get(1), sl, "the number of segment boundary markers", 1)?,
        None => 0,
    };
    for i in 0..ns {
        let (ln, t) = lines.next(&format!("segment {} of {ns}", i + 1))?;
        count(t.first(), ln, "the segment number", usize::MAX / 2)?;
        let mut ends = [0usize; 2];
        for (k, end) in ends.iter_mut().enumerate() {
            let what = if k == 0 {
                "the first endpoint"
            } else {
                "the second endpoint"
            };
            let v = count(t.get(1 + k), ln, what, usize::MAX / 2)?;
            if v < out.base || v - out.base >= nv.max(usize::from(out.needs_node_file) * usize::MAX)
            {
                return Err(ParseError {
                    line: ln,
                    message: format!(
                        "segment endpoint {v} is not a vertex (vertices are numbered {} to {})",
                        out.base,
                        nv + out.base - 1
                    ),
                });
            }
            *end = v - out.base;
        }
        let marker = if sm == 1 {
            num(t.get(3), ln, "the boundary marker")? as i32
        } else {
            0
        };
        if t.len() > 3 + sm {
            return Err(ParseError {
                line: ln,
                message: format!("segment line has {} fields; expected {}", t.len(), 3 + sm),
            });
        }
        out.pslg.segments.push(ends);
        out.pslg.segment_markers.push(marker);
        out.segment_lines.push(ln);
    }
    // Holes (Triangle allows the file to end here).
    if let Some((hl, hh)) = lines.next_opt() {
        let nh = count(hh.first(), hl, "the number of holes", MAX_ITEMS)?;
        for i in 0..nh {
            let (ln, t) = lines.next(&format!("hole {} of {nh}", i + 1))?;
            count(t.first(), ln, "the hole number", usize::MAX / 2)?;
            let x = num(t.get(1), ln, "the hole's x coordinate")?;
            let y = num(t.get(2), ln, "the hole's y coordinate")?;
            out.pslg.holes.push(Point::new(x, y));
        }
        if let Some((rl, rh)) = lines.next_opt() {
            let nr = count(rh.first(), rl, "the number of regions", MAX_ITEMS)?;
            for i in 0..nr {
                let (ln, t) = lines.next(&format!("region {} of {nr}", i + 1))?;
                count(t.first(), ln, "the region number", usize::MAX / 2)?;
                let x = num(t.get(1), ln, "the region's x coordinate")?;
                let y = num(t.get(2), ln, "the region's y coordinate")?;
                let attribute = match t.get(3) {
                    Some(_) => num(t.get(3), ln, "the regional attribute")?,
                    None => 0.0,
                };
                // Triangle: a negative (or missing) area means no constraint.
                let max_area = match t.get(4) {
                    Some(_) => {
                        let a = num(t.get(4), ln, "the maximum area")?;
                        (a > 0.0).then_some(a)
                    }
                    None => None,
                };
                out.pslg.regions.push(Region {
                    at: Point::new(x, y),
                    attribute,
                    max_area,
                });
            }
        }
    }
    Ok(out)
}

/// Writes a PSLG as a `.poly` file numbered from `base`.
pub fn write_poly(p: &Pslg, base: usize) -> String {
    let mut s = String::new();
    let nm = usize::from(!p.vertex_markers.is_empty());
    let _ = writeln!(s, "{} 2 0 {nm}", p.vertices.len());
    for (i, v) in p.vertices.iter().enumerate() {
        if nm == 1 {
            let _ = writeln!(
                s,
                "{} {} {} {}",
                i + base,
                v.x,
                v.y,
                p.vertex_markers.get(i).copied().unwrap_or(0)
            );
        } else {
            let _ = writeln!(s, "{} {} {}", i + base, v.x, v.y);
        }
    }
    let sm = usize::from(!p.segment_markers.is_empty());
    let _ = writeln!(s, "{} {sm}", p.segments.len());
    for (i, g) in p.segments.iter().enumerate() {
        if sm == 1 {
            let _ = writeln!(
                s,
                "{} {} {} {}",
                i + base,
                g[0] + base,
                g[1] + base,
                p.segment_markers.get(i).copied().unwrap_or(0)
            );
        } else {
            let _ = writeln!(s, "{} {} {}", i + base, g[0] + base, g[1] + base);
        }
    }
    let _ = writeln!(s, "{}", p.holes.len());
    for (i, h) in p.holes.iter().enumerate() {
        let _ = writeln!(s, "{} {} {}", i + base, h.x, h.y);
    }
    if !p.regions.is_empty() {
        let _ = writeln!(s, "{}", p.regions.len());
        for (i, r) in p.regions.iter().enumerate() {
            let _ = writeln!(
                s,
                "{} {} {} {} {}",
                i + base,
                r.at.x,
                r.at.y,
                r.attribute,
                r.max_area.unwrap_or(-1.0)
            );
        }
    }
    s
}

/// A refined mesh in output numbering: the vertices kept and the triangles over them.
#[derive(Clone, Debug, PartialEq)]
pub struct OutputMesh {
    pub points: Vec<Point>,
    pub markers: Vec<i32>,
    pub triangles: Vec<[usize; 3]>,
    /// Regional attribute of each triangle (0 without regions).
    pub attributes: Vec<f64>,
    /// For each triangle, the neighbour opposite each of its corners (`None` on the
    /// boundary). Empty unless asked for ([`OutputParts::neighbors`]).
    pub neighbors: Vec<[Option<u32>; 3]>,
    /// Every edge once, with its boundary marker (the segment's, 1 for an unmarked segment
    /// on the boundary, 0 for an ordinary edge). Empty unless asked for
    /// ([`OutputParts::edges`]).
    pub edges: Vec<([u32; 2], i32)>,
    /// The subsegments (edges on segments), with their markers.
    pub subsegments: Vec<([usize; 2], i32)>,
}

/// Which optional parts of the output to collect (they cost memory on large meshes).
#[derive(Clone, Copy, Debug, Default)]
pub struct OutputParts {
    pub edges: bool,
    pub neighbors: bool,
}

impl OutputParts {
    pub const ALL: OutputParts = OutputParts {
        edges: true,
        neighbors: true,
    };
}

/// Collects the output mesh: every input vertex (as Triangle keeps them) and every live
/// Steiner vertex, renumbered densely; triangles counterclockwise.
pub fn output_mesh(r: &Refiner, input: &Pslg, parts: OutputParts) -> OutputMesh {
    let m: &Mesh = r.mesh();
    let n = m.points.len();
    let mut map = vec![usize::MAX; n];
    let mut points = Vec::new();
    let mut markers = Vec::new();
    // Boundary markers of segments, by segment.
    let seg_marker = |s: u32| -> i32 {
        let seg = r.segments()[s as usize];
        if seg.input == NONE {
            1
        } else {
            let mk = input
                .segment_markers
                .get(seg.input as usize)
                .copied()
                .unwrap_or(0);
            if mk == 0 {
                1
            } else {
                mk
            }
        }
    };
    let mut on_seg = vec![0i32; n];
    for t in m.triangles() {
        for k in 0..3 {
            let e = 3 * t + k;
            let s = m.seg[e as usize];
            if s != NONE {
                let mk = seg_marker(s);
                for v in [m.org(e), m.dest(e)] {
                    if on_seg[v as usize] == 0 {
                        on_seg[v as usize] = mk;
                    }
                }
            }
        }
    }
    for v in 0..n {
        let info = r.vertex_info(v as u32);
        let alive = m.vert_edge[v] != NONE;
        let keep = match info.kind {
            VertexKind::Input => true,
            _ => alive && info.deleted.is_none(),
        };
        if !keep {
            continue;
        }
        map[v] = points.len();
        points.push(m.points[v]);
        let inp = r.vertex_input(v as u32);
        let mk = if inp != NONE {
            let given = input.vertex_markers.get(inp as usize).copied().unwrap_or(0);
            if given != 0 {
                given
            } else {
                on_seg[v]
            }
        } else {
            on_seg[v]
        };
        markers.push(mk);
    }
    let mut triangles = Vec::with_capacity(m.num_triangles());
    let mut attributes = Vec::with_capacity(m.num_triangles());
    let tri_index: Vec<u32> = if parts.neighbors {
        let mut ix = vec![NONE; m.num_slots()];
        for (i, t) in m.triangles().enumerate() {
            ix[t as usize] = i as u32;
        }
        ix
    } else {
        Vec::new()
    };
    let mut neighbors = Vec::with_capacity(if parts.neighbors {
        m.num_triangles()
    } else {
        0
    });
    let mut edges = Vec::new();
    let mut subsegments = Vec::new();
    for t in m.triangles() {
        let mut nb = [None; 3];
        for k in 0..3u32 {
            let e = 3 * t + k;
            let tw = m.twin[e as usize];
            if parts.neighbors {
                // Edge k runs from corner k to corner k+1: it is opposite corner k+2.
                nb[((k + 2) % 3) as usize] = (tw != NONE).then(|| tri_index[(tw / 3) as usize]);
            }
            if tw == NONE || e < tw {
                let s = m.seg[e as usize];
                if s == NONE && !parts.edges {
                    continue;
                }
                let ends = [map[m.org(e) as usize], map[m.dest(e) as usize]];
                let marker = if s != NONE { seg_marker(s) } else { 0 };
                if parts.edges {
                    edges.push((ends.map(|x| x as u32), marker));
                }
                if s != NONE {
                    subsegments.push((ends, marker));
                }
            }
        }
        if parts.neighbors {
            neighbors.push(nb);
        }
    }
    for t in m.triangles() {
        let [a, b, c] = m.tri[t as usize];
        triangles.push([map[a as usize], map[b as usize], map[c as usize]]);
        let reg = m.region[t as usize];
        attributes.push(if reg == 0 {
            0.0
        } else {
            input
                .regions
                .get(reg as usize - 1)
                .map_or(0.0, |r| r.attribute)
        });
    }
    OutputMesh {
        points,
        markers,
        triangles,
        attributes,
        neighbors,
        edges,
        subsegments,
    }
}

/// Formats a coordinate the way Triangle does: shortest round-trip decimal.
fn fmt_f(x: f64) -> String {
    let s = format!("{x:?}");
    s.strip_suffix(".0").map(str::to_string).unwrap_or(s)
}

/// Writes a `.node` file (with boundary markers).
pub fn write_node(m: &OutputMesh, base: usize) -> String {
    let mut s = String::with_capacity(m.points.len() * 40);
    let _ = writeln!(s, "{} 2 0 1", m.points.len());
    for (i, p) in m.points.iter().enumerate() {
        let _ = writeln!(
            s,
            "{} {} {} {}",
            i + base,
            fmt_f(p.x),
            fmt_f(p.y),
            m.markers[i]
        );
    }
    let _ = writeln!(s, "# Generated by refinery");
    s
}

/// Writes a `.ele` file (with the regional attribute if `with_attributes`).
pub fn write_ele(m: &OutputMesh, base: usize, with_attributes: bool) -> String {
    let mut s = String::with_capacity(m.triangles.len() * 32);
    let _ = writeln!(
        s,
        "{} 3 {}",
        m.triangles.len(),
        usize::from(with_attributes)
    );
    for (i, t) in m.triangles.iter().enumerate() {
        if with_attributes {
            let _ = writeln!(
                s,
                "{} {} {} {} {}",
                i + base,
                t[0] + base,
                t[1] + base,
                t[2] + base,
                fmt_f(m.attributes[i])
            );
        } else {
            let _ = writeln!(
                s,
                "{} {} {} {}",
                i + base,
                t[0] + base,
                t[1] + base,
                t[2] + base
            );
        }
    }
    let _ = writeln!(s, "# Generated by refinery");
    s
}

/// Writes an `.edge` file (every edge, with boundary markers).
pub fn write_edge(m: &OutputMesh, base: usize) -> String {
    let mut s = String::with_capacity(m.edges.len() * 24);
    let _ = writeln!(s, "{} 1", m.edges.len());
    for (i, (e, mk)) in m.edges.iter().enumerate() {
        let _ = writeln!(
            s,
            "{} {} {} {mk}",
            i + base,
            e[0] as usize + base,
            e[1] as usize + base
        );
    }
    let _ = writeln!(s, "# Generated by refinery");
    s
}

/// Writes a `.neigh` file: for each triangle the neighbours opposite its three corners, `-1`
/// where there is none.
pub fn write_neigh(m: &OutputMesh, base: usize) -> String {
    let mut s = String::with_capacity(m.neighbors.len() * 32);
    let _ = writeln!(s, "{} 3", m.neighbors.len());
    let f = |n: Option<u32>| n.map_or(-1, |x| x as i64 + base as i64);
    for (i, nb) in m.neighbors.iter().enumerate() {
        let _ = writeln!(s, "{} {} {} {}", i + base, f(nb[0]), f(nb[1]), f(nb[2]));
    }
    let _ = writeln!(s, "# Generated by refinery");
    s
}

/// Writes the output `.poly` file as Triangle does: no vertices (they are in the `.node`),
/// the subsegments with their markers, and the holes (and regions) of the input.
pub fn write_output_poly(m: &OutputMesh, input: &Pslg, base: usize) -> String {
    let mut s = String::new();
    let _ = writeln!(s, "0 2 0 1");
    let _ = writeln!(s, "{} 1", m.subsegments.len());
    for (i, (e, mk)) in m.subsegments.iter().enumerate() {
        let _ = writeln!(s, "{} {} {} {mk}", i + base, e[0] + base, e[1] + base);
    }
    let _ = writeln!(s, "{}", input.holes.len());
    for (i, h) in input.holes.iter().enumerate() {
        let _ = writeln!(s, "{} {} {}", i + base, fmt_f(h.x), fmt_f(h.y));
    }
    if !input.regions.is_empty() {
        let _ = writeln!(s, "{}", input.regions.len());
        for (i, r) in input.regions.iter().enumerate() {
            let _ = writeln!(
                s,
                "{} {} {} {} {}",
                i + base,
                fmt_f(r.at.x),
                fmt_f(r.at.y),
                fmt_f(r.attribute),
                fmt_f(r.max_area.unwrap_or(-1.0))
            );
        }
    }
    let _ = writeln!(s, "# Generated by refinery");
    s
}

/// Draws the mesh as an SVG picture (triangles, subsegments in bold), `width` pixels wide.
pub fn write_svg(m: &OutputMesh, width: f64) -> String {
    let mut s = String::new();
    if m.points.is_empty() {
        let _ = writeln!(s, "<svg xmlns=\"http://www.w3.org/2000/svg\"/>");
        return s;
    }
    let (mut lo, mut hi) = (m.points[0], m.points[0]);
    for p in &m.points {
        lo.x = lo.x.min(p.x);
        lo.y = lo.y.min(p.y);
        hi.x = hi.x.max(p.x);
        hi.y = hi.y.max(p.y);
    }
    let span = (hi.x - lo.x).max(hi.y - lo.y).max(f64::MIN_POSITIVE);
    let k = width / span;
    let height = ((hi.y - lo.y) * k).max(1.0);
    let pad = 4.0;
    let x = |p: Point| (p.x - lo.x) * k + pad;
    let y = |p: Point| (hi.y - p.y) * k + pad;
    let _ = writeln!(
        s,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{:.0}\" height=\"{:.0}\" viewBox=\"0 0 {:.2} {:.2}\">",
        width + 2.0 * pad,
        height + 2.0 * pad,
        width + 2.0 * pad,
        height + 2.0 * pad
    );
    let _ = writeln!(
        s,
        "<g fill=\"#dee8f5\" stroke=\"#5a6e8c\" stroke-width=\"0.5\" stroke-linejoin=\"round\">"
    );
    for t in &m.triangles {
        let [a, b, c] = t.map(|i| m.points[i]);
        let _ = writeln!(
            s,
            "<polygon points=\"{:.3},{:.3} {:.3},{:.3} {:.3},{:.3}\"/>",
            x(a),
            y(a),
            x(b),
            y(b),
            x(c),
            y(c)
        );
    }
    let _ = writeln!(
        s,
        "</g>\n<g stroke=\"#14141e\" stroke-width=\"1.6\" stroke-linecap=\"round\">"
    );
    for (e, _) in &m.subsegments {
        let (a, b) = (m.points[e[0]], m.points[e[1]]);
        let _ = writeln!(
            s,
            "<line x1=\"{:.3}\" y1=\"{:.3}\" x2=\"{:.3}\" y2=\"{:.3}\"/>",
            x(a),
            y(a),
            x(b),
            y(b)
        );
    }
    let _ = writeln!(s, "</g>\n</svg>");
    s
}

#[cfg(test)]
mod test {
    use super::*;

    const BOX: &str = "# a box\n4 2 0 1\n1 0 0 1\n2 1 0 1\n3 1 1 1\n4 0 1 1\n4 1\n1 1 2 5\n2 2 3 5\n3 3 4 5\n4 4 1 5\n0\n";

    #[test]
    fn parses_a_box() {
        let f = parse_poly(BOX, None).expect("valid");
        assert_eq!(f.base, 1);
        assert_eq!(f.pslg.vertices.len(), 4);
        assert_eq!(f.pslg.segments, vec![[0, 1], [1, 2], [2, 3], [3, 0]]);
        assert_eq!(f.pslg.segment_markers, vec![5; 4]);
        assert_eq!(f.segment_lines, vec![8, 9, 10, 11]);
    }

    #[test]
    fn errors_name_the_line() {
        let bad = BOX.replace("3 3 4 5", "3 3 9 5");
        let e = parse_poly(&bad, None).expect_err("index out of range");
        assert_eq!(e.line, 10);
        assert!(e.message.contains("not a vertex"), "{}", e.message);
        let bad = BOX.replace("2 1 0 1", "2 1 zero 1");
        let e = parse_poly(&bad, None).expect_err("bad number");
        assert_eq!(e.line, 4);
        let e = parse_poly("4 2 0 0\n1 0 0\n", None).expect_err("truncated");
        assert!(e.message.contains("ended"), "{}", e.message);
        let e = parse_poly("-3 2 0 0\n", None).expect_err("negative count");
        assert_eq!(e.line, 1);
    }

    #[test]
    fn crlf_and_comments() {
        let f = parse_poly(
            &BOX.replace('\n', "\r\n")
                .replace("0\r\n", "0 # no holes\r\n"),
            None,
        )
        .expect("valid");
        assert_eq!(f.pslg.segments.len(), 4);
    }

    #[test]
    fn output_files_agree_with_the_mesh() {
        use crate::{Params, Refiner};
        let p = Pslg::square_with_hole();
        let mut r = Refiner::new(&p, Params::default()).expect("valid");
        r.run();
        let out = output_mesh(&r, &p, OutputParts::ALL);
        assert_eq!(out.triangles.len(), r.mesh().num_triangles());
        // Euler: E = V + T - 1 + holes for a connected domain with one hole... count directly.
        let e2: usize = out
            .neighbors
            .iter()
            .map(|n| n.iter().filter(|x| x.is_some()).count())
            .sum();
        let boundary: usize = out
            .neighbors
            .iter()
            .map(|n| n.iter().filter(|x| x.is_none()).count())
            .sum();
        assert_eq!(out.edges.len(), e2 / 2 + boundary);
        assert_eq!(
            boundary,
            out.subsegments.len(),
            "all subsegments are on the boundary here"
        );
        // Neighbours are symmetric and share the edge opposite the corner.
        for (i, nb) in out.neighbors.iter().enumerate() {
            for (c, n) in nb.iter().enumerate() {
                if let Some(j) = *n {
                    let j = j as usize;
                    assert!(out.neighbors[j].contains(&Some(i as u32)));
                    let t = out.triangles[i];
                    let (a, b) = (t[(c + 1) % 3], t[(c + 2) % 3]);
                    assert!(out.triangles[j].contains(&a) && out.triangles[j].contains(&b));
                }
            }
        }
        let neigh = write_neigh(&out, 1);
        assert!(neigh.starts_with(&format!("{} 3\n", out.triangles.len())));
        let op = write_output_poly(&out, &p, 1);
        let back = parse_poly(&op, Some(&write_node(&out, 1))).expect("reads back");
        assert_eq!(back.pslg.segments.len(), out.subsegments.len());
        assert_eq!(back.pslg.holes, p.holes);
        assert!(write_svg(&out, 400.0).contains("<polygon"));
        let edge = write_edge(&out, 0);
        assert_eq!(edge.lines().count(), out.edges.len() + 2);
    }

    #[test]
    fn poly_round_trip() {
        let p = Pslg::square_with_hole();
        let f = parse_poly(&write_poly(&p, 0), None).expect("valid");
        assert_eq!(f.pslg.vertices, p.vertices);
        assert_eq!(f.pslg.segments, p.segments);
        assert_eq!(f.pslg.holes, p.holes);
    }
}
