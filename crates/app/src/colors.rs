//! Colours, shared by the drawing and the legend.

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
pub const INPUT_VERTEX: Color32 = Color32::from_rgb(20, 20, 30);
pub const SEGMENT_VERTEX: Color32 = Color32::from_rgb(200, 120, 0);
pub const FREE_VERTEX: Color32 = Color32::from_rgb(40, 120, 200);
pub const RADIUS: Color32 = Color32::from_rgba_premultiplied(60, 90, 160, 120);
pub const PARENT: Color32 = Color32::from_rgb(120, 60, 160);
pub const DRAWING: Color32 = Color32::from_rgb(200, 30, 120);
pub const GRID: Color32 = Color32::from_rgb(232, 234, 240);
pub const ERROR: Color32 = Color32::from_rgb(220, 0, 0);

/// The legend: what each colour means.
pub const LEGEND: [(&str, Color32); 11] = [
    ("bad triangle being split", BAD),
    ("insertion cavity", CAVITY),
    ("new vertex", NEW_VERTEX),
    ("rejected circumcenter (open circle)", REJECTED),
    ("encroached subsegment, its circle or lens", ENCROACHED),
    ("split declined (Terminator)", DECLINED),
    ("deleted free vertex", DELETED),
    ("input vertex", INPUT_VERTEX),
    ("segment vertex", SEGMENT_VERTEX),
    ("free vertex", FREE_VERTEX),
    ("parent -> child", PARENT),
];

/// Green (good) to red (at or below the bound): for quality shading.
pub fn quality(min_angle: f64, bound: f64) -> Color32 {
    let t = ((min_angle - bound) / (60.0 - bound).max(1e-9)).clamp(0.0, 1.0) as f32;
    let r = (235.0 * (1.0 - t) + 190.0 * t) as u8;
    let g = (120.0 * (1.0 - t) + 230.0 * t) as u8;
    let b = (110.0 * (1.0 - t) + 190.0 * t) as u8;
    if min_angle < bound {
        Color32::from_rgb(240, 90, 80)
    } else {
        Color32::from_rgb(r, g, b)
    }
}

/// A blue ramp on a log scale of the local feature size over the domain's range.
pub fn lfs(v: f64, lo: f64, hi: f64) -> Color32 {
    let t = if hi > lo && v.is_finite() && v > 0.0 {
        ((v.ln() - lo.ln()) / (hi.ln() - lo.ln())).clamp(0.0, 1.0)
    } else {
        1.0
    } as f32;
    Color32::from_rgb(
        (40.0 + 200.0 * t) as u8,
        (70.0 + 170.0 * t) as u8,
        (160.0 + 90.0 * t) as u8,
    )
}
/// The background of the log's row of the current step.
pub const CURRENT_ROW: Color32 = Color32::from_rgb(255, 240, 190);
