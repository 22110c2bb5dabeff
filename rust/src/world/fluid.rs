//! Grains under a liquid (docs/design.md section "Grains under a liquid"): buoyancy and
//! the liquid's pressure gradient, added mass that depends on the direction of motion,
//! and drag, all per unit thickness of the slice.
//!
//! In the base frame each free grain of mass `m` (areal), displaced liquid `m_f`, body
//! axes `e1` (major) and `e2`, obeys along each body axis `j`
//!
//! `(m + m_jj) dv_j/dt = F_j + (m - m_f) (g - ub'')_j + (m_f + m_jj) a_f,j - c_j (v - u_f)_j`
//!
//! with `F` the contact force, `a_f` and `u_f` the liquid's acceleration and velocity in
//! the base frame, `m_jj` the added mass along `e_j` and `c_j = c_lin + c_q,j |v - u_f|`
//! the drag; and `(I + I_a) dw/dt = T - c_rot w`. The Munk moment of potential flow is
//! left out (see design.md). The step is the dry velocity Verlet with each half kick
//! solved exactly for the drag at fixed position and orientation (a Strang splitting:
//! drag never limits the step, second order).
//!
//! With hindered settling (`FluidSpec::hindered_cell`) the drag of each grain is Di
//! Felice's (1994): the isolated grain's drag at the superficial velocity `eps (v - u_f)`
//! times `eps^-beta(Re)`, `eps` the local voidage ([`Hindered`]).

use crate::error::DeemError;
use crate::excitation::Excitation;
use crate::math::{perp, Real, Vector};
use crate::shape::ShapeKind;
use std::f64::consts::PI;

use super::particles::Particles;

/// How the added mass is taken.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AddedMass {
    /// Potential flow past an ellipse (Lamb, Hydrodynamics section 71; Newman, Marine
    /// Hydrodynamics, table 4.3): per unit thickness `m_11 = rho pi b^2` (motion along
    /// the major axis), `m_22 = rho pi a^2`, `I_a = rho pi (a^2 - b^2)^2 / 8`.
    Potential,
    /// Isotropic, `C_m` times the displaced liquid (eq. 10's), no rotational part.
    Isotropic(Real),
}

/// How the liquid moves.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum FluidMotion {
    /// At rest in the laboratory while the base shakes through it: in the base frame it
    /// flows at `-ub'(t)` and accelerates at `-ub''(t)`.
    Still,
    /// Moving with the base (a closed box): at rest in the base frame.
    WithBase,
}

/// The names of [`FluidMotion`] and [`AddedMass`] kinds in the flat dict, in order.
pub const MOTIONS: [&str; 2] = ["still", "with_base"];
/// See [`MOTIONS`].
pub const ADDED_MASS: [&str; 2] = ["potential", "isotropic"];
/// The keys of the flat dict's `fluid` entry (docs/core-interface.md), the one list.
pub const FLUID_KEYS: [&str; 10] = [
    "density",
    "viscosity",
    "thickness",
    "added_mass",
    "added_mass_coefficient",
    "linear_drag",
    "form_drag",
    "rotational_drag",
    "motion",
    "hindered_cell",
];

/// The liquid of a scene.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct FluidSpec {
    /// Density [kg/m^3] (3D).
    pub density: Real,
    /// Dynamic viscosity [Pa s].
    pub viscosity: Real,
    /// The slice's thickness [m]: a grain's areal density over it is its 3D density,
    /// and the liquid's areal density is `density * thickness`.
    pub thickness: Real,
    /// The added mass.
    pub added_mass: AddedMass,
    /// `k` of the linear drag `k mu t (v - u_f)` [-].
    pub linear_drag: Real,
    /// `C` of the form drag `C rho t w |v - u_f| (v - u_f) / 2`, `w` the width the grain
    /// shows to the motion along each body axis (`2b` along the major axis) [-].
    pub form_drag: Real,
    /// `k_r` of the rotational drag torque `k_r mu t (a^2 + b^2) w` [-].
    pub rotational_drag: Real,
    /// How the liquid moves.
    pub motion: FluidMotion,
    /// The side [m] of the square cells over which the local solid fraction of
    /// hindered settling is taken ([`Hindered`]); `None`: no hindrance.
    pub hindered_cell: Option<Real>,
}

impl FluidSpec {
    /// Checks every field; the error names it.
    pub fn validate(&self) -> Result<(), DeemError> {
        let rule = |name: &str, v: Real, positive: bool| {
            let ok = v.is_finite() && if positive { v > 0.0 } else { v >= 0.0 };
            if ok {
                Ok(())
            } else {
                let what = if positive { "> 0" } else { ">= 0" };
                Err(DeemError::invalid(
                    &format!("fluid.{name}"),
                    &format!("must be finite and {what}"),
                    v,
                ))
            }
        };
        rule("density", self.density, false)?;
        rule("viscosity", self.viscosity, false)?;
        rule("thickness", self.thickness, true)?;
        if let AddedMass::Isotropic(c) = self.added_mass {
            rule("added_mass_coefficient", c, false)?;
        }
        rule("linear_drag", self.linear_drag, false)?;
        rule("form_drag", self.form_drag, false)?;
        rule("rotational_drag", self.rotational_drag, false)?;
        match self.hindered_cell {
            Some(cell) => rule("hindered_cell", cell, true),
            None => Ok(()),
        }
    }
}

/// Each grain's constants under the liquid, and the base velocity table.
#[derive(Debug, Clone)]
pub struct Fluid {
    /// The liquid.
    pub spec: FluidSpec,
    /// `1 / (m + m_11)`, `1 / (m + m_22)` [1/kg].
    inverse_mass: Vec<[Real; 2]>,
    /// `1 / (I + I_a)`.
    inverse_inertia: Vec<Real>,
    /// `m - m_f` [kg]: the buoyant mass that feels `g - ub''`.
    buoyant: Vec<Real>,
    /// `m_f + m_jj` [kg]: the mass the liquid's acceleration drives along each axis.
    carried: Vec<[Real; 2]>,
    /// Linear drag `c_lin` [kg/s] and form drag per speed `c_q,j` [kg/m] per axis.
    drag: Vec<(Real, [Real; 2])>,
    /// Rotational drag [kg m^2 / s].
    rotational: Vec<Real>,
    /// The added mass along each body axis and in rotation (the records' kinetic
    /// energy, [`Liquid::kinetic`]) [kg, kg m^2].
    added: Vec<([Real; 2], Real)>,
    /// The base velocity at a record's samples ([`Excitation::velocity_table`]).
    table: Vec<Vector>,
    /// The local voidage of hindered settling, if the liquid has it.
    pub hindered: Option<Hindered>,
}

/// The densest packing the local solid fraction is taken at, the hexagonal packing of
/// disks (`pi / sqrt(12)` = 0.907, rounded down): a cell's centre count can exceed it
/// (a grain counts whole in the cell of its centre), and Di Felice's `eps^-beta` would
/// grow without bound as `eps` goes to 0.
pub const DENSEST: Real = 0.9;

/// Hindered settling (Di Felice 1994, Int. J. Multiphase Flow 20, 153; in the form of
/// Zhu et al. 2007, Chem. Eng. Sci. 62, 3378, table 3): each grain's drag is the
/// isolated grain's at the superficial velocity `eps u` (`u` the velocity relative to
/// the liquid) times `eps^-beta`, `beta = 3.7 - 0.65 exp(-(1.5 - log10 Re)^2 / 2)` with
/// `Re = rho d eps |u| / mu` on the grain's equivalent diameter `d = 2 sqrt(a b)`. For
/// deem's drag `k mu t u + C rho t w |u| u / 2` that is the linear part times
/// `eps^(1 - beta)` and the form part times `eps^(2 - beta)`; the rotational drag is
/// left unhindered.
///
/// The local voidage `eps = 1 - phi` of a grain is that of the square cell (side
/// `cell`, the cells' corners on multiples of `cell` from the origin of the base frame)
/// its centre is in: `phi` the area of the grains (free or bonded) whose centres are in
/// the cell over the cell's area (at most [`DENSEST`]); in 2D the area fraction is the
/// solid fraction by volume of the slice (the grains are prisms through its
/// thickness). Walls take no room in it. Taken from the positions each step, so it is
/// state-free (a restart recomputes it).
#[derive(Debug, Clone)]
pub struct Hindered {
    cell: Real,
    /// Each grain's area `pi a b` and equivalent diameter `2 sqrt(a b)` [m^2, m].
    area: Vec<Real>,
    diameter: Vec<Real>,
    /// Each grain's voidage at the last survey.
    voidage: Vec<Real>,
    /// Scratch of the survey: each grain's cell and index, sorted.
    order: Vec<(i64, i64, usize)>,
}

impl Hindered {
    fn new(cell: Real, p: &Particles) -> Self {
        let n = p.len();
        Hindered {
            cell,
            area: p.semi_axes.iter().map(|&[a, b]| PI * a * b).collect(),
            diameter: p
                .semi_axes
                .iter()
                .map(|&[a, b]| 2.0 * (a * b).sqrt())
                .collect(),
            voidage: vec![1.0; n],
            order: Vec::with_capacity(n),
        }
    }

    /// Takes each grain's voidage at `positions`: the grains sorted by cell (then by
    /// index, so that each cell's areas are summed in one order on any threads).
    pub fn survey(&mut self, positions: &[Vector]) {
        let cell = self.cell;
        self.order.clear();
        self.order
            .extend(positions.iter().enumerate().map(|(k, x)| {
                let at = |c: Real| (c / cell).floor() as i64;
                (at(x.x), at(x.y), k)
            }));
        self.order.sort_unstable();
        let square = cell * cell;
        let mut start = 0;
        while start < self.order.len() {
            let (ix, iy, _) = self.order[start];
            let mut end = start;
            let mut solid = 0.0;
            while end < self.order.len() && (self.order[end].0, self.order[end].1) == (ix, iy) {
                solid += self.area[self.order[end].2];
                end += 1;
            }
            let eps = 1.0 - (solid / square).min(DENSEST);
            for &(_, _, k) in &self.order[start..end] {
                self.voidage[k] = eps;
            }
            start = end;
        }
    }

    /// The factors `eps^(1 - beta)`, `eps^(2 - beta)` of grain `i`'s linear and form
    /// drag at the relative speed `speed` in a liquid of `density` and `viscosity`.
    #[inline(always)]
    fn factors(&self, i: usize, speed: Real, density: Real, viscosity: Real) -> (Real, Real) {
        let eps = self.voidage[i];
        // Re = 0 or infinite (no viscosity) both give beta = 3.7.
        let re = if viscosity > 0.0 {
            density * self.diameter[i] * eps * speed / viscosity
        } else {
            Real::INFINITY
        };
        let beta = 3.7 - 0.65 * (-0.5 * (1.5 - re.log10()).powi(2)).exp();
        (eps.powf(1.0 - beta), eps.powf(2.0 - beta))
    }
}

/// The liquid at one time, as the step's kicks take it.
#[derive(Debug, Clone, Copy)]
pub struct Liquid<'a> {
    fluid: &'a Fluid,
    /// `g - ub''(t)`.
    field: Vector,
    /// The base acceleration `ub''(t)` (the energy accounting's, [`Liquid::kick_energy`]).
    base: Vector,
    /// The liquid's acceleration and velocity in the base frame.
    acceleration: Vector,
    velocity: Vector,
}

impl Fluid {
    /// The constants of every grain of `p` under `spec` (validated).
    pub fn new(spec: FluidSpec, p: &Particles, excitation: &Excitation) -> Self {
        let n = p.len();
        let sigma = spec.density * spec.thickness;
        let viscous = spec.viscosity * spec.thickness;
        let mut f = Fluid {
            spec,
            inverse_mass: Vec::with_capacity(n),
            inverse_inertia: Vec::with_capacity(n),
            buoyant: Vec::with_capacity(n),
            carried: Vec::with_capacity(n),
            drag: Vec::with_capacity(n),
            rotational: Vec::with_capacity(n),
            added: Vec::with_capacity(n),
            table: excitation.velocity_table(),
            hindered: spec.hindered_cell.map(|cell| Hindered::new(cell, p)),
        };
        for (k, &[a, b]) in p.semi_axes.iter().enumerate() {
            let displaced = sigma * PI * a * b;
            let (added, inertia) = match spec.added_mass {
                AddedMass::Potential if p.shape[k] == ShapeKind::Ellipse => (
                    [sigma * PI * b * b, sigma * PI * a * a],
                    sigma * PI * (a * a - b * b).powi(2) / 8.0,
                ),
                AddedMass::Potential => ([sigma * PI * a * a; 2], 0.0),
                AddedMass::Isotropic(c) => ([c * displaced; 2], 0.0),
            };
            let m = p.mass[k];
            f.inverse_mass
                .push([1.0 / (m + added[0]), 1.0 / (m + added[1])]);
            f.inverse_inertia.push(1.0 / (p.inertia[k] + inertia));
            f.buoyant.push(m - displaced);
            f.carried.push([displaced + added[0], displaced + added[1]]);
            let form = 0.5 * sigma * spec.form_drag;
            f.drag
                .push((spec.linear_drag * viscous, [form * 2.0 * b, form * 2.0 * a]));
            f.rotational
                .push(spec.rotational_drag * viscous * (a * a + b * b));
            f.added.push((added, inertia));
        }
        f
    }

    /// The liquid at time `t` under `gravity` and the base's `excitation`.
    pub fn at(&self, t: Real, gravity: Vector, excitation: &Excitation) -> Liquid<'_> {
        let base = excitation.acceleration(t);
        let (acceleration, velocity) = match self.spec.motion {
            FluidMotion::Still => (-base, -excitation.velocity(t, &self.table)),
            FluidMotion::WithBase => (Vector::zeros(), Vector::zeros()),
        };
        Liquid {
            fluid: self,
            field: gravity - base,
            base,
            acceleration,
            velocity,
        }
    }
}

/// `(1 - exp(-z)) / z`, 1 at `z = 0`.
#[inline(always)]
fn phi1(z: Real) -> Real {
    if z > 1e-12 {
        -(-z).exp_m1() / z
    } else {
        1.0
    }
}

/// The exact solution after `h` of `dr/dt = a - lambda r` from `r`.
#[inline(always)]
fn relax(r: Real, a: Real, lambda: Real, h: Real) -> Real {
    let z = lambda * h;
    r * (-z).exp() + a * h * phi1(z)
}

/// `(z - 1 + exp(-z)) / z^2`, that is `(1 - phi1(z)) / z` from `p1 = phi1(z)`, 1/2 at
/// `z = 0`: below 0.5, where the closed form loses digits, its series `sum_k (-z)^k /
/// (k + 2)!`.
fn phi2(z: Real, p1: Real) -> Real {
    if z >= 0.5 {
        return (1.0 - p1) / z;
    }
    let (mut term, mut sum) = (0.5, 0.0);
    for k in 0..24 {
        sum += term;
        term *= -z / (k as Real + 3.0);
        // The terms alternate and shrink: the rest is below the last one.
        if term.abs() <= 1e-17 * sum {
            break;
        }
    }
    sum
}

/// `(1 - 2 phi1(z) + phi1(2 z)) / z^2` from `p1 = phi1(z)` and `p2 = phi1(2 z)`, 1/3 at
/// `z = 0`: below 0.5 its series `sum_k (-1)^k (2^(k+2) - 2) z^k / (k + 3)!`.
fn chi(z: Real, p1: Real, p2: Real) -> Real {
    if z >= 0.5 {
        return (1.0 - 2.0 * p1 + p2) / (z * z);
    }
    let (mut p, mut q, mut sum) = (4.0 / 6.0, 2.0 / 6.0, 0.0);
    for k in 0..24 {
        sum += p - q;
        let next = k as Real + 4.0;
        p *= -2.0 * z / next;
        q *= -z / next;
        if p.abs() <= 1e-17 * sum {
            break;
        }
    }
    sum
}

/// The integrals over `h` of `r` and of `r^2` along [`relax`]'s exact solution from
/// `r0`, `r(s) = r0 exp(-lambda s) + a s phi1(lambda s)`: with `z = lambda h`,
/// `h (r0 phi1(z) + a h phi2(z))` and `h (r0^2 phi1(2 z) + r0 a h phi1(z)^2 + a^2 h^2
/// chi(z))`.
fn moments(r0: Real, a: Real, lambda: Real, h: Real) -> (Real, Real) {
    let z = lambda * h;
    // phi1(2 z) = phi1(z) (1 + exp(-z)) / 2, and exp(-z) = 1 - z phi1(z): one exponential.
    let p1 = phi1(z);
    let p2 = 0.5 * p1 * (2.0 - z * p1);
    let square = r0 * r0 * p2 + r0 * a * h * p1 * p1 + a * a * h * h * chi(z, p1, p2);
    (h * (r0 * p1 + a * h * phi2(z, p1)), h * square)
}

impl Liquid<'_> {
    /// Grain `i`'s buoyant mass `m - m_f` [kg]: its potential energy in the liquid is
    /// that of a grain of this mass.
    pub fn buoyant_mass(&self, i: usize) -> Real {
        self.fluid.buoyant[i]
    }

    /// Grain `i`'s kinetic energy with the liquid's (translational, rotational): its own
    /// plus the disturbance flow's, `(v - u_f) . M_a (v - u_f) / 2` in the body frame
    /// (potential flow's kinetic energy of a body moving through a liquid at rest far
    /// away; Lamb, Hydrodynamics section 117) and `I_a w^2 / 2`.
    pub fn kinetic(&self, i: usize, p: &Particles) -> (Real, Real) {
        let (_, ia) = self.fluid.added[i];
        let (v, w) = (p.velocity[i], p.omega[i]);
        (
            0.5 * p.mass[i] * v.norm_squared() + self.added_energy(i, v, p.axis(i)),
            0.5 * (p.inertia[i] + ia) * w * w,
        )
    }

    /// The disturbance flow's kinetic energy `(v - u_f) . M_a (v - u_f) / 2` of grain `i`
    /// moving at `v` with its body axis along `axis`.
    pub fn added_energy(&self, i: usize, v: Vector, axis: Vector) -> Real {
        let ([m11, m22], _) = self.fluid.added[i];
        let rel = v - self.velocity;
        let (r1, r2) = (rel.dot(&axis), rel.dot(&perp(axis)));
        0.5 * (m11 * r1 * r1 + m22 * r2 * r2)
    }

    /// The liquid's terms of the energy accounting over a half kick of `h` of grain `i`
    /// (body axis `axis`) that took its velocities from `start` to `end` under the
    /// drag-free accelerations `(a, alpha)`, as [`Liquid::kick`] made it (`closing` as
    /// there): `[fluid work, drag dissipation]` [J per m of thickness] (docs/design.md
    /// section 16).
    ///
    /// Over the kick (frame, liquid and drag frozen) the kinetic energy of the records
    /// changes by exactly `A . int v - int v . D r - u_f . M_a dr` (`r = v - u_f`, `A` the
    /// drag-free force, `D` the drag). The step's other terms take `A`'s contact force,
    /// the buoyant weight and `-m ub''` over `h v(t + dt/2)`, the trapezoid's half (as
    /// the dry accounting, section 9); the fluid work takes the rest of `A` over it, the
    /// buoyant mass's share of the base's pseudo-force and the liquid's push
    /// `m_f ub'' + (m_f + M_a) a_f`, and the frame terms `-u_f . (D int r + M_a dr)` (the
    /// drag's and the added mass's work from the liquid's velocity); the drag dissipates
    /// `int r . D r` and the rotational drag `c_rot int w^2`, both on [`relax`]'s exact
    /// solution ([`moments`]).
    #[allow(clippy::too_many_arguments)] // reason: a kick's arguments and its ends
    pub fn kick_energy(
        &self,
        i: usize,
        start: (Vector, Real),
        end: (Vector, Real),
        (a, alpha): (Vector, Real),
        h: Real,
        axis: Vector,
        closing: bool,
    ) -> [Real; 2] {
        let f = self.fluid;
        let e2 = perp(axis);
        let body = |x: Vector| [x.dot(&axis), x.dot(&e2)];
        let rel = start.0 - self.velocity;
        let (r, acc) = (body(rel), body(a));
        let c = self.drag(i, rel.norm(), r, acc, h, closing);
        let q = body(end.0 - self.velocity);
        let (added, carried) = (f.added[i].0, f.carried[i]);
        // The trapezoid's half-step velocity: the closing kick's start, the opening's end.
        let mean = if closing { start.0 } else { end.0 };
        let (u, liquid, v) = (body(self.velocity), body(self.acceleration), body(mean));
        let displaced = carried[0] - added[0];
        let mut work = h * displaced * self.base.dot(&mean);
        let mut drag = 0.0;
        for j in 0..2 {
            let (integral, square) = moments(r[j], acc[j], c[j] * f.inverse_mass[i][j], h);
            work += h * carried[j] * liquid[j] * v[j];
            work -= u[j] * (c[j] * integral + added[j] * (q[j] - r[j]));
            drag += c[j] * square;
        }
        let rotational = f.rotational[i];
        let (_, spin) = moments(start.1, alpha, rotational * f.inverse_inertia[i], h);
        [work, drag + rotational * spin]
    }

    /// The accelerations of grain `i` (body axis `axis`) under the contact force and
    /// torque, without the drag (the kicks solve it).
    #[inline(always)]
    pub fn accelerations(
        &self,
        i: usize,
        force: Vector,
        torque: Real,
        axis: Vector,
    ) -> (Vector, Real) {
        let f = self.fluid;
        let e2 = perp(axis);
        let (inv, carried, buoyant) = (f.inverse_mass[i], f.carried[i], f.buoyant[i]);
        let total = force + self.field * buoyant;
        let a1 = (total.dot(&axis) + carried[0] * self.acceleration.dot(&axis)) * inv[0];
        let a2 = (total.dot(&e2) + carried[1] * self.acceleration.dot(&e2)) * inv[1];
        (axis * a1 + e2 * a2, torque * f.inverse_inertia[i])
    }

    /// A half kick of `h` of grain `i` from velocities `(v, w)` under the drag-free
    /// accelerations `(a, alpha)`, the drag solved exactly with its coefficient frozen:
    /// at the start's relative speed when `closing` is false (the kick that opens a
    /// step), at the end's when it is true (the kick that closes one: one fixed-point
    /// iteration from the start's, which keeps the step second order in the form drag).
    #[inline(always)]
    pub fn kick(
        &self,
        i: usize,
        (v, w): (Vector, Real),
        (a, alpha): (Vector, Real),
        h: Real,
        axis: Vector,
        closing: bool,
    ) -> (Vector, Real) {
        let f = self.fluid;
        let e2 = perp(axis);
        let rel = v - self.velocity;
        let (r1, r2, a1, a2) = (rel.dot(&axis), rel.dot(&e2), a.dot(&axis), a.dot(&e2));
        let (c, inv) = (
            self.drag(i, rel.norm(), [r1, r2], [a1, a2], h, closing),
            f.inverse_mass[i],
        );
        let s = (
            relax(r1, a1, c[0] * inv[0], h),
            relax(r2, a2, c[1] * inv[1], h),
        );
        let omega = relax(w, alpha, f.rotational[i] * f.inverse_inertia[i], h);
        (self.velocity + axis * s.0 + e2 * s.1, omega)
    }

    /// The drag coefficients `c_j` [kg/s] (hindrance included) a half kick of
    /// [`Liquid::kick`] freezes from the body-frame relative velocity `r` (of magnitude
    /// `speed`) under the drag-free accelerations `a`.
    #[inline(always)]
    fn drag(
        &self,
        i: usize,
        speed: Real,
        [r1, r2]: [Real; 2],
        [a1, a2]: [Real; 2],
        h: Real,
        closing: bool,
    ) -> [Real; 2] {
        let f = self.fluid;
        let (inv, (lin, form)) = (f.inverse_mass[i], f.drag[i]);
        let coefficients = |speed: Real| {
            let (lin, form) = match &f.hindered {
                None => (lin, form),
                Some(hindered) => {
                    let spec = &f.spec;
                    let (fl, fq) = hindered.factors(i, speed, spec.density, spec.viscosity);
                    (lin * fl, [form[0] * fq, form[1] * fq])
                }
            };
            [lin + form[0] * speed, lin + form[1] * speed]
        };
        let c = coefficients(speed);
        if !closing {
            return c;
        }
        let s = (
            relax(r1, a1, c[0] * inv[0], h),
            relax(r2, a2, c[1] * inv[1], h),
        );
        coefficients(s.0.hypot(s.1))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relax_is_exact_and_tends_to_a_plain_kick() {
        // dr/dt = a - l r: r(h) = a/l + (r0 - a/l) e^{-l h}.
        let (r0, a, l, h): (Real, Real, Real, Real) = (0.3, -2.0, 50.0, 0.01);
        let exact = a / l + (r0 - a / l) * (-l * h).exp();
        assert!((relax(r0, a, l, h) - exact).abs() < 1e-15);
        assert_eq!(relax(r0, a, 0.0, h), r0 + a * h);
    }

    /// The moments of the relaxation against Simpson's rule on 20,000 intervals of the
    /// closed form `r(s) = r0 exp(-l s) + a (1 - exp(-l s)) / l`, on both sides of the
    /// series' switch at `z = 0.5`, and their limits without drag.
    #[test]
    fn the_moments_match_quadrature() {
        let (r0, a, h): (Real, Real, Real) = (0.3, -2.0, 0.01);
        for l in [1e-4, 3.0, 49.0, 51.0, 400.0] {
            let r = |s: Real| r0 * (-l * s).exp() - a * (-l * s).exp_m1() / l;
            let n = 20_000;
            let (mut first, mut second) = (0.0, 0.0);
            for k in 0..=n {
                let s = h * k as Real / n as Real;
                let w = if k == 0 || k == n {
                    1.0
                } else if k % 2 == 1 {
                    4.0
                } else {
                    2.0
                };
                first += w * r(s);
                second += w * r(s) * r(s);
            }
            let scale = h / (3.0 * n as Real);
            let (i1, i2) = moments(r0, a, l, h);
            assert!(
                (i1 - first * scale).abs() < 1e-12 * (first * scale).abs(),
                "{l}"
            );
            assert!((i2 - second * scale).abs() < 1e-12 * second * scale, "{l}");
        }
        let (i1, i2) = moments(r0, a, 0.0, h);
        assert!((i1 - h * (r0 + a * h / 2.0)).abs() < 1e-17);
        let exact = h * (r0 * r0 + r0 * a * h + a * a * h * h / 3.0);
        assert!((i2 - exact).abs() < 1e-17);
    }
}
