//! The implicit contact dashpot (`Dashpot::Implicit`, world/pairs/dashpot.rs) against
//! closed forms: a disk resting on a floor under gravity is a single damped linear
//! oscillator about its static overlap, `x'' + 2 zeta omega x' + omega^2 x = 0` with
//! `omega^2 = k/m`, for as long as the contact's force stays positive.
//!
//! Its step is the trapezoidal rule on the dashpot (Newmark `beta = 0, gamma = 1/2`),
//! whose amplification matrix has spectral radius <= 1 for `omega dt < 2` at any damping
//! ratio (Hughes, The Finite Element Method, 2000, section 9.1.2), and is second order;
//! the predicted velocity's step is stable only to `2 (sqrt(1 + 4 zeta^2) - 2 zeta)`
//! (rust/tests/stability.rs). The impact's restitution is the exact solution of the
//! contact without tension (Schwager & Pöschel 2007, Phys. Rev. E 75, 051304).

mod common;

use deem::law::Material;
use deem::math::Vector;
use deem::world::pairs::Dashpot;
use deem::{ParticleSpec, SceneSpec, Simulation, WallSpec, World};
use std::f64::consts::PI;

const R: f64 = 0.01;
const K: f64 = 3.0e4;
const DENSITY: f64 = 2.0e3;
const G: f64 = 9.81;

fn floor() -> Vec<WallSpec> {
    vec![WallSpec {
        point: Vector::zeros(),
        normal: Vector::new(0.0, 1.0),
        material: 0,
    }]
}

fn mass() -> f64 {
    DENSITY * PI * R * R
}

fn omega() -> f64 {
    (K / mass()).sqrt()
}

/// A disk on a floor under gravity, released at rest `offset` above its static
/// overlap `m g / k`, with normal damping ratio `zeta` (no friction, no tangential
/// dashpot: the motion is vertical) and time step `w / omega`.
fn resting(zeta: f64, w: f64, offset: f64, dashpot: Dashpot) -> World {
    let m = mass();
    let c = 2.0 * zeta * (K * m).sqrt();
    let height = R - m * G / K + offset;
    let disk = ParticleSpec::disk(Vector::new(0.0, height), R);
    let material = Material::from_row([DENSITY, K, 0.0, c, 0.0, 0.0]);
    let mut spec = SceneSpec::new(vec![disk], floor(), material, w / omega());
    spec.gravity = Vector::new(0.0, -G);
    spec.dashpot = dashpot;
    World::new(&spec, Some(1)).unwrap()
}

/// The disk's height above its static rest [m].
fn offset(w: &World) -> f64 {
    w.particles.position[0].y - (R - mass() * G / K)
}

/// The largest offset over steps 3800..4000 of 4000, in units of the initial offset.
fn late_amplitude(zeta: f64, w: f64, dashpot: Dashpot) -> f64 {
    let start = 1e-3 * mass() * G / K / (1.0 + 2.0 * zeta);
    let mut world = resting(zeta, w, start, dashpot);
    let mut largest: f64 = 0.0;
    for step in 0..4000 {
        if world.step().is_err() {
            return f64::INFINITY;
        }
        if step >= 3800 {
            largest = largest.max(offset(&world).abs());
        }
    }
    largest / start
}

#[test]
fn implicit_dashpot_is_stable_to_the_undamped_limit_at_any_damping() {
    for zeta in [0.3_f64, 1.0, 3.0] {
        // Between the predicted velocity's limit and 2: the implicit dashpot decays,
        // the predicted one grows (the offset is far below the static overlap, so the
        // no-tension clamp holds only the predicted run's growth).
        let old = 2.0 * ((1.0 + 4.0 * zeta * zeta).sqrt() - 2.0 * zeta);
        assert!(old < 1.5);
        let implicit = late_amplitude(zeta, 1.95, Dashpot::Implicit);
        let predicted = late_amplitude(zeta, 1.5, Dashpot::Predicted);
        assert!(
            implicit < 1.0,
            "zeta {zeta}: implicit {implicit:e} at omega dt 1.95"
        );
        assert!(
            predicted > 2.0,
            "zeta {zeta}: predicted {predicted:e} at 1.5"
        );
        // Beyond 2 the undamped spring alone is unstable whatever the dashpot.
        let beyond = late_amplitude(zeta, 2.05, Dashpot::Implicit);
        assert!(
            beyond > 2.0,
            "zeta {zeta}: implicit {beyond:e} at omega dt 2.05"
        );
    }
}

/// The largest offset over steps 3800..4000 of 4000, in units of the initial one, of a
/// disk held between a floor and a ceiling (two persistent contacts, no gravity:
/// `omega^2 = 2 k / m`, damping ratio `zeta`) released 1e-6 m from the middle, at
/// `omega dt = w`.
fn between(zeta: f64, w: f64, dashpot: Dashpot) -> f64 {
    let (m, overlap, start) = (mass(), 1e-4, 1e-6);
    let omega = (2.0 * K / m).sqrt();
    let c = zeta * (2.0 * K * m).sqrt();
    let walls = [(0.0, 1.0), (2.0 * (R - overlap), -1.0)]
        .map(|(y, ny)| WallSpec {
            point: Vector::new(0.0, y),
            normal: Vector::new(0.0, ny),
            material: 0,
        })
        .to_vec();
    let disk = ParticleSpec::disk(Vector::new(0.0, R - overlap + start), R);
    let material = Material::from_row([DENSITY, K, 0.0, c, 0.0, 0.0]);
    let mut spec = SceneSpec::new(vec![disk], walls, material, w / omega);
    spec.gravity = Vector::zeros();
    spec.dashpot = dashpot;
    let mut world = World::new(&spec, Some(1)).unwrap();
    let mut largest: f64 = 0.0;
    for step in 0..4000 {
        // A state that is no longer finite has grown without bound.
        if world.step().is_err() {
            return f64::INFINITY;
        }
        if step >= 3800 {
            largest = largest.max((world.particles.position[0].y - (R - overlap)).abs());
        }
    }
    largest / start
}

#[test]
fn a_grain_held_by_two_contacts_is_stable_to_the_undamped_limit() {
    // Each contact counts the grain's mass split between its two contacts: the pair is
    // stepped as one implicit oscillator (without the split, as the half-step velocity:
    // unstable from `2 (sqrt(1 + zeta^2) - zeta)`, 0.83 at zeta = 1).
    for zeta in [0.3_f64, 1.0, 3.0] {
        let implicit = between(zeta, 1.95, Dashpot::Implicit);
        assert!(
            implicit < 1.0,
            "zeta {zeta}: implicit {implicit:e} at omega dt 1.95"
        );
        let beyond = between(zeta, 2.05, Dashpot::Implicit);
        assert!(
            beyond > 2.0,
            "zeta {zeta}: implicit {beyond:e} at omega dt 2.05"
        );
    }
}

/// The exact offset of the damped oscillator released at rest from `x0`, at `t`.
fn damped(zeta: f64, x0: f64, t: f64) -> f64 {
    let w = omega();
    let wd = w * (1.0 - zeta * zeta).sqrt();
    x0 * (-zeta * w * t).exp() * ((wd * t).cos() + zeta * w / wd * (wd * t).sin())
}

#[test]
fn implicit_dashpot_is_second_order_against_the_damped_oscillator() {
    let zeta = 0.3;
    let x0 = 1e-3 * mass() * G / K;
    // Two and a half periods, the offset still 1e-2 of its start.
    let t_end = 5.0 * PI / omega();
    let errors: Vec<f64> = [0.2, 0.1, 0.05]
        .iter()
        .map(|&w| {
            let steps = (omega() * t_end / w).round() as usize;
            let mut world = resting(zeta, omega() * t_end / steps as f64, x0, Dashpot::Implicit);
            for _ in 0..steps {
                world.step().unwrap();
            }
            (offset(&world) - damped(zeta, x0, world.time)).abs() / x0
        })
        .collect();
    for pair in errors.windows(2) {
        let ratio = pair[0] / pair[1];
        assert!((3.6..4.4).contains(&ratio), "{errors:?}");
    }
    // The phase error of a second-order step, about (omega dt)^2 / 24 per radian.
    assert!(errors[0] < 5e-2, "{errors:?}");
}

/// The exact restitution of the contact without tension (rust/tests/restitution.rs).
fn restitution(c: f64, m: f64) -> f64 {
    let gamma = c / (2.0 * m);
    let omega = (K / m - gamma * gamma).sqrt();
    let tc = (PI - (2.0 * gamma * omega / (omega * omega - gamma * gamma)).atan()) / omega;
    -(-gamma * tc).exp() * ((omega * tc).cos() - gamma / omega * (omega * tc).sin())
}

/// The restitution of a disk hitting the floor at 0.5 m/s without gravity, at
/// `steps` steps a contact period `pi / omega`, touching at the middle of a step.
fn impact(zeta: f64, steps: f64) -> f64 {
    let (m, v0) = (mass(), 0.5);
    let c = 2.0 * zeta * (K * m).sqrt();
    let dt = PI / omega() / steps;
    let disk = ParticleSpec {
        velocity: Vector::new(0.0, -v0),
        ..ParticleSpec::disk(Vector::new(0.0, R + v0 * 10.5 * dt), R)
    };
    let material = Material::from_row([DENSITY, K, 0.0, c, 0.0, 0.0]);
    let mut spec = SceneSpec::new(vec![disk], floor(), material, dt);
    spec.gravity = Vector::zeros();
    spec.dashpot = Dashpot::Implicit;
    let mut world = World::new(&spec, Some(1)).unwrap();
    while world.particles.position[0].y < 2.0 * R {
        world.step().unwrap();
    }
    world.particles.velocity[0].y / v0
}

#[test]
fn implicit_dashpot_restitution_converges_to_the_exact_one() {
    for zeta in [0.1_f64, 0.3] {
        let exact = restitution(2.0 * zeta * (K * mass()).sqrt(), mass());
        // Beside the closed form without the clamp, exp(-zeta pi / sqrt(1 - zeta^2)).
        let unclamped = (-zeta * PI / (1.0 - zeta * zeta).sqrt()).exp();
        assert!(exact > unclamped);
        let errors: Vec<f64> = [50.0, 100.0, 200.0]
            .iter()
            .map(|&s| (impact(zeta, s) - exact).abs())
            .collect();
        assert!(
            errors[2] < 2e-3 * exact,
            "zeta {zeta}: {errors:?} of {exact}"
        );
        assert!(errors[2] < 0.5 * errors[0], "zeta {zeta}: {errors:?}");
    }
}

/// `common::shaken_pile` with the implicit dashpot.
fn pile() -> SceneSpec {
    let mut spec = common::shaken_pile();
    spec.dashpot = Dashpot::Implicit;
    spec
}

/// Every grain's state, as bits.
fn bits(w: &World) -> Vec<u64> {
    let p = &w.particles;
    (0..p.len())
        .flat_map(|k| {
            [
                p.position[k].x,
                p.position[k].y,
                p.angle[k],
                p.velocity[k].x,
                p.velocity[k].y,
                p.omega[k],
            ]
        })
        .map(f64::to_bits)
        .collect()
}

/// A continuation (`Simulation::state`) carries the choice and each contact's last
/// force, and goes on bit for bit, on any number of threads.
#[test]
fn implicit_dashpot_continues_bit_for_bit_on_any_threads() {
    let spec = pile();
    let mut once = Simulation::new(&spec, Some(1)).unwrap();
    once.run(1500, 100, 0).unwrap();
    for (before, after) in [(1, 1), (2, 1), (1, 2)] {
        let mut first = Simulation::new(&spec, Some(before)).unwrap();
        first.run(733, 100, 0).unwrap();
        let state = first.state();
        assert_eq!(state.dashpot, Dashpot::Implicit);
        let mut resumed = Simulation::new(&state, Some(after)).unwrap();
        resumed.run(1500 - 733, 100, 0).unwrap();
        assert!(
            bits(&resumed.world) == bits(&once.world),
            "{before} then {after}"
        );
        assert_eq!(resumed.state(), once.state());
    }
    // The implicit dashpot changes the run (the pile's contacts are damped).
    let mut predicted = Simulation::new(
        &SceneSpec {
            dashpot: Dashpot::Predicted,
            ..spec
        },
        Some(1),
    )
    .unwrap();
    predicted.run(1500, 100, 0).unwrap();
    assert!(bits(&predicted.world) != bits(&once.world));
}
