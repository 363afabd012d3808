//! What the window's size decides (issue #13): the layout, the drawers of the compact layout,
//! the touch target. Shared by the app (which arranges itself) and the state export (which
//! reports the arrangement), so neither depends on the other for it.

/// Narrower than this (CSS points): the compact layout.
pub const COMPACT_BELOW_WIDTH: f32 = 840.0;
/// Lower than this (CSS points; a phone held sideways): the compact layout.
pub const COMPACT_BELOW_HEIGHT: f32 = 500.0;
/// The smallest button on a touch screen (CSS points).
pub const TOUCH_TARGET: f32 = 40.0;

/// How the window is arranged.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Layout {
    #[default]
    Wide,
    Compact,
}

impl Layout {
    /// The layout for a window (or widget) of `size` CSS points.
    pub fn for_size(size: egui::Vec2) -> Layout {
        if size.x < COMPACT_BELOW_WIDTH || size.y < COMPACT_BELOW_HEIGHT {
            Layout::Compact
        } else {
            Layout::Wide
        }
    }
}

/// A panel shown over the canvas in the compact layout.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Drawer {
    Params,
    Side,
}
