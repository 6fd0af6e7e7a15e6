//! `pbi modes`: frequencies, damping, modal masses, updating, coupled modes.

use anyhow::Result;
use fe_beam::{Bridge, Origin};
use pbi_study::modes::{OriginReport, Report};
use std::path::PathBuf;

/// Frequencies, damping ratios and modal masses of the bridge model (an fe-beam, modal or
/// matrix bridge file).
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Bridge file (TOML); the paper's beam when omitted.
    #[arg(conflicts_with = "scenario")]
    bridge: Option<PathBuf>,
    /// The bridge of this scenario file, with its dampers and occupants (`[[dampers]]`,
    /// `[[occupants]]`).
    #[arg(long)]
    scenario: Option<PathBuf>,
    /// Add this many people standing still, spread evenly over the whole deck: the passive
    /// crowd body of the IStructE (2008) grandstand guide (5.0 Hz, 40 %), 700 N each.
    #[arg(long, value_name = "COUNT")]
    occupants: Option<usize>,
    /// Number of modes to report (default 5, or all the bridge has when fewer).
    #[arg(long)]
    modes: Option<usize>,
    /// Fit the flexural rigidity and support springs to the measured frequencies.
    #[arg(long)]
    update: bool,
    /// Also report the coupled frequencies with this walker (SA, SB, SC) standing at each
    /// footfall position.
    #[arg(long, value_enum)]
    pedestrian: Option<super::Subject>,
    /// Print JSON.
    #[arg(long)]
    json: bool,
}

pub fn run(args: Args) -> Result<()> {
    let request = pbi_study::modes::Request {
        modes: args.modes,
        occupants: args.occupants,
        update: args.update,
        standing: args
            .pedestrian
            .map(|p| pbi_study::modes::Standing::preset(p.name()))
            .transpose()?,
    };
    let bridge = match &args.scenario {
        Some(s) => pbi_study::load_scenario(Some(s))?.bridge,
        None => super::bridge_or_paper_beam(args.bridge.as_deref())?,
    };
    let flags = [
        ("modes", "--modes"),
        ("occupants", "--occupants"),
        ("update", "--update"),
    ];
    // A key of the request is named by its flag; anything else is of the bridge's file.
    let file = args.bridge.as_ref().or(args.scenario.as_ref());
    let refused = |e: pbi_study::StudyError| {
        let by_flag = e
            .parameter()
            .is_some_and(|p| flags.iter().any(|(k, _)| p.key.to_string() == *k));
        match file {
            Some(path) if !by_flag => anyhow::anyhow!("in `{}`: {e}", path.display()),
            // The flag's refusal is of this file's bridge.
            Some(path) => anyhow::anyhow!("{} (`{}`)", super::flagged(e, &flags), path.display()),
            None => super::flagged(e, &flags),
        }
    };
    let built = pbi_study::modes::bridge_of(&bridge, &request).map_err(refused)?;
    let report = pbi_study::modes::report(&built, &request).map_err(refused)?;
    if args.json {
        println!("{}", serde_json::to_string_pretty(&report)?);
        return Ok(());
    }
    print(&built, &report);
    Ok(())
}

/// The report as text.
fn print(bridge: &Bridge, report: &Report) {
    println!("{}", report.bridge);
    println!("{}", origin_line(bridge));
    let full = match &report.origin {
        OriginReport::Matrices {
            uncondensed_frequencies_hz,
            ..
        } => Some(uncondensed_frequencies_hz),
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
    for j in 0..report.frequencies_hz.len() {
        let m = report.modal_masses_kg[j].map_or("—".to_string(), |m| format!("{m:.1}"));
        print!(
            "{:>4} {:>12.4} {:>10.3} {:>22} {:>18.1}",
            j + 1,
            report.frequencies_hz[j],
            100.0 * report.damping_ratios[j],
            m,
            report.modal_masses_unit_max_kg[j].unwrap_or(f64::NAN)
        );
        match full.and_then(|f| f.get(j)) {
            Some(f) => println!("  {f:>18.4}"),
            None => println!(),
        }
    }
    if let Some(d) = &report.damped_modes {
        println!(
            "\nwith {} on the deck, the damped modes (their dashpots couple the modes above):",
            fe_beam::attach::census(&bridge.attachments)
        );
        println!("{:>4} {:>12} {:>10}", "mode", "f [Hz]", "ζ [%]");
        for (j, m) in d.iter().enumerate() {
            println!(
                "{:>4} {:>12.4} {:>10.3}",
                j + 1,
                m.frequency_hz,
                100.0 * m.damping_ratio
            );
        }
    }
    if let Some(r) = &report.update {
        print_update(r);
    }
    if let Some(c) = &report.coupled {
        println!(
            "\ncoupled modes with {} standing (lowest two):",
            c.pedestrian
        );
        println!(
            "{:>10} {:>14} {:>8} {:>14} {:>8}",
            "x [m]", "f₁ [Hz]", "ζ₁ [%]", "f₂ [Hz]", "ζ₂ [%]"
        );
        for p in &c.positions {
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
}

/// The model updating as text.
fn print_update(r: &fe_beam::UpdateReport) {
    println!(
        "\nupdating to the measured frequencies ({}):",
        r.termination
    );
    for p in &r.parameters {
        println!(
            "  {:<36} {:>12} → {}",
            p.name,
            engineering(p.initial),
            engineering(p.fitted)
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

/// What a bridge is made of, in one line.
fn origin_line(bridge: &Bridge) -> String {
    match &bridge.origin {
        Origin::Beam {
            spec,
            flexural_rigidity_factor,
        } => {
            let spans = spec.beam.spans_m.len();
            let tuning = match spec.tuning.first_frequency_hz {
                Some(f1) => {
                    format!("; EI × {flexural_rigidity_factor:.6} to tune f₁ to {f1} Hz ([tuning])")
                }
                None => String::new(),
            };
            format!(
                "fe-beam: {} condensed DOFs, {spans} span{}{tuning}",
                bridge.dofs(),
                if spans == 1 { "" } else { "s" }
            )
        }
        Origin::Modal { modes_in_file } => format!(
            "modal bridge: {} modes kept of {modes_in_file} in the file, {} stations over {} m",
            bridge.modes.len(),
            pbi_study::modes::line_positions_m(bridge).len(),
            bridge.line.deck_length_m()
        ),
        Origin::Matrices { dofs_in_files, .. } => format!(
            "matrix bridge: {} walking-line DOFs condensed from {dofs_in_files}, {} m",
            bridge.dofs(),
            bridge.line.deck_length_m()
        ),
    }
}

/// A value to 7 significant digits, in plain notation from 0.001 to 10⁷ and as `1.436817e7`
/// beyond (the unit is in the parameter's name).
fn engineering(v: f64) -> String {
    if v != 0.0 && !(1e-3..1e7).contains(&v.abs()) {
        let exponent = v.abs().log10().floor() as i32;
        format!("{:.6}e{exponent}", v / 10f64.powi(exponent))
    } else {
        let digits = (6 - v.abs().log10().floor().max(0.0) as i32).max(0) as usize;
        format!("{v:.digits$}")
    }
}
