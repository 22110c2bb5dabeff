//! The disk pairs of a plain scene four at a time, in the four lanes of AVX registers.
//!
//! In a scene of disks under the linear law with the predicted dashpot, no rolling
//! resistance and no energy accounting ([`plain`]), the pair loops on AVX CPUs take
//! their pairs in blocks of four consecutive slots. The pairs of two grains (no wall,
//! no periodic image) of a block are evaluated in the lanes ([`four`]): each lane runs,
//! operation for operation, what the scalar path (`evaluate`: `disk_disk_levers`, then
//! `respond` with `LinearDashpot::force`) runs for its pair, each branch taken as a
//! blend of both sides, so that every lane gives the scalar path's bits (AVX has no
//! fused multiply-add, and its square roots and divisions are correctly rounded, as the
//! scalar ones are). A pair with a wall or across a periodic seam takes the scalar path
//! beside the lanes; a block with a pair found contained goes pair by pair through it.
//! Either way the loop hands each pair's force on in pair order (`done`), so the sums
//! onto the grains are the serial loop's, term for term.

use super::evaluate::{contained, evaluate};
use super::{History, PairContext, PairForce, PairLaws, PairSlot, Rolling};
use crate::law::LinearDashpot;
use crate::math::Vector;
use crate::world::energy::PairEnergy;
use std::arch::x86_64::*;

/// Whether the pair loop `<E, H, L, R>` at `cx` may take its pairs four at a time:
/// no energy accounting, no ellipse in the scene, the linear law with the predicted
/// dashpot ([`PairLaws::PLAIN`]), no rolling resistance, and the springs advancing.
#[inline(always)]
pub fn plain<const E: bool, H: History, L: PairLaws, R: Rolling>(cx: &PairContext) -> bool {
    !E && !H::ELLIPSES && L::PLAIN && !R::ACTIVE && cx.advance
}

/// Evaluates every pair (a [`plain`] loop), four at a time where a block allows it,
/// handing each pair's index, slot and force to `done` in pair order. Returns the first
/// pair found contained, if any. `base` is the index of the first pair.
///
/// # Safety
/// The CPU must support AVX (a caller compiled without it checks first).
#[target_feature(enable = "avx")]
pub fn blocks<const E: bool, H: History, L: PairLaws, R: Rolling>(
    base: usize,
    (slots, chords, springs): (&mut [PairSlot], &mut [H], &mut [R::Spring]),
    cx: &PairContext,
    model: (L, R),
    mut done: impl FnMut(usize, &PairSlot, PairForce),
) -> Option<usize> {
    let mut first = None;
    let mut scalar = |k: usize, slot: &mut PairSlot, first: &mut Option<usize>| {
        let mut unused = PairEnergy::default();
        let (history, spring) = (&mut chords[k], &mut springs[k]);
        let (inside, f) = evaluate::<E, H, L, R>(slot, history, spring, &mut unused, cx, model);
        if inside {
            contained(first, base + k);
        }
        f
    };
    // One law for every pair of a scene of one material, its lanes filled once.
    let single = (cx.materials == 1).then(|| Law::of([&cx.laws[0]; 4], cx.dt));
    let mut blocks = slots.chunks_exact_mut(4);
    let mut k = 0;
    for block in &mut blocks {
        let block: &mut [PairSlot; 4] = block.try_into().expect("a block of four");
        let mut other = |lane: usize, slot: &mut PairSlot| scalar(k + lane, slot, &mut first);
        let mut take = |lane: usize, slot: &PairSlot, f| done(k + lane, slot, f);
        if !four(block, cx, single.as_ref(), &mut other, &mut take) {
            for (lane, slot) in block.iter_mut().enumerate() {
                let f = scalar(k + lane, slot, &mut first);
                done(k + lane, slot, f);
            }
        }
        k += 4;
    }
    for (lane, slot) in blocks.into_remainder().iter_mut().enumerate() {
        let f = scalar(k + lane, slot, &mut first);
        done(k + lane, slot, f);
    }
    first
}

/// The laws of four pairs, one coefficient of all four in each register, with the
/// share of a sliding contact's excess its spring gives up (`LinearDashpot::force`).
struct Law {
    kn: __m256d,
    kt: __m256d,
    cn: __m256d,
    ct: __m256d,
    mu: __m256d,
    /// `kt dt / (kt dt + ct)` where `ct > 0`, else 1.
    share: __m256d,
}

impl Law {
    /// The lanes of `laws` at time step `dt`.
    #[inline]
    #[target_feature(enable = "avx")]
    fn of(laws: [&LinearDashpot; 4], dt: f64) -> Self {
        let lanes = |f: fn(&LinearDashpot) -> f64| {
            _mm256_set_pd(f(laws[3]), f(laws[2]), f(laws[1]), f(laws[0]))
        };
        let (kt, ct) = (lanes(|l| l.kt), lanes(|l| l.ct));
        let k = _mm256_mul_pd(kt, _mm256_set1_pd(dt));
        let damped = _mm256_cmp_pd::<_CMP_GT_OQ>(ct, _mm256_setzero_pd());
        let share = _mm256_div_pd(k, _mm256_add_pd(k, ct));
        Law {
            kn: lanes(|l| l.kn),
            kt,
            cn: lanes(|l| l.cn),
            ct,
            mu: lanes(|l| l.mu),
            share: _mm256_blendv_pd(_mm256_set1_pd(1.0), share, damped),
        }
    }
}

/// Four vectors, their x components in one register and their y in another.
#[derive(Clone, Copy)]
pub(crate) struct Xy {
    pub(crate) x: __m256d,
    pub(crate) y: __m256d,
}

/// The vectors `v`, lane `k` from `v[k]` (two 16-byte loads into each half, then one
/// unpack for the x and one for the y).
#[inline]
#[target_feature(enable = "avx")]
pub(crate) fn xy(v: [&Vector; 4]) -> Xy {
    let load = |v: &Vector| {
        // SAFETY: a `Vector` is two contiguous `f64`s.
        unsafe { _mm_loadu_pd(v.as_ptr()) }
    };
    // [x0 y0 x2 y2] and [x1 y1 x3 y3].
    let even = _mm256_insertf128_pd::<1>(_mm256_castpd128_pd256(load(v[0])), load(v[2]));
    let odd = _mm256_insertf128_pd::<1>(_mm256_castpd128_pd256(load(v[1])), load(v[3]));
    Xy {
        x: _mm256_unpacklo_pd(even, odd),
        y: _mm256_unpackhi_pd(even, odd),
    }
}

/// `[f(0), f(1), f(2), f(3)]` in the lanes.
#[inline(always)]
fn scalars(f: impl Fn(usize) -> f64) -> [f64; 4] {
    [f(0), f(1), f(2), f(3)]
}

/// The lanes of `a`, lane `k` from `a[k]`.
#[inline]
#[target_feature(enable = "avx")]
fn lanes(a: [f64; 4]) -> __m256d {
    _mm256_set_pd(a[3], a[2], a[1], a[0])
}

/// The lanes of `v` as an array.
#[inline]
#[target_feature(enable = "avx")]
pub(crate) fn array(v: __m256d) -> [f64; 4] {
    let mut a = [0.0; 4];
    // SAFETY: `a` holds four `f64`s.
    unsafe { _mm256_storeu_pd(a.as_mut_ptr(), v) };
    a
}

/// Evaluates the pairs of two grains in `block` in the lanes, as `evaluate` does each
/// (module docs), leaving each touching pair's force and history in its slot and
/// releasing those that no longer touch; `single` is the law of a scene of one
/// material. The other pairs of the block (with a wall or across a periodic seam) go
/// to `other` (the scalar path: lane, slot, giving the force). Each pair's lane, slot
/// and force (zero where it does not touch) then go to `done`, in order. Returns false,
/// with nothing written or handed on, if a pair is found contained: the whole block
/// then goes through the scalar path.
#[inline]
#[target_feature(enable = "avx")]
fn four(
    block: &mut [PairSlot; 4],
    cx: &PairContext,
    single: Option<&Law>,
    other: &mut impl FnMut(usize, &mut PairSlot) -> PairForce,
    done: &mut impl FnMut(usize, &PairSlot, PairForce),
) -> bool {
    let (n, grains) = (cx.particles.len(), cx.grains);
    let others = (0..4).fold(0, |m, k| {
        let s = &block[k];
        m | (((s.j as usize >= n) | (s.image != 0)) as i32) << k
    });
    let gi = block.each_ref().map(|s| &grains[s.i as usize]);
    // A lane left to the scalar path reads its first grain twice (and is not used).
    let gj = block.each_ref().map(|s| match s.j as usize {
        j if j < n => &grains[j],
        _ => &grains[s.i as usize],
    });
    let gathered;
    let law = match single {
        Some(law) => law,
        None => {
            let at = |k: usize| {
                &cx.laws[gi[k].material as usize * cx.materials + gj[k].material as usize]
            };
            gathered = Law::of([at(0), at(1), at(2), at(3)], cx.dt);
            &gathered
        }
    };
    let (sub, mul, add, div) = (_mm256_sub_pd, _mm256_mul_pd, _mm256_add_pd, _mm256_div_pd);
    let zero = _mm256_setzero_pd();
    let sign = _mm256_set1_pd(-0.0);
    let neg = |v: __m256d| _mm256_xor_pd(v, sign);

    // `disk_disk_levers`.
    let (pi, pj) = (xy(gi.map(|g| &g.position)), xy(gj.map(|g| &g.position)));
    let r_i = lanes(scalars(|k| gi[k].radius));
    let r_j = lanes(scalars(|k| gj[k].radius));
    let d = Xy {
        x: sub(pj.x, pi.x),
        y: sub(pj.y, pi.y),
    };
    let dist2 = add(mul(d.x, d.x), mul(d.y, d.y));
    let reach = add(r_i, r_j);
    let separated = _mm256_cmp_pd::<_CMP_GE_OQ>(dist2, mul(reach, reach));
    let dist = _mm256_sqrt_pd(dist2);
    let i_smaller = _mm256_cmp_pd::<_CMP_LT_OQ>(r_i, r_j);
    let small = _mm256_blendv_pd(r_j, r_i, i_smaller);
    let large = _mm256_blendv_pd(r_i, r_j, i_smaller);
    let inside = _mm256_cmp_pd::<_CMP_LE_OQ>(add(dist, small), large);
    if _mm256_movemask_pd(_mm256_andnot_pd(separated, inside)) & !others != 0 {
        return false;
    }
    let inverse2 = div(_mm256_set1_pd(1.0), dist2);
    let half = _mm256_set1_pd(0.5);
    let fraction = add(half, mul(mul(mul(half, sub(r_i, r_j)), reach), inverse2));
    let lever_i = mul(fraction, dist);
    let lever_j = sub(lever_i, dist);
    let overlap = sub(reach, dist);
    let scale = mul(dist, inverse2);
    let normal = Xy {
        x: mul(d.x, scale),
        y: mul(d.y, scale),
    };
    let point = Xy {
        x: add(pi.x, mul(d.x, fraction)),
        y: add(pi.y, mul(d.y, fraction)),
    };

    // `respond`: the rates at the contact point, by the predicted velocities.
    let tangent = Xy {
        x: neg(normal.y),
        y: normal.x,
    };
    let (vi, vj) = (xy(gi.map(|g| &g.predicted)), xy(gj.map(|g| &g.predicted)));
    let w_i = lanes(scalars(|k| gi[k].predicted_omega));
    let w_j = lanes(scalars(|k| gj[k].predicted_omega));
    let v = Xy {
        x: sub(vj.x, vi.x),
        y: sub(vj.y, vi.y),
    };
    let spin = sub(mul(lever_j, w_j), mul(lever_i, w_i));
    let rate_n = add(mul(v.x, normal.x), mul(v.y, normal.y));
    let rate_t = add(add(mul(v.x, tangent.x), mul(v.y, tangent.y)), spin);

    // The slip over the step, where the pair touched at the last evaluation.
    let touched = lanes(scalars(|k| if block[k].touching { -1.0 } else { 0.0 }));
    let old_n = xy(block.each_ref().map(|s| &s.normal));
    let old_x = xy(block.each_ref().map(|s| &s.point));
    let x = Xy {
        x: mul(half, add(old_x.x, point.x)),
        y: mul(half, add(old_x.y, point.y)),
    };
    let along = add(mul(old_n.x, d.x), mul(old_n.y, d.y));
    let sum = Xy {
        x: add(mul(old_n.x, dist), d.x),
        y: add(mul(old_n.y, dist), d.y),
    };
    let norm2 = mul(_mm256_set1_pd(2.0), add(dist2, mul(dist, along)));
    let dt = _mm256_set1_pd(cx.dt);
    let half_dt = _mm256_set1_pd(0.5 * cx.dt);
    // `Grain::midstep_along(x, sum, half)` of four grains.
    let midstep = |g: [&super::Grain; 4], position: Xy| {
        let u = xy(g.map(|g| &g.velocity));
        let omega = lanes(scalars(|k| g[k].omega));
        let center = Xy {
            x: sub(position.x, mul(u.x, half_dt)),
            y: sub(position.y, mul(u.y, half_dt)),
        };
        let crossed = sub(mul(sum.x, u.y), mul(sum.y, u.x));
        let r = Xy {
            x: sub(x.x, center.x),
            y: sub(x.y, center.y),
        };
        add(crossed, mul(omega, add(mul(r.x, sum.x), mul(r.y, sum.y))))
    };
    let rate = sub(midstep(gj, pj), midstep(gi, pi));
    let slip = div(mul(dt, rate), _mm256_sqrt_pd(norm2));
    let slip = _mm256_blendv_pd(zero, slip, touched);
    let held = lanes(scalars(|k| block[k].tangential_spring));
    let before = _mm256_blendv_pd(zero, held, touched);

    // `LinearDashpot::force`.
    let f_n = _mm256_max_pd(add(mul(law.kn, overlap), mul(law.cn, neg(rate_n))), zero);
    let spring = sub(before, mul(law.kt, slip));
    let trial = sub(spring, mul(law.ct, rate_t));
    let cap = mul(law.mu, f_n);
    let sliding = _mm256_cmp_pd::<_CMP_GT_OQ>(_mm256_andnot_pd(sign, trial), cap);
    let capped = _mm256_or_pd(_mm256_andnot_pd(sign, cap), _mm256_and_pd(sign, trial));
    let f_t = _mm256_blendv_pd(trial, capped, sliding);
    let slid = sub(spring, mul(law.share, sub(trial, f_t)));
    let spring = _mm256_blendv_pd(spring, slid, sliding);
    let force = Xy {
        x: add(mul(normal.x, f_n), mul(tangent.x, f_t)),
        y: add(mul(normal.y, f_n), mul(tangent.y, f_t)),
    };
    let torque_i = mul(neg(lever_i), f_t);
    let torque_j = mul(lever_j, f_t);

    let (separated, sliding) = (_mm256_movemask_pd(separated), _mm256_movemask_pd(sliding));
    let (fx, fy, t_i, t_j) = (
        array(force.x),
        array(force.y),
        array(torque_i),
        array(torque_j),
    );
    let (nx, ny, px, py) = (
        array(normal.x),
        array(normal.y),
        array(point.x),
        array(point.y),
    );
    let spring = array(spring);
    for (k, slot) in block.iter_mut().enumerate() {
        let f = if others >> k & 1 != 0 {
            other(k, slot)
        } else if separated >> k & 1 != 0 {
            if slot.touching {
                slot.release();
            }
            PairForce::default()
        } else {
            let force = Vector::new(fx[k], fy[k]);
            slot.force = force;
            slot.normal = Vector::new(nx[k], ny[k]);
            slot.point = Vector::new(px[k], py[k]);
            slot.touching = true;
            slot.sliding = sliding >> k & 1 != 0;
            slot.tangential_spring = spring[k];
            PairForce {
                force,
                torque: [t_i[k], t_j[k]],
            }
        };
        done(k, slot, f);
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::law::Material;
    use crate::math::Real;
    use crate::world::pairs::{Linear, NoChord, NoRolling};
    use crate::world::periodic::Periodic;
    use crate::world::spec::{ParticleSpec, SceneSpec, WallSpec};
    use crate::world::World;

    /// A pile of disks of `materials` materials in a box periodic along x, settled on a
    /// floor, its grains then jostled (so that pairs come into touch, leave it and
    /// slide), and with `contained` one grain moved onto another.
    fn jostled(materials: usize, contained: bool) -> World {
        let mut stream = crate::math::uniform_stream(3);
        let mut uniform = move || stream() - 0.5;
        let list: Vec<ParticleSpec> = (0..80)
            .map(|k| {
                let x = Vector::new(0.021 * (k % 10) as Real, 0.011 + 0.02 * (k / 10) as Real);
                let mut p = ParticleSpec::disk(x, 0.0105 * (1.0 + 0.2 * uniform()));
                p.material = (k % 3 == 0 && materials > 1) as u32;
                p
            })
            .collect();
        let floor = WallSpec {
            point: Vector::zeros(),
            normal: Vector::new(0.0, 1.0),
            material: 0,
        };
        let material = Material::from_row([2000.0, 3.0e4, 1.0e4, 5.0, 5.0, 0.5]);
        let mut spec = SceneSpec::new(list, vec![floor], material, 1e-4);
        if materials > 1 {
            spec.materials
                .push(Material::from_row([2500.0, 5.0e4, 2.0e4, 0.0, 8.0, 0.3]));
        }
        spec.periodic = Some(Periodic {
            x0: -0.0105,
            length: 0.21,
        });
        let mut world = World::new(&spec, Some(1)).unwrap();
        world.advance(300).unwrap();
        for g in &mut world.grains {
            g.position += Vector::new(uniform(), uniform()) * 8e-4;
            g.predicted += Vector::new(uniform(), uniform()) * 0.05;
            g.predicted_omega += 10.0 * uniform();
        }
        if contained {
            world.grains[41].position = world.grains[40].position;
        }
        world
    }

    /// The pairs of `w` evaluated in the lanes (`lanes`) or pair by pair by `evaluate`:
    /// the pair found contained, the slots and the forces, and the slots.
    fn run(w: &World, lanes: bool) -> (String, Vec<PairSlot>) {
        let mut slots = w.pairs.clone();
        let (mut chords, mut springs) = (vec![NoChord; slots.len()], vec![(); slots.len()]);
        let mut out = vec![PairForce::default(); slots.len()];
        let cx = w.pair_context();
        let model = (Linear, NoRolling);
        let found = if lanes {
            let arrays = (&mut slots[..], &mut chords[..], &mut springs[..]);
            let keep = |k: usize, _: &PairSlot, f| out[k] = f;
            // SAFETY: the CPU supports AVX (the test's caller checks).
            unsafe { blocks::<false, NoChord, _, _>(0, arrays, &cx, model, keep) }
        } else {
            let mut first = None;
            for (q, slot) in slots.iter_mut().enumerate() {
                let mut e = PairEnergy::default();
                let (h, s) = (&mut chords[q], &mut springs[q]);
                let (inside, f) = evaluate::<false, _, _, _>(slot, h, s, &mut e, &cx, model);
                if inside {
                    contained(&mut first, q);
                }
                out[q] = f;
            }
            first
        };
        (format!("{found:?} {slots:?} {out:?}"), slots)
    }

    /// The four-lane kernel gives the scalar path's bits, in blocks of two grains and in
    /// blocks with a wall or a periodic image, for pairs that keep touching, start,
    /// stop and slide, with one law or a table of them, and finds the same pair
    /// contained.
    #[test]
    fn the_lanes_give_the_bits_of_the_scalar_path() {
        if !std::arch::is_x86_feature_detected!("avx") {
            return;
        }
        for (materials, inside) in [(1, false), (2, false), (2, true)] {
            let w = jostled(materials, inside);
            let ((lanes, after), (scalar, _)) = (run(&w, true), run(&w, false));
            assert_eq!(lanes, scalar, "{materials} materials, contained {inside}");
            assert_eq!(lanes.starts_with("Some"), inside);
            // Every kind of lane and block is there.
            let count = |f: &dyn Fn(&PairSlot, &PairSlot) -> bool| {
                w.pairs.iter().zip(&after).filter(|(b, a)| f(b, a)).count()
            };
            let n = w.particles.len() as u32;
            assert!(count(&|b, a| b.touching && a.touching) > 30);
            assert!(count(&|b, a| !b.touching && a.touching) > 3);
            assert!(count(&|b, a| b.touching && !a.touching) > 3);
            assert!(count(&|_, a| a.sliding) > 3);
            assert!(count(&|_, a| a.j >= n) > 3);
            assert!(count(&|_, a| a.image != 0) > 3);
        }
    }
}
