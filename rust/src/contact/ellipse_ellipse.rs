//! Ellipse–ellipse contact by the paper's chord method (docs/design.md section 2), and
//! disk–ellipse pairs through the same method.
//!
//! Frame: origin at `p`'s center, `p`'s body axes scaled by `(a, b)`, so that `p` is
//! the unit circle and `q` is `|L x - w| = 1` (`L` maps this frame to `q`'s scaled body
//! frame, `w` is `q`'s center there). The crossings' parameters are ratios of lengths
//! (every test on the quartic below is homogeneous in it), so the method is scale
//! invariant, and subtracting the centers first keeps the digits of pairs far from the
//! origin. The unit circle is parametrised rationally around the point facing `q`,
//! `X(t) = U(t) / (rho (1 + t^2))` with `U(t) = (1 - t^2) u0 + 2 t perp(u0)`, where the
//! base vector `u0` is left unnormalised (`rho = |u0|`), so that no division precedes
//! the quartic. The crossings are the real roots of the quartic
//! `P(t) = rho^2 (1 + t^2)^2 (|L X(t) - w|^2 - 1) = |V(t)|^2 - rho^2 (1 + t^2)^2`, with
//! the vector quadratic `V(t) = v0 + v1 t + v2 t^2 = L U(t) - rho (1 + t^2) w`. Its scalar
//! coefficients only locate the roots (and shape Halley's steps through the second and
//! third derivatives); every value and slope used to decide or polish a root is
//! computed from `V(t)`, which keeps the squares unexpanded: expanding them cancels
//! terms of size `|w|^2` (up to `(S/L)^2` for elongated pairs) and is where textbook
//! solvers on the coefficients lose their digits.

use super::quartic::{halley_pair, pade_guesses, pair_guesses, quartic_real_roots};
use super::{Contact, Proximity};
use crate::math::{perp, Real, Vector};
use crate::shape::Ellipse;
#[cfg(target_arch = "x86_64")]
use std::sync::atomic::{AtomicBool, Ordering};

/// An ellipse–ellipse contact: the contact itself plus what the chord method found.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EllipseContact {
    /// Overlap, normal (perpendicular to the chord, from `p` to `q`) and point (the
    /// chord midpoint).
    pub contact: Contact,
    /// The two boundary intersections used, world coordinates [m], in counter-clockwise
    /// order along `p`'s boundary (with two crossings, the arc of `p` from the first to
    /// the second lies inside `q`). Pass them back as `warm` at the next step.
    pub chord: [Vector; 2],
    /// Number of boundary crossings found: 2 normally, 4 when the two boundaries cross
    /// four times (then `chord` follows the fallback described at [`ellipse_ellipse`]).
    pub crossings: u8,
}

/// The center offset `d = c_q - c_p` in the world frame and in `p`'s and `q`'s body
/// frames: the projections the cheap rejections and the frame share.
struct Offset {
    d: Vector,
    dp: Vector,
    dq: Vector,
}

impl Offset {
    #[inline(always)]
    fn new(p: &Ellipse, q: &Ellipse, d: Vector) -> Offset {
        let body = |axis: Vector| Vector::new(d.dot(&axis), d.dot(&perp(axis)));
        Offset {
            d,
            dp: body(p.axis),
            dq: body(q.axis),
        }
    }

    /// Whether the support functions separate `p` and `q` along the common normal of
    /// the Perram–Wertheim contact function at `lambda = 1/2` (perram_wertheim.rs:
    /// `n ∝ adj(A^-1 + B^-1) d`, `A^-1 = a^2 e1 e1^T + b^2 e2 e2^T` for each ellipse),
    /// the exact contact normal for two equal ellipses and close to it for any two of
    /// similar size: it separates the near misses that pass the center-line test
    /// (measured on random 3:2 pairs of sizes +-10 %: 99 % of them; the four body axes
    /// separate 30 %). A separating axis test, so never true for pairs that overlap
    /// (to rounding at a tangency, which reports `Separated` anyway). `adj` is linear
    /// on 2x2 matrices and `adj(A^-1) d = b^2 (d.e1) e1 + a^2 (d.e2) e2`, which reuses
    /// the body-frame offsets; `n` is that over `a_p b_p`, a length, so that the test
    /// has the magnitudes of the center-line test (finite for all valid sizes).
    #[inline(always)]
    fn separated_across(&self, p: &Ellipse, q: &Ellipse) -> bool {
        let adj_d = |e: &Ellipse, de: Vector| {
            e.axis * (e.b * e.b * de.x) + perp(e.axis) * (e.a * e.a * de.y)
        };
        let n = (adj_d(p, self.dp) + adj_d(q, self.dq)) * (p.inv_a * p.inv_b);
        let h2 = |e: &Ellipse| {
            let (u, v) = (e.a * n.dot(&e.axis), e.b * n.dot(&perp(e.axis)));
            u * u + v * v
        };
        separates(n.dot(&self.d), h2(p), h2(q))
    }
}

/// Whether the supports `sqrt(sa)`, `sqrt(sb)` of two shapes along an axis `n` (not
/// normalised) are less than the projection `s = n . d` of their center offset, that
/// is whether `n` separates them: `sqrt(sa) + sqrt(sb) < s`, squared twice to avoid the
/// square roots: `r = s^2 - sa - sb > 0` and `4 sa sb < r^2`.
#[inline(always)]
pub(super) fn separates(s: Real, sa: Real, sb: Real) -> bool {
    let r = s * s - sa - sb;
    r > 0.0 && 4.0 * sa * sb < r * r
}

/// Pair geometry in `p`'s scaled body frame (see the module doc).
#[derive(Clone, Copy)]
struct Frame {
    /// `q`'s center in `q`'s scaled body frame, relative to `p`'s center.
    w: Vector,
    /// Base vector of the parametrisation: `X(0) = u0 / rho`.
    u0: Vector,
    /// `|u0|`.
    rho: Real,
    /// Coefficients of `V(t) = v0 + v1 t + v2 t^2`.
    v: [Vector; 3],
}

impl Frame {
    /// The frame of the pair `p`, `q` (center offset `o`) and the quartic coefficients.
    /// The base point faces `q` (where the crossings of a sane contact lie, near
    /// `t = 0`), so that the far point `X(inf) = -u0` lies well outside `q`; if it does
    /// not (deep or crossed pairs), the base is taken a quarter turn round, whichever
    /// side puts the far point farther out.
    #[inline(always)]
    fn new(p: &Ellipse, q: &Ellipse, o: &Offset) -> (Frame, [Real; 5]) {
        let f1 = q.axis;
        let (cr, sr) = (f1.dot(&p.axis), f1.dot(&perp(p.axis)));
        // NOTE: reciprocals, not divisions, on this hot path: the rounding they add is
        // an eps-relative change of the inputs, inside the error model.
        let (ia, ib) = (q.inv_a, q.inv_b);
        let l = [
            [cr * p.a * ia, sr * p.b * ia],
            [-sr * p.a * ib, cr * p.b * ib],
        ];
        let w = Vector::new(o.dq.x * ia, o.dq.y * ib);
        // Base point: p's support point along the center line (outward normal along
        // d), in the scaled frame the direction of (a (d.e1), b (d.e2)).
        let dn = Vector::new(p.a * o.dp.x, p.b * o.dp.y);
        let dn_len2 = dn.norm_squared();
        let (u0, rho) = if dn_len2 > 0.0 {
            (dn, dn_len2.sqrt())
        } else {
            (Vector::new(1.0, 0.0), 1.0)
        };
        let mut frame = Frame::with_base(l, w, u0, rho);
        let mut c = frame.quartic();
        // X(inf) well outside q: |L X(inf) - w|^2 - 1 = c4 / rho^2 >= 0.1.
        if c[4] < 0.1 * rho * rho {
            for u0 in [perp(frame.u0), -perp(frame.u0)] {
                let trial = Frame::with_base(l, w, u0, rho);
                let ct = trial.quartic();
                if ct[4] > c[4] {
                    frame = trial;
                    c = ct;
                }
            }
        }
        (frame, c)
    }

    /// The frame for base vector `u0` of length `rho`.
    #[inline(always)]
    fn with_base(l: [[Real; 2]; 2], w: Vector, u0: Vector, rho: Real) -> Frame {
        let apply =
            |x: Vector| Vector::new(l[0][0] * x.x + l[0][1] * x.y, l[1][0] * x.x + l[1][1] * x.y);
        // V = (L u0 - rho w) + 2 L perp(u0) t - (L u0 + rho w) t^2.
        let lu = apply(u0);
        let rw = w * rho;
        Frame {
            w,
            u0,
            rho,
            v: [lu - rw, apply(perp(u0)) * 2.0, -lu - rw],
        }
    }

    /// The point `X(t)` on the unit circle.
    #[inline]
    fn circle(&self, t: Real) -> Vector {
        let s = 1.0 / (self.rho * (1.0 + t * t));
        (self.u0 * (1.0 - t * t) + perp(self.u0) * (2.0 * t)) * s
    }

    /// `P(t)` and `P'(t) / 2` from `V(t)` (see the module doc).
    #[inline(always)]
    fn eval(&self, t: Real) -> (Real, Real) {
        let [v0, v1, v2] = self.v;
        // NOTE: v0 + v1 t and v2 t^2 side by side (not Horner's rule), and half the
        // slope: each shortens the chain of dependent operations of a Halley step.
        let t2 = t * t;
        let v = (v0 + v1 * t) + v2 * t2;
        let dv = v1 + v2 * (2.0 * t);
        let s = self.rho + self.rho * t2;
        (
            v.norm_squared() - s * s,
            v.dot(&dv) - (2.0 * self.rho * t) * s,
        )
    }

    /// [`Frame::eval`] at two points, componentwise in lockstep (so that it vectorises).
    #[inline(always)]
    fn eval_pair(&self, t: [Real; 2]) -> ([Real; 2], [Real; 2]) {
        let mut out = ([0.0; 2], [0.0; 2]);
        for k in 0..2 {
            (out.0[k], out.1[k]) = self.eval(t[k]);
        }
        out
    }

    /// Coefficients (low order first) of `P(t) = |V(t)|^2 - rho^2 (1 + t^2)^2`.
    #[inline(always)]
    fn quartic(&self) -> [Real; 5] {
        let [v0, v1, v2] = self.v;
        let r2 = self.rho * self.rho;
        [
            v0.norm_squared() - r2,
            2.0 * v0.dot(&v1),
            v1.norm_squared() + 2.0 * v0.dot(&v2) - 2.0 * r2,
            2.0 * v1.dot(&v2),
            v2.norm_squared() - r2,
        ]
    }
}

/// `t = tan(psi/2)` of the directions of `x1` and `x2`, points near the circle of
/// radius `r`, from the direction of the base vector `u0`, given `r_u = r |u0|`, or
/// `None` if one is near the far side `psi = pi`, where `t` blows up.
#[inline(always)]
fn parameter_pair(u0: Vector, x1: Vector, x2: Vector, r_u: Real) -> Option<(Real, Real)> {
    // tan(psi/2) = sin / (1 + cos), taking |x| = r (and both times |x| |u0|): only a
    // guess for Halley, and x is last step's crossing, within a step's motion of the
    // circle. Refuse within ~25 degrees of the far side. One division for both.
    let (n1, n2) = (r_u + x1.dot(&u0), r_u + x2.dot(&u0));
    if !(n1 > 0.1 * r_u && n2 > 0.1 * r_u) {
        return None;
    }
    let inv = 1.0 / (n1 * n2);
    Some((x1.dot(&perp(u0)) * n2 * inv, x2.dot(&perp(u0)) * n1 * inv))
}

/// Contact of ellipses `p` and `q` by the chord method (docs/design.md section 2).
///
/// Cheap rejections first (bounding circles, then the support functions along the
/// center line and, for a pair without `warm`, along a second axis); then the real
/// crossings of the two boundaries, the roots of the quartic of the module doc, found
/// by Halley's method from good guesses and verified (else isolated between critical
/// points), their values always evaluated from `V(t)`, so that every regime reaches the
/// accuracy double precision allows (`docs/geometry.md` lists the measured errors).
///
/// With two crossings `P1, P2` the normal is perpendicular to the chord, oriented so
/// that `normal . (c_q - c_p) > 0` (when that is exactly 0, from `p`'s center towards
/// the chord midpoint), the point is the chord midpoint and the overlap
/// `h_p(n) + h_q(-n) - n . (c_q - c_p)` (`h` the support function), clamped at 0.
///
/// Four crossings (two elongated ellipses crossing deeply) are counted in
/// `crossings`. Fallback: of the four arcs between consecutive crossings, the two
/// crossings closest together (Euclidean distance) are dropped and the chord is taken
/// through the other two. At the transitions between two and four crossings the
/// dropped pair is the one that has just appeared (two nearly coincident points), so
/// the result is continuous there; it is symmetric in `p`, `q`.
///
/// No crossing: `Contained` if one center lies inside the other ellipse, else
/// `Separated`. A tangency (double crossing) is not a crossing: it reports
/// `Separated`, which docs/design.md section 2 allows.
///
/// `warm`: the `chord` of this pair at the previous step. Halley's method from it
/// replaces the full solve when it converges to two distinct crossings and the
/// quartic, deflated by them, provably has no other real root; otherwise the full
/// solve runs. Both give the same crossings to rounding.
///
/// NOTE: inlined into every caller (the pair loop's, through the dispatcher, is the
/// hot one), so that the rejections run in the caller's registers and, in the pair
/// loop's AVX copy, are compiled for AVX; the kernel past them is out of line
/// ([`chord_method`]).
#[inline(always)]
pub fn ellipse_ellipse(
    p: &Ellipse,
    q: &Ellipse,
    warm: Option<&[Vector; 2]>,
) -> Proximity<EllipseContact> {
    let d = q.center - p.center;
    let d2 = d.norm_squared();
    let reach = p.bounding_radius() + q.bounding_radius();
    if d2 >= reach * reach {
        return Proximity::Separated;
    }
    let o = Offset::new(p, q, d);
    // Separating axis along the center line (h of the unnormalised d is |d| times h
    // of the unit vector).
    let (hp1, hp2) = (p.a * o.dp.x, p.b * o.dp.y);
    let (hq1, hq2) = (q.a * o.dq.x, q.b * o.dq.y);
    if separates(d2, hp1 * hp1 + hp2 * hp2, hq1 * hq1 + hq2 * hq2) {
        return Proximity::Separated;
    }
    chord_method(p, q, warm)
}

/// Whether the CPU has AVX, once [`chord_method_detected`] has asked (false before).
#[cfg(target_arch = "x86_64")]
static AVX: AtomicBool = AtomicBool::new(false);

/// The chord method for a pair that passed the cheap rejections.
/// NOTE: the kernel itself is out of line, so that the rejections, which most candidate
/// pairs of a neighbour list end in, stay small in the caller; this choice of its copy
/// inlines there too (a call level less on every pair that reaches the kernel). On
/// x86-64 CPUs with AVX its body is compiled for AVX too and that copy is taken: the
/// three-operand instructions drop most of the register copies of the SSE2 baseline,
/// while every arithmetic operation stays the same IEEE operation (AVX adds no fused
/// multiply-add), so both copies give the same results bit for bit. (A copy for
/// AVX-512VL, whose 32 registers take a third of the stack traffic off, measured 5 %
/// slower on the step bench.) Every path here ends in a tail call with the caller's
/// three arguments, so that the rejections before it need no stack frame: the
/// detection, which calls into `std` the first time, is out of line, and the kernel
/// takes the center offset from the centers again rather than on the stack.
#[inline(always)]
fn chord_method(p: &Ellipse, q: &Ellipse, warm: Option<&[Vector; 2]>) -> Proximity<EllipseContact> {
    #[cfg(target_arch = "x86_64")]
    if AVX.load(Ordering::Relaxed) {
        // SAFETY: the CPU supports AVX (`AVX` is set only once it was detected).
        return unsafe { chord_method_avx(p, q, warm) };
    }
    chord_method_detected(p, q, warm)
}

/// [`chord_method`] before AVX is known to be there: detects it (and records it in
/// `AVX`), then takes the copy it allows.
#[inline(never)]
fn chord_method_detected(
    p: &Ellipse,
    q: &Ellipse,
    warm: Option<&[Vector; 2]>,
) -> Proximity<EllipseContact> {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx") {
        AVX.store(true, Ordering::Relaxed);
        // SAFETY: the CPU supports AVX (detected just above).
        return unsafe { chord_method_avx(p, q, warm) };
    }
    chord_body(p, q, warm)
}

/// [`chord_body`] compiled for AVX (see [`chord_method`]).
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
#[inline(never)]
fn chord_method_avx(
    p: &Ellipse,
    q: &Ellipse,
    warm: Option<&[Vector; 2]>,
) -> Proximity<EllipseContact> {
    chord_body(p, q, warm)
}

/// The body of [`chord_method`].
#[inline(always)]
fn chord_body(p: &Ellipse, q: &Ellipse, warm: Option<&[Vector; 2]>) -> Proximity<EllipseContact> {
    // NOTE: recomputed rather than passed (the same operations as the rejections'), so
    // that the rejections keep them in registers and call the kernel without a frame.
    let d = q.center - p.center;
    let o = Offset::new(p, q, d);
    // A pair that did not touch at the last step is most often a near miss, which
    // would take the full solve: one more separating axis first. (One that touched
    // almost surely still does.)
    if warm.is_none() && o.separated_across(p, q) {
        return Proximity::Separated;
    }
    let (frame, c) = Frame::new(p, q, &o);
    // Fast path: Halley from last step's crossings, else from the Padé approximant of
    // the quartic at the base point, else from its quadratic model at its minimum near
    // the base point; taken only when it provably found the only two crossings.
    let from =
        |guess: Option<(Real, Real)>| guess.and_then(|(a, b)| two_crossings(&frame, &c, a, b));
    // NOTE: `if`s, not `Option::or_else`, which is not inlined into the AVX copy.
    let mut fast = warm.and_then(|pts| from(warm_guesses(p, &frame, pts)));
    if fast.is_none() {
        fast = from(pade_guesses(&c));
    }
    let found = match fast {
        Some((t1, t2)) => Some((t1, t2, 2)),
        None => slow_crossings(frame, c, p),
    };
    let Some((t1, t2, crossings)) = found else {
        // No crossing: nested iff one center lies inside the other ellipse.
        let dn = Vector::new(o.dp.x / p.a, o.dp.y / p.b);
        return if dn.norm_squared() < 1.0 || frame.w.norm_squared() < 1.0 {
            Proximity::Contained
        } else {
            Proximity::Separated
        };
    };

    // The chord in the scaled frame, without cancellation as t1 -> t2: with
    // k = -(t1 + t2) u0 + (1 - t1 t2) perp(u0) and s = 1 + t^2 (so |k|^2 = rho^2 s1 s2),
    // the half chord is (X(t2) - X(t1)) / 2 = (t2 - t1) k / (rho s1 s2) and the midpoint
    // (X(t1) + X(t2)) / 2 = -(1 + t1 t2) perp(k) / (rho s1 s2).
    let tt = t1 * t2;
    let k = frame.u0 * (-(t1 + t2)) + perp(frame.u0) * (1.0 - tt);
    let s12 = (1.0 + t1 * t1) * (1.0 + t2 * t2);
    let inv = 1.0 / (frame.rho * s12);
    let to_world = |x: Vector| p.axis * (p.a * x.x) + perp(p.axis) * (p.b * x.y);
    let wk = to_world(k);
    let mid = to_world(perp(k)) * (-(1.0 + tt) * inv);
    let half = wk * ((t2 - t1) * inv);
    let (x1, x2) = (mid - half, mid + half);
    // The normal, not yet normalised: g = perp(chord) in the world frame.
    let mut g = perp(wk);
    let mut side = g.dot(&o.d);
    if side < 0.0 || (side == 0.0 && g.dot(&mid) < 0.0) {
        g = -g;
        side = -side;
    }
    // The supports of g are |g| times those of the normal: in p's body frame g is
    // perp(diag(a, b) k), so h_p(g) = a b |k| = a b rho sqrt(s1 s2); h_q(g) from q's
    // body frame. Then one reciprocal normalises the normal and the overlap, and the
    // three square roots are independent.
    let inv_len = 1.0 / g.norm();
    let hp = p.a * p.b * frame.rho * s12.sqrt();
    let overlap = (hp + q.support(g) - side) * inv_len;
    let normal = g * inv_len;
    // With two crossings P < 0 between them exactly when the far point is outside q
    // (c4 > 0): then the arc from x1 counter-clockwise to x2 is the one inside q.
    let (c1, c2) = if c[4] > 0.0 { (x1, x2) } else { (x2, x1) };
    Proximity::Touching(EllipseContact {
        contact: Contact {
            overlap: overlap.max(0.0),
            normal,
            point: p.center + mid,
        },
        chord: [p.center + c1, p.center + c2],
        crossings,
    })
}

/// The crossings, and their count, where the fast guesses failed: Halley's method from
/// the quadratic model's guesses, else the full solve (with the four-crossing
/// fallback); `None` if there is no crossing.
/// NOTE: out of line, and given the frame and the coefficients by value: the
/// references to them that the calls here take would otherwise keep them in memory on
/// the fast path too (stored there on every call).
#[inline(never)]
fn slow_crossings(frame: Frame, c: [Real; 5], p: &Ellipse) -> Option<(Real, Real, u8)> {
    if let Some((t1, t2)) = pair_guesses(&c).and_then(|(a, b)| two_crossings(&frame, &c, a, b)) {
        return Some((t1, t2, 2));
    }
    let (roots, n) = quartic_real_roots(&c, &|t| {
        let (p, half_slope) = frame.eval(t);
        (p, 2.0 * half_slope)
    });
    match n {
        0 => None,
        4 => {
            let (t1, t2) = four_crossing_fallback(&frame, p, &roots);
            Some((t1, t2, 4))
        }
        // n is even (P has the sign of c4 at both ends); 2 here.
        _ => Some((roots[0], roots[1], 2)),
    }
}

/// Guesses for the crossings from last step's crossings `pts` (world frame).
#[inline(always)]
fn warm_guesses(p: &Ellipse, frame: &Frame, pts: &[Vector; 2]) -> Option<(Real, Real)> {
    // The points in p's scaled frame times a b, so that no reciprocal is needed.
    let ab = p.a * p.b;
    let scaled = |x: Vector| {
        let local = x - p.center;
        Vector::new(p.b * local.dot(&p.axis), p.a * local.dot(&perp(p.axis)))
    };
    parameter_pair(frame.u0, scaled(pts[0]), scaled(pts[1]), ab * frame.rho)
}

/// The two crossings near the guesses `ta`, `tb`, by Halley's method on `P` evaluated
/// from `V(t)`. Accepted only if both converge to distinct crossings where `P` falls
/// and rises, the far point is outside `q` (so the arc between them is inside `q`),
/// and the quartic divided by `(t - t1)(t - t2)` leaves a quadratic with clearly no
/// real root, i.e. there is no other crossing.
#[inline(always)]
fn two_crossings(frame: &Frame, c: &[Real; 5], ta: Real, tb: Real) -> Option<(Real, Real)> {
    if c[4] <= 0.0 {
        return None;
    }
    let ([ta, tb], [da, db]) = halley_pair(c, &|t| frame.eval_pair(t), [ta, tb])?;
    // The crossing where P falls first, then the one where it rises.
    let ((t1, d1), (t2, d2)) = if da < 0.0 {
        ((ta, da), (tb, db))
    } else {
        ((tb, db), (ta, da))
    };
    if !(t1 < t2 && d1 < 0.0 && d2 > 0.0) {
        return None;
    }
    // Synthetic division by t^2 - s t + p0.
    let (s, p0) = (t1 + t2, t1 * t2);
    let q2 = c[4];
    let q1 = c[3] + s * q2;
    let q0 = c[2] + s * q1 - p0 * q2;
    let disc = q1 * q1 - 4.0 * q2 * q0;
    // A clear margin: the cofactor's rounding is ~1e-13 of these terms.
    (disc < -1e-6 * (q1 * q1 + 4.0 * (q2 * q0).abs())).then_some((t1, t2))
}

/// The two crossings kept out of four (ascending parameters `r`, i.e. in
/// counter-clockwise order): drop the consecutive pair closest together.
fn four_crossing_fallback(frame: &Frame, p: &Ellipse, r: &[Real; 4]) -> (Real, Real) {
    let pts: [Vector; 4] = std::array::from_fn(|i| {
        let x = frame.circle(r[i]);
        Vector::new(p.a * x.x, p.b * x.y)
    });
    let mut drop = 0;
    let mut best = Real::INFINITY;
    for i in 0..4 {
        let gap = (pts[(i + 1) % 4] - pts[i]).norm_squared();
        if gap < best {
            best = gap;
            drop = i;
        }
    }
    // Keep the pair opposite the dropped one, in ascending order.
    let (i, j) = ((drop + 2) % 4, (drop + 3) % 4);
    (r[i.min(j)], r[i.max(j)])
}

#[cfg(test)]
mod tests {
    use super::super::perram_wertheim;
    use super::*;
    use crate::math::uniform_stream;
    use crate::shape::Disk;

    fn ell(x: Real, y: Real, a: Real, b: Real, angle: Real) -> Ellipse {
        Ellipse::new(Vector::new(x, y), a, b, angle).unwrap()
    }

    fn contact(p: &Ellipse, q: &Ellipse) -> EllipseContact {
        match ellipse_ellipse(p, q, None) {
            Proximity::Touching(c) => c,
            other => panic!("expected a contact, got {other:?}"),
        }
    }

    /// Implicit function of an ellipse: 0 on the boundary.
    fn implicit(e: &Ellipse, x: Vector) -> Real {
        let r = x - e.center;
        (r.dot(&e.axis) / e.a).powi(2) + (r.dot(&perp(e.axis)) / e.b).powi(2) - 1.0
    }

    #[test]
    fn equal_circles_match_disk_closed_form() {
        // Overlap 2 - 1.5 = 0.5; chord on x = 0.75, half-length sqrt(1 - 0.75^2).
        let c = contact(
            &ell(0.0, 0.0, 1.0, 1.0, 0.3),
            &ell(1.5, 0.0, 1.0, 1.0, -1.0),
        );
        assert!((c.contact.overlap - 0.5).abs() < 8.0 * Real::EPSILON);
        assert!((c.contact.normal - Vector::new(1.0, 0.0)).norm() < 8.0 * Real::EPSILON);
        assert!((c.contact.point - Vector::new(0.75, 0.0)).norm() < 8.0 * Real::EPSILON);
        let h = (1.0 - 0.75 * 0.75 as Real).sqrt();
        // Counter-clockwise along p: from below to above.
        assert!((c.chord[0] - Vector::new(0.75, -h)).norm() < 8.0 * Real::EPSILON);
        assert!((c.chord[1] - Vector::new(0.75, h)).norm() < 8.0 * Real::EPSILON);
        assert_eq!(c.crossings, 2);
    }

    #[test]
    fn aligned_ellipses_side_by_side() {
        // Two 2:1 ellipses stacked along y with overlap 0.1: by symmetry the normal
        // is +y, the point on x = 0 at y = 0.95, overlap 1 + 1 - 1.9.
        let c = contact(&ell(0.0, 0.0, 2.0, 1.0, 0.0), &ell(0.0, 1.9, 2.0, 1.0, 0.0));
        assert!((c.contact.overlap - 0.1).abs() < 16.0 * Real::EPSILON);
        assert!((c.contact.normal - Vector::new(0.0, 1.0)).norm() < 1e-14);
        assert!((c.contact.point - Vector::new(0.0, 0.95)).norm() < 1e-14);
    }

    #[test]
    fn chord_points_lie_on_both_boundaries() {
        let (p, q) = (ell(0.3, -0.2, 1.5, 0.4, 0.4), ell(1.2, 0.9, 0.9, 0.3, 2.1));
        let c = contact(&p, &q);
        for x in c.chord {
            assert!(implicit(&p, x).abs() < 1e-13, "{}", implicit(&p, x));
            assert!(implicit(&q, x).abs() < 1e-13, "{}", implicit(&q, x));
        }
        // The normal is perpendicular to the chord and points from p to q.
        let chord = c.chord[1] - c.chord[0];
        assert!(c.contact.normal.dot(&chord).abs() < 1e-13 * chord.norm());
        assert!(c.contact.normal.dot(&(q.center - p.center)) > 0.0);
    }

    #[test]
    fn rejections_and_containment() {
        let p = ell(0.0, 0.0, 2.0, 0.5, 0.0);
        // Far apart, and inside the bounding circles but separated along the line.
        assert_eq!(
            ellipse_ellipse(&p, &ell(5.0, 0.0, 1.0, 1.0, 0.0), None),
            Proximity::Separated
        );
        assert_eq!(
            ellipse_ellipse(&p, &ell(0.0, 1.6, 2.0, 0.5, 0.0), None),
            Proximity::Separated
        );
        // A near miss that passes both cheap tests (side by side, just apart).
        let near = ell(2.5, 1.2, 2.0, 0.5, 0.3);
        let res = ellipse_ellipse(&p, &near, None);
        assert_eq!(res, Proximity::Separated, "{res:?}");
        // Containment both ways.
        let small = ell(0.5, 0.1, 0.3, 0.2, 1.0);
        assert_eq!(ellipse_ellipse(&p, &small, None), Proximity::Contained);
        assert_eq!(ellipse_ellipse(&small, &p, None), Proximity::Contained);
    }

    #[test]
    fn crossed_ellipses_have_four_crossings() {
        // Nearly a plus sign: two 3:1 ellipses through the same center, 86 degrees apart.
        let (p, q) = (ell(0.0, 0.0, 3.0, 1.0, 0.0), ell(0.0, 0.0, 3.0, 1.0, 1.5));
        let c = contact(&p, &q);
        assert_eq!(c.crossings, 4);
        for x in c.chord {
            assert!(implicit(&p, x).abs() < 1e-13 && implicit(&q, x).abs() < 1e-13);
        }
    }

    #[test]
    fn warm_start_gives_the_cold_answer() {
        let (p, q) = (ell(0.3, -0.2, 1.5, 0.4, 0.4), ell(1.2, 0.9, 0.9, 0.3, 2.1));
        let cold = contact(&p, &q);
        // Move q a little, as one time step would, and warm start from the old chord.
        let q2 = ell(1.19, 0.9, 0.9, 0.3, 2.101);
        let cold2 = contact(&p, &q2);
        let warm2 = ellipse_ellipse(&p, &q2, Some(&cold.chord))
            .contact()
            .unwrap();
        assert!((warm2.contact.overlap - cold2.contact.overlap).abs() < 1e-15);
        assert!((warm2.contact.normal - cold2.contact.normal).norm() < 1e-14);
        for (w, c) in warm2.chord.iter().zip(cold2.chord) {
            assert!((w - c).norm() < 1e-14);
        }
        // A bogus warm start (both points the same) falls back to the full solve.
        let bogus = [cold.chord[0], cold.chord[0]];
        let fixed = ellipse_ellipse(&p, &q2, Some(&bogus)).contact().unwrap();
        assert!((fixed.contact.overlap - cold2.contact.overlap).abs() < 1e-15);
    }

    #[test]
    fn warm_start_along_a_trajectory_matches_cold_solves() {
        // q (elongated) sweeps across p: it approaches, crosses p into the
        // four-crossing regime, turns, and leaves. At every step the warm-started
        // result must be the cold one (to rounding), including the crossing count: the
        // warm path may only be taken when it is safe.
        let p = ell(0.0, 0.0, 1.0, 0.25, 0.3);
        let mut chord: Option<[Vector; 2]> = None;
        let (mut warm_taken, mut four, mut two) = (0, 0, 0);
        for k in 0..4000 {
            let s = k as Real / 4000.0;
            let q = ell(1.6 - 2.0 * s, 0.1 + 0.3 * s, 1.2, 0.2, 0.2 + 2.5 * s);
            let cold = ellipse_ellipse(&p, &q, None);
            let warm = ellipse_ellipse(&p, &q, chord.as_ref());
            match (cold, warm) {
                (Proximity::Touching(c), Proximity::Touching(w)) => {
                    assert_eq!(c.crossings, w.crossings, "step {k}");
                    assert!(
                        (c.contact.overlap - w.contact.overlap).abs() < 1e-14,
                        "step {k}"
                    );
                    assert!(
                        (c.contact.normal - w.contact.normal).norm() < 1e-12,
                        "step {k}"
                    );
                    assert!(
                        (c.contact.point - w.contact.point).norm() < 1e-13,
                        "step {k}"
                    );
                    if let Some(old) = chord {
                        let (frame, coef) =
                            Frame::new(&p, &q, &Offset::new(&p, &q, q.center - p.center));
                        let guess = warm_guesses(&p, &frame, &old);
                        let taken = guess.and_then(|(a, b)| two_crossings(&frame, &coef, a, b));
                        warm_taken += usize::from(taken.is_some());
                    }
                    four += usize::from(c.crossings == 4);
                    two += usize::from(c.crossings == 2);
                    chord = Some(w.chord);
                }
                (c, w) => {
                    assert_eq!(c, w, "step {k}");
                    chord = None;
                }
            }
        }
        // The sweep must exercise both regimes for this test to mean anything.
        assert!(four > 100, "{four} four-crossing steps");
        // Away from the transitions the warm start must actually be taken: all steps
        // with two crossings but the first few after each transition.
        assert!(
            warm_taken + 5 >= two,
            "warm start taken {warm_taken} of {two} times"
        );
    }

    #[cfg(target_arch = "x86_64")]
    #[test]
    fn the_avx_copy_gives_the_same_bits() {
        if !std::arch::is_x86_feature_detected!("avx") {
            return;
        }
        // Pairs from touching to crossed (overlaps up to half the support sum, aspect
        // 1-6), cold and warm-started from the chord of a slightly different pose.
        let mut uniform = uniform_stream(12345);
        let mut touching = 0;
        for _ in 0..20_000 {
            let b = 0.2 + uniform();
            let p = ell(
                uniform(),
                uniform(),
                b * (1.0 + 5.0 * uniform()),
                b,
                7.0 * uniform(),
            );
            let u = crate::math::unit(7.0 * uniform());
            let q0 = ell(
                0.0,
                0.0,
                0.5 + uniform(),
                0.3 + 0.3 * uniform(),
                7.0 * uniform(),
            );
            let q = crate::contact::placed(&p, &q0, u, 1.0 - 0.5 * uniform() * uniform());
            let cold = chord_body(&p, &q, None);
            // SAFETY: AVX was detected above.
            assert_eq!(unsafe { chord_method_avx(&p, &q, None) }, cold);
            if let Proximity::Touching(c) = cold {
                touching += 1;
                let shift = Vector::new(1e-5 * uniform(), -1e-5 * uniform());
                let q2 = Ellipse::new_unchecked(q.center + shift, q.a, q.b, q.axis);
                let warm = chord_body(&p, &q2, Some(&c.chord));
                // SAFETY: as above.
                let avx = unsafe { chord_method_avx(&p, &q2, Some(&c.chord)) };
                assert_eq!(avx, warm);
            }
        }
        assert!(touching > 5_000, "{touching}");
    }

    #[test]
    fn second_axis_separates_only_separated_pairs() {
        // Pairs around touching (aspect 1-4, sizes within a factor 2) that pass the
        // center-line test: the second axis must never separate one that the
        // Perram–Wertheim contact function (exact, independent) finds touching, and
        // it must separate most of the near misses.
        let mut uniform = uniform_stream(2024);
        let (mut near, mut separated) = (0, 0);
        for _ in 0..50_000 {
            let (bp, bq) = (0.5 + 0.5 * uniform(), 0.5 + 0.5 * uniform());
            let p = ell(0.3, -0.1, bp * (1.0 + 3.0 * uniform()), bp, 7.0 * uniform());
            let q0 = ell(0.0, 0.0, bq * (1.0 + 3.0 * uniform()), bq, 7.0 * uniform());
            let u = crate::math::unit(7.0 * uniform());
            let q = crate::contact::placed(&p, &q0, u, 0.6 + 0.4 * uniform());
            let o = Offset::new(&p, &q, q.center - p.center);
            let across = o.separated_across(&p, &q);
            // Scaled by powers of 2 to the ends of the valid sizes: the same answer (no
            // square under- or overflows).
            for k in [(2.0 as Real).powi(-92), (2.0 as Real).powi(92)] {
                let scaled =
                    |e: &Ellipse| Ellipse::new_unchecked(e.center * k, e.a * k, e.b * k, e.axis);
                let (sp, sq) = (scaled(&p), scaled(&q));
                let so = Offset::new(&sp, &sq, sq.center - sp.center);
                assert_eq!(so.separated_across(&sp, &sq), across);
            }
            match perram_wertheim(&p, &q, None) {
                Proximity::Separated => {
                    near += 1;
                    separated += usize::from(across);
                }
                other => assert!(!across, "{p:?} {q:?} {other:?}"),
            }
        }
        assert!(near > 1_000, "{near}");
        assert!(separated * 10 > near * 9, "{separated} of {near}");
    }

    #[test]
    fn swapping_flips_the_normal() {
        let (p, q) = (ell(0.3, -0.2, 1.5, 0.4, 0.4), ell(1.2, 0.9, 0.9, 0.3, 2.1));
        let (a, b) = (contact(&p, &q), contact(&q, &p));
        assert!((a.contact.overlap - b.contact.overlap).abs() < 1e-14);
        assert!((a.contact.normal + b.contact.normal).norm() < 1e-14);
        assert!((a.contact.point - b.contact.point).norm() < 1e-14);
    }

    #[test]
    fn a_disk_as_its_circle_matches_disk_disk() {
        let d = Disk::new(Vector::new(0.2, 0.1), 0.5).unwrap();
        let e = ell(0.2, 0.95, 0.4, 0.4, 0.7);
        let c = ellipse_ellipse(&d.as_ellipse(), &e, None)
            .contact()
            .unwrap()
            .contact;
        let want = super::super::disk_disk(&d, &Disk::new(e.center, 0.4).unwrap())
            .contact()
            .unwrap();
        assert!((c.overlap - want.overlap).abs() < 8.0 * Real::EPSILON);
        assert!((c.normal - want.normal).norm() < 8.0 * Real::EPSILON);
        assert!((c.point - want.point).norm() < 8.0 * Real::EPSILON);
        let back = ellipse_ellipse(&e, &d.as_ellipse(), None)
            .contact()
            .unwrap()
            .contact;
        assert!((back.normal + want.normal).norm() < 8.0 * Real::EPSILON);
    }
}
