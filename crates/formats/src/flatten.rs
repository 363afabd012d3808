//! Curves to polylines: every point returned lies on the curve (up to rounding), and the
//! chords between them stay within `tol` of it.

use refinery_engine::Point;
use std::f64::consts::TAU;

/// Segments needed for a polynomial curve whose control polygon has second differences of
/// at most `m` (Wang's bound: `d(d-1)/8 · m / n² ≤ tol`).
fn pieces(m: f64, degree: f64, tol: f64) -> usize {
    let n = (degree * (degree - 1.0) / 8.0 * m / tol).sqrt().ceil();
    if n.is_finite() {
        (n as usize).clamp(1, 4096)
    } else {
        1
    }
}

fn norm(x: f64, y: f64) -> f64 {
    (x * x + y * y).sqrt()
}

/// A quadratic Bézier from `a` (not included) through control `b` to `c`.
pub fn quad(a: Point, b: Point, c: Point, tol: f64, out: &mut Vec<Point>) {
    let m = norm(a.x - 2.0 * b.x + c.x, a.y - 2.0 * b.y + c.y);
    let n = pieces(m, 2.0, tol);
    for i in 1..=n {
        let t = i as f64 / n as f64;
        let s = 1.0 - t;
        out.push(Point::new(
            s * s * a.x + 2.0 * s * t * b.x + t * t * c.x,
            s * s * a.y + 2.0 * s * t * b.y + t * t * c.y,
        ));
    }
}

/// A cubic Bézier from `a` (not included) to `d`.
pub fn cubic(a: Point, b: Point, c: Point, d: Point, tol: f64, out: &mut Vec<Point>) {
    let m = norm(a.x - 2.0 * b.x + c.x, a.y - 2.0 * b.y + c.y)
        .max(norm(b.x - 2.0 * c.x + d.x, b.y - 2.0 * c.y + d.y));
    let n = pieces(m, 3.0, tol);
    for i in 1..=n {
        let t = i as f64 / n as f64;
        let s = 1.0 - t;
        let (k0, k1, k2, k3) = (s * s * s, 3.0 * s * s * t, 3.0 * s * t * t, t * t * t);
        out.push(Point::new(
            k0 * a.x + k1 * b.x + k2 * c.x + k3 * d.x,
            k0 * a.y + k1 * b.y + k2 * c.y + k3 * d.y,
        ));
    }
}

/// Pieces for an arc of radius `r` turning through `sweep` radians: sagitta ≤ tol, and never
/// more than 45° a piece (an arc smaller than the tolerance keeps its shape: a tiny circle
/// is an octagon, not a chord).
fn arc_pieces(r: f64, sweep: f64, tol: f64) -> usize {
    let least = (sweep.abs() / std::f64::consts::FRAC_PI_4).ceil().max(1.0);
    let r = r.abs();
    let by_tol = if r <= tol || !r.is_finite() {
        1.0
    } else {
        let step = 2.0 * (1.0 - tol / r).clamp(-1.0, 1.0).acos();
        (sweep.abs() / step.max(1e-9)).ceil()
    };
    let n = by_tol.max(least);
    if n.is_finite() {
        (n as usize).clamp(1, 4096)
    } else {
        1
    }
}

/// An elliptical arc: centre `c`, semi-axis vectors `u` (major) and `v`, parameter from `t0`
/// (not included) through `sweep` radians (counterclockwise if positive).
pub fn ellipse(c: Point, u: Point, v: Point, t0: f64, sweep: f64, tol: f64, out: &mut Vec<Point>) {
    let r = norm(u.x, u.y).max(norm(v.x, v.y));
    let n = arc_pieces(r, sweep, tol);
    for i in 1..=n {
        let t = t0 + sweep * i as f64 / n as f64;
        let (s, k) = t.sin_cos();
        out.push(Point::new(c.x + k * u.x + s * v.x, c.y + k * u.y + s * v.y));
    }
}

/// A whole ellipse (or circle) as a closed ring, starting at parameter 0.
pub fn full_ellipse(c: Point, u: Point, v: Point, tol: f64) -> Vec<Point> {
    let mut out = vec![Point::new(c.x + u.x, c.y + u.y)];
    ellipse(c, u, v, 0.0, TAU, tol, &mut out);
    out.pop(); // the last point is the first again
    if out.len() < 3 {
        // A circle smaller than the tolerance still needs a face.
        out.clear();
        for k in 0..3 {
            let t = TAU * k as f64 / 3.0;
            out.push(Point::new(
                c.x + t.cos() * u.x + t.sin() * v.x,
                c.y + t.cos() * u.y + t.sin() * v.y,
            ));
        }
    }
    out
}

/// A DXF bulge: the arc from `a` (not included) to `b` whose included angle is
/// `4·atan(bulge)`, counterclockwise for a positive bulge.
pub fn bulge(a: Point, b: Point, bulge: f64, tol: f64, out: &mut Vec<Point>) {
    if bulge == 0.0 || !bulge.is_finite() {
        out.push(b);
        return;
    }
    let theta = 4.0 * bulge.atan();
    let (dx, dy) = (b.x - a.x, b.y - a.y);
    let chord = norm(dx, dy);
    if chord == 0.0 {
        return;
    }
    let r = chord / (2.0 * (theta / 2.0).sin());
    // Centre: from the chord's midpoint, along the left normal, by r·cos(θ/2).
    let h = r * (theta / 2.0).cos();
    let (mx, my) = ((a.x + b.x) / 2.0, (a.y + b.y) / 2.0);
    let (nx, ny) = (-dy / chord, dx / chord);
    let c = Point::new(mx + nx * h, my + ny * h);
    let t0 = (a.y - c.y).atan2(a.x - c.x);
    let rr = norm(a.x - c.x, a.y - c.y);
    let n = arc_pieces(rr, theta, tol);
    for i in 1..n {
        let t = t0 + theta * i as f64 / n as f64;
        out.push(Point::new(c.x + rr * t.cos(), c.y + rr * t.sin()));
    }
    out.push(b);
}

/// A B-spline of `degree` with `knots`, control points and optional weights (rational), from
/// its start (included) to its end, flattened span by span.
pub fn bspline(
    degree: usize,
    knots: &[f64],
    ctrl: &[Point],
    weights: &[f64],
    tol: f64,
) -> Vec<Point> {
    let n = ctrl.len();
    // A degree beyond any CAD program's (they stop at 11 or so), knots of the wrong number or
    // decreasing: the control polygon stands for the curve.
    if n == 0
        || degree == 0
        || degree > 25
        || knots.len() != n.saturating_add(degree).saturating_add(1)
        || knots
            .windows(2)
            .any(|k| k[0].partial_cmp(&k[1]) != Some(std::cmp::Ordering::Less) && k[0] != k[1])
    {
        return ctrl.to_vec();
    }
    let w = |i: usize| weights.get(i).copied().filter(|w| *w > 0.0).unwrap_or(1.0);
    let eval = |t: f64, span: usize| -> Point {
        // de Boor in homogeneous coordinates.
        let mut d: Vec<(f64, f64, f64)> = (0..=degree)
            .map(|j| {
                let i = span + j - degree;
                let wi = w(i);
                (ctrl[i].x * wi, ctrl[i].y * wi, wi)
            })
            .collect();
        for r in 1..=degree {
            for j in (r..=degree).rev() {
                let i = span + j - degree;
                let den = knots[i + degree + 1 - r] - knots[i];
                let a = if den == 0.0 {
                    0.0
                } else {
                    (t - knots[i]) / den
                };
                d[j] = (
                    (1.0 - a) * d[j - 1].0 + a * d[j].0,
                    (1.0 - a) * d[j - 1].1 + a * d[j].1,
                    (1.0 - a) * d[j - 1].2 + a * d[j].2,
                );
            }
        }
        let (x, y, h) = d[degree];
        Point::new(x / h, y / h)
    };
    let mut out = Vec::new();
    for span in degree..n {
        let (k0, k1) = (knots[span], knots[span + 1]);
        if k1 <= k0 {
            continue;
        }
        let m = (span - degree..span - 1)
            .map(|i| {
                norm(
                    ctrl[i].x - 2.0 * ctrl[i + 1].x + ctrl[i + 2].x,
                    ctrl[i].y - 2.0 * ctrl[i + 1].y + ctrl[i + 2].y,
                )
            })
            .fold(0.0, f64::max);
        let pcs = pieces(m, degree as f64, tol);
        if out.is_empty() {
            out.push(eval(k0, span));
        }
        for i in 1..=pcs {
            out.push(eval(k0 + (k1 - k0) * i as f64 / pcs as f64, span));
        }
    }
    out
}
