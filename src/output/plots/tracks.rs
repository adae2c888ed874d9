//! The map figures, east horizontal and north vertical: the tracks of a whole
//! run, the initial rendezvous and the close-ups with a current, each with its
//! waypoint labels and legend placed off the tracks.

use std::error::Error;

use plotters::coord::Shift;
use plotters::prelude::*;

use super::colours::Colours;
use super::ink::{Frame, Ink, LEGEND_INSET, place};
use super::legend::{Legend, LegendSpot, Mark};
use super::map::{WP_FONT, clip_to_window, crab_angles, hull, hull_samples, label_spot};
use super::panel::{CAPTION_GAP, PanelStyle, XyChart, build, captioned, mesh};
use super::style::text_size;
use super::window::Window;
use super::{PlotInput, Series};

/// Above this many vehicles tracks are drawn thin and unmarked.
const BIG_FLEET: usize = 30;

/// A map figure: tracks in a window of space and time.
pub(super) struct TrackFigure {
    /// Caption.
    pub title: String,
    /// What the map shows.
    pub window: Window,
    /// A dot every this many samples.
    pub mark_every: usize,
    /// Hull outlines along the headings and the mean crab angles (close-ups).
    pub outlines: bool,
}

/// Extra width for a legend put beside a map, pixels.
const ROOM_GAP: u32 = 16;

/// A figure's size in pixels and, when its legend goes beside the map, the
/// map's width.
type MapLayout = ((u32, u32), Option<u32>);

impl TrackFigure {
    /// The figure's size for a map `long` pixels on its long side, and the
    /// width of the map part when the legend cannot go on the map without
    /// covering a track, a waypoint or a label (it then goes beside it).
    pub fn layout(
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

/// The legend of a map figure: an entry a vehicle (with its crab angle in a
/// close-up) or, in a large fleet, a group.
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
pub(super) fn tracks<DB: DrawingBackend>(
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
