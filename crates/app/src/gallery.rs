//! Example PSLGs that show the paper's points, each with the settings that show it best.

use refinery_engine::{Encroachment, Params, Point, Pslg, TerminatorOptions};

/// One example: a name, a sentence, the PSLG and suggested parameters.
pub struct Example {
    pub name: &'static str,
    pub about: &'static str,
    pub pslg: Pslg,
    pub params: Params,
}

fn p(x: f64, y: f64) -> Point {
    Point::new(x, y)
}

fn base(angle: f64) -> Params {
    Params {
        min_angle: angle,
        max_steiner: Some(200_000),
        ..Params::default()
    }
}

fn terminator(angle: f64) -> Params {
    Params {
        terminator: Some(TerminatorOptions::default()),
        ..base(angle)
    }
}

fn square_box(pslg: &mut Pslg, lo: Point, hi: Point) {
    pslg.add_polygon(&[lo, p(hi.x, lo.y), hi, p(lo.x, hi.y)]);
}

/// Two segments from the origin at `deg` degrees inside a square (small angle in the domain).
fn angle_pair(deg: f64) -> Pslg {
    let mut g = Pslg::default();
    square_box(&mut g, p(-1.0, -1.0), p(1.0, 1.0));
    let o = g.vertices.len();
    g.vertices.push(p(0.0, 0.0));
    g.vertices.push(p(0.8, 0.0));
    let r = deg.to_radians();
    g.vertices.push(p(0.8 * r.cos(), 0.8 * r.sin()));
    g.segments.push([o, o + 1]);
    g.segments.push([o, o + 2]);
    g
}

/// The examples gallery.
pub fn examples() -> Vec<Example> {
    let mut out = Vec::new();

    let mut holes = Pslg::default();
    square_box(&mut holes, p(0.0, 0.0), p(1.0, 1.0));
    holes.add_polygon(&[p(0.2, 0.2), p(0.4, 0.2), p(0.4, 0.4), p(0.2, 0.4)]);
    holes.holes.push(p(0.3, 0.3));
    let c = p(0.68, 0.62);
    let ring: Vec<Point> = (0..12)
        .map(|i| {
            let t = i as f64 * std::f64::consts::TAU / 12.0;
            p(c.x + 0.17 * t.cos(), c.y + 0.17 * t.sin())
        })
        .collect();
    holes.add_polygon(&ring);
    holes.holes.push(c);
    out.push(Example {
        name: "Polygon with holes",
        about: "Ruppert's algorithm from start to finish (§3, Fig. 7).",
        pslg: holes,
        params: base(25.0),
    });

    out.push(Example {
        name: "Narrow slot",
        about: "A nonconvex domain with a narrow slot: the local feature size is small across \
                the slot, so the mesh grades down there (§3.2).",
        pslg: Pslg::polygon(&[
            p(0.0, 0.0),
            p(1.0, 0.0),
            p(1.0, 1.0),
            p(0.52, 1.0),
            p(0.52, 0.2),
            p(0.48, 0.2),
            p(0.48, 1.0),
            p(0.0, 1.0),
        ]),
        params: base(25.0),
    });

    for deg in [1.0, 5.0, 10.0] {
        out.push(Example {
            name: match deg as i32 {
                1 => "Segments at 1°",
                5 => "Segments at 5°",
                _ => "Segments at 10°",
            },
            about: "Two segments meeting at a small angle inside the domain: Ruppert's \
                    algorithm cascades (Fig. 24); the Terminator stops (§6.3).",
            pslg: angle_pair(deg),
            params: terminator(25.0),
        });
    }

    let mut three = Pslg::default();
    square_box(&mut three, p(-1.0, -1.0), p(1.0, 1.0));
    let o = three.vertices.len();
    three.vertices.extend([p(0.0, 0.0), p(0.8, 0.0)]);
    let r = 1f64.to_radians();
    three.vertices.push(p(0.8 * r.cos(), 0.8 * r.sin()));
    three.vertices.push(p(-0.8, 0.0));
    three.segments.extend([[o, o + 1], [o, o + 2], [o, o + 3]]);
    out.push(Example {
        name: "Three segments (Fig. 20)",
        about: "A 1° angle next to a 179° one: no mesh of it is free of new small angles \
                (§5); the Terminator declines the splits that would cascade.",
        pslg: three,
        params: terminator(25.0),
    });

    // Fig. 24: two segments at 30° with unmatched lengths.
    let mut mutual = Pslg::default();
    square_box(&mut mutual, p(-0.5, -0.6), p(1.5, 1.2));
    let o = mutual.vertices.len();
    let r = 30f64.to_radians();
    mutual
        .vertices
        .extend([p(0.0, 0.0), p(1.0, 0.0), p(0.62 * r.cos(), 0.62 * r.sin())]);
    mutual.segments.extend([[o, o + 1], [o, o + 2]]);
    out.push(Example {
        name: "Mutual encroachment (Fig. 24)",
        about: "Two segments of unmatched lengths at 30°: midpoints encroach on each other; \
                concentric shells (Fig. 25) end the cycle.",
        pslg: mutual,
        params: Params {
            shells: true,
            ..base(20.7)
        },
    });

    let mut fan = Pslg::default();
    square_box(&mut fan, p(-1.0, -1.0), p(1.0, 1.0));
    let o = fan.vertices.len();
    fan.vertices.push(p(0.0, 0.0));
    for i in 0..9 {
        let t = (i as f64 * 8.0).to_radians();
        let l = 0.5 + 0.05 * i as f64;
        fan.vertices.push(p(l * t.cos(), l * t.sin()));
        fan.segments.push([o, o + 1 + i]);
    }
    out.push(Example {
        name: "Fan of segments",
        about: "Nine segments 8° apart at one vertex: a subsegment cluster split as a unit \
                (Fig. 29).",
        pslg: fan,
        params: terminator(25.0),
    });

    let mut comb = Pslg::default();
    square_box(&mut comb, p(-0.2, -0.2), p(1.2, 0.4));
    let o = comb.vertices.len();
    comb.vertices.push(p(0.0, 0.0));
    comb.vertices.push(p(0.0, 0.2));
    comb.segments.push([o, o + 1]);
    for i in 0..5 {
        let y = 0.04 * i as f64;
        let k = comb.vertices.len();
        comb.vertices.push(p(0.0, y));
        comb.vertices.push(p(1.0, y));
        comb.segments.push([k, k + 1]);
    }
    out.push(Example {
        name: "Comb of long close segments",
        about: "Long segments close together: lenses and Chew's rule split fewer of them than \
                diametral circles (§4.1, §6.5).",
        pslg: comb,
        params: Params {
            encroachment: Encroachment::DiametralLens,
            ..base(25.0)
        },
    });

    let mut tip = Pslg::default();
    square_box(&mut tip, p(-1.0, -1.0), p(2.0, 1.0));
    let o = tip.vertices.len();
    tip.vertices
        .extend([p(0.0, 0.0), p(1.0, 0.0), p(1.0, 0.001)]);
    tip.segments.extend([[o, o + 1], [o + 1, o + 2]]);
    out.push(Example {
        name: "Tiny segment at a tip (Fig. 37)",
        about: "A long segment with a tiny one at its tip: graded well at 32°, poorly above \
                33° (§7.3).",
        pslg: tip,
        params: base(32.0),
    });

    // A guitar-like outline (Fig. A.3): two bulges, a waist, a neck.
    let guitar = Pslg::polygon(&guitar_outline());
    out.push(Example {
        name: "Guitar (Fig. A.3)",
        about: "Exterior triangles removed before refinement: meshing the convex hull instead \
                would create a spurious small angle at the bottom (Appendix A).",
        pslg: guitar,
        params: base(20.0),
    });
    out
}

/// A guitar-like outline, counterclockwise: a lower bulge, a waist, an upper bulge, a neck.
fn guitar_outline() -> Vec<Point> {
    let mut pts = Vec::new();
    // Lower bulge: a circle around (0.5, 0.45) of radius 0.45; the waist is where it meets
    // the upper bulge's circle.
    let lc = p(0.5, 0.45);
    let lr = 0.45;
    let steps = 20;
    // Counterclockwise from the bottom: the lower bulge's right side up to the waist.
    for i in 0..=steps {
        let deg = -90.0 + 145.0 * i as f64 / steps as f64; // -90 .. 55
        let a = deg.to_radians();
        pts.push(p(lc.x + lr * a.cos(), lc.y + lr * a.sin()));
    }
    // Upper bulge, right side: circle around (0.5, 1.12), radius 0.33, from -50° to 75°.
    let uc = p(0.5, 1.12);
    let ur = 0.33;
    for i in 0..=12 {
        let deg = -50.0 + 125.0 * i as f64 / 12.0;
        let a = deg.to_radians();
        pts.push(p(uc.x + ur * a.cos(), uc.y + ur * a.sin()));
    }
    // Neck.
    let top_r = p(
        uc.x + ur * 75f64.to_radians().cos(),
        uc.y + ur * 75f64.to_radians().sin(),
    );
    pts.push(p(top_r.x, 1.9));
    pts.push(p(2.0 * uc.x - top_r.x, 1.9));
    // Upper bulge, left side: from 105° to 230°.
    for i in 0..=12 {
        let deg = 105.0 + 125.0 * i as f64 / 12.0;
        let a = deg.to_radians();
        pts.push(p(uc.x + ur * a.cos(), uc.y + ur * a.sin()));
    }
    // Lower bulge, left side: from 125° to 270° (exclusive: the first point closes it).
    for i in 0..steps {
        let deg = 125.0 + 145.0 * i as f64 / steps as f64;
        let a = deg.to_radians();
        pts.push(p(lc.x + lr * a.cos(), lc.y + lr * a.sin()));
    }
    pts
}

/// An example's name as used in attributes and links: `Segments at 5°` → `segments-at-5`.
pub fn slug(name: &str) -> String {
    let mut out = String::new();
    for ch in name.chars() {
        if ch.is_ascii_alphanumeric() {
            out.push(ch.to_ascii_lowercase());
        } else if !out.ends_with('-') && !out.is_empty() {
            out.push('-');
        }
    }
    out.trim_end_matches('-').to_string()
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn every_example_is_valid_and_refines() {
        for ex in examples() {
            let mut r = refinery_engine::Refiner::new(&ex.pslg, ex.params.clone())
                .unwrap_or_else(|e| panic!("{}: {e}", ex.name));
            let s = r.run();
            r.check().unwrap_or_else(|e| panic!("{}: {e}", ex.name));
            assert_eq!(
                s.stop,
                refinery_engine::Stop::Converged,
                "{}: {s:?}",
                ex.name
            );
            assert!(s.triangles > 4, "{}", ex.name);
        }
    }
}
