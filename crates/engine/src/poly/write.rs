//! Writing Triangle's formats: `.poly` of a PSLG, and the mesh as `.node`, `.ele`, `.edge`,
//! `.neigh`, the output `.poly`, and SVG.

use super::*;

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
    /// Triangle's `-o2`: for each triangle, its three midside nodes (vertices appended to
    /// `points`), opposite its first, second and third corner. Empty unless
    /// [`add_midside_nodes`] was called.
    pub midside: Vec<[usize; 3]>,
}

/// Triangle's `-o2` (second-order triangles): a node at the midpoint of every edge, appended
/// to the vertices (marked with the subsegment's marker on a segment, 0 elsewhere, as
/// Triangle does), and for each triangle the nodes opposite its corners in order — the
/// `.ele` then lists six nodes per triangle.
pub fn add_midside_nodes(m: &mut OutputMesh) {
    let on_segment: std::collections::BTreeMap<[usize; 2], i32> = m
        .subsegments
        .iter()
        .map(|&([a, b], mk)| ([a.min(b), a.max(b)], mk))
        .collect();
    let mut node: std::collections::BTreeMap<[usize; 2], usize> = Default::default();
    let mut midside = Vec::with_capacity(m.triangles.len());
    for t in &m.triangles {
        let mut six = [0; 3];
        for (k, slot) in six.iter_mut().enumerate() {
            // The edge opposite corner k.
            let (a, b) = (t[(k + 1) % 3], t[(k + 2) % 3]);
            let key = [a.min(b), a.max(b)];
            *slot = *node.entry(key).or_insert_with(|| {
                let p = m.points[a].midpoint(m.points[b]);
                m.points.push(p);
                m.markers.push(on_segment.get(&key).copied().unwrap_or(0));
                m.points.len() - 1
            });
        }
        midside.push(six);
    }
    m.midside = midside;
}

/// Which optional parts of the output to collect (they cost memory on large meshes).
#[derive(Clone, Copy, Debug, Default)]
pub struct OutputParts {
    pub edges: bool,
    pub neighbors: bool,
    /// Triangle's `-j`: leave out the input vertices that are not in the mesh (inside
    /// holes, outside the domain, merged duplicates).
    pub jettison: bool,
}

impl OutputParts {
    pub const ALL: OutputParts = OutputParts {
        edges: true,
        neighbors: true,
        jettison: false,
    };
}

/// Collects the output mesh: every input vertex (as Triangle keeps them; with
/// [`OutputParts::jettison`] only those in the mesh) and every live Steiner vertex,
/// renumbered densely; triangles counterclockwise.
pub fn output_mesh(r: &Refiner, input: &Pslg, parts: OutputParts) -> OutputMesh {
    let m: &Mesh = r.mesh();
    let n = m.points.len();
    let mut map = vec![usize::MAX; n];
    let mut points = Vec::new();
    let mut markers = Vec::new();
    // Boundary markers of subsegments, as Triangle gives them: the input segment's marker;
    // where that is 0 (or the segment is the convex hull's, -c), 1 on the mesh's boundary
    // (a triangle on one side only) and 0 inside.
    // The marker the input gives segment `s` (0 for none, and for the convex hull's).
    let input_marker = |s: u32| -> i32 {
        let seg = r.segments()[s as usize];
        if seg.input == NONE {
            0
        } else {
            input
                .segment_markers
                .get(seg.input as usize)
                .copied()
                .unwrap_or(0)
        }
    };
    let seg_marker = |s: u32, e: EdgeId| -> i32 {
        let mk = input_marker(s);
        if mk == 0 && m.twin[e] == EdgeId::NONE {
            1
        } else {
            mk
        }
    };
    // A vertex's marker, where the input gives it none: a nonzero marker of a segment through
    // it, else 1 on the mesh's boundary (Triangle marks vertices as segments are inserted, then
    // the boundary's unmarked ones 1 as the holes are carved).
    let mut on_seg = vec![0i32; n];
    let mut on_boundary = vec![false; n];
    for t in m.triangles() {
        for k in 0..3 {
            let e = t.edge(k);
            let s = m.seg[e];
            if s != NONE {
                let given = input_marker(s);
                let boundary = m.twin[e] == EdgeId::NONE;
                for v in [m.org(e), m.dest(e)] {
                    if on_seg[v] == 0 {
                        on_seg[v] = given;
                    }
                    on_boundary[v] |= boundary;
                }
            }
        }
    }
    for v in 0..n {
        if on_seg[v] == 0 && on_boundary[v] {
            on_seg[v] = 1;
        }
    }
    let given = |i: usize| input.vertex_markers.get(i).copied().unwrap_or(0);
    let mut emit = |v: usize, points: &mut Vec<Point>, markers: &mut Vec<i32>| {
        let info = r.vertex_info(VertexId(v as u32));
        let alive = m.vert_edge[v] != EdgeId::NONE;
        let keep = match info.kind {
            VertexKind::Input => alive || !parts.jettison,
            _ => alive && info.deleted.is_none(),
        };
        if !keep {
            return;
        }
        map[v] = points.len();
        points.push(m.points[v]);
        let inp = r.vertex_input(VertexId(v as u32));
        let mk = if inp != NONE && given(inp as usize) != 0 {
            given(inp as usize)
        } else {
            on_seg[v]
        };
        markers.push(mk);
    };
    // The input's vertices first, each at its own index (as Triangle numbers them): a
    // duplicate, merged into the first at its place, is listed as well, used by no triangle
    // (with -j, left out). Then the vertices refinement added, in the order they came.
    let mut done = vec![false; n];
    for (i, &v) in r.input_map().iter().enumerate() {
        let vi = v.index();
        if r.vertex_input(v) as usize == i {
            emit(vi, &mut points, &mut markers);
            done[vi] = true;
        } else if !parts.jettison {
            points.push(input.vertices.get(i).copied().unwrap_or(m.points[vi]));
            markers.push(given(i));
        }
    }
    for (v, _) in done.iter().enumerate().filter(|(_, &d)| !d) {
        emit(v, &mut points, &mut markers);
    }
    let mut triangles = Vec::with_capacity(m.num_triangles());
    let mut attributes = Vec::with_capacity(m.num_triangles());
    let tri_index: Vec<u32> = if parts.neighbors {
        let mut ix = vec![NONE; m.num_slots()];
        for (i, t) in m.triangles().enumerate() {
            ix[t] = i as u32;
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
            let e = t.edge(k);
            let tw = m.twin[e];
            if parts.neighbors {
                // Edge k runs from corner k to corner k+1: it is opposite corner k+2.
                nb[((k + 2) % 3) as usize] = (tw != EdgeId::NONE).then(|| tri_index[tw.tri()]);
            }
            if tw == EdgeId::NONE || e < tw {
                let s = m.seg[e];
                if s == NONE && !parts.edges {
                    continue;
                }
                let ends = [map[m.org(e)], map[m.dest(e)]];
                let marker = if s != NONE { seg_marker(s, e) } else { 0 };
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
        let [a, b, c] = m.tri[t];
        triangles.push([map[a], map[b], map[c]]);
        let reg = m.region[t];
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
        midside: Vec::new(),
    }
}

/// Formats a coordinate the way Triangle does: shortest round-trip decimal.
fn fmt_f(x: f64) -> String {
    let mut s = String::new();
    push_f(&mut s, x);
    s
}

/// Appends the shortest decimal that reads back as `x` exactly (zmij, the formatter
/// serde_json uses), without a trailing `.0`. (The writers append to any [`std::fmt::Write`]:
/// a `String`, or a file through a buffer; a sink's error is the sink's to keep.)
fn push_f(s: &mut impl std::fmt::Write, x: f64) {
    let mut b = zmij::Buffer::new();
    let t = b.format(x);
    let _ = s.write_str(t.strip_suffix(".0").unwrap_or(t));
}

/// Appends an integer (itoa).
fn push_n(s: &mut impl std::fmt::Write, x: impl itoa::Integer) {
    let _ = s.write_str(itoa::Buffer::new().format(x));
}

/// Appends `items` numbers separated by spaces, then a newline.
fn push_row<const N: usize>(s: &mut impl std::fmt::Write, items: [usize; N], tail: Option<f64>) {
    for (k, x) in items.into_iter().enumerate() {
        if k > 0 {
            let _ = s.write_char(' ');
        }
        push_n(s, x);
    }
    if let Some(t) = tail {
        let _ = s.write_char(' ');
        push_f(s, t);
    }
    let _ = s.write_char('\n');
}

/// Writes a `.node` file (with boundary markers).
pub fn write_node(m: &OutputMesh, base: usize) -> String {
    let mut s = String::with_capacity(m.points.len() * 48);
    write_node_to(&mut s, m, base);
    s
}

/// [`write_node`] into `s`.
pub fn write_node_to(s: &mut impl std::fmt::Write, m: &OutputMesh, base: usize) {
    let _ = writeln!(s, "{} 2 0 1", m.points.len());
    for (i, p) in m.points.iter().enumerate() {
        push_n(s, i + base);
        let _ = s.write_char(' ');
        push_f(s, p.x);
        let _ = s.write_char(' ');
        push_f(s, p.y);
        let _ = s.write_char(' ');
        push_n(s, m.markers[i]);
        let _ = s.write_char('\n');
    }
    let _ = writeln!(s, "# Generated by refinery");
}

/// Writes a `.ele` file (with the regional attribute if `with_attributes`).
pub fn write_ele(m: &OutputMesh, base: usize, with_attributes: bool) -> String {
    let mut s = String::with_capacity(m.triangles.len() * 32);
    write_ele_to(&mut s, m, base, with_attributes);
    s
}

/// [`write_ele`] into `s`.
pub fn write_ele_to(
    s: &mut impl std::fmt::Write,
    m: &OutputMesh,
    base: usize,
    with_attributes: bool,
) {
    let six = !m.midside.is_empty();
    let _ = writeln!(
        s,
        "{} {} {}",
        m.triangles.len(),
        if six { 6 } else { 3 },
        usize::from(with_attributes)
    );
    for (i, t) in m.triangles.iter().enumerate() {
        let attribute = with_attributes.then(|| m.attributes[i]);
        if six {
            let n = m.midside[i];
            push_row(
                s,
                [i, t[0], t[1], t[2], n[0], n[1], n[2]].map(|v| v + base),
                attribute,
            );
        } else {
            push_row(s, [i, t[0], t[1], t[2]].map(|v| v + base), attribute);
        }
    }
    let _ = writeln!(s, "# Generated by refinery");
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
    write_output_poly_to(&mut s, m, input, base);
    s
}

/// [`write_output_poly`] into `s`.
pub fn write_output_poly_to(
    s: &mut impl std::fmt::Write,
    m: &OutputMesh,
    input: &Pslg,
    base: usize,
) {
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

/// Triangle's `-v`: the Voronoi diagram dual to the mesh. Its vertices are the triangles'
/// circumcenters (numbered as the triangles); its edges join the circumcenters of two
/// triangles that share an edge (in the order of the mesh's edges, each once), and every
/// boundary edge gives a ray from its triangle's circumcenter (second end `None`) in the
/// direction of the edge's outward normal, as Triangle gives them.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Voronoi {
    pub points: Vec<Point>,
    /// Each edge's two Voronoi vertices, or one and `None` for a ray.
    pub edges: Vec<(usize, Option<usize>)>,
    /// For each edge, the ray's direction (zero for a finite edge).
    pub directions: Vec<Point>,
}

/// The Voronoi diagram dual to `m` ([`Voronoi`]).
pub fn voronoi(m: &OutputMesh) -> Voronoi {
    let points = m
        .triangles
        .iter()
        .map(|t| {
            let [a, b, c] = [t[0], t[1], t[2]].map(|v| m.points[v]);
            crate::geometry::circumcenter(a, b, c).unwrap_or(a.midpoint(c))
        })
        .collect();
    // Each mesh edge once: the triangles on its sides.
    let mut sides: std::collections::BTreeMap<[usize; 2], Vec<(usize, [usize; 2])>> =
        Default::default();
    for (i, t) in m.triangles.iter().enumerate() {
        for k in 0..3 {
            let (a, b) = (t[k], t[(k + 1) % 3]);
            sides
                .entry([a.min(b), a.max(b)])
                .or_default()
                .push((i, [a, b]));
        }
    }
    let mut v = Voronoi {
        points,
        ..Default::default()
    };
    for s in sides.values() {
        match s[..] {
            [(t, _), (u, _)] => {
                v.edges.push((t, Some(u)));
                v.directions.push(Point::new(0.0, 0.0));
            }
            _ => {
                // A boundary edge a -> b of a counterclockwise triangle: outward is its right.
                let (t, [a, b]) = s[0];
                let (pa, pb) = (m.points[a], m.points[b]);
                v.edges.push((t, None));
                v.directions.push(Point::new(pb.y - pa.y, pa.x - pb.x));
            }
        }
    }
    v
}

/// [`voronoi`] as Triangle's `(.v.node, .v.edge)` texts (a ray's second end is `-1`, then its
/// direction).
pub fn write_voronoi(m: &OutputMesh, base: usize) -> (String, String) {
    let v = voronoi(m);
    let mut node = String::with_capacity(v.points.len() * 40);
    let _ = writeln!(node, "{} 2 0 0", v.points.len());
    for (i, cc) in v.points.iter().enumerate() {
        let _ = writeln!(node, "{} {} {}", i + base, fmt_f(cc.x), fmt_f(cc.y));
    }
    let _ = writeln!(node, "# Generated by refinery");
    let mut edge = String::with_capacity(v.edges.len() * 32);
    let _ = writeln!(edge, "{} 0", v.edges.len());
    for (n, (&(t, u), d)) in v.edges.iter().zip(&v.directions).enumerate() {
        match u {
            Some(u) => {
                let _ = writeln!(edge, "{} {} {}", n + base, t + base, u + base);
            }
            None => {
                let _ = writeln!(
                    edge,
                    "{} {} -1 {} {}",
                    n + base,
                    t + base,
                    fmt_f(d.x),
                    fmt_f(d.y)
                );
            }
        }
    }
    let _ = writeln!(edge, "# Generated by refinery");
    (node, edge)
}
