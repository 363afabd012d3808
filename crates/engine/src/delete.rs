//! Deleting a free vertex from the constrained Delaunay triangulation (Fig. A.2, Line 40;
//! Appendix A: "the typical vertex degree is usually so small in practice that even a
//! simple O(m²)-time algorithm will suffice").
//!
//! The hole left by a deleted vertex `v` is its star polygon; the new triangles are the
//! constrained Delaunay triangulation of that polygon, and nothing outside the star changes
//! (a CDT is unique up to cocircular vertices, and every triangle not incident to `v` stays
//! constrained Delaunay when `v` goes). The polygon is triangulated the way Triangle 1.6's
//! `triangulatepolygon` does it: on a base edge, the polygon vertex whose circumcircle with
//! the base holds no other candidate is the apex, and the two sides left are triangulated
//! the same way. The plan is made before the mesh is touched and checked (every triangle
//! counterclockwise, so they tile the polygon); a plan that fails the check — a degenerate
//! star — is replaced by ear clipping followed by Lawson flips. Lawson's pass runs on the
//! new diagonals in either case, so cocircular choices are settled by the same rule as
//! everywhere else.

use crate::geometry::{incircle, orient2d};
use crate::mesh::{next, prev, EdgeId, Mesh, TriId, VertexId, NONE};

/// A planned triangle of the star polygon: corners as indices into the polygon, counter-
/// clockwise, and the planned triangle (and its edge, 0 or 1) across its edge `hi → lo`.
#[derive(Clone, Copy)]
struct Planned {
    corners: [usize; 3],
    parent: Option<(usize, u32)>,
}

/// The triangles a vertex's deletion would make ([`Mesh::plan_deletion`]).
pub(crate) struct PlannedDeletion {
    /// The new triangles, counterclockwise.
    pub triangles: Vec<[VertexId; 3]>,
    /// Each subsegment on the star's boundary (its ends, as the polygon runs) and the corner
    /// of its new triangle opposite it: the vertex that would then face it.
    pub walls: Vec<([VertexId; 2], VertexId)>,
    /// The star polygon, counterclockwise.
    pub polygon: Vec<VertexId>,
}

impl PlannedDeletion {
    /// Is every planned triangle's circumcircle free of the polygon's other vertices (none on
    /// it either)? Then the plan is the unique constrained Delaunay triangulation of the
    /// hole, what [`Mesh::delete_vertex`] makes (its Lawson pass flips nothing); otherwise
    /// cocircular vertices leave a choice, and a caller that judged the plan leaves the
    /// vertex where it is.
    pub fn strictly_delaunay(&self, m: &Mesh) -> bool {
        self.triangles.iter().all(|t| {
            let (a, b, c) = (m.pt(t[0]), m.pt(t[1]), m.pt(t[2]));
            self.polygon
                .iter()
                .all(|&w| t.contains(&w) || incircle(a, b, c, m.pt(w)) < 0.0)
        })
    }
}

impl Mesh {
    /// Deletes the interior vertex `v`, re-triangulating its star polygon constrained
    /// Delaunay (see the module documentation). Returns the new triangles (after flips, if
    /// any) in `changed`, sorted, or `false` (and changes nothing) if `v` is not an interior
    /// vertex or an edge of its star is a subsegment.
    pub fn delete_vertex(&mut self, v: VertexId, changed: &mut Vec<TriId>) -> bool {
        changed.clear();
        let Some(star) = self.closed_star(v) else {
            return false;
        };
        if star.iter().any(|&e| self.is_subsegment(e)) {
            return false;
        }
        let n = star.len();
        // Polygon vertices (ccw) and, for each polygon edge p[i] -> p[i+1], the half-edge
        // outside it and its segment id.
        let mut poly: Vec<VertexId> = Vec::with_capacity(n);
        let mut outer: Vec<(EdgeId, u32)> = Vec::with_capacity(n);
        for &e in &star {
            let o = next(e); // dest -> apex: the polygon edge opposite v
            poly.push(self.org(o));
            outer.push((self.twin[o], self.seg[o]));
        }
        let Some(plan) = self.plan_polygon(&poly) else {
            return self.delete_vertex_by_ears(v, star, poly, outer, changed);
        };
        let region = self.region[star[0].tri()];
        for &e in &star {
            self.kill_tri(e.tri());
        }
        self.vert_edge[v] = EdgeId::NONE;
        let mut diagonals = Vec::with_capacity(n);
        let base = self.build_planned(&poly, &plan, &outer, region, changed, &mut diagonals);
        let (tw, sg) = outer[n - 1];
        self.link(base, tw);
        self.seg[base] = sg;
        self.finish_deletion(&mut diagonals, changed);
        true
    }

    /// Makes the planned triangles of the polygon `poly` (appended to `changed`), each linked
    /// to the half-edge outside its polygon edges (`outer[m]` for `poly[m] -> poly[m + 1]`, with
    /// its segment id) and to its parent across their diagonal (queued in `diagonals`).
    /// Returns the first triangle's base, `poly[n - 1] -> poly[0]`, for the caller to link.
    fn build_planned(
        &mut self,
        poly: &[VertexId],
        plan: &[Planned],
        outer: &[(EdgeId, u32)],
        region: u32,
        changed: &mut Vec<TriId>,
        diagonals: &mut Vec<EdgeId>,
    ) -> EdgeId {
        let first = changed.len();
        let mut base = EdgeId::NONE;
        for p in plan {
            let [lo, k, hi] = p.corners;
            let t = self.alloc_tri([poly[lo], poly[k], poly[hi]], region);
            // Edges lo -> k and k -> hi are polygon edges when adjacent; otherwise the
            // sub-polygon planned after this triangle links to them.
            for (h, a, b) in [(t.edge(0), lo, k), (t.edge(1), k, hi)] {
                if b == a + 1 {
                    let (tw, sg) = outer[a];
                    self.link(h, tw);
                    self.seg[h] = sg;
                }
            }
            match p.parent {
                None => base = t.edge(2),
                Some((q, k)) => {
                    let h = changed[first + q].edge(k);
                    self.link(t.edge(2), h);
                    diagonals.push(h);
                }
            }
            changed.push(t);
        }
        base
    }

    /// After a deletion made the triangles in `changed`: their corners' `vert_edge`, Lawson's
    /// flips on the new `diagonals`, and `changed` as the live new triangles, sorted.
    fn finish_deletion(&mut self, diagonals: &mut Vec<EdgeId>, changed: &mut Vec<TriId>) {
        for &t in changed.iter() {
            self.touch_tri(t);
        }
        self.legalize(diagonals, changed);
        changed.sort_unstable();
        changed.dedup();
        changed.retain(|&t| self.is_alive(t));
    }

    /// What [`Mesh::delete_vertex`] would make of `v`'s star, without touching the mesh: the
    /// star polygon's new triangles (counterclockwise) and, for each polygon edge that is a
    /// subsegment, the edge and the new triangle's corner opposite it. `None` if `v` is not
    /// an interior vertex, its star has more than `max_degree` triangles, an edge of its star
    /// is a subsegment, or a planned triangle is not
    /// strictly counterclockwise (the deletion would need the ear-clipping fallback).
    /// [`PlannedDeletion::strictly_delaunay`] tells whether the plan is what the deletion
    /// will make.
    pub(crate) fn plan_deletion(&self, v: VertexId, max_degree: usize) -> Option<PlannedDeletion> {
        let star = self.closed_star(v)?;
        if star.len() > max_degree || star.iter().any(|&e| self.is_subsegment(e)) {
            return None;
        }
        let poly: Vec<VertexId> = star.iter().map(|&e| self.org(next(e))).collect();
        let plan = self.plan_polygon(&poly)?;
        let n = poly.len();
        let mut tris = Vec::with_capacity(plan.len());
        let mut walls = Vec::new();
        for p in &plan {
            let [lo, k, hi] = p.corners;
            let t = [poly[lo], poly[k], poly[hi]];
            // Polygon edges of this triangle: lo -> k and k -> hi when adjacent, and
            // hi -> lo (the closing edge p[n-1] -> p[0]) for the first triangle.
            for (x, y, opp) in [(lo, k, hi), (k, hi, lo)] {
                if y == x + 1 {
                    let o = next(star[x]);
                    if self.is_subsegment(o) {
                        walls.push(([poly[x], poly[y]], poly[opp]));
                    }
                }
            }
            if p.parent.is_none() {
                let o = next(star[n - 1]);
                if self.is_subsegment(o) {
                    walls.push(([poly[n - 1], poly[0]], poly[k]));
                }
            }
            tris.push(t);
        }
        Some(PlannedDeletion {
            triangles: tris,
            walls,
            polygon: poly,
        })
    }

    /// The star of a vertex inside a segment, as the sides of that segment: for each side
    /// (one on the domain's boundary, two inside it), the star's half-edges leaving `v`
    /// counterclockwise, from the subsegment `v → a` to the last before `v → b`, and the
    /// segment's id. `None` unless exactly two of the star's edges are subsegments, of the
    /// same segment, and the star has at most `max_degree` triangles.
    fn segment_star(&self, v: VertexId, max_degree: usize) -> Option<(Vec<Vec<EdgeId>>, u32)> {
        let start = self.vert_edge[v];
        // A vertex the domain touches in two fans (pinched) has no one star to rebuild.
        if start == EdgeId::NONE || self.pinched.get(v.index()).copied().unwrap_or(false) {
            return None;
        }
        // Clockwise to the first edge of an open star (a boundary edge), or once around.
        let mut first = start;
        let mut closed = false;
        for _ in 0..=max_degree {
            let t = self.twin[first];
            if t == EdgeId::NONE {
                break;
            }
            let g = next(t);
            if g == start {
                closed = true;
                break;
            }
            first = g;
        }
        if !closed && self.twin[first] != EdgeId::NONE {
            return None; // more than max_degree triangles
        }
        let mut edges = Vec::with_capacity(max_degree);
        let mut e = first;
        loop {
            edges.push(e);
            if edges.len() > max_degree {
                return None;
            }
            let t = self.twin[prev(e)];
            if t == EdgeId::NONE {
                if closed {
                    return None;
                }
                break;
            }
            if t == first {
                if !closed {
                    return None;
                }
                break;
            }
            e = t;
        }
        let subs: Vec<usize> = (0..edges.len())
            .filter(|&i| self.is_subsegment(edges[i]))
            .collect();
        if closed {
            let [i, j] = subs[..] else { return None };
            let seg = self.seg[edges[i]];
            if seg == NONE || self.seg[edges[j]] != seg {
                return None;
            }
            let mut a = edges[i..j].to_vec();
            let mut b = edges[j..].to_vec();
            b.extend_from_slice(&edges[..i]);
            a.shrink_to_fit();
            Some((vec![a, b], seg))
        } else {
            // The last boundary edge: from the last triangle's apex back to v.
            let last = prev(*edges.last()?);
            let seg = self.seg[first];
            if subs != [0] || seg == NONE || self.seg[last] != seg {
                return None;
            }
            Some((vec![edges], seg))
        }
    }

    /// The polygon of one side of a segment vertex's star (counterclockwise, from `a` to `b`;
    /// its closing edge `b → a` the subsegment that replaces the two).
    fn side_polygon(&self, side: &[EdgeId]) -> Vec<VertexId> {
        let mut poly: Vec<VertexId> = side.iter().map(|&e| self.dest(e)).collect();
        poly.push(self.apex(side[side.len() - 1]));
        poly
    }

    /// What [`Mesh::delete_segment_vertex`] would make of the star of `v`, a vertex inside a
    /// segment whose two subsegments would become one: for each side of the segment, the
    /// side's new triangles, its walls (the subsegment that replaces the two among them) and
    /// polygon, as [`Mesh::plan_deletion`] gives them for a free vertex; and the triangles of
    /// the star now, `[dest, apex, v]` of each edge. `None` where the deletion cannot be made
    /// (see [`Mesh::delete_segment_vertex`]) or the star has more than `max_degree` triangles.
    pub(crate) fn plan_segment_deletion(
        &self,
        v: VertexId,
        max_degree: usize,
    ) -> Option<(Vec<PlannedDeletion>, Vec<[VertexId; 3]>)> {
        let (sides, _) = self.segment_star(v, max_degree)?;
        let mut out = Vec::with_capacity(2);
        let mut star = Vec::with_capacity(max_degree);
        for side in &sides {
            let poly = self.side_polygon(side);
            if poly.len() < 3 {
                return None;
            }
            let plan = self.plan_polygon(&poly)?;
            let n = poly.len();
            let mut tris = Vec::with_capacity(plan.len());
            let mut walls = Vec::new();
            for p in &plan {
                let [lo, k, hi] = p.corners;
                for (x, y, opp) in [(lo, k, hi), (k, hi, lo)] {
                    if y == x + 1 && self.is_subsegment(next(side[x])) {
                        walls.push(([poly[x], poly[y]], poly[opp]));
                    }
                }
                if p.parent.is_none() {
                    walls.push(([poly[n - 1], poly[0]], poly[k]));
                }
                tris.push([poly[lo], poly[k], poly[hi]]);
            }
            star.extend(side.iter().map(|&e| [self.dest(e), self.apex(e), v]));
            out.push(PlannedDeletion {
                triangles: tris,
                walls,
                polygon: poly,
            });
        }
        Some((out, star))
    }

    /// Deletes `v`, a vertex inside a segment, joining its two subsegments `a v` and `v b`
    /// into `a b`; each side of the segment is re-triangulated constrained Delaunay as
    /// [`Mesh::delete_vertex`] does a free vertex's star, with `a b` as the side's base.
    /// Returns the new triangles in `changed`, or `false` (and changes nothing) if exactly two
    /// of `v`'s star edges are not subsegments of one segment, the star has more than
    /// `max_degree` triangles, or a side's plan is not strictly counterclockwise.
    pub(crate) fn delete_segment_vertex(
        &mut self,
        v: VertexId,
        max_degree: usize,
        changed: &mut Vec<TriId>,
    ) -> bool {
        changed.clear();
        let Some((sides, seg)) = self.segment_star(v, max_degree) else {
            return false;
        };
        let mut plans = Vec::with_capacity(2);
        for side in &sides {
            let poly = self.side_polygon(side);
            if poly.len() < 3 {
                return false;
            }
            let Some(plan) = self.plan_polygon(&poly) else {
                return false;
            };
            // For each polygon edge poly[m] -> poly[m + 1]: the half-edge outside and its
            // segment id.
            let outer: Vec<(EdgeId, u32)> = side
                .iter()
                .map(|&e| (self.twin[next(e)], self.seg[next(e)]))
                .collect();
            plans.push((poly, plan, outer, self.region[side[0].tri()]));
        }
        for side in &sides {
            for &e in side {
                self.kill_tri(e.tri());
            }
        }
        self.vert_edge[v] = EdgeId::NONE;
        let mut diagonals = Vec::new();
        let mut chords = Vec::with_capacity(2);
        for (poly, plan, outer, region) in &plans {
            // The base poly[n-1] -> poly[0]: the new subsegment.
            let base = self.build_planned(poly, plan, outer, *region, changed, &mut diagonals);
            self.seg[base] = seg;
            chords.push(base);
        }
        if let [x, y] = chords[..] {
            self.link(x, y);
        }
        self.finish_deletion(&mut diagonals, changed);
        true
    }

    /// Triangle's `triangulatepolygon` on the polygon `poly` (ccw), as a plan: parents come
    /// before their children. `None` if a planned triangle is not strictly counterclockwise.
    fn plan_polygon(&self, poly: &[VertexId]) -> Option<Vec<Planned>> {
        let n = poly.len();
        let mut plan: Vec<Planned> = Vec::with_capacity(n.saturating_sub(2));
        // Sub-polygons p[lo..=hi] on the base hi -> lo, with the planned triangle across it.
        type Todo = (usize, usize, Option<(usize, u32)>);
        let mut todo: Vec<Todo> = vec![(0, n - 1, None)];
        while let Some((lo, hi, parent)) = todo.pop() {
            let (a, c) = (self.pt(poly[lo]), self.pt(poly[hi]));
            let mut k = lo + 1;
            let mut b = self.pt(poly[k]);
            for (t, &w) in (lo + 2..hi).zip(&poly[lo + 2..hi]) {
                let q = self.pt(w);
                if incircle(a, b, c, q) > 0.0 {
                    k = t;
                    b = q;
                }
            }
            if orient2d(a, b, c) <= 0.0 {
                return None;
            }
            let me = plan.len();
            plan.push(Planned {
                corners: [lo, k, hi],
                parent,
            });
            if k - lo >= 2 {
                todo.push((lo, k, Some((me, 0))));
            }
            if hi - k >= 2 {
                todo.push((k, hi, Some((me, 1))));
            }
        }
        Some(plan)
    }

    /// The fallback: ear clipping of the star polygon (O(d²) for degree d), then Lawson
    /// flips on the new diagonals.
    fn delete_vertex_by_ears(
        &mut self,
        v: VertexId,
        star: Vec<EdgeId>,
        mut poly: Vec<VertexId>,
        outer: Vec<(EdgeId, u32)>,
        changed: &mut Vec<TriId>,
    ) -> bool {
        #[derive(Clone, Copy)]
        enum Side {
            Outer { twin: EdgeId, seg: u32 },
            Inner(EdgeId),
        }
        let region = self.region[star[0].tri()];
        let mut side: Vec<Side> = outer
            .iter()
            .map(|&(twin, seg)| Side::Outer { twin, seg })
            .collect();
        for &e in &star {
            self.kill_tri(e.tri());
        }
        self.vert_edge[v] = EdgeId::NONE;
        let mut diagonals: Vec<EdgeId> = Vec::new();
        let attach = |m: &mut Mesh, h: EdgeId, s: Side| match s {
            Side::Outer { twin, seg } => {
                m.link(h, twin);
                m.seg[h] = seg;
            }
            Side::Inner(g) => {
                m.link(h, g);
            }
        };
        while poly.len() > 3 {
            let n = poly.len();
            let mut ear = None;
            'find: for i in 0..n {
                let (ia, ib, ic) = ((i + n - 1) % n, i, (i + 1) % n);
                let (a, b, c) = (self.pt(poly[ia]), self.pt(poly[ib]), self.pt(poly[ic]));
                if orient2d(a, b, c) <= 0.0 {
                    continue;
                }
                for (j, &w) in poly.iter().enumerate() {
                    if j == ia || j == ib || j == ic {
                        continue;
                    }
                    let q = self.pt(w);
                    if orient2d(a, b, q) >= 0.0
                        && orient2d(b, c, q) >= 0.0
                        && orient2d(c, a, q) >= 0.0
                    {
                        continue 'find;
                    }
                }
                ear = Some(i);
                break;
            }
            let Some(i) = ear else {
                // A star polygon always has an ear; this means the star was not simple.
                break;
            };
            let (ia, ib, ic) = ((i + n - 1) % n, i, (i + 1) % n);
            let t = self.alloc_tri([poly[ia], poly[ib], poly[ic]], region);
            attach(self, t.edge(0), side[ia]);
            attach(self, t.edge(1), side[ib]);
            diagonals.push(t.edge(2));
            changed.push(t);
            // The polygon loses vertex ib; edge ia -> ic is the new diagonal c -> a reversed.
            side[ia] = Side::Inner(t.edge(2));
            poly.remove(ib);
            side.remove(ib);
        }
        if poly.len() == 3 {
            let t = self.alloc_tri([poly[0], poly[1], poly[2]], region);
            attach(self, t.edge(0), side[0]);
            attach(self, t.edge(1), side[1]);
            attach(self, t.edge(2), side[2]);
            changed.push(t);
        }
        self.finish_deletion(&mut diagonals, changed);
        true
    }
}

#[cfg(test)]
mod tests {
    use crate::geometry::Point;
    use crate::mesh::test::square;

    /// Deleting each free vertex of a refined square keeps a valid constrained Delaunay
    /// mesh whose triangles cover the same area, by either method.
    #[test]
    fn deletions_keep_the_mesh_delaunay() {
        let mut m = square();
        let mut scratch = crate::cdt::Scratch::default();
        let mut cav = crate::cdt::Cavity::default();
        let mut changed = Vec::new();
        // A deterministic cloud of interior points, inserted by Bowyer–Watson.
        let mut x = 0.3125_f64;
        let mut inserted = Vec::new();
        for _ in 0..400 {
            x = (x * 9301.0 + 0.49297) % 1.0;
            let y = (x * 7.77 + 0.123) % 1.0;
            let p = Point::new(0.02 + 0.96 * x, 0.02 + 0.96 * y);
            let Some(t) = m.locate_point(p) else { continue };
            if m.valid_cavity(&mut scratch, &[t], p, None, &mut cav)
                .is_ok()
            {
                let v = m.add_vertex(p);
                m.commit_cavity(&mut scratch, &cav, v, &mut changed);
                let mut diagonals = Vec::new();
                m.legalize(&mut diagonals, &mut changed);
                inserted.push(v);
            }
        }
        assert!(inserted.len() > 300, "{} inserted", inserted.len());
        m.check_topology(true)
            .expect("a Delaunay mesh before the deletions");
        let area = m.area();
        for (i, &v) in inserted.iter().enumerate() {
            if i % 3 == 0 {
                assert!(m.delete_vertex(v, &mut changed), "vertex {v} is interior");
                assert!(changed.iter().all(|&t| m.is_alive(t)));
                m.check_topology(true)
                    .unwrap_or_else(|e| panic!("after deleting vertex {v}: {e}"));
            }
        }
        assert!((m.area() - area).abs() < 1e-12, "{} vs {area}", m.area());
    }
}
