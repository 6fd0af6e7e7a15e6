//! `pbi lateral stability`: each lateral mode's critical number of walkers by Arup's formula,
//! and the bridge's (all modes and attachments together) by the complex eigenvalues with the
//! walkers smeared over the deck (`pbi_lateral::stability`).

use super::Body;
use crate::StudyError;
use biodyn::lateral::LateralPedestrian;
use fe_beam::{Bridge, ModeDirection};
use pbi_lateral::onset::{Onset, OnsetOptions, Trial};
use pbi_lateral::stability::{
    ARUP_K_N_S_PER_M, Curve, ModeFacts, Pole, Smeared, arup_critical_number,
};
use pbi_param::{Num, ParameterError};
use serde::{Deserialize, Serialize};

/// The walker's equivalent damping and added mass the eigenvalues read.
#[derive(schemars::JsonSchema, Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum CurveChoice {
    /// The walker's own c_p(f), ΔM(f), in closed form (`pbi lateral coefficients`; default).
    #[default]
    Walker,
    /// Arup's constant `c_p = −k`, no added mass.
    Arup,
    /// DynSys's default curves (c_p −300 N s/m on 0.5–1.0 Hz, to 0 at 0 and 1.5 Hz; ΔM +70 kg
    /// at 0 Hz, −45 kg on 0.5–0.8 Hz, 0 from 1.25 Hz).
    Dynsys,
    /// A table, linear between its rows and held beyond them.
    Table {
        /// Frequencies \[Hz\], increasing.
        frequencies_hz: Vec<f64>,
        /// c_p at each [N s/m] (negative: the walkers feed the deck).
        damping_n_s_per_m: Vec<f64>,
        /// ΔM at each \[kg\].
        added_mass_kg: Vec<f64>,
    },
}

/// A stability check.
#[derive(schemars::JsonSchema, Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Request {
    /// Arup's coefficient k [N s/m] (default 300, Dallard et al. 2001).
    #[serde(default = "default_k")]
    pub k_n_s_per_m: f64,
    /// The curves of the eigenvalue route (default: the walker's own).
    #[serde(default)]
    pub curve: CurveChoice,
    /// The walker of the `walker` curve (default: Macdonald's Table 1).
    #[serde(default)]
    pub pedestrian: Body,
    /// Its pace frequency \[Hz\] (default 1.8; the lateral gait is at half).
    #[serde(default = "default_pace")]
    pub pace_frequency_hz: f64,
    /// The lateral modes kept (default: all the bridge has).
    #[serde(default)]
    pub modes: Option<usize>,
    /// The largest crowd searched (default 100 000).
    #[serde(default = "default_max_walkers")]
    pub max_walkers: f64,
    /// g \[m/s²\] (default 9.80665).
    #[serde(default = "default_gravity")]
    pub gravity_m_s2: f64,
    /// The critical crowd in the time domain too, the walker (`pedestrian`) stepping in time
    /// (default: not).
    #[serde(default)]
    pub time_domain: Option<TimeDomainRequest>,
}

/// How the time-domain search steps and watches its crowds (`pbi_lateral::onset`).
#[derive(schemars::JsonSchema, Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TimeDomainRequest {
    /// Groups of walkers spread over the deck (default 64).
    #[serde(default = "default_clusters")]
    pub clusters: usize,
    /// Simulated time of each trial \[s\] (default 300).
    #[serde(default = "default_duration")]
    pub duration_s: f64,
    /// Start of the fit window \[s\] (default 60).
    #[serde(default = "default_settle")]
    pub settle_s: f64,
}

impl Default for TimeDomainRequest {
    fn default() -> TimeDomainRequest {
        TimeDomainRequest {
            clusters: default_clusters(),
            duration_s: default_duration(),
            settle_s: default_settle(),
        }
    }
}

fn default_clusters() -> usize {
    OnsetOptions::default().clusters
}
fn default_duration() -> f64 {
    OnsetOptions::default().duration_s
}
fn default_settle() -> f64 {
    OnsetOptions::default().settle_s
}

/// The critical crowd in the time domain.
#[derive(schemars::JsonSchema, Debug, Clone, PartialEq, Serialize)]
pub struct TimeDomainReport {
    /// Groups of walkers spread over the deck.
    pub clusters: usize,
    /// Simulated time of each trial \[s\].
    pub duration_s: f64,
    /// Start of the fit window \[s\].
    pub settle_s: f64,
    /// The crowd size where the deck's free vibration turns from decaying to growing (`None`:
    /// decaying up to `max_walkers`).
    pub critical_walkers: Option<f64>,
    /// Whether the search closed its bracket (to 0.2 %) within its 24 trials.
    pub converged: bool,
    /// Every crowd tried and the growth rate of the deck's energy envelope under it.
    pub trials: Vec<Trial>,
}

fn default_k() -> f64 {
    ARUP_K_N_S_PER_M
}
fn default_pace() -> f64 {
    1.8
}
fn default_max_walkers() -> f64 {
    1e5
}
fn default_gravity() -> f64 {
    9.80665
}

impl Default for Request {
    fn default() -> Request {
        Request {
            k_n_s_per_m: default_k(),
            curve: CurveChoice::default(),
            pedestrian: Body::default(),
            pace_frequency_hz: default_pace(),
            modes: None,
            max_walkers: default_max_walkers(),
            gravity_m_s2: default_gravity(),
            time_domain: None,
        }
    }
}

/// One lateral mode and Arup's critical crowd on it alone.
#[derive(schemars::JsonSchema, Debug, Clone, PartialEq, Serialize)]
pub struct ModeStability {
    /// The mode.
    #[serde(flatten)]
    pub mode: ModeFacts,
    /// Arup's critical number of walkers spread over the deck, `4π ζ f M / (k ⟨φ²⟩)`.
    pub arup_critical_walkers: Option<f64>,
}

/// The bridge's lateral stability (`pbi lateral stability --json`).
#[derive(schemars::JsonSchema, Debug, Clone, PartialEq, Serialize)]
pub struct Report {
    /// The bridge.
    pub bridge: String,
    /// Arup's k [N s/m].
    pub k_n_s_per_m: f64,
    /// Each kept mode of the bridge with its attachments that moves the deck.
    pub modes: Vec<ModeStability>,
    /// Kept modes left out of `modes` as a damper's own (the deck barely moves: a unit-peak
    /// modal mass over 10⁴ times the lightest mode's); the eigenvalues include them.
    pub damper_modes: usize,
    /// The curves of the eigenvalue route, described.
    pub curve: String,
    /// The smallest crowd spread over the deck at which a pole loses its damping, by the
    /// complex eigenvalues (`None`: stable up to `max_walkers`).
    pub critical_walkers: Option<f64>,
    /// That pole.
    pub onset: Option<Pole>,
    /// The largest crowd searched.
    pub max_walkers: f64,
    /// The critical crowd in the time domain, when asked for.
    pub time_domain: Option<TimeDomainReport>,
    /// Remarks on reading the report.
    pub notes: Vec<String>,
}

/// A mode whose unit-peak modal mass exceeds the lightest mode's this many times is a
/// damper's own, not the deck's.
pub const DECK_MODE_MASS_RATIO: f64 = 1e4;

/// `modes` parted into the deck's and the dampers' own (whose unit-peak modal mass, read by
/// `mass_kg`, exceeds the lightest mode's [`DECK_MODE_MASS_RATIO`] times: the deck barely
/// moves in them), each in the order given.
pub fn deck_and_damper_modes<T>(modes: Vec<T>, mass_kg: impl Fn(&T) -> f64) -> (Vec<T>, Vec<T>) {
    let lightest = modes.iter().map(&mass_kg).fold(f64::INFINITY, f64::min);
    modes
        .into_iter()
        .partition(|m| mass_kg(m) <= DECK_MODE_MASS_RATIO * lightest)
}

/// The lateral bridge's stability.
pub fn run(bridge: &Bridge, request: &Request) -> Result<Report, StudyError> {
    if bridge.direction != ModeDirection::Lateral {
        return Err(ParameterError::new(
            "bridge",
            format!("\"{}\"", bridge.name),
            "its modes are vertical: a lateral check needs lateral modes (a modal file with \
             `direction = \"lateral\"`, or a beam file's `[lateral]`)",
        )
        .into());
    }
    let k = pbi_param::finite("k_n_s_per_m", request.k_n_s_per_m)?;
    let g = pbi_param::positive("gravity_m_s2", request.gravity_m_s2)?;
    let pace = super::pace("pace_frequency_hz", request.pace_frequency_hz)?;
    let max = pbi_param::positive("max_walkers", request.max_walkers)?;
    if max > 1e7 {
        return Err(ParameterError::new("max_walkers", Num(max), "at most 1e7").into());
    }
    // The walker is read where it is used: by its own curves, or walking in time.
    let walker = || -> Result<(LateralPedestrian, Curve), StudyError> {
        let body = request
            .pedestrian
            .build(pace, g)
            .map_err(|e| e.within("pedestrian"))?;
        let curve = Curve::Walker {
            body,
            lateral_frequency_hz: 0.5 * pace,
            gravity_m_s2: g,
        };
        Ok((body, curve))
    };
    let (curve, described) = match &request.curve {
        CurveChoice::Walker => {
            let (body, curve) = walker()?;
            (
                curve,
                format!(
                    "the walker's own curves ({} kg, L = {} m, b_min = {} m, {} foot placement, pace {} Hz)",
                    Num(body.mass_kg),
                    Num(body.pendulum_length_m),
                    Num(body.margin_m),
                    body.placement.name(),
                    Num(pace)
                ),
            )
        }
        CurveChoice::Arup => (
            Curve::arup(k),
            format!("Arup's constant c_p = −{} N s/m", Num(k)),
        ),
        CurveChoice::Dynsys => (Curve::dynsys(), "DynSys's default curves".into()),
        CurveChoice::Table {
            frequencies_hz,
            damping_n_s_per_m,
            added_mass_kg,
        } => {
            check_table(frequencies_hz, damping_n_s_per_m, added_mass_kg)?;
            (
                Curve::Table {
                    frequencies_hz: frequencies_hz.clone(),
                    damping_n_s_per_m: damping_n_s_per_m.clone(),
                    added_mass_kg: added_mass_kg.clone(),
                },
                format!("a table of {} frequencies", frequencies_hz.len()),
            )
        }
    };
    let smeared = Smeared::new(bridge, request.modes)?;
    let all = smeared.modes();
    let (deck, dampers) = deck_and_damper_modes(all, |m: &ModeFacts| m.modal_mass_kg);
    let modes = deck
        .into_iter()
        .map(|m| ModeStability {
            arup_critical_walkers: arup_critical_number(
                m.frequency_hz,
                m.damping_ratio,
                m.modal_mass_kg,
                m.mean_square_shape,
                k,
            ),
            mode: m,
        })
        .collect();
    let critical = smeared.critical_number(&curve, max)?;
    let time_domain = match &request.time_domain {
        None => None,
        Some(t) => {
            // The eigenvalue route's number with the walker's own curves is the first guess.
            let (body, walker_curve) = walker()?;
            let guess = match (&request.curve, critical) {
                (CurveChoice::Walker, Some((n, _))) => Some(n),
                (CurveChoice::Walker, None) => None,
                _ => smeared.critical_number(&walker_curve, max)?.map(|c| c.0),
            };
            let onset = Onset::new(
                bridge,
                OnsetOptions {
                    body,
                    pace_frequency_hz: pace,
                    clusters: t.clusters,
                    duration_s: t.duration_s,
                    settle_s: t.settle_s,
                    modes: request.modes,
                    gravity_m_s2: g,
                    ..OnsetOptions::default()
                },
            )
            .map_err(|e| e.within("time_domain"))?;
            let guess = guess.filter(|&n| n > 0.0).unwrap_or(max / 1.25);
            let search = onset
                .critical_number(guess, max)
                .map_err(|e| e.within("time_domain"))?;
            Some(TimeDomainReport {
                clusters: t.clusters,
                duration_s: t.duration_s,
                settle_s: t.settle_s,
                critical_walkers: search.critical_walkers,
                converged: search.converged,
                trials: search.trials,
            })
        }
    };
    Ok(Report {
        bridge: bridge.name.clone(),
        k_n_s_per_m: k,
        modes,
        damper_modes: dampers.len(),
        curve: described,
        critical_walkers: critical.map(|c| c.0),
        onset: critical.map(|c| c.1),
        max_walkers: max,
        time_domain,
        notes: if bridge.attachments.is_empty() {
            Vec::new()
        } else {
            vec![
                "with dampers on the deck, each mode's Arup number reads the coupled mode's \
                 damping ratio D_jj/2ω, which is not its damping (the dampers' dashpots couple \
                 the modes): it can be far from, and above, the critical crowd of the complex \
                 eigenvalues, which is the one to read"
                    .into(),
            ]
        },
    })
}

fn check_table(f: &[f64], c: &[f64], m: &[f64]) -> Result<(), ParameterError> {
    if f.is_empty() || c.len() != f.len() || m.len() != f.len() {
        return Err(ParameterError::new(
            "curve.frequencies_hz",
            format!(
                "{} frequencies, {} dampings, {} masses",
                f.len(),
                c.len(),
                m.len()
            ),
            "give as many of each, at least one",
        ));
    }
    for (i, w) in f.windows(2).enumerate() {
        if !(w[1] > w[0]) {
            return Err(ParameterError::new(
                format!("curve.frequencies_hz[{}]", i + 1),
                Num(w[1]),
                format!("must be greater than the one before ({})", Num(w[0])),
            ));
        }
    }
    for (key, values) in [
        ("curve.frequencies_hz", f),
        ("curve.damping_n_s_per_m", c),
        ("curve.added_mass_kg", m),
    ] {
        for (i, v) in values.iter().enumerate() {
            pbi_param::finite(format!("{key}[{i}]"), *v)?;
        }
    }
    Ok(())
}
