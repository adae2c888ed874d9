//! Plots of a run as PNG and SVG, after the thesis's figures, a file a figure:
//! the tracks with east horizontal and north vertical (Figs. 7 and 13), the
//! initial rendezvous (Fig. 8) and, for runs with a current, close-ups of a
//! straight leg and a turn that show the vehicles crabbing (Figs. 14-15), all
//! in `tracks`; range and bearing against time (Figs. 9-10, 16-17; `range`,
//! `bearing`); for a fleet, the formation error and separation (`formation`)
//! and each follower's slot error (`slot_errors`). [`write_all`] draws these.
//! The actuators' figure is in `actuators`, the vertical plane's in [`depth`],
//! an FLS follower's in [`sonar`].
//!
//! These figures and the actuators' read the trace through [`Series`], which
//! [`series`] alone makes from the trace rows (the depth and sonar figures
//! read the rows themselves).
//!
//! Also the house style the sweep plots share: the font and label text
//! (`style`), the palette and the colouring of a fleet (`colours`), the panel
//! (`panel`), legends (`legend`) placed where the data is not (`ink`), and the
//! windows of space and time a figure shows (`window`).

use std::error::Error;
use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use crate::metrics::FleetSample;
use crate::run::{Summary, TraceRow};

pub(crate) mod actuators;
mod bearing;
mod colours;
pub mod depth;
#[cfg(test)]
mod fixtures;
mod followers;
mod formation;
mod ink;
mod legend;
mod map;
mod panel;
mod range;
mod slot_errors;
pub mod sonar;
mod style;
mod tracks;
mod window;

pub(crate) use colours::color;
pub(crate) use legend::{Legend, Mark};
pub(crate) use panel::mesh;
pub(crate) use style::{register_font, text_width};

use bearing::bearing;
use colours::Colours;
use formation::formation;
use range::{RangePlan, range};
use slot_errors::slot_errors;
use style::draw_png_svg;
use tracks::{TrackFigure, tracks};
use window::{Window, straight_window, turn_window};

type PlotResult = Result<(), Box<dyn Error>>;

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

#[cfg(test)]
mod tests {
    use super::fixtures::{follower, input, summary};
    use super::*;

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
