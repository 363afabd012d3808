//! The mesh on the GPU (#18; `../shared/DESIGN-NOTES.md`, "Drawing many triangles in egui"):
//! the fills and the edges are uploaded to vertex buffers once per change of the mesh or of
//! the shading, and drawn by an `egui_glow` paint callback whose view (centre and zoom) is a
//! uniform. Panning and zooming then cost the same CPU time whatever the size of the mesh,
//! where the cached `epaint::Mesh` of [`super::MeshCache`] is rebuilt on every view change.
//!
//! Positions are `f32` relative to the mesh's bounding-box centre (the view shift is computed
//! in `f64`); colours are sRGB bytes, as egui paints in gamma space. Edges are one-pixel
//! `GL_LINES` (WebGL has no wide lines); subsegments are drawn three times, a pixel apart,
//! to read as thicker.

// glow's GL calls are `unsafe fn`s: they are sound with a current context, which egui_glow
// guarantees inside a paint callback; the only other unsafe is viewing plain vertex data as
// bytes. The rest of the workspace denies unsafe code.
#![allow(unsafe_code)]

use super::*;
use eframe::egui_glow;
use eframe::glow::{self, HasContext};
use std::sync::Mutex;

/// From this many triangles the canvas draws the mesh on the GPU (when it has a GL context
/// and the `gpu` option is `auto`).
pub const GPU_TRIANGLES: usize = 100_000;

/// The `gpu` option: `auto` (on from [`GPU_TRIANGLES`]), `on` or `off`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum GpuMode {
    #[default]
    Auto,
    On,
    Off,
}

impl std::str::FromStr for GpuMode {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s.trim() {
            "auto" => Ok(GpuMode::Auto),
            "on" | "true" => Ok(GpuMode::On),
            "off" | "false" => Ok(GpuMode::Off),
            x => Err(format!("gpu=\"{x}\": expected one of auto, on, off")),
        }
    }
}

/// One vertex as uploaded: position relative to the origin, sRGB colour.
#[repr(C)]
#[derive(Clone, Copy)]
struct GpuVertex {
    x: f32,
    y: f32,
    rgba: [u8; 4],
}

const STRIDE: i32 = std::mem::size_of::<GpuVertex>() as i32;

/// What waits for the next paint, and the GL objects once made.
#[derive(Default)]
struct Shared {
    pending: Option<Buffers>,
    gl: Option<GlObjects>,
    /// The GL objects could not be made (shader error); the canvas falls back to the CPU.
    failed: Option<String>,
}

struct Buffers {
    fill: Vec<GpuVertex>,
    edges: Vec<GpuVertex>,
    subsegments: Vec<GpuVertex>,
}

struct GlObjects {
    program: glow::Program,
    /// (vertex array, buffer, vertex count) for fills, edges, subsegments.
    sets: [(glow::VertexArray, glow::Buffer, i32); 3],
}

/// The uploaded mesh of one canvas, and what it was built from.
#[derive(Default)]
pub struct GpuMesh {
    shared: Arc<Mutex<Shared>>,
    key: Option<(u64, u64, Shading)>,
    origin: [f64; 2],
    /// Mean edge length (world units), for the decision to draw the edges at this zoom.
    mean_edge: f64,
    built: Option<web_time::Instant>,
    build_secs: f64,
}

impl GpuMesh {
    /// When the drawn data was last built (it changes with each rebuild).
    pub fn built_at(&self) -> Option<web_time::Instant> {
        self.built
    }

    /// Did making the GL objects fail (the canvas then draws on the CPU)?
    pub fn failed(&self) -> Option<String> {
        self.shared.lock().ok().and_then(|s| s.failed.clone())
    }

    /// The paint callback drawing `r`'s mesh in `rect` for this view. The vertex data is
    /// rebuilt when the document, the step or the shading changed (during a run to the end at
    /// most every `max_age` seconds or nine times its build time, as [`MeshCache::shape`]).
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
        let key = (version, r.steps(), shading);
        let young = self.built.is_some_and(|b| {
            max_age.is_some_and(|a| b.elapsed().as_secs_f64() < a.max(9.0 * self.build_secs))
        });
        let same_but_step = self.key.is_some_and(|k| k.0 == key.0 && k.2 == key.2);
        if !(self.key == Some(key) || (same_but_step && young)) {
            let t0 = web_time::Instant::now();
            let (buffers, origin, mean_edge) = build(r, shading, lfs);
            if let Ok(mut s) = self.shared.lock() {
                s.pending = Some(buffers);
            }
            self.origin = origin;
            self.mean_edge = mean_edge;
            self.key = Some(key);
            self.build_secs = t0.elapsed().as_secs_f64();
            self.built = Some(web_time::Instant::now());
        }
        // World → normalised device coordinates of the callback's viewport (the rect).
        let sx = 2.0 * view.scale / rect.width().max(1.0) as f64;
        let sy = 2.0 * view.scale / rect.height().max(1.0) as f64;
        let shift = [
            ((self.origin[0] - view.center[0]) * sx) as f32,
            ((self.origin[1] - view.center[1]) * sy) as f32,
        ];
        let scale = [sx as f32, sy as f32];
        // Edges only where triangles are at least 4 px across; a dense mesh reads darker.
        let mean_edge_px = (self.mean_edge * view.scale) as f32;
        let draw_edges = mean_edge_px >= 4.0;
        let blend = if draw_edges || shading != Shading::Plain {
            0.0
        } else {
            (1.0 - mean_edge_px / 4.0).clamp(0.0, 1.0) * 0.35 + 0.15
        };
        // One pixel in NDC, for the subsegments' second and third pass.
        let px = [2.0 / rect.width().max(1.0), 2.0 / rect.height().max(1.0)];
        let shared = self.shared.clone();
        let callback = egui_glow::CallbackFn::new(move |_info, painter| {
            let gl = painter.gl();
            let Ok(mut s) = shared.lock() else { return };
            if s.gl.is_none() && s.failed.is_none() {
                match unsafe { make_objects(gl) } {
                    Ok(o) => s.gl = Some(o),
                    Err(e) => s.failed = Some(e),
                }
            }
            let pending = s.pending.take();
            let Some(o) = s.gl.as_mut() else { return };
            unsafe {
                if let Some(b) = pending {
                    for (k, data) in [b.fill, b.edges, b.subsegments].into_iter().enumerate() {
                        upload(gl, &mut o.sets[k], &data);
                    }
                }
                draw(gl, o, shift, scale, blend, draw_edges, px);
            }
        });
        Shape::Callback(egui::PaintCallback {
            rect,
            callback: Arc::new(callback),
        })
    }
}

/// The vertex data of `r`'s mesh: fills (three vertices a triangle, coloured by the
/// shading), edges and subsegments (two a segment); the origin; the mean edge length.
fn build(
    r: &Refiner,
    shading: Shading,
    lfs: Option<&LocalFeatureSize>,
) -> (Buffers, [f64; 2], f64) {
    let m = r.mesh();
    let (mut lo, mut hi) = ([f64::MAX; 2], [f64::MIN; 2]);
    for t in m.triangles() {
        for p in m.tri_points(t) {
            lo = [lo[0].min(p.x), lo[1].min(p.y)];
            hi = [hi[0].max(p.x), hi[1].max(p.y)];
        }
    }
    let origin = [(lo[0] + hi[0]) / 2.0, (lo[1] + hi[1]) / 2.0];
    let rel = |p: Point| ((p.x - origin[0]) as f32, (p.y - origin[1]) as f32);
    let color = triangle_colors(r, shading, lfs, colors::FILL);
    let n = m.num_triangles();
    let mut fill = Vec::with_capacity(3 * n);
    let mut edges = Vec::with_capacity(3 * n);
    let mut subsegments = Vec::new();
    let mut area = 0.0;
    let vertex = |p: Point, c: Color32| {
        let (x, y) = rel(p);
        GpuVertex {
            x,
            y,
            rgba: c.to_array(),
        }
    };
    for t in m.triangles() {
        let ps = m.tri_points(t);
        area += refinery_engine::geometry::signed_area(ps[0], ps[1], ps[2]).abs();
        let c = color(t);
        fill.extend(ps.map(|p| vertex(p, c)));
        for e in Mesh::half_edges(t) {
            if m.twin(e).is_some_and(|tw| tw < e) {
                continue; // each edge once
            }
            let (a, b) = (m.pt(m.org(e)), m.pt(m.dest(e)));
            if m.is_subsegment(e) {
                subsegments.extend([vertex(a, colors::SUBSEGMENT), vertex(b, colors::SUBSEGMENT)]);
            } else {
                edges.extend([vertex(a, colors::EDGE), vertex(b, colors::EDGE)]);
            }
        }
    }
    let mean_edge = (area / n.max(1) as f64).sqrt() * 1.5;
    (
        Buffers {
            fill,
            edges,
            subsegments,
        },
        origin,
        mean_edge,
    )
}

const VERTEX: &str = r#"
in vec2 a_pos;
in vec4 a_color;
uniform vec2 u_shift;
uniform vec2 u_scale;
uniform vec2 u_nudge;
uniform vec4 u_tint;
uniform float u_blend;
out vec4 v_color;
void main() {
    gl_Position = vec4(a_pos * u_scale + u_shift + u_nudge, 0.0, 1.0);
    v_color = mix(a_color, u_tint, u_blend);
}
"#;

const FRAGMENT: &str = r#"
precision mediump float;
in vec4 v_color;
out vec4 out_color;
void main() {
    out_color = v_color;
}
"#;

/// Compiles the program and makes the three vertex arrays.
unsafe fn make_objects(gl: &glow::Context) -> Result<GlObjects, String> {
    let version = egui_glow::ShaderVersion::get(gl);
    if !version.is_new_shader_interface() {
        return Err(format!("{version:?} has no in/out shader interface"));
    }
    let program = gl.create_program()?;
    let mut shaders = Vec::new();
    for (kind, src) in [
        (glow::VERTEX_SHADER, VERTEX),
        (glow::FRAGMENT_SHADER, FRAGMENT),
    ] {
        let sh = gl.create_shader(kind)?;
        gl.shader_source(sh, &format!("{}\n{src}", version.version_declaration()));
        gl.compile_shader(sh);
        if !gl.get_shader_compile_status(sh) {
            return Err(gl.get_shader_info_log(sh));
        }
        gl.attach_shader(program, sh);
        shaders.push(sh);
    }
    gl.bind_attrib_location(program, 0, "a_pos");
    gl.bind_attrib_location(program, 1, "a_color");
    gl.link_program(program);
    if !gl.get_program_link_status(program) {
        return Err(gl.get_program_info_log(program));
    }
    for sh in shaders {
        gl.detach_shader(program, sh);
        gl.delete_shader(sh);
    }
    let set = || -> Result<(glow::VertexArray, glow::Buffer, i32), String> {
        let vao = gl.create_vertex_array()?;
        let buf = gl.create_buffer()?;
        gl.bind_vertex_array(Some(vao));
        gl.bind_buffer(glow::ARRAY_BUFFER, Some(buf));
        gl.enable_vertex_attrib_array(0);
        gl.vertex_attrib_pointer_f32(0, 2, glow::FLOAT, false, STRIDE, 0);
        gl.enable_vertex_attrib_array(1);
        gl.vertex_attrib_pointer_f32(1, 4, glow::UNSIGNED_BYTE, true, STRIDE, 8);
        gl.bind_vertex_array(None);
        Ok((vao, buf, 0))
    };
    let sets = [set()?, set()?, set()?];
    Ok(GlObjects { program, sets })
}

unsafe fn upload(
    gl: &glow::Context,
    set: &mut (glow::VertexArray, glow::Buffer, i32),
    data: &[GpuVertex],
) {
    // SAFETY: GpuVertex is repr(C) plain data (two f32 and four u8, no padding).
    let bytes = std::slice::from_raw_parts(data.as_ptr().cast::<u8>(), std::mem::size_of_val(data));
    gl.bind_buffer(glow::ARRAY_BUFFER, Some(set.1));
    gl.buffer_data_u8_slice(glow::ARRAY_BUFFER, bytes, glow::STATIC_DRAW);
    gl.bind_buffer(glow::ARRAY_BUFFER, None);
    set.2 = data.len() as i32;
}

#[allow(clippy::too_many_arguments)]
unsafe fn draw(
    gl: &glow::Context,
    o: &GlObjects,
    shift: [f32; 2],
    scale: [f32; 2],
    blend: f32,
    draw_edges: bool,
    px: [f32; 2],
) {
    gl.use_program(Some(o.program));
    // Uniform locations are looked up each frame (WebGL's are not Send; DESIGN-NOTES).
    let loc = |name: &str| gl.get_uniform_location(o.program, name);
    gl.uniform_2_f32(loc("u_shift").as_ref(), shift[0], shift[1]);
    gl.uniform_2_f32(loc("u_scale").as_ref(), scale[0], scale[1]);
    let e = colors::EDGE.to_normalized_gamma_f32();
    gl.uniform_4_f32(loc("u_tint").as_ref(), e[0], e[1], e[2], e[3]);
    let nudge = loc("u_nudge");
    let blend_at = loc("u_blend");
    gl.disable(glow::CULL_FACE);
    gl.enable(glow::BLEND);
    gl.blend_func(glow::ONE, glow::ONE_MINUS_SRC_ALPHA);
    let pass = |set: usize, mode: u32, blend: f32, n: [f32; 2]| {
        let (vao, _, count) = o.sets[set];
        if count == 0 {
            return;
        }
        gl.uniform_1_f32(blend_at.as_ref(), blend);
        gl.uniform_2_f32(nudge.as_ref(), n[0], n[1]);
        gl.bind_vertex_array(Some(vao));
        gl.draw_arrays(mode, 0, count);
    };
    pass(0, glow::TRIANGLES, blend, [0.0, 0.0]);
    if draw_edges {
        pass(1, glow::LINES, 0.0, [0.0, 0.0]);
    }
    for n in [[0.0, 0.0], [px[0], 0.0], [0.0, px[1]]] {
        pass(2, glow::LINES, 0.0, n);
    }
    gl.bind_vertex_array(None);
}
