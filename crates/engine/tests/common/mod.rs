//! Shared helpers of the engine's integration tests: a seeded RNG, random PSLGs whose input
//! angles are all at least 60° (the hypothesis of Theorem 4), and a checked run.
#![allow(dead_code)]

use refinery_engine::{Event, Params, Point, Pslg, Refiner, Summary};

/// SplitMix64: small, seeded, deterministic.
pub struct Rng(pub u64);
impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    pub fn f(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.f()
    }
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n as u64) as usize
    }
}

/// The angle at `b` between `a` and `c`, in degrees (0..180).
pub fn angle_at(a: Point, b: Point, c: Point) -> f64 {
    let u = a.sub(b);
    let v = c.sub(b);
    (u.x * v.y - u.y * v.x).abs().atan2(u.dot(v)).to_degrees()
}

/// A polygon around `c` with `n` vertices at sorted random angles and radii in
/// `[r*(1-wobble), r]`, retried until every corner is at least 60° (reflex corners count by
/// their exterior angle).
pub fn random_polygon(rng: &mut Rng, c: Point, r: f64, n: usize, wobble: f64) -> Vec<Point> {
    loop {
        let mut angs: Vec<f64> = (0..n)
            .map(|_| rng.range(0.0, std::f64::consts::TAU))
            .collect();
        angs.sort_by(f64::total_cmp);
        let pts: Vec<Point> = angs
            .iter()
            .map(|&t| {
                let rr = r * (1.0 - wobble * rng.f());
                Point::new(c.x + rr * t.cos(), c.y + rr * t.sin())
            })
            .collect();
        let ok = (0..n).all(|i| {
            let a = pts[(i + n - 1) % n];
            let b = pts[i];
            let d = pts[(i + 1) % n];
            let ang = angle_at(a, b, d);
            ang >= 61.0 && a.dist(b) > r * 0.05
        });
        if ok {
            return pts;
        }
    }
}

/// Does the polygon (counterclockwise) contain the disk of radius `rad` around `o`? (Every
/// edge has `o` on its left at a distance of at least `rad`.)
pub fn contains_disk(poly: &[Point], o: Point, rad: f64) -> bool {
    let n = poly.len();
    (0..n).all(|i| {
        let (a, b) = (poly[i], poly[(i + 1) % n]);
        let d = b.sub(a);
        let cross = d.x * (o.y - a.y) - d.y * (o.x - a.x);
        cross > 0.0 && cross / d.norm2().sqrt() >= rad
    })
}

/// A random polygon around `o` that leaves a disk of radius `rad` free around it.
fn polygon_around(rng: &mut Rng, o: Point, r: f64, n: usize, wobble: f64, rad: f64) -> Vec<Point> {
    loop {
        let poly = random_polygon(rng, o, r, n, wobble);
        if contains_disk(&poly, o, rad) {
            return poly;
        }
    }
}

/// Kinds of random PSLG for the property tests.
#[derive(Clone, Copy, Debug)]
pub enum Kind {
    Convex,
    Nonconvex,
    WithHole,
    WithDangling,
    NearCollinear,
}

pub const KINDS: [Kind; 5] = [
    Kind::Convex,
    Kind::Nonconvex,
    Kind::WithHole,
    Kind::WithDangling,
    Kind::NearCollinear,
];

pub fn random_pslg(rng: &mut Rng, kind: Kind) -> Pslg {
    let o = Point::new(rng.range(-10.0, 10.0), rng.range(-10.0, 10.0));
    let r = rng.range(0.5, 5.0);
    match kind {
        Kind::Convex => {
            let n = 4 + rng.below(6); // a triangle cannot have all angles above 60°
            Pslg::polygon(&random_polygon(rng, o, r, n, 0.0))
        }
        Kind::Nonconvex => {
            let n = 6 + rng.below(8);
            Pslg::polygon(&random_polygon(rng, o, r, n, 0.45))
        }
        Kind::WithHole => {
            let n = 5 + rng.below(5);
            let mut p = Pslg::polygon(&polygon_around(rng, o, r, n, 0.1, 0.4 * r));
            let nh = 4 + rng.below(4);
            let h = random_polygon(rng, o, r * 0.3, nh, 0.0);
            p.add_polygon(&h);
            p.holes.push(o);
            p
        }
        Kind::WithDangling => {
            let n = 4 + rng.below(5);
            let mut p = Pslg::polygon(&polygon_around(rng, o, r, n, 0.05, 0.4 * r));
            // A free-floating interior segment (no shared vertex, so no small input angle).
            let t = rng.range(0.0, std::f64::consts::PI);
            let l = r * rng.range(0.1, 0.35);
            let a = p.vertices.len();
            p.vertices
                .push(Point::new(o.x - l * t.cos(), o.y - l * t.sin()));
            p.vertices
                .push(Point::new(o.x + l * t.cos(), o.y + l * t.sin()));
            p.segments.push([a, a + 1]);
            p
        }
        Kind::NearCollinear => {
            // A rectangle whose bottom edge is a chain of nearly collinear vertices.
            let w = r;
            let h = r * rng.range(0.3, 1.0);
            let k = 3 + rng.below(8);
            let mut pts = Vec::new();
            for i in 0..=k {
                let x = o.x + w * i as f64 / k as f64;
                let dy = if i == 0 || i == k {
                    0.0
                } else {
                    rng.range(-1e-9, 1e-9) * w
                };
                pts.push(Point::new(x, o.y + dy));
            }
            pts.push(Point::new(o.x + w, o.y + h));
            pts.push(Point::new(o.x, o.y + h));
            Pslg::polygon(&pts)
        }
    }
}

/// Runs to the end, calling `check()` after every step while the mesh is small (up to
/// `EVERY_STEP_UP_TO` triangles), then every 1000 steps, and at the end.
pub fn run_checked(p: &Pslg, params: Params) -> (Refiner, Summary) {
    const EVERY_STEP_UP_TO: usize = 3000;
    let mut r = Refiner::new(p, params).expect("valid input");
    if let Err(e) = r.check() {
        panic!("initial mesh invalid: {e}");
    }
    loop {
        let ev = r.step();
        let last = matches!(ev, Event::Finished(_));
        if last || r.mesh().num_triangles() <= EVERY_STEP_UP_TO || r.steps().is_multiple_of(1000) {
            if let Err(e) = r.check() {
                panic!("after step {} ({}): {e}", r.steps(), ev.describe());
            }
        }
        if let Event::Finished(s) = ev {
            return (r, s);
        }
    }
}

/// `../shared/cases/` beside the checkout.
pub fn cases_dir() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../../shared/cases")
}

/// One shared case by name (without `.poly`).
pub fn case(name: &str) -> Pslg {
    let path = cases_dir().join(format!("{name}.poly"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    refinery_engine::poly::parse_poly(&text, None)
        .unwrap_or_else(|e| panic!("{name}: {e}"))
        .pslg
}

/// Refines to the end and checks the final mesh; returns the refiner and its summary.
pub fn refine(p: &Pslg, params: Params) -> (Refiner, Summary) {
    let mut r = Refiner::new(p, params).expect("valid input");
    let s = r.run();
    if let Err(e) = r.check() {
        panic!("final mesh invalid: {e}");
    }
    (r, s)
}
