//! Serial equals parallel bit for bit: pair forces are computed independently and
//! summed onto the grains in pair order, whatever the thread count.

mod common;

use deem::law::Material;
use deem::parallel::CROSSOVER;
use deem::{SceneSpec, Simulation, World};

fn bits(w: &World) -> Vec<u64> {
    let p = &w.particles;
    let mut out = Vec::new();
    for k in 0..p.len() {
        out.extend([
            p.position[k].x,
            p.position[k].y,
            p.angle[k],
            p.velocity[k].x,
            p.velocity[k].y,
            p.omega[k],
            // The contact sums: the serial pair loop's, or gathered from the pairs.
            p.force[k].x,
            p.force[k].y,
            p.torque[k],
        ]);
    }
    for s in &w.pairs {
        out.extend([s.tangential_spring, s.force.x, s.force.y]);
    }
    out.into_iter().map(f64::to_bits).collect()
}

/// Runs `spec` 600 steps on 1, 2 and 4 threads, which must step in parallel (in the
/// `parallel` build), and checks that the states and records agree bit for bit.
fn identical_runs(spec: &SceneSpec) {
    let run = |threads: usize| {
        let mut sim = Simulation::new(spec, Some(threads)).unwrap();
        // A build without the `parallel` feature runs every count serially.
        let expected = if cfg!(feature = "parallel") {
            threads
        } else {
            1
        };
        assert_eq!(sim.world.threads(), expected);
        sim.run(600, 50, 0).unwrap();
        // Enough work for the parallel path to run.
        assert!(sim.world.particles.len() >= sim.world.executor().crossover());
        (bits(&sim.world), sim.records().clone())
    };
    let (serial, records) = run(1);
    // The grains collide: dozens of contacts at a time.
    assert!(records.contacts.iter().any(|&c| c > 50));
    for threads in [2, 4] {
        let (state, rec) = run(threads);
        assert!(state == serial, "{threads} threads differ from 1");
        assert!(rec == records, "{threads} threads: records differ");
    }
}

#[test]
fn one_two_and_four_threads_give_identical_runs() {
    let material = Material::from_row([2.0e2, 3.0e4, 1.0e4, 1.0, 1.0, 0.5]);
    // 1,000 grains, a third of them disks.
    let spec = common::lattice(40, 25, 0.0245, 0.012, 0.008, 0.3, true, material, 1e-4, 5);
    identical_runs(&spec);
}

#[test]
fn a_model_a_sized_ellipse_scene_runs_in_parallel_identically() {
    let material = Material::from_row([2.0e2, 3.0e4, 1.0e4, 1.0, 1.0, 0.5]);
    // 576 ellipses: above the ellipse crossover, below the disk one.
    let spec = common::lattice(24, 24, 0.0245, 0.012, 0.008, 0.3, false, material, 1e-4, 7);
    assert!(spec.particles.len() < CROSSOVER);
    identical_runs(&spec);
}
