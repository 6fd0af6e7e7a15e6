//! `pbi run` on a scenario with `[monte_carlo]`: the realisations of its streams in parallel,
//! per model, and the distribution of what the guides check.

use crate::scenario::Scenario;
use anyhow::{Context, Result, anyhow};
use crowd::{MonteCarlo, Realisation, Statistics};
use pbi_core::{Channel, SolverOptions};
use serde::Serialize;
use serde_json::json;
use std::path::Path;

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

/// Runs the Monte Carlo for each model (realisation i draws the same walkers for every model).
pub fn realise(
    scenario: &Scenario,
    models: &[&str],
    mc: MonteCarlo,
) -> Result<Vec<ModelRealisations>> {
    let options = SolverOptions {
        channels: Some(vec![Channel::ResponseAccel]),
        ..scenario.options.clone()
    };
    let scenario = Scenario {
        options,
        ..scenario.clone()
    };
    let bar = crate::sweep::progress_bar(mc.realisations * models.len(), false);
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
                        .map_err(|e| pbi_core::SolverError::Numerical(e.to_string()))?
                        .simulate(walkers)
                },
                || bar.inc(1),
            )
            .map_err(|e| anyhow!("{}, model {model}: {e}", scenario.source))?;
        let statistics = Statistics::of(&realisations)
            .ok_or_else(|| anyhow!("{model}: a realisation gave a NaN response"))?;
        out.push(ModelRealisations {
            model: model.to_string(),
            statistics,
            realisations,
        });
    }
    bar.finish_and_clear();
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

/// Runs, prints (text or JSON), writes `DIR/monte-carlo.csv` and `DIR/monte-carlo.json` to
/// `out` and the two distributions (SVG and PNG) to `plot`.
pub fn run(
    scenario: &Scenario,
    models: &[&str],
    mc: MonteCarlo,
    json_out: bool,
    out: Option<&Path>,
    plot: Option<&Path>,
) -> Result<()> {
    let results = realise(scenario, models, mc)?;
    if let Some(dir) = plot {
        std::fs::create_dir_all(dir)
            .map_err(|e| anyhow!("cannot create `{}`: {e}", dir.display()))?;
        let lines = |value: fn(&Realisation) -> f64, p95: fn(&Statistics) -> f64| {
            results
                .iter()
                .map(|m| crate::plot::Distribution {
                    label: m.model.to_uppercase(),
                    values: m.realisations.iter().map(value).collect(),
                    p95: p95(&m.statistics),
                })
                .collect::<Vec<_>>()
        };
        let figures = [
            (
                "peak",
                "peak acceleration [m/s²]",
                lines(|r| r.peak_accel_m_s2, |s| s.peak_accel_m_s2.p95),
            ),
            (
                "rms",
                "largest 1 s RMS acceleration [m/s²]",
                lines(|r| r.max_rms_1s_m_s2, |s| s.max_rms_1s_m_s2.p95),
            ),
        ];
        for (name, label, lines) in &figures {
            let title = format!("{}: {} realisations", scenario.name, mc.realisations);
            for ext in ["svg", "png"] {
                let path = dir.join(format!("monte-carlo-{name}.{ext}"));
                crate::plot::distribution(&path, &title, label, lines)?;
            }
        }
    }
    let report = json!({
        "scenario": scenario.name,
        "realisations": mc.realisations,
        "seed": mc.seed,
        "models": results,
    });
    if let Some(dir) = out {
        for (name, text) in [
            ("monte-carlo.csv", to_csv(&results)),
            ("monte-carlo.json", serde_json::to_string_pretty(&report)?),
        ] {
            let path = dir.join(name);
            std::fs::write(&path, text)
                .map_err(|e| anyhow!("cannot write `{}`: {e}", path.display()))?;
        }
    }
    if json_out {
        println!("{}", serde_json::to_string_pretty(&report)?);
        return Ok(());
    }
    println!("{}", scenario.name);
    println!(
        "Monte Carlo: {} realisations, seed {}, {} fixed walkers and {} streams",
        mc.realisations,
        mc.seed,
        scenario.walkers.len(),
        scenario.streams.len()
    );
    for m in &results {
        let s = &m.statistics;
        let (p, r) = (&s.peak_accel_m_s2, &s.max_rms_1s_m_s2);
        println!(
            "{:>4}: walkers {:.1} ± {:.1}; peak {:.4} ± {:.4} m/s², median {:.4}, 95th percentile \
             {:.4}, max {:.4}; max 1 s RMS 95th percentile {:.4} m/s²; 95th-percentile peak: {}",
            m.model,
            s.walkers.mean,
            s.walkers.sd,
            p.mean,
            p.sd,
            p.p50,
            p.p95,
            p.max,
            r.p95,
            s.comfort_class_p95.label()
        );
    }
    Ok(())
}
