//! Any pair of shapes: one enum over the shapes and one function that picks the kernel.

use super::{
    disk_disk, disk_ellipse, disk_wall, ellipse_disk, ellipse_ellipse, ellipse_wall,
    perram_wertheim, Contact, ContactMethod, EllipseContact, Proximity,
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

/// `Proximity` with its contact converted (and, for a wall listed first, its normal
/// flipped so that it still points from the first shape to the second).
#[inline]
fn convert<C: Into<AnyContact>>(res: Proximity<C>, flip: bool) -> Proximity<AnyContact> {
    match res {
        Proximity::Separated => Proximity::Separated,
        Proximity::Contained => Proximity::Contained,
        Proximity::Touching(c) => {
            let mut c = c.into();
            if flip {
                c.contact.normal = -c.contact.normal;
            }
            Proximity::Touching(c)
        }
    }
}

/// Contact of `p` and `q` (in this order) by the kernel for their kinds; `None` for a
/// pair of two walls, which has no contact.
pub fn shape_contact(p: &Shape, q: &Shape) -> Option<Proximity<AnyContact>> {
    shape_contact_warm(p, q, None)
}

/// What a pair's contact at the previous step leaves for the next solve to start from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Warm<'a> {
    /// The chord (the chord method's warm start, see [`ellipse_ellipse`]).
    pub chord: &'a [Vector; 2],
    /// The normal (Perram–Wertheim's warm start, see [`perram_wertheim`]).
    pub normal: Vector,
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
/// `method`, warm-started from `warm`; disk–disk and wall pairs use their closed forms.
#[inline]
pub fn shape_contact_by(
    p: &Shape,
    q: &Shape,
    method: ContactMethod,
    warm: Option<Warm>,
) -> Option<Proximity<AnyContact>> {
    use Shape::{Disk as D, Ellipse as E, Wall as W};
    if method == ContactMethod::PerramWertheim {
        let normal = warm.map(|w| w.normal);
        let pw = |a: &Ellipse, b: &Ellipse| Some(convert(perram_wertheim(a, b, normal), false));
        match (p, q) {
            (E(a), E(b)) => return pw(a, b),
            (E(a), D(b)) => return pw(a, &b.as_ellipse()),
            (D(a), E(b)) => return pw(&a.as_ellipse(), b),
            _ => {}
        }
    }
    let chord = warm.map(|w| w.chord);
    Some(match (p, q) {
        (E(a), E(b)) => convert(ellipse_ellipse(a, b, chord), false),
        (E(a), D(b)) => convert(ellipse_disk(a, b, chord), false),
        (D(a), E(b)) => convert(disk_ellipse(a, b, chord), false),
        (D(a), D(b)) => convert(disk_disk(a, b), false),
        (E(a), W(w)) => convert(ellipse_wall(a, w), false),
        (W(w), E(a)) => convert(ellipse_wall(a, w), true),
        (D(a), W(w)) => convert(disk_wall(a, w), false),
        (W(w), D(a)) => convert(disk_wall(a, w), true),
        (W(_), W(_)) => return None,
    })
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
