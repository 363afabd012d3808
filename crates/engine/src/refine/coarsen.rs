//! Coarsening ([`Params::coarsen`]; beyond the paper, the mesher's default): once both queues
//! are empty, each free vertex is removed again if every triangle its deletion would leave
//! meets the bounds. Only where no area bound or size field bounds the triangles' size
//! ([`Refiner::sizes_bounded`]).
//!
//! Delaunay refinement inserts a vertex to mend one triangle at a time, and the order of the
//! queue decides which vertices a region ends with; later insertions nearby can make an
//! earlier one unnecessary (a grading from a tiny feature out to a large box keeps a few
//! rings more than it needs). A free vertex whose star polygon, re-triangulated Delaunay as
//! Line 40's deletions do ([`crate::mesh::Mesh::plan_deletion`]), has only triangles within
//! the angle bound (or, where the star already has triangles outside it, no more of them and
//! none worse: [`Refiner::no_worse`]), and leaves no subsegment on its
//! boundary encroached, is deleted. Nothing else changes: the mesh stays constrained Delaunay
//! (deleting a vertex from a Delaunay triangulation leaves the Delaunay triangulation of the
//! others), no triangle below the bound is added (the test is the plain angle, without the
//! Terminator's or Miller, Pav and Walkington's exemptions), and the run ends, since nothing
//! is inserted: each vertex is tried once, and again only when a neighbour goes.

use super::*;

/// Stars of more triangles are not tried. Measured on a glyph sheet of 350,000 vertices at
/// q25 (`dejavu_sansbold_glyphsheet`): of the stars of 4, 5 and 6 triangles, 31%, 18% and 9%
/// could go; of 7, 5%; of 8, 1.4%; of more, under 0.5%. Those of 7 and more were half the
/// tries and a quarter of the removals (12,308 with all, 8,790 without).
const MAX_DEGREE: usize = 6;

impl Refiner {
    /// Is the size of the triangles bounded (an area bound, global, regional or by an `.area`
    /// file, or a size field)? Then coarsening does not run: the bound, not the grading,
    /// places most vertices, and few can go (on the unit square at q30 and 1e6 triangles,
    /// 5,284 of 501,324, 1%, for a third more refinement time), where without a bound the
    /// grading's vertices often can (`../shared/real-inputs`' largest at q25: 1.3–5.4% fewer
    /// triangles for 5–10% more of the process's time).
    pub(super) fn sizes_bounded(&self) -> bool {
        self.params.max_area.is_some()
            || self.region_area.iter().any(Option::is_some)
            || self.area_field.is_some()
            || self.size_field.is_some()
    }

    /// Begins coarsening: every free vertex is a candidate, in the order of their triangles in
    /// memory (a star is a few triangles reached through their neighbours: in vertex order,
    /// each star was a handful of cache misses, most of coarsening's time on a 350,000-vertex
    /// glyph sheet).
    pub(super) fn begin_coarsening(&mut self) {
        self.phase = Phase::Coarsening;
        let mut todo: Vec<VertexId> = (0..self.info.len())
            .map(VertexId::from_index)
            .filter(|&v| self.info[v].kind == VertexKind::Free && self.info[v].deleted.is_none())
            .collect();
        // Popped from the end: the highest slot last.
        todo.sort_unstable_by_key(|&v| std::cmp::Reverse(self.mesh.vert_edge[v]));
        self.coarsen_todo = todo;
    }

    /// The next deletion, or `None` when no candidate is left.
    pub(super) fn coarsen_next(&mut self) -> Option<Event> {
        while let Some(v) = self.coarsen_todo.pop() {
            if let Some(ev) = self.try_coarsen(v) {
                return Some(ev);
            }
        }
        None
    }

    /// Deletes `v` if every triangle its deletion leaves meets the bounds.
    fn try_coarsen(&mut self, v: VertexId) -> Option<Event> {
        if self.info[v].kind != VertexKind::Free || self.info[v].deleted.is_some() {
            return None;
        }
        let plan = self.mesh.plan_deletion(v, MAX_DEGREE)?;
        if !plan.triangles.iter().all(|&t| self.good_planned(t)) && !self.no_worse(v, &plan) {
            return None;
        }
        for &([x, y], w) in &plan.walls {
            let (px, py) = (self.mesh.pt(x), self.mesh.pt(y));
            if self.encroaches(px, py, self.mesh.pt(w)) {
                return None;
            }
        }
        if !plan.strictly_delaunay(&self.mesh) {
            return None;
        }
        let at = self.mesh.pt(v);
        // The star: the polygon's edges, each with v.
        let n = plan.polygon.len();
        let cavity = if self.unrecorded {
            Vec::new()
        } else {
            (0..n)
                .map(|i| [plan.polygon[i], plan.polygon[(i + 1) % n], v])
                .collect()
        };
        let mut neighbours: Vec<VertexId> = plan
            .polygon
            .iter()
            .copied()
            .filter(|&w| self.info[w].kind == VertexKind::Free)
            .collect();
        // Tried next in increasing id order (the last pushed is tried first).
        neighbours.sort_unstable_by(|a, b| b.cmp(a));
        let mut changed = std::mem::take(&mut self.new_tris);
        let ok = self.mesh.delete_vertex(v, &mut changed);
        self.new_tris = changed;
        if !ok {
            return None;
        }
        self.coarsened += 1;
        self.info[v].deleted = Some(self.steps + 1);
        // Its neighbours may go now: each is tried again, next.
        self.coarsen_todo.extend(neighbours);
        Some(Event::Coarsen {
            vertex: v,
            at,
            cavity,
        })
    }

    /// Would `v`'s deletion leave its star no worse where it is already outside the bound: no
    /// more triangles outside the bound than the star has now (by [`Refiner::good_planned`]),
    /// and none with a larger circumradius-to-shortest-edge ratio (a smaller angle) than its
    /// worst? Triangles stay outside the bound where no split may mend them: a subsegment
    /// that may carry no vertex (Triangle's `-Y`), a small input angle, a split the
    /// Terminator declined. A vertex inserted for such a triangle that left it bad, or moved
    /// the badness next door, does nothing for the mesh (`double_hex3.poly` with `-pqY`:
    /// 26 triangles, 11 below 20°, where Triangle makes 24; without that vertex 24, the same 11).
    fn no_worse(&self, v: VertexId, plan: &crate::delete::PlannedDeletion) -> bool {
        let n = plan.polygon.len();
        let old: Vec<[VertexId; 3]> = (0..n)
            .map(|i| [plan.polygon[i], plan.polygon[(i + 1) % n], v])
            .collect();
        let worst = |ts: &[[VertexId; 3]]| {
            ts.iter()
                .map(|t| {
                    let [a, b, c] = t.map(|w| self.mesh.pt(w));
                    let r = tri_shape(a, b, c).ratio;
                    if r.is_nan() {
                        f64::INFINITY
                    } else {
                        r
                    }
                })
                .fold(0.0f64, f64::max)
        };
        let bad = |ts: &[[VertexId; 3]]| ts.iter().filter(|&&t| !self.good_planned(t)).count();
        bad(&plan.triangles) <= bad(&old) && worst(&plan.triangles) <= worst(&old)
    }

    /// Does the planned triangle `t` (counterclockwise) meet the angle bound as
    /// [`Refiner::assess`] would find it, without any exemption (and, with §7.2's
    /// radius-guarded bound, within ratio 1, stricter than `assess`)? Coarsening runs only
    /// where no area bound or size field applies ([`Refiner::sizes_bounded`]), so the angle is
    /// the only bound.
    fn good_planned(&self, t: [VertexId; 3]) -> bool {
        let [a, b, c] = t.map(|v| self.mesh.pt(v));
        let s = tri_shape(a, b, c);
        let touches_segment = t.iter().any(|&v| self.info[v].kind == VertexKind::Segment);
        let bound = match self.params.interior {
            Some(InteriorBound::SegmentFree) if !touches_segment => self.ratio_bound.min(1.0),
            Some(InteriorBound::RadiusGuarded) => self.ratio_bound.min(1.0),
            _ => self.ratio_bound,
        };
        // A NaN ratio (a degenerate triangle) is not good either.
        !s.ratio.is_nan() && s.ratio <= bound
    }
}
