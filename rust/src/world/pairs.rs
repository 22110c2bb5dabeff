//! Pair slots: one per candidate pair, holding the contact history (the tangential
//! spring, last step's normal, point and chord) and this step's force, so that pairs
//! can be evaluated in parallel and summed onto the grains in a fixed order.

use super::particles::Particles;
use super::spec::ShapeKind;
use crate::contact::{
    disk_disk, disk_wall, shape_contact_by, Contact, ContactMethod, Proximity, Shape, Warm,
};
use crate::law::LinearDashpot;
use crate::math::{cross, perp, Real, Vector};
use crate::shape::{Disk, Wall};

/// One candidate pair `(i, j)`, `i < j`; `j >= n` is wall `j - n`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairSlot {
    /// First particle.
    pub i: u32,
    /// Second particle, or `n + wall`.
    pub j: u32,
    /// Tangential spring [N]: the force on `j` along `perp(normal)` (history).
    pub spring: Real,
    /// Contact normal at the last evaluation, from `i` to `j`.
    pub normal: Vector,
    /// Contact point at the last evaluation [m].
    pub point: Vector,
    /// The two boundary intersections of an ellipse pair at the last evaluation.
    pub chord: [Vector; 2],
    /// Overlap at the last evaluation [m].
    pub overlap: Real,
    /// Whether the pair touched at the last evaluation (the history is live).
    pub touching: bool,
    /// Whether the Coulomb cap held the tangential force at the last evaluation.
    pub sliding: bool,
    /// Whether one shape was found wholly inside the other.
    pub contained: bool,
    /// Whether the chord method found four boundary crossings at the last evaluation
    /// (an overlap far beyond a sane time step; the documented fallback chord is used).
    pub four_crossings: bool,
    /// Force on `j` at the contact point [N] (`-force` acts on `i`).
    pub force: Vector,
    /// Torque of the contact force about `i`'s center [N m].
    pub torque_i: Real,
    /// Torque of the contact force about `j`'s center [N m].
    pub torque_j: Real,
}

impl PairSlot {
    /// A fresh slot with no history.
    pub fn new(i: u32, j: u32) -> Self {
        PairSlot {
            i,
            j,
            spring: 0.0,
            normal: Vector::zeros(),
            point: Vector::zeros(),
            chord: [Vector::zeros(); 2],
            overlap: 0.0,
            touching: false,
            sliding: false,
            contained: false,
            four_crossings: false,
            force: Vector::zeros(),
            torque_i: 0.0,
            torque_j: 0.0,
        }
    }

    /// The pair's key, `(i, j)`.
    #[inline]
    pub fn key(&self) -> (u32, u32) {
        (self.i, self.j)
    }

    fn release(&mut self) {
        self.spring = 0.0;
        self.overlap = 0.0;
        self.touching = false;
        self.sliding = false;
        self.four_crossings = false;
        self.force = Vector::zeros();
        self.torque_i = 0.0;
        self.torque_j = 0.0;
    }

    /// The tangential spring as a world-frame force on `i` [N].
    pub fn spring_on_i(&self) -> Vector {
        -perp(self.normal) * self.spring
    }
}

/// What evaluating a pair needs to read.
#[derive(Debug, Clone, Copy)]
pub struct PairContext<'a> {
    /// The grains: positions at the end of the step, `velocity`/`omega` at the half
    /// step, `acceleration`/`angular_acceleration` at the start of the step.
    pub particles: &'a Particles,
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
}

/// The geometry of a pair where the grains are now, by `method`; an ellipse pair that
/// touched at the last evaluation warm-starts from its chord (chord method; it keeps
/// the new one) or its normal (Perram–Wertheim).
#[inline]
pub fn geometry(
    slot: &mut PairSlot,
    p: &Particles,
    walls: &[Wall],
    method: ContactMethod,
) -> Proximity {
    let (i, j, n) = (slot.i as usize, slot.j as usize, p.len());
    // A disk with a wall or a disk: the closed forms, without building the shapes.
    if p.shape[i] == ShapeKind::Disk {
        let disk = |k: usize| Disk {
            center: p.position[k],
            r: p.semi_axes[k][0],
        };
        if j >= n {
            return disk_wall(&disk(i), &walls[j - n]);
        }
        if p.shape[j] == ShapeKind::Disk {
            return disk_disk(&disk(i), &disk(j));
        }
    }
    let other = if j >= n {
        Shape::Wall(walls[j - n])
    } else {
        p.shape(j)
    };
    let warm = slot.touching.then_some(Warm {
        chord: &slot.chord,
        normal: slot.normal,
    });
    match shape_contact_by(&p.shape(i), &other, method, warm) {
        Some(Proximity::Touching(c)) => {
            if let Some(chord) = c.chord {
                slot.chord = chord;
            }
            slot.four_crossings = c.crossings == 4;
            Proximity::Touching(c.contact)
        }
        Some(Proximity::Contained) => Proximity::Contained,
        // A pair is never two walls, so `None` does not occur.
        Some(Proximity::Separated) | None => Proximity::Separated,
    }
}

/// Evaluates the pair at the end of a step: contact geometry at the new positions,
/// then the law (`law/`), leaving the force and torques in the slot.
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
#[inline]
pub fn evaluate(slot: &mut PairSlot, cx: &PairContext) {
    let p = cx.particles;
    let (i, j, n) = (slot.i as usize, slot.j as usize, p.len());
    let c: Contact = match geometry(slot, p, cx.walls, cx.method) {
        Proximity::Touching(c) => c,
        Proximity::Separated => return slot.release(),
        Proximity::Contained => {
            slot.contained = true;
            return slot.release();
        }
    };
    let wall = j >= n;
    let m_j = if wall {
        cx.wall_material[j - n]
    } else {
        p.material[j]
    };
    let law = &cx.laws[p.material[i] as usize * cx.materials + m_j as usize];
    let (dt, half) = (cx.dt, 0.5 * cx.dt);

    // Predicted end-of-step velocity of body k's material point at `x`.
    let predicted = |k: usize, x: Vector| -> Vector {
        let v = p.velocity[k] + p.acceleration[k] * half;
        let w = p.omega[k] + p.angular_acceleration[k] * half;
        v + perp(x - p.position[k]) * w
    };
    // Half-step velocity of body k's material point at `x` (half-step positions).
    let midstep = |k: usize, x: Vector| -> Vector {
        let center = p.position[k] - p.velocity[k] * half;
        p.velocity[k] + perp(x - center) * p.omega[k]
    };

    let vrel = if wall {
        -predicted(i, c.point)
    } else {
        predicted(j, c.point) - predicted(i, c.point)
    };
    let t = perp(c.normal);
    let slip = if cx.advance && slot.touching {
        let x = 0.5 * (slot.point + c.point);
        let sum = slot.normal + c.normal;
        let t_mid = perp(sum / sum.norm());
        let v = if wall {
            -midstep(i, x)
        } else {
            midstep(j, x) - midstep(i, x)
        };
        dt * v.dot(&t_mid)
    } else {
        0.0
    };
    if !slot.touching {
        slot.spring = 0.0;
    }
    let f = law.force(
        c.overlap,
        -vrel.dot(&c.normal),
        slip,
        vrel.dot(&t),
        &mut slot.spring,
    );
    let force = c.normal * f.normal + t * f.tangential;
    slot.force = force;
    slot.torque_i = -cross(c.point - p.position[i], force);
    slot.torque_j = if wall {
        0.0
    } else {
        cross(c.point - p.position[j], force)
    };
    slot.normal = c.normal;
    slot.point = c.point;
    slot.overlap = c.overlap;
    slot.touching = true;
    slot.sliding = f.sliding;
}

/// Each grain's pairs in pair order, as a compressed sparse row list, so that the
/// forces can be summed per grain (in parallel over grains) in the same order as a sum
/// over the pairs in order would add them.
#[derive(Debug, Clone, Default)]
pub struct Incidence {
    /// Grain `k`'s entries are `entries[start[k]..start[k + 1]]`.
    start: Vec<u32>,
    /// `2 q` where the grain is pair `q`'s `i`, `2 q + 1` where it is its `j`.
    entries: Vec<u32>,
    fill: Vec<u32>,
    /// Whether the pairs changed since the last build.
    stale: bool,
}

impl Incidence {
    /// Marks the list out of date (the pairs were rebuilt).
    pub fn invalidate(&mut self) {
        self.stale = true;
    }

    /// Whether the list must be rebuilt before use.
    pub fn is_stale(&self) -> bool {
        self.stale || self.start.is_empty()
    }

    /// The incidence of `slots` on `n` grains.
    pub fn build(&mut self, slots: &[PairSlot], n: usize) {
        self.stale = false;
        self.start.clear();
        self.start.resize(n + 1, 0);
        for s in slots {
            self.start[s.i as usize + 1] += 1;
            if (s.j as usize) < n {
                self.start[s.j as usize + 1] += 1;
            }
        }
        for k in 0..n {
            self.start[k + 1] += self.start[k];
        }
        self.fill.clear();
        self.fill.extend_from_slice(&self.start[..n]);
        self.entries.clear();
        self.entries.resize(self.start[n] as usize, 0);
        for (q, s) in slots.iter().enumerate() {
            let q = 2 * q as u32;
            let (i, j) = (s.i as usize, s.j as usize);
            self.entries[self.fill[i] as usize] = q;
            self.fill[i] += 1;
            if j < n {
                self.entries[self.fill[j] as usize] = q + 1;
                self.fill[j] += 1;
            }
        }
    }

    /// The contact force and torque on grain `k` summed over its touching pairs in
    /// pair order.
    #[inline]
    pub fn sum(&self, slots: &[PairSlot], k: usize) -> (Vector, Real) {
        let (mut force, mut torque) = (Vector::zeros(), 0.0);
        let range = self.start[k] as usize..self.start[k + 1] as usize;
        for &e in &self.entries[range] {
            let s = &slots[(e >> 1) as usize];
            if !s.touching {
                continue;
            }
            if e & 1 == 0 {
                force -= s.force;
                torque += s.torque_i;
            } else {
                force += s.force;
                torque += s.torque_j;
            }
        }
        (force, torque)
    }
}

/// Rebuilds `slots` for the sorted `keys`, carrying each surviving pair's history over
/// (a merge of two sorted lists; no hashing, so the order is fixed). `scratch` is
/// reused storage.
pub fn merge(slots: &mut Vec<PairSlot>, keys: &[(u32, u32)], scratch: &mut Vec<PairSlot>) {
    scratch.clear();
    let mut old = slots.iter().peekable();
    for &(i, j) in keys {
        while old.peek().is_some_and(|s| s.key() < (i, j)) {
            old.next();
        }
        match old.peek() {
            Some(s) if s.key() == (i, j) => scratch.push(**s),
            _ => scratch.push(PairSlot::new(i, j)),
        }
    }
    std::mem::swap(slots, scratch);
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn merge_keeps_history_of_surviving_pairs() {
        let mut slots: Vec<PairSlot> = [(0, 1), (0, 3), (2, 5)]
            .iter()
            .map(|&(i, j)| {
                let mut s = PairSlot::new(i, j);
                s.spring = (i * 10 + j) as Real;
                s
            })
            .collect();
        let mut scratch = Vec::new();
        merge(&mut slots, &[(0, 3), (1, 2), (2, 5), (4, 6)], &mut scratch);
        let springs: Vec<(u32, u32, Real)> = slots.iter().map(|s| (s.i, s.j, s.spring)).collect();
        assert_eq!(
            springs,
            vec![(0, 3, 3.0), (1, 2, 0.0), (2, 5, 25.0), (4, 6, 0.0)]
        );
    }
}
