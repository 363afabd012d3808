//! Which free vertices are deleted before a subsegment is split (Fig. A.2, Line 40).
//!
//! The paper's rule (lenses, §6.4; Chew, §4.1): every free vertex in the diametral circle
//! visible from the split point. With the lens tied to the angle bound (the mesher's
//! default, Triangle 1.6's test), Triangle's rule: only the apex of the triangle on each side
//! of the subsegment, while it is a free vertex inside the diametral circle. Checked on the
//! mesh just before each `DeleteVertex`, with geometry computed here.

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
