//! The panels held still while the view moves (#18): during a pan or a zoom of the canvas
//! nothing in the toolbar, the parameters, the side panel or the status line changes, yet
//! egui (immediate mode) lays them out, tessellates them and uploads their vertices on every
//! frame — about 300 KB and most of a pan frame's CPU time (`bench/pan-profile.mjs`). So the
//! first frame of a gesture is drawn as usual and then copied from the framebuffer into a
//! texture (`copyTexImage2D`, by a paint callback on the topmost layer, after everything else
//! is painted); the frames after it, while the gesture lasts and nothing the panels show has
//! changed, draw that picture everywhere but the canvas (one full-screen triangle, the canvas
//! rectangle discarded) and lay out the canvas alone, in the rectangle it had.
//!
//! What "nothing has changed" means is the caller's key ([`crate::app`]'s `still_key`); the
//! picture is released on the first frame that is not part of a gesture (a draw already queued
//! still draws it) and its texture shrunk to a pixel. The program and the texture are made,
//! and one copy checked for a GL error, on the app's first frames: both wait for the GPU,
//! which in the middle of a gesture may have frames of a large mesh queued; a copy larger than
//! `MAX_TEXTURE_SIZE` is not tried (nothing is held). The copy is exact
//! (RGBA bytes to RGBA bytes, blending off), so a held frame is the same picture, pixel for
//! pixel, as the panels drawn anew (tests/e2e/still.test.mjs). If the GL context cannot do
//! it (no in/out shader interface, a GL error), nothing is held and every frame is drawn in
//! full.

// glow's GL calls are `unsafe fn`s, sound with a current context, which egui_glow guarantees
// inside a paint callback.
#![allow(unsafe_code)]

use eframe::egui_glow;
use eframe::glow::{self, HasContext};
use egui::{Rect, Shape};
use std::sync::{Arc, Mutex};

struct Gl {
    program: glow::Program,
    vao: glow::VertexArray,
    texture: glow::Texture,
    hole: Option<glow::UniformLocation>,
    max_size: u32,
}

#[derive(Default)]
struct Shared {
    gl: Option<Gl>,
    failed: Option<String>,
    /// The key of the picture in the texture, and its size in pixels.
    picture: Option<u64>,
    size: [u32; 2],
    /// Frames may be held with the picture (cleared by `release`; a draw already queued
    /// still draws the picture it was queued for).
    held: bool,
}

/// The held picture of the panels, shared with the paint callbacks.
#[derive(Default)]
pub struct PanelStill {
    shared: Arc<Mutex<Shared>>,
}

impl PanelStill {
    /// Is the picture of the frame with `key` held? (Drawn only if the framebuffer still
    /// has its size.)
    pub fn holds(&self, key: u64) -> bool {
        self.shared
            .lock()
            .is_ok_and(|s| s.failed.is_none() && s.held && s.picture == Some(key))
    }

    /// No more frames are held with the picture (the next gesture copies a new one).
    pub fn release(&self) {
        if let Ok(mut s) = self.shared.lock() {
            s.held = false;
        }
    }

    /// Is a picture kept in the texture (to be shrunk with [`Self::forget`])?
    pub fn keeps_picture(&self) -> bool {
        self.shared
            .lock()
            .is_ok_and(|s| !s.held && s.picture.is_some())
    }

    /// Are the GL objects still to be made (by a [`Self::prepare`] callback)?
    pub fn unprepared(&self) -> bool {
        self.shared
            .lock()
            .is_ok_and(|s| s.gl.is_none() && s.failed.is_none())
    }

    /// A paint callback that shrinks the texture of a released picture to one pixel (a
    /// picture of the whole framebuffer is 4–36 MB of GPU memory).
    pub fn forget(&self, screen: Rect) -> Shape {
        let shared = self.shared.clone();
        super::gl::callback(screen, move |_info, painter| {
            let gl = painter.gl();
            let Ok(mut s) = shared.lock() else { return };
            if s.held {
                return; // a new picture was taken meanwhile
            }
            s.picture = None;
            let Some(o) = s.gl.as_ref() else { return };
            // SAFETY: a current GL context inside egui_glow's paint callback.
            unsafe {
                gl.bind_texture(glow::TEXTURE_2D, Some(o.texture));
                gl.copy_tex_image_2d(glow::TEXTURE_2D, 0, glow::RGBA, 0, 0, 1, 1, 0);
                gl.bind_texture(glow::TEXTURE_2D, None);
            }
        })
    }

    /// Why the GL context cannot hold a picture, if it cannot.
    pub fn failed(&self) -> Option<String> {
        self.shared.lock().ok().and_then(|s| s.failed.clone())
    }

    /// A paint callback, to be painted after everything else (on the topmost layer), that
    /// copies the frame into the texture as the picture of `key`.
    pub fn capture(&self, screen: Rect, key: u64) -> Shape {
        let shared = self.shared.clone();
        super::gl::callback(screen, move |info, painter| {
            let gl = painter.gl();
            let Ok(mut s) = shared.lock() else { return };
            s.held = false;
            s.picture = None;
            // Made (and the copy tried) by `prepare` at the start: no call here waits for
            // the GPU (a shader's compile status or a GL error would wait for every frame
            // still queued, seconds of software rasterization at 1e6 triangles).
            let Some(o) = s.gl.as_ref().filter(|_| s.failed.is_none()) else {
                return;
            };
            let [w, h] = info.screen_size_px;
            if w == 0 || h == 0 || w > o.max_size || h > o.max_size {
                return; // nothing held: a copy this large would fail
            }
            // SAFETY: a current GL context inside egui_glow's paint callback.
            unsafe {
                gl.bind_texture(glow::TEXTURE_2D, Some(o.texture));
                gl.copy_tex_image_2d(glow::TEXTURE_2D, 0, glow::RGBA, 0, 0, w as i32, h as i32, 0);
                gl.bind_texture(glow::TEXTURE_2D, None);
            }
            s.picture = Some(key);
            s.held = true;
            s.size = [w, h];
        })
    }

    /// A paint callback that makes the GL objects and tries one copy from the framebuffer,
    /// checking for a GL error: to be painted on the first frames, while the GPU is idle
    /// (both wait for it), until [`Self::unprepared`] is false.
    pub fn prepare(&self, screen: Rect) -> Shape {
        let shared = self.shared.clone();
        super::gl::callback(screen, move |_info, painter| {
            let gl = painter.gl();
            let Ok(mut s) = shared.lock() else { return };
            if s.gl.is_some() {
                return; // prepared already
            }
            let Some(o) = objects(gl, &mut s) else { return };
            let texture = o.texture;
            // SAFETY: a current GL context inside egui_glow's paint callback.
            let err = unsafe {
                // Errors of earlier calls are not this copy's.
                for _ in 0..8 {
                    if gl.get_error() == glow::NO_ERROR {
                        break;
                    }
                }
                gl.bind_texture(glow::TEXTURE_2D, Some(texture));
                gl.copy_tex_image_2d(glow::TEXTURE_2D, 0, glow::RGBA, 0, 0, 1, 1, 0);
                let err = gl.get_error();
                gl.bind_texture(glow::TEXTURE_2D, None);
                err
            };
            if err != glow::NO_ERROR {
                s.failed = Some(format!("copyTexImage2D: GL error {err:#x}"));
            }
        })
    }

    /// A paint callback drawing the held picture over `screen` except `hole` (the canvas,
    /// in points), to be painted before the canvas.
    pub fn draw(&self, screen: Rect, hole: Rect, key: u64) -> Shape {
        let shared = self.shared.clone();
        super::gl::callback(screen, move |info, painter| {
            let gl = painter.gl();
            let Ok(mut s) = shared.lock() else { return };
            if s.picture != Some(key) || s.size != info.screen_size_px {
                return;
            }
            let Some(o) = objects(gl, &mut s) else { return };
            let ppp = info.pixels_per_point;
            let h = info.screen_size_px[1] as f32;
            // The hole in window pixels, y from the bottom as gl_FragCoord counts, rounded as
            // egui_glow rounds the canvas's clip rectangle for its scissor: the pixels whose
            // centres are inside are exactly those the canvas paints.
            let hole_px = [
                (hole.min.x * ppp).round(),
                h - (hole.max.y * ppp).round(),
                (hole.max.x * ppp).round(),
                h - (hole.min.y * ppp).round(),
            ];
            // SAFETY: a current GL context inside egui_glow's paint callback; egui_glow
            // restores its own state (blending, scissor, program) after the callback.
            unsafe {
                gl.disable(glow::BLEND);
                gl.disable(glow::SCISSOR_TEST);
                gl.use_program(Some(o.program));
                gl.uniform_4_f32(
                    o.hole.as_ref(),
                    hole_px[0],
                    hole_px[1],
                    hole_px[2],
                    hole_px[3],
                );
                gl.active_texture(glow::TEXTURE0);
                gl.bind_texture(glow::TEXTURE_2D, Some(o.texture));
                gl.bind_vertex_array(Some(o.vao));
                gl.draw_arrays(glow::TRIANGLES, 0, 3);
                gl.bind_vertex_array(None);
                gl.bind_texture(glow::TEXTURE_2D, None);
            }
        })
    }
}

/// One triangle over the whole viewport, from `gl_VertexID` alone.
const VERTEX: &str = r#"
void main() {
    vec2 p = vec2(float((gl_VertexID & 1) * 4 - 1), float((gl_VertexID & 2) * 2 - 1));
    gl_Position = vec4(p, 0.0, 1.0);
}
"#;

/// The picture's texel at the fragment, except inside the hole.
const FRAGMENT: &str = r#"
precision highp float;
uniform sampler2D u_picture;
uniform vec4 u_hole;
out vec4 out_color;
void main() {
    vec2 p = gl_FragCoord.xy;
    if (p.x > u_hole.x && p.x < u_hole.z && p.y > u_hole.y && p.y < u_hole.w) {
        discard;
    }
    out_color = texelFetch(u_picture, ivec2(p), 0);
}
"#;

/// The GL objects, made on first use (`None`, with `failed` set, if they cannot be).
fn objects<'a>(gl: &glow::Context, s: &'a mut Shared) -> Option<&'a Gl> {
    if s.failed.is_some() {
        return None;
    }
    if s.gl.is_none() {
        // SAFETY: a current GL context inside egui_glow's paint callback.
        match unsafe { make(gl) } {
            Ok(o) => s.gl = Some(o),
            Err(e) => {
                s.failed = Some(e);
                return None;
            }
        }
    }
    s.gl.as_ref()
}

unsafe fn make(gl: &glow::Context) -> Result<Gl, String> {
    let version = egui_glow::ShaderVersion::get(gl);
    if !version.is_new_shader_interface() {
        return Err(format!("{version:?} has no in/out shader interface"));
    }
    let program = super::gl::program(gl, &version, VERTEX, FRAGMENT)?;
    let hole = gl.get_uniform_location(program, "u_hole");
    let texture = super::gl::texture(gl)?;
    let vao = gl.create_vertex_array()?;
    Ok(Gl {
        program,
        vao,
        texture,
        hole,
        max_size: gl.get_parameter_i32(glow::MAX_TEXTURE_SIZE).max(0) as u32,
    })
}

/// A frame as the framebuffer held it: RGBA, bottom row first (as `readPixels` reads).
#[derive(Clone, Debug, Default)]
pub struct Picture {
    pub width: u32,
    pub height: u32,
    pub rgba: Vec<u8>,
}

/// A paint callback, to be painted after everything else (on the topmost layer), that reads
/// the whole frame back (`readPixels`, RGBA bytes, bottom row first) and hands it to `done`:
/// the picture a widget shows while it is parked off screen (#31). Asked for once, by the
/// page, just before it parks the widget; the wait for the GPU is then the last thing the
/// context does.
pub fn frame_picture(screen: Rect, done: impl Fn(Picture) + Send + Sync + 'static) -> Shape {
    super::gl::callback(screen, move |info, painter| {
        let gl = painter.gl();
        let [w, h] = info.screen_size_px;
        if w == 0 || h == 0 {
            return;
        }
        let mut rgba = vec![0u8; w as usize * h as usize * 4];
        // SAFETY: a current GL context inside egui_glow's paint callback (its framebuffer is
        // the one read); the buffer holds w × h RGBA pixels at the default pack alignment.
        unsafe {
            gl.read_pixels(
                0,
                0,
                w as i32,
                h as i32,
                glow::RGBA,
                glow::UNSIGNED_BYTE,
                glow::PixelPackData::Slice(Some(&mut rgba)),
            );
        }
        done(Picture {
            width: w,
            height: h,
            rgba,
        });
    })
}
