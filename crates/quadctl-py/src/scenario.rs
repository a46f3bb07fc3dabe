//! `quadctl.Scenario`: a validated scenario, from a built-in name or a TOML file, with overrides
//! that take the same keys and give the same errors as the CLI's `--set`.

use crate::error::{from_load, scenario_error};
use crate::guard::catch;
use crate::values;
use pyo3::exceptions::{PyKeyError, PyRuntimeError};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyString, PyTuple};
use quadctl::scenario::load::{self, LoadError, Source};
use quadctl::scenario::Scenario;
use std::path::PathBuf;

/// A validated scenario. Immutable: `with_values` returns a new one.
#[pyclass(name = "Scenario", module = "quadctl", frozen)]
pub struct PyScenario {
    /// `circle (built-in)` or the file path, for messages.
    source_name: String,
    /// The TOML text as read.
    text: String,
    /// The overrides so far, in order: (`KEY=VALUE` as `--set` takes it, KEY).
    overrides: Vec<(String, String)>,
    /// The scenario, validated.
    pub(crate) scenario: Scenario,
}

impl PyScenario {
    /// Parses and validates `text` with `overrides` (GIL released, panics caught).
    fn parse(
        py: Python<'_>,
        source_name: String,
        text: String,
        overrides: Vec<(String, String)>,
    ) -> PyResult<Self> {
        let source = Source {
            name: source_name,
            text,
        };
        let sets: Vec<String> = overrides.iter().map(|(a, _)| a.clone()).collect();
        let (source, parsed) = py.detach(move || {
            catch(move || {
                let parsed = load::parse(&source, &sets);
                (source, parsed)
            })
        })?;
        match parsed {
            Ok(scenario) => Ok(Self {
                source_name: source.name,
                text: source.text,
                overrides,
                scenario,
            }),
            Err(e) => Err(from_load(py, e)),
        }
    }

    /// The scenario read by `read` (a built-in or a file; GIL released, panics caught),
    /// validated.
    fn read(
        py: Python<'_>,
        read: impl FnOnce() -> Result<Source, LoadError> + Send,
    ) -> PyResult<Self> {
        let source = py.detach(move || catch(read))?;
        let source = source.map_err(|e| from_load(py, e))?;
        Self::parse(py, source.name, source.text, Vec::new())
    }

    /// The scenario file at `path`, validated.
    fn read_file(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let path = utf8(py, &path)?;
        Self::read(py, move || load::from_file(std::path::Path::new(&path)))
    }

    /// The scenario as a TOML document, every default written out (what `to_toml` writes).
    fn document(&self) -> PyResult<toml::Value> {
        catch(|| toml::Value::try_from(self.scenario.resolved()))?
            .map_err(|e| PyRuntimeError::new_err(format!("cannot write the scenario as TOML: {e}")))
    }

    /// A copy with `KEY=VALUE` appended to the overrides, validated.
    pub(crate) fn with_assignments(
        &self,
        py: Python<'_>,
        more: impl IntoIterator<Item = (String, String)>,
    ) -> PyResult<Self> {
        let mut overrides = self.overrides.clone();
        overrides.extend(more);
        Self::parse(py, self.source_name.clone(), self.text.clone(), overrides)
    }
}

/// A path as text (the loader takes UTF-8 paths).
fn utf8(py: Python<'_>, path: &std::path::Path) -> PyResult<String> {
    path.to_str().map(str::to_string).ok_or_else(|| {
        scenario_error(
            py,
            format!("{}: the path is not valid UTF-8", path.display()),
            None,
            "the path is not valid UTF-8".into(),
        )
    })
}

/// `KEY=VALUE` as `--set` takes it, from a key and a TOML value.
pub(crate) fn assignment(py: Python<'_>, key: &str, value: &toml::Value) -> PyResult<String> {
    let key = key.trim();
    if key.is_empty() || key.contains('=') || key.contains('\n') {
        let rule = "is not a dotted key path (e.g. controller.hinf.w1 or disturbance[0].value)";
        return Err(scenario_error(
            py,
            format!("with_values: {key}: {rule}"),
            Some(key.to_string()),
            rule.into(),
        ));
    }
    Ok(format!("{key}={value}"))
}

#[pymethods]
impl PyScenario {
    /// A built-in scenario by name or a TOML file: a `str` is a built-in name unless it looks
    /// like a path (as the CLI reads it: `"circle"`, `"scenarios/circle.toml"`); any other
    /// path-like (`pathlib.Path`) is always a file, even when it is named like a built-in.
    ///
    /// # Errors
    /// `ScenarioError` for an unknown name, an unreadable file or any bad key or value;
    /// `TypeError` for an argument that is neither a str nor a path.
    #[staticmethod]
    fn load(py: Python<'_>, name_or_path: &Bound<'_, PyAny>) -> PyResult<Self> {
        if let Ok(spec) = name_or_path.cast::<PyString>() {
            let spec: String = spec.extract()?;
            return Self::read(py, move || load::read_source(&spec));
        }
        Self::read_file(py, name_or_path.extract()?)
    }

    /// The built-in scenario `name` (`"circle"`, `quadctl.BUILTIN_SCENARIOS`), never a file.
    ///
    /// # Errors
    /// `ScenarioError` (key None) listing the built-in names for an unknown name.
    #[staticmethod]
    fn builtin(py: Python<'_>, name: String) -> PyResult<Self> {
        Self::read(py, move || load::builtin(&name))
    }

    /// The scenario file at `path` (a str or a path-like), always a file, even when it is
    /// named like a built-in.
    ///
    /// # Errors
    /// `ScenarioError` for an unreadable file or any bad key or value.
    #[staticmethod]
    fn from_file(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        Self::read_file(py, path)
    }

    /// The value at a dotted key in the spelling of `--set` (`"plant.mass_scale"`,
    /// `"disturbance[0].value"`, `"plant"` for the whole table as a dict), every default
    /// filled in, as a bool, int, float, str, list or dict.
    ///
    /// # Errors
    /// `KeyError` naming the key when the scenario has no value there.
    fn __getitem__<'py>(&self, py: Python<'py>, key: &str) -> PyResult<Bound<'py, PyAny>> {
        let doc = self.document()?;
        match load::value_at(&doc, key.trim()) {
            Some(v) => values::to_python(py, v),
            None => Err(PyKeyError::new_err(format!(
                "{key}: not a key of this scenario (a dotted key path as --set takes it, e.g. \
                 plant.mass_scale or disturbance[0].value)"
            ))),
        }
    }

    /// Whether the scenario has a value at the dotted key `key` (see `__getitem__`).
    fn __contains__(&self, key: &str) -> PyResult<bool> {
        Ok(load::value_at(&self.document()?, key.trim()).is_some())
    }

    /// The scenario as a nested dict, every default filled in (what `to_toml` writes).
    ///
    /// # Errors
    /// `RuntimeError` if the scenario cannot be serialised (not expected).
    fn to_dict<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        values::to_python(py, &self.document()?)
    }

    /// A new scenario with the values of `values` (dotted key path → value) set, as the CLI's
    /// `--set KEY=VALUE` would set them; the keys are applied in the dict's order.
    ///
    /// # Errors
    /// `ScenarioError` for an unknown key or a value that breaks a rule; `TypeError` naming the
    /// key for a value with no TOML form (None, an arbitrary object) or a key that is not a str.
    fn with_values(&self, py: Python<'_>, values: &Bound<'_, PyDict>) -> PyResult<Self> {
        let mut more = Vec::with_capacity(values.len());
        for (k, v) in values.iter() {
            let key: String = k.extract().map_err(|_| {
                pyo3::exceptions::PyTypeError::new_err(format!(
                    "with_values: a key must be a str (a dotted key path), got {}",
                    k.repr().map(|r| r.to_string()).unwrap_or_default()
                ))
            })?;
            let value = values::to_toml(key.trim(), &v)?;
            more.push((assignment(py, &key, &value)?, key.trim().to_string()));
        }
        self.with_assignments(py, more)
    }

    /// The scenario as TOML, every default written out (the body of the CLI's `scenario.toml`:
    /// loading it again gives the same scenario).
    ///
    /// # Errors
    /// `RuntimeError` if the scenario cannot be serialised (not expected).
    fn to_toml(&self) -> PyResult<String> {
        catch(|| toml::to_string(&self.scenario.resolved()))?
            .map_err(|e| PyRuntimeError::new_err(format!("cannot write the scenario as TOML: {e}")))
    }

    /// The scenario's `name`.
    #[getter]
    fn name(&self) -> String {
        self.scenario.name.clone()
    }

    /// The controller the scenario runs (`controller.kind`: `"mpc-hinf"` or `"backstepping"`).
    #[getter]
    fn controller(&self) -> &str {
        self.scenario.controller.name()
    }

    /// The overrides applied so far, as `(key, TOML value text)` pairs in order.
    #[getter]
    fn overrides(&self) -> Vec<(String, String)> {
        self.overrides
            .iter()
            .map(|(a, k)| {
                let value = a.split_once('=').map(|(_, v)| v).unwrap_or_default();
                (k.clone(), value.to_string())
            })
            .collect()
    }

    fn __repr__(&self) -> String {
        format!(
            "Scenario({:?} from {:?}, {} override(s))",
            self.scenario.name,
            self.source_name,
            self.overrides.len()
        )
    }

    /// Pickling (for Ray and multiprocessing): the source text and the overrides, re-validated
    /// on load.
    fn __reduce__<'py>(
        &self,
        py: Python<'py>,
    ) -> PyResult<(Bound<'py, PyAny>, Bound<'py, PyTuple>)> {
        let f = py
            .import("quadctl._quadctl")?
            .getattr("_scenario_from_parts")?;
        let overrides: Vec<(String, String)> = self.overrides.clone();
        let args = PyTuple::new(
            py,
            [
                self.source_name.clone().into_pyobject(py)?.into_any(),
                self.text.clone().into_pyobject(py)?.into_any(),
                overrides.into_pyobject(py)?.into_any(),
            ],
        )?;
        Ok((f, args))
    }
}

/// Rebuilds a pickled [`PyScenario`] (see `Scenario.__reduce__`).
///
/// # Errors
/// `ScenarioError` if the parts no longer validate.
#[pyfunction]
#[pyo3(name = "_scenario_from_parts")]
pub fn scenario_from_parts(
    py: Python<'_>,
    source_name: String,
    text: String,
    overrides: Vec<(String, String)>,
) -> PyResult<PyScenario> {
    PyScenario::parse(py, source_name, text, overrides)
}
