//! The lateral studies: the walker's equivalent damping and added mass on a moving deck
//! ([`coefficients`]), the lateral modes' critical crowds ([`stability`]), and the lateral
//! walker as a scenario reads it ([`Body`]); a lateral crossing in time is the model
//! [`Model::Lateral`](crate::Model::Lateral) of a scenario with lateral modes (`[lateral]`).

pub mod coefficients;
pub mod stability;

use biodyn::lateral::{FootPlacement, LateralPedestrian};
use pbi_param::{Num, ParameterError};
use serde::{Deserialize, Serialize};

/// A lateral walker as a file or a request writes it: a preset (default `macdonald2009`), its
/// values overridden by any given; the margin of stability directly or through the step width
/// of the steady gait at the walkers' pace.
#[derive(schemars::JsonSchema, Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Body {
    /// `macdonald2009` (Macdonald 2009 Table 1: 70 kg, 1.2 m, 15.7 mm; default) or `hof2007`
    /// (the averages of Hof et al. 2007: 76.9 kg, 1.17 m, 15.7 mm).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub preset: Option<String>,
    /// Body mass m \[kg\].
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mass_kg: Option<f64>,
    /// Inverted-pendulum length L, foot to centre of mass \[m\] (1.34 × the leg length).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub pendulum_length_m: Option<f64>,
    /// Margin of stability b_min \[m\]: how far beyond the extrapolated centre of mass each
    /// foot is placed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub margin_m: Option<f64>,
    /// Or the step width d of the steady gait on a rigid floor \[m\], which sets b_min at the
    /// walkers' pace: `b_min = (d/2)(1 − tanh(Ω_p/(2 F_p)))`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub step_width_m: Option<f64>,
    /// Which velocity of the centre of mass the foot placement reads: `relative` to the deck
    /// (default, Macdonald §4a) or `absolute` (§5c).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub placement: Option<FootPlacement>,
}

/// A lateral walker's pace \[Hz\] under `key`: 0.5 to 5 Hz (the lateral gait is half).
pub fn pace(key: &str, pace_frequency_hz: f64) -> Result<f64, ParameterError> {
    if !(0.5..=biodyn::MAX_PACE_FREQUENCY_HZ).contains(&pace_frequency_hz) {
        return Err(ParameterError::new(
            key,
            Num(pace_frequency_hz),
            format!(
                "a pace must lie in [0.5, {}] Hz (walking 1.6–2.4; the lateral gait is half)",
                biodyn::MAX_PACE_FREQUENCY_HZ
            ),
        ));
    }
    Ok(pace_frequency_hz)
}

impl Body {
    /// The body as a request writes it, every value given (no preset).
    pub fn of(walker: &LateralPedestrian) -> Body {
        Body {
            preset: None,
            mass_kg: Some(walker.mass_kg),
            pendulum_length_m: Some(walker.pendulum_length_m),
            margin_m: Some(walker.margin_m),
            step_width_m: None,
            placement: Some(walker.placement),
        }
    }

    /// The walker, checked, for walkers at `pace_frequency_hz` (read only with
    /// `step_width_m`); errors keyed by the fields.
    pub fn build(
        &self,
        pace_frequency_hz: f64,
        gravity_m_s2: f64,
    ) -> Result<LateralPedestrian, ParameterError> {
        let lift = |e: biodyn::PedestrianError| match e {
            biodyn::PedestrianError::Parameter(p) => p,
            other => ParameterError::new("preset", "as given", other.to_string()),
        };
        let mut body = match self.preset.as_deref() {
            None => LateralPedestrian::MACDONALD_2009,
            Some(name) => LateralPedestrian::preset(name).map_err(|_| {
                ParameterError::new(
                    "preset",
                    format!("\"{name}\""),
                    format!(
                        "the lateral walkers are {}",
                        LateralPedestrian::PRESETS.join(", ")
                    ),
                )
            })?,
        };
        if let Some(m) = self.mass_kg {
            body.mass_kg = m;
        }
        if let Some(l) = self.pendulum_length_m {
            body.pendulum_length_m = l;
        }
        if let Some(p) = self.placement {
            body.placement = p;
        }
        match (self.margin_m, self.step_width_m) {
            (Some(_), Some(_)) => {
                return Err(ParameterError::new(
                    "step_width_m",
                    Num(self.step_width_m.unwrap_or(f64::NAN)),
                    "give the margin of stability (`margin_m`) or the step width, not both",
                ));
            }
            (Some(b), None) => body.margin_m = b,
            (None, Some(d)) => {
                // The length first: the step width's margin depends on it.
                body.validate().map_err(lift)?;
                body = body
                    .with_step_width(d, 0.5 * pace_frequency_hz, gravity_m_s2)
                    .map_err(lift)?;
            }
            (None, None) => {}
        }
        body.validate().map_err(lift)?;
        Ok(body)
    }
}
