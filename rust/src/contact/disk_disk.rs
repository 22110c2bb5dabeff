//! Disk–disk contact in closed form.

use super::{Contact, Proximity};
use crate::math::{Real, Vector};
use crate::shape::Disk;

/// Contact of disks `p` and `q`: `overlap = r_p + r_q - |c_q - c_p|`, normal along
/// the center line, point the midpoint of the common chord (the radical line), which
/// is what the ellipse chord method gives as both aspect ratios go to 1.
#[inline]
pub fn disk_disk(p: &Disk, q: &Disk) -> Proximity {
    disk_disk_levers(p, q).0
}

/// What [`disk_disk_levers`] gives besides the contact (zero unless the disks touch).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct DiskLevers {
    /// The lever arms of the contact point: its signed distances along the normal
    /// from `p`'s and from `q`'s center, `[x, x - dist]`. The point lies on the center
    /// line, so a rotation of either disk moves it along the tangent only, at its lever
    /// arm times the angular velocity.
    pub levers: [Real; 2],
    /// The center line `c_q - c_p` (`dist` times the normal).
    pub d: Vector,
    /// The distance of the centers `|c_q - c_p|`.
    pub dist: Real,
}

/// [`disk_disk`] with the lever arms and the center line ([`DiskLevers`]).
#[inline]
pub fn disk_disk_levers(p: &Disk, q: &Disk) -> (Proximity, DiskLevers) {
    let d = q.center - p.center;
    let dist2 = d.norm_squared();
    let reach = p.r + q.r;
    if dist2 >= reach * reach {
        return (Proximity::Separated, DiskLevers::default());
    }
    let dist = dist2.sqrt();
    // `min`/`max` by one comparison (the radii are never NaN; `f64::min` pays for NaN).
    let (small, large) = if p.r < q.r { (p.r, q.r) } else { (q.r, p.r) };
    if dist + small <= large {
        return (Proximity::Contained, DiskLevers::default());
    }
    // One division, by `dist^2`, which does not wait on the square root: the normal is
    // `d / dist = d dist / dist^2`, and the point's distance from p's center to the
    // radical line is x = (dist^2 + r_p^2 - r_q^2) / (2 dist) = fraction * dist.
    let inverse2 = 1.0 / dist2;
    let fraction = 0.5 + 0.5 * (p.r - q.r) * (p.r + q.r) * inverse2;
    let x = fraction * dist;
    let contact = Contact {
        overlap: reach - dist,
        normal: d * (dist * inverse2),
        point: p.center + d * fraction,
    };
    let levers = DiskLevers {
        levers: [x, x - dist],
        d,
        dist,
    };
    (Proximity::Touching(contact), levers)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::Vector;

    fn disk(x: f64, y: f64, r: f64) -> Disk {
        Disk::new(Vector::new(x, y), r).unwrap()
    }

    #[test]
    fn equal_disks_touch_at_the_middle() {
        let c = disk_disk(&disk(0.0, 0.0, 1.0), &disk(1.5, 0.0, 1.0))
            .contact()
            .unwrap();
        assert_eq!(c.overlap, 0.5);
        assert_eq!(c.normal, Vector::new(1.0, 0.0));
        assert_eq!(c.point, Vector::new(0.75, 0.0));
    }

    #[test]
    fn separated_and_contained() {
        assert_eq!(
            disk_disk(&disk(0.0, 0.0, 1.0), &disk(2.5, 0.0, 1.0)),
            Proximity::Separated
        );
        assert_eq!(
            disk_disk(&disk(0.0, 0.0, 2.0), &disk(0.5, 0.0, 1.0)),
            Proximity::Contained
        );
        assert_eq!(
            disk_disk(&disk(0.0, 0.0, 1.0), &disk(0.0, 0.0, 1.0)),
            Proximity::Contained
        );
    }

    #[test]
    fn unequal_disks_point_on_radical_line() {
        let (p, q) = (disk(0.0, 0.0, 2.0), disk(0.0, 2.5, 1.0));
        let c = disk_disk(&p, &q).contact().unwrap();
        // The chord point is equidistant in power from both circles.
        let pow_p = (c.point - p.center).norm_squared() - p.r * p.r;
        let pow_q = (c.point - q.center).norm_squared() - q.r * q.r;
        assert!((pow_p - pow_q).abs() < 1e-14);
        assert_eq!(c.normal, Vector::new(0.0, 1.0));
    }
}
