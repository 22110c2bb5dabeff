//! Whole steps of settled piles: nanoseconds per particle-step (criterion reports the
//! time per step; divide by the grain count, or read the throughput in elements/s).
//! The steps are timed as `Simulation::run` runs them (one entry into the thread pool
//! per run, one record at its end), as the Python `run` does.
//!
//! Every pile, whatever its size, is copies of one settled tile of `TILE` grains side
//! by side on one floor, so that the local structure (contacts and candidate pairs
//! per grain, the rate of rebuilds) is the same at every size and only `N` changes.
//! The tile settles between two columns of bonded disks, and neighbouring copies share
//! a column: each grain then touches in the pile what it touched in the tile, springs
//! included, and the seams between copies stay as still as the tile. Each case prints
//! those numbers, measured over the steps it timed.
//!
//! `cargo bench --bench step -- 'pile/disks/500/'` runs one case.

mod pile;

use criterion::{criterion_group, criterion_main, BenchmarkId, Criterion, Throughput};
use deem::contact::ContactMethod;
use deem::Simulation;
use pile::{settled_pile, settled_tile, TILE};
use std::time::{Duration, Instant};

/// Touching pairs (walls included) and candidate pairs per grain, and the largest
/// grain speed [m/s].
fn structure(sim: &Simulation) -> (f64, f64, f64) {
    let w = &sim.world;
    let n = w.particles.len() as f64;
    let touching = w.pairs.iter().filter(|s| s.touching).count() as f64;
    let speed = w
        .particles
        .velocity
        .iter()
        .map(|v| v.norm())
        .fold(0.0, f64::max);
    (touching / n, w.pairs.len() as f64 / n, speed)
}

fn piles(c: &mut Criterion) {
    // `cargo test --all-targets` runs each benchmark once in test mode (no `--bench`
    // argument): settle only a few steps there, and only the small piles, so that the
    // test run stays short.
    let bench = std::env::args().any(|a| a == "--bench");
    let (settle, seams) = if bench { (8_000, 200) } else { (10, 1) };
    // A pile is built only when a filter given on the command line (a substring of
    // the benchmark id, e.g. `disks/5000/`) can select one of its cases.
    let filters: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with('-'))
        .collect();
    let wanted = |id: &str| filters.is_empty() || filters.iter().any(|f| id.contains(f.as_str()));
    let mut group = c.benchmark_group("pile");
    group
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(3));
    // The ellipse piles by the chord method, and the smaller ones by Perram–Wertheim
    // too (from the same settled tile).
    let kinds = [
        ("disks", ContactMethod::Chord),
        ("ellipses", ContactMethod::Chord),
        ("ellipses-pw", ContactMethod::PerramWertheim),
    ];
    let (mut disk_tile, mut ellipse_tile) = (None, None);
    for (kind, method) in kinds {
        let ellipses = kind != "disks";
        let tile = if ellipses {
            &mut ellipse_tile
        } else {
            &mut disk_tile
        };
        for n in [TILE, 10 * TILE, 100 * TILE, 200 * TILE, 2000 * TILE] {
            let name = format!("{kind}/{n}");
            let selected = ["1t", "2t"]
                .iter()
                .any(|t| wanted(&format!("pile/{name}/{t}")));
            // (Disks up to 1,000,000 grains, ellipses up to 50,000, 5,000 by
            // Perram–Wertheim: 100,000 would take minutes to set up.)
            let largest = if !bench || method == ContactMethod::PerramWertheim {
                10 * TILE
            } else if ellipses {
                100 * TILE
            } else {
                2000 * TILE
            };
            if !selected || n > largest {
                continue;
            }
            let tile = tile.get_or_insert_with(|| settled_tile(ellipses, settle));
            // Time each thread count from the settled pile. `n` counts the free grains
            // (the columns add 3 % bonded disks, which no step integrates).
            let settled = settled_pile(tile, n / TILE, method, seams);
            for threads in [1usize, 2] {
                if !wanted(&format!("pile/{name}/{threads}t")) {
                    continue;
                }
                let mut sim = Simulation::new(&settled, Some(threads)).unwrap();
                let (steps, rebuilds) = (sim.world.step, sim.world.rebuilds);
                group.throughput(Throughput::Elements(n as u64));
                let id = BenchmarkId::new(&name, format!("{threads}t"));
                group.bench_function(id, |bch| {
                    bch.iter_custom(|steps| {
                        let start = Instant::now();
                        sim.run(steps, steps, 0).unwrap();
                        start.elapsed()
                    })
                });
                let (touching, candidates, speed) = structure(&sim);
                let steps = sim.world.step - steps;
                let rebuilds = sim.world.rebuilds - rebuilds;
                eprintln!(
                    "pile/{name}/{threads}t: {touching:.2} contacts and {candidates:.2} \
                     candidate pairs per grain, {:.1} rebuilds per 1,000 steps \
                     ({rebuilds} in {steps}), top speed {speed:.1e} m/s",
                    1000.0 * rebuilds as f64 / steps.max(1) as f64
                );
            }
        }
    }
    group.finish();
}

criterion_group!(benches, piles);
criterion_main!(benches);
