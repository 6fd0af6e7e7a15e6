//! `pbi`: pedestrian-bridge interaction from the command line.

use anyhow::{Context, Result, anyhow, bail};
use clap::{Parser, Subcommand};
use fe_beam::{Bridge, BridgeSpec, Normalisation, Origin, UpdateParameter};
use pbi_cli::output::write_csv;
use pbi_cli::plot::Series;
use pbi_cli::scenario::{load_bridge, load_scenario};
use pbi_cli::summary::RunSummary;
use pbi_core::frozen::frozen_modes;
use pbi_core::{Placement, Solver, SolverOptions, Walker};
use serde_json::json;
use std::path::{Path, PathBuf};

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
    /// Write a bridge in the forms other programs exchange: `DIR/modal.toml` with
    /// `DIR/shapes.csv` (any bridge), and for an fe-beam bridge also `DIR/matrices.toml` with
    /// the full model's `M.mtx`, `K.mtx` and `line.csv` (docs/external-bridges.md).
    Export {
        /// Bridge file (TOML); the paper's beam when omitted.
        bridge: Option<PathBuf>,
        /// Output folder.
        #[arg(long)]
        out: PathBuf,
        /// Number of modes in the modal form (default: all).
        #[arg(long)]
        modes: Option<usize>,
    },
    /// Frequencies, damping ratios and modal masses of the bridge model (an fe-beam, modal or
    /// matrix bridge file).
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
    /// Simulate a crossing; with no scenario, the paper's beam, subject SA, F_p = 1.9 Hz. A
    /// scenario may hold several walkers, groups and streams; with `[monte_carlo]` (or
    /// `--realisations`) it runs a Monte Carlo over the streams and reports the distribution
    /// of the peak and of the maximum 1 s RMS, with their 95th percentiles.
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
        /// Write the response-point time histories to `DIR/run.svg` and `DIR/run.png` (a Monte
        /// Carlo: the distributions of the peak and of the largest 1 s RMS,
        /// `DIR/monte-carlo-peak.*` and `DIR/monte-carlo-rms.*`).
        #[arg(long)]
        plot: Option<PathBuf>,
        /// Monte Carlo over the scenario's streams with this many realisations (overrides
        /// `[monte_carlo] realisations`).
        #[arg(long)]
        realisations: Option<usize>,
        /// Seed of the streams' draws (overrides `[monte_carlo] seed`).
        #[arg(long)]
        seed: Option<u64>,
    },
    /// Compare models with a measured response-point acceleration (CSV `time_s,accel_m_s2`):
    /// alignment by cross-correlation, then IRE and NRMSE per model (Eqs. 10–11).
    Compare {
        /// Measured record.
        measured: PathBuf,
        /// Scenario file (TOML); the built-in default when omitted.
        scenario: Option<PathBuf>,
        /// Models, comma separated: pbi, mf, mo, or all.
        #[arg(long, default_value = "pbi,mf,mo")]
        models: String,
        /// IRE leaves out samples where |measured| < this share of its peak.
        #[arg(long, default_value_t = 0.1)]
        ire_threshold: f64,
        /// Largest shift searched when aligning [s].
        #[arg(long, default_value_t = 5.0)]
        max_lag_s: f64,
        /// Print JSON.
        #[arg(long)]
        json: bool,
        /// Write `DIR/compare.svg` and `DIR/compare.png`.
        #[arg(long)]
        plot: Option<PathBuf>,
    },
    /// Sweep pace frequency over F_p/F_1 for several subjects and models, in parallel. With no
    /// arguments: subjects SA, SB, SC, models PBI, MF, MO, the metronome paces 1.7–2.2 Hz and
    /// F_p/F_1 from 0.7 to 1.1 in 81 steps, on the paper's beam. Flags override the file.
    Sweep(SweepArgs),
    /// Join the outputs of `pbi sweep --shard K/N` (one directory per shard) into exactly the
    /// files one unsharded run writes.
    Merge {
        /// The shards' output directories, any order.
        #[arg(required = true)]
        shards: Vec<PathBuf>,
        /// Where to write `sweep.csv`, `sweep.json`, `summary.csv`, `summary.json`.
        #[arg(long)]
        out: PathBuf,
    },
    /// Identify a walker's c_p, k_p and ẇ(t₀) from rigid-floor body accelerations: a CSV
    /// `time_s,accel_m_s2` (vertical, gravity removed) or an IMU trial `N-M.json` (beside its
    /// `N-M_lb.txt`).
    Identify {
        /// The record.
        record: PathBuf,
        /// Body mass [kg] (an IMU trial's own weight when omitted).
        #[arg(long)]
        mass: Option<f64>,
        /// Heel strikes, a CSV with one column `time_s`.
        #[arg(long, conflicts_with = "detect")]
        heel_strikes: Option<PathBuf>,
        /// Detect the heel strikes from the signal.
        #[arg(long)]
        detect: bool,
        /// Heel-strike rule of the model: set, add, or both (then the better one is named).
        #[arg(long, default_value = "both")]
        rule: String,
        /// Print JSON.
        #[arg(long)]
        json: bool,
        /// Plot the measured and fitted acceleration (first segment) to this .svg or .png.
        #[arg(long)]
        plot: Option<PathBuf>,
    },
    /// Spectrogram and dominant-frequency track of a signal (CSV `time_s,accel_m_s2`).
    Spectrogram {
        /// The signal.
        signal: PathBuf,
        /// Band of the dominant-frequency track, `LO:HI` [Hz].
        #[arg(long, default_value = "1:4")]
        band: String,
        /// Window length [s].
        #[arg(long, default_value_t = 4.0)]
        window_s: f64,
        /// Overlap of consecutive windows [share, 0 ≤ overlap < 1].
        #[arg(long, default_value_t = 0.9)]
        overlap: f64,
        /// Zero padding: the FFT is this many times the window (≥ 1).
        #[arg(long, default_value_t = 4)]
        zero_pad: usize,
        /// Reference frequency drawn on the plot [Hz] (default: the paper beam's 2.15 Hz).
        #[arg(long, default_value_t = 2.15)]
        reference_hz: f64,
        /// Print JSON.
        #[arg(long)]
        json: bool,
        /// Write the figure to this .svg or .png file.
        #[arg(long)]
        plot: Option<PathBuf>,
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
        Command::Export { bridge, out, modes } => cmd_export(bridge, &out, modes),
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
            plot,
            realisations,
            seed,
        } => cmd_run(scenario, &model, json, out, plot, realisations, seed),
        Command::Compare {
            measured,
            scenario,
            models,
            ire_threshold,
            max_lag_s,
            json,
            plot,
        } => cmd_compare(
            &measured,
            scenario,
            &models,
            ire_threshold,
            max_lag_s,
            json,
            plot,
        ),
        Command::Sweep(args) => cmd_sweep(args),
        Command::Merge { shards, out } => {
            let dirs: Vec<&std::path::Path> = shards.iter().map(|p| p.as_path()).collect();
            let rows = pbi_cli::sweep::merge(&dirs)?;
            pbi_cli::sweep::write_sweep(&out, &rows)?;
            eprintln!(
                "merged {} shards, {} rows, into `{}`",
                shards.len(),
                rows.len(),
                out.display()
            );
            Ok(())
        }
        Command::Identify {
            record,
            mass,
            heel_strikes,
            detect,
            rule,
            json,
            plot,
        } => cmd_identify(&record, mass, heel_strikes, detect, &rule, json, plot),
        Command::Spectrogram {
            signal,
            band,
            window_s,
            overlap,
            zero_pad,
            reference_hz,
            json,
            plot,
        } => cmd_spectrogram(
            &signal,
            &band,
            window_s,
            overlap,
            zero_pad,
            reference_hz,
            json,
            plot,
        ),
    }
}

fn cmd_export(path: Option<PathBuf>, out: &Path, modes: Option<usize>) -> Result<()> {
    let bridge = match &path {
        Some(p) => load_bridge(p)?,
        None => BridgeSpec::paper_beam().build()?,
    };
    if modes == Some(0) {
        bail!("`--modes` = 0: export at least one mode");
    }
    std::fs::create_dir_all(out).with_context(|| format!("cannot create `{}`", out.display()))?;
    let write = |name: &str, text: &str| {
        let p = out.join(name);
        std::fs::write(&p, text).with_context(|| format!("cannot write `{}`", p.display()))
    };
    let k = modes.unwrap_or(bridge.modes.len());
    let (modal, shapes) = fe_beam::external::export_modal(&bridge, k, Path::new("shapes.csv"))?;
    write("shapes.csv", &shapes)?;
    write("modal.toml", &toml::to_string(&modal)?)?;
    let mut written = vec!["modal.toml", "shapes.csv"];
    if let Some(spec) = bridge.beam_spec() {
        let (m, k, line) = fe_beam::external::export_full_matrices(spec)?;
        let matrices = fe_beam::MatrixBridgeSpec {
            name: format!("{} (full model)", bridge.name),
            matrices: fe_beam::external::MatrixSection {
                mass: "M.mtx".into(),
                stiffness: "K.mtx".into(),
                damping: None,
                walking_line: "line.csv".into(),
                max_frequency_hz: None,
                interpolation: fe_beam::Interpolation::Cubic,
                response_position_m: Some(bridge.response_position_m),
            },
            damping: Some(spec.damping.clone()),
        };
        write("M.mtx", &m)?;
        write("K.mtx", &k)?;
        write("line.csv", &line)?;
        write("matrices.toml", &toml::to_string(&matrices)?)?;
        written.extend(["matrices.toml", "M.mtx", "K.mtx", "line.csv"]);
    }
    println!("wrote {} in `{}`", written.join(", "), out.display());
    Ok(())
}

/// What a bridge is made of, in one line.
fn origin_line(bridge: &Bridge) -> String {
    match &bridge.origin {
        Origin::Beam {
            spec,
            flexural_rigidity_factor,
        } => format!(
            "fe-beam: {} condensed DOFs, {} spans; EI factor from tuning {:.6}",
            bridge.dofs(),
            spec.beam.spans_m.len(),
            flexural_rigidity_factor
        ),
        Origin::Modal { modes_in_file } => format!(
            "modal bridge: {} modes kept of {modes_in_file} in the file, {} stations over {} m",
            bridge.modes.len(),
            station_count(bridge),
            bridge.line.deck_length_m()
        ),
        Origin::Matrices { dofs_in_files, .. } => format!(
            "matrix bridge: {} walking-line DOFs condensed from {dofs_in_files}, {} m",
            bridge.dofs(),
            bridge.line.deck_length_m()
        ),
    }
}

/// The beam's nodes or the stations [m].
fn line_positions_m(bridge: &Bridge) -> Vec<f64> {
    match &bridge.line {
        fe_beam::WalkingLine::Stations(s) => s.positions_m().to_vec(),
        fe_beam::WalkingLine::Beam(b) => b.beam.node_positions_m.clone(),
    }
}

fn station_count(bridge: &Bridge) -> usize {
    line_positions_m(bridge).len()
}

fn origin_json(bridge: &Bridge) -> serde_json::Value {
    match &bridge.origin {
        Origin::Beam {
            spec,
            flexural_rigidity_factor,
        } => json!({
            "kind": "beam",
            "spans_m": spec.beam.spans_m,
            "flexural_rigidity_factor": flexural_rigidity_factor,
        }),
        Origin::Modal { modes_in_file } => json!({
            "kind": "modal",
            "modes_in_file": modes_in_file,
            "stations": station_count(bridge),
        }),
        Origin::Matrices {
            dofs_in_files,
            full_frequencies_hz,
        } => json!({
            "kind": "matrices",
            "dofs_in_files": dofs_in_files,
            "uncondensed_frequencies_hz": full_frequencies_hz,
        }),
    }
}

fn cmd_modes(
    path: Option<PathBuf>,
    count: usize,
    update: bool,
    pedestrian: Option<String>,
    json: bool,
) -> Result<()> {
    let bridge = match &path {
        Some(p) => load_bridge(p)?,
        None => BridgeSpec::paper_beam().build()?,
    };
    if count == 0 {
        bail!("`--modes` = 0: ask for at least one mode");
    }
    let count = count.min(bridge.modes.len());
    let mid = bridge.midspan_m();
    let freqs = bridge.modes.frequencies_hz();
    let ratios: Vec<f64> = (0..count).map(|j| bridge.damping_ratio(j)).collect();
    let mut masses = Vec::new();
    let mut masses_max = Vec::new();
    for j in 0..count {
        masses.push(
            bridge
                .modes
                .modal_mass_kg(&bridge.line, j, Normalisation::UnitAt(mid))?,
        );
        masses_max.push(
            bridge
                .modes
                .modal_mass_kg(&bridge.line, j, Normalisation::UnitMaximum)?,
        );
    }
    let report = if update {
        let parameters = [
            UpdateParameter::FlexuralRigidityFactor,
            UpdateParameter::SupportVerticalStiffness,
        ];
        let Some(spec) = bridge.beam_spec() else {
            bail!(
                "`--update` fits the parameters of an fe-beam bridge file; `{}` gives its modes \
                 or matrices directly: update them in the program they come from",
                path.as_ref()
                    .map_or(String::new(), |p| p.display().to_string())
            );
        };
        Some(fe_beam::update(spec, &parameters).map_err(|e| {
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
            "bridge": bridge.name,
            "dofs": bridge.dofs(),
            "origin": origin_json(&bridge),
            "node_positions_m": line_positions_m(&bridge),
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
    println!("{}", bridge.name);
    println!("{}", origin_line(&bridge));
    let full = match &bridge.origin {
        Origin::Matrices {
            full_frequencies_hz,
            ..
        } => Some(full_frequencies_hz),
        _ => None,
    };
    print!(
        "{:>4} {:>12} {:>10} {:>22} {:>18}",
        "mode", "f [Hz]", "ζ [%]", "modal mass [kg] (mid)", "(unit max) [kg]"
    );
    println!(
        "{}",
        if full.is_some() {
            "  f uncondensed [Hz]"
        } else {
            ""
        }
    );
    for j in 0..count {
        let m = masses[j].map_or("—".to_string(), |m| format!("{m:.1}"));
        print!(
            "{:>4} {:>12.4} {:>10.3} {:>22} {:>18.1}",
            j + 1,
            freqs[j],
            100.0 * ratios[j],
            m,
            masses_max[j].unwrap_or(f64::NAN)
        );
        match full.and_then(|f| f.get(j)) {
            Some(f) => println!("  {f:>18.4}"),
            None => println!(),
        }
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

fn cmd_run(
    path: Option<PathBuf>,
    models: &str,
    json: bool,
    out: Option<PathBuf>,
    plot: Option<PathBuf>,
    realisations: Option<usize>,
    seed: Option<u64>,
) -> Result<()> {
    let models = pbi_cli::scenario::parse_models(models)?;
    let mut scenario = load_scenario(path.as_deref())?;
    if let Some(dir) = &out {
        std::fs::create_dir_all(dir)
            .map_err(|e| anyhow!("cannot create `{}`: {e}", dir.display()))?;
    }
    if realisations.is_some() || seed.is_some() {
        if scenario.streams.is_empty() {
            bail!(
                "`--realisations`/`--seed`: the scenario has no stream to draw (add a \
                 `[[streams]]` table)"
            );
        }
        let mut mc = scenario.monte_carlo.unwrap_or_default();
        mc.realisations = realisations.unwrap_or(mc.realisations);
        mc.seed = seed.unwrap_or(mc.seed);
        scenario.monte_carlo = Some(mc);
    }
    if let Some(mc) = scenario.monte_carlo {
        return pbi_cli::monte_carlo::run(
            &scenario,
            &models,
            mc,
            json,
            out.as_deref(),
            plot.as_deref(),
        );
    }
    let walkers = scenario.run_walkers()?;
    if walkers.len() > 1 {
        // What the summary and the CSV read: the response and the first walker's channels
        // (every walker's would hold 2 × walkers × samples values).
        scenario.options.channels = Some(vec![
            pbi_core::Channel::ResponseAccel,
            pbi_core::Channel::ContactForce(0),
            pbi_core::Channel::BodyAccel(0),
        ]);
    }
    let mut summaries = Vec::new();
    let mut responses = Vec::new();
    for model in models {
        let response = scenario.simulate(model, &walkers)?;
        if let Some(dir) = &out {
            write_csv(&dir.join(format!("{model}.csv")), &response)?;
        }
        summaries.push(RunSummary::of(model, &response));
        responses.push((model, response));
    }
    if let Some(dir) = &plot {
        std::fs::create_dir_all(dir)
            .map_err(|e| anyhow!("cannot create `{}`: {e}", dir.display()))?;
        let series: Vec<Series> = responses
            .iter()
            .map(|(m, r)| Series {
                label: m.to_uppercase(),
                values: r
                    .channel(pbi_core::Channel::ResponseAccel)
                    .expect("always computed"),
                sample_rate_hz: r.sample_rate_hz,
                start_s: 0.0,
            })
            .collect();
        // The first entry and the last exit (of the one walker, or of the whole crowd).
        let (entry, exit) = responses[0]
            .1
            .on_deck_s
            .iter()
            .fold((f64::INFINITY, 0.0f64), |(e, x), (a, b)| {
                (e.min(*a), x.max(*b))
            });
        let title = format!(
            "{} — acceleration at x = {:.2} m",
            scenario.name, responses[0].1.response_position_m
        );
        for ext in ["svg", "png"] {
            pbi_cli::plot::time_history(
                &dir.join(format!("run.{ext}")),
                &title,
                "acceleration [m/s²]",
                &series,
                &[entry, exit],
            )?;
        }
    }
    let gait = scenario.gait;
    if json {
        let out = json!({
            "scenario": scenario.name,
            "walkers": walkers.len(),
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
    if walkers.len() > 1 {
        println!(
            "{} walkers (groups and streams); the gait below is the first one's",
            walkers.len()
        );
    }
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

#[allow(clippy::too_many_arguments)]
fn cmd_compare(
    measured_path: &std::path::Path,
    scenario_path: Option<PathBuf>,
    models: &str,
    ire_threshold: f64,
    max_lag_s: f64,
    json: bool,
    plot: Option<PathBuf>,
) -> Result<()> {
    if !(0.0..1.0).contains(&ire_threshold) {
        bail!("`--ire-threshold` = {ire_threshold}: must lie in [0, 1)");
    }
    if !(max_lag_s.is_finite() && max_lag_s >= 0.0) {
        bail!("`--max-lag-s` = {max_lag_s}: must be a finite number ≥ 0");
    }
    let models = pbi_cli::scenario::parse_models(models)?;
    let measured = pbi_cli::measured::read_record(measured_path, "accel_m_s2", 64)?;
    let scenario = load_scenario(scenario_path.as_deref())?;
    let fs = measured.sample_rate_hz;
    let mut notes = Vec::new();
    if (fs - scenario.options.sample_rate_hz).abs() > 1e-6 * fs {
        notes.push(format!(
            "the models were sampled at {} Hz and linearly resampled to the measured {fs:.6} Hz",
            scenario.options.sample_rate_hz
        ));
    }
    let mut simulated = Vec::new();
    for m in &models {
        let r = scenario.simulate(m, &scenario.run_walkers()?)?;
        let a = r
            .channel(pbi_core::Channel::ResponseAccel)
            .expect("always computed");
        simulated.push((
            *m,
            metrics::align::resample_linear(a, r.sample_rate_hz, fs),
            r.on_deck_s[0],
        ));
    }
    // Align the measured record on the first model: measured[i] ↔ simulated[i − lag].
    let max_lag = (max_lag_s * fs).round() as usize;
    let lag = metrics::align::best_lag(&measured.values, &simulated[0].1, max_lag).unwrap_or(0);
    let mut rows = Vec::new();
    let mut series = vec![Series {
        label: "measured".into(),
        values: &measured.values,
        sample_rate_hz: fs,
        start_s: 0.0,
    }];
    let mut shifted_all = Vec::new();
    for (m, sim, _) in &simulated {
        // The simulated record on the measured grid (NaN outside it).
        let shifted: Vec<f64> = (0..measured.values.len())
            .map(|i| {
                let j = i as isize - lag;
                if j >= 0 && (j as usize) < sim.len() {
                    sim[j as usize]
                } else {
                    f64::NAN
                }
            })
            .collect();
        let both: Vec<usize> = (0..shifted.len())
            .filter(|&i| shifted[i].is_finite())
            .collect();
        let e: Vec<f64> = both.iter().map(|&i| measured.values[i]).collect();
        let s_: Vec<f64> = both.iter().map(|&i| shifted[i]).collect();
        let nrmse = metrics::error::nrmse_percent(&e, &s_);
        let ire = metrics::error::ire(&e, &s_, ire_threshold);
        rows.push(json!({
            "model": m,
            "nrmse_percent": nrmse,
            "ire_mean_percent": ire.as_ref().map(|i| i.mean_percent),
            "ire_median_percent": ire.as_ref().map(|i| i.median_percent),
            "ire_p95_percent": ire.as_ref().map(|i| i.p95_percent),
            "ire_excluded_fraction": ire.as_ref().map(|i| i.excluded_fraction),
            "compared_samples": both.len(),
            "peak_measured_m_s2": metrics::peak(&e),
            "peak_model_m_s2": metrics::peak(&s_),
        }));
        shifted_all.push((m.to_uppercase(), shifted));
    }
    if let Some(dir) = &plot {
        std::fs::create_dir_all(dir)
            .map_err(|e| anyhow!("cannot create `{}`: {e}", dir.display()))?;
        for (label, v) in &shifted_all {
            series.push(Series {
                label: label.clone(),
                values: v,
                sample_rate_hz: fs,
                start_s: 0.0,
            });
        }
        let (entry, exit) = simulated[0].2;
        let marks = [entry + lag as f64 / fs, exit + lag as f64 / fs];
        for ext in ["svg", "png"] {
            pbi_cli::plot::time_history(
                &dir.join(format!("compare.{ext}")),
                "measured and predicted midspan acceleration",
                "acceleration [m/s²]",
                &series,
                &marks,
            )?;
        }
    }
    let out = json!({
        "measured": measured_path.display().to_string(),
        "sample_rate_hz": fs,
        "lag_s": lag as f64 / fs,
        "ire_threshold_of_peak": ire_threshold,
        "notes": notes,
        "models": rows,
    });
    if json {
        println!("{}", serde_json::to_string_pretty(&out)?);
        return Ok(());
    }
    println!(
        "measured `{}`: {} samples at {fs:.3} Hz; aligned with a lag of {:.4} s",
        measured_path.display(),
        measured.values.len(),
        lag as f64 / fs
    );
    for n in &notes {
        println!("note: {n}");
    }
    for r in rows {
        println!(
            "{:>4}: NRMSE {:>7.2} %, IRE mean {:>7.2} % (median {:.2} %, 95th pct {:.2} %; {:.1} % of samples below the threshold left out)",
            r["model"].as_str().unwrap_or(""),
            r["nrmse_percent"].as_f64().unwrap_or(f64::NAN),
            r["ire_mean_percent"].as_f64().unwrap_or(f64::NAN),
            r["ire_median_percent"].as_f64().unwrap_or(f64::NAN),
            r["ire_p95_percent"].as_f64().unwrap_or(f64::NAN),
            100.0 * r["ire_excluded_fraction"].as_f64().unwrap_or(f64::NAN)
        );
    }
    Ok(())
}

#[allow(clippy::too_many_arguments)]
fn cmd_spectrogram(
    path: &std::path::Path,
    band: &str,
    window_s: f64,
    overlap: f64,
    zero_pad: usize,
    reference_hz: f64,
    json: bool,
    plot: Option<PathBuf>,
) -> Result<()> {
    let (lo, hi) = band
        .split_once(':')
        .and_then(|(a, b)| Some((a.trim().parse::<f64>().ok()?, b.trim().parse::<f64>().ok()?)))
        .filter(|(a, b)| a.is_finite() && b.is_finite() && *a >= 0.0 && b > a)
        .ok_or_else(|| {
            anyhow!("`--band` = \"{band}\": give LO:HI in Hz with 0 ≤ LO < HI, e.g. 1:4")
        })?;
    if !(window_s.is_finite() && window_s > 0.0) {
        bail!("`--window-s` = {window_s}: must be a finite number > 0");
    }
    if !(0.0..1.0).contains(&overlap) {
        bail!("`--overlap` = {overlap}: must lie in [0, 1)");
    }
    if zero_pad == 0 {
        bail!("`--zero-pad` = 0: must be at least 1");
    }
    let rec = pbi_cli::measured::read_record(path, "accel_m_s2", 16)?;
    let fs = rec.sample_rate_hz;
    if hi > fs / 2.0 {
        bail!(
            "`--band` = \"{band}\": the upper limit exceeds the Nyquist frequency {:.3} Hz",
            fs / 2.0
        );
    }
    let length = (window_s * fs).round() as usize;
    if length < 2 {
        bail!("`--window-s` = {window_s}: a window needs at least two samples at {fs} Hz");
    }
    let seg = metrics::spectral::Segments {
        length,
        overlap: ((overlap * length as f64).round() as usize).min(length - 1),
        fft_length: length * zero_pad,
        window: metrics::spectral::Window::Hann,
    };
    let s = metrics::spectral::spectrogram(&rec.values, fs, &seg)
        .map_err(|e| anyhow!("`{}`: {e}", path.display()))?;
    let track = metrics::spectral::dominant_frequency_track(&s, lo, hi);
    let times: Vec<f64> = s.times_s.iter().map(|t| t + rec.start_s).collect();
    if let Some(file) = &plot {
        let shifted = metrics::spectral::Spectrogram {
            times_s: times.clone(),
            ..s.clone()
        };
        pbi_cli::plot::spectrogram(
            file,
            &format!("spectrogram of {}", path.display()),
            &shifted,
            (lo, hi),
            &track,
            Some(reference_hz),
        )?;
    }
    if json {
        let out = json!({
            "signal": path.display().to_string(),
            "sample_rate_hz": fs,
            "window_samples": seg.length,
            "overlap_samples": seg.overlap,
            "fft_length": seg.fft_length,
            "band_hz": [lo, hi],
            "times_s": times,
            "dominant_frequency_hz": track,
        });
        println!("{}", serde_json::to_string_pretty(&out)?);
        return Ok(());
    }
    println!(
        "{}: {} windows of {:.2} s, frequency resolution {:.4} Hz (zero-padded)",
        path.display(),
        times.len(),
        window_s,
        fs / seg.fft_length as f64
    );
    println!("{:>10} {:>14}", "t [s]", "dominant [Hz]");
    for (t, f) in times.iter().zip(&track) {
        println!("{t:>10.2} {f:>14.4}");
    }
    Ok(())
}

fn cmd_identify(
    record: &std::path::Path,
    mass: Option<f64>,
    heel_strikes: Option<PathBuf>,
    detect: bool,
    rule: &str,
    json: bool,
    plot: Option<PathBuf>,
) -> Result<()> {
    use biodyn::HeelStrikeRule;
    use biodyn::identify::{FitOptions, Segment, fit};
    let rules: Vec<HeelStrikeRule> = match rule {
        "set" => vec![HeelStrikeRule::Set],
        "add" => vec![HeelStrikeRule::Add],
        "both" => vec![HeelStrikeRule::Set, HeelStrikeRule::Add],
        other => bail!("`--rule` = \"{other}\": use set, add or both"),
    };
    if let Some(m) = mass
        && !(m.is_finite() && m > 0.0)
    {
        bail!("`--mass` = {m}: the body mass must be a finite number > 0 kg");
    }
    let is_imu = record.extension().and_then(|e| e.to_str()) == Some("json");
    let (segments, fs, mass_kg, label) = if is_imu {
        if heel_strikes.is_some() {
            bail!("`--heel-strikes`: an IMU trial carries its own heel strikes (or use --detect)");
        }
        let trial = pbi_cli::imu::read_trial(record)?;
        let mut segments = trial.segments.clone();
        if detect {
            for seg in &mut segments {
                seg.heel_strikes_s =
                    pbi_cli::imu::detect_heel_strikes(&seg.accel_m_s2, trial.sample_rate_hz, 0.3);
            }
        }
        let m = mass.unwrap_or(trial.meta.weight);
        (
            segments,
            trial.sample_rate_hz,
            m,
            format!("subject {}, trial {}", trial.meta.subject, trial.meta.trial),
        )
    } else {
        let rec = pbi_cli::measured::read_record(record, "accel_m_s2", 16)?;
        let Some(m) = mass else {
            bail!("`--mass` is needed for a CSV record (the body mass in kg)")
        };
        let strikes: Vec<f64> = match (&heel_strikes, detect) {
            (Some(file), _) => {
                let text = std::fs::read_to_string(file)
                    .map_err(|e| anyhow!("cannot read `{}`: {e}", file.display()))?;
                let mut lines = text.lines();
                if lines.next().map(str::trim) != Some("time_s") {
                    bail!("`{}` line 1: expected the header `time_s`", file.display());
                }
                let mut out = Vec::new();
                for (i, l) in lines.enumerate().filter(|(_, l)| !l.trim().is_empty()) {
                    let t: f64 = l
                        .trim()
                        .parse()
                        .ok()
                        .filter(|t: &f64| t.is_finite())
                        .ok_or_else(|| {
                            anyhow!(
                                "`{}` line {}: `{}` is not a time in seconds",
                                file.display(),
                                i + 2,
                                l.trim()
                            )
                        })?;
                    if out.last().is_some_and(|&p| t <= p) {
                        bail!(
                            "`{}` line {}: heel strikes must increase",
                            file.display(),
                            i + 2
                        );
                    }
                    out.push(t - rec.start_s);
                }
                out
            }
            (None, true) => pbi_cli::imu::detect_heel_strikes(&rec.values, rec.sample_rate_hz, 0.3),
            (None, false) => bail!("give `--heel-strikes FILE` or `--detect`"),
        };
        let strikes: Vec<f64> = strikes.into_iter().filter(|t| *t >= 0.0).collect();
        if strikes.is_empty() {
            bail!(
                "`{}`: no heel strike found inside the record",
                record.display()
            );
        }
        let s0 = (strikes[0] * rec.sample_rate_hz).round() as usize;
        let seg = Segment {
            accel_m_s2: rec.values[s0..].to_vec(),
            heel_strikes_s: strikes.iter().map(|t| t - strikes[0]).collect(),
        };
        (
            vec![seg],
            rec.sample_rate_hz,
            m,
            record.display().to_string(),
        )
    };
    let mut fits = Vec::new();
    for r in &rules {
        let f = fit(
            mass_kg,
            &segments,
            FitOptions {
                sample_rate_hz: fs,
                rule: *r,
                settle_steps: 2,
            },
        )
        .map_err(|e| anyhow!("`{}`: {e}", record.display()))?;
        fits.push((*r, f));
    }
    let best = fits
        .iter()
        .min_by(|a, b| a.1.nrmse_percent.total_cmp(&b.1.nrmse_percent))
        .expect("at least one rule");
    if let Some(file) = &plot {
        let (r, f) = best;
        let seg = &segments[0];
        let end = (seg.accel_m_s2.len() - 1) as f64 / fs;
        let model = biodyn::rigid_floor_at(&f.pedestrian, &seg.heel_strikes_s, end, *r, fs)?;
        let series = [
            Series {
                label: "measured".into(),
                values: &seg.accel_m_s2,
                sample_rate_hz: fs,
                start_s: 0.0,
            },
            Series {
                label: format!("fitted ({r:?} rule)"),
                values: &model.body_accel_m_s2,
                sample_rate_hz: fs,
                start_s: 0.0,
            },
        ];
        pbi_cli::plot::time_history(
            file,
            &format!("BCOM vertical acceleration, {label}"),
            "acceleration [m/s²]",
            &series,
            &[],
        )?;
    }
    let rows: Vec<serde_json::Value> = fits
        .iter()
        .map(|(r, f)| {
            json!({
                "rule": format!("{r:?}").to_lowercase(),
                "mass_kg": f.pedestrian.mass_kg,
                "damping_n_s_per_m": f.pedestrian.damping_n_s_per_m,
                "stiffness_n_per_m": f.pedestrian.stiffness_n_per_m,
                "heel_strike_velocity_m_per_s": f.pedestrian.heel_strike_velocity_m_per_s,
                "std_dev": {"damping_n_s_per_m": f.std_dev[0], "stiffness_n_per_m": f.std_dev[1], "heel_strike_velocity_m_per_s": f.std_dev[2]},
                "natural_frequency_hz": f.natural_frequency_hz,
                "damping_ratio": f.damping_ratio,
                "nrmse_percent": f.nrmse_percent,
                "samples": f.samples,
            })
        })
        .collect();
    let steps: usize = segments.iter().map(|s| s.heel_strikes_s.len()).sum();
    if json {
        let out = json!({
            "record": record.display().to_string(),
            "label": label,
            "sample_rate_hz": fs,
            "segments": segments.len(),
            "heel_strikes": steps,
            "fits": rows,
            "better_rule": format!("{:?}", best.0).to_lowercase(),
        });
        println!("{}", serde_json::to_string_pretty(&out)?);
        return Ok(());
    }
    println!(
        "{label}: {} segment(s), {steps} heel strikes, {fs} Hz, m = {mass_kg} kg",
        segments.len()
    );
    for (r, f) in &fits {
        let p = f.pedestrian;
        println!(
            "{:>4} rule: c = {:.1} ± {:.1} N·s/m, k = {:.0} ± {:.0} N/m, ẇ(t₀) = {:.3} ± {:.3} m/s; f_n = {:.3} Hz, ζ = {:.3}; NRMSE {:.2} %",
            format!("{r:?}").to_lowercase(),
            p.damping_n_s_per_m,
            f.std_dev[0],
            p.stiffness_n_per_m,
            f.std_dev[1],
            p.heel_strike_velocity_m_per_s,
            f.std_dev[2],
            f.natural_frequency_hz,
            f.damping_ratio,
            f.nrmse_percent
        );
    }
    if fits.len() > 1 {
        println!("the {:?} rule fits better", best.0);
    }
    Ok(())
}

/// `pbi sweep`: its flags (each overrides the sweep file's key of the same name).
#[derive(clap::Args, Debug)]
struct SweepArgs {
    /// Sweep file (TOML): `scenario`, `ratios`, `metronome`, `subjects`, `models`,
    /// `repetitions`, `seed`, `[variability]` (see docs/sweeps.md).
    sweep: Option<PathBuf>,
    /// Scenario supplying the bridge, output and model options (walk ignored).
    #[arg(long)]
    scenario: Option<PathBuf>,
    /// Grid of F_p/F_1, `FROM:TO:COUNT` (default 0.7:1.1:81).
    #[arg(long)]
    ratios: Option<String>,
    /// Also the metronome paces of the experiment, 1.7, 1.8, …, 2.2 Hz (default true).
    #[arg(long, action = clap::ArgAction::Set)]
    metronome: Option<bool>,
    /// Subjects, comma separated (Table 1 presets; default SA,SB,SC).
    #[arg(long)]
    subjects: Option<String>,
    /// Models, comma separated: pbi, mf, mo, or all (default pbi,mf,mo).
    #[arg(long)]
    models: Option<String>,
    /// Walks per (subject, pace): 1 (default) is the nominal walk; N > 1 draws N walks with
    /// the walker's own scatter.
    #[arg(long)]
    repetitions: Option<usize>,
    /// Seed of the scatter (default 1).
    #[arg(long)]
    seed: Option<u64>,
    /// Coefficient of variation of the step time (default 0.02).
    #[arg(long)]
    step_time_cv: Option<f64>,
    /// Coefficient of variation of the heel-strike velocity (default 0.05).
    #[arg(long)]
    kick_cv: Option<f64>,
    /// Threads (default: all cores).
    #[arg(long)]
    threads: Option<usize>,
    /// Run only part K of N, `K/N` (needs `--out`; join the parts with `pbi merge`).
    #[arg(long)]
    shard: Option<String>,
    /// Write `DIR/sweep.csv`, `sweep.json`, `summary.csv`, `summary.json`.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Write `DIR/sweep-peak.{svg,png}` and `DIR/sweep-nrmse.{svg,png}` (mean ± std).
    #[arg(long)]
    plot: Option<PathBuf>,
    /// Print JSON rows instead of CSV.
    #[arg(long)]
    json: bool,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
}

fn cmd_sweep(args: SweepArgs) -> Result<()> {
    use pbi_cli::sweep::{
        Shard, ShardInfo, SweepFile, SweepPlan, progress_bar, run, to_csv, write_shard, write_sweep,
    };
    let file = match &args.sweep {
        Some(path) => SweepFile::load(path)?,
        None => SweepFile::default(),
    };
    let scenario_path = args.scenario.clone().or(file.scenario_path());
    let scenario = load_scenario(scenario_path.as_deref())?;
    let f1 = scenario.bridge.modes.frequencies_hz()[0];
    let ratios = args
        .ratios
        .clone()
        .or(file.ratios.clone())
        .unwrap_or_else(|| "0.7:1.1:81".into());
    let key = if args.ratios.is_some() {
        "--ratios"
    } else {
        "ratios"
    };
    let mut paces: Vec<f64> = pbi_cli::sweep::parse_grid(&ratios, key)?
        .into_iter()
        .map(|r| r * f1)
        .collect();
    if args.metronome.or(file.metronome).unwrap_or(true) {
        paces.extend([1.7, 1.8, 1.9, 2.0, 2.1, 2.2]);
    }
    paces.sort_by(f64::total_cmp);
    paces.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
    let subjects = if scenario.crowd {
        if args.subjects.is_some() || file.subjects.is_some() {
            bail!(
                "`subjects`: the scenario's walkers and streams are the crowd the sweep runs; \
                 leave the subjects out (or give a scenario without [[walkers]]/[[streams]])"
            );
        }
        if scenario.monte_carlo.is_some() {
            bail!(
                "`monte_carlo`: a sweep draws its streams once per repetition \
                 (`--repetitions N --seed S`); leave `[monte_carlo]` out of the scenario"
            );
        }
        vec![("crowd".to_string(), biodyn::Pedestrian::SA)]
    } else {
        args.subjects
            .as_ref()
            .map(|s| s.split(',').map(|s| s.trim().to_string()).collect())
            .or(file.subjects.clone())
            .unwrap_or_else(|| vec!["SA".into(), "SB".into(), "SC".into()])
            .into_iter()
            .map(|s| Ok((s.to_uppercase(), biodyn::Pedestrian::preset(&s)?)))
            .collect::<Result<Vec<_>>>()?
    };
    let models = match (&args.models, &file.models) {
        (Some(m), _) => pbi_cli::scenario::parse_models(m)?,
        (None, Some(m)) => pbi_cli::scenario::parse_models(&m.join(","))?,
        (None, None) => pbi_cli::scenario::parse_models("pbi,mf,mo")?,
    };
    let repetitions = args.repetitions.or(file.repetitions).unwrap_or(1);
    if repetitions == 0 {
        bail!("`repetitions` = 0: give at least one walk per subject and pace");
    }
    let mut variability = file.variability.unwrap_or_default();
    if let Some(cv) = args.step_time_cv {
        variability.step_time_cv = cv;
    }
    if let Some(cv) = args.kick_cv {
        variability.heel_strike_velocity_cv = cv;
    }
    variability.validate()?;
    if args.threads == Some(0) {
        bail!("`--threads` = 0: give at least one thread");
    }
    let shard = args.shard.as_deref().map(Shard::parse).transpose()?;
    if shard.is_some() && args.out.is_none() {
        bail!("`--shard` needs `--out DIR`: a shard's rows are for `pbi merge`");
    }
    let step = scenario.gait.step_length_m;
    let plan = SweepPlan {
        scenario,
        subjects,
        paces_hz: paces,
        models,
        step_length_m: step,
        repetitions,
        seed: args.seed.or(file.seed).unwrap_or(1),
        variability,
    };
    let all = plan.jobs();
    let range = shard.map_or(0..all.len(), |s| s.range(all.len()));
    let jobs = &all[range];
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(args.threads.unwrap_or(0))
        .build()
        .map_err(|e| anyhow!("cannot start the thread pool: {e}"))?;
    let bar = progress_bar(jobs.len(), args.quiet);
    let rows = pool.install(|| run(&plan, jobs, &bar))?;
    bar.finish_and_clear();
    match (&args.out, shard) {
        (Some(dir), Some(shard)) => write_shard(
            dir,
            &rows,
            &ShardInfo {
                shard,
                plan: plan.fingerprint(),
                jobs: all.len(),
            },
        )?,
        (Some(dir), None) => write_sweep(dir, &rows)?,
        _ => {}
    }
    if let Some(dir) = &args.plot {
        if shard.is_some() {
            bail!("`--plot` with `--shard`: plot the merged sweep instead");
        }
        plot_sweep(dir, &rows)?;
    }
    if args.out.is_none() {
        if args.json {
            println!("{}", serde_json::to_string_pretty(&rows)?);
        } else {
            print!("{}", to_csv(&rows));
        }
    }
    Ok(())
}

/// Figs. 12–13: peak acceleration and NRMSE against PBI, mean ± std against F_p/F_1.
fn plot_sweep(dir: &std::path::Path, rows: &[pbi_cli::sweep::SweepRow]) -> Result<()> {
    use pbi_cli::plot::{Band, sweep};
    std::fs::create_dir_all(dir).map_err(|e| anyhow!("cannot create `{}`: {e}", dir.display()))?;
    let summary = pbi_cli::sweep::summarise(rows);
    let bands = |value: &dyn Fn(&pbi_cli::sweep::SummaryRow) -> Option<(f64, f64)>| {
        let mut out: Vec<Band> = Vec::new();
        for r in &summary {
            let Some((mean, std)) = value(r) else {
                continue;
            };
            let label = r.model.to_uppercase();
            match out
                .iter_mut()
                .find(|b| b.label == label && b.panel == r.subject)
            {
                Some(b) => b.points.push((r.frequency_ratio, mean, std)),
                None => out.push(Band {
                    panel: r.subject.clone(),
                    label,
                    points: vec![(r.frequency_ratio, mean, std)],
                }),
            }
        }
        out
    };
    let peak = bands(&|r| Some((r.peak_accel_m_s2.mean, r.peak_accel_m_s2.std)));
    let nrmse = bands(&|r| r.nrmse_vs_pbi_percent.map(|n| (n.mean, n.std)));
    for ext in ["svg", "png"] {
        sweep(
            &dir.join(format!("sweep-peak.{ext}")),
            "Peak deck acceleration at midspan",
            "peak acceleration [m/s²]",
            &peak,
        )?;
        if !nrmse.is_empty() {
            sweep(
                &dir.join(format!("sweep-nrmse.{ext}")),
                "NRMSE of MF and MO against PBI",
                "NRMSE [%]",
                &nrmse,
            )?;
        }
    }
    Ok(())
}
