//! From spade's CDT to the engine's mesh: the copy, the segments marked and mapped back to the
//! input (crossings, vertices on segments, overlaps reported), the exterior and the holes
//! carved away (Appendix A Line 2, §7.1, Fig. A.3).

use super::*;

/// Phase 4: the CDT copied into the engine's mesh (our vertices first, in input order, then
/// those spade made at crossings), twins linked. Returns the mesh, the constraint edges'
/// keys and the input vertices' insertion radii (the shortest incident edge, §3.3).
pub(super) fn copy_mesh(
    cdt: &Cdt,
    handle: &[FixedVertexHandle],
    points: &[Point],
    vertex_input: &mut Vec<u32>,
) -> Result<(Mesh, Vec<u64>, Vec<f64>), InputError> {
    // Mesh numbering: our vertices first (in input order), then those spade made at
    // crossings, in spade's order.
    let mut mesh = Mesh::default();
    let mut to_mesh = vec![VertexId::NONE; cdt.num_vertices()];
    for (i, h) in handle.iter().enumerate() {
        to_mesh[h.index()] = VertexId::from_index(i);
    }
    for p in points {
        mesh.add_vertex(*p);
    }
    for v in cdt.vertices() {
        let i = v.fix().index();
        if to_mesh[i] == VertexId::NONE {
            let p = v.position();
            to_mesh[i] = mesh.add_vertex(Point::new(p.x, p.y));
        }
    }
    while vertex_input.len() < mesh.points.len() {
        vertex_input.push(NONE);
    }
    let mut constraint_keys: Vec<u64> = cdt
        .undirected_edges()
        .filter(|e| e.is_constraint_edge())
        .map(|e| {
            let [a, b] = e.vertices().map(|v| to_mesh[v.fix().index()]);
            key(a.min(b), a.max(b))
        })
        .collect();
    constraint_keys.sort_unstable();
    let mut directed: Vec<(u64, EdgeId)> = Vec::with_capacity(cdt.num_inner_faces() * 3);
    for f in cdt.inner_faces() {
        let mut v = f.vertices().map(|v| to_mesh[v.fix().index()]);
        let [a, b, c] = v.map(|i| mesh.pt(i));
        let o = orient2d(a, b, c);
        if o == 0.0 {
            return Err(InputError::Triangulation(
                "spade produced a flat triangle".into(),
            ));
        }
        if o < 0.0 {
            v.swap(1, 2);
        }
        let t = mesh.alloc_tri(v, 0);
        for k in 0..3 {
            let e = t.edge(k);
            let (a, b) = (mesh.org(e), mesh.dest(e));
            directed.push((key(a.min(b), a.max(b)), e));
        }
    }
    // Keyed by the undirected edge: the two halves of an edge sort next to each other (one
    // sort and a linear pass; a binary search per half-edge was most of the build's time).
    directed.sort_unstable();
    let mut i = 0;
    while i + 1 < directed.len() {
        if directed[i].0 == directed[i + 1].0 {
            let (e, f) = (directed[i].1, directed[i + 1].1);
            // Two triangles on the same side of an edge, or three at one edge: spade's
            // triangulation overlaps itself (seen with many segments crossing at nearly one
            // point, coordinates near 1e9). An error naming the place, not an invalid mesh.
            let third = directed.get(i + 2).is_some_and(|d| d.0 == directed[i].0);
            if mesh.org(e) == mesh.org(f) || third {
                let (a, b) = (mesh.pt(mesh.org(e)), mesh.pt(mesh.dest(e)));
                return Err(InputError::Triangulation(format!(
                    "the triangulation overlaps itself at the edge ({}, {})–({}, {}): segments \
                     cross at nearly one point there; move them apart",
                    a.x, a.y, b.x, b.y
                )));
            }
            mesh.twin[e] = f;
            mesh.twin[f] = e;
            i += 2;
        } else {
            i += 1;
        }
    }

    // Insertion radii of input vertices: the shortest incident edge of the full CDT.
    let mut input_radius = vec![f64::INFINITY; mesh.points.len()];
    for &(k, _) in &directed {
        let (a, b) = ((k >> 32) as usize, (k & 0xffff_ffff) as usize);
        let d = mesh.points[a].dist(mesh.points[b]);
        input_radius[a] = input_radius[a].min(d);
        input_radius[b] = input_radius[b].min(d);
    }
    Ok((mesh, constraint_keys, input_radius))
}

/// Phase 5: the segments are the constraint edges, plus the hull when it is meshed; every
/// half-edge on one is marked, and each is traced back to its input segment.
pub(super) fn mark_segments(
    mesh: &mut Mesh,
    constraint_keys: Vec<u64>,
    opts: &BuildOptions,
    (segs, seg_src): (&[[usize; 2]], &[usize]),
    vertex_input: &[u32],
    notes: &mut Vec<InputNote>,
) -> Vec<Segment> {
    let mut seg_keys = constraint_keys;
    if opts.convex_hull || opts.keep_exterior {
        for t in mesh.slots() {
            for e in Mesh::half_edges(t) {
                if mesh.twin[e] == EdgeId::NONE {
                    let (a, b) = (mesh.org(e), mesh.dest(e));
                    seg_keys.push(key(a.min(b), a.max(b)));
                }
            }
        }
        seg_keys.sort_unstable();
        seg_keys.dedup();
    }
    let mut segments: Vec<Segment> = seg_keys
        .iter()
        .map(|&k| Segment {
            a: VertexId((k >> 32) as u32),
            b: VertexId(k as u32),
            input: NONE,
        })
        .collect();
    for t in mesh.slots() {
        for e in Mesh::half_edges(t) {
            let (a, b) = (mesh.org(e), mesh.dest(e));
            if let Ok(i) = seg_keys.binary_search(&key(a.min(b), a.max(b))) {
                mesh.seg[e] = i as u32;
            }
        }
    }
    trace_input_segments(segs, seg_src, mesh, &mut segments, vertex_input, notes);
    segments
}

/// Phase 6: the domain. Flood fill from the hull (unless kept) and from each hole point,
/// never crossing a segment (§7.1, Fig. A.3); regions by flood fill from their points, later
/// regions taking precedence; what lies outside is removed.
pub(super) fn carve_domain(
    mesh: &mut Mesh,
    pslg: &Pslg,
    opts: &BuildOptions,
    input_map: &[VertexId],
    notes: &mut Vec<InputNote>,
) -> Result<(), InputError> {
    let slots = mesh.num_slots();
    let mut dead = vec![false; slots];
    let mut stack: Vec<TriId> = Vec::new();
    if !opts.outside.is_empty() {
        // The triangle to the right of each directed edge a→b holds the half-edge b→a.
        let mut by_ends = std::collections::HashMap::new();
        for t in mesh.slots() {
            for e in Mesh::half_edges(t) {
                by_ends.insert((mesh.org(e), mesh.dest(e)), e);
            }
        }
        for &[a, b] in &opts.outside {
            let (a, b) = (input_map[a], input_map[b]);
            if let Some(&e) = by_ends.get(&(b, a)) {
                if !dead[e.tri()] {
                    dead[e.tri()] = true;
                    stack.push(e.tri());
                }
            }
        }
    }
    if !(opts.convex_hull || opts.keep_exterior) {
        for t in mesh.slots() {
            for e in Mesh::half_edges(t) {
                if mesh.twin[e] == EdgeId::NONE && !mesh.is_subsegment(e) && !dead[t] {
                    dead[t] = true;
                    stack.push(t);
                }
            }
        }
    }
    let mut hint = TriId(0);
    for (index, h) in pslg.holes.iter().enumerate() {
        match mesh.locate(hint, *h) {
            Some(t) => {
                hint = t;
                if !dead[t] {
                    dead[t] = true;
                    stack.push(t);
                }
            }
            None => notes.push(InputNote::HoleOutsideDomain { index }),
        }
    }
    while let Some(t) = stack.pop() {
        for k in 0..3 {
            let e = t.edge(k);
            let tw = mesh.twin[e];
            if tw != EdgeId::NONE && !mesh.is_subsegment(e) && !dead[tw.tri()] {
                dead[tw.tri()] = true;
                stack.push(tw.tri());
            }
        }
    }
    // Regions: flood fill from each region point, later regions taking precedence.
    for (index, r) in pslg.regions.iter().enumerate() {
        let Some(t0) = mesh.locate(hint, r.at) else {
            notes.push(InputNote::RegionOutsideDomain { index });
            continue;
        };
        if dead[t0] {
            notes.push(InputNote::RegionOutsideDomain { index });
            continue;
        }
        let id = index as u32 + 1;
        let mut seen = vec![false; slots];
        seen[t0] = true;
        stack.push(t0);
        while let Some(t) = stack.pop() {
            mesh.region[t] = id;
            for k in 0..3 {
                let e = t.edge(k);
                let tw = mesh.twin[e];
                if tw != EdgeId::NONE && !mesh.is_subsegment(e) && !seen[tw.tri()] {
                    seen[tw.tri()] = true;
                    stack.push(tw.tri());
                }
            }
        }
    }
    for t in mesh.slots() {
        if dead[t] {
            for e in Mesh::half_edges(t) {
                let tw = mesh.twin[e];
                if tw != EdgeId::NONE {
                    mesh.twin[tw] = EdgeId::NONE;
                }
            }
            mesh.kill_tri(t);
        }
    }
    if mesh.num_triangles() == 0 {
        return Err(InputError::EmptyDomain);
    }
    mesh.rebuild_vert_edges();
    Ok(())
}

/// Follows each input segment along the constraint edges from one end to the other, to map
/// segments back to input segments and to report crossings, vertices on segments and
/// overlaps.
fn trace_input_segments(
    segs: &[[usize; 2]],
    seg_src: &[usize],
    mesh: &Mesh,
    segments: &mut [Segment],
    vertex_input: &[u32],
    notes: &mut Vec<InputNote>,
) {
    let nv = mesh.points.len();
    // CSR adjacency over segments.
    let mut deg = vec![0u32; nv + 1];
    for s in segments.iter() {
        deg[s.a.index() + 1] += 1;
        deg[s.b.index() + 1] += 1;
    }
    for i in 0..nv {
        deg[i + 1] += deg[i];
    }
    let mut fill = deg.clone();
    let mut adj = vec![0u32; deg[nv] as usize];
    for (i, s) in segments.iter().enumerate() {
        adj[fill[s.a] as usize] = i as u32;
        fill[s.a] += 1;
        adj[fill[s.b] as usize] = i as u32;
        fill[s.b] += 1;
    }
    // For crossing vertices: which input segments pass through them.
    let mut through: Vec<(u32, u32)> = Vec::new(); // (vertex, input segment)
    for (k, &[a, b]) in segs.iter().enumerate() {
        let input = seg_src[k] as u32;
        let (a, b) = (a as u32, b as u32);
        let pb = mesh.pt(VertexId(b));
        let mut u = a;
        let mut steps = 0;
        while u != b && steps <= nv {
            steps += 1;
            let pu = mesh.pt(VertexId(u));
            let dir = pb.sub(pu);
            let dl = dir.norm2().sqrt();
            let mut best: Option<(f64, u32, u32)> = None;
            for &si in &adj[deg[u as usize] as usize..deg[u as usize + 1] as usize] {
                let s = segments[si as usize];
                let w = if s.a == VertexId(u) { s.b } else { s.a };
                let pw = mesh.pt(w);
                let d = pw.sub(pu);
                let cos = d.dot(dir) / (d.norm2().sqrt() * dl);
                if pw.dist2(pb) < pu.dist2(pb) && cos > 1.0 - 1e-9 && best.is_none_or(|b| cos > b.0)
                {
                    best = Some((cos, w.0, si));
                }
            }
            let Some((_, w, si)) = best else { break };
            let seg = &mut segments[si as usize];
            if seg.input == NONE {
                seg.input = input;
            } else if seg.input != input {
                let other = seg.input as usize;
                let note = InputNote::SegmentsOverlap {
                    a: other.min(input as usize),
                    b: other.max(input as usize),
                };
                if !notes.contains(&note) {
                    notes.push(note);
                }
            }
            if w != b {
                through.push((w, input));
            }
            u = w;
        }
    }
    through.sort_unstable();
    through.dedup();
    let mut i = 0;
    while i < through.len() {
        let mut j = i;
        while j < through.len() && through[j].0 == through[i].0 {
            j += 1;
        }
        let v = through[i].0;
        if vertex_input[v as usize] != NONE {
            for &(_, s) in &through[i..j] {
                notes.push(InputNote::VertexOnSegment {
                    vertex: vertex_input[v as usize] as usize,
                    segment: s as usize,
                });
            }
        } else {
            for x in i..j {
                for y in x + 1..j {
                    notes.push(InputNote::SegmentsCross {
                        a: through[x].1 as usize,
                        b: through[y].1 as usize,
                        at: mesh.pt(VertexId(v)),
                    });
                }
            }
        }
        i = j;
    }
    // Segments no input segment claimed (hull edges, or a trace that failed) keep NONE.
}
