//! SIGINT and SIGTERM (Ctrl-C, a batch scheduler's time limit) during a sweep:
//! remember the signal so the sweep stops starting runs, lets the runs in
//! flight finish, commits them and exits. Further signals change nothing (some
//! senders, such as `timeout`, signal twice); SIGKILL or SIGQUIT still end the
//! process at once.

use std::sync::atomic::{AtomicI32, Ordering};

static CAUGHT: AtomicI32 = AtomicI32::new(0);

/// The signal caught since [`catch`], if any.
pub fn caught() -> Option<i32> {
    match CAUGHT.load(Ordering::SeqCst) {
        0 => None,
        s => Some(s),
    }
}

#[cfg(unix)]
extern "C" fn on_signal(sig: libc::c_int) {
    // Storing to an atomic is async-signal-safe; the first signal is kept.
    let _ = CAUGHT.compare_exchange(0, sig, Ordering::SeqCst, Ordering::SeqCst);
}

/// Installs the handlers (a no-op off Unix).
pub fn catch() {
    #[cfg(unix)]
    // SAFETY: the handler only stores to an atomic.
    unsafe {
        let h = on_signal as extern "C" fn(libc::c_int) as libc::sighandler_t;
        libc::signal(libc::SIGINT, h);
        libc::signal(libc::SIGTERM, h);
    }
}
