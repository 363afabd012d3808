//! The engine's own triangle mesh: compact, index-based, cheap to clone.
//!
//! Three typed ids ([`VertexId`], [`TriId`], [`EdgeId`]: `u32` newtypes, so a vertex is never
//! passed where a half-edge is meant) index the arrays. Half-edge `e` belongs to triangle
//! `e.tri()`; its origin is corner `e.corner()` of that triangle and its destination the next
//! corner (counterclockwise). `twin[e]` is the opposite half-edge in the neighbouring
//! triangle, or `EdgeId::NONE` on the boundary of the domain. `seg[e]` is the segment a
//! subsegment belongs to, or [`NONE`] for an ordinary edge; both halves of a subsegment carry
//! it. Dead triangles (first corner `VertexId::NONE`) sit on a free list and are reused.
//!
//! The fields are the engine's own (`pub(crate)`); the rest of the code uses the queries
//! (`triangles`, `half_edges`, `edges`, `subsegments`, `live_vertices`, `find_triangle`,
//! `locate_point`, ...).
//!
//! In the vocabulary of Triangle: `org(e)`, `dest(e)`, `apex(e)`, `sym(e) = twin[e]`,
//! `lnext(e) = next(e)`, `lprev(e) = prev(e)`.

use crate::geometry::{incircle, orient2d, signed_area, Point};

mod check;

/// The "no such element" index of a segment number (`seg`); the ids have their own `NONE`.
pub const NONE: u32 = u32::MAX;

macro_rules! id_type {
    ($(#[$doc:meta])* $name:ident) => {
        $(#[$doc])*
        #[derive(
            Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Default, serde::Serialize,
            serde::Deserialize,
        )]
        #[serde(transparent)]
        #[repr(transparent)]
        pub struct $name(pub u32);

        impl $name {
            /// No such element (a boundary's missing twin, a deleted vertex's half-edge).
            pub const NONE: $name = $name(u32::MAX);
            /// The id as an index into per-element arrays.
            #[inline]
            pub const fn index(self) -> usize {
                self.0 as usize
            }
            /// The id of index `i`.
            #[inline]
            pub const fn from_index(i: usize) -> Self {
                $name(i as u32)
            }
            #[inline]
            pub const fn is_none(self) -> bool {
                self.0 == u32::MAX
            }
        }

        impl From<$name> for u32 {
            #[inline]
            fn from(i: $name) -> u32 {
                i.0
            }
        }

        impl std::fmt::Debug for $name {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                std::fmt::Debug::fmt(&self.0, f)
            }
        }
        impl std::fmt::Display for $name {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                std::fmt::Display::fmt(&self.0, f)
            }
        }
        impl<T> std::ops::Index<$name> for [T] {
            type Output = T;
            #[inline]
            fn index(&self, i: $name) -> &T {
                &self[i.0 as usize]
            }
        }
        impl<T> std::ops::IndexMut<$name> for [T] {
            #[inline]
            fn index_mut(&mut self, i: $name) -> &mut T {
                &mut self[i.0 as usize]
            }
        }
        impl<T> std::ops::Index<$name> for Vec<T> {
            type Output = T;
            #[inline]
            fn index(&self, i: $name) -> &T {
                &self[i.0 as usize]
            }
        }
        impl<T> std::ops::IndexMut<$name> for Vec<T> {
            #[inline]
            fn index_mut(&mut self, i: $name) -> &mut T {
                &mut self[i.0 as usize]
            }
        }
    };
}

id_type!(
    /// A vertex: an index into the mesh's points (ids are never reused).
    VertexId
);
id_type!(
    /// A triangle slot (dead slots are reused).
    TriId
);
id_type!(
    /// A half-edge: `3t + k` runs from corner `k` of triangle `t` to corner `k + 1`.
    EdgeId
);

impl TriId {
    /// Half-edge `k` (0, 1, 2) of this triangle: from corner `k` to corner `k + 1`.
    #[inline]
    pub const fn edge(self, k: u32) -> EdgeId {
        EdgeId(3 * self.0 + k)
    }
}

impl EdgeId {
    /// The triangle this half-edge belongs to.
    #[inline]
    pub const fn tri(self) -> TriId {
        TriId(self.0 / 3)
    }
    /// Its place in its triangle (0, 1, 2): the corner it leaves.
    #[inline]
    pub const fn corner(self) -> usize {
        (self.0 % 3) as usize
    }
}

/// The ends of an undirected edge in a fixed order (smaller id first): a key for sets of
/// edges.
#[inline]
pub fn sorted_pair(e: [VertexId; 2]) -> (VertexId, VertexId) {
    (e[0].min(e[1]), e[0].max(e[1]))
}

/// The next half-edge counterclockwise in the same triangle.
#[inline]
pub fn next(e: EdgeId) -> EdgeId {
    if e.0 % 3 == 2 {
        EdgeId(e.0 - 2)
    } else {
        EdgeId(e.0 + 1)
    }
}

/// The previous half-edge (the next one clockwise) in the same triangle.
#[inline]
pub fn prev(e: EdgeId) -> EdgeId {
    if e.0.is_multiple_of(3) {
        EdgeId(e.0 + 2)
    } else {
        EdgeId(e.0 - 1)
    }
}

#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    pub(crate) points: Vec<Point>,
    /// A half-edge whose origin is the vertex, or [`NONE`] for a vertex not in the mesh
    /// (deleted, merged, or outside the domain).
    pub(crate) vert_edge: Vec<EdgeId>,
    pub(crate) tri: Vec<[VertexId; 3]>,
    pub(crate) twin: Vec<EdgeId>,
    pub(crate) seg: Vec<u32>,
    /// Region index of each triangle (0 when the input has no regions: see [`crate::pslg::Region`]).
    pub(crate) region: Vec<u32>,
    /// Vertices where the domain touches itself (several fans of triangles meet at a vertex,
    /// e.g. a hole touching the outer boundary). Their stars cannot be walked from one
    /// half-edge; the few of them are searched by a scan. Input vertices only.
    pub(crate) pinched: Vec<bool>,
    free: Vec<TriId>,
    live: usize,
}

impl Mesh {
    #[inline]
    pub fn org(&self, e: EdgeId) -> VertexId {
        self.tri[e.tri()][e.corner()]
    }
    #[inline]
    pub fn dest(&self, e: EdgeId) -> VertexId {
        self.tri[e.tri()][(e.corner() + 1) % 3]
    }
    #[inline]
    pub fn apex(&self, e: EdgeId) -> VertexId {
        self.tri[e.tri()][(e.corner() + 2) % 3]
    }
    #[inline]
    pub fn pt(&self, v: VertexId) -> Point {
        self.points[v]
    }
    #[inline]
    pub fn is_alive(&self, t: TriId) -> bool {
        t.index() < self.tri.len() && self.tri[t][0] != VertexId::NONE
    }
    #[inline]
    pub fn is_subsegment(&self, e: EdgeId) -> bool {
        self.seg[e] != NONE
    }
    /// Number of live triangles.
    pub fn num_triangles(&self) -> usize {
        self.live
    }
    /// Number of triangle slots (live and dead).
    pub fn num_slots(&self) -> usize {
        self.tri.len()
    }
    /// The corner points of triangle `t`.
    #[inline]
    pub fn tri_points(&self, t: TriId) -> [Point; 3] {
        let [a, b, c] = self.tri[t];
        [self.pt(a), self.pt(b), self.pt(c)]
    }

    /// Becomes a copy of `o` in this mesh's arrays (no allocation where they are large
    /// enough; see [`crate::refine::Refiner`]'s step back).
    pub(crate) fn assign_from(&mut self, o: &Mesh) {
        let Mesh {
            points,
            vert_edge,
            tri,
            twin,
            seg,
            region,
            pinched,
            free,
            live,
        } = self;
        points.clone_from(&o.points);
        vert_edge.clone_from(&o.vert_edge);
        tri.clone_from(&o.tri);
        twin.clone_from(&o.twin);
        seg.clone_from(&o.seg);
        region.clone_from(&o.region);
        pinched.clone_from(&o.pinched);
        free.clone_from(&o.free);
        *live = o.live;
    }

    /// Room for as many vertices and triangle slots as `other` has (and an eighth more with
    /// `slack`): a mesh that will grow to about `other`'s size does not double its arrays on
    /// the way (see [`crate::Timeline`]'s replay of a checkpoint in place).
    pub(crate) fn reserve_like(&mut self, other: &Mesh, slack: bool) {
        room(&mut self.points, other.points.len(), slack);
        room(&mut self.vert_edge, other.vert_edge.len(), slack);
        room(&mut self.pinched, other.pinched.len(), slack);
        room(&mut self.tri, other.tri.len(), slack);
        room(&mut self.region, other.region.len(), slack);
        room(&mut self.twin, other.twin.len(), slack);
        room(&mut self.seg, other.seg.len(), slack);
    }

    /// Room for `vertices` vertices and the triangles (two per vertex) and half-edges they
    /// make, so that the arrays do not grow on the way; a reservation that fails is skipped
    /// (the arrays grow as before). The caller bounds `vertices` ([`crate::Refiner::reserve`]).
    pub fn reserve(&mut self, vertices: usize) {
        let t = vertices.saturating_mul(2);
        let (v, t) = (
            vertices.saturating_sub(self.points.len()),
            t.saturating_sub(self.tri.len()),
        );
        let _ = self.points.try_reserve_exact(v);
        let _ = self.vert_edge.try_reserve_exact(v);
        let _ = self.pinched.try_reserve_exact(v);
        let _ = self.tri.try_reserve_exact(t);
        let _ = self.region.try_reserve_exact(t);
        let _ = self.twin.try_reserve_exact(t.saturating_mul(3));
        let _ = self.seg.try_reserve_exact(t.saturating_mul(3));
    }

    pub fn add_vertex(&mut self, p: Point) -> VertexId {
        self.points.push(p);
        self.vert_edge.push(EdgeId::NONE);
        self.pinched.push(false);
        VertexId::from_index(self.points.len() - 1)
    }

    /// Allocates a triangle (reusing a dead slot if any). Its twins and segment flags start
    /// as [`NONE`]; the caller links them.
    pub fn alloc_tri(&mut self, v: [VertexId; 3], region: u32) -> TriId {
        self.live += 1;
        if let Some(t) = self.free.pop() {
            let i = t.index();
            self.tri[i] = v;
            self.region[i] = region;
            for k in 0..3 {
                self.twin[3 * i + k] = EdgeId::NONE;
                self.seg[3 * i + k] = NONE;
            }
            t
        } else {
            self.tri.push(v);
            self.region.push(region);
            self.twin.extend_from_slice(&[EdgeId::NONE; 3]);
            self.seg.extend_from_slice(&[NONE; 3]);
            TriId::from_index(self.tri.len() - 1)
        }
    }

    /// Kills triangle `t`. Neighbours' twin pointers into it are left for the caller to fix.
    pub fn kill_tri(&mut self, t: TriId) {
        let i = t.index();
        debug_assert!(self.tri[i][0] != VertexId::NONE);
        self.tri[i] = [VertexId::NONE; 3];
        self.live -= 1;
        self.free.push(t);
    }

    #[inline]
    pub fn link(&mut self, a: EdgeId, b: EdgeId) {
        self.twin[a] = b;
        if b != EdgeId::NONE {
            self.twin[b] = a;
        }
    }

    /// Makes `vert_edge` point at a live half-edge for each corner of `t`.
    pub fn touch_tri(&mut self, t: TriId) {
        for k in 0..3 {
            let v = self.tri[t][k];
            self.vert_edge[v] = t.edge(k as u32);
        }
    }

    /// Rebuilds `vert_edge` and `pinched` from scratch.
    pub fn rebuild_vert_edges(&mut self) {
        self.vert_edge.iter_mut().for_each(|e| *e = EdgeId::NONE);
        let mut boundary_out = vec![0u8; self.points.len()];
        for t in self.slots() {
            if self.is_alive(t) {
                self.touch_tri(t);
                for e in Self::half_edges(t) {
                    if self.twin[e] == EdgeId::NONE {
                        let o = self.org(e);
                        boundary_out[o] = boundary_out[o].saturating_add(1);
                    }
                }
            }
        }
        for (v, &n) in boundary_out.iter().enumerate() {
            self.pinched[v] = n > 1;
        }
    }

    /// Calls `f` on every half-edge leaving `v` (one per incident triangle), first
    /// counterclockwise from `vert_edge[v]`, then clockwise if the star is open (at the
    /// domain boundary). Stops early when `f` returns `false`.
    pub fn for_each_out_edge(&self, v: VertexId, mut f: impl FnMut(EdgeId) -> bool) {
        let start = self.vert_edge[v];
        if start == EdgeId::NONE {
            return;
        }
        if self.pinched[v] {
            // Several fans: scan (pinched vertices are rare input vertices).
            for t in self.triangles() {
                for e in Self::half_edges(t) {
                    if self.org(e) == v && !f(e) {
                        return;
                    }
                }
            }
            return;
        }
        let mut e = start;
        // Counterclockwise: twin(prev(e)) leaves v in the next triangle.
        loop {
            if !f(e) {
                return;
            }
            let t = self.twin[prev(e)];
            if t == EdgeId::NONE {
                break;
            }
            if t == start {
                return;
            }
            e = t;
        }
        // Open star: go clockwise from the start: next(twin(e)).
        let mut e = start;
        loop {
            let t = self.twin[e];
            if t == EdgeId::NONE {
                return;
            }
            e = next(t);
            if e == start || !f(e) {
                return;
            }
        }
    }

    /// A half-edge of the undirected edge `{a, b}` (either direction), if the mesh has it.
    pub fn find_undirected(&self, a: VertexId, b: VertexId) -> Option<EdgeId> {
        if self.pinched[a] && !self.pinched[b] {
            // A pinched star is scanned; the other end's star is walked.
            return self.find_undirected(b, a);
        }
        let mut found = None;
        self.for_each_out_edge(a, |e| {
            if self.dest(e) == b {
                found = Some(e);
                return false;
            }
            if self.apex(e) == b {
                // b -> a is prev(e) in this triangle.
                found = Some(prev(e));
                return false;
            }
            true
        });
        found
    }

    // ----- queries for the rest of the code (the fields are the engine's own) -----

    /// Number of vertex ids (live, deleted and unused alike; ids are never reused).
    pub fn num_vertices(&self) -> usize {
        self.points.len()
    }
    /// Is vertex `v` in the mesh (not deleted, merged, or outside the domain)?
    pub fn is_live_vertex(&self, v: VertexId) -> bool {
        self.vert_edge
            .get(v.index())
            .is_some_and(|&e| e != EdgeId::NONE)
    }
    /// The vertices in the mesh, in id order.
    pub fn live_vertices(&self) -> impl Iterator<Item = VertexId> + '_ {
        (0..self.points.len())
            .map(VertexId::from_index)
            .filter(move |&v| self.vert_edge[v] != EdgeId::NONE)
    }
    /// Number of vertices in the mesh.
    pub fn num_live_vertices(&self) -> usize {
        self.vert_edge
            .iter()
            .filter(|&&e| e != EdgeId::NONE)
            .count()
    }
    /// The point of vertex `v`, if there is such a vertex id.
    pub fn point(&self, v: VertexId) -> Option<Point> {
        self.points.get(v.index()).copied()
    }
    /// The vertices of live triangle `t`, counterclockwise.
    #[inline]
    pub fn triangle(&self, t: TriId) -> [VertexId; 3] {
        self.tri[t]
    }
    /// The three half-edges of triangle `t` (half-edge `3t + k` runs from corner `k` to
    /// corner `k + 1`).
    #[inline]
    pub fn half_edges(t: TriId) -> [EdgeId; 3] {
        [t.edge(0), t.edge(1), t.edge(2)]
    }
    /// The triangle of half-edge `e`.
    #[inline]
    pub fn tri_of(e: EdgeId) -> TriId {
        e.tri()
    }
    /// The opposite half-edge, or `None` on the boundary of the domain.
    #[inline]
    pub fn twin(&self, e: EdgeId) -> Option<EdgeId> {
        let t = self.twin[e];
        (t != EdgeId::NONE).then_some(t)
    }
    /// The segment a subsegment belongs to, or `None` for an ordinary edge.
    #[inline]
    pub fn segment_of(&self, e: EdgeId) -> Option<u32> {
        let s = self.seg[e];
        (s != NONE).then_some(s)
    }
    /// The region index of triangle `t` (0 without regions).
    #[inline]
    pub fn region_of(&self, t: TriId) -> u32 {
        self.region[t]
    }
    /// Each undirected edge once (from its lower half-edge, or its only one on the boundary).
    pub fn edges(&self) -> impl Iterator<Item = EdgeId> + '_ {
        self.triangles().flat_map(move |t| {
            Self::half_edges(t).into_iter().filter(move |&e| {
                let tw = self.twin[e];
                tw == EdgeId::NONE || e < tw
            })
        })
    }
    /// Each subsegment once.
    pub fn subsegments(&self) -> impl Iterator<Item = EdgeId> + '_ {
        self.edges().filter(move |&e| self.is_subsegment(e))
    }
    /// The live triangle with vertices `v` (in any order), if there is one.
    pub fn find_triangle(&self, v: [VertexId; 3]) -> Option<TriId> {
        let mut key = v;
        key.sort_unstable();
        if !self.is_live_vertex(v[0]) {
            return None;
        }
        let mut found = None;
        self.for_each_out_edge(v[0], |e| {
            let t = e.tri();
            let mut k = self.tri[t];
            k.sort_unstable();
            if k == key {
                found = Some(t);
                return false;
            }
            true
        });
        found
    }
    /// The live triangle containing `p` (on its boundary counts), if any.
    pub fn locate_point(&self, p: Point) -> Option<TriId> {
        let start = self.triangles().next()?;
        self.locate(start, p).or_else(|| {
            // The walk stops at the boundary of a nonconvex domain: scan.
            self.triangles().find(|&t| {
                let [a, b, c] = self.tri_points(t);
                crate::geometry::orient2d(a, b, p) >= 0.0
                    && crate::geometry::orient2d(b, c, p) >= 0.0
                    && crate::geometry::orient2d(c, a, p) >= 0.0
            })
        })
    }

    /// Every triangle slot, live or dead.
    pub(crate) fn slots(&self) -> impl Iterator<Item = TriId> + use<> {
        (0..self.tri.len()).map(TriId::from_index)
    }

    /// Iterates the ids of live triangles.
    pub fn triangles(&self) -> impl Iterator<Item = TriId> + '_ {
        (0..self.tri.len())
            .map(TriId::from_index)
            .filter(move |&t| self.tri[t][0] != VertexId::NONE)
    }

    /// Sum of triangle areas.
    pub fn area(&self) -> f64 {
        self.triangles()
            .map(|t| {
                let [a, b, c] = self.tri_points(t);
                signed_area(a, b, c)
            })
            .sum()
    }
}

/// Makes `v`'s capacity at least `len` (and `len + len / 8` with `slack`, when it must grow).
pub(crate) fn room<T>(v: &mut Vec<T>, len: usize, slack: bool) {
    if v.capacity() < len {
        let want = if slack { len + len / 8 } else { len };
        v.reserve_exact(want - v.len());
    }
}

#[cfg(test)]
pub(crate) mod test {
    use super::*;

    /// Two triangles sharing the diagonal of the unit square, its sides subsegments of
    /// segment 0.
    pub(crate) fn square() -> Mesh {
        let mut m = Mesh::default();
        for p in [(0.0, 0.0), (1.0, 0.0), (1.0, 1.0), (0.0, 1.0)] {
            m.add_vertex(Point::new(p.0, p.1));
        }
        let t0 = m.alloc_tri([VertexId(0), VertexId(1), VertexId(2)], 0);
        let t1 = m.alloc_tri([VertexId(0), VertexId(2), VertexId(3)], 0);
        // edge 2->0 of t0 is 3*t0+2, edge 0->2 of t1 is 3*t1+0
        m.link(t0.edge(2), t1.edge(0));
        for e in [t0.edge(0), t0.edge(1), t1.edge(1), t1.edge(2)] {
            m.seg[e] = 0;
        }
        m.rebuild_vert_edges();
        m
    }

    #[test]
    fn navigation() {
        let m = square();
        assert_eq!(next(EdgeId(0)), EdgeId(1));
        assert_eq!(next(EdgeId(2)), EdgeId(0));
        assert_eq!(prev(EdgeId(0)), EdgeId(2));
        assert_eq!(m.org(EdgeId(2)), VertexId(2));
        assert_eq!(m.dest(EdgeId(2)), VertexId(0));
        assert_eq!(m.apex(EdgeId(2)), VertexId(1));
        assert!(m.find_undirected(VertexId(0), VertexId(2)).is_some());
        assert!(m.find_undirected(VertexId(1), VertexId(3)).is_none());
        let mut around0 = vec![];
        m.for_each_out_edge(VertexId(0), |e| {
            around0.push(m.dest(e));
            true
        });
        around0.sort();
        assert_eq!(around0, vec![VertexId(1), VertexId(2)]);
        assert_eq!(m.check_topology(true), Ok(()));
        assert!((m.area() - 1.0).abs() < 1e-15);
    }

    #[test]
    fn check_catches_broken_meshes() {
        let mut m = square();
        m.tri[0].swap(0, 1);
        assert!(m.check_topology(false).is_err());
        let mut m = square();
        m.seg[0] = NONE;
        assert!(m.check_topology(false).is_err());
    }
}
