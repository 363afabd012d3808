//! The local feature size of a PSLG (§3.2): `lfs(p)` is the radius of the smallest disk
//! centered at `p` that intersects two nonincident features (vertices or segments) of the
//! PSLG. Two vertices are never incident; a vertex is incident to the segments it ends; two
//! segments are incident when they share an end.
//!
//! Computed exactly (to rounding of the distances) by taking features in order of distance
//! from `p`: the first feature nonincident to one nearer than it gives `lfs(p)`. Features are
//! bucketed in a uniform grid, searched in growing rings, so a query visits the features near
//! `p` only.

use crate::geometry::Point;
use crate::pslg::Pslg;

#[derive(Clone, Copy, Debug, PartialEq)]
enum Feature {
    Vertex(usize),
    Segment(usize, usize),
}

fn incident(a: Feature, b: Feature) -> bool {
    match (a, b) {
        (Feature::Vertex(u), Feature::Vertex(v)) => u == v,
        (Feature::Vertex(v), Feature::Segment(x, y))
        | (Feature::Segment(x, y), Feature::Vertex(v)) => v == x || v == y,
        (Feature::Segment(a, b), Feature::Segment(c, d)) => a == c || a == d || b == c || b == d,
    }
}

/// The local feature size of one PSLG, ready for queries.
#[derive(Clone, Debug)]
pub struct LocalFeatureSize {
    pts: Vec<Point>,
    features: Vec<Feature>,
    lo: Point,
    cell: f64,
    nx: usize,
    ny: usize,
    /// Features by grid cell (a segment is in every cell its bounding box meets).
    cells: Vec<Vec<u32>>,
}

impl LocalFeatureSize {
    /// Prepares queries for `pslg` (its vertices and segments; duplicate vertices count as
    /// one feature each, so validate the PSLG first).
    pub fn new(pslg: &Pslg) -> LocalFeatureSize {
        let pts = pslg.vertices.clone();
        let mut features: Vec<Feature> = (0..pts.len()).map(Feature::Vertex).collect();
        for s in &pslg.segments {
            if s[0] < pts.len() && s[1] < pts.len() && s[0] != s[1] {
                features.push(Feature::Segment(s[0], s[1]));
            }
        }
        let (mut lo, mut hi) = (
            Point::new(f64::INFINITY, f64::INFINITY),
            Point::new(f64::NEG_INFINITY, f64::NEG_INFINITY),
        );
        for p in &pts {
            lo = Point::new(lo.x.min(p.x), lo.y.min(p.y));
            hi = Point::new(hi.x.max(p.x), hi.y.max(p.y));
        }
        if pts.is_empty() {
            lo = Point::new(0.0, 0.0);
            hi = Point::new(1.0, 1.0);
        }
        let w = (hi.x - lo.x).max(hi.y - lo.y).max(f64::MIN_POSITIVE);
        let n = ((features.len() as f64).sqrt().ceil() as usize).clamp(1, 1024);
        let cell = w / n as f64;
        let (nx, ny) = (
            (((hi.x - lo.x) / cell) as usize + 1).min(n + 1),
            (((hi.y - lo.y) / cell) as usize + 1).min(n + 1),
        );
        let mut cells = vec![Vec::new(); nx * ny];
        let clampi = |v: f64, n: usize| (v.max(0.0) as usize).min(n - 1);
        for (i, f) in features.iter().enumerate() {
            let (a, b) = match *f {
                Feature::Vertex(v) => (pts[v], pts[v]),
                Feature::Segment(x, y) => (pts[x], pts[y]),
            };
            let (x0, x1) = (
                clampi((a.x.min(b.x) - lo.x) / cell, nx),
                clampi((a.x.max(b.x) - lo.x) / cell, nx),
            );
            let (y0, y1) = (
                clampi((a.y.min(b.y) - lo.y) / cell, ny),
                clampi((a.y.max(b.y) - lo.y) / cell, ny),
            );
            for y in y0..=y1 {
                for x in x0..=x1 {
                    cells[y * nx + x].push(i as u32);
                }
            }
        }
        LocalFeatureSize {
            pts,
            features,
            lo,
            cell,
            nx,
            ny,
            cells,
        }
    }

    fn dist(&self, f: Feature, p: Point) -> f64 {
        match f {
            Feature::Vertex(v) => self.pts[v].dist(p),
            Feature::Segment(x, y) => {
                crate::geometry::segment_distance(self.pts[x], self.pts[y], p)
            }
        }
    }

    /// `lfs(p)`; infinite if the PSLG has fewer than two nonincident features.
    pub fn at(&self, p: Point) -> f64 {
        self.query(p)
    }

    /// `lfs` at input vertex `v` (its own features are at distance 0).
    pub fn at_vertex(&self, v: usize) -> f64 {
        match self.pts.get(v) {
            Some(&p) => self.query(p),
            None => f64::INFINITY,
        }
    }

    fn query(&self, p: Point) -> f64 {
        if self.features.len() < 2 {
            return f64::INFINITY;
        }
        let cx = ((p.x - self.lo.x) / self.cell).floor();
        let cy = ((p.y - self.lo.y) / self.cell).floor();
        // Features found so far with their distances; sorted when a ring is complete.
        let mut found: Vec<(f64, Feature)> = Vec::new();
        let mut seen: Vec<u32> = Vec::new();
        let max_ring = self.nx.max(self.ny) as i64
            + 2
            + (((p.x - self.lo.x).abs().max((p.y - self.lo.y).abs())) / self.cell) as i64;
        let mut ring: i64 = 0;
        loop {
            // Cells at Chebyshev distance `ring` from (cx, cy).
            for dy in -ring..=ring {
                for dx in -ring..=ring {
                    if dx.abs() != ring && dy.abs() != ring {
                        continue;
                    }
                    let (x, y) = (cx as i64 + dx, cy as i64 + dy);
                    if x < 0 || y < 0 || x >= self.nx as i64 || y >= self.ny as i64 {
                        continue;
                    }
                    for &i in &self.cells[y as usize * self.nx + x as usize] {
                        if !seen.contains(&i) {
                            seen.push(i);
                            let f = self.features[i as usize];
                            found.push((self.dist(f, p), f));
                        }
                    }
                }
            }
            // Every feature closer than `safe` has been found (it meets a cell within the
            // rings searched so far).
            let safe = ring as f64 * self.cell;
            found.sort_by(|a, b| a.0.total_cmp(&b.0));
            for j in 1..found.len() {
                if found[j].0 > safe && ring < max_ring {
                    break;
                }
                if found[..j].iter().any(|f| !incident(f.1, found[j].1)) {
                    return found[j].0;
                }
            }
            if ring >= max_ring {
                return f64::INFINITY;
            }
            ring += 1;
        }
    }
}

#[cfg(test)]
mod test {
    use super::*;

    fn brute(p: &Pslg, q: Point) -> f64 {
        let l = LocalFeatureSize::new(p);
        let mut best = f64::INFINITY;
        for (i, &a) in l.features.iter().enumerate() {
            for &b in &l.features[i + 1..] {
                if !incident(a, b) {
                    best = best.min(l.dist(a, q).max(l.dist(b, q)));
                }
            }
        }
        best
    }

    #[test]
    fn square_lfs() {
        let p = Pslg::unit_square();
        let l = LocalFeatureSize::new(&p);
        // At a corner: the nearest nonincident feature is an opposite side, at distance 1.
        assert!((l.at_vertex(0) - 1.0).abs() < 1e-12);
        // At the center: every feature is at 0.5 or more; two sides at 0.5 are nonincident.
        assert!((l.at(Point::new(0.5, 0.5)) - 0.5).abs() < 1e-12);
    }

    #[test]
    fn matches_brute_force() {
        let p = Pslg::square_with_hole();
        let l = LocalFeatureSize::new(&p);
        let mut s = 0x1234_5678_u64;
        for _ in 0..500 {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let x = (s >> 11) as f64 / (1u64 << 53) as f64 * 1.4 - 0.2;
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            let y = (s >> 11) as f64 / (1u64 << 53) as f64 * 1.4 - 0.2;
            let q = Point::new(x, y);
            let (a, b) = (l.at(q), brute(&p, q));
            assert!((a - b).abs() <= 1e-12 * b.max(1.0), "{q:?}: {a} vs {b}");
        }
    }
}
