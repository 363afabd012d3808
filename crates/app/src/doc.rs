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

/// The stored form of a [`Document`]: the vertices (f64 pairs) and the segments (u32 pairs)
/// packed little-endian and base64-encoded — about 21 characters per vertex and 11 per
/// segment instead of about 46 and 14 as RON — so that a drawing of 1e5 vertices fits in a
/// browser's local storage; the rest as it is.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Stored {
    pub version: u32,
    pub vertices: String,
    pub segments: String,
    /// The PSLG without its vertices and segments (markers, holes, regions).
    pub rest: Pslg,
    pub params: refinery_engine::Params,
}

impl Stored {
    pub const VERSION: u32 = 2;

    pub fn pack(doc: &Document) -> Stored {
        let mut v = Vec::with_capacity(doc.pslg.vertices.len() * 16);
        for p in &doc.pslg.vertices {
            v.extend_from_slice(&p.x.to_le_bytes());
            v.extend_from_slice(&p.y.to_le_bytes());
        }
        let mut s = Vec::with_capacity(doc.pslg.segments.len() * 8);
        for [a, b] in &doc.pslg.segments {
            s.extend_from_slice(&(*a as u32).to_le_bytes());
            s.extend_from_slice(&(*b as u32).to_le_bytes());
        }
        Stored {
            version: Self::VERSION,
            vertices: base64::encode(&v),
            segments: base64::encode(&s),
            rest: Pslg {
                vertices: Vec::new(),
                segments: Vec::new(),
                ..doc.pslg.clone()
            },
            params: doc.params.clone(),
        }
    }

    /// The document back, or why the stored text is not one (then the app starts with the
    /// default document; it never trusts a damaged store).
    pub fn unpack(self) -> Result<Document, String> {
        if self.version != Self::VERSION {
            return Err(format!("stored document version {}", self.version));
        }
        let v = base64::decode(&self.vertices).ok_or("damaged vertices")?;
        let s = base64::decode(&self.segments).ok_or("damaged segments")?;
        if v.len() % 16 != 0 || s.len() % 8 != 0 {
            return Err("damaged lengths".into());
        }
        let f = |b: &[u8]| f64::from_le_bytes(b.try_into().expect("8 bytes"));
        let u = |b: &[u8]| u32::from_le_bytes(b.try_into().expect("4 bytes")) as usize;
        let vertices: Vec<Point> = v
            .chunks_exact(16)
            .map(|c| Point::new(f(&c[..8]), f(&c[8..])))
            .collect();
        let segments: Vec<[usize; 2]> = s
            .chunks_exact(8)
            .map(|c| [u(&c[..4]), u(&c[4..])])
            .collect();
        if segments.iter().flatten().any(|&i| i >= vertices.len()) {
            return Err("a segment names a vertex that is not there".into());
        }
        Ok(Document {
            pslg: Pslg {
                vertices,
                segments,
                ..self.rest
            },
            params: self.params,
        })
    }
}

/// Base64 (standard alphabet, padded), for [`Stored`].
mod base64 {
    const A: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

    pub fn encode(data: &[u8]) -> String {
        let mut out = String::with_capacity(data.len().div_ceil(3) * 4);
        for c in data.chunks(3) {
            let n = (c[0] as u32) << 16
                | (*c.get(1).unwrap_or(&0) as u32) << 8
                | *c.get(2).unwrap_or(&0) as u32;
            for k in 0..4 {
                if k <= c.len() {
                    out.push(A[(n >> (18 - 6 * k) & 63) as usize] as char);
                } else {
                    out.push('=');
                }
            }
        }
        out
    }

    pub fn decode(text: &str) -> Option<Vec<u8>> {
        let b = text.as_bytes();
        if !b.len().is_multiple_of(4) {
            return None;
        }
        let val = |c: u8| -> Option<u32> {
            Some(match c {
                b'A'..=b'Z' => c - b'A',
                b'a'..=b'z' => c - b'a' + 26,
                b'0'..=b'9' => c - b'0' + 52,
                b'+' => 62,
                b'/' => 63,
                _ => return None,
            } as u32)
        };
        let mut out = Vec::with_capacity(b.len() / 4 * 3);
        for (i, q) in b.chunks(4).enumerate() {
            let last = i + 1 == b.len() / 4;
            let pad = q.iter().rev().take_while(|&&c| c == b'=').count();
            if pad > 2 || (pad > 0 && !last) {
                return None;
            }
            let mut n = 0u32;
            for &c in &q[..4 - pad] {
                n = n << 6 | val(c)?;
            }
            n <<= 6 * pad as u32;
            let bytes = [(n >> 16) as u8, (n >> 8) as u8, n as u8];
            out.extend_from_slice(&bytes[..3 - pad]);
        }
        Some(out)
    }

    #[cfg(test)]
    mod test {
        #[test]
        fn round_trips_every_length() {
            for n in 0..40u8 {
                let data: Vec<u8> = (0..n).map(|i| i.wrapping_mul(37).wrapping_add(n)).collect();
                let e = super::encode(&data);
                assert_eq!(e.len() % 4, 0);
                assert_eq!(super::decode(&e).as_deref(), Some(&data[..]), "{n} bytes");
            }
            assert_eq!(super::encode(b"Man"), "TWFu");
            assert_eq!(super::encode(b"Ma"), "TWE=");
            assert_eq!(super::decode("TW=u"), None);
            assert_eq!(super::decode("TWF"), None);
        }
    }
}

#[cfg(test)]
mod stored_test {
    use super::*;

    #[test]
    fn the_packed_form_round_trips_and_refuses_damage() {
        let mut doc = Document::default();
        doc.pslg.vertices.push(Point::new(1.0 / 3.0, -2.5e-300));
        doc.pslg.segments.push([0, 8]);
        doc.params.min_angle = 27.5;
        doc.pslg.vertices.push(Point::new(-0.0, 4.9e-324)); // a negative zero, a subnormal
        let st = Stored::pack(&doc);
        let back = st.clone().unpack().expect("unpacks");
        assert_eq!(back, doc);
        let bits = |d: &Document| -> Vec<(u64, u64)> {
            d.pslg
                .vertices
                .iter()
                .map(|p| (p.x.to_bits(), p.y.to_bits()))
                .collect()
        };
        assert_eq!(bits(&back), bits(&doc), "bit-exact round trip");
        // 16 bytes a vertex, as base64.
        assert_eq!(
            st.vertices.len(),
            (doc.pslg.vertices.len() * 16).div_ceil(3) * 4
        );
        let mut bad = st.clone();
        bad.segments = Stored::pack(&Document {
            pslg: Pslg {
                vertices: vec![Point::new(0.0, 0.0)],
                segments: vec![[0, 500]],
                ..Pslg::default()
            },
            params: Params::default(),
        })
        .segments;
        assert!(bad.unpack().is_err(), "a segment to a missing vertex");
        let mut cut = st.clone();
        cut.vertices.truncate(cut.vertices.len() - 4);
        assert!(cut.unpack().is_err(), "a cut vertex list");
        let mut v = st;
        v.version = 1;
        assert!(v.unpack().is_err());
    }
}
