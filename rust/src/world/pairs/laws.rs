//! The contact law in the pair loop: the loop is generic over [`PairLaws`], so that a
//! scene of linear materials runs [`Linear`], the table lookup it always did, and one of
//! Hertz–Mindlin materials runs [`Hertz`], which linearises the law at each contact.

use super::dashpot::DashpotInput;
use super::rolling::{curvature_radius, mobility};
use super::{Grain, PairContext};
use crate::contact::Contact;
use crate::law::{HertzMindlin, LinearDashpot};
use crate::math::Real;
use crate::world::particles::Particles;

/// The law of a touching pair: the linear spring–dashpot it acts as at this contact.
pub trait PairLaws: Copy + Sync {
    /// The law of the pair of grain `first` (its index and packed grain) and `gj` (the
    /// same; `None` for a wall) of material `m_j` at contact `c`.
    fn at(
        &self,
        first: (usize, &Grain),
        gj: Option<(usize, &Grain)>,
        m_j: u32,
        c: &Contact,
        cx: &PairContext,
    ) -> LinearDashpot;

    /// Whether the law is nonlinear (the energy accounting's `PairEnergy::hertz`).
    const HERTZ: bool;

    /// Whether the law is the table's linear spring–dashpot with the predicted
    /// dashpot rates ([`Linear`] alone), which the four-lane disk kernel computes
    /// (`pairs::lanes`).
    const PLAIN: bool = false;

    /// The normal spring's energy [J per m of thickness] of `law`, this law at a
    /// contact of overlap `overlap`, when the law is nonlinear (`None`: the linear law's,
    /// which the accounting takes from `law` itself).
    #[inline(always)]
    fn normal_energy(&self, law: &LinearDashpot, overlap: Real) -> Option<Real> {
        // Hertz's `8/15 E* sqrt(R*) delta^(5/2)`, with the secant `kn = 4/3 E* sqrt(R*
        // delta)`: `2/5 kn delta^2`.
        Self::HERTZ.then_some(0.4 * law.kn * overlap * overlap)
    }

    /// The relative velocities at the contact point, along the normal and the tangent,
    /// that the dashpots read, from the predicted ones `rates` (`pairs::dashpot`): the
    /// predicted ones themselves unless the laws are wrapped in `Implicit`.
    #[inline(always)]
    fn dashpot_rates(&self, rates: (Real, Real), _: &DashpotInput) -> (Real, Real) {
        rates
    }
}

/// The linear spring–dashpot of each pair of materials (`PairContext::laws`).
#[derive(Debug, Clone, Copy)]
pub struct Linear;

impl PairLaws for Linear {
    const HERTZ: bool = false;
    const PLAIN: bool = true;

    #[inline(always)]
    fn at(
        &self,
        (_, gi): (usize, &Grain),
        _: Option<(usize, &Grain)>,
        m_j: u32,
        _: &Contact,
        cx: &PairContext,
    ) -> LinearDashpot {
        cx.laws[gi.material as usize * cx.materials + m_j as usize]
    }
}

/// The Hertz–Mindlin law of each pair of materials (`laws[m_i * materials + m_j]`), at
/// the contact's overlap, rolling radius `R*` (as the rolling resistance's) and
/// effective mass `m* = (1/m_i + 1/m_j)^-1` (with a wall or a bonded grain: the free
/// grain's mass).
#[derive(Debug, Clone, Copy)]
pub struct Hertz<'a> {
    /// Pair laws, `laws[m_i * materials + m_j]`.
    pub laws: &'a [HertzMindlin],
    /// The number of materials.
    pub materials: usize,
}

impl PairLaws for Hertz<'_> {
    const HERTZ: bool = true;

    #[inline(always)]
    fn at(
        &self,
        first: (usize, &Grain),
        gj: Option<(usize, &Grain)>,
        m_j: u32,
        c: &Contact,
        cx: &PairContext,
    ) -> LinearDashpot {
        self.linearised(first, gj, m_j, c, cx.particles)
    }
}

impl Hertz<'_> {
    /// The law at contact `c` of the pair (see [`PairLaws::at`]), the grains `p`.
    #[inline(always)]
    pub fn linearised(
        &self,
        (i, gi): (usize, &Grain),
        gj: Option<(usize, &Grain)>,
        m_j: u32,
        c: &Contact,
        p: &Particles,
    ) -> LinearDashpot {
        let law = &self.laws[gi.material as usize * self.materials + m_j as usize];
        let r_i = curvature_radius(gi, i, p, c.normal);
        let (radius, inverse_mass) = match gj {
            Some((j, gj)) => {
                let r_j = curvature_radius(gj, j, p, -c.normal);
                (r_i * r_j / (r_i + r_j), mobility(i, p) + mobility(j, p))
            }
            None => (r_i, mobility(i, p)),
        };
        law.at(c.overlap, radius, 1.0 / inverse_mass)
    }
}
