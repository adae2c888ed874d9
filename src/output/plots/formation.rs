//! The fleet's figure: the followers' distance from their slots over time
//! (mean and worst), and the minimum separation between any two vehicles.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::ink::{Frame, Ink};
use super::legend::{Legend, Mark, chart_with_legend};
use super::panel::{PANEL, mesh, reference_line};
use super::style::num;
use super::window::time_axis;
use super::{PlotInput, PlotResult};

/// Draws the formation figure: slot error above, separation below.
pub(super) fn formation<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    p: &PlotInput<'_>,
) -> PlotResult
where
    DB::ErrorType: 'static,
{
    let (t0, t1) = time_axis(p);
    let (top, bottom) = root.split_vertically(root.dim_in_pixel().1 / 2);
    let emax = p
        .fleet
        .iter()
        .map(|f| f.slot_error_max_m)
        .filter(|e| e.is_finite())
        .fold(1.0f64, f64::max);
    let n_followers = p.commands.iter().filter(|c| c.is_some()).count();
    let blue = RGBColor(30, 80, 200);
    let red = RGBColor(200, 30, 30);
    let mean: Vec<(f64, f64)> = p
        .fleet
        .iter()
        .map(|f| (f.t_s, f.slot_error_mean_m))
        .collect();
    let worst: Vec<(f64, f64)> = p
        .fleet
        .iter()
        .map(|f| (f.t_s, f.slot_error_max_m))
        .collect();
    let mut legend = Legend::new(14);
    legend.add("mean over followers", Mark::Line(blue, 3));
    legend.add("worst follower", Mark::Line(red, 2));
    let ink = |f: &Frame, ink: &mut Ink| {
        f.line(ink, mean.iter().copied(), true);
        f.line(ink, worst.iter().copied(), true);
    };
    let title = format!(
        "{}: distance of the {n_followers} followers from their slots",
        p.title
    );
    let (mut chart, spot) = chart_with_legend(
        &top,
        &PANEL,
        &title,
        t0..t1,
        0.0..emax * 1.05,
        &legend,
        &ink,
    )?;
    mesh(&mut chart, "time (s)", "slot error (m)", 14)?;
    chart.draw_series(LineSeries::new(mean.iter().copied(), blue.stroke_width(2)))?;
    chart.draw_series(LineSeries::new(worst.iter().copied(), red.stroke_width(1)))?;
    if let Some(spot) = spot {
        spot.draw(&legend)?;
    }
    let finite: Vec<(f64, f64)> = p
        .fleet
        .iter()
        .filter(|f| f.min_separation_m.is_finite())
        .map(|f| (f.t_s, f.min_separation_m))
        .collect();
    let smax = finite.iter().map(|f| f.1).fold(1.0f64, f64::max);
    let green = RGBColor(20, 140, 60);
    let mut legend = Legend::new(14);
    legend.add("fleet minimum", Mark::Line(green, 3));
    let mut refs = Vec::new();
    if let Some(sep) = &p.summary.separation {
        for (v, label, c) in [
            (sep.near_miss_m, "near miss", RGBColor(220, 140, 0)),
            (sep.collision_m, "collision", red),
        ] {
            legend.add(format!("{label} {} m", num(v, 2)), Mark::Dashed(c));
            refs.push((v, c));
        }
    }
    let ink = |f: &Frame, ink: &mut Ink| {
        f.line(ink, finite.iter().copied(), true);
        for &(v, _) in &refs {
            f.line(ink, [(t0, v), (t1, v)], false);
        }
    };
    let (mut chart, spot) = chart_with_legend(
        &bottom,
        &PANEL,
        "minimum separation between any two vehicles",
        t0..t1,
        0.0..smax * 1.1,
        &legend,
        &ink,
    )?;
    mesh(&mut chart, "time (s)", "separation (m)", 14)?;
    chart.draw_series(LineSeries::new(
        finite.iter().copied(),
        green.stroke_width(2),
    ))?;
    for &(v, c) in &refs {
        reference_line(&mut chart, (t0, t1), v, c)?;
    }
    if let Some(spot) = spot {
        spot.draw(&legend)?;
    }
    Ok(())
}
