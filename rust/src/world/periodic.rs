//! A box periodic along x (docs/design.md, "Periodic boundaries"): the grains live in
//! `[x0, x0 + length)`, a pair near the seam is evaluated with its second grain's
//! image (`PairSlot::image`), and a grain that has left the box is wrapped back in
//! when the candidate list is rebuilt. Displacements stay unwrapped: a wrap moves the
//! grain's reference position with it.

use super::spec::SceneSpec;
use super::{World, SKIN_FRACTION};
use crate::broadphase::Bodies;
use crate::contact::ContactMethod;
use crate::error::DeemError;
use crate::math::{Real, Vector};
use crate::shape::ShapeKind;

/// The box `[x0, x0 + length)`, periodic along x.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Periodic {
    /// Left edge of the box [m].
    pub x0: Real,
    /// Length of the box [m].
    pub length: Real,
}

impl Periodic {
    /// The box's rules in `spec`: a finite edge, a length more than twice the reach
    /// of any pair (so that one image of a grain at most is near another, and no grain
    /// meets its own image), walls along x only, and with a continuation the
    /// positions of the last build.
    pub fn validate(&self, spec: &SceneSpec) -> Result<(), DeemError> {
        if !self.x0.is_finite() {
            return Err(DeemError::invalid("periodic.x0", "must be finite", self.x0));
        }
        let r_max = (spec.particles.iter())
            .map(|p| p.semi_axes[0].max(p.semi_axes[1]))
            .fold(0.0, Real::max);
        let least = 2.0 * (2.0 + SKIN_FRACTION) * r_max;
        if !(self.length.is_finite() && self.length > least) {
            return Err(DeemError::invalid(
                "periodic.length",
                &format!(
                    "must be finite and > {least} (twice the reach of two of the largest \
                     grains, bounding radius {r_max}, and the broadphase's skin)"
                ),
                self.length,
            ));
        }
        for (k, w) in spec.walls.iter().enumerate() {
            if w.normal.x != 0.0 {
                return Err(DeemError::invalid(
                    &format!("walls[{k}].normal[0]"),
                    "must be 0 in a box periodic along x (a wall must run along the seam's \
                     axis)",
                    w.normal.x,
                ));
            }
        }
        let Some(r) = &spec.continuation else {
            return Ok(());
        };
        let Some(at) = &r.built_at else {
            return Err(DeemError::invalid(
                "periodic_built_at",
                "must be given with the continuation of a periodic scene",
                "none",
            ));
        };
        if at.len() != spec.particles.len() {
            return Err(DeemError::invalid(
                "periodic_built_at",
                &format!("must have one row per particle ({})", spec.particles.len()),
                format!("{} rows", at.len()),
            ));
        }
        for (k, p) in at.iter().enumerate() {
            if !(p.y.is_finite() && p.x >= self.x0 && p.x < self.x0 + self.length) {
                return Err(DeemError::invalid(
                    &format!("periodic_built_at[{k}]"),
                    &format!(
                        "must be finite and inside the box [{}, {})",
                        self.x0,
                        self.x0 + self.length
                    ),
                    format!("({}, {})", p.x, p.y),
                ));
            }
        }
        Ok(())
    }

    /// How many box lengths `x` lies to the right of the box (0 inside it).
    #[inline]
    fn boxes(&self, x: Real) -> Real {
        ((x - self.x0) / self.length).floor()
    }
}

/// What a periodic world keeps beyond its box.
#[derive(Debug, Clone)]
pub(super) struct Seam {
    /// The box.
    pub cell: Periodic,
    /// The positions to build the first candidate list at (a continuation's
    /// `built_at`), taken by the first build.
    pub start: Option<Vec<Vector>>,
    /// Scratch: each candidate's image, and each grain's wrap [m].
    images: Vec<i8>,
    wraps: Vec<Real>,
}

impl Seam {
    /// The seam of `spec`'s box, if it has one.
    pub fn of(spec: &SceneSpec) -> Option<Self> {
        spec.periodic.map(|cell| Seam {
            cell,
            start: spec.continuation.as_ref().and_then(|r| r.built_at.clone()),
            images: Vec::new(),
            wraps: Vec::new(),
        })
    }
}

impl World {
    /// The periodic form of `rebuild_pairs`: every grain outside the box (at the start
    /// of a fresh scene any grain, later the free grains as they move) is wrapped back in, with its
    /// reference position and its pairs' last contact points and chords (which are
    /// taken near the first grain, `i`); the candidates are then listed with their
    /// images. A continuation's first build is at the positions its run last built at,
    /// so that later wraps come at the same steps as in the run it continues.
    pub(super) fn rebuild_periodic(&mut self) {
        let mut seam = self.seam.take().expect("a periodic world");
        let cell = seam.cell;
        let p = &mut self.particles;
        let start = seam.start.take();
        if start.is_none() {
            seam.wraps.clear();
            seam.wraps.resize(p.len(), 0.0);
            let mut any = false;
            for k in 0..p.len() {
                let boxes = cell.boxes(p.position[k].x);
                if boxes == 0.0 {
                    continue;
                }
                let d = boxes * cell.length;
                seam.wraps[k] = d;
                any = true;
                p.position[k].x -= d;
                p.reference_position[k].x -= d;
                if p.any_ellipse {
                    p.ellipse[k].center = p.position[k];
                }
                self.grains[k].position = p.position[k];
            }
            if any {
                // The history of the pairs that touch (a released slot's is never read):
                // the point, and an ellipse pair's chord if the chord method keeps one.
                let chords = self.contact_method == ContactMethod::Chord;
                let ellipse = |k: usize| k < p.len() && p.shape[k] == ShapeKind::Ellipse;
                for (q, slot) in self.pairs.iter_mut().enumerate() {
                    let (i, j) = (slot.i as usize, slot.j as usize);
                    let d = seam.wraps[i];
                    if d != 0.0 && slot.touching {
                        slot.point.x -= d;
                        if chords && j < p.len() && (ellipse(i) || ellipse(j)) {
                            let history = self.chords.get_mut(q).expect("an ellipse pair's");
                            for c in &mut history.chord {
                                c.x -= d;
                            }
                        }
                    }
                }
            }
        }
        let p = &self.particles;
        let bodies = Bodies {
            position: start.as_deref().unwrap_or(&p.position),
            radius: &p.bounding_radius,
            bonded: &p.bonded,
        };
        let boxed = (cell.x0, cell.length);
        (self.grid).build_periodic(
            &bodies,
            &self.walls,
            boxed,
            &mut self.keys,
            &mut seam.images,
        );
        self.rebuilds += 1;
        if !self.rolling.is_empty() {
            let (springs, scratch) = (&mut self.rolling_springs, &mut self.rolling_scratch);
            super::pairs::carry(&self.pairs, springs, &self.keys, scratch);
        }
        self.chords.merge(&mut self.pairs, &self.keys);
        for (slot, &image) in self.pairs.iter_mut().zip(&seam.images) {
            slot.image = image;
        }
        self.incidence.invalidate();
        self.seam = Some(seam);
    }

    /// The positions the candidate list was last built at (a periodic scene's
    /// continuation carries them, `Continuation::built_at`).
    pub fn built_at(&self) -> &[Vector] {
        self.grid.built_at()
    }
}
