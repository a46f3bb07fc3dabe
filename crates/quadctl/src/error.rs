//! Typed errors of the library.
//!
//! Policy (after OpEn and PX4): the library never panics on bad *input*.
//! - A bad configuration is a [`ConfigError`]: the dotted key of the scenario file
//!   (`controller.hinf.w1`), the rule it breaks and the offending value.
//! - A library constructor that does not know the file format (a controller, a path) reports a
//!   [`ParamError`] in its own parameter names (`w1`); the scenario layer turns it into the
//!   [`ConfigError`] of the dotted key ([`ParamError::at`]).
//! - A controller that meets a non-finite number, or cannot factorise its matrix, returns a
//!   [`ControlError`]; the simulator ends the run with the `controller_error` termination.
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
    NotFinite {
        /// The offending value.
        value: f64,
    },
    /// Must be > 0.
    #[error("must be > 0, got {}", show(.value))]
    NotPositive {
        /// The offending value.
        value: f64,
    },
    /// Must be ≥ 0.
    #[error("must be >= 0, got {}", show(.value))]
    Negative {
        /// The offending value.
        value: f64,
    },
    /// Outside an interval; `range` says which, e.g. `(0, pi/2)`.
    #[error("must be in {range}, got {}", show(.value))]
    OutOfRange {
        /// The offending value.
        value: f64,
        /// The interval it must lie in, as the message writes it, e.g. `(0, pi/2)`.
        range: String,
    },
    /// A time or step that is not an integer multiple of the grid it must sit on.
    #[error("{} s is not an integer multiple of {step_name} = {} s", show(.value), show(.step))]
    NotOnGrid {
        /// The offending time \[s\].
        value: f64,
        /// The grid step it must be a multiple of \[s\].
        step: f64,
        /// The name of that step, e.g. `timing.plant_step_s`.
        step_name: String,
    },
    /// A time so long that its count of steps leaves the integer range of the simulator.
    #[error("{} s is too long: more than {} steps of {step_name} = {} s", show(.value), show(.max_steps), show(.step))]
    TooManySteps {
        /// The offending time \[s\].
        value: f64,
        /// The step it is counted in \[s\].
        step: f64,
        /// The name of that step, e.g. `timing.plant_step_s`.
        step_name: String,
        /// The largest count of steps allowed.
        max_steps: f64,
    },
    /// An integer that must be ≥ `min`.
    #[error("must be >= {min}, got {value}")]
    TooSmall {
        /// The offending value.
        value: i64,
        /// The smallest value allowed.
        min: i64,
    },
    /// An integer that must be ≤ `max` (named).
    #[error("must be <= {max_name} = {max}, got {value}")]
    TooLarge {
        /// The offending value.
        value: i64,
        /// The largest value allowed.
        max: i64,
        /// What the bound is, e.g. the parameter it comes from (`horizon`).
        max_name: String,
    },
    /// Any other rule, stated in words.
    #[error("{0}")]
    Other(String),
}

/// An error met inside a controller update. The simulator stops the run with the termination
/// [`crate::sim::Termination::ControllerError`], carrying this cause: a controller never turns a
/// NaN into a number.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ControlError {
    /// A measurement or reference handed to the controller is NaN or infinite.
    #[error("{controller}: non-finite input `{what}`")]
    NonFiniteInput {
        /// The controller that met it, e.g. `nonlinear H-infinity attitude`.
        controller: &'static str,
        /// The input found non-finite, e.g. `measurement`.
        what: &'static str,
    },
    /// A value computed inside the controller is NaN or infinite.
    #[error("{controller}: non-finite value in `{what}`")]
    NonFiniteOutput {
        /// The controller that met it, e.g. `nonlinear H-infinity attitude`.
        controller: &'static str,
        /// The computed quantity found non-finite, e.g. `tau_eta`.
        what: &'static str,
    },
    /// A matrix that must be positive definite could not be factorised.
    #[error("{controller}: `{what}` is not positive definite")]
    NotPositiveDefinite {
        /// The controller that met it, e.g. `nonlinear H-infinity attitude`.
        controller: &'static str,
        /// The matrix that could not be factorised, e.g. `QP Hessian`.
        what: &'static str,
    },
    /// A controller written outside the library (a Python object) failed: it raised, or it
    /// returned something that is not a command.
    #[error("{controller}: {message}")]
    External {
        /// The controller's name, e.g. `python`.
        controller: String,
        /// What it reported, e.g. the Python exception and its message.
        message: String,
    },
}

/// Small validators shared by every constructor that takes configuration; each returns the value
/// or the [`ConfigError`] naming `key`.
pub mod check {
    use super::{ConfigError, Rule};

    /// `value` must be finite.
    ///
    /// # Errors
    /// [`Rule::NotFinite`] at `key` for NaN or ±∞.
    pub fn finite(key: &str, value: f64) -> Result<f64, ConfigError> {
        if value.is_finite() {
            Ok(value)
        } else {
            Err(ConfigError::new(key, Rule::NotFinite { value }))
        }
    }

    /// `value` must be finite and > 0.
    ///
    /// # Errors
    /// [`Rule::NotFinite`] or [`Rule::NotPositive`] at `key`.
    pub fn positive(key: &str, value: f64) -> Result<f64, ConfigError> {
        finite(key, value)?;
        if value > 0.0 {
            Ok(value)
        } else {
            Err(ConfigError::new(key, Rule::NotPositive { value }))
        }
    }

    /// `value` must be finite and ≥ 0.
    ///
    /// # Errors
    /// [`Rule::NotFinite`] or [`Rule::Negative`] at `key`.
    pub fn non_negative(key: &str, value: f64) -> Result<f64, ConfigError> {
        finite(key, value)?;
        if value >= 0.0 {
            Ok(value)
        } else {
            Err(ConfigError::new(key, Rule::Negative { value }))
        }
    }

    /// `value` must be finite and in the open interval (lo, hi); `range` names it in the message.
    ///
    /// # Errors
    /// [`Rule::NotFinite`], or [`Rule::OutOfRange`] (with `range`) at `key` when `value` ≤ lo or
    /// ≥ hi.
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
    ///
    /// # Errors
    /// [`Rule::NotFinite`] at `key[i]` for the first non-finite element.
    pub fn finite_all(key: &str, values: &[f64]) -> Result<(), ConfigError> {
        for (i, v) in values.iter().enumerate() {
            finite(&format!("{key}[{i}]"), *v)?;
        }
        Ok(())
    }

    /// Every element > 0.
    ///
    /// # Errors
    /// [`Rule::NotFinite`] or [`Rule::NotPositive`] at `key[i]` for the first element that is
    /// not finite and > 0.
    pub fn positive_all(key: &str, values: &[f64]) -> Result<(), ConfigError> {
        for (i, v) in values.iter().enumerate() {
            positive(&format!("{key}[{i}]"), *v)?;
        }
        Ok(())
    }

    /// A count in \[min, max\]; `max_name` says what the maximum is in the message.
    ///
    /// # Errors
    /// [`Rule::TooSmall`] below `min`, [`Rule::TooLarge`] (with `max_name`) above `max`, at
    /// `key`.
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
    ///
    /// # Errors
    /// [`Rule::NotFinite`] or [`Rule::Negative`] at `key[i]` for the first element that is not
    /// finite and ≥ 0.
    pub fn non_negative_all(key: &str, values: &[f64]) -> Result<(), ConfigError> {
        for (i, v) in values.iter().enumerate() {
            non_negative(&format!("{key}[{i}]"), *v)?;
        }
        Ok(())
    }
}

/// `a`, `` `a` or `b` ``, `` `a`, `b` or `c` ``: a list of words as messages show it.
pub fn word_list(words: &[&str]) -> String {
    let quoted: Vec<String> = words.iter().map(|w| format!("`{w}`")).collect();
    match quoted.split_last() {
        None => String::new(),
        Some((last, [])) => last.clone(),
        Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
    }
}

/// A fieldless enum spelled as a word in scenario files: `WORDS`, `name()`, `from_name()`, and
/// (with the `serde` feature) `Serialize`/`Deserialize` as that word. A value that is not a
/// string is refused with the list of words (`expected one of the words `a` or `b``), a word
/// that is none of them with serde's `unknown variant` message.
macro_rules! word_enum {
    ($ty:ident { $($variant:ident = $word:literal),+ $(,)? }) => {
        impl $ty {
            /// Every word, in declaration order.
            pub const WORDS: &'static [&'static str] = &[$($word),+];

            /// The word of this value in a scenario file.
            pub fn name(self) -> &'static str {
                match self {
                    $($ty::$variant => $word),+
                }
            }

            /// The value spelled `word`, if any.
            pub fn from_name(word: &str) -> Option<Self> {
                match word {
                    $($word => Some($ty::$variant),)+
                    _ => None,
                }
            }
        }

        #[cfg(feature = "serde")]
        impl serde::Serialize for $ty {
            fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                s.serialize_str(self.name())
            }
        }

        #[cfg(feature = "serde")]
        impl<'de> serde::Deserialize<'de> for $ty {
            fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                struct Word;
                impl serde::de::Visitor<'_> for Word {
                    type Value = $ty;
                    fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                        write!(
                            f,
                            "one of the words {} (a quoted string)",
                            $crate::error::word_list($ty::WORDS)
                        )
                    }
                    fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<$ty, E> {
                        $ty::from_name(v).ok_or_else(|| E::unknown_variant(v, $ty::WORDS))
                    }
                }
                d.deserialize_str(Word)
            }
        }
    };
}
pub(crate) use word_enum;

/// A parameter of a library constructor that breaks a rule, in the constructor's own terms
/// (`name` is the parameter's name, e.g. `w1` or `horizon`): the library's numerics do not know
/// the scenario file. The scenario layer turns it into a [`ConfigError`] with the dotted key
/// (`controller.hinf.w1`) by [`ParamError::at`].
#[derive(Debug, Clone, PartialEq, Error)]
#[error("{name}: {rule}")]
pub struct ParamError {
    /// The parameter's name, e.g. `w1`, `horizon`, `q[2]`.
    pub name: String,
    /// The offending value, when it is a number.
    pub value: Option<f64>,
    /// The rule broken, with the offending value inside.
    pub rule: Rule,
}

impl ParamError {
    /// A new error for parameter `name`; the value is taken from `rule` when it holds one.
    pub fn new(name: impl Into<String>, rule: Rule) -> Self {
        let value = match &rule {
            Rule::NotFinite { value }
            | Rule::NotPositive { value }
            | Rule::Negative { value }
            | Rule::OutOfRange { value, .. }
            | Rule::NotOnGrid { value, .. }
            | Rule::TooManySteps { value, .. } => Some(*value),
            Rule::TooSmall { value, .. } | Rule::TooLarge { value, .. } => Some(*value as f64),
            _ => None,
        };
        Self {
            name: name.into(),
            value,
            rule,
        }
    }

    /// The [`ConfigError`] of this parameter at the key `key(name)`, e.g.
    /// `e.at(|n| format!("controller.hinf.{n}"))`. A bound named after another parameter
    /// (`must be <= horizon`) is renamed the same way.
    pub fn at(self, key: impl Fn(&str) -> String) -> ConfigError {
        let rule = match self.rule {
            Rule::TooLarge {
                value,
                max,
                max_name,
            } if !max_name.contains(' ') => Rule::TooLarge {
                value,
                max,
                max_name: key(&max_name),
            },
            rule => rule,
        };
        ConfigError::new(key(&self.name), rule)
    }

    /// The same error with its name (and a bound named after a parameter) prefixed:
    /// `height` + `horizon` → `height.horizon`.
    pub fn within(self, prefix: &str) -> Self {
        let e = self.clone().at(|n| format!("{prefix}.{n}"));
        Self {
            name: e.key,
            rule: e.rule,
            ..self
        }
    }
}

impl From<ConfigError> for ParamError {
    /// A [`ConfigError`] met while checking a parameter, with its key as the name.
    fn from(e: ConfigError) -> Self {
        Self::new(e.key, e.rule)
    }
}
