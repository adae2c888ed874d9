//! The palette and how a run's vehicles are coloured ([`Colours`]): each its
//! own colour up to twelve, else by groups of rank in the fleet.

use plotters::prelude::*;

use super::PlotInput;

/// Distinct colours, the leader's first; vehicle `i` of a run is `PALETTE[i]` in
/// every plot of that run. Twelve, pairwise at least 30 apart in CIELAB and
/// dark enough to read on white, so a run of up to twelve vehicles never shows
/// two in one colour; larger fleets are coloured by groups ([`Colours`]).
pub(crate) const PALETTE: [RGBColor; 12] = [
    RGBColor(200, 30, 30),   // red
    RGBColor(20, 140, 60),   // green
    RGBColor(30, 80, 200),   // blue
    RGBColor(220, 140, 0),   // orange
    RGBColor(140, 40, 160),  // purple
    RGBColor(0, 150, 160),   // teal
    RGBColor(140, 90, 40),   // brown
    RGBColor(230, 100, 180), // pink
    RGBColor(110, 110, 110), // grey
    RGBColor(150, 170, 0),   // olive
    RGBColor(20, 30, 100),   // navy
    RGBColor(90, 170, 240),  // sky
];

/// Followers of a large fleet by rank (follow links from the leader), front to
/// back: a ramp (viridis) so the colour reads as depth in the fleet.
const RANK_RAMP: [RGBColor; 6] = [
    RGBColor(68, 1, 84),
    RGBColor(65, 68, 135),
    RGBColor(42, 120, 142),
    RGBColor(34, 168, 132),
    RGBColor(122, 209, 81),
    RGBColor(170, 205, 30),
];

/// Vehicles caught in a follow loop (no path to a mission vehicle).
const LOOP_GREY: RGBColor = RGBColor(150, 150, 150);

/// The `i`-th colour of the palette (repeating past its end: callers with more
/// series than colours group them first).
pub(crate) fn color(i: usize) -> RGBColor {
    PALETTE[i % PALETTE.len()]
}

/// How a run's vehicles are coloured: each its own palette colour when they
/// fit, else by groups — the mission vehicles (the leader), then the followers
/// in up to six bands of rank, rank being the number of follow links between a
/// follower and the mission vehicle its chain ends at.
#[derive(Debug, Clone, PartialEq)]
pub(crate) struct Colours {
    /// Colour of each vehicle, in arena order.
    pub of: Vec<RGBColor>,
    /// Group of each vehicle, an index into `groups`.
    pub group: Vec<usize>,
    /// A legend entry per group: a label and a colour.
    pub groups: Vec<(String, RGBColor)>,
    /// Whether vehicles share colours (more than the palette holds).
    pub grouped: bool,
}

impl Colours {
    /// Colours for vehicles named `names` where follower `i` follows
    /// `targets[i]` (an index into `names`; None for mission vehicles).
    pub fn new(names: &[String], targets: &[Option<usize>]) -> Colours {
        let n = names.len();
        if n <= PALETTE.len() {
            return Colours {
                of: (0..n).map(color).collect(),
                group: (0..n).collect(),
                groups: names
                    .iter()
                    .enumerate()
                    .map(|(i, s)| (s.clone(), color(i)))
                    .collect(),
                grouped: false,
            };
        }
        let rank = ranks(targets);
        let max_rank = rank.iter().flatten().copied().max().unwrap_or(0);
        let bands = max_rank.clamp(1, RANK_RAMP.len());
        let width = max_rank.div_ceil(bands).max(1);
        // Group 0: mission vehicles; 1..=bands: ranks; then loops.
        let group_of = |r: Option<usize>| match r {
            Some(0) => 0,
            Some(r) => 1 + (r - 1) / width,
            None => bands + 1,
        };
        let mut count = vec![0usize; bands + 2];
        for r in &rank {
            count[group_of(*r)] += 1;
        }
        let mut groups: Vec<(String, RGBColor)> = Vec::new();
        let mut index = vec![usize::MAX; bands + 2];
        for (g, &k) in count.iter().enumerate() {
            if k == 0 {
                continue;
            }
            let (label, c) = if g == 0 {
                let label = if k == 1 {
                    let i = rank.iter().position(|r| *r == Some(0)).unwrap_or(0);
                    names[i].clone()
                } else {
                    format!("{k} mission vehicles")
                };
                (label, PALETTE[0])
            } else if g <= bands {
                let lo = (g - 1) * width + 1;
                let hi = (g * width).min(max_rank);
                let ranks = if lo == hi {
                    format!("rank {lo}")
                } else {
                    format!("ranks {lo}-{hi}")
                };
                let at = if bands == 1 {
                    0
                } else {
                    (g - 1) * (RANK_RAMP.len() - 1) / (bands - 1)
                };
                (format!("{k} followers, {ranks}"), RANK_RAMP[at])
            } else {
                (format!("{k} in a follow loop"), LOOP_GREY)
            };
            index[g] = groups.len();
            groups.push((label, c));
        }
        let group: Vec<usize> = rank.iter().map(|r| index[group_of(*r)]).collect();
        Colours {
            of: group.iter().map(|&g| groups[g].1).collect(),
            group,
            groups,
            grouped: true,
        }
    }

    /// The colouring of a run's plots.
    pub(crate) fn of_run(p: &PlotInput<'_>) -> Colours {
        let names: Vec<String> = p.series.iter().map(|s| s.name.clone()).collect();
        let mut targets = vec![None; names.len()];
        for f in &p.summary.followers {
            let (Some(i), Some(t)) = (
                names.iter().position(|n| *n == f.name),
                names.iter().position(|n| *n == f.target),
            ) else {
                continue;
            };
            targets[i] = Some(t);
        }
        Colours::new(&names, &targets)
    }
}

/// Each vehicle's rank: 0 for a vehicle with no target, else one more than its
/// target's; None for a vehicle whose chain of targets loops.
fn ranks(targets: &[Option<usize>]) -> Vec<Option<usize>> {
    let n = targets.len();
    let mut rank: Vec<Option<usize>> = vec![None; n];
    for start in 0..n {
        // Walk up to a vehicle whose rank is known or that has no target.
        let mut chain = Vec::new();
        let mut at = start;
        let base = loop {
            if let Some(r) = rank[at] {
                break Some(r);
            }
            match targets[at] {
                None => {
                    rank[at] = Some(0);
                    break Some(0);
                }
                Some(t) if t < n && chain.len() <= n => {
                    chain.push(at);
                    at = t;
                }
                _ => break None,
            }
        };
        for (k, &v) in chain.iter().rev().enumerate() {
            rank[v] = base.map(|b| b + k + 1);
        }
    }
    rank
}

#[cfg(test)]
mod tests {
    use super::*;

    /// CIELAB of an sRGB colour (D65).
    fn lab(c: RGBColor) -> [f64; 3] {
        let lin = |u: u8| {
            let u = u as f64 / 255.0;
            if u > 0.04045 {
                ((u + 0.055) / 1.055).powf(2.4)
            } else {
                u / 12.92
            }
        };
        let (r, g, b) = (lin(c.0), lin(c.1), lin(c.2));
        let x = (0.4124 * r + 0.3576 * g + 0.1805 * b) / 0.95047;
        let y = 0.2126 * r + 0.7152 * g + 0.0722 * b;
        let z = (0.0193 * r + 0.1192 * g + 0.9505 * b) / 1.08883;
        let f = |t: f64| {
            if t > 0.008856 {
                t.cbrt()
            } else {
                7.787 * t + 16.0 / 116.0
            }
        };
        let (fx, fy, fz) = (f(x), f(y), f(z));
        [116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz)]
    }

    fn delta_e(a: RGBColor, b: RGBColor) -> f64 {
        let (a, b) = (lab(a), lab(b));
        ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2) + (a[2] - b[2]).powi(2)).sqrt()
    }

    fn names(n: usize) -> Vec<String> {
        std::iter::once("leader".to_string())
            .chain((1..n).map(|i| format!("f{i}")))
            .collect()
    }

    #[test]
    fn palette_gives_up_to_twelve_vehicles_distinct_colours() {
        for (i, &a) in PALETTE.iter().enumerate() {
            assert!(lab(a)[0] <= 70.0, "colour {i} too light to read on white");
            for (j, &b) in PALETTE.iter().enumerate().skip(i + 1) {
                let d = delta_e(a, b);
                assert!(d >= 30.0, "colours {i} and {j} are only {d:.1} apart");
            }
        }
        // The old fault: the leader and the 6th follower, the 1st and the 7th.
        for n in 1..=PALETTE.len() {
            let chain: Vec<Option<usize>> = (0..n).map(|i| i.checked_sub(1)).collect();
            let c = Colours::new(&names(n), &chain);
            assert!(!c.grouped);
            assert_eq!(c.groups.len(), n);
            for i in 0..n {
                for j in i + 1..n {
                    assert_ne!(c.of[i], c.of[j], "{n} vehicles: {i} and {j} share a colour");
                }
            }
        }
    }

    #[test]
    fn a_large_fleet_is_coloured_by_rank_with_a_legend_entry_a_group() {
        // A leader, 36 column heads in a chain, each heading a column of 27.
        let n = 1000;
        let mut targets = vec![None; n];
        for (i, t) in targets.iter_mut().enumerate().skip(1) {
            *t = Some(if i <= 36 { i - 1 } else { i - 36 });
        }
        let c = Colours::new(&names(n), &targets);
        assert!(c.grouped);
        assert!(c.groups.len() <= 1 + RANK_RAMP.len(), "{:?}", c.groups);
        assert_eq!(c.groups[0], ("leader".to_string(), PALETTE[0]));
        assert_eq!(c.group[0], 0);
        let total: usize = c.groups[1..]
            .iter()
            .map(|(l, _)| l.split(' ').next().unwrap().parse::<usize>().unwrap())
            .sum();
        assert_eq!(total, n - 1, "{:?}", c.groups);
        for i in 0..c.groups.len() {
            for j in i + 1..c.groups.len() {
                assert!(
                    delta_e(c.groups[i].1, c.groups[j].1) >= 20.0,
                    "groups {i}, {j}"
                );
            }
        }
        // Front to back: a follower's group is never before its target's.
        for (i, t) in targets.iter().enumerate() {
            if let Some(t) = t {
                assert!(c.group[i] >= c.group[*t]);
            }
        }
        assert!(
            c.groups[1].0.contains("followers, ranks 1-"),
            "{:?}",
            c.groups[1]
        );
    }

    #[test]
    fn followers_in_a_follow_loop_get_a_group_of_their_own() {
        let targets: Vec<Option<usize>> = (0..20)
            .map(|i| match i {
                0 => None,
                17 => Some(18),
                18 => Some(19),
                19 => Some(17),
                i => Some(i - 1),
            })
            .collect();
        let r = ranks(&targets);
        assert_eq!(r[0], Some(0));
        assert_eq!(r[16], Some(16));
        assert_eq!(&r[17..], &[None, None, None]);
        let c = Colours::new(&names(20), &targets);
        assert_eq!(
            c.groups.last().unwrap(),
            &("3 in a follow loop".to_string(), LOOP_GREY)
        );
    }
}
