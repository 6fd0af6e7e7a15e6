//! Walkers and their footfalls: where and when each heel strikes the deck.

use crate::error::{SolverError, invalid, positive};
use biodyn::{Gait, HeelStrikeRule, Pedestrian};
use fe_beam::Bridge;
use serde::{Deserialize, Serialize};

/// One heel strike: from `time_s` the contact is at `position_m` until the next footfall.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Footfall {
    /// Time of the heel strike [s].
    pub time_s: f64,
    /// Contact position [m] from x = 0.
    pub position_m: f64,
}

/// Where the footfalls of a crossing land.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize, Default)]
#[serde(rename_all = "snake_case", tag = "kind", deny_unknown_fields)]
pub enum Placement {
    /// On the mesh nodes inside the deck that are not supports, in order of x (the paper's
    /// procedure: footfall k on interior node k). Default.
    #[default]
    Nodes,
    /// Every step length from the left end: x_k = k · step, k = 1, 2, … while x_k < deck length,
    /// through the interpolation row of the beam.
    StepLength,
    /// At these positions [m], in order.
    Positions {
        /// Contact positions [m].
        positions_m: Vec<f64>,
    },
}

/// A walker crossing the bridge.
#[derive(Debug, Clone, PartialEq)]
pub struct Walker {
    /// Biodynamic parameters.
    pub pedestrian: Pedestrian,
    /// Heel strikes, in time order; the first one is when the walker enters.
    pub footfalls: Vec<Footfall>,
    /// When the walker leaves the deck [s].
    pub exit_time_s: f64,
    /// What a heel strike does to ẇ.
    pub rule: HeelStrikeRule,
    /// Pace frequency F_p [Hz] (for the moving-force and moving-oscillator models).
    pub pace_frequency_hz: f64,
    /// Walking speed c [m/s] (for the moving-force and moving-oscillator models): the mean
    /// footfall spacing × F_p (the node spacing × F_p for footfalls on nodes).
    pub walking_speed_m_per_s: f64,
}

impl Walker {
    /// A crossing: heel strike k (k = 0, 1, …) at `start_time_s + k/F_p` on the k-th placement
    /// position; the walker leaves one step after the last footfall.
    pub fn crossing(
        bridge: &Bridge,
        pedestrian: Pedestrian,
        gait: Gait,
        placement: &Placement,
        start_time_s: f64,
        rule: HeelStrikeRule,
    ) -> Result<Walker, SolverError> {
        pedestrian.validate()?;
        gait.validate()?;
        if !(start_time_s.is_finite() && start_time_s >= 0.0) {
            return Err(invalid(
                "start_time_s",
                start_time_s,
                "must be a finite number ≥ 0",
            ));
        }
        let length = bridge.beam.deck_length_m();
        let positions: Vec<f64> = match placement {
            Placement::Nodes => {
                let supports: Vec<usize> =
                    bridge.beam.beam.supports.iter().map(|(n, _)| *n).collect();
                let x = &bridge.beam.beam.node_positions_m;
                (1..x.len() - 1)
                    .filter(|i| !supports.contains(i))
                    .map(|i| x[i])
                    .collect()
            }
            Placement::StepLength => {
                let step = gait.step_length_m;
                (1..)
                    .map(|k| k as f64 * step)
                    .take_while(|&x| x < length * (1.0 - 1e-12))
                    .collect()
            }
            Placement::Positions { positions_m } => {
                for (i, &x) in positions_m.iter().enumerate() {
                    if !(x.is_finite() && (0.0..=length).contains(&x)) {
                        return Err(invalid(
                            &format!("positions_m[{i}]"),
                            x,
                            format!("must lie on the deck, [0, {length}] m"),
                        ));
                    }
                }
                positions_m.clone()
            }
        };
        if positions.is_empty() {
            return Err(invalid(
                "placement",
                format!("{placement:?}"),
                "gives no footfall on the deck",
            ));
        }
        let step = gait.step_time_s();
        let spacing = if positions.len() > 1 {
            (positions[positions.len() - 1] - positions[0]) / (positions.len() - 1) as f64
        } else {
            gait.step_length_m
        };
        let footfalls = positions
            .iter()
            .enumerate()
            .map(|(k, &x)| Footfall {
                time_s: start_time_s + k as f64 * step,
                position_m: x,
            })
            .collect::<Vec<_>>();
        Ok(Walker {
            pedestrian,
            exit_time_s: start_time_s + positions.len() as f64 * step,
            footfalls,
            rule,
            pace_frequency_hz: gait.pace_frequency_hz,
            walking_speed_m_per_s: spacing.abs() * gait.pace_frequency_hz,
        })
    }

    /// Entry time: the first heel strike [s].
    pub fn entry_time_s(&self) -> f64 {
        self.footfalls[0].time_s
    }

    /// Checks the parameters and that footfalls are increasing in time and end before exit.
    pub fn validate(&self, index: usize) -> Result<(), SolverError> {
        self.pedestrian.validate()?;
        let key = |k: &str| format!("walkers[{index}].{k}");
        if self.footfalls.is_empty() {
            return Err(invalid(
                &key("footfalls"),
                "[]",
                "a walker needs at least one footfall",
            ));
        }
        positive(&key("exit_time_s"), self.exit_time_s)?;
        for (i, w) in self.footfalls.windows(2).enumerate() {
            if !(w[1].time_s > w[0].time_s) {
                return Err(invalid(
                    &key(&format!("footfalls[{}].time_s", i + 1)),
                    w[1].time_s,
                    format!(
                        "footfalls must be later than the previous one ({})",
                        w[0].time_s
                    ),
                ));
            }
        }
        let last = self.footfalls.last().expect("not empty").time_s;
        if !(self.exit_time_s > last) || !(self.footfalls[0].time_s >= 0.0) {
            return Err(invalid(
                &key("exit_time_s"),
                self.exit_time_s,
                format!("must be later than the last footfall ({last} s), footfalls from t ≥ 0"),
            ));
        }
        Ok(())
    }
}
