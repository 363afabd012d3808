//! The initial constrained Delaunay triangulation (Appendix A, Line 1) and the removal of
//! exterior triangles and holes (Line 2, §7.1, Fig. A.3).
//!
//! spade builds the CDT of the vertices and segments (bulk loading, then
//! `add_constraint_and_split` for the segments that cross, overlap or pass through a
//! vertex); the result is copied into the engine's own [`Mesh`], where every later change
//! happens. Each constraint edge of that CDT is a *segment* of the closed PSLG (§1: the input
//! is split where segments cross or meet vertices); `segment_input` maps it back to the input.//!
//! Phases, each in its own part: `cdt_of` (spade's CDT, vertices in BRIO order),
//! `domain` (the copy into the engine's mesh, the segments marked and mapped back to the
//! input, the exterior and the holes carved, §7.1), and here the input cleaned (duplicates
//! merged, segments checked) and the phases run in order.

mod cdt_of;
mod domain;

use cdt_of::spade_cdt;
use domain::{carve_domain, copy_mesh, mark_segments};

use crate::geometry::{orient2d, signed_area, Point};
use crate::mesh::{EdgeId, Mesh, TriId, VertexId, NONE};
use crate::pslg::{validate_basic, InputError, InputNote, Pslg};
use spade::handles::FixedVertexHandle;
use spade::{ConstrainedDelaunayTriangulation, Point2, Triangulation};

/// A segment of the closed PSLG: an edge of the initial CDT that must be preserved.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    pub a: VertexId,
    pub b: VertexId,
    /// The input segment it comes from (the first, where several overlap).
    pub input: u32,
}

/// Options of the initial triangulation.
#[derive(Clone, Debug, Default)]
pub struct BuildOptions {
    /// Mesh the whole convex hull, its edges becoming segments (Triangle's `-c`).
    pub convex_hull: bool,
    /// Keep triangles outside the segments (no exterior removal; the hull becomes segments).
    /// Useful to show Fig. A.3 and Fig. 34: exterior features refine the mesh.
    pub keep_exterior: bool,
    /// Directed input-vertex pairs `(a, b)`, each an edge of the PSLG's segments, whose right
    /// side is outside the domain: the triangle there is carved away with everything it
    /// reaches without crossing a segment. Used to refine a previous mesh (`-r`), whose
    /// domain is the union of its triangles rather than what hole points describe.
    pub outside: Vec<[usize; 2]>,
}

/// The initial CDT restricted to the domain.
#[derive(Clone, Debug)]
pub struct InitialMesh {
    pub mesh: Mesh,
    pub segments: Vec<Segment>,
    /// For each mesh vertex, the input vertex it was made from; vertices created at crossings
    /// map to `NONE`.
    pub vertex_input: Vec<u32>,
    /// For each input vertex, the mesh vertex it became (duplicates map to the survivor).
    pub input_map: Vec<VertexId>,
    /// Input repairs, reported.
    pub notes: Vec<InputNote>,
    /// Area of the domain (sum of the initial triangles).
    pub domain_area: f64,
    /// Shortest edge at each vertex in the full CDT (the insertion radius of input vertices,
    /// §3.3: distance to the nearest visible input vertex).
    pub input_radius: Vec<f64>,
}

fn key(a: impl Into<u32>, b: impl Into<u32>) -> u64 {
    ((a.into() as u64) << 32) | b.into() as u64
}

/// Does a build with these notes need [`repair_crossings`]? Crossings are split at computed
/// points (rounded off both segments' lines); spade's triangulation around them can then miss
/// the constrained Delaunay property by a flip (found by the robustness tests).
pub fn needs_repair(notes: &[InputNote]) -> bool {
    notes.iter().any(|n| {
        matches!(
            n,
            InputNote::SegmentsCross { .. }
                | InputNote::SegmentsOverlap { .. }
                | InputNote::VertexOnSegment { .. }
        )
    })
}

/// Restores the constrained Delaunay property of `m` with Lawson's flips (a no-op on a
/// valid CDT).
pub fn repair_crossings(m: &mut Mesh) {
    let mut stack: Vec<EdgeId> = m
        .triangles()
        .flat_map(|t| [t.edge(0), t.edge(1), t.edge(2)])
        .collect();
    let mut changed = Vec::new();
    m.legalize(&mut stack, &mut changed);
    for t in changed {
        if m.is_alive(t) {
            m.touch_tri(t);
        }
    }
}

/// Builds the initial CDT of `pslg` and removes what lies outside the domain: a valid
/// constrained Delaunay triangulation of the domain (Fig. A.1, Lines 1–2).
pub fn build(pslg: &Pslg, opts: &BuildOptions) -> Result<InitialMesh, InputError> {
    let mut im = build_raw(pslg, opts)?;
    if needs_repair(&im.notes) {
        repair_crossings(&mut im.mesh);
    }
    Ok(im)
}

fn build_raw(pslg: &Pslg, opts: &BuildOptions) -> Result<InitialMesh, InputError> {
    validate_basic(pslg)?;
    let mut notes = Vec::new();
    let Merged {
        points,
        input_map,
        mut vertex_input,
    } = merge_duplicates(pslg, &mut notes)?;
    let (segs, seg_src) = clean_segments(pslg, &input_map, &mut notes);
    let (cdt, handle) = spade_cdt(&points, &vertex_input, &segs)?;
    let (mut mesh, constraint_keys, input_radius) =
        copy_mesh(&cdt, &handle, &points, &mut vertex_input)?;
    let segments = mark_segments(
        &mut mesh,
        constraint_keys,
        opts,
        (&segs, &seg_src),
        &vertex_input,
        &mut notes,
    );
    carve_domain(&mut mesh, pslg, opts, &input_map, &mut notes)?;
    let domain_area = mesh
        .triangles()
        .map(|t| {
            let [a, b, c] = mesh.tri_points(t);
            signed_area(a, b, c)
        })
        .sum();
    Ok(InitialMesh {
        mesh,
        segments,
        vertex_input,
        input_map,
        notes,
        domain_area,
        input_radius,
    })
}

type Cdt = ConstrainedDelaunayTriangulation<Point2<f64>>;

/// The input's vertices with exact duplicates merged (deterministically: sorted by
/// coordinates, the first kept).
struct Merged {
    points: Vec<Point>,
    /// For each input vertex, its mesh vertex.
    input_map: Vec<VertexId>,
    /// For each mesh vertex, its input vertex.
    vertex_input: Vec<u32>,
}

/// Phase 1: merge exact duplicates.
fn merge_duplicates(pslg: &Pslg, notes: &mut Vec<InputNote>) -> Result<Merged, InputError> {
    let n_in = pslg.vertices.len();
    let mut order: Vec<usize> = (0..n_in).collect();
    order.sort_by(|&i, &j| {
        let (p, q) = (pslg.vertices[i], pslg.vertices[j]);
        p.x.total_cmp(&q.x)
            .then(p.y.total_cmp(&q.y))
            .then(i.cmp(&j))
    });
    let mut survivor = vec![usize::MAX; n_in];
    for w in 0..n_in {
        let i = order[w];
        if w > 0 {
            let j = order[w - 1];
            let (p, q) = (pslg.vertices[i], pslg.vertices[j]);
            if p.x == q.x && p.y == q.y {
                // -0.0 == 0.0 as well
                survivor[i] = survivor[j];
                notes.push(InputNote::DuplicateVertex {
                    index: i,
                    same_as: survivor[j],
                });
                continue;
            }
        }
        survivor[i] = i;
    }
    let mut input_map = vec![VertexId(0); n_in];
    let mut vertex_input: Vec<u32> = Vec::new();
    let mut points: Vec<Point> = Vec::new();
    for i in 0..n_in {
        if survivor[i] == i {
            input_map[i] = VertexId::from_index(points.len());
            vertex_input.push(i as u32);
            points.push(pslg.vertices[i]);
        }
    }
    for i in 0..n_in {
        input_map[i] = input_map[survivor[i]];
    }
    if points.len() < 3 {
        return Err(InputError::TooFewVertices {
            count: points.len(),
        });
    }
    Ok(Merged {
        points,
        input_map,
        vertex_input,
    })
}

/// Phase 2: the segments in mesh numbering (with the input segment each comes from),
/// degenerate and repeated ones dropped.
fn clean_segments(
    pslg: &Pslg,
    input_map: &[VertexId],
    notes: &mut Vec<InputNote>,
) -> (Vec<[usize; 2]>, Vec<usize>) {
    let mut segs: Vec<[usize; 2]> = Vec::new();
    let mut seg_src: Vec<usize> = Vec::new();
    {
        let mut seen: Vec<(u64, usize)> = Vec::new();
        for (i, s) in pslg.segments.iter().enumerate() {
            let (a, b) = (input_map[s[0]], input_map[s[1]]);
            if a == b {
                notes.push(InputNote::DegenerateSegment {
                    index: i,
                    vertex: s[0],
                });
                continue;
            }
            seen.push((key(a.min(b), a.max(b)), i));
        }
        seen.sort_unstable();
        let mut keep = vec![false; pslg.segments.len()];
        for w in 0..seen.len() {
            if w > 0 && seen[w].0 == seen[w - 1].0 {
                // find the first of the run
                let mut f = w - 1;
                while f > 0 && seen[f - 1].0 == seen[w].0 {
                    f -= 1;
                }
                notes.push(InputNote::DuplicateSegment {
                    index: seen[w].1,
                    same_as: seen[f].1,
                });
                continue;
            }
            keep[seen[w].1] = true;
        }
        for (i, s) in pslg.segments.iter().enumerate() {
            if keep[i] {
                segs.push([(input_map[s[0]]).index(), (input_map[s[1]]).index()]);
                seg_src.push(i);
            }
        }
    }
    (segs, seg_src)
}
