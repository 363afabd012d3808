//! What the page's canvas cannot say by itself (web): an accessible name, keyboard focus,
//! an `aria-live` region that mirrors the status line, and whether the screen is touch.

/// Gives `canvas` a role, an accessible name and a place in the tab order, and adds a
/// visually hidden `aria-live` region after it; returns the region.
pub(crate) fn prepare(canvas: &web_sys::HtmlCanvasElement, name: &str) -> Option<web_sys::Element> {
    let _ = canvas.set_attribute("role", "application");
    let _ = canvas.set_attribute("aria-roledescription", "Delaunay refinement");
    let _ = canvas.set_attribute("aria-label", name);
    if !canvas.has_attribute("tabindex") {
        let _ = canvas.set_attribute("tabindex", "0");
    }
    let doc = web_sys::window()?.document()?;
    let live = doc.create_element("div").ok()?;
    let _ = live.set_attribute("class", "refinery-live");
    let _ = live.set_attribute("aria-live", "polite");
    let _ = live.set_attribute("role", "status");
    // Visually hidden, still read (the usual clip pattern).
    let _ = live.set_attribute(
        "style",
        "position:absolute;width:1px;height:1px;margin:-1px;padding:0;border:0;\
         overflow:hidden;clip:rect(0 0 0 0);clip-path:inset(50%);white-space:nowrap",
    );
    let parent = web_sys::Node::parent_node(canvas)?;
    let next = web_sys::Node::next_sibling(canvas);
    parent.insert_before(&live, next.as_ref()).ok()?;
    Some(live)
}

/// A touch screen: the page's primary pointer is coarse, or the device has touch points.
pub(crate) fn touch_screen() -> bool {
    let Some(w) = web_sys::window() else {
        return false;
    };
    let coarse = w
        .match_media("(pointer: coarse)")
        .ok()
        .flatten()
        .is_some_and(|m| m.matches());
    coarse || w.navigator().max_touch_points() > 0
}
