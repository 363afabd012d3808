//! Where a Steiner point goes: a subsegment's midpoint, its concentric-shell point (§6.2,
//! Fig. 25) or a range-restricted piece (§7.3, Fig. 36); a triangle's circumcenter (§3.1) or
//! Üngör's off-center (as Triangle 1.6); and the insertion radius a point gets (Fig. 10).

use super::*;

impl Refiner {
    /// Where subsegment `s` is split, and how:
    /// - with concentric shells (§6.2, Fig. 25; part of the Terminator) and an end that is an
    ///   apex (an input vertex shared with another segment), at the power of two from that
    ///   apex that splits it most evenly (if both ends are apices, the lower-numbered one's
    ///   shells are used, as §6.2 allows either);
    ///   — with range-restricted splitting too, only at an apex where the subsegment is in a
    ///   cluster (§6.3): elsewhere §7.3's rules apply (§7.3);
    ///   — with [`Params::local_shells`] (Triangle 1.6), at an apex outside a cluster only
    ///   while one triangle spans from the subsegment to the other segment there;
    /// - else with range-restricted splitting (§7.3), a subsegment of illegal length is split
    ///   so that both pieces are legal;
    /// - else at its midpoint.
    pub(crate) fn split_point(&self, s: &SubsegRef) -> (Point, SplitKind) {
        self.split_point_spanned(s, None)
    }

    /// [`Refiner::split_point`] with Triangle's acute test for each of `s.ends` already taken
    /// (`spans`, in the order of `s.ends`; see [`SegEntry::sides`]) instead of taken now.
    pub(crate) fn split_point_spanned(
        &self,
        s: &SubsegRef,
        spans: Option<[bool; 2]>,
    ) -> (Point, SplitKind) {
        let (x, y) = (self.mesh.pt(s.ends[0]), self.mesh.pt(s.ends[1]));
        let m = x.midpoint(y);
        let other = |v: VertexId| if v == s.ends[0] { s.ends[1] } else { s.ends[0] };
        let in_cluster = |v: VertexId| {
            crate::cluster::cluster_at(&self.mesh, v, other(v)).is_some_and(|c| c.is_cluster())
        };
        let is_apex = |v: VertexId| {
            self.apex.get(v.index()).copied().unwrap_or(false)
                && (!self.params.range_restricted || in_cluster(v))
        };
        // A deterministic choice of the "first" end, independent of the edge's direction.
        let lo_first = s.ends[0] < s.ends[1];
        if self.params.uses_shells() {
            let (mut ax, mut ay) = (is_apex(s.ends[0]), is_apex(s.ends[1]));
            if self.params.local_shells {
                let (lx, ly) = match spans {
                    Some([a, b]) => (a, b),
                    None => self.spanned_ends(s),
                };
                ax = ax && (lx || in_cluster(s.ends[0]));
                ay = ay && (ly || in_cluster(s.ends[1]));
            }
            let from_x = match (ax, ay) {
                (true, false) => Some(true),
                (false, true) => Some(false),
                (true, true) => Some(lo_first),
                (false, false) => None,
            };
            if let Some(from_x) = from_x {
                let (a, b) = if from_x { (x, y) } else { (y, x) };
                let len = a.dist(b);
                let r = crate::split::shell_distance(len);
                let p = a.add(b.sub(a).scale(r / len));
                if p != a && p != b && p.is_finite() {
                    let kind = if (r / len - 0.5).abs() < 1e-12 {
                        SplitKind::Midpoint
                    } else {
                        SplitKind::Shell
                    };
                    return (p, kind);
                }
                return (m, SplitKind::Midpoint);
            }
        }
        if self.params.range_restricted {
            let range = if matches!(
                self.params.encroachment,
                Encroachment::DiametralCircle | Encroachment::OpenCircle
            ) {
                crate::split::LegalRange::Sqrt2
            } else {
                crate::split::LegalRange::Sqrt3
            };
            let len = x.dist(y);
            if let Some(piece) = crate::split::range_restricted_piece(len, range) {
                let (a, b) = if lo_first { (x, y) } else { (y, x) };
                let p = a.add(b.sub(a).scale(piece / len));
                if p != a && p != b && p.is_finite() {
                    return (p, SplitKind::RangeRestricted);
                }
            }
        }
        (m, SplitKind::Midpoint)
    }

    /// Triangle 1.6's "acute" test (`splitencsegs`) side by side: for the triangle left of
    /// the half-edge `e` and the one right of it, does it have another subsegment at `e`'s
    /// origin, and at its destination?
    pub(super) fn side_spans(&self, e: EdgeId) -> [[bool; 2]; 2] {
        let mut out = [[false; 2]; 2];
        // In h's triangle, prev(h) meets h at its origin, next(h) at its destination.
        out[0] = [
            self.mesh.is_subsegment(crate::mesh::prev(e)),
            self.mesh.is_subsegment(crate::mesh::next(e)),
        ];
        let tw = self.mesh.twin[e];
        if tw != EdgeId::NONE {
            // The twin runs the other way: its origin is e's destination.
            out[1] = [
                self.mesh.is_subsegment(crate::mesh::next(tw)),
                self.mesh.is_subsegment(crate::mesh::prev(tw)),
            ];
        }
        out
    }

    /// Triangle 1.6's "acute" test (`splitencsegs`): for each end of subsegment `s`, does a
    /// triangle beside `s` have another subsegment at that end (one triangle spans the angle
    /// between the two segments there)? [`Refiner::side_spans`] of either side, joined.
    pub(super) fn spanned_ends(&self, s: &SubsegRef) -> (bool, bool) {
        let Some(e) = self.mesh.find_undirected(s.ends[0], s.ends[1]) else {
            return (false, false);
        };
        let [l, r] = self.side_spans(e);
        let (at_org, at_dest) = (l[0] || r[0], l[1] || r[1]);
        if self.mesh.org(e) == s.ends[0] {
            (at_org, at_dest)
        } else {
            (at_dest, at_org)
        }
    }

    /// The point inserted to split a bad triangle: its circumcenter, or with
    /// [`Params::offcenter`] Üngör's off-center as Triangle 1.6 computes it — on the bisector
    /// of the shortest edge `pq`, at `0.475·sqrt((1+cos θ)/(1−cos θ))·|pq| = 0.475·cot(θ/2)·|pq|` from its
    /// midpoint, when that is nearer than the circumcenter. Returns the point and whether it
    /// is the off-center.
    pub(crate) fn insertion_point(&self, t: TriId) -> Option<(Point, bool)> {
        let pts = self.mesh.tri_points(t);
        let cc = circumcenter(pts[0], pts[1], pts[2])?;
        if !self.params.offcenter || self.params.min_angle <= 0.0 {
            return Some((cc, false));
        }
        // The shortest edge, ties broken as Triangle 1.6's `findcircumcenter` breaks them
        // (the triangle's corners in its order, a new vertex's fan triangles (a, b, v) as
        // Triangle tests them: org, dest, apex): org–dest if strictly the shortest, else
        // apex–org if shorter than dest–apex, else dest–apex.
        let k = offcenter_edge(crate::geometry::edge_lengths2(pts[0], pts[1], pts[2]));
        let (p, q) = (pts[k], pts[(k + 1) % 3]);
        // Triangle 1.6: offconstant = 0.475·sqrt((1 + cos θ)/(1 − cos θ)) = 0.475·cot(θ/2),
        // with cos θ itself (Triangle squares its `goodangle` only afterwards).
        let cos = self.params.min_angle.to_radians().cos();
        let off = 0.475 * ((1.0 + cos) / (1.0 - cos)).sqrt();
        let d = q.sub(p);
        // The triangle is counterclockwise, so its third vertex is left of p -> q.
        let o = Point::new(p.x + 0.5 * d.x - off * d.y, p.y + 0.5 * d.y + off * d.x);
        if o.dist2(p) < cc.dist2(p) && o.is_finite() {
            Some((o, true))
        } else {
            Some((cc, false))
        }
    }

    /// The distance from `p` to the nearest vertex of the current cavity's boundary: the
    /// insertion radius `p` gets (Fig. 10).
    pub(super) fn cavity_radius(&self, p: Point) -> f64 {
        // One square root: it is monotone and correctly rounded, so this is the nearest
        // distance exactly.
        self.cavity
            .boundary
            .iter()
            .map(|&e| self.mesh.pt(self.mesh.org(e)).dist2(p))
            .fold(f64::INFINITY, f64::min)
            .sqrt()
    }
}

/// The edge an off-center is placed on, given the squared lengths `l` of the edges of a
/// triangle `(p0, p1, p2)` (edge k from corner k to corner k+1): the shortest, ties broken as
/// Triangle 1.6's `findcircumcenter` breaks them (org = p0, dest = p1, apex = p2): org–dest
/// if strictly the shortest, else apex–org if shorter than dest–apex, else dest–apex.
pub(crate) fn offcenter_edge(l: [f64; 3]) -> usize {
    if l[0] < l[2] && l[0] < l[1] {
        0
    } else if l[2] < l[1] {
        2
    } else {
        1
    }
}

#[cfg(test)]
mod test {
    use super::offcenter_edge;

    #[test]
    fn off_center_edges_break_ties_as_triangle_does() {
        // A unique shortest edge.
        assert_eq!(offcenter_edge([1.0, 2.0, 3.0]), 0);
        assert_eq!(offcenter_edge([2.0, 1.0, 3.0]), 1);
        assert_eq!(offcenter_edge([3.0, 2.0, 1.0]), 2);
        // Ties: org–dest ties with dest–apex -> dest–apex; with apex–org -> apex–org;
        // dest–apex ties with apex–org -> dest–apex; all equal -> dest–apex.
        assert_eq!(offcenter_edge([1.0, 1.0, 2.0]), 1);
        assert_eq!(offcenter_edge([1.0, 2.0, 1.0]), 2);
        assert_eq!(offcenter_edge([2.0, 1.0, 1.0]), 1);
        assert_eq!(offcenter_edge([1.0, 1.0, 1.0]), 1);
    }
}
