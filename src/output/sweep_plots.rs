//! Summary plots of a sweep, as PNG:
//! - `vs_<key>.png` for each numeric varied key: one panel per metric, the mean
//!   over the runs at each value (over seeds, and over random draws) with a band
//!   from the smallest to the largest; one line per combination of the other
//!   grid keys when there are at most six. For a randomly drawn key, each run
//!   is a point.
//! - `scatter.png` for Monte Carlo sweeps: metric against metric, a point a run.
//!
//! Each panel is titled with a short form of its column's name and its unit
//! (`follower: range RMS error after convergence (m)`), the axes carry the
//! units, the colours of the other keys' values are explained once in the
//! figure's header, and no panel plots a varied key, or a summary column that
//! restates one, against itself.

use std::error::Error;
use std::path::Path;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::plots::{Legend, Mark, color, mesh, register_font, text_width};
use crate::sweep::flatten::Columns;
use crate::sweep::{Cell, Column, Kind, Table};

type PlotResult = Result<(), Box<dyn Error>>;

/// Most panels in a figure.
pub const MAX_PANELS: usize = 12;

/// A metric named for plotting that the table does not have (or not as numbers).
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{name}: no numeric column of that name in runs.csv ({})", self.hint())]
pub struct MetricError {
    /// The name asked for.
    pub name: String,
    /// Columns whose names contain it.
    pub near: Vec<String>,
    /// Some of the columns there are.
    pub some: Vec<String>,
}

impl MetricError {
    fn new<'a>(name: &str, columns: impl Iterator<Item = &'a str>) -> MetricError {
        let all: Vec<&str> = columns.collect();
        MetricError {
            name: name.to_string(),
            near: all
                .iter()
                .filter(|c| c.contains(name))
                .map(|c| c.to_string())
                .collect(),
            some: all.iter().take(8).map(|c| c.to_string()).collect(),
        }
    }

    fn hint(&self) -> String {
        if self.near.is_empty() {
            format!("some are: {}", self.some.join(", "))
        } else {
            format!("did you mean: {}", self.near.join(", "))
        }
    }
}

/// Checks names of metrics before a sweep runs, against the columns its runs
/// can have ([`Sweep::columns`](crate::sweep::Sweep::columns)).
pub fn check_metric_names(columns: &Columns, named: &[String]) -> Result<(), MetricError> {
    match named.iter().find(|n| !columns.admits(n)) {
        Some(n) => Err(MetricError::new(n, columns.names())),
        None => Ok(()),
    }
}

/// The metrics to plot: the named ones (each must be a numeric column), or by
/// default every numeric metric that changes across the runs and is not a copy
/// of a varied key, leaving out the per-vehicle final states, waypoint times and
/// step counts; the followers' errors first; at most [`MAX_PANELS`].
pub fn select_metrics<'a>(
    table: &'a Table,
    named: &[String],
) -> Result<Vec<&'a Column>, MetricError> {
    let numeric = |c: &&Column| matches!(c.kind, Kind::Int | Kind::Float);
    if !named.is_empty() {
        return named
            .iter()
            .map(|n| {
                table
                    .metrics()
                    .iter()
                    .find(|c| &c.name == n)
                    .filter(numeric)
                    .ok_or_else(|| {
                        let names = table.metrics().iter().filter(numeric);
                        MetricError::new(n, names.map(|c| c.name.as_str()))
                    })
            })
            .collect();
    }
    let varies = |c: &Column| {
        let mut v = c.cells.iter().filter_map(Cell::as_f64);
        let first = v.next();
        first.is_some_and(|f| v.any(|x| x != f))
    };
    let echoes = |c: &Column| {
        table
            .varied
            .iter()
            .filter_map(|k| table.column(k))
            .any(|v| echoes(c, v))
    };
    let mut chosen: Vec<&Column> = table
        .metrics()
        .iter()
        .filter(numeric)
        .filter(|c| !c.name.starts_with("final_states.") && !c.name.starts_with("waypoints."))
        .filter(|c| !BOOKKEEPING.contains(&c.name.as_str()))
        .filter(|c| varies(c) && !echoes(c))
        .collect();
    // Formation errors first, then the other follower figures, then the rest.
    chosen.sort_by_key(|c| {
        let f = c.name.starts_with("followers.");
        (!(f && c.name.contains("error")), !f)
    });
    chosen.truncate(MAX_PANELS);
    Ok(chosen)
}

/// Summary columns left out of the default plots: counts and times that
/// restate the run's length.
const BOOKKEEPING: [&str; 3] = ["steps", "last_step_start_s", "dt_s"];

/// Whether column `c` restates the varied key `k`: in every run where both
/// have a number, the same number (a whole number and its float alike), or the
/// same angle in degrees against radians; e.g.
/// `followers.follower.range_cmd_m` for `vehicles.follower.follow.range_m`.
pub fn echoes(c: &Column, k: &Column) -> bool {
    let pairs: Vec<(f64, f64)> = c
        .cells
        .iter()
        .zip(&k.cells)
        .filter_map(|(a, b)| Some((a.as_f64()?, b.as_f64()?)))
        .collect();
    if pairs.is_empty() {
        return false;
    }
    let deg = 180.0 / std::f64::consts::PI;
    [1.0, deg, 1.0 / deg].iter().any(|f| {
        pairs
            .iter()
            .all(|(a, b)| (a - b * f).abs() <= 1e-9 * a.abs().max(1.0))
    })
}

/// Width of a panel, pixels.
const PANEL_W: u32 = 420;
/// Height of a `vs_` panel, pixels.
const PANEL_H: u32 = 300;
/// Height of a scatter panel, pixels.
const SCATTER_H: u32 = 320;
/// Largest and smallest font of a panel's title, pixels.
const TITLE_PX: (u32, u32) = (15, 12);

/// Writes the plots into `dir`; returns the file names.
pub fn write_all(
    dir: &Path,
    table: &Table,
    random: &[bool],
    metrics: &[&Column],
) -> Result<Vec<String>, Box<dyn Error>> {
    register_font();
    let mut written = Vec::new();
    if metrics.is_empty() || table.is_empty() {
        return Ok(written);
    }
    std::fs::create_dir_all(dir)?;
    for (i, key) in table.varied.iter().enumerate() {
        let Some(col) = table.column(key) else {
            continue;
        };
        if !matches!(col.kind, Kind::Int | Kind::Float) {
            continue;
        }
        // Never a key against itself.
        let shown: Vec<&Column> = metrics
            .iter()
            .copied()
            .filter(|m| !echoes(m, col))
            .collect();
        if shown.is_empty() {
            continue;
        }
        let others: Vec<&Column> = table
            .varied
            .iter()
            .enumerate()
            .filter(|(j, _)| *j != i && !random[*j])
            .filter_map(|(_, k)| table.column(k))
            .collect();
        let groups = Groups::new(col, &others);
        let name = format!("vs_{}.png", key.replace(['.', '/'], "_"));
        let path = dir.join(&name);
        let (rows, cols) = grid(shown.len());
        let width = cols as u32 * PANEL_W;
        let legend = groups.legend();
        let head_h = header_height(&legend, width);
        let root =
            BitMapBackend::new(&path, (width, rows as u32 * PANEL_H + head_h)).into_drawing_area();
        root.fill(&WHITE)?;
        let (head, body) = root.split_vertically(head_h);
        let how = if random[i] {
            "each run a point".to_string()
        } else if groups.pooled && !others.is_empty() {
            "the mean over seeds and the other keys' values, band from the smallest to the largest"
                .to_string()
        } else {
            "the mean over seeds, band from the smallest to the largest".to_string()
        };
        header(
            &head,
            &format!("{} runs against {}: {how}", table.len(), axis_label(key)),
            &legend,
            width,
        )?;
        let x_label = axis_label(key);
        for (panel, m) in body.split_evenly((rows, cols)).iter().zip(&shown) {
            against(panel, col, &groups, m, random[i], &x_label)?;
        }
        root.present()?;
        written.push(name);
    }
    if random.iter().any(|r| *r) && metrics.len() >= 2 {
        let m = &metrics[..metrics.len().min(4)];
        let pairs: Vec<(usize, usize)> = (0..m.len())
            .flat_map(|a| (a + 1..m.len()).map(move |b| (a, b)))
            .collect();
        let (rows, cols) = grid(pairs.len());
        let path = dir.join("scatter.png");
        let width = cols as u32 * PANEL_W;
        let root =
            BitMapBackend::new(&path, (width, rows as u32 * SCATTER_H + 50)).into_drawing_area();
        root.fill(&WHITE)?;
        let (head, body) = root.split_vertically(50);
        header(
            &head,
            &format!("{} runs: metric against metric, a point a run", table.len()),
            &Legend::new(14),
            width,
        )?;
        for (panel, (a, b)) in body.split_evenly((rows, cols)).iter().zip(pairs) {
            scatter(panel, m[a], m[b])?;
        }
        root.present()?;
        written.push("scatter.png".into());
    }
    Ok(written)
}

fn grid(n: usize) -> (usize, usize) {
    let cols = n.clamp(1, 3);
    (n.div_ceil(cols), cols)
}

/// Height of a figure's header: the title line and the legend's rows.
fn header_height(legend: &Legend, width: u32) -> u32 {
    let rows = if legend.is_empty() {
        0
    } else {
        legend.row_layout_height(width as i32 - 30) + 6
    };
    44 + rows as u32
}

/// The header: a title (shrunk to fit) and the legend in rows under it.
fn header<DB: DrawingBackend>(
    head: &DrawingArea<DB, Shift>,
    title: &str,
    legend: &Legend,
    width: u32,
) -> PlotResult
where
    DB::ErrorType: 'static,
{
    let (text, px) = fit(title, width - 30, (22, 14));
    head.draw_text(
        &text,
        &("sans-serif", px).into_font().color(&BLACK),
        (15, 14),
    )?;
    legend.draw_rows(head, (15, 44), width as i32 - 30)?;
    Ok(())
}

/// Units by the end of a name: `_m` metres, `_deg` degrees, ...
const UNITS: [(&str, &str); 10] = [
    ("_radps", "rad/s"),
    ("_degps", "deg/s"),
    ("_percent", "%"),
    ("_mps", "m/s"),
    ("_deg", "deg"),
    ("_rad", "rad"),
    ("_hz", "Hz"),
    ("_db", "dB"),
    ("_m", "m"),
    ("_s", "s"),
];

/// Scenario keys whose unit their name does not say.
const KEY_UNITS: [(&str, &str); 2] = [("current.north", "m/s"), ("current.east", "m/s")];

/// The last part of a name that is not a list position (`reached_s` of
/// `waypoints.leader.reached_s.3`).
fn quantity_part(name: &str) -> &str {
    name.rsplit('.')
        .find(|p| p.parse::<usize>().is_err())
        .unwrap_or(name)
}

/// The unit of a column or key, from its name.
pub fn unit_of(name: &str) -> Option<&'static str> {
    if let Some((_, u)) = KEY_UNITS.iter().find(|(k, _)| *k == name) {
        return Some(u);
    }
    let q = quantity_part(name);
    UNITS.iter().find(|(s, _)| q.ends_with(s)).map(|(_, u)| *u)
}

/// A name's part in words: underscores to spaces, the unit's suffix cut,
/// abbreviations spelt out.
fn words(part: &str) -> String {
    let mut p = part;
    if let Some((s, _)) = UNITS
        .iter()
        .find(|(s, _)| p.ends_with(s) && p.len() > s.len())
    {
        p = &p[..p.len() - s.len()];
    }
    p.split('_')
        .map(|w| match w {
            "rms" => "RMS",
            "cmd" => "commanded",
            "est" => "estimate",
            "meas" => "measurement",
            "fov" => "FOV",
            "psi" => "heading",
            "abs" => "absolute",
            w => w,
        })
        .collect::<Vec<_>>()
        .join(" ")
}

/// A column name in words: who it is about (a follower, a vehicle, empty for
/// the run), what it is, over which stretch, and its unit.
#[derive(Debug, Clone, PartialEq)]
pub struct Described {
    /// The follower or vehicle, or "fleet"; empty for the run as a whole.
    pub subject: String,
    /// The quantity, in words.
    pub quantity: String,
    /// Over which stretch of the run ("after convergence"), or empty.
    pub qualifier: String,
    /// The unit, if the name has one.
    pub unit: Option<&'static str>,
}

impl Described {
    /// `follower: range RMS error after convergence (m)`.
    pub fn title(&self) -> String {
        let unit = self.unit.map_or(String::new(), |u| format!(" ({u})"));
        let q = if self.qualifier.is_empty() {
            self.quantity.clone()
        } else {
            format!("{} {}", self.quantity, self.qualifier)
        };
        if self.subject.is_empty() {
            format!("{q}{unit}")
        } else {
            format!("{}: {q}{unit}", self.subject)
        }
    }

    /// `range RMS error (m)`.
    pub fn axis(&self) -> String {
        let unit = self.unit.map_or(String::new(), |u| format!(" ({u})"));
        format!("{}{unit}", self.quantity)
    }
}

/// Puts a summary column's name in words.
pub fn describe(name: &str) -> Described {
    let parts: Vec<&str> = name.split('.').collect();
    let unit = unit_of(name);
    let last = quantity_part(name);
    let position = parts
        .last()
        .and_then(|p| p.parse::<usize>().ok())
        .filter(|_| parts.len() > 1);
    let mut qualifier = String::new();
    let (subject, quantity) = match parts.as_slice() {
        ["followers", who, middle @ .., _] => {
            let mut q = Vec::new();
            let mut after = false;
            let mut in_state = false;
            for m in middle {
                match *m {
                    "after_convergence" => after = true,
                    "time_in_state" => in_state = true,
                    m => q.push(words(m)),
                }
            }
            if in_state {
                q.push(format!("time {}", words(last)));
            } else {
                q.push(words(last));
            }
            if after {
                qualifier = "after convergence".into();
            }
            (who.to_string(), q.join(" "))
        }
        ["waypoints", who, _, ..] => {
            let wp = position.map_or(String::new(), |k| format!(" WP{}", k + 1));
            (who.to_string(), format!("{}{wp}", words(last)))
        }
        ["final_states", who, _, ..] => (who.to_string(), format!("final {}", words(last))),
        ["separation", "min_at_s"] => ("fleet".into(), "time of the min separation".into()),
        ["separation", rest @ ..] => (
            "fleet".into(),
            rest.iter().map(|r| words(r)).collect::<Vec<_>>().join(" "),
        ),
        [only] => (String::new(), words(only)),
        [first @ .., _] => (
            String::new(),
            first
                .iter()
                .map(|r| words(r))
                .chain([words(last)])
                .collect::<Vec<_>>()
                .join(" "),
        ),
        [] => (String::new(), String::new()),
    };
    Described {
        subject,
        quantity,
        qualifier,
        unit,
    }
}

/// A varied key as an axis label: the key as given and its unit.
fn axis_label(key: &str) -> String {
    match unit_of(key) {
        Some(u) => format!("{key} ({u})"),
        None => key.to_string(),
    }
}

/// `text` at the largest font in `px` (largest, smallest) that fits `max_w`
/// pixels; at the smallest, cut short with an ellipsis before the unit, which
/// it keeps.
pub fn fit(text: &str, max_w: u32, px: (u32, u32)) -> (String, u32) {
    for size in (px.1..=px.0).rev() {
        if text_width(text, size) <= max_w {
            return (text.to_string(), size);
        }
    }
    let size = px.1;
    let (body, tail) = match text.rfind(" (") {
        Some(i) if text.ends_with(')') => text.split_at(i),
        _ => (text, ""),
    };
    let chars: Vec<char> = body.chars().collect();
    for keep in (1..chars.len()).rev() {
        let cut: String = chars[..keep].iter().collect();
        let s = format!("{}…{tail}", cut.trim_end());
        if text_width(&s, size) <= max_w {
            return (s, size);
        }
    }
    (format!("…{tail}"), size)
}

/// The title of a metric's panel and its font.
pub fn panel_title(name: &str) -> (String, u32) {
    fit(&describe(name).title(), PANEL_W - 20, TITLE_PX)
}

fn span(v: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    let (lo, hi) = v.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), x| {
        (a.min(x), b.max(x))
    });
    if !lo.is_finite() || !hi.is_finite() {
        return None;
    }
    let pad = if hi > lo {
        (hi - lo) * 0.06
    } else {
        lo.abs().max(1.0) * 0.05
    };
    Some((lo - pad, hi + pad))
}

fn label(c: &Cell) -> String {
    match c {
        Cell::Float(x) => format!("{x}"),
        Cell::Int(i) => format!("{i}"),
        Cell::Text(s) => s.clone(),
        Cell::Bool(b) => b.to_string(),
        Cell::Empty => "-".into(),
    }
}

/// The runs of a figure in groups: one per combination of the other grid
/// keys' values, in order of first appearance, or all together (`pooled`)
/// beyond six combinations.
#[derive(Debug, Clone, PartialEq)]
struct Groups {
    /// A label per group (`east=-0.1, range_m=10`).
    tags: Vec<String>,
    /// The group of each run.
    of_row: Vec<usize>,
    /// Whether combinations were pooled into one group.
    pooled: bool,
}

impl Groups {
    fn new(x: &Column, others: &[&Column]) -> Groups {
        let mut tags: Vec<String> = Vec::new();
        let mut of_row = Vec::with_capacity(x.cells.len());
        for i in 0..x.cells.len() {
            let tag: Vec<String> = others
                .iter()
                .map(|o| {
                    format!(
                        "{}={}",
                        o.name.rsplit('.').next().unwrap_or(&o.name),
                        label(&o.cells[i])
                    )
                })
                .collect();
            let tag = tag.join(", ");
            let g = tags.iter().position(|t| *t == tag).unwrap_or_else(|| {
                tags.push(tag);
                tags.len() - 1
            });
            of_row.push(g);
        }
        if tags.len() > 6 {
            return Groups {
                tags: vec!["all runs".into()],
                of_row: vec![0; x.cells.len()],
                pooled: true,
            };
        }
        Groups {
            tags,
            of_row,
            pooled: false,
        }
    }

    /// The figure's legend: a line per group when there are several.
    fn legend(&self) -> Legend {
        let mut legend = Legend::new(14);
        if self.tags.len() > 1 {
            for (k, t) in self.tags.iter().enumerate() {
                legend.add(t.clone(), Mark::Line(color(k), 2));
            }
        }
        legend
    }

    /// (x, y) points of each group.
    fn points(&self, x: &Column, y: &Column) -> Vec<Vec<(f64, f64)>> {
        let mut out = vec![Vec::new(); self.tags.len()];
        for (i, &g) in self.of_row.iter().enumerate() {
            if let (Some(xv), Some(yv)) = (x.cells[i].as_f64(), y.cells[i].as_f64()) {
                out[g].push((xv, yv));
            }
        }
        out
    }
}

/// Mean, min and max of y at each distinct x, in x order.
fn stats(pts: &[(f64, f64)]) -> Vec<(f64, f64, f64, f64)> {
    let mut xs: Vec<f64> = pts.iter().map(|p| p.0).collect();
    xs.sort_by(f64::total_cmp);
    xs.dedup();
    xs.into_iter()
        .map(|x| {
            let ys: Vec<f64> = pts.iter().filter(|p| p.0 == x).map(|p| p.1).collect();
            let mean = ys.iter().sum::<f64>() / ys.len() as f64;
            let (lo, hi) = ys
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &y| {
                    (a.min(y), b.max(y))
                });
            (x, mean, lo, hi)
        })
        .collect()
}

/// A y axis label that fits a panel `h` pixels high: the quantity and unit,
/// or the unit alone.
fn y_label(d: &Described, h: u32) -> String {
    let full = d.axis();
    if text_width(&full, 12) + 30 <= h {
        full
    } else {
        d.unit
            .map_or_else(|| fit(&full, h - 30, (12, 12)).0, |u| u.to_string())
    }
}

fn against<DB: DrawingBackend>(
    panel: &DrawingArea<DB, Shift>,
    x: &Column,
    groups: &Groups,
    y: &Column,
    random: bool,
    x_label: &str,
) -> PlotResult
where
    DB::ErrorType: 'static,
{
    let points = groups.points(x, y);
    let all: Vec<(f64, f64)> = points.iter().flatten().copied().collect();
    let (Some(xr), Some(yr)) = (span(all.iter().map(|p| p.0)), span(all.iter().map(|p| p.1)))
    else {
        return Ok(());
    };
    let (title, px) = panel_title(&y.name);
    let mut chart = ChartBuilder::on(panel)
        .caption(title, ("sans-serif", px))
        .margin(10)
        .x_label_area_size(38)
        .y_label_area_size(66)
        .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)?;
    let (_, h) = chart.plotting_area().dim_in_pixel();
    let (x_text, _) = fit(x_label, PANEL_W - 90, (12, 12));
    mesh(&mut chart, &x_text, &y_label(&describe(&y.name), h), 12)?;
    for (k, pts) in points.iter().enumerate() {
        let c = color(k);
        if random {
            chart.draw_series(pts.iter().map(|&p| Circle::new(p, 2, c.mix(0.7).filled())))?;
            continue;
        }
        let st = stats(pts);
        if st.iter().any(|s| s.3 > s.2) {
            let band: Vec<(f64, f64)> = st
                .iter()
                .map(|s| (s.0, s.3))
                .chain(st.iter().rev().map(|s| (s.0, s.2)))
                .collect();
            chart.draw_series(std::iter::once(Polygon::new(band, c.mix(0.18).filled())))?;
        }
        chart.draw_series(LineSeries::new(
            st.iter().map(|s| (s.0, s.1)),
            c.stroke_width(2),
        ))?;
        chart.draw_series(st.iter().map(|s| Circle::new((s.0, s.1), 3, c.filled())))?;
    }
    Ok(())
}

/// An axis label for a metric: its title if it fits `max_w` pixels, else
/// without the stretch of the run, else cut.
fn axis_text(d: &Described, max_w: u32) -> String {
    let short = if d.subject.is_empty() {
        d.axis()
    } else {
        format!("{}: {}", d.subject, d.axis())
    };
    [d.title(), short.clone()]
        .into_iter()
        .find(|t| text_width(t, 11) <= max_w)
        .unwrap_or_else(|| fit(&short, max_w, (11, 11)).0)
}

fn scatter<DB: DrawingBackend>(panel: &DrawingArea<DB, Shift>, x: &Column, y: &Column) -> PlotResult
where
    DB::ErrorType: 'static,
{
    let pts: Vec<(f64, f64)> = x
        .cells
        .iter()
        .zip(&y.cells)
        .filter_map(|(a, b)| Some((a.as_f64()?, b.as_f64()?)))
        .collect();
    let (Some(xr), Some(yr)) = (span(pts.iter().map(|p| p.0)), span(pts.iter().map(|p| p.1)))
    else {
        return Ok(());
    };
    let mut chart = ChartBuilder::on(panel)
        .margin(10)
        .x_label_area_size(38)
        .y_label_area_size(66)
        .build_cartesian_2d(xr.0..xr.1, yr.0..yr.1)?;
    let (_, h) = chart.plotting_area().dim_in_pixel();
    let x_text = axis_text(&describe(&x.name), PANEL_W - 90);
    let y_text = axis_text(&describe(&y.name), h.saturating_sub(10));
    mesh(&mut chart, &x_text, &y_text, 11)?;
    let c = color(2);
    chart.draw_series(pts.iter().map(|&p| Circle::new(p, 2, c.mix(0.6).filled())))?;
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sweep::{Row, Status};

    #[test]
    fn stats_are_mean_min_max_per_x() {
        let st = stats(&[(1.0, 2.0), (0.0, 5.0), (1.0, 4.0), (1.0, 0.0)]);
        assert_eq!(st, vec![(0.0, 5.0, 5.0, 5.0), (1.0, 2.0, 0.0, 4.0)]);
    }

    /// Column names of a thesis-sonar sweep's summary, and of a large fleet's.
    const NAMES: &[&str] = &[
        "end_time_s",
        "waypoints.leader.reached_s.3",
        "followers.follower.range_cmd_m",
        "followers.follower.initial_bearing_deg",
        "followers.follower.time_to_converge_s",
        "followers.follower.after_convergence.steps",
        "followers.follower.after_convergence.range_mean_m",
        "followers.follower.after_convergence.range_rms_error_m",
        "followers.follower.after_convergence.bearing_mean_error_deg",
        "followers.follower.after_convergence.bearing_rms_error_deg",
        "followers.follower.after_convergence.bearing_max_abs_error_deg",
        "followers.follower.after_convergence.slot_error_rms_m",
        "followers.follower.after_convergence.slot_error_max_m",
        "followers.follower.contact_fraction",
        "followers.follower.sonar.ping_rate_hz",
        "followers.follower.sonar.other_vehicle_detections",
        "followers.follower.sonar.target_in_fov_percent",
        "followers.follower.sonar.first_track_at_s",
        "followers.follower.sonar.time_in_state.searching_s",
        "followers.follower.sonar.bearing_meas_rms_error_deg",
        "followers.follower.sonar.bearing_est_rms_error_deg",
        "followers.f999.after_convergence.bearing_max_abs_error_deg",
        "followers.port_wing_3.sonar.time_in_state.tentative_s",
        "separation.min_separation_m",
        "separation.min_at_s",
        "separation.events_not_listed",
        "final_states.leader.r_radps",
    ];

    #[test]
    fn panel_titles_fit_their_panels_and_keep_the_unit() {
        for name in NAMES {
            let (title, px) = panel_title(name);
            assert!(
                text_width(&title, px) <= PANEL_W - 20,
                "{name}: {title:?} at {px} px is {} px wide",
                text_width(&title, px)
            );
            if let Some(u) = unit_of(name) {
                assert!(title.ends_with(&format!("({u})")), "{name}: {title}");
            }
            assert!(!title.starts_with('…'), "{name}: {title}");
        }
        assert_eq!(
            panel_title("followers.follower.after_convergence.range_rms_error_m").0,
            "follower: range RMS error after convergence (m)"
        );
        assert_eq!(
            describe("followers.follower.sonar.time_in_state.tracking_s").title(),
            "follower: sonar time tracking (s)"
        );
        assert_eq!(
            describe("waypoints.leader.reached_s.3").title(),
            "leader: reached WP4 (s)"
        );
        assert_eq!(describe("end_time_s").title(), "end time (s)");
    }

    #[test]
    fn an_overlong_title_is_cut_short_keeping_its_unit() {
        let name = format!(
            "followers.{}.after_convergence.range_rms_error_m",
            "x".repeat(80)
        );
        let (title, px) = panel_title(&name);
        assert!(text_width(&title, px) <= PANEL_W - 20, "{title}");
        assert!(title.ends_with("… (m)") || title.contains('…') && title.ends_with("(m)"));
    }

    #[test]
    fn units_come_from_the_names() {
        for (name, unit) in [
            ("followers.f.after_convergence.range_rms_error_m", Some("m")),
            (
                "followers.f.after_convergence.bearing_rms_error_deg",
                Some("deg"),
            ),
            ("vehicles.leader.mission.speed_mps", Some("m/s")),
            ("followers.f.time_to_converge_s", Some("s")),
            ("followers.f.sonar.ping_rate_hz", Some("Hz")),
            ("final_states.f.r_radps", Some("rad/s")),
            ("followers.f.sonar.target_in_fov_percent", Some("%")),
            ("waypoints.leader.reached_s.3", Some("s")),
            ("current.north", Some("m/s")),
            ("followers.f.sonar.pings", None),
            ("followers.f.contact_fraction", None),
        ] {
            assert_eq!(unit_of(name), unit, "{name}");
        }
        assert_eq!(axis_label("current.north"), "current.north (m/s)");
        assert_eq!(
            axis_label("vehicles.follower.follow.range_m"),
            "vehicles.follower.follow.range_m (m)"
        );
        assert_eq!(axis_label("formation.count"), "formation.count");
    }

    /// A run: the varied keys' values and the metrics.
    type Run = (Vec<Cell>, Vec<(&'static str, Cell)>);

    fn table(keys: &[&str], runs: &[Run]) -> Table {
        let keys: Vec<String> = keys.iter().map(|k| k.to_string()).collect();
        let rows = runs
            .iter()
            .enumerate()
            .map(|(i, (values, metrics))| Row {
                run: i,
                id: format!("{i:016x}"),
                values: keys.iter().cloned().zip(values.iter().cloned()).collect(),
                seed: 1,
                status: Status::Ok,
                error: None,
                metrics: metrics
                    .iter()
                    .map(|(k, v)| (k.to_string(), v.clone()))
                    .collect(),
            })
            .collect();
        Table::new(&keys, rows)
    }

    #[test]
    fn varied_keys_are_not_plotted_as_metrics() {
        // The commanded range and bearing restate the varied keys: the range
        // as a float for a whole-number key, the bearing in degrees.
        let runs: Vec<Run> = [(8, -10), (10, 0), (12, 10), (12, -10)]
            .iter()
            .enumerate()
            .map(|(i, &(r, b))| {
                (
                    vec![Cell::Int(r), Cell::Int(b)],
                    vec![
                        ("followers.f.range_cmd_m", Cell::Float(r as f64)),
                        ("followers.f.bearing_cmd_deg", Cell::Float(b as f64)),
                        (
                            "followers.f.bearing_cmd_rad",
                            Cell::Float((b as f64).to_radians()),
                        ),
                        (
                            "followers.f.after_convergence.range_rms_error_m",
                            Cell::Float(0.1 * i as f64 + 0.05),
                        ),
                    ],
                )
            })
            .collect();
        let t = table(
            &["vehicles.f.follow.range_m", "vehicles.f.follow.bearing_deg"],
            &runs,
        );
        let chosen: Vec<&str> = select_metrics(&t, &[])
            .unwrap()
            .iter()
            .map(|c| c.name.as_str())
            .collect();
        assert_eq!(chosen, ["followers.f.after_convergence.range_rms_error_m"]);
        // Named, an echo is still never plotted against its own key.
        let named = vec!["followers.f.range_cmd_m".to_string()];
        let metrics = select_metrics(&t, &named).unwrap();
        let dir = tempfile::tempdir().unwrap();
        let written = write_all(dir.path(), &t, &[false, false], &metrics).unwrap();
        assert_eq!(written, ["vs_vehicles_f_follow_bearing_deg.png"]);
        // A metric that merely grows with a key is no echo.
        let k = t.column("vehicles.f.follow.range_m").unwrap();
        let m = t
            .column("followers.f.after_convergence.range_rms_error_m")
            .unwrap();
        assert!(!echoes(m, k));
        assert!(echoes(
            t.column("followers.f.bearing_cmd_rad").unwrap(),
            t.column("vehicles.f.follow.bearing_deg").unwrap()
        ));
    }

    #[test]
    fn groups_of_the_other_keys_share_one_legend_entry_each() {
        let runs: Vec<Run> = (0..6)
            .map(|i| {
                (
                    vec![
                        Cell::Float((i / 2) as f64 * 0.1),
                        Cell::Float([-0.1, 0.1][i % 2]),
                    ],
                    vec![("end_time_s", Cell::Float(500.0 + i as f64))],
                )
            })
            .collect();
        let t = table(&["current.north", "current.east"], &runs);
        let x = t.column("current.north").unwrap();
        let others = [t.column("current.east").unwrap()];
        let g = Groups::new(x, &others);
        assert_eq!(g.tags, ["east=-0.1", "east=0.1"]);
        assert_eq!(g.legend().entries.len(), 2);
        assert_eq!(g.of_row, [0, 1, 0, 1, 0, 1]);
        // Seven combinations or more are pooled, with no legend.
        let many: Vec<Run> = (0..7)
            .map(|i| {
                (
                    vec![Cell::Int(0), Cell::Int(i)],
                    vec![("end_time_s", Cell::Float(1.0))],
                )
            })
            .collect();
        let t = table(&["a", "b"], &many);
        let g = Groups::new(t.column("a").unwrap(), &[t.column("b").unwrap()]);
        assert!(g.pooled && g.legend().is_empty());
    }

    #[test]
    fn fit_shrinks_the_font_before_cutting() {
        register_font();
        let s = "follower: range RMS error after convergence (m)";
        let (t, px) = fit(s, text_width(s, 13), (15, 12));
        assert_eq!((t.as_str(), px), (s, 13));
    }
}
