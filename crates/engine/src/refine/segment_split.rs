//! Splitting an encroached subsegment (Fig. A.2, Lines 36–49), preceded with lenses and
//! Chew's rule by the deletion of the free vertices in its diametral circle (Line 40).

use super::*;

impl Refiner {
    /// Lines 37–49 for the subsegment `e` at the head of `Q_s`. Returns `None` if the entry
    /// was consumed without an event.
    pub(super) fn split_subsegment(&mut self, e: EdgeId, entry: SegEntry) -> Option<Event> {
        let sub = self.subseg_ref(e);
        if !self.splittable(&sub) {
            self.seg_queue.pop_front();
            self.unsplittable += 1;
            self.declined.insert(sorted(sub.ends));
            return Some(Event::Unsplittable {
                what: Unsplittable::Subsegment(sub),
                why: "it is too short to split in double precision".into(),
            });
        }
        // Triangle 1.6 takes its "acute" test from the triangles beside the subsegment before
        // it deletes the free vertices in its diametral circle, and does not take it again
        // between deletions: a side whose triangle spanned no angle at either end has its
        // apices deleted while they are free and inside the circle, and the split uses shells
        // at an end where either triangle spanned the angle (after the deletions the new
        // triangles often reach the neighbouring segment: convex_random_hull_30 at q20 gave 17
        // triangles, Triangle 16). Taken once, at the head of the queue, and kept in the
        // entry (in its ends' order; `sides` here is in e's, sub.ends').
        let reversed = sub.ends != entry.ends;
        let sides = match entry.sides {
            Some(s) => flip_sides(s, reversed),
            None => {
                let s = self.side_spans(e);
                if let Some(front) = self.seg_queue.front_mut() {
                    front.sides = Some(flip_sides(s, reversed));
                }
                s
            }
        };
        let spans = (self.params.local_shells && self.params.uses_shells())
            .then(|| [sides[0][0] || sides[1][0], sides[0][1] || sides[1][1]]);
        // Line 40 (lenses, Chew): delete the free vertices in the diametral circle that are
        // visible from the split point, one per step (§4.1, §6.4).
        // The bound lens's deletions (Triangle's) do not depend on the split point, which
        // (with shells and clusters) costs more than the deletion: it is found only once
        // the subsegment is split.
        let mut split = None;
        if self.params.encroachment.deletes() {
            let doomed = if self.params.encroachment == Encroachment::BoundLens {
                self.free_apexes_to_delete(e, sides)
            } else {
                let (m, how) = self.split_point_for(&sub, &entry, spans);
                split = Some((m, how));
                self.free_vertices_to_delete(e, m)
            };
            if let Some(&w) = doomed.first() {
                let at = self.mesh.pt(w);
                let mut changed = std::mem::take(&mut self.new_tris);
                if self.mesh.delete_vertex(w, &mut changed) {
                    self.deleted += 1;
                    self.info[w].deleted = Some(self.steps + 1);
                    if self.params.encroachment == Encroachment::Chew {
                        self.deleted_for.push((sorted(sub.ends), w));
                    }
                    // Lines 41–43, and the subsegments the new triangles expose.
                    for &t in &changed {
                        if self.phase == Phase::Refining {
                            self.enqueue_if_bad(t);
                        }
                        for k in 0..3 {
                            let h = t.edge(k);
                            let ends = [self.mesh.org(h), self.mesh.dest(h)];
                            if self.mesh.is_subsegment(h) && sorted(ends) != sorted(sub.ends) {
                                self.check_subsegment(h);
                            }
                        }
                    }
                    self.new_tris = changed;
                    return Some(Event::DeleteVertex {
                        vertex: w,
                        at,
                        subsegment: sub,
                    });
                }
                self.new_tris = changed;
            }
        }
        if !self.budget_left() {
            return Some(self.finish(Stop::SteinerBudget));
        }
        let (m, how) = split.unwrap_or_else(|| self.split_point_for(&sub, &entry, spans));
        let tw = self.mesh.twin[e];
        let both = [e.tri(), tw.tri()];
        let seeds = if tw == EdgeId::NONE {
            &both[..1]
        } else {
            &both[..]
        };
        let mut cav = std::mem::take(&mut self.cavity);
        let ok = self
            .mesh
            .valid_cavity(&mut self.scratch, seeds, m, Some(e), &mut cav);
        self.cavity = cav;
        if ok.is_err() {
            self.seg_queue.pop_front();
            self.unsplittable += 1;
            self.declined.insert(sorted(sub.ends));
            return Some(Event::Unsplittable {
                what: Unsplittable::Subsegment(sub),
                why: "its split point cannot be inserted without inverting a triangle (precision)"
                    .into(),
            });
        }
        self.seg_queue.pop_front();
        let cavity = self.record_cavity();
        // The insertion radius is the shortest edge the new vertex gets (Fig. 10): the
        // nearest vertex of its cavity's boundary.
        let radius = self.cavity_radius(m);
        // The parent (§3.3): the encroaching vertex, or the rejected circumcenter; under
        // Chew's rule the vertex Lemma 5 names.
        let parent = match (self.params.encroachment, entry.by) {
            (Encroachment::Chew, Some(Parent::Rejected(rid))) => Some(self.chew_parent(e, m, rid)),
            (_, by) => by,
        };
        let key = sorted(sub.ends);
        self.deleted_for.retain(|(k, _)| *k != key);
        let v = self.mesh.add_vertex(m);
        let reason = match entry.by {
            Some(Parent::Vertex(p)) => SplitReason::EncroachedByVertex(p),
            Some(Parent::Rejected(r)) => SplitReason::EncroachedByRejected(r),
            None => SplitReason::TooLongForArea,
        };
        // The split point is rounded off its segment's line; when the triangles beside the
        // subsegment are extremely skinny that can leave a fan edge not locally Delaunay (a
        // convex quadrilateral, so a flip restores it). Always re-legalize after a split: it
        // costs a few exact incircle tests (found by the robustness tests).
        self.commit_vertex(v, (VertexKind::Segment, sub.seg), parent, radius, true);
        // Lines 46–49: the two halves may be encroached by their other apices.
        for end in sub.ends {
            if let Some(h) = self.mesh.find_undirected(end, v) {
                self.check_subsegment(h);
            }
        }
        Some(Event::SplitSubsegment {
            subsegment: sub,
            at: m,
            vertex: v,
            how,
            reason,
            radius,
            cavity,
        })
    }

    /// Where the subsegment of `entry` is split: at its midpoint (or §7.3's legal length with
    /// range-restricted splitting) when it is split only for being longer than the area bound
    /// allows ([`Params::presplit`]), else at [`Refiner::split_point_spanned`]. The presplit
    /// runs on the initial triangulation, whose large triangles often span the angle at a
    /// corner: there Triangle's rule for shells would cut the subsegment a third from the
    /// corner, and the longer piece, often still too long, is cut again
    /// (long_tiny_tip_90deg_1e-3 at `-pq30a0.03`: 507 triangles with shells there, Triangle
    /// 467). Clusters (below 60°), where shells matter, are not presplit.
    fn split_point_for(
        &self,
        sub: &SubsegRef,
        entry: &SegEntry,
        spans: Option<[bool; 2]>,
    ) -> (Point, SplitKind) {
        if entry.by.is_none() {
            if self.params.range_restricted {
                // As though no triangle spanned an angle at either end: no shells.
                return self.split_point_spanned(sub, Some([false, false]));
            }
            let (x, y) = (self.mesh.pt(sub.ends[0]), self.mesh.pt(sub.ends[1]));
            return (x.midpoint(y), SplitKind::Midpoint);
        }
        self.split_point_spanned(sub, spans)
    }
}

/// [`SegEntry::sides`] seen from the other direction (`reversed`): left and right swap, and
/// so do the ends.
fn flip_sides(s: [[bool; 2]; 2], reversed: bool) -> [[bool; 2]; 2] {
    if reversed {
        [[s[1][1], s[1][0]], [s[0][1], s[0][0]]]
    } else {
        s
    }
}
