//! Holes by nesting (`refinery_engine::faces`), with geometry computed here: nested squares
//! alternate between material and hole, a crack changes nothing, and a flip toggles a face.

use refinery_engine::faces::{faces, flip, holes_by_nesting};
use refinery_engine::{Point, Pslg};

fn square(p: &mut Pslg, c: f64, r: f64) {
    p.add_polygon(&[
        Point::new(c - r, c - r),
        Point::new(c + r, c - r),
        Point::new(c + r, c + r),
        Point::new(c - r, c + r),
    ]);
}

fn inside(q: Point, c: f64, r: f64) -> bool {
    (q.x - c).abs() < r && (q.y - c).abs() < r
}

#[test]
fn nested_squares_alternate_and_a_crack_changes_nothing() {
    let mut p = Pslg::default();
    for r in [4.0, 3.0, 2.0, 1.0] {
        square(&mut p, 0.0, r);
    }
    // A crack inside the outermost ring: a segment with the same face on both sides.
    let a = p.vertices.len();
    p.vertices.push(Point::new(-3.8, -3.5));
    p.vertices.push(Point::new(-3.2, -3.5));
    p.segments.push([a, a + 1]);
    let f = faces(&p).expect("faces");
    assert_eq!(f.len(), 4, "four faces: {f:?}");
    for face in &f {
        // Depth from the geometry: how many of the squares hold the face's point.
        let depth = [4.0, 3.0, 2.0, 1.0]
            .iter()
            .filter(|&&r| inside(face.at, 0.0, r))
            .count();
        assert_eq!(face.depth as usize, depth, "{face:?}");
    }
    let holes = holes_by_nesting(&p).expect("holes");
    assert_eq!(holes.len(), 2);
    for h in holes {
        let depth = [4.0, 3.0, 2.0, 1.0]
            .iter()
            .filter(|&&r| inside(h, 0.0, r))
            .count();
        assert_eq!(depth % 2, 0, "a hole point at depth {depth}: {h:?}");
    }
}

#[test]
fn a_flip_places_a_hole_then_takes_the_faces_holes_away() {
    let mut p = Pslg::default();
    square(&mut p, 0.0, 2.0);
    square(&mut p, 0.0, 1.0);
    p.holes = flip(&p, Point::new(0.5, 0.2)).expect("flip");
    assert_eq!(p.holes, vec![Point::new(0.5, 0.2)]);
    // Another point of the same face: the face's hole goes.
    p.holes = flip(&p, Point::new(-0.5, -0.5)).expect("flip");
    assert!(p.holes.is_empty());
    // The ring's face is another face: its own hole.
    p.holes = flip(&p, Point::new(0.5, 0.2)).expect("flip");
    p.holes = flip(&p, Point::new(1.5, 1.5)).expect("flip");
    assert_eq!(p.holes.len(), 2);
}

#[test]
fn the_outline_heals_rounding_a_crossing_left_between_nearly_coincident_segments() {
    use refinery_engine::faces::{heal, rounding_width};
    // A vertex 4 ulps off the segment (0,0)-(60,30) at its midpoint, and one a ulp from its
    // end: the segment is split at the first, the second merged into the end.
    let mid = Point::new(30.0, 15.0 + 32.0 * f64::EPSILON);
    let near_end = Point::new(60.0 + 60.0 * f64::EPSILON, 30.0);
    let mut p = Pslg {
        vertices: vec![
            Point::new(0.0, 0.0),
            Point::new(60.0, 30.0),
            mid,
            near_end,
            Point::new(30.0, 40.0),
        ],
        segments: vec![[0, 1], [2, 4], [3, 4]],
        segment_markers: vec![7, 8, 9],
        ..Default::default()
    };
    let w = rounding_width(&p.vertices);
    assert!(w > 0.0 && w < 1e-12, "{w}");
    assert!(heal(&mut p, w) >= 2);
    assert_eq!(p.vertices.len(), 4, "{:?}", p.vertices);
    let mut segs: Vec<([u64; 2], [u64; 2], i32)> = p
        .segments
        .iter()
        .zip(&p.segment_markers)
        .map(|(s, &m)| {
            let (a, b) = (p.vertices[s[0]], p.vertices[s[1]]);
            (
                [a.x.to_bits(), a.y.to_bits()],
                [b.x.to_bits(), b.y.to_bits()],
                m,
            )
        })
        .collect();
    segs.sort();
    // (0,0)-mid and mid-(60,30) with the segment's marker, mid-(30,40) and (60,30)-(30,40).
    assert_eq!(segs.len(), 4, "{segs:?}");
    assert_eq!(segs.iter().filter(|s| s.2 == 7).count(), 2, "{segs:?}");
    assert_eq!(segs.iter().filter(|s| s.2 == 9).count(), 1, "{segs:?}");
}
