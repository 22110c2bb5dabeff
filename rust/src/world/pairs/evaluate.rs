//! Evaluating the pairs: each pair's contact by its kernel, then the law's response,
//! and the serial step's sums onto the grains.

use super::dashpot::DashpotInput;
use super::laws::PairLaws;
use super::rolling::{Rolling, RollingInput};
use super::{ChordHistory, Grain, History, PairSlot};
use crate::contact::{
    pair_contact, AnyContact, Contact, ContactMethod, DiskLevers, Proximity, Response, Side, Warm,
};
use crate::law::LinearDashpot;
use crate::math::{cross, perp, Real, Vector};
use crate::shape::{Ellipse, Wall};
use crate::world::energy::PairEnergy;
use crate::world::particles::Particles;
use crate::world::walls::WallDrive;

/// What evaluating a pair gives the grains: the force on `j` (`-force` on `i`) and the
/// torques about `i`'s and `j`'s centers (`[1]` is 0 for a wall), all zero unless the
/// pair touches. The parallel pair loop leaves one per pair for the kick to gather.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PairForce {
    /// Force on `j` [N].
    pub force: Vector,
    /// Torques on `i` and `j` [N m].
    pub torque: [Real; 2],
}

/// What evaluating a pair needs to read.
#[derive(Debug, Clone, Copy)]
pub struct PairContext<'a> {
    /// The grains: positions at the end of the step, `velocity`/`omega` at the half
    /// step, `acceleration`/`angular_acceleration` at the start of the step.
    pub particles: &'a Particles,
    /// The same grains packed for the pair loop (`Grain::pack`).
    pub grains: &'a [Grain],
    /// The walls.
    pub walls: &'a [Wall],
    /// Material row of each wall.
    pub wall_material: &'a [u32],
    /// Pair laws, `laws[m_i * materials + m_j]`.
    pub laws: &'a [LinearDashpot],
    /// The number of materials.
    pub materials: usize,
    /// How ellipse pairs are solved.
    pub method: ContactMethod,
    /// Time step [s].
    pub dt: Real,
    /// Whether the tangential springs take the increment of the step just made (false
    /// only for the force evaluation at the start of a simulation).
    pub advance: bool,
    /// The walls' motion, `None` if every wall is fixed (`world::walls`).
    pub drives: Option<&'a [WallDrive]>,
}

/// Hands the contact of pair `(i, j)` where the grains are now to `response`, by the
/// kernel for its kinds ([`pair_contact`]). The grains are read as packed, an ellipse
/// and a disk's circle in place from `Particles::ellipse` (kept only in a scene with an
/// ellipse, the only case a kernel reads it): `ellipses` is whether the scene has an
/// ellipse (`Particles::any_ellipse`); without, no grain's kind is tested: each is a
/// disk.
#[inline(always)]
fn contact<R: Response>(
    ellipses: bool,
    (i, j): (usize, usize),
    p: &Particles,
    grains: &[Grain],
    walls: &[Wall],
    method: ContactMethod,
    response: R,
) -> R::Out {
    let (n, e) = (p.len(), &p.ellipse);
    let gi = &grains[i];
    // Each call of the dispatcher is compiled with the kinds of both sides known (a
    // side whose kind is known only at run time is built in memory and matched there),
    // a disk's circle given only where a kernel reads it.
    let found = if j < n {
        let gj = &grains[j];
        if !ellipses || (gi.disk && gj.disk) {
            // Two disks: no `ellipse` entry is read, none is looked up.
            pair_contact(disk(gi, None), disk(gj, None), method, response)
        } else {
            // Every grain has an entry where the scene has an ellipse.
            let (ei, ej) = (Some(&e[i]), Some(&e[j]));
            grains_contact(ellipses, (gi, ei), (gj, ej), method, response)
        }
    } else {
        let wall = Side::Wall(&walls[j - n]);
        if !ellipses || gi.disk {
            pair_contact(disk(gi, None), wall, method, response)
        } else {
            pair_contact(Side::Ellipse(&e[i]), wall, method, response)
        }
    };
    found.expect("a grain first")
}

/// The contact of two grains, each packed with its entry in `Particles::ellipse` (none
/// in a scene without ellipses), by the kernel for their kinds (see [`contact`]; two
/// disks without `ellipses`).
#[inline(always)]
fn grains_contact<R: Response>(
    ellipses: bool,
    (gi, ei): (&Grain, Option<&Ellipse>),
    (gj, ej): (&Grain, Option<&Ellipse>),
    method: ContactMethod,
    response: R,
) -> Option<R::Out> {
    if !ellipses {
        return pair_contact(disk(gi, None), disk(gj, None), method, response);
    }
    match (gi.disk, gj.disk) {
        (true, true) => pair_contact(disk(gi, None), disk(gj, None), method, response),
        (true, false) => {
            let (ei, ej) = (entry(ei), entry(ej));
            pair_contact(disk(gi, Some(ei)), Side::Ellipse(ej), method, response)
        }
        (false, true) => {
            let (ei, ej) = (entry(ei), entry(ej));
            pair_contact(Side::Ellipse(ei), disk(gj, Some(ej)), method, response)
        }
        (false, false) => {
            let (ei, ej) = (entry(ei), entry(ej));
            pair_contact(Side::Ellipse(ei), Side::Ellipse(ej), method, response)
        }
    }
}

/// A grain's entry in `Particles::ellipse`, which a pair with an ellipse always has.
#[inline(always)]
fn entry(e: Option<&Ellipse>) -> &Ellipse {
    e.expect("an ellipse entry: the scene has an ellipse")
}

/// The second grain of a pair across the seam of a periodic box (`PairSlot::image`
/// not 0), packed and as an ellipse entry (if the scene keeps them), at its image near
/// the first.
#[inline(always)]
fn image(slot: &PairSlot, p: &Particles, grains: &[Grain]) -> (Grain, Option<Ellipse>) {
    let j = slot.j as usize;
    let shift = slot.image as Real * p.period;
    let (mut g, mut e) = (grains[j], p.ellipse.get(j).copied());
    g.position.x += shift;
    if let Some(e) = &mut e {
        e.center.x += shift;
    }
    (g, e)
}

/// Disk grain `g` as a side of a pair, with `circle`, its entry in `Particles::ellipse`,
/// if a kernel reads it.
#[inline(always)]
fn disk<'a>(g: &Grain, circle: Option<&'a Ellipse>) -> Side<'a> {
    Side::Disk(g.disk(), circle)
}

/// The warm start of an ellipse pair that touched at the last evaluation: its chord
/// (chord method) or its normal (Perram–Wertheim).
#[inline(always)]
fn warm<'a>(slot: &PairSlot, history: Option<&'a ChordHistory>) -> Option<Warm<'a>> {
    slot.touching.then(|| Warm {
        chord: &stored(history).chord,
        normal: slot.normal,
    })
}

/// A pair's chord history, which a pair with an ellipse always has (`Chords`).
#[inline(always)]
fn stored<T>(history: Option<T>) -> T {
    history.expect("a chord history: the scene has an ellipse")
}

/// The contact of a pair with an ellipse, its chord-method history kept in `history`.
#[inline(always)]
fn keep(history: Option<&mut ChordHistory>, proximity: Proximity<AnyContact>) -> Proximity {
    let history = stored(history);
    proximity.map(|c| {
        if let Some(chord) = c.chord {
            history.chord = chord;
        }
        history.four_crossings = c.crossings == 4;
        c.contact
    })
}

/// The response of [`geometry`]: the contact, an ellipse pair's history kept.
struct Geometry<'a>(&'a PairSlot, Option<&'a mut ChordHistory>);

impl Response for Geometry<'_> {
    type Out = Proximity;

    #[inline(always)]
    fn warm(&self) -> Option<Warm<'_>> {
        warm(self.0, self.1.as_deref())
    }

    #[inline(always)]
    fn disks(self, proximity: Proximity, _: DiskLevers) -> Proximity {
        proximity
    }

    #[inline(always)]
    fn disk_wall(self, proximity: Proximity) -> Proximity {
        proximity
    }

    #[inline(always)]
    fn ellipse(self, proximity: Proximity<AnyContact>) -> Proximity {
        keep(self.1, proximity)
    }
}

/// The geometry of a pair where the grains are now (see [`contact`]); an ellipse pair
/// keeps the chord method's result in `history` (`None` where the scene keeps no
/// chords, `Chords`).
#[inline(always)]
pub fn geometry(
    slot: &PairSlot,
    history: Option<&mut ChordHistory>,
    p: &Particles,
    grains: &[Grain],
    walls: &[Wall],
    method: ContactMethod,
) -> Proximity {
    let pair = (slot.i as usize, slot.j as usize);
    if slot.image != 0 {
        let (gj, ej) = image(slot, p, grains);
        let gi = (&grains[pair.0], p.ellipse.get(pair.0));
        let (ellipses, response) = (p.any_ellipse, Geometry(slot, history));
        let found = grains_contact(ellipses, gi, (&gj, ej.as_ref()), method, response);
        return found.expect("a grain first");
    }
    contact(
        p.any_ellipse,
        pair,
        p,
        grains,
        walls,
        method,
        Geometry(slot, history),
    )
}

/// Evaluates the pair at the end of a step: contact geometry at the new positions,
/// then the law (`law/`), leaving the force in the slot. Returns whether one shape was
/// found wholly inside the other (the pair is then released), and the force and
/// torques on the grains.
///
/// Velocities (NOTE: this staging keeps the whole update second order in `dt`):
/// - the dashpots use the relative velocity at the contact point with the end-of-step
///   velocities predicted as `v(t) + dt a(t)` (the final velocities depend on the
///   forces being computed; the prediction's `O(dt^2)` error keeps velocity Verlet
///   second order with velocity-dependent forces);
/// - the tangential spring takes the relative displacement of the contact point over
///   the step by the midpoint rule: the half-step velocities (exact secants of the
///   drift), lever arms from the half-step centers to the half-step contact point
///   (mean of last step's and this step's points), projected on the half-step tangent.
///   Evaluating the lever arm at the end of the step instead would add a first-order
///   error `~ omega * (dr/dt) * dt` per unit time that does not average out in rocking
///   (both factors change sign together), so a rocking ellipse would ratchet downslope
///   without sliding.
///
/// The dispatcher hands each kind of pair to its own call of [`respond`]
/// ([`Evaluation`]), so that each is compiled with its side and its geometry known (a
/// disk pair then tests nothing past the two disk flags). `history` is the pair's chord
/// history ([`History`]): with [`super::NoChord`], a scene of disks, the dispatcher is
/// compiled for disks alone and tests no flag. `rolling` adds the rolling
/// resistance's torques with the pair's rolling `spring` (`NoRolling`: none); `laws`
/// gives the pair's law at its contact (`Linear`: `cx.laws`).
///
/// With `E` the pair's share of the step's energy goes to `energy` (`world::energy`):
/// the evaluation is compiled with and without it, and without it `energy` is not
/// touched and the step does no extra work.
#[inline(always)]
pub fn evaluate<const E: bool, H: History, L: PairLaws, R: Rolling>(
    slot: &mut PairSlot,
    history: &mut H,
    spring: &mut R::Spring,
    energy: &mut PairEnergy,
    cx: &PairContext,
    (laws, rolling): (L, R),
) -> (bool, PairForce) {
    if slot.image != 0 {
        return evaluate_image::<E, H, L, R>(slot, history, spring, energy, cx, (laws, rolling));
    }
    let (i, j, n) = (slot.i as usize, slot.j as usize, cx.particles.len());
    let response = Evaluation::<E, H, L, R> {
        slot,
        history,
        energy,
        spring,
        rolling,
        laws,
        gi: &cx.grains[i],
        gj: (j < n).then(|| &cx.grains[j]),
        wall: j.wrapping_sub(n),
        cx,
    };
    contact(
        H::ELLIPSES,
        (i, j),
        cx.particles,
        cx.grains,
        cx.walls,
        cx.method,
        response,
    )
}

/// [`evaluate`] of a pair across the seam of a periodic box, its second grain at its
/// image near the first: the contact point, lever arms and history all near `i`.
#[inline(never)]
fn evaluate_image<const E: bool, H: History, L: PairLaws, R: Rolling>(
    slot: &mut PairSlot,
    history: &mut H,
    spring: &mut R::Spring,
    energy: &mut PairEnergy,
    cx: &PairContext,
    (laws, rolling): (L, R),
) -> (bool, PairForce) {
    let i = slot.i as usize;
    let (gj, ej) = image(slot, cx.particles, cx.grains);
    let gi = &cx.grains[i];
    let ei = cx.particles.ellipse.get(i);
    let response = Evaluation::<E, H, L, R> {
        slot,
        history,
        energy,
        spring,
        rolling,
        laws,
        gi,
        gj: Some(&gj),
        wall: usize::MAX,
        cx,
    };
    let gj = (&gj, ej.as_ref());
    let found = grains_contact(H::ELLIPSES, (gi, ei), gj, cx.method, response);
    found.expect("a grain first")
}

/// The response of [`evaluate`]: the law's ([`respond`]), written out for each kind of
/// pair and side.
struct Evaluation<'a, 'c, const E: bool, H: History, L: PairLaws, R: Rolling> {
    slot: &'a mut PairSlot,
    /// The pair's chord history (none stored in a scene without ellipses).
    history: &'a mut H,
    /// The pair's energy accounting (read and written only with `E`).
    energy: &'a mut PairEnergy,
    spring: &'a mut R::Spring,
    rolling: R,
    laws: L,
    /// The first grain.
    gi: &'a Grain,
    /// The second grain, `None` for a wall.
    gj: Option<&'a Grain>,
    /// The wall, if `gj` is `None`.
    wall: usize,
    cx: &'a PairContext<'c>,
}

impl<const E: bool, H: History, L: PairLaws, R: Rolling> Evaluation<'_, '_, E, H, L, R> {
    /// The second side's material.
    #[inline(always)]
    fn m_j(&self) -> u32 {
        match self.gj {
            Some(gj) => gj.material,
            None => self.cx.wall_material[self.wall],
        }
    }

    /// The wall's velocity, if the pair is with a wall and the walls move.
    #[inline(always)]
    fn wall_velocity(&self) -> Option<Vector> {
        match (self.gj, self.cx.drives) {
            (None, Some(d)) => Some(d[self.wall].velocity),
            _ => None,
        }
    }

    /// The law's response ([`respond`]) to `proximity`, with a disk pair's `disk` levers
    /// and a moving `wall`'s velocity.
    #[inline(always)]
    fn respond(
        self,
        proximity: Proximity,
        disk: Option<DiskLevers>,
        wall: Option<Vector>,
    ) -> (bool, PairForce) {
        let m_j = self.m_j();
        let roll = (self.spring, self.rolling, self.laws);
        respond::<E, L, R>(
            self.slot,
            self.energy,
            proximity,
            disk,
            self.gi,
            self.gj,
            m_j,
            wall,
            self.cx,
            roll,
        )
    }
}

impl<const E: bool, H: History, L: PairLaws, R: Rolling> Response
    for Evaluation<'_, '_, E, H, L, R>
{
    type Out = (bool, PairForce);

    #[inline(always)]
    fn warm(&self) -> Option<Warm<'_>> {
        warm(self.slot, self.history.stored())
    }

    #[inline(always)]
    fn disks(self, proximity: Proximity, levers: DiskLevers) -> Self::Out {
        self.respond(proximity, Some(levers), None)
    }

    #[inline(always)]
    fn disk_wall(self, proximity: Proximity) -> Self::Out {
        let wall = self.wall_velocity();
        self.respond(proximity, None, wall)
    }

    #[inline(always)]
    fn ellipse(self, proximity: Proximity<AnyContact>) -> Self::Out {
        let wall = self.wall_velocity();
        let proximity = keep(self.history.stored_mut(), proximity);
        self.respond(proximity, None, wall)
    }
}

/// Evaluates every pair in order (`evaluate`) and sums the forces and torques onto
/// the grains, each pair's added as soon as it is computed: the serial step's one pass
/// over the pairs, the same terms in the same order as [`Incidence::sums`] gathers them.
/// Returns the first pair found contained, if any. `chords` are the pairs' chord
/// histories (one per pair: `Chords::arrays_mut`), `springs` their rolling
/// springs for `rolling` (see [`evaluate`]). With `E`, each pair's energy accounting is
/// in `energy` (one per pair; unread without `E`).
///
/// On x86-64 CPUs with AVX the loop runs a copy of itself compiled for AVX: its
/// three-operand instructions drop most of the register copies of the SSE2 baseline,
/// and since AVX has no fused multiply-add every operation is the same IEEE operation,
/// so both copies give the same bits (as the chord kernel's, `contact::ellipse_ellipse`).
/// In a plain disk scene the AVX copy takes its disk pairs four at a time
/// (`pairs::lanes`), to the same bits.
#[allow(clippy::too_many_arguments)] // reason: the pair arrays and the grains' sums, one call site
pub fn evaluate_all<const E: bool, H: History, L: PairLaws, R: Rolling>(
    slots: &mut [PairSlot],
    chords: &mut [H],
    springs: &mut [R::Spring],
    energy: &mut [PairEnergy],
    cx: &PairContext,
    model: (L, R),
    force: &mut [Vector],
    torque: &mut [Real],
) -> Option<usize> {
    let pairs = (slots, chords, springs, energy);
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx") {
        // SAFETY: the CPU supports AVX (detected just above).
        return unsafe { evaluate_all_avx::<E, H, L, R>(pairs, cx, model, force, torque) };
    }
    evaluate_all_body::<E, H, L, R>(pairs, cx, model, force, torque)
}

/// The arrays of the pairs [`evaluate_all`] reads and writes: the slots, their chords,
/// rolling springs and energy accounting.
type PairArrays<'a, H, S> = (
    &'a mut [PairSlot],
    &'a mut [H],
    &'a mut [S],
    &'a mut [PairEnergy],
);

/// [`evaluate_all_body`] compiled for AVX (see [`evaluate_all`]).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
fn evaluate_all_avx<const E: bool, H: History, L: PairLaws, R: Rolling>(
    pairs: PairArrays<H, R::Spring>,
    cx: &PairContext,
    model: (L, R),
    force: &mut [Vector],
    torque: &mut [Real],
) -> Option<usize> {
    if super::lanes::plain::<E, H, L, R>(cx) {
        let (slots, chords, springs, _) = pairs;
        let (force, torque) = zeroed(cx, force, torque);
        let sum = |_, slot: &PairSlot, f| add_to_grains(force, torque, slot, f);
        return super::lanes::blocks::<E, H, L, R>(0, (slots, chords, springs), cx, model, sum);
    }
    evaluate_all_body::<E, H, L, R>(pairs, cx, model, force, torque)
}

/// The body of [`evaluate_all`].
#[inline(always)]
fn evaluate_all_body<const E: bool, H: History, L: PairLaws, R: Rolling>(
    (slots, chords, springs, energy): PairArrays<H, R::Spring>,
    cx: &PairContext,
    model: (L, R),
    force: &mut [Vector],
    torque: &mut [Real],
) -> Option<usize> {
    let (force, torque) = zeroed(cx, force, torque);
    let mut first = None;
    let pairs = slots.iter_mut().zip(chords).zip(springs);
    for (q, ((slot, history), spring)) in pairs.enumerate() {
        let mut unused = PairEnergy::default();
        let energy = if E { &mut energy[q] } else { &mut unused };
        let (inside, f) = evaluate::<E, H, L, R>(slot, history, spring, energy, cx, model);
        if inside {
            contained(&mut first, q);
        }
        add_to_grains(force, torque, slot, f);
    }
    first
}

/// The grains' sums of force and torque, zeroed and cut to the grains, so that one test
/// of an index against their length covers both.
#[inline(always)]
fn zeroed<'a>(
    cx: &PairContext,
    force: &'a mut [Vector],
    torque: &'a mut [Real],
) -> (&'a mut [Vector], &'a mut [Real]) {
    let n = cx.particles.len();
    let (force, torque) = (&mut force[..n], &mut torque[..n]);
    force.fill(Vector::zeros());
    torque.fill(0.0);
    (force, torque)
}

/// Adds the force and torques `f` of the pair in `slot`, if it touches, to the grains'
/// sums (cut to the grains, [`zeroed`]).
#[inline(always)]
fn add_to_grains(force: &mut [Vector], torque: &mut [Real], slot: &PairSlot, f: PairForce) {
    if slot.touching {
        let (i, j) = (slot.i as usize, slot.j as usize);
        force[i] -= f.force;
        torque[i] += f.torque[0];
        if j < force.len() {
            force[j] += f.force;
            torque[j] += f.torque[1];
        }
    }
}

/// The increments of a pair's overlap and of its relative tangential displacement
/// over the step, `[d(delta), du_t]`, from the grains' half-step velocities at the
/// contact point `x` with normal `n` (the energy accounting's, at a contact's first and
/// last step; `world::energy`).
#[inline(always)]
fn kinematic(gi: &Grain, gj: Option<&Grain>, x: Vector, n: Vector, dt: Real) -> [Real; 2] {
    let half = 0.5 * dt;
    // `midstep_along(x, s)` is the velocity along `perp(s)`: `-perp(n)` gives `n`.
    let along = |s: Vector| match gj {
        Some(gj) => gj.midstep_along(x, s, half) - gi.midstep_along(x, s, half),
        None => -gi.midstep_along(x, s, half),
    };
    [-dt * along(-perp(n)), dt * along(n)]
}

/// Records pair `q` as found contained unless an earlier one was (out of the pair
/// loops' way: it happens at most once, in a step that then fails).
#[cold]
#[inline(never)]
pub fn contained(first: &mut Option<usize>, q: usize) {
    first.get_or_insert(q);
}

/// The law's response to the pair's `proximity` (see [`evaluate`]): `gj` is the second
/// grain, `None` for a wall, and `m_j` the second side's material; `disk` holds the
/// lever arms and the center line of a disk pair (`disk_disk_levers`); `wall` is a
/// moving wall's velocity (`None` for a fixed wall, which then costs nothing); `roll`
/// the pair's rolling spring and resistance and the law. With `E` the pair's share of
/// the step's energy goes to `energy`.
#[inline(always)]
#[allow(clippy::too_many_arguments)] // reason: one call per kind of pair, all inlined
fn respond<const E: bool, L: PairLaws, R: Rolling>(
    slot: &mut PairSlot,
    energy: &mut PairEnergy,
    proximity: Proximity,
    disk: Option<DiskLevers>,
    gi: &Grain,
    gj: Option<&Grain>,
    m_j: u32,
    wall: Option<Vector>,
    cx: &PairContext,
    (spring, rolling, laws): (&mut R::Spring, R, L),
) -> (bool, PairForce) {
    let c: Contact = match proximity {
        Proximity::Touching(c) => c,
        // A slot that did not touch is released already: no stores (a quarter of the
        // candidates of a settled pile; the slots are streamed every step).
        Proximity::Separated => {
            if slot.touching {
                if E {
                    let law = &cx.laws[gi.material as usize * cx.materials + m_j as usize];
                    let motion = kinematic(gi, gj, slot.point, slot.normal, cx.dt);
                    let springs = (slot.tangential_spring, slot.sliding);
                    let rolled = energy.rolling;
                    energy.released(law, springs, motion, L::HERTZ);
                    if R::ACTIVE {
                        let spin = gi.omega - gj.map_or(0.0, |g| g.omega);
                        energy.unrolled(rolled, R::torque_of(spring), cx.dt * spin);
                    }
                }
                slot.release();
            } else if E {
                *energy = PairEnergy::default();
            }
            return (false, PairForce::default());
        }
        Proximity::Contained => {
            slot.release();
            if E {
                *energy = PairEnergy::default();
            }
            return (true, PairForce::default());
        }
    };
    let first = (slot.i as usize, gi);
    let law = laws.at(first, gj.map(|g| (slot.j as usize, g)), m_j, &c, cx);
    let (dt, half) = (cx.dt, 0.5 * cx.dt);

    let t = perp(c.normal);
    let levers = disk.map(|d| d.levers);
    // The relative velocity at the contact point, along the normal and the tangent.
    let (rate_n, rate_t) = match (gj, levers) {
        // Two disks: their rotations move the point along the tangent only.
        (Some(gj), Some([l_i, l_j])) => {
            let v = gj.predicted - gi.predicted;
            let spin = l_j * gj.predicted_omega - l_i * gi.predicted_omega;
            (v.dot(&c.normal), v.dot(&t) + spin)
        }
        _ => {
            let v = match (gj, wall) {
                (Some(gj), _) => gj.predicted_at(c.point) - gi.predicted_at(c.point),
                (None, Some(w)) => w - gi.predicted_at(c.point),
                (None, None) => -gi.predicted_at(c.point),
            };
            (v.dot(&c.normal), v.dot(&t))
        }
    };
    let slip = if cx.advance && slot.touching {
        let x = 0.5 * (slot.point + c.point);
        // The half-step tangent is `perp(sum) / |sum|`: one division, of the rate. For
        // two disks `sum` is scaled by `dist` (the normal is `d / dist`), so that it
        // does not wait on the normal's division.
        // Its square norm, for unit normals, is `2 dist^2 + 2 dist (n_old . d)`, which
        // waits on the square root `dist` only.
        let (sum, norm2) = match disk {
            Some(disk) => {
                let (dist, d) = (disk.dist, disk.d);
                let along = slot.normal.dot(&d);
                (
                    slot.normal * dist + d,
                    2.0 * (d.norm_squared() + dist * along),
                )
            }
            None => {
                let sum = slot.normal + c.normal;
                (sum, sum.norm_squared())
            }
        };
        let rate = match (gj, wall) {
            (Some(gj), _) => gj.midstep_along(x, sum, half) - gi.midstep_along(x, sum, half),
            // A wall's points all move at its velocity (`Grain::midstep_along`).
            (None, Some(w)) => cross(sum, w) - gi.midstep_along(x, sum, half),
            (None, None) => -gi.midstep_along(x, sum, half),
        };
        dt * rate / norm2.sqrt()
    } else {
        0.0
    };
    if !slot.touching {
        slot.tangential_spring = 0.0;
    }
    let before = slot.tangential_spring;
    let dashpot = DashpotInput {
        law: &law,
        contact: &c,
        tangent: t,
        gi: first,
        gj: gj.map(|g| (slot.j as usize, g)),
        previous: slot.touching.then_some(slot.force),
        spring: before - law.kt * slip,
        dt,
    };
    let (rate_n, rate_t) = laws.dashpot_rates((rate_n, rate_t), &dashpot);
    let f = law.force(
        c.overlap,
        -rate_n,
        slip,
        rate_t,
        dt,
        &mut slot.tangential_spring,
    );
    if E {
        let forces = ([c.overlap, f.normal, f.tangential], f.sliding);
        let entry = (!slot.touching).then(|| kinematic(gi, gj, c.point, c.normal, dt));
        let hertz = laws.normal_energy(&law, c.overlap);
        let springs = [before, slot.tangential_spring];
        energy.contact(&law, forces, springs, slip, entry, hertz);
    }
    let force = c.normal * f.normal + t * f.tangential;
    let mut torque = match (gj, levers) {
        // Two disks: the point is on the center line, `point - c = l normal`, so
        // `cross(point - c, force) = l f_t` (`cross(normal, t) = 1`).
        (Some(_), Some([l_i, l_j])) => [-l_i * f.tangential, l_j * f.tangential],
        (Some(gj), _) => [
            -cross(c.point - gi.position, force),
            cross(c.point - gj.position, force),
        ],
        (None, _) => [-cross(c.point - gi.position, force), 0.0],
    };
    let input = RollingInput {
        i: slot.i as usize,
        j: gj.map(|_| slot.j as usize),
        gi,
        gj,
        materials: (gi.material, m_j),
        normal: c.normal,
        point: c.point,
        normal_force: f.normal,
        kn: law.kn,
        advance: cx.advance,
        touching: slot.touching,
        dt,
        particles: cx.particles,
    };
    let rolled = rolling.apply(spring, &input, &mut torque);
    if E && R::ACTIVE {
        energy.rolled(&rolled);
    }
    slot.force = force;
    slot.normal = c.normal;
    slot.point = c.point;
    slot.touching = true;
    slot.sliding = f.sliding;
    (false, PairForce { force, torque })
}
