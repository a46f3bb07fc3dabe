//! Reading a scenario (the `toml` feature): a built-in name or a TOML file, `KEY=VALUE`
//! overrides (the command line's `--set`: dotted keys, `[i]` or `.i` indices), typed
//! deserialisation with the dotted path of any bad key, then the library's validation.
//!
//! Every failure is a [`LoadError`] whose message names the source, the key and the rule;
//! nothing here panics on any input. The command line, the campaigns and the Python package
//! all read scenarios through [`load`], so they accept the same files with the same messages.
//!
//! ```
//! use quadctl::scenario::load::load;
//! let s = load("circle", &["plant.mass_scale=1.3".to_string()]).unwrap();
//! assert_eq!(s.plant.mass_scale, 1.3);
//! let e = load("circle", &["path.start_m=[0, 0, 1]".to_string()]).unwrap_err();
//! assert!(e.message.contains("`start_m` is not a key of a path of kind \"circle\""));
//! ```

use super::builtin::SCENARIOS;
use super::Scenario;
use crate::source::{read_file, ReadError};
use std::fmt;
use std::path::Path;

/// A scenario that cannot be read (the command line exits with status 2 and prints it).
#[derive(Debug, Clone, PartialEq)]
pub struct LoadError {
    /// The file (or built-in name, or `--set`) the problem is in.
    pub source: String,
    /// The whole message: `KEY: RULE`, then `(set by --set KEY=VALUE)` if an assignment wrote
    /// the value; for a problem with the source as a whole, the rule alone.
    pub message: String,
    /// The key and rule of a problem at a key (boxed, so that the error stays small).
    pub at: Option<Box<KeyProblem>>,
}

/// A problem at one key of a scenario, in typed form.
#[derive(Debug, Clone, PartialEq)]
pub struct KeyProblem {
    /// The dotted key path in the scenario file's spelling (`plant.mass_scale`,
    /// `disturbance[2].value`, `initial.position_m[2]`).
    pub key: String,
    /// What is wrong, with the offending value (`must be > 0, got -1`), without the key.
    pub rule: String,
    /// The `KEY=VALUE` assignment that wrote the bad value, if one did.
    pub set: Option<String>,
}

impl std::error::Error for LoadError {}

impl fmt::Display for LoadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.source, self.message)
    }
}

impl LoadError {
    /// A problem with the source as a whole (not found, unreadable, not TOML, an override that
    /// is not `KEY=VALUE`): no key, `message` is the rule.
    pub fn new(source: &str, message: impl Into<String>) -> Self {
        Self {
            source: source.to_string(),
            message: message.into(),
            at: None,
        }
    }

    /// A problem at `key`: the message is `KEY: RULE`.
    pub fn at_key(source: &str, key: &str, rule: impl Into<String>) -> Self {
        let rule = rule.into();
        Self {
            source: source.to_string(),
            message: format!("{key}: {rule}"),
            at: Some(Box::new(KeyProblem {
                key: key.to_string(),
                rule,
                set: None,
            })),
        }
    }

    /// The dotted key path of the problem, or `None` for a problem with the source as a whole.
    pub fn key(&self) -> Option<&str> {
        self.at.as_ref().map(|a| a.key.as_str())
    }

    /// What is wrong, with the offending value, without the key.
    pub fn rule(&self) -> &str {
        self.at.as_ref().map_or(&self.message, |a| &a.rule)
    }

    /// The `KEY=VALUE` assignment that wrote the bad value, if one did.
    pub fn set(&self) -> Option<&str> {
        self.at.as_ref().and_then(|a| a.set.as_deref())
    }
}

fn error(source: &str, message: impl Into<String>) -> LoadError {
    LoadError::new(source, message)
}

fn at_key(source: &str, key: &str, rule: impl Into<String>) -> LoadError {
    LoadError::at_key(source, key, rule)
}

/// A scenario's text and a name for messages (`circle (built-in)` or the file path).
pub use crate::source::Source;

/// The source of a problem with a scenario's text as a whole.
fn read_error(source: &str, e: ReadError) -> LoadError {
    error(source, e.to_string())
}

/// The built-in scenario `name` (only a built-in: see [`from_file`] for a file).
///
/// # Errors
/// A [`LoadError`] naming `name` when no built-in scenario has that name.
pub fn builtin(name: &str) -> Result<Source, LoadError> {
    SCENARIOS.builtin(name).map_err(|e| read_error(name, e))
}

/// The scenario file at `path` (always a file, even if its path is a built-in name).
///
/// # Errors
/// A [`LoadError`] naming the path when it is not a readable regular file of at most 16 MiB,
/// or not valid UTF-8.
pub fn from_file(path: &Path) -> Result<Source, LoadError> {
    read_file(path).map_err(|e| read_error(&path.display().to_string(), e))
}

/// Finds `spec` as the command line names a scenario: a built-in scenario name, or a path to a
/// TOML file (see [`crate::source`]).
///
/// # Errors
/// A [`LoadError`] naming `spec` when it is neither a built-in name nor a readable regular file
/// of at most 16 MiB, or the file is not valid UTF-8.
pub fn read_source(spec: &str) -> Result<Source, LoadError> {
    SCENARIOS
        .builtin_or_file(spec)
        .map_err(|e| read_error(spec, e))
}

/// One segment of a `--set` key path.
#[derive(Debug, Clone, PartialEq)]
enum Segment {
    Key(String),
    Index(usize),
}

/// `controller.hinf.w1` → keys; `disturbance[2].value` or `disturbance.2.value` → with an
/// index.
fn parse_key_path(key: &str) -> Option<Vec<Segment>> {
    let mut out = Vec::new();
    for part in key.split('.') {
        if part.is_empty() {
            return None;
        }
        let (name, rest) = match part.find('[') {
            Some(i) => (&part[..i], &part[i..]),
            None => (part, ""),
        };
        if !name.is_empty() {
            match name.parse::<usize>() {
                Ok(i) if !out.is_empty() => out.push(Segment::Index(i)),
                _ => out.push(Segment::Key(name.to_string())),
            }
        } else if out.is_empty() {
            return None;
        }
        let mut rest = rest;
        while !rest.is_empty() {
            let close = rest.find(']')?;
            let index = rest.get(1..close)?.parse::<usize>().ok()?;
            out.push(Segment::Index(index));
            rest = &rest[close + 1..];
            if !rest.is_empty() && !rest.starts_with('[') {
                return None;
            }
        }
    }
    (!out.is_empty()).then_some(out)
}

/// Parses VALUE as a TOML value; a word that is not TOML (`backstepping`) is taken as a string.
fn parse_value(raw: &str) -> toml::Value {
    format!("v = {raw}")
        .parse::<toml::Table>()
        .ok()
        .and_then(|mut t| t.remove("v"))
        .unwrap_or_else(|| toml::Value::String(raw.to_string()))
}

/// Applies one `KEY=VALUE` to the document. Tables on the way are created if missing; array
/// elements must exist.
fn apply_set(doc: &mut toml::Table, assignment: &str) -> Result<(), LoadError> {
    let source = format!("--set {assignment}");
    let (key, raw) = assignment
        .split_once('=')
        .ok_or_else(|| error(&source, "expected KEY=VALUE, e.g. plant.mass_scale=1.3"))?;
    let key = key.trim();
    // Past this point the problem is with this key, written by this assignment; the message
    // says it in its own words.
    let key_error = |source: &str, message: String| LoadError {
        at: Some(Box::new(KeyProblem {
            key: key.to_string(),
            rule: message.clone(),
            set: Some(assignment.to_string()),
        })),
        ..error(source, message)
    };
    let path = parse_key_path(key).ok_or_else(|| {
        key_error(
            &source,
            format!("`{key}` is not a dotted key path (e.g. controller.hinf.w1 or disturbance[0].value)"),
        )
    })?;
    let value = parse_value(raw.trim());
    let (Segment::Key(first), rest) = (&path[0], &path[1..]) else {
        return Err(key_error(
            &source,
            "a key path starts with a key".to_string(),
        ));
    };
    if rest.is_empty() {
        doc.insert(first.clone(), value);
        return Ok(());
    }
    let mut here = doc
        .entry(first.clone())
        .or_insert_with(|| toml::Value::Table(toml::Table::new()));
    let mut walked = first.clone();
    for (i, seg) in rest.iter().enumerate() {
        let last = i + 1 == rest.len();
        match seg {
            Segment::Key(k) => {
                let table = here
                    .as_table_mut()
                    .ok_or_else(|| key_error(&source, format!("`{walked}` is not a table")))?;
                walked.push('.');
                walked.push_str(k);
                if last {
                    table.insert(k.clone(), value);
                    return Ok(());
                }
                here = table
                    .entry(k.clone())
                    .or_insert_with(|| toml::Value::Table(toml::Table::new()));
            }
            Segment::Index(n) => {
                let array = here
                    .as_array_mut()
                    .ok_or_else(|| key_error(&source, format!("`{walked}` is not an array")))?;
                let len = array.len();
                walked.push_str(&format!("[{n}]"));
                let slot = array.get_mut(*n).ok_or_else(|| {
                    key_error(
                        &source,
                        format!("`{walked}`: index {n} is out of range (the array has {len} element(s))"),
                    )
                })?;
                if last {
                    *slot = value;
                    return Ok(());
                }
                here = slot;
            }
        }
    }
    Ok(())
}

/// The dotted path of a deserialisation error, in the spelling of the scenario file.
pub(crate) fn key_of(path: &serde_path_to_error::Path) -> String {
    let mut out = String::new();
    for seg in path.iter() {
        match seg {
            serde_path_to_error::Segment::Seq { index } => out.push_str(&format!("[{index}]")),
            serde_path_to_error::Segment::Map { key } => {
                if !out.is_empty() {
                    out.push('.');
                }
                out.push_str(key);
            }
            serde_path_to_error::Segment::Enum { variant } => {
                if !out.is_empty() {
                    out.push('.');
                }
                out.push_str(variant);
            }
            serde_path_to_error::Segment::Unknown => out.push_str(".?"),
        }
    }
    out
}

/// Loads `spec` (a built-in name or a file), applies the `KEY=VALUE` assignments `sets`,
/// deserialises and validates the scenario.
///
/// # Errors
/// The first problem, naming the source, the key (and the `--set` that wrote it) and the rule.
pub fn load(spec: &str, sets: &[String]) -> Result<Scenario, LoadError> {
    let source = read_source(spec)?;
    parse(&source, sets)
}

/// As [`load`], from text already read.
///
/// # Errors
/// As [`load`].
pub fn parse(source: &Source, sets: &[String]) -> Result<Scenario, LoadError> {
    let name = &source.name;
    let mut doc: toml::Table = source
        .text
        .parse()
        .map_err(|e: toml::de::Error| error(name, e.to_string().trim_end().to_string()))?;
    for s in sets {
        apply_set(&mut doc, s)?;
    }
    let with_set = |mut e: LoadError| {
        // A `--set` whose key is this key, or lies inside or around it, is named too.
        let key = e.key().unwrap_or_default().to_string();
        let from_set = sets.iter().find(|s| {
            s.split_once('=').is_some_and(|(k, _)| {
                let k = normalise(k);
                !key.is_empty()
                    && (k == key
                        || k.starts_with(&format!("{key}."))
                        || key.starts_with(&format!("{k}.")))
            })
        });
        if let (Some(s), Some(at)) = (from_set, e.at.as_mut()) {
            e.message = format!("{} (set by --set {s})", e.message);
            at.set = Some(s.clone());
        }
        e
    };
    let document = toml::Value::Table(doc);
    let scenario: Scenario = serde_path_to_error::deserialize(document.clone()).map_err(|e| {
        let key = key_of(e.path());
        // The deserialiser's own message (the library's word enums and tagged tables word it);
        // toml's "in `…`" suffix is dropped, the path above is exact.
        let mut rule = e.inner().message().trim_end().to_string();
        // A table read through its raw form (`[plant]`) reports an array as a short struct.
        if rule.contains("expected struct") {
            if let Some(found) = value_at(&document, &key).filter(|v| !v.is_table()) {
                rule = format!("must be a table, got {}", found.type_str());
            }
        }
        if key.is_empty() {
            error(name, rule)
        } else {
            with_set(at_key(name, &key, rule))
        }
    })?;
    // serde fills a struct from an array as readily as from a table (`plant = [2.0]` would set
    // `mass_scale`): every table of the scenario must be a table in the file too.
    let resolved = toml::Value::try_from(&scenario)
        .map_err(|e| error(name, format!("cannot check the scenario's tables: {e}")))?;
    if let Some((key, found)) = table_shape_mismatch(&document, &resolved, "") {
        return Err(with_set(at_key(
            name,
            &key,
            format!("must be a table, got {found}"),
        )));
    }
    scenario
        .build()
        .map_err(|e| with_set(at_key(name, &e.key, e.rule.to_string())))?;
    Ok(scenario)
}

impl Scenario {
    /// The built-in scenario `name`, validated ([`builtin`], then [`parse`]).
    ///
    /// # Errors
    /// As [`load`].
    pub fn builtin(name: &str) -> Result<Scenario, LoadError> {
        parse(&builtin(name)?, &[])
    }

    /// The scenario file at `path`, validated ([`from_file`], then [`parse`]): a file, even
    /// when its path is a built-in name.
    ///
    /// # Errors
    /// As [`load`].
    pub fn from_file(path: &Path) -> Result<Scenario, LoadError> {
        parse(&from_file(path)?, &[])
    }

    /// This scenario with the `KEY=VALUE` assignments `sets` applied, in the spelling of the
    /// scenario file and the command line's `--set` (`plant.mass_scale=1.3`,
    /// `disturbance[0].value=2.0`), then validated. A typed scenario holds every key of its
    /// tables' kinds, so a `kind` is switched on the typed value
    /// ([`super::ControllerConfig::set_kind`]), not by a key (that is refused, naming the keys of
    /// the old kind).
    ///
    /// # Errors
    /// As [`load`]; the source is named after the scenario.
    pub fn with_values(&self, sets: &[String]) -> Result<Scenario, LoadError> {
        let name = format!("{} (edited)", self.name);
        let text = toml::to_string(self)
            .map_err(|e| error(&name, format!("cannot write the scenario as TOML: {e}")))?;
        parse(&Source { name, text }, sets)
    }
}

/// The value of the document at the dotted key `key` in the spelling of `--set` (`plant`,
/// `plant.mass_scale`, `disturbance[0].value` or `disturbance.0.value`); `None` when there is
/// no such value or `key` is not a dotted key path. Python's `Scenario[key]` reads a scenario
/// through it.
pub fn value_at<'a>(doc: &'a toml::Value, key: &str) -> Option<&'a toml::Value> {
    parse_key_path(key)?
        .iter()
        .try_fold(doc, |v, seg| match seg {
            Segment::Key(k) => v.get(k.as_str()),
            Segment::Index(i) => v.get(*i),
        })
}

/// `parent.child`, or `child` at the top.
fn join(parent: &str, child: &str) -> String {
    if parent.is_empty() {
        child.to_string()
    } else {
        format!("{parent}.{child}")
    }
}

/// The first place where `resolved` has a table but the file has something else.
fn table_shape_mismatch(
    file: &toml::Value,
    resolved: &toml::Value,
    key: &str,
) -> Option<(String, &'static str)> {
    match (file, resolved) {
        (toml::Value::Table(f), toml::Value::Table(r)) => r.iter().find_map(|(k, rv)| {
            f.get(k)
                .and_then(|fv| table_shape_mismatch(fv, rv, &join(key, k)))
        }),
        (toml::Value::Array(f), toml::Value::Array(r)) => f
            .iter()
            .zip(r)
            .enumerate()
            .find_map(|(i, (fv, rv))| table_shape_mismatch(fv, rv, &format!("{key}[{i}]"))),
        (f, toml::Value::Table(_)) => Some((key.to_string(), f.type_str())),
        _ => None,
    }
}

/// `disturbance.0.value` and `disturbance[0].value` as the latter.
fn normalise(key: &str) -> String {
    match parse_key_path(key.trim()) {
        Some(path) => {
            let mut out = String::new();
            for seg in path {
                match seg {
                    Segment::Key(k) => {
                        if !out.is_empty() {
                            out.push('.');
                        }
                        out.push_str(&k);
                    }
                    Segment::Index(i) => out.push_str(&format!("[{i}]")),
                }
            }
            out
        }
        None => key.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_builtin_and_a_file_are_read_by_their_own_function() {
        let c = builtin("circle").unwrap();
        assert_eq!(c.name, "circle (built-in)");
        assert_eq!(c.text, read_source("circle").unwrap().text);
        let e = builtin("circel").unwrap_err();
        assert!(
            e.message.contains("no built-in scenario named \"circel\""),
            "{e}"
        );
        assert_eq!(e.key(), None);
        // A file, even one named like a built-in: `circle` is no file here.
        let e = from_file(Path::new("circle")).unwrap_err();
        assert!(e.message.contains("cannot read the file"), "{e}");
        let dir =
            std::env::temp_dir().join(format!("quadctl-load-own-function-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("circle");
        let text = builtin("stretches").unwrap().text;
        std::fs::write(&file, &text).unwrap();
        let f = from_file(&file).unwrap();
        assert_eq!(
            (f.name.as_str(), f.text.as_str()),
            (file.to_str().unwrap(), text.as_str())
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn value_at_reads_a_dotted_key_with_indices() {
        let s = load("stretches", &["disturbance[1].value=0.25".to_string()]).unwrap();
        let doc = toml::Value::try_from(s.resolved()).unwrap();
        let v = |k| value_at(&doc, k).cloned();
        assert_eq!(v("plant.mass_scale"), Some(toml::Value::Float(1.0)));
        assert_eq!(v("disturbance[1].value"), Some(toml::Value::Float(0.25)));
        assert_eq!(v("disturbance.1.value"), v("disturbance[1].value"));
        assert!(v("plant").is_some_and(|p| p.is_table()));
        assert_eq!(v("plant.mass_scael"), None);
        assert_eq!(v("disturbance[99].value"), None);
        assert_eq!(v("plant..mass_scale"), None);
    }

    #[test]
    fn with_values_edits_a_typed_scenario_as_set_would() {
        let sets = [
            "controller.integral_action=false".to_string(),
            "plant.mass_scale=1.3".into(),
        ];
        let s = load("circle", &[]).unwrap();
        let edited = s.with_values(&sets).unwrap();
        assert!(!edited.controller.integral_action);
        assert_eq!(edited.plant.mass_scale, 1.3);
        assert_eq!(edited, load("circle", &sets).unwrap());
        let e = s.with_values(&["plant.mass_scale=-1".into()]).unwrap_err();
        assert!(
            e.message.starts_with("plant.mass_scale: must be > 0"),
            "{e}"
        );
        // A typed scenario holds every key of its kinds: switching a kind by a key is refused,
        // naming the keys of the old kind (switch the typed value: `ControllerConfig::set_kind`).
        let e = s
            .with_values(&["controller.kind=backstepping".into()])
            .unwrap_err();
        assert!(
            e.message
                .contains("`esspc` is not a key of a controller of kind"),
            "{e}"
        );
        let mut b = s.clone();
        b.controller
            .set_kind(super::super::ControllerKind::Backstepping);
        assert_eq!(
            b.with_values(&sets).unwrap(),
            load(
                "circle",
                &[
                    sets[0].clone(),
                    sets[1].clone(),
                    "controller.kind=backstepping".into()
                ]
            )
            .unwrap()
        );
    }

    #[test]
    fn errors_carry_the_key_the_rule_and_the_assignment() {
        let set = |a: &str| load("circle", &[a.to_string()]).unwrap_err();
        let e = set("plant.mass_scale=-1");
        assert_eq!(e.key(), Some("plant.mass_scale"));
        assert_eq!(e.rule(), "must be > 0, got -1");
        assert_eq!(e.set(), Some("plant.mass_scale=-1"));
        assert_eq!(
            e.message,
            "plant.mass_scale: must be > 0, got -1 (set by --set plant.mass_scale=-1)"
        );
        let e = set("initial.position_m=[0, 0, \"x\"]");
        assert_eq!(e.key(), Some("initial.position_m[2]"));
        assert!(e.rule().starts_with("invalid type: string \"x\""), "{e}");
        let e = set("plant=[2.0]");
        assert_eq!(e.key(), Some("plant"));
        assert_eq!(e.rule(), "must be a table, got array");
        // An assignment that cannot be applied names its key and itself.
        let e = set("disturbance[9].value=1");
        assert_eq!(e.key(), Some("disturbance[9].value"));
        assert_eq!(e.set(), Some("disturbance[9].value=1"));
        assert!(e.rule().contains("index 9 is out of range"), "{e}");
        assert_eq!(e.rule(), e.message);
        // A problem with the source as a whole has no key.
        let e = set("no equals sign");
        assert_eq!((e.key(), e.rule()), (None, e.message.as_str()));
        let e = load("no-such-scenario", &[]).unwrap_err();
        assert_eq!(e.key(), None);
        assert!(e.rule().starts_with("no such file"), "{e}");
        let e = parse(
            &Source {
                name: "t".into(),
                text: "name = \n".into(),
            },
            &[],
        )
        .unwrap_err();
        assert_eq!((e.key(), e.set()), (None, None));
    }

    #[test]
    fn a_path_is_a_file_even_when_it_is_a_built_in_name() {
        let dir = std::env::temp_dir().join(format!("quadctl-load-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let file = dir.join("circle");
        let text = builtin("circle")
            .unwrap()
            .text
            .replace("name = \"circle\"", "name = \"my-circle\"");
        std::fs::write(&file, text).unwrap();
        assert_eq!(Scenario::from_file(&file).unwrap().name, "my-circle");
        assert_eq!(Scenario::builtin("circle").unwrap().name, "circle");
        assert_eq!(
            Scenario::builtin("circle").unwrap(),
            load("circle", &[]).unwrap()
        );
        std::fs::remove_dir_all(&dir).unwrap();
        // `circle` as a path is the file `./circle` (there is none), never the built-in.
        let e = Scenario::from_file(Path::new("circle")).unwrap_err();
        assert_eq!(e.source, "circle");
        assert!(e.message.starts_with("cannot read the file"), "{e}");
        let e = Scenario::builtin("./circle").unwrap_err();
        assert!(e.message.starts_with("no built-in scenario named"), "{e}");
    }

    #[test]
    fn key_paths_parse_with_both_index_spellings() {
        assert_eq!(
            parse_key_path("disturbance[2].value"),
            parse_key_path("disturbance.2.value")
        );
        assert_eq!(
            parse_key_path("a.b"),
            Some(vec![Segment::Key("a".into()), Segment::Key("b".into())])
        );
        assert_eq!(parse_key_path("a..b"), None);
        assert_eq!(parse_key_path("[0]"), None);
        assert_eq!(parse_key_path("a[x]"), None);
    }

    #[test]
    fn values_parse_as_toml_or_fall_back_to_strings() {
        assert_eq!(parse_value("1.3"), toml::Value::Float(1.3));
        assert_eq!(parse_value("false"), toml::Value::Boolean(false));
        assert_eq!(
            parse_value("backstepping"),
            toml::Value::String("backstepping".into())
        );
        assert_eq!(
            parse_value("[1, 2]"),
            toml::Value::Array(vec![toml::Value::Integer(1), toml::Value::Integer(2)])
        );
    }
}
