//! Splitting a bad triangle (Fig. A.1, Lines 11–25): locate its circumcenter (or
//! off-center), insert it unless it encroaches upon a subsegment, else reject it and queue
//! the subsegments it encroaches upon, subject to SPLITPERMITTED (§6.3) and the §7.2 guard.

use super::*;

impl Refiner {
    /// Lines 11–25 for the bad triangle `bad`.
    pub(super) fn split_triangle(&mut self, bad: BadTri) -> Event {
        let t = bad.tri;
        let [a, b, c] = self.mesh.tri_points(t);
        let shape = tri_shape(a, b, c);
        let Some((cc, offcenter)) = self.insertion_point(t) else {
            self.unsplittable += 1;
            return Event::Unsplittable {
                what: Unsplittable::Triangle(bad.v),
                why: "it is degenerate".into(),
            };
        };
        if shape.shortest < self.floor {
            self.unsplittable += 1;
            return Event::Unsplittable {
                what: Unsplittable::Triangle(bad.v),
                why: "its shortest edge is at the limit of double precision".into(),
            };
        }
        if !self.budget_left() {
            self.tri_queue.push(bad);
            return self.finish(Stop::SteinerBudget);
        }
        // Parent: the most recently inserted endpoint of the shortest edge (§3.3).
        let k = shape.shortest_edge;
        let (u, w) = (bad.v[k], bad.v[(k + 1) % 3]);
        let g = u.max(w);
        let parent = Some(Parent::Vertex(g));
        let circumradius = shape.ratio * shape.shortest;
        // Line 14: locate c by walking from the centroid (Appendix A); a subsegment in the
        // way is encroached (for Chew's rule, the one nearest the triangle, §4.1).
        let centroid = Point::new((a.x + b.x + c.x) / 3.0, (a.y + b.y + c.y) / 3.0);
        let mut encroached: Vec<EdgeId> = Vec::new();
        let mut repaired = false;
        match self.mesh.walk(t, centroid, cc) {
            Walk::Blocked(e) => encroached.push(e),
            Walk::Lost => {
                self.unsplittable += 1;
                return Event::Unsplittable {
                    what: Unsplittable::Triangle(bad.v),
                    why: "its circumcenter could not be located (precision)".into(),
                };
            }
            Walk::Found(t0) => {
                let mut cav = std::mem::take(&mut self.cavity);
                let ok = self
                    .mesh
                    .valid_cavity(&mut self.scratch, &[t0], cc, None, &mut cav);
                self.cavity = cav;
                repaired = ok == Ok(true);
                if ok.is_err() {
                    // The point coincides with a vertex or lies on an edge to double
                    // precision: it encroaches if that edge is a subsegment.
                    let on_sub = self.cavity.boundary.iter().copied().find(|&e| {
                        self.mesh.is_subsegment(e)
                            && orient2d(
                                self.mesh.pt(self.mesh.org(e)),
                                self.mesh.pt(self.mesh.dest(e)),
                                cc,
                            ) <= 0.0
                    });
                    match on_sub {
                        Some(e) => encroached.push(e),
                        None => {
                            self.unsplittable += 1;
                            return Event::Unsplittable {
                                what: Unsplittable::Triangle(bad.v),
                                why: "its circumcenter cannot be inserted (precision)".into(),
                            };
                        }
                    }
                } else {
                    for &e in &self.cavity.boundary {
                        if self.mesh.is_subsegment(e)
                            && self.encroaches(
                                self.mesh.pt(self.mesh.org(e)),
                                self.mesh.pt(self.mesh.dest(e)),
                                cc,
                            )
                        {
                            encroached.push(e);
                        }
                    }
                }
            }
        }
        if encroached.is_empty() {
            // Lines 16–17.
            let cavity = self.record_cavity();
            let radius = self.cavity_radius(cc);
            let v = self.mesh.add_vertex(cc);
            self.commit_vertex(v, (VertexKind::Free, NONE), parent, radius, repaired);
            return Event::InsertCircumcenter {
                tri: bad.v,
                at: cc,
                vertex: v,
                ratio: bad.ratio,
                too_large_only: bad.too_large_only,
                radius,
                cavity,
                offcenter,
            };
        }
        // Lines 18–25: reject c; queue what it encroaches (if permitted); put t back.
        let rid = self.rejected.len() as u32;
        self.rejected.push(RejectedVertex {
            at: cc,
            parent,
            radius: circumradius,
            step: self.steps + 1,
            tri: bad.v,
        });
        // Line 19: d for SPLITPERMITTED.
        let d = match self.params.terminator.map(|o| o.radius) {
            Some(RadiusRule::ShortestEdge) => shape.shortest,
            _ => self.info[g].radius,
        };
        let mut subs: Vec<SubsegRef> = Vec::new();
        let mut declined: Vec<DeclinedSplit> = Vec::new();
        let mut queued = 0;
        for &e in &encroached {
            let s = self.subseg_ref(e);
            if subs.iter().any(|x| sorted(x.ends) == sorted(s.ends)) {
                continue;
            }
            subs.push(s);
            if self.is_banned(e) {
                // Triangle's -Y/-YY: the circumcenter is rejected, the subsegment stays whole.
                declined.push(DeclinedSplit {
                    subsegment: s,
                    why: DeclineWhy::NoSteiner {
                        ban: self.params.no_steiner,
                    },
                });
                continue;
            }
            if !self.splittable(&s) {
                continue; // declined for precision: do not put t back for it
            }
            // §7.2, second strategy: every triangle whose ratio exceeds 1 is tried, and a
            // subsegment it encroaches upon is split only if the new vertex's insertion radius
            // is at least the triangle's shortest edge. That radius is what the split really
            // gives: the distance from the split point (a midpoint, a shell point or a
            // range-restricted piece) to the nearer end.
            // A triangle that is too large is split whatever the guard says (Line 21: δ(t)).
            let too_large = bad.too_large_only || self.is_too_large(t);
            if self.params.interior == Some(InteriorBound::RadiusGuarded)
                && bad.ratio > 1.0
                && !too_large
            {
                let (x, y) = (self.mesh.pt(s.ends[0]), self.mesh.pt(s.ends[1]));
                let (p, _) = self.split_point(&s);
                let radius = p.dist(x).min(p.dist(y));
                if radius < shape.shortest {
                    declined.push(DeclinedSplit {
                        subsegment: s,
                        why: DeclineWhy::InteriorRadius {
                            radius,
                            shortest: shape.shortest,
                        },
                    });
                    continue;
                }
            }
            // Lines 20–22.
            if let Some(opts) = self.params.terminator {
                let large = bad.too_large_only || self.is_too_large(t);
                if let Err(why) = self.split_permitted(&s, d, large, rid, &opts) {
                    declined.push(DeclinedSplit { subsegment: s, why });
                    continue;
                }
            }
            self.seg_queue.push_back(SegEntry {
                ends: s.ends,
                by: Some(Parent::Rejected(rid)),
                sides: None,
            });
            queued += 1;
        }
        self.declined_splits += declined.len();
        if queued > 0 {
            self.tri_queue.push(bad); // Line 24
        } else if !declined.is_empty() {
            // Appendix A: a triangle whose splits were all declined is not tried again.
            return Event::DeclineSplit {
                tri: bad.v,
                at: cc,
                rejected: rid,
                ratio: bad.ratio,
                declined,
            };
        } else {
            self.unsplittable += 1;
        }
        Event::RejectCircumcenter {
            tri: bad.v,
            at: cc,
            rejected: rid,
            ratio: bad.ratio,
            encroached: subs,
            declined,
        }
    }
}
