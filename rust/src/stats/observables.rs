//! The observables of one record: the paper's overall displacement and rotation,
//! kinetic energies, contact counts and the assembly's area.

use crate::math::{unit, Real, Vector};
use crate::shape::ShapeKind;
use crate::world::energy::EnergyTotals;
use crate::world::particles::Particles;
use crate::world::World;

/// The scalars of one record (the columns of docs/core-interface.md).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Observables {
    /// Simulated time [s].
    pub time: Real,
    /// Base acceleration `ub''(t)` [m/s^2].
    pub base_acceleration: Vector,
    /// Current amplitude of the excitation [m/s^2].
    pub amplitude: Real,
    /// Overall displacement `U_ov = sum |u_j|` over free grains [m].
    pub u_ov: Real,
    /// Overall rotation `Phi_ov = sum |phi_j|` over free grains [rad].
    pub phi_ov: Real,
    /// Translational kinetic energy `sum m v^2 / 2` [J per m of thickness].
    pub kinetic_translational: Real,
    /// Rotational kinetic energy `sum I omega^2 / 2` [J per m of thickness].
    pub kinetic_rotational: Real,
    /// Touching pairs (grain–grain and grain–wall).
    pub contacts: u64,
    /// Touching pairs held at the Coulomb cap.
    pub sliding_contacts: u64,
    /// Touching ellipse pairs whose boundaries cross four times (docs/design.md section 2).
    pub four_crossing_contacts: u64,
    /// Area of the assembly under its upper envelope [m^2] (see `AreaGauge`).
    pub area: Real,
    /// `area` over the area of the reference state.
    pub area_ratio: Real,
    /// Gravitational potential energy of the free grains relative to their reference
    /// positions, `-sum m g . (x - x_ref)` [J per m of thickness].
    pub potential: Real,
    /// Elastic energy of the contact springs (`World::contact_survey`) [J per m].
    pub elastic: Real,
    /// The deepest contact's overlap over its pair's smaller minor semi-axis (0
    /// without contacts).
    pub max_overlap_ratio: Real,
    /// That contact's grains: `i`, and `j` a grain or `n + k` for wall `k` (-1, -1
    /// without contacts).
    pub deepest: [i64; 2],
    /// The energy accounting's terms, if the world keeps it (`world::energy`).
    pub energy: Option<EnergyObservables>,
}

/// The energy accounting's terms of one record [J per m of thickness].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnergyObservables {
    /// The totals so far.
    pub totals: EnergyTotals,
    /// Elastic energy of the normal and tangential springs (`World::elastic_energy`).
    pub elastic: [Real; 2],
}

/// The cross-sectional area of the assembly, `A = sum_k w (top(x_k) - floor)` over
/// columns of width `w` (half the smallest semi-axis in the scene) centred at `x_k`,
/// where `top(x)` is the highest boundary point of any grain (bonded ones included)
/// above `x` and `floor` the lowest boundary point of any grain in the reference state.
/// Columns above which there is no grain count zero, so gaps in the envelope are not
/// filled. The columns are fixed in space (their origin is the reference state's
/// leftmost point), so the area of a state that does not move does not change.
#[derive(Debug, Clone)]
pub struct AreaGauge {
    floor: Real,
    origin: Real,
    width: Real,
    reference: Real,
    /// Scratch: `(column, top)` of every column each grain covers (grains spread out).
    top: Vec<(Real, Real)>,
    /// Scratch: the highest top of each column the grains span (grains close together).
    highest: Vec<Real>,
}

/// `(half-width in x, top(x))` of a grain: the highest boundary point above `x`, if the
/// vertical line at `x` cuts the grain.
#[inline]
fn grain_top(kind: ShapeKind, [a, b]: [Real; 2], c: Vector, axis: Vector, x: Real) -> Option<Real> {
    let dx = x - c.x;
    match kind {
        ShapeKind::Disk => {
            let s = a * a - dx * dx;
            (s >= 0.0).then(|| c.y + s.sqrt())
        }
        ShapeKind::Ellipse => {
            // Boundary: q(d) = d^T M d = 1, M = R diag(1/a^2, 1/b^2) R^T; solve for dy.
            let (co, si) = (axis.x, axis.y);
            let (ia, ib) = (1.0 / (a * a), 1.0 / (b * b));
            let m11 = co * co * ia + si * si * ib;
            let m12 = co * si * (ia - ib);
            let m22 = si * si * ia + co * co * ib;
            let disc = m12 * m12 * dx * dx - m22 * (m11 * dx * dx - 1.0);
            (disc >= 0.0).then(|| c.y + (-m12 * dx + disc.sqrt()) / m22)
        }
    }
}

/// The body x-axis of a grain at `angle` as the gauge reads it: `unit(angle)` for an
/// ellipse (what the step keeps, `Particles::axis`); a disk's is never read.
#[inline]
fn body_axis(kind: ShapeKind, angle: Real) -> Vector {
    match kind {
        ShapeKind::Disk => Vector::new(1.0, 0.0),
        ShapeKind::Ellipse => unit(angle),
    }
}

/// Half-width of a grain's extent in x: the support function along x.
#[inline]
fn half_width(kind: ShapeKind, [a, b]: [Real; 2], axis: Vector) -> Real {
    match kind {
        ShapeKind::Disk => a,
        ShapeKind::Ellipse => (a * axis.x).hypot(b * axis.y),
    }
}

/// Half-height of a grain's extent in y.
#[inline]
fn half_height(kind: ShapeKind, [a, b]: [Real; 2], axis: Vector) -> Real {
    match kind {
        ShapeKind::Disk => a,
        ShapeKind::Ellipse => (a * axis.y).hypot(b * axis.x),
    }
}

impl AreaGauge {
    /// The gauge of an assembly, with its reference state (`reference_position`,
    /// `reference_angle`) measured as the static area.
    pub fn new(p: &Particles) -> Self {
        let mut floor = Real::INFINITY;
        let mut origin = Real::INFINITY;
        let mut width = Real::INFINITY;
        for k in 0..p.len() {
            let c = p.reference_position[k];
            let axis = body_axis(p.shape[k], p.reference_angle[k]);
            floor = floor.min(c.y - half_height(p.shape[k], p.semi_axes[k], axis));
            origin = origin.min(c.x - half_width(p.shape[k], p.semi_axes[k], axis));
            width = width.min(0.5 * p.semi_axes[k][0].min(p.semi_axes[k][1]));
        }
        let mut gauge = AreaGauge {
            floor,
            origin,
            width,
            reference: 0.0,
            top: Vec::new(),
            highest: Vec::new(),
        };
        gauge.reference = gauge.area(p, &p.reference_position, &p.reference_angle);
        gauge
    }

    /// The area of the reference state [m^2].
    pub fn reference(&self) -> Real {
        self.reference
    }

    /// The area of the grains of `p` at `position` with orientations `angle` [m^2].
    pub fn area(&mut self, p: &Particles, position: &[Vector], angle: &[Real]) -> Real {
        if p.is_empty() {
            return 0.0;
        }
        // NOTE: each column's highest top in an array over the columns the grains span
        // when that array is no larger than a list of (column, top) entries, one per
        // column each grain covers, sorted (grains far apart would need an array column
        // for every gap). Both take each column's highest top (by `total_cmp`) and sum
        // the columns in order: the same sum, independent of the grains' order.
        let (mut lo, mut hi, mut entries) = (Real::INFINITY, Real::NEG_INFINITY, 0);
        for k in 0..p.len() {
            let (_, first, count) = self.columns(p, position, angle, k);
            lo = lo.min(first);
            hi = hi.max(first + (count - 1) as Real);
            entries += count;
        }
        let mut sum = 0.0;
        if hi - lo < (2 * entries) as Real {
            let mut highest = std::mem::take(&mut self.highest);
            highest.clear();
            highest.resize((hi - lo) as usize + 1, Real::NEG_INFINITY);
            self.tops(p, position, angle, |col, y| {
                let top = &mut highest[(col - lo) as usize];
                if y.total_cmp(top).is_gt() {
                    *top = y;
                }
            });
            // A grain's top is finite: -inf marks a column above which there is none.
            for &y in highest.iter().filter(|&&y| y > Real::NEG_INFINITY) {
                sum += self.width * (y - self.floor);
            }
            self.highest = highest;
        } else {
            let mut top = std::mem::take(&mut self.top);
            top.clear();
            self.tops(p, position, angle, |col, y| top.push((col, y)));
            top.sort_unstable_by(|l, r| l.0.total_cmp(&r.0).then(l.1.total_cmp(&r.1)));
            for (k, &(col, y)) in top.iter().enumerate() {
                // The last entry of each column holds its highest top.
                if top.get(k + 1).is_none_or(|next| next.0 != col) {
                    sum += self.width * (y - self.floor);
                }
            }
            self.top = top;
        }
        sum
    }

    /// Grain `k`'s body axis and the columns it covers, `first..first + count`.
    #[inline]
    fn columns(
        &self,
        p: &Particles,
        position: &[Vector],
        angle: &[Real],
        k: usize,
    ) -> (Vector, Real, usize) {
        let axis = body_axis(p.shape[k], angle[k]);
        let h = half_width(p.shape[k], p.semi_axes[k], axis);
        let column = |x: Real| ((x - self.origin) / self.width).floor();
        let first = column(position[k].x - h);
        (
            axis,
            first,
            (column(position[k].x + h) - first) as usize + 1,
        )
    }

    /// Hands `(column, top)` of every column each grain covers to `visit`, grain by
    /// grain, a grain's columns left to right.
    #[inline]
    fn tops(
        &self,
        p: &Particles,
        position: &[Vector],
        angle: &[Real],
        mut visit: impl FnMut(Real, Real),
    ) {
        for k in 0..p.len() {
            let (axis, first, count) = self.columns(p, position, angle, k);
            for i in 0..count {
                let col = first + i as Real;
                let x = self.origin + (col + 0.5) * self.width;
                if let Some(y) = grain_top(p.shape[k], p.semi_axes[k], position[k], axis, x) {
                    visit(col, y);
                }
            }
        }
    }
}

/// The observables of `world` now.
pub fn observe(world: &World, gauge: &mut AreaGauge) -> Observables {
    let p = &world.particles;
    let (mut u_ov, mut phi_ov, mut kt, mut kr) = (0.0, 0.0, 0.0, 0.0);
    let mut potential = 0.0;
    // Under a liquid the weight is the buoyant one and the kinetic energy includes the
    // liquid's (`Liquid::kinetic`).
    let liquid = (world.fluid.as_ref()).map(|f| f.at(world.time, world.gravity, &world.excitation));
    for &k in &p.free {
        let k = k as usize;
        let u = p.position[k] - p.reference_position[k];
        u_ov += u.norm();
        phi_ov += (p.angle[k] - p.reference_angle[k]).abs();
        match &liquid {
            None => {
                potential -= p.mass[k] * world.gravity.dot(&u);
                kt += 0.5 * p.mass[k] * p.velocity[k].norm_squared();
                kr += 0.5 * p.inertia[k] * p.omega[k] * p.omega[k];
            }
            Some(liquid) => {
                potential -= liquid.buoyant_mass(k) * world.gravity.dot(&u);
                let (t, r) = liquid.kinetic(k, p);
                kt += t;
                kr += r;
            }
        }
    }
    let (mut contacts, mut sliding, mut four) = (0, 0, 0);
    for (s, h) in world.pairs.iter().zip(&world.chords) {
        contacts += s.touching as u64;
        sliding += (s.touching && s.sliding) as u64;
        four += (s.touching && h.four_crossings) as u64;
    }
    let area = gauge.area(p, &p.position, &p.angle);
    let (elastic, deepest) = world.contact_survey();
    let (max_overlap_ratio, deepest) = match deepest {
        Some((ratio, i, j)) => (ratio, [i as i64, j as i64]),
        None => (0.0, [-1, -1]),
    };
    Observables {
        time: world.time,
        base_acceleration: world.excitation.acceleration(world.time),
        amplitude: world.excitation.amplitude(world.time),
        u_ov,
        phi_ov,
        kinetic_translational: kt,
        kinetic_rotational: kr,
        contacts,
        sliding_contacts: sliding,
        four_crossing_contacts: four,
        area,
        area_ratio: area / gauge.reference(),
        potential,
        elastic,
        max_overlap_ratio,
        deepest,
        energy: (world.energy.as_ref())
            .zip(world.elastic_energy())
            .map(|(ledger, elastic)| EnergyObservables {
                totals: ledger.totals,
                elastic,
            }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::law::Material;
    use crate::world::spec::{ParticleSpec, SceneSpec};
    use std::f64::consts::PI;

    fn particles(list: Vec<ParticleSpec>) -> Particles {
        let m = Material::from_row([1.0, 1.0, 1.0, 0.0, 0.0, 0.5]);
        Particles::from_spec(&SceneSpec::new(list, vec![], m, 1e-4))
    }

    #[test]
    fn area_of_one_disk_is_its_upper_half_plus_rectangle() {
        // A disk of radius 1 at the origin: floor y = -1, top(x) = sqrt(1 - x^2), so the
        // area is pi/2 + 2, sampled by the midpoint rule on columns w = 0.5 (which errs
        // by O(w^1.5) at the edges, ~0.05 here).
        let p = particles(vec![ParticleSpec::disk(Vector::zeros(), 1.0)]);
        let g = AreaGauge::new(&p);
        let exact_midpoint: Real = [-0.75, -0.25, 0.25, 0.75]
            .iter()
            .map(|x: &Real| 0.5 * ((1.0 - x * x).sqrt() + 1.0))
            .sum();
        assert!((g.reference() - exact_midpoint).abs() < 1e-12);
        assert!((g.reference() - (0.5 * PI + 2.0)).abs() < 0.1);
    }

    #[test]
    fn the_envelope_of_stacked_disks_is_the_upper_ones_close_together_or_far_apart() {
        // Disks of radius 1 at (0, 0) and (0, 1.5): floor y = -1, top(x) = 1.5 +
        // sqrt(1 - x^2), on columns w = 0.5 centred at +-0.25, +-0.75 (the midpoint
        // rule). Close together the gauge keeps an array over the columns; with a copy
        // of the pair 1,000 m away (2,000 columns on, each copy's columns where the
        // first's are) a sorted list of entries: each column's top is the upper disk's.
        let midpoint: Real = [-0.75, -0.25, 0.25, 0.75]
            .iter()
            .map(|x: &Real| 0.5 * (1.5 + (1.0 - x * x).sqrt() + 1.0))
            .sum();
        let pair = |x: Real| [0.0, 1.5].map(|y| ParticleSpec::disk(Vector::new(x, y), 1.0));
        let close = AreaGauge::new(&particles(pair(0.0).to_vec()));
        assert!(
            (close.reference() - midpoint).abs() < 1e-12,
            "{}",
            close.reference()
        );
        let far = AreaGauge::new(&particles([pair(0.0), pair(1000.0)].concat()));
        assert!(
            (far.reference() - 2.0 * midpoint).abs() < 1e-12,
            "{}",
            far.reference()
        );
    }

    #[test]
    fn ellipse_top_matches_the_parametric_boundary() {
        let (a, b, ang) = (0.03, 0.01, 0.4);
        let axis = unit(ang);
        let c = Vector::new(0.2, -0.1);
        // The topmost boundary point: parameter where d/dt of y = 0.
        let t = (b * axis.x).atan2(a * axis.y);
        let top = c + axis * (a * t.cos()) + crate::math::perp(axis) * (b * t.sin());
        let y = grain_top(ShapeKind::Ellipse, [a, b], c, axis, top.x).unwrap();
        assert!((y - top.y).abs() < 1e-12);
        assert!((half_height(ShapeKind::Ellipse, [a, b], axis) - (top.y - c.y)).abs() < 1e-12);
    }
}
