//! What a scene is before it runs, without building a `World`: the contacts it starts
//! with and its cross-section area.

use super::observables::AreaGauge;
use crate::broadphase::{Bodies, Grid};
use crate::contact::{shape_contact_by, AnyContact, Proximity, Shape};
use crate::error::DeemError;
use crate::math::Real;
use crate::shape::Wall;
use crate::world::particles::Particles;
use crate::world::spec::SceneSpec;

/// The broadphase skin of the survey as a fraction of the largest bounding radius
/// (any positive skin finds every touching pair; a small one tests few idle pairs).
const SKIN_FRACTION: Real = 0.01;

/// Every pair the kernel tests at the start of `spec` (`broadphase`: two grains whose
/// bounding circles come near, not both bonded; a free grain and a wall near it, key
/// `j = n + wall`), sorted by `(i, j)`, with its contact geometry by `spec`'s contact
/// method (`shape_contact_by`, no warm start: as `World::new` and
/// `_core.contact_batch` see it).
pub fn initial_contacts(
    spec: &SceneSpec,
) -> Result<Vec<(u32, u32, Proximity<AnyContact>)>, DeemError> {
    spec.validate()?;
    let p = Particles::from_spec(spec);
    let walls = (spec.walls.iter())
        .map(|w| Wall::new(w.point, w.normal))
        .collect::<Result<Vec<_>, _>>()?;
    let r_max = p.bounding_radius.iter().cloned().fold(0.0, Real::max);
    let bodies = Bodies {
        position: &p.position,
        radius: &p.bounding_radius,
        bonded: &p.bonded,
    };
    let (mut keys, mut images) = (Vec::new(), Vec::new());
    let mut grid = Grid::new(SKIN_FRACTION * r_max);
    match &spec.periodic {
        None => grid.build(&bodies, &walls, &mut keys),
        Some(b) => {
            let boxed = (b.x0, b.length);
            grid.build_periodic(&bodies, &walls, boxed, &mut keys, &mut images);
        }
    }
    let n = p.len();
    Ok(keys
        .into_iter()
        .enumerate()
        .map(|(q, (i, j))| {
            let other = match j as usize {
                k if k >= n => Shape::Wall(walls[k - n]),
                // A pair across the seam of a periodic box: `j` at its image.
                k => match (p.shape(k), images.get(q).map_or(0, |&s| s)) {
                    (shape, 0) => shape,
                    (Shape::Disk(mut d), s) => {
                        d.center.x += s as Real * p.period;
                        Shape::Disk(d)
                    }
                    (Shape::Ellipse(mut e), s) => {
                        e.center.x += s as Real * p.period;
                        Shape::Ellipse(e)
                    }
                    (Shape::Wall(_), _) => unreachable!("a grain"),
                },
            };
            // Two walls are never a candidate, so every pair has a kernel.
            let proximity =
                shape_contact_by(&p.shape(i as usize), &other, spec.contact_method, None)
                    .unwrap_or(Proximity::Separated);
            (i, j, proximity)
        })
        .collect())
}

/// The cross-section area [m^2] of `spec`'s grains where they are, as the first record
/// of a simulation of it measures it (`AreaGauge`, columns fixed by the reference state).
pub fn cross_section_area(spec: &SceneSpec) -> Result<Real, DeemError> {
    spec.validate()?;
    let p = Particles::from_spec(spec);
    let mut gauge = AreaGauge::new(&p);
    Ok(gauge.area(&p, &p.position, &p.angle))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::law::Material;
    use crate::math::Vector;
    use crate::world::spec::{ParticleSpec, WallSpec};

    fn scene() -> SceneSpec {
        // Two disks touching each other and the floor, a third far from everything.
        let a = ParticleSpec::disk(Vector::new(0.0, 0.0099), 0.01);
        let b = ParticleSpec::disk(Vector::new(0.0195, 0.0099), 0.01);
        let c = ParticleSpec::disk(Vector::new(1.0, 0.5), 0.01);
        let floor = WallSpec {
            point: Vector::zeros(),
            normal: Vector::new(0.0, 1.0),
            material: 0,
        };
        let material = Material::from_row([20.0, 3.0e4, 1.0e4, 5.0, 5.0, 0.5]);
        SceneSpec::new(vec![a, b, c], vec![floor], material, 1e-4)
    }

    #[test]
    fn initial_contacts_are_the_touching_pairs_with_their_overlaps() {
        let touching: Vec<(u32, u32, Real)> = initial_contacts(&scene())
            .unwrap()
            .into_iter()
            .filter_map(|(i, j, p)| match p {
                Proximity::Touching(t) => Some((i, j, t.contact.overlap)),
                _ => None,
            })
            .collect();
        let keys: Vec<(u32, u32)> = touching.iter().map(|&(i, j, _)| (i, j)).collect();
        assert_eq!(keys, vec![(0, 1), (0, 3), (1, 3)]);
        for (&(_, _, overlap), expected) in touching.iter().zip([5e-4, 1e-4, 1e-4]) {
            assert!(
                (overlap - expected).abs() < 1e-15,
                "{overlap} vs {expected}"
            );
        }
    }

    #[test]
    fn the_area_is_the_gauges_of_the_grains_where_they_are() {
        let spec = scene();
        let area = cross_section_area(&spec).unwrap();
        assert_eq!(
            area,
            AreaGauge::new(&Particles::from_spec(&spec)).reference()
        );
        let mut bad = spec;
        bad.particles[0].semi_axes = [0.0, 0.0];
        assert!(cross_section_area(&bad).is_err());
    }
}
