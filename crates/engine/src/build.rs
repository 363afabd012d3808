//! The initial constrained Delaunay triangulation (Appendix A, Line 1) and the removal of
//! exterior triangles and holes (Line 2, §7.1, Fig. A.3).
//!
//! spade builds the CDT of the vertices and segments (bulk loading, then
//! `add_constraint_and_split` for the segments that cross, overlap or pass through a
//! vertex); the result is copied into the engine's own [`Mesh`], where every later change
//! happens. Each constraint edge of that CDT is a *segment* of the closed PSLG (§1: the input
//! is split where segments cross or meet vertices); `segment_input` maps it back to the input.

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

fn key(a: u32, b: u32) -> u64 {
    ((a as u64) << 32) | b as u64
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
        .flat_map(|t| [3 * t, 3 * t + 1, 3 * t + 2])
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
    carve_domain(&mut mesh, pslg, opts, &mut notes)?;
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
    let mut input_map = vec![0 as VertexId; n_in];
    let mut vertex_input: Vec<u32> = Vec::new();
    let mut points: Vec<Point> = Vec::new();
    for i in 0..n_in {
        if survivor[i] == i {
            input_map[i] = points.len() as VertexId;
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
                segs.push([input_map[s[0]] as usize, input_map[s[1]] as usize]);
                seg_src.push(i);
            }
        }
    }
    (segs, seg_src)
}

/// Phase 3: spade's CDT of the vertices (inserted in BRIO order) and the segments (those
/// that cross nothing first, then the others split where they cross). Returns the CDT and
/// each vertex's handle.
fn spade_cdt(
    points: &[Point],
    vertex_input: &[u32],
    segs: &[[usize; 2]],
) -> Result<(Cdt, Vec<FixedVertexHandle>), InputError> {
    let verts: Vec<Point2<f64>> = points.iter().map(|p| Point2::new(p.x, p.y)).collect();
    for (index, p) in points.iter().enumerate() {
        let tiny = |c: f64| c != 0.0 && c.abs() < spade::MIN_ALLOWED_VALUE;
        if tiny(p.x) || tiny(p.y) {
            return Err(InputError::CoordinateRange {
                span: p.x.abs().max(p.y.abs()),
            });
        }
        if p.x.abs() > spade::MAX_ALLOWED_VALUE || p.y.abs() > spade::MAX_ALLOWED_VALUE {
            return Err(InputError::NonFiniteVertex {
                index: vertex_input[index] as usize,
                x: p.x,
                y: p.y,
            });
        }
    }
    // Vertices go in one at a time in a biased randomized insertion order (BRIO: random
    // rounds of doubling size, each sorted along a Hilbert curve), each located from the last
    // (spade's default hint). spade's bulk loader sweeps radially and degrades badly on
    // vertices along a closed curve, i.e. on every polygon (measured: 3.3 s for a smooth
    // 30,000-gon), and a plain Hilbert order is slow there too (every new vertex lands
    // outside the hull of the previous ones); randomized rounds keep insertion O(n log n).
    let order = brio_order(points);
    let mut cdt: Cdt = ConstrainedDelaunayTriangulation::new();
    let mut handle = vec![FixedVertexHandle::from_index(0); points.len()];
    for &i in &order {
        handle[i] = cdt
            .insert(verts[i])
            .map_err(|e| InputError::Triangulation(format!("{e:?}")))?;
    }
    if cdt.num_vertices() != points.len() {
        return Err(InputError::Triangulation(format!(
            "spade merged vertices ({} of {})",
            cdt.num_vertices(),
            points.len()
        )));
    }
    // Segments: those that cross nothing first; the others split where they cross.
    let mut conflicts: Vec<[usize; 2]> = Vec::new();
    for &[a, b] in segs {
        let added = cdt.try_add_constraint(handle[a], handle[b]);
        if added.is_empty() && !cdt.exists_constraint(handle[a], handle[b]) {
            conflicts.push([a, b]);
        }
    }
    // spade's splitting path can fail an internal assertion when the split points it rounds
    // land badly (seen at coordinates near 1e9 with features near 1e-4, found by the
    // robustness tests). Natively that panic is caught and the input refused with a message;
    // in wasm panics abort, and the app's crash screen keeps the drawing (it is saved first).
    let split_all = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
        for [a, b] in conflicts {
            cdt.add_constraint_and_split(handle[a], handle[b], |p| p);
        }
        cdt
    }));
    let cdt = split_all.map_err(|_| {
        InputError::Triangulation(
            "crossing segments could not be split in double precision (the crossings are \
             too close to each other for the coordinates' magnitude)"
                .into(),
        )
    })?;
    if cdt.num_inner_faces() == 0 {
        return Err(InputError::AllCollinear {
            count: points.len(),
        });
    }
    Ok((cdt, handle))
}

/// Phase 4: the CDT copied into the engine's mesh (our vertices first, in input order, then
/// those spade made at crossings), twins linked. Returns the mesh, the constraint edges'
/// keys and the input vertices' insertion radii (the shortest incident edge, §3.3).
fn copy_mesh(
    cdt: &Cdt,
    handle: &[FixedVertexHandle],
    points: &[Point],
    vertex_input: &mut Vec<u32>,
) -> Result<(Mesh, Vec<u64>, Vec<f64>), InputError> {
    // Mesh numbering: our vertices first (in input order), then those spade made at
    // crossings, in spade's order.
    let mut mesh = Mesh::default();
    let mut to_mesh = vec![NONE; cdt.num_vertices()];
    for (i, h) in handle.iter().enumerate() {
        to_mesh[h.index()] = i as u32;
    }
    for p in points {
        mesh.add_vertex(*p);
    }
    for v in cdt.vertices() {
        let i = v.fix().index();
        if to_mesh[i] == NONE {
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
            let e = 3 * t + k;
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
            mesh.twin[e as usize] = f;
            mesh.twin[f as usize] = e;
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
fn mark_segments(
    mesh: &mut Mesh,
    constraint_keys: Vec<u64>,
    opts: &BuildOptions,
    (segs, seg_src): (&[[usize; 2]], &[usize]),
    vertex_input: &[u32],
    notes: &mut Vec<InputNote>,
) -> Vec<Segment> {
    let mut seg_keys = constraint_keys;
    if opts.convex_hull || opts.keep_exterior {
        for t in 0..mesh.num_slots() as u32 {
            for k in 0..3 {
                let e = 3 * t + k;
                if mesh.twin[e as usize] == NONE {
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
            a: (k >> 32) as u32,
            b: k as u32,
            input: NONE,
        })
        .collect();
    for t in 0..mesh.num_slots() as u32 {
        for k in 0..3 {
            let e = 3 * t + k;
            let (a, b) = (mesh.org(e), mesh.dest(e));
            if let Ok(i) = seg_keys.binary_search(&key(a.min(b), a.max(b))) {
                mesh.seg[e as usize] = i as u32;
            }
        }
    }
    trace_input_segments(segs, seg_src, mesh, &mut segments, vertex_input, notes);
    segments
}

/// Phase 6: the domain. Flood fill from the hull (unless kept) and from each hole point,
/// never crossing a segment (§7.1, Fig. A.3); regions by flood fill from their points, later
/// regions taking precedence; what lies outside is removed.
fn carve_domain(
    mesh: &mut Mesh,
    pslg: &Pslg,
    opts: &BuildOptions,
    notes: &mut Vec<InputNote>,
) -> Result<(), InputError> {
    let slots = mesh.num_slots();
    let mut dead = vec![false; slots];
    let mut stack: Vec<TriId> = Vec::new();
    if !(opts.convex_hull || opts.keep_exterior) {
        for t in 0..slots as u32 {
            for k in 0..3 {
                let e = 3 * t + k;
                if mesh.twin[e as usize] == NONE && !mesh.is_subsegment(e) && !dead[t as usize] {
                    dead[t as usize] = true;
                    stack.push(t);
                }
            }
        }
    }
    let mut hint: TriId = 0;
    for (index, h) in pslg.holes.iter().enumerate() {
        match mesh.locate(hint, *h) {
            Some(t) => {
                hint = t;
                if !dead[t as usize] {
                    dead[t as usize] = true;
                    stack.push(t);
                }
            }
            None => notes.push(InputNote::HoleOutsideDomain { index }),
        }
    }
    while let Some(t) = stack.pop() {
        for k in 0..3 {
            let e = 3 * t + k;
            let tw = mesh.twin[e as usize];
            if tw != NONE && !mesh.is_subsegment(e) && !dead[(tw / 3) as usize] {
                dead[(tw / 3) as usize] = true;
                stack.push(tw / 3);
            }
        }
    }
    // Regions: flood fill from each region point, later regions taking precedence.
    for (index, r) in pslg.regions.iter().enumerate() {
        let Some(t0) = mesh.locate(hint, r.at) else {
            notes.push(InputNote::RegionOutsideDomain { index });
            continue;
        };
        if dead[t0 as usize] {
            notes.push(InputNote::RegionOutsideDomain { index });
            continue;
        }
        let id = index as u32 + 1;
        let mut seen = vec![false; slots];
        seen[t0 as usize] = true;
        stack.push(t0);
        while let Some(t) = stack.pop() {
            mesh.region[t as usize] = id;
            for k in 0..3 {
                let e = 3 * t + k;
                let tw = mesh.twin[e as usize];
                if tw != NONE && !mesh.is_subsegment(e) && !seen[(tw / 3) as usize] {
                    seen[(tw / 3) as usize] = true;
                    stack.push(tw / 3);
                }
            }
        }
    }
    for t in 0..slots as u32 {
        if dead[t as usize] {
            for k in 0..3 {
                let e = 3 * t + k;
                let tw = mesh.twin[e as usize];
                if tw != NONE {
                    mesh.twin[tw as usize] = NONE;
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

/// BRIO (Amenta, Choi, Rote): a deterministic shuffle split into rounds of doubling size, each
/// round sorted along the Hilbert curve.
fn brio_order(points: &[Point]) -> Vec<usize> {
    let n = points.len();
    let mut idx: Vec<usize> = (0..n).collect();
    // Fisher–Yates with SplitMix64, seeded by the size: deterministic for replay.
    let mut state = 0x9E37_79B9_7F4A_7C15u64 ^ n as u64;
    let mut next = || {
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    };
    for i in (1..n).rev() {
        let j = (next() % (i as u64 + 1)) as usize;
        idx.swap(i, j);
    }
    let keys = hilbert_keys(points);
    let mut out = Vec::with_capacity(n);
    let mut start = 0;
    let mut size = 64.min(n);
    while start < n {
        let end = (start + size).min(n);
        let mut round: Vec<usize> = idx[start..end].to_vec();
        round.sort_unstable_by_key(|&i| (keys[i], i));
        out.extend(round);
        start = end;
        size *= 2;
    }
    out
}

/// Hilbert-curve keys of the points over their bounding box.
fn hilbert_keys(points: &[Point]) -> Vec<u64> {
    let (mut lo, mut hi) = (points[0], points[0]);
    for p in points {
        lo.x = lo.x.min(p.x);
        lo.y = lo.y.min(p.y);
        hi.x = hi.x.max(p.x);
        hi.y = hi.y.max(p.y);
    }
    let span = (hi.x - lo.x).max(hi.y - lo.y).max(f64::MIN_POSITIVE);
    const N: u32 = 1 << 16;
    let key = |p: &Point| -> u64 {
        let mut x = (((p.x - lo.x) / span) * (N - 1) as f64) as u32;
        let mut y = (((p.y - lo.y) / span) * (N - 1) as f64) as u32;
        let mut d: u64 = 0;
        let mut s = N / 2;
        while s > 0 {
            let rx = u32::from(x & s > 0);
            let ry = u32::from(y & s > 0);
            d += s as u64 * s as u64 * ((3 * rx) ^ ry) as u64;
            if ry == 0 {
                if rx == 1 {
                    x = N - 1 - x;
                    y = N - 1 - y;
                }
                std::mem::swap(&mut x, &mut y);
            }
            s /= 2;
        }
        d
    };
    points.iter().map(key).collect()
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
        deg[s.a as usize + 1] += 1;
        deg[s.b as usize + 1] += 1;
    }
    for i in 0..nv {
        deg[i + 1] += deg[i];
    }
    let mut fill = deg.clone();
    let mut adj = vec![0u32; deg[nv] as usize];
    for (i, s) in segments.iter().enumerate() {
        adj[fill[s.a as usize] as usize] = i as u32;
        fill[s.a as usize] += 1;
        adj[fill[s.b as usize] as usize] = i as u32;
        fill[s.b as usize] += 1;
    }
    // For crossing vertices: which input segments pass through them.
    let mut through: Vec<(u32, u32)> = Vec::new(); // (vertex, input segment)
    for (k, &[a, b]) in segs.iter().enumerate() {
        let input = seg_src[k] as u32;
        let (a, b) = (a as u32, b as u32);
        let pb = mesh.pt(b);
        let mut u = a;
        let mut steps = 0;
        while u != b && steps <= nv {
            steps += 1;
            let pu = mesh.pt(u);
            let dir = pb.sub(pu);
            let dl = dir.norm2().sqrt();
            let mut best: Option<(f64, u32, u32)> = None;
            for &si in &adj[deg[u as usize] as usize..deg[u as usize + 1] as usize] {
                let s = segments[si as usize];
                let w = if s.a == u { s.b } else { s.a };
                let pw = mesh.pt(w);
                let d = pw.sub(pu);
                let cos = d.dot(dir) / (d.norm2().sqrt() * dl);
                if pw.dist2(pb) < pu.dist2(pb) && cos > 1.0 - 1e-9 && best.is_none_or(|b| cos > b.0)
                {
                    best = Some((cos, w, si));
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
                        at: mesh.pt(v),
                    });
                }
            }
        }
        i = j;
    }
    // Segments no input segment claimed (hull edges, or a trace that failed) keep NONE.
}
