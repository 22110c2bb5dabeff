//! `Particles`: the grains as structure-of-arrays, addressed by `u32` index.

use super::spec::SceneSpec;
use crate::contact::Shape;
use crate::math::{unit, Real, Vector};
use crate::shape::{Disk, Ellipse, ShapeKind};
use std::f64::consts::PI;

/// Every grain's geometry, state and inertia, one array per quantity.
///
/// Within a step `velocity` and `omega` hold the half-step values `v(t + dt/2)` between
/// the drift and the final kick, and `acceleration` holds `a(t)` until the new forces
/// are in (see `integrate`).
#[derive(Debug, Clone)]
pub struct Particles {
    /// Disk or ellipse.
    pub shape: Vec<ShapeKind>,
    /// `(a, b)` [m].
    pub semi_axes: Vec<[Real; 2]>,
    /// Centers [m].
    pub position: Vec<Vector>,
    /// Orientations [rad], unwrapped.
    pub angle: Vec<Real>,
    /// In a scene with an ellipse (`any_ellipse`), each grain as the contact kernels
    /// take it, kept in step with `position` and `angle` (by the drift,
    /// `integrate::pass`): the ellipse, its body x-axis `unit(angle)`, or a disk as the
    /// circle `a = b = r` with axis `+x`. The pair loop reads these in place. Only pairs
    /// with an ellipse read them: a scene without ellipses keeps none (empty; use
    /// [`Particles::shape`] for a grain's shape, [`Particles::axis`] for its axis).
    pub ellipse: Vec<Ellipse>,
    /// Whether any grain is an ellipse.
    pub any_ellipse: bool,
    /// Velocities [m/s].
    pub velocity: Vec<Vector>,
    /// Angular velocities [rad/s].
    pub omega: Vec<Real>,
    /// Accelerations [m/s^2] (contact forces, gravity and the base pseudo-force).
    pub acceleration: Vec<Vector>,
    /// Angular accelerations [rad/s^2].
    pub angular_acceleration: Vec<Real>,
    /// Contact force sums [N], the step's scratch: summed by the serial pair loop, or in
    /// a parallel step gathered from the pairs' forces before each chunk's kick
    /// (`integrate::Forces::Gather`).
    pub force: Vec<Vector>,
    /// Contact torque sums [N m] (the step's scratch, as `force`).
    pub torque: Vec<Real>,
    /// Mass [kg]: areal density times area.
    pub mass: Vec<Real>,
    /// Moment of inertia about the center [kg m^2].
    pub inertia: Vec<Real>,
    /// `1 / mass` [1/kg] (the kick multiplies by it).
    pub inverse_mass: Vec<Real>,
    /// `1 / inertia` [1/(kg m^2)].
    pub inverse_inertia: Vec<Real>,
    /// Row of the materials table.
    pub material: Vec<u32>,
    /// Fixed to the base: never integrated.
    pub bonded: Vec<bool>,
    /// Indices of the free (not bonded) grains, ascending.
    pub free: Vec<u32>,
    /// Radius of the bounding circle, `max(a, b)` [m].
    pub bounding_radius: Vec<Real>,
    /// Where displacements are measured from [m].
    pub reference_position: Vec<Vector>,
    /// Where rotations are measured from [rad].
    pub reference_angle: Vec<Real>,
    /// The length of a box periodic along x [m] (0: the plane is open); a pair's
    /// `PairSlot::image` shifts its second grain by multiples of it.
    pub period: Real,
}

impl Particles {
    /// The particles of a validated scene; mass `density * area`, inertia
    /// `m (a^2 + b^2) / 4` (a disk: `m r^2 / 2`).
    pub fn from_spec(spec: &SceneSpec) -> Self {
        let n = spec.particles.len();
        let any_ellipse = (spec.particles.iter()).any(|s| s.shape == ShapeKind::Ellipse);
        let mut p = Particles {
            shape: Vec::with_capacity(n),
            semi_axes: Vec::with_capacity(n),
            position: Vec::with_capacity(n),
            angle: Vec::with_capacity(n),
            ellipse: Vec::with_capacity(if any_ellipse { n } else { 0 }),
            any_ellipse,
            velocity: Vec::with_capacity(n),
            omega: Vec::with_capacity(n),
            acceleration: vec![Vector::zeros(); n],
            angular_acceleration: vec![0.0; n],
            force: vec![Vector::zeros(); n],
            torque: vec![0.0; n],
            mass: Vec::with_capacity(n),
            inertia: Vec::with_capacity(n),
            inverse_mass: Vec::with_capacity(n),
            inverse_inertia: Vec::with_capacity(n),
            material: Vec::with_capacity(n),
            bonded: Vec::with_capacity(n),
            free: Vec::new(),
            bounding_radius: Vec::with_capacity(n),
            reference_position: Vec::with_capacity(n),
            reference_angle: Vec::with_capacity(n),
            period: spec.periodic.map_or(0.0, |b| b.length),
        };
        for (k, s) in spec.particles.iter().enumerate() {
            let [a, b] = s.semi_axes;
            let density = spec.materials[s.material as usize].density;
            let mass = density * PI * a * b;
            p.shape.push(s.shape);
            p.semi_axes.push(s.semi_axes);
            p.position.push(s.position);
            p.angle.push(s.angle);
            if p.any_ellipse {
                let e1 = match s.shape {
                    ShapeKind::Disk => Vector::new(1.0, 0.0),
                    ShapeKind::Ellipse => unit(s.angle),
                };
                p.ellipse.push(Ellipse::new_unchecked(s.position, a, b, e1));
            }
            let inertia = 0.25 * mass * (a * a + b * b);
            p.mass.push(mass);
            p.inertia.push(inertia);
            p.inverse_mass.push(1.0 / mass);
            p.inverse_inertia.push(1.0 / inertia);
            p.material.push(s.material);
            p.bonded.push(s.bonded);
            p.bounding_radius.push(a.max(b));
            // Bonded grains are fixed in the base frame, whatever velocity was given.
            let (v, w) = if s.bonded {
                (Vector::zeros(), 0.0)
            } else {
                p.free.push(k as u32);
                (s.velocity, s.omega)
            };
            p.velocity.push(v);
            p.omega.push(w);
        }
        p.reference_position = spec
            .reference_position
            .clone()
            .unwrap_or_else(|| p.position.clone());
        p.reference_angle = spec
            .reference_angle
            .clone()
            .unwrap_or_else(|| p.angle.clone());
        p
    }

    /// The number of particles.
    pub fn len(&self) -> usize {
        self.position.len()
    }

    /// Whether there are no particles.
    pub fn is_empty(&self) -> bool {
        self.position.is_empty()
    }

    /// The unit body x-axis of grain `i`, `unit(angle)` for an ellipse; `+x` for a disk,
    /// whose contacts and medium never read it.
    #[inline]
    pub fn axis(&self, i: usize) -> Vector {
        match self.shape[i] {
            ShapeKind::Disk => Vector::new(1.0, 0.0),
            ShapeKind::Ellipse => self.ellipse[i].axis,
        }
    }

    /// The shape of particle `i` where it is now.
    #[inline]
    pub fn shape(&self, i: usize) -> Shape {
        match self.shape[i] {
            ShapeKind::Disk => Shape::Disk(Disk {
                center: self.position[i],
                r: self.semi_axes[i][0],
            }),
            ShapeKind::Ellipse => Shape::Ellipse(self.ellipse[i]),
        }
    }
}
