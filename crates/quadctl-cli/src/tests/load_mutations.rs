//! A property test of the scenario loader: valid files mutated at random (keys dropped,
//! duplicated, retyped, perturbed to extreme or non-finite numbers, unknown keys and enum
//! words, lines deleted, files truncated) never make loading panic: each either validates or
//! gives an error naming its source. Those that validate also run briefly without panicking.

use crate::builtin;
use crate::load::{parse, Source};
use proptest::prelude::*;

/// Every leaf of a TOML document as a path of keys and indices.
fn leaves(v: &toml::Value, path: &mut Vec<String>, out: &mut Vec<Vec<String>>) {
    match v {
        toml::Value::Table(t) => {
            for (k, x) in t {
                path.push(k.clone());
                leaves(x, path, out);
                path.pop();
            }
        }
        toml::Value::Array(a) => {
            out.push(path.clone());
            for (i, x) in a.iter().enumerate() {
                path.push(format!("#{i}"));
                leaves(x, path, out);
                path.pop();
            }
        }
        _ => out.push(path.clone()),
    }
}

fn get_mut<'a>(v: &'a mut toml::Value, path: &[String]) -> Option<&'a mut toml::Value> {
    let mut here = v;
    for seg in path {
        here = match seg.strip_prefix('#') {
            Some(i) => here.as_array_mut()?.get_mut(i.parse::<usize>().ok()?)?,
            None => here.as_table_mut()?.get_mut(seg)?,
        };
    }
    Some(here)
}

fn remove(v: &mut toml::Value, path: &[String]) {
    let Some((last, parent)) = path.split_last() else {
        return;
    };
    if let Some(p) = get_mut(v, parent) {
        match (p, last.strip_prefix('#')) {
            (toml::Value::Array(a), Some(i)) => {
                if let Ok(i) = i.parse::<usize>() {
                    if i < a.len() {
                        a.remove(i);
                    }
                }
            }
            (toml::Value::Table(t), None) => {
                t.remove(last);
            }
            _ => {}
        }
    }
}

/// Values a mutation can put anywhere.
fn odd_value(pick: u64) -> toml::Value {
    use toml::Value as V;
    match pick % 14 {
        0 => V::Float(f64::NAN),
        1 => V::Float(f64::INFINITY),
        2 => V::Float(f64::NEG_INFINITY),
        3 => V::Float(1e308),
        4 => V::Float(-1e308),
        5 => V::Float(1e-310),
        6 => V::Float(0.0),
        7 => V::Integer(-1),
        8 => V::Integer(i64::MAX),
        9 => V::String("nonsense".into()),
        10 => V::Boolean(true),
        11 => V::Array(vec![V::Integer(1), V::Integer(2)]),
        12 => V::Table(toml::Table::new()),
        _ => V::Float(-0.5),
    }
}

fn mutate(text: &str, ops: &[(u8, u64, u64)]) -> String {
    let mut text = text.to_string();
    for &(op, a, b) in ops {
        let mut doc: toml::Value = match text.parse::<toml::Table>() {
            Ok(t) => toml::Value::Table(t),
            // Already broken as TOML: only text-level mutations apply now.
            Err(_) => toml::Value::Table(toml::Table::new()),
        };
        let mut all = Vec::new();
        leaves(&doc, &mut Vec::new(), &mut all);
        let leaf = (!all.is_empty()).then(|| all[(a as usize) % all.len()].clone());
        let lines: Vec<&str> = text.lines().collect();
        match op % 8 {
            0 => {
                if let Some(l) = leaf {
                    remove(&mut doc, &l);
                    text = toml::to_string(&doc).unwrap_or_default();
                }
            }
            1 => {
                if let Some(l) = leaf {
                    if let Some(v) = get_mut(&mut doc, &l) {
                        *v = odd_value(b);
                    }
                    text = toml::to_string(&doc).unwrap_or_default();
                }
            }
            2 => {
                if let Some(l) = leaf {
                    if let Some(v) = get_mut(&mut doc, &l) {
                        if let Some(x) = v.as_float() {
                            let factors = [-1.0, 0.0, 1e-12, 1e12, 1.0 + 1e-9, 3.0, 0.5];
                            *v = toml::Value::Float(x * factors[(b as usize) % factors.len()]);
                        } else if let Some(i) = v.as_integer() {
                            *v = toml::Value::Integer(i.wrapping_mul(b as i64 % 7 - 3));
                        }
                    }
                    text = toml::to_string(&doc).unwrap_or_default();
                }
            }
            3 if !lines.is_empty() => {
                // Duplicate a line (a duplicated key is a TOML error; a duplicated table
                // header too).
                let i = (a as usize) % lines.len();
                let mut l: Vec<&str> = lines.clone();
                l.insert(i, lines[i]);
                text = l.join("\n");
            }
            4 if !lines.is_empty() => {
                let i = (a as usize) % lines.len();
                let mut l = lines.clone();
                l.remove(i);
                text = l.join("\n");
            }
            5 => {
                let cut = (a as usize) % (text.len() + 1);
                let cut = (0..=cut)
                    .rev()
                    .find(|&c| text.is_char_boundary(c))
                    .unwrap_or(0);
                text.truncate(cut);
            }
            6 => {
                // An unknown key in a random table.
                if let Some(l) = leaf {
                    let parent = &l[..l.len().saturating_sub(1)];
                    if let Some(toml::Value::Table(t)) = get_mut(&mut doc, parent) {
                        t.insert(format!("unknown_{b}"), odd_value(b));
                    }
                    text = toml::to_string(&doc).unwrap_or_default();
                }
            }
            _ => {
                // An unknown enum word where a word is.
                if let Some(l) = leaf {
                    if let Some(v) = get_mut(&mut doc, &l) {
                        if v.is_str() {
                            *v = toml::Value::String(
                                ["ide al", "PIECES", "", "step2", "mpc"][(b as usize) % 5].into(),
                            );
                        }
                    }
                    text = toml::to_string(&doc).unwrap_or_default();
                }
            }
        }
    }
    text
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    #[test]
    fn mutated_scenarios_load_or_are_refused_never_panic(
        which in 0usize..2,
        ops in proptest::collection::vec((any::<u8>(), any::<u64>(), any::<u64>()), 1..5),
    ) {
        let (name, original) = builtin::BUILTIN[which];
        let source = Source { name: format!("{name}.toml"), text: mutate(original, &ops) };
        match parse(&source, &[]) {
            Ok(scenario) => {
                // It validated: it must also run (briefly) without panicking.
                let mut short = scenario.clone();
                short.duration_s = short.duration_s.min(0.2);
                if let Ok(mut sim) = short.build() {
                    let out = sim.run();
                    prop_assert!(!out.trace.rows.is_empty());
                }
            }
            Err(e) => {
                prop_assert_eq!(&e.source, &source.name);
                prop_assert!(!e.message.is_empty());
            }
        }
    }

    #[test]
    fn arbitrary_set_overrides_never_panic(
        key in "[a-z_.\\[\\]0-9]{1,40}",
        value in ".{0,20}",
    ) {
        let (name, text) = builtin::BUILTIN[0];
        let source = Source { name: name.into(), text: text.into() };
        let _ = parse(&source, &[format!("{key}={value}")]);
    }
}
