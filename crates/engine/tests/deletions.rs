//! Which free vertices are deleted before a subsegment is split (Fig. A.2, Line 40).
//!
//! The paper's rule (lenses, §6.4; Chew, §4.1): every free vertex in the diametral circle
//! visible from the split point. With the lens tied to the angle bound (the mesher's
//! default, Triangle 1.6's test), Triangle's rule: only the apex of the triangle on each side
//! of the subsegment, while it is a free vertex inside the diametral circle. Checked on the
//! mesh just before each `DeleteVertex`, with geometry computed here.

mod common;

use refinery_engine::VertexId;
use refinery_engine::{Encroachment, Event, Params, Pslg, QueueOrder, Refiner, VertexKind};

/// Runs the refinement; for each deletion calls `check` with the refiner just before it, the
/// deleted vertex (checked to have been free then) and the subsegment about to be split.
fn run_checking(params: Params, mut check: impl FnMut(&Refiner, VertexId, [VertexId; 2])) -> usize {
    let mut r = Refiner::new(&Pslg::square_with_hole(), params).expect("valid input");
    let mut deletions = 0;
    loop {
        let before = r.clone();
        let ev = r.step();
        if let Event::DeleteVertex {
            vertex, subsegment, ..
        } = &ev
        {
            deletions += 1;
            assert_eq!(
                before.vertex_info(*vertex).kind,
                VertexKind::Free,
                "{vertex} is free"
            );
            check(&before, *vertex, subsegment.ends);
        }
        if matches!(ev, Event::Finished(_)) {
            return deletions;
        }
    }
}

fn in_circle(m: &refinery_engine::mesh::Mesh, ends: [VertexId; 2], w: VertexId) -> bool {
    let (a, b, p) = (m.pt(ends[0]), m.pt(ends[1]), m.pt(w));
    (a.x - p.x) * (b.x - p.x) + (a.y - p.y) * (b.y - p.y) < 0.0
}

#[test]
fn with_the_bound_lens_only_an_apex_of_the_subsegment_is_deleted() {
    let params = Params {
        min_angle: 30.0,
        max_area: Some(4e-4),
        encroachment: Encroachment::BoundLens,
        queue: QueueOrder::Shortest,
        offcenter: true,
        ..Params::default()
    };
    let n = run_checking(params, |before, vertex, ends| {
        let m = before.mesh();
        let [a, b] = ends;
        assert!(
            m.find_triangle([a, b, vertex]).is_some(),
            "deleted vertex {vertex} is not an apex of subsegment {a}-{b}"
        );
        assert!(in_circle(m, ends, vertex), "{vertex} outside the circle");
    });
    assert!(n > 0, "the case deletes something");
}

#[test]
fn with_the_paper_s_lens_free_vertices_beyond_the_apexes_are_deleted_too() {
    // The same refinement with §6.4's lens: the paper's rule reaches vertices that are not
    // apexes of the subsegment, which Triangle's rule never does (so the test above can fail).
    let params = Params {
        min_angle: 25.0,
        max_area: Some(4e-4),
        encroachment: Encroachment::DiametralLens,
        queue: QueueOrder::Shortest,
        ..Params::default()
    };
    let mut beyond = 0;
    run_checking(params, |before, vertex, ends| {
        let m = before.mesh();
        assert!(in_circle(m, ends, vertex));
        let [a, b] = ends;
        if m.find_triangle([a, b, vertex]).is_none() {
            beyond += 1;
        }
    });
    assert!(beyond > 0, "no deletion beyond the apexes");
}

/// The apex beside half-edge `h` of the edge `a b` (the third corner of its triangle), and
/// its side: 0 if it lies left of `a -> b`, else 1.
fn apex_and_side(
    m: &refinery_engine::mesh::Mesh,
    h: refinery_engine::EdgeId,
    a: VertexId,
    b: VertexId,
) -> (VertexId, usize) {
    let t = refinery_engine::mesh::Mesh::tri_of(h);
    let w = m
        .triangle(t)
        .into_iter()
        .find(|&v| v != a && v != b)
        .expect("a corner");
    (w, side_of(m, a, b, w))
}

/// 0 if `w` lies left of `a -> b`, else 1.
fn side_of(m: &refinery_engine::mesh::Mesh, a: VertexId, b: VertexId, w: VertexId) -> usize {
    let (pa, pb, pw) = (m.pt(a), m.pt(b), m.pt(w));
    if (pb.x - pa.x) * (pw.y - pa.y) - (pb.y - pa.y) * (pw.x - pa.x) > 0.0 {
        0
    } else {
        1
    }
}

/// For the triangle on each side of subsegment `a b` (left of `a → b`, then right): does it
/// have another subsegment at `a`, and at `b`? (Triangle 1.6's "acute" test, computed here
/// from the mesh's half-edges.)
fn sides(m: &refinery_engine::mesh::Mesh, a: VertexId, b: VertexId) -> [[bool; 2]; 2] {
    use refinery_engine::mesh::Mesh;
    let e = m.find_undirected(a, b).expect("the subsegment is an edge");
    let mut out = [[false; 2]; 2];
    for h in [Some(e), m.twin(e)].into_iter().flatten() {
        let t = Mesh::tri_of(h);
        let (_, side) = apex_and_side(m, h, a, b);
        for g in Mesh::half_edges(t) {
            if g == h || m.segment_of(g).is_none() {
                continue;
            }
            let ends = [m.org(g), m.dest(g)];
            if ends.contains(&a) {
                out[side][0] = true;
            }
            if ends.contains(&b) {
                out[side][1] = true;
            }
        }
    }
    out
}

/// Triangle 1.6 takes its "acute" test once, from the triangles beside a subsegment when it
/// comes to be split, before it deletes any free vertex for it: a side's apices are deleted
/// only if that side's triangle then had no other subsegment, and the split uses a
/// concentric shell only at an end where a triangle then had one (no cluster here: every
/// angle is 90° or more). A subsegment split only for its length (the presplit) is split at
/// its midpoint.
#[test]
fn the_acute_test_is_taken_before_the_deletions() {
    use refinery_engine::trace::{SplitKind, SplitReason};
    let (mut deletions, mut shells, mut midpoints, mut pre) = (0, 0, 0, 0);
    // Gradings from tiny features (deletions and shells), and an area bound (presplits).
    for (pslg, angle, area) in [
        (common::case("long_tiny_tip_90deg_1e-3"), 20.0, None),
        (common::case("huge_box_tiny_feature"), 25.0, None),
        (common::case("convex_random_hull_30"), 20.0, None),
        (Pslg::square_with_hole(), 30.0, Some(4e-4)),
        // A 1.3 x 0.3 rectangle: the first triangles span its corners and their
        // circumcenters encroach upon the long sides (shells at the corners).
        (
            Pslg::polygon(&[
                refinery_engine::Point::new(0.0, 0.0),
                refinery_engine::Point::new(1.3, 0.0),
                refinery_engine::Point::new(1.3, 0.3),
                refinery_engine::Point::new(0.0, 0.3),
            ]),
            33.0,
            None,
        ),
    ] {
        let params = Params {
            min_angle: angle,
            max_area: area,
            coarsen: false,
            ..Params::best()
        };
        let mut r = Refiner::new(&pslg, params).expect("valid input");
        // The subsegment being worked on and the sides as they were at its first event.
        let mut current: Option<([VertexId; 2], [[bool; 2]; 2])> = None;
        loop {
            let before = r.clone();
            let ev = r.step();
            let key = |e: [VertexId; 2]| if e[0] < e[1] { e } else { [e[1], e[0]] };
            let first = |cur: &mut Option<([VertexId; 2], [[bool; 2]; 2])>, ends: [VertexId; 2]| {
                let k = key(ends);
                if cur.map(|c| c.0) != Some(k) {
                    *cur = Some((k, sides(before.mesh(), k[0], k[1])));
                }
                cur.expect("set").1
            };
            match &ev {
                Event::DeleteVertex {
                    vertex, subsegment, ..
                } => {
                    let s0 = first(&mut current, subsegment.ends);
                    let [a, b] = key(subsegment.ends);
                    let m = before.mesh();
                    let side = s0[side_of(m, a, b, *vertex)];
                    assert!(
                        !side[0] && !side[1],
                        "{vertex} deleted for {a}-{b} on a side whose triangle spanned an angle"
                    );
                    deletions += 1;
                }
                Event::SplitSubsegment {
                    subsegment,
                    how,
                    reason,
                    ..
                } => {
                    let s0 = first(&mut current, subsegment.ends);
                    // Triangle deletes while the apex is a free vertex inside the circle: on a
                    // side whose triangle spanned nothing at first, none is left at the split.
                    let m = before.mesh();
                    let [a, b] = key(subsegment.ends);
                    let e = m.find_undirected(a, b).expect("the subsegment");
                    for h in [Some(e), m.twin(e)].into_iter().flatten() {
                        let (w, k) = apex_and_side(m, h, a, b);
                        let side = s0[k];
                        if !side[0] && !side[1] && *reason != SplitReason::TooLongForArea {
                            assert!(
                                !(before.vertex_info(w).kind == VertexKind::Free
                                    && in_circle(m, [a, b], w)),
                                "free vertex {w} left in the circle of {a}-{b} at its split"
                            );
                        }
                    }
                    if *reason == SplitReason::TooLongForArea {
                        assert_eq!(*how, SplitKind::Midpoint, "a presplit at its midpoint");
                        pre += 1;
                    } else if *how == SplitKind::Shell {
                        assert!(
                            s0[0][0] || s0[0][1] || s0[1][0] || s0[1][1],
                            "a shell split where no triangle spanned an angle at first"
                        );
                        shells += 1;
                    } else {
                        midpoints += 1;
                    }
                    current = None;
                }
                Event::Finished(_) => break,
                _ => {}
            }
        }
    }
    assert!(
        deletions > 0 && shells > 0 && midpoints > 0 && pre > 0,
        "{deletions} deletions, {shells} shell splits, {midpoints} midpoints, {pre} presplits"
    );
}
