//! The invariant checker: conformity, orientation and the constrained Delaunay property
//! (through [`crate::mesh::Mesh::check_topology`]), every segment a chain of subsegments, the
//! domain's area, and the quality guarantees of a completed run (§3.1).

use super::*;

impl Refiner {
    /// The full invariant check: the mesh's own (conformity, orientation, constrained
    /// Delaunay), every segment the union of its subsegments, and the domain's area.
    pub fn check(&self) -> Result<(), String> {
        self.mesh.check_topology(true)?;
        self.check_segments()?;
        let area = self.mesh.area();
        let expected = self.domain_area - self.lopped_pending;
        // Split points are rounded to doubles, up to an ulp of the coordinates off their
        // segment's line; each such point moves the area by about that times its subsegments'
        // length. At coordinates near 1e9 that is far above a relative 1e-9 of a unit domain.
        let mag = self
            .mesh
            .points
            .iter()
            .fold(0.0f64, |m, p| m.max(p.x.abs()).max(p.y.abs()));
        let mut seg_len = 0.0;
        for t in self.mesh.triangles() {
            for k in 0..3 {
                let e = t.edge(k);
                let tw = self.mesh.twin[e];
                if self.mesh.is_subsegment(e) && (tw == EdgeId::NONE || e < tw) {
                    seg_len += self
                        .mesh
                        .pt(self.mesh.org(e))
                        .dist(self.mesh.pt(self.mesh.dest(e)));
                }
            }
        }
        let tol = 1e-9 * self.domain_area.abs() + 64.0 * f64::EPSILON * mag * seg_len + 1e-300;
        if (area - expected).abs() > tol {
            return Err(format!(
                "the mesh covers an area of {area}, the domain {expected}"
            ));
        }
        for (v, &e) in self.mesh.vert_edge.iter().enumerate() {
            if e != EdgeId::NONE && self.info[v].deleted.is_some() {
                return Err(format!("vertex {v} was deleted but is still in the mesh"));
            }
        }
        Ok(())
    }

    /// Every segment is a chain of subsegments from one end to the other, and every
    /// subsegment belongs to the chain of its segment.
    pub(super) fn check_segments(&self) -> Result<(), String> {
        let mut count = vec![0usize; self.segments.len()];
        for t in self.mesh.triangles() {
            for k in 0..3 {
                let e = t.edge(k);
                let s = self.mesh.seg[e];
                if s != NONE {
                    let tw = self.mesh.twin[e];
                    if tw == EdgeId::NONE || e < tw {
                        count[s as usize] += 1;
                    }
                }
            }
        }
        for (i, s) in self.segments.iter().enumerate() {
            if self.mesh.vert_edge[s.a] == EdgeId::NONE {
                if count[i] == 0 {
                    continue; // a segment outside the domain (in a hole)
                }
                return Err(format!(
                    "segment {i} has subsegments but its end {} is gone",
                    s.a
                ));
            }
            let mut prev = NONE;
            let mut u = s.a;
            let mut n = 0;
            while u != s.b {
                let mut nextv = NONE;
                self.mesh.for_each_out_edge(u, |e| {
                    for (h, w) in [
                        (e, self.mesh.dest(e)),
                        (crate::mesh::prev(e), self.mesh.org(crate::mesh::prev(e))),
                    ] {
                        if self.mesh.seg[h] == i as u32 && w != VertexId(prev) {
                            nextv = w.0;
                            return false;
                        }
                    }
                    true
                });
                if nextv == NONE {
                    if count[i] == 0 {
                        break; // outside the domain entirely
                    }
                    return Err(format!(
                        "segment {i} ({}-{}) is broken at vertex {u}",
                        s.a, s.b
                    ));
                }
                n += 1;
                if n > count[i] {
                    return Err(format!(
                        "segment {i} ({}-{}) does not reach its end",
                        s.a, s.b
                    ));
                }
                prev = u.0;
                u = VertexId(nextv);
            }
            if n != count[i] {
                return Err(format!(
                    "segment {i} has {} subsegments but its chain has {n}",
                    count[i]
                ));
            }
        }
        Ok(())
    }

    /// Checks the guarantees of a completed run (§3.1): no triangle worse than the bound and,
    /// with diametral circles, no encroached subsegment, so the mesh is Delaunay.
    pub fn check_quality(&self) -> Result<(), String> {
        for t in self.mesh.triangles() {
            if let Some(b) = self.assess(t).filter(|b| !b.soft) {
                return Err(format!(
                    "triangle {:?} is still bad (ratio {:.4}, bound {:.4}, too large only: {})",
                    b.v, b.ratio, self.ratio_bound, b.too_large_only
                ));
            }
        }
        if let Some(s) = self.encroached_subsegments().first() {
            return Err(format!("subsegment {:?} is still encroached", s.ends));
        }
        Ok(())
    }
}
