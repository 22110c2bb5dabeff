//! The incidence of the pairs on the grains, for summing the pairs' forces per grain.

use super::{PairForce, PairSlot};
use crate::math::{Real, Vector};

/// Each grain's pairs in pair order, so that the forces can be summed per grain (in
/// parallel over grains) in the same order as a sum over the pairs in order adds them:
/// grain `k` is the `j` of pairs `(i', k)`, `i' < k`, which come before the pairs
/// `(k, j')` it is the `i` of, and those are contiguous (the pairs are sorted).
#[derive(Debug, Clone, Default)]
pub struct Incidence {
    /// The pairs grain `k` is the `i` of are `rows[k]..rows[k + 1]`.
    rows: Vec<u32>,
    /// The pairs grain `k` is the `j` of are `columns[start[k]..start[k + 1]]`.
    start: Vec<u32>,
    /// Pair indices, by grain `j`, ascending.
    columns: Vec<u32>,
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
        for v in [&mut self.rows, &mut self.start] {
            v.clear();
            v.resize(n + 1, 0);
        }
        for s in slots {
            self.rows[s.i as usize + 1] += 1;
            if (s.j as usize) < n {
                self.start[s.j as usize + 1] += 1;
            }
        }
        for k in 0..n {
            self.rows[k + 1] += self.rows[k];
            self.start[k + 1] += self.start[k];
        }
        self.fill.clear();
        self.fill.extend_from_slice(&self.start[..n]);
        self.columns.clear();
        self.columns.resize(self.start[n] as usize, 0);
        for (q, s) in slots.iter().enumerate() {
            let j = s.j as usize;
            if j < n {
                self.columns[self.fill[j] as usize] = q as u32;
                self.fill[j] += 1;
            }
        }
    }

    /// The contact force and torque on each grain of `base..base + force.len()`, summed
    /// from the pairs' `forces` in pair order into `force` and `torque` (the grains'
    /// chunks of the sums): `+force` and `torque[1]` of each pair the grain is the `j`
    /// of, then `-force` and `torque[0]` of each pair it is the `i` of. Every pair is
    /// added without a test: one that does not touch gives zeros, and adding a zero
    /// leaves the sum bit for bit as [`evaluate_all`] has it (a sum that starts at +0
    /// never becomes -0, and `x + 0 = x` otherwise).
    ///
    /// NOTE: one loop over the chunk's grains before its kick, not a sum per grain in
    /// the kick's loop: here the lists' bounds run through registers from one grain to
    /// the next, where the kick's loop, short of registers, reloaded the lists' fields
    /// for each grain.
    ///
    /// [`evaluate_all`]: super::evaluate_all
    pub fn sums(
        &self,
        forces: &[PairForce],
        base: usize,
        force: &mut [Vector],
        torque: &mut [Real],
    ) {
        let len = force.len();
        let torque = &mut torque[..len];
        let (start, rows) = (
            &self.start[base..=base + len],
            &self.rows[base..=base + len],
        );
        for k in 0..len {
            let (mut sum, mut moment) = (Vector::zeros(), 0.0);
            for &q in &self.columns[start[k] as usize..start[k + 1] as usize] {
                let f = &forces[q as usize];
                sum += f.force;
                moment += f.torque[1];
            }
            for f in &forces[rows[k] as usize..rows[k + 1] as usize] {
                sum -= f.force;
                moment += f.torque[0];
            }
            force[k] = sum;
            torque[k] = moment;
        }
    }
}
