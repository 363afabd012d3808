//! Off-centers (Üngör, as Triangle 1.6 places them): every off-center the engine inserts lies
//! on the perpendicular bisector of its triangle's shortest edge pq, on the triangle's side,
//! at 0.475·cot(θ/2)·|pq| from the edge's midpoint (Triangle's `offconstant`, computed with
//! cos θ), and is nearer to p than the circumcenter. Checked from the event stream and the
//! vertices' coordinates, not from the engine's own geometry.

mod common;

use refinery_engine::{Event, Params, Refiner};

#[test]
fn off_centers_sit_on_the_bisector_at_triangles_distance() {
    let mut total = 0;
    for (case, angle) in [
        ("annulus_64", 30.0),
        ("random_smooth_1000", 25.0),
        ("swiss_cheese_12", 33.0),
        ("spiral_polygon", 20.0),
    ] {
        let p = common::case(case);
        let params = Params {
            min_angle: angle,
            offcenter: true,
            max_steiner: Some(200_000),
            ..Params::default()
        };
        let mut r = Refiner::new(&p, params).expect("valid case");
        let mut events = Vec::new();
        loop {
            let ev = r.step();
            if matches!(ev, Event::Finished(_)) {
                break;
            }
            events.push(ev);
        }
        // Vertex ids are never reused: the final mesh knows the point of every vertex.
        let m = r.mesh();
        let k = 0.475 / (angle.to_radians() / 2.0).tan();
        let mut seen = 0;
        for ev in &events {
            let Event::InsertCircumcenter {
                tri,
                at,
                offcenter: true,
                ..
            } = ev
            else {
                continue;
            };
            seen += 1;
            let v = tri.map(|x| m.pt(x));
            // The shortest edge, p -> q in the triangle's (counterclockwise) order.
            let len = |i: usize| v[i].dist(v[(i + 1) % 3]);
            let i = (0..3)
                .min_by(|&a, &b| len(a).total_cmp(&len(b)))
                .expect("three edges");
            let (p0, q0) = (v[i], v[(i + 1) % 3]);
            let l = p0.dist(q0);
            let mid = p0.midpoint(q0);
            let (dx, dy) = ((q0.x - p0.x) / l, (q0.y - p0.y) / l);
            // Components of at - mid along pq and along its left normal (-dy, dx).
            let (ux, uy) = (at.x - mid.x, at.y - mid.y);
            let along = ux * dx + uy * dy;
            let normal = -ux * dy + uy * dx;
            let tol = 1e-9 * l.max(1e-300);
            assert!(
                along.abs() <= tol,
                "{case}: off-center {at:?} is off the bisector by {along}"
            );
            assert!(
                (normal - k * l).abs() <= 1e-9 * l,
                "{case}: off-center at {:.6}|pq| from the midpoint, Triangle's is {k:.6}|pq|",
                normal / l
            );
            let cc = refinery_engine::geometry::circumcenter(v[0], v[1], v[2]).expect("proper");
            assert!(
                at.dist(p0) < cc.dist(p0),
                "{case}: the off-center is not nearer than the circumcenter"
            );
        }
        total += seen;
    }
    assert!(total >= 50, "only {total} off-centers were inserted");
}
