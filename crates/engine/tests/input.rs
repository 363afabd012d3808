//! Input validation: every error names its culprit; repairs are reported and meshed.

mod common;
use common::run_checked;
use refinery_engine::{InputError, InputNote, Params, Point, Pslg, Refiner};

fn square() -> Pslg {
    Pslg::unit_square()
}

#[test]
fn non_finite_vertex_is_named() {
    let mut p = square();
    p.vertices[2].x = f64::INFINITY;
    match Refiner::new(&p, Params::default()) {
        Err(InputError::NonFiniteVertex { index: 2, .. }) => {}
        other => panic!("{:?}", other.err()),
    }
}

#[test]
fn out_of_range_segment_is_named() {
    let mut p = square();
    p.segments.push([1, 9]);
    let e = Refiner::new(&p, Params::default()).expect_err("error");
    assert_eq!(
        e,
        InputError::SegmentVertexOutOfRange {
            index: 4,
            vertex: 9,
            count: 4
        }
    );
    assert!(e.to_string().contains("segment 4"), "{e}");
}

#[test]
fn duplicates_are_merged_and_reported() {
    let mut p = square();
    p.vertices.push(Point::new(1.0, 1.0)); // vertex 4 duplicates vertex 2
    p.segments[2] = [4, 3];
    let (r, s) = run_checked(&p, Params::default());
    assert!(s.complete);
    assert!(r.notes().contains(&InputNote::DuplicateVertex {
        index: 4,
        same_as: 2
    }));
    assert!((r.domain_area() - 1.0).abs() < 1e-12);
}

#[test]
fn degenerate_segment_is_reported() {
    let mut p = square();
    p.segments.push([1, 1]);
    let r = Refiner::new(&p, Params::default()).expect("valid");
    assert!(r.notes().contains(&InputNote::DegenerateSegment {
        index: 4,
        vertex: 1
    }));
}

#[test]
fn crossing_segments_are_split_and_reported() {
    let mut p = square();
    // A plus sign: two interior segments crossing at right angles at the centre (all input
    // angles 90°, so Ruppert's algorithm must terminate).
    for (x, y) in [(0.2, 0.5), (0.8, 0.5), (0.5, 0.2), (0.5, 0.8)] {
        p.vertices.push(Point::new(x, y));
    }
    p.segments.push([4, 5]);
    p.segments.push([6, 7]);
    let (r, s) = run_checked(&p, Params::default());
    assert!(s.complete, "{s:?}");
    let crossing = r.notes().iter().find_map(|n| match n {
        InputNote::SegmentsCross { a, b, at } => Some((*a, *b, *at)),
        _ => None,
    });
    let (a, b, at) = crossing.expect("the crossing is reported");
    assert_eq!((a.min(b), a.max(b)), (4, 5));
    assert!(at.dist(Point::new(0.5, 0.5)) < 1e-12);
    // Four segments from the centre now, plus four boundary segments.
    assert_eq!(r.segments().len(), 8);
}

#[test]
fn vertex_on_a_segment_splits_it() {
    let mut p = square();
    p.vertices.push(Point::new(0.5, 0.0)); // on segment 0 (0,0)-(1,0)
    let (r, s) = run_checked(&p, Params::default());
    assert!(s.complete);
    assert!(r.notes().contains(&InputNote::VertexOnSegment {
        vertex: 4,
        segment: 0
    }));
}

#[test]
fn overlapping_segments_are_reported() {
    let mut p = square();
    p.vertices.push(Point::new(0.25, 0.0));
    p.vertices.push(Point::new(0.75, 0.0));
    p.segments.push([4, 5]); // lies on segment 0
    let (r, _) = run_checked(&p, Params::default());
    assert!(
        r.notes()
            .iter()
            .any(|n| matches!(n, InputNote::SegmentsOverlap { a: 0, b: 4 })),
        "{:?}",
        r.notes()
    );
}

#[test]
fn empty_domain_is_an_error() {
    // A dangling segment and loose points enclose nothing.
    let p = Pslg {
        vertices: vec![
            Point::new(0.0, 0.0),
            Point::new(1.0, 0.0),
            Point::new(0.5, 1.0),
        ],
        segments: vec![[0, 1]],
        ..Default::default()
    };
    assert_eq!(
        Refiner::new(&p, Params::default()).err(),
        Some(InputError::EmptyDomain)
    );
    // With the convex hull meshed it is fine.
    let (_, s) = run_checked(
        &p,
        Params {
            convex_hull: true,
            ..Params::default()
        },
    );
    assert!(s.complete);
}

#[test]
fn collinear_and_tiny_inputs_are_errors() {
    let p = Pslg {
        vertices: (0..5)
            .map(|i| Point::new(i as f64, 2.0 * i as f64))
            .collect(),
        ..Default::default()
    };
    assert_eq!(
        Refiner::new(&p, Params::default()).err(),
        Some(InputError::AllCollinear { count: 5 })
    );
    let p = Pslg {
        vertices: vec![Point::new(0.0, 0.0), Point::new(0.0, 0.0)],
        ..Default::default()
    };
    assert_eq!(
        Refiner::new(&p, Params::default()).err(),
        Some(InputError::TooFewVertices { count: 1 })
    );
}

#[test]
fn holes_and_regions() {
    let mut p = Pslg::square_with_hole();
    p.regions.push(refinery_engine::Region {
        at: Point::new(0.1, 0.1),
        attribute: 7.0,
        max_area: Some(0.001),
    });
    let (r, s) = run_checked(&p, Params::default());
    assert!(s.complete);
    // The hole is gone: area 1 - 0.09.
    assert!(
        (r.domain_area() - 0.91).abs() < 1e-12,
        "{}",
        r.domain_area()
    );
    let m = r.mesh();
    for t in m.triangles() {
        let [a, b, c] = m.tri_points(t);
        let area = refinery_engine::geometry::signed_area(a, b, c);
        assert_eq!(m.region_of(t), 1, "every triangle is in the region");
        assert!(area <= 0.001 + 1e-15);
    }
    // A hole outside the domain is reported, not fatal.
    let mut q = square();
    q.holes.push(Point::new(5.0, 5.0));
    let r = Refiner::new(&q, Params::default()).expect("valid");
    assert!(r
        .notes()
        .contains(&InputNote::HoleOutsideDomain { index: 0 }));
}

#[test]
fn exterior_vertices_do_not_encroach() {
    // A vertex just outside the bottom edge, inside its diametral circle: it is removed with
    // the exterior triangles (Appendix A, Line 2), so the square needs no refinement.
    let mut p = square();
    p.vertices.push(Point::new(0.5, -0.1));
    let (r, s) = run_checked(&p, Params::default());
    assert!(s.complete);
    assert_eq!(s.triangles, 2, "{s:?}");
    assert_eq!(r.steiner_count(), 0);
    // Kept exterior (the hull as boundary), the same vertex does encroach.
    let (r, _) = run_checked(
        &p,
        Params {
            keep_exterior: true,
            ..Params::default()
        },
    );
    assert!(r.steiner_count() > 0);
}

#[test]
fn bad_parameters_are_named() {
    let p = square();
    let e = Refiner::new(
        &p,
        Params {
            max_area: Some(-1.0),
            ..Params::default()
        },
    )
    .expect_err("negative area");
    assert_eq!(e, InputError::BadMaxArea { area: -1.0 });
    let e = Refiner::new(
        &p,
        Params {
            min_angle: f64::NAN,
            ..Params::default()
        },
    )
    .expect_err("NaN angle");
    assert!(matches!(e, InputError::BadMinAngle { .. }), "{e}");
    assert!(Refiner::new(
        &p,
        Params {
            min_angle: 61.0,
            ..Params::default()
        }
    )
    .is_err());
}

#[test]
fn region_attributes_and_area_bounds_reach_the_output() {
    // A square split by a segment at x = 0.5 into two regions: attribute 7 on the left
    // (no area bound), attribute 3 and a bound of 0.001 on the right.
    let p = Pslg {
        vertices: vec![
            Point::new(0.0, 0.0),
            Point::new(0.5, 0.0),
            Point::new(1.0, 0.0),
            Point::new(1.0, 1.0),
            Point::new(0.5, 1.0),
            Point::new(0.0, 1.0),
        ],
        segments: vec![[0, 1], [1, 2], [2, 3], [3, 4], [4, 5], [5, 0], [1, 4]],
        regions: vec![
            refinery_engine::Region {
                at: Point::new(0.25, 0.5),
                attribute: 7.0,
                max_area: None,
            },
            refinery_engine::Region {
                at: Point::new(0.75, 0.5),
                attribute: 3.0,
                max_area: Some(0.001),
            },
        ],
        ..Pslg::default()
    };
    let (r, s) = run_checked(&p, Params::default());
    assert!(s.complete);
    let out = refinery_engine::poly::output_mesh(&r, &p, Default::default());
    let (mut left, mut right, mut big_left) = (0, 0, 0);
    for (t, attr) in out.triangles.iter().zip(&out.attributes) {
        let pts = t.map(|i| out.points[i]);
        let cx = (pts[0].x + pts[1].x + pts[2].x) / 3.0;
        let area = refinery_engine::geometry::signed_area(pts[0], pts[1], pts[2]);
        if cx < 0.5 {
            left += 1;
            assert_eq!(*attr, 7.0, "left triangle at x = {cx}");
            big_left += usize::from(area > 0.001);
        } else {
            right += 1;
            assert_eq!(*attr, 3.0, "right triangle at x = {cx}");
            assert!(area <= 0.001 + 1e-15, "right triangle of area {area}");
        }
    }
    assert!(left > 0 && right > left, "{left} left, {right} right");
    assert!(big_left > 0, "the left region has no area bound");
}
