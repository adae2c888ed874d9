//! Which vehicles' work runs where: one core for small worlds, all cores for
//! fleets. Each vehicle's work reads only shared, start-of-step data and
//! writes only that vehicle's own parts, so the results do not depend on the
//! thread count.

/// Fleets at least this large run their stages on all cores.
const PARALLEL_FROM: usize = 128;

/// Parallel work over `n` vehicles is cut into pieces of at least this many
/// (two per thread).
fn min_len(n: usize) -> usize {
    (n / (2 * rayon::current_num_threads())).max(64)
}

/// Per-vehicle lists cut together: a slice, or a pair of cuttable lists of
/// the same length (nest pairs for more).
pub(super) trait Lanes: Sized + Send {
    /// The number of vehicles.
    fn len(&self) -> usize;
    /// The first `k` vehicles and the rest.
    fn split_at(self, k: usize) -> (Self, Self);
}

impl<T: Send> Lanes for &mut [T] {
    #[inline]
    fn len(&self) -> usize {
        <[T]>::len(self)
    }
    #[inline]
    fn split_at(self, k: usize) -> (Self, Self) {
        self.split_at_mut(k)
    }
}

impl<A: Lanes, B: Lanes> Lanes for (A, B) {
    #[inline]
    fn len(&self) -> usize {
        self.0.len()
    }
    #[inline]
    fn split_at(self, k: usize) -> (Self, Self) {
        let (a0, a1) = self.0.split_at(k);
        let (b0, b1) = self.1.split_at(k);
        ((a0, b0), (a1, b1))
    }
}

/// Runs `f(first_id, lanes)` over the vehicles: all at once on this core for
/// a small world, in pieces on all cores for a fleet (split in halves with
/// `rayon::join`, so that nothing is allocated).
#[inline]
pub(super) fn each<L: Lanes>(lanes: L, f: impl Fn(usize, L) + Sync) {
    let n = lanes.len();
    if n < PARALLEL_FROM {
        f(0, lanes);
        return;
    }
    halves(0, lanes, min_len(n), &f);
}

fn halves<L: Lanes>(first: usize, lanes: L, piece: usize, f: &(impl Fn(usize, L) + Sync)) {
    let n = lanes.len();
    if n <= piece {
        f(first, lanes);
        return;
    }
    // Cut at a whole number of pieces, so that every piece but the last is whole.
    let k = (n / 2).div_ceil(piece) * piece;
    let (a, b) = lanes.split_at(k);
    rayon::join(
        || halves(first, a, piece, f),
        || halves(first + k, b, piece, f),
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_vehicle_is_visited_once_with_its_id() {
        for n in [0, 1, 127, 128, 129, 1000, 4097] {
            let mut seen = vec![0usize; n];
            let mut ids = vec![usize::MAX; n];
            each(
                (&mut seen[..], &mut ids[..]),
                |first, (seen, ids): (&mut [usize], &mut [usize])| {
                    for (k, (s, id)) in seen.iter_mut().zip(ids.iter_mut()).enumerate() {
                        *s += 1;
                        *id = first + k;
                    }
                },
            );
            assert!(seen.iter().all(|&s| s == 1), "{n}");
            assert!(ids.iter().enumerate().all(|(i, &id)| id == i), "{n}");
        }
    }
}
