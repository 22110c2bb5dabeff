//! Opt-in energy accounting (`SceneSpec::energy`; docs/design.md section 9): the work of
//! the base's pseudo-force and the energy each contact's dashpots and slider dissipate,
//! accumulated step by step from the quantities the step itself uses.
//!
//! Over a velocity Verlet step every force's work is taken by the trapezoidal rule on
//! the step's displacement increment, the rule under which the kick's update of the
//! kinetic energy closes (`dK = dt/2 (F(t) + F(t + dt)) . v(t + dt/2)` plus the
//! telescoping `m dt^2 / 8 d|a|^2`, docs/design.md section 9):
//!
//! - the base: `-dt/2 (ub''(t) + ub''(t + dt)) . sum m v(t + dt/2)`, the work of the
//!   pseudo-force `-m ub''` in the base frame;
//! - a contact's normal force `F_n` over the overlap's increment `d(delta)`: its spring
//!   `kn delta` gives exactly the change of `kn delta^2 / 2`, the rest
//!   `(mean(F_n) - kn mean(delta)) d(delta)` is the normal dashpot's (no-tension clamp
//!   included);
//! - the tangential force `F_t` over the step's relative displacement `du_t` (the
//!   midpoint increment the spring takes, `law::LinearDashpot::force`), split as the law
//!   splits it: the element's elastic displacement `du_e = -ds / kt` (`s` the spring)
//!   takes `mean(s) du_e`, exactly the change of `s^2 / (2 kt)`, and
//!   `(mean(F_t) - mean(s)) du_e` in its dashpot; the slider takes `mean(F_t) (du_t -
//!   du_e)`, the friction. Without a tangential spring (`kt = 0`) the whole tangential
//!   work is the dashpot's.
//!
//! A pair that opens within a step closes its overlap to 0 (its normal force falls to
//! 0) and its spring's energy, dropped with the history, counts as friction.
//!
//! Under the Hertz–Mindlin law (`law::HertzMindlin`, docs/laws.md) the normal spring's
//! energy is `U = 8/15 E* sqrt(R*) delta^(5/2)`, the integral of Hertz's force, which is
//! `2/5 kn delta^2` with the law's secant `kn`: the spring is booked `U(t + dt) - U(t)`
//! (the state at each evaluation, kept in `PairEnergy::hertz`), the rest of the normal
//! work the dashpot's. Tangentially the split is the linear law's with Mindlin's `kt`
//! at the step's overlap, and the records hold `s^2 / (2 kt)` at the current `kt`.
//! Mindlin's `kt` changes with the overlap while the spring is not rescaled, so that
//! stored energy is not a state function: its change by `s^2/2 d(1/kt)` at fixed `s` is
//! nobody's work and stays in the balance's residual (docs/laws.md measures it).
//!
//! Each pair writes its step's share in its own entry, and the shares are summed in
//! pair order after the pair loop: the totals are the same bits on any number of
//! threads.

use super::fluid::Liquid;
use super::pairs::{PairSlot, RollingStep};
use super::particles::Particles;
use crate::law::LinearDashpot;
use crate::math::{Real, Vector};

/// One pair's energy state and its share of the step.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PairEnergy {
    /// At the last evaluation: the overlap [m], the normal force [N], the tangential
    /// force on `j` along `perp(normal)` [N]; zeros if the pair did not touch.
    pub last: [Real; 3],
    /// Under the Hertz–Mindlin law, at the last evaluation: the normal spring's energy
    /// `U` [J per m of thickness] and the tangential stiffness `kt` [N/m] (zeros for the
    /// linear law, whose table gives both; and if the pair did not touch).
    pub hertz: [Real; 2],
    /// With rolling resistance, at the last evaluation: the rolling torque on `i` [N m]
    /// (spring and dashpot) and the rolling stiffness `kr` [N m/rad] (zeros without).
    pub rolling: [Real; 2],
    /// Dissipated over the step [J per m of thickness]: normal dashpot, tangential
    /// dashpot, friction.
    pub step: [Real; 3],
}

impl PairEnergy {
    /// A pair that touches at the end of the step: `overlap`, the law's `normal` and
    /// `tangential` forces, whether it slid, and its spring `spring` after the step
    /// (`before` before it, 0 for a new contact), `slip` the step's relative tangential
    /// displacement. For a pair that did not touch at the start, `entry` holds the
    /// step's whole overlap and tangential increments `[d(delta), du_t]` from the
    /// grains' half-step motion (`kinematic`). `hertz` is the normal spring's energy at
    /// `overlap` under the Hertz–Mindlin law (`None`: the linear law).
    #[inline(always)]
    pub fn contact(
        &mut self,
        law: &LinearDashpot,
        ([overlap, normal, tangential], sliding): ([Real; 3], bool),
        [before, spring]: [Real; 2],
        slip: Real,
        entry: Option<[Real; 2]>,
        hertz: Option<Real>,
    ) {
        let [d0, n0, t0] = self.last;
        // The overlap's increment: through 0 from the gap at a contact's first step.
        let (increment, jump) = match entry {
            Some([increment, motion]) => (increment, motion - slip),
            None => (overlap - d0, 0.0),
        };
        let normal_dashpot = match hertz {
            None => {
                let spring_n = 0.5 * law.kn * (d0 + overlap);
                (0.5 * (n0 + normal) - spring_n) * increment
            }
            Some(energy) => {
                let stored = std::mem::replace(&mut self.hertz, [energy, law.kt]);
                0.5 * (n0 + normal) * increment - (energy - stored[0])
            }
        };
        let t_mean = 0.5 * (t0 + tangential);
        let (mut tangential_dashpot, mut friction) = if law.kt > 0.0 {
            let elastic = (before - spring) / law.kt;
            let s_mean = 0.5 * (before + spring);
            (-(t_mean - s_mean) * elastic, -t_mean * (slip - elastic))
        } else {
            (-t_mean * slip, 0.0)
        };
        // At a contact's first step the law takes no tangential increment, but its
        // force (the dashpot's, or the cap) acts over the grains' motion.
        if sliding {
            friction -= t_mean * jump;
        } else {
            tangential_dashpot -= t_mean * jump;
        }
        self.step = [normal_dashpot, tangential_dashpot, friction];
        self.last = [overlap, normal, tangential];
    }

    /// A pair that touched at the start of the step and not at its end, with `spring`
    /// its tangential spring at the start, whether it slid then, and `[d(delta), du_t]`
    /// the step's increments from the grains' half-step motion (`kinematic`) at the
    /// start's contact point and normal. Under the Hertz–Mindlin law (`hertz`) the
    /// springs' energy and stiffness are the last evaluation's (`PairEnergy::hertz`),
    /// not `law`'s.
    #[inline(always)]
    pub fn released(
        &mut self,
        law: &LinearDashpot,
        (spring, sliding): (Real, bool),
        [increment, motion]: [Real; 2],
        hertz: bool,
    ) {
        let [d0, n0, t0] = self.last;
        let (normal_dashpot, kt) = if hertz {
            // The normal spring gives back its energy `U` as the overlap closes.
            (0.5 * n0 * increment + self.hertz[0], self.hertz[1])
        } else {
            (0.5 * (n0 - law.kn * d0) * increment, law.kt)
        };
        // The spring's energy, dropped with the history, is the slider's; the
        // tangential force at the start acts over the grains' motion.
        let mut friction = if kt > 0.0 {
            0.5 * spring * spring / kt
        } else {
            0.0
        };
        let mut tangential_dashpot = 0.0;
        let work = -0.5 * t0 * motion;
        if sliding {
            friction += work;
        } else {
            tangential_dashpot += work;
        }
        *self = PairEnergy {
            last: [0.0; 3],
            hertz: [0.0; 2],
            rolling: [0.0; 2],
            step: [normal_dashpot, tangential_dashpot, friction],
        };
    }

    /// Adds the step's rolling torque (`pairs::RollingStep`) to the pair's touching step:
    /// the torque's work `mean(M) dtheta_r` split as the tangential force's, its spring
    /// taking `mean(M_k) dtheta_e` (`dtheta_e = -dM_k / kr`, exactly the change of
    /// `M_k^2 / (2 kr)`), the rest of the element's the tangential dashpot's column and
    /// the slider's `mean(M) (dtheta_r - dtheta_e)` the friction's.
    #[inline(always)]
    pub fn rolled(&mut self, r: &RollingStep) {
        let mean = 0.5 * (self.rolling[0] + r.torque);
        let [before, spring] = r.spring;
        if r.kr > 0.0 {
            let elastic = (before - spring) / r.kr;
            self.step[1] -= (mean - 0.5 * (before + spring)) * elastic;
            self.step[2] -= mean * (r.turn - elastic);
        } else {
            self.step[1] -= mean * r.turn;
        }
        self.rolling = [r.torque, r.kr];
    }

    /// Adds to a released pair's step its rolling spring's energy, dropped with the
    /// history (`last` the pair's `rolling` before the release, `spring` its spring
    /// torque), and the last torque's work over the step's relative rotation `turn`,
    /// both the friction's.
    #[inline(always)]
    pub fn unrolled(&mut self, [torque, kr]: [Real; 2], spring: Real, turn: Real) {
        let stored = if kr > 0.0 {
            0.5 * spring * spring / kr
        } else {
            0.0
        };
        self.step[2] += stored - 0.5 * torque * turn;
    }
}

/// The accumulated terms [J per m of thickness], from the start of the accounting.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EnergyTotals {
    /// Work of the base's pseudo-force `-m ub''` on the free grains (base frame).
    pub base_work: Real,
    /// Work of the moving walls on the free grains (base frame): the trapezoidal rule of
    /// each wall's contact forces over its displacement in the step.
    pub wall_work: Real,
    /// Dissipated by the normal dashpots.
    pub normal_dashpot: Real,
    /// Dissipated by the tangential dashpots.
    pub tangential_dashpot: Real,
    /// Dissipated by the Coulomb sliders.
    pub friction: Real,
    /// Under a liquid (`World::fluid`): the liquid's work on the free grains in the base
    /// frame ([`LiquidBook`]); 0 in a dry scene.
    pub fluid_work: Real,
    /// Under a liquid: dissipated by the drag, linear, form and rotational, hindered or
    /// not ([`LiquidBook`]); 0 in a dry scene.
    pub drag_dissipation: Real,
}

impl EnergyTotals {
    /// The five totals of every scene in the order of their fields (the continuation's
    /// layout; a liquid's two are [`EnergyTotals::liquid`]).
    pub fn to_array(self) -> [Real; 5] {
        [
            self.base_work,
            self.wall_work,
            self.normal_dashpot,
            self.tangential_dashpot,
            self.friction,
        ]
    }

    /// The totals of [`EnergyTotals::to_array`].
    pub fn from_array(
        [base_work, wall_work, normal_dashpot, tangential_dashpot, friction]: [Real; 5],
    ) -> Self {
        EnergyTotals {
            base_work,
            wall_work,
            normal_dashpot,
            tangential_dashpot,
            friction,
            ..EnergyTotals::default()
        }
    }

    /// The liquid's totals, `[fluid_work, drag_dissipation]` (the continuation's
    /// `energy_totals_liquid`).
    pub fn liquid(self) -> [Real; 2] {
        [self.fluid_work, self.drag_dissipation]
    }

    /// These totals with the liquid's of [`EnergyTotals::liquid`].
    pub fn with_liquid(self, [fluid_work, drag_dissipation]: [Real; 2]) -> Self {
        EnergyTotals {
            fluid_work,
            drag_dissipation,
            ..self
        }
    }

    /// Adds `[fluid work, drag dissipation]`.
    pub fn add_liquid(&mut self, [work, drag]: [Real; 2]) {
        self.fluid_work += work;
        self.drag_dissipation += drag;
    }
}

/// The liquid's part of the accounting (a scene with a `fluid`; docs/design.md section
/// 16): each half kick and each drift of the free grains booked as the step made it,
/// the kick's terms exactly over its flow ([`Liquid::kick_energy`]) and the drift's
/// change of the disturbance flow's kinetic energy as it is: the liquid's velocity
/// changes at the grains' half-step velocity (the added mass's reaction to the liquid's
/// acceleration), and an ellipse turns under it, which changes `(v - u_f) . M_a (v -
/// u_f) / 2` with no force doing work (the Munk moment that would is left out, section
/// 16). The world runs the kick that closes a step and the drift that opens the next as
/// two passes then (the same operations per grain), each booked after it from the
/// velocities and axes it started from ([`LiquidBook::save`]), grain by grain in index
/// order: the same sums on any threads and however the steps are grouped.
#[derive(Debug, Clone, Default)]
pub struct LiquidBook {
    /// Each grain's velocity and spin before the pass being booked.
    before: Vec<(Vector, Real)>,
    /// Each grain's body axis before it ([`Particles::axis`]).
    axes: Vec<Vector>,
}

impl LiquidBook {
    /// Storage for `n` grains, so that no step allocates (`n` = 0 in a dry scene).
    pub fn with_capacity(n: usize) -> Self {
        LiquidBook {
            before: Vec::with_capacity(n),
            axes: Vec::with_capacity(n),
        }
    }

    /// Keeps the grains' velocities and body axes before a pass.
    pub fn save(&mut self, p: &Particles) {
        self.before.clear();
        self.before
            .extend(p.velocity.iter().zip(&p.omega).map(|(&v, &w)| (v, w)));
        self.axes.clear();
        self.axes.extend((0..p.len()).map(|k| p.axis(k)));
    }

    /// The terms of the kick of `h` that closed a step in `liquid` (the liquid at the
    /// step's end; `previous` at its start), from the velocities saved before it: the
    /// kick's, and the change of the added mass's kinetic energy as the liquid's
    /// velocity changed over the step at the grains' half-step velocity.
    pub fn closing(&self, p: &Particles, liquid: &Liquid, previous: &Liquid, h: Real) -> [Real; 2] {
        self.kicks(p, liquid, h, true, |k, start, _, axis| {
            liquid.added_energy(k, start, axis) - previous.added_energy(k, start, axis)
        })
    }

    /// The terms of the kick of `h` that opened a step in `liquid` and of the drift
    /// after it, from the velocities and axes saved before them: the kick's, and the
    /// change of the added mass's kinetic energy as the drift turned the grains.
    pub fn opening(&self, p: &Particles, liquid: &Liquid, h: Real) -> [Real; 2] {
        self.kicks(p, liquid, h, false, |k, _, end, axis| {
            liquid.added_energy(k, end, p.axis(k)) - liquid.added_energy(k, end, axis)
        })
    }

    /// The free grains' kicks ([`Liquid::kick_energy`]) summed in index order, each with
    /// `change(k, start, end, axis)` of its velocities and saved axis added to the work.
    fn kicks(
        &self,
        p: &Particles,
        liquid: &Liquid,
        h: Real,
        closing: bool,
        change: impl Fn(usize, Vector, Vector, Vector) -> Real,
    ) -> [Real; 2] {
        let mut sum = [0.0; 2];
        for &k in &p.free {
            let k = k as usize;
            let (start, axis) = (self.before[k], self.axes[k]);
            let end = (p.velocity[k], p.omega[k]);
            let a = (p.acceleration[k], p.angular_acceleration[k]);
            let [work, drag] = liquid.kick_energy(k, start, end, a, h, axis, closing);
            sum[0] += work + change(k, start.0, end.0, axis);
            sum[1] += drag;
        }
        sum
    }
}

/// The accounting of a `World`: one [`PairEnergy`] per candidate pair (in the pairs'
/// order) and the totals.
#[derive(Debug, Clone, Default)]
pub struct Ledger {
    /// One entry per candidate pair, in the order of `World::pairs`.
    pub pairs: Vec<PairEnergy>,
    /// The keys of `pairs`, to carry the entries over a rebuild of the candidates.
    keys: Vec<(u32, u32)>,
    /// The totals so far.
    pub totals: EnergyTotals,
    /// Reused storage for [`Ledger::follow`].
    scratch: (Vec<PairEnergy>, Vec<(u32, u32)>),
    /// The liquid's part, used only in a scene with a `fluid`.
    pub liquid: LiquidBook,
}

impl Ledger {
    /// A ledger starting from `totals`, with the liquid's storage for `liquid_grains`
    /// grains (0 in a dry scene).
    pub fn new(totals: EnergyTotals, liquid_grains: usize) -> Self {
        Ledger {
            totals,
            liquid: LiquidBook::with_capacity(liquid_grains),
            ..Ledger::default()
        }
    }

    /// Follows a rebuild of the candidate pairs to `slots`, carrying each surviving
    /// pair's state (a merge of two sorted lists, as `pairs::merge`).
    pub fn follow(&mut self, slots: &[PairSlot]) {
        let (pairs, keys) = &mut self.scratch;
        pairs.clear();
        keys.clear();
        let mut old = 0;
        for s in slots {
            let key = s.key();
            while old < self.keys.len() && self.keys[old] < key {
                old += 1;
            }
            let carried = (old < self.keys.len() && self.keys[old] == key).then(|| PairEnergy {
                last: self.pairs[old].last,
                hertz: self.pairs[old].hertz,
                rolling: self.pairs[old].rolling,
                step: [0.0; 3],
            });
            pairs.push(carried.unwrap_or_default());
            keys.push(key);
        }
        std::mem::swap(pairs, &mut self.pairs);
        std::mem::swap(keys, &mut self.keys);
    }

    /// Adds the step just evaluated: the base's work with the grains' half-step
    /// velocities in `p` (the pairs evaluated, the kick not yet made) and the base
    /// accelerations `base` at the step's start and end, then every pair's share, in
    /// pair order.
    pub fn step(&mut self, p: &Particles, base: [Vector; 2], dt: Real) {
        let mut momentum = Vector::zeros();
        for &k in &p.free {
            momentum += p.velocity[k as usize] * p.mass[k as usize];
        }
        let t = &mut self.totals;
        t.base_work -= 0.5 * dt * (base[0] + base[1]).dot(&momentum);
        for e in &self.pairs {
            t.normal_dashpot += e.step[0];
            t.tangential_dashpot += e.step[1];
            t.friction += e.step[2];
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn law() -> LinearDashpot {
        LinearDashpot {
            kn: 100.0,
            kt: 50.0,
            cn: 2.0,
            ct: 1.0,
            mu: 0.5,
        }
    }

    /// A contact taken through a law's steps: what goes into the contact,
    /// `mean(F_n) d(delta) - mean(F_t) du_t`, is the change of its springs' energy plus
    /// what it dissipates, step by step, sticking and sliding.
    #[test]
    fn the_split_adds_up_to_the_work_on_the_contact() {
        let law = law();
        let (dt, mut spring) = (1e-3, 0.0);
        let mut e = PairEnergy::default();
        let (mut n0, mut t0, mut d0, mut slid) = (0.0, 0.0, 0.0, false);
        for k in 1..200 {
            let overlap = 0.01 + 0.002 * (0.05 * k as Real).sin();
            let rate = 0.1 * (0.05 * k as Real).cos();
            let (slip, slip_rate) = (3e-4, 0.3);
            let before = spring;
            let f = law.force(overlap, rate, slip, slip_rate, dt, &mut spring);
            slid |= f.sliding;
            let forces = ([overlap, f.normal, f.tangential], f.sliding);
            e.contact(&law, forces, [before, spring], slip, None, None);
            let work = 0.5 * (n0 + f.normal) * (overlap - d0) - 0.5 * (t0 + f.tangential) * slip;
            let stored = 0.5 * law.kn * (overlap * overlap - d0 * d0)
                + 0.5 * (spring * spring - before * before) / law.kt;
            let dissipated: Real = e.step.iter().sum();
            assert!((work - stored - dissipated).abs() < 1e-15, "{k}");
            (n0, t0, d0) = (f.normal, f.tangential, overlap);
        }
        assert!(slid);
    }

    /// Under the Hertz law the normal spring is booked Hertz's `8/15 E* sqrt(R*)
    /// delta^(5/2)` (Johnson 1985, the integral of eq. 4.23's force): the work into the
    /// contact is its change plus the dashpot's share, step by step, over a loading and
    /// an unloading and at the release, when the spring gives all of it back.
    #[test]
    fn the_hertz_spring_is_booked_hertzs_energy() {
        use crate::law::{HertzMindlin, Material};
        let mut m = Material::from_row([20.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        (m.youngs_modulus, m.poisson_ratio, m.restitution) = (1e7, 0.3, 0.5);
        let hertz = HertzMindlin::mix(&m, &m, "m").unwrap();
        let (radius, mass, dt): (Real, Real, Real) = (0.01, 0.006, 1e-3);
        let energy = |d: Real| 8.0 / 15.0 * hertz.youngs_modulus * radius.sqrt() * d.powf(2.5);
        let mut e = PairEnergy::default();
        let (mut n0, mut d0, mut spring) = (0.0, 0.0, 0.0);
        for k in 1..100 {
            let overlap = 1e-4 * (0.03 * k as Real).sin();
            let law = hertz.at(overlap, radius, mass);
            let rate = 1e-4 * 0.03 / dt * (0.03 * k as Real).cos();
            let f = law.force(overlap, rate, 0.0, 0.0, dt, &mut spring);
            let stored = (2.0 / 5.0) * law.kn * overlap * overlap;
            e.contact(
                &law,
                ([overlap, f.normal, 0.0], false),
                [0.0; 2],
                0.0,
                None,
                Some(stored),
            );
            assert!((e.hertz[0] - energy(overlap)).abs() < 1e-12 * energy(overlap));
            let work = 0.5 * (n0 + f.normal) * (overlap - d0);
            let change = energy(overlap) - energy(d0);
            let miss = (work - change - e.step[0]).abs();
            assert!(miss < 1e-12 * energy(overlap), "{k}: {miss}");
            (n0, d0) = (f.normal, overlap);
        }
        let law = hertz.at(d0, radius, mass);
        e.released(&law, (0.0, false), [-d0, 0.0], true);
        assert!((e.step[0] - (0.5 * n0 * -d0 + energy(d0))).abs() < 1e-15);
    }

    /// In steady sliding the slider dissipates Coulomb's `mu F_n |du_t|` a step and the
    /// element nothing (its spring settled at the cap, its dashpot idle).
    #[test]
    fn steady_sliding_dissipates_coulombs_work() {
        let law = law();
        let (dt, v, overlap) = (1e-3, -0.5, 0.01);
        let (mut spring, mut e) = (0.0, PairEnergy::default());
        for _ in 0..2000 {
            let before = spring;
            let f = law.force(overlap, 0.0, v * dt, v, dt, &mut spring);
            let forces = ([overlap, f.normal, f.tangential], f.sliding);
            e.contact(&law, forces, [before, spring], v * dt, None, None);
        }
        let coulomb = law.mu * law.kn * overlap * (v * dt).abs();
        assert!(
            (e.step[2] - coulomb).abs() < 1e-12 * coulomb,
            "{:?}",
            e.step
        );
        assert!(
            e.step[1].abs() < 1e-12 * coulomb && e.step[0] == 0.0,
            "{:?}",
            e.step
        );
    }
}
