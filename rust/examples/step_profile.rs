//! A driver for callgrind: the step bench's settled pile (`rust/benches/pile.rs`, built
//! as `cargo bench --bench step` builds it: the tile settled 8,000 steps, its copies 200
//! steps more), then `steps` steps on one thread in `profiled`, the one function to
//! collect; it prints a hash of every grain's final position, angle, velocity and spin,
//! so that a change that must keep the bits can be checked.
//!
//! ```sh
//! cargo build --release --example step_profile
//! valgrind --tool=callgrind --toggle-collect='step_profile::profiled' \
//!     target/release/examples/step_profile ellipses 5000 300
//! callgrind_annotate callgrind.out.<pid>
//! ```
//!
//! The kind is `disks`, `ellipses` (the chord method) or `ellipses-pw`
//! (Perram–Wertheim), as in the bench's ids; the grain count a multiple of 500.

#[path = "../benches/pile.rs"]
mod pile;

use deem::contact::ContactMethod;
use deem::Simulation;
use pile::{settled_pile, settled_tile, TILE};
use std::hash::{DefaultHasher, Hasher};

/// The steps callgrind measures.
#[inline(never)]
fn profiled(sim: &mut Simulation, steps: u64) {
    sim.run(steps, steps, 0).unwrap();
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let usage = "usage: step_profile disks|ellipses|ellipses-pw GRAINS STEPS";
    let [kind, n, steps] = &args[..] else {
        panic!("{usage}");
    };
    let (ellipses, method) = match kind.as_str() {
        "disks" => (false, ContactMethod::Chord),
        "ellipses" => (true, ContactMethod::Chord),
        "ellipses-pw" => (true, ContactMethod::PerramWertheim),
        _ => panic!("{usage}"),
    };
    let n: usize = n.parse().expect(usage);
    let steps: u64 = steps.parse().expect(usage);
    let tile = settled_tile(ellipses, 8_000);
    let settled = settled_pile(&tile, n / TILE, method, 200);
    let mut sim = Simulation::new(&settled, Some(1)).unwrap();
    let rebuilds = sim.world.rebuilds;
    profiled(&mut sim, steps);
    let w = &sim.world;
    let touching = w.pairs.iter().filter(|s| s.touching).count();
    eprintln!(
        "{} contacts and {} candidate pairs at the end, {} rebuilds",
        touching,
        w.pairs.len(),
        w.rebuilds - rebuilds
    );
    let mut hash = DefaultHasher::new();
    for p in &sim.state().particles {
        let (x, v) = (p.position, p.velocity);
        for value in [x.x, x.y, p.angle, v.x, v.y, p.omega] {
            hash.write_u64(value.to_bits());
        }
    }
    println!(
        "{kind} {n} grains, {steps} steps: state hash {:016x}",
        hash.finish()
    );
}
