//! `pbi.Bridge`: a bridge from a file, a dict, arguments or arrays; its modes, shapes,
//! coupled modes and export.

use crate::errors::{Failure, OrRaise};
use crate::value::from_dict;
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyTuple};
use std::path::PathBuf;

/// A bridge: an FE beam, a modal bridge or a matrix bridge, checked and assembled.
#[pyclass(module = "pbi", frozen)]
pub struct Bridge {
    pub(crate) inner: pbi::fe_beam::Bridge,
    /// Where it came from, to send it to another process (`None`: built from arrays).
    origin: Option<Origin>,
}

impl Bridge {
    /// A bridge built in Rust (it travels to another process only as what it is made of).
    pub(crate) fn built(inner: pbi::fe_beam::Bridge) -> Bridge {
        Bridge {
            inner,
            origin: None,
        }
    }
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
        let (parsed, _): (pbi::fe_beam::BridgeSpec, _) = from_dict(spec, "bridge").or_raise()?;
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
        Bridge::of_spec(pbi::fe_beam::BridgeSpec::paper_beam())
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
        let spec: pbi::fe_beam::ModalBridgeSpec =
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
    fn modes<'py>(
        &self,
        py: Python<'py>,
        n: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, PyDict>> {
        let n = crate::value::whole(n, "n", u32::MAX as u64)?.map(|n| n as usize);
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
    fn export<'py>(
        &self,
        py: Python<'py>,
        out: PathBuf,
        modes: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Vec<String>> {
        let modes = crate::value::whole(modes, "modes", u32::MAX as u64)?.map(|n| n as usize);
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
        n: Option<&Bound<'py, PyAny>>,
    ) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
        let n = crate::value::whole(n, "n", u32::MAX as u64)?.map(|n| n as usize);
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
                    Failure::from(
                        pbi::types::ModelError::from(e).within(format!("positions_m[{i}]")),
                    )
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
        let frozen = report.coupled.map(|c| c.positions).unwrap_or_default();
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
    fn of_spec(spec: pbi::fe_beam::BridgeSpec) -> PyResult<Bridge> {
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
fn pedestrian_of(object: &Bound<'_, PyAny>) -> PyResult<pbi::biodyn::Pedestrian> {
    let body = if let Ok(name) = object.extract::<String>() {
        pbi::biodyn::Pedestrian::preset(&name).or_raise()?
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
        pbi::biodyn::Pedestrian {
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
pub(crate) fn toml_text(value: &toml::Value) -> String {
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
