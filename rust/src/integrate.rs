//! Explicit second-order time integration (velocity Verlet, the leapfrog central
//! differences of Cundall's DEM written at full steps), translation and rotation.
//! Only free grains are integrated: bonded grains have no degrees of freedom.
//!
//! One step from `t` to `t + dt`:
//! 1. `drift`: `v(t + dt/2) = v(t) + dt/2 a(t)`, `x(t + dt) = x(t) + dt v(t + dt/2)`
//!    (likewise `omega` and the angle);
//! 2. the contact forces at `x(t + dt)` (`world::pairs::evaluate`);
//! 3. `kick`: `a(t + dt)` from the forces, `v(t + dt) = v(t + dt/2) + dt/2 a(t + dt)`.

use crate::math::{unit, Real, Vector};
use crate::parallel::{chunked, Executor};
use crate::world::particles::Particles;
use crate::world::spec::ShapeKind;

/// Step 1: half kick with `a(t)`, then drift the positions and angles a full step.
pub fn drift(p: &mut Particles, dt: Real, exec: &Executor) {
    let half = 0.5 * dt;
    let n = p.len();
    let (acceleration, alpha) = (&p.acceleration, &p.angular_acceleration);
    let (shape, bonded) = (&p.shape, &p.bonded);
    chunked!(
        exec,
        n,
        (p.velocity, p.omega, p.position, p.angle, p.axis),
        |base, velocity: Vector, omega: Real, position: Vector, angle: Real, axis: Vector| {
            for k in 0..velocity.len() {
                let g = base + k;
                if bonded[g] {
                    continue;
                }
                let v = velocity[k] + acceleration[g] * half;
                let w = omega[k] + alpha[g] * half;
                velocity[k] = v;
                omega[k] = w;
                position[k] += v * dt;
                angle[k] += w * dt;
                // A disk's contacts never read its axis: skip the sin/cos.
                if shape[g] == ShapeKind::Ellipse {
                    axis[k] = unit(angle[k]);
                }
            }
        },
        |_, _| ()
    )
}

/// Step 3: accelerations from the summed contact forces plus the uniform field `field`
/// (gravity minus the base acceleration), then the second half kick. Returns the first
/// free grain whose state is no longer finite, if any.
pub fn kick(p: &mut Particles, dt: Real, field: Vector, exec: &Executor) -> Option<usize> {
    let half = 0.5 * dt;
    let n = p.len();
    let (force, torque, mass, inertia) = (&p.force, &p.torque, &p.mass, &p.inertia);
    let (position, angle, bonded) = (&p.position, &p.angle, &p.bonded);
    chunked!(
        exec,
        n,
        (p.acceleration, p.angular_acceleration, p.velocity, p.omega),
        |base, acceleration: Vector, angular_acceleration: Real, velocity: Vector, omega: Real| {
            let mut bad = None;
            for k in 0..velocity.len() {
                let g = base + k;
                if bonded[g] {
                    continue;
                }
                let a = force[g] / mass[g] + field;
                let alpha = torque[g] / inertia[g];
                acceleration[k] = a;
                angular_acceleration[k] = alpha;
                velocity[k] += a * half;
                omega[k] += alpha * half;
                let finite = position[g].iter().all(|x| x.is_finite())
                    && velocity[k].iter().all(|x| x.is_finite())
                    && angle[g].is_finite()
                    && omega[k].is_finite();
                if !finite && bad.is_none() {
                    bad = Some(g);
                }
            }
            bad
        },
        |a: Option<usize>, b| a.or(b)
    )
}
