//! A property test of the tagged tables: a valid scenario given one key that belongs to another
//! kind of the same table (`radius_m` on a `pieces` path, backstepping gains on a `mpc-hinf`
//! controller, a `sine` key on a `step` disturbance, …) is refused, and the message names that
//! key and the table it is in.

use crate::builtin;
use crate::load::{parse, Source};
use proptest::prelude::*;
use toml::Value;

/// A value of the right type for `key`, so that only its kind is wrong.
fn value_for(key: &str) -> Value {
    let floats = |v: &[f64]| Value::Array(v.iter().map(|x| Value::Float(*x)).collect());
    match key {
        "center_m" => floats(&[0.0, 0.0]),
        "start_m" | "to_m" => floats(&[0.0, 0.0, 1.0]),
        "piece" => {
            let mut hold = toml::Table::new();
            hold.insert("kind".into(), Value::String("hold".into()));
            hold.insert("duration_s".into(), Value::Float(1.0));
            Value::Array(vec![Value::Table(hold)])
        }
        "esspc" | "hinf" | "backstepping" => Value::Table(toml::Table::new()),
        _ => Value::Float(0.5),
    }
}

/// Which table is edited: its place in the document, its kind, and the keys of *other* kinds.
#[derive(Debug, Clone)]
struct Case {
    /// 0: the circle file, 1: the stretches file.
    file: usize,
    /// Path of the table, as keys and array indices.
    table: Vec<&'static str>,
    /// `kind` to write (None: leave it as it is, or absent).
    kind: Option<&'static str>,
    /// Keys the table's kind does not take.
    foreign: Vec<&'static str>,
    /// The key path the message must name.
    shown: &'static str,
}

fn cases() -> Vec<Case> {
    let case = |file, table: &[&'static str], kind, foreign: &[&'static str], shown| Case {
        file,
        table: table.to_vec(),
        kind,
        foreign: foreign.to_vec(),
        shown,
    };
    let circle_keys = &[
        "center_m",
        "radius_m",
        "z_mean_m",
        "z_amplitude_m",
        "period_s",
        "yaw_rad",
    ];
    vec![
        case(
            0,
            &["path"],
            None,
            &["start_m", "start_yaw_rad", "piece"],
            "path",
        ),
        case(1, &["path"], None, circle_keys, "path"),
        case(
            1,
            &["path", "piece", "0"],
            None,
            &["to_m", "center_m", "sweep_rad"],
            "path.piece[0]",
        ),
        case(
            1,
            &["path", "piece", "1"],
            None,
            &["center_m", "sweep_rad"],
            "path.piece[1]",
        ),
        case(1, &["path", "piece", "3"], None, &["to_m"], "path.piece[3]"),
        case(
            1,
            &["path", "piece", "4"],
            None,
            &["center_m", "sweep_rad"],
            "path.piece[4]",
        ),
        case(
            1,
            &["path", "piece", "5"],
            None,
            &["center_m", "sweep_rad"],
            "path.piece[5]",
        ),
        case(
            0,
            &["controller"],
            Some("mpc-hinf"),
            &["backstepping"],
            "controller",
        ),
        // No `kind`: the default, mpc-hinf.
        case(0, &["controller"], None, &["backstepping"], "controller"),
        case(
            0,
            &["controller"],
            Some("backstepping"),
            &["esspc", "hinf"],
            "controller",
        ),
        case(
            0,
            &["controller", "filter"],
            Some("none"),
            &["omega_rad_s"],
            "controller.filter",
        ),
        case(
            0,
            &["disturbance", "0"],
            None,
            &["end_s", "amplitude", "frequency_hz", "phase_rad"],
            "disturbance[0]",
        ),
        case(
            1,
            &["disturbance", "5"],
            None,
            &["end_s", "amplitude", "frequency_hz", "phase_rad"],
            "disturbance[5]",
        ),
    ]
}

/// The table at `path` (created if it is missing).
fn table_at<'a>(doc: &'a mut toml::Table, path: &[&str]) -> &'a mut toml::Table {
    let mut here = doc;
    let mut i = 0;
    while i < path.len() {
        let v = here
            .entry(path[i].to_string())
            .or_insert_with(|| Value::Table(toml::Table::new()));
        let v = match path.get(i + 1).and_then(|s| s.parse::<usize>().ok()) {
            Some(n) => {
                i += 1;
                &mut v.as_array_mut().expect("an array of tables")[n]
            }
            None => v,
        };
        here = v.as_table_mut().expect("a table");
        i += 1;
    }
    here
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 200, ..ProptestConfig::default() })]

    #[test]
    fn a_key_of_another_kind_is_refused_and_named(which in 0usize..13, pick in 0usize..16) {
        let cases = cases();
        let c = &cases[which % cases.len()];
        let key = c.foreign[pick % c.foreign.len()];
        let (name, text) = builtin::BUILTIN[c.file];
        let mut doc: toml::Table = text.parse().unwrap();
        let table = table_at(&mut doc, &c.table);
        if let Some(kind) = c.kind {
            table.insert("kind".into(), Value::String(kind.into()));
        }
        table.insert(key.to_string(), value_for(key));
        let source = Source { name: name.into(), text: toml::to_string(&doc).unwrap() };
        let e = parse(&source, &[]).expect_err("a key of another kind must be refused");
        prop_assert!(
            e.message.starts_with(&format!("{}: `{key}` is not a key of", c.shown)),
            "{}", e.message
        );
    }
}

#[test]
fn the_same_files_without_the_foreign_key_are_valid() {
    for c in cases() {
        let (name, text) = builtin::BUILTIN[c.file];
        let mut doc: toml::Table = text.parse().unwrap();
        let table = table_at(&mut doc, &c.table);
        if let Some(kind) = c.kind {
            table.insert("kind".into(), Value::String(kind.into()));
        }
        let source = Source {
            name: name.into(),
            text: toml::to_string(&doc).unwrap(),
        };
        assert!(parse(&source, &[]).is_ok(), "{c:?}");
    }
}
