//! Holes by nesting: the closed faces a PSLG's segments make, and which of them are holes,
//! decided from the segments alone (no hole points).
//!
//! Triangle needs a hole point in every hole (§7.1, Fig. A.3: triangles are eaten from each
//! hole point and from the convex hull until segments stop them). Here the faces are found
//! instead: the initial CDT of the segments (Fig. A.1, Line 1, with the exterior removed) is
//! split into *faces*, maximal sets of triangles connected without crossing a segment. A
//! face's *depth* is the least number of segments a path from outside the domain crosses to
//! reach it: the faces along the outer boundary have depth 1, a hole in them depth 2, an
//! island in the hole depth 3. Nesting takes odd depths as material and even depths as holes
//! (the even–odd rule, what the CDT library's `eraseOuterTrianglesAndHoles` does); an importer
//! that knows the drawing's own fill rule classifies the faces itself through [`outline`].
//!
//! Either way the answer is a list of hole points, one inside each hole face, so the result is
//! an ordinary PSLG: it can be written as a `.poly`, edited (the app flips a face by adding or
//! removing its point) and meshed by Triangle as well.

use crate::build::{build, BuildOptions};
use crate::geometry::{signed_area, Point};
use crate::mesh::{EdgeId, TriId};
use crate::pslg::{InputError, Pslg};

/// A closed face of the PSLG (a connected part of the domain bounded by segments).
#[derive(Clone, Debug, PartialEq)]
pub struct Face {
    /// A point strictly inside the face: the centroid of its largest triangle in the CDT.
    pub at: Point,
    /// Segments crossed from outside the domain to reach it (1 for the outermost faces).
    pub depth: u32,
    /// The face's area.
    pub area: f64,
    /// The greatest height of its triangles (the triangle's doubled area over its longest
    /// edge): how thick the face is. A face left by rounding between two nearly coincident
    /// segments is as thin as the coordinates' last bits.
    pub thickness: f64,
}

/// The faces of `pslg`'s segments (its hole and region points ignored), outermost first.
pub fn faces(pslg: &Pslg) -> Result<Vec<Face>, InputError> {
    let (_, _, mut faces) = analyse(pslg)?;
    faces.sort_by_key(|f| f.depth);
    Ok(faces)
}

/// The CDT, the face of each triangle slot, and the faces (in the order found).
fn analyse(pslg: &Pslg) -> Result<(crate::build::InitialMesh, Vec<u32>, Vec<Face>), InputError> {
    let bare = Pslg {
        holes: Vec::new(),
        regions: Vec::new(),
        ..pslg.clone()
    };
    let im = build(&bare, &BuildOptions::default())?;
    let mesh = &im.mesh;
    let slots = mesh.num_slots();
    let mut face_of = vec![u32::MAX; slots];
    let mut faces: Vec<Face> = Vec::new();
    let mut best: Vec<f64> = Vec::new();
    let mut outer: Vec<bool> = Vec::new();
    let mut stack: Vec<TriId> = Vec::new();
    for t0 in mesh.triangles() {
        if face_of[t0.index()] != u32::MAX {
            continue;
        }
        let id = faces.len() as u32;
        faces.push(Face {
            at: Point::new(0.0, 0.0),
            depth: 0,
            area: 0.0,
            thickness: 0.0,
        });
        best.push(-1.0);
        outer.push(false);
        face_of[t0.index()] = id;
        stack.push(t0);
        while let Some(t) = stack.pop() {
            let [a, b, c] = mesh.tri_points(t);
            let area = signed_area(a, b, c);
            let f = &mut faces[id as usize];
            f.area += area;
            if area > best[id as usize] {
                best[id as usize] = area;
                f.at = Point::new((a.x + b.x + c.x) / 3.0, (a.y + b.y + c.y) / 3.0);
            }
            let longest = a.dist(b).max(b.dist(c)).max(c.dist(a));
            if longest > 0.0 {
                f.thickness = f.thickness.max(2.0 * area / longest);
            }
            for e in crate::mesh::Mesh::half_edges(t) {
                match mesh.twin(e) {
                    None => outer[id as usize] = true,
                    Some(tw) if !mesh.is_subsegment(e) => {
                        let u = tw.tri();
                        if face_of[u.index()] == u32::MAX {
                            face_of[u.index()] = id;
                            stack.push(u);
                        }
                    }
                    Some(_) => {}
                }
            }
        }
    }
    // The faces next to each face across one segment, then breadth first from the outer ones.
    let mut next_to: Vec<Vec<u32>> = vec![Vec::new(); faces.len()];
    for t in mesh.triangles() {
        let f = face_of[t.index()];
        for e in crate::mesh::Mesh::half_edges(t) {
            if let Some(tw) = twin_across_segment(mesh, e) {
                let g = face_of[tw.tri().index()];
                if g != f {
                    next_to[f as usize].push(g);
                }
            }
        }
    }
    let mut queue = std::collections::VecDeque::new();
    for (f, face) in faces.iter_mut().enumerate() {
        if outer[f] {
            face.depth = 1;
            queue.push_back(f);
        }
    }
    while let Some(f) = queue.pop_front() {
        let d = faces[f].depth + 1;
        for &g in &next_to[f] {
            let g = g as usize;
            if faces[g].depth == 0 {
                faces[g].depth = d;
                queue.push_back(g);
            }
        }
    }
    Ok((im, face_of, faces))
}

/// The outline of a classified drawing: `classify` says of a point inside each face whether it
/// is a hole (`None`) or material with an attribute (`Some(a)`). Only the segments between
/// faces that differ are kept (between material and hole, or two attributes); segments inside
/// one material or one hole (overlapping paths, repeated rings, outlines drawn over a fill)
/// go, and crossings become vertices. The result has a hole point in each hole face and a
/// region point in each face of non-zero attribute: an ordinary PSLG whose domain is the
/// material's. Markers are the input segments'.
///
/// Crossings are computed points, rounded to doubles, so a crossing on a segment that runs
/// along another (rings that share an edge up to their decimals, as a GeoJSON union writes
/// them) lands a few ulps off it, and the outline would keep a face as thin as rounding
/// between them: a sliver no refinement can mend (its triangles' area is 1e-20 of the
/// drawing's), whose hole or region point would fall in a neighbour once the rounding is
/// undone. Such faces (thinner than [`rounding_width`]) get no point, and the outline is
/// [`heal`]ed: vertices that near each other are one, and a segment that near a vertex passes
/// through it.
pub fn outline(pslg: &Pslg, classify: impl Fn(Point) -> Option<f64>) -> Result<Pslg, InputError> {
    let (im, face_of, faces) = analyse(pslg)?;
    let width = rounding_width(&pslg.vertices);
    let class: Vec<Option<f64>> = faces.iter().map(|f| classify(f.at)).collect();
    let mesh = &im.mesh;
    let mut out = Pslg::default();
    let mut index = vec![usize::MAX; mesh.points.len()];
    let mut vertex = |v: crate::mesh::VertexId, out: &mut Pslg| {
        if index[v.index()] == usize::MAX {
            index[v.index()] = out.vertices.len();
            out.vertices.push(mesh.pt(v));
        }
        index[v.index()]
    };
    for t in mesh.triangles() {
        for e in crate::mesh::Mesh::half_edges(t) {
            if !mesh.is_subsegment(e) {
                continue;
            }
            let here = class[face_of[t.index()] as usize];
            let (there, once) = match mesh.twin(e) {
                // Each interior subsegment once, from its lower half-edge.
                Some(tw) => (class[face_of[tw.tri().index()] as usize], e < tw),
                None => (None, true),
            };
            if !once || here == there {
                continue;
            }
            let (a, b) = (
                vertex(mesh.org(e), &mut out),
                vertex(mesh.dest(e), &mut out),
            );
            let marker = mesh
                .segment_of(e)
                .and_then(|s| im.segments.get(s as usize))
                .and_then(|s| pslg.segment_markers.get(s.input as usize))
                .copied()
                .unwrap_or(0);
            out.segments.push([a, b]);
            out.segment_markers.push(marker);
        }
    }
    heal(&mut out, width);
    for (f, c) in faces.iter().zip(&class) {
        if f.thickness <= width {
            continue;
        }
        match c {
            None => out.holes.push(f.at),
            Some(a) if *a != 0.0 => out.regions.push(crate::pslg::Region {
                at: f.at,
                attribute: *a,
                max_area: None,
            }),
            Some(_) => {}
        }
    }
    Ok(out)
}

/// Flips the face around `p` between meshed and hole (the app's Hole tool): the hole points
/// in that face are removed if it has any, else `p` becomes one. Returns the new hole
/// points. A point outside every face (beyond the outline) is added as given.
pub fn flip(pslg: &Pslg, p: Point) -> Result<Vec<Point>, InputError> {
    let (im, face_of, _) = analyse(pslg)?;
    let mesh = &im.mesh;
    let face = |q: Point| mesh.locate_point(q).map(|t| face_of[t.index()]);
    let mut holes = pslg.holes.clone();
    match face(p) {
        None => holes.push(p),
        Some(f) => {
            let before = holes.len();
            holes.retain(|&h| face(h) != Some(f));
            if holes.len() == before {
                holes.push(p);
            }
        }
    }
    Ok(holes)
}

/// The distance below which two features of `points` are one up to rounding: 64 ulps of the
/// largest coordinate (computed crossings are off their segments' lines by a few).
pub fn rounding_width(points: &[Point]) -> f64 {
    let mag = points
        .iter()
        .map(|p| p.x.abs().max(p.y.abs()))
        .filter(|m| m.is_finite())
        .fold(0.0, f64::max);
    64.0 * f64::EPSILON * mag
}

/// Undoes rounding in `pslg`'s segments: vertices within `width` of each other become one
/// (the first), a segment passing within `width` of a vertex is split there, and segments
/// repeated by that are kept once (with the first one's marker). Vertices no segment uses
/// stay, unless merged. Returns how many vertices were merged or segments split.
pub fn heal(pslg: &mut Pslg, width: f64) -> usize {
    let n = pslg.vertices.len();
    if n == 0 || width.is_nan() || width <= 0.0 {
        return 0;
    }
    let mut changes = 0;
    // Merge: the vertices sorted by x, each compared with those within `width` in x.
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by(|&i, &j| pslg.vertices[i].x.total_cmp(&pslg.vertices[j].x));
    let mut to: Vec<usize> = (0..n).collect();
    for (k, &i) in order.iter().enumerate() {
        if to[i] != i {
            continue;
        }
        let p = pslg.vertices[i];
        for &j in &order[k + 1..] {
            let q = pslg.vertices[j];
            if q.x - p.x > width {
                break;
            }
            if to[j] == j && p.dist(q) <= width {
                to[j] = i;
                changes += 1;
            }
        }
    }
    let mut new_index = vec![usize::MAX; n];
    let mut vertices = Vec::with_capacity(n);
    let mut markers = Vec::new();
    for i in 0..n {
        if to[i] == i {
            new_index[i] = vertices.len();
            vertices.push(pslg.vertices[i]);
            if let Some(&m) = pslg.vertex_markers.get(i) {
                markers.push(m);
            }
        }
    }
    let at = |i: usize| new_index[to[i]];
    // Split: candidates from a grid of cells about one mean segment long, visited along each
    // segment in half-cell steps (each step's cell and its eight neighbours).
    let (lo, hi) = vertices.iter().fold(
        (
            Point::new(f64::INFINITY, f64::INFINITY),
            Point::new(f64::NEG_INFINITY, f64::NEG_INFINITY),
        ),
        |(lo, hi), p| {
            (
                Point::new(lo.x.min(p.x), lo.y.min(p.y)),
                Point::new(hi.x.max(p.x), hi.y.max(p.y)),
            )
        },
    );
    let span = (hi.x - lo.x).max(hi.y - lo.y);
    let cell = (span / (vertices.len() as f64).sqrt()).max(4.0 * width);
    let key = |p: Point| {
        (
            ((p.x - lo.x) / cell).floor() as i64,
            ((p.y - lo.y) / cell).floor() as i64,
        )
    };
    let mut grid: std::collections::HashMap<(i64, i64), Vec<usize>> = Default::default();
    for (i, &p) in vertices.iter().enumerate() {
        grid.entry(key(p)).or_default().push(i);
    }
    let old_markers = std::mem::take(&mut pslg.segment_markers);
    let mut segments = Vec::with_capacity(pslg.segments.len());
    let mut seg_markers = Vec::with_capacity(pslg.segments.len());
    let mut seen = std::collections::HashSet::new();
    let mut on: Vec<(f64, usize)> = Vec::new();
    let mut cells = std::collections::HashSet::new();
    for (s, &[a, b]) in pslg.segments.iter().enumerate() {
        let (a, b) = (at(a), at(b));
        if a == b {
            continue;
        }
        let (pa, pb) = (vertices[a], vertices[b]);
        let (dx, dy) = (pb.x - pa.x, pb.y - pa.y);
        let len = dx.hypot(dy);
        let steps = (2.0 * len / cell).ceil().min(1e7) as usize + 1;
        cells.clear();
        for k in 0..=steps {
            let t = k as f64 / steps as f64;
            let (cx, cy) = key(Point::new(pa.x + t * dx, pa.y + t * dy));
            for ox in -1..=1 {
                for oy in -1..=1 {
                    cells.insert((cx + ox, cy + oy));
                }
            }
        }
        on.clear();
        for c in &cells {
            for &v in grid.get(c).into_iter().flatten() {
                if v == a || v == b {
                    continue;
                }
                let p = vertices[v];
                let (wx, wy) = (p.x - pa.x, p.y - pa.y);
                let t = (wx * dx + wy * dy) / (len * len);
                if t > 0.0 && t < 1.0 && (dx * wy - dy * wx).abs() / len <= width {
                    on.push((t, v));
                }
            }
        }
        on.sort_by(|x, y| x.0.total_cmp(&y.0));
        changes += on.len();
        let marker = old_markers.get(s).copied().unwrap_or(0);
        let chain = std::iter::once(a)
            .chain(on.iter().map(|&(_, v)| v))
            .chain(std::iter::once(b));
        let mut prev = usize::MAX;
        for v in chain {
            if prev != usize::MAX && prev != v && seen.insert((prev.min(v), prev.max(v))) {
                segments.push([prev, v]);
                seg_markers.push(marker);
            }
            prev = v;
        }
    }
    pslg.vertices = vertices;
    if !pslg.vertex_markers.is_empty() {
        pslg.vertex_markers = markers;
    }
    pslg.segments = segments;
    pslg.segment_markers = seg_markers;
    changes
}

fn twin_across_segment(mesh: &crate::mesh::Mesh, e: EdgeId) -> Option<EdgeId> {
    match mesh.twin(e) {
        Some(tw) if mesh.is_subsegment(e) => Some(tw),
        _ => None,
    }
}

/// Hole points by nesting (the even–odd rule over [`faces`]): one point in each face of even
/// depth. For `holes=auto` on inputs that carry no fill rule (`.poly` and `.node` files).
pub fn holes_by_nesting(pslg: &Pslg) -> Result<Vec<Point>, InputError> {
    Ok(faces(pslg)?
        .into_iter()
        .filter(|f| f.depth % 2 == 0)
        .map(|f| f.at)
        .collect())
}
