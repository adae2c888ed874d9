//! A uniform grid of boxes, built once: each item is listed in every cell
//! its bounding box touches (a compressed row of item indices per cell), so
//! that a query over a box, or the search for the item nearest a point,
//! reads only the cells near it and costs about the items there, not their
//! number. The world's obstacles are indexed so (`obstacle::Obstacles`, one
//! item per piece of an obstacle's boundary).

use super::cells::{Bins, CellRect, floor_i64};

/// Cells of an item's bounding box: low corner and high corner.
type Span = ((i64, i64), (i64, i64));

/// A grid of items by their bounding boxes.
#[derive(Debug, Clone)]
pub struct BoxGrid {
    cell_m: f64,
    inv_cell: f64,
    rect: CellRect,
    /// Cells of each item's box.
    spans: Vec<Span>,
    bins: Bins,
}

impl BoxGrid {
    /// Indexes items on cells of `cell_m` (positive) over the rectangle
    /// `lo`..`hi` (north, east, m) that holds their `boxes` (low and high
    /// corners, m).
    pub fn new(
        cell_m: f64,
        lo: (f64, f64),
        hi: (f64, f64),
        boxes: impl IntoIterator<Item = ((f64, f64), (f64, f64))>,
    ) -> BoxGrid {
        let inv_cell = 1.0 / cell_m;
        let cell = |p: (f64, f64)| (floor_i64(p.0 * inv_cell), floor_i64(p.1 * inv_cell));
        let spans: Vec<Span> = boxes.into_iter().map(|(a, b)| (cell(a), cell(b))).collect();
        let (origin, far) = (cell(lo), cell(hi));
        let rect = CellRect {
            x0: origin.0,
            y0: origin.1,
            rows: (far.0 - origin.0 + 1).max(1) as usize,
            cols: (far.1 - origin.1 + 1).max(1) as usize,
        };
        let mut bins = Bins::default();
        let slots = rect.rows * rect.cols;
        bins.sort(
            slots,
            slots + 1,
            spans.len(),
            |k| {
                let ((r0, c0), (r1, c1)) = spans[k];
                (r0..=r1).flat_map(move |r| (c0..=c1).map(move |c| rect.slot((r, c))))
            },
            |_, _| {},
        );
        BoxGrid {
            cell_m,
            inv_cell,
            rect,
            spans,
            bins,
        }
    }

    /// The cell's side, m.
    pub fn cell_m(&self) -> f64 {
        self.cell_m
    }

    /// Items indexed.
    pub fn len(&self) -> usize {
        self.spans.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.spans.is_empty()
    }

    #[inline]
    fn cell(&self, x: f64, y: f64) -> (i64, i64) {
        (floor_i64(x * self.inv_cell), floor_i64(y * self.inv_cell))
    }

    #[inline]
    fn items(&self, r: usize, c: usize) -> &[u32] {
        let (a, b) = self.bins.span(r * self.rect.cols + c);
        &self.bins.ids[a..b]
    }

    /// Every item whose bounding box may meet the box `lo`..`hi` (north,
    /// east, m), each once: an item is taken in the first cell (row, then
    /// column) where its cells and the box's overlap.
    #[inline]
    pub fn for_each_in_box(&self, lo: (f64, f64), hi: (f64, f64), mut f: impl FnMut(usize)) {
        if self.spans.is_empty() {
            return;
        }
        let Some((r0, r1, c0, c1)) = self.rect.clip(self.cell(lo.0, lo.1), self.cell(hi.0, hi.1))
        else {
            return;
        };
        let (x0, y0) = (self.rect.x0, self.rect.y0);
        for r in r0..=r1 {
            for c in c0..=c1 {
                for &k in self.items(r, c) {
                    let ((pr0, pc0), _) = self.spans[k as usize];
                    let first = ((pr0 - x0).max(r0 as i64), (pc0 - y0).max(c0 as i64));
                    if first == (r as i64, c as i64) {
                        f(k as usize);
                    }
                }
            }
        }
    }

    /// The item nearest (x north, y east) by `distance(item)`, with that
    /// distance (the first found of equals); None with no items. Searches
    /// rings of cells outward from the point's cell until no farther ring
    /// can hold anything nearer: `distance` must be at least the distance
    /// from the point to the item's bounding box.
    pub fn nearest(
        &self,
        x: f64,
        y: f64,
        mut distance: impl FnMut(usize) -> f64,
    ) -> Option<(f64, usize)> {
        if self.spans.is_empty() {
            return None;
        }
        let pc = (
            floor_i64(x * self.inv_cell).saturating_sub(self.rect.x0),
            floor_i64(y * self.inv_cell).saturating_sub(self.rect.y0),
        );
        let (rows, cols) = (self.rect.rows as i64, self.rect.cols as i64);
        // Chebyshev distance in cells from the point's cell to the grid.
        let out_r =
            pc.0.saturating_neg()
                .max(pc.0.saturating_sub(rows - 1))
                .max(0);
        let out_c =
            pc.1.saturating_neg()
                .max(pc.1.saturating_sub(cols - 1))
                .max(0);
        let k0 = out_r.max(out_c);
        let k_max = k0.saturating_add(rows.max(cols));
        let mut best = f64::INFINITY;
        let mut best_item = usize::MAX;
        for k in k0..=k_max {
            let mut visit = |r: i64, c: i64| {
                if r < 0 || c < 0 || r >= rows || c >= cols {
                    return;
                }
                for &id in self.items(r as usize, c as usize) {
                    let d = distance(id as usize);
                    if d < best {
                        best = d;
                        best_item = id as usize;
                    }
                }
            };
            if k == 0 {
                visit(pc.0, pc.1);
            } else {
                // The ring's cells inside the grid only: a point far outside
                // it costs a ring's width, not its length.
                let (r_lo, r_hi) = (pc.0.saturating_sub(k), pc.0.saturating_add(k));
                let (c_lo, c_hi) = (pc.1.saturating_sub(k), pc.1.saturating_add(k));
                for c in c_lo.max(0)..=c_hi.min(cols - 1) {
                    visit(r_lo, c);
                    visit(r_hi, c);
                }
                for r in (r_lo + 1).max(0)..=(r_hi - 1).min(rows - 1) {
                    visit(r, c_lo);
                    visit(r, c_hi);
                }
            }
            // Anything in a farther ring is at least k cells away.
            if best <= k as f64 * self.cell_m {
                break;
            }
        }
        (best_item != usize::MAX).then_some((best, best_item))
    }
}
