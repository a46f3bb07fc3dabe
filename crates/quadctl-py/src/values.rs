//! Python values as TOML values, for `Scenario.with_values`, and back, for `Scenario[key]` and
//! `Scenario.to_dict()`.
//!
//! Python is typed, so nothing is guessed: `"1.3"` stays a string (and the scenario then says
//! that a number is expected), `True` a boolean, `[0, 0]` an array. A value that has no TOML form
//! (None, an arbitrary object) is a `TypeError` naming the key. numpy scalars and arrays are
//! taken through their `tolist()`.

use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyBool, PyDict, PyFloat, PyInt, PyList, PyString, PyTuple};

/// Nesting depth beyond which a value is refused (a scenario nests a few levels; this stops a
/// self-containing list from recursing for ever).
const MAX_DEPTH: usize = 32;

fn type_error(key: &str, what: &str, obj: &Bound<'_, PyAny>) -> PyErr {
    let type_name = obj
        .get_type()
        .name()
        .map(|n| n.to_string())
        .unwrap_or_else(|_| "?".into());
    PyTypeError::new_err(format!("{key}: {what} (got a value of type {type_name})"))
}

/// The TOML value of `obj`; `key` is its dotted path, for messages.
///
/// # Errors
/// `TypeError` naming the key for None, an object with no TOML form, a dict key that is not a
/// string, or an integer beyond 64 bits.
pub fn to_toml(key: &str, obj: &Bound<'_, PyAny>) -> PyResult<toml::Value> {
    to_toml_at(key, obj, 0)
}

fn to_toml_at(key: &str, obj: &Bound<'_, PyAny>, depth: usize) -> PyResult<toml::Value> {
    if depth > MAX_DEPTH {
        return Err(type_error(key, "the value nests too deeply", obj));
    }
    if obj.is_none() {
        return Err(type_error(
            key,
            "None is not a scenario value (to keep the default, leave the key out)",
            obj,
        ));
    }
    if obj.is_instance_of::<PyBool>() {
        return Ok(toml::Value::Boolean(obj.extract()?));
    }
    if obj.is_instance_of::<PyInt>() {
        return obj
            .extract::<i64>()
            .map(toml::Value::Integer)
            .map_err(|_| type_error(key, "the integer does not fit in 64 bits", obj));
    }
    if obj.is_instance_of::<PyFloat>() {
        return Ok(toml::Value::Float(obj.extract()?));
    }
    if obj.is_instance_of::<PyString>() {
        return Ok(toml::Value::String(obj.extract()?));
    }
    if let Ok(list) = obj.cast::<PyList>() {
        return array(key, list.iter(), depth);
    }
    if let Ok(tuple) = obj.cast::<PyTuple>() {
        return array(key, tuple.iter(), depth);
    }
    if let Ok(dict) = obj.cast::<PyDict>() {
        let mut table = toml::Table::new();
        for (k, v) in dict.iter() {
            let name: String = k
                .extract()
                .map_err(|_| type_error(key, "a table's keys must be strings", &k))?;
            let sub = format!("{key}.{name}");
            table.insert(name, to_toml_at(&sub, &v, depth + 1)?);
        }
        return Ok(toml::Value::Table(table));
    }
    // numpy scalars (np.float64 is a float already) and arrays.
    if obj.hasattr("tolist")? {
        let plain = obj.call_method0("tolist")?;
        if !plain.is(obj) {
            return to_toml_at(key, &plain, depth + 1);
        }
    }
    Err(type_error(
        key,
        "must be a bool, int, float, str, list, tuple or dict",
        obj,
    ))
}

/// The Python value of a TOML value: bool, int, float, str, list or dict (a date-time, which
/// no scenario key takes, as its TOML text).
///
/// # Errors
/// Python's, if an object cannot be made (out of memory).
pub fn to_python<'py>(py: Python<'py>, value: &toml::Value) -> PyResult<Bound<'py, PyAny>> {
    Ok(match value {
        toml::Value::Boolean(b) => PyBool::new(py, *b).to_owned().into_any(),
        toml::Value::Integer(i) => i.into_pyobject(py)?.into_any(),
        toml::Value::Float(x) => PyFloat::new(py, *x).into_any(),
        toml::Value::String(s) => PyString::new(py, s).into_any(),
        toml::Value::Datetime(d) => PyString::new(py, &d.to_string()).into_any(),
        toml::Value::Array(items) => {
            let list = PyList::empty(py);
            for item in items {
                list.append(to_python(py, item)?)?;
            }
            list.into_any()
        }
        toml::Value::Table(table) => {
            let dict = PyDict::new(py);
            for (k, v) in table {
                dict.set_item(k, to_python(py, v)?)?;
            }
            dict.into_any()
        }
    })
}

fn array<'py>(
    key: &str,
    items: impl Iterator<Item = Bound<'py, PyAny>>,
    depth: usize,
) -> PyResult<toml::Value> {
    items
        .enumerate()
        .map(|(i, v)| to_toml_at(&format!("{key}[{i}]"), &v, depth + 1))
        .collect::<PyResult<Vec<_>>>()
        .map(toml::Value::Array)
}
