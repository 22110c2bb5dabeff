//! Without damping and friction, a box of bouncing grains conserves its total energy:
//! kinetic + potential in gravity + the normal springs' `kn delta^2 / 2`.
//!
//! Two limits, measured, set the regime of these tests:
//! - velocity Verlet's error at a contact's entry (the force has a kink at delta = 0)
//!   is ~`(omega dt)^2 / 8` of the collision energy per collision, random in sign, with
//!   `omega = sqrt(kn / m)`: grains are heavy enough here that `omega dt = 3e-3`;
//! - the chord method's force is not exactly conservative for ellipses: its normal
//!   (perpendicular to the chord) and lever arm differ from the gradient of the overlap
//!   by a relative `O(delta / b)` (1e-2 at delta = 0.14 b, by finite differences), so a
//!   sustained ellipse contact does net work (measured: 2e-3 of the total energy over
//!   3e5 steps with overlaps of 1.4 % of b). Velocities here keep overlaps below 0.2 % b.
//!   Perram–Wertheim's is not exactly conservative either (its overlap, the projections'
//!   overlap on its normal, is not stationary in the normal), to the same order.

mod common;

use deem::contact::ContactMethod;
use deem::law::Material;
use deem::math::Vector;
use deem::World;

fn energy(w: &World) -> f64 {
    let p = &w.particles;
    let mut e = 0.0;
    for k in 0..p.len() {
        e += 0.5 * p.mass[k] * p.velocity[k].norm_squared()
            + 0.5 * p.inertia[k] * p.omega[k] * p.omega[k]
            - p.mass[k] * w.gravity.dot(&p.position[k]);
    }
    let kn = w.materials[0].normal_stiffness;
    for delta in (0..w.pairs.len()).filter_map(|q| w.overlap(q)) {
        e += 0.5 * kn * delta * delta;
    }
    e
}

/// Runs `steps` of a 6 x 5 box (ellipses a = 0.012, b = 0.008 and every third grain a
/// disk, or all disks), ellipse pairs by `method`, and returns the largest relative
/// energy error seen, the number of contacts that opened (to check that the box really
/// bounces) and the largest overlap over b.
fn run(
    steps: usize,
    disks: bool,
    speed: f64,
    gravity: Vector,
    method: ContactMethod,
) -> (f64, usize, f64) {
    // Density 1.1e5 kg/m^2 (m ~ 33 kg): omega = sqrt(3e4 / 33) = 30 rad/s.
    let material = Material::from_row([1.1e5, 3.0e4, 0.0, 0.0, 0.0, 0.0]);
    let a = if disks { 0.008 } else { 0.012 };
    let mut spec = common::lattice(6, 5, 0.0255, a, 0.008, speed, true, material, 1e-4, 7);
    if disks {
        for p in &mut spec.particles {
            p.shape = deem::ShapeKind::Disk;
        }
    }
    spec.gravity = gravity;
    spec.contact_method = method;
    let mut world = World::new(&spec, Some(1)).unwrap();
    let e0 = energy(&world);
    let (mut worst, mut openings, mut deepest) = (0.0_f64, 0, 0.0_f64);
    let mut touching = world.pairs.iter().filter(|s| s.touching).count();
    for _ in 0..steps {
        world.step().unwrap();
        worst = worst.max(((energy(&world) - e0) / e0).abs());
        let now = world.pairs.iter().filter(|s| s.touching).count();
        openings += touching.saturating_sub(now);
        touching = now;
        for delta in (0..world.pairs.len()).filter_map(|q| world.overlap(q)) {
            deepest = deepest.max(delta / 0.008);
        }
    }
    (worst, openings, deepest)
}

#[test]
fn ellipse_box_conserves_energy_over_a_million_steps() {
    let (worst, openings, deepest) = run(
        1_000_000,
        false,
        3e-4,
        Vector::zeros(),
        ContactMethod::Chord,
    );
    eprintln!("ellipses: worst {worst:e}, {openings} openings, deepest overlap {deepest:e} b");
    assert!(openings > 50);
    assert!(deepest < 3e-3);
    assert!(worst < 1e-4, "{worst}");
}

#[test]
fn ellipse_box_conserves_energy_with_perram_wertheim() {
    let pw = ContactMethod::PerramWertheim;
    let (worst, openings, deepest) = run(1_000_000, false, 3e-4, Vector::zeros(), pw);
    eprintln!("PW ellipses: worst {worst:e}, {openings} openings, deepest overlap {deepest:e} b");
    assert!(openings > 50);
    assert!(deepest < 3e-3);
    assert!(worst < 1e-4, "{worst}");
}

#[test]
fn disk_box_conserves_energy_at_larger_overlaps() {
    // Disks are exactly conservative, so only the integrator's entry error remains
    // (~(omega dt)^2 / 8 ~ 1e-6 of a collision's energy, random in sign), even at ten
    // times the ellipses' speed and overlaps: bound 1e-5.
    let (worst, openings, _) = run(1_000_000, true, 3e-3, Vector::zeros(), ContactMethod::Chord);
    eprintln!("disks: worst {worst:e}, {openings} openings");
    assert!(openings > 100);
    assert!(worst < 1e-5, "{worst}");
}
