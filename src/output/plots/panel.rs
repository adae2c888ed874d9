//! The house panel: its margins and label areas ([`PanelStyle`], [`PANEL`]),
//! the caption, the chart built on what is left, the mesh and dashed
//! reference lines.

use std::error::Error;
use std::ops::Range;

use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use super::PlotResult;
use super::style::text_width;

/// Room between the caption and the top of a chart, pixels.
pub(super) const CAPTION_GAP: u32 = 4;

/// Layout of a panel: margins and label areas, pixels.
#[derive(Debug, Clone, Copy)]
pub(crate) struct PanelStyle {
    /// Caption size, pixels.
    pub caption_px: u32,
    /// Margin on each side.
    pub margin: u32,
    /// Height of the x axis labels.
    pub x_label: u32,
    /// Width of the y axis labels.
    pub y_label: u32,
}

/// The house panel: an 18-pixel caption, a 12-pixel margin and room for the
/// axis labels.
pub(crate) const PANEL: PanelStyle = PanelStyle {
    caption_px: 18,
    margin: 12,
    x_label: 40,
    y_label: 60,
};

/// A chart of f64 against f64, as every plot here draws.
pub(crate) type XyChart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// Draws the caption (if any) at the top of `area` and returns the rest.
pub(crate) fn captioned<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    caption: &str,
    font_px: u32,
    margin: u32,
) -> Result<DrawingArea<DB, Shift>, Box<dyn Error>>
where
    DB::ErrorType: 'static,
{
    if caption.is_empty() {
        return Ok(area.clone());
    }
    let (w, _) = area.dim_in_pixel();
    let top = area.margin(margin as i32, 0, 0, 0);
    // Long captions shrink rather than run off the figure.
    let mut px = font_px;
    while px > 11 && text_width(caption, px) + 2 * margin > w {
        px -= 1;
    }
    Ok(top.titled(caption, ("sans-serif", px))?)
}

/// A chart over `x` and `y` on `area`, with the margins and label areas of
/// `s` and `top_margin` pixels above it.
pub(super) fn build<'a, DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    s: &PanelStyle,
    x: &Range<f64>,
    y: &Range<f64>,
    top_margin: u32,
) -> Result<XyChart<'a, DB>, Box<dyn Error>>
where
    DB::ErrorType: 'static,
{
    Ok(ChartBuilder::on(area)
        .margin_top(top_margin)
        .margin_bottom(s.margin)
        .margin_left(s.margin)
        .margin_right(s.margin)
        .x_label_area_size(s.x_label)
        .y_label_area_size(s.y_label)
        .build_cartesian_2d(x.clone(), y.clone())?)
}

/// The house mesh: axis names (an empty one is left out), tick labels at
/// `font_px` and light grid lines.
pub(crate) fn mesh<DB: DrawingBackend>(
    chart: &mut XyChart<'_, DB>,
    x_desc: &str,
    y_desc: &str,
    font_px: u32,
) -> PlotResult
where
    DB::ErrorType: 'static,
{
    let mut m = chart.configure_mesh();
    if !x_desc.is_empty() {
        m.x_desc(x_desc);
    }
    if !y_desc.is_empty() {
        m.y_desc(y_desc);
    }
    m.label_style(("sans-serif", font_px))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    Ok(())
}

/// A dashed horizontal reference line at `value` across `(t0, t1)`.
pub(crate) fn reference_line<DB: DrawingBackend>(
    chart: &mut XyChart<'_, DB>,
    (t0, t1): (f64, f64),
    value: f64,
    c: RGBColor,
) -> PlotResult
where
    DB::ErrorType: 'static,
{
    chart.draw_series(DashedLineSeries::new(
        vec![(t0, value), (t1, value)],
        8,
        5,
        c.stroke_width(1),
    ))?;
    Ok(())
}
