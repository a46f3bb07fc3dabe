//! The one check of a kind-keyed table: a table whose `kind` (in a `[[vary]]` table, `dist`)
//! decides which of its other keys it takes — `[path]`, `[[path.piece]]`, `[[disturbance]]`,
//! `[controller]`, `[controller.filter]`, `[plant]` of a scenario, `[[vary]]` of a campaign.
//!
//! Each such table is read first as the union of its kinds' keys (so that a bad type is reported
//! at its exact key); its kind's [`KindKeys`] then refuses the first key given that the kind does
//! not take ([`KindKeys::only`]) and a key the kind requires that is missing
//! ([`KindKeys::required`]), naming the key:
//!
//! ```text
//! `radius_m` is not a key of a path of kind "pieces" (it takes `kind`, `start_m`, `start_yaw_rad` or `piece`)
//! `center_m` is required for a piece of kind "arc"
//! ```
//!
//! ```
//! use quadctl::kind_keys::{KindError, KindKeys};
//! let hold = KindKeys::new("a piece", "hold", &["kind", "duration_s", "yaw_rad"]);
//! let e = hold.only(&[("to_m", true), ("center_m", false)]).unwrap_err();
//! assert_eq!(e, KindError::NotAKey { key: "to_m", of: hold });
//! assert_eq!(
//!     e.to_string(),
//!     "`to_m` is not a key of a piece of kind \"hold\" (it takes `kind`, `duration_s` or `yaw_rad`)"
//! );
//! ```

use crate::error::word_list;
use std::fmt;

/// The keys of one kind of a kind-keyed table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct KindKeys {
    /// The table, with its article, for messages: `a path`, `a piece`, `a plant`.
    pub what: &'static str,
    /// The kind's word: `circle`, `rotors`, `uniform`.
    pub kind: &'static str,
    /// The keys every kind of the table takes, named apart in the message ("besides … it takes
    /// …"); empty when [`KindKeys::keys`] lists them too.
    pub shared: &'static [&'static str],
    /// The keys this kind takes (besides [`KindKeys::shared`]).
    pub keys: &'static [&'static str],
}

/// A table that does not fit its kind; the message names the key.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum KindError {
    /// `key` is given, but the kind `of` does not take it.
    NotAKey {
        /// The key given.
        key: &'static str,
        /// The table's kind.
        of: KindKeys,
    },
    /// `key` is required by the kind `of` and missing.
    Required {
        /// The missing key.
        key: &'static str,
        /// The table's kind.
        of: KindKeys,
    },
}

impl std::error::Error for KindError {}

impl fmt::Display for KindError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            KindError::NotAKey { key, of } => {
                write!(
                    f,
                    "`{key}` is not a key of {} of kind \"{}\" (",
                    of.what, of.kind
                )?;
                if of.shared.is_empty() {
                    write!(f, "it takes {})", word_list(of.keys))
                } else {
                    let quoted = |keys: &[&str]| {
                        keys.iter()
                            .map(|k| format!("`{k}`"))
                            .collect::<Vec<_>>()
                            .join(", ")
                    };
                    write!(
                        f,
                        "besides {} it takes {})",
                        quoted(of.shared),
                        quoted(of.keys)
                    )
                }
            }
            KindError::Required { key, of } => write!(
                f,
                "`{key}` is required for {} of kind \"{}\"",
                of.what, of.kind
            ),
        }
    }
}

impl KindKeys {
    /// The kind `kind` of the table `what`, taking `keys` (every key, `kind` included).
    pub const fn new(
        what: &'static str,
        kind: &'static str,
        keys: &'static [&'static str],
    ) -> Self {
        Self {
            what,
            kind,
            shared: &[],
            keys,
        }
    }

    /// Whether this kind takes `key`.
    pub fn takes(&self, key: &str) -> bool {
        self.shared.contains(&key) || self.keys.contains(&key)
    }

    /// Refuses the first key of `given` (key, whether the table gives it) that this kind does
    /// not take.
    ///
    /// # Errors
    /// [`KindError::NotAKey`] naming that key.
    pub fn only(&self, given: &[(&'static str, bool)]) -> Result<(), KindError> {
        match given.iter().find(|(key, there)| *there && !self.takes(key)) {
            Some((key, _)) => Err(KindError::NotAKey { key, of: *self }),
            None => Ok(()),
        }
    }

    /// The value of `key`, which this kind requires.
    ///
    /// # Errors
    /// [`KindError::Required`] naming `key` when `value` is `None`.
    pub fn required<T>(&self, key: &'static str, value: Option<T>) -> Result<T, KindError> {
        value.ok_or(KindError::Required { key, of: *self })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_key_of_another_kind_and_a_missing_key_are_named() {
        let arc = KindKeys::new(
            "a piece",
            "arc",
            &["kind", "duration_s", "center_m", "sweep_rad"],
        );
        assert_eq!(arc.only(&[("to_m", false), ("center_m", true)]), Ok(()));
        assert_eq!(
            arc.only(&[("center_m", true), ("to_m", true)])
                .unwrap_err()
                .to_string(),
            "`to_m` is not a key of a piece of kind \"arc\" \
             (it takes `kind`, `duration_s`, `center_m` or `sweep_rad`)"
        );
        assert_eq!(arc.required("sweep_rad", Some(1.0)), Ok(1.0));
        assert_eq!(
            arc.required::<f64>("sweep_rad", None)
                .unwrap_err()
                .to_string(),
            "`sweep_rad` is required for a piece of kind \"arc\""
        );
        // Keys every kind takes, named apart.
        let rotors = KindKeys {
            shared: &["kind", "mass_scale"],
            ..KindKeys::new("a plant", "rotors", &["aero", "coefficient_scale"])
        };
        assert!(rotors.takes("mass_scale") && rotors.takes("aero") && !rotors.takes("actuator"));
        assert_eq!(
            rotors.only(&[("actuator", true)]).unwrap_err().to_string(),
            "`actuator` is not a key of a plant of kind \"rotors\" \
             (besides `kind`, `mass_scale` it takes `aero`, `coefficient_scale`)"
        );
    }
}
