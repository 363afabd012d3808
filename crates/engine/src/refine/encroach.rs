//! Encroachment (§3.1, §4.1, §6.4, Appendix A Fig. A.4): which vertex encroaches upon a
//! subsegment under diametral circles, lenses or Chew's rule, the queue of encroached
//! subsegments `Q_s`, and the free vertices deleted before a split (Fig. A.2 Line 40).

use super::*;

impl Refiner {
    /// Does `w` encroach upon the subsegment `x y` under this run's rule (and angle bound)?
    pub(crate) fn encroaches(&self, x: Point, y: Point, w: Point) -> bool {
        crate::geometry::encroaches_at(self.params.encroachment, self.lens_cos2, x, y, w)
    }

    /// Which vertex, if any, encroaches upon the subsegment of half-edge `e`: the apex of
    /// either triangle beside it (Appendix A, Fig. A.4), the nearer to the midpoint.
    pub(crate) fn encroacher(&self, e: EdgeId) -> Option<VertexId> {
        let (x, y) = (self.mesh.org(e), self.mesh.dest(e));
        let (px, py) = (self.mesh.pt(x), self.mesh.pt(y));
        let m = px.midpoint(py);
        let mut best: Option<(f64, VertexId)> = None;
        for h in [e, self.mesh.twin[e]] {
            if h == EdgeId::NONE {
                continue;
            }
            let w = self.mesh.apex(h);
            let pw = self.mesh.pt(w);
            if self.encroaches(px, py, pw) {
                let d = pw.dist2(m);
                if best.is_none_or(|b| d < b.0) {
                    best = Some((d, w));
                }
            }
        }
        best.map(|b| b.1)
    }

    /// The subsegments encroached upon right now (by the apices beside them).
    pub fn encroached_subsegments(&self) -> Vec<SubsegRef> {
        let mut out = Vec::new();
        for t in self.mesh.triangles() {
            for k in 0..3 {
                let e = t.edge(k);
                if !self.mesh.is_subsegment(e) {
                    continue;
                }
                let tw = self.mesh.twin[e];
                if (tw == EdgeId::NONE || e < tw) && self.encroacher(e).is_some() {
                    out.push(self.subseg_ref(e));
                }
            }
        }
        out
    }

    pub(super) fn subseg_ref(&self, e: EdgeId) -> SubsegRef {
        SubsegRef {
            seg: self.mesh.seg[e],
            ends: [self.mesh.org(e), self.mesh.dest(e)],
        }
    }

    /// Was the subsegment of half-edge `e` declined for precision?
    pub(super) fn is_declined(&self, e: EdgeId) -> bool {
        self.declined
            .contains(&sorted([self.mesh.org(e), self.mesh.dest(e)]))
    }

    /// Can this subsegment be split in double precision (and was it never declined)?
    pub(super) fn splittable(&self, s: &SubsegRef) -> bool {
        if self.declined.contains(&sorted(s.ends)) {
            return false;
        }
        let (x, y) = (self.mesh.pt(s.ends[0]), self.mesh.pt(s.ends[1]));
        let m = x.midpoint(y);
        x.dist(y) / 2.0 >= self.floor && m != x && m != y
    }

    /// May no vertex go on the subsegment of half-edge `e` ([`Params::no_steiner`], Triangle's
    /// `-Y`: the boundary, subsegments with a triangle on one side only; `-YY`: any)?
    pub(super) fn is_banned(&self, e: EdgeId) -> bool {
        match self.params.no_steiner {
            SteinerBan::Off => false,
            SteinerBan::Boundary => self.mesh.is_subsegment(e) && self.mesh.twin[e] == EdgeId::NONE,
            SteinerBan::Segments => self.mesh.is_subsegment(e),
        }
    }

    /// Queues the subsegment `e` if a vertex beside it encroaches upon it (Lines 4, 46–48, 52).
    /// A subsegment that may carry no vertex ([`Refiner::is_banned`]) is never queued.
    pub(super) fn check_subsegment(&mut self, e: EdgeId) -> bool {
        if self.is_declined(e) || self.is_banned(e) {
            return false;
        }
        if let Some(w) = self.encroacher(e) {
            self.seg_queue.push_back(SegEntry {
                ends: [self.mesh.org(e), self.mesh.dest(e)],
                by: Some(Parent::Vertex(w)),
                sides: None,
            });
            true
        } else {
            false
        }
    }

    /// Free vertices inside the diametral circle of subsegment `e` and visible from the
    /// vertex about to split it at `from` (§4.1, §6.4, Fig. A.2 Line 40; with shells the split
    /// point is not the midpoint), in increasing id order.
    ///
    /// With the lens tied to the angle bound (Triangle's test, the mesher's default) the
    /// deletions are Triangle 1.6's instead ([`Refiner::free_apexes_to_delete`], here with the
    /// acute test taken now; `split_subsegment` passes the one taken before the deletions).
    pub(crate) fn free_vertices_to_delete(&self, e: EdgeId, from: Point) -> Vec<VertexId> {
        if self.params.encroachment == Encroachment::BoundLens {
            return self.free_apexes_to_delete(e, self.side_spans(e));
        }
        self.in_diametral_circle_visible(e, from, |k| k == VertexKind::Free)
    }

    /// Triangle 1.6's deletions before a subsegment split (`splitencsegs`): on each side of
    /// `e`, the apex of the triangle there, if it is a free vertex inside the diametral
    /// circle and that side's triangle had no other subsegment when the subsegment came to be
    /// split (it spanned no input angle at an end of `e`: `sides`, as
    /// [`Refiner::side_spans`] gives it, taken before the first deletion); one per step, so
    /// the next apex is looked at after each deletion. The paper's rule
    /// (every visible free vertex in the circle) deletes, when the interior was refined before
    /// a long boundary subsegment became encroached (as with the shortest-edge-first queue and
    /// an area bound), most of the interior again: quadratic work for nothing.
    pub(super) fn free_apexes_to_delete(&self, e: EdgeId, sides: [[bool; 2]; 2]) -> Vec<VertexId> {
        let (x, y) = (
            self.mesh.pt(self.mesh.org(e)),
            self.mesh.pt(self.mesh.dest(e)),
        );
        let mut out = Vec::new();
        for (h, side) in [(e, sides[0]), (self.mesh.twin[e], sides[1])] {
            if h == EdgeId::NONE || side[0] || side[1] {
                continue;
            }
            let w = self.mesh.apex(h);
            if self.info[w].kind == VertexKind::Free && in_diametral_circle(x, y, self.mesh.pt(w)) {
                out.push(w);
            }
        }
        out.sort_unstable();
        out
    }

    /// Vertices of the kinds `keep` accepts inside the diametral circle of subsegment `e`
    /// (its ends excluded) and visible from `from`, a point on `e`, in increasing id order.
    fn in_diametral_circle_visible(
        &self,
        e: EdgeId,
        from: Point,
        keep: impl Fn(VertexKind) -> bool,
    ) -> Vec<VertexId> {
        let (x, y) = (
            self.mesh.pt(self.mesh.org(e)),
            self.mesh.pt(self.mesh.dest(e)),
        );
        let m = x.midpoint(y);
        let r2 = x.dist2(y) / 4.0;
        let mut seen: Vec<TriId> = Vec::new();
        let mut stack: Vec<TriId> = Vec::new();
        for h in [e, self.mesh.twin[e]] {
            if h != EdgeId::NONE {
                stack.push(h.tri());
                seen.push(h.tri());
            }
        }
        let mut found: Vec<VertexId> = Vec::new();
        while let Some(t) = stack.pop() {
            for k in 0..3 {
                let h = t.edge(k);
                let w = self.mesh.org(h);
                if keep(self.info[w].kind)
                    && w != self.mesh.org(e)
                    && w != self.mesh.dest(e)
                    && in_diametral_circle(x, y, self.mesh.pt(w))
                    && !found.contains(&w)
                {
                    found.push(w);
                }
                let tw = self.mesh.twin[h];
                if tw == EdgeId::NONE || self.mesh.is_subsegment(h) || seen.contains(&(tw.tri())) {
                    continue;
                }
                // Cross only edges that reach into the disk.
                let (a, b) = (
                    self.mesh.pt(self.mesh.org(h)),
                    self.mesh.pt(self.mesh.dest(h)),
                );
                if crate::geometry::segment_distance2(a, b, m) < r2 {
                    seen.push(tw.tri());
                    stack.push(tw.tri());
                }
            }
        }
        found.sort_unstable();
        let tw = self.mesh.twin[e];
        found.retain(|&w| {
            let pw = self.mesh.pt(w);
            // Start on w's side of the subsegment.
            let start = if orient2d(x, y, pw) > 0.0 {
                e.tri()
            } else if tw != EdgeId::NONE {
                tw.tri()
            } else {
                return false;
            };
            matches!(self.mesh.walk(start, from, pw), Walk::Found(_))
        });
        found
    }

    /// The parent of the vertex splitting subsegment `e` at `at` because rejected
    /// circumcenter `rid` lies beyond it, under Chew's rule (§4.1; Lemma 5, §4.2), after the
    /// deletions of Line 40: the closest input or segment vertex inside the diametral circle
    /// and visible from `at`; else, as the proof of Lemma 5 goes back to just before the
    /// deletions (Fig. 16), a vertex u inside the circle on the skinny triangle's side — its
    /// corners and the free vertices deleted for this split — one within r_v = |s|/2 of an
    /// end of `s` (the nearest such), else the most recently inserted. Falls back to the
    /// rejected circumcenter when there is none.
    pub(super) fn chew_parent(&self, e: EdgeId, at: Point, rid: u32) -> Parent {
        let (a, b) = (self.mesh.org(e), self.mesh.dest(e));
        let (x, y) = (self.mesh.pt(a), self.mesh.pt(b));
        let remaining = self.in_diametral_circle_visible(e, at, |k| k != VertexKind::Free);
        if let Some(&p) = remaining.iter().min_by(|&&u, &&w| {
            self.mesh
                .pt(u)
                .dist2(at)
                .total_cmp(&self.mesh.pt(w).dist2(at))
                .then(u.cmp(&w))
        }) {
            return Parent::Vertex(p);
        }
        let Some(rej) = self.rejected.get(rid as usize) else {
            return Parent::Rejected(rid);
        };
        let m = x.midpoint(y);
        let rv = x.dist(y) / 2.0;
        // The skinny triangle's side of s: where its corners not on s lie.
        let side = rej
            .tri
            .iter()
            .map(|&u| orient2d(x, y, self.mesh.pt(u)))
            .find(|o| *o != 0.0)
            .unwrap_or(0.0);
        let key = sorted([a, b]);
        let deleted = self
            .deleted_for
            .iter()
            .filter(|(k, _)| *k == key)
            .map(|&(_, w)| w)
            .filter(|&w| orient2d(x, y, self.mesh.pt(w)) * side > 0.0);
        let mut inside: Vec<VertexId> = rej
            .tri
            .iter()
            .copied()
            .chain(deleted)
            .filter(|&u| u != a && u != b)
            .filter(|&u| self.mesh.pt(u).dist(m) <= rv * (1.0 + 1e-12))
            .collect();
        inside.sort_unstable();
        inside.dedup();
        let end_dist = |u: VertexId| {
            let p = self.mesh.pt(u);
            p.dist(x).min(p.dist(y))
        };
        if let Some(&u) = inside
            .iter()
            .filter(|&&u| end_dist(u) <= rv)
            .min_by(|&&u, &&w| end_dist(u).total_cmp(&end_dist(w)).then(u.cmp(&w)))
        {
            return Parent::Vertex(u);
        }
        match inside.iter().max() {
            Some(&u) => Parent::Vertex(u),
            None => Parent::Rejected(rid),
        }
    }
}
