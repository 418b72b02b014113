//! The closed loop allocates nothing per step: the runner sets up the
//! metrics' buffers (the chattering segment) before the first step, keeps
//! no trace unless asked, and an in-memory trace is sized before the first
//! step. A counting allocator shows that a 2 s and a 4 s run make the
//! same number of allocations, so the extra 2000 steps made none; and the
//! same for 12 s and 19 s runs, whose metric windows hold 7 and 14
//! chattering segments, with and without a trace. It counts on
//! the test's own thread only: the test harness's other threads allocate
//! at times of their own, which made the count flaky (6 failures in 30).
#![allow(unsafe_code)] // a GlobalAlloc is unsafe to implement
#![allow(clippy::unwrap_used)] // tests: a failure is the point

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;

use quadsmc_sim::{simulate, simulate_traced, ControllerKind, Scenario};

struct Counting;

thread_local! {
    /// Allocations made by this thread (a const-initialised `Cell`, so
    /// reading it never allocates).
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

fn count() {
    ALLOCATIONS.with(|n| n.set(n.get() + 1));
}

// SAFETY: every call is passed on unchanged to the system allocator; the
// counter is only read, never used to decide anything.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        // SAFETY: same contract as our caller's.
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: same contract as our caller's.
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        // SAFETY: same contract as our caller's.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

fn allocations_of_a_run(scenario: &Scenario, kind: ControllerKind) -> usize {
    let before = ALLOCATIONS.with(Cell::get);
    let run = simulate(scenario, kind).unwrap();
    let after = ALLOCATIONS.with(Cell::get);
    drop(run);
    after - before
}

fn allocations_of_a_traced_run(scenario: &Scenario) -> usize {
    let before = ALLOCATIONS.with(Cell::get);
    let run = simulate_traced(scenario, ControllerKind::Pc).unwrap();
    let after = ALLOCATIONS.with(Cell::get);
    drop(run);
    after - before
}

#[test]
fn the_metrics_and_the_trace_allocate_nothing_per_step() {
    let paper = Scenario::load("paper").unwrap();
    let of = |duration: f64| Scenario {
        duration,
        ..paper.clone()
    };
    allocations_of_a_run(&of(12.0), ControllerKind::Pc);
    let (a, b) = (
        allocations_of_a_run(&of(12.0), ControllerKind::Pc),
        allocations_of_a_run(&of(19.0), ControllerKind::Pc),
    );
    assert_eq!(a, b, "{a} allocations for 12 s, {b} for 19 s");
    let (a, b) = (
        allocations_of_a_traced_run(&of(12.0)),
        allocations_of_a_traced_run(&of(19.0)),
    );
    assert_eq!(a, b, "traced: {a} allocations for 12 s, {b} for 19 s");
}

#[test]
fn the_loop_allocates_nothing_per_step() {
    let Ok(paper) = Scenario::load("paper") else {
        unreachable!("the built-in scenario loads")
    };
    for kind in ControllerKind::ALL {
        let short = Scenario {
            duration: 2.0,
            ..paper.clone()
        };
        let long = Scenario {
            duration: 4.0,
            ..paper.clone()
        };
        // A first run absorbs any one-time lazy initialisation (seen once
        // as a flaky count under a full workspace test run).
        allocations_of_a_run(&short, kind);
        let (a, b) = (
            allocations_of_a_run(&short, kind),
            allocations_of_a_run(&long, kind),
        );
        assert_eq!(a, b, "{kind}: {a} allocations for 2 s, {b} for 4 s");
        assert!(a < 200, "{kind}: set-up made {a} allocations");
    }
}
