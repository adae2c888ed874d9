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
//! Every figure reads the run's record through [`Series`], which [`series`]
//! alone makes from it (by the record's column names).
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
use crate::record::Table;
use crate::run::Summary;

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
    /// Range of the detection the estimator used, m (NaN for none).
    pub range_meas: Vec<f64>,
    /// Its bearing, rad.
    pub bearing_meas: Vec<f64>,
    /// Estimated range, m (NaN for none).
    pub range_est: Vec<f64>,
    /// Estimated bearing, rad.
    pub bearing_est: Vec<f64>,
    /// Depth, m (a run with a vertical plane; empty without).
    pub z: Vec<f64>,
    /// Pitch, rad (likewise).
    pub theta: Vec<f64>,
    /// Depth commanded, m (likewise).
    pub depth_cmd: Vec<f64>,
    /// Stern planes applied, rad (likewise).
    pub stern: Vec<f64>,
    /// The contact state's word.
    pub contact: Vec<&'static str>,
}

/// The record's columns the series are drawn from, by name.
const SERIES_COLUMNS: [&str; 18] = [
    "t_s",
    "x_m",
    "y_m",
    "psi_rad",
    "range_m",
    "bearing_rad",
    "rudder_rad",
    "rudder_cmd_rad",
    "speed_mps",
    "speed_cmd_mps",
    "range_meas_m",
    "bearing_meas_rad",
    "range_est_m",
    "bearing_est_rad",
    "z_m",
    "theta_rad",
    "depth_cmd_m",
    "stern_rad",
];

/// Splits a run's record into per-vehicle series: the one place the plots
/// read the record. A column the run does not have leaves its series empty
/// (the commands without physical actuators are NaN, as the record's
/// telemetry holds them).
pub fn series(table: &Table) -> Vec<Series> {
    let mut out: Vec<Series> = table
        .names()
        .iter()
        .map(|n| Series {
            name: n.clone(),
            ..Default::default()
        })
        .collect();
    let schema = table.schema();
    let columns = SERIES_COLUMNS.map(|n| schema.column(n).copied());
    let always = |k: usize| k < 10;
    let contact = schema.column("contact").copied();
    for (v, row) in table.rows() {
        let s = &mut out[v];
        if let Some(crate::record::Value::Word(w)) = contact.map(|c| c.value(&row)) {
            s.contact.push(w);
        } else {
            s.contact.push("none");
        }
        let lists: [&mut Vec<f64>; 18] = [
            &mut s.t,
            &mut s.x,
            &mut s.y,
            &mut s.psi,
            &mut s.range,
            &mut s.bearing,
            &mut s.rudder,
            &mut s.rudder_cmd,
            &mut s.speed,
            &mut s.speed_cmd,
            &mut s.range_meas,
            &mut s.bearing_meas,
            &mut s.range_est,
            &mut s.bearing_est,
            &mut s.z,
            &mut s.theta,
            &mut s.depth_cmd,
            &mut s.stern,
        ];
        for (k, (list, c)) in lists.into_iter().zip(&columns).enumerate() {
            match c {
                Some(c) => list.push(c.value(&row).as_f64()),
                None if always(k) => list.push(f64::NAN),
                None => {}
            }
        }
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
