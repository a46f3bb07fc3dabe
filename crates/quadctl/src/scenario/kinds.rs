//! The tables of kinds a user registers (docs/extending.md §5): a kind word resolved through a
//! registry ([`super::registry`]) and the kind's own keys in its `custom` sub-table; and the
//! `[sensors]` table.

use super::registry::Registry;

/// A registered kind of a table and its own keys: `kind = "my-law"` with `[controller.custom]`.
#[derive(Debug, Clone, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize))]
pub struct KindTable {
    /// The kind word (registered).
    pub kind: String,
    /// The kind's own keys, read by its factory ([`super::registry::read_custom`]).
    #[cfg(feature = "serde")]
    #[cfg_attr(
        feature = "serde",
        serde(skip_serializing_if = "serde_json::Map::is_empty")
    )]
    pub custom: serde_json::Map<String, serde_json::Value>,
}

impl KindTable {
    /// The kind `kind` with no keys of its own.
    pub fn of(kind: &str) -> Self {
        Self {
            kind: kind.to_string(),
            ..Self::default()
        }
    }
}

/// `[sensors]`: what the controller gets to know (docs/extending.md §4). `kind = "ideal"` (the
/// default) is the true state at the current step.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct SensorsConfig {
    /// The kind word (`sensors.kind`), resolved through the sensors registry.
    #[cfg_attr(feature = "serde", serde(default = "ideal"))]
    pub kind: String,
    /// A registered kind's own keys (`[sensors.custom]`).
    #[cfg(feature = "serde")]
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "serde_json::Map::is_empty")
    )]
    pub custom: serde_json::Map<String, serde_json::Value>,
    /// `mocap-imu`: the seed of its streams (default 0; docs/sensing.md §1).
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub seed: Option<u64>,
    /// `mocap-imu`: `[sensors.imu]` (S43).
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub imu: Option<super::sensing::ImuConfig>,
    /// `mocap-imu`: `[sensors.mocap]` (S44).
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub mocap: Option<super::sensing::MocapConfig>,
}

#[cfg(feature = "serde")]
fn ideal() -> String {
    "ideal".into()
}

impl Default for SensorsConfig {
    /// Ideal sensing.
    fn default() -> Self {
        Self {
            kind: "ideal".into(),
            #[cfg(feature = "serde")]
            custom: serde_json::Map::new(),
            seed: None,
            imu: None,
            mocap: None,
        }
    }
}

impl SensorsConfig {
    /// Ideal sensing, the default (not written out in a resolved scenario).
    pub fn is_default(&self) -> bool {
        *self == Self::default()
    }

    /// The table as a [`KindTable`] (for [`super::registry::read_custom`]).
    pub fn as_kind_table(&self) -> KindTable {
        KindTable {
            kind: self.kind.clone(),
            #[cfg(feature = "serde")]
            custom: self.custom.clone(),
        }
    }
}

/// serde's wording of "expected" for a list of words: `` `a` ``, `` `a` or `b` ``,
/// `` one of `a`, `b`, `c` ``.
pub fn expected_words(words: &[String]) -> String {
    let quoted: Vec<String> = words.iter().map(|w| format!("`{w}`")).collect();
    match quoted.len() {
        0 => "no kind at all".into(),
        1 => quoted[0].clone(),
        2 => format!("{} or {}", quoted[0], quoted[1]),
        _ => format!("one of {}", quoted.join(", ")),
    }
}

/// A kind word of `registry`, read as serde reads a word enum (the same messages: `unknown
/// variant`, `invalid type … expected one of the words …`).
///
/// # Errors
/// The deserializer's error for a value that is not a string or a word not registered.
#[cfg(feature = "serde")]
pub fn deserialize_kind<'de, D: serde::Deserializer<'de>, F: Copy>(
    d: D,
    registry: &Registry<F>,
) -> Result<String, D::Error> {
    struct Word(Vec<String>);
    impl serde::de::Visitor<'_> for Word {
        type Value = String;
        fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            let words: Vec<&str> = self.0.iter().map(String::as_str).collect();
            write!(
                f,
                "one of the words {} (a quoted string)",
                crate::error::word_list(&words)
            )
        }
        fn visit_str<E: serde::de::Error>(self, v: &str) -> Result<String, E> {
            if self.0.iter().any(|w| w == v) {
                Ok(v.to_string())
            } else {
                Err(E::custom(format!(
                    "unknown variant `{v}`, expected {}",
                    expected_words(&self.0)
                )))
            }
        }
    }
    d.deserialize_str(Word(registry.kinds()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn expected_words_read_as_serde_writes_them() {
        let w = |v: &[&str]| v.iter().map(|s| s.to_string()).collect::<Vec<_>>();
        assert_eq!(expected_words(&w(&["a"])), "`a`");
        assert_eq!(expected_words(&w(&["a", "b"])), "`a` or `b`");
        assert_eq!(expected_words(&w(&["a", "b", "c"])), "one of `a`, `b`, `c`");
    }
}
