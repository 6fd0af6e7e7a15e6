//! `pbi run` on a scenario with `[monte_carlo]`: the realisations of its streams in parallel,
//! per model, and the distribution of what the guides check.

use crate::scenario::{Model, Scenario};
use anyhow::{Context, Result, anyhow};
use crowd::{MonteCarlo, Realisation, Statistics};
use pbi_core::Channel;
use serde::Serialize;

/// One model's realisations and their statistics.
#[derive(Debug, Clone, Serialize)]
pub struct ModelRealisations {
    /// Model name.
    pub model: String,
    /// The distribution.
    pub statistics: Statistics,
    /// Every realisation, in order.
    pub realisations: Vec<Realisation>,
}

/// Runs the Monte Carlo for each model (realisation i draws the same walkers for every model),
/// calling `progress` after each realisation.
pub fn realise(
    scenario: &Scenario,
    models: &[Model],
    mc: MonteCarlo,
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<ModelRealisations>> {
    let mut options = scenario.options.clone();
    options.output.channels = Some(vec![Channel::ResponseAccel]);
    let scenario = Scenario {
        options,
        ..scenario.clone()
    };
    let mut out = Vec::new();
    for &model in models {
        // Built once here for its errors: inside the realisations the same construction
        // cannot fail.
        scenario
            .model(model)
            .with_context(|| format!("{}, model {model}", scenario.source))?;
        let realisations = mc
            .run(
                &scenario.bridge,
                &scenario.walkers,
                &scenario.streams,
                |walkers| {
                    scenario
                        .model(model)
                        .map_err(|e| pbi_core::ModelError::Numerical(e.to_string()))?
                        .simulate(walkers)
                },
                progress,
            )
            .map_err(|e| {
                let e = scenario.file_key(model, e);
                anyhow!("{}, model {model}: {e}", scenario.source)
            })?;
        let statistics = Statistics::of(&realisations)
            .ok_or_else(|| anyhow!("{model}: a realisation gave a NaN response"))?;
        out.push(ModelRealisations {
            model: model.to_string(),
            statistics,
            realisations,
        });
    }
    Ok(out)
}

/// The realisations as CSV (no timings: the same seed writes the same bytes).
pub fn to_csv(results: &[ModelRealisations]) -> String {
    let mut s = String::from("model,realisation,walkers,peak_accel_m_s2,max_rms_1s_m_s2\n");
    for m in results {
        for r in &m.realisations {
            s.push_str(&format!(
                "{},{},{},{:e},{:e}\n",
                m.model, r.index, r.walkers, r.peak_accel_m_s2, r.max_rms_1s_m_s2
            ));
        }
    }
    s
}
