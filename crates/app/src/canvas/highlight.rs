//! The highlight of the current event: a few plain shapes, and what they show in the engine's
//! terms (exported so tests can compare the canvas with the event).

use super::*;

/// What the highlight of the current event shows, in the engine's terms: exported through
/// `window.refinery.state()` so tests can compare it with the event.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Highlight {
    pub kind: Option<String>,
    /// The bad triangle drawn.
    pub triangle: Option<[VertexId; 3]>,
    /// The candidate point (circumcenter or off-center) drawn.
    pub candidate: Option<[f64; 2]>,
    /// A rejected vertex drawn as an open circle.
    pub rejected: Option<[f64; 2]>,
    /// Subsegments drawn as encroached, with their circle or lens.
    pub encroached: Vec<[VertexId; 2]>,
    /// Subsegments whose split was declined.
    pub declined: Vec<[VertexId; 2]>,
    pub new_vertex: Option<[f64; 2]>,
    pub deleted: Option<[f64; 2]>,
    /// Triangles of the insertion cavity drawn.
    pub cavity: usize,
    /// "circle" or "lens": the encroachment region drawn.
    pub region: Option<String>,
}

fn xy(p: Point) -> [f64; 2] {
    [p.x, p.y]
}

/// The outline of a lens of `a b`: the points that see `a b` at `apex_deg` degrees or more
/// (90 ≤ `apex_deg` < 180), bounded by two arcs through `a` and `b` of radius
/// `|ab| / (2 sin apex)` centred on the bisector. 120° is the diametral lens of §6.4 (Fig. 32:
/// radius `|ab|/sqrt3` at `|ab|/(2sqrt3)` from the segment); 180° − 2θ is Triangle's lens tied
/// to the angle bound; 90° is the diametral circle.
pub fn lens_outline(a: Point, b: Point, apex_deg: f64, n: usize) -> Vec<Point> {
    let mid = a.midpoint(b);
    let d = b.sub(a);
    let len = d.norm2().sqrt();
    if len == 0.0 {
        return vec![a];
    }
    let apex = apex_deg.clamp(90.0, 179.0).to_radians();
    let nrm = Point::new(-d.y / len, d.x / len);
    let r = len / (2.0 * apex.sin());
    let off = len / 2.0 * (-apex.cos() / apex.sin());
    // Each disk's minor arc (120°) bulges away from its centre; a to b on one, back on the
    // other, closes the lens.
    let arc = |c: Point, from: Point, to: Point, out: &mut Vec<Point>| {
        let (sf, st) = (from.sub(c), to.sub(c));
        let (tf, tt) = (sf.y.atan2(sf.x), st.y.atan2(st.x));
        let mut span = tt - tf;
        while span > std::f64::consts::PI {
            span -= std::f64::consts::TAU;
        }
        while span <= -std::f64::consts::PI {
            span += std::f64::consts::TAU;
        }
        for i in 0..n {
            let t = tf + span * i as f64 / n as f64;
            out.push(Point::new(c.x + r * t.cos(), c.y + r * t.sin()));
        }
    };
    let mut out = Vec::new();
    arc(mid.add(nrm.scale(off)), a, b, &mut out);
    arc(mid.sub(nrm.scale(off)), b, a, &mut out);
    out
}

/// Shapes that highlight the last event (few, so plain shapes are fine), and what they show.
pub fn event_shapes(r: &Refiner, ev: &Event, rect: Rect, view: &View) -> (Vec<Shape>, Highlight) {
    let mut hl = Highlight {
        kind: Some(ev.kind().to_string()),
        ..Highlight::default()
    };
    // The encroachment region drawn: the lens's apex angle, or none for the circle.
    let lens = match r.params().encroachment {
        Encroachment::DiametralLens => Some(120.0),
        Encroachment::BoundLens => {
            Some(180.0 - 2.0 * refinery_engine::geometry::lens_theta(r.params().min_angle))
        }
        _ => None,
    };
    let m = r.mesh();
    let s = |p: Point| view.to_screen(rect, p);
    let vpos = |v: VertexId| m.point(v);
    let mut out = Vec::new();
    let circle_of = |a: Point, b: Point, c: Point| -> Option<(Point, f64)> {
        let cc = refinery_engine::geometry::circumcenter(a, b, c)?;
        Some((cc, cc.dist(a)))
    };
    let tri_shape = |t: &[VertexId; 3], color: Color32| -> Option<Shape> {
        let p: Vec<Pos2> = t.iter().map(|&v| vpos(v).map(s)).collect::<Option<_>>()?;
        Some(Shape::convex_polygon(
            p,
            color,
            Stroke::new(1.5, color.to_opaque()),
        ))
    };
    // The bad triangle's circumcircle.
    let circumcircle = |t: &[VertexId; 3]| -> Option<Shape> {
        let (a, b, c) = (vpos(t[0])?, vpos(t[1])?, vpos(t[2])?);
        let (cc, rad) = circle_of(a, b, c)?;
        Some(Shape::circle_stroke(
            s(cc),
            (rad * view.scale) as f32,
            Stroke::new(1.0, colors::BAD.to_opaque()),
        ))
    };
    let seg_shape = |ends: &[VertexId; 2], color: Color32| -> Option<Shape> {
        Some(Shape::line_segment(
            [s(vpos(ends[0])?), s(vpos(ends[1])?)],
            Stroke::new(3.5, color),
        ))
    };
    let region =
        |out: &mut Vec<Shape>, hl: &mut Highlight, ends: &[VertexId; 2], color: Color32| {
            if let (Some(a), Some(b)) = (vpos(ends[0]), vpos(ends[1])) {
                if let Some(apex) = lens {
                    let pts: Vec<Pos2> = lens_outline(a, b, apex, 16).into_iter().map(s).collect();
                    out.push(Shape::closed_line(pts, Stroke::new(1.0, color)));
                    hl.region = Some("lens".into());
                } else {
                    out.push(Shape::circle_stroke(
                        s(a.midpoint(b)),
                        (a.dist(b) / 2.0 * view.scale) as f32,
                        Stroke::new(1.0, color),
                    ));
                    hl.region = Some("circle".into());
                }
            }
        };
    match ev {
        Event::InsertCircumcenter {
            tri: t, at, cavity, ..
        } => {
            for c in cavity {
                out.extend(tri_shape(c, colors::CAVITY));
            }
            hl.cavity = cavity.len();
            out.extend(circumcircle(t));
            out.push(Shape::circle_filled(s(*at), 4.0, colors::NEW_VERTEX));
            hl.triangle = Some(*t);
            hl.candidate = Some(xy(*at));
            hl.new_vertex = Some(xy(*at));
        }
        Event::RejectCircumcenter {
            tri: t,
            at,
            encroached,
            declined,
            ..
        } => {
            out.extend(tri_shape(t, colors::BAD));
            hl.triangle = Some(*t);
            for e in encroached {
                let is_declined = declined.iter().any(|d| d.subsegment == *e);
                let color = if is_declined {
                    colors::DECLINED
                } else {
                    colors::ENCROACHED
                };
                out.extend(seg_shape(&e.ends, color));
                region(&mut out, &mut hl, &e.ends, color);
                if is_declined {
                    hl.declined.push(e.ends);
                } else {
                    hl.encroached.push(e.ends);
                }
            }
            out.extend(circumcircle(t));
            out.push(Shape::circle_stroke(
                s(*at),
                4.5,
                Stroke::new(2.0, colors::REJECTED),
            ));
            hl.candidate = Some(xy(*at));
            hl.rejected = Some(xy(*at));
        }
        Event::SplitSubsegment {
            subsegment,
            at,
            cavity,
            ..
        } => {
            for c in cavity {
                out.extend(tri_shape(c, colors::CAVITY));
            }
            hl.cavity = cavity.len();
            out.extend(seg_shape(&subsegment.ends, colors::ENCROACHED));
            hl.encroached.push(subsegment.ends);
            out.push(Shape::circle_filled(s(*at), 4.0, colors::NEW_VERTEX));
            hl.new_vertex = Some(xy(*at));
        }
        Event::DeleteVertex { at, subsegment, .. } => {
            out.extend(seg_shape(&subsegment.ends, colors::ENCROACHED));
            hl.encroached.push(subsegment.ends);
            if let (Some(a), Some(b)) = (vpos(subsegment.ends[0]), vpos(subsegment.ends[1])) {
                // Deletion uses the diametral circle, whatever the encroachment rule.
                out.push(Shape::circle_stroke(
                    s(a.midpoint(b)),
                    (a.dist(b) / 2.0 * view.scale) as f32,
                    Stroke::new(1.0, colors::DELETED),
                ));
            }
            out.push(Shape::circle_stroke(
                s(*at),
                5.0,
                Stroke::new(2.0, colors::DELETED),
            ));
            hl.deleted = Some(xy(*at));
        }
        Event::DeclineSplit {
            tri: t,
            at,
            declined,
            ..
        } => {
            out.extend(tri_shape(t, colors::BAD));
            hl.triangle = Some(*t);
            for d in declined {
                out.extend(seg_shape(&d.subsegment.ends, colors::DECLINED));
                region(&mut out, &mut hl, &d.subsegment.ends, colors::DECLINED);
                hl.declined.push(d.subsegment.ends);
            }
            out.push(Shape::circle_stroke(
                s(*at),
                4.5,
                Stroke::new(2.0, colors::REJECTED),
            ));
            hl.candidate = Some(xy(*at));
            hl.rejected = Some(xy(*at));
        }
        Event::FillCorner { at, .. } => {
            out.push(Shape::circle_filled(s(*at), 4.0, colors::NEW_VERTEX));
            hl.new_vertex = Some(xy(*at));
        }
        Event::Coarsen { at, cavity, .. } => {
            // The star the vertex had, and the vertex itself, marked as deleted.
            for c in cavity {
                out.extend(tri_shape(c, colors::CAVITY));
            }
            hl.cavity = cavity.len();
            out.push(Shape::circle_stroke(
                s(*at),
                5.0,
                Stroke::new(2.0, colors::DELETED),
            ));
            hl.deleted = Some(xy(*at));
        }
        Event::Unsplittable { .. } | Event::Finished(_) => {}
    }
    (out, hl)
}

#[cfg(test)]
mod test {
    use super::*;

    /// The angle at `p` between `a` and `b`, in degrees.
    fn seen(a: Point, b: Point, p: Point) -> f64 {
        let (u, v) = (a.sub(p), b.sub(p));
        (u.dot(v) / (u.norm2() * v.norm2()).sqrt())
            .clamp(-1.0, 1.0)
            .acos()
            .to_degrees()
    }

    #[test]
    fn a_lens_outline_sees_its_subsegment_at_the_apex_angle() {
        let (a, b) = (Point::new(0.3, -0.2), Point::new(2.1, 0.9));
        for apex in [90.0, 120.0, 130.0, 160.0] {
            let pts = lens_outline(a, b, apex, 16);
            assert_eq!(pts.len(), 32);
            let mut sides = (0, 0);
            for p in pts.iter().filter(|p| p.dist(a) > 1e-9 && p.dist(b) > 1e-9) {
                let s = seen(a, b, *p);
                assert!((s - apex).abs() < 1e-6, "apex {apex}: a point sees {s}");
                if refinery_engine::geometry::orient2d(a, b, *p) > 0.0 {
                    sides.0 += 1;
                } else {
                    sides.1 += 1;
                }
            }
            assert!(
                sides.0 >= 14 && sides.1 >= 14,
                "apex {apex}: both arcs {sides:?}"
            );
        }
    }
}
