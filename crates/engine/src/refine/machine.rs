//! The state machine (Fig. A.1): building the refiner from the initial CDT (Lines 1–5),
//! one action per [`Refiner::step`], NEWVERTEX (Fig. A.2, Lines 50–55), and the end.

use super::*;

impl Refiner {
    /// Builds the initial CDT of `pslg` (Fig. A.1 Lines 1–2) and queues the encroached
    /// subsegments (Lines 3–5).
    pub fn new(pslg: &Pslg, params: Params) -> Result<Refiner, InputError> {
        params.validate()?;
        // holes=auto: the hole points nesting finds, added to those given.
        let auto;
        let pslg = if params.holes_auto {
            let mut p = pslg.clone();
            p.holes.extend(crate::faces::holes_by_nesting(pslg)?);
            auto = p;
            &auto
        } else {
            pslg
        };
        let opts = BuildOptions {
            convex_hull: params.convex_hull,
            keep_exterior: params.keep_exterior,
            outside: Vec::new(),
        };
        params.validate()?;
        // Corner-lopping (§6.1) refines a modified PSLG X' and fills the corners at the end.
        if params.corner_lop {
            return match crate::lop::build_lopped(pslg, &opts)? {
                crate::lop::Lopped::Planned {
                    initial,
                    corners,
                    phi,
                } => {
                    let pending = corners.iter().map(|c| c.area).sum();
                    let mut r = Self::from_initial(initial, corners.into(), pending, pslg, params)?;
                    r.input_angle = phi;
                    Ok(r)
                }
                crate::lop::Lopped::Skipped(initial) => {
                    Self::from_initial(initial, VecDeque::new(), 0.0, pslg, params)
                }
            };
        }
        Self::from_initial(build(pslg, &opts)?, VecDeque::new(), 0.0, pslg, params)
    }

    /// The refiner of an initial mesh (Lines 1–2 done, a valid CDT): queues the encroached
    /// subsegments.
    pub(super) fn from_initial(
        built: InitialMesh,
        lops: VecDeque<LopCorner>,
        lopped_pending: f64,
        pslg: &Pslg,
        params: Params,
    ) -> Result<Refiner, InputError> {
        let input_angle = crate::cluster::smallest_domain_angle(&built.mesh);
        let lens_cos2 = crate::geometry::bound_lens_cos2(params.min_angle);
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
                seg_count[v] = seg_count[v].saturating_add(1);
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
            lops,
            lopped_pending,
            input_angle,
            deleted_for: Vec::new(),
            lens_cos2,
            area_field: None,
            size_field: None,
            coarsen_todo: Vec::new(),
            coarsened: 0,
            unrecorded: false,
        };
        if let Some(e) = &r.params.size {
            let e = crate::field::SizeExpr::parse(e)
                .map_err(|message| InputError::BadSize { message })?;
            let floor = r.default_size_floor();
            r.size_field = Some(crate::field::SizeField::of_expr(e, floor));
        }
        // Lines 3–5: test each subsegment of the initial triangulation for encroachment.
        // Each undirected subsegment once (from its lower half-edge), in slot order.
        let subsegments: Vec<EdgeId> = r.mesh.subsegments().collect();
        for e in subsegments {
            r.check_subsegment(e);
        }
        Ok(r)
    }

    pub(super) fn enqueue_if_bad(&mut self, t: TriId) {
        if let Some(b) = self.assess(t) {
            self.tri_queue.push(b);
        }
    }

    /// NEWVERTEX (Fig. A.2, Lines 50–55): after inserting `v`, queue the subsegments it
    /// encroaches upon and the bad triangles it created.
    pub(super) fn new_vertex(&mut self, v: VertexId) {
        let tris = std::mem::take(&mut self.new_tris);
        for &t in &tris {
            // The edge opposite v: new triangles are (a, b, v), so it is edge 0.
            let e = t.edge(0);
            debug_assert_eq!(self.mesh.apex(e), v);
            let pv = self.mesh.pt(v);
            if self.mesh.is_subsegment(e)
                && !self.is_declined(e)
                && !self.is_banned(e)
                && self.encroaches(
                    self.mesh.pt(self.mesh.org(e)),
                    self.mesh.pt(self.mesh.dest(e)),
                    pv,
                )
            {
                self.seg_queue.push_back(SegEntry {
                    ends: [self.mesh.org(e), self.mesh.dest(e)],
                    by: Some(Parent::Vertex(v)),
                    sides: None,
                });
            } else if self.phase == Phase::Refining {
                self.enqueue_if_bad(t);
            }
        }
        self.new_tris = tris;
    }

    /// Records the new vertex `v` (already added at its point; `seg` the segment whose
    /// interior it lies in, or [`NONE`]), replaces the current cavity by its fan (Line 16 /
    /// Line 44), and runs NEWVERTEX (Line 17 / Line 45). The vertex is fully recorded before
    /// its fan is assessed: Miller, Pav and Walkington's rule reads its segment.
    pub(super) fn commit_vertex(
        &mut self,
        v: VertexId,
        (kind, seg): (VertexKind, u32),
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
            seg,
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
    pub(super) fn relegalize(&mut self) {
        let mut stack: Vec<EdgeId> = self
            .new_tris
            .iter()
            .flat_map(|&t| [t.edge(0), t.edge(1), t.edge(2)])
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
    pub(super) fn find_subsegment(&self, a: VertexId, b: VertexId) -> Option<EdgeId> {
        if self
            .mesh
            .vert_edge
            .get(a.index())
            .is_none_or(|&e| e == EdgeId::NONE)
        {
            return None;
        }
        self.mesh
            .find_undirected(a, b)
            .filter(|&e| self.mesh.is_subsegment(e))
    }

    /// The cavity's triangles for the event (none inside [`Refiner::run`]).
    pub(super) fn record_cavity(&self) -> Vec<[VertexId; 3]> {
        if self.unrecorded {
            return Vec::new();
        }
        self.cavity.tris.iter().map(|&t| self.mesh.tri[t]).collect()
    }

    pub(super) fn budget_left(&self) -> bool {
        self.params.max_steiner.is_none_or(|m| self.steiner < m)
    }

    pub(super) fn finish(&mut self, stop: Stop) -> Event {
        self.phase = Phase::Done;
        self.stop = Some(stop);
        let s = self.compute_summary(stop);
        self.last = Some(s.clone());
        Event::Finished(s)
    }

    /// Makes room for a final mesh of about `vertices` vertices, so that refinement does not
    /// copy its arrays as they double (leaving holes in the heap; in wasm, memory never
    /// shrinks) and a native process does not fault in each new block.
    ///
    /// A reservation of more than an eighth of the address space is not made (in wasm, 512
    /// MB: an estimate that large is a run the memory cannot hold either way, and a partial
    /// reservation would only take room from the run's other arrays).
    pub fn reserve(&mut self, vertices: usize) {
        use std::mem::size_of;
        let per_vertex = size_of::<Point>()
            + size_of::<EdgeId>()
            + size_of::<bool>()
            + size_of::<VertexInfo>()
            + size_of::<u32>()
            + 2 * (size_of::<[VertexId; 3]>() + 7 * size_of::<u32>());
        if vertices
            .checked_mul(per_vertex)
            .is_none_or(|b| b > isize::MAX as usize / 4)
        {
            return;
        }
        self.mesh.reserve(vertices);
        let add = vertices.saturating_sub(self.info.len());
        let _ = self.info.try_reserve_exact(add);
        let _ = self.vertex_input.try_reserve_exact(add);
    }

    /// With a global area bound, the final mesh's vertices estimated as one per bound's area
    /// of the domain (the square with a hole at q30: 650,000 for 523,000; refinement leaves
    /// most triangles between a third and the whole of the bound), within the Steiner budget.
    pub fn estimated_vertices(&self) -> Option<usize> {
        let a = self.params.max_area.filter(|&a| a > 0.0)?;
        let n = (self.domain_area / a).min(1e9) as usize;
        let budget = self.params.max_steiner.unwrap_or(usize::MAX);
        Some(n.min(self.mesh.num_vertices().saturating_add(budget)))
    }

    /// Runs to the end and returns the final summary.
    pub fn run(&mut self) -> Summary {
        self.unrecorded = true;
        loop {
            if let Event::Finished(s) = self.step() {
                self.unrecorded = false;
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

    pub(super) fn step_inner(&mut self) -> Event {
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
                if self.params.presplit && self.queue_too_long() {
                    continue;
                }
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
                if self.params.coarsen && self.phase == Phase::Refining && !self.sizes_bounded() {
                    self.begin_coarsening();
                }
                if self.phase == Phase::Coarsening {
                    if let Some(ev) = self.coarsen_next() {
                        return ev;
                    }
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

    /// [`Params::presplit`]: queues every subsegment longer than a triangle meeting both
    /// bounds allows beside it; whether any was queued. Called until none is: each round
    /// looks at the pieces of the last.
    fn queue_too_long(&mut self) -> bool {
        let theta = self.params.min_angle.min(60.0);
        if theta <= 0.0 {
            return false;
        }
        let k = 4.0 / theta.to_radians().tan();
        let subsegments: Vec<EdgeId> = self.mesh.subsegments().collect();
        let mut any = false;
        for e in subsegments {
            if self.is_declined(e) || self.is_banned(e) {
                continue;
            }
            let limit = [e, self.mesh.twin[e]]
                .into_iter()
                .filter(|&h| h != EdgeId::NONE)
                .filter_map(|h| self.area_limit(h.tri()))
                .fold(f64::INFINITY, f64::min);
            if !limit.is_finite() {
                continue;
            }
            let (x, y) = (self.mesh.org(e), self.mesh.dest(e));
            if self.mesh.pt(x).dist2(self.mesh.pt(y)) <= k * limit {
                continue;
            }
            let sub = self.subseg_ref(e);
            if self.clusters_of(&sub).iter().any(|c| c.is_some()) {
                continue;
            }
            self.seg_queue.push_back(SegEntry {
                ends: [x, y],
                by: None,
                sides: None,
            });
            any = true;
        }
        any
    }

    /// Fills the next lopped corner (§6.1): the fan of [`crate::lop::fill_corner`].
    pub(super) fn fill_corner(&mut self, c: LopCorner) -> Event {
        let at = self.mesh.pt(c.apex);
        let triangles = crate::lop::fill_corner(&mut self.mesh, &mut self.segments, &c);
        self.lopped_pending -= c.area;
        if self.lops.is_empty() {
            self.lopped_pending = 0.0;
        }
        Event::FillCorner {
            apex: c.apex,
            at,
            triangles,
        }
    }
}
