//! Corner-lopping (§6.1, Fig. 22; Bern, Eppstein and Gilbert; Ruppert), the traditional way
//! of handling small input angles, kept as a comparison mode for the Terminator (Fig. 23).
//!
//! Every apex `a` of an input angle below 60° (measured inside the domain) is shielded: a
//! circle of radius `lfs(a)/3` (lfs of the original PSLG, §3.2) meets the segments at `a`;
//! the arcs between them that lie inside the domain are divided into arcs of at most 60°;
//! the chords of those arcs ("shield edges") become segments of a modified PSLG `X'` that no
//! longer contains `a`, and the segments at `a` are shortened to the circle. `X'` is refined
//! as usual; afterwards each lopped corner is filled with a fan of triangles around `a`
//! ([`fill_corner`], called by [`crate::Refiner`] as its last steps, one
//! [`crate::Event::FillCorner`] each). [`build_lopped`] composes the plan with the build.

use crate::build::{build, needs_repair, repair_crossings, BuildOptions, InitialMesh, Segment};
use crate::geometry::Point;
use crate::lfs::LocalFeatureSize;
use crate::mesh::{prev, sorted_pair as sorted, EdgeId, Mesh, TriId, VertexId, NONE};
use crate::pslg::{InputError, InputNote, Pslg};

/// A lopped corner waiting for its fan (§6.1), in the refiner's vertex numbering.
#[derive(Clone, Debug)]
pub struct LopCorner {
    pub apex: VertexId,
    pub chords: Vec<(VertexId, VertexId)>,
    pub spokes: Vec<(VertexId, u32)>,
    pub area: f64,
}

/// The initial mesh of a corner-lopping run.
pub enum Lopped {
    /// `X'` triangulated (its vertex and segment maps composed with the input's), and the
    /// corners to fill at the end.
    Planned {
        initial: InitialMesh,
        corners: Vec<LopCorner>,
        /// φ of the original input (Table 1), measured before lopping.
        phi: f64,
    },
    /// The plan did not account for the domain exactly: the original CDT, with a note.
    Skipped(InitialMesh),
}

/// Builds the original CDT, plans the lopping and triangulates `X'` (§6.1, Fig. 22).
pub fn build_lopped(pslg: &Pslg, opts: &BuildOptions) -> Result<Lopped, InputError> {
    let orig = build(pslg, opts)?;
    let plan = plan(&orig, pslg);
    // X' already has the hull's edges as segments (when meshing the hull): its own
    // hull would include the lopped apices again.
    let xopts = BuildOptions {
        convex_hull: false,
        keep_exterior: opts.keep_exterior,
        outside: Vec::new(),
    };
    let built_x = build(&plan.pslg, &xopts);
    let lopped: f64 = plan.corners.iter().map(|c| c.area).sum();
    // The plan must account for the domain exactly: X' plus the lopped corners.
    let consistent = built_x.as_ref().is_ok_and(|x| {
        (x.domain_area + lopped - orig.domain_area).abs() <= 1e-7 * orig.domain_area.abs() + 1e-300
    });
    if !consistent {
        let mut im = orig;
        im.notes.push(InputNote::CornerLoppingSkipped);
        return Ok(Lopped::Skipped(im));
    }
    let mut im = built_x?;
    // The original's crossings were repaired in it; X' is triangulated anew.
    if needs_repair(&orig.notes) {
        repair_crossings(&mut im.mesh);
    }
    let n0 = orig.mesh.points.len();
    let xmap = im.input_map.clone();
    // X' keeps the original mesh's vertices first: compose the vertex maps.
    for vi in im.vertex_input.iter_mut() {
        *vi = if (*vi as usize) < n0 {
            orig.vertex_input[*vi as usize]
        } else {
            NONE
        };
    }
    im.input_map = orig
        .input_map
        .iter()
        .map(|&v| {
            im.input_map
                .get(v.index())
                .copied()
                .unwrap_or(VertexId::NONE)
        })
        .collect();
    for sg in im.segments.iter_mut() {
        sg.input = plan
            .segment_input
            .get(sg.input as usize)
            .copied()
            .unwrap_or(NONE);
    }
    let corners: Vec<LopCorner> = plan
        .corners
        .iter()
        .map(|c| {
            let xm = |v: usize| xmap.get(v).copied().unwrap_or(VertexId::NONE);
            LopCorner {
                apex: xm(c.apex),
                chords: c
                    .chords
                    .iter()
                    .map(|ch| sorted([xm(ch[0]), xm(ch[1])]))
                    .collect(),
                spokes: c.spokes.iter().map(|&(v, inp)| (xm(v), inp)).collect(),
                area: c.area,
            }
        })
        .collect();
    im.notes = orig.notes;
    im.domain_area = orig.domain_area;
    // X' numbers its input like the original: its input map is the composed one.
    Ok(Lopped::Planned {
        initial: im,
        corners,
        phi: crate::cluster::smallest_domain_angle(&orig.mesh),
    })
}

/// Fills a lopped corner with a fan of triangles around its apex (§6.1, Fig. 22), makes
/// the spokes along input segments subsegments (of new segments, appended to `segments`), and
/// restores the constrained Delaunay property inside the corner by flips (the shield edges are
/// subsegments, so no flip leaves it). Returns the number of fan triangles.
pub fn fill_corner(mesh: &mut Mesh, segments: &mut Vec<Segment>, c: &LopCorner) -> usize {
    let a = c.apex;
    let mut border: Vec<EdgeId> = Vec::new();
    for t in mesh.triangles() {
        for k in 0..3 {
            let h = t.edge(k);
            if mesh.twin[h] == EdgeId::NONE && mesh.is_subsegment(h) {
                let sg = &segments[mesh.seg[h] as usize];
                if c.chords.contains(&sorted([sg.a, sg.b])) {
                    border.push(h);
                }
            }
        }
    }
    let mut spokes: Vec<(VertexId, VertexId, EdgeId)> = Vec::new();
    let mut fan: Vec<TriId> = Vec::new();
    for &h in &border {
        let (u, w) = (mesh.org(h), mesh.dest(h));
        let region = mesh.region[h.tri()];
        let t = mesh.alloc_tri([w, u, a], region);
        mesh.link(t.edge(0), h);
        mesh.seg[t.edge(0)] = mesh.seg[h];
        spokes.push((u, a, t.edge(1)));
        spokes.push((a, w, t.edge(2)));
        mesh.touch_tri(t);
        fan.push(t);
    }
    // Pair the spokes: u -> a with a -> u.
    let mut keyed: Vec<((VertexId, VertexId), EdgeId)> = spokes
        .iter()
        .map(|&(x, y, e)| (sorted([x, y]), e))
        .collect();
    keyed.sort_unstable();
    for pair in keyed.windows(2) {
        if pair[0].0 == pair[1].0 {
            mesh.link(pair[0].1, pair[1].1);
        }
    }
    // Spokes along input segments are subsegments of new segments (apex to the circle). They
    // are looked up among the fan's own spokes: when the lopped sectors are not adjacent (an
    // apex with exterior sectors between them) the apex's star is several fans, and a walk
    // around it from one half-edge would miss the others.
    for &(p, input) in &c.spokes {
        let Some(&(_, _, e)) = spokes.iter().find(|&&(x, y, _)| x == p || y == p) else {
            continue;
        };
        let id = segments.len() as u32;
        segments.push(Segment { a, b: p, input });
        mesh.seg[e] = id;
        let tw = mesh.twin[e];
        if tw != EdgeId::NONE {
            mesh.seg[tw] = id;
        }
    }
    // Several fans at the apex: its star cannot be walked from one half-edge (see
    // `Mesh::pinched`). A single fan has at most two spokes on the boundary.
    let open = spokes
        .iter()
        .filter(|&&(_, _, e)| mesh.twin[e] == EdgeId::NONE)
        .count();
    if open > 2 {
        mesh.pinched[a] = true;
    }
    let mut stack: Vec<EdgeId> = fan.iter().flat_map(|&t| [t.edge(1), t.edge(2)]).collect();
    let mut changed = Vec::new();
    mesh.legalize(&mut stack, &mut changed);
    for &t in changed.iter().chain(fan.iter()) {
        if mesh.is_alive(t) {
            mesh.touch_tri(t);
        }
    }
    fan.len()
}

/// One lopped corner of the plan (indices are vertices of `X'`).
#[derive(Clone, Debug, PartialEq)]
pub struct PlannedCorner {
    /// The apex (kept in `X'`'s vertex list, but outside its domain).
    pub apex: usize,
    /// The shield's chords (segments of `X'`).
    pub chords: Vec<[usize; 2]>,
    /// The points where the apex's segments meet the circle, with the input segment each
    /// comes from: the spokes along input segments.
    pub spokes: Vec<(usize, u32)>,
    /// Area of the lopped polygon (what the fan gives back).
    pub area: f64,
}

/// The modified PSLG `X'` and its lopped corners.
#[derive(Clone, Debug)]
pub struct LopPlan {
    pub pslg: Pslg,
    /// `X'`'s segment `i` comes from input segment `input[i]` (`NONE` for chords).
    pub segment_input: Vec<u32>,
    pub corners: Vec<PlannedCorner>,
}

/// Plans the lopping of the initial CDT `im` of the input (its vertices keep their indices as
/// the first vertices of `X'`). `holes`, `regions` are the input's.
pub fn plan(im: &InitialMesh, input: &Pslg) -> LopPlan {
    let m = &im.mesh;
    let n0 = m.points.len();
    let feature_pslg = Pslg {
        vertices: m.points.clone(),
        segments: im
            .segments
            .iter()
            .map(|s| [s.a.index(), s.b.index()])
            .collect(),
        ..Pslg::default()
    };
    let lfs = LocalFeatureSize::new(&feature_pslg);
    // Segments at each vertex: (angle, segment index).
    let mut at: Vec<Vec<(f64, usize)>> = vec![Vec::new(); n0];
    for (i, s) in im.segments.iter().enumerate() {
        let (a, b) = (m.pt(s.a), m.pt(s.b));
        at[s.a].push(((b.y - a.y).atan2(b.x - a.x), i));
        at[s.b].push(((a.y - b.y).atan2(a.x - b.x), i));
    }
    let mut vertices = m.points.clone();
    let mut corners = Vec::new();
    let mut holes = input.holes.clone();
    // (apex, segment) -> the X' vertex where the segment meets the apex's circle.
    let mut cut: Vec<(usize, usize, usize)> = Vec::new();
    for (a, segs) in at.iter_mut().enumerate() {
        if segs.len() < 2 || m.vert_edge[a] == EdgeId::NONE {
            continue;
        }
        segs.sort_by(|x, y| x.0.total_cmp(&y.0));
        let pa = m.pt(VertexId::from_index(a));
        let k = segs.len();
        // Sectors: from segs[j] counterclockwise to segs[j+1].
        let sectors: Vec<(f64, f64, bool)> = (0..k)
            .map(|j| {
                let t0 = segs[j].0;
                let mut t1 = segs[(j + 1) % k].0;
                if t1 <= t0 {
                    t1 += std::f64::consts::TAU;
                }
                let mid = 0.5 * (t0 + t1);
                (
                    t0,
                    t1 - t0,
                    interior_direction(im, VertexId::from_index(a), mid),
                )
            })
            .collect();
        let small = sectors
            .iter()
            .any(|&(_, d, inside)| inside && d.to_degrees() < 60.0);
        if !small {
            continue;
        }
        let rho = lfs.at_vertex(a) / 3.0;
        // The shield's points must be distinct from the apex and each other in doubles.
        let mag = pa.x.abs().max(pa.y.abs());
        if !(rho.is_finite() && rho > mag * 1e-9 && rho > 0.0) {
            continue;
        }
        let on_circle = |t: f64| Point::new(pa.x + rho * t.cos(), pa.y + rho * t.sin());
        let first = vertices.len();
        for &(t, s) in segs.iter() {
            vertices.push(on_circle(t));
            cut.push((a, s, vertices.len() - 1));
        }
        let mut chords = Vec::new();
        let mut area = 0.0;
        for (j, &(t0, d, inside)) in sectors.iter().enumerate() {
            if !inside {
                continue;
            }
            let n = ((d.to_degrees() / 60.0) - 1e-9).ceil().max(1.0) as usize;
            let mut prev_v = first + j;
            for i in 1..=n {
                let v = if i == n {
                    first + (j + 1) % k
                } else {
                    vertices.push(on_circle(t0 + d * i as f64 / n as f64));
                    vertices.len() - 1
                };
                chords.push([prev_v, v]);
                let (p, q) = (vertices[prev_v], vertices[v]);
                area += 0.5 * ((p.x - pa.x) * (q.y - pa.y) - (p.y - pa.y) * (q.x - pa.x));
                prev_v = v;
            }
        }
        if sectors.iter().all(|s| s.2) {
            // A closed shield: its inside is a hole of X'.
            let (t0, d, _) = sectors[0];
            holes.push(on_circle(t0 + d / 2.0).sub(pa).scale(0.5).add(pa));
        }
        let spokes = segs
            .iter()
            .enumerate()
            .map(|(j, &(_, s))| (first + j, im.segments[s].input))
            .collect();
        corners.push(PlannedCorner {
            apex: a,
            chords,
            spokes,
            area,
        });
    }
    let cut_of = |a: usize, s: usize| {
        cut.iter()
            .find(|c| c.0 == a && c.1 == s)
            .map(|c| c.2)
            .unwrap_or(a)
    };
    let mut segments = Vec::new();
    let mut segment_input = Vec::new();
    for (i, s) in im.segments.iter().enumerate() {
        segments.push([cut_of(s.a.index(), i), cut_of(s.b.index(), i)]);
        segment_input.push(s.input);
    }
    for c in &corners {
        for ch in &c.chords {
            segments.push(*ch);
            segment_input.push(NONE);
        }
    }
    LopPlan {
        pslg: Pslg {
            vertices,
            segments,
            holes,
            regions: input.regions.clone(),
            ..Pslg::default()
        },
        segment_input,
        corners,
    }
}

/// Does the direction at angle `t` from vertex `a` point into the domain (into one of the
/// triangles at `a`)?
fn interior_direction(im: &InitialMesh, a: VertexId, t: f64) -> bool {
    let m = &im.mesh;
    let d = Point::new(t.cos(), t.sin());
    let cross = |u: Point, v: Point| u.x * v.y - u.y * v.x;
    let pa = m.pt(a);
    let mut inside = false;
    let mut check = |h: EdgeId| {
        let u = m.pt(m.dest(h)).sub(pa);
        let v = m.pt(m.org(prev(h))).sub(pa);
        if cross(u, d) > 0.0 && cross(d, v) > 0.0 {
            inside = true;
            return false;
        }
        true
    };
    if m.pinched.get(a.index()).copied().unwrap_or(false) {
        for t in m.triangles() {
            for k in 0..3 {
                if m.org(t.edge(k)) == a && !check(t.edge(k)) {
                    return true;
                }
            }
        }
        return inside;
    }
    m.for_each_out_edge(a, check);
    inside
}
