//! GL helpers of the app's two paint callbacks ([`super::gpu`], [`super::still`]): the
//! callback shape, a program of two shader sources, a texture read texel by texel.

// glow's GL calls are `unsafe fn`s, sound with a current context, which egui_glow guarantees
// inside a paint callback (where these are called).
#![allow(unsafe_code)]

use eframe::egui_glow;
use eframe::glow::{self, HasContext};
use std::sync::Arc;

/// A shape that runs `f` when egui_glow paints it, with the viewport set to `rect`.
pub(super) fn callback(
    rect: egui::Rect,
    f: impl Fn(egui::PaintCallbackInfo, &egui_glow::Painter) + Send + Sync + 'static,
) -> egui::Shape {
    egui::Shape::Callback(egui::PaintCallback {
        rect,
        callback: Arc::new(egui_glow::CallbackFn::new(f)),
    })
}

/// Compiles and links a program of the two sources (attributes `a_pos` at 0, `a_color` at 1).
pub(super) unsafe fn program(
    gl: &glow::Context,
    version: &egui_glow::ShaderVersion,
    vertex: &str,
    fragment: &str,
) -> Result<glow::Program, String> {
    let program = gl.create_program()?;
    let mut shaders = Vec::new();
    for (kind, src) in [
        (glow::VERTEX_SHADER, vertex),
        (glow::FRAGMENT_SHADER, fragment),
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
    Ok(program)
}

/// A texture read texel by texel: nearest filtering, clamped.
pub(super) unsafe fn texture(gl: &glow::Context) -> Result<glow::Texture, String> {
    let t = gl.create_texture()?;
    gl.bind_texture(glow::TEXTURE_2D, Some(t));
    for (p, v) in [
        (glow::TEXTURE_MIN_FILTER, glow::NEAREST),
        (glow::TEXTURE_MAG_FILTER, glow::NEAREST),
        (glow::TEXTURE_WRAP_S, glow::CLAMP_TO_EDGE),
        (glow::TEXTURE_WRAP_T, glow::CLAMP_TO_EDGE),
    ] {
        gl.tex_parameter_i32(glow::TEXTURE_2D, p, v as i32);
    }
    gl.bind_texture(glow::TEXTURE_2D, None);
    Ok(t)
}
