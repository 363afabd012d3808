//! `Params::coarsen` (the mesher's default): once both queues are empty, free vertices are
//! removed where every triangle their deletion leaves is within the bounds. The angles and
//! areas are computed here from the mesh's points; the constrained Delaunay property and
//! the domain are checked by `Refiner::check` after every step (`run_checked`).

mod common;

use common::{angle_at, case, run_checked};
use refinery_engine::trace::Event;
use refinery_engine::{Params, Point, Refiner, VertexKind};

/// Was `v` (deleted by coarsening) on the domain's boundary: is its star, as its event gives
/// it, open — an edge of the star in one of its triangles only?
fn is_on_boundary(_r: &Refiner, v: refinery_engine::VertexId, evs: &[Event]) -> bool {
    let cavity = evs
        .iter()
        .find_map(|e| match e {
            Event::Coarsen { vertex, cavity, .. } if *vertex == v => Some(cavity),
            _ => None,
        })
        .expect("its event");
    // Each triangle [x, y, v] has the edges v-x and y-v; in a closed star each edge from v
    // is in two triangles.
    let mut count = std::collections::BTreeMap::new();
    for t in cavity {
        for &w in t.iter().filter(|&&w| w != v) {
            *count.entry(w).or_insert(0) += 1;
        }
    }
    count.values().any(|&c| c == 1)
}

/// Every event of a run and the refiner at its end (checked after every step).
fn run_with_events(name: &str, params: Params) -> (Refiner, Vec<Event>) {
    let p = case(name);
    let mut r = Refiner::new(&p, params).expect("valid input");
    let mut evs = Vec::new();
    loop {
        let ev = r.step();
        if let Err(e) = r.check() {
            panic!("{name}: after step {} ({}): {e}", r.steps(), ev.describe());
        }
        let done = matches!(ev, Event::Finished(_));
        evs.push(ev);
        if done {
            return (r, evs);
        }
    }
}

/// The smallest angle of each triangle (degrees) and its area, from the points.
fn shapes(r: &Refiner) -> Vec<(f64, f64)> {
    let m = r.mesh();
    m.triangles()
        .map(|t| {
            let [a, b, c] = m.tri_points(t);
            let ang = angle_at(a, b, c)
                .min(angle_at(b, c, a))
                .min(angle_at(c, a, b));
            let area = ((b.x - a.x) * (c.y - a.y) - (c.x - a.x) * (b.y - a.y)) / 2.0;
            (ang, area)
        })
        .collect()
}

fn best(angle: f64, area: Option<f64>, coarsen: bool) -> Params {
    Params {
        min_angle: angle,
        max_area: area,
        coarsen,
        ..Params::best()
    }
}

/// Gradings from tiny features with no small input angle (every corner 90° or more):
/// coarsening removes vertices, and every triangle it leaves is within the angle bound.
#[test]
fn coarsening_removes_vertices_and_keeps_every_bound() {
    for (name, angle, area) in [
        ("long_tiny_tip_90deg_1e-6", 20.0, None),
        ("long_tiny_tip_90deg_1e-3", 25.0, None),
        ("huge_box_tiny_feature", 20.0, None),
        ("long_tiny_tip_90deg_1e-4", 30.0, None),
        ("random_smooth_1000", 33.0, None),
    ] {
        let (without, s0) = run_checked(&case(name), best(angle, area, false));
        let (with, evs) = run_with_events(name, best(angle, area, true));
        let Some(Event::Finished(s1)) = evs.last() else {
            panic!("{name}: no summary");
        };
        assert!(s0.complete && s1.complete, "{name}: both complete");
        assert_eq!(s0.coarsened, 0, "{name}: coarsening off removes nothing");
        assert!(
            s1.triangles < s0.triangles,
            "{name} at {angle}°: {} triangles with coarsening, {} without",
            s1.triangles,
            s0.triangles
        );
        for (ang, a) in shapes(&with) {
            assert!(
                ang >= angle - 1e-9,
                "{name}: a triangle of {ang:.4}° below {angle}°"
            );
            if let Some(m) = area {
                assert!(
                    a <= m * (1.0 + 1e-12),
                    "{name}: a triangle of area {a} above {m}"
                );
            }
        }
        let removed = evs
            .iter()
            .filter(|e| matches!(e, Event::Coarsen { .. }))
            .count();
        assert_eq!(removed, s1.coarsened, "{name}: one event per removal");
        assert!(removed > 0, "{name}: nothing removed");
        // Refinement is the same up to the removals (coarsening starts when it ends), and
        // each removal takes a vertex and two triangles away (Euler), or one where a vertex on
        // the domain's boundary goes.
        let on_boundary = evs
            .iter()
            .filter(|e| match e {
                Event::Coarsen { vertex, .. } => is_on_boundary(&with, *vertex, &evs),
                _ => false,
            })
            .count();
        assert_eq!(s0.vertices - s1.vertices, removed, "{name}: vertices");
        assert_eq!(
            s0.triangles - s1.triangles,
            2 * removed - on_boundary,
            "{name}: triangles"
        );
        assert_eq!(without.mesh().num_triangles(), s0.triangles);
    }
}

/// Each removal names a free vertex that is not in the final mesh, at its point; removals
/// come after every insertion (the last phase); the mesh is checked after each.
#[test]
fn removals_are_free_vertices_after_refinement() {
    let (r, evs) = run_with_events("long_tiny_tip_90deg_1e-6", best(20.0, None, true));
    let first = evs
        .iter()
        .position(|e| matches!(e, Event::Coarsen { .. }))
        .expect("a removal");
    let mut kinds = std::collections::BTreeSet::new();
    for (i, e) in evs.iter().enumerate() {
        match e {
            Event::Coarsen { vertex, at, cavity } => {
                assert!(i >= first);
                let kind = r.vertex_info(*vertex).kind;
                assert!(
                    matches!(kind, VertexKind::Free | VertexKind::Segment),
                    "{kind:?}"
                );
                kinds.insert(format!("{kind:?}"));
                assert!(
                    r.vertex_info(*vertex).deleted.is_some(),
                    "{vertex:?} is gone"
                );
                assert!(cavity.iter().all(|t| t.contains(vertex)), "its star");
                assert!(cavity.len() >= 3);
                let p: Point = r.mesh().pt(*vertex);
                assert_eq!((p.x, p.y), (at.x, at.y));
            }
            Event::InsertCircumcenter { .. }
            | Event::SplitSubsegment { .. }
            | Event::RejectCircumcenter { .. }
            | Event::DeleteVertex { .. } => {
                assert!(i < first, "step {i}: {} after a removal", e.describe())
            }
            _ => {}
        }
    }
    for t in r.mesh().triangles() {
        for v in r.mesh().triangle(t) {
            assert!(
                r.vertex_info(v).deleted.is_none(),
                "a deleted vertex in the mesh"
            );
        }
    }
    assert_eq!(
        kinds.into_iter().collect::<Vec<_>>(),
        ["Free", "Segment"],
        "free vertices and vertices on segments both go"
    );
}

/// With an area bound (or a size field) the bound places the vertices: nothing is removed.
#[test]
fn bounded_sizes_are_not_coarsened() {
    for (name, angle, area) in [
        ("long_tiny_tip_90deg_1e-3", 30.0, 0.03),
        ("square_with_square_hole", 33.0, 1e-3),
    ] {
        let (_, evs) = run_with_events(name, best(angle, Some(area), true));
        assert!(
            !evs.iter().any(|e| matches!(e, Event::Coarsen { .. })),
            "{name}"
        );
    }
    let sized = Params {
        size: Some("0.05 + 0.2*hypot(x-1, y)".into()),
        ..best(20.0, None, true)
    };
    let (_, evs) = run_with_events("long_tiny_tip_90deg_1e-3", sized);
    assert!(!evs.iter().any(|e| matches!(e, Event::Coarsen { .. })));
}

/// The app's and the widgets' teaching default (plain Ruppert) never coarsens.
#[test]
fn plain_ruppert_never_coarsens() {
    let (_, evs) = run_with_events("long_tiny_tip_90deg_1e-3", Params::default());
    assert!(!evs.iter().any(|e| matches!(e, Event::Coarsen { .. })));
}

/// Coarsening never leaves more triangles below the bound than refinement alone did, where
/// small input angles keep some (the Terminator's declines): it makes none.
#[test]
fn coarsening_makes_no_triangle_below_the_bound() {
    for (name, angle) in [
        ("wedge_5", 30.0),
        ("fan_36", 25.0),
        ("three_seg_phi1_next179", 33.0),
        ("interior_angle_10", 30.0),
    ] {
        let below = |r: &Refiner| shapes(r).iter().filter(|s| s.0 < angle).count();
        let (without, _) = run_checked(&case(name), best(angle, None, false));
        let (with, s) = run_checked(&case(name), best(angle, None, true));
        assert!(
            below(&with) <= below(&without),
            "{name} at {angle}°: {} below with coarsening, {} without",
            below(&with),
            below(&without)
        );
        assert!(s.triangles <= without.mesh().num_triangles(), "{name}");
    }
}

/// Where the star of a vertex already holds triangles below the bound that no split may mend
/// (here Triangle's `-Y`: the box's sides carry no new vertex), the vertex goes if its deletion
/// leaves no more of them and none worse: some deletion's star held a triangle below the bound,
/// and the mesh has fewer triangles, no more below the bound and no smaller angle than without
/// coarsening.
#[test]
fn stars_already_below_the_bound_are_coarsened_when_no_worse() {
    for (name, angle) in [
        ("long_tiny_tip_90deg_1e-4", 20.0),
        ("long_tiny_tip_30deg_1e-3", 20.0),
    ] {
        let params = |coarsen| Params {
            no_steiner: refinery_engine::SteinerBan::Boundary,
            ..best(angle, None, coarsen)
        };
        let (without, _) = run_checked(&case(name), params(false));
        let (with, evs) = run_with_events(name, params(true));
        let below = |r: &Refiner| shapes(r).iter().filter(|s| s.0 < angle).count();
        let smallest = |r: &Refiner| shapes(r).iter().map(|s| s.0).fold(f64::INFINITY, f64::min);
        let from_bad_stars = evs
            .iter()
            .filter(|ev| match ev {
                Event::Coarsen { cavity, .. } => cavity.iter().any(|&[a, b, c]| {
                    let m = with.mesh();
                    let (pa, pb, pc) = (m.pt(a), m.pt(b), m.pt(c));
                    // The deleted vertex's point is still stored: its star's angles.
                    angle_at(pa, pb, pc)
                        .min(angle_at(pb, pc, pa))
                        .min(angle_at(pc, pa, pb))
                        < angle
                }),
                _ => false,
            })
            .count();
        assert!(
            from_bad_stars > 0,
            "{name}: no star below the bound was coarsened"
        );
        assert!(
            with.mesh().num_triangles() < without.mesh().num_triangles(),
            "{name}: {} triangles with coarsening, {} without",
            with.mesh().num_triangles(),
            without.mesh().num_triangles()
        );
        assert!(
            below(&with) <= below(&without),
            "{name}: {} below, {} without",
            below(&with),
            below(&without)
        );
        assert!(
            smallest(&with) >= smallest(&without) - 1e-9,
            "{name}: smallest angle"
        );
    }
}

/// Vertices refinement put on segments go too, their two subsegments joined, where the joined
/// subsegment is not encroached: measured here from the points, each subsegment of the final
/// mesh is seen from the triangles' corners beside it at less than 180° - 2θ with the
/// default's lens (implied there by the angle bound) and at no more than 90° with Triangle's
/// `-D` (the open diametral circle, where it is not); every triangle is within the bound, and
/// the mesh has fewer triangles than removing free vertices alone leaves (the count without
/// coarsening minus two per free vertex removed).
#[test]
fn segment_vertices_are_coarsened_and_no_subsegment_is_left_encroached() {
    use refinery_engine::Encroachment;
    for (name, angle, rule) in [
        ("comb_segments_10_gap1e-2", 20.0, Encroachment::BoundLens),
        ("long_tiny_tip_90deg_1e-3", 20.0, Encroachment::BoundLens),
        ("long_tiny_tip_90deg_1e-6", 25.0, Encroachment::BoundLens),
        ("comb_segments_10_gap1e-2", 20.0, Encroachment::OpenCircle),
        ("long_tiny_tip_90deg_1e-6", 20.0, Encroachment::OpenCircle),
    ] {
        let params = |coarsen| Params {
            encroachment: rule,
            ..best(angle, None, coarsen)
        };
        let (without, _) = run_checked(&case(name), params(false));
        let (with, evs) = run_with_events(name, params(true));
        let kind_of = |e: &Event| match e {
            Event::Coarsen { vertex, .. } => Some(with.vertex_info(*vertex).kind),
            _ => None,
        };
        let on_segments = evs
            .iter()
            .filter(|e| kind_of(e) == Some(VertexKind::Segment))
            .count();
        let free = evs
            .iter()
            .filter(|e| kind_of(e) == Some(VertexKind::Free))
            .count();
        assert!(
            on_segments > 0,
            "{name} {rule:?}: no vertex on a segment removed"
        );
        assert!(
            with.mesh().num_triangles() < without.mesh().num_triangles() - 2 * free,
            "{name} {rule:?}: {} triangles, {} without coarsening, {free} free vertices removed",
            with.mesh().num_triangles(),
            without.mesh().num_triangles()
        );
        for (ang, _) in shapes(&with) {
            assert!(
                ang >= angle - 1e-9,
                "{name} {rule:?}: a triangle of {ang:.4}°"
            );
        }
        let m = with.mesh();
        let mut subsegments = 0;
        for t in m.triangles() {
            let [a, b, c] = m.tri_points(t);
            for k in 0..3u32 {
                if !m.is_subsegment(t.edge(k)) {
                    continue;
                }
                subsegments += 1;
                let (x, y, w) = match k {
                    0 => (a, b, c),
                    1 => (b, c, a),
                    _ => (c, a, b),
                };
                let seen = angle_at(x, w, y);
                let ok = match rule {
                    Encroachment::OpenCircle => {
                        (x.x - w.x) * (y.x - w.x) + (x.y - w.y) * (y.y - w.y) >= 0.0
                    }
                    _ => seen < 180.0 - 2.0 * angle,
                };
                assert!(
                    ok,
                    "{name} {rule:?}: a subsegment seen at {seen:.3}° from beside it"
                );
            }
        }
        assert!(subsegments > 0);
    }
}
