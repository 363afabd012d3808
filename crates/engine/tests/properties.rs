//! Seeded property tests over random PSLGs whose input angles are all at least 60°
//! (Theorem 4's hypothesis): refinement completes within the budget, the mesh passes
//! `check()` after every step, every triangle meets the bound, with diametral circles no
//! subsegment is encroached so the mesh is Delaunay (§3.1), the insertion radii obey
//! Lemma 3's first case, and the mesh equals spade's CDT of the same vertices and subsegments.

use refinery_engine::VertexId;
mod common;
use common::*;
use refinery_engine::geometry::{incircle, orient2d};
use refinery_engine::mesh::Mesh;
use refinery_engine::refine::VertexKind;
use refinery_engine::trace::Parent;
use refinery_engine::{Encroachment, Params, QueueOrder, Refiner};
use spade::{ConstrainedDelaunayTriangulation, Point2, Triangulation};

/// Every edge, subsegments included, is locally Delaunay: the mesh is Delaunay.
fn assert_fully_delaunay(r: &Refiner) {
    let m = r.mesh();
    for e in m.edges() {
        {
            let Some(tw) = m.twin(e) else {
                continue;
            };
            let d = incircle(
                m.pt(m.org(e)),
                m.pt(m.dest(e)),
                m.pt(m.apex(e)),
                m.pt(m.apex(tw)),
            );
            assert!(d <= 0.0, "edge {}-{} is not Delaunay", m.org(e), m.dest(e));
        }
    }
}

/// Our triangles are spade's CDT of our vertices and subsegments, up to cocircular ties.
fn assert_matches_spade(r: &Refiner) {
    let m = r.mesh();
    let alive: Vec<VertexId> = m.live_vertices().collect();
    let mut index = vec![usize::MAX; m.num_vertices()];
    for (i, &v) in alive.iter().enumerate() {
        index[v] = i;
    }
    let verts: Vec<Point2<f64>> = alive
        .iter()
        .map(|&v| Point2::new(m.pt(v).x, m.pt(v).y))
        .collect();
    let mut cons = Vec::new();
    for e in m.subsegments() {
        cons.push([index[m.org(e)], index[m.dest(e)]]);
    }
    let cdt = ConstrainedDelaunayTriangulation::<Point2<f64>>::bulk_load_cdt(verts, cons)
        .expect("spade accepts the mesh's vertices");
    // spade triangulates the convex hull; the domain's triangles are those whose centroid
    // lies strictly inside one of ours (holes and the exterior are not), leaving out the
    // needle slivers spade makes of split points rounded just off a boundary segment (every
    // triangle of a refined mesh has an area near a tenth of its longest edge squared).
    let mut theirs: Vec<[usize; 3]> = cdt
        .inner_faces()
        .filter(|f| {
            let [a, b, c] = f.positions();
            let (pa, pb, pc) = (
                refinery_engine::Point::new(a.x, a.y),
                refinery_engine::Point::new(b.x, b.y),
                refinery_engine::Point::new(c.x, c.y),
            );
            let l2 = pa.dist2(pb).max(pb.dist2(pc)).max(pc.dist2(pa));
            if refinery_engine::geometry::signed_area(pa, pb, pc).abs() < 1e-6 * l2 {
                return false;
            }
            let g = refinery_engine::Point::new((a.x + b.x + c.x) / 3.0, (a.y + b.y + c.y) / 3.0);
            m.locate_point(g).is_some_and(|t| {
                let [p, q, w] = m.tri_points(t);
                orient2d(p, q, g) > 0.0 && orient2d(q, w, g) > 0.0 && orient2d(w, p, g) > 0.0
            })
        })
        .map(|f| {
            let mut v = f.vertices().map(|v| v.fix().index());
            v.sort_unstable();
            v
        })
        .collect();
    theirs.sort_unstable();
    let mut ours: Vec<[usize; 3]> = m
        .triangles()
        .map(|t| {
            let mut v = m.triangle(t).map(|x| index[x]);
            v.sort_unstable();
            v
        })
        .collect();
    ours.sort_unstable();
    assert_eq!(ours.len(), theirs.len(), "triangle counts: ours, spade's");
    let mut mismatches = 0;
    for t in m.triangles() {
        let mut v = m.triangle(t).map(|x| index[x]);
        v.sort_unstable();
        if theirs.binary_search(&v).is_err() {
            // Allowed only where the triangulation is not unique: a cocircular neighbour.
            let tie = Mesh::half_edges(t).into_iter().any(|e| {
                let Some(tw) = m.twin(e) else {
                    return false;
                };
                !m.is_subsegment(e)
                    && incircle(
                        m.pt(m.org(e)),
                        m.pt(m.dest(e)),
                        m.pt(m.apex(e)),
                        m.pt(m.apex(tw)),
                    ) == 0.0
            });
            assert!(
                tie,
                "triangle {:?} is not in spade's CDT and has no cocircular tie",
                m.triangle(t)
            );
            mismatches += 1;
        }
    }
    // The other way: as many of spade's triangles are missing from ours, each a flip of a
    // cocircular pair.
    let missing = theirs
        .iter()
        .filter(|v| ours.binary_search(v).is_err())
        .count();
    assert_eq!(
        missing, mismatches,
        "spade's triangles missing from ours vs ours from spade's"
    );
}

/// Lemma 3, first case: a circumcenter's insertion radius is at least B times its parent's.
fn assert_lemma3_free_vertices(r: &Refiner) {
    let b = r.ratio_bound();
    for (v, info) in r.vertex_infos().iter().enumerate() {
        if info.kind != VertexKind::Free {
            continue;
        }
        if let Some(Parent::Vertex(p)) = info.parent {
            let rp = r.vertex_info(p).radius;
            assert!(
                info.radius >= b * rp * (1.0 - 1e-9),
                "free vertex {v}: r = {} < B r_p = {}",
                info.radius,
                b * rp
            );
        }
    }
}

fn property_run(seed: u64, kind: Kind, enc: Encroachment) {
    let mut rng = Rng(seed.wrapping_mul(0x2545_F491_4F6C_DD1D) ^ kind as u64);
    let p = random_pslg(&mut rng, kind);
    assert!(p.min_input_angle() >= 60.0, "generator broke its promise");
    let min_angle = rng.range(15.0, 30.0);
    let area = p
        .bbox()
        .map(|(lo, hi)| (hi.x - lo.x) * (hi.y - lo.y))
        .unwrap_or(1.0);
    let max_area = (rng.f() < 0.5).then(|| area / rng.range(20.0, 800.0));
    let queue = [QueueOrder::Buckets, QueueOrder::Heap, QueueOrder::Fifo][rng.below(3)];
    let params = Params {
        min_angle,
        max_area,
        encroachment: enc,
        queue,
        max_steiner: Some(200_000),
        ..Params::default()
    };
    let t0 = std::time::Instant::now();
    let (r, s) = run_checked(&p, params.clone());
    if std::env::var("PROBE").is_ok() {
        eprintln!(
            "seed {seed} {kind:?} {enc:?}: {} tris {} steps {:?}",
            s.triangles,
            s.steps,
            t0.elapsed()
        );
    }
    let ctx = format!("seed {seed} {kind:?} {enc:?} {params:?}");
    if std::env::var("PROBE").is_ok() && !s.complete {
        let mut q = Refiner::new(&p, params.clone()).expect("valid");
        loop {
            let ev = q.step();
            if matches!(ev, refinery_engine::Event::Unsplittable { .. }) {
                eprintln!("{ctx}: step {}: {}", q.steps(), ev.describe());
            }
            if matches!(ev, refinery_engine::Event::Finished(_)) {
                break;
            }
        }
        eprintln!("{}", refinery_engine::poly::write_poly(&p, 0));
    }
    assert!(s.complete, "{ctx}: {s:?}");
    assert!(s.min_angle >= min_angle - 1e-9, "{ctx}: {s:?}");
    r.check_quality().unwrap_or_else(|e| panic!("{ctx}: {e}"));
    if enc == Encroachment::DiametralCircle {
        assert_fully_delaunay(&r);
        if params.max_area.is_none() {
            // Without an area bound every circumcenter is inserted for a skinny triangle.
            assert_lemma3_free_vertices(&r);
        }
    }
    assert_matches_spade(&r);
}

#[test]
fn random_pslgs_with_circles() {
    for seed in 0..60 {
        for kind in KINDS {
            property_run(seed, kind, Encroachment::DiametralCircle);
        }
    }
}

#[test]
fn random_pslgs_with_lenses() {
    for seed in 0..60 {
        for kind in KINDS {
            property_run(seed + 1000, kind, Encroachment::DiametralLens);
        }
    }
}
