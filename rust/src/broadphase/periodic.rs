//! The candidate pairs of a box periodic along x: the cell grid wraps in x, and each
//! pair is listed with the image of its second grain that comes near the first
//! (docs/design.md, "Periodic boundaries").
//!
//! The box is `[x0, x0 + length)`; `length` is more than twice any pair's reach
//! (`Periodic::validate`), so at most one image of `j` is near `i`: the one with
//! `x_j + image * length` within `length / 2` of `x_i`.

use super::{near_by, push_walls, Bodies, Grid};
use crate::math::{Real, Vector};
use crate::shape::Wall;

/// The image of `b` nearest to `a` along x, as a multiple of `length`: the integer `s`
/// with `b + s length - a` in `[-length/2, length/2]`.
#[inline]
pub fn nearest_image(a: Real, b: Real, length: Real) -> i8 {
    -((b - a) / length).round() as i8
}

/// The offset of `j` from `i` with `j` taken at its image `image`.
#[inline]
fn offset(b: &Bodies, i: usize, j: usize, image: i8, length: Real) -> Vector {
    let mut d = b.position[j] - b.position[i];
    d.x += image as Real * length;
    d
}

/// Every candidate pair of a periodic box by testing all of them, `O(n^2)`: the
/// reference for tests. `images` gets each pair's image (0 for a wall).
pub fn brute_force_periodic(
    b: &Bodies,
    walls: &[Wall],
    skin: Real,
    length: Real,
    images: &mut Vec<i8>,
) -> Vec<(u32, u32)> {
    let n = b.position.len();
    let mut out = Vec::new();
    images.clear();
    for i in 0..n {
        for j in i + 1..n {
            let s = nearest_image(b.position[i].x, b.position[j].x, length);
            if near_by(b, i, j, offset(b, i, j, s, length), skin) {
                out.push((i as u32, j as u32));
                images.push(s);
            }
        }
        let before = out.len();
        push_walls(b, i, walls, skin, &mut out);
        images.resize(images.len() + out.len() - before, 0);
    }
    out
}

impl Grid {
    /// [`Grid::build`] for the box `[x0, x0 + length)` periodic along x: `images` gets
    /// each pair's image of `j` (0 for a wall), in the order of `out`. Serial (the
    /// search is rebuilt only when a grain has moved half the skin).
    pub fn build_periodic(
        &mut self,
        b: &Bodies,
        walls: &[Wall],
        (x0, length): (Real, Real),
        out: &mut Vec<(u32, u32)>,
        images: &mut Vec<i8>,
    ) {
        out.clear();
        images.clear();
        let n = b.position.len();
        self.built_at.clear();
        self.built_at.extend_from_slice(b.position);
        if n == 0 {
            return;
        }
        let (mut lo, mut hi) = (b.position[0].y, b.position[0].y);
        let mut r_max: Real = 0.0;
        for (p, &r) in b.position.iter().zip(b.radius) {
            lo = lo.min(p.y);
            hi = hi.max(p.y);
            r_max = r_max.max(r);
        }
        // Whole cells across the box, at least as wide as the largest reach; in y as
        // `Grid::build_on`, widened so that the grid has no more than ~4 cells per grain.
        let reach = 2.0 * r_max + self.skin;
        let nx = ((length / reach) as usize).max(1);
        let cell_x = length / nx as Real;
        let max_cells = (4 * n).max(16) as Real;
        let cell_y = reach.max((hi - lo) * nx as Real / max_cells);
        let ny = (((hi - lo) / cell_y) as usize + 1).max(1);
        let index = |p: &Vector| -> usize {
            let cx = (((p.x - x0) / cell_x).floor() as i64).rem_euclid(nx as i64) as usize;
            let cy = (((p.y - lo) / cell_y) as usize).min(ny - 1);
            cy * nx + cx
        };
        self.sort_by_cell(b.position, nx * ny, index);
        // The columns next to each column, wrapped, each once (one or two columns
        // across the box have fewer than three distinct neighbours).
        let columns = |cx: usize| -> ([usize; 3], usize) {
            let left = (cx + nx - 1) % nx;
            let right = (cx + 1) % nx;
            match nx {
                1 => ([cx, 0, 0], 1),
                2 => ([cx, right, 0], 2),
                _ => ([left, cx, right], 3),
            }
        };
        let mut neighbours: Vec<(u32, i8)> = Vec::new();
        for i in 0..n {
            let c = self.cell_of[i] as usize;
            let (cx, cy) = (c % nx, c / nx);
            neighbours.clear();
            let (xs, count) = columns(cx);
            for y in cy.saturating_sub(1)..=(cy + 1).min(ny - 1) {
                for &x in &xs[..count] {
                    let cc = y * nx + x;
                    let range = self.cell_start[cc] as usize..self.cell_start[cc + 1] as usize;
                    for &j in &self.sorted[range] {
                        let j = j as usize;
                        if j > i {
                            let s = nearest_image(b.position[i].x, b.position[j].x, length);
                            if near_by(b, i, j, offset(b, i, j, s, length), self.skin) {
                                neighbours.push((j as u32, s));
                            }
                        }
                    }
                }
            }
            neighbours.sort_unstable();
            out.extend(neighbours.iter().map(|&(j, _)| (i as u32, j)));
            images.extend(neighbours.iter().map(|&(_, s)| s));
            let before = out.len();
            push_walls(b, i, walls, self.skin, out);
            images.resize(images.len() + out.len() - before, 0);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn grid_equals_brute_force_across_the_seam() {
        // A loose random layer in a box of 5 cells, and one 2 cells wide (each column
        // then has one neighbour column, on both sides).
        for (length, count) in [(0.1, 60), (0.045, 25)] {
            let mut uniform = crate::math::uniform_stream(12345);
            let position: Vec<Vector> = (0..count)
                .map(|_| Vector::new(-0.03 + length * uniform(), 0.05 * uniform()))
                .collect();
            let radius: Vec<Real> = (0..count).map(|_| 0.006 + 0.004 * uniform()).collect();
            let bonded: Vec<bool> = (0..count).map(|k| k % 7 == 0).collect();
            let b = Bodies {
                position: &position,
                radius: &radius,
                bonded: &bonded,
            };
            let walls = [Wall::new(Vector::new(0.0, 0.0), Vector::new(0.0, 1.0)).unwrap()];
            let (mut out, mut images, mut reference) = (Vec::new(), Vec::new(), Vec::new());
            let mut grid = Grid::new(0.002);
            grid.build_periodic(&b, &walls, (-0.03, length), &mut out, &mut images);
            let expected = brute_force_periodic(&b, &walls, 0.002, length, &mut reference);
            assert_eq!(out, expected);
            assert_eq!(images, reference);
            // Non-trivial: pairs across the seam both ways.
            assert!(images.contains(&1) && images.contains(&-1), "{images:?}");
        }
    }

    #[test]
    fn the_nearest_image_is_within_half_the_box() {
        assert_eq!(nearest_image(0.05, 0.95, 1.0), -1);
        assert_eq!(nearest_image(0.95, 0.05, 1.0), 1);
        assert_eq!(nearest_image(0.4, 0.6, 1.0), 0);
    }
}
