//! The canvas: a world-to-screen view that pans and zooms, and the drawing of the mesh and
//! of the current event.
//!
//! The mesh is drawn as one `epaint::Mesh` (fills and edges as thin quads), cached and rebuilt
//! only when the mesh or the view changes: egui re-tessellates every *shape* every frame, so a
//! shape per triangle or per edge does not scale (see DESIGN-NOTES).

use egui::epaint::{Mesh as EMesh, Vertex};
use egui::{Color32, Pos2, Rect, Shape, Stroke, Vec2};
use refinery_engine::geometry::{min_angle_deg, Encroachment};
use refinery_engine::lfs::LocalFeatureSize;
use refinery_engine::mesh::Mesh;
use refinery_engine::trace::{Event, Parent};
use refinery_engine::{Point, Refiner, VertexKind};
use serde::{Deserialize, Serialize};
use std::sync::Arc;

/// The world point at the centre of the canvas and the zoom (pixels per world unit).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct View {
    pub center: [f64; 2],
    pub scale: f64,
}

impl Default for View {
    fn default() -> Self {
        View {
            center: [0.5, 0.5],
            scale: 400.0,
        }
    }
}

impl View {
    /// World to screen (y up in the world, down on screen).
    pub fn to_screen(&self, rect: Rect, p: Point) -> Pos2 {
        let c = rect.center();
        Pos2::new(
            (c.x as f64 + (p.x - self.center[0]) * self.scale) as f32,
            (c.y as f64 - (p.y - self.center[1]) * self.scale) as f32,
        )
    }

    pub fn to_world(&self, rect: Rect, s: Pos2) -> Point {
        let c = rect.center();
        Point::new(
            self.center[0] + (s.x - c.x) as f64 / self.scale,
            self.center[1] - (s.y - c.y) as f64 / self.scale,
        )
    }

    /// Fits the box `lo..hi` into `rect` with a margin.
    pub fn fit(&mut self, rect: Rect, lo: Point, hi: Point) {
        let w = (hi.x - lo.x).max(1e-300);
        let h = (hi.y - lo.y).max(1e-300);
        let sx = rect.width() as f64 * 0.9 / w;
        let sy = rect.height() as f64 * 0.9 / h;
        let s = sx.min(sy);
        if s.is_finite() && s > 0.0 {
            self.scale = s;
            self.center = [(lo.x + hi.x) / 2.0, (lo.y + hi.y) / 2.0];
        }
    }

    /// Pans by a screen-space delta.
    pub fn pan(&mut self, delta: Vec2) {
        self.center[0] -= delta.x as f64 / self.scale;
        self.center[1] += delta.y as f64 / self.scale;
    }

    /// Zooms by `factor` keeping the world point under `anchor` fixed.
    pub fn zoom_at(&mut self, rect: Rect, anchor: Pos2, factor: f64) {
        if factor.is_nan() || factor <= 0.0 || !factor.is_finite() {
            return;
        }
        let before = self.to_world(rect, anchor);
        self.scale = (self.scale * factor).clamp(1e-300, 1e300);
        let after = self.to_world(rect, anchor);
        self.center[0] += before.x - after.x;
        self.center[1] += before.y - after.y;
    }
}

pub use crate::colors;

/// How triangles are filled.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
pub enum Shading {
    #[default]
    Plain,
    /// By smallest angle against the bound.
    Quality,
    /// By the local feature size of the input at the centroid (§3.2).
    Lfs,
    /// Density against the local feature size (§3.2, Theorem 8): a triangle's size over the
    /// lfs at its centroid; dark where the mesh is much finer than the input needs
    /// (over-refined), light where it is as coarse as the lfs allows.
    Density,
}

/// Which overlays are drawn.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize, Default)]
#[serde(default)]
pub struct Overlays {
    pub radii: bool,
    pub parents: bool,
    pub kinds: bool,
    pub rejected: bool,
    pub grid: bool,
}

/// What the cached tessellation depends on: document version, step, view, canvas, shading.
type CacheKey = (u64, u64, [u64; 3], [u32; 4], Shading);

/// A cached tessellation of the mesh for one view.
#[derive(Default)]
pub struct MeshCache {
    key: Option<CacheKey>,
    shape: Option<Arc<EMesh>>,
    /// When the shape was built and how long that took (for [`MeshCache::shape`]'s
    /// `max_age`).
    built: Option<web_time::Instant>,
    build_secs: f64,
}

fn quad(m: &mut EMesh, a: Pos2, b: Pos2, half: f32, color: Color32) {
    let d = b - a;
    let len = d.length();
    if len <= 0.0 {
        return;
    }
    let n = Vec2::new(-d.y, d.x) / len * half;
    let i = m.vertices.len() as u32;
    for p in [a + n, b + n, b - n, a - n] {
        m.vertices.push(Vertex {
            pos: p,
            uv: egui::epaint::WHITE_UV,
            color,
        });
    }
    m.indices
        .extend_from_slice(&[i, i + 1, i + 2, i, i + 2, i + 3]);
}

fn tri(m: &mut EMesh, p: [Pos2; 3], color: Color32) {
    let i = m.vertices.len() as u32;
    for q in p {
        m.vertices.push(Vertex {
            pos: q,
            uv: egui::epaint::WHITE_UV,
            color,
        });
    }
    m.indices.extend_from_slice(&[i, i + 1, i + 2]);
}

impl MeshCache {
    /// The mesh as one shape in screen coordinates for this view; rebuilt on change.
    /// The tessellation of `r` for this view. With `max_age`, a shape of an earlier step of
    /// the same document and view is kept while younger than that many seconds, or than nine
    /// times what building it took (so that drawing takes at most a tenth of a run): during a
    /// run to the end the mesh changes every frame, and tessellating it each time would cost
    /// more than refining it (#18).
    #[allow(clippy::too_many_arguments)]
    pub fn shape(
        &mut self,
        r: &Refiner,
        rect: Rect,
        view: &View,
        version: u64,
        shading: Shading,
        lfs: Option<&LocalFeatureSize>,
        max_age: Option<f64>,
    ) -> Shape {
        let key = (
            version,
            r.steps(),
            [
                view.center[0].to_bits(),
                view.center[1].to_bits(),
                view.scale.to_bits(),
            ],
            [
                rect.min.x.to_bits(),
                rect.min.y.to_bits(),
                rect.max.x.to_bits(),
                rect.max.y.to_bits(),
            ],
            shading,
        );
        let young = |c: &Self| {
            max_age.is_some_and(|a| {
                c.built
                    .is_some_and(|b| b.elapsed().as_secs_f64() < a.max(9.0 * c.build_secs))
            })
        };
        let same_but_step = self
            .key
            .is_some_and(|k| k.0 == key.0 && k.2 == key.2 && k.3 == key.3 && k.4 == key.4);
        let keep = self.key == Some(key) || (same_but_step && young(self));
        if !keep || self.shape.is_none() {
            let t0 = web_time::Instant::now();
            self.shape = Some(Arc::new(build_mesh(r, rect, view, shading, lfs)));
            self.key = Some(key);
            self.build_secs = t0.elapsed().as_secs_f64();
            self.built = Some(web_time::Instant::now());
        }
        match &self.shape {
            Some(s) => Shape::mesh(s.clone()),
            None => Shape::Noop,
        }
    }
}

fn build_mesh(
    r: &Refiner,
    rect: Rect,
    view: &View,
    shading: Shading,
    lfs: Option<&LocalFeatureSize>,
) -> EMesh {
    let m = r.mesh();
    let mut out = EMesh::default();
    let screen: Vec<Pos2> = (0..m.num_vertices() as u32)
        .map(|v| view.to_screen(rect, m.pt(v)))
        .collect();
    let vis = rect.expand(2.0);
    let bound = r.params().min_angle;
    let lfs_at = |t: u32| {
        let [a, b, c] = m.tri_points(t);
        let g = Point::new((a.x + b.x + c.x) / 3.0, (a.y + b.y + c.y) / 3.0);
        lfs.map_or(f64::INFINITY, |l| l.at(g))
    };
    let size_over_lfs = |t: u32| {
        let [a, b, c] = m.tri_points(t);
        let area = refinery_engine::geometry::signed_area(a, b, c).abs();
        area.sqrt() / lfs_at(t)
    };
    let value = |t: u32| match shading {
        Shading::Density => size_over_lfs(t),
        _ => lfs_at(t),
    };
    let (lo, hi) = if matches!(shading, Shading::Lfs | Shading::Density) && lfs.is_some() {
        m.triangles()
            .map(value)
            .filter(|v| v.is_finite() && *v > 0.0)
            .fold((f64::INFINITY, 0.0f64), |(lo, hi), v| {
                (lo.min(v), hi.max(v))
            })
    } else {
        (1.0, 1.0)
    };
    // Triangles in view and their mean size on screen: edges of sub-pixel triangles are
    // not drawn (they would only darken the fill and cost two thirds of the vertices).
    let mut visible: Vec<u32> = Vec::with_capacity(m.num_triangles());
    let mut area_px = 0.0f32;
    for t in m.triangles() {
        let [a, b, c] = m.triangle(t);
        let p = [screen[a as usize], screen[b as usize], screen[c as usize]];
        if Rect::from_points(&p).intersects(vis) {
            visible.push(t);
            area_px +=
                ((p[1] - p[0]).x * (p[2] - p[0]).y - (p[1] - p[0]).y * (p[2] - p[0]).x).abs() / 2.0;
        }
    }
    let mean_edge_px = (area_px / visible.len().max(1) as f32).sqrt() * 1.5;
    let draw_edges = mean_edge_px >= 4.0;
    let dense_fill = if draw_edges {
        colors::FILL
    } else {
        // Blend toward the edge colour: a dense mesh reads as darker.
        let k = (1.0 - mean_edge_px / 4.0).clamp(0.0, 1.0) * 0.35 + 0.15;
        let mix = |a: u8, b: u8| (a as f32 * (1.0 - k) + b as f32 * k) as u8;
        Color32::from_rgb(
            mix(colors::FILL.r(), colors::EDGE.r()),
            mix(colors::FILL.g(), colors::EDGE.g()),
            mix(colors::FILL.b(), colors::EDGE.b()),
        )
    };
    out.vertices.reserve(visible.len() * 3);
    out.indices.reserve(visible.len() * 3);
    for &t in &visible {
        let [a, b, c] = m.triangle(t);
        let p = [screen[a as usize], screen[b as usize], screen[c as usize]];
        let color = match shading {
            Shading::Plain => dense_fill,
            Shading::Quality => {
                let [pa, pb, pc] = m.tri_points(t);
                colors::quality(min_angle_deg(pa, pb, pc), bound)
            }
            Shading::Lfs => colors::lfs(lfs_at(t), lo, hi),
            Shading::Density => colors::lfs(size_over_lfs(t), lo, hi),
        };
        tri(&mut out, p, color);
    }
    for &t in &visible {
        for e in Mesh::half_edges(t) {
            let sub = m.is_subsegment(e);
            if !sub && !draw_edges {
                continue;
            }
            if m.twin(e).is_some_and(|tw| tw < e) {
                continue; // draw each edge once
            }
            let (a, b) = (screen[m.org(e) as usize], screen[m.dest(e) as usize]);
            if !Rect::from_two_pos(a, b).intersects(vis) {
                continue;
            }
            if sub {
                quad(&mut out, a, b, 1.2, colors::SUBSEGMENT);
            } else {
                quad(&mut out, a, b, 0.45, colors::EDGE);
            }
        }
    }
    out
}

/// What the highlight of the current event shows, in the engine's terms: exported through
/// `window.refinery.state()` so tests can compare it with the event.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Highlight {
    pub kind: Option<String>,
    /// The bad triangle drawn.
    pub triangle: Option<[u32; 3]>,
    /// The candidate point (circumcenter or off-center) drawn.
    pub candidate: Option<[f64; 2]>,
    /// A rejected vertex drawn as an open circle.
    pub rejected: Option<[f64; 2]>,
    /// Subsegments drawn as encroached, with their circle or lens.
    pub encroached: Vec<[u32; 2]>,
    /// Subsegments whose split was declined.
    pub declined: Vec<[u32; 2]>,
    pub new_vertex: Option<[f64; 2]>,
    pub deleted: Option<[f64; 2]>,
    /// Triangles of the insertion cavity drawn.
    pub cavity: usize,
    /// "circle" or "lens": the encroachment region drawn.
    pub region: Option<String>,
}

fn xy(p: Point) -> [f64; 2] {
    [p.x, p.y]
}

/// The outline of a lens of `a b`: the points that see `a b` at `apex_deg` degrees or more
/// (90 ≤ `apex_deg` < 180), bounded by two arcs through `a` and `b` of radius
/// `|ab| / (2 sin apex)` centred on the bisector. 120° is the diametral lens of §6.4 (Fig. 32:
/// radius `|ab|/sqrt3` at `|ab|/(2sqrt3)` from the segment); 180° − 2θ is Triangle's lens tied
/// to the angle bound; 90° is the diametral circle.
pub fn lens_outline(a: Point, b: Point, apex_deg: f64, n: usize) -> Vec<Point> {
    let mid = a.midpoint(b);
    let d = b.sub(a);
    let len = d.norm2().sqrt();
    if len == 0.0 {
        return vec![a];
    }
    let apex = apex_deg.clamp(90.0, 179.0).to_radians();
    let nrm = Point::new(-d.y / len, d.x / len);
    let r = len / (2.0 * apex.sin());
    let off = len / 2.0 * (-apex.cos() / apex.sin());
    // Each disk's minor arc (120°) bulges away from its centre; a to b on one, back on the
    // other, closes the lens.
    let arc = |c: Point, from: Point, to: Point, out: &mut Vec<Point>| {
        let (sf, st) = (from.sub(c), to.sub(c));
        let (tf, tt) = (sf.y.atan2(sf.x), st.y.atan2(st.x));
        let mut span = tt - tf;
        while span > std::f64::consts::PI {
            span -= std::f64::consts::TAU;
        }
        while span <= -std::f64::consts::PI {
            span += std::f64::consts::TAU;
        }
        for i in 0..n {
            let t = tf + span * i as f64 / n as f64;
            out.push(Point::new(c.x + r * t.cos(), c.y + r * t.sin()));
        }
    };
    let mut out = Vec::new();
    arc(mid.add(nrm.scale(off)), a, b, &mut out);
    arc(mid.sub(nrm.scale(off)), b, a, &mut out);
    out
}

/// Shapes that highlight the last event (few, so plain shapes are fine), and what they show.
pub fn event_shapes(r: &Refiner, ev: &Event, rect: Rect, view: &View) -> (Vec<Shape>, Highlight) {
    let mut hl = Highlight {
        kind: Some(ev.kind().to_string()),
        ..Highlight::default()
    };
    // The encroachment region drawn: the lens's apex angle, or none for the circle.
    let lens = match r.params().encroachment {
        Encroachment::DiametralLens => Some(120.0),
        Encroachment::BoundLens => {
            Some(180.0 - 2.0 * refinery_engine::geometry::lens_theta(r.params().min_angle))
        }
        _ => None,
    };
    let m = r.mesh();
    let s = |p: Point| view.to_screen(rect, p);
    let vpos = |v: u32| m.point(v);
    let mut out = Vec::new();
    let circle_of = |a: Point, b: Point, c: Point| -> Option<(Point, f64)> {
        let cc = refinery_engine::geometry::circumcenter(a, b, c)?;
        Some((cc, cc.dist(a)))
    };
    let tri_shape = |t: &[u32; 3], color: Color32| -> Option<Shape> {
        let p: Vec<Pos2> = t.iter().map(|&v| vpos(v).map(s)).collect::<Option<_>>()?;
        Some(Shape::convex_polygon(
            p,
            color,
            Stroke::new(1.5, color.to_opaque()),
        ))
    };
    // The bad triangle's circumcircle.
    let circumcircle = |t: &[u32; 3]| -> Option<Shape> {
        let (a, b, c) = (vpos(t[0])?, vpos(t[1])?, vpos(t[2])?);
        let (cc, rad) = circle_of(a, b, c)?;
        Some(Shape::circle_stroke(
            s(cc),
            (rad * view.scale) as f32,
            Stroke::new(1.0, colors::BAD.to_opaque()),
        ))
    };
    let seg_shape = |ends: &[u32; 2], color: Color32| -> Option<Shape> {
        Some(Shape::line_segment(
            [s(vpos(ends[0])?), s(vpos(ends[1])?)],
            Stroke::new(3.5, color),
        ))
    };
    let region = |out: &mut Vec<Shape>, hl: &mut Highlight, ends: &[u32; 2], color: Color32| {
        if let (Some(a), Some(b)) = (vpos(ends[0]), vpos(ends[1])) {
            if let Some(apex) = lens {
                let pts: Vec<Pos2> = lens_outline(a, b, apex, 16).into_iter().map(s).collect();
                out.push(Shape::closed_line(pts, Stroke::new(1.0, color)));
                hl.region = Some("lens".into());
            } else {
                out.push(Shape::circle_stroke(
                    s(a.midpoint(b)),
                    (a.dist(b) / 2.0 * view.scale) as f32,
                    Stroke::new(1.0, color),
                ));
                hl.region = Some("circle".into());
            }
        }
    };
    match ev {
        Event::InsertCircumcenter {
            tri: t, at, cavity, ..
        } => {
            for c in cavity {
                out.extend(tri_shape(c, colors::CAVITY));
            }
            hl.cavity = cavity.len();
            out.extend(circumcircle(t));
            out.push(Shape::circle_filled(s(*at), 4.0, colors::NEW_VERTEX));
            hl.triangle = Some(*t);
            hl.candidate = Some(xy(*at));
            hl.new_vertex = Some(xy(*at));
        }
        Event::RejectCircumcenter {
            tri: t,
            at,
            encroached,
            declined,
            ..
        } => {
            out.extend(tri_shape(t, colors::BAD));
            hl.triangle = Some(*t);
            for e in encroached {
                let is_declined = declined.iter().any(|d| d.subsegment == *e);
                let color = if is_declined {
                    colors::DECLINED
                } else {
                    colors::ENCROACHED
                };
                out.extend(seg_shape(&e.ends, color));
                region(&mut out, &mut hl, &e.ends, color);
                if is_declined {
                    hl.declined.push(e.ends);
                } else {
                    hl.encroached.push(e.ends);
                }
            }
            out.extend(circumcircle(t));
            out.push(Shape::circle_stroke(
                s(*at),
                4.5,
                Stroke::new(2.0, colors::REJECTED),
            ));
            hl.candidate = Some(xy(*at));
            hl.rejected = Some(xy(*at));
        }
        Event::SplitSubsegment {
            subsegment,
            at,
            cavity,
            ..
        } => {
            for c in cavity {
                out.extend(tri_shape(c, colors::CAVITY));
            }
            hl.cavity = cavity.len();
            out.extend(seg_shape(&subsegment.ends, colors::ENCROACHED));
            hl.encroached.push(subsegment.ends);
            out.push(Shape::circle_filled(s(*at), 4.0, colors::NEW_VERTEX));
            hl.new_vertex = Some(xy(*at));
        }
        Event::DeleteVertex { at, subsegment, .. } => {
            out.extend(seg_shape(&subsegment.ends, colors::ENCROACHED));
            hl.encroached.push(subsegment.ends);
            if let (Some(a), Some(b)) = (vpos(subsegment.ends[0]), vpos(subsegment.ends[1])) {
                // Deletion uses the diametral circle, whatever the encroachment rule.
                out.push(Shape::circle_stroke(
                    s(a.midpoint(b)),
                    (a.dist(b) / 2.0 * view.scale) as f32,
                    Stroke::new(1.0, colors::DELETED),
                ));
            }
            out.push(Shape::circle_stroke(
                s(*at),
                5.0,
                Stroke::new(2.0, colors::DELETED),
            ));
            hl.deleted = Some(xy(*at));
        }
        Event::DeclineSplit {
            tri: t,
            at,
            declined,
            ..
        } => {
            out.extend(tri_shape(t, colors::BAD));
            hl.triangle = Some(*t);
            for d in declined {
                out.extend(seg_shape(&d.subsegment.ends, colors::DECLINED));
                region(&mut out, &mut hl, &d.subsegment.ends, colors::DECLINED);
                hl.declined.push(d.subsegment.ends);
            }
            out.push(Shape::circle_stroke(
                s(*at),
                4.5,
                Stroke::new(2.0, colors::REJECTED),
            ));
            hl.candidate = Some(xy(*at));
            hl.rejected = Some(xy(*at));
        }
        Event::FillCorner { at, .. } => {
            out.push(Shape::circle_filled(s(*at), 4.0, colors::NEW_VERTEX));
            hl.new_vertex = Some(xy(*at));
        }
        Event::Unsplittable { .. } | Event::Finished(_) => {}
    }
    (out, hl)
}

/// Most overlay shapes drawn at once (beyond, the overlay says it is thinned).
pub const OVERLAY_LIMIT: usize = 4000;

/// Overlays over the mesh: insertion-radius circles, parent -> child arrows (Fig. 11),
/// vertex kinds, rejected vertices.
pub fn overlay_shapes(r: &Refiner, o: &Overlays, rect: Rect, view: &View) -> Vec<Shape> {
    if !(o.radii || o.parents || o.kinds || o.rejected) {
        return Vec::new();
    }
    let m = r.mesh();
    let s = |p: Point| view.to_screen(rect, p);
    let vis = rect.expand(4.0);
    let mut out = Vec::new();
    let live: Vec<u32> = m
        .live_vertices()
        .filter(|&v| vis.contains(s(m.pt(v))))
        .collect();
    let step = (live.len() / OVERLAY_LIMIT).max(1);
    for &v in live.iter().step_by(step) {
        let info = r.vertex_info(v);
        let p = s(m.pt(v));
        if o.radii && info.radius.is_finite() {
            out.push(Shape::circle_stroke(
                p,
                (info.radius * view.scale) as f32,
                Stroke::new(0.7, colors::RADIUS),
            ));
        }
        if o.parents {
            let from = match info.parent {
                Some(Parent::Vertex(q)) => m.point(q),
                Some(Parent::Rejected(q)) => r.rejected().get(q as usize).map(|x| x.at),
                None => None,
            };
            if let Some(f) = from {
                out.push(Shape::line_segment(
                    [s(f), p],
                    Stroke::new(0.8, colors::PARENT),
                ));
                // Arrow head.
                let d = p - s(f);
                if d.length() > 6.0 {
                    let u = d.normalized();
                    let n = Vec2::new(-u.y, u.x);
                    out.push(Shape::convex_polygon(
                        vec![p, p - u * 6.0 + n * 2.5, p - u * 6.0 - n * 2.5],
                        colors::PARENT,
                        Stroke::NONE,
                    ));
                }
            }
        }
        if o.kinds {
            let c = match info.kind {
                VertexKind::Input => colors::INPUT_VERTEX,
                VertexKind::Segment => colors::SEGMENT_VERTEX,
                VertexKind::Free => colors::FREE_VERTEX,
            };
            out.push(Shape::circle_filled(p, 2.5, c));
        }
    }
    if o.rejected {
        for x in r.rejected().iter().take(OVERLAY_LIMIT) {
            let p = s(x.at);
            if vis.contains(p) {
                out.push(Shape::circle_stroke(
                    p,
                    3.0,
                    Stroke::new(1.2, colors::REJECTED),
                ));
            }
        }
    }
    out
}

/// Grid lines at a power of ten that gives 30–300 pixel spacing; returns the spacing.
pub fn grid_shapes(rect: Rect, view: &View, out: &mut Vec<Shape>) -> f64 {
    let spacing = grid_spacing(view);
    let lo = view.to_world(rect, rect.left_bottom());
    let hi = view.to_world(rect, rect.right_top());
    let (i0, i1) = (
        (lo.x / spacing).floor() as i64,
        (hi.x / spacing).ceil() as i64,
    );
    let (j0, j1) = (
        (lo.y / spacing).floor() as i64,
        (hi.y / spacing).ceil() as i64,
    );
    if (i1 - i0) > 400 || (j1 - j0) > 400 {
        return spacing;
    }
    for i in i0..=i1 {
        let x = view.to_screen(rect, Point::new(i as f64 * spacing, 0.0)).x;
        out.push(Shape::line_segment(
            [Pos2::new(x, rect.top()), Pos2::new(x, rect.bottom())],
            Stroke::new(1.0, colors::GRID),
        ));
    }
    for j in j0..=j1 {
        let y = view.to_screen(rect, Point::new(0.0, j as f64 * spacing)).y;
        out.push(Shape::line_segment(
            [Pos2::new(rect.left(), y), Pos2::new(rect.right(), y)],
            Stroke::new(1.0, colors::GRID),
        ));
    }
    spacing
}

/// The grid spacing for this zoom: a power of ten, 30 pixels or more.
pub fn grid_spacing(view: &View) -> f64 {
    let world_per_30px = 30.0 / view.scale;
    10f64.powf(world_per_30px.log10().ceil())
}

/// Snaps `p` to the grid of spacing `g`.
pub fn snap(p: Point, g: f64) -> Point {
    Point::new((p.x / g).round() * g, (p.y / g).round() * g)
}

/// The ancestry of vertex `v` (Fig. 11): a ring around it and an arrow from each ancestor to
/// its child, back to an input vertex.
pub fn ancestry_shapes(r: &Refiner, v: u32, rect: Rect, view: &View) -> Vec<Shape> {
    let stroke = Stroke::new(2.0, colors::PARENT);
    let mut out = Vec::new();
    let mut at = r.mesh().point(v);
    out.push(Shape::circle_stroke(
        view.to_screen(rect, at.unwrap_or_default()),
        7.0,
        stroke,
    ));
    for p in refinery_engine::debug::ancestry(r, v) {
        let from = match p {
            Parent::Vertex(q) => r.mesh().point(q),
            Parent::Rejected(q) => r.rejected().get(q as usize).map(|x| x.at),
        };
        if let (Some(f), Some(a)) = (from, at) {
            let (fs, to) = (view.to_screen(rect, f), view.to_screen(rect, a));
            out.extend(arrow(fs, to, stroke));
            out.push(Shape::circle_stroke(
                fs,
                4.0,
                Stroke::new(1.5, colors::PARENT),
            ));
        }
        at = from;
    }
    out
}

/// An arrow from `a` to `b` (as egui's `Painter::arrow` draws it: a shaft and two barbs).
fn arrow(a: Pos2, b: Pos2, stroke: Stroke) -> [Shape; 3] {
    let v = b - a;
    let tip = v.length() * 0.25;
    let dir = v.normalized();
    let rot = |d: egui::Vec2, ang: f32| {
        let (s, c) = ang.sin_cos();
        egui::vec2(c * d.x - s * d.y, s * d.x + c * d.y)
    };
    [
        Shape::line_segment([a, b], stroke),
        Shape::line_segment([b, b - tip * rot(dir, std::f32::consts::FRAC_PI_6)], stroke),
        Shape::line_segment(
            [b, b - tip * rot(dir, -std::f32::consts::FRAC_PI_6)],
            stroke,
        ),
    ]
}

#[cfg(test)]
mod test {
    use super::*;

    /// The angle at `p` between `a` and `b`, in degrees.
    fn seen(a: Point, b: Point, p: Point) -> f64 {
        let (u, v) = (a.sub(p), b.sub(p));
        (u.dot(v) / (u.norm2() * v.norm2()).sqrt())
            .clamp(-1.0, 1.0)
            .acos()
            .to_degrees()
    }

    #[test]
    fn a_lens_outline_sees_its_subsegment_at_the_apex_angle() {
        let (a, b) = (Point::new(0.3, -0.2), Point::new(2.1, 0.9));
        for apex in [90.0, 120.0, 130.0, 160.0] {
            let pts = lens_outline(a, b, apex, 16);
            assert_eq!(pts.len(), 32);
            let mut sides = (0, 0);
            for p in pts.iter().filter(|p| p.dist(a) > 1e-9 && p.dist(b) > 1e-9) {
                let s = seen(a, b, *p);
                assert!((s - apex).abs() < 1e-6, "apex {apex}: a point sees {s}");
                if refinery_engine::geometry::orient2d(a, b, *p) > 0.0 {
                    sides.0 += 1;
                } else {
                    sides.1 += 1;
                }
            }
            assert!(
                sides.0 >= 14 && sides.1 >= 14,
                "apex {apex}: both arcs {sides:?}"
            );
        }
    }
}
