//! The lateral studies (`pbi_study::lateral`): a lateral walker's equivalent coefficients, and
//! the critical crowds of a bridge's lateral modes.

use crate::errors::{Failure, OrRaise};
use pbi::study::lateral::{Body, coefficients, stability};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::PathBuf;

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(lateral_coefficients, m)?)?;
    m.add_function(wrap_pyfunction!(lateral_stability, m)?)?;
    Ok(())
}

/// The lateral walker of a preset's name or a dict of the keys of `[lateral] pedestrian`.
fn body(pedestrian: Option<&Bound<'_, PyAny>>) -> PyResult<Body> {
    let Some(p) = pedestrian.filter(|p| !p.is_none()) else {
        return Ok(Body::default());
    };
    if let Ok(name) = p.extract::<String>() {
        return Ok(Body {
            preset: Some(name),
            ..Body::default()
        });
    }
    crate::value::from_argument::<Body>(p, "pedestrian").or_raise()
}

/// The time-domain search asked for: `True` (its defaults), a dict of its fields, or nothing.
fn time_domain_of(
    value: Option<&Bound<'_, PyAny>>,
) -> PyResult<Option<stability::TimeDomainRequest>> {
    let Some(v) = value.filter(|v| !v.is_none()) else {
        return Ok(None);
    };
    if v.is_instance_of::<pyo3::types::PyBool>() {
        return Ok(v
            .extract::<bool>()?
            .then(stability::TimeDomainRequest::default));
    }
    if v.cast::<pyo3::types::PyDict>().is_err() {
        return Err(Failure::input(
            "time_domain",
            crate::value::a_type(v),
            "give True (the defaults), or a dict of `clusters`, `duration_s`, `settle_s`",
        )
        .into());
    }
    Ok(Some(
        crate::value::from_argument::<stability::TimeDomainRequest>(v, "time_domain").or_raise()?,
    ))
}

/// A lateral walker's equivalent damping and added mass on a deck moving harmonically at each
/// of `frequencies_hz` (`pbi_study::lateral::coefficients`, as `pbi lateral coefficients`):
/// the report as a dict, its rows as columns.
#[pyfunction]
#[pyo3(signature = (frequencies_hz=None, *, pedestrian=None, pace_frequency_hz=1.8, cycles=None, gravity_m_s2=9.80665))]
fn lateral_coefficients<'py>(
    py: Python<'py>,
    frequencies_hz: Option<&Bound<'py, PyAny>>,
    pedestrian: Option<&Bound<'py, PyAny>>,
    pace_frequency_hz: f64,
    cycles: Option<&Bound<'py, PyAny>>,
    gravity_m_s2: f64,
) -> PyResult<Bound<'py, PyDict>> {
    let cycles = crate::value::whole(cycles, "cycles", u32::MAX as u64)?.map(|n| n as usize);
    let request = coefficients::Request {
        pedestrian: body(pedestrian)?,
        pace_frequency_hz,
        frequencies_hz: match frequencies_hz.filter(|f| !f.is_none()) {
            Some(f) => crate::value::floats(f, "frequencies_hz").or_raise()?,
            None => coefficients::default_frequencies(),
        },
        cycles,
        gravity_m_s2,
    };
    let report = py.detach(|| coefficients::run(&request)).or_raise()?;
    let out = PyDict::new(py);
    out.set_item("pedestrian", crate::data::object(py, &report.pedestrian)?)?;
    out.set_item("pace_frequency_hz", report.pace_frequency_hz)?;
    out.set_item("lateral_frequency_hz", report.lateral_frequency_hz)?;
    out.set_item("method", report.method)?;
    out.set_item("rows", crate::data::columns(py, &report.rows)?)?;
    Ok(out)
}

/// The critical crowds of the lateral modes (`pbi_study::lateral::stability`, as
/// `pbi lateral stability`): of a bridge file of lateral modes, or of a scenario's lateral
/// bridge with its lateral dampers. The report as a dict.
#[pyfunction]
#[pyo3(signature = (bridge=None, *, scenario=None, k_n_s_per_m=300.0, curve="walker", pedestrian=None, pace_frequency_hz=1.8, modes=None, max_walkers=1e5, gravity_m_s2=9.80665, time_domain=None))]
#[allow(clippy::too_many_arguments)]
fn lateral_stability<'py>(
    py: Python<'py>,
    bridge: Option<PathBuf>,
    scenario: Option<&Bound<'py, PyAny>>,
    k_n_s_per_m: f64,
    curve: &str,
    pedestrian: Option<&Bound<'py, PyAny>>,
    pace_frequency_hz: f64,
    modes: Option<&Bound<'py, PyAny>>,
    max_walkers: f64,
    gravity_m_s2: f64,
    time_domain: Option<&Bound<'py, PyAny>>,
) -> PyResult<Bound<'py, PyAny>> {
    let lateral_bridge = match (bridge, scenario.filter(|s| !s.is_none())) {
        (Some(_), Some(_)) => {
            return Err(Failure::input(
                "scenario",
                "given with `bridge`",
                "give a bridge file of lateral modes or a scenario, not both",
            )
            .into());
        }
        (Some(path), None) => pbi::study::load_lateral_bridge(&path).or_raise()?,
        (None, s) => {
            let scenario = crate::scenario::scenario_of(s)?;
            match &scenario.inner.lateral {
                Some(l) => l.bridge.clone(),
                None => {
                    return Err(Failure::input(
                        "scenario",
                        scenario.inner.name.clone(),
                        "has no lateral modes: give it a `lateral` table naming a bridge of \
                         lateral modes, or a bridge whose modes are lateral (docs/lateral.md)",
                    )
                    .into());
                }
            }
        }
    };
    let modes = crate::value::whole(modes, "modes", u32::MAX as u64)?.map(|n| n as usize);
    let curve = match curve {
        "walker" => stability::CurveChoice::Walker,
        "arup" => stability::CurveChoice::Arup,
        "dynsys" => stability::CurveChoice::Dynsys,
        other => {
            return Err(Failure::input(
                "curve",
                format!("\"{other}\""),
                "one of \"walker\", \"arup\", \"dynsys\"",
            )
            .into());
        }
    };
    let request = stability::Request {
        k_n_s_per_m,
        curve,
        pedestrian: body(pedestrian)?,
        pace_frequency_hz,
        modes,
        max_walkers,
        gravity_m_s2,
        time_domain: time_domain_of(time_domain)?,
    };
    let report = py
        .detach(|| stability::run(&lateral_bridge, &request))
        .or_raise()?;
    crate::data::object(py, &report)
}
