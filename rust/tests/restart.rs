//! A simulation rebuilt from `state()` continues bit for bit: every field of every
//! grain and contact, and every record, equal to the uninterrupted run's. Stops fall
//! on and between the record steps, and the two halves of a restarted run may use
//! different thread counts; a matrix covers both contact methods, shaken and unshaken
//! piles, bonded grains and preloaded contacts, with contacts that slide.

mod common;

use deem::contact::ContactMethod;
use deem::excitation::Excitation;
use deem::law::Material;
use deem::math::Vector;
use deem::stats::Records;
use deem::{HistorySpec, SceneSpec, Simulation, World};

/// Every state bit of the world: grains (with their accelerations, which hold the sums
/// of the contact forces) and touching pairs (with their history: spring, normal,
/// point, chord, sliding flag, rolling spring).
fn bits(w: &World) -> Vec<u64> {
    let p = &w.particles;
    let mut out = vec![w.time, w.step as f64];
    for k in 0..p.len() {
        out.extend([
            p.position[k].x,
            p.position[k].y,
            p.angle[k],
            p.velocity[k].x,
            p.velocity[k].y,
            p.omega[k],
            p.acceleration[k].x,
            p.acceleration[k].y,
            p.angular_acceleration[k],
        ]);
    }
    for (s, h) in w.pairs.iter().zip(&w.chords).filter(|(s, _)| s.touching) {
        out.extend([s.i as f64, s.j as f64, s.tangential_spring]);
        out.extend([
            s.normal.x,
            s.normal.y,
            s.point.x,
            s.point.y,
            s.sliding as u8 as f64,
        ]);
        out.extend(h.chord.iter().flat_map(|c| [c.x, c.y]));
    }
    // The rolling springs (a scene with rolling resistance only).
    let rolling = w.pairs.iter().zip(&w.rolling_springs);
    out.extend(rolling.filter(|(s, _)| s.touching).map(|(_, &r)| r));
    out.into_iter().map(f64::to_bits).collect()
}

/// The records from index `from` on, as bits.
fn tail(r: &Records, from: usize) -> Vec<u64> {
    let float = [
        &r.time,
        &r.base_acceleration_x,
        &r.base_acceleration_y,
        &r.amplitude,
        &r.u_ov,
        &r.phi_ov,
        &r.kinetic_translational,
        &r.kinetic_rotational,
        &r.area,
        &r.area_ratio,
    ];
    let mut out: Vec<u64> = float
        .iter()
        .flat_map(|c| c[from..].iter().map(|x| x.to_bits()))
        .collect();
    for counts in [&r.contacts, &r.sliding_contacts, &r.four_crossing_contacts] {
        out.extend(counts[from..].iter().map(|&c| c as u64));
    }
    out
}

/// Runs `steps` in one go on one thread and, for each `(k, before, after)` of `stops`,
/// `k` steps on `before` threads, a restart from the state, then the rest on `after`
/// threads; everything must agree bit for bit. A restarted run's first record is the
/// state at `k` (a record step or not); its later records are at the multiples of
/// `every`, the uninterrupted run's from index `k / every + 1` on.
fn check(spec: &SceneSpec, steps: u64, every: u64, stops: &[(u64, usize, usize)]) -> Simulation {
    let mut once = Simulation::new(spec, Some(1)).unwrap();
    once.run(steps, every, 0).unwrap();
    for &(k, before, after) in stops {
        let at = format!("stopped at {k}, {before} then {after} threads");
        let mut first = Simulation::new(spec, Some(before)).unwrap();
        first.run(k, every, 0).unwrap();
        let mut resumed = Simulation::new(&first.state(), Some(after)).unwrap();
        assert!(
            bits(&resumed.world) == bits(&first.world),
            "{at}: the restart"
        );
        resumed.run(steps - k, every, 0).unwrap();
        assert!(bits(&resumed.world) == bits(&once.world), "{at}");
        assert_eq!(resumed.state(), once.state(), "{at}");
        let from = (k / every) as usize + 1;
        assert_eq!(
            resumed.records().time.len(),
            1 + (steps / every) as usize + 1 - from,
            "{at}"
        );
        assert!(
            tail(resumed.records(), 1) == tail(once.records(), from),
            "{at}"
        );
    }
    once
}

#[test]
fn a_shaken_pile_of_ellipses_and_disks_resumes_bit_for_bit() {
    // Contacts open, close and slide; the broadphase rebuilds at other steps after a
    // restart.
    let spec = common::shaken_pile();
    let stops = [(100, 1, 1), (733, 1, 1), (1500, 1, 1), (2301, 1, 1)];
    let once = check(&spec, 3000, 100, &stops);
    let records = once.records();
    assert!(
        records.contacts.iter().any(|&c| c > 20),
        "{:?}",
        records.contacts
    );
    assert!(records.sliding_contacts.iter().any(|&c| c > 0));
}

#[test]
fn a_single_disk_resumes_bit_for_bit() {
    // A disk thrown onto the floor: bounces, then rolls and slides.
    let material = Material::from_row([2.0e2, 3.0e4, 1.0e4, 1.0, 1.0, 0.3]);
    let mut p = deem::ParticleSpec::disk(Vector::new(0.05, 0.012), 0.01);
    p.velocity = Vector::new(0.3, -0.2);
    p.omega = 5.0;
    let walls = common::box_walls(1.0, 1.0);
    let spec = SceneSpec::new(vec![p], walls, material, 1e-4);
    check(&spec, 2000, 50, &[(50, 1, 1), (399, 1, 1), (1251, 1, 1)]);
}

/// A pile of 26 x 26 grains (a third of them disks) large enough to step on the
/// threads, thrown about in its box, whose bottom row overlaps the floor by 2e-4 m:
/// every fourth grain of that row bonded, the others with a preloaded floor contact,
/// alternately within (0.3 N) and beyond (3 N) the Coulomb cap (0.2 x 3e4 N/m x
/// 2e-4 m = 1.2 N).
fn matrix_scene(method: ContactMethod, shaken: bool) -> SceneSpec {
    let material = Material::from_row([2.0e2, 3.0e4, 1.0e4, 1.0, 1.0, 0.2]);
    let mut spec = common::lattice(26, 26, 0.0245, 0.012, 0.008, 0.3, true, material, 1e-4, 11);
    let n = spec.particles.len() as u32;
    for c in 0..26u32 {
        let p = &mut spec.particles[c as usize];
        let [a, b] = p.semi_axes;
        // The lowest point of the grain is its support along -y below its center.
        let reach = (a * p.angle.sin()).hypot(b * p.angle.cos());
        p.position.y = reach - 2e-4;
        p.velocity = Vector::zeros();
        if c % 4 == 1 {
            p.bonded = true;
        } else {
            let push = if c % 2 == 0 { 0.3 } else { 3.0 };
            spec.history.push(HistorySpec {
                i: c,
                j: n, // wall 0, the floor
                spring_force: Vector::new(push, 0.0),
            });
        }
    }
    spec.contact_method = method;
    if shaken {
        spec.excitation = Excitation::Sine {
            amplitude: 15.0,
            frequency: 8.0,
            direction: Vector::new(0.8, 0.6),
        };
    }
    spec
}

#[test]
fn the_matrix_resumes_bit_for_bit_on_any_threads() {
    for method in [ContactMethod::Chord, ContactMethod::PerramWertheim] {
        for shaken in [false, true] {
            let spec = matrix_scene(method, shaken);
            let sim = Simulation::new(&spec, Some(1)).unwrap();
            let w = &sim.world;
            // Steps on the threads when it has them.
            assert!(w.particles.len() >= w.executor().crossover());
            // Every preload is installed (the floor contacts touch at the start).
            let preloaded = w
                .pairs
                .iter()
                .filter(|s| {
                    s.touching && s.j == w.particles.len() as u32 && s.tangential_spring != 0.0
                })
                .count();
            assert_eq!(preloaded, spec.history.len(), "{method:?}");
            // Off the record steps (every 50), on one, and thread counts changing at
            // the restart.
            let stops = [(1, 1, 4), (217, 2, 1), (300, 4, 4), (433, 4, 2)];
            let once = check(&spec, 600, 50, &stops);
            let records = once.records();
            let why = format!("{method:?}, shaken {shaken}: {records:?}");
            assert!(records.contacts.iter().any(|&c| c > 50), "{why}");
            assert!(records.sliding_contacts.iter().all(|&c| c > 0), "{why}");
            // The uninterrupted run on 2 and 4 threads is the 1-thread run.
            for threads in [2, 4] {
                let mut sim = Simulation::new(&spec, Some(threads)).unwrap();
                let expected = if cfg!(feature = "parallel") {
                    threads
                } else {
                    1
                };
                assert_eq!(sim.world.threads(), expected);
                sim.run(600, 50, 0).unwrap();
                assert!(
                    bits(&sim.world) == bits(&once.world),
                    "{why}, {threads} threads"
                );
                assert!(
                    tail(sim.records(), 0) == tail(records, 0),
                    "{why}, {threads} threads"
                );
            }
        }
    }
}

/// The matrix's shaken pile with rolling resistance: its rolling springs are carried by
/// the continuation, and the run is the same on any threads.
#[test]
fn a_pile_with_rolling_resistance_resumes_bit_for_bit_on_any_threads() {
    let mut spec = matrix_scene(ContactMethod::Chord, true);
    (
        spec.materials[0].rolling_friction,
        spec.materials[0].rolling_damping,
    ) = (0.1, 0.3);
    let stops = [(1, 1, 4), (217, 2, 1), (433, 4, 2)];
    let once = check(&spec, 600, 50, &stops);
    let w = &once.world;
    let loaded = (w.pairs.iter().zip(&w.rolling_springs))
        .filter(|(s, &r)| s.touching && r != 0.0)
        .count();
    assert!(loaded > 50, "{loaded} rolling springs loaded");
    for threads in [2, 4] {
        let mut sim = Simulation::new(&spec, Some(threads)).unwrap();
        sim.run(600, 50, 0).unwrap();
        assert!(bits(&sim.world) == bits(&once.world), "{threads} threads");
    }
}
