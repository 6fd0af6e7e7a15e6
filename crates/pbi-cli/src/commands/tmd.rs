//! `pbi tmd`: a tuned mass damper for a scenario, by Den Hartog and by the least PBI peak.

use anyhow::Result;
use pbi_study::tmd::{LoadCases, Report, Request, Tuned};
use std::path::PathBuf;

/// Design a tuned mass damper for a scenario: Den Hartog's tuning for the mass ratio, then the
/// frequency and damping of least PBI peak for the scenario's own walkers, with the peaks
/// before and after.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Scenario file (TOML); the built-in default when omitted.
    scenario: Option<PathBuf>,
    /// μ = m_d / M*: the damper's mass over the mode's modal mass at the damper.
    #[arg(long, default_value_t = 0.02)]
    mass_ratio: f64,
    /// The mode to control (1 = the first of the bridge as the scenario gives it).
    #[arg(long, default_value_t = 1)]
    mode: usize,
    /// Where to put the damper [m] (default: where the mode moves most).
    #[arg(long)]
    position_m: Option<f64>,
    /// Most Nelder–Mead iterations of the numerical optimum.
    #[arg(long, default_value_t = 40)]
    iterations: usize,
    /// The pace frequencies [Hz] the damper must serve, as `FROM:TO:COUNT` (e.g. `2.0:2.3:4`):
    /// the worst PBI peak over them is minimised. Default: the mode's frequency and ±5 %.
    #[arg(long)]
    paces: Option<String>,
    /// Design for the scenario's walkers as they are, at their own pace(s) only.
    #[arg(long, conflicts_with = "paces")]
    own_pace: bool,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

pub fn run(args: Args) -> Result<()> {
    let scenario = pbi_study::load_scenario(args.scenario.as_deref())?;
    let load_cases = match (&args.paces, args.own_pace) {
        (Some(text), _) => LoadCases::Paces(pbi_study::sweep::parse_grid(text, "--paces")?),
        (None, true) => LoadCases::AsGiven,
        (None, false) => LoadCases::Resonant,
    };
    let request = Request {
        mode: args.mode,
        mass_ratio: args.mass_ratio,
        position_m: args.position_m,
        max_iterations: args.iterations,
        load_cases,
    };
    let flags = [
        ("mode", "--mode"),
        ("mass_ratio", "--mass-ratio"),
        ("position_m", "--position-m"),
        ("max_iterations", "--iterations"),
        ("load_cases.paces", "--paces"),
    ];
    let d = pbi_study::tmd::run(&scenario, &request).map_err(|e| super::flagged(e, &flags))?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&d)?);
        return Ok(());
    }
    print(&scenario.name, &d);
    Ok(())
}

fn print(name: &str, d: &Report) {
    println!("{name}");
    println!(
        "mode {} at {:.4} Hz; damper at x = {:.3} m, where the modal mass is {:.1} kg; μ = {} → \
         m_d = {:.1} kg",
        d.mode,
        d.mode_frequency_hz,
        d.position_m,
        d.modal_mass_kg,
        d.mass_ratio,
        d.den_hartog.damper.mass_kg
    );
    let cases = if d.paces_hz.is_empty() {
        "the scenario's walkers".to_string()
    } else {
        let p: Vec<String> = d.paces_hz.iter().map(|p| format!("{p:.3}")).collect();
        format!("the scenario's walkers at F_p = {} Hz", p.join(", "))
    };
    println!(
        "load cases: {cases}; worst PBI peak (signal {}) without the damper: {:.4} m/s²",
        d.signal, d.peak_without_m_s2
    );
    let line = |what: &str, t: &Tuned| {
        println!(
            "{what:<28} f_d = {:.4} Hz (f_d/f = {:.4}), ζ_d = {:.4}: worst peak {:.4} m/s² \
             ({:+.1} %){}",
            t.damper.frequency_hz,
            t.frequency_ratio,
            t.damper.damping_ratio,
            t.peak_accel_m_s2,
            100.0 * (t.peak_accel_m_s2 / d.peak_without_m_s2 - 1.0),
            if t.worst_pace_hz.is_nan() {
                String::new()
            } else {
                format!(" at F_p = {:.3} Hz", t.worst_pace_hz)
            }
        );
    };
    line("Den Hartog (1956):", &d.den_hartog);
    line(&format!("least worst peak ({} tries):", d.runs), &d.optimum);
    let t = &d.optimum.damper;
    println!(
        "\nfor the scenario file:\n[[dampers]]\nposition_m = {}\nmass_kg = {}\nfrequency_hz = {}\ndamping_ratio = {}",
        t.position_m, t.mass_kg, t.frequency_hz, t.damping_ratio
    );
}
