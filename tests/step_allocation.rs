//! The step loop allocates nothing once running: a counting allocator around
//! `wedge-5` and `wedge-5-ideal` on their FLS (five trackers, each holding tracks of several
//! contacts, pinging and associating every few steps). Only allocations on
//! the stepping thread are counted (the test harness's own threads allocate
//! when they please).

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

struct Counting;

thread_local! {
    static ARMED: Cell<bool> = const { Cell::new(false) };
    static COUNT: Cell<usize> = const { Cell::new(0) };
}

fn count() {
    if ARMED.with(Cell::get) {
        COUNT.with(|c| c.set(c.get() + 1));
    }
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// The world and observers of a preset, built before counting starts.
fn built(preset: &str) -> shoal::scenario::Built {
    let p = shoal::scenario::preset(preset).unwrap();
    let sc = shoal::scenario::load(p.toml, &format!("preset {preset}"), preset, &[])
        .unwrap()
        .scenario;
    shoal::scenario::build(&sc).unwrap()
}

#[test]
fn wedge_5_on_fls_steps_without_allocating() {
    // With fin servos and surge dynamics, and with the ideal actuators.
    for preset in ["wedge-5", "wedge-5-ideal"] {
        COUNT.with(|c| c.set(0));
        let mut built = built(preset);
        let mut obs = shoal::sim::NoObserver;
        // The first pings size the trackers' buffers.
        for _ in 0..100 {
            built.world.step(&mut obs).unwrap();
        }
        // Through the first two turns (waypoints at about 60 and 125 s).
        ARMED.with(|a| a.set(true));
        for _ in 0..2400 {
            built.world.step(&mut obs).unwrap();
        }
        ARMED.with(|a| a.set(false));
        // A sanity check that the counter counts.
        ARMED.with(|a| a.set(true));
        let v: Vec<u64> = Vec::with_capacity(std::hint::black_box(3));
        ARMED.with(|a| a.set(false));
        drop(v);
        assert_eq!(
            COUNT.with(Cell::get),
            1,
            "{preset}: allocations in 2400 steps, plus one"
        );
    }
}

#[test]
fn the_thesis_mission_steps_without_allocating_from_the_first_step() {
    let mut built = built("thesis");
    let mut obs = shoal::sim::NoObserver;
    ARMED.with(|a| a.set(true));
    let mut steps = 0;
    while built.world.step(&mut obs).unwrap().is_none() {
        steps += 1;
    }
    ARMED.with(|a| a.set(false));
    assert_eq!(steps + 1, 8690, "the whole mission");
    assert_eq!(
        COUNT.with(Cell::get),
        0,
        "allocations in the thesis mission"
    );
}

#[test]
fn the_thesis_mission_in_both_planes_steps_without_allocating() {
    let p = shoal::scenario::preset("thesis-depth").unwrap();
    let sc = shoal::scenario::load(p.toml, "preset thesis-depth", "thesis-depth", &[])
        .unwrap()
        .scenario;
    let mut built = shoal::scenario::build(&sc).unwrap();
    let mut obs = shoal::sim::NoObserver;
    ARMED.with(|a| a.set(true));
    for _ in 0..4000 {
        built.world.step(&mut obs).unwrap();
    }
    ARMED.with(|a| a.set(false));
    assert_eq!(
        COUNT.with(Cell::get),
        0,
        "allocations in 4000 steps of thesis-depth"
    );
}
