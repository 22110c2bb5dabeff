//! Explicit second-order time integration (velocity Verlet, the leapfrog central
//! differences of Cundall's DEM written at full steps), translation and rotation.
//! Only free grains are integrated: bonded grains have no degrees of freedom.
//!
//! One step from `t` to `t + dt`:
//! 1. the drift ([`Drift`]): `v(t + dt/2) = v(t) + dt/2 a(t)`,
//!    `x(t + dt) = x(t) + dt v(t + dt/2)` (likewise `omega` and the angle), packing the
//!    grains for the pair loop as it goes;
//! 2. the contact forces at `x(t + dt)` (`pairs::evaluate`);
//! 3. the kick ([`Kick`]): `a(t + dt)` from the forces (gathered per grain from the
//!    pairs first when the pairs were evaluated in parallel),
//!    `v(t + dt) = v(t + dt/2) + dt/2 a(t + dt)`.
//!
//! The kick that closes a step and the drift that opens the next are one pass over the
//! grains ([`pass`]), each grain kicked, drifted and packed in turn, one parallel
//! loop: a run of steps has two loops a step (pairs, then kick and drift), each a
//! point where the threads wait for each other.

use super::fluid::Liquid;
use super::pairs::{Grain, Incidence, PairForce};
use super::particles::Particles;
use crate::math::{unit, Real, Vector};
use crate::parallel::{chunked, Executor};
use crate::shape::{Ellipse, ShapeKind};

/// The chunk `base..base + len` of `s`, for the loops' read-only arrays (so that the
/// compiler sees every index of the chunk in bounds; the chunks of the written arrays
/// are cut to `len` likewise).
#[inline(always)]
fn part<T>(s: &[T], base: usize, len: usize) -> &[T] {
    &s[base..base + len]
}

/// Where the kick takes each grain's contact force and torque from.
#[derive(Debug, Clone, Copy)]
pub enum Forces<'a> {
    /// Already summed into `Particles::force` and `torque` (the serial pair loop).
    Summed,
    /// Summed here per grain from each pair's force, in pair order, into
    /// `Particles::force` and `torque` (`Incidence::sums`, each chunk of grains before
    /// its kick).
    Gather(&'a [PairForce], &'a Incidence),
}

/// Step 3, the kick that closes a step: accelerations from the contact forces
/// (`forces`) plus the uniform field `field` (gravity minus the base acceleration),
/// then the second half kick of `dt / 2`.
#[derive(Debug, Clone, Copy)]
pub struct Kick<'a> {
    /// The contact forces.
    pub forces: Forces<'a>,
    /// The time step (0 for the accelerations alone).
    pub dt: Real,
    /// The uniform field [m/s^2].
    pub field: Vector,
}

/// Step 1, the drift that opens a step: half kick with `a(t)`, then drift the positions
/// and angles a full step `dt`, and pack every grain for the pair loop, each chunk while
/// it is in cache; with the broadphase's rebuild test (whether a grain ended farther
/// than `sqrt(limit)` from its position in `since`) taken in the same pass.
#[derive(Debug, Clone, Copy)]
pub struct Drift<'a> {
    /// The time step.
    pub dt: Real,
    /// Where the broadphase was built for each grain.
    pub since: &'a [Vector],
    /// The squared displacement from which the broadphase must be rebuilt.
    pub limit: Real,
}

/// What the grains move in: the accelerations of a grain under its contact force and
/// torque, and a half kick. One loop of [`pass`] is compiled for each.
pub trait Medium: Copy {
    /// The accelerations of grain `i` (body axis `axis`) under `force` and `torque`.
    fn accelerations(
        &self,
        i: usize,
        force: Vector,
        torque: Real,
        inverse: (Real, Real),
        axis: Vector,
    ) -> (Vector, Real);
    /// Grain `i`'s velocities after a half kick of `half` from `velocity` under
    /// `acceleration`, `closing` for the kick that closes a step.
    fn kick(
        &self,
        i: usize,
        velocity: (Vector, Real),
        acceleration: (Vector, Real),
        half: Real,
        axis: Vector,
        closing: bool,
    ) -> (Vector, Real);

    /// The uniform field of a dry scene, `None` in a liquid: the pass takes four disks
    /// at a time only in a dry scene ([`GrainChunk::grains_lanes`]).
    #[inline(always)]
    fn dry_field(&self) -> Option<Vector> {
        None
    }
}

/// A dry scene: the uniform field (gravity minus the base acceleration), a plain kick.
#[derive(Debug, Clone, Copy)]
pub struct Dry(pub Vector);

impl Medium for Dry {
    #[inline(always)]
    fn dry_field(&self) -> Option<Vector> {
        Some(self.0)
    }

    #[inline(always)]
    fn accelerations(
        &self,
        _: usize,
        force: Vector,
        torque: Real,
        (inverse_mass, inverse_inertia): (Real, Real),
        _: Vector,
    ) -> (Vector, Real) {
        (force * inverse_mass + self.0, torque * inverse_inertia)
    }

    #[inline(always)]
    fn kick(
        &self,
        _: usize,
        (v, w): (Vector, Real),
        (a, al): (Vector, Real),
        half: Real,
        _: Vector,
        _: bool,
    ) -> (Vector, Real) {
        (v + a * half, w + al * half)
    }
}

impl Medium for Liquid<'_> {
    #[inline(always)]
    fn accelerations(
        &self,
        i: usize,
        force: Vector,
        torque: Real,
        _: (Real, Real),
        axis: Vector,
    ) -> (Vector, Real) {
        Liquid::accelerations(self, i, force, torque, axis)
    }

    #[inline(always)]
    fn kick(
        &self,
        i: usize,
        velocity: (Vector, Real),
        acceleration: (Vector, Real),
        half: Real,
        axis: Vector,
        closing: bool,
    ) -> (Vector, Real) {
        Liquid::kick(self, i, velocity, acceleration, half, axis, closing)
    }
}

/// One pass over the grains: the `kick` that closes a step, then the `drift` that opens
/// the next, either or both, one parallel loop (each grain's kick and drift follow each
/// other; no grain reads another's). The drift packs the grains' state into `grains`
/// (`p.len()` of them, packed whole before by `Grain::pack`; `Grain::moved`). Returns
/// the first free grain whose state is no longer finite after the kick, if any, and
/// whether the drift moved a grain beyond the broadphase's limit. With a `liquid` the
/// kick's field is the liquid's (`Kick::field` unread), and the kicks solve its drag.
pub fn pass(
    p: &mut Particles,
    grains: &mut [Grain],
    kick: Option<Kick>,
    drift: Option<Drift>,
    liquid: Option<Liquid>,
    exec: &Executor,
) -> (Option<usize>, bool) {
    let n = p.len();
    let (inverse_mass, inverse_inertia) = (&p.inverse_mass, &p.inverse_inertia);
    let (shape, bonded) = (&p.shape, &p.bonded);
    let ellipses = p.any_ellipse;
    let body = |base: usize,
                force: &mut [Vector],
                torque: &mut [Real],
                acceleration: &mut [Vector],
                angular_acceleration: &mut [Real],
                velocity: &mut [Vector],
                omega: &mut [Real],
                position: &mut [Vector],
                angle: &mut [Real],
                ellipse: &mut [Ellipse],
                grains: &mut [Grain]| {
        let len = velocity.len();
        let mut chunk = GrainChunk {
            acceleration: &mut acceleration[..len],
            angular_acceleration: &mut angular_acceleration[..len],
            velocity,
            omega: &mut omega[..len],
            position: &mut position[..len],
            angle: &mut angle[..len],
            ellipse,
            grains: &mut grains[..len],
            inverse_mass: part(inverse_mass, base, len),
            inverse_inertia: part(inverse_inertia, base, len),
            shape: part(shape, base, len),
            bonded: part(bonded, base, len),
            ellipses,
            base,
        };
        let drift = drift.map(|d| (d.dt, part(d.since, base, len), d.limit));
        if let Some(Kick {
            forces: Forces::Gather(pair_forces, incidence),
            ..
        }) = kick
        {
            incidence.sums(pair_forces, base, force, torque);
        }
        let sums = (&force[..len], &torque[..len]);
        // One loop for each medium, compiled with the medium known.
        let (not_finite, moved) = match liquid {
            None => {
                let field = kick.map_or(Vector::zeros(), |k| k.field);
                chunk.sweep(kick, sums, drift, Dry(field))
            }
            Some(liquid) => chunk.sweep(kick, sums, drift, liquid),
        };
        (not_finite.map(|k| base + k), moved)
    };
    // A scene without ellipses keeps no `Particles::ellipse` to cut into chunks.
    if ellipses {
        chunked!(
            exec,
            n,
            (
                p.force,
                p.torque,
                p.acceleration,
                p.angular_acceleration,
                p.velocity,
                p.omega,
                p.position,
                p.angle,
                p.ellipse,
                grains
            ),
            |base,
             f: Vector,
             t: Real,
             a: Vector,
             al: Real,
             v: Vector,
             w: Real,
             x: Vector,
             th: Real,
             e: Ellipse,
             g: Grain| body(base, f, t, a, al, v, w, x, th, e, g),
            |(a, m): (Option<usize>, bool), (b, o)| (a.or(b), m | o)
        )
    } else {
        chunked!(
            exec,
            n,
            (
                p.force,
                p.torque,
                p.acceleration,
                p.angular_acceleration,
                p.velocity,
                p.omega,
                p.position,
                p.angle,
                grains
            ),
            |base,
             f: Vector,
             t: Real,
             a: Vector,
             al: Real,
             v: Vector,
             w: Real,
             x: Vector,
             th: Real,
             g: Grain| { body(base, f, t, a, al, v, w, x, th, &mut [], g) },
            |(a, m): (Option<usize>, bool), (b, o)| (a.or(b), m | o)
        )
    }
}

/// The arrays of a chunk of grains that [`pass`] reads and writes, all of one length.
struct GrainChunk<'a> {
    acceleration: &'a mut [Vector],
    angular_acceleration: &'a mut [Real],
    velocity: &'a mut [Vector],
    omega: &'a mut [Real],
    position: &'a mut [Vector],
    angle: &'a mut [Real],
    /// The chunk's `Particles::ellipse`, empty in a scene without ellipses.
    ellipse: &'a mut [Ellipse],
    grains: &'a mut [Grain],
    inverse_mass: &'a [Real],
    inverse_inertia: &'a [Real],
    shape: &'a [ShapeKind],
    bonded: &'a [bool],
    /// Whether the scene has an ellipse ([`Particles::any_ellipse`]).
    ellipses: bool,
    /// The index of the chunk's first grain.
    base: usize,
}

/// The kick of a chunk: the contact force and torque on grain `k` of the chunk as
/// `sums(k)`, half the kick's time step.
type ChunkKick<S> = Option<(S, Real)>;

/// The drift of a chunk: the time step, the chunk's part of [`Drift::since`], the limit.
type ChunkDrift<'a> = Option<(Real, &'a [Vector], Real)>;

impl GrainChunk<'_> {
    /// The chunk's kick and drift in `medium`, the sums read from the chunk's part of
    /// `Particles::force` and `torque` (`summed`, gathered there first when the pairs
    /// left their forces apart, `Forces::Gather`).
    #[inline(always)]
    fn sweep<M: Medium>(
        &mut self,
        kick: Option<Kick>,
        summed: (&[Vector], &[Real]),
        drift: ChunkDrift,
        medium: M,
    ) -> (Option<usize>, bool) {
        match kick {
            None => self.each(None::<(fn(usize) -> (Vector, Real), _)>, drift, medium),
            Some(Kick { dt, .. }) => {
                let (force, torque) = summed;
                let sums = |k: usize| (force[k], torque[k]);
                self.each(Some((sums, 0.5 * dt)), drift, medium)
            }
        }
    }

    /// [`GrainChunk::grains`], compiled once for each of `kick` and `drift` there or not.
    #[inline(always)]
    fn each<S: Fn(usize) -> (Vector, Real), M: Medium>(
        &mut self,
        kick: ChunkKick<S>,
        drift: ChunkDrift,
        medium: M,
    ) -> (Option<usize>, bool) {
        match (kick, drift) {
            (Some(kick), Some(drift)) => self.grains(Some(kick), Some(drift), medium),
            (Some(kick), None) => self.grains(Some(kick), None, medium),
            (None, Some(drift)) => self.grains(None::<(S, _)>, Some(drift), medium),
            (None, None) => (None, false),
        }
    }

    /// Kicks the free grains of the chunk (`kick`), then drifts them (`drift`, see
    /// [`Drift`]) and packs every grain's state, one grain after the other. Returns the
    /// first free grain whose state is not finite after the kick, if any, and whether
    /// the drift moved a grain farther than `sqrt(limit)` from its position in `since`.
    ///
    /// NOTE: one loop over the grains, not a loop for each of the kick, the drift and
    /// the packing: each grain's state is loaded once and stays in registers, and at
    /// 50,000 grains (past L2) the arrays are streamed once a step instead of up to
    /// three times.
    ///
    /// On x86-64 CPUs with AVX the loop runs a copy of itself compiled for AVX, the
    /// same IEEE operations (no fused multiply-add) with fewer register copies, as the
    /// pair loop does (`pairs::evaluate_all`).
    #[inline(always)]
    fn grains<S: Fn(usize) -> (Vector, Real), M: Medium>(
        &mut self,
        kick: ChunkKick<S>,
        drift: ChunkDrift,
        medium: M,
    ) -> (Option<usize>, bool) {
        #[cfg(target_arch = "x86_64")]
        if std::arch::is_x86_feature_detected!("avx") {
            // SAFETY: the CPU supports AVX (detected just above).
            return unsafe { self.grains_avx(kick, drift, medium) };
        }
        self.grains_body(kick, drift, medium)
    }

    /// [`GrainChunk::grains_body`] compiled for AVX (see [`GrainChunk::grains`]).
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx")]
    fn grains_avx<S: Fn(usize) -> (Vector, Real), M: Medium>(
        &mut self,
        kick: ChunkKick<S>,
        drift: ChunkDrift,
        medium: M,
    ) -> (Option<usize>, bool) {
        if let (Some(field), Some(kick), Some(drift)) = (medium.dry_field(), &kick, drift) {
            if !self.ellipses {
                return self.grains_lanes(kick, drift, field);
            }
        }
        self.grains_body(kick, drift, medium)
    }

    /// [`GrainChunk::grains_body`] with both the kick and the drift, in a dry scene of
    /// disks (in `field`), four free grains at a time in the lanes of AVX registers
    /// ([`four_grains`]), each lane the body's operations for its grain in the same order,
    /// so the same bits. A block of four with a bonded grain or a grain whose state is
    /// not finite after the kick, and the last grains short of four, go through
    /// the body itself.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx")]
    fn grains_lanes<S: Fn(usize) -> (Vector, Real)>(
        &mut self,
        (sums, half): &(S, Real),
        (dt, since, limit): (Real, &[Vector], Real),
        field: Vector,
    ) -> (Option<usize>, bool) {
        let len = self.velocity.len();
        let (mut first, mut moved) = (None, false);
        let mut k = 0;
        while k < len {
            let m = (len - k).min(4);
            let taken = (m == 4)
                .then(|| four_grains(self, k, (sums, *half), (dt, since, limit), field))
                .flatten();
            match taken {
                Some(far) => moved |= far,
                None => {
                    let mut part = self.part(k, m);
                    let kick = Some((|q| sums(k + q), *half));
                    let drift = Some((dt, &since[k..k + m], limit));
                    let (found, far) = part.grains_body(kick, drift, Dry(field));
                    if let Some(q) = found {
                        first.get_or_insert(k + q);
                    }
                    moved |= far;
                }
            }
            k += m;
        }
        (first, moved)
    }

    /// Grains `k..k + m` of the chunk, as a chunk of their own (in a scene without
    /// ellipses).
    #[cfg(target_arch = "x86_64")]
    fn part(&mut self, k: usize, m: usize) -> GrainChunk<'_> {
        let r = k..k + m;
        GrainChunk {
            acceleration: &mut self.acceleration[r.clone()],
            angular_acceleration: &mut self.angular_acceleration[r.clone()],
            velocity: &mut self.velocity[r.clone()],
            omega: &mut self.omega[r.clone()],
            position: &mut self.position[r.clone()],
            angle: &mut self.angle[r.clone()],
            ellipse: &mut [],
            grains: &mut self.grains[r.clone()],
            inverse_mass: &self.inverse_mass[r.clone()],
            inverse_inertia: &self.inverse_inertia[r.clone()],
            shape: &self.shape[r.clone()],
            bonded: &self.bonded[r],
            ellipses: false,
            base: self.base + k,
        }
    }

    /// The body of [`GrainChunk::grains`].
    // `x - x` below is the finiteness test, not a slip (see the comment there).
    #[allow(clippy::eq_op)]
    #[inline(always)]
    fn grains_body<S: Fn(usize) -> (Vector, Real), M: Medium>(
        &mut self,
        kick: ChunkKick<S>,
        drift: ChunkDrift,
        medium: M,
    ) -> (Option<usize>, bool) {
        let len = self.velocity.len();
        let (acceleration, alpha) = (
            &mut self.acceleration[..len],
            &mut self.angular_acceleration[..len],
        );
        let (velocity, omega) = (&mut self.velocity[..len], &mut self.omega[..len]);
        let (position, angle) = (&mut self.position[..len], &mut self.angle[..len]);
        let ellipse = &mut self.ellipse[..if self.ellipses { len } else { 0 }];
        let grains = &mut self.grains[..len];
        let (inverse_mass, inverse_inertia) =
            (&self.inverse_mass[..len], &self.inverse_inertia[..len]);
        let (shape, bonded) = (&self.shape[..len], &self.bonded[..len]);
        let since = drift.map(|(_, since, _)| &since[..len]);
        let (mut first, mut moved) = (None, false);
        for k in 0..len {
            if !bonded[k] {
                let (mut v, mut w) = (velocity[k], omega[k]);
                let (mut a, mut al) = (acceleration[k], alpha[k]);
                // The body axis a medium reads (a disk's: +x, `Particles::axis`).
                let body = if shape[k] == ShapeKind::Ellipse {
                    ellipse[k].axis
                } else {
                    Vector::new(1.0, 0.0)
                };
                if let Some((sums, half)) = &kick {
                    let (f, t) = sums(k);
                    let inverse = (inverse_mass[k], inverse_inertia[k]);
                    (a, al) = medium.accelerations(self.base + k, f, t, inverse, body);
                    acceleration[k] = a;
                    alpha[k] = al;
                    (v, w) = medium.kick(self.base + k, (v, w), (a, al), *half, body, true);
                    // `x - x` is 0 for a finite `x` and NaN otherwise (no test per
                    // component).
                    let (x, th) = (position[k], angle[k]);
                    let check = (x - x) + (v - v);
                    if check.x + check.y + (th - th) + (w - w) != 0.0 {
                        first.get_or_insert(k);
                    }
                }
                if let (Some((dt, _, limit)), Some(since)) = (drift, since) {
                    let half = 0.5 * dt;
                    (v, w) = medium.kick(self.base + k, (v, w), (a, al), half, body, false);
                    position[k] += v * dt;
                    angle[k] += w * dt;
                    moved |= (position[k] - since[k]).norm_squared() > limit;
                    // A disk's contacts never read its axis: skip the sin/cos. A scene
                    // without ellipses keeps no `ellipse` entries.
                    if shape[k] == ShapeKind::Ellipse {
                        ellipse[k].center = position[k];
                        ellipse[k].axis = unit(angle[k]);
                    } else if self.ellipses {
                        ellipse[k].center = position[k];
                    }
                }
                velocity[k] = v;
                omega[k] = w;
            }
            if let Some((dt, _, _)) = drift {
                grains[k].moved(
                    (position[k], velocity[k], omega[k]),
                    (acceleration[k], alpha[k]),
                    0.5 * dt,
                );
            }
        }
        (first, moved)
    }
}

/// Kicks and drifts the four free disks `k..k + 4` of `c` in the lanes and packs them
/// (see [`GrainChunk::grains_lanes`]), as the body does each: the kick's accelerations
/// `force / m + field` and `torque / I` from `sums` and its half step, the drift's
/// second half kick, the step and the test against `since` and `limit`. Returns whether
/// a grain moved past the limit, or `None`, with nothing written, if a grain is bonded
/// or its state is not finite after the kick.
#[cfg(target_arch = "x86_64")]
#[inline]
#[target_feature(enable = "avx")]
fn four_grains<S: Fn(usize) -> (Vector, Real)>(
    c: &mut GrainChunk,
    k: usize,
    (sums, half): (&S, Real),
    (dt, since, limit): (Real, &[Vector], Real),
    field: Vector,
) -> Option<bool> {
    use super::pairs::lanes::{array, xy, Xy};
    use std::arch::x86_64::*;
    let r = k..k + 4;
    if c.bonded[r.clone()].iter().any(|&b| b) {
        return None;
    }
    let (add, sub, mul) = (_mm256_add_pd, _mm256_sub_pd, _mm256_mul_pd);
    // Four consecutive `Vector`s of an array, x and y in a register each.
    let pairs = |v: &[Vector]| {
        let Xy { x, y } = xy(std::array::from_fn(|q| &v[q]));
        (x, y)
    };
    let scalars = |v: &[Real]| {
        let v = &v[..4];
        // SAFETY: four contiguous `f64`s.
        unsafe { _mm256_loadu_pd(v.as_ptr()) }
    };
    // The x's and y's back as four `Vector`s (lane `q` at `[q]`), in order in memory.
    let vectors = |(x, y): (__m256d, __m256d)| {
        let (even, odd) = (_mm256_unpacklo_pd(x, y), _mm256_unpackhi_pd(x, y));
        let mut out = [Vector::zeros(); 4];
        // SAFETY: four `Vector`s are eight contiguous `f64`s.
        unsafe {
            let p = out.as_mut_ptr() as *mut f64;
            _mm256_storeu_pd(p, _mm256_permute2f128_pd::<0x20>(even, odd));
            _mm256_storeu_pd(p.add(4), _mm256_permute2f128_pd::<0x31>(even, odd));
        }
        out
    };
    let sums: [(Vector, Real); 4] = std::array::from_fn(|q| sums(k + q));
    let f = pairs(&sums.map(|s| s.0));
    let t = _mm256_set_pd(sums[3].1, sums[2].1, sums[1].1, sums[0].1);
    let (inverse_mass, inverse_inertia) = (
        scalars(&c.inverse_mass[r.clone()]),
        scalars(&c.inverse_inertia[r.clone()]),
    );
    // `Dry::accelerations` and the kick's `Dry::kick`.
    let a = (
        add(mul(f.0, inverse_mass), _mm256_set1_pd(field.x)),
        add(mul(f.1, inverse_mass), _mm256_set1_pd(field.y)),
    );
    let alpha = mul(t, inverse_inertia);
    let (v, w) = (pairs(&c.velocity[r.clone()]), scalars(&c.omega[r.clone()]));
    let h = _mm256_set1_pd(half);
    let v = (add(v.0, mul(a.0, h)), add(v.1, mul(a.1, h)));
    let w = add(w, mul(alpha, h));
    // The finiteness test of the body: `x - x` is 0 for a finite `x`, NaN otherwise.
    let (x, th) = (pairs(&c.position[r.clone()]), scalars(&c.angle[r.clone()]));
    let check = (
        add(sub(x.0, x.0), sub(v.0, v.0)),
        add(sub(x.1, x.1), sub(v.1, v.1)),
    );
    let check = add(add(add(check.0, check.1), sub(th, th)), sub(w, w));
    if _mm256_movemask_pd(_mm256_cmp_pd::<_CMP_NEQ_UQ>(check, _mm256_setzero_pd())) != 0 {
        return None;
    }
    // The drift.
    let h = _mm256_set1_pd(0.5 * dt);
    let v = (add(v.0, mul(a.0, h)), add(v.1, mul(a.1, h)));
    let w = add(w, mul(alpha, h));
    let step = _mm256_set1_pd(dt);
    let x = (add(x.0, mul(v.0, step)), add(x.1, mul(v.1, step)));
    let th = add(th, mul(w, step));
    let s = pairs(&since[r.clone()]);
    let d = (sub(x.0, s.0), sub(x.1, s.1));
    let far = _mm256_cmp_pd::<_CMP_GT_OQ>(add(mul(d.0, d.0), mul(d.1, d.1)), _mm256_set1_pd(limit));
    // `Grain::moved`: the predicted velocities, by the drift's half step.
    let predicted = (add(v.0, mul(a.0, h)), add(v.1, mul(a.1, h)));
    let predicted_omega = add(w, mul(alpha, h));
    let (a, v, x, predicted) = (vectors(a), vectors(v), vectors(x), vectors(predicted));
    let (alpha, w, th, predicted_omega) =
        (array(alpha), array(w), array(th), array(predicted_omega));
    c.acceleration[r.clone()].copy_from_slice(&a);
    c.angular_acceleration[r.clone()].copy_from_slice(&alpha);
    c.velocity[r.clone()].copy_from_slice(&v);
    c.omega[r.clone()].copy_from_slice(&w);
    c.position[r.clone()].copy_from_slice(&x);
    c.angle[r.clone()].copy_from_slice(&th);
    for (q, g) in c.grains[r].iter_mut().enumerate() {
        g.position = x[q];
        g.velocity = v[q];
        g.predicted = predicted[q];
        g.omega = w[q];
        g.predicted_omega = predicted_omega[q];
    }
    Some(_mm256_movemask_pd(far) != 0)
}

#[cfg(all(test, target_arch = "x86_64"))]
mod tests {
    use super::*;
    use crate::law::Material;
    use crate::world::spec::{ParticleSpec, SceneSpec};

    /// The pass's AVX copy and its baseline give the same bits: disks and ellipses, one
    /// bonded, each kicked and drifted from arbitrary forces and velocities; and disks
    /// alone (the AVX copy's four-grain lanes), one bonded, some past the drift's
    /// limit, with and without a grain whose force is not finite.
    #[test]
    fn the_avx_copy_of_the_pass_gives_the_same_bits() {
        if !std::arch::is_x86_feature_detected!("avx") {
            return;
        }
        for (ellipses, broken) in [(true, None), (false, None), (false, Some(13))] {
            let mut stream = crate::math::uniform_stream(7);
            let mut uniform = move || stream() - 0.5;
            let list: Vec<ParticleSpec> = (0..42)
                .map(|k| {
                    let x = Vector::new(0.03 * k as Real, 0.01 * uniform());
                    let mut s = if ellipses && k % 3 == 0 {
                        ParticleSpec::ellipse(x, 0.012, 0.008, uniform())
                    } else {
                        ParticleSpec::disk(x, 0.01)
                    };
                    s.velocity = Vector::new(uniform(), uniform());
                    s.omega = 10.0 * uniform();
                    s.bonded = k == 5;
                    s
                })
                .collect();
            let m = Material::from_row([2000.0, 3e4, 1e4, 5.0, 5.0, 0.5]);
            let mut p = Particles::from_spec(&SceneSpec::new(list, vec![], m, 1e-4));
            for k in 0..p.len() {
                p.force[k] = Vector::new(uniform(), uniform());
                p.torque[k] = 1e-3 * uniform();
                p.acceleration[k] = Vector::new(uniform(), uniform());
                p.angular_acceleration[k] = 100.0 * uniform();
            }
            if let Some(k) = broken {
                p.force[k].x = Real::NAN;
            }
            let since = p.position.clone();
            let run = |mut p: Particles, avx: bool| {
                let mut grains = vec![Grain::default(); p.len()];
                let (force, torque) = (p.force.clone(), p.torque.clone());
                let (n, ellipses) = (p.len(), p.any_ellipse);
                let mut chunk = GrainChunk {
                    acceleration: &mut p.acceleration,
                    angular_acceleration: &mut p.angular_acceleration,
                    velocity: &mut p.velocity,
                    omega: &mut p.omega,
                    position: &mut p.position,
                    angle: &mut p.angle,
                    ellipse: &mut p.ellipse,
                    grains: &mut grains,
                    inverse_mass: &p.inverse_mass,
                    inverse_inertia: &p.inverse_inertia,
                    shape: &p.shape,
                    bonded: &p.bonded,
                    ellipses,
                    base: 0,
                };
                let sums = |k: usize| (force[k], torque[k]);
                let kick = Some((sums, 0.5e-4));
                let drift = Some((1e-4, &since[..n], 2.5e-9));
                let medium = Dry(Vector::new(0.3, -9.81));
                let found = if avx {
                    // SAFETY: the CPU supports AVX (tested above).
                    unsafe { chunk.grains_avx(kick, drift, medium) }
                } else {
                    chunk.grains_body(kick, drift, medium)
                };
                format!("{found:?} {grains:?} {p:?}")
            };
            let (avx, body) = (run(p.clone(), true), run(p, false));
            assert_eq!(avx, body, "ellipses {ellipses}, broken {broken:?}");
            let expected = format!("({:?}, ", broken);
            assert!(avx.starts_with(&expected), "{}", &avx[..20]);
        }
    }
}
