//! Cache hints for the fleet loop: a fleet's followers each own a few
//! kilobytes spread over the heap, more than a core's cache holds for a whole
//! step, so the loop asks for a follower's memory before it reads it. Hints
//! only: they change no result.

/// Asks for the cache lines holding `len` bytes from `p` (at most `max_lines`
/// of them); nothing on targets without a prefetch instruction.
#[inline(always)]
pub(crate) fn prefetch_bytes(p: *const u8, len: usize, max_lines: usize) {
    let lines = len.div_ceil(64).min(max_lines);
    for k in 0..lines {
        prefetch(p.wrapping_add(64 * k));
    }
}

/// Asks for the cache line at `p`.
#[inline(always)]
pub(crate) fn prefetch<T>(p: *const T) {
    #[cfg(target_arch = "x86_64")]
    // SAFETY: a prefetch does not access memory; any address is allowed.
    #[allow(unused_unsafe)]
    unsafe {
        use std::arch::x86_64::{_MM_HINT_T0, _mm_prefetch};
        _mm_prefetch::<_MM_HINT_T0>(p as *const i8);
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = p;
}

/// Asks for the memory of a value and of the slice it points to.
#[inline(always)]
pub(crate) fn prefetch_slice<T>(s: &[T], max_lines: usize) {
    prefetch_bytes(s.as_ptr() as *const u8, std::mem::size_of_val(s), max_lines);
}
