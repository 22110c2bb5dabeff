//! Explicit second-order time integration (velocity Verlet, the leapfrog central
//! differences of Cundall's DEM written at full steps), translation and rotation.
//! Only free grains are integrated: bonded grains have no degrees of freedom.
//!
//! One step from `t` to `t + dt`:
//! 1. the drift ([`Drift`]): `v(t + dt/2) = v(t) + dt/2 a(t)`,
//!    `x(t + dt) = x(t) + dt v(t + dt/2)` (likewise `omega` and the angle), packing the
//!    grains for the pair loop as it goes;
//! 2. the contact forces at `x(t + dt)` (`world::pairs::evaluate`);
//! 3. the kick ([`Kick`]): `a(t + dt)` from the forces (gathered per grain from the
//!    pairs first when the pairs were evaluated in parallel),
//!    `v(t + dt) = v(t + dt/2) + dt/2 a(t + dt)`.
//!
//! The kick that closes a step and the drift that opens the next are one pass over the
//! grains ([`pass`]), one parallel loop: a run of steps has two loops a step (pairs,
//! then kick and drift), each a point where the threads wait for each other.

use crate::math::{unit, Real, Vector};
use crate::parallel::{chunked, Executor};
use crate::shape::Ellipse;
use crate::world::pairs::{Grain, GrainArrays, Incidence, PairForce};
use crate::world::particles::Particles;
use crate::world::spec::ShapeKind;

/// The chunk `base..base + len` of `s`, for the loops' read-only arrays (so that the
/// compiler sees every index of the chunk in bounds; the chunks of the written arrays
/// are cut to `len` likewise).
#[inline(always)]
fn part<T>(s: &[T], base: usize, len: usize) -> &[T] {
    &s[base..base + len]
}

/// Where the kick takes each grain's contact force and torque from.
#[derive(Debug, Clone, Copy)]
pub enum Forces<'a> {
    /// Already summed into `Particles::force` and `torque` (the serial pair loop).
    Summed,
    /// Summed here per grain from each pair's force, in pair order (`Incidence::sum`),
    /// `Particles::force` and `torque` left as they were.
    Gather(&'a [PairForce], &'a Incidence),
}

/// Step 3, the kick that closes a step: accelerations from the contact forces
/// (`forces`) plus the uniform field `field` (gravity minus the base acceleration),
/// then the second half kick of `dt / 2`.
#[derive(Debug, Clone, Copy)]
pub struct Kick<'a> {
    /// The contact forces.
    pub forces: Forces<'a>,
    /// The time step (0 for the accelerations alone).
    pub dt: Real,
    /// The uniform field [m/s^2].
    pub field: Vector,
}

/// Step 1, the drift that opens a step: half kick with `a(t)`, then drift the positions
/// and angles a full step `dt`, and pack every grain for the pair loop, each chunk while
/// it is in cache; with the broadphase's rebuild test (whether a grain ended farther
/// than `sqrt(limit)` from its position in `since`) taken in the same pass.
#[derive(Debug, Clone, Copy)]
pub struct Drift<'a> {
    /// The time step.
    pub dt: Real,
    /// Where the broadphase was built for each grain.
    pub since: &'a [Vector],
    /// The squared displacement from which the broadphase must be rebuilt.
    pub limit: Real,
}

/// One pass over the grains: the `kick` that closes a step, then the `drift` that opens
/// the next, either or both, one parallel loop (each grain's kick and drift follow each
/// other; no grain reads another's). The drift packs the grains into `grains`
/// (`p.len()` of them). Returns the first free grain whose state is no longer finite
/// after the kick, if any, and whether the drift moved a grain beyond the broadphase's
/// limit.
pub fn pass(
    p: &mut Particles,
    grains: &mut [Grain],
    kick: Option<Kick>,
    drift: Option<Drift>,
    exec: &Executor,
) -> (Option<usize>, bool) {
    let n = p.len();
    let (force, torque) = (&p.force, &p.torque);
    let (inverse_mass, inverse_inertia) = (&p.inverse_mass, &p.inverse_inertia);
    let (shape, bonded) = (&p.shape, &p.bonded);
    let (semi_axes, material) = (&p.semi_axes, &p.material);
    chunked!(
        exec,
        n,
        (
            p.acceleration,
            p.angular_acceleration,
            p.velocity,
            p.omega,
            p.position,
            p.angle,
            p.axis,
            p.ellipse,
            grains
        ),
        |base,
         acceleration: Vector,
         angular_acceleration: Real,
         velocity: Vector,
         omega: Real,
         position: Vector,
         angle: Real,
         axis: Vector,
         ellipse: Ellipse,
         grains: Grain| {
            let len = velocity.len();
            let mut chunk = GrainChunk {
                acceleration: &mut acceleration[..len],
                angular_acceleration: &mut angular_acceleration[..len],
                velocity,
                omega: &mut omega[..len],
                position: &mut position[..len],
                angle: &mut angle[..len],
                axis: &mut axis[..len],
                ellipse: &mut ellipse[..len],
                grains: &mut grains[..len],
                inverse_mass: part(inverse_mass, base, len),
                inverse_inertia: part(inverse_inertia, base, len),
                semi_axes: part(semi_axes, base, len),
                material: part(material, base, len),
                shape: part(shape, base, len),
                bonded: part(bonded, base, len),
            };
            let not_finite = kick.and_then(|Kick { forces, dt, field }| {
                let half = 0.5 * dt;
                // One loop for each source of the sums, compiled with the source known.
                let finite = match forces {
                    Forces::Summed => {
                        let (force, torque) = (part(force, base, len), part(torque, base, len));
                        chunk.kick(|k| (force[k], torque[k]), field, half)
                    }
                    Forces::Gather(pair_forces, incidence) => {
                        chunk.kick(|k| incidence.sum(pair_forces, base + k), field, half)
                    }
                };
                // (Before the drift moves the grains on.)
                (!finite).then(|| chunk.first_not_finite()).flatten()
            });
            let moved = drift.is_some_and(|Drift { dt, since, limit }| {
                chunk.drift(dt, part(since, base, len), limit)
            });
            (not_finite.map(|k| base + k), moved)
        },
        |(a, m): (Option<usize>, bool), (b, o)| (a.or(b), m | o)
    )
}

/// The arrays of a chunk of grains that [`pass`] reads and writes, all of one length.
struct GrainChunk<'a> {
    acceleration: &'a mut [Vector],
    angular_acceleration: &'a mut [Real],
    velocity: &'a mut [Vector],
    omega: &'a mut [Real],
    position: &'a mut [Vector],
    angle: &'a mut [Real],
    axis: &'a mut [Vector],
    ellipse: &'a mut [Ellipse],
    grains: &'a mut [Grain],
    inverse_mass: &'a [Real],
    inverse_inertia: &'a [Real],
    semi_axes: &'a [[Real; 2]],
    material: &'a [u32],
    shape: &'a [ShapeKind],
    bonded: &'a [bool],
}

impl GrainChunk<'_> {
    /// Drifts the free grains of the chunk (see [`Drift`]) and packs every grain of it,
    /// `since` being the chunk's part of [`Drift::since`]. Returns whether a grain ended
    /// farther than `sqrt(limit)` from its position in `since`.
    #[inline(always)]
    fn drift(&mut self, dt: Real, since: &[Vector], limit: Real) -> bool {
        let half = 0.5 * dt;
        let len = self.velocity.len();
        let velocity = &mut self.velocity[..len];
        let (omega, position) = (&mut self.omega[..len], &mut self.position[..len]);
        let (angle, axis) = (&mut self.angle[..len], &mut self.axis[..len]);
        let ellipse = &mut self.ellipse[..len];
        let (acceleration, alpha) = (&self.acceleration[..len], &self.angular_acceleration[..len]);
        let (shape, bonded) = (&self.shape[..len], &self.bonded[..len]);
        let since = &since[..len];
        let mut moved = false;
        for k in 0..len {
            if bonded[k] {
                continue;
            }
            let v = velocity[k] + acceleration[k] * half;
            let w = omega[k] + alpha[k] * half;
            velocity[k] = v;
            omega[k] = w;
            position[k] += v * dt;
            angle[k] += w * dt;
            moved |= (position[k] - since[k]).norm_squared() > limit;
            ellipse[k].center = position[k];
            // A disk's contacts never read its axis: skip the sin/cos.
            if shape[k] == ShapeKind::Ellipse {
                axis[k] = unit(angle[k]);
                ellipse[k].axis = axis[k];
            }
        }
        let arrays = GrainArrays {
            position,
            velocity,
            omega,
            acceleration,
            angular_acceleration: alpha,
            semi_axes: self.semi_axes,
            material: self.material,
            shape,
        };
        Grain::pack(&mut self.grains[..len], &arrays, half);
        moved
    }

    /// Kicks the free grains of the chunk, the contact force and torque on grain `k`
    /// being `sums(k)`. Returns whether every free grain is finite.
    // `x - x` below is the finiteness test, not a slip (see the comment there).
    #[allow(clippy::eq_op)]
    #[inline(always)]
    fn kick(&mut self, sums: impl Fn(usize) -> (Vector, Real), field: Vector, half: Real) -> bool {
        let len = self.velocity.len();
        let (acceleration, alpha) = (
            &mut self.acceleration[..len],
            &mut self.angular_acceleration[..len],
        );
        let (velocity, omega) = (&mut self.velocity[..len], &mut self.omega[..len]);
        let (inverse_mass, inverse_inertia) =
            (&self.inverse_mass[..len], &self.inverse_inertia[..len]);
        let (position, angle, bonded) = (
            &self.position[..len],
            &self.angle[..len],
            &self.bonded[..len],
        );
        // `x - x` is 0 for a finite `x` and NaN otherwise, so the sum of these over
        // the chunk is 0 exactly when every grain is finite (no branch per grain).
        let (mut check, mut check_angle) = (Vector::zeros(), 0.0);
        for k in 0..len {
            if bonded[k] {
                continue;
            }
            let (f, t) = sums(k);
            let a = f * inverse_mass[k] + field;
            let al = t * inverse_inertia[k];
            acceleration[k] = a;
            alpha[k] = al;
            let (v, w) = (velocity[k] + a * half, omega[k] + al * half);
            velocity[k] = v;
            omega[k] = w;
            check += (position[k] - position[k]) + (v - v);
            check_angle += (angle[k] - angle[k]) + (w - w);
        }
        (check.x + check.y + check_angle) == 0.0
    }

    /// The first free grain of the chunk whose state is not finite.
    fn first_not_finite(&self) -> Option<usize> {
        (0..self.velocity.len()).find(|&k| {
            let (x, v) = (self.position[k], self.velocity[k]);
            let finite = [x.x, x.y, v.x, v.y, self.angle[k], self.omega[k]]
                .iter()
                .all(|c| c.is_finite());
            !self.bonded[k] && !finite
        })
    }
}
