//! Planar straight line graphs (PSLGs): the input of the mesher, and its validation.
//!
//! Conventions follow Triangle's `.poly` files: vertices, segments between them, hole points
//! (every triangle reachable from a hole point without crossing a segment is removed), and
//! regions (a point, an attribute and an optional maximum area for the triangles reachable
//! from it). Indices are 0-based here; the file readers translate.

use crate::geometry::Point;
use serde::{Deserialize, Serialize};

/// A regional attribute and/or area constraint, attached to the region that contains `at`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Region {
    pub at: Point,
    pub attribute: f64,
    /// Maximum triangle area inside this region; `None` for no regional bound.
    pub max_area: Option<f64>,
}

/// A planar straight line graph.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Pslg {
    pub vertices: Vec<Point>,
    /// Boundary marker of each vertex (may be empty: all zero).
    #[serde(default)]
    pub vertex_markers: Vec<i32>,
    pub segments: Vec<[usize; 2]>,
    /// Boundary marker of each segment (may be empty: all zero... or one per segment).
    #[serde(default)]
    pub segment_markers: Vec<i32>,
    #[serde(default)]
    pub holes: Vec<Point>,
    #[serde(default)]
    pub regions: Vec<Region>,
}

impl Pslg {
    /// A PSLG whose segments form one closed polygon through `points` in order.
    pub fn polygon(points: &[Point]) -> Pslg {
        let n = points.len();
        Pslg {
            vertices: points.to_vec(),
            segments: (0..n).map(|i| [i, (i + 1) % n]).collect(),
            ..Default::default()
        }
    }

    /// Adds a closed polygon; returns the index of its first vertex.
    pub fn add_polygon(&mut self, points: &[Point]) -> usize {
        let base = self.vertices.len();
        let n = points.len();
        self.vertices.extend_from_slice(points);
        for i in 0..n {
            self.segments.push([base + i, base + (i + 1) % n]);
        }
        base
    }

    /// The sample of the foundation slice: a unit square with a square hole.
    pub fn square_with_hole() -> Pslg {
        let mut p = Pslg::polygon(&[
            Point::new(0.0, 0.0),
            Point::new(1.0, 0.0),
            Point::new(1.0, 1.0),
            Point::new(0.0, 1.0),
        ]);
        p.add_polygon(&[
            Point::new(0.35, 0.35),
            Point::new(0.65, 0.35),
            Point::new(0.65, 0.65),
            Point::new(0.35, 0.65),
        ]);
        p.holes.push(Point::new(0.5, 0.5));
        p
    }

    /// The unit square `[0, 1]²`.
    pub fn unit_square() -> Pslg {
        Pslg::polygon(&[
            Point::new(0.0, 0.0),
            Point::new(1.0, 0.0),
            Point::new(1.0, 1.0),
            Point::new(0.0, 1.0),
        ])
    }

    /// A smooth star-shaped polygon with `n` nearly uniformly spaced vertices (radius about 1;
    /// for benchmarks and large-input tests).
    pub fn smooth_polygon(n: usize) -> Pslg {
        let pts: Vec<Point> = (0..n)
            .map(|i| {
                let t = std::f64::consts::TAU * i as f64 / n as f64;
                let r = 1.0 + 0.15 * (3.0 * t).sin() + 0.08 * (7.0 * t + 1.0).cos();
                Point::new(r * t.cos(), r * t.sin())
            })
            .collect();
        Pslg::polygon(&pts)
    }

    /// The smallest angle between two segments that share a vertex, in degrees (180 if no
    /// two segments meet). Theorem 4 needs it at 60° or more; Table 1's bounds depend on it.
    pub fn min_input_angle(&self) -> f64 {
        let mut dirs: Vec<Vec<Point>> = vec![Vec::new(); self.vertices.len()];
        for s in &self.segments {
            let (Some(&a), Some(&b)) = (self.vertices.get(s[0]), self.vertices.get(s[1])) else {
                continue;
            };
            if a != b {
                dirs[s[0]].push(b.sub(a));
                dirs[s[1]].push(a.sub(b));
            }
        }
        let mut best = 180.0f64;
        for d in &dirs {
            for i in 0..d.len() {
                for j in i + 1..d.len() {
                    let (u, v) = (d[i], d[j]);
                    best = best.min((u.x * v.y - u.y * v.x).abs().atan2(u.dot(v)).to_degrees());
                }
            }
        }
        best
    }

    /// Axis-aligned bounding box of the vertices, `None` if there are none.
    pub fn bbox(&self) -> Option<(Point, Point)> {
        let mut it = self.vertices.iter();
        let first = *it.next()?;
        let (mut lo, mut hi) = (first, first);
        for p in it {
            lo.x = lo.x.min(p.x);
            lo.y = lo.y.min(p.y);
            hi.x = hi.x.max(p.x);
            hi.y = hi.y.max(p.y);
        }
        Some((lo, hi))
    }
}

/// Input that cannot be meshed. Each variant names its culprit (0-based indices).
#[derive(Clone, Debug, PartialEq, thiserror::Error, Serialize, Deserialize)]
pub enum InputError {
    #[error("vertex {index} has a non-finite coordinate ({x}, {y})")]
    NonFiniteVertex { index: usize, x: f64, y: f64 },
    #[error("segment {index} refers to vertex {vertex}, but there are only {count} vertices")]
    SegmentVertexOutOfRange {
        index: usize,
        vertex: usize,
        count: usize,
    },
    #[error("hole {index} has a non-finite coordinate")]
    NonFiniteHole { index: usize },
    #[error("region {index} has a non-finite coordinate or attribute")]
    NonFiniteRegion { index: usize },
    #[error("region {index} has a maximum area of {area}, which is not a positive number")]
    BadRegionArea { index: usize, area: f64 },
    #[error("the maximum triangle area {area} is not a positive number")]
    BadMaxArea { area: f64 },
    #[error("the minimum angle {angle}° is not a number between 0 and 60")]
    BadMinAngle { angle: f64 },
    #[error("the input has {count} distinct vertices; at least three are needed")]
    TooFewVertices { count: usize },
    #[error("all {count} vertices are collinear: there is nothing to triangulate")]
    AllCollinear { count: usize },
    #[error("coordinates span {span:e}, which is beyond what double precision can triangulate")]
    CoordinateRange { span: f64 },
    #[error(
        "the triangulation domain is empty: no triangle is enclosed by segments \
         (close the outline with segments, or mesh the convex hull with -c)"
    )]
    EmptyDomain,
    #[error(
        "Chew's rule with the Terminator is not offered: §6.4 shows the combination either \
         fails to terminate or leaves arbitrarily skinny triangles (Fig. 31), and Table 1 \
         gives it no bound; use the Terminator with lenses or circles"
    )]
    ChewWithTerminator,
    #[error(
        "no-steiner={ban} (Triangle's -Y) cannot be combined with corner-lopping: the shields \
         of §6.1 put vertices on the segments"
    )]
    NoSteinerWithCornerLop { ban: String },
    #[error(
        "refining a previous mesh takes the domain from its triangles: {option} does not apply"
    )]
    PriorMeshOption { option: String },
    #[error("triangle {index} refers to vertex {vertex}, but there are only {count} vertices")]
    TriangleVertexOutOfRange {
        index: usize,
        vertex: usize,
        count: usize,
    },
    #[error("triangle {index} (vertices {corners:?}) has no area")]
    DegenerateTriangle { index: usize, corners: [usize; 3] },
    #[error(
        "the edge between vertices {a} and {b} has triangle {triangle} as a third triangle or \
         a second one on the same side: the triangles do not form a mesh"
    )]
    NonManifoldEdge { a: usize, b: usize, triangle: usize },
    #[error(
        "the triangles' areas add up to {triangles:e} but they cover {union:e}: they overlap or \
         leave hanging vertices, and do not form a conforming mesh"
    )]
    NotATiling { triangles: f64, union: f64 },
    #[error("the constrained Delaunay triangulation could not be built: {0}")]
    Triangulation(String),
    #[error("{message}")]
    BadSize { message: String },
}

/// The input items an [`InputError`] is about, as data (the app draws them in red).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Culprit {
    pub vertices: Vec<usize>,
    pub segments: Vec<usize>,
    pub holes: Vec<usize>,
    pub regions: Vec<usize>,
}

impl InputError {
    /// The vertices, segments, holes and regions this error names.
    pub fn culprit(&self) -> Culprit {
        let mut c = Culprit::default();
        match *self {
            InputError::NonFiniteVertex { index, .. } => c.vertices.push(index),
            InputError::SegmentVertexOutOfRange { index, .. } => c.segments.push(index),
            InputError::NonFiniteHole { index } => c.holes.push(index),
            InputError::NonFiniteRegion { index } | InputError::BadRegionArea { index, .. } => {
                c.regions.push(index)
            }
            InputError::DegenerateTriangle { corners, .. } => c.vertices.extend(corners),
            InputError::NonManifoldEdge { a, b, .. } => c.vertices.extend([a, b]),
            _ => {}
        }
        c
    }
}

/// Something in the input that was repaired, reported so the user knows what was meshed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum InputNote {
    /// Corner-lopping (§6.1) could not be applied to this input (shields too small for double
    /// precision, or a modified PSLG that does not cover the domain): it was refined unlopped.
    CornerLoppingSkipped,
    /// Vertex `index` coincides with vertex `same_as` and was merged into it.
    DuplicateVertex { index: usize, same_as: usize },
    /// Segment `index` has coinciding endpoints (after merging duplicates) and was ignored.
    DegenerateSegment { index: usize, vertex: usize },
    /// Segment `index` repeats segment `same_as`.
    DuplicateSegment { index: usize, same_as: usize },
    /// Input vertex `vertex` lies in the relative interior of segment `segment`, which was
    /// split there (§1: the PSLG must be closed under intersection).
    VertexOnSegment { vertex: usize, segment: usize },
    /// Segments `a` and `b` cross; a vertex was inserted at `at`.
    SegmentsCross { a: usize, b: usize, at: Point },
    /// Segments `a` and `b` overlap along a stretch; the overlap is meshed once.
    SegmentsOverlap { a: usize, b: usize },
    /// Hole point `index` lies outside the domain (or on a segment) and removed nothing.
    HoleOutsideDomain { index: usize },
    /// Region point `index` lies outside the domain (or on a segment) and was ignored.
    RegionOutsideDomain { index: usize },
}

impl std::fmt::Display for InputNote {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            InputNote::DuplicateVertex { index, same_as } => {
                write!(f, "vertex {index} duplicates vertex {same_as}; merged")
            }
            InputNote::DegenerateSegment { index, vertex } => write!(
                f,
                "segment {index} starts and ends at vertex {vertex}; ignored"
            ),
            InputNote::DuplicateSegment { index, same_as } => {
                write!(f, "segment {index} repeats segment {same_as}")
            }
            InputNote::VertexOnSegment { vertex, segment } => write!(
                f,
                "vertex {vertex} lies on segment {segment}; the segment was split there"
            ),
            InputNote::SegmentsCross { a, b, at } => write!(
                f,
                "segments {a} and {b} cross at ({}, {}); a vertex was inserted there",
                at.x, at.y
            ),
            InputNote::SegmentsOverlap { a, b } => {
                write!(f, "segments {a} and {b} overlap")
            }
            InputNote::HoleOutsideDomain { index } => {
                write!(
                    f,
                    "hole {index} lies outside the domain and removed nothing"
                )
            }
            InputNote::RegionOutsideDomain { index } => {
                write!(f, "region {index} lies outside the domain and was ignored")
            }
            InputNote::CornerLoppingSkipped => write!(
                f,
                "corner-lopping could not be applied to this input; it was refined without it"
            ),
        }
    }
}

/// Checks what can be checked before triangulating: finite numbers and valid indices.
pub fn validate_basic(p: &Pslg) -> Result<(), InputError> {
    for (index, v) in p.vertices.iter().enumerate() {
        if !v.is_finite() {
            return Err(InputError::NonFiniteVertex {
                index,
                x: v.x,
                y: v.y,
            });
        }
    }
    let count = p.vertices.len();
    for (index, s) in p.segments.iter().enumerate() {
        for &vertex in s {
            if vertex >= count {
                return Err(InputError::SegmentVertexOutOfRange {
                    index,
                    vertex,
                    count,
                });
            }
        }
    }
    for (index, h) in p.holes.iter().enumerate() {
        if !h.is_finite() {
            return Err(InputError::NonFiniteHole { index });
        }
    }
    for (index, r) in p.regions.iter().enumerate() {
        if !r.at.is_finite() || !r.attribute.is_finite() {
            return Err(InputError::NonFiniteRegion { index });
        }
        if let Some(area) = r.max_area {
            if area.is_nan() || area <= 0.0 || !area.is_finite() {
                return Err(InputError::BadRegionArea { index, area });
            }
        }
    }
    if let Some((lo, hi)) = p.bbox() {
        let span = (hi.x - lo.x).max(hi.y - lo.y);
        let mag = lo.x.abs().max(lo.y.abs()).max(hi.x.abs()).max(hi.y.abs());
        // Squared distances and incircle determinants must stay finite.
        if mag > 1e150 || !span.is_finite() {
            return Err(InputError::CoordinateRange { span });
        }
    }
    Ok(())
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn basic_validation_names_the_culprit() {
        let mut p = Pslg::square_with_hole();
        assert_eq!(validate_basic(&p), Ok(()));
        p.vertices[5].y = f64::NAN;
        match validate_basic(&p) {
            Err(InputError::NonFiniteVertex { index: 5, .. }) => {}
            other => panic!("unexpected {other:?}"),
        }
        let mut q = Pslg::square_with_hole();
        q.segments.push([2, 17]);
        assert_eq!(
            validate_basic(&q),
            Err(InputError::SegmentVertexOutOfRange {
                index: 8,
                vertex: 17,
                count: 8
            })
        );
    }
}
