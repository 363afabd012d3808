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
pub fn outline(pslg: &Pslg, classify: impl Fn(Point) -> Option<f64>) -> Result<Pslg, InputError> {
    let (im, face_of, faces) = analyse(pslg)?;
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
    for (f, c) in faces.iter().zip(&class) {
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
