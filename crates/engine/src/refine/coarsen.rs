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
//! the angle bound (or, with Triangle's `-Y`, where the star already has triangles outside it
//! that no split may mend, no more of them and none worse: [`Refiner::no_worse`]), and leaves
//! no subsegment on its boundary encroached, is deleted. A vertex refinement put inside a
//! segment goes the same way, its two subsegments joined into one
//! ([`crate::mesh::Mesh::plan_segment_deletion`]: each side of the segment re-triangulated on
//! the joined subsegment), if the joined subsegment is not encroached either — the mesh is then
//! one refinement would have been content with, as Fig. A.1's Lines 3–5 would not split that
//! subsegment (a long segment graded toward a tiny feature keeps many more vertices than its
//! final neighbourhood needs: `comb_segments_10_gap1e-2` at q20, 1,572 triangles without
//! coarsening, 960 with it; Triangle 1,580). Nothing else changes: the mesh stays constrained Delaunay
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

/// The most triangles around a segment vertex that coarsening tries: its star has a side
/// more than a free vertex's (a segment vertex inside the domain has about 6 to 8).
const MAX_SEGMENT_DEGREE: usize = 8;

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

    /// Begins coarsening: every free vertex and every vertex refinement put on a segment is a
    /// candidate, in the order of their triangles in
    /// memory (a star is a few triangles reached through their neighbours: in vertex order,
    /// each star was a handful of cache misses, most of coarsening's time on a 350,000-vertex
    /// glyph sheet).
    pub(super) fn begin_coarsening(&mut self) {
        self.phase = Phase::Coarsening;
        let mut todo: Vec<VertexId> = (0..self.info.len())
            .map(VertexId::from_index)
            .filter(|&v| self.coarsenable(v))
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

    /// A free vertex, or a vertex refinement put inside a segment, not deleted.
    fn coarsenable(&self, v: VertexId) -> bool {
        matches!(self.info[v].kind, VertexKind::Free | VertexKind::Segment)
            && self.info[v].deleted.is_none()
    }

    /// Deletes `v` if every triangle its deletion leaves meets the bounds.
    fn try_coarsen(&mut self, v: VertexId) -> Option<Event> {
        if !self.coarsenable(v) {
            return None;
        }
        if self.info[v].kind == VertexKind::Segment {
            return self.try_coarsen_segment_vertex(v);
        }
        let plan = self.mesh.plan_deletion(v, MAX_DEGREE)?;
        if !plan.triangles.iter().all(|&t| self.good_planned(t)) {
            let n = plan.polygon.len();
            let old: Vec<[VertexId; 3]> = (0..n)
                .map(|i| [plan.polygon[i], plan.polygon[(i + 1) % n], v])
                .collect();
            if self.params.no_steiner == SteinerBan::Off || !self.no_worse(&old, &plan.triangles) {
                return None;
            }
        }
        if !self.walls_kept_and_delaunay(&plan) {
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
            .filter(|&w| self.coarsenable(w))
            .collect();
        // Tried next in increasing id order (the last pushed is tried first).
        neighbours.sort_unstable_by(|a, b| b.cmp(a));
        self.remove(v, at, cavity, neighbours, |m, changed| {
            m.delete_vertex(v, changed)
        })
    }

    /// Removes `v` by `delete` (which changes nothing and says `false` if it cannot): counts
    /// it, marks it deleted, queues its `neighbours` to be tried again next (they may go now),
    /// and returns its event.
    fn remove(
        &mut self,
        v: VertexId,
        at: Point,
        cavity: Vec<[VertexId; 3]>,
        neighbours: Vec<VertexId>,
        delete: impl FnOnce(&mut Mesh, &mut Vec<TriId>) -> bool,
    ) -> Option<Event> {
        let mut changed = std::mem::take(&mut self.new_tris);
        let ok = delete(&mut self.mesh, &mut changed);
        self.new_tris = changed;
        if !ok {
            return None;
        }
        self.coarsened += 1;
        self.info[v].deleted = Some(self.steps + 1);
        self.coarsen_todo.extend(neighbours);
        Some(Event::Coarsen {
            vertex: v,
            at,
            cavity,
        })
    }

    /// Does the planned deletion leave no subsegment on its star's boundary encroached by the
    /// vertex that would then face it, and is it the star's unique constrained Delaunay
    /// triangulation ([`crate::delete::PlannedDeletion::strictly_delaunay`])?
    fn walls_kept_and_delaunay(&self, plan: &crate::delete::PlannedDeletion) -> bool {
        plan.walls
            .iter()
            .all(|&([x, y], w)| !self.encroaches(self.mesh.pt(x), self.mesh.pt(y), self.mesh.pt(w)))
            && plan.strictly_delaunay(&self.mesh)
    }

    /// Would a deletion that turns the star triangles `old` into `new` leave them no worse
    /// where they are already outside the bound (only with [`Params::no_steiner`]): no
    /// more triangles outside the bound than the star has now (by [`Refiner::good_planned`]),
    /// and none with a larger circumradius-to-shortest-edge ratio (a smaller angle) than its
    /// worst? With `-Y`, triangles stay outside the bound beside the subsegments that may carry
    /// no vertex; a vertex inserted for such a triangle that left it bad, or moved the badness
    /// next door, does nothing for the mesh (`double_hex3.poly` with `-pqY`: 26 triangles, 11
    /// below 20°, where Triangle makes 24; without that vertex 24, the same 11). Not elsewhere:
    /// a count does not see the triangles' size, and near a small input angle the rule would
    /// trade bad triangles for fewer, larger ones.
    fn no_worse(&self, old: &[[VertexId; 3]], new: &[[VertexId; 3]]) -> bool {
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
        bad(new) <= bad(old) && worst(new) <= worst(old)
    }

    /// Deletes `v`, a vertex inside a segment, joining its two subsegments into one, if every
    /// triangle its deletion leaves meets the bounds (no exception: see [`Refiner::no_worse`]),
    /// the joined subsegment and every other on the star's boundary is not encroached by the
    /// vertex that would then face it, and each side's new triangles are strictly Delaunay.
    /// The mesh is then what refinement would have left had it never split there: the
    /// subsegment is not encroached, so Fig. A.1's Lines 3–5 would not split it.
    fn try_coarsen_segment_vertex(&mut self, v: VertexId) -> Option<Event> {
        let (plans, old) = self.mesh.plan_segment_deletion(v, MAX_SEGMENT_DEGREE)?;
        let new: Vec<[VertexId; 3]> = plans
            .iter()
            .flat_map(|p| p.triangles.iter().copied())
            .collect();
        if !new.iter().all(|&t| self.good_planned(t)) {
            return None;
        }
        if !plans.iter().all(|p| self.walls_kept_and_delaunay(p)) {
            return None;
        }
        let at = self.mesh.pt(v);
        let mut neighbours: Vec<VertexId> = plans
            .iter()
            .flat_map(|p| p.polygon.iter().copied())
            .filter(|&w| w != v && self.coarsenable(w))
            .collect();
        neighbours.sort_unstable_by(|a, b| b.cmp(a));
        neighbours.dedup();
        let cavity = if self.unrecorded { Vec::new() } else { old };
        self.remove(v, at, cavity, neighbours, |m, changed| {
            m.delete_segment_vertex(v, MAX_SEGMENT_DEGREE, changed)
        })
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
