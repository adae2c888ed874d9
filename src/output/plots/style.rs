//! The house style's text and output: the font, the size of a text, the
//! numbers and commanded values in labels, and drawing a figure as both PNG
//! and SVG.

use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::PlotResult;

static FONT: &[u8] = include_bytes!("../../../assets/fonts/DejaVuSans.ttf");

/// Registers the bundled DejaVu Sans as `sans-serif`, once.
pub(crate) fn register_font() {
    use std::sync::Once;
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// Width of `text` at `font_px`, pixels (an estimate if the font fails).
pub(crate) fn text_width(text: &str, font_px: u32) -> u32 {
    text_size(text, font_px).0
}

/// Size of `text` at `font_px`, pixels (an estimate if the font fails).
pub(crate) fn text_size(text: &str, font_px: u32) -> (u32, u32) {
    register_font();
    ("sans-serif", font_px)
        .into_font()
        .box_size(text)
        .unwrap_or(((text.chars().count() as u32 * font_px * 3) / 5, font_px))
}

/// A number for a label: at most `decimals` decimals, trailing zeros cut
/// (10, 14.14, 0.5).
pub(crate) fn num(v: f64, decimals: usize) -> String {
    let s = format!("{v:.decimals$}");
    let s = if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    };
    if s == "-0" { "0".into() } else { s }
}

/// "commanded range 10 m", or with several distinct values
/// "commanded ranges 10, 14.14 m".
pub(super) fn commanded(what: &str, values: &[f64], unit: &str) -> String {
    let mut v: Vec<f64> = Vec::new();
    for &x in values {
        if !v.iter().any(|y| (y - x).abs() < 1e-9) {
            v.push(x);
        }
    }
    let list: Vec<String> = v.iter().map(|x| num(*x, 2)).collect();
    let s = if v.len() > 1 { "s" } else { "" };
    format!("commanded {what}{s} {} {unit}", list.join(", "))
}

/// Draws one figure twice, as `<name>.png` and `<name>.svg` in `dir`.
pub(crate) fn draw_png_svg(
    dir: &Path,
    name: &str,
    size: (u32, u32),
    f: &dyn Fn(DrawingArea<BitMapBackend, Shift>) -> PlotResult,
    g: &dyn Fn(DrawingArea<SVGBackend, Shift>) -> PlotResult,
) -> PlotResult {
    let png = dir.join(format!("{name}.png"));
    let svg = dir.join(format!("{name}.svg"));
    {
        let root = BitMapBackend::new(&png, size).into_drawing_area();
        root.fill(&WHITE)?;
        f(root.clone())?;
        root.present()?;
    }
    let root = SVGBackend::new(&svg, size).into_drawing_area();
    root.fill(&WHITE)?;
    g(root.clone())?;
    root.present()?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_in_labels_are_short() {
        assert_eq!(num(14.142135623730951, 2), "14.14");
        assert_eq!(num(10.0, 2), "10");
        assert_eq!(num(-0.001, 2), "0");
        assert_eq!(
            commanded("range", &[10.0, 10.0], "m"),
            "commanded range 10 m"
        );
        assert_eq!(
            commanded("range", &[14.142135623730951, 10.0], "m"),
            "commanded ranges 14.14, 10 m"
        );
    }
}
