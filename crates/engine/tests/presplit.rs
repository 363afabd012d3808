//! `Params::presplit`: with an area bound, every subsegment longer than an edge of a
//! triangle meeting both bounds can be (L² tan θ / 4 > A) is split before the triangles are
//! refined, except where it ends at the apex of a small input angle. Lengths, angles and
//! areas are computed here from the mesh's points.

mod common;

use common::angle_at;
use refinery_engine::trace::SplitReason;
use refinery_engine::{Encroachment, Event, Params, Point, Pslg, QueueOrder, Refiner, VertexId};

const ANGLE: f64 = 30.0;
const AREA: f64 = 4e-4;

fn mesher(presplit: bool, max_area: Option<f64>) -> Params {
    Params {
        min_angle: ANGLE,
        max_area,
        encroachment: Encroachment::BoundLens,
        queue: QueueOrder::Shortest,
        offcenter: true,
        presplit,
        ..Params::default()
    }
}

/// The longest edge a triangle with no angle below `ANGLE` and area at most `AREA` can have.
fn longest_edge() -> f64 {
    (4.0 * AREA / ANGLE.to_radians().tan()).sqrt()
}

/// Every event of the run, each with the refiner as it was just before it.
fn events(p: &Pslg, params: Params) -> Vec<(Refiner, Event)> {
    let mut r = Refiner::new(p, params).expect("valid input");
    let mut out = Vec::new();
    loop {
        let before = r.clone();
        let ev = r.step();
        let done = matches!(ev, Event::Finished(_));
        out.push((before, ev));
        if done {
            return out;
        }
    }
}

fn presplits(evs: &[(Refiner, Event)]) -> Vec<(usize, [VertexId; 2])> {
    evs.iter()
        .enumerate()
        .filter_map(|(i, (_, ev))| match ev {
            Event::SplitSubsegment {
                subsegment,
                reason: SplitReason::TooLongForArea,
                ..
            } => Some((i, subsegment.ends)),
            _ => None,
        })
        .collect()
}

fn dist(a: Point, b: Point) -> f64 {
    ((a.x - b.x).powi(2) + (a.y - b.y).powi(2)).sqrt()
}

#[test]
fn subsegments_are_split_to_the_bounds_length_before_any_triangle_is() {
    let evs = events(&Pslg::square_with_hole(), mesher(true, Some(AREA)));
    let pre = presplits(&evs);
    assert!(pre.len() > 20, "only {} presplits", pre.len());
    let first_tri = evs
        .iter()
        .position(|(_, ev)| {
            matches!(
                ev,
                Event::InsertCircumcenter { .. } | Event::RejectCircumcenter { .. }
            )
        })
        .expect("triangles are split");
    // Each presplit subsegment was too long, and all come before the first triangle split.
    for &(i, [a, b]) in &pre {
        assert!(
            i < first_tri,
            "presplit at event {i} after a triangle split at {first_tri}"
        );
        let m = evs[i].0.mesh();
        let l = dist(m.pt(a), m.pt(b));
        assert!(l > longest_edge(), "{a}-{b} ({l}) was short enough");
    }
    // When the triangles start, no subsegment is longer than the bounds allow.
    let m = evs[first_tri].0.mesh();
    for e in m.subsegments() {
        let l = dist(m.pt(m.org(e)), m.pt(m.dest(e)));
        assert!(
            l <= longest_edge() * (1.0 + 1e-12),
            "subsegment of length {l} left"
        );
    }
    // The point of it: no free vertex is inserted beside a long subsegment only to be
    // deleted when it is split, as happens without the presplit.
    let deleted = |evs: &[(Refiner, Event)]| {
        evs.iter()
            .filter(|(_, ev)| matches!(ev, Event::DeleteVertex { .. }))
            .count()
    };
    let without = events(&Pslg::square_with_hole(), mesher(false, Some(AREA)));
    assert!(presplits(&without).is_empty());
    assert!(
        deleted(&without) > 100,
        "{} deletions without",
        deleted(&without)
    );
    assert_eq!(deleted(&evs), 0, "deletions with the presplit");
    // And the mesh meets both bounds (geometry computed here).
    let (r, _) = evs.last().expect("events");
    let mut end = r.clone();
    end.step();
    let m = end.mesh();
    assert!(end.check().is_ok());
    for t in m.triangles() {
        let [p, q, s] = m.tri_points(t);
        let area = ((q.x - p.x) * (s.y - p.y) - (q.y - p.y) * (s.x - p.x)) / 2.0;
        assert!(area <= AREA * (1.0 + 1e-9), "a triangle of area {area}");
        let min = angle_at(p, q, s)
            .min(angle_at(q, s, p))
            .min(angle_at(s, p, q));
        assert!(min >= ANGLE - 1e-6, "a triangle with an angle of {min}");
    }
}

#[test]
fn without_an_area_bound_nothing_is_presplit() {
    let evs = events(&Pslg::square_with_hole(), mesher(true, None));
    assert!(presplits(&evs).is_empty());
    let splits = evs
        .iter()
        .filter(|(_, ev)| matches!(ev, Event::SplitSubsegment { .. }))
        .count();
    assert!(splits > 0, "no subsegment split at all");
}

#[test]
fn a_subsegment_at_the_apex_of_a_small_angle_is_not_presplit() {
    // A triangle with a 10-degree corner at the origin: near it skinny triangles may stay
    // (the Terminator's and the shells' business), so its sides are not presplit there.
    let t = 10f64.to_radians();
    let p = Pslg::polygon(&[
        Point::new(0.0, 0.0),
        Point::new(1.0, 0.0),
        Point::new(t.cos(), t.sin()),
    ]);
    let params = Params {
        terminator: Some(Default::default()),
        ..mesher(true, Some(1e-3))
    };
    let evs = events(&p, params);
    let pre = presplits(&evs);
    let apex = {
        let r = &evs[0].0;
        (0..r.vertex_infos().len() as u32)
            .map(VertexId)
            .find(|&v| dist(r.mesh().pt(v), Point::new(0.0, 0.0)) == 0.0)
            .expect("the apex")
    };
    assert!(!pre.is_empty(), "the short side is presplit");
    for (i, ends) in pre {
        assert!(
            !ends.contains(&apex),
            "event {i} presplit {ends:?} at the apex"
        );
    }
}
