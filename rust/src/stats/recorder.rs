//! Columnar buffers: one `Vec` per record column, appended at the recording cadence.

use super::observables::{EnergyObservables, Observables};
use crate::math::Real;
use crate::world::particles::Particles;

/// One record column's values, as the kernel stores them.
#[derive(Debug, Clone, Copy)]
pub enum Column<'a> {
    /// Measured values.
    Real(&'a [Real]),
    /// Counts.
    Count(&'a [i64]),
    /// Particle indices.
    Index(&'a [u32]),
    /// Flags.
    Flag(&'a [bool]),
}

impl Column<'_> {
    /// The number of entries.
    pub fn len(&self) -> usize {
        match self {
            Column::Real(v) => v.len(),
            Column::Count(v) => v.len(),
            Column::Index(v) => v.len(),
            Column::Flag(v) => v.len(),
        }
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// The record columns of docs/core-interface.md.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Records {
    /// [s]
    pub time: Vec<Real>,
    /// [m/s^2]
    pub base_acceleration_x: Vec<Real>,
    /// [m/s^2]
    pub base_acceleration_y: Vec<Real>,
    /// [m/s^2]
    pub amplitude: Vec<Real>,
    /// [m]
    pub u_ov: Vec<Real>,
    /// [rad]
    pub phi_ov: Vec<Real>,
    /// [J/m]
    pub kinetic_translational: Vec<Real>,
    /// [J/m]
    pub kinetic_rotational: Vec<Real>,
    /// touching pairs
    pub contacts: Vec<i64>,
    /// pairs at the Coulomb cap
    pub sliding_contacts: Vec<i64>,
    /// ellipse pairs with four boundary crossings
    pub four_crossing_contacts: Vec<i64>,
    /// [m^2]
    pub area: Vec<Real>,
    /// [-]
    pub area_ratio: Vec<Real>,
    /// [J/m]
    pub potential_energy: Vec<Real>,
    /// [J/m]
    pub elastic_energy: Vec<Real>,
    /// [-]
    pub max_overlap_ratio: Vec<Real>,
    /// the deepest contact's first grain (-1: none)
    pub deepest_i: Vec<i64>,
    /// its other grain, or `n + k` for wall `k` (-1: none)
    pub deepest_j: Vec<i64>,
    /// The energy accounting's columns (empty unless the world keeps it).
    pub energy: EnergyRecords,
}

/// The energy accounting's record columns (`world::energy`) [J/m].
#[derive(Debug, Clone, Default, PartialEq)]
pub struct EnergyRecords {
    /// Elastic energy of the normal springs.
    pub normal_elastic_energy: Vec<Real>,
    /// Elastic energy of the tangential springs.
    pub tangential_elastic_energy: Vec<Real>,
    /// Work of the base's pseudo-force (base frame).
    pub base_work: Vec<Real>,
    /// Work of the moving walls (base frame).
    pub wall_work: Vec<Real>,
    /// Dissipated by the normal dashpots.
    pub normal_dashpot_dissipation: Vec<Real>,
    /// Dissipated by the tangential dashpots.
    pub tangential_dashpot_dissipation: Vec<Real>,
    /// Dissipated by friction.
    pub friction_dissipation: Vec<Real>,
    /// Under a liquid: its work on the grains (base frame).
    pub fluid_work: Vec<Real>,
    /// Under a liquid: dissipated by the drag.
    pub drag_dissipation: Vec<Real>,
}

impl EnergyRecords {
    fn push(&mut self, e: &EnergyObservables) {
        self.normal_elastic_energy.push(e.elastic[0]);
        self.tangential_elastic_energy.push(e.elastic[1]);
        self.base_work.push(e.totals.base_work);
        self.wall_work.push(e.totals.wall_work);
        self.normal_dashpot_dissipation
            .push(e.totals.normal_dashpot);
        self.tangential_dashpot_dissipation
            .push(e.totals.tangential_dashpot);
        self.friction_dissipation.push(e.totals.friction);
        self.fluid_work.push(e.totals.fluid_work);
        self.drag_dissipation.push(e.totals.drag_dissipation);
    }

    /// The liquid's columns, named, in the order of docs/core-interface.md: the one
    /// list of them (Python's `deem.tables.LIQUID_ENERGY` follows it,
    /// `_core.LIQUID_ENERGY_COLUMNS` exports it). A run under a liquid that accounts
    /// for energy records these after [`EnergyRecords::columns`].
    pub fn liquid_columns(&self) -> [(&'static str, Column<'_>); 2] {
        [
            ("fluid_work", Column::Real(&self.fluid_work)),
            ("drag_dissipation", Column::Real(&self.drag_dissipation)),
        ]
    }

    /// The columns, named, in the order of docs/core-interface.md: the one list of
    /// them (Python's `deem.tables.ENERGY` follows it, `_core.ENERGY_COLUMNS` exports
    /// it). A run that accounts for energy records these after `Records::columns`.
    pub fn columns(&self) -> [(&'static str, Column<'_>); 7] {
        use Column::Real;
        [
            ("normal_elastic_energy", Real(&self.normal_elastic_energy)),
            (
                "tangential_elastic_energy",
                Real(&self.tangential_elastic_energy),
            ),
            ("base_work", Real(&self.base_work)),
            ("wall_work", Real(&self.wall_work)),
            (
                "normal_dashpot_dissipation",
                Real(&self.normal_dashpot_dissipation),
            ),
            (
                "tangential_dashpot_dissipation",
                Real(&self.tangential_dashpot_dissipation),
            ),
            ("friction_dissipation", Real(&self.friction_dissipation)),
        ]
    }
}

impl Records {
    /// Appends one record.
    pub fn push(&mut self, o: &Observables) {
        self.time.push(o.time);
        self.base_acceleration_x.push(o.base_acceleration.x);
        self.base_acceleration_y.push(o.base_acceleration.y);
        self.amplitude.push(o.amplitude);
        self.u_ov.push(o.u_ov);
        self.phi_ov.push(o.phi_ov);
        self.kinetic_translational.push(o.kinetic_translational);
        self.kinetic_rotational.push(o.kinetic_rotational);
        self.contacts.push(o.contacts as i64);
        self.sliding_contacts.push(o.sliding_contacts as i64);
        self.four_crossing_contacts
            .push(o.four_crossing_contacts as i64);
        self.area.push(o.area);
        self.area_ratio.push(o.area_ratio);
        self.potential_energy.push(o.potential);
        self.elastic_energy.push(o.elastic);
        self.max_overlap_ratio.push(o.max_overlap_ratio);
        self.deepest_i.push(o.deepest[0]);
        self.deepest_j.push(o.deepest[1]);
        if let Some(e) = &o.energy {
            self.energy.push(e);
        }
    }

    /// The columns, named, in the order of docs/core-interface.md: the one list of
    /// them (Python's `deem.tables.STEPS` follows it, `_core.RECORD_COLUMNS` exports it).
    pub fn columns(&self) -> [(&'static str, Column<'_>); 18] {
        use Column::{Count, Real};
        [
            ("time", Real(&self.time)),
            ("base_acceleration_x", Real(&self.base_acceleration_x)),
            ("base_acceleration_y", Real(&self.base_acceleration_y)),
            ("amplitude", Real(&self.amplitude)),
            ("u_ov", Real(&self.u_ov)),
            ("phi_ov", Real(&self.phi_ov)),
            ("kinetic_translational", Real(&self.kinetic_translational)),
            ("kinetic_rotational", Real(&self.kinetic_rotational)),
            ("contacts", Count(&self.contacts)),
            ("sliding_contacts", Count(&self.sliding_contacts)),
            (
                "four_crossing_contacts",
                Count(&self.four_crossing_contacts),
            ),
            ("area", Real(&self.area)),
            ("area_ratio", Real(&self.area_ratio)),
            ("potential_energy", Real(&self.potential_energy)),
            ("elastic_energy", Real(&self.elastic_energy)),
            ("max_overlap_ratio", Real(&self.max_overlap_ratio)),
            ("deepest_i", Count(&self.deepest_i)),
            ("deepest_j", Count(&self.deepest_j)),
        ]
    }

    /// The number of records.
    pub fn len(&self) -> usize {
        self.time.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }
}

/// Per-particle snapshots in long form: one row per particle per snapshot.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct ParticleRecords {
    /// [s]
    pub time: Vec<Real>,
    /// particle index
    pub id: Vec<u32>,
    /// [m]
    pub x: Vec<Real>,
    /// [m]
    pub y: Vec<Real>,
    /// [rad]
    pub angle: Vec<Real>,
    /// displacement from the reference position [m]
    pub ux: Vec<Real>,
    /// [m]
    pub uy: Vec<Real>,
    /// rotation from the reference angle [rad]
    pub rotation: Vec<Real>,
    /// [m/s]
    pub vx: Vec<Real>,
    /// [m/s]
    pub vy: Vec<Real>,
    /// [rad/s]
    pub omega: Vec<Real>,
}

impl ParticleRecords {
    /// Appends a snapshot of every particle at `time`.
    pub fn push(&mut self, time: Real, p: &Particles) {
        for k in 0..p.len() {
            let (x, v) = (p.position[k], p.velocity[k]);
            let u = x - p.reference_position[k];
            self.time.push(time);
            self.id.push(k as u32);
            self.x.push(x.x);
            self.y.push(x.y);
            self.angle.push(p.angle[k]);
            self.ux.push(u.x);
            self.uy.push(u.y);
            self.rotation.push(p.angle[k] - p.reference_angle[k]);
            self.vx.push(v.x);
            self.vy.push(v.y);
            self.omega.push(p.omega[k]);
        }
    }

    /// The columns, named, in the order of docs/core-interface.md: the one list of
    /// them (Python's `deem.tables.PARTICLES` follows it, `_core.PARTICLE_COLUMNS`
    /// exports it).
    pub fn columns(&self) -> [(&'static str, Column<'_>); 11] {
        use Column::{Index, Real};
        [
            ("time", Real(&self.time)),
            ("id", Index(&self.id)),
            ("x", Real(&self.x)),
            ("y", Real(&self.y)),
            ("angle", Real(&self.angle)),
            ("ux", Real(&self.ux)),
            ("uy", Real(&self.uy)),
            ("rotation", Real(&self.rotation)),
            ("vx", Real(&self.vx)),
            ("vy", Real(&self.vy)),
            ("omega", Real(&self.omega)),
        ]
    }

    /// The number of rows.
    pub fn len(&self) -> usize {
        self.time.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }
}
