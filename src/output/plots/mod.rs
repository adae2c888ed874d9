//! Plots of a run as PNG and SVG, after the thesis's figures:
//! tracks with east horizontal and north vertical (Figs. 7 and 13), the initial
//! rendezvous (Fig. 8), range and bearing against time (Figs. 9-10, 16-17) and,
//! for runs with a current, close-ups of a straight leg and a turn that show the
//! vehicles crabbing (Figs. 14-15).
//!
//! The actuators' figure is in `actuators`, the vertical plane's in [`depth`],
//! an FLS follower's in [`sonar`].
//!
//! Also the house style the sonar and sweep plots share: the palette, the
//! colouring of a fleet ([`Colours`]), and legends placed where the data is not
//! ([`Ink`], [`place`], [`Legend`]).

use std::error::Error;
use std::ops::Range;
use std::path::Path;

use plotters::coord::Shift;
use plotters::coord::types::RangedCoordf64;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use crate::angle::{rad_to_deg, ssa};
use crate::metrics::FleetSample;
use crate::run::{Summary, TraceRow};

pub(crate) mod actuators;
pub mod depth;
pub mod sonar;

type PlotResult = Result<(), Box<dyn Error>>;

static FONT: &[u8] = include_bytes!("../../../assets/fonts/DejaVuSans.ttf");

pub(crate) fn register_font() {
    use std::sync::Once;
    static ONCE: Once = Once::new();
    ONCE.call_once(|| {
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, FONT);
    });
}

/// Followers drawn in the range and bearing plots of a large fleet (one
/// coloured by groups): its first ones, each in a colour of its own.
const SERIES_MAX_GROUPED: usize = 6;
/// Above this many vehicles tracks are drawn thin and unmarked.
const BIG_FLEET: usize = 30;

/// Distinct colours, the leader's first; vehicle `i` of a run is `PALETTE[i]` in
/// every plot of that run. Twelve, pairwise at least 30 apart in CIELAB and
/// dark enough to read on white, so a run of up to twelve vehicles never shows
/// two in one colour; larger fleets are coloured by groups ([`Colours`]).
pub(crate) const PALETTE: [RGBColor; 12] = [
    RGBColor(200, 30, 30),   // red
    RGBColor(20, 140, 60),   // green
    RGBColor(30, 80, 200),   // blue
    RGBColor(220, 140, 0),   // orange
    RGBColor(140, 40, 160),  // purple
    RGBColor(0, 150, 160),   // teal
    RGBColor(140, 90, 40),   // brown
    RGBColor(230, 100, 180), // pink
    RGBColor(110, 110, 110), // grey
    RGBColor(150, 170, 0),   // olive
    RGBColor(20, 30, 100),   // navy
    RGBColor(90, 170, 240),  // sky
];

/// Followers of a large fleet by rank (follow links from the leader), front to
/// back: a ramp (viridis) so the colour reads as depth in the fleet.
const RANK_RAMP: [RGBColor; 6] = [
    RGBColor(68, 1, 84),
    RGBColor(65, 68, 135),
    RGBColor(42, 120, 142),
    RGBColor(34, 168, 132),
    RGBColor(122, 209, 81),
    RGBColor(170, 205, 30),
];

/// Vehicles caught in a follow loop (no path to a mission vehicle).
const LOOP_GREY: RGBColor = RGBColor(150, 150, 150);

/// The `i`-th colour of the palette (repeating past its end: callers with more
/// series than colours group them first).
pub(crate) fn color(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// How a run's vehicles are coloured: each its own palette colour when they
/// fit, else by groups — the mission vehicles (the leader), then the followers
/// in up to six bands of rank, rank being the number of follow links between a
/// follower and the mission vehicle its chain ends at.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Colours {
    /// Colour of each vehicle, in arena order.
    pub of: Vec<RGBColor>,
    /// Group of each vehicle, an index into `groups`.
    pub group: Vec<usize>,
    /// A legend entry per group: a label and a colour.
    pub groups: Vec<(String, RGBColor)>,
    /// Whether vehicles share colours (more than the palette holds).
    pub grouped: bool,
}

impl Colours {
    /// Colours for vehicles named `names` where follower `i` follows
    /// `targets[i]` (an index into `names`; None for mission vehicles).
    pub fn new(names: &[String], targets: &[Option<usize>]) -> Colours {
        let n = names.len();
        if n <= PALETTE.len() {
            return Colours {
                of: (0..n).map(color).collect(),
                group: (0..n).collect(),
                groups: names
                    .iter()
                    .enumerate()
                    .map(|(i, s)| (s.clone(), color(i)))
                    .collect(),
                grouped: false,
            };
        }
        let rank = ranks(targets);
        let max_rank = rank.iter().flatten().copied().max().unwrap_or(0);
        let bands = max_rank.clamp(1, RANK_RAMP.len());
        let width = max_rank.div_ceil(bands).max(1);
        // Group 0: mission vehicles; 1..=bands: ranks; then loops.
        let group_of = |r: Option<usize>| match r {
            Some(0) => 0,
            Some(r) => 1 + (r - 1) / width,
            None => bands + 1,
        };
        let mut count = vec![0usize; bands + 2];
        for r in &rank {
            count[group_of(*r)] += 1;
        }
        let mut groups: Vec<(String, RGBColor)> = Vec::new();
        let mut index = vec![usize::MAX; bands + 2];
        for (g, &k) in count.iter().enumerate() {
            if k == 0 {
                continue;
            }
            let (label, c) = if g == 0 {
                let label = if k == 1 {
                    let i = rank.iter().position(|r| *r == Some(0)).unwrap_or(0);
                    names[i].clone()
                } else {
                    format!("{k} mission vehicles")
                };
                (label, PALETTE[0])
            } else if g <= bands {
                let lo = (g - 1) * width + 1;
                let hi = (g * width).min(max_rank);
                let ranks = if lo == hi {
                    format!("rank {lo}")
                } else {
                    format!("ranks {lo}-{hi}")
                };
                let at = if bands == 1 {
                    0
                } else {
                    (g - 1) * (RANK_RAMP.len() - 1) / (bands - 1)
                };
                (format!("{k} followers, {ranks}"), RANK_RAMP[at])
            } else {
                (format!("{k} in a follow loop"), LOOP_GREY)
            };
            index[g] = groups.len();
            groups.push((label, c));
        }
        let group: Vec<usize> = rank.iter().map(|r| index[group_of(*r)]).collect();
        Colours {
            of: group.iter().map(|&g| groups[g].1).collect(),
            group,
            groups,
            grouped: true,
        }
    }

    /// The colouring of a run's plots.
    pub(crate) fn of_run(p: &PlotInput<'_>) -> Colours {
        let names: Vec<String> = p.series.iter().map(|s| s.name.clone()).collect();
        let mut targets = vec![None; names.len()];
        for f in &p.summary.followers {
            let (Some(i), Some(t)) = (
                names.iter().position(|n| *n == f.name),
                names.iter().position(|n| *n == f.target),
            ) else {
                continue;
            };
            targets[i] = Some(t);
        }
        Colours::new(&names, &targets)
    }
}

/// Each vehicle's rank: 0 for a vehicle with no target, else one more than its
/// target's; None for a vehicle whose chain of targets loops.
fn ranks(targets: &[Option<usize>]) -> Vec<Option<usize>> {
    let n = targets.len();
    let mut rank: Vec<Option<usize>> = vec![None; n];
    for start in 0..n {
        // Walk up to a vehicle whose rank is known or that has no target.
        let mut chain = Vec::new();
        let mut at = start;
        let base = loop {
            if let Some(r) = rank[at] {
                break Some(r);
            }
            match targets[at] {
                None => {
                    rank[at] = Some(0);
                    break Some(0);
                }
                Some(t) if t < n && chain.len() <= n => {
                    chain.push(at);
                    at = t;
                }
                _ => break None,
            }
        };
        for (k, &v) in chain.iter().rev().enumerate() {
            rank[v] = base.map(|b| b + k + 1);
        }
    }
    rank
}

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
    /// Outlines of the world's obstacles, each a closed ring of (north, east), m.
    pub obstacles: Vec<Vec<(f64, f64)>>,
}

/// Writes every plot as `<name>.png` and `<name>.svg` into `dir`; returns the names.
pub fn write_all(dir: &Path, p: &PlotInput<'_>) -> Result<Vec<String>, Box<dyn Error>> {
    register_font();
    let colours = Colours::of_run(p);
    let c = &colours;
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
    let who = if p.series.len() > 2 {
        "the fleet's tracks"
    } else {
        "leader and follower tracks"
    };
    let fig = TrackFigure {
        title: format!("{}: {who} ({current_txt})", p.title),
        window: Window::all(p),
        mark_every: 100,
        outlines: false,
    };
    let (size, room) = fig.layout(p, c, 900)?;
    both(
        "tracks",
        size,
        &|r| tracks(r, p, c, &fig, room).map(drop),
        &|r| tracks(r, p, c, &fig, room).map(drop),
    )?;
    // Initial rendezvous.
    let t_conv = p
        .summary
        .followers
        .iter()
        .filter_map(|f| f.time_to_converge_s)
        .fold(0.0f64, f64::max);
    let t_end = (t_conv + 15.0).clamp(30.0, 120.0);
    let fig = TrackFigure {
        title: format!("{}: initial rendezvous, first {t_end:.0} s", p.title),
        window: Window::time(p, 0.0, t_end),
        mark_every: 16,
        outlines: false,
    };
    let (size, room) = fig.layout(p, c, 800)?;
    both(
        "rendezvous",
        size,
        &|r| tracks(r, p, c, &fig, room).map(drop),
        &|r| tracks(r, p, c, &fig, room).map(drop),
    )?;
    // Range and bearing.
    let plan = RangePlan::new(p, c);
    let size = if plan.closeup.is_some() {
        (1000, 800)
    } else {
        (1000, 480)
    };
    both("range", size, &|r| range(r, p, c, &plan), &|r| {
        range(r, p, c, &plan)
    })?;
    both("bearing", (1000, 500), &|r| bearing(r, p, c), &|r| {
        bearing(r, p, c)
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
    // Close-ups with a current: a straight leg and a turn.
    if p.current != (0.0, 0.0) {
        let windows = [
            ("closeup_straight", "a straight leg", straight_window(p)),
            ("closeup_turn", "a turn", turn_window(p)),
        ];
        for (name, what, window) in windows {
            let Some((a, b)) = window else { continue };
            let fig = TrackFigure {
                title: format!(
                    "{}: close-up of {what}, t = {a:.0}-{b:.0} s ({current_txt})",
                    p.title
                ),
                window: Window::time(p, a, b),
                mark_every: usize::MAX,
                outlines: true,
            };
            let (size, room) = fig.layout(p, c, 800)?;
            both(
                name,
                size,
                &|r| tracks(r, p, c, &fig, room).map(drop),
                &|r| tracks(r, p, c, &fig, room).map(drop),
            )?;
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

// ---------------------------------------------------------------------------
// Where the data is: ink on a grid of cells, and legends placed off it.

/// Side of an ink cell, pixels.
const CELL: usize = 4;

/// What covers a plot area, on a grid of [`CELL`]-pixel cells: data ("hard":
/// never to be hidden) and reference marks ("soft": commanded values, fan
/// outlines, better left visible). Pixel coordinates from the plot area's top
/// left corner.
#[derive(Debug, Clone)]
pub(crate) struct Ink {
    cols: usize,
    rows: usize,
    hard: Vec<bool>,
    soft: Vec<bool>,
}

impl Ink {
    /// An empty plot area of `w` x `h` pixels.
    pub fn new((w, h): (u32, u32)) -> Ink {
        let cols = (w as usize).div_ceil(CELL).max(1);
        let rows = (h as usize).div_ceil(CELL).max(1);
        Ink {
            cols,
            rows,
            hard: vec![false; cols * rows],
            soft: vec![false; cols * rows],
        }
    }

    fn mark(&mut self, x: f64, y: f64, hard: bool) {
        if !(x >= 0.0 && y >= 0.0) {
            return;
        }
        let (cx, cy) = (x as usize / CELL, y as usize / CELL);
        if cx >= self.cols || cy >= self.rows {
            return;
        }
        let k = cy * self.cols + cx;
        if hard {
            self.hard[k] = true;
        } else {
            self.soft[k] = true;
        }
    }

    /// A filled rectangle, corners in pixels.
    pub fn rect(&mut self, (x0, y0): (f64, f64), (x1, y1): (f64, f64), hard: bool) {
        let (x0, x1) = (x0.min(x1).max(0.0), x0.max(x1));
        let (y0, y1) = (y0.min(y1).max(0.0), y0.max(y1));
        if !(x1 >= 0.0 && y1 >= 0.0) {
            return;
        }
        let mut y = y0;
        while y <= y1 + 1e-9 {
            let mut x = x0;
            while x <= x1 + 1e-9 {
                self.mark(x, y, hard);
                x += CELL as f64;
            }
            self.mark(x1, y, hard);
            y += CELL as f64;
        }
        let mut x = x0;
        while x <= x1 + 1e-9 {
            self.mark(x, y1, hard);
            x += CELL as f64;
        }
        self.mark(x1, y1, hard);
    }

    /// A marker of radius `r` pixels at `p`.
    pub fn dot(&mut self, p: (f64, f64), r: f64, hard: bool) {
        if p.0.is_finite() && p.1.is_finite() {
            self.rect((p.0 - r, p.1 - r), (p.0 + r, p.1 + r), hard);
        }
    }

    /// A polyline through pixel points; a non-finite point breaks it.
    pub fn line(&mut self, pts: impl IntoIterator<Item = (f64, f64)>, hard: bool) {
        let mut prev: Option<(f64, f64)> = None;
        let limit = 4.0 * (self.cols + self.rows) as f64 * CELL as f64;
        for p in pts {
            if !(p.0.is_finite() && p.1.is_finite()) {
                prev = None;
                continue;
            }
            match prev {
                None => self.mark(p.0, p.1, hard),
                Some(q) => {
                    let (dx, dy) = (p.0 - q.0, p.1 - q.1);
                    let len = dx.hypot(dy).min(limit);
                    let n = (len / (CELL as f64 / 2.0)).ceil().max(1.0) as usize;
                    for k in 1..=n {
                        let f = k as f64 / n as f64;
                        self.mark(q.0 + f * dx, q.1 + f * dy, hard);
                    }
                }
            }
            prev = Some(p);
        }
    }

    /// Cells of hard and of soft ink under a box, top left `at`, `size` pixels.
    pub fn count(&self, at: (i32, i32), size: (i32, i32)) -> (usize, usize) {
        let cx0 = (at.0.max(0) as usize) / CELL;
        let cy0 = (at.1.max(0) as usize) / CELL;
        let cx1 = (((at.0 + size.0).max(0) as usize).div_ceil(CELL)).min(self.cols);
        let cy1 = (((at.1 + size.1).max(0) as usize).div_ceil(CELL)).min(self.rows);
        let (mut hard, mut soft) = (0, 0);
        for cy in cy0..cy1 {
            for cx in cx0..cx1 {
                let k = cy * self.cols + cx;
                hard += self.hard[k] as usize;
                soft += self.soft[k] as usize;
            }
        }
        (hard, soft)
    }
}

/// Data coordinates to pixels of a plot area (from its top left corner).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Frame {
    x: (f64, f64),
    y: (f64, f64),
    /// Plot area size, pixels.
    pub size: (u32, u32),
}

impl Frame {
    /// The frame of a plot area of `size` pixels over `x` and `y`.
    pub fn new(x: &Range<f64>, y: &Range<f64>, size: (u32, u32)) -> Frame {
        Frame {
            x: (x.start, x.end),
            y: (y.start, y.end),
            size,
        }
    }

    /// The frame of a built chart.
    pub fn of<DB: DrawingBackend>(
        chart: &XyChart<'_, DB>,
        x: &Range<f64>,
        y: &Range<f64>,
    ) -> Frame {
        Frame::new(x, y, chart.plotting_area().dim_in_pixel())
    }

    /// Pixel position of a data point.
    pub fn px(&self, (x, y): (f64, f64)) -> (f64, f64) {
        let w = self.size.0.saturating_sub(1).max(1) as f64;
        let h = self.size.1.saturating_sub(1).max(1) as f64;
        let dx = (self.x.1 - self.x.0).max(f64::MIN_POSITIVE);
        let dy = (self.y.1 - self.y.0).max(f64::MIN_POSITIVE);
        ((x - self.x.0) / dx * w, (self.y.1 - y) / dy * h)
    }

    /// Marks a polyline of data points.
    pub fn line(&self, ink: &mut Ink, pts: impl IntoIterator<Item = (f64, f64)>, hard: bool) {
        ink.line(pts.into_iter().map(|p| self.px(p)), hard);
    }

    /// Marks markers of radius `r` pixels at data points.
    pub fn dots(&self, ink: &mut Ink, pts: impl IntoIterator<Item = (f64, f64)>, r: f64) {
        for p in pts {
            ink.dot(self.px(p), r, true);
        }
    }
}

/// Gap between a legend and the plot area's edge, pixels.
const LEGEND_INSET: i32 = 8;

/// Where a legend of `size` pixels goes in a plot area of `area` pixels, as
/// the top left corner of its box: the first of the corners and the middles
/// of the edges (upper right, upper left, lower right, lower left, middle
/// right, ...) whose box covers no ink at all; else the free place nearest an
/// edge, on an 8-pixel grid; else the corner or middle that covers no data and
/// the fewest reference marks. None when every place covers data (or the
/// legend does not fit), for the caller to put it outside the plot area.
pub(crate) fn place(ink: &Ink, area: (u32, u32), size: (i32, i32)) -> Option<(i32, i32)> {
    let (w, h) = (area.0 as i32, area.1 as i32);
    let (bw, bh) = size;
    let m = LEGEND_INSET;
    if bw + 2 * m > w || bh + 2 * m > h {
        return None;
    }
    let sums = InkSums::new(ink);
    let cost = |at: (i32, i32)| sums.count((at.0 - 2, at.1 - 2), (bw + 4, bh + 4));
    let (left, right, mid_x) = (m, w - m - bw, (w - bw) / 2);
    let (top, bottom, mid_y) = (m, h - m - bh, (h - bh) / 2);
    let anchors = [
        (right, top),
        (left, top),
        (right, bottom),
        (left, bottom),
        (right, mid_y),
        (left, mid_y),
        (mid_x, top),
        (mid_x, bottom),
    ];
    if let Some(&at) = anchors.iter().find(|&&at| cost(at) == (0, 0)) {
        return Some(at);
    }
    let from_edge = |(x, y): (i32, i32)| (x - left).min(right - x) + (y - top).min(bottom - y);
    let free = (0..)
        .map(|k| top + 8 * k)
        .take_while(|&y| y <= bottom)
        .flat_map(|y| {
            (0..)
                .map(move |k| right - 8 * k)
                .take_while(move |&x| x >= left)
                .map(move |x| (x, y))
        })
        .filter(|&at| cost(at) == (0, 0))
        .min_by_key(|&at| from_edge(at));
    if free.is_some() {
        return free;
    }
    anchors
        .iter()
        .map(|&at| (at, cost(at)))
        .filter(|(_, (hard, _))| *hard == 0)
        .min_by_key(|(_, (_, soft))| *soft)
        .map(|(at, _)| at)
}

/// Summed-area tables of an [`Ink`], for counting cells under many boxes.
struct InkSums {
    cols: usize,
    rows: usize,
    hard: Vec<u32>,
    soft: Vec<u32>,
}

impl InkSums {
    fn new(ink: &Ink) -> InkSums {
        let (cols, rows) = (ink.cols, ink.rows);
        let mut hard = vec![0u32; (cols + 1) * (rows + 1)];
        let mut soft = vec![0u32; (cols + 1) * (rows + 1)];
        for y in 0..rows {
            for x in 0..cols {
                let k = y * cols + x;
                let at = (y + 1) * (cols + 1) + x + 1;
                let (up, left, diag) = (at - (cols + 1), at - 1, at - cols - 2);
                hard[at] = ink.hard[k] as u32 + hard[up] + hard[left] - hard[diag];
                soft[at] = ink.soft[k] as u32 + soft[up] + soft[left] - soft[diag];
            }
        }
        InkSums {
            cols,
            rows,
            hard,
            soft,
        }
    }

    /// As [`Ink::count`].
    fn count(&self, at: (i32, i32), size: (i32, i32)) -> (usize, usize) {
        let cx0 = ((at.0.max(0) as usize) / CELL).min(self.cols);
        let cy0 = ((at.1.max(0) as usize) / CELL).min(self.rows);
        let cx1 = (((at.0 + size.0).max(0) as usize).div_ceil(CELL)).min(self.cols);
        let cy1 = (((at.1 + size.1).max(0) as usize).div_ceil(CELL)).min(self.rows);
        if cx1 <= cx0 || cy1 <= cy0 {
            return (0, 0);
        }
        let w = self.cols + 1;
        let sum = |t: &[u32]| {
            (t[cy1 * w + cx1] + t[cy0 * w + cx0] - t[cy0 * w + cx1] - t[cy1 * w + cx0]) as usize
        };
        (sum(&self.hard), sum(&self.soft))
    }
}

/// How a legend entry is drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) enum Mark {
    /// A line of this width.
    Line(RGBColor, u32),
    /// A dashed line.
    Dashed(RGBColor),
    /// A filled dot of this radius.
    Dot(RGBColor, i32),
    /// A ring of this radius.
    Ring(RGBColor, i32),
    /// A cross.
    Cross(RGBColor),
    /// A filled triangle.
    Triangle(RGBColor),
}

/// A legend: entries of a mark and a label in a framed, translucent box.
#[derive(Debug, Clone)]
pub(crate) struct Legend {
    /// Entries, top to bottom.
    pub entries: Vec<(String, Mark)>,
    /// Label size, pixels.
    pub font_px: u32,
}

/// Room for a legend mark, pixels.
const MARK_W: i32 = 22;
/// Padding inside a legend box, pixels.
const LEGEND_PAD: i32 = 6;

impl Legend {
    pub fn new(font_px: u32) -> Legend {
        Legend {
            entries: Vec::new(),
            font_px,
        }
    }

    pub fn add(&mut self, label: impl Into<String>, mark: Mark) {
        self.entries.push((label.into(), mark));
    }

    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }

    fn row_h(&self) -> i32 {
        self.font_px as i32 + 6
    }

    fn text_w(&self, s: &str) -> i32 {
        text_width(s, self.font_px) as i32
    }

    fn mark_w(_: &Mark) -> i32 {
        MARK_W + 6
    }

    /// Size of the box, pixels.
    pub fn size(&self) -> (i32, i32) {
        let w = self
            .entries
            .iter()
            .map(|(s, m)| Legend::mark_w(m) + self.text_w(s))
            .max()
            .unwrap_or(0);
        (
            w + 2 * LEGEND_PAD,
            self.entries.len() as i32 * self.row_h() + 2 * LEGEND_PAD - 4,
        )
    }

    /// Draws the box with its top left corner at `at`, pixels of `area`.
    pub fn draw<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        at: (i32, i32),
    ) -> PlotResult
    where
        DB::ErrorType: 'static,
    {
        if self.is_empty() {
            return Ok(());
        }
        let (w, h) = self.size();
        area.draw(&Rectangle::new(
            [at, (at.0 + w, at.1 + h)],
            WHITE.mix(0.85).filled(),
        ))?;
        area.draw(&Rectangle::new([at, (at.0 + w, at.1 + h)], BLACK))?;
        for (k, (label, mark)) in self.entries.iter().enumerate() {
            let cy = at.1 + LEGEND_PAD - 2 + k as i32 * self.row_h() + self.row_h() / 2;
            let x = at.0 + LEGEND_PAD;
            self.draw_entry(area, (x, cy), label, mark)?;
        }
        Ok(())
    }

    fn draw_entry<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        (x, cy): (i32, i32),
        label: &str,
        mark: &Mark,
    ) -> PlotResult
    where
        DB::ErrorType: 'static,
    {
        let mid = (x + MARK_W / 2, cy);
        match *mark {
            Mark::Line(c, w) => {
                area.draw(&PathElement::new(
                    vec![(x, cy), (x + MARK_W, cy)],
                    c.stroke_width(w),
                ))?;
            }
            Mark::Dashed(c) => {
                for (a, b) in [(0, 8), (13, MARK_W)] {
                    area.draw(&PathElement::new(
                        vec![(x + a, cy), (x + b, cy)],
                        c.stroke_width(1),
                    ))?;
                }
            }
            Mark::Dot(c, r) => {
                area.draw(&Circle::new(mid, r, c.filled()))?;
            }
            Mark::Ring(c, r) => {
                area.draw(&Circle::new(mid, r, c.stroke_width(2)))?;
            }
            Mark::Cross(c) => {
                area.draw(&Cross::new(mid, 4, c.stroke_width(2)))?;
            }
            Mark::Triangle(c) => {
                area.draw(&TriangleMarker::new(mid, 5, c.filled()))?;
            }
        }
        let style = ("sans-serif", self.font_px)
            .into_font()
            .color(&BLACK)
            .pos(Pos::new(HPos::Left, VPos::Center));
        area.draw_text(label, &style, (x + Legend::mark_w(mark), cy))?;
        Ok(())
    }

    /// Height of the entries laid out in rows no wider than `max_w` pixels.
    pub fn row_layout_height(&self, max_w: i32) -> i32 {
        self.row_layout(max_w)
            .last()
            .map_or(0, |p| p.1 + self.row_h())
    }

    fn row_layout(&self, max_w: i32) -> Vec<(i32, i32)> {
        let (mut x, mut y) = (0, 0);
        let mut at = Vec::new();
        for (s, m) in &self.entries {
            let w = Legend::mark_w(m) + self.text_w(s) + 18;
            if x > 0 && x + w > max_w {
                x = 0;
                y += self.row_h();
            }
            at.push((x, y));
            x += w;
        }
        at
    }

    /// Draws the entries side by side in rows (no box) from `at`, no wider
    /// than `max_w` pixels: a figure-wide legend in a header.
    pub fn draw_rows<DB: DrawingBackend>(
        &self,
        area: &DrawingArea<DB, Shift>,
        at: (i32, i32),
        max_w: i32,
    ) -> PlotResult
    where
        DB::ErrorType: 'static,
    {
        for ((label, mark), (x, y)) in self.entries.iter().zip(self.row_layout(max_w)) {
            self.draw_entry(area, (at.0 + x, at.1 + y + self.row_h() / 2), label, mark)?;
        }
        Ok(())
    }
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

/// Room between the caption and the top of a chart, pixels.
const CAPTION_GAP: u32 = 4;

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

/// Where a legend is drawn: an area in pixels and the box's top left corner.
pub(crate) struct LegendSpot<DB: DrawingBackend> {
    area: DrawingArea<DB, Shift>,
    at: (i32, i32),
}

impl<DB: DrawingBackend> LegendSpot<DB>
where
    DB::ErrorType: 'static,
{
    /// Draws `legend` here.
    pub fn draw(&self, legend: &Legend) -> PlotResult {
        legend.draw(&self.area, self.at)
    }
}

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

fn build<'a, DB: DrawingBackend>(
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

/// A built chart and where its legend goes (None for an empty legend).
pub(crate) type ChartAndLegend<'a, DB> = (XyChart<'a, DB>, Option<LegendSpot<DB>>);

/// A figure's size in pixels and, when its legend goes beside the map, the
/// map's width.
type MapLayout = ((u32, u32), Option<u32>);

/// A panel in the house style with its legend where the data is not.
///
/// The caption is drawn, the chart built, `ink` marks what the data will
/// cover (in the frame of the plot area), and the legend goes to the free
/// corner or edge of [`place`]; with none free, the plot area is narrowed and
/// the legend put to its right. Returns the chart and where to draw the
/// legend (None for an empty legend) once the series are drawn.
pub(crate) fn chart_with_legend<'a, DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    s: &PanelStyle,
    caption: &str,
    x: Range<f64>,
    y: Range<f64>,
    legend: &Legend,
    ink: &dyn Fn(&Frame, &mut Ink),
) -> Result<ChartAndLegend<'a, DB>, Box<dyn Error>>
where
    DB::ErrorType: 'static,
{
    let body = captioned(area, caption, s.caption_px, s.margin)?;
    let top_margin = if caption.is_empty() {
        s.margin
    } else {
        CAPTION_GAP
    };
    let chart = build(&body, s, &x, &y, top_margin)?;
    if legend.is_empty() {
        return Ok((chart, None));
    }
    let frame = Frame::of(&chart, &x, &y);
    let mut marks = Ink::new(frame.size);
    ink(&frame, &mut marks);
    let size = legend.size();
    if let Some(at) = place(&marks, frame.size, size) {
        let spot = LegendSpot {
            area: chart.plotting_area().strip_coord_spec(),
            at,
        };
        return Ok((chart, Some(spot)));
    }
    // No free corner: the legend to the right of a narrower plot area.
    let (w, _) = body.dim_in_pixel();
    let keep = (w as i32 - size.0 - 6).max(w as i32 / 2);
    let (left, right) = body.split_horizontally(keep);
    let chart = build(&left, s, &x, &y, top_margin)?;
    let top = chart.plotting_area().get_base_pixel().1 - right.get_base_pixel().1;
    let spot = LegendSpot {
        area: right,
        at: (0, top),
    };
    Ok((chart, Some(spot)))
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
fn commanded(what: &str, values: &[f64], unit: &str) -> String {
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

// ---------------------------------------------------------------------------
// Tracks, rendezvous and close-ups.

/// A map figure: tracks in a window of space and time.
struct TrackFigure {
    title: String,
    window: Window,
    /// A dot every this many samples.
    mark_every: usize,
    /// Hull outlines along the headings and the mean crab angles (close-ups).
    outlines: bool,
}

/// Extra width for a legend put beside a map, pixels.
const ROOM_GAP: u32 = 16;

impl TrackFigure {
    /// The figure's size for a map `long` pixels on its long side, and the
    /// width of the map part when the legend cannot go on the map without
    /// covering a track, a waypoint or a label (it then goes beside it).
    fn layout(
        &self,
        p: &PlotInput<'_>,
        c: &Colours,
        long: u32,
    ) -> Result<MapLayout, Box<dyn Error>> {
        let size = self.window.size(long);
        let mut buf = vec![0u8; size.0 as usize * size.1 as usize * 3];
        let fits = {
            let root = BitMapBackend::with_buffer(&mut buf, size).into_drawing_area();
            tracks_layout(&root, p, c, self, None)?.fits
        };
        if fits {
            return Ok((size, None));
        }
        let (lw, _) = track_legend(p, c, self).size();
        Ok(((size.0 + lw as u32 + ROOM_GAP, size.1), Some(size.0)))
    }
}

/// Mean heading minus course over ground in a window, degrees, per vehicle.
fn crab_angles(p: &PlotInput<'_>, w: &Window) -> Vec<Option<f64>> {
    p.series
        .iter()
        .map(|s| {
            let idx: Vec<usize> = (0..s.t.len())
                .filter(|&k| s.t[k] >= w.t.0 && s.t[k] <= w.t.1)
                .collect();
            if idx.len() <= 2 {
                return None;
            }
            let mut sum = 0.0;
            for w2 in idx.windows(2) {
                let (a, b) = (w2[0], w2[1]);
                let course = (s.y[b] - s.y[a]).atan2(s.x[b] - s.x[a]);
                sum += ssa(s.psi[a] - course);
            }
            Some(rad_to_deg(sum / (idx.len() - 1) as f64))
        })
        .collect()
}

fn track_legend(p: &PlotInput<'_>, c: &Colours, f: &TrackFigure) -> Legend {
    let mut legend = Legend::new(14);
    if f.outlines && !c.grouped {
        for ((s, crab), colour) in p.series.iter().zip(crab_angles(p, &f.window)).zip(&c.of) {
            let label = match crab {
                Some(a) => format!("{}: mean heading - course {a:+.1} deg", s.name),
                None => s.name.clone(),
            };
            legend.add(label, Mark::Line(*colour, 3));
        }
    } else {
        for (label, colour) in &c.groups {
            legend.add(label.clone(), Mark::Line(*colour, 3));
        }
    }
    legend
}

/// A track's points in the window, (east, north).
fn track_points(s: &Series, w: &Window) -> Vec<(f64, f64)> {
    (0..s.t.len())
        .filter(|&k| s.t[k] >= w.t.0 && s.t[k] <= w.t.1)
        .map(|k| (s.y[k], s.x[k]))
        .collect()
}

/// The vehicle outline (a triangle along the heading) at sample `k`, `len` m long.
fn hull(s: &Series, k: usize, len: f64) -> Vec<(f64, f64)> {
    let (x, y, psi) = (s.x[k], s.y[k], s.psi[k]);
    let (sn, cs) = psi.sin_cos();
    vec![
        (y + len * sn, x + len * cs),
        (
            y - 0.5 * len * sn - 0.25 * len * cs,
            x - 0.5 * len * cs + 0.25 * len * sn,
        ),
        (
            y - 0.5 * len * sn + 0.25 * len * cs,
            x - 0.5 * len * cs - 0.25 * len * sn,
        ),
    ]
}

/// Samples at which a close-up draws a hull: about eight over the window.
fn hull_samples(s: &Series, w: &Window) -> Vec<usize> {
    let idx: Vec<usize> = (0..s.t.len())
        .filter(|&k| s.t[k] >= w.t.0 && s.t[k] <= w.t.1)
        .collect();
    let every = (idx.len() / 8).max(1);
    idx.into_iter().step_by(every).collect()
}

/// Font of the waypoint labels, pixels.
const WP_FONT: u32 = 14;

/// Where a waypoint's label goes: the first of eight places around its mark
/// (right, upper right, lower right, above, below, left, ...) that covers the
/// least data and stays inside the plot area. Pixels, the label's top left.
fn label_spot(ink: &Ink, area: (u32, u32), at: (f64, f64), size: (u32, u32)) -> (i32, i32) {
    let (x, y) = (at.0 as i32, at.1 as i32);
    let (tw, th) = (size.0 as i32, size.1 as i32);
    let (r, d) = (10, 7);
    let spots = [
        (x + r, y - th / 2),
        (x + d, y - d - th),
        (x + d, y + d),
        (x - tw / 2, y - r - th),
        (x - tw / 2, y + r),
        (x - r - tw, y - th / 2),
        (x - d - tw, y - d - th),
        (x - d - tw, y + d),
    ];
    let inside = |s: &(i32, i32)| {
        s.0 >= 0 && s.1 >= 0 && s.0 + tw <= area.0 as i32 && s.1 + th <= area.1 as i32
    };
    spots
        .iter()
        .map(|s| {
            (
                *s,
                (
                    !inside(s),
                    ink.count((s.0 - 1, s.1 - 1), (tw + 2, th + 2)).0,
                ),
            )
        })
        .min_by_key(|(_, cost)| *cost)
        .map_or((x + r, y - th / 2), |(s, _)| s)
}

/// What a map figure places before drawing: waypoint labels and the legend.
struct TrackLayout<'c, DB: DrawingBackend> {
    chart: XyChart<'c, DB>,
    legend: Legend,
    /// Waypoint labels: text and top left pixel in the plot area.
    labels: Vec<(String, (i32, i32))>,
    /// Where the legend goes.
    spot: LegendSpot<DB>,
    /// Whether the legend found a free place on the map.
    fits: bool,
}

fn tracks_layout<'c, DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    p: &PlotInput<'_>,
    c: &Colours,
    f: &TrackFigure,
    room: Option<u32>,
) -> Result<TrackLayout<'c, DB>, Box<dyn Error>>
where
    DB::ErrorType: 'static,
{
    let w = &f.window;
    let s = PanelStyle {
        caption_px: 20,
        margin: 15,
        x_label: 45,
        y_label: 60,
    };
    let body = captioned(root, &f.title, s.caption_px, s.margin)?;
    let (map, side) = match room {
        Some(width) => {
            let (a, b) = body.split_horizontally(width as i32);
            (a, Some(b))
        }
        None => (body, None),
    };
    let (x, y) = (w.east.0..w.east.1, w.north.0..w.north.1);
    let chart: XyChart<'c, DB> = build(&map, &s, &x, &y, CAPTION_GAP)?;
    let frame = Frame::of(&chart, &x, &y);
    let mut ink = Ink::new(frame.size);
    let big = p.series.len() > BIG_FLEET;
    for (i, sr) in p.series.iter().enumerate() {
        let pts = track_points(sr, w);
        let leads = p.commands.get(i).is_none_or(|c| c.is_none());
        let width = if leads && !big { 3.0 } else { 1.0 };
        frame.line(&mut ink, pts.iter().copied(), true);
        if width > 1.0 {
            // The leader's wide track.
            for q in &pts {
                ink.dot(frame.px(*q), width, true);
            }
        }
        if let Some(q) = pts.first().filter(|_| !big) {
            ink.dot(frame.px(*q), 7.0, true);
        }
        if f.outlines {
            let span = (w.east.1 - w.east.0).max(w.north.1 - w.north.0);
            for k in hull_samples(sr, w) {
                let h = hull(sr, k, span / 25.0);
                frame.line(&mut ink, [h[0], h[1], h[2], h[0]], true);
                let centre = (
                    (h[0].0 + h[1].0 + h[2].0) / 3.0,
                    (h[0].1 + h[1].1 + h[2].1) / 3.0,
                );
                frame.line(&mut ink, [h[0], centre, h[1], centre, h[2]], true);
            }
        }
    }
    let inside = |wp: &[f64; 2]| x.contains(&wp[1]) && y.contains(&wp[0]);
    // Labels beside the tracks (their own marks left out: a label always
    // touches its mark's cells), then the marks, for the legend to avoid.
    let mut labels = Vec::new();
    for wps in &p.waypoints {
        for (k, wp) in wps.iter().enumerate().filter(|(_, wp)| inside(wp)) {
            let text = format!("WP{}", k + 1);
            let size = text_size(&text, WP_FONT);
            let at = label_spot(&ink, frame.size, frame.px((wp[1], wp[0])), size);
            ink.rect(
                (at.0 as f64, at.1 as f64),
                ((at.0 + size.0 as i32) as f64, (at.1 + size.1 as i32) as f64),
                true,
            );
            labels.push((text, at));
        }
    }
    for wp in p.waypoints.iter().flatten().filter(|wp| inside(wp)) {
        ink.dot(frame.px((wp[1], wp[0])), 7.0, true);
    }
    let legend = track_legend(p, c, f);
    let placed = place(&ink, frame.size, legend.size());
    let fits = placed.is_some();
    let spot = match (side, placed) {
        (Some(side), _) => {
            let top = chart.plotting_area().get_base_pixel().1 - side.get_base_pixel().1;
            LegendSpot {
                area: side,
                at: (ROOM_GAP as i32 / 2, top),
            }
        }
        (None, at) => LegendSpot {
            area: chart.plotting_area().strip_coord_spec(),
            at: at.unwrap_or((LEGEND_INSET, LEGEND_INSET)),
        },
    };
    Ok(TrackLayout {
        chart,
        legend,
        labels,
        spot,
        fits,
    })
}

/// Draws a map figure; returns whether its legend fitted on the map.
/// The ring `ring` of (north, east) points clipped to the window `north` x
/// `east` (Sutherland and Hodgman, "Reentrant polygon clipping", CACM 17(1),
/// 1974: against each of the window's four edges in turn).
fn clip_to_window(ring: &[(f64, f64)], north: (f64, f64), east: (f64, f64)) -> Vec<(f64, f64)> {
    let mut out = ring.to_vec();
    // Each edge as (coordinate, bound, keep the side above the bound).
    for (axis, bound, above) in [
        (0, north.0, true),
        (0, north.1, false),
        (1, east.0, true),
        (1, east.1, false),
    ] {
        let v = |q: (f64, f64)| if axis == 0 { q.0 } else { q.1 };
        let keep = |q: (f64, f64)| if above { v(q) >= bound } else { v(q) <= bound };
        let input = std::mem::take(&mut out);
        for (i, &q) in input.iter().enumerate() {
            let prev = input[(i + input.len() - 1) % input.len()];
            if keep(q) != keep(prev) {
                let t = (bound - v(prev)) / (v(q) - v(prev));
                out.push((prev.0 + t * (q.0 - prev.0), prev.1 + t * (q.1 - prev.1)));
            }
            if keep(q) {
                out.push(q);
            }
        }
        if out.is_empty() {
            break;
        }
    }
    out
}

fn tracks<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    p: &PlotInput<'_>,
    c: &Colours,
    f: &TrackFigure,
    room: Option<u32>,
) -> Result<bool, Box<dyn Error>>
where
    DB::ErrorType: 'static,
{
    let TrackLayout {
        mut chart,
        legend,
        labels,
        spot,
        fits,
    } = tracks_layout(&root, p, c, f, room)?;
    let w = &f.window;
    mesh(&mut chart, "Y, east (m)", "X, north (m)", 14)?;
    let inside = |wp: &[f64; 2]| {
        wp[1] >= w.east.0 && wp[1] <= w.east.1 && wp[0] >= w.north.0 && wp[0] <= w.north.1
    };
    chart.draw_series(
        p.waypoints
            .iter()
            .flatten()
            .filter(|wp| inside(wp))
            .map(|wp| Circle::new((wp[1], wp[0]), 6, BLACK.stroke_width(2))),
    )?;
    // Obstacles, grey, under the tracks, clipped to the window.
    let grey = RGBColor(120, 120, 120);
    for ring in &p.obstacles {
        let clipped = clip_to_window(ring, w.north, w.east);
        if clipped.len() < 3 {
            continue;
        }
        chart.draw_series(std::iter::once(Polygon::new(
            clipped.iter().map(|q| (q.1, q.0)).collect::<Vec<_>>(),
            grey.mix(0.6).filled(),
        )))?;
    }
    let big = p.series.len() > BIG_FLEET;
    // Mission vehicles first, wide and pale underneath, the others narrow on
    // top, so a follower on the leader's track leaves both visible. In a large
    // fleet, whose tracks would bury the leader's, the back ranks first, then
    // the front, the leader last and solid.
    let leads = |i: usize| p.commands.get(i).is_none_or(|c| c.is_none());
    let mut order: Vec<usize> = (0..p.series.len()).collect();
    if big {
        order.sort_by_key(|&i| (leads(i), std::cmp::Reverse(c.group[i])));
    } else {
        order.sort_by_key(|&i| !leads(i));
    }
    for &i in &order {
        let s = &p.series[i];
        let colour = c.of[i];
        let pts = track_points(s, w);
        if pts.is_empty() {
            continue;
        }
        let style = if leads(i) {
            if big {
                colour.stroke_width(2)
            } else {
                colour.mix(0.5).stroke_width(6)
            }
        } else {
            colour
                .mix(if big { 0.6 } else { 1.0 })
                .stroke_width(if big { 1 } else { 2 })
        };
        chart.draw_series(LineSeries::new(pts.iter().copied(), style))?;
        if !big {
            chart.draw_series(
                pts.iter()
                    .step_by(f.mark_every.max(1))
                    .map(|&q| Circle::new(q, 2, colour.filled())),
            )?;
            chart.draw_series(std::iter::once(TriangleMarker::new(
                pts[0],
                7,
                colour.filled(),
            )))?;
        }
    }
    if f.outlines {
        // Vehicle outlines along heading every few seconds, so the crab angle
        // between heading and track shows.
        let span = (w.east.1 - w.east.0).max(w.north.1 - w.north.0);
        for (i, s) in p.series.iter().enumerate() {
            for k in hull_samples(s, w) {
                chart.draw_series(std::iter::once(Polygon::new(
                    hull(s, k, span / 25.0),
                    c.of[i].mix(0.5).filled(),
                )))?;
            }
        }
    }
    let pixels = chart.plotting_area().strip_coord_spec();
    let font = ("sans-serif", WP_FONT).into_font().color(&BLACK);
    for (text, at) in &labels {
        pixels.draw_text(text, &font, *at)?;
    }
    spot.draw(&legend)?;
    Ok(fits)
}

// ---------------------------------------------------------------------------
// Range and bearing.

pub(crate) fn time_axis(p: &PlotInput<'_>) -> (f64, f64) {
    let t1 = p
        .series
        .iter()
        .filter_map(|s| s.t.last().copied())
        .fold(1.0f64, f64::max);
    (0.0, t1)
}

/// The followers drawn in the range and bearing plots, by vehicle index: all
/// of them when each has a colour of its own, else the first
/// [`SERIES_MAX_GROUPED`].
fn shown_followers(p: &PlotInput<'_>, c: &Colours) -> Vec<usize> {
    let max = if c.grouped {
        SERIES_MAX_GROUPED
    } else {
        usize::MAX
    };
    (0..p.series.len())
        .filter(|&i| matches!(p.commands.get(i), Some(Some(_))))
        .take(max)
        .collect()
}

/// The colour of the `k`-th shown follower, vehicle `i`: its own when vehicles
/// have their own colours, else one of the palette's in turn.
fn series_colour(c: &Colours, k: usize, i: usize) -> RGBColor {
    if c.grouped { color(1 + k) } else { c.of[i] }
}

/// "(the first 6 of 999 followers)" when not all followers are shown.
fn shown_note(p: &PlotInput<'_>, shown: &[usize]) -> String {
    let n = p.commands.iter().filter(|c| c.is_some()).count();
    if shown.len() < n {
        format!(" (the first {} of {n} followers)", shown.len())
    } else {
        String::new()
    }
}

/// The panels of the range plot: the whole run, and a close-up after the
/// followers have converged when that shows something the first panel does
/// not. With followers that start converged (or a close-up hardly narrower)
/// there is one panel, its range fitted to the data.
#[derive(Debug, Clone, PartialEq)]
struct RangePlan {
    /// Range limits of the main panel, m.
    full: (f64, f64),
    /// Whether every follower drawn was converged from its first sample.
    converged_from_start: bool,
    /// Start time and range limits of the close-up.
    closeup: Option<(f64, (f64, f64))>,
}

impl RangePlan {
    fn new(p: &PlotInput<'_>, c: &Colours) -> RangePlan {
        let shown = shown_followers(p, c);
        let commands: Vec<f64> = shown
            .iter()
            .filter_map(|&i| p.commands[i].map(|c| c.0))
            .collect();
        let t_first = shown
            .iter()
            .filter_map(|&i| p.series[i].t.first().copied())
            .fold(f64::INFINITY, f64::min);
        let t_conv: Vec<f64> = shown
            .iter()
            .filter_map(|&i| {
                p.summary
                    .followers
                    .iter()
                    .find(|f| f.name == p.series[i].name)
                    .and_then(|f| f.time_to_converge_s)
            })
            .collect();
        let span_from = |t_from: f64| {
            let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
            for &i in &shown {
                let s = &p.series[i];
                for (&t, &r) in s.t.iter().zip(&s.range) {
                    if r.is_finite() && t >= t_from {
                        lo = lo.min(r);
                        hi = hi.max(r);
                    }
                }
            }
            for &r in &commands {
                lo = lo.min(r);
                hi = hi.max(r);
            }
            lo.is_finite().then_some((lo, hi))
        };
        let fitted = |(lo, hi): (f64, f64)| {
            let pad = 0.1 * (hi - lo).max(0.05);
            (lo - pad, hi + pad)
        };
        let Some(all) = span_from(f64::NEG_INFINITY) else {
            return RangePlan {
                full: (0.0, 1.0),
                converged_from_start: false,
                closeup: None,
            };
        };
        let full = (0.0, all.1.max(1.0) * 1.08);
        let converged_from_start =
            !t_conv.is_empty() && t_conv.iter().all(|&t| t <= t_first + 1e-9);
        if converged_from_start {
            return RangePlan {
                full: fitted(all),
                converged_from_start,
                closeup: None,
            };
        }
        let t_conv = t_conv.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let after = if t_conv.is_finite() {
            span_from(t_conv)
        } else {
            None
        };
        let closeup = after
            .map(fitted)
            .filter(|a| a.1 - a.0 < 0.8 * (full.1 - full.0))
            .map(|a| (t_conv, a));
        RangePlan {
            full,
            converged_from_start,
            closeup,
        }
    }
}

fn range<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    p: &PlotInput<'_>,
    c: &Colours,
    plan: &RangePlan,
) -> PlotResult
where
    DB::ErrorType: 'static,
{
    let shown = shown_followers(p, c);
    let mut title = format!(
        "{}: range between follower and target{}",
        p.title,
        shown_note(p, &shown)
    );
    if plan.converged_from_start {
        title.push_str(", converged from the start");
    }
    match plan.closeup {
        Some((t_conv, ylim)) => {
            let (top, bottom) = root.split_vertically(root.dim_in_pixel().1 * 11 / 20);
            range_panel(top, p, c, plan.full, &title, 0.0, true)?;
            // Close-up after convergence, where the dips at the turns show.
            let note = if shown.len() > 1 {
                ", colours as above"
            } else {
                ""
            };
            let title = format!("after convergence (t >= {} s){note}", num(t_conv, 1));
            range_panel(bottom, p, c, ylim, &title, t_conv, false)
        }
        None => range_panel(root, p, c, plan.full, &title, 0.0, true),
    }
}

fn range_panel<DB: DrawingBackend>(
    area: DrawingArea<DB, Shift>,
    p: &PlotInput<'_>,
    c: &Colours,
    ylim: (f64, f64),
    title: &str,
    t_from: f64,
    with_legend: bool,
) -> PlotResult
where
    DB::ErrorType: 'static,
{
    let (t0, t1) = time_axis(p);
    let t0 = t0.max(t_from);
    let shown = shown_followers(p, c);
    let pts = |i: usize| {
        let s = &p.series[i];
        s.t.iter()
            .zip(&s.range)
            .filter(|(t, _)| **t >= t_from)
            .map(|(&t, &r)| (t, r))
    };
    let commands: Vec<f64> = shown
        .iter()
        .filter_map(|&i| p.commands[i].map(|c| c.0))
        .collect();
    let mut legend = Legend::new(14);
    if with_legend {
        for (k, &i) in shown.iter().enumerate() {
            let name = &p.series[i].name;
            legend.add(
                format!("{name} range"),
                Mark::Line(series_colour(c, k, i), 3),
            );
        }
        if !commands.is_empty() {
            legend.add(commanded("range", &commands, "m"), Mark::Dashed(BLACK));
        }
    }
    let ink = |f: &Frame, ink: &mut Ink| {
        for &i in &shown {
            f.line(ink, pts(i), true);
        }
        for &r in &commands {
            f.line(ink, [(t0, r), (t1, r)], false);
        }
    };
    let (mut chart, spot) =
        chart_with_legend(&area, &PANEL, title, t0..t1, ylim.0..ylim.1, &legend, &ink)?;
    mesh(&mut chart, "time (s)", "range (m)", 14)?;
    for (k, &i) in shown.iter().enumerate() {
        chart.draw_series(LineSeries::new(
            pts(i),
            series_colour(c, k, i).stroke_width(2),
        ))?;
    }
    for &r in &commands {
        reference_line(&mut chart, (t0, t1), r, BLACK)?;
    }
    if let Some(spot) = spot {
        spot.draw(&legend)?;
    }
    Ok(())
}

fn bearing<DB: DrawingBackend>(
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
pub(crate) fn turn_window(p: &PlotInput<'_>) -> Option<(f64, f64)> {
    let times = &p.summary.waypoints.first()?.reached_s;
    let t = *times.get(1).or(times.first())?;
    Some(((t - 10.0).max(0.0), t + 30.0))
}

// ---------------------------------------------------------------------------
// The fleet.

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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::metrics::{FollowerSummary, WaypointLog};
    use crate::sim::StopReason;

    /// CIELAB of an sRGB colour (D65).
    fn lab(c: RGBColor) -> [f64; 3] {
        let lin = |u: u8| {
            let u = u as f64 / 255.0;
            if u > 0.04045 {
                ((u + 0.055) / 1.055).powf(2.4)
            } else {
                u / 12.92
            }
        };
        let (r, g, b) = (lin(c.0), lin(c.1), lin(c.2));
        let x = (0.4124 * r + 0.3576 * g + 0.1805 * b) / 0.95047;
        let y = 0.2126 * r + 0.7152 * g + 0.0722 * b;
        let z = (0.0193 * r + 0.1192 * g + 0.9505 * b) / 1.08883;
        let f = |t: f64| {
            if t > 0.008856 {
                t.cbrt()
            } else {
                7.787 * t + 16.0 / 116.0
            }
        };
        let (fx, fy, fz) = (f(x), f(y), f(z));
        [116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz)]
    }

    fn delta_e(a: RGBColor, b: RGBColor) -> f64 {
        let (a, b) = (lab(a), lab(b));
        ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
    }

    fn names(n: usize) -> Vec<String> {
        std::iter::once("leader".to_string())
            .chain((1..n).map(|i| format!("f{i}")))
            .collect()
    }

    #[test]
    fn palette_gives_up_to_twelve_vehicles_distinct_colours() {
        for (i, &a) in PALETTE.iter().enumerate() {
            assert!(lab(a)[0] <= 70.0, "colour {i} too light to read on white");
            for (j, &b) in PALETTE.iter().enumerate().skip(i + 1) {
                let d = delta_e(a, b);
                assert!(d >= 30.0, "colours {i} and {j} are only {d:.1} apart");
            }
        }
        // The old fault: the leader and the 6th follower, the 1st and the 7th.
        for n in 1..=PALETTE.len() {
            let chain: Vec<Option<usize>> = (0..n).map(|i| i.checked_sub(1)).collect();
            let c = Colours::new(&names(n), &chain);
            assert!(!c.grouped);
            assert_eq!(c.groups.len(), n);
            for i in 0..n {
                for j in i + 1..n {
                    assert_ne!(c.of[i], c.of[j], "{n} vehicles: {i} and {j} share a colour");
                }
            }
        }
    }

    #[test]
    fn a_large_fleet_is_coloured_by_rank_with_a_legend_entry_a_group() {
        // A leader, 36 column heads in a chain, each heading a column of 27.
        let n = 1000;
        let mut targets = vec![None; n];
        for (i, t) in targets.iter_mut().enumerate().skip(1) {
            *t = Some(if i <= 36 { i - 1 } else { i - 36 });
        }
        let c = Colours::new(&names(n), &targets);
        assert!(c.grouped);
        assert!(c.groups.len() <= 1 + RANK_RAMP.len(), "{:?}", c.groups);
        assert_eq!(c.groups[0], ("leader".to_string(), PALETTE[0]));
        assert_eq!(c.group[0], 0);
        let total: usize = c.groups[1..]
            .iter()
            .map(|(l, _)| l.split(' ').next().unwrap().parse::<usize>().unwrap())
            .sum();
        assert_eq!(total, n - 1, "{:?}", c.groups);
        for i in 0..c.groups.len() {
            for j in i + 1..c.groups.len() {
                assert!(
                    delta_e(c.groups[i].1, c.groups[j].1) >= 20.0,
                    "groups {i}, {j}"
                );
            }
        }
        // Front to back: a follower's group is never before its target's.
        for (i, t) in targets.iter().enumerate() {
            if let Some(t) = t {
                assert!(c.group[i] >= c.group[*t]);
            }
        }
        assert!(
            c.groups[1].0.contains("followers, ranks 1-"),
            "{:?}",
            c.groups[1]
        );
    }

    #[test]
    fn followers_in_a_follow_loop_get_a_group_of_their_own() {
        let targets: Vec<Option<usize>> = (0..20)
            .map(|i| match i {
                0 => None,
                17 => Some(18),
                18 => Some(19),
                19 => Some(17),
                i => Some(i - 1),
            })
            .collect();
        let r = ranks(&targets);
        assert_eq!(r[0], Some(0));
        assert_eq!(r[16], Some(16));
        assert_eq!(&r[17..], &[None, None, None]);
        let c = Colours::new(&names(20), &targets);
        assert_eq!(
            c.groups.last().unwrap(),
            &("3 in a follow loop".to_string(), LOOP_GREY)
        );
    }

    #[test]
    fn legend_goes_to_a_corner_without_points() {
        let area = (400, 300);
        let mut ink = Ink::new(area);
        // Data across the top right and the middle.
        ink.rect((150.0, 0.0), (400.0, 120.0), true);
        ink.line([(0.0, 150.0), (400.0, 150.0)], true);
        let size = (100, 50);
        let at = place(&ink, area, size).expect("a free corner");
        assert_eq!(ink.count(at, size), (0, 0));
        assert_eq!(
            at,
            (LEGEND_INSET, LEGEND_INSET),
            "the upper left is the first free one"
        );
        // Only the lower right is free.
        ink.rect((0.0, 0.0), (260.0, 300.0), true);
        let at = place(&ink, area, size).unwrap();
        assert_eq!(ink.count(at, size).0, 0);
        assert!(at.0 > 260 && at.1 > 150, "{at:?}");
    }

    #[test]
    fn legend_prefers_a_place_clear_of_reference_lines() {
        let area = (400, 300);
        let mut ink = Ink::new(area);
        // Data along the bottom, a commanded value's line near the top: the
        // legend goes between them rather than over the line.
        ink.rect((0.0, 220.0), (400.0, 300.0), true);
        ink.line([(0.0, 30.0), (400.0, 30.0)], false);
        let size = (100, 50);
        let at = place(&ink, area, size).unwrap();
        assert_eq!(ink.count(at, size), (0, 0), "{at:?}");
    }

    #[test]
    fn legend_goes_outside_when_every_place_holds_data() {
        let area = (400, 300);
        let mut ink = Ink::new(area);
        for k in 0..10 {
            let y = 15.0 + 30.0 * k as f64;
            ink.line([(0.0, y), (400.0, y)], true);
        }
        assert_eq!(place(&ink, area, (100, 50)), None);
        // Nor does a legend larger than the plot area fit.
        assert_eq!(place(&Ink::new(area), area, (500, 50)), None);
    }

    #[test]
    fn waypoint_labels_avoid_the_tracks() {
        let area = (400, 400);
        let mut ink = Ink::new(area);
        // A track through the waypoint, running east from it and up to it.
        ink.line([(200.0, 400.0), (200.0, 200.0), (400.0, 200.0)], true);
        ink.dot((200.0, 200.0), 7.0, true);
        let size = text_size("WP3", WP_FONT);
        let at = label_spot(&ink, area, (200.0, 200.0), size);
        let (h, _) = ink.count(at, (size.0 as i32, size.1 as i32));
        assert_eq!(h, 0, "label at {at:?} covers the track");
        // Kept inside the plot area at its edge.
        let at = label_spot(&Ink::new(area), area, (398.0, 5.0), size);
        assert!(at.0 + size.0 as i32 <= 400 && at.1 >= 0, "{at:?}");
    }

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

    fn follower(name: &str, target: &str, converged_at: Option<f64>) -> FollowerSummary {
        FollowerSummary {
            name: name.into(),
            target: target.into(),
            range_cmd_m: 10.0,
            bearing_cmd_deg: 0.0,
            initial_range_m: 10.0,
            initial_bearing_deg: 0.0,
            converge_tol_m: 0.5,
            time_to_converge_s: converged_at,
            after_convergence: None,
            contact_fraction: 1.0,
            sonar: None,
            modem: None,
        }
    }

    #[test]
    fn obstacles_are_clipped_to_the_window() {
        // A wall across the window whose vertices all lie outside it: the
        // part inside, a rectangle 2 m by 50 m.
        let wall = [(40.0, -60.0), (42.0, -60.0), (42.0, 60.0), (40.0, 60.0)];
        let c = clip_to_window(&wall, (-20.0, 220.0), (-25.0, 25.0));
        let area2: f64 = (0..c.len())
            .map(|i| {
                let (a, b) = (c[i], c[(i + 1) % c.len()]);
                a.0 * b.1 - b.0 * a.1
            })
            .sum();
        assert!((area2.abs() / 2.0 - 100.0).abs() < 1e-9, "{c:?}");
        for q in &c {
            assert!(q.1.abs() <= 25.0 && (40.0..=42.0).contains(&q.0));
        }
        // One wholly outside: nothing.
        assert!(clip_to_window(&wall, (100.0, 200.0), (-25.0, 25.0)).is_empty());
        // One wholly inside: itself.
        let rock = [(10.0, 0.0), (11.0, 1.0), (10.0, 2.0)];
        assert_eq!(
            clip_to_window(&rock, (0.0, 50.0), (-5.0, 5.0)),
            rock.to_vec()
        );
    }

    fn summary(followers: Vec<FollowerSummary>) -> Summary {
        Summary {
            scenario: "test".into(),
            steps: 100,
            dt_s: 1.0,
            last_step_start_s: 99.0,
            end_time_s: 100.0,
            stop_reason: StopReason::TimeLimit,
            vehicles: Vec::new(),
            waypoints: vec![WaypointLog {
                vehicle: "leader".into(),
                reached_s: vec![],
            }],
            followers,
            separation: None,
            modem: None,
            final_states: Vec::new(),
            effort: Vec::new(),
            depth: None,
            timing: None,
            obstacles: None,
        }
    }

    /// A leader and one follower whose range is `range(t)`.
    fn input<'a>(s: &'a Summary, range: impl Fn(f64) -> f64) -> PlotInput<'a> {
        let t: Vec<f64> = (0..100).map(|k| k as f64).collect();
        let leader = Series {
            name: "leader".into(),
            t: t.clone(),
            x: t.clone(),
            y: vec![0.0; 100],
            psi: vec![0.0; 100],
            range: vec![f64::NAN; 100],
            bearing: vec![f64::NAN; 100],
            rudder: vec![0.0; 100],
            rudder_cmd: vec![0.0; 100],
            speed: vec![1.5; 100],
            speed_cmd: vec![1.5; 100],
        };
        let follower = Series {
            name: "follower".into(),
            range: t.iter().map(|&t| range(t)).collect(),
            bearing: vec![0.0; 100],
            ..leader.clone()
        };
        PlotInput {
            title: "test",
            series: vec![leader, follower],
            waypoints: vec![],
            commands: vec![None, Some((10.0, 0.0))],
            current: (0.0, 0.0),
            summary: s,
            fleet: &[],
            obstacles: vec![],
        }
    }

    #[test]
    fn range_closeup_left_out_when_followers_start_converged() {
        let s = summary(vec![follower("follower", "leader", Some(0.0))]);
        let p = input(&s, |t| 10.0 + 2.0 * (t / 10.0).sin());
        let plan = RangePlan::new(&p, &Colours::of_run(&p));
        assert!(plan.converged_from_start);
        assert_eq!(plan.closeup, None);
        // One panel, fitted to the data rather than from zero.
        assert!(plan.full.0 > 7.0 && plan.full.0 < 8.0, "{:?}", plan.full);
        assert!(plan.full.1 > 12.0 && plan.full.1 < 12.5, "{:?}", plan.full);
    }

    #[test]
    fn range_closeup_kept_after_a_rendezvous() {
        let s = summary(vec![follower("follower", "leader", Some(30.0))]);
        let p = input(&s, |t| {
            if t < 30.0 {
                40.0 - t
            } else {
                10.0 + 0.1 * (t / 5.0).sin()
            }
        });
        let plan = RangePlan::new(&p, &Colours::of_run(&p));
        assert!(!plan.converged_from_start);
        assert_eq!(plan.full.0, 0.0);
        let (t, (lo, hi)) = plan.closeup.expect("a close-up");
        assert_eq!(t, 30.0);
        assert!(lo > 9.8 && hi < 10.2, "{lo} {hi}");
    }

    #[test]
    fn range_closeup_left_out_when_no_narrower_than_the_whole() {
        // Converged late, but the range swings as widely afterwards.
        let s = summary(vec![follower("follower", "leader", Some(10.0))]);
        let p = input(&s, |t| {
            if t < 10.0 {
                12.0
            } else {
                10.0 + 10.0 * (t / 7.0).sin()
            }
        });
        let plan = RangePlan::new(&p, &Colours::of_run(&p));
        assert_eq!(plan.closeup, None);
    }

    #[test]
    fn every_plot_is_written_for_a_small_run() {
        let s = summary(vec![follower("follower", "leader", Some(30.0))]);
        let mut p = input(&s, |t| if t < 30.0 { 40.0 - t } else { 10.0 });
        p.waypoints = vec![vec![[50.0, 0.0], [99.0, 0.0]]];
        let dir = tempfile::tempdir().unwrap();
        let written = write_all(dir.path(), &p).unwrap();
        assert_eq!(written, ["tracks", "rendezvous", "range", "bearing"]);
        for n in written {
            assert!(dir.path().join(format!("{n}.svg")).exists());
        }
    }
}
