//! The settled piles of the step bench (`step.rs`), shared with the profiling driver
//! (`rust/examples/step_profile.rs`): one settled tile of `TILE` grains and its copies
//! side by side.

use deem::contact::ContactMethod;
use deem::law::Material;
use deem::math::{Real, Vector};
use deem::{HistorySpec, ParticleSpec, SceneSpec, Simulation, WallSpec};

/// Grains in a tile (the smallest pile).
pub const TILE: usize = 500;

fn wall(point: Vector, normal: Vector) -> WallSpec {
    WallSpec {
        point,
        normal,
        material: 0,
    }
}

/// A settled tile: its `TILE` free grains first, then the `column` bonded disks of its
/// left side and the `column` of its right side; copies repeat every `period` in x.
pub struct Tile {
    spec: SceneSpec,
    column: usize,
    period: Real,
}

/// One tile: `TILE` grains (ellipses 3:2 with a = 7.5 mm, or disks r = 6 mm; sizes
/// +-10 %) dropped from a loose staggered lattice (odd rows shifted by half a spacing,
/// so that no column can stand) onto the floor between two columns of bonded disks
/// of radius `a` (touching, their inner sides about three times as far apart as the
/// pile is high), and settled `settle` steps, quenched in rounds.
pub fn settled_tile(ellipses: bool, settle: u64) -> Tile {
    let (a, b) = if ellipses {
        (0.0075, 0.005)
    } else {
        (0.006, 0.006)
    };
    let cols = ((2.0 * TILE as f64).sqrt() * b / a * 1.2).ceil() as usize;
    let (px, py) = (2.2 * a, 2.2 * b.max(a * 0.8));
    let width = (cols as f64 + 0.5) * px;
    let mut particles = Vec::with_capacity(TILE);
    let mut seed = 12345u64;
    let mut uniform = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    for k in 0..TILE {
        let (c, r) = (k % cols, k / cols);
        let x = (c as f64 + 0.5 + 0.5 * (r % 2) as f64) * px;
        let center = Vector::new(x, (r as f64 + 0.5) * py);
        let s = 0.9 + 0.2 * uniform();
        particles.push(if ellipses {
            ParticleSpec::ellipse(center, a * s, b * s, 0.3 * (uniform() - 0.5))
        } else {
            ParticleSpec::disk(center, a * s)
        });
    }
    let rows = TILE.div_ceil(cols);
    let column = ((rows as Real + 1.0) * py / (2.0 * a)).ceil() as usize;
    for x in [-a, width + a] {
        for k in 0..column {
            let mut p = ParticleSpec::disk(Vector::new(x, a * (1 + 2 * k) as Real), a);
            p.bonded = true;
            particles.push(p);
        }
    }
    let walls = vec![wall(Vector::zeros(), Vector::new(0.0, 1.0))];
    // Table 1 springs and dashpots, density 2e2 kg/m^2 (static overlaps stay small).
    // Stronger dashpots would not settle the tile faster: at 20 kg/s the damped modes of
    // these light grains in the packing are beyond the step's stability limit (the scene
    // check's `critical_time_step`: 7e-5 s for disks, 4e-5 s for ellipses, against
    // dt = 1e-4 s), and the grains jitter and spin without coming to rest.
    let material = Material::from_row([2.0e2, 3.0e4, 1.0e4, 5.0, 5.0, 0.5]);
    let spec = SceneSpec::new(particles, walls, material, 1e-4);
    let mut sim = Simulation::new(&spec, Some(1)).unwrap();
    // Settle in rounds, each ending with a quench (every velocity set to zero, the
    // contact springs kept), which takes out the kinetic energy that the dashpots leave
    // in rolling grains.
    for _ in 0..20 {
        sim.run(settle / 20, settle, 0).unwrap();
        let mut state = sim.state();
        for p in &mut state.particles {
            p.velocity = Vector::zeros();
            p.omega = 0.0;
        }
        sim = Simulation::new(&state, Some(1)).unwrap();
    }
    Tile {
        spec: sim.state(),
        column,
        period: width + 2.0 * a,
    }
}

/// `copies` copies of the settled tile side by side, at rest, on the floor, each with
/// its tile's contact springs: the left column of copy 0, then each copy's free grains
/// and its right column, which is also the left column of the next copy. Ellipse pairs
/// solved by `method`.
fn tiled_pile(tile: &Tile, copies: usize, threads: usize, method: ContactMethod) -> Simulation {
    let (spec, h) = (&tile.spec, tile.column);
    let m = spec.particles.len() - 2 * h;
    let n = h + copies * (m + h);
    // The index in the pile of grain `k` of copy `c`.
    let base = |c: usize| h + c * (m + h);
    let index = |c: usize, k: usize| match k {
        k if k < m => base(c) + k,
        k if k < m + h && c == 0 => k - m,
        k if k < m + h => base(c - 1) + k,
        k => base(c) + k - h,
    };
    let mut particles = Vec::with_capacity(n);
    particles.extend_from_slice(&spec.particles[m..m + h]);
    let mut history = Vec::new();
    for c in 0..copies {
        let shift = Vector::new(c as Real * tile.period, 0.0);
        let own = spec.particles[..m].iter().chain(&spec.particles[m + h..]);
        particles.extend(own.map(|p| ParticleSpec {
            position: p.position + shift,
            velocity: Vector::zeros(),
            omega: 0.0,
            ..*p
        }));
        for q in &spec.history {
            // The floor is the only wall.
            let (i, j) = (index(c, q.i as usize), q.j as usize);
            let (i, j, spring_force) = match j.checked_sub(spec.particles.len()) {
                Some(wall) => (i, n + wall, q.spring_force),
                None if index(c, j) > i => (i, index(c, j), q.spring_force),
                // A grain of this copy and the column it shares with the previous one.
                None => (index(c, j), i, -q.spring_force),
            };
            history.push(HistorySpec {
                i: i as u32,
                j: j as u32,
                spring_force,
            });
        }
    }
    history.sort_by_key(|q| (q.i, q.j));
    let floor = vec![wall(Vector::zeros(), Vector::new(0.0, 1.0))];
    let mut pile = SceneSpec::new(particles, floor, spec.materials[0], spec.dt);
    pile.history = history;
    pile.contact_method = method;
    Simulation::new(&pile, Some(threads)).unwrap()
}

/// `copies` copies of the settled tile (`tiled_pile`) run `seams` steps on 2 threads (the
/// seams no longer move, but a restart from the state is what the timed runs start
/// from): the state a pile's timed steps start from.
pub fn settled_pile(tile: &Tile, copies: usize, method: ContactMethod, seams: u64) -> SceneSpec {
    let mut sim = tiled_pile(tile, copies, 2, method);
    sim.run(seams, seams, 0).unwrap();
    sim.state()
}
