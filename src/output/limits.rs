//! What a run's output has room for: the free disk space where a run
//! directory goes, and the memory this process may still take (the
//! smallest of the available memory, the cgroup's `memory.max` less what it
//! uses, and the address-space limit), with what a run's trace would need of
//! them ([`TraceSize`]), so that a run too large for its room is refused
//! before it starts, with the figures.

use std::path::Path;

use super::run_writer::{TraceSize, human_bytes};

/// The room a run's output has.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Room {
    /// Free disk space where the run directory goes, bytes (None: unknown).
    pub disk_bytes: Option<u64>,
    /// Memory the process may still take, bytes, and what limits it (None:
    /// unknown).
    pub memory: Option<(u64, &'static str)>,
}

impl Room {
    /// The room for a run directory at `dir` (its nearest existing
    /// ancestor's file system) and for this process's memory.
    pub fn here(dir: &Path) -> Room {
        Room {
            disk_bytes: free_disk_bytes(dir),
            memory: memory_bytes(),
        }
    }
}

/// Why a run is refused before it starts: its output would not fit.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TooLarge {
    /// Its files would pass the free disk space.
    #[error(
        "the run would write up to {} ({}), more than the {} free on the disk of {}",
        human_bytes(*need as f64), what, human_bytes(*free as f64), dir
    )]
    Disk {
        /// The files' estimated size, bytes.
        need: u64,
        /// What the estimate is of.
        what: String,
        /// The free space, bytes.
        free: u64,
        /// Where.
        dir: String,
    },
    /// Its trace kept in memory would pass the memory the process may take.
    #[error(
        "the run would keep up to {} in memory ({}), more than the {} this process may take ({})",
        human_bytes(*need as f64), what, human_bytes(*room as f64), from
    )]
    Memory {
        /// The trace's estimated size in memory, bytes.
        need: u64,
        /// What the estimate is of.
        what: String,
        /// The memory left, bytes.
        room: u64,
        /// What limits it.
        from: &'static str,
    },
    /// Its output would pass the cap the caller stated.
    #[error(
        "the run would write up to {} ({}), more than the cap of {}",
        human_bytes(*need as f64), what, human_bytes(*cap as f64)
    )]
    Cap {
        /// The estimated size, bytes.
        need: u64,
        /// What the estimate is of.
        what: String,
        /// The cap, bytes.
        cap: u64,
    },
}

/// What `size` is of, in words: its rows and where the estimate stops.
fn what(size: &TraceSize) -> String {
    let every = match size.record_every {
        1 => "every step".to_string(),
        n => format!("every {n} steps"),
    };
    format!(
        "{} trace rows, a row {every} for {} steps x {} vehicles, if the run goes on to its time limit",
        size.rows, size.max_steps, size.vehicles
    )
}

/// Refuses a run whose files (trace and detections) would pass the free disk
/// space at `dir` or the cap `cap_bytes`.
pub fn check_disk(
    size: &TraceSize,
    room: &Room,
    dir: &Path,
    cap_bytes: Option<u64>,
) -> Result<(), TooLarge> {
    let need = size.file_bytes().ceil() as u64;
    if let Some(cap) = cap_bytes.filter(|&c| need > c) {
        return Err(TooLarge::Cap {
            need,
            what: what(size),
            cap,
        });
    }
    match room.disk_bytes {
        Some(free) if need > free => Err(TooLarge::Disk {
            need,
            what: what(size),
            free,
            dir: dir.display().to_string(),
        }),
        _ => Ok(()),
    }
}

/// Refuses a run whose trace kept in memory would pass the memory the
/// process may take or the cap `cap_bytes`.
pub fn check_memory(size: &TraceSize, room: &Room, cap_bytes: Option<u64>) -> Result<(), TooLarge> {
    let need = size.memory_bytes.ceil() as u64;
    if let Some(cap) = cap_bytes.filter(|&c| need > c) {
        return Err(TooLarge::Cap {
            need,
            what: what(size),
            cap,
        });
    }
    match room.memory {
        Some((left, from)) if need > left => Err(TooLarge::Memory {
            need,
            what: what(size),
            room: left,
            from,
        }),
        _ => Ok(()),
    }
}

/// Free space on the file system of `dir` (or of its nearest existing
/// ancestor), bytes, for an unprivileged writer.
pub fn free_disk_bytes(dir: &Path) -> Option<u64> {
    let mut at = Some(dir);
    while let Some(d) = at {
        let probe = if d.as_os_str().is_empty() {
            Path::new(".")
        } else {
            d
        };
        if probe.exists() {
            return statvfs_free(probe);
        }
        at = d.parent();
    }
    statvfs_free(Path::new("."))
}

#[cfg(unix)]
fn statvfs_free(p: &Path) -> Option<u64> {
    let s = rustix::fs::statvfs(p).ok()?;
    // A file system of no blocks (/proc, /sys) has no size to speak of:
    // writing there fails on its own, with the system's error.
    (s.f_blocks > 0).then(|| s.f_bavail.saturating_mul(s.f_frsize))
}

#[cfg(not(unix))]
fn statvfs_free(_p: &Path) -> Option<u64> {
    None
}

/// The memory this process may still take, bytes, and what limits it: the
/// smallest of the system's available memory (`MemAvailable`), what is left
/// under its cgroup's `memory.max`, and its address-space limit less what it
/// maps.
pub fn memory_bytes() -> Option<(u64, &'static str)> {
    let read = |p: &str| std::fs::read_to_string(p).ok();
    let mut best: Option<(u64, &'static str)> = None;
    let mut consider = |v: Option<u64>, from: &'static str| {
        if let Some(v) = v
            && best.is_none_or(|(b, _)| v < b)
        {
            best = Some((v, from));
        }
    };
    let meminfo = read("/proc/meminfo");
    consider(
        meminfo
            .as_deref()
            .and_then(|m| kib_field(m, "MemAvailable:")),
        "the memory available",
    );
    let cgroup = |file: &str| {
        read(&format!("/sys/fs/cgroup/{file}")).and_then(|s| s.trim().parse::<u64>().ok())
    };
    if let (Some(max), current) = (cgroup("memory.max"), cgroup("memory.current")) {
        consider(
            Some(max.saturating_sub(current.unwrap_or(0))),
            "the cgroup's memory.max",
        );
    }
    let status = read("/proc/self/status");
    let mapped = status.as_deref().and_then(|s| kib_field(s, "VmSize:"));
    let limit = read("/proc/self/limits").and_then(|l| address_space_limit(&l));
    consider(
        limit.map(|l| l.saturating_sub(mapped.unwrap_or(0))),
        "the address-space limit",
    );
    best
}

/// A `Name:   123 kB` field of /proc, bytes.
fn kib_field(text: &str, name: &str) -> Option<u64> {
    let line = text.lines().find(|l| l.starts_with(name))?;
    let kib: u64 = line[name.len()..].split_whitespace().next()?.parse().ok()?;
    Some(kib.saturating_mul(1024))
}

/// The soft address-space limit of `/proc/self/limits`, bytes (None when
/// unlimited).
fn address_space_limit(limits: &str) -> Option<u64> {
    let line = limits
        .lines()
        .find(|l| l.starts_with("Max address space"))?;
    let soft = line["Max address space".len()..]
        .split_whitespace()
        .next()?;
    soft.parse().ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_proc_fields_read_as_bytes() {
        let meminfo = "MemTotal:       24000000 kB\nMemAvailable:   1000 kB\n";
        assert_eq!(kib_field(meminfo, "MemAvailable:"), Some(1_024_000));
        let limits = "Limit                     Soft Limit           Hard Limit           Units\nMax address space         3221225472           unlimited            bytes\n";
        assert_eq!(address_space_limit(limits), Some(3_221_225_472));
        let unlimited =
            "Max address space         unlimited            unlimited            bytes\n";
        assert_eq!(address_space_limit(unlimited), None);
    }

    #[test]
    fn this_machine_has_some_room() {
        let r = Room::here(Path::new("no/such/dir/yet"));
        assert!(r.disk_bytes.is_some_and(|b| b > 0));
        assert!(r.memory.is_some_and(|(b, _)| b > 0));
    }
}
