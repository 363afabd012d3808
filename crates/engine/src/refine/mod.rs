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
//!
//! The parts, each a rule of the paper:
//! - [`params`]: the parameters and their one text form;
//! - `machine`: the state, [`Refiner::new`] (Lines 1–5), [`Refiner::step`], NEWVERTEX;
//! - `assess`: is a triangle bad, and why (§3.1, §6.2, Line 8, §7.2);
//! - `split_point`: midpoints, shells (§6.2), §7.3's lengths, circumcenters, off-centers;
//! - `encroach`: circles, lenses, Chew's rule, the deletions before a split (Line 40);
//! - `segment_split` (Lines 36–49) and `triangle_split` (Lines 11–25);
//! - `terminator`: clusters and SPLITPERMITTED A–F (§6.3);
//! - `coarsen`: free vertices removed again where their deletion leaves every triangle good
//!   (beyond the paper);
//! - `summary` and `check`: the statistics and the invariant checker.
//!
//! Corner-lopping's composition and fans live in [`crate::lop`].

mod assess;
mod check;
mod coarsen;
mod encroach;
mod machine;
pub mod params;
mod prior;
mod segment_split;
mod size;
mod split_point;
mod summary;
mod terminator;
mod triangle_split;

pub use params::{InteriorBound, Params, RadiusRule, SteinerBan, TerminatorOptions};
pub use prior::{AreaField, PriorMesh};

use crate::build::{build, BuildOptions, InitialMesh, Segment};
use crate::cdt::{Cavity, Scratch, Walk};
use crate::cluster::{cluster_at, is_power_of_two, Cluster};
use crate::geometry::{
    angles_deg, circumcenter, in_diametral_circle, orient2d, ratio_bound_for_angle, tri_shape,
    Encroachment, Point,
};
use crate::lop::LopCorner;
use crate::mesh::{sorted_pair as sorted, EdgeId, Mesh, TriId, VertexId, NONE};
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
    /// Deleted at this step (Line 40 with lenses and Chew's rule, or coarsening), if so.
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
    /// The encroaching vertex or rejected circumcenter; `None` for a subsegment split
    /// because it is longer than the area bound allows ([`Params::presplit`]).
    pub by: Option<Parent>,
    /// Triangle 1.6's "acute" test (`splitencsegs`), taken when the subsegment first reaches
    /// the head of `Q_s`, before the free vertices in its diametral circle are deleted (Line
    /// 40): for the triangle on each side (left of `ends[0] → ends[1]`, then right), whether
    /// it has another subsegment at `ends[0]` and at `ends[1]`. The deletions on a side
    /// happen only if its triangle had none, and the split after them uses shells at an end
    /// where either had one ([`Params::local_shells`]).
    #[serde(default)]
    pub sides: Option<[[bool; 2]; 2]>,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
enum Phase {
    /// Lines 3–6: splitting the subsegments encroached in the initial CDT.
    Initial,
    /// Lines 10–25.
    Refining,
    /// Both queues are empty; free vertices are removed where that leaves every triangle
    /// good ([`Params::coarsen`]).
    Coarsening,
    Done,
}

/// A steppable refinement of one PSLG.
#[derive(Clone, Debug)]
pub struct Refiner {
    params: Params,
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
    /// The free vertices deleted in front of a subsegment's split (Line 40), by its sorted
    /// ends, until the split: Lemma 5 may name one of them the new vertex's parent.
    deleted_for: Vec<((VertexId, VertexId), VertexId)>,
    /// The bound lens's constant for this run's angle bound (see `geometry::encroaches_at`).
    lens_cos2: f64,
    /// φ, the smallest input angle measured through the domain (Table 1), of the input as
    /// given (before any lopping).
    input_angle: f64,
    /// Area bounds by location, when refining a previous mesh with an `.area` file.
    area_field: Option<std::sync::Arc<AreaField>>,
    /// The size field ([`Params::size`] or a function set by [`Refiner::set_size_field`]).
    size_field: Option<crate::field::SizeField>,
    /// The vertices still to be tried by coarsening, free or on segments (the next one last).
    coarsen_todo: Vec<VertexId>,
    /// Vertices removed by coarsening.
    coarsened: usize,
    /// Inside [`Refiner::run`], which drops the events: they are built without their
    /// cavities (a copy and an allocation a step that no one reads).
    unrecorded: bool,
}

impl Refiner {
    /// Becomes a copy of `o`, in this refiner's arrays where they are large enough: a step
    /// back copies a checkpoint over the current state, which is at least as large, so the
    /// copy allocates nothing and the replay after it grows no array (a derived `clone`
    /// allocates every array at its length, and the first steps after it reallocate them).
    pub(crate) fn assign_from(&mut self, o: &Refiner) {
        // Every field by name: a field added to the struct and not here does not compile.
        let Refiner {
            params,
            mesh,
            segments,
            info,
            apex,
            rejected,
            notes,
            vertex_input,
            input_map,
            domain_area,
            region_area,
            ratio_bound,
            floor,
            seg_queue,
            tri_queue,
            phase,
            steps,
            steiner,
            deleted,
            unsplittable,
            declined_splits,
            declined,
            step_limit,
            last,
            stop,
            scratch,
            cavity,
            new_tris,
            lops,
            lopped_pending,
            deleted_for,
            lens_cos2,
            input_angle,
            area_field,
            size_field,
            coarsen_todo,
            coarsened,
            unrecorded,
        } = self;
        params.clone_from(&o.params);
        mesh.assign_from(&o.mesh);
        segments.clone_from(&o.segments);
        info.clone_from(&o.info);
        apex.clone_from(&o.apex);
        rejected.clone_from(&o.rejected);
        notes.clone_from(&o.notes);
        vertex_input.clone_from(&o.vertex_input);
        input_map.clone_from(&o.input_map);
        *domain_area = o.domain_area;
        region_area.clone_from(&o.region_area);
        *ratio_bound = o.ratio_bound;
        *floor = o.floor;
        seg_queue.clone_from(&o.seg_queue);
        tri_queue.clone_from(&o.tri_queue);
        *phase = o.phase;
        *steps = o.steps;
        *steiner = o.steiner;
        *deleted = o.deleted;
        *unsplittable = o.unsplittable;
        *declined_splits = o.declined_splits;
        declined.clone_from(&o.declined);
        *step_limit = o.step_limit;
        last.clone_from(&o.last);
        stop.clone_from(&o.stop);
        scratch.clone_from(&o.scratch);
        cavity.clone_from(&o.cavity);
        new_tris.clone_from(&o.new_tris);
        lops.clone_from(&o.lops);
        *lopped_pending = o.lopped_pending;
        deleted_for.clone_from(&o.deleted_for);
        *lens_cos2 = o.lens_cos2;
        *input_angle = o.input_angle;
        area_field.clone_from(&o.area_field);
        size_field.clone_from(&o.size_field);
        coarsen_todo.clone_from(&o.coarsen_todo);
        *coarsened = o.coarsened;
        *unrecorded = o.unrecorded;
    }

    /// Room for the mesh and the per-vertex arrays of `other`, a later state of the same run
    /// (see [`Mesh::reserve_like`]), and an eighth more with `slack`.
    pub(crate) fn reserve_like(&mut self, other: &Refiner, slack: bool) {
        self.mesh.reserve_like(&other.mesh, slack);
        crate::mesh::room(&mut self.info, other.info.len(), slack);
        crate::mesh::room(&mut self.vertex_input, other.vertex_input.len(), slack);
    }

    /// The parameters of this run (fixed: a change means a new refiner).
    pub fn params(&self) -> &Params {
        &self.params
    }
    /// φ, the smallest angle between two input segments measured through the domain, capped
    /// at 180° (Table 1's argument), computed once on the initial CDT.
    pub fn input_angle(&self) -> f64 {
        self.input_angle
    }
    pub fn mesh(&self) -> &Mesh {
        &self.mesh
    }

    pub fn segments(&self) -> &[Segment] {
        &self.segments
    }

    pub fn vertex_info(&self, v: VertexId) -> &VertexInfo {
        &self.info[v]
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
        self.vertex_input.get(v.index()).copied().unwrap_or(NONE)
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

    pub(super) fn is_current(&self, b: &BadTri) -> bool {
        self.mesh.is_alive(b.tri) && self.mesh.tri[b.tri] == b.v
    }
}
