//! Which plots a run gets, from its scenario: the thesis's figures for every
//! run (`plots::write_all` picks the fleet and current figures from the
//! scenario), and the sonar figures for the first [`SONAR_PLOTS_MAX`] fls
//! followers.

use std::error::Error;
use std::path::Path;

use crate::angle::deg_to_rad;
use crate::output::plots::sonar::{self, SonarPlotInput};
use crate::output::plots::{self, PlotInput};
use crate::run::RunOutput;
use crate::scenario::Scenario;

/// Followers whose sonar gets its own plots (the first ones in the fleet): a
/// thousand-vehicle fleet would otherwise write two thousand figures.
pub const SONAR_PLOTS_MAX: usize = 6;

/// True when a vehicle of the scenario carries an fls sonar (so the run has
/// detections, and draws from `simulation.seed`).
pub fn has_fls(sc: &Scenario) -> bool {
    sc.vehicles
        .values()
        .any(|v| v.sonar.is_some_and(|s| s.kind.pings()))
}

/// What the run's plots need besides the trace.
pub fn plot_input<'a>(sc: &'a Scenario, r: &'a RunOutput) -> PlotInput<'a> {
    let waypoints = sc
        .vehicles
        .values()
        .filter_map(|v| v.mission.as_ref().map(|m| m.waypoints.clone()))
        .collect();
    let commands = sc
        .vehicles
        .values()
        .map(|v| {
            v.follow
                .as_ref()
                .map(|f| (f.range_m, deg_to_rad(f.bearing_deg)))
        })
        .collect();
    PlotInput {
        title: sc.name(),
        series: plots::series(&r.trace),
        waypoints,
        commands,
        current: (sc.current.north, sc.current.east),
        summary: &r.summary,
        fleet: &r.fleet,
        obstacles: obstacle_outlines(sc),
    }
}

/// The outlines of the scenario's obstacles ([`Obstacle::outline`](crate::obstacle::Obstacle::outline)).
pub fn obstacle_outlines(sc: &Scenario) -> Vec<Vec<(f64, f64)>> {
    sc.obstacle_outlines()
        .into_iter()
        .map(|ring| ring.into_iter().map(|q| (q[0], q[1])).collect())
        .collect()
}

/// The fls followers to draw sonar figures for: the first
/// [`SONAR_PLOTS_MAX`], with their fans from the scenario.
pub fn sonar_plot_inputs<'a>(sc: &'a Scenario, r: &'a RunOutput) -> Vec<SonarPlotInput<'a>> {
    let names = &r.summary.vehicles;
    let fan_time_s = sc.output.fan_time_s.unwrap_or(r.summary.end_time_s / 2.0);
    sc.vehicles
        .iter()
        .enumerate()
        .filter_map(|(i, (name, v))| {
            let s = v.sonar.as_ref()?;
            let f = v.follow.as_ref()?;
            s.kind.pings().then(|| SonarPlotInput {
                title: sc.name(),
                name: name.as_str(),
                vehicle: i as u32,
                target: names.iter().position(|n| *n == f.target).unwrap_or(0) as u32,
                fov_rad: deg_to_rad(s.fov_deg),
                min_range_m: s.min_range_m,
                max_range_m: s.max_range_m,
                fan_time_s,
            })
        })
        .take(SONAR_PLOTS_MAX)
        .collect()
}

/// Draws the run's plots into `dir`; returns their names.
pub fn write_plots(
    dir: &Path,
    sc: &Scenario,
    r: &RunOutput,
) -> Result<Vec<String>, Box<dyn Error>> {
    let input = plot_input(sc, r);
    let mut written = plots::write_all(dir, &input)?;
    written.extend(plots::actuators::write_actuators(dir, &input)?);
    written.extend(plots::depth::write_depth_plots(
        dir,
        sc.name(),
        &input.series,
    )?);
    let sonar = sonar_plot_inputs(sc, r);
    if !sonar.is_empty() {
        written.extend(sonar::write_sonar(
            dir,
            &input.series,
            r.trace.detections(),
            &sonar,
        )?);
    }
    Ok(written)
}
