//! The actuators' plot, for a run whose vehicles have physical actuators (a
//! fin servo, propulsion), whose trace records what was commanded: the rudder
//! commanded against the rudder applied over the whole run and in a close-up
//! of a turn (where the servo's lag and rate limit show), and the speed
//! commanded against the speed through the water.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::plots::{PlotInput, color, legend, mesh, panel, swatch, time_axis};
use crate::angle::rad_to_deg;

type PlotResult = Result<(), Box<dyn std::error::Error>>;

/// Vehicles drawn: the first ones in arena order (a leader and its first
/// follower).
const DRAWN: usize = 2;

/// Whether the run recorded commands (some vehicle has physical actuators).
pub(crate) fn recorded(p: &PlotInput<'_>) -> bool {
    p.series
        .iter()
        .any(|s| s.rudder_cmd.iter().any(|c| c.is_finite()))
}

/// The figure: three panels, the rudder over the run, the rudder over
/// `turn` (s, s) when there is one, and the speed over the run.
pub(crate) fn draw<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    p: &PlotInput<'_>,
    turn: Option<(f64, f64)>,
) -> PlotResult
where
    DB::ErrorType: 'static,
{
    let h = root.dim_in_pixel().1;
    let (top, rest) = root.split_vertically(h / 3);
    let (middle, bottom) = rest.split_vertically(h / 3);
    let all = time_axis(p);
    let title = format!("{}: rudder commanded (light) and applied", p.title);
    rudder(&top, p, all, &title)?;
    if let Some((a, b)) = turn {
        let title = format!("close-up of a turn, t = {a:.0}-{b:.0} s");
        rudder(&middle, p, (a, b), &title)?;
    }
    speed(&bottom, p, all)
}

/// Samples of series `v` of vehicle `i` within `(t0, t1)`.
fn within<'a>(
    p: &'a PlotInput<'_>,
    i: usize,
    v: &'a [f64],
    (t0, t1): (f64, f64),
    scale: fn(f64) -> f64,
) -> impl Iterator<Item = (f64, f64)> + 'a {
    p.series[i]
        .t
        .iter()
        .zip(v)
        .filter(move |(t, x)| **t >= t0 && **t <= t1 && x.is_finite())
        .map(move |(t, x)| (*t, scale(*x)))
}

fn rudder<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: &PlotInput<'_>,
    window: (f64, f64),
    title: &str,
) -> PlotResult
where
    DB::ErrorType: 'static,
{
    let n = p.series.len().min(DRAWN);
    let lim = (0..n)
        .flat_map(|i| {
            let s = &p.series[i];
            within(p, i, &s.rudder, window, rad_to_deg).chain(within(
                p,
                i,
                &s.rudder_cmd,
                window,
                rad_to_deg,
            ))
        })
        .fold(1.0f64, |m, (_, d)| m.max(d.abs()));
    let mut chart = panel(area, title, window.0..window.1, -lim * 1.1..lim * 1.1)?;
    mesh(&mut chart, "time (s)", "rudder (deg)", 14)?;
    for i in 0..n {
        let s = &p.series[i];
        let c = color(i);
        let light = c.mix(0.35);
        chart.draw_series(LineSeries::new(
            within(p, i, &s.rudder_cmd, window, rad_to_deg),
            light.stroke_width(1),
        ))?;
        chart
            .draw_series(LineSeries::new(
                within(p, i, &s.rudder, window, rad_to_deg),
                c.stroke_width(2),
            ))?
            .label(s.name.clone())
            .legend(swatch(c, 3));
    }
    legend(&mut chart, SeriesLabelPosition::UpperRight, 14)?;
    Ok(())
}

fn speed<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: &PlotInput<'_>,
    window: (f64, f64),
) -> PlotResult
where
    DB::ErrorType: 'static,
{
    let n = p.series.len().min(DRAWN);
    let (lo, hi) = (0..n)
        .flat_map(|i| {
            let s = &p.series[i];
            within(p, i, &s.speed, window, |x| x).chain(within(p, i, &s.speed_cmd, window, |x| x))
        })
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), (_, u)| {
            (a.min(u), b.max(u))
        });
    let (lo, hi) = if lo.is_finite() { (lo, hi) } else { (0.0, 2.0) };
    let pad = 0.1 * (hi - lo).max(0.1);
    let mut chart = panel(
        area,
        "speed commanded (light) and through the water",
        window.0..window.1,
        (lo - pad)..(hi + pad),
    )?;
    mesh(&mut chart, "time (s)", "speed (m/s)", 14)?;
    for i in 0..n {
        let s = &p.series[i];
        let c = color(i);
        chart.draw_series(LineSeries::new(
            within(p, i, &s.speed_cmd, window, |x| x),
            c.mix(0.35).stroke_width(1),
        ))?;
        chart
            .draw_series(LineSeries::new(
                within(p, i, &s.speed, window, |x| x),
                c.stroke_width(2),
            ))?
            .label(s.name.clone())
            .legend(swatch(c, 3));
    }
    legend(&mut chart, SeriesLabelPosition::UpperRight, 14)?;
    Ok(())
}
