//! Chew's second algorithm, Lemma 5: the parent of a midpoint inserted because a rejected
//! circumcenter c lies beyond a subsegment s is the closest input or segment vertex left
//! inside the diametral circle of s and visible from the new vertex, else a vertex u of the
//! skinny triangle inside the circle (one within |s|/2 of an end, the nearest; else the most
//! recent) — not c. The parents are recomputed here from the state before each split with
//! geometry of the test's own (visibility by segment crossings, distances), and the
//! debugger's flow graph must agree with the arrows and ratios those parents give.

use refinery_engine::VertexId;
mod common;

use refinery_engine::debug::{flow_graph, kind_index};
use refinery_engine::trace::{Parent, SplitReason};
use refinery_engine::{Encroachment, Event, Params, Point, Refiner, VertexKind};

fn orient(a: Point, b: Point, c: Point) -> f64 {
    (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x)
}

/// Does the open segment p–q cross subsegment a–b (properly)?
fn crosses(p: Point, q: Point, a: Point, b: Point) -> bool {
    let (d1, d2) = (orient(a, b, p), orient(a, b, q));
    let (d3, d4) = (orient(p, q, a), orient(p, q, b));
    d1 * d2 < 0.0 && d3 * d4 < 0.0
}

fn expected_parent(
    r: &Refiner,
    ends: [VertexId; 2],
    at: Point,
    rid: u32,
    deleted: &[VertexId],
) -> Parent {
    let m = r.mesh();
    let (x, y) = (m.pt(ends[0]), m.pt(ends[1]));
    let mid = Point::new((x.x + y.x) / 2.0, (x.y + y.y) / 2.0);
    let rv = x.dist(y) / 2.0;
    let subsegs: Vec<(Point, Point)> = m
        .subsegments()
        .map(|e| (m.pt(m.org(e)), m.pt(m.dest(e))))
        .collect();
    let visible = |p: Point| !subsegs.iter().any(|&(a, b)| crosses(at, p, a, b));
    let mut best: Option<(f64, VertexId)> = None;
    for v in m.live_vertices() {
        if ends.contains(&v) || r.vertex_info(v).kind == VertexKind::Free {
            continue;
        }
        let p = m.pt(v);
        if p.dist(mid) < rv && visible(p) {
            let d = p.dist(at);
            if best.is_none_or(|b| (d, v) < b) {
                best = Some((d, v));
            }
        }
    }
    if let Some((_, v)) = best {
        return Parent::Vertex(v);
    }
    // Back to just before the deletions (the proof of Lemma 5, Fig. 16): the skinny
    // triangle's corners and the vertices deleted for this split, on the triangle's side.
    let tri = r.rejected()[rid as usize].tri;
    let side = tri
        .iter()
        .map(|&u| orient(x, y, m.pt(u)))
        .find(|o| *o != 0.0)
        .unwrap_or(0.0);
    let mut inside: Vec<VertexId> = tri
        .iter()
        .copied()
        .chain(
            deleted
                .iter()
                .copied()
                .filter(|&w| orient(x, y, m.pt(w)) * side > 0.0),
        )
        .filter(|u| !ends.contains(u) && m.pt(*u).dist(mid) <= rv * (1.0 + 1e-12))
        .collect();
    inside.sort_unstable();
    inside.dedup();
    let end_dist = |u: VertexId| m.pt(u).dist(x).min(m.pt(u).dist(y));
    let near: Option<VertexId> = inside
        .iter()
        .copied()
        .filter(|&u| end_dist(u) <= rv)
        .min_by(|&u, &w| end_dist(u).total_cmp(&end_dist(w)).then(u.cmp(&w)));
    match near.or(inside.iter().copied().max()) {
        Some(u) => Parent::Vertex(u),
        None => Parent::Rejected(rid),
    }
}

#[test]
fn lemma5_parents_and_the_flow_graph() {
    let mut differ = 0;
    for (case, angle) in [
        ("nonconvex_L", 26.0),
        ("annulus_64", 25.0),
        ("star_random_20", 24.0),
    ] {
        let p = common::case(case);
        let params = Params {
            min_angle: angle,
            encroachment: Encroachment::Chew,
            max_steiner: Some(50_000),
            ..Params::default()
        };
        let mut r = Refiner::new(&p, params).expect("valid");
        // The free vertices deleted in front of each subsegment's split, from the trace.
        let mut deleted_for: Vec<([VertexId; 2], VertexId)> = Vec::new();
        let key = |e: [VertexId; 2]| [e[0].min(e[1]), e[0].max(e[1])];
        loop {
            let before = r.clone();
            match r.step() {
                Event::Finished(_) => break,
                Event::DeleteVertex {
                    vertex, subsegment, ..
                } => deleted_for.push((key(subsegment.ends), vertex)),
                Event::SplitSubsegment {
                    subsegment,
                    at,
                    vertex,
                    reason: SplitReason::EncroachedByRejected(rid),
                    ..
                } => {
                    let k = key(subsegment.ends);
                    let deleted: Vec<VertexId> = deleted_for
                        .iter()
                        .filter(|(e, _)| *e == k)
                        .map(|&(_, w)| w)
                        .collect();
                    deleted_for.retain(|(e, _)| *e != k);
                    let want = expected_parent(&before, subsegment.ends, at, rid, &deleted);
                    let got = r.vertex_info(vertex).parent;
                    assert_eq!(got, Some(want), "{case}: vertex {vertex}'s parent");
                    if matches!(want, Parent::Vertex(_)) {
                        differ += 1;
                    }
                }
                Event::SplitSubsegment { subsegment, .. } => {
                    let k = key(subsegment.ends);
                    deleted_for.retain(|(e, _)| *e != k);
                }
                _ => {}
            }
        }
        // The flow graph from the parents, recomputed.
        let mut ratios: [[Vec<f64>; 3]; 3] = Default::default();
        for info in r.vertex_infos() {
            let Some(par) = info.parent else { continue };
            let (pk, rp) = match par {
                Parent::Vertex(q) => (r.vertex_info(q).kind, r.vertex_info(q).radius),
                Parent::Rejected(q) => (VertexKind::Free, r.rejected()[q as usize].radius),
            };
            if rp > 0.0 && rp.is_finite() && info.radius.is_finite() {
                ratios[kind_index(pk)][kind_index(info.kind)].push(info.radius / rp);
            }
        }
        let g = flow_graph(&r);
        for (i, row) in ratios.iter_mut().enumerate() {
            for (j, v) in row.iter_mut().enumerate() {
                v.sort_by(f64::total_cmp);
                assert_eq!(g.arrows[i][j].count, v.len(), "{case}: arrow {i} -> {j}");
                if let Some(&lo) = v.first() {
                    assert_eq!(g.arrows[i][j].min_ratio, lo, "{case}: arrow {i} -> {j}");
                }
            }
        }
    }
    assert!(
        differ > 10,
        "only {differ} splits had a Lemma 5 parent other than c"
    );
}
