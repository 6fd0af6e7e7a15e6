//! `pbi`: pedestrian-bridge interaction from the command line.

use anyhow::{Result, anyhow, bail};
use clap::{Parser, Subcommand};
use fe_beam::{BridgeSpec, Normalisation, UpdateParameter};
use pbi_cli::output::write_csv;
use pbi_cli::scenario::{load_bridge, load_scenario};
use pbi_cli::summary::RunSummary;
use pbi_core::frozen::frozen_modes;
use pbi_core::{Placement, Solver, SolverOptions, Walker};
use serde_json::json;
use std::path::PathBuf;

#[derive(Parser)]
#[command(
    name = "pbi",
    version,
    about = "Footbridge vibration under walking people, with pedestrian-bridge interaction"
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// Frequencies, damping ratios and modal masses of the condensed bridge model.
    Modes {
        /// Bridge file (TOML); the paper's beam when omitted.
        bridge: Option<PathBuf>,
        /// Number of modes to report.
        #[arg(long, default_value_t = 5)]
        modes: usize,
        /// Fit the flexural rigidity and support springs to the measured frequencies.
        #[arg(long)]
        update: bool,
        /// Also report the coupled frequencies with this walker (SA, SB, SC) standing at each
        /// footfall position.
        #[arg(long)]
        pedestrian: Option<String>,
        /// Print JSON.
        #[arg(long)]
        json: bool,
    },
    /// Simulate a crossing; with no scenario, the paper's beam, subject SA, F_p = 1.9 Hz.
    Run {
        /// Scenario file (TOML).
        scenario: Option<PathBuf>,
        /// Models to run, comma separated: pbi, mf, mo, or all.
        #[arg(long, default_value = "pbi")]
        model: String,
        /// Print JSON.
        #[arg(long)]
        json: bool,
        /// Write `DIR/<model>.csv`.
        #[arg(long)]
        out: Option<PathBuf>,
    },
}

fn main() {
    if let Err(e) = run(Cli::parse()) {
        eprintln!("error: {e:#}");
        std::process::exit(1);
    }
}

fn run(cli: Cli) -> Result<()> {
    match cli.command {
        Command::Modes {
            bridge,
            modes,
            update,
            pedestrian,
            json,
        } => cmd_modes(bridge, modes, update, pedestrian, json),
        Command::Run {
            scenario,
            model,
            json,
            out,
        } => cmd_run(scenario, &model, json, out),
    }
}

fn cmd_modes(
    path: Option<PathBuf>,
    count: usize,
    update: bool,
    pedestrian: Option<String>,
    json: bool,
) -> Result<()> {
    let (spec, bridge) = match &path {
        Some(p) => load_bridge(p)?,
        None => {
            let spec = BridgeSpec::paper_beam();
            let bridge = spec.build()?;
            (spec, bridge)
        }
    };
    if count == 0 {
        bail!("`--modes` = 0: ask for at least one mode");
    }
    let count = count.min(bridge.dofs());
    let mid = bridge.midspan_m();
    let freqs = bridge.modes.frequencies_hz();
    let ratios = bridge.damping_ratios();
    let mut masses = Vec::new();
    let mut masses_max = Vec::new();
    for j in 0..count {
        masses.push(
            bridge
                .modes
                .modal_mass_kg(&bridge.beam, j, Normalisation::UnitAt(mid))?,
        );
        masses_max.push(
            bridge
                .modes
                .modal_mass_kg(&bridge.beam, j, Normalisation::UnitMaximum)?,
        );
    }
    let report = if update {
        let parameters = [
            UpdateParameter::FlexuralRigidityFactor,
            UpdateParameter::SupportVerticalStiffness,
        ];
        Some(fe_beam::update(&spec, &parameters).map_err(|e| {
            anyhow!(
                "updating {}: {e}",
                path.as_ref()
                    .map_or("the paper beam".into(), |p| format!("`{}`", p.display()))
            )
        })?)
    } else {
        None
    };
    let coupled = match &pedestrian {
        Some(name) => {
            let ped = biodyn::Pedestrian::preset(name)?;
            let gait = biodyn::Gait {
                pace_frequency_hz: 1.9,
                step_length_m: 0.7,
            };
            let walker = Walker::crossing(
                &bridge,
                ped,
                gait,
                &Placement::Nodes,
                0.0,
                biodyn::HeelStrikeRule::Set,
            )?;
            let solver = Solver::new(&bridge, SolverOptions::default())?;
            let xs: Vec<f64> = walker.footfalls.iter().map(|f| f.position_m).collect();
            Some(frozen_modes(&solver, &walker, &xs)?)
        }
        None => None,
    };
    if json {
        let mut out = json!({
            "bridge": spec.name,
            "dofs": bridge.dofs(),
            "node_positions_m": bridge.beam.beam.node_positions_m,
            "flexural_rigidity_factor": bridge.flexural_rigidity_factor,
            "frequencies_hz": &freqs[..count],
            "damping_ratios": &ratios[..count],
            "modal_masses_kg": masses,
            "modal_masses_unit_max_kg": masses_max,
            "modal_mass_normalisation": format!("unit displacement at x = {mid} m (null: a node of the mode there)"),
        });
        if let Some(r) = &report {
            out["update"] = serde_json::to_value(r)?;
        }
        if let Some(c) = &coupled {
            out["coupled"] = json!({ "pedestrian": pedestrian, "positions": c });
        }
        println!("{}", serde_json::to_string_pretty(&out)?);
        return Ok(());
    }
    println!("{}", spec.name);
    println!(
        "{} condensed DOFs, {} nodes; EI factor from tuning {:.6}",
        bridge.dofs(),
        bridge.beam.beam.node_positions_m.len(),
        bridge.flexural_rigidity_factor
    );
    println!(
        "{:>4} {:>12} {:>10} {:>22} {:>18}",
        "mode", "f [Hz]", "ζ [%]", "modal mass [kg] (mid)", "(unit max) [kg]"
    );
    for j in 0..count {
        let m = masses[j].map_or("—".to_string(), |m| format!("{m:.1}"));
        println!(
            "{:>4} {:>12.4} {:>10.3} {:>22} {:>18.1}",
            j + 1,
            freqs[j],
            100.0 * ratios[j],
            m,
            masses_max[j].unwrap_or(f64::NAN)
        );
    }
    if let Some(r) = report {
        println!(
            "\nupdating to the measured frequencies ({}):",
            r.termination
        );
        for p in &r.parameters {
            println!(
                "  {:<40} {:>14.6e} → {:>14.6e}",
                p.name, p.initial, p.fitted
            );
        }
        for (i, ((m, f), e)) in r
            .measured_frequencies_hz
            .iter()
            .zip(&r.model_frequencies_hz)
            .zip(&r.relative_residuals)
            .enumerate()
        {
            println!(
                "  mode {}: measured {m:.3} Hz, model {f:.3} Hz, residual {:+.3} %",
                i + 1,
                100.0 * e
            );
        }
    }
    if let Some(c) = coupled {
        println!(
            "\ncoupled modes with {} standing (lowest two):",
            pedestrian.unwrap_or_default()
        );
        println!(
            "{:>10} {:>14} {:>8} {:>14} {:>8}",
            "x [m]", "f₁ [Hz]", "ζ₁ [%]", "f₂ [Hz]", "ζ₂ [%]"
        );
        for p in c {
            let m = &p.modes;
            println!(
                "{:>10.3} {:>14.4} {:>8.3} {:>14.4} {:>8.3}",
                p.position_m,
                m[0].frequency_hz,
                100.0 * m[0].damping_ratio,
                m[1].frequency_hz,
                100.0 * m[1].damping_ratio
            );
        }
    }
    Ok(())
}

fn cmd_run(path: Option<PathBuf>, models: &str, json: bool, out: Option<PathBuf>) -> Result<()> {
    let models = pbi_cli::scenario::parse_models(models)?;
    let scenario = load_scenario(path.as_deref())?;
    if let Some(dir) = &out {
        std::fs::create_dir_all(dir)
            .map_err(|e| anyhow!("cannot create `{}`: {e}", dir.display()))?;
    }
    let mut summaries = Vec::new();
    for model in models {
        let response = scenario.model(model)?.simulate(&scenario.walkers)?;
        if let Some(dir) = &out {
            write_csv(&dir.join(format!("{model}.csv")), &response)?;
        }
        summaries.push(RunSummary::of(model, &response));
    }
    let gait = scenario.gait;
    if json {
        let out = json!({
            "scenario": scenario.name,
            "pace_frequency_hz": gait.pace_frequency_hz,
            "frequency_ratio": gait.pace_frequency_hz / scenario.bridge.modes.frequencies_hz()[0],
            "step_length_m": gait.step_length_m,
            "walking_speed_m_per_s": gait.walking_speed_m_per_s(),
            "models": summaries,
        });
        println!("{}", serde_json::to_string_pretty(&out)?);
        return Ok(());
    }
    println!("{}", scenario.name);
    println!(
        "F_p = {:.3} Hz (F_p/F_1 = {:.3}), step {:.3} m, speed {:.3} m/s",
        gait.pace_frequency_hz,
        gait.pace_frequency_hz / scenario.bridge.modes.frequencies_hz()[0],
        gait.step_length_m,
        gait.walking_speed_m_per_s()
    );
    for s in summaries {
        println!(
            "{:>4}: peak {:.4} m/s² at {:.2} s, RMS {:.4} (crossing {:.4}), max 1 s RMS {:.4} m/s²; {}; EN 1990 A2 (0.7 m/s²): {}",
            s.model,
            s.peak_accel_m_s2,
            s.t_peak_s,
            s.rms_accel_m_s2,
            s.rms_crossing_accel_m_s2,
            s.max_rms_1s_m_s2,
            s.comfort_class.label(),
            if s.en1990_vertical_ok {
                "met"
            } else {
                "exceeded"
            }
        );
        println!(
            "      on the bridge {:.3}–{:.3} s, {} samples over {:.3} s",
            s.t_entry_s, s.t_exit_s, s.samples, s.duration_s
        );
    }
    Ok(())
}
