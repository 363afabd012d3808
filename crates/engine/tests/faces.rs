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
