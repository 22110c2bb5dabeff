//! Contact detection: one kernel per pair of shapes, each a free function of the
//! two shapes in argument order.
//!
//! Conventions (docs/design.md section 2), stated once here:
//! - `overlap > 0` means the shapes touch; it is the overlap of the two shapes'
//!   projections onto `normal`.
//! - `normal` is a unit vector pointing from the first argument to the second
//!   (for a wall, from the particle into the wall, i.e. minus the wall's normal).
//! - `point` is the contact point in world coordinates: for the chord method the
//!   midpoint of the chord between the two boundary intersections; for
//!   Perram–Wertheim where the two shapes, scaled about their centers, just touch.
//! - One shape wholly inside the other is `Contained`, never a contact.
//!
//! Pairs of two ellipses (or an ellipse and a disk) go through the scene's
//! [`ContactMethod`]; disk–disk and wall pairs always use their closed forms.

mod disk_disk;
mod disk_wall;
mod dispatch;
mod ellipse_ellipse;
mod ellipse_wall;
mod perram_wertheim;
mod quartic;

pub use disk_disk::{disk_disk, disk_disk_levers, DiskLevers};
pub use disk_wall::disk_wall;
pub use dispatch::{
    pair_contact, shape_contact, shape_contact_by, shape_contact_warm, AnyContact, Response, Shape,
    Side, Warm,
};
pub use ellipse_ellipse::{ellipse_ellipse, EllipseContact};
pub use ellipse_wall::ellipse_wall;
pub use perram_wertheim::perram_wertheim;

use crate::math::{Real, Vector};
#[cfg(test)]
use crate::shape::Ellipse;

/// `q`'s shape placed along the unit vector `u` from `p`'s center, at `fraction` of the
/// two supports' sum along `u` (1: just touching along the center line, less: crossed);
/// the tests' random pairs near contact.
#[cfg(test)]
pub(crate) fn placed(p: &Ellipse, q: &Ellipse, u: Vector, fraction: Real) -> Ellipse {
    let reach = p.support(u) + q.support(u);
    Ellipse::new_unchecked(p.center + u * (reach * fraction), q.a, q.b, q.axis)
}

/// A contact between two shapes (see the module doc for the conventions).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Contact {
    /// Overlap depth along `normal` [m], >= 0.
    pub overlap: Real,
    /// Unit normal from the first shape to the second.
    pub normal: Vector,
    /// Contact point, world coordinates [m].
    pub point: Vector,
}

/// How a pair of two ellipses (or an ellipse and a disk) is solved
/// (docs/geometry.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ContactMethod {
    /// The paper's chord method: the normal is perpendicular to the chord through the
    /// two boundary intersections ([`ellipse_ellipse`]).
    #[default]
    Chord,
    /// The Perram–Wertheim contact function: the normal is the common normal of the
    /// two ellipses scaled about their centers until they just touch
    /// ([`perram_wertheim`]).
    PerramWertheim,
}

impl ContactMethod {
    /// The method's name in scene files and the Python API.
    pub fn name(self) -> &'static str {
        match self {
            ContactMethod::Chord => "chord",
            ContactMethod::PerramWertheim => "perram-wertheim",
        }
    }

    /// The method of a name, `None` for an unknown one.
    pub fn from_name(name: &str) -> Option<Self> {
        [ContactMethod::Chord, ContactMethod::PerramWertheim]
            .into_iter()
            .find(|m| m.name() == name)
    }
}

/// What a pair test found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Proximity<C = Contact> {
    /// The shapes do not touch.
    Separated,
    /// The shapes touch or overlap.
    Touching(C),
    /// One shape lies wholly inside the other: a broken state, never a contact.
    Contained,
}

impl<C> Proximity<C> {
    /// The same finding with its contact converted by `f`.
    #[inline(always)]
    pub fn map<D>(self, f: impl FnOnce(C) -> D) -> Proximity<D> {
        match self {
            Proximity::Separated => Proximity::Separated,
            Proximity::Touching(c) => Proximity::Touching(f(c)),
            Proximity::Contained => Proximity::Contained,
        }
    }

    /// The contact, if the shapes touch.
    pub fn contact(self) -> Option<C> {
        match self {
            Proximity::Touching(c) => Some(c),
            _ => None,
        }
    }
}
