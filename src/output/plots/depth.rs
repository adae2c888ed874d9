//! The vertical plane's plots, for a run with one: `depth` (each vehicle's
//! depth against time with its commanded depth, over its pitch and stern
//! planes) and `profile` (depth against the distance run over ground: the
//! side view of the mission).

use std::error::Error;
use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::Series;
use super::colours::color;
use super::ink::{Frame, Ink};
use super::legend::{Legend, Mark, chart_with_legend};
use super::panel::{PANEL, mesh};
use super::style::{draw_png_svg, register_font};

type PlotResult = Result<(), Box<dyn Error>>;

/// One vehicle's vertical series.
struct Dive {
    name: String,
    t: Vec<f64>,
    z: Vec<f64>,
    z_cmd: Vec<f64>,
    pitch_deg: Vec<f64>,
    stern_deg: Vec<f64>,
    run_m: Vec<f64>,
}

fn dives(series: &[Series]) -> Vec<Dive> {
    series
        .iter()
        .map(|s| {
            // The distance run over ground, from the recorded positions.
            let mut run = 0.0;
            let run_m = (0..s.t.len())
                .map(|i| {
                    if i > 0 {
                        run += (s.x[i] - s.x[i - 1]).hypot(s.y[i] - s.y[i - 1]);
                    }
                    run
                })
                .collect();
            Dive {
                name: s.name.clone(),
                t: s.t.clone(),
                z: s.z.clone(),
                z_cmd: s.depth_cmd.clone(),
                pitch_deg: s.theta.iter().map(|t| t.to_degrees()).collect(),
                stern_deg: s.stern.iter().map(|t| t.to_degrees()).collect(),
                run_m,
            }
        })
        .collect()
}

/// `c` halfway to white.
fn light(c: RGBColor) -> RGBColor {
    let half = |v: u8| ((v as u16 + 255) / 2) as u8;
    RGBColor(half(c.0), half(c.1), half(c.2))
}

fn span(values: impl Iterator<Item = f64>) -> (f64, f64) {
    values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| {
        (a.min(v), b.max(v))
    })
}

/// Writes `depth` and `profile` (PNG and SVG) into `dir`; returns their
/// names. Nothing for a run without a vertical plane.
pub fn write_depth_plots(
    dir: &Path,
    title: &str,
    series: &[Series],
) -> Result<Vec<String>, Box<dyn Error>> {
    if series.iter().all(|s| s.z.is_empty()) {
        return Ok(Vec::new());
    }
    register_font();
    let d = dives(series);
    draw_png_svg(dir, "depth", (1000, 760), &|a| depth(a, title, &d), &|a| {
        depth(a, title, &d)
    })?;
    draw_png_svg(
        dir,
        "profile",
        (1000, 460),
        &|a| profile(a, title, &d),
        &|a| profile(a, title, &d),
    )?;
    Ok(vec!["depth".into(), "profile".into()])
}

/// The depth axis, down: from a little above the shallowest to a little
/// below the deepest (plotted reversed, the surface at the top).
fn depth_axis(d: &[Dive]) -> (f64, f64) {
    let (lo, hi) = span(d.iter().flat_map(|v| v.z.iter().chain(&v.z_cmd).copied()));
    let pad = ((hi - lo) * 0.08).max(0.5);
    ((lo - pad).max(0.0), hi + pad)
}

fn depth<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, title: &str, d: &[Dive]) -> PlotResult
where
    DB::ErrorType: 'static,
{
    let (top, bottom) = root.split_vertically(root.dim_in_pixel().1 * 3 / 5);
    let (t0, t1) = span(d.iter().flat_map(|v| v.t.iter().copied()));
    let (z0, z1) = depth_axis(d);
    let mut legend = Legend::new(14);
    for (i, v) in d.iter().enumerate() {
        legend.add(format!("{} depth", v.name), Mark::Line(color(i), 3));
    }
    legend.add("commanded depth", Mark::Dashed(BLACK));
    let ink = |f: &Frame, ink: &mut Ink| {
        for v in d {
            f.line(ink, v.t.iter().zip(&v.z).map(|(&t, &z)| (t, z)), true);
            f.line(ink, v.t.iter().zip(&v.z_cmd).map(|(&t, &z)| (t, z)), false);
        }
    };
    let caption = format!("{title}: depth against time (surface at the top)");
    let (mut chart, spot) =
        chart_with_legend(&top, &PANEL, &caption, t0..t1, z1..z0, &legend, &ink)?;
    mesh(&mut chart, "", "depth (m)", 14)?;
    for (i, v) in d.iter().enumerate() {
        chart.draw_series(DashedLineSeries::new(
            v.t.iter()
                .zip(&v.z_cmd)
                .map(|(&t, &z)| (t, z))
                .collect::<Vec<_>>(),
            8,
            5,
            color(i).stroke_width(1),
        ))?;
        chart.draw_series(LineSeries::new(
            v.t.iter().zip(&v.z).map(|(&t, &z)| (t, z)),
            color(i).stroke_width(2),
        ))?;
    }
    if let Some(s) = spot {
        s.draw(&legend)?;
    }
    // Pitch and stern planes.
    let (a0, a1) = span(
        d.iter()
            .flat_map(|v| v.pitch_deg.iter().chain(&v.stern_deg).copied()),
    );
    let pad = ((a1 - a0) * 0.08).max(1.0);
    let mut legend = Legend::new(14);
    for (i, v) in d.iter().enumerate() {
        legend.add(format!("{} pitch", v.name), Mark::Line(color(i), 3));
        legend.add(
            format!("{} stern planes", v.name),
            Mark::Line(light(color(i)), 1),
        );
    }
    let ink = |f: &Frame, ink: &mut Ink| {
        for v in d {
            f.line(
                ink,
                v.t.iter().zip(&v.pitch_deg).map(|(&t, &z)| (t, z)),
                true,
            );
            f.line(
                ink,
                v.t.iter().zip(&v.stern_deg).map(|(&t, &z)| (t, z)),
                true,
            );
        }
    };
    let (mut chart, spot) = chart_with_legend(
        &bottom,
        &PANEL,
        "pitch (positive nose up) and stern planes (positive dives)",
        t0..t1,
        (a0 - pad)..(a1 + pad),
        &legend,
        &ink,
    )?;
    mesh(&mut chart, "time (s)", "angle (deg)", 14)?;
    for (i, v) in d.iter().enumerate() {
        chart.draw_series(LineSeries::new(
            v.t.iter().zip(&v.stern_deg).map(|(&t, &a)| (t, a)),
            light(color(i)).stroke_width(1),
        ))?;
        chart.draw_series(LineSeries::new(
            v.t.iter().zip(&v.pitch_deg).map(|(&t, &a)| (t, a)),
            color(i).stroke_width(2),
        ))?;
    }
    if let Some(s) = spot {
        s.draw(&legend)?;
    }
    Ok(())
}

fn profile<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, title: &str, d: &[Dive]) -> PlotResult
where
    DB::ErrorType: 'static,
{
    let (_, r1) = span(d.iter().flat_map(|v| v.run_m.iter().copied()));
    let (z0, z1) = depth_axis(d);
    let mut legend = Legend::new(14);
    for (i, v) in d.iter().enumerate() {
        legend.add(v.name.clone(), Mark::Line(color(i), 3));
    }
    let ink = |f: &Frame, ink: &mut Ink| {
        for v in d {
            f.line(ink, v.run_m.iter().zip(&v.z).map(|(&x, &z)| (x, z)), true);
        }
    };
    let caption = format!("{title}: vertical profile (depth against distance run over ground)");
    let (mut chart, spot) = chart_with_legend(
        &root,
        &PANEL,
        &caption,
        0.0..r1.max(1.0),
        z1..z0,
        &legend,
        &ink,
    )?;
    mesh(&mut chart, "distance run (m)", "depth (m)", 14)?;
    for (i, v) in d.iter().enumerate() {
        chart.draw_series(LineSeries::new(
            v.run_m.iter().zip(&v.z).map(|(&x, &z)| (x, z)),
            color(i).stroke_width(2),
        ))?;
    }
    if let Some(s) = spot {
        s.draw(&legend)?;
    }
    Ok(())
}
