//! The paper's algorithm set beyond Ruppert's: Chew's second algorithm (§4), corner-lopping
//! (§6.1), range-restricted splitting (§7.3), the interior bound (§7.2), off-centers, the
//! Terminator's switchable conditions (§6.3), and the paper's comparisons between them
//! (Figs. 15, 23, A.5, §6.5). Every mesh goes through the engine's invariant checker.

mod common;
use common::{case, refine, run_checked, Kind, Rng, KINDS};
use refinery_engine::geometry::{angles_deg, min_angle_deg};
use refinery_engine::lfs::LocalFeatureSize;
use refinery_engine::split::{is_legal, LegalRange};
use refinery_engine::{
    Encroachment, Event, InteriorBound, Params, QueueOrder, RadiusRule, Stop, TerminatorOptions,
    VertexKind,
};

fn params(angle: f64) -> Params {
    Params {
        min_angle: angle,
        max_steiner: Some(400_000),
        ..Params::default()
    }
}

fn terminator() -> Option<TerminatorOptions> {
    Some(TerminatorOptions::default())
}

fn triangles(name: &str, p: Params) -> usize {
    let (_, s) = refine(&case(name), p);
    assert_eq!(s.stop, Stop::Converged, "{name}: {s:?}");
    s.triangles
}

#[test]
fn chew_completes_on_random_pslgs_checked_every_step() {
    let mut rng = Rng(0xC4E3);
    let mut deletions = 0;
    for i in 0..60 {
        let kind = KINDS[i % KINDS.len()];
        let p = common::random_pslg(&mut rng, kind);
        let params = Params {
            encroachment: Encroachment::Chew,
            ..params(25.0)
        };
        let (r, s) = run_checked(&p, params);
        assert!(s.complete, "case {i} ({kind:?}): {s:?}");
        r.check_quality()
            .unwrap_or_else(|e| panic!("case {i} ({kind:?}): {e}"));
        deletions += s.deleted;
        // Only free vertices are ever deleted (§4.1).
        for v in r.vertex_infos() {
            if v.deleted.is_some() {
                assert_eq!(v.kind, VertexKind::Free);
            }
        }
    }
    assert!(deletions > 0, "Chew's rule deleted no vertex in 60 PSLGs");
}

#[test]
fn chew_deletes_visible_free_vertices_then_splits_the_nearest_subsegment() {
    // Long segments for their local feature size: Chew splits them only when a skinny
    // triangle's circumcenter lies beyond them.
    let p = case("comb_segments_10_gap1e-2");
    let mut r = refinery_engine::Refiner::new(
        &p,
        Params {
            encroachment: Encroachment::Chew,
            ..params(25.0)
        },
    )
    .expect("ok");
    let mut saw_delete = false;
    loop {
        let ev = r.step();
        match ev {
            Event::DeleteVertex { vertex, .. } => {
                saw_delete = true;
                assert_eq!(r.vertex_info(vertex).kind, VertexKind::Free);
            }
            Event::RejectCircumcenter { encroached, .. } => {
                // Only the one subsegment nearest the triangle (§4.1).
                assert_eq!(encroached.len(), 1);
            }
            Event::Finished(s) => {
                assert!(s.complete, "{s:?}");
                break;
            }
            _ => {}
        }
    }
    assert!(saw_delete);
    r.check().expect("ok");
}

/// Fig. 15: on PSLGs whose segments are long compared with their local feature sizes, Chew's
/// algorithm makes fewer triangles than Ruppert's at 25°.
#[test]
fn chew_beats_ruppert_on_long_segments_fig15() {
    for name in [
        "comb_segments_10_gap1e-2",
        "comb_polygon_20",
        "thin_rectangle_1e-3",
    ] {
        let ruppert = triangles(name, params(25.0));
        let chew = triangles(
            name,
            Params {
                encroachment: Encroachment::Chew,
                ..params(25.0)
            },
        );
        assert!(chew < ruppert, "{name}: Chew {chew}, Ruppert {ruppert}");
    }
}

/// Fig. A.5: at 33° a queue that splits the worst triangle first makes fewer triangles than
/// a FIFO queue.
#[test]
fn quality_ordered_queue_beats_fifo_at_33_degrees_fig_a5() {
    let (mut heap_total, mut fifo_total) = (0, 0);
    for name in [
        "comb_polygon_20",
        "nonconvex_U_narrow_slot",
        "swiss_cheese_12",
        "star_random_20",
        "interior_angle_5",
        "square_with_square_hole",
        "comb_segments_10_gap1e-2",
    ] {
        let run = |q| {
            triangles(
                name,
                Params {
                    queue: q,
                    terminator: terminator(),
                    ..params(33.0)
                },
            )
        };
        let (h, f) = (run(QueueOrder::Heap), run(QueueOrder::Fifo));
        assert!(h <= f, "{name}: heap {h}, FIFO {f}");
        heap_total += h;
        fifo_total += f;
    }
    assert!(
        (heap_total as f64) < 0.8 * fifo_total as f64,
        "heap {heap_total}, FIFO {fifo_total}"
    );
}

/// Fig. 23: the Terminator makes fewer triangles than corner-lopping on small-angle inputs,
/// with circles and with lenses.
#[test]
fn terminator_beats_corner_lopping_fig23() {
    for name in [
        "star_random_20",
        "star_random_200",
        "interior_angle_5",
        "interior_angle_10",
        "interior_angle_30",
        "wedge_5",
        "fan_36",
    ] {
        for rule in [Encroachment::DiametralCircle, Encroachment::DiametralLens] {
            let lop = triangles(
                name,
                Params {
                    encroachment: rule,
                    corner_lop: true,
                    ..params(20.7)
                },
            );
            let term = triangles(
                name,
                Params {
                    encroachment: rule,
                    terminator: terminator(),
                    ..params(20.7)
                },
            );
            assert!(
                term < lop,
                "{name} {rule:?}: Terminator {term}, corner-lopping {lop}"
            );
        }
    }
}

/// §6.5: lenses make smaller meshes than circles on inputs with many small angles or long
/// close parallel segments (in total over those inputs; not on every one).
#[test]
fn lenses_beat_circles_on_small_angles_in_total() {
    let names = [
        "star_random_20",
        "star_random_200",
        "random_star_1000",
        "interior_angle_5",
        "interior_angle_10",
        "comb_polygon_20",
        "comb_segments_10_gap1e-2",
        "spiral_polyline",
        "nonconvex_U_narrow_slot",
    ];
    for angle in [20.7, 33.0] {
        let (mut c, mut l) = (0, 0);
        for name in names {
            c += triangles(
                name,
                Params {
                    terminator: terminator(),
                    ..params(angle)
                },
            );
            l += triangles(
                name,
                Params {
                    encroachment: Encroachment::DiametralLens,
                    terminator: terminator(),
                    ..params(angle)
                },
            );
        }
        assert!(l < c, "at {angle}°: lenses {l}, circles {c}");
    }
}

/// §6.1: with corner-lopping, new small angles appear only at the apices of small input
/// angles (the lopped corners' fans); the rest of the mesh meets the bound.
#[test]
fn corner_lopping_confines_small_angles_to_the_apices() {
    for name in [
        "star_random_20",
        "interior_angle_5",
        "fan_36",
        "three_seg_phi5_next175",
    ] {
        let p = case(name);
        let mut r = refinery_engine::Refiner::new(
            &p,
            Params {
                corner_lop: true,
                ..params(20.7)
            },
        )
        .expect("ok");
        let mut apices = Vec::new();
        loop {
            match r.step() {
                Event::FillCorner {
                    apex, triangles, ..
                } => {
                    assert!(triangles > 0, "{name}: empty fan at {apex}");
                    apices.push(apex);
                }
                Event::Finished(s) => {
                    assert_eq!(s.stop, Stop::Converged, "{name}: {s:?}");
                    break;
                }
                _ => {}
            }
        }
        assert!(!apices.is_empty(), "{name}: nothing lopped");
        r.check().unwrap_or_else(|e| panic!("{name}: {e}"));
        let m = r.mesh();
        for t in m.triangles() {
            let [a, b, c] = m.tri_points(t);
            if min_angle_deg(a, b, c) < 20.7 - 1e-9 {
                assert!(
                    m.triangle(t).iter().any(|v| apices.contains(v)),
                    "{name}: a small angle away from the lopped corners: {:?} {:?}",
                    m.triangle(t),
                    angles_deg(a, b, c)
                );
            }
        }
    }
}

/// §7.3, Theorem 13: with range-restricted splitting, every subsegment made by a split has a
/// legal length, refinement terminates at 30° on inputs without acute angles, and no edge is
/// shorter than lfs_min / 6.
#[test]
fn range_restricted_lengths_are_legal_theorem13() {
    let mut rng = Rng(0x7313);
    let mut uneven = 0;
    for i in 0..40 {
        let kind = [
            Kind::Convex,
            Kind::Nonconvex,
            Kind::WithHole,
            Kind::WithDangling,
        ][i % 4];
        let p = common::random_pslg(&mut rng, kind);
        for (rule, range) in [
            (Encroachment::DiametralCircle, LegalRange::Sqrt2),
            (Encroachment::DiametralLens, LegalRange::Sqrt3),
        ] {
            let mut r = refinery_engine::Refiner::new(
                &p,
                Params {
                    range_restricted: true,
                    encroachment: rule,
                    ..params(30.0)
                },
            )
            .expect("ok");
            let s = loop {
                match r.step() {
                    Event::SplitSubsegment {
                        how: refinery_engine::trace::SplitKind::RangeRestricted,
                        ..
                    } => {
                        uneven += 1;
                    }
                    Event::Finished(s) => break s,
                    _ => {}
                }
            };
            assert!(s.complete, "case {i} {rule:?}: {s:?}");
            r.check().expect("ok");
            let m = r.mesh();
            let lfs = LocalFeatureSize::new(&p);
            let lfs_min = (0..p.vertices.len())
                .map(|v| lfs.at_vertex(v))
                .fold(f64::INFINITY, f64::min);
            for t in m.triangles() {
                for k in 0..3 {
                    let e = t.edge(k);
                    let (x, y) = (m.org(e), m.dest(e));
                    let len = m.pt(x).dist(m.pt(y));
                    assert!(
                        len >= lfs_min / 6.0,
                        "case {i}: edge {len} < lfs_min/6 = {}",
                        lfs_min / 6.0
                    );
                    let split_made = [x, y]
                        .iter()
                        .any(|&v| r.vertex_info(v).kind == VertexKind::Segment);
                    if m.is_subsegment(e) && split_made {
                        assert!(is_legal(len, range), "case {i} {rule:?}: subsegment {len}");
                    }
                }
            }
        }
    }
    assert!(uneven > 0, "no illegal length was ever split");
}

/// §7.2, first strategy: B = 1 (30°) for triangles without segment vertices, 20.7° for the
/// others; second strategy: guarded splits. Both terminate and meet their bounds.
#[test]
fn interior_bound_strategies() {
    let mut rng = Rng(0x72);
    for i in 0..30 {
        let p = common::random_pslg(&mut rng, KINDS[i % KINDS.len()]);
        // Strategy 1.
        let (r, s) = run_checked(
            &p,
            Params {
                interior: Some(InteriorBound::SegmentFree),
                ..params(20.7)
            },
        );
        assert!(s.complete, "case {i}: {s:?}");
        let m = r.mesh();
        // A vertex in a segment's interior, by the test's own geometry: within a relative
        // 1e-12 of an input segment, and not one of its ends.
        let in_segment_interior = |q: refinery_engine::Point| {
            p.segments.iter().any(|&[u, w]| {
                let (x, y) = (p.vertices[u], p.vertices[w]);
                let (dx, dy) = (y.x - x.x, y.y - x.y);
                let l2 = dx * dx + dy * dy;
                let t = ((q.x - x.x) * dx + (q.y - x.y) * dy) / l2;
                let (px, py) = (x.x + t * dx - q.x, x.y + t * dy - q.y);
                t > 1e-9 && t < 1.0 - 1e-9 && (px * px + py * py) <= 1e-24 * l2.max(1.0)
            })
        };
        for t in m.triangles() {
            let [a, b, c] = m.tri_points(t);
            let on_segment = [a, b, c].iter().any(|&q| in_segment_interior(q));
            let want = if on_segment { 20.7 } else { 30.0 };
            assert!(
                min_angle_deg(a, b, c) >= want - 1e-6,
                "case {i}: {:?} {:?}",
                m.triangle(t),
                angles_deg(a, b, c)
            );
        }
        // Strategy 2.
        let (r2, s2) = run_checked(
            &p,
            Params {
                interior: Some(InteriorBound::RadiusGuarded),
                ..params(20.7)
            },
        );
        assert_eq!(s2.stop, Stop::Converged, "case {i}: {s2:?}");
        assert_eq!(s2.bad_remaining, 0, "case {i}: {s2:?}");
        r2.check_quality().expect("ok");
    }
}

/// Off-centers (Üngör, as Triangle 1.6): fewer triangles at the same bound, every triangle
/// meets it.
#[test]
fn offcenters_make_fewer_triangles() {
    let (mut with, mut without) = (0, 0);
    for name in [
        "comb_polygon_20",
        "swiss_cheese_12",
        "random_smooth_1000",
        "annulus_64",
        "spiral_polygon",
    ] {
        for angle in [25.0, 33.0] {
            let (r, s) = refine(
                &case(name),
                Params {
                    offcenter: true,
                    ..params(angle)
                },
            );
            assert!(s.complete, "{name}: {s:?}");
            r.check_quality().expect("ok");
            with += s.triangles;
            without += triangles(name, params(angle));
        }
    }
    assert!(
        with < without,
        "off-centers {with}, circumcenters {without}"
    );
}

/// Theorem 11 holds with any subset of the conditions B–F and with either d (§6.5).
#[test]
fn terminator_conditions_can_be_switched_off() {
    for conds in ["A", "AC", "ACE", "ABCDE", "A+edge", "ABCDEF+edge", ""] {
        let opts = TerminatorOptions::parse(conds).expect("ok");
        if conds.contains("edge") {
            assert_eq!(opts.radius, RadiusRule::ShortestEdge);
        }
        for name in [
            "three_seg_phi1_next179",
            "fan_uneven_24",
            "interior_angle_1",
            "star_random_20",
        ] {
            let (_, s) = refine(
                &case(name),
                Params {
                    terminator: Some(opts),
                    ..params(25.0)
                },
            );
            assert_eq!(s.stop, Stop::Converged, "{name} with {conds:?}: {s:?}");
        }
    }
    assert!(TerminatorOptions::parse("AG").is_err());
    assert_eq!(TerminatorOptions::default().letters(), "ABCDEF");
}
