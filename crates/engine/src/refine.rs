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
use crate::cluster::{cluster_at, is_power_of_two, Cluster};
use crate::geometry::{
    angles_deg, circumcenter, encroaches, in_diametral_circle, orient2d, ratio_bound_for_angle,
    tri_shape, Encroachment, Point,
};
use crate::mesh::{EdgeId, Mesh, TriId, VertexId, NONE};
use crate::pslg::{InputError, InputNote, Pslg};
use crate::queue::{BadTri, QueueOrder, TriQueue};
use crate::trace::{
    DeclineWhy, DeclinedSplit, Event, Parent, SplitKind, SplitReason, Stop, SubsegRef, Summary,
    Unsplittable,
};
use serde::{Deserialize, Serialize};
use std::collections::{BTreeSet, VecDeque};

/// Edges shorter than this fraction of the largest coordinate magnitude are not split (unless
/// the input itself has smaller features, then the floor is an eighth of the smallest): the
/// midpoint of such an edge is only some 70,000 units in the last place from its ends. This
/// is what stops a cascade toward ever-shorter edges (Fig. 24) when nothing else does.
pub const FLOOR_RELATIVE: f64 = 1.0 / (1u64 << 36) as f64;

/// The floor never goes below this fraction of the coordinates, however small the input's
/// features: below it (a few hundred units in the last place) a split point's rounding is a
/// visible fraction of the subsegment and the constrained Delaunay property is lost.
pub const FLOOR_MIN_RELATIVE: f64 = 1.0 / (1u64 << 44) as f64;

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
    /// The Terminator (§6.3, Figs. A.1–A.2): concentric shells plus SPLITPERMITTED, which
    /// declines subsegment splits that would create an edge shorter than an existing one at a
    /// small input angle. Implies [`Params::shells`]; triangles are judged by their
    /// non-input angles only (Fig. A.1, Line 8).
    pub terminator: Option<TerminatorOptions>,
    /// Range-restricted segment splitting (§7.3, Fig. 36): subsegment lengths kept of the
    /// form `c·2^x`, `c` in `[1, √2)` for circles or `[1, √3)` for lenses and Chew; shells
    /// take priority at apices.
    pub range_restricted: bool,
    /// A stronger quality bound away from segments (§7.2).
    pub interior: Option<InteriorBound>,
    /// Corner-lopping (§6.1, Fig. 22) as a comparison mode: small input angles are cut off by
    /// shields of radius lfs(a)/3 before refinement and filled with fans afterwards.
    pub corner_lop: bool,
    /// Off-centers (Üngör; Triangle 1.6): insert the point on the bisector of the shortest
    /// edge that makes a triangle of exactly the angle bound with it, when that point is
    /// nearer the edge than the circumcenter. Beyond the paper.
    pub offcenter: bool,
}

/// The Terminator's options (§6.3): which of SPLITPERMITTED's conditions may permit a split,
/// and how `d` of Line 19 is measured.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(default)]
pub struct TerminatorOptions {
    /// A: `r_min ≥ d` — no new edge shorter than an existing one.
    pub a: bool,
    /// B: the triangle is too large (area bound).
    pub b: bool,
    /// C: the subsegment's length is not a power of two.
    pub c: bool,
    /// D: the subsegment has a cluster at each end.
    pub d: bool,
    /// E: the cluster has a shorter subsegment.
    pub e: bool,
    /// F: no ancestor of the new vertex lies in the relative interior of the segment.
    pub f: bool,
    /// `d` of Fig. A.1 Line 19.
    pub radius: RadiusRule,
}

impl Default for TerminatorOptions {
    fn default() -> Self {
        TerminatorOptions {
            a: true,
            b: true,
            c: true,
            d: true,
            e: true,
            f: true,
            radius: RadiusRule::Grandparent,
        }
    }
}

impl TerminatorOptions {
    /// Parses a set of condition letters, e.g. `"ABCDE"` (F off) or `"ACE"`; a `d`-rule
    /// suffix `+edge` selects the shortest-edge substitute of §6.5.
    pub fn parse(s: &str) -> Result<TerminatorOptions, String> {
        let (letters, rule) = match s.split_once('+') {
            Some((l, r)) => (l, Some(r)),
            None => (s, None),
        };
        let mut o = TerminatorOptions {
            a: false,
            b: false,
            c: false,
            d: false,
            e: false,
            f: false,
            radius: RadiusRule::Grandparent,
        };
        for ch in letters.chars() {
            match ch.to_ascii_uppercase() {
                'A' => o.a = true,
                'B' => o.b = true,
                'C' => o.c = true,
                'D' => o.d = true,
                'E' => o.e = true,
                'F' => o.f = true,
                _ => {
                    return Err(format!(
                        "unknown Terminator condition '{ch}' (the conditions are A–F)"
                    ))
                }
            }
        }
        match rule {
            None | Some("rg") | Some("grandparent") => {}
            Some("edge") | Some("shortest") => o.radius = RadiusRule::ShortestEdge,
            Some(r) => return Err(format!("unknown rule '{r}' for d (use +rg or +edge)")),
        }
        Ok(o)
    }

    /// The enabled conditions as letters.
    pub fn letters(&self) -> String {
        [
            (self.a, 'A'),
            (self.b, 'B'),
            (self.c, 'C'),
            (self.d, 'D'),
            (self.e, 'E'),
            (self.f, 'F'),
        ]
        .iter()
        .filter(|x| x.0)
        .map(|x| x.1)
        .collect()
    }
}

/// How the Terminator measures `d` (Fig. A.1, Line 19).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum RadiusRule {
    /// `d = r_g`, the insertion radius of the youngest endpoint of the triangle's shortest
    /// edge (the rejected circumcenter's parent, the new vertex's grandparent).
    #[default]
    Grandparent,
    /// `d` = the length of the triangle's shortest edge (§6.5's substitute).
    ShortestEdge,
}

/// The two strategies of §7.2 for a better bound away from segments.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum InteriorBound {
    /// B = 1 (30°) for triangles with no vertex in a segment's interior; the chosen bound
    /// for the others.
    SegmentFree,
    /// Try every triangle with ratio above 1; when its circumcenter encroaches, split only
    /// subsegments whose midpoint's insertion radius (half the length) is at least the
    /// triangle's shortest edge. Triangles above the chosen bound are split as usual.
    RadiusGuarded,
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
            terminator: None,
            range_restricted: false,
            interior: None,
            corner_lop: false,
            offcenter: false,
        }
    }
}

impl Params {
    /// Concentric-shell splitting is on (by itself or as part of the Terminator).
    pub fn uses_shells(&self) -> bool {
        self.shells || self.terminator.is_some()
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
    /// For a segment vertex, the segment whose interior it lies in ([`NONE`] otherwise).
    #[serde(default = "none_u32")]
    pub seg: u32,
}

fn none_u32() -> u32 {
    NONE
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
    declined_splits: usize,
    /// Subsegments (by sorted ends) that could not be split; never queued again.
    declined: BTreeSet<(VertexId, VertexId)>,
    step_limit: u64,
    last: Option<Summary>,
    stop: Option<Stop>,
    scratch: Scratch,
    cavity: Cavity,
    new_tris: Vec<TriId>,
    /// Corners still to fill (corner-lopping, §6.1), and the area they will give back.
    lops: VecDeque<LopCorner>,
    lopped_pending: f64,
}

/// A lopped corner waiting for its fan (§6.1), in the refiner's vertex numbering.
#[derive(Clone, Debug)]
struct LopCorner {
    apex: VertexId,
    chords: Vec<(VertexId, VertexId)>,
    spokes: Vec<(VertexId, u32)>,
    area: f64,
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
        // Corner-lopping (§6.1) refines a modified PSLG X' and fills the corners at the end.
        let (built, lop) = if params.corner_lop {
            let orig = build(pslg, &opts)?;
            let plan = crate::lop::plan(&orig, pslg);
            // X' already has the hull's edges as segments (when meshing the hull): its own
            // hull would include the lopped apices again.
            let xopts = BuildOptions {
                convex_hull: false,
                keep_exterior: opts.keep_exterior,
            };
            let built_x = build(&plan.pslg, &xopts);
            let lopped: f64 = plan.corners.iter().map(|c| c.area).sum();
            // The plan must account for the domain exactly: X' plus the lopped corners.
            let consistent = built_x.as_ref().is_ok_and(|x| {
                (x.domain_area + lopped - orig.domain_area).abs()
                    <= 1e-7 * orig.domain_area.abs() + 1e-300
            });
            if !consistent {
                let mut im = orig;
                im.notes.push(InputNote::CornerLoppingSkipped);
                return Self::from_initial(im, None, pslg, params);
            }
            let mut im = built_x?;
            let n0 = orig.mesh.points.len();
            let xmap = im.input_map.clone();
            // X' keeps the original mesh's vertices first: compose the vertex maps.
            for vi in im.vertex_input.iter_mut() {
                *vi = if (*vi as usize) < n0 {
                    orig.vertex_input[*vi as usize]
                } else {
                    NONE
                };
            }
            im.input_map = orig
                .input_map
                .iter()
                .map(|&v| im.input_map.get(v as usize).copied().unwrap_or(NONE))
                .collect();
            for sg in im.segments.iter_mut() {
                sg.input = plan
                    .segment_input
                    .get(sg.input as usize)
                    .copied()
                    .unwrap_or(NONE);
            }
            let corners: Vec<LopCorner> = plan
                .corners
                .iter()
                .map(|c| {
                    let xm = |v: usize| xmap.get(v).copied().unwrap_or(NONE);
                    LopCorner {
                        apex: xm(c.apex),
                        chords: c
                            .chords
                            .iter()
                            .map(|ch| sorted([xm(ch[0]), xm(ch[1])]))
                            .collect(),
                        spokes: c.spokes.iter().map(|&(v, inp)| (xm(v), inp)).collect(),
                        area: c.area,
                    }
                })
                .collect();
            im.notes = orig.notes;
            im.domain_area = orig.domain_area;
            // X' numbers its input like the original: its input map is the composed one.
            (im, Some((corners, lopped)))
        } else {
            (build(pslg, &opts)?, None)
        };
        Self::from_initial(built, lop, pslg, params)
    }

    /// The refiner of an initial mesh (Lines 1–2 done): queues the encroached subsegments.
    fn from_initial(
        built: InitialMesh,
        lop: Option<(Vec<LopCorner>, f64)>,
        pslg: &Pslg,
        params: Params,
    ) -> Result<Refiner, InputError> {
        let (lops, lopped_pending) = lop.unwrap_or_default();
        let mut built = built;
        // Crossings are split at computed points (rounded off both segments' lines); spade's
        // triangulation around them can then miss the constrained Delaunay property by a flip.
        // Restore it with Lawson's flips (found by the robustness tests).
        if built.notes.iter().any(|n| {
            matches!(
                n,
                InputNote::SegmentsCross { .. }
                    | InputNote::SegmentsOverlap { .. }
                    | InputNote::VertexOnSegment { .. }
            )
        }) {
            let m = &mut built.mesh;
            let mut stack: Vec<EdgeId> = m
                .triangles()
                .flat_map(|t| [3 * t, 3 * t + 1, 3 * t + 2])
                .collect();
            let mut changed = Vec::new();
            m.legalize(&mut stack, &mut changed);
            for t in changed {
                if m.is_alive(t) {
                    m.touch_tri(t);
                }
            }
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
        } = built;
        let info = (0..mesh.points.len())
            .map(|v| VertexInfo {
                kind: VertexKind::Input,
                parent: None,
                radius: input_radius[v],
                step: 0,
                deleted: None,
                seg: NONE,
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
            // Never below ~2^-44 of the coordinates: a subsegment a few hundred ulps long has
            // midpoints off its line by a visible fraction of its length, and the mesh around
            // it can no longer be kept constrained Delaunay (found by the robustness tests).
            floor: (mag * FLOOR_RELATIVE)
                .min(min_feature / 8.0)
                .max(mag * FLOOR_MIN_RELATIVE)
                .max(f64::MIN_POSITIVE),
            declined: BTreeSet::new(),
            seg_queue: VecDeque::new(),
            phase: Phase::Initial,
            steps: 0,
            steiner: 0,
            deleted: 0,
            unsplittable: 0,
            declined_splits: 0,
            step_limit: budget
                .saturating_mul(8)
                .saturating_add(initial.saturating_mul(8))
                .saturating_add(1024),
            last: None,
            stop: None,
            scratch: Scratch::default(),
            cavity: Cavity::default(),
            new_tris: Vec::new(),
            lops: lops.into(),
            lopped_pending,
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
    ///
    /// With the Terminator only non-input angles count (Fig. A.1, Line 8): a corner between
    /// two subsegments is the input's angle and cannot be improved. With concentric shells
    /// alone, a triangle bearing a small input angle is left alone entirely (§6.2). With
    /// [`InteriorBound::SegmentFree`] the bound is B = 1 for triangles without segment
    /// vertices; with [`InteriorBound::RadiusGuarded`] triangles between 1 and B are queued
    /// as `soft` (§7.2).
    pub fn assess(&self, t: TriId) -> Option<BadTri> {
        let [a, b, c] = self.mesh.tri_points(t);
        let s = tri_shape(a, b, c);
        let large = self.area_limit(t).is_some_and(|m| s.area > m);
        let ratio = if self.params.terminator.is_some() {
            self.non_input_ratio(t, &s)
        } else if self.params.shells && self.bears_small_input_angle(t) {
            0.0
        } else {
            s.ratio
        };
        let bound = match self.params.interior {
            Some(InteriorBound::SegmentFree) if !self.touches_segment_interior(t) => {
                self.ratio_bound.min(1.0)
            }
            _ => self.ratio_bound,
        };
        let skinny = ratio > bound;
        let soft = !skinny
            && !large
            && self.params.interior == Some(InteriorBound::RadiusGuarded)
            && ratio > 1.0;
        if skinny || large || soft {
            Some(BadTri {
                tri: t,
                v: self.mesh.tri[t as usize],
                ratio,
                too_large_only: !skinny && !soft,
                soft,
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

    /// Does triangle `t` have a vertex in the interior of a segment (§7.2)?
    fn touches_segment_interior(&self, t: TriId) -> bool {
        self.mesh.tri[t as usize]
            .iter()
            .any(|&v| self.info[v as usize].kind == VertexKind::Segment)
    }

    /// The circumradius over the opposite edge, largest over the corners that are not input
    /// angles (not between two subsegments): `R/|opp| > B` iff that corner's angle is below θ.
    pub fn non_input_ratio(&self, t: TriId, s: &crate::geometry::TriShape) -> f64 {
        let m = &self.mesh;
        let [a, b, c] = m.tri_points(t);
        let l = crate::geometry::edge_lengths2(a, b, c);
        let r = s.ratio * s.shortest;
        let mut worst: f64 = 0.0;
        for k in 0..3u32 {
            let (e_out, e_in) = (3 * t + k, 3 * t + (k + 2) % 3);
            if m.is_subsegment(e_out) && m.is_subsegment(e_in) {
                continue;
            }
            let opp = l[((k + 1) % 3) as usize].sqrt();
            worst = worst.max(if opp > 0.0 { r / opp } else { f64::INFINITY });
        }
        if s.ratio.is_infinite() {
            return f64::INFINITY;
        }
        worst
    }

    /// Where subsegment `s` is split, and how:
    /// - with concentric shells (§6.2, Fig. 25; part of the Terminator) and an end that is an
    ///   apex (an input vertex shared with another segment), at the power of two from that
    ///   apex that splits it most evenly (if both ends are apices, the lower-numbered one's
    ///   shells are used, as §6.2 allows either);
    /// - else with range-restricted splitting (§7.3), a subsegment of illegal length is split
    ///   so that both pieces are legal;
    /// - else at its midpoint.
    pub fn split_point(&self, s: &SubsegRef) -> (Point, SplitKind) {
        let (x, y) = (self.mesh.pt(s.ends[0]), self.mesh.pt(s.ends[1]));
        let m = x.midpoint(y);
        let is_apex = |v: VertexId| self.apex.get(v as usize).copied().unwrap_or(false);
        // A deterministic choice of the "first" end, independent of the edge's direction.
        let lo_first = s.ends[0] < s.ends[1];
        if self.params.uses_shells() {
            let (ax, ay) = (is_apex(s.ends[0]), is_apex(s.ends[1]));
            let from_x = match (ax, ay) {
                (true, false) => Some(true),
                (false, true) => Some(false),
                (true, true) => Some(lo_first),
                (false, false) => None,
            };
            if let Some(from_x) = from_x {
                let (a, b) = if from_x { (x, y) } else { (y, x) };
                let len = a.dist(b);
                let r = crate::split::shell_distance(len);
                let p = a.add(b.sub(a).scale(r / len));
                if p != a && p != b && p.is_finite() {
                    let kind = if (r / len - 0.5).abs() < 1e-12 {
                        SplitKind::Midpoint
                    } else {
                        SplitKind::Shell
                    };
                    return (p, kind);
                }
                return (m, SplitKind::Midpoint);
            }
        }
        if self.params.range_restricted {
            let range = if self.params.encroachment == Encroachment::DiametralCircle {
                crate::split::LegalRange::Sqrt2
            } else {
                crate::split::LegalRange::Sqrt3
            };
            let len = x.dist(y);
            if let Some(piece) = crate::split::range_restricted_piece(len, range) {
                let (a, b) = if lo_first { (x, y) } else { (y, x) };
                let p = a.add(b.sub(a).scale(piece / len));
                if p != a && p != b && p.is_finite() {
                    return (p, SplitKind::RangeRestricted);
                }
            }
        }
        (m, SplitKind::Midpoint)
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
            seg: NONE,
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
                if crate::geometry::segment_distance2(a, b, m) < r2 {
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
        // The smallest angle from the largest radius-edge ratio (sin θ = 1 / (2 ratio)) and the
        // largest from the smallest cosine (law of cosines at the longest edge): one
        // trigonometric call at the end instead of three per triangle (atan2 is a software
        // routine in wasm).
        let mut max_ratio: f64 = 0.0;
        let mut min_cos: f64 = 1.0;
        let mut any = false;
        let mut bad = 0;
        for t in self.mesh.triangles() {
            let [a, b, c] = self.mesh.tri_points(t);
            any = true;
            let s = tri_shape(a, b, c);
            max_ratio = max_ratio.max(s.ratio);
            let mut l = crate::geometry::edge_lengths2(a, b, c);
            l.sort_by(f64::total_cmp);
            let denom = 2.0 * (l[0] * l[1]).sqrt();
            if denom > 0.0 {
                min_cos = min_cos.min(((l[0] + l[1] - l[2]) / denom).clamp(-1.0, 1.0));
            } else {
                min_cos = -1.0;
            }
            if self.assess(t).is_some_and(|b| !b.soft) {
                bad += 1;
            }
        }
        let min_angle = if !any {
            0.0
        } else if max_ratio.is_finite() && max_ratio > 0.0 {
            (1.0 / (2.0 * max_ratio)).min(1.0).asin().to_degrees()
        } else {
            0.0
        };
        let max_angle = if any {
            min_cos.acos().to_degrees()
        } else {
            0.0
        };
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
            declined: self.declined_splits,
            bad_remaining: bad,
            min_angle,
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
                if let Some(c) = self.lops.pop_front() {
                    return self.fill_corner(c);
                }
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
        let (m, how) = self.split_point(&sub);
        if !self.splittable(&sub) {
            self.seg_queue.pop_front();
            self.unsplittable += 1;
            self.declined.insert(sorted(sub.ends));
            return Some(Event::Unsplittable {
                what: Unsplittable::Subsegment(sub),
                why: "it is too short to split in double precision".into(),
            });
        }
        // Line 40 (lenses, Chew): delete the free vertices in the diametral circle that are
        // visible from the split point, one per step (§4.1, §6.4).
        if self.params.encroachment.deletes() {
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
        if ok.is_err() {
            self.seg_queue.pop_front();
            self.unsplittable += 1;
            self.declined.insert(sorted(sub.ends));
            return Some(Event::Unsplittable {
                what: Unsplittable::Subsegment(sub),
                why: "its split point cannot be inserted without inverting a triangle (precision)"
                    .into(),
            });
        }
        self.seg_queue.pop_front();
        let cavity = self.record_cavity();
        // The insertion radius is the shortest edge the new vertex gets (Fig. 10): the
        // nearest vertex of its cavity's boundary.
        let radius = self.cavity_radius(m);
        let v = self.mesh.add_vertex(m);
        let reason = match entry.by {
            Parent::Vertex(p) => SplitReason::EncroachedByVertex(p),
            Parent::Rejected(r) => SplitReason::EncroachedByRejected(r),
        };
        // The split point is rounded off its segment's line; when the triangles beside the
        // subsegment are extremely skinny that can leave a fan edge not locally Delaunay (a
        // convex quadrilateral, so a flip restores it). Always re-legalize after a split: it
        // costs a few exact incircle tests (found by the robustness tests).
        self.commit_vertex(v, VertexKind::Segment, Some(entry.by), radius, true);
        self.info[v as usize].seg = sub.seg;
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
            how,
            reason,
            radius,
            cavity,
        })
    }

    /// Fills a lopped corner with a fan of triangles around its apex (§6.1, Fig. 22), makes
    /// the spokes along input segments subsegments, and restores the constrained Delaunay
    /// property inside the corner by flips (the shield edges are subsegments, so no flip
    /// leaves it).
    fn fill_corner(&mut self, c: LopCorner) -> Event {
        let a = c.apex;
        let at = self.mesh.pt(a);
        let mut border: Vec<EdgeId> = Vec::new();
        for t in self.mesh.triangles() {
            for k in 0..3 {
                let h = 3 * t + k;
                if self.mesh.twin[h as usize] == NONE && self.mesh.is_subsegment(h) {
                    let sg = &self.segments[self.mesh.seg[h as usize] as usize];
                    if c.chords.contains(&sorted([sg.a, sg.b])) {
                        border.push(h);
                    }
                }
            }
        }
        let mut spokes: Vec<(VertexId, VertexId, EdgeId)> = Vec::new();
        let mut fan: Vec<TriId> = Vec::new();
        for &h in &border {
            let (u, w) = (self.mesh.org(h), self.mesh.dest(h));
            let region = self.mesh.region[(h / 3) as usize];
            let t = self.mesh.alloc_tri([w, u, a], region);
            self.mesh.link(3 * t, h);
            self.mesh.seg[(3 * t) as usize] = self.mesh.seg[h as usize];
            spokes.push((u, a, 3 * t + 1));
            spokes.push((a, w, 3 * t + 2));
            self.mesh.touch_tri(t);
            fan.push(t);
        }
        // Pair the spokes: u -> a with a -> u.
        let mut keyed: Vec<((VertexId, VertexId), EdgeId)> = spokes
            .iter()
            .map(|&(x, y, e)| (sorted([x, y]), e))
            .collect();
        keyed.sort_unstable();
        for pair in keyed.windows(2) {
            if pair[0].0 == pair[1].0 {
                self.mesh.link(pair[0].1, pair[1].1);
            }
        }
        // Spokes along input segments are subsegments of new segments (apex to the circle).
        for &(p, input) in &c.spokes {
            if let Some(e) = self.mesh.find_undirected(a, p) {
                let id = self.segments.len() as u32;
                self.segments.push(Segment { a, b: p, input });
                self.mesh.seg[e as usize] = id;
                let tw = self.mesh.twin[e as usize];
                if tw != NONE {
                    self.mesh.seg[tw as usize] = id;
                }
            }
        }
        let mut stack: Vec<EdgeId> = fan.iter().flat_map(|&t| [3 * t + 1, 3 * t + 2]).collect();
        let mut changed = Vec::new();
        self.mesh.legalize(&mut stack, &mut changed);
        for &t in changed.iter().chain(fan.iter()) {
            if self.mesh.is_alive(t) {
                self.mesh.touch_tri(t);
            }
        }
        self.lopped_pending -= c.area;
        if self.lops.is_empty() {
            self.lopped_pending = 0.0;
        }
        Event::FillCorner {
            apex: a,
            at,
            triangles: fan.len(),
        }
    }

    /// The distance from `p` to the nearest vertex of the current cavity's boundary: the
    /// insertion radius `p` gets (Fig. 10).
    fn cavity_radius(&self, p: Point) -> f64 {
        self.cavity
            .boundary
            .iter()
            .map(|&e| self.mesh.pt(self.mesh.org(e)).dist(p))
            .fold(f64::INFINITY, f64::min)
    }

    /// The point inserted to split a bad triangle: its circumcenter, or with
    /// [`Params::offcenter`] Üngör's off-center as Triangle 1.6 computes it — on the bisector
    /// of the shortest edge `pq`, at `0.475·sqrt((1+cos²θ)/(1−cos²θ))·|pq|` from its
    /// midpoint, when that is nearer than the circumcenter. Returns the point and whether it
    /// is the off-center.
    pub fn insertion_point(&self, t: TriId) -> Option<(Point, bool)> {
        let pts = self.mesh.tri_points(t);
        let cc = circumcenter(pts[0], pts[1], pts[2])?;
        if !self.params.offcenter || self.params.min_angle <= 0.0 {
            return Some((cc, false));
        }
        let s = tri_shape(pts[0], pts[1], pts[2]);
        let k = s.shortest_edge;
        let (p, q) = (pts[k], pts[(k + 1) % 3]);
        let cos2 = self.params.min_angle.to_radians().cos().powi(2);
        let off = 0.475 * ((1.0 + cos2) / (1.0 - cos2)).sqrt();
        let d = q.sub(p);
        // The triangle is counterclockwise, so its third vertex is left of p -> q.
        let o = Point::new(p.x + 0.5 * d.x - off * d.y, p.y + 0.5 * d.y + off * d.x);
        if o.dist2(p) < cc.dist2(p) && o.is_finite() {
            Some((o, true))
        } else {
            Some((cc, false))
        }
    }

    /// Lines 11–25 for the bad triangle `bad`.
    fn split_triangle(&mut self, bad: BadTri) -> Event {
        let t = bad.tri;
        let [a, b, c] = self.mesh.tri_points(t);
        let shape = tri_shape(a, b, c);
        let Some((cc, offcenter)) = self.insertion_point(t) else {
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
        let g = u.max(w);
        let parent = Some(Parent::Vertex(g));
        let circumradius = shape.ratio * shape.shortest;
        // Line 14: locate c by walking from the centroid (Appendix A); a subsegment in the
        // way is encroached (for Chew's rule, the one nearest the triangle, §4.1).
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
                    // The point coincides with a vertex or lies on an edge to double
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
            // Lines 16–17.
            let cavity = self.record_cavity();
            let radius = self.cavity_radius(cc);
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
                offcenter,
            };
        }
        // Lines 18–25: reject c; queue what it encroaches (if permitted); put t back.
        let rid = self.rejected.len() as u32;
        self.rejected.push(RejectedVertex {
            at: cc,
            parent,
            radius: circumradius,
            step: self.steps + 1,
            tri: bad.v,
        });
        // Line 19: d for SPLITPERMITTED.
        let d = match self.params.terminator.map(|o| o.radius) {
            Some(RadiusRule::ShortestEdge) => shape.shortest,
            _ => self.info[g as usize].radius,
        };
        let mut subs: Vec<SubsegRef> = Vec::new();
        let mut declined: Vec<DeclinedSplit> = Vec::new();
        let mut queued = 0;
        for &e in &encroached {
            let s = self.subseg_ref(e);
            if subs.iter().any(|x| sorted(x.ends) == sorted(s.ends)) {
                continue;
            }
            subs.push(s);
            if !self.splittable(&s) {
                continue; // declined for precision: do not put t back for it
            }
            // §7.2, second strategy: a triangle that meets the chosen bound may only split
            // subsegments whose midpoint's insertion radius is at least its shortest edge.
            if bad.soft {
                let (x, y) = (self.mesh.pt(s.ends[0]), self.mesh.pt(s.ends[1]));
                let radius = x.dist(y) / 2.0;
                if radius < shape.shortest {
                    declined.push(DeclinedSplit {
                        subsegment: s,
                        why: DeclineWhy::InteriorRadius {
                            radius,
                            shortest: shape.shortest,
                        },
                    });
                    continue;
                }
            }
            // Lines 20–22.
            if let Some(opts) = self.params.terminator {
                let large = bad.too_large_only || self.is_too_large(t);
                if let Err(why) = self.split_permitted(&s, d, large, rid, &opts) {
                    declined.push(DeclinedSplit { subsegment: s, why });
                    continue;
                }
            }
            self.seg_queue.push_back(SegEntry {
                ends: s.ends,
                by: Parent::Rejected(rid),
            });
            queued += 1;
        }
        self.declined_splits += declined.len();
        if queued > 0 {
            self.tri_queue.push(bad); // Line 24
        } else if !declined.is_empty() {
            // Appendix A: a triangle whose splits were all declined is not tried again.
            return Event::DeclineSplit {
                tri: bad.v,
                at: cc,
                rejected: rid,
                ratio: bad.ratio,
                declined,
            };
        } else {
            self.unsplittable += 1;
        }
        Event::RejectCircumcenter {
            tri: bad.v,
            at: cc,
            rejected: rid,
            ratio: bad.ratio,
            encroached: subs,
            declined,
        }
    }

    /// Is triangle `t` larger than its area bound (δ(t) of Fig. A.1)?
    fn is_too_large(&self, t: TriId) -> bool {
        let [a, b, c] = self.mesh.tri_points(t);
        let area = crate::geometry::signed_area(a, b, c);
        self.area_limit(t).is_some_and(|m| area > m)
    }

    /// The area bound of triangle `t`: the global one and its region's, the smaller.
    fn area_limit(&self, t: TriId) -> Option<f64> {
        let mut limit = self.params.max_area;
        let reg = self.mesh.region[t as usize];
        if reg != 0 {
            if let Some(Some(r)) = self.region_area.get(reg as usize - 1) {
                limit = Some(limit.map_or(*r, |g| g.min(*r)));
            }
        }
        limit
    }

    /// The subsegment clusters (§6.3) of subsegment `s` at its two ends.
    pub fn clusters_of(&self, s: &SubsegRef) -> [Option<Cluster>; 2] {
        let [x, y] = s.ends;
        [
            cluster_at(&self.mesh, x, y).filter(|c| c.is_cluster()),
            cluster_at(&self.mesh, y, x).filter(|c| c.is_cluster()),
        ]
    }

    /// SPLITPERMITTED (Fig. A.2, Lines 27–35, with conditions A–F of §6.3) for subsegment
    /// `s`, encroached upon by rejected circumcenter `rid` of a triangle that is too large
    /// (`large`, condition B) or not. `Ok` if the split may go ahead; otherwise the failed
    /// conditions.
    fn split_permitted(
        &self,
        s: &SubsegRef,
        d: f64,
        large: bool,
        rid: u32,
        o: &TerminatorOptions,
    ) -> Result<(), DeclineWhy> {
        let [cx, cy] = self.clusters_of(s);
        let len = self.mesh.pt(s.ends[0]).dist(self.mesh.pt(s.ends[1]));
        let two = cx.is_some() && cy.is_some();
        let cluster = match (cx, cy) {
            (None, None) => return Ok(()), // Line 27: no cluster
            (Some(c), None) | (None, Some(c)) => c,
            // Two clusters: judge by the one with the smaller angle (if D is off).
            (Some(a), Some(b)) => {
                if a.min_angle <= b.min_angle {
                    a
                } else {
                    b
                }
            }
        };
        let tol = 1e-3;
        // C: the length is not a power of two (within a tolerance).
        let c_holds = !is_power_of_two(len, tol);
        // E: the cluster has a shorter subsegment.
        let e_holds = cluster.shortest < len * (1.0 - tol);
        // A: r_min = |s| sin(φ_min / 2) ≥ d (Lines 32–34).
        let r_min = len * (cluster.min_angle.to_radians() / 2.0).sin();
        let a_holds = r_min >= d;
        // F: no ancestor of the new vertex lies in the relative interior of s's segment.
        let f_holds = o.f && !self.has_ancestor_on_segment(Parent::Rejected(rid), s.seg);
        let checks = [
            (o.a, a_holds, 'A'),
            (o.b, large, 'B'),
            (o.c, c_holds, 'C'),
            (o.d, two, 'D'),
            (o.e, e_holds, 'E'),
            (o.f, f_holds, 'F'),
        ];
        if checks.iter().any(|&(on, holds, _)| on && holds) {
            return Ok(());
        }
        let failed: String = checks.iter().filter(|c| c.0).map(|c| c.2).collect();
        Err(DeclineWhy::Terminator {
            failed,
            r_min,
            d,
            apex: cluster.apex,
            cluster_angle: cluster.min_angle,
        })
    }

    /// Does the ancestry of `p` (§3.3: parents back to an input vertex) contain a segment
    /// vertex in the interior of segment `seg` (condition F, §6.3)?
    fn has_ancestor_on_segment(&self, p: Parent, seg: u32) -> bool {
        let mut cur = Some(p);
        // Parents are always older, so the chain ends; the bound is a guard only.
        for _ in 0..self.info.len() + self.rejected.len() + 1 {
            let next = match cur {
                None => return false,
                Some(Parent::Rejected(r)) => self.rejected.get(r as usize).and_then(|x| x.parent),
                Some(Parent::Vertex(v)) => {
                    let i = &self.info[v as usize];
                    if i.kind == VertexKind::Segment && i.seg == seg {
                        return true;
                    }
                    i.parent
                }
            };
            cur = next;
        }
        false
    }

    /// The full invariant check: the mesh's own (conformity, orientation, constrained
    /// Delaunay), every segment the union of its subsegments, and the domain's area.
    pub fn check(&self) -> Result<(), String> {
        self.mesh.check_topology(true)?;
        self.check_segments()?;
        let area = self.mesh.area();
        let expected = self.domain_area - self.lopped_pending;
        // Split points are rounded to doubles, up to an ulp of the coordinates off their
        // segment's line; each such point moves the area by about that times its subsegments'
        // length. At coordinates near 1e9 that is far above a relative 1e-9 of a unit domain.
        let mag = self
            .mesh
            .points
            .iter()
            .fold(0.0f64, |m, p| m.max(p.x.abs()).max(p.y.abs()));
        let mut seg_len = 0.0;
        for t in self.mesh.triangles() {
            for k in 0..3 {
                let e = 3 * t + k;
                let tw = self.mesh.twin[e as usize];
                if self.mesh.is_subsegment(e) && (tw == NONE || e < tw) {
                    seg_len += self
                        .mesh
                        .pt(self.mesh.org(e))
                        .dist(self.mesh.pt(self.mesh.dest(e)));
                }
            }
        }
        let tol = 1e-9 * self.domain_area.abs() + 64.0 * f64::EPSILON * mag * seg_len + 1e-300;
        if (area - expected).abs() > tol {
            return Err(format!(
                "the mesh covers an area of {area}, the domain {expected}"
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
            if let Some(b) = self.assess(t).filter(|b| !b.soft) {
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
