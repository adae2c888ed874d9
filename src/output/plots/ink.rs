//! Where the data is: what covers a plot area ([`Ink`], on a grid of cells,
//! marked in data coordinates through a [`Frame`]), and where a legend's box
//! goes clear of it ([`place`]).

use std::ops::Range;

use plotters::prelude::*;

use super::panel::XyChart;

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
pub(super) const LEGEND_INSET: i32 = 8;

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

#[cfg(test)]
mod tests {
    use super::*;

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
}
