//! `pbi.Scenario`: a scenario from a file, a dict or a bridge, and the default one.

use crate::bridge::{Bridge, toml_text};
use crate::errors::{Failure, OrRaise};
use crate::value::from_dict;
use pbi::study::ScenarioFile;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use std::path::PathBuf;

/// A checked scenario: bridge, walkers or streams, output, solver and baseline options.
#[pyclass(module = "pbi", frozen)]
pub struct Scenario {
    pub(crate) inner: pbi::study::Scenario,
    /// How to build it again in another process.
    spec: Spec,
}

#[derive(Clone)]
pub(crate) enum Spec {
    Default,
    File(PathBuf),
    /// A dict, as TOML text.
    Toml(String),
    /// Built on a bridge given apart: not sent to other processes.
    OnBridge,
}

impl Scenario {
    pub(crate) fn load(path: Option<PathBuf>) -> PyResult<Scenario> {
        let inner = pbi::study::load_scenario(path.as_deref()).or_raise()?;
        Ok(Scenario {
            inner,
            spec: path.map_or(Spec::Default, Spec::File),
        })
    }

    pub(crate) fn of_toml(text: &str) -> PyResult<Scenario> {
        let file: ScenarioFile = toml::from_str(text)
            .map_err(|e| Failure::other(format!("a pickled scenario: {e}")))
            .or_raise()?;
        Ok(Scenario {
            inner: file.build(None).or_raise()?,
            spec: Spec::Toml(text.to_string()),
        })
    }

    /// The scenario, with another signal for its summaries when given (checked at its sample
    /// rate).
    pub(crate) fn with_signal(self, signal: Option<&str>) -> PyResult<pbi::study::Scenario> {
        let Some(text) = signal else {
            return Ok(self.inner);
        };
        let parsed: pbi::metrics::Signal = text
            .parse()
            .map_err(|e: String| Failure::input("signal", format!("\"{text}\""), &e))?;
        self.inner.with_signal(parsed).or_raise()
    }

    pub(crate) fn spec(&self) -> PyResult<(String, String)> {
        Ok(match &self.spec {
            Spec::Default => ("default".into(), String::new()),
            Spec::File(p) => ("file".into(), p.display().to_string()),
            Spec::Toml(t) => ("toml".into(), t.clone()),
            Spec::OnBridge => {
                return Err(Failure::other(
                    "a scenario built on a bridge object cannot be sent to another process: \
                     give the bridge in the scenario's `bridge` table (a file or `inline`)",
                )
                .into());
            }
        })
    }
}

#[pymethods]
impl Scenario {
    /// The scenario of a TOML file (relative paths inside are relative to it).
    #[staticmethod]
    fn from_file(py: Python<'_>, path: &Bound<'_, PyAny>) -> PyResult<Scenario> {
        let path = crate::value::path(path, "path").or_raise()?;
        py.detach(|| pbi::study::load_scenario(Some(&path)))
            .or_raise()
            .map(|inner| Scenario {
                inner,
                spec: Spec::File(path),
            })
    }

    /// The scenario of a dict with the keys of a scenario file (the same checks and
    /// messages; relative paths are relative to the working directory). With `bridge`, the
    /// scenario runs on that bridge and leaves out `bridge`.
    #[staticmethod]
    #[pyo3(signature = (spec, bridge=None))]
    pub(crate) fn from_dict(
        spec: &Bound<'_, PyAny>,
        bridge: Option<&Bridge>,
    ) -> PyResult<Scenario> {
        let (file, value): (ScenarioFile, _) = from_dict(spec, "scenario").or_raise()?;
        match bridge {
            Some(b) => Ok(Scenario {
                inner: file.build_on(b.inner.clone(), None).or_raise()?,
                spec: Spec::OnBridge,
            }),
            None => Ok(Scenario {
                inner: file.build(None).or_raise()?,
                spec: Spec::Toml(toml_text(&value)),
            }),
        }
    }

    /// The scenario's name.
    #[getter]
    fn name(&self) -> String {
        self.inner.name.clone()
    }

    /// The bridge.
    #[getter]
    fn bridge(&self) -> Bridge {
        Bridge::built(self.inner.bridge.clone())
    }

    /// The signal every summary reads (`[output] signal`), as written.
    #[getter]
    fn signal(&self) -> String {
        self.inner.signal.to_string()
    }

    /// The sample rate of every response \[Hz\].
    #[getter]
    fn sample_rate_hz(&self) -> f64 {
        self.inner.options.output.sample_rate_hz
    }

    /// The bridge's first natural frequency F_1 \[Hz\].
    #[getter]
    fn first_frequency_hz(&self) -> f64 {
        self.inner.bridge.modes.frequencies_hz()[0]
    }

    fn __repr__(&self) -> String {
        format!("Scenario({:?})", self.inner.name)
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let me = slf.get();
        let (kind, payload) = me.spec()?;
        // A file by its absolute path (a worker may run elsewhere), the names kept as read
        // here: they are in the reports.
        let payload = match kind.as_str() {
            "file" => std::path::absolute(&payload).map_or(payload, |p| p.display().to_string()),
            _ => payload,
        };
        let rebuild = py.import("pbi._pbi")?.getattr("_scenario")?;
        let args = [
            kind,
            payload,
            me.inner.name.clone(),
            me.inner.source.clone(),
        ];
        PyTuple::new(py, [rebuild, PyTuple::new(py, args)?.into_any()])
    }
}

/// Rebuilds a pickled scenario, with the name and source it had.
#[pyfunction]
pub fn _scenario(kind: &str, payload: &str, name: String, source: String) -> PyResult<Scenario> {
    let mut scenario = match kind {
        "default" => Scenario::load(None),
        "file" => Scenario::load(Some(PathBuf::from(payload))),
        _ => Scenario::of_toml(payload),
    }?;
    scenario.inner.name = name;
    scenario.inner.source = source;
    Ok(scenario)
}

/// The built-in default scenario: the paper's beam, subject SA, F_p = 1.9 Hz.
#[pyfunction]
pub fn default_scenario() -> PyResult<Scenario> {
    Scenario::load(None)
}

/// The scenario a Python argument stands for: a `Scenario`, a path, a dict, or `None` (the
/// default).
pub(crate) fn scenario_of(object: Option<&Bound<'_, PyAny>>) -> PyResult<Scenario> {
    let Some(object) = object.filter(|o| !o.is_none()) else {
        return Scenario::load(None);
    };
    if let Ok(s) = object.cast::<Scenario>() {
        let s = s.get();
        return Ok(Scenario {
            inner: s.inner.clone(),
            spec: s.spec.clone(),
        });
    }
    if object.cast::<PyDict>().is_ok() {
        return Scenario::from_dict(object, None);
    }
    if object.extract::<PathBuf>().is_ok() {
        return Scenario::from_file(object.py(), object);
    }
    Err(Failure::input(
        "scenario",
        object,
        "give a pbi.Scenario, a path to a scenario file, a dict, or None for the default",
    )
    .into())
}
