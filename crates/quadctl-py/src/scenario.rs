//! `quadctl.Scenario`: a validated scenario, from a built-in name or a TOML file, with overrides
//! that take the same keys and give the same errors as the CLI's `--set`.

use crate::error::{from_load, scenario_error};
use crate::guard::catch;
use crate::values;
use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use quadctl::scenario::load::{self, Source};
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
    /// Loads a built-in scenario by name (`"circle"`, `"stretches"`) or a TOML file by path.
    ///
    /// # Errors
    /// `ScenarioError` for an unknown name, an unreadable file or any bad key or value.
    #[staticmethod]
    fn load(py: Python<'_>, name_or_path: PathBuf) -> PyResult<Self> {
        let Some(spec) = name_or_path.to_str() else {
            return Err(scenario_error(
                py,
                format!("{}: the path is not valid UTF-8", name_or_path.display()),
                None,
                "the path is not valid UTF-8".into(),
            ));
        };
        let spec = spec.to_string();
        let source = py.detach(move || catch(move || load::read_source(&spec)))?;
        let source = source.map_err(|e| from_load(py, e))?;
        Self::parse(py, source.name, source.text, Vec::new())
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
