//! The kernel's memory per grain: the heap a `Simulation` holds for a pile of disks,
//! counted by a global allocator that tallies every allocation (docs/performance.md,
//! "Scenes of a million grains"). `DEEM_MEMORY_GRAINS` sets the pile's size (default
//! 100,000); `cargo test --release --test memory -- --nocapture` prints the numbers.

use deem::law::Material;
use deem::math::Vector;
use deem::{ParticleSpec, SceneSpec, Simulation, WallSpec};
use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicUsize, Ordering::Relaxed};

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
    let per_row = (n as f64).sqrt().ceil() as usize;
    let particles = (0..n)
        .map(|k| {
            let (c, r) = ((k % per_row) as f64, (k / per_row) as f64);
            let mut p = ParticleSpec::disk(Vector::new(c * 0.00999, 0.004995 + r * 0.00999), 0.005);
            // All sliding along the floor: the candidate list is rebuilt every 50 steps.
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

#[test]
fn a_simulation_holds_its_budget_per_grain() {
    let n: usize = std::env::var("DEEM_MEMORY_GRAINS")
        .map(|v| v.parse().expect("a grain count"))
        .unwrap_or(100_000);
    let spec = rows(n);
    for threads in [1, 2] {
        let before = LIVE.load(Relaxed);
        PEAK.store(before, Relaxed);
        let mut sim = Simulation::new(&spec, Some(threads)).unwrap();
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
            "{n} disks, {threads} thread(s): {} bytes a grain when built, {} after \
             {} rebuilds, peak {} ({touching:.2} contacts, {pairs:.2} candidate pairs per grain)",
            built / n,
            held / n,
            sim.world.rebuilds,
            peak / n
        );
        assert!(touching > 1.9 && pairs > 1.9, "{touching} {pairs}");
        // What it held when measured (707 and 787 bytes a grain; 1,071 and 1,150 before
        // the merge worked in place), with 5 % to spare.
        let budget = [0, 740, 825][threads];
        assert!(held < budget * n, "{} bytes a grain", held / n);
        drop(sim);
    }
}
