//! The user's document (the PSLG and the parameters), its edits, and undo/redo.
//!
//! Edits never validate: the drawing may be invalid for a while (crossing segments are split
//! by the engine with a note; errors are shown with their culprit), and nothing an edit does
//! can lose the drawing.

use refinery_engine::{Params, Point, Pslg};
use serde::{Deserialize, Serialize};

/// What the user made and what is saved: the PSLG and the parameters.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Document {
    pub pslg: Pslg,
    pub params: Params,
}

impl Default for Document {
    fn default() -> Self {
        Document {
            pslg: Pslg::square_with_hole(),
            params: Params {
                min_angle: 25.0,
                max_area: Some(0.01),
                max_steiner: Some(200_000),
                ..Params::default()
            },
        }
    }
}

/// Undo and redo over whole documents (they are small: a PSLG drawn by hand).
#[derive(Clone, Debug, Default)]
pub struct History {
    undo: Vec<Document>,
    redo: Vec<Document>,
}

impl History {
    pub const LIMIT: usize = 500;

    /// Records `before`, the document as it was before an edit.
    pub fn record(&mut self, before: Document) {
        if self.undo.last() == Some(&before) {
            return;
        }
        self.undo.push(before);
        if self.undo.len() > Self::LIMIT {
            self.undo.remove(0);
        }
        self.redo.clear();
    }

    pub fn undo(&mut self, current: &mut Document) -> bool {
        match self.undo.pop() {
            Some(d) => {
                self.redo.push(std::mem::replace(current, d));
                true
            }
            None => false,
        }
    }

    pub fn redo(&mut self, current: &mut Document) -> bool {
        match self.redo.pop() {
            Some(d) => {
                self.undo.push(std::mem::replace(current, d));
                true
            }
            None => false,
        }
    }

    pub fn can_undo(&self) -> bool {
        !self.undo.is_empty()
    }
    pub fn can_redo(&self) -> bool {
        !self.redo.is_empty()
    }
    pub fn undo_len(&self) -> usize {
        self.undo.len()
    }
}

/// Something selected in the drawing.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Selection {
    Vertex(usize),
    Segment(usize),
    Hole(usize),
}

/// The nearest vertex within `radius` of `p`.
pub fn nearest_vertex(g: &Pslg, p: Point, radius: f64) -> Option<usize> {
    g.vertices
        .iter()
        .enumerate()
        .map(|(i, v)| (i, v.dist(p)))
        .filter(|x| x.1 <= radius)
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|x| x.0)
}

/// The nearest segment within `radius` of `p`.
pub fn nearest_segment(g: &Pslg, p: Point, radius: f64) -> Option<usize> {
    g.segments
        .iter()
        .enumerate()
        .filter_map(|(i, s)| {
            let (a, b) = (g.vertices.get(s[0])?, g.vertices.get(s[1])?);
            Some((i, refinery_engine::geometry::segment_distance(*a, *b, p)))
        })
        .filter(|x| x.1 <= radius)
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|x| x.0)
}

/// The nearest hole marker within `radius` of `p`.
pub fn nearest_hole(g: &Pslg, p: Point, radius: f64) -> Option<usize> {
    g.holes
        .iter()
        .enumerate()
        .map(|(i, h)| (i, h.dist(p)))
        .filter(|x| x.1 <= radius)
        .min_by(|a, b| a.1.total_cmp(&b.1))
        .map(|x| x.0)
}

/// Adds a vertex, or returns the existing one within `snap` of `p`.
pub fn vertex_at(g: &mut Pslg, p: Point, snap: f64) -> usize {
    if let Some(v) = nearest_vertex(g, p, snap) {
        return v;
    }
    g.vertices.push(p);
    if !g.vertex_markers.is_empty() {
        g.vertex_markers.push(0);
    }
    g.vertices.len() - 1
}

/// Adds the polyline through `pts` (closed if `closed`), reusing vertices within `snap`.
pub fn add_polyline(g: &mut Pslg, pts: &[Point], closed: bool, snap: f64) {
    let ids: Vec<usize> = pts.iter().map(|&p| vertex_at(g, p, snap)).collect();
    let add = |a: usize, b: usize, g: &mut Pslg| {
        if a != b
            && !g
                .segments
                .iter()
                .any(|s| (s[0] == a && s[1] == b) || (s[0] == b && s[1] == a))
        {
            g.segments.push([a, b]);
            if !g.segment_markers.is_empty() {
                g.segment_markers.push(0);
            }
        }
    };
    for w in ids.windows(2) {
        add(w[0], w[1], g);
    }
    if closed && ids.len() >= 3 {
        add(ids[ids.len() - 1], ids[0], g);
    }
}

/// Deletes vertex `v` and its segments; later vertex indices shift down by one.
pub fn delete_vertex(g: &mut Pslg, v: usize) {
    if v >= g.vertices.len() {
        return;
    }
    g.vertices.remove(v);
    if v < g.vertex_markers.len() {
        g.vertex_markers.remove(v);
    }
    let mut keep_markers = Vec::new();
    let mut segs = Vec::new();
    for (i, s) in g.segments.iter().enumerate() {
        if s[0] == v || s[1] == v {
            continue;
        }
        let f = |x: usize| if x > v { x - 1 } else { x };
        segs.push([f(s[0]), f(s[1])]);
        if let Some(m) = g.segment_markers.get(i) {
            keep_markers.push(*m);
        }
    }
    g.segments = segs;
    if !g.segment_markers.is_empty() {
        g.segment_markers = keep_markers;
    }
}

/// Deletes segment `s` (its vertices stay).
pub fn delete_segment(g: &mut Pslg, s: usize) {
    if s < g.segments.len() {
        g.segments.remove(s);
        if s < g.segment_markers.len() {
            g.segment_markers.remove(s);
        }
    }
}

#[cfg(test)]
mod test {
    use super::*;

    #[test]
    fn undo_redo_round_trip() {
        let mut h = History::default();
        let mut d = Document::default();
        let start = d.clone();
        h.record(d.clone());
        add_polyline(
            &mut d.pslg,
            &[Point::new(2.0, 2.0), Point::new(3.0, 2.0)],
            false,
            1e-9,
        );
        let edited = d.clone();
        assert!(h.undo(&mut d));
        assert_eq!(d, start);
        assert!(h.redo(&mut d));
        assert_eq!(d, edited);
        assert!(!h.redo(&mut d));
    }

    #[test]
    fn polylines_reuse_vertices_and_deletion_renumbers() {
        let mut g = Pslg::default();
        let pts = [
            Point::new(0.0, 0.0),
            Point::new(1.0, 0.0),
            Point::new(1.0, 1.0),
        ];
        add_polyline(&mut g, &pts, true, 1e-6);
        assert_eq!(g.vertices.len(), 3);
        assert_eq!(g.segments.len(), 3);
        add_polyline(
            &mut g,
            &[Point::new(1.0, 1e-9), Point::new(2.0, 0.0)],
            false,
            1e-6,
        );
        assert_eq!(g.vertices.len(), 4, "the vertex near (1, 0) is reused");
        delete_vertex(&mut g, 1);
        assert_eq!(g.vertices.len(), 3);
        assert_eq!(g.segments, vec![[1, 0]]);
    }
}
