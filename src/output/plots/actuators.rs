//! The actuators' plot, for a run whose vehicles have physical actuators (a
//! fin servo, propulsion), whose trace records what was commanded: the rudder
//! commanded against the rudder applied over the whole run and in a close-up
//! of a turn (where the servo's lag and rate limit show), and the speed
//! commanded against the speed through the water.

use plotters::coord::Shift;
use plotters::prelude::*;

use super::PlotInput;
use super::colours::Colours;
use super::ink::{Frame, Ink};
use super::legend::{Legend, Mark, chart_with_legend};
use super::panel::{PANEL, mesh};
use super::style::{draw_png_svg, register_font};
use super::window::{time_axis, turn_window};
use crate::angle::rad_to_deg;

type PlotResult = Result<(), Box<dyn std::error::Error>>;

/// Vehicles drawn: the first ones in arena order (a leader and its first
/// follower).
const DRAWN: usize = 2;

/// Draws `actuators.png` and `.svg` into `dir` when the run recorded
/// commands; returns the figure's name if it did.
pub(crate) fn write_actuators(
    dir: &std::path::Path,
    p: &PlotInput<'_>,
) -> Result<Option<String>, Box<dyn std::error::Error>> {
    if !recorded(p) {
        return Ok(None);
    }
    register_font();
    let colours = Colours::of_run(p);
    let turn = turn_window(p);
    draw_png_svg(
        dir,
        "actuators",
        (1000, 1000),
        &|r| draw(r, p, &colours, turn),
        &|r| draw(r, p, &colours, turn),
    )?;
    Ok(Some("actuators".into()))
}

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
    c: &Colours,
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
    rudder(&top, p, c, all, &title)?;
    if let Some((a, b)) = turn {
        let title = format!("close-up of a turn, t = {a:.0}-{b:.0} s");
        rudder(&middle, p, c, (a, b), &title)?;
    }
    speed(&bottom, p, c, all)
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
    c: &Colours,
    window: (f64, f64),
    title: &str,
) -> PlotResult
where
    DB::ErrorType: 'static,
{
    let deg =
        |i: usize, v: &[f64]| -> Vec<(f64, f64)> { within(p, i, v, window, rad_to_deg).collect() };
    let n = p.series.len().min(DRAWN);
    let applied: Vec<_> = (0..n).map(|i| deg(i, &p.series[i].rudder)).collect();
    let commanded: Vec<_> = (0..n).map(|i| deg(i, &p.series[i].rudder_cmd)).collect();
    let lim = applied
        .iter()
        .chain(&commanded)
        .flatten()
        .fold(1.0f64, |m, (_, d)| m.max(d.abs()));
    traces(
        area,
        p,
        c,
        window,
        title,
        "rudder (deg)",
        -lim * 1.1..lim * 1.1,
        &applied,
        &commanded,
    )
}

fn speed<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: &PlotInput<'_>,
    c: &Colours,
    window: (f64, f64),
) -> PlotResult
where
    DB::ErrorType: 'static,
{
    let n = p.series.len().min(DRAWN);
    let of = |i: usize, v: &[f64]| -> Vec<(f64, f64)> { within(p, i, v, window, |x| x).collect() };
    let applied: Vec<_> = (0..n).map(|i| of(i, &p.series[i].speed)).collect();
    let commanded: Vec<_> = (0..n).map(|i| of(i, &p.series[i].speed_cmd)).collect();
    let (lo, hi) = applied
        .iter()
        .chain(&commanded)
        .flatten()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), (_, u)| {
            (a.min(*u), b.max(*u))
        });
    let (lo, hi) = if lo.is_finite() { (lo, hi) } else { (0.0, 2.0) };
    let pad = 0.1 * (hi - lo).max(0.1);
    let title = "speed commanded (light) and through the water";
    traces(
        area,
        p,
        c,
        window,
        title,
        "speed (m/s)",
        (lo - pad)..(hi + pad),
        &applied,
        &commanded,
    )
}

/// A panel of each drawn vehicle's applied series (solid, in its colour)
/// over its commanded one (light).
#[allow(clippy::too_many_arguments)]
fn traces<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    p: &PlotInput<'_>,
    c: &Colours,
    window: (f64, f64),
    title: &str,
    y_desc: &str,
    y: std::ops::Range<f64>,
    applied: &[Vec<(f64, f64)>],
    commanded: &[Vec<(f64, f64)>],
) -> PlotResult
where
    DB::ErrorType: 'static,
{
    let mut legend = Legend::new(14);
    for i in 0..applied.len() {
        legend.add(p.series[i].name.clone(), Mark::Line(c.of[i], 3));
    }
    let ink = |f: &Frame, ink: &mut Ink| {
        for s in applied.iter().chain(commanded) {
            f.line(ink, s.iter().copied(), true);
        }
    };
    let (mut chart, spot) =
        chart_with_legend(area, &PANEL, title, window.0..window.1, y, &legend, &ink)?;
    mesh(&mut chart, "time (s)", y_desc, 14)?;
    for (i, (a, m)) in applied.iter().zip(commanded).enumerate() {
        let col = c.of[i];
        chart.draw_series(LineSeries::new(
            m.iter().copied(),
            col.mix(0.35).stroke_width(1),
        ))?;
        chart.draw_series(LineSeries::new(a.iter().copied(), col.stroke_width(2)))?;
    }
    if let Some(spot) = spot {
        spot.draw(&legend)?;
    }
    Ok(())
}
