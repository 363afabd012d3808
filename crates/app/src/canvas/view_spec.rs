//! What the canvas shows besides the mesh and the current step, as lessons, the JavaScript
//! API and embeds name it: the overlays and the shading.

use super::{Overlays, Shading};

/// Overlays and shading, each when given (the grid is never named: it stays as it was).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ViewSpec {
    pub overlays: Option<Overlays>,
    pub shading: Option<Shading>,
}

/// The page's `{view: {overlays: "radii,parents", shading: "quality"}}` (a lesson step's
/// highlight, an embed's `data-overlays`/`data-shading`); an unknown name is an error that
/// lists the known ones.
pub fn parse_view(v: &serde_json::Value) -> Result<ViewSpec, String> {
    let text = |k: &str| -> Result<Option<String>, String> {
        match v.get(k) {
            None | Some(serde_json::Value::Null) => Ok(None),
            Some(serde_json::Value::String(s)) => Ok(Some(s.clone())),
            Some(serde_json::Value::Array(a)) => a
                .iter()
                .map(|x| x.as_str().map(str::to_string))
                .collect::<Option<Vec<_>>>()
                .map(|l| Some(l.join(",")))
                .ok_or_else(|| format!("view.{k}: names as strings")),
            Some(_) => Err(format!("view.{k}: a string")),
        }
    };
    if let Some(o) = v.as_object() {
        if let Some(k) = o.keys().find(|k| *k != "overlays" && *k != "shading") {
            return Err(format!("view: unknown \"{k}\" (overlays, shading)"));
        }
    } else {
        return Err("view: an object {overlays, shading}".into());
    }
    let overlays = match text("overlays")? {
        None => None,
        Some(list) => {
            let mut o = Overlays::default();
            for name in list
                .split(',')
                .map(str::trim)
                .filter(|n| !n.is_empty() && *n != "none")
            {
                match name {
                    "radii" => o.radii = true,
                    "parents" => o.parents = true,
                    "kinds" => o.kinds = true,
                    "rejected" => o.rejected = true,
                    _ => {
                        return Err(format!(
                        "view.overlays: unknown \"{name}\" (radii, parents, kinds, rejected, none)"
                    ))
                    }
                }
            }
            Some(o)
        }
    };
    let shading = match text("shading")?.as_deref() {
        None => None,
        Some("plain") => Some(Shading::Plain),
        Some("quality") => Some(Shading::Quality),
        Some("lfs") => Some(Shading::Lfs),
        Some("density") => Some(Shading::Density),
        Some("size") => Some(Shading::Size),
        Some(x) => {
            return Err(format!(
                "view.shading: unknown \"{x}\" (plain, quality, lfs, density, size)"
            ))
        }
    };
    Ok(ViewSpec { overlays, shading })
}
