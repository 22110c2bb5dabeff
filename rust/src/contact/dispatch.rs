//! Any pair of shapes: the one place that picks a pair's kernel by the kinds of its two
//! sides ([`pair_contact`]), for the pair loop (shapes read in place) and for one enum
//! over the shapes ([`Shape`], [`shape_contact_by`]).

use super::{
    disk_disk_levers, disk_wall, ellipse_ellipse, ellipse_wall, perram_wertheim, Contact,
    ContactMethod, DiskLevers, EllipseContact, Proximity,
};
use crate::math::Vector;
use crate::shape::{Disk, Ellipse, Wall};

/// One of deem's shapes.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shape {
    /// An elliptical grain.
    Ellipse(Ellipse),
    /// A circular grain.
    Disk(Disk),
    /// An infinite straight wall.
    Wall(Wall),
}

impl Shape {
    /// The shape as a side of a pair (a disk's circle built when a kernel needs it).
    fn side(&self) -> Side<'_> {
        match self {
            Shape::Ellipse(e) => Side::Ellipse(e),
            Shape::Disk(d) => Side::Disk(*d, None),
            Shape::Wall(w) => Side::Wall(w),
        }
    }
}

/// One side of a pair as the kernels read it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Side<'a> {
    /// A disk, with the circle the ellipse methods take it as ([`Disk::as_ellipse`]) if
    /// the caller keeps one (the pair loop reads it in place: NOTE, an `Ellipse`
    /// assembled per pair is stored piecewise and read back by the kernels in 16-byte
    /// loads, which cannot be forwarded from those stores and stall), `None` to build it.
    Disk(Disk, Option<&'a Ellipse>),
    /// An ellipse.
    Ellipse(&'a Ellipse),
    /// A wall.
    Wall(&'a Wall),
}

/// What a caller of [`pair_contact`] does with each kind of finding: the dispatcher
/// picks the pair's kernel and hands what it found to the method for its kind, so that
/// the caller's response is compiled once for each kind, with the kernel's results in
/// registers.
pub trait Response {
    /// What the response gives.
    type Out;
    /// Where a solve of a pair of two ellipses (or an ellipse and a disk) starts from:
    /// the pair's contact at the previous step, if any (asked only of such a pair).
    fn warm(&self) -> Option<Warm<'_>>;
    /// Two disks, in closed form, with the lever arms and the center line.
    fn disks(self, proximity: Proximity, levers: DiskLevers) -> Self::Out;
    /// A disk and a wall, in closed form.
    fn disk_wall(self, proximity: Proximity) -> Self::Out;
    /// A pair with an ellipse: with a wall in closed form, with an ellipse or a disk by
    /// the scene's [`ContactMethod`].
    fn ellipse(self, proximity: Proximity<AnyContact>) -> Self::Out;
}

/// The response of [`shape_contact_by`]: the contact of any kind (from `warm`).
struct AnyKind<'a>(Option<Warm<'a>>);

impl Response for AnyKind<'_> {
    type Out = Proximity<AnyContact>;

    fn warm(&self) -> Option<Warm<'_>> {
        self.0
    }

    fn disks(self, proximity: Proximity, _: DiskLevers) -> Self::Out {
        proximity.map(AnyContact::from)
    }

    fn disk_wall(self, proximity: Proximity) -> Self::Out {
        proximity.map(AnyContact::from)
    }

    fn ellipse(self, proximity: Proximity<AnyContact>) -> Self::Out {
        proximity
    }
}

/// A contact of any pair, with the chord and crossing count when the chord method
/// (a pair of two ellipses, or an ellipse and a disk) found it; Perram–Wertheim and
/// the closed forms have neither.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnyContact {
    /// Overlap, normal (from the first shape to the second) and point.
    pub contact: Contact,
    /// The two boundary intersections (see [`EllipseContact::chord`]), if any.
    pub chord: Option<[Vector; 2]>,
    /// Boundary crossings found by the chord method; 0 for closed-form pairs.
    pub crossings: u8,
}

impl From<Contact> for AnyContact {
    fn from(contact: Contact) -> Self {
        AnyContact {
            contact,
            chord: None,
            crossings: 0,
        }
    }
}

impl From<EllipseContact> for AnyContact {
    fn from(c: EllipseContact) -> Self {
        AnyContact {
            contact: c.contact,
            chord: Some(c.chord),
            crossings: c.crossings,
        }
    }
}

/// What a pair's contact at the previous step leaves for the next solve to start from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Warm<'a> {
    /// The chord (the chord method's warm start, see [`ellipse_ellipse`]).
    pub chord: &'a [Vector; 2],
    /// The normal (Perram–Wertheim's warm start, see [`perram_wertheim`]).
    pub normal: Vector,
}

/// The contact of a wall listed first: the second shape's, its normal flipped so that
/// it still points from the first shape to the second.
#[inline(always)]
fn wall_first(c: Contact) -> Contact {
    Contact {
        normal: -c.normal,
        ..c
    }
}

/// Contact of sides `p` and `q` (in this order) by the kernel for their kinds, handed
/// to `response`; `None` for a pair of two walls: disk–disk and wall pairs in closed
/// form, pairs of two ellipses or an ellipse and a disk by `method`, warm-started from
/// [`Response::warm`].
#[inline(always)]
pub fn pair_contact<R: Response>(
    p: Side,
    q: Side,
    method: ContactMethod,
    response: R,
) -> Option<R::Out> {
    use Side::{Disk as D, Ellipse as E, Wall as W};
    Some(match (p, q) {
        (D(a, _), D(b, _)) => {
            let (proximity, levers) = disk_disk_levers(&a, &b);
            response.disks(proximity, levers)
        }
        (D(a, _), W(w)) => response.disk_wall(disk_wall(&a, w)),
        (W(w), D(a, _)) => response.disk_wall(disk_wall(&a, w).map(wall_first)),
        (W(_), W(_)) => return None,
        (E(a), q) => {
            let found = with_ellipse(a, q, false, method, response.warm());
            response.ellipse(found)
        }
        (p, E(b)) => {
            let found = with_ellipse(b, p, true, method, response.warm());
            response.ellipse(found)
        }
    })
}

/// The contact of ellipse `e` and `other`, listed in this order unless `swapped`: with
/// a wall in closed form, with an ellipse or a disk (as its circle, the caller's if it
/// keeps one, else built) by `method`, warm-started from `warm`.
/// NOTE: inlined, with the kernels' cheap rejections, into each call of the dispatcher,
/// so that the pair loop of a scene with ellipses runs them in its own registers and,
/// in its AVX copy, as AVX instructions, and takes their results without a store; a
/// scene of disks compiles no call of it. Out of line (until 22 Dec 2026) it cost the
/// 5,000-ellipse pile 9 % more instructions by the chord method and 12 % more by
/// Perram–Wertheim (docs/performance.md, "Ellipse pairs").
#[inline(always)]
fn with_ellipse(
    e: &Ellipse,
    other: Side,
    swapped: bool,
    method: ContactMethod,
    warm: Option<Warm>,
) -> Proximity<AnyContact> {
    let built;
    let o = match other {
        Side::Wall(w) => {
            let c = ellipse_wall(e, w);
            return c.map(|c| if swapped { wall_first(c) } else { c }.into());
        }
        Side::Ellipse(o) => o,
        Side::Disk(_, Some(circle)) => circle,
        Side::Disk(d, None) => {
            built = d.as_ellipse();
            &built
        }
    };
    let (p, q) = if swapped { (o, e) } else { (e, o) };
    ellipses(p, q, method, warm)
}

/// Two ellipses (a disk as its circle) by `method`, warm-started from `warm`.
#[inline(always)]
fn ellipses(
    p: &Ellipse,
    q: &Ellipse,
    method: ContactMethod,
    warm: Option<Warm>,
) -> Proximity<AnyContact> {
    match method {
        ContactMethod::PerramWertheim => {
            perram_wertheim(p, q, warm.map(|w| w.normal)).map(AnyContact::from)
        }
        ContactMethod::Chord => ellipse_ellipse(p, q, warm.map(|w| w.chord)).map(AnyContact::from),
    }
}

/// Contact of `p` and `q` (in this order) by the kernel for their kinds; `None` for a
/// pair of two walls, which has no contact.
pub fn shape_contact(p: &Shape, q: &Shape) -> Option<Proximity<AnyContact>> {
    shape_contact_warm(p, q, None)
}

/// [`shape_contact`] by the chord method, warm-started from `warm`, the pair's chord
/// at the previous step (see [`ellipse_ellipse`]); closed-form pairs ignore it.
#[inline]
pub fn shape_contact_warm(
    p: &Shape,
    q: &Shape,
    warm: Option<&[Vector; 2]>,
) -> Option<Proximity<AnyContact>> {
    let warm = warm.map(|chord| Warm {
        chord,
        normal: Vector::zeros(),
    });
    shape_contact_by(p, q, ContactMethod::Chord, warm)
}

/// [`shape_contact`] with pairs of two ellipses, or an ellipse and a disk, solved by
/// `method`, warm-started from `warm` ([`pair_contact`]).
#[inline]
pub fn shape_contact_by(
    p: &Shape,
    q: &Shape,
    method: ContactMethod,
    warm: Option<Warm>,
) -> Option<Proximity<AnyContact>> {
    pair_contact(p.side(), q.side(), method, AnyKind(warm))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wall_first_flips_the_normal_only() {
        let w = Wall::new(Vector::zeros(), Vector::new(0.0, 1.0)).unwrap();
        let d = Disk::new(Vector::new(0.0, 0.5), 1.0).unwrap();
        let fwd = shape_contact(&Shape::Disk(d), &Shape::Wall(w)).unwrap();
        let back = shape_contact(&Shape::Wall(w), &Shape::Disk(d)).unwrap();
        let (f, b) = (fwd.contact().unwrap(), back.contact().unwrap());
        assert_eq!(f.contact.normal, -b.contact.normal);
        assert_eq!(f.contact.point, b.contact.point);
        assert_eq!(f.contact.overlap, b.contact.overlap);
        assert_eq!(shape_contact(&Shape::Wall(w), &Shape::Wall(w)), None);
    }

    #[test]
    fn the_method_applies_to_ellipse_pairs_only() {
        let pw = ContactMethod::PerramWertheim;
        let e = Shape::Ellipse(Ellipse::new(Vector::zeros(), 2.0, 1.0, 0.3).unwrap());
        let d = Shape::Disk(Disk::new(Vector::new(0.5, 1.6), 1.0).unwrap());
        let d2 = Shape::Disk(Disk::new(Vector::new(0.5, -1.6), 0.8).unwrap());
        let w = Shape::Wall(Wall::new(Vector::new(0.0, -0.9), Vector::new(0.0, 1.0)).unwrap());
        for (a, b) in [(&e, &d), (&d, &e)] {
            let c = shape_contact_by(a, b, pw, None).unwrap().contact().unwrap();
            assert_eq!(c.chord, None);
            assert_eq!(c.crossings, 0);
        }
        for (a, b) in [(&d, &d2), (&e, &w), (&w, &d)] {
            assert_eq!(shape_contact_by(a, b, pw, None), shape_contact(a, b));
        }
    }
}
