//! Opening a file: Triangle's `.poly` and `.node`, and drawings (SVG, DXF, GeoJSON) through
//! `refinery-formats`, whose holes are decided by the drawing's own rule and shown as hole
//! points the user can move or delete.

use super::*;

impl RefineryApp {
    /// Imports a `.poly`, `.node`, `.svg`, `.dxf` or `.geojson` text (a name without one of
    /// these extensions is read by its first characters); errors name the line or the
    /// element and leave the drawing as it was.
    pub fn import(&mut self, name: &str, text: &str) {
        if let Some(e) = text.strip_prefix('\u{0}') {
            self.message = Some(format!("{name}: could not be read: {e}"));
            return;
        }
        let lower = name.to_ascii_lowercase();
        let drawing = if lower.ends_with(".poly") || lower.ends_with(".node") {
            None
        } else {
            refinery_formats::Format::of_name(&lower)
                .or_else(|| refinery_formats::Format::sniff(text))
        };
        if let Some(format) = drawing {
            let opts = refinery_formats::ImportOptions::default();
            match refinery_formats::import(text, format, &opts) {
                Ok(imp) => {
                    let (nv, nh) = (imp.pslg.vertices.len(), imp.pslg.holes.len());
                    let params = refinery_engine::Params {
                        max_area: None,
                        ..self.doc.params.clone()
                    };
                    let units = imp.units.map(|u| format!(", in {u}")).unwrap_or_default();
                    let notes = if imp.notes.is_empty() {
                        String::new()
                    } else {
                        format!(" {}.", imp.notes.join("; "))
                    };
                    self.open_document(
                        Document {
                            pslg: imp.pslg,
                            params,
                        },
                        format!(
                            "Imported {name}: {nv} vertices, {nh} holes found by its fill rule{units} (no area bound).{notes}"
                        ),
                    );
                }
                Err(e) => self.message = Some(format!("{name}: {e} (the drawing is unchanged)")),
            }
            return;
        }
        let points_only = lower.ends_with(".node");
        let parsed = if points_only {
            refinery_engine::poly::parse_node(text)
        } else {
            refinery_engine::poly::parse_poly(text, None)
        };
        match parsed {
            Ok(f) => {
                // An area bound is in the units of the drawing it was set for: an imported
                // input starts without one (a quality mesh of the size its geometry needs).
                // A .node file is points: as with Triangle, their convex hull is meshed.
                let params = refinery_engine::Params {
                    max_area: None,
                    convex_hull: self.doc.params.convex_hull
                        || (points_only && f.pslg.segments.is_empty()),
                    ..self.doc.params.clone()
                };
                self.open_document(
                    Document {
                        pslg: f.pslg,
                        params,
                    },
                    format!(
                        "Imported {name} (no area bound: set one in its units if you want one)."
                    ),
                );
            }
            Err(e) => self.message = Some(format!("{name}: {e} (the drawing is unchanged)")),
        }
    }
}
