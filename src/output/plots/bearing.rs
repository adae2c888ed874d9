//! The bearing figure: the bearing of each follower's target against time,
//! with the commanded bearings (Figs. 10 and 17).

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::angle::{rad_to_deg, ssa};

use super::colours::Colours;
use super::followers::{series_colour, shown_followers, shown_note};
use super::ink::{Frame, Ink};
use super::legend::{Legend, Mark, chart_with_legend};
use super::panel::{PanelStyle, mesh, reference_line};
use super::style::commanded;
use super::window::time_axis;
use super::{PlotInput, PlotResult};

/// Draws the bearing figure.
pub(super) fn bearing<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    p: &PlotInput<'_>,
    c: &Colours,
) -> PlotResult
where
    DB::ErrorType: 'static,
{
    let (t0, t1) = time_axis(p);
    let shown = shown_followers(p, c);
    let deg = |b: f64| rad_to_deg(ssa(b));
    let commands: Vec<f64> = shown
        .iter()
        .filter_map(|&i| p.commands[i].map(|c| rad_to_deg(c.1)))
        .collect();
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for &i in &shown {
        for &b in &p.series[i].bearing {
            if b.is_finite() {
                lo = lo.min(deg(b));
                hi = hi.max(deg(b));
            }
        }
    }
    for &b in &commands {
        lo = lo.min(b);
        hi = hi.max(b);
    }
    if !lo.is_finite() {
        (lo, hi) = (-10.0, 10.0);
    }
    // At least 20 degrees, around the data.
    let grow = (20.0 - (hi - lo)).max(0.0) / 2.0;
    let (lo, hi) = (lo - grow, hi + grow);
    let pad = 0.06 * (hi - lo);
    let pts = |i: usize| {
        let s = &p.series[i];
        s.t.iter().zip(&s.bearing).map(move |(&t, &b)| (t, deg(b)))
    };
    let mut legend = Legend::new(14);
    for (k, &i) in shown.iter().enumerate() {
        let name = &p.series[i].name;
        legend.add(
            format!("{name} bearing"),
            Mark::Line(series_colour(c, k, i), 3),
        );
    }
    if !commands.is_empty() {
        legend.add(commanded("bearing", &commands, "deg"), Mark::Dashed(BLACK));
    }
    let ink = |f: &Frame, ink: &mut Ink| {
        for &i in &shown {
            f.line(ink, pts(i), true);
        }
        for &b in &commands {
            f.line(ink, [(t0, b), (t1, b)], false);
        }
    };
    let style = PanelStyle {
        caption_px: 20,
        margin: 15,
        x_label: 45,
        y_label: 60,
    };
    let title = format!(
        "{}: bearing of the target from the follower{}",
        p.title,
        shown_note(p, &shown)
    );
    let (mut chart, spot) = chart_with_legend(
        &root,
        &style,
        &title,
        t0..t1,
        (lo - pad)..(hi + pad),
        &legend,
        &ink,
    )?;
    mesh(&mut chart, "time (s)", "bearing (deg, + to starboard)", 14)?;
    for (k, &i) in shown.iter().enumerate() {
        chart.draw_series(LineSeries::new(
            pts(i),
            series_colour(c, k, i).stroke_width(2),
        ))?;
    }
    for &b in &commands {
        reference_line(&mut chart, (t0, t1), b, BLACK)?;
    }
    if let Some(spot) = spot {
        spot.draw(&legend)?;
    }
    Ok(())
}
