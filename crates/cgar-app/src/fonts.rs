//! The app's fonts: egui's two typefaces cut to the blocks the lecture's text uses, and the
//! few combining signs neither has.
//!
//! egui's defaults (Ubuntu Light for text, Hack for numbers and code) carry every script
//! those fonts cover, 670 kB that were a quarter of the gzipped browser build. The app writes
//! English and German with Greek letters and mathematical signs, so `tools/fonts/subset.py`
//! keeps Latin (with Latin-1 and Extended-A), Greek, punctuation, super- and subscripts,
//! currency, letterlike symbols, arrows, mathematical operators and geometric shapes, with the
//! outlines, hinting and kerning unchanged; n̂, u⃗ and Rᵀ take their marks from a small cut of
//! DejaVu Sans. Text outside these blocks (a file path in Cyrillic, say) shows egui's
//! replacement box. Licences and credits: `assets/fonts/` and `assets/CREDITS.md`.

use std::sync::Arc;

use egui::{FontData, FontDefinitions, FontFamily};

/// Ubuntu Light, cut (the proportional text).
const SANS: &[u8] = include_bytes!("../assets/fonts/UbuntuLight-cgar.ttf");
/// Hack, cut (monospace: matrices, numbers, code).
const MONO: &[u8] = include_bytes!("../assets/fonts/Hack-cgar.ttf");
/// DejaVu Sans' combining marks and modifier letters (◌̂, ◌⃗, ᵀ).
const MARKS: &[u8] = include_bytes!("../assets/fonts/DejaVuSans-cgar-marks.ttf");

/// The app's font set: each family looks in its own face first, then the other (Ubuntu Light
/// has no ⁻, ″, ∇ or →, Hack no subscript digits), then the marks.
pub fn definitions() -> FontDefinitions {
    let mut fonts = FontDefinitions::empty();
    for (name, bytes) in [("sans", SANS), ("mono", MONO), ("marks", MARKS)] {
        fonts
            .font_data
            .insert(name.to_owned(), Arc::new(FontData::from_static(bytes)));
    }
    let family = |names: [&str; 3]| names.map(str::to_owned).to_vec();
    fonts
        .families
        .insert(FontFamily::Proportional, family(["sans", "mono", "marks"]));
    fonts
        .families
        .insert(FontFamily::Monospace, family(["mono", "sans", "marks"]));
    fonts
}

/// Installs [`definitions`] on `ctx` (egui itself has none: eframe's `default_fonts` is off).
pub fn install(ctx: &egui::Context) {
    ctx.set_fonts(definitions());
}

#[cfg(test)]
mod tests {
    use std::collections::BTreeSet;
    use std::path::Path;

    use super::*;

    /// Every character in the string literals of the app's and the libraries' sources (what
    /// the panels, checks and error messages can show), gathered by reading the files.
    fn source_characters() -> BTreeSet<char> {
        fn walk(dir: &Path, out: &mut BTreeSet<char>) {
            for entry in std::fs::read_dir(dir).unwrap() {
                let path = entry.unwrap().path();
                if path.is_dir() {
                    walk(&path, out);
                } else if path.extension().is_some_and(|e| e == "rs") {
                    let text = std::fs::read_to_string(&path).unwrap();
                    for line in text.lines().filter(|l| !l.trim_start().starts_with("//")) {
                        // the characters between double quotes, escapes aside
                        let mut inside = false;
                        let mut escaped = false;
                        for c in line.chars() {
                            match (inside, escaped, c) {
                                (true, false, '\\') => escaped = true,
                                (_, false, '"') => inside = !inside,
                                (true, _, c) => {
                                    escaped = false;
                                    out.insert(c);
                                }
                                _ => {}
                            }
                        }
                    }
                }
            }
        }
        let crates = Path::new(env!("CARGO_MANIFEST_DIR")).join("..");
        let mut out = BTreeSet::new();
        for c in [
            "cgar-app",
            "cgar-math",
            "cgar-sim",
            "cgar-render",
            "cgar-video",
        ] {
            walk(&crates.join(c).join("src"), &mut out);
        }
        out
    }

    fn missing(ctx: &egui::Context, chars: &BTreeSet<char>) -> BTreeSet<(String, char)> {
        ctx.run_ui(egui::RawInput::default(), |_| {})
            .textures_delta
            .clear();
        ctx.fonts_mut(|f| {
            let mut missing = BTreeSet::new();
            for family in [FontFamily::Proportional, FontFamily::Monospace] {
                let font = egui::FontId::new(14.0, family.clone());
                for &c in chars {
                    if !c.is_control() && !f.has_glyph(&font, c) {
                        missing.insert((family.to_string(), c));
                    }
                }
            }
            missing
        })
    }

    /// A string the sources show with a character the cut fonts lack would draw a box: both
    /// families have every one (the scan finds the lecture's signs: ≤ ∇ ∫ ᵀ u⃗ …).
    #[test]
    fn every_character_of_the_sources_has_a_glyph_in_both_families() {
        let chars = source_characters();
        for c in [
            '²', 'θ', '≤', '∇', '→', '₁', '⁻', 'ᵀ', '\u{20D7}', '\u{302}', 'ü', '€',
        ] {
            assert!(chars.contains(&c), "the scan should find {c:?}");
        }
        let ctx = egui::Context::default();
        install(&ctx);
        let lacking = missing(&ctx, &chars);
        assert!(lacking.is_empty(), "no glyph for {lacking:?}");
        // and the check can fail: a script the cut left out is missing from both families
        assert_eq!(missing(&ctx, &BTreeSet::from(['Ж'])).len(), 2);
    }

    /// The three faces egui gets are the derivatives, named as their licences ask (the name
    /// table's family, ID 1), not the originals.
    #[test]
    fn each_cut_is_renamed() {
        for (bytes, family) in [
            (SANS, "Ubuntu Light derivative cgar"),
            (MONO, "Hack cgar"),
            (MARKS, "DejaVu Sans cgar marks"),
        ] {
            // the family name as UTF-16BE (Windows platform records), as a byte search
            let utf16: Vec<u8> = family.encode_utf16().flat_map(u16::to_be_bytes).collect();
            assert!(
                bytes.windows(utf16.len()).any(|w| w == utf16.as_slice()),
                "{family} not in its font's name table"
            );
        }
    }
}
