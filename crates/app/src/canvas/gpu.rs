//! The mesh on the GPU (#18; `../shared/DESIGN-NOTES.md`, "Drawing many triangles in egui"),
//! drawn by an `egui_glow` paint callback whose view (centre and zoom) is a uniform: panning
//! and zooming cost the same CPU time whatever the size of the mesh, where the cached
//! `epaint::Mesh` of [`super::MeshCache`] is rebuilt on every view change.
//!
//! The mesh lives in three textures read by `texelFetch` (WebGL2), laid out like the engine's
//! arrays: the triangle *slots* (three vertex ids and a byte of flags: alive, which of its
//! edges it draws, which are subsegments), a colour per slot, and the vertex positions. The
//! fills are `3 × slots` vertices and the edges `6 × slots`, with no vertex buffer: the vertex
//! shader finds its slot and corner from `gl_VertexID` (a dead slot or an edge drawn by the
//! other triangle goes outside the clip volume). A step changes a handful of slots, so a
//! change of step compares the slots with those drawn and uploads only the texture rows that
//! differ (`texSubImage2D`); a step back at 1e6 triangles uploads kilobytes where whole vertex
//! buffers were 72 MB (most of a step back's time in software WebGL). The subsegments, few,
//! stay a small vertex buffer rebuilt on change, drawn three times a pixel apart to read
//! thicker (WebGL has no wide lines).
//!
//! Positions are `f32` relative to the mesh's bounding-box centre at the first build (the
//! view shift is computed in `f64`); colours are sRGB bytes, as egui paints in gamma space.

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

/// One subsegment vertex as uploaded: position relative to the origin, sRGB colour.
#[repr(C)]
#[derive(Clone, Copy)]
struct GpuVertex {
    x: f32,
    y: f32,
    rgba: [u8; 4],
}

const STRIDE: i32 = std::mem::size_of::<GpuVertex>() as i32;

/// Texels per row of the slot and position textures.
const ROW: usize = 1024;

/// More runs of dirty rows, or more dirty rows, than these are uploaded as the whole texture.
const MAX_RUNS: usize = 8;
const MAX_DIRTY_ROWS: usize = 16;

/// Flag bits of a slot: edge `k` drawn (the slot owns it and it is no subsegment), and alive.
const EDGE_BIT: u32 = 1;
const ALIVE: u32 = 128;

/// One texture mirrored on the CPU: `data` holds `rows × ROW` texels of `T`, `dirty` the rows
/// to upload at the next paint, `realloc` that the texture must be made again (grown); texels
/// from `used` on are zero.
struct Mirror<T> {
    data: Vec<T>,
    dirty: Vec<bool>,
    realloc: bool,
    used: usize,
}

impl<T: Copy + PartialEq> Mirror<T> {
    fn new() -> Self {
        Mirror {
            data: Vec::new(),
            dirty: Vec::new(),
            realloc: true,
            used: 0,
        }
    }

    /// Room for `n` texels (whole rows, growing by a quarter: doubling left up to half of a
    /// 1e6-triangle mesh's 46 MB of mirrors unused), zero-filled; a growth remakes the texture.
    fn reserve(&mut self, n: usize, zero: T) {
        let rows = n.div_ceil(ROW).max(1);
        if rows > self.dirty.len() {
            let rows = rows.max(self.dirty.len() + self.dirty.len() / 4);
            self.data.reserve_exact(rows * ROW - self.data.len());
            self.data.resize(rows * ROW, zero);
            self.dirty = vec![false; rows];
            self.realloc = true;
        }
    }

    /// Sets texel `i`, marking its row when it changes.
    #[inline]
    fn set(&mut self, i: usize, v: T) {
        if self.data[i] != v {
            self.data[i] = v;
            self.dirty[i / ROW] = true;
        }
    }

    /// Zeroes texels from `n` on (slots or vertices no longer in the mesh): those up to the
    /// last `used`, the rest are zero already.
    fn clear_from(&mut self, n: usize, zero: T) {
        for i in n..self.used.min(self.data.len()) {
            self.set(i, zero);
        }
        self.used = n;
    }
}

/// What the callback uploads and draws.
struct Shared {
    tris: Mirror<[u32; 4]>,
    colors: Mirror<[u8; 4]>,
    pos: Mirror<[f32; 2]>,
    /// The number of slots to draw.
    slots: usize,
    /// The document version and shading the colours were computed for.
    colored: Option<(u64, Shading)>,
    subsegments: Option<Vec<GpuVertex>>,
    gl: Option<GlObjects>,
    /// The GL objects could not be made (shader error, texture too large); the canvas falls
    /// back to the CPU.
    failed: Option<String>,
}

impl Default for Shared {
    fn default() -> Self {
        Shared {
            tris: Mirror::new(),
            colors: Mirror::new(),
            pos: Mirror::new(),
            slots: 0,
            colored: None,
            subsegments: None,
            gl: None,
            failed: None,
        }
    }
}

struct GlObjects {
    /// Fills and edges from the textures.
    slots: glow::Program,
    /// The subsegments' vertex buffer.
    lines: glow::Program,
    /// The textures of slots, colours, positions.
    textures: [glow::Texture; 3],
    empty_vao: glow::VertexArray,
    /// (vertex array, buffer, vertex count) of the subsegments.
    subsegments: (glow::VertexArray, glow::Buffer, i32),
    max_size: i32,
}

/// The mesh of one canvas on the GPU, and what it was built from.
#[derive(Default)]
pub struct GpuMesh {
    shared: Arc<Mutex<Shared>>,
    key: Option<(u64, u64, Shading)>,
    origin: [f64; 2],
    /// The domain's area, for the mean edge length.
    area: f64,
    /// Mean edge length (world units), for the decision to draw the edges at this zoom.
    mean_edge: f64,
    built: Option<web_time::Instant>,
    build_secs: f64,
}

impl GpuMesh {
    /// When the drawn data was last built (it changes with each update).
    pub fn built_at(&self) -> Option<web_time::Instant> {
        self.built
    }

    /// Did making the GL objects fail (the canvas then draws on the CPU)?
    pub fn failed(&self) -> Option<String> {
        self.shared.lock().ok().and_then(|s| s.failed.clone())
    }

    /// The paint callback drawing `r`'s mesh in `rect` for this view. The textures follow the
    /// document, the step and the shading (during a run to the end at most every `max_age`
    /// seconds or nine times the update's time, as [`MeshCache::shape`]).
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
            let fresh = self.key.is_none_or(|k| k.0 != version);
            if fresh {
                let (origin, area) = extent(r);
                self.origin = origin;
                self.area = area;
            }
            if let Ok(mut s) = self.shared.lock() {
                update(&mut s, r, (version, shading), lfs, self.origin);
            }
            let n = r.mesh().num_triangles();
            self.mean_edge = (self.area / n.max(1) as f64).sqrt() * 1.5;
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
        super::gl::callback(rect, move |_info, painter| {
            let gl = painter.gl();
            let Ok(mut s) = shared.lock() else { return };
            if s.gl.is_none() && s.failed.is_none() {
                match unsafe { make_objects(gl) } {
                    Ok(o) => s.gl = Some(o),
                    Err(e) => s.failed = Some(e),
                }
            }
            if s.failed.is_some() {
                return;
            }
            let view = View2 {
                shift,
                scale,
                blend,
                draw_edges,
                px,
            };
            // SAFETY: a current GL context inside egui_glow's paint callback.
            unsafe {
                if let Err(e) = upload_all(gl, &mut s) {
                    s.failed = Some(e);
                    return;
                }
                draw(gl, &s, view);
            }
        })
    }
}

/// The view of one paint, as uniforms.
#[derive(Clone, Copy)]
struct View2 {
    shift: [f32; 2],
    scale: [f32; 2],
    blend: f32,
    draw_edges: bool,
    px: [f32; 2],
}

/// The centre of the mesh's bounding box and its area.
fn extent(r: &Refiner) -> ([f64; 2], f64) {
    let m = r.mesh();
    let (mut lo, mut hi) = ([f64::MAX; 2], [f64::MIN; 2]);
    let mut area = 0.0;
    for t in m.triangles() {
        let ps = m.tri_points(t);
        area += refinery_engine::geometry::signed_area(ps[0], ps[1], ps[2]).abs();
        for p in ps {
            lo = [lo[0].min(p.x), lo[1].min(p.y)];
            hi = [hi[0].max(p.x), hi[1].max(p.y)];
        }
    }
    if lo[0] > hi[0] {
        return ([0.0; 2], 0.0);
    }
    ([(lo[0] + hi[0]) / 2.0, (lo[1] + hi[1]) / 2.0], area)
}

/// Brings the mirrors to `r`'s mesh: every slot and vertex is compared with what was drawn and
/// only the rows that differ are marked; the subsegments are rebuilt.
fn update(
    s: &mut Shared,
    r: &Refiner,
    (version, shading): (u64, Shading),
    lfs: Option<&LocalFeatureSize>,
    origin: [f64; 2],
) {
    let m = r.mesh();
    let slots = m.num_slots();
    let nv = m.num_vertices();
    s.tris.reserve(slots, [0; 4]);
    s.colors.reserve(slots, [0; 4]);
    s.pos.reserve(nv, [0.0; 2]);
    let color = triangle_colors(r, shading, lfs, colors::FILL);
    // Colours that depend on the mesh as a whole (the lfs scales), or of another document or
    // shading, are computed for every slot; the others only where the slot's triangle
    // changed (a vertex keeps its position within a document: replay is deterministic).
    let global = matches!(shading, Shading::Lfs | Shading::Density | Shading::Size)
        || s.colored != Some((version, shading))
        || s.colors.realloc;
    s.colored = Some((version, shading));
    let mut subsegments = Vec::new();
    let rel = |p: Point| [(p.x - origin[0]) as f32, (p.y - origin[1]) as f32];
    for i in 0..nv {
        let v = refinery_engine::VertexId::from_index(i);
        s.pos.set(i, m.point(v).map_or([0.0; 2], rel));
    }
    s.pos.clear_from(nv, [0.0; 2]);
    for i in 0..slots {
        let t = TriId::from_index(i);
        if !m.is_alive(t) {
            s.tris.set(i, [0; 4]);
            s.colors.set(i, [0; 4]);
            continue;
        }
        let v = m.triangle(t);
        let mut flags = ALIVE;
        for (k, e) in Mesh::half_edges(t).into_iter().enumerate() {
            if m.twin(e).is_some_and(|tw| tw < e) {
                continue; // each edge once
            }
            if m.is_subsegment(e) {
                let (a, b) = (rel(m.pt(m.org(e))), rel(m.pt(m.dest(e))));
                let c = colors::SUBSEGMENT.to_array();
                subsegments.extend([a, b].map(|[x, y]| GpuVertex { x, y, rgba: c }));
            } else {
                flags |= EDGE_BIT << k;
            }
        }
        let entry = [v[0].into(), v[1].into(), v[2].into(), flags];
        let changed = s.tris.data[i] != entry;
        s.tris.set(i, entry);
        if changed || global {
            s.colors.set(i, color(t).to_array());
        }
    }
    s.tris.clear_from(slots, [0; 4]);
    s.colors.clear_from(slots, [0; 4]);
    s.slots = slots;
    s.subsegments = Some(subsegments);
}

const SLOT_VERTEX: &str = r#"
precision highp float;
precision highp int;
precision highp usampler2D;
uniform highp usampler2D u_tris;
uniform highp sampler2D u_colors;
uniform highp sampler2D u_pos;
uniform vec2 u_shift;
uniform vec2 u_scale;
uniform vec4 u_tint;
uniform float u_blend;
uniform int u_edges;
out vec4 v_color;
ivec2 texel(int i, int w) { return ivec2(i % w, i / w); }
void main() {
    int per = u_edges == 1 ? 6 : 3;
    int slot = gl_VertexID / per;
    int j = gl_VertexID - slot * per;
    int w = textureSize(u_tris, 0).x;
    uvec4 t = texelFetch(u_tris, texel(slot, w), 0);
    int corner;
    bool show;
    if (u_edges == 1) {
        int k = j / 2;
        corner = (k + j - 2 * k) % 3;
        show = (t.w & (1u << uint(k))) != 0u;
    } else {
        corner = j;
        show = (t.w & 128u) != 0u;
    }
    if (!show) {
        gl_Position = vec4(2.0, 2.0, 2.0, 1.0);
        v_color = vec4(0.0);
        return;
    }
    uint v = corner == 0 ? t.x : (corner == 1 ? t.y : t.z);
    int pw = textureSize(u_pos, 0).x;
    vec2 p = texelFetch(u_pos, texel(int(v), pw), 0).xy;
    gl_Position = vec4(p * u_scale + u_shift, 0.0, 1.0);
    vec4 c = u_edges == 1 ? u_tint : texelFetch(u_colors, texel(slot, w), 0);
    v_color = mix(c, u_tint, u_blend);
}
"#;

const LINE_VERTEX: &str = r#"
in vec2 a_pos;
in vec4 a_color;
uniform vec2 u_shift;
uniform vec2 u_scale;
uniform vec2 u_nudge;
out vec4 v_color;
void main() {
    gl_Position = vec4(a_pos * u_scale + u_shift + u_nudge, 0.0, 1.0);
    v_color = a_color;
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

/// Compiles the programs, makes the textures and the subsegments' vertex array.
unsafe fn make_objects(gl: &glow::Context) -> Result<GlObjects, String> {
    let version = egui_glow::ShaderVersion::get(gl);
    if !version.is_new_shader_interface() {
        return Err(format!("{version:?} has no in/out shader interface"));
    }
    let slots = super::gl::program(gl, &version, SLOT_VERTEX, FRAGMENT)?;
    let lines = super::gl::program(gl, &version, LINE_VERTEX, FRAGMENT)?;
    let textures = [
        super::gl::texture(gl)?,
        super::gl::texture(gl)?,
        super::gl::texture(gl)?,
    ];
    let empty_vao = gl.create_vertex_array()?;
    let vao = gl.create_vertex_array()?;
    let buf = gl.create_buffer()?;
    gl.bind_vertex_array(Some(vao));
    gl.bind_buffer(glow::ARRAY_BUFFER, Some(buf));
    gl.enable_vertex_attrib_array(0);
    gl.vertex_attrib_pointer_f32(0, 2, glow::FLOAT, false, STRIDE, 0);
    gl.enable_vertex_attrib_array(1);
    gl.vertex_attrib_pointer_f32(1, 4, glow::UNSIGNED_BYTE, true, STRIDE, 8);
    gl.bind_vertex_array(None);
    gl.bind_buffer(glow::ARRAY_BUFFER, None);
    Ok(GlObjects {
        slots,
        lines,
        textures,
        empty_vao,
        subsegments: (vao, buf, 0),
        max_size: gl.get_parameter_i32(glow::MAX_TEXTURE_SIZE),
    })
}

/// Plain data viewed as bytes.
fn bytes<T: Copy>(data: &[T]) -> &[u8] {
    // SAFETY: only used with [u32; 4], [u8; 4], [f32; 2] and GpuVertex (repr(C): two f32 and
    // four u8), plain data without padding.
    unsafe { std::slice::from_raw_parts(data.as_ptr().cast::<u8>(), std::mem::size_of_val(data)) }
}

/// Uploads one mirror: after a growth a new texture with the rows in use, else the dirty
/// rows (in one span when there are many).
unsafe fn upload<T: Copy>(
    gl: &glow::Context,
    texture: glow::Texture,
    m: &mut Mirror<T>,
    (internal, format, ty): (u32, u32, u32),
    max_size: i32,
) -> Result<(), String> {
    let rows = m.dirty.len();
    if rows as i32 > max_size {
        return Err(format!(
            "the mesh needs {rows} texture rows, more than this GPU's {max_size}"
        ));
    }
    gl.bind_texture(glow::TEXTURE_2D, Some(texture));
    let sub = |y0: usize, y1: usize, data: &[T]| {
        gl.tex_sub_image_2d(
            glow::TEXTURE_2D,
            0,
            0,
            y0 as i32,
            ROW as i32,
            (y1 - y0) as i32,
            format,
            ty,
            glow::PixelUnpackData::Slice(Some(bytes(&data[y0 * ROW..y1 * ROW]))),
        )
    };
    if m.realloc {
        // A grown texture: made zero-filled (as the rows from `used` on are); only the rows in
        // use go up (at 1e6 triangles in software WebGL the whole one blocked for ~0.6 s).
        gl.tex_image_2d(
            glow::TEXTURE_2D,
            0,
            internal as i32,
            ROW as i32,
            rows as i32,
            0,
            format,
            ty,
            glow::PixelUnpackData::Slice(None),
        );
        let used_rows = m.used.div_ceil(ROW).min(rows);
        if used_rows > 0 {
            sub(0, used_rows, &m.data);
        }
        m.realloc = false;
        m.dirty.iter_mut().for_each(|d| *d = false);
        return Ok(());
    }
    // Many dirty rows (after a long run or a far seek) go up as one span in one call;
    // separate calls are for the few runs of rows a step changes.
    let runs = (0..rows)
        .filter(|&y| m.dirty[y] && (y == 0 || !m.dirty[y - 1]))
        .count();
    let dirty = m.dirty.iter().filter(|&&d| d).count();
    if runs > MAX_RUNS || dirty > MAX_DIRTY_ROWS {
        let first = m.dirty.iter().position(|&d| d).unwrap_or(0);
        let last = m.dirty.iter().rposition(|&d| d).map_or(0, |l| l + 1);
        sub(first, last, &m.data);
        m.dirty.iter_mut().for_each(|d| *d = false);
        return Ok(());
    }
    let mut y = 0;
    while y < rows {
        if !m.dirty[y] {
            y += 1;
            continue;
        }
        let mut end = y;
        while end < rows && m.dirty[end] {
            m.dirty[end] = false;
            end += 1;
        }
        sub(y, end, &m.data);
        y = end;
    }
    Ok(())
}

/// Uploads what changed since the last paint.
unsafe fn upload_all(gl: &glow::Context, s: &mut Shared) -> Result<(), String> {
    let Some(o) = s.gl.as_mut() else {
        return Ok(());
    };
    let (tex, max) = (o.textures, o.max_size);
    gl.pixel_store_i32(glow::UNPACK_ALIGNMENT, 4);
    upload(
        gl,
        tex[0],
        &mut s.tris,
        (glow::RGBA32UI, glow::RGBA_INTEGER, glow::UNSIGNED_INT),
        max,
    )?;
    upload(
        gl,
        tex[1],
        &mut s.colors,
        (glow::RGBA8, glow::RGBA, glow::UNSIGNED_BYTE),
        max,
    )?;
    upload(
        gl,
        tex[2],
        &mut s.pos,
        (glow::RG32F, glow::RG, glow::FLOAT),
        max,
    )?;
    gl.bind_texture(glow::TEXTURE_2D, None);
    if let Some(v) = s.subsegments.take() {
        let o = s.gl.as_mut().expect("made above");
        gl.bind_buffer(glow::ARRAY_BUFFER, Some(o.subsegments.1));
        gl.buffer_data_u8_slice(glow::ARRAY_BUFFER, bytes(&v), glow::STATIC_DRAW);
        gl.bind_buffer(glow::ARRAY_BUFFER, None);
        o.subsegments.2 = v.len() as i32;
    }
    Ok(())
}

unsafe fn draw(gl: &glow::Context, s: &Shared, v: View2) {
    let Some(o) = s.gl.as_ref() else { return };
    gl.disable(glow::CULL_FACE);
    gl.enable(glow::BLEND);
    gl.blend_func(glow::ONE, glow::ONE_MINUS_SRC_ALPHA);
    let e = colors::EDGE.to_normalized_gamma_f32();
    if s.slots > 0 {
        gl.use_program(Some(o.slots));
        // Uniform locations are looked up each frame (WebGL's are not Send; DESIGN-NOTES).
        let loc = |name: &str| gl.get_uniform_location(o.slots, name);
        for (k, name) in ["u_tris", "u_colors", "u_pos"].into_iter().enumerate() {
            gl.active_texture(glow::TEXTURE0 + k as u32);
            gl.bind_texture(glow::TEXTURE_2D, Some(o.textures[k]));
            gl.uniform_1_i32(loc(name).as_ref(), k as i32);
        }
        gl.uniform_2_f32(loc("u_shift").as_ref(), v.shift[0], v.shift[1]);
        gl.uniform_2_f32(loc("u_scale").as_ref(), v.scale[0], v.scale[1]);
        gl.uniform_4_f32(loc("u_tint").as_ref(), e[0], e[1], e[2], e[3]);
        gl.bind_vertex_array(Some(o.empty_vao));
        let (blend, edges) = (loc("u_blend"), loc("u_edges"));
        gl.uniform_1_f32(blend.as_ref(), v.blend);
        gl.uniform_1_i32(edges.as_ref(), 0);
        gl.draw_arrays(glow::TRIANGLES, 0, 3 * s.slots as i32);
        if v.draw_edges {
            gl.uniform_1_f32(blend.as_ref(), 0.0);
            gl.uniform_1_i32(edges.as_ref(), 1);
            gl.draw_arrays(glow::LINES, 0, 6 * s.slots as i32);
        }
        for k in (0..3).rev() {
            gl.active_texture(glow::TEXTURE0 + k);
            gl.bind_texture(glow::TEXTURE_2D, None);
        }
    }
    let (vao, _, count) = o.subsegments;
    if count > 0 {
        gl.use_program(Some(o.lines));
        let loc = |name: &str| gl.get_uniform_location(o.lines, name);
        gl.uniform_2_f32(loc("u_shift").as_ref(), v.shift[0], v.shift[1]);
        gl.uniform_2_f32(loc("u_scale").as_ref(), v.scale[0], v.scale[1]);
        let nudge = loc("u_nudge");
        gl.bind_vertex_array(Some(vao));
        for n in [[0.0, 0.0], [v.px[0], 0.0], [0.0, v.px[1]]] {
            gl.uniform_2_f32(nudge.as_ref(), n[0], n[1]);
            gl.draw_arrays(glow::LINES, 0, count);
        }
    }
    gl.bind_vertex_array(None);
}
