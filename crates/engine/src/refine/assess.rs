//! Is a triangle bad, and why (§3.1; §6.2; Fig. A.1 Line 8; §7.2): skinny by the
//! circumradius-to-shortest-edge ratio B, too large for its area bound, or, with the
//! radius-guarded interior bound, a `soft` candidate.

use super::*;

impl Refiner {
    /// Is triangle `t` bad: skinny (ratio above B) or too large? Returns its queue entry.
    ///
    /// With the Terminator only non-input angles count (Fig. A.1, Line 8): a corner between
    /// two subsegments is the input's angle and cannot be improved. With concentric shells
    /// alone, a triangle bearing a small input angle is left alone entirely (§6.2). With
    /// [`InteriorBound::SegmentFree`] the bound is B = 1 for triangles without segment
    /// vertices; with [`InteriorBound::RadiusGuarded`] triangles between 1 and B are queued
    /// as `soft` (§7.2).
    pub(crate) fn assess(&self, t: TriId) -> Option<BadTri> {
        let [a, b, c] = self.mesh.tri_points(t);
        let s = tri_shape(a, b, c);
        let large = self.area_limit(t).is_some_and(|m| s.area > m) || self.exceeds_size(t);
        let ratio = if self.params.terminator.is_some() {
            self.non_input_ratio(t, &s)
        } else if self.params.shells && self.bears_small_input_angle(t) {
            0.0
        } else {
            s.ratio
        };
        let bound = match self.params.interior {
            Some(InteriorBound::SegmentFree) if !self.touches_segment_interior(t) => {
                self.ratio_bound.min(1.0)
            }
            _ => self.ratio_bound,
        };
        let skinny = ratio > bound && !(self.params.mpw && self.on_one_shell(t, &s));
        let soft = !skinny
            && !large
            && self.params.interior == Some(InteriorBound::RadiusGuarded)
            && ratio > 1.0;
        if skinny || large || soft {
            Some(BadTri {
                tri: t,
                v: self.mesh.tri[t],
                ratio,
                too_large_only: !skinny && !soft,
                soft,
                shortest: s.shortest,
            })
        } else {
            None
        }
    }

    /// Does triangle `t` have a corner below 60° between two subsegments, i.e. an input angle
    /// between two segments? Such a triangle cannot be improved by splitting it (§6.2).
    pub(crate) fn bears_small_input_angle(&self, t: TriId) -> bool {
        let m = &self.mesh;
        let pts = m.tri_points(t);
        (0..3u32).any(|k| {
            let (e_out, e_in) = (t.edge(k), t.edge((k + 2) % 3));
            if !(m.is_subsegment(e_out) && m.is_subsegment(e_in)) {
                return false;
            }
            let k = k as usize;
            let ang = angles_deg(pts[k], pts[(k + 1) % 3], pts[(k + 2) % 3])[0];
            ang < 60.0
        })
    }

    /// Does triangle `t` have a vertex in the interior of a segment (§7.2)?
    pub(super) fn touches_segment_interior(&self, t: TriId) -> bool {
        self.mesh.tri[t]
            .iter()
            .any(|&v| self.info[v].kind == VertexKind::Segment)
    }

    /// The circumradius over the opposite edge, largest over the corners that are not input
    /// angles (not between two subsegments): `R/|opp| > B` iff that corner's angle is below θ.
    pub fn non_input_ratio(&self, t: TriId, s: &crate::geometry::TriShape) -> f64 {
        let m = &self.mesh;
        // Most triangles have no corner between two subsegments: their ratio is the shape's.
        let input_corner =
            (0..3u32).any(|k| m.is_subsegment(t.edge(k)) && m.is_subsegment(t.edge((k + 2) % 3)));
        if !input_corner {
            return s.ratio;
        }
        let [a, b, c] = m.tri_points(t);
        let l = crate::geometry::edge_lengths2(a, b, c);
        let r = s.ratio * s.shortest;
        let mut worst: f64 = 0.0;
        for k in 0..3u32 {
            let (e_out, e_in) = (t.edge(k), t.edge((k + 2) % 3));
            if m.is_subsegment(e_out) && m.is_subsegment(e_in) {
                continue;
            }
            let opp = l[((k + 1) % 3) as usize].sqrt();
            worst = worst.max(if opp > 0.0 { r / opp } else { f64::INFINITY });
        }
        if s.ratio.is_infinite() {
            return f64::INFINITY;
        }
        worst
    }

    /// Is triangle `t` larger than its area bound (δ(t) of Fig. A.1)?
    pub(super) fn is_too_large(&self, t: TriId) -> bool {
        let [a, b, c] = self.mesh.tri_points(t);
        let area = crate::geometry::signed_area(a, b, c);
        self.area_limit(t).is_some_and(|m| area > m) || self.exceeds_size(t)
    }

    /// Has triangle `t` an edge longer than the size field at the edge's midpoint?
    pub(super) fn exceeds_size(&self, t: TriId) -> bool {
        let Some(f) = &self.size_field else {
            return false;
        };
        let p = self.mesh.tri_points(t);
        (0..3).any(|k| {
            let (a, b) = (p[k], p[(k + 1) % 3]);
            let h = f.at((a.x + b.x) / 2.0, (a.y + b.y) / 2.0);
            a.dist2(b) > h * h
        })
    }

    /// The area bound of triangle `t`: the smallest of the global one, its region's and,
    /// when refining a previous mesh, that of the old triangle holding its centroid.
    pub(super) fn area_limit(&self, t: TriId) -> Option<f64> {
        let mut limit = self.params.max_area;
        let mut tighten = |r: f64| limit = Some(limit.map_or(r, |g: f64| g.min(r)));
        let reg = self.mesh.region[t];
        if reg != 0 {
            if let Some(Some(r)) = self.region_area.get(reg as usize - 1) {
                tighten(*r);
            }
        }
        if let Some(f) = &self.area_field {
            let [a, b, c] = self.mesh.tri_points(t);
            if let Some(r) = f.at(Point::new((a.x + b.x + c.x) / 3.0, (a.y + b.y + c.y) / 3.0)) {
                tighten(r);
            }
        }
        limit
    }

    /// Miller, Pav and Walkington's rule as Triangle 1.6 applies it (beyond the paper): the
    /// shortest edge of triangle `t` joins two segment vertices on different segments that
    /// meet at a vertex, at equal distances from it (within 0.1%): the edge subtends a small
    /// input angle with both ends on one concentric shell, and splitting the triangle would
    /// only start a cascade toward the apex. Such a skinny triangle is not split.
    ///
    /// Triangle's test (`testtriangle`) compares the ends of the two segments as its
    /// traversal orients them (`segorg`/`segdest` of a subsegment follow the triangle edge it
    /// was reached from, not the input's order: `insertsubseg` bonds it reversed), so for any
    /// two segments that share an end on either side of the shortest edge, one of its two
    /// tests (`dest1 == org2`, `org1 == dest2`) finds that end: the rule is geometric, and so
    /// is this one. (An earlier reading took the input's orientation, which left spokes that
    /// all start at one vertex unexempted: `fan_uneven_24` meshed to 4-6x Triangle's size.)
    ///
    /// The new vertex's segment is recorded before its fan is assessed (see
    /// `Refiner::commit_vertex`): without it, the triangles made by a split on a shell were
    /// judged before their vertex had a segment, and the cascade toward the apex that this
    /// rule exists to stop went on to the precision floor.
    pub(super) fn on_one_shell(&self, t: TriId, s: &crate::geometry::TriShape) -> bool {
        let k = s.shortest_edge;
        let v = self.mesh.tri[t];
        let (p, q) = (v[k], v[(k + 1) % 3]);
        let (ip, iq) = (&self.info[p], &self.info[q]);
        if ip.kind != VertexKind::Segment || iq.kind != VertexKind::Segment || ip.seg == iq.seg {
            return false;
        }
        let (Some(sp), Some(sq)) = (
            self.segments.get(ip.seg as usize),
            self.segments.get(iq.seg as usize),
        ) else {
            return false;
        };
        let j = if sp.a == sq.a || sp.a == sq.b {
            sp.a
        } else if sp.b == sq.a || sp.b == sq.b {
            sp.b
        } else {
            return false;
        };
        let pj = self.mesh.pt(j);
        let (pp, pq) = (self.mesh.pt(p), self.mesh.pt(q));
        let (d1, d2) = (pp.dist2(pj), pq.dist2(pj));
        let on_one = d1 < 1.001 * d2 && d1 > 0.999 * d2;
        // With wide apices (beyond the paper), an apex wider than a bound above Table 1's by
        // a fifth is no reason to leave the triangle: one meeting the bound fits there. (A
        // fifth, measured: at 1.0 the 45° wedge at 33° is clean but cgal_butterfly doubles
        // its 38 triangles; at 1.2 both are right; at 1.5 the wedge keeps one at 29.5°.)
        if on_one && self.wide_apex_exempt() {
            let apex = crate::geometry::angles_deg(pj, pp, pq)[0];
            return apex < 1.2 * self.params.min_angle;
        }
        on_one
    }
}
