//! The 5 ms control cycle never touches the heap after construction (counting allocator).

use multicontact_com::generator::params::Params;
use multicontact_com::generator::plan::Plan;
use multicontact_com::generator::{Generator, StepInput};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering};

struct Counting;
static ALLOCS: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, l: Layout) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.alloc(l) }
    }
    unsafe fn dealloc(&self, p: *mut u8, l: Layout) {
        unsafe { System.dealloc(p, l) }
    }
    unsafe fn realloc(&self, p: *mut u8, l: Layout, n: usize) -> *mut u8 {
        ALLOCS.fetch_add(1, Ordering::SeqCst);
        unsafe { System.realloc(p, l, n) }
    }
}

#[global_allocator]
static A: Counting = Counting;

#[test]
fn step_does_not_allocate_over_the_whole_default_plan() {
    let mut gen = Generator::new(Params::default(), Plan::default_plan()).unwrap();
    let input = StepInput::default();
    for _ in 0..10 {
        gen.step(&input).unwrap();
    }
    let end = gen.timeline().start(gen.timeline().len()) + 2.0;
    let before = ALLOCS.load(Ordering::SeqCst);
    let mut cycles = 0;
    while gen.time() < end {
        gen.step(&input).unwrap();
        cycles += 1;
    }
    let after = ALLOCS.load(Ordering::SeqCst);
    assert!(cycles > 5000, "plan too short to be a meaningful check: {cycles}");
    assert_eq!(
        after - before,
        0,
        "{} heap allocations in {cycles} cycles",
        after - before
    );
}
