//! The walking force as a Fourier series of the pace frequency.

use pbi_types::{KeyPath, ModelError, ParameterError};
use serde::{Deserialize, Serialize};
use std::f64::consts::FRAC_PI_2;

/// One harmonic of the walking force: `αₕ W sin(2π h F_p t − φₕ)`.
#[derive(schemars::JsonSchema, Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Harmonic {
    /// Multiple h of the pace frequency (1 for the first harmonic).
    pub order: u32,
    /// Dynamic load factor αₕ [-].
    pub amplitude: f64,
    /// Phase lag φₕ \[rad\].
    pub phase_rad: f64,
}

/// A set of harmonics.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct HarmonicSet(pub Vec<Harmonic>);

/// The highest harmonic order a set may hold.
pub const MAX_ORDER: u32 = 100;

impl HarmonicSet {
    /// The paper's choice: the first harmonic only, α = 0.4, φ = 0.
    pub fn paper() -> HarmonicSet {
        HarmonicSet(vec![Harmonic {
            order: 1,
            amplitude: 0.4,
            phase_rad: 0.0,
        }])
    }

    /// The usual design values: α = 0.4, 0.1, 0.1 with phases 0, π/2, π/2.
    pub fn design() -> HarmonicSet {
        HarmonicSet(vec![
            Harmonic {
                order: 1,
                amplitude: 0.4,
                phase_rad: 0.0,
            },
            Harmonic {
                order: 2,
                amplitude: 0.1,
                phase_rad: FRAC_PI_2,
            },
            Harmonic {
                order: 3,
                amplitude: 0.1,
                phase_rad: FRAC_PI_2,
            },
        ])
    }

    /// A named preset: `paper` or `design`.
    pub fn preset(name: &str) -> Result<HarmonicSet, ModelError> {
        match name {
            "paper" => Ok(Self::paper()),
            "design" => Ok(Self::design()),
            other => Err(ParameterError::new(
                "harmonics",
                other,
                "the harmonic presets are `paper` (0.4) and `design` (0.4, 0.1, 0.1)",
            )
            .into()),
        }
    }

    /// Checks orders in 1..=[`MAX_ORDER`] and finite amplitudes and phases; a key names the
    /// harmonic by its index alone (`[2].order`): the caller puts the set's key in front.
    pub fn validate(&self) -> Result<(), ModelError> {
        for (i, h) in self.0.iter().enumerate() {
            let key = |k: &str| KeyPath::root().index(i).key(k);
            if !(1..=MAX_ORDER).contains(&h.order) {
                return Err(ParameterError::new(
                    key("order"),
                    h.order,
                    format!(
                        "a harmonic's order lies in 1..={MAX_ORDER} (the guides give walking \
                         forces to the 5th harmonic)"
                    ),
                )
                .into());
            }
            pbi_param::finite(key("amplitude"), h.amplitude)?;
            pbi_param::finite(key("phase_rad"), h.phase_rad)?;
        }
        Ok(())
    }

    /// `Σₕ αₕ sin(2π h F_p t − φₕ)` [-] at time `t` \[s\] since entry.
    pub fn value(&self, pace_frequency_hz: f64, t: f64) -> f64 {
        self.0
            .iter()
            .map(|h| {
                h.amplitude
                    * (2.0 * std::f64::consts::PI * h.order as f64 * pace_frequency_hz * t
                        - h.phase_rad)
                        .sin()
            })
            .sum()
    }
}
