//! The canvas: a world-to-screen view that pans and zooms, and the drawing of the mesh and
//! of the current event.
//!
//! The mesh is drawn as one `epaint::Mesh` (fills and edges as thin quads), cached and rebuilt
//! only when the mesh or the view changes: egui re-tessellates every *shape* every frame, so a
//! shape per triangle or per edge does not scale (see DESIGN-NOTES).

use egui::epaint::{Mesh as EMesh, Vertex};
use egui::{Color32, Pos2, Rect, Shape, Stroke, Vec2};
use refinery_engine::mesh::NONE;
use refinery_engine::trace::Event;
use refinery_engine::{Point, Refiner};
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

/// Colours, shared by the drawing and the legend.
pub mod colors {
    use egui::Color32;
    pub const FILL: Color32 = Color32::from_rgb(222, 232, 245);
    pub const EDGE: Color32 = Color32::from_rgb(90, 110, 140);
    pub const SUBSEGMENT: Color32 = Color32::from_rgb(20, 20, 30);
    pub const NEW_VERTEX: Color32 = Color32::from_rgb(30, 150, 60);
    pub const REJECTED: Color32 = Color32::from_rgb(210, 40, 40);
    pub const ENCROACHED: Color32 = Color32::from_rgb(230, 60, 30);
    pub const CAVITY: Color32 = Color32::from_rgba_premultiplied(120, 200, 120, 90);
    pub const BAD: Color32 = Color32::from_rgba_premultiplied(230, 150, 40, 110);
    pub const DELETED: Color32 = Color32::from_rgb(150, 60, 200);
    /// A subsegment whose split the Terminator declined.
    pub const DECLINED: Color32 = Color32::from_rgb(40, 110, 220);
}

/// A cached tessellation of the mesh for one view.
#[derive(Default)]
pub struct MeshCache {
    key: Option<(u64, u64, [u64; 3], [u32; 4])>,
    shape: Option<Arc<EMesh>>,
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
    pub fn shape(&mut self, r: &Refiner, rect: Rect, view: &View, version: u64) -> Shape {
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
        );
        if self.key != Some(key) || self.shape.is_none() {
            self.shape = Some(Arc::new(build_mesh(r, rect, view)));
            self.key = Some(key);
        }
        match &self.shape {
            Some(s) => Shape::mesh(s.clone()),
            None => Shape::Noop,
        }
    }
}

fn build_mesh(r: &Refiner, rect: Rect, view: &View) -> EMesh {
    let m = r.mesh();
    let mut out = EMesh::default();
    let screen: Vec<Pos2> = m.points.iter().map(|&p| view.to_screen(rect, p)).collect();
    let vis = rect.expand(2.0);
    for t in m.triangles() {
        let [a, b, c] = m.tri[t as usize];
        let p = [screen[a as usize], screen[b as usize], screen[c as usize]];
        let bb = Rect::from_points(&p);
        if !bb.intersects(vis) {
            continue;
        }
        tri(&mut out, p, colors::FILL);
    }
    for t in m.triangles() {
        for k in 0..3u32 {
            let e = 3 * t + k;
            let tw = m.twin[e as usize];
            if tw != NONE && tw < e {
                continue; // draw each edge once
            }
            let (a, b) = (screen[m.org(e) as usize], screen[m.dest(e) as usize]);
            if !Rect::from_two_pos(a, b).intersects(vis) {
                continue;
            }
            if m.is_subsegment(e) {
                quad(&mut out, a, b, 1.2, colors::SUBSEGMENT);
            } else {
                quad(&mut out, a, b, 0.45, colors::EDGE);
            }
        }
    }
    out
}

/// Shapes that highlight the last event (few, so plain shapes are fine).
pub fn event_shapes(r: &Refiner, ev: &Event, rect: Rect, view: &View) -> Vec<Shape> {
    let m = r.mesh();
    let s = |p: Point| view.to_screen(rect, p);
    let vpos = |v: u32| m.points.get(v as usize).copied();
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
    let seg_shape = |ends: &[u32; 2], color: Color32| -> Option<Shape> {
        Some(Shape::line_segment(
            [s(vpos(ends[0])?), s(vpos(ends[1])?)],
            Stroke::new(3.5, color),
        ))
    };
    match ev {
        Event::InsertCircumcenter {
            tri: t, at, cavity, ..
        } => {
            for c in cavity {
                out.extend(tri_shape(c, colors::CAVITY));
            }
            if let (Some(a), Some(b), Some(c)) = (vpos(t[0]), vpos(t[1]), vpos(t[2])) {
                if let Some((cc, rad)) = circle_of(a, b, c) {
                    out.push(Shape::circle_stroke(
                        s(cc),
                        (rad * view.scale) as f32,
                        Stroke::new(1.0, colors::BAD.to_opaque()),
                    ));
                }
            }
            out.push(Shape::circle_filled(s(*at), 4.0, colors::NEW_VERTEX));
        }
        Event::RejectCircumcenter {
            tri: t,
            at,
            encroached,
            ..
        } => {
            out.extend(tri_shape(t, colors::BAD));
            for e in encroached {
                out.extend(seg_shape(&e.ends, colors::ENCROACHED));
                if let (Some(a), Some(b)) = (vpos(e.ends[0]), vpos(e.ends[1])) {
                    let mid = a.midpoint(b);
                    out.push(Shape::circle_stroke(
                        s(mid),
                        (a.dist(b) / 2.0 * view.scale) as f32,
                        Stroke::new(1.0, colors::ENCROACHED),
                    ));
                }
            }
            out.push(Shape::circle_stroke(
                s(*at),
                4.5,
                Stroke::new(2.0, colors::REJECTED),
            ));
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
            out.extend(seg_shape(&subsegment.ends, colors::ENCROACHED));
            out.push(Shape::circle_filled(s(*at), 4.0, colors::NEW_VERTEX));
        }
        Event::DeleteVertex { at, subsegment, .. } => {
            out.extend(seg_shape(&subsegment.ends, colors::ENCROACHED));
            out.push(Shape::circle_stroke(
                s(*at),
                5.0,
                Stroke::new(2.0, colors::DELETED),
            ));
        }
        Event::DeclineSplit {
            tri: t,
            at,
            declined,
            ..
        } => {
            out.extend(tri_shape(t, colors::BAD));
            for d in declined {
                out.extend(seg_shape(&d.subsegment.ends, colors::DECLINED));
            }
            out.push(Shape::circle_stroke(
                s(*at),
                4.5,
                Stroke::new(2.0, colors::REJECTED),
            ));
        }
        Event::FillCorner { at, .. } => {
            out.push(Shape::circle_filled(s(*at), 4.0, colors::NEW_VERTEX));
        }
        Event::Unsplittable { .. } | Event::Finished(_) => {}
    }
    out
}
