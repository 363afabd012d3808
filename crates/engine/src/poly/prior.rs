//! Reading a previous mesh for `-r`: Triangle's `.ele` (triangles) and `.area` (a maximum
//! area per triangle) files, numbered as their `.node` file is.

use super::*;

/// What an `.ele` file holds.
#[derive(Clone, Debug, PartialEq)]
pub struct EleFile {
    /// Each triangle's three corners, 0-based (a six-node file's midside nodes are dropped).
    pub triangles: Vec<[usize; 3]>,
    /// Attributes per triangle.
    pub n_attributes: usize,
    /// `n_attributes` values per triangle, in order.
    pub attributes: Vec<f64>,
    /// The line each triangle was read from.
    pub lines: Vec<usize>,
}

/// Parses an `.ele` file whose vertices are numbered from `base` (the `.node` file's) and
/// are `n_vertices` in number.
pub fn parse_ele(text: &str, base: usize, n_vertices: usize) -> Result<EleFile, ParseError> {
    let mut lines = Lines::new(text);
    let (hl, h) = lines.header("the header (number of triangles)")?;
    let n = count(h.first(), hl, "the number of triangles", MAX_ITEMS)?;
    let nodes = match h.get(1) {
        Some(_) => count(h.get(1), hl, "the number of nodes per triangle", 6)?,
        None => 3,
    };
    if nodes != 3 && nodes != 6 {
        return Err(ParseError {
            line: hl,
            message: format!("a triangle has 3 or 6 nodes, not {nodes}"),
        });
    }
    let na = match h.get(2) {
        Some(_) => count(h.get(2), hl, "the number of attributes", 1000)?,
        None => 0,
    };
    let mut out = EleFile {
        triangles: Vec::with_capacity(n),
        n_attributes: na,
        attributes: Vec::with_capacity(n * na),
        lines: Vec::with_capacity(n),
    };
    for i in 0..n {
        let (ln, t) = lines.next(format_args!("triangle {} of {n}", i + 1))?;
        let id = count(t.first(), ln, "the triangle number", usize::MAX / 2)?;
        if id != i + base {
            return Err(ParseError {
                line: ln,
                message: format!(
                    "triangle number {id} out of sequence (expected {}, numbered as the .node)",
                    i + base
                ),
            });
        }
        if t.len() != 1 + nodes + na {
            return Err(ParseError {
                line: ln,
                message: format!(
                    "triangle line has {} fields; expected {} (number, {nodes} nodes, {na} attributes)",
                    t.len(),
                    1 + nodes + na
                ),
            });
        }
        let mut c = [0usize; 3];
        for (k, slot) in c.iter_mut().enumerate() {
            let v = count(t.get(1 + k), ln, "a corner", usize::MAX / 2)?;
            if v < base || v - base >= n_vertices {
                return Err(ParseError {
                    line: ln,
                    message: format!(
                        "corner {v} is not a vertex of the .node file ({base} to {})",
                        n_vertices + base - 1
                    ),
                });
            }
            *slot = v - base;
        }
        for a in 0..na {
            out.attributes
                .push(num(t.get(1 + nodes + a), ln, "an attribute")?);
        }
        out.triangles.push(c);
        out.lines.push(ln);
    }
    Ok(out)
}

/// Parses an `.area` file: one maximum area per triangle of the `.ele` (`n_triangles` of
/// them, numbered from `base`); zero or less means no bound.
pub fn parse_area(text: &str, base: usize, n_triangles: usize) -> Result<Vec<f64>, ParseError> {
    let mut lines = Lines::new(text);
    let (hl, h) = lines.header("the header (number of triangles)")?;
    let n = count(h.first(), hl, "the number of triangles", MAX_ITEMS)?;
    if n != n_triangles {
        return Err(ParseError {
            line: hl,
            message: format!("{n} triangles, but the .ele file has {n_triangles}"),
        });
    }
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let (ln, t) = lines.next(format_args!("triangle {} of {n}", i + 1))?;
        let id = count(t.first(), ln, "the triangle number", usize::MAX / 2)?;
        if id != i + base {
            return Err(ParseError {
                line: ln,
                message: format!(
                    "triangle number {id} out of sequence (expected {})",
                    i + base
                ),
            });
        }
        if t.len() != 2 {
            return Err(ParseError {
                line: ln,
                message: format!(
                    "expected a triangle number and an area, found {} fields",
                    t.len()
                ),
            });
        }
        out.push(num(t.get(1), ln, "the maximum area")?);
    }
    Ok(out)
}
