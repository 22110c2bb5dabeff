//! Explicit second-order time integration (velocity Verlet, the leapfrog central
//! differences of Cundall's DEM written at full steps), translation and rotation.
//! Only free grains are integrated: bonded grains have no degrees of freedom.
//!
//! One step from `t` to `t + dt`:
//! 1. `drift`: `v(t + dt/2) = v(t) + dt/2 a(t)`, `x(t + dt) = x(t) + dt v(t + dt/2)`
//!    (likewise `omega` and the angle), packing the grains for the pair loop as it goes;
//! 2. the contact forces at `x(t + dt)` (`world::pairs::evaluate`);
//! 3. `kick`: `a(t + dt)` from the forces (gathered per grain from the pairs first when
//!    the pairs were evaluated in parallel), `v(t + dt) = v(t + dt/2) + dt/2 a(t + dt)`.
//!
//! Each of the two passes over the grains is one parallel loop: a step has three
//! (drift, pairs, kick), each a point where the threads wait for each other.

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

/// Step 1: half kick with `a(t)`, then drift the positions and angles a full step, and
/// pack every grain into `grains` (`p.len()` of them) for the pair loop, each chunk
/// while it is in cache. Returns whether a grain ended farther than `sqrt(limit)` from
/// its position in `since` (the broadphase's rebuild test, taken in the same pass).
pub fn drift(
    p: &mut Particles,
    grains: &mut [Grain],
    dt: Real,
    exec: &Executor,
    (since, limit): (&[Vector], Real),
) -> bool {
    let half = 0.5 * dt;
    let n = p.len();
    let (acceleration, alpha) = (&p.acceleration, &p.angular_acceleration);
    let (shape, bonded) = (&p.shape, &p.bonded);
    let (semi_axes, material) = (&p.semi_axes, &p.material);
    chunked!(
        exec,
        n,
        (p.velocity, p.omega, p.position, p.angle, p.axis, p.ellipse, grains),
        |base,
         velocity: Vector,
         omega: Real,
         position: Vector,
         angle: Real,
         axis: Vector,
         ellipse: Ellipse,
         grains: Grain| {
            let len = velocity.len();
            let (omega, position) = (&mut omega[..len], &mut position[..len]);
            let (angle, axis) = (&mut angle[..len], &mut axis[..len]);
            let ellipse = &mut ellipse[..len];
            let (acceleration, alpha) = (part(acceleration, base, len), part(alpha, base, len));
            let (shape, bonded) = (part(shape, base, len), part(bonded, base, len));
            let since = part(since, base, len);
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
                semi_axes: part(semi_axes, base, len),
                material: part(material, base, len),
                shape,
            };
            Grain::pack(grains, &arrays, half);
            moved
        },
        |a, b| a | b
    )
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

/// Step 3: accelerations from the contact forces (`forces`) plus the uniform field
/// `field` (gravity minus the base acceleration), then the second half kick. Returns the
/// first free grain whose state is no longer finite, if any.
pub fn kick(
    p: &mut Particles,
    forces: Forces,
    dt: Real,
    field: Vector,
    exec: &Executor,
) -> Option<usize> {
    let half = 0.5 * dt;
    let n = p.len();
    let (force, torque) = (&p.force, &p.torque);
    let (inverse_mass, inverse_inertia) = (&p.inverse_mass, &p.inverse_inertia);
    let (position, angle, bonded) = (&p.position, &p.angle, &p.bonded);
    chunked!(
        exec,
        n,
        (p.acceleration, p.angular_acceleration, p.velocity, p.omega),
        |base, acceleration: Vector, angular_acceleration: Real, velocity: Vector, omega: Real| {
            let len = velocity.len();
            let mut chunk = KickChunk {
                acceleration: &mut acceleration[..len],
                angular_acceleration: &mut angular_acceleration[..len],
                velocity,
                omega: &mut omega[..len],
                inverse_mass: part(inverse_mass, base, len),
                inverse_inertia: part(inverse_inertia, base, len),
                position: part(position, base, len),
                angle: part(angle, base, len),
                bonded: part(bonded, base, len),
            };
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
            if finite {
                return None;
            }
            chunk.first_not_finite().map(|k| base + k)
        },
        |a: Option<usize>, b| a.or(b)
    )
}

/// The arrays of a chunk of grains that [`kick`] reads and writes, all of one length.
struct KickChunk<'a> {
    acceleration: &'a mut [Vector],
    angular_acceleration: &'a mut [Real],
    velocity: &'a mut [Vector],
    omega: &'a mut [Real],
    inverse_mass: &'a [Real],
    inverse_inertia: &'a [Real],
    position: &'a [Vector],
    angle: &'a [Real],
    bonded: &'a [bool],
}

impl KickChunk<'_> {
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
