//! Constrained Delaunay operations on the engine's mesh: walking, Bowyer–Watson cavities,
//! vertex insertion (free and on a subsegment) and Lawson flips (deletion of free vertices:
//! [`crate::delete`]).
//!
//! Every insertion first *computes* its cavity without touching the mesh, so that a
//! circumcenter that would encroach upon a subsegment can be rejected without
//! insert-then-undo (Appendix A, Line 14), and so that the cavity can be drawn.

use crate::geometry::{incircle, orient2d, Point};
use crate::mesh::{next, prev, EdgeId, Mesh, TriId, VertexId, NONE};

/// Scratch arrays reused across operations (marks with an epoch, so clearing is O(1)).
/// Their contents never outlive an operation, so a clone (a checkpoint's) starts empty.
#[derive(Debug, Default)]
pub struct Scratch {
    tri_mark: Vec<u32>,
    epoch: u32,
    /// Per vertex: the new triangle whose edge leaves it (a cavity's fan), or `TriId::NONE`.
    vstart: Vec<TriId>,
    stack: Vec<TriId>,
    /// A committed cavity's boundary: ends, outer twin, segment and region of each edge.
    boundary: Vec<(VertexId, VertexId, EdgeId, u32, u32)>,
}

impl Clone for Scratch {
    fn clone(&self) -> Scratch {
        Scratch::default()
    }
}

impl Scratch {
    fn begin(&mut self, slots: usize) -> u32 {
        if self.tri_mark.len() < slots {
            self.tri_mark.resize(slots, 0);
        }
        self.epoch = self.epoch.wrapping_add(1);
        if self.epoch == 0 {
            self.tri_mark.iter_mut().for_each(|m| *m = 0);
            self.epoch = 1;
        }
        self.epoch
    }
}

/// The result of walking in a straight line toward a point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Walk {
    /// The point lies in (or on the boundary of) this triangle.
    Found(TriId),
    /// The straight path crosses this subsegment (a half-edge of the last triangle reached);
    /// the point is on its far side, or outside the domain behind it.
    Blocked(EdgeId),
    /// The walk did not converge (only under exhausted precision).
    Lost,
}

/// A Bowyer–Watson conflict region: the triangles whose circumcircles contain the new point
/// and that are reachable from the triangle containing it without crossing a subsegment.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Cavity {
    pub tris: Vec<TriId>,
    /// Half-edges of cavity triangles on the cavity's boundary (the cavity lies to their left).
    pub boundary: Vec<EdgeId>,
    /// For a subsegment split: the subsegment's half-edge (in one of the seeds).
    pub split: Option<EdgeId>,
}

/// Why a cavity cannot be used as it is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CavityError {
    /// A new triangle would not be counterclockwise: the point is (to double precision) on
    /// the line of this boundary edge, or beyond it.
    NotStarShaped(EdgeId),
    /// A boundary vertex appears twice.
    Pinched(VertexId),
}

impl Mesh {
    /// The edge of triangle `t` through which the straight path from `from` to `target`
    /// leaves it (`target` strictly beyond the edge, the line between the edge's ends), or
    /// any edge with `target` beyond it as a fallback; `None` if `t` contains `target`.
    fn exit_edge(&self, t: TriId, from: Point, target: Point) -> Option<EdgeId> {
        let mut fallback = None;
        for k in 0..3 {
            let e = t.edge(k);
            let a = self.pt(self.org(e));
            let b = self.pt(self.dest(e));
            if orient2d(a, b, target) < 0.0 {
                if orient2d(from, target, a) <= 0.0 && orient2d(from, target, b) >= 0.0 {
                    return Some(e);
                }
                fallback = fallback.or(Some(e));
            }
        }
        fallback
    }

    /// Walks from `from` (a point inside triangle `start`) straight toward `target`.
    /// Stops at the triangle containing `target` or at the first subsegment crossed.
    pub fn walk(&self, start: TriId, from: Point, target: Point) -> Walk {
        let mut t = start;
        let limit = self.num_slots() + 16;
        for _ in 0..limit {
            let Some(exit) = self.exit_edge(t, from, target) else {
                return Walk::Found(t);
            };
            let tw = self.twin[exit];
            if tw == EdgeId::NONE || self.is_subsegment(exit) {
                return Walk::Blocked(exit);
            }
            t = tw.tri();
        }
        Walk::Lost
    }

    /// Visibility walk toward `target` from triangle `start`, ignoring subsegments (for
    /// locating arbitrary points: clicks, input vertices). Returns the containing triangle,
    /// or `None` if `target` is outside the mesh.
    pub fn locate(&self, start: TriId, target: Point) -> Option<TriId> {
        if !self.is_alive(start) {
            return None;
        }
        let [a, b, c] = self.tri_points(start);
        let from = Point::new((a.x + b.x + c.x) / 3.0, (a.y + b.y + c.y) / 3.0);
        let mut t = start;
        let limit = self.num_slots() + 16;
        for _ in 0..limit {
            let Some(exit) = self.exit_edge(t, from, target) else {
                return Some(t);
            };
            let tw = self.twin[exit];
            if tw == EdgeId::NONE {
                return None;
            }
            t = tw.tri();
        }
        // Straight walks cannot cycle in exact arithmetic; fall back to a scan.
        self.triangles().find(|&t| {
            let [a, b, c] = self.tri_points(t);
            orient2d(a, b, target) >= 0.0
                && orient2d(b, c, target) >= 0.0
                && orient2d(c, a, target) >= 0.0
        })
    }

    /// Computes the cavity of point `p` grown from `seeds` (the triangle containing `p`, or
    /// for a split the one or two triangles beside the subsegment `split`). Never crosses a
    /// subsegment; skips the triangles in `banned`.
    pub fn cavity(
        &self,
        scratch: &mut Scratch,
        seeds: &[TriId],
        p: Point,
        split: Option<EdgeId>,
        banned: &[TriId],
        out: &mut Cavity,
    ) {
        out.tris.clear();
        out.boundary.clear();
        out.split = split;
        let epoch = scratch.begin(self.num_slots());
        let split_twin = split.map(|e| self.twin[e]).unwrap_or(EdgeId::NONE);
        scratch.stack.clear();
        for &s in seeds {
            if scratch.tri_mark[s] != epoch {
                scratch.tri_mark[s] = epoch;
                scratch.stack.push(s);
                out.tris.push(s);
            }
        }
        // Triangles tested and rejected are remembered with a second mark value so each
        // neighbour is tested once: mark = epoch (in cavity), BAN (banned), else unknown.
        while let Some(t) = scratch.stack.pop() {
            for k in 0..3 {
                let e = t.edge(k);
                if Some(e) == split || e == split_twin {
                    continue;
                }
                let tw = self.twin[e];
                if tw == EdgeId::NONE || self.is_subsegment(e) {
                    out.boundary.push(e);
                    continue;
                }
                let n = tw.tri();
                if scratch.tri_mark[n] == epoch {
                    continue; // interior edge of the cavity
                }
                if banned.contains(&n) {
                    out.boundary.push(e);
                    continue;
                }
                let [a, b, c] = self.tri_points(n);
                if incircle(a, b, c, p) > 0.0 {
                    scratch.tri_mark[n] = epoch;
                    scratch.stack.push(n);
                    out.tris.push(n);
                } else {
                    out.boundary.push(e);
                }
            }
        }
        // Boundary edges were collected when their triangle was expanded; an edge whose
        // neighbour joined the cavity later is interior after all.
        out.boundary.retain(|&e| {
            let tw = self.twin[e];
            tw == EdgeId::NONE || self.is_subsegment(e) || scratch.tri_mark[tw.tri()] != epoch
        });
    }

    /// Checks that fanning `p` over the cavity's boundary gives counterclockwise triangles and
    /// that no boundary vertex repeats.
    pub fn check_cavity(
        &self,
        scratch: &mut Scratch,
        cav: &Cavity,
        p: Point,
    ) -> Result<(), CavityError> {
        for &e in &cav.boundary {
            let a = self.pt(self.org(e));
            let b = self.pt(self.dest(e));
            if orient2d(a, b, p) <= 0.0 {
                return Err(CavityError::NotStarShaped(e));
            }
        }
        if scratch.vstart.len() < self.points.len() {
            scratch.vstart.resize(self.points.len(), TriId::NONE);
        }
        let mut bad = None;
        for &e in &cav.boundary {
            let a = self.org(e);
            if scratch.vstart[a] != TriId::NONE {
                bad = Some(a);
            }
            scratch.vstart[a] = TriId(0);
        }
        for &e in &cav.boundary {
            scratch.vstart[self.org(e)] = TriId::NONE;
        }
        match bad {
            Some(v) => Err(CavityError::Pinched(v)),
            None => Ok(()),
        }
    }

    /// Computes the cavity and repairs it if a non-seed triangle makes it non-star-shaped
    /// (by leaving that triangle out). Errors if a seed itself is the problem. Returns
    /// whether a repair was needed (the caller then restores the Delaunay property by flips).
    pub fn valid_cavity(
        &self,
        scratch: &mut Scratch,
        seeds: &[TriId],
        p: Point,
        split: Option<EdgeId>,
        out: &mut Cavity,
    ) -> Result<bool, CavityError> {
        let mut banned: Vec<TriId> = Vec::new();
        loop {
            self.cavity(scratch, seeds, p, split, &banned, out);
            match self.check_cavity(scratch, out, p) {
                Ok(()) => return Ok(!banned.is_empty()),
                Err(CavityError::NotStarShaped(e)) => {
                    let t = e.tri();
                    if seeds.contains(&t) || banned.len() > out.tris.len() + 8 {
                        return Err(CavityError::NotStarShaped(e));
                    }
                    banned.push(t);
                }
                Err(err) => return Err(err),
            }
        }
    }

    /// Replaces the cavity by a fan of triangles around the new vertex `v` (already added
    /// at its point). For a split, the subsegment becomes two subsegments of segment `seg`
    /// meeting at `v`. Returns the new triangles.
    pub fn commit_cavity(
        &mut self,
        scratch: &mut Scratch,
        cav: &Cavity,
        v: VertexId,
        new_tris: &mut Vec<TriId>,
    ) {
        new_tris.clear();
        let (split_ends, split_seg) = match cav.split {
            Some(e) => ([self.org(e), self.dest(e)], self.seg[e]),
            None => ([VertexId::NONE, VertexId::NONE], NONE),
        };
        // Gather what the new triangles inherit before the cavity dies.
        let mut info = std::mem::take(&mut scratch.boundary);
        info.clear();
        info.extend(cav.boundary.iter().map(|&e| {
            (
                self.org(e),
                self.dest(e),
                self.twin[e],
                self.seg[e],
                self.region[e.tri()],
            )
        }));
        for &t in &cav.tris {
            self.kill_tri(t);
        }
        if scratch.vstart.len() < self.points.len() {
            scratch.vstart.resize(self.points.len(), TriId::NONE);
        }
        for &(a, b, tw, sg, reg) in &info {
            let t = self.alloc_tri([a, b, v], reg);
            self.link(t.edge(0), tw);
            self.seg[t.edge(0)] = sg;
            scratch.vstart[a] = t;
            new_tris.push(t);
        }
        for &t in new_tris.iter() {
            let [a, b, _] = self.tri[t];
            let partner = scratch.vstart[b];
            if partner != TriId::NONE {
                self.link(t.edge(1), partner.edge(2));
            }
            if split_ends.contains(&b) {
                self.seg[t.edge(1)] = split_seg;
            }
            if split_ends.contains(&a) {
                self.seg[t.edge(2)] = split_seg;
            }
        }
        for &(a, ..) in &info {
            scratch.vstart[a] = TriId::NONE;
        }
        scratch.boundary = info;
        for &t in new_tris.iter() {
            self.touch_tri(t);
        }
    }

    /// Flips the edge `e` (which must not be a subsegment and must have a twin), replacing
    /// triangles `a b c` and `b a d` by `a d c` and `d b c`. Returns the two triangle ids.
    pub fn flip(&mut self, e: EdgeId) -> (TriId, TriId) {
        let f = self.twin[e];
        let (t0, t1) = (e.tri(), f.tri());
        let a = self.org(e);
        let b = self.dest(e);
        let c = self.apex(e);
        let d = self.apex(f);
        // Outer edges: b->c, c->a (t0); a->d, d->b (t1).
        let bc = next(e);
        let ca = prev(e);
        let ad = next(f);
        let db = prev(f);
        let outer = |m: &Mesh, h: EdgeId| (m.twin[h], m.seg[h]);
        let (bc_t, bc_s) = outer(self, bc);
        let (ca_t, ca_s) = outer(self, ca);
        let (ad_t, ad_s) = outer(self, ad);
        let (db_t, db_s) = outer(self, db);
        let r0 = self.region[t0];
        // T0 = (a, d, c): a->d, d->c, c->a ; T1 = (d, b, c): d->b, b->c, c->d
        self.tri[t0] = [a, d, c];
        self.tri[t1] = [d, b, c];
        self.region[t1] = r0;
        let (e00, e01, e02) = (t0.edge(0), t0.edge(1), t0.edge(2));
        let (e10, e11, e12) = (t1.edge(0), t1.edge(1), t1.edge(2));
        for (h, tw, sg) in [
            (e00, ad_t, ad_s),
            (e02, ca_t, ca_s),
            (e10, db_t, db_s),
            (e11, bc_t, bc_s),
        ] {
            self.twin[h] = EdgeId::NONE;
            self.link(h, tw);
            self.seg[h] = sg;
        }
        self.seg[e01] = NONE;
        self.seg[e12] = NONE;
        self.link(e01, e12);
        self.touch_tri(t0);
        self.touch_tri(t1);
        (t0, t1)
    }

    /// Lawson's flip algorithm: flips edges from `stack` (and those it exposes) until every
    /// one is locally constrained Delaunay. Appends every triangle it changes to `changed`.
    pub fn legalize(&mut self, stack: &mut Vec<EdgeId>, changed: &mut Vec<TriId>) {
        let mut guard = 0usize;
        let limit = 64 * (self.num_slots() + 16);
        while let Some(e) = stack.pop() {
            guard += 1;
            if guard > limit {
                break; // cannot happen in exact arithmetic: Lawson's algorithm terminates
            }
            if !self.is_alive(e.tri()) || self.is_subsegment(e) || self.twin[e] == EdgeId::NONE {
                continue;
            }
            if self.is_locally_delaunay(e) {
                continue;
            }
            // The quadrilateral must be strictly convex for the flip to be valid.
            let f = self.twin[e];
            let (a, b, c, d) = (
                self.pt(self.org(e)),
                self.pt(self.dest(e)),
                self.pt(self.apex(e)),
                self.pt(self.apex(f)),
            );
            if orient2d(a, d, c) <= 0.0 || orient2d(d, b, c) <= 0.0 {
                continue;
            }
            let (t0, t1) = self.flip(e);
            changed.push(t0);
            changed.push(t1);
            // Outer edges of the two new triangles.
            stack.push(t0.edge(0));
            stack.push(t0.edge(2));
            stack.push(t1.edge(0));
            stack.push(t1.edge(1));
        }
    }

    /// The vertices around an interior vertex `v` in counterclockwise order, with the star's
    /// half-edges leaving `v`. `None` if `v`'s star is open (on the domain boundary).
    pub fn closed_star(&self, v: VertexId) -> Option<Vec<EdgeId>> {
        let start = self.vert_edge[v];
        if start == EdgeId::NONE {
            return None;
        }
        let mut out = Vec::with_capacity(8);
        let mut e = start;
        loop {
            out.push(e);
            let t = self.twin[prev(e)];
            if t == EdgeId::NONE {
                return None;
            }
            if t == start {
                return Some(out);
            }
            if out.len() > self.num_slots() {
                return None;
            }
            e = t;
        }
    }
}
