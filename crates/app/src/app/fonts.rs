//! The fonts the app embeds, and the check that they cover what it writes.

/// egui's fonts, with Hack (embedded already, for monospace) also behind the proportional
/// font: the step controls' arrows and triangles (⇤ ◀ ▶ ⇥ ▷ ‖ ▤) are in neither Ubuntu-Light
/// nor egui's icons, and eframe would draw each missing glyph with the browser's 2D canvas and
/// read its pixels back from the GPU (about 140 ms blocked in a widget's first frame).
pub(super) fn fonts() -> egui::FontDefinitions {
    let mut f = egui::FontDefinitions::default();
    if let Some(p) = f.families.get_mut(&egui::FontFamily::Proportional) {
        if !p.iter().any(|n| n == "Hack") {
            p.push("Hack".to_owned());
        }
    }
    f
}

#[cfg(test)]
mod tests {
    /// Every character beyond ASCII in the app's and the engine's string and char literals
    /// (labels, event sentences, explanations) is in the embedded fonts: a missing glyph is
    /// drawn by eframe with the browser's 2D canvas and read back from the GPU (about 140 ms
    /// blocked the first time; the exercise panel's marks were such glyphs).
    #[test]
    fn every_character_the_ui_writes_is_in_the_embedded_fonts() {
        let ctx = egui::Context::default();
        ctx.set_fonts(super::fonts());
        let mut out = ctx.run_ui(egui::RawInput::default(), |_| {});
        out.textures_delta.clear();
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let mut files = Vec::new();
        let mut dirs = vec![root.join("app/src"), root.join("engine/src")];
        while let Some(d) = dirs.pop() {
            for e in std::fs::read_dir(&d).expect("a source directory") {
                let p = e.expect("an entry").path();
                if p.is_dir() {
                    dirs.push(p);
                } else if p.extension().is_some_and(|x| x == "rs") {
                    files.push(p);
                }
            }
        }
        assert!(files.len() > 30, "only {} source files found", files.len());
        let mut missing = Vec::new();
        let mut seen = 0;
        for f in &files {
            let text = std::fs::read_to_string(f).expect("a source file");
            for (i, line) in text.lines().enumerate() {
                let code = line.trim_start();
                if code.starts_with("//") || !(code.contains('"') || code.contains('\'')) {
                    continue;
                }
                for c in line.chars().filter(|c| !c.is_ascii()) {
                    seen += 1;
                    for family in [egui::FontFamily::Proportional, egui::FontFamily::Monospace] {
                        let id = egui::FontId::new(14.0, family.clone());
                        if !ctx.fonts_mut(|fo| fo.has_glyph(&id, c)) {
                            missing.push(format!(
                                "{c:?} ({family:?}) at {}:{}",
                                f.display(),
                                i + 1
                            ));
                        }
                    }
                }
            }
        }
        assert!(
            seen > 50,
            "only {seen} non-ASCII characters seen: is the scan reading code?"
        );
        assert!(
            missing.is_empty(),
            "not in the embedded fonts:\n{}",
            missing.join("\n")
        );
    }
}
