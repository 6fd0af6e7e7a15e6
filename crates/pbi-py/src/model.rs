//! Bridges, scenarios and runs: `Bridge`, `Scenario`, `simulate` and what it returns.

use crate::errors::{Failure, OrRaise};
use crate::value::from_dict;
use numpy::PyArray1;
use pbi::study::{Model, ScenarioFile};
use pbi::{Channel, Response as RustResponse};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};
use std::ops::ControlFlow;
use std::path::PathBuf;

/// A bridge: an FE beam, a modal bridge or a matrix bridge, checked and assembled.
#[pyclass(module = "pbi", frozen)]
pub struct Bridge {
    pub(crate) inner: pbi::Bridge,
    /// Where it came from, to send it to another process (`None`: built from arrays).
    origin: Option<Origin>,
}

#[derive(Clone)]
enum Origin {
    File(PathBuf),
    Toml(String),
}

#[pymethods]
impl Bridge {
    /// The bridge of a bridge file (`[beam]`, `[modal]` or `[matrices]`; paths inside are
    /// relative to the file).
    #[staticmethod]
    fn from_file(py: Python<'_>, path: &Bound<'_, PyAny>) -> PyResult<Bridge> {
        let path = crate::value::path(path, "path").or_raise()?;
        Bridge::load(py, path)
    }

    /// The bridge of an FE beam bridge file given as a dict (the keys of a `[beam]` bridge
    /// file: `name`, `beam`, `damping`, `tuning`, `measured`).
    #[staticmethod]
    fn from_dict(spec: &Bound<'_, PyAny>) -> PyResult<Bridge> {
        let (parsed, _): (pbi::BridgeSpec, _) = from_dict(spec, "bridge").or_raise()?;
        Bridge::of_spec(parsed)
    }

    /// An FE beam: spans \[m\] between supports (pin at the left end, rollers elsewhere
    /// unless `supports` gives each, e.g. `["fixed", "roller"]`), uniform EI \[N·m²\] and mass
    /// per length \[kg/m\], Hermite elements about `node_spacing_m` long (default 0.5 m),
    /// modal damping ratios (the last for every higher mode; none when `None`), and
    /// optionally EI scaled so that the first frequency is `first_frequency_hz`.
    #[staticmethod]
    #[pyo3(signature = (spans_m, flexural_rigidity_n_m2, mass_per_length_kg_per_m, damping_ratios=None, supports=None, node_spacing_m=None, first_frequency_hz=None, name=None))]
    #[allow(clippy::too_many_arguments)]
    fn beam(
        spans_m: &Bound<'_, PyAny>,
        flexural_rigidity_n_m2: &Bound<'_, PyAny>,
        mass_per_length_kg_per_m: &Bound<'_, PyAny>,
        damping_ratios: Option<&Bound<'_, PyAny>>,
        supports: Option<&Bound<'_, PyAny>>,
        node_spacing_m: Option<&Bound<'_, PyAny>>,
        first_frequency_hz: Option<&Bound<'_, PyAny>>,
        name: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Bridge> {
        use crate::value::{floats, to_toml};
        fn given<'py>(o: Option<&Bound<'py, PyAny>>) -> Option<Bound<'py, PyAny>> {
            o.filter(|o| !o.is_none()).cloned()
        }
        let spans = floats(spans_m, "spans_m").or_raise()?;
        let kinds: Vec<String> = match given(supports) {
            Some(s) => s.extract().map_err(|_| {
                PyErr::from(Failure::input(
                    "supports",
                    &s,
                    "give one support per span end: \"pin\", \"roller\" or \"fixed\" (springs \
                     through Bridge.from_dict)",
                ))
            })?,
            None => std::iter::once("pin".to_string())
                .chain(std::iter::repeat_n("roller".to_string(), spans.len()))
                .collect(),
        };
        let mut beam = toml::Table::new();
        beam.insert("spans_m".into(), spans.into());
        let supports: Vec<toml::Value> = kinds
            .into_iter()
            .map(|kind| {
                let mut t = toml::Table::new();
                t.insert("kind".into(), kind.into());
                toml::Value::Table(t)
            })
            .collect();
        beam.insert("supports".into(), supports.into());
        beam.insert(
            "flexural_rigidity_n_m2".into(),
            to_toml(flexural_rigidity_n_m2, "flexural_rigidity_n_m2").or_raise()?,
        );
        beam.insert(
            "mass_per_length_kg_per_m".into(),
            to_toml(mass_per_length_kg_per_m, "mass_per_length_kg_per_m").or_raise()?,
        );
        let mut mesh = toml::Table::new();
        let spacing = match given(node_spacing_m) {
            Some(x) => to_toml(&x, "node_spacing_m").or_raise()?,
            None => 0.5.into(),
        };
        mesh.insert("node_spacing_m".into(), spacing);
        beam.insert("mesh".into(), mesh.into());
        let mut file = toml::Table::new();
        if let Some(n) = given(name) {
            file.insert("name".into(), to_toml(&n, "name").or_raise()?);
        }
        file.insert("beam".into(), beam.into());
        if let Some(z) = given(damping_ratios) {
            let mut damping = toml::Table::new();
            damping.insert("kind".into(), "modal".into());
            damping.insert(
                "ratios".into(),
                floats(&z, "damping_ratios").or_raise()?.into(),
            );
            file.insert("damping".into(), damping.into());
        }
        if let Some(f) = given(first_frequency_hz) {
            let mut tuning = toml::Table::new();
            tuning.insert(
                "first_frequency_hz".into(),
                to_toml(&f, "first_frequency_hz").or_raise()?,
            );
            file.insert("tuning".into(), tuning.into());
        }
        Bridge::of_spec(crate::value::deserialize(file.into(), "bridge").or_raise()?)
    }

    /// The paper's beam (W30x132, 14.64 m, tuned to 2.15 Hz, the measured damping).
    #[staticmethod]
    fn paper_beam() -> PyResult<Bridge> {
        Bridge::of_spec(pbi::BridgeSpec::paper_beam())
    }

    /// A modal bridge from arrays (what `[modal]` and its shapes CSV hold): `shapes[s][j]` is
    /// mode j's ordinate at station `stations_m[s]` (stations ascending along the walking
    /// line), mass-normalised \[1/√kg\] unless `modal_masses_kg` gives each mode's modal mass
    /// (the shapes then as the FE program wrote them); one damping ratio per mode or one for
    /// all; `interpolation` between stations `"cubic"` (default) or `"linear"`. Errors name
    /// the station `s` as line `s + 1` of `shapes`.
    #[staticmethod]
    #[pyo3(signature = (frequencies_hz, damping_ratios, shapes, stations_m, modal_masses_kg=None, name=None, response_position_m=None, interpolation=None))]
    #[allow(clippy::too_many_arguments)]
    fn modal(
        frequencies_hz: &Bound<'_, PyAny>,
        damping_ratios: &Bound<'_, PyAny>,
        shapes: &Bound<'_, PyAny>,
        stations_m: &Bound<'_, PyAny>,
        modal_masses_kg: Option<&Bound<'_, PyAny>>,
        name: Option<&Bound<'_, PyAny>>,
        response_position_m: Option<&Bound<'_, PyAny>>,
        interpolation: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Bridge> {
        use crate::value::{floats, rows, to_toml};
        let frequencies_hz = floats(frequencies_hz, "frequencies_hz").or_raise()?;
        let damping_ratios = floats(damping_ratios, "damping_ratios").or_raise()?;
        let shapes = rows(shapes, "shapes").or_raise()?;
        let stations_m = floats(stations_m, "stations_m").or_raise()?;
        let modal_masses_kg = modal_masses_kg
            .filter(|m| !m.is_none())
            .map(|m| floats(m, "modal_masses_kg"))
            .transpose()
            .or_raise()?;
        let name = match name.filter(|n| !n.is_none()) {
            Some(n) => to_toml(n, "name").or_raise()?,
            None => toml::Value::String(String::new()),
        };
        let response_position_m = response_position_m
            .filter(|m| !m.is_none())
            .map(|x| to_toml(x, "response_position_m"))
            .transpose()
            .or_raise()?;
        let interpolation = interpolation
            .filter(|m| !m.is_none())
            .map(|x| to_toml(x, "interpolation"))
            .transpose()
            .or_raise()?;
        let mut section = toml::Table::new();
        section.insert("shapes".into(), "shapes".into());
        section.insert("frequencies_hz".into(), frequencies_hz.into());
        section.insert("damping_ratios".into(), damping_ratios.into());
        if let Some(m) = modal_masses_kg {
            section.insert("modal_masses_kg".into(), m.into());
        }
        if let Some(x) = response_position_m {
            section.insert("response_position_m".into(), x);
        }
        if let Some(i) = interpolation {
            section.insert("interpolation".into(), i);
        }
        let mut file = toml::Table::new();
        file.insert("name".into(), name);
        file.insert("modal".into(), toml::Value::Table(section));
        let spec: pbi::ModalBridgeSpec =
            crate::value::deserialize(file.into(), "bridge").or_raise()?;
        let inner = spec
            .build_from_shapes("shapes", &stations_m, &shapes)
            .or_raise()?;
        Ok(Bridge {
            inner,
            origin: None,
        })
    }

    /// The bridge's name.
    #[getter]
    fn name(&self) -> String {
        self.inner.name.clone()
    }

    /// The deck length along the walking line \[m\].
    #[getter]
    fn length_m(&self) -> f64 {
        self.inner.line.deck_length_m()
    }

    /// The default response point \[m\].
    #[getter]
    fn response_position_m(&self) -> f64 {
        self.inner.response_position_m
    }

    /// Degrees of freedom of the bridge model.
    #[getter]
    fn dofs(&self) -> usize {
        self.inner.dofs()
    }

    /// The first `n` modes (all when `None`): a dict of arrays `mode`, `frequency_hz`,
    /// `damping_ratio`, `modal_mass_kg` (for a unit displacement at midspan, NaN at a node of
    /// the mode there) and `modal_mass_unit_max_kg` (`pbi_study::modes`, the study
    /// `pbi modes` runs).
    #[pyo3(signature = (n=None))]
    fn modes<'py>(&self, py: Python<'py>, n: Option<usize>) -> PyResult<Bound<'py, PyDict>> {
        let request = pbi::study::modes::Request {
            modes: Some(n.unwrap_or(self.inner.modes.len())),
            ..Default::default()
        };
        let report = pbi::study::modes::run(&self.inner, &request)
            .map_err(|e| crate::errors::keyword(e, &[("modes", "n")]))?;
        let count = report.frequencies_hz.len();
        let nan = |m: &[Option<f64>]| m.iter().map(|m| m.unwrap_or(f64::NAN)).collect();
        let out = PyDict::new(py);
        out.set_item(
            "mode",
            PyArray1::from_vec(py, (1..=count as i64).collect::<Vec<i64>>()),
        )?;
        out.set_item(
            "frequency_hz",
            PyArray1::from_vec(py, report.frequencies_hz),
        )?;
        out.set_item(
            "damping_ratio",
            PyArray1::from_vec(py, report.damping_ratios),
        )?;
        out.set_item(
            "modal_mass_kg",
            PyArray1::<f64>::from_vec(py, nan(&report.modal_masses_kg)),
        )?;
        out.set_item(
            "modal_mass_unit_max_kg",
            PyArray1::<f64>::from_vec(py, nan(&report.modal_masses_unit_max_kg)),
        )?;
        Ok(out)
    }

    /// Writes the bridge in the forms other programs exchange into the folder `out`
    /// (`pbi_study::export`, the study `pbi export` runs): `modal.toml` with `shapes.csv` of
    /// the first `modes` modes (all when `None`), and for an fe-beam bridge `matrices.toml`
    /// with `M.mtx`, `K.mtx`, `line.csv`. Returns the names of the files written.
    #[pyo3(signature = (out, modes=None))]
    fn export(&self, py: Python<'_>, out: PathBuf, modes: Option<usize>) -> PyResult<Vec<String>> {
        let request = pbi::study::export::Request { modes, out };
        let report = py
            .detach(|| pbi::study::export::run(&self.inner, &request))
            .or_raise()?;
        Ok(report.files)
    }

    /// The mass-normalised mode shapes \[1/√kg\] of the first `n` modes (all when `None`) at
    /// `positions_m` along the walking line: an array positions × modes, `ψⱼ(x) = r(x)·φⱼ`.
    #[pyo3(signature = (positions_m, n=None))]
    fn mode_shapes<'py>(
        &self,
        py: Python<'py>,
        positions_m: &Bound<'py, PyAny>,
        n: Option<usize>,
    ) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
        let xs = crate::value::floats(positions_m, "positions_m").or_raise()?;
        let b = &self.inner;
        let k = b.modes.len();
        let n = n.unwrap_or(k);
        if n == 0 || n > k {
            return Err(Failure::input("n", n, &format!("must lie in 1..={k}")).into());
        }
        pbi::param::limits::SAMPLES
            .check(
                "positions_m",
                format!("{} positions", xs.len()),
                (xs.len() * n) as f64,
                "ask for fewer positions or modes",
            )
            .or_raise()?;
        let shapes: Vec<Vec<f64>> = (0..n).map(|j| b.modes.shape(j)).collect();
        let mut rows = Vec::with_capacity(xs.len());
        for (i, &x) in xs.iter().enumerate() {
            let r = b
                .line
                .interpolation_row(x)
                .map_err(|e| {
                    Failure::from(pbi::ModelError::from(e).within(format!("positions_m[{i}]")))
                })
                .or_raise()?;
            rows.push(
                shapes
                    .iter()
                    .map(|phi| r.iter().zip(phi).map(|(a, b)| a * b).sum())
                    .collect::<Vec<f64>>(),
            );
        }
        if rows.is_empty() {
            return Ok(numpy::PyArray2::zeros(py, [0, n], false));
        }
        numpy::PyArray2::from_vec2(py, &rows).map_err(|e| Failure::other(e.to_string()).into())
    }

    /// The frozen-time coupled modes with `pedestrian` (a Table 1 preset's name, or
    /// `pbi.Pedestrian`) standing at each of `positions_m` (default: the footfalls of a
    /// crossing in 0.7 m steps, as `pbi modes --pedestrian`): a dict of arrays `position_m`,
    /// `mode`, `frequency_hz` (damped), `natural_frequency_hz`, `damping_ratio`, one entry per
    /// (position, oscillatory mode), lowest frequency first at each position.
    #[pyo3(signature = (pedestrian, positions_m=None))]
    fn coupled_modes<'py>(
        &self,
        py: Python<'py>,
        pedestrian: &Bound<'py, PyAny>,
        positions_m: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let standing = pbi::study::modes::Standing {
            name: pedestrian
                .extract::<String>()
                .unwrap_or_else(|_| "pedestrian".into()),
            pedestrian: pedestrian_of(pedestrian)?,
            positions_m: positions_m
                .filter(|p| !p.is_none())
                .map(|p| crate::value::floats(p, "positions_m"))
                .transpose()
                .or_raise()?,
        };
        let request = pbi::study::modes::Request {
            modes: Some(1),
            standing: Some(standing),
            ..Default::default()
        };
        let report = py
            .detach(|| pbi::study::modes::run(&self.inner, &request))
            .map_err(|e| crate::errors::keyword(e, &[("standing.positions_m", "positions_m")]))?;
        let frozen = report.coupled.expect("asked for").positions;
        let (mut x, mut mode, mut f, mut fn_, mut z) =
            (Vec::new(), Vec::new(), Vec::new(), Vec::new(), Vec::new());
        for at in &frozen {
            for (j, m) in at.modes.iter().enumerate() {
                x.push(at.position_m);
                mode.push(j as i64 + 1);
                f.push(m.frequency_hz);
                fn_.push(m.natural_frequency_hz);
                z.push(m.damping_ratio);
            }
        }
        let out = PyDict::new(py);
        out.set_item("position_m", PyArray1::from_vec(py, x))?;
        out.set_item("mode", PyArray1::from_vec(py, mode))?;
        out.set_item("frequency_hz", PyArray1::from_vec(py, f))?;
        out.set_item("natural_frequency_hz", PyArray1::from_vec(py, fn_))?;
        out.set_item("damping_ratio", PyArray1::from_vec(py, z))?;
        Ok(out)
    }

    fn __repr__(&self) -> String {
        format!(
            "Bridge({:?}, {:.2} m, F_1 = {:.4} Hz)",
            self.inner.name,
            self.inner.line.deck_length_m(),
            self.inner.modes.frequencies_hz()[0]
        )
    }

    fn __reduce__<'py>(slf: &Bound<'py, Self>) -> PyResult<Bound<'py, PyTuple>> {
        let py = slf.py();
        let me = slf.get();
        let rebuild = py.import("pbi._pbi")?.getattr("_bridge")?;
        let args = match &me.origin {
            Some(Origin::File(p)) => ("file", p.display().to_string()),
            Some(Origin::Toml(t)) => ("toml", t.clone()),
            None => {
                return Err(Failure::other(
                    "a bridge built from arrays cannot be sent to another process: write it \
                     to a modal bridge file (docs/external-bridges.md) and use \
                     Bridge.from_file",
                )
                .into());
            }
        };
        PyTuple::new(
            py,
            [
                rebuild,
                PyTuple::new(py, [args.0, args.1.as_str()])?.into_any(),
            ],
        )
    }
}

impl Bridge {
    /// The bridge of an FE beam bridge file's contents, kept as TOML to send it to another
    /// process.
    fn of_spec(spec: pbi::BridgeSpec) -> PyResult<Bridge> {
        let text = toml::to_string(&spec)
            .map_err(|e| Failure::other(format!("a bridge as TOML: {e}")))
            .or_raise()?;
        Ok(Bridge {
            inner: spec.build().or_raise()?,
            origin: Some(Origin::Toml(text)),
        })
    }

    fn load(py: Python<'_>, path: PathBuf) -> PyResult<Bridge> {
        let inner = py.detach(|| pbi::study::load_bridge(&path)).or_raise()?;
        Ok(Bridge {
            inner,
            origin: Some(Origin::File(path)),
        })
    }
}

/// A pedestrian given in Python: a Table 1 preset's name or an object with the four
/// parameters (`pbi.Pedestrian`, or a dict of them).
fn pedestrian_of(object: &Bound<'_, PyAny>) -> PyResult<pbi::Pedestrian> {
    let body = if let Ok(name) = object.extract::<String>() {
        pbi::Pedestrian::preset(&name).or_raise()?
    } else {
        let get = |key: &str| -> PyResult<f64> {
            let value = match object.cast::<PyDict>() {
                Ok(d) => d.get_item(key)?,
                Err(_) => object.getattr(key).ok(),
            };
            value.and_then(|v| v.extract::<f64>().ok()).ok_or_else(|| {
                PyErr::from(Failure::input(
                    &format!("pedestrian.{key}"),
                    "missing",
                    "give a preset's name (\"SA\") or a pbi.Pedestrian",
                ))
            })
        };
        pbi::Pedestrian {
            mass_kg: get("mass_kg")?,
            damping_n_s_per_m: get("damping_n_s_per_m")?,
            stiffness_n_per_m: get("stiffness_n_per_m")?,
            heel_strike_velocity_m_per_s: get("heel_strike_velocity_m_per_s")?,
        }
    };
    body.validate().or_raise()?;
    Ok(body)
}

/// A dict's TOML value as the text of a TOML file (to send it to another process).
fn toml_text(value: &toml::Value) -> String {
    toml::to_string(value).expect("a table of TOML values serialises")
}

/// Rebuilds a pickled bridge.
#[pyfunction]
pub fn _bridge(kind: &str, payload: &str) -> PyResult<Bridge> {
    Python::attach(|py| match kind {
        "file" => Bridge::load(py, PathBuf::from(payload)),
        _ => {
            let value: toml::Value = toml::from_str(payload)
                .map_err(|e| Failure::other(format!("a pickled bridge: {e}")))
                .or_raise()?;
            Bridge::of_spec(crate::value::deserialize(value, "bridge").or_raise()?)
        }
    })
}

/// A checked scenario: bridge, walkers or streams, output, solver and baseline options.
#[pyclass(module = "pbi", frozen)]
pub struct Scenario {
    pub(crate) inner: pbi::Scenario,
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
        let inner = pbi::load_scenario(path.as_deref()).or_raise()?;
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
    pub(crate) fn with_signal(self, signal: Option<&str>) -> PyResult<pbi::Scenario> {
        let mut s = self.inner;
        if let Some(text) = signal {
            let parsed: pbi::metrics::Signal = text
                .parse()
                .map_err(|e: String| Failure::input("signal", format!("\"{text}\""), &e))
                .or_raise()?;
            parsed
                .check(s.options.output.sample_rate_hz)
                .map_err(|e| Failure::input("signal", format!("\"{text}\""), &e.to_string()))
                .or_raise()?;
            s.signal = parsed;
        }
        Ok(s)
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
        py.detach(|| pbi::load_scenario(Some(&path)))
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
    fn from_dict(spec: &Bound<'_, PyAny>, bridge: Option<&Bridge>) -> PyResult<Scenario> {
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
        Bridge {
            inner: self.inner.bridge.clone(),
            origin: None,
        }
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

/// One model's response: every channel as a numpy array (SI units in the names).
#[pyclass(module = "pbi", frozen)]
pub struct Response {
    /// The model (`pbi`, `mf`, `mo`).
    #[pyo3(get)]
    model: String,
    /// Sample rate \[Hz\].
    #[pyo3(get)]
    sample_rate_hz: f64,
    /// The response point \[m\].
    #[pyo3(get)]
    response_position_m: f64,
    /// Per walker: (entry, exit) times \[s\].
    #[pyo3(get)]
    on_deck_s: Vec<(f64, f64)>,
    channels: Vec<(String, Py<PyArray1<f64>>)>,
    tracks: Vec<pbi::Track>,
    samples: usize,
}

/// A channel's column name, with its unit.
fn channel_name(channel: Channel, response: &RustResponse) -> String {
    let at = |i: usize| response.response_positions_m[i];
    match channel {
        Channel::ResponseAccel => "accel_m_s2".into(),
        Channel::ResponseVelocity => "velocity_m_s".into(),
        Channel::ResponseDisplacement => "displacement_m".into(),
        Channel::PointAccel(i) => format!("accel_x{}m_m_s2", at(i)),
        Channel::PointVelocity(i) => format!("velocity_x{}m_m_s", at(i)),
        Channel::PointDisplacement(i) => format!("displacement_x{}m_m", at(i)),
        Channel::ContactForce(i) => format!("contact_force_w{i}_n"),
        Channel::BodyAccel(i) => format!("pedestrian_accel_w{i}_m_s2"),
    }
}

/// `values` as a numpy array that cannot be written (its memory is the response's, handed out
/// to every caller: `run["pbi"]["accel_m_s2"][0] = 0` raises instead of changing the run).
fn read_only(py: Python<'_>, values: Vec<f64>) -> PyResult<Py<PyArray1<f64>>> {
    let array = PyArray1::from_vec(py, values);
    let flags = PyDict::new(py);
    flags.set_item("write", false)?;
    array.call_method("setflags", (), Some(&flags))?;
    Ok(array.unbind())
}

impl Response {
    /// The response's channels as read-only arrays (moved, not copied), `time_s` first and
    /// the acceleration as the scenario's signal after the raw one.
    fn new(
        py: Python<'_>,
        model: Model,
        mut response: RustResponse,
        signal: pbi::metrics::Signal,
        filtered: Vec<f64>,
    ) -> PyResult<Response> {
        let fs = response.sample_rate_hz;
        let time: Vec<f64> = (0..response.samples).map(|i| response.time_s(i)).collect();
        let mut channels = vec![("time_s".to_string(), read_only(py, time)?)];
        let names: Vec<String> = response
            .channels
            .iter()
            .map(|c| channel_name(*c, &response))
            .collect();
        let data = std::mem::take(&mut response.data);
        let mut filtered = (signal != pbi::metrics::Signal::Raw).then_some(filtered);
        for ((name, values), channel) in names.into_iter().zip(data).zip(&response.channels) {
            channels.push((name, read_only(py, values)?));
            if *channel == Channel::ResponseAccel
                && let Some(f) = filtered.take()
            {
                channels.push((format!("accel_{}_m_s2", signal.slug()), read_only(py, f)?));
            }
        }
        Ok(Response {
            model: model.name().to_string(),
            sample_rate_hz: fs,
            response_position_m: response.response_position_m,
            on_deck_s: response.on_deck_s.clone(),
            channels,
            tracks: std::mem::take(&mut response.contact_tracks),
            samples: response.samples,
        })
    }
}

#[pymethods]
impl Response {
    /// The channel names, `time_s` first.
    fn keys(&self) -> Vec<String> {
        self.channels.iter().map(|c| c.0.clone()).collect()
    }

    fn __getitem__<'py>(&self, py: Python<'py>, name: &str) -> PyResult<Bound<'py, PyArray1<f64>>> {
        self.channels
            .iter()
            .find(|c| c.0 == name)
            .map(|c| c.1.bind(py).clone())
            .ok_or_else(|| {
                pyo3::exceptions::PyKeyError::new_err(format!(
                    "{name}: the channels are {}",
                    self.keys().join(", ")
                ))
            })
    }

    fn __contains__(&self, name: &str) -> bool {
        self.channels.iter().any(|c| c.0 == name)
    }

    fn __len__(&self) -> usize {
        self.channels.len()
    }

    /// Walker `walker`'s contact position \[m\] at every sample (NaN off the deck).
    fn contact_position_m<'py>(
        &self,
        py: Python<'py>,
        walker: usize,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let track = self.tracks.get(walker).ok_or_else(|| {
            PyErr::from(Failure::input(
                "walker",
                walker,
                &format!(
                    "must lie in 0..{} (the walkers of the run)",
                    self.tracks.len()
                ),
            ))
        })?;
        let x: Vec<f64> = (0..self.samples)
            .map(|s| track.at(s).unwrap_or(f64::NAN))
            .collect();
        Ok(PyArray1::from_vec(py, x))
    }

    /// The channels as a pandas DataFrame indexed by `time_s` (pandas imported here).
    fn to_pandas<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let columns = PyDict::new(py);
        for (name, values) in &self.channels[1..] {
            columns.set_item(name, values.bind(py))?;
        }
        let pandas = py.import("pandas")?;
        let index = pandas.call_method1(
            "Index",
            (self.channels[0].1.bind(py), py.None(), false, "time_s"),
        )?;
        let kwargs = PyDict::new(py);
        kwargs.set_item("index", index)?;
        pandas.call_method("DataFrame", (columns,), Some(&kwargs))
    }

    fn __repr__(&self) -> String {
        format!(
            "Response({}, {} samples at {} Hz: {})",
            self.model,
            self.samples,
            self.sample_rate_hz,
            self.keys().join(", ")
        )
    }
}

/// A run of a scenario through one or more models.
#[pyclass(module = "pbi", frozen)]
pub struct Run {
    /// The models run, in order.
    #[pyo3(get)]
    models: Vec<String>,
    responses: Vec<Py<Response>>,
    /// The report (`pbi run --json`).
    report: pbi::study::RunReport,
}

#[pymethods]
impl Run {
    /// What `pbi run --json` prints: the scenario, the bridge, the first walker's gait and each
    /// model's summary (peak, RMS, VDV, comfort class, EN 1990 check), as a dict.
    /// A new dict at each call: editing it changes neither the run nor the next summary.
    fn summary<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        crate::data::object(py, &self.report)
    }

    fn __getitem__<'py>(&self, py: Python<'py>, model: &str) -> PyResult<Bound<'py, Response>> {
        self.models
            .iter()
            .position(|m| m == model)
            .map(|i| self.responses[i].bind(py).clone())
            .ok_or_else(|| {
                pyo3::exceptions::PyKeyError::new_err(format!(
                    "{model}: the run has {}",
                    self.models.join(", ")
                ))
            })
    }

    fn __len__(&self) -> usize {
        self.models.len()
    }

    fn __iter__<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        PyList::new(py, &self.models)?
            .try_iter()
            .map(|i| i.into_any())
    }

    /// Every model's channels side by side: a DataFrame with columns (model, channel).
    fn to_pandas<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyAny>> {
        let frames = PyDict::new(py);
        for (m, r) in self.models.iter().zip(&self.responses) {
            frames.set_item(m, r.get().to_pandas(py)?)?;
        }
        let kwargs = PyDict::new(py);
        kwargs.set_item("axis", 1)?;
        py.import("pandas")?
            .call_method("concat", (frames,), Some(&kwargs))
    }

    fn __repr__(&self) -> String {
        format!("Run({})", self.models.join(", "))
    }
}

/// The models named in a Python argument (a string or a sequence of them).
pub(crate) fn models_of(object: &Bound<'_, PyAny>) -> PyResult<Vec<Model>> {
    let names: Vec<String> = match object.extract::<String>() {
        Ok(s) => s.split(',').map(|s| s.trim().to_string()).collect(),
        Err(_) => object.extract().map_err(|_| {
            PyErr::from(Failure::input(
                "models",
                object,
                "give model names: \"pbi\", \"mf\", \"mo\" or \"all\", or a list of them",
            ))
        })?,
    };
    pbi::parse_models(&names, "models").or_raise()
}

/// Runs a scenario (or walkers on a bridge) through the models.
#[pyfunction]
#[pyo3(signature = (scenario=None, walkers=None, models=None, signal=None, streams=None))]
pub fn simulate(
    py: Python<'_>,
    scenario: Option<&Bound<'_, PyAny>>,
    walkers: Option<&Bound<'_, PyAny>>,
    models: Option<&Bound<'_, PyAny>>,
    signal: Option<&str>,
    streams: Option<&Bound<'_, PyAny>>,
) -> PyResult<Run> {
    let given = |o: Option<&Bound<'_, PyAny>>| o.is_some_and(|o| !o.is_none());
    let models = match models {
        Some(m) => models_of(m)?,
        None => vec![Model::Pbi, Model::Mf, Model::Mo],
    };
    let chosen = match scenario {
        Some(b) if b.cast::<Bridge>().is_ok() => {
            let bridge = b.cast::<Bridge>().expect("a bridge").get();
            let spec = PyDict::new(py);
            if let Some(w) = walkers.filter(|w| !w.is_none()) {
                spec.set_item("walkers", walkers_of(w)?)?;
            }
            if let Some(s) = streams.filter(|s| !s.is_none()) {
                spec.set_item("streams", walkers_of(s)?)?;
            }
            Scenario::from_dict(spec.as_any(), Some(bridge))?
        }
        s if !given(walkers) && !given(streams) => scenario_of(s)?,
        _ => {
            return Err(Failure::input(
                if given(walkers) { "walkers" } else { "streams" },
                "given with a scenario",
                "walkers and streams go with a Bridge; a scenario has its own (`[walk]`, \
                 `[[walkers]]`, `[[streams]]`)",
            )
            .into());
        }
    };
    let scenario = chosen.with_signal(signal)?;
    let request = pbi::study::run::Request {
        models: models.clone(),
        ..Default::default()
    };
    // Ctrl-C between models (one model's run is not interrupted): its exception kept.
    let signal = std::sync::Mutex::new(None);
    let progress = || match Python::attach(|py| py.check_signals()) {
        Ok(()) => ControlFlow::Continue(()),
        Err(e) => {
            *signal.lock().unwrap_or_else(|e| e.into_inner()) = Some(e);
            ControlFlow::Break(())
        }
    };
    let done = py.detach(|| pbi::study::run::run(&scenario, &request, &progress));
    if let Some(e) = signal.into_inner().unwrap_or_else(|e| e.into_inner()) {
        return Err(e);
    }
    let pbi::study::run::Report { runs, report } = done.or_raise()?;
    let mut responses = Vec::new();
    for run in runs {
        responses.push(Py::new(
            py,
            Response::new(py, run.model, run.response, scenario.signal, run.filtered)?,
        )?);
    }
    Ok(Run {
        models: models.iter().map(|m| m.name().to_string()).collect(),
        responses,
        report,
    })
}

/// Walkers or streams given in Python (dicts with the keys of a `[[walkers]]` or
/// `[[streams]]` table, or `pbi.Walker`s and `pbi.Stream`s; one or a sequence) as a list of
/// dicts.
fn walkers_of<'py>(object: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyList>> {
    let py = object.py();
    let items: Vec<Bound<'py, PyAny>> =
        if object.cast::<PyDict>().is_ok() || object.hasattr("to_dict")? {
            vec![object.clone()]
        } else {
            object
                .try_iter()
                .map_err(|_| {
                    PyErr::from(Failure::input(
                        "walkers",
                        object,
                        "give a list of pbi.Walker (pbi.Stream) or of dicts with the keys of \
                     `[[walkers]]` (`[[streams]]`)",
                    ))
                })?
                .collect::<PyResult<_>>()?
        };
    let out = PyList::empty(py);
    for item in items {
        if item.hasattr("to_dict")? {
            out.append(item.call_method0("to_dict")?)?;
        } else {
            out.append(item)?;
        }
    }
    Ok(out)
}
