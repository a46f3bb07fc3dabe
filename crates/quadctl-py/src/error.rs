//! `quadctl.ScenarioError`: a `ValueError` with the CLI's `key` (the dotted path, or `None` for
//! a problem with the file as a whole) and `rule` (what is wrong, with the offending value).

use crate::load::InputError;
use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

create_exception!(
    quadctl,
    ScenarioError,
    PyValueError,
    "A bad scenario key or value (a `ValueError`). `key` is the dotted key path as in the \
     scenario file and `--set` (`plant.mass_scale`, `disturbance[2].value`), or None when the \
     problem is with the file as a whole; `rule` says what is wrong, with the offending value."
);

/// A `ScenarioError` with its message and the `key` and `rule` attributes set.
pub fn scenario_error(py: Python<'_>, message: String, key: Option<String>, rule: String) -> PyErr {
    let err = ScenarioError::new_err(message);
    let value = err.value(py);
    // Setting an attribute on a fresh exception instance cannot fail; if it ever did, the
    // exception would still be raised with its message.
    let _ = value.setattr("key", key);
    let _ = value.setattr("rule", rule);
    err
}

/// The `(set by --set …)` that `load` appends when an override is involved.
const SET_BY: &str = " (set by --set ";

/// Splits a `load` message `KEY: RULE` (optionally followed by `(set by --set …)`) into the key
/// and the rule; a message without a key in front is all rule.
///
/// SWITCH(core): this reads back what `load.rs` formats; the library's `scenario::load` error
/// will carry `key` and `rule` as fields.
pub fn split_key_rule(message: &str) -> (Option<String>, String) {
    let message = match message.find(SET_BY) {
        Some(i) if message.ends_with(')') => &message[..i],
        _ => message,
    };
    let is_key = |k: &str| {
        !k.is_empty()
            && k.chars()
                .all(|c| c.is_ascii_alphanumeric() || matches!(c, '_' | '-' | '.' | '[' | ']'))
    };
    match message.split_once(": ") {
        Some((k, rule)) if is_key(k) => (Some(k.to_string()), rule.to_string()),
        _ => (None, message.to_string()),
    }
}

/// The `ScenarioError` of a `load` failure. `overrides` are the `(assignment, key)` pairs given
/// to `load` as `--set` texts: an error in applying one of them names its key.
pub fn from_input(py: Python<'_>, e: &InputError, overrides: &[(String, String)]) -> PyErr {
    if let Some(assignment) = e.source.strip_prefix("--set ") {
        let key = overrides
            .iter()
            .find(|(a, _)| a == assignment)
            .map(|(_, k)| k.clone());
        let rule = e.message.clone();
        let message = match &key {
            Some(k) => format!("with_values: {k}: {rule}"),
            None => format!("{}: {rule}", e.source),
        };
        return scenario_error(py, message, key, rule);
    }
    let (key, rule) = split_key_rule(&e.message);
    let message = match &key {
        Some(k) => format!("{}: {k}: {rule}", e.source),
        None => format!("{}: {rule}", e.source),
    };
    scenario_error(py, message, key, rule)
}

#[cfg(test)]
mod tests {
    use super::split_key_rule;

    #[test]
    fn key_and_rule_are_split_and_the_set_note_dropped() {
        assert_eq!(
            split_key_rule(
                "plant.mass_scale: must be > 0, got -1 (set by --set plant.mass_scale=-1)"
            ),
            (
                Some("plant.mass_scale".into()),
                "must be > 0, got -1".into()
            )
        );
        assert_eq!(
            split_key_rule("disturbance[2].value: must be a finite number, got NaN"),
            (
                Some("disturbance[2].value".into()),
                "must be a finite number, got NaN".into()
            )
        );
        assert_eq!(
            split_key_rule("TOML parse error at line 1, column 6\n  |"),
            (None, "TOML parse error at line 1, column 6\n  |".into())
        );
        assert_eq!(
            split_key_rule("no such file: x (built-in: circle)"),
            (None, "no such file: x (built-in: circle)".into())
        );
    }
}
