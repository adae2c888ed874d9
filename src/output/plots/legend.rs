//! Legends: entries of a mark and a label in a box ([`Legend`], [`Mark`]), or
//! in rows across a figure's header; and a panel built with its legend where
//! the data is not ([`chart_with_legend`]).

use std::error::Error;
use std::ops::Range;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

use super::PlotResult;
use super::ink::{Frame, Ink, place};
use super::panel::{CAPTION_GAP, PanelStyle, XyChart, build, captioned};
use super::style::text_width;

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

/// Where a legend is drawn: an area in pixels and the box's top left corner.
pub(crate) struct LegendSpot<DB: DrawingBackend> {
    /// The area, in pixels.
    pub area: DrawingArea<DB, Shift>,
    /// The box's top left corner in it.
    pub at: (i32, i32),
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

/// A built chart and where its legend goes (None for an empty legend).
pub(crate) type ChartAndLegend<'a, DB> = (XyChart<'a, DB>, Option<LegendSpot<DB>>);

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
