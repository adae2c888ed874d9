//! Plots of an FLS follower: measured and estimated against true range and
//! bearing (`sonar_range_bearing`), and the sonar fan with one ping's
//! detections (`sonar_fan`).

use std::error::Error;
use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::Series;
use crate::angle::{rad_to_deg, ssa};
use crate::record::DetectionRow;

use super::ink::{Frame, Ink};
use super::legend::{Legend, Mark, chart_with_legend};
use super::panel::{PANEL, PanelStyle, mesh};
use super::style::{draw_png_svg, register_font};

type PlotResult = Result<(), Box<dyn Error>>;

/// One FLS follower to plot.
#[derive(Debug, Clone)]
pub struct SonarPlotInput<'a> {
    /// Scenario name for titles.
    pub title: &'a str,
    /// Follower name.
    pub name: &'a str,
    /// Arena index of the follower.
    pub vehicle: u32,
    /// Arena index of its target.
    pub target: u32,
    /// Full field of view, rad.
    pub fov_rad: f64,
    /// Minimum range, m.
    pub min_range_m: f64,
    /// Maximum range, m.
    pub max_range_m: f64,
    /// Time of the fan plot, s (the ping nearest it is drawn).
    pub fan_time_s: f64,
}

const TRUE: RGBColor = RGBColor(20, 20, 20);
const EST: RGBColor = RGBColor(30, 80, 200);
const MEAS: RGBColor = RGBColor(220, 110, 0);
const GREY: RGBColor = RGBColor(170, 170, 170);
/// The fan's edges in the bearing panel: darker than the grid they lie on.
const EDGE: RGBColor = RGBColor(90, 90, 90);

/// The suffix of the `k`-th fls follower's plot names (`sonar_fan<suffix>`):
/// none for the first, `_<name>` for the others.
pub fn suffix(k: usize, name: &str) -> String {
    if k == 0 {
        String::new()
    } else {
        format!("_{name}")
    }
}

/// Writes `sonar_range_bearing` and `sonar_fan` for each follower of `inputs`
/// as PNG and SVG, named with [`suffix`]; returns the names written.
pub fn write_sonar(
    dir: &Path,
    series: &[Series],
    detections: &[DetectionRow],
    inputs: &[SonarPlotInput<'_>],
) -> Result<Vec<String>, Box<dyn Error>> {
    register_font();
    let mut written = Vec::new();
    for (k, p) in inputs.iter().enumerate() {
        let suffix = suffix(k, p.name);
        let mine = &series[p.vehicle as usize];
        let name = format!("sonar_range_bearing{suffix}");
        draw_png_svg(
            dir,
            &name,
            (1100, 800),
            &|r| range_bearing(r, p, mine),
            &|r| range_bearing(r, p, mine),
        )?;
        written.push(name);
        let name = format!("sonar_fan{suffix}");
        // Equal metres per pixel on both axes.
        let half = p.fov_rad / 2.0;
        let aspect = 2.0 * half.sin().max(0.3) * 1.08 / (1.05 + 0.05);
        let size = ((700.0 * aspect) as u32 + 80, 760);
        draw_png_svg(dir, &name, size, &|r| fan(r, p, series, detections), &|r| {
            fan(r, p, series, detections)
        })?;
        written.push(name);
    }
    Ok(written)
}

fn range_bearing<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    p: &SonarPlotInput<'_>,
    s: &Series,
) -> PlotResult
where
    DB::ErrorType: 'static,
{
    let (top, bottom) = root.split_vertically(400);
    let t1 = s.t.last().map_or(1.0, |t| t.max(1.0));
    let rmax = s
        .range
        .iter()
        .chain(&s.range_est)
        .copied()
        .filter(|v| v.is_finite())
        .fold(1.0f64, f64::max)
        .min(p.max_range_m * 1.5);
    type Pick = fn(&Series, usize) -> (f64, f64, f64);
    type Panel<'a, DB> = (DrawingArea<DB, Shift>, &'a str, (f64, f64), Pick);
    let panels: [Panel<'_, DB>; 2] = [
        (top, "range (m)", (0.0, rmax * 1.05), |s, i| {
            (s.range[i], s.range_est[i], s.range_meas[i])
        }),
        (bottom, "bearing (deg)", (-70.0, 70.0), |s, i| {
            let d = |b: f64| rad_to_deg(ssa(b));
            (d(s.bearing[i]), d(s.bearing_est[i]), d(s.bearing_meas[i]))
        }),
    ];
    let half = rad_to_deg(p.fov_rad / 2.0);
    for (i, (area, label, (y0, y1), pick)) in panels.into_iter().enumerate() {
        let (y0, y1) = if i == 1 {
            (y0.min(-half - 5.0), y1.max(half + 5.0))
        } else {
            (y0, y1)
        };
        let caption = if i == 0 {
            format!(
                "{}: {} sonar, measured and estimated against true",
                p.title, p.name
            )
        } else {
            String::new()
        };
        let pts = |k: usize| {
            (0..s.t.len())
                .map(move |i| {
                    let v = pick(s, i);
                    (s.t[i], [v.0, v.1, v.2][k])
                })
                .filter(|(_, v)| v.is_finite())
        };
        // Lines broken where the estimate is absent.
        let mut seg: Vec<(f64, f64)> = Vec::new();
        let mut segs = Vec::new();
        for i in 0..s.t.len() {
            let v = pick(s, i).1;
            if v.is_finite() {
                seg.push((s.t[i], v));
            } else if !seg.is_empty() {
                segs.push(std::mem::take(&mut seg));
            }
        }
        segs.push(seg);
        let edges: Vec<f64> = if i == 1 { vec![-half, half] } else { vec![] };
        let mut legend = Legend::new(14);
        legend.add("measured (associated detection)", Mark::Dot(MEAS, 3));
        legend.add("estimate (tracker)", Mark::Line(EST, 2));
        legend.add("true", Mark::Line(TRUE, 1));
        if !edges.is_empty() {
            legend.add("edges of the fan", Mark::Dashed(EDGE));
        }
        let ink = |f: &Frame, ink: &mut Ink| {
            f.dots(ink, pts(2), 1.5);
            for s in &segs {
                f.line(ink, s.iter().copied(), true);
            }
            f.line(ink, pts(0), true);
            for &b in &edges {
                f.line(ink, [(0.0, b), (t1, b)], false);
            }
        };
        let style = PanelStyle {
            caption_px: 20,
            ..PANEL
        };
        let (mut chart, spot) =
            chart_with_legend(&area, &style, &caption, 0.0..t1, y0..y1, &legend, &ink)?;
        mesh(&mut chart, "time (s)", label, 14)?;
        chart.draw_series(pts(2).map(|(t, v)| Circle::new((t, v), 1, MEAS.filled())))?;
        for s in segs {
            chart.draw_series(LineSeries::new(s, EST.stroke_width(2)))?;
        }
        chart.draw_series(LineSeries::new(pts(0), TRUE.stroke_width(1)))?;
        for &b in &edges {
            chart.draw_series(DashedLineSeries::new(
                vec![(0.0, b), (t1, b)],
                6,
                4,
                EDGE.stroke_width(1),
            ))?;
        }
        if let Some(spot) = spot {
            spot.draw(&legend)?;
        }
    }
    Ok(())
}

/// The fan in the sonar's frame: starboard to the right, ahead up.
fn fan<DB: DrawingBackend>(
    root: DrawingArea<DB, Shift>,
    p: &SonarPlotInput<'_>,
    series: &[Series],
    detections: &[DetectionRow],
) -> PlotResult
where
    DB::ErrorType: 'static,
{
    let mine: Vec<&DetectionRow> = detections
        .iter()
        .filter(|d| d.vehicle == p.vehicle)
        .collect();
    // The ping nearest the chosen time.
    let t_ping = mine
        .iter()
        .map(|d| d.t_s)
        .min_by(|a, b| {
            (a - p.fan_time_s)
                .abs()
                .total_cmp(&(b - p.fan_time_s).abs())
        })
        .unwrap_or(p.fan_time_s);
    let ping: Vec<&&DetectionRow> = mine.iter().filter(|d| d.t_s == t_ping).collect();
    // A vehicle's series and its recorded frame nearest the ping.
    let at = |v: u32| {
        let s = &series[v as usize];
        (0..s.t.len())
            .min_by(|&a, &b| (s.t[a] - t_ping).abs().total_cmp(&(s.t[b] - t_ping).abs()))
            .map(|i| (s, i))
    };
    let r = p.max_range_m;
    let half = p.fov_rad / 2.0;
    let xr = r * half.sin().max(0.3) * 1.08;
    // The target in the sonar frame (ahead, starboard), shown even outside the fan.
    let target = match (at(p.vehicle), at(p.target)) {
        (Some((me, i)), Some((tg, j))) => {
            let (dx, dy) = (tg.x[j] - me.x[i], tg.y[j] - me.y[i]);
            let (s, c) = me.psi[i].sin_cos();
            Some(((me, i), dx * c + dy * s, -dx * s + dy * c))
        }
        _ => None,
    };
    let mut y0 = if half > std::f64::consts::FRAC_PI_2 {
        r * half.cos()
    } else {
        0.0
    };
    if let Some((_, ahead, _)) = target {
        y0 = y0.min(ahead.max(-r) - 5.0);
    }
    let polar = |rr: f64, b: f64| (rr * b.sin(), rr * b.cos());
    // Outline: edges and arcs every 20 m.
    let n = 90;
    let arc = |rr: f64| (0..=n).map(move |k| polar(rr, -half + 2.0 * half * k as f64 / n as f64));
    let mut arcs = Vec::new();
    let mut rr = 20.0;
    while rr < r {
        arcs.push(rr);
        rr += 20.0;
    }
    let edges: Vec<[(f64, f64); 2]> = [-half, half]
        .iter()
        .map(|&b| [polar(p.min_range_m, b), polar(r, b)])
        .collect();
    let unused: Vec<(f64, f64)> = ping
        .iter()
        .filter(|d| !d.associated)
        .map(|d| polar(d.detection.range_m, d.detection.bearing_rad))
        .collect();
    let used: Vec<(f64, f64)> = ping
        .iter()
        .filter(|d| d.associated)
        .map(|d| polar(d.detection.range_m, d.detection.bearing_rad))
        .collect();
    let estimate = target.and_then(|((me, i), _, _)| {
        me.range_est[i]
            .is_finite()
            .then(|| (polar(me.range_est[i], me.bearing_est[i]), me.contact[i]))
    });
    let mut legend = Legend::new(13);
    legend.add("detection, not used", Mark::Cross(GREY));
    legend.add("detection associated with the target", Mark::Dot(MEAS, 4));
    if target.is_some() {
        legend.add("target, true position", Mark::Ring(RED, 5));
    }
    if let Some((_, state)) = estimate {
        legend.add(format!("estimate ({state})"), Mark::Triangle(EST));
    }
    let ink = |f: &Frame, ink: &mut Ink| {
        f.line(ink, arc(r), false);
        for &rr in &arcs {
            f.line(ink, arc(rr), false);
        }
        for e in &edges {
            f.line(ink, e.iter().copied(), false);
        }
        f.dots(ink, unused.iter().copied(), 5.0);
        f.dots(ink, used.iter().copied(), 6.0);
        if let Some((_, ahead, right)) = target {
            f.dots(ink, [(right, ahead)], 8.0);
        }
        if let Some((e, _)) = estimate {
            f.dots(ink, [e], 7.0);
        }
    };
    let style = PanelStyle {
        caption_px: 18,
        margin: 12,
        x_label: 40,
        y_label: 55,
    };
    let plural = if ping.len() == 1 { "" } else { "s" };
    let caption = format!(
        "{}: {} sonar fan at t = {t_ping:.2} s ({} detection{plural})",
        p.title,
        p.name,
        ping.len()
    );
    let (mut chart, spot) = chart_with_legend(
        &root,
        &style,
        &caption,
        -xr..xr,
        (y0 - 5.0)..(r * 1.05),
        &legend,
        &ink,
    )?;
    chart
        .configure_mesh()
        .x_desc("starboard (m)")
        .y_desc("ahead (m)")
        .label_style(("sans-serif", 13))
        .light_line_style(RGBColor(240, 240, 240))
        .draw()?;
    chart.draw_series(LineSeries::new(arc(r), BLACK.stroke_width(1)))?;
    for &rr in &arcs {
        chart.draw_series(LineSeries::new(arc(rr), GREY.stroke_width(1)))?;
    }
    for e in &edges {
        chart.draw_series(LineSeries::new(e.iter().copied(), BLACK.stroke_width(1)))?;
    }
    chart.draw_series(
        unused
            .iter()
            .map(|&q| Cross::new(q, 4, GREY.stroke_width(2))),
    )?;
    chart.draw_series(used.iter().map(|&q| Circle::new(q, 5, MEAS.filled())))?;
    if let Some((_, ahead, right)) = target {
        chart.draw_series(std::iter::once(Circle::new(
            (right, ahead),
            7,
            RED.stroke_width(2),
        )))?;
    }
    if let Some((e, _)) = estimate {
        chart.draw_series(std::iter::once(TriangleMarker::new(e, 6, EST.filled())))?;
    }
    if let Some(spot) = spot {
        spot.draw(&legend)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sonar_plot_suffixes_name_every_follower_after_the_first() {
        assert_eq!(suffix(0, "f1"), "");
        assert_eq!(suffix(1, "f2"), "_f2");
        assert_eq!(suffix(5, "f6"), "_f6");
        let dir = tempfile::tempdir().unwrap();
        let names = ["f1", "f2", "f3"];
        let inputs: Vec<SonarPlotInput<'_>> = names
            .iter()
            .enumerate()
            .map(|(k, name)| SonarPlotInput {
                title: "t",
                name,
                vehicle: k as u32 + 1,
                target: 0,
                fov_rad: 2.0,
                min_range_m: 1.0,
                max_range_m: 50.0,
                fan_time_s: 0.0,
            })
            .collect();
        let series = vec![Series::default(); 4];
        let written = write_sonar(dir.path(), &series, &[], &inputs).unwrap();
        assert_eq!(
            written,
            [
                "sonar_range_bearing",
                "sonar_fan",
                "sonar_range_bearing_f2",
                "sonar_fan_f2",
                "sonar_range_bearing_f3",
                "sonar_fan_f3"
            ]
        );
        for n in &written {
            assert!(dir.path().join(format!("{n}.png")).exists(), "{n}");
        }
    }
}
