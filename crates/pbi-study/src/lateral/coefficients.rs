//! `pbi lateral coefficients`: a lateral walker's equivalent damping c_p(f) and added mass
//! ΔM(f) on a deck moving harmonically at each frequency f (Macdonald 2009 Eqs 5.1–5.4), in
//! closed form (the limit of Macdonald's averages over all cycles and lags), or by his
//! procedure over a number of deck cycles.

use super::Body;
use crate::StudyError;
use biodyn::lateral::{
    Averaging, EquivalentCoefficients, LateralPedestrian, equivalent_coefficients,
    steady_state_coefficients,
};
use pbi_param::ParameterError;
use serde::{Deserialize, Serialize};

/// The coefficients to compute.
#[derive(schemars::JsonSchema, Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Request {
    /// The walker (default: Macdonald's Table 1).
    #[serde(default)]
    pub pedestrian: Body,
    /// The pace frequency F_p \[Hz\]; the lateral gait is at F_p/2 (default 1.8, Macdonald's).
    #[serde(default = "default_pace")]
    pub pace_frequency_hz: f64,
    /// The deck's frequencies \[Hz\] (default 0.05 to 3.5 Hz every 0.05 Hz, Macdonald's Fig. 9).
    #[serde(default = "default_frequencies")]
    pub frequencies_hz: Vec<f64>,
    /// Average over this many deck cycles, after 30 and over 8 lags, as Macdonald did (200 in
    /// his Fig. 9), instead of the closed form (default).
    #[serde(default)]
    pub cycles: Option<usize>,
    /// g \[m/s²\] (default 9.80665).
    #[serde(default = "default_gravity")]
    pub gravity_m_s2: f64,
}

fn default_pace() -> f64 {
    1.8
}

fn default_gravity() -> f64 {
    9.80665
}

/// 0.05, 0.10, …, 3.50 Hz.
pub fn default_frequencies() -> Vec<f64> {
    (1..=70).map(|k| k as f64 * 0.05).collect()
}

impl Default for Request {
    fn default() -> Request {
        Request {
            pedestrian: Body::default(),
            pace_frequency_hz: default_pace(),
            frequencies_hz: default_frequencies(),
            cycles: None,
            gravity_m_s2: default_gravity(),
        }
    }
}

/// The coefficients (`pbi lateral coefficients --json`).
#[derive(schemars::JsonSchema, Debug, Clone, PartialEq, Serialize)]
pub struct Report {
    /// The walker.
    pub pedestrian: LateralPedestrian,
    /// The pace frequency \[Hz\].
    pub pace_frequency_hz: f64,
    /// The lateral gait frequency, F_p/2 \[Hz\].
    pub lateral_frequency_hz: f64,
    /// `closed_form` or `averaged over N cycles`.
    pub method: String,
    /// One row per frequency: `frequency_hz`, `damping_n_s_per_m`, `added_mass_kg`.
    pub rows: Vec<EquivalentCoefficients>,
}

/// Most frequencies of one request.
pub const MAX_FREQUENCIES: usize = 100_000;

/// The coefficients at every frequency of the request.
pub fn run(request: &Request) -> Result<Report, StudyError> {
    let pace = super::pace("pace_frequency_hz", request.pace_frequency_hz)?;
    let g = pbi_param::positive("gravity_m_s2", request.gravity_m_s2)?;
    let body = request
        .pedestrian
        .build(pace, g)
        .map_err(|e| e.within("pedestrian"))?;
    if request.frequencies_hz.is_empty() || request.frequencies_hz.len() > MAX_FREQUENCIES {
        return Err(ParameterError::new(
            "frequencies_hz",
            format!("{} frequencies", request.frequencies_hz.len()),
            format!("give 1 to {MAX_FREQUENCIES}"),
        )
        .into());
    }
    for (i, &f) in request.frequencies_hz.iter().enumerate() {
        pbi_param::positive(format!("frequencies_hz[{i}]"), f)?;
    }
    if request.cycles == Some(0) {
        return Err(ParameterError::new("cycles", 0, "average over at least one cycle").into());
    }
    let lateral = 0.5 * pace;
    let rows = request
        .frequencies_hz
        .iter()
        .enumerate()
        .map(|(i, &f)| {
            let key = format!("frequencies_hz[{i}]");
            match request.cycles {
                None => steady_state_coefficients(&body, lateral, f, g),
                Some(cycles) => {
                    let averaging = Averaging {
                        cycles,
                        ..Averaging::default()
                    };
                    equivalent_coefficients(&body, lateral, f, g, &averaging)
                }
            }
            .map_err(|e| match e {
                biodyn::PedestrianError::Parameter(mut p)
                    if p.key.to_string() == "frequency_hz" =>
                {
                    p.key = key.into();
                    StudyError::from(p)
                }
                biodyn::PedestrianError::Parameter(p) => StudyError::from(p),
                other => StudyError::from(other),
            })
        })
        .collect::<Result<Vec<_>, _>>()?;
    Ok(Report {
        pedestrian: body,
        pace_frequency_hz: pace,
        lateral_frequency_hz: lateral,
        method: match request.cycles {
            None => "closed form".into(),
            Some(n) => format!("averaged over {n} deck cycles and 8 lags"),
        },
        rows,
    })
}
