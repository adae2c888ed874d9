//! The followers the range and bearing figures draw, and their colours.

use plotters::prelude::*;

use super::PlotInput;
use super::colours::{Colours, color};

/// Followers drawn in the range and bearing plots of a large fleet (one
/// coloured by groups): its first ones, each in a colour of its own.
const SERIES_MAX_GROUPED: usize = 6;

/// The followers drawn in the range and bearing plots, by vehicle index: all
/// of them when each has a colour of its own, else the first
/// [`SERIES_MAX_GROUPED`].
pub(super) fn shown_followers(p: &PlotInput<'_>, c: &Colours) -> Vec<usize> {
    let max = if c.grouped {
        SERIES_MAX_GROUPED
    } else {
        usize::MAX
    };
    (0..p.series.len())
        .filter(|&i| matches!(p.commands.get(i), Some(Some(_))))
        .take(max)
        .collect()
}

/// The colour of the `k`-th shown follower, vehicle `i`: its own when vehicles
/// have their own colours, else one of the palette's in turn.
pub(super) fn series_colour(c: &Colours, k: usize, i: usize) -> RGBColor {
    if c.grouped { color(1 + k) } else { c.of[i] }
}

/// "(the first 6 of 999 followers)" when not all followers are shown.
pub(super) fn shown_note(p: &PlotInput<'_>, shown: &[usize]) -> String {
    let n = p.commands.iter().filter(|c| c.is_some()).count();
    if shown.len() < n {
        format!(" (the first {} of {n} followers)", shown.len())
    } else {
        String::new()
    }
}
