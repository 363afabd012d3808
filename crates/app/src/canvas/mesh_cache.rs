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
    /// The mesh triangles the shape was built from.
    triangles: usize,
}

fn cache_key(version: u64, steps: u64, view: &View, rect: Rect, shading: Shading) -> CacheKey {
    (
        version,
        steps,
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
    )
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

    /// Is there a shape of this document and shading (of any step, view and canvas), which
    /// [`MeshCache::shape`] with a `max_age` would keep?
    pub fn holds(&self, version: u64, shading: Shading) -> bool {
        self.shape.is_some() && self.key.is_some_and(|c| c.0 == version && c.4 == shading)
    }

    /// The mesh triangles of the held tessellation (0 when none is held).
    pub fn triangles(&self) -> usize {
        self.triangles
    }

    /// Forgets the shape (the mesh is drawn on the GPU: a tessellation of a large mesh kept
    /// here would hold tens of megabytes for nothing).
    pub fn release(&mut self) {
        *self = MeshCache::default();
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
        let key = cache_key(version, r.steps(), view, rect, shading);
        let young = |c: &Self| {
            max_age.is_some_and(|a| {
                c.built
                    .is_some_and(|b| b.elapsed().as_secs_f64() < a.max(9.0 * c.build_secs))
            })
        };
        let same_doc = self.key.is_some_and(|k| k.0 == key.0 && k.4 == key.4);
        let keep = self.key == Some(key) || (same_doc && young(self));
        if keep {
            if let (Some(k), Some(shape)) = (self.key, self.shape.as_mut()) {
                if (k.2, k.3) != (key.2, key.3) {
                    // A young shape of an earlier step on a moved canvas or view (the
                    // status line wraps anew as a run begins, and the view is fitted anew):
                    // the old tessellation is placed anew (an affine map of its screen
                    // points) rather than the growing mesh tessellated again. (A pan or zoom
                    // by the user asks for no young shape: see the canvas.)
                    replace(Arc::make_mut(shape), (k.2, k.3), (key.2, key.3));
                    self.key = Some((k.0, k.1, key.2, key.3, k.4));
                }
            }
        }
        if !keep || self.shape.is_none() {
            let t0 = web_time::Instant::now();
            self.shape = Some(Arc::new(build_mesh(r, rect, view, shading, lfs)));
            self.triangles = r.mesh().num_triangles();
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

/// Moves the screen points of a tessellation made for one view and canvas rectangle (as in
/// the cache key: bits of the view's centre and scale, of the rectangle's corners) to where
/// another puts them: `q' = c1 + (q - c0) s1 / s0 + (w0 - w1) s1`, y flipped for the world.
fn replace(m: &mut EMesh, (v0, r0): ([u64; 3], [u32; 4]), (v1, r1): ([u64; 3], [u32; 4])) {
    let f = |b: [u32; 4]| {
        let [x0, y0, x1, y1] = b.map(f32::from_bits);
        ((x0 + x1) as f64 / 2.0, (y0 + y1) as f64 / 2.0)
    };
    let ((c0x, c0y), (c1x, c1y)) = (f(r0), f(r1));
    let [w0x, w0y, s0] = v0.map(f64::from_bits);
    let [w1x, w1y, s1] = v1.map(f64::from_bits);
    let k = s1 / s0;
    let (bx, by) = (c1x + (w0x - w1x) * s1, c1y - (w0y - w1y) * s1);
    for v in &mut m.vertices {
        v.pos = Pos2::new(
            (bx + (v.pos.x as f64 - c0x) * k) as f32,
            (by + (v.pos.y as f64 - c0y) * k) as f32,
        );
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

#[cfg(test)]
mod test {
    use super::*;

    /// During a run a young tessellation of an earlier step is kept on a moved canvas or a
    /// refitted view (placed anew); asked with no age (a pan or zoom by the user, as the
    /// canvas asks), the mesh of the step reached is drawn.
    #[test]
    fn a_young_shape_is_kept_on_a_moved_canvas_not_on_a_moved_view() {
        let pslg = refinery_engine::Pslg {
            vertices: vec![
                Point::new(0.0, 0.0),
                Point::new(1.0, 0.0),
                Point::new(1.0, 1.0),
                Point::new(0.0, 1.0),
            ],
            segments: vec![[0, 1], [1, 2], [2, 3], [3, 0]],
            ..Default::default()
        };
        let params = refinery_engine::Params {
            max_area: Some(0.001),
            ..Default::default()
        };
        let mut r = refinery_engine::Refiner::new(&pslg, params).expect("a square");
        let view = View {
            center: [0.5, 0.5],
            scale: 400.0,
        };
        let rect = Rect::from_min_max(Pos2::new(0.0, 0.0), Pos2::new(500.0, 500.0));
        let mut cache = MeshCache::default();
        let young = Some(f64::INFINITY);
        let sh = Shading::default();
        let _ = cache.shape(&r, rect, &view, 1, sh, None, young);
        let before = cache.triangles;
        for _ in 0..200 {
            r.step();
        }
        assert!(r.mesh().num_triangles() > before, "the run made triangles");
        // The canvas moves (a status line of another height): kept, placed anew.
        let moved = Rect::from_min_max(Pos2::new(0.0, 0.0), Pos2::new(500.0, 482.0));
        let _ = cache.shape(&r, moved, &view, 1, sh, None, young);
        assert_eq!(cache.triangles, before, "kept on a moved canvas");
        // The view is fitted anew to the moved canvas: kept, placed anew.
        let fitted = View {
            scale: 386.0,
            ..view
        };
        let _ = cache.shape(&r, moved, &fitted, 1, sh, None, young);
        assert_eq!(cache.triangles, before, "kept on a refitted view");
        // The user pans: the mesh of the step reached.
        let panned = View {
            center: [0.4, 0.5],
            ..fitted
        };
        let _ = cache.shape(&r, moved, &panned, 1, sh, None, None);
        assert_eq!(
            cache.triangles,
            r.mesh().num_triangles(),
            "drawn anew for the pan"
        );
    }

    #[test]
    fn a_tessellation_placed_anew_lands_where_the_new_view_puts_the_points() {
        let (v0, r0) = (
            View {
                center: [0.5, 0.5],
                scale: 400.0,
            },
            Rect::from_min_max(Pos2::new(287.0, 72.0), Pos2::new(940.0, 680.0)),
        );
        let (v1, r1) = (
            View {
                center: [0.3, 0.7],
                scale: 650.0,
            },
            Rect::from_min_max(Pos2::new(287.0, 72.0), Pos2::new(940.0, 662.0)),
        );
        let world = [
            Point::new(0.0, 0.0),
            Point::new(1.0, 0.25),
            Point::new(0.35, 0.9),
        ];
        let mut m = EMesh::default();
        for p in world {
            m.colored_vertex(v0.to_screen(r0, p), Color32::WHITE);
        }
        let (k0, k1) = (
            cache_key(1, 0, &v0, r0, Shading::default()),
            cache_key(1, 0, &v1, r1, Shading::default()),
        );
        replace(&mut m, (k0.2, k0.3), (k1.2, k1.3));
        for (v, p) in m.vertices.iter().zip(world) {
            let want = v1.to_screen(r1, p);
            assert!((v.pos - want).length() < 1e-3, "{:?} for {want:?}", v.pos);
        }
    }
}
