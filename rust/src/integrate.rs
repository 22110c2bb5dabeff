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
use crate::world::pairs::{Grain, GrainArrays, Incidence, PairSlot};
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
    /// Summed here per grain from the pairs' forces, in pair order (`Incidence::sum`),
    /// `Particles::force` and `torque` left as they were.
    Gather(&'a [PairSlot], &'a Incidence),
}

/// Step 3: accelerations from the contact forces (`forces`) plus the uniform field
/// `field` (gravity minus the base acceleration), then the second half kick. Returns the
/// first free grain whose state is no longer finite, if any.
// `x - x` below is the finiteness test, not a slip (see the comment there).
#[allow(clippy::eq_op)]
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
            let (acceleration, omega) = (&mut acceleration[..len], &mut omega[..len]);
            let angular_acceleration = &mut angular_acceleration[..len];
            let (force, torque) = (part(force, base, len), part(torque, base, len));
            let inverse_mass = part(inverse_mass, base, len);
            let inverse_inertia = part(inverse_inertia, base, len);
            let (position, angle) = (part(position, base, len), part(angle, base, len));
            let bonded = part(bonded, base, len);
            // `x - x` is 0 for a finite `x` and NaN otherwise, so the sum of these over
            // the chunk is 0 exactly when every grain is finite (no branch per grain).
            let (mut check, mut check_angle) = (Vector::zeros(), 0.0);
            for k in 0..len {
                if bonded[k] {
                    continue;
                }
                let (f, t) = match forces {
                    Forces::Summed => (force[k], torque[k]),
                    Forces::Gather(slots, incidence) => incidence.sum(slots, base + k, position[k]),
                };
                let a = f * inverse_mass[k] + field;
                let alpha = t * inverse_inertia[k];
                acceleration[k] = a;
                angular_acceleration[k] = alpha;
                let (v, w) = (velocity[k] + a * half, omega[k] + alpha * half);
                velocity[k] = v;
                omega[k] = w;
                check += (position[k] - position[k]) + (v - v);
                check_angle += (angle[k] - angle[k]) + (w - w);
            }
            if (check.x + check.y + check_angle) == 0.0 {
                return None;
            }
            (0..len)
                .find(|&k| {
                    let (x, v) = (position[k], velocity[k]);
                    let finite = [x.x, x.y, v.x, v.y, angle[k], omega[k]]
                        .iter()
                        .all(|c| c.is_finite());
                    !bonded[k] && !finite
                })
                .map(|k| base + k)
        },
        |a: Option<usize>, b| a.or(b)
    )
}
