//! The mesh drawn as one cached `epaint::Mesh` (fills and edges as thin quads), rebuilt only
//! when the mesh, the view or the shading changes (see DESIGN-NOTES: egui re-tessellates every
//! shape every frame, so a shape per triangle does not scale).

use super::*;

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
    /// When the drawn data was last built (it changes with each rebuild).
    pub fn built_at(&self) -> Option<web_time::Instant> {
        self.built
    }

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
    let screen: Vec<Pos2> = (0..m.num_vertices())
        .map(VertexId::from_index)
        .map(|v| view.to_screen(rect, m.pt(v)))
        .collect();
    let vis = rect.expand(2.0);
    // Triangles in view and their mean size on screen: edges of sub-pixel triangles are
    // not drawn (they would only darken the fill and cost two thirds of the vertices).
    let mut visible: Vec<TriId> = Vec::with_capacity(m.num_triangles());
    let mut area_px = 0.0f32;
    for t in m.triangles() {
        let [a, b, c] = m.triangle(t);
        let p = [screen[a], screen[b], screen[c]];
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
    let color = triangle_colors(r, shading, lfs, dense_fill);
    out.vertices.reserve(visible.len() * 3);
    out.indices.reserve(visible.len() * 3);
    for &t in &visible {
        let [a, b, c] = m.triangle(t);
        let p = [screen[a], screen[b], screen[c]];
        tri(&mut out, p, color(t));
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
            let (a, b) = (screen[m.org(e)], screen[m.dest(e)]);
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
