//! `modes`: a bridge's frequencies, damping ratios and modal masses, as a study: a
//! [`Request`] (how many modes, people standing on the deck, an update to measured
//! frequencies, a walker frozen on the deck) run on a bridge into a typed [`Report`]
//! ([`run`]). The command line prints or writes the report as JSON; Python's
//! `Bridge.modes()` and `Bridge.coupled_modes()` read the same report.

use crate::StudyError;
use biodyn::{Gait, HeelStrikeRule, Pedestrian};
use fe_beam::{
    Attachment, Bridge, DampedMode, Normalisation, Origin, UpdateParameter, UpdateReport,
};
use pbi_core::frozen::{FrozenModes, frozen_modes};
use pbi_core::{Placement, Solver, SolverOptions, Walker};
use pbi_param::ParameterError;
use serde::{Deserialize, Serialize};

/// The modes reported when a request does not say.
pub const DEFAULT_MODES: usize = 5;

/// The walk whose footfalls are the positions a frozen walker stands at by default.
pub const FROZEN_GAIT: Gait = Gait {
    pace_frequency_hz: 1.9,
    step_length_m: 0.7,
};

/// What to report of a bridge.
#[derive(schemars::JsonSchema, Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Request {
    /// Modes to report (default 5, or all the bridge has when fewer).
    pub modes: Option<usize>,
    /// People standing still, spread evenly over the deck (the IStructE (2008) passive crowd:
    /// 5.0 Hz, 40 %, 700 N each).
    pub occupants: Option<usize>,
    /// Fit the flexural rigidity and support springs of an fe-beam bridge to its measured
    /// frequencies.
    #[serde(default)]
    pub update: bool,
    /// A walker standing still at each position: the coupled (frozen-time) modes.
    pub standing: Option<Standing>,
}

/// A walker frozen on the deck.
#[derive(schemars::JsonSchema, Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Standing {
    /// Its name in the report (a Table 1 preset's, or the caller's).
    pub name: String,
    /// Its body.
    pub pedestrian: Pedestrian,
    /// Where it stands \[m\] (default: the footfalls of a crossing in 0.7 m steps).
    pub positions_m: Option<Vec<f64>>,
}

impl Standing {
    /// A Table 1 preset (`SA`, `SB`, `SC`) at the default positions.
    pub fn preset(name: &str) -> Result<Standing, StudyError> {
        Ok(Standing {
            name: name.to_uppercase(),
            pedestrian: Pedestrian::preset(name)?,
            positions_m: None,
        })
    }
}

/// What `modes` reports (`pbi modes --json`).
#[derive(Debug, Clone, Serialize)]
pub struct Report {
    /// The bridge's name.
    pub bridge: String,
    /// Its condensed degrees of freedom.
    pub dofs: usize,
    /// Where its model came from.
    pub origin: OriginReport,
    /// Positions of the walking line's nodes or stations \[m\].
    pub node_positions_m: Vec<f64>,
    /// Natural frequencies \[Hz\].
    pub frequencies_hz: Vec<f64>,
    /// Damping ratios [-].
    pub damping_ratios: Vec<f64>,
    /// Modal masses for a unit displacement at midspan \[kg\] (`None` at a node of the mode
    /// there).
    pub modal_masses_kg: Vec<Option<f64>>,
    /// Modal masses for a unit largest displacement along the line \[kg\].
    pub modal_masses_unit_max_kg: Vec<Option<f64>>,
    /// How `modal_masses_kg` is normalised.
    pub modal_mass_normalisation: String,
    /// The model updating, when asked for.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub update: Option<UpdateReport>,
    /// The coupled modes with a walker standing, when asked for.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub coupled: Option<Coupled>,
    /// The dampers and occupants on the deck, when there are any.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub attachments: Option<Vec<Attachment>>,
    /// The damped (complex) modes, when there are dampers or occupants.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub damped_modes: Option<Vec<DampedMode>>,
}

/// Coupled modes with a walker standing at each position.
#[derive(Debug, Clone, Serialize)]
pub struct Coupled {
    /// The walker's name.
    pub pedestrian: String,
    /// At each position, its oscillatory modes, lowest first.
    pub positions: Vec<FrozenModes>,
}

/// Where a bridge model came from.
#[derive(Debug, Clone, Serialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum OriginReport {
    /// An fe-beam beam.
    Beam {
        /// Its spans \[m\].
        spans_m: Vec<f64>,
        /// The factor on EI that tunes its first frequency (1 untuned).
        flexural_rigidity_factor: f64,
    },
    /// A modal bridge file.
    Modal {
        /// Modes in the file.
        modes_in_file: usize,
        /// Stations along the walking line.
        stations: usize,
    },
    /// A matrix bridge.
    Matrices {
        /// Degrees of freedom in the files.
        dofs_in_files: usize,
        /// The frequencies before condensation \[Hz\].
        uncondensed_frequencies_hz: Vec<f64>,
    },
}

/// The request's bridge: `bridge` with the request's occupants on it.
pub fn bridge_of<'a>(
    bridge: &'a Bridge,
    request: &Request,
) -> Result<std::borrow::Cow<'a, Bridge>, StudyError> {
    let Some(count) = request.occupants else {
        return Ok(std::borrow::Cow::Borrowed(bridge));
    };
    let length = bridge.line.deck_length_m();
    let crowd = crate::attachments::OccupantsRaw::evenly(count, length);
    let attached = crate::attachments::attachments(&[], std::slice::from_ref(&crowd), length)
        .map_err(|e| ParameterError::new("occupants", count, e.allowed))?;
    Ok(std::borrow::Cow::Owned(bridge.with_attachments(&attached)?))
}

/// The request's report of `bridge`, its occupants added first ([`bridge_of`], then
/// [`report`]).
pub fn run(bridge: &Bridge, request: &Request) -> Result<Report, StudyError> {
    report(bridge_of(bridge, request)?.as_ref(), request)
}

/// The request's report of `bridge` as it is (with the request's occupants already on it:
/// [`bridge_of`]).
pub fn report(bridge: &Bridge, request: &Request) -> Result<Report, StudyError> {
    if request.update && !bridge.attachments.is_empty() {
        return Err(ParameterError::new(
            "update",
            "true",
            "fits the bare bridge to measured frequencies: leave out the dampers and occupants \
             (`occupants`, or a scenario's `[[dampers]]` and `[[occupants]]`)",
        )
        .into());
    }
    let count = match request.modes {
        Some(n) if n == 0 || n > bridge.modes.len() => {
            return Err(ParameterError::new(
                "modes",
                n,
                format!(
                    "must lie in 1..={kept}: the bridge keeps {kept} modes",
                    kept = bridge.modes.len()
                ),
            )
            .into());
        }
        Some(n) => n,
        None => bridge.modes.len().min(DEFAULT_MODES),
    };
    let mid = bridge.midspan_m();
    let mass = |normalisation| -> Result<Vec<Option<f64>>, StudyError> {
        (0..count)
            .map(|j| Ok(bridge.modes.modal_mass_kg(&bridge.line, j, normalisation)?))
            .collect()
    };
    let update = match (request.update, bridge.beam_spec()) {
        (false, _) => None,
        (true, None) => {
            return Err(ParameterError::new(
                "update",
                "true",
                "fits the parameters of an fe-beam bridge file; this bridge's file gives its \
                 modes or matrices directly: update them in the program they come from",
            )
            .into());
        }
        (true, Some(spec)) => {
            let parameters = [
                UpdateParameter::FlexuralRigidityFactor,
                UpdateParameter::SupportVerticalStiffness,
            ];
            Some(fe_beam::update(spec, &parameters)?)
        }
    };
    let coupled = request
        .standing
        .as_ref()
        .map(|s| coupled(bridge, s))
        .transpose()?;
    let damped = (!bridge.attachments.is_empty()).then(|| bridge.damped_modes());
    Ok(Report {
        bridge: bridge.name.clone(),
        dofs: bridge.dofs(),
        origin: origin_report(bridge),
        node_positions_m: line_positions_m(bridge),
        frequencies_hz: bridge.modes.frequencies_hz()[..count].to_vec(),
        damping_ratios: (0..count).map(|j| bridge.damping_ratio(j)).collect(),
        modal_masses_kg: mass(Normalisation::UnitAt(mid))?,
        modal_masses_unit_max_kg: mass(Normalisation::UnitMaximum)?,
        modal_mass_normalisation: format!(
            "unit displacement at x = {mid} m (null: a node of the mode there)"
        ),
        update,
        coupled,
        attachments: (!bridge.attachments.is_empty()).then(|| bridge.attachments.clone()),
        damped_modes: damped.map(|d| d[..count.min(d.len())].to_vec()),
    })
}

/// The frozen-time coupled modes with `standing` at its positions (checked to lie on the
/// deck; by default the footfalls of a crossing at [`FROZEN_GAIT`]).
fn coupled(bridge: &Bridge, standing: &Standing) -> Result<Coupled, StudyError> {
    let walker = Walker::crossing(
        bridge,
        standing.pedestrian,
        FROZEN_GAIT,
        &Placement::Nodes,
        0.0,
        HeelStrikeRule::Set,
    )?;
    let xs = match &standing.positions_m {
        Some(xs) => xs.clone(),
        None => walker.footfalls.iter().map(|f| f.position_m).collect(),
    };
    let length = bridge.line.deck_length_m();
    if let Some(i) = xs.iter().position(|x| !(0.0..=length).contains(x)) {
        return Err(ParameterError::new(
            format!("standing.positions_m[{i}]"),
            pbi_param::Num(xs[i]),
            format!("must lie on the deck, [0, {length}] m"),
        )
        .into());
    }
    let solver = Solver::new(bridge, SolverOptions::default())?;
    Ok(Coupled {
        pedestrian: standing.name.clone(),
        positions: frozen_modes(&solver, &walker, &xs)?,
    })
}

/// The beam's nodes or the stations \[m\].
pub fn line_positions_m(bridge: &Bridge) -> Vec<f64> {
    match &bridge.line {
        fe_beam::WalkingLine::Stations(s) => s.positions_m().to_vec(),
        fe_beam::WalkingLine::Beam(b) => b.beam.node_positions_m.clone(),
    }
}

fn origin_report(bridge: &Bridge) -> OriginReport {
    match &bridge.origin {
        Origin::Beam {
            spec,
            flexural_rigidity_factor,
        } => OriginReport::Beam {
            spans_m: spec.beam.spans_m.clone(),
            flexural_rigidity_factor: *flexural_rigidity_factor,
        },
        Origin::Modal { modes_in_file } => OriginReport::Modal {
            modes_in_file: *modes_in_file,
            stations: line_positions_m(bridge).len(),
        },
        Origin::Matrices {
            dofs_in_files,
            full_frequencies_hz,
        } => OriginReport::Matrices {
            dofs_in_files: *dofs_in_files,
            uncondensed_frequencies_hz: full_frequencies_hz.clone(),
        },
    }
}
