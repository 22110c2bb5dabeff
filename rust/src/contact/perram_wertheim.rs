//! Ellipse–ellipse contact by the Perram–Wertheim contact function, the better-posed
//! alternative to the chord method (docs/geometry.md, "The Perram–Wertheim method").
//!
//! J. W. Perram & M. S. Wertheim, J. Comput. Phys. 58 (1985) 409; A. Donev,
//! S. Torquato & F. H. Stillinger, J. Comput. Phys. 202 (2005) 737. With `A`, `B` the
//! shape matrices (`(x - c)^T A (x - c) = 1` on the boundary) and `r = c_q - c_p`,
//!
//! `F(lambda) = lambda (1 - lambda) r^T C^-1 r`, `C = (1 - lambda) A^-1 + lambda B^-1`,
//!
//! is maximised over `lambda` in `[0, 1]`; `mu = sqrt(max F)` is the factor by which
//! both ellipses, scaled about their centers, just touch (`mu < 1`: they overlap), at
//! the point `x` where the scaled copies touch, with the common normal
//! `n ∝ C^-1 r ∝ A (x - c_p)`.
//!
//! In 2D every piece is closed form. `adj` is linear on 2x2 matrices, so
//! `m = adj(C) r = (1 - lambda) m_p + lambda m_q` with `m_p = adj(A^-1) r`,
//! `m_q = adj(B^-1) r`. `dF/dlambda = ((1 - lambda)^2 h_p(m)^2 - lambda^2 h_q(m)^2) / det(C)^2`
//! (`h` the support function of the unnormalised `m`): the maximum is where
//! `(1 - lambda) h_p(n) = lambda h_q(n)`. In `rho = lambda / (1 - lambda)` (free of
//! the cancellation in `1 - lambda` when `q` is much smaller than `p`), with
//! `m ∝ m_p + rho m_q`, that is the root of
//! `R(rho) = h_p(m)^2 - rho^2 h_q(m)^2 = Q_p(rho) - rho^2 Q_q(rho)`, where `Q_p`, `Q_q`
//! are quadratics in `rho` with positive coefficients (using
//! `A^-1 adj(A^-1) = det(A^-1) I`), so each is evaluated to a few ulps. `R(0) > 0`,
//! `R -> -inf`, and `F` is strictly concave (Perram & Wertheim), so the root is unique.

use super::ellipse_ellipse::{ellipse_ellipse, separates};
use super::{Contact, Proximity};
use crate::math::{perp, Real, Vector};
use crate::shape::Ellipse;

/// Newton steps at most; from a cold guess 4-6 are typical, warm 1-2.
const MAX_STEPS: usize = 60;

/// `A^-1 x` for ellipse `e` (`A` its shape matrix): `a^2 (x.e1) e1 + b^2 (x.e2) e2`.
#[inline]
fn inverse_shape(e: &Ellipse, x: Vector) -> Vector {
    let e2 = perp(e.axis);
    e.axis * (e.a * e.a * x.dot(&e.axis)) + e2 * (e.b * e.b * x.dot(&e2))
}

/// `adj(A^-1) x = b^2 (x.e1) e1 + a^2 (x.e2) e2` for ellipse `e`.
#[inline]
fn adjugate_inverse_shape(e: &Ellipse, x: Vector) -> Vector {
    let e2 = perp(e.axis);
    e.axis * (e.b * e.b * x.dot(&e.axis)) + e2 * (e.a * e.a * x.dot(&e2))
}

/// `h_e(x)^2 = x^T A^-1 x` for an unnormalised `x`.
#[inline]
fn support2(e: &Ellipse, x: Vector) -> Real {
    let (s, t) = (e.a * x.dot(&e.axis), e.b * x.dot(&perp(e.axis)));
    s * s + t * t
}

/// `R(rho)` and `R'(rho)` from the coefficients `[alpha, beta, gamma]` of
/// `Q(rho) = alpha + 2 beta rho + gamma rho^2` for `p` and for `q`.
#[inline]
fn stationarity(qp: &[Real; 3], qq: &[Real; 3], rho: Real) -> (Real, Real) {
    let quad = |c: &[Real; 3]| {
        (
            c[0] + rho * (2.0 * c[1] + rho * c[2]),
            2.0 * (c[1] + rho * c[2]),
        )
    };
    let ((vp, dp), (vq, dq)) = (quad(qp), quad(qq));
    (vp - rho * rho * vq, dp - rho * (2.0 * vq + rho * dq))
}

/// The root `rho* > 0` of `R` by Newton's method from `rho`, safeguarded by a bracket
/// (`R > 0` below the root, `< 0` above it; `R` may rise before it falls, so a step
/// the wrong way leaves the bracket too): a step leaving the bracket is replaced by
/// bisection, or by doubling `rho` while the bracket is unbounded above.
#[inline(always)]
fn solve(qp: &[Real; 3], qq: &[Real; 3], mut rho: Real) -> Real {
    let (mut lo, mut hi) = (0.0, Real::INFINITY);
    for _ in 0..MAX_STEPS {
        let (r, dr) = stationarity(qp, qq, rho);
        if r > 0.0 {
            lo = rho;
        } else if r < 0.0 {
            hi = rho;
        } else {
            return rho;
        }
        let newton = rho - r / dr;
        let next = if newton >= lo && newton <= hi {
            newton
        } else if hi.is_finite() {
            0.5 * (lo + hi)
        } else {
            2.0 * rho
        };
        // Quadratic convergence: a Newton step below 1e-8 leaves an error of order
        // its square, at rounding.
        let converged = next == newton && (next - rho).abs() <= 1e-8 * rho;
        rho = next;
        if converged {
            break;
        }
    }
    rho
}

/// Contact of ellipses `p` and `q` by the Perram–Wertheim contact function (see the
/// module doc), a well-posed smooth function of the pair everywhere but at coincident
/// centers.
///
/// - `normal`: the common normal `n ∝ C^-1 r` of the two ellipses scaled by `mu` about
///   their centers where they touch; equivalently the direction `u` that maximises
///   `r.u / (h_p(u) + h_q(u))`, whose maximum is `mu`. `normal . (c_q - c_p) > 0`
///   always.
/// - `overlap`: the overlap of the projections on the normal,
///   `h_p(n) + h_q(n) - n . (c_q - c_p)`, which at the PW normal equals
///   `(1 - mu) (h_p(n) + h_q(n))`; for disks `r_p + r_q - |c_q - c_p|`.
/// - `point`: where the scaled copies touch, `c_p + mu A^-1 n / h_p(n)` (equally
///   `c_q - mu B^-1 n / h_q(n)`; the mean of the two is returned): inside both
///   ellipses when they overlap, on both boundaries at tangency; for disks at
///   `r_p / (r_p + r_q)` of the way from `c_p` to `c_q`.
///
/// Cheap rejections first: bounding circles, then the support functions along the
/// center line (`mu >= |r| / (h_p(r^) + h_q(r^))`, tested squared); a pair without
/// `warm` takes the cold guess `rho = h_p(r^) / h_q(r^)`, exact for disks. `warm`: the
/// pair's normal at the last step, whose guess `rho = h_p(n) / h_q(n)` is off by about
/// one step's motion (1-3 Newton steps instead of 4-6).
///
/// `Separated` when `mu >= 1`. A pair whose projections on the normal nest (one
/// interval inside the other) may be one shape inside the other: the chord method's
/// crossing count decides (`Contained`, or a contact); it never runs for a sane
/// overlap. Coincident centers take the normal `+x`.
///
/// NOTE: inlined into every caller, as [`ellipse_ellipse`]: the rejections then run in
/// the pair loop's registers (and its AVX copy's instructions).
#[inline(always)]
pub fn perram_wertheim(p: &Ellipse, q: &Ellipse, warm: Option<Vector>) -> Proximity {
    let r = q.center - p.center;
    let d2 = r.norm_squared();
    let reach = p.bounding_radius() + q.bounding_radius();
    if d2 >= reach * reach {
        return Proximity::Separated;
    }
    // The support functions along the center line, squared and unnormalised (`h(r) =
    // |r| h(r^)`), so that the test takes no square root (a touching pair's warm
    // guess does not need them).
    if separates(d2, support2(p, r), support2(q, r)) {
        return Proximity::Separated;
    }
    let rho = match warm {
        Some(n) => p.support(n) / q.support(n),
        None => {
            let dist = d2.sqrt();
            let u = if dist > 0.0 {
                r * (1.0 / dist)
            } else {
                Vector::new(1.0, 0.0)
            };
            p.support(u) / q.support(u)
        }
    };
    pw_contact(p, q, r, rho)
}

/// The PW contact of a pair that passed the cheap rejections (`r = c_q - c_p`), from
/// the guess `rho`. NOTE: out of line, so that the rejections inline into the caller,
/// in two copies as the chord kernel (`contact::ellipse_ellipse`): on x86-64 CPUs with
/// AVX the copy compiled for AVX, with the same IEEE operations (so the same bits) and
/// fewer register copies.
#[inline(always)]
fn pw_contact(p: &Ellipse, q: &Ellipse, r: Vector, rho: Real) -> Proximity {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx") {
        // SAFETY: the CPU supports AVX (detected just above).
        return unsafe { pw_contact_avx(p, q, r, rho) };
    }
    pw_contact_baseline(p, q, r, rho)
}

/// [`pw_body`] for the target's baseline.
#[inline(never)]
fn pw_contact_baseline(p: &Ellipse, q: &Ellipse, r: Vector, rho: Real) -> Proximity {
    pw_body(p, q, r, rho)
}

/// [`pw_body`] compiled for AVX (see [`pw_contact`]).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
#[inline(never)]
fn pw_contact_avx(p: &Ellipse, q: &Ellipse, r: Vector, rho: Real) -> Proximity {
    pw_body(p, q, r, rho)
}

/// The body of [`pw_contact`].
#[inline(always)]
fn pw_body(p: &Ellipse, q: &Ellipse, r: Vector, rho: Real) -> Proximity {
    let (mp, mq) = (adjugate_inverse_shape(p, r), adjugate_inverse_shape(q, r));
    let (kp, kq) = (r.dot(&mp), r.dot(&mq));
    let (dp, dq) = (p.a * p.a * p.b * p.b, q.a * q.a * q.b * q.b);
    // h_p(m_p + rho m_q)^2 and h_q(...)^2: m_p^T A^-1 m_p = det(A^-1) r.m_p and
    // m_p^T A^-1 m_q = det(A^-1) r.m_q, likewise for q.
    let qp = [dp * kp, dp * kq, support2(p, mq)];
    let qq = [support2(q, mp), dq * kp, dq * kq];
    let normal = if kp > 0.0 && kq > 0.0 {
        let rho = solve(&qp, &qq, rho);
        let m = mp + mq * rho;
        m * (1.0 / m.norm())
    } else {
        Vector::new(1.0, 0.0)
    };
    let (hp, hq) = (p.support(normal), q.support(normal));
    let rn = normal.dot(&r);
    let overlap = hp + hq - rn;
    if overlap <= 0.0 {
        return Proximity::Separated;
    }
    if rn <= (hp - hq).abs() && contained(p, q) {
        return Proximity::Contained;
    }
    let mu = rn / (hp + hq);
    let from_p = p.center + inverse_shape(p, normal) * (mu / hp);
    let from_q = q.center - inverse_shape(q, normal) * (mu / hq);
    Proximity::Touching(Contact {
        overlap,
        normal,
        point: (from_p + from_q) * 0.5,
    })
}

/// Whether one of `p`, `q` lies inside the other, by the chord method's crossing count
/// (out of line: it never runs for a sane overlap).
#[cold]
#[inline(never)]
fn contained(p: &Ellipse, q: &Ellipse) -> bool {
    ellipse_ellipse(p, q, None) == Proximity::Contained
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::contact::disk_disk;
    use crate::shape::Disk;

    fn ell(x: Real, y: Real, a: Real, b: Real, angle: Real) -> Ellipse {
        Ellipse::new(Vector::new(x, y), a, b, angle).unwrap()
    }

    fn contact(p: &Ellipse, q: &Ellipse) -> Contact {
        match perram_wertheim(p, q, None) {
            Proximity::Touching(c) => c,
            other => panic!("expected a contact, got {other:?}"),
        }
    }

    /// `max F` by golden-section search on the defining formula, with `C^-1` by
    /// explicit 2x2 inversion: an independent check of the closed-form solve.
    fn brute_mu(p: &Ellipse, q: &Ellipse) -> Real {
        let inv = |e: &Ellipse| {
            let (c, s) = (e.axis.x, e.axis.y);
            let (a2, b2) = (e.a * e.a, e.b * e.b);
            [
                a2 * c * c + b2 * s * s,
                (a2 - b2) * c * s,
                a2 * s * s + b2 * c * c,
            ]
        };
        let (ai, bi) = (inv(p), inv(q));
        let r = q.center - p.center;
        let f = |l: Real| {
            let c: Vec<Real> = (0..3).map(|k| (1.0 - l) * ai[k] + l * bi[k]).collect();
            let det = c[0] * c[2] - c[1] * c[1];
            let quad = (c[2] * r.x * r.x - 2.0 * c[1] * r.x * r.y + c[0] * r.y * r.y) / det;
            l * (1.0 - l) * quad
        };
        let g = (5.0_f64.sqrt() - 1.0) / 2.0;
        let (mut a, mut b) = (0.0, 1.0);
        for _ in 0..200 {
            let (x1, x2) = (b - g * (b - a), a + g * (b - a));
            if f(x1) < f(x2) {
                a = x1;
            } else {
                b = x2;
            }
        }
        f(0.5 * (a + b)).sqrt()
    }

    #[test]
    fn circles_match_the_disk_closed_form() {
        // r_p = 1, r_q = 2, centers 2.9 apart: overlap 0.1, normal along the center
        // line, point at 1/3 of the way (where the copies scaled by 2.9/3 touch).
        let u = Vector::new(0.6, 0.8);
        let (p, q) = (
            ell(0.0, 0.0, 1.0, 1.0, 0.3),
            ell(1.74, 2.32, 2.0, 2.0, -1.0),
        );
        let c = contact(&p, &q);
        let disks = disk_disk(
            &Disk::new(p.center, 1.0).unwrap(),
            &Disk::new(q.center, 2.0).unwrap(),
        )
        .contact()
        .unwrap();
        assert!((c.overlap - disks.overlap).abs() < 8.0 * Real::EPSILON);
        assert!((c.overlap - 0.1).abs() < 8.0 * Real::EPSILON);
        assert!((c.normal - u).norm() < 4.0 * Real::EPSILON);
        assert!((c.point - u * (2.9 / 3.0)).norm() < 8.0 * Real::EPSILON);
    }

    #[test]
    fn aligned_ellipses_by_hand() {
        // p = 2:1 at the origin, q = 1:1 circle of radius 1 at (2.5, 0): along the
        // major axis, mu = 2.5 / (2 + 1), normal +x, overlap 0.5, point at mu * 2.
        let c = contact(&ell(0.0, 0.0, 2.0, 1.0, 0.0), &ell(2.5, 0.0, 1.0, 1.0, 0.0));
        assert!((c.overlap - 0.5).abs() < 8.0 * Real::EPSILON);
        assert!((c.normal - Vector::new(1.0, 0.0)).norm() < 4.0 * Real::EPSILON);
        assert!((c.point - Vector::new(5.0 / 3.0, 0.0)).norm() < 8.0 * Real::EPSILON);
        // q a tall 0.5 x 2 ellipse beside p's tip, at (2.3, 0): by symmetry about the x
        // axis the normal is +x again, mu = 2.3 / (2 + 0.5).
        let c = contact(&ell(0.0, 0.0, 2.0, 1.0, 0.0), &ell(2.3, 0.0, 0.5, 2.0, 0.0));
        assert!((c.overlap - 0.2).abs() < 8.0 * Real::EPSILON);
        assert!((c.normal - Vector::new(1.0, 0.0)).norm() < 4.0 * Real::EPSILON);
        assert!((c.point - Vector::new(2.0 * 2.3 / 2.5, 0.0)).norm() < 8.0 * Real::EPSILON);
    }

    #[test]
    fn matches_a_brute_force_maximum_and_its_own_definitions() {
        let pairs = [
            (ell(0.3, -0.2, 1.5, 0.4, 0.4), ell(1.2, 0.9, 0.9, 0.3, 2.1)),
            (ell(0.0, 0.0, 1.0, 0.1, 0.0), ell(0.6, 0.15, 1.0, 0.1, 1.2)),
            (
                ell(5.0, 5.0, 0.2, 0.1, 1.0),
                ell(6.958, 4.394, 2.0, 0.5, -0.3),
            ),
        ];
        for (p, q) in pairs {
            let c = contact(&p, &q);
            let r = q.center - p.center;
            let (hp, hq) = (p.support(c.normal), q.support(c.normal));
            let mu = c.normal.dot(&r) / (hp + hq);
            assert!(
                (mu - brute_mu(&p, &q)).abs() < 1e-12,
                "{mu} {}",
                brute_mu(&p, &q)
            );
            assert!((c.overlap - (1.0 - mu) * (hp + hq)).abs() < 1e-14);
            // The point lies on both ellipses scaled by mu, where their gradients are
            // opposite and along the normal.
            let scaled = |e: &Ellipse| {
                let x = c.point - e.center;
                let (s, t) = (x.dot(&e.axis) / e.a, x.dot(&perp(e.axis)) / e.b);
                s * s + t * t
            };
            assert!((scaled(&p) - mu * mu).abs() < 1e-13);
            assert!((scaled(&q) - mu * mu).abs() < 1e-13);
            let grad = |e: &Ellipse| {
                let x = c.point - e.center;
                let (e1, e2) = (e.axis, perp(e.axis));
                let g = e1 * (x.dot(&e1) / (e.a * e.a)) + e2 * (x.dot(&e2) / (e.b * e.b));
                g / g.norm()
            };
            assert!((grad(&p) - c.normal).norm() < 1e-12);
            assert!((grad(&q) + c.normal).norm() < 1e-12);
        }
    }

    #[test]
    fn warm_start_and_swap_agree_with_the_cold_solve() {
        let (p, q) = (ell(0.3, -0.2, 1.5, 0.4, 0.4), ell(1.2, 0.9, 0.9, 0.3, 2.1));
        let cold = contact(&p, &q);
        let q2 = ell(1.19, 0.9, 0.9, 0.3, 2.101);
        let cold2 = contact(&p, &q2);
        let warm2 = perram_wertheim(&p, &q2, Some(cold.normal))
            .contact()
            .unwrap();
        assert!((warm2.overlap - cold2.overlap).abs() < 1e-15);
        assert!((warm2.normal - cold2.normal).norm() < 1e-15);
        assert!((warm2.point - cold2.point).norm() < 1e-15);
        let back = contact(&q, &p);
        assert!((back.overlap - cold.overlap).abs() < 1e-15);
        assert!((back.normal + cold.normal).norm() < 1e-15);
        assert!((back.point - cold.point).norm() < 1e-15);
    }

    #[cfg(target_arch = "x86_64")]
    #[test]
    fn the_avx_copy_gives_the_same_bits() {
        if !std::arch::is_x86_feature_detected!("avx") {
            return;
        }
        // Pairs from apart to crossed (aspect 1-6), cold and warm-started from a
        // slightly turned normal.
        let mut uniform = crate::math::uniform_stream(2468);
        let mut touching = 0;
        for _ in 0..20_000 {
            let b = 0.2 + uniform();
            let p = ell(0.0, 0.0, b * (1.0 + 5.0 * uniform()), b, 7.0 * uniform());
            let q0 = ell(
                0.0,
                0.0,
                0.5 + uniform(),
                0.3 + 0.3 * uniform(),
                7.0 * uniform(),
            );
            let u = crate::math::unit(7.0 * uniform());
            let q = crate::contact::placed(&p, &q0, u, 1.1 - 0.6 * uniform());
            let r = q.center - p.center;
            for n in [u, crate::math::unit(7.0 * uniform())] {
                let rho = p.support(n) / q.support(n);
                let body = pw_body(&p, &q, r, rho);
                // SAFETY: AVX was detected above.
                assert_eq!(unsafe { pw_contact_avx(&p, &q, r, rho) }, body);
                touching += usize::from(matches!(body, Proximity::Touching(_)));
            }
        }
        assert!(touching > 10_000, "{touching}");
    }

    #[test]
    fn rejections_and_containment() {
        let p = ell(0.0, 0.0, 2.0, 0.5, 0.0);
        let separated = |q: Ellipse| perram_wertheim(&p, &q, None) == Proximity::Separated;
        assert!(separated(ell(5.0, 0.0, 1.0, 1.0, 0.0)));
        assert!(separated(ell(0.0, 1.6, 2.0, 0.5, 0.0)));
        // A near miss that passes both cheap tests.
        assert!(separated(ell(2.5, 1.2, 2.0, 0.5, 0.3)));
        let small = ell(0.5, 0.1, 0.3, 0.2, 1.0);
        assert_eq!(perram_wertheim(&p, &small, None), Proximity::Contained);
        assert_eq!(perram_wertheim(&small, &p, None), Proximity::Contained);
        // Crossed through a common center: a contact, with the fixed normal.
        let c = contact(&p, &ell(0.0, 0.0, 2.0, 0.5, 1.5));
        assert_eq!(c.normal, Vector::new(1.0, 0.0));
        assert!(c.overlap > 0.0);
    }
}
