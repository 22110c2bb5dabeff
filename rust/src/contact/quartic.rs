//! Real roots of a quartic `P(t) = c0 + c1 t + c2 t^2 + c3 t^3 + c4 t^4` whose values
//! the caller can also evaluate more accurately than from the coefficients.
//!
//! Textbook Ferrari loses digits when the resolvent cubic's root is small or two roots
//! nearly coincide. Here the coefficients only *isolate* the roots: the critical points
//! (roots of the derivative cubic, closed form plus Newton) cut the real line into
//! intervals on which `P` is monotone, so each holds at most one root, and it holds one
//! exactly when `P` changes sign across it. The signs and the roots themselves come from
//! the caller's direct evaluation `f(t) = (value, derivative)`, a positive multiple of
//! `P(t)` that is backward stable in the geometry. A nearly double root is therefore
//! decided by the sign of `f` at the critical point between the pair, which is well
//! conditioned, and each root is polished by safeguarded Newton to the accuracy the
//! direct evaluation allows.

use crate::math::Real;

/// At most 60 Newton-or-bisection steps; bisection alone needs fewer on any bracket
/// representable in f64 between a root and a point a few units away.
const MAX_STEPS: usize = 60;

/// `c0 + c1 t + c2 t^2 + ...` and its first two derivatives, by Horner's rule.
#[inline]
fn horner<const N: usize>(c: &[Real; N], t: Real) -> (Real, Real, Real) {
    let (mut p, mut d1, mut d2) = (0.0, 0.0, 0.0);
    for &ci in c.iter().rev() {
        d2 = d2 * t + 2.0 * d1;
        d1 = d1 * t + p;
        p = p * t + ci;
    }
    (p, d1, d2)
}

/// Real roots of `c0 + c1 t + c2 t^2 + c3 t^3` (`c3 != 0`), ascending, each polished by
/// Newton steps on the cubic itself. Returns the roots and their count (1 or 3; a double
/// root is reported twice).
pub(crate) fn cubic_real_roots(c: [Real; 4]) -> ([Real; 3], usize) {
    let (a, b, cc) = (c[2] / c[3], c[1] / c[3], c[0] / c[3]);
    // Depressed cubic x^3 + p x + q with t = x - a/3 (Cardano).
    let shift = a / 3.0;
    let p = b - a * shift;
    let q = cc + shift * (2.0 * shift * shift - b);
    let disc = 0.25 * q * q + p * p * p / 27.0;
    let mut roots = [0.0; 3];
    let n = if disc > 0.0 {
        // One real root; pick the cube root without cancellation.
        let u = (-0.5 * q - q.signum() * disc.sqrt()).cbrt();
        roots[0] = if u == 0.0 { 0.0 } else { u - p / (3.0 * u) } - shift;
        1
    } else {
        // Three real roots (trigonometric form); p <= 0 here.
        let r = (-p / 3.0).sqrt();
        let arg = if r == 0.0 {
            0.0
        } else {
            (-0.5 * q / (r * r * r)).clamp(-1.0, 1.0)
        };
        let phi = arg.acos() / 3.0;
        const TWO_THIRDS_PI: Real = 2.0 * std::f64::consts::FRAC_PI_3;
        roots[0] = 2.0 * r * (phi + TWO_THIRDS_PI).cos() - shift;
        roots[1] = 2.0 * r * (phi - TWO_THIRDS_PI).cos() - shift;
        roots[2] = 2.0 * r * phi.cos() - shift;
        3
    };
    for x in roots.iter_mut().take(n) {
        for _ in 0..2 {
            let (v, d, _) = horner(&c, *x);
            if d != 0.0 {
                let step = v / d;
                if step.is_finite() {
                    *x -= step;
                }
            }
        }
    }
    roots[..n].sort_by(|x, y| x.total_cmp(y));
    (roots, n)
}

/// Guesses for a pair of roots of the quartic `c` near `t = 0`: the roots of the
/// numerator `N` of its [2/2] Padé approximant at 0, if real. `N / D` with
/// `D = 1 + e1 t + e2 t^2` matches `P` to order `t^4` (`P D - N = O(t^5)`: G. A. Baker
/// & P. Graves-Morris, *Padé Approximants*, 2nd ed., Cambridge 1996, ch. 1), so `N` keeps
/// what the cubic and quartic terms do near 0, which the quadratic Taylor model
/// `c0 + c1 t + c2 t^2` misses: from these guesses Halley's method takes 2 steps on 90 %
/// of the bench's pairs (that model's took 2 to 7, 2.8 on average, and had no real
/// roots for 5 % of them). `N` is taken times `det`, the determinant of the system for
/// `e1, e2`, so that no division precedes the square root.
#[inline(always)]
pub(crate) fn pade_guesses(c: &[Real; 5]) -> Option<(Real, Real)> {
    // c3 + e1 c2 + e2 c1 = 0 and c4 + e1 c3 + e2 c2 = 0 (the t^3 and t^4 terms of
    // P D - N), solved by Cramer's rule: e1 = d1 / det, e2 = d2 / det.
    let det = c[2] * c[2] - c[1] * c[3];
    let d1 = c[1] * c[4] - c[2] * c[3];
    let d2 = c[3] * c[3] - c[2] * c[4];
    // det N = n0 + n1 t + n2 t^2, from N = c0 + (c1 + e1 c0) t + (c2 + e1 c1 + e2 c0) t^2.
    let n0 = det * c[0];
    let n1 = det * c[1] + d1 * c[0];
    let n2 = det * c[2] + d1 * c[1] + d2 * c[0];
    let disc = n1 * n1 - 4.0 * n2 * n0;
    // The reciprocal runs alongside the square root. Only guesses: the cancellation in
    // one of the two differences costs digits Halley's method does not need.
    let r = 0.5 / n2;
    let s = disc.sqrt();
    (disc > 0.0 && r.is_finite()).then(|| ((-n1 - s) * r, (s - n1) * r))
}

/// Guesses for a pair of roots of the quartic `c` around its local minimum nearest
/// `t = 0`: a few Newton steps on `P'` from the vertex of the quadratic model
/// `c0 + c1 t + c2 t^2` (or from 0), then the roots `tm -+ sqrt(-2 P(tm) / P''(tm))` of
/// the quadratic model at the minimum `tm`. `None` if `P(tm) >= 0` there.
pub(crate) fn pair_guesses(c: &[Real; 5]) -> Option<(Real, Real)> {
    let vertex = -c[1] / (2.0 * c[2]);
    let mut t = if vertex.abs() < 1.0 { vertex } else { 0.0 };
    let deriv = [c[1], 2.0 * c[2], 3.0 * c[3], 4.0 * c[4]];
    for _ in 0..4 {
        let (v, dv, _) = horner(&deriv, t);
        let step = v / dv;
        t -= step;
        // The guesses need not be accurate: Newton on P follows.
        if step.is_nan() || step.abs() <= 1e-3 * (1.0 + t.abs()) {
            break;
        }
    }
    let (p, _, p2) = horner(c, t);
    let h = (-2.0 * p / p2).sqrt();
    (p < 0.0 && p2 > 0.0 && h.is_finite()).then_some((t - h, t + h))
}

/// Halley's method on the quartic `c` from the two guesses `t` at once: the two
/// chains run in lockstep (each step evaluates both, which vectorises), both stepping
/// until both have converged. `f(t)` returns, at both points, the value and half the
/// first derivative of a function with the quartic's roots, `(f, f1 / 2)`, as
/// accurately as the caller can (they place the roots; the half saves a multiplication
/// on the chain of dependent operations from one step to the next); the second and
/// third derivatives, which only shape the step and its error prediction, come from
/// the coefficients. A chain has converged when its predicted error after the step,
/// `(C^2 + |f3 / (6 f1)|) |h|^3` with `C = f2 / (2 f1)`, is below `2 eps (1 + |t|)` (the
/// error targets allow ~16 eps in `t`), so no step is spent confirming a root. Returns
/// the roots and `f1 / 2` at each; `None` after 12 steps or on leaving the finite
/// numbers.
#[inline(always)]
pub(crate) fn halley_pair(
    c: &[Real; 5],
    f: &impl Fn([Real; 2]) -> ([Real; 2], [Real; 2]),
    mut t: [Real; 2],
) -> Option<([Real; 2], [Real; 2])> {
    // f2 / 8 = q0 + q1 t + q2 t^2 and f3 / 24 = r0 + r1 t.
    let (q0, q1, q2) = (0.25 * c[2], 0.75 * c[3], 1.5 * c[4]);
    let (r0, r1) = (0.25 * c[3], c[4]);
    for _ in 0..12 {
        let (v, e) = f(t);
        let mut done = [false; 2];
        for k in 0..2 {
            let q = q0 + (q1 + q2 * t[k]) * t[k];
            let r = r0 + r1 * t[k];
            // Halley's step f f1 / (f1^2 - f f2 / 2), with f1 = 2 e and f2 = 8 q.
            let h = (0.5 * v[k]) * e[k] / (e[k] * e[k] - v[k] * q);
            t[k] -= h;
            // The predicted error, times f1^2 / 2 = 2 e^2 (no division).
            let err = (2.0 * q * q + (r * e[k]).abs()) * (h * h * h).abs();
            done[k] = (err <= Real::EPSILON * (1.0 + t[k].abs()) * e[k] * e[k]) | (h == 0.0);
        }
        if !(t[0].is_finite() & t[1].is_finite()) {
            return None;
        }
        if done[0] & done[1] {
            return Some((t, e));
        }
    }
    None
}

/// Safeguarded Newton for the root of `f` in the bracket `(lo, hi)`, where `f(lo)` has
/// the sign `lo_negative` and `f(hi)` the other one. Starts at `t`, bisects whenever a
/// Newton step leaves the bracket, and stops when a step is below rounding.
fn bracketed_newton(
    f: &impl Fn(Real) -> (Real, Real),
    mut lo: Real,
    mut hi: Real,
    lo_negative: bool,
    mut t: Real,
) -> Real {
    if !(t > lo.min(hi) && t < lo.max(hi)) {
        t = 0.5 * (lo + hi);
    }
    let mut prev = Real::INFINITY;
    for _ in 0..MAX_STEPS {
        let (g, dg) = f(t);
        if g == 0.0 {
            return t;
        }
        if (g < 0.0) == lo_negative {
            lo = t;
        } else {
            hi = t;
        }
        let mut next = t - g / dg;
        let newton = next > lo.min(hi) && next < lo.max(hi);
        if !newton {
            next = 0.5 * (lo + hi);
        }
        let step = (next - t).abs();
        let scale = 1.0 + next.abs();
        // Done when the step is below rounding, or when a tiny Newton step stopped
        // shrinking quadratically (the rounding noise of f has been reached).
        let noise = newton && step < 1e-9 * scale && step > 0.25 * prev;
        if step <= 2.0 * Real::EPSILON * scale
            || (hi - lo).abs() <= 2.0 * Real::EPSILON * scale
            || noise
        {
            return next;
        }
        prev = if newton { step } else { Real::INFINITY };
        t = next;
    }
    t
}

/// The real roots of the quartic with coefficients `c` (`c4 != 0`), ascending, found
/// by isolation between critical points (see the module doc). `f(t)` must return a
/// positive multiple of `P(t)` and its derivative, evaluated as accurately as the
/// caller can. Roots of even multiplicity (no sign change) are not reported: a double
/// root is known only to ~sqrt(eps), and the caller treats it as no crossing.
pub(crate) fn quartic_real_roots(
    c: &[Real; 5],
    f: &impl Fn(Real) -> (Real, Real),
) -> ([Real; 4], usize) {
    let deriv = [c[1], 2.0 * c[2], 3.0 * c[3], 4.0 * c[4]];
    let (crit, ncrit) = cubic_real_roots(deriv);
    let crit = &crit[..ncrit];
    let far_negative = c[4] < 0.0;
    let neg: [bool; 3] = std::array::from_fn(|k| k < ncrit && f(crit[k]).0 < 0.0);
    let mut roots = [0.0; 4];
    let mut n = 0;

    // Left of the first critical point, then between consecutive ones, then right of
    // the last: P is monotone on each piece.
    if neg[0] != far_negative {
        roots[n] = unbounded(c, f, crit[0], -1.0, neg[0]);
        n += 1;
    }
    for k in 1..ncrit {
        if neg[k - 1] != neg[k] {
            let (lo, hi) = (crit[k - 1], crit[k]);
            let (glo, ghi) = (horner(c, lo).0, horner(c, hi).0);
            // Regula falsi start from the polynomial values.
            let start = lo - glo * (hi - lo) / (ghi - glo);
            roots[n] = bracketed_newton(f, lo, hi, neg[k - 1], start);
            n += 1;
        }
    }
    let last = ncrit - 1;
    if neg[last] != far_negative {
        roots[n] = unbounded(c, f, crit[last], 1.0, neg[last]);
        n += 1;
    }
    (roots, n)
}

/// The root beyond the outermost critical point `tc` in direction `dir` (+1 or -1),
/// where `P` is monotone and changes sign. Starts from the quadratic model at `tc` and
/// doubles the step until the sign changes, then polishes within that bracket.
fn unbounded(
    c: &[Real; 5],
    f: &impl Fn(Real) -> (Real, Real),
    tc: Real,
    dir: Real,
    tc_negative: bool,
) -> Real {
    let (p, _, p2) = horner(c, tc);
    let model = (-2.0 * p / p2).sqrt();
    let mut step = if model.is_finite() && model > 0.0 {
        model
    } else {
        1.0 + tc.abs()
    };
    let start = tc + dir * step;
    let mut far = start;
    while (f(far).0 < 0.0) == tc_negative {
        step *= 2.0;
        far = tc + dir * step;
        if !far.is_finite() {
            break;
        }
    }
    bracketed_newton(f, tc, far, tc_negative, start)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Coefficients of `k (t - r0)(t - r1)(t - r2)(t - r3)`, low order first.
    fn from_roots(k: Real, r: [Real; 4]) -> [Real; 5] {
        let mut c = [k, 0.0, 0.0, 0.0, 0.0];
        for (deg, &ri) in r.iter().enumerate() {
            // Multiply by (t - ri): c[j] <- c[j - 1] - ri c[j].
            for j in (0..=deg + 1).rev() {
                let up = if j > 0 { c[j - 1] } else { 0.0 };
                c[j] = up - ri * c[j];
            }
        }
        c
    }

    fn poly(c: &[Real; 5]) -> impl Fn(Real) -> (Real, Real) + '_ {
        move |t| {
            let (p, d, _) = horner(c, t);
            (p, d)
        }
    }

    #[test]
    fn from_roots_is_right() {
        // (t - 1)(t - 2)(t + 1)(t + 2) = t^4 - 5 t^2 + 4.
        assert_eq!(
            from_roots(1.0, [1.0, 2.0, -1.0, -2.0]),
            [4.0, 0.0, -5.0, 0.0, 1.0]
        );
    }

    #[test]
    fn cubic_three_and_one_roots() {
        // (t - 1)(t - 2)(t - 3) = t^3 - 6 t^2 + 11 t - 6.
        let (r, n) = cubic_real_roots([-6.0, 11.0, -6.0, 1.0]);
        assert_eq!(n, 3);
        for (x, want) in r.iter().zip([1.0, 2.0, 3.0]) {
            assert!((x - want).abs() < 4.0 * Real::EPSILON * want);
        }
        // t^3 + t + 10 = (t + 2)(t^2 - 2 t + 5): one real root, -2.
        let (r, n) = cubic_real_roots([10.0, 1.0, 0.0, 1.0]);
        assert_eq!(n, 1);
        assert!((r[0] + 2.0).abs() < 4.0 * Real::EPSILON * 2.0);
    }

    #[test]
    fn quartic_four_simple_roots() {
        let want = [-1.5, -0.25, 0.5, 3.0];
        let c = from_roots(2.0, want);
        let (r, n) = quartic_real_roots(&c, &poly(&c));
        assert_eq!(n, 4);
        for (x, w) in r.iter().zip(want) {
            // Simple, well separated roots: a few ulps of the largest term.
            assert!((x - w).abs() < 16.0 * Real::EPSILON * 3.0, "{x} vs {w}");
        }
    }

    #[test]
    fn nearly_double_root_pair_is_resolved() {
        // Roots 0.3 -+ 1e-7: separated by far more than sqrt(eps) ~ 1.5e-8, so both
        // must be found; their error is eps/|P'| ~ eps/(2e-7 * ...), checked loosely
        // against a bound from that conditioning (factor 10 margin).
        let h = 1e-7;
        let want = [-2.0, 0.3 - h, 0.3 + h, 4.0];
        let c = from_roots(1.0, want);
        let (r, n) = quartic_real_roots(&c, &poly(&c));
        assert_eq!(n, 4);
        // |P'(root)| = 2h * |(0.3+2)(0.3-4)|; the Horner rounding is ~ eps * 64.
        let cond = 64.0 * Real::EPSILON / (2.0 * h * 2.3 * 3.7);
        for (x, w) in r.iter().zip(want) {
            assert!(
                (x - w).abs() < 10.0 * cond.max(Real::EPSILON * 4.0),
                "{x} vs {w}"
            );
        }
    }

    #[test]
    fn complex_pair_gives_two_roots() {
        // (t^2 + 1)(t - 1)(t + 3) = t^4 + 2 t^3 - 2 t^2 + 2 t - 3.
        let c = [-3.0, 2.0, -2.0, 2.0, 1.0];
        let (r, n) = quartic_real_roots(&c, &poly(&c));
        assert_eq!(n, 2);
        assert!((r[0] + 3.0).abs() < 1e-15 * 3.0 * 4.0);
        assert!((r[1] - 1.0).abs() < 1e-15 * 4.0);
        // No real root at all: t^4 + 1.
        let c = [1.0, 0.0, 0.0, 0.0, 1.0];
        assert_eq!(quartic_real_roots(&c, &poly(&c)).1, 0);
    }

    #[test]
    fn negative_leading_coefficient() {
        let want = [-0.7, 0.2];
        // -(t + 0.7)(t - 0.2)(t^2 + 4).
        let c0 = from_roots(-1.0, [-0.7, 0.2, 0.0, 0.0]);
        // Multiply the (t + 0.7)(t - 0.2) t^2 polynomial's shape by replacing t^2 with
        // t^2 + 4: add 4 * (-(t + 0.7)(t - 0.2)) = -4 (t^2 + 0.5 t - 0.14).
        let c = [c0[0] + 0.56, c0[1] - 2.0, c0[2] - 4.0, c0[3], c0[4]];
        let (r, n) = quartic_real_roots(&c, &poly(&c));
        assert_eq!(n, 2);
        for (x, w) in r.iter().zip(want) {
            assert!((x - w).abs() < 1e-14, "{x} vs {w}");
        }
    }
}
