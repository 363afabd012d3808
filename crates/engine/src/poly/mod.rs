//! Triangle's text formats: reading `.poly` and `.node`, writing `.node`, `.ele` and `.poly`.
//!
//! These work on strings; reading and writing files is the caller's business (the engine
//! does no I/O). Errors name the line (1-based) and what was expected there.

use crate::geometry::Point;
use crate::mesh::{EdgeId, Mesh, VertexId, NONE};
use crate::pslg::{Pslg, Region};
use crate::refine::{Refiner, VertexKind};
use std::fmt::Write as _;

mod prior;
mod write;
pub use prior::*;
pub use write::*;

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
    /// The tokens of the last line returned by [`Lines::next`] (one buffer for the file: a
    /// line costs no allocation).
    toks: Vec<&'a str>,
}

impl<'a> Lines<'a> {
    fn new(s: &'a str) -> Self {
        Lines {
            it: s.lines().enumerate(),
            last: 0,
            toks: Vec::new(),
        }
    }
    /// The next line with content, as (line number, tokens without comments). `what` names
    /// the expected line in the error at the end of the file (formatted only then).
    fn next(&mut self, what: impl std::fmt::Display) -> Result<(usize, &[&'a str]), ParseError> {
        for (i, raw) in self.it.by_ref() {
            let l = match raw.find('#') {
                Some(k) => &raw[..k],
                None => raw,
            };
            self.toks.clear();
            self.toks.extend(l.split_whitespace());
            if self.toks.is_empty() {
                continue;
            }
            self.last = i + 1;
            return Ok((i + 1, &self.toks));
        }
        Err(ParseError {
            line: self.last,
            message: format!("the file ended where {what} was expected"),
        })
    }
    /// [`Lines::next`] for a header line, whose tokens outlive the lines read after it.
    fn header(&mut self, what: &str) -> Result<(usize, Vec<&'a str>), ParseError> {
        self.next(what).map(|(l, t)| (l, t.to_vec()))
    }
    fn next_opt(&mut self) -> Option<(usize, Vec<&'a str>)> {
        self.header("").ok()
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
        let (ln, t) = lines.next(format_args!("vertex {} of {n}", i + 1))?;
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
    PolyFile::of_pslg(Pslg::default())
}

impl PolyFile {
    /// A PSLG that was not read from a Triangle file (an imported drawing), numbered from 1.
    pub fn of_pslg(pslg: Pslg) -> PolyFile {
        PolyFile {
            pslg,
            base: 1,
            n_attributes: 0,
            attributes: Vec::new(),
            vertex_lines: Vec::new(),
            segment_lines: Vec::new(),
            needs_node_file: false,
        }
    }
}

/// Parses a `.node` file.
pub fn parse_node(text: &str) -> Result<PolyFile, ParseError> {
    let mut lines = Lines::new(text);
    let mut out = empty_file();
    let (hl, h) = lines.header("the header (number of vertices, 2, attributes, markers)")?;
    read_vertices(&mut lines, &mut out, hl, &h)?;
    Ok(out)
}

/// Parses a `.poly` file. If it lists no vertices, `node` supplies them (Triangle reads the
/// `.node` file of the same name then); without it, `needs_node_file` is set.
pub fn parse_poly(text: &str, node: Option<&str>) -> Result<PolyFile, ParseError> {
    let mut lines = Lines::new(text);
    let mut out = empty_file();
    let (hl, h) = lines.header("the header (number of vertices, 2, attributes, markers)")?;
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
    let (sl, sh) = lines.header("the segment header (number of segments, markers)")?;
    let ns = count(sh.first(), sl, "the number of segments", MAX_ITEMS)?;
    let sm = match sh.get(1) {
        Some(_) => count(sh.get(1), sl, "the number of segment boundary markers", 1)?,
        None => 0,
    };
    for i in 0..ns {
        let (ln, t) = lines.next(format_args!("segment {} of {ns}", i + 1))?;
        count(t.first(), ln, "the segment number", usize::MAX / 2)?;
        let mut ends = [0usize; 2];
        for (k, end) in ends.iter_mut().enumerate() {
            let what = if k == 0 {
                "the first endpoint"
            } else {
                "the second endpoint"
            };
            let v = count(t.get(1 + k), ln, what, usize::MAX / 2)?;
            // Without the vertices (in the .node, read in a second pass) the numbering is
            // not known yet: that pass checks the endpoints against the .node's.
            if out.needs_node_file {
                *end = v;
                continue;
            }
            if v < out.base || v - out.base >= nv {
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
            let (ln, t) = lines.next(format_args!("hole {} of {nh}", i + 1))?;
            count(t.first(), ln, "the hole number", usize::MAX / 2)?;
            let x = num(t.get(1), ln, "the hole's x coordinate")?;
            let y = num(t.get(2), ln, "the hole's y coordinate")?;
            out.pslg.holes.push(Point::new(x, y));
        }
        if let Some((rl, rh)) = lines.next_opt() {
            let nr = count(rh.first(), rl, "the number of regions", MAX_ITEMS)?;
            for i in 0..nr {
                let (ln, t) = lines.next(format_args!("region {} of {nr}", i + 1))?;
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
