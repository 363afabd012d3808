//! Refining a previous mesh (Triangle's `-r`): the domain is the union of the given triangles,
//! their boundary edges become segments, and an optional area bound per triangle (Triangle's
//! `.area` file) bounds the new triangles wherever the old one was. Beyond the paper.
//!
//! The given vertices and segments are triangulated again as a constrained Delaunay
//! triangulation (the refiner's invariant, Fig. A.1 Line 2): a mesh that was constrained
//! Delaunay, as Triangle's and refinery's output is, comes back triangle for triangle (up to
//! cocircular ties); any other triangulation of the same domain is replaced by the CDT.

use super::*;
use crate::geometry::signed_area;
use std::sync::Arc;

/// A mesh to refine further.
#[derive(Clone, Debug, Default)]
pub struct PriorMesh {
    /// Its vertices and segments (the previous run's `.node` and `.poly`); holes and regions
    /// are ignored, as Triangle ignores them with `-r`: the triangles are the domain.
    pub pslg: Pslg,
    /// Its triangles, as vertex indices (0-based) into `pslg.vertices`, either orientation.
    pub triangles: Vec<[usize; 3]>,
    /// A maximum area for each triangle (empty: none); a value of zero or less is no bound,
    /// as in Triangle's `.area` files.
    pub max_area: Vec<f64>,
}

/// Area bounds by location: each triangle of a previous mesh with its bound. A new triangle
/// gets the bound of the old triangle that holds its centroid (the smallest, on a shared
/// edge), so the new mesh meets each old triangle's bound wherever that triangle was.
#[derive(Debug)]
pub struct AreaField {
    points: Vec<Point>,
    tris: Vec<[u32; 3]>,
    bound: Vec<f64>,
    origin: Point,
    cell: f64,
    nx: usize,
    ny: usize,
    /// Buckets of triangle indices by grid cell (compressed rows: `start[c]..start[c + 1]`).
    start: Vec<u32>,
    items: Vec<u32>,
}

impl AreaField {
    /// The field of these counterclockwise triangles with their bounds (`INFINITY`: none).
    pub fn new(points: Vec<Point>, tris: Vec<[u32; 3]>, bound: Vec<f64>) -> AreaField {
        let (mut lo, mut hi) = (
            Point::new(f64::MAX, f64::MAX),
            Point::new(f64::MIN, f64::MIN),
        );
        for t in &tris {
            for &v in t {
                let p = points[v as usize];
                lo = Point::new(lo.x.min(p.x), lo.y.min(p.y));
                hi = Point::new(hi.x.max(p.x), hi.y.max(p.y));
            }
        }
        let n = tris.len().max(1) as f64;
        let (w, h) = ((hi.x - lo.x).max(0.0), (hi.y - lo.y).max(0.0));
        let mut cell = (w * h / n).sqrt();
        if !(cell > 0.0 && cell.is_finite()) {
            cell = w.max(h).max(1.0);
        }
        // At most ~4 cells a triangle and never more than 2^22 cells.
        cell = cell.max((w * h / 4_194_304.0).sqrt());
        let nx = ((w / cell) as usize + 1).min(1 << 12);
        let ny = ((h / cell) as usize + 1).min(1 << 12);
        let cell_of = |p: Point| -> (usize, usize) {
            let cx = (((p.x - lo.x) / cell) as usize).min(nx - 1);
            let cy = (((p.y - lo.y) / cell) as usize).min(ny - 1);
            (cx, cy)
        };
        let span = |t: &[u32; 3]| {
            let ps = t.map(|v| points[v as usize]);
            let a = cell_of(Point::new(
                ps[0].x.min(ps[1].x).min(ps[2].x),
                ps[0].y.min(ps[1].y).min(ps[2].y),
            ));
            let b = cell_of(Point::new(
                ps[0].x.max(ps[1].x).max(ps[2].x),
                ps[0].y.max(ps[1].y).max(ps[2].y),
            ));
            (a, b)
        };
        let mut count = vec![0u32; nx * ny + 1];
        for t in &tris {
            let ((x0, y0), (x1, y1)) = span(t);
            for y in y0..=y1 {
                for x in x0..=x1 {
                    count[y * nx + x + 1] += 1;
                }
            }
        }
        for c in 1..count.len() {
            count[c] += count[c - 1];
        }
        let start = count.clone();
        let mut fill = count;
        let mut items = vec![0u32; *start.last().unwrap_or(&0) as usize];
        for (i, t) in tris.iter().enumerate() {
            let ((x0, y0), (x1, y1)) = span(t);
            for y in y0..=y1 {
                for x in x0..=x1 {
                    let c = y * nx + x;
                    items[fill[c] as usize] = i as u32;
                    fill[c] += 1;
                }
            }
        }
        AreaField {
            points,
            tris,
            bound,
            origin: lo,
            cell,
            nx,
            ny,
            start,
            items,
        }
    }

    /// The bound at `p`: the smallest of the triangles that hold it (`None` outside them or
    /// where they have none).
    pub fn at(&self, p: Point) -> Option<f64> {
        let mut best = f64::INFINITY;
        self.holding(p, |i| best = best.min(self.bound[i]));
        best.is_finite().then_some(best)
    }

    /// The first triangle (by index) that holds `p`, if any.
    pub fn triangle_at(&self, p: Point) -> Option<usize> {
        let mut first: Option<usize> = None;
        self.holding(p, |i| first = Some(first.map_or(i, |f| f.min(i))));
        first
    }

    /// Calls `f` with each triangle that holds `p` (on its boundary included).
    fn holding(&self, p: Point, mut f: impl FnMut(usize)) {
        let fx = (p.x - self.origin.x) / self.cell;
        let fy = (p.y - self.origin.y) / self.cell;
        if !(fx >= 0.0 && fy >= 0.0) {
            return;
        }
        // The last cell row and column hold the bounding box's far edges.
        let (cx, cy) = (
            (fx as usize).min(self.nx - 1),
            (fy as usize).min(self.ny - 1),
        );
        if fx > self.nx as f64 || fy > self.ny as f64 {
            return;
        }
        let c = cy * self.nx + cx;
        for &i in &self.items[self.start[c] as usize..self.start[c + 1] as usize] {
            let [a, b, d] = self.tris[i as usize].map(|v| self.points[v as usize]);
            if orient2d(a, b, p) >= 0.0 && orient2d(b, d, p) >= 0.0 && orient2d(d, a, p) >= 0.0 {
                f(i as usize);
            }
        }
    }
}

impl PriorMesh {
    /// Its triangles (counterclockwise) with their area bounds, for lookups by location
    /// (degenerate triangles are kept: they hold no point).
    pub fn field(&self) -> AreaField {
        let pts = &self.pslg.vertices;
        let tris = self
            .triangles
            .iter()
            .map(|t| {
                let ccw = signed_area(pts[t[0]], pts[t[1]], pts[t[2]]) >= 0.0;
                let t = if ccw { *t } else { [t[0], t[2], t[1]] };
                t.map(|v| v as u32)
            })
            .collect();
        let bound = (0..self.triangles.len())
            .map(|i| match self.max_area.get(i) {
                Some(&a) if a > 0.0 => a,
                _ => f64::INFINITY,
            })
            .collect();
        AreaField::new(pts.clone(), tris, bound)
    }
}

impl Refiner {
    /// The refiner of a previous mesh (Triangle's `-r`): its triangles' boundary edges join
    /// its segments, the CDT of its vertices and those segments is carved to the union of
    /// its triangles, and the area bounds of [`PriorMesh::max_area`] apply by location
    /// ([`AreaField`]). Errors name the triangle at fault: a corner out of range, a
    /// degenerate triangle, an edge shared by more than two triangles, or triangles that do
    /// not tile their union (overlaps, hanging vertices).
    pub fn from_prior(prior: &PriorMesh, params: Params) -> Result<Refiner, InputError> {
        params.validate()?;
        for (option, on) in [
            ("corner-lopping", params.corner_lop),
            ("the convex hull (-c)", params.convex_hull),
            ("keeping the exterior", params.keep_exterior),
        ] {
            if on {
                return Err(InputError::PriorMeshOption {
                    option: option.into(),
                });
            }
        }
        let pts = &prior.pslg.vertices;
        let count = pts.len();
        let mut tris: Vec<[usize; 3]> = Vec::with_capacity(prior.triangles.len());
        let mut area_sum = 0.0;
        for (index, t) in prior.triangles.iter().enumerate() {
            if let Some(&vertex) = t.iter().find(|&&v| v >= count) {
                return Err(InputError::TriangleVertexOutOfRange {
                    index,
                    vertex,
                    count,
                });
            }
            let a = signed_area(pts[t[0]], pts[t[1]], pts[t[2]]);
            if a == 0.0 || a.is_nan() {
                return Err(InputError::DegenerateTriangle { index, corners: *t });
            }
            area_sum += a.abs();
            tris.push(if a > 0.0 { *t } else { [t[0], t[2], t[1]] });
        }
        if tris.is_empty() {
            return Err(InputError::EmptyDomain);
        }
        // Directed edges; an undirected edge used once is on the boundary.
        let mut edges: Vec<([usize; 2], usize)> = Vec::with_capacity(3 * tris.len());
        for (i, t) in tris.iter().enumerate() {
            for k in 0..3 {
                edges.push(([t[k], t[(k + 1) % 3]], i));
            }
        }
        let undirected = |e: &[usize; 2]| [e[0].min(e[1]), e[0].max(e[1])];
        edges.sort_unstable_by_key(|(e, i)| (undirected(e), *i));
        let mut outside: Vec<[usize; 2]> = Vec::new();
        let mut w = 0;
        while w < edges.len() {
            let key = undirected(&edges[w].0);
            let mut z = w + 1;
            while z < edges.len() && undirected(&edges[z].0) == key {
                z += 1;
            }
            match z - w {
                1 => outside.push(edges[w].0),
                2 if edges[w].0 != edges[w + 1].0 => {}
                n => {
                    // A third triangle on the edge, or a second one on the same side.
                    let culprit = if n == 2 { w + 1 } else { w + 2 };
                    return Err(InputError::NonManifoldEdge {
                        a: key[0],
                        b: key[1],
                        triangle: edges[culprit].1,
                    });
                }
            }
            w = z;
        }
        let mut pslg = Pslg {
            vertices: prior.pslg.vertices.clone(),
            vertex_markers: prior.pslg.vertex_markers.clone(),
            segments: prior.pslg.segments.clone(),
            segment_markers: prior.pslg.segment_markers.clone(),
            holes: Vec::new(),
            regions: Vec::new(),
        };
        let have: BTreeSet<[usize; 2]> = pslg.segments.iter().map(undirected).collect();
        let marked = !pslg.segment_markers.is_empty();
        for e in &outside {
            if !have.contains(&undirected(e)) {
                pslg.segments.push(*e);
                if marked {
                    pslg.segment_markers.push(1);
                }
            }
        }
        let opts = BuildOptions {
            convex_hull: false,
            keep_exterior: false,
            outside,
        };
        let built = build(&pslg, &opts)?;
        if (built.domain_area - area_sum).abs() > 1e-9 * area_sum {
            return Err(InputError::NotATiling {
                triangles: area_sum,
                union: built.domain_area,
            });
        }
        let mut r = Self::from_initial(built, VecDeque::new(), 0.0, &pslg, params)?;
        if prior.max_area.iter().any(|&a| a > 0.0) {
            r.area_field = Some(Arc::new(prior.field()));
        }
        Ok(r)
    }

    /// The per-location area bounds of a refined previous mesh, if any.
    pub fn area_field(&self) -> Option<&AreaField> {
        self.area_field.as_deref()
    }
}
