//! Typed errors of the library.
//!
//! Policy (after OpEn and PX4): the library never panics on bad *input*.
//! - A bad configuration is a [`ConfigError`]: the dotted key of the scenario file
//!   (`controller.hinf.w1`), the rule it breaks and the offending value.
//! - A controller that meets a non-finite number, or cannot factorise its matrix, returns a
//!   [`ControlError`]; the simulator turns it into the `non_finite` termination.
//! - A divergence of the *plant* is not an error but a termination status
//!   ([`crate::sim::Termination`]).

use thiserror::Error;

/// A number as a message shows it: plain in a readable range, scientific otherwise (never a
/// 300-digit expansion of 1e300), and always enough digits to tell the value apart.
pub fn show(value: &f64) -> String {
    let a = value.abs();
    if *value == 0.0 || !value.is_finite() || (1e-4..1e12).contains(&a) {
        format!("{value}")
    } else {
        format!("{value:e}")
    }
}

/// A configuration value that breaks a rule. `key` is the full dotted path of the value in the
/// scenario file (docs/scenario-file.md), e.g. `path.piece[2].duration_s`.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{key}: {rule}")]
pub struct ConfigError {
    /// Dotted path of the offending key.
    pub key: String,
    /// The rule broken, with the offending value inside.
    pub rule: Rule,
}

impl ConfigError {
    /// A new error for `key`.
    pub fn new(key: impl Into<String>, rule: Rule) -> Self {
        Self {
            key: key.into(),
            rule,
        }
    }
}

/// The rules a configuration value can break. Each carries the offending value.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum Rule {
    /// NaN or ±∞ where a finite number is needed.
    #[error("must be a finite number, got {}", show(.value))]
    NotFinite { value: f64 },
    /// Must be > 0.
    #[error("must be > 0, got {}", show(.value))]
    NotPositive { value: f64 },
    /// Must be ≥ 0.
    #[error("must be >= 0, got {}", show(.value))]
    Negative { value: f64 },
    /// Outside an interval; `range` says which, e.g. `(0, pi/2)`.
    #[error("must be in {range}, got {}", show(.value))]
    OutOfRange { value: f64, range: String },
    /// A time or step that is not an integer multiple of the grid it must sit on.
    #[error("{} s is not an integer multiple of {step_name} = {} s", show(.value), show(.step))]
    NotOnGrid {
        value: f64,
        step: f64,
        step_name: String,
    },
    /// A time so long that its count of steps leaves the integer range of the simulator.
    #[error("{} s is too long: more than {} steps of {step_name} = {} s", show(.value), show(.max_steps), show(.step))]
    TooManySteps {
        value: f64,
        step: f64,
        step_name: String,
        max_steps: f64,
    },
    /// An integer that must be ≥ `min`.
    #[error("must be >= {min}, got {value}")]
    TooSmall { value: i64, min: i64 },
    /// An integer that must be ≤ `max` (named).
    #[error("must be <= {max_name} = {max}, got {value}")]
    TooLarge {
        value: i64,
        max: i64,
        max_name: String,
    },
    /// A key that is required for this kind of table is missing.
    #[error("is required {context}")]
    Missing { context: String },
    /// A key that has no meaning in this context (e.g. `radius_m` in a `pieces` path).
    #[error("is not used {context}; remove it")]
    NotAllowed { context: String },
    /// Any other rule, stated in words.
    #[error("{0}")]
    Other(String),
}

/// An error met inside a controller update. The simulator stops the run with the termination
/// reason `non_finite` when it sees one: a controller never turns a NaN into a number.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ControlError {
    /// A measurement or reference handed to the controller is NaN or infinite.
    #[error("{controller}: non-finite input `{what}`")]
    NonFiniteInput {
        controller: &'static str,
        what: &'static str,
    },
    /// A value computed inside the controller is NaN or infinite.
    #[error("{controller}: non-finite value in `{what}`")]
    NonFiniteOutput {
        controller: &'static str,
        what: &'static str,
    },
    /// A matrix that must be positive definite could not be factorised.
    #[error("{controller}: `{what}` is not positive definite")]
    NotPositiveDefinite {
        controller: &'static str,
        what: &'static str,
    },
}

/// Small validators shared by every constructor that takes configuration; each returns the value
/// or the [`ConfigError`] naming `key`.
pub mod check {
    use super::{ConfigError, Rule};

    /// `value` must be finite.
    pub fn finite(key: &str, value: f64) -> Result<f64, ConfigError> {
        if value.is_finite() {
            Ok(value)
        } else {
            Err(ConfigError::new(key, Rule::NotFinite { value }))
        }
    }

    /// `value` must be finite and > 0.
    pub fn positive(key: &str, value: f64) -> Result<f64, ConfigError> {
        finite(key, value)?;
        if value > 0.0 {
            Ok(value)
        } else {
            Err(ConfigError::new(key, Rule::NotPositive { value }))
        }
    }

    /// `value` must be finite and ≥ 0.
    pub fn non_negative(key: &str, value: f64) -> Result<f64, ConfigError> {
        finite(key, value)?;
        if value >= 0.0 {
            Ok(value)
        } else {
            Err(ConfigError::new(key, Rule::Negative { value }))
        }
    }

    /// `value` must be finite and in the open interval (lo, hi); `range` names it in the message.
    pub fn open_interval(
        key: &str,
        value: f64,
        lo: f64,
        hi: f64,
        range: &str,
    ) -> Result<f64, ConfigError> {
        finite(key, value)?;
        if value > lo && value < hi {
            Ok(value)
        } else {
            Err(ConfigError::new(
                key,
                Rule::OutOfRange {
                    value,
                    range: range.to_string(),
                },
            ))
        }
    }

    /// Every element finite; the key of element i is `key[i]`.
    pub fn finite_all(key: &str, values: &[f64]) -> Result<(), ConfigError> {
        for (i, v) in values.iter().enumerate() {
            finite(&format!("{key}[{i}]"), *v)?;
        }
        Ok(())
    }

    /// Every element > 0.
    pub fn positive_all(key: &str, values: &[f64]) -> Result<(), ConfigError> {
        for (i, v) in values.iter().enumerate() {
            positive(&format!("{key}[{i}]"), *v)?;
        }
        Ok(())
    }

    /// The optional keys of a table whose `kind` decides which of them it takes: a key the kind
    /// needs must be present (`is required for a piece of kind "line"`), a key it does not use
    /// must be absent (`is not used for a piece of kind "hold"; remove it`).
    pub struct KindKeys {
        prefix: String,
        context: String,
    }

    impl KindKeys {
        /// For the table at `prefix` (e.g. `path.piece[2]`), a `what` (e.g. `a piece`) of `kind`.
        pub fn new(prefix: &str, what: &str, kind: &str) -> Self {
            Self {
                prefix: prefix.to_string(),
                context: format!("for {what} of kind \"{kind}\""),
            }
        }

        /// The full key of `name`.
        pub fn key(&self, name: &str) -> String {
            format!("{}.{name}", self.prefix)
        }

        /// The value of a key this kind needs.
        pub fn require<T>(&self, name: &str, value: Option<T>) -> Result<T, ConfigError> {
            value.ok_or_else(|| {
                ConfigError::new(
                    self.key(name),
                    Rule::Missing {
                        context: self.context.clone(),
                    },
                )
            })
        }

        /// A finite number this kind needs.
        pub fn require_finite(&self, name: &str, value: Option<f64>) -> Result<f64, ConfigError> {
            finite(&self.key(name), self.require(name, value)?)
        }

        /// A key this kind does not use must be absent.
        pub fn forbid(&self, name: &str, present: bool) -> Result<(), ConfigError> {
            if present {
                Err(ConfigError::new(
                    self.key(name),
                    Rule::NotAllowed {
                        context: self.context.clone(),
                    },
                ))
            } else {
                Ok(())
            }
        }
    }

    /// A count in [min, max]; `max_name` says what the maximum is in the message.
    pub fn count_in(
        key: &str,
        value: usize,
        min: usize,
        max: usize,
        max_name: &str,
    ) -> Result<usize, ConfigError> {
        if value < min {
            Err(ConfigError::new(
                key,
                Rule::TooSmall {
                    value: value as i64,
                    min: min as i64,
                },
            ))
        } else if value > max {
            Err(ConfigError::new(
                key,
                Rule::TooLarge {
                    value: value as i64,
                    max: max as i64,
                    max_name: max_name.to_string(),
                },
            ))
        } else {
            Ok(value)
        }
    }

    /// Every element ≥ 0.
    pub fn non_negative_all(key: &str, values: &[f64]) -> Result<(), ConfigError> {
        for (i, v) in values.iter().enumerate() {
            non_negative(&format!("{key}[{i}]"), *v)?;
        }
        Ok(())
    }
}
