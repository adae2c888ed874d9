//! The slot errors figure: each follower's distance from its slot after
//! convergence (RMS and maximum), in fleet order.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::ink::{Frame, Ink};
use super::legend::{Legend, Mark, chart_with_legend};
use super::panel::PANEL;
use super::{PlotInput, PlotResult};

/// Each follower's RMS slot error after convergence, in fleet order: for a chain,
/// how errors grow along it.
pub(super) fn slot_errors<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    p: &PlotInput<'_>,
) -> PlotResult
where
    DB::ErrorType: 'static,
{
    let errs: Vec<(usize, f64, f64)> = p
        .summary
        .followers
        .iter()
        .enumerate()
        .filter_map(|(k, f)| {
            f.after_convergence
                .as_ref()
                .map(|a| (k + 1, a.slot_error_rms_m, a.slot_error_max_m))
        })
        .collect();
    let n = p.summary.followers.len().max(1);
    let ymax = errs.iter().map(|e| e.2).fold(0.5f64, f64::max);
    let blue = RGBColor(30, 80, 200);
    let red = RGBColor(200, 30, 30);
    let rms: Vec<(f64, f64)> = errs.iter().map(|e| (e.0 as f64, e.1)).collect();
    let max: Vec<(f64, f64)> = errs.iter().map(|e| (e.0 as f64, e.2)).collect();
    let mut legend = Legend::new(14);
    legend.add("RMS", Mark::Line(blue, 3));
    legend.add("maximum", Mark::Line(red, 2));
    let ink = |f: &Frame, ink: &mut Ink| {
        f.line(ink, rms.iter().copied(), true);
        f.line(ink, max.iter().copied(), true);
        if n <= 60 {
            f.dots(ink, rms.iter().copied(), 4.0);
        }
    };
    let title = format!(
        "{}: distance from the slot by follower (after convergence)",
        p.title
    );
    let (mut chart, spot) = chart_with_legend(
        &root,
        &PANEL,
        &title,
        0.5..(n as f64 + 0.5),
        0.0..ymax * 1.08,
        &legend,
        &ink,
    )?;
    // Followers are counted: whole-number ticks only.
    chart
        .configure_mesh()
        .x_desc("follower (order in the fleet)")
        .y_desc("slot error (m)")
        .x_labels(n.min(20) + 1)
        .x_label_formatter(&|x| {
            if (x - x.round()).abs() < 1e-9 {
                format!("{}", x.round() as i64)
            } else {
                String::new()
            }
        })
        .label_style(("sans-serif", 14))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    chart.draw_series(LineSeries::new(rms.iter().copied(), blue.stroke_width(2)))?;
    if n <= 60 {
        chart.draw_series(rms.iter().map(|&q| Circle::new(q, 4, blue.filled())))?;
    }
    chart.draw_series(LineSeries::new(max.iter().copied(), red.stroke_width(1)))?;
    if let Some(spot) = spot {
        spot.draw(&legend)?;
    }
    Ok(())
}
