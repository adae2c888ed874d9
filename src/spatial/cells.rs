//! What the uniform grids share: a point's cell, a rectangle of cells stored
//! row by row, and the counting sort that lists items by cell, so that the
//! items of one cell sit side by side in memory.

/// floor() as an integer without a libm call (baseline x86-64 has no rounding
/// instruction); exact for |v| < 2^53, saturating at the ends of i64.
#[inline]
pub(crate) fn floor_i64(v: f64) -> i64 {
    let i = v as i64;
    if (i as f64) > v {
        i.saturating_sub(1)
    } else {
        i
    }
}

/// The cells `x0..x0 + rows` (north) by `y0..y0 + cols` (east), cell
/// coordinates, stored row-major.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct CellRect {
    pub x0: i64,
    pub y0: i64,
    pub rows: usize,
    pub cols: usize,
}

impl CellRect {
    /// The row-major index of cell `c` (inside the rectangle).
    #[inline]
    pub fn slot(&self, c: (i64, i64)) -> usize {
        (c.0 - self.x0) as usize * self.cols + (c.1 - self.y0) as usize
    }

    /// The cells of `lo..=hi` inside the rectangle, as rows `r0..=r1` and
    /// columns `c0..=c1` counted from its first cell; None if none are.
    #[inline]
    pub fn clip(&self, lo: (i64, i64), hi: (i64, i64)) -> Option<(usize, usize, usize, usize)> {
        let r0 = lo.0.max(self.x0);
        let r1 = hi.0.min(self.x0 + (self.rows - 1) as i64);
        let c0 = lo.1.max(self.y0);
        let c1 = hi.1.min(self.y0 + (self.cols - 1) as i64);
        if r0 > r1 || c0 > c1 {
            return None;
        }
        Some((
            (r0 - self.x0) as usize,
            (r1 - self.x0) as usize,
            (c0 - self.y0) as usize,
            (c1 - self.y0) as usize,
        ))
    }
}

/// Items listed by slot (a counting sort): the items of slot `s` are
/// `ids[start[s]..start[s + 1]]`, in increasing order. An item may be listed
/// in several slots.
#[derive(Debug, Clone, Default)]
pub(crate) struct Bins {
    /// Slot start offsets into `ids` (len = slots + 1).
    pub start: Vec<u32>,
    /// Scratch copy of `start` used while filling.
    next: Vec<u32>,
    /// Item indices sorted by slot.
    pub ids: Vec<u32>,
}

impl Bins {
    /// Lists items `0..items` in `slots` slots, item `i` in each of
    /// `slots_of(i)`, calling `place(k, i)` as item `i` takes position `k` of
    /// `ids`. Keeps room for `room` slots, so that later sorts up to that
    /// size allocate nothing.
    #[inline]
    pub fn sort<S: Iterator<Item = usize>>(
        &mut self,
        slots: usize,
        room: usize,
        items: usize,
        slots_of: impl Fn(usize) -> S,
        mut place: impl FnMut(usize, usize),
    ) {
        for v in [&mut self.start, &mut self.next] {
            v.clear();
            v.reserve(room.max(slots + 1));
        }
        self.start.resize(slots + 1, 0);
        for i in 0..items {
            for s in slots_of(i) {
                self.start[s + 1] += 1;
            }
        }
        for s in 0..slots {
            self.start[s + 1] += self.start[s];
        }
        self.ids.clear();
        self.ids.resize(self.start[slots] as usize, 0);
        self.next.extend_from_slice(&self.start);
        for i in 0..items {
            for s in slots_of(i) {
                let k = self.next[s] as usize;
                self.next[s] += 1;
                self.ids[k] = i as u32;
                place(k, i);
            }
        }
    }

    /// Where the items of slot `s` are in `ids`: `ids[a..b]`.
    #[inline]
    pub fn span(&self, s: usize) -> (usize, usize) {
        (self.start[s] as usize, self.start[s + 1] as usize)
    }
}
