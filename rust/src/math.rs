//! Scalar and vector aliases used throughout the kernel.

/// The floating-point type of every quantity in deem (SI units).
pub type Real = f64;
/// A 2D vector (also used for points): x horizontal, y up.
pub type Vector = nalgebra::Vector2<Real>;

/// The vector rotated by +90 degrees: `(-v.y, v.x)`.
#[inline]
pub fn perp(v: Vector) -> Vector {
    Vector::new(-v.y, v.x)
}

/// The unit vector at `angle` radians counter-clockwise from +x.
#[inline]
pub fn unit(angle: Real) -> Vector {
    let (s, c) = angle.sin_cos();
    Vector::new(c, s)
}

/// Uniform numbers in [0, 1) from a 64-bit LCG seeded with `seed` (the tests' random
/// scenes and pairs).
#[cfg(test)]
pub(crate) fn uniform_stream(mut seed: u64) -> impl FnMut() -> Real {
    move || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as Real / (1u64 << 53) as Real
    }
}

/// The 2D cross product (z component of `a x b`): `a.x b.y - a.y b.x`.
#[inline]
pub fn cross(a: Vector, b: Vector) -> Real {
    a.x * b.y - a.y * b.x
}
