//! Long work with the GIL released that Ctrl-C still stops.
//!
//! Python notes a Ctrl-C in a flag that only its main thread, holding the
//! GIL, can read (`PyErr_CheckSignals`). Work that runs in Rust for long
//! calls a `poll` function every few steps: on the caller's thread, `poll`
//! takes the GIL back every 20 ms to read the flag; for work on rayon's pool
//! (a large fleet, a sweep), the caller's thread reads it while it waits and
//! `poll` reads what it found.

use std::cell::{Cell, RefCell};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc;
use std::time::{Duration, Instant};

use pyo3::prelude::*;

use crate::errors;

/// How often the flag is read.
pub const EVERY: Duration = Duration::from_millis(20);

/// Runs `work(poll)` with the GIL released, on this thread or (with
/// `on_pool`) on a thread of rayon's pool, so that a fleet's parallel loops
/// start from the pool. `work` calls `poll()` now and then and stops when it
/// returns true: the user pressed Ctrl-C, and this returns the
/// `KeyboardInterrupt`. A panic in `work` is `shoal.InternalError`.
pub fn detached<R: Send>(
    py: Python<'_>,
    on_pool: bool,
    work: impl FnOnce(&dyn Fn() -> bool) -> R + Send,
) -> PyResult<R> {
    let (result, interrupted) = if on_pool {
        py.detach(|| on_pool_thread(work))
    } else {
        py.detach(|| on_this_thread(work))
    };
    if let Some(e) = interrupted {
        return Err(e);
    }
    result.map_err(|p| errors::internal(&errors::panic_text(p.as_ref())))
}

type Outcome<R> = (Result<R, Box<dyn std::any::Any + Send>>, Option<PyErr>);

fn on_this_thread<R>(work: impl FnOnce(&dyn Fn() -> bool) -> R) -> Outcome<R> {
    let last = Cell::new(Instant::now());
    let seen: RefCell<Option<PyErr>> = RefCell::new(None);
    let poll = || {
        if seen.borrow().is_some() {
            return true;
        }
        if last.get().elapsed() < EVERY {
            return false;
        }
        last.set(Instant::now());
        match Python::attach(|py| py.check_signals()) {
            Ok(()) => false,
            Err(e) => {
                *seen.borrow_mut() = Some(e);
                true
            }
        }
    };
    let r = catch_unwind(AssertUnwindSafe(|| work(&poll)));
    (r, seen.into_inner())
}

fn on_pool_thread<R: Send>(work: impl FnOnce(&dyn Fn() -> bool) -> R + Send) -> Outcome<R> {
    let stop = AtomicBool::new(false);
    let (tx, rx) = mpsc::channel();
    let mut seen = None;
    let result = std::thread::scope(|s| {
        let stop = &stop;
        s.spawn(move || {
            let r = catch_unwind(AssertUnwindSafe(|| {
                rayon::scope(|_| work(&|| stop.load(Ordering::Relaxed)))
            }));
            let _ = tx.send(r);
        });
        loop {
            match rx.recv_timeout(EVERY) {
                Ok(r) => return r,
                Err(mpsc::RecvTimeoutError::Timeout) => {
                    if seen.is_none()
                        && let Err(e) = Python::attach(|py| py.check_signals())
                    {
                        seen = Some(e);
                        stop.store(true, Ordering::Relaxed);
                    }
                }
                Err(mpsc::RecvTimeoutError::Disconnected) => {
                    return Err(Box::new("the worker thread ended without a result")
                        as Box<dyn std::any::Any + Send>);
                }
            }
        }
    });
    (result, seen)
}

/// Runs `work`, which cannot poll (a sweep's plan being checked), on a
/// thread of its own with the GIL released, while this thread reads
/// Ctrl-C; at Ctrl-C this returns the `KeyboardInterrupt` at once and
/// leaves the thread to finish and drop its result.
pub fn abandonable<R: Send + 'static>(
    py: Python<'_>,
    work: impl FnOnce() -> R + Send + 'static,
) -> PyResult<R> {
    let (tx, rx) = mpsc::channel();
    std::thread::Builder::new()
        .name("shoal-plan".into())
        .spawn(move || {
            let _ = tx.send(catch_unwind(AssertUnwindSafe(work)));
        })
        .map_err(|e| pyo3::exceptions::PyOSError::new_err(format!("cannot start a thread: {e}")))?;
    py.detach(move || {
        loop {
            match rx.recv_timeout(EVERY) {
                Ok(r) => return r.map_err(|p| errors::internal(&errors::panic_text(p.as_ref()))),
                Err(mpsc::RecvTimeoutError::Timeout) => {
                    Python::attach(|py| py.check_signals())?;
                }
                Err(mpsc::RecvTimeoutError::Disconnected) => {
                    return Err(errors::internal("the worker thread ended without a result"));
                }
            }
        }
    })
}
