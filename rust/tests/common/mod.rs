//! Scene builders shared by the integration tests.

#![allow(dead_code)] // NOTE: each test binary uses a different part of this module.

use deem::excitation::Excitation;
use deem::law::Material;
use deem::math::Vector;
use deem::{ParticleSpec, SceneSpec, WallSpec};

/// A small deterministic generator (64-bit LCG, Knuth's MMIX constants), so that the
/// tests need no random-number crate and are the same on every machine.
pub struct Lcg(pub u64);

impl Lcg {
    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [lo, hi).
    pub fn range(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }
}

/// The four walls of the box [0, w] x [0, h].
pub fn box_walls(w: f64, h: f64) -> Vec<WallSpec> {
    [
        (Vector::new(0.0, 0.0), Vector::new(0.0, 1.0)),
        (Vector::new(0.0, 0.0), Vector::new(1.0, 0.0)),
        (Vector::new(w, h), Vector::new(-1.0, 0.0)),
        (Vector::new(w, h), Vector::new(0.0, -1.0)),
    ]
    .into_iter()
    .map(|(point, normal)| WallSpec {
        point,
        normal,
        material: 0,
    })
    .collect()
}

/// `cols x rows` grains on a lattice of pitch `pitch` in a box that fits them, with
/// random orientations and velocities up to `speed`; every third grain a disk of radius
/// `b` when `mixed`, the others ellipses `(a, b)`.
#[allow(clippy::too_many_arguments)]
pub fn lattice(
    cols: usize,
    rows: usize,
    pitch: f64,
    a: f64,
    b: f64,
    speed: f64,
    mixed: bool,
    material: Material,
    dt: f64,
    seed: u64,
) -> SceneSpec {
    let mut rng = Lcg(seed);
    let mut particles = Vec::new();
    for r in 0..rows {
        for c in 0..cols {
            let center = Vector::new((c as f64 + 0.5) * pitch, (r as f64 + 0.5) * pitch);
            let mut p = if mixed && (r * cols + c).is_multiple_of(3) {
                ParticleSpec::disk(center, b)
            } else {
                ParticleSpec::ellipse(center, a, b, rng.range(0.0, 6.3))
            };
            p.velocity = Vector::new(rng.range(-speed, speed), rng.range(-speed, speed));
            p.omega = rng.range(-speed, speed) / b;
            particles.push(p);
        }
    }
    SceneSpec::new(
        particles,
        box_walls(cols as f64 * pitch, rows as f64 * pitch),
        material,
        dt,
    )
}

/// 6 x 5 ellipses and disks of low friction, shaken hard by a growing sine: contacts
/// open, close and slide, and the grains move far enough for the broadphase to rebuild
/// (rust/tests/restart.rs, rust/tests/dashpot.rs).
pub fn shaken_pile() -> SceneSpec {
    let material = Material::from_row([2.0e2, 3.0e4, 1.0e4, 1.0, 1.0, 0.2]);
    let mut spec = lattice(6, 5, 0.0245, 0.012, 0.008, 0.3, true, material, 1e-4, 7);
    spec.excitation = Excitation::GrowingSine {
        rate: 40.0,
        frequency: 5.0,
        direction: Vector::new(1.0, 0.0),
    };
    spec
}
