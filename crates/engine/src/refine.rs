//! Ruppert's Delaunay refinement (§3, Appendix A, Figs. A.1–A.2) as a steppable machine.
//!
//! [`Refiner::step`] performs exactly one action — split a subsegment, insert a circumcenter,
//! reject one, delete a free vertex, decline an impossible split — and returns the
//! [`Event`] describing it. The app, the CLI and the tests all consume that one stream.
//!
//! Terminology (§3.1, §3.3): a *subsegment* is an edge of the mesh that lies on an input
//! segment; it is *encroached* when a vertex visible from its interior lies in its
//! diametral circle (or diametral lens, §6.4). A triangle is *skinny* when its
//! circumradius-to-shortest-edge ratio exceeds B = 1 / (2 sin θ). A vertex's *insertion
//! radius* is the length of the shortest edge it has right after insertion (Fig. 10), and its
//! *parent* the vertex responsible for its insertion (§3.3).

use crate::build::{build, BuildOptions, InitialMesh, Segment};
use crate::cdt::{Cavity, Scratch, Walk};
use crate::geometry::{
    angles_deg, circumcenter, encroaches, in_diametral_circle, orient2d, ratio_bound_for_angle,
    tri_shape, Encroachment, Point,
};
use crate::mesh::{EdgeId, Mesh, TriId, VertexId, NONE};
use crate::pslg::{InputError, InputNote, Pslg};
use crate::queue::{BadTri, QueueOrder, TriQueue};
use crate::trace::{Event, Parent, SplitReason, Stop, SubsegRef, Summary, Unsplittable};
use serde::{Deserialize, Serialize};
use std::collections::{BTreeSet, VecDeque};

/// Edges shorter than this fraction of the largest coordinate magnitude are not split (unless
/// the input itself has smaller features, then the floor is an eighth of the smallest): the
/// midpoint of such an edge is only some 70,000 units in the last place from its ends. This
/// is what stops a cascade toward ever-shorter edges (Fig. 24) when nothing else does.
pub const FLOOR_RELATIVE: f64 = 1.0 / (1u64 << 36) as f64;

/// Parameters of one refinement run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct Params {
    /// Minimum angle θ in degrees; triangles with a smaller angle are split. 0 disables the
    /// quality bound (only the area bound and encroachment act).
    pub min_angle: f64,
    /// Global maximum triangle area (Triangle's `-a`).
    pub max_area: Option<f64>,
    /// Diametral circles (Ruppert) or lenses (§6.4).
    pub encroachment: Encroachment,
    /// The order of the bad-triangle queue.
    pub queue: QueueOrder,
    /// Largest number of Steiner vertices to insert (Triangle's `-S`). Deleted vertices
    /// count: the budget bounds the work, so every run ends.
    pub max_steiner: Option<usize>,
    /// Mesh the convex hull (`-c`).
    pub convex_hull: bool,
    /// Keep triangles outside the segments (the hull becomes a segment boundary).
    pub keep_exterior: bool,
    /// §6.2: split a subsegment that ends at an input vertex shared with another segment on
    /// a concentric circular shell (a power-of-two distance from that vertex, Fig. 25), and
    /// leave alone skinny triangles whose small angle is an input angle between two segments.
    /// Off: Ruppert's algorithm as §3 states it (midpoints, every skinny triangle split).
    pub shells: bool,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            min_angle: 20.0,
            max_area: None,
            encroachment: Encroachment::DiametralCircle,
            queue: QueueOrder::Buckets,
            max_steiner: Some(5_000_000),
            convex_hull: false,
            keep_exterior: false,
            shells: false,
        }
    }
}

/// What kind of vertex this is (§3.3, Fig. 13): input, on a segment, or free.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum VertexKind {
    Input,
    Segment,
    Free,
}

/// What the engine knows of each mesh vertex.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct VertexInfo {
    pub kind: VertexKind,
    pub parent: Option<Parent>,
    /// Insertion radius r_v (Fig. 10).
    pub radius: f64,
    /// The step that inserted it (0 for input vertices).
    pub step: u64,
    /// Deleted at this step (Chew, lenses), if so.
    pub deleted: Option<u64>,
}

/// A vertex considered for insertion and rejected because it encroaches (§3.3: it has an
/// insertion radius and a parent all the same, and may be a parent itself).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct RejectedVertex {
    pub at: Point,
    pub parent: Option<Parent>,
    pub radius: f64,
    pub step: u64,
    pub tri: [VertexId; 3],
}

/// An encroached subsegment waiting to be split (`Q_s`).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct SegEntry {
    pub ends: [VertexId; 2],
    pub by: Parent,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
enum Phase {
    /// Lines 3–6: splitting the subsegments encroached in the initial CDT.
    Initial,
    /// Lines 10–25.
    Refining,
    Done,
}

/// A steppable refinement of one PSLG.
#[derive(Clone, Debug)]
pub struct Refiner {
    pub params: Params,
    mesh: Mesh,
    segments: Vec<Segment>,
    info: Vec<VertexInfo>,
    /// Input vertices where two or more segments meet (the apices of §6.2).
    apex: Vec<bool>,
    rejected: Vec<RejectedVertex>,
    notes: Vec<InputNote>,
    vertex_input: Vec<u32>,
    input_map: Vec<VertexId>,
    domain_area: f64,
    region_area: Vec<Option<f64>>,
    ratio_bound: f64,
    floor: f64,
    seg_queue: VecDeque<SegEntry>,
    tri_queue: TriQueue,
    phase: Phase,
    steps: u64,
    steiner: usize,
    deleted: usize,
    unsplittable: usize,
    /// Subsegments (by sorted ends) that could not be split; never queued again.
    declined: BTreeSet<(VertexId, VertexId)>,
    step_limit: u64,
    last: Option<Summary>,
    stop: Option<Stop>,
    scratch: Scratch,
    cavity: Cavity,
    new_tris: Vec<TriId>,
}

impl Refiner {
    /// Builds the initial CDT of `pslg` (Fig. A.1 Lines 1–2) and queues the encroached
    /// subsegments (Lines 3–5).
    pub fn new(pslg: &Pslg, params: Params) -> Result<Refiner, InputError> {
        let opts = BuildOptions {
            convex_hull: params.convex_hull,
            keep_exterior: params.keep_exterior,
        };
        if let Some(a) = params.max_area {
            if a.is_nan() || a <= 0.0 || !a.is_finite() {
                return Err(InputError::BadMaxArea { area: a });
            }
        }
        if !(0.0..=60.0).contains(&params.min_angle) {
            return Err(InputError::BadMinAngle {
                angle: params.min_angle,
            });
        }
        let InitialMesh {
            mesh,
            segments,
            vertex_input,
            input_map,
            notes,
            domain_area,
            input_radius,
            ..
        } = build(pslg, &opts)?;
        let info = (0..mesh.points.len())
            .map(|v| VertexInfo {
                kind: VertexKind::Input,
                parent: None,
                radius: input_radius[v],
                step: 0,
                deleted: None,
            })
            .collect();
        let mag = mesh
            .points
            .iter()
            .fold(0.0f64, |m, p| m.max(p.x.abs()).max(p.y.abs()));
        // The smallest input feature: the floor must not stop refinement from resolving it.
        let min_feature = input_radius
            .iter()
            .copied()
            .filter(|r| r.is_finite() && *r > 0.0)
            .fold(f64::INFINITY, f64::min);
        let ratio_bound = if params.min_angle > 0.0 {
            ratio_bound_for_angle(params.min_angle.min(60.0))
        } else {
            f64::INFINITY
        };
        let region_area = pslg.regions.iter().map(|r| r.max_area).collect();
        let mut seg_count = vec![0u8; mesh.points.len()];
        for sg in &segments {
            for v in [sg.a, sg.b] {
                seg_count[v as usize] = seg_count[v as usize].saturating_add(1);
            }
        }
        let apex = seg_count.iter().map(|&c| c >= 2).collect();
        let budget = params.max_steiner.unwrap_or(usize::MAX) as u64;
        let initial = mesh.num_triangles() as u64;
        let mut r = Refiner {
            tri_queue: TriQueue::new(params.queue),
            params,
            mesh,
            segments,
            info,
            apex,
            rejected: Vec::new(),
            notes,
            vertex_input,
            input_map,
            domain_area,
            region_area,
            ratio_bound,
            // Below this length a split would need more precision than doubles give.
            floor: (mag * FLOOR_RELATIVE)
                .min(min_feature / 8.0)
                .max(f64::MIN_POSITIVE),
            declined: BTreeSet::new(),
            seg_queue: VecDeque::new(),
            phase: Phase::Initial,
            steps: 0,
            steiner: 0,
            deleted: 0,
            unsplittable: 0,
            step_limit: budget
                .saturating_mul(8)
                .saturating_add(initial.saturating_mul(8))
                .saturating_add(1024),
            last: None,
            stop: None,
            scratch: Scratch::default(),
            cavity: Cavity::default(),
            new_tris: Vec::new(),
        };
        // Lines 3–5: test each subsegment of the initial triangulation for encroachment.
        for t in 0..r.mesh.num_slots() as u32 {
            if !r.mesh.is_alive(t) {
                continue;
            }
            for k in 0..3 {
                let e = 3 * t + k;
                if r.mesh.is_subsegment(e) {
                    let tw = r.mesh.twin[e as usize];
                    // Test each undirected subsegment once (from its lower half-edge).
                    if tw == NONE || e < tw {
                        r.check_subsegment(e);
                    }
                }
            }
        }
        Ok(r)
    }

    // ----- queries -----

    pub fn mesh(&self) -> &Mesh {
        &self.mesh
    }
    pub fn segments(&self) -> &[Segment] {
        &self.segments
    }
    pub fn vertex_info(&self, v: VertexId) -> &VertexInfo {
        &self.info[v as usize]
    }
    pub fn vertex_infos(&self) -> &[VertexInfo] {
        &self.info
    }
    pub fn rejected(&self) -> &[RejectedVertex] {
        &self.rejected
    }
    pub fn notes(&self) -> &[InputNote] {
        &self.notes
    }
    /// For each mesh vertex, the input vertex it came from (`NONE` for Steiner vertices and
    /// vertices made at crossings).
    pub fn vertex_input(&self, v: VertexId) -> u32 {
        self.vertex_input.get(v as usize).copied().unwrap_or(NONE)
    }
    /// For each input vertex, the mesh vertex it became.
    pub fn input_map(&self) -> &[VertexId] {
        &self.input_map
    }
    pub fn domain_area(&self) -> f64 {
        self.domain_area
    }
    pub fn steps(&self) -> u64 {
        self.steps
    }
    pub fn steiner_count(&self) -> usize {
        self.steiner
    }
    pub fn is_done(&self) -> bool {
        self.phase == Phase::Done
    }
    /// The circumradius-to-shortest-edge bound B.
    pub fn ratio_bound(&self) -> f64 {
        self.ratio_bound
    }
    /// The encroached subsegments waiting to be split, in order.
    pub fn seg_queue(&self) -> impl Iterator<Item = &SegEntry> {
        self.seg_queue.iter()
    }
    /// The bad triangles waiting, in the order they would be taken (stale entries removed).
    pub fn tri_queue(&self) -> Vec<BadTri> {
        self.tri_queue
            .snapshot()
            .into_iter()
            .filter(|b| self.is_current(b))
            .collect()
    }
    /// The final summary, once done.
    pub fn summary(&self) -> Option<&Summary> {
        self.last.as_ref()
    }

    fn is_current(&self, b: &BadTri) -> bool {
        self.mesh.is_alive(b.tri) && self.mesh.tri[b.tri as usize] == b.v
    }

    /// Is triangle `t` bad: skinny (ratio above B) or too large? Returns its queue entry.
    pub fn assess(&self, t: TriId) -> Option<BadTri> {
        let [a, b, c] = self.mesh.tri_points(t);
        let s = tri_shape(a, b, c);
        let skinny = s.ratio > self.ratio_bound;
        let mut limit = self.params.max_area;
        let reg = self.mesh.region[t as usize];
        if reg != 0 {
            if let Some(Some(r)) = self.region_area.get(reg as usize - 1) {
                limit = Some(limit.map_or(*r, |g| g.min(*r)));
            }
        }
        let large = limit.is_some_and(|m| s.area > m);
        let skinny = skinny && !(self.params.shells && self.bears_small_input_angle(t));
        if skinny || large {
            Some(BadTri {
                tri: t,
                v: self.mesh.tri[t as usize],
                ratio: s.ratio,
                too_large_only: !skinny,
            })
        } else {
            None
        }
    }

    /// Does triangle `t` have a corner below 60° between two subsegments, i.e. an input angle
    /// between two segments? Such a triangle cannot be improved by splitting it (§6.2).
    pub fn bears_small_input_angle(&self, t: TriId) -> bool {
        let m = &self.mesh;
        let pts = m.tri_points(t);
        (0..3u32).any(|k| {
            let (e_out, e_in) = (3 * t + k, 3 * t + (k + 2) % 3);
            if !(m.is_subsegment(e_out) && m.is_subsegment(e_in)) {
                return false;
            }
            let k = k as usize;
            let ang = angles_deg(pts[k], pts[(k + 1) % 3], pts[(k + 2) % 3])[0];
            ang < 60.0
        })
    }

    /// Where subsegment `s` is split: its midpoint, or with [`Params::shells`] and one end an
    /// apex, the point at the power of two from the apex that splits it most evenly (between
    /// a third and two thirds of its length; §6.2, Fig. 25). Returns the point and whether it
    /// lies on a shell.
    pub fn split_point(&self, s: &SubsegRef) -> (Point, bool) {
        let (x, y) = (self.mesh.pt(s.ends[0]), self.mesh.pt(s.ends[1]));
        let m = x.midpoint(y);
        if !self.params.shells {
            return (m, false);
        }
        let is_apex = |v: VertexId| self.apex.get(v as usize).copied().unwrap_or(false);
        let (ax, ay) = (is_apex(s.ends[0]), is_apex(s.ends[1]));
        let (a, b) = match (ax, ay) {
            (true, false) => (x, y),
            (false, true) => (y, x),
            _ => return (m, false),
        };
        let len = a.dist(b);
        let mut r = 2f64.powi(len.log2().floor() as i32);
        while r > len * (2.0 / 3.0) {
            r /= 2.0;
        }
        while r < len / 3.0 {
            r *= 2.0;
        }
        let p = a.add(b.sub(a).scale(r / len));
        if p == a || p == b || !p.is_finite() {
            return (m, false);
        }
        (p, true)
    }

    /// Which vertex, if any, encroaches upon the subsegment of half-edge `e`: the apex of
    /// either triangle beside it (Appendix A, Fig. A.4), the nearer to the midpoint.
    pub fn encroacher(&self, e: EdgeId) -> Option<VertexId> {
        let (x, y) = (self.mesh.org(e), self.mesh.dest(e));
        let (px, py) = (self.mesh.pt(x), self.mesh.pt(y));
        let m = px.midpoint(py);
        let mut best: Option<(f64, VertexId)> = None;
        for h in [e, self.mesh.twin[e as usize]] {
            if h == NONE {
                continue;
            }
            let w = self.mesh.apex(h);
            let pw = self.mesh.pt(w);
            if encroaches(self.params.encroachment, px, py, pw) {
                let d = pw.dist2(m);
                if best.is_none_or(|b| d < b.0) {
                    best = Some((d, w));
                }
            }
        }
        best.map(|b| b.1)
    }

    /// The subsegments encroached upon right now (by the apices beside them).
    pub fn encroached_subsegments(&self) -> Vec<SubsegRef> {
        let mut out = Vec::new();
        for t in self.mesh.triangles() {
            for k in 0..3 {
                let e = 3 * t + k;
                if !self.mesh.is_subsegment(e) {
                    continue;
                }
                let tw = self.mesh.twin[e as usize];
                if (tw == NONE || e < tw) && self.encroacher(e).is_some() {
                    out.push(self.subseg_ref(e));
                }
            }
        }
        out
    }

    /// The triangles that are bad right now.
    pub fn bad_triangles(&self) -> Vec<BadTri> {
        self.mesh
            .triangles()
            .filter_map(|t| self.assess(t))
            .collect()
    }

    fn subseg_ref(&self, e: EdgeId) -> SubsegRef {
        SubsegRef {
            seg: self.mesh.seg[e as usize],
            ends: [self.mesh.org(e), self.mesh.dest(e)],
        }
    }

    /// Was the subsegment of half-edge `e` declined for precision?
    fn is_declined(&self, e: EdgeId) -> bool {
        self.declined
            .contains(&sorted([self.mesh.org(e), self.mesh.dest(e)]))
    }

    /// Can this subsegment be split in double precision (and was it never declined)?
    fn splittable(&self, s: &SubsegRef) -> bool {
        if self.declined.contains(&sorted(s.ends)) {
            return false;
        }
        let (x, y) = (self.mesh.pt(s.ends[0]), self.mesh.pt(s.ends[1]));
        let m = x.midpoint(y);
        x.dist(y) / 2.0 >= self.floor && m != x && m != y
    }

    /// Queues the subsegment `e` if a vertex beside it encroaches upon it (Lines 4, 46–48, 52).
    fn check_subsegment(&mut self, e: EdgeId) -> bool {
        if self.is_declined(e) {
            return false;
        }
        if let Some(w) = self.encroacher(e) {
            self.seg_queue.push_back(SegEntry {
                ends: [self.mesh.org(e), self.mesh.dest(e)],
                by: Parent::Vertex(w),
            });
            true
        } else {
            false
        }
    }

    fn enqueue_if_bad(&mut self, t: TriId) {
        if let Some(b) = self.assess(t) {
            self.tri_queue.push(b);
        }
    }

    /// NEWVERTEX (Fig. A.2, Lines 50–55): after inserting `v`, queue the subsegments it
    /// encroaches upon and the bad triangles it created.
    fn new_vertex(&mut self, v: VertexId) {
        let tris = std::mem::take(&mut self.new_tris);
        for &t in &tris {
            // The edge opposite v: new triangles are (a, b, v), so it is edge 0.
            let e = 3 * t;
            debug_assert_eq!(self.mesh.apex(e), v);
            let pv = self.mesh.pt(v);
            if self.mesh.is_subsegment(e)
                && !self.is_declined(e)
                && encroaches(
                    self.params.encroachment,
                    self.mesh.pt(self.mesh.org(e)),
                    self.mesh.pt(self.mesh.dest(e)),
                    pv,
                )
            {
                self.seg_queue.push_back(SegEntry {
                    ends: [self.mesh.org(e), self.mesh.dest(e)],
                    by: Parent::Vertex(v),
                });
            } else if self.phase == Phase::Refining {
                self.enqueue_if_bad(t);
            }
        }
        self.new_tris = tris;
    }

    /// Records the new vertex `v` (already added at its point), replaces the current cavity
    /// by its fan (Line 16 / Line 44), and runs NEWVERTEX (Line 17 / Line 45).
    fn commit_vertex(
        &mut self,
        v: VertexId,
        kind: VertexKind,
        parent: Option<Parent>,
        radius: f64,
        repaired: bool,
    ) {
        self.info.push(VertexInfo {
            kind,
            parent,
            radius,
            step: self.steps + 1,
            deleted: None,
        });
        self.vertex_input.push(NONE);
        self.steiner += 1;
        let mut nt = std::mem::take(&mut self.new_tris);
        let cav = std::mem::take(&mut self.cavity);
        self.mesh.commit_cavity(&mut self.scratch, &cav, v, &mut nt);
        self.cavity = cav;
        self.new_tris = nt;
        self.new_vertex(v);
        if repaired {
            self.relegalize();
        }
    }

    /// After a cavity that had to leave a triangle out (a point within rounding of a cavity
    /// edge), restore the constrained Delaunay property around the new triangles by flips.
    fn relegalize(&mut self) {
        let mut stack: Vec<EdgeId> = self
            .new_tris
            .iter()
            .flat_map(|&t| [3 * t, 3 * t + 1, 3 * t + 2])
            .collect();
        let mut changed = Vec::new();
        self.mesh.legalize(&mut stack, &mut changed);
        changed.sort_unstable();
        changed.dedup();
        for t in changed {
            if self.mesh.is_alive(t) && self.phase == Phase::Refining {
                self.enqueue_if_bad(t);
            }
        }
    }

    /// The subsegment with ends `a`, `b`, if it is still an edge of the mesh (Line 38).
    fn find_subsegment(&self, a: VertexId, b: VertexId) -> Option<EdgeId> {
        if self
            .mesh
            .vert_edge
            .get(a as usize)
            .is_none_or(|&e| e == NONE)
        {
            return None;
        }
        self.mesh
            .find_undirected(a, b)
            .filter(|&e| self.mesh.is_subsegment(e))
    }

    /// Free vertices strictly inside the diametral circle of subsegment `e` and visible from
    /// its midpoint (§4.1, §6.4, Fig. A.2 Line 40), in increasing id order.
    pub fn free_vertices_to_delete(&self, e: EdgeId) -> Vec<VertexId> {
        let (x, y) = (
            self.mesh.pt(self.mesh.org(e)),
            self.mesh.pt(self.mesh.dest(e)),
        );
        let m = x.midpoint(y);
        let r2 = x.dist2(y) / 4.0;
        let mut seen: Vec<TriId> = Vec::new();
        let mut stack: Vec<TriId> = Vec::new();
        for h in [e, self.mesh.twin[e as usize]] {
            if h != NONE {
                stack.push(h / 3);
                seen.push(h / 3);
            }
        }
        let mut found: Vec<VertexId> = Vec::new();
        while let Some(t) = stack.pop() {
            for k in 0..3 {
                let h = 3 * t + k;
                let w = self.mesh.org(h);
                if self.info[w as usize].kind == VertexKind::Free
                    && in_diametral_circle(x, y, self.mesh.pt(w))
                    && !found.contains(&w)
                {
                    found.push(w);
                }
                let tw = self.mesh.twin[h as usize];
                if tw == NONE || self.mesh.is_subsegment(h) || seen.contains(&(tw / 3)) {
                    continue;
                }
                // Cross only edges that reach into the disk.
                let (a, b) = (
                    self.mesh.pt(self.mesh.org(h)),
                    self.mesh.pt(self.mesh.dest(h)),
                );
                if seg_point_dist2(a, b, m) < r2 {
                    seen.push(tw / 3);
                    stack.push(tw / 3);
                }
            }
        }
        found.sort_unstable();
        let tw = self.mesh.twin[e as usize];
        found.retain(|&w| {
            let pw = self.mesh.pt(w);
            // Start on w's side of the subsegment.
            let start = if orient2d(x, y, pw) > 0.0 {
                e / 3
            } else if tw != NONE {
                tw / 3
            } else {
                return false;
            };
            matches!(self.mesh.walk(start, m, pw), Walk::Found(_))
        });
        found
    }

    fn record_cavity(&self) -> Vec<[VertexId; 3]> {
        self.cavity
            .tris
            .iter()
            .map(|&t| self.mesh.tri[t as usize])
            .collect()
    }

    fn budget_left(&self) -> bool {
        self.params.max_steiner.is_none_or(|m| self.steiner < m)
    }

    fn finish(&mut self, stop: Stop) -> Event {
        self.phase = Phase::Done;
        self.stop = Some(stop);
        let s = self.compute_summary(stop);
        self.last = Some(s.clone());
        Event::Finished(s)
    }

    /// Statistics of the mesh as it stands.
    pub fn compute_summary(&self, stop: Stop) -> Summary {
        let mut min_angle = f64::INFINITY;
        let mut max_angle: f64 = 0.0;
        let mut bad = 0;
        for t in self.mesh.triangles() {
            let [a, b, c] = self.mesh.tri_points(t);
            let ang = angles_deg(a, b, c);
            for x in ang {
                min_angle = min_angle.min(x);
                max_angle = max_angle.max(x);
            }
            if self.assess(t).is_some() {
                bad += 1;
            }
        }
        let vertices = self.mesh.vert_edge.iter().filter(|&&e| e != NONE).count();
        Summary {
            complete: matches!(stop, Stop::Converged) && bad == 0,
            stop,
            steps: self.steps,
            vertices,
            triangles: self.mesh.num_triangles(),
            steiner: self.steiner,
            rejected: self.rejected.len(),
            deleted: self.deleted,
            unsplittable: self.unsplittable,
            bad_remaining: bad,
            min_angle: if min_angle.is_finite() {
                min_angle
            } else {
                0.0
            },
            max_angle,
        }
    }

    /// Runs to the end and returns the final summary.
    pub fn run(&mut self) -> Summary {
        loop {
            if let Event::Finished(s) = self.step() {
                return s;
            }
        }
    }

    /// Performs one action and returns its event. After the final [`Event::Finished`],
    /// further calls return it again.
    pub fn step(&mut self) -> Event {
        if self.phase == Phase::Done {
            let s = self
                .last
                .clone()
                .unwrap_or_else(|| self.compute_summary(Stop::Converged));
            return Event::Finished(s);
        }
        if self.steps >= self.step_limit {
            return self.finish(Stop::StepLimit);
        }
        let ev = self.step_inner();
        if !matches!(ev, Event::Finished(_)) {
            self.steps += 1;
        }
        ev
    }

    fn step_inner(&mut self) -> Event {
        loop {
            // Encroached subsegments first (Lines 6, 25, 36–49).
            while let Some(entry) = self.seg_queue.front().copied() {
                let Some(e) = self.find_subsegment(entry.ends[0], entry.ends[1]) else {
                    self.seg_queue.pop_front();
                    continue; // Line 38: no longer an edge
                };
                if let Some(ev) = self.split_subsegment(e, entry) {
                    return ev;
                }
            }
            if self.phase == Phase::Initial {
                // Lines 7–9: queue every bad triangle.
                self.phase = Phase::Refining;
                let ts: Vec<TriId> = self.mesh.triangles().collect();
                for t in ts {
                    self.enqueue_if_bad(t);
                }
                continue;
            }
            // Lines 10–25.
            let Some(bad) = self.tri_queue.pop() else {
                let stop = if self.unsplittable > 0 {
                    Stop::PrecisionLimit
                } else {
                    Stop::Converged
                };
                return self.finish(stop);
            };
            if !self.is_current(&bad) {
                continue; // Line 12: t no longer exists
            }
            return self.split_triangle(bad);
        }
    }

    /// Lines 37–49 for the subsegment `e` at the head of `Q_s`. Returns `None` if the entry
    /// was consumed without an event.
    fn split_subsegment(&mut self, e: EdgeId, entry: SegEntry) -> Option<Event> {
        let sub = self.subseg_ref(e);
        let (x, y) = (self.mesh.pt(sub.ends[0]), self.mesh.pt(sub.ends[1]));
        let len = x.dist(y);
        let (m, on_shell) = self.split_point(&sub);
        if !self.splittable(&sub) {
            self.seg_queue.pop_front();
            self.unsplittable += 1;
            self.declined.insert(sorted(sub.ends));
            return Some(Event::Unsplittable {
                what: Unsplittable::Subsegment(sub),
                why: "it is too short to split in double precision".into(),
            });
        }
        // Line 40 (lenses): delete free vertices in the diametral circle, one per step.
        if self.params.encroachment == Encroachment::DiametralLens {
            if let Some(&w) = self.free_vertices_to_delete(e).first() {
                let at = self.mesh.pt(w);
                let mut changed = std::mem::take(&mut self.new_tris);
                if self.mesh.delete_vertex(w, &mut changed) {
                    self.deleted += 1;
                    self.info[w as usize].deleted = Some(self.steps + 1);
                    // Lines 41–43, and the subsegments the new triangles expose.
                    for &t in &changed {
                        if self.phase == Phase::Refining {
                            self.enqueue_if_bad(t);
                        }
                        for k in 0..3 {
                            let h = 3 * t + k;
                            let ends = [self.mesh.org(h), self.mesh.dest(h)];
                            if self.mesh.is_subsegment(h) && sorted(ends) != sorted(sub.ends) {
                                self.check_subsegment(h);
                            }
                        }
                    }
                    self.new_tris = changed;
                    return Some(Event::DeleteVertex {
                        vertex: w,
                        at,
                        subsegment: sub,
                    });
                }
                self.new_tris = changed;
            }
        }
        if !self.budget_left() {
            return Some(self.finish(Stop::SteinerBudget));
        }
        let tw = self.mesh.twin[e as usize];
        let seeds: Vec<TriId> = if tw == NONE {
            vec![e / 3]
        } else {
            vec![e / 3, tw / 3]
        };
        let mut cav = std::mem::take(&mut self.cavity);
        let ok = self
            .mesh
            .valid_cavity(&mut self.scratch, &seeds, m, Some(e), &mut cav);
        self.cavity = cav;
        let repaired = ok == Ok(true);
        if ok.is_err() {
            self.seg_queue.pop_front();
            self.unsplittable += 1;
            self.declined.insert(sorted(sub.ends));
            return Some(Event::Unsplittable {
                what: Unsplittable::Subsegment(sub),
                why: "its midpoint cannot be inserted without inverting a triangle (precision)"
                    .into(),
            });
        }
        self.seg_queue.pop_front();
        let cavity = self.record_cavity();
        let v = self.mesh.add_vertex(m);
        let (parent, radius, reason) = match entry.by {
            Parent::Vertex(p) if self.info[p as usize].deleted.is_none() => (
                Some(Parent::Vertex(p)),
                m.dist(self.mesh.pt(p)),
                SplitReason::EncroachedByVertex(p),
            ),
            Parent::Vertex(p) => (
                Some(Parent::Vertex(p)),
                len / 2.0,
                SplitReason::EncroachedByVertex(p),
            ),
            Parent::Rejected(r) => (
                Some(Parent::Rejected(r)),
                len / 2.0,
                SplitReason::EncroachedByRejected(r),
            ),
        };
        self.commit_vertex(v, VertexKind::Segment, parent, radius, repaired);
        // Lines 46–49: the two halves may be encroached by their other apices.
        for end in sub.ends {
            if let Some(h) = self.mesh.find_undirected(end, v) {
                self.check_subsegment(h);
            }
        }
        Some(Event::SplitSubsegment {
            subsegment: sub,
            at: m,
            vertex: v,
            on_shell,
            reason,
            radius,
            cavity,
        })
    }

    /// Lines 11–25 for the bad triangle `bad`.
    fn split_triangle(&mut self, bad: BadTri) -> Event {
        let t = bad.tri;
        let [a, b, c] = self.mesh.tri_points(t);
        let shape = tri_shape(a, b, c);
        let Some(cc) = circumcenter(a, b, c) else {
            self.unsplittable += 1;
            return Event::Unsplittable {
                what: Unsplittable::Triangle(bad.v),
                why: "it is degenerate".into(),
            };
        };
        if shape.shortest < self.floor {
            self.unsplittable += 1;
            return Event::Unsplittable {
                what: Unsplittable::Triangle(bad.v),
                why: "its shortest edge is at the limit of double precision".into(),
            };
        }
        if !self.budget_left() {
            self.tri_queue.push(bad);
            return self.finish(Stop::SteinerBudget);
        }
        // Parent: the most recently inserted endpoint of the shortest edge (§3.3).
        let k = shape.shortest_edge;
        let (u, w) = (bad.v[k], bad.v[(k + 1) % 3]);
        let parent = Some(Parent::Vertex(u.max(w)));
        let radius = cc.dist(a);
        // Line 14: locate c by walking from the centroid (Appendix A); a subsegment in the
        // way is encroached.
        let centroid = Point::new((a.x + b.x + c.x) / 3.0, (a.y + b.y + c.y) / 3.0);
        let mut encroached: Vec<EdgeId> = Vec::new();
        let mut repaired = false;
        match self.mesh.walk(t, centroid, cc) {
            Walk::Blocked(e) => encroached.push(e),
            Walk::Lost => {
                self.unsplittable += 1;
                return Event::Unsplittable {
                    what: Unsplittable::Triangle(bad.v),
                    why: "its circumcenter could not be located (precision)".into(),
                };
            }
            Walk::Found(t0) => {
                let mut cav = std::mem::take(&mut self.cavity);
                let ok = self
                    .mesh
                    .valid_cavity(&mut self.scratch, &[t0], cc, None, &mut cav);
                self.cavity = cav;
                repaired = ok == Ok(true);
                if ok.is_err() {
                    // The circumcenter coincides with a vertex or lies on an edge to double
                    // precision: it encroaches if that edge is a subsegment.
                    let on_sub = self.cavity.boundary.iter().copied().find(|&e| {
                        self.mesh.is_subsegment(e)
                            && orient2d(
                                self.mesh.pt(self.mesh.org(e)),
                                self.mesh.pt(self.mesh.dest(e)),
                                cc,
                            ) <= 0.0
                    });
                    match on_sub {
                        Some(e) => encroached.push(e),
                        None => {
                            self.unsplittable += 1;
                            return Event::Unsplittable {
                                what: Unsplittable::Triangle(bad.v),
                                why: "its circumcenter cannot be inserted (precision)".into(),
                            };
                        }
                    }
                } else {
                    for &e in &self.cavity.boundary {
                        if self.mesh.is_subsegment(e)
                            && encroaches(
                                self.params.encroachment,
                                self.mesh.pt(self.mesh.org(e)),
                                self.mesh.pt(self.mesh.dest(e)),
                                cc,
                            )
                        {
                            encroached.push(e);
                        }
                    }
                }
            }
        }
        if encroached.is_empty() {
            // Line 16–17.
            let cavity = self.record_cavity();
            let v = self.mesh.add_vertex(cc);
            self.commit_vertex(v, VertexKind::Free, parent, radius, repaired);
            return Event::InsertCircumcenter {
                tri: bad.v,
                at: cc,
                vertex: v,
                ratio: bad.ratio,
                too_large_only: bad.too_large_only,
                radius,
                cavity,
            };
        }
        // Lines 18–25: reject c; queue what it encroaches; put t back.
        let rid = self.rejected.len() as u32;
        self.rejected.push(RejectedVertex {
            at: cc,
            parent,
            radius,
            step: self.steps + 1,
            tri: bad.v,
        });
        let mut subs: Vec<SubsegRef> = Vec::new();
        for &e in &encroached {
            let s = self.subseg_ref(e);
            let key = |r: &SubsegRef| (r.ends[0].min(r.ends[1]), r.ends[0].max(r.ends[1]));
            if subs.iter().any(|x| key(x) == key(&s)) {
                continue;
            }
            subs.push(s);
            if !self.splittable(&s) {
                continue; // declined for precision: do not put t back for it
            }
            self.seg_queue.push_back(SegEntry {
                ends: s.ends,
                by: Parent::Rejected(rid),
            });
        }
        if !self.seg_queue.is_empty() {
            self.tri_queue.push(bad); // Line 24
        } else {
            self.unsplittable += 1;
        }
        Event::RejectCircumcenter {
            tri: bad.v,
            at: cc,
            rejected: rid,
            ratio: bad.ratio,
            encroached: subs,
        }
    }

    /// The full invariant check: the mesh's own (conformity, orientation, constrained
    /// Delaunay), every segment the union of its subsegments, and the domain's area.
    pub fn check(&self) -> Result<(), String> {
        self.mesh.check_topology(true)?;
        self.check_segments()?;
        let area = self.mesh.area();
        let tol = 1e-9 * self.domain_area.abs() + 1e-300;
        if (area - self.domain_area).abs() > tol {
            return Err(format!(
                "the mesh covers an area of {area}, the domain {}",
                self.domain_area
            ));
        }
        for (v, &e) in self.mesh.vert_edge.iter().enumerate() {
            if e != NONE && self.info[v].deleted.is_some() {
                return Err(format!("vertex {v} was deleted but is still in the mesh"));
            }
        }
        Ok(())
    }

    /// Every segment is a chain of subsegments from one end to the other, and every
    /// subsegment belongs to the chain of its segment.
    fn check_segments(&self) -> Result<(), String> {
        let mut count = vec![0usize; self.segments.len()];
        for t in self.mesh.triangles() {
            for k in 0..3 {
                let e = 3 * t + k;
                let s = self.mesh.seg[e as usize];
                if s != NONE {
                    let tw = self.mesh.twin[e as usize];
                    if tw == NONE || e < tw {
                        count[s as usize] += 1;
                    }
                }
            }
        }
        for (i, s) in self.segments.iter().enumerate() {
            if self.mesh.vert_edge[s.a as usize] == NONE {
                if count[i] == 0 {
                    continue; // a segment outside the domain (in a hole)
                }
                return Err(format!(
                    "segment {i} has subsegments but its end {} is gone",
                    s.a
                ));
            }
            let mut prev = NONE;
            let mut u = s.a;
            let mut n = 0;
            while u != s.b {
                let mut nextv = NONE;
                self.mesh.for_each_out_edge(u, |e| {
                    for (h, w) in [
                        (e, self.mesh.dest(e)),
                        (crate::mesh::prev(e), self.mesh.org(crate::mesh::prev(e))),
                    ] {
                        if self.mesh.seg[h as usize] == i as u32 && w != prev {
                            nextv = w;
                            return false;
                        }
                    }
                    true
                });
                if nextv == NONE {
                    if count[i] == 0 {
                        break; // outside the domain entirely
                    }
                    return Err(format!(
                        "segment {i} ({}-{}) is broken at vertex {u}",
                        s.a, s.b
                    ));
                }
                n += 1;
                if n > count[i] {
                    return Err(format!(
                        "segment {i} ({}-{}) does not reach its end",
                        s.a, s.b
                    ));
                }
                prev = u;
                u = nextv;
            }
            if n != count[i] {
                return Err(format!(
                    "segment {i} has {} subsegments but its chain has {n}",
                    count[i]
                ));
            }
        }
        Ok(())
    }

    /// Checks the guarantees of a completed run (§3.1): no triangle worse than the bound and,
    /// with diametral circles, no encroached subsegment, so the mesh is Delaunay.
    pub fn check_quality(&self) -> Result<(), String> {
        for t in self.mesh.triangles() {
            if let Some(b) = self.assess(t) {
                return Err(format!(
                    "triangle {:?} is still bad (ratio {:.4}, bound {:.4}, too large only: {})",
                    b.v, b.ratio, self.ratio_bound, b.too_large_only
                ));
            }
        }
        if let Some(s) = self.encroached_subsegments().first() {
            return Err(format!("subsegment {:?} is still encroached", s.ends));
        }
        Ok(())
    }
}

fn sorted(e: [VertexId; 2]) -> (VertexId, VertexId) {
    (e[0].min(e[1]), e[0].max(e[1]))
}

fn seg_point_dist2(a: Point, b: Point, p: Point) -> f64 {
    let ab = b.sub(a);
    let l = ab.norm2();
    if l == 0.0 {
        return a.dist2(p);
    }
    let t = (p.sub(a).dot(ab) / l).clamp(0.0, 1.0);
    a.add(ab.scale(t)).dist2(p)
}
