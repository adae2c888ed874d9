//! The range figure: each follower's range to its target against time, with
//! a close-up after convergence when it shows more (Figs. 9 and 16).

use plotters::coord::Shift;
use plotters::prelude::*;

use super::colours::Colours;
use super::followers::{series_colour, shown_followers, shown_note};
use super::ink::{Frame, Ink};
use super::legend::{Legend, Mark, chart_with_legend};
use super::panel::{PANEL, mesh, reference_line};
use super::style::{commanded, num};
use super::window::time_axis;
use super::{PlotInput, PlotResult};

/// The panels of the range plot: the whole run, and a close-up after the
/// followers have converged when that shows something the first panel does
/// not. With followers that start converged (or a close-up hardly narrower)
/// there is one panel, its range fitted to the data.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct RangePlan {
    /// Range limits of the main panel, m.
    full: (f64, f64),
    /// Whether every follower drawn was converged from its first sample.
    converged_from_start: bool,
    /// Start time and range limits of the close-up.
    pub closeup: Option<(f64, (f64, f64))>,
}

impl RangePlan {
    pub fn new(p: &PlotInput<'_>, c: &Colours) -> RangePlan {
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

/// Draws the range figure: one panel, or two with the close-up of `plan`.
pub(super) fn range<DB: DrawingBackend>(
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

/// A panel of the shown followers' range from `t_from` on, with its legend
/// when `with_legend`.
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::output::plots::fixtures::{follower, input, summary};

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
}
