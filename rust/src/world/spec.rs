//! `SceneSpec`: a scene as plain Rust data (the flat dict of docs/core-interface.md),
//! checked field by field before a `World` is built from it.

use crate::contact::ContactMethod;
use crate::error::{check_length, check_size, DeemError};
use crate::excitation::{Excitation, Tilt};
use crate::law::Material;
use crate::math::{Real, Vector};
use crate::shape::ShapeKind;
use crate::world::energy::EnergyTotals;
use crate::world::walls::{self, WallDrive};

pub use super::periodic::Periodic;

use super::fluid::FluidSpec;
use super::pairs::Dashpot;

fn finite(field: String, v: Real) -> Result<(), DeemError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(DeemError::invalid(&field, "must be finite", v))
    }
}

/// One particle of a scene.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParticleSpec {
    /// Disk or ellipse.
    pub shape: ShapeKind,
    /// Center [m].
    pub position: Vector,
    /// `(a, b)` [m]; a disk has `(r, r)`.
    pub semi_axes: [Real; 2],
    /// Orientation [rad], counter-clockwise, unwrapped.
    pub angle: Real,
    /// Velocity [m/s].
    pub velocity: Vector,
    /// Angular velocity [rad/s].
    pub omega: Real,
    /// Fixed to the base: never integrated.
    pub bonded: bool,
    /// Row of `SceneSpec::materials`.
    pub material: u32,
}

impl ParticleSpec {
    /// A free particle at rest, material 0.
    pub fn new(shape: ShapeKind, position: Vector, semi_axes: [Real; 2], angle: Real) -> Self {
        ParticleSpec {
            shape,
            position,
            semi_axes,
            angle,
            velocity: Vector::zeros(),
            omega: 0.0,
            bonded: false,
            material: 0,
        }
    }

    /// A free disk of radius `r` at rest, material 0.
    pub fn disk(position: Vector, r: Real) -> Self {
        Self::new(ShapeKind::Disk, position, [r, r], 0.0)
    }

    /// A free ellipse at rest, material 0.
    pub fn ellipse(position: Vector, a: Real, b: Real, angle: Real) -> Self {
        Self::new(ShapeKind::Ellipse, position, [a, b], angle)
    }
}

/// One wall of a scene: the line through `point` with normal `normal` into the free side.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallSpec {
    /// A point on the line [m].
    pub point: Vector,
    /// Normal into the free side (any nonzero length).
    pub normal: Vector,
    /// Row of `SceneSpec::materials`.
    pub material: u32,
}

/// A preloaded contact: the pair `(i, j)`, `i < j`, where `j >= n` means wall `j - n`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HistorySpec {
    /// First particle.
    pub i: u32,
    /// Second particle, or `n + wall`.
    pub j: u32,
    /// Tangential spring force the contact exerts on particle `i` [N], world frame. Its
    /// component along the contact tangent at the start is what the contact carries.
    pub spring_force: Vector,
}

/// The exact contact state of one `history` entry, for a bit-identical continuation.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContactState {
    /// The tangential spring along `perp(normal)`, the force on `j` [N].
    pub tangential: Real,
    /// Contact normal at the last evaluation, from `i` to `j`.
    pub normal: Vector,
    /// Contact point at the last evaluation [m] (the next step's midpoint lever arm).
    pub point: Vector,
    /// The two boundary intersections of an ellipse pair (the next solve's warm start).
    pub chord: [Vector; 2],
    /// Whether the Coulomb cap held the tangential force.
    pub sliding: bool,
    /// The rolling spring torque on `i` [N m] (0 without rolling resistance).
    pub rolling: Real,
    /// The force on `j` at the last evaluation [N] (read by `Dashpot::Implicit` only;
    /// zero otherwise).
    pub force: Vector,
}

/// What a running simulation holds beyond the scene and that its next step reads: a
/// `World` built with it continues bit for bit (`Simulation::state`).
#[derive(Debug, Clone, PartialEq)]
pub struct Continuation {
    /// The clock's origin `(time, step)`: time is `origin.0 + (step - origin.1) dt`.
    pub origin: (Real, u64),
    /// Accelerations at the current state [m/s^2] (the next drift's half kick).
    pub acceleration: Vec<Vector>,
    /// Angular accelerations at the current state [rad/s^2].
    pub angular_acceleration: Vec<Real>,
    /// One per `history` entry, in the same order; replaces its world-frame spring.
    pub contacts: Vec<ContactState>,
    /// The energy accounting's state, with `SceneSpec::energy`.
    pub energy: Option<EnergyContinuation>,
    /// In a periodic scene, the positions at the broadphase's last build (where the
    /// grains were last wrapped into the box); `None` otherwise.
    pub built_at: Option<Vec<Vector>>,
}

/// The state of the energy accounting (`world::energy`) a continuation carries.
#[derive(Debug, Clone, PartialEq)]
pub struct EnergyContinuation {
    /// The totals so far.
    pub totals: EnergyTotals,
    /// One per `history` entry: `PairEnergy::last` (overlap, normal and tangential force).
    pub contacts: Vec<[Real; 3]>,
    /// Under the Hertz–Mindlin law, one per `history` entry: `PairEnergy::hertz` (the
    /// normal spring's energy and `kt`); empty for the linear law.
    pub hertz: Vec<[Real; 2]>,
    /// With rolling resistance, one per `history` entry: `PairEnergy::rolling` (the
    /// rolling torque and `kr`); empty without.
    pub rolling: Vec<[Real; 2]>,
}

/// A whole scene.
#[derive(Debug, Clone, PartialEq)]
pub struct SceneSpec {
    /// The particles.
    pub particles: Vec<ParticleSpec>,
    /// The walls.
    pub walls: Vec<WallSpec>,
    /// The materials that particles and walls refer to by row.
    pub materials: Vec<Material>,
    /// Gravity [m/s^2].
    pub gravity: Vector,
    /// Time step [s].
    pub dt: Real,
    /// Base acceleration history.
    pub excitation: Excitation,
    /// Preloaded contacts.
    pub history: Vec<HistorySpec>,
    /// Displacements are measured from here (default: the initial positions).
    pub reference_position: Option<Vec<Vector>>,
    /// Rotations are measured from here (default: the initial angles).
    pub reference_angle: Option<Vec<Real>>,
    /// The clock of the excitation at the first step [s].
    pub time: Real,
    /// The step counter at the first step.
    pub step: u64,
    /// The exact state of a simulation to continue (`None`: the forces and accelerations
    /// are computed from the state, the clock starts at `time`).
    pub continuation: Option<Continuation>,
    /// How pairs of two ellipses (or an ellipse and a disk) are solved.
    pub contact_method: ContactMethod,
    /// Whether the run accounts for energy (`world::energy`): the base's work and the
    /// dissipation, recorded as columns. Off, the step does nothing for it.
    pub energy: bool,
    /// The motion of each wall (`world::walls`), one per wall, or none: every wall fixed.
    pub wall_drives: Vec<WallDrive>,
    /// A box periodic along x (`None`: the plane is open).
    pub periodic: Option<Periodic>,
    /// Gravity turning slowly (`None`: gravity is fixed).
    pub tilt: Option<Tilt>,
    /// The liquid the grains are in (`None`: dry).
    pub fluid: Option<FluidSpec>,
    /// The velocity the contact dashpots read (`pairs::dashpot`).
    pub dashpot: Dashpot,
}

impl SceneSpec {
    /// A scene of `particles` and `walls` of one material under gravity `(0, -9.81)`, no
    /// shaking, no preloaded contacts, starting at time 0.
    pub fn new(
        particles: Vec<ParticleSpec>,
        walls: Vec<WallSpec>,
        material: Material,
        dt: Real,
    ) -> Self {
        SceneSpec {
            particles,
            walls,
            materials: vec![material],
            gravity: Vector::new(0.0, -9.81),
            dt,
            excitation: Excitation::None,
            history: Vec::new(),
            reference_position: None,
            reference_angle: None,
            time: 0.0,
            step: 0,
            continuation: None,
            contact_method: ContactMethod::Chord,
            energy: false,
            wall_drives: Vec::new(),
            periodic: None,
            tilt: None,
            fluid: None,
            dashpot: Dashpot::Predicted,
        }
    }

    /// Checks every field; the error names the first bad one, its rule and its value.
    pub fn validate(&self) -> Result<(), DeemError> {
        let n = self.particles.len();
        let n_mat = self.materials.len() as u32;
        for (m, mat) in self.materials.iter().enumerate() {
            mat.validate(&format!("materials[{m}]"))?;
            // One contact law per scene: linear or Hertz–Mindlin, as materials[0].
            if mat.is_hertz() != self.materials[0].is_hertz() {
                return Err(DeemError::invalid(
                    &format!("materials[{m}].youngs_modulus"),
                    &format!(
                        "must be {} as materials[0]'s (a scene's materials follow one contact law)",
                        if self.materials[0].is_hertz() {
                            "> 0"
                        } else {
                            "0"
                        }
                    ),
                    mat.youngs_modulus,
                ));
            }
        }
        let material = |field: String, m: u32| -> Result<(), DeemError> {
            if m < n_mat {
                Ok(())
            } else {
                Err(DeemError::invalid(
                    &field,
                    &format!("must be < {n_mat} (the number of materials)"),
                    m,
                ))
            }
        };
        for (k, p) in self.particles.iter().enumerate() {
            let f = |name: &str| format!("particles[{k}].{name}");
            check_length(&f("position[0]"), p.position.x)?;
            check_length(&f("position[1]"), p.position.y)?;
            for (s, &v) in p.semi_axes.iter().enumerate() {
                check_size(&f(&format!("semi_axes[{s}]")), v)?;
            }
            if p.shape == ShapeKind::Disk && p.semi_axes[1] != p.semi_axes[0] {
                return Err(DeemError::invalid(
                    &f("semi_axes[1]"),
                    &format!("must equal semi_axes[0] = {} for a disk", p.semi_axes[0]),
                    p.semi_axes[1],
                ));
            }
            finite(f("angle"), p.angle)?;
            finite(f("velocity[0]"), p.velocity.x)?;
            finite(f("velocity[1]"), p.velocity.y)?;
            finite(f("omega"), p.omega)?;
            material(f("material"), p.material)?;
        }
        for (k, w) in self.walls.iter().enumerate() {
            let f = |name: &str| format!("walls[{k}].{name}");
            check_length(&f("point[0]"), w.point.x)?;
            check_length(&f("point[1]"), w.point.y)?;
            let len = w.normal.norm();
            if !(len.is_finite() && len > 0.0) {
                return Err(DeemError::invalid(
                    &f("normal"),
                    "must be a nonzero finite vector",
                    format!("({}, {})", w.normal.x, w.normal.y),
                ));
            }
            material(f("material"), w.material)?;
        }
        walls::validate(&self.wall_drives, self.walls.len())?;
        finite("gravity[0]".into(), self.gravity.x)?;
        finite("gravity[1]".into(), self.gravity.y)?;
        if !(self.dt.is_finite() && self.dt > 0.0) {
            return Err(DeemError::invalid("dt", "must be finite and > 0", self.dt));
        }
        self.excitation.clone().validated()?;
        let bound = (n + self.walls.len()) as u64;
        for (k, h) in self.history.iter().enumerate() {
            if (h.i as usize) >= n {
                return Err(DeemError::invalid(
                    &format!("history[{k}].i"),
                    &format!("must be < {n} (the number of particles)"),
                    h.i,
                ));
            }
            if h.j <= h.i || (h.j as u64) >= bound {
                return Err(DeemError::invalid(
                    &format!("history[{k}].j"),
                    &format!("must be in ({}, {bound}) (i < j < particles + walls)", h.i),
                    h.j,
                ));
            }
            if k > 0 {
                let prev = &self.history[k - 1];
                if (prev.i, prev.j) >= (h.i, h.j) {
                    return Err(DeemError::invalid(
                        &format!("history[{k}]"),
                        "must come after the previous pair in (i, j) order, without repeats",
                        format!("({}, {})", h.i, h.j),
                    ));
                }
            }
            finite(format!("history[{k}].spring[0]"), h.spring_force.x)?;
            finite(format!("history[{k}].spring[1]"), h.spring_force.y)?;
        }
        if let Some(r) = &self.reference_position {
            if r.len() != n {
                return Err(DeemError::invalid(
                    "reference_position",
                    &format!("must have one row per particle ({n})"),
                    format!("{} rows", r.len()),
                ));
            }
            for (k, p) in r.iter().enumerate() {
                finite(format!("reference_position[{k}][0]"), p.x)?;
                finite(format!("reference_position[{k}][1]"), p.y)?;
            }
        }
        if let Some(r) = &self.reference_angle {
            if r.len() != n {
                return Err(DeemError::invalid(
                    "reference_angle",
                    &format!("must have one entry per particle ({n})"),
                    r.len(),
                ));
            }
            for (k, &a) in r.iter().enumerate() {
                finite(format!("reference_angle[{k}]"), a)?;
            }
        }
        finite("time".into(), self.time)?;
        if let Some(r) = &self.continuation {
            self.validate_continuation(r)?;
        }
        if let Some(tilt) = self.tilt {
            tilt.validated()?;
        }
        if let Some(periodic) = &self.periodic {
            periodic.validate(self)?;
        }
        if let Some(f) = &self.fluid {
            f.validate()?;
        }
        Ok(())
    }

    fn validate_continuation(&self, r: &Continuation) -> Result<(), DeemError> {
        let (n, k) = (self.particles.len(), self.history.len());
        finite("time_origin".into(), r.origin.0)?;
        if r.origin.1 > self.step {
            return Err(DeemError::invalid(
                "step_origin",
                &format!("must be <= step = {}", self.step),
                r.origin.1,
            ));
        }
        let rows = |field: &str, len: usize, want: usize, what: &str| {
            if len == want {
                Ok(())
            } else {
                Err(DeemError::invalid(
                    field,
                    &format!("must have one row per {what} ({want})"),
                    format!("{len} rows"),
                ))
            }
        };
        rows("acceleration", r.acceleration.len(), n, "particle")?;
        rows(
            "angular_acceleration",
            r.angular_acceleration.len(),
            n,
            "particle",
        )?;
        rows("history_tangential", r.contacts.len(), k, "history entry")?;
        for (q, a) in r.acceleration.iter().enumerate() {
            finite(format!("acceleration[{q}][0]"), a.x)?;
            finite(format!("acceleration[{q}][1]"), a.y)?;
        }
        for (q, &a) in r.angular_acceleration.iter().enumerate() {
            finite(format!("angular_acceleration[{q}]"), a)?;
        }
        for (q, c) in r.contacts.iter().enumerate() {
            finite(format!("history_tangential[{q}]"), c.tangential)?;
            finite(format!("history_rolling[{q}]"), c.rolling)?;
            let vectors = [
                ("history_normal", c.normal),
                ("history_point", c.point),
                ("history_chord", c.chord[0]),
                ("history_chord", c.chord[1]),
            ];
            for (m, (name, v)) in vectors.into_iter().enumerate() {
                let col = if m == 3 { 2 } else { 0 };
                finite(format!("{name}[{q}][{col}]"), v.x)?;
                finite(format!("{name}[{q}][{}]", col + 1), v.y)?;
            }
        }
        match (&r.energy, self.energy) {
            (None, false) => {}
            (Some(_), false) => {
                return Err(DeemError::InvalidInput(
                    "energy_totals and history_energy are given but energy is off".into(),
                ))
            }
            (None, true) => {
                return Err(DeemError::InvalidInput(
                    "energy is on but the continuation has no energy_totals and \
                     history_energy (the run it continues did not account for energy): \
                     drop the continuation to start the accounting"
                        .into(),
                ))
            }
            (Some(e), true) => {
                rows("history_energy", e.contacts.len(), k, "history entry")?;
                for (m, &v) in e.totals.to_array().iter().enumerate() {
                    finite(format!("energy_totals[{m}]"), v)?;
                }
                for (m, &v) in e.totals.liquid().iter().enumerate() {
                    finite(format!("energy_totals_liquid[{m}]"), v)?;
                }
                for (q, c) in e.contacts.iter().enumerate() {
                    for (m, &v) in c.iter().enumerate() {
                        finite(format!("history_energy[{q}][{m}]"), v)?;
                    }
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn material() -> Material {
        Material::from_row([2.0e4, 3.0e4, 1.0e4, 5.0, 5.0, 1.0])
    }

    #[test]
    fn messages_name_the_field() {
        let mut spec = SceneSpec::new(
            vec![
                ParticleSpec::disk(Vector::zeros(), 0.01),
                ParticleSpec::ellipse(Vector::new(0.1, 0.0), 0.015, 0.01, 0.0),
            ],
            vec![],
            material(),
            1e-4,
        );
        assert!(spec.validate().is_ok());
        spec.particles[1].semi_axes[0] = -1.0;
        assert_eq!(
            spec.validate().unwrap_err().to_string(),
            "particles[1].semi_axes[0] must be finite and > 0, got -1"
        );
        spec.particles[1].semi_axes[0] = 0.015;
        spec.particles[0].semi_axes[1] = 0.02;
        assert_eq!(
            spec.validate().unwrap_err().to_string(),
            "particles[0].semi_axes[1] must equal semi_axes[0] = 0.01 for a disk, got 0.02"
        );
        spec.particles[0].semi_axes[1] = 0.01;
        spec.materials[0].friction = -0.5;
        assert_eq!(
            spec.validate().unwrap_err().to_string(),
            "materials[0].friction must be finite and >= 0, got -0.5"
        );
        spec.materials[0].friction = 0.5;
        spec.particles[1].material = 3;
        assert_eq!(
            spec.validate().unwrap_err().to_string(),
            "particles[1].material must be < 1 (the number of materials), got 3"
        );
        spec.particles[1].material = 0;
        spec.dt = 0.0;
        assert_eq!(
            spec.validate().unwrap_err().to_string(),
            "dt must be finite and > 0, got 0"
        );
        spec.dt = 1e-4;
        spec.history.push(HistorySpec {
            i: 1,
            j: 1,
            spring_force: Vector::zeros(),
        });
        assert_eq!(
            spec.validate().unwrap_err().to_string(),
            "history[0].j must be in (1, 2) (i < j < particles + walls), got 1"
        );
    }
}
