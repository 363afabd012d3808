//! High-DPI screens: the canvas's backing store at the device's resolution (web).

/// Keeps the canvas's backing store at its CSS size times the device pixel ratio, and this
/// frame's screen at its CSS size in points, so the layout in CSS pixels is the same at every
/// ratio.
///
/// eframe sizes the backing store from the resize observer's `devicePixelContentBoxSize`,
/// which some browsers report in CSS pixels (headless Chromium with an emulated device scale
/// does: 1440 at a ratio of 2), and then divides by `devicePixelRatio`: egui saw a screen of
/// half the CSS size and laid the UI out at twice its size. Here the backing store is
/// corrected when it is more than 1% off, which also leaves a browser's exact device-pixel
/// size alone.
pub(crate) fn fit_backing_store(
    canvas: &web_sys::HtmlCanvasElement,
    ctx: &egui::Context,
    raw_input: &mut egui::RawInput,
) {
    let Some(window) = web_sys::window() else {
        return;
    };
    let dpr = window.device_pixel_ratio();
    let rect = canvas.get_bounding_client_rect();
    let (css_w, css_h) = (rect.width(), rect.height());
    if !(dpr > 0.0 && dpr.is_finite() && css_w >= 1.0 && css_h >= 1.0) {
        return;
    }
    let (want_w, want_h) = ((css_w * dpr).round(), (css_h * dpr).round());
    let off = |have: u32, want: f64| (have as f64 - want).abs() > 0.01 * want + 0.5;
    if !(off(canvas.width(), want_w) || off(canvas.height(), want_h)) {
        return;
    }
    canvas.set_width(want_w as u32);
    canvas.set_height(want_h as u32);
    let zoom = ctx.zoom_factor() as f64;
    raw_input.screen_rect = Some(egui::Rect::from_min_size(
        egui::Pos2::ZERO,
        egui::vec2(
            (want_w / (dpr * zoom)) as f32,
            (want_h / (dpr * zoom)) as f32,
        ),
    ));
    ctx.request_repaint();
}
