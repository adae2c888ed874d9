//! Thinning long series for display.

/// The smallest stride that brings `n` samples to at most `budget`.
pub fn stride_for(n: usize, budget: usize) -> usize {
    n.div_ceil(budget.max(1)).max(1)
}

/// Indices of a series thinned to about `points` for plotting: the series is
/// cut into `points / 2` buckets and each keeps its minimum and its maximum
/// (in time order), so peaks survive; a bucket with only NaN keeps one NaN to
/// break the line. Series of at most `points` samples are kept whole.
pub fn min_max_decimate(t: &[f64], y: &[f64], points: usize) -> Vec<usize> {
    let n = y.len().min(t.len());
    if n <= points.max(2) {
        return (0..n).collect();
    }
    let buckets = (points / 2).max(1);
    let size = n.div_ceil(buckets);
    let mut out = Vec::with_capacity(2 * buckets);
    for start in (0..n).step_by(size) {
        let end = (start + size).min(n);
        let (mut lo, mut hi) = (None::<usize>, None::<usize>);
        for i in start..end {
            if y[i].is_nan() {
                continue;
            }
            if lo.is_none_or(|l| y[i] < y[l]) {
                lo = Some(i);
            }
            if hi.is_none_or(|h| y[i] > y[h]) {
                hi = Some(i);
            }
        }
        match (lo, hi) {
            (Some(a), Some(b)) if a == b => out.push(a),
            (Some(a), Some(b)) => {
                out.push(a.min(b));
                out.push(a.max(b));
            }
            _ => out.push(start),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stride_meets_the_budget() {
        assert_eq!(stride_for(17_380, 1_000_000), 1);
        assert_eq!(stride_for(1000 * 8690, 1_000_000), 9);
        for n in [1usize, 7, 999, 1000, 1001, 123_457] {
            for b in [1usize, 10, 1000] {
                let s = stride_for(n, b);
                assert!(n.div_ceil(s) <= b, "n {n} budget {b} stride {s}");
                assert!(s == 1 || n.div_ceil(s - 1) > b, "stride {s} not minimal");
            }
        }
    }

    #[test]
    fn min_max_keeps_the_extremes_and_the_budget() {
        let t: Vec<f64> = (0..10_000).map(|i| i as f64 * 0.1).collect();
        let mut y: Vec<f64> = t.iter().map(|t| (t * 0.37).sin()).collect();
        y[4321] = 7.5; // a one-sample spike
        y[777] = -3.0;
        for v in &mut y[5000..5100] {
            *v = f64::NAN;
        }
        let k = min_max_decimate(&t, &y, 500);
        assert!(k.len() <= 500, "{} points", k.len());
        assert!(k.windows(2).all(|w| w[0] < w[1]), "in time order");
        assert!(k.contains(&4321) && k.contains(&777), "spikes kept");
        assert!(k.iter().any(|&i| y[i].is_nan()), "gap kept");
        let short = min_max_decimate(&t[..100], &y[..100], 500);
        assert_eq!(short, (0..100).collect::<Vec<_>>());
    }
}
