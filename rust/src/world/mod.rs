//! `World`: the grains, the walls, the contact history and `World::step`, with the
//! step's stages: the pairs (`pairs`) and the time integration (`integrate`); the
//! scene's input format is `spec`.

pub mod energy;
pub mod fluid;
pub mod integrate;
pub mod pairs;
pub mod particles;
pub mod periodic;
pub mod spec;
pub mod walls;

use crate::broadphase::{Bodies, Grid};
use crate::contact::{Contact, ContactMethod, Proximity};
use crate::error::DeemError;
use crate::excitation::{Excitation, Tilt};
use crate::law::{HertzMindlin, LinearDashpot, Material, RollingResistance};
use crate::math::{perp, Real, Vector};
use crate::parallel::{self, chunked, Executor};
use crate::shape::{ShapeKind, Wall};
use energy::{EnergyTotals, Ledger, PairEnergy};
use fluid::Fluid;
use integrate::Forces;
use pairs::{split_mobility, Dashpot, Implicit};
use pairs::{
    Chords, ChordsMut, Epsd, Grain, GrainArrays, Hertz, History, Incidence, Linear, NoRolling,
    PairContext, PairForce, PairLaws, PairSlot, Rolling,
};
use particles::Particles;
use spec::{Continuation, SceneSpec};
use std::sync::Arc;
use walls::WallDrives;

/// The Verlet skin as a fraction of the largest bounding radius: wide enough that a
/// settled pile rarely rebuilds, narrow enough to add few idle candidate pairs.
const SKIN_FRACTION: Real = 0.2;

/// A scene being stepped.
#[derive(Debug)]
pub struct World {
    /// The grains.
    pub particles: Particles,
    /// The walls (fixed in the base frame, unless `drives` moves them).
    pub walls: Vec<Wall>,
    /// Material row of each wall.
    pub wall_material: Vec<u32>,
    /// The materials table.
    pub materials: Vec<Material>,
    /// Gravity [m/s^2].
    pub gravity: Vector,
    /// Time step [s].
    pub dt: Real,
    /// Base acceleration history.
    pub excitation: Excitation,
    /// Simulated time [s].
    pub time: Real,
    /// Step counter.
    pub step: u64,
    /// Candidate pairs with their contact history, sorted by `(i, j)`.
    pub pairs: Vec<PairSlot>,
    /// The chord history of each pair in `pairs` (ellipse pairs only; stored only in a
    /// scene with an ellipse).
    pub chords: Chords,
    /// How many times the candidate list was rebuilt.
    pub rebuilds: u64,
    /// How ellipse pairs are solved.
    pub contact_method: ContactMethod,
    laws: Vec<LinearDashpot>,
    /// Rolling resistance per pair of materials (as `laws`), empty when no material has
    /// any: the step then runs the pair loop without it (`pairs::NoRolling`).
    rolling: Vec<RollingResistance>,
    /// The rolling spring torque on `i` of each pair in `pairs` [N m] (empty without
    /// rolling resistance).
    pub rolling_springs: Vec<Real>,
    rolling_scratch: Vec<Real>,
    /// The Hertz–Mindlin law per pair of materials (as `laws`), empty for a scene of
    /// linear materials: the step then runs the pair loop with `laws` (`pairs::Linear`).
    hertz: Vec<HertzMindlin>,
    /// The clock's origin `(time, step)`: time is `origin.0 + (step - origin.1) dt`.
    pub origin: (Real, u64),
    grid: Grid,
    keys: Vec<(u32, u32)>,
    grains: Vec<Grain>,
    /// Each pair's force and torques, left by the parallel pair loop for the kick.
    pair_forces: Vec<PairForce>,
    incidence: Incidence,
    exec: Arc<Executor>,
    /// The energy accounting, if the scene asks for it (`SceneSpec::energy`).
    pub energy: Option<Ledger>,
    /// The moving walls, `None` if every wall is fixed (`walls`).
    pub drives: Option<WallDrives>,
    /// The box of a scene periodic along x (`periodic`).
    seam: Option<periodic::Seam>,
    /// Gravity turning slowly.
    pub tilt: Option<Tilt>,
    /// The liquid the grains are in, if any (`None`: a dry scene).
    pub fluid: Option<Fluid>,
    /// The velocity the contact dashpots read (`pairs::dashpot`).
    pub dashpot: Dashpot,
    /// Each grain's inverse mass and inertia split among its contacts at the last
    /// evaluation, for the implicit dashpot (`pairs::split_mobility`; empty otherwise).
    split_mobility: Vec<[Real; 2]>,
}

impl World {
    /// Builds a world from a scene (checked first), on `threads` threads (`None`: the
    /// rayon default), and computes the forces of the initial state, or with
    /// `spec.continuation` takes the accelerations and contacts it carries.
    pub fn new(spec: &SceneSpec, threads: Option<usize>) -> Result<Self, DeemError> {
        spec.validate()?;
        let particles = Particles::from_spec(spec);
        let walls = spec
            .walls
            .iter()
            .map(|w| Wall::new(w.point, w.normal))
            .collect::<Result<Vec<_>, _>>()?;
        let m = spec.materials.len();
        let mut laws = Vec::with_capacity(m * m);
        for a in &spec.materials {
            for b in &spec.materials {
                laws.push(LinearDashpot::mix(a, b));
            }
        }
        let rolling = if spec.materials.iter().any(|m| m.rolling_friction > 0.0) {
            let mix = |a| {
                spec.materials
                    .iter()
                    .map(move |b| RollingResistance::mix(a, b))
            };
            spec.materials.iter().flat_map(mix).collect()
        } else {
            Vec::new()
        };
        let mut hertz = Vec::new();
        if spec.materials.iter().any(Material::is_hertz) {
            for (k, a) in spec.materials.iter().enumerate() {
                for b in &spec.materials {
                    hertz.push(HertzMindlin::mix(
                        a,
                        b,
                        &format!("materials[{k}].restitution"),
                    )?);
                }
            }
        }
        let r_max = particles
            .bounding_radius
            .iter()
            .cloned()
            .fold(0.0, Real::max);
        let skin = if r_max > 0.0 {
            SKIN_FRACTION * r_max
        } else {
            1.0
        };
        let n = particles.len();
        let ellipses = (particles.shape.iter())
            .filter(|&&s| s == ShapeKind::Ellipse)
            .count();
        let crossover = parallel::crossover(n - ellipses, ellipses);
        let fluid = (spec.fluid).map(|f| Fluid::new(f, &particles, &spec.excitation));
        let mut world = World {
            particles,
            walls,
            wall_material: spec.walls.iter().map(|w| w.material).collect(),
            materials: spec.materials.clone(),
            gravity: spec.gravity,
            dt: spec.dt,
            excitation: spec.excitation.clone().validated()?,
            time: spec.time,
            step: spec.step,
            pairs: Vec::new(),
            chords: Chords::new(ellipses > 0),
            rebuilds: 0,
            contact_method: spec.contact_method,
            laws,
            rolling,
            rolling_springs: Vec::new(),
            rolling_scratch: Vec::new(),
            hertz,
            origin: spec
                .continuation
                .as_ref()
                .map_or((spec.time, spec.step), |r| r.origin),
            grid: Grid::new(skin),
            keys: Vec::new(),
            // Packed whole by `pack` here, their state then by each step's drift.
            grains: vec![Grain::default(); n],
            pair_forces: Vec::new(),
            incidence: Incidence::default(),
            exec: Arc::new(Executor::new(threads)?.with_crossover(crossover)),
            energy: spec.energy.then(|| {
                let totals = spec.continuation.as_ref().and_then(|r| r.energy.as_ref());
                let liquid_grains = if fluid.is_some() { n } else { 0 };
                Ledger::new(
                    totals.map_or(EnergyTotals::default(), |e| e.totals),
                    liquid_grains,
                )
            }),
            drives: None,
            seam: periodic::Seam::of(spec),
            tilt: spec.tilt,
            fluid,
            dashpot: spec.dashpot,
            split_mobility: Vec::new(),
        };
        world.drives = WallDrives::new(&spec.wall_drives, &world.walls);
        world.rebuild_pairs();
        match &spec.continuation {
            Some(r) => {
                world.continue_from(spec, r);
                world.pack();
            }
            None => {
                world.pack();
                world.preload(spec);
                world.forces(false)?;
                world.drive_walls(false);
                world.pass(Some(0.0), false)?;
            }
        }
        Ok(world)
    }

    /// Gravity at time `t`: the scene's, turned by the tilt if it has one.
    pub fn gravity_at(&self, t: Real) -> Vector {
        match &self.tilt {
            None => self.gravity,
            Some(tilt) => tilt.gravity(self.gravity, t),
        }
    }

    /// The box of a scene periodic along x.
    pub fn periodic(&self) -> Option<spec::Periodic> {
        self.seam.as_ref().map(|s| s.cell)
    }

    /// The number of threads the step uses.
    pub fn threads(&self) -> usize {
        self.exec.threads()
    }

    /// The executor the step runs on.
    pub fn executor(&self) -> Arc<Executor> {
        Arc::clone(&self.exec)
    }

    /// The Verlet skin of the broadphase [m].
    pub fn skin(&self) -> Real {
        self.grid.skin()
    }

    /// The overlap of pair `q` where the grains are now [m], `None` unless the pair
    /// touched at the last evaluation: the pair's geometry recomputed (the slots keep
    /// no overlap), warm-started from that evaluation as it would be (an ellipse
    /// pair's then agrees with the evaluation's to the solver's tolerance, ~1e-15).
    pub fn overlap(&self, q: usize) -> Option<Real> {
        self.contact(q).map(|c| c.overlap)
    }

    /// The contact of pair `q` where the grains are now, as [`World::overlap`] finds it.
    fn contact(&self, q: usize) -> Option<Contact> {
        let slot = &self.pairs[q];
        if !slot.touching {
            return None;
        }
        let (p, grains, walls) = (&self.particles, &self.grains, &self.walls);
        let mut history = self.chords[q];
        match pairs::geometry(
            slot,
            Some(&mut history),
            p,
            grains,
            walls,
            self.contact_method,
        ) {
            Proximity::Touching(c) => Some(c),
            Proximity::Separated | Proximity::Contained => None,
        }
    }

    /// The touching contacts surveyed where the grains are now: the elastic energy their
    /// springs hold, `kn delta^2 / 2 + s^2 / (2 kt)` summed [J per m of thickness], and
    /// the deepest one relative to its pair: `(overlap / smaller minor semi-axis, i, j)`,
    /// `j` a grain or `n + k` for wall `k` (`None` without contacts). One geometry call
    /// per touching pair ([`World::overlap`]); for records, not the step. Under the
    /// Hertz–Mindlin law the energy is the accounting's ([`World::elastic_energy`]) when
    /// the scene keeps one, else Hertz's `8/15 E* sqrt(R*) delta^(5/2)` (`2/5` of the
    /// secant `kn` times `delta^2`) and `s^2 / (2 kt)` with Mindlin's `kt`, each at the
    /// contact's overlap and `R*`: what the accounting books at each evaluation.
    pub fn contact_survey(&self) -> (Real, Option<(Real, usize, usize)>) {
        let p = &self.particles;
        let n = p.len();
        let hertz = Hertz {
            laws: &self.hertz,
            materials: self.materials.len(),
        };
        let (mut elastic, mut deepest) = (0.0, None::<(Real, usize, usize)>);
        for (q, slot) in self.pairs.iter().enumerate() {
            let Some(c) = self.contact(q) else {
                continue;
            };
            let overlap = c.overlap;
            let (i, j) = (slot.i as usize, slot.j as usize);
            let (m_j, b_j) = if j < n {
                (p.material[j], p.semi_axes[j][1])
            } else {
                (self.wall_material[j - n], Real::INFINITY)
            };
            let (normal, kt) = if self.hertz.is_empty() {
                let law = &self.laws[p.material[i] as usize * self.materials.len() + m_j as usize];
                (0.5 * law.kn * overlap * overlap, law.kt)
            } else {
                let gj = (j < n).then(|| (j, &self.grains[j]));
                let law = hertz.linearised((i, &self.grains[i]), gj, m_j, &c, p);
                // Hertz's spring holds 2/5 of its secant's `kn delta^2`.
                (0.4 * law.kn * overlap * overlap, law.kt)
            };
            elastic += normal;
            if kt > 0.0 {
                elastic += 0.5 * slot.tangential_spring * slot.tangential_spring / kt;
            }
            let ratio = overlap / p.semi_axes[i][1].min(b_j);
            if deepest.is_none_or(|(r, _, _)| ratio > r) {
                deepest = Some((ratio, i, j));
            }
        }
        if let (false, Some([normal, tangential])) = (self.hertz.is_empty(), self.elastic_energy())
        {
            elastic = normal + tangential;
        }
        (elastic, deepest)
    }

    fn rebuild_pairs(&mut self) {
        if self.seam.is_some() {
            self.rebuild_periodic();
        } else {
            let p = &self.particles;
            let bodies = Bodies {
                position: &p.position,
                radius: &p.bounding_radius,
                bonded: &p.bonded,
            };
            let exec = &self.exec;
            self.grid
                .build_on(&bodies, &self.walls, &mut self.keys, exec);
            self.rebuilds += 1;
            if !self.rolling.is_empty() {
                let (springs, scratch) = (&mut self.rolling_springs, &mut self.rolling_scratch);
                pairs::carry(&self.pairs, springs, &self.keys, scratch);
            }
            self.chords.merge(&mut self.pairs, &self.keys);
            self.incidence.invalidate();
        }
        if let Some(d) = &mut self.drives {
            d.built(&self.walls);
        }
        if let Some(energy) = &mut self.energy {
            energy.follow(&self.pairs);
        }
    }

    /// Installs the preloaded springs of `spec.history` on the pairs that touch now
    /// (a preloaded pair that does not touch is dropped, as history always is), on the
    /// packed grains.
    fn preload(&mut self, spec: &SceneSpec) {
        let mut k = 0;
        for h in &spec.history {
            while k < self.pairs.len() && self.pairs[k].key() < (h.i, h.j) {
                k += 1;
            }
            let Some(slot) = self.pairs.get_mut(k) else {
                break;
            };
            if slot.key() != (h.i, h.j) {
                continue;
            }
            let (method, history) = (self.contact_method, self.chords.get_mut(k));
            let (p, grains) = (&self.particles, &self.grains);
            if let Proximity::Touching(c) =
                pairs::geometry(slot, history, p, grains, &self.walls, method)
            {
                slot.tangential_spring = -h.spring_force.dot(&perp(c.normal));
                slot.normal = c.normal;
                slot.point = c.point;
                slot.touching = true;
            }
        }
    }

    /// Installs the exact state a running simulation had: accelerations and each
    /// contact's history as it was (no geometry recomputed, nothing rounded).
    fn continue_from(&mut self, spec: &SceneSpec, r: &Continuation) {
        let p = &mut self.particles;
        for &k in &p.free {
            let k = k as usize;
            p.acceleration[k] = r.acceleration[k];
            p.angular_acceleration[k] = r.angular_acceleration[k];
        }
        let mut k = 0;
        for (q, (h, c)) in spec.history.iter().zip(&r.contacts).enumerate() {
            while k < self.pairs.len() && self.pairs[k].key() < (h.i, h.j) {
                k += 1;
            }
            // A pair that touches is always a candidate (the skin is positive).
            let Some(slot) = self.pairs.get_mut(k) else {
                break;
            };
            if slot.key() == (h.i, h.j) {
                slot.tangential_spring = c.tangential;
                slot.normal = c.normal;
                slot.point = c.point;
                if let Some(history) = self.chords.get_mut(k) {
                    history.chord = c.chord;
                }
                if !self.rolling.is_empty() {
                    self.rolling_springs[k] = c.rolling;
                }
                slot.sliding = c.sliding;
                slot.touching = true;
                slot.force = c.force;
                let carried = r.energy.as_ref().map(|e| e.contacts[q]);
                if let (Some(ledger), Some(last)) = (&mut self.energy, carried) {
                    ledger.pairs[k].last = last;
                }
                let hertz = r.energy.as_ref().and_then(|e| e.hertz.get(q));
                if let (Some(ledger), Some(&hertz)) = (&mut self.energy, hertz) {
                    ledger.pairs[k].hertz = hertz;
                }
                let rolling = r.energy.as_ref().and_then(|e| e.rolling.get(q));
                if let (Some(ledger), Some(&rolling)) = (&mut self.energy, rolling) {
                    ledger.pairs[k].rolling = rolling;
                }
            }
        }
    }

    /// Whether the pairs are evaluated in parallel, their forces then summed per grain
    /// by the kick (`Forces::Gather`); serially they are summed in the pair loop.
    fn gathers(&self) -> bool {
        let n = self.particles.len();
        self.exec.chunk(n, n).is_some()
    }

    /// Evaluates every candidate pair on the packed grains (`pack`, or the drift) and,
    /// serially, sums the forces onto each grain in pair order; with the rolling
    /// resistance when a material has some, by the Hertz–Mindlin law when the materials
    /// follow it (the choices made once per step).
    fn forces(&mut self, advance: bool) -> Result<(), DeemError> {
        if self.hertz.is_empty() {
            return match self.dashpot {
                Dashpot::Predicted => self.forces_by(advance, Linear),
                Dashpot::Implicit => self.forces_implicit(advance, Linear),
            };
        }
        let hertz = std::mem::take(&mut self.hertz);
        let materials = self.materials.len();
        let laws = Hertz {
            laws: &hertz,
            materials,
        };
        let result = match self.dashpot {
            Dashpot::Predicted => self.forces_by(advance, laws),
            Dashpot::Implicit => self.forces_implicit(advance, laws),
        };
        self.hertz = hertz;
        result
    }

    /// [`World::forces`] by the pair laws `laws` with the implicit contact dashpot
    /// (`pairs::dashpot`), each grain's contacts counted first.
    fn forces_implicit<L: PairLaws>(&mut self, advance: bool, laws: L) -> Result<(), DeemError> {
        let mut mobility = std::mem::take(&mut self.split_mobility);
        split_mobility(&self.pairs, &self.particles, &mut mobility);
        let result = self.forces_by(
            advance,
            Implicit {
                laws,
                mobility: &mobility,
            },
        );
        self.split_mobility = mobility;
        result
    }

    /// [`World::forces`] by the pair laws `laws`.
    fn forces_by<L: PairLaws>(&mut self, advance: bool, pair_laws: L) -> Result<(), DeemError> {
        if self.rolling.is_empty() {
            // A vector of `()` is not allocated.
            let mut none = vec![(); self.pairs.len()];
            return self.forces_with(advance, (pair_laws, NoRolling), &mut none);
        }
        let laws = std::mem::take(&mut self.rolling);
        let mut springs = std::mem::take(&mut self.rolling_springs);
        let materials = self.materials.len();
        let rolling = Epsd {
            laws: &laws,
            materials,
        };
        let result = self.forces_with(advance, (pair_laws, rolling), &mut springs);
        self.rolling = laws;
        self.rolling_springs = springs;
        result
    }

    /// [`World::forces`] by the pair laws and rolling resistance of `model`, with the
    /// pairs' rolling `springs`; with the energy accounting, each pair's share of the
    /// step too (`forces_counted`).
    fn forces_with<L: PairLaws, R: Rolling>(
        &mut self,
        advance: bool,
        model: (L, R),
        springs: &mut [R::Spring],
    ) -> Result<(), DeemError> {
        if self.energy.is_some() {
            self.forces_counted::<true, L, R>(advance, model, springs)
        } else {
            self.forces_counted::<false, L, R>(advance, model, springs)
        }
    }

    /// [`World::forces_with`], compiled with and without (`E`) the energy accounting.
    fn forces_counted<const E: bool, L: PairLaws, R: Rolling>(
        &mut self,
        advance: bool,
        model: (L, R),
        springs: &mut [R::Spring],
    ) -> Result<(), DeemError> {
        let n = self.particles.len();
        // The ledger's entries, out of the world while the pairs are evaluated.
        let mut energy = match &mut self.energy {
            Some(ledger) if E => std::mem::take(&mut ledger.pairs),
            _ => Vec::new(),
        };
        let gathers = self.gathers();
        // The sums are taken out of the grains while the pairs read the grains.
        let mut force = std::mem::take(&mut self.particles.force);
        let mut torque = std::mem::take(&mut self.particles.torque);
        let p = &self.particles;
        let cx = PairContext {
            particles: p,
            grains: &self.grains,
            walls: &self.walls,
            wall_material: &self.wall_material,
            laws: &self.laws,
            materials: self.materials.len(),
            method: self.contact_method,
            dt: self.dt,
            advance,
            drives: self.drives.as_ref().map(|d| &d.drive[..]),
        };
        if gathers {
            if self.incidence.is_stale() {
                self.incidence.build(&self.pairs, n);
            }
            self.pair_forces
                .resize(self.pairs.len(), PairForce::default());
        }
        let arrays = PairArrays {
            slots: &mut self.pairs,
            springs,
            out: &mut self.pair_forces,
            energy: &mut energy,
            force: &mut force,
            torque: &mut torque,
        };
        // The loop compiled for the histories the scene keeps: a scene of disks keeps
        // none, and its loop tests no grain's kind (`pairs::History`).
        let contained = match self.chords.arrays_mut() {
            ChordsMut::Kept(chords) => {
                evaluate_pairs::<E, _, L, R>(&self.exec, gathers, chords, arrays, &cx, model)
            }
            ChordsMut::Absent(chords) => {
                evaluate_pairs::<E, _, L, R>(&self.exec, gathers, chords, arrays, &cx, model)
            }
        };
        if let Some(ledger) = &mut self.energy {
            if E {
                ledger.pairs = energy;
            }
        }
        self.particles.force = force;
        self.particles.torque = torque;
        match contained {
            None => Ok(()),
            Some(q) => {
                let s = &self.pairs[q];
                Err(DeemError::Contained {
                    step: self.step,
                    time: self.time,
                    particle: s.i as usize,
                    other: s.j as usize,
                })
            }
        }
    }

    /// Whether the contacts follow the Hertz–Mindlin law (`law::HertzMindlin`).
    pub fn is_hertz(&self) -> bool {
        !self.hertz.is_empty()
    }

    /// The elastic energy of the contacts' normal and tangential springs as the energy
    /// accounting has them, `sum kn delta^2 / 2` and `sum s^2 / (2 kt)` over the pairs
    /// touching at the last evaluation [J per m of thickness]; `None` without it.
    pub fn elastic_energy(&self) -> Option<[Real; 2]> {
        let ledger = self.energy.as_ref()?;
        let (p, n) = (&self.particles, self.particles.len());
        let (mut normal, mut tangential) = (0.0, 0.0);
        for (q, (slot, e)) in self.pairs.iter().zip(&ledger.pairs).enumerate() {
            if !slot.touching {
                continue;
            }
            // The rolling spring's `M_k^2 / (2 kr)`, with the tangential springs'.
            if e.rolling[1] > 0.0 {
                let m = self.rolling_springs[q];
                tangential += 0.5 * m * m / e.rolling[1];
            }
            let j = slot.j as usize;
            let m_j = if j < n {
                p.material[j]
            } else {
                self.wall_material[j - n]
            };
            let law = &self.laws
                [p.material[slot.i as usize] as usize * self.materials.len() + m_j as usize];
            // Under Hertz–Mindlin the last evaluation's spring energy and `kt`.
            let (energy, kt) = if self.hertz.is_empty() {
                (0.5 * law.kn * e.last[0] * e.last[0], law.kt)
            } else {
                (e.hertz[0], e.hertz[1])
            };
            normal += energy;
            if kt > 0.0 {
                tangential += 0.5 * slot.tangential_spring * slot.tangential_spring / kt;
            }
        }
        Some([normal, tangential])
    }

    /// With moving walls: the grains' force on each wall from the forces just computed,
    /// and each servo's velocity for the next step (`walls::WallDrives::after_forces`).
    /// Returns the walls' work on the grains over the step that led here if `step`: the
    /// trapezoidal rule `-dt/2 sum v . (F(t) + F(t + dt))`, `v` each wall's velocity over
    /// the step and `F` the grains' force on it (docs/design.md section 9); else 0.
    fn drive_walls(&mut self, step: bool) -> Real {
        let Some(d) = &mut self.drives else {
            return 0.0;
        };
        let before = d.power();
        let (p, n, m) = (&self.particles, self.particles.len(), self.materials.len());
        let (laws, wall_material) = (&self.laws, &self.wall_material);
        let after = d.after_forces(&self.pairs, n, &self.walls, self.dt, |s| {
            let m_i = p.material[s.i as usize] as usize;
            laws[m_i * m + wall_material[s.j as usize - n] as usize]
        });
        if step {
            -0.5 * self.dt * (before + after)
        } else {
            0.0
        }
    }

    /// Packs the grains for the pair loop (`pairs::Grain`) outside a step (a step's
    /// drift packs their state, `Grain::moved`, the rest of each record fixed).
    fn pack(&mut self) {
        let p = &self.particles;
        let half = 0.5 * self.dt;
        chunked!(
            self.exec,
            p.len(),
            (self.grains),
            |base, grains: Grain| Grain::pack(
                grains,
                &GrainArrays::of(p, base, grains.len()),
                half
            ),
            |_, _| ()
        )
    }

    /// One pass over the grains (`integrate::pass`): with `kick` the accelerations of
    /// the current forces at the current time and a kick of that `dt` (the final half
    /// kick of a step, or 0 at the start of a simulation), then with `drift` the drift
    /// that opens the next step. Returns whether the drift moved a grain beyond the
    /// broadphase's limit.
    fn pass(&mut self, kick: Option<Real>, drift: bool) -> Result<bool, DeemError> {
        let forces = if self.gathers() {
            Forces::Gather(&self.pair_forces, &self.incidence)
        } else {
            Forces::Summed
        };
        let kick = kick.map(|dt| integrate::Kick {
            forces,
            dt,
            field: self.gravity_at(self.time) - self.excitation.acceleration(self.time),
        });
        // The grid is built for these grains since `World::new`.
        let drift = drift.then(|| integrate::Drift {
            dt: self.dt,
            since: self.grid.built_at(),
            limit: self.grid.limit(),
        });
        let gravity = self.gravity_at(self.time);
        if let Some(hindered) = self.fluid.as_mut().and_then(|f| f.hindered.as_mut()) {
            hindered.survey(&self.particles.position);
        }
        let liquid = (self.fluid.as_ref()).map(|f| f.at(self.time, gravity, &self.excitation));
        let (p, grains) = (&mut self.particles, &mut self.grains);
        match integrate::pass(p, grains, kick, drift, liquid, &self.exec) {
            (None, moved) => Ok(moved),
            (Some(particle), _) => Err(DeemError::NonFinite {
                step: self.step,
                time: self.time,
                particle,
            }),
        }
    }

    /// [`World::pass`], booking the liquid's terms of the energy accounting in a scene
    /// with both (`energy::LiquidBook`): the kick (`before` the time the step it closes
    /// started at) and the drift then run as two passes, the same operations per grain,
    /// each booked after it.
    fn pass_booked(
        &mut self,
        kick: Option<Real>,
        drift: bool,
        before: Real,
    ) -> Result<bool, DeemError> {
        if self.fluid.is_none() || self.energy.is_none() {
            return self.pass(kick, drift);
        }
        let (now, then) = (self.gravity_at(self.time), self.gravity_at(before));
        if let Some(dt) = kick {
            if let Some(ledger) = &mut self.energy {
                ledger.liquid.save(&self.particles);
            }
            self.pass(Some(dt), false)?;
            if let (Some(ledger), Some(fluid)) = (&mut self.energy, &self.fluid) {
                let liquid = fluid.at(self.time, now, &self.excitation);
                let previous = fluid.at(before, then, &self.excitation);
                let share = (ledger.liquid).closing(&self.particles, &liquid, &previous, 0.5 * dt);
                ledger.totals.add_liquid(share);
            }
        }
        if !drift {
            return Ok(false);
        }
        if let Some(ledger) = &mut self.energy {
            ledger.liquid.save(&self.particles);
        }
        let moved = self.pass(None, true)?;
        if let (Some(ledger), Some(fluid)) = (&mut self.energy, &self.fluid) {
            let liquid = fluid.at(self.time, now, &self.excitation);
            let share = (ledger.liquid).opening(&self.particles, &liquid, 0.5 * self.dt);
            ledger.totals.add_liquid(share);
        }
        Ok(moved)
    }

    /// Advances the world by one time step `dt` (see `integrate` for the scheme).
    pub fn step(&mut self) -> Result<(), DeemError> {
        self.advance(1)
    }

    /// Advances the world by `steps` time steps, on the executor's threads throughout,
    /// each step's kick and the next one's drift in one pass over the grains: the same
    /// operations per grain in the same order as `steps` calls of [`World::step`], to
    /// the bit. An error stops at the step it names; the grains are then left as the
    /// failing pass left them (for a grain gone non-finite, with the next step's drift
    /// applied after the kick, the step counter and time still those of the error).
    pub fn advance(&mut self, steps: u64) -> Result<(), DeemError> {
        let exec = Arc::clone(&self.exec);
        exec.install(self.particles.len(), || {
            if steps == 0 {
                return Ok(());
            }
            let mut moved = self.pass_booked(None, true, self.time)?;
            for left in (0..steps).rev() {
                let before = self.time;
                self.step += 1;
                self.time = self.origin.0 + (self.step - self.origin.1) as Real * self.dt;
                if let Some(d) = &self.drives {
                    moved |= d.drift(&mut self.walls, self.dt, self.grid.limit());
                }
                if moved {
                    self.rebuild_pairs();
                }
                self.forces(true)?;
                if let Some(ledger) = &mut self.energy {
                    let e = &self.excitation;
                    let base = [e.acceleration(before), e.acceleration(self.time)];
                    ledger.step(&self.particles, base, self.dt);
                }
                let wall_work = self.drive_walls(true);
                if let Some(ledger) = &mut self.energy {
                    ledger.totals.wall_work += wall_work;
                }
                // The kick closing this step, and unless it is the last the drift
                // opening the next.
                moved = self.pass_booked(Some(self.dt), left > 0, before)?;
            }
            Ok(())
        })
    }
}

/// The pairs' arrays the pair loop writes: their slots, rolling springs and (when the
/// forces are gathered) forces, their energy accounting (read only with `E`), and the
/// grains' sums (when the forces are not gathered).
struct PairArrays<'a, S> {
    slots: &'a mut [PairSlot],
    springs: &'a mut [S],
    out: &'a mut [PairForce],
    energy: &'a mut [PairEnergy],
    force: &'a mut [Vector],
    torque: &'a mut [Real],
}

/// Evaluates every pair with its chord history in `chords` (one per pair): serially
/// each pair's force added to the grains as soon as it is computed (one pass over the
/// pairs), or, if the forces are `gathered`, on the executor's threads, each pair's
/// force left in `out` (the same terms in the same order, `Forces::Gather`). Returns
/// the first pair found contained, if any.
#[inline(never)]
fn evaluate_pairs<const E: bool, H: History, L: PairLaws, R: Rolling>(
    exec: &Executor,
    gathered: bool,
    chords: &mut [H],
    a: PairArrays<'_, R::Spring>,
    cx: &PairContext,
    model: (L, R),
) -> Option<usize> {
    let n = cx.particles.len();
    let springs = a.springs;
    if !gathered {
        return pairs::evaluate_all::<E, H, L, R>(
            a.slots, chords, springs, a.energy, cx, model, a.force, a.torque,
        );
    }
    if E {
        chunked!(
            exec,
            n,
            (a.slots, chords, springs, a.out, a.energy),
            |base,
             slots: PairSlot,
             chords: H,
             springs: R::Spring,
             out: PairForce,
             e: PairEnergy| {
                evaluate_chunk::<E, H, L, R>(base, slots, chords, springs, out, e, cx, model)
            },
            |a: Option<usize>, b| a.or(b)
        )
    } else {
        chunked!(
            exec,
            n,
            (a.slots, chords, springs, a.out),
            |base, slots: PairSlot, chords: H, springs: R::Spring, out: PairForce| {
                evaluate_chunk::<E, H, L, R>(base, slots, chords, springs, out, &mut [], cx, model)
            },
            |a: Option<usize>, b| a.or(b)
        )
    }
}

/// Evaluates a chunk of the pairs (`slots`, the first being pair `base`; `chords` their
/// chord histories), leaving each pair's force in `out` and, with `E`, its energy
/// accounting in `energy` (unread without). Returns the first pair found contained, if
/// any.
///
/// On x86-64 CPUs with AVX the loop runs a copy of itself compiled for AVX, the same
/// IEEE operations (no fused multiply-add), as the serial loop does
/// (`pairs::evaluate_all`).
#[inline(always)]
#[allow(clippy::too_many_arguments)] // reason: the chunk's arrays, one call site
fn evaluate_chunk<const E: bool, H: History, L: PairLaws, R: Rolling>(
    base: usize,
    slots: &mut [PairSlot],
    chords: &mut [H],
    springs: &mut [R::Spring],
    out: &mut [PairForce],
    energy: &mut [PairEnergy],
    cx: &PairContext,
    model: (L, R),
) -> Option<usize> {
    let arrays = (slots, chords, springs, out, energy);
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx") {
        // SAFETY: the CPU supports AVX (detected just above).
        return unsafe { evaluate_chunk_avx::<E, H, L, R>(base, arrays, cx, model) };
    }
    evaluate_chunk_body::<E, H, L, R>(base, arrays, cx, model)
}

/// A chunk's arrays for [`evaluate_chunk`]: its slots, chord histories, rolling
/// springs, forces and energy accounting.
type ChunkArrays<'a, H, S> = (
    &'a mut [PairSlot],
    &'a mut [H],
    &'a mut [S],
    &'a mut [PairForce],
    &'a mut [PairEnergy],
);

/// [`evaluate_chunk_body`] compiled for AVX (see [`evaluate_chunk`]).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
fn evaluate_chunk_avx<const E: bool, H: History, L: PairLaws, R: Rolling>(
    base: usize,
    arrays: ChunkArrays<H, R::Spring>,
    cx: &PairContext,
    model: (L, R),
) -> Option<usize> {
    if pairs::lanes::plain::<E, H, L, R>(cx) {
        let (slots, chords, springs, out, _) = arrays;
        let keep = |k: usize, _: &PairSlot, f| out[k] = f;
        return pairs::lanes::blocks::<E, H, L, R>(base, (slots, chords, springs), cx, model, keep);
    }
    evaluate_chunk_body::<E, H, L, R>(base, arrays, cx, model)
}

/// The body of [`evaluate_chunk`].
#[inline(always)]
fn evaluate_chunk_body<const E: bool, H: History, L: PairLaws, R: Rolling>(
    base: usize,
    (slots, chords, springs, out, energy): ChunkArrays<H, R::Spring>,
    cx: &PairContext,
    model: (L, R),
) -> Option<usize> {
    let mut first = None;
    let pairs = slots.iter_mut().zip(chords).zip(springs).zip(out);
    for (k, (((slot, history), spring), out)) in pairs.enumerate() {
        let mut unused = PairEnergy::default();
        let e = if E { &mut energy[k] } else { &mut unused };
        let (inside, force) = pairs::evaluate::<E, H, L, R>(slot, history, spring, e, cx, model);
        *out = force;
        if inside {
            pairs::contained(&mut first, base + k);
        }
    }
    first
}

#[cfg(test)]
impl World {
    /// What the pair loop reads of this world, the springs advancing, the walls fixed
    /// (for tests that run a pair loop on a world's state).
    pub(crate) fn pair_context(&self) -> PairContext<'_> {
        PairContext {
            particles: &self.particles,
            grains: &self.grains,
            walls: &self.walls,
            wall_material: &self.wall_material,
            laws: &self.laws,
            materials: self.materials.len(),
            method: self.contact_method,
            dt: self.dt,
            advance: true,
            drives: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::spec::{ParticleSpec, WallSpec};

    #[test]
    fn bonded_grains_stay_put_and_their_pairs_are_not_tested() {
        // Two overlapping bonded disks on the floor and a free one falling onto them.
        let mut a = ParticleSpec::disk(Vector::new(0.0, 0.0099), 0.01);
        a.bonded = true;
        a.velocity = Vector::new(1.0, 0.0); // ignored: bonded grains have no dofs
        let mut b = a;
        b.position.x = 0.0195;
        let c = ParticleSpec::disk(Vector::new(0.01, 0.03), 0.01);
        let floor = WallSpec {
            point: Vector::zeros(),
            normal: Vector::new(0.0, 1.0),
            material: 0,
        };
        let material = Material::from_row([20.0, 3.0e4, 1.0e4, 5.0, 5.0, 0.5]);
        let spec = SceneSpec::new(vec![a, b, c], vec![floor], material, 1e-4);
        let mut world = World::new(&spec, Some(1)).unwrap();
        for _ in 0..10_000 {
            world.step().unwrap();
        }
        let p = &world.particles;
        assert_eq!(p.position[0], a.position);
        assert_eq!(p.position[1], b.position);
        assert_eq!(p.velocity[0], Vector::zeros());
        let keys: Vec<(u32, u32)> = world.pairs.iter().map(|s| s.key()).collect();
        // Only the free grain's pairs: with each bonded grain, and with the floor if near.
        assert!(keys.iter().all(|&(i, j)| i == 2 || j == 2), "{keys:?}");
        // The free grain came to rest on the two bonded ones.
        let touching: Vec<(u32, u32)> = world
            .pairs
            .iter()
            .filter(|s| s.touching)
            .map(|s| s.key())
            .collect();
        assert_eq!(touching, vec![(0, 2), (1, 2)]);
        assert!(p.velocity[2].norm() < 1e-3);
    }

    #[test]
    fn a_disk_is_kept_as_an_ellipse_entry_only_in_a_scene_with_ellipses() {
        use crate::contact::Shape;
        use crate::math::unit;
        // A disk leaning on an ellipse on the floor (the pair reads the disk's entry),
        // then the disk alone (nothing reads it).
        let disk = ParticleSpec::disk(Vector::new(0.0, 0.0105), 0.01);
        let ellipse = ParticleSpec::ellipse(Vector::new(0.0195, 0.0101), 0.012, 0.01, 0.3);
        let floor = WallSpec {
            point: Vector::zeros(),
            normal: Vector::new(0.0, 1.0),
            material: 0,
        };
        let material = Material::from_row([20.0, 3.0e4, 1.0e4, 5.0, 5.0, 0.5]);
        let mixed = SceneSpec::new(vec![disk, ellipse], vec![floor], material, 1e-4);
        let mut world = World::new(&mixed, Some(1)).unwrap();
        world.advance(200).unwrap();
        let p = &world.particles;
        assert!(p.any_ellipse);
        assert!(p.position[0] != disk.position);
        for k in 0..2 {
            assert_eq!(p.ellipse[k].center, p.position[k]);
        }
        assert_eq!(p.ellipse[1].axis, unit(p.angle[1]));
        let alone = SceneSpec::new(vec![disk], vec![floor], material, 1e-4);
        let mut world = World::new(&alone, Some(1)).unwrap();
        world.advance(200).unwrap();
        let p = &world.particles;
        assert!(!p.any_ellipse);
        assert!(p.position[0] != disk.position);
        // The disk's shape is built from its position, not from the entry.
        let Shape::Disk(d) = p.shape(0) else {
            panic!("a disk")
        };
        assert_eq!(d.center, p.position[0]);
    }

    /// The chunk loop's AVX copy and its baseline give the same bits: a pile of disks
    /// and ellipses settling on a floor, its pairs evaluated by both from one state.
    #[cfg(target_arch = "x86_64")]
    #[test]
    fn the_avx_copy_of_the_chunk_loop_gives_the_same_bits() {
        if !std::arch::is_x86_feature_detected!("avx") {
            return;
        }
        let list: Vec<ParticleSpec> = (0..60)
            .map(|k| {
                let x = Vector::new(0.021 * (k % 10) as Real, 0.011 + 0.02 * (k / 10) as Real);
                if k % 3 == 0 {
                    ParticleSpec::ellipse(x, 0.0115, 0.008, 0.1 * k as Real)
                } else {
                    ParticleSpec::disk(x, 0.0105)
                }
            })
            .collect();
        let floor = WallSpec {
            point: Vector::zeros(),
            normal: Vector::new(0.0, 1.0),
            material: 0,
        };
        let material = Material::from_row([2000.0, 3.0e4, 1.0e4, 5.0, 5.0, 0.5]);
        let spec = SceneSpec::new(list, vec![floor], material, 1e-4);
        let mut world = World::new(&spec, Some(1)).unwrap();
        world.advance(300).unwrap();
        let touching = world.pairs.iter().filter(|s| s.touching).count();
        assert!(touching > 30, "{touching} of {}", world.pairs.len());
        let run = |w: &World, avx: bool| {
            let (mut slots, mut chords) = (w.pairs.clone(), w.chords.clone());
            let ChordsMut::Kept(chords) = chords.arrays_mut() else {
                panic!("a scene with ellipses keeps its chords")
            };
            let mut springs = vec![(); slots.len()];
            let mut out = vec![PairForce::default(); slots.len()];
            let cx = w.pair_context();
            let arrays = (
                &mut slots[..],
                chords,
                &mut springs[..],
                &mut out[..],
                &mut [][..],
            );
            let model = (Linear, NoRolling);
            let found = if avx {
                // SAFETY: the CPU supports AVX (tested above).
                unsafe { evaluate_chunk_avx::<false, _, _, _>(0, arrays, &cx, model) }
            } else {
                evaluate_chunk_body::<false, _, _, _>(0, arrays, &cx, model)
            };
            format!("{found:?} {slots:?} {out:?}")
        };
        assert_eq!(run(&world, true), run(&world, false));
    }
}
