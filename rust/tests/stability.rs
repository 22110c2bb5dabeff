//! The stable time step of a damped contact, measured against the closed form that the
//! scene check uses (`deem.checks._stability`).
//!
//! The dashpots read the predicted end-of-step velocity `v(t) + dt a(t)` (see
//! `world::pairs::evaluate`), so for `x'' = -omega^2 x - 2 zeta omega x'` the step is
//! stable for `omega dt < 2 (sqrt(1 + 4 zeta^2) - 2 zeta)`: the root `r = -1` of its
//! characteristic polynomial `r^3 + (w^2 + 3 w zeta - 2) r^2 + (1 - 4 w zeta) r + w zeta`
//! (`w = omega dt`). That is half the over-damped limit of central differences with the
//! lagged velocity (`2 (sqrt(1 + zeta^2) - zeta)`, Belytschko, Liu & Moran 2000, 6.3).

use deem::law::Material;
use deem::math::Vector;
use deem::{ParticleSpec, SceneSpec, WallSpec, World};

const R: f64 = 0.01;
const K: f64 = 3.0e4;
const DENSITY: f64 = 2.0e3;
/// Static overlap with each wall, and the initial offset from the middle [m].
const OVERLAP: f64 = 1.0e-4;
const OFFSET: f64 = 1.0e-6;

/// `omega dt` at the stability limit for damping ratio `zeta`.
fn limit(zeta: f64) -> f64 {
    2.0 * ((1.0 + 4.0 * zeta * zeta).sqrt() - 2.0 * zeta)
}

/// The largest net contact force over the last 200 of 4,000 steps, in units of the
/// initial offset's `2 k OFFSET`, on a disk held between a floor and a ceiling (two
/// persistent contacts: `omega^2 = 2 k / m`, damping `2 c`), no gravity, released
/// `OFFSET` from the middle, at `fraction` of the limit for damping ratio `zeta`.
fn late_force(zeta: f64, fraction: f64) -> f64 {
    let mass = DENSITY * std::f64::consts::PI * R * R;
    let omega = (2.0 * K / mass).sqrt();
    let c = zeta * (2.0 * K * mass).sqrt();
    let walls = [(0.0, 1.0), (2.0 * (R - OVERLAP), -1.0)]
        .map(|(y, ny)| WallSpec {
            point: Vector::new(0.0, y),
            normal: Vector::new(0.0, ny),
            material: 0,
        })
        .to_vec();
    let middle = R - OVERLAP;
    let disk = ParticleSpec::disk(Vector::new(0.0, middle + OFFSET), R);
    let dt = fraction * limit(zeta) / omega;
    let material = Material::from_row([DENSITY, K, 0.0, c, 0.0, 0.0]);
    let mut spec = SceneSpec::new(vec![disk], walls, material, dt);
    spec.gravity = Vector::zeros();
    let mut world = World::new(&spec, Some(1)).unwrap();
    let mut largest: f64 = 0.0;
    for step in 0..4000 {
        world.step().unwrap();
        if step >= 3800 {
            largest = largest.max(world.particles.acceleration[0].y.abs());
        }
    }
    largest / (omega * omega * OFFSET)
}

#[test]
fn damped_contact_is_stable_just_below_the_limit_and_unstable_just_above() {
    // Under-damped, critically damped and over-damped (where the limit is about half
    // central differences'); zeta = 0 is the undamped `omega dt < 2`.
    for zeta in [0.0, 0.3, 1.0, 3.0] {
        let below = late_force(zeta, 0.97);
        let above = late_force(zeta, 1.03);
        // Below, the motion never grows (undamped, it keeps its initial amplitude).
        // Above, it grows until the contacts' no-tension clamp bounds it, in a cycle of
        // two steps whose force alternates (at large zeta mostly the dashpots', with
        // the grain all but still: a jitter, not a blow-up).
        assert!(below <= 1.01, "zeta {zeta}: {below:e} at 0.97");
        assert!(above > 2.0, "zeta {zeta}: {above:e} at 1.03");
    }
}
