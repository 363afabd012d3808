//! The mesh's own checks: local Delaunayhood of an edge and the invariants of
//! [`Mesh::check_topology`] (split from `mesh.rs`, which holds the structure and its queries).

use super::*;

impl Mesh {
    /// Is the edge `e` locally constrained Delaunay? Subsegments and boundary edges always are.
    pub fn is_locally_delaunay(&self, e: EdgeId) -> bool {
        let t = self.twin[e];
        if t == EdgeId::NONE || self.is_subsegment(e) {
            return true;
        }
        let (a, b, c) = (self.org(e), self.dest(e), self.apex(e));
        let d = self.apex(t);
        incircle(self.pt(a), self.pt(b), self.pt(c), self.pt(d)) <= 0.0
    }

    /// Checks the mesh's own invariants: valid indices, positive orientation (exact), twins
    /// that agree in both directions with the same subsegment flag, a subsegment on every
    /// boundary edge (the domain is segment-bounded), no repeated directed edge, valid
    /// `vert_edge`, and — if `delaunay` — every non-subsegment edge locally Delaunay, which
    /// makes the whole mesh constrained Delaunay.
    pub fn check_topology(&self, delaunay: bool) -> Result<(), String> {
        let nv = VertexId::from_index(self.points.len());
        let mut live = 0;
        let mut directed: Vec<(VertexId, VertexId)> = Vec::with_capacity(self.tri.len() * 3);
        for t in self.triangles() {
            live += 1;
            let v = self.tri[t];
            if v.iter().any(|&x| x >= nv) {
                return Err(format!("triangle {t} has an invalid vertex {v:?}"));
            }
            if v[0] == v[1] || v[1] == v[2] || v[0] == v[2] {
                return Err(format!("triangle {t} repeats a vertex {v:?}"));
            }
            let [a, b, c] = self.tri_points(t);
            if orient2d(a, b, c) <= 0.0 {
                return Err(format!(
                    "triangle {t} ({} {} {}) is not counterclockwise",
                    v[0], v[1], v[2]
                ));
            }
            for e in Self::half_edges(t) {
                directed.push((self.org(e), self.dest(e)));
                let tw = self.twin[e];
                if tw == EdgeId::NONE {
                    if !self.is_subsegment(e) {
                        return Err(format!(
                            "edge {}-{} of triangle {t} is on the boundary but is not a subsegment",
                            self.org(e),
                            self.dest(e)
                        ));
                    }
                    continue;
                }
                if !self.is_alive(tw.tri()) {
                    return Err(format!("edge {e} of triangle {t} has a dead twin {tw}"));
                }
                if self.twin[tw] != e {
                    return Err(format!("twin of edge {e} does not point back"));
                }
                if self.org(tw) != self.dest(e) || self.dest(tw) != self.org(e) {
                    return Err(format!(
                        "edge {}-{} and its twin {}-{} disagree",
                        self.org(e),
                        self.dest(e),
                        self.org(tw),
                        self.dest(tw)
                    ));
                }
                if self.seg[e.index()] != self.seg[tw] {
                    return Err(format!(
                        "edge {}-{}: the two halves disagree on the subsegment flag",
                        self.org(e),
                        self.dest(e)
                    ));
                }
                if delaunay && !self.is_locally_delaunay(e) {
                    return Err(format!(
                        "edge {}-{} is not locally Delaunay (vertex {} is inside the circumcircle of {} {} {})",
                        self.org(e),
                        self.dest(e),
                        self.apex(tw),
                        self.org(e),
                        self.dest(e),
                        self.apex(e)
                    ));
                }
            }
        }
        if live != self.live {
            return Err(format!(
                "live triangle count {} differs from the bookkeeping {}",
                live, self.live
            ));
        }
        directed.sort_unstable();
        for w in directed.windows(2) {
            if w[0] == w[1] {
                return Err(format!(
                    "directed edge {}-{} appears in two triangles (overlap)",
                    w[0].0, w[0].1
                ));
            }
        }
        for (v, &e) in self.vert_edge.iter().enumerate() {
            if e != EdgeId::NONE
                && (!self.is_alive(e.tri()) || self.org(e) != VertexId::from_index(v))
            {
                return Err(format!(
                    "vertex {v} points at a half-edge {e} it does not start"
                ));
            }
        }
        Ok(())
    }
}
