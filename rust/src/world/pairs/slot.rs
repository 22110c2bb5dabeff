//! The pair slots: one per candidate pair, holding the contact history (the tangential
//! spring, last step's normal and point) and this step's force, and their merge when the
//! candidate list is rebuilt. The chord of an ellipse pair, which only ellipse pairs
//! read, lives in a parallel array ([`Chords`]) so that the slots of a disk pile stay
//! small (the step streams over them: at 50,000 grains they no longer fit in cache),
//! kept only in a scene with an ellipse.

use crate::math::{perp, Real, Vector};
use std::iter::{repeat_n, Chain, RepeatN};
use std::ops::Index;
use std::slice;

/// One candidate pair `(i, j)`, `i < j`; `j >= n` is wall `j - n`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairSlot {
    /// First particle.
    pub i: u32,
    /// Second particle, or `n + wall`.
    pub j: u32,
    /// Tangential spring [N]: the force on `j` along `perp(normal)` (history).
    pub tangential_spring: Real,
    /// Contact normal at the last evaluation, from `i` to `j`.
    pub normal: Vector,
    /// Contact point at the last evaluation [m].
    pub point: Vector,
    /// Force on `j` at the contact point [N] (`-force` acts on `i`).
    pub force: Vector,
    /// Whether the pair touched at the last evaluation (the history is live).
    pub touching: bool,
    /// Whether the Coulomb cap held the tangential force at the last evaluation.
    pub sliding: bool,
    /// In a box periodic along x, the image of `j` the pair is evaluated with: `j`
    /// shifted by `image * Particles::period` (0 otherwise, and for a wall).
    pub image: i8,
}

/// The chord-method history of an ellipse pair (untouched for other pairs).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ChordHistory {
    /// The two boundary intersections at the last evaluation.
    pub chord: [Vector; 2],
    /// Whether the chord method found four boundary crossings at the last evaluation
    /// (an overlap far beyond a sane time step; the documented fallback chord is used).
    pub four_crossings: bool,
}

/// What the pair loop keeps of each pair's chord history: a [`ChordHistory`] in a
/// scene with an ellipse, nothing ([`NoChord`]) in one without. The pair loop is
/// compiled for each (`World::forces`), so that a disk pile's loop reads no history and
/// tests no grain's kind at run time.
pub trait History: Copy + Default + Send + Sync {
    /// Whether the scene may have an ellipse (`false`: every grain is a disk).
    const ELLIPSES: bool;

    /// The stored history, if any.
    fn stored(&self) -> Option<&ChordHistory>;

    /// The stored history to write, if any.
    fn stored_mut(&mut self) -> Option<&mut ChordHistory>;
}

impl History for ChordHistory {
    const ELLIPSES: bool = true;

    #[inline(always)]
    fn stored(&self) -> Option<&ChordHistory> {
        Some(self)
    }

    #[inline(always)]
    fn stored_mut(&mut self) -> Option<&mut ChordHistory> {
        Some(self)
    }
}

/// The history of a pair in a scene without ellipses: none (a zero-sized type, so that
/// an array of them, one per pair, takes no memory).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct NoChord;

impl History for NoChord {
    const ELLIPSES: bool = false;

    #[inline(always)]
    fn stored(&self) -> Option<&ChordHistory> {
        None
    }

    #[inline(always)]
    fn stored_mut(&mut self) -> Option<&mut ChordHistory> {
        None
    }
}

/// The chord history of each pair of `World::pairs`, stored only in a scene with an
/// ellipse (40 bytes a pair that a disk pair never reads or writes): without, every pair
/// reads the empty history ([`NONE`], `ChordHistory::default()`).
#[derive(Debug, Clone, Default)]
pub struct Chords {
    /// One per pair if `kept`, else empty.
    stored: Vec<ChordHistory>,
    /// One per pair if not `kept` (no memory), else empty.
    absent: Vec<NoChord>,
    /// Whether the histories are stored.
    kept: bool,
}

/// The empty history every pair reads when none is stored (a disk pair's always is).
static NONE: ChordHistory = ChordHistory {
    chord: [Vector::new(0.0, 0.0); 2],
    four_crossings: false,
};

/// The pairs' histories as the pair loop takes them ([`Chords::arrays_mut`]).
pub enum ChordsMut<'a> {
    /// One stored history per pair (a scene with an ellipse).
    Kept(&'a mut [ChordHistory]),
    /// None stored (a scene without ellipses).
    Absent(&'a mut [NoChord]),
}

impl Chords {
    /// No pairs yet; their histories stored if `kept` (a scene with an ellipse).
    pub fn new(kept: bool) -> Self {
        Chords {
            kept,
            ..Chords::default()
        }
    }

    /// The number of pairs.
    pub fn len(&self) -> usize {
        self.stored.len() + self.absent.len()
    }

    /// Whether there are no pairs.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Pair `q`'s history to write, `None` if none is stored.
    #[inline(always)]
    pub fn get_mut(&mut self, q: usize) -> Option<&mut ChordHistory> {
        self.stored.get_mut(q)
    }

    /// The histories, one per pair, for the pair loop.
    pub fn arrays_mut(&mut self) -> ChordsMut<'_> {
        if self.kept {
            ChordsMut::Kept(&mut self.stored)
        } else {
            ChordsMut::Absent(&mut self.absent)
        }
    }

    /// [`merge`] of the `slots` and these histories for the sorted `keys`.
    pub fn merge(&mut self, slots: &mut Vec<PairSlot>, keys: &[(u32, u32)]) {
        if self.kept {
            merge(slots, &mut self.stored, keys);
        } else {
            merge(slots, &mut self.absent, keys);
        }
    }

    /// Every pair's history, in pair order.
    pub fn iter(&self) -> <&Chords as IntoIterator>::IntoIter {
        self.into_iter()
    }
}

impl Index<usize> for Chords {
    type Output = ChordHistory;

    fn index(&self, q: usize) -> &ChordHistory {
        assert!(q < self.len(), "pair {q} of {}", self.len());
        self.stored.get(q).unwrap_or(&NONE)
    }
}

impl<'a> IntoIterator for &'a Chords {
    type Item = &'a ChordHistory;
    type IntoIter = Chain<slice::Iter<'a, ChordHistory>, RepeatN<&'a ChordHistory>>;

    fn into_iter(self) -> Self::IntoIter {
        let absent = repeat_n(&NONE, self.absent.len());
        self.stored.iter().chain(absent)
    }
}

impl PairSlot {
    /// A fresh slot with no history.
    pub fn new(i: u32, j: u32) -> Self {
        PairSlot {
            i,
            j,
            tangential_spring: 0.0,
            normal: Vector::zeros(),
            point: Vector::zeros(),
            force: Vector::zeros(),
            touching: false,
            sliding: false,
            image: 0,
        }
    }

    /// The pair's key, `(i, j)`.
    #[inline]
    pub fn key(&self) -> (u32, u32) {
        (self.i, self.j)
    }

    pub(super) fn release(&mut self) {
        self.tangential_spring = 0.0;
        self.touching = false;
        self.sliding = false;
        self.force = Vector::zeros();
    }

    /// The tangential spring as a world-frame force on `i` [N].
    pub fn spring_on_i(&self) -> Vector {
        -perp(self.normal) * self.tangential_spring
    }
}

/// Rebuilds `slots` and the array `chords` alongside them (the chord histories, or
/// [`NoChord`]s where none are stored) for the sorted `keys`, carrying each surviving pair's
/// history over (a merge of two sorted lists; no hashing, so the order is fixed). In
/// place, without a second copy of the slots: a forward pass packs the surviving slots
/// to the front (each moves down or stays), then a backward pass spreads them to their
/// new places, the new pairs in between (each survivor moves up or stays: its new index
/// counts the survivors and new pairs before it, at least its packed index), so neither
/// pass overwrites a slot it has yet to read.
pub fn merge<C: Copy + Default>(
    slots: &mut Vec<PairSlot>,
    chords: &mut Vec<C>,
    keys: &[(u32, u32)],
) {
    let mut kept = 0;
    let mut q = 0;
    for old in 0..slots.len() {
        let key = slots[old].key();
        while q < keys.len() && keys[q] < key {
            q += 1;
        }
        if q < keys.len() && keys[q] == key {
            slots[kept] = slots[old];
            chords[kept] = chords[old];
            kept += 1;
        }
    }
    // Exactly as many as needed: the lists are the step's largest arrays.
    let grow = keys.len().saturating_sub(slots.len());
    slots.reserve_exact(grow);
    chords.reserve_exact(grow);
    // (The survivors, at most `keys.len()`, are at the front: a shorter list cuts none.)
    slots.resize(keys.len(), PairSlot::new(0, 0));
    chords.resize(keys.len(), C::default());
    for q in (0..keys.len()).rev() {
        let (i, j) = keys[q];
        if kept > 0 && slots[kept - 1].key() == (i, j) {
            kept -= 1;
            slots[q] = slots[kept];
            chords[q] = chords[kept];
        } else {
            slots[q] = PairSlot::new(i, j);
            chords[q] = C::default();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_scene_without_stored_chords_reads_the_default_history() {
        let mut chords = Chords::new(false);
        let mut slots = Vec::new();
        chords.merge(&mut slots, &[(0, 1), (1, 2)]);
        assert_eq!(chords.len(), 2);
        assert_eq!(chords[1], ChordHistory::default());
        assert!(chords.iter().all(|h| *h == ChordHistory::default()));
    }

    #[test]
    fn merge_keeps_history_of_surviving_pairs() {
        let mut slots: Vec<PairSlot> = [(0, 1), (0, 3), (2, 5)]
            .iter()
            .map(|&(i, j)| {
                let mut s = PairSlot::new(i, j);
                s.tangential_spring = (i * 10 + j) as Real;
                s
            })
            .collect();
        let mut chords: Vec<ChordHistory> = slots
            .iter()
            .map(|s| ChordHistory {
                chord: [Vector::new(s.tangential_spring, 0.0); 2],
                four_crossings: false,
            })
            .collect();
        let keys = [(0, 3), (1, 2), (2, 5), (4, 6)];
        merge(&mut slots, &mut chords, &keys);
        let springs: Vec<(u32, u32, Real, Real)> = (slots.iter().zip(&chords))
            .map(|(s, c)| (s.i, s.j, s.tangential_spring, c.chord[1].x))
            .collect();
        assert_eq!(
            springs,
            vec![
                (0, 3, 3.0, 3.0),
                (1, 2, 0.0, 0.0),
                (2, 5, 25.0, 25.0),
                (4, 6, 0.0, 0.0)
            ]
        );
    }

    #[test]
    fn merge_in_place_equals_a_merge_into_new_lists() {
        // Random old and new sorted key sets, from all-new to all-kept, shorter and
        // longer: the in-place merge gives the lists a merge into fresh ones gives.
        let mut seed = 99u64;
        let mut next = move |m: u64| {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 33) % m
        };
        for case in 0..300 {
            let keep = next(4);
            let all: Vec<(u32, u32)> = (0..60).map(|k| (k / 6, k % 6 + 10)).collect();
            let old: Vec<(u32, u32)> = all.iter().copied().filter(|_| next(4) < keep).collect();
            let new: Vec<(u32, u32)> = all.iter().copied().filter(|_| next(4) < 2).collect();
            let mut slots: Vec<PairSlot> = old
                .iter()
                .map(|&(i, j)| {
                    let mut s = PairSlot::new(i, j);
                    s.tangential_spring = (100 * i + j) as Real;
                    s.touching = true;
                    s
                })
                .collect();
            let mut chords: Vec<ChordHistory> = slots
                .iter()
                .map(|s| ChordHistory {
                    chord: [Vector::new(s.tangential_spring, case as Real); 2],
                    four_crossings: s.i % 2 == 0,
                })
                .collect();
            let expected: Vec<(PairSlot, ChordHistory)> = new
                .iter()
                .map(|&key| match old.iter().position(|&k| k == key) {
                    Some(q) => (slots[q], chords[q]),
                    None => (PairSlot::new(key.0, key.1), ChordHistory::default()),
                })
                .collect();
            merge(&mut slots, &mut chords, &new);
            let merged: Vec<(PairSlot, ChordHistory)> = slots.into_iter().zip(chords).collect();
            assert_eq!(merged, expected, "case {case}: {old:?} -> {new:?}");
        }
    }
}
