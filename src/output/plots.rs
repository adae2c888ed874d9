//! Plots of a run as PNG and SVG, after the thesis's figures:
//! tracks with east horizontal and north vertical (Figs. 7 and 13), the initial
//! rendezvous (Fig. 8), range and bearing against time (Figs. 9-10, 16-17) and,
//! for runs with a current, close-ups of a straight leg and a turn that show the
//! vehicles crabbing (Figs. 14-15).

use std::error::Error;
use std::path::Path;

use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;

use crate::angle::{rad_to_deg, ssa};
use crate::metrics::FleetSample;
use crate::run::{Summary, TraceRow};

type PlotResult = Result<(), Box<dyn Error>>;

static FONT: &[u8] = include_bytes!("../../assets/fonts/DejaVuSans.ttf");

pub(crate) fn register_font() {
    use std::sync::Once;
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// Vehicles named in a legend; the rest are counted.
const LEGEND_MAX: usize = 8;
/// Followers drawn in the range and bearing plots.
const SERIES_MAX: usize = 6;
/// Above this many vehicles tracks are drawn thin and unmarked.
const BIG_FLEET: usize = 30;

/// Whether vehicle `i` (a follower) is among the first followers drawn.
fn shown(p: &PlotInput<'_>, i: usize) -> bool {
    p.commands.iter().take(i).filter(|c| c.is_some()).count() < SERIES_MAX
}

const PALETTE: [RGBColor; 6] = [
    RGBColor(200, 30, 30),
    RGBColor(20, 140, 60),
    RGBColor(30, 80, 200),
    RGBColor(220, 140, 0),
    RGBColor(140, 40, 160),
    RGBColor(0, 150, 160),
];

/// One vehicle's recorded series.
#[derive(Debug, Clone, Default)]
pub struct Series {
    /// Vehicle name.
    pub name: String,
    /// Time, s.
    pub t: Vec<f64>,
    /// North, m.
    pub x: Vec<f64>,
    /// East, m.
    pub y: Vec<f64>,
    /// Heading, rad.
    pub psi: Vec<f64>,
    /// Range to target, m (NaN for none).
    pub range: Vec<f64>,
    /// Bearing to target, rad.
    pub bearing: Vec<f64>,
    /// Rudder applied, rad.
    pub rudder: Vec<f64>,
    /// Rudder commanded, rad (NaN where not recorded: ideal actuators).
    pub rudder_cmd: Vec<f64>,
    /// Forward speed through the water, m/s.
    pub speed: Vec<f64>,
    /// Speed commanded, m/s (NaN where not recorded).
    pub speed_cmd: Vec<f64>,
}

/// Splits trace rows into per-vehicle series.
pub fn series(rows: &[TraceRow], names: &[String]) -> Vec<Series> {
    let mut out: Vec<Series> = names
        .iter()
        .map(|n| Series {
            name: n.clone(),
            ..Default::default()
        })
        .collect();
    for r in rows {
        let s = &mut out[r.vehicle as usize];
        s.t.push(r.t_s);
        s.x.push(r.state.x_m);
        s.y.push(r.state.y_m);
        s.psi.push(r.state.psi_rad);
        s.range.push(r.telemetry.range_m);
        s.bearing.push(r.telemetry.bearing_rad);
        s.rudder.push(r.telemetry.rudder_rad);
        s.rudder_cmd.push(r.telemetry.rudder_cmd_rad);
        s.speed.push(r.telemetry.speed_mps);
        s.speed_cmd.push(r.telemetry.speed_cmd_mps);
    }
    out
}

/// What the plots need besides the trace.
#[derive(Debug, Clone)]
pub struct PlotInput<'a> {
    /// Scenario name for titles.
    pub title: &'a str,
    /// Per-vehicle series.
    pub series: Vec<Series>,
    /// Waypoints of each mission vehicle, [x north, y east].
    pub waypoints: Vec<Vec<[f64; 2]>>,
    /// Commanded range and bearing (rad) per follower, by vehicle index.
    pub commands: Vec<Option<(f64, f64)>>,
    /// Current (north, east), m/s.
    pub current: (f64, f64),
    /// Run summary.
    pub summary: &'a Summary,
    /// Formation error and minimum separation over time.
    pub fleet: &'a [FleetSample],
}

/// Writes every plot as `<name>.png` and `<name>.svg` into `dir`; returns the names.
pub fn write_all(dir: &Path, p: &PlotInput<'_>) -> Result<Vec<String>, Box<dyn Error>> {
    register_font();
    let mut written = Vec::new();
    let mut both = |name: &str,
                    size: (u32, u32),
                    f: &dyn Fn(DrawingArea<BitMapBackend, Shift>) -> PlotResult,
                    g: &dyn Fn(DrawingArea<SVGBackend, Shift>) -> PlotResult|
     -> PlotResult {
        draw_png_svg(dir, name, size, f, g)?;
        written.push(name.to_string());
        Ok(())
    };
    let current_txt = if p.current == (0.0, 0.0) {
        "no current".to_string()
    } else {
        format!("current {:.2} m/s N, {:.2} m/s E", p.current.0, p.current.1)
    };
    // Tracks.
    let all = Window::all(p);
    let size = all.size(900);
    let title = format!("{}: leader and follower tracks ({current_txt})", p.title);
    both("tracks", size, &|r| tracks(r, p, &all, &title, 100), &|r| {
        tracks(r, p, &all, &title, 100)
    })?;
    // Initial rendezvous.
    let t_conv = p
        .summary
        .followers
        .iter()
        .filter_map(|f| f.time_to_converge_s)
        .fold(0.0f64, f64::max);
    let t_end = (t_conv + 15.0).clamp(30.0, 120.0);
    let w = Window::time(p, 0.0, t_end);
    let title = format!("{}: initial rendezvous, first {t_end:.0} s", p.title);
    let size = w.size(800);
    both(
        "rendezvous",
        size,
        &|r| tracks(r, p, &w, &title, 16),
        &|r| tracks(r, p, &w, &title, 16),
    )?;
    // Range and bearing.
    both("range", (1000, 800), &|r| range(r, p), &|r| range(r, p))?;
    both("bearing", (1000, 500), &|r| bearing(r, p), &|r| {
        bearing(r, p)
    })?;
    // The fleet: formation error and separation over time.
    if p.series.len() > 2 && !p.fleet.is_empty() {
        both("formation", (1000, 700), &|r| formation(r, p), &|r| {
            formation(r, p)
        })?;
        both("slot_errors", (1000, 450), &|r| slot_errors(r, p), &|r| {
            slot_errors(r, p)
        })?;
    }
    // Physical actuators: commanded against applied.
    if super::actuator_plots::recorded(p) {
        let turn = turn_window(p);
        both(
            "actuators",
            (1000, 1000),
            &|r| super::actuator_plots::draw(r, p, turn),
            &|r| super::actuator_plots::draw(r, p, turn),
        )?;
    }
    // Close-ups with a current: a straight leg and a turn.
    if p.current != (0.0, 0.0) {
        let windows = [
            ("closeup_straight", "a straight leg", straight_window(p)),
            ("closeup_turn", "a turn", turn_window(p)),
        ];
        for (name, what, window) in windows {
            let Some((a, b)) = window else { continue };
            let w = Window::time(p, a, b);
            let title = format!(
                "{}: close-up of {what}, t = {a:.0}-{b:.0} s ({current_txt})",
                p.title
            );
            both(name, w.size(800), &|r| closeup(r, p, &w, &title), &|r| {
                closeup(r, p, &w, &title)
            })?;
        }
    }
    Ok(written)
}

/// A map window: east range (horizontal), north range (vertical), time range.
#[derive(Debug, Clone, Copy)]
struct Window {
    east: (f64, f64),
    north: (f64, f64),
    t: (f64, f64),
}

impl Window {
    fn all(p: &PlotInput<'_>) -> Window {
        let mut w = Window::time(p, f64::NEG_INFINITY, f64::INFINITY);
        for wp in p.waypoints.iter().flatten() {
            w.north = (w.north.0.min(wp[0]), w.north.1.max(wp[0]));
            w.east = (w.east.0.min(wp[1]), w.east.1.max(wp[1]));
        }
        w.pad(0.08, 20.0)
    }

    fn time(p: &PlotInput<'_>, t0: f64, t1: f64) -> Window {
        let (mut n, mut e) = (
            (f64::INFINITY, f64::NEG_INFINITY),
            (f64::INFINITY, f64::NEG_INFINITY),
        );
        for s in &p.series {
            for i in 0..s.t.len() {
                if s.t[i] >= t0 && s.t[i] <= t1 {
                    n = (n.0.min(s.x[i]), n.1.max(s.x[i]));
                    e = (e.0.min(s.y[i]), e.1.max(s.y[i]));
                }
            }
        }
        if !n.0.is_finite() {
            n = (0.0, 1.0);
            e = (0.0, 1.0);
        }
        let w = Window {
            east: e,
            north: n,
            t: (t0, t1),
        };
        if t0.is_finite() { w.pad(0.1, 5.0) } else { w }
    }

    fn pad(mut self, frac: f64, min: f64) -> Window {
        let pe = ((self.east.1 - self.east.0) * frac).max(min);
        let pn = ((self.north.1 - self.north.0) * frac).max(min);
        self.east = (self.east.0 - pe, self.east.1 + pe);
        self.north = (self.north.0 - pn, self.north.1 + pn);
        self
    }

    /// Pixel size giving equal metres per pixel on both axes.
    fn size(&self, long: u32) -> (u32, u32) {
        let we = self.east.1 - self.east.0;
        let wn = self.north.1 - self.north.0;
        let (w, h) = if wn > we {
            ((long as f64 * (we / wn).max(0.45)) as u32 + 90, long + 60)
        } else {
            (long + 90, (long as f64 * (wn / we).max(0.45)) as u32 + 60)
        };
        (w.max(640), h.max(400))
    }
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

/// The house legend: a framed, translucent box at `pos`, labels at `font_px`.
pub(crate) fn legend<'a, DB, CT>(
    chart: &mut ChartContext<'a, DB, CT>,
    pos: SeriesLabelPosition,
    font_px: u32,
) -> PlotResult
where
    DB: DrawingBackend + 'a,
    DB::ErrorType: 'static,
    CT: plotters::coord::CoordTranslate,
{
    chart
        .configure_series_labels()
        .position(pos)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .label_font(("sans-serif", font_px))
        .draw()?;
    Ok(())
}

/// A chart of f64 against f64, as every plot here draws.
pub(crate) type XyChart<'a, DB> = ChartContext<'a, DB, Cartesian2d<RangedCoordf64, RangedCoordf64>>;

/// A panel of the house style: an 18-point caption, a 12-pixel margin and room
/// for the axis labels, over these x and y ranges.
pub(crate) fn panel<'a, DB: DrawingBackend>(
    area: &'a DrawingArea<DB, Shift>,
    caption: impl AsRef<str>,
    x: std::ops::Range<f64>,
    y: std::ops::Range<f64>,
) -> Result<XyChart<'a, DB>, Box<dyn Error>>
where
    DB::ErrorType: 'static,
{
    Ok(ChartBuilder::on(area)
        .caption(caption, ("sans-serif", 18))
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d(x, y)?)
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
    m.x_desc(x_desc);
    if !y_desc.is_empty() {
        m.y_desc(y_desc);
    }
    m.label_style(("sans-serif", font_px))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()?;
    Ok(())
}

/// A legend swatch: a short line in this colour and width.
pub(crate) fn swatch(c: RGBColor, width: u32) -> impl Fn((i32, i32)) -> PathElement<(i32, i32)> {
    move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(width))
}

/// A dashed horizontal reference line at `value` across the time axis, with
/// its legend entry (a commanded value, a threshold).
pub(crate) fn reference_line<DB: DrawingBackend>(
    chart: &mut XyChart<'_, DB>,
    (t0, t1): (f64, f64),
    value: f64,
    c: RGBColor,
    label: Option<String>,
) -> PlotResult
where
    DB::ErrorType: 'static,
{
    let line = chart.draw_series(DashedLineSeries::new(
        vec![(t0, value), (t1, value)],
        8,
        5,
        c.stroke_width(1),
    ))?;
    if let Some(label) = label {
        line.label(label).legend(swatch(c, 1));
    }
    Ok(())
}

/// The label for a commanded value's reference line, once per distinct value
/// (followers with the same command share one legend entry).
fn first_time(seen: &mut Vec<f64>, value: f64, label: impl FnOnce() -> String) -> Option<String> {
    if seen.contains(&value) {
        None
    } else {
        seen.push(value);
        Some(label())
    }
}

pub(crate) fn color(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

fn tracks<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    p: &PlotInput<'_>,
    w: &Window,
    title: &str,
    mark_every: usize,
) -> PlotResult
where
    DB::ErrorType: 'static,
{
    let mut chart = ChartBuilder::on(&root)
        .caption(title, ("sans-serif", 20))
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(60)
        .build_cartesian_2d(w.east.0..w.east.1, w.north.0..w.north.1)?;
    mesh(&mut chart, "Y, east (m)", "X, north (m)", 14)?;
    let inside = |wp: &[f64; 2]| {
        wp[1] >= w.east.0 && wp[1] <= w.east.1 && wp[0] >= w.north.0 && wp[0] <= w.north.1
    };
    for wps in &p.waypoints {
        let shown = || wps.iter().enumerate().filter(|(_, wp)| inside(wp));
        chart.draw_series(
            shown().map(|(_, wp)| Circle::new((wp[1], wp[0]), 6, BLACK.stroke_width(2))),
        )?;
        chart.draw_series(shown().map(|(i, wp)| {
            let font = ("sans-serif", 14).into_font().color(&BLACK);
            Text::new(format!("  WP{}", i + 1), (wp[1], wp[0]), font)
        }))?;
    }
    for (i, s) in p.series.iter().enumerate() {
        let c = color(i);
        let pts: Vec<(f64, f64)> = (0..s.t.len())
            .filter(|&k| s.t[k] >= w.t.0 && s.t[k] <= w.t.1)
            .map(|k| (s.y[k], s.x[k]))
            .collect();
        if pts.is_empty() {
            continue;
        }
        let big = p.series.len() > BIG_FLEET;
        // The first vehicle (the leader) wide and pale underneath, the others
        // narrow on top, so a follower on the leader's track leaves both visible.
        let style = if i == 0 {
            c.mix(0.5).stroke_width(if big { 3 } else { 6 })
        } else {
            c.mix(if big { 0.6 } else { 1.0 })
                .stroke_width(if big { 1 } else { 2 })
        };
        let series = chart.draw_series(LineSeries::new(pts.iter().copied(), style))?;
        if i < LEGEND_MAX {
            series.label(s.name.clone()).legend(move |(x, y)| {
                PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(3))
            });
        } else if i == LEGEND_MAX {
            let more = p.series.len() - LEGEND_MAX;
            series
                .label(format!("... and {more} more"))
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], c.stroke_width(1))
                });
        }
        if !big {
            chart.draw_series(
                pts.iter()
                    .step_by(mark_every.max(1))
                    .map(|&q| Circle::new(q, 2, c.filled())),
            )?;
            chart.draw_series(std::iter::once(TriangleMarker::new(pts[0], 7, c.filled())))?;
        }
    }
    legend(&mut chart, SeriesLabelPosition::UpperRight, 15)?;
    Ok(())
}

fn closeup<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    p: &PlotInput<'_>,
    w: &Window,
    title: &str,
) -> PlotResult
where
    DB::ErrorType: 'static,
{
    tracks(root.clone(), p, w, title, usize::MAX)?;
    // Redraw on the same coordinates: vehicle outlines along heading every few
    // seconds, so the crab angle between heading and track shows.
    let mut chart = ChartBuilder::on(&root)
        .margin(15)
        .caption(title, ("sans-serif", 20).into_font().color(&TRANSPARENT))
        .x_label_area_size(45)
        .y_label_area_size(60)
        .build_cartesian_2d(w.east.0..w.east.1, w.north.0..w.north.1)?;
    let span = (w.east.1 - w.east.0).max(w.north.1 - w.north.0);
    let len = span / 25.0;
    for (i, s) in p.series.iter().enumerate() {
        let c = color(i);
        let idx: Vec<usize> = (0..s.t.len())
            .filter(|&k| s.t[k] >= w.t.0 && s.t[k] <= w.t.1)
            .collect();
        let every = (idx.len() / 8).max(1);
        for &k in idx.iter().step_by(every) {
            let (x, y, psi) = (s.x[k], s.y[k], s.psi[k]);
            let (sn, cs) = psi.sin_cos();
            let nose = (y + len * sn, x + len * cs);
            let tail_l = (
                y - 0.5 * len * sn - 0.25 * len * cs,
                x - 0.5 * len * cs + 0.25 * len * sn,
            );
            let tail_r = (
                y - 0.5 * len * sn + 0.25 * len * cs,
                x - 0.5 * len * cs - 0.25 * len * sn,
            );
            chart.draw_series(std::iter::once(Polygon::new(
                vec![nose, tail_l, tail_r],
                c.mix(0.5).filled(),
            )))?;
        }
        if idx.len() > 2 {
            // Crab angle: heading minus course over ground, averaged.
            let mut sum = 0.0;
            for w2 in idx.windows(2) {
                let (a, b) = (w2[0], w2[1]);
                let course = (s.y[b] - s.y[a]).atan2(s.x[b] - s.x[a]);
                sum += ssa(s.psi[a] - course);
            }
            let crab = rad_to_deg(sum / (idx.len() - 1) as f64);
            let at = (
                w.east.0 + 0.03 * (w.east.1 - w.east.0),
                w.north.0 + (0.05 + 0.05 * i as f64) * (w.north.1 - w.north.0),
            );
            chart.draw_series(std::iter::once(Text::new(
                format!("{}: mean heading - course = {crab:+.1} deg", s.name),
                at,
                ("sans-serif", 14).into_font().color(&c),
            )))?;
        }
    }
    Ok(())
}

pub(crate) fn time_axis(p: &PlotInput<'_>) -> (f64, f64) {
    let t1 = p
        .series
        .iter()
        .filter_map(|s| s.t.last().copied())
        .fold(1.0f64, f64::max);
    (0.0, t1)
}

fn range<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, p: &PlotInput<'_>) -> PlotResult
where
    DB::ErrorType: 'static,
{
    let rmax = p
        .series
        .iter()
        .flat_map(|s| s.range.iter().copied())
        .filter(|r| r.is_finite())
        .fold(1.0f64, f64::max);
    let (top, bottom) = root.split_vertically(root.dim_in_pixel().1 * 11 / 20);
    let title = format!("{}: range between follower and target", p.title);
    range_panel(top, p, (0.0, rmax * 1.08), &title, 0.0)?;
    // Close-up after convergence, where the dips at the turns show.
    let t_conv = p
        .summary
        .followers
        .iter()
        .filter_map(|f| f.time_to_converge_s)
        .fold(0.0f64, f64::max);
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for s in &p.series {
        for (&t, &r) in s.t.iter().zip(&s.range) {
            if r.is_finite() && t >= t_conv {
                lo = lo.min(r);
                hi = hi.max(r);
            }
        }
    }
    if lo.is_finite() {
        let pad = 0.1 * (hi - lo).max(0.05);
        let title = format!("after convergence (t >= {t_conv} s)");
        range_panel(bottom, p, (lo - pad, hi + pad), &title, t_conv)?;
    }
    Ok(())
}

fn range_panel<DB: DrawingBackend>(
    area: DrawingArea<DB, Shift>,
    p: &PlotInput<'_>,
    ylim: (f64, f64),
    title: &str,
    t_from: f64,
) -> PlotResult
where
    DB::ErrorType: 'static,
{
    let (t0, t1) = time_axis(p);
    let mut chart = panel(&area, title, t0..t1, ylim.0..ylim.1)?;
    mesh(&mut chart, "time (s)", "range (m)", 14)?;
    let mut labelled = Vec::new();
    for (i, s) in p.series.iter().enumerate() {
        let Some(Some((rc, _))) = p.commands.get(i) else {
            continue;
        };
        if !shown(p, i) {
            continue;
        }
        let c = color(i);
        let pts =
            s.t.iter()
                .zip(&s.range)
                .filter(|(t, _)| **t >= t_from)
                .map(|(&t, &r)| (t, r));
        chart
            .draw_series(LineSeries::new(pts, c.stroke_width(2)))?
            .label(format!("{} range", s.name))
            .legend(swatch(c, 3));
        let rc = *rc;
        reference_line(
            &mut chart,
            (t0, t1),
            rc,
            BLACK,
            first_time(&mut labelled, rc, || format!("commanded range {rc} m")),
        )?;
    }
    legend(&mut chart, SeriesLabelPosition::MiddleRight, 14)?;
    Ok(())
}

fn bearing<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, p: &PlotInput<'_>) -> PlotResult
where
    DB::ErrorType: 'static,
{
    let (t0, t1) = time_axis(p);
    let deg = |b: f64| rad_to_deg(ssa(b));
    let (mut lo, mut hi) = (-10.0f64, 10.0f64);
    for s in &p.series {
        for &b in &s.bearing {
            if b.is_finite() {
                lo = lo.min(deg(b));
                hi = hi.max(deg(b));
            }
        }
    }
    let pad = 0.06 * (hi - lo);
    let mut chart = ChartBuilder::on(&root)
        .caption(
            format!("{}: bearing of the target from the follower", p.title),
            ("sans-serif", 20),
        )
        .margin(15)
        .x_label_area_size(45)
        .y_label_area_size(60)
        .build_cartesian_2d(t0..t1, (lo - pad)..(hi + pad))?;
    mesh(&mut chart, "time (s)", "bearing (deg, + to starboard)", 14)?;
    let mut labelled = Vec::new();
    for (i, s) in p.series.iter().enumerate() {
        let Some(Some((_, bc))) = p.commands.get(i) else {
            continue;
        };
        if !shown(p, i) {
            continue;
        }
        let c = color(i);
        chart
            .draw_series(LineSeries::new(
                s.t.iter().zip(&s.bearing).map(|(&t, &b)| (t, deg(b))),
                c.stroke_width(2),
            ))?
            .label(format!("{} bearing", s.name))
            .legend(swatch(c, 3));
        let bc = rad_to_deg(*bc);
        reference_line(
            &mut chart,
            (t0, t1),
            bc,
            BLACK,
            first_time(&mut labelled, bc, || format!("commanded bearing {bc} deg")),
        )?;
    }
    legend(&mut chart, SeriesLabelPosition::MiddleRight, 15)?;
    Ok(())
}

/// The middle of the longest leg between waypoint arrivals, 30 s wide.
fn straight_window(p: &PlotInput<'_>) -> Option<(f64, f64)> {
    let times = &p.summary.waypoints.first()?.reached_s;
    let mut legs: Vec<(f64, f64)> = times.windows(2).map(|w| (w[0], w[1])).collect();
    legs.sort_by(|a, b| (b.1 - b.0).total_cmp(&(a.1 - a.0)));
    let (a, b) = *legs.first()?;
    let mid = 0.5 * (a + b);
    Some((mid - 15.0, mid + 15.0))
}

/// From just before the second waypoint arrival to after the turn.
fn turn_window(p: &PlotInput<'_>) -> Option<(f64, f64)> {
    let times = &p.summary.waypoints.first()?.reached_s;
    let t = *times.get(1).or(times.first())?;
    Some(((t - 10.0).max(0.0), t + 30.0))
}

fn formation<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, p: &PlotInput<'_>) -> PlotResult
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
    let mut chart = panel(
        &top,
        format!(
            "{}: distance of the {n_followers} followers from their slots",
            p.title
        ),
        t0..t1,
        0.0..emax * 1.05,
    )?;
    mesh(&mut chart, "time (s)", "slot error (m)", 14)?;
    let blue = RGBColor(30, 80, 200);
    let red = RGBColor(200, 30, 30);
    chart
        .draw_series(LineSeries::new(
            p.fleet.iter().map(|f| (f.t_s, f.slot_error_mean_m)),
            blue.stroke_width(2),
        ))?
        .label("mean over followers")
        .legend(swatch(blue, 3));
    chart
        .draw_series(LineSeries::new(
            p.fleet.iter().map(|f| (f.t_s, f.slot_error_max_m)),
            red.stroke_width(1),
        ))?
        .label("worst follower")
        .legend(swatch(red, 2));
    legend(&mut chart, SeriesLabelPosition::MiddleRight, 14)?;
    let finite: Vec<(f64, f64)> = p
        .fleet
        .iter()
        .filter(|f| f.min_separation_m.is_finite())
        .map(|f| (f.t_s, f.min_separation_m))
        .collect();
    let smax = finite.iter().map(|f| f.1).fold(1.0f64, f64::max);
    let mut chart = panel(
        &bottom,
        "minimum separation between any two vehicles",
        t0..t1,
        0.0..smax * 1.1,
    )?;
    mesh(&mut chart, "time (s)", "separation (m)", 14)?;
    let green = RGBColor(20, 140, 60);
    chart
        .draw_series(LineSeries::new(
            finite.iter().copied(),
            green.stroke_width(2),
        ))?
        .label("fleet minimum")
        .legend(swatch(green, 3));
    if let Some(sep) = &p.summary.separation {
        for (v, label, c) in [
            (sep.near_miss_m, "near miss", RGBColor(220, 140, 0)),
            (sep.collision_m, "collision", red),
        ] {
            reference_line(&mut chart, (t0, t1), v, c, Some(format!("{label} {v} m")))?;
        }
    }
    legend(&mut chart, SeriesLabelPosition::MiddleRight, 14)?;
    Ok(())
}

/// Each follower's RMS slot error after convergence, in fleet order: for a chain,
/// how errors grow along it.
fn slot_errors<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, p: &PlotInput<'_>) -> PlotResult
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
    let mut chart = panel(
        &root,
        format!(
            "{}: distance from the slot by follower (after convergence)",
            p.title
        ),
        0.5..(n as f64 + 0.5),
        0.0..ymax * 1.08,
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
    let blue = RGBColor(30, 80, 200);
    let red = RGBColor(200, 30, 30);
    chart
        .draw_series(LineSeries::new(
            errs.iter().map(|e| (e.0 as f64, e.1)),
            blue.stroke_width(2),
        ))?
        .label("RMS")
        .legend(swatch(blue, 3));
    if n <= 60 {
        chart.draw_series(
            errs.iter()
                .map(|e| Circle::new((e.0 as f64, e.1), 4, blue.filled())),
        )?;
    }
    chart
        .draw_series(LineSeries::new(
            errs.iter().map(|e| (e.0 as f64, e.2)),
            red.stroke_width(1),
        ))?
        .label("maximum")
        .legend(swatch(red, 2));
    legend(&mut chart, SeriesLabelPosition::UpperRight, 14)?;
    Ok(())
}
