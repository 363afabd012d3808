//! Opening a file: Triangle's `.poly` and `.node`, and drawings (SVG, DXF, GeoJSON) through
//! `refinery-formats`, whose holes are decided by the drawing's own rule and shown as hole
//! points the user can move or delete.

use super::*;

/// A drawing as imported: its text (to import again with another tolerance), the PSLG it
/// gave, the names of its markers and attributes (for `.msh`), and whether the document is
/// still that PSLG.
pub(super) struct ImportedDrawing {
    pub name: String,
    pub text: String,
    pub pslg: refinery_engine::Pslg,
    pub names: refinery_formats::msh::Names,
    pub current: bool,
}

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
            let opts = refinery_formats::ImportOptions {
                tolerance: self.import_tolerance,
                ..Default::default()
            };
            match refinery_formats::import(text, format, &opts) {
                Ok(imp) => {
                    self.imported = Some(ImportedDrawing {
                        name: name.to_string(),
                        text: text.to_string(),
                        pslg: imp.pslg.clone(),
                        names: refinery_formats::msh::Names {
                            markers: imp.marker_names.clone(),
                            attributes: imp.region_names.clone(),
                            values: imp.region_values.clone(),
                        },
                        current: false,
                    });
                    let (nv, nh) = (imp.pslg.vertices.len(), imp.pslg.holes.len());
                    let params = refinery_engine::Params {
                        max_area: None,
                        ..self.doc.params.clone()
                    };
                    let units = imp.units.map(|u| format!(", in {u}")).unwrap_or_default();
                    let curves = if matches!(format, refinery_formats::Format::GeoJson) {
                        String::new()
                    } else {
                        format!(
                            ", curves flattened to {} of its diagonal (File menu: curve tolerance)",
                            self.import_tolerance
                        )
                    };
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
                            "Imported {name}: {nv} vertices, {nh} holes found by its fill rule{units}{curves} (no area bound).{notes}"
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
                self.imported = None;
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

    /// Sets the flattening tolerance for drawings; the drawing shown, if it was imported and
    /// is unedited, is imported again with it.
    pub(super) fn set_import_tolerance(&mut self, t: f64) -> Result<(), String> {
        if !(t.is_finite() && t > 0.0 && t < 0.5) {
            return Err(format!(
                "curve tolerance {t}: a fraction of the drawing's diagonal between 0 and 0.5"
            ));
        }
        self.import_tolerance = t;
        if let Some(i) = self.imported.as_ref().filter(|i| i.current) {
            let (name, text) = (i.name.clone(), i.text.clone());
            self.import(&name, &text);
        }
        Ok(())
    }
}
