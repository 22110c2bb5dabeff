//! The kernel's memory per grain: the heap a `Simulation` holds for a pile of disks and
//! for one of ellipses, counted by a global allocator that tallies every allocation
//! (docs/performance.md, "Kernel memory"). `DEEM_MEMORY_GRAINS` sets the piles' size
//! (default 100,000); `cargo test --release --test memory -- --nocapture` prints the
//! numbers.

use deem::law::Material;
use deem::math::Vector;
use deem::{ParticleSpec, SceneSpec, Simulation, WallSpec};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering::Relaxed};
use std::sync::Mutex;

/// The system allocator, counting the bytes live and their peak.
struct Counting;

static LIVE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let live = LIVE.fetch_add(layout.size(), Relaxed) + layout.size();
        PEAK.fetch_max(live, Relaxed);
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        LIVE.fetch_sub(layout.size(), Relaxed);
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, size: usize) -> *mut u8 {
        if size >= layout.size() {
            let live = LIVE.fetch_add(size - layout.size(), Relaxed) + size - layout.size();
            PEAK.fetch_max(live, Relaxed);
        } else {
            LIVE.fetch_sub(layout.size() - size, Relaxed);
        }
        unsafe { System.realloc(ptr, layout, size) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// `n` disks of radius 5 mm on a square lattice of pitch 9.99 mm (each touching its
/// four neighbours) on a floor: two contacts and two candidate pairs per grain, about a
/// settled pile's (1.7-1.9 and 2.4 in the bench's piles, docs/performance.md).
fn rows(n: usize) -> SceneSpec {
    lattice(n, [0.00999, 0.00999, 0.004995], |x| {
        ParticleSpec::disk(x, 0.005)
    })
}

/// `n` ellipses of semi-axes 6 and 4 mm, flat, on a lattice of pitch 11.99 by 7.99 mm
/// (each touching its four neighbours) on a floor: two contacts and two candidate pairs
/// per grain (the diagonal neighbours are beyond the bounding circles' reach, 13.2 mm).
fn ellipse_rows(n: usize) -> SceneSpec {
    lattice(n, [0.01199, 0.00799, 0.003995], |x| {
        ParticleSpec::ellipse(x, 0.006, 0.004, 0.0)
    })
}

/// `n` grains made by `grain` on a square-ish lattice of pitch `dx` by `dy`, the first
/// row at `y0` on a floor, all sliding along it at 1 m/s (so that the candidate list is
/// rebuilt every 50-60 steps).
fn lattice(n: usize, [dx, dy, y0]: [f64; 3], grain: impl Fn(Vector) -> ParticleSpec) -> SceneSpec {
    let per_row = (n as f64).sqrt().ceil() as usize;
    let particles = (0..n)
        .map(|k| {
            let (c, r) = ((k % per_row) as f64, (k / per_row) as f64);
            let mut p = grain(Vector::new(c * dx, y0 + r * dy));
            p.velocity = Vector::new(1.0, 0.0);
            p
        })
        .collect();
    let floor = WallSpec {
        point: Vector::zeros(),
        normal: Vector::new(0.0, 1.0),
        material: 0,
    };
    let material = Material::from_row([2.0e2, 3.0e4, 1.0e4, 5.0, 5.0, 0.5]);
    SceneSpec::new(particles, vec![floor], material, 1e-5)
}

/// The tests one at a time: the counting allocator counts every thread's bytes.
static ONE_AT_A_TIME: Mutex<()> = Mutex::new(());

/// The pile's size: `DEEM_MEMORY_GRAINS`, default 100,000.
fn grains() -> usize {
    std::env::var("DEEM_MEMORY_GRAINS")
        .map(|v| v.parse().expect("a grain count"))
        .unwrap_or(100_000)
}

/// Builds a simulation of `spec` on 1 and on 2 threads, steps it through 4 rebuilds of
/// the candidate list at least, and asserts that it holds under `budget[threads - 1]`
/// bytes a grain; prints what it holds.
fn holds(spec: &SceneSpec, what: &str, budget: [usize; 2]) {
    let _serial = ONE_AT_A_TIME.lock().unwrap_or_else(|e| e.into_inner());
    let n = spec.particles.len();
    for threads in [1, 2] {
        let before = LIVE.load(Relaxed);
        PEAK.store(before, Relaxed);
        let mut sim = Simulation::new(spec, Some(threads)).unwrap();
        let built = LIVE.load(Relaxed) - before;
        // Steps with rebuilds of the candidate list, whose merge keeps spare buffers.
        sim.run(200, 200, 0).unwrap();
        assert!(sim.world.rebuilds >= 4, "{}", sim.world.rebuilds);
        let held = LIVE.load(Relaxed) - before;
        let peak = PEAK.load(Relaxed) - before;
        let w = &sim.world;
        let pairs = w.pairs.len() as f64 / n as f64;
        let touching = w.pairs.iter().filter(|s| s.touching).count() as f64 / n as f64;
        println!(
            "{n} {what}, {threads} thread(s): {} bytes a grain when built, {} after \
             {} rebuilds, peak {} ({touching:.2} contacts, {pairs:.2} candidate pairs per grain)",
            built / n,
            held / n,
            sim.world.rebuilds,
            peak / n
        );
        assert!(touching > 1.9 && pairs > 1.9, "{touching} {pairs}");
        let budget = budget[threads - 1];
        assert!(held < budget * n, "{} bytes a grain", held / n);
        drop(sim);
    }
}

#[test]
fn a_simulation_of_disks_holds_its_budget_per_grain() {
    // What it held when measured (464 and 543 bytes a grain; 707 and 787 when every
    // scene kept ellipse records and chords), with 5 % to spare.
    holds(&rows(grains()), "disks", [487, 570]);
}

#[test]
fn a_simulation_of_ellipses_holds_its_budget_per_grain() {
    // What it held when measured (605 and 685 bytes a grain), with 5 % to spare.
    holds(&ellipse_rows(grains()), "ellipses", [635, 720]);
}
