//! Subsegment clusters (§6.3, Fig. 29): the subsegments incident to one apex that are
//! separated from a given subsegment, or from another member, by 60° or less *inside the
//! triangulation domain*. Angles through the exterior (a hole, a concavity, outside the
//! boundary) do not join subsegments into a cluster (§6.3: "exterior small angles are
//! ignored").
//!
//! The cluster is found by rotating around the apex through the triangles of its star, in
//! both directions from the subsegment, summing the triangles' angles at the apex: a walk
//! never crosses the boundary of the domain, so an angle through the exterior is never seen.

use crate::mesh::{next, prev, EdgeId, Mesh, VertexId};

/// Two subsegments separated by at most this angle (degrees) belong to one cluster. A tiny
/// tolerance keeps exactly-60° configurations (an equilateral fan) inside.
pub const CLUSTER_ANGLE: f64 = 60.0 + 1e-9;

/// The subsegment cluster of a subsegment at one of its ends.
#[derive(Clone, Debug, PartialEq)]
pub struct Cluster {
    pub apex: VertexId,
    /// The far ends of the member subsegments (the subsegment itself included), in
    /// counterclockwise order around the apex.
    pub members: Vec<VertexId>,
    /// The smallest angle (degrees) separating two consecutive members: φ_min of Line 32.
    pub min_angle: f64,
    /// The shortest member's length.
    pub shortest: f64,
}

impl Cluster {
    /// A cluster in the sense of §6.3 has at least two members.
    pub fn is_cluster(&self) -> bool {
        self.members.len() >= 2
    }
}

/// The angle at the origin of `e` in its triangle, in degrees.
fn corner_angle(m: &Mesh, e: EdgeId) -> f64 {
    let a = m.pt(m.org(e));
    let b = m.pt(m.dest(e));
    let c = m.pt(m.org(prev(e)));
    let u = b.sub(a);
    let v = c.sub(a);
    (u.x * v.y - u.y * v.x).abs().atan2(u.dot(v)).to_degrees()
}

/// The cluster of the subsegment `apex`–`other` at `apex`, or `None` if that is not an edge.
pub fn cluster_at(m: &Mesh, apex: VertexId, other: VertexId) -> Option<Cluster> {
    let e = m.find_undirected(apex, other)?;
    let (out_e, in_e) = if m.org(e) == apex {
        (Some(e), opt(m.twin[e]))
    } else {
        (opt(m.twin[e]), Some(e))
    };
    let len = |w: VertexId| m.pt(apex).dist(m.pt(w));
    let mut ccw: Vec<(VertexId, f64)> = Vec::new(); // (member, gap before it)
    let mut cw: Vec<(VertexId, f64)> = Vec::new();
    let limit = 4 * m.num_slots() + 8;
    let mut closed = false;
    // Counterclockwise: corner with out-edge h (apex -> dest); its in-edge prev(h).
    if let Some(mut h) = out_e {
        let mut sweep = 0.0;
        for _ in 0..limit {
            sweep += corner_angle(m, h);
            let p = prev(h);
            if m.is_subsegment(p) {
                let w = m.org(p);
                if w == other {
                    // All the way round. If the closing gap (from the last member back to the
                    // subsegment itself) is small too, the whole star is one cluster and that
                    // gap is one of its angles (φ_min must count it, §6.3); otherwise the
                    // clockwise walk stops at the same gap.
                    if sweep <= CLUSTER_ANGLE {
                        closed = true;
                        ccw.push((w, sweep));
                    }
                    break;
                }
                if sweep > CLUSTER_ANGLE {
                    break;
                }
                ccw.push((w, sweep));
                sweep = 0.0;
            }
            let tw = m.twin[p];
            if tw == EdgeId::NONE {
                break;
            }
            h = tw;
        }
    }
    // Clockwise: corner whose in-edge is g (dest == apex); its out-edge next(g).
    if let (Some(mut g), false) = (in_e, closed) {
        let mut sweep = 0.0;
        for _ in 0..limit {
            let o = next(g);
            sweep += corner_angle(m, o);
            if m.is_subsegment(o) {
                let w = m.dest(o);
                if w == other || ccw.iter().any(|c| c.0 == w) {
                    break;
                }
                if sweep > CLUSTER_ANGLE {
                    break;
                }
                cw.push((w, sweep));
                sweep = 0.0;
            }
            let tw = m.twin[o];
            if tw == EdgeId::NONE {
                break;
            }
            g = tw;
        }
    }
    let mut members: Vec<VertexId> = cw.iter().rev().map(|c| c.0).collect();
    members.push(other);
    members.extend(ccw.iter().map(|c| c.0).filter(|&w| w != other));
    let min_angle = cw
        .iter()
        .chain(ccw.iter())
        .map(|c| c.1)
        .fold(f64::INFINITY, f64::min);
    let shortest = members
        .iter()
        .map(|&w| len(w))
        .fold(f64::INFINITY, f64::min);
    Some(Cluster {
        apex,
        members,
        min_angle,
        shortest,
    })
}

/// The smallest angle between two consecutive subsegments at a vertex, measured through the
/// domain (an input angle in the sense of Table 1; exterior angles do not count), capped at
/// 180°. On the initial CDT this is the input's φ.
pub fn smallest_domain_angle(m: &Mesh) -> f64 {
    let mut best = 180.0f64;
    for t in m.triangles() {
        for k in 0..3 {
            let h = t.edge(k);
            if !m.is_subsegment(h) {
                continue;
            }
            // Sweep counterclockwise around org(h) from the subsegment h to the next one.
            let mut sweep = 0.0;
            let mut c = h;
            for _ in 0..m.num_slots() + 1 {
                sweep += corner_angle(m, c);
                if sweep >= best {
                    break;
                }
                let p = prev(c);
                if m.is_subsegment(p) {
                    best = best.min(sweep);
                    break;
                }
                let tw = m.twin[p];
                if tw == EdgeId::NONE {
                    break;
                }
                c = tw;
            }
        }
    }
    best
}

fn opt(e: EdgeId) -> Option<EdgeId> {
    (e != EdgeId::NONE).then_some(e)
}

/// Is `len` a power of two to within a relative `tol` (Line 27: "within some tolerance")?
pub fn is_power_of_two(len: f64, tol: f64) -> bool {
    if !(len.is_finite() && len > 0.0) {
        return false;
    }
    let p = 2f64.powi(len.log2().round() as i32);
    (len / p - 1.0).abs() <= tol
}

#[cfg(test)]
mod test {
    use super::*;
    use crate::build::{build, BuildOptions};
    use crate::geometry::Point;
    use crate::pslg::Pslg;

    /// A fan of segments from the origin at the given angles (degrees), closed by a polygon
    /// far away so the fan lies inside the domain.
    fn fan(angles: &[f64]) -> (Mesh, VertexId, Vec<VertexId>) {
        let mut p = Pslg::default();
        p.vertices.push(Point::new(0.0, 0.0));
        for &a in angles {
            let r = a.to_radians();
            p.vertices.push(Point::new(r.cos(), r.sin()));
            let i = p.vertices.len() - 1;
            p.segments.push([0, i]);
        }
        let n0 = p.vertices.len();
        p.add_polygon(&[
            Point::new(-4.0, -4.0),
            Point::new(4.0, -4.0),
            Point::new(4.0, 4.0),
            Point::new(-4.0, 4.0),
        ]);
        let _ = n0;
        let im = build(&p, &BuildOptions::default()).expect("valid");
        let apex = im.input_map[0];
        let ends = (1..=angles.len()).map(|i| im.input_map[i]).collect();
        (im.mesh, apex, ends)
    }

    #[test]
    fn clusters_join_across_sixty_degrees_or_less() {
        // 0°, 30°, 80° (gap 50), 170° (gap 90): {0, 30, 80} and {170}.
        let (m, a, e) = fan(&[0.0, 30.0, 80.0, 170.0]);
        let c = cluster_at(&m, a, e[0]).expect("edge");
        assert_eq!(c.members, vec![e[0], e[1], e[2]]);
        assert!((c.min_angle - 30.0).abs() < 1e-9, "{}", c.min_angle);
        let c3 = cluster_at(&m, a, e[3]).expect("edge");
        assert!(!c3.is_cluster(), "{:?}", c3.members);
        // From the middle member the same set, the same order.
        assert_eq!(cluster_at(&m, a, e[1]).expect("edge").members, c.members);
    }

    #[test]
    fn a_full_star_of_small_angles_is_one_cluster() {
        let angs: Vec<f64> = (0..8).map(|i| i as f64 * 45.0).collect();
        let (m, a, e) = fan(&angs);
        let c = cluster_at(&m, a, e[2]).expect("edge");
        assert_eq!(c.members.len(), 8);
        assert!((c.min_angle - 45.0).abs() < 1e-9);
    }

    #[test]
    fn exterior_angles_do_not_join() {
        // A wedge domain of 100° whose two sides are 260° apart through the exterior, and a
        // notch: polygon with a 20° exterior angle at the origin (interior 340°).
        let r = 20f64.to_radians();
        let p = Pslg::polygon(&[
            Point::new(0.0, 0.0),
            Point::new(1.0, 0.0),
            Point::new(1.0, 1.0),
            Point::new(-1.0, 1.0),
            Point::new(-1.0, -1.0),
            Point::new(1.0, -1.0),
            Point::new(r.cos(), -r.sin()),
        ]);
        let im = build(&p, &BuildOptions::default()).expect("valid");
        let m = im.mesh;
        let c = cluster_at(&m, im.input_map[0], im.input_map[1]).expect("edge");
        assert!(!c.is_cluster(), "{:?}", c.members);
    }

    #[test]
    fn powers_of_two() {
        assert!(is_power_of_two(0.25, 1e-9));
        assert!(is_power_of_two(1024.0 * (1.0 + 1e-12), 1e-9));
        assert!(!is_power_of_two(0.3, 1e-3));
        assert!(!is_power_of_two(0.0, 1e-3));
    }
}
