//! The canvas: a world-to-screen view that pans and zooms, and the drawing of the mesh and
//! of the current event.
//!
//! The mesh is drawn as one `epaint::Mesh` (fills and edges as thin quads), cached and rebuilt
//! only when the mesh or the view changes: egui re-tessellates every *shape* every frame, so a
//! shape per triangle or per edge does not scale (see DESIGN-NOTES).

//! Parts: [`mesh_cache`] (the cached tessellation of the mesh), [`gpu`] (the mesh in vertex
//! buffers, drawn by a paint callback, for large meshes), [`still`] (the panels' picture
//! held during a pan or zoom), [`highlight`] (the current
//! event's shapes and what they show); here the view, the overlays, the grid and the ancestry.

mod gl;
mod gpu;
mod highlight;
mod mesh_cache;
mod still;
mod view_spec;

pub use gpu::{GpuMesh, GpuMode, GPU_TRIANGLES};
pub use highlight::{event_shapes, lens_outline, Highlight};
pub use mesh_cache::MeshCache;
pub use still::{frame_picture, PanelStill, Picture};
pub use view_spec::{parse_view, ViewSpec};

use egui::epaint::{Mesh as EMesh, Vertex};
use egui::{Color32, Pos2, Rect, Shape, Stroke, Vec2};
use refinery_engine::geometry::{min_angle_deg, Encroachment};
use refinery_engine::lfs::LocalFeatureSize;
use refinery_engine::mesh::Mesh;
use refinery_engine::trace::{Event, Parent};
use refinery_engine::{Point, Refiner, TriId, VertexId, VertexKind};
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

/// The fill colour of each triangle of `r` for a shading (`plain` for [`Shading::Plain`]):
/// quality by its smallest angle against the bound, lfs or size over lfs on a scale spanning
/// the mesh's values (computed here, once). Shared by the CPU mesh and the GPU buffers.
pub(crate) fn triangle_colors<'a>(
    r: &'a Refiner,
    shading: Shading,
    lfs: Option<&'a LocalFeatureSize>,
    plain: Color32,
) -> impl Fn(TriId) -> Color32 + 'a {
    let m = r.mesh();
    let bound = r.params().min_angle;
    let lfs_at = move |t: TriId| {
        let [a, b, c] = m.tri_points(t);
        let g = Point::new((a.x + b.x + c.x) / 3.0, (a.y + b.y + c.y) / 3.0);
        lfs.map_or(f64::INFINITY, |l| l.at(g))
    };
    let size_over_lfs = move |t: TriId| {
        let [a, b, c] = m.tri_points(t);
        refinery_engine::geometry::signed_area(a, b, c).abs().sqrt() / lfs_at(t)
    };
    let field = r.size_field();
    let size_at = move |t: TriId| {
        let [a, b, c] = m.tri_points(t);
        field.map_or(f64::INFINITY, |f| {
            f.at((a.x + b.x + c.x) / 3.0, (a.y + b.y + c.y) / 3.0)
        })
    };
    let value = move |t: TriId| match shading {
        Shading::Density => size_over_lfs(t),
        Shading::Size => size_at(t),
        _ => lfs_at(t),
    };
    let scaled = match shading {
        Shading::Lfs | Shading::Density => lfs.is_some(),
        Shading::Size => field.is_some(),
        _ => false,
    };
    let (lo, hi) = if scaled {
        m.triangles()
            .map(value)
            .filter(|v| v.is_finite() && *v > 0.0)
            .fold((f64::INFINITY, 0.0f64), |(a, b), v| (a.min(v), b.max(v)))
    } else {
        (1.0, 1.0)
    };
    move |t: TriId| match shading {
        Shading::Plain => plain,
        Shading::Quality => {
            let [pa, pb, pc] = m.tri_points(t);
            colors::quality(min_angle_deg(pa, pb, pc), bound)
        }
        Shading::Lfs => colors::lfs(lfs_at(t), lo, hi),
        Shading::Density => colors::lfs(size_over_lfs(t), lo, hi),
        Shading::Size if field.is_some() => colors::lfs(size_at(t), lo, hi),
        Shading::Size => plain,
    }
}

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
    /// By the size field (`size=`) at the centroid: the edge length wanted there, light where
    /// it is large, dark where it is small (the mesh follows it).
    Size,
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

impl Overlays {
    /// The names of the overlays on (the grid aside), as lessons and the state export say
    /// them: `radii`, `parents`, `kinds`, `rejected`.
    pub fn names(&self) -> Vec<&'static str> {
        [
            ("radii", self.radii),
            ("parents", self.parents),
            ("kinds", self.kinds),
            ("rejected", self.rejected),
        ]
        .into_iter()
        .filter_map(|(n, on)| on.then_some(n))
        .collect()
    }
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
    let live: Vec<VertexId> = m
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
pub fn ancestry_shapes(r: &Refiner, v: VertexId, rect: Rect, view: &View) -> Vec<Shape> {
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
