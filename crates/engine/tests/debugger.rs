//! The debugger's answers against the event stream: breakpoints land on the first matching
//! step, the flow graph counts what the trace shows, ancestry ends at an input vertex, and
//! every triangle left below the bound gets a reason.

use refinery_engine::VertexId;
mod common;
use refinery_engine::debug::{ancestry, flow_graph, kind_index, why_bad, Breakpoint, WhyBad};
use refinery_engine::trace::{Parent, SplitReason};
use refinery_engine::{Event, Params, Pslg, Refiner, TerminatorOptions, Timeline, VertexKind};

fn sample() -> (Pslg, Params) {
    (
        common::case("star_random_20"),
        Params {
            min_angle: 28.0,
            terminator: Some(TerminatorOptions::default()),
            ..Params::default()
        },
    )
}

#[test]
fn breakpoints_land_on_the_first_matching_step() {
    let (p0, params) = sample();
    let p1 = common::case("three_seg_phi1_next179");
    for (p, bp) in [
        (&p0, Breakpoint::Rejected),
        (&p0, Breakpoint::Split(None)),
        (&p1, Breakpoint::Declined),
        (&p0, Breakpoint::RadiusBelowParent),
        (&p0, Breakpoint::AtStep(17)),
        (
            &p0,
            Breakpoint::Near {
                x: 0.5,
                y: 0.5,
                r: 0.2,
            },
        ),
    ] {
        let mut full = Timeline::new(Refiner::new(p, params.clone()).expect("valid"));
        full.run();
        let events = full.events().to_vec();
        // Run from the start until the breakpoint.
        let mut r = Refiner::new(p, params.clone()).expect("valid");
        let mut hit = None;
        loop {
            let ev = r.step();
            if bp.hit(&r, r.steps(), &ev) {
                hit = Some(r.steps());
                break;
            }
            if matches!(ev, Event::Finished(_)) {
                break;
            }
        }
        let first = match bp {
            Breakpoint::Rejected => events
                .iter()
                .position(|e| matches!(e, Event::RejectCircumcenter { .. })),
            Breakpoint::Split(None) => events
                .iter()
                .position(|e| matches!(e, Event::SplitSubsegment { .. })),
            Breakpoint::Declined => events.iter().position(|e| match e {
                Event::DeclineSplit { .. } => true,
                Event::RejectCircumcenter { declined, .. } => !declined.is_empty(),
                _ => false,
            }),
            Breakpoint::AtStep(n) => Some(n as usize - 1),
            Breakpoint::Near { x, y, r } => {
                // Vertex ids are never reused: the final mesh knows every vertex's point.
                let m = full.current().mesh();
                let c = refinery_engine::Point::new(x, y);
                let near = |v: &VertexId| m.pt(*v).dist(c) <= r;
                events.iter().position(|e| match e {
                    Event::SplitSubsegment { at, cavity, .. }
                    | Event::InsertCircumcenter { at, cavity, .. } => {
                        at.dist(c) <= r || cavity.iter().flatten().any(near)
                    }
                    Event::RejectCircumcenter { at, .. }
                    | Event::DeclineSplit { at, .. }
                    | Event::DeleteVertex { at, .. } => at.dist(c) <= r,
                    _ => false,
                })
            }
            Breakpoint::RadiusBelowParent => {
                // From the events and the final refiner's records (ids are never reused):
                // the first inserted vertex whose insertion radius is below its parent's.
                let fin = full.current();
                let parent_r = |v: u32| match fin.vertex_info(VertexId(v)).parent {
                    Some(Parent::Vertex(q)) => Some(fin.vertex_info(q).radius),
                    Some(Parent::Rejected(q)) => fin.rejected().get(q as usize).map(|x| x.radius),
                    None => None,
                };
                events.iter().position(|e| match e {
                    Event::SplitSubsegment { vertex, radius, .. }
                    | Event::InsertCircumcenter { vertex, radius, .. } => {
                        parent_r(vertex.0).is_some_and(|rp| *radius < rp)
                    }
                    _ => false,
                })
            }
            other => panic!("no independent expectation for {other:?}"),
        };
        assert_eq!(hit.map(|h| h as usize - 1), first, "{bp:?}");
        assert!(hit.is_some(), "{bp:?} never hit");
    }
}

#[test]
fn flow_graph_counts_match_the_trace() {
    let (p, params) = sample();
    let mut r = Refiner::new(&p, params).expect("valid");
    let mut counts = [[0usize; 3]; 3];
    loop {
        let ev = r.step();
        match &ev {
            Event::SplitSubsegment { reason, .. } => {
                let pk = match reason {
                    SplitReason::EncroachedByVertex(v) => r.vertex_info(*v).kind,
                    SplitReason::EncroachedByRejected(_) => VertexKind::Free,
                    // No parent (Params::presplit): not an arrow of the flow graph.
                    SplitReason::TooLongForArea => continue,
                };
                counts[kind_index(pk)][kind_index(VertexKind::Segment)] += 1;
            }
            Event::InsertCircumcenter { vertex, .. } => {
                let pk = match r.vertex_info(*vertex).parent {
                    Some(Parent::Vertex(v)) => r.vertex_info(v).kind,
                    _ => VertexKind::Free,
                };
                counts[kind_index(pk)][kind_index(VertexKind::Free)] += 1;
            }
            Event::Finished(_) => break,
            _ => {}
        }
    }
    let g = flow_graph(&r);
    for (i, row) in counts.iter().enumerate() {
        for (j, &n) in row.iter().enumerate() {
            let a = &g.arrows[i][j];
            assert_eq!(a.count, n, "arrow {i} -> {j}");
            if n > 0 {
                assert!(a.min_ratio <= a.median_ratio);
            }
        }
    }
    assert!(counts.iter().flatten().sum::<usize>() > 20);
}

#[test]
fn ancestry_ends_at_an_input_vertex_and_why_bad_has_a_reason() {
    let (p, params) = sample();
    let mut t = Timeline::new(Refiner::new(&p, params).expect("valid"));
    t.run();
    let r = t.current();
    for v in 0..r.vertex_infos().len() as u32 {
        let chain = ancestry(r, VertexId(v));
        if r.vertex_info(VertexId(v)).kind == VertexKind::Input {
            assert!(chain.is_empty());
            continue;
        }
        let last = *chain.last().expect("a Steiner vertex has a parent");
        match last {
            Parent::Vertex(q) => assert_eq!(r.vertex_info(q).kind, VertexKind::Input),
            Parent::Rejected(_) => panic!("a rejected vertex without a parent"),
        }
    }
    let mut reasons = 0;
    for tr in r.mesh().triangles() {
        let w = why_bad(r, t.events(), tr);
        let [a, b, c] = r.mesh().tri_points(tr);
        let below = refinery_engine::geometry::min_angle_deg(a, b, c) < 28.0 - 1e-9;
        assert_eq!(below, w != WhyBad::NotBad, "{w:?}");
        if below {
            assert!(
                matches!(w, WhyBad::InputAngle | WhyBad::Declined { .. }),
                "{w:?}"
            );
            // The sentence gives that reason (and the step of a declined split).
            let text = w.describe();
            match &w {
                WhyBad::InputAngle => assert!(text.contains("input angle"), "{text}"),
                WhyBad::Declined { step, .. } => {
                    assert!(text.contains(&format!("step {step}")), "{text}")
                }
                _ => unreachable!(),
            }
            reasons += 1;
        }
    }
    assert!(
        reasons > 0,
        "star_random_20 at 28° leaves triangles near its small angles"
    );
}
