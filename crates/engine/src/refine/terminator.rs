//! The Terminator's SPLITPERMITTED (§6.3; Fig. A.2, Lines 27–35, which write C, D, E and A;
//! B is Fig. A.1's Line 21, F §6.3's text): subsegment clusters at an apex and conditions A–F.

use super::*;

impl Refiner {
    /// The subsegment clusters (§6.3) of subsegment `s` at its two ends.
    pub fn clusters_of(&self, s: &SubsegRef) -> [Option<Cluster>; 2] {
        let [x, y] = s.ends;
        [
            cluster_at(&self.mesh, x, y).filter(|c| c.is_cluster()),
            cluster_at(&self.mesh, y, x).filter(|c| c.is_cluster()),
        ]
    }

    /// SPLITPERMITTED (Fig. A.2, Lines 27–35, with the conditions A–F of §6.3) for subsegment
    /// `s`, encroached upon by rejected circumcenter `rid` of a triangle that is too large
    /// (`large`, condition B) or not. `Ok` if the split may go ahead; otherwise the failed
    /// conditions.
    pub(super) fn split_permitted(
        &self,
        s: &SubsegRef,
        d: f64,
        large: bool,
        rid: u32,
        o: &TerminatorOptions,
    ) -> Result<(), DeclineWhy> {
        let [cx, cy] = self.clusters_of(s);
        let len = self.mesh.pt(s.ends[0]).dist(self.mesh.pt(s.ends[1]));
        let two = cx.is_some() && cy.is_some();
        let cluster = match (cx, cy) {
            (None, None) => return Ok(()), // Line 27: no cluster
            (Some(c), None) | (None, Some(c)) => c,
            // Two clusters: judge by the one with the smaller angle (if D is off).
            (Some(a), Some(b)) => {
                if a.min_angle <= b.min_angle {
                    a
                } else {
                    b
                }
            }
        };
        // Beyond the paper (`Params::wide_apices`): above the bound Table 1 proves at 60° for
        // the encroachment rule, no split is declined at an apex at least as wide as the bound.
        if self.wide_apex_exempt() && cluster.min_angle >= self.params.min_angle {
            return Ok(());
        }
        let tol = 1e-3;
        // C: the length is not a power of two (within a tolerance).
        let c_holds = !is_power_of_two(len, tol);
        // E: the cluster has a shorter subsegment.
        let e_holds = cluster.shortest < len * (1.0 - tol);
        // A: r_min = |s| sin(φ_min / 2) ≥ d (Lines 32–34).
        let r_min = len * (cluster.min_angle.to_radians() / 2.0).sin();
        let a_holds = r_min >= d;
        // F: no ancestor of the new vertex lies in the relative interior of s's segment.
        let f_holds = o.f && !self.has_ancestor_on_segment(Parent::Rejected(rid), s.seg);
        let checks = [
            (o.a, a_holds, 'A'),
            (o.b, large, 'B'),
            (o.c, c_holds, 'C'),
            (o.d, two, 'D'),
            (o.e, e_holds, 'E'),
            (o.f, f_holds, 'F'),
        ];
        if checks.iter().any(|&(on, holds, _)| on && holds) {
            return Ok(());
        }
        let failed: String = checks.iter().filter(|c| c.0).map(|c| c.2).collect();
        Err(DeclineWhy::Terminator {
            failed,
            r_min,
            d,
            apex: cluster.apex,
            cluster_angle: cluster.min_angle,
        })
    }

    /// Does the ancestry of `p` (§3.3: parents back to an input vertex) contain a segment
    /// vertex in the interior of segment `seg` (condition F, §6.3)?
    pub(super) fn has_ancestor_on_segment(&self, p: Parent, seg: u32) -> bool {
        let mut cur = Some(p);
        // Parents are always older, so the chain ends; the bound is a guard only.
        for _ in 0..self.info.len() + self.rejected.len() + 1 {
            let next = match cur {
                None => return false,
                Some(Parent::Rejected(r)) => self.rejected.get(r as usize).and_then(|x| x.parent),
                Some(Parent::Vertex(v)) => {
                    let i = &self.info[v];
                    if i.kind == VertexKind::Segment && i.seg == seg {
                        return true;
                    }
                    i.parent
                }
            };
            cur = next;
        }
        false
    }
}

impl Refiner {
    /// Are wide apices exempt from declines and from Miller, Pav and Walkington's rule
    /// ([`Params::wide_apices`], and a bound above the one Table 1 proves at 60°)?
    pub(super) fn wide_apex_exempt(&self) -> bool {
        self.params.wide_apices && self.params.min_angle > proven_bound(self.params.encroachment)
    }
}

/// The largest angle bound Table 1 proves for inputs with no angle below 60° (§3.3, §6.4):
/// 20.7° with diametral circles, 25.7° with lenses (the angle-bound lens is the §6.4 lens at
/// 30° and narrower below it).
fn proven_bound(e: Encroachment) -> f64 {
    match e {
        Encroachment::DiametralCircle | Encroachment::OpenCircle => 20.7,
        _ => 25.7,
    }
}
