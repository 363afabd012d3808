//! Geometric primitives: exact predicates (Shewchuk's adaptive predicates through the
//! `robust` crate, the same ones spade uses), circumcenters, and the encroachment tests of
//! Appendix A (diametral circles and diametral lenses, Fig. A.4).

use serde::{Deserialize, Serialize};

/// A point in the plane.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
pub struct Point {
    pub x: f64,
    pub y: f64,
}

impl Point {
    pub const fn new(x: f64, y: f64) -> Self {
        Point { x, y }
    }
    #[inline]
    #[allow(clippy::should_implement_trait)]
    pub fn sub(self, o: Point) -> Point {
        Point::new(self.x - o.x, self.y - o.y)
    }
    #[inline]
    #[allow(clippy::should_implement_trait)]
    pub fn add(self, o: Point) -> Point {
        Point::new(self.x + o.x, self.y + o.y)
    }
    #[inline]
    pub fn scale(self, s: f64) -> Point {
        Point::new(self.x * s, self.y * s)
    }
    #[inline]
    pub fn dot(self, o: Point) -> f64 {
        self.x * o.x + self.y * o.y
    }
    #[inline]
    pub fn norm2(self) -> f64 {
        self.dot(self)
    }
    #[inline]
    pub fn dist2(self, o: Point) -> f64 {
        self.sub(o).norm2()
    }
    #[inline]
    pub fn dist(self, o: Point) -> f64 {
        self.dist2(o).sqrt()
    }
    #[inline]
    pub fn midpoint(self, o: Point) -> Point {
        Point::new(0.5 * (self.x + o.x), 0.5 * (self.y + o.y))
    }
    pub fn is_finite(self) -> bool {
        self.x.is_finite() && self.y.is_finite()
    }
}

#[inline]
fn coord(p: Point) -> robust::Coord<f64> {
    robust::Coord { x: p.x, y: p.y }
}

/// Exact orientation: positive if `a, b, c` are counterclockwise, negative if clockwise,
/// zero if collinear. The sign is exact; the magnitude is an approximation of twice the area.
#[inline]
pub fn orient2d(a: Point, b: Point, c: Point) -> f64 {
    robust::orient2d(coord(a), coord(b), coord(c))
}

/// Exact in-circle test: positive if `d` lies strictly inside the circle through the
/// counterclockwise triangle `a, b, c`, zero if on it, negative outside.
#[inline]
pub fn incircle(a: Point, b: Point, c: Point, d: Point) -> f64 {
    robust::incircle(coord(a), coord(b), coord(c), coord(d))
}

/// The circumcenter of triangle `a, b, c`, computed relative to `a` to keep the rounding
/// error proportional to the triangle's size rather than to its coordinates (as Triangle
/// does). Returns `None` for a degenerate (collinear) triangle.
pub fn circumcenter(a: Point, b: Point, c: Point) -> Option<Point> {
    let d = b.sub(a);
    let e = c.sub(a);
    // Twice the signed area, exactly signed.
    let den = orient2d(a, b, c);
    if den == 0.0 || !den.is_finite() {
        return None;
    }
    let dl = d.norm2();
    let el = e.norm2();
    let inv = 0.5 / den;
    let ox = (e.y * dl - d.y * el) * inv;
    let oy = (d.x * el - e.x * dl) * inv;
    let p = Point::new(a.x + ox, a.y + oy);
    if p.is_finite() {
        Some(p)
    } else {
        None
    }
}

/// Squared lengths of the three edges of a triangle, `[|ab|², |bc|², |ca|²]`.
#[inline]
pub fn edge_lengths2(a: Point, b: Point, c: Point) -> [f64; 3] {
    [a.dist2(b), b.dist2(c), c.dist2(a)]
}

/// Area of the triangle (positive if counterclockwise).
#[inline]
pub fn signed_area(a: Point, b: Point, c: Point) -> f64 {
    0.5 * ((b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x))
}

/// Shape measures of a triangle used by the refinement rules.
#[derive(Clone, Copy, Debug)]
pub struct TriShape {
    /// Circumradius-to-shortest-edge ratio (§3.1). `f64::INFINITY` for a degenerate triangle.
    pub ratio: f64,
    /// Length of the shortest edge.
    pub shortest: f64,
    /// Index (0, 1, 2) of the shortest edge: edge k runs from vertex k to vertex k+1.
    pub shortest_edge: usize,
    pub area: f64,
}

/// Computes the circumradius-to-shortest-edge ratio and friends. The ratio relates to the
/// smallest angle θ by `ratio = 1 / (2 sin θ)` (§3.1).
pub fn tri_shape(a: Point, b: Point, c: Point) -> TriShape {
    let l = edge_lengths2(a, b, c);
    let mut k = 0;
    if l[1] < l[k] {
        k = 1;
    }
    if l[2] < l[k] {
        k = 2;
    }
    let area = signed_area(a, b, c);
    // R = |ab||bc||ca| / (4 area)  =>  R / lmin = sqrt(product of the two other) / (4 area)
    let ratio = if area > 0.0 {
        let others = l[(k + 1) % 3] * l[(k + 2) % 3];
        others.sqrt() / (4.0 * area)
    } else {
        f64::INFINITY
    };
    TriShape {
        ratio,
        shortest: l[k].sqrt(),
        shortest_edge: k,
        area,
    }
}

/// The smallest angle of a triangle, in degrees.
pub fn min_angle_deg(a: Point, b: Point, c: Point) -> f64 {
    let [x, y, z] = angles_deg(a, b, c);
    x.min(y).min(z)
}

/// The three angles (at `a`, `b`, `c`) in degrees.
pub fn angles_deg(a: Point, b: Point, c: Point) -> [f64; 3] {
    fn ang(p: Point, q: Point, r: Point) -> f64 {
        let u = q.sub(p);
        let v = r.sub(p);
        let cross = u.x * v.y - u.y * v.x;
        cross.abs().atan2(u.dot(v)).to_degrees()
    }
    [ang(a, b, c), ang(b, c, a), ang(c, a, b)]
}

/// The squared distance from `p` to the closed segment `a b`.
pub fn segment_distance2(a: Point, b: Point, p: Point) -> f64 {
    let ab = b.sub(a);
    let l = ab.norm2();
    if l == 0.0 {
        return a.dist2(p);
    }
    let t = (p.sub(a).dot(ab) / l).clamp(0.0, 1.0);
    a.add(ab.scale(t)).dist2(p)
}

/// The distance from `p` to the closed segment `a b`.
pub fn segment_distance(a: Point, b: Point, p: Point) -> f64 {
    segment_distance2(a, b, p).sqrt()
}

/// The circumradius-to-shortest-edge bound B for a minimum angle θ: B = 1 / (2 sin θ) (§3.3).
pub fn ratio_bound_for_angle(theta_deg: f64) -> f64 {
    let s = theta_deg.to_radians().sin();
    if s <= 0.0 {
        f64::INFINITY
    } else {
        1.0 / (2.0 * s)
    }
}

/// Which region around a subsegment counts as "encroached" (§3.1, §6.4).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum Encroachment {
    /// Ruppert's diametral circle: a vertex encroaches if it sees the subsegment at 90° or
    /// more (Appendix A: `(x - w)·(y - w) ≤ 0`).
    #[default]
    DiametralCircle,
    /// The diametral circle without its boundary: a vertex encroaches only strictly inside
    /// (`(x - w)·(y - w) < 0`). What a conforming Delaunay triangulation needs — a vertex on
    /// the circle leaves the subsegment Delaunay — and what Triangle's `-D` tests (a square
    /// with a square hole: 12 triangles, where the closed circle splits on to 24).
    OpenCircle,
    /// The diametral lens of §6.4, Fig. 32: encroached at 120° or more
    /// (`(x - w)·(y - w) ≤ -|xw||yw|/2`). Free vertices in the diametral circle are deleted
    /// before the split.
    DiametralLens,
    /// The lens tied to the angle bound, as Triangle 1.6 tests encroachment: a vertex
    /// encroaches when it sees the subsegment at 180° − 2θ or more (θ the angle bound, at most
    /// 45°, the circle; 30° gives the diametral lens of §6.4). Free vertices in the
    /// diametral circle are deleted before the split, as with lenses. Beyond the paper.
    BoundLens,
    /// Chew's second algorithm (§4.1): no vertex encroaches by lying near a subsegment; a
    /// subsegment is encroached only when a skinny triangle and its circumcenter lie on
    /// opposite sides of it (found by the walk toward the circumcenter), or the circumcenter
    /// lies on it. Free vertices in the diametral circle are deleted before the split.
    Chew,
}

impl Encroachment {
    /// Free vertices in the diametral circle are deleted before a split (§4.1, §6.4).
    pub fn deletes(self) -> bool {
        !matches!(
            self,
            Encroachment::DiametralCircle | Encroachment::OpenCircle
        )
    }
}

/// Does `w` encroach upon the subsegment `x y` under the given rule? (Appendix A, Fig. A.4.)
/// A point exactly on the open subsegment always encroaches (it sees it at 180°).
#[inline]
pub fn encroaches(rule: Encroachment, x: Point, y: Point, w: Point) -> bool {
    encroaches_at(rule, bound_lens_cos2(30.0), x, y, w)
}

/// [`encroaches`] with [`Encroachment::BoundLens`]'s constant `lens_cos2` =
/// [`bound_lens_cos2`] of the angle bound (computed once per run, not per test).
#[inline]
pub fn encroaches_at(rule: Encroachment, lens_cos2: f64, x: Point, y: Point, w: Point) -> bool {
    let u = x.sub(w);
    let v = y.sub(w);
    let d = u.dot(v);
    match rule {
        Encroachment::BoundLens => {
            if d > 0.0 {
                return false;
            }
            // The angle at w is at least 180° − 2θ  <=>  cos ≤ −cos 2θ  <=>
            // d² ≥ cos²(2θ)|u|²|v|²  (d ≤ 0, cos 2θ ≥ 0 for θ ≤ 45°).
            d * d >= lens_cos2 * u.norm2() * v.norm2()
        }
        Encroachment::DiametralCircle => d <= 0.0,
        Encroachment::OpenCircle => d < 0.0,
        Encroachment::DiametralLens => {
            if d > 0.0 {
                return false;
            }
            // d ≤ -|u||v|/2  <=>  4 d² ≥ |u|²|v|²  (d ≤ 0)
            4.0 * d * d >= u.norm2() * v.norm2()
        }
        // Only a point on the open subsegment itself.
        Encroachment::Chew => d < 0.0 && orient2d(x, y, w) == 0.0,
    }
}

/// The angle bound [`Encroachment::BoundLens`] uses: θ itself, as Triangle 1.6 (its lens
/// is 180° − 2θ), up to 45°, where the lens is the diametral circle; above 45° Triangle's
/// formula would narrow the region again (to the angle 2θ), so 45° is kept there.
pub fn lens_theta(theta: f64) -> f64 {
    if theta.is_finite() {
        theta.clamp(0.0, 45.0)
    } else {
        30.0
    }
}

/// cos²(2θ) of [`lens_theta`]: the constant of the bound lens's test.
pub fn bound_lens_cos2(theta: f64) -> f64 {
    (2.0 * lens_theta(theta).to_radians()).cos().powi(2)
}

/// Is `w` strictly inside the diametral circle of `x y`?
#[inline]
pub fn in_diametral_circle(x: Point, y: Point, w: Point) -> bool {
    x.sub(w).dot(y.sub(w)) < 0.0
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn orientation_and_incircle_signs() {
        let a = Point::new(0.0, 0.0);
        let b = Point::new(1.0, 0.0);
        let c = Point::new(0.0, 1.0);
        assert!(orient2d(a, b, c) > 0.0);
        assert!(orient2d(a, c, b) < 0.0);
        assert_eq!(orient2d(a, b, Point::new(2.0, 0.0)), 0.0);
        assert!(incircle(a, b, c, Point::new(0.5, 0.5)) > 0.0);
        assert!(incircle(a, b, c, Point::new(2.0, 2.0)) < 0.0);
        assert_eq!(incircle(a, b, c, Point::new(1.0, 1.0)), 0.0);
    }

    #[test]
    fn circumcenter_of_right_triangle_is_hypotenuse_midpoint() {
        let cc = circumcenter(
            Point::new(0.0, 0.0),
            Point::new(2.0, 0.0),
            Point::new(0.0, 2.0),
        )
        .expect("nondegenerate");
        assert!((cc.x - 1.0).abs() < 1e-15 && (cc.y - 1.0).abs() < 1e-15);
        assert!(circumcenter(
            Point::new(0.0, 0.0),
            Point::new(1.0, 1.0),
            Point::new(2.0, 2.0)
        )
        .is_none());
    }

    #[test]
    fn ratio_matches_angle() {
        // Equilateral: ratio 1/sqrt(3), min angle 60°.
        let s = tri_shape(
            Point::new(0.0, 0.0),
            Point::new(1.0, 0.0),
            Point::new(0.5, 3f64.sqrt() / 2.0),
        );
        assert!((s.ratio - 1.0 / 3f64.sqrt()).abs() < 1e-12);
        assert!((ratio_bound_for_angle(60.0) - s.ratio).abs() < 1e-12);
        assert!((ratio_bound_for_angle(20.7) - 2f64.sqrt()).abs() < 2e-3);
    }

    #[test]
    fn encroachment_circle_and_lens() {
        let x = Point::new(-1.0, 0.0);
        let y = Point::new(1.0, 0.0);
        let c = Encroachment::DiametralCircle;
        let l = Encroachment::DiametralLens;
        // On the diametral circle: 90°.
        assert!(encroaches(c, x, y, Point::new(0.0, 1.0)));
        assert!(!encroaches(l, x, y, Point::new(0.0, 1.0)));
        // Top of the lens: the apex of the isosceles triangle with 30° base angles.
        let top = Point::new(0.0, 1.0 / 3f64.sqrt());
        assert!(encroaches(l, x, y, Point::new(0.0, top.y * 0.999)));
        assert!(!encroaches(l, x, y, Point::new(0.0, top.y * 1.001)));
        // On the subsegment.
        assert!(encroaches(l, x, y, Point::new(0.3, 0.0)));
        assert!(!encroaches(c, x, y, Point::new(0.0, 1.001)));
    }
}
