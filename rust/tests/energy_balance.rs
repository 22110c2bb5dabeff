//! The energy accounting (`SceneSpec::energy`, docs/design.md section 9) closes, dry
//! and under a liquid (section 16).

mod common;

use common::{box_walls, Lcg};
use deem::contact::ContactMethod;
use deem::excitation::Excitation;
use deem::law::Material;
use deem::math::Vector;
use deem::world::fluid::{AddedMass, FluidMotion, FluidSpec};
use deem::world::walls::WallDrive;
use deem::{ParticleSpec, SceneSpec, Simulation};
use std::f64::consts::PI;

/// A box of 5 x 6 polydisperse grains of `material` (disks of radius `r` within 20 %, or
/// ellipses of those radii as `a` and `b = a / 1.5`) on a lattice, dropped under
/// gravity, left to settle for `settle` seconds, then shaken horizontally by a sine of
/// `amplitude` at 5 Hz (an accelerogram: 0 until `settle`).
fn pile(material: Material, ellipses: bool, amplitude: f64, settle: f64, dt: f64) -> SceneSpec {
    let (cols, rows, r) = (5, 6, 0.0075);
    let mut rng = Lcg(11);
    let pitch = 2.5 * r;
    let mut particles = Vec::new();
    for j in 0..rows {
        for i in 0..cols {
            let c = Vector::new((i as f64 + 0.5) * pitch, (j as f64 + 0.5) * pitch);
            let size = r * rng.range(0.8, 1.2);
            let mut p = if ellipses {
                ParticleSpec::ellipse(c, size, size / 1.5, rng.range(0.0, 6.3))
            } else {
                ParticleSpec::disk(c, size)
            };
            p.velocity = Vector::new(rng.range(-0.1, 0.1), rng.range(-0.1, 0.1));
            particles.push(p);
        }
    }
    let w = cols as f64 * pitch;
    let mut spec = SceneSpec::new(
        particles,
        box_walls(w, 3.0 * rows as f64 * pitch),
        material,
        dt,
    );
    let samples: Vec<f64> = (0..=20_000).map(|k| settle + k as f64 * 1e-3).collect();
    let acceleration = samples
        .iter()
        .map(|t| Vector::new(amplitude * (10.0 * PI * (t - settle)).sin(), 0.0))
        .collect();
    let (mut time, mut acc) = if settle > 0.0 {
        (vec![0.0], vec![Vector::zeros()])
    } else {
        (vec![], vec![])
    };
    time.extend(&samples);
    acc.extend::<Vec<Vector>>(acceleration);
    spec.excitation = Excitation::Record {
        time,
        acceleration: acc,
    };
    spec.energy = true;
    spec
}

/// The balance over records `from..`: `(residual, input)` at each, the residual of
/// `K + V + E_el - W_base + D` from its value at `from` and the energy put in since,
/// `K + E_el` at `from` plus `W_base` and the potential energy released since.
fn balance(sim: &Simulation, from: usize) -> Vec<(f64, f64)> {
    let r = sim.records();
    let e = &r.energy;
    let stored = |k: usize| {
        r.kinetic_translational[k]
            + r.kinetic_rotational[k]
            + e.normal_elastic_energy[k]
            + e.tangential_elastic_energy[k]
    };
    // Under a liquid its work is put in and its drag dissipates (both 0 in a dry scene).
    let total = |k: usize| {
        stored(k) + r.potential_energy[k] - e.base_work[k] - e.wall_work[k] - e.fluid_work[k]
            + e.normal_dashpot_dissipation[k]
            + e.tangential_dashpot_dissipation[k]
            + e.friction_dissipation[k]
            + e.drag_dissipation[k]
    };
    (from..r.len())
        .map(|k| {
            let input = stored(from) + e.base_work[k] - e.base_work[from] + e.wall_work[k]
                - e.wall_work[from]
                + e.fluid_work[k]
                - e.fluid_work[from]
                + r.potential_energy[from]
                - r.potential_energy[k];
            (total(k) - total(from), input)
        })
        .collect()
}

/// A pile (`pile`) run for `settle` seconds and then `shake` steps, and the largest
/// `|residual|` over the shaking relative to the energy put in over it.
fn residual(spec: &SceneSpec, settle: f64, shake: u64, threads: usize) -> (f64, Simulation) {
    let mut sim = Simulation::new(spec, Some(threads)).unwrap();
    let settle_steps = (settle / spec.dt).round() as u64;
    if settle_steps > 0 {
        sim.run(settle_steps, settle_steps, 0).unwrap();
    }
    sim.run(shake, shake / 100, 0).unwrap();
    let b = balance(&sim, (settle_steps > 0) as usize);
    let input = b[b.len() - 1].1;
    let worst = b.iter().map(|(r, _)| r.abs()).fold(0.0, f64::max);
    (worst / input, sim)
}

/// Table 1's springs and dashpots with a glass grain's density (the builders' preset),
/// friction 0.5: `omega dt = 0.21` at `dt = 1e-4` for a grain of mean size.
fn glass() -> Material {
    Material::from_row([37.5, 3.0e4, 1.0e4, 5.0, 5.0, 0.5])
}

/// Table 1's printed density 1.2e4 kg/m^2 and dashpots of 50 kg/s (damping ratio 0.1):
/// `omega = 120 rad/s`, `omega dt = 1.2e-3` at `dt = 1e-5`.
fn heavy() -> Material {
    Material::from_row([1.2e4, 3.0e4, 1.0e4, 50.0, 50.0, 0.5])
}

/// 1e5 steps of a pile of disks dropped into a box and shaken at 6 m/s^2 (contacts
/// open, close, stick and slide) closes its balance within 1e-6 of the energy put in
/// where `omega dt` is small enough (1.2e-3; measured 2e-7): what is left is velocity
/// Verlet's own error at each contact's entry and exit (~`(omega dt)^2 / 8` of the
/// collision's energy, see `the_residual_is_second_order_in_dt`).
#[test]
fn a_shaken_pile_of_disks_closes_its_balance() {
    let spec = pile(heavy(), false, 6.0, 0.0, 1e-5);
    let (ratio, sim) = residual(&spec, 0.0, 100_000, 1);
    let e = &sim.records().energy;
    let last = e.base_work.len() - 1;
    let terms = [
        e.base_work[last],
        e.normal_dashpot_dissipation[last],
        e.tangential_dashpot_dissipation[last],
        e.friction_dissipation[last],
    ];
    eprintln!("heavy disks: residual {ratio:e} of the input; base, dashpots, friction {terms:?}");
    assert!(terms.iter().all(|&t| t > 0.0), "{terms:?}");
    assert!(ratio < 1e-6, "{ratio}");
}

/// A settled pile of heavy disks squeezed by its right wall moving in at 1 cm/s (the
/// pile's top free to rise) for 5e4 steps closes its balance within 1e-6 of the energy
/// put in (measured 7e-8), the wall's work (13 % of it) included: left out, the balance
/// would miss by all of it.
#[test]
fn a_pile_squeezed_by_a_moving_wall_closes_its_balance() {
    let spec = pile(heavy(), false, 0.0, 0.0, 1e-5);
    let mut sim = Simulation::new(&spec, Some(1)).unwrap();
    sim.run(30_000, 30_000, 0).unwrap();
    // The settled state as a new scene (its contacts' springs carried as preloads) whose
    // right wall moves in.
    let mut squeezed = sim.state();
    squeezed.continuation = None;
    let mut drives = vec![WallDrive::prescribed(Vector::zeros()); squeezed.walls.len()];
    drives[2] = WallDrive::prescribed(Vector::new(-0.01, 0.0));
    squeezed.wall_drives = drives;
    let mut sim = Simulation::new(&squeezed, Some(1)).unwrap();
    sim.run(50_000, 500, 0).unwrap();
    let b = balance(&sim, 0);
    let e = &sim.records().energy;
    let (wall, input) = (e.wall_work[e.wall_work.len() - 1], b[b.len() - 1].1);
    let worst = b.iter().map(|(r, _)| r.abs()).fold(0.0, f64::max);
    eprintln!(
        "squeezed pile: residual {:e} of the input {input:e}, wall work {wall:e}",
        worst / input
    );
    assert!(wall > 0.1 * input, "{wall} of {input}");
    assert!(worst < 1e-6 * input, "{worst} of {input}");
}

/// The residual of a pile of glass disks dropped and shaken (2 s) falls as `dt^2`: it
/// is the integrator's error at the contacts' kinks, not a term left out (a term left
/// out would not shrink; the dashpots' jump at a contact's first step, if taken over
/// the overlap from 0 only, leaves a first-order residual).
#[test]
fn the_residual_is_second_order_in_dt() {
    let residuals: Vec<f64> = [1e-4, 5e-5, 2.5e-5]
        .iter()
        .map(|&dt| {
            residual(
                &pile(glass(), false, 6.0, 0.0, dt),
                0.0,
                (2.0 / dt) as u64,
                1,
            )
            .0
        })
        .collect();
    eprintln!("glass disks: residuals {residuals:?} at dt = 1e-4, 5e-5, 2.5e-5");
    for w in residuals.windows(2) {
        assert!(w[0] / w[1] > 3.0, "{residuals:?}");
    }
    assert!(residuals[0] < 2e-2, "{residuals:?}");
}

/// 1e5 steps of a settled pile of disks (30, glass) shaken at 1 m/s^2 and 5 Hz: its
/// contacts stay closed, and the balance closes to rounding (measured 1.1e-9 of the
/// energy put in over the shaking).
#[test]
fn a_settled_gently_shaken_pile_of_disks_closes_its_balance_to_rounding() {
    let spec = pile(glass(), false, 1.0, 1.5, 2.5e-5);
    let (ratio, _) = residual(&spec, 1.5, 100_000, 1);
    eprintln!("settled disks: residual {ratio:e} of the input");
    assert!(ratio < 1e-8, "{ratio}");
}

/// Ellipses do not close their balance to 1e-6 even where their contacts stay closed:
/// neither method's normal force is the gradient of its overlap (the chord's normal
/// is perpendicular to the chord, Perram–Wertheim's overlap is not stationary in its
/// normal; rust/tests/energy.rs), so a sustained contact does net work of a relative
/// order `delta / b` (2 % here). Measured over 1e5 steps of a settled pile of 3:2
/// ellipses shaken at 1 m/s^2 at dt = 2.5e-5: Perram–Wertheim 2.9e-5, the chord method
/// 2.2e-5; over 2 s at dt = 2.5e-5 and 1.25e-5, Perram–Wertheim 2.7e-5 and 1.1e-5, the
/// chord method 2.1e-5 and 2.7e-5 (not falling with dt: the chord's non-conservative
/// normal). Dropped and shaken at 6 m/s^2 over 2 s, both 1.3e-3 at 2.5e-5.
#[test]
fn a_settled_shaken_pile_of_ellipses_by_either_method() {
    for (method, bound) in [
        (ContactMethod::PerramWertheim, 5e-5),
        (ContactMethod::Chord, 5e-5),
    ] {
        let mut spec = pile(glass(), true, 1.0, 1.5, 2.5e-5);
        spec.contact_method = method;
        let (ratio, _) = residual(&spec, 1.5, 100_000, 1);
        eprintln!("{method:?} settled ellipses: residual {ratio:e} of the input");
        assert!(ratio < bound, "{method:?}: {ratio}");
    }
}

/// The accounting changes nothing of the run, gives the same bits on 1 and 2 threads
/// (1,000 grains: the parallel pair loop) and continues bit for bit from `state()`.
#[test]
fn the_accounting_is_deterministic_and_continues() {
    let material = Material::from_row([2.0e2, 3.0e4, 1.0e4, 1.0, 1.0, 0.3]);
    let mut spec = common::lattice(40, 25, 0.0245, 0.012, 0.008, 0.3, true, material, 1e-4, 5);
    spec.excitation = Excitation::Sine {
        amplitude: 5.0,
        frequency: 5.0,
        direction: Vector::new(1.0, 0.0),
    };
    let run = |spec: &SceneSpec, threads: usize, steps: u64| {
        let mut sim = Simulation::new(spec, Some(threads)).unwrap();
        sim.run(steps, 50, 0).unwrap();
        sim
    };
    let off = run(&spec, 1, 400);
    spec.energy = true;
    let on = run(&spec, 1, 400);
    assert!(on.world.particles.position == off.world.particles.position);
    assert!(on.records().energy.friction_dissipation[8] > 0.0);
    let threads = run(&spec, 2, 400);
    assert!(threads.records() == on.records());
    let first = run(&spec, 2, 173);
    let mut resumed = Simulation::new(&first.state(), Some(1)).unwrap();
    resumed.run(227, 50, 0).unwrap();
    assert_eq!(resumed.state(), on.state());
    let (a, b) = (&resumed.records().energy, &on.records().energy);
    assert!(a.base_work.last() == b.base_work.last());
    assert!(a.friction_dissipation[1..] == b.friction_dissipation[4..]);
}

// --- under a liquid (docs/design.md section 16) ------------------------------------

const G: f64 = 9.81;

/// The LAT liquid over the presets' 1.5 cm slice (850 kg/m^3, 20 mPa s, docs/liquid.md)
/// with the default drag, moving as `motion`, with `added_mass`.
fn oil(motion: FluidMotion, added_mass: AddedMass) -> FluidSpec {
    FluidSpec {
        density: 850.0,
        viscosity: 0.02,
        thickness: 0.015,
        added_mass,
        linear_drag: 4.0 * PI / (0.5 - 0.577_215_664_901_532_9 + 8f64.ln()),
        form_drag: 1.0,
        rotational_drag: 2.0 * PI,
        motion,
        hindered_cell: None,
    }
}

/// One free grain of areal density `density`, no walls, in `fluid`, under `gravity`,
/// the base at `excitation`, with the accounting.
fn alone(
    grain: ParticleSpec,
    density: f64,
    fluid: FluidSpec,
    gravity: Vector,
    dt: f64,
) -> SceneSpec {
    let material = Material::from_row([density, 3.0e4, 1.0e4, 1.0, 1.0, 0.5]);
    let mut spec = SceneSpec::new(vec![grain], vec![], material, dt);
    spec.fluid = Some(fluid);
    spec.gravity = gravity;
    spec.energy = true;
    spec
}

/// A disk and a 2:1 ellipse at 28.6 degrees settling in a viscous liquid reach the
/// terminal velocity of the drag law (rust/tests/fluid.rs), where the drag dissipates
/// exactly the buoyant weight's power `(m - m_f) g v_t` a second (measured to 1e-12 of
/// it over the last second of 4), the step at a third of the drag time or at 34 times
/// it; the still liquid does no work on a grain in an unshaken tank, and the balance
/// closes from the drop, transient included, to a residual second order in dt.
#[test]
fn a_grain_at_its_terminal_velocity_dissipates_its_buoyant_weights_power() {
    let (r, density) = (0.002, 10.0);
    for (viscosity, dt) in [(0.05, 0.05), (5.0, 0.05), (0.05, 1e-3)] {
        let fluid = FluidSpec {
            density: 1000.0,
            thickness: 0.004,
            viscosity,
            linear_drag: 6.0,
            ..oil(FluidMotion::Still, AddedMass::Potential)
        };
        let sigma = 1000.0 * 0.004;
        for grain in [
            ParticleSpec::disk(Vector::zeros(), r),
            ParticleSpec::ellipse(Vector::zeros(), 2.0 * r, r, 0.5),
        ] {
            let area = PI * grain.semi_axes[0] * grain.semi_axes[1];
            let weight = (density - sigma) * area * G;
            let spec = alone(grain, density, fluid, Vector::new(0.0, -G), dt);
            let mut sim = Simulation::new(&spec, Some(1)).unwrap();
            let steps = (1.0 / dt).round() as u64;
            sim.run(3 * steps, steps, 0).unwrap();
            sim.run(steps, steps, 0).unwrap();
            let v = sim.world.particles.velocity[0];
            let e = &sim.records().energy;
            let power = e.drag_dissipation[4] - e.drag_dissipation[3];
            let expected = weight * -v.y;
            let miss = (power / expected - 1.0).abs();
            let shape = grain.shape;
            eprintln!("terminal: {viscosity} Pa s, dt {dt}, {shape:?}: {miss:e}");
            assert!(
                miss < 1e-10,
                "{viscosity} Pa s, dt {dt}: {power} against {expected}"
            );
            assert!(e.fluid_work.iter().all(|&w| w == 0.0));
            let b = balance(&sim, 0);
            let (worst, input) = (b.iter().map(|(r, _)| r.abs()).fold(0.0, f64::max), b[4].1);
            eprintln!("  residual {:e} of the input", worst / input);
            // Measured 3.7e-4 to 8.7e-4 at 0.05 s, 2.4e-7 and 3.0e-7 at 1e-3 s: the
            // transient's, second order in dt.
            let bound = if dt > 0.01 { 1e-3 } else { 5e-7 };
            assert!(worst < bound * input, "{worst} of {input}");
        }
    }
}

/// Without drag a grain half as dense as the liquid rises from rest keeping its energy
/// (`K + V` of the records, the added mass's kinetic energy included): the balance
/// closes to rounding with no drag dissipation and no liquid's work. An ellipse set
/// spinning as it rises changes its disturbance flow's energy as it turns, with no
/// force doing work (the Munk moment is left out): that change is booked as the
/// liquid's, and what is left is velocity Verlet's own shadow term (docs/design.md
/// section 9), `h^2 / 2 sum_j W_j^2 / (m + m_jj)` (`W` the buoyant weight in the body
/// frame, `h = dt / 2`), which changes as the ellipse turns: the residual is its change,
/// to 1e-12 of the energy released.
#[test]
fn a_grain_rising_without_drag_keeps_its_energy() {
    let still = FluidSpec {
        viscosity: 0.0,
        linear_drag: 0.0,
        form_drag: 0.0,
        rotational_drag: 0.0,
        ..oil(FluidMotion::Still, AddedMass::Potential)
    };
    let density = 0.5 * 850.0 * 0.015;
    let mut spinning = ParticleSpec::ellipse(Vector::zeros(), 0.006, 0.003, 0.3);
    spinning.omega = 20.0;
    for (grain, turns) in [
        (ParticleSpec::disk(Vector::zeros(), 0.004), false),
        (spinning, true),
    ] {
        let spec = alone(grain, density, still, Vector::new(0.0, -G), 1e-3);
        let mut sim = Simulation::new(&spec, Some(1)).unwrap();
        sim.run(500, 50, 0).unwrap();
        let b = balance(&sim, 0);
        let r = sim.records();
        let e = &r.energy;
        let last = r.len() - 1;
        let risen = r.potential_energy[0] - r.potential_energy[last];
        let [a, b_] = grain.semi_axes;
        let sigma = 850.0 * 0.015;
        let (m, weight) = (density * PI * a * b_, (density - sigma) * PI * a * b_ * G);
        let added = [sigma * PI * b_ * b_, sigma * PI * a * a];
        let shadow = |angle: f64| {
            let h = 0.5 * spec.dt;
            let w = [weight * angle.sin(), weight * angle.cos()];
            0.5 * h * h * (w[0] * w[0] / (m + added[0]) + w[1] * w[1] / (m + added[1]))
        };
        let left = b[last].0 - (shadow(sim.world.particles.angle[0]) - shadow(grain.angle));
        eprintln!(
            "rising {:?}: residual {:e}, less the shadow term's change {:e}, of the energy \
             released; liquid's work {:e} of it",
            grain.shape,
            b[last].0 / risen,
            left / risen,
            e.fluid_work[last] / risen
        );
        assert!(risen > 0.0);
        assert!(left.abs() < 1e-12 * risen, "{left} of {risen}");
        assert!(e.drag_dissipation.iter().all(|&d| d == 0.0));
        assert_eq!(e.fluid_work[last] != 0.0, turns, "{}", e.fluid_work[last]);
    }
}

/// A grain in a closed box of liquid (moving with the base) without gravity, the base
/// accelerating at a constant `A` along x: the liquid pushes it with `(m_f + m_jj) A`
/// along each body axis in the laboratory, so in the base frame it lags at `v_j = -(m -
/// m_f) A_j t / (m + m_jj)`; its kinetic energy with the added mass's is `sum_j (m +
/// m_jj) v_j^2 / 2`, the base's pseudo-force on its mass puts in `m (m - m_f) sum_j A_j^2
/// t^2 / (2 (m + m_jj))` and the liquid takes `m_f / m` of that back (the buoyant mass's
/// share). For an ellipse at 0.5 rad with the potential-flow added mass (`m_11 = rho pi
/// b^2`, `m_22 = rho pi a^2`) and a disk with the isotropic `C_m = 0.8`: each to 1e-12.
#[test]
fn the_added_mass_energy_of_a_grain_pushed_by_the_liquid_matches_the_closed_form() {
    let (big, density) = (0.5, 37.5);
    let sigma = 850.0 * 0.015;
    let box_ = |added_mass| FluidSpec {
        viscosity: 0.0,
        linear_drag: 0.0,
        form_drag: 0.0,
        rotational_drag: 0.0,
        ..oil(FluidMotion::WithBase, added_mass)
    };
    let ellipse = ParticleSpec::ellipse(Vector::zeros(), 0.006, 0.003, big);
    let disk = ParticleSpec::disk(Vector::zeros(), 0.004);
    for (grain, added_mass) in [
        (ellipse, AddedMass::Potential),
        (disk, AddedMass::Isotropic(0.8)),
    ] {
        let [a, b] = grain.semi_axes;
        let (m, m_f) = (density * PI * a * b, sigma * PI * a * b);
        let added = match added_mass {
            AddedMass::Potential => [sigma * PI * b * b, sigma * PI * a * a],
            AddedMass::Isotropic(c) => [c * m_f; 2],
        };
        let accel = 2.0;
        let mut spec = alone(grain, density, box_(added_mass), Vector::zeros(), 1e-3);
        spec.excitation = Excitation::Record {
            time: vec![0.0, 10.0],
            acceleration: vec![Vector::new(accel, 0.0); 2],
        };
        let mut sim = Simulation::new(&spec, Some(1)).unwrap();
        sim.run(400, 400, 0).unwrap();
        let t = sim.world.time;
        let (e1, e2) = (
            Vector::new(big.cos(), big.sin()),
            Vector::new(-big.sin(), big.cos()),
        );
        let axes = if grain.shape == deem::ShapeKind::Ellipse {
            [e1, e2]
        } else {
            [Vector::new(1.0, 0.0), Vector::new(0.0, 1.0)]
        };
        let (mut kinetic, mut share) = (0.0, 0.0);
        for (e, m_jj) in axes.iter().zip(added) {
            let a_j = accel * e.x;
            let v_j = -(m - m_f) * a_j * t / (m + m_jj);
            kinetic += 0.5 * (m + m_jj) * v_j * v_j;
            share += (m - m_f) * a_j * a_j * t * t / (2.0 * (m + m_jj));
        }
        let r = sim.records();
        let e = &r.energy;
        let k = r.len() - 1;
        let close = |x: f64, y: f64| (x / y - 1.0).abs() < 1e-12;
        eprintln!(
            "pushed {:?}: kinetic {:e}, base {:e}, liquid {:e}",
            grain.shape,
            r.kinetic_translational[k] / kinetic - 1.0,
            e.base_work[k] / (m * share) - 1.0,
            e.fluid_work[k] / (-m_f * share) - 1.0
        );
        assert!(close(r.kinetic_translational[k], kinetic));
        assert!(close(e.base_work[k], m * share));
        assert!(close(e.fluid_work[k], -m_f * share));
    }
}

/// The dropped and shaken glass pile of `the_residual_is_second_order_in_dt` (2 s at
/// 6 m/s^2, 5 Hz) under the LAT liquid, disks and 3:2 ellipses, in a still tank and in
/// a closed box moving with the base: the balance closes with the liquid's work and the
/// drag's dissipation to the residual of the dry pile, falling with dt as the dry one
/// (docs/liquid.md, "Energy under a liquid", has the numbers beside the dry ones).
#[test]
fn an_immersed_shaken_pile_closes_its_balance_as_the_dry_one() {
    for (ellipses, motion) in [
        (false, FluidMotion::Still),
        (false, FluidMotion::WithBase),
        (true, FluidMotion::Still),
        (true, FluidMotion::WithBase),
    ] {
        let residuals: Vec<f64> = [1e-4, 5e-5, 2.5e-5]
            .iter()
            .map(|&dt| {
                let mut spec = pile(glass(), ellipses, 6.0, 0.0, dt);
                spec.fluid = Some(oil(motion, AddedMass::Potential));
                let (ratio, sim) = residual(&spec, 0.0, (2.0 / dt) as u64, 1);
                let e = &sim.records().energy;
                let last = e.base_work.len() - 1;
                eprintln!(
                    "  dt {dt:e}: base {:e}, liquid {:e}, drag {:e}, friction {:e}",
                    e.base_work[last],
                    e.fluid_work[last],
                    e.drag_dissipation[last],
                    e.friction_dissipation[last]
                );
                assert!(e.drag_dissipation[last] > 0.0 && e.fluid_work[last] != 0.0);
                ratio
            })
            .collect();
        eprintln!("immersed pile, ellipses {ellipses}, {motion:?}: residuals {residuals:?}");
        // Measured: disks 2.9e-3, 7.4e-4, 2.0e-4 (still), 5.2e-3, 1.2e-3, 2.9e-4 (with
        // the base); ellipses 3.4e-3, 8.8e-4, 4.9e-4 and 6.0e-3, 1.7e-3, 6.3e-4, whose
        // contact normals leave a part that does not fall with dt (section 9).
        let fall = if ellipses { 1.5 } else { 3.0 };
        for w in residuals.windows(2) {
            assert!(w[0] / w[1] > fall, "{residuals:?}");
        }
        assert!(residuals[0] < 1e-2, "{residuals:?}");
    }
}

/// Under a liquid (with hindered settling, which the accounting's drag includes) the
/// accounting changes nothing of the run, gives the same bits on 1 and 2 threads (1,000
/// grains: the parallel loops) and continues bit for bit from `state()`, however the
/// steps are grouped into runs.
#[test]
fn the_accounting_under_a_liquid_is_deterministic_and_continues() {
    let material = Material::from_row([20.0, 3.0e4, 1.0e4, 1.0, 1.0, 0.3]);
    let mut spec = common::lattice(40, 25, 0.0245, 0.012, 0.008, 0.3, true, material, 1e-4, 5);
    spec.excitation = Excitation::Sine {
        amplitude: 5.0,
        frequency: 5.0,
        direction: Vector::new(1.0, 0.0),
    };
    spec.fluid = Some(FluidSpec {
        hindered_cell: Some(0.05),
        ..oil(FluidMotion::Still, AddedMass::Potential)
    });
    let run = |spec: &SceneSpec, threads: usize, steps: u64, every: u64| {
        let mut sim = Simulation::new(spec, Some(threads)).unwrap();
        sim.run(steps, every, 0).unwrap();
        sim
    };
    let off = run(&spec, 1, 400, 50);
    spec.energy = true;
    let on = run(&spec, 1, 400, 50);
    assert!(on.world.particles.position == off.world.particles.position);
    assert!(on.world.particles.velocity == off.world.particles.velocity);
    let e = &on.records().energy;
    assert!(e.drag_dissipation[8] > 0.0 && e.fluid_work[8] != 0.0);
    let threads = run(&spec, 2, 400, 50);
    assert!(threads.records() == on.records());
    let first = run(&spec, 2, 173, 7);
    let mut resumed = Simulation::new(&first.state(), Some(1)).unwrap();
    resumed.run(227, 50, 0).unwrap();
    assert_eq!(resumed.state(), on.state());
    let (a, b) = (&resumed.records().energy, &on.records().energy);
    assert!(a.fluid_work.last() == b.fluid_work.last());
    assert!(a.drag_dissipation.last() == b.drag_dissipation.last());
    assert!(a.drag_dissipation[1..] == b.drag_dissipation[4..]);
}
