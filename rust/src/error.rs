//! `DeemError`, the only error type the kernel returns.

use thiserror::Error;

/// Everything that can go wrong in the kernel.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum DeemError {
    /// An argument broke a rule; the message names the field, the rule and the value,
    /// e.g. `"ellipse.a must be finite and > 0, got -1"`.
    #[error("{0}")]
    InvalidInput(String),
    /// The state went non-finite (NaN or infinity) during a step.
    #[error("non-finite state at step {step} (time {time} s): particle {particle}")]
    NonFinite {
        /// Step counter of the step that produced it.
        step: u64,
        /// Simulated time at the end of that step [s].
        time: f64,
        /// The first particle (by index) with a non-finite position, angle or velocity.
        particle: usize,
    },
    /// A pair reached a state where one shape lies wholly inside the other.
    #[error("contained pair at step {step} (time {time} s): particle {particle} and {other}")]
    Contained {
        /// Step counter of the step that produced it.
        step: u64,
        /// Simulated time at the end of that step [s].
        time: f64,
        /// The lower index of the pair.
        particle: usize,
        /// The other particle.
        other: usize,
    },
}

impl DeemError {
    /// An `InvalidInput` error for `field`, stating the `rule` it broke and the `value` given.
    pub fn invalid(field: &str, rule: &str, value: impl std::fmt::Display) -> Self {
        DeemError::InvalidInput(format!("{field} {rule}, got {value}"))
    }
}

/// Checks that `value` is finite.
pub fn check_finite(field: &str, value: f64) -> Result<f64, DeemError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(DeemError::invalid(field, "must be finite", value))
    }
}

/// Largest length [m] the kernel accepts (coordinates, semi-axes, radii, wall points);
/// sizes must also be at least `1 / MAX_LENGTH`. The contact geometry works with up to
/// fourth powers of lengths: measured, it misclassifies pairs from sizes of 1e78 m
/// (overflow) and 1e-170 m (underflow) on (docs/robustness.md). Python's
/// `deem.scenario.MAX_LENGTH` is the same.
pub const MAX_LENGTH: f64 = 1e30;

/// Checks that `value` is a finite coordinate within `+-MAX_LENGTH`.
pub fn check_length(field: &str, value: f64) -> Result<f64, DeemError> {
    if check_finite(field, value)?.abs() <= MAX_LENGTH {
        Ok(value)
    } else {
        Err(DeemError::invalid(field, "must be within +-1e30 m", value))
    }
}

/// Checks that `value` is a finite size in `[1 / MAX_LENGTH, MAX_LENGTH]`.
pub fn check_size(field: &str, value: f64) -> Result<f64, DeemError> {
    if (1.0 / MAX_LENGTH..=MAX_LENGTH).contains(&check_positive(field, value)?) {
        Ok(value)
    } else {
        Err(DeemError::invalid(
            field,
            "must be in [1e-30, 1e30] m",
            value,
        ))
    }
}

/// Checks that `value` is finite and strictly positive.
pub fn check_positive(field: &str, value: f64) -> Result<f64, DeemError> {
    if value.is_finite() && value > 0.0 {
        Ok(value)
    } else {
        Err(DeemError::invalid(field, "must be finite and > 0", value))
    }
}
